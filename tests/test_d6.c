/* The D6 constants: filter identities, lifting closed forms, phi(n). */
#include "common/d6.h"
#include "suites.h"
#include "test_util.h"
#include "wavetex.h"

#include <math.h>

/* Identities of exact constants evaluated in double: a few ulp of the
 * largest term involved, so 1e-15 absolute for O(1) sums. */
#define EXACT_TOL 1e-15

START_TEST(lowpass_sums_and_orthogonality)
{
    double sum = 0, sum2 = 0, shift2 = 0, shift4 = 0;
    int k;
    for (k = 0; k < 6; k++) {
        sum += wt_d6_h[k];
        sum2 += wt_d6_h[k] * wt_d6_h[k];
        if (k + 2 < 6) shift2 += wt_d6_h[k] * wt_d6_h[k + 2];
        if (k + 4 < 6) shift4 += wt_d6_h[k] * wt_d6_h[k + 4];
    }
    ck_assert_double_eq_tol(sum, sqrt(2.0), EXACT_TOL);
    ck_assert_double_eq_tol(sum2, 1.0, EXACT_TOL);
    ck_assert_double_eq_tol(shift2, 0.0, EXACT_TOL);
    ck_assert_double_eq_tol(shift4, 0.0, EXACT_TOL);
}
END_TEST

START_TEST(closed_form_of_h)
{
    double s = sqrt(10.0), r = sqrt(5.0 + 2.0 * s), c = 16.0 * sqrt(2.0);
    double h[6] = { 1 + s + r, 5 + s + 3 * r, 10 - 2 * s + 2 * r,
                    10 - 2 * s - 2 * r, 5 + s - 3 * r, 1 + s - r };
    int k;
    for (k = 0; k < 6; k++)
        ck_assert_double_eq_tol(wt_d6_h[k], h[k] / c, EXACT_TOL);
}
END_TEST

START_TEST(highpass_has_three_vanishing_moments)
{
    int p, k;
    for (p = 0; p < 3; p++) {
        double m = 0, scale = 0;
        for (k = 0; k < 6; k++) {
            m += pow(k, p) * wt_d6_g[k];
            scale += pow(k, p) * fabs(wt_d6_g[k]);
        }
        /* relative to the sum of magnitudes, which grows like 5^p */
        ck_assert_double_le(fabs(m) / scale, 1e-15);
    }
}
END_TEST

START_TEST(lifting_constants_match_closed_forms)
{
    const double *h = wt_d6_h;
    double A = h[5] / h[4];
    double B1 = 1.0 / (h[1] / h[0] - A);
    double ZG = h[3] - A * h[2];
    double B = h[4] / ZG;
    double ZG1 = h[0] / B1;
    double Z = h[2] - ZG * B1 - ZG1 * B;
    double D = -h[5] * Z * Z / h[0];
    /* The closed forms divide by small differences; 1e-13 relative covers
     * their rounding amplification (condition ~ 10^2). */
    ck_assert_double_eq_tol(WT_D6_A, A, 1e-13 * fabs(A));
    ck_assert_double_eq_tol(WT_D6_B1, B1, 1e-13 * fabs(B1));
    ck_assert_double_eq_tol(WT_D6_B, B, 1e-13 * fabs(B));
    ck_assert_double_eq_tol(WT_D6_Z, Z, 1e-13 * fabs(Z));
    ck_assert_double_eq_tol(WT_D6_G, ZG / Z, 1e-13 * fabs(ZG / Z));
    ck_assert_double_eq_tol(WT_D6_G1, ZG1 / Z, 1e-13 * fabs(ZG1 / Z));
    ck_assert_double_eq_tol(WT_D6_D, D, 1e-13 * fabs(D));
    ck_assert_double_eq_tol(WT_D6_Z * WT_D6_ZINV, 1.0, EXACT_TOL);
}
END_TEST

START_TEST(phi_at_integers)
{
    double sum = 0, moment = 0;
    int n, k;
    for (n = 0; n < 6; n++) {
        sum += wt_d6_phi[n];
        moment += n * wt_d6_phi[n];
    }
    ck_assert_double_eq_tol(sum, 1.0, EXACT_TOL);
    ck_assert_double_eq_tol(moment, 0.817401167810880, 1e-14);
    /* two-scale relation phi(n) = sqrt(2) sum_k h[k] phi(2n - k) */
    for (n = 0; n < 6; n++) {
        double v = 0;
        for (k = 0; k < 6; k++)
            if (2 * n - k >= 0 && 2 * n - k < 6)
                v += sqrt(2.0) * wt_d6_h[k] * wt_d6_phi[2 * n - k];
        ck_assert_double_eq_tol(v, wt_d6_phi[n], EXACT_TOL * 4);
    }
}
END_TEST

START_TEST(lifting_equals_natural_convolution)
{
    /* one level of wt_dwt1d equals a_m = sum_k h[k] x[2m+k], d_m = sum_k g[k] x[2m+k] */
    enum { N = 64 };
    double x[N], y[N];
    int m, k;
    tu_fill_d(x, N, 11);
    for (m = 0; m < N; m++)
        y[m] = x[m];
    ck_assert_int_eq(wt_dwt1d(WT_PRECISION_DOUBLE, WT_FORWARD, y, N, 1), WT_OK);
    for (m = 0; m < N / 2; m++) {
        double a = 0, d = 0;
        for (k = 0; k < 6; k++) {
            a += wt_d6_h[k] * x[(2 * m + k) % N];
            d += wt_d6_g[k] * x[(2 * m + k) % N];
        }
        /* data in [0,1): sums of 6 terms, rounding ~1e-15 */
        ck_assert_double_eq_tol(y[m], a, 1e-14);
        ck_assert_double_eq_tol(y[N / 2 + m], d, 1e-14);
    }
}
END_TEST

Suite *suite_d6(void)
{
    Suite *s = suite_create("d6");
    TCase *tc = tcase_create("constants");
    tcase_add_test(tc, lowpass_sums_and_orthogonality);
    tcase_add_test(tc, closed_form_of_h);
    tcase_add_test(tc, highpass_has_three_vanishing_moments);
    tcase_add_test(tc, lifting_constants_match_closed_forms);
    tcase_add_test(tc, phi_at_integers);
    tcase_add_test(tc, lifting_equals_natural_convolution);
    suite_add_tcase(s, tc);
    return s;
}
