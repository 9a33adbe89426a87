/* Merge of a filter CRS (1 channel) with a texture CRS of the same level and
 * subband (lib/merge.c). */
#ifndef WT_MERGE_H
#define WT_MERGE_H
#include "wavetex.h"

/* Adds sum over matching (row, column) of filter * texture into sum[0..channels)
 * and returns the number of matching pairs. */
size_t wt_crs_merge(const wt_crs *filter, const wt_crs *texture, double *sum);

#endif
