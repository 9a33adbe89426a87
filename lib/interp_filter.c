/* The interp method's filter representation for one pixel (lib/interp.h):
 * the level rule, the samples of F on the level-C lattice over the
 * footprint, and the adaptive details below it. */
#include "interp.h"
#include "texel.h"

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
    double mag;         /* |d| 4^level */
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

/* sigma_eff: the prefilter's scale in output pixels. */
static double filter_scale(const wt_prefilter *f)
{
    return f->kind == WT_FILTER_GAUSSIAN ? f->sigma : 0.5 * f->radius;
}

/* Largest singular value of D tau at (u, v) (output pixels per texel along
 * the footprint's short axis, inverted); 0 when unavailable. */
static double jacobian_sigma_max(const wt_scene *sc, double u, double v)
{
    double a, b, c, d;
    if (!sc->map.forward) {
        const double *h = sc->map.h;
        double w = h[6] * u + h[7] * v + h[8], x, y;
        if (!(w > 0))
            return 0;
        x = (h[0] * u + h[1] * v + h[2]) / w;
        y = (h[3] * u + h[4] * v + h[5]) / w;
        a = (h[0] - x * h[6]) / w;
        b = (h[1] - x * h[7]) / w;
        c = (h[3] - y * h[6]) / w;
        d = (h[4] - y * h[7]) / w;
    } else {
        /* Central differences over a thousandth of a texel. */
        const double e = 1e-3;
        double x1, y1, x2, y2, x3, y3, x4, y4;
        if (!wt_map_forward(&sc->map, u + e, v, &x1, &y1) ||
            !wt_map_forward(&sc->map, u - e, v, &x2, &y2) ||
            !wt_map_forward(&sc->map, u, v + e, &x3, &y3) ||
            !wt_map_forward(&sc->map, u, v - e, &x4, &y4))
            return 0;
        a = (x1 - x2) / (2 * e);
        c = (y1 - y2) / (2 * e);
        b = (x3 - x4) / (2 * e);
        d = (y3 - y4) / (2 * e);
    }
    {
        /* sigma_max^2 = (S + sqrt(S^2 - 4 det^2)) / 2, S = |J|_F^2; scaled
         * by the largest entry so that no square overflows. */
        double m = fmax(fmax(fabs(a), fabs(b)), fmax(fabs(c), fabs(d))), S, det, disc;
        if (!(m > 0) || !isfinite(m))
            return 0;
        a /= m;
        b /= m;
        c /= m;
        d /= m;
        S = a * a + b * b + c * c + d * d;
        det = a * d - b * c;
        disc = S * S - 4 * det * det;
        return m * sqrt(0.5 * (S + sqrt(disc > 0 ? disc : 0)));
    }
}

int wt_interp_level_at(const wt_scene *sc, double u, double v, int max_level)
{
    double smax = jacobian_sigma_max(sc, u, v), r;
    int j = 0;
    if (!(smax > 0))
        return 0;
    /* 2^j <= alpha sigma_eff s_min, s_min = 1 / sigma_max. */
    r = sc->params.interp_alpha * filter_scale(&sc->filter) / smax;
    while (j < max_level && ldexp(1.0, j + 1) <= r)
        j++;
    return j;
}

int wt_interp_level_of_pixel(const wt_scene *sc, double x0, double y0, int max_level)
{
    double u, v, det;
    if (!wt_map_inverse(&sc->map, x0, y0, &u, &v) || !wt_map_jacobian(&sc->map, u, v, &det) ||
        det < sc->far_det)
        return -1;
    return wt_interp_level_at(sc, u, v, max_level);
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
    int C;
    int64_t row0, nrows;   /* base rows row0 .. row0 + nrows - 1 */
} pixel_ctx;

/* F at lattice point (kx, ky) of the base level C (0 outside its rows). */
static double base_at(const pixel_ctx *pc, int64_t kx, int64_t ky)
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
static double f_cached(pixel_ctx *pc, int64_t px, int64_t py)
{
    const int64_t m = ((int64_t)1 << pc->C) - 1;
    sample_slot *s;
    if ((px & m) == 0 && (py & m) == 0)
        return base_at(pc, px >> pc->C, py >> pc->C);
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

/* The detail at level-j point (kx, ky) (not both even): F minus the
 * interpolant of level j + 1 there. Positions are 2^j (k + offset). */
static double detail_at(pixel_ctx *pc, int j, int64_t kx, int64_t ky, double f)
{
    const int ox = (int)(kx & 1), oy = (int)(ky & 1);
    double pred = 0;
    int a, b;
    if (ox && oy) {
        for (b = 0; b < 6; b++) {
            double r = 0;
            int64_t py = (ky + 2 * b - 5) << j;
            for (a = 0; a < 6; a++)
                r += PW[a] * f_cached(pc, (kx + 2 * a - 5) << j, py);
            pred += PW[b] * r;
        }
    } else if (ox) {
        for (a = 0; a < 6; a++)
            pred += PW[a] * f_cached(pc, (kx + 2 * a - 5) << j, ky << j);
    } else {
        for (b = 0; b < 6; b++)
            pred += PW[b] * f_cached(pc, kx << j, (ky + 2 * b - 5) << j);
    }
    return f - pred;
}

/* ---- The base rows: which lattice points of level C to sample. */

/* The u-interval of row v inside the convex quadrilateral q (4 points). */
static int quad_row(const double q[8], double v, double *lo, double *hi)
{
    int i, any = 0;
    *lo = INFINITY;
    *hi = -INFINITY;
    for (i = 0; i < 4; i++) {
        double au = q[2 * i], av = q[2 * i + 1], bu = q[(2 * i + 2) % 8], bv = q[(2 * i + 3) % 8];
        double u;
        if ((v < av && v < bv) || (v > av && v > bv))
            continue;
        u = av == bv ? fmin(au, bu) : au + (bu - au) * (v - av) / (bv - av);
        if (av == bv) {
            *lo = fmin(*lo, fmin(au, bu));
            *hi = fmax(*hi, fmax(au, bu));
        } else {
            *lo = fmin(*lo, u);
            *hi = fmax(*hi, u);
        }
        any = 1;
    }
    return any;
}

/* The preimage of h's support square when it is a bounded convex
 * quadrilateral (a homography, the whole square in front of the camera). */
static int support_quad(const wt_scene *sc, double x0, double y0, double q[8])
{
    static const double cx[4] = { -1, 1, 1, -1 }, cy[4] = { -1, -1, 1, 1 };
    const double s = sc->filter_half_side;
    int i;
    if (sc->map.forward)
        return 0;
    for (i = 0; i < 4; i++)
        if (!wt_map_inverse(&sc->map, x0 + cx[i] * s, y0 + cy[i] * s, &q[2 * i], &q[2 * i + 1]))
            return 0;
    return 1;
}

/* Samples F on the level-C lattice inside the footprint: rows of the box,
 * each cut to the support quadrilateral when there is one. The homography
 * is applied incrementally along a row. */
static wt_status sample_base(pixel_ctx *pc, const wt_footprint *fp)
{
    const wt_scene *sc = pc->sc;
    wt_interp_work *w = pc->w;
    const double step = ldexp(1.0, pc->C);
    double q[8], bu0 = fp->u0, bu1 = fp->u1;
    int have_quad = support_quad(sc, pc->x0, pc->y0, q);
    int64_t r, k0, k1;
    size_t total = 0;
    /* Lattice point k of level C is at texel centre 2^C k, u = 2^C k + 1/2. */
    k0 = (int64_t)ceil((fp->v0 - 0.5) / step);
    k1 = (int64_t)floor((fp->v1 - 0.5) / step);
    if (k1 < k0) {
        pc->row0 = 0;
        pc->nrows = 0;
        return WT_OK;
    }
    pc->row0 = k0;
    pc->nrows = k1 - k0 + 1;
    if (!grow((void **)&w->rows, &w->cap_rows, (size_t)pc->nrows, sizeof *w->rows))
        return WT_ERR_OUT_OF_MEMORY;
    for (r = 0; r < pc->nrows; r++) {
        double v = step * (double)(k0 + r) + 0.5, lo = bu0, hi = bu1;
        base_row *row = &w->rows[r];
        int64_t c, c0, c1;
        if (have_quad) {
            double qlo, qhi;
            if (!quad_row(q, v, &qlo, &qhi)) {
                row->c0 = row->c1 = 0;
                row->off = total;
                continue;
            }
            lo = fmax(lo, qlo - 1e-9 * (1 + fabs(qlo)));
            hi = fmin(hi, qhi + 1e-9 * (1 + fabs(qhi)));
        }
        c0 = (int64_t)ceil((lo - 0.5) / step);
        c1 = (int64_t)floor((hi - 0.5) / step) + 1;
        if (c1 < c0)
            c1 = c0;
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
            for (c = c0; c < c1; c++) {
                double f = 0;
                if (Wc > 0) {
                    double det = adet / (Wc * Wc * Wc);
                    if (det >= sc->far_det)
                        f = det * wt_prefilter_eval(&sc->filter, X / Wc - pc->x0,
                                                    Y / Wc - pc->y0);
                }
                w->base_val[total + (size_t)(c - c0)] = f;
                X += dX;
                Y += dY;
                Wc += dW;
            }
        } else {
            for (c = c0; c < c1; c++)
                w->base_val[total + (size_t)(c - c0)] =
                    f_at(sc, pc->x0, pc->y0, c << pc->C, (k0 + r) << pc->C);
        }
        total += (size_t)(c1 - c0);
    }
    w->rep.samples += total;
    return WT_OK;
}

/* ---- The representation. */

static wt_status rep_add(wt_interp_rep *rep, int level, int64_t row, int64_t col, double val)
{
    if (rep->nseg == 0 || rep->seg[rep->nseg - 1].level != level ||
        rep->seg[rep->nseg - 1].row != row) {
        wt_interp_seg *s;
        if (!grow((void **)&rep->seg, &rep->cap_seg, rep->nseg + 1, sizeof *rep->seg))
            return WT_ERR_OUT_OF_MEMORY;
        s = &rep->seg[rep->nseg++];
        s->level = level;
        s->row = row;
        s->first = s->end = (int32_t)rep->nent;
    }
    if (rep->nent >= INT32_MAX)
        return WT_ERR_SIZE;
    if (rep->nent == rep->cap_ent) {
        size_t cap = rep->cap_ent;
        if (!grow((void **)&rep->col, &cap, rep->nent + 1, sizeof *rep->col))
            return WT_ERR_OUT_OF_MEMORY;
        cap = rep->cap_ent;
        if (!grow((void **)&rep->val, &cap, rep->nent + 1, sizeof *rep->val))
            return WT_ERR_OUT_OF_MEMORY;
        rep->cap_ent = cap;
    }
    rep->col[rep->nent] = col;
    rep->val[rep->nent] = val;
    rep->nent++;
    rep->seg[rep->nseg - 1].end = (int32_t)rep->nent;
    rep->weight += val;
    return WT_OK;
}

static int cmp_kept(const void *a, const void *b)
{
    const kept_pt *p = a, *q = b;
    if (p->ky != q->ky)
        return p->ky < q->ky ? -1 : 1;
    return (p->kx > q->kx) - (p->kx < q->kx);
}

static wt_status push_active(wt_interp_work *w, int slot, int64_t kx, int64_t ky, double mag)
{
    if (!grow((void **)&w->act[slot], &w->cap_act[slot], w->nact[slot] + 1, sizeof(active_pt)))
        return WT_ERR_OUT_OF_MEMORY;
    w->act[slot][w->nact[slot]].kx = kx;
    w->act[slot][w->nact[slot]].ky = ky;
    w->act[slot][w->nact[slot]].mag = mag;
    w->nact[slot]++;
    return WT_OK;
}

wt_status wt_interp_build(const wt_scene *sc, wt_interp_work *w, const wt_footprint *fp,
                          double x0, double y0, int max_level)
{

    wt_interp_rep *rep = &w->rep;
    pixel_ctx pc;
    double thr, base_weight = 0;
    int64_t r, c;
    int j, cur, C, lowest;
    size_t details = 0, i;
    wt_status st;

    rep->nseg = rep->nent = 0;
    rep->weight = rep->dropped = 0;
    rep->samples = 0;
    if (++w->stamp == 0) {
        memset(w->slots, 0, w->cap_slots * sizeof *w->slots);
        w->stamp = 1;
    }
    w->used_slots = 0;
    w->nact[0] = w->nact[1] = 0;
    w->nkept = 0;

    C = fp->has_probe ? wt_interp_level_at(sc, fp->probe_u, fp->probe_v, max_level) : 0;
    rep->level = C;
    pc.sc = sc;
    pc.w = w;
    pc.x0 = x0;
    pc.y0 = y0;
    pc.C = C;
    if ((st = sample_base(&pc, fp)) != WT_OK)
        return st;
    for (r = 0; r < pc.nrows; r++) {
        const base_row *row = &w->rows[r];
        for (c = row->c0; c < row->c1; c++)
            base_weight += w->base_val[row->off + (size_t)(c - row->c0)];
    }
    base_weight *= ldexp(1.0, 2 * C);
    /* Thresholds are relative to the pixel's weight; |d| 4^j is a detail's
     * weight, so the kept/dropped rule is invariant to the mapping's scale. */
    thr = sc->params.detail_tol * fabs(base_weight);
    lowest = C - sc->params.max_depth < 0 ? 0 : C - sc->params.max_depth;

    /* The samples of level C are its coefficients. */
    for (r = 0; r < pc.nrows; r++) {
        const base_row *row = &w->rows[r];
        for (c = row->c0; c < row->c1; c++) {
            double f = w->base_val[row->off + (size_t)(c - row->c0)];
            if (f != 0 && (st = rep_add(rep, C, pc.row0 + r, c, f * ldexp(1.0, 2 * C))) != WT_OK)
                return st;
        }
    }
    if (C == 0 || !(thr > 0))
        return WT_OK;

    /* Where level C does not resolve F: the points whose detail against level
     * C + 1 would still matter at level C - 1 seed the refinement. */
    for (r = 0; r < pc.nrows; r++) {
        const base_row *row = &w->rows[r];
        int64_t ky = pc.row0 + r;
        for (c = row->c0 - 1; c <= row->c1; c++) {
            double f, d, mag;
            if (((c | ky) & 1) == 0)
                continue;
            f = base_at(&pc, c, ky);
            /* Level C + 1 samples are every other base point: positions
             * 2^C (k + offset) with the base level's j = C. */
            d = detail_at(&pc, C, c, ky, f);
            mag = fabs(d) * ldexp(1.0, 2 * C - 2);
            if (isnan(d))
                return WT_ERR_OUT_OF_MEMORY;
            if (mag > thr && (st = push_active(w, 0, c, ky, mag)) != WT_OK)
                return st;
        }
    }

    /* Level by level: the new points around each active point, their
     * details, kept above the threshold, active if they still matter one
     * level down. */
    cur = 0;
    for (j = C - 1; j >= lowest && w->nact[cur] > 0; j--) {
        const int nxt = 1 - cur;
        const double scale = ldexp(1.0, 2 * j);
        size_t a;
        w->nact[nxt] = 0;
        for (a = 0; a < w->nact[cur]; a++) {
            const int64_t ax = w->act[cur][a].kx, ay = w->act[cur][a].ky;
            int dx, dy;
            for (dy = -1; dy <= 1; dy++)
                for (dx = -1; dx <= 1; dx++) {
                    int64_t kx = 2 * ax + dx, ky = 2 * ay + dy;
                    sample_slot *s;
                    double f, d, mag;
                    if (((kx | ky) & 1) == 0)
                        continue;
                    if (details >= MAX_DETAILS_PER_PIXEL) {
                        rep->dropped += w->act[cur][a].mag;
                        dx = dy = 2;   /* leave this parent */
                        break;
                    }
                    s = slot_of(w, kx << j, ky << j);
                    if (!s)
                        return WT_ERR_OUT_OF_MEMORY;
                    if (s->detail_done)
                        continue;
                    s->detail_done = 1;
                    if (isnan(s->f)) {
                        s->f = f_at(sc, x0, y0, kx << j, ky << j);
                        rep->samples++;
                    }
                    f = s->f;
                    d = detail_at(&pc, j, kx, ky, f);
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
                    if (mag * 0.25 > thr) {
                        if (j > lowest) {
                            if ((st = push_active(w, nxt, kx, ky, mag)) != WT_OK)
                                return st;
                        } else if (j > 0) {
                            /* Depth bound: what the children would have added,
                             * at no decay, counts in the estimate. */
                            rep->dropped += mag;
                        }
                    }
                }
        }
        /* This level's kept details into its rows. */
        qsort(w->kept, w->nkept, sizeof *w->kept, cmp_kept);
        for (i = 0; i < w->nkept; i++)
            if ((st = rep_add(rep, j, w->kept[i].ky, w->kept[i].kx, w->kept[i].val)) != WT_OK)
                return st;
        w->nkept = 0;
        cur = nxt;
    }
    return WT_OK;
}

void wt_interp_merge(const wt_interp_rep *rep, const wt_pyramid *pyr, double sum[4])
{
    const int nc = pyr->channels, clamp = pyr->wrap == WT_WRAP_CLAMP;
    size_t s;
    for (s = 0; s < rep->nseg; s++) {
        const wt_interp_seg *sg = &rep->seg[s];
        const wt_pyr_level *l = &pyr->lv[sg->level];
        const int64_t ey = wt_pyr_entry(&l->y, sg->row, clamp);
        const double *grow_ = ey >= 0 ? l->g + (size_t)ey * (size_t)l->x.n * (size_t)nc : NULL;
        int32_t e;
        int ch;
        for (e = sg->first; e < sg->end; e++) {
            const double v = rep->val[e];
            const int64_t ex = grow_ ? wt_pyr_entry(&l->x, rep->col[e], clamp) : -1;
            if (ex < 0) {
                for (ch = 0; ch < nc; ch++)
                    sum[ch] += v * pyr->border[ch];
            } else {
                const double *g = grow_ + (size_t)ex * (size_t)nc;
                for (ch = 0; ch < nc; ch++)
                    sum[ch] += v * g[ch];
            }
        }
    }
}
