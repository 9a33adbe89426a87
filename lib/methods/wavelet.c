/* The wavelet method for one output pixel: build the filter's sparse
 * representation (lib/methods/wavelet_filter.c), then merge it with the
 * texture's CRS matrices level by level and subband by subband (Eq. 11,
 * Fig. 1), here or on the device (lib/merge/merge_opencl.c, driven by
 * lib/warp/tiles.c). */
#include "common/clock.h"
#include "common/context.h"
#include "texture/crs.h"
#include "merge/merge.h"
#include "scene/scene.h"
#include "methods/wavelet.h"

#include <stdlib.h>
#include <string.h>

/* Per worker thread: the refinement's buffers, the filter representation
 * and the lazily filled rho tables (so no table is shared between threads). */
struct wt_wavelet_work {
    wt_filter_build *build;
    wt_rho_tables *rho;
    wt_filter_rep rep;
};

wt_wavelet_work *wt_wavelet_work_create(const wt_scene *sc)
{
    wt_wavelet_work *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    w->build = wt_filter_build_create();
    w->rho = wt_rho_tables_create(sc->params.patch_levels);
    if (!w->build || !w->rho) {
        wt_wavelet_work_free(w);
        return NULL;
    }
    return w;
}

void wt_wavelet_work_free(wt_wavelet_work *w)
{
    int j, b;
    if (!w)
        return;
    wt_filter_build_free(w->build);
    wt_rho_tables_free(w->rho);
    for (j = 0; j <= WT_MAX_LEVELS; j++)
        for (b = 0; b < 4; b++)
            wt_crs_free(&w->rep.bands[j][b]);
    free(w);
}

const wt_filter_rep *wt_wavelet_work_rep(const wt_wavelet_work *w)
{
    return &w->rep;
}

wt_status wt_pixel_wavelet_build(const wt_scene *sc, wt_wavelet_work *w, const wt_footprint *fp,
                                 double x0, double y0, double sum[4], double *weight,
                                 wt_pixel_stats *st)
{
    double t0 = wt_seconds_now();
    int depth;
    double near = sc->h_integral - fp->sky_weight - fp->far_weight, box[4];
    wt_status s = wt_filter_build_run(w->build, sc, w->rho, fp, x0, y0, near > 0 ? near : 0.0,
                                      &w->rep, &depth);
    if (s != WT_OK)
        return s;
    memset(sum, 0, 4 * sizeof *sum);
    *weight = w->rep.integral;
    if (wt_texture_model_box(&sc->tex, box) &&
        !(fp->u0 >= box[0] && fp->v0 >= box[1] && fp->u1 <= box[2] && fp->v1 <= box[3])) {
        /* The near weight outside the represented box is the whole near
         * weight (screen space) less the represented part inside. Border:
         * it takes the border colour. Clamp: the mean of the clamped T_rec
         * over the outside part by screen quadrature (docs/resampling.md).
         * Either way a constant texture still comes back exact. */
        double outside = (near > 0 ? near : 0.0) - w->rep.integral, value[4];
        int c;
        if (outside > 0) {
            if (sc->tex.wrap == WT_WRAP_BORDER) {
                for (c = 0; c < sc->tex.channels; c++)
                    value[c] = (double)sc->params.border[c];
            } else if (wt_clamp_outside_mean(sc, x0, y0, value) == 0) {
                /* no quadrature point fell outside: a sliver; drop it */
                outside = 0;
            }
            for (c = 0; c < sc->tex.channels; c++)
                sum[c] += value[c] * outside;
            *weight += outside;
        }
    }
    if (st) {
        st->patches = w->rep.patches;
        st->filter_coefs = w->rep.coefficients;
        st->build_seconds = wt_seconds_now() - t0;
    }
    return WT_OK;
}

void wt_pixel_wavelet_merge(const wt_scene *sc, const wt_wavelet_work *w, double sum[4],
                            wt_pixel_stats *st)
{
    double t0 = wt_seconds_now();
    size_t pairs = 0;
    int j, b;
    for (j = 0; j <= sc->tex.levels; j++)
        for (b = 0; b < 4; b++) {
            const wt_crs *tb = wt_texture_band(sc->texture, j, (wt_subband)b);
            if (tb)
                pairs += wt_crs_merge(&w->rep.bands[j][b], tb, sum);
        }
    if (st) {
        st->merge_pairs = pairs;
        st->merge_seconds = wt_seconds_now() - t0;
    }
}

static void *wavelet_work_create(const wt_scene *sc)
{
    return wt_wavelet_work_create(sc);
}

static void wavelet_work_free(void *work)
{
    wt_wavelet_work_free(work);
}

static wt_status wavelet_pixel(const wt_scene *sc, void *work, int merge_here,
                               const wt_pixel_at *at, wt_footprint *fp, double sum[4],
                               double *weight, wt_pixel_stats *ps)
{
    wt_status st = wt_footprint_of(sc, at->x0, at->y0, fp);
    if (st != WT_OK || !fp->has_near)
        return st;
    st = wt_pixel_wavelet_build(sc, work, fp, at->x0, at->y0, sum, weight, ps);
    if (st == WT_OK && merge_here)
        wt_pixel_wavelet_merge(sc, work, sum, ps);
    return st;
}

const wt_method_ops wt_method_wavelet = { "wavelet", wt_method_always, NULL, wavelet_work_create,
                                          wavelet_work_free, wavelet_pixel };
