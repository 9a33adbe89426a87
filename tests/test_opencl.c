/* OpenCL back end: the 2-D transform on every device found against the C path,
 * device selection by WAVETEX_DEVICE, and the detailed messages of failures.
 * WAVETEX_TEST_SMALL=1 keeps the sizes small enough for Oclgrind
 * (tests/oclgrind.sh). Without any OpenCL platform the suite checks that the
 * failure is reported and that the CPU path still works. */
#include "suites.h"
#include "test_util.h"

#include "common/context.h"
#include "opencl/device.h"
#include "wavetex.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Tolerances, relative to max |coefficient| of the C result.
 * float: each lifting step rounds (a few ulp of 6e-8 per step, 4 steps and the
 * scaling per pass, two passes per level) and the errors add up over the
 * levels; the C path may also order the sums differently or keep more
 * precision in registers, so a few ulp per step times the level count gives
 * 2e-6 with margin at 5 levels.
 * double: the same argument at 1.1e-16 per ulp gives 1e-13. */
#define TOL_FLOAT 2e-6
#define TOL_DOUBLE 1e-13

typedef struct size2 {
    size_t w, h;
} size2;

static const size2 sizes_full[] = { { 6, 6 },   { 12, 10 }, { 48, 40 }, { 64, 64 },
                                    { 96, 24 }, { 1, 1 },   { 7, 5 },   { 1, 16 } };
static const size2 sizes_small[] = { { 6, 6 }, { 12, 10 }, { 1, 16 }, { 24, 24 }, { 1, 1 },
                                     { 7, 5 } };
static const size2 wg_full[] = { { 0, 0 }, { 1, 1 }, { 8, 4 }, { 16, 16 } };
static const size2 wg_small[] = { { 0, 0 }, { 4, 4 } };

static int small_mode(void)
{
    const char *s = getenv("WAVETEX_TEST_SMALL");
    return s && *s && strcmp(s, "0") != 0;
}

/* ---- WAVETEX_DEVICE is saved before and restored after every test. */
static char *saved_device;
static int had_device;

static void env_save(void)
{
    const char *v = getenv("WAVETEX_DEVICE");
    had_device = v != NULL;
    free(saved_device);
    saved_device = v ? strdup(v) : NULL;
}

static void env_restore(void)
{
    if (had_device && saved_device)
        setenv("WAVETEX_DEVICE", saved_device, 1);
    else
        unsetenv("WAVETEX_DEVICE");
    free(saved_device);
    saved_device = NULL;
}

static void select_index(int i)
{
    char buf[32];
    snprintf(buf, sizeof buf, "%d", i);
    setenv("WAVETEX_DEVICE", buf, 1);
}

/* Every device (caller frees *out); 0 when there is no OpenCL at all. */
static int list_devices(wt_device_info **out)
{
    int n = 0, n2 = 0;
    wt_status st;
    *out = NULL;
    st = wt_opencl_devices(NULL, 0, &n);
    if (st == WT_ERR_NO_OPENCL)
        return 0;
    ck_assert_msg(st == WT_OK, "wt_opencl_devices: %s", wt_status_name(st));
    ck_assert_int_gt(n, 0);
    *out = calloc((size_t)n, sizeof **out);
    ck_assert_ptr_nonnull(*out);
    ck_assert_int_eq(wt_opencl_devices(*out, n, &n2), WT_OK);
    ck_assert_int_eq(n2, n);
    return n;
}

/* A context on device i, opened, with the work-group size set. */
static wt_context *open_device(int i, size_t wgx, size_t wgy)
{
    wt_context *ctx = NULL;
    wt_status st;
    select_index(i);
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    st = wt_context_opencl(ctx);
    ck_assert_msg(st == WT_OK, "device %d: wt_context_opencl: %s: %s", i, wt_status_name(st),
                  wt_context_errmsg(ctx));
    ck_assert_int_eq(wt_context_set_work_group(ctx, wgx, wgy), WT_OK);
    return ctx;
}

/* ---- OpenCL against the C path, one size, level count and precision. */

static double rel_err(wt_precision p, const void *a, const void *b, size_t n)
{
    return p == WT_PRECISION_FLOAT ? tu_rel_maxerr_f(a, b, n) : tu_rel_maxerr_d(a, b, n);
}

/* Under Oclgrind every OpenCL call gets a context of its own: its
 * uninitialised-memory plugin keeps the shadow state of a released buffer for
 * the next buffer that reuses the number (Oclgrind 21.10), which would report
 * a larger scratch buffer as uninitialised. A fresh cl_context starts clean. */
static int fresh_contexts(void)
{
    return getenv("WAVETEX_TEST_OCLGRIND") != NULL;
}

static wt_status dwt_ocl(wt_context *ctx, int dev, wt_precision prec, wt_direction dir,
                         void *plane, size_t w, size_t h, int levels, size_t wgx, size_t wgy,
                         char *msg, size_t msgcap)
{
    wt_status st;
    wt_context *own = NULL;
    if (fresh_contexts())
        ctx = own = open_device(dev, wgx, wgy);
    st = wt_dwt2d(ctx, WT_BACKEND_OPENCL, prec, dir, plane, w, h, levels);
    snprintf(msg, msgcap, "%s", wt_context_errmsg(ctx));
    wt_context_free(own);
    return st;
}

static void compare_case(wt_context *ctx, int dev, wt_precision prec, size_t w, size_t h,
                         int levels, size_t wgx, size_t wgy)
{
    char msg[WT_ERRMSG_CAP];
    size_t n = w * h, elem = prec == WT_PRECISION_FLOAT ? sizeof(float) : sizeof(double);
    double tol = prec == WT_PRECISION_FLOAT ? TOL_FLOAT : TOL_DOUBLE;
    const char *pname = prec == WT_PRECISION_FLOAT ? "float" : "double";
    unsigned char *x = malloc(n * elem), *cpu = malloc(n * elem), *ocl = malloc(n * elem);
    wt_status st;
    double e;
    int resolved = levels == WT_LEVELS_MAX ? wt_dwt_levels_2d(w, h) : levels;

    ck_assert(x && cpu && ocl);
    if (prec == WT_PRECISION_FLOAT)
        tu_fill_f((float *)(void *)x, n, w * 1000 + h * 10 + (size_t)resolved);
    else
        tu_fill_d((double *)(void *)x, n, w * 1000 + h * 10 + (size_t)resolved);

    /* Forward. */
    memcpy(cpu, x, n * elem);
    memcpy(ocl, x, n * elem);
    st = wt_dwt2d(NULL, WT_BACKEND_CPU, prec, WT_FORWARD, cpu, w, h, levels);
    ck_assert_msg(st == WT_OK, "CPU forward %zux%zu: %s", w, h, wt_status_name(st));
    st = dwt_ocl(ctx, dev, prec, WT_FORWARD, ocl, w, h, levels, wgx, wgy, msg, sizeof msg);
    ck_assert_msg(st == WT_OK, "device %d %s forward %zux%zu levels %d wg %zux%zu: %s: %s", dev,
                  pname, w, h, resolved, wgx, wgy, wt_status_name(st), msg);
    ck_assert_str_eq(msg, "");
    e = rel_err(prec, ocl, cpu, n);
    ck_assert_msg(e <= tol, "device %d %s forward %zux%zu levels %d wg %zux%zu: rel err %g > %g",
                  dev, pname, w, h, resolved, wgx, wgy, e, tol);
    if (resolved == 0)
        ck_assert_msg(memcmp(ocl, x, n * elem) == 0, "0 levels must be the identity");

    /* Inverse of the same (C) coefficients on both back ends, and the round trip. */
    memcpy(ocl, cpu, n * elem);
    st = wt_dwt2d(NULL, WT_BACKEND_CPU, prec, WT_INVERSE, cpu, w, h, levels);
    ck_assert_msg(st == WT_OK, "CPU inverse %zux%zu: %s", w, h, wt_status_name(st));
    st = dwt_ocl(ctx, dev, prec, WT_INVERSE, ocl, w, h, levels, wgx, wgy, msg, sizeof msg);
    ck_assert_msg(st == WT_OK, "device %d %s inverse %zux%zu levels %d wg %zux%zu: %s: %s", dev,
                  pname, w, h, resolved, wgx, wgy, wt_status_name(st), msg);
    e = rel_err(prec, ocl, cpu, n);
    ck_assert_msg(e <= tol, "device %d %s inverse %zux%zu levels %d wg %zux%zu: rel err %g > %g",
                  dev, pname, w, h, resolved, wgx, wgy, e, tol);
    e = rel_err(prec, ocl, x, n);
    ck_assert_msg(e <= tol, "device %d %s round trip %zux%zu levels %d: rel err %g > %g", dev,
                  pname, w, h, resolved, e, tol);

    free(x);
    free(cpu);
    free(ocl);
}

START_TEST(test_compare_cpu)
{
    wt_device_info *devs;
    int ndev = list_devices(&devs), d;
    int small = small_mode();
    const size2 *sizes = small ? sizes_small : sizes_full;
    size_t nsizes = small ? sizeof sizes_small / sizeof *sizes_small
                          : sizeof sizes_full / sizeof *sizes_full;
    const size2 *wgs = small ? wg_small : wg_full;
    size_t nwgs = small ? sizeof wg_small / sizeof *wg_small : sizeof wg_full / sizeof *wg_full;
    /* The size that also runs every level count 0..max. */
    size2 all_levels = small ? sizes_small[3] : sizes_full[3];

    if (ndev == 0)
        return; /* test_platform covers this case */
    for (d = 0; d < ndev; d++) {
        size_t g, s;
        wt_device_info got;
        printf("opencl: testing device %d: %s (%s)%s\n", d, devs[d].device_name,
               devs[d].platform_name, devs[d].has_fp64 ? "" : " [no fp64]");
        fflush(stdout);
        for (g = 0; g < nwgs; g++) {
            wt_context *ctx = open_device(d, wgs[g].w, wgs[g].h);
            int p;
            ck_assert_int_eq(wt_context_device(ctx, &got), WT_OK);
            ck_assert_int_eq(got.index, d);
            ck_assert_str_eq(got.device_name, devs[d].device_name);
            for (p = 0; p < 2; p++) {
                wt_precision prec = p ? WT_PRECISION_DOUBLE : WT_PRECISION_FLOAT;
                int lv;
                if (prec == WT_PRECISION_DOUBLE && !devs[d].has_fp64) {
                    double buf[36] = { 0 };
                    wt_status st = wt_dwt2d(ctx, WT_BACKEND_OPENCL, prec, WT_FORWARD, buf, 6, 6,
                                            1);
                    ck_assert_int_eq(st, WT_ERR_NO_FP64);
                    ck_assert_str_ne(wt_context_errmsg(ctx), "");
                    continue;
                }
                for (s = 0; s < nsizes; s++)
                    compare_case(ctx, d, prec, sizes[s].w, sizes[s].h, WT_LEVELS_MAX,
                                 wgs[g].w, wgs[g].h);
                for (lv = 0; lv <= wt_dwt_levels_2d(all_levels.w, all_levels.h); lv++)
                    compare_case(ctx, d, prec, all_levels.w, all_levels.h, lv, wgs[g].w,
                                 wgs[g].h);
            }
            wt_context_free(ctx);
        }
    }
    free(devs);
}
END_TEST

/* ---- Platform presence and the device list. */

START_TEST(test_platform)
{
    wt_device_info *devs;
    int ndev = list_devices(&devs), i;
    wt_context *ctx = NULL;
    wt_status st;

    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    if (ndev == 0) {
        float plane[120];
        unsetenv("WAVETEX_DEVICE");
        st = wt_context_opencl(ctx);
        ck_assert_int_eq(st, WT_ERR_NO_OPENCL);
        ck_assert_str_ne(wt_context_errmsg(ctx), "");
        /* Remembered: a second call says it again, cheaply. */
        ck_assert_int_eq(wt_context_opencl(ctx), WT_ERR_NO_OPENCL);
        ck_assert_str_ne(wt_context_errmsg(ctx), "");
        ck_assert_int_eq(wt_dwt2d(ctx, WT_BACKEND_OPENCL, WT_PRECISION_FLOAT, WT_FORWARD, plane,
                                  12, 10, 1),
                         WT_ERR_NO_OPENCL);
        tu_fill_f(plane, 120, 7);
        ck_assert_int_eq(wt_dwt2d(ctx, WT_BACKEND_CPU, WT_PRECISION_FLOAT, WT_FORWARD, plane, 12,
                                  10, WT_LEVELS_MAX),
                         WT_OK);
        ck_assert_int_eq(wt_dwt2d(ctx, WT_BACKEND_CPU, WT_PRECISION_FLOAT, WT_INVERSE, plane, 12,
                                  10, WT_LEVELS_MAX),
                         WT_OK);
        printf("opencl: no platform, CPU path checked\n");
        fflush(stdout);
        wt_context_free(ctx);
        return;
    }
    for (i = 0; i < ndev; i++) {
        ck_assert_int_eq(devs[i].index, i);
        ck_assert_str_ne(devs[i].device_name, "");
        ck_assert_str_ne(devs[i].platform_name, "");
        ck_assert(strcmp(devs[i].type, "CPU") == 0 || strcmp(devs[i].type, "GPU") == 0 ||
                  strcmp(devs[i].type, "ACCEL") == 0 || strcmp(devs[i].type, "OTHER") == 0);
        ck_assert_int_gt(devs[i].compute_units, 0);
        ck_assert_uint_gt(devs[i].max_work_group_size, 0);
        if (i > 0)
            ck_assert_int_ge(devs[i].platform_index, devs[i - 1].platform_index);
    }
    /* A short buffer gets the first entries and the full count. */
    {
        wt_device_info one;
        int n = 0;
        ck_assert_int_eq(wt_opencl_devices(&one, 1, &n), WT_OK);
        ck_assert_int_eq(n, ndev);
        ck_assert_str_eq(one.device_name, devs[0].device_name);
        ck_assert_int_eq(wt_opencl_devices(NULL, 0, NULL), WT_ERR_NULL);
    }
    /* Default choice: the first CPU device, else the first device. */
    {
        int want = 0;
        wt_device_info got;
        for (i = ndev - 1; i >= 0; i--)
            if (strcmp(devs[i].type, "CPU") == 0)
                want = i;
        unsetenv("WAVETEX_DEVICE");
        ck_assert_int_eq(wt_context_device(ctx, &got), WT_ERR_INVALID_ARGUMENT);
        st = wt_context_opencl(ctx);
        ck_assert_msg(st == WT_OK, "%s", wt_context_errmsg(ctx));
        ck_assert_int_eq(wt_context_opencl(ctx), WT_OK); /* idempotent */
        ck_assert_int_eq(wt_context_device(ctx, &got), WT_OK);
        ck_assert_int_eq(got.index, want);
    }
    wt_context_free(ctx);
    free(devs);
}
END_TEST

/* ---- WAVETEX_DEVICE. */

static int contains_nocase(const char *hay, const char *needle)
{
    size_t n = strlen(needle), i;
    for (; *hay; hay++) {
        for (i = 0; i < n && hay[i]; i++)
            if (tolower((unsigned char)hay[i]) != tolower((unsigned char)needle[i]))
                break;
        if (i == n)
            return 1;
    }
    return n == 0;
}

static int expected_by_name(const wt_device_info *devs, int ndev, const char *want)
{
    int i;
    for (i = 0; i < ndev; i++)
        if (contains_nocase(devs[i].device_name, want) ||
            contains_nocase(devs[i].platform_name, want))
            return i;
    return -1;
}

static void check_select_name(const wt_device_info *devs, int ndev, const char *want)
{
    wt_context *ctx = NULL;
    wt_device_info got;
    wt_status st;
    setenv("WAVETEX_DEVICE", want, 1);
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    st = wt_context_opencl(ctx);
    ck_assert_msg(st == WT_OK, "WAVETEX_DEVICE=%s: %s", want, wt_context_errmsg(ctx));
    ck_assert_int_eq(wt_context_device(ctx, &got), WT_OK);
    ck_assert_int_eq(got.index, expected_by_name(devs, ndev, want));
    wt_context_free(ctx);
}

static void check_not_found(const char *want, int ndev, const wt_device_info *devs)
{
    wt_context *ctx = NULL;
    wt_device_info got;
    float plane[36] = { 0 };
    char first[WT_ERRMSG_CAP];
    setenv("WAVETEX_DEVICE", want, 1);
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    ck_assert_int_eq(wt_context_opencl(ctx), WT_ERR_DEVICE_NOT_FOUND);
    /* The message names the request and lists the devices. */
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), want));
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), devs[0].device_name));
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), devs[ndev - 1].device_name));
    snprintf(first, sizeof first, "%s", wt_context_errmsg(ctx));
    /* Remembered: the same status and message again. */
    wt_clear_error(ctx);
    ck_assert_int_eq(wt_context_opencl(ctx), WT_ERR_DEVICE_NOT_FOUND);
    ck_assert_str_eq(wt_context_errmsg(ctx), first);
    ck_assert_int_eq(wt_context_device(ctx, &got), WT_ERR_DEVICE_NOT_FOUND);
    ck_assert_int_eq(wt_dwt2d(ctx, WT_BACKEND_OPENCL, WT_PRECISION_FLOAT, WT_FORWARD, plane, 6,
                              6, 1),
                     WT_ERR_DEVICE_NOT_FOUND);
    ck_assert_str_ne(wt_context_errmsg(ctx), "");
    wt_context_free(ctx);
}

START_TEST(test_select)
{
    wt_device_info *devs;
    int ndev = list_devices(&devs), i;
    if (ndev == 0)
        return;
    check_not_found("nonexistent-name", ndev, devs);
    check_not_found("999", ndev, devs);
    check_not_found("-1", ndev, devs);
    for (i = 0; i < ndev; i++) {
        char upper[128], lower[128];
        size_t k;
        wt_context *ctx = open_device(i, 0, 0);
        wt_device_info got;
        ck_assert_int_eq(wt_context_device(ctx, &got), WT_OK);
        ck_assert_int_eq(got.index, i);
        wt_context_free(ctx);
        /* Names match case-insensitively, device or platform name. */
        for (k = 0; devs[i].device_name[k] && k + 1 < sizeof upper; k++)
            upper[k] = (char)toupper((unsigned char)devs[i].device_name[k]);
        upper[k] = '\0';
        check_select_name(devs, ndev, upper);
        for (k = 0; devs[i].platform_name[k] && k + 1 < sizeof lower; k++)
            lower[k] = (char)tolower((unsigned char)devs[i].platform_name[k]);
        lower[k] = '\0';
        check_select_name(devs, ndev, lower);
    }
    free(devs);
}
END_TEST

/* ---- Messages of failing calls. */

START_TEST(test_errmsg)
{
    wt_device_info *devs;
    int ndev = list_devices(&devs);
    wt_context *ctx;
    float plane[120] = { 0 };
    if (ndev == 0)
        return;
    ctx = open_device(0, 0, 0);
    ck_assert_int_eq(wt_context_set_work_group(ctx, 0, 4), WT_ERR_INVALID_ARGUMENT);
    ck_assert_str_ne(wt_context_errmsg(ctx), "");
    ck_assert_int_eq(wt_dwt2d(ctx, WT_BACKEND_OPENCL, WT_PRECISION_FLOAT, WT_FORWARD, plane, 12,
                              10, 5),
                     WT_ERR_INVALID_ARGUMENT);
    ck_assert_str_ne(wt_context_errmsg(ctx), "");
    /* A later success clears it. */
    ck_assert_int_eq(wt_dwt2d(ctx, WT_BACKEND_OPENCL, WT_PRECISION_FLOAT, WT_FORWARD, plane, 12,
                              10, 1),
                     WT_OK);
    ck_assert_str_eq(wt_context_errmsg(ctx), "");
    wt_context_free(ctx);
    free(devs);
}
END_TEST

START_TEST(test_build_log)
{
    wt_device_info *devs;
    int ndev = list_devices(&devs);
    wt_context *ctx;
    cl_program p1 = NULL, p2 = NULL;
    wt_status st;
    if (ndev == 0)
        return;
    ctx = open_device(0, 0, 0);
    if (getenv("WAVETEX_TEST_OCLGRIND")) {
        /* Oclgrind reports every failing API call, and tests/oclgrind.sh
         * counts that as a failure: leave the deliberate one out there. */
        printf("opencl: forced build failure skipped under Oclgrind\n");
        fflush(stdout);
    } else {
        /* The OpenCL compiler may print its own diagnostic to stderr (PoCL's
         * clang: "1 error generated."); say first that it is expected. */
        printf("opencl: a forced build failure follows; the compiler may report its error\n");
        fflush(stdout);
        st = wt_cl_program(ctx, "dwt.cl", "-DREAL=float -DWT_FORCE_BUILD_ERROR", &p1);
        ck_assert_int_eq(st, WT_ERR_CL_BUILD);
        ck_assert_ptr_null(p1);
        /* The build log, with the #error text, is in the message. */
        ck_assert_msg(strstr(wt_context_errmsg(ctx), "forced build error for tests") != NULL,
                      "no build log in: %s", wt_context_errmsg(ctx));
        ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "dwt.cl"));
    }

    st = wt_cl_program(ctx, "no-such-kernel.cl", NULL, &p1);
    ck_assert_int_eq(st, WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "no-such-kernel.cl"));

    /* A failure is not cached; a good build is, by file and options. */
    st = wt_cl_program(ctx, "dwt.cl", "-DREAL=float", &p1);
    ck_assert_msg(st == WT_OK, "%s", wt_context_errmsg(ctx));
    ck_assert_int_eq(wt_cl_program(ctx, "dwt.cl", "-DREAL=float", &p2), WT_OK);
    ck_assert_ptr_eq(p1, p2);
    ck_assert_int_eq(ctx->program_count, 1);
    wt_context_free(ctx);
    free(devs);
}
END_TEST

START_TEST(test_release_unopened)
{
    /* Freeing a context that never opened OpenCL, or failed to, is safe. */
    wt_context *ctx = NULL;
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    wt_context_release_opencl(ctx);
    wt_context_release_opencl(ctx);
    wt_context_free(ctx);
    wt_context_release_opencl(NULL);
    ck_assert_int_eq(wt_context_opencl(NULL), WT_ERR_NULL);
    ck_assert_int_eq(wt_context_set_work_group(NULL, 1, 1), WT_ERR_NULL);
}
END_TEST

static TCase *opencl_tcase(const char *name)
{
    TCase *tc = tcase_create(name);
    tcase_set_tags(tc, "opencl");
    /* Cold kernel builds (and Oclgrind) are slow. */
    tcase_set_timeout(tc, 300);
    tcase_add_checked_fixture(tc, env_save, env_restore);
    return tc;
}

Suite *suite_opencl(void)
{
    Suite *s = suite_create("opencl");
    TCase *tc;

    tc = opencl_tcase("platform");
    tcase_add_test(tc, test_platform);
    tcase_add_test(tc, test_release_unopened);
    suite_add_tcase(s, tc);

    tc = opencl_tcase("compare_cpu");
    tcase_add_test(tc, test_compare_cpu);
    suite_add_tcase(s, tc);

    tc = opencl_tcase("errors");
    tcase_add_test(tc, test_select);
    tcase_add_test(tc, test_errmsg);
    tcase_add_test(tc, test_build_log);
    suite_add_tcase(s, tc);
    return s;
}
