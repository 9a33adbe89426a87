/* The interp method (docs/resampling.md, "The interp method"): the
 * scene's pre-pass (each pixel's levels and shear, then the pyramids with
 * just the levels asked for) and one pixel: its footprint, in a sheared
 * texture where that saves samples (lib/methods/interp_shear.c), the
 * filter sampled on a pyramid level's lattice with details where one level
 * is not enough (lib/methods/interp_filter.c), and its merge with the
 * pyramid, here or on the device (lib/methods/interp_opencl.c). */
#include "common/clock.h"
#include "common/parallel.h"
#include "methods/interp.h"
#include "methods/method.h"
#include "texture/texture.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
static void wanted_levels(const wt_scene *sc,
                          const unsigned char (*seen)[WT_PYRAMID_MAX_LEVELS + 1],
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
            continue;   /* none, or its mapping was refused: interp_pixel finds no scene */
        saved[k] += saving;
        if (wt_interp_levels_of_pixel(sc->shear[k], x0, y0, WT_PYRAMID_MAX_LEVELS, lv))
            seen[k][lv[0]][lv[1]] = 1;
    }
}

/* The interp method's part of the scene: the levels the pixels ask for
 * (each pixel's sampled pair and the steps of its refinement towards
 * (0, 0)), in the texture and in the shears its pixels choose, the
 * pyramids with just those, and the texture's range. */
static wt_status interp_prepare(wt_context *ctx, wt_scene *sc)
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
        *redo = 1;   /* interp_pixel builds the pixel unsheared */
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

static wt_status interp_pixel(const wt_scene *sc, void *work, int merge_here,
                              const wt_pixel_at *at, wt_footprint *fp, double sum[4],
                              double *weight, wt_pixel_stats *ps)
{
    const double x0 = at->x0, y0 = at->y0;
    const wt_scene *base = sc;
    const uint32_t plan = sc->plan ? sc->plan[at->y * sc->out_w + at->x] : 0;
    /* A footprint along a diagonal: the same sum in a sheared texture,
     * merged here (the device holds the texture's pyramid only). */
    const int k = plan ? wt_interp_plan_shear(plan) : wt_interp_shear_choose(sc, x0, y0, NULL);
    int redo = 0;
    wt_status st;
    if (k > 0 && sc->shear[k]) {
        sc = sc->shear[k];
        merge_here = 1;
        ps->sheared = 1;
    }
    /* A homography's footprint from its near polygon; the plan's levels are
     * the texture's, not a shear's. */
    st = wt_interp_pixel_footprint(sc, sc == base ? plan : 0, x0, y0, fp);
    if (st != WT_OK || !fp->has_near)
        return st;
    st = interp_near(sc, base, work, merge_here, fp, x0, y0, sum, weight, ps, &redo);
    if (st == WT_OK && redo) {
        /* The sheared texture lacks a fine level this pixel's details
         * reach: the pixel in the texture's own. */
        sc = base;
        ps->sheared = 0;
        memset(fp, 0, sizeof *fp);
        if ((st = wt_interp_pixel_footprint(sc, plan, x0, y0, fp)) != WT_OK)
            return st;
        memset(sum, 0, 4 * sizeof *sum);
        *weight = 0;
        st = fp->has_near ? interp_near(sc, base, work, merge_here, fp, x0, y0, sum, weight, ps,
                                        &redo)
                          : WT_OK;
    }
    return st;
}

/* The D6 model reads T_rec; the texel model the texels alone. */
static int interp_needs_decomposition(const wt_warp_params *params)
{
    return params->model == WT_MODEL_D6;
}

static void *interp_work_create(const wt_scene *sc)
{
    (void)sc;
    return wt_interp_work_create();
}

static void interp_work_free(void *work)
{
    wt_interp_work_free(work);
}

const wt_method_ops wt_method_interp = { "interp", interp_needs_decomposition, interp_prepare,
                                         interp_work_create, interp_work_free, interp_pixel };
