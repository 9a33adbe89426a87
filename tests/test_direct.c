/* wt_warp with the direct methods (texel-centre sum, D6 reconstruction
 * integral): constants, the blur of a narrow filter, brute force, the
 * horizon rule, the wrap modes, bad input. */
#include "scene/scene.h"
#include "transform/phi.h"
#include "warp/warp.h"
#include "suites.h"
#include "test_util.h"
#include "texture/texture.h"
#include "wavetex.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define TW 32
#define TH 32
#define TWO_PI 6.283185307179586

static const float CONST3[3] = { 0.7f, 0.2f, 0.45f };

/* Constants come back as S / W with S = c W: float output rounding
 * (6e-8) and the float V0 coefficients (6e-8) only; 1e-6 relative. */
#define CONST_TOL 1e-6

static wt_texture *make_tex(const float *px, int ch, wt_wrap wrap)
{
    wt_texture_params tp;
    wt_texture *t = NULL;
    wt_texture_params_defaults(&tp);
    tp.wrap = wrap;
    ck_assert_int_eq(wt_texture_create(NULL, px, TW, TH, ch, &tp, &t), WT_OK);
    return t;
}

static wt_texture *const_tex(wt_wrap wrap)
{
    float px[TW * TH * 3];
    int i, c;
    for (i = 0; i < TW * TH; i++)
        for (c = 0; c < 3; c++)
            px[i * 3 + c] = CONST3[c];
    return make_tex(px, 3, wrap);
}

/* 0.5 + 0.25 sin(2 pi u / 32) cos(2 pi v / 32) at the texel centres;
 * |T_uu + T_vv| <= 0.25 * 2 * (2 pi / 32)^2. */
static void smooth_pixels(float *px)
{
    int i, j;
    for (j = 0; j < TH; j++)
        for (i = 0; i < TW; i++)
            px[j * TW + i] = (float)(0.5 + 0.25 * sin(TWO_PI * (i + 0.5) / TW) *
                                               cos(TWO_PI * (j + 0.5) / TH));
}
#define SMOOTH_LAPLACIAN (0.25 * 2 * (TWO_PI / TW) * (TWO_PI / TW))

static void homography(const double h[9], wt_mapping *m)
{
    ck_assert_int_eq(wt_mapping_homography(NULL, h, m), WT_OK);
}

static void params_for(wt_warp_params *p, wt_method method, const float *colour)
{
    int c;
    wt_warp_params_defaults(p);
    p->method = method;
    for (c = 0; c < 3 && colour; c++) {
        p->background[c] = colour[c];
        p->border[c] = colour[c];
    }
}

static float *warp_ok(const wt_texture *t, const wt_mapping *m, const wt_prefilter *f, size_t w,
                      size_t h, const wt_warp_params *p, wt_warp_stats *st)
{
    wt_texture_info info;
    wt_context *ctx = NULL;
    float *out;
    wt_status s;
    wt_texture_get_info(t, &info);
    out = malloc(w * h * (size_t)info.channels * sizeof *out);
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    s = wt_warp(ctx, t, m, f, w, h, p, out, st);
    if (s != WT_OK)
        ck_abort_msg("wt_warp: %s: %s", wt_status_name(s), wt_context_errmsg(ctx));
    wt_context_free(ctx);
    return out;
}

/* ---- The scenes. */
static void scene_identity(double h[9])
{
    static const double v[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    memcpy(h, v, sizeof v);
}

static void scene_rotation(double h[9])
{
    /* 0.5 rad about the texture centre (16, 16), scale 0.8 */
    double c = 0.8 * cos(0.5), s = 0.8 * sin(0.5);
    double v[9] = { c, -s, 16 - 16 * c + 16 * s, s, c, 16 - 16 * s - 16 * c, 0, 0, 1 };
    memcpy(h, v, sizeof v);
}

static void scene_perspective(wt_mapping *m)
{
    /* the texture square onto a trapezoid shrinking 3.5x towards its top */
    static const double src[8] = { 0, 0, 32, 0, 32, 32, 0, 32 };
    static const double dst[8] = { 10, 2, 14, 2, 23, 23, 1, 23 };
    ck_assert_int_eq(wt_mapping_perspective(NULL, src, dst, m), WT_OK);
}

/* A ground plane seen to its horizon: W = 0.1 v + 0.2, x = xc + s (u - 16) / W,
 * y = yh + b / W; the horizon is the row y = yh, the sky above it. */
static void scene_horizon(double h[9], double s, double xc, double yh, double b)
{
    double v[9] = { s, xc * 0.1, -16 * s + xc * 0.2, 0, yh * 0.1, yh * 0.2 + b, 0, 0.1, 0.2 };
    memcpy(h, v, sizeof v);
}

static void scene_scale(double h[9], double k, double u_off, double v_off)
{
    /* x = k (u - u_off) */
    double v[9] = { k, 0, -k * u_off, 0, k, -k * v_off, 0, 0, 1 };
    memcpy(h, v, sizeof v);
}

static double max_rel_to_const(const float *out, size_t pixels)
{
    double e = 0;
    size_t i;
    int c;
    for (i = 0; i < pixels; i++)
        for (c = 0; c < 3; c++) {
            double d = fabs(out[i * 3 + c] - CONST3[c]) / CONST3[c];
            if (!(d <= e)) e = d;   /* NaN counts as an error */
        }
    return e;
}

static void check_constant(const wt_mapping *m, size_t w, size_t h, wt_method method,
                           wt_wrap wrap, wt_filter_kind kind, double horizon_periods,
                           const char *what)
{
    wt_texture *t = const_tex(wrap);
    wt_prefilter f;
    wt_warp_params p;
    float *out;
    double e;
    wt_prefilter_defaults(&f, kind);
    params_for(&p, method, CONST3);
    p.horizon_periods = horizon_periods;
    out = warp_ok(t, m, &f, w, h, &p, NULL);
    e = max_rel_to_const(out, w * h);
    if (!(e <= CONST_TOL))
        ck_abort_msg("%s: method %d wrap %d filter %s: constant off by %g", what, (int)method,
                     (int)wrap, wt_prefilter_name(kind), e);
    free(out);
    wt_texture_free(t);
}

START_TEST(constant_comes_back_under_every_scene)
{
    static const wt_method methods[] = { WT_METHOD_DIRECT, WT_METHOD_DIRECT_D6, WT_METHOD_WAVELET };
    wt_method method = methods[_i];
    int wraps = 4;
    wt_mapping m;
    double h[9];
    int wrap, k;
    for (wrap = 0; wrap < wraps; wrap++) {
        scene_identity(h);
        homography(h, &m);
        check_constant(&m, 12, 12, method, (wt_wrap)wrap, WT_FILTER_GAUSSIAN, 4, "identity");
        scene_rotation(h);
        homography(h, &m);
        check_constant(&m, 12, 12, method, (wt_wrap)wrap, WT_FILTER_GAUSSIAN, 4, "rotation");
        scene_perspective(&m);
        check_constant(&m, 24, 24, method, (wt_wrap)wrap, WT_FILTER_GAUSSIAN, 4, "perspective");
        /* magnification x50 near the texture's corner (the seam of the wrap) */
        scene_scale(h, 50, -0.08, -0.08);
        homography(h, &m);
        check_constant(&m, 8, 8, method, (wt_wrap)wrap, WT_FILTER_GAUSSIAN, 4, "magnify x50");
        /* minification x1000: each pixel covers ~1000 periods, all far */
        scene_scale(h, 1e-3, 0, 0);
        homography(h, &m);
        check_constant(&m, 4, 4, method, (wt_wrap)wrap, WT_FILTER_GAUSSIAN, 4, "minify x1000");
    }
    /* The horizon inside the image: sky rows, far band, near rows. The D6
     * quadrature is ~64x the texel sum's cost per texel: two wraps for it. */
    scene_horizon(h, 1, 8, 3, 2);
    homography(h, &m);
    for (wrap = 0; wrap < wraps; wrap++)
        if ((method == WT_METHOD_DIRECT) ||
            (method == WT_METHOD_DIRECT_D6 && (wrap == WT_WRAP_PERIODIC || wrap == WT_WRAP_CLAMP)) ||
            (method == WT_METHOD_WAVELET))
            check_constant(&m, 16, 12, method, (wt_wrap)wrap, WT_FILTER_GAUSSIAN, 4, "horizon");
    /* Every named filter (negative lobes included) on the hard scenes. */
    if (method == WT_METHOD_DIRECT)
        for (k = 0; k < WT_FILTER_USER; k++) {
            scene_perspective(&m);
            check_constant(&m, 24, 24, method, WT_WRAP_PERIODIC, (wt_filter_kind)k, 4,
                           "perspective");
            homography(h, &m);
            check_constant(&m, 16, 12, method, WT_WRAP_PERIODIC, (wt_filter_kind)k, 4,
                           "horizon");
        }
}
END_TEST

START_TEST(minification_far_rule_agrees_with_the_full_sum)
{
    /* x1000 with a box filter: a pixel covers exactly 1000 x 1000 texel
     * centres. With horizon_periods = 2000 the pixel is near and summed in
     * full (1e6 texels); with 4 it is far: the mean. The window holds 31 x 31
     * whole periods plus strips 8 texels wide, so its mean differs from the
     * texture's by at most (1 - (992/1000)^2) * max|T - mean| < 0.016 * 0.5. */
    float px[TW * TH];
    wt_texture *t;
    wt_mapping m;
    wt_prefilter f;
    wt_warp_params p;
    wt_warp_stats st;
    wt_texture_view view;
    double h[9];
    float *near, *far;
    int i;
    tu_fill_f(px, TW * TH, 41);
    t = make_tex(px, 1, WT_WRAP_PERIODIC);
    wt_texture_get_view(t, &view);
    scene_scale(h, 1e-3, 0, 0);
    homography(h, &m);
    wt_prefilter_defaults(&f, WT_FILTER_BOX);
    params_for(&p, WT_METHOD_DIRECT, NULL);
    p.horizon_periods = 2000;
    near = warp_ok(t, &m, &f, 4, 4, &p, &st);
    ck_assert_double_ge(st.texels_mean, 1e6);
    p.horizon_periods = 4;
    far = warp_ok(t, &m, &f, 4, 4, &p, &st);
    ck_assert_double_eq(st.texels_max, 0);
    for (i = 0; i < 16; i++) {
        ck_assert_double_eq_tol(far[i], view.mean[0], 1e-6);
        ck_assert_double_eq_tol(near[i], view.mean[0], 0.008);
    }
    free(near);
    free(far);
    wt_texture_free(t);
}
END_TEST

static double max_abs_err(const float *a, const float *b, size_t n)
{
    double e = 0;
    size_t i;
    for (i = 0; i < n; i++)
        if (!(fabs((double)a[i] - b[i]) <= e)) e = fabs((double)a[i] - b[i]);
    return e;
}

START_TEST(footprint_box_holds_the_near_part)
{
    /* The ground plane to its horizon: the near part of each pixel is cut
     * by the far line (horizon rule) and, above, by the sky. Every texel
     * centre where F_near != 0, searched in a window holding the whole near
     * plane of the view (|u - 16| <= 10 W, v <= 92 at horizon_periods 4),
     * must lie in the footprint box less its fixed one-texel pad (the box the
     * direct methods use), and pixels without a near part have none. */
    float px[TW * TH];
    wt_texture *t;
    wt_scene sc;
    wt_footprint fp;
    double h[9];
    size_t x, y;
    long i, j, nonzero = 0;
    tu_fill_f(px, TW * TH, 2);
    t = make_tex(px, 1, WT_WRAP_PERIODIC);
    memset(&sc, 0, sizeof sc);
    sc.texture = t;
    wt_texture_get_view(t, &sc.tex);
    scene_horizon(h, 1, 8, 3, 2);
    homography(h, &sc.map);
    wt_prefilter_defaults(&sc.filter, WT_FILTER_GAUSSIAN);
    sc.filter_half_side = wt_prefilter_half_side(&sc.filter);
    wt_warp_params_defaults(&sc.params);
    sc.params.method = WT_METHOD_DIRECT;
    sc.far_det = 1.0 / (sc.params.horizon_periods * TW * TH);
    sc.h_integral = wt_prefilter_screen_integral(&sc);   /* as wt_scene_init sets it */
    sc.out_w = 16;
    sc.out_h = 12;
    for (y = 0; y < 12; y++)
        for (x = 0; x < 16; x++) {
            double x0 = x + 0.5, y0 = y + 0.5;
            ck_assert_int_eq(wt_footprint_of(&sc, x0, y0, &fp), WT_OK);
            for (j = -8; j < 100; j++)
                for (i = -110; i < 140; i++) {
                    double u = i + 0.5, v = j + 0.5;
                    if (wt_warped_filter_near(&sc, x0, y0, u, v) == 0)
                        continue;
                    nonzero++;
                    if (!fp.has_near || u < fp.u0 + 1 || u > fp.u1 - 1 || v < fp.v0 + 1 ||
                        v > fp.v1 - 1)
                        ck_abort_msg("pixel (%zu, %zu): near texel centre (%g, %g) outside the "
                                     "box [%g, %g] x [%g, %g] (has_near %d)", x, y, u, v,
                                     fp.u0 + 1, fp.u1 - 1, fp.v0 + 1, fp.v1 - 1, fp.has_near);
                }
            /* the sky row has no near part and all of h's weight as sky */
            if (y == 0) {
                ck_assert_int_eq(fp.has_near, 0);
                ck_assert_double_eq(fp.far_weight, 0);
                ck_assert_double_gt(fp.sky_weight, 0);
            }
        }
    ck_assert_int_gt(nonzero, 1000);
    wt_texture_free(t);
}
END_TEST

START_TEST(narrow_gaussian_gives_back_the_texels)
{
    /* Identity, gaussian sigma 0.3 px: the output is the texture blurred by
     * the filter. For the smooth texture the blur's error is m2 / 2 *
     * |T_uu + T_vv| with m2 the filter's second moment per axis: for the
     * texel sum the discrete one (neighbours weigh exp(-1/0.18) = 0.004:
     * m2 ~ 0.0077, error ~7e-5), for the D6 integral the continuous one
     * (m2 = sigma^2 = 0.09, error ~9e-4; the D6 reconstruction's own blur,
     * 2 Var(phi(n)) ~ 2e-5, is negligible). 25 % margin for the neglected
     * fourth-order terms, plus float rounding. */
    float px[TW * TH];
    wt_texture *t;
    wt_mapping m;
    wt_prefilter f;
    wt_warp_params p;
    double h[9], wsum = 0, m2 = 0, tol[2];
    int dx, dy, meth;
    smooth_pixels(px);
    t = make_tex(px, 1, WT_WRAP_PERIODIC);
    scene_identity(h);
    homography(h, &m);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    f.sigma = 0.3;
    for (dy = -2; dy <= 2; dy++)
        for (dx = -2; dx <= 2; dx++) {
            double w = wt_prefilter_eval(&f, dx, dy);
            wsum += w;
            m2 += w * dx * dx;
        }
    m2 /= wsum;
    tol[0] = 1.25 * m2 / 2 * SMOOTH_LAPLACIAN + 1e-6;
    tol[1] = 1.25 * f.sigma * f.sigma / 2 * SMOOTH_LAPLACIAN + 1e-6;
    for (meth = 0; meth < 2; meth++) {
        float *out;
        params_for(&p, meth ? WT_METHOD_DIRECT_D6 : WT_METHOD_DIRECT, NULL);
        out = warp_ok(t, &m, &f, TW, TH, &p, NULL);
        ck_assert_double_le(max_abs_err(out, px, TW * TH), tol[meth]);
        free(out);
    }
    wt_texture_free(t);
}
END_TEST

/* Periodic texel (ix, iy) channel c of an interleaved plane. */
static double texel(const float *px, int ch, long ix, long iy, int c)
{
    long x = ((ix % TW) + TW) % TW, y = ((iy % TH) + TH) % TH;
    return px[(y * TW + x) * ch + c];
}

START_TEST(texel_sum_equals_brute_force)
{
    /* For affine and (mild) perspective maps without far or sky parts, the
     * texel-centre sum over the footprint box must equal the sum over a
     * window far larger than any footprint: the box may not lose a texel
     * with non-zero weight. Same terms, different order: float output
     * rounding only, 1e-6 relative. */
    static const wt_filter_kind kinds[3] = { WT_FILTER_GAUSSIAN, WT_FILTER_LANCZOS3,
                                             WT_FILTER_BOX };
    float px[TW * TH * 2];
    wt_texture *t;
    wt_mapping maps[2];
    double affine[9] = { 0.7, 0.3, 2, -0.25, 0.8, 3, 0, 0, 1 };
    int mi, ki;
    tu_fill_f(px, TW * TH * 2, 77);
    t = make_tex(px, 2, WT_WRAP_PERIODIC);
    homography(affine, &maps[0]);
    {
        /* mild: every footprint of the 20 x 20 output lies well inside the
         * brute-force window */
        static const double src[8] = { 0, 0, 32, 0, 32, 32, 0, 32 };
        static const double dst[8] = { 3, 1, 17, 1, 20, 19, 0, 19 };
        ck_assert_int_eq(wt_mapping_perspective(NULL, src, dst, &maps[1]), WT_OK);
    }
    for (mi = 0; mi < 2; mi++)
        for (ki = 0; ki < 3; ki++) {
            const wt_mapping *m = &maps[mi];
            const size_t W = 20, H = 20;
            wt_prefilter f;
            wt_warp_params p;
            float *out;
            size_t x, y;
            wt_prefilter_defaults(&f, kinds[ki]);
            params_for(&p, WT_METHOD_DIRECT, NULL);
            out = warp_ok(t, m, &f, W, H, &p, NULL);
            for (y = 0; y < H; y++)
                for (x = 0; x < W; x++) {
                    double x0 = x + 0.5, y0 = y + 0.5, s[2] = { 0, 0 }, wsum = 0;
                    long i, j;
                    int c;
                    for (j = -48; j < 80; j++)
                        for (i = -48; i < 80; i++) {
                            double u = i + 0.5, v = j + 0.5, X, Y, det, F;
                            if (!wt_map_forward(m, u, v, &X, &Y))
                                continue;
                            wt_map_jacobian(m, u, v, &det);
                            F = det * wt_prefilter_eval(&f, X - x0, Y - y0);
                            if (F == 0) continue;
                            for (c = 0; c < 2; c++)
                                s[c] += F * texel(px, 2, i, j, c);
                            wsum += F;
                        }
                    if (wsum == 0) {
                        /* no centre in the support: the documented fallback,
                         * the texel containing tau^-1(x0) */
                        double u, v;
                        ck_assert_int_eq(wt_map_inverse(m, x0, y0, &u, &v), 1);
                        for (c = 0; c < 2; c++)
                            s[c] = texel(px, 2, (long)floor(u), (long)floor(v), c);
                        wsum = 1;
                    }
                    for (c = 0; c < 2; c++) {
                        double ref = s[c] / wsum;
                        if (!(fabs(out[(y * W + x) * 2 + c] - ref) <= 1e-6 * (fabs(ref) + 1e-3)))
                            ck_abort_msg("map %d filter %s pixel (%zu, %zu) channel %d: %.9g vs "
                                         "brute force %.9g", mi, wt_prefilter_name(kinds[ki]),
                                         x, y, c, out[(y * W + x) * 2 + c], ref);
                    }
                }
            free(out);
        }
    wt_texture_free(t);
}
END_TEST

/* T_rec(u, v) = sum_k T0[k] phi(u - 1/2 - kx) phi(v - 1/2 - ky), written
 * out independently of lib/methods/direct.c (periodic image of period pw x ph). */
static double t_rec(const wt_texture_view *tv, double u, double v)
{
    long kx, ky, bx = (long)floor(u - 0.5), by = (long)floor(v - 0.5);
    long pw = (long)tv->pw, ph = (long)tv->ph;
    double s = 0;
    for (ky = by - 6; ky <= by + 1; ky++)
        for (kx = bx - 6; kx <= bx + 1; kx++) {
            double a = wt_phi(u - 0.5 - kx) * wt_phi(v - 0.5 - ky);
            if (a != 0)
                s += a * tv->v0[((ky % ph + ph) % ph) * pw + ((kx % pw) + pw) % pw];
        }
    return s;
}

START_TEST(magnification)
{
    /* x50 across the texture's corner (u, v in [-0.08, 0.08]: the wrap seam).
     * Texel sum: no texel centre lies in most footprints, so the pixel is
     * the texel containing tau^-1(x0) (exact). D6 integral: the local
     * average of T_rec over a gaussian of sigma 0.01 texel: error
     * sigma^2 / 2 |lap T_rec| ~ 1e-6 on the smooth texture, plus the
     * midpoint rule's (8 steps per sigma), ~3e-6 seen in all; 2e-5 still
     * rejects a half-texel shift (~1e-2). */
    float px[TW * TH];
    wt_texture *t;
    wt_texture_view tv;
    wt_mapping m;
    wt_prefilter f;
    wt_warp_params p;
    double h[9];
    float *a, *b;
    size_t x, y;
    smooth_pixels(px);
    t = make_tex(px, 1, WT_WRAP_PERIODIC);
    ck_assert_int_eq(wt_texture_require(NULL, t), WT_OK);
    wt_texture_get_view(t, &tv);
    scene_scale(h, 50, -0.08, -0.08);
    homography(h, &m);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    params_for(&p, WT_METHOD_DIRECT, NULL);
    a = warp_ok(t, &m, &f, 8, 8, &p, NULL);
    p.method = WT_METHOD_DIRECT_D6;
    b = warp_ok(t, &m, &f, 8, 8, &p, NULL);
    for (y = 0; y < 8; y++)
        for (x = 0; x < 8; x++) {
            double u, v;
            ck_assert_int_eq(wt_map_inverse(&m, x + 0.5, y + 0.5, &u, &v), 1);
            ck_assert(a[y * 8 + x] == (float)texel(px, 1, (long)floor(u), (long)floor(v), 0));
            ck_assert_double_eq_tol(b[y * 8 + x], t_rec(&tv, u, v), 2e-5);
        }
    free(a);
    free(b);
    wt_texture_free(t);
}
END_TEST

/* The horizon rule counts texture areas for clamp and border, periods for
 * periodic and mirror: clamp's decomposed period has a margin (lib/texture/texture.c)
 * that must not move the horizon (it did once: a near-singular homography
 * on a 1 x 1 clamp texture then took 5 minutes in direct-d6, a fuzz input). */
START_TEST(horizon_counts_texture_areas)
{
    static const float px[1] = { 0.5f };
    static const double h[9] = { 0.5, 0, 1, 0, 0.5, 1, 0.01, 0, 1 };
    const wt_wrap wraps[4] = { WT_WRAP_PERIODIC, WT_WRAP_MIRROR, WT_WRAP_CLAMP, WT_WRAP_BORDER };
    const double area[4] = { 1, 4, 1, 1 };   /* a 1 x 1 texture; mirror's period is 2 x 2 */
    int k;
    for (k = 0; k < 4; k++) {
        wt_texture_params tp;
        wt_texture *t = NULL;
        wt_mapping m;
        wt_prefilter f;
        wt_warp_params p;
        wt_scene sc;
        wt_texture_params_defaults(&tp);
        tp.wrap = wraps[k];
        ck_assert_int_eq(wt_texture_create(NULL, px, 1, 1, 1, &tp, &t), WT_OK);
        homography(h, &m);
        wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
        params_for(&p, WT_METHOD_DIRECT_D6, NULL);
        ck_assert_int_eq(wt_scene_init(NULL, t, &m, &f, 4, 4, &p, &sc), WT_OK);
        /* exact: the same product and quotient */
        ck_assert_msg(sc.far_det == 1.0 / (p.horizon_periods * area[k]), "wrap %d: far_det %g",
                      k, sc.far_det);
        wt_scene_release(&sc);
        wt_texture_free(t);
    }
}
END_TEST

START_TEST(wrap_modes_outside_the_texture)
{
    /* x50 inside texel (-1, 5) (u in [-0.9, -0.74]): the texel sum returns
     * that texel under each wrap rule, exactly. The D6 integral at
     * u ~ -0.5 with border: every quadrature point is outside, so the
     * border colour (rounding only). */
    static const float border[3] = { 0.25f, 0.5f, 0.75f };
    float px[TW * TH * 3];
    wt_mapping m;
    wt_prefilter f;
    double h[9];
    int wrap, c;
    tu_fill_f(px, TW * TH * 3, 5);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    scene_scale(h, 50, -0.9, 5.1);
    homography(h, &m);
    for (wrap = 0; wrap < 4; wrap++) {
        wt_texture *t = make_tex(px, 3, (wt_wrap)wrap);
        static const long src_x[4] = { TW - 1, 0, 0, -1 };
        wt_warp_params p;
        float *out;
        size_t i;
        params_for(&p, WT_METHOD_DIRECT, border);
        out = warp_ok(t, &m, &f, 8, 8, &p, NULL);
        for (i = 0; i < 64; i++)
            for (c = 0; c < 3; c++) {
                float want = wrap == WT_WRAP_BORDER ? border[c] : (float)texel(px, 3, src_x[wrap], 5, c);
                ck_assert(out[i * 3 + c] == want);
            }
        free(out);
        wt_texture_free(t);
    }
    {
        wt_texture *t = make_tex(px, 3, WT_WRAP_BORDER);
        wt_warp_params p;
        float *out;
        size_t i;
        scene_scale(h, 50, -0.58, 5.1);
        homography(h, &m);
        params_for(&p, WT_METHOD_DIRECT_D6, border);
        out = warp_ok(t, &m, &f, 8, 8, &p, NULL);
        for (i = 0; i < 64; i++)
            for (c = 0; c < 3; c++)
                ck_assert_double_eq_tol(out[i * 3 + c], border[c], 1e-6);
        free(out);
        wt_texture_free(t);
    }
}
END_TEST

static void progress_cb(void *user, double fraction)
{
    double *st = user;   /* [calls, last fraction, 1 if ever decreasing] */
    if (fraction < st[1]) st[2] = 1;
    st[0] += 1;
    st[1] = fraction;
}

START_TEST(horizon_sky_progress_and_stats)
{
    /* Rows whose filter support lies wholly above the horizon row y = 3 are
     * sky: exactly the background. With a non-negative filter every output
     * is a convex combination of texels, the mean and the background. */
    float px[TW * TH];
    wt_texture *t;
    wt_mapping m;
    wt_prefilter f;
    wt_warp_params p;
    wt_warp_stats st;
    double h[9], prog[3] = { 0, 0, 0 }, lo = 1, hi = 0;
    float *out, bg[3] = { 0.9f, 0.9f, 0.9f };
    size_t x, y;
    int i;
    tu_fill_f(px, TW * TH, 13);
    for (i = 0; i < TW * TH; i++) {
        if (px[i] < lo) lo = px[i];
        if (px[i] > hi) hi = px[i];
    }
    t = make_tex(px, 1, WT_WRAP_PERIODIC);
    scene_horizon(h, 1, 8, 3, 2);
    homography(h, &m);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    params_for(&p, WT_METHOD_DIRECT, bg);
    p.progress = progress_cb;
    p.progress_user = prog;
    /* progress comes once per tile: 192 pixels in tiles of 16 */
    p.tile_pixels = 16;
    out = warp_ok(t, &m, &f, 16, 12, &p, &st);
    ck_assert_double_eq(prog[0], 12);
    ck_assert_double_eq(prog[1], 1.0);
    ck_assert_double_eq(prog[2], 0);
    for (y = 0; y < 12; y++)
        for (x = 0; x < 16; x++) {
            float o = out[y * 16 + x];
            if (y + 0.5 + f.radius <= 3.0)
                ck_assert(o == bg[0]);
            ck_assert_double_ge(o, lo - 1e-6);
            ck_assert_double_le(o, fmax(hi, bg[0]) + 1e-6);
        }
    ck_assert_uint_eq(st.pixels, 16 * 12);
    ck_assert_double_gt(st.texels_mean, 0);
    ck_assert_double_ge(st.texels_max, st.texels_mean);
    ck_assert_double_ge(st.total_seconds, 0);
    ck_assert_double_eq(st.patches_mean, 0);
    free(out);
    wt_texture_free(t);
}
END_TEST

START_TEST(far_and_sky_weights_against_every_cell)
{
    /* wt_footprint_far walks a homography's quadrature row by row (runs of
     * one class, their weights from the scene's prefix sums): against the
     * plain loop over its WT_FP_QUAD^2 cells, each classified from its own
     * preimage (beyond the horizon: sky; |det D tau| < far_det: far), over
     * pixels from the horizon down through the far strip, for a gaussian,
     * a disc and a box, on a plane and on the same plane turned by 0.4 rad
     * on the screen (cut lines across the rows). The cell positions are the
     * same; only the order of the sums differs: 1e-12 relative to h's
     * integral. The pixel centres avoid the lines by irrational offsets (a
     * cell centre on a line could go either way in either code). */
    static const wt_filter_kind kinds[3] = { WT_FILTER_GAUSSIAN, WT_FILTER_DISC, WT_FILTER_BOX };
    static const double turns[4] = { 0, 0.4, -0.4, 2.8 };
    float px[TW * TH];
    wt_texture *t;
    int k, turn, cut = 0;
    tu_fill_f(px, TW * TH, 5);
    t = make_tex(px, 1, WT_WRAP_PERIODIC);
    for (turn = 0; turn < 4; turn++)
        for (k = 0; k < 3; k++) {
            const double a = turns[turn], ca = cos(a), sa = sin(a);
            double h[9], r[9];
            wt_mapping m;
            wt_prefilter f;
            wt_warp_params p;
            wt_scene sc;
            int ix, iy, i, j;
            scene_horizon(h, 1, 8, 3, 2);
            /* screen rotation about (8, 8): rows of R H */
            for (i = 0; i < 3; i++) {
                r[i] = ca * h[i] - sa * h[3 + i] + (8 - 8 * ca + 8 * sa) * h[6 + i];
                r[3 + i] = sa * h[i] + ca * h[3 + i] + (8 - 8 * sa - 8 * ca) * h[6 + i];
                r[6 + i] = h[6 + i];
            }
            homography(r, &m);
            wt_prefilter_defaults(&f, kinds[k]);
            params_for(&p, WT_METHOD_DIRECT, NULL);
            p.horizon_periods = 0.5;
            ck_assert_int_eq(wt_scene_init(NULL, t, &m, &f, 16, 16, &p, &sc), WT_OK);
            for (iy = 0; iy < 40; iy++)
                for (ix = 0; ix < 7; ix++) {
                    const double x0 = 0.5 + 2.3606797749979 * ix, y0 = 0.5 + 0.41421356237 * iy;
                    const double s = sc.filter_half_side, cell = 2 * s / WT_FP_QUAD;
                    double sky = 0, far = 0, tol = 1e-12 * sc.h_integral;
                    wt_footprint fp;
                    memset(&fp, 0, sizeof fp);
                    wt_footprint_far(&sc, x0, y0, &fp);
                    for (j = 0; j < WT_FP_QUAD; j++)
                        for (i = 0; i < WT_FP_QUAD; i++) {
                            const double dx = -s + (i + 0.5) * cell, dy = -s + (j + 0.5) * cell;
                            const double w = wt_prefilter_eval(&f, dx, dy) * cell * cell;
                            double u, v, det;
                            if (!wt_map_inverse(&sc.map, x0 + dx, y0 + dy, &u, &v) ||
                                !wt_map_jacobian(&sc.map, u, v, &det))
                                sky += w;
                            else if (det < sc.far_det)
                                far += w;
                        }
                    cut += far > 0 && far + sky < sc.h_integral * (1 - 1e-9);
                    if (!(fabs(fp.sky_weight - sky) <= tol && fabs(fp.far_weight - far) <= tol))
                        ck_abort_msg("%s, turn %g, pixel (%g, %g): sky %.17g far %.17g, every "
                                     "cell: sky %.17g far %.17g",
                                     wt_prefilter_name(kinds[k]), a, x0, y0, fp.sky_weight,
                                     fp.far_weight, sky, far);
                }
            wt_scene_release(&sc);
        }
    /* the loop met pixels that the far line cuts, not only whole squares */
    ck_assert_int_gt(cut, 50);
    wt_texture_free(t);
}
END_TEST

static int identity_forward(void *user, double u, double v, double *x, double *y)
{
    (void)user;
    *x = u;
    *y = v;
    return 1;
}

START_TEST(bad_input_is_refused)
{
    wt_context *ctx = NULL;
    wt_texture *t = const_tex(WT_WRAP_PERIODIC);
    wt_mapping m, bad;
    wt_prefilter f, g;
    wt_warp_params p, q;
    float out[16 * 3];
    double h[9];
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    scene_identity(h);
    homography(h, &m);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    params_for(&p, WT_METHOD_DIRECT, NULL);
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 4, &p, out, NULL), WT_OK);

    /* singular and NaN homographies (filled by hand: wt_warp checks again) */
    bad = m;
    memset(bad.h, 0, sizeof bad.h);
    bad.h[0] = 1;
    bad.h[4] = 1;
    ck_assert_int_eq(wt_warp(ctx, t, &bad, &f, 4, 4, &p, out, NULL), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "singular"));
    bad = m;
    bad.h[5] = NAN;
    ck_assert_int_eq(wt_warp(ctx, t, &bad, &f, 4, 4, &p, out, NULL), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "h[5]"));
    /* some callbacks without the others */
    bad = m;
    bad.forward = identity_forward;
    ck_assert_int_eq(wt_warp(ctx, t, &bad, &f, 4, 4, &p, out, NULL), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "not all three"));

    /* sizes */
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 0, 4, &p, out, NULL), WT_ERR_SIZE);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "output size 0 x 4"));
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 0, &p, out, NULL), WT_ERR_SIZE);
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, WT_MAX_SIDE + 1, 1, &p, out, NULL), WT_ERR_SIZE);
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, WT_MAX_SIDE, WT_MAX_SIDE, &p, out, NULL),
                     WT_ERR_SIZE);

    /* filters */
    g = f;
    g.sigma = 0;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &g, 4, 4, &p, out, NULL), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "sigma"));
    g.sigma = -1;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &g, 4, 4, &p, out, NULL), WT_ERR_INVALID_ARGUMENT);
    g = f;
    g.radius = 0;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &g, 4, 4, &p, out, NULL), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "radius"));
    g.radius = INFINITY;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &g, 4, 4, &p, out, NULL), WT_ERR_INVALID_ARGUMENT);
    wt_prefilter_defaults(&g, WT_FILTER_USER);
    ck_assert_int_eq(wt_warp(ctx, t, &m, &g, 4, 4, &p, out, NULL), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "eval"));
    g = f;
    g.kind = (wt_filter_kind)42;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &g, 4, 4, &p, out, NULL), WT_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(wt_prefilter_by_name("sinc", &g), WT_ERR_INVALID_ARGUMENT);

    /* parameters */
    q = p;
    q.tol = 0;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 4, &q, out, NULL), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "tol"));
    q.tol = NAN;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 4, &q, out, NULL), WT_ERR_INVALID_ARGUMENT);
    q = p;
    q.method = (wt_method)7;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 4, &q, out, NULL), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "method"));
    q = p;
    q.patch_levels = 7;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 4, &q, out, NULL), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "patch_levels"));
    q.patch_levels = 0;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 4, &q, out, NULL), WT_ERR_INVALID_ARGUMENT);
    q = p;
    q.max_depth = 17;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 4, &q, out, NULL), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "max_depth"));
    q = p;
    q.horizon_periods = 0;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 4, &q, out, NULL), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "horizon_periods"));
    q = p;
    q.background[1] = NAN;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 4, &q, out, NULL), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "background"));

    /* NULL pointers */
    ck_assert_int_eq(wt_warp(ctx, NULL, &m, &f, 4, 4, &p, out, NULL), WT_ERR_NULL);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "texture"));
    ck_assert_int_eq(wt_warp(ctx, t, NULL, &f, 4, 4, &p, out, NULL), WT_ERR_NULL);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "mapping"));
    ck_assert_int_eq(wt_warp(ctx, t, &m, NULL, 4, 4, &p, out, NULL), WT_ERR_NULL);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "prefilter"));
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 4, &p, NULL, NULL), WT_ERR_NULL);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "output"));
    ck_assert_int_eq(wt_warp(NULL, t, &m, &f, 4, 4, &p, NULL, NULL), WT_ERR_NULL);
    wt_texture_free(t);
    wt_context_free(ctx);
}
END_TEST

Suite *suite_direct(void)
{
    Suite *s = suite_create("direct");
    TCase *tc = tcase_create("direct");
    tcase_set_timeout(tc, 300);
    tcase_add_loop_test(tc, constant_comes_back_under_every_scene, 0, 3);
    tcase_add_test(tc, minification_far_rule_agrees_with_the_full_sum);
    tcase_add_test(tc, far_and_sky_weights_against_every_cell);
    tcase_add_test(tc, footprint_box_holds_the_near_part);
    tcase_add_test(tc, narrow_gaussian_gives_back_the_texels);
    tcase_add_test(tc, texel_sum_equals_brute_force);
    tcase_add_test(tc, magnification);
    tcase_add_test(tc, wrap_modes_outside_the_texture);
    tcase_add_test(tc, horizon_counts_texture_areas);
    tcase_add_test(tc, horizon_sky_progress_and_stats);
    tcase_add_test(tc, bad_input_is_refused);
    suite_add_tcase(s, tc);
    return s;
}
