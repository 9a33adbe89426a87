/* 2-D periodic D6 transform on the OpenCL device (kernels/transform/dwt.cl).
 *
 * Two device buffers A and B hold the full plane. A level on the block w x h:
 * forward = rows A -> B, then columns B -> A; inverse = columns A -> B, then
 * rows B -> A. Only the block is touched, so the finer levels' details stay in
 * A, and after every level the whole result is in A: one write at the start,
 * one read at the end. */
#include "common/context.h"
#include "transform/dwt.h"
#include "opencl/device.h"

#include <stdio.h>

enum { K_ROWS_FWD, K_COLS_FWD, K_ROWS_INV, K_COLS_INV, K_COUNT };
static const char *const kernel_names[K_COUNT] = { "dwt_rows_fwd", "dwt_cols_fwd",
                                                   "dwt_rows_inv", "dwt_cols_inv" };

typedef struct launch_limits {
    size_t item_max[2];        /* CL_DEVICE_MAX_WORK_ITEM_SIZES, first two */
    size_t kernel_wg[K_COUNT]; /* CL_KERNEL_WORK_GROUP_SIZE of each kernel */
} launch_limits;

/* The requested work-group size when it suits this launch, else NULL (the
 * runtime's choice), as wt_context_set_work_group documents. */
static const size_t *pick_local(const wt_context *ctx, const launch_limits *lim, int k,
                                const size_t global[2], size_t local[2])
{
    if (ctx->wg_x == 0 || ctx->wg_y == 0)
        return NULL;
    if (global[0] % ctx->wg_x != 0 || global[1] % ctx->wg_y != 0)
        return NULL;
    if (ctx->wg_x > lim->item_max[0] || ctx->wg_y > lim->item_max[1] ||
        ctx->wg_x > lim->kernel_wg[k] / ctx->wg_y)
        return NULL;
    local[0] = ctx->wg_x;
    local[1] = ctx->wg_y;
    return local;
}

static wt_status run_pass(wt_context *ctx, cl_kernel *kernels, const launch_limits *lim, int k,
                          cl_mem src, cl_mem dst, size_t stride, size_t w, size_t h, int level)
{
    /* Row passes: one item per (pair, row); column passes: per (column, pair). */
    int rows = k == K_ROWS_FWD || k == K_ROWS_INV;
    size_t global[2], local[2];
    const size_t *lp;
    cl_uint s = (cl_uint)stride, cw = (cl_uint)w, ch = (cl_uint)h;
    cl_int err;
    char what[128];

    global[0] = rows ? w / 2 : w;
    global[1] = rows ? h : h / 2;
    lp = pick_local(ctx, lim, k, global, local);
    err = clSetKernelArg(kernels[k], 0, sizeof src, &src);
    if (err == CL_SUCCESS)
        err = clSetKernelArg(kernels[k], 1, sizeof dst, &dst);
    if (err == CL_SUCCESS)
        err = clSetKernelArg(kernels[k], 2, sizeof s, &s);
    if (err == CL_SUCCESS)
        err = clSetKernelArg(kernels[k], 3, sizeof cw, &cw);
    if (err == CL_SUCCESS)
        err = clSetKernelArg(kernels[k], 4, sizeof ch, &ch);
    if (err != CL_SUCCESS) {
        snprintf(what, sizeof what, "clSetKernelArg(%s)", kernel_names[k]);
        return wt_cl_check(ctx, err, what);
    }
    err = clEnqueueNDRangeKernel(ctx->queue, kernels[k], 2, NULL, global, lp, 0, NULL, NULL);
    if (err != CL_SUCCESS) {
        snprintf(what, sizeof what, "clEnqueueNDRangeKernel(%s, level %d, %zu x %zu, local %s)",
                 kernel_names[k], level + 1, global[0], global[1], lp ? "set" : "runtime's");
        return wt_cl_check(ctx, err, what);
    }
    return WT_OK;
}

wt_status wt_dwt2d_opencl(wt_context *ctx, wt_precision precision, wt_direction dir,
                          void *plane, size_t width, size_t height, int levels)
{
    int dbl = precision == WT_PRECISION_DOUBLE;
    size_t elem = dbl ? sizeof(double) : sizeof(float);
    size_t bytes = width * height * elem;
    cl_program prog;
    cl_kernel kernels[K_COUNT] = { NULL, NULL, NULL, NULL };
    cl_mem a = NULL, b = NULL;
    cl_ulong max_alloc = 0;
    launch_limits lim;
    size_t items[3] = { 0, 0, 0 };
    cl_int err;
    wt_status st;
    int k, j;

    if (!ctx || !plane)
        return wt_fail(ctx, WT_ERR_NULL, "wt_dwt2d_opencl: NULL context or plane");
    st = wt_context_opencl(ctx);
    if (st != WT_OK)
        return st;
    if (dbl && !ctx->device.has_fp64)
        return wt_fail(ctx, WT_ERR_NO_FP64,
                       "OpenCL device %d (%s, %s) has no cl_khr_fp64: use WT_PRECISION_FLOAT, "
                       "the CPU backend, or another device (WAVETEX_DEVICE)",
                       ctx->device.index, ctx->device.device_name, ctx->device.platform_name);
    if (levels <= 0)
        return WT_OK; /* identity: nothing to send to the device */
    /* Kernel indices are 32-bit; WT_MAX_PIXELS keeps them in range. */
    if (width * height > WT_MAX_PIXELS)
        return wt_fail(ctx, WT_ERR_SIZE, "wt_dwt2d_opencl: %zu x %zu exceeds %zu pixels", width,
                       height, (size_t)WT_MAX_PIXELS);

    err = clGetDeviceInfo(ctx->device_id, CL_DEVICE_MAX_MEM_ALLOC_SIZE, sizeof max_alloc,
                          &max_alloc, NULL);
    if (err == CL_SUCCESS)
        err = clGetDeviceInfo(ctx->device_id, CL_DEVICE_MAX_WORK_ITEM_SIZES, sizeof items, items,
                              NULL);
    if (err != CL_SUCCESS)
        return wt_cl_check(ctx, err, "clGetDeviceInfo(limits)");
    if ((cl_ulong)bytes > max_alloc)
        return wt_fail(ctx, WT_ERR_CL_RESOURCES,
                       "a %zu x %zu %s plane needs %zu bytes, more than the %llu one buffer "
                       "may take on %s",
                       width, height, dbl ? "double" : "float", bytes,
                       (unsigned long long)max_alloc, ctx->device.device_name);
    lim.item_max[0] = items[0];
    lim.item_max[1] = items[1];

    st = wt_cl_program(ctx, "dwt.cl", dbl ? "-DREAL=double -DWT_FP64" : "-DREAL=float", &prog);
    if (st != WT_OK)
        return st;
    for (k = 0; k < K_COUNT && st == WT_OK; k++) {
        char what[96];
        kernels[k] = clCreateKernel(prog, kernel_names[k], &err);
        if (err == CL_SUCCESS)
            err = clGetKernelWorkGroupInfo(kernels[k], ctx->device_id, CL_KERNEL_WORK_GROUP_SIZE,
                                           sizeof lim.kernel_wg[k], &lim.kernel_wg[k], NULL);
        snprintf(what, sizeof what, "clCreateKernel(%s)", kernel_names[k]);
        st = wt_cl_check(ctx, err, what);
    }

    if (st == WT_OK) {
        a = clCreateBuffer(ctx->cl_ctx, CL_MEM_READ_WRITE, bytes, NULL, &err);
        st = wt_cl_check(ctx, err, "clCreateBuffer(plane A)");
    }
    if (st == WT_OK) {
        b = clCreateBuffer(ctx->cl_ctx, CL_MEM_READ_WRITE, bytes, NULL, &err);
        st = wt_cl_check(ctx, err, "clCreateBuffer(plane B)");
    }
    if (st == WT_OK) {
        err = clEnqueueWriteBuffer(ctx->queue, a, CL_FALSE, 0, bytes, plane, 0, NULL, NULL);
        st = wt_cl_check(ctx, err, "clEnqueueWriteBuffer(plane)");
    }

    if (dir == WT_FORWARD) {
        for (j = 0; j < levels && st == WT_OK; j++) {
            size_t w = width >> j, h = height >> j;
            st = run_pass(ctx, kernels, &lim, K_ROWS_FWD, a, b, width, w, h, j);
            if (st == WT_OK)
                st = run_pass(ctx, kernels, &lim, K_COLS_FWD, b, a, width, w, h, j);
        }
    } else {
        for (j = levels - 1; j >= 0 && st == WT_OK; j--) {
            size_t w = width >> j, h = height >> j;
            st = run_pass(ctx, kernels, &lim, K_COLS_INV, a, b, width, w, h, j);
            if (st == WT_OK)
                st = run_pass(ctx, kernels, &lim, K_ROWS_INV, b, a, width, w, h, j);
        }
    }

    if (st == WT_OK) {
        /* Blocking: also the point where errors of the kernels above surface. */
        err = clEnqueueReadBuffer(ctx->queue, a, CL_TRUE, 0, bytes, plane, 0, NULL, NULL);
        st = wt_cl_check(ctx, err, "clEnqueueReadBuffer(plane)");
    }
    if (st != WT_OK)
        /* The write may still be reading `plane` (a failed read too leaves
         * it running): let it finish before the caller frees it. */
        clFinish(ctx->queue);

    if (a)
        clReleaseMemObject(a);
    if (b)
        clReleaseMemObject(b);
    for (k = 0; k < K_COUNT; k++)
        if (kernels[k])
            clReleaseKernel(kernels[k]);
    return st;
}
