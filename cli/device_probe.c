/* The OpenCL set-up tried first in a child process. Out of memory inside
 * the OpenCL stack, PoCL and LLVM end the process ("LLVM ERROR: out of
 * memory", an uncaught std::bad_alloc, a failed assertion of PoCL's):
 * outside this project's code, and no status comes back. So before the
 * command opens the device, a child opens it and builds the programs the
 * command will use on a tiny input; the command goes on to the device only
 * when the child ended normally (whatever its status: the command's own
 * set-up then reports a failure with the library's message). PoCL keeps
 * the programs it built in its on-disk cache, so the command's own build
 * is then a cache hit. A child killed by a signal is a device failure:
 * --fallback-cpu runs the C path, otherwise exit 1 naming the backend. */
#include "cli.h"

#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#if defined(__linux__)
#include <sys/prctl.h>
#endif

/* The probe's inputs: the smallest that take a level (12 x 12), and a
 * 16 x 16 texture warped to 4 x 4. */
#define PROBE_PLANE 12
#define PROBE_TEX 16
#define PROBE_OUT 4

static void probe_warp(wt_context *ctx, const cli_backend *b, wt_method method)
{
    static const double quarter[9] = { 0.25, 0, 0, 0, 0.25, 0, 0, 0, 1 };   /* 16 -> 4 */
    const int c = b->probe_channels >= 1 && b->probe_channels <= 4 ? b->probe_channels : 3;
    float texels[PROBE_TEX * PROBE_TEX * 4], out[PROBE_OUT * PROBE_OUT * 4];
    wt_texture *tex = NULL;
    wt_mapping map;
    wt_prefilter filter;
    wt_warp_params params;
    size_t i;
    for (i = 0; i < sizeof texels / sizeof texels[0]; ++i)
        texels[i] = (float)(i % 5) * 0.25f;
    if (wt_texture_create(ctx, texels, PROBE_TEX, PROBE_TEX, c, NULL, &tex) != WT_OK ||
        wt_mapping_homography(ctx, quarter, &map) != WT_OK) {
        wt_texture_free(tex);
        return;
    }
    wt_prefilter_defaults(&filter, WT_FILTER_GAUSSIAN);
    wt_warp_params_defaults(&params);
    params.method = method;
    params.backend = WT_BACKEND_OPENCL;
    params.threads = 1;
    params.merge_precision = b->probe_merge_precision;
    params.interp_device = b->probe_interp_device;
    (void)wt_warp(ctx, tex, &map, &filter, PROBE_OUT, PROBE_OUT, &params, out, NULL);
    wt_texture_free(tex);
}

/* In the child: the command's device set-up, in miniature. */
static void probe_child(const cli_backend *b)
{
    wt_context *ctx = NULL;
    wt_device_info dev;
    if (wt_context_create(&ctx) != WT_OK)
        return;
    if (wt_context_opencl(ctx) == WT_OK && wt_context_device(ctx, &dev) == WT_OK &&
        !(b->requested < 0 && b->host_over_cpu_device && strcmp(dev.type, "CPU") == 0)) {
        double plane[PROBE_PLANE * PROBE_PLANE];
        float fplane[PROBE_PLANE * PROBE_PLANE];
        memset(plane, 0, sizeof plane);
        memset(fplane, 0, sizeof fplane);
        if (b->probe & CLI_PROBE_DWT_FLOAT)
            (void)wt_dwt2d(ctx, WT_BACKEND_OPENCL, WT_PRECISION_FLOAT, WT_FORWARD, fplane,
                           PROBE_PLANE, PROBE_PLANE, 1);
        if ((b->probe & CLI_PROBE_DWT_DOUBLE) && dev.has_fp64)
            (void)wt_dwt2d(ctx, WT_BACKEND_OPENCL, WT_PRECISION_DOUBLE, WT_FORWARD, plane,
                           PROBE_PLANE, PROBE_PLANE, 1);
        if (b->probe & CLI_PROBE_INTERP)
            probe_warp(ctx, b, WT_METHOD_INTERP);
        if (b->probe & CLI_PROBE_MERGE)
            probe_warp(ctx, b, WT_METHOD_WAVELET);
    }
    wt_context_free(ctx);
}

/* The last line of what the child wrote, for the message: its runtime's
 * own word on why it stopped. */
static void last_line(char *text, size_t len, char *line, size_t cap)
{
    size_t end = len, start;
    while (end > 0 && (text[end - 1] == '\n' || text[end - 1] == '\r'))
        --end;
    start = end;
    while (start > 0 && text[start - 1] != '\n')
        --start;
    snprintf(line, cap, "%.*s", (int)(end - start), text + start);
}

int cli_device_probe(cli_backend *b)
{
    char tail[2048], line[512];
    size_t kept = 0;
    int fds[2], status;
    pid_t pid;
    b->probe_failure[0] = '\0';
    fflush(NULL);   /* nothing buffered is written twice */
    if (pipe(fds) != 0) {
        snprintf(b->probe_failure, sizeof b->probe_failure,
                 "the OpenCL set-up could not be tried in a child process: %s",
                 strerror(errno));
        return -1;
    }
    pid = fork();
    if (pid < 0) {
        snprintf(b->probe_failure, sizeof b->probe_failure,
                 "the OpenCL set-up could not be tried in a child process: %s",
                 strerror(errno));
        close(fds[0]);
        close(fds[1]);
        return -1;
    }
    if (pid == 0) {
#if defined(__linux__)
        prctl(PR_SET_PDEATHSIG, SIGKILL);   /* it dies with the command */
        if (getppid() == 1)
            _exit(0);
#endif
        /* Its stderr (the runtime's last words) goes to the parent. */
        close(fds[0]);
        if (dup2(fds[1], STDERR_FILENO) < 0)
            _exit(0);
        close(fds[1]);
        probe_child(b);
        _exit(0);   /* no atexit handlers: they belong to the parent */
    }
    close(fds[1]);
    for (;;) {
        char buf[512];
        const ssize_t got = read(fds[0], buf, sizeof buf);
        if (got < 0 && errno == EINTR)
            continue;
        if (got <= 0)
            break;
        /* keep the end: the last lines say why it stopped */
        if (kept + (size_t)got > sizeof tail) {
            const size_t drop = kept + (size_t)got - sizeof tail;
            memmove(tail, tail + drop, kept - drop);
            kept -= drop;
        }
        memcpy(tail + kept, buf, (size_t)got);
        kept += (size_t)got;
    }
    close(fds[0]);
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) {
            snprintf(b->probe_failure, sizeof b->probe_failure,
                     "the OpenCL set-up's child process was lost: %s", strerror(errno));
            return -1;
        }
    }
    if (!WIFSIGNALED(status))
        return 0;
    last_line(tail, kept, line, sizeof line);
    snprintf(b->probe_failure, sizeof b->probe_failure,
             "the OpenCL set-up (opening the device, building its programs), tried in a "
             "child process, was ended by signal %d (%s) inside the OpenCL runtime%s%s%s",
             WTERMSIG(status), strsignal(WTERMSIG(status)),
             line[0] != '\0' ? "; it said: \"" : "", line, line[0] != '\0' ? "\"" : "");
    return -1;
}
