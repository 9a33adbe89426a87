/* Portability check: on every OpenCL platform and device present, builds
 * every embedded kernel with "-cl-std=CL1.2 -Werror", then runs the lifting
 * transform (forward and inverse) and the merge against the C reference on
 * small, odd and non-power-of-two inputs, with several work-group sizes, in
 * float and, where the device has it, double.
 *
 * Prints the devices first, one summary line per (device, kernel,
 * precision), and "portability: N devices, M cases, K failures" last. Exit
 * status 0 only when nothing failed and at least one device ran. Without any
 * OpenCL device: a notice and 0, except under CI=true (1), as
 * tests/oclgrind.sh does.
 *
 * WAVETEX_TEST_SMALL=1: fewer sizes and work-group sizes, so that the run
 * under Oclgrind (tests/oclgrind.sh) stays within a couple of minutes.
 * WAVETEX_TEST_OCLGRIND=1: a fresh cl_context for every device call (see
 * fresh_contexts in tests/test_opencl.c for the Oclgrind behaviour). */
#include "portability.h"

#include "common/context.h"
#include "methods/interp.h"
#include "opencl/kernel_sources.h"
#include "opencl/device.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Failure details printed per tally; the summary line counts the rest. */
#define PORT_SHOWN_MAX 8

static int total_cases, total_failures;

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int env_flag(const char *name)
{
    const char *v = getenv(name);
    return v && *v && strcmp(v, "0") != 0;
}

const char *port_precision_name(wt_precision p)
{
    return p == WT_PRECISION_DOUBLE ? "double" : "float";
}

void port_tally_init(port_tally *t, const char *fmt, ...)
{
    va_list ap;
    memset(t, 0, sizeof *t);
    va_start(ap, fmt);
    vsnprintf(t->what, sizeof t->what, fmt, ap);
    va_end(ap);
}

void port_case(port_tally *t, int ok, double err, const char *fmt, ...)
{
    t->cases++;
    /* NaN counts as the worst error seen. */
    if (err > t->max_err || err != err)
        t->max_err = err;
    if (ok)
        return;
    t->failures++;
    if (t->shown < PORT_SHOWN_MAX) {
        va_list ap;
        printf("  FAIL %s: ", t->what);
        va_start(ap, fmt);
        vprintf(fmt, ap);
        va_end(ap);
        printf("\n");
        t->shown++;
    }
}

void port_summary(const port_tally *t, const char *err_name, double tol, const char *extra)
{
    printf("%s: %d case%s", t->what, t->cases, t->cases == 1 ? "" : "s");
    if (err_name)
        printf(", max %s %.3g (tol %.3g)", err_name, t->max_err, tol);
    printf("%s, ", extra ? extra : "");
    if (t->failures)
        printf("FAIL (%d failed%s)\n", t->failures,
               t->failures > t->shown ? ", the first shown above" : ", shown above");
    else if (t->cases == 0)
        printf("FAIL (no cases ran)\n");
    else
        printf("PASS\n");
    total_cases += t->cases;
    /* A tally without cases is a gap in the coverage, so a failure too. */
    total_failures += t->failures + (t->cases == 0);
}

void port_skipped(const port_tally *t, const char *reason)
{
    printf("%s: skipped (%s)\n", t->what, reason);
}

wt_context *port_open(const port_device *d, const port_wg *wg, port_tally *t)
{
    char index[16];
    wt_context *ctx = NULL;
    wt_device_info got;
    wt_status st;

    snprintf(index, sizeof index, "%d", d->index);
    setenv("WAVETEX_DEVICE", index, 1);
    st = wt_context_create(&ctx);
    if (st != WT_OK) {
        port_case(t, 0, 0, "wt_context_create: %s", wt_status_name(st));
        return NULL;
    }
    st = wt_context_opencl(ctx);
    if (st == WT_OK)
        st = wt_context_device(ctx, &got);
    if (st == WT_OK && got.index != d->index) {
        port_case(t, 0, 0, "WAVETEX_DEVICE=%d opened device %d", d->index, got.index);
        wt_context_free(ctx);
        return NULL;
    }
    if (st == WT_OK)
        st = wt_context_set_work_group(ctx, wg->x, wg->y);
    if (st != WT_OK) {
        port_case(t, 0, 0, "opening the device (work group %zux%zu): %s: %s", wg->x, wg->y,
                  wt_status_name(st), wt_context_errmsg(ctx));
        wt_context_free(ctx);
        return NULL;
    }
    return ctx;
}

/* ---- Every embedded kernel builds with the library's options
 * ("-cl-std=CL1.2 -Werror", wt_cl_program) in each variant the library
 * uses. A kernel file missing here is built with no extra options, and the
 * line says so: list its variants when it needs defines. */
typedef struct build_variant {
    const char *file, *options;
    int needs_fp64;
} build_variant;

/* interp.cl's level-rule slack, as lib/methods/interp_opencl.c passes it. */
#define STRINGIFY_(x) #x
#define STRINGIFY(x) STRINGIFY_(x)
#define SLACK " -DWT_INTERP_LEVEL_SLACK=" STRINGIFY(WT_INTERP_LEVEL_SLACK)

static const build_variant build_variants[] = {
    { "dwt.cl", "-DREAL=float", 0 },               /* lib/transform/dwt_opencl.c */
    { "dwt.cl", "-DREAL=double -DWT_FP64", 1 },
    { "merge.cl", "-DWT_CHANNELS=1", 0 },          /* lib/merge/merge_opencl.c */
    { "merge.cl", "-DWT_CHANNELS=2", 0 },
    { "merge.cl", "-DWT_CHANNELS=3", 0 },
    { "merge.cl", "-DWT_CHANNELS=4", 0 },
    { "merge.cl", "-DWT_CHANNELS=1 -DWT_ACC_DOUBLE", 1 },
    { "merge.cl", "-DWT_CHANNELS=2 -DWT_ACC_DOUBLE", 1 },
    { "merge.cl", "-DWT_CHANNELS=3 -DWT_ACC_DOUBLE", 1 },
    { "merge.cl", "-DWT_CHANNELS=4 -DWT_ACC_DOUBLE", 1 },
    { "interp.cl", "-DWT_CHANNELS=1" SLACK, 0 },   /* lib/methods/interp_opencl.c */
    { "interp.cl", "-DWT_CHANNELS=2" SLACK, 0 },
    { "interp.cl", "-DWT_CHANNELS=3" SLACK, 0 },
    { "interp.cl", "-DWT_CHANNELS=4" SLACK, 0 },
    { "interp.cl", "-DWT_CHANNELS=1 -DWT_ACC_DOUBLE" SLACK, 1 },
    { "interp.cl", "-DWT_CHANNELS=2 -DWT_ACC_DOUBLE" SLACK, 1 },
    { "interp.cl", "-DWT_CHANNELS=3 -DWT_ACC_DOUBLE" SLACK, 1 },
    { "interp.cl", "-DWT_CHANNELS=4 -DWT_ACC_DOUBLE" SLACK, 1 },
};

static void build_one(wt_context *ctx, port_tally *t, const char *file, const char *options)
{
    cl_program prog = NULL;
    wt_status st = wt_cl_program(ctx, file, options, &prog);
    /* On failure the message holds the build log. */
    port_case(t, st == WT_OK, st == WT_OK ? 0 : 1, "options '-cl-std=CL1.2 -Werror %s': %s: %s",
              options, wt_status_name(st), wt_context_errmsg(ctx));
}

static void build_kernels(const port_device *d)
{
    static const port_wg runtime_wg = { 0, 0 };
    const size_t nvariants = sizeof build_variants / sizeof *build_variants;
    size_t i, v;
    for (i = 0; i < wt_kernel_source_count; i++) {
        const char *file = wt_kernel_sources[i].name;
        port_tally t;
        wt_context *ctx;
        char extra[160];
        int listed = 0, skipped_fp64 = 0;

        port_tally_init(&t, "device [%d] build %s", d->index, file);
        /* A context of its own; its program cache holds every variant. */
        ctx = port_open(d, &runtime_wg, &t);
        for (v = 0; ctx && v < nvariants; v++) {
            if (strcmp(build_variants[v].file, file) != 0)
                continue;
            listed++;
            if (build_variants[v].needs_fp64 && !d->info->has_fp64)
                skipped_fp64++;
            else
                build_one(ctx, &t, file, build_variants[v].options);
        }
        if (ctx && listed == 0)
            build_one(ctx, &t, file, "");
        wt_context_free(ctx);
        snprintf(extra, sizeof extra, ", -cl-std=CL1.2 -Werror%s%s",
                 listed ? "" : ", not listed in tests/portability: default options",
                 skipped_fp64 ? ", fp64 variants skipped (no fp64)" : "");
        port_summary(&t, NULL, 0, extra);
    }
}

int main(void)
{
    static const port_wg wgs_full[] = { { 0, 0 }, { 1, 1 }, { 4, 4 }, { 8, 8 }, { 16, 16 } };
    static const port_wg wgs_small[] = { { 0, 0 }, { 1, 1 }, { 4, 4 }, { 16, 16 } };
    int small = env_flag("WAVETEX_TEST_SMALL");
    int fresh = env_flag("WAVETEX_TEST_OCLGRIND");
    int ndev = 0, ran = 0, nfx = 0, nifx = 0, i;
    wt_device_info *devs;
    port_merge_fixture *fx;
    port_interp_fixture *ifx;
    double t_start = now_seconds();
    wt_status st;

    /* Line-buffered: Oclgrind's reports interleave with our lines. */
    setvbuf(stdout, NULL, _IOLBF, 0);
    st = wt_opencl_devices(NULL, 0, &ndev);
    if (st == WT_ERR_NO_OPENCL || (st == WT_OK && ndev == 0)) {
        const char *ci = getenv("CI");
        printf("portability: no OpenCL device\n");
        return ci && strcmp(ci, "true") == 0 ? EXIT_FAILURE : EXIT_SUCCESS;
    }
    if (st != WT_OK) {
        printf("portability: wt_opencl_devices: %s\n", wt_status_name(st));
        return EXIT_FAILURE;
    }
    devs = calloc((size_t)ndev, sizeof *devs);
    if (!devs || wt_opencl_devices(devs, ndev, &ndev) != WT_OK) {
        printf("portability: listing the devices failed\n");
        free(devs);
        return EXIT_FAILURE;
    }
    printf("portability: %d OpenCL device%s%s\n", ndev, ndev == 1 ? "" : "s",
           small ? " (small inputs: WAVETEX_TEST_SMALL)" : "");
    for (i = 0; i < ndev; i++)
        printf("device [%d] %s (%s), fp64 %s\n", i, devs[i].device_name, devs[i].platform_name,
               devs[i].has_fp64 ? "yes" : "no");

    fx = port_merge_fixtures(small, &nfx);
    if (!fx)
        total_failures++;
    ifx = port_interp_fixtures(small, &nifx);
    if (!ifx)
        total_failures++;
    for (i = 0; i < ndev; i++) {
        port_device d;
        double t0 = now_seconds();
        int failures_before = total_failures;
        d.index = i;
        d.info = &devs[i];
        d.small = small;
        d.fresh_contexts = fresh;
        d.wgs = small ? wgs_small : wgs_full;
        d.nwgs = small ? sizeof wgs_small / sizeof *wgs_small
                       : sizeof wgs_full / sizeof *wgs_full;
        build_kernels(&d);
        port_lifting(&d);
        if (fx)
            port_merge(&d, fx, nfx);
        if (ifx)
            port_interp(&d, ifx, nifx);
        printf("device [%d] done in %.1f s, %s\n", i, now_seconds() - t0,
               total_failures == failures_before ? "PASS" : "FAIL");
        ran++;
    }
    port_merge_fixtures_free(fx, nfx);
    port_interp_fixtures_free(ifx, nifx);
    free(devs);
    printf("portability: %.1f s in all\n", now_seconds() - t_start);
    printf("portability: %d devices, %d cases, %d failures\n", ran, total_cases, total_failures);
    return total_failures == 0 && ran > 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
