/* The wavelet method's pieces: rho's precomputed representation and its
 * reindexing, and the merge of Fig. 1. */
#include "texture/crs.h"
#include "common/d6.h"
#include "merge/merge.h"
#include "suites.h"
#include "test_util.h"
#include "methods/wavelet.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The integral of a patch of half-width s is s per axis (rho integrates to 1
 * and the phi(t - m) are a partition of unity); the trapezoid rule on the
 * 2^-12 grid is accurate to ~1e-9 relative. */
START_TEST(rho_table_integrates_to_the_patch_width)
{
    static const int levels[] = { -6, -3, -1, 0, 1, 2, 3 };
    wt_rho_tables *t = wt_rho_tables_create(3);
    size_t i;
    for (i = 0; i < sizeof levels / sizeof levels[0]; i++) {
        int l = levels[i];
        unsigned r, phases = l < 0 ? 1u << (unsigned)-l : 1u;
        for (r = 0; r < phases; r += (phases > 4 ? phases / 4 : 1)) {
            const wt_rho_table *q = wt_rho_table_get(t, l, r);
            double sum = 0;
            int m;
            ck_assert_ptr_nonnull(q);
            for (m = 0; m < q->n; m++) sum += q->c[m];
            ck_assert_msg(fabs(sum - ldexp(1.0, l)) <= 1e-9 * ldexp(1.0, l), "l %d r %u: %.15g", l,
                          r, sum);
        }
    }
    ck_assert_ptr_null(wt_rho_table_get(t, 4, 0));
    ck_assert_ptr_null(wt_rho_table_get(t, -2, 4));
    wt_rho_tables_free(t);
}
END_TEST

/* A patch placed at an integer offset has, at level 0, the table's
 * coefficients shifted by that offset (quadrature on the same dyadic grid:
 * equal to rounding). */
START_TEST(patch_equals_reindexed_table)
{
    wt_rho_tables *t = wt_rho_tables_create(3);
    static const int offsets[] = { -7, 0, 5, 130 };
    int l, i, m;
    for (l = 0; l <= 3; l++)
        for (i = 0; i < 4; i++) {
            wt_rho_table direct;
            const wt_rho_table *q = wt_rho_table_get(t, l, 0);
            double off = offsets[i] * ldexp(1.0, l);   /* vertex a 2^l */
            ck_assert_int_eq(wt_rho_coefficients(l, off, &direct), WT_OK);
            for (m = 0; m < direct.n; m++) {
                int k = direct.m0 + m, idx = k - (int)off - q->m0;
                double expect = (idx >= 0 && idx < q->n) ? q->c[idx] : 0.0;
                ck_assert_msg(fabs(direct.c[m] - expect) <= 1e-12, "l %d off %g k %d: %g vs %g", l,
                              off, k, direct.c[m], expect);
            }
            wt_rho_table_clear(&direct);
        }
    wt_rho_tables_free(t);
}
END_TEST

/* A patch wider than 2^q is represented at level j = l - q by the level-q
 * table scaled by 2^(j/2): the exact level-j projection of the wide patch,
 * which is also its level-0 coefficients taken j steps down the low-pass
 * analysis a[m] = sum_n h[n] c[2m + n]. Different quadrature grids: 1e-8. */
START_TEST(wide_patch_is_the_scaled_table)
{
    wt_rho_tables *t = wt_rho_tables_create(3);
    const wt_rho_table *q = wt_rho_table_get(t, 3, 0);
    int l = 5, j = 2, a = 3, step, m, n;
    wt_rho_table wide;
    double *c, *next;
    long k0, len;
    ck_assert_int_eq(wt_rho_coefficients(l, a * ldexp(1.0, l), &wide), WT_OK);
    k0 = wide.m0;
    len = wide.n;
    c = malloc((size_t)len * sizeof *c);
    for (m = 0; m < len; m++) c[m] = wide.c[m];
    for (step = 0; step < j; step++) {       /* analysis on the plane */
        long nk0 = (long)ceil((k0 - 5) / 2.0), nlen = (long)floor((k0 + len - 1) / 2.0) - nk0 + 1;
        next = calloc((size_t)nlen, sizeof *next);
        for (m = 0; m < nlen; m++)
            for (n = 0; n < 6; n++) {
                long i = 2 * (nk0 + m) + n - k0;
                if (i >= 0 && i < len) next[m] += wt_d6_h[n] * c[i];
            }
        free(c);
        c = next;
        k0 = nk0;
        len = nlen;
    }
    for (m = 0; m < len; m++) {
        long k = k0 + m, idx = k - (long)a * 8 - q->m0;   /* offset a 2^q */
        double expect = (idx >= 0 && idx < q->n) ? ldexp(q->c[idx], 0) * sqrt(ldexp(1.0, j)) : 0.0;
        ck_assert_msg(fabs(c[m] - expect) <= 1e-8 * 8, "k %ld: %.12g vs %.12g", k, c[m], expect);
    }
    free(c);
    wt_rho_table_clear(&wide);
    wt_rho_tables_free(t);
}
END_TEST

/* Fig. 1's merge equals a dense dot product of the same matrices. */
START_TEST(merge_equals_dense_dot_product)
{
    enum { W = 37, H = 23, CH = 3 };
    float *fd = calloc(W * H, sizeof *fd), *td = calloc(CH * W * H, sizeof *td);
    uint64_t s = 5;
    wt_crs f, t;
    double sum[CH] = { 0 }, dense[CH] = { 0 };
    size_t pairs, both = 0;
    int i, c;
    for (i = 0; i < W * H; i++) {
        if (tu_rand(&s) < 0.3) fd[i] = (float)(tu_rand(&s) - 0.5);
        if (tu_rand(&s) < 0.5)
            for (c = 0; c < CH; c++) td[c * W * H + i] = (float)tu_rand(&s);
    }
    for (i = 0; i < W * 3; i++) fd[5 * W + i % W] = 0;   /* empty filter rows */
    ck_assert_int_eq(wt_crs_build(&f, fd, W * H, 1, W, 0, 0, H, W, NULL), WT_OK);
    ck_assert_int_eq(wt_crs_build(&t, td, W * H, CH, W, 0, 0, H, W, NULL), WT_OK);
    pairs = wt_crs_merge(&f, &t, sum);
    for (i = 0; i < W * H; i++) {
        int tn = 0;
        for (c = 0; c < CH; c++) {
            dense[c] += (double)fd[i] * td[c * W * H + i];
            tn |= td[c * W * H + i] != 0.0f;
        }
        both += fd[i] != 0.0f && tn;
    }
    ck_assert_uint_eq(pairs, both);
    for (c = 0; c < CH; c++)
        ck_assert_double_eq_tol(sum[c], dense[c], 1e-12 * (1 + fabs(dense[c])));
    wt_crs_free(&f);
    wt_crs_free(&t);
    free(fd);
    free(td);
}
END_TEST


/* ---- The whole method through wt_warp, against the D6 ground truth. */
#define WT_TEX 32

static wt_texture *pattern_texture(wt_wrap wrap)
{
    float px[WT_TEX * WT_TEX];
    wt_texture_params tp;
    wt_texture *t = NULL;
    int x, y;
    for (y = 0; y < WT_TEX; y++)
        for (x = 0; x < WT_TEX; x++)
            px[y * WT_TEX + x] = (float)(0.5 + 0.3 * sin(x * 0.3) * cos(y * 0.2) +
                                         (((x / 4) + (y / 4)) % 2) * 0.1);
    wt_texture_params_defaults(&tp);
    tp.wrap = wrap;
    ck_assert_int_eq(wt_texture_create(NULL, px, WT_TEX, WT_TEX, 1, &tp, &t), WT_OK);
    return t;
}

static void perspective_scene(wt_mapping *m)
{
    /* the texture's square onto a trapezoid: footprints of 1 to ~6 texels */
    static const double src[8] = { 0, 0, 32, 0, 32, 32, 0, 32 };
    static const double dst[8] = { 3, 15, 13, 15, 16, 0.5, 0, 0.5 };
    ck_assert_int_eq(wt_mapping_perspective(NULL, src, dst, m), WT_OK);
}

static double psnr_of(const float *a, const float *b, size_t n)
{
    double se = 0;
    size_t i;
    for (i = 0; i < n; i++)
        se += ((double)a[i] - b[i]) * ((double)a[i] - b[i]);
    return se == 0 ? INFINITY : 10 * log10(n / se);
}

static void run_warp(const wt_texture *t, const wt_mapping *m, wt_method method, double tol,
                     float *out)
{
    wt_prefilter f;
    wt_warp_params p;
    wt_context *ctx;
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    wt_warp_params_defaults(&p);
    if (tol > 0)
        wt_warp_params_set_tol(&p, tol);
    p.method = method;
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    ck_assert_msg(wt_warp(ctx, t, m, &f, 16, 16, &p, out, NULL) == WT_OK, "%s",
                  wt_context_errmsg(ctx));
    wt_context_free(ctx);
}

/* The error against the integral of F over the same D6 reconstruction falls
 * as tol falls, and at the default tol is below the bound the docs state. */
START_TEST(error_falls_with_tol)
{
    static const double tols[] = { 3e-2, 1e-2, 3e-3, 1e-3 };
    wt_texture *t = pattern_texture(WT_WRAP_PERIODIC);
    wt_mapping m;
    float truth[256], out[256];
    double last = 0, first = 0, psnr_default;
    size_t i;
    perspective_scene(&m);
    run_warp(t, &m, WT_METHOD_DIRECT_D6, 0, truth);
    for (i = 0; i < sizeof tols / sizeof tols[0]; i++) {
        double p;
        run_warp(t, &m, WT_METHOD_WAVELET, tols[i], out);
        p = psnr_of(out, truth, 256);
        /* each step divides tol by ~3: the error must not grow (5 % slack
         * for the step at which refinement happens to stop) */
        if (i > 0)
            ck_assert_msg(p >= last - 0.2, "tol %g: %.2f dB after %.2f dB", tols[i], p, last);
        else
            first = p;
        last = p;
    }
    ck_assert_msg(last >= first + 10, "tol sweep gained only %.2f dB", last - first);
    run_warp(t, &m, WT_METHOD_WAVELET, 0, out);
    psnr_default = psnr_of(out, truth, 256);
    /* default tol 1e-3: ~65 dB measured; the documented bound is 55 dB */
    ck_assert_msg(psnr_default >= 55.0, "default tol: %.2f dB", psnr_default);
    wt_texture_free(t);
}
END_TEST

typedef struct { double h[9]; } homog;

static int cb_forward(void *user, double u, double v, double *x, double *y)
{
    const double *h = ((const homog *)user)->h;
    double W = h[6] * u + h[7] * v + h[8];
    if (!(W > 0)) return 0;
    *x = (h[0] * u + h[1] * v + h[2]) / W;
    *y = (h[3] * u + h[4] * v + h[5]) / W;
    return 1;
}

static int cb_jacobian(void *user, double u, double v, double *det)
{
    const double *h = ((const homog *)user)->h;
    double W = h[6] * u + h[7] * v + h[8];
    double d = h[0] * (h[4] * h[8] - h[5] * h[7]) - h[1] * (h[3] * h[8] - h[5] * h[6]) +
               h[2] * (h[3] * h[7] - h[4] * h[6]);
    if (!(W > 0)) return 0;
    *det = fabs(d) / (W * W * W);
    return 1;
}

static int cb_inverse(void *user, double x, double y, double *u, double *v)
{
    const double *h = ((const homog *)user)->h;
    /* adjugate of H: H^-1 up to a positive scale when det > 0 */
    double a[9] = { h[4] * h[8] - h[5] * h[7], h[2] * h[7] - h[1] * h[8], h[1] * h[5] - h[2] * h[4],
                    h[5] * h[6] - h[3] * h[8], h[0] * h[8] - h[2] * h[6], h[2] * h[3] - h[0] * h[5],
                    h[3] * h[7] - h[4] * h[6], h[1] * h[6] - h[0] * h[7], h[0] * h[4] - h[1] * h[3] };
    double d = h[0] * a[0] + h[1] * a[3] + h[2] * a[6];
    double w = (a[6] * x + a[7] * y + a[8]) / d;
    if (!(w > 0)) return 0;
    *u = (a[0] * x + a[1] * y + a[2]) / d / w;
    *v = (a[3] * x + a[4] * y + a[5]) / d / w;
    return 1;
}

START_TEST(callbacks_equal_the_homography)
{
    wt_texture *t = pattern_texture(WT_WRAP_PERIODIC);
    wt_mapping hm, cm;
    homog user;
    float a[256], b[256];
    int i;
    perspective_scene(&hm);
    for (i = 0; i < 9; i++) user.h[i] = hm.h[i];
    ck_assert_int_eq(wt_mapping_callbacks(NULL, cb_forward, cb_jacobian, cb_inverse, &user, &cm),
                     WT_OK);
    run_warp(t, &hm, WT_METHOD_WAVELET, 0, a);
    run_warp(t, &cm, WT_METHOD_WAVELET, 0, b);
    /* the same arithmetic up to rounding in a different order; refinement
     * decisions could flip on a tie, so not bit-exact: 1e-5 */
    for (i = 0; i < 256; i++)
        ck_assert_msg(fabs(a[i] - b[i]) <= 1e-5, "pixel %d: %g vs %g", i, a[i], b[i]);
    wt_texture_free(t);
}
END_TEST

START_TEST(mirror_texture_against_ground_truth)
{
    wt_texture *t = pattern_texture(WT_WRAP_MIRROR);
    wt_mapping m;
    float truth[256], out[256];
    perspective_scene(&m);
    run_warp(t, &m, WT_METHOD_DIRECT_D6, 0, truth);
    run_warp(t, &m, WT_METHOD_WAVELET, 0, out);
    ck_assert_double_ge(psnr_of(out, truth, 256), 55.0);
    wt_texture_free(t);
}
END_TEST

/* Clamp wrap: inside the texture the texture's representation, outside the
 * clamped D6 reconstruction by screen quadrature; the footprints straddle
 * the texture's edges (shrunk, as for border) and one corner is magnified. */
START_TEST(clamp_texture_against_ground_truth)
{
    wt_texture *t = pattern_texture(WT_WRAP_CLAMP);
    double shrink[9] = { 0.375, 0, 2, 0, 0.375, 2, 0, 0, 1 };
    /* x4 around the corner (0, 0): texture [-2, 2]^2 onto 16 x 16 pixels */
    double magnify[9] = { 4, 0, 8, 0, 4, 8, 0, 0, 1 };
    const double *hs[2] = { shrink, magnify };
    /* measured 66.9 and 69.9 dB at the default tol; the 60 dB bound leaves
     * room for the outside part's screen quadrature (48 x 48 points) and the
     * refinement's hard edge along the texture's sides */
    const double bound[2] = { 60.0, 60.0 };
    wt_mapping m;
    wt_prefilter f;
    wt_warp_params p;
    float truth[256], out[256];
    int k;
    for (k = 0; k < 2; k++) {
        ck_assert_int_eq(wt_mapping_homography(NULL, hs[k], &m), WT_OK);
        wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
        wt_warp_params_defaults(&p);
        p.method = WT_METHOD_DIRECT_D6;
        ck_assert_int_eq(wt_warp(NULL, t, &m, &f, 16, 16, &p, truth, NULL), WT_OK);
        p.method = WT_METHOD_WAVELET;
        ck_assert_int_eq(wt_warp(NULL, t, &m, &f, 16, 16, &p, out, NULL), WT_OK);
        ck_assert_msg(psnr_of(out, truth, 256) >= bound[k], "scene %d: %.2f dB", k,
                      psnr_of(out, truth, 256));
    }
    wt_texture_free(t);
}
END_TEST

/* Clamp repeats the edge texels for every method: the D6 methods'
 * decomposition holds the clamp extension in a margin (lib/texture/texture.c,
 * clamp_period), so they agree with direct, whose texels repeat. A texture
 * 0 on its left half and 1 on its right, shown at half size in the middle
 * of a 32 x 32 view: before the margin, the D6 methods read the periodic
 * image and blended the opposite edge outside it (9.2 dB against direct). */
START_TEST(clamp_repeats_the_edge_texels)
{
    static const wt_method methods[2] = { WT_METHOD_WAVELET, WT_METHOD_DIRECT_D6 };
    const double h[9] = { 0.5, 0, 8, 0, 0.5, 8, 0, 0, 1 };
    float px[WT_TEX * WT_TEX], truth[32 * 32], out[32 * 32];
    wt_texture_params tp;
    wt_texture *t = NULL;
    wt_mapping m;
    wt_prefilter f;
    wt_warp_params p;
    int i, k, y;
    for (i = 0; i < WT_TEX * WT_TEX; i++)
        px[i] = i % WT_TEX < WT_TEX / 2 ? 0.0f : 1.0f;
    wt_texture_params_defaults(&tp);
    tp.wrap = WT_WRAP_CLAMP;
    ck_assert_int_eq(wt_texture_create(NULL, px, WT_TEX, WT_TEX, 1, &tp, &t), WT_OK);
    ck_assert_int_eq(wt_mapping_homography(NULL, h, &m), WT_OK);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    wt_warp_params_defaults(&p);
    p.method = WT_METHOD_DIRECT;
    ck_assert_int_eq(wt_warp(NULL, t, &m, &f, 32, 32, &p, truth, NULL), WT_OK);
    for (k = 0; k < 2; k++) {
        p.method = methods[k];
        ck_assert_int_eq(wt_warp(NULL, t, &m, &f, 32, 32, &p, out, NULL), WT_OK);
        /* 45.7 and 45.6 dB measured: what is left is the D6 model's
         * smoothing of the middle step, which the periodic wrap shares
         * (39.8 dB there, where the step meets the opposite edge too) */
        ck_assert_msg(psnr_of(out, truth, 32 * 32) >= 40.0, "method %d: %.2f dB", k,
                      psnr_of(out, truth, 32 * 32));
        /* Columns 0-1 and 30-31 see texture space beyond u = -7 and
         * u = 39 only, where clamp's image is the edge column itself: 0 and
         * 1 to rounding (1e-6: float output of sums of a few hundred
         * weights) */
        for (y = 0; y < 32; y++)
            for (i = 0; i < 2; i++) {
                ck_assert_msg(fabs(out[y * 32 + i]) <= 1e-6, "method %d (%d, %d): %g", k, i, y,
                              out[y * 32 + i]);
                ck_assert_msg(fabs(out[y * 32 + 31 - i] - 1) <= 1e-6, "method %d (%d, %d): %g",
                              k, 31 - i, y, out[y * 32 + 31 - i]);
            }
    }
    wt_texture_free(t);
}
END_TEST

/* Border wrap: inside the texture the texture's representation, outside the
 * border colour; footprints here straddle the texture's edges. */
START_TEST(border_texture_against_ground_truth)
{
    wt_texture *t = pattern_texture(WT_WRAP_BORDER);
    /* the 32 x 32 texture shrunk to 12 x 12 in the middle of a 16 x 16 view */
    double h[9] = { 0.375, 0, 2, 0, 0.375, 2, 0, 0, 1 };
    wt_mapping m;
    wt_prefilter f;
    wt_warp_params p;
    float truth[256], out[256];
    int c;
    ck_assert_int_eq(wt_mapping_homography(NULL, h, &m), WT_OK);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    wt_warp_params_defaults(&p);
    for (c = 0; c < 4; c++) p.border[c] = 0.9f;
    p.method = WT_METHOD_DIRECT_D6;
    ck_assert_int_eq(wt_warp(NULL, t, &m, &f, 16, 16, &p, truth, NULL), WT_OK);
    p.method = WT_METHOD_WAVELET;
    ck_assert_int_eq(wt_warp(NULL, t, &m, &f, 16, 16, &p, out, NULL), WT_OK);
    /* the corner pixels see only the border colour */
    ck_assert_double_eq_tol(out[0], 0.9, 1e-6);
    /* the hard edge of the texture costs refinement along it: 45 dB bound */
    ck_assert_msg(psnr_of(out, truth, 256) >= 45.0, "%.2f dB", psnr_of(out, truth, 256));
    wt_texture_free(t);
}
END_TEST

/* A thin footprint near the horizon (anisotropy ~50) used to slip between
 * the probes of its coarse cells and come back empty; seeds from the
 * preimages of h's support make the refinement find it. The 2 x 2 pixels
 * here are those of a 64 x 64 view of a checkerboard plane at (57, 23). */
START_TEST(thin_footprint_is_found)
{
    static float px[128 * 128];
    static const double src[8] = { 0, 0, 128, 0, 128, 128, 0, 128 };
    static const double dst[8] = { 24 - 57, 30 - 23, 40 - 57, 30 - 23, 64 - 57, 64 - 23,
                                   0 - 57, 64 - 23 };
    wt_texture *t;
    wt_mapping m;
    wt_prefilter f;
    wt_warp_params p;
    float a[4], b[4];
    int x, y, i;
    for (y = 0; y < 128; y++)
        for (x = 0; x < 128; x++)
            px[y * 128 + x] = (float)(((x / 8 + y / 8) % 2) * 0.8 + 0.1);
    ck_assert_int_eq(wt_texture_create(NULL, px, 128, 128, 1, NULL, &t), WT_OK);
    ck_assert_int_eq(wt_mapping_perspective(NULL, src, dst, &m), WT_OK);
    wt_prefilter_defaults(&f, WT_FILTER_GAUSSIAN);
    wt_warp_params_defaults(&p);
    p.method = WT_METHOD_WAVELET;
    ck_assert_int_eq(wt_warp(NULL, t, &m, &f, 2, 2, &p, a, NULL), WT_OK);
    p.method = WT_METHOD_DIRECT_D6;
    ck_assert_int_eq(wt_warp(NULL, t, &m, &f, 2, 2, &p, b, NULL), WT_OK);
    /* the footprint covers ~40 checker squares: both near the mean 0.5;
     * the method's error here was 0.4 before the fix, ~1e-3 after */
    for (i = 0; i < 4; i++)
        ck_assert_msg(fabs(a[i] - b[i]) <= 1e-2, "pixel %d: %g vs %g", i, a[i], b[i]);
    wt_texture_free(t);
}
END_TEST

Suite *suite_wavelet(void)
{
    Suite *s = suite_create("wavelet");
    TCase *tc = tcase_create("pieces");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, rho_table_integrates_to_the_patch_width);
    tcase_add_test(tc, patch_equals_reindexed_table);
    tcase_add_test(tc, wide_patch_is_the_scaled_table);
    tcase_add_test(tc, merge_equals_dense_dot_product);
    suite_add_tcase(s, tc);
    tc = tcase_create("warp");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, error_falls_with_tol);
    tcase_add_test(tc, callbacks_equal_the_homography);
    tcase_add_test(tc, mirror_texture_against_ground_truth);
    tcase_add_test(tc, clamp_texture_against_ground_truth);
    tcase_add_test(tc, clamp_repeats_the_edge_texels);
    tcase_add_test(tc, border_texture_against_ground_truth);
    tcase_add_test(tc, thin_footprint_is_found);
    suite_add_tcase(s, tc);
    return s;
}
