/* Context lifetime and the detailed-message store (sqlite errmsg style). */
#include "context.h"

#include <stdarg.h>
#include <stdio.h>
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

const char *wt_context_errmsg(const wt_context *ctx)
{
    return ctx ? ctx->errmsg : "";
}

void wt_clear_error(wt_context *ctx)
{
    if (ctx)
        ctx->errmsg[0] = '\0';
}

wt_status wt_fail(wt_context *ctx, wt_status status, const char *fmt, ...)
{
    if (ctx) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(ctx->errmsg, sizeof ctx->errmsg, fmt, ap);
        va_end(ap);
    }
    return status;
}
