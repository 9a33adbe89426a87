/* A MIP pyramid of box-filtered levels, as GPUs build them: the baseline
 * methods `trilinear` and `ewa` (lib/methods/baseline.c) look their texels up in
 * it. Level 0 is the input's texels; level l + 1 averages the 2 x 2 blocks
 * of level l (the last row or column of an odd size averages the texels it
 * has), down to 1 x 1. Texel (i, j) of level l covers the input's extent
 * [i, i + 1) * width / width_l by [j, j + 1) * height / height_l, so every
 * level spans the same texture; a lookup applies the texture's wrap mode at
 * the level's own size (for sizes that do not halve, the periodic wrap of
 * a coarse level is the approximation GPUs make too). */
#ifndef WT_MIP_H
#define WT_MIP_H

#include "wavetex.h"

#include <stddef.h>
#include <stdint.h>

#define WT_MIP_MAX_LEVELS 64

typedef struct wt_mip {
    int levels;                          /* levels 0 .. levels - 1 */
    int channels;
    size_t width[WT_MIP_MAX_LEVELS], height[WT_MIP_MAX_LEVELS];
    float *texels[WT_MIP_MAX_LEVELS];    /* width * height * channels, interleaved */
} wt_mip;

/* The pyramid of `pixels` (width x height, channels interleaved). */
wt_status wt_mip_create(const float *pixels, size_t width, size_t height, int channels,
                        wt_mip **out);
void wt_mip_free(wt_mip *mip);

/* Texel (ix, iy) of `level` under the wrap (border: the border colour
 * outside), channels into out[]. */
void wt_mip_texel(const wt_mip *mip, wt_wrap wrap, const float border[4], int level, int64_t ix,
                  int64_t iy, double out[4]);

/* The bilinear interpolant of `level` at texture point (u, v), in the
 * input's texel units (texel centres of level 0 at integers + 1/2). */
void wt_mip_bilinear(const wt_mip *mip, wt_wrap wrap, const float border[4], int level,
                     double u, double v, double out[4]);

#endif
