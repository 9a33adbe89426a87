/* The wavelet representation of one pixel's warped filter (paper section 6).
 *
 * 1. Adaptive refinement (hierarchical interpolation with P = rho x rho):
 *    vertices of dyadic grids carry patches of half-width equal to their
 *    grid spacing; each new vertex's amplitude is F there minus the
 *    approximation of all coarser vertices, so the approximation interpolates
 *    F at every vertex and is continuous. A cell is refined when F and the
 *    approximation differ by more than refine_tol * max F at its centre, edge
 *    midpoints or four peripheral points.
 * 2. Each patch's coefficients come from one precomputed table of rho by
 *    reindexing (lib/methods/wavelet_tables.c), added into per-level windows of
 *    scaling coefficients: level 0 for patches of half-width <= 2^q, level
 *    l - q for wider ones (q = patch_levels: the truncation).
 * 3. Patches coarser than the texture's coarsest level L are brought down to
 *    level L by the two-scale relation (exact); then the convolve-downsample
 *    sweep takes every level from fine to coarse, leaving detail windows at
 *    levels 1..L and scaling coefficients at L.
 * 4. Each window is folded onto the texture's periodic grid of its level and
 *    stored as a CRS matrix (entries above the threshold), ready for the
 *    merge of Fig. 1 (lib/merge/merge.c). */
#include "texture/crs.h"
#include "common/d6.h"
#include "scene/scene.h"
#include "methods/wavelet.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MIN_DEPTH 2            /* refine at least this deep: vertices may miss a small footprint */
#define SEED_GRID 9            /* seeds: preimages of a SEED_GRID^2 grid over h's support */
#define MAX_VERTICES 60000     /* hard bound on the work per pixel */
#define LEVEL_SPAN (WT_MAX_LEVELS + 24)
#define WT_PI 3.14159265358979323846

typedef struct vertex {
    int level;
    long ax, ay;
    double amp;
} vertex;

typedef struct window {
    long k0x, k0y;             /* index of element (0, 0) on the plane */
    long nx, ny;               /* 0 x 0 when unused */
    double *v;
    size_t cap;
} window;

struct wt_filter_build {
    const wt_scene *sc;
    double x0, y0;
    int bounded;               /* clamp or border: F is cut to box (wt_texture_model_box) */
    double box[4];
    /* Seeds: wavelet coordinates of preimages of screen points where h > 0,
     * each with the texture distance to its grid neighbours. A thin
     * (anisotropic) footprint can slip between the probes of a coarse cell;
     * a cell holding a seed is refined until its side is below the seed's
     * spacing, so the footprint is resolved across its narrow direction. */
    double seed_t[SEED_GRID * SEED_GRID][2];
    double seed_res[SEED_GRID * SEED_GRID];
    int nseeds;
    /* vertices and their hash (open addressing, stamped to avoid clearing) */
    vertex *verts;
    size_t nverts, cap_verts;
    long *slot_vertex;
    unsigned *slot_stamp;
    size_t hash_cap;
    unsigned stamp;
    long *cells, *next_cells;  /* (ax, ay, chain) triples */
    size_t ncells, cap_cells, nnext, cap_next;
    /* Per cell of side 2^l: the amplitudes of the level-l vertices at its
     * four corners and the entry of its parent cell. A point inside the cell
     * sees, on each level l' >= l, only the corners of its ancestor of side
     * 2^l', so the approximation there needs no vertex lookups. */
    struct corner_amps {
        double a[4];           /* corners (0,0), (1,0), (0,1), (1,1); 0 where absent */
        long parent;           /* -1 for a root cell */
    } *chain;
    size_t nchain, cap_chain;
    int root_level;
    double fpeak;
    /* windows: scaling per level j in [0, LEVEL_SPAN), details per level/band */
    window s[LEVEL_SPAN];
    window d[WT_MAX_LEVELS + 1][4];
    double *scratch;
    size_t scratch_cap;
};

/* q = floor(a / 2^e); returns the remainder a - q 2^e in [0, 2^e). */
static long floor_div_pow2(long a, int e, long *q)
{
    long p = 1L << e, r = a % p;
    if (r < 0)
        r += p;
    *q = (a - r) / p;
    return r;
}

static wt_status grow(void **p, size_t *cap, size_t need, size_t elem)
{
    size_t n;
    void *q;
    if (need <= *cap)
        return WT_OK;
    n = *cap ? *cap : 64;
    while (n < need)
        n *= 2;
    q = realloc(*p, n * elem);
    if (!q)
        return WT_ERR_OUT_OF_MEMORY;
    *p = q;
    *cap = n;
    return WT_OK;
}

wt_filter_build *wt_filter_build_create(void)
{
    wt_filter_build *b = calloc(1, sizeof *b);
    if (!b)
        return NULL;
    /* Grown (add_vertex) to stay at least 4x the vertex count, for short
     * probe chains; small, so that the hash of a typical pixel (~500
     * vertices) stays in the core's own cache. */
    b->hash_cap = 1u << 12;
    b->slot_vertex = malloc(b->hash_cap * sizeof *b->slot_vertex);
    b->slot_stamp = calloc(b->hash_cap, sizeof *b->slot_stamp);
    if (!b->slot_vertex || !b->slot_stamp) {
        wt_filter_build_free(b);
        return NULL;
    }
    return b;
}

void wt_filter_build_free(wt_filter_build *b)
{
    int j, k;
    if (!b)
        return;
    free(b->verts);
    free(b->slot_vertex);
    free(b->slot_stamp);
    free(b->cells);
    free(b->next_cells);
    free(b->chain);
    for (j = 0; j < LEVEL_SPAN; j++)
        free(b->s[j].v);
    for (j = 0; j <= WT_MAX_LEVELS; j++)
        for (k = 0; k < 4; k++)
            free(b->d[j][k].v);
    free(b->scratch);
    free(b);
}

/* ---- vertex hash */
static size_t hash_of(int level, long ax, long ay, size_t cap)
{
    /* unsigned arithmetic: wrapping multiplication is defined */
    unsigned long long h = (unsigned long long)ax * 0x9E3779B97F4A7C15ULL ^
                           (unsigned long long)ay * 0xC2B2AE3D27D4EB4FULL ^
                           (unsigned long long)(level + 64) * 0x165667B19E3779F9ULL;
    h ^= h >> 29;
    return (size_t)(h & (cap - 1));
}

static long find_vertex(const wt_filter_build *b, int level, long ax, long ay)
{
    size_t i = hash_of(level, ax, ay, b->hash_cap);
    while (b->slot_stamp[i] == b->stamp) {
        const vertex *v = &b->verts[b->slot_vertex[i]];
        if (v->level == level && v->ax == ax && v->ay == ay)
            return b->slot_vertex[i];
        i = (i + 1) & (b->hash_cap - 1);
    }
    return -1;
}

/* Doubles the hash and inserts this pixel's vertices again (fresh stamps). */
static wt_status grow_hash(wt_filter_build *b)
{
    size_t cap = 2 * b->hash_cap, v;
    long *slots = malloc(cap * sizeof *slots);
    unsigned *stamps = calloc(cap, sizeof *stamps);
    if (!slots || !stamps) {
        free(slots);
        free(stamps);
        return WT_ERR_OUT_OF_MEMORY;
    }
    free(b->slot_vertex);
    free(b->slot_stamp);
    b->slot_vertex = slots;
    b->slot_stamp = stamps;
    b->hash_cap = cap;
    b->stamp = 1;
    for (v = 0; v < b->nverts; v++) {
        const vertex *x = &b->verts[v];
        size_t i = hash_of(x->level, x->ax, x->ay, cap);
        while (b->slot_stamp[i] == b->stamp)
            i = (i + 1) & (cap - 1);
        b->slot_stamp[i] = b->stamp;
        b->slot_vertex[i] = (long)v;
    }
    return WT_OK;
}

static wt_status add_vertex(wt_filter_build *b, int level, long ax, long ay, double amp)
{
    size_t i;
    if (4 * (b->nverts + 1) > b->hash_cap && grow_hash(b) != WT_OK)
        return WT_ERR_OUT_OF_MEMORY;
    i = hash_of(level, ax, ay, b->hash_cap);
    if (grow((void **)&b->verts, &b->cap_verts, b->nverts + 1, sizeof *b->verts) != WT_OK)
        return WT_ERR_OUT_OF_MEMORY;
    while (b->slot_stamp[i] == b->stamp)
        i = (i + 1) & (b->hash_cap - 1);
    b->slot_stamp[i] = b->stamp;
    b->slot_vertex[i] = (long)b->nverts;
    b->verts[b->nverts].level = level;
    b->verts[b->nverts].ax = ax;
    b->verts[b->nverts].ay = ay;
    b->verts[b->nverts].amp = amp;
    b->nverts++;
    return WT_OK;
}

/* ---- the approximation and F */
static double eval_f(wt_filter_build *b, double tx, double ty)
{
    double u = tx + 0.5, v = ty + 0.5, f;
    /* border and clamp wraps: the texture's representation serves inside
     * its box only (wt_texture_model_box); the rest of the filter's weight
     * takes the border colour or the clamped edge (lib/methods/wavelet.c) */
    if (b->bounded && !(u >= b->box[0] && v >= b->box[1] && u < b->box[2] && v < b->box[3]))
        return 0.0;
    f = wt_warped_filter_near(b->sc, b->x0, b->y0, u, v);
    if (fabs(f) > b->fpeak)
        b->fpeak = fabs(f);
    return f;
}

/* cos(pi w) for w in [0, 1): -sin(pi z), z = w - 1/2 in [-1/2, 1/2), by its
 * Taylor series to z^19 (error < 5e-14): the hot path of the refinement,
 * several times faster than libm's cos. */
static double cos_pi_unit(double w)
{
    double x = WT_PI * (w - 0.5), x2 = x * x, s;
    s = 1.0 / 121645100408832000.0;                 /* 1/19! */
    s = 1.0 / 355687428096000.0 - x2 * s;           /* 1/17! */
    s = 1.0 / 1307674368000.0 - x2 * s;
    s = 1.0 / 6227020800.0 - x2 * s;
    s = 1.0 / 39916800.0 - x2 * s;
    s = 1.0 / 362880.0 - x2 * s;
    s = 1.0 / 5040.0 - x2 * s;
    s = 1.0 / 120.0 - x2 * s;
    s = 1.0 / 6.0 - x2 * s;
    s = 1.0 - x2 * s;
    return -x * s;
}

/* Sum of the patches of levels >= min_level at (tx, ty), a point of the
 * closed cell (cell_x, cell_y) of side 2^min_level whose chain entry is
 * `chain`: on each level only the four corners of the point's ancestor cell
 * can be non-zero. */
static double approx_at(const wt_filter_build *b, double tx, double ty, int min_level,
                        long cell_x, long cell_y, long chain)
{
    /* grid coordinates double from one level to the next (exact: powers of
     * two), and so do the angles: cos(pi frac(2w)) = +-(2 cos^2(pi w) - 1),
     * minus when w >= 1/2. The recurrence amplifies rounding by at most 4 a
     * level, so the cosine is recomputed directly every 6 levels (error
     * below 4^6 ulp = 1e-12). */
    double sum = 0, gx = ldexp(tx, -b->root_level), gy = ldexp(ty, -b->root_level);
    double cx = 0, cy = 0, wxp = 0, wyp = 0;
    const double *amps[WT_MAX_LEVELS + 24];
    long anc_x[WT_MAX_LEVELS + 24], anc_y[WT_MAX_LEVELS + 24];
    int l, depth = b->root_level - min_level, d;
    /* the ancestors, finest first: entry d is the cell of side 2^(min_level + d) */
    for (d = 0; d <= depth; d++) {
        amps[d] = b->chain[chain].a;
        anc_x[d] = cell_x;
        anc_y[d] = cell_y;
        chain = b->chain[chain].parent;
        (void)floor_div_pow2(cell_x, 1, &cell_x);
        (void)floor_div_pow2(cell_y, 1, &cell_y);
    }
    for (l = b->root_level; l >= min_level; l--, gx *= 2.0, gy *= 2.0) {
        double fx = floor(gx), fy = floor(gy), ux = gx - fx, uy = gy - fy;
        long ax = (long)fx, ay = (long)fy;
        const double *a = amps[l - min_level];
        long ox = ax - anc_x[l - min_level], oy = ay - anc_y[l - min_level];
        double wx[2], wy[2];
        if ((b->root_level - l) % 6 == 0) {
            cx = cos_pi_unit(ux);
            cy = cos_pi_unit(uy);
        } else {
            cx = wxp < 0.5 ? 2 * cx * cx - 1 : 1 - 2 * cx * cx;
            cy = wyp < 0.5 ? 2 * cy * cy - 1 : 1 - 2 * cy * cy;
        }
        wxp = ux;
        wyp = uy;
        /* rho(w) = (1 + cos(pi w)) / 2 and rho(w - 1) = (1 - cos(pi w)) / 2 */
        wx[0] = 0.5 * (1.0 + cx);
        wx[1] = 0.5 * (1.0 - cx);
        wy[0] = 0.5 * (1.0 + cy);
        wy[1] = 0.5 * (1.0 - cy);
        /* On the cell's far edges floor() picks the next grid cell (ox or oy
         * = 1): its near corner is the ancestor's far one, and its far
         * corners carry zero weight (rho(-1) = 0). Zero-weight terms add
         * exact zeros, so no test is needed per corner. */
        if (ox) {
            wx[1] = wx[0];
            wx[0] = 0.0;
        }
        if (oy) {
            wy[1] = wy[0];
            wy[0] = 0.0;
        }
        sum += a[0] * wx[0] * wy[0];
        sum += a[1] * wx[1] * wy[0];
        sum += a[2] * wx[0] * wy[1];
        sum += a[3] * wx[1] * wy[1];
    }
    return sum;
}

static wt_status push_cell(long **arr, size_t *n, size_t *cap, long ax, long ay, long chain)
{
    if (grow((void **)arr, cap, 3 * (*n + 1), sizeof **arr) != WT_OK)
        return WT_ERR_OUT_OF_MEMORY;
    (*arr)[3 * *n] = ax;
    (*arr)[3 * *n + 1] = ay;
    (*arr)[3 * *n + 2] = chain;
    (*n)++;
    return WT_OK;
}

/* A chain entry for the cell (ax, ay) of side 2^l: its corners' level-l
 * amplitudes, looked up once here. *out receives its index. */
static wt_status push_chain(wt_filter_build *b, int l, long ax, long ay, long parent, long *out)
{
    int i;
    if (grow((void **)&b->chain, &b->cap_chain, b->nchain + 1, sizeof *b->chain) != WT_OK)
        return WT_ERR_OUT_OF_MEMORY;
    for (i = 0; i < 4; i++) {
        long vi = find_vertex(b, l, ax + (i & 1), ay + (i >> 1));
        b->chain[b->nchain].a[i] = vi >= 0 ? b->verts[vi].amp : 0.0;
    }
    b->chain[b->nchain].parent = parent;
    *out = (long)b->nchain++;
    return WT_OK;
}

/* New vertex at level l (grid units) unless present, with amplitude
 * f - a: F there minus the approximation of the levels above l. */
static wt_status new_vertex(wt_filter_build *b, int l, long ax, long ay, double f, double a)
{
    if (find_vertex(b, l, ax, ay) >= 0)
        return WT_OK;
    return add_vertex(b, l, ax, ay, f - a);
}

static void place_seeds(wt_filter_build *b)
{
    double r = b->sc->filter_half_side, pos[SEED_GRID][SEED_GRID][2];
    int ok[SEED_GRID][SEED_GRID], i, k;
    b->nseeds = 0;
    for (k = 0; k < SEED_GRID; k++)
        for (i = 0; i < SEED_GRID; i++) {
            double dx = r * (2.0 * i / (SEED_GRID - 1) - 1.0);
            double dy = r * (2.0 * k / (SEED_GRID - 1) - 1.0), u = 0, v = 0;
            ok[k][i] = wt_prefilter_eval(&b->sc->filter, dx, dy) != 0.0 &&
                       wt_map_inverse(&b->sc->map, b->x0 + dx, b->y0 + dy, &u, &v);
            pos[k][i][0] = u - 0.5;
            pos[k][i][1] = v - 0.5;
        }
    for (k = 0; k < SEED_GRID; k++)
        for (i = 0; i < SEED_GRID; i++) {
            double res = HUGE_VAL;
            int n;
            static const int nb[4][2] = { { 1, 0 }, { -1, 0 }, { 0, 1 }, { 0, -1 } };
            if (!ok[k][i])
                continue;
            for (n = 0; n < 4; n++) {
                int ii = i + nb[n][0], kk = k + nb[n][1];
                if (ii < 0 || kk < 0 || ii >= SEED_GRID || kk >= SEED_GRID || !ok[kk][ii])
                    continue;
                res = fmin(res, fmax(fabs(pos[kk][ii][0] - pos[k][i][0]),
                                     fabs(pos[kk][ii][1] - pos[k][i][1])));
            }
            b->seed_t[b->nseeds][0] = pos[k][i][0];
            b->seed_t[b->nseeds][1] = pos[k][i][1];
            b->seed_res[b->nseeds] = res;
            b->nseeds++;
        }
}

/* Does the cell [x0, x0 + side) x [y0, y0 + side) hold a seed finer than it? */
static int cell_needs_seed_refinement(const wt_filter_build *b, double x0, double y0,
                                      double side)
{
    int s;
    for (s = 0; s < b->nseeds; s++)
        if (side > b->seed_res[s] && b->seed_t[s][0] >= x0 && b->seed_t[s][0] < x0 + side &&
            b->seed_t[s][1] >= y0 && b->seed_t[s][1] < y0 + side)
            return 1;
    return 0;
}

static wt_status refine(wt_filter_build *b, const wt_footprint *fp, const wt_warp_params *p,
                        double near_integral, int *depth_reached)
{
    double t0x = fp->u0 - 0.5, t0y = fp->v0 - 0.5, t1x = fp->u1 - 0.5, t1y = fp->v1 - 0.5;
    double extent = fmax(t1x - t0x, t1y - t0y), sp;
    long ax0, ax1, ay0, ay1, ax, ay;
    int depth, max_depth = p->max_depth;
    wt_status st;
    double uc, vc;

    /* A box beyond WT_MAX_TEXEL_COORD (1e108 texels out, a fuzz input: its
     * cell indices overflow long) gets no patch: an empty filter, as the
     * interp method leaves its lattice there. */
    if (!(fabs(t0x) < WT_MAX_TEXEL_COORD && fabs(t1x) < WT_MAX_TEXEL_COORD &&
          fabs(t0y) < WT_MAX_TEXEL_COORD && fabs(t1y) < WT_MAX_TEXEL_COORD))
        return WT_OK;
    if (!(extent > 0))
        extent = ldexp(1.0, WT_RHO_MIN_LEVEL + max_depth);
    b->root_level = (int)ceil(log2(extent));
    if (b->root_level - max_depth < WT_RHO_MIN_LEVEL)
        b->root_level = WT_RHO_MIN_LEVEL + max_depth;
    sp = ldexp(1.0, b->root_level);
    ax0 = (long)floor(t0x / sp);
    ax1 = (long)ceil(t1x / sp);
    ay0 = (long)floor(t0y / sp);
    ay1 = (long)ceil(t1y / sp);
    if (ax1 == ax0) ax1++;
    if (ay1 == ay0) ay1++;
    place_seeds(b);
    /* the peak estimate starts from F at the preimage of the pixel centre */
    if (wt_map_inverse(&b->sc->map, b->x0, b->y0, &uc, &vc))
        (void)eval_f(b, uc - 0.5, vc - 0.5);
    for (ay = ay0; ay <= ay1; ay++)
        for (ax = ax0; ax <= ax1; ax++)
            if ((st = add_vertex(b, b->root_level, ax, ay,
                                 eval_f(b, ldexp((double)ax, b->root_level),
                                        ldexp((double)ay, b->root_level)))) != WT_OK)
                return st;
    b->ncells = 0;
    b->nchain = 0;
    for (ay = ay0; ay < ay1; ay++)
        for (ax = ax0; ax < ax1; ax++) {
            long ch;
            if ((st = push_chain(b, b->root_level, ax, ay, -1, &ch)) != WT_OK ||
                (st = push_cell(&b->cells, &b->ncells, &b->cap_cells, ax, ay, ch)) != WT_OK)
                return st;
        }

    for (depth = 0; depth < max_depth && b->ncells > 0; depth++) {
        int l = b->root_level - depth;     /* cells of side 2^l; new vertices at l - 1 */
        double side = ldexp(1.0, l);
        size_t c;
        b->nnext = 0;
        for (c = 0; c < b->ncells; c++) {
            long cx = b->cells[3 * c], cy = b->cells[3 * c + 1], chain = b->cells[3 * c + 2];
            double x0c = (double)cx * side, y0c = (double)cy * side, err = 0;
            static const double probe[9][2] = { { .5, .5 }, { .5, 0 }, { .5, 1 }, { 0, .5 },
                                                { 1, .5 }, { .25, .25 }, { .75, .25 },
                                                { .25, .75 }, { .75, .75 } };
            double fv[9], av[9];
            int k, must;
            for (k = 0; k < 9; k++) {
                double tx = x0c + probe[k][0] * side, ty = y0c + probe[k][1] * side;
                fv[k] = eval_f(b, tx, ty);
                av[k] = approx_at(b, tx, ty, l, cx, cy, chain);
                if (fabs(fv[k] - av[k]) > err) err = fabs(fv[k] - av[k]);
            }
            must = (depth < MIN_DEPTH && x0c < t1x && x0c + side > t0x && y0c < t1y &&
                    y0c + side > t0y) ||
                   cell_needs_seed_refinement(b, x0c, y0c, side);
            /* the cell's share of the error of the filter's integral */
            if (!(must || err * side * side > p->refine_tol * near_integral))
                continue;
            if (b->nverts + 5 > MAX_VERTICES)
                break;
            /* centre and edge midpoints, in level l - 1 grid units */
            /* probes 0..4 are exactly these points, and their approximation
             * used the levels above l - 1: reuse both */
            if ((st = new_vertex(b, l - 1, 2 * cx + 1, 2 * cy + 1, fv[0], av[0])) != WT_OK ||
                (st = new_vertex(b, l - 1, 2 * cx + 1, 2 * cy, fv[1], av[1])) != WT_OK ||
                (st = new_vertex(b, l - 1, 2 * cx + 1, 2 * cy + 2, fv[2], av[2])) != WT_OK ||
                (st = new_vertex(b, l - 1, 2 * cx, 2 * cy + 1, fv[3], av[3])) != WT_OK ||
                (st = new_vertex(b, l - 1, 2 * cx + 2, 2 * cy + 1, fv[4], av[4])) != WT_OK)
                return st;
            for (k = 0; k < 4; k++) {
                long ch, kx = 2 * cx + (k & 1), ky = 2 * cy + (k >> 1);
                if ((st = push_chain(b, l - 1, kx, ky, chain, &ch)) != WT_OK ||
                    (st = push_cell(&b->next_cells, &b->nnext, &b->cap_next, kx, ky, ch)) !=
                        WT_OK)
                    return st;
            }
        }
        {   /* the refined cells' children are the next level's candidates */
            long *t = b->cells;
            size_t tc = b->cap_cells;
            b->cells = b->next_cells;
            b->cap_cells = b->cap_next;
            b->ncells = b->nnext;
            b->next_cells = t;
            b->cap_next = tc;
        }
        *depth_reached = depth + 1;
    }
    return WT_OK;
}

/* ---- windows */
static void win_reset(window *w)
{
    w->nx = w->ny = 0;
}

/* Grows w's box to hold [x0, x1] x [y0, y1] (inclusive); data allocated later. */
static void win_include(window *w, long x0, long x1, long y0, long y1)
{
    if (w->nx == 0) {
        w->k0x = x0;
        w->k0y = y0;
        w->nx = x1 - x0 + 1;
        w->ny = y1 - y0 + 1;
        return;
    }
    if (x0 < w->k0x) { w->nx += w->k0x - x0; w->k0x = x0; }
    if (y0 < w->k0y) { w->ny += w->k0y - y0; w->k0y = y0; }
    if (x1 >= w->k0x + w->nx) w->nx = x1 - w->k0x + 1;
    if (y1 >= w->k0y + w->ny) w->ny = y1 - w->k0y + 1;
}

/* A window holds at most 2^24 coefficients (128 MB): beyond, the pixel is
 * refused (WT_ERR_SIZE), as the direct methods refuse more than 2^32
 * texels, rather than allocating 64 GB (a fuzz input: a 1 x 1 clamp
 * texture under a homography of entries 1e-313 to 1e305). */
#define WINDOW_MAX_COEFS (1L << 24)

static wt_status win_alloc(window *w)
{
    size_t n;
    if (w->nx > WINDOW_MAX_COEFS || w->ny > WINDOW_MAX_COEFS || w->nx * w->ny > WINDOW_MAX_COEFS)
        return WT_ERR_SIZE;
    n = (size_t)(w->nx * w->ny);
    if (n == 0)
        return WT_OK;
    if (grow((void **)&w->v, &w->cap, n, sizeof *w->v) != WT_OK)
        return WT_ERR_OUT_OF_MEMORY;
    memset(w->v, 0, n * sizeof *w->v);
    return WT_OK;
}

/* Where a vertex's patch lands: its level, 1-D table and index offsets. */
typedef struct patch_place {
    int j;
    const wt_rho_table *tx, *ty;
    long offx, offy;
    double scale;
} patch_place;

static int place_patch(wt_rho_tables *tables, int q, const vertex *v, patch_place *pp)
{
    if (v->level >= q) {
        pp->j = v->level - q;
        pp->tx = pp->ty = wt_rho_table_get(tables, q, 0);
        pp->offx = v->ax * (1L << q);
        pp->offy = v->ay * (1L << q);
        pp->scale = ldexp(1.0, pp->j);   /* 2^(j/2) per axis */
    } else if (v->level >= 0) {
        pp->j = 0;
        pp->tx = pp->ty = wt_rho_table_get(tables, v->level, 0);
        pp->offx = v->ax * (1L << v->level);
        pp->offy = v->ay * (1L << v->level);
        pp->scale = 1.0;
    } else {
        long bx, by;
        unsigned rx = (unsigned)floor_div_pow2(v->ax, -v->level, &bx);
        unsigned ry = (unsigned)floor_div_pow2(v->ay, -v->level, &by);
        pp->j = 0;
        pp->tx = wt_rho_table_get(tables, v->level, rx);
        pp->ty = wt_rho_table_get(tables, v->level, ry);
        pp->offx = bx;
        pp->offy = by;
        pp->scale = 1.0;
    }
    return pp->tx && pp->ty;
}

static wt_status scratch(wt_filter_build *b, size_t n)
{
    return grow((void **)&b->scratch, &b->scratch_cap, n, sizeof *b->scratch);
}

/* One analysis step of window `in` (level j): low-low added into `out_s`
 * (level j + 1, box already covering it), v/h/d written to the detail
 * windows. a[m] = sum_n h[n] c[2m + n], d[m] = sum_n g[n] c[2m + n]. */
static void analysis_range(long k0, long n, long *m0, long *mn)
{
    long lo = k0 - 5, hi = k0 + n - 1;
    *m0 = (lo >= 0) ? (lo + 1) / 2 : -((-lo) / 2);   /* ceil(lo / 2) */
    *mn = ((hi >= 0) ? hi / 2 : -((-hi + 1) / 2)) - *m0 + 1;  /* floor(hi / 2) */
}

static wt_status analyse(wt_filter_build *b, const window *in, window *out_s, window *dv,
                         window *dh, window *dd)
{
    long m0x, mnx, m0y, mny, x, y, m;
    double *lo, *hi;
    int n;
    wt_status st;
    analysis_range(in->k0x, in->nx, &m0x, &mnx);
    analysis_range(in->k0y, in->ny, &m0y, &mny);
    if ((st = scratch(b, (size_t)(2 * mnx * in->ny))) != WT_OK)
        return st;
    lo = b->scratch;
    hi = b->scratch + mnx * in->ny;
    for (y = 0; y < in->ny; y++) {          /* rows: along x */
        const double *row = in->v + y * in->nx;
        for (m = 0; m < mnx; m++) {
            double a = 0, d = 0;
            long base = 2 * (m0x + m) - in->k0x;
            for (n = 0; n < 6; n++) {
                long i = base + n;
                if (i >= 0 && i < in->nx) {
                    a += wt_d6_h[n] * row[i];
                    d += wt_d6_g[n] * row[i];
                }
            }
            lo[y * mnx + m] = a;
            hi[y * mnx + m] = d;
        }
    }
    dv->k0x = dh->k0x = dd->k0x = m0x;
    dv->k0y = dh->k0y = dd->k0y = m0y;
    dv->nx = dh->nx = dd->nx = mnx;
    dv->ny = dh->ny = dd->ny = mny;
    if ((st = win_alloc(dv)) != WT_OK || (st = win_alloc(dh)) != WT_OK ||
        (st = win_alloc(dd)) != WT_OK)
        return st;
    for (m = 0; m < mny; m++) {             /* columns: along y */
        long base = 2 * (m0y + m) - in->k0y;
        double *os = out_s->v + (m0y + m - out_s->k0y) * out_s->nx + (m0x - out_s->k0x);
        for (x = 0; x < mnx; x++) {
            double ll = 0, lh = 0, hl = 0, hh = 0;
            for (n = 0; n < 6; n++) {
                long i = base + n;
                if (i >= 0 && i < in->ny) {
                    ll += wt_d6_h[n] * lo[i * mnx + x];
                    lh += wt_d6_g[n] * lo[i * mnx + x];
                    hl += wt_d6_h[n] * hi[i * mnx + x];
                    hh += wt_d6_g[n] * hi[i * mnx + x];
                }
            }
            os[x] += ll;
            dh->v[m * mnx + x] = lh;   /* phi(x) psi(y) */
            dv->v[m * mnx + x] = hl;   /* psi(x) phi(y) */
            dd->v[m * mnx + x] = hh;
        }
    }
    return WT_OK;
}

/* One synthesis step: c_{j-1}[2k + n] += h[n] c_j[k], into `out` (covering it). */
static wt_status synthesise(wt_filter_build *b, const window *in, window *out)
{
    long nx2 = 2 * in->nx + 4, x, y, k;
    double *tmp;
    int n;
    wt_status st;
    if ((st = scratch(b, (size_t)(nx2 * in->ny))) != WT_OK)
        return st;
    tmp = b->scratch;
    memset(tmp, 0, (size_t)(nx2 * in->ny) * sizeof *tmp);
    for (y = 0; y < in->ny; y++)
        for (k = 0; k < in->nx; k++)
            for (n = 0; n < 6; n++)
                tmp[y * nx2 + 2 * k + n] += wt_d6_h[n] * in->v[y * in->nx + k];
    for (y = 0; y < in->ny; y++)
        for (n = 0; n < 6; n++) {
            long oy = 2 * (in->k0y + y) + n - out->k0y;
            double *orow = out->v + oy * out->nx + (2 * in->k0x - out->k0x);
            for (x = 0; x < nx2; x++)
                orow[x] += wt_d6_h[n] * tmp[y * nx2 + x];
        }
    return WT_OK;
}

/* Folds window w onto the level's periodic grid (pw x ph: the texture's
 * index periods of that level) and stores entries
 * with |value| > thr as a CRS matrix with wrapped, sorted rows and columns. */
static wt_status fold_to_crs(wt_filter_build *b, const window *w, long pw, long ph, double thr,
                             wt_crs *out)
{
    long fx = w->nx < pw ? w->nx : pw, fy = w->ny < ph ? w->ny : ph, x, y;
    long rot_x, rot_y, r, i;
    double *f;
    int32_t nnz = 0, e = 0;
    wt_status st;
    memset(out, 0, sizeof *out);
    out->rows = (int32_t)ph;
    out->cols = (int32_t)pw;
    out->channels = 1;
    out->end_row = -1;
    if (w->nx == 0)
        return (out->row_ptr = calloc(1, sizeof *out->row_ptr)) ? WT_OK : WT_ERR_OUT_OF_MEMORY;
    if ((st = scratch(b, (size_t)(fx * fy))) != WT_OK)
        return st;
    f = b->scratch;
    memset(f, 0, (size_t)(fx * fy) * sizeof *f);
    {   /* wrapped indices advance with the loop: no division per element */
        long yi = 0, xi;
        for (y = 0; y < w->ny; y++) {
            double *frow = f + yi * fx;
            const double *src = w->v + y * w->nx;
            for (x = 0, xi = 0; x < w->nx; x++) {
                frow[xi] += src[x];
                if (++xi == fx)
                    xi = 0;
            }
            if (++yi == fy)
                yi = 0;
        }
    }
    /* folded index i holds wrapped index (k0 + i) mod period; the smallest
     * wrapped index sits at i = (-k0) mod period when that is < f, else 0 */
    rot_x = ((-w->k0x) % pw + pw) % pw;
    if (rot_x >= fx) rot_x = 0;
    rot_y = ((-w->k0y) % ph + ph) % ph;
    if (rot_y >= fy) rot_y = 0;
    for (i = 0; i < fx * fy; i++)
        nnz += fabs(f[i]) > thr;
    if (nnz == 0)
        return (out->row_ptr = calloc(1, sizeof *out->row_ptr)) ? WT_OK : WT_ERR_OUT_OF_MEMORY;
    out->col_ind = malloc((size_t)nnz * sizeof *out->col_ind);
    out->vals = malloc((size_t)nnz * sizeof *out->vals);
    out->row_ptr = malloc((size_t)(ph + 1) * sizeof *out->row_ptr);
    if (!out->col_ind || !out->vals || !out->row_ptr) {
        wt_crs_free(out);
        return WT_ERR_OUT_OF_MEMORY;
    }
    out->nnz = nnz;
    {
        int32_t first = -1, last = -1;
        for (r = 0; r < fy; r++) {
            long iy = (rot_y + r) % fy;
            long row = ((w->k0y + iy) % ph + ph) % ph;
            const double *fr = f + iy * fx;
            int32_t begin = e;
            long ix = rot_x, col = ((w->k0x + ix) % pw + pw) % pw;
            for (i = 0; i < fx; i++) {
                if (fabs(fr[ix]) > thr) {
                    out->col_ind[e] = (int32_t)col;
                    out->vals[e] = (float)fr[ix];
                    e++;
                }
                /* next folded index, and its wrapped column (recomputed
                 * where the folded index wraps) */
                if (++ix == fx) {
                    ix = 0;
                    col = ((w->k0x + ix) % pw + pw) % pw;
                } else if (++col == pw) {
                    col = 0;
                }
            }
            if (e > begin) {
                if (first < 0) {
                    first = (int32_t)row;
                    out->row_ptr[0] = begin;
                }
                /* rows between last and row are empty */
                while (last >= 0 && last < row - 1) {
                    last++;
                    out->row_ptr[last - first] = begin;
                }
                out->row_ptr[row - first] = begin;
                last = (int32_t)row;
            }
        }
        out->start_row = first;
        out->end_row = last;
        out->row_ptr[last - first + 1] = e;
    }
    return WT_OK;
}

wt_status wt_filter_build_run(wt_filter_build *b, const wt_scene *sc, wt_rho_tables *tables,
                              const wt_footprint *fp, double x0, double y0,
                              double near_integral, wt_filter_rep *rep, int *depth_reached)
{
    const wt_warp_params *p = &sc->params;
    int L = sc->tex.levels, q = p->patch_levels, j, jtop = -1, jmin = LEVEL_SPAN, k;
    size_t i;
    wt_status st;
    double thr, maxabs = 0;

    b->sc = sc;
    b->x0 = x0;
    b->y0 = y0;
    b->bounded = wt_texture_model_box(&sc->tex, b->box);
    b->nverts = 0;
    b->fpeak = 0;
    if (++b->stamp == 0) {   /* stamps wrapped: clear once */
        memset(b->slot_stamp, 0, b->hash_cap * sizeof *b->slot_stamp);
        b->stamp = 1;
    }
    *depth_reached = 0;
    if ((st = refine(b, fp, p, near_integral, depth_reached)) != WT_OK)
        return st;

    for (j = 0; j < LEVEL_SPAN; j++)
        win_reset(&b->s[j]);
    for (j = 0; j <= WT_MAX_LEVELS; j++)
        for (k = 0; k < 4; k++)
            win_reset(&b->d[j][k]);
    /* boxes of each level's own patches */
    for (i = 0; i < b->nverts; i++) {
        patch_place pp;
        if (b->verts[i].amp == 0.0)
            continue;
        if (!place_patch(tables, q, &b->verts[i], &pp))
            return WT_ERR_OUT_OF_MEMORY;
        if (pp.j >= LEVEL_SPAN)
            continue;   /* beyond any texture: cannot happen with the horizon rule */
        win_include(&b->s[pp.j], pp.offx + pp.tx->m0, pp.offx + pp.tx->m0 + pp.tx->n - 1,
                    pp.offy + pp.ty->m0, pp.offy + pp.ty->m0 + pp.ty->n - 1);
        if (pp.j > jtop) jtop = pp.j;
        if (pp.j < jmin) jmin = pp.j;
    }
    rep->levels = L;
    rep->patches = b->nverts;
    if (jtop < 0) {
        jmin = jtop = L;   /* an empty filter: no coefficient anywhere */
    }
    /* coarse levels synthesise down to L: box of level j-1 covers 2 box_j + 5 */
    for (j = jtop; j > L; j--)
        if (b->s[j].nx)
            win_include(&b->s[j - 1], 2 * b->s[j].k0x, 2 * (b->s[j].k0x + b->s[j].nx - 1) + 5,
                        2 * b->s[j].k0y, 2 * (b->s[j].k0y + b->s[j].ny - 1) + 5);
    /* fine levels analyse up to L */
    for (j = jmin; j < L; j++)
        if (b->s[j].nx) {
            long m0x, mnx, m0y, mny;
            analysis_range(b->s[j].k0x, b->s[j].nx, &m0x, &mnx);
            analysis_range(b->s[j].k0y, b->s[j].ny, &m0y, &mny);
            win_include(&b->s[j + 1], m0x, m0x + mnx - 1, m0y, m0y + mny - 1);
        }
    for (j = 0; j < LEVEL_SPAN; j++)
        if ((st = win_alloc(&b->s[j])) != WT_OK)
            return st;
    /* add every patch: an outer product of two reindexed 1-D tables */
    for (i = 0; i < b->nverts; i++) {
        patch_place pp;
        window *w;
        int mx, my;
        double a = b->verts[i].amp;
        if (a == 0.0 || !place_patch(tables, q, &b->verts[i], &pp) || pp.j >= LEVEL_SPAN)
            continue;
        w = &b->s[pp.j];
        a *= pp.scale;
        for (my = 0; my < pp.ty->n; my++) {
            double ay = a * pp.ty->c[my];
            double *row = w->v + (pp.offy + pp.ty->m0 + my - w->k0y) * w->nx +
                          (pp.offx + pp.tx->m0 - w->k0x);
            if (ay == 0.0)
                continue;
            for (mx = 0; mx < pp.tx->n; mx++)
                row[mx] += ay * pp.tx->c[mx];
        }
    }
    for (j = jtop; j > L; j--)
        if (b->s[j].nx && (st = synthesise(b, &b->s[j], &b->s[j - 1])) != WT_OK)
            return st;
    for (j = jmin; j < L; j++)
        if (b->s[j].nx &&
            (st = analyse(b, &b->s[j], &b->s[j + 1], &b->d[j + 1][WT_SUBBAND_V],
                          &b->d[j + 1][WT_SUBBAND_H], &b->d[j + 1][WT_SUBBAND_D])) != WT_OK)
            return st;

    /* threshold relative to the largest coefficient of any band */
    for (j = 1; j <= L; j++)
        for (k = 1; k < 4; k++) {
            const window *w = &b->d[j][k];
            long n = w->nx * w->ny, e;
            for (e = 0; e < n; e++)
                if (fabs(w->v[e]) > maxabs) maxabs = fabs(w->v[e]);
        }
    {
        const window *w = &b->s[L];
        long n = w->nx * w->ny, e;
        for (e = 0; e < n; e++)
            if (fabs(w->v[e]) > maxabs) maxabs = fabs(w->v[e]);
    }
    thr = p->filter_threshold * maxabs;

    rep->coefficients = 0;
    for (j = 0; j <= L; j++)
        for (k = 0; k < 4; k++) {
            const window *w;
            if (k == WT_SUBBAND_S ? j != L : j == 0)
                continue;
            w = k == WT_SUBBAND_S ? &b->s[L] : &b->d[j][k];
            wt_crs_free(&rep->bands[j][k]);
            if ((st = fold_to_crs(b, w, (long)sc->tex.level_w[j], (long)sc->tex.level_h[j], thr,
                                  &rep->bands[j][k])) != WT_OK)
                return st;
            rep->coefficients += (size_t)rep->bands[j][k].nnz;
        }
    /* <1, Phi_{L,k}> = 2^L: the represented integral, from the stored s */
    {
        const wt_crs *s = &rep->bands[L][WT_SUBBAND_S];
        double sum = 0;
        int32_t e;
        for (e = 0; e < s->nnz; e++)
            sum += s->vals[e];
        rep->integral = ldexp(sum, L);
    }
    return WT_OK;
}
