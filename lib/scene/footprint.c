/* The warped filter's near part and the footprint of one output pixel:
 * which part of h's support square maps to the near plane, to the far
 * plane (the horizon rule) or beyond the horizon, and the texture-space box
 * that holds the near part. docs/resampling.md states the rule. */
#include "scene/texel.h"

#include <math.h>
#include <string.h>

/* Samples per side of the support square; 16 intervals. */
#define GRID 17
/* Bisection steps on a segment between a near and a non-near sample:
 * 2^-12 of a grid interval is far below the box's 2 % padding. */
#define BISECT 12

enum { SKY = 0, FAR_ = 1, NEAR_ = 2 };

double wt_warped_filter_near(const wt_scene *sc, double x0, double y0, double u, double v)
{
    double x, y, det;
    if (!sc->map.forward) {
        const double *h = sc->map.h;
        double w = h[6] * u + h[7] * v + h[8];
        if (!(w > 0))
            return 0.0;
        det = fabs(sc->map.det) / (w * w * w);
        if (det < sc->far_det)
            return 0.0;
        x = (h[0] * u + h[1] * v + h[2]) / w;
        y = (h[3] * u + h[4] * v + h[5]) / w;
    } else {
        if (!wt_map_jacobian(&sc->map, u, v, &det) || det < sc->far_det)
            return 0.0;
        if (!wt_map_forward(&sc->map, u, v, &x, &y))
            return 0.0;
    }
    return det * wt_prefilter_eval(&sc->filter, x - x0, y - y0);
}

/* Sky: no visible preimage; far: preimage where |det D tau| < far_det. */
static int classify(const wt_scene *sc, double x, double y, double *u, double *v)
{
    double det;
    if (!wt_map_inverse(&sc->map, x, y, u, v))
        return SKY;
    if (!wt_map_jacobian(&sc->map, *u, *v, &det))
        return SKY;
    return det < sc->far_det ? FAR_ : NEAR_;
}

/* The class alone. For a homography, 1/W of the preimage is affine on the
 * screen (H^-1 H = c I makes the third component of H^-1 (x, y, 1) equal
 * c / W), so the class needs no preimage: sky where 1/W <= 0, far where
 * |det H| / W^3 < far_det. The screen quadratures call this 2304 times a
 * pixel. */
static int classify_only(const wt_scene *sc, double x, double y)
{
    const double *h = sc->map.h, *hi = sc->map.hinv;
    double u, v, c, g;
    if (sc->map.forward)
        return classify(sc, x, y, &u, &v);
    c = hi[6] * h[2] + hi[7] * h[5] + hi[8] * h[8];
    g = (hi[6] * x + hi[7] * y + hi[8]) / c;
    if (!(g > 0))
        return SKY;
    return fabs(sc->map.det) * g * g * g < sc->far_det ? FAR_ : NEAR_;
}

typedef struct box {
    double u0, v0, u1, v1;
} box;

static void box_add(box *b, double u, double v)
{
    if (u < b->u0) b->u0 = u;
    if (u > b->u1) b->u1 = u;
    if (v < b->v0) b->v0 = v;
    if (v > b->v1) b->v1 = v;
}

/* Moves from near screen point a towards non-near b and adds the last near
 * preimage found: the boundary of the near part to 2^-BISECT of |a - b|. */
static void bisect(const wt_scene *sc, double ax, double ay, double bx, double by, box *b)
{
    double u = 0, v = 0, best_u = 0, best_v = 0;
    int i, found = 0;
    for (i = 0; i < BISECT; i++) {
        double mx = 0.5 * (ax + bx), my = 0.5 * (ay + by);
        if (classify(sc, mx, my, &u, &v) == NEAR_) {
            ax = mx;
            ay = my;
            best_u = u;
            best_v = v;
            found = 1;
        } else {
            bx = mx;
            by = my;
        }
    }
    if (found)
        box_add(b, best_u, best_v);
}

typedef struct sample {
    double x, y, u, v;
    int cls;
} sample;

/* The class of a cell whose preimage has 1/W proportional to g (sky, far,
 * near in the order of g). */
static inline int cell_class(const wt_scene *sc, double g)
{
    return !(g > 0) ? SKY : fabs(sc->map.det) * g * g * g < sc->far_det ? FAR_ : NEAR_;
}

/* Row j of the quadrature for a homography: g = gr + gx dx is affine along
 * the row, so its cells are a run of one class, then of the next (sky, far,
 * near, or the reverse): the ends' classes, the boundaries by bisection
 * with the same test, and each run's weight from the row's prefix sums. */
static void far_row(const wt_scene *sc, double gr, double gx, int j, wt_footprint *fp)
{
    const double s = sc->filter_half_side, cell = 2 * s / WT_FP_QUAD;
    const double *pre = sc->cell_prefix[j];
    const int n = WT_FP_QUAD;
    const int first = cell_class(sc, gr + gx * (-s + 0.5 * cell));
    const int last = cell_class(sc, gr + gx * (-s + (n - 0.5) * cell));
    const int up = first < last;
    int b[3], t;
    if (first == last) {
        if (first == SKY)
            fp->sky_weight += pre[n];
        else if (first == FAR_)
            fp->far_weight += pre[n];
        return;
    }
    /* b[t]: the first cell whose class is >= t (up) or < t (down). */
    for (t = 1; t <= 2; t++) {
        int lo = 0, hi = n;
        while (lo < hi) {
            const int mid = (lo + hi) / 2, k = cell_class(sc, gr + gx * (-s + (mid + 0.5) * cell));
            if (up ? k >= t : k < t)
                hi = mid;
            else
                lo = mid + 1;
        }
        b[t] = lo;
    }
    if (up) {
        fp->sky_weight += pre[b[1]];
        fp->far_weight += pre[b[2]] - pre[b[1]];
    } else {
        fp->far_weight += pre[b[1]] - pre[b[2]];
        fp->sky_weight += pre[n] - pre[b[1]];
    }
}

void wt_footprint_far(const wt_scene *sc, double x0, double y0, wt_footprint *fp)
{
    const double s = sc->filter_half_side, cell = 2 * s / WT_FP_QUAD, area = cell * cell;
    const int clamp = sc->tex.wrap == WT_WRAP_CLAMP, fast = !clamp && !sc->map.forward;
    const double *h = sc->map.h, *hi = sc->map.hinv;
    /* Homography: 1/W of the preimage (classify_only) is affine on the
     * screen, g = g00 + gx dx + gy dy, and far means g^3 |det H| < far_det. */
    const double c3 = hi[6] * h[2] + hi[7] * h[5] + hi[8] * h[8];
    const double gx = hi[6] / c3, gy = hi[7] / c3, g00 = (hi[6] * x0 + hi[7] * y0 + hi[8]) / c3;
    const double adet = fabs(sc->map.det);
    int i, j, c;
    if (fast) {
        /* The whole square in the sky or in the far strip (both convex): its
         * weight is h's whole screen integral, by the same quadrature. */
        int sky = 0, far = 0;
        for (i = 0; i < 4; i++) {
            const double g = g00 + gx * (i & 1 ? s : -s) + gy * (i & 2 ? s : -s);
            sky += !(g > 0);
            far += g > 0 && adet * g * g * g < sc->far_det;
        }
        if (sky == 4 || far == 4) {
            if (sky == 4)
                fp->sky_weight += sc->h_integral;
            else
                fp->far_weight += sc->h_integral;
            for (c = 0; c < sc->tex.channels; c++)
                fp->far_sum[c] = sc->far_value[c] * fp->far_weight;
            return;
        }
        for (j = 0; j < WT_FP_QUAD; j++)
            far_row(sc, g00 + gy * (-s + (j + 0.5) * cell), gx, j, fp);
        for (c = 0; c < sc->tex.channels; c++)
            fp->far_sum[c] = sc->far_value[c] * fp->far_weight;
        return;
    }
    for (j = 0; j < WT_FP_QUAD; j++) {
        double dy = -s + (j + 0.5) * cell;
        for (i = 0; i < WT_FP_QUAD; i++) {
            double dx = -s + (i + 0.5) * cell, u = 0, v = 0, w;
            int k;
            /* The class first: near cells (most of them) need no h. */
            k = clamp ? classify(sc, x0 + dx, y0 + dy, &u, &v)
                      : classify_only(sc, x0 + dx, y0 + dy);
            if (k == NEAR_ || (w = wt_prefilter_eval(&sc->filter, dx, dy) * area) == 0)
                continue;
            if (k == SKY) {
                fp->sky_weight += w;
            } else if (k == FAR_) {
                fp->far_weight += w;
                if (clamp) {
                    /* Point sample of the clamped texture at the preimage. */
                    double t[4];
                    wt_texel_fetch(sc, wt_floor64(u), wt_floor64(v), t);
                    for (c = 0; c < sc->tex.channels; c++)
                        fp->far_sum[c] += w * t[c];
                }
            }
        }
    }
    if (!clamp)
        for (c = 0; c < sc->tex.channels; c++)
            fp->far_sum[c] = sc->far_value[c] * fp->far_weight;
}

double wt_clamp_outside_mean(const wt_scene *sc, double x0, double y0, double mean[4])
{
    const double s = sc->filter_half_side, cell = 2 * s / WT_FP_QUAD, area = cell * cell;
    double wsum = 0, asum = 0, acc[4] = { 0, 0, 0, 0 }, aacc[4] = { 0, 0, 0, 0 }, rep_box[4];
    int i, j, c, nc = sc->tex.channels;
    wt_texture_model_box(&sc->tex, rep_box);
    for (j = 0; j < WT_FP_QUAD; j++) {
        double dy = -s + (j + 0.5) * cell;
        for (i = 0; i < WT_FP_QUAD; i++) {
            double dx = -s + (i + 0.5) * cell, u, v, t[4];
            double w = wt_prefilter_eval(&sc->filter, dx, dy) * area;
            if (w == 0 || classify(sc, x0 + dx, y0 + dy, &u, &v) != NEAR_)
                continue;
            if (u >= rep_box[0] && v >= rep_box[1] && u < rep_box[2] && v < rep_box[3])
                continue;   /* the represented part */
            wt_d6_value_at(sc, u, v, t);
            wsum += w;
            asum += fabs(w);
            for (c = 0; c < nc; c++) {
                acc[c] += w * t[c];
                aacc[c] += fabs(w) * t[c];
            }
        }
    }
    for (c = 0; c < nc; c++)
        mean[c] = 0;
    if (asum == 0)
        return 0;
    /* Negative lobes (Lanczos, Mitchell) can nearly cancel the signed
     * weight: then the mean under |h| is the stable estimate. */
    for (c = 0; c < nc; c++)
        mean[c] = wsum > 0.5 * asum ? acc[c] / wsum : aacc[c] / asum;
    return wsum;
}

wt_status wt_footprint_of(const wt_scene *sc, double x0, double y0, wt_footprint *fp)
{
    /* 17 x 17 grid including the square's edges, then 16 midpoints per side
     * between the edge samples: the boundary ring has 4 * 32 points. */
    sample grid[GRID * GRID], ring[4 * 2 * (GRID - 1)];
    const double s = sc->filter_half_side, step = 2 * s / (GRID - 1);
    box b = { INFINITY, INFINITY, -INFINITY, -INFINITY };
    double probe_d2 = INFINITY;
    int i, j, k, n_ring = 0, any_other = 0;
    memset(fp, 0, sizeof *fp);
    for (j = 0; j < GRID; j++)
        for (i = 0; i < GRID; i++) {
            sample *p = &grid[j * GRID + i];
            p->x = x0 - s + i * step;
            p->y = y0 - s + j * step;
            p->cls = classify(sc, p->x, p->y, &p->u, &p->v);
            if (p->cls == NEAR_) {
                /* The probe: the near sample nearest the centre (grid point
                 * (8, 8) is the centre itself). */
                double d2 = (double)((i - GRID / 2) * (i - GRID / 2) +
                                     (j - GRID / 2) * (j - GRID / 2));
                fp->has_near = 1;
                box_add(&b, p->u, p->v);
                if (d2 < probe_d2) {
                    probe_d2 = d2;
                    fp->has_probe = 1;
                    fp->probe_u = p->u;
                    fp->probe_v = p->v;
                }
            } else {
                any_other = 1;
            }
        }
    /* The ring runs around the square: bottom edge left to right, right
     * edge upwards, top edge right to left, left edge downwards. */
    for (k = 0; k < 4; k++)
        for (i = 0; i < GRID - 1; i++) {
            int gi, gj;
            double mx, my;
            switch (k) {
            case 0: gi = i; gj = 0; mx = 0.5; my = 0; break;
            case 1: gi = GRID - 1; gj = i; mx = 0; my = 0.5; break;
            case 2: gi = GRID - 1 - i; gj = GRID - 1; mx = -0.5; my = 0; break;
            default: gi = 0; gj = GRID - 1 - i; mx = 0; my = -0.5; break;
            }
            ring[n_ring++] = grid[gj * GRID + gi];
            {
                sample *p = &ring[n_ring++];
                p->x = x0 - s + (gi + mx) * step;
                p->y = y0 - s + (gj + my) * step;
                p->cls = classify(sc, p->x, p->y, &p->u, &p->v);
                if (p->cls == NEAR_) {
                    fp->has_near = 1;
                    box_add(&b, p->u, p->v);
                } else {
                    any_other = 1;
                }
            }
        }
    if (fp->has_near && any_other) {
        /* Edges of the near part: bisect every grid edge and ring segment
         * that joins a near sample to a non-near one. */
        for (j = 0; j < GRID; j++)
            for (i = 0; i < GRID; i++) {
                const sample *p = &grid[j * GRID + i];
                const sample *q[2] = { i + 1 < GRID ? p + 1 : NULL,
                                       j + 1 < GRID ? p + GRID : NULL };
                for (k = 0; k < 2; k++) {
                    if (!q[k] || (p->cls == NEAR_) == (q[k]->cls == NEAR_))
                        continue;
                    if (p->cls == NEAR_)
                        bisect(sc, p->x, p->y, q[k]->x, q[k]->y, &b);
                    else
                        bisect(sc, q[k]->x, q[k]->y, p->x, p->y, &b);
                }
            }
        for (i = 0; i < n_ring; i++) {
            const sample *p = &ring[i], *q = &ring[(i + 1) % n_ring];
            if ((p->cls == NEAR_) == (q->cls == NEAR_))
                continue;
            if (p->cls == NEAR_)
                bisect(sc, p->x, p->y, q->x, q->y, &b);
            else
                bisect(sc, q->x, q->y, p->x, p->y, &b);
        }
    }
    if (fp->has_near) {
        double pu = WT_FP_PAD_TEXELS + WT_FP_PAD_FRAC * (b.u1 - b.u0);
        double pv = WT_FP_PAD_TEXELS + WT_FP_PAD_FRAC * (b.v1 - b.v0);
        fp->u0 = b.u0 - pu;
        fp->u1 = b.u1 + pu;
        fp->v0 = b.v0 - pv;
        fp->v1 = b.v1 + pv;
    }
    if (any_other)
        wt_footprint_far(sc, x0, y0, fp);
    return WT_OK;
}

/* Integral of h over its support square, by the footprint's screen
 * quadrature (so that it matches sky_weight and far_weight). */
double wt_prefilter_screen_integral(wt_scene *sc)
{
    const double s = sc->filter_half_side, cell = 2 * s / WT_FP_QUAD, area = cell * cell;
    double sum = 0;
    int i, j;
    for (j = 0; j < WT_FP_QUAD; j++) {
        double *row = sc->cell_prefix[j];
        row[0] = 0;
        for (i = 0; i < WT_FP_QUAD; i++) {
            const double h = wt_prefilter_eval(&sc->filter, -s + (i + 0.5) * cell,
                                               -s + (j + 0.5) * cell);
            sum += h;
            row[i + 1] = row[i] + h * area;
        }
    }
    return sum * area;
}
