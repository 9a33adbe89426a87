/* The direct (ground truth) methods for the near part of one pixel: the
 * texel-centre sum (d6 = 0) and the integral against the D6 reconstruction
 * (d6 = 1). Both cost in proportion to the footprint's area. */
#include "methods/method.h"
#include "scene/texel.h"

#include <math.h>
#include <stdlib.h>

/* Work bound per pixel (texels or quadrature points): 2^32 evaluations of
 * the warped filter take minutes; beyond it a warp is refused rather than
 * left running for hours (lower horizon_periods to shrink footprints). */
#define DIRECT_MAX_WORK 4294967296.0
/* The D6 integral keeps the taps of at most this many quadrature columns
 * (5 MB); a wider box (a footprint millions of texels long) computes the
 * others' at each point, so that a pixel's memory is bounded whatever its
 * footprint (the same taps, so the same sums). */
#define D6_COLUMNS_KEPT 65536

/* The footprint box without its fixed one-texel pad (which serves the D6
 * support of the wavelet method): the sampled hull plus 2 % per side. F_near
 * vanishes outside it up to the bisection error (2^-12 of a screen grid
 * step), far inside the 2 %. */
static void tight_box(const wt_footprint *fp, double *u0, double *v0, double *u1, double *v1)
{
    /* padded = hull +- (PAD + FRAC side), so hull +- FRAC side = padded -+ PAD. */
    *u0 = fp->u0 + WT_FP_PAD_TEXELS;
    *u1 = fp->u1 - WT_FP_PAD_TEXELS;
    *v0 = fp->v0 + WT_FP_PAD_TEXELS;
    *v1 = fp->v1 - WT_FP_PAD_TEXELS;
    if (*u1 < *u0) *u0 = *u1 = 0.5 * (fp->u0 + fp->u1);
    if (*v1 < *v0) *v0 = *v1 = 0.5 * (fp->v0 + fp->v1);
}

/* Magnification fallback of the texel-centre sum: no texel centre falls
 * where F_near is non-zero, so the near part is represented by the texel
 * containing tau^-1(x0), carrying the whole near weight: 1 when h's support
 * is all near (the output is then that texel), else the screen integral of h
 * less the sky and far weights, so that it mixes with them in proportion. */
void wt_pixel_nearest_texel(const wt_scene *sc, const wt_footprint *fp, double x0, double y0,
                            double sum[4], double *weight)
{
    double u, v, det, t[4], wn;
    int c;
    if (!wt_map_inverse(&sc->map, x0, y0, &u, &v) || !wt_map_jacobian(&sc->map, u, v, &det) ||
        det < sc->far_det)
        return;   /* x0 itself is not near: the near part is a sliver; drop it */
    if (fp->sky_weight == 0 && fp->far_weight == 0)
        wn = 1.0;
    else
        wn = sc->h_integral - fp->sky_weight - fp->far_weight;
    if (!(wn > 0))
        return;
    wt_texel_fetch(sc, wt_floor64(u), wt_floor64(v), t);
    for (c = 0; c < sc->tex.channels; c++)
        sum[c] = t[c] * wn;
    *weight = wn;
}

static wt_status texel_centre_sum(const wt_scene *sc, const wt_footprint *fp, double x0, double y0,
                                  double sum[4], double *weight, wt_pixel_stats *st)
{
    double bu0, bv0, bu1, bv1, fx0, fx1, fy0, fy1, work, wsum = 0, acc[4] = { 0, 0, 0, 0 };
    int64_t ix, iy, ix0, ix1, iy0, iy1;
    const int nc = sc->tex.channels;
    int c;
    tight_box(fp, &bu0, &bv0, &bu1, &bv1);
    /* Centres n + 1/2 inside [u0, u1]. */
    fx0 = ceil(bu0 - 0.5);
    fx1 = floor(bu1 - 0.5);
    fy0 = ceil(bv0 - 0.5);
    fy1 = floor(bv1 - 0.5);
    work = (fx1 >= fx0 ? fx1 - fx0 + 1 : 0) * (fy1 >= fy0 ? fy1 - fy0 + 1 : 0);
    if (work > DIRECT_MAX_WORK)
        return WT_ERR_SIZE;
    st->texels += (size_t)work;
    ix0 = (int64_t)fx0;
    ix1 = (int64_t)fx1;
    iy0 = (int64_t)fy0;
    iy1 = (int64_t)fy1;
    for (iy = iy0; iy <= iy1; iy++)
        for (ix = ix0; ix <= ix1; ix++) {
            double f = wt_warped_filter_near(sc, x0, y0, (double)ix + 0.5, (double)iy + 0.5), t[4];
            if (f == 0)
                continue;
            wt_texel_fetch(sc, ix, iy, t);
            for (c = 0; c < nc; c++)
                acc[c] += f * t[c];
            wsum += f;
        }
    if (wsum == 0) {
        wt_pixel_nearest_texel(sc, fp, x0, y0, sum, weight);
        return WT_OK;
    }
    for (c = 0; c < nc; c++)
        sum[c] = acc[c];
    *weight = wsum;
    return WT_OK;
}

static wt_status d6_integral(const wt_scene *sc, const wt_footprint *fp, double x0, double y0,
                             double sum[4], double *weight, wt_pixel_stats *st)
{
    const wt_texture_view *tv = &sc->tex;
    const int nc = tv->channels;
    const size_t plane = tv->pw * tv->ph;
    double bu0, bv0, bu1, bv1, su, sv, hu, hv, du, dv, work, wsum = 0;
    double acc[4] = { 0, 0, 0, 0 };
    size_t nu, nv, kept, i, j;
    wt_d6_taps *cols, rowt, tap;
    int *col_in;
    int c;
    tight_box(fp, &bu0, &bv0, &bu1, &bv1);
    su = bu1 - bu0;
    sv = bv1 - bv0;
    if (!(su > 0 && sv > 0))
        return WT_OK;   /* a box of no area holds no integral */
    /* Steps of at most d6_step (1/8 texel: phi varies on that scale; finer
     * for the interp D6 model at fine tolerances) resolve T_rec, and at most
     * 1/64 of the box resolve F under magnification. */
    hu = fmin(sc->d6_step, su / 64);
    hv = fmin(sc->d6_step, sv / 64);
    work = ceil(su / hu) * ceil(sv / hv);
    if (work > DIRECT_MAX_WORK)
        return WT_ERR_SIZE;
    nu = (size_t)ceil(su / hu);
    nv = (size_t)ceil(sv / hv);
    du = su / (double)nu;
    dv = sv / (double)nv;
    st->texels += (size_t)(ceil(bu1) - floor(bu0)) * (size_t)(ceil(bv1) - floor(bv0));
    kept = nu < D6_COLUMNS_KEPT ? nu : D6_COLUMNS_KEPT;
    cols = malloc(kept * sizeof *cols);
    col_in = malloc(kept * sizeof *col_in);
    if (!cols || !col_in) {
        free(cols);
        free(col_in);
        return WT_ERR_OUT_OF_MEMORY;
    }
    for (i = 0; i < kept; i++) {
        double uc;
        col_in[i] = wt_d6_coord(tv->wrap, bu0 + ((double)i + 0.5) * du, (double)tv->width, &uc);
        wt_d6_taps_at(uc - 0.5, tv->pw, &cols[i]);
    }
    for (j = 0; j < nv; j++) {
        double v = bv0 + ((double)j + 0.5) * dv, vc;
        int row_in = wt_d6_coord(tv->wrap, v, (double)tv->height, &vc);
        wt_d6_taps_at(vc - 0.5, tv->ph, &rowt);
        for (i = 0; i < nu; i++) {
            double u = bu0 + ((double)i + 0.5) * du;
            double f = wt_warped_filter_near(sc, x0, y0, u, v);
            const wt_d6_taps *ct = &cols[i < kept ? i : 0];
            int in_u = i < kept ? col_in[i] : 0;
            if (f == 0)
                continue;
            if (i >= kept) {
                double uc;
                in_u = wt_d6_coord(tv->wrap, u, (double)tv->width, &uc);
                wt_d6_taps_at(uc - 0.5, tv->pw, &tap);
                ct = &tap;
            }
            wsum += f;
            for (c = 0; c < nc; c++)
                acc[c] += f * (row_in && in_u ? wt_d6_value(tv->v0 + (size_t)c * plane, tv->pw,
                                                            ct, &rowt)
                                              : (double)sc->params.border[c]);
        }
    }
    free(cols);
    free(col_in);
    for (c = 0; c < nc; c++)
        sum[c] = acc[c] * du * dv;
    *weight = wsum * du * dv;
    return WT_OK;
}

wt_status wt_pixel_direct(const wt_scene *sc, const wt_footprint *fp, double x0, double y0,
                          int d6, double sum[4], double *weight, wt_pixel_stats *st)
{
    int c;
    for (c = 0; c < 4; c++)
        sum[c] = 0;
    *weight = 0;
    if (!fp->has_near)
        return WT_OK;
    if (!(fabs(fp->u0) < WT_MAX_TEXEL_COORD && fabs(fp->u1) < WT_MAX_TEXEL_COORD &&
          fabs(fp->v0) < WT_MAX_TEXEL_COORD && fabs(fp->v1) < WT_MAX_TEXEL_COORD))
        return WT_ERR_SIZE;
    return d6 ? d6_integral(sc, fp, x0, y0, sum, weight, st)
              : texel_centre_sum(sc, fp, x0, y0, sum, weight, st);
}

/* The footprint, then its near part by direct summation. */
static wt_status direct_pixel_of(int d6, const wt_scene *sc, const wt_pixel_at *at,
                                 wt_footprint *fp, double sum[4], double *weight,
                                 wt_pixel_stats *ps)
{
    wt_status st = wt_footprint_of(sc, at->x0, at->y0, fp);
    if (st != WT_OK || !fp->has_near)
        return st;
    return wt_pixel_direct(sc, fp, at->x0, at->y0, d6, sum, weight, ps);
}

static wt_status direct_pixel(const wt_scene *sc, void *work, int merge_here,
                              const wt_pixel_at *at, wt_footprint *fp, double sum[4],
                              double *weight, wt_pixel_stats *ps)
{
    (void)work;
    (void)merge_here;
    return direct_pixel_of(0, sc, at, fp, sum, weight, ps);
}

static wt_status direct_d6_pixel(const wt_scene *sc, void *work, int merge_here,
                                 const wt_pixel_at *at, wt_footprint *fp, double sum[4],
                                 double *weight, wt_pixel_stats *ps)
{
    (void)work;
    (void)merge_here;
    return direct_pixel_of(1, sc, at, fp, sum, weight, ps);
}

/* The texel-centre sum reads the texels alone; the D6 integral T_rec. */
const wt_method_ops wt_method_direct = { "direct", NULL, NULL, NULL, NULL, direct_pixel };
const wt_method_ops wt_method_direct_d6 = { "direct-d6", wt_method_always, NULL, NULL, NULL,
                                            direct_d6_pixel };
