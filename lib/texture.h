/* Internal view of a texture for the resamplers (lib/texture.c). */
#ifndef WT_TEXTURE_H
#define WT_TEXTURE_H
#include "wavetex.h"

typedef struct wt_texture_view {
    size_t width, height;    /* the input */
    size_t pw, ph;           /* period of the decomposed image */
    int channels, levels, project;
    wt_wrap wrap;
    const float *pixels;     /* width * height * channels, interleaved: the input texels */
    const float *v0;         /* channels planes of pw * ph: the V0 coefficients T0
                                (Eq. 8 applied, or the samples when project = 0) */
    double mean[4];          /* per-channel mean of the input texels */
} wt_texture_view;

void wt_texture_get_view(const wt_texture *tex, wt_texture_view *view);

#endif
