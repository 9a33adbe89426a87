/* The scene of one warp call: the inputs validated, and what the call fixes
 * once (the texture's view, the mapping, the prefilter's quadrature, the
 * horizon rule), then the method's own part (wt_method_ops.prepare). */
#include "common/parallel.h"
#include "methods/interp.h"
#include "texture/texture.h"
#include "warp/warp.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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

/* The normalisation's integral of h (wt_prefilter_screen_integral): a
 * user's function can be NaN, or vanish on the whole quadrature, where the
 * division by it would leave every pixel to the nearest-texel fallback
 * with WT_OK. Refused instead; the built-in kinds have weight by
 * construction (a narrow gaussian's point sampling is its limit). */
static wt_status check_filter_weight(wt_context *ctx, const wt_scene *sc)
{
    if (sc->filter.kind != WT_FILTER_USER)
        return WT_OK;
    if (!isfinite(sc->h_integral))
        return wt_fail(ctx, WT_ERR_NON_FINITE,
                       "warp: user prefilter is not finite over its support (its integral "
                       "on a %d x %d grid over radius %g is %g)",
                       WT_FP_QUAD, WT_FP_QUAD, sc->filter.radius, sc->h_integral);
    if (!(sc->h_integral > 0))
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "warp: user prefilter has no weight (its integral on a %d x %d grid "
                       "over radius %g is %g, not > 0)",
                       WT_FP_QUAD, WT_FP_QUAD, sc->filter.radius, sc->h_integral);
    return WT_OK;
}

static wt_status check_params(wt_context *ctx, const wt_warp_params *p)
{
    int c;
    if (!wt_method_ops_of(p->method))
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

    /* Model only what the method needs: the decomposition where its
     * needs_decomposition says so (wavelet, direct-d6, interp's D6 model),
     * the rest (interp's pyramids, the baselines' MIP pyramid) in its
     * prepare; nothing for direct. */
    sc->method = wt_method_ops_of(sc->params.method);   /* check_params: one of the table's */
    if (sc->method->needs_decomposition && sc->method->needs_decomposition(&sc->params) &&
        (st = wt_texture_require(ctx, tex)) != WT_OK)
        return st;
    sc->texture = tex;
    wt_texture_get_view(tex, &sc->tex);
    sc->filter = *filter;
    sc->filter_half_side = wt_prefilter_half_side(filter);
    sc->h_integral = wt_prefilter_screen_integral(sc);
    if ((st = check_filter_weight(ctx, sc)) != WT_OK)
        return st;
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
    return sc->method->prepare ? sc->method->prepare(ctx, sc) : WT_OK;
}
