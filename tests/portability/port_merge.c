/* The merge (kernels/merge/merge.cl through lib/merge/merge_opencl.c) against its C
 * references, on random sparse filters over real textures.
 *
 * Host side, once per run: textures from seeded random pixels (some
 * compressed, so that their rows are sparse and some are empty), tiles of
 * random filter representations packed with wt_merge_pack_add, and three
 * C results per tile that must agree exactly:
 *   (1) wt_merge_pack_cpu, the kernel's C reference on the packed data,
 *   (2) wt_crs_merge (lib/merge/merge.c) summed over the bands, the original merge,
 *   (3) an entry-by-entry search for the pairs (no merge walk) for the pair
 *       counts; it also gives sum |terms|, the scale of the tolerances.
 * (1) and (2) add the same products in the same order, so they agree bit
 * for bit.
 * Device side: every tile through wt_cl_merge_start / _finish, two tiles in
 * flight at once (slots 0 and 1), per work-group size, in double (where the
 * device has fp64) and float. */
#include "portability.h"
#include "test_util.h"

#include "texture/crs.h"
#include "merge/merge.h"
#include "merge/merge_tile.h"
#include "methods/wavelet.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Tolerances, per channel of each pixel, against (1):
 * double: the kernel accumulates in double in the order of (1), with fp
 *   contraction off, so it should be bit-identical; 1e-12 * sum |terms|
 *   leaves room only for a device that rounds a product or a sum
 *   differently, not for a wrong term (each term is >= 0.05 * |texel|).
 * float: each product w * t rounds once (1/2 ulp), Kahan summation adds
 *   2 u + O(n u^2) times sum |terms| and the result rounds once more: about
 *   4 u = 2 FLT_EPSILON; 4 FLT_EPSILON doubles that for margin. The absolute
 *   part only keeps the bound positive where every term is 0. */
#define TOL_DOUBLE_REL 1e-12
#define TOL_FLOAT_REL (4.0 * FLT_EPSILON)
#define TOL_FLOAT_ABS 1e-30

typedef struct texture_spec {
    size_t w, h;
    int channels;
    double keep_fraction;   /* 1: every coefficient; less: wt_texture_compress */
    wt_wrap wrap;
    int long_sums;          /* filters of thousands of positive terms (below) */
} texture_spec;

/* 12x12: 2 levels; 24x18: 1 (18 -> 9); 40x24: 3; 7x5: none (only s at level 0);
 * 7x5 mirror: a 14x10 period, 1 level. 63x45 (no level) with long_sums:
 * every filter covers the whole s band with positive weights, 2835 terms of
 * one sign, where plain float summation drifts to about sqrt(n / 3) u
 * = 30 u of sum |terms|, past TOL_FLOAT_REL (8 u); the compensated sum stays
 * near 2 u. So this fixture checks that the compensation works. */
static const texture_spec specs_full[] = {
    { 12, 12, 1, 1.0, WT_WRAP_PERIODIC, 0 },  { 12, 12, 3, 0.15, WT_WRAP_PERIODIC, 0 },
    { 24, 18, 3, 1.0, WT_WRAP_PERIODIC, 0 },  { 24, 18, 4, 0.1, WT_WRAP_PERIODIC, 0 },
    { 40, 24, 1, 0.05, WT_WRAP_PERIODIC, 0 }, { 40, 24, 4, 1.0, WT_WRAP_PERIODIC, 0 },
    { 40, 24, 3, 0.3, WT_WRAP_PERIODIC, 0 },  { 7, 5, 2, 1.0, WT_WRAP_PERIODIC, 0 },
    { 7, 5, 4, 0.5, WT_WRAP_MIRROR, 0 },      { 63, 45, 1, 1.0, WT_WRAP_PERIODIC, 1 },
};
static const texture_spec specs_small[] = {
    { 12, 12, 1, 1.0, WT_WRAP_PERIODIC, 0 }, { 24, 18, 3, 0.1, WT_WRAP_PERIODIC, 0 },
    { 40, 24, 4, 0.3, WT_WRAP_PERIODIC, 0 }, { 7, 5, 4, 1.0, WT_WRAP_PERIODIC, 0 },
    { 7, 5, 2, 0.5, WT_WRAP_MIRROR, 0 },     { 63, 45, 1, 1.0, WT_WRAP_PERIODIC, 1 },
};
/* Pixels per tile: one, an odd count, a power of two, a large odd one. */
static const int32_t tile_sizes_full[] = { 1, 7, 64, 333 };
static const int32_t tile_sizes_small[] = { 1, 7, 64 };
static const int32_t tile_sizes_long[] = { 3, 16 };
#define MAX_TILES 4

typedef struct merge_tile {
    int32_t n;
    wt_merge_pack pack;
    int32_t *pix;          /* 2 per pixel: segment range in pack */
    double *ref_sums;      /* 4 per pixel: (1) */
    int32_t *ref_pairs;
    double *abs_terms;     /* 4 per pixel: sum |filter * texel| over the pairs */
} merge_tile;

/* What the tiles cover, for the host summary line. */
typedef struct tile_coverage {
    long pixels, empty_pixels, segments, single_entry, outside_rows, missing_bands, pairs;
} tile_coverage;

struct port_merge_fixture {
    char label[80];
    int long_sums;
    wt_texture *tex;
    wt_texture_info info;
    merge_tile tiles[MAX_TILES];
    int ntiles;
};

static int32_t rand_int(uint64_t *rng, int32_t lo, int32_t hi)   /* in [lo, hi] */
{
    return lo + (int32_t)(tu_rand(rng) * (double)(hi - lo + 1));
}

/* Non-zero (wt_crs_build stores non-zeros only), either sign. */
static float rand_weight(uint64_t *rng)
{
    float v = (float)(0.05 + 0.95 * tu_rand(rng));
    return tu_rand(rng) < 0.5 ? -v : v;
}

/* One band of a filter: a random window of the level's grid (gw x gh),
 * usually small as real filters are, in one of four fill styles, built
 * with wt_crs_build. tb is the texture's band (NULL where it has none). */
static wt_status random_band(uint64_t *rng, const wt_crs *tb, int32_t gw, int32_t gh,
                             float *scratch, wt_crs *out)
{
    int32_t wh = rand_int(rng, 1, gh < 8 ? gh : 8), ww = rand_int(rng, 1, gw < 12 ? gw : 12);
    int32_t r0 = rand_int(rng, 0, gh - wh), c0 = rand_int(rng, 0, gw - ww), r, c;
    int style = rand_int(rng, 0, 3);

    /* Sometimes only rows the texture band does not store: they must add
     * nothing (the kernel's row range test). */
    if (tb && tb->nnz > 0 && tu_rand(rng) < 0.25) {
        if (tb->start_row > 0) {
            r0 = 0;
            wh = tb->start_row < wh ? tb->start_row : wh;
        } else if (tb->end_row < gh - 1) {
            r0 = tb->end_row + 1;
            wh = gh - r0 < wh ? gh - r0 : wh;
        }
    }
    memset(scratch, 0, (size_t)gw * (size_t)gh * sizeof *scratch);
    switch (style) {
    case 0:   /* dense window */
        for (r = r0; r < r0 + wh; r++)
            for (c = c0; c < c0 + ww; c++)
                scratch[(size_t)r * (size_t)gw + (size_t)c] = rand_weight(rng);
        break;
    case 1:   /* sparse: empty rows inside the window */
        for (r = r0; r < r0 + wh; r++)
            for (c = c0; c < c0 + ww; c++)
                if (tu_rand(rng) < 0.3)
                    scratch[(size_t)r * (size_t)gw + (size_t)c] = rand_weight(rng);
        break;
    case 2:   /* single-entry rows, some rows empty */
        for (r = r0; r < r0 + wh; r++)
            if (tu_rand(rng) < 0.7)
                scratch[(size_t)r * (size_t)gw + (size_t)rand_int(rng, c0, c0 + ww - 1)] =
                    rand_weight(rng);
        break;
    default:  /* one entry in all */
        scratch[(size_t)rand_int(rng, r0, r0 + wh - 1) * (size_t)gw +
                (size_t)rand_int(rng, c0, c0 + ww - 1)] = rand_weight(rng);
        break;
    }
    /* The whole grid as the window, so rows and columns are the grid's. */
    return wt_crs_build(out, scratch, (size_t)gw * (size_t)gh, 1, (size_t)gw, 0, 0, gh, gw, NULL);
}

static void rep_free(wt_filter_rep *rep)
{
    int j, b;
    for (j = 0; j <= WT_MAX_LEVELS; j++)
        for (b = 0; b < 4; b++)
            wt_crs_free(&rep->bands[j][b]);
}

/* A random filter over the texture's bands: some pixels have no entries at
 * all, some bands are empty, and now and then a band the texture lacks
 * (s below the coarsest level, details at level 0) holds entries, which
 * every merge must ignore. */
static wt_status random_rep(uint64_t *rng, const wt_texture *tex, const wt_texture_info *info,
                            float *scratch, wt_filter_rep *rep)
{
    int j, b;
    memset(rep, 0, sizeof *rep);
    rep->levels = info->levels;
    for (j = 0; j <= WT_MAX_LEVELS; j++)
        for (b = 0; b < 4; b++)
            rep->bands[j][b].end_row = -1;
    if (tu_rand(rng) < 0.1)
        return WT_OK;
    for (j = 0; j <= info->levels; j++)
        for (b = 0; b < 4; b++) {
            const wt_crs *tb = wt_texture_band(tex, j, (wt_subband)b);
            int32_t gw = (int32_t)(info->period_w >> j), gh = (int32_t)(info->period_h >> j);
            wt_status st;
            if (tb ? tu_rand(rng) < 0.25 : tu_rand(rng) >= 0.05)
                continue;
            st = random_band(rng, tb, gw, gh, scratch, &rep->bands[j][b]);
            if (st != WT_OK)
                return st;
        }
    return WT_OK;
}

/* long_sums: the coarsest s band in full, positive weights (see specs_full). */
static wt_status long_rep(uint64_t *rng, const wt_texture_info *info, float *scratch,
                          wt_filter_rep *rep)
{
    int32_t gw = (int32_t)(info->period_w >> info->levels);
    int32_t gh = (int32_t)(info->period_h >> info->levels);
    size_t i;
    int j, b;
    memset(rep, 0, sizeof *rep);
    rep->levels = info->levels;
    for (j = 0; j <= WT_MAX_LEVELS; j++)
        for (b = 0; b < 4; b++)
            rep->bands[j][b].end_row = -1;
    for (i = 0; i < (size_t)gw * (size_t)gh; i++)
        scratch[i] = (float)(0.05 + 0.95 * tu_rand(rng));
    return wt_crs_build(&rep->bands[info->levels][WT_SUBBAND_S], scratch,
                        (size_t)gw * (size_t)gh, 1, (size_t)gw, 0, 0, gh, gw, NULL);
}

/* (3): for every filter entry, a binary search for the texel at the same
 * position; counts the pairs and adds |filter * texel| per channel. */
static void search_terms(const wt_crs *f, const wt_crs *t, double *abs_sum, int32_t *pairs)
{
    int32_t row, e, c;
    if (!t || t->nnz == 0 || f->nnz == 0)
        return;
    for (row = f->start_row; row <= f->end_row; row++) {
        int32_t t_end;
        if (row < t->start_row || row > t->end_row)
            continue;
        t_end = t->row_ptr[row - t->start_row + 1];
        for (e = f->row_ptr[row - f->start_row]; e < f->row_ptr[row - f->start_row + 1]; e++) {
            int32_t k = wt_crs_row_lower_bound(t, row, f->col_ind[e]);
            if (k >= t_end || t->col_ind[k] != f->col_ind[e])
                continue;
            (*pairs)++;
            for (c = 0; c < t->channels; c++)
                abs_sum[c] += fabs((double)f->vals[e] *
                                   (double)t->vals[(size_t)k * (size_t)t->channels + (size_t)c]);
        }
    }
}

static void tile_free(merge_tile *t)
{
    wt_merge_pack_free(&t->pack);
    free(t->pix);
    free(t->ref_sums);
    free(t->ref_pairs);
    free(t->abs_terms);
    memset(t, 0, sizeof *t);
}

static void count_coverage(const port_merge_fixture *fx, const merge_tile *t, tile_coverage *cov)
{
    int32_t p, s;
    for (p = 0; p < t->n; p++) {
        cov->pixels++;
        cov->empty_pixels += t->pix[2 * p] == t->pix[2 * p + 1];
        cov->pairs += t->ref_pairs[p];
        for (s = t->pix[2 * p]; s < t->pix[2 * p + 1]; s++) {
            const int32_t *sg = t->pack.segs + 4 * (size_t)s;
            const wt_crs *tb = wt_texture_band(fx->tex, sg[0] / 4, (wt_subband)(sg[0] % 4));
            cov->segments++;
            cov->single_entry += sg[3] - sg[2] == 1;
            if (!tb || tb->nnz == 0)
                cov->missing_bands++;
            else if (sg[1] < tb->start_row || sg[1] > tb->end_row)
                cov->outside_rows++;
        }
    }
}

/* Builds tile t of n random pixels and checks (1) against (2) and (3);
 * 0 when it could not be built. */
static int tile_build(uint64_t *rng, const port_merge_fixture *fx, int32_t n, float *scratch,
                      merge_tile *t, port_tally *host, tile_coverage *cov)
{
    double *crs_sums = calloc(4 * (size_t)n, sizeof *crs_sums);
    int32_t *crs_pairs = calloc((size_t)n, sizeof *crs_pairs);
    int32_t *search_pairs = calloc((size_t)n, sizeof *search_pairs);
    int32_t p, bad_sums = 0, bad_pairs = 0, first_bad = -1, c;
    double max_diff = 0;
    int built = 0;

    memset(t, 0, sizeof *t);
    t->n = n;
    t->pix = calloc(2 * (size_t)n, sizeof *t->pix);   /* calloc: quiets -Wmaybe-uninitialized */
    t->ref_sums = malloc(4 * (size_t)n * sizeof *t->ref_sums);
    t->ref_pairs = malloc((size_t)n * sizeof *t->ref_pairs);
    t->abs_terms = calloc(4 * (size_t)n, sizeof *t->abs_terms);
    if (!crs_sums || !crs_pairs || !search_pairs || !t->pix || !t->ref_sums || !t->ref_pairs ||
        !t->abs_terms) {
        port_case(host, 0, 0, "%s, %d pixels: out of memory", fx->label, n);
        goto done;
    }
    for (p = 0; p < n; p++) {
        wt_filter_rep rep;
        wt_status st = fx->long_sums ? long_rep(rng, &fx->info, scratch, &rep)
                                     : random_rep(rng, fx->tex, &fx->info, scratch, &rep);
        int j, b;
        if (st == WT_OK)
            st = wt_merge_pack_add(&t->pack, &rep, &t->pix[2 * p], &t->pix[2 * p + 1]);
        if (st != WT_OK) {
            rep_free(&rep);
            port_case(host, 0, 0, "%s, %d pixels: building the filters: %s", fx->label, n,
                      wt_status_name(st));
            goto done;
        }
        for (j = 0; j <= rep.levels; j++)
            for (b = 0; b < 4; b++) {
                const wt_crs *tb = wt_texture_band(fx->tex, j, (wt_subband)b);
                if (!tb)
                    continue;
                crs_pairs[p] += (int32_t)wt_crs_merge(&rep.bands[j][b], tb, crs_sums + 4 * p);
                search_terms(&rep.bands[j][b], tb, t->abs_terms + 4 * p, &search_pairs[p]);
            }
        rep_free(&rep);
    }
    wt_merge_pack_cpu(&t->pack, t->pix, n, fx->tex, t->ref_sums, t->ref_pairs);
    built = 1;
    count_coverage(fx, t, cov);
    for (p = 0; p < n; p++) {
        int sums_differ = 0;
        for (c = 0; c < 4; c++) {
            double d = fabs(t->ref_sums[4 * p + c] - crs_sums[4 * p + c]);
            /* Exactly equal: the same products added in the same order. */
            if (t->ref_sums[4 * p + c] != crs_sums[4 * p + c])
                sums_differ = 1;
            if (d > max_diff || d != d)
                max_diff = d;
        }
        bad_sums += sums_differ;
        if (t->ref_pairs[p] != crs_pairs[p] || t->ref_pairs[p] != search_pairs[p])
            bad_pairs++;
        if ((sums_differ || t->ref_pairs[p] != crs_pairs[p] ||
             t->ref_pairs[p] != search_pairs[p]) && first_bad < 0)
            first_bad = p;
    }
    if (bad_sums == 0 && bad_pairs == 0)
        port_case(host, 1, max_diff, "%s", fx->label);
    else
        port_case(host, 0, max_diff,
                  "%s, %d pixels: packed C merge differs from wt_crs_merge: %d pixels' sums, %d "
                  "pixels' pairs (first pixel %d: pairs packed %d, per band %d, searched %d; "
                  "sum[0] %.17g vs %.17g)",
                  fx->label, n, bad_sums, bad_pairs, first_bad, t->ref_pairs[first_bad],
                  crs_pairs[first_bad], search_pairs[first_bad], t->ref_sums[4 * first_bad],
                  crs_sums[4 * first_bad]);
done:
    free(crs_sums);
    free(crs_pairs);
    free(search_pairs);
    return built;
}

static wt_status texture_build(const texture_spec *spec, uint64_t seed, port_merge_fixture *fx)
{
    size_t n = spec->w * spec->h * (size_t)spec->channels;
    float *pixels = malloc(n * sizeof *pixels);
    wt_texture_params params;
    wt_status st;
    if (!pixels)
        return WT_ERR_OUT_OF_MEMORY;
    tu_fill_f(pixels, n, seed);
    wt_texture_params_defaults(&params);
    params.wrap = spec->wrap;
    st = wt_texture_create(NULL, pixels, spec->w, spec->h, spec->channels, &params, &fx->tex);
    free(pixels);
    if (st == WT_OK && spec->keep_fraction < 1.0) {
        wt_compress_params cp;
        wt_compress_params_defaults(&cp);
        cp.mode = WT_KEEP_FRACTION;
        cp.keep_fraction = spec->keep_fraction;
        st = wt_texture_compress(NULL, fx->tex, &cp, NULL);
    }
    if (st == WT_OK)
        st = wt_texture_get_info(fx->tex, &fx->info);
    fx->long_sums = spec->long_sums;
    snprintf(fx->label, sizeof fx->label, "%zux%zu x%d%s keep %.2g (%d levels)%s", spec->w,
             spec->h, spec->channels, spec->wrap == WT_WRAP_MIRROR ? " mirror" : "",
             spec->keep_fraction, st == WT_OK ? fx->info.levels : -1,
             spec->long_sums ? " long sums" : "");
    return st;
}

port_merge_fixture *port_merge_fixtures(int small, int *count)
{
    const texture_spec *specs = small ? specs_small : specs_full;
    int nspecs = small ? (int)(sizeof specs_small / sizeof *specs_small)
                       : (int)(sizeof specs_full / sizeof *specs_full);
    const int32_t *tile_sizes = small ? tile_sizes_small : tile_sizes_full;
    int ntiles = small ? (int)(sizeof tile_sizes_small / sizeof *tile_sizes_small)
                       : (int)(sizeof tile_sizes_full / sizeof *tile_sizes_full);
    int nlong = (int)(sizeof tile_sizes_long / sizeof *tile_sizes_long);
    port_merge_fixture *fx = calloc((size_t)nspecs, sizeof *fx);
    uint64_t rng = 0x5EED0F11u;
    float *scratch = NULL;
    size_t scratch_cap = 0;
    tile_coverage cov = { 0, 0, 0, 0, 0, 0, 0 };
    char extra[320];
    port_tally host;
    int i, k;

    port_tally_init(&host, "host merge C reference: packed (wt_merge_pack_cpu) vs wt_crs_merge");
    *count = 0;
    if (!fx) {
        port_case(&host, 0, 0, "out of memory");
        port_summary(&host, NULL, 0, NULL);
        return NULL;
    }
    for (i = 0; i < nspecs; i++) {
        wt_status st = texture_build(&specs[i], (uint64_t)(1000 + i), &fx[i]);
        size_t need;
        if (st != WT_OK) {
            port_case(&host, 0, 0, "%s: texture: %s", fx[i].label, wt_status_name(st));
            wt_texture_free(fx[i].tex);
            fx[i].tex = NULL;   /* skipped on the devices */
            continue;
        }
        need = fx[i].info.period_w * fx[i].info.period_h;
        if (need > scratch_cap) {
            float *s = realloc(scratch, need * sizeof *s);
            if (!s) {
                port_case(&host, 0, 0, "%s: out of memory", fx[i].label);
                continue;
            }
            scratch = s;
            scratch_cap = need;
        }
        for (k = 0; k < (fx[i].long_sums ? nlong : ntiles); k++) {
            int32_t n = fx[i].long_sums ? tile_sizes_long[k] : tile_sizes[k];
            /* A tile that failed to build stays off the device. */
            if (!tile_build(&rng, &fx[i], n, scratch, &fx[i].tiles[k], &host, &cov)) {
                tile_free(&fx[i].tiles[k]);
                break;
            }
            fx[i].ntiles = k + 1;
        }
    }
    free(scratch);
    *count = nspecs;
    snprintf(extra, sizeof extra,
             ", pairs also by search; %d textures, %ld pixels (%ld without entries), %ld "
             "filter rows (%ld single-entry, %ld outside the texture band's rows, %ld in bands "
             "the texture lacks), %ld pairs",
             nspecs, cov.pixels, cov.empty_pixels, cov.segments, cov.single_entry,
             cov.outside_rows, cov.missing_bands, cov.pairs);
    port_summary(&host, "|packed - per band|", 0, extra);
    return fx;
}

void port_merge_fixtures_free(port_merge_fixture *fx, int count)
{
    int i, k;
    if (!fx)
        return;
    for (i = 0; i < count; i++) {
        for (k = 0; k < fx[i].ntiles; k++)
            tile_free(&fx[i].tiles[k]);
        wt_texture_free(fx[i].tex);
    }
    free(fx);
}

/* ---- Device side. */

/* A copy of a tile's packed arrays, handed to wt_cl_merge_start and then
 * overwritten: the start copies them at once (lib/merge/merge_tile.h), so the
 * device must not see the garbage. */
typedef struct tile_copy {
    wt_merge_pack pack;
    int32_t *pix;
} tile_copy;

static int tile_copy_make(const merge_tile *t, tile_copy *cp)
{
    const wt_merge_pack *src = &t->pack;
    memset(cp, 0, sizeof *cp);
    cp->pack.segs = malloc((src->nseg ? src->nseg : 1) * 4 * sizeof *cp->pack.segs);
    cp->pack.col = malloc((src->nent ? src->nent : 1) * sizeof *cp->pack.col);
    cp->pack.val = malloc((src->nent ? src->nent : 1) * sizeof *cp->pack.val);
    cp->pix = malloc(2 * (size_t)t->n * sizeof *cp->pix);
    if (!cp->pack.segs || !cp->pack.col || !cp->pack.val || !cp->pix)
        return 0;
    if (src->nseg)
        memcpy(cp->pack.segs, src->segs, src->nseg * 4 * sizeof *cp->pack.segs);
    if (src->nent) {
        memcpy(cp->pack.col, src->col, src->nent * sizeof *cp->pack.col);
        memcpy(cp->pack.val, src->val, src->nent * sizeof *cp->pack.val);
    }
    memcpy(cp->pix, t->pix, 2 * (size_t)t->n * sizeof *cp->pix);
    cp->pack.nseg = cp->pack.cap_seg = src->nseg;
    cp->pack.nent = cp->pack.cap_ent = src->nent;
    return 1;
}

static void tile_copy_scramble(const merge_tile *t, tile_copy *cp)
{
    memset(cp->pack.segs, 0xA5, (cp->pack.nseg ? cp->pack.nseg : 1) * 4 * sizeof *cp->pack.segs);
    memset(cp->pack.col, 0xA5, (cp->pack.nent ? cp->pack.nent : 1) * sizeof *cp->pack.col);
    memset(cp->pack.val, 0xA5, (cp->pack.nent ? cp->pack.nent : 1) * sizeof *cp->pack.val);
    memset(cp->pix, 0xA5, 2 * (size_t)t->n * sizeof *cp->pix);
}

static void tile_copy_free(tile_copy *cp)
{
    wt_merge_pack_free(&cp->pack);
    free(cp->pix);
    cp->pix = NULL;
}

/* Device sums and pairs of one tile against (1). */
static void tile_compare(const port_merge_fixture *fx, const merge_tile *t, const port_wg *wg,
                         wt_precision used, int slot, const double *sums, const int32_t *pairs,
                         port_tally *tally)
{
    double worst = 0, fail_dev = 0, fail_ref = 0, fail_bound = 0;
    int32_t p, bad_pairs = 0, bad_sums = 0, fail_p = -1, fail_c = -1, fail_pair = -1;
    int c;
    for (p = 0; p < t->n; p++) {
        if (pairs[p] != t->ref_pairs[p] && bad_pairs++ == 0)
            fail_pair = p;
        for (c = 0; c < 4; c++) {
            double ref = t->ref_sums[4 * p + c], dev = sums[4 * p + c];
            double scale = t->abs_terms[4 * p + c], diff = fabs(dev - ref);
            double bound = used == WT_PRECISION_DOUBLE ? TOL_DOUBLE_REL * scale
                                                       : TOL_FLOAT_REL * scale + TOL_FLOAT_ABS;
            /* Relative to sum |terms| (channels past the texture's: 0, so
             * any difference is infinite). */
            double err = diff == 0 ? 0 : scale > 0 && diff == diff ? diff / scale : HUGE_VAL;
            if (err > worst)
                worst = err;
            if (!(diff <= bound) && bad_sums++ == 0) {   /* NaN fails too */
                fail_p = p;
                fail_c = c;
                fail_dev = dev;
                fail_ref = ref;
                fail_bound = bound;
            }
        }
    }
    if (bad_pairs == 0 && bad_sums == 0) {
        port_case(tally, 1, worst, "%s", fx->label);
        return;
    }
    if (bad_sums)
        port_case(tally, 0, worst,
                  "%s, %d pixels, wg %zux%zu, slot %d: %d sums out of bounds, first pixel %d "
                  "channel %d: device %.17g, C %.17g, bound %.3g; %d pixels with wrong pairs",
                  fx->label, t->n, wg->x, wg->y, slot, bad_sums, fail_p, fail_c, fail_dev,
                  fail_ref, fail_bound, bad_pairs);
    else
        port_case(tally, 0, worst,
                  "%s, %d pixels, wg %zux%zu, slot %d: %d pixels with wrong pairs, first pixel "
                  "%d: device %d, C %d", fx->label, t->n, wg->x, wg->y, slot, bad_pairs,
                  fail_pair, pairs[fail_pair], t->ref_pairs[fail_pair]);
}

/* Every tile of one fixture on one context: two at a time, tile k in slot
 * (k & 1), both started before either finishes; the finishing order
 * alternates between pairs. */
static void merge_fixture_on(const port_device *d, const port_merge_fixture *fx,
                             wt_precision prec, const port_wg *wg, port_tally *tally,
                             wt_cl_merge_times *times)
{
    wt_context *ctx = port_open(d, wg, tally);
    wt_precision used = prec, expect;
    wt_cl_merge *m = NULL;
    wt_status st;
    int k;

    if (!ctx)
        return;
    st = wt_cl_merge_create(ctx, fx->tex, prec, &m, &used);
    if (st != WT_OK) {
        port_case(tally, 0, 0, "%s, wg %zux%zu: wt_cl_merge_create: %s: %s", fx->label, wg->x,
                  wg->y, wt_status_name(st), wt_context_errmsg(ctx));
        wt_context_free(ctx);
        return;
    }
    expect = prec == WT_PRECISION_DOUBLE && d->info->has_fp64 ? WT_PRECISION_DOUBLE
                                                              : WT_PRECISION_FLOAT;
    if (used != expect)
        port_case(tally, 0, 0, "%s: asked for %s, got %s accumulators (expected %s)", fx->label,
                  port_precision_name(prec), port_precision_name(used),
                  port_precision_name(expect));

    /* n = 0 starts nothing; finishing the idle slot leaves the outputs alone. */
    {
        double sentinel[4] = { 42, 42, 42, 42 };
        int32_t pairs_sentinel = 42, none[2] = { 0, 0 };
        st = wt_cl_merge_start(m, 0, &fx->tiles[0].pack, none, 0);
        if (st == WT_OK)
            st = wt_cl_merge_finish(m, 0, sentinel, &pairs_sentinel, NULL);
        port_case(tally, st == WT_OK && sentinel[0] == 42 && pairs_sentinel == 42, 0,
                  "%s: an empty tile: %s, outputs %s", fx->label, wt_status_name(st),
                  sentinel[0] == 42 && pairs_sentinel == 42 ? "untouched" : "overwritten");
    }

    for (k = 0; k < fx->ntiles; k += 2) {
        const merge_tile *tile[2];
        tile_copy copy[2];
        double *sums[2] = { NULL, NULL };
        int32_t *pairs[2] = { NULL, NULL };
        int started[2] = { 0, 0 }, s, order;

        memset(copy, 0, sizeof copy);
        tile[0] = &fx->tiles[k];
        tile[1] = k + 1 < fx->ntiles ? &fx->tiles[k + 1] : NULL;
        for (s = 0; s < 2; s++) {
            size_t i;
            if (!tile[s])
                continue;
            sums[s] = malloc(4 * (size_t)tile[s]->n * sizeof *sums[s]);
            pairs[s] = malloc((size_t)tile[s]->n * sizeof *pairs[s]);
            if (!sums[s] || !pairs[s] || !tile_copy_make(tile[s], &copy[s])) {
                port_case(tally, 0, 0, "%s: out of memory", fx->label);
                break;
            }
            /* NaN and -1: whatever the device leaves unwritten fails. */
            for (i = 0; i < 4 * (size_t)tile[s]->n; i++)
                sums[s][i] = NAN;
            for (i = 0; i < (size_t)tile[s]->n; i++)
                pairs[s][i] = -1;
            st = wt_cl_merge_start(m, s, &copy[s].pack, copy[s].pix, tile[s]->n);
            if (st != WT_OK) {
                port_case(tally, 0, 0, "%s, %d pixels, wg %zux%zu: wt_cl_merge_start(slot %d): "
                          "%s: %s", fx->label, tile[s]->n, wg->x, wg->y, s, wt_status_name(st),
                          wt_context_errmsg(ctx));
                break;
            }
            started[s] = 1;
            tile_copy_scramble(tile[s], &copy[s]);
        }
        /* A slot in flight refuses another start (no OpenCL call is made). */
        if (k == 0 && started[0]) {
            st = wt_cl_merge_start(m, 0, &fx->tiles[0].pack, fx->tiles[0].pix, fx->tiles[0].n);
            port_case(tally, st == WT_ERR_INVALID_ARGUMENT, 0,
                      "%s: a second start on a busy slot gave %s, not ERR_INVALID_ARGUMENT",
                      fx->label, wt_status_name(st));
        }
        for (order = 0; order < 2; order++) {
            /* Pairs 0, 2, ...: slot 0 first; pairs 1, 3, ...: slot 1 first. */
            s = (k / 2) % 2 ? 1 - order : order;
            if (!started[s])
                continue;
            st = wt_cl_merge_finish(m, s, sums[s], pairs[s], times);
            if (st != WT_OK)
                port_case(tally, 0, 0, "%s, %d pixels, wg %zux%zu: wt_cl_merge_finish(slot %d): "
                          "%s: %s", fx->label, tile[s]->n, wg->x, wg->y, s, wt_status_name(st),
                          wt_context_errmsg(ctx));
            else
                tile_compare(fx, tile[s], wg, used, s, sums[s], pairs[s], tally);
        }
        for (s = 0; s < 2; s++) {
            tile_copy_free(&copy[s]);
            free(sums[s]);
            free(pairs[s]);
        }
    }
    wt_cl_merge_free(m);
    wt_context_free(ctx);
}

void port_merge(const port_device *d, const port_merge_fixture *fx, int count)
{
    int p;
    for (p = 1; p >= 0; p--) {
        wt_precision prec = p ? WT_PRECISION_DOUBLE : WT_PRECISION_FLOAT;
        wt_cl_merge_times times = { 0, 0 };
        port_tally tally;
        char extra[128];
        size_t g;
        int i;

        port_tally_init(&tally, "device [%d] merge %s", d->index, port_precision_name(prec));
        if (prec == WT_PRECISION_DOUBLE && !d->info->has_fp64) {
            /* Double falls back to compensated float there (lib/merge/merge_tile.h):
             * the float line covers that kernel. Check only the fallback. */
            port_tally fallback;
            static const port_wg runtime_wg = { 0, 0 };
            port_tally_init(&fallback, "device [%d] merge double fallback", d->index);
            if (count > 0 && fx[0].tex) {
                wt_context *ctx = port_open(d, &runtime_wg, &fallback);
                wt_cl_merge *m = NULL;
                wt_precision used = WT_PRECISION_DOUBLE;
                wt_status st = ctx ? wt_cl_merge_create(ctx, fx[0].tex, prec, &m, &used)
                                   : WT_ERR_CL;
                if (ctx)
                    port_case(&fallback, st == WT_OK && used == WT_PRECISION_FLOAT, 0,
                              "wt_cl_merge_create(double): %s, used %s", wt_status_name(st),
                              port_precision_name(used));
                wt_cl_merge_free(m);
                wt_context_free(ctx);
            }
            port_summary(&fallback, NULL, 0, ", float accumulators expected");
            port_skipped(&tally, "no fp64");
            continue;
        }
        for (g = 0; g < d->nwgs; g++)
            for (i = 0; i < count; i++)
                if (fx[i].tex)
                    merge_fixture_on(d, &fx[i], prec, &d->wgs[g], &tally, &times);
        snprintf(extra, sizeof extra, ", kernel %.1f ms, transfers %.1f ms",
                 1e3 * times.kernel_seconds, 1e3 * times.transfer_seconds);
        port_summary(&tally, "|device - C| / sum|terms|",
                     prec == WT_PRECISION_DOUBLE ? TOL_DOUBLE_REL : TOL_FLOAT_REL, extra);
    }
}
