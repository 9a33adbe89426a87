/* The D6 scaling function table (lib/transform/phi.c): exact at its dyadic
 * nodes, linear between them. */
#include "common/d6.h"
#include "transform/phi.h"
#include "suites.h"
#include "test_util.h"

#include <math.h>

#define STEP (1.0 / (1 << WT_PHI_TABLE_BITS))

/* sqrt 2 sum_k h[k] phi(2t - k) */
static double two_scale(double t)
{
    double s = 0;
    int k;
    for (k = 0; k < 6; k++)
        s += wt_d6_h[k] * wt_phi(2 * t - k);
    return sqrt(2.0) * s;
}

START_TEST(integer_values_and_support)
{
    int k;
    /* The integer nodes are copied, not computed: equality is exact. */
    for (k = 0; k <= 5; k++)
        ck_assert(wt_phi((double)k) == wt_d6_phi[k]);
    ck_assert(wt_phi(-1e-9) == 0.0);
    ck_assert(wt_phi(5.0 + 1e-9) == 0.0);
    ck_assert(wt_phi(-3.0) == 0.0);
    ck_assert(wt_phi(7.25) == 0.0);
    ck_assert(wt_phi(NAN) == 0.0);
}
END_TEST

START_TEST(integral_is_one)
{
    /* sum over the nodes * step: by the partition of unity at the nodes it
     * is 1 up to the rounding of 20481 terms of size <= 1.3 (~1e-13). */
    double sum = 0;
    long i;
    for (i = 0; i <= 5L << WT_PHI_TABLE_BITS; i++)
        sum += wt_phi((double)i * STEP);
    ck_assert_double_eq_tol(sum * STEP, 1.0, 1e-12);
}
END_TEST

START_TEST(two_scale_relation_exact_at_nodes)
{
    /* At a node t of the finest level, 2t - k is a node of the level above,
     * which the table holds exactly: both sides agree to the rounding
     * accumulated over the 12 levels of the build (a few ulp per level of
     * O(1) values), 1e-13. */
    long i;
    double maxe = 0;
    for (i = 0; i <= 5L << WT_PHI_TABLE_BITS; i += 7) {
        double t = (double)i * STEP, e = fabs(wt_phi(t) - two_scale(t));
        if (e > maxe) maxe = e;
    }
    ck_assert_double_le(maxe, 1e-13);
}
END_TEST

START_TEST(two_scale_relation_at_random_points)
{
    /* Between nodes both sides are interpolants; they differ by the linear
     * interpolation error of phi, whose Hoelder exponent is only about 1.08:
     * about 3e-5 is seen at step 2^-12. 1e-4 leaves a 3x margin; a table
     * shifted by one node would be off by |phi'| * step ~ 7e-4. */
    uint64_t s = 12345;
    double maxe = 0;
    int i;
    for (i = 0; i < 200000; i++) {
        double t = -0.5 + 6.0 * tu_rand(&s), e = fabs(wt_phi(t) - two_scale(t));
        if (e > maxe) maxe = e;
    }
    ck_assert_double_le(maxe, 1e-4);
}
END_TEST

START_TEST(partition_of_unity_anywhere)
{
    /* The five shifts t - k share one interpolation fraction, so the
     * partition of unity of the nodes carries over exactly: rounding only. */
    uint64_t s = 99;
    int i, k;
    for (i = 0; i < 10000; i++) {
        double t = 20.0 * tu_rand(&s) - 10.0, sum = 0;
        for (k = (int)floor(t) - 6; k <= (int)floor(t) + 1; k++)
            sum += wt_phi(t - k);
        ck_assert_double_eq_tol(sum, 1.0, 1e-13);
    }
}
END_TEST

START_TEST(first_moment_matches_the_integers)
{
    /* Vanishing moments: sum_k k phi(t - k) = t - M with M = sum_n n phi(n)
     * (the first moment), for every t; exact at the nodes and linear between,
     * so it holds to rounding (values up to ~10: 1e-12). */
    double m1 = 0;
    uint64_t s = 7;
    int i, k;
    for (k = 0; k <= 5; k++)
        m1 += k * wt_d6_phi[k];
    for (i = 0; i < 10000; i++) {
        double t = 10.0 * tu_rand(&s), sum = 0;
        for (k = (int)floor(t) - 6; k <= (int)floor(t) + 1; k++)
            sum += k * wt_phi(t - k);
        ck_assert_double_eq_tol(sum, t - m1, 1e-12);
    }
}
END_TEST

Suite *suite_phi(void)
{
    Suite *s = suite_create("phi");
    TCase *tc = tcase_create("phi");
    tcase_add_test(tc, integer_values_and_support);
    tcase_add_test(tc, integral_is_one);
    tcase_add_test(tc, two_scale_relation_exact_at_nodes);
    tcase_add_test(tc, two_scale_relation_at_random_points);
    tcase_add_test(tc, partition_of_unity_anywhere);
    tcase_add_test(tc, first_moment_matches_the_integers);
    suite_add_tcase(s, tc);
    return s;
}
