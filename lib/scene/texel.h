/* The texture's values at a point under the wrap modes, for both texture
 * models: a texel (the texel model) and the D6 reconstruction T_rec (the
 * D6 model), and the footprint's sampling constants. Shared by the scene's
 * footprint (lib/scene/footprint.c) and the methods. */
#ifndef WT_TEXEL_H
#define WT_TEXEL_H

#include "scene/scene.h"
#include "transform/phi.h"

#include <math.h>
#include <stdint.h>

/* Footprint box padding (lib/scene/footprint.c): PAD texels plus FRAC of the
 * side on each side of the hull of the sampled preimages. */
#define WT_FP_PAD_TEXELS 1.0
#define WT_FP_PAD_FRAC 0.02

static inline int64_t wt_mod64(int64_t a, int64_t n)
{
    int64_t r = a % n;
    return r < 0 ? r + n : r;
}

/* floor(x) as an index; saturates far outside any texture (|x| >= 2^62),
 * where the cast would be undefined and no texel is meaningful anyway. */
static inline int64_t wt_floor64(double x)
{
    const double lim = 4611686018427387904.0; /* 2^62 */
    if (!(x > -lim))
        return -((int64_t)1 << 62);
    if (!(x < lim))
        return (int64_t)1 << 62;
    return (int64_t)floor(x);
}

/* Texel (ix, iy) of the input under the texture's wrap mode, in out[4]
 * (channels beyond the texture's are left alone). */
static inline void wt_texel_fetch(const wt_scene *sc, int64_t ix, int64_t iy, double out[4])
{
    const wt_texture_view *t = &sc->tex;
    int64_t w = (int64_t)t->width, h = (int64_t)t->height;
    const float *p;
    int c;
    switch (t->wrap) {
    case WT_WRAP_MIRROR:
        ix = wt_mod64(ix, 2 * w);
        iy = wt_mod64(iy, 2 * h);
        if (ix >= w) ix = 2 * w - 1 - ix;
        if (iy >= h) iy = 2 * h - 1 - iy;
        break;
    case WT_WRAP_CLAMP:
        ix = ix < 0 ? 0 : ix >= w ? w - 1 : ix;
        iy = iy < 0 ? 0 : iy >= h ? h - 1 : iy;
        break;
    case WT_WRAP_BORDER:
        if (ix < 0 || ix >= w || iy < 0 || iy >= h) {
            for (c = 0; c < t->channels; c++)
                out[c] = sc->params.border[c];
            return;
        }
        break;
    case WT_WRAP_PERIODIC:
    default:
        ix = wt_mod64(ix, w);
        iy = wt_mod64(iy, h);
        break;
    }
    p = t->pixels + ((size_t)iy * (size_t)w + (size_t)ix) * (size_t)t->channels;
    for (c = 0; c < t->channels; c++)
        out[c] = p[c];
}

/* Per quadrature column or row: the five D6 indices k (wrapped onto the
 * period) and weights phi(t - k) with t = u - 1/2. */
typedef struct wt_d6_taps {
    size_t k[5];
    double w[5];
} wt_d6_taps;

static inline void wt_d6_taps_at(double t, size_t period, wt_d6_taps *tp)
{
    double kb = floor(t), f = t - kb;
    int a;
    /* phi(t - k) != 0 for k = kb - 4 .. kb, argument f + a in [a, a + 1). */
    for (a = 0; a < 5; a++) {
        tp->k[a] = (size_t)wt_mod64((int64_t)kb - a, (int64_t)period);
        tp->w[a] = wt_phi(f + a);
    }
}

/* T_rec at the point the taps describe: sum_k T0[k] phi(.) phi(.), channel c. */
static inline double wt_d6_value(const float *plane, size_t pw, const wt_d6_taps *tx,
                                 const wt_d6_taps *ty)
{
    double s = 0;
    int a, b;
    for (b = 0; b < 5; b++) {
        const float *row = plane + ty->k[b] * pw;
        double r = 0;
        for (a = 0; a < 5; a++)
            r += tx->w[a] * row[tx->k[a]];
        s += ty->w[b] * r;
    }
    return s;
}

/* Where T_rec is read for the point u of the plane along a side of the
 * texture: itself for periodic and mirror (periodic images); for clamp,
 * clamped into [WT_CLAMP_LO, side + WT_CLAMP_HI], where the decomposed
 * period is the clamp-extended texture and beyond which its T_rec is
 * constant along the axis (lib/texture/texture.h); border returns 0 (outside: the
 * border colour). */
static inline int wt_d6_coord(wt_wrap wrap, double u, double side, double *uc)
{
    if (wrap == WT_WRAP_CLAMP) {
        *uc = u < WT_CLAMP_LO ? WT_CLAMP_LO : u > side + WT_CLAMP_HI ? side + WT_CLAMP_HI : u;
        return 1;
    }
    *uc = u;
    return wrap != WT_WRAP_BORDER || (u >= 0 && u < side);
}

/* The D6 reconstruction T_rec at texture point (u, v) under the wrap mode
 * (clamp reads it at the clamped point, border gives the border colour), as
 * the direct-d6 method integrates it. */
static inline void wt_d6_value_at(const wt_scene *sc, double u, double v, double out[4])
{
    const wt_texture_view *tv = &sc->tex;
    const size_t plane = tv->pw * tv->ph;
    double uc, vc;
    wt_d6_taps tx, ty;
    int c;
    if (!wt_d6_coord(tv->wrap, u, (double)tv->width, &uc) ||
        !wt_d6_coord(tv->wrap, v, (double)tv->height, &vc)) {
        for (c = 0; c < tv->channels; c++)
            out[c] = sc->params.border[c];
        return;
    }
    wt_d6_taps_at(uc - 0.5, tv->pw, &tx);
    wt_d6_taps_at(vc - 0.5, tv->ph, &ty);
    for (c = 0; c < tv->channels; c++)
        out[c] = wt_d6_value(tv->v0 + (size_t)c * plane, tv->pw, &tx, &ty);
}

#endif
