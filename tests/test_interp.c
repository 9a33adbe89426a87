/* The interp method (WT_METHOD_INTERP): the texture pyramid against its
 * definition (brute force with an independent Phi), beta and the D6 model's
 * level 0, the method against the direct ground truths, magnification,
 * constants through every regime, extremes, wraps, compression, the lazy
 * decomposition, the error estimate, bad input and thread/tile independence.
 *
 * Set WAVETEX_TEST_VERBOSE=1 to print the measured figures (PSNRs, errors)
 * that the tolerances below were chosen against. */
#include "common/d6.h"
#include "methods/interp.h"
#include "texture/pyramid.h"
#include "scene/scene.h"
#include "scene/texel.h"
#include "transform/phi.h"
#include "warp/warp.h"
#include "suites.h"
#include "test_util.h"
#include "texture/texture.h"
#include "wavetex.h"

#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#define TWO_PI 6.283185307179586

#define note(...) tu_note("interp", __VA_ARGS__)

/* ==== Helpers ========================================================== */

static wt_texture *tex_new(const float *px, size_t w, size_t h, int ch, wt_wrap wrap)
{
    wt_texture_params tp;
    wt_texture *t = NULL;
    wt_status s;
    wt_texture_params_defaults(&tp);
    tp.wrap = wrap;
    s = wt_texture_create(NULL, px, w, h, ch, &tp, &t);
    if (s != WT_OK)
        ck_abort_msg("wt_texture_create %zu x %zu x %d wrap %d: %s", w, h, ch, (int)wrap,
                     wt_status_name(s));
    return t;
}

static int tex_channels(const wt_texture *t)
{
    wt_texture_view v;
    wt_texture_get_view(t, &v);
    return v.channels;
}

/* wt_warp that must succeed; the caller frees the output. */
static float *warp_run(const wt_texture *t, const wt_mapping *m, const wt_prefilter *f, size_t w,
                       size_t h, const wt_warp_params *p, wt_warp_stats *st)
{
    wt_context *ctx = NULL;
    float *out = malloc(w * h * (size_t)tex_channels(t) * sizeof *out);
    wt_status s;
    ck_assert_ptr_nonnull(out);
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    s = wt_warp(ctx, t, m, f, w, h, p, out, st);
    if (s != WT_OK)
        ck_abort_msg("wt_warp (method %d): %s: %s", p ? (int)p->method : -1, wt_status_name(s),
                     wt_context_errmsg(ctx));
    wt_context_free(ctx);
    return out;
}

static void params_method(wt_warp_params *p, wt_method method, double tol)
{
    wt_warp_params_defaults(p);
    wt_warp_params_set_tol(p, tol);
    p->method = method;
}

static void set_colour(float *dst, float v)
{
    int c;
    for (c = 0; c < 4; c++)
        dst[c] = v;
}

static void homography(const double h[9], wt_mapping *m)
{
    ck_assert_int_eq(wt_mapping_homography(NULL, h, m), WT_OK);
}

/* x = R(theta) diag(sx, sy) R(phi) (u - uc) + xc: an affine map whose
 * singular values are sx, sy (output pixels per texel). */
static void map_affine(wt_mapping *m, double sx, double sy, double theta, double phi, double uc,
                       double vc, double xc, double yc)
{
    double ct = cos(theta), st = sin(theta), cp = cos(phi), sp = sin(phi);
    /* A = R(theta) * diag(sx, sy) * R(phi) */
    double a = ct * sx * cp - st * sy * sp, b = -ct * sx * sp - st * sy * cp;
    double c = st * sx * cp + ct * sy * sp, d = -st * sx * sp + ct * sy * cp;
    double h[9] = { a, b, xc - a * uc - b * vc, c, d, yc - c * uc - d * vc, 0, 0, 1 };
    homography(h, m);
}

/* A ground plane seen to its horizon: W = 0.1 v + 0.2, x = xc + s (u - uc) / W,
 * y = yh + b / W; the horizon is the row y = yh, the sky above it. */
static void map_horizon(wt_mapping *m, double s, double uc, double xc, double yh, double b)
{
    double h[9] = { s, xc * 0.1, -uc * s + xc * 0.2, 0, yh * 0.1, yh * 0.2 + b, 0, 0.1, 0.2 };
    homography(h, m);
}

static double psnr_of(const float *ref, const float *a, size_t n, double peak)
{
    double db;
    ck_assert_int_eq(wt_psnr(ref, a, n, peak, &db), WT_OK);
    return db;
}

static int all_finite(const float *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* ---- Synthetic images (seeded). */

/* Checkerboard of sq x sq squares, values lo / hi. */
static void img_checker(float *px, size_t w, size_t h, int ch, size_t sq, float lo, float hi)
{
    size_t x, y;
    int c;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            for (c = 0; c < ch; c++)
                px[(y * w + x) * (size_t)ch + (size_t)c] =
                    ((x / sq + y / sq + (size_t)c) & 1) ? hi : lo;
}

/* Photograph-like: smooth ramps, a disc and a rectangle with hard edges, a
 * thin line, and noise; values in [0, 1]. */
static void img_photo(float *px, size_t w, size_t h, int ch, uint64_t seed)
{
    uint64_t s = seed * 0x9E3779B97F4A7C15ULL + 7;
    size_t x, y;
    int c;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            for (c = 0; c < ch; c++) {
                double u = (x + 0.5) / w, v = (y + 0.5) / h, val;
                val = 0.3 + 0.15 * sin(TWO_PI * (u + 0.3 * c)) + 0.1 * cos(TWO_PI * 2 * v) +
                      0.1 * u;
                if ((u - 0.4) * (u - 0.4) + (v - 0.55) * (v - 0.55) < 0.04)
                    val += 0.3 - 0.1 * c;
                if (u > 0.62 && u < 0.85 && v > 0.15 && v < 0.4)
                    val -= 0.25;
                if (fabs(u - v - 0.1) < 1.0 / w)
                    val += 0.2;
                val += 0.1 * (tu_rand(&s) - 0.5);
                val = val < 0 ? 0 : val > 1 ? 1 : val;
                px[(y * w + x) * (size_t)ch + (size_t)c] = (float)val;
            }
}

/* ==== 1. The pyramid against its definition ============================= */

/* Deslauriers-Dubuc mask a[n], n = -5..5, written out here independently of
 * lib/texture/pyramid.c. */
static const double DD[11] = { 3.0 / 256, 0, -25.0 / 256, 0, 150.0 / 256, 1.0,
                               150.0 / 256, 0, -25.0 / 256, 0, 3.0 / 256 };

/* Phi at the dyadic points m 2^-L of [-5, 5] (index m + 5 2^L), by the
 * two-scale relation Phi(x) = sum_n a[n] Phi(2x - n) from the integer
 * values Phi(n) = delta(n): each level's points need only the previous
 * level's (2x - n lies on it), so the table is exact to rounding. */
static double *phi_table(int L)
{
    double *cur = calloc(11, sizeof *cur);
    int l;
    ck_assert_ptr_nonnull(cur);
    cur[5] = 1;
    for (l = 0; l < L; l++) {
        const long ho = 5L << l, hn = 5L << (l + 1);
        double *nx = calloc((size_t)(2 * hn + 1), sizeof *nx);
        long m;
        ck_assert_ptr_nonnull(nx);
        for (m = -hn; m <= hn; m++) {
            double s = 0;
            int n;
            for (n = -5; n <= 5; n++) {
                long i = m - (long)n * (1L << l);
                if (DD[n + 5] != 0 && i >= -ho && i <= ho)
                    s += DD[n + 5] * cur[i + ho];
            }
            nx[m + hn] = s;
        }
        free(cur);
        cur = nx;
    }
    return cur;
}

/* Phi(i / 2^j) from a level-L table (j <= L). */
static double phi_at(const double *tab, int L, int j, long i)
{
    const long half = 5L << L, idx = i * (1L << (L - j));
    return idx < -half || idx > half ? 0.0 : tab[idx + half];
}

START_TEST(phi_table_is_the_interpolating_refinable_function)
{
    /* The test's own Phi: interpolating (Phi(n) = delta(n)), a partition
     * of unity and symmetric at every dyadic point, and it reproduces x^2
     * (DD-6 reproduces polynomials to degree 5). All exact but for double
     * rounding in sums of <= 11 terms of size <= 1: 1e-13. */
    const int L = 6;
    double *tab = phi_table(L);
    long m;
    int n;
    for (n = -5; n <= 5; n++)
        ck_assert_double_eq_tol(phi_at(tab, L, 0, n), n == 0 ? 1.0 : 0.0, 1e-15);
    for (m = 0; m < (1L << L); m++) {
        double s = 0, s2 = 0, x = ldexp((double)m, -L);
        for (n = -6; n <= 6; n++) {
            double p = phi_at(tab, L, L, m - (long)n * (1L << L));
            s += p;
            s2 += (double)n * n * p;
            ck_assert_double_eq_tol(p, phi_at(tab, L, L, (long)n * (1L << L) - m), 1e-15);
        }
        ck_assert_double_eq_tol(s, 1.0, 1e-13);
        ck_assert_double_eq_tol(s2, x * x, 1e-12);
    }
    free(tab);
}
END_TEST

/* Texel (i, j), channel c, of a w x h texture under a wrap mode. */
static double texel_wrap(const float *px, long w, long h, int ch, int c, long i, long j,
                         wt_wrap wrap, const float *border)
{
    switch (wrap) {
    case WT_WRAP_MIRROR:
        i = ((i % (2 * w)) + 2 * w) % (2 * w);
        j = ((j % (2 * h)) + 2 * h) % (2 * h);
        if (i >= w) i = 2 * w - 1 - i;
        if (j >= h) j = 2 * h - 1 - j;
        break;
    case WT_WRAP_CLAMP:
        i = i < 0 ? 0 : i >= w ? w - 1 : i;
        j = j < 0 ? 0 : j >= h ? h - 1 : j;
        break;
    case WT_WRAP_BORDER:
        if (i < 0 || j < 0 || i >= w || j >= h)
            return border[c];
        break;
    default:
        i = ((i % w) + w) % w;
        j = ((j % h) + h) % h;
        break;
    }
    return px[((size_t)j * (size_t)w + (size_t)i) * (size_t)ch + (size_t)c];
}

/* G_j[kx, ky] = 4^-j sum_i T_i Phi((c_i - 2^j k) / 2^j) by brute force: the
 * texel centre c_i = i + 1/2 and the lattice point 2^j k + 1/2, so the
 * argument is (i - 2^j k) / 2^j, a dyadic point of level j. */
static double pyramid_brute(const double *tab, int L, const float *px, long w, long h, int ch,
                            int c, wt_wrap wrap, const float *border, int j, long kx, long ky)
{
    const long s = 1L << j, r = 5L << j;
    double acc = 0;
    long di, dj;
    for (dj = -r + 1; dj < r; dj++) {
        double py = phi_at(tab, L, j, dj), row = 0;
        if (py == 0)
            continue;
        for (di = -r + 1; di < r; di++) {
            double pxw = phi_at(tab, L, j, di);
            if (pxw != 0)
                row += pxw * texel_wrap(px, w, h, ch, c, s * kx + di, s * ky + dj, wrap, border);
        }
        acc += py * row;
    }
    return acc / (double)(s * s);
}

static const wt_pyramid *get_pyramid(const wt_texture *t, wt_texel_model model,
                                     const float *border, int levels)
{
    const wt_pyramid *p = NULL;
    wt_context *ctx = NULL;
    wt_status s;
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    s = wt_texture_pyramid(ctx, t, model, border, levels, &p);
    if (s != WT_OK)
        ck_abort_msg("wt_texture_pyramid: %s: %s", wt_status_name(s), wt_context_errmsg(ctx));
    wt_context_free(ctx);
    ck_assert_int_ge(p->levels, levels);
    return p;
}

START_TEST(pyramid_of_a_constant_is_that_constant)
{
    /* Every level of every wrap and both models, odd and prime sizes and
     * levels far coarser than the texture (2^6 > 37): G_j = c at every
     * lattice point, including far outside the bounded wraps' margins.
     * The texel model's recurrence has weights summing to 1 exactly in
     * binary; rounding grows by a few ulp per level: 1e-12 relative. The
     * D6 model starts from the float V0 coefficients (Eq. 8 of a constant
     * is that constant up to float rounding) and beta: 1e-6 relative. */
    static const size_t sizes[][2] = { { 37, 23 }, { 1, 9 }, { 7, 1 }, { 1, 1 }, { 16, 16 } };
    const float cval[2] = { 0.7f, -3.25f };
    size_t si;
    int wrap, model;
    for (si = 0; si < sizeof sizes / sizeof sizes[0]; si++)
        for (wrap = 0; wrap < 4; wrap++)
            for (model = 0; model < 2; model++) {
                const size_t w = sizes[si][0], h = sizes[si][1];
                float *px = malloc(w * h * 2 * sizeof *px), border[4];
                const wt_pyramid *p;
                wt_texture *t;
                size_t i;
                int j;
                const double tol = model == WT_MODEL_TEXEL ? 1e-12 : 1e-6;
                if (model == WT_MODEL_D6 && (wrap == WT_WRAP_CLAMP || wrap == WT_WRAP_BORDER)) {
                    free(px);
                    continue;
                }
                for (i = 0; i < w * h; i++) {
                    px[2 * i] = cval[0];
                    px[2 * i + 1] = cval[1];
                }
                border[0] = cval[0];
                border[1] = cval[1];
                border[2] = border[3] = 0;
                t = tex_new(px, w, h, 2, (wt_wrap)wrap);
                p = get_pyramid(t, (wt_texel_model)model, border, 7);
                for (j = 0; j <= 7; j++) {
                    long kx, ky;
                    for (ky = -9; ky <= 9; ky++)
                        for (kx = -9; kx <= 9; kx++) {
                            double g[4];
                            int c;
                            wt_pyramid_value(p, j, kx, ky, g);
                            for (c = 0; c < 2; c++)
                                if (!(fabs(g[c] - cval[c]) <= tol * fabs(cval[c])))
                                    ck_abort_msg("constant %zu x %zu wrap %d model %d: G_%d[%ld, "
                                                 "%ld] channel %d = %.17g, want %g", w, h, wrap,
                                                 model, j, kx, ky, c, g[c], cval[c]);
                        }
                }
                wt_texture_free(t);
                free(px);
            }
}
END_TEST

START_TEST(pyramid_equals_brute_force)
{
    /* G_j for j = 1..3 against the definition, computed with the test's
     * own Phi (exact dyadic values) and wrap rule: sizes where 2^j divides
     * the side (16), where it does not (12 x 10: 8 does not divide either)
     * and odd (7 x 5, where level 3's lattice steps 8 > 7 texels wrap more
     * than once); every wrap, border with a colour outside the texture's
     * range; lattice points well beyond the texture and the bounded
     * margins. Both sums have ~100..6400 terms of size <= |T| and the
     * recurrence is exact in exact arithmetic: 1e-12 relative to max |T|. */
    static const size_t sizes[][2] = { { 16, 16 }, { 12, 10 }, { 7, 5 } };
    static const float border[4] = { 2.5f, -1.5f, 0, 0 };
    const int L = 3;
    double *tab = phi_table(L), worst = 0;
    size_t si;
    int wrap;
    for (si = 0; si < 3; si++)
        for (wrap = 0; wrap < 4; wrap++) {
            const size_t w = sizes[si][0], h = sizes[si][1];
            float *px = malloc(w * h * 2 * sizeof *px);
            const wt_pyramid *p;
            wt_texture *t;
            int j;
            tu_fill_f(px, w * h * 2, 100 + si * 4 + (size_t)wrap);
            t = tex_new(px, w, h, 2, (wt_wrap)wrap);
            p = get_pyramid(t, WT_MODEL_TEXEL, border, L);
            for (j = 0; j <= L; j++) {
                const long s = 1L << j;
                const long kx0 = -(long)w / s - 8, kx1 = (long)w / s + 9;
                const long ky0 = -(long)h / s - 8, ky1 = (long)h / s + 9;
                long kx, ky;
                for (ky = ky0; ky <= ky1; ky++)
                    for (kx = kx0; kx <= kx1; kx++) {
                        double g[4];
                        int c;
                        wt_pyramid_value(p, j, kx, ky, g);
                        for (c = 0; c < 2; c++) {
                            double ref = pyramid_brute(tab, L, px, (long)w, (long)h, 2, c,
                                                       (wt_wrap)wrap, border, j, kx, ky);
                            double e = fabs(g[c] - ref) / 2.5;
                            if (!(e <= worst))
                                worst = e;
                            if (!(e <= 1e-12))
                                ck_abort_msg("%zu x %zu wrap %d: G_%d[%ld, %ld] channel %d = "
                                             "%.17g, brute force %.17g", w, h, wrap, j, kx, ky, c,
                                             g[c], ref);
                        }
                    }
            }
            wt_texture_free(t);
            free(px);
        }
    note("pyramid vs brute force: worst relative error %.3g", worst);
    free(tab);
}
END_TEST

/* G_(jx,jy)[kx, ky] = 2^-(jx+jy) sum_i T_i Phi((ix - 2^jx kx) / 2^jx)
 * Phi((iy - 2^jy ky) / 2^jy): the anisotropic levels (lattice steps 2^jx
 * along u, 2^jy along v), by brute force. */
static double pyramid_brute_aniso(const double *tab, int L, const float *px, long w, long h,
                                  wt_wrap wrap, const float *border, int jx, int jy, long kx,
                                  long ky)
{
    const long sx = 1L << jx, sy = 1L << jy, rx = 5L << jx, ry = 5L << jy;
    double acc = 0;
    long di, dj;
    for (dj = -ry + 1; dj < ry; dj++) {
        double py = phi_at(tab, L, jy, dj), row = 0;
        if (py == 0)
            continue;
        for (di = -rx + 1; di < rx; di++) {
            double pxw = phi_at(tab, L, jx, di);
            if (pxw != 0)
                row += pxw * texel_wrap(px, w, h, 1, 0, sx * kx + di, sy * ky + dj, wrap, border);
        }
        acc += py * row;
    }
    return acc / (double)(sx * sy);
}

START_TEST(anisotropic_levels_equal_brute_force)
{
    /* The levels (jx, jy), jx != jy, that the warp samples where a
     * footprint is stretched along an axis (aniso_levels): against the
     * definition as in pyramid_equals_brute_force (same 1e-12), built with
     * wt_pyramid_require from level 0 planes of the texture itself, for the
     * periodic (12 x 10: no step divides both sides), clamp and border
     * (7 x 5) wraps, (jx, jy) = (0, 2), (3, 1), (1, 3), (2, 0), lattice
     * points beyond the margins. */
    static const int pairs[4][2] = { { 0, 2 }, { 3, 1 }, { 1, 3 }, { 2, 0 } };
    static const wt_wrap wraps[3] = { WT_WRAP_PERIODIC, WT_WRAP_CLAMP, WT_WRAP_BORDER };
    static const float border[4] = { 2.5f, 0, 0, 0 };
    const int L = 3;
    double *tab = phi_table(L), worst = 0;
    int wi, pi;
    for (wi = 0; wi < 3; wi++) {
        const long w = wi == 0 ? 12 : 7, h = wi == 0 ? 10 : 5;
        float px[12 * 10];
        wt_pyramid *p = NULL;
        tu_fill_f(px, (size_t)(w * h), 300 + (uint64_t)wi);
        ck_assert_int_eq(wt_pyramid_create(WT_MODEL_TEXEL, wraps[wi], px, (size_t)w, (size_t)h,
                                           1, border, &p), WT_OK);
        for (pi = 0; pi < 4; pi++) {
            const int jx = pairs[pi][0], jy = pairs[pi][1];
            long kx, ky;
            ck_assert_int_eq(wt_pyramid_require(p, jx, jy), WT_OK);
            for (ky = -(h >> jy) - 8; ky <= (h >> jy) + 9; ky++)
                for (kx = -(w >> jx) - 8; kx <= (w >> jx) + 9; kx++) {
                    double g[4], ref = pyramid_brute_aniso(tab, L, px, w, h, wraps[wi], border,
                                                           jx, jy, kx, ky);
                    wt_pyramid_value_aniso(p, jx, jy, kx, ky, g);
                    worst = fmax(worst, fabs(g[0] - ref) / 2.5);
                    if (!(fabs(g[0] - ref) <= 2.5e-12))
                        ck_abort_msg("wrap %d level (%d, %d) at (%ld, %ld): %.17g, brute force "
                                     "%.17g", (int)wraps[wi], jx, jy, kx, ky, g[0], ref);
                }
        }
        wt_pyramid_free(p);
    }
    note("anisotropic levels vs brute force: worst relative error %.3g", worst);
    free(tab);
}
END_TEST

START_TEST(border_colour_change_rebuilds_the_pyramid)
{
    /* The border pyramid belongs to one colour: asking for another rebuilds
     * it (G at the texture's corner changes to the brute force of the new
     * colour), and asking for the first again gives the first values. */
    static const float b1[4] = { 0.25f, 0, 0, 0 }, b2[4] = { 4.0f, 0, 0, 0 };
    const int L = 2;
    double *tab = phi_table(L);
    float px[9 * 6];
    wt_texture *t;
    int pass;
    tu_fill_f(px, 9 * 6, 17);
    t = tex_new(px, 9, 6, 1, WT_WRAP_BORDER);
    for (pass = 0; pass < 3; pass++) {
        const float *b = pass == 1 ? b2 : b1;
        const wt_pyramid *p = get_pyramid(t, WT_MODEL_TEXEL, b, L);
        long kx, ky;
        for (ky = -2; ky <= 3; ky++)
            for (kx = -2; kx <= 4; kx++) {
                double g[4], ref = pyramid_brute(tab, L, px, 9, 6, 1, 0, WT_WRAP_BORDER, b, L,
                                                 kx, ky);
                wt_pyramid_value(p, L, kx, ky, g);
                ck_assert_double_eq_tol(g[0], ref, 1e-12 * 4);
            }
    }
    wt_texture_free(t);
    free(tab);
}
END_TEST

/* ---- beta and the D6 model. */

START_TEST(beta_moments)
{
    /* beta(n) = integral phi(x) Phi(x + n) dx. Phi reproduces polynomials of
     * degree <= 5 (sum_n p(n) Phi(y - n) = p(y)), so
     *     sum_n n^p beta(n) = integral phi(x) sum_n n^p Phi(x + n) dx
     *                       = (-1)^p M_p,   M_p = integral x^p phi(x) dx,
     * and the D6 moments follow from the two-scale relation
     * phi(x) = sqrt 2 sum_k h_k phi(2x - k):
     *     M_0 = 1, M_1 = S_1 / sqrt 2, M_2 = sqrt 2 (2 M_1 S_1 + S_2) / 6
     * with S_p = sum_k k^p h_k. beta has no symmetry (phi has none); these
     * three relations pin its mean, centre and spread. beta solves a 14 x 14
     * system in double: 1e-13. Its support is n = -9..4 (phi on (0, 5), Phi
     * on (-5, 5)): the end taps are non-zero. */
    static const double h[6] = { WT_D6_H0, WT_D6_H1, WT_D6_H2, WT_D6_H3, WT_D6_H4, WT_D6_H5 };
    const double *beta = wt_d6_beta();
    double s1 = 0, s2 = 0, m1, m2, b0 = 0, b1 = 0, b2 = 0;
    int k, n;
    for (k = 0; k < 6; k++) {
        s1 += k * h[k];
        s2 += (double)k * k * h[k];
    }
    m1 = s1 / sqrt(2.0);
    m2 = sqrt(2.0) * (2 * m1 * s1 + s2) / 6;
    for (n = WT_BETA_MIN; n < WT_BETA_MIN + WT_BETA_TAPS; n++) {
        double b = beta[n - WT_BETA_MIN];
        ck_assert(isfinite(b));
        b0 += b;
        b1 += n * b;
        b2 += (double)n * n * b;
    }
    note("beta: sum %.17g, first moment %.17g (want %.17g), second %.17g (want %.17g)", b0, b1,
         -m1, b2, m2);
    ck_assert_double_eq_tol(b0, 1.0, 1e-13);
    ck_assert_double_eq_tol(b1, -m1, 1e-13);
    ck_assert_double_eq_tol(b2, m2, 1e-12);
    ck_assert_double_ne(beta[0], 0);
    ck_assert_double_ne(beta[WT_BETA_TAPS - 1], 0);
}
END_TEST

/* beta(n) by the trapezoid rule on the dyadic grid of step 2^-L: phi
 * (wt_phi, exact at the nodes m 2^-12) times the test's Phi (exact). */
static void beta_quadrature(int L, double *out)
{
    double *tab = phi_table(L);
    const long N = 5L << L;
    int n;
    for (n = WT_BETA_MIN; n < WT_BETA_MIN + WT_BETA_TAPS; n++) {
        double s = 0;
        long m;
        for (m = 1; m < N; m++)
            s += wt_phi(ldexp((double)m, -L)) * phi_at(tab, L, L, m + (long)n * (1L << L));
        out[n - WT_BETA_MIN] = s * ldexp(1.0, -L);
    }
    free(tab);
}

START_TEST(beta_against_quadrature)
{
    /* The trapezoid rule on dyadic grids, measured max error over the 14
     * taps: 7.8e-4 at h = 2^-3, 9.2e-7 at 2^-6, 1.3e-8 at 2^-8, 2.0e-10 at
     * 2^-10, 3.1e-12 at 2^-12: a steady factor 8 per level (h^3). At 2^-10
     * with a 5x margin: 1e-9. A beta off by one tap (|beta(n) - beta(n+1)|
     * >= 0.05), a sign flip or a wrong normalisation fails by orders of
     * magnitude. */
    const double *beta = wt_d6_beta();
    double q[WT_BETA_TAPS], e = 0;
    int n;
    beta_quadrature(10, q);
    for (n = 0; n < WT_BETA_TAPS; n++)
        e = fmax(e, fabs(q[n] - beta[n]));
    note("beta vs trapezoid at 2^-10: max error %.3g", e);
    ck_assert_double_lt(e, 1e-9);
}
END_TEST

START_TEST(d6_level0_is_the_integral_of_phi_against_t_rec)
{
    /* D6 model: G_0[p] = integral T_rec(u) Phi(u - 1/2 - p) du with
     * T_rec(u) = sum_k T0[k] phi(u - 1/2 - k) (k modulo the period), by a
     * 2-D trapezoid rule on the grid of step 2^-6 in t = u - 1/2 over
     * Phi's support square (T_rec written out here from wt_phi and the
     * texture's V0 coefficients). Per axis that rule errs by <= 9.2e-7 per
     * tap at 2^-6 (beta_against_quadrature); over the taps of T0 (|T0| up
     * to ~1.5) the 2-D sum measured 1.7e-6 at worst: 1e-5 (6x margin).
     * Wrong taps, a shifted lattice or the texel model's level 0 (T
     * instead of beta * T0) differ by > 0.01 on this random texture (the
     * texel values are printed beside). Also the periodic wrap of p across
     * the seam (p = -1, 12 x 10). */
    enum { W = 12, H = 10, L = 6 };
    const long S = 1L << L, R = 5L << L;
    double *tab = phi_table(L);
    float px[W * H];
    wt_texture *t;
    wt_texture_view tv;
    const wt_pyramid *p;
    static const long pts[][2] = { { 0, 0 }, { 5, 3 }, { -1, 9 }, { 11, -1 }, { 12, 10 } };
    double worst = 0, *phix, *phiy;
    int pi;
    tu_fill_f(px, W * H, 55);
    t = tex_new(px, W, H, 1, WT_WRAP_PERIODIC);
    p = get_pyramid(t, WT_MODEL_D6, NULL, 0);
    wt_texture_get_view(t, &tv);
    ck_assert_ptr_nonnull(tv.v0);
    phix = malloc((size_t)(2 * R + 1) * 5 * sizeof *phix);
    phiy = malloc((size_t)(2 * R + 1) * 5 * sizeof *phiy);
    for (pi = 0; pi < 5; pi++) {
        const long px0 = pts[pi][0], py0 = pts[pi][1];
        double g[4], acc = 0;
        long a, b;
        int q, r;
        /* phi(t - k) for the five k with phi != 0, t = p + a / S */
        for (a = -R; a <= R; a++)
            for (q = 0; q < 5; q++) {
                double tx = (double)px0 + (double)a / S, ty = (double)py0 + (double)a / S;
                phix[(a + R) * 5 + q] = wt_phi(tx - (floor(tx) - q));
                phiy[(a + R) * 5 + q] = wt_phi(ty - (floor(ty) - q));
            }
        for (b = -R + 1; b < R; b++) {
            double wy = phi_at(tab, L, L, b), ty = (double)py0 + (double)b / S, row = 0;
            long kyb = (long)floor(ty);
            for (a = -R + 1; a < R; a++) {
                double wx = phi_at(tab, L, L, a), tx = (double)px0 + (double)a / S, trec = 0;
                long kxb = (long)floor(tx);
                if (wx == 0)
                    continue;
                for (r = 0; r < 5; r++) {
                    long ky = ((kyb - r) % H + H) % H;
                    double rr = 0;
                    for (q = 0; q < 5; q++) {
                        long kx = ((kxb - q) % W + W) % W;
                        rr += phix[(a + R) * 5 + q] * tv.v0[ky * W + kx];
                    }
                    trec += phiy[(b + R) * 5 + r] * rr;
                }
                row += wx * trec;
            }
            acc += wy * row;
        }
        acc /= (double)(S * S);
        wt_pyramid_value(p, 0, px0, py0, g);
        worst = fmax(worst, fabs(g[0] - acc));
        if (!(fabs(g[0] - acc) <= 1e-5))
            ck_abort_msg("D6 G_0[%ld, %ld] = %.9g, quadrature %.9g", px0, py0, g[0], acc);
        /* and it is not simply the texel (the texel model's level 0) */
        note("D6 G_0[%ld, %ld] = %.9g, quadrature %.9g, texel %.9g", px0, py0, g[0], acc,
             (double)px[((py0 % H + H) % H) * W + (px0 % W + W) % W]);
    }
    note("D6 level 0 vs 2-D quadrature: worst %.3g", worst);
    free(phix);
    free(phiy);
    wt_texture_free(t);
    free(tab);
}
END_TEST


/* ==== 2. The method against ground truth ================================ */

/* Failures collected over a loop, so that one run reports every figure. */
typedef struct fail_log {
    char buf[4096];
    size_t len;
    int n;
} fail_log;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void fail_add(fail_log *l, const char *fmt, ...)
{
    va_list ap;
    int k;
    l->n++;
    if (l->len + 8 >= sizeof l->buf)
        return;
    if (l->len) {
        memcpy(l->buf + l->len, "; ", 2);
        l->len += 2;
    }
    va_start(ap, fmt);
    k = vsnprintf(l->buf + l->len, sizeof l->buf - l->len, fmt, ap);
    va_end(ap);
    if (k > 0)
        l->len = l->len + (size_t)k < sizeof l->buf ? l->len + (size_t)k : sizeof l->buf - 1;
}

static void fail_check(const fail_log *l)
{
    if (l->n)
        ck_abort_msg("%d failure(s): %s", l->n, l->buf);
}

enum { SC_CHECKER, SC_PHOTO4, SC_ANISO, SC_PHOTO16, SC_COUNT };
static const char *const SCENE_NAMES[SC_COUNT] = { "checker perspective", "photo rotation x4",
                                                   "anisotropic x15", "photo rotation x16" };

/* The scenes of the comparisons (periodic textures unless told):
 *   SC_CHECKER: a 64 x 64 checkerboard (squares of 8) repeated 2 x 2 onto a
 *               trapezoid 4x narrower at the top, ~1.3 to ~9 texels per pixel;
 *   SC_PHOTO4:  the 96 x 96 photograph-like image rotated by 0.4 rad and
 *               minified 4x (the whole texture in 24 x 24 pixels of 32 x 32);
 *   SC_ANISO:   anisotropy 15, 6 texels per pixel across and 90 along;
 *   SC_PHOTO16: rotation 0.7 rad and 16x minification (4 x 4 periods). */
static wt_texture *scene_make(int kind, wt_wrap wrap, wt_mapping *m, size_t *ow, size_t *oh)
{
    size_t tw = kind == SC_CHECKER || kind == SC_ANISO ? 64 : 96, th = tw;
    float *px = malloc(tw * th * sizeof *px);
    wt_texture *t;
    ck_assert_ptr_nonnull(px);
    if (kind == SC_CHECKER) {
        static const double src[8] = { 0, 0, 128, 0, 128, 128, 0, 128 };
        static const double dst[8] = { 16, 1, 30, 1, 46, 46, 0, 46 };
        img_checker(px, tw, th, 1, 8, 0.1f, 0.9f);
        ck_assert_int_eq(wt_mapping_perspective(NULL, src, dst, m), WT_OK);
        *ow = *oh = 46;
    } else if (kind == SC_PHOTO4) {
        img_photo(px, tw, th, 1, 3);
        map_affine(m, 0.25, 0.25, 0.4, 0, 48, 48, 16, 16);
        *ow = *oh = 32;
    } else if (kind == SC_ANISO) {
        img_photo(px, tw, th, 1, 4);
        map_affine(m, 1.0 / 6, 1.0 / 90, 0.3, 0.2, 32, 32, 12, 12);
        *ow = *oh = 24;
    } else {
        img_photo(px, tw, th, 1, 5);
        map_affine(m, 1.0 / 16, 1.0 / 16, 0.7, 0, 48, 48, 12, 12);
        *ow = *oh = 24;
    }
    t = tex_new(px, tw, th, 1, wrap);
    free(px);
    return t;
}

/* The mapping followed by a shift of the output by (-dx, -dy): the crop of
 * the view starting at pixel (dx, dy). */
static void map_crop(wt_mapping *m, double dx, double dy)
{
    double h[9];
    int i;
    for (i = 0; i < 9; i++)
        h[i] = m->h[i];
    for (i = 0; i < 3; i++) {
        h[i] -= dx * h[6 + i];
        h[3 + i] -= dy * h[6 + i];
    }
    homography(h, m);
}

START_TEST(interp_matches_direct_texel_model)
{
    /* Texel-centre model against `direct` (the same texture model), the
     * default gaussian: the issue's goals, PSNR >= 60 dB at the default tol
     * and >= 90 dB at tol 1e-6 (peak 1 = the texture's range). At 1e-6
     * alpha = 0.47, so only the strongly minified scenes sample above level
     * 0 (where interp is the texel sum itself); the x16 scene keeps levels
     * >= 1 there. Each scene but the x4 one must sample a level >= 1 at the
     * default tol, or the comparison would not exercise the pyramid (x4 sits
     * at the boundary 2^1 ~ alpha sigma s = 2 alpha with alpha ~1: it may
     * sample level 0 or 1 as alpha is tuned). */
    fail_log fl = { { 0 }, 0, 0 };
    int kind, ti;
    for (kind = 0; kind < SC_COUNT; kind++) {
        wt_mapping m;
        size_t ow, oh;
        wt_texture *t = scene_make(kind, WT_WRAP_PERIODIC, &m, &ow, &oh);
        wt_prefilter f;
        wt_warp_params p;
        wt_warp_stats st;
        float *ref, *out;
        wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
        params_method(&p, WT_METHOD_DIRECT, 1e-3);
        ref = warp_run(t, &m, &f, ow, oh, &p, &st);
        note("%s: direct %.0f texels/pixel (max %.0f)", SCENE_NAMES[kind], st.texels_mean,
             st.texels_max);
        for (ti = 0; ti < 2; ti++) {
            /* direct is the exact texel sum of the same model (no quadrature
             * error of its own): the goals apply as they are. */
            const double tol = ti == 0 ? 1e-3 : 1e-6, goal = ti == 0 ? 60 : 90;
            double db;
            params_method(&p, WT_METHOD_INTERP, tol);
            out = warp_run(t, &m, &f, ow, oh, &p, &st);
            db = psnr_of(ref, out, ow * oh, 1.0);
            note("%s: interp tol %g: %.1f dB vs direct; %.0f samples/pixel, level mean %.2f "
                 "max %.0f, error estimate max %.3g", SCENE_NAMES[kind], tol, db,
                 st.samples_mean, st.level_mean, st.level_max, st.error_max);
            if (!(db >= goal))
                fail_add(&fl, "%s: interp at tol %g is %.2f dB from direct (goal %g)",
                         SCENE_NAMES[kind], tol, db, goal);
            if (ti == 0 && kind != SC_PHOTO4 && !(st.level_max >= 1))
                fail_add(&fl, "%s: level max %g at the default tol", SCENE_NAMES[kind],
                         st.level_max);
            if (ti == 1 && kind == SC_PHOTO16 && !(st.level_max >= 1))
                fail_add(&fl, "%s: level max %g at tol 1e-6", SCENE_NAMES[kind], st.level_max);
            free(out);
        }
        free(ref);
        wt_texture_free(t);
    }
    fail_check(&fl);
}
END_TEST

START_TEST(interp_matches_direct_d6_model)
{
    /* D6 model against `direct-d6` (periodic): the same goals. direct-d6
     * costs ~64 quadrature points per texel, so the anisotropic and x16
     * scenes are compared on central crops (4 x 4 and 8 x 8 pixels); the
     * checker and x4 scenes in full. direct-d6 is itself a midpoint rule of
     * step 1/8 texel (measured against a 1/32 rule on 8 pixels of the
     * checker scene: <= 1.1e-4, rms 4e-5, i.e. ~85 dB), so the 90 dB goal
     * may be out of this reference's reach on the checker; interp's D6
     * model measured 6e-3 from the 1/32 rule at the scene's near rows
     * (~1.3 texels per pixel), where direct-d6 agrees with it to 1e-6. */
    static const size_t crop[SC_COUNT] = { 0, 0, 4, 8 };
    fail_log fl = { { 0 }, 0, 0 };
    int kind, ti;
    for (kind = 0; kind < SC_COUNT; kind++) {
        wt_mapping m;
        size_t ow, oh;
        wt_texture *t = scene_make(kind, WT_WRAP_PERIODIC, &m, &ow, &oh);
        wt_prefilter f;
        wt_warp_params p;
        wt_warp_stats st;
        float *ref, *out;
        if (crop[kind]) {
            map_crop(&m, (double)(ow - crop[kind]) / 2, (double)(oh - crop[kind]) / 2);
            ow = oh = crop[kind];
        }
        wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
        params_method(&p, WT_METHOD_DIRECT_D6, 1e-3);
        ref = warp_run(t, &m, &f, ow, oh, &p, NULL);
        for (ti = 0; ti < 2; ti++) {
            /* The goals are against the true integral. direct-d6's own
             * midpoint rule (1/8 texel) is off by up to 1.1e-4 per pixel on
             * the checker's edges (d6_model_against_a_converged_quadrature,
             * where interp at 1e-6 is within 1.4e-6 of a converged integral
             * at the same pixels), ~1.6e-4 rms over this plane (75.8 dB
             * between the two). So here the 90 dB goal is only decidable
             * through the triangle inequality: rms(interp - d6) <=
             * rms(interp - truth) + rms(d6 - truth) <= 3.2e-5 + 1.6e-4, i.e.
             * >= 74.3 dB against direct-d6 (bound 74); the converged test
             * checks the goal itself. The other scenes are smooth, where
             * direct-d6 is far more accurate: 90 dB. */
            const double tol = ti == 0 ? 1e-3 : 1e-6;
            const double goal = ti == 0 ? 60 : kind == SC_CHECKER ? 74 : 90;
            double db;
            params_method(&p, WT_METHOD_INTERP, tol);
            p.model = WT_MODEL_D6;
            out = warp_run(t, &m, &f, ow, oh, &p, &st);
            db = psnr_of(ref, out, ow * oh, 1.0);
            note("%s (D6 model, %zu x %zu): interp tol %g: %.1f dB vs direct-d6, level mean "
                 "%.2f, error estimate max %.3g", SCENE_NAMES[kind], ow, oh, tol, db,
                 st.level_mean, st.error_max);
            if (!(db >= goal))
                fail_add(&fl, "%s: interp (D6 model) at tol %g is %.2f dB from direct-d6 "
                         "(goal %g)", SCENE_NAMES[kind], tol, db, goal);
            free(out);
        }
        free(ref);
        wt_texture_free(t);
    }
    fail_check(&fl);
}
END_TEST

/* The D6 model's integral for pixel (x, y) by the midpoint rule of step
 * 1 / n texel over the footprint box: F_near (lib/scene/footprint.c) times T_rec
 * (wt_d6_value_at, the reconstruction direct-d6 integrates), normalised. */
static double d6_fine(const wt_scene *sc, size_t x, size_t y, int n)
{
    const double x0 = (double)x + 0.5, y0 = (double)y + 0.5, h = 1.0 / n;
    wt_footprint fp;
    double s = 0, w = 0, u, v;
    ck_assert_int_eq(wt_footprint_of(sc, x0, y0, &fp), WT_OK);
    ck_assert(fp.sky_weight == 0 && fp.far_weight == 0);
    for (v = floor(fp.v0) + h / 2; v < fp.v1; v += h)
        for (u = floor(fp.u0) + h / 2; u < fp.u1; u += h) {
            double F = wt_warped_filter_near(sc, x0, y0, u, v), T[4];
            if (F == 0)
                continue;
            wt_d6_value_at(sc, u, v, T);
            s += F * T[0];
            w += F;
        }
    return s / w;
}

START_TEST(d6_model_against_a_converged_quadrature)
{
    /* direct-d6 is a midpoint rule of step 1/8 texel, off by up to ~1e-4
     * on the checker's edges, so it cannot tell 90 dB. Here the reference
     * is the same integral by steps of 1/32 and 1/64 texel on four pixels
     * of the checker perspective (near rows at ~1.3 texels per pixel, the
     * middle, a far row), each warped as the single pixel of a shifted
     * view: the two rules agree to <= 2.6e-6 (asserted < 1e-5: the reference
     * is converged; 1/16 is still 1.2e-5 off), and interp's D6 model at tol
     * 1e-6 must be within 3.2e-5 of it at each pixel, the 90 dB goal as a
     * per-pixel error (10^(-90/20)). direct-d6's own error is printed. */
    static const size_t pix[4][2] = { { 23, 44 }, { 23, 30 }, { 10, 40 }, { 22, 10 } };
    fail_log fl = { { 0 }, 0, 0 };
    wt_mapping m0;
    size_t ow, oh;
    wt_texture *t = scene_make(SC_CHECKER, WT_WRAP_PERIODIC, &m0, &ow, &oh);
    wt_prefilter f;
    int i;
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    for (i = 0; i < 4; i++) {
        const size_t x = pix[i][0], y = pix[i][1];
        wt_mapping m = m0;
        wt_warp_params p;
        wt_scene sc;
        float *ref, *out;
        double r32, r64;
        map_crop(&m, (double)x, (double)y);
        params_method(&p, WT_METHOD_DIRECT_D6, 1e-3);
        ref = warp_run(t, &m, &f, 1, 1, &p, NULL);
        ck_assert_int_eq(wt_scene_init(NULL, t, &m, &f, 1, 1, &p, &sc), WT_OK);
        r32 = d6_fine(&sc, 0, 0, 32);
        r64 = d6_fine(&sc, 0, 0, 64);
        wt_scene_release(&sc);
        params_method(&p, WT_METHOD_INTERP, 1e-6);
        p.model = WT_MODEL_D6;
        out = warp_run(t, &m, &f, 1, 1, &p, NULL);
        {
            /* Where the level rule asks for a lattice below the texels the D6
             * model integrates the pixel as direct-d6 does (its pyramid starts
             * at the texels; docs/resampling.md), and so inherits direct-d6's
             * 1/8-texel quadrature error (1.1e-4 at (23, 30)). The goal is the
             * same there: the user asked for tol 1e-6, and the note says which
             * path a pixel took. */
            wt_scene isc;
            wt_footprint fp;
            int sub;
            ck_assert_int_eq(wt_scene_init(NULL, t, &m, &f, 1, 1, &p, &isc), WT_OK);
            ck_assert_int_eq(wt_footprint_of(&isc, 0.5, 0.5, &fp), WT_OK);
            sub = wt_interp_subtexel(&isc, &fp, 0.5, 0.5);
            wt_scene_release(&isc);
            note("D6 pixel (%zu, %zu): 1/64 rule %.8f (1/32: %+.2g); interp 1e-6 %+.3g%s, "
                 "direct-d6 %+.3g", x, y, r64, r32 - r64, out[0] - r64,
                 sub ? " (direct-d6's integral: magnified)" : "", ref[0] - r64);
            ck_assert_double_lt(fabs(r32 - r64), 1e-5);
            if (!(fabs(out[0] - r64) <= 3.2e-5))
                fail_add(&fl, "pixel (%zu, %zu): interp's D6 model at tol 1e-6 is %.3g from the "
                         "converged integral %.8f (direct-d6: %.3g)", x, y, out[0] - r64, r64,
                         ref[0] - r64);
        }
        free(ref);
        free(out);
    }
    wt_texture_free(t);
    fail_check(&fl);
}
END_TEST

START_TEST(d6_model_under_magnification)
{
    /* The D6 model's texture is continuous (T_rec), so under magnification
     * the pixel is a local average of T_rec over a footprint smaller than a
     * texel: direct-d6 resolves it (steps of side/64), the texel centres do
     * not. The D6 model is documented as direct-d6's model, and the goal
     * (60 dB at the default tol) applies at every scale. Smooth texture
     * plus noise (range ~0.6), scales 4, 2 and 1 output pixels per texel. */
    static const double scales[3] = { 4, 2, 1 };
    fail_log fl = { { 0 }, 0, 0 };
    float px[32 * 32];
    wt_texture *t;
    int k, i;
    uint64_t s = 99;
    for (i = 0; i < 32 * 32; i++)
        px[i] = (float)(0.5 + 0.25 * sin(TWO_PI * (i % 32 + 0.5) / 32) *
                                  cos(TWO_PI * (i / 32 + 0.5) / 32) + 0.1 * tu_rand(&s));
    t = tex_new(px, 32, 32, 1, WT_WRAP_PERIODIC);
    for (k = 0; k < 3; k++) {
        wt_mapping m;
        wt_prefilter f;
        wt_warp_params p;
        wt_warp_stats st;
        float *ref, *out;
        double db;
        map_affine(&m, scales[k], scales[k], 0, 0, 3.3, 5.1, 0, 0);
        wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
        params_method(&p, WT_METHOD_DIRECT_D6, 1e-3);
        ref = warp_run(t, &m, &f, 16, 16, &p, NULL);
        params_method(&p, WT_METHOD_INTERP, 1e-3);
        p.model = WT_MODEL_D6;
        out = warp_run(t, &m, &f, 16, 16, &p, &st);
        db = psnr_of(ref, out, 256, 1.0);
        note("D6 model at scale %g: %.1f dB vs direct-d6, error estimate max %.3g", scales[k],
             db, st.error_max);
        if (!(db >= 60))
            fail_add(&fl, "scale %g: D6 model %.2f dB from direct-d6 (goal 60; the error "
                     "estimate says %.3g)", scales[k], db, st.error_max);
        free(ref);
        free(out);
    }
    wt_texture_free(t);
    fail_check(&fl);
}
END_TEST

START_TEST(every_filter_kind_against_direct)
{
    /* All seven named kinds at the default tol on the checker perspective
     * (edges in the texture, levels 0..2) and the x16 photo (levels >= 2 for
     * every kind) against direct: the bound is the issue's goal at the
     * default tol, 60 dB, for every kind (the kinds differ in smoothness,
     * but the tolerance is the user's, not the filter's). The details must
     * do something for the discontinuous kinds: with max_depth 0 (the
     * level-C samples alone) the box and disc filters must be >= 10 dB worse
     * on the edge-rich checker (measured at the time of writing: box 47.9
     * vs 82.8 dB, disc 47.2 vs 71.7 dB; the tent, kinked inside its support,
     * 51.1 and 54.1 dB with or without details, below the goal). max_depth 0
     * never takes more samples than the default. */
    fail_log fl = { { 0 }, 0, 0 };
    static const int scenes[2] = { SC_CHECKER, SC_PHOTO16 };
    int si, k;
    for (si = 0; si < 2; si++) {
        const int kind = scenes[si];
        wt_mapping m;
        size_t ow, oh;
        wt_texture *t = scene_make(kind, WT_WRAP_PERIODIC, &m, &ow, &oh);
        for (k = 0; k < WT_FILTER_USER; k++) {
            wt_prefilter f;
            wt_warp_params p;
            wt_warp_stats st, st0;
            float *ref, *out, *out0;
            double db, db0;
            wt_prefilter_defaults(&f, (wt_filter_kind)k);
            params_method(&p, WT_METHOD_DIRECT, 1e-3);
            ref = warp_run(t, &m, &f, ow, oh, &p, NULL);
            params_method(&p, WT_METHOD_INTERP, 1e-3);
            out = warp_run(t, &m, &f, ow, oh, &p, &st);
            db = psnr_of(ref, out, ow * oh, 1.0);
            p.max_depth = 0;
            out0 = warp_run(t, &m, &f, ow, oh, &p, &st0);
            db0 = psnr_of(ref, out0, ow * oh, 1.0);
            note("%s, %s: %.1f dB (max_depth 0: %.1f dB), %.0f samples/pixel (%.0f), level "
                 "max %.0f", SCENE_NAMES[kind], wt_prefilter_name((wt_filter_kind)k), db, db0,
                 st.samples_mean, st0.samples_mean, st.level_max);
            if (!(db >= 60))
                fail_add(&fl, "%s, %s: %.2f dB from direct (bound 60)", SCENE_NAMES[kind],
                         wt_prefilter_name((wt_filter_kind)k), db);
            if (kind == SC_CHECKER && (k == WT_FILTER_BOX || k == WT_FILTER_DISC) &&
                !(db >= db0 + 10))
                fail_add(&fl, "%s, %s: the details gain only %.2f dB over max_depth 0",
                         SCENE_NAMES[kind], wt_prefilter_name((wt_filter_kind)k), db - db0);
            /* max_depth 0 refines nothing: no more samples than the default */
            if (!(st0.samples_mean <= st.samples_mean))
                fail_add(&fl, "%s, %s: max_depth 0 takes more samples (%g > %g)",
                         SCENE_NAMES[kind], wt_prefilter_name((wt_filter_kind)k),
                         st0.samples_mean, st.samples_mean);
            free(ref);
            free(out);
            free(out0);
        }
        wt_texture_free(t);
    }
    fail_check(&fl);
}
END_TEST

/* ==== 3b. Every prefilter setting ======================================= */

/* The scenes of the prefilter sweeps, 8 x 8 pixels of the 32 x 32 texture:
 * a rotated 2x and 8x minification, a 3x magnification and a plane
 * (64 x 64 texels onto a trapezoid 2.7x narrower at the top: ~3 to ~16
 * texels per pixel, so the level varies over a footprint). */
enum { SW_MIN2, SW_MIN8, SW_MAG3, SW_PLANE, SW_COUNT };
static const char *const SWEEP_NAMES[SW_COUNT] = { "x2 minified", "x8 minified",
                                                   "x3 magnified", "plane" };

static void sweep_map(int kind, wt_mapping *m)
{
    static const double src[8] = { 0, 0, 64, 0, 64, 64, 0, 64 };
    static const double dst[8] = { 3, 0.5, 5, 0.5, 8, 7.5, 0, 7.5 };
    if (kind == SW_MIN2)
        map_affine(m, 0.5, 0.5, 0.3, 0, 16, 16, 4, 4);
    else if (kind == SW_MIN8)
        map_affine(m, 1.0 / 8, 1.0 / 8, 0.2, 0, 16, 16, 4, 4);
    else if (kind == SW_MAG3)
        map_affine(m, 3, 3, 0.3, 0, 16, 16, 4, 4);
    else
        ck_assert_int_eq(wt_mapping_perspective(NULL, src, dst, m), WT_OK);
}

/* interp against direct on every sweep scene for one prefilter at tol; a
 * failure below goal is logged. */
static void sweep_filter(fail_log *fl, const wt_texture *t, const wt_prefilter *f, double tol,
                         double goal)
{
    int kind;
    for (kind = 0; kind < SW_COUNT; kind++) {
        wt_mapping m;
        wt_warp_params p;
        wt_warp_stats st;
        float *ref, *out;
        double db;
        sweep_map(kind, &m);
        params_method(&p, WT_METHOD_DIRECT, tol);
        ref = warp_run(t, &m, f, 8, 8, &p, NULL);
        params_method(&p, WT_METHOD_INTERP, tol);
        out = warp_run(t, &m, f, 8, 8, &p, &st);
        db = psnr_of(ref, out, 64, 1.0);
        note("%s, %s sigma %g radius %g, tol %g: %.1f dB vs direct, level max %.0f, %.0f "
             "samples/pixel", SWEEP_NAMES[kind], wt_prefilter_name(f->kind), f->sigma, f->radius,
             tol, db, st.level_max, st.samples_mean);
        if (!(db >= goal))
            fail_add(fl, "%s, %s sigma %g radius %g: %.2f dB from direct (goal %g)",
                     SWEEP_NAMES[kind], wt_prefilter_name(f->kind), f->sigma, f->radius, db,
                     goal);
        free(ref);
        free(out);
    }
}

static const double SWEEP_RADII[5] = { 0.5, 1, 2, 4, 8 };

/* The sweeps' texture, the issue's c32: a 32 x 32 checkerboard of 4-texel
 * squares (periodic), edges at every scale the levels use. */
static wt_texture *sweep_texture(void)
{
    float px[32 * 32];
    img_checker(px, 32, 32, 1, 4, 0.1f, 0.9f);
    return tex_new(px, 32, 32, 1, WT_WRAP_PERIODIC);
}

START_TEST(gaussian_sigma_against_radius)
{
    /* The gaussian cut at R for sigma from R / 32 to 32 R: once sigma
     * passes R / 2 it is nearly a disc of radius R, whose scale is R, not
     * sigma, and whose edge at the cut needs details. With sigma as its
     * scale (the level rule before) sigma 4, radius 2 sampled every 8
     * texels at 2x minification, one lattice step across the support: 52
     * of these 140 warps were below 60 dB (1.8 dB the least of those the
     * message listed), the issue's row 14.7 dB. The texture is sweep_texture's. The goal is 60 dB at
     * tol 1e-4: at the default tol the 4-texel squares are hard whatever
     * the filter (docs/reliability.md, "Prefilter settings": the default
     * gaussian at 4x, 52.0 dB; this gaussian at sigma 4, radius 1 is the
     * disc's 85.8 dB there), the tolerance's accuracy, not a setting's.
     * The issue's row itself (16 x 16, 2x, sigma 4, radius 2, the default
     * tol) must reach 60 dB (87.0 dB measured). */
    static const double sigmas[7] = { 0.25, 0.5, 1, 2, 4, 8, 16 };
    fail_log fl = { { 0 }, 0, 0 };
    wt_texture *t = sweep_texture();
    int a, b;
    for (a = 0; a < 7; a++)
        for (b = 0; b < 5; b++) {
            wt_prefilter f;
            wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
            f.sigma = sigmas[a];
            f.radius = SWEEP_RADII[b];
            sweep_filter(&fl, t, &f, 1e-4, 60);
        }
    {
        wt_mapping m;
        wt_prefilter f;
        wt_warp_params p;
        float *ref, *out;
        double db;
        map_affine(&m, 0.5, 0.5, 0, 0, 16, 16, 8, 8);
        wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
        f.sigma = 4;
        params_method(&p, WT_METHOD_DIRECT, 1e-3);
        ref = warp_run(t, &m, &f, 16, 16, &p, NULL);
        params_method(&p, WT_METHOD_INTERP, 1e-3);
        out = warp_run(t, &m, &f, 16, 16, &p, NULL);
        db = psnr_of(ref, out, 256, 1.0);
        note("the issue's row: %.1f dB vs direct", db);
        if (!(db >= 60))
            fail_add(&fl, "sigma 4 radius 2 at 2x, default tol: %.2f dB from direct", db);
        free(ref);
        free(out);
    }
    wt_texture_free(t);
    fail_check(&fl);
}
END_TEST

/* A user function with a jump at its radius (to half its peak), set per
 * test: every_kind_at_every_radius's. */
static double sweep_user_radius;
static double sweep_user_fn(void *user, double r)
{
    (void)user;
    return 1 - 0.5 * r * r / (sweep_user_radius * sweep_user_radius);
}

START_TEST(every_kind_at_every_radius)
{
    /* Every other kind at radii 0.5 to 8 on the sweep's scenes (the scale
     * of each is its radius: lib/methods/interp_filter.c,
     * wt_interp_filter_scale), against direct at tol 1e-4: 60 dB. The
     * checkerboard is the gaussian sweep's, and so is the reason for tol
     * 1e-4 (Mitchell at the default tol and 4x: 52.2 dB, the default
     * gaussian's 52.0). Before and after the gaussian's change alike (a
     * guard): least 62.5 dB, measured. */
    fail_log fl = { { 0 }, 0, 0 };
    wt_texture *t = sweep_texture();
    int k, b;
    for (k = WT_FILTER_BOX; k <= WT_FILTER_USER; k++)
        for (b = 0; b < 5; b++) {
            wt_prefilter f;
            wt_prefilter_defaults(&f, (wt_filter_kind)k);
            f.radius = SWEEP_RADII[b];
            if (k == WT_FILTER_USER) {
                sweep_user_radius = f.radius;
                f.eval = sweep_user_fn;
            }
            sweep_filter(&fl, t, &f, 1e-4, 60);
        }
    wt_texture_free(t);
    fail_check(&fl);
}
END_TEST

START_TEST(level_rule)
{
    /* A uniform affine minification by s (rotated) with the gaussian of
     * sigma 0.5: the level is the largest C with 2^C <= alpha sigma s
     * (include/wavetex.h), the same at every pixel (mean == max). alpha is
     * set by hand (it overrides tol), with alpha sigma s away from powers of
     * two: 1.5 * 0.5 * 8 = 6 (C = 2), * 16 = 12 (3), * 12 = 9 (3); 7 * 0.5 *
     * 16 = 56 (5); s = 1 and 1/4 (magnification): 0; 0.2 * 0.5 * 12 = 1.2
     * (0). The pyramid holds at least the level sampled.
     * wt_warp_params_set_tol: alpha follows tol^(1/6) at and below the
     * default tol (the ratio between two tols, 1e-12 relative; its constant
     * and its cap for coarse tols are being tuned, so they are not fixed
     * here), grows with tol above it, and detail_tol = tol / 10; the
     * defaults are interp, texel model, tol 1e-3. */
    static const struct { double s, alpha; int level; } cases[] = {
        { 8, 1.5, 2 }, { 16, 1.5, 3 }, { 12, 1.5, 3 }, { 16, 7, 5 }, { 1, 1.5, 0 },
        { 0.25, 1.5, 0 }, { 12, 0.2, 0 },
    };
    static const double tols[3] = { 1e-4, 1e-6, 1e-9 };
    float px[32 * 32];
    wt_texture *t;
    wt_warp_params p, q;
    size_t i;
    tu_fill_f(px, 32 * 32, 8);
    t = tex_new(px, 32, 32, 1, WT_WRAP_PERIODIC);
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        wt_mapping m;
        wt_prefilter f;
        wt_warp_stats st;
        float *out;
        map_affine(&m, 1 / cases[i].s, 1 / cases[i].s, 0.3, 0, 16, 16, 4, 4);
        wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
        params_method(&p, WT_METHOD_INTERP, 1e-3);
        p.interp_alpha = cases[i].alpha;
        /* x16 covers 8 x 8 x 16^2 texels: no horizon averaging */
        p.horizon_periods = 1e3;
        out = warp_run(t, &m, &f, 8, 8, &p, &st);
        if (!(st.level_max == cases[i].level && st.level_mean == cases[i].level))
            ck_abort_msg("scale 1/%g alpha %g: level mean %g max %g, want %d", cases[i].s,
                         p.interp_alpha, st.level_mean, st.level_max, cases[i].level);
        ck_assert_int_ge(st.pyramid_levels, cases[i].level);
        ck_assert_uint_gt(st.pyramid_bytes, 0);
        free(out);
    }
    wt_warp_params_defaults(&p);
    ck_assert_int_eq(p.method, WT_METHOD_INTERP);
    ck_assert_int_eq(p.model, WT_MODEL_TEXEL);
    ck_assert_double_eq(p.tol, 1e-3);
    ck_assert(p.interp_alpha > 0 && isfinite(p.interp_alpha));
    ck_assert_double_eq_tol(p.detail_tol, 1e-4, 1e-18);
    for (i = 0; i < 3; i++) {
        q = p;
        wt_warp_params_set_tol(&q, tols[i]);
        ck_assert_double_eq_tol(q.interp_alpha / p.interp_alpha, pow(tols[i] / 1e-3, 1.0 / 6),
                                1e-12);
        ck_assert_double_eq_tol(q.detail_tol, tols[i] / 10, 1e-15 * tols[i]);
    }
    q = p;
    wt_warp_params_set_tol(&q, 0.1);
    ck_assert(isfinite(q.interp_alpha) && q.interp_alpha >= p.interp_alpha);
    /* tol / 10 for every filter here; the warp holds a signed one at 1e-3
     * (signed_filters_keep_lattice_and_details). */
    ck_assert_double_eq_tol(q.detail_tol, 1e-2, 1e-17);
    wt_texture_free(t);
}
END_TEST

START_TEST(signed_filters_keep_lattice_and_details)
{
    /* A horizon cut (map_horizon; 16 x 16 output, the horizon at row 4):
     * the details dropped at the cut let a signed filter's sliver of near
     * weight swing a pixel beyond the data's range, so the warp keeps a
     * signed filter's details to 1e-3 and its lattice to alpha 1.5 (coarser
     * it no longer follows the lobes) whatever the parameters say: lanczos3
     * and mitchell at detail_tol 1e-2 and alpha 2.2 give the image of 1e-3
     * and 1.5 bit for bit.
     * A non-negative filter (the gaussian) follows detail_tol: fewer
     * details at 1e-2, so a different image and fewer samples (this scene
     * refines along the cut at 1e-3), and every value within the range of
     * the texture and the sky's background, [0, 0.9] (a convex combination,
     * to float rounding: 1e-6). */
    static const wt_filter_kind kinds[3] = { WT_FILTER_LANCZOS3, WT_FILTER_MITCHELL,
                                             WT_FILTER_GAUSSIAN };
    enum { N = 16 };
    float px[32 * 32];
    wt_texture *t;
    wt_mapping m;
    int k;
    size_t i;
    img_checker(px, 32, 32, 1, 4, 0.1f, 0.9f);
    t = tex_new(px, 32, 32, 1, WT_WRAP_PERIODIC);
    map_horizon(&m, 4, 16, 8, 4, 40);
    for (k = 0; k < 3; k++) {
        wt_prefilter pf;
        wt_warp_params p;
        wt_warp_stats s1, s2;
        float *fine, *coarse;
        wt_prefilter_defaults(&pf, kinds[k]);
        params_method(&p, WT_METHOD_INTERP, 1e-3);
        p.detail_tol = 1e-3;
        p.interp_alpha = 1.5;
        fine = warp_run(t, &m, &pf, N, N, &p, &s1);
        p.detail_tol = 1e-2;
        if (kinds[k] != WT_FILTER_GAUSSIAN)
            p.interp_alpha = 2.2;
        coarse = warp_run(t, &m, &pf, N, N, &p, &s2);
        if (kinds[k] != WT_FILTER_GAUSSIAN) {
            ck_assert_mem_eq(fine, coarse, N * N * sizeof *fine);
        } else {
            ck_assert(memcmp(fine, coarse, N * N * sizeof *fine) != 0);
            ck_assert_double_lt(s2.samples_mean, s1.samples_mean);
            for (i = 0; i < N * N; i++)
                ck_assert(coarse[i] >= -1e-6f && coarse[i] <= 0.9f + 1e-6f);
        }
        free(fine);
        free(coarse);
    }
    wt_texture_free(t);
}
END_TEST

START_TEST(level_rule_spends_the_budget_on_one_axis)
{
    /* The per-axis rule keeps each axis' term q^6 <= 1, q = 2^j |D tau e|
     * / (alpha sigma_eff); the sum of both is what bounds the interpolation
     * error (at most 2), so one axis takes the next level where that sum
     * stays within 2 (lib/methods/interp_filter.c, spend_budget). On a rotated
     * uniform minification by s (both columns 1 / s; gaussian sigma 0.5,
     * alpha 1: q = 2^j / (0.5 s)), over 400 scales from 1 to 2000, at the
     * centre texel: (1) both terms within 2 (1e-9: the rule's slack) where the
 * scale allows level 1 (below, level 0 is a floor), (2)
     * no more than one axis past the per-axis rule, and by one level, (3)
     * the choice is maximal: one more level on either axis breaks the sum
     * or the one-axis rule, (4) isotropic levels (aniso_levels 0) and the
     * box filter (its sigma_eff is a convention: the details at its edges
     * do the work) never split. Spot checks: s = 2^C / (0.5 q) with q =
     * 0.52 (64 q^6 + q^6 = 1.28) splits, q = 0.6 (3.03) does not. */
    float px[32 * 32];
    wt_texture *t;
    int k, raised_any = 0;
    tu_fill_f(px, 32 * 32, 8);
    t = tex_new(px, 32, 32, 1, WT_WRAP_PERIODIC);
    for (k = 0; k < 404; k++) {
        const double q_spot = k & 1 ? 0.6 : 0.52;
        const double s = k < 400 ? pow(2000.0, k / 399.0) : ldexp(1, 3 + (k - 400) / 2) / (0.5 * q_spot);
        int f;
        for (f = 0; f < 3; f++) {
            wt_mapping m;
            wt_prefilter pf;
            wt_warp_params p;
            wt_scene sc;
            int jx, jy, cx, cy, ex;
            double qx, qy, sum;
            map_affine(&m, 1 / s, 1 / s, 0.3, 0, 16, 16, 4, 4);
            wt_prefilter_defaults(&pf, f == 1 ? WT_FILTER_BOX : WT_FILTER_GAUSSIAN);
            params_method(&p, WT_METHOD_INTERP, 1e-3);
            p.interp_alpha = 1;
            p.horizon_periods = 1e9;
            if (f == 2)
                p.aniso_levels = 0;
            ck_assert_int_eq(wt_scene_init(NULL, t, &m, &pf, 8, 8, &p, &sc), WT_OK);
            wt_interp_levels_at(&sc, 16.5, 16.5, 30, &jx, &jy);
            wt_scene_release(&sc);
            /* the per-axis rule alone: the largest c with 2^c <= 0.5 s (box: R / 2 s) */
            {
                const double r = (f == 1 ? pf.radius / 2 : 0.5) * s;
                cx = 0;
                while (ldexp(1, cx + 1) <= r * (1 + 1e-9))
                    cx++;
                cy = cx;
                qx = ldexp(1, jx) / r;
                qy = ldexp(1, jy) / r;
            }
            sum = pow(qx, 6) + pow(qy, 6);
            ex = (jx - cx) + (jy - cy);
            if (f != 0) {
                if (jx != cx || jy != cy)
                    ck_abort_msg("s %g %s: levels (%d, %d), the per-axis rule's (%d, %d)", s,
                                 f == 1 ? "box" : "isotropic", jx, jy, cx, cy);
                continue;
            }
            /* (below r = 1 level 0 is a floor, whatever its terms) */
            if ((cx > 0 && !(sum <= 2 * (1 + 1e-9))) || jx < cx || jy < cy || ex > 1)
                ck_abort_msg("s %g: levels (%d, %d) from (%d, %d), q %g %g, sum of terms %g", s,
                             jx, jy, cx, cy, qx, qy, sum);
            if (ex == 0 && !(64 * pow(qx, 6) + pow(qy, 6) > 2 && pow(qx, 6) + 64 * pow(qy, 6) > 2))
                ck_abort_msg("s %g: levels (%d, %d) left budget: q %g %g", s, jx, jy, qx, qy);
            raised_any |= ex;
            if (k >= 400 && ex != (k & 1 ? 0 : 1))
                ck_abort_msg("s %g (q %g): %d axes raised", s, q_spot, ex);
        }
    }
    ck_assert(raised_any);
    wt_texture_free(t);
}
END_TEST

/* ==== 3. Magnification ================================================== */

START_TEST(magnification_equals_direct)
{
    /* 2x and 4x up across the texture's corner (the seam of every wrap): the
     * level is 0, so interp's coefficients are F at the texel centres, the
     * very sum of `direct` (and its nearest-texel fallback where no centre
     * carries weight); the order of summation differs: 1e-6 relative to
     * the output's magnitude (float output rounding 6e-8, double sums). No
     * details at level 0: the error estimate is 0. */
    static const wt_filter_kind kinds[4] = { WT_FILTER_GAUSSIAN, WT_FILTER_BOX,
                                             WT_FILTER_LANCZOS3, WT_FILTER_DISC };
    static const float border[4] = { 0.9f, 0.1f, 0, 0 };
    float px[20 * 13 * 2];
    int sc, wrap, k;
    tu_fill_f(px, 20 * 13 * 2, 31);
    for (wrap = 0; wrap < 4; wrap++) {
        wt_texture *t = tex_new(px, 20, 13, 2, (wt_wrap)wrap);
        for (sc = 0; sc < 2; sc++)
            for (k = 0; k < 4; k++) {
                const double s = sc == 0 ? 2 : 4;
                wt_mapping m;
                wt_prefilter f;
                wt_warp_params p;
                wt_warp_stats st;
                float *ref, *out;
                double e;
                /* the view centred on the corner (0, 0), rotated a little */
                map_affine(&m, s, s, 0.2, 0, 0, 0, 10, 10);
                wt_prefilter_defaults(&f, kinds[k]);
                params_method(&p, WT_METHOD_DIRECT, 1e-3);
                memcpy(p.border, border, sizeof border);
                ref = warp_run(t, &m, &f, 20, 20, &p, NULL);
                p.method = WT_METHOD_INTERP;
                out = warp_run(t, &m, &f, 20, 20, &p, &st);
                e = tu_rel_maxerr_f(out, ref, 20 * 20 * 2);
                if (!(e <= 1e-6))
                    ck_abort_msg("x%g wrap %d %s: interp differs from direct by %g relative", s,
                                 wrap, wt_prefilter_name(kinds[k]), e);
                ck_assert_double_eq(st.level_max, 0);
                ck_assert_double_eq(st.error_max, 0);
                free(ref);
                free(out);
            }
        wt_texture_free(t);
    }
}
END_TEST

/* ==== 4. Constants ====================================================== */

static const float CONST3[3] = { 0.7f, 0.2f, 0.45f };

START_TEST(constant_comes_back_everywhere)
{
    /* out = (S + far + sky) / (W + far weight + sky weight) with S = c W for
     * a constant (the near weight is the sum of the same coefficients that
     * meet G_j = c): exact but for float rounding of the output and, in the
     * D6 model, the float V0 coefficients: 1e-6 relative. Regimes:
     * magnification x4 across the corner, minification x6 rotated,
     * anisotropy 16 (x4 by x64), the horizon inside the image (sky,
     * far band, near rows), minification x1000 (all far); every wrap
     * (border colour = background = the constant), every named filter,
     * max_depth 0 and 8, tol 0.1 and 1e-6, both models (D6: periodic and
     * mirror; at tol 1e-6 two kinds on a 4 x 4 crop, for time). */
    enum { TW = 16, TH = 16 };
    float px[TW * TH * 3];
    int wrap, model, reg, k, md, ti, i, c;
    double worst = 0;
    for (i = 0; i < TW * TH; i++)
        for (c = 0; c < 3; c++)
            px[i * 3 + c] = CONST3[c];
    for (wrap = 0; wrap < 4; wrap++) {
        wt_texture *t = tex_new(px, TW, TH, 3, (wt_wrap)wrap);
        for (model = 0; model < 2; model++) {
            if (model == WT_MODEL_D6 && (wrap == WT_WRAP_CLAMP || wrap == WT_WRAP_BORDER))
                continue;
            for (reg = 0; reg < 5; reg++) {
                wt_mapping m;
                size_t ow = 12, oh = 12;
                switch (reg) {
                case 0: map_affine(&m, 4, 4, 0.3, 0, 0, 0, 6, 6); break;
                case 1: map_affine(&m, 1.0 / 6, 1.0 / 6, 0.5, 0, 8, 8, 6, 6); break;
                case 2: map_affine(&m, 1.0 / 4, 1.0 / 64, 0.3, 0.2, 8, 8, 6, 6); break;
                case 3: map_horizon(&m, 1, 8, 8, 3, 2); ow = 16; break;
                default: map_affine(&m, 1e-3, 1e-3, 0, 0, 0, 0, 0, 0); ow = oh = 4; break;
                }
                for (k = 0; k < WT_FILTER_USER; k++)
                    for (md = 0; md < 2; md++)
                        for (ti = 0; ti < 2; ti++) {
                            wt_prefilter f;
                            wt_warp_params p;
                            float *out;
                            size_t q, w1 = ow, h1 = oh;
                            /* The D6 model at tol 1e-6 resolves F below the
                             * texel (~25 ms per pixel on the anisotropic
                             * regime): gaussian and box, max_depth 8, 4 x 4
                             * pixels. */
                            if (model == WT_MODEL_D6 && ti) {
                                if ((k != WT_FILTER_GAUSSIAN && k != WT_FILTER_BOX) || !md)
                                    continue;
                                w1 = ow < 4 ? ow : 4;
                                h1 = oh < 4 ? oh : 4;
                            }
                            wt_prefilter_defaults(&f, (wt_filter_kind)k);
                            params_method(&p, WT_METHOD_INTERP, ti ? 1e-6 : 1e-1);
                            p.model = (wt_texel_model)model;
                            p.max_depth = md ? 8 : 0;
                            for (c = 0; c < 3; c++)
                                p.background[c] = p.border[c] = CONST3[c];
                            out = warp_run(t, &m, &f, w1, h1, &p, NULL);
                            for (q = 0; q < w1 * h1; q++)
                                for (c = 0; c < 3; c++) {
                                    double e = fabs(out[q * 3 + c] - CONST3[c]) / CONST3[c];
                                    if (!(e <= worst))
                                        worst = e;
                                    if (!(e <= 1e-6))
                                        ck_abort_msg("constant: wrap %d model %d regime %d %s "
                                                     "max_depth %d tol %g: pixel %zu channel "
                                                     "%d = %.9g, want %g", wrap, model, reg,
                                                     wt_prefilter_name((wt_filter_kind)k),
                                                     p.max_depth, p.tol, q, c, out[q * 3 + c],
                                                     CONST3[c]);
                                }
                            free(out);
                        }
            }
        }
        wt_texture_free(t);
    }
    note("constants: worst relative error %.3g", worst);
}
END_TEST

/* ==== 5. Extremes ======================================================= */

static void check_finite(fail_log *fl, const char *what, const float *out, size_t n,
                         const wt_warp_stats *st, const float *emap, size_t pixels)
{
    size_t i;
    if (!all_finite(out, n)) {
        for (i = 0; i < n && isfinite(out[i]); i++)
            ;
        fail_add(fl, "%s: output %zu is %g", what, i, out[i]);
    }
    if (!(isfinite(st->error_max) && st->error_max >= 0 && isfinite(st->error_mean)))
        fail_add(fl, "%s: error estimate mean %g max %g", what, st->error_mean, st->error_max);
    if (emap && !all_finite(emap, pixels)) {
        for (i = 0; i < pixels && isfinite(emap[i]); i++)
            ;
        fail_add(fl, "%s: error_map[%zu] = %g (stats max %g)", what, i, emap[i],
                 st->error_max);
    }
}

/* Every output within R (the data's range: texels, the border colour where
 * it shows, the background) of the direct method's: no blow-up of num /
 * den, whatever the tolerance (the method's errors are fractions of R). */
static void check_near_direct(fail_log *fl, const char *what, const float *out,
                              const float *ref, size_t n, const float *tex, size_t ntex,
                              float extra, float background)
{
    double lo = fmin(extra, background), hi = fmax(extra, background), r;
    size_t i;
    for (i = 0; i < ntex; i++) {
        lo = fmin(lo, tex[i]);
        hi = fmax(hi, tex[i]);
    }
    r = hi - lo;
    for (i = 0; i < n; i++)
        if (!(fabs((double)out[i] - ref[i]) <= r)) {
            fail_add(fl, "%s: output %zu = %g, direct %g (data range [%g, %g])", what, i, out[i],
                     ref[i], lo, hi);
            return;
        }
}

START_TEST(extremes_stay_finite)
{
    /* Finite input gives finite output (and a finite error estimate) at
     * the extremes: texels near FLT_MAX / 4 (up to 1e38) with a border of
     * 3e38, subnormal texels (< 1e-38), tol 1e-9 and 0.5, and the steep
     * scenes: the horizon inside the image (pixels straddle it), 1000x
     * minification (1e6 texels per pixel, summed: horizon_periods 2e6),
     * magnification x3. Non-negative filters keep the output a convex
     * combination of values <= 3e38 (finite); lanczos3 overshoots by
     * ~10 %, so it runs on the 1e38 texture without the 3e38 border. Each
     * output must also lie within the data's range of direct's (but in the
     * 1e6-texel regime, where direct would take seconds): no tolerance
     * should make the method's error exceed what it resamples. */
    enum { TW = 24, TH = 20 };
    fail_log fl = { { 0 }, 0, 0 };
    float big[TW * TH], tiny[TW * TH];
    float *emap = malloc(16 * 12 * sizeof *emap);
    uint64_t s = 5;
    int i, reg, ti, wrap, k, which;
    for (i = 0; i < TW * TH; i++) {
        big[i] = (float)(1e38 * (0.5 + 0.5 * tu_rand(&s)));
        tiny[i] = (float)(1e-38 * tu_rand(&s));
    }
    for (which = 0; which < 2; which++)
        for (wrap = 0; wrap < 4; wrap += 3) {   /* periodic, border */
            wt_texture *t = tex_new(which ? tiny : big, TW, TH, 1, (wt_wrap)wrap);
            for (reg = 0; reg < 4; reg++)
                for (ti = 0; ti < 3; ti++)
                    for (k = 0; k < 3; k++) {
                        static const wt_filter_kind kinds[3] = { WT_FILTER_GAUSSIAN,
                                                                 WT_FILTER_BOX,
                                                                 WT_FILTER_LANCZOS3 };
                        static const double tols[3] = { 1e-9, 1e-3, 0.5 };
                        wt_mapping m;
                        wt_prefilter f;
                        wt_warp_params p;
                        wt_warp_stats st;
                        size_t ow = 12, oh = 12;
                        float *out;
                        char what[160];
                        if (kinds[k] == WT_FILTER_LANCZOS3 && wrap == WT_WRAP_BORDER && !which)
                            continue;
                        /* tol 1e-9 samples level 0: the x1000 regime would be the
                         * texel sum of 1e6 texels per pixel (million_texel_footprints
                         * has it at the default tol) */
                        if (reg == 3 && ti == 0)
                            continue;
                        switch (reg) {
                        case 0: map_affine(&m, 1.0 / 5, 1.0 / 5, 0.4, 0, 12, 10, 8, 8); break;
                        case 1: map_horizon(&m, 1, 12, 8, 3, 2); ow = 16; break;
                        case 2: map_affine(&m, 3, 3, 0.1, 0, 0, 0, 8, 8); break;
                        default: map_affine(&m, 1e-3, 1e-3, 0, 0, 0, 0, 0, 0); ow = oh = 4;
                                 break;
                        }
                        wt_prefilter_defaults(&f, kinds[k]);
                        params_method(&p, WT_METHOD_INTERP, tols[ti]);
                        p.error_map = emap;
                        set_colour(p.border, which ? 1e-38f : 3e38f);
                        set_colour(p.background, which ? 0.0f : 2e38f);
                        if (reg == 3)
                            p.horizon_periods = 2e6;   /* the 1e6-texel footprints are near */
                        out = warp_run(t, &m, &f, ow, oh, &p, &st);
                        snprintf(what, sizeof what, "%s texture wrap %d regime %d tol %g %s",
                                 which ? "tiny" : "big", wrap, reg, tols[ti],
                                 wt_prefilter_name(kinds[k]));
                        check_finite(&fl, what, out, ow * oh, &st, emap, ow * oh);
                        if (reg != 3) {
                            float *ref;
                            p.method = WT_METHOD_DIRECT;
                            p.error_map = NULL;
                            ref = warp_run(t, &m, &f, ow, oh, &p, NULL);
                            check_near_direct(&fl, what, out, ref, ow * oh, which ? tiny : big,
                                              TW * TH, wrap == WT_WRAP_BORDER ? p.border[0]
                                                                              : p.background[0],
                                              p.background[0]);
                            free(ref);
                        }
                        free(out);
                    }
            wt_texture_free(t);
        }
    free(emap);
    fail_check(&fl);
}
END_TEST

START_TEST(million_texel_footprints)
{
    /* x1000 minification with a box filter: each pixel covers exactly
     * 1000 x 1000 texel centres; horizon_periods 2000 keeps them near, so
     * they are summed at a coarse level (2^C <= alpha * 0.25 * 1000: C = 7
     * at alpha ~1; asserted >= 5, any alpha above 0.13).
     * The window holds 31 x 31 whole periods of the 32 x 32 texture plus
     * strips 8 texels wide, so its mean differs from the texture's by at
     * most (1 - (992/1000)^2) * max |T - mean| < 0.016 * 0.5 (as in the
     * direct suite); interp's own error adds ~1e-3 at tol 1e-3. Bound:
     * 0.009. */
    float px[32 * 32];
    wt_texture *t;
    wt_texture_view tv;
    wt_mapping m;
    wt_prefilter f;
    wt_warp_params p;
    wt_warp_stats st;
    float *out;
    int i;
    tu_fill_f(px, 32 * 32, 41);
    t = tex_new(px, 32, 32, 1, WT_WRAP_PERIODIC);
    wt_texture_get_view(t, &tv);
    map_affine(&m, 1e-3, 1e-3, 0, 0, 0, 0, 0, 0);
    wt_prefilter_defaults(&f, WT_FILTER_BOX);
    params_method(&p, WT_METHOD_INTERP, 1e-3);
    p.horizon_periods = 2000;
    out = warp_run(t, &m, &f, 4, 4, &p, &st);
    note("x1000: level max %.0f, %.0f samples/pixel, pyramid %d levels %zu bytes, out[0] %.6f "
         "mean %.6f", st.level_max, st.samples_mean, st.pyramid_levels, st.pyramid_bytes,
         out[0], tv.mean[0]);
    ck_assert_double_ge(st.level_max, 5);
    ck_assert_int_ge(st.pyramid_levels, (int)st.level_max);
    for (i = 0; i < 16; i++) {
        ck_assert(isfinite(out[i]));
        ck_assert_double_eq_tol(out[i], tv.mean[0], 0.009);
    }
    free(out);
    wt_texture_free(t);
}
END_TEST

START_TEST(anisotropy_1000)
{
    /* A very steep affine plane: 8 texels per pixel across, 8000 along
     * (anisotropy 1000, ~1e6 texels per footprint; horizon_periods 1000 so
     * that it is summed rather than averaged). Finite, and against direct
     * the default tol's goal, 60 dB. */
    float px[32 * 32];
    wt_texture *t;
    wt_mapping m;
    wt_prefilter f;
    wt_warp_params p;
    wt_warp_stats st;
    float *ref, *out;
    double db;
    img_photo(px, 32, 32, 1, 21);
    t = tex_new(px, 32, 32, 1, WT_WRAP_PERIODIC);
    map_affine(&m, 1.0 / 8, 1.0 / 8000, 0, 0, 16, 16, 2, 2);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    params_method(&p, WT_METHOD_DIRECT, 1e-3);
    p.horizon_periods = 1000;
    ref = warp_run(t, &m, &f, 4, 4, &p, &st);
    note("anisotropy 1000: direct %.0f texels/pixel", st.texels_mean);
    p.method = WT_METHOD_INTERP;
    out = warp_run(t, &m, &f, 4, 4, &p, &st);
    db = psnr_of(ref, out, 16, 1.0);
    note("anisotropy 1000: interp %.1f dB vs direct, %.0f samples/pixel, level %.0f", db,
         st.samples_mean, st.level_max);
    ck_assert(all_finite(out, 16));
    ck_assert_double_ge(st.texels_mean, 0);
    if (!(db >= 60))
        ck_abort_msg("anisotropy 1000: %.2f dB from direct (goal 60)", db);
    free(ref);
    free(out);
    wt_texture_free(t);
}
END_TEST

/* ==== 5b. Integer shears (lib/methods/interp_shear.c) =========================== */

START_TEST(shear_index_and_planes)
{
    /* The index round-trips, and a sheared period is the re-indexing
     * T_s(m) = T(m_u + s m_v, m_v) (T_t(m) = T(m_u, m_v + t m_u)) over the
     * period the shear closes on: 6 x 4 with s = 1 repeats after 3 periods
     * along v (s ph mod pw = 4, gcd(6, 4) = 2), with t = -3 after 2 along u. */
    static const int cases[][4] = { { 0, 1, 6, 12 }, { 1, -3, 12, 4 }, { 0, -6, 6, 4 } };
    float px[2 * 6 * 4];
    int idx, tr, sh, k, c;
    for (idx = 1; idx < WT_SHEAR_COUNT; idx++) {
        wt_shear_of_index(idx, &tr, &sh);
        ck_assert(sh != 0 && abs(sh) <= WT_SHEAR_MAX);
        ck_assert_int_eq(wt_shear_index(tr, sh), idx);
    }
    for (k = 0; k < 2 * 6 * 4; k++)
        px[k] = (float)k;
    for (k = 0; k < 3; k++) {
        float *out;
        size_t w, h, x, y;
        idx = wt_shear_index(cases[k][0], cases[k][1]);
        ck_assert_int_eq(wt_shear_planes(idx, px, 6, 4, 2, &out, &w, &h), WT_OK);
        ck_assert_uint_eq(w, (size_t)cases[k][2]);
        ck_assert_uint_eq(h, (size_t)cases[k][3]);
        for (c = 0; c < 2; c++)
            for (y = 0; y < h; y++)
                for (x = 0; x < w; x++) {
                    long su = (long)x, sv = (long)y;
                    if (cases[k][0])
                        sv += cases[k][1] * (long)x;
                    else
                        su += cases[k][1] * (long)y;
                    su = ((su % 6) + 6) % 6;
                    sv = ((sv % 4) + 4) % 4;
                    ck_assert_float_eq(out[(size_t)c * w * h + y * w + x],
                                       px[(size_t)c * 24 + (size_t)sv * 6 + (size_t)su]);
                }
        free(out);
    }
}
END_TEST

START_TEST(sheared_footprints_against_direct)
{
    /* Footprints 4 x 120 texels along a diagonal of the texture (45 degrees:
     * s = 1; 26.6: t = 2; 33: between them), on a square, a non-square (48
     * x 32: shear periods of 3) and a mirrored texture: the pixels sample
     * in sheared textures (the stats say so), at the default tol's goal of
     * 60 dB against direct and at 90 dB at tol 1e-6, with fewer samples
     * than the plain lattices (interp_shear = 0, which must meet the same
     * goal). A constant comes back within 1e-6 (float output). */
    static const struct {
        size_t w, h;
        wt_wrap wrap;
        double phi;
    } cases[] = { { 32, 32, WT_WRAP_PERIODIC, 0.785398163397448 },
                  { 48, 32, WT_WRAP_PERIODIC, 0.463647609000806 },
                  { 24, 16, WT_WRAP_MIRROR, 0.58 } };
    const size_t out = 8, n = out * out * 3;
    float *px = malloc(48 * 32 * 3 * sizeof *px);
    size_t i, k;
    ck_assert_ptr_nonnull(px);
    for (k = 0; k < sizeof cases / sizeof *cases; k++) {
        wt_texture *t, *tc;
        wt_mapping m;
        wt_prefilter f;
        wt_warp_params p;
        wt_warp_stats st, st0;
        float *ref, *sheared, *plain, *fine, *cst;
        double db, db0, dbf;
        img_photo(px, cases[k].w, cases[k].h, 3, 40 + k);
        t = tex_new(px, cases[k].w, cases[k].h, 3, cases[k].wrap);
        map_affine(&m, 1.0 / 4, 1.0 / 120, 0.3, cases[k].phi, 7, 5, 4, 4);
        wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
        params_method(&p, WT_METHOD_DIRECT, 1e-3);
        p.horizon_periods = 1e6;   /* summed, not averaged */
        ref = warp_run(t, &m, &f, out, out, &p, &st);
        p.method = WT_METHOD_INTERP;
        sheared = warp_run(t, &m, &f, out, out, &p, &st);
        p.interp_shear = 0;
        plain = warp_run(t, &m, &f, out, out, &p, &st0);
        p.interp_shear = WT_SHEAR_MAX;
        wt_warp_params_set_tol(&p, 1e-6);
        fine = warp_run(t, &m, &f, out, out, &p, NULL);
        db = psnr_of(ref, sheared, n, 1.0);
        db0 = psnr_of(ref, plain, n, 1.0);
        dbf = psnr_of(ref, fine, n, 1.0);
        note("shears %zu x %zu wrap %d: %zu of %zu pixels sheared (%d shears), %.0f samples/px "
             "(plain %.0f); %.1f dB (plain %.1f), tol 1e-6 %.1f dB", cases[k].w, cases[k].h,
             (int)cases[k].wrap, st.sheared_pixels, st.pixels, st.shears, st.samples_mean,
             st0.samples_mean, db, db0, dbf);
        ck_assert_msg(st.sheared_pixels == out * out, "%zu pixels sheared", st.sheared_pixels);
        ck_assert_int_ge(st.shears, 1);
        ck_assert_uint_eq(st0.sheared_pixels, 0);
        /* An exact direction (atan 1, atan 1/2) saves most of the samples;
         * 33 degrees lies between two, where a shear is chosen when it
         * saves about half (lib/methods/interp_shear.c), and the lattice's powers
         * of two make that 0.50 here. */
        ck_assert_msg(st.samples_mean <= (k < 2 ? 0.25 : 0.55) * st0.samples_mean,
                      "case %zu: sheared %.2f samples per pixel, plain %.2f", k, st.samples_mean,
                      st0.samples_mean);
        ck_assert_msg(db >= 60 && db0 >= 60, "%.2f dB sheared, %.2f plain (goal 60)", db, db0);
        ck_assert_msg(dbf >= 90, "%.2f dB at tol 1e-6 (goal 90)", dbf);
        /* a constant */
        for (i = 0; i < cases[k].w * cases[k].h * 3; i++)
            px[i] = CONST3[i % 3];
        tc = tex_new(px, cases[k].w, cases[k].h, 3, cases[k].wrap);
        wt_warp_params_set_tol(&p, 1e-3);
        cst = warp_run(tc, &m, &f, out, out, &p, &st);
        ck_assert_uint_eq(st.sheared_pixels, out * out);
        for (i = 0; i < n; i++)
            ck_assert_msg(fabs(cst[i] - CONST3[i % 3]) <= 1e-6, "constant: %.9g, not %.9g",
                          cst[i], CONST3[i % 3]);
        free(ref);
        free(sheared);
        free(plain);
        free(fine);
        free(cst);
        wt_texture_free(t);
        wt_texture_free(tc);
    }
    free(px);
}
END_TEST

/* ==== 6. Wraps ========================================================== */

START_TEST(wraps_against_direct)
{
    /* A 45 x 31 two-channel photograph (odd sides: no level's lattice
     * divides them) rotated by 0.3 rad and minified 6x into the middle of a
     * 24 x 24 view, so the view leaves the texture on all four sides, plus
     * a 12x minified view of ~3 x 4 texture areas. Every wrap (border: a
     * colour outside the texture's range, (0.95, 0.05)) at the default tol
     * against direct: the goal, 60 dB; at tol 1e-6: 90 dB. Minified 6x and
     * 12x so that the default tol samples a level >= 1 (asserted: else the
     * comparison is the texel sum against itself). */
    fail_log fl = { { 0 }, 0, 0 };
    enum { TW = 45, TH = 31 };
    float px[TW * TH * 2];
    int wrap, view, ti;
    img_photo(px, TW, TH, 2, 12);
    for (wrap = 0; wrap < 4; wrap++) {
        wt_texture *t = tex_new(px, TW, TH, 2, (wt_wrap)wrap);
        for (view = 0; view < 2; view++) {
            wt_mapping m;
            wt_prefilter f;
            wt_warp_params p;
            wt_warp_stats st;
            float *ref, *out;
            if (view == 0)
                map_affine(&m, 1.0 / 6, 1.0 / 6, 0.3, 0, 22.5, 15.5, 12, 12);
            else
                map_affine(&m, 1.0 / 12, 1.0 / 12, -0.2, 0, 22.5, 15.5, 12, 12);
            wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
            params_method(&p, WT_METHOD_DIRECT, 1e-3);
            p.border[0] = 0.95f;
            p.border[1] = 0.05f;
            ref = warp_run(t, &m, &f, 24, 24, &p, NULL);
            for (ti = 0; ti < 2; ti++) {
                const double tol = ti ? 1e-6 : 1e-3, goal = ti ? 90 : 60;
                double db;
                params_method(&p, WT_METHOD_INTERP, tol);
                p.border[0] = 0.95f;
                p.border[1] = 0.05f;
                out = warp_run(t, &m, &f, 24, 24, &p, &st);
                db = psnr_of(ref, out, 24 * 24 * 2, 1.0);
                note("45 x 31 wrap %d view %d tol %g: %.1f dB vs direct (level max %.0f)", wrap,
                     view, tol, db, st.level_max);
                if (!(db >= goal))
                    fail_add(&fl, "wrap %d view %d tol %g: %.2f dB from direct (goal %g)", wrap,
                             view, tol, db, goal);
                if (ti == 0 && !(st.level_max >= 1))
                    fail_add(&fl, "wrap %d view %d: level max %g", wrap, view, st.level_max);
                free(out);
            }
            free(ref);
        }
        wt_texture_free(t);
    }
    fail_check(&fl);
}
END_TEST

START_TEST(border_colour_per_warp)
{
    /* Two warps of one border texture with different colours, then the
     * first colour again: each equals direct with its own colour (the
     * pyramid follows the colour) to the default goal, 60 dB. */
    float px[21 * 17];
    wt_texture *t;
    wt_mapping m;
    wt_prefilter f;
    int pass;
    img_photo(px, 21, 17, 1, 77);
    t = tex_new(px, 21, 17, 1, WT_WRAP_BORDER);
    /* 6x minified (level >= 1 at the default tol), the texture in the middle */
    map_affine(&m, 1.0 / 6, 1.0 / 6, 0.2, 0, 10.5, 8.5, 8, 8);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    for (pass = 0; pass < 3; pass++) {
        const float colour = pass == 1 ? 5.0f : -1.0f;
        wt_warp_params p;
        wt_warp_stats st;
        float *ref, *out;
        double db;
        params_method(&p, WT_METHOD_DIRECT, 1e-3);
        p.border[0] = colour;
        ref = warp_run(t, &m, &f, 16, 16, &p, NULL);
        p.method = WT_METHOD_INTERP;
        out = warp_run(t, &m, &f, 16, 16, &p, &st);
        ck_assert_double_ge(st.level_max, 1);
        db = psnr_of(ref, out, 256, 6.0);
        note("border colour %g: %.1f dB (peak 6)", colour, db);
        if (!(db >= 60))
            ck_abort_msg("border colour %g (pass %d): %.2f dB from direct", colour, pass, db);
        free(ref);
        free(out);
    }
    wt_texture_free(t);
}
END_TEST

/* ==== 7. Compression ==================================================== */

START_TEST(compressed_texture)
{
    /* After compression the texel model's texture is the reconstruction:
     * interp on the compressed texture equals direct on a texture made of
     * wt_texture_reconstruct's pixels (the goal, 60 dB). A later
     * recompression at another budget moves the pyramid with it: the new
     * result follows the new reconstruction (60 dB) and is further from the
     * previous budget's result than from its own by >= 15 dB (the two
     * budgets' warps differ by ~1e-2, i.e. ~40 dB). */
    enum { TW = 64, TH = 64 };
    static const double fractions[2] = { 0.1, 0.3 };
    float px[TW * TH], rec[TW * TH];
    float *prev_ref = NULL;
    wt_texture *t;
    wt_mapping m;
    wt_prefilter f;
    int pass;
    img_photo(px, TW, TH, 1, 9);
    t = tex_new(px, TW, TH, 1, WT_WRAP_PERIODIC);
    /* 6x minified (level >= 1 at the default tol: the pyramid is used) */
    map_affine(&m, 1.0 / 6, 1.0 / 6, 0.5, 0, 32, 32, 12, 12);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    {
        /* first an uncompressed warp, so that a pyramid exists to be replaced */
        wt_warp_params p;
        params_method(&p, WT_METHOD_INTERP, 1e-3);
        free(warp_run(t, &m, &f, 24, 24, &p, NULL));
    }
    for (pass = 0; pass < 2; pass++) {
        wt_compress_params cp;
        wt_compress_report rep;
        wt_texture *r;
        wt_warp_params p;
        wt_warp_stats st;
        float *ref, *out;
        double db, dbrec, dbprev = 0;
        wt_compress_params_defaults(&cp);
        cp.mode = WT_KEEP_FRACTION;
        cp.keep_fraction = fractions[pass];
        ck_assert_int_eq(wt_texture_compress(NULL, t, &cp, &rep), WT_OK);
        ck_assert_int_eq(wt_texture_reconstruct(t, rec), WT_OK);
        dbrec = psnr_of(px, rec, TW * TH, 1.0);
        r = tex_new(rec, TW, TH, 1, WT_WRAP_PERIODIC);
        params_method(&p, WT_METHOD_DIRECT, 1e-3);
        ref = warp_run(r, &m, &f, 24, 24, &p, NULL);
        params_method(&p, WT_METHOD_INTERP, 1e-3);
        out = warp_run(t, &m, &f, 24, 24, &p, &st);
        ck_assert_double_ge(st.level_max, 1);
        db = psnr_of(ref, out, 24 * 24, 1.0);
        if (prev_ref)
            dbprev = psnr_of(prev_ref, out, 24 * 24, 1.0);
        note("compressed (keep %g, reconstruction %.1f dB): interp %.1f dB vs direct on the "
             "reconstruction (%.1f dB vs the previous budget's)", fractions[pass], dbrec, db,
             dbprev);
        if (!(db >= 60))
            ck_abort_msg("keep %g: interp on the compressed texture is %.2f dB from direct on "
                         "its reconstruction", fractions[pass], db);
        if (prev_ref && !(dbprev <= db - 15))
            ck_abort_msg("keep %g: %.2f dB from the previous budget's result, %.2f dB from its "
                         "own: the pyramid did not follow", fractions[pass], dbprev, db);
        free(prev_ref);
        prev_ref = ref;
        free(out);
        wt_texture_free(r);
    }
    free(prev_ref);
    wt_texture_free(t);
}
END_TEST

/* ==== 8. Lazy decomposition ============================================= */

static int same_crs(const wt_crs *a, const wt_crs *b)
{
    if (!a || !b || a->rows != b->rows || a->cols != b->cols || a->nnz != b->nnz ||
        a->channels != b->channels)
        return 0;
    return memcmp(a->col_ind, b->col_ind, (size_t)a->nnz * sizeof *a->col_ind) == 0 &&
           memcmp(a->vals, b->vals, (size_t)a->nnz * (size_t)a->channels * sizeof *a->vals) == 0;
}

START_TEST(lazy_decomposition)
{
    /* The observable: the view's V0 coefficients exist only once the
     * texture is decomposed (lib/texture/texture.h). A fresh CPU texture is not
     * decomposed; an interp warp (texel model), and a direct warp, leave it
     * so; what needs the decomposition afterwards (bands, info, the wavelet
     * method) works and equals what an eagerly decomposed twin gives, and
     * interp gives the same output bit for bit on both. The D6 model needs
     * V0 and decomposes. */
    enum { TW = 40, TH = 24 };
    float px[TW * TH * 2];
    wt_texture *lazy, *eager;
    wt_texture_view v;
    wt_texture_info il, ie;
    wt_mapping m;
    wt_prefilter f;
    wt_warp_params p;
    float *a, *b;
    int j, band;
    img_photo(px, TW, TH, 2, 19);
    lazy = tex_new(px, TW, TH, 2, WT_WRAP_MIRROR);
    eager = tex_new(px, TW, TH, 2, WT_WRAP_MIRROR);
    wt_texture_get_view(lazy, &v);
    ck_assert_ptr_null(v.v0);
    ck_assert_ptr_nonnull(wt_texture_band(eager, 1, WT_SUBBAND_H));
    wt_texture_get_view(eager, &v);
    ck_assert_ptr_nonnull(v.v0);

    map_affine(&m, 0.3, 0.3, 0.4, 0, 20, 12, 8, 8);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    params_method(&p, WT_METHOD_INTERP, 1e-3);
    a = warp_run(lazy, &m, &f, 16, 16, &p, NULL);
    wt_texture_get_view(lazy, &v);
    ck_assert_msg(v.v0 == NULL, "an interp warp decomposed the texture");
    p.method = WT_METHOD_DIRECT;
    free(warp_run(lazy, &m, &f, 16, 16, &p, NULL));
    wt_texture_get_view(lazy, &v);
    ck_assert_msg(v.v0 == NULL, "a direct warp decomposed the texture");
    p.method = WT_METHOD_INTERP;
    b = warp_run(eager, &m, &f, 16, 16, &p, NULL);
    ck_assert_int_eq(memcmp(a, b, 16 * 16 * 2 * sizeof *a), 0);
    free(a);
    free(b);

    /* now the decomposition on demand, equal to the eager one */
    ck_assert_int_eq(wt_texture_get_info(lazy, &il), WT_OK);
    ck_assert_int_eq(wt_texture_get_info(eager, &ie), WT_OK);
    ck_assert_int_eq(il.levels, ie.levels);
    ck_assert_uint_eq(il.kept, ie.kept);
    ck_assert_uint_eq(il.bytes, ie.bytes);
    for (j = 0; j <= il.levels; j++)
        for (band = 0; band < 4; band++) {
            const wt_crs *x = wt_texture_band(lazy, j, (wt_subband)band);
            const wt_crs *y = wt_texture_band(eager, j, (wt_subband)band);
            ck_assert_int_eq(x == NULL, y == NULL);
            if (x)
                ck_assert_msg(same_crs(x, y), "band %d of level %d differs", band, j);
        }
    p.method = WT_METHOD_WAVELET;
    a = warp_run(lazy, &m, &f, 16, 16, &p, NULL);
    b = warp_run(eager, &m, &f, 16, 16, &p, NULL);
    ck_assert_int_eq(memcmp(a, b, 16 * 16 * 2 * sizeof *a), 0);
    free(a);
    free(b);
    wt_texture_free(lazy);

    /* the D6 model decomposes a fresh texture (it needs V0) */
    lazy = tex_new(px, TW, TH, 2, WT_WRAP_PERIODIC);
    params_method(&p, WT_METHOD_INTERP, 1e-3);
    p.model = WT_MODEL_D6;
    free(warp_run(lazy, &m, &f, 16, 16, &p, NULL));
    wt_texture_get_view(lazy, &v);
    ck_assert_ptr_nonnull(v.v0);
    wt_texture_free(lazy);
    wt_texture_free(eager);
}
END_TEST

/* ==== 9. The error estimate ============================================= */

START_TEST(error_estimate)
{
    /* The estimate is what the tolerance dropped, in weight, times half the
     * texture's range, over the pixel's weight. On the checker perspective
     * with the box filter at tol 1e-2: finite and >= 0, error_map holds the
     * value of the internal per-pixel path (wt_warp_pixel) at the right
     * pixel, its mean is stats.error_mean and its max stats.error_max
     * (float rounding of the map, sums of 2116 floats: 1e-6 relative), and
     * how well it bounds |interp - direct| is measured (see
     * estimate_bounds_the_error). Other methods write 0. */
    wt_mapping m;
    size_t ow, oh, n, i;
    wt_texture *t = scene_make(SC_CHECKER, WT_WRAP_PERIODIC, &m, &ow, &oh);
    wt_prefilter f;
    wt_warp_params p;
    wt_warp_stats st;
    float *out, *emap;
    double sum = 0, mx = 0;
    wt_scene sc;
    wt_interp_work *iw;
    n = ow * oh;
    emap = malloc(n * sizeof *emap);
    for (i = 0; i < n; i++)
        emap[i] = -1;
    wt_prefilter_defaults(&f, WT_FILTER_BOX);
    params_method(&p, WT_METHOD_INTERP, 1e-2);
    p.error_map = emap;
    out = warp_run(t, &m, &f, ow, oh, &p, &st);
    ck_assert(isfinite(st.error_max) && st.error_max >= 0);
    ck_assert(isfinite(st.error_mean) && st.error_mean >= 0 && st.error_mean <= st.error_max);
    ck_assert_double_gt(st.error_max, 0);
    ck_assert_int_eq(wt_scene_init(NULL, t, &m, &f, ow, oh, &p, &sc), WT_OK);
    iw = wt_interp_work_create();
    ck_assert_ptr_nonnull(iw);
    for (i = 0; i < n; i++) {
        wt_pixel_part part;
        wt_pixel_stats ps;
        wt_footprint fp;
        ck_assert_int_eq(wt_warp_pixel(&sc, iw, 1, i % ow, i / ow, &part, &ps, &fp), WT_OK);
        if (!(emap[i] == (float)ps.error))
            ck_abort_msg("error_map[%zu] = %g, the pixel's estimate %g", i, emap[i], ps.error);
        ck_assert(emap[i] >= 0);
        sum += emap[i];
        mx = fmax(mx, emap[i]);
    }
    wt_interp_work_free(iw);
    wt_scene_release(&sc);
    ck_assert_double_eq_tol(sum / (double)n, st.error_mean, 1e-6 * st.error_max);
    ck_assert_double_eq_tol(mx, st.error_max, 1e-6 * st.error_max);
    free(out);

    /* other methods write zeros */
    for (i = 0; i < n; i++)
        emap[i] = -1;
    params_method(&p, WT_METHOD_DIRECT, 1e-2);
    p.error_map = emap;
    free(warp_run(t, &m, &f, ow, oh, &p, &st));
    for (i = 0; i < n; i++)
        ck_assert(emap[i] == 0);
    ck_assert_double_eq(st.error_max, 0);
    free(emap);
    wt_texture_free(t);
}
END_TEST

START_TEST(estimate_bounds_the_error)
{
    /* How well the per-pixel estimate bounds |interp - direct| at tol 1e-2,
     * on the checker perspective and the x16 photo, for the discontinuous
     * filters whose error is the details dropped at their edges (box,
     * disc). Measured: the worst ratio actual / estimate over all pixels is
     * 3.35 (box) and 3.6 (disc) on the checker, 0.16 and 0.2 on the x16
     * photo (there the estimate is ~50x pessimistic on average); where the
     * estimate is 0 the error is below 1e-6. Asserted: every pixel within
     * 10x its estimate + 1e-6 (3x margin over the worst ratio), and some
     * estimate > 0. The gaussian is measured and printed only: its error
     * is the level-C interpolation error, which the estimate (dropped
     * details) does not count (estimate 0, actual up to 1.2e-2 on the
     * checker at tol 1e-2). */
    static const int scenes[2] = { SC_CHECKER, SC_PHOTO16 };
    static const wt_filter_kind kinds[3] = { WT_FILTER_BOX, WT_FILTER_DISC, WT_FILTER_GAUSSIAN };
    fail_log fl = { { 0 }, 0, 0 };
    int si, ki;
    for (si = 0; si < 2; si++)
        for (ki = 0; ki < 3; ki++) {
            wt_mapping m;
            size_t ow, oh, n, i, under = 0, est_zero_bad = 0;
            wt_texture *t = scene_make(scenes[si], WT_WRAP_PERIODIC, &m, &ow, &oh);
            wt_prefilter f;
            wt_warp_params p;
            wt_warp_stats st;
            float *ref, *out, *emap;
            double worst_ratio = 0, act_max = 0, act_zero_max = 0, est_sum = 0, act_sum = 0;
            n = ow * oh;
            emap = malloc(n * sizeof *emap);
            wt_prefilter_defaults(&f, kinds[ki]);
            params_method(&p, WT_METHOD_DIRECT, 1e-2);
            ref = warp_run(t, &m, &f, ow, oh, &p, NULL);
            params_method(&p, WT_METHOD_INTERP, 1e-2);
            p.error_map = emap;
            out = warp_run(t, &m, &f, ow, oh, &p, &st);
            for (i = 0; i < n; i++) {
                double act = fabs((double)out[i] - ref[i]);
                act_max = fmax(act_max, act);
                est_sum += emap[i];
                act_sum += act;
                if (emap[i] > 0)
                    worst_ratio = fmax(worst_ratio, act / emap[i]);
                else
                    act_zero_max = fmax(act_zero_max, act);
                if (act <= 10 * emap[i] + 1e-6)
                    under++;
                else if (emap[i] == 0)
                    est_zero_bad++;
            }
            note("estimate, %s, %s, tol 1e-2: estimate max %.3g mean %.3g; actual max %.3g "
                 "mean %.3g; %zu of %zu pixels within 10x + 1e-6; worst actual/estimate %.3g; "
                 "actual where the estimate is 0: max %.3g (%zu pixels beyond 1e-6)",
                 SCENE_NAMES[scenes[si]], wt_prefilter_name(kinds[ki]), st.error_max,
                 est_sum / n, act_max, act_sum / n, under, n, worst_ratio, act_zero_max,
                 est_zero_bad);
            if (kinds[ki] != WT_FILTER_GAUSSIAN && under != n)
                fail_add(&fl, "%s, %s: %zu of %zu pixels exceed 10x their estimate + 1e-6 "
                         "(worst ratio %.3g, up to %.3g where the estimate is 0)",
                         SCENE_NAMES[scenes[si]], wt_prefilter_name(kinds[ki]), n - under, n,
                         worst_ratio, act_zero_max);
            if (kinds[ki] != WT_FILTER_GAUSSIAN && !(st.error_max > 0))
                fail_add(&fl, "%s, %s: no estimate at all", SCENE_NAMES[scenes[si]],
                         wt_prefilter_name(kinds[ki]));
            free(ref);
            free(out);
            free(emap);
            wt_texture_free(t);
        }
    fail_check(&fl);
}
END_TEST

/* ==== 10. Bad input ===================================================== */

START_TEST(bad_input_is_refused)
{
    wt_context *ctx = NULL;
    float px[8 * 8], out[4 * 4];
    wt_texture *t, *tc, *tb;
    wt_mapping m;
    wt_prefilter f;
    wt_warp_params p, q;
    tu_fill_f(px, 64, 3);
    t = tex_new(px, 8, 8, 1, WT_WRAP_PERIODIC);
    tc = tex_new(px, 8, 8, 1, WT_WRAP_CLAMP);
    tb = tex_new(px, 8, 8, 1, WT_WRAP_BORDER);
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    map_affine(&m, 0.5, 0.5, 0, 0, 0, 0, 0, 0);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    params_method(&p, WT_METHOD_INTERP, 1e-3);
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 4, &p, out, NULL), WT_OK);

#define REFUSED(tex, field_set, name)                                                          \
    do {                                                                                       \
        q = p;                                                                                 \
        field_set;                                                                             \
        ck_assert_int_eq(wt_warp(ctx, tex, &m, &f, 4, 4, &q, out, NULL),                       \
                         WT_ERR_INVALID_ARGUMENT);                                             \
        if (!strstr(wt_context_errmsg(ctx), name))                                             \
            ck_abort_msg("%s: message \"%s\" does not name %s", #field_set,                    \
                         wt_context_errmsg(ctx), name);                                        \
    } while (0)

    REFUSED(t, q.interp_alpha = 0, "interp_alpha");
    REFUSED(t, q.interp_alpha = -1, "interp_alpha");
    REFUSED(t, q.interp_alpha = NAN, "interp_alpha");
    REFUSED(t, q.interp_alpha = INFINITY, "interp_alpha");
    REFUSED(t, q.detail_tol = -1e-9, "detail_tol");
    REFUSED(t, q.detail_tol = NAN, "detail_tol");
    REFUSED(t, q.detail_tol = INFINITY, "detail_tol");
    REFUSED(t, q.model = (wt_texel_model)2, "model");
    REFUSED(t, q.model = (wt_texel_model)-1, "model");
    REFUSED(t, q.max_depth = -1, "max_depth");
    REFUSED(t, q.max_depth = 17, "max_depth");
    REFUSED(t, q.aniso_levels = -1, "aniso_levels");
    REFUSED(t, q.aniso_levels = 17, "aniso_levels");
    REFUSED(t, q.interp_shear = -1, "interp_shear");
    REFUSED(t, q.interp_shear = 17, "interp_shear");
    REFUSED(t, (q.method = WT_METHOD_WAVELET, q.max_depth = 0), "max_depth");
    REFUSED(tc, q.model = WT_MODEL_D6, "clamp");
    REFUSED(tb, q.model = WT_MODEL_D6, "border");
    REFUSED(t, q.tol = 0, "tol");
    REFUSED(t, q.method = (wt_method)7, "method");
#undef REFUSED

    /* valid edge values: detail_tol 0 (keep every detail computed),
     * max_depth and aniso_levels 0 and 16 */
    q = p;
    q.detail_tol = 0;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 4, &q, out, NULL), WT_OK);
    q = p;
    q.aniso_levels = 0;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 4, &q, out, NULL), WT_OK);
    q.aniso_levels = 16;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 4, &q, out, NULL), WT_OK);
    q = p;
    q.max_depth = 0;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 4, &q, out, NULL), WT_OK);
    q.max_depth = 16;
    ck_assert_int_eq(wt_warp(ctx, t, &m, &f, 4, 4, &q, out, NULL), WT_OK);
    /* the model is an interp setting only: direct with D6 model on clamp is fine */
    q = p;
    q.method = WT_METHOD_DIRECT;
    q.model = WT_MODEL_D6;
    ck_assert_int_eq(wt_warp(ctx, tc, &m, &f, 4, 4, &q, out, NULL), WT_OK);
    wt_texture_free(t);
    wt_texture_free(tc);
    wt_texture_free(tb);
    wt_context_free(ctx);
}
END_TEST

/* ==== 11. Threads and tiles ============================================= */

START_TEST(threads_and_tiles_do_not_change_the_output)
{
    /* Output and error map bit for bit the same for 1, 2, 3 worker threads
     * and tiles of 0 (default), 1 and 7 pixels: the checker perspective with
     * the box filter (details kept) and a two-channel horizon view with the
     * D6 model. */
    int sc, ti, ki;
    for (sc = 0; sc < 2; sc++) {
        wt_mapping m;
        size_t ow, oh, n;
        wt_texture *t;
        wt_prefilter f;
        float *first = NULL, *emap0 = NULL;
        int ch;
        if (sc == 0) {
            t = scene_make(SC_CHECKER, WT_WRAP_PERIODIC, &m, &ow, &oh);
            wt_prefilter_defaults(&f, WT_FILTER_BOX);
        } else {
            float px[24 * 24 * 2];
            img_photo(px, 24, 24, 2, 2);
            t = tex_new(px, 24, 24, 2, WT_WRAP_MIRROR);
            map_horizon(&m, 1, 12, 10, 3, 2);
            ow = 20;
            oh = 16;
            wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
        }
        ch = tex_channels(t);
        n = ow * oh;
        for (ti = 1; ti <= 3; ti++)
            for (ki = 0; ki < 3; ki++) {
                static const size_t tiles[3] = { 0, 1, 7 };
                wt_warp_params p;
                wt_warp_stats st;
                float *out, *emap = malloc(n * sizeof *emap);
                params_method(&p, WT_METHOD_INTERP, 1e-3);
                if (sc == 1)
                    p.model = WT_MODEL_D6;
                p.threads = ti;
                p.tile_pixels = tiles[ki];
                p.error_map = emap;
                out = warp_run(t, &m, &f, ow, oh, &p, &st);
                ck_assert_int_eq(st.threads, ti);
                if (!first) {
                    first = out;
                    emap0 = emap;
                    continue;
                }
                if (memcmp(first, out, n * (size_t)ch * sizeof *out) != 0 ||
                    memcmp(emap0, emap, n * sizeof *emap) != 0)
                    ck_abort_msg("scene %d: threads %d tiles %zu differ from threads 1 tiles 0",
                                 sc, ti, tiles[ki]);
                free(out);
                free(emap);
            }
        free(first);
        free(emap0);
        wt_texture_free(t);
    }
}
END_TEST

/* ==== 12. Concurrent warps on one texture =============================== */

typedef struct race_arg {
    const wt_texture *t;
    float colour;         /* border texture: the border colour of this thread */
    int extend;           /* periodic texture: 1 = ever coarser warps, 0 = one view */
    int stats;            /* ask for wt_warp_stats (it reads the pyramid's size) */
    int decompose;        /* first build the D6 decomposition (wt_texture_get_info) */
    int bad;
} race_arg;

static void *race_worker(void *arg)
{
    race_arg *ra = arg;
    float *out = malloc(48 * 48 * sizeof *out), *first = malloc(48 * 48 * sizeof *first);
    int it;
    if (!out || !first) {
        ra->bad = 2;
        free(out);
        free(first);
        return NULL;
    }
    if (ra->decompose) {
        wt_texture_info info;
        if (wt_texture_get_info(ra->t, &info) != WT_OK)
            ra->bad = 2;
    }
    for (it = 0; it < 24 && !ra->bad; it++) {
        wt_mapping m;
        wt_prefilter f;
        wt_warp_params p;
        wt_warp_stats st;
        const double s = ra->extend ? ldexp(1.0, -(it % 12) - 1) : 1.0 / 6;
        double h[9] = { 0, 0, 0, 0, 0, 0, 0, 0, 1 };
        h[0] = h[4] = s;
        if (wt_mapping_homography(NULL, h, &m) != WT_OK) {
            ra->bad = 2;
            break;
        }
        wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
        wt_warp_params_defaults(&p);
        p.threads = 1;
        p.horizon_periods = 1e6;
        p.border[0] = ra->colour;
        if (wt_warp(NULL, ra->t, &m, &f, 48, 48, &p, out, ra->stats ? &st : NULL) != WT_OK) {
            ra->bad = 2;
            break;
        }
        if (ra->colour != 0) {
            /* the bottom-right pixel sees only the border (48 px = 288 texels
             * from the origin, the texture is 64): the colour, to rounding */
            if (!(fabs(out[48 * 48 - 1] - ra->colour) <= 1e-5 * fabs(ra->colour)))
                ra->bad = 1;
        } else if (!ra->extend) {
            /* the same view every time: the same output bit for bit */
            if (it == 0)
                memcpy(first, out, 48 * 48 * sizeof *out);
            else if (memcmp(first, out, 48 * 48 * sizeof *out) != 0)
                ra->bad = 1;
        }
    }
    free(out);
    free(first);
    return NULL;
}

START_TEST(concurrent_warps_on_one_texture)
{
    /* Warps on one texture may run at once (lib/texture/texture.c). Two cases, two
     * threads each, 24 warps per thread: a border texture warped with two
     * border colours (each warp's far corner must be its own colour), and
     * a periodic texture warped by one thread with one view (bit-identical
     * every time) while the other asks for ever coarser levels (the
     * pyramid is extended under it; the first asks for the stats, which
     * read the pyramid's size, and the second first builds the texture's D6
     * decomposition, whose pointer every warp reads). Run in a child process, so that a
     * crash (a use-after-free) fails this test rather than the runner; the
     * sanitizers' reports appear on stderr. */
    pid_t pid;
    int status = 0;
    fflush(stdout);
    fflush(stderr);
    pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        float px[64 * 64];
        int pass, code = 0;
        tu_fill_f(px, 64 * 64, 71);
        for (pass = 0; pass < 2 && code == 0; pass++) {
            wt_texture_params tp;
            wt_texture *t = NULL;
            race_arg ra[2];
            pthread_t th[2];
            int k;
            wt_texture_params_defaults(&tp);
            tp.wrap = pass == 0 ? WT_WRAP_BORDER : WT_WRAP_PERIODIC;
            if (wt_texture_create(NULL, px, 64, 64, 1, &tp, &t) != WT_OK)
                _exit(2);
            for (k = 0; k < 2; k++) {
                ra[k].t = t;
                ra[k].colour = pass == 0 ? (k ? -5.0f : 5.0f) : 0.0f;
                ra[k].extend = pass == 1 && k == 1;
                ra[k].stats = pass == 1 && k == 0;
                ra[k].decompose = pass == 1 && k == 1;
                ra[k].bad = 0;
            }
            for (k = 0; k < 2; k++)
                if (pthread_create(&th[k], NULL, race_worker, &ra[k]) != 0)
                    _exit(2);
            for (k = 0; k < 2; k++) {
                pthread_join(th[k], NULL);
                if (ra[k].bad)
                    code = 10 * (pass + 1) + ra[k].bad;
            }
            wt_texture_free(t);
        }
        _exit(code);
    }
    ck_assert_int_eq(waitpid(pid, &status, 0), pid);
    if (WIFSIGNALED(status))
        ck_abort_msg("concurrent warps: the child died of signal %d", WTERMSIG(status));
    ck_assert_msg(WIFEXITED(status) && WEXITSTATUS(status) == 0,
                  "concurrent warps: child exit status %d (11/21: wrong output in the border / "
                  "periodic case, 2: setup; other: a sanitizer's report above)",
                  WEXITSTATUS(status));
}
END_TEST

Suite *suite_interp(void)
{
    Suite *s = suite_create("interp");
    TCase *tc = tcase_create("interp");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, phi_table_is_the_interpolating_refinable_function);
    tcase_add_test(tc, pyramid_of_a_constant_is_that_constant);
    tcase_add_test(tc, pyramid_equals_brute_force);
    tcase_add_test(tc, anisotropic_levels_equal_brute_force);
    tcase_add_test(tc, border_colour_change_rebuilds_the_pyramid);
    tcase_add_test(tc, beta_moments);
    tcase_add_test(tc, beta_against_quadrature);
    tcase_add_test(tc, d6_level0_is_the_integral_of_phi_against_t_rec);
    tcase_add_test(tc, interp_matches_direct_texel_model);
    tcase_add_test(tc, interp_matches_direct_d6_model);
    tcase_add_test(tc, d6_model_against_a_converged_quadrature);
    tcase_add_test(tc, d6_model_under_magnification);
    tcase_add_test(tc, every_filter_kind_against_direct);
    tcase_add_test(tc, level_rule);
    tcase_add_test(tc, signed_filters_keep_lattice_and_details);
    tcase_add_test(tc, level_rule_spends_the_budget_on_one_axis);
    tcase_add_test(tc, magnification_equals_direct);
    tcase_add_test(tc, constant_comes_back_everywhere);
    tcase_add_test(tc, extremes_stay_finite);
    tcase_add_test(tc, million_texel_footprints);
    tcase_add_test(tc, anisotropy_1000);
    tcase_add_test(tc, wraps_against_direct);
    tcase_add_test(tc, shear_index_and_planes);
    tcase_add_test(tc, sheared_footprints_against_direct);
    tcase_add_test(tc, border_colour_per_warp);
    tcase_add_test(tc, compressed_texture);
    tcase_add_test(tc, lazy_decomposition);
    tcase_add_test(tc, error_estimate);
    tcase_add_test(tc, estimate_bounds_the_error);
    tcase_add_test(tc, bad_input_is_refused);
    /* The numerics above carry the tag "numerics", which `make tsan` leaves
     * out (under ThreadSanitizer they take over ten minutes and have no
     * threads of their own beyond the warp's, which these two exercise). */
    tcase_set_tags(tc, "numerics");
    suite_add_tcase(s, tc);
    /* The prefilter sweeps (CK_RUN_CASE=interp-settings runs them alone). */
    tc = tcase_create("interp-settings");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, gaussian_sigma_against_radius);
    tcase_add_test(tc, every_kind_at_every_radius);
    tcase_set_tags(tc, "numerics");
    suite_add_tcase(s, tc);
    tc = tcase_create("interp-threads");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, threads_and_tiles_do_not_change_the_output);
    tcase_add_test(tc, concurrent_warps_on_one_texture);
    suite_add_tcase(s, tc);
    return s;
}
