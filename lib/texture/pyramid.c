/* The interp method's texture pyramid (lib/texture/pyramid.h states the formulas). */
#include "texture/pyramid.h"
#include "common/d6.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

/* Autocorrelation of the D6 lowpass filter (Deslauriers-Dubuc, 6 points). */
const double wt_dd6_mask[11] = { 3.0 / 256, 0, -25.0 / 256, 0, 150.0 / 256, 1.0,
                                 150.0 / 256, 0, -25.0 / 256, 0, 3.0 / 256 };

/* beta solves beta(n) = (1/sqrt 2) sum_{k,m} h_k a_m beta(2n + k - m), the
 * two-scale relations of phi and Phi put into the integral, with
 * sum_n beta(n) = integral phi = 1. A 14 x 14 linear system, solved once. */
static double beta_table[WT_BETA_TAPS];
static pthread_once_t beta_once = PTHREAD_ONCE_INIT;

static void beta_solve(double *beta)
{
    enum { N = WT_BETA_TAPS };
    static const double h[6] = { WT_D6_H0, WT_D6_H1, WT_D6_H2, WT_D6_H3, WT_D6_H4, WT_D6_H5 };
    double m[N][N + 1];
    int r, c, k, i;
    memset(m, 0, sizeof m);
    for (r = 0; r < N; r++) {
        int n = r + WT_BETA_MIN;
        for (k = 0; k < 6; k++)
            for (i = -5; i <= 5; i++) {
                int l = 2 * n + k - i - WT_BETA_MIN;
                if (l >= 0 && l < N)
                    m[r][l] += h[k] * wt_dd6_mask[i + 5] / sqrt(2.0);
            }
        m[r][r] -= 1.0;
    }
    /* The system is singular (an eigenvector); replace its last row by the
     * normalisation. */
    for (c = 0; c < N; c++)
        m[N - 1][c] = 1.0;
    m[N - 1][N] = 1.0;
    for (c = 0; c < N; c++) {
        int piv = c;
        for (r = c + 1; r < N; r++)
            if (fabs(m[r][c]) > fabs(m[piv][c]))
                piv = r;
        if (piv != c)
            for (k = 0; k <= N; k++) {
                double t = m[c][k];
                m[c][k] = m[piv][k];
                m[piv][k] = t;
            }
        for (r = 0; r < N; r++) {
            double f;
            if (r == c || m[r][c] == 0)
                continue;
            f = m[r][c] / m[c][c];
            for (k = c; k <= N; k++)
                m[r][k] -= f * m[c][k];
        }
    }
    for (r = 0; r < N; r++)
        beta[r] = m[r][N] / m[r][r];
}

static void beta_build(void)
{
    beta_solve(beta_table);
}

const double *wt_d6_beta(void)
{
    /* Built once, by whichever thread asks first: two textures may build
     * D6-model pyramids at once, each under its own lock only. */
    pthread_once(&beta_once, beta_build);
    return beta_table;
}

static int64_t gcd64(int64_t a, int64_t b)
{
    while (b) {
        int64_t t = a % b;
        a = b;
        b = t;
    }
    return a;
}

/* Axis of level j: periodic of period W, or bounded over a side of W texels. */
static void axis_init(wt_pyr_axis *a, int bounded, int64_t w, int j)
{
    memset(a, 0, sizeof *a);
    a->bounded = bounded;
    if (bounded) {
        /* Lattice points 2^j k inside [0, w - 1], plus the margins. */
        int64_t inside = j >= 62 ? 1 : (w - 1) / ((int64_t)1 << j) + 1;
        a->first = -WT_PYRAMID_MARGIN;
        a->n = inside + 2 * WT_PYRAMID_MARGIN;
    } else {
        int64_t t = 1 % w, s;
        int i;
        for (i = 0; i < j; i++)
            t = (2 * t) % w;
        s = gcd64(w, t == 0 ? w : t);
        /* gcd(W, 2^j) = gcd(W, 2^j mod W) (t = 0 means 2^j is a multiple of W). */
        a->period = w;
        a->t = t;
        a->stride = s;
        a->n = w / s;
    }
}

/* One 1-D pass of the recurrence along an axis: dst (level j + 1 entries of
 * axis B) from src (level j entries of axis A), `count` independent lines
 * of `nc` channels; src line l entry e is src[(l * sl + e * se) * nc], dst
 * likewise. `outside` is the value of a bounded border axis beyond its
 * entries (clamp: NULL). */
static void pass(const wt_pyr_axis *A, const wt_pyr_axis *B, int j, const double *src,
                 size_t sl, size_t se, double *dst, size_t dl, size_t de, size_t count, int nc,
                 const double *outside)
{
    size_t l;
    int64_t e;
    for (e = 0; e < B->n; e++) {
        int64_t src_e[11];
        int n;
        /* The level j + 1 lattice index of entry e, then its taps 2k + n. */
        if (B->bounded) {
            int64_t k = e + B->first;
            for (n = -5; n <= 5; n += 1)
                src_e[n + 5] = wt_pyr_entry(A, 2 * k + n, outside == NULL);
        } else {
            /* Periodic: entry e is position P = e * s' (mod W); the taps sit at
             * positions P + n 2^j, i.e. level j entry (P + n t_j mod W) / s_j. */
            int64_t P = e * B->stride, W = A->period;
            for (n = -5; n <= 5; n++) {
                int64_t pos = (P + (n < 0 ? W - ((-n) * A->t) % W : (n * A->t) % W)) % W;
                src_e[n + 5] = pos / A->stride;
            }
        }
        (void)j;
        for (l = 0; l < count; l++) {
            double acc[4] = { 0, 0, 0, 0 };
            int c;
            for (n = 0; n < 11; n++) {
                double w = wt_dd6_mask[n] * 0.5;
                const double *s;
                if (w == 0)
                    continue;
                if (src_e[n] < 0) {
                    for (c = 0; c < nc; c++)
                        acc[c] += w * outside[c];
                    continue;
                }
                s = src + (l * sl + (size_t)src_e[n] * se) * (size_t)nc;
                for (c = 0; c < nc; c++)
                    acc[c] += w * s[c];
            }
            for (c = 0; c < nc; c++)
                dst[(l * dl + (size_t)e * de) * (size_t)nc + (size_t)c] = acc[c];
        }
    }
}

static wt_status build_level(wt_pyramid *p, int j)
{
    const wt_pyr_level *a = &p->lv[j];
    wt_pyr_level *b = &p->lv[j + 1];
    const int nc = p->channels, bounded = p->wrap == WT_WRAP_CLAMP || p->wrap == WT_WRAP_BORDER;
    const double *outside = p->wrap == WT_WRAP_BORDER ? p->border : NULL;
    int64_t W = a->x.bounded ? 0 : a->x.period, H = a->y.bounded ? 0 : a->y.period;
    double *mid;
    if (bounded) {
        /* The side in texels is recovered from level 0's entry count. */
        W = p->lv[0].x.n - 2 * WT_PYRAMID_MARGIN;
        H = p->lv[0].y.n - 2 * WT_PYRAMID_MARGIN;
    }
    axis_init(&b->x, bounded, W, j + 1);
    axis_init(&b->y, bounded, H, j + 1);
    mid = malloc((size_t)a->y.n * (size_t)b->x.n * (size_t)nc * sizeof *mid);
    b->g = malloc((size_t)b->y.n * (size_t)b->x.n * (size_t)nc * sizeof *b->g);
    if (!mid || !b->g) {
        free(mid);
        free(b->g);
        b->g = NULL;
        return WT_ERR_OUT_OF_MEMORY;
    }
    /* Rows: each of a's rows, x from level j to j + 1. */
    pass(&a->x, &b->x, j, a->g, (size_t)a->x.n, 1, mid, (size_t)b->x.n, 1, (size_t)a->y.n, nc,
         outside);
    /* Columns: each of mid's columns, y from level j to j + 1. */
    pass(&a->y, &b->y, j, mid, 1, (size_t)b->x.n, b->g, 1, (size_t)b->x.n, (size_t)b->x.n, nc,
         outside);
    free(mid);
    p->bytes += (size_t)b->y.n * (size_t)b->x.n * (size_t)nc * sizeof *b->g;
    p->levels = j + 1;
    return WT_OK;
}

/* The side in texels (bounded wraps) or the period, along x or y. */
static int64_t side_of(const wt_pyramid *p, int y)
{
    const wt_pyr_axis *a = y ? &p->lv[0].y : &p->lv[0].x;
    return a->bounded ? a->n - 2 * WT_PYRAMID_MARGIN : a->period;
}

/* Level (jx, jy) from its neighbour one step finer along the longer axis. */
static wt_status build_off(wt_pyramid *p, int jx, int jy)
{
    const int nc = p->channels, bounded = p->wrap == WT_WRAP_CLAMP || p->wrap == WT_WRAP_BORDER;
    const double *outside = p->wrap == WT_WRAP_BORDER ? p->border : NULL;
    const int along_x = jx > jy;
    const wt_pyr_level *a = wt_pyramid_band(p, jx - along_x, jy - !along_x);
    wt_pyr_level *b = calloc(1, sizeof *b);
    size_t n;
    if (!b)
        return WT_ERR_OUT_OF_MEMORY;
    if (along_x) {
        axis_init(&b->x, bounded, side_of(p, 0), jx);
        b->y = a->y;
    } else {
        b->x = a->x;
        axis_init(&b->y, bounded, side_of(p, 1), jy);
    }
    n = (size_t)b->y.n * (size_t)b->x.n * (size_t)nc;
    b->g = malloc(n * sizeof *b->g);
    if (!b->g) {
        free(b);
        return WT_ERR_OUT_OF_MEMORY;
    }
    if (along_x)
        pass(&a->x, &b->x, jx - 1, a->g, (size_t)a->x.n, 1, b->g, (size_t)b->x.n, 1,
             (size_t)a->y.n, nc, outside);
    else
        pass(&a->y, &b->y, jy - 1, a->g, 1, (size_t)a->x.n, b->g, 1, (size_t)b->x.n,
             (size_t)b->x.n, nc, outside);
    p->off[jx][jy] = b;
    p->bytes += n * sizeof *b->g;
    return WT_OK;
}

wt_status wt_pyramid_require(wt_pyramid *p, int jx, int jy)
{
    const int m = jx < jy ? jx : jy;
    wt_status st;
    int k;
    if (jx < 0 || jy < 0 || jx > WT_PYRAMID_MAX_LEVELS || jy > WT_PYRAMID_MAX_LEVELS)
        return WT_ERR_INVALID_ARGUMENT;
    if ((st = wt_pyramid_extend(p, m)) != WT_OK)
        return st;
    for (k = m + 1; k <= (jx > jy ? jx : jy); k++) {
        const int kx = jx > jy ? k : m, ky = jx > jy ? m : k;
        if (!p->off[kx][ky] && (st = build_off(p, kx, ky)) != WT_OK)
            return st;
    }
    return WT_OK;
}

wt_status wt_pyramid_extend(wt_pyramid *p, int levels)
{
    wt_status st = WT_OK;
    if (levels > WT_PYRAMID_MAX_LEVELS)
        levels = WT_PYRAMID_MAX_LEVELS;
    while (p->levels < levels && st == WT_OK)
        st = build_level(p, p->levels);
    return st;
}

/* Level 0 value of the texel-centre model at texel (ix, iy) of a bounded
 * texture: clamp repeats the edge texel, border gives NULL (the colour). */
static const float *bounded_texel(const float *planes, size_t w, size_t h, wt_wrap wrap,
                                  int64_t ix, int64_t iy, size_t *index)
{
    if (wrap == WT_WRAP_BORDER && (ix < 0 || iy < 0 || ix >= (int64_t)w || iy >= (int64_t)h))
        return NULL;
    ix = ix < 0 ? 0 : ix >= (int64_t)w ? (int64_t)w - 1 : ix;
    iy = iy < 0 ? 0 : iy >= (int64_t)h ? (int64_t)h - 1 : iy;
    *index = (size_t)iy * w + (size_t)ix;
    return planes;
}

wt_status wt_pyramid_create(wt_texel_model model, wt_wrap wrap, const float *planes, size_t pw,
                            size_t ph, int channels, const float border[4], wt_pyramid **out)
{
    wt_pyramid *p;
    wt_pyr_level *l0;
    const size_t plane = pw * ph;
    int bounded = wrap == WT_WRAP_CLAMP || wrap == WT_WRAP_BORDER, c;
    int64_t ex, ey;
    *out = NULL;
    if (model == WT_MODEL_D6 && bounded)
        return WT_ERR_INVALID_ARGUMENT;
    p = calloc(1, sizeof *p);
    if (!p)
        return WT_ERR_OUT_OF_MEMORY;
    p->model = model;
    p->wrap = wrap == WT_WRAP_MIRROR ? WT_WRAP_PERIODIC : wrap;
    p->channels = channels;
    for (c = 0; c < 4; c++)
        p->border[c] = border ? (double)border[c] : 0.0;
    l0 = &p->lv[0];
    axis_init(&l0->x, bounded, (int64_t)pw, 0);
    axis_init(&l0->y, bounded, (int64_t)ph, 0);
    l0->g = malloc((size_t)l0->x.n * (size_t)l0->y.n * (size_t)channels * sizeof *l0->g);
    if (!l0->g) {
        free(p);
        return WT_ERR_OUT_OF_MEMORY;
    }
    p->bytes = (size_t)l0->x.n * (size_t)l0->y.n * (size_t)channels * sizeof *l0->g;
    for (ey = 0; ey < l0->y.n; ey++)
        for (ex = 0; ex < l0->x.n; ex++) {
            double *g = l0->g + ((size_t)ey * (size_t)l0->x.n + (size_t)ex) * (size_t)channels;
            if (bounded) {
                size_t idx = 0;
                const float *src = bounded_texel(planes, pw, ph, wrap, ex + l0->x.first,
                                                 ey + l0->y.first, &idx);
                for (c = 0; c < channels; c++)
                    g[c] = src ? (double)src[(size_t)c * plane + idx] : p->border[c];
            } else if (model == WT_MODEL_TEXEL) {
                for (c = 0; c < channels; c++)
                    g[c] = planes[(size_t)c * plane + (size_t)ey * pw + (size_t)ex];
            } else {
                /* G_0[p] = sum_m beta(m) T0[p + m], separably, periodic. */
                const double *beta = wt_d6_beta();
                int mx, my;
                for (c = 0; c < channels; c++)
                    g[c] = 0;
                for (my = 0; my < WT_BETA_TAPS; my++) {
                    size_t yy = (size_t)((ey + my + WT_BETA_MIN) % (int64_t)ph + (int64_t)ph) %
                                ph;
                    for (mx = 0; mx < WT_BETA_TAPS; mx++) {
                        size_t xx = (size_t)((ex + mx + WT_BETA_MIN) % (int64_t)pw +
                                             (int64_t)pw) % pw;
                        double w = beta[mx] * beta[my];
                        for (c = 0; c < channels; c++)
                            g[c] += w * planes[(size_t)c * plane + yy * pw + xx];
                    }
                }
            }
        }
    *out = p;
    return WT_OK;
}

void wt_pyramid_free(wt_pyramid *p)
{
    int j, k;
    if (!p)
        return;
    for (j = 0; j <= WT_PYRAMID_MAX_LEVELS; j++) {
        free(p->lv[j].g);
        for (k = 0; k <= WT_PYRAMID_MAX_LEVELS; k++)
            if (p->off[j][k]) {
                free(p->off[j][k]->g);
                free(p->off[j][k]);
            }
    }
    free(p);
}

void wt_pyramid_value(const wt_pyramid *p, int level, int64_t kx, int64_t ky, double *out)
{
    wt_pyramid_value_aniso(p, level, level, kx, ky, out);
}

void wt_pyramid_value_aniso(const wt_pyramid *p, int jx, int jy, int64_t kx, int64_t ky,
                            double *out)
{
    const wt_pyr_level *l = wt_pyramid_band(p, jx, jy);
    const int clamp = p->wrap == WT_WRAP_CLAMP;
    int64_t ex = wt_pyr_entry(&l->x, kx, clamp), ey = wt_pyr_entry(&l->y, ky, clamp);
    int c;
    if (ex < 0 || ey < 0) {
        for (c = 0; c < p->channels; c++)
            out[c] = p->border[c];
        return;
    }
    for (c = 0; c < p->channels; c++)
        out[c] = l->g[((size_t)ey * (size_t)l->x.n + (size_t)ex) * (size_t)p->channels +
                      (size_t)c];
}

/* ---- Sheared textures (lib/methods/interp_shear.c says what they are for). */

int wt_shear_index(int transposed, int s)
{
    const int m = WT_SHEAR_MAX;
    return 1 + transposed * 2 * m + (s < 0 ? s + m : s + m - 1);
}

void wt_shear_of_index(int idx, int *transposed, int *s)
{
    const int m = WT_SHEAR_MAX, r = (idx - 1) % (2 * m);
    if (idx <= 0 || idx >= WT_SHEAR_COUNT) {
        *transposed = *s = 0;
        return;
    }
    *transposed = idx - 1 >= 2 * m;
    *s = r < m ? r - m : r - m + 1;
}

/* How many periods the sheared texture's repeat spans along the sheared
 * axis: T_s(m_u, m_v + ph) = T_s(m_u + s ph, m_v), which closes after
 * pw / gcd(pw, s ph mod pw) periods. */
size_t wt_shear_period_factor(int transposed, int s, size_t pw, size_t ph)
{
    const size_t along = transposed ? ph : pw, across = transposed ? pw : ph;
    const size_t shift = (size_t)((long long)s % (long long)along + (long long)along) % along *
                         (across % along) % along;
    return along / (size_t)gcd64((int64_t)along, (int64_t)shift);
}

wt_status wt_shear_planes(int idx, const float *planes, size_t pw, size_t ph, int channels,
                          float **out, size_t *out_pw, size_t *out_ph)
{
    int transposed, s, ch;
    size_t q, w, h, x, y;
    float *p;
    wt_shear_of_index(idx, &transposed, &s);
    q = wt_shear_period_factor(transposed, s, pw, ph);
    w = transposed ? pw * q : pw;
    h = transposed ? ph : ph * q;
    *out = NULL;
    if (q > WT_SHEAR_MAX_PERIODS)
        return WT_ERR_SIZE;
    p = malloc(w * h * (size_t)channels * sizeof *p);
    if (!p)
        return WT_ERR_OUT_OF_MEMORY;
    /* T_s(m_u, m_v) = T(m_u + s m_v, m_v), T_t(m_u, m_v) = T(m_u, m_v + t m_u),
     * indices onto the period. */
    for (ch = 0; ch < channels; ch++) {
        const float *src = planes + (size_t)ch * pw * ph;
        float *dst = p + (size_t)ch * w * h;
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++) {
                long long su = (long long)x, sv = (long long)y;
                if (transposed)
                    sv += (long long)s * (long long)x;
                else
                    su += (long long)s * (long long)y;
                su = (su % (long long)pw + (long long)pw) % (long long)pw;
                sv = (sv % (long long)ph + (long long)ph) % (long long)ph;
                dst[y * w + x] = src[(size_t)sv * pw + (size_t)su];
            }
    }
    *out = p;
    *out_pw = w;
    *out_ph = h;
    return WT_OK;
}
