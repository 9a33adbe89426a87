/* Internal interfaces of the resampler: the scene of one warp call, the
 * footprint of one output pixel, and the per-pixel methods. See
 * docs/resampling.md for the conventions and the horizon rule. */
#ifndef WT_RESAMPLE_H
#define WT_RESAMPLE_H

#include "texture.h"
#include "wavetex.h"

#include <stdint.h>

/* Screen-space midpoint quadrature of the support square for the sky and
 * far weights: WT_FP_QUAD x WT_FP_QUAD cells (lib/footprint.c). */
#define WT_FP_QUAD 48

/* Entries of the ewa method's weight table (pbrt's size). */
#define WT_EWA_TABLE 128

/* Everything a warp call fixes once (lib/warp.c fills it). */
typedef struct wt_scene {
    const wt_texture *texture;
    wt_texture_view tex;
    wt_mapping map;
    wt_prefilter filter;
    double filter_half_side;   /* h vanishes outside [-s, s]^2 around the pixel centre */
    double h_integral;         /* integral of h over that square, by the footprint's
                                  screen quadrature, so it matches sky/far weights */
    /* That quadrature's cells, row by row: cell_prefix[j][i] is the sum of
     * h times the cell area over cells 0 .. i - 1 of row j (the same for
     * every pixel: the cells are relative to its centre), so that a run of
     * far or sky cells costs a subtraction (wt_footprint_far). */
    double cell_prefix[WT_FP_QUAD][WT_FP_QUAD + 1];
    wt_warp_params params;
    size_t out_w, out_h;
    /* Horizon rule: texture points with |det D tau| below this are "far";
     * = 1 / (horizon_periods * pw * ph). */
    double far_det;
    /* A homography's near limit of 1/W: points with 1/W >= this are near,
     * (far_det / |det H|)^(1/3) (interp's near polygon; 0 for callbacks). */
    double near_inv_w;
    /* Texture value used for the far part, per channel (docs/resampling.md). */
    double far_value[4];
    /* direct-d6's quadrature step in texels (wt_scene_init: 1/8; the interp
     * D6 model's magnified pixels use this integral, finer at fine tol). */
    double d6_step;
    /* interp: the texture's pyramid (levels 0 .. pyramid->levels) and half
     * the texture's range, max - min per channel, for the error estimate. */
    const struct wt_pyramid *pyramid;
    double half_range;
    /* The pyramid's levels (jx, jy) built when the warp started (NULL: not
     * built); indices 0..30 (WT_PYRAMID_MAX_LEVELS). */
    const struct wt_pyr_level *band[31][31];
    /* interp: the scene of each integer shear some pixel uses (index as
     * lib/interp_shear.c; NULL when unused), each the same warp of the
     * sheared texture, with its own mapping, pyramid and bands; a shear's
     * scene points back to this one (base, NULL here). wt_scene_release
     * frees them. */
    struct wt_scene *shear[1 + 4 * 16];   /* WT_SHEAR_COUNT (lib/pyramid.h) */
    const struct wt_scene *base;
    /* interp, homographies: each output pixel's plan from the pre-pass (row
     * by row, out_w * out_h entries, wt_interp_plan_*): its shear and its
     * levels in the texture, which the pre-pass finds anyway, so that its
     * build need not find them again. NULL in a shear's scene. */
    uint32_t *plan;
    /* trilinear and ewa: the texture's MIP pyramid (lib/mip.h); ewa: the
     * prefilter's profile h(R sqrt((i + 1/2) / N), 0) at the normalised
     * squared radii of the ellipse (lib/baseline.c). */
    const struct wt_mip *mip;
    double ewa_table[WT_EWA_TABLE];
} wt_scene;

/* ---- Mapping helpers (lib/mapping.c). Return 1 when the point is visible. */
int wt_map_forward(const wt_mapping *m, double u, double v, double *x, double *y);
int wt_map_inverse(const wt_mapping *m, double x, double y, double *u, double *v);
int wt_map_jacobian(const wt_mapping *m, double u, double v, double *det);

/* ---- Prefilter helpers (lib/prefilter.c). */
/* Half side of the square outside which h is zero. */
double wt_prefilter_half_side(const wt_prefilter *f);

/* The near part of the warped filter at texture point (u, v) for the pixel
 * centred at (x0, y0): |det D tau| h(tau(u) - x0) where the point is visible
 * and not far (|det D tau| >= far_det), else 0 (lib/footprint.c). */
double wt_warped_filter_near(const wt_scene *sc, double x0, double y0, double u, double v);

/* ---- Footprint of one output pixel (lib/footprint.c). */
typedef struct wt_footprint {
    int has_near;              /* some of h's support maps to the near plane */
    double u0, v0, u1, v1;     /* texture-space box holding the near part */
    double sky_weight;         /* integral of h beyond the horizon (screen quadrature) */
    double far_weight;         /* integral of h over the far part (screen quadrature) */
    double far_sum[4];         /* integral of h * texture over the far part (clamp: point
                                  samples; other wraps: far_value * far_weight) */
    int has_probe;             /* a near sample exists: */
    double probe_u, probe_v;   /* the preimage of the near sample nearest the pixel
                                  centre (the centre itself when it is near) */
    int poly_n;                /* interp, homographies: the near polygon of */
    double poly[16];           /* wt_interp_footprint, poly_n (u, v) vertices (at most
                                  8; 0: none kept, the build finds it again) */
    int planned;               /* interp: levels[] holds the pixel's levels from the
                                  warp's pre-pass (wt_scene.plan): */
    int levels[4];             /* finest x, y, then sampled x, y (wt_interp_build) */
} wt_footprint;

wt_status wt_footprint_of(const wt_scene *sc, double x0, double y0, wt_footprint *fp);
/* The sky and far weights (and the far part's integral against the far
 * texture) of pixel (x0, y0) added into fp, by midpoint quadrature of h over
 * the support square (part of wt_footprint_of). */
void wt_footprint_far(const wt_scene *sc, double x0, double y0, wt_footprint *fp);

/* The integral of h over its support square by the same screen quadrature
 * as the sky and far weights (for wt_scene.h_integral); fills
 * sc->cell_prefix. */
double wt_prefilter_screen_integral(wt_scene *sc);

/* ---- Per-pixel methods: the near part only. Each returns, per channel, the
 * integral of F_near against its texture model in sum[], and the same
 * integral against the constant 1 in *weight, so that the combination in
 * lib/warp.c returns constants exactly. */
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

/* Whether the method is one of the baselines (bilinear, trilinear, ewa). */
static inline int wt_method_is_baseline(wt_method m)
{
    return m == WT_METHOD_BILINEAR || m == WT_METHOD_TRILINEAR || m == WT_METHOD_EWA;
}

/* The baselines' near part (bilinear, trilinear, ewa; lib/baseline.c):
 * their value at the pixel times the near weight of the screen quadrature. */
wt_status wt_pixel_baseline(const wt_scene *sc, const wt_footprint *fp, double x0, double y0,
                            double sum[4], double *weight, wt_pixel_stats *st);

/* Texel-centre sum (d6 = 0) or the integral against the D6 reconstruction
 * (d6 = 1) (lib/direct.c). */
wt_status wt_pixel_direct(const wt_scene *sc, const wt_footprint *fp, double x0, double y0,
                          int d6, double sum[4], double *weight, wt_pixel_stats *st);

/* The texel-centre sum's magnification fallback (lib/direct.c): when no
 * texel centre carries weight, the texel containing tau^-1(x0) with the
 * near weight. */
void wt_pixel_nearest_texel(const wt_scene *sc, const wt_footprint *fp, double x0, double y0,
                            double sum[4], double *weight);

/* The D6 reconstruction T_rec at texture point (u, v) under the wrap mode
 * (clamp reads it at the clamped point, border gives the border colour), as
 * the direct-d6 method integrates it (lib/direct.c). */
void wt_d6_value_at(const wt_scene *sc, double u, double v, double out[4]);

/* Clamp wrap, wavelet method: the part of the near footprint whose preimage
 * lies outside the box its filter representation covers
 * (wt_texture_model_box), by the footprint's screen quadrature. Returns
 * its quadrature weight and, in mean[], the weighted mean of T_rec at the
 * clamped preimages (lib/footprint.c). */
double wt_clamp_outside_mean(const wt_scene *sc, double x0, double y0, double mean[4]);

/* The wavelet method (lib/wavelet_*.c). Work buffers are per thread. */
typedef struct wt_wavelet_work wt_wavelet_work;
struct wt_filter_rep;
wt_wavelet_work *wt_wavelet_work_create(const wt_scene *sc);   /* NULL: out of memory */
void wt_wavelet_work_free(wt_wavelet_work *w);
/* Builds the pixel's filter into the work (wt_wavelet_work_rep) and returns
 * what needs no merge: *weight = W_near, and in sum[] the part of the near
 * integral outside the texture (border, clamp), else 0. */
wt_status wt_pixel_wavelet_build(const wt_scene *sc, wt_wavelet_work *w, const wt_footprint *fp,
                                 double x0, double y0, double sum[4], double *weight,
                                 wt_pixel_stats *st);
/* Adds the C merge of the built filter with the texture into sum[]. */
void wt_pixel_wavelet_merge(const wt_scene *sc, const wt_wavelet_work *w, double sum[4],
                            wt_pixel_stats *st);
const struct wt_filter_rep *wt_wavelet_work_rep(const wt_wavelet_work *w);

/* Monotonic wall clock in seconds, for the timings in wt_warp_stats. */
double wt_seconds_now(void);

/* ---- One output pixel (lib/warp.c) and the loop over them (lib/warp_tiles.c). */
#define WT_WARP_MAX_THREADS 256
#define WT_WARP_MAX_TILE 1048576
#define WT_WARP_DEFAULT_TILE 1024

/* The output formula's numerator and denominator (docs/resampling.md):
 * value = num / den, or the fallback when den is 0. */
typedef struct wt_pixel_part {
    double num[4];
    double den;
} wt_pixel_part;

/* Validates the inputs of a warp and fills the scene (lib/warp.c). */
wt_status wt_scene_init(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                        const wt_prefilter *filter, size_t out_w, size_t out_h,
                        const wt_warp_params *params, wt_scene *sc);
/* Frees what wt_scene_init allocated (the shears' scenes); the scene
 * itself is the caller's. Accepts a scene whose init failed. */
void wt_scene_release(wt_scene *sc);

/* Everything of pixel (x, y) except, when merge_here is 0, the wavelet
 * merge (whose sums the caller adds to num). work: the thread's wavelet
 * buffers (wavelet method only). fp receives the footprint. */
struct wt_interp_work;
wt_status wt_warp_pixel(const wt_scene *sc, wt_wavelet_work *work, struct wt_interp_work *iwork,
                        int merge_here, size_t x, size_t y, wt_pixel_part *part,
                        wt_pixel_stats *ps, wt_footprint *fp);
/* The pixel's channels into o. */
void wt_warp_pixel_value(const wt_scene *sc, size_t x, size_t y, const wt_pixel_part *part,
                         float *o);
/* Every pixel in tiles on worker threads, the merge on the host or the
 * device; fills stats except total_seconds. Messages go on ctx. */
wt_status wt_warp_run(wt_context *ctx, const wt_scene *sc, float *out, wt_warp_stats *stats);
/* Worker threads for params.threads (0: every online core, at most
 * WT_WARP_MAX_THREADS). */
int wt_warp_thread_count(int requested);
/* fn(arg, worker, i) for every i in 0 .. count - 1, on nworkers threads (the
 * caller's among them), worker in 0 .. nworkers - 1; fn writes only its
 * item's or its worker's data. WT_ERR_OUT_OF_MEMORY when no lock could be
 * made (nothing ran). */
wt_status wt_parallel_for(int nworkers, size_t count, void (*fn)(void *arg, int worker, size_t i),
                          void *arg);

/* ---- D6 scaling function at arbitrary points (lib/phi_table.c): phi(t),
 * exact at dyadic points of step 2^-WT_PHI_TABLE_BITS, linear between. */
#define WT_PHI_TABLE_BITS 12
double wt_phi(double t);

#endif
