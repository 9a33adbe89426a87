/* The interp method on the device (lib/methods/interp_opencl.h states the layouts).
 *
 *   wt_interp_merge   one work-item per pixel: the pixel's packed filter
 *                     rows (level, lattice row, entries) against the texture
 *                     pyramid resident on the device; the C reference is
 *                     wt_interp_merge (lib/methods/interp_filter.c).
 *   wt_interp_sample  one work-item per pixel, no host build: the level
 *                     rule, the preimage of the support square, F sampled on
 *                     the level-C lattice rows inside it and summed against
 *                     the pyramid, i.e. the C path with max_depth = 0 for a
 *                     homography and a built-in filter. A pixel it cannot do
 *                     like the C path is flagged (out_info[4p] != 0) and
 *                     the host computes it.
 *
 * WT_ACC_DOUBLE (needs cl_khr_fp64): the pyramid, the filter values and the
 * accumulators in double, and the sampling's geometry in double with the
 * C code's operations in the C code's order (contraction to fma is off), so
 * the only differences from the C path are the last bits of exp, sin and
 * cos. Otherwise float: pyramid and accumulators in float with Kahan
 * compensation, the sampling's geometry (preimages, row cuts, offsets from
 * the pixel centre) in double-float pairs (two floats, about 44 bits), so
 * that the samples taken and the side of a filter edge they fall on are
 * the C path's, and F itself in float. */
#pragma OPENCL FP_CONTRACT OFF

#ifndef WT_CHANNELS
#error "build with -DWT_CHANNELS=1..4"
#endif

#ifdef WT_ACC_DOUBLE
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
typedef double real_t;
/* fmax(norm, this) as the C code's, so that a zero norm gives the coarsest level */
#define TINY_NORM 1e-300
#else
typedef float real_t;
#define TINY_NORM FLT_MIN
#endif

/* Flags of a pixel the sampling leaves to the host (out_info[4p]). */
#define FLAG_SKY 1        /* a corner of the support square has no visible preimage */
#define FLAG_FAR 2        /* |det D tau| < far_det (with a margin) at a corner */
#define FLAG_LEVEL 4      /* the level rule is within rounding of a power of two */
#define FLAG_WEIGHT 8     /* no weight (float, or the D6 model): the C path takes the
                             nearest texel */
#define FLAG_EDGE 16      /* float: a sample within rounding of a filter's jump */
#define FLAG_RANGE 32     /* coordinates too large for the lattice arithmetic */
#define FLAG_MODEL 64     /* the D6 model, magnified: direct-d6 (wt_interp_subtexel) */
#define FLAG_SHEAR 256   /* the C path may sample the pixel in a sheared texture
                            (lib/methods/interp_shear.c), with its own pyramid */
#define FLAG_DETAILS 128  /* the C path would refine (max_depth > 0): an edge whose jump
                             matters or a footprint whose level varies (interp_filter.c) */

/* Filter kinds, as wt_filter_kind. */
#define K_GAUSSIAN 0
#define K_BOX 1
#define K_TENT 2
#define K_RAISED_COSINE 3
#define K_MITCHELL 4
#define K_LANCZOS3 5
#define K_DISC 6

/* ---- The pyramid's bands: 16 longs per level (jx, jy), at jy * stride + jx
 * (lib/methods/interp_opencl.h). */
typedef struct axis_t {
    long bounded, n, period, shift, t, first;
} axis_t;

/* (Filled through a pointer: a struct returned by value inlines with
 * LLVM's noalias scope declarations, which Oclgrind 21.10 cannot run.) */
static void load_axis(__global const long *a, axis_t *r)
{
    r->bounded = a[0];
    r->n = a[1];
    r->period = a[2];
    r->shift = a[3];
    r->t = a[4];
    r->first = a[5];
}

/* wt_pyr_entry: the stored entry of lattice index k, -1 outside (border). */
static long entry_of(const axis_t *a, long k, int clamp)
{
    if (a->bounded) {
        long e = k - a->first;
        if (e < 0)
            return clamp ? 0 : -1;
        if (e >= a->n)
            return clamp ? a->n - 1 : -1;
        return e;
    } else {
        long m = k % a->period;
        if (m < 0)
            m += a->period;
        return ((a->t * m) % a->period) >> a->shift;
    }
}

/* ---- wt_interp_merge. */
__kernel void wt_interp_merge(__global const int *pix,        /* 2 per pixel: segment range */
                              __global const int *segs,       /* 4 per segment */
                              __global const int *ent_col,
                              __global const real_t *ent_val,
                              __global const long *lv,        /* 16 per band */
                              const int nbands,
                              const int clamp,
                              __global const real_t *pyr,     /* every level's values */
                              __global const real_t *border,  /* 4 */
                              const int npix,
                              __global real_t *out_sum,       /* 4 per pixel */
                              __global int *out_pairs)
{
    const int p = (int)get_global_id(0);
    real_t sum[4] = { 0, 0, 0, 0 };
#ifndef WT_ACC_DOUBLE
    real_t comp[4] = { 0, 0, 0, 0 };
#endif
    real_t bd[WT_CHANNELS];
    int pairs = 0, s, c;
    if (p >= npix)
        return;
    for (c = 0; c < WT_CHANNELS; c++)
        bd[c] = border[c];
    for (s = pix[2 * p]; s < pix[2 * p + 1]; s++) {
        const int band = segs[4 * s], row = segs[4 * s + 1];
        const int f_end = segs[4 * s + 3];
        int f = segs[4 * s + 2];
        axis_t ax, ay;
        long ey, base = 0;
        if (band < 0 || band >= nbands || !lv[16 * band + 13])
            continue;
        load_axis(lv + 16 * band, &ax);
        load_axis(lv + 16 * band + 6, &ay);
        ey = entry_of(&ay, row, clamp);
        if (ey >= 0)
            base = lv[16 * band + 12] + ey * ax.n * WT_CHANNELS;
        for (; f < f_end; f++) {
            const real_t w = ent_val[f];
            const long ex = ey >= 0 ? entry_of(&ax, ent_col[f], clamp) : -1;
            for (c = 0; c < WT_CHANNELS; c++) {
                const real_t g = ex < 0 ? bd[c] : pyr[base + ex * WT_CHANNELS + c];
#ifdef WT_ACC_DOUBLE
                sum[c] += w * g;
#else
                /* Kahan: comp holds what the last addition lost. */
                const real_t y = w * g - comp[c];
                const real_t z = sum[c] + y;
                comp[c] = (z - sum[c]) - y;
                sum[c] = z;
#endif
            }
            pairs++;
        }
    }
    for (c = 0; c < 4; c++)
        out_sum[4 * p + c] = sum[c];
    out_pairs[p] = pairs;
}

/* ---- wt_interp_sample. */

#define WT_PI_ 3.14159265358979323846

/* The scene parameters (lib/methods/interp_opencl.c fills them). Double: P_H is
 * H (9), P_HINV H^-1 (9), then |det H|, far_det, the support's half side s,
 * the radius R, sigma, alpha * sigma_eff, the background (4), the far
 * value (4). Float: every number as a (hi, lo) pair of floats at twice the
 * index. */
#define P_H 0
#define P_HINV 9
#define P_ADET 18
#define P_FAR 19
#define P_S 20
#define P_R 21
#define P_SIGMA 22
#define P_ALPHA 23
#define P_BG 24      /* the background colour (4) */
#define P_FARV 28    /* the far part's value (4) */
#define P_DTOL 32    /* detail_tol, 0 when max_depth is 0 (no details) */
#define P_EDGE 33    /* the prefilter's jump at its radius over its peak */
#define P_SHEAR 34   /* the largest shear the C path may use, 0 for none */
#define P_SMOOTH 35  /* 1 where the level rule may spend its budget (wt_interp_filter_smooth) */
#define P_COUNT 36
/* A scene number in the kernel's precision. */
#ifdef WT_ACC_DOUBLE
#define P_AT(i) P[(i)]
#else
#define P_AT(i) P[2 * (i)]
#endif

/* wt_prefilter_eval for the built-in kinds, the same formulas. */
static real_t sinc_(real_t x)
{
    real_t px;
    if (fabs(x) < (real_t)1e-8)
        return 1;
    px = (real_t)WT_PI_ * x;
    return sin(px) / px;
}

static real_t mitchell_(real_t t)
{
    const real_t B = (real_t)1.0 / (real_t)3.0, C = (real_t)1.0 / (real_t)3.0;
    if (t < 1)
        return ((12 - 9 * B - 6 * C) * t * t * t + (-18 + 12 * B + 6 * C) * t * t + (6 - 2 * B)) /
               6;
    if (t < 2)
        return ((-B - 6 * C) * t * t * t + (6 * B + 30 * C) * t * t + (-12 * B - 48 * C) * t +
                (8 * B + 24 * C)) /
               6;
    return 0;
}

static real_t filter_eval(int kind, real_t R, real_t sigma, real_t dx, real_t dy)
{
    const real_t r2 = dx * dx + dy * dy, ax = fabs(dx), ay = fabs(dy);
    real_t r, rp;
    switch (kind) {
    case K_GAUSSIAN:
        return r2 < R * R ? exp(-r2 / (2 * sigma * sigma)) : (real_t)0;
    case K_BOX:
        return ax < R && ay < R ? (real_t)1 : (real_t)0;
    case K_TENT:
        return ax < R && ay < R ? (1 - ax / R) * (1 - ay / R) : (real_t)0;
    case K_DISC:
        return r2 < R * R ? (real_t)1 : (real_t)0;
    default:
        break;
    }
    if (!(r2 < R * R))
        return 0;
    r = sqrt(r2);
    switch (kind) {
    case K_RAISED_COSINE:
        return (real_t)0.5 * (1 + cos((real_t)WT_PI_ * r / R));
    case K_MITCHELL:
        return mitchell_(2 * r / R);
    case K_LANCZOS3:
        rp = 3 * r / R;
        return sinc_(rp) * sinc_(rp / 3);
    default:
        return 0;
    }
}

/* level_for (lib/methods/interp_filter.c): the largest j <= max_level with
 * 2^j <= r; *ambiguous when r lies within eps (relative) of the power of
 * two that decides it. */
static int level_for(real_t r, int max_level, real_t eps, int *ambiguous)
{
    int j = 0;
    r *= 1 + (real_t)WT_INTERP_LEVEL_SLACK;
    while (j < max_level && ldexp((real_t)1, j + 1) <= r)
        j++;
    if ((j < max_level && r >= ldexp((real_t)1, j + 1) * (1 - eps)) ||
        (j > 0 && r < ldexp((real_t)1, j) * (1 + eps)))
        *ambiguous = 1;
    return j;
}

/* spend_budget (lib/methods/interp_filter.c): one axis may take the next level
 * while the two terms q^6 stay within 2; *ambiguous when a comparison that
 * decides it lies within 8 eps (relative). */
static void spend_budget(real_t qx, real_t qy, int max_level, int aniso, real_t eps, int *jx,
                         int *jy, int *ambiguous)
{
    const real_t qx2 = qx * qx, qy2 = qy * qy;
    const real_t ex = qx2 * qx2 * qx2, ey = qy2 * qy2 * qy2;
    const real_t lim = 2 * (1 + (real_t)WT_INTERP_LEVEL_SLACK), band = 8 * eps * lim;
    const real_t sx = 64 * ex + ey, sy = ex + 64 * ey;
    const int room_x = *jx < max_level && *jx + 1 <= *jy + aniso;
    const int room_y = *jy < max_level && *jy + 1 <= *jx + aniso;
    const int can_x = room_x && sx <= lim, can_y = room_y && sy <= lim;
    if ((room_x && fabs(sx - lim) <= band) || (room_y && fabs(sy - lim) <= band) ||
        (can_x && can_y && fabs(ex - ey) <= 8 * eps * fmax(ex, ey)))
        *ambiguous = 1;
    if (can_x && (!can_y || ex <= ey))
        (*jx)++;
    else if (can_y)
        (*jy)++;
}

/* wt_interp_levels_at from the Jacobian's largest singular value and its
 * columns' norms at the point; smooth: wt_interp_filter_smooth. */
static void levels_of(real_t smax, real_t nu, real_t nv, real_t scale, int max_level, int aniso,
                      int smooth, real_t eps, int *jx, int *jy, int *ambiguous)
{
    *jx = *jy = 0;
    if (!(smax > 0))
        return;
    if (aniso == 0) {
        *jx = *jy = level_for(scale / smax, max_level, eps, ambiguous);
        return;
    }
    *jx = level_for(scale / fmax(nu, (real_t)TINY_NORM), max_level, eps, ambiguous);
    *jy = level_for(scale / fmax(nv, (real_t)TINY_NORM), max_level, eps, ambiguous);
    if (*jx > *jy + aniso)
        *jx = *jy + aniso;
    if (*jy > *jx + aniso)
        *jy = *jx + aniso;
    if (smooth)
        spend_budget(ldexp(fmax(nu, (real_t)TINY_NORM), *jx) / scale,
                     ldexp(fmax(nv, (real_t)TINY_NORM), *jy) / scale, max_level, aniso, eps,
                     jx, jy, ambiguous);
}

/* wt_interp_homography_jacobian (lib/methods/interp_filter.c): D tau of the
 * homography h at (u, v), row-major; 0 where W <= 0. */
static int homography_jacobian(const real_t *h, real_t u, real_t v, real_t *J)
{
    real_t w = h[6] * u + h[7] * v + h[8], iw, x, y;
    if (!(w > 0))
        return 0;
    iw = 1 / w;
    x = (h[0] * u + h[1] * v + h[2]) * iw;
    y = (h[3] * u + h[4] * v + h[5]) * iw;
    J[0] = (h[0] - x * h[6]) * iw;
    J[1] = (h[1] - x * h[7]) * iw;
    J[2] = (h[3] - y * h[6]) * iw;
    J[3] = (h[4] - y * h[7]) * iw;
    return 1;
}

#ifdef WT_ACC_DOUBLE
/* ------------------------------------------------ double: the C code. */

#define EPS_LEVEL 1e-12
/* A corner is beyond the horizon (or visible) when the third row of H^-1
 * is below (above) this times the sum of its terms' magnitudes. */
#define VIS_MARGIN 1e-9
/* A corner is "far" below (1 + this) far_det: the footprint's interior
 * samples see |det| computed from their own preimages, a few ulps off. */
#define FAR_MARGIN 1e-9
/* The C path cuts rows to the quad with a slack of 1e-9 (1 + |u|) inside
 * its footprint box, which is at least a texel wider than the quad: the box
 * never binds while |u|, |v| < 1e7. */
#define COORD_MAX 1e7

/* apply_projective (lib/scene/mapping.c): 0 when W <= 0 or not finite. */
static int projective(const real_t *g, real_t a, real_t b, real_t *x, real_t *y)
{
    real_t w = g[6] * a + g[7] * b + g[8];
    if (!(w > 0))
        return 0;
    *x = (g[0] * a + g[1] * b + g[2]) / w;
    *y = (g[3] * a + g[4] * b + g[5]) / w;
    return isfinite(*x) && isfinite(*y);
}

/* |det D tau| at (u, v) (wt_map_jacobian), -1 when W <= 0. */
static real_t jac_det(const real_t *h, real_t adet, real_t u, real_t v)
{
    real_t w = h[6] * u + h[7] * v + h[8];
    if (!(w > 0))
        return -1;
    return adet / (w * w * w);
}

#ifdef WT_ACC_DOUBLE
/* disc_row (lib/methods/interp_filter.c): row v cut to the preimage of the
 * gaussian's disc of radius^2 R2 around (x0, y0), an ellipse's chord where
 * the quadratic's leading term a is large against its parts, widened by
 * 1e-6 relative; only samples that are 0 are skipped (the same rows as the
 * C path's, so the same samples). */
static void disc_row(const real_t *h, real_t x0, real_t y0, real_t R2, real_t v, real_t *lo,
                     real_t *hi)
{
    const real_t p1 = h[0] - x0 * h[6], q1 = (h[1] - x0 * h[7]) * v + h[2] - x0 * h[8];
    const real_t p2 = h[3] - y0 * h[6], q2 = (h[4] - y0 * h[7]) * v + h[5] - y0 * h[8];
    const real_t p3 = h[6], q3 = h[7] * v + h[8];
    const real_t pp = p1 * p1 + p2 * p2, a = pp - R2 * p3 * p3;
    const real_t b = 2 * (p1 * q1 + p2 * q2 - R2 * p3 * q3);
    const real_t c = q1 * q1 + q2 * q2 - R2 * q3 * q3;
    real_t d, sq, r1, r2, m;
    if (!(a > 1e-3 * pp) || !isfinite(a) || !isfinite(b) || !isfinite(c))
        return;
    d = b * b - 4 * a * c;
    if (!(d > 0)) {
        if (d < -1e-9 * b * b) {
            *hi = *lo - 1;
            return;
        }
        d = 0;
    }
    sq = sqrt(d);
    r1 = b >= 0 ? (-b - sq) / (2 * a) : 2 * c / (-b + sq);
    r2 = b >= 0 ? (2 * c) / (-b - sq) : (-b + sq) / (2 * a);
    if (!isfinite(r1) || !isfinite(r2))
        return;
    if (r1 > r2) {
        m = r1;
        r1 = r2;
        r2 = m;
    }
    m = 1e-6 * (1 + fabs(r1) + fabs(r2)) + 1e-6 * (r2 - r1);
    *lo = fmax(*lo, r1 - m);
    *hi = fmin(*hi, r2 + m);
}
#endif

/* poly_row (lib/methods/interp_filter.c) for the quad (the near polygon of a
 * wholly near pixel: the corners' preimages, near_polygon's order). */
static int quad_row(const real_t *q, real_t v, real_t *lo, real_t *hi)
{
    int i, any = 0;
    *lo = INFINITY;
    *hi = -INFINITY;
    for (i = 0; i < 4; i++) {
        const int k = (i + 1) % 4;
        real_t au = q[2 * i], av = q[2 * i + 1], bu = q[2 * k], bv = q[2 * k + 1];
        if ((v < av && v < bv) || (v > av && v > bv))
            continue;
        if (av == bv) {
            *lo = fmin(*lo, fmin(au, bu));
            *hi = fmax(*hi, fmax(au, bu));
        } else {
            real_t u = au + (bu - au) * (v - av) / (bv - av);
            *lo = fmin(*lo, u);
            *hi = fmax(*hi, u);
        }
        any = 1;
    }
    return any;
}

/* jacobian_norms (lib/methods/interp_filter.c), the same operations: the largest
 * singular value of D tau at (u, v), 0 when unavailable, and the norms of
 * its columns. */
static real_t jac_norms(const real_t *h, real_t u, real_t v, real_t *nu, real_t *nv)
{
    real_t J[4], a, b, c, d, m, im, S, det, disc;
    if (!homography_jacobian(h, u, v, J))
        return 0;
    a = J[0];
    b = J[1];
    c = J[2];
    d = J[3];
    m = fmax(fmax(fabs(a), fabs(b)), fmax(fabs(c), fabs(d)));
    if (!(m > 0) || !isfinite(m))
        return 0;
    im = 1 / m;
    if (!isfinite(im))
        return 0;
    a *= im;
    b *= im;
    c *= im;
    d *= im;
    *nu = m * sqrt(a * a + c * c);
    *nv = m * sqrt(b * b + d * d);
    S = a * a + b * b + c * c + d * d;
    det = a * d - b * c;
    disc = S * S - 4 * det * det;
    return m * sqrt(0.5 * (S + sqrt(disc > 0 ? disc : 0)));
}
#else
/* ------------------------------------------------ float: double-float geometry. */

#define EPS_LEVEL 1e-5f
#define VIS_MARGIN 1e-5f
#define FAR_MARGIN 1e-4f
/* Lattice points 2^C k + 1/2 are exact floats below 2^23. */
#define COORD_MAX 4194304.0f
/* A sample whose |dx| (box) or r^2 (disc, gaussian) is this close
 * (relative) to the jump: the float comparison may disagree with the C
 * path's double one (dx is good to ~1e-12, then rounded to float). */
#define EDGE_EPS 1e-6f
/* The float quad is widened by this (relative to 1 + max |coordinate|) so
 * that it holds every lattice point of the C path's quad and slack. */
#define QUAD_WIDEN 1e-6f

typedef float2 df_t;   /* (hi, lo), value hi + lo */

static df_t two_sum(float a, float b)
{
    float s = a + b, bb = s - a;
    return (df_t)(s, (a - (s - bb)) + (b - bb));
}

static df_t quick_two_sum(float a, float b)
{
    float s = a + b;
    return (df_t)(s, b - (s - a));
}

static df_t df_add(df_t x, df_t y)
{
    df_t s = two_sum(x.x, y.x);
    return quick_two_sum(s.x, s.y + x.y + y.y);
}

static df_t df_neg(df_t x)
{
    return (df_t)(-x.x, -x.y);
}

/* x * y for a float y (exact product of the high parts by fma). */
static df_t df_mulf(df_t x, float y)
{
    float p = x.x * y;
    float e = fma(x.x, y, -p) + x.y * y;
    return quick_two_sum(p, e);
}

static df_t df_mul(df_t x, df_t y)
{
    float p = x.x * y.x;
    float e = fma(x.x, y.x, -p) + (x.x * y.y + x.y * y.x);
    return quick_two_sum(p, e);
}

static df_t df_div(df_t x, df_t y)
{
    float q1 = x.x / y.x, q2;
    df_t r = df_add(x, df_neg(df_mulf(y, q1)));
    q2 = r.x / y.x;
    r = df_add(r, df_neg(df_mulf(y, q2)));
    return df_add(quick_two_sum(q1, q2), (df_t)(r.x / y.x, 0));
}

static df_t df_of(float x)
{
    return (df_t)(x, 0);
}

/* g (9 pairs) at (a, b): (X, Y, W) in double-float. */
static void df_affine3(__global const float *g, df_t a, df_t b, df_t *X, df_t *Y, df_t *W)
{
    df_t gg[9];
    int i;
    for (i = 0; i < 9; i++)
        gg[i] = (df_t)(g[2 * i], g[2 * i + 1]);
    *X = df_add(df_add(df_mul(gg[0], a), df_mul(gg[1], b)), gg[2]);
    *Y = df_add(df_add(df_mul(gg[3], a), df_mul(gg[4], b)), gg[5]);
    *W = df_add(df_add(df_mul(gg[6], a), df_mul(gg[7], b)), gg[8]);
}

/* The preimage of screen point (a, b) through H^-1; 0 when not visible. */
static int df_projective(__global const float *g, df_t a, df_t b, df_t *x, df_t *y)
{
    df_t X, Y, W;
    df_affine3(g, a, b, &X, &Y, &W);
    if (!(W.x > 0))
        return 0;
    *x = df_div(X, W);
    *y = df_div(Y, W);
    return isfinite(x->x) && isfinite(y->x);
}

/* The u-interval of row v in the float quad q widened by `widen`: a
 * superset of poly_row's (the vertices are good to ~1e-7 relative). */
static int quad_row_wide(const float *q, float v, float widen, float *lo, float *hi)
{
    int i, any = 0;
    *lo = INFINITY;
    *hi = -INFINITY;
    for (i = 0; i < 4; i++) {
        float au = q[2 * i], av = q[2 * i + 1], bu = q[(2 * i + 2) % 8],
              bv = q[(2 * i + 3) % 8];
        float vmin = fmin(av, bv), vmax = fmax(av, bv), t, u;
        if (v < vmin - widen || v > vmax + widen)
            continue;
        any = 1;
        if (vmax - vmin <= widen) {
            /* Nearly along the row: all of it. */
            *lo = fmin(*lo, fmin(au, bu));
            *hi = fmax(*hi, fmax(au, bu));
            continue;
        }
        t = (v - av) / (bv - av);
        t = clamp(t, 0.0f, 1.0f);
        u = au + (bu - au) * t;
        /* The slope turns the vertices' error in v into one in u. */
        {
            float slack = widen * (1 + fabs(bu - au) / (vmax - vmin));
            *lo = fmin(*lo, u - slack);
            *hi = fmax(*hi, u + slack);
        }
    }
    return any;
}

/* jac_norms at the preimage (u, v): the Jacobian's entries in
 * double-float, then the largest singular value in the cancellation-free
 * form (|(a + d, c - b)| + |(a - d, b + c)|) / 2 (the C code's
 * sqrt(S^2 - 4 det^2) would lose half the float digits where the two
 * singular values are close) and the columns' norms. */
static float jac_norms_df(__global const float *P, df_t u, df_t v, float *nu, float *nv)
{
    df_t X, Y, W, x, y, hh[9];
    float a, b, c, d, m, s1, s2;
    int i;
    for (i = 0; i < 9; i++)
        hh[i] = (df_t)(P[2 * (P_H + i)], P[2 * (P_H + i) + 1]);
    df_affine3(P + 2 * P_H, u, v, &X, &Y, &W);
    if (!(W.x > 0))
        return 0;
    x = df_div(X, W);
    y = df_div(Y, W);
    a = df_div(df_add(hh[0], df_neg(df_mul(x, hh[6]))), W).x;
    b = df_div(df_add(hh[1], df_neg(df_mul(x, hh[7]))), W).x;
    c = df_div(df_add(hh[3], df_neg(df_mul(y, hh[6]))), W).x;
    d = df_div(df_add(hh[4], df_neg(df_mul(y, hh[7]))), W).x;
    m = fmax(fmax(fabs(a), fabs(b)), fmax(fabs(c), fabs(d)));
    if (!(m > 0) || !isfinite(m))
        return 0;
    *nu = hypot(a, c);
    *nv = hypot(b, d);
    a /= m;
    b /= m;
    c /= m;
    d /= m;
    s1 = sqrt((a + d) * (a + d) + (c - b) * (c - b));
    s2 = sqrt((a - d) * (a - d) + (b + c) * (b + c));
    return m * 0.5f * (s1 + s2);
}
#endif

/* lib/methods/interp_shear.c's cell_area: the lattice cell in texels that the
 * level rule gives columns of norms na, nb (output pixels per texel). */
static real_t shear_cell(real_t k, real_t cap, real_t na, real_t nb)
{
    real_t su = na > 0 ? fmax((real_t)1, k / na) : 1, sv = nb > 0 ? fmax((real_t)1, k / nb) : 1;
    if (su > cap * sv)
        su = cap * sv;
    if (sv > cap * su)
        sv = cap * su;
    return su * sv;
}

/* Whether wt_interp_shear_choose (lib/methods/interp_shear.c) may shear the pixel
 * whose centre's preimage is (u, v): the same test with a margin, both
 * roundings of each family's shear, and no look at which shears the warp
 * admitted (the host decides those pixels; unsheared there, they come out
 * as the device would have them). */
#define SHEAR_MARGIN 1e-4
static int shear_possible(const real_t *h, real_t u, real_t v, real_t k, real_t cap, int smax)
{
    real_t J[4], a0, a1, b0, b1, aa, bb, ab, na, nb, best, f;
    int i, sv;
    if (smax <= 0 || !homography_jacobian(h, u, v, J))
        return 0;
    a0 = J[0];
    a1 = J[2];
    b0 = J[1];
    b1 = J[3];
    aa = a0 * a0 + a1 * a1;
    bb = b0 * b0 + b1 * b1;
    ab = a0 * b0 + a1 * b1;
    na = sqrt(aa);
    nb = sqrt(bb);
    if (!(na > 0) || !(nb > 0) || !isfinite(na * nb))
        return 1;   /* the host decides */
    best = fmax(2 * shear_cell(k, cap, na, nb), (real_t)4) * (1 - (real_t)SHEAR_MARGIN);
    for (i = 0; i < 4; i++) {
        f = i < 2 ? -ab / aa : -ab / bb;
        f = fmin(fmax(f, (real_t)-smax), (real_t)smax);
        sv = (int)(i % 2 ? ceil(f) : floor(f));
        if (sv == 0)
            continue;
        if (i < 2 && shear_cell(k, cap, na, sqrt(fmax((real_t)0, sv * sv * aa + 2 * sv * ab + bb))) >= best)
            return 1;
        if (i >= 2 && shear_cell(k, cap, sqrt(fmax((real_t)0, aa + 2 * sv * ab + sv * sv * bb)), nb) >= best)
            return 1;
    }
    return 0;
}

__kernel void wt_interp_sample(__global const real_t *P,       /* the scene, P_COUNT (float: pairs) */
                               const int kind,
                               __global const long *lv,        /* 16 per band */
                               const int stride,               /* of the band ids */
                               const int max_level,            /* the level rule's cap */
                               const int aniso,                /* params.aniso_levels */
                               const int clamp,
                               const int texel0,               /* the texel model (else D6):
                                                                  level 0 holds the texels */
                               __global const real_t *pyr,
                               __global const real_t *border,  /* 4 */
                               const long first,               /* first pixel of the tile */
                               const int npix,
                               const long out_w,
                               __global real_t *out_sum,       /* 4 per pixel */
                               __global real_t *out_weight,
                               __global int *out_info)         /* 4 per pixel: flags, levels
                                                                  jx | jy << 16, samples,
                                                                  non-zero samples */
{
    const int gid = (int)get_global_id(0);
    const long p = first + gid;
    real_t h[9], hinv[9], q[8], sum[4] = { 0, 0, 0, 0 }, weight = 0, x0, y0, s, R, sigma;
    real_t adet, far_det, alpha_scale, smooth, step, vstep, scale4, bd[WT_CHANNELS], qvmin, qvmax, M = 0;
    real_t fpeak = 0;   /* the largest |F| sampled */
    real_t nden;        /* -1 / (2 sigma^2), the gaussian's exponent factor */
#ifndef WT_ACC_DOUBLE
    real_t comp[4] = { 0, 0, 0, 0 }, wcomp = 0;
    df_t ds;
#endif
    int flags = 0, Cx = 0, Cy = 0, Lx = 0, Ly = 0, band, i, c, ambiguous = 0;
    int nsky = 0, nfar = 0, nnear = 0;
    long samples = 0, coefs = 0, k, kq0, kq1;
    axis_t ax, ay;
    long off;

    if (gid >= npix)
        return;
    for (i = 0; i < 9; i++) {
#ifdef WT_ACC_DOUBLE
        h[i] = P[P_H + i];
        hinv[i] = P[P_HINV + i];
#else
        h[i] = P[2 * (P_H + i)] + P[2 * (P_H + i) + 1];
        hinv[i] = P[2 * (P_HINV + i)] + P[2 * (P_HINV + i) + 1];
#endif
    }
#ifdef WT_ACC_DOUBLE
    adet = P[P_ADET];
    far_det = P[P_FAR];
    s = P[P_S];
    R = P[P_R];
    sigma = P[P_SIGMA];
    alpha_scale = P[P_ALPHA];
    smooth = P[P_SMOOTH];
#else
    adet = P[2 * P_ADET];
    far_det = P[2 * P_FAR];
    s = P[2 * P_S];
    ds = (df_t)(P[2 * P_S], P[2 * P_S + 1]);
    R = P[2 * P_R];
    sigma = P[2 * P_SIGMA];
    alpha_scale = P[2 * P_ALPHA];
    smooth = P[2 * P_SMOOTH];
#endif
    nden = -1 / (2 * sigma * sigma);
    for (c = 0; c < WT_CHANNELS; c++)
        bd[c] = border[c];
    /* p - (p / w) w rather than p % w: clang pairs the two into a form with
     * LLVM's freeze, which Oclgrind 21.10 cannot run */
    y0 = (real_t)(p / out_w);
    x0 = (real_t)(p - (long)y0 * out_w) + (real_t)0.5;
    y0 += (real_t)0.5;

    /* The support square's corners (near_polygon's order): their preimages
     * (the quad) and whether they are near (|det D tau| >= far_det), far or
     * beyond the horizon, each decided with a margin. Visibility (the third
     * row of H^-1) and 1/W are affine on the screen, so all four near means
     * the whole square is near: the C path's footprint has no sky or far
     * part (wt_interp_footprint); all four beyond the horizon, all sky; all
     * four far, all far. */
    for (i = 0; i < 4; i++) {
        const real_t cx = i == 1 || i == 2 ? 1 : -1, cy = i >= 2 ? 1 : -1;
        real_t u, v, det, wq, wscale;
#ifdef WT_ACC_DOUBLE
        const real_t a = x0 + cx * s, b = y0 + cy * s;
        wq = hinv[6] * a + hinv[7] * b + hinv[8];
        wscale = fabs(hinv[6] * a) + fabs(hinv[7] * b) + fabs(hinv[8]);
        if (wq < -VIS_MARGIN * wscale) {
            nsky++;
            continue;
        }
        if (!(wq > VIS_MARGIN * wscale) || !projective(hinv, a, b, &u, &v)) {
            flags |= FLAG_SKY;
            continue;
        }
        det = jac_det(h, adet, u, v);
#else
        df_t du, dv, X, Y, W;
        const df_t a = df_add(df_of(x0), cx > 0 ? ds : df_neg(ds));
        const df_t b = df_add(df_of(y0), cy > 0 ? ds : df_neg(ds));
        df_affine3(P + 2 * P_HINV, a, b, &X, &Y, &W);
        wq = W.x;
        wscale = fabs(hinv[6] * a.x) + fabs(hinv[7] * b.x) + fabs(hinv[8]);
        if (wq < -VIS_MARGIN * wscale) {
            nsky++;
            continue;
        }
        if (!(wq > VIS_MARGIN * wscale)) {
            flags |= FLAG_SKY;
            continue;
        }
        du = df_div(X, W);
        dv = df_div(Y, W);
        u = du.x;
        v = dv.x;
        if (!isfinite(u) || !isfinite(v)) {
            flags |= FLAG_SKY;
            continue;
        }
        df_affine3(P + 2 * P_H, du, dv, &X, &Y, &W);
        det = W.x > 0 ? adet / (W.x * W.x * W.x) : -1;
#endif
        if (det >= far_det * (1 + FAR_MARGIN)) {
            nnear++;
            q[2 * i] = u;
            q[2 * i + 1] = v;
            M = fmax(M, fmax(fabs(u), fabs(v)));
        } else if (det < far_det * (1 - FAR_MARGIN)) {
            nfar++;
        } else {
            flags |= FLAG_FAR;
        }
    }
    if (nsky == 4 || (nfar == 4 && !clamp)) {
        /* No near part: the C path's value is the background (or the far
         * value: the texture's mean, the border colour for border) times
         * the quadrature's weight over that weight; returned as the value
         * over a weight of 1. (Clamp's far part takes point samples.) */
        for (c = 0; c < 4; c++)
            out_sum[4 * gid + c] = nsky == 4 ? P_AT(P_BG + c) : P_AT(P_FARV + c);
        out_weight[gid] = 1;
        out_info[4 * gid] = 0;
        out_info[4 * gid + 1] = 0;
        out_info[4 * gid + 2] = 0;
        out_info[4 * gid + 3] = 0;
        return;
    }
    if (nnear != 4)
        flags |= (nsky ? FLAG_SKY : 0) | (nfar ? FLAG_FAR : 0);
    if (!flags && !(M < COORD_MAX))
        flags |= FLAG_RANGE;
    if (flags) {
        out_info[4 * gid] = flags;
        out_info[4 * gid + 1] = 0;
        out_info[4 * gid + 2] = 0;
        out_info[4 * gid + 3] = 0;
        for (c = 0; c < 4; c++)
            out_sum[4 * gid + c] = 0;
        out_weight[gid] = 0;
        return;
    }

    /* The levels (levels_around and wt_interp_build in lib/methods/interp_filter.c):
     * per axis the coarsest (and the finest) the rule asks at the centre's
     * preimage and at the preimages of the four points at 0.7 s on the
     * diagonals (those that are near); the finer where they differ by one;
     * then, where the pyramid lacks that band, finer ones as
     * wt_interp_build steps down. */
    for (i = -1; i < 4; i++) {
        const real_t dx = i == 1 || i == 2 ? 1 : -1, dy = i >= 2 ? 1 : -1;
        real_t smax, w, u, v, nu = 0, nv = 0;
        int jx, jy, vis;
#ifdef WT_ACC_DOUBLE
        if (i < 0)
            vis = projective(hinv, x0, y0, &u, &v);
        else
            vis = projective(hinv, x0 + (real_t)0.7 * s * dx, y0 + (real_t)0.7 * s * dy, &u, &v);
        smax = vis ? jac_norms(h, u, v, &nu, &nv) : 0;
#else
        df_t du, dv;
        if (i < 0)
            vis = df_projective(P + 2 * P_HINV, df_of(x0), df_of(y0), &du, &dv);
        else
            vis = df_projective(P + 2 * P_HINV, df_add(df_of(x0), df_mulf(ds, 0.7f * dx)),
                                df_add(df_of(y0), df_mulf(ds, 0.7f * dy)), &du, &dv);
        u = du.x;
        v = dv.x;
        smax = vis ? jac_norms_df(P, du, dv, &nu, &nv) : 0;
#endif
        if (!vis) {
            /* Inside the near square: not expected; the host decides. */
            ambiguous = 1;
            continue;
        }
        if (i >= 0) {
            /* a point that is not near is skipped */
            w = h[6] * u + h[7] * v + h[8];
            if (!(w > 0) || adet / (w * w * w) < far_det)
                continue;
        }
        /* The D6 model below the texel lattice (wt_interp_subtexel: at any
         * of these points, alpha sigma_eff < sigma_max) is direct-d6's. */
        if (!texel0 && smax > 0 && alpha_scale < smax * (1 + EPS_LEVEL))
            flags |= FLAG_MODEL;
        levels_of(smax, nu, nv, alpha_scale, max_level, aniso, smooth != 0,
                  EPS_LEVEL, &jx, &jy, &ambiguous);
        Cx = i < 0 || jx > Cx ? jx : Cx;
        Cy = i < 0 || jy > Cy ? jy : Cy;
        Lx = i < 0 || jx < Lx ? jx : Lx;
        Ly = i < 0 || jy < Ly ? jy : Ly;
    }
    /* a footprint whose scale spans one level samples at the finer one */
    if (Cx - Lx == 1)
        Cx = Lx;
    if (Cy - Ly == 1)
        Cy = Ly;
    while (Cx >= stride || Cy >= stride || !lv[16 * (Cy * stride + Cx) + 13]) {
        const int mx = Cx >= Cy, my = Cy >= Cx;
        Cx -= mx;
        Cy -= my;
    }
    if (ambiguous)
        flags |= FLAG_LEVEL;
    if (!flags && aniso > 0 && texel0 && !clamp) {
        /* at the centre's preimage, the probe of the C path's choice */
        real_t u, v;
#ifdef WT_ACC_DOUBLE
        const int smax = (int)P[P_SHEAR];
        const int vis = projective(hinv, x0, y0, &u, &v);
#else
        const int smax = (int)P[2 * P_SHEAR];
        df_t du, dv;
        const int vis = df_projective(P + 2 * P_HINV, df_of(x0), df_of(y0), &du, &dv);
        u = du.x;
        v = dv.x;
#endif
        if (!vis || shear_possible(h, u, v, alpha_scale, ldexp((real_t)1, aniso), smax))
            flags |= FLAG_SHEAR;
    }

    step = ldexp((real_t)1, Cx);
    vstep = ldexp((real_t)1, Cy);
    scale4 = ldexp((real_t)1, Cx + Cy);
    band = Cy * stride + Cx;
    load_axis(lv + 16 * band, &ax);
    load_axis(lv + 16 * band + 6, &ay);
    off = lv[16 * band + 12];
    qvmin = fmin(fmin(q[1], q[3]), fmin(q[5], q[7]));
    qvmax = fmax(fmax(q[1], q[3]), fmax(q[5], q[7]));
#ifdef WT_ACC_DOUBLE
    /* Rows: every lattice row the quad reaches, and one more each side
     * (poly_row says those are empty, as the C path's rows in its slack). */
    kq0 = (long)ceil((qvmin - 0.5) / vstep) - 1;
    kq1 = (long)floor((qvmax - 0.5) / vstep) + 1;
#else
    const float widen = QUAD_WIDEN * (1 + M);
    /* N = (X - x0 W, Y - y0 W) and W, affine in (u, v): the offsets from
     * the pixel centre N / W come without the cancellation of X / W - x0.
     * Coefficients rx, ry, rw of u, v, 1 in double-float. */
    df_t rx[3], ry[3], rw[3];
    for (i = 0; i < 3; i++) {
        rw[i] = (df_t)(P[2 * (P_H + 6 + i)], P[2 * (P_H + 6 + i) + 1]);
        rx[i] = df_add((df_t)(P[2 * (P_H + i)], P[2 * (P_H + i) + 1]), df_neg(df_mulf(rw[i], x0)));
        ry[i] = df_add((df_t)(P[2 * (P_H + 3 + i)], P[2 * (P_H + 3 + i) + 1]),
                       df_neg(df_mulf(rw[i], y0)));
    }
    kq0 = (long)ceil((qvmin - widen - 0.5f) / vstep) - 1;
    kq1 = (long)floor((qvmax + widen - 0.5f) / vstep) + 1;
#endif
    for (k = kq0; k <= kq1 && !flags; k++) {
        const real_t v = vstep * (real_t)k + (real_t)0.5;
        real_t lo, hi;
        long c0, c1, col, ey, rowbase = 0, ex;
        long tm = 0;
#ifdef WT_ACC_DOUBLE
        if (!quad_row(q, v, &lo, &hi))
            continue;
        lo = lo - 1e-9 * (1 + fabs(lo));
        hi = hi + 1e-9 * (1 + fabs(hi));
        if (kind == K_GAUSSIAN)
            disc_row(h, x0, y0, R * R, v, &lo, &hi);
#else
        if (!quad_row_wide(q, v, widen, &lo, &hi))
            continue;
        lo -= widen;
        hi += widen;
#endif
        c0 = (long)ceil((lo - (real_t)0.5) / step);
        c1 = (long)floor((hi - (real_t)0.5) / step) + 1;
        if (c1 < c0)
            c1 = c0;
        samples += c1 - c0;
        ey = entry_of(&ay, k, clamp);
        if (ey >= 0)
            rowbase = off + ey * ax.n * WT_CHANNELS;
        /* The row's entries step one column at a time: periodic axes keep
         * (t m) mod period, bounded ones the offset from `first`. */
        if (ax.bounded) {
            ex = c0 - ax.first;
        } else {
            long m = c0 % ax.period;
            if (m < 0)
                m += ax.period;
            tm = (ax.t * m) % ax.period;
            ex = 0;
        }
        {
#ifdef WT_ACC_DOUBLE
            const real_t u0 = step * (real_t)c0 + 0.5;
            real_t X = h[0] * u0 + h[1] * v + h[2], Y = h[3] * u0 + h[4] * v + h[5];
            real_t Wc = h[6] * u0 + h[7] * v + h[8];
            const real_t dX = h[0] * step, dY = h[3] * step, dW = h[6] * step;
#else
            /* the v and constant parts, once per row */
            const df_t vv = df_of(v);
            const df_t gx = df_add(df_mul(rx[1], vv), rx[2]);
            const df_t gy = df_add(df_mul(ry[1], vv), ry[2]);
            const df_t gw = df_add(df_mul(rw[1], vv), rw[2]);
#endif
            for (col = c0; col < c1; col++) {
                real_t f = 0;
#ifdef WT_ACC_DOUBLE
                if (Wc > 0) {
                    /* as lib/methods/interp_filter.c's sample_base: one division */
                    const real_t iw = 1 / Wc, det = adet * (iw * iw * iw);
                    if (det >= far_det) {
                        const real_t dx = X * iw - x0, dy = Y * iw - y0;
                        if (kind == K_GAUSSIAN) {
                            const real_t r2 = dx * dx + dy * dy;
                            f = r2 < R * R ? det * exp(r2 * nden) : 0;
                        } else {
                            f = det * filter_eval(kind, R, sigma, dx, dy);
                        }
                    }
                }
                X += dX;
                Y += dY;
                Wc += dW;
#else
                const float u = step * (float)col + 0.5f;
                const df_t Wd = df_add(df_mulf(rw[0], u), gw);
                if (Wd.x > 0) {
                    const float Wc = Wd.x, det = adet / (Wc * Wc * Wc);
                    if (det >= far_det) {
                        const df_t Nx = df_add(df_mulf(rx[0], u), gx);
                        const df_t Ny = df_add(df_mulf(ry[0], u), gy);
                        const float dx = df_div(Nx, Wd).x, dy = df_div(Ny, Wd).x;
                        const float r2 = dx * dx + dy * dy;
                        if ((kind == K_BOX && (fabs(fabs(dx) - R) <= EDGE_EPS * R ||
                                               fabs(fabs(dy) - R) <= EDGE_EPS * R)) ||
                            ((kind == K_DISC || kind == K_GAUSSIAN) &&
                             fabs(r2 - R * R) <= 4 * EDGE_EPS * R * R))
                            flags |= FLAG_EDGE;
                        f = det * filter_eval(kind, R, sigma, dx, dy);
                    }
                }
#endif
                fpeak = fpeak > fabs(f) ? fpeak : fabs(f);
                if (f != 0) {
                    const real_t val = f * scale4;
                    long e;
                    if (ey < 0) {
                        e = -1;
                    } else if (ax.bounded) {
                        e = ex < 0 ? (clamp ? 0 : -1) : ex >= ax.n ? (clamp ? ax.n - 1 : -1) : ex;
                    } else {
                        e = tm >> ax.shift;
                    }
#ifdef WT_ACC_DOUBLE
                    weight += val;
                    for (c = 0; c < WT_CHANNELS; c++)
                        sum[c] += val * (e < 0 ? bd[c] : pyr[rowbase + e * WT_CHANNELS + c]);
#else
                    {
                        const float y = val - wcomp, z = weight + y;
                        wcomp = (z - weight) - y;
                        weight = z;
                    }
                    for (c = 0; c < WT_CHANNELS; c++) {
                        const float g = e < 0 ? bd[c] : pyr[rowbase + e * WT_CHANNELS + c];
                        const float y = val * g - comp[c], z = sum[c] + y;
                        comp[c] = (z - sum[c]) - y;
                        sum[c] = z;
                    }
#endif
                    coefs++;
                }
                if (ax.bounded) {
                    ex++;
                } else {
                    tm += ax.t;
                    if (tm >= ax.period)
                        tm -= ax.period;
                }
            }
        }
    }
#ifdef WT_ACC_DOUBLE
    if (!flags && weight == 0 && texel0) {
        /* No lattice point carries weight (magnification onto a sliver):
         * the C path takes the texel holding the centre's preimage
         * (wt_pixel_nearest_texel) with weight 1, and level 0 of the
         * texel model's pyramid is the texels under the wrap. */
        axis_t x0a, y0a;
        real_t u, v;
        long ex0, ey0;
        load_axis(lv, &x0a);
        load_axis(lv + 6, &y0a);
        if (projective(hinv, x0, y0, &u, &v) && fabs(u) < COORD_MAX && fabs(v) < COORD_MAX) {
            ey0 = entry_of(&y0a, (long)floor(v), clamp);
            ex0 = ey0 >= 0 ? entry_of(&x0a, (long)floor(u), clamp) : -1;
            for (c = 0; c < WT_CHANNELS; c++)
                sum[c] = ex0 < 0 ? bd[c] : pyr[lv[12] + (ey0 * x0a.n + ex0) * WT_CHANNELS + c];
            weight = 1;
            coefs = 0;
        }
    }
#endif
    if (!flags && weight == 0)
        flags |= FLAG_WEIGHT;
    {
        /* Where the C path (max_depth > 0) adds details, the host does the
         * pixel: its refinement starts when the footprint's levels differ
         * (Lx, Ly finer than Cx, Cy) or when the filter's jump at its edge,
         * fpeak * P_EDGE, would weigh more than detail_tol times the weight
         * one level down (lib/methods/interp_filter.c, child_factor at an edge). */
#ifdef WT_ACC_DOUBLE
        const real_t dtol = P[P_DTOL], edge = P[P_EDGE];
#else
        const real_t dtol = P[2 * P_DTOL], edge = P[2 * P_EDGE];
#endif
        const real_t thr = dtol * fabs(weight);
        if (!flags && (Cx > 0 || Cy > 0) && thr > 0 &&
            (Lx < Cx || Ly < Cy ||
             fpeak * edge * scale4 * ldexp((real_t)1, -((Cx > 0) + (Cy > 0))) > thr))
            flags |= FLAG_DETAILS;
    }
    out_info[4 * gid] = flags;
    out_info[4 * gid + 1] = Cx | Cy << 16;
    out_info[4 * gid + 2] = samples > 0x7fffffff ? 0x7fffffff : (int)samples;
    out_info[4 * gid + 3] = coefs > 0x7fffffff ? 0x7fffffff : (int)coefs;
    for (c = 0; c < 4; c++)
        out_sum[4 * gid + c] = sum[c];
    out_weight[gid] = weight;
}
