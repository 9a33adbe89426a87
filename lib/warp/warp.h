/* The warp stage, the driver of every method: the scene of a call
 * (lib/warp/scene.c), one output pixel, the method's near part combined
 * with the far part and the sky (lib/warp/pixel.c), and the loop over the
 * pixels in tiles on threads and the device (lib/warp/tiles.c). The public
 * entry, wt_warp, is lib/warp/warp.c. */
#ifndef WT_WARP_H
#define WT_WARP_H

#include "methods/method.h"
#include "scene/scene.h"

#define WT_WARP_MAX_TILE 1048576
#define WT_WARP_DEFAULT_TILE 1024

/* The output formula's numerator and denominator (docs/resampling.md):
 * value = num / den, or the fallback when den is 0. */
typedef struct wt_pixel_part {
    double num[4];
    double den;
} wt_pixel_part;

/* Validates the inputs of a warp and fills the scene: the common part,
 * then the method's (wt_method_ops.prepare) (lib/warp/scene.c). */
wt_status wt_scene_init(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                        const wt_prefilter *filter, size_t out_w, size_t out_h,
                        const wt_warp_params *params, wt_scene *sc);
/* Frees what wt_scene_init allocated (the shears' scenes); the scene
 * itself is the caller's. Accepts a scene whose init failed. */
void wt_scene_release(wt_scene *sc);

/* Everything of pixel (x, y) except, when merge_here is 0, the merge of the
 * wavelet and interp methods (whose sums the caller adds to num). work:
 * the thread's buffers from the method's work_create (NULL where it has
 * none). fp receives the footprint (lib/warp/pixel.c). */
wt_status wt_warp_pixel(const wt_scene *sc, void *work, int merge_here, size_t x, size_t y,
                        wt_pixel_part *part, wt_pixel_stats *ps, wt_footprint *fp);
/* The pixel's channels into o (lib/warp/pixel.c). */
void wt_warp_pixel_value(const wt_scene *sc, size_t x, size_t y, const wt_pixel_part *part,
                         float *o);
/* Every pixel in tiles on worker threads, the merge on the host or the
 * device; fills stats except total_seconds. Messages go on ctx
 * (lib/warp/tiles.c). */
wt_status wt_warp_run(wt_context *ctx, const wt_scene *sc, float *out, wt_warp_stats *stats);

#endif
