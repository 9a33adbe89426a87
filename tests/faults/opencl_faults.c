/* The OpenCL fault sweep (docs/reliability.md): every OpenCL call of a
 * small device scene that a device can fail at run time is made to fail
 * in turn, N = 1, 2, ... until the scene makes fewer than N, in three ways:
 *
 *   resources  the Nth call alone fails as an exhausted device does:
 *              CL_MEM_OBJECT_ALLOCATION_FAILURE from clCreateBuffer, else
 *              CL_OUT_OF_RESOURCES (CL_OUT_OF_HOST_MEMORY where that is the
 *              call's only exhaustion code);
 *   too-large  the Nth clCreateBuffer is a buffer too large for the device
 *              (CL_INVALID_BUFFER_SIZE, what a size past
 *              CL_DEVICE_MAX_MEM_ALLOC_SIZE gives);
 *   lost       from the Nth queue call on, every call on the queue fails
 *              with CL_INVALID_COMMAND_QUEUE, as after the queue was
 *              released under the pipeline: a lost queue stays lost.
 *
 * Each run must end every step in WT_OK or a known status with a message
 * on the context, never a crash; an image that comes back WT_OK must be
 * the fault-free run's (to 1e-5: a step that fell back to the C path gives
 * its image, equal to rounding); every buffer, kernel, event and program
 * the library created must be released by wt_context_free (the counts
 * below); and after a 'resources' or 'too-large' fault the same context
 * must warp again on the device, fault-free, to the same image (a
 * transient fault leaves nothing broken).
 *
 * Built against the static library with the linker's --wrap for the calls
 * (make opencl-faults); it needs an OpenCL device and says so, exit 77,
 * where there is none. */
#include "wavetex.h"

#include <CL/cl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- The fault plan and the object counts. */
enum { MODE_RESOURCES, MODE_TOO_LARGE, MODE_LOST };
static const char *const mode_name[] = { "resources", "too-large", "lost" };

static int mode = MODE_RESOURCES;
static long armed_at = 0;   /* 0: off; -1: count only; else the call to fail */
static long counted = 0;
static int failed = 0, lost = 0;
static long live_buffers = 0, live_kernels = 0, live_events = 0, live_programs = 0;

/* One call that may fail: queue calls become sticky failures in 'lost'
 * mode, buffers only count in 'too-large' mode. */
static int fail_now(int is_queue_call, int is_buffer)
{
    if (lost && is_queue_call)
        return 1;
    if (armed_at == 0 || (mode == MODE_TOO_LARGE && !is_buffer) ||
        (mode == MODE_LOST && !is_queue_call))
        return 0;
    if (++counted == armed_at) {
        failed = 1;
        if (mode == MODE_LOST)
            lost = 1;
        return 1;
    }
    return 0;
}

static cl_int queue_error(void)
{
    return mode == MODE_LOST ? CL_INVALID_COMMAND_QUEUE : CL_OUT_OF_RESOURCES;
}

/* ---- The wrapped calls (the linker's --wrap sends the library here). */
#define REAL(name) __real_##name
#define WRAP(name) __wrap_##name

cl_mem REAL(clCreateBuffer)(cl_context, cl_mem_flags, size_t, void *, cl_int *);
cl_mem WRAP(clCreateBuffer)(cl_context, cl_mem_flags, size_t, void *, cl_int *);
cl_mem WRAP(clCreateBuffer)(cl_context c, cl_mem_flags f, size_t n, void *host, cl_int *err)
{
    cl_mem m;
    if (fail_now(0, 1)) {
        if (err)
            *err = mode == MODE_TOO_LARGE ? CL_INVALID_BUFFER_SIZE
                                          : CL_MEM_OBJECT_ALLOCATION_FAILURE;
        return NULL;
    }
    m = REAL(clCreateBuffer)(c, f, n, host, err);
    if (m)
        live_buffers++;
    return m;
}

cl_int REAL(clReleaseMemObject)(cl_mem);
cl_int WRAP(clReleaseMemObject)(cl_mem);
cl_int WRAP(clReleaseMemObject)(cl_mem m)
{
    live_buffers--;
    return REAL(clReleaseMemObject)(m);
}

cl_kernel REAL(clCreateKernel)(cl_program, const char *, cl_int *);
cl_kernel WRAP(clCreateKernel)(cl_program, const char *, cl_int *);
cl_kernel WRAP(clCreateKernel)(cl_program p, const char *name, cl_int *err)
{
    cl_kernel k;
    if (fail_now(0, 0)) {
        if (err)
            *err = CL_OUT_OF_HOST_MEMORY;
        return NULL;
    }
    k = REAL(clCreateKernel)(p, name, err);
    if (k)
        live_kernels++;
    return k;
}

cl_int REAL(clReleaseKernel)(cl_kernel);
cl_int WRAP(clReleaseKernel)(cl_kernel);
cl_int WRAP(clReleaseKernel)(cl_kernel k)
{
    live_kernels--;
    return REAL(clReleaseKernel)(k);
}

cl_int REAL(clBuildProgram)(cl_program, cl_uint, const cl_device_id *, const char *,
                            void (*)(cl_program, void *), void *);
cl_int WRAP(clBuildProgram)(cl_program, cl_uint, const cl_device_id *, const char *,
                            void (*)(cl_program, void *), void *);
cl_int WRAP(clBuildProgram)(cl_program p, cl_uint n, const cl_device_id *d, const char *o,
                            void (*notify)(cl_program, void *), void *user)
{
    if (fail_now(0, 0))
        return CL_OUT_OF_RESOURCES;
    return REAL(clBuildProgram)(p, n, d, o, notify, user);
}

cl_program REAL(clCreateProgramWithSource)(cl_context, cl_uint, const char **, const size_t *,
                                           cl_int *);
cl_program WRAP(clCreateProgramWithSource)(cl_context, cl_uint, const char **, const size_t *,
                                           cl_int *);
cl_program WRAP(clCreateProgramWithSource)(cl_context c, cl_uint n, const char **s,
                                           const size_t *len, cl_int *err)
{
    cl_program p;
    if (fail_now(0, 0)) {
        if (err)
            *err = CL_OUT_OF_HOST_MEMORY;
        return NULL;
    }
    p = REAL(clCreateProgramWithSource)(c, n, s, len, err);
    if (p)
        live_programs++;
    return p;
}

cl_int REAL(clReleaseProgram)(cl_program);
cl_int WRAP(clReleaseProgram)(cl_program);
cl_int WRAP(clReleaseProgram)(cl_program p)
{
    live_programs--;
    return REAL(clReleaseProgram)(p);
}

cl_int REAL(clReleaseEvent)(cl_event);
cl_int WRAP(clReleaseEvent)(cl_event);
cl_int WRAP(clReleaseEvent)(cl_event e)
{
    live_events--;
    return REAL(clReleaseEvent)(e);
}

/* An enqueue that succeeded and returned an event holds one more. */
static void count_event(cl_int err, cl_event *ev)
{
    if (err == CL_SUCCESS && ev && *ev)
        live_events++;
}

cl_int REAL(clEnqueueWriteBuffer)(cl_command_queue, cl_mem, cl_bool, size_t, size_t,
                                  const void *, cl_uint, const cl_event *, cl_event *);
cl_int WRAP(clEnqueueWriteBuffer)(cl_command_queue, cl_mem, cl_bool, size_t, size_t,
                                  const void *, cl_uint, const cl_event *, cl_event *);
cl_int WRAP(clEnqueueWriteBuffer)(cl_command_queue q, cl_mem m, cl_bool b, size_t off, size_t n,
                                  const void *p, cl_uint nw, const cl_event *w, cl_event *ev)
{
    cl_int err;
    if (fail_now(1, 0))
        return queue_error();
    err = REAL(clEnqueueWriteBuffer)(q, m, b, off, n, p, nw, w, ev);
    count_event(err, ev);
    return err;
}

cl_int REAL(clEnqueueReadBuffer)(cl_command_queue, cl_mem, cl_bool, size_t, size_t, void *,
                                 cl_uint, const cl_event *, cl_event *);
cl_int WRAP(clEnqueueReadBuffer)(cl_command_queue, cl_mem, cl_bool, size_t, size_t, void *,
                                 cl_uint, const cl_event *, cl_event *);
cl_int WRAP(clEnqueueReadBuffer)(cl_command_queue q, cl_mem m, cl_bool b, size_t off, size_t n,
                                 void *p, cl_uint nw, const cl_event *w, cl_event *ev)
{
    cl_int err;
    if (fail_now(1, 0))
        return queue_error();
    err = REAL(clEnqueueReadBuffer)(q, m, b, off, n, p, nw, w, ev);
    count_event(err, ev);
    return err;
}

cl_int REAL(clEnqueueNDRangeKernel)(cl_command_queue, cl_kernel, cl_uint, const size_t *,
                                    const size_t *, const size_t *, cl_uint, const cl_event *,
                                    cl_event *);
cl_int WRAP(clEnqueueNDRangeKernel)(cl_command_queue, cl_kernel, cl_uint, const size_t *,
                                    const size_t *, const size_t *, cl_uint, const cl_event *,
                                    cl_event *);
cl_int WRAP(clEnqueueNDRangeKernel)(cl_command_queue q, cl_kernel k, cl_uint dim,
                                    const size_t *off, const size_t *global, const size_t *local,
                                    cl_uint nw, const cl_event *w, cl_event *ev)
{
    cl_int err;
    if (fail_now(1, 0))
        return queue_error();
    err = REAL(clEnqueueNDRangeKernel)(q, k, dim, off, global, local, nw, w, ev);
    count_event(err, ev);
    return err;
}

cl_int REAL(clFinish)(cl_command_queue);
cl_int WRAP(clFinish)(cl_command_queue);
cl_int WRAP(clFinish)(cl_command_queue q)
{
    if (fail_now(1, 0)) {
        REAL(clFinish)(q);   /* what was enqueued still ends before its buffers go */
        return queue_error();
    }
    return REAL(clFinish)(q);
}

cl_int REAL(clFlush)(cl_command_queue);
cl_int WRAP(clFlush)(cl_command_queue);
cl_int WRAP(clFlush)(cl_command_queue q)
{
    if (fail_now(1, 0))
        return queue_error();
    return REAL(clFlush)(q);
}

cl_int REAL(clWaitForEvents)(cl_uint, const cl_event *);
cl_int WRAP(clWaitForEvents)(cl_uint, const cl_event *);
cl_int WRAP(clWaitForEvents)(cl_uint n, const cl_event *e)
{
    if (fail_now(1, 0)) {
        REAL(clWaitForEvents)(n, e);
        return queue_error();
    }
    return REAL(clWaitForEvents)(n, e);
}

/* ---- The scene. */
enum { W = 24, H = 16, C = 3, OW = 6, OH = 5, NSTEPS = 5 };

typedef struct results {
    float warp[NSTEPS][OW * OH * C];
    double plane[W * H];
    int ok[NSTEPS + 1];
} results;

static results reference;

/* A step's status: OK, or a known status with a message. Returns 1 when it
 * failed. */
static int step_failed(wt_context *ctx, wt_status st, const char *what, long n)
{
    if (st == WT_OK)
        return 0;
    if ((int)st < 0 || st >= WT_STATUS_COUNT) {
        fprintf(stderr, "opencl-faults: %s %ld: %s gave an unknown status %d\n", mode_name[mode],
                n, what, (int)st);
        exit(1);
    }
    if (!wt_context_errmsg(ctx)[0]) {
        fprintf(stderr, "opencl-faults: %s %ld: %s failed (%s) with no message\n",
                mode_name[mode], n, what, wt_status_name(st));
        exit(1);
    }
    if (!failed) {
        fprintf(stderr, "opencl-faults: %s %ld: %s failed (%s: %s) with no call failed\n",
                mode_name[mode], n, what, wt_status_name(st), wt_context_errmsg(ctx));
        exit(1);
    }
    return 1;
}

static void compare(const float *a, const float *b, size_t count, const char *what, long n)
{
    size_t i;
    for (i = 0; i < count; i++)
        if (!(fabs((double)a[i] - (double)b[i]) <= 1e-5)) {
            fprintf(stderr, "opencl-faults: %s %ld: %s value %zu is %.9g, fault-free %.9g\n",
                    mode_name[mode], n, what, i, (double)a[i], (double)b[i]);
            exit(1);
        }
}

/* The device warps of the scene on tex: wavelet (device merge), interp
 * (device sampling, then device merge), wavelet with float merge, EWA on
 * the C path (a context that had a device fault still serves it). */
static void warps(wt_context *ctx, const wt_texture *tex, results *r, long n, int check)
{
    static const double hom[9] = { 0.3, 0.08, 1, -0.05, 0.28, 2, 0.004, 0.002, 1 };
    static const char *const what[NSTEPS] = { "wavelet warp", "interp warp (sample)",
                                              "interp warp (merge)", "wavelet warp (float)",
                                              "ewa warp (C path)" };
    wt_mapping map;
    wt_prefilter f;
    wt_warp_params p;
    int s;
    if (wt_mapping_homography(ctx, hom, &map) != WT_OK) {
        fprintf(stderr, "opencl-faults: the scene's homography was refused\n");
        exit(1);
    }
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    for (s = 0; s < NSTEPS; s++) {
        wt_status st;
        wt_warp_params_defaults(&p);
        p.threads = 1;
        p.backend = WT_BACKEND_OPENCL;
        p.method = s == 0 || s == 3 ? WT_METHOD_WAVELET : s == 4 ? WT_METHOD_EWA
                                                                 : WT_METHOD_INTERP;
        p.interp_device = s == 2 ? WT_INTERP_DEVICE_MERGE : WT_INTERP_DEVICE_SAMPLE;
        if (s == 3)
            p.merge_precision = WT_PRECISION_FLOAT;
        if (s == 4)
            p.backend = WT_BACKEND_CPU;
        st = wt_warp(ctx, tex, &map, &f, OW, OH, &p, r->warp[s], NULL);
        r->ok[s] = !step_failed(ctx, st, what[s], n);
        if (r->ok[s] && check)
            compare(r->warp[s], reference.warp[s], OW * OH * C, what[s], n);
        if (s == 4 && !r->ok[s]) {
            fprintf(stderr, "opencl-faults: %s %ld: the C path failed after a device fault: %s\n",
                    mode_name[mode], n, wt_context_errmsg(ctx));
            exit(1);
        }
    }
}

/* Returns 1 when the scene could not open a device (the first run only). */
static int scene(long n, int check)
{
    float px[W * H * C];
    wt_context *ctx = NULL;
    wt_texture *tex = NULL;
    wt_texture_params tp;
    results *r = calloc(1, sizeof *r);
    int transient = mode != MODE_LOST, i;
    wt_status st;
    if (!r) {
        fprintf(stderr, "opencl-faults: out of memory\n");
        exit(1);
    }
    for (i = 0; i < W * H * C; i++)
        px[i] = (float)((i * 37 % 101) / 100.0);
    for (i = 0; i < W * H; i++)
        r->plane[i] = (double)(i % 13) - 6;
    if (wt_context_create(&ctx) != WT_OK) {
        fprintf(stderr, "opencl-faults: wt_context_create failed\n");
        exit(1);
    }
    st = wt_context_opencl(ctx);   /* no call wrapped here fails: the device opens */
    if (st != WT_OK) {
        if (!check) {
            wt_context_free(ctx);
            free(r);
            return 1;
        }
        fprintf(stderr, "opencl-faults: the device did not open: %s\n", wt_context_errmsg(ctx));
        exit(1);
    }
    wt_texture_params_defaults(&tp);
    tp.backend = WT_BACKEND_OPENCL;   /* the decomposition on the device, now */
    st = wt_texture_create(ctx, px, W, H, C, &tp, &tex);
    if (!step_failed(ctx, st, "wt_texture_create (device decomposition)", n)) {
        warps(ctx, tex, r, n, check);
        if (check && transient && failed) {
            /* the fault has passed: the same context warps on the device again */
            long was = armed_at;
            armed_at = 0;
            warps(ctx, tex, r, n, 1);
            for (i = 0; i < NSTEPS; i++)
                if (!r->ok[i]) {
                    fprintf(stderr, "opencl-faults: %s %ld: step %d failed after the fault "
                            "had passed: %s\n", mode_name[mode], n, i, wt_context_errmsg(ctx));
                    exit(1);
                }
            armed_at = was;
        }
        wt_texture_free(tex);
    }
    st = wt_dwt2d(ctx, WT_BACKEND_OPENCL, WT_PRECISION_DOUBLE, WT_FORWARD, r->plane, W, H,
                  WT_LEVELS_MAX);
    r->ok[NSTEPS] = !step_failed(ctx, st, "wt_dwt2d (device)", n);
    if (check && r->ok[NSTEPS])
        for (i = 0; i < W * H; i++)
            if (!(fabs(r->plane[i] - reference.plane[i]) <= 1e-9 * (1 + fabs(reference.plane[i])))) {
                fprintf(stderr, "opencl-faults: %s %ld: dwt coefficient %d is %.17g, "
                        "fault-free %.17g\n", mode_name[mode], n, i, r->plane[i],
                        reference.plane[i]);
                exit(1);
            }
    wt_context_free(ctx);
    if (!check)
        reference = *r;
    free(r);
    if (live_buffers || live_kernels || live_events || live_programs) {
        fprintf(stderr, "opencl-faults: %s %ld: left after wt_context_free: %ld buffers, "
                "%ld kernels, %ld events, %ld programs\n", mode_name[mode], n, live_buffers,
                live_kernels, live_events, live_programs);
        exit(1);
    }
    return 0;
}

int main(void)
{
    long total[3], n, runs = 0;
    int m;
    /* the fault-free scene: the reference images, and whether there is a device */
    if (scene(0, 0)) {
        printf("opencl-faults: no OpenCL device; nothing to sweep\n");
        return 77;
    }
    for (m = 0; m < 3; m++) {
        mode = m;
        armed_at = -1;   /* count, never fail */
        counted = 0;
        lost = failed = 0;
        scene(0, 1);
        total[m] = counted;
        for (n = 1; n <= total[m]; n++) {
            armed_at = n;
            counted = 0;
            lost = failed = 0;
            scene(n, 1);
            armed_at = 0;
            lost = 0;
            if (!failed) {
                fprintf(stderr, "opencl-faults: %s %ld was never reached (%ld calls)\n",
                        mode_name[m], n, total[m]);
                return 1;
            }
            runs++;
        }
    }
    printf("opencl-faults: %ld runs (%ld calls failed as an exhausted device, %ld buffers too "
           "large, the queue lost at each of %ld calls): every step ended in a clean status, "
           "images that came back were the fault-free ones, every OpenCL object was released, "
           "and after a transient fault the context warped on the device again\n",
           runs, total[0], total[1], total[2]);
    return 0;
}
