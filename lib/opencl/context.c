/* The context's lifetime: created empty, its OpenCL state opened on first
 * use (lib/opencl/device.c) and released with it. */
#include "common/context.h"
#include "opencl/device.h"

#include <stdlib.h>

wt_status wt_context_create(wt_context **out)
{
    wt_context *ctx;
    if (!out)
        return WT_ERR_NULL;
    *out = NULL;
    ctx = calloc(1, sizeof *ctx);
    if (!ctx)
        return WT_ERR_OUT_OF_MEMORY;
    *out = ctx;
    return WT_OK;
}

void wt_context_free(wt_context *ctx)
{
    if (!ctx)
        return;
    wt_context_release_opencl(ctx);
    free(ctx);
}
