/* warp's work bound: before a warp runs, a pilot in a child process times
 * a sample of its pixels, and the warp is refused (without --force) when
 * its estimate passes a limit. Every option's allowed range then finishes
 * within the limit or says so first: --radius 1024 or --tol 1e-300 are
 * refused in about a second instead of running for hours.
 *
 * The child warps up to 8 crops of at most 4x4 pixels spread over the
 * output (each through T(-x0, -y0) H, as the --dry-run pilot does), on the
 * C path with one thread; each crop is preceded by a 1x1 warp at its
 * corner, the call's own cost (and one pixel), taken off the crop's time.
 * The parent reads the times as they come: the estimate is the call's cost
 * plus the mean time per pixel times the output's pixels over the warp's
 * threads. It
 * stops the child as soon as the crops timed so far, and the time of the
 * one running, put that estimate past the limit (a lower bound: the crops
 * not yet run count as free). A child that cannot be started or whose warp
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
#include <unistd.h>

/* A 1x1 call slower than this is counted as a pixel beyond it (a call's own
 * cost is milliseconds; building a large texture's pyramid, seconds). */
#define CALL_ALLOWANCE_MS 30e3
/* Past the limit within the first crop, the pilot still runs this long for
 * a crop to finish, so that the estimate it names is measured. */
#define PATIENCE_MS 5e3

enum { EV_CALL, EV_CROP, EV_CROP_DONE, EV_DONE, EV_FAILED };
typedef struct event {
    int kind;
    double ms;
} event;

static int child_fd = -1;

static void send_event(int kind)
{
    event e;
    ssize_t n;
    memset(&e, 0, sizeof e);
    e.kind = kind;
    e.ms = cli_now_ms();
    do
        n = write(child_fd, &e, sizeof e);
    while (n < 0 && errno == EINTR);
    if (n != (ssize_t)sizeof e)
        _exit(1);   /* the parent is gone or stopped reading */
}

/* The crops: side 4, 2 or 1 by the output's size, where the --dry-run
 * pilot puts its crops. */
static int crop_plan(size_t out_w, size_t out_h, size_t x0[], size_t y0[], size_t *side_w,
                     size_t *side_h)
{
    const size_t total = out_w * out_h;
    const size_t s = total >= 1024 ? 4 : total >= 256 ? 2 : 1;
    *side_w = out_w < s ? out_w : s;
    *side_h = out_h < s ? out_h : s;
    return cli_pilot_crops(out_w, out_h, *side_w, *side_h, x0, y0);
}

/* The child: the crops by each method asked for, then EV_DONE. */
static void child_run(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                      const wt_prefilter *filter, size_t out_w, size_t out_h,
                      const wt_warp_params *params, const int *methods, int nmethods)
{
    float out[4 * 4 * 4];
    size_t x0[CLI_PILOT_CROPS], y0[CLI_PILOT_CROPS], cw, ch;
    const int n = crop_plan(out_w, out_h, x0, y0, &cw, &ch);
    wt_warp_params p = *params;
    int k, m;
    p.threads = 1;
    p.backend = WT_BACKEND_CPU;
    p.error_map = NULL;
    p.progress = NULL;
    for (m = 0; m < nmethods; ++m)
        for (k = 0; k < n; ++k) {
            wt_mapping crop;
            p.method = (wt_method)methods[m];
            send_event(EV_CALL);
            if (cli_crop_mapping(ctx, map, x0[k], y0[k], &crop) != WT_OK ||
                wt_warp(ctx, tex, &crop, filter, 1, 1, &p, out, NULL) != WT_OK) {
                send_event(EV_FAILED);
                return;
            }
            send_event(EV_CROP);
            if (wt_warp(ctx, tex, &crop, filter, cw, ch, &p, out, NULL) != WT_OK) {
                send_event(EV_FAILED);
                return;
            }
            send_event(EV_CROP_DONE);
        }
    send_event(EV_DONE);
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

/* A lower bound of the complete pilot's estimate, ms: `sum` is the time of
 * the pixels timed so far and `running` that of the crop in progress, of
 * the sample's `sample` pixels (times each method; each crop's pixels less
 * the one its 1x1 call paid for); the others count 0. */
static double lower_bound_ms(double sum, double running, size_t sample, size_t total,
                             int threads)
{
    return (sum + running) / (double)sample * (double)total / (double)threads;
}

int cli_work_bound(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                   const wt_prefilter *filter, size_t out_w, size_t out_h,
                   const wt_warp_params *params, const int *methods, int nmethods, int threads,
                   double limit_ms, cli_work *w)
{
    size_t x0[CLI_PILOT_CROPS], y0[CLI_PILOT_CROPS], cw, ch;
    const int crops = crop_plan(out_w, out_h, x0, y0, &cw, &ch);
    /* A crop's time less its 1x1 call's is that of its other pixels; a crop
     * of one pixel is all call, counted whole (an output that small costs
     * little either way). */
    const size_t per_crop = cw * ch > 1 ? cw * ch - 1 : 1;
    const size_t sample = (size_t)crops * per_crop * (size_t)nmethods, total = out_w * out_h;
    double sum = 0, running = 0, call_ms = 0, calls = 0, t_crop = 0, t_call = 0, t_start;
    int ncalls = 0;
    int fds[2], phase = 0, status;   /* phase: 0 none, 1 in a 1x1 call, 2 in a crop */
    pid_t pid, parent;
    memset(w, 0, sizeof *w);
    w->limit_ms = limit_ms;
    w->threads = threads;
    w->nmethods = nmethods;
    w->total = total;
    w->sample = sample;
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
        child_run(ctx, tex, map, filter, out_w, out_h, params, methods, nmethods);
        _exit(0);   /* no atexit handlers: they belong to the parent */
    }
    close(fds[1]);
    t_start = cli_now_ms();
    for (;;) {
        double now = cli_now_ms(), wait_ms;
        struct pollfd pfd;
        event e;
        ssize_t got;
        int ready;
        running = 0;
        if (phase == 1 && now - t_call > CALL_ALLOWANCE_MS)
            running = now - t_call - CALL_ALLOWANCE_MS;
        else if (phase == 2)
            running = now - t_crop - (cw * ch > 1 ? call_ms : 0);
        if (running < 0)
            running = 0;
        if (lower_bound_ms(sum, running, sample, total, threads) > limit_ms &&
            (w->timed > 0 || now - t_start > PATIENCE_MS)) {
            w->stopped = 1;
            break;
        }
        /* wake when the crop running would pass the limit, at most each 0.1 s */
        wait_ms = limit_ms * (double)threads * (double)sample / (double)total - sum - running;
        wait_ms = wait_ms < 1 ? 1 : wait_ms > 100 ? 100 : wait_ms;
        pfd.fd = fds[0];
        pfd.events = POLLIN;
        ready = poll(&pfd, 1, (int)ceil(wait_ms));
        if (ready < 0 && errno == EINTR)
            continue;
        if (ready <= 0) {
            if (ready < 0)
                break;
            continue;
        }
        got = read(fds[0], &e, sizeof e);
        if (got < 0 && errno == EINTR)
            continue;
        if (got != (ssize_t)sizeof e || e.kind == EV_FAILED)
            break;   /* the child ended early or its warp failed: no estimate */
        if (e.kind == EV_DONE) {
            w->complete = 1;
            break;
        }
        if (e.kind == EV_CALL) {
            phase = 1;
            t_call = e.ms;
        } else if (e.kind == EV_CROP) {
            phase = 2;
            call_ms = e.ms - t_call;
            calls += call_ms;
            ncalls++;
            t_crop = e.ms;
        } else {
            double dt = e.ms - t_crop - (cw * ch > 1 ? call_ms : 0);
            sum += dt > 0 ? dt : 0;
            w->timed += per_crop;
            phase = 0;
        }
    }
    close(fds[0]);
    if (!w->complete)
        kill(pid, SIGKILL);
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    /* Per pixel (all methods): the mean of the crops timed, the one stopped
     * counted at its time so far (within the first crop, that alone: a
     * lower bound of that crop's, w->lower). The estimate is that for every
     * pixel; a stopped pilot is past the limit whatever the mean says. */
    if (w->complete || w->stopped) {
        const double n = (double)w->timed + (w->stopped ? (double)per_crop : 0);
        w->lower = w->timed == 0;
        w->crop_pixels = per_crop;
        w->pilot_ms = cli_now_ms() - t_start;
        w->pixel_ms = (sum + (w->stopped ? running : 0)) / n * (double)nmethods;
        /* the call's own cost once per method, then the pixels */
        w->estimate_ms = (ncalls ? calls / ncalls * (double)nmethods : 0) +
                         w->pixel_ms * (double)total / (double)threads;
        return 1;
    }
    return 0;
}

int cli_work_limit(double *limit_ms)
{
    const char *env = getenv("WAVETEX_WORK_LIMIT");
    double v;
    *limit_ms = CLI_WORK_LIMIT_MS;
    if (env == NULL || *env == '\0')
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
    if (w->lower)
        n += snprintf(buf + n, len - (size_t)n,
                      "at least %.3g ms per pixel on one thread: the pilot's first crop of %zu "
                      "pixels had not finished after %s", w->pixel_ms, w->crop_pixels, ran);
    else
        n += snprintf(buf + n, len - (size_t)n, "%.3g ms per pixel on one thread, from %zu "
                      "pilot pixels%s", w->pixel_ms, w->timed,
                      w->stopped ? ", the pilot stopped once they passed the limit" : "");
    if (n < 0 || (size_t)n >= len)
        return;
    snprintf(buf + n, len - (size_t)n, "); the limit without --force is %s", lim);
}
