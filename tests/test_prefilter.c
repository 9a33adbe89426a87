/* Screen-space prefilters: values, supports, names. */
#include "scene/scene.h"
#include "suites.h"
#include "test_util.h"
#include "wavetex.h"

#include <math.h>
#include <string.h>

/* Closed-form values evaluated in double: a few ulp. */
#define VAL_TOL 1e-14

static double user_h(void *user, double r)
{
    return *(const double *)user * (1 - r);
}

START_TEST(value_at_centre)
{
    /* h(0) per kind; Mitchell B = C = 1/3 gives (6 - 2B) / 6 = 8/9. */
    static const double at0[] = { 1, 1, 1, 1, 8.0 / 9.0, 1, 1 };
    wt_prefilter f;
    double scale = 2.5;
    int k;
    for (k = 0; k < WT_FILTER_USER; k++) {
        wt_prefilter_defaults(&f, (wt_filter_kind)k);
        ck_assert_double_eq_tol(wt_prefilter_eval(&f, 0, 0), at0[k], VAL_TOL);
    }
    wt_prefilter_defaults(&f, WT_FILTER_USER);
    f.eval = user_h;
    f.user = &scale;
    ck_assert_double_eq_tol(wt_prefilter_eval(&f, 0, 0), 2.5, VAL_TOL);
    ck_assert_double_eq_tol(wt_prefilter_eval(&f, 0.6, 0.0), 1.0, VAL_TOL);
}
END_TEST

START_TEST(zero_outside_half_side)
{
    wt_filter_kind k;
    for (k = 0; k <= WT_FILTER_USER; k++) {
        wt_prefilter f;
        double scale = 1, s, a;
        int i;
        wt_prefilter_defaults(&f, k);
        f.eval = user_h;
        f.user = &scale;
        s = wt_prefilter_half_side(&f);
        ck_assert_double_gt(s, 0);
        /* On and beyond the square's edges, at every angle. */
        for (i = 0; i < 64; i++) {
            a = 2 * 3.14159265358979 * i / 64;
            ck_assert(wt_prefilter_eval(&f, s * 1.0000001, s * sin(a)) == 0.0);
            ck_assert(wt_prefilter_eval(&f, s * cos(a), -s * 1.0000001) == 0.0);
            ck_assert(wt_prefilter_eval(&f, 3 * s * cos(a), 3 * s * sin(a)) == 0.0);
        }
        /* Just inside along an axis, each kind is still non-zero. */
        ck_assert(wt_prefilter_eval(&f, 0.5 * s, 0) != 0.0);
    }
}
END_TEST

START_TEST(shapes)
{
    wt_prefilter f;
    /* gaussian: exp(-r^2 / (2 sigma^2)) */
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    ck_assert_double_eq_tol(wt_prefilter_eval(&f, 0.3, 0.4), exp(-0.25 / 0.5), VAL_TOL);
    /* tent is separable */
    wt_prefilter_defaults(&f, WT_FILTER_TENT);
    ck_assert_double_eq_tol(wt_prefilter_eval(&f, 0.25, -0.5), 0.75 * 0.5, VAL_TOL);
    /* box covers the corners of its square, disc does not */
    wt_prefilter_defaults(&f, WT_FILTER_BOX);
    ck_assert_double_eq_tol(wt_prefilter_eval(&f, 0.45, 0.45), 1, VAL_TOL);
    wt_prefilter_defaults(&f, WT_FILTER_DISC);
    ck_assert_double_eq_tol(wt_prefilter_eval(&f, 0.45, 0.45), 0, VAL_TOL);
    /* raised cosine: half height at half radius */
    wt_prefilter_defaults(&f, WT_FILTER_RAISED_COSINE);
    ck_assert_double_eq_tol(wt_prefilter_eval(&f, 0, 0.5), 0.5, VAL_TOL);
    /* Mitchell: both pieces give 1/18 at r = R/2 (t = 1), and it is
     * negative in (R/2, R) */
    wt_prefilter_defaults(&f, WT_FILTER_MITCHELL);
    ck_assert_double_eq_tol(wt_prefilter_eval(&f, 1.0 - 1e-12, 0), 1.0 / 18, 1e-10);
    ck_assert_double_eq_tol(wt_prefilter_eval(&f, 1.0 + 1e-12, 0), 1.0 / 18, 1e-10);
    ck_assert_double_lt(wt_prefilter_eval(&f, 1.5, 0), 0);
    /* Lanczos3 vanishes at r' = 1, 2 (r = R/3, 2R/3) */
    wt_prefilter_defaults(&f, WT_FILTER_LANCZOS3);
    ck_assert_double_eq_tol(wt_prefilter_eval(&f, 1.0, 0), 0, VAL_TOL);
    ck_assert_double_eq_tol(wt_prefilter_eval(&f, 0, 2.0), 0, VAL_TOL);
    ck_assert_double_lt(wt_prefilter_eval(&f, 1.5, 0), 0);
    /* the radius scales the shape */
    f.radius = 6;
    ck_assert_double_eq_tol(wt_prefilter_eval(&f, 2.0, 0), 0, VAL_TOL);
}
END_TEST

START_TEST(names_round_trip)
{
    static const char *const names[] = { "gaussian", "box",     "tent", "raised-cosine",
                                         "mitchell", "lanczos3", "disc" };
    wt_prefilter f, d;
    int k;
    for (k = 0; k < WT_FILTER_USER; k++) {
        ck_assert_str_eq(wt_prefilter_name((wt_filter_kind)k), names[k]);
        memset(&f, 0x5a, sizeof f);
        ck_assert_int_eq(wt_prefilter_by_name(names[k], &f), WT_OK);
        ck_assert_int_eq(f.kind, k);
        wt_prefilter_defaults(&d, (wt_filter_kind)k);
        ck_assert_double_eq(f.radius, d.radius);
        ck_assert_double_eq(f.sigma, d.sigma);
    }
    ck_assert_str_eq(wt_prefilter_name(WT_FILTER_USER), "user");
    ck_assert_str_eq(wt_prefilter_name((wt_filter_kind)99), "unknown");
}
END_TEST

START_TEST(unknown_names_refused)
{
    wt_prefilter f;
    ck_assert_int_eq(wt_prefilter_by_name("gauss", &f), WT_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(wt_prefilter_by_name("", &f), WT_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(wt_prefilter_by_name("Gaussian", &f), WT_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(wt_prefilter_by_name("user", &f), WT_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(wt_prefilter_by_name(NULL, &f), WT_ERR_NULL);
    ck_assert_int_eq(wt_prefilter_by_name("box", NULL), WT_ERR_NULL);
}
END_TEST

static double user_nan(void *user, double r)
{
    (void)user;
    return r < 0.5 ? 1.0 : NAN;   /* NaN on the outer half only */
}

static double user_zero(void *user, double r)
{
    (void)user;
    (void)r;
    return 0.0;
}

/* A user function that is NaN, or has no weight, would leave every pixel to
 * the nearest-texel fallback with WT_OK: refused with a status and a
 * message by every method, while a function with weight warps. */
START_TEST(user_filter_without_weight_refused)
{
    static const double ident[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    static const wt_method methods[] = { WT_METHOD_INTERP, WT_METHOD_WAVELET,
                                         WT_METHOD_DIRECT, WT_METHOD_EWA };
    float pixels[16 * 16], out[8 * 8];
    double scale = 1.0;
    wt_context *ctx;
    wt_texture *tex;
    wt_mapping map;
    wt_prefilter f;
    wt_warp_params p;
    size_t i, m;
    for (i = 0; i < 16 * 16; i++)
        pixels[i] = (float)((i * 7) % 13) / 13.0f;
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    ck_assert_int_eq(wt_texture_create(ctx, pixels, 16, 16, 1, NULL, &tex), WT_OK);
    ck_assert_int_eq(wt_mapping_homography(ctx, ident, &map), WT_OK);
    wt_prefilter_defaults(&f, WT_FILTER_USER);
    for (m = 0; m < sizeof methods / sizeof methods[0]; m++) {
        wt_warp_params_defaults(&p);
        p.method = methods[m];
        p.threads = 1;
        f.eval = user_nan;
        ck_assert_int_eq(wt_warp(ctx, tex, &map, &f, 8, 8, &p, out, NULL), WT_ERR_NON_FINITE);
        ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "not finite"));
        f.eval = user_zero;
        ck_assert_int_eq(wt_warp(ctx, tex, &map, &f, 8, 8, &p, out, NULL),
                         WT_ERR_INVALID_ARGUMENT);
        ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "no weight"));
        f.eval = user_h;
        f.user = &scale;
        ck_assert_int_eq(wt_warp(ctx, tex, &map, &f, 8, 8, &p, out, NULL), WT_OK);
        f.user = NULL;
    }
    wt_texture_free(tex);
    wt_context_free(ctx);
}
END_TEST

Suite *suite_prefilter(void)
{
    Suite *s = suite_create("prefilter");
    TCase *tc = tcase_create("prefilter");
    tcase_add_test(tc, value_at_centre);
    tcase_add_test(tc, zero_outside_half_side);
    tcase_add_test(tc, shapes);
    tcase_add_test(tc, names_round_trip);
    tcase_add_test(tc, unknown_names_refused);
    tcase_add_test(tc, user_filter_without_weight_refused);
    suite_add_tcase(s, tc);
    return s;
}
