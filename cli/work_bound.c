/* warp's work bound: before a warp runs, a pilot in a child process times
 * a sample of its pixels, and the warp is refused (without --force) when
 * its estimate passes a limit. Every option's allowed range then finishes
 * within the limit or says so first: --radius 1024 or --tol 1e-300 are
 * refused in about a second instead of running for hours.
 *
 * The child, on the C path with one thread, first warps one pixel of the
 * identity for each method (what a first call builds: interp's pyramid
 * level, the MIP pyramid); then, at up to 8 places spread over the output
 * (each through T(-x0, -y0) H, as the --dry-run pilot does), a 1x1 warp
 * that builds what that place needs, the 1x1 warp timed (the call's own
 * cost), and a crop that doubles its side (2 to 64) until its pixels cost
 * at least PIXELS_MIN_MS beyond the call, timed twice when cheap (the
 * smaller time: the first may build a level). Each crop gives a time per
 * pixel; the estimate is the call's cost plus, for each method, the mean
 * over the places of their time per pixel, times the output's pixels over
 * the warp's threads.
 *
 * Times are the child's CPU time (CLOCK_PROCESS_CPUTIME_ID, which the
 * parent reads through clock_getcpuclockid), not the wall clock: on a
 * machine shared with other work, what other processes take is not the
 * warp's, and a crop of a few microseconds of pixels beside a call of a
 * millisecond is then measured, not lost in the call's noise. (Crops of
 * 4x4 pixels timed by the wall clock put one warp at 6 s to 5 h: their
 * pixels' 15 us were the difference of two wall times of about 1 ms each,
 * a neighbour's time slice in either moving it by 1000 times.)
 *
 * The parent stops the child as soon as the places timed so far, and the
 * one running (at least its time so far, less a first call's allowance
 * for what it builds), put the estimate past the limit for certain (the
 * places not yet timed counted free). Once the child has spent
 * PILOT_BUDGET_MS it decides from the places timed so far: past the limit
 * with the running one counted, refused (a pixel of seconds is refused in
 * a few seconds, not timed to its end); under it with each method's first
 * place timed, accepted. A child that cannot be started or whose warp
 * fails leaves the decision to the warp itself. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* A crop grows until its pixels cost this much CPU time beyond the call
 * (and a quarter of the call's own): CPU clocks resolve microseconds, and
 * the call's cost, subtracted, is then a small part of what is measured. */
#define PIXELS_MIN_MS 4.0
#define CROP_MAX_SIDE 64
/* A crop whose time is under this is timed again, the smaller kept. */
#define RETIME_MS 100.0
/* Past this much CPU time the pilot decides from the places it has timed
 * (once each method has one): a warp of costly pixels is not piloted for
 * longer than a few of them. */
#define PILOT_BUDGET_MS 2e3
/* A first call may build (a pyramid's levels, a shear's): allowed that
 * many times the identity's first call, and at least ALLOWANCE_MIN_MS,
 * before its time counts as a pixel's. */
#define ALLOWANCE_FACTOR 8.0
#define ALLOWANCE_MIN_MS 250.0
/* How often the parent looks at the child's clock. */
#define POLL_MS 10

enum { EV_PREP, EV_PREP_DONE, EV_FIRST, EV_CALL, EV_CROP, EV_RATE, EV_DONE, EV_FAILED };
typedef struct event {
    int kind;
    double ms;   /* the child's CPU time when sent */
    double a, b; /* EV_CROP: its pixels; EV_RATE: ms per pixel, the call's ms;
                    EV_PREP_DONE: the identity call's ms */
} event;

static int child_fd = -1;

static double cpu_ms(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0)
        return cli_now_ms();
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static void send_event(int kind, double a, double b)
{
    event e;
    ssize_t n;
    memset(&e, 0, sizeof e);
    e.kind = kind;
    e.ms = cpu_ms();
    e.a = a;
    e.b = b;
    do
        n = write(child_fd, &e, sizeof e);
    while (n < 0 && errno == EINTR);
    if (n != (ssize_t)sizeof e)
        _exit(1);   /* the parent is gone or stopped reading */
}

/* The places: where the --dry-run pilot puts crops of side 4, 2 or 1 by the
 * output's size. */
static int place_plan(size_t out_w, size_t out_h, size_t x0[], size_t y0[])
{
    const size_t total = out_w * out_h;
    const size_t s = total >= 1024 ? 4 : total >= 256 ? 2 : 1;
    return cli_pilot_crops(out_w, out_h, out_w < s ? out_w : s, out_h < s ? out_h : s, x0, y0);
}

/* One warp of w x h pixels at (x, y) of the output, its CPU time in *ms. */
static int timed_warp(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                      const wt_prefilter *filter, size_t x, size_t y, size_t w, size_t h,
                      const wt_warp_params *p, float *out, double *ms)
{
    wt_mapping crop;
    double t0;
    if (cli_crop_mapping(ctx, map, x, y, &crop) != WT_OK)
        return -1;
    t0 = cpu_ms();
    if (wt_warp(ctx, tex, &crop, filter, w, h, p, out, NULL) != WT_OK)
        return -1;
    *ms = cpu_ms() - t0;
    return 0;
}

/* One place: the first call, the call timed, the growing crop; EV_RATE. */
static int child_place(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                       const wt_prefilter *filter, size_t out_w, size_t out_h,
                       const wt_warp_params *p, size_t x0, size_t y0, float *out)
{
    double call, t, again;
    size_t side = 2, x = x0, y = y0, w, h;
    send_event(EV_FIRST, 0, 0);
    if (timed_warp(ctx, tex, map, filter, x0, y0, 1, 1, p, out, &t) != 0)
        return -1;
    send_event(EV_CALL, 0, 0);
    if (timed_warp(ctx, tex, map, filter, x0, y0, 1, 1, p, out, &call) != 0)
        return -1;
    for (;;) {
        /* the crop at the place, moved back inside the output as it grows */
        w = side < out_w ? side : out_w;
        h = side < out_h ? side : out_h;
        x = x0 + w <= out_w ? x0 : out_w - w;
        y = y0 + h <= out_h ? y0 : out_h - h;
        send_event(EV_CROP, (double)(w * h), call);
        if (timed_warp(ctx, tex, map, filter, x, y, w, h, p, out, &t) != 0)
            return -1;
        if (t - call >= fmax(PIXELS_MIN_MS, call / 4) || side >= CROP_MAX_SIDE ||
            (w == out_w && h == out_h))
            break;
        side *= 2;
    }
    if (t < RETIME_MS && w * h > 1) {
        send_event(EV_CROP, (double)(w * h), call);
        if (timed_warp(ctx, tex, map, filter, x, y, w, h, p, out, &again) != 0)
            return -1;
        t = fmin(t, again);
    }
    /* A crop of one pixel is all call, counted whole (an output that small
     * costs little either way). */
    send_event(EV_RATE, w * h > 1 ? fmax(t - call, 0) / (double)(w * h - 1) : t, call);
    return 0;
}

/* The child: each method's identity pixel, then its places, then EV_DONE. */
static void child_run(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                      const wt_prefilter *filter, size_t out_w, size_t out_h,
                      const wt_warp_params *params, const int *methods, int nmethods)
{
    static const double identity[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    float *out = malloc(CROP_MAX_SIDE * CROP_MAX_SIDE * 4 * sizeof *out);
    size_t x0[CLI_PILOT_CROPS], y0[CLI_PILOT_CROPS];
    const int n = place_plan(out_w, out_h, x0, y0);
    wt_warp_params p = *params;
    wt_mapping one;
    int k, m;
    p.threads = 1;
    p.backend = WT_BACKEND_CPU;
    p.error_map = NULL;
    p.progress = NULL;
    if (out == NULL || wt_mapping_homography(ctx, identity, &one) != WT_OK) {
        send_event(EV_FAILED, 0, 0);
        return;
    }
    for (m = 0; m < nmethods; ++m) {
        double t;
        p.method = (wt_method)methods[m];
        send_event(EV_PREP, 0, 0);
        if (timed_warp(ctx, tex, &one, filter, 0, 0, 1, 1, &p, out, &t) != 0) {
            send_event(EV_FAILED, 0, 0);
            return;
        }
        send_event(EV_PREP_DONE, t, 0);
        for (k = 0; k < n; ++k)
            if (child_place(ctx, tex, map, filter, out_w, out_h, &p, x0[k], y0[k], out) != 0) {
                send_event(EV_FAILED, 0, 0);
                return;
            }
    }
    free(out);
    send_event(EV_DONE, 0, 0);
}

/* The pilot dies with wavetex: killed (even by SIGKILL), its parent takes
 * the child with it; a parent that died before this call is seen by
 * getppid() no longer being it. Elsewhere the child ends at its next
 * event, when its write to the pipe fails. */
static void die_with_parent(pid_t parent)
{
#ifdef __linux__
    if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent)
        _exit(1);
#else
    (void)parent;
#endif
}

/* The parent's view of the pilot. */
typedef struct pilot_state {
    int places, nmethods, method, phase; /* phase: the last event's kind */
    double rate_sum[2], call_sum, allowance;
    int rates[2], calls;
    double phase_ms, crop_pixels, crop_call;
    double first_ms;  /* the running method's last first call, while it has no place timed */
    size_t timed;
} pilot_state;

/* The running step's time per pixel so far, at least (0 where it may still
 * be building or is the call's own). A crop counts only past twice the
 * call's time and PIXELS_MIN_MS: a crop's own call varies by a fraction
 * of a millisecond, which over the 3 pixels of a 2x2 crop would otherwise
 * read as a costly pixel. */
static double running_rate(const pilot_state *s, double now)
{
    const double e = now - s->phase_ms;
    if (s->phase == EV_FIRST || s->phase == EV_CALL)
        return fmax(e - s->allowance, 0);
    if (s->phase == EV_CROP)
        return fmax(e - 2 * s->crop_call - PIXELS_MIN_MS, 0) / fmax(s->crop_pixels - 1, 1);
    return 0;
}

/* The estimate, ms: `certain` counts the places not yet timed as free (a
 * lower bound of the complete pilot's estimate); else the mean over the
 * places timed so far, the running one included. */
static double estimate_ms(const pilot_state *s, double now, int certain, size_t total,
                          int threads)
{
    const double running = running_rate(s, now);
    double per_pixel = 0;
    int m;
    for (m = 0; m < s->nmethods; ++m) {
        const int here = m == s->method && running > 0;
        const double sum = s->rate_sum[m] + (here ? running : 0);
        const int n = s->rates[m] + here;
        if (n > 0)
            per_pixel += sum / (certain ? s->places : n);
    }
    return (s->calls ? s->call_sum / s->calls * s->nmethods : 0) +
           per_pixel * (double)total / (double)threads;
}

/* Whether the places timed put the warp under the limit, each method
 * having one; the last method's first call, a pixel with its call and
 * what it built (more than the pixel costs), stands for its place until
 * that is timed, so that an output of a few pixels of seconds each is not
 * piloted longer than it takes. */
static int under_by_places(pilot_state *s, size_t total, int threads, double limit_ms)
{
    const int last = s->nmethods - 1, phase = s->phase, provisional = s->rates[last] == 0;
    int under;
    if (provisional && (s->method != last || !(s->first_ms > 0)))
        return 0;
    if (provisional) {
        s->rate_sum[last] = s->first_ms;
        s->rates[last] = 1;
    }
    s->phase = EV_DONE;   /* the running step left out */
    under = estimate_ms(s, 0, 0, total, threads) <= limit_ms;
    s->phase = phase;
    if (provisional && under)
        s->timed += 1;
    if (provisional && !under) {
        s->rate_sum[last] = 0;
        s->rates[last] = 0;
    }
    return under;   /* when under, the pilot ends with the first call counted */
}

/* Reads one event if one is waiting: 1, 0 when none is, 2 for EV_DONE, -1
 * when the child failed or is gone. Its time becomes the running step's
 * start (and, where the parent reads the wall clock, `now`). */
static int take_event(int fd, pilot_state *s, double *start, double *now)
{
    struct pollfd pfd;
    event e;
    ssize_t got;
    int ready;
    pfd.fd = fd;
    pfd.events = POLLIN;
    do
        ready = poll(&pfd, 1, 0);
    while (ready < 0 && errno == EINTR);
    if (ready == 0)
        return 0;
    do
        got = read(fd, &e, sizeof e);
    while (got < 0 && errno == EINTR);
    if (got != (ssize_t)sizeof e || e.kind == EV_FAILED)
        return -1;   /* the child ended early or its warp failed: no estimate */
    if (e.kind == EV_DONE)
        return 2;
    if (*start == 0 && e.kind == EV_PREP_DONE)
        *start = e.ms;   /* the budget counts from the first place */
    if (e.kind == EV_PREP_DONE) {
        s->allowance = fmax(ALLOWANCE_MIN_MS, ALLOWANCE_FACTOR * e.a);
    } else if (e.kind == EV_CALL && s->rates[s->method] == 0) {
        s->first_ms = e.ms - s->phase_ms;
    } else if (e.kind == EV_CROP) {
        s->crop_pixels = e.a;
        s->crop_call = e.b;
    } else if (e.kind == EV_RATE) {
        s->rate_sum[s->method] += e.a;
        s->call_sum += e.b;
        s->calls++;
        s->timed += (size_t)s->crop_pixels;
        if (++s->rates[s->method] == s->places)
            s->method++;
        s->first_ms = 0;
    }
    s->phase = e.kind;
    s->phase_ms = e.ms;
    if (e.ms > *now)
        *now = e.ms;
    return 1;
}

int cli_work_bound(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                   const wt_prefilter *filter, size_t out_w, size_t out_h,
                   const wt_warp_params *params, const int *methods, int nmethods, int threads,
                   double limit_ms, cli_work *w)
{
    size_t x0[CLI_PILOT_CROPS], y0[CLI_PILOT_CROPS];
    const size_t total = out_w * out_h;
    pilot_state s;
    clockid_t clk;
    int have_clk, fds[2], status, end = 0;
    double start = 0, now = 0, wall0 = cli_now_ms();
    pid_t pid, parent;
    memset(w, 0, sizeof *w);
    memset(&s, 0, sizeof s);
    s.places = place_plan(out_w, out_h, x0, y0);
    s.nmethods = nmethods > 2 ? 2 : nmethods;
    s.phase = EV_PREP;
    w->limit_ms = limit_ms;
    w->threads = threads;
    w->nmethods = s.nmethods;
    w->total = total;
    w->planned = s.places * s.nmethods;
    fflush(NULL);   /* nothing buffered is written twice */
    parent = getpid();
    if (pipe(fds) != 0)
        return 0;
    pid = fork();
    if (pid < 0) {
        close(fds[0]);
        close(fds[1]);
        return 0;
    }
    if (pid == 0) {
        die_with_parent(parent);
        close(fds[0]);
        child_fd = fds[1];
        child_run(ctx, tex, map, filter, out_w, out_h, params, methods, s.nmethods);
        _exit(0);   /* no atexit handlers: they belong to the parent */
    }
    close(fds[1]);
    have_clk = clock_getcpuclockid(pid, &clk) == 0;
    while (end == 0) {
        struct pollfd pfd;
        struct timespec ts;
        /* The child's CPU time now (the parent's wall clock where it cannot
         * be read: an over-estimate of the running step's), then every
         * event sent before it: the running step is the last one's. */
        if (have_clk && clock_gettime(clk, &ts) == 0)
            now = (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
        else
            now = cli_now_ms() - wall0;
        while ((end = take_event(fds[0], &s, &start, &now)) == 1)
            ;
        if (end != 0)
            break;
        if (s.phase != EV_PREP &&
            (estimate_ms(&s, now, 1, total, threads) > limit_ms ||
             (start > 0 && now - start > PILOT_BUDGET_MS &&
              estimate_ms(&s, now, 0, total, threads) > limit_ms))) {
            w->stopped = 1;
            break;
        }
        if (start > 0 && now - start > PILOT_BUDGET_MS && under_by_places(&s, total, threads,
                                                                         limit_ms)) {
            w->partial = 1;   /* under the limit by the places timed */
            break;
        }
        pfd.fd = fds[0];
        pfd.events = POLLIN;
        if (poll(&pfd, 1, POLL_MS) < 0 && errno != EINTR)
            break;
    }
    w->complete = end == 2;
    if (w->partial)
        s.phase = EV_DONE;   /* the running step is not counted */
    close(fds[0]);
    if (!w->complete)
        kill(pid, SIGKILL);
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    if (!w->complete && !w->stopped && !w->partial)
        return 0;
    /* Stopped: the estimate the pilot stopped at, from the places timed and
     * the one running at its time so far (a lower bound where that counts). */
    w->lower = w->stopped && running_rate(&s, now) > 0;
    w->estimate_ms = estimate_ms(&s, now, 0, total, threads);
    w->pixel_ms = (w->estimate_ms - (s.calls ? s.call_sum / s.calls * s.nmethods : 0)) *
                  (double)threads / (double)total;
    w->places = s.rates[0] + s.rates[1] + (w->lower ? 1 : 0);
    w->timed = s.timed;
    w->pilot_ms = now - start;
    return 1;
}

int cli_work_limit(double *limit_ms)
{
    char buf[64];
    const char *env = cli_env("WAVETEX_WORK_LIMIT", buf, sizeof buf);
    double v;
    *limit_ms = CLI_WORK_LIMIT_MS;
    if (env == NULL)
        return 0;
    if (cli_parse_positive("WAVETEX_WORK_LIMIT", env, HUGE_VAL, 0, &v) != 0)
        return -1;
    *limit_ms = v * 1e3;
    return 0;
}

int cli_work_over(const cli_work *w)
{
    return w->stopped || w->estimate_ms > w->limit_ms;
}

void cli_work_describe(const cli_work *w, char *buf, size_t len)
{
    char est[64], lim[64], ran[64];
    int n;
    cli_format_duration(w->estimate_ms, est, sizeof est);
    cli_format_duration(w->limit_ms, lim, sizeof lim);
    cli_format_duration(w->pilot_ms, ran, sizeof ran);
    n = snprintf(buf, len, "%s%s for %zu pixel%s on %d thread%s (",
                 w->lower ? "more than " : w->stopped ? "about " : "", est, w->total,
                 w->total == 1 ? "" : "s", w->threads, w->threads == 1 ? "" : "s");
    if (n < 0 || (size_t)n >= len)
        return;
    if (w->partial)
        n += snprintf(buf + n, len - (size_t)n,
                      "%.3g ms per pixel on one thread, from %zu pilot pixels at %d of its %d "
                      "places, timed in the pilot's %s of CPU time", w->pixel_ms, w->timed,
                      w->places, w->planned, ran);
    else if (w->stopped)
        n += snprintf(buf + n, len - (size_t)n,
                      "%s%.3g ms per pixel on one thread: the pilot stopped past the limit "
                      "after %s of CPU time, %d of its %d places timed%s",
                      w->lower ? "at least " : "", w->pixel_ms, ran, w->places - w->lower,
                      w->planned, w->lower ? ", one more running" : "");
    else
        n += snprintf(buf + n, len - (size_t)n,
                      "%.3g ms per pixel on one thread, from %zu pilot pixels at %d place%s",
                      w->pixel_ms, w->timed, w->places, w->places == 1 ? "" : "s");
    if (n < 0 || (size_t)n >= len)
        return;
    snprintf(buf + n, len - (size_t)n, "); the limit without --force is %s", lim);
}
