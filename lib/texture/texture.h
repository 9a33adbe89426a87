/* Internal view of a texture for the resamplers (lib/texture/texture.c). */
#ifndef WT_TEXTURE_H
#define WT_TEXTURE_H
#include "wavetex.h"

typedef struct wt_texture_view {
    size_t width, height;    /* the input */
    size_t pw, ph;           /* period of the decomposed image */
    int channels, levels, project;
    size_t level_w[WT_MAX_LEVELS + 1];  /* index period of each level's bands: halved */
    size_t level_h[WT_MAX_LEVELS + 1];  /* where even, kept where odd (lib/texture/texture.c) */
    wt_wrap wrap;
    const float *pixels;     /* width * height * channels, interleaved: the input texels */
    const float *v0;         /* channels planes of pw * ph: the V0 coefficients T0
                                (Eq. 8 applied, or the samples when project = 0) */
    double mean[4];          /* per-channel mean of the input texels */
} wt_texture_view;

void wt_texture_get_view(const wt_texture *tex, wt_texture_view *view);

/* Clamp: the decomposed period is the texture with a margin holding the
 * clamp extension (lib/texture/texture.c), so the D6 image T_rec of the period is
 * the clamp-extended texture's on [WT_CLAMP_LO, side + WT_CLAMP_HI] along
 * each axis, and beyond that it is constant along the axis (the edge row
 * or column's). The D6 methods read T_rec at a point clamped into it. */
#define WT_CLAMP_LO (-3.0)
#define WT_CLAMP_HI 5.0

/* Where the wavelet method's filter representation reads the decomposition
 * under the bounded wraps, box = {u0, v0, u1, v1}: clamp, the box above
 * (the rest of the filter's weight takes T_rec's constant extension);
 * border, the texture (the rest takes the border colour). 0 for periodic
 * and mirror, whose decomposition serves everywhere. */
int wt_texture_model_box(const wt_texture_view *tv, double box[4]);

/* The projection, decomposition and CRS matrices, built on first need
 * (the wavelet and direct-d6 methods, compression, wt_texture_band). The
 * view's v0 is valid only after it. Thread-safe. */
wt_status wt_texture_require(wt_context *ctx, const wt_texture *tex);

/* The interp method's pyramid of `model` with at least `levels` levels
 * built (border wrap: of that border colour), built or extended under the
 * texture's lock. Stays valid until the texture is compressed or freed. */
#include "texture/pyramid.h"
wt_status wt_texture_pyramid(wt_context *ctx, const wt_texture *tex, wt_texel_model model,
                             const float border[4], int levels, const wt_pyramid **out);
/* The same with the levels (jx, jy) marked in need (anisotropic ones
 * too); bands (may be NULL) receives every level built at that moment
 * (NULL for the others), read under the lock: a warp checks availability
 * there, not in the pyramid, which concurrent warps may be extending.
 * shear: that sheared texture's pyramid (lib/texture/pyramid.h), 0 the texture's. */
wt_status wt_texture_pyramid_bands(wt_context *ctx, const wt_texture *tex, wt_texel_model model,
                                   const float border[4], int shear,
                                   const unsigned char need[WT_PYRAMID_MAX_LEVELS + 1]
                                                          [WT_PYRAMID_MAX_LEVELS + 1],
                                   const wt_pyramid **out,
                                   const wt_pyr_level *bands[WT_PYRAMID_MAX_LEVELS + 1]
                                                            [WT_PYRAMID_MAX_LEVELS + 1]);

/* The baselines' MIP pyramid of the input texels (lib/texture/mip.h), built on
 * first need under the texture's lock; valid until the texture is freed
 * (compression leaves the input texels, and so the pyramid, as they are). */
struct wt_mip;
wt_status wt_texture_mip(wt_context *ctx, const wt_texture *tex, const struct wt_mip **out);

/* The levels built and the bytes held by p, one of tex's pyramids, read
 * under the texture's lock: a warp on another thread may be extending it. */
struct wt_pyramid;
void wt_texture_pyramid_usage(const wt_texture *tex, const struct wt_pyramid *p, int *levels,
                              size_t *bytes);

#endif
