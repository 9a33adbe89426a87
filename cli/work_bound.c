/* warp's work bound: before a warp runs, a pilot in a child process times
 * a sample of its pixels one by one, and the warp is refused (without
 * --force) when its estimate passes a limit. Every option's allowed range
 * then finishes within the limit or says so first: --radius 1024 or
 * --tol 1e-300 are refused in about a second instead of running for hours.
 *
 * The child warps up to 8 crops spread over the output (each through
 * T(-x0, -y0) H, as the --dry-run pilot does), on the C path with one
 * thread and one pixel per tile, so that the library's progress callback
 * marks the end of every pixel; each crop is preceded by a 1x1 warp at its
 * corner, the call's own cost, taken off its first pixel. The parent reads
 * the times as they come: the estimate is the mean per sampled pixel times
 * the output's pixels, divided by the warp's threads. It stops the child as
 * soon as even the pixels timed so far (and the one running) put that
 * estimate past the limit; a child that cannot be started or whose warp
 * fails leaves the decision to the warp itself. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

/* A 1x1 call slower than this is counted as a pixel beyond it (a call's own
 * cost is milliseconds; building a large texture's pyramid, seconds). */
#define CALL_ALLOWANCE_MS 30e3

enum { EV_CALL, EV_CROP, EV_PIXEL, EV_DONE, EV_FAILED };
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

static void pixel_done(void *user, double fraction)
{
    (void)user;
    (void)fraction;
    send_event(EV_PIXEL);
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
    p.tile_pixels = 1;
    p.backend = WT_BACKEND_CPU;
    p.error_map = NULL;
    for (m = 0; m < nmethods; ++m)
        for (k = 0; k < n; ++k) {
            wt_mapping crop;
            p.method = (wt_method)methods[m];
            p.progress = NULL;
            send_event(EV_CALL);
            if (cli_crop_mapping(ctx, map, x0[k], y0[k], &crop) != WT_OK ||
                wt_warp(ctx, tex, &crop, filter, 1, 1, &p, out, NULL) != WT_OK) {
                send_event(EV_FAILED);
                return;
            }
            p.progress = pixel_done;
            send_event(EV_CROP);
            if (wt_warp(ctx, tex, &crop, filter, cw, ch, &p, out, NULL) != WT_OK) {
                send_event(EV_FAILED);
                return;
            }
        }
    send_event(EV_DONE);
}

/* A lower bound of the complete pilot's estimate, ms: `sum` is the time of
 * the pixels timed so far and `running` that of the one in progress, of the
 * sample's `sample` pixels (times each method); the others count 0. */
static double lower_bound_ms(double sum, double running, size_t sample, int nmethods,
                             size_t total, int threads)
{
    return (sum + running) / (double)(sample * (size_t)nmethods) * (double)nmethods *
           (double)total / (double)threads;
}

int cli_work_bound(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                   const wt_prefilter *filter, size_t out_w, size_t out_h,
                   const wt_warp_params *params, const int *methods, int nmethods, int threads,
                   double limit_ms, cli_work *w)
{
    size_t x0[CLI_PILOT_CROPS], y0[CLI_PILOT_CROPS], cw, ch;
    const int crops = crop_plan(out_w, out_h, x0, y0, &cw, &ch);
    const size_t sample = (size_t)crops * cw * ch, total = out_w * out_h;
    double sum = 0, running = 0, call_ms = 0, t_prev = 0, t_call = 0;
    int fds[2], in_call = 0, first_pixel = 0, status;
    pid_t pid;
    memset(w, 0, sizeof *w);
    w->limit_ms = limit_ms;
    w->threads = threads;
    w->nmethods = nmethods;
    w->total = total;
    w->sample = sample * (size_t)nmethods;
    fflush(NULL);   /* nothing buffered is written twice */
    if (pipe(fds) != 0)
        return 0;
    pid = fork();
    if (pid < 0) {
        close(fds[0]);
        close(fds[1]);
        return 0;
    }
    if (pid == 0) {
        close(fds[0]);
        child_fd = fds[1];
        child_run(ctx, tex, map, filter, out_w, out_h, params, methods, nmethods);
        _exit(0);   /* no atexit handlers: they belong to the parent */
    }
    close(fds[1]);
    for (;;) {
        double now = cli_now_ms(), wait_ms;
        struct pollfd pfd;
        event e;
        ssize_t got;
        int ready;
        running = 0;
        if (in_call && now - t_call > CALL_ALLOWANCE_MS)
            running = now - t_call - CALL_ALLOWANCE_MS;
        else if (!in_call && t_prev > 0)
            running = now - t_prev - (first_pixel ? call_ms : 0);
        if (running < 0)
            running = 0;
        if (lower_bound_ms(sum, running, sample, nmethods, total, threads) > limit_ms) {
            w->stopped = 1;
            break;
        }
        /* wake when the pixel running would pass the limit, at most each second */
        wait_ms = limit_ms * (double)threads * (double)sample / (double)total - sum - running;
        wait_ms = wait_ms < 1 ? 1 : wait_ms > 1000 ? 1000 : wait_ms;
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
            in_call = 1;
            t_call = e.ms;
        } else if (e.kind == EV_CROP) {
            in_call = 0;
            call_ms = e.ms - t_call;
            t_prev = e.ms;
            first_pixel = 1;
        } else {
            double dt = e.ms - t_prev - (first_pixel ? call_ms : 0);
            sum += dt > 0 ? dt : 0;
            w->timed++;
            t_prev = e.ms;
            first_pixel = 0;
        }
    }
    close(fds[0]);
    if (!w->complete)
        kill(pid, SIGKILL);
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    /* Per pixel (all methods): the mean of those timed, the one stopped
     * counted at its time so far; the estimate is that for every pixel. */
    if (w->complete || w->stopped) {
        const double n = (double)w->timed + (running > 0 ? 1 : 0);
        w->pixel_ms = n > 0 ? (sum + running) / n * (double)nmethods : 0;
        w->estimate_ms = w->pixel_ms * (double)total / (double)threads;
        if (w->stopped && w->estimate_ms < limit_ms)
            w->estimate_ms = limit_ms;   /* the lower bound is past it */
        return 1;
    }
    return 0;
}

void cli_work_describe(const cli_work *w, char *buf, size_t len)
{
    char est[64], lim[64];
    cli_format_duration(w->estimate_ms, est, sizeof est);
    cli_format_duration(w->limit_ms, lim, sizeof lim);
    snprintf(buf, len,
             "%s%s for %zu pixel%s on %d thread%s (%.3g ms per pixel on one thread, from %zu "
             "of %zu pilot pixel time%s%s); the limit without --force is %s",
             w->stopped ? "about " : "", est, w->total, w->total == 1 ? "" : "s", w->threads,
             w->threads == 1 ? "" : "s", w->pixel_ms, w->timed, w->sample,
             w->sample == 1 ? "" : "s",
             w->stopped ? ", the pilot stopped when those passed the limit" : "", lim);
}
