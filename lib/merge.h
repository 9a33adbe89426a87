/* Merge of a filter CRS (1 channel) with a texture CRS of the same level and
 * subband (lib/merge.c). */
#ifndef WT_MERGE_H
#define WT_MERGE_H
#include "wavetex.h"

/* Adds sum over matching (row, column) of filter * texture into sum[0..channels)
 * and returns the number of matching pairs. */
size_t wt_crs_merge(const wt_crs *filter, const wt_crs *texture, double *sum);

/* One filter row of `row`: entries f .. f_end - 1 of (col, val), columns
 * ascending, against the same row of `texture` (which must hold it). The
 * walk of Fig. 1 that both wt_crs_merge and the packed-tile reference use. */
size_t wt_crs_merge_row(const int32_t *col, const float *val, int32_t f, int32_t f_end,
                        const wt_crs *texture, int32_t row, double *sum);

#endif
