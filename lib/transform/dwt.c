/* The plain periodic D6 transform: level rule, argument checks, CPU lifting
 * (lib/transform/dwt_lifting.inc, instantiated for float and double) and the dispatch
 * to the OpenCL kernels. */
#include "common/context.h"
#include "common/d6.h"
#include "transform/dwt.h"

#include <stdlib.h>

#define REAL float
#define SUFFIX _f
#include "transform/dwt_lifting.inc"
#undef REAL
#undef SUFFIX

#define REAL double
#define SUFFIX _d
#include "transform/dwt_lifting.inc"
#undef REAL
#undef SUFFIX

int wt_dwt_levels_1d(size_t n)
{
    int levels = 0;
    while (n % 2 == 0 && n >= 6 && levels < WT_MAX_LEVELS) {
        n /= 2;
        levels++;
    }
    return levels;
}

int wt_dwt_levels_2d(size_t width, size_t height)
{
    int lx = wt_dwt_levels_1d(width), ly = wt_dwt_levels_1d(height);
    return lx < ly ? lx : ly;
}

int wt_dwt_resolve_levels_2d(size_t w, size_t h, int levels)
{
    int max = wt_dwt_levels_2d(w, h);
    if (levels == WT_LEVELS_MAX)
        return max;
    if (levels < 0 || levels > max)
        return -1;
    return levels;
}

static wt_status check_common(wt_context *ctx, wt_precision precision, wt_direction direction,
                              const void *data, size_t width, size_t height)
{
    if (!data)
        return wt_fail(ctx, WT_ERR_NULL, "dwt: data pointer is NULL");
    if (precision != WT_PRECISION_FLOAT && precision != WT_PRECISION_DOUBLE)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "dwt: unknown precision %d", (int)precision);
    if (direction != WT_FORWARD && direction != WT_INVERSE)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "dwt: unknown direction %d", (int)direction);
    if (width == 0 || height == 0 || width > WT_MAX_SIDE || height > WT_MAX_SIDE ||
        width * height > WT_MAX_PIXELS)
        return wt_fail(ctx, WT_ERR_SIZE, "dwt: size %zu x %zu is outside 1..%zu per side, %zu pixels",
                       width, height, (size_t)WT_MAX_SIDE, (size_t)WT_MAX_PIXELS);
    return WT_OK;
}

wt_status wt_dwt1d(wt_precision precision, wt_direction direction, void *data, size_t n, int levels)
{
    wt_status st = check_common(NULL, precision, direction, data, n, 1);
    int max = wt_dwt_levels_1d(n);
    if (st != WT_OK)
        return st;
    if (levels == WT_LEVELS_MAX)
        levels = max;
    if (levels < 0 || levels > max)
        return WT_ERR_INVALID_ARGUMENT;
    if (precision == WT_PRECISION_FLOAT)
        return dwt1d_cpu_f(data, n, levels, direction);
    return dwt1d_cpu_d(data, n, levels, direction);
}

wt_status wt_dwt2d(wt_context *ctx, wt_backend backend, wt_precision precision,
                   wt_direction direction, void *plane, size_t width, size_t height, int levels)
{
    wt_status st;
    int resolved;
    wt_clear_error(ctx);
    st = check_common(ctx, precision, direction, plane, width, height);
    if (st != WT_OK)
        return st;
    resolved = wt_dwt_resolve_levels_2d(width, height, levels);
    if (resolved < 0)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "dwt: %d levels requested; %zu x %zu allows at most %d (a level halves "
                       "both sides while each is even and >= 6)",
                       levels, width, height, wt_dwt_levels_2d(width, height));
    if (backend == WT_BACKEND_OPENCL) {
        if (!ctx)
            return WT_ERR_NULL;
        st = wt_context_opencl(ctx);
        if (st != WT_OK)
            return st;
        return wt_dwt2d_opencl(ctx, precision, direction, plane, width, height, resolved);
    }
    if (backend != WT_BACKEND_CPU)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "dwt: unknown backend %d", (int)backend);
    if (precision == WT_PRECISION_FLOAT)
        st = dwt2d_cpu_f(plane, width, height, resolved, direction);
    else
        st = dwt2d_cpu_d(plane, width, height, resolved, direction);
    if (st != WT_OK)
        return wt_fail(ctx, st, "dwt: out of memory for a %zu x %zu work buffer", width, height);
    return WT_OK;
}
