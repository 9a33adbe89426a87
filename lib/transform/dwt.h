/* Internal D6 lifting on the CPU (lib/transform/dwt.c). */
#ifndef WT_DWT_H
#define WT_DWT_H
#include "wavetex.h"

/* Resolves WT_LEVELS_MAX and checks a level count against the rule;
 * returns -1 when `levels` is not allowed. */
int wt_dwt_resolve_levels_2d(size_t w, size_t h, int levels);

/* OpenCL 2-D transform (lib/transform/dwt_opencl.c). */
wt_status wt_dwt2d_opencl(wt_context *ctx, wt_precision precision, wt_direction dir,
                          void *plane, size_t width, size_t height, int levels);
#endif
