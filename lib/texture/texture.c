/* The sparse texture representation (paper section 4): Eq. (8) projection,
 * full periodic D6 decomposition, and one CRS matrix per level and subband.
 * The full decomposition is kept (float, one plane per channel) so
 * compression can always be redone from it.
 *
 * Sizes whose sides halve evenly at every level are decomposed in place in
 * the Mallat layout of one pw x ph plane. Any other size gets the same
 * number of levels: a level whose side N is odd (or below 6) is the
 * periodic level of the period tiled until it is even and >= 6, and its
 * coefficients keep index period N instead of N / 2 (docs/math.md, "Sizes
 * that do not halve"). Each band is then its own block. */
#include "common/context.h"
#include "texture/crs.h"
#include "transform/dwt.h"
#include "texture/mip.h"
#include "texture/pyramid.h"
#include "texture/texture.h"

#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Where a band's coefficients sit in a channel's plane of the decomposition:
 * element (r, c) at offset + r * stride + c, r < h, c < w. */
typedef struct band_layout {
    size_t offset, stride, w, h;
} band_layout;

struct wt_texture {
    size_t width, height;      /* input size */
    size_t pw, ph;             /* period of the represented image */
    int channels, levels, project;
    wt_wrap wrap;
    int halving;               /* every level halves both sides: in place, Mallat layout */
    size_t ncoef;              /* coefficients per channel (pw * ph when halving) */
    size_t level_w[WT_MAX_LEVELS + 1], level_h[WT_MAX_LEVELS + 1];  /* index periods */
    band_layout layout[WT_MAX_LEVELS + 1][4];
    float *coef;               /* channels planes of ncoef */
    float *pixels;             /* the input texels, interleaved */
    float *v0;                 /* channels planes of pw * ph: V0 coefficients */
    double mean[4];
    wt_crs bands[WT_MAX_LEVELS + 1][4];
    size_t kept;
    /* Built on first need (model only what a warp or command requires):
     * the projection, decomposition and CRS matrices, and the interp
     * method's pyramids (one per texel model; border wrap: for one border
     * colour). `lock` guards them: warps on one texture may run at once. */
    pthread_mutex_t lock;
    int decomposed;
    int compressed;            /* the CRS matrices hold fewer than every position */
    wt_backend backend;        /* where the decomposition runs */
    wt_pyramid *pyramids;      /* every one built: warps in flight may use any of them */
    wt_mip *mip;               /* the baselines' MIP pyramid (input texels) */
};

void wt_texture_params_defaults(wt_texture_params *params)
{
    if (!params)
        return;
    memset(params, 0, sizeof *params);   /* the reserved space too */
    params->wrap = WT_WRAP_PERIODIC;
    params->levels = WT_LEVELS_MAX;
    params->project = 1;
    params->backend = WT_BACKEND_CPU;
}

void wt_compress_params_defaults(wt_compress_params *params)
{
    if (!params)
        return;
    memset(params, 0, sizeof *params);
    params->mode = WT_KEEP_ALL;
    params->keep_count = 0;
    params->keep_fraction = 1.0;
    params->threshold = 0.0;
}

/* The index period of level j along a side whose level-(j-1) period is n:
 * halved when even, kept when odd (docs/math.md). */
static size_t next_period(size_t n)
{
    return n % 2 == 0 ? n / 2 : n;
}

/* How many times a level-(j-1) block of side n is tiled so that the plain
 * periodic level applies (even and >= 6): 1 when it already does. */
static size_t tile_factor(size_t n)
{
    size_t t = 1;
    if (n % 2 == 0 && n >= 6)
        return 1;
    while (t * n < 6 || (t * n) % 2 != 0)
        t++;
    return t;
}

/* The level rule: as many levels as the period's sides allow when each
 * halving rounds up, while the side is >= 6 (for sides that halve evenly,
 * the plain transform's rule). */
static int full_levels_1d(size_t n)
{
    int k = 0;
    while (n >= 6 && k < WT_MAX_LEVELS) {
        n = (n + 1) / 2;
        k++;
    }
    return k;
}

static int full_levels_2d(size_t w, size_t h)
{
    int lx = full_levels_1d(w), ly = full_levels_1d(h);
    return lx < ly ? lx : ly;
}

/* Clamp's period along a side of n texels: n plus a margin of at least
 * CLAMP_MARGIN, whose first half repeats texel n - 1 and the rest texel 0
 * (the period wraps the rest onto the indices below 0). T_rec at u reads
 * the V0 coefficients k in (u - 5.5, u - 0.5] (phi's support), each made
 * from texels k .. k + 4 (the projection's taps), so texels (u - 5.5,
 * u + 3.5]: with 9 on each side the period's T_rec is the clamp-extended
 * texture's on [WT_CLAMP_LO, n + WT_CLAMP_HI] = [-3, n + 5], and past -2.5
 * and n + 3.5 it reads edge texels only. Rounded up to m 2^j, 6 <= m <= 12,
 * so that the level rule halves it evenly to its coarsest level (at most
 * a sixth more). */
#define CLAMP_MARGIN 18
static size_t clamp_period(size_t n)
{
    size_t need = n + CLAMP_MARGIN, step = 1;
    while (12 * step <= need)
        step *= 2;
    return (need + step - 1) / step * step;
}

/* The texel of a side of n whose value index x of the wrap's period holds:
 * mirror, the half-sample symmetric extension (period 2n); clamp, the
 * margin's edge texels (clamp_period); otherwise x itself. */
static size_t period_source(wt_wrap wrap, size_t x, size_t n, size_t period)
{
    if (x < n)
        return x;
    if (wrap == WT_WRAP_MIRROR)
        return 2 * n - 1 - x;
    if (wrap == WT_WRAP_CLAMP)
        return x - n < (period - n + 1) / 2 ? n - 1 : 0;
    return x % n;
}

/* The top-left corner of band b in a Mallat layout whose level blocks are
 * bw x bh: v right of s, h below it, d diagonal. */
static void mallat_corner(int b, size_t bw, size_t bh, size_t *x0, size_t *y0)
{
    *x0 = (b == WT_SUBBAND_V || b == WT_SUBBAND_D) ? bw : 0;
    *y0 = (b == WT_SUBBAND_H || b == WT_SUBBAND_D) ? bh : 0;
}

/* Fills the level periods and the band layout for t->levels levels. */
static void plan_layout(wt_texture *t)
{
    int j, b;
    size_t off = 0;
    memset(t->layout, 0, sizeof t->layout);
    t->level_w[0] = t->pw;
    t->level_h[0] = t->ph;
    for (j = 1; j <= t->levels; j++) {
        t->level_w[j] = next_period(t->level_w[j - 1]);
        t->level_h[j] = next_period(t->level_h[j - 1]);
    }
    t->halving = t->levels <= wt_dwt_levels_2d(t->pw, t->ph);
    for (j = 0; j <= t->levels; j++)
        for (b = 0; b < 4; b++) {
            band_layout *l = &t->layout[j][b];
            const int exists = b == WT_SUBBAND_S ? j == t->levels : j >= 1;
            if (!exists)
                continue;
            l->w = t->level_w[j];
            l->h = t->level_h[j];
            if (t->halving) {
                size_t x0, y0;
                mallat_corner(b, l->w, l->h, &x0, &y0);
                l->stride = t->pw;
                l->offset = y0 * t->pw + x0;
            } else {
                l->stride = l->w;
                l->offset = off;
                off += l->w * l->h;
            }
        }
    t->ncoef = t->halving ? t->pw * t->ph : off;
}

static int band_exists(const wt_texture *t, int level, wt_subband band)
{
    if (level < 0 || level > t->levels || (int)band < 0 || band > WT_SUBBAND_D)
        return 0;
    if (band == WT_SUBBAND_S)
        return level == t->levels;
    return level >= 1;
}

static void free_bands(wt_texture *t)
{
    int j, b;
    for (j = 0; j <= WT_MAX_LEVELS; j++)
        for (b = 0; b < 4; b++)
            wt_crs_free(&t->bands[j][b]);
    t->kept = 0;
}

/* (Re)builds every CRS matrix from the dense coefficients; keep may be NULL
 * (store every non-zero position). */
static wt_status build_bands(wt_texture *t, const unsigned char *keep)
{
    size_t plane = t->ncoef;
    int j, b;
    free_bands(t);
    for (j = 0; j <= t->levels; j++) {
        for (b = 0; b < 4; b++) {
            const band_layout *l = &t->layout[j][b];
            wt_status st;
            if (!band_exists(t, j, (wt_subband)b))
                continue;
            st = wt_crs_build(&t->bands[j][b], t->coef, plane, t->channels, l->stride, l->offset,
                              0, (int32_t)l->h, (int32_t)l->w, keep);
            if (st != WT_OK) {
                free_bands(t);
                return st;
            }
            t->kept += (size_t)t->bands[j][b].nnz;
        }
    }
    return WT_OK;
}

static wt_status check_pixels(wt_context *ctx, const float *pixels, size_t width, size_t height,
                              int channels)
{
    size_t i, n = width * height * (size_t)channels;
    for (i = 0; i < n; i++) {
        if (!isfinite(pixels[i])) {
            size_t p = i / (size_t)channels;
            return wt_fail(ctx, WT_ERR_NON_FINITE,
                           "texture: pixel (%zu, %zu) channel %d is %s; textures must be finite",
                           p % width, p / width, (int)(i % (size_t)channels),
                           isnan(pixels[i]) ? "NaN" : "infinite");
        }
    }
    return WT_OK;
}

/* One channel's decomposition when a level does not halve evenly: level by
 * level, each on its block tiled tile_factor times per side, of which the
 * plain periodic level (wt_dwt2d, one level) gives every band; the first
 * w x h of each is the band (its index period). plane: the pw x ph V0
 * coefficients; out: ncoef coefficients, t->layout. */
static wt_status forward_general(wt_context *ctx, const wt_texture *t, const double *plane,
                                 double *out)
{
    size_t nx = t->pw, ny = t->ph, x, y;
    double *cur = malloc(nx * ny * sizeof *cur), *buf = NULL;
    wt_status st = WT_OK;
    int j, b;
    if (!cur)
        return WT_ERR_OUT_OF_MEMORY;
    memcpy(cur, plane, nx * ny * sizeof *cur);
    for (j = 1; j <= t->levels && st == WT_OK; j++) {
        const size_t W = tile_factor(nx) * nx, H = tile_factor(ny) * ny;
        const size_t bw = W / 2, bh = H / 2, w = t->level_w[j], h = t->level_h[j];
        double *next;
        free(buf);
        buf = malloc(W * H * sizeof *buf);
        next = malloc(w * h * sizeof *next);
        if (!buf || !next) {
            free(next);
            st = WT_ERR_OUT_OF_MEMORY;
            break;
        }
        for (y = 0; y < H; y++)
            for (x = 0; x < W; x++)
                buf[y * W + x] = cur[(y % ny) * nx + x % nx];
        st = wt_dwt2d(ctx, t->backend, WT_PRECISION_DOUBLE, WT_FORWARD, buf, W, H, 1);
        for (b = 0; b < 4 && st == WT_OK; b++) {
            size_t x0, y0;
            double *dst = b == WT_SUBBAND_S ? next : out + t->layout[j][b].offset;
            mallat_corner(b, bw, bh, &x0, &y0);
            for (y = 0; y < h; y++)
                memcpy(dst + y * w, buf + (y0 + y) * W + x0, w * sizeof *dst);
        }
        free(cur);
        cur = next;
        nx = w;
        ny = h;
    }
    if (st == WT_OK)
        memcpy(out + t->layout[t->levels][WT_SUBBAND_S].offset, cur, nx * ny * sizeof *cur);
    free(buf);
    free(cur);
    return st;
}

/* The inverse of forward_general, into the pw x ph plane of V0
 * coefficients: each level's bands tiled to the block, the plain inverse
 * level, and the tiles' mean, which is the block itself when the bands are
 * those of a decomposition and the least-squares period otherwise (the
 * coefficients of a level that keeps its period are redundant, and a
 * compressed set need not be consistent). */
static wt_status inverse_general(const wt_texture *t, const double *coefs, double *plane)
{
    const band_layout *s = &t->layout[t->levels][WT_SUBBAND_S];
    size_t nx = s->w, ny = s->h, x, y;
    double *cur = malloc(nx * ny * sizeof *cur), *buf = NULL;
    wt_status st = WT_OK;
    int j, b;
    if (!cur)
        return WT_ERR_OUT_OF_MEMORY;
    memcpy(cur, coefs + s->offset, nx * ny * sizeof *cur);
    for (j = t->levels; j >= 1 && st == WT_OK; j--) {
        const size_t pnx = t->level_w[j - 1], pny = t->level_h[j - 1];
        const size_t tx = tile_factor(pnx), ty = tile_factor(pny);
        const size_t W = tx * pnx, H = ty * pny, bw = W / 2, bh = H / 2;
        double *prev;
        free(buf);
        buf = malloc(W * H * sizeof *buf);
        prev = calloc(pnx * pny, sizeof *prev);
        if (!buf || !prev) {
            free(prev);
            st = WT_ERR_OUT_OF_MEMORY;
            break;
        }
        for (b = 0; b < 4; b++) {
            size_t x0, y0;
            const double *src = b == WT_SUBBAND_S ? cur : coefs + t->layout[j][b].offset;
            mallat_corner(b, bw, bh, &x0, &y0);
            for (y = 0; y < bh; y++)
                for (x = 0; x < bw; x++)
                    buf[(y0 + y) * W + x0 + x] = src[(y % ny) * nx + x % nx];
        }
        st = wt_dwt2d(NULL, WT_BACKEND_CPU, WT_PRECISION_DOUBLE, WT_INVERSE, buf, W, H, 1);
        for (y = 0; y < H && st == WT_OK; y++)
            for (x = 0; x < W; x++)
                prev[(y % pny) * pnx + x % pnx] += buf[y * W + x];
        for (x = 0; x < pnx * pny; x++)
            prev[x] /= (double)(tx * ty);
        free(cur);
        cur = prev;
        nx = pnx;
        ny = pny;
    }
    if (st == WT_OK)
        memcpy(plane, cur, nx * ny * sizeof *cur);
    free(buf);
    free(cur);
    return st;
}

/* Projection (Eq. 8), full decomposition and the CRS matrices. Called with
 * t->lock held or before the texture is shared. */
static wt_status decompose(wt_context *ctx, wt_texture *t)
{
    wt_texture_params p;
    const size_t width = t->width, height = t->height;
    const float *pixels = t->pixels;
    const int channels = t->channels, levels = t->levels;
    size_t plane, x, y;
    double *work, *gen = NULL, peak = 0;
    wt_status st = WT_OK;
    int ch;
    memset(&p, 0, sizeof p);
    p.wrap = t->wrap;
    p.levels = t->levels;
    p.project = t->project;
    p.backend = t->backend;
    if (t->decomposed)
        return WT_OK;
    plane = t->pw * t->ph;
    t->coef = malloc(t->ncoef * (size_t)channels * sizeof *t->coef);
    t->v0 = malloc(plane * (size_t)channels * sizeof *t->v0);
    work = malloc(plane * sizeof *work);
    if (!t->halving)
        gen = malloc(t->ncoef * sizeof *gen);
    if (!t->coef || !t->v0 || !work || (!t->halving && !gen)) {
        free(gen);
        free(work);
        free(t->coef);
        free(t->v0);
        t->coef = NULL;
        t->v0 = NULL;
        return wt_fail(ctx, WT_ERR_OUT_OF_MEMORY, "texture: out of memory for %zu coefficients",
                       t->ncoef * (size_t)channels);
    }
    for (ch = 0; ch < channels; ch++) {
        const double *result = gen ? gen : work;
        /* Mirror: half-sample symmetric extension, period 2w x 2h; clamp:
         * the texture and its margin (clamp_period). */
        for (y = 0; y < t->ph; y++) {
            size_t sy = period_source(t->wrap, y, height, t->ph);
            for (x = 0; x < t->pw; x++) {
                size_t sx = period_source(t->wrap, x, width, t->pw);
                work[y * t->pw + x] = pixels[(sy * width + sx) * (size_t)channels + (size_t)ch];
            }
        }
        if (t->project)
            st = wt_projection(WT_FORWARD, work, t->pw, t->ph);
        for (x = 0; x < plane; x++)
            t->v0[(size_t)ch * plane + x] = (float)work[x];
        if (st == WT_OK && t->halving)
            st = wt_dwt2d(p.backend == WT_BACKEND_OPENCL ? ctx : NULL, p.backend,
                          WT_PRECISION_DOUBLE, WT_FORWARD, work, t->pw, t->ph, levels);
        else if (st == WT_OK)
            st = forward_general(p.backend == WT_BACKEND_OPENCL ? ctx : NULL, t, work, gen);
        if (st != WT_OK) {
            /* keep the transform's own detail (a device failure, say) */
            char detail[512];
            snprintf(detail, sizeof detail, "%s",
                     ctx && wt_context_errmsg(ctx)[0] ? wt_context_errmsg(ctx)
                                                      : wt_status_string(st));
            free(gen);
            free(work);
            free(t->coef);
            free(t->v0);
            t->coef = NULL;
            t->v0 = NULL;
            return wt_fail(ctx, st, "texture: decomposition on the %s failed: %s",
                           p.backend == WT_BACKEND_OPENCL ? "OpenCL device" : "CPU", detail);
        }
        for (x = 0; x < plane; x++)
            if (fabs(t->v0[(size_t)ch * plane + x]) > peak)
                peak = fabs(t->v0[(size_t)ch * plane + x]);
        for (x = 0; x < t->ncoef; x++) {
            t->coef[(size_t)ch * t->ncoef + x] = (float)result[x];
            if (fabs(result[x]) > peak)
                peak = fabs(result[x]);
        }
    }
    free(gen);
    free(work);
    /* Computed in double, stored in float: coarse coefficients grow (by up
     * to 2 per level for a constant), so values near FLT_MAX would be
     * stored as infinities, and NaN would follow. Refused, named. */
    if (peak > FLT_MAX) {
        double given = 0;
        for (x = 0; x < width * height * (size_t)channels; x++)
            if (fabs(pixels[x]) > given)
                given = fabs(pixels[x]);
        free(t->coef);
        free(t->v0);
        t->coef = NULL;
        t->v0 = NULL;
        return wt_fail(ctx, WT_ERR_RANGE,
                       "texture: its %d-level decomposition reaches %.3g, beyond the %.3g "
                       "float holds (texel values up to %.3g given): the wavelet and "
                       "direct-d6 methods and compression need values below about %.2g here",
                       levels, peak, (double)FLT_MAX, given, given * (double)FLT_MAX / peak);
    }
    st = build_bands(t, NULL);
    if (st != WT_OK) {
        free(t->coef);
        free(t->v0);
        t->coef = NULL;
        t->v0 = NULL;
        return wt_fail(ctx, st, "texture: out of memory for the CRS matrices");
    }
    t->decomposed = 1;
    return WT_OK;
}

/* The decomposition of a shared (const) texture, built once under its lock. */
static wt_status decompose_shared(wt_context *ctx, const wt_texture *tex)
{
    wt_texture *t = (wt_texture *)(uintptr_t)tex;   /* the lazily built part is mutable */
    wt_status st;
    pthread_mutex_lock(&t->lock);
    st = decompose(ctx, t);
    pthread_mutex_unlock(&t->lock);
    return st;
}

wt_status wt_texture_require(wt_context *ctx, const wt_texture *tex)
{
    return decompose_shared(ctx, tex);
}

/* The side of the wrap's period for a side of n, or 0 where it would not
 * fit in a size_t (2n for mirror, n plus the margin rounded for clamp). */
static size_t wrap_period(wt_wrap wrap, size_t n)
{
    if (wrap == WT_WRAP_MIRROR)
        return n <= SIZE_MAX / 2 ? 2 * n : 0;
    if (wrap == WT_WRAP_CLAMP)
        return n <= SIZE_MAX / 4 ? clamp_period(n) : 0;   /* < 2 (n + margin) */
    return n;
}

int wt_texture_levels_max(size_t width, size_t height, wt_wrap wrap, size_t *period_w,
                          size_t *period_h)
{
    /* Mirror decomposes the half-sample symmetric extension periodically,
     * clamp the texture with a margin holding its clamp extension. */
    size_t pw, ph;
    if ((int)wrap < 0 || wrap > WT_WRAP_BORDER)
        return -1;
    pw = wrap_period(wrap, width);
    ph = wrap_period(wrap, height);
    if ((pw == 0 && width != 0) || (ph == 0 && height != 0))
        return -1;   /* a period beyond size_t: no texture has it */
    if (period_w)
        *period_w = pw;
    if (period_h)
        *period_h = ph;
    return full_levels_2d(pw, ph);
}

static void free_pyramids(wt_texture *t)
{
    while (t->pyramids) {
        wt_pyramid *n = t->pyramids->next;
        wt_pyramid_free(t->pyramids);
        t->pyramids = n;
    }
}

wt_status wt_texture_create(wt_context *ctx, const float *pixels, size_t width, size_t height,
                            int channels, const wt_texture_params *params, wt_texture **out)
{
    wt_texture_params p;
    wt_texture *t;
    size_t x;
    int ch, levels, max_levels;
    wt_status st;

    wt_clear_error(ctx);
    if (!out)
        return wt_fail(ctx, WT_ERR_NULL, "texture: output pointer is NULL");
    *out = NULL;
    if (!pixels)
        return wt_fail(ctx, WT_ERR_NULL, "texture: pixel pointer is NULL");
    if (width == 0 || height == 0 || width > WT_MAX_SIDE || height > WT_MAX_SIDE ||
        width * height > WT_MAX_PIXELS)
        return wt_fail(ctx, WT_ERR_SIZE, "texture: size %zu x %zu is outside 1..%zu per side, "
                       "%zu pixels", width, height, (size_t)WT_MAX_SIDE, (size_t)WT_MAX_PIXELS);
    if (channels < 1 || channels > 4)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "texture: %d channels; 1 to 4 supported",
                       channels);
    if (params)
        p = *params;
    else
        wt_texture_params_defaults(&p);
    if ((int)p.wrap < 0 || p.wrap > WT_WRAP_BORDER)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "texture: unknown wrap mode %d", (int)p.wrap);
    if (p.backend != WT_BACKEND_CPU && p.backend != WT_BACKEND_OPENCL)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "texture: unknown backend %d", (int)p.backend);
    if (p.backend == WT_BACKEND_OPENCL && !ctx)
        return WT_ERR_NULL;   /* no context to say it on: the OpenCL backend needs one */
    st = check_pixels(ctx, pixels, width, height, channels);
    if (st != WT_OK)
        return st;

    t = calloc(1, sizeof *t);
    if (!t)
        return wt_fail(ctx, WT_ERR_OUT_OF_MEMORY, "texture: out of memory");
    t->width = width;
    t->height = height;
    t->channels = channels;
    t->wrap = p.wrap;
    t->project = p.project ? 1 : 0;
    max_levels = wt_texture_levels_max(width, height, p.wrap, &t->pw, &t->ph);
    levels = p.levels == WT_LEVELS_MAX ? max_levels : p.levels;
    if (levels < 0 || levels > max_levels) {
        int max = max_levels;
        wt_status fail = wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "texture: %d levels requested; the %zu x %zu%s image allows at most %d",
                       p.levels, t->pw, t->ph,
                       p.wrap == WT_WRAP_MIRROR  ? " mirror-extended"
                       : p.wrap == WT_WRAP_CLAMP ? " clamp-extended"
                                                 : "", max);
        free(t);
        return fail;
    }
    t->levels = levels;
    plan_layout(t);
    t->backend = p.backend;
    t->pixels = malloc(width * height * (size_t)channels * sizeof *t->pixels);
    if (!t->pixels || pthread_mutex_init(&t->lock, NULL) != 0) {
        free(t->pixels);
        free(t);
        return wt_fail(ctx, WT_ERR_OUT_OF_MEMORY, "texture: out of memory for %zu texels",
                       width * height);
    }
    memcpy(t->pixels, pixels, width * height * (size_t)channels * sizeof *t->pixels);
    for (ch = 0; ch < channels; ch++) {
        double sum = 0;
        for (x = 0; x < width * height; x++)
            sum += pixels[x * (size_t)channels + (size_t)ch];
        t->mean[ch] = sum / (double)(width * height);
    }
    /* A device decomposition was asked for explicitly: do it now, with the
     * context that reports its failures. On the CPU it waits for a need. */
    if (p.backend == WT_BACKEND_OPENCL && (st = decompose(ctx, t)) != WT_OK) {
        wt_texture_free(t);
        return st;
    }
    *out = t;
    return WT_OK;
}

void wt_texture_free(wt_texture *tex)
{
    if (!tex)
        return;
    free_pyramids(tex);
    wt_mip_free(tex->mip);
    pthread_mutex_destroy(&tex->lock);
    free_bands(tex);
    free(tex->coef);
    free(tex->v0);
    free(tex->pixels);
    free(tex);
}

void wt_texture_get_view(const wt_texture *tex, wt_texture_view *view)
{
    int ch;
    view->width = tex->width;
    view->height = tex->height;
    view->pw = tex->pw;
    view->ph = tex->ph;
    view->channels = tex->channels;
    view->levels = tex->levels;
    memcpy(view->level_w, tex->level_w, sizeof view->level_w);
    memcpy(view->level_h, tex->level_h, sizeof view->level_h);
    view->project = tex->project;
    view->wrap = tex->wrap;
    view->pixels = tex->pixels;
    /* v0 is built on first need by another thread's call, under the lock. */
    pthread_mutex_lock(&((wt_texture *)(uintptr_t)tex)->lock);
    view->v0 = tex->v0;
    pthread_mutex_unlock(&((wt_texture *)(uintptr_t)tex)->lock);
    for (ch = 0; ch < 4; ch++)
        view->mean[ch] = ch < tex->channels ? tex->mean[ch] : 0.0;
}

int wt_texture_model_box(const wt_texture_view *tv, double box[4])
{
    const double lo = tv->wrap == WT_WRAP_CLAMP ? WT_CLAMP_LO : 0.0;
    const double hi = tv->wrap == WT_WRAP_CLAMP ? WT_CLAMP_HI : 0.0;
    if (tv->wrap != WT_WRAP_CLAMP && tv->wrap != WT_WRAP_BORDER)
        return 0;
    box[0] = lo;
    box[1] = lo;
    box[2] = (double)tv->width + hi;
    box[3] = (double)tv->height + hi;
    return 1;
}

const wt_crs *wt_texture_band(const wt_texture *tex, int level, wt_subband band)
{
    if (!tex || !band_exists(tex, level, band) || decompose_shared(NULL, tex) != WT_OK)
        return NULL;
    return &tex->bands[level][band];
}

static size_t bands_bytes(const wt_texture *t)
{
    size_t bytes = 0;
    int j, b;
    for (j = 0; j <= t->levels; j++)
        for (b = 0; b < 4; b++)
            if (band_exists(t, j, (wt_subband)b))
                bytes += wt_crs_bytes(&t->bands[j][b]);
    return bytes;
}

wt_status wt_texture_get_info(const wt_texture *tex, wt_texture_info *info)
{
    wt_status st;
    if (!tex || !info)
        return WT_ERR_NULL;
    if ((st = decompose_shared(NULL, tex)) != WT_OK)
        return st;
    memset(info, 0, sizeof *info);   /* the reserved space reads zero */
    info->width = tex->width;
    info->height = tex->height;
    info->period_w = tex->pw;
    info->period_h = tex->ph;
    info->channels = tex->channels;
    info->levels = tex->levels;
    info->wrap = tex->wrap;
    info->coefficients = tex->ncoef;
    info->kept = tex->kept;
    info->bytes = bands_bytes(tex);
    return WT_OK;
}

static int cmp_double_desc(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x < y) - (x > y);
}

/* Marks the `k` positions of largest squared magnitude; ties at the cut are
 * taken in index order, so exactly k are marked. */
static wt_status mark_largest(const double *mag2, size_t n, size_t k, unsigned char *keep)
{
    double *sorted, cut;
    size_t i, above = 0, ties;
    if (k == 0)
        return WT_OK;
    if (k >= n) {
        memset(keep, 1, n);
        return WT_OK;
    }
    sorted = malloc(n * sizeof *sorted);
    if (!sorted)
        return WT_ERR_OUT_OF_MEMORY;
    memcpy(sorted, mag2, n * sizeof *sorted);
    qsort(sorted, n, sizeof *sorted, cmp_double_desc);
    cut = sorted[k - 1];
    free(sorted);
    for (i = 0; i < n; i++)
        if (mag2[i] > cut) {
            keep[i] = 1;
            above++;
        }
    ties = k - above;
    for (i = 0; i < n && ties > 0; i++)
        if (mag2[i] == cut) {
            keep[i] = 1;
            ties--;
        }
    return WT_OK;
}

wt_status wt_texture_compress(wt_context *ctx, wt_texture *tex, const wt_compress_params *params,
                              wt_compress_report *report)
{
    size_t n, i, k = 0;
    double *mag2;
    unsigned char *keep;
    wt_status st = WT_OK;
    int ch, j, b;

    wt_clear_error(ctx);
    if (!tex || !params)
        return wt_fail(ctx, WT_ERR_NULL, "compress: texture or parameters are NULL");
    if ((st = decompose_shared(ctx, tex)) != WT_OK)
        return st;
    n = tex->ncoef;
    switch (params->mode) {
    case WT_KEEP_ALL:
        break;
    case WT_KEEP_COUNT:
        k = params->keep_count < n ? params->keep_count : n;
        break;
    case WT_KEEP_FRACTION:
        if (!(params->keep_fraction >= 0.0 && params->keep_fraction <= 1.0))
            return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                           "compress: keep fraction %g is outside [0, 1]", params->keep_fraction);
        k = (size_t)floor(params->keep_fraction * (double)n + 0.5);
        break;
    case WT_KEEP_THRESHOLD:
        if (!(params->threshold >= 0.0) || !isfinite(params->threshold))
            return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                           "compress: threshold %g must be finite and >= 0", params->threshold);
        break;
    default:
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT, "compress: unknown mode %d",
                       (int)params->mode);
    }
    mag2 = calloc(n, sizeof *mag2);
    keep = calloc(n, 1);
    if (!mag2 || !keep) {
        free(mag2);
        free(keep);
        return wt_fail(ctx, WT_ERR_OUT_OF_MEMORY, "compress: out of memory");
    }
    for (ch = 0; ch < tex->channels; ch++)
        for (i = 0; i < n; i++) {
            double v = tex->coef[(size_t)ch * n + i];
            mag2[i] += v * v;
        }
    if (params->mode == WT_KEEP_ALL) {
        for (i = 0; i < n; i++)
            keep[i] = mag2[i] > 0.0;
    } else if (params->mode == WT_KEEP_THRESHOLD) {
        double t2 = params->threshold * params->threshold;
        for (i = 0; i < n; i++)
            keep[i] = mag2[i] > t2 && mag2[i] > 0.0;
    } else {
        st = mark_largest(mag2, n, k, keep);
    }
    if (st == WT_OK) {
        pthread_mutex_lock(&tex->lock);
        st = build_bands(tex, keep);
        /* The pyramids were of the uncompressed texture. */
        tex->compressed = params->mode != WT_KEEP_ALL;
        free_pyramids(tex);
        pthread_mutex_unlock(&tex->lock);
    }
    free(mag2);
    free(keep);
    if (st != WT_OK)
        return wt_fail(ctx, st, "compress: out of memory");
    if (report) {
        memset(report, 0, sizeof *report);
        report->coefficients = n;
        report->kept = tex->kept;
        report->bytes = bands_bytes(tex);
        report->levels = tex->levels;
        for (j = 0; j <= tex->levels; j++)
            for (b = 0; b < 4; b++)
                if (band_exists(tex, j, (wt_subband)b))
                    report->kept_per_band[j][b] = (size_t)tex->bands[j][b].nnz;
    }
    return WT_OK;
}

/* The stored coefficients back to the period: channels planes of pw * ph,
 * V0 coefficients (samples = 0) or samples (samples = 1). */
static wt_status reconstruct_planes(const wt_texture *tex, int samples, double **out)
{
    const size_t plane = tex->pw * tex->ph, n = tex->ncoef;
    double *dense, *coefs;
    int ch, j, b;
    wt_status st = WT_OK;
    *out = NULL;
    dense = calloc(plane * (size_t)tex->channels, sizeof *dense);
    /* halving: the Mallat plane is the period's; else the bands apart */
    coefs = tex->halving ? dense : calloc(n * (size_t)tex->channels, sizeof *coefs);
    if (!dense || !coefs) {
        free(dense);
        return WT_ERR_OUT_OF_MEMORY;
    }
    for (j = 0; j <= tex->levels; j++)
        for (b = 0; b < 4; b++) {
            const band_layout *l = &tex->layout[j][b];
            if (!band_exists(tex, j, (wt_subband)b))
                continue;
            wt_crs_scatter(&tex->bands[j][b], coefs, n, l->stride, l->offset, 0);
        }
    for (ch = 0; ch < tex->channels && st == WT_OK; ch++) {
        double *p = dense + (size_t)ch * plane;
        if (tex->halving)
            st = wt_dwt2d(NULL, WT_BACKEND_CPU, WT_PRECISION_DOUBLE, WT_INVERSE, p, tex->pw,
                          tex->ph, tex->levels);
        else
            st = inverse_general(tex, coefs + (size_t)ch * n, p);
        if (st == WT_OK && samples && tex->project)
            st = wt_projection(WT_INVERSE, p, tex->pw, tex->ph);
    }
    if (coefs != dense)
        free(coefs);
    if (st != WT_OK) {
        free(dense);
        return st;
    }
    *out = dense;
    return WT_OK;
}

wt_status wt_texture_reconstruct(const wt_texture *tex, float *out)
{
    size_t plane, x, y;
    double *dense;
    int ch;
    wt_status st;
    if (!tex || !out)
        return WT_ERR_NULL;
    if ((st = decompose_shared(NULL, tex)) != WT_OK ||
        (st = reconstruct_planes(tex, 1, &dense)) != WT_OK)
        return st;
    plane = tex->pw * tex->ph;
    for (ch = 0; ch < tex->channels; ch++)
        for (y = 0; y < tex->height; y++)
            for (x = 0; x < tex->width; x++)
                out[(y * tex->width + x) * (size_t)tex->channels + (size_t)ch] =
                    (float)dense[(size_t)ch * plane + y * tex->pw + x];
    free(dense);
    return WT_OK;
}

wt_status wt_psnr(const float *reference, const float *approx, size_t n, double peak,
                  double *psnr_db)
{
    double se = 0.0;
    size_t i;
    if (!reference || !approx || !psnr_db)
        return WT_ERR_NULL;
    if (n == 0 || !(peak > 0.0))
        return WT_ERR_INVALID_ARGUMENT;
    for (i = 0; i < n; i++) {
        double d = (double)reference[i] - (double)approx[i];
        se += d * d;
    }
    *psnr_db = se == 0.0 ? INFINITY : 10.0 * log10(peak * peak / (se / (double)n));
    return WT_OK;
}

/* Level 0 of a pyramid: the period's texels (texel model; the
 * reconstruction when compressed) or its V0 coefficients (D6 model), as
 * channels float planes of *bw x *bh: the period, or for the bounded wraps
 * the texture itself (the pyramid applies clamp and border; clamp's
 * decomposed period has a margin, which it crops). */
static wt_status pyramid_base(wt_context *ctx, wt_texture *t, wt_texel_model model,
                              float **planes, size_t *bw, size_t *bh)
{
    const int bounded = t->wrap == WT_WRAP_CLAMP || t->wrap == WT_WRAP_BORDER;
    const size_t w = bounded ? t->width : t->pw, h = bounded ? t->height : t->ph;
    const size_t plane = w * h;
    size_t x, y;
    int ch;
    wt_status st;
    *bw = w;
    *bh = h;
    *planes = malloc(plane * (size_t)t->channels * sizeof **planes);
    if (!*planes)
        return WT_ERR_OUT_OF_MEMORY;
    if (t->compressed || model == WT_MODEL_D6) {
        const size_t period = t->pw * t->ph;
        double *dense = NULL;
        const float *v0 = NULL;
        if ((st = decompose(ctx, t)) != WT_OK)
            return st;
        if (t->compressed)
            st = reconstruct_planes(t, model == WT_MODEL_TEXEL, &dense);
        else
            v0 = t->v0;
        if (st != WT_OK)
            return st;
        for (ch = 0; ch < t->channels; ch++)
            for (y = 0; y < h; y++)
                for (x = 0; x < w; x++) {
                    size_t i = (size_t)ch * period + y * t->pw + x;
                    (*planes)[(size_t)ch * plane + y * w + x] = dense ? (float)dense[i] : v0[i];
                }
        free(dense);
        return WT_OK;
    }
    for (ch = 0; ch < t->channels; ch++)
        for (y = 0; y < h; y++) {
            size_t sy = period_source(t->wrap, y, t->height, h);
            for (x = 0; x < w; x++) {
                size_t sx = period_source(t->wrap, x, t->width, w);
                (*planes)[(size_t)ch * plane + y * w + x] =
                    t->pixels[(sy * t->width + sx) * (size_t)t->channels + (size_t)ch];
            }
        }
    return WT_OK;
}

void wt_texture_pyramid_usage(const wt_texture *tex, const wt_pyramid *p, int *levels,
                              size_t *bytes)
{
    wt_texture *t = (wt_texture *)(uintptr_t)tex;   /* the lock is the mutable part */
    pthread_mutex_lock(&t->lock);
    *levels = p->levels;
    *bytes = p->bytes;
    pthread_mutex_unlock(&t->lock);
}

wt_status wt_texture_mip(wt_context *ctx, const wt_texture *tex, const wt_mip **out)
{
    wt_texture *t = (wt_texture *)(uintptr_t)tex;   /* the lazily built part is mutable */
    wt_status st = WT_OK;
    pthread_mutex_lock(&t->lock);
    if (!t->mip)
        st = wt_mip_create(t->pixels, t->width, t->height, t->channels, &t->mip);
    *out = t->mip;
    pthread_mutex_unlock(&t->lock);
    if (st != WT_OK)
        return wt_fail(ctx, st, "warp: out of memory for the MIP pyramid of a %zux%zu texture",
                       t->width, t->height);
    return WT_OK;
}

wt_status wt_texture_pyramid(wt_context *ctx, const wt_texture *tex, wt_texel_model model,
                             const float border[4], int levels, const wt_pyramid **out)
{
    unsigned char need[WT_PYRAMID_MAX_LEVELS + 1][WT_PYRAMID_MAX_LEVELS + 1];
    int j;
    memset(need, 0, sizeof need);
    for (j = 0; j <= levels && j <= WT_PYRAMID_MAX_LEVELS; j++)
        need[j][j] = 1;
    return wt_texture_pyramid_bands(ctx, tex, model, border, 0, need, out, NULL);
}

wt_status wt_texture_pyramid_bands(wt_context *ctx, const wt_texture *tex, wt_texel_model model,
                                   const float border[4], int shear,
                                   const unsigned char need[WT_PYRAMID_MAX_LEVELS + 1]
                                                          [WT_PYRAMID_MAX_LEVELS + 1],
                                   const wt_pyramid **out,
                                   const wt_pyr_level *bands[WT_PYRAMID_MAX_LEVELS + 1]
                                                            [WT_PYRAMID_MAX_LEVELS + 1])
{
    wt_texture *t = (wt_texture *)(uintptr_t)tex;   /* the lazily built part is mutable */
    wt_pyramid *p;
    wt_status st = WT_OK;
    int c;
    *out = NULL;
    if (model == WT_MODEL_D6 && (t->wrap == WT_WRAP_CLAMP || t->wrap == WT_WRAP_BORDER))
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "warp: the interp method's D6 model supports the periodic and mirror "
                       "wraps, not %s (use the texel-centre model, or direct-d6)",
                       t->wrap == WT_WRAP_CLAMP ? "clamp" : "border");
    if (shear != 0 && (model != WT_MODEL_TEXEL || t->wrap == WT_WRAP_CLAMP ||
                       t->wrap == WT_WRAP_BORDER))
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "warp: sheared pyramids are for the texel model on periodic and "
                       "mirror wraps");
    pthread_mutex_lock(&t->lock);
    /* One per model and shear (and border colour for the border wrap); none
     * is freed before the texture, since warps in flight may read it. */
    for (p = t->pyramids; p; p = p->next) {
        int same = p->model == model && p->shear == shear;
        for (c = 0; c < t->channels && same && t->wrap == WT_WRAP_BORDER; c++)
            same = p->border[c] == (double)border[c];
        if (same)
            break;
    }
    if (!p) {
        float *planes = NULL;
        size_t pw = 0, ph = 0;
        st = pyramid_base(ctx, t, model, &planes, &pw, &ph);
        if (st == WT_OK && shear != 0) {
            /* The sheared texture's period (lib/methods/interp_shear.c): periodic. */
            float *sheared;
            st = wt_shear_planes(shear, planes, t->pw, t->ph, t->channels, &sheared, &pw, &ph);
            free(planes);
            planes = sheared;
        }
        if (st == WT_OK) {
            /* Clamp and border: the level-0 planes are the texture itself. */
            st = wt_pyramid_create(model, shear ? WT_WRAP_PERIODIC : t->wrap, planes, pw, ph,
                                   t->channels, border, &p);
            if (st == WT_OK) {
                p->shear = shear;
                p->next = t->pyramids;
                t->pyramids = p;
            }
        }
        free(planes);
    }
    {
        int jx, jy;
        for (jx = 0; jx <= WT_PYRAMID_MAX_LEVELS && st == WT_OK; jx++)
            for (jy = 0; jy <= WT_PYRAMID_MAX_LEVELS && st == WT_OK; jy++)
                if (need[jx][jy])
                    st = wt_pyramid_require(p, jx, jy);
        /* The caller's view of what is built, taken under the lock. */
        for (jx = 0; jx <= WT_PYRAMID_MAX_LEVELS && st == WT_OK && bands; jx++)
            for (jy = 0; jy <= WT_PYRAMID_MAX_LEVELS; jy++)
                bands[jx][jy] = wt_pyramid_band(p, jx, jy);
    }
    pthread_mutex_unlock(&t->lock);
    if (st != WT_OK)
        return wt_fail(ctx, st, "warp: the interp method's texture pyramid could not be built: %s",
                       wt_status_string(st));
    *out = p;
    return WT_OK;
}
