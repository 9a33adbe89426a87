/* The plain periodic D6 transform on the CPU: level rule, perfect
 * reconstruction, Parseval, vanishing moments, layout, bad input. */
#include "common/d6.h"
#include "suites.h"
#include "test_util.h"
#include "wavetex.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Perfect-reconstruction tolerances, relative to max |input|: double
 * rounding grows by a few ulp per level (<= 1e-12 leaves 1000x margin);
 * float: ~1e-6 seen after 10 levels, the bound is 1e-5. */
#define PR_TOL_D 1e-12
#define PR_TOL_F 1e-5

static const size_t sizes[][2] = {
    { 64, 64 }, { 96, 48 }, { 40, 104 }, { 6, 6 }, { 12, 10 }, { 1000, 600 },
    { 7, 5 }, { 3, 5 }, { 1, 1 }, { 1, 64 }, { 64, 1 }, { 250, 18 },
};

START_TEST(level_rule)
{
    ck_assert_int_eq(wt_dwt_levels_1d(1000), 3);   /* 1000 -> 500 -> 250 -> 125 */
    ck_assert_int_eq(wt_dwt_levels_1d(600), 3);    /* 600 -> 300 -> 150 -> 75 */
    ck_assert_int_eq(wt_dwt_levels_1d(2048), 9);   /* ... 16 -> 8 -> 4 */
    ck_assert_int_eq(wt_dwt_levels_1d(6), 1);
    ck_assert_int_eq(wt_dwt_levels_1d(4), 0);
    ck_assert_int_eq(wt_dwt_levels_1d(1), 0);
    ck_assert_int_eq(wt_dwt_levels_1d(7), 0);
    ck_assert_int_eq(wt_dwt_levels_1d(12), 2);     /* 12 -> 6 -> 3 */
    ck_assert_int_eq(wt_dwt_levels_2d(1000, 600), 3);
    ck_assert_int_eq(wt_dwt_levels_2d(1, 64), 0);
    ck_assert_int_eq(wt_dwt_levels_2d(96, 48), 4);
}
END_TEST

START_TEST(perfect_reconstruction_all_levels)
{
    size_t i;
    for (i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        size_t w = sizes[i][0], h = sizes[i][1], n = w * h;
        int max = wt_dwt_levels_2d(w, h), L;
        double *xd = malloc(n * sizeof *xd), *yd = malloc(n * sizeof *yd);
        float *xf = malloc(n * sizeof *xf), *yf = malloc(n * sizeof *yf);
        tu_fill_d(xd, n, i + 1);
        tu_fill_f(xf, n, i + 1);
        for (L = 0; L <= max; L++) {
            memcpy(yd, xd, n * sizeof *yd);
            memcpy(yf, xf, n * sizeof *yf);
            ck_assert_int_eq(wt_dwt2d(NULL, WT_BACKEND_CPU, WT_PRECISION_DOUBLE, WT_FORWARD, yd, w, h, L), WT_OK);
            ck_assert_int_eq(wt_dwt2d(NULL, WT_BACKEND_CPU, WT_PRECISION_DOUBLE, WT_INVERSE, yd, w, h, L), WT_OK);
            ck_assert_msg(tu_rel_maxerr_d(yd, xd, n) <= PR_TOL_D, "double %zux%zu L=%d err %g", w, h, L,
                          tu_rel_maxerr_d(yd, xd, n));
            ck_assert_int_eq(wt_dwt2d(NULL, WT_BACKEND_CPU, WT_PRECISION_FLOAT, WT_FORWARD, yf, w, h, L), WT_OK);
            ck_assert_int_eq(wt_dwt2d(NULL, WT_BACKEND_CPU, WT_PRECISION_FLOAT, WT_INVERSE, yf, w, h, L), WT_OK);
            ck_assert_msg(tu_rel_maxerr_f(yf, xf, n) <= PR_TOL_F, "float %zux%zu L=%d err %g", w, h, L,
                          tu_rel_maxerr_f(yf, xf, n));
        }
        free(xd); free(yd); free(xf); free(yf);
    }
}
END_TEST

START_TEST(perfect_reconstruction_1d)
{
    static const size_t lens[] = { 1, 2, 5, 6, 12, 1000, 1024, 4096 };
    size_t i;
    for (i = 0; i < sizeof lens / sizeof lens[0]; i++) {
        size_t n = lens[i];
        int L, max = wt_dwt_levels_1d(n);
        double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
        tu_fill_d(x, n, 100 + i);
        for (L = 0; L <= max; L++) {
            memcpy(y, x, n * sizeof *y);
            ck_assert_int_eq(wt_dwt1d(WT_PRECISION_DOUBLE, WT_FORWARD, y, n, L), WT_OK);
            ck_assert_int_eq(wt_dwt1d(WT_PRECISION_DOUBLE, WT_INVERSE, y, n, L), WT_OK);
            ck_assert_double_le(tu_rel_maxerr_d(y, x, n), PR_TOL_D);
        }
        ck_assert_int_eq(wt_dwt1d(WT_PRECISION_DOUBLE, WT_FORWARD, y, n, max + 1), WT_ERR_INVALID_ARGUMENT);
        free(x); free(y);
    }
}
END_TEST

START_TEST(parseval_energy_kept)
{
    size_t i;
    for (i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        size_t w = sizes[i][0], h = sizes[i][1], n = w * h, k;
        double *x = malloc(n * sizeof *x), e0 = 0, e1 = 0;
        tu_fill_d(x, n, 40 + i);
        for (k = 0; k < n; k++) e0 += x[k] * x[k];
        ck_assert_int_eq(wt_dwt2d(NULL, WT_BACKEND_CPU, WT_PRECISION_DOUBLE, WT_FORWARD, x, w, h,
                                  WT_LEVELS_MAX), WT_OK);
        for (k = 0; k < n; k++) e1 += x[k] * x[k];
        /* orthonormal: equal energy; relative rounding of a sum of n squares */
        ck_assert_msg(fabs(e1 - e0) <= 1e-12 * e0, "%zux%zu: %g vs %g", w, h, e1, e0);
        free(x);
    }
}
END_TEST

/* Three vanishing moments: a quadratic gives zero details wherever the
 * level-j wavelet's support [2^j m, 2^j m + 5 (2^j - 1)] does not wrap. */
START_TEST(quadratic_ramp_has_zero_details)
{
    enum { N = 512 };
    double x[N], peak = 0;
    int n, L = 4, j;
    for (n = 0; n < N; n++) {
        x[n] = 0.3 + 0.01 * n - 2e-5 * n * n;
        if (fabs(x[n]) > peak) peak = fabs(x[n]);
    }
    ck_assert_int_eq(wt_dwt1d(WT_PRECISION_DOUBLE, WT_FORWARD, x, N, L), WT_OK);
    for (j = 1; j <= L; j++) {
        size_t half = N >> j, m, span = 5 * (((size_t)1 << j) - 1), checked = 0;
        for (m = 0; m < half; m++) {
            if (((size_t)m << j) + span >= N)
                continue;
            /* relative to the data: the cancellation leaves rounding only */
            ck_assert_msg(fabs(x[half + m]) <= 1e-12 * peak * (1 << j), "level %d m %zu: %g", j, m,
                          x[half + m]);
            checked++;
        }
        ck_assert_uint_gt(checked, 0);
    }
}
END_TEST

START_TEST(quadratic_ramp_2d_zero_details)
{
    enum { W = 96, H = 64 };
    double *x = malloc(W * H * sizeof *x);
    size_t u, v;
    for (v = 0; v < H; v++)
        for (u = 0; u < W; u++)
            x[v * W + u] = 0.5 + 0.01 * u - 1e-4 * u * u + 0.02 * v + 3e-5 * v * v;
    ck_assert_int_eq(wt_dwt2d(NULL, WT_BACKEND_CPU, WT_PRECISION_DOUBLE, WT_FORWARD, x, W, H, 1), WT_OK);
    /* level 1: v block (psi along x) is zero where 2m + 5 < W for all rows
     * whose phi-support along y does not wrap either. */
    for (v = 0; v + 3 < H / 2; v++)
        for (u = 0; u + 3 < W / 2; u++) {
            ck_assert_double_le(fabs(x[v * W + W / 2 + u]), 1e-11);
            ck_assert_double_le(fabs(x[(H / 2 + v) * W + u]), 1e-11);
            ck_assert_double_le(fabs(x[(H / 2 + v) * W + W / 2 + u]), 1e-11);
        }
    free(x);
}
END_TEST

START_TEST(constant_goes_to_the_coarse_block)
{
    enum { W = 96, H = 48 };
    float *x = malloc(W * H * sizeof *x);
    int L = wt_dwt_levels_2d(W, H), i;
    size_t bw = W >> L, bh = H >> L, u, v;
    for (i = 0; i < W * H; i++) x[i] = 0.75f;
    ck_assert_int_eq(wt_dwt2d(NULL, WT_BACKEND_CPU, WT_PRECISION_FLOAT, WT_FORWARD, x, W, H, L), WT_OK);
    for (v = 0; v < H; v++)
        for (u = 0; u < W; u++) {
            /* s grows like 2^L * mean: compare relatively */
            if (u < bw && v < bh)
                ck_assert_double_eq_tol(x[v * W + u], 0.75 * (1 << L), 1e-6 * 0.75 * (1 << L));
            else
                ck_assert_double_le(fabs(x[v * W + u]), 1e-5);
        }
    free(x);
}
END_TEST

START_TEST(bad_arguments)
{
    wt_context *ctx;
    double d[64];
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    ck_assert_int_eq(wt_dwt2d(ctx, WT_BACKEND_CPU, WT_PRECISION_DOUBLE, WT_FORWARD, NULL, 8, 8, 1), WT_ERR_NULL);
    ck_assert_int_eq(wt_dwt2d(ctx, WT_BACKEND_CPU, WT_PRECISION_DOUBLE, WT_FORWARD, d, 0, 8, 1), WT_ERR_SIZE);
    ck_assert_int_eq(wt_dwt2d(ctx, WT_BACKEND_CPU, WT_PRECISION_DOUBLE, WT_FORWARD, d, 8, 0, 1), WT_ERR_SIZE);
    ck_assert_int_eq(wt_dwt2d(ctx, WT_BACKEND_CPU, WT_PRECISION_DOUBLE, WT_FORWARD, d,
                              WT_MAX_SIDE + 1, 1, 0), WT_ERR_SIZE);
    ck_assert_int_eq(wt_dwt2d(ctx, WT_BACKEND_CPU, WT_PRECISION_DOUBLE, WT_FORWARD, d, 8, 8, 2),
                     WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "at most 1"));
    ck_assert_int_eq(wt_dwt2d(ctx, WT_BACKEND_CPU, WT_PRECISION_DOUBLE, WT_FORWARD, d, 8, 8, -5),
                     WT_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(wt_dwt2d(ctx, WT_BACKEND_CPU, (wt_precision)7, WT_FORWARD, d, 8, 8, 1),
                     WT_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(wt_dwt2d(ctx, (wt_backend)9, WT_PRECISION_DOUBLE, WT_FORWARD, d, 8, 8, 1),
                     WT_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(wt_dwt2d(NULL, WT_BACKEND_OPENCL, WT_PRECISION_DOUBLE, WT_FORWARD, d, 8, 8, 1),
                     WT_ERR_NULL);
    ck_assert_int_eq(wt_dwt1d(WT_PRECISION_DOUBLE, WT_FORWARD, NULL, 8, 1), WT_ERR_NULL);
    wt_context_free(ctx);
}
END_TEST

Suite *suite_dwt(void)
{
    Suite *s = suite_create("dwt");
    TCase *tc = tcase_create("cpu");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, level_rule);
    tcase_add_test(tc, perfect_reconstruction_all_levels);
    tcase_add_test(tc, perfect_reconstruction_1d);
    tcase_add_test(tc, parseval_energy_kept);
    tcase_add_test(tc, quadratic_ramp_has_zero_details);
    tcase_add_test(tc, quadratic_ramp_2d_zero_details);
    tcase_add_test(tc, constant_goes_to_the_coarse_block);
    tcase_add_test(tc, bad_arguments);
    suite_add_tcase(s, tc);
    return s;
}
