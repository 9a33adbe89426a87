/* wt_warp: validation, the scene, the loop over output pixels and the
 * combination of the near part (per method) with the far part and the sky
 * (docs/resampling.md). */
#include "context.h"
#include "interp.h"
#include "texel.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void wt_warp_params_defaults(wt_warp_params *params)
{
    if (!params)
        return;
    memset(params, 0, sizeof *params);
    params->method = WT_METHOD_INTERP;
    params->model = WT_MODEL_TEXEL;
    params->aniso_levels = 6;
    params->interp_shear = WT_SHEAR_MAX;
    params->max_depth = 8;
    params->horizon_periods = 4;
    params->max_aniso = 8;
    params->backend = WT_BACKEND_CPU;
    params->threads = 0;
    params->tile_pixels = 0;
    params->merge_precision = WT_PRECISION_DOUBLE;
    wt_warp_params_set_tol(params, 1e-3);
}

void wt_warp_params_set_tol(wt_warp_params *params, double tol)
{
    if (!params)
        return;
    params->tol = tol;
    params->refine_tol = tol;
    /* Dropped filter coefficients then cost an order below the refinement. */
    params->filter_threshold = tol / 10;
    /* Truncation of rho's representation: the paper's three levels around
     * the default, one fewer for coarse work, one more for fine. */
    params->patch_levels = tol > 3e-3 ? 2 : tol > 3e-4 ? 3 : 4;
    /* interp: the interpolation error of a smooth filter falls like h^6 in
     * the lattice step h, so the step for a tolerance goes like tol^(1/6);
     * one filter scale at 1e-3, where the worst scene measured reaches 63 dB
     * against `direct` (docs/performance.md); at most 2.2 (tol 0.113 and
     * above: about 45 dB on the scenes of docs/trade.md). Details are kept
     * an order below the tolerance. A signed prefilter holds both tighter
     * (wt_scene_init). */
    params->interp_alpha = fmin(2.2, pow(tol * 1e3, 1.0 / 6.0));
    params->detail_tol = tol / 10;
}

double wt_seconds_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static wt_status check_filter(wt_context *ctx, const wt_prefilter *f)
{
    if ((int)f->kind < 0 || f->kind > WT_FILTER_USER)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "warp: unknown prefilter kind %d",
                       (int)f->kind);
    if (!isfinite(f->radius) || !(f->radius > 0))
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "warp: %s prefilter radius %g must be finite and > 0",
                       wt_prefilter_name(f->kind), f->radius);
    if (f->kind == WT_FILTER_GAUSSIAN && (!isfinite(f->sigma) || !(f->sigma > 0)))
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "warp: gaussian prefilter sigma %g must be finite and > 0", f->sigma);
    if (f->kind == WT_FILTER_USER && !f->eval)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "warp: user prefilter has no eval function");
    return WT_OK;
}

static wt_status check_params(wt_context *ctx, const wt_warp_params *p)
{
    int c;
    if ((int)p->method < 0 || p->method > WT_METHOD_EWA)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "warp: unknown method %d", (int)p->method);
    if (!isfinite(p->max_aniso) || !(p->max_aniso >= 1) || p->max_aniso > 1024)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "warp: max_aniso %g is outside 1..1024",
                       p->max_aniso);
    if (!isfinite(p->tol) || !(p->tol > 0))
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "warp: tol %g must be finite and > 0", p->tol);
    if (!isfinite(p->refine_tol) || !(p->refine_tol > 0))
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "warp: refine_tol %g must be finite and > 0",
                       p->refine_tol);
    if (!isfinite(p->filter_threshold) || p->filter_threshold < 0)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "warp: filter_threshold %g must be finite and >= 0", p->filter_threshold);
    if (p->patch_levels < 1 || p->patch_levels > 6)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "warp: patch_levels %d is outside 1..6",
                       p->patch_levels);
    /* 0 keeps interp's sampled level alone; the quadtree needs a level. */
    if (p->max_depth < (p->method == WT_METHOD_WAVELET ? 1 : 0) || p->max_depth > 16)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "warp: max_depth %d is outside %d..16",
                       p->max_depth, p->method == WT_METHOD_WAVELET ? 1 : 0);
    if (p->model != WT_MODEL_TEXEL && p->model != WT_MODEL_D6)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "warp: unknown texel model %d", (int)p->model);
    if (!isfinite(p->interp_alpha) || !(p->interp_alpha > 0))
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "warp: interp_alpha %g must be finite and > 0",
                       p->interp_alpha);
    if (p->aniso_levels < 0 || p->aniso_levels > 16)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "warp: aniso_levels %d is outside 0..16",
                       p->aniso_levels);
    if (p->interp_shear < 0 || p->interp_shear > WT_SHEAR_MAX)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "warp: interp_shear %d is outside 0..%d",
                       p->interp_shear, WT_SHEAR_MAX);
    if (!isfinite(p->detail_tol) || p->detail_tol < 0)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "warp: detail_tol %g must be finite and >= 0", p->detail_tol);
    if (!isfinite(p->horizon_periods) || !(p->horizon_periods > 0))
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "warp: horizon_periods %g must be finite and > 0", p->horizon_periods);
    if (p->backend != WT_BACKEND_CPU && p->backend != WT_BACKEND_OPENCL)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "warp: unknown backend %d", (int)p->backend);
    if (p->threads < 0 || p->threads > WT_WARP_MAX_THREADS)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "warp: threads %d is outside 0 (every core)..%d", p->threads,
                       WT_WARP_MAX_THREADS);
    if (p->tile_pixels > WT_WARP_MAX_TILE)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "warp: tile_pixels %zu is outside 0 (default)..%d", p->tile_pixels,
                       WT_WARP_MAX_TILE);
    if (p->merge_precision != WT_PRECISION_FLOAT && p->merge_precision != WT_PRECISION_DOUBLE)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "warp: unknown merge precision %d",
                       (int)p->merge_precision);
    for (c = 0; c < 4; c++)
        if (!isfinite(p->background[c]) || !isfinite(p->border[c]))
            return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                           "warp: %s colour channel %d is not finite",
                           !isfinite(p->background[c]) ? "background" : "border", c);
    return WT_OK;
}

/* Copies the mapping into the scene; a homography is validated again and
 * its inverse recomputed, so a hand-filled wt_mapping works too. */
static wt_status scene_mapping(wt_context *ctx, const wt_mapping *map, wt_mapping *out)
{
    wt_status st;
    if (map->forward || map->jacobian_det || map->inverse) {
        if (!map->forward || !map->jacobian_det || !map->inverse)
            return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                           "warp: mapping has some callbacks but not all three "
                           "(forward, jacobian_det, inverse)");
        *out = *map;
        return WT_OK;
    }
    /* Its message names the problem ("mapping: homography is singular ..."). */
    st = wt_mapping_homography(ctx, map->h, out);
    return st;
}

/* When nothing carries weight: the texel containing tau^-1(x0), or the
 * background when x0 has no visible preimage. */
static void fallback_value(const wt_scene *sc, double x0, double y0, double val[4])
{
    double u, v;
    int c;
    if (wt_map_inverse(&sc->map, x0, y0, &u, &v)) {
        wt_texel_fetch(sc, wt_floor64(u), wt_floor64(v), val);
        return;
    }
    for (c = 0; c < sc->tex.channels; c++)
        val[c] = sc->params.background[c];
}

/* The interp method's near part: the representation, its merge with the
 * pyramid (when merge_here), and the texel-centre sum's fallback where no
 * lattice point carries weight (magnification onto a sliver). */
static wt_status interp_near(const wt_scene *sc, const wt_scene *base, wt_interp_work *iw,
                             int merge_here, const wt_footprint *fp, double x0, double y0,
                             double sum[4], double *wn, wt_pixel_stats *ps, int *redo)
{
    const wt_interp_rep *rep;
    double t0 = wt_seconds_now(), t1;
    wt_status st;
    if (sc->params.model == WT_MODEL_D6 && wt_interp_subtexel(sc, fp, x0, y0)) {
        /* Magnified, the D6 model needs F below the texel lattice, where the
         * pyramid has no level: the integral of direct-d6 (docs/resampling.md). */
        st = wt_pixel_direct(sc, fp, x0, y0, 1, sum, wn, ps);
        ps->build_seconds += wt_seconds_now() - t0;
        return st;
    }
    st = wt_interp_build(sc, iw, fp, x0, y0, WT_PYRAMID_MAX_LEVELS);
    if (st != WT_OK)
        return st;
    rep = wt_interp_work_rep(iw);
    if (rep->incomplete) {
        *redo = 1;   /* the caller builds the pixel unsheared */
        return WT_OK;
    }
    t1 = wt_seconds_now();
    ps->build_seconds += t1 - t0;
    ps->samples = rep->samples;
    ps->filter_coefs = rep->nent;
    ps->level = rep->level;
    ps->error = rep->dropped;   /* scaled by the caller once den is known */
    if (rep->weight == 0) {
        /* In the texture's own coordinates: a sheared scene has no texels. */
        wt_pixel_nearest_texel(base, fp, x0, y0, sum, wn);
        return WT_OK;
    }
    *wn = rep->weight;
    if (merge_here) {
        wt_interp_merge(rep, sc->pyramid, sum);
        ps->merge_pairs = rep->nent;
        ps->merge_seconds += wt_seconds_now() - t1;
    } else {
        ps->merge_pending = 1;
    }
    return WT_OK;
}

wt_status wt_warp_pixel(const wt_scene *sc, wt_wavelet_work *work, wt_interp_work *iwork,
                        int merge_here, size_t x, size_t y, wt_pixel_part *part,
                        wt_pixel_stats *ps, wt_footprint *fp)
{
    double x0 = (double)x + 0.5, y0 = (double)y + 0.5;
    double sum[4] = { 0, 0, 0, 0 }, wn = 0;
    const wt_scene *base = sc;
    wt_status st;
    int c;
    const uint32_t plan = sc->plan ? sc->plan[y * sc->out_w + x] : 0;
    memset(ps, 0, sizeof *ps);
    if (sc->params.method == WT_METHOD_INTERP) {
        /* A footprint along a diagonal: the same sum in a sheared texture,
         * merged here (the device holds the texture's pyramid only). */
        const int k = plan ? wt_interp_plan_shear(plan) : wt_interp_shear_choose(sc, x0, y0, NULL);
        if (k > 0 && sc->shear[k]) {
            sc = sc->shear[k];
            merge_here = 1;
            ps->sheared = 1;
        }
    }
    /* A homography's footprint from its near polygon (interp and the
     * baselines, which need no search of the support). */
    if ((sc->params.method != WT_METHOD_INTERP && !wt_method_is_baseline(sc->params.method)) ||
        !wt_interp_footprint(sc, x0, y0, fp)) {
        st = wt_footprint_of(sc, x0, y0, fp);
        if (st != WT_OK)
            return st;
    } else if (plan && sc == base) {
        wt_interp_plan_apply(plan, fp);
    }
    if (fp->has_near) {
        if (sc->params.method == WT_METHOD_WAVELET) {
            st = wt_pixel_wavelet_build(sc, work, fp, x0, y0, sum, &wn, ps);
            if (st == WT_OK && merge_here)
                wt_pixel_wavelet_merge(sc, work, sum, ps);
        } else if (sc->params.method == WT_METHOD_INTERP) {
            int redo = 0;
            st = interp_near(sc, base, iwork, merge_here, fp, x0, y0, sum, &wn, ps, &redo);
            if (st == WT_OK && redo) {
                /* The sheared texture lacks a fine level this pixel's
                 * details reach: the pixel in the texture's own. */
                sc = base;
                ps->sheared = 0;
                memset(fp, 0, sizeof *fp);
                if (!wt_interp_footprint(sc, x0, y0, fp)) {
                    if ((st = wt_footprint_of(sc, x0, y0, fp)) != WT_OK)
                        return st;
                } else if (plan) {
                    wt_interp_plan_apply(plan, fp);
                }
                memset(sum, 0, sizeof sum);
                wn = 0;
                st = fp->has_near ? interp_near(sc, base, iwork, merge_here, fp, x0, y0, sum,
                                                &wn, ps, &redo)
                                  : WT_OK;
            }
        } else if (wt_method_is_baseline(sc->params.method)) {
            st = wt_pixel_baseline(sc, fp, x0, y0, sum, &wn, ps);
        } else {
            st = wt_pixel_direct(sc, fp, x0, y0, sc->params.method == WT_METHOD_DIRECT_D6, sum,
                                 &wn, ps);
        }
        if (st != WT_OK)
            return st;
    }
    part->den = wn + fp->far_weight + fp->sky_weight;
    for (c = 0; c < 4; c++)
        part->num[c] = sum[c] + fp->far_sum[c] + sc->params.background[c] * fp->sky_weight;
    /* Error estimate: what the tolerance dropped, in weight, times the
     * largest texture deviation it could meet, over the pixel's weight. */
    ps->error = part->den != 0 ? sc->half_range * ps->error / fabs(part->den) : 0;
    return WT_OK;
}

void wt_warp_pixel_value(const wt_scene *sc, size_t x, size_t y, const wt_pixel_part *part,
                         float *o)
{
    double val[4] = { 0, 0, 0, 0 };
    int c;
    if (part->den != 0 && isfinite(part->den)) {
        for (c = 0; c < sc->tex.channels; c++)
            val[c] = part->num[c] / part->den;
    } else {
        fallback_value(sc, (double)x + 0.5, (double)y + 0.5, val);
    }
    /* The stated rule for finite input: a value beyond float's range (a
     * filter's negative lobes on values near FLT_MAX) saturates to
     * +-FLT_MAX, on every method and backend (docs/reliability.md). */
    for (c = 0; c < sc->tex.channels; c++)
        o[c] = val[c] > FLT_MAX ? FLT_MAX : val[c] < -FLT_MAX ? -FLT_MAX : (float)val[c];
}

/* The scene of shear k: this warp of the sheared texture (its mapping
 * H M, lib/interp_shear.c); its pyramid comes with the pre-pass. NULL when
 * that mapping is refused (the shear is then not used). */
static wt_scene *shear_scene(const wt_scene *sc, int k)
{
    double M[9], h[9];
    wt_scene *v;
    int i, j;
    wt_interp_shear_matrix(k, M);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            h[3 * i + j] = sc->map.h[3 * i] * M[j] + sc->map.h[3 * i + 1] * M[3 + j] +
                           sc->map.h[3 * i + 2] * M[6 + j];
    v = malloc(sizeof *v);
    if (!v)
        return NULL;
    *v = *sc;
    memset(v->shear, 0, sizeof v->shear);
    v->base = sc;
    v->plan = NULL;
    v->pyramid = NULL;
    memset(v->band, 0, sizeof v->band);
    if (wt_mapping_homography(NULL, h, &v->map) != WT_OK) {
        free(v);
        return NULL;
    }
    return v;
}

/* The levels each pixel's build can ask, from its coarsest pair and the
 * steps of its refinement towards (0, 0). */
static void wanted_levels(const wt_scene *sc, const unsigned char (*seen)[WT_PYRAMID_MAX_LEVELS + 1],
                          unsigned char (*want)[WT_PYRAMID_MAX_LEVELS + 1])
{
    int jx, jy, t;
    memset(want, 0, sizeof(unsigned char[WT_PYRAMID_MAX_LEVELS + 1][WT_PYRAMID_MAX_LEVELS + 1]));
    want[0][0] = 1;
    for (jx = 0; jx <= WT_PYRAMID_MAX_LEVELS; jx++)
        for (jy = 0; jy <= WT_PYRAMID_MAX_LEVELS; jy++)
            for (t = 0; seen[jx][jy] && t <= sc->params.max_depth; t++)
                want[jx - t > 0 ? jx - t : 0][jy - t > 0 ? jy - t : 0] = 1;
}

/* Memory of the levels in want for a pw x ph period (an estimate: the
 * levels of sizes that do not halve keep a little more). */
static double levels_bytes(const unsigned char (*want)[WT_PYRAMID_MAX_LEVELS + 1], size_t pw,
                           size_t ph, int channels)
{
    double bytes = 0;
    int jx, jy;
    for (jx = 0; jx <= WT_PYRAMID_MAX_LEVELS; jx++)
        for (jy = 0; jy <= WT_PYRAMID_MAX_LEVELS; jy++)
            if (want[jx][jy])
                bytes += ceil((double)pw / ldexp(1, jx)) * ceil((double)ph / ldexp(1, jy)) *
                         channels * sizeof(double);
    return bytes;
}

/* The sheared pyramids together hold at most this much (or the
 * texture's level 0 in double, when that is more): the shears that the most
 * pixels chose come first, the others' pixels are sampled unsheared. */
#define SHEAR_BUDGET_BYTES (64.0 * 1048576.0)
/* A shear is used where its pixels save this many samples per texel of
 * its texture (the pyramid's build reads each texel a few times per level). */
#define SHEAR_MIN_GAIN 4.0

/* The pre-pass of an interp warp, shared by its workers. */
typedef unsigned char level_set[WT_PYRAMID_MAX_LEVELS + 1][WT_PYRAMID_MAX_LEVELS + 1];
typedef struct prepass {
    wt_scene *sc;
    level_set *seen;      /* per worker, WT_SHEAR_COUNT sets: the levels asked */
    double *row_saved;    /* per row, WT_SHEAR_COUNT sums: the samples saved */
} prepass;

/* Row y of the pre-pass: each pixel's levels in the texture (every pixel: a
 * sheared one falls back to it where its details reach finer levels than
 * the shear's pyramid holds), its shear (lib/interp_shear.c) and its levels
 * there; its plan. */
static void prepass_row(void *arg, int worker, size_t y)
{
    const prepass *pp = arg;
    const wt_scene *sc = pp->sc;
    level_set *seen = pp->seen + (size_t)worker * WT_SHEAR_COUNT;
    double *saved = pp->row_saved + y * WT_SHEAR_COUNT;
    size_t x;
    for (x = 0; x < sc->out_w; x++) {
        const double x0 = (double)x + 0.5, y0 = (double)y + 0.5;
        double saving = 0, u, v;
        int lv[2], build[4], k = 0, probe;
        if (wt_interp_pixel_levels(sc, x0, y0, WT_PYRAMID_MAX_LEVELS, lv, build, &probe, &u, &v)) {
            seen[0][lv[0]][lv[1]] = 1;
            if (probe)   /* wt_interp_shear_choose at the same probe */
                k = wt_interp_shear_at_probe(sc, u, v, &saving);
        }
        if (sc->plan)
            sc->plan[y * sc->out_w + x] = wt_interp_plan_make(build, k > 0 ? k : 0);
        if (k <= 0 || !sc->shear[k])
            continue;   /* none, or its mapping was refused: wt_warp_pixel finds no scene */
        saved[k] += saving;
        if (wt_interp_levels_of_pixel(sc->shear[k], x0, y0, WT_PYRAMID_MAX_LEVELS, lv))
            seen[k][lv[0]][lv[1]] = 1;
    }
}

/* The interp method's part of the scene: the levels the pixels ask for
 * (each pixel's sampled pair and the steps of its refinement towards
 * (0, 0)), in the texture and in the shears its pixels choose, the
 * pyramids with just those, and the texture's range. */
static wt_status scene_interp(wt_context *ctx, wt_scene *sc)
{
    const wt_texture_view *tv = &sc->tex;
    const size_t n = tv->width * tv->height;
    const int nworkers = wt_warp_thread_count(sc->params.threads);
    level_set *seen = calloc((size_t)nworkers * WT_SHEAR_COUNT, sizeof *seen), want;
    double *row_saved = calloc(sc->out_h * WT_SHEAR_COUNT, sizeof *row_saved);
    double saved[WT_SHEAR_COUNT];   /* per shear: the samples its pixels save */
    double budget = fmax(SHEAR_BUDGET_BYTES,
                         (double)tv->pw * (double)tv->ph * tv->channels * sizeof(double));
    prepass pp;
    int c, k, wk, jx, jy;
    size_t i, y;
    wt_status st = WT_OK;
    /* The plan: only for homographies, whose footprints wt_interp_footprint
     * gives (the build's levels are those of its probe). */
    if (!sc->map.forward)
        sc->plan = malloc(sc->out_w * sc->out_h * sizeof *sc->plan);
    if (!seen || !row_saved || (!sc->map.forward && !sc->plan)) {
        free(seen);
        free(row_saved);
        return wt_fail(ctx, WT_ERR_OUT_OF_MEMORY, "warp: out of memory for the pre-pass");
    }
    /* Every shear a pixel may choose, before the workers look them up. */
    if (wt_interp_shears_apply(sc) && !sc->map.forward)
        for (k = 1; k < WT_SHEAR_COUNT; k++)
            if (wt_interp_shear_allowed(sc, k))
                sc->shear[k] = shear_scene(sc, k);
    pp.sc = sc;
    pp.seen = seen;
    pp.row_saved = row_saved;
    if ((st = wt_parallel_for(nworkers, sc->out_h, prepass_row, &pp)) != WT_OK) {
        free(seen);
        free(row_saved);
        return wt_fail(ctx, st, "warp: no lock for the pre-pass's threads");
    }
    /* The workers' sets into the first's; the rows' savings in row order,
     * so that the shears admitted do not depend on the thread count. */
    for (wk = 1; wk < nworkers; wk++)
        for (k = 0; k < WT_SHEAR_COUNT; k++)
            for (jx = 0; jx <= WT_PYRAMID_MAX_LEVELS; jx++)
                for (jy = 0; jy <= WT_PYRAMID_MAX_LEVELS; jy++)
                    seen[k][jx][jy] |= seen[(size_t)wk * WT_SHEAR_COUNT + (size_t)k][jx][jy];
    memset(saved, 0, sizeof saved);
    for (y = 0; y < sc->out_h; y++)
        for (k = 1; k < WT_SHEAR_COUNT; k++)
            saved[k] += row_saved[y * WT_SHEAR_COUNT + (size_t)k];
    free(row_saved);
    /* The shears no pixel chose. */
    for (k = 1; k < WT_SHEAR_COUNT; k++)
        if (sc->shear[k] && !(saved[k] > 0)) {
            free(sc->shear[k]);
            sc->shear[k] = NULL;
        }
    /* The texture's pyramid, then the shears' by the samples they save,
     * where that pays for their pyramid, within the budget; a shear's
     * pyramid is asked for no level with a cell under WT_SHEAR_FINEST_CELL
     * texels. */
    for (;;) {
        int best = sc->pyramid ? -1 : 0;
        wt_scene *vs;
        for (k = 1; k < WT_SHEAR_COUNT && best != 0; k++)
            if (sc->shear[k] && !sc->shear[k]->pyramid && (best < 0 || saved[k] > saved[best]))
                best = k;
        if (best < 0 || st != WT_OK)
            break;
        vs = best == 0 ? sc : sc->shear[best];
        wanted_levels(sc, (const unsigned char(*)[WT_PYRAMID_MAX_LEVELS + 1])seen[best], want);
        if (best > 0) {
            int tr, sh;
            size_t f;
            for (jx = 0; jx <= WT_PYRAMID_MAX_LEVELS; jx++)
                for (jy = 0; jy <= WT_PYRAMID_MAX_LEVELS; jy++)
                    if (ldexp(1, jx + jy) < WT_SHEAR_FINEST_CELL)
                        want[jx][jy] = 0;
            wt_shear_of_index(best, &tr, &sh);
            f = wt_shear_period_factor(tr, sh, tv->pw, tv->ph);
            /* Worth its pyramid: a sample costs about what a texel of the
             * pyramid's build does; ask for four times the texels saved. */
            if (saved[best] < SHEAR_MIN_GAIN * (double)tv->pw * (double)tv->ph * (double)f) {
                free(sc->shear[best]);
                sc->shear[best] = NULL;
                continue;
            }
            budget -= levels_bytes((const unsigned char(*)[WT_PYRAMID_MAX_LEVELS + 1])want,
                                   tr ? tv->pw * f : tv->pw, tr ? tv->ph : tv->ph * f,
                                   tv->channels);
            if (budget < 0) {
                free(sc->shear[best]);   /* over the budget: its pixels unsheared */
                sc->shear[best] = NULL;
                continue;
            }
        }
        st = wt_texture_pyramid_bands(ctx, sc->texture, sc->params.model, sc->params.border, best,
                                      (const unsigned char(*)[WT_PYRAMID_MAX_LEVELS + 1])want,
                                      &vs->pyramid, vs->band);
        if (st != WT_OK && best > 0) {
            /* A shear is an optimisation: one whose pyramid cannot be built
             * (out of memory) leaves its pixels unsheared, not the warp failed. */
            wt_clear_error(ctx);
            free(sc->shear[best]);
            sc->shear[best] = NULL;
            st = WT_OK;
        }
    }
    free(seen);
    if (st != WT_OK)
        return st;
    sc->half_range = 0;
    for (c = 0; c < tv->channels; c++) {
        double lo = INFINITY, hi = -INFINITY;
        for (i = 0; i < n; i++) {
            double v = tv->pixels[i * (size_t)tv->channels + (size_t)c];
            lo = v < lo ? v : lo;
            hi = v > hi ? v : hi;
        }
        if (tv->wrap == WT_WRAP_BORDER) {
            lo = fmin(lo, sc->params.border[c]);
            hi = fmax(hi, sc->params.border[c]);
        }
        if (0.5 * (hi - lo) > sc->half_range)
            sc->half_range = 0.5 * (hi - lo);
    }
    for (k = 1; k < WT_SHEAR_COUNT; k++)
        if (sc->shear[k])
            sc->shear[k]->half_range = sc->half_range;
    return WT_OK;
}

void wt_scene_release(wt_scene *sc)
{
    int k;
    if (!sc || sc->base)
        return;
    for (k = 0; k < WT_SHEAR_COUNT; k++) {
        free(sc->shear[k]);
        sc->shear[k] = NULL;
    }
    free(sc->plan);
    sc->plan = NULL;
}

wt_status wt_scene_init(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                        const wt_prefilter *filter, size_t out_w, size_t out_h,
                        const wt_warp_params *params, wt_scene *sc)
{
    wt_status st;
    int c;
    /* First: wt_scene_release reads the scene whatever the outcome. */
    memset(sc, 0, sizeof *sc);
    if (!tex || !map || !filter)
        return wt_fail(ctx, WT_ERR_NULL, "warp: the %s pointer is NULL",
                       !tex ? "texture" : !map ? "mapping" : "prefilter");
    if (out_w == 0 || out_h == 0 || out_w > WT_MAX_SIDE || out_h > WT_MAX_SIDE ||
        out_w * out_h > WT_MAX_PIXELS)
        return wt_fail(ctx, WT_ERR_SIZE,
                       "warp: output size %zu x %zu is outside 1..%zu per side, %zu pixels",
                       out_w, out_h, (size_t)WT_MAX_SIDE, (size_t)WT_MAX_PIXELS);
    if (params)
        sc->params = *params;
    else
        wt_warp_params_defaults(&sc->params);
    if ((st = check_filter(ctx, filter)) != WT_OK ||
        (st = check_params(ctx, &sc->params)) != WT_OK ||
        (st = scene_mapping(ctx, map, &sc->map)) != WT_OK)
        return st;
    /* interp, a prefilter with negative lobes (or an unknown one): a lattice
     * at most 1.5 filter scales (coarser, it no longer follows the lobes
     * and the interpolant can leave the data's range), and details kept to
     * 1e-3 at most (coarser, the details dropped along a horizon cut make
     * its sliver of near weight swing the pixel beyond the data's range). A
     * non-negative filter's weights cannot. */
    if (wt_interp_filter_signed(filter)) {
        sc->params.interp_alpha = fmin(sc->params.interp_alpha, 1.5);
        sc->params.detail_tol = fmin(sc->params.detail_tol, 1e-3);
    }
    if (sc->params.backend == WT_BACKEND_OPENCL && !ctx)
        return WT_ERR_NULL;   /* the OpenCL backend needs a context (and none to say it on) */

    /* Model only what the method needs: the decomposition for the wavelet
     * and direct-d6 methods, the pyramid (in wt_scene_prepare_interp) for
     * interp, nothing for direct. */
    if ((sc->params.method == WT_METHOD_WAVELET || sc->params.method == WT_METHOD_DIRECT_D6 ||
         (sc->params.method == WT_METHOD_INTERP && sc->params.model == WT_MODEL_D6)) &&
        (st = wt_texture_require(ctx, tex)) != WT_OK)
        return st;
    sc->texture = tex;
    wt_texture_get_view(tex, &sc->tex);
    sc->filter = *filter;
    sc->filter_half_side = wt_prefilter_half_side(filter);
    sc->h_integral = wt_prefilter_screen_integral(sc);
    /* The midpoint rule's error on T_rec falls like the step squared: 1/8 of
     * a texel is good to ~1e-4 on sharp edges; the D6 model's magnified
     * pixels take 1/16 below tol 1e-4 and 1/32 below 1e-5 (16x the work). */
    sc->d6_step = sc->params.method != WT_METHOD_INTERP || sc->params.tol >= 1e-4 ? 0.125
                  : sc->params.tol >= 1e-5                                      ? 0.0625
                                                                                : 0.03125;
    sc->out_w = out_w;
    sc->out_h = out_h;
    /* Horizon rule: a point whose output pixel covers more than
     * horizon_periods periods (texture areas for clamp and border). */
    {
        /* texture areas: clamp's decomposed period has a margin (lib/texture.c) */
        const int bounded = sc->tex.wrap == WT_WRAP_CLAMP || sc->tex.wrap == WT_WRAP_BORDER;
        const double area = bounded ? (double)sc->tex.width * (double)sc->tex.height
                                    : (double)sc->tex.pw * (double)sc->tex.ph;
        sc->far_det = 1.0 / (sc->params.horizon_periods * area);
    }
    sc->near_inv_w = sc->map.forward ? 0 : 1.0 / cbrt(fabs(sc->map.det) / sc->far_det);
    for (c = 0; c < 4; c++)
        sc->far_value[c] = sc->tex.wrap == WT_WRAP_BORDER ? (double)sc->params.border[c]
                                                          : sc->tex.mean[c];
    if (sc->params.method == WT_METHOD_INTERP)
        return scene_interp(ctx, sc);
    if (sc->params.method == WT_METHOD_TRILINEAR || sc->params.method == WT_METHOD_EWA) {
        /* The MIP pyramid; ewa's weights, the prefilter along a radius of
         * its support at the table's squared radii. */
        int i;
        if ((st = wt_texture_mip(ctx, tex, &sc->mip)) != WT_OK)
            return st;
        for (i = 0; i < WT_EWA_TABLE; i++)
            sc->ewa_table[i] = wt_prefilter_eval(
                &sc->filter, sc->filter.radius * sqrt((i + 0.5) / WT_EWA_TABLE), 0);
    }
    return WT_OK;
}

const char *wt_method_name(wt_method method)
{
    switch (method) {
    case WT_METHOD_WAVELET: return "wavelet";
    case WT_METHOD_DIRECT: return "direct";
    case WT_METHOD_DIRECT_D6: return "direct-d6";
    case WT_METHOD_INTERP: return "interp";
    case WT_METHOD_BILINEAR: return "bilinear";
    case WT_METHOD_TRILINEAR: return "trilinear";
    case WT_METHOD_EWA: return "ewa";
    default: return "unknown";
    }
}

wt_status wt_warp(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                  const wt_prefilter *filter, size_t out_w, size_t out_h,
                  const wt_warp_params *params, float *out, wt_warp_stats *stats)
{
    wt_scene sc;
    double t_start = wt_seconds_now();
    wt_status st;

    wt_clear_error(ctx);
    if (!out)
        return wt_fail(ctx, WT_ERR_NULL, "warp: the output pointer is NULL");
    st = wt_scene_init(ctx, tex, map, filter, out_w, out_h, params, &sc);
    if (st == WT_OK)
        st = wt_warp_run(ctx, &sc, out, stats);
    wt_scene_release(&sc);
    if (st == WT_OK && stats)
        stats->total_seconds = wt_seconds_now() - t_start;
    return st;
}
