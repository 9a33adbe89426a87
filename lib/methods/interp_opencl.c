/* The interp method on the OpenCL device (kernels/methods/interp.cl): packing of
 * the representations, the merge kernel's C reference, the pyramid and
 * scene upload, and the two-slot launches of the merge and the sampling
 * kernels (layouts: lib/methods/interp_opencl.h). */
#include "methods/interp_opencl.h"
#include "common/context.h"
#include "opencl/device.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- Packing. */

void wt_interp_pack_reset(wt_interp_pack *p)
{
    p->nseg = 0;
    p->nent = 0;
}

void wt_interp_pack_free(wt_interp_pack *p)
{
    if (!p)
        return;
    free(p->segs);
    free(p->col);
    free(p->val);
    memset(p, 0, sizeof *p);
}

int32_t wt_interp_reduce(const wt_pyr_axis *a, int64_t k)
{
    if (a->bounded) {
        /* first - 1 and first + n are outside whatever lies beyond them. */
        if (k < a->first - 1)
            k = a->first - 1;
        if (k > a->first + a->n)
            k = a->first + a->n;
        return (int32_t)k;
    } else {
        int64_t m = k % a->period;
        return (int32_t)(m < 0 ? m + a->period : m);
    }
}

/* Room for `seg` more segments and `ent` more entries. */
static wt_status reserve(wt_interp_pack *p, size_t seg, size_t ent)
{
    if (p->nseg + seg > (size_t)INT32_MAX / 4 || p->nent + ent > (size_t)INT32_MAX)
        return WT_ERR_SIZE;
    if (p->nseg + seg > p->cap_seg) {
        size_t cap = p->cap_seg ? p->cap_seg : 256;
        int32_t *s;
        while (cap < p->nseg + seg)
            cap *= 2;
        s = realloc(p->segs, cap * 4 * sizeof *s);
        if (!s)
            return WT_ERR_OUT_OF_MEMORY;
        p->segs = s;
        p->cap_seg = cap;
    }
    if (p->nent + ent > p->cap_ent) {
        size_t cap = p->cap_ent ? p->cap_ent : 1024;
        int32_t *c;
        double *v;
        while (cap < p->nent + ent)
            cap *= 2;
        c = realloc(p->col, cap * sizeof *c);
        if (!c)
            return WT_ERR_OUT_OF_MEMORY;
        p->col = c;
        v = realloc(p->val, cap * sizeof *v);
        if (!v)
            return WT_ERR_OUT_OF_MEMORY;
        p->val = v;
        p->cap_ent = cap;
    }
    return WT_OK;
}

int wt_interp_band_stride(const wt_scene *sc)
{
    int jx, jy, top = 0;
    for (jx = 0; jx <= WT_PYRAMID_MAX_LEVELS; jx++)
        for (jy = 0; jy <= WT_PYRAMID_MAX_LEVELS; jy++)
            if (sc->band[jx][jy]) {
                top = jx > top ? jx : top;
                top = jy > top ? jy : top;
            }
    return top + 1;
}

/* The band (jx, jy) and its id; NULL when the scene lacks it. */
static const wt_pyr_level *band_of(const wt_scene *sc, int stride, int jx, int jy, int32_t *id)
{
    if (jx < 0 || jy < 0 || jx >= stride || jy >= stride)
        return NULL;
    *id = jy * stride + jx;
    return sc->band[jx][jy];
}

wt_status wt_interp_pack_add(wt_interp_pack *p, const wt_interp_rep *rep, const wt_scene *sc,
                             int32_t *first, int32_t *end)
{
    const int stride = wt_interp_band_stride(sc);
    size_t s;
    wt_status st = reserve(p, rep->nseg, rep->nent);
    if (st != WT_OK)
        return st;
    *first = (int32_t)p->nseg;
    for (s = 0; s < rep->nseg; s++) {
        const wt_interp_seg *sg = &rep->seg[s];
        int32_t *d = p->segs + 4 * p->nseg, e, id = 0;
        const wt_pyr_level *l = band_of(sc, stride, sg->level, sg->level_y, &id);
        if (!l)
            return WT_ERR_INVALID_ARGUMENT;
        d[0] = id;
        d[1] = wt_interp_reduce(&l->y, sg->row);
        d[2] = (int32_t)p->nent;
        for (e = sg->first; e < sg->end; e++) {
            p->col[p->nent] = wt_interp_reduce(&l->x, rep->col[e]);
            p->val[p->nent] = rep->val[e];
            p->nent++;
        }
        d[3] = (int32_t)p->nent;
        p->nseg++;
    }
    *end = (int32_t)p->nseg;
    return WT_OK;
}

wt_status wt_interp_pack_append(wt_interp_pack *dst, const wt_interp_pack *src,
                                int32_t *seg_shift)
{
    size_t i, ent_shift = dst->nent;
    wt_status st = reserve(dst, src->nseg, src->nent);
    if (st != WT_OK)
        return st;
    *seg_shift = (int32_t)dst->nseg;
    for (i = 0; i < src->nseg; i++) {
        const int32_t *s = src->segs + 4 * i;
        int32_t *d = dst->segs + 4 * (dst->nseg + i);
        d[0] = s[0];
        d[1] = s[1];
        d[2] = s[2] + (int32_t)ent_shift;
        d[3] = s[3] + (int32_t)ent_shift;
    }
    if (src->nent) {
        memcpy(dst->col + dst->nent, src->col, src->nent * sizeof *dst->col);
        memcpy(dst->val + dst->nent, src->val, src->nent * sizeof *dst->val);
    }
    dst->nseg += src->nseg;
    dst->nent += src->nent;
    return WT_OK;
}

void wt_interp_pack_cpu(const wt_interp_pack *pack, const int32_t *pix, int32_t n,
                        const wt_scene *sc, double *sums, int32_t *pairs)
{
    const wt_pyramid *pyr = sc->pyramid;
    const int nc = pyr->channels, clamp = pyr->wrap == WT_WRAP_CLAMP;
    const int stride = wt_interp_band_stride(sc);
    int32_t i, s, e;
    int ch;
    for (i = 0; i < n; i++) {
        double *sum = sums + 4 * (size_t)i;
        int32_t count = 0;
        memset(sum, 0, 4 * sizeof *sum);
        for (s = pix[2 * i]; s < pix[2 * i + 1]; s++) {
            const int32_t *sg = pack->segs + 4 * (size_t)s;
            int32_t id;
            const wt_pyr_level *l = sg[0] >= 0 ? band_of(sc, stride, sg[0] % stride,
                                                         sg[0] / stride, &id)
                                               : NULL;
            int64_t ey;
            const double *grow_;
            if (!l)
                continue;
            ey = wt_pyr_entry(&l->y, sg[1], clamp);
            grow_ = ey >= 0 ? l->g + (size_t)ey * (size_t)l->x.n * (size_t)nc : NULL;
            for (e = sg[2]; e < sg[3]; e++) {
                const double v = pack->val[e];
                const int64_t ex = grow_ ? wt_pyr_entry(&l->x, pack->col[e], clamp) : -1;
                const double *g = ex < 0 ? pyr->border : grow_ + (size_t)ex * (size_t)nc;
                for (ch = 0; ch < nc; ch++)
                    sum[ch] += v * g[ch];
                count++;
            }
        }
        pairs[i] = count;
    }
}

/* ---- The scene for the sampling kernel. */

int wt_cl_interp_can_sample(const wt_scene *sc)
{
    return !sc->map.forward && (int)sc->filter.kind >= 0 && sc->filter.kind < WT_FILTER_USER;
}

double wt_cl_interp_alpha_scale(const wt_scene *sc)
{
    /* lib/methods/interp_filter.c's filter_scale (a copy: it is static there; the
     * portability program compares the levels the kernel takes with the C
     * path's, so a change there that is not made here fails it). */
    return sc->params.interp_alpha * wt_interp_filter_scale(&sc->filter);
}

/* Indices of the scene parameters, as kernels/methods/interp.cl's P_*. */
enum { P_H = 0, P_HINV = 9, P_ADET = 18, P_FAR = 19, P_S = 20, P_R = 21, P_SIGMA = 22,
       P_ALPHA = 23, P_BG = 24, P_FARV = 28, P_DTOL = 32, P_EDGE = 33, P_SHEAR = 34,
       P_SMOOTH = 35, P_COUNT = 36 };

static void scene_params(const wt_scene *sc, double p[P_COUNT])
{
    int i;
    for (i = 0; i < 9; i++) {
        p[P_H + i] = sc->map.h[i];
        p[P_HINV + i] = sc->map.hinv[i];
    }
    p[P_ADET] = fabs(sc->map.det);
    p[P_FAR] = sc->far_det;
    p[P_S] = sc->filter_half_side;
    p[P_R] = sc->filter.radius;
    p[P_SIGMA] = sc->filter.sigma;
    /* as wt_interp_levels_at: interp_alpha * filter_scale, then / the norms */
    p[P_ALPHA] = wt_cl_interp_alpha_scale(sc);
    for (i = 0; i < 4; i++) {
        p[P_BG + i] = sc->params.background[i];
        p[P_FARV + i] = sc->far_value[i];
    }
    /* what decides whether the C path refines (FLAG_DETAILS) */
    p[P_DTOL] = sc->params.max_depth > 0 ? sc->params.detail_tol : 0;
    p[P_EDGE] = wt_interp_edge_ratio(&sc->filter);
    /* whether the C path may shear a pixel (wt_interp_shear_choose) */
    p[P_SHEAR] = wt_interp_shears_apply(sc) ? sc->params.interp_shear : 0;
    /* whether the level rule spends its budget (a wide gaussian does not) */
    p[P_SMOOTH] = wt_interp_filter_smooth(&sc->filter);
}

/* ---- Device state. */

enum { B_PIX, B_SEGS, B_COL, B_VAL, B_SUM, B_AUX, B_INFO, SLOT_BUFFERS };

typedef struct interp_slot {
    cl_mem buf[SLOT_BUFFERS];
    size_t cap[SLOT_BUFFERS];     /* bytes of each buffer */
    void *host_sum;               /* read targets */
    void *host_aux;               /* merge: pairs (int); sample: weight (acc) */
    int32_t *host_info;
    size_t host_cap;              /* pixels the host arrays hold */
    float *stage;                 /* float: the pack's values converted */
    size_t stage_cap;
    int32_t n;                    /* pixels in flight, 0 = idle */
    int sampling;                 /* what is in flight */
    cl_event ev[8];
    int nev;
    int kernel_ev;                /* index of the kernel's event */
} interp_slot;

struct wt_cl_interp {
    wt_context *ctx;
    const wt_scene *sc;
    const wt_pyramid *pyr;
    cl_kernel merge, sample;
    cl_mem bands, values, border, params;
    int stride, nbands, levels, aniso, channels, clamp, texel0, kind, dbl;
    size_t merge_wg, sample_wg;   /* min(CL_KERNEL_WORK_GROUP_SIZE, max items in x) */
    size_t out_w, total;          /* the scene's output */
    interp_slot slot[2];
};

static wt_status make_buffer(wt_context *ctx, cl_mem_flags flags, size_t bytes, void *host,
                             cl_mem *out, const char *what)
{
    cl_int err;
    char msg[128];
    /* A zero-sized buffer is invalid in OpenCL: keep one element. */
    if (bytes == 0)
        bytes = sizeof(cl_double);
    *out = clCreateBuffer(ctx->cl_ctx, flags | (host ? CL_MEM_COPY_HOST_PTR : 0), bytes, host,
                          &err);
    if (err == CL_SUCCESS && !*out)
        err = CL_OUT_OF_RESOURCES;
    snprintf(msg, sizeof msg, "interp: clCreateBuffer(%s, %zu bytes)", what, bytes);
    return wt_cl_check(ctx, err, msg);
}

static int log2_exact(int64_t s)
{
    int k = 0;
    while (k < 62 && ((int64_t)1 << k) < s)
        k++;
    return ((int64_t)1 << k) == s ? k : -1;
}

/* The pyramid's band tables, values and border colour (layout:
 * interp_opencl.h). */
static wt_status upload_pyramid(wt_cl_interp *m)
{
    const wt_pyramid *pyr = m->pyr;
    const int nc = pyr->channels;
    const size_t acc = m->dbl ? sizeof(cl_double) : sizeof(cl_float);
    cl_long *lv = calloc((size_t)m->nbands * 16, sizeof *lv);
    size_t total = 0, off = 0;
    void *vals = NULL;
    double bd[4];
    float bdf[4];
    wt_status st = WT_OK;
    int b, a, c, pass;

    if (!lv)
        return wt_fail(m->ctx, WT_ERR_OUT_OF_MEMORY, "interp: out of memory for the pyramid");
    /* pass 0: the tables and the size; pass 1: the values */
    for (pass = 0; pass < 2; pass++) {
        if (pass == 1) {
            vals = malloc((total ? total : 1) * acc);
            if (!vals) {
                free(lv);
                return wt_fail(m->ctx, WT_ERR_OUT_OF_MEMORY,
                               "interp: out of memory for the pyramid's %zu values", total);
            }
        }
        for (b = 0; b < m->nbands; b++) {
            const wt_pyr_level *l = m->sc->band[b % m->stride][b / m->stride];
            const size_t n = l ? (size_t)l->x.n * (size_t)l->y.n * (size_t)nc : 0;
            size_t i;
            if (!l)
                continue;
            if (pass == 1) {
                if (m->dbl)
                    memcpy((double *)vals + off, l->g, n * sizeof(double));
                else
                    for (i = 0; i < n; i++)
                        ((float *)vals)[off + i] = (float)l->g[i];
                off += n;
                continue;
            }
            for (a = 0; a < 2; a++) {
                const wt_pyr_axis *ax = a ? &l->y : &l->x;
                cl_long *d = lv + 16 * b + 6 * a;
                int shift = ax->bounded ? 0 : log2_exact(ax->stride);
                if (shift < 0) {
                    free(lv);
                    return wt_fail(m->ctx, WT_ERR_INVALID_ARGUMENT,
                                   "interp: pyramid level (%d, %d): stride %lld is not a power "
                                   "of two", b % m->stride, b / m->stride,
                                   (long long)ax->stride);
                }
                d[0] = ax->bounded;
                d[1] = ax->n;
                d[2] = ax->bounded ? 1 : ax->period;
                d[3] = shift;
                d[4] = ax->t;
                d[5] = ax->first;
            }
            lv[16 * b + 12] = (cl_long)total;
            lv[16 * b + 13] = 1;
            total += n;
        }
    }
    for (c = 0; c < 4; c++) {
        bd[c] = pyr->border[c];
        bdf[c] = (float)pyr->border[c];
    }
    st = make_buffer(m->ctx, CL_MEM_READ_ONLY, (size_t)m->nbands * 16 * sizeof *lv, lv,
                     &m->bands, "pyramid bands");
    if (st == WT_OK)
        st = make_buffer(m->ctx, CL_MEM_READ_ONLY, total * acc, vals, &m->values,
                         "pyramid values");
    if (st == WT_OK)
        st = make_buffer(m->ctx, CL_MEM_READ_ONLY, 4 * acc, m->dbl ? (void *)bd : (void *)bdf,
                         &m->border, "border colour");
    free(lv);
    free(vals);
    return st;
}

static wt_status upload_scene(wt_cl_interp *m, const wt_scene *sc)
{
    double p[P_COUNT];
    float pf[2 * P_COUNT];
    int i;
    scene_params(sc, p);
    if (m->dbl)
        return make_buffer(m->ctx, CL_MEM_READ_ONLY, sizeof p, p, &m->params, "scene");
    /* Each number as hi + lo, hi the float nearest it. */
    for (i = 0; i < P_COUNT; i++) {
        pf[2 * i] = (float)p[i];
        pf[2 * i + 1] = (float)(p[i] - (double)pf[2 * i]);
    }
    return make_buffer(m->ctx, CL_MEM_READ_ONLY, sizeof pf, pf, &m->params, "scene");
}

static wt_status kernel_of(wt_cl_interp *m, cl_program prog, const char *name, cl_kernel *k,
                           size_t *wg)
{
    size_t items[3] = { 0, 0, 0 };
    cl_int err;
    char what[96];
    *k = clCreateKernel(prog, name, &err);
    if (err == CL_SUCCESS)
        err = clGetKernelWorkGroupInfo(*k, m->ctx->device_id, CL_KERNEL_WORK_GROUP_SIZE,
                                       sizeof *wg, wg, NULL);
    if (err == CL_SUCCESS)
        err = clGetDeviceInfo(m->ctx->device_id, CL_DEVICE_MAX_WORK_ITEM_SIZES, sizeof items,
                              items, NULL);
    if (err == CL_SUCCESS && items[0] < *wg)
        *wg = items[0];
    snprintf(what, sizeof what, "interp: clCreateKernel(%s)", name);
    return wt_cl_check(m->ctx, err, what);
}

wt_status wt_cl_interp_create(wt_context *ctx, const wt_scene *sc, wt_precision precision,
                              wt_cl_interp **out, wt_precision *used)
{
    wt_cl_interp *m;
    cl_program prog = NULL;
    char options[128];
    wt_status st;

    *out = NULL;
    if (!ctx || !sc || !sc->pyramid)
        return wt_fail(ctx, WT_ERR_NULL,
                       "interp: the OpenCL interp method needs a context and a pyramid");
    st = wt_context_opencl(ctx);
    if (st != WT_OK)
        return st;
    m = calloc(1, sizeof *m);
    if (!m)
        return wt_fail(ctx, WT_ERR_OUT_OF_MEMORY, "interp: out of memory");
    m->ctx = ctx;
    m->sc = sc;
    m->pyr = sc->pyramid;
    {
        size_t bytes; /* levels under the texture's lock: another warp may extend them */
        wt_texture_pyramid_usage(sc->texture, sc->pyramid, &m->levels, &bytes);
    }
    m->aniso = sc->params.aniso_levels;
    m->texel0 = sc->pyramid->model == WT_MODEL_TEXEL;
    m->stride = wt_interp_band_stride(sc);
    m->nbands = m->stride * m->stride;
    m->channels = sc->pyramid->channels;
    m->clamp = sc->pyramid->wrap == WT_WRAP_CLAMP;
    m->kind = (int)sc->filter.kind;
    m->out_w = sc->out_w;
    m->total = sc->out_w * sc->out_h;
    m->dbl = precision == WT_PRECISION_DOUBLE && ctx->device.has_fp64;
    snprintf(options, sizeof options, "-DWT_CHANNELS=%d -DWT_INTERP_LEVEL_SLACK=%.17g%s",
             m->channels, WT_INTERP_LEVEL_SLACK, m->dbl ? " -DWT_ACC_DOUBLE" : "");
    st = wt_cl_program(ctx, "interp.cl", options, &prog);
    if (st == WT_OK)
        st = kernel_of(m, prog, "wt_interp_merge", &m->merge, &m->merge_wg);
    if (st == WT_OK)
        st = kernel_of(m, prog, "wt_interp_sample", &m->sample, &m->sample_wg);
    if (st == WT_OK)
        st = upload_pyramid(m);
    if (st == WT_OK && wt_cl_interp_can_sample(sc))
        st = upload_scene(m, sc);
    if (st != WT_OK) {
        wt_cl_interp_free(m);
        return st;
    }
    if (used)
        *used = m->dbl ? WT_PRECISION_DOUBLE : WT_PRECISION_FLOAT;
    *out = m;
    return WT_OK;
}

static void release_events(interp_slot *s)
{
    int i;
    for (i = 0; i < s->nev; i++)
        if (s->ev[i])
            clReleaseEvent(s->ev[i]);
    s->nev = 0;
}

void wt_cl_interp_free(wt_cl_interp *m)
{
    int i, k;
    if (!m)
        return;
    if (m->ctx && m->ctx->queue)
        clFinish(m->ctx->queue);
    for (i = 0; i < 2; i++) {
        interp_slot *s = &m->slot[i];
        release_events(s);
        for (k = 0; k < SLOT_BUFFERS; k++)
            if (s->buf[k])
                clReleaseMemObject(s->buf[k]);
        free(s->host_sum);
        free(s->host_aux);
        free(s->host_info);
        free(s->stage);
    }
    if (m->bands) clReleaseMemObject(m->bands);
    if (m->values) clReleaseMemObject(m->values);
    if (m->border) clReleaseMemObject(m->border);
    if (m->params) clReleaseMemObject(m->params);
    if (m->merge) clReleaseKernel(m->merge);
    if (m->sample) clReleaseKernel(m->sample);
    free(m);
}

/* Buffer k of the slot holds at least `bytes` (grown by doubling). */
static wt_status ensure(wt_cl_interp *m, interp_slot *s, int k, size_t bytes, cl_mem_flags flags)
{
    static const char *const names[SLOT_BUFFERS] = { "tile pixels", "tile segments",
                                                     "tile columns", "tile values",
                                                     "tile sums", "tile pairs or weights",
                                                     "tile pixel info" };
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

/* Host read targets for n pixels. */
static wt_status ensure_host(wt_cl_interp *m, interp_slot *s, int32_t n)
{
    void *a;
    if (s->host_cap >= (size_t)n)
        return WT_OK;
    a = realloc(s->host_sum, 4 * (size_t)n * sizeof(cl_double));
    if (a)
        s->host_sum = a;
    a = a ? realloc(s->host_aux, (size_t)n * sizeof(cl_double)) : NULL;
    if (a)
        s->host_aux = a;
    a = a ? realloc(s->host_info, 4 * (size_t)n * sizeof(int32_t)) : NULL;
    if (a)
        s->host_info = a;
    if (!a)
        return wt_fail(m->ctx, WT_ERR_OUT_OF_MEMORY, "interp: out of memory for %d pixels", n);
    s->host_cap = (size_t)n;
    return WT_OK;
}

/* Items per work-group: the context's lx * ly when set; else, on CPU
 * devices, 8 (as the wavelet merge; see wanted_local in lib/merge/merge_opencl.c),
 * elsewhere the runtime's choice (0). */
static size_t wanted_local(const wt_cl_interp *m, size_t kernel_wg)
{
    size_t want = m->ctx->wg_x * m->ctx->wg_y;
    if (want == 0 && strcmp(m->ctx->device.type, "CPU") == 0)
        want = 8;
    return want <= kernel_wg ? want : 0;
}

/* Enqueues the kernel over n items and the reads of the outputs, then
 * flushes. */
static wt_status launch(wt_cl_interp *m, interp_slot *s, cl_kernel k, size_t kernel_wg, int32_t n,
                        const size_t *read_bytes, int nreads, const char *what)
{
    wt_context *ctx = m->ctx;
    static const int outs[3] = { B_SUM, B_AUX, B_INFO };
    void *targets[3];
    size_t global = (size_t)n, local = 0, want = wanted_local(m, kernel_wg);
    const size_t *lp = NULL;
    cl_int err;
    int i;
    targets[0] = s->host_sum;
    targets[1] = s->host_aux;
    targets[2] = s->host_info;
    if (want > 0) {
        global = (global + want - 1) / want * want;
        local = want;
        lp = &local;
    }
    err = clEnqueueNDRangeKernel(ctx->queue, k, 1, NULL, &global, lp, 0, NULL, &s->ev[s->nev]);
    if (err == CL_SUCCESS)
        s->kernel_ev = s->nev++;
    for (i = 0; i < nreads && err == CL_SUCCESS; i++) {
        err = clEnqueueReadBuffer(ctx->queue, s->buf[outs[i]], CL_FALSE, 0, read_bytes[i],
                                  targets[i], 0, NULL, &s->ev[s->nev]);
        if (err == CL_SUCCESS)
            s->nev++;
    }
    if (err == CL_SUCCESS)
        err = clFlush(ctx->queue);
    if (err != CL_SUCCESS) {
        char msg[160];
        clFinish(ctx->queue);
        release_events(s);
        snprintf(msg, sizeof msg, "interp: %s of %d pixels (global %zu, local %s)", what, n,
                 global, lp ? "set" : "runtime's");
        return wt_cl_check(ctx, err, msg);
    }
    s->n = n;
    return WT_OK;
}

static wt_status slot_of(wt_cl_interp *m, int slot, interp_slot **out)
{
    if (slot != 0 && slot != 1)
        return wt_fail(m->ctx, WT_ERR_INVALID_ARGUMENT, "interp: slot %d is not 0 or 1", slot);
    *out = &m->slot[slot];
    if ((*out)->n != 0)
        return wt_fail(m->ctx, WT_ERR_INVALID_ARGUMENT, "interp: slot %d is still in flight",
                       slot);
    return WT_OK;
}

wt_status wt_cl_interp_merge_start(wt_cl_interp *m, int slot, const wt_interp_pack *pack,
                                   const int32_t *pix, int32_t n)
{
    wt_context *ctx = m->ctx;
    const size_t acc = m->dbl ? sizeof(cl_double) : sizeof(cl_float);
    interp_slot *s = NULL;
    size_t bytes[4], reads[2];
    const void *src[4];
    cl_int err = CL_SUCCESS, npix = n, nbands = m->nbands, clamp = m->clamp;
    wt_status st = slot_of(m, slot, &s);
    int k, a = 0;

    if (st != WT_OK || n <= 0)
        return st;
    bytes[B_PIX] = 2 * (size_t)n * sizeof(cl_int);
    bytes[B_SEGS] = 4 * pack->nseg * sizeof(cl_int);
    bytes[B_COL] = pack->nent * sizeof(cl_int);
    bytes[B_VAL] = pack->nent * acc;
    for (k = 0; k < 4 && st == WT_OK; k++)
        st = ensure(m, s, k, bytes[k], CL_MEM_READ_ONLY);
    if (st == WT_OK)
        st = ensure(m, s, B_SUM, 4 * (size_t)n * acc, CL_MEM_WRITE_ONLY);
    if (st == WT_OK)
        st = ensure(m, s, B_AUX, (size_t)n * sizeof(cl_int), CL_MEM_WRITE_ONLY);
    if (st == WT_OK)
        st = ensure_host(m, s, n);
    if (st != WT_OK)
        return st;
    src[B_PIX] = pix;
    src[B_SEGS] = pack->segs;
    src[B_COL] = pack->col;
    src[B_VAL] = pack->val;
    if (!m->dbl && pack->nent > 0) {
        size_t i;
        if (s->stage_cap < pack->nent) {
            float *f = realloc(s->stage, pack->nent * sizeof *f);
            if (!f)
                return wt_fail(ctx, WT_ERR_OUT_OF_MEMORY,
                               "interp: out of memory for %zu filter values", pack->nent);
            s->stage = f;
            s->stage_cap = pack->nent;
        }
        for (i = 0; i < pack->nent; i++)
            s->stage[i] = (float)pack->val[i];
        src[B_VAL] = s->stage;
    }
    /* Blocking writes: the caller may reuse its arrays at once. The queue
     * is in order, so the kernel sees them. */
    s->nev = 0;
    for (k = 0; k < 4 && err == CL_SUCCESS; k++) {
        if (bytes[k] == 0)
            continue;
        err = clEnqueueWriteBuffer(ctx->queue, s->buf[k], CL_TRUE, 0, bytes[k], src[k], 0, NULL,
                                   &s->ev[s->nev]);
        if (err == CL_SUCCESS)
            s->nev++;
    }
    if (err != CL_SUCCESS) {
        release_events(s);
        return wt_cl_check(ctx, err, "interp: clEnqueueWriteBuffer(tile)");
    }
#define ARG(v) if (err == CL_SUCCESS) err = clSetKernelArg(m->merge, (cl_uint)a++, sizeof(v), &(v))
    ARG(s->buf[B_PIX]);
    ARG(s->buf[B_SEGS]);
    ARG(s->buf[B_COL]);
    ARG(s->buf[B_VAL]);
    ARG(m->bands);
    ARG(nbands);
    ARG(clamp);
    ARG(m->values);
    ARG(m->border);
    ARG(npix);
    ARG(s->buf[B_SUM]);
    ARG(s->buf[B_AUX]);
#undef ARG
    if (err != CL_SUCCESS) {
        release_events(s);
        return wt_cl_check(ctx, err, "interp: clSetKernelArg(wt_interp_merge)");
    }
    s->sampling = 0;
    reads[0] = 4 * (size_t)n * acc;
    reads[1] = (size_t)n * sizeof(cl_int);
    return launch(m, s, m->merge, m->merge_wg, n, reads, 2, "merge");
}

wt_status wt_cl_interp_sample_start(wt_cl_interp *m, int slot, size_t first, int32_t n)
{
    wt_context *ctx = m->ctx;
    const size_t acc = m->dbl ? sizeof(cl_double) : sizeof(cl_float);
    interp_slot *s = NULL;
    size_t reads[3];
    /* the level rule's cap: interp_near (lib/methods/interp.c) builds with
     * WT_PYRAMID_MAX_LEVELS, the bands the pyramid lacks give way */
    cl_int err = CL_SUCCESS, kind = m->kind, maxl = WT_PYRAMID_MAX_LEVELS, stride = m->stride;
    cl_int aniso = m->aniso, texel0 = m->texel0;
    cl_int clamp = m->clamp, npix = n;
    cl_long first_l = (cl_long)first, out_w = (cl_long)m->out_w;
    wt_status st = slot_of(m, slot, &s);
    int a = 0;

    if (st != WT_OK || n <= 0)
        return st;
    if (!m->params)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "interp: the device cannot sample this scene (user mapping or filter)");
    if (first > m->total || (size_t)n > m->total - first)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "interp: pixels %zu .. %zu are outside the %zu of the output", first,
                       first + (size_t)n - 1, m->total);
    st = ensure(m, s, B_SUM, 4 * (size_t)n * acc, CL_MEM_WRITE_ONLY);
    if (st == WT_OK)
        st = ensure(m, s, B_AUX, (size_t)n * acc, CL_MEM_WRITE_ONLY);
    if (st == WT_OK)
        st = ensure(m, s, B_INFO, 4 * (size_t)n * sizeof(cl_int), CL_MEM_WRITE_ONLY);
    if (st == WT_OK)
        st = ensure_host(m, s, n);
    if (st != WT_OK)
        return st;
    s->nev = 0;
#define ARG(v) if (err == CL_SUCCESS) err = clSetKernelArg(m->sample, (cl_uint)a++, sizeof(v), &(v))
    ARG(m->params);
    ARG(kind);
    ARG(m->bands);
    ARG(stride);
    ARG(maxl);
    ARG(aniso);
    ARG(clamp);
    ARG(texel0);
    ARG(m->values);
    ARG(m->border);
    ARG(first_l);
    ARG(npix);
    ARG(out_w);
    ARG(s->buf[B_SUM]);
    ARG(s->buf[B_AUX]);
    ARG(s->buf[B_INFO]);
#undef ARG
    if (err != CL_SUCCESS)
        return wt_cl_check(ctx, err, "interp: clSetKernelArg(wt_interp_sample)");
    s->sampling = 1;
    reads[0] = 4 * (size_t)n * acc;
    reads[1] = (size_t)n * acc;
    reads[2] = 4 * (size_t)n * sizeof(cl_int);
    return launch(m, s, m->sample, m->sample_wg, n, reads, 3, "sampling");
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

/* Waits for the slot's commands; their times into *times. */
static wt_status wait_slot(wt_cl_interp *m, interp_slot *s, int sampling, wt_cl_interp_times *times)
{
    cl_int err;
    int k;
    if (s->sampling != sampling) {
        /* finish what is in flight before saying so */
        clWaitForEvents((cl_uint)s->nev, s->ev);
        release_events(s);
        s->n = 0;
        return wt_fail(m->ctx, WT_ERR_INVALID_ARGUMENT, "interp: the slot holds a %s, not a %s",
                       s->sampling ? "sampling" : "merge", sampling ? "sampling" : "merge");
    }
    s->n = 0;
    err = clWaitForEvents((cl_uint)s->nev, s->ev);
    if (err != CL_SUCCESS) {
        release_events(s);
        return wt_cl_check(m->ctx, err, "interp: waiting for the device");
    }
    for (k = 0; k < s->nev; k++) {
        cl_int exec = CL_COMPLETE;
        if (clGetEventInfo(s->ev[k], CL_EVENT_COMMAND_EXECUTION_STATUS, sizeof exec, &exec,
                           NULL) == CL_SUCCESS && exec < 0) {
            release_events(s);
            return wt_cl_check(m->ctx, exec, "interp: a device command failed");
        }
    }
    if (times)
        for (k = 0; k < s->nev; k++) {
            double t = event_seconds(s->ev[k]);
            if (k == s->kernel_ev)
                times->kernel_seconds += t;
            else
                times->transfer_seconds += t;
        }
    release_events(s);
    return WT_OK;
}

static void copy_acc(const wt_cl_interp *m, const void *src, double *dst, size_t n)
{
    size_t i;
    if (m->dbl)
        memcpy(dst, src, n * sizeof *dst);
    else
        for (i = 0; i < n; i++)
            dst[i] = (double)((const cl_float *)src)[i];
}

wt_status wt_cl_interp_merge_finish(wt_cl_interp *m, int slot, double *sums, int32_t *pairs,
                                    wt_cl_interp_times *times)
{
    interp_slot *s;
    int32_t n;
    wt_status st;
    if (slot != 0 && slot != 1)
        return wt_fail(m->ctx, WT_ERR_INVALID_ARGUMENT, "interp: slot %d is not 0 or 1", slot);
    s = &m->slot[slot];
    n = s->n;
    if (n == 0)
        return WT_OK;
    if ((st = wait_slot(m, s, 0, times)) != WT_OK)
        return st;
    copy_acc(m, s->host_sum, sums, 4 * (size_t)n);
    memcpy(pairs, s->host_aux, (size_t)n * sizeof *pairs);
    return WT_OK;
}

wt_status wt_cl_interp_sample_finish(wt_cl_interp *m, int slot, double *sums, double *weight,
                                     int32_t *info, wt_cl_interp_times *times)
{
    interp_slot *s;
    int32_t n;
    wt_status st;
    if (slot != 0 && slot != 1)
        return wt_fail(m->ctx, WT_ERR_INVALID_ARGUMENT, "interp: slot %d is not 0 or 1", slot);
    s = &m->slot[slot];
    n = s->n;
    if (n == 0)
        return WT_OK;
    if ((st = wait_slot(m, s, 1, times)) != WT_OK)
        return st;
    copy_acc(m, s->host_sum, sums, 4 * (size_t)n);
    copy_acc(m, s->host_aux, weight, (size_t)n);
    memcpy(info, s->host_info, 4 * (size_t)n * sizeof *info);
    return WT_OK;
}
