/* The merge stage: a pixel's filter, in the texture's sparse (CRS) layout,
 * against the texture's coefficients (Eq. 11, Fig. 1 of the paper): on the
 * host here (lib/merge/merge.c), on the device in lib/merge/merge_opencl.c. */
#ifndef WT_MERGE_H
#define WT_MERGE_H
#include "wavetex.h"

/* A pixel's filter as the wavelet method builds it (lib/methods/): per-level
 * windows of scaling coefficients, then per-level and -subband detail
 * windows after the convolve-downsample sweep, folded onto the texture's
 * periodic grids and stored as CRS matrices like the texture's. */
typedef struct wt_filter_rep {
    int levels;                               /* the texture's L */
    wt_crs bands[WT_MAX_LEVELS + 1][4];       /* as wt_texture_band */
    double integral;                          /* <1, F_rep>, read off s */
    size_t coefficients;                      /* stored entries */
    size_t patches;
} wt_filter_rep;

/* Adds sum over matching (row, column) of filter * texture into sum[0..channels)
 * and returns the number of matching pairs. */
size_t wt_crs_merge(const wt_crs *filter, const wt_crs *texture, double *sum);

/* One filter row of `row`: entries f .. f_end - 1 of (col, val), columns
 * ascending, against the same row of `texture` (which must hold it). The
 * walk of Fig. 1 that both wt_crs_merge and the packed-tile reference use. */
size_t wt_crs_merge_row(const int32_t *col, const float *val, int32_t f, int32_t f_end,
                        const wt_crs *texture, int32_t row, double *sum);

#endif
