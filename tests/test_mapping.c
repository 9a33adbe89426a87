/* Mappings: the four-point perspective solve, inverse, jacobian, callbacks,
 * and refusal of degenerate input. */
#include "scene/scene.h"
#include "suites.h"
#include "test_util.h"
#include "wavetex.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double SRC[8] = { 0, 0, 32, 0, 32, 32, 0, 32 };
static const double DST[8] = { 12, 4, 20, 4, 30, 30, 2, 30 };

/* Pixel-size coordinates through an 8 x 8 solve with partial pivoting on
 * normalised points (condition ~1e2): 1e-9 pixels is ample over the ~1e-13
 * seen and far below any visible error. */
#define MAP_TOL 1e-9

START_TEST(perspective_maps_the_four_points)
{
    static const double dsts[3][8] = {
        { 12, 4, 20, 4, 30, 30, 2, 30 },                    /* receding plane */
        { 100, 50, 164, 50, 164, 114, 100, 114 },           /* translation + scale */
        { 1e3, -2e3, 1.5e3, -1.9e3, 1.4e3, -1.2e3, 0.9e3, -1.5e3 } };
    wt_mapping m;
    int t, i;
    for (t = 0; t < 3; t++) {
        ck_assert_int_eq(wt_mapping_perspective(NULL, SRC, dsts[t], &m), WT_OK);
        ck_assert_ptr_null(m.forward);
        for (i = 0; i < 4; i++) {
            double x, y, w = m.h[6] * SRC[2 * i] + m.h[7] * SRC[2 * i + 1] + m.h[8];
            ck_assert_double_gt(w, 0);
            ck_assert_int_eq(wt_map_forward(&m, SRC[2 * i], SRC[2 * i + 1], &x, &y), 1);
            ck_assert_double_eq_tol(x, dsts[t][2 * i], MAP_TOL * fabs(dsts[t][2 * i]) + MAP_TOL);
            ck_assert_double_eq_tol(y, dsts[t][2 * i + 1],
                                    MAP_TOL * fabs(dsts[t][2 * i + 1]) + MAP_TOL);
        }
    }
}
END_TEST

START_TEST(perspective_with_the_texture_origin_on_the_horizon)
{
    /* The true H has h22 = 0 (W(0, 0) = 0: the texture origin is on the
     * horizon), so a solve normalised by h22 = 1 in the given frame would be
     * singular; the centred frame is not. */
    static const double H[9] = { 1, 0, 1, 0, 1, 0, 0.1, 0.1, 0 };
    static const double src[8] = { 1, 1, 3, 1, 3, 3, 1, 3 };
    double dst[8];
    wt_mapping truth, m;
    uint64_t s = 21;
    int i;
    ck_assert_int_eq(wt_mapping_homography(NULL, H, &truth), WT_OK);
    for (i = 0; i < 4; i++)
        ck_assert_int_eq(wt_map_forward(&truth, src[2 * i], src[2 * i + 1], &dst[2 * i],
                                        &dst[2 * i + 1]), 1);
    ck_assert_int_eq(wt_mapping_perspective(NULL, src, dst, &m), WT_OK);
    /* Same map as the truth anywhere in the visible half plane. */
    for (i = 0; i < 100; i++) {
        double u = 0.2 + 4 * tu_rand(&s), v = 0.2 + 4 * tu_rand(&s), x1, y1, x2, y2;
        ck_assert_int_eq(wt_map_forward(&truth, u, v, &x1, &y1), 1);
        ck_assert_int_eq(wt_map_forward(&m, u, v, &x2, &y2), 1);
        ck_assert_double_eq_tol(x2, x1, MAP_TOL * (fabs(x1) + 1));
        ck_assert_double_eq_tol(y2, y1, MAP_TOL * (fabs(y1) + 1));
    }
}
END_TEST

START_TEST(inverse_round_trip)
{
    wt_mapping m;
    uint64_t s = 5;
    int i, visible = 0;
    ck_assert_int_eq(wt_mapping_perspective(NULL, SRC, DST, &m), WT_OK);
    for (i = 0; i < 1000; i++) {
        double u = 64 * tu_rand(&s) - 16, v = 64 * tu_rand(&s) - 16, x, y, u2, v2;
        if (!wt_map_forward(&m, u, v, &x, &y))
            continue;
        visible++;
        ck_assert_int_eq(wt_map_inverse(&m, x, y, &u2, &v2), 1);
        /* u up to ~50 with W as small as 1e-2: 1e-9 relative to |u| + 1. */
        ck_assert_double_eq_tol(u2, u, MAP_TOL * (fabs(u) + 1));
        ck_assert_double_eq_tol(v2, v, MAP_TOL * (fabs(v) + 1));
    }
    ck_assert_int_gt(visible, 500);
}
END_TEST

START_TEST(points_behind_the_camera_are_invisible)
{
    /* W = v - 10: the half plane v < 10 is behind the camera. */
    static const double h[9] = { 1, 0, 0, 0, 1, 0, 0, 1, -10 };
    wt_mapping m;
    double x, y, u, v, det;
    ck_assert_int_eq(wt_mapping_homography(NULL, h, &m), WT_OK);
    ck_assert_int_eq(wt_map_forward(&m, 0, 5, &x, &y), 0);
    ck_assert_int_eq(wt_map_jacobian(&m, 0, 5, &det), 0);
    ck_assert_int_eq(wt_map_forward(&m, 3, 20, &x, &y), 1);
    ck_assert_int_eq(wt_map_inverse(&m, x, y, &u, &v), 1);
    ck_assert_double_eq_tol(u, 3, MAP_TOL);
    ck_assert_double_eq_tol(v, 20, MAP_TOL);
    /* The image of (3, 5) through the back branch (W = -5) has no visible
     * preimage. */
    x = 3.0 / (5 - 10);
    y = 5.0 / (5 - 10);
    ck_assert_int_eq(wt_map_inverse(&m, x, y, &u, &v), 0);
}
END_TEST

START_TEST(jacobian_against_finite_differences)
{
    wt_mapping m;
    uint64_t s = 11;
    int i;
    ck_assert_int_eq(wt_mapping_perspective(NULL, SRC, DST, &m), WT_OK);
    for (i = 0; i < 200; i++) {
        /* Central differences with step e = 1e-5 texel: truncation
         * O(e^2 |tau'''|) ~ 1e-10 and rounding O(eps |tau| / e) ~ 1e-10
         * relative to the determinant; 1e-6 relative leaves a wide margin
         * while any wrong power of W (1/W^2 for 1/W^3) is off by far more. */
        double u = 32 * tu_rand(&s), v = 32 * tu_rand(&s), e = 1e-5, det;
        double xa, ya, xb, yb, xc, yc, xd, yd, fd;
        ck_assert_int_eq(wt_map_jacobian(&m, u, v, &det), 1);
        wt_map_forward(&m, u + e, v, &xa, &ya);
        wt_map_forward(&m, u - e, v, &xb, &yb);
        wt_map_forward(&m, u, v + e, &xc, &yc);
        wt_map_forward(&m, u, v - e, &xd, &yd);
        fd = fabs((xa - xb) * (yc - yd) - (ya - yb) * (xc - xd)) / (4 * e * e);
        ck_assert_double_eq_tol(det, fd, 1e-6 * fd);
    }
}
END_TEST

/* The same homography through callbacks; user = the 3x3 matrix. */
static int cb_forward(void *user, double u, double v, double *x, double *y)
{
    const double *h = user;
    double w = h[6] * u + h[7] * v + h[8];
    if (!(w > 0))
        return 0;
    *x = (h[0] * u + h[1] * v + h[2]) / w;
    *y = (h[3] * u + h[4] * v + h[5]) / w;
    return 1;
}

static int cb_jacobian(void *user, double u, double v, double *det)
{
    const double *h = user;
    double w = h[6] * u + h[7] * v + h[8];
    double d = h[0] * (h[4] * h[8] - h[5] * h[7]) - h[1] * (h[3] * h[8] - h[5] * h[6]) +
               h[2] * (h[3] * h[7] - h[4] * h[6]);
    if (!(w > 0))
        return 0;
    *det = -d / (w * w * w);   /* the sign is the library's to drop */
    return 1;
}

static int cb_inverse(void *user, double x, double y, double *u, double *v)
{
    const double *g = (const double *)user + 9;
    double w = g[6] * x + g[7] * y + g[8];
    if (!(w > 0))
        return 0;
    *u = (g[0] * x + g[1] * y + g[2]) / w;
    *v = (g[3] * x + g[4] * y + g[5]) / w;
    return 1;
}

START_TEST(callbacks_equal_the_homography)
{
    wt_mapping hm, cm;
    double both[18];
    wt_texture *tex = NULL;
    wt_prefilter f;
    wt_warp_params p;
    float px[32 * 32], a[20 * 20], b[20 * 20];
    uint64_t s = 3;
    int i;
    ck_assert_int_eq(wt_mapping_perspective(NULL, SRC, DST, &hm), WT_OK);
    memcpy(both, hm.h, sizeof hm.h);
    memcpy(both + 9, hm.hinv, sizeof hm.hinv);
    ck_assert_int_eq(wt_mapping_callbacks(NULL, cb_forward, cb_jacobian, cb_inverse, both, &cm),
                     WT_OK);
    for (i = 0; i < 200; i++) {
        double u = 40 * tu_rand(&s) - 4, v = 40 * tu_rand(&s) - 4;
        double x1, y1, x2, y2, d1, d2;
        int r1 = wt_map_forward(&hm, u, v, &x1, &y1), r2 = wt_map_forward(&cm, u, v, &x2, &y2);
        ck_assert_int_eq(r1, r2);
        if (!r1) continue;
        /* the same expressions: equal to rounding */
        ck_assert_double_eq_tol(x1, x2, 1e-12 * (fabs(x1) + 1));
        ck_assert_double_eq_tol(y1, y2, 1e-12 * (fabs(y1) + 1));
        ck_assert_int_eq(wt_map_jacobian(&cm, u, v, &d2), 1);
        wt_map_jacobian(&hm, u, v, &d1);
        ck_assert_double_gt(d2, 0);
        ck_assert_double_eq_tol(d1, d2, 1e-14 * d1);
    }
    /* Whole warps agree: same samples, determinants equal to rounding. */
    tu_fill_f(px, 32 * 32, 8);
    ck_assert_int_eq(wt_texture_create(NULL, px, 32, 32, 1, NULL, &tex), WT_OK);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    wt_warp_params_defaults(&p);
    p.method = WT_METHOD_DIRECT;
    ck_assert_int_eq(wt_warp(NULL, tex, &hm, &f, 20, 20, &p, a, NULL), WT_OK);
    ck_assert_int_eq(wt_warp(NULL, tex, &cm, &f, 20, 20, &p, b, NULL), WT_OK);
    /* float outputs of double sums that differ in the last bits: 1e-6. */
    ck_assert_double_le(tu_rel_maxerr_f(b, a, 20 * 20), 1e-6);
    wt_texture_free(tex);
}
END_TEST

/* The validity checks do not depend on scale or units: a translation of any
 * size, a homography times 1e300 or 1e-300 (projectively the same), a
 * square of side 1e300 or 1e-300 are all accepted, and the scaled
 * homographies give the image of the unscaled one. */
/* A homography that is not singular but whose determinant is outside
 * double's range (a scale of 1e-300 along both axes: det 1e-600) is
 * WT_ERR_RANGE, saying so, not "singular"; one that is singular stays
 * WT_ERR_INVALID_ARGUMENT whatever its scale. */
START_TEST(determinant_beyond_double_is_a_range_error)
{
    const double tiny[9] = { 1e-300, 0, 0, 0, 1e-300, 0, 0, 0, 1 };
    const double huge[9] = { 1e300, 0, 0, 0, 1e300, 0, 0, 0, 1e-300 };
    const double rank2[9] = { 1e-300, 2e-300, 0, 2e-300, 4e-300, 0, 0, 0, 1 };
    wt_context *ctx = NULL;
    wt_mapping m;
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    ck_assert_int_eq(wt_mapping_homography(ctx, tiny, &m), WT_ERR_RANGE);
    ck_assert_msg(strstr(wt_context_errmsg(ctx), "not singular") != NULL, "%s",
                  wt_context_errmsg(ctx));
    ck_assert_int_eq(wt_mapping_homography(ctx, huge, &m), WT_ERR_RANGE);
    ck_assert_int_eq(wt_mapping_homography(ctx, rank2, &m), WT_ERR_INVALID_ARGUMENT);
    wt_context_free(ctx);
}
END_TEST

START_TEST(checks_are_scale_free)
{
    const double base[9] = { 0.5, 0.1, 3, -0.1, 0.4, 2, 0.001, 0.002, 1 };
    const double scales[2] = { 1e300, 1e-300 };
    const double t[9] = { 1, 0, 10000, 0, 1, -1e12, 0, 0, 1 };
    wt_mapping m, ms;
    wt_texture *tex = NULL;
    wt_prefilter f;
    wt_warp_params p;
    float px[32 * 32], a[12 * 12], b[12 * 12];
    double h[9], q[8];
    int i, k;
    ck_assert_int_eq(wt_mapping_homography(NULL, t, &m), WT_OK);
    tu_fill_f(px, 32 * 32, 5);
    ck_assert_int_eq(wt_texture_create(NULL, px, 32, 32, 1, NULL, &tex), WT_OK);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    wt_warp_params_defaults(&p);
    p.threads = 1;
    ck_assert_int_eq(wt_mapping_homography(NULL, base, &m), WT_OK);
    ck_assert_int_eq(wt_warp(NULL, tex, &m, &f, 12, 12, &p, a, NULL), WT_OK);
    for (k = 0; k < 2; k++) {
        for (i = 0; i < 9; i++)
            h[i] = base[i] * scales[k];
        ck_assert_int_eq(wt_mapping_homography(NULL, h, &ms), WT_OK);
        ck_assert_int_eq(wt_warp(NULL, tex, &ms, &f, 12, 12, &p, b, NULL), WT_OK);
        /* the same mapping, its matrix divided by a power of two near
         * 1e300: products rounded differently, float output: 1e-6 */
        ck_assert_double_le(tu_rel_maxerr_f(b, a, 12 * 12), 1e-6);
        for (i = 0; i < 8; i++)
            q[i] = SRC[i] / 32 * scales[k];
        ck_assert_int_eq(wt_mapping_perspective(NULL, q, q, &ms), WT_OK);
    }
    wt_texture_free(tex);
}
END_TEST

START_TEST(degenerate_mappings_refused)
{
    wt_context *ctx = NULL;
    wt_mapping m;
    double h[9] = { 1, 2, 3, 2, 4, 6, 0, 0, 1 };   /* rank 2 */
    double src[8], dst[8];
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    ck_assert_int_eq(wt_mapping_homography(ctx, h, &m), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "singular"));
    /* singular by cancellation: det is 1e-14 of its terms, what rounding
     * leaves of two equal rows */
    {
        double g[9] = { 1, 1, 0, 1, 1 + 1e-14, 0, 0, 0, 1 };
        ck_assert_int_eq(wt_mapping_homography(ctx, g, &m), WT_ERR_INVALID_ARGUMENT);
        ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "singular"));
        /* a uniform magnification by 1e13 is no such thing: det is its
         * single term, and the adjugate inverts it exactly */
        g[0] = g[4] = 1e6, g[1] = g[3] = 0, g[8] = 1e-7;
        ck_assert_int_eq(wt_mapping_homography(ctx, g, &m), WT_OK);
    }
    h[0] = NAN;
    ck_assert_int_eq(wt_mapping_homography(ctx, h, &m), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "h[0]"));
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "not finite"));
    h[0] = 1;
    h[7] = INFINITY;
    ck_assert_int_eq(wt_mapping_homography(ctx, h, &m), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "h[7]"));
    ck_assert_int_eq(wt_mapping_homography(ctx, NULL, &m), WT_ERR_NULL);
    ck_assert_int_eq(wt_mapping_homography(ctx, h, NULL), WT_ERR_NULL);

    /* collinear source triple, then destination triple */
    memcpy(src, SRC, sizeof src);
    memcpy(dst, DST, sizeof dst);
    src[2] = 16; src[3] = 16;      /* (16,16) on the diagonal (0,0)-(32,32) */
    ck_assert_int_eq(wt_mapping_perspective(ctx, src, dst, &m), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "source points 0, 1, 2 are collinear"));
    memcpy(src, SRC, sizeof src);
    dst[6] = dst[2]; dst[7] = dst[3];   /* two coincide */
    ck_assert_int_eq(wt_mapping_perspective(ctx, src, dst, &m), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "destination points"));
    memcpy(dst, DST, sizeof dst);
    dst[5] = NAN;
    ck_assert_int_eq(wt_mapping_perspective(ctx, src, dst, &m), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "non-finite"));
    /* a bow tie: the solution puts the horizon through the quadrilateral
     * (the symmetric bow tie is refused earlier, as a singular system) */
    {
        static const double bow[8] = { 0, 0, 30, 2, 4, 28, 33, 31 };
        ck_assert_int_eq(wt_mapping_perspective(ctx, SRC, bow, &m), WT_ERR_INVALID_ARGUMENT);
        ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "W changes sign"));
    }
    ck_assert_int_eq(wt_mapping_perspective(ctx, NULL, DST, &m), WT_ERR_NULL);
    ck_assert_int_eq(wt_mapping_callbacks(ctx, cb_forward, NULL, cb_inverse, NULL, &m),
                     WT_ERR_NULL);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "jacobian_det"));
    wt_context_free(ctx);
}
END_TEST

Suite *suite_mapping(void)
{
    Suite *s = suite_create("mapping");
    TCase *tc = tcase_create("mapping");
    tcase_add_test(tc, perspective_maps_the_four_points);
    tcase_add_test(tc, perspective_with_the_texture_origin_on_the_horizon);
    tcase_add_test(tc, inverse_round_trip);
    tcase_add_test(tc, points_behind_the_camera_are_invisible);
    tcase_add_test(tc, jacobian_against_finite_differences);
    tcase_add_test(tc, callbacks_equal_the_homography);
    tcase_add_test(tc, degenerate_mappings_refused);
    tcase_add_test(tc, checks_are_scale_free);
    tcase_add_test(tc, determinant_beyond_double_is_a_range_error);
    suite_add_tcase(s, tc);
    return s;
}
