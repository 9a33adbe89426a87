/* wt_warp: validation, the scene, the loop over output pixels and the
 * combination of the near part (per method) with the far part and the sky
 * (docs/resampling.md). */
#include "context.h"
#include "texel.h"

#include <math.h>
#include <string.h>
#include <time.h>

void wt_warp_params_defaults(wt_warp_params *params)
{
    if (!params)
        return;
    memset(params, 0, sizeof *params);
    params->method = WT_METHOD_WAVELET;
    params->max_depth = 8;
    params->horizon_periods = 4;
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
}

static double now_seconds(void)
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
    if ((int)p->method < 0 || p->method > WT_METHOD_DIRECT_D6)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "warp: unknown method %d", (int)p->method);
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
    if (p->max_depth < 1 || p->max_depth > 16)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "warp: max_depth %d is outside 1..16",
                       p->max_depth);
    if (!isfinite(p->horizon_periods) || !(p->horizon_periods > 0))
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "warp: horizon_periods %g must be finite and > 0", p->horizon_periods);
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

typedef struct accum {
    double sum, max;
} accum;

static void accum_add(accum *a, double x)
{
    a->sum += x;
    if (x > a->max)
        a->max = x;
}

wt_status wt_warp(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                  const wt_prefilter *filter, size_t out_w, size_t out_h,
                  const wt_warp_params *params, float *out, wt_warp_stats *stats)
{
    wt_scene sc;
    wt_wavelet_work *work = NULL;
    accum patches = { 0, 0 }, coefs = { 0, 0 }, pairs = { 0, 0 }, texels = { 0, 0 };
    double t_start = now_seconds(), build_s = 0, merge_s = 0;
    wt_status st = WT_OK;
    size_t x, y;
    int c, nc;

    wt_clear_error(ctx);
    if (!tex || !map || !filter || !out)
        return wt_fail(ctx, WT_ERR_NULL, "warp: the %s pointer is NULL",
                       !tex ? "texture" : !map ? "mapping" : !filter ? "prefilter" : "output");
    if (out_w == 0 || out_h == 0 || out_w > WT_MAX_SIDE || out_h > WT_MAX_SIDE ||
        out_w * out_h > WT_MAX_PIXELS)
        return wt_fail(ctx, WT_ERR_SIZE,
                       "warp: output size %zu x %zu is outside 1..%zu per side, %zu pixels",
                       out_w, out_h, (size_t)WT_MAX_SIDE, (size_t)WT_MAX_PIXELS);
    memset(&sc, 0, sizeof sc);
    if (params)
        sc.params = *params;
    else
        wt_warp_params_defaults(&sc.params);
    if ((st = check_filter(ctx, filter)) != WT_OK || (st = check_params(ctx, &sc.params)) != WT_OK ||
        (st = scene_mapping(ctx, map, &sc.map)) != WT_OK)
        return st;

    sc.texture = tex;
    wt_texture_get_view(tex, &sc.tex);
    sc.filter = *filter;
    sc.filter_half_side = wt_prefilter_half_side(filter);
    sc.h_integral = wt_prefilter_screen_integral(&sc);
    sc.out_w = out_w;
    sc.out_h = out_h;
    /* Horizon rule: a point whose output pixel covers more than
     * horizon_periods periods (texture areas for clamp and border). */
    sc.far_det = 1.0 / (sc.params.horizon_periods * (double)sc.tex.pw * (double)sc.tex.ph);
    nc = sc.tex.channels;
    for (c = 0; c < 4; c++)
        sc.far_value[c] = sc.tex.wrap == WT_WRAP_BORDER ? (double)sc.params.border[c]
                                                        : sc.tex.mean[c];

    if (sc.params.method == WT_METHOD_WAVELET) {
        st = wt_wavelet_prepare(&sc);
        if (st != WT_OK) {
            wt_wavelet_release(&sc);
            return wt_fail(ctx, st,
                           "warp: the wavelet method could not be set up (texture wrap mode %d, "
                           "patch_levels %d): %s", (int)sc.tex.wrap, sc.params.patch_levels,
                           wt_status_string(st));
        }
        work = wt_wavelet_work_create(&sc);
        if (!work) {
            wt_wavelet_release(&sc);
            return wt_fail(ctx, WT_ERR_OUT_OF_MEMORY,
                           "warp: out of memory for the wavelet method's work buffers");
        }
    }

    for (y = 0; y < out_h && st == WT_OK; y++) {
        for (x = 0; x < out_w; x++) {
            double x0 = (double)x + 0.5, y0 = (double)y + 0.5;
            double sum[4] = { 0, 0, 0, 0 }, wn = 0, den, val[4] = { 0, 0, 0, 0 };
            wt_footprint fp;
            wt_pixel_stats ps;
            float *o = out + (y * out_w + x) * (size_t)nc;
            memset(&ps, 0, sizeof ps);
            st = wt_footprint_of(&sc, x0, y0, &fp);
            if (st != WT_OK) {
                wt_fail(ctx, st, "warp: pixel (%zu, %zu): footprint failed: %s", x, y,
                        wt_status_string(st));
                break;
            }
            if (fp.has_near) {
                if (sc.params.method == WT_METHOD_WAVELET)
                    st = wt_pixel_wavelet(&sc, work, &fp, x0, y0, sum, &wn, &ps);
                else
                    st = wt_pixel_direct(&sc, &fp, x0, y0,
                                         sc.params.method == WT_METHOD_DIRECT_D6, sum, &wn, &ps);
                if (st != WT_OK) {
                    if (st == WT_ERR_SIZE)
                        wt_fail(ctx, st,
                                "warp: pixel (%zu, %zu): footprint box [%g, %g] x [%g, %g] is too "
                                "large for the %s method (lower horizon_periods)",
                                x, y, fp.u0, fp.u1, fp.v0, fp.v1,
                                sc.params.method == WT_METHOD_WAVELET ? "wavelet" : "direct");
                    else
                        wt_fail(ctx, st, "warp: pixel (%zu, %zu): the %s method failed: %s", x, y,
                                sc.params.method == WT_METHOD_WAVELET ? "wavelet" : "direct",
                                wt_status_string(st));
                    break;
                }
            }
            den = wn + fp.far_weight + fp.sky_weight;
            if (den != 0 && isfinite(den)) {
                for (c = 0; c < nc; c++)
                    val[c] = (sum[c] + fp.far_sum[c] + sc.params.background[c] * fp.sky_weight) /
                             den;
            } else {
                fallback_value(&sc, x0, y0, val);
            }
            for (c = 0; c < nc; c++)
                o[c] = (float)val[c];
            accum_add(&patches, (double)ps.patches);
            accum_add(&coefs, (double)ps.filter_coefs);
            accum_add(&pairs, (double)ps.merge_pairs);
            accum_add(&texels, (double)ps.texels);
            build_s += ps.build_seconds;
            merge_s += ps.merge_seconds;
        }
        if (st == WT_OK && sc.params.progress)
            sc.params.progress(sc.params.progress_user, (double)(y + 1) / (double)out_h);
    }

    if (work)
        wt_wavelet_work_free(work);
    if (sc.params.method == WT_METHOD_WAVELET)
        wt_wavelet_release(&sc);
    if (st != WT_OK)
        return st;
    if (stats) {
        double n = (double)(out_w * out_h);
        memset(stats, 0, sizeof *stats);
        stats->pixels = out_w * out_h;
        stats->patches_mean = patches.sum / n;
        stats->patches_max = patches.max;
        stats->filter_coefs_mean = coefs.sum / n;
        stats->filter_coefs_max = coefs.max;
        stats->merge_pairs_mean = pairs.sum / n;
        stats->merge_pairs_max = pairs.max;
        stats->texels_mean = texels.sum / n;
        stats->texels_max = texels.max;
        stats->build_seconds = build_s;
        stats->merge_seconds = merge_s;
        stats->total_seconds = now_seconds() - t_start;
    }
    return WT_OK;
}
