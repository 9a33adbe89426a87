/* The merge of Fig. 1 on the OpenCL device (kernels/merge/merge.cl): the
 * texture's CRS matrices resident in device buffers for the whole warp, the
 * packed filters of a tile sent per tile, two slots so that the host packs
 * one tile while the device merges the other (lib/merge/merge_tile.h). */
#include "common/context.h"
#include "merge/merge_tile.h"
#include "opencl/device.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { IN_PIX, IN_SEGS, IN_COL, IN_VAL, OUT_SUM, OUT_PAIRS, SLOT_BUFFERS };

typedef struct merge_slot {
    cl_mem buf[SLOT_BUFFERS];
    size_t cap[SLOT_BUFFERS];     /* bytes of each buffer */
    void *host_sum;               /* read target: 4 acc per pixel */
    int32_t *host_pairs;
    size_t host_cap;              /* pixels the host arrays hold */
    int32_t n;                    /* pixels in flight, 0 = idle */
    cl_event ev[7];               /* up to 4 writes, the kernel, 2 reads */
    int nev;
} merge_slot;

struct wt_cl_merge {
    wt_context *ctx;
    cl_kernel kernel;
    cl_mem bands, row_ptr, col, val;
    int32_t nbands, channels;
    int dbl;                      /* double accumulators */
    size_t kernel_wg;             /* min(CL_KERNEL_WORK_GROUP_SIZE, max work items in x) */
    merge_slot slot[2];
};

static wt_status make_buffer(wt_context *ctx, cl_mem_flags flags, size_t bytes, void *host,
                             cl_mem *out, const char *what)
{
    cl_int err;
    char msg[128];
    /* A zero-sized buffer is invalid in OpenCL: keep one element. */
    if (bytes == 0)
        bytes = sizeof(cl_int);
    *out = clCreateBuffer(ctx->cl_ctx, flags | (host ? CL_MEM_COPY_HOST_PTR : 0), bytes, host,
                          &err);
    if (err == CL_SUCCESS && !*out)
        err = CL_OUT_OF_RESOURCES;
    snprintf(msg, sizeof msg, "clCreateBuffer(%s, %zu bytes)", what, bytes);
    return wt_cl_check(ctx, err, msg);
}

/* Every CRS matrix of the texture, concatenated (layout: merge_tile.h). */
static wt_status upload_texture(wt_cl_merge *m, const wt_texture *tex)
{
    wt_texture_info info;
    int32_t *bands = NULL, *row_ptr = NULL, *col = NULL;
    float *val = NULL;
    size_t nrp = 0, nent = 0, rp = 0, e = 0;
    int j, b, L;
    wt_status st = WT_OK;

    wt_texture_get_info(tex, &info);
    L = info.levels;
    m->nbands = 4 * (L + 1);
    m->channels = info.channels;
    for (j = 0; j <= L; j++)
        for (b = 0; b < 4; b++) {
            const wt_crs *t = wt_texture_band(tex, j, (wt_subband)b);
            if (t && t->nnz > 0) {
                nrp += (size_t)(t->end_row - t->start_row + 2);
                nent += (size_t)t->nnz;
            }
        }
    if (nent > (size_t)INT32_MAX / 4 || nrp > (size_t)INT32_MAX)
        return wt_fail(m->ctx, WT_ERR_SIZE, "merge: the texture's %zu entries exceed the "
                       "kernel's 32-bit indices", nent);
    bands = malloc((size_t)m->nbands * 4 * sizeof *bands);
    row_ptr = malloc((nrp ? nrp : 1) * sizeof *row_ptr);
    col = malloc((nent ? nent : 1) * sizeof *col);
    val = malloc((nent ? nent : 1) * (size_t)m->channels * sizeof *val);
    if (!bands || !row_ptr || !col || !val) {
        st = wt_fail(m->ctx, WT_ERR_OUT_OF_MEMORY, "merge: out of memory for the texture's "
                     "%zu entries", nent);
        goto done;
    }
    for (j = 0; j <= L; j++)
        for (b = 0; b < 4; b++) {
            const wt_crs *t = wt_texture_band(tex, j, (wt_subband)b);
            int32_t *bd = bands + 4 * (4 * j + b), r;
            if (!t || t->nnz == 0) {
                bd[0] = 0;
                bd[1] = -1;
                bd[2] = 0;
                bd[3] = 0;
                continue;
            }
            bd[0] = t->start_row;
            bd[1] = t->end_row;
            bd[2] = (int32_t)rp;
            bd[3] = 0;
            for (r = 0; r <= t->end_row - t->start_row + 1; r++)
                row_ptr[rp++] = t->row_ptr[r] + (int32_t)e;
            memcpy(col + e, t->col_ind, (size_t)t->nnz * sizeof *col);
            memcpy(val + e * (size_t)m->channels, t->vals,
                   (size_t)t->nnz * (size_t)m->channels * sizeof *val);
            e += (size_t)t->nnz;
        }
    st = make_buffer(m->ctx, CL_MEM_READ_ONLY, (size_t)m->nbands * 4 * sizeof *bands, bands,
                     &m->bands, "texture bands");
    if (st == WT_OK)
        st = make_buffer(m->ctx, CL_MEM_READ_ONLY, nrp * sizeof *row_ptr, row_ptr, &m->row_ptr,
                         "texture row pointers");
    if (st == WT_OK)
        st = make_buffer(m->ctx, CL_MEM_READ_ONLY, nent * sizeof *col, col, &m->col,
                         "texture columns");
    if (st == WT_OK)
        st = make_buffer(m->ctx, CL_MEM_READ_ONLY, nent * (size_t)m->channels * sizeof *val, val,
                         &m->val, "texture values");
done:
    free(bands);
    free(row_ptr);
    free(col);
    free(val);
    return st;
}

wt_status wt_cl_merge_create(wt_context *ctx, const wt_texture *tex, wt_precision precision,
                             wt_cl_merge **out, wt_precision *used)
{
    wt_cl_merge *m;
    cl_program prog;
    cl_int err;
    wt_status st;

    *out = NULL;
    if (!ctx || !tex)
        return wt_fail(ctx, WT_ERR_NULL, "merge: the OpenCL merge needs a context and a texture");
    st = wt_context_opencl(ctx);
    if (st != WT_OK)
        return st;
    m = calloc(1, sizeof *m);
    if (!m)
        return wt_fail(ctx, WT_ERR_OUT_OF_MEMORY, "merge: out of memory");
    m->ctx = ctx;
    m->dbl = precision == WT_PRECISION_DOUBLE && ctx->device.has_fp64;
    {
        wt_texture_info info;
        char options[64];
        wt_texture_get_info(tex, &info);
        snprintf(options, sizeof options, "-DWT_CHANNELS=%d%s", info.channels,
                 m->dbl ? " -DWT_ACC_DOUBLE" : "");
        st = wt_cl_program(ctx, "merge.cl", options, &prog);
    }
    if (st == WT_OK) {
        m->kernel = clCreateKernel(prog, "wt_merge", &err);
        if (err == CL_SUCCESS)
            err = clGetKernelWorkGroupInfo(m->kernel, ctx->device_id, CL_KERNEL_WORK_GROUP_SIZE,
                                           sizeof m->kernel_wg, &m->kernel_wg, NULL);
        st = wt_cl_check(ctx, err, "clCreateKernel(wt_merge)");
    }
    if (st == WT_OK) {
        size_t items[3] = { 0, 0, 0 };
        err = clGetDeviceInfo(ctx->device_id, CL_DEVICE_MAX_WORK_ITEM_SIZES, sizeof items, items,
                              NULL);
        st = wt_cl_check(ctx, err, "clGetDeviceInfo(CL_DEVICE_MAX_WORK_ITEM_SIZES)");
        if (st == WT_OK && items[0] < m->kernel_wg)
            m->kernel_wg = items[0];
    }
    if (st == WT_OK)
        st = upload_texture(m, tex);
    if (st != WT_OK) {
        wt_cl_merge_free(m);
        return st;
    }
    if (used)
        *used = m->dbl ? WT_PRECISION_DOUBLE : WT_PRECISION_FLOAT;
    *out = m;
    return WT_OK;
}

static void release_events(merge_slot *s)
{
    int i;
    for (i = 0; i < s->nev; i++)
        if (s->ev[i])
            clReleaseEvent(s->ev[i]);
    s->nev = 0;
}

void wt_cl_merge_free(wt_cl_merge *m)
{
    int i, k;
    if (!m)
        return;
    if (m->ctx && m->ctx->queue)
        clFinish(m->ctx->queue);
    for (i = 0; i < 2; i++) {
        merge_slot *s = &m->slot[i];
        release_events(s);
        for (k = 0; k < SLOT_BUFFERS; k++)
            if (s->buf[k])
                clReleaseMemObject(s->buf[k]);
        free(s->host_sum);
        free(s->host_pairs);
    }
    if (m->bands) clReleaseMemObject(m->bands);
    if (m->row_ptr) clReleaseMemObject(m->row_ptr);
    if (m->col) clReleaseMemObject(m->col);
    if (m->val) clReleaseMemObject(m->val);
    if (m->kernel) clReleaseKernel(m->kernel);
    free(m);
}

/* Buffer k of the slot holds at least `bytes` (grown by doubling). */
static wt_status ensure(wt_cl_merge *m, merge_slot *s, int k, size_t bytes, cl_mem_flags flags)
{
    static const char *const names[SLOT_BUFFERS] = { "tile pixels", "tile segments",
                                                     "tile columns", "tile values",
                                                     "tile sums", "tile pairs" };
    size_t cap = s->cap[k] ? s->cap[k] : 4096;
    wt_status st;
    if (s->buf[k] && s->cap[k] >= bytes)
        return WT_OK;
    while (cap < bytes)
        cap *= 2;
    if (s->buf[k])
        clReleaseMemObject(s->buf[k]);
    s->buf[k] = NULL;
    s->cap[k] = 0;
    st = make_buffer(m->ctx, flags, cap, NULL, &s->buf[k], names[k]);
    if (st == WT_OK)
        s->cap[k] = cap;
    return st;
}

/* Items per work-group: the context's lx * ly when set; else, on CPU
 * devices, 8 (among the fastest of 1 to 256 on PoCL in bench/merge_bench,
 * where the runtime's own choice was 1.4x slower), elsewhere the runtime's
 * choice (0). */
static size_t wanted_local(const wt_cl_merge *m)
{
    size_t want = m->ctx->wg_x * m->ctx->wg_y;
    if (want == 0 && strcmp(m->ctx->device.type, "CPU") == 0)
        want = 8;
    return want <= m->kernel_wg ? want : 0;
}

wt_status wt_cl_merge_start(wt_cl_merge *m, int slot, const wt_merge_pack *pack,
                            const int32_t *pix, int32_t n)
{
    wt_context *ctx = m->ctx;
    merge_slot *s;
    size_t acc = m->dbl ? sizeof(cl_double) : sizeof(cl_float);
    size_t bytes[SLOT_BUFFERS], global, local, want;
    const size_t *lp;
    cl_int err = CL_SUCCESS;
    cl_int npix = n, nbands = m->nbands;
    wt_status st = WT_OK;
    int k, a = 0;

    if (slot != 0 && slot != 1)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "merge: slot %d is not 0 or 1", slot);
    s = &m->slot[slot];
    if (s->n != 0)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "merge: slot %d is still in flight", slot);
    if (n <= 0)
        return WT_OK;
    bytes[IN_PIX] = 2 * (size_t)n * sizeof(cl_int);
    bytes[IN_SEGS] = 4 * pack->nseg * sizeof(cl_int);
    bytes[IN_COL] = pack->nent * sizeof(cl_int);
    bytes[IN_VAL] = pack->nent * sizeof(cl_float);
    bytes[OUT_SUM] = 4 * (size_t)n * acc;
    bytes[OUT_PAIRS] = (size_t)n * sizeof(cl_int);
    for (k = 0; k < SLOT_BUFFERS && st == WT_OK; k++)
        st = ensure(m, s, k, bytes[k], k >= OUT_SUM ? CL_MEM_WRITE_ONLY : CL_MEM_READ_ONLY);
    if (st != WT_OK)
        return st;
    if (s->host_cap < (size_t)n) {
        void *hs = realloc(s->host_sum, 4 * (size_t)n * sizeof(cl_double));
        int32_t *hp;
        if (hs)
            s->host_sum = hs;
        hp = hs ? realloc(s->host_pairs, (size_t)n * sizeof *hp) : NULL;
        if (!hs || !hp)
            return wt_fail(ctx, WT_ERR_OUT_OF_MEMORY, "merge: out of memory for %d pixels", n);
        s->host_pairs = hp;
        s->host_cap = (size_t)n;
    }

    /* Blocking writes: the caller may reuse its arrays at once. The queue
     * is in order, so the kernel sees them. */
    s->nev = 0;
    {
        const void *src[4] = { pix, pack->segs, pack->col, pack->val };
        for (k = 0; k < 4 && err == CL_SUCCESS; k++) {
            if (bytes[k] == 0)
                continue;
            err = clEnqueueWriteBuffer(ctx->queue, s->buf[k], CL_TRUE, 0, bytes[k], src[k], 0,
                                       NULL, &s->ev[s->nev]);
            if (err == CL_SUCCESS)
                s->nev++;
        }
    }
    if (err != CL_SUCCESS) {
        release_events(s);
        return wt_cl_check(ctx, err, "clEnqueueWriteBuffer(tile)");
    }
#define ARG(v) if (err == CL_SUCCESS) err = clSetKernelArg(m->kernel, (cl_uint)a++, sizeof(v), &(v))
    ARG(s->buf[IN_PIX]);
    ARG(s->buf[IN_SEGS]);
    ARG(s->buf[IN_COL]);
    ARG(s->buf[IN_VAL]);
    ARG(m->bands);
    ARG(nbands);
    ARG(m->row_ptr);
    ARG(m->col);
    ARG(m->val);
    ARG(npix);
    ARG(s->buf[OUT_SUM]);
    ARG(s->buf[OUT_PAIRS]);
#undef ARG
    if (err != CL_SUCCESS) {
        release_events(s);
        return wt_cl_check(ctx, err, "clSetKernelArg(wt_merge)");
    }
    /* One item per pixel, the count rounded up to the work-group size. */
    want = wanted_local(m);
    global = (size_t)n;
    lp = NULL;
    if (want > 0) {
        global = (global + want - 1) / want * want;
        local = want;
        lp = &local;
    }
    err = clEnqueueNDRangeKernel(ctx->queue, m->kernel, 1, NULL, &global, lp, 0, NULL,
                                 &s->ev[s->nev]);
    if (err == CL_SUCCESS)
        s->nev++;
    if (err == CL_SUCCESS)
        err = clEnqueueReadBuffer(ctx->queue, s->buf[OUT_SUM], CL_FALSE, 0, bytes[OUT_SUM],
                                  s->host_sum, 0, NULL, &s->ev[s->nev]);
    if (err == CL_SUCCESS)
        s->nev++;
    if (err == CL_SUCCESS)
        err = clEnqueueReadBuffer(ctx->queue, s->buf[OUT_PAIRS], CL_FALSE, 0, bytes[OUT_PAIRS],
                                  s->host_pairs, 0, NULL, &s->ev[s->nev]);
    if (err == CL_SUCCESS)
        s->nev++;
    if (err == CL_SUCCESS)
        err = clFlush(ctx->queue);
    if (err != CL_SUCCESS) {
        char what[160];
        clFinish(ctx->queue);
        release_events(s);
        snprintf(what, sizeof what, "merge of %d pixels (global %zu, local %s)", n, global,
                 lp ? "set" : "runtime's");
        return wt_cl_check(ctx, err, what);
    }
    s->n = n;
    return WT_OK;
}

static double event_seconds(cl_event ev)
{
    cl_ulong t0 = 0, t1 = 0;
    if (clGetEventProfilingInfo(ev, CL_PROFILING_COMMAND_START, sizeof t0, &t0, NULL) !=
            CL_SUCCESS ||
        clGetEventProfilingInfo(ev, CL_PROFILING_COMMAND_END, sizeof t1, &t1, NULL) !=
            CL_SUCCESS ||
        t1 < t0)
        return 0;
    return 1e-9 * (double)(t1 - t0);
}

wt_status wt_cl_merge_finish(wt_cl_merge *m, int slot, double *sums, int32_t *pairs,
                             wt_cl_merge_times *times)
{
    merge_slot *s;
    int32_t i, n;
    cl_int err;
    int k;
    if (slot != 0 && slot != 1)
        return wt_fail(m->ctx, WT_ERR_INVALID_ARGUMENT, "merge: slot %d is not 0 or 1", slot);
    s = &m->slot[slot];
    n = s->n;
    if (n == 0)
        return WT_OK;
    s->n = 0;
    err = clWaitForEvents((cl_uint)s->nev, s->ev);
    if (err != CL_SUCCESS) {
        char what[96];
        release_events(s);
        snprintf(what, sizeof what, "merge of %d pixels: waiting for the device", n);
        return wt_cl_check(m->ctx, err, what);
    }
    for (k = 0; k < s->nev; k++) {
        cl_int exec = CL_COMPLETE;
        if (clGetEventInfo(s->ev[k], CL_EVENT_COMMAND_EXECUTION_STATUS, sizeof exec, &exec,
                           NULL) == CL_SUCCESS && exec < 0) {
            release_events(s);
            return wt_cl_check(m->ctx, exec, "merge: a device command failed");
        }
    }
    if (times) {
        /* the kernel is the event before the two reads */
        for (k = 0; k < s->nev; k++) {
            double t = event_seconds(s->ev[k]);
            if (k == s->nev - 3)
                times->kernel_seconds += t;
            else
                times->transfer_seconds += t;
        }
    }
    release_events(s);
    for (i = 0; i < 4 * n; i++)
        sums[i] = m->dbl ? ((const cl_double *)s->host_sum)[i]
                         : (double)((const cl_float *)s->host_sum)[i];
    memcpy(pairs, s->host_pairs, (size_t)n * sizeof *pairs);
    return WT_OK;
}
