/* Building and freeing CRS matrices (the struct is public: wavetex.h). */
#ifndef WT_CRS_H
#define WT_CRS_H
#include "wavetex.h"

/* Builds `out` from a rows x cols window of `channels` dense planes.
 * Element (r, c) of channel ch is planes[ch * plane_size + (y0 + r) * stride + x0 + c].
 * An entry is stored where keep[(y0 + r) * stride + x0 + c] is non-zero, or,
 * when keep is NULL, where any channel is non-zero. Returns
 * WT_ERR_OUT_OF_MEMORY or WT_OK; `out` is always safe to wt_crs_free. */
wt_status wt_crs_build(wt_crs *out, const float *planes, size_t plane_size, int channels,
                       size_t stride, size_t x0, size_t y0, int32_t rows, int32_t cols,
                       const unsigned char *keep);

/* Adds the stored entries into the dense planes (same layout as above). */
void wt_crs_scatter(const wt_crs *m, double *planes, size_t plane_size, size_t stride,
                    size_t x0, size_t y0);

void wt_crs_free(wt_crs *m); /* frees the arrays, leaves an empty matrix */

#endif
