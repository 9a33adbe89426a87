/* The methods stage: every resampling method behind one small interface,
 * the table the warp driver (lib/warp/) finds them in, and the per-pixel
 * pieces that methods share. A method computes the near part of one output
 * pixel: per channel, the integral of F_near (the warped prefilter where
 * the plane is near) against its texture model in sum[], and the same
 * integral against the constant 1 in *weight, so that the driver's
 * combination with the far part and the sky returns constants exactly
 * (docs/resampling.md). Adding a method: docs/architecture.md. */
#ifndef WT_METHOD_H
#define WT_METHOD_H

#include "common/context.h"
#include "scene/scene.h"

/* What a method counts for one pixel (summed into wt_warp_stats). */
typedef struct wt_pixel_stats {
    size_t patches, filter_coefs, merge_pairs, texels, samples;
    int level;                 /* interp: the sampled level */
    int merge_pending;         /* interp: the work's representation is this pixel's
                                  and its merge was left to the caller (not where
                                  the pixel took the nearest texel or direct-d6) */
    double error;              /* interp: the error estimate */
    int sheared;               /* interp: sampled in a sheared texture */
    double build_seconds, merge_seconds;
} wt_pixel_stats;

/* The baselines' near part (bilinear, trilinear, ewa; lib/baseline.c):
 * their value at the pixel times the near weight of the screen quadrature. */
wt_status wt_pixel_baseline(const wt_scene *sc, const wt_footprint *fp, double x0, double y0,
                            double sum[4], double *weight, wt_pixel_stats *st);

/* Texel-centre sum (d6 = 0) or the integral against the D6 reconstruction
 * (d6 = 1) (lib/methods/direct.c). */
wt_status wt_pixel_direct(const wt_scene *sc, const wt_footprint *fp, double x0, double y0,
                          int d6, double sum[4], double *weight, wt_pixel_stats *st);

/* The texel-centre sum's magnification fallback (lib/methods/direct.c): when no
 * texel centre carries weight, the texel containing tau^-1(x0) with the
 * near weight. */
void wt_pixel_nearest_texel(const wt_scene *sc, const wt_footprint *fp, double x0, double y0,
                            double sum[4], double *weight);


/* One output pixel as the driver hands it to a method. */
typedef struct wt_pixel_at {
    size_t x, y;               /* the pixel */
    double x0, y0;             /* its centre, (x + 1/2, y + 1/2) */
} wt_pixel_at;

/* A method. Every hook but `pixel` may be NULL (nothing to do). */
typedef struct wt_method_ops {
    const char *name;          /* as wt_method_name and the CLI's --method */
    /* 1 when the method reads the texture's D6 decomposition, which the
     * driver builds (once per texture) before the scene. */
    int (*needs_decomposition)(const wt_warp_params *params);
    /* The method's part of the scene, after the common part: pyramids,
     * tables, pre-passes. Messages go on ctx. */
    wt_status (*prepare)(wt_context *ctx, wt_scene *sc);
    /* A worker thread's buffers (NULL: out of memory), freed with work_free. */
    void *(*work_create)(const wt_scene *sc);
    void (*work_free)(void *work);
    /* The pixel's footprint into fp and, where it has a near part, that
     * part's sums into sum[] (zeroed by the caller) and *weight. With
     * merge_here 0 a method whose merge the device runs (wavelet, interp)
     * leaves it to the driver (lib/warp/tiles.c). */
    wt_status (*pixel)(const wt_scene *sc, void *work, int merge_here, const wt_pixel_at *at,
                       wt_footprint *fp, double sum[4], double *weight, wt_pixel_stats *ps);
} wt_method_ops;

/* A needs_decomposition for the methods that always read it. */
static inline int wt_method_always(const wt_warp_params *params)
{
    (void)params;
    return 1;
}

/* The method's entry in the table (lib/methods/methods.c); NULL for a value
 * that names no method. */
const wt_method_ops *wt_method_ops_of(wt_method method);

/* The table's rows, one per method file. */
extern const wt_method_ops wt_method_wavelet;    /* lib/methods/wavelet.c */
extern const wt_method_ops wt_method_direct;     /* lib/methods/direct.c */
extern const wt_method_ops wt_method_direct_d6;  /* lib/methods/direct.c */
extern const wt_method_ops wt_method_interp;     /* lib/methods/interp.c */
extern const wt_method_ops wt_method_bilinear;   /* lib/methods/baseline.c */
extern const wt_method_ops wt_method_trilinear;  /* lib/methods/baseline.c */
extern const wt_method_ops wt_method_ewa;        /* lib/methods/baseline.c */

#endif
