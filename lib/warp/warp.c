/* wt_warp, the library's entry to resampling: the scene
 * (lib/warp/scene.c), then every pixel (lib/warp/tiles.c). */
#include "common/clock.h"
#include "common/context.h"
#include "warp/warp.h"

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
