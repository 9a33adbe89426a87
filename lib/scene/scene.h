/* The scene stage: what one warp call fixes (the texture's view, the
 * mapping, the prefilter and the horizon rule), the mapping and prefilter
 * helpers, and the footprint of one output pixel. See docs/resampling.md
 * for the conventions and the horizon rule, docs/architecture.md for the
 * stages. */
#ifndef WT_SCENE_H
#define WT_SCENE_H

#include "texture/texture.h"
#include "wavetex.h"

#include <stdint.h>

/* Screen-space midpoint quadrature of the support square for the sky and
 * far weights: WT_FP_QUAD x WT_FP_QUAD cells (lib/scene/footprint.c). */
#define WT_FP_QUAD 48

/* Texture coordinates beyond 2^50 texels hold no fraction of a texel, and
 * lattice or cell indices there overflow 64 bits: where a pixel's footprint
 * reaches that far, direct refuses it (WT_ERR_SIZE), interp and wavelet
 * leave its filter empty there, and ewa reads it at its point. */
#define WT_MAX_TEXEL_COORD 1125899906842624.0

/* Entries of the ewa method's weight table (pbrt's size). */
#define WT_EWA_TABLE 128

/* Everything a warp call fixes once (wt_scene_init, lib/warp/scene.c, fills it). */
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
    const struct wt_method_ops *method;   /* params.method's (lib/methods/method.h) */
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
    const struct wt_pyr_level *band[WT_PYRAMID_MAX_LEVELS + 1][WT_PYRAMID_MAX_LEVELS + 1];
    /* interp: the scene of each integer shear some pixel uses (index as
     * lib/methods/interp_shear.c; NULL when unused), each the same warp of the
     * sheared texture, with its own mapping, pyramid and bands; a shear's
     * scene points back to this one (base, NULL here). wt_scene_release
     * frees them. */
    struct wt_scene *shear[1 + 4 * 16];   /* WT_SHEAR_COUNT (lib/texture/pyramid.h) */
    const struct wt_scene *base;
    /* interp, homographies: each output pixel's plan from the pre-pass (row
     * by row, out_w * out_h entries, wt_interp_plan_*): its shear and its
     * levels in the texture, which the pre-pass finds anyway, so that its
     * build need not find them again. NULL in a shear's scene. */
    uint32_t *plan;
    /* trilinear and ewa: the texture's MIP pyramid (lib/texture/mip.h); ewa: the
     * prefilter's profile h(R sqrt((i + 1/2) / N), 0) at the normalised
     * squared radii of the ellipse (lib/methods/baseline.c). */
    const struct wt_mip *mip;
    double ewa_table[WT_EWA_TABLE];
} wt_scene;

/* ---- Mapping helpers (lib/scene/mapping.c). Return 1 when the point is visible. */
int wt_map_forward(const wt_mapping *m, double u, double v, double *x, double *y);
int wt_map_inverse(const wt_mapping *m, double x, double y, double *u, double *v);
int wt_map_jacobian(const wt_mapping *m, double u, double v, double *det);

/* ---- Prefilter helpers (lib/scene/prefilter.c). */
/* Half side of the square outside which h is zero. */
double wt_prefilter_half_side(const wt_prefilter *f);

/* The near part of the warped filter at texture point (u, v) for the pixel
 * centred at (x0, y0): |det D tau| h(tau(u) - x0) where the point is visible
 * and not far (|det D tau| >= far_det), else 0 (lib/scene/footprint.c). */
double wt_warped_filter_near(const wt_scene *sc, double x0, double y0, double u, double v);

/* ---- Footprint of one output pixel (lib/scene/footprint.c). */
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

/* Clamp wrap, wavelet method: the part of the near footprint whose preimage
 * lies outside the box its filter representation covers
 * (wt_texture_model_box), by the footprint's screen quadrature. Returns
 * its quadrature weight and, in mean[], the weighted mean of T_rec at the
 * clamped preimages (lib/scene/footprint.c). */
double wt_clamp_outside_mean(const wt_scene *sc, double x0, double y0, double mean[4]);

#endif
