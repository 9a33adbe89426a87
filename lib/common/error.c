/* The detailed-message store of a context (sqlite errmsg style): every
 * stage records why it failed here, and the caller reads it with
 * wt_context_errmsg. */
#include "common/context.h"

#include <stdarg.h>
#include <stdio.h>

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
