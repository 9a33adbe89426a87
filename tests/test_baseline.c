/* The baseline methods (bilinear, trilinear, ewa) and their MIP pyramid:
 * the pyramid against block means, constants through every method, each
 * baseline against `direct` under magnification and minification, the
 * anisotropy clamp, bad input. */
#include "texture/mip.h"
#include "suites.h"
#include "test_util.h"
#include "wavetex.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TWO_PI 6.283185307179586

/* Figures for the reader of a test run (WAVETEX_TEST_VERBOSE=1). */
#define note(...) tu_note("baseline", __VA_ARGS__)

static const wt_method BASELINES[3] = { WT_METHOD_BILINEAR, WT_METHOD_TRILINEAR, WT_METHOD_EWA };

static wt_texture *tex_new(const float *px, size_t w, size_t h, int ch, wt_wrap wrap)
{
    wt_texture_params tp;
    wt_texture *t = NULL;
    wt_texture_params_defaults(&tp);
    tp.wrap = wrap;
    ck_assert_int_eq(wt_texture_create(NULL, px, w, h, ch, &tp, &t), WT_OK);
    return t;
}

static void homography(const double h[9], wt_mapping *m)
{
    ck_assert_int_eq(wt_mapping_homography(NULL, h, m), WT_OK);
}

/* x = k R(theta) (u - c) + (xc, yc): a uniform scale by k, rotated. */
static void map_similarity(wt_mapping *m, double k, double theta, double uc, double vc, double xc,
                           double yc)
{
    const double a = k * cos(theta), b = -k * sin(theta), c = k * sin(theta), d = k * cos(theta);
    const double h[9] = { a, b, xc - a * uc - b * vc, c, d, yc - c * uc - d * vc, 0, 0, 1 };
    homography(h, m);
}

static float *warp_ok(const wt_texture *t, const wt_mapping *m, const wt_prefilter *f, size_t w,
                      size_t h, int ch, const wt_warp_params *p, wt_warp_stats *st)
{
    wt_context *ctx = NULL;
    float *out = malloc(w * h * (size_t)ch * sizeof *out);
    wt_status s;
    ck_assert_ptr_nonnull(out);
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    s = wt_warp(ctx, t, m, f, w, h, p, out, st);
    if (s != WT_OK)
        ck_abort_msg("wt_warp (%s): %s: %s", wt_method_name(p->method), wt_status_name(s),
                     wt_context_errmsg(ctx));
    wt_context_free(ctx);
    return out;
}

START_TEST(mip_levels_are_block_means)
{
    /* Level l of the MIP pyramid is the mean of the input texels in the
     * 2^l x 2^l block it covers (fewer where an odd size's last row or
     * column has fewer), for sizes that halve and that do not (13 x 6, a
     * prime and 1 x N), down to 1 x 1: against the means computed directly
     * from the input (the pyramid averages averages, so rounding differs:
     * float storage, 1e-6 relative to values in [0, 1)). */
    static const size_t sizes[4][2] = { { 16, 16 }, { 13, 6 }, { 17, 1 }, { 1, 7 } };
    int k;
    for (k = 0; k < 4; k++) {
        const size_t w = sizes[k][0], h = sizes[k][1];
        float *px = malloc(w * h * 2 * sizeof *px);
        wt_mip *m = NULL;
        int l;
        tu_fill_f(px, w * h * 2, 40 + (uint64_t)k);
        ck_assert_int_eq(wt_mip_create(px, w, h, 2, &m), WT_OK);
        ck_assert_uint_eq(m->width[m->levels - 1], 1);
        ck_assert_uint_eq(m->height[m->levels - 1], 1);
        for (l = 0; l < m->levels; l++) {
            const size_t step = (size_t)1 << l;
            size_t x, y;
            ck_assert_uint_eq(m->width[l], (w + step - 1) / step);
            ck_assert_uint_eq(m->height[l], (h + step - 1) / step);
            for (y = 0; y < m->height[l]; y++)
                for (x = 0; x < m->width[l]; x++) {
                    /* the block's texels along each axis, as the halving
                     * leaves them: the last of an odd size stands alone */
                    double want[2] = { 0, 0 }, wsum = 0, got[4];
                    size_t i, j;
                    int c;
                    for (j = y * step; j < (y + 1) * step && j < h; j++)
                        for (i = x * step; i < (x + 1) * step && i < w; i++) {
                            /* weight: the product of the halvings' shares */
                            double wt = 1;
                            size_t n, a;
                            int s;
                            for (s = 0, n = w, a = i; s < l; s++, n = (n + 1) / 2, a /= 2)
                                wt *= (a | 1) < n ? 0.5 : 1.0;
                            for (s = 0, n = h, a = j; s < l; s++, n = (n + 1) / 2, a /= 2)
                                wt *= (a | 1) < n ? 0.5 : 1.0;
                            for (c = 0; c < 2; c++)
                                want[c] += wt * px[(j * w + i) * 2 + (size_t)c];
                            wsum += wt;
                        }
                    ck_assert_double_eq_tol(wsum, 1, 1e-12);
                    wt_mip_texel(m, WT_WRAP_PERIODIC, (const float[4]){ 0, 0, 0, 0 }, l,
                                 (int64_t)x, (int64_t)y, got);
                    for (c = 0; c < 2; c++)
                        if (!(fabs(got[c] - want[c]) <= 1e-6))
                            ck_abort_msg("%zux%zu level %d texel (%zu, %zu) channel %d: %.9g, "
                                         "block mean %.9g",
                                         w, h, l, x, y, c, got[c], want[c]);
                }
        }
        wt_mip_free(m);
        free(px);
    }
    wt_mip_free(NULL);
}
END_TEST

START_TEST(mip_wraps)
{
    /* A lookup outside a level follows the texture's wrap at the level's
     * size: periodic repeats, mirror reflects (texel -1 is texel 0), clamp
     * repeats the edge, border gives the border colour; bilinear at a
     * texel centre is that texel. */
    float px[6 * 4];
    const float border[4] = { 7, 7, 7, 7 };
    wt_mip *m = NULL;
    double a[4], b[4];
    int i;
    for (i = 0; i < 24; i++)
        px[i] = (float)i;
    ck_assert_int_eq(wt_mip_create(px, 6, 4, 1, &m), WT_OK);
    wt_mip_texel(m, WT_WRAP_PERIODIC, border, 0, -1, 4, a);
    ck_assert_double_eq(a[0], 5);
    wt_mip_texel(m, WT_WRAP_MIRROR, border, 0, -1, -2, a);
    ck_assert_double_eq(a[0], 6);
    wt_mip_texel(m, WT_WRAP_CLAMP, border, 0, 9, -3, a);
    ck_assert_double_eq(a[0], 5);
    wt_mip_texel(m, WT_WRAP_BORDER, border, 0, 6, 0, a);
    ck_assert_double_eq(a[0], 7);
    wt_mip_texel(m, WT_WRAP_PERIODIC, border, 1, 3, 0, a);   /* level 1 is 3 x 2 */
    wt_mip_texel(m, WT_WRAP_PERIODIC, border, 1, 0, 0, b);
    ck_assert_double_eq(a[0], b[0]);
    wt_mip_bilinear(m, WT_WRAP_PERIODIC, border, 0, 2.5, 1.5, a);
    ck_assert_double_eq(a[0], 8);
    wt_mip_bilinear(m, WT_WRAP_PERIODIC, border, 0, 3, 1.5, a);   /* between 8 and 9 */
    ck_assert_double_eq_tol(a[0], 8.5, 1e-12);
    wt_mip_free(m);
    ck_assert_int_eq(wt_mip_create(px, 0, 4, 1, &m), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_null(m);
    ck_assert_int_eq(wt_mip_create(NULL, 6, 4, 1, &m), WT_ERR_INVALID_ARGUMENT);
}
END_TEST

START_TEST(constants_come_back_from_every_method)
{
    /* A constant texture through every method (the baselines and the
     * others), magnified 3x, minified 6x with a rotation, and on a plane to
     * a horizon inside the image (sky and the horizon rule's far part; the
     * background is the constant too), every wrap: the constant, to float
     * rounding (1e-6). The
     * wavelet method only on the first scene at 6 x 6 (a millisecond per
     * pixel). */
    static const wt_wrap wraps[4] = { WT_WRAP_PERIODIC, WT_WRAP_MIRROR, WT_WRAP_CLAMP,
                                      WT_WRAP_BORDER };
    static const float val[3] = { 0.7f, 0.2f, 0.45f };
    static const wt_method methods[7] = { WT_METHOD_BILINEAR, WT_METHOD_TRILINEAR, WT_METHOD_EWA,
                                          WT_METHOD_INTERP,   WT_METHOD_DIRECT,    WT_METHOD_DIRECT_D6,
                                          WT_METHOD_WAVELET };
    float px[24 * 20 * 3];
    int i, w, sc, k;
    for (i = 0; i < 24 * 20; i++)
        memcpy(px + 3 * i, val, sizeof val);
    for (w = 0; w < 4; w++) {
        wt_texture *t = tex_new(px, 24, 20, 3, wraps[w]);
        for (sc = 0; sc < 3; sc++)
            for (k = 0; k < 7; k++) {
                const size_t n = methods[k] == WT_METHOD_WAVELET ? 6 : 16;
                wt_mapping m;
                wt_prefilter f;
                wt_warp_params p;
                float *out;
                size_t j;
                if (methods[k] == WT_METHOD_WAVELET && sc > 0)
                    continue;
                if (sc == 0) {
                    map_similarity(&m, 3, 0, 12, 10, 8, 8);
                } else if (sc == 1) {
                    map_similarity(&m, 1.0 / 6, 0.4, 12, 10, 8, 8);
                } else {
                    /* a ground plane, W = 0.1 v + 0.2, y = 3 + 2 / W: the
                     * horizon at row 3, sky above it, the far rule below */
                    const double h[9] = { 1, 0.8, -12 + 1.6, 0, 0.3, 0.6 + 2, 0, 0.1, 0.2 };
                    homography(h, &m);
                }
                wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
                wt_warp_params_defaults(&p);
                p.method = methods[k];
                p.horizon_periods = 0.5;
                for (i = 0; i < 3; i++)   /* the same constant outside and beyond */
                    p.border[i] = p.background[i] = val[i];
                out = warp_ok(t, &m, &f, n, n, 3, &p, NULL);
                for (j = 0; j < n * n * 3; j++)
                    if (!(fabs(out[j] - val[j % 3]) <= 1e-6))
                        ck_abort_msg("%s, wrap %d, scene %d: output %zu = %.9g, want %.9g",
                                     wt_method_name(methods[k]), (int)wraps[w], sc, j, out[j],
                                     val[j % 3]);
                free(out);
            }
        wt_texture_free(t);
    }
}
END_TEST

/* T = 0.5 + 0.25 sin(2 pi u / P) cos(2 pi v / P) at the texel centres, P =
 * the side: the largest step between neighbours is G = 0.25 2 pi / P and
 * |T_uu + T_vv| <= LAP = 0.25 * 2 (2 pi / P)^2. */
static void smooth_texture(float *px, size_t n)
{
    size_t i, j;
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++)
            px[j * n + i] = (float)(0.5 + 0.25 * sin(TWO_PI * ((double)i + 0.5) / (double)n) *
                                              cos(TWO_PI * ((double)j + 0.5) / (double)n));
}

static double run_against_direct(const wt_texture *t, const wt_mapping *m, size_t n, wt_method method,
                                 double *mean_abs, wt_warp_stats *st)
{
    wt_prefilter f;
    wt_warp_params p;
    float *ref, *out;
    double worst = 0, sum = 0;
    size_t i;
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    wt_warp_params_defaults(&p);
    p.method = WT_METHOD_DIRECT;
    p.horizon_periods = 1e9;
    ref = warp_ok(t, m, &f, n, n, 1, &p, NULL);
    p.method = method;
    out = warp_ok(t, m, &f, n, n, 1, &p, st);
    for (i = 0; i < n * n; i++) {
        const double d = fabs((double)out[i] - ref[i]);
        worst = fmax(worst, d);
        sum += d;
    }
    *mean_abs = sum / (double)(n * n);
    free(ref);
    free(out);
    return worst;
}

START_TEST(baselines_against_direct_magnified)
{
    /* Magnified 4x (rotated 0.3): the texel-centre model of `direct` is
     * then the texel under the pixel, blended with its neighbour only near
     * texel edges (the gaussian is a quarter texel wide there), while the
     * baselines interpolate bilinearly between texel centres (level 0; ewa
     * adds its one-texel widening). Both are within one neighbour step G of
     * the texel they sit in, bilinear and trilinear within another G of
     * each other's texels: |baseline - direct| <= 2 G (ewa: 3 G, its
     * ellipse reaching a texel further), where G = 0.25 2 pi / 64 = 0.0245;
     * on average well under G. Trilinear is level 0 here: bilinear's
     * image exactly. */
    const double G = 0.25 * TWO_PI / 64;
    float px[64 * 64];
    wt_texture *t;
    wt_mapping m;
    float *bil = NULL;
    int k;
    smooth_texture(px, 64);
    t = tex_new(px, 64, 64, 1, WT_WRAP_PERIODIC);
    map_similarity(&m, 4, 0.3, 32, 32, 24, 24);
    for (k = 0; k < 3; k++) {
        wt_warp_stats st;
        double mean_abs, worst = run_against_direct(t, &m, 48, BASELINES[k], &mean_abs, &st);
        const double tol = (BASELINES[k] == WT_METHOD_EWA ? 3 : 2) * G;
        note("%s magnified 4x: max |diff| %.4g (tol %.4g), mean %.4g", wt_method_name(BASELINES[k]),
             worst, tol, mean_abs);
        if (!(worst <= tol && mean_abs <= 0.5 * G))
            ck_abort_msg("%s magnified: max |diff| %.4g (tol %.4g), mean %.4g (tol %.4g)",
                         wt_method_name(BASELINES[k]), worst, tol, mean_abs, 0.5 * G);
        ck_assert_double_gt(st.texels_mean, 0);
    }
    {
        wt_prefilter f;
        wt_warp_params p;
        float *tri;
        wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
        wt_warp_params_defaults(&p);
        p.method = WT_METHOD_BILINEAR;
        bil = warp_ok(t, &m, &f, 48, 48, 1, &p, NULL);
        p.method = WT_METHOD_TRILINEAR;
        tri = warp_ok(t, &m, &f, 48, 48, 1, &p, NULL);
        ck_assert_mem_eq(bil, tri, 48 * 48 * sizeof *bil);
        free(tri);
    }
    free(bil);
    wt_texture_free(t);
}
END_TEST

START_TEST(baselines_against_direct_minified)
{
    /* Minified by S = 4 (rotated 0.3), a 128-texel period: every method is a
     * low-pass filter of T, and for a smooth T one of second moment s^2 per
     * axis gives T + s^2 / 2 Lap T + O(s^4 T''''), so two of them differ by
     * about |s_a^2 - s_b^2| / 2 LAP, LAP = 0.25 * 2 (2 pi / 128)^2 = 1.2e-3.
     * direct: the gaussian of sigma 0.5 S texels, s^2 = S^2 / 4 = 4;
     * bilinear: a point sample (the tent's 1/6), |diff| <= 4 / 2 LAP = 2.4e-3;
     * trilinear: levels 2 and 3, box plus tent, s^2 between 4^2 / 4 and
     * 4^3 / 4 (8 and 16 with the boxes' -1/12), |diff| <= (16 - 4) / 2 LAP =
     * 7.2e-3; ewa: the same gaussian plus its one-texel widening at level
     * 2 or 3 (at most 4^3 / 16 = 4 more), |diff| <= 4 / 2 LAP = 2.4e-3. Each
     * tolerance is that bound times 1.5 for the fourth-order terms. The
     * bounds are met with room to see an error of half a texel in the
     * coordinates (0.25 2 pi / 128 / 2 = 6e-3 on the gradient's peak) for
     * bilinear and ewa. */
    const double LAP = 0.25 * 2 * (TWO_PI / 128) * (TWO_PI / 128);
    static const double var_gap[3] = { 4, 12, 4 };
    float *px = malloc(128 * 128 * sizeof *px);
    wt_texture *t;
    wt_mapping m;
    int k;
    smooth_texture(px, 128);
    t = tex_new(px, 128, 128, 1, WT_WRAP_PERIODIC);
    map_similarity(&m, 0.25, 0.3, 64, 64, 16, 16);
    for (k = 0; k < 3; k++) {
        wt_warp_stats st;
        double mean_abs, worst = run_against_direct(t, &m, 32, BASELINES[k], &mean_abs, &st);
        const double tol = 1.5 * var_gap[k] / 2 * LAP;
        note("%s minified 4x: max |diff| %.4g (tol %.4g), mean %.4g, %.1f texels per pixel",
             wt_method_name(BASELINES[k]), worst, tol, mean_abs, st.texels_mean);
        if (!(worst <= tol))
            ck_abort_msg("%s minified 4x: max |diff| %.4g (tol %.4g), mean %.4g",
                         wt_method_name(BASELINES[k]), worst, tol, mean_abs);
    }
    wt_texture_free(t);
    free(px);
}
END_TEST

START_TEST(ewa_anisotropy_clamp)
{
    /* A footprint 32 texels long and 1 wide (x = u / 32 + 0.13, y = v) on
     * T = 0.5 + 0.4 cos(2 pi u / 128), constant along v. With max_aniso 64
     * the ellipse keeps its shape at level 0 and reads about pi R 32 R
     * texels (R = 2, plus its one-texel widening); with max_aniso 4 its
     * minor axis grows to a quarter of the major, the level rises to
     * log2(32 / 4) = 3 and it reads several times fewer. Along v nothing
     * changes the value (T is constant there), so against direct only the
     * blur along u counts: by the second-moment rule of the minified test,
     * |diff| <= dvar / 2 max|T''| with max|T''| = 0.4 (2 pi / 128)^2; dvar
     * <= 1 texel^2 at level 0 (the widening), and at level 3 the 8-texel
     * box (63 / 12) plus the widening of one level-3 texel on a semi-axis of
     * 8 (about 4 texel^2 on sigma^2 = 256): dvar <= 10. Tolerances: those
     * bounds times 1.5. */
    const double T2 = 0.4 * (TWO_PI / 128) * (TWO_PI / 128);
    float px[128 * 16];
    wt_texture *t;
    wt_mapping m;
    wt_prefilter f;
    wt_warp_params p;
    wt_warp_stats s64, s4, sd;
    float *ref, *a, *b;
    const double h[9] = { 1.0 / 32, 0, 0.13, 0, 1, 0, 0, 0, 1 };
    double ea = 0, eb = 0, spread = 0;
    size_t i, j;
    for (j = 0; j < 16; j++)
        for (i = 0; i < 128; i++)
            px[j * 128 + i] = (float)(0.5 + 0.4 * cos(TWO_PI * ((double)i + 0.5) / 128));
    t = tex_new(px, 128, 16, 1, WT_WRAP_PERIODIC);
    homography(h, &m);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    wt_warp_params_defaults(&p);
    p.horizon_periods = 1e9;
    p.method = WT_METHOD_DIRECT;
    ref = warp_ok(t, &m, &f, 8, 8, 1, &p, &sd);
    p.method = WT_METHOD_EWA;
    p.max_aniso = 64;
    a = warp_ok(t, &m, &f, 8, 8, 1, &p, &s64);
    p.max_aniso = 4;
    b = warp_ok(t, &m, &f, 8, 8, 1, &p, &s4);
    for (i = 0; i < 64; i++) {
        ea = fmax(ea, fabs(a[i] - ref[i]));
        eb = fmax(eb, fabs(b[i] - ref[i]));
        spread = fmax(spread, fabs(ref[i] - 0.5));
    }
    note("ewa aniso 32: max_aniso 64: %.1f texels, max |diff| %.3g; max_aniso 4: %.1f texels, "
         "%.3g (direct: %.1f texels, values 0.5 +- %.3f)",
         s64.texels_mean, ea, s4.texels_mean, eb, sd.texels_mean, spread);
    ck_assert_double_gt(spread, 0.2);   /* the scene is not the mean everywhere */
    ck_assert_double_gt(s64.texels_mean, 4 * s4.texels_mean);
    ck_assert_double_le(ea, 1.5 * 0.5 * 1 * T2);
    ck_assert_double_le(eb, 1.5 * 0.5 * 10 * T2);
    free(ref);
    free(a);
    free(b);
    wt_texture_free(t);
}
END_TEST

START_TEST(bad_input_is_refused)
{
    /* max_aniso outside 1..1024 or not finite, and an unknown method, are
     * refused with messages that name them. */
    static const double bad[4] = { 0.5, 2000, NAN, INFINITY };
    float px[16] = { 0 }, out[4];
    wt_texture *t = tex_new(px, 4, 4, 1, WT_WRAP_PERIODIC);
    wt_context *ctx = NULL;
    wt_mapping m;
    wt_prefilter f;
    wt_warp_params p;
    int i;
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    map_similarity(&m, 1, 0, 0, 0, 0, 0);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    for (i = 0; i < 4; i++) {
        wt_warp_params_defaults(&p);
        p.method = WT_METHOD_EWA;
        p.max_aniso = bad[i];
        ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 2, 2, &p, out, NULL), WT_ERR_INVALID_ARGUMENT);
        ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "max_aniso"));
    }
    wt_warp_params_defaults(&p);
    ck_assert_double_eq(p.max_aniso, 8);
    p.method = (wt_method)7;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 2, 2, &p, out, NULL), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "unknown method"));
    ck_assert_str_eq(wt_method_name(WT_METHOD_EWA), "ewa");
    ck_assert_str_eq(wt_method_name(WT_METHOD_BILINEAR), "bilinear");
    ck_assert_str_eq(wt_method_name(WT_METHOD_TRILINEAR), "trilinear");
    ck_assert_str_eq(wt_method_name((wt_method)99), "unknown");
    wt_context_free(ctx);
    wt_texture_free(t);
}
END_TEST

Suite *suite_baseline(void)
{
    Suite *s = suite_create("baseline");
    TCase *tc = tcase_create("baseline");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, mip_levels_are_block_means);
    tcase_add_test(tc, mip_wraps);
    tcase_add_test(tc, constants_come_back_from_every_method);
    tcase_add_test(tc, baselines_against_direct_magnified);
    tcase_add_test(tc, baselines_against_direct_minified);
    tcase_add_test(tc, ewa_anisotropy_clamp);
    tcase_add_test(tc, bad_input_is_refused);
    suite_add_tcase(s, tc);
    return s;
}
