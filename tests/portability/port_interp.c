/* The interp method's kernels (kernels/methods/interp.cl through lib/methods/interp_opencl.c)
 * against their C references, on random scenes: textures of 1 to 4
 * channels in every wrap (odd sizes among them), random homographies and
 * every built-in filter.
 *
 * Host side, once per run, per scene (wt_scene_init builds the pyramid):
 *   merge: the representations the C path builds for the scene's pixels
 *     (details included, max_depth 8) and random synthetic ones (rows and
 *     columns far outside the texture, every level), packed into tiles with
 *     wt_interp_pack_add; wt_interp_pack_cpu on the packed data must equal
 *     wt_interp_merge on the representations bit for bit (the same products
 *     in the same order);
 *   sample: per pixel the C path with max_depth = 0 (wt_warp_pixel): the
 *     near sums and weight, the level, samples and non-zero samples, and
 *     whether the pixel has any sky or far part.
 * Device side, per device, precision and work-group size: every merge tile
 * and every scene's pixels in tiles of several sizes, two in flight at once
 * (slots 0 and 1).
 *
 * Tolerances, per channel, relative to the sum over the pixel of |terms|
 * (|filter value * pyramid value|; for the weight, sum |filter value|):
 *   merge double: the kernel adds the C merge's products in its order with
 *     contraction off: 1e-12 leaves room only for a device that rounds a
 *     product differently, not for a wrong term;
 *   merge float: the filter value and the pyramid value each round to float
 *     (1/2 ulp), the product rounds (1/2 ulp), compensated summation adds
 *     about 2 u of sum |terms| and the result rounds once more: 4 u = 2
 *     FLT_EPSILON; 4 FLT_EPSILON for margin;
 *   sample double: the geometry is the C code's operations in its order, so
 *     the samples and the sides of the filter's edges they fall on are the
 *     same; F differs by the last bits of exp, sin and cos (OpenCL allows 3
 *     to 4 ulp in double): 5 ulp of each term is 1.1e-15; 1e-12 for margin;
 *   sample float: F in float (the offsets from the pixel centre come exactly
 *     enough from the double-float geometry, then round: the exponent of
 *     the gaussian, up to 8 at its truncation, carries ~2 ulp of it, exp
 *     itself 3 ulp; lanczos' and the raised cosine's arguments up to 3 pi
 *     likewise), pyramid values in float, compensated sums: about 1e-6 of
 *     sum |terms| at worst; 1e-5 for margin.
 * The levels must be the C path's exactly (the kernel flags what it cannot
 * decide like the C path); in double the samples taken and the non-zero
 * ones too (float widens the rows' cuts, so it takes at least as many, and
 * a continuous filter's value next to its radius may round to 0 there). A
 * pixel the device does not flag must have no sky or far part in the C
 * path and a non-zero weight. */
#include "portability.h"
#include "test_util.h"

#include "methods/interp.h"
#include "methods/interp_opencl.h"
#include "texture/pyramid.h"
#include "scene/scene.h"
#include "warp/warp.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TOL_MERGE_DOUBLE 1e-12
#define TOL_MERGE_FLOAT (4.0 * FLT_EPSILON)
#define TOL_SAMPLE_DOUBLE 1e-12
#define TOL_SAMPLE_FLOAT 1e-5
/* Keeps a bound positive where every term is 0. */
#define TOL_ABS 1e-30

typedef struct scene_spec {
    size_t w, h;
    int channels;
    wt_wrap wrap;
    int kind;            /* wt_filter_kind */
    int mapping;         /* below */
    size_t out_w, out_h;
    int d6;              /* the D6 texel model (periodic and mirror) */
} scene_spec;

/* Mappings: 0 a plane to the horizon (sky, far and near pixels), 1 a
 * rotated minification, 2 a magnification with a shear, 3 a random mild
 * perspective, 4 a plane seen at a grazing angle (strong anisotropy). */
#define NMAPPINGS 5

static const scene_spec specs_full[] = {
    { 33, 17, 1, WT_WRAP_PERIODIC, WT_FILTER_GAUSSIAN, 0, 24, 20, 0 },
    { 33, 17, 3, WT_WRAP_MIRROR, WT_FILTER_BOX, 1, 17, 13, 0 },
    { 1, 9, 2, WT_WRAP_PERIODIC, WT_FILTER_TENT, 2, 11, 9, 0 },
    { 1, 9, 4, WT_WRAP_CLAMP, WT_FILTER_RAISED_COSINE, 1, 9, 7, 0 },
    { 40, 24, 4, WT_WRAP_BORDER, WT_FILTER_MITCHELL, 3, 21, 16, 0 },
    { 64, 48, 3, WT_WRAP_CLAMP, WT_FILTER_LANCZOS3, 0, 24, 20, 0 },
    { 64, 48, 2, WT_WRAP_BORDER, WT_FILTER_DISC, 4, 20, 16, 0 },
    { 32, 32, 1, WT_WRAP_MIRROR, WT_FILTER_GAUSSIAN, 4, 24, 16, 0 },
    { 48, 32, 1, WT_WRAP_PERIODIC, WT_FILTER_BOX, 0, 32, 24, 0 },
    { 17, 33, 2, WT_WRAP_CLAMP, WT_FILTER_DISC, 3, 15, 15, 0 },
    { 24, 18, 3, WT_WRAP_PERIODIC, WT_FILTER_BOX, 2, 13, 11, 1 },
    { 20, 12, 1, WT_WRAP_MIRROR, WT_FILTER_MITCHELL, 0, 16, 14, 1 },
};
static const scene_spec specs_small[] = {
    { 33, 17, 1, WT_WRAP_PERIODIC, WT_FILTER_GAUSSIAN, 0, 12, 10, 0 },
    { 33, 17, 3, WT_WRAP_MIRROR, WT_FILTER_BOX, 1, 9, 7, 0 },
    { 1, 9, 4, WT_WRAP_CLAMP, WT_FILTER_RAISED_COSINE, 2, 7, 5, 0 },
    { 40, 24, 2, WT_WRAP_BORDER, WT_FILTER_LANCZOS3, 3, 9, 8, 0 },
    { 32, 32, 1, WT_WRAP_PERIODIC, WT_FILTER_DISC, 4, 10, 8, 0 },
    { 24, 18, 3, WT_WRAP_PERIODIC, WT_FILTER_BOX, 2, 7, 6, 1 },
};
/* Pixels per merge tile, and per sampling launch (the rest of the scene in
 * the last). */
static const int32_t merge_tiles_full[] = { 1, 7, 64, 333 };
static const int32_t merge_tiles_small[] = { 1, 7, 24 };
#define MAX_TILES 4

typedef struct interp_tile {
    int32_t n;
    wt_interp_pack pack;
    int32_t *pix;           /* 2 per pixel */
    double *ref_sums;       /* 4 per pixel: wt_interp_pack_cpu */
    int32_t *ref_pairs;
    double *abs_terms;      /* 4 per pixel */
} interp_tile;

struct port_interp_fixture {
    char label[160];
    wt_texture *tex;
    wt_scene sc;
    int can_sample;
    size_t npix;
    /* sampling reference, per pixel */
    double *ref_sum, *ref_w, *abs_sum, *abs_w;
    double *ref_val;        /* 4 per pixel: the value, for pixels without a near part */
    int32_t *ref_level, *ref_samples, *ref_coefs;   /* level: jx | jy << 16 */
    unsigned char *eligible;   /* 1: wholly near, 2: no near part, 3: wholly near without
                                  weight (the nearest texel), 0: the rest */
    interp_tile tiles[MAX_TILES];
    int ntiles;
};

static const char *wrap_name(wt_wrap w)
{
    static const char *const n[] = { "periodic", "mirror", "clamp", "border" };
    return n[w];
}

/* sum |val * g| per channel and sum |val| over a representation. */
static void rep_abs(const wt_interp_rep *rep, const wt_scene *sc, double abs_sum[4],
                    double *abs_w)
{
    const wt_pyramid *pyr = sc->pyramid;
    const int nc = pyr->channels, clamp = pyr->wrap == WT_WRAP_CLAMP;
    size_t s;
    int32_t e;
    int c;
    for (s = 0; s < rep->nseg; s++) {
        const wt_interp_seg *sg = &rep->seg[s];
        const wt_pyr_level *l = sc->band[sg->level][sg->level_y];
        const int64_t ey = wt_pyr_entry(&l->y, sg->row, clamp);
        for (e = sg->first; e < sg->end; e++) {
            const int64_t ex = ey >= 0 ? wt_pyr_entry(&l->x, rep->col[e], clamp) : -1;
            const double *g = ex < 0 ? pyr->border
                                     : l->g + ((size_t)ey * (size_t)l->x.n + (size_t)ex) *
                                                  (size_t)nc;
            for (c = 0; c < nc; c++)
                abs_sum[c] += fabs(rep->val[e] * g[c]);
            *abs_w += fabs(rep->val[e]);
        }
    }
}

static void make_mapping(int kind, const scene_spec *sp, uint64_t *rng, double h[9])
{
    const double W = (double)sp->w, H = (double)sp->h, ow = (double)sp->out_w,
                 oh = (double)sp->out_h;
    double src[8] = { 0, 0, W, 0, W, H, 0, H }, dst[8];
    wt_mapping m;
    int i;
    switch (kind) {
    case 0:   /* the texture's far edge near the top third: a horizon above it */
        dst[0] = 0.45 * ow; dst[1] = 0.3 * oh; dst[2] = 0.55 * ow; dst[3] = 0.3 * oh;
        dst[4] = ow; dst[5] = oh; dst[6] = 0; dst[7] = oh;
        break;
    case 1: { /* rotation by ~0.4 and minification by ~3 about the centre */
        double a = 0.3 + 0.2 * tu_rand(rng), sc = 0.25 + 0.15 * tu_rand(rng);
        for (i = 0; i < 4; i++) {
            double u = src[2 * i] - W / 2, v = src[2 * i + 1] - H / 2;
            dst[2 * i] = ow / 2 + sc * (cos(a) * u - sin(a) * v);
            dst[2 * i + 1] = oh / 2 + sc * (sin(a) * u + cos(a) * v);
        }
        break;
    }
    case 2:   /* magnification with a shear */
        dst[0] = -2; dst[1] = 1; dst[2] = ow * 3; dst[3] = 0;
        dst[4] = ow * 3 + 5; dst[5] = oh * 2; dst[6] = 3; dst[7] = oh * 2.5;
        break;
    case 3:   /* random mild perspective of the texture onto the output */
        for (i = 0; i < 4; i++) {
            dst[2 * i] = (src[2 * i] / W) * ow * (0.6 + 0.3 * tu_rand(rng)) + 0.2 * ow * tu_rand(rng);
            dst[2 * i + 1] = (src[2 * i + 1] / H) * oh * (0.6 + 0.3 * tu_rand(rng)) +
                             0.2 * oh * tu_rand(rng);
        }
        break;
    default:  /* grazing: the far edge squeezed into a thin band */
        dst[0] = 0.2 * ow; dst[1] = 0.45 * oh; dst[2] = 0.8 * ow; dst[3] = 0.45 * oh;
        dst[4] = 1.5 * ow; dst[5] = oh; dst[6] = -0.5 * ow; dst[7] = oh;
        break;
    }
    if (wt_mapping_perspective(NULL, src, dst, &m) != WT_OK) {
        /* not expected: fall back to a minification */
        memset(h, 0, 9 * sizeof *h);
        h[0] = h[4] = 0.5;
        h[8] = 1;
        return;
    }
    memcpy(h, m.h, 9 * sizeof *h);
}

/* A synthetic representation: segments at random levels (jx, jy) among the
 * scene's, rows and columns within and far beyond the texture, values of
 * either sign. */
static wt_status random_rep(uint64_t *rng, const wt_scene *sc, wt_interp_rep *rep)
{
    size_t nseg = 1 + (size_t)(tu_rand(rng) * 6), s, cap = 0, nb = 0;
    int bands[(WT_PYRAMID_MAX_LEVELS + 1) * (WT_PYRAMID_MAX_LEVELS + 1)], jx, jy;
    for (jx = 0; jx <= WT_PYRAMID_MAX_LEVELS; jx++)
        for (jy = 0; jy <= WT_PYRAMID_MAX_LEVELS; jy++)
            if (sc->band[jx][jy])
                bands[nb++] = jy * (WT_PYRAMID_MAX_LEVELS + 1) + jx;
    memset(rep, 0, sizeof *rep);
    rep->seg = calloc(nseg, sizeof *rep->seg);
    if (!rep->seg)
        return WT_ERR_OUT_OF_MEMORY;
    for (s = 0; s < nseg; s++) {
        const int b = bands[(size_t)(tu_rand(rng) * (double)nb)];
        const int level = b % (WT_PYRAMID_MAX_LEVELS + 1), level_y = b / (WT_PYRAMID_MAX_LEVELS + 1);
        const wt_pyr_level *l = sc->band[level][level_y];
        int32_t len = 1 + (int32_t)(tu_rand(rng) * 12), e;
        int64_t span_y = l->y.bounded ? l->y.n + 40 : 7 * l->y.period;
        int64_t span_x = l->x.bounded ? l->x.n + 40 : 7 * l->x.period;
        int64_t row = (int64_t)(tu_rand(rng) * (double)span_y) - span_y / 2 +
                      (l->y.bounded ? l->y.first + l->y.n / 2 : 0);
        int64_t col = (int64_t)(tu_rand(rng) * (double)span_x) - span_x / 2 +
                      (l->x.bounded ? l->x.first + l->x.n / 2 : 0);
        if (tu_rand(rng) < 0.1)
            row += (tu_rand(rng) < 0.5 ? -1 : 1) * ((int64_t)1 << 40);   /* far beyond */
        if (rep->nent + (size_t)len > cap) {
            cap = 2 * (rep->nent + (size_t)len);
            rep->col = realloc(rep->col, cap * sizeof *rep->col);
            rep->val = realloc(rep->val, cap * sizeof *rep->val);
            if (!rep->col || !rep->val)
                return WT_ERR_OUT_OF_MEMORY;
        }
        rep->seg[s].level = level;
        rep->seg[s].level_y = level_y;
        rep->seg[s].row = row;
        rep->seg[s].first = (int32_t)rep->nent;
        for (e = 0; e < len; e++) {
            rep->col[rep->nent] = col;
            col += 1 + (int64_t)(tu_rand(rng) * 3);
            rep->val[rep->nent] = (tu_rand(rng) - 0.3) * 4;
            rep->nent++;
        }
        rep->seg[s].end = (int32_t)rep->nent;
    }
    rep->nseg = nseg;
    return WT_OK;
}

static void tile_free(interp_tile *t)
{
    wt_interp_pack_free(&t->pack);
    free(t->pix);
    free(t->ref_sums);
    free(t->ref_pairs);
    free(t->abs_terms);
    memset(t, 0, sizeof *t);
}

typedef struct host_cov {
    long pixels, built_reps, synthetic, segments, detail_segments, eligible, no_near, no_weight;
    long levels_max;
} host_cov;

/* Merge tile of n pixels: the scene's representations (pixel after pixel,
 * wrapping around) with a synthetic one now and then; (1) wt_interp_merge
 * per representation against (2) wt_interp_pack_cpu on the pack. */
static int tile_build(port_interp_fixture *fx, wt_interp_work *iw, uint64_t *rng, size_t *next_pixel,
                      int32_t n, interp_tile *t, port_tally *host, host_cov *cov)
{
    const wt_pyramid *pyr = fx->sc.pyramid;
    double *direct = calloc(4 * (size_t)n, sizeof *direct);
    int32_t p, bad = 0, first_bad = -1;
    int built = 0, c;
    memset(t, 0, sizeof *t);
    t->n = n;
    t->pix = calloc(2 * (size_t)n, sizeof *t->pix);
    t->ref_sums = calloc(4 * (size_t)n, sizeof *t->ref_sums);
    t->ref_pairs = calloc((size_t)n, sizeof *t->ref_pairs);
    t->abs_terms = calloc(4 * (size_t)n, sizeof *t->abs_terms);
    if (!direct || !t->pix || !t->ref_sums || !t->ref_pairs || !t->abs_terms) {
        port_case(host, 0, 0, "%s: out of memory", fx->label);
        goto done;
    }
    for (p = 0; p < n; p++) {
        wt_interp_rep synth;
        const wt_interp_rep *rep = NULL;
        wt_status st = WT_OK;
        double aw = 0;
        memset(&synth, 0, sizeof synth);
        if (tu_rand(rng) < 0.25) {
            st = random_rep(rng, &fx->sc, &synth);
            rep = &synth;
            cov->synthetic++;
        } else {
            /* the next pixel of the scene with a representation */
            size_t tries;
            for (tries = 0; tries < fx->npix && !rep && st == WT_OK; tries++) {
                size_t q = (*next_pixel)++ % fx->npix;
                wt_pixel_part part;
                wt_pixel_stats ps;
                wt_footprint fp;
                st = wt_warp_pixel(&fx->sc, iw, 0, q % fx->sc.out_w, q / fx->sc.out_w,
                                   &part, &ps, &fp);
                if (st == WT_OK && fp.has_near && wt_interp_work_rep(iw)->weight != 0)
                    rep = wt_interp_work_rep(iw);
            }
            if (rep) {
                size_t s;
                cov->built_reps++;
                for (s = 0; s < rep->nseg; s++)
                    cov->detail_segments += rep->seg[s].level < rep->level;
            }
        }
        if (st == WT_OK && rep)
            st = wt_interp_pack_add(&t->pack, rep, &fx->sc, &t->pix[2 * p], &t->pix[2 * p + 1]);
        if (st != WT_OK) {
            size_t g;
            int lx = -1, ly = -1;
            for (g = 0; rep && g < rep->nseg; g++)
                if (!fx->sc.band[rep->seg[g].level][rep->seg[g].level_y]) {
                    lx = rep->seg[g].level;
                    ly = rep->seg[g].level_y;
                    break;
                }
            port_case(host, 0, 0, "%s: building tile of %d: %s (a row at level (%d, %d), "
                      "built: %s)", fx->label, n, wt_status_name(st), lx, ly,
                      lx < 0 ? "yes" : "no");
            free(synth.seg);
            free(synth.col);
            free(synth.val);
            goto done;
        }
        if (rep) {
            cov->segments += (long)rep->nseg;
            wt_interp_merge(rep, pyr, direct + 4 * p);
            rep_abs(rep, &fx->sc, t->abs_terms + 4 * p, &aw);
        }
        free(synth.seg);
        free(synth.col);
        free(synth.val);
    }
    wt_interp_pack_cpu(&t->pack, t->pix, n, &fx->sc, t->ref_sums, t->ref_pairs);
    built = 1;
    for (p = 0; p < n; p++)
        for (c = 0; c < 4; c++)
            if (t->ref_sums[4 * p + c] != direct[4 * p + c] && bad++ == 0)
                first_bad = p;
    port_case(host, bad == 0, 0,
              "%s, tile of %d: packed C merge differs from wt_interp_merge at %d sums (first "
              "pixel %d: %.17g vs %.17g)",
              fx->label, n, bad, first_bad, first_bad >= 0 ? t->ref_sums[4 * first_bad] : 0.0,
              first_bad >= 0 ? direct[4 * first_bad] : 0.0);
done:
    free(direct);
    return built;
}

/* The C path with max_depth = 0 for every pixel of the scene. */
static int sample_refs(port_interp_fixture *fx, wt_interp_work *iw, port_tally *host,
                       host_cov *cov)
{
    wt_scene sc0 = fx->sc;
    size_t i, n = fx->npix;
    sc0.params.max_depth = 0;
    fx->ref_sum = calloc(4 * n, sizeof *fx->ref_sum);
    fx->ref_w = calloc(n, sizeof *fx->ref_w);
    fx->abs_sum = calloc(4 * n, sizeof *fx->abs_sum);
    fx->abs_w = calloc(n, sizeof *fx->abs_w);
    fx->ref_level = calloc(n, sizeof *fx->ref_level);
    fx->ref_samples = calloc(n, sizeof *fx->ref_samples);
    fx->ref_coefs = calloc(n, sizeof *fx->ref_coefs);
    fx->eligible = calloc(n, sizeof *fx->eligible);
    fx->ref_val = calloc(4 * n, sizeof *fx->ref_val);
    if (!fx->ref_sum || !fx->ref_w || !fx->abs_sum || !fx->abs_w || !fx->ref_level ||
        !fx->ref_samples || !fx->ref_coefs || !fx->eligible || !fx->ref_val) {
        port_case(host, 0, 0, "%s: out of memory", fx->label);
        return 0;
    }
    for (i = 0; i < n; i++) {
        wt_pixel_part part;
        wt_pixel_stats ps;
        wt_footprint fp;
        const wt_interp_rep *rep = wt_interp_work_rep(iw);
        int c;
        wt_status st = wt_warp_pixel(&sc0, iw, 1, i % sc0.out_w, i / sc0.out_w, &part,
                                     &ps, &fp);
        if (st != WT_OK) {
            port_case(host, 0, 0, "%s: pixel %zu: C path: %s", fx->label, i, wt_status_name(st));
            return 0;
        }
        if (!fp.has_near) {
            fx->eligible[i] = 2;
            cov->no_near++;
            for (c = 0; c < 4; c++)
                fx->ref_val[4 * i + (size_t)c] = part.num[c] / part.den;
            continue;
        }
        if (fp.sky_weight != 0 || fp.far_weight != 0)
            continue;
        fx->eligible[i] = rep->weight != 0 ? 1 : 3;
        if (fx->eligible[i] == 3) {
            cov->no_weight++;
            for (c = 0; c < 4; c++)
                fx->ref_val[4 * i + (size_t)c] = part.num[c] / part.den;
        }
        cov->eligible++;
        for (c = 0; c < 4; c++)
            fx->ref_sum[4 * i + (size_t)c] = part.num[c];
        fx->ref_w[i] = part.den;
        fx->ref_level[i] = rep->level_x | rep->level_y << 16;
        fx->ref_samples[i] = (int32_t)ps.samples;
        fx->ref_coefs[i] = (int32_t)ps.filter_coefs;
        if (rep->level_x > cov->levels_max)
            cov->levels_max = rep->level_x;
        if (rep->level_y > cov->levels_max)
            cov->levels_max = rep->level_y;
        rep_abs(rep, &fx->sc, fx->abs_sum + 4 * i, &fx->abs_w[i]);
    }
    return 1;
}

static void fixture_free(port_interp_fixture *fx)
{
    int k;
    for (k = 0; k < fx->ntiles; k++)
        tile_free(&fx->tiles[k]);
    free(fx->ref_sum);
    free(fx->ref_w);
    free(fx->abs_sum);
    free(fx->abs_w);
    free(fx->ref_level);
    free(fx->ref_samples);
    free(fx->ref_coefs);
    free(fx->eligible);
    free(fx->ref_val);
    wt_scene_release(&fx->sc);
    wt_texture_free(fx->tex);
}

static wt_status fixture_scene(const scene_spec *sp, uint64_t seed, port_interp_fixture *fx)
{
    size_t n = sp->w * sp->h * (size_t)sp->channels;
    float *pixels = malloc(n * sizeof *pixels);
    wt_texture_params tp;
    wt_warp_params wp;
    wt_mapping map;
    wt_prefilter filter;
    double h[9];
    uint64_t rng = seed * 0x9E3779B97F4A7C15ULL + 7;
    wt_status st;
    int c;
    if (!pixels)
        return WT_ERR_OUT_OF_MEMORY;
    tu_fill_f(pixels, n, seed);
    wt_texture_params_defaults(&tp);
    tp.wrap = sp->wrap;
    st = wt_texture_create(NULL, pixels, sp->w, sp->h, sp->channels, &tp, &fx->tex);
    free(pixels);
    if (st != WT_OK)
        return st;
    make_mapping(sp->mapping, sp, &rng, h);
    st = wt_mapping_homography(NULL, h, &map);
    if (st != WT_OK)
        return st;
    wt_prefilter_defaults(&filter, (wt_filter_kind)sp->kind);
    wt_warp_params_defaults(&wp);
    wp.model = sp->d6 ? WT_MODEL_D6 : WT_MODEL_TEXEL;
    for (c = 0; c < 4; c++)
        wp.border[c] = (float)(0.2 + 0.15 * c);
    /* some horizon rule at work on the plane scenes */
    wp.horizon_periods = 2;
    /* the texture's own pyramid for every pixel: the device merges against
     * it (sheared pixels are the host's; tests/test_interp_opencl.c) */
    wp.interp_shear = 0;
    st = wt_scene_init(NULL, fx->tex, &map, &filter, sp->out_w, sp->out_h, &wp, &fx->sc);
    if (st != WT_OK)
        return st;
    fx->npix = sp->out_w * sp->out_h;
    fx->can_sample = wt_cl_interp_can_sample(&fx->sc);
    snprintf(fx->label, sizeof fx->label,
             "%zux%zu x%d %s%s, %s, mapping %d, %zux%zu (%d levels)", sp->w, sp->h,
             sp->channels, wrap_name(sp->wrap), sp->d6 ? " d6" : "",
             wt_prefilter_name((wt_filter_kind)sp->kind), sp->mapping, sp->out_w, sp->out_h,
             fx->sc.pyramid->levels);
    return WT_OK;
}

port_interp_fixture *port_interp_fixtures(int small, int *count)
{
    const scene_spec *specs = small ? specs_small : specs_full;
    const int nspecs = small ? (int)(sizeof specs_small / sizeof *specs_small)
                             : (int)(sizeof specs_full / sizeof *specs_full);
    const int32_t *tiles = small ? merge_tiles_small : merge_tiles_full;
    const int ntiles = small ? (int)(sizeof merge_tiles_small / sizeof *merge_tiles_small)
                             : (int)(sizeof merge_tiles_full / sizeof *merge_tiles_full);
    port_interp_fixture *fx = calloc((size_t)nspecs, sizeof *fx);
    wt_interp_work *iw = wt_interp_work_create();
    host_cov cov;
    uint64_t rng = 0x1A7E5EEDu;
    char extra[320];
    port_tally host;
    int i, k;

    memset(&cov, 0, sizeof cov);
    port_tally_init(&host, "host interp C references: packed merge vs wt_interp_merge, "
                           "max_depth 0 path");
    *count = 0;
    if (!fx || !iw) {
        port_case(&host, 0, 0, "out of memory");
        port_summary(&host, NULL, 0, NULL);
        free(fx);
        wt_interp_work_free(iw);
        return NULL;
    }
    for (i = 0; i < nspecs; i++) {
        size_t next_pixel = 0;
        wt_status st = fixture_scene(&specs[i], (uint64_t)(2000 + i), &fx[i]);
        if (st != WT_OK) {
            port_case(&host, 0, 0, "scene %d: %s", i, wt_status_name(st));
            wt_texture_free(fx[i].tex);
            fx[i].tex = NULL;
            continue;
        }
        cov.pixels += (long)fx[i].npix;
        if (!sample_refs(&fx[i], iw, &host, &cov)) {
            fx[i].can_sample = 0;
            continue;
        }
        for (k = 0; k < ntiles; k++) {
            if (!tile_build(&fx[i], iw, &rng, &next_pixel, tiles[k], &fx[i].tiles[k], &host,
                            &cov)) {
                tile_free(&fx[i].tiles[k]);
                break;
            }
            fx[i].ntiles = k + 1;
        }
    }
    wt_interp_work_free(iw);
    *count = nspecs;
    snprintf(extra, sizeof extra,
             "; %d scenes, %ld pixels (%ld without sky or far parts, %ld of them without "
             "weight, levels up to %ld; %ld without a near part); merge tiles: %ld built "
             "representations (%ld detail rows), %ld synthetic, %ld rows",
             nspecs, cov.pixels, cov.eligible, cov.no_weight, cov.levels_max, cov.no_near,
             cov.built_reps,
             cov.detail_segments, cov.synthetic, cov.segments);
    port_summary(&host, NULL, 0, extra);
    return fx;
}

void port_interp_fixtures_free(port_interp_fixture *fx, int count)
{
    int i;
    if (!fx)
        return;
    for (i = 0; i < count; i++)
        if (fx[i].tex)
            fixture_free(&fx[i]);
    free(fx);
}

/* ---- Device side. */

/* |dev - ref| against tol * scale; the error measure for the tally. */
static int within(double dev, double ref, double scale, double tol, double *worst)
{
    double d = fabs(dev - ref), e = d == 0 ? 0 : scale > 0 && d == d ? d / scale : HUGE_VAL;
    if (e > *worst || e != e)
        *worst = e;
    return d <= tol * scale + TOL_ABS;
}

static void merge_on(const port_device *d, const port_interp_fixture *fx, wt_cl_interp *m,
                     wt_precision used, const port_wg *wg, port_tally *tally,
                     wt_cl_interp_times *times)
{
    const double tol = used == WT_PRECISION_DOUBLE ? TOL_MERGE_DOUBLE : TOL_MERGE_FLOAT;
    int k;
    (void)d;
    for (k = 0; k < fx->ntiles; k += 2) {
        double *sums[2] = { NULL, NULL };
        int32_t *pairs[2] = { NULL, NULL };
        int started[2] = { 0, 0 }, s;
        for (s = 0; s < 2 && k + s < fx->ntiles; s++) {
            const interp_tile *t = &fx->tiles[k + s];
            size_t i;
            wt_status st;
            sums[s] = malloc(4 * (size_t)t->n * sizeof *sums[s]);
            pairs[s] = malloc((size_t)t->n * sizeof *pairs[s]);
            if (!sums[s] || !pairs[s]) {
                port_case(tally, 0, 0, "%s: out of memory", fx->label);
                break;
            }
            for (i = 0; i < 4 * (size_t)t->n; i++)
                sums[s][i] = NAN;
            for (i = 0; i < (size_t)t->n; i++)
                pairs[s][i] = -1;
            st = wt_cl_interp_merge_start(m, s, &t->pack, t->pix, t->n);
            if (st != WT_OK) {
                port_case(tally, 0, 0, "%s, tile of %d, wg %zux%zu: merge start: %s", fx->label,
                          t->n, wg->x, wg->y, wt_status_name(st));
                break;
            }
            started[s] = 1;
        }
        for (s = 1; s >= 0; s--) {   /* finish the later slot first */
            const interp_tile *t = &fx->tiles[k + s];
            double worst = 0;
            int32_t p, bad = 0, first_bad = -1, bad_pairs = 0;
            int c;
            wt_status st;
            if (!started[s])
                continue;
            st = wt_cl_interp_merge_finish(m, s, sums[s], pairs[s], times);
            if (st != WT_OK) {
                port_case(tally, 0, 0, "%s, tile of %d: merge finish: %s", fx->label, t->n,
                          wt_status_name(st));
                continue;
            }
            for (p = 0; p < t->n; p++) {
                bad_pairs += pairs[s][p] != t->ref_pairs[p];
                for (c = 0; c < 4; c++)
                    if (!within(sums[s][4 * p + c], t->ref_sums[4 * p + c],
                                t->abs_terms[4 * p + c], tol, &worst) &&
                        bad++ == 0)
                        first_bad = p;
            }
            port_case(tally, bad == 0 && bad_pairs == 0, worst,
                      "%s, tile of %d, wg %zux%zu, slot %d: %d sums out of bounds (first pixel "
                      "%d: device %.17g, C %.17g), %d pixels with wrong entry counts",
                      fx->label, t->n, wg->x, wg->y, s, bad, first_bad,
                      first_bad >= 0 ? sums[s][4 * first_bad] : 0.0,
                      first_bad >= 0 ? t->ref_sums[4 * first_bad] : 0.0, bad_pairs);
        }
        for (s = 0; s < 2; s++) {
            free(sums[s]);
            free(pairs[s]);
        }
    }
}

typedef struct sample_cov {
    long device, no_near, no_weight, flagged, eligible_flagged, flags[7];
} sample_cov;

/* The scene's pixels in launches of `chunk` (two in flight), against the
 * C path's max_depth = 0 result. */
static void sample_on(const port_interp_fixture *fx, wt_cl_interp *m, wt_precision used,
                      const port_wg *wg, size_t chunk, port_tally *tally, sample_cov *cov,
                      wt_cl_interp_times *times)
{
    const double tol = used == WT_PRECISION_DOUBLE ? TOL_SAMPLE_DOUBLE : TOL_SAMPLE_FLOAT;
    const size_t n = fx->npix;
    double *sums = malloc(4 * n * sizeof *sums), *weight = malloc(n * sizeof *weight);
    int32_t *info = malloc(4 * n * sizeof *info);
    size_t i, l, nl;
    long bad = 0, wrong_flag = 0, bad_level = 0, bad_count = 0;
    size_t first_bad = (size_t)-1;
    double worst = 0;
    wt_status st = WT_OK;
    char what[200];

    if (!sums || !weight || !info) {
        port_case(tally, 0, 0, "%s: out of memory", fx->label);
        goto done;
    }
    for (i = 0; i < 4 * n; i++) {
        sums[i] = NAN;
        info[i] = -1;
    }
    for (i = 0; i < n; i++)
        weight[i] = NAN;
    /* Launch l in slot l & 1: two in flight, each finished before its slot
     * takes launch l + 2. */
    nl = (n + chunk - 1) / chunk;
    for (l = 0; l < nl && l < 2 && st == WT_OK; l++)
        st = wt_cl_interp_sample_start(m, (int)(l & 1), l * chunk,
                                       (int32_t)(n - l * chunk < chunk ? n - l * chunk : chunk));
    for (l = 0; l < nl && st == WT_OK; l++) {
        st = wt_cl_interp_sample_finish(m, (int)(l & 1), sums + 4 * l * chunk, weight + l * chunk,
                                        info + 4 * l * chunk, times);
        if (st == WT_OK && l + 2 < nl)
            st = wt_cl_interp_sample_start(m, (int)(l & 1), (l + 2) * chunk,
                                           (int32_t)(n - (l + 2) * chunk < chunk
                                                         ? n - (l + 2) * chunk
                                                         : chunk));
    }
    if (st != WT_OK) {
        port_case(tally, 0, 0, "%s, wg %zux%zu, launches of %zu: %s", fx->label, wg->x, wg->y,
                  chunk, wt_status_name(st));
        goto done;
    }
    for (i = 0; i < n; i++) {
        const int32_t *in = info + 4 * i;
        int c, ok = 1;
        if (in[0] != 0) {
            cov->flagged++;
            cov->eligible_flagged += fx->eligible[i] != 0;
            for (c = 0; c < 7; c++)
                cov->flags[c] += (in[0] >> c) & 1;
            continue;
        }
        cov->device++;
        if (fx->eligible[i] == 2) {
            /* all sky or all far: the value, over a weight of 1 */
            cov->no_near++;
            for (c = 0; c < 4; c++)
                ok &= within(sums[4 * i + (size_t)c] / weight[i], fx->ref_val[4 * i + (size_t)c],
                             fmax(1, fabs(fx->ref_val[4 * i + (size_t)c])), tol, &worst);
            ok &= in[1] == 0 && in[2] == 0 && in[3] == 0;
        } else if (fx->eligible[i] == 3) {
            /* no weight: the nearest texel's value over a weight of 1 */
            cov->no_weight++;
            for (c = 0; c < 4; c++)
                ok &= within(sums[4 * i + (size_t)c] / weight[i], fx->ref_val[4 * i + (size_t)c],
                             fmax(1, fabs(fx->ref_val[4 * i + (size_t)c])), tol, &worst);
            ok &= in[1] == fx->ref_level[i] && in[3] == 0 && weight[i] == 1 &&
                  (used == WT_PRECISION_DOUBLE ? in[2] == fx->ref_samples[i]
                                               : in[2] >= fx->ref_samples[i]);
        } else if (!fx->eligible[i]) {
            wrong_flag++;
            ok = 0;
        } else {
            for (c = 0; c < 4; c++)
                ok &= within(sums[4 * i + (size_t)c], fx->ref_sum[4 * i + (size_t)c],
                             fx->abs_sum[4 * i + (size_t)c], tol, &worst);
            ok &= within(weight[i], fx->ref_w[i], fx->abs_w[i], tol, &worst);
            if (in[1] != fx->ref_level[i]) {
                bad_level++;
                ok = 0;
            }
            if (used == WT_PRECISION_DOUBLE ? in[2] != fx->ref_samples[i] ||
                                                  in[3] != fx->ref_coefs[i]
                                            : in[2] < fx->ref_samples[i]) {
                bad_count++;
                ok = 0;
            }
        }
        if (!ok && bad++ == 0)
            first_bad = i;
    }
    snprintf(what, sizeof what, "%s, wg %zux%zu, launches of %zu", fx->label, wg->x, wg->y,
             chunk);
    if (bad == 0) {
        port_case(tally, 1, worst, "%s", what);
    } else {
        i = first_bad;
        port_case(tally, 0, worst,
                  "%s: %ld pixels wrong (%ld not to be done on the device, %ld levels, %ld "
                  "sample counts); first pixel (%zu, %zu): flags %d levels %d,%d/%d,%d samples "
                  "%d/%d non-zero %d/%d, sum[0] %.17g/%.17g, weight %.17g/%.17g (device/C)",
                  what, bad, wrong_flag, bad_level, bad_count, i % fx->sc.out_w,
                  i / fx->sc.out_w, info[4 * i], info[4 * i + 1] & 0xffff, info[4 * i + 1] >> 16,
                  fx->ref_level[i] & 0xffff, fx->ref_level[i] >> 16,
                  info[4 * i + 2], fx->ref_samples[i], info[4 * i + 3], fx->ref_coefs[i],
                  sums[4 * i], fx->ref_sum[4 * i], weight[i], fx->ref_w[i]);
    }
done:
    free(sums);
    free(weight);
    free(info);
}

void port_interp(const port_device *d, const port_interp_fixture *fx, int count)
{
    /* Small (Oclgrind, where a work-item of the sampling kernel in
     * double-float takes milliseconds): one launch size, and the first and
     * the last work-group size of the run's. */
    static const size_t chunks_full[] = { 1, 7, 64 }, chunks_small[] = { 7 };
    const size_t *chunks = d->small ? chunks_small : chunks_full;
    const size_t nchunks = d->small ? sizeof chunks_small / sizeof *chunks_small
                                    : sizeof chunks_full / sizeof *chunks_full;
    const size_t wg_step = d->small && d->nwgs > 1 ? d->nwgs - 1 : 1;
    int p;
    for (p = 1; p >= 0; p--) {
        wt_precision prec = p ? WT_PRECISION_DOUBLE : WT_PRECISION_FLOAT;
        wt_cl_interp_times times = { 0, 0 };
        port_tally mt, st;
        sample_cov cov;
        char extra[400];
        size_t g;
        int i;

        memset(&cov, 0, sizeof cov);
        port_tally_init(&mt, "device [%d] interp merge %s", d->index, port_precision_name(prec));
        port_tally_init(&st, "device [%d] interp sample %s", d->index, port_precision_name(prec));
        if (prec == WT_PRECISION_DOUBLE && !d->info->has_fp64) {
            port_skipped(&mt, "no fp64 (double falls back to float: the float lines)");
            port_skipped(&st, "no fp64");
            continue;
        }
        for (g = 0; g < d->nwgs; g += wg_step)
            for (i = 0; i < count; i++) {
                wt_context *ctx;
                wt_cl_interp *m = NULL;
                wt_precision used = prec;
                wt_status s;
                size_t c;
                if (!fx[i].tex)
                    continue;
                ctx = port_open(d, &d->wgs[g], &mt);
                if (!ctx)
                    continue;
                s = wt_cl_interp_create(ctx, &fx[i].sc, prec, &m, &used);
                if (s != WT_OK || used != prec) {
                    port_case(&mt, 0, 0, "%s, wg %zux%zu: wt_cl_interp_create: %s (%s), %s",
                              fx[i].label, d->wgs[g].x, d->wgs[g].y, wt_status_name(s),
                              port_precision_name(used), wt_context_errmsg(ctx));
                    wt_cl_interp_free(m);
                    wt_context_free(ctx);
                    continue;
                }
                merge_on(d, &fx[i], m, used, &d->wgs[g], &mt, &times);
                /* Oclgrind: the sampling in a context of its own (fresh_contexts) */
                if (d->fresh_contexts) {
                    wt_cl_interp_free(m);
                    wt_context_free(ctx);
                    m = NULL;
                    ctx = port_open(d, &d->wgs[g], &st);
                    if (!ctx)
                        continue;
                    s = wt_cl_interp_create(ctx, &fx[i].sc, prec, &m, &used);
                    if (s != WT_OK) {
                        port_case(&st, 0, 0, "%s: wt_cl_interp_create: %s: %s", fx[i].label,
                                  wt_status_name(s), wt_context_errmsg(ctx));
                        wt_context_free(ctx);
                        continue;
                    }
                }
                for (c = 0; c < nchunks && fx[i].can_sample; c++)
                    sample_on(&fx[i], m, used, &d->wgs[g], chunks[c], &st, &cov, &times);
                wt_cl_interp_free(m);
                wt_context_free(ctx);
            }
        snprintf(extra, sizeof extra, ", kernels %.1f ms, transfers %.1f ms",
                 1e3 * times.kernel_seconds, 1e3 * times.transfer_seconds);
        port_summary(&mt, "|device - C| / sum|terms|",
                     prec == WT_PRECISION_DOUBLE ? TOL_MERGE_DOUBLE : TOL_MERGE_FLOAT, extra);
        snprintf(extra, sizeof extra,
                 "; pixels: %ld on the device (%ld of them without a near part, %ld the "
                 "nearest texel), %ld flagged (%ld of them wholly near or without a near "
                 "part; flags: sky %ld, far %ld, level %ld, weight %ld, edge %ld, range %ld, "
                 "d6 magnified %ld)",
                 cov.device, cov.no_near, cov.no_weight, cov.flagged, cov.eligible_flagged,
                 cov.flags[0], cov.flags[1], cov.flags[2], cov.flags[3], cov.flags[4],
                 cov.flags[5], cov.flags[6]);
        port_summary(&st, "|device - C| / sum|terms|",
                     prec == WT_PRECISION_DOUBLE ? TOL_SAMPLE_DOUBLE : TOL_SAMPLE_FLOAT, extra);
    }
}
