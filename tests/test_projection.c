/* Eq. (8) projection T0[k] = sum_n T(k+n) phi(n) and its exact inverse. */
#include "common/d6.h"
#include "suites.h"
#include "test_util.h"
#include "wavetex.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

START_TEST(forward_is_the_eq8_sum)
{
    enum { W = 13, H = 9 };
    double x[W * H], y[W * H];
    int u, v, a, b;
    tu_fill_d(x, W * H, 5);
    memcpy(y, x, sizeof x);
    ck_assert_int_eq(wt_projection(WT_FORWARD, y, W, H), WT_OK);
    for (v = 0; v < H; v++)
        for (u = 0; u < W; u++) {
            double e = 0;
            for (b = 0; b < 6; b++)
                for (a = 0; a < 6; a++)
                    e += wt_d6_phi[a] * wt_d6_phi[b] * x[((v + b) % H) * W + (u + a) % W];
            /* 16 terms of size <= 1.7: a few ulp */
            ck_assert_double_eq_tol(y[v * W + u], e, 1e-14);
        }
}
END_TEST

START_TEST(round_trip_is_exact)
{
    static const size_t sizes[][2] = { { 1, 1 }, { 1, 17 }, { 17, 1 }, { 2, 3 }, { 5, 37 },
                                       { 64, 64 }, { 250, 18 } };
    size_t i;
    for (i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        size_t w = sizes[i][0], h = sizes[i][1], n = w * h;
        double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
        tu_fill_d(x, n, 70 + i);
        memcpy(y, x, n * sizeof *y);
        ck_assert_int_eq(wt_projection(WT_FORWARD, y, w, h), WT_OK);
        ck_assert_int_eq(wt_projection(WT_INVERSE, y, w, h), WT_OK);
        /* The inverse series is truncated where its taps fall below 1e-21
         * and the operator's condition number is ~2.2 per axis: rounding only. */
        ck_assert_msg(tu_rel_maxerr_d(y, x, n) <= 1e-13, "%zux%zu: %g", w, h, tu_rel_maxerr_d(y, x, n));
        memcpy(y, x, n * sizeof *y);
        ck_assert_int_eq(wt_projection(WT_INVERSE, y, w, h), WT_OK);
        ck_assert_int_eq(wt_projection(WT_FORWARD, y, w, h), WT_OK);
        ck_assert_double_le(tu_rel_maxerr_d(y, x, n), 1e-13);
        free(x); free(y);
    }
}
END_TEST

START_TEST(constant_is_kept)
{
    double x[40];
    int i;
    for (i = 0; i < 40; i++) x[i] = 2.5;
    ck_assert_int_eq(wt_projection_1d(WT_FORWARD, x, 40), WT_OK);
    for (i = 0; i < 40; i++)
        ck_assert_double_eq_tol(x[i], 2.5, 1e-14);   /* sum phi(n) = 1 */
    ck_assert_int_eq(wt_projection_1d(WT_INVERSE, x, 40), WT_OK);
    for (i = 0; i < 40; i++)
        ck_assert_double_eq_tol(x[i], 2.5, 1e-14);
}
END_TEST

START_TEST(bad_arguments)
{
    double x[4] = { 0 };
    ck_assert_int_eq(wt_projection(WT_FORWARD, NULL, 2, 2), WT_ERR_NULL);
    ck_assert_int_eq(wt_projection(WT_FORWARD, x, 0, 2), WT_ERR_SIZE);
    ck_assert_int_eq(wt_projection((wt_direction)3, x, 2, 2), WT_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(wt_projection_1d(WT_FORWARD, x, 0), WT_ERR_SIZE);
}
END_TEST

Suite *suite_projection(void)
{
    Suite *s = suite_create("projection");
    TCase *tc = tcase_create("eq8");
    tcase_add_test(tc, forward_is_the_eq8_sum);
    tcase_add_test(tc, round_trip_is_exact);
    tcase_add_test(tc, constant_is_kept);
    tcase_add_test(tc, bad_arguments);
    suite_add_tcase(s, tc);
    return s;
}
