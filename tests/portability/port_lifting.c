/* The lifting transform (kernels/transform/dwt.cl) on one device against the C path:
 * forward, and inverse of the C coefficients (with the round trip), for
 * every level count 1..max of each size (0 = identity where the level rule
 * allows none), per work-group size, in float and, with fp64, double. */
#include "portability.h"
#include "test_util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Tolerances, relative to max |C result| (the argument of
 * tests/test_opencl.c): a few ulp per lifting step (4 steps and a scaling
 * per pass, 2 passes per level) adding up over at most 5 levels, and the C
 * path may order or round its sums differently: 2e-6 in float, the same
 * argument at double's ulp gives 1e-13. */
#define TOL_FLOAT 2e-6
#define TOL_DOUBLE 1e-13

typedef struct size2 {
    size_t w, h;
} size2;

/* Small, odd and non-power-of-two: 7x9 and 1x1 allow no level (the identity),
 * 40x6 and 6x40 one, 24x18 one (18 -> 9), 96x80 four. */
static const size2 sizes_full[] = { { 6, 6 },  { 12, 10 }, { 24, 18 }, { 40, 6 }, { 6, 40 },
                                    { 96, 80 }, { 7, 9 },  { 1, 1 },   { 64, 48 } };
static const size2 sizes_small[] = { { 6, 6 }, { 12, 10 }, { 24, 18 }, { 40, 6 },
                                     { 6, 40 }, { 7, 9 },   { 1, 1 } };

typedef struct lifting_tallies {
    port_tally fwd, inv;
} lifting_tallies;

/* wt_dwt2d on the device; under fresh_contexts on a context of its own. The
 * context's message goes to msg. */
static wt_status dwt_device(const port_device *d, wt_context *ctx, const port_wg *wg,
                            wt_precision prec, wt_direction dir, void *plane, size_t w, size_t h,
                            int levels, port_tally *t, char *msg, size_t msgcap)
{
    wt_context *own = NULL;
    wt_status st;
    if (d->fresh_contexts) {
        ctx = own = port_open(d, wg, t);
        if (!ctx) {
            snprintf(msg, msgcap, "(could not open the device)");
            return WT_ERR_CL;
        }
    }
    st = wt_dwt2d(ctx, WT_BACKEND_OPENCL, prec, dir, plane, w, h, levels);
    snprintf(msg, msgcap, "%s", wt_context_errmsg(ctx));
    wt_context_free(own);
    return st;
}

static double rel_err(wt_precision prec, const void *a, const void *b, size_t n)
{
    return prec == WT_PRECISION_FLOAT ? tu_rel_maxerr_f(a, b, n) : tu_rel_maxerr_d(a, b, n);
}

static void lifting_case(const port_device *d, wt_context *ctx, const port_wg *wg,
                         wt_precision prec, size_t w, size_t h, int levels, lifting_tallies *lt)
{
    size_t n = w * h, elem = prec == WT_PRECISION_FLOAT ? sizeof(float) : sizeof(double);
    double tol = prec == WT_PRECISION_FLOAT ? TOL_FLOAT : TOL_DOUBLE, e, e_trip;
    unsigned char *x = malloc(n * elem), *cpu = malloc(n * elem), *dev = malloc(n * elem);
    char msg[512];
    wt_status st_cpu, st_dev;
    uint64_t seed = (uint64_t)(w * 1000 + h * 10 + (size_t)levels);

    if (!x || !cpu || !dev) {
        port_case(&lt->fwd, 0, 0, "%zux%zu levels %d: out of memory", w, h, levels);
        goto done;
    }
    if (prec == WT_PRECISION_FLOAT)
        tu_fill_f((float *)(void *)x, n, seed);
    else
        tu_fill_d((double *)(void *)x, n, seed);

    /* Forward. */
    memcpy(cpu, x, n * elem);
    memcpy(dev, x, n * elem);
    st_cpu = wt_dwt2d(NULL, WT_BACKEND_CPU, prec, WT_FORWARD, cpu, w, h, levels);
    st_dev = dwt_device(d, ctx, wg, prec, WT_FORWARD, dev, w, h, levels, &lt->fwd, msg,
                        sizeof msg);
    if (st_cpu != WT_OK || st_dev != WT_OK) {
        port_case(&lt->fwd, 0, 0, "%zux%zu levels %d wg %zux%zu: C %s, device %s: %s", w, h,
                  levels, wg->x, wg->y, wt_status_name(st_cpu), wt_status_name(st_dev), msg);
        goto done;
    }
    e = rel_err(prec, dev, cpu, n);
    /* 0 levels: the plane comes back untouched, bit for bit. */
    if (levels == 0 && memcmp(dev, x, n * elem) != 0)
        port_case(&lt->fwd, 0, e, "%zux%zu levels 0 wg %zux%zu: not the identity", w, h, wg->x,
                  wg->y);
    else
        port_case(&lt->fwd, e <= tol, e, "%zux%zu levels %d wg %zux%zu: rel err %.3g > %.3g", w,
                  h, levels, wg->x, wg->y, e, tol);

    /* Inverse of the same (C) coefficients on both, and the round trip. */
    memcpy(dev, cpu, n * elem);
    st_cpu = wt_dwt2d(NULL, WT_BACKEND_CPU, prec, WT_INVERSE, cpu, w, h, levels);
    st_dev = dwt_device(d, ctx, wg, prec, WT_INVERSE, dev, w, h, levels, &lt->inv, msg,
                        sizeof msg);
    if (st_cpu != WT_OK || st_dev != WT_OK) {
        port_case(&lt->inv, 0, 0, "%zux%zu levels %d wg %zux%zu: C %s, device %s: %s", w, h,
                  levels, wg->x, wg->y, wt_status_name(st_cpu), wt_status_name(st_dev), msg);
        goto done;
    }
    e = rel_err(prec, dev, cpu, n);
    e_trip = rel_err(prec, dev, x, n);
    port_case(&lt->inv, e <= tol && e_trip <= tol, e > e_trip ? e : e_trip,
              "%zux%zu levels %d wg %zux%zu: rel err %.3g, round trip %.3g (tol %.3g)", w, h,
              levels, wg->x, wg->y, e, e_trip, tol);
done:
    free(x);
    free(cpu);
    free(dev);
}

void port_lifting(const port_device *d)
{
    const size2 *sizes = d->small ? sizes_small : sizes_full;
    size_t nsizes = d->small ? sizeof sizes_small / sizeof *sizes_small
                             : sizeof sizes_full / sizeof *sizes_full;
    int p;
    for (p = 0; p < 2; p++) {
        wt_precision prec = p ? WT_PRECISION_DOUBLE : WT_PRECISION_FLOAT;
        const char *pname = port_precision_name(prec);
        lifting_tallies lt;
        size_t g, s;

        port_tally_init(&lt.fwd, "device [%d] lifting forward %s", d->index, pname);
        port_tally_init(&lt.inv, "device [%d] lifting inverse %s", d->index, pname);
        if (prec == WT_PRECISION_DOUBLE && !d->info->has_fp64) {
            /* The library must refuse it with WT_ERR_NO_FP64 (a case). */
            static const port_wg runtime_wg = { 0, 0 };
            double plane[36] = { 0 };
            port_tally refusal;
            wt_context *ctx;
            port_tally_init(&refusal, "device [%d] lifting double refusal", d->index);
            ctx = port_open(d, &runtime_wg, &refusal);
            if (ctx) {
                wt_status st = wt_dwt2d(ctx, WT_BACKEND_OPENCL, prec, WT_FORWARD, plane, 6, 6, 1);
                port_case(&refusal, st == WT_ERR_NO_FP64, 0,
                          "6x6 double gave %s, not ERR_NO_FP64", wt_status_name(st));
                wt_context_free(ctx);
            }
            port_summary(&refusal, NULL, 0, ", WT_ERR_NO_FP64 expected");
            port_skipped(&lt.fwd, "no fp64");
            port_skipped(&lt.inv, "no fp64");
            continue;
        }
        for (g = 0; g < d->nwgs; g++) {
            const port_wg *wg = &d->wgs[g];
            /* One context per work-group size (fresh_contexts: per call). */
            wt_context *ctx = d->fresh_contexts ? NULL : port_open(d, wg, &lt.fwd);
            if (!d->fresh_contexts && !ctx)
                continue;
            for (s = 0; s < nsizes; s++) {
                int max = wt_dwt_levels_2d(sizes[s].w, sizes[s].h), lv;
                for (lv = 0; lv <= max; lv++)
                    lifting_case(d, ctx, wg, prec, sizes[s].w, sizes[s].h, lv, &lt);
            }
            wt_context_free(ctx);
        }
        port_summary(&lt.fwd, "rel err", prec == WT_PRECISION_FLOAT ? TOL_FLOAT : TOL_DOUBLE,
                     NULL);
        port_summary(&lt.inv, "rel err", prec == WT_PRECISION_FLOAT ? TOL_FLOAT : TOL_DOUBLE,
                     NULL);
    }
}
