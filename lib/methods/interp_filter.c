/* The interp method's filter representation for one pixel (lib/methods/interp.h):
 * the level rule, the samples of F on the level-C lattice over the
 * footprint, and the adaptive details below it. */
#include "methods/interp.h"
#include "scene/texel.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- A hash of F's samples by texel-centre position (px, py): a lattice
 * point of any level is a texel centre, and F there does not depend on the
 * level. Open addressing; cleared per pixel by a generation stamp. */
typedef struct sample_slot {
    int64_t px, py;
    double f;
    uint32_t stamp;
    int detail_done;    /* the point's detail (at its own level) was computed */
} sample_slot;

/* One base row: lattice row `row` of level C holds columns c0 .. c1 - 1 at
 * base_val[off ..]. */
typedef struct base_row {
    int64_t c0, c1;
    size_t off;
} base_row;

/* A point whose children (the next finer level's new points around it) are
 * to be computed. */
typedef struct active_pt {
    int64_t kx, ky;
    double mag;         /* what its children would weigh */
    int fine[2];        /* the finest levels the rule asks at the point (its
                           own when only the details drive refinement) */
} active_pt;

/* A kept detail before it is sorted into rows. */
typedef struct kept_pt {
    int64_t kx, ky;
    double val;
} kept_pt;

struct wt_interp_work {
    wt_interp_rep rep;
    sample_slot *slots;
    size_t cap_slots, used_slots;
    uint32_t stamp;
    base_row *rows;
    size_t cap_rows;
    double *base_val;
    size_t cap_base;
    active_pt *act[2];
    size_t nact[2], cap_act[2];
    kept_pt *kept;
    size_t nkept, cap_kept;
};

/* Refinement stops when a pixel has computed this many details: far more
 * than any tolerance above 1e-9 asks on a filter of a few thousand texels;
 * what is left counts in the error estimate. */
#define MAX_DETAILS_PER_PIXEL 4000000

static int grow(void **p, size_t *cap, size_t need, size_t size)
{
    size_t n;
    void *q;
    if (need <= *cap)
        return 1;
    n = *cap ? *cap : 64;
    while (n < need)
        n *= 2;
    q = realloc(*p, n * size);
    if (!q)
        return 0;
    *p = q;
    *cap = n;
    return 1;
}

/* k 2^j for lattice indices of either sign (a left shift of a negative
 * value is undefined in C). */
static inline int64_t shl(int64_t k, int j)
{
    return k * ((int64_t)1 << j);
}

/* 2^n for the small integer exponents of lattice steps and cell areas
 * (|n| < 64), without libm's ldexp on the hot paths. */
static inline double pow2(int n)
{
    return n >= 0 ? (double)((uint64_t)1 << n) : 1.0 / (double)((uint64_t)1 << -n);
}

/* A lattice index within WT_MAX_TEXEL_COORD. Beyond (a translation by
 * 1e300; a sliver 1e126 texels long from a homography of entries 1e-304 to
 * 1e304, a fuzz input) no sample keeps a fraction of a texel: those rows
 * and columns are left empty, as where the footprint has no near part. */
static int lattice_index_ok(double k)
{
    return fabs(k) < WT_MAX_TEXEL_COORD;
}

/* A pixel's base lattice holds at most 2^24 rows and 2^26 samples (0.4 and
 * 0.5 GB; a radius of 1024 at magnification 2 covers some 0.8 million
 * texels): beyond, the warp is refused (WT_ERR_SIZE), as the direct
 * methods refuse more than 2^32 texels, rather than allocating gigabytes
 * for a sliver of near part 5e8 texels long (a fuzz input: a 1 x 12
 * texture under a homography of entries 1e-308 to 1e154). */
#define LATTICE_MAX_ROWS ((int64_t)1 << 24)
#define LATTICE_MAX_SAMPLES ((size_t)1 << 26)

/* min and max where neither argument is NaN (inline, unlike fmin and fmax,
 * which the compiler calls for their NaN rules). */
static inline double min_of(double a, double b)
{
    return b < a ? b : a;
}
static inline double max_of(double a, double b)
{
    return b > a ? b : a;
}

wt_interp_work *wt_interp_work_create(void)
{
    wt_interp_work *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    w->cap_slots = 1024;
    w->slots = calloc(w->cap_slots, sizeof *w->slots);
    if (!w->slots) {
        free(w);
        return NULL;
    }
    return w;
}

void wt_interp_work_free(wt_interp_work *w)
{
    if (!w)
        return;
    free(w->rep.seg);
    free(w->rep.col);
    free(w->rep.val);
    free(w->slots);
    free(w->rows);
    free(w->base_val);
    free(w->act[0]);
    free(w->act[1]);
    free(w->kept);
    free(w);
}

const wt_interp_rep *wt_interp_work_rep(const wt_interp_work *w)
{
    return &w->rep;
}

/* ---- The level rule. */

/* sigma_eff: the scale in output pixels over which the prefilter varies,
 * comparable to a gaussian's sigma: lanczos3 changes sign every R/3 (its
 * lobes need a third of that to stay above 60 dB at the default tol),
 * Mitchell's cubic pieces span R/2, the raised cosine falls over R, the
 * tent's kinks (at its centre lines, which no edge test sees) need R/4. The
 * discontinuous filters (box, disc, user) get R/2 and rely on the details
 * at their edges. The gaussian varies over sigma while sigma < R/2; wider,
 * it is nearly a disc of radius R (its jump at the cut, exp(-R^2 / 2
 * sigma^2), is above exp(-2) = 0.14 of its peak) and gets the disc's R/2:
 * with sigma as its scale a lattice step could span the whole support. */
double wt_interp_filter_scale(const wt_prefilter *f)
{
    switch (f->kind) {
    case WT_FILTER_GAUSSIAN: return f->sigma < f->radius / 2 ? f->sigma : f->radius / 2;
    case WT_FILTER_LANCZOS3: return f->radius / 9;
    case WT_FILTER_MITCHELL: return f->radius / 4;
    case WT_FILTER_RAISED_COSINE: return f->radius / 3;
    case WT_FILTER_TENT: return f->radius / 4;
    default: return f->radius / 2;
    }
}

/* The gaussian wider than R/2 is a disc to the level rule (its scale is
 * the radius): its edge, not its interpolation error, sets what it needs. */
int wt_interp_filter_smooth(const wt_prefilter *f)
{
    if (f->kind == WT_FILTER_GAUSSIAN)
        return f->sigma < f->radius / 2;
    return f->kind != WT_FILTER_BOX && f->kind != WT_FILTER_DISC && f->kind != WT_FILTER_USER;
}

int wt_interp_filter_signed(const wt_prefilter *f)
{
    return f->kind == WT_FILTER_LANCZOS3 || f->kind == WT_FILTER_MITCHELL ||
           f->kind == WT_FILTER_USER;
}

int wt_interp_homography_jacobian(const double h[9], double u, double v, double J[4])
{
    double w = h[6] * u + h[7] * v + h[8], iw, x, y;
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

int wt_interp_map_jacobian(const wt_mapping *m, double u, double v, double J[4])
{
    /* Central differences over a thousandth of a texel for callbacks. */
    const double e = 1e-3;
    double x1, y1, x2, y2, x3, y3, x4, y4;
    if (!m->forward)
        return wt_interp_homography_jacobian(m->h, u, v, J);
    if (!wt_map_forward(m, u + e, v, &x1, &y1) || !wt_map_forward(m, u - e, v, &x2, &y2) ||
        !wt_map_forward(m, u, v + e, &x3, &y3) || !wt_map_forward(m, u, v - e, &x4, &y4))
        return 0;
    J[0] = (x1 - x2) / (2 * e);
    J[2] = (y1 - y2) / (2 * e);
    J[1] = (x3 - x4) / (2 * e);
    J[3] = (y3 - y4) / (2 * e);
    return 1;
}

/* Largest singular value of D tau at (u, v) (output pixels per texel along
 * the footprint's short axis, inverted) and, in *nu and *nv, the norms of
 * its columns (output pixels per texel along u and along v); 0 when
 * unavailable. */
static double jacobian_norms(const wt_scene *sc, double u, double v, double *nu, double *nv)
{
    double J[4], a, b, c, d;
    if (!wt_interp_map_jacobian(&sc->map, u, v, J))
        return 0;
    a = J[0];
    b = J[1];
    c = J[2];
    d = J[3];
    {
        /* sigma_max^2 = (S + sqrt(S^2 - 4 det^2)) / 2, S = |J|_F^2; scaled
         * by the largest entry so that no square overflows. */
        double m = max_of(max_of(fabs(a), fabs(b)), max_of(fabs(c), fabs(d))), S, det, disc, im;
        if (!(m > 0) || !isfinite(m))
            return 0;
        im = 1 / m;   /* finite: m >= DBL_MIN, else the entries are 0 to 1e-308 */
        if (!isfinite(im))
            return 0;
        a *= im;
        b *= im;
        c *= im;
        d *= im;
        /* Column norms from the scaled entries (no overflow, cheaper than hypot). */
        *nu = m * sqrt(a * a + c * c);
        *nv = m * sqrt(b * b + d * d);
        S = a * a + b * b + c * c + d * d;
        det = a * d - b * c;
        disc = S * S - 4 * det * det;
        return m * sqrt(0.5 * (S + sqrt(disc > 0 ? disc : 0)));
    }
}

int wt_interp_subtexel(const wt_scene *sc, const wt_footprint *fp, double x0, double y0)
{
    static const double dx[5] = { 0, -1, 1, 1, -1 }, dy[5] = { 0, -1, -1, 1, 1 };
    const double r = 0.7 * sc->filter_half_side, scale = sc->params.interp_alpha *
                                                         wt_interp_filter_scale(&sc->filter);
    int i;
    /* The probe and the four points of levels_around. */
    for (i = 0; i < 5; i++) {
        double u = fp->probe_u, v = fp->probe_v, det, nu, nv, smax;
        if (i == 0 && !fp->has_probe)
            continue;
        if (i > 0 && (!wt_map_inverse(&sc->map, x0 + r * dx[i], y0 + r * dy[i], &u, &v) ||
                      !wt_map_jacobian(&sc->map, u, v, &det) || det < sc->far_det))
            continue;
        smax = jacobian_norms(sc, u, v, &nu, &nv);
        if (smax > 0 && scale < smax)
            return 1;
    }
    return 0;
}

/* The largest j <= max_level with 2^j <= r, up to a relative slack of
 * WT_INTERP_LEVEL_SLACK: a scene that sits on a power of two (a rotation
 * with a 4x minification: r = 2 exactly) gets the same level at every
 * pixel whatever the rounding of its Jacobian, on every machine, and not
 * a mix of two levels with a quarter of the cost between them. */
static int level_for(double r, int max_level)
{
    int j = 0;
    r *= 1 + WT_INTERP_LEVEL_SLACK;
    while (j < max_level && j < 62 && pow2(j + 1) <= r)
        j++;
    return j;
}

/* The per-axis rule keeps each axis' term, q^6 with q = step * rate /
 * (alpha sigma_eff), at most 1, but only their sum matters (at most 2: the
 * bound a rotation on a power of two reaches). Where one axis' term is
 * small, the other may take the next level: q doubles there, its term
 * grows 64 times, and the sum may still be within 2. That halves the
 * samples of a footprint whose steps sit just above half the rule's limit
 * on both axes (q in (1/2, 0.56]), the worst case of the power-of-two
 * levels. One axis at most (both would exceed 2); the finer-termed one when
 * both could; never past max_level or the anisotropy cap. Only for the
 * filters whose level rule is this interpolation error
 * (wt_interp_filter_smooth): box and disc rely on their edges' details. */
static void spend_budget(double qx, double qy, int max_level, int aniso, int *jx, int *jy)
{
    const double qx2 = qx * qx, qy2 = qy * qy;
    const double ex = qx2 * qx2 * qx2, ey = qy2 * qy2 * qy2, lim = 2 * (1 + WT_INTERP_LEVEL_SLACK);
    const int can_x = *jx < max_level && *jx + 1 <= *jy + aniso && 64 * ex + ey <= lim;
    const int can_y = *jy < max_level && *jy + 1 <= *jx + aniso && ex + 64 * ey <= lim;
    if (can_x && (!can_y || ex <= ey))
        (*jx)++;
    else if (can_y)
        (*jy)++;
}

void wt_interp_levels_at(const wt_scene *sc, double u, double v, int max_level, int *jx,
                         int *jy)
{
    double nu = 0, nv = 0, smax = jacobian_norms(sc, u, v, &nu, &nv);
    const double scale = sc->params.interp_alpha * wt_interp_filter_scale(&sc->filter);
    const int aniso = sc->params.aniso_levels;
    *jx = *jy = 0;
    if (!(smax > 0))
        return;
    if (aniso == 0) {
        /* One step for both axes: 2^j <= alpha sigma_eff s_min, s_min = 1 / sigma_max. */
        *jx = *jy = level_for(scale / smax, max_level);
        return;
    }
    /* A step per axis, 2^jx <= alpha sigma_eff / |D tau e_u| and likewise
     * for v (F varies along u at the rate |D tau e_u| / sigma_eff): the
     * tensor interpolation error is one term per axis, each (step * rate)^6,
     * so the sum is at most 2 alpha^6, which the isotropic rule also reaches
     * (a rotation by 45 degrees has both columns at sigma_max). The offset
     * |jx - jy| is capped by refining the coarser axis. */
    *jx = level_for(scale / max_of(nu, 1e-300), max_level);
    *jy = level_for(scale / max_of(nv, 1e-300), max_level);
    if (*jx > *jy + aniso)
        *jx = *jy + aniso;
    if (*jy > *jx + aniso)
        *jy = *jx + aniso;
    if (wt_interp_filter_smooth(&sc->filter))
        spend_budget(pow2(*jx) * max_of(nu, 1e-300) / scale, pow2(*jy) * max_of(nv, 1e-300) / scale,
                     max_level, aniso, jx, jy);
}


/* The levels the rule asks where F is large: at the probe (the centre's
 * preimage) and at the preimages of four screen points at 0.7 of the
 * support's half side on the diagonals (inside the support of the radial
 * filters too). The pixel samples at the coarsest, *hi, and refines
 * towards the finest, *lo, where the local rule asks it (a plane towards
 * the horizon: the near part of the footprint needs finer lattices than
 * the far part). */
static int levels_around(const wt_scene *sc, int has_probe, double pu, double pv, double x0,
                         double y0, int max_level, int lo[2], int hi[2])
{
    static const double dx[4] = { -1, 1, 1, -1 }, dy[4] = { -1, -1, 1, 1 };
    const double r = 0.7 * sc->filter_half_side;
    int i, k, any = has_probe, j[2];
    lo[0] = lo[1] = max_level;
    hi[0] = hi[1] = 0;
    if (has_probe) {
        wt_interp_levels_at(sc, pu, pv, max_level, &j[0], &j[1]);
        for (k = 0; k < 2; k++)
            lo[k] = hi[k] = j[k];
    }
    for (i = 0; i < 4; i++) {
        double u, v, det;
        if (!wt_map_inverse(&sc->map, x0 + r * dx[i], y0 + r * dy[i], &u, &v) ||
            !wt_map_jacobian(&sc->map, u, v, &det) || det < sc->far_det)
            continue;
        wt_interp_levels_at(sc, u, v, max_level, &j[0], &j[1]);
        for (k = 0; k < 2; k++) {
            lo[k] = j[k] < lo[k] ? j[k] : lo[k];
            hi[k] = j[k] > hi[k] ? j[k] : hi[k];
        }
        any = 1;
    }
    if (!any)
        lo[0] = lo[1] = hi[0] = hi[1] = 0;
    return any;
}

static int near_polygon(const wt_scene *sc, double x0, double y0, double *poly, int *whole);

/* The probe of pixel (x0, y0), where its level rule is read: the centre's
 * preimage when it is near, else (a homography) the vertex mean of the near
 * polygon q (n points, inside it: it is convex). 0 when there is none. The
 * warp's pre-pass and the build must agree on it: a pyramid band the
 * pre-pass did not ask for sends the pixel to finer levels. */
static int pixel_probe(const wt_scene *sc, double x0, double y0, const double *q, int n,
                       double *pu, double *pv)
{
    double u, v, det;
    int i;
    if (wt_map_inverse(&sc->map, x0, y0, &u, &v) && wt_map_jacobian(&sc->map, u, v, &det) &&
        det >= sc->far_det) {
        *pu = u;
        *pv = v;
        return 1;
    }
    if (n <= 0)
        return 0;
    *pu = *pv = 0;
    for (i = 0; i < n; i++) {
        *pu += q[2 * i] / n;
        *pv += q[2 * i + 1] / n;
    }
    return 1;
}

#define POLY_MAX 8
int wt_interp_probe(const wt_scene *sc, double x0, double y0, double *u, double *v)
{
    double q[2 * POLY_MAX];
    int whole, n = near_polygon(sc, x0, y0, q, &whole);
    return pixel_probe(sc, x0, y0, q, n, u, v);
}

/* The sampled level from the finest and coarsest the rule asks over the
 * footprint (hi becomes it): a footprint whose scale spans one level
 * samples at the finer one, since refining most of it would cost as much,
 * and more to predict. */
static void sampled_levels(const int lo[2], int hi[2])
{
    int t;
    for (t = 0; t < 2; t++)
        if (hi[t] - lo[t] == 1)
            hi[t] = lo[t];
}

int wt_interp_pixel_levels(const wt_scene *sc, double x0, double y0, int max_level,
                           int level[2], int build[4], int *has_probe, double *u, double *v)
{
    double q[2 * POLY_MAX];
    int lo[2], t, has, whole, n = near_polygon(sc, x0, y0, q, &whole);
    level[0] = level[1] = 0;
    build[0] = build[1] = build[2] = build[3] = 0;
    *has_probe = 0;
    *u = *v = 0;
    /* Nothing near (callbacks have n < 0): no build to plan, and no level
     * point of levels_around can be near either, since they lie in the
     * support square. */
    if (n == 0)
        return 0;
    *has_probe = pixel_probe(sc, x0, y0, q, n, u, v);
    has = levels_around(sc, *has_probe, *u, *v, x0, y0, max_level, lo, level);
    sampled_levels(lo, level);
    if (!has)
        level[0] = level[1] = 0;
    /* The build's levels: footprint_levels' at the same probe (that of
     * wt_interp_footprint, from the same near polygon), then sampled_levels. */
    for (t = 0; t < 2 && *has_probe; t++) {
        build[t] = lo[t];
        build[2 + t] = level[t];
    }
    return 1;
}

int wt_interp_levels_of_pixel(const wt_scene *sc, double x0, double y0, int max_level,
                              int level[2])
{
    double q[2 * POLY_MAX], u = 0, v = 0;
    int lo[2], whole, n = near_polygon(sc, x0, y0, q, &whole);
    int has = pixel_probe(sc, x0, y0, q, n, &u, &v);
    has = levels_around(sc, has, u, v, x0, y0, max_level, lo, level);
    sampled_levels(lo, level);
    return has;
}

static void footprint_levels(const wt_scene *sc, const wt_footprint *fp, double x0, double y0,
                             int max_level, int lo[2], int hi[2])
{
    if (fp->planned) {
        lo[0] = fp->levels[0];
        lo[1] = fp->levels[1];
        hi[0] = fp->levels[2];
        hi[1] = fp->levels[3];
        return;
    }
    if (!fp->has_probe) {
        lo[0] = lo[1] = hi[0] = hi[1] = 0;
        return;
    }
    levels_around(sc, 1, fp->probe_u, fp->probe_v, x0, y0, max_level, lo, hi);
}

/* The near part of h's support square for a homography: the square clipped
 * to the half-plane where the preimage has |det D tau| >= far_det, i.e.
 * W <= W_far = (|det H| / far_det)^(1/3); 1/W is affine on the screen
 * (the third row of H^-1), so the boundary is a line, and the part beyond
 * the horizon (1/W <= 0) is cut with it. Mapped to the texture, a convex
 * polygon of up to 5 vertices (u, v pairs in poly). Returns the vertex
 * count (0: nothing near), or -1 where it does not apply (callbacks);
 * *whole is 1 when nothing was cut. */
static int near_polygon(const wt_scene *sc, double x0, double y0, double *poly, int *whole)
{
    static const double cx[4] = { -1, 1, 1, -1 }, cy[4] = { -1, -1, 1, 1 };
    const double *h = sc->map.h, *hi = sc->map.hinv, s = sc->filter_half_side;
    double c, lim, px[4], py[4], g[4];
    int i, n = 0;
    *whole = 0;
    if (sc->map.forward)
        return -1;
    /* H^-1 H = c I, so H^-1 (x, y, 1) = c (u, v, 1) / W. */
    c = hi[6] * h[2] + hi[7] * h[5] + hi[8] * h[8];
    if (!(c != 0) || !isfinite(c))
        return -1;
    lim = sc->near_inv_w;
    for (i = 0; i < 4; i++) {
        px[i] = x0 + cx[i] * s;
        py[i] = y0 + cy[i] * s;
        g[i] = (hi[6] * px[i] + hi[7] * py[i] + hi[8]) / c - lim;
    }
    *whole = g[0] >= 0 && g[1] >= 0 && g[2] >= 0 && g[3] >= 0;
    for (i = 0; i < 4; i++) {
        const int k = (i + 1) % 4;
        double x[2], y[2];
        int m = 0, e;
        if (g[i] >= 0) {
            x[m] = px[i];
            y[m++] = py[i];
        }
        if ((g[i] >= 0) != (g[k] >= 0)) {
            double t = g[i] / (g[i] - g[k]);
            x[m] = px[i] + t * (px[k] - px[i]);
            y[m++] = py[i] + t * (py[k] - py[i]);
        }
        for (e = 0; e < m; e++) {
            double uw = hi[0] * x[e] + hi[1] * y[e] + hi[2];
            double vw = hi[3] * x[e] + hi[4] * y[e] + hi[5];
            double ww = hi[6] * x[e] + hi[7] * y[e] + hi[8];
            poly[2 * n] = uw / ww;
            poly[2 * n + 1] = vw / ww;
            n++;
        }
    }
    for (i = 0; i < 2 * n; i++)
        if (!isfinite(poly[i]))
            return -1;
    return n;
}

int wt_interp_footprint(const wt_scene *sc, double x0, double y0, wt_footprint *fp)
{
    double q[2 * POLY_MAX];
    int i, whole, n = near_polygon(sc, x0, y0, q, &whole);
    if (n < 0)
        return 0;
    memset(fp, 0, sizeof *fp);
    if (!whole)
        wt_footprint_far(sc, x0, y0, fp);
    if (n == 0)
        return 1;
    fp->has_near = 1;
    fp->u0 = fp->u1 = q[0];
    fp->v0 = fp->v1 = q[1];
    for (i = 1; i < n; i++) {
        fp->u0 = min_of(fp->u0, q[2 * i]);
        fp->u1 = max_of(fp->u1, q[2 * i]);
        fp->v0 = min_of(fp->v0, q[2 * i + 1]);
        fp->v1 = max_of(fp->v1, q[2 * i + 1]);
    }
    /* The same padding as wt_footprint_of: rows are cut to the polygon anyway. */
    fp->u0 -= WT_FP_PAD_TEXELS + WT_FP_PAD_FRAC * (fp->u1 - fp->u0);
    fp->u1 += WT_FP_PAD_TEXELS + WT_FP_PAD_FRAC * (fp->u1 - fp->u0);
    fp->v0 -= WT_FP_PAD_TEXELS + WT_FP_PAD_FRAC * (fp->v1 - fp->v0);
    fp->v1 += WT_FP_PAD_TEXELS + WT_FP_PAD_FRAC * (fp->v1 - fp->v0);
    fp->has_probe = pixel_probe(sc, x0, y0, q, n, &fp->probe_u, &fp->probe_v);
    fp->poly_n = n;   /* for sample_base */
    memcpy(fp->poly, q, 2 * (size_t)n * sizeof *q);
    return 1;
}

wt_status wt_interp_pixel_footprint(const wt_scene *sc, uint32_t plan, double x0, double y0,
                                    wt_footprint *fp)
{
    if (!wt_interp_footprint(sc, x0, y0, fp))
        return wt_footprint_of(sc, x0, y0, fp);
    if (plan)
        wt_interp_plan_apply(plan, fp);
    return WT_OK;
}

/* ---- Samples of F. */

static double f_at(const wt_scene *sc, double x0, double y0, int64_t px, int64_t py)
{
    return wt_warped_filter_near(sc, x0, y0, (double)px + 0.5, (double)py + 0.5);
}

static uint64_t mix(int64_t px, int64_t py)
{
    uint64_t h = (uint64_t)px * 0x9E3779B97F4A7C15ull ^ ((uint64_t)py + 0x632BE59BD9B4E019ull) *
                 0xC2B2AE3D27D4EB4Full;
    return h ^ (h >> 29);
}

static int hash_grow(wt_interp_work *w)
{
    size_t n = w->cap_slots * 2, i;
    sample_slot *s = calloc(n, sizeof *s);
    if (!s)
        return 0;
    for (i = 0; i < w->cap_slots; i++) {
        const sample_slot *o = &w->slots[i];
        size_t k;
        if (o->stamp != w->stamp)
            continue;
        k = (size_t)mix(o->px, o->py) & (n - 1);
        while (s[k].stamp == w->stamp)
            k = (k + 1) & (n - 1);
        s[k] = *o;
    }
    free(w->slots);
    w->slots = s;
    w->cap_slots = n;
    return 1;
}

/* The slot of (px, py), created (F unknown: NaN) when absent; NULL on out
 * of memory. */
static sample_slot *slot_of(wt_interp_work *w, int64_t px, int64_t py)
{
    size_t k;
    if (2 * (w->used_slots + 1) > w->cap_slots && !hash_grow(w))
        return NULL;
    k = (size_t)mix(px, py) & (w->cap_slots - 1);
    while (w->slots[k].stamp == w->stamp) {
        if (w->slots[k].px == px && w->slots[k].py == py)
            return &w->slots[k];
        k = (k + 1) & (w->cap_slots - 1);
    }
    w->slots[k].stamp = w->stamp;
    w->slots[k].px = px;
    w->slots[k].py = py;
    w->slots[k].f = NAN;
    w->slots[k].detail_done = 0;
    w->used_slots++;
    return &w->slots[k];
}

typedef struct pixel_ctx {
    const wt_scene *sc;
    wt_interp_work *w;
    double x0, y0;
    int C[2];              /* the sampled level along u and along v */
    int64_t row0, nrows;   /* base rows row0 .. row0 + nrows - 1 */
} pixel_ctx;

/* F at lattice point (kx, ky) of the base level C (0 outside its rows). */
static inline double base_at(const pixel_ctx *pc, int64_t kx, int64_t ky)
{
    const base_row *r;
    if (ky < pc->row0 || ky >= pc->row0 + pc->nrows)
        return 0;
    r = &pc->w->rows[ky - pc->row0];
    if (kx < r->c0 || kx >= r->c1)
        return 0;
    return pc->w->base_val[r->off + (size_t)(kx - r->c0)];
}

/* F at position (px, py): from the base grid where it is a level-C lattice
 * point, else the cache or a new evaluation. NaN on out of memory. */
static inline double f_cached(pixel_ctx *pc, int64_t px, int64_t py)
{
    const int64_t mx = ((int64_t)1 << pc->C[0]) - 1, my = ((int64_t)1 << pc->C[1]) - 1;
    sample_slot *s;
    if ((px & mx) == 0 && (py & my) == 0)
        return base_at(pc, px >> pc->C[0], py >> pc->C[1]);
    s = slot_of(pc->w, px, py);
    if (!s)
        return NAN;
    if (isnan(s->f)) {
        s->f = f_at(pc->sc, pc->x0, pc->y0, px, py);
        pc->w->rep.samples++;
    }
    return s->f;
}

/* DD-6 prediction weights at offsets -5, -3, -1, 1, 3, 5 (half-steps). */
static const double PW[6] = { 3.0 / 256, -25.0 / 256, 150.0 / 256, 150.0 / 256, -25.0 / 256,
                              3.0 / 256 };

/* The detail at lattice point (kx, ky) of level (jx, jy), new against the
 * coarser lattice along x (ox: kx odd, the x level was refined) and/or
 * along y (oy): F minus the coarser lattice's interpolant there, the DD-6
 * prediction along the new axes (the tensor product when both). Positions
 * are (2^jx (kx + offset), 2^jy (ky + offset)).
 * *edge is set when the point and its stencil mix zero and non-zero
 * samples: an edge of F's support (a jump) is in reach, where details do
 * not decay from level to level. */
/* F at base column kx of a base row (0 outside it or without a row). */
static inline double row_at(const pixel_ctx *pc, const base_row *r, int64_t kx)
{
    return r && kx >= r->c0 && kx < r->c1 ? pc->w->base_val[r->off + (size_t)(kx - r->c0)] : 0;
}

static inline const base_row *row_of(const pixel_ctx *pc, int64_t ky)
{
    return ky >= pc->row0 && ky < pc->row0 + pc->nrows ? &pc->w->rows[ky - pc->row0] : NULL;
}

/* detail_at where the coarser lattice is the base level C itself (the
 * seeds, j = C, and the first refinement step, j = C - 1 on both axes):
 * the stencil reads base rows directly. s = 0 (j = C) or 1 (j = C - 1):
 * base index of offset o is (k + o) >> s. */
static double detail_base(const pixel_ctx *pc, int s, int64_t kx, int64_t ky, int ox, int oy,
                          double f, int *edge)
{
    double pred = 0;
    int a, b, zero = f == 0, nonzero = f != 0;
    if (ox && oy) {
        for (b = 0; b < 6; b++) {
            const base_row *r = row_of(pc, (ky + 2 * b - 5) >> s);
            double acc = 0;
            for (a = 0; a < 6; a++) {
                double g = row_at(pc, r, (kx + 2 * a - 5) >> s);
                zero |= g == 0;
                nonzero |= g != 0;
                acc += PW[a] * g;
            }
            pred += PW[b] * acc;
        }
    } else if (ox) {
        const base_row *r = row_of(pc, ky >> s);
        for (a = 0; a < 6; a++) {
            double g = row_at(pc, r, (kx + 2 * a - 5) >> s);
            zero |= g == 0;
            nonzero |= g != 0;
            pred += PW[a] * g;
        }
    } else {
        for (b = 0; b < 6; b++) {
            double g = row_at(pc, row_of(pc, (ky + 2 * b - 5) >> s), kx >> s);
            zero |= g == 0;
            nonzero |= g != 0;
            pred += PW[b] * g;
        }
    }
    *edge = zero && nonzero;
    return f - pred;
}

static double detail_at(pixel_ctx *pc, int jx, int jy, int64_t kx, int64_t ky, int ox, int oy,
                        double f, int *edge)
{
    double pred = 0;
    int a, b, zero = f == 0, nonzero = f != 0;
    /* The coarser lattice is the base one: read its rows directly. */
    if (jx == pc->C[0] && jy == pc->C[1])
        return detail_base(pc, 0, kx, ky, ox, oy, f, edge);
    if (jx == pc->C[0] - 1 && jy == pc->C[1] - 1)
        return detail_base(pc, 1, kx, ky, ox, oy, f, edge);
    if (ox && oy) {
        for (b = 0; b < 6; b++) {
            double r = 0;
            int64_t py = shl(ky + 2 * b - 5, jy);
            for (a = 0; a < 6; a++) {
                double g = f_cached(pc, shl(kx + 2 * a - 5, jx), py);
                zero |= g == 0;
                nonzero |= g != 0;
                r += PW[a] * g;
            }
            pred += PW[b] * r;
        }
    } else if (ox) {
        for (a = 0; a < 6; a++) {
            double g = f_cached(pc, shl(kx + 2 * a - 5, jx), shl(ky, jy));
            zero |= g == 0;
            nonzero |= g != 0;
            pred += PW[a] * g;
        }
    } else {
        for (b = 0; b < 6; b++) {
            double g = f_cached(pc, shl(kx, jx), shl(ky + 2 * b - 5, jy));
            zero |= g == 0;
            nonzero |= g != 0;
            pred += PW[b] * g;
        }
    }
    *edge = zero && nonzero;
    return f - pred;
}

/* What a point's children would weigh, relative to the point's own
 * |d| 2^(jx + jy), when `axes` axes are refined: away from an edge of the
 * support F is smooth and its details fall by 2^6 per level (DD-6
 * reproduces quintics); at an edge they keep |d|. Either way the finer
 * cell is 2^axes times smaller. */
static double child_factor(int edge, int axes)
{
    return (edge ? 1.0 : 1.0 / 64) * pow2(-axes);
}

/* ---- The base rows: which lattice points of level C to sample. */

/* The u-interval of row v inside the convex polygon q (n points). */
static int poly_row(const double *q, int n, double v, double *lo, double *hi)
{
    int i, any = 0;
    *lo = INFINITY;
    *hi = -INFINITY;
    for (i = 0; i < n; i++) {
        const int k = (i + 1) % n;
        double au = q[2 * i], av = q[2 * i + 1], bu = q[2 * k], bv = q[2 * k + 1];
        if ((v < av && v < bv) || (v > av && v > bv))
            continue;
        if (av == bv) {
            *lo = min_of(*lo, min_of(au, bu));
            *hi = max_of(*hi, max_of(au, bu));
        } else {
            double u = au + (bu - au) * (v - av) / (bv - av);
            *lo = min_of(*lo, u);
            *hi = max_of(*hi, u);
        }
        any = 1;
    }
    return any;
}

/* The part of row v of the texture inside the preimage of the disc of
 * radius^2 R2 around (x0, y0) (a radial filter's support), intersected into
 * [*lo, *hi]. With (X, Y, W) = h (u, v, 1), the disc is (X - x0 W)^2 +
 * (Y - y0 W)^2 < R2 W^2, a quadratic a u^2 + b u + c < 0 along the row: an
 * ellipse's chord when a > 0. The chord is widened by a margin far above
 * its rounding, so that every point the sampling loop finds inside the disc
 * stays in: the cut only skips samples that are 0 (bit for bit the same
 * representation, fewer evaluations). Left alone where a is small against
 * its terms (the preimage near the horizon, unbounded or ill-conditioned). */
static void disc_row(const double *h, double x0, double y0, double R2, double v, double *lo,
                     double *hi)
{
    const double p1 = h[0] - x0 * h[6], q1 = (h[1] - x0 * h[7]) * v + h[2] - x0 * h[8];
    const double p2 = h[3] - y0 * h[6], q2 = (h[4] - y0 * h[7]) * v + h[5] - y0 * h[8];
    const double p3 = h[6], q3 = h[7] * v + h[8];
    const double pp = p1 * p1 + p2 * p2, a = pp - R2 * p3 * p3;
    const double b = 2 * (p1 * q1 + p2 * q2 - R2 * p3 * q3);
    const double c = q1 * q1 + q2 * q2 - R2 * q3 * q3;
    double d, sq, r1, r2, m;
    if (!(a > 1e-3 * pp) || !isfinite(a) || !isfinite(b) || !isfinite(c))
        return;
    d = b * b - 4 * a * c;
    if (!(d > 0)) {
        /* no chord: the row misses the disc (up to rounding, kept if close) */
        if (d < -1e-9 * b * b) {
            *hi = *lo - 1;
            return;
        }
        d = 0;
    }
    sq = sqrt(d);
    /* the two roots without cancellation */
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
    *lo = max_of(*lo, r1 - m);
    *hi = min_of(*hi, r2 + m);
}

/* Samples F on the level-C lattice inside the footprint: rows of the box,
 * each cut to the near polygon when there is one. The homography
 * is applied incrementally along a row. */
static wt_status sample_base(pixel_ctx *pc, const wt_footprint *fp)
{
    const wt_scene *sc = pc->sc;
    wt_interp_work *w = pc->w;
    const double step = pow2(pc->C[0]), vstep = pow2(pc->C[1]);
    const int gauss = sc->filter.kind == WT_FILTER_GAUSSIAN;
    const double R2 = sc->filter.radius * sc->filter.radius,
                 nden = -1 / (2 * sc->filter.sigma * sc->filter.sigma);
    double q[2 * POLY_MAX], bu0 = fp->u0, bu1 = fp->u1, bv0 = fp->v0, bv1 = fp->v1;
    int whole, nq, i;
    int64_t r, k0, k1;
    size_t total = 0;
    if (fp->poly_n > 0) {   /* wt_interp_footprint's */
        nq = fp->poly_n;
        memcpy(q, fp->poly, 2 * (size_t)nq * sizeof *q);
    } else {
        nq = near_polygon(sc, pc->x0, pc->y0, q, &whole);
    }
    if (nq > 0) {
        /* Rows only where the near polygon is. */
        double pv0 = q[1], pv1 = q[1];
        for (i = 1; i < nq; i++) {
            pv0 = min_of(pv0, q[2 * i + 1]);
            pv1 = max_of(pv1, q[2 * i + 1]);
        }
        bv0 = max_of(bv0, pv0 - 1e-9 * (1 + fabs(pv0)));
        bv1 = min_of(bv1, pv1 + 1e-9 * (1 + fabs(pv1)));
    }
    /* Lattice point k of level C is at texel centre 2^C k, u = 2^C k + 1/2
     * (per axis). */
    if (nq == 0 || !lattice_index_ok((bv0 - 0.5) / vstep) ||
        !lattice_index_ok((bv1 - 0.5) / vstep)) {
        pc->row0 = 0;
        pc->nrows = 0;
        return WT_OK;
    }
    k0 = (int64_t)ceil((bv0 - 0.5) / vstep);
    k1 = (int64_t)floor((bv1 - 0.5) / vstep);
    if (k1 < k0) {
        pc->row0 = 0;
        pc->nrows = 0;
        return WT_OK;
    }
    if (k1 - k0 >= LATTICE_MAX_ROWS)
        return WT_ERR_SIZE;
    pc->row0 = k0;
    pc->nrows = k1 - k0 + 1;
    if (!grow((void **)&w->rows, &w->cap_rows, (size_t)pc->nrows, sizeof *w->rows))
        return WT_ERR_OUT_OF_MEMORY;
    for (r = 0; r < pc->nrows; r++) {
        double v = vstep * (double)(k0 + r) + 0.5, lo = bu0, hi = bu1;
        base_row *row = &w->rows[r];
        int64_t c, c0, c1;
        if (nq > 0) {
            double qlo, qhi;
            if (!poly_row(q, nq, v, &qlo, &qhi)) {
                row->c0 = row->c1 = 0;
                row->off = total;
                continue;
            }
            lo = max_of(lo, qlo - 1e-9 * (1 + fabs(qlo)));
            hi = min_of(hi, qhi + 1e-9 * (1 + fabs(qhi)));
        }
        if (gauss && !sc->map.forward)
            disc_row(sc->map.h, pc->x0, pc->y0, R2, v, &lo, &hi);
        if (!lattice_index_ok((lo - 0.5) / step) || !lattice_index_ok((hi - 0.5) / step)) {
            row->c0 = row->c1 = 0;
            row->off = total;
            continue;
        }
        c0 = (int64_t)ceil((lo - 0.5) / step);
        c1 = (int64_t)floor((hi - 0.5) / step) + 1;
        if (c1 < c0)
            c1 = c0;
        if ((size_t)(c1 - c0) > LATTICE_MAX_SAMPLES - total)
            return WT_ERR_SIZE;
        row->c0 = c0;
        row->c1 = c1;
        row->off = total;
        if (!grow((void **)&w->base_val, &w->cap_base, total + (size_t)(c1 - c0),
                  sizeof *w->base_val))
            return WT_ERR_OUT_OF_MEMORY;
        if (!sc->map.forward) {
            const double *h = sc->map.h, adet = fabs(sc->map.det);
            double u = step * (double)c0 + 0.5;
            double X = h[0] * u + h[1] * v + h[2], Y = h[3] * u + h[4] * v + h[5];
            double Wc = h[6] * u + h[7] * v + h[8];
            const double dX = h[0] * step, dY = h[3] * step, dW = h[6] * step;
            /* (no row: base_val may still be NULL, and NULL + 0 is undefined) */
            double *out = c1 > c0 ? w->base_val + total : NULL;
            for (c = c0; c < c1; c++) {
                double f = 0;
                if (Wc > 0) {
                    /* one division a sample; the gaussian (the default) inline */
                    const double iw = 1 / Wc, det = adet * (iw * iw * iw);
                    if (det >= sc->far_det) {
                        const double dx = X * iw - pc->x0, dy = Y * iw - pc->y0;
                        const double r2 = dx * dx + dy * dy;
                        if (!gauss)
                            f = det * wt_prefilter_eval(&sc->filter, dx, dy);
                        else if (r2 < R2)
                            f = det * exp(r2 * nden);
                    }
                }
                out[c - c0] = f;
                X += dX;
                Y += dY;
                Wc += dW;
            }
        } else {
            for (c = c0; c < c1; c++)
                w->base_val[total + (size_t)(c - c0)] =
                    f_at(sc, pc->x0, pc->y0, shl(c, pc->C[0]), shl(k0 + r, pc->C[1]));
        }
        total += (size_t)(c1 - c0);
    }
    w->rep.samples += total;
    return WT_OK;
}

/* ---- The representation. */

/* Room for `segs` more rows and `ents` more entries (entry indices are
 * int32_t). col and val share cap_ent: both grow to the same capacity. */
static wt_status rep_reserve(wt_interp_rep *rep, size_t segs, size_t ents)
{
    size_t cap;
    if (rep->nent + ents > INT32_MAX)
        return WT_ERR_SIZE;
    if (!grow((void **)&rep->seg, &rep->cap_seg, rep->nseg + segs, sizeof *rep->seg))
        return WT_ERR_OUT_OF_MEMORY;
    if (rep->nent + ents <= rep->cap_ent)
        return WT_OK;
    cap = rep->cap_ent;
    if (!grow((void **)&rep->col, &cap, rep->nent + ents, sizeof *rep->col))
        return WT_ERR_OUT_OF_MEMORY;
    cap = rep->cap_ent;
    if (!grow((void **)&rep->val, &cap, rep->nent + ents, sizeof *rep->val))
        return WT_ERR_OUT_OF_MEMORY;
    rep->cap_ent = cap;
    return WT_OK;
}

static wt_status rep_add(wt_interp_rep *rep, const int level[2], int64_t row, int64_t col,
                         double val)
{
    wt_status st = rep_reserve(rep, 1, 1);
    if (st != WT_OK)
        return st;
    if (rep->nseg == 0 || rep->seg[rep->nseg - 1].level != level[0] ||
        rep->seg[rep->nseg - 1].level_y != level[1] || rep->seg[rep->nseg - 1].row != row) {
        wt_interp_seg *s = &rep->seg[rep->nseg++];
        s->level = level[0];
        s->level_y = level[1];
        s->row = row;
        s->first = s->end = (int32_t)rep->nent;
    }
    rep->col[rep->nent] = col;
    rep->val[rep->nent] = val;
    rep->nent++;
    rep->seg[rep->nseg - 1].end = (int32_t)rep->nent;
    rep->weight += val;
    return WT_OK;
}

/* The samples of level C are its coefficients: the non-zero ones, a row
 * each (what rep_add would do sample by sample, in one pass); *fsum is the
 * sum of all samples. */
static wt_status rep_add_base(pixel_ctx *pc, size_t total, double *fsum)
{
    wt_interp_rep *rep = &pc->w->rep;
    const double scale = pow2(pc->C[0] + pc->C[1]);
    const double *bv = pc->w->base_val;
    double sum = 0, weight = rep->weight;
    size_t n;
    int64_t r;
    wt_status st = rep_reserve(rep, (size_t)pc->nrows, total);
    if (st != WT_OK)
        return st;
    n = rep->nent;
    for (r = 0; r < pc->nrows; r++) {
        const base_row *row = &pc->w->rows[r];
        const size_t first = n;
        int64_t c;
        for (c = row->c0; c < row->c1; c++) {
            const double f = bv[row->off + (size_t)(c - row->c0)];
            sum += f;
            if (f != 0) {
                rep->col[n] = c;
                rep->val[n] = f * scale;
                weight += rep->val[n];
                n++;
            }
        }
        if (n > first) {
            wt_interp_seg *sg = &rep->seg[rep->nseg++];
            sg->level = pc->C[0];
            sg->level_y = pc->C[1];
            sg->row = pc->row0 + r;
            sg->first = (int32_t)first;
            sg->end = (int32_t)n;
        }
    }
    rep->nent = n;
    rep->weight = weight;
    *fsum = sum;
    return WT_OK;
}

static int cmp_kept(const void *a, const void *b)
{
    const kept_pt *p = a, *q = b;
    if (p->ky != q->ky)
        return p->ky < q->ky ? -1 : 1;
    return (p->kx > q->kx) - (p->kx < q->kx);
}

static wt_status push_active(wt_interp_work *w, int slot, int64_t kx, int64_t ky, double mag,
                             int fine_x, int fine_y)
{
    if (!grow((void **)&w->act[slot], &w->cap_act[slot], w->nact[slot] + 1, sizeof(active_pt)))
        return WT_ERR_OUT_OF_MEMORY;
    w->act[slot][w->nact[slot]].kx = kx;
    w->act[slot][w->nact[slot]].ky = ky;
    w->act[slot][w->nact[slot]].mag = mag;
    w->act[slot][w->nact[slot]].fine[0] = fine_x;
    w->act[slot][w->nact[slot]].fine[1] = fine_y;
    w->nact[slot]++;
    return WT_OK;
}

/* The jump of the prefilter at the edge of its support, relative to its
 * peak: 1 for box and disc, exp(-R^2 / 2 sigma^2) for the truncated
 * gaussian, h just inside R over h(0) for a user function, 0 for the
 * filters that reach 0 continuously. */
double wt_interp_edge_ratio(const wt_prefilter *f)
{
    double peak;
    switch (f->kind) {
    case WT_FILTER_BOX:
    case WT_FILTER_DISC:
        return 1;
    case WT_FILTER_GAUSSIAN:
        return exp(-f->radius * f->radius / (2 * f->sigma * f->sigma));
    case WT_FILTER_USER:
        peak = fabs(wt_prefilter_eval(f, 0, 0));
        return peak > 0 ? fmin(1.0, fabs(wt_prefilter_eval(f, 0.999 * f->radius, 0)) / peak)
                        : 1;
    default:
        return 0;
    }
}

/* The refinement's seeds: the level-C points along the edges of F's
 * support whose detail against level C + 1 says their children matter.
 * The prediction reaches 5 lattice steps, so a point up to 5 steps past the
 * last non-zero sample (the interpolant's ringing beyond an edge) can carry
 * a detail: each row scans the band within 5 steps of the ends of the rows
 * around it, the interior (every stencil inside the support) is skipped. */
static wt_status seed_edges(pixel_ctx *pc, double thr)
{
    wt_interp_work *w = pc->w;
    const double scale = pow2(pc->C[0] + pc->C[1]);
    int64_t r, c, rr;
    wt_status st;
    for (r = -5; r < pc->nrows + 5; r++) {
        const int64_t ky = pc->row0 + r;
        int64_t lo = INT64_MAX, hi = INT64_MIN, in_lo = INT64_MIN, in_hi = INT64_MAX;
        int all_rows = 1;
        for (rr = r - 5; rr <= r + 5; rr++) {
            const base_row *row;
            if (rr < 0 || rr >= pc->nrows || w->rows[rr].c1 <= w->rows[rr].c0) {
                all_rows = 0;
                continue;
            }
            row = &w->rows[rr];
            lo = row->c0 < lo ? row->c0 : lo;
            hi = row->c1 > hi ? row->c1 : hi;
            in_lo = row->c0 > in_lo ? row->c0 : in_lo;
            in_hi = row->c1 < in_hi ? row->c1 : in_hi;
        }
        if (lo > hi)
            continue;
        /* Columns [in_lo + 6, in_hi - 6) have every stencil inside every row. */
        if (!all_rows) {
            in_lo = INT64_MAX;
            in_hi = INT64_MIN;
        } else {
            in_lo += 6;
            in_hi -= 6;
        }
        for (c = lo - 5; c < hi + 5; c++) {
            double f, d, mag;
            int edge;
            if (c == in_lo && in_lo < in_hi)
                c = in_hi;
            if (((c | ky) & 1) == 0)
                continue;
            f = base_at(pc, c, ky);
            /* Level C + 1 samples are every other base point: positions
             * 2^C (k + offset) with j = C. */
            d = detail_at(pc, pc->C[0], pc->C[1], c, ky, (int)(c & 1), (int)(ky & 1), f, &edge);
            if (isnan(d))
                return WT_ERR_OUT_OF_MEMORY;
            mag = fabs(d) * scale * child_factor(edge, (pc->C[0] > 0) + (pc->C[1] > 0));
            if (mag > thr && (st = push_active(w, 0, c, ky, mag, pc->C[0], pc->C[1])) != WT_OK)
                return st;
        }
    }
    return WT_OK;
}

wt_status wt_interp_build(const wt_scene *sc, wt_interp_work *w, const wt_footprint *fp,
                          double x0, double y0, int max_level)
{

    wt_interp_rep *rep = &w->rep;
    pixel_ctx pc;
    double thr, base_weight = 0;
    int64_t r, c;
    int t, cur, C[2], C_lo[2], lv[2];
    size_t details = 0, i;
    wt_status st;

    rep->nseg = rep->nent = 0;
    rep->incomplete = 0;
    rep->weight = rep->dropped = 0;
    rep->samples = 0;
    if (++w->stamp == 0) {
        memset(w->slots, 0, w->cap_slots * sizeof *w->slots);
        w->stamp = 1;
    }
    w->used_slots = 0;
    w->nact[0] = w->nact[1] = 0;
    w->nkept = 0;

    footprint_levels(sc, fp, x0, y0, max_level, C_lo, C);
    sampled_levels(C_lo, C);
    /* Levels the pyramid lacks (the warp built those its pixels' centres
     * ask for) give way to finer ones, which it has. */
    while (!sc->band[C[0]][C[1]]) {   /* (0, 0) always is, but in a sheared scene */
        const int x = C[0] >= C[1], y = C[1] >= C[0];
        if (sc->base) {
            rep->incomplete = 1;
            return WT_OK;
        }
        C[0] -= x;
        C[1] -= y;
    }
    rep->level = C[0] < C[1] ? C[0] : C[1];
    rep->level_x = C[0];
    rep->level_y = C[1];
    pc.sc = sc;
    pc.w = w;
    pc.x0 = x0;
    pc.y0 = y0;
    pc.C[0] = C[0];
    pc.C[1] = C[1];
    if ((st = sample_base(&pc, fp)) != WT_OK ||
        (st = rep_add_base(&pc, rep->samples, &base_weight)) != WT_OK)
        return st;
    base_weight *= pow2(C[0] + C[1]);
    /* Thresholds are relative to the pixel's whole weight (near, far and
     * sky: a sliver of near part next to the horizon rule's cut matters in
     * proportion); |d| 2^(jx + jy) is a detail's weight, so the kept/dropped
     * rule is invariant to the mapping's scale. */
    thr = sc->params.detail_tol * (fabs(base_weight) + fp->far_weight + fp->sky_weight);

    if ((C[0] == 0 && C[1] == 0) || !(thr > 0) || sc->params.max_depth == 0)
        return WT_OK;

    /* Level C resolves F where it is smooth (footprint_levels); what it
     * misses is at the edges of F's support, where F jumps: by the
     * prefilter's own value at its radius (box and disc: all of it; a
     * truncated gaussian: a little; the continuous filters: nothing), or, on
     * a pixel that the horizon rule cuts, by up to the largest sample next to
     * the cut. When even that jump's details would not matter one level
     * down, nothing is refined. */
    {
        double jump = 0, fmax_f = 0;
        const int cut = fp->far_weight != 0 || fp->sky_weight != 0;
        for (r = 0; r < pc.nrows; r++) {
            const base_row *row = &w->rows[r];
            int64_t ky = pc.row0 + r;
            for (c = row->c0; c < row->c1; c++) {
                double f = fabs(w->base_val[row->off + (size_t)(c - row->c0)]);
                fmax_f = f > fmax_f ? f : fmax_f;
                if (cut && f > jump &&
                    (base_at(&pc, c - 1, ky) == 0 || base_at(&pc, c + 1, ky) == 0 ||
                     base_at(&pc, c, ky - 1) == 0 || base_at(&pc, c, ky + 1) == 0))
                    jump = f;
            }
        }
        jump = fmax(jump, fmax_f * wt_interp_edge_ratio(&sc->filter));
        if (jump * pow2(C[0] + C[1]) * child_factor(1, (C[0] > 0) + (C[1] > 0)) > thr &&
            (st = seed_edges(&pc, thr)) != WT_OK)
            return st;
    }
    /* Where the footprint's scale varies, the points whose local rule asks
     * for a finer level than C seed the refinement too. */
    if (C_lo[0] < C[0] || C_lo[1] < C[1]) {
        for (r = 0; r < pc.nrows; r++) {
            const base_row *row = &w->rows[r];
            for (c = row->c0; c < row->c1; c++) {
                int L[2];
                if (w->base_val[row->off + (size_t)(c - row->c0)] == 0)
                    continue;
                wt_interp_levels_at(sc, (double)c * pow2(C[0]) + 0.5,
                                    (double)(pc.row0 + r) * pow2(C[1]) + 0.5, max_level, &L[0],
                                    &L[1]);
                if ((L[0] < C[0] || L[1] < C[1]) &&
                    (st = push_active(w, 0, c, pc.row0 + r, 0, L[0], L[1])) != WT_OK)
                    return st;
            }
        }
    }

    /* Step by step towards level (0, 0), both axes at once while both can
     * go finer: the new points around each active point, their details,
     * kept above the threshold, active if they still matter one step down. */
    cur = 0;
    lv[0] = C[0];
    lv[1] = C[1];
    for (t = 1; t <= sc->params.max_depth && (lv[0] > 0 || lv[1] > 0) && w->nact[cur] > 0;
         t++) {
        const int nxt = 1 - cur, rx = lv[0] > 0, ry = lv[1] > 0;
        int last;
        double scale;
        size_t a;
        lv[0] -= rx;
        lv[1] -= ry;
        if (!sc->band[lv[0]][lv[1]]) {
            /* Not built: the pixel stops one step short; a sheared scene
             * builds only its coarse levels, the texture's has them all. */
            rep->incomplete = sc->base != NULL;
            break;
        }
        last = t == sc->params.max_depth || (lv[0] == 0 && lv[1] == 0);
        scale = pow2(lv[0] + lv[1]);
        w->nact[nxt] = 0;
        for (a = 0; a < w->nact[cur]; a++) {
            const int64_t ax = w->act[cur][a].kx, ay = w->act[cur][a].ky;
            const int refine_geo = w->act[cur][a].fine[0] < lv[0] + rx ||
                                   w->act[cur][a].fine[1] < lv[1] + ry;
            int dx, dy;
            for (dy = -ry; dy <= ry; dy++)
                for (dx = -rx; dx <= rx; dx++) {
                    const int64_t kx = rx ? 2 * ax + dx : ax, ky = ry ? 2 * ay + dy : ay;
                    const int ox = rx && (kx & 1), oy = ry && (ky & 1);
                    sample_slot *s;
                    double f, d, mag, child;
                    int edge, fine[2] = { lv[0], lv[1] };
                    if (!ox && !oy)
                        continue;
                    if (details >= MAX_DETAILS_PER_PIXEL) {
                        rep->dropped += w->act[cur][a].mag;
                        dx = dy = 2;   /* leave this parent */
                        break;
                    }
                    s = slot_of(w, shl(kx, lv[0]), shl(ky, lv[1]));
                    if (!s)
                        return WT_ERR_OUT_OF_MEMORY;
                    if (s->detail_done)
                        continue;
                    s->detail_done = 1;
                    if (isnan(s->f)) {
                        s->f = f_at(sc, x0, y0, shl(kx, lv[0]), shl(ky, lv[1]));
                        rep->samples++;
                    }
                    f = s->f;
                    d = detail_at(&pc, lv[0], lv[1], kx, ky, ox, oy, f, &edge);
                    if (isnan(d))
                        return WT_ERR_OUT_OF_MEMORY;
                    details++;
                    mag = fabs(d) * scale;
                    if (mag <= thr) {
                        rep->dropped += mag;
                        continue;
                    }
                    if (!grow((void **)&w->kept, &w->cap_kept, w->nkept + 1, sizeof *w->kept))
                        return WT_ERR_OUT_OF_MEMORY;
                    w->kept[w->nkept].kx = kx;
                    w->kept[w->nkept].ky = ky;
                    w->kept[w->nkept].val = d * scale;
                    w->nkept++;
                    /* The rule's levels here, where the parent's asked finer
                     * than the parent's own. */
                    if (refine_geo)
                        wt_interp_levels_at(sc, (double)kx * pow2(lv[0]) + 0.5,
                                            (double)ky * pow2(lv[1]) + 0.5, max_level, &fine[0],
                                            &fine[1]);
                    child = mag * child_factor(edge, (lv[0] > 0) + (lv[1] > 0));
                    if (child > thr || fine[0] < lv[0] || fine[1] < lv[1]) {
                        if (!last) {
                            if ((st = push_active(w, nxt, kx, ky, child, fine[0], fine[1])) !=
                                WT_OK)
                                return st;
                        } else if (lv[0] > 0 || lv[1] > 0) {
                            /* Depth bound: what the children would have added
                             * counts in the estimate. */
                            rep->dropped += child;
                        }
                    }
                }
        }
        /* This step's kept details into its rows. */
        if (w->nkept > 1)
            qsort(w->kept, w->nkept, sizeof *w->kept, cmp_kept);
        for (i = 0; i < w->nkept; i++)
            if ((st = rep_add(rep, lv, w->kept[i].ky, w->kept[i].kx, w->kept[i].val)) != WT_OK)
                return st;
        w->nkept = 0;
        cur = nxt;
    }
    return WT_OK;
}

/* Entry of lattice column k + 1 from e, that of k, on a periodic axis of n
 * entries: it steps by step = t / stride entries modulo n (t = 2^j mod W
 * is a multiple of the stride; the caller divides once per row). */
static inline int64_t next_periodic_entry(int64_t n, int64_t step, int64_t e)
{
    e += step;
    return e >= n ? e - n : e;
}

/* One row of entries against one row of G (grow_, NULL when the row lies
 * outside a border-wrapped texture): consecutive columns, the common case,
 * step their entry index instead of wrapping each. NC is the channel count
 * when known at compile time. */
#define MERGE_ROW(NC)                                                                \
    do {                                                                             \
        int64_t ex = -2, prev = 0;                                                   \
        for (e = sg->first; e < sg->end; e++) {                                      \
            const double v = rep->val[e];                                            \
            const int64_t k = rep->col[e];                                           \
            ex = !grow_ ? -1                                                         \
                 : ex >= 0 && k == prev + 1 && !l->x.bounded                         \
                     ? next_periodic_entry(l->x.n, xstep, ex)                        \
                     : wt_pyr_entry(&l->x, k, clamp);                                \
            prev = k;                                                                \
            if (ex < 0) {                                                            \
                for (ch = 0; ch < (NC); ch++)                                        \
                    sum[ch] += v * pyr->border[ch];                                  \
            } else {                                                                 \
                const double *g = grow_ + (size_t)ex * (size_t)(NC);                 \
                for (ch = 0; ch < (NC); ch++)                                        \
                    sum[ch] += v * g[ch];                                            \
            }                                                                        \
        }                                                                            \
    } while (0)

void wt_interp_merge(const wt_interp_rep *rep, const wt_pyramid *pyr, double sum[4])
{
    const int nc = pyr->channels, clamp = pyr->wrap == WT_WRAP_CLAMP;
    size_t s;
    for (s = 0; s < rep->nseg; s++) {
        const wt_interp_seg *sg = &rep->seg[s];
        const wt_pyr_level *l = wt_pyramid_band_built(pyr, sg->level, sg->level_y);
        const int64_t ey = wt_pyr_entry(&l->y, sg->row, clamp);
        const double *grow_ = ey >= 0 ? l->g + (size_t)ey * (size_t)l->x.n * (size_t)nc : NULL;
        const int64_t xstep = l->x.bounded ? 0 : l->x.t / l->x.stride;
        int32_t e;
        int ch;
        switch (nc) {
        case 1: MERGE_ROW(1); break;
        case 3: MERGE_ROW(3); break;
        case 4: MERGE_ROW(4); break;
        default: MERGE_ROW(nc); break;
        }
    }
}
