/* The baseline methods, what a user would otherwise reach for, for the near
 * part of one pixel (docs/resampling.md, "Baselines"):
 *   bilinear:  the bilinear interpolant of the texels at the preimage of the
 *              pixel centre (no prefilter: the aliasing baseline);
 *   trilinear: a box-filtered MIP pyramid (lib/texture/mip.h), the level from the
 *              footprint's larger axis, bilinear in the two levels around
 *              it and linear between them, as GPUs do;
 *   ewa:       elliptical weighted average on the MIP pyramid after pbrt-v4's
 *              MIPMap::EWA (Pharr, Jakob, Humphreys, "Physically Based
 *              Rendering", 4th ed., section 10.4 "Image Texture"): the
 *              ellipse from the Jacobian at the centre's preimage, its minor
 *              axis lengthened
 *              to at most max_aniso times shorter than the major, the level
 *              from that minor axis, weights from a table, the two levels
 *              around it blended. Here the ellipse is the image of the
 *              prefilter's support (radius R) and the table is the
 *              prefilter's profile along a radius, so that on an affine map
 *              and a radial filter it approximates `direct`.
 * Each gives the near part's value at the pixel; it carries the near weight
 * of the screen quadrature (h's integral less the sky and far weights), so
 * that the horizon rule and the background mix in as for every method. */
#include "methods/interp.h"
#include "methods/method.h"
#include "texture/mip.h"
#include "scene/texel.h"

#include <math.h>

/* D tau^-1 at the pixel: the texture offsets (texels) of one output pixel
 * along x (d0) and along y (d1). 0 where unavailable. */
static int pixel_differentials(const wt_scene *sc, double u, double v, double d0[2], double d1[2])
{
    double J[4], det;
    if (!wt_interp_map_jacobian(&sc->map, u, v, J))
        return 0;
    /* the columns of J^-1 */
    det = J[0] * J[3] - J[1] * J[2];
    if (!(fabs(det) > 0) || !isfinite(det))
        return 0;
    d0[0] = J[3] / det;
    d0[1] = -J[2] / det;
    d1[0] = -J[1] / det;
    d1[1] = J[0] / det;
    return isfinite(d0[0]) && isfinite(d0[1]) && isfinite(d1[0]) && isfinite(d1[1]);
}

/* The bilinear interpolant of the input texels (the scene's wrap). */
static void bilinear(const wt_scene *sc, double u, double v, double out[4])
{
    const double lim = 4e18;
    const double x = fmax(-lim, fmin(lim, u - 0.5)), y = fmax(-lim, fmin(lim, v - 0.5));
    const double fx = floor(x), fy = floor(y), ax = x - fx, ay = y - fy;
    const int64_t ix = (int64_t)fx, iy = (int64_t)fy;
    double t00[4], t10[4], t01[4], t11[4];
    int c;
    wt_texel_fetch(sc, ix, iy, t00);
    wt_texel_fetch(sc, ix + 1, iy, t10);
    wt_texel_fetch(sc, ix, iy + 1, t01);
    wt_texel_fetch(sc, ix + 1, iy + 1, t11);
    for (c = 0; c < sc->tex.channels; c++)
        out[c] = (1 - ay) * ((1 - ax) * t00[c] + ax * t10[c]) +
                 ay * ((1 - ax) * t01[c] + ax * t11[c]);
}

/* MIP level lambda (>= 0, fractional): the two levels around it blended. */
static void trilinear(const wt_scene *sc, double lambda, double u, double v, double out[4])
{
    const wt_mip *m = sc->mip;
    const int top = m->levels - 1;
    double a[4], b[4], f;
    int l, c;
    if (!(lambda > 0))
        lambda = 0;
    if (lambda >= top) {
        wt_mip_bilinear(m, sc->tex.wrap, sc->params.border, top, u, v, out);
        return;
    }
    l = (int)floor(lambda);
    f = lambda - l;
    wt_mip_bilinear(m, sc->tex.wrap, sc->params.border, l, u, v, a);
    wt_mip_bilinear(m, sc->tex.wrap, sc->params.border, l + 1, u, v, b);
    for (c = 0; c < m->channels; c++)
        out[c] = (1 - f) * a[c] + f * b[c];
}

/* pbrt-v4's EWA at one level: e0, e1 are the ellipse's conjugate semi-axes
 * in input texels. Returns the texels read. */
static size_t ewa_level(const wt_scene *sc, int level, double u, double v, const double e0[2],
                        const double e1[2], double out[4])
{
    const wt_mip *m = sc->mip;
    const double sx = (double)m->width[level] / (double)m->width[0];
    const double sy = (double)m->height[level] / (double)m->height[0];
    const double s = u * sx - 0.5, t = v * sy - 0.5;
    const double a0 = e0[0] * sx, a1 = e0[1] * sy, b0 = e1[0] * sx, b1 = e1[1] * sy;
    /* The ellipse r^2 = A ss^2 + B ss tt + C tt^2 < 1 through the semi-axes,
     * widened by a texel of the level (the "+ 1"). */
    double A = a1 * a1 + b1 * b1 + 1, B = -2 * (a0 * a1 + b0 * b1), C = a0 * a0 + b0 * b0 + 1;
    const double invF = 1 / (A * C - B * B * 0.25);
    double det, us, vs, acc[4] = { 0, 0, 0, 0 }, wsum = 0;
    int64_t is, it, s0, s1, t0, t1;
    size_t n = 0;
    int c;
    A *= invF;
    B *= invF;
    C *= invF;
    det = 4 * A * C - B * B;
    us = 2 * sqrt(fmax(0.0, det * C)) / det;
    vs = 2 * sqrt(fmax(0.0, A * det)) / det;
    /* An ellipse reaching past WT_MAX_TEXEL_COORD (its centre 3e64 texels
     * out, a fuzz input), or of no extent (NaN): the point, as below. */
    if (!(fabs(s) + us < WT_MAX_TEXEL_COORD && fabs(t) + vs < WT_MAX_TEXEL_COORD)) {
        wt_mip_bilinear(m, sc->tex.wrap, sc->params.border, level, u, v, out);
        return 4;
    }
    s0 = (int64_t)ceil(s - us);
    s1 = (int64_t)floor(s + us);
    t0 = (int64_t)ceil(t - vs);
    t1 = (int64_t)floor(t + vs);
    for (it = t0; it <= t1; it++) {
        const double tt = (double)it - t;
        for (is = s0; is <= s1; is++) {
            const double ss = (double)is - s, r2 = A * ss * ss + B * ss * tt + C * tt * tt;
            double w, x[4];
            if (!(r2 < 1))
                continue;
            w = sc->ewa_table[(int)(r2 * WT_EWA_TABLE)];
            wt_mip_texel(m, sc->tex.wrap, sc->params.border, level, is, it, x);
            for (c = 0; c < m->channels; c++)
                acc[c] += w * x[c];
            wsum += w;
            n++;
        }
    }
    if (!(wsum != 0)) {
        /* No texel centre inside (cannot happen with the + 1): the point. */
        wt_mip_bilinear(m, sc->tex.wrap, sc->params.border, level, u, v, out);
        return n + 4;
    }
    for (c = 0; c < m->channels; c++)
        out[c] = acc[c] / wsum;
    return n;
}

static size_t ewa(const wt_scene *sc, double u, double v, const double d0[2], const double d1[2],
                  double out[4])
{
    const wt_mip *m = sc->mip;
    const double R = sc->filter.radius;
    double e0[2] = { R * d0[0], R * d0[1] }, e1[2] = { R * d1[0], R * d1[1] };
    double major, minor, lod, a[4], b[4], f;
    size_t n;
    int l, c;
    /* e1 the shorter */
    if (e0[0] * e0[0] + e0[1] * e0[1] < e1[0] * e1[0] + e1[1] * e1[1]) {
        double t0 = e0[0], t1 = e0[1];
        e0[0] = e1[0];
        e0[1] = e1[1];
        e1[0] = t0;
        e1[1] = t1;
    }
    major = hypot(e0[0], e0[1]);
    minor = hypot(e1[0], e1[1]);
    if (minor * sc->params.max_aniso < major && minor > 0) {
        const double k = major / (minor * sc->params.max_aniso);
        e1[0] *= k;
        e1[1] *= k;
        minor *= k;
    }
    if (!(minor > 0)) {
        wt_mip_bilinear(m, sc->tex.wrap, sc->params.border, 0, u, v, out);
        return 4;
    }
    /* The level where a pixel step along the minor axis is a texel. */
    lod = fmax(0.0, log2(minor / R));
    if (lod >= m->levels - 1) {
        wt_mip_texel(m, sc->tex.wrap, sc->params.border, m->levels - 1, 0, 0, out);
        return 1;
    }
    l = (int)floor(lod);
    f = lod - l;
    n = ewa_level(sc, l, u, v, e0, e1, a);
    n += ewa_level(sc, l + 1, u, v, e0, e1, b);
    for (c = 0; c < m->channels; c++)
        out[c] = (1 - f) * a[c] + f * b[c];
    return n;
}

wt_status wt_pixel_baseline(const wt_scene *sc, const wt_footprint *fp, double x0, double y0,
                            double sum[4], double *weight, wt_pixel_stats *st)
{
    double u, v, det, val[4] = { 0, 0, 0, 0 }, d0[2], d1[2], wn;
    int c;
    /* The point: the centre's preimage where it is near, else the near
     * sample nearest the centre. */
    if (!wt_map_inverse(&sc->map, x0, y0, &u, &v) || !wt_map_jacobian(&sc->map, u, v, &det) ||
        det < sc->far_det) {
        if (!fp->has_probe)
            return WT_OK;
        u = fp->probe_u;
        v = fp->probe_v;
    }
    wn = sc->h_integral - fp->sky_weight - fp->far_weight;
    if (!(wn > 0))
        return WT_OK;
    if (sc->params.method == WT_METHOD_BILINEAR || !pixel_differentials(sc, u, v, d0, d1)) {
        bilinear(sc, u, v, val);
        st->texels += 4;
    } else if (sc->params.method == WT_METHOD_TRILINEAR) {
        const double rho = fmax(hypot(d0[0], d0[1]), hypot(d1[0], d1[1]));
        trilinear(sc, log2(rho), u, v, val);
        st->texels += 8;
    } else {
        st->texels += ewa(sc, u, v, d0, d1, val);
    }
    for (c = 0; c < sc->tex.channels; c++)
        sum[c] = val[c] * wn;
    *weight = wn;
    return WT_OK;
}

/* The MIP pyramid; ewa's weights, the prefilter along a radius of its
 * support at the table's squared radii. */
static wt_status mip_prepare(wt_context *ctx, wt_scene *sc)
{
    wt_status st;
    int i;
    if ((st = wt_texture_mip(ctx, sc->texture, &sc->mip)) != WT_OK)
        return st;
    for (i = 0; i < WT_EWA_TABLE; i++)
        sc->ewa_table[i] =
            wt_prefilter_eval(&sc->filter, sc->filter.radius * sqrt((i + 0.5) / WT_EWA_TABLE), 0);
    return WT_OK;
}

/* The footprint (a homography's from its near polygon: the baselines need
 * no search of the support), then the baseline's value there. */
static wt_status baseline_pixel(const wt_scene *sc, void *work, int merge_here,
                                const wt_pixel_at *at, wt_footprint *fp, double sum[4],
                                double *weight, wt_pixel_stats *ps)
{
    wt_status st;
    (void)work;
    (void)merge_here;
    st = wt_interp_pixel_footprint(sc, 0, at->x0, at->y0, fp);
    if (st != WT_OK || !fp->has_near)
        return st;
    return wt_pixel_baseline(sc, fp, at->x0, at->y0, sum, weight, ps);
}

const wt_method_ops wt_method_bilinear = { "bilinear", NULL, NULL, NULL, NULL, baseline_pixel };
const wt_method_ops wt_method_trilinear = { "trilinear", NULL, mip_prepare, NULL, NULL,
                                            baseline_pixel };
const wt_method_ops wt_method_ewa = { "ewa", NULL, mip_prepare, NULL, NULL, baseline_pixel };
