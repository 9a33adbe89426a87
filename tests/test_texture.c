/* wt_texture: creation, bands, reconstruction, compression, bad input. */
#include "suites.h"
#include "test_util.h"
#include "wavetex.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Coefficients are stored as float: reconstruction is exact to float
 * rounding amplified by the transform's few levels and the inverse
 * projection (condition ~5 in 2-D): 2e-6 relative leaves ample margin
 * over the ~3e-7 seen. */
#define RECON_TOL 2e-6

static float *make_pixels(size_t w, size_t h, int ch, uint64_t seed)
{
    float *p = malloc(w * h * (size_t)ch * sizeof *p);
    tu_fill_f(p, w * h * (size_t)ch, seed);
    return p;
}

static wt_texture *make_texture(const float *px, size_t w, size_t h, int ch, wt_wrap wrap, int project)
{
    wt_texture_params tp;
    wt_texture *t = NULL;
    wt_texture_params_defaults(&tp);
    tp.wrap = wrap;
    tp.project = project;
    ck_assert_int_eq(wt_texture_create(NULL, px, w, h, ch, &tp, &t), WT_OK);
    return t;
}

/* Squared magnitudes of every stored position, over all bands. */
static size_t stored_mag2(const wt_texture *t, double *out)
{
    wt_texture_info info;
    size_t n = 0;
    int j, b;
    wt_texture_get_info(t, &info);
    for (j = 0; j <= info.levels; j++)
        for (b = 0; b < 4; b++) {
            const wt_crs *m = wt_texture_band(t, j, (wt_subband)b);
            int32_t e;
            int c;
            if (!m) continue;
            for (e = 0; e < m->nnz; e++) {
                double s = 0;
                for (c = 0; c < m->channels; c++)
                    s += (double)m->vals[(size_t)e * m->channels + c] * m->vals[(size_t)e * m->channels + c];
                out[n++] = s;
            }
        }
    return n;
}

/* The level rule, written independently: each level halves a side,
 * rounding up, while it is >= 6; the 2-D count is the smaller. */
static int rule_levels(size_t w, size_t h)
{
    int lx = 0, ly = 0;
    for (; w >= 6; w = (w + 1) / 2) lx++;
    for (; h >= 6; h = (h + 1) / 2) ly++;
    return lx < ly ? lx : ly;
}

static int cmp_desc(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x < y) - (x > y);
}

START_TEST(reconstruct_every_size_and_wrap)
{
    static const size_t sizes[][2] = { { 64, 48 }, { 1, 1 }, { 3, 5 }, { 1, 40 }, { 40, 1 },
                                       { 100, 60 }, { 7, 6 } };
    size_t i;
    int wrap, ch;
    for (i = 0; i < sizeof sizes / sizeof sizes[0]; i++)
        for (wrap = 0; wrap < 2; wrap++)
            for (ch = 1; ch <= 4; ch += 3) {
                size_t w = sizes[i][0], h = sizes[i][1], n = w * h * (size_t)ch;
                float *px = make_pixels(w, h, ch, i * 7 + (size_t)wrap);
                float *out = malloc(n * sizeof *out);
                wt_texture *t = make_texture(px, w, h, ch, (wt_wrap)wrap, 1);
                wt_texture_info info;
                ck_assert_int_eq(wt_texture_get_info(t, &info), WT_OK);
                ck_assert_uint_eq(info.period_w, wrap ? 2 * w : w);
                ck_assert_uint_eq(info.period_h, wrap ? 2 * h : h);
                ck_assert_int_eq(info.levels, rule_levels(info.period_w, info.period_h));
                ck_assert_int_eq(wt_texture_reconstruct(t, out), WT_OK);
                ck_assert_msg(tu_rel_maxerr_f(out, px, n) <= RECON_TOL, "%zux%zu wrap %d ch %d: %g", w, h,
                              wrap, ch, tu_rel_maxerr_f(out, px, n));
                wt_texture_free(t);
                free(px);
                free(out);
            }
}
END_TEST

/* A size whose sides do not halve evenly keeps every level: a level of an
 * odd side keeps its index period. Its coefficients are those of the same
 * periodic image on a period that does halve (the texture tiled 8 x 4),
 * where level j's index k is the same basis function. 45 x 30: x keeps 45
 * at every level, y goes 30, 15, 15, 15. Both decompositions run in double
 * and are stored as float; the tiled one takes other rounding paths, so
 * the bound is float rounding of coefficients that grow by 2 per level
 * (~8 times the texels' magnitude at level 3): 1e-5 absolute is 40 times
 * the float step there. */
START_TEST(sizes_that_do_not_halve_keep_every_level)
{
    const size_t w = 45, h = 30, tx = 8, ty = 4;
    static const size_t rows[] = { 30, 15, 15, 15 };
    float *px = make_pixels(w, h, 2, 11), *tiled = malloc(w * tx * h * ty * 2 * sizeof *tiled);
    float *out = malloc(w * h * 2 * sizeof *out);
    wt_texture *t, *big;
    wt_texture_info info, binfo;
    wt_texture_params tp;
    size_t x, y;
    int j, b, c;
    double worst = 0;
    for (y = 0; y < h * ty; y++)
        for (x = 0; x < w * tx; x++)
            for (c = 0; c < 2; c++)
                tiled[(y * w * tx + x) * 2 + (size_t)c] = px[((y % h) * w + x % w) * 2 + (size_t)c];
    t = make_texture(px, w, h, 2, WT_WRAP_PERIODIC, 1);
    wt_texture_params_defaults(&tp);
    tp.levels = 3;
    ck_assert_int_eq(wt_texture_create(NULL, tiled, w * tx, h * ty, 2, &tp, &big), WT_OK);
    ck_assert_int_eq(wt_texture_get_info(t, &info), WT_OK);
    ck_assert_int_eq(wt_texture_get_info(big, &binfo), WT_OK);
    ck_assert_int_eq(info.levels, 3);
    ck_assert_int_eq(binfo.levels, 3);
    /* every band 45 x 15: three details at each of levels 1..3, s at 3 */
    ck_assert_uint_eq(info.coefficients, 45 * (3 * 3 * 15 + 15));
    for (j = 0; j <= 3; j++)
        for (b = 0; b < 4; b++) {
            const wt_crs *m = wt_texture_band(t, j, (wt_subband)b);
            const wt_crs *n = wt_texture_band(big, j, (wt_subband)b);
            int32_t r, e;
            ck_assert_int_eq(m != NULL, n != NULL);
            if (!m) continue;
            ck_assert_int_eq(m->cols, 45);
            ck_assert_int_eq(m->rows, (int32_t)rows[j]);
            /* every stored entry against the tiled texture's same index */
            for (r = m->start_row; r <= m->end_row; r++)
                for (e = m->row_ptr[r - m->start_row]; e < m->row_ptr[r - m->start_row + 1]; e++) {
                    int32_t col = m->col_ind[e], f;
                    ck_assert_int_ge(r, n->start_row);
                    for (f = n->row_ptr[r - n->start_row];
                         f < n->row_ptr[r - n->start_row + 1] && n->col_ind[f] != col; f++)
                        ;
                    ck_assert_int_lt(f, n->row_ptr[r - n->start_row + 1]);
                    for (c = 0; c < 2; c++) {
                        double d = fabs((double)m->vals[(size_t)e * 2 + (size_t)c] -
                                        (double)n->vals[(size_t)f * 2 + (size_t)c]);
                        if (d > worst) worst = d;
                    }
                }
        }
    ck_assert_msg(worst <= 1e-5, "largest difference %g", worst);
    ck_assert_int_eq(wt_texture_reconstruct(t, out), WT_OK);
    ck_assert_msg(tu_rel_maxerr_f(out, px, w * h * 2) <= RECON_TOL, "reconstruction %g",
                  tu_rel_maxerr_f(out, px, w * h * 2));
    wt_texture_free(t);
    wt_texture_free(big);
    free(px);
    free(tiled);
    free(out);
}
END_TEST

/* Values near FLT_MAX: the decomposition is computed in double but stored
 * in float, and a constant c comes out as c 2^L at level L, so 5e37 on 64 x
 * 64 (4 levels: 8e38) cannot be stored: a status that says so, never an
 * infinity stored (which turned into NaN). 1e37 (1.6e38 at level 4) is kept
 * and reconstructs to float rounding (relative: the values are 1e37). */
START_TEST(values_beyond_float_after_growth_are_refused)
{
    float *px = malloc(64 * 64 * sizeof *px), *out = malloc(64 * 64 * sizeof *out);
    wt_context *ctx = NULL;
    wt_texture *t = NULL;
    wt_texture_info info;
    wt_compress_params cp;
    size_t i;
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    for (i = 0; i < 64 * 64; i++)
        px[i] = 5e37f;
    ck_assert_int_eq(wt_texture_create(ctx, px, 64, 64, 1, NULL, &t), WT_OK);
    ck_assert_int_eq(wt_texture_get_info(t, &info), WT_ERR_RANGE);
    wt_compress_params_defaults(&cp);
    cp.mode = WT_KEEP_FRACTION;
    cp.keep_fraction = 0.5;
    ck_assert_int_eq(wt_texture_compress(ctx, t, &cp, NULL), WT_ERR_RANGE);
    ck_assert_msg(strstr(wt_context_errmsg(ctx), "4-level decomposition reaches 8e+38") != NULL,
                  "%s", wt_context_errmsg(ctx));
    ck_assert_ptr_null(wt_texture_band(t, 4, WT_SUBBAND_S));
    wt_texture_free(t);
    for (i = 0; i < 64 * 64; i++)
        px[i] = (float)(1e37 * (0.5 + 0.5 * (double)(i % 7) / 6));
    ck_assert_int_eq(wt_texture_create(ctx, px, 64, 64, 1, NULL, &t), WT_OK);
    ck_assert_int_eq(wt_texture_get_info(t, &info), WT_OK);
    ck_assert_int_eq(wt_texture_reconstruct(t, out), WT_OK);
    ck_assert_msg(tu_rel_maxerr_f(out, px, 64 * 64) <= RECON_TOL, "%g",
                  tu_rel_maxerr_f(out, px, 64 * 64));
    wt_texture_free(t);
    wt_context_free(ctx);
    free(px);
    free(out);
}
END_TEST

START_TEST(bands_have_the_level_shapes)
{
    float *px = make_pixels(96, 48, 3, 3);
    wt_texture *t = make_texture(px, 96, 48, 3, WT_WRAP_PERIODIC, 1);
    wt_texture_info info;
    size_t total = 0;
    int j, b;
    wt_texture_get_info(t, &info);
    ck_assert_int_eq(info.levels, 4);
    for (j = 0; j <= WT_MAX_LEVELS; j++)
        for (b = 0; b < 4; b++) {
            const wt_crs *m = wt_texture_band(t, j, (wt_subband)b);
            int expected = (b == WT_SUBBAND_S) ? j == info.levels : (j >= 1 && j <= info.levels);
            ck_assert_int_eq(m != NULL, expected);
            if (!m) continue;
            ck_assert_int_eq(m->cols, 96 >> j);
            ck_assert_int_eq(m->rows, 48 >> j);
            ck_assert_int_eq(m->channels, 3);
            total += (size_t)m->nnz;
        }
    ck_assert_uint_eq(total, info.kept);
    ck_assert_uint_eq(info.coefficients, 96 * 48);
    ck_assert_ptr_null(wt_texture_band(t, -1, WT_SUBBAND_H));
    ck_assert_ptr_null(wt_texture_band(NULL, 1, WT_SUBBAND_H));
    wt_texture_free(t);
    free(px);
}
END_TEST

START_TEST(keep_count_keeps_exactly_the_k_largest)
{
    enum { W = 64, H = 64, CH = 2 };
    float *px = make_pixels(W, H, CH, 8);
    wt_texture *t = make_texture(px, W, H, CH, WT_WRAP_PERIODIC, 1);
    size_t n = W * H, all_n, got_n, i, ki;
    double *all = malloc(n * sizeof *all), *got = malloc(n * sizeof *got);
    static const size_t ks[] = { 0, 1, 17, 409, 4096, 5000 };
    wt_compress_params cp;
    wt_compress_report rep;
    all_n = stored_mag2(t, all);
    qsort(all, all_n, sizeof *all, cmp_desc);
    wt_compress_params_defaults(&cp);
    cp.mode = WT_KEEP_COUNT;
    for (ki = 0; ki < sizeof ks / sizeof ks[0]; ki++) {
        size_t k = ks[ki] < n ? ks[ki] : n, b;
        double sum_got = 0, sum_top = 0;
        int j;
        size_t per_band = 0;
        cp.keep_count = ks[ki];
        ck_assert_int_eq(wt_texture_compress(NULL, t, &cp, &rep), WT_OK);
        ck_assert_uint_eq(rep.kept, k);
        ck_assert_uint_eq(rep.coefficients, n);
        for (j = 0; j <= rep.levels; j++)
            for (b = 0; b < 4; b++) per_band += rep.kept_per_band[j][b];
        ck_assert_uint_eq(per_band, k);
        got_n = stored_mag2(t, got);
        ck_assert_uint_eq(got_n, k);
        for (i = 0; i < got_n; i++) sum_got += got[i];
        for (i = 0; i < k; i++) sum_top += all[i];
        /* same multiset of magnitudes as the top k: equal sums (float sums) */
        ck_assert_double_eq_tol(sum_got, sum_top, 1e-9 * sum_top + 1e-30);
        if (k > 0 && k < all_n) {
            qsort(got, got_n, sizeof *got, cmp_desc);
            ck_assert_double_ge(got[k - 1], all[k]);
        }
    }
    free(all); free(got); free(px);
    wt_texture_free(t);
}
END_TEST

START_TEST(threshold_and_fraction)
{
    enum { W = 48, H = 48 };
    float *px = make_pixels(W, H, 1, 9);
    wt_texture *t = make_texture(px, W, H, 1, WT_WRAP_PERIODIC, 1);
    double *got = malloc(W * H * sizeof *got), *all = malloc(W * H * sizeof *all);
    size_t n, i, above = 0, all_n;
    wt_compress_params cp;
    wt_compress_report rep;
    all_n = stored_mag2(t, all);
    wt_compress_params_defaults(&cp);
    cp.mode = WT_KEEP_THRESHOLD;
    cp.threshold = 0.05;
    ck_assert_int_eq(wt_texture_compress(NULL, t, &cp, &rep), WT_OK);
    n = stored_mag2(t, got);
    for (i = 0; i < n; i++) ck_assert_double_gt(got[i], 0.05 * 0.05);
    for (i = 0; i < all_n; i++) above += all[i] > 0.05 * 0.05;
    ck_assert_uint_eq(n, above);
    cp.mode = WT_KEEP_FRACTION;
    cp.keep_fraction = 0.1;
    ck_assert_int_eq(wt_texture_compress(NULL, t, &cp, &rep), WT_OK);
    ck_assert_uint_eq(rep.kept, 230);   /* round(0.1 * 2304) */
    cp.mode = WT_KEEP_ALL;
    ck_assert_int_eq(wt_texture_compress(NULL, t, &cp, &rep), WT_OK);
    ck_assert_uint_eq(rep.kept, all_n);   /* recompression starts from the full set */
    free(got); free(all); free(px);
    wt_texture_free(t);
}
END_TEST

/* Without the projection the texture is an orthonormal expansion of the
 * pixels, so dropping coefficients costs exactly their energy (Parseval). */
START_TEST(dropped_energy_is_the_error)
{
    enum { W = 64, H = 32 };
    float *px = make_pixels(W, H, 1, 12), *out = malloc(W * H * sizeof *out);
    wt_texture *t = make_texture(px, W, H, 1, WT_WRAP_PERIODIC, 0);
    double *mag = malloc(W * H * sizeof *mag), e_all = 0, e_kept = 0, err = 0;
    size_t n, i;
    wt_compress_params cp;
    n = stored_mag2(t, mag);
    for (i = 0; i < n; i++) e_all += mag[i];
    wt_compress_params_defaults(&cp);
    cp.mode = WT_KEEP_COUNT;
    cp.keep_count = 200;
    ck_assert_int_eq(wt_texture_compress(NULL, t, &cp, NULL), WT_OK);
    n = stored_mag2(t, mag);
    for (i = 0; i < n; i++) e_kept += mag[i];
    ck_assert_int_eq(wt_texture_reconstruct(t, out), WT_OK);
    for (i = 0; i < W * H; i++) err += ((double)out[i] - px[i]) * ((double)out[i] - px[i]);
    /* float storage perturbs each term by ~1e-7 relative: 1e-4 is generous */
    ck_assert_double_eq_tol(err, e_all - e_kept, 1e-4 * (e_all - e_kept));
    free(px); free(out); free(mag);
    wt_texture_free(t);
}
END_TEST

START_TEST(psnr_rises_with_budget)
{
    enum { W = 64, H = 64 };
    float *px = malloc(W * H * sizeof *px), *out = malloc(W * H * sizeof *out);
    wt_texture *t;
    wt_compress_params cp;
    double last = -1, psnr;
    static const double fr[] = { 0.01, 0.05, 0.2, 0.5, 1.0 };
    int i, u, v;
    for (v = 0; v < H; v++)
        for (u = 0; u < W; u++)
            px[v * W + u] = (float)(0.5 + 0.4 * sin(u * 0.2) * cos(v * 0.15) + ((u / 8 + v / 8) % 2) * 0.1);
    t = make_texture(px, W, H, 1, WT_WRAP_PERIODIC, 1);
    wt_compress_params_defaults(&cp);
    cp.mode = WT_KEEP_FRACTION;
    for (i = 0; i < 5; i++) {
        cp.keep_fraction = fr[i];
        ck_assert_int_eq(wt_texture_compress(NULL, t, &cp, NULL), WT_OK);
        ck_assert_int_eq(wt_texture_reconstruct(t, out), WT_OK);
        ck_assert_int_eq(wt_psnr(px, out, W * H, 1.0, &psnr), WT_OK);
        ck_assert_msg(psnr > last, "fraction %g: %g dB after %g", fr[i], psnr, last);
        last = psnr;
    }
    ck_assert_double_gt(last, 110.0);   /* all kept: float rounding only */
    ck_assert_int_eq(wt_psnr(px, px, W * H, 1.0, &psnr), WT_OK);
    ck_assert(isinf(psnr));
    free(px); free(out);
    wt_texture_free(t);
}
END_TEST

START_TEST(bad_input_is_refused)
{
    wt_context *ctx;
    wt_texture *t = (wt_texture *)&t;   /* must be reset to NULL on failure */
    float px[4 * 4 * 3];
    wt_texture_params tp;
    wt_compress_params cp;
    int i;
    for (i = 0; i < 48; i++) px[i] = 0.5f;
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    ck_assert_int_eq(wt_texture_create(ctx, NULL, 4, 4, 3, NULL, &t), WT_ERR_NULL);
    ck_assert_ptr_null(t);
    ck_assert_int_eq(wt_texture_create(ctx, px, 4, 4, 3, NULL, NULL), WT_ERR_NULL);
    ck_assert_int_eq(wt_texture_create(ctx, px, 0, 4, 3, NULL, &t), WT_ERR_SIZE);
    ck_assert_int_eq(wt_texture_create(ctx, px, 4, 0, 3, NULL, &t), WT_ERR_SIZE);
    ck_assert_int_eq(wt_texture_create(ctx, px, WT_MAX_SIDE, WT_MAX_SIDE, 3, NULL, &t), WT_ERR_SIZE);
    ck_assert_int_eq(wt_texture_create(ctx, px, 4, 4, 0, NULL, &t), WT_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(wt_texture_create(ctx, px, 4, 4, 5, NULL, &t), WT_ERR_INVALID_ARGUMENT);
    wt_texture_params_defaults(&tp);
    tp.levels = 3;
    ck_assert_int_eq(wt_texture_create(ctx, px, 4, 4, 3, &tp, &t), WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "at most 0"));
    tp.levels = WT_LEVELS_MAX;
    tp.wrap = (wt_wrap)5;
    ck_assert_int_eq(wt_texture_create(ctx, px, 4, 4, 3, &tp, &t), WT_ERR_INVALID_ARGUMENT);
    /* policy: non-finite pixels are refused, the message names the first */
    px[(2 * 4 + 3) * 3 + 1] = NAN;
    ck_assert_int_eq(wt_texture_create(ctx, px, 4, 4, 3, NULL, &t), WT_ERR_NON_FINITE);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "(3, 2) channel 1 is NaN"));
    px[(2 * 4 + 3) * 3 + 1] = INFINITY;
    ck_assert_int_eq(wt_texture_create(ctx, px, 4, 4, 3, NULL, &t), WT_ERR_NON_FINITE);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "infinite"));
    px[(2 * 4 + 3) * 3 + 1] = 0.5f;
    ck_assert_int_eq(wt_texture_create(ctx, px, 4, 4, 3, NULL, &t), WT_OK);
    wt_compress_params_defaults(&cp);
    cp.mode = WT_KEEP_FRACTION;
    cp.keep_fraction = 1.5;
    ck_assert_int_eq(wt_texture_compress(ctx, t, &cp, NULL), WT_ERR_INVALID_ARGUMENT);
    cp.keep_fraction = NAN;
    ck_assert_int_eq(wt_texture_compress(ctx, t, &cp, NULL), WT_ERR_INVALID_ARGUMENT);
    cp.mode = WT_KEEP_THRESHOLD;
    cp.threshold = -1;
    ck_assert_int_eq(wt_texture_compress(ctx, t, &cp, NULL), WT_ERR_INVALID_ARGUMENT);
    cp.mode = (wt_compress_mode)42;
    ck_assert_int_eq(wt_texture_compress(ctx, t, &cp, NULL), WT_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(wt_texture_compress(ctx, NULL, &cp, NULL), WT_ERR_NULL);
    ck_assert_int_eq(wt_texture_reconstruct(t, NULL), WT_ERR_NULL);
    ck_assert_int_eq(wt_psnr(px, px, 16, 1.0, NULL), WT_ERR_NULL);
    wt_texture_free(t);
    wt_context_free(ctx);
}
END_TEST

/* The bound that wt_texture_create enforces, for the CLI's --levels check. */
START_TEST(levels_max_follows_the_period)
{
    size_t pw = 0, ph = 0;
    float px[32 * 32];
    wt_texture_params tp;
    wt_texture *t = NULL;
    int i;
    /* 32: 32, 16, 8 split (even, >= 6), 4 does not */
    ck_assert_int_eq(wt_texture_levels_max(32, 32, WT_WRAP_PERIODIC, &pw, &ph), 3);
    ck_assert_uint_eq(pw, 32);
    ck_assert_uint_eq(ph, 32);
    /* mirror: the 64 x 64 extension, one more */
    ck_assert_int_eq(wt_texture_levels_max(32, 32, WT_WRAP_MIRROR, &pw, &ph), 4);
    ck_assert_uint_eq(pw, 64);
    /* 12: 12 and 6 split, 3 does not; the 2-D count is the smaller */
    ck_assert_int_eq(wt_texture_levels_max(32, 12, WT_WRAP_BORDER, NULL, NULL), 2);
    /* clamp: the side plus its 18-texel margin, rounded up to m 2^j with
     * 6 <= m <= 12: 50 -> 56 (7 x 8), 30 -> 32 (8 x 4); 56 gives 4, 32 3 */
    ck_assert_int_eq(wt_texture_levels_max(32, 12, WT_WRAP_CLAMP, &pw, &ph), 3);
    ck_assert_uint_eq(pw, 56);
    ck_assert_uint_eq(ph, 32);
    ck_assert_int_eq(wt_texture_levels_max(512, 1, WT_WRAP_CLAMP, &pw, &ph), 2);
    ck_assert_uint_eq(pw, 576);   /* 530 -> 9 x 64 */
    ck_assert_uint_eq(ph, 20);    /* 19 -> 10 x 2, which gives 2 */
    /* sides that do not halve evenly: 7 -> 4 and 9 -> 5, one level */
    ck_assert_int_eq(wt_texture_levels_max(7, 9, WT_WRAP_BORDER, NULL, NULL), 1);
    ck_assert_int_eq(wt_texture_levels_max(451, 300, WT_WRAP_PERIODIC, NULL, NULL), 6);
    ck_assert_int_eq(wt_texture_levels_max(1, 64, WT_WRAP_PERIODIC, NULL, NULL), 0);
    ck_assert_int_eq(wt_texture_levels_max(7, 9, (wt_wrap)9, NULL, NULL), -1);
    /* the bound is exactly what wt_texture_create takes */
    for (i = 0; i < 32 * 32; i++) px[i] = (float)(i % 7) / 7.0f;
    wt_texture_params_defaults(&tp);
    tp.wrap = WT_WRAP_MIRROR;
    tp.levels = 4;
    ck_assert_int_eq(wt_texture_create(NULL, px, 32, 32, 1, &tp, &t), WT_OK);
    wt_texture_free(t);
    tp.levels = 5;
    ck_assert_int_eq(wt_texture_create(NULL, px, 32, 32, 1, &tp, &t), WT_ERR_INVALID_ARGUMENT);
}
END_TEST

Suite *suite_texture(void)
{
    Suite *s = suite_create("texture");
    TCase *tc = tcase_create("texture");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, reconstruct_every_size_and_wrap);
    tcase_add_test(tc, bands_have_the_level_shapes);
    tcase_add_test(tc, sizes_that_do_not_halve_keep_every_level);
    tcase_add_test(tc, values_beyond_float_after_growth_are_refused);
    tcase_add_test(tc, keep_count_keeps_exactly_the_k_largest);
    tcase_add_test(tc, threshold_and_fraction);
    tcase_add_test(tc, dropped_energy_is_the_error);
    tcase_add_test(tc, psnr_rises_with_budget);
    tcase_add_test(tc, bad_input_is_refused);
    tcase_add_test(tc, levels_max_follows_the_period);
    suite_add_tcase(s, tc);
    return s;
}
