/* The mapping tau (texture -> output): homographies, the four-point
 * perspective solve, user callbacks, and the helpers the resampler uses. */
#include "common/context.h"
#include "scene/scene.h"

#include <math.h>
#include <string.h>

static double det3(const double *a)
{
    return a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
           a[2] * (a[3] * a[7] - a[4] * a[6]);
}

/* The sum of the magnitudes of the six products of det3's expansion. */
static double det3_terms(const double *a)
{
    return fabs(a[0] * a[4] * a[8]) + fabs(a[0] * a[5] * a[7]) + fabs(a[1] * a[3] * a[8]) +
           fabs(a[1] * a[5] * a[6]) + fabs(a[2] * a[3] * a[7]) + fabs(a[2] * a[4] * a[6]);
}

/* g = D1 h D2 with D1, D2 diagonal powers of two that bring every row's,
 * then every column's, largest magnitude into [0.5, 1): exact, and free of
 * each axis' units. Returns log2 of det(h) / det(g). */
static long equilibrate_exps(const double h[9], double g[9], int rexp[3], int cexp[3])
{
    long log2det = 0;
    int r, c, e;
    memcpy(g, h, 9 * sizeof *g);
    for (r = 0; r < 3; r++) {
        double mx = fmax(fabs(g[3 * r]), fmax(fabs(g[3 * r + 1]), fabs(g[3 * r + 2])));
        rexp[r] = 0;
        if (mx == 0)
            continue;
        (void)frexp(mx, &e);
        for (c = 0; c < 3; c++)
            g[3 * r + c] = ldexp(g[3 * r + c], -e);
        rexp[r] = e;
        log2det += e;
    }
    for (c = 0; c < 3; c++) {
        double mx = fmax(fabs(g[c]), fmax(fabs(g[3 + c]), fabs(g[6 + c])));
        cexp[c] = 0;
        if (mx == 0)
            continue;
        (void)frexp(mx, &e);
        for (r = 0; r < 3; r++)
            g[3 * r + c] = ldexp(g[3 * r + c], -e);
        cexp[c] = e;
        log2det += e;
    }
    return log2det;
}

static long equilibrate(const double h[9], double g[9])
{
    int rexp[3], cexp[3];
    return equilibrate_exps(h, g, rexp, cexp);
}

/* inv = adj(a) / det. */
static void inverse3(const double *a, double det, double *inv)
{
    inv[0] = (a[4] * a[8] - a[5] * a[7]) / det;
    inv[1] = (a[2] * a[7] - a[1] * a[8]) / det;
    inv[2] = (a[1] * a[5] - a[2] * a[4]) / det;
    inv[3] = (a[5] * a[6] - a[3] * a[8]) / det;
    inv[4] = (a[0] * a[8] - a[2] * a[6]) / det;
    inv[5] = (a[2] * a[3] - a[0] * a[5]) / det;
    inv[6] = (a[3] * a[7] - a[4] * a[6]) / det;
    inv[7] = (a[1] * a[6] - a[0] * a[7]) / det;
    inv[8] = (a[0] * a[4] - a[1] * a[3]) / det;
}

/* The infinity-norm condition number of g (equilibrated, det != 0). */
static double condition(const double g[9], double det)
{
    double inv[9], ng = 0, ni = 0;
    int r;
    inverse3(g, det, inv);
    for (r = 0; r < 3; r++) {
        ng = fmax(ng, fabs(g[3 * r]) + fabs(g[3 * r + 1]) + fabs(g[3 * r + 2]));
        ni = fmax(ni, fabs(inv[3 * r]) + fabs(inv[3 * r + 1]) + fabs(inv[3 * r + 2]));
    }
    return ng * ni;
}

/* The determinant's terms must stay within this range (either way) for det
 * and the adjugate to be computed without overflow or underflow. */
#define HOMOGRAPHY_TERMS_LIMIT 1e280

wt_status wt_mapping_homography(wt_context *ctx, const double h_in[9], wt_mapping *out)
{
    double hmax = 0, det, terms, h[9];
    wt_mapping m;
    int i;
    if (!h_in || !out)
        return wt_fail(ctx, WT_ERR_NULL, "mapping: %s pointer is NULL",
                       !h_in ? "matrix" : "output");
    for (i = 0; i < 9; i++) {
        if (!isfinite(h_in[i]))
            return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                           "mapping: homography entry h[%d] (row %d, column %d) is not finite",
                           i, i / 3, i % 3);
        if (fabs(h_in[i]) > hmax)
            hmax = fabs(h_in[i]);
    }
    memcpy(h, h_in, sizeof h);
    terms = det3_terms(h);
    /* H and s H are the same mapping (s > 0 keeps the visible side W > 0):
     * an H whose determinant's terms would overflow or underflow (entries
     * near 1e100 or 1e-100 and beyond) is taken divided by a power of two
     * near its largest entry, which is exact; any other H is kept as given,
     * bit for bit. */
    if (hmax > 0 && !(terms > 1 / HOMOGRAPHY_TERMS_LIMIT && terms < HOMOGRAPHY_TERMS_LIMIT)) {
        int e;
        (void)frexp(hmax, &e);
        for (i = 0; i < 9; i++)
            h[i] = ldexp(h[i], -e);
        terms = det3_terms(h);
    }
    det = det3(h);
    /* Singular when the determinant is what cancellation leaves of its six
     * products: then the adjugate's inverse is rounding, not the mapping's.
     * Free of scale and of the units of each axis (a scaling or a
     * translation of any size has |det| = terms). */
    if (!(fabs(det) > 1e-12 * terms)) {
        /* Or no cancellation, only a determinant out of double's range (a
         * scale of 1e-300 along both axes, say): the test on D1 H D2 with
         * D1, D2 diagonal powers of two making every row and column's
         * largest entry near 1 gives the same ratio without underflow. */
        double g[9], gdet, gterms;
        const long log2det = equilibrate(h_in, g);   /* as given: h's normalisation may have flushed entries */
        gdet = det3(g);
        gterms = det3_terms(g);
        if (fabs(gdet) > 1e-12 * gterms) {
            const double l10 = log10(fabs(gdet)) + (double)log2det * log10(2.0);
            return wt_fail(ctx, WT_ERR_RANGE,
                           "mapping: the homography is not singular, but its determinant, about "
                           "%.2ge%+.0f, is beyond double's range: the texture's and the output's "
                           "units differ by more than about 1e150",
                           pow(10.0, l10 - floor(l10)), floor(l10));
        }
    }
    if (!(fabs(det) > 1e-12 * terms))
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "mapping: homography is singular (|det H| = %g is %.3g of the sum of "
                       "the magnitudes of its expansion's terms, %g; at most 1e-12 is refused)",
                       fabs(det), terms > 0 ? fabs(det) / terms : 0.0, terms);
    {
        /* Scale-free conditioning: the condition number of D1 H D2 (each
         * axis in its own units). Above 1e12 a mapped point keeps fewer
         * than 4 of double's 16 digits through H^-1 H: refused as
         * near-singular (rows nearly parallel, say), whatever |det|. */
        double g[9], gdet, cond;
        (void)equilibrate(h, g);
        gdet = det3(g);
        cond = gdet != 0 ? condition(g, gdet) : INFINITY;
        if (!(cond <= 1e12))
            return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                           "mapping: homography is singular to working precision (condition "
                           "number %.3g of the matrix with its rows and columns scaled to 1; "
                           "above 1e12 is refused)", cond);
    }
    memset(&m, 0, sizeof m);
    memcpy(m.h, h, sizeof m.h);
    m.det = det;
    /* Inverse by the adjugate: accurate since det is not the residue of
     * cancellation, while the entries' magnitudes are within 1e100 of the
     * largest (the adjugate's products then neither overflow nor
     * underflow). Beyond that (entries from 1 down to 1e-170, say), through
     * the equilibrated matrix: H^-1 = D2 G^-1 D1 for G = D1 H D2. */
    {
        double hmax2 = 0, hmin2 = INFINITY;
        for (i = 0; i < 9; i++)
            if (h[i] != 0) {
                hmax2 = fmax(hmax2, fabs(h[i]));
                hmin2 = fmin(hmin2, fabs(h[i]));
            }
        if (hmin2 >= 1e-100 * hmax2) {
            inverse3(h, det, m.hinv);
        } else {
            double g[9], ginv[9];
            int rexp[3], cexp[3], r, c;
            (void)equilibrate_exps(h, g, rexp, cexp);
            inverse3(g, det3(g), ginv);
            for (r = 0; r < 3; r++)
                for (c = 0; c < 3; c++)
                    m.hinv[3 * r + c] = ldexp(ginv[3 * r + c], -cexp[r] - rexp[c]);
        }
    }
    for (i = 0; i < 9; i++)
        if (!isfinite(m.hinv[i]))
            /* entries of very different sizes (1e69 beside 1e-317): no
             * common scale brings the inverse into double's range */
            return wt_fail(ctx, WT_ERR_RANGE,
                           "mapping: the homography is not singular, but its inverse's entry "
                           "%d is beyond double's range (its entries span too many orders of "
                           "magnitude)", i);
    *out = m;
    return WT_OK;
}

/* Twice the signed area of triangle (a, b, c). */
static double cross3(const double *p, int a, int b, int c)
{
    return (p[2 * b] - p[2 * a]) * (p[2 * c + 1] - p[2 * a + 1]) -
           (p[2 * b + 1] - p[2 * a + 1]) * (p[2 * c] - p[2 * a]);
}

/* Refuses non-finite points and collinear triples; the test is relative to
 * the squared extent of the points so it does not depend on their units,
 * and it is computed on the differences scaled by a power of two near
 * 1 / extent, so that points 1e300 or 1e-300 apart neither overflow nor
 * underflow. */
static wt_status check_quad(wt_context *ctx, const double *p, const char *which)
{
    static const int tri[4][3] = { { 0, 1, 2 }, { 0, 1, 3 }, { 0, 2, 3 }, { 1, 2, 3 } };
    double ext = 0, q[8];
    int i, t, e = 0;
    for (i = 0; i < 8; i++)
        if (!isfinite(p[i]))
            return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                           "perspective: %s point %d has a non-finite coordinate", which, i / 2);
    for (i = 0; i < 4; i++) {
        int j;
        for (j = i + 1; j < 4; j++) {
            /* halved: the difference of two finite doubles may overflow */
            const double d = hypot(p[2 * i] / 2 - p[2 * j] / 2, p[2 * i + 1] / 2 - p[2 * j + 1] / 2);
            if (d > ext)
                ext = d;
        }
    }
    if (ext > 0)
        (void)frexp(ext, &e);
    /* Points relative to point 0, in units of about the extent. */
    for (i = 0; i < 8; i++)
        q[i] = ldexp(p[i] / 2 - p[i % 2] / 2, -e);
    ext = ldexp(ext, -e);
    for (t = 0; t < 4; t++)
        if (!(fabs(cross3(q, tri[t][0], tri[t][1], tri[t][2])) > 1e-10 * ext * ext))
            return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                           "perspective: %s points %d, %d, %d are collinear (or coincide)", which,
                           tri[t][0], tri[t][1], tri[t][2]);
    return WT_OK;
}

/* Solves a (8 x 8, row-major) x = b in place by Gaussian elimination with
 * partial pivoting; returns 0 when a pivot vanishes relative to the
 * matrix's largest entry. */
static int solve8(double a[64], double b[8])
{
    double amax = 0;
    int i, j, k;
    for (i = 0; i < 64; i++)
        if (fabs(a[i]) > amax)
            amax = fabs(a[i]);
    for (k = 0; k < 8; k++) {
        int p = k;
        for (i = k + 1; i < 8; i++)
            if (fabs(a[i * 8 + k]) > fabs(a[p * 8 + k]))
                p = i;
        if (!(fabs(a[p * 8 + k]) > 1e-13 * amax))
            return 0;
        if (p != k) {
            double t;
            for (j = 0; j < 8; j++) {
                t = a[k * 8 + j];
                a[k * 8 + j] = a[p * 8 + j];
                a[p * 8 + j] = t;
            }
            t = b[k];
            b[k] = b[p];
            b[p] = t;
        }
        for (i = k + 1; i < 8; i++) {
            double f = a[i * 8 + k] / a[k * 8 + k];
            if (f == 0)
                continue;
            for (j = k; j < 8; j++)
                a[i * 8 + j] -= f * a[k * 8 + j];
            b[i] -= f * b[k];
        }
    }
    for (k = 7; k >= 0; k--) {
        double s = b[k];
        for (j = k + 1; j < 8; j++)
            s -= a[k * 8 + j] * b[j];
        b[k] = s / a[k * 8 + k];
    }
    return 1;
}

static void mul3(const double *a, const double *b, double *c)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            c[i * 3 + j] = a[i * 3] * b[j] + a[i * 3 + 1] * b[3 + j] + a[i * 3 + 2] * b[6 + j];
}

/* Similarity moving the points' centroid to 0 and their mean distance to
 * sqrt 2 (Hartley's normalisation), and its inverse. In the normalised
 * source frame the centroid is the origin, where W is the mean of W at the
 * four points: positive for any valid configuration, so h22 = 1 there
 * never excludes a solution. */
static void normaliser(const double *p, double t[9], double tinv[9])
{
    double cx = 0, cy = 0, d = 0, s;
    int i;
    for (i = 0; i < 4; i++) {
        cx += p[2 * i] / 4;
        cy += p[2 * i + 1] / 4;
    }
    for (i = 0; i < 4; i++)
        d += hypot(p[2 * i] - cx, p[2 * i + 1] - cy) / 4;
    s = sqrt(2.0) / d;
    memset(t, 0, 9 * sizeof *t);
    memset(tinv, 0, 9 * sizeof *tinv);
    t[0] = t[4] = s;
    t[2] = -s * cx;
    t[5] = -s * cy;
    t[8] = 1;
    tinv[0] = tinv[4] = 1 / s;
    tinv[2] = cx;
    tinv[5] = cy;
    tinv[8] = 1;
}

wt_status wt_mapping_perspective(wt_context *ctx, const double src[8], const double dst[8],
                                 wt_mapping *out)
{
    double ts[9], tsinv[9], td[9], tdinv[9], a[64], b[8], hn[9], tmp[9], h[9];
    double ns[8], nd[8];
    int i, pos = 0, neg = 0;
    wt_status st;
    if (!src || !dst || !out)
        return wt_fail(ctx, WT_ERR_NULL, "perspective: %s pointer is NULL",
                       !src ? "source points" : !dst ? "destination points" : "output");
    st = check_quad(ctx, src, "source");
    if (st == WT_OK)
        st = check_quad(ctx, dst, "destination");
    if (st != WT_OK)
        return st;
    normaliser(src, ts, tsinv);
    normaliser(dst, td, tdinv);
    for (i = 0; i < 4; i++) {
        ns[2 * i] = ts[0] * src[2 * i] + ts[2];
        ns[2 * i + 1] = ts[4] * src[2 * i + 1] + ts[5];
        nd[2 * i] = td[0] * dst[2 * i] + td[2];
        nd[2 * i + 1] = td[4] * dst[2 * i + 1] + td[5];
    }
    /* x (h6 u + h7 v + 1) = h0 u + h1 v + h2, likewise for y. */
    memset(a, 0, sizeof a);
    for (i = 0; i < 4; i++) {
        double u = ns[2 * i], v = ns[2 * i + 1], x = nd[2 * i], y = nd[2 * i + 1];
        double *r0 = a + (2 * i) * 8, *r1 = a + (2 * i + 1) * 8;
        r0[0] = u; r0[1] = v; r0[2] = 1; r0[6] = -u * x; r0[7] = -v * x;
        r1[3] = u; r1[4] = v; r1[5] = 1; r1[6] = -u * y; r1[7] = -v * y;
        b[2 * i] = x;
        b[2 * i + 1] = y;
    }
    if (!solve8(a, b))
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "perspective: the point pairs determine no homography (singular system)");
    for (i = 0; i < 8; i++)
        hn[i] = b[i];
    hn[8] = 1;
    mul3(hn, ts, tmp);
    mul3(tdinv, tmp, h);
    for (i = 0; i < 4; i++) {
        double w = h[6] * src[2 * i] + h[7] * src[2 * i + 1] + h[8];
        if (w > 0)
            pos++;
        else if (w < 0)
            neg++;
    }
    if (pos != 4 && neg != 4)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "perspective: no homography maps all four source points to the "
                       "destination points in front of the camera (W changes sign between them)");
    if (neg == 4)
        for (i = 0; i < 9; i++)
            h[i] = -h[i];
    st = wt_mapping_homography(ctx, h, out);
    if (st == WT_ERR_RANGE)
        return st;   /* its message says why */
    if (st != WT_OK)
        return wt_fail(ctx, st, "perspective: the solved homography is singular");
    return WT_OK;
}

wt_status wt_mapping_callbacks(wt_context *ctx,
                               int (*forward)(void *, double, double, double *, double *),
                               int (*jacobian_det)(void *, double, double, double *),
                               int (*inverse)(void *, double, double, double *, double *),
                               void *user, wt_mapping *out)
{
    if (!out)
        return wt_fail(ctx, WT_ERR_NULL, "mapping: output pointer is NULL");
    if (!forward || !jacobian_det || !inverse)
        return wt_fail(ctx, WT_ERR_NULL,
                       "mapping: the %s callback is NULL; forward, jacobian_det and inverse are "
                       "all required", !forward ? "forward" : !jacobian_det ? "jacobian_det"
                                                                            : "inverse");
    memset(out, 0, sizeof *out);
    out->forward = forward;
    out->jacobian_det = jacobian_det;
    out->inverse = inverse;
    out->user = user;
    return WT_OK;
}

/* (a, b) through the projective map g: 0 when the third component is not
 * positive (behind the camera: for H^-1, beyond the horizon). */
static int apply_projective(const double g[9], double a, double b, double *x, double *y)
{
    double w = g[6] * a + g[7] * b + g[8];
    if (!(w > 0))
        return 0;
    *x = (g[0] * a + g[1] * b + g[2]) / w;
    *y = (g[3] * a + g[4] * b + g[5]) / w;
    return isfinite(*x) && isfinite(*y);
}

int wt_map_forward(const wt_mapping *m, double u, double v, double *x, double *y)
{
    if (m->forward)
        return m->forward(m->user, u, v, x, y) && isfinite(*x) && isfinite(*y);
    return apply_projective(m->h, u, v, x, y);
}

/* H^-1 (x, y, 1) = (u, v, 1) / W(u, v): the preimage is in front of the
 * camera exactly when the third component is positive. */
int wt_map_inverse(const wt_mapping *m, double x, double y, double *u, double *v)
{
    if (m->inverse)
        return m->inverse(m->user, x, y, u, v) && isfinite(*u) && isfinite(*v);
    return apply_projective(m->hinv, x, y, u, v);
}

int wt_map_jacobian(const wt_mapping *m, double u, double v, double *det)
{
    if (m->forward) {
        if (!m->jacobian_det(m->user, u, v, det))
            return 0;
        *det = fabs(*det);
        return isfinite(*det);
    } else {
        const double *h = m->h;
        double w = h[6] * u + h[7] * v + h[8];
        if (!(w > 0))
            return 0;
        *det = fabs(m->det) / (w * w * w);
        return 1;
    }
}
