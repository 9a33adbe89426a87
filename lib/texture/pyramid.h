/* The texture pyramid of the interp method (docs/resampling.md, section 4):
 *
 *     G_j[k] = 4^-j sum_i T_i Phi((c_i - 2^j k) / 2^j),
 *
 * Phi the autocorrelation of the D6 scaling function, c_i the texel centres
 * (lattice point k of level j sits at texel centre 2^j k). Stored
 * normalised by 4^-j, so every level keeps the texture's range (a constant
 * texture has G_j = T at every level) and nothing overflows that the texels
 * do not. Level 0 is the texture itself (texel-centre model) or the D6
 * model's beta * T0 (Eq. 8), and
 *
 *     G_{j+1}[k] = sum_n (a[n] / 2) G_j[2k + n]      (rows, then columns)
 *
 * with the Deslauriers-Dubuc 6-point mask a. Built once per texture and
 * model, lazily, up to the coarsest level a warp asks for (lib/texture/texture.c
 * keeps it). */
#ifndef WT_PYRAMID_H
#define WT_PYRAMID_H

#include "wavetex.h"

#include <stdint.h>

#define WT_PYRAMID_MAX_LEVELS 30
/* Bounded axes (clamp, border) store this many lattice points beyond each
 * edge; further out G_j no longer changes along the axis (Phi's support is
 * 5 lattice steps), so a lookup clamps the index (clamp) or returns the
 * border colour (border). */
#define WT_PYRAMID_MARGIN 6

/* Deslauriers-Dubuc mask, a[n] for n = -5..5 at dd6_mask[n + 5]. */
extern const double wt_dd6_mask[11];
/* beta(n) = integral phi(x) Phi(x + n) dx, n = -9..4 at wt_d6_beta[n + 9]. */
#define WT_BETA_MIN (-9)
#define WT_BETA_TAPS 14
const double *wt_d6_beta(void);

/* One axis of one level: where lattice index k is stored.
 *   periodic: the period W texels; level j holds the positions that are
 *             multiples of s = gcd(W, 2^j), n = W / s entries; k sits at
 *             entry ((t * (k mod W)) mod W) / s with t = 2^j mod W.
 *   bounded:  entries for k = first .. first + n - 1 (first = -MARGIN). */
typedef struct wt_pyr_axis {
    int bounded;
    int64_t n;
    int64_t period, stride, t;   /* periodic */
    int64_t first;               /* bounded */
} wt_pyr_axis;

typedef struct wt_pyr_level {
    wt_pyr_axis x, y;
    double *g;                   /* y.n rows of x.n entries, channels interleaved */
} wt_pyr_level;

typedef struct wt_pyramid {
    wt_texel_model model;
    int shear;                   /* the texture's integer shear (lib/methods/interp_shear.c), 0 none */
    wt_wrap wrap;                /* periodic for mirror (its extension is periodic) */
    int channels;
    int levels;                  /* built: 0 .. levels */
    double border[4];            /* WT_WRAP_BORDER: the value outside */
    wt_pyr_level lv[WT_PYRAMID_MAX_LEVELS + 1];   /* level (j, j) */
    /* Anisotropic levels (jx, jy), jx != jy: lattice steps 2^jx along u and
     * 2^jy along v, built on demand (NULL until then). */
    wt_pyr_level *off[WT_PYRAMID_MAX_LEVELS + 1][WT_PYRAMID_MAX_LEVELS + 1];
    size_t bytes;
    struct wt_pyramid *next;     /* the texture's list of pyramids (lib/texture/texture.c) */
} wt_pyramid;

/* Level 0 from a pw x ph image (planes: channels planes of pw * ph floats,
 * the texels or, for the D6 model, the V0 coefficients). Periodic and
 * mirror wraps take the image as one period (mirror: its 2w x 2h extension);
 * clamp and border the w x h texture (pw = w, ph = h) extended by the wrap.
 * The D6 model needs a periodic image. */
wt_status wt_pyramid_create(wt_texel_model model, wt_wrap wrap, const float *planes, size_t pw,
                            size_t ph, int channels, const float border[4], wt_pyramid **out);
void wt_pyramid_free(wt_pyramid *p);
/* Builds levels up to `levels` (no-op when built already). */
wt_status wt_pyramid_extend(wt_pyramid *p, int levels);
/* Builds level (jx, jy) and what it is made from: the isotropic level
 * min(jx, jy), then passes along the other axis. */
wt_status wt_pyramid_require(wt_pyramid *p, int jx, int jy);

/* ---- Sheared textures: T_s(m) = T(m_u + s m_v, m_v) for an integer s, or
 * (transposed) T_t(m) = T(m_u, m_v + t m_u), a re-indexing of the texels
 * (lib/methods/interp_shear.c). Index 0 is no shear; 1 .. 2 MAX are s = -MAX .. -1,
 * 1 .. MAX; 2 MAX + 1 .. 4 MAX the transposed family's. */
#define WT_SHEAR_MAX 16
#define WT_SHEAR_COUNT (1 + 4 * WT_SHEAR_MAX)
/* A sheared period longer than this many periods is not built (sizes whose
 * shear closes late: 451 x 300 with s = 1 repeats after 451 periods). */
#define WT_SHEAR_MAX_PERIODS 8
/* A sheared texture's warp asks its pyramid for no level whose cell,
 * 2^(jx + jy) texels, is below this (lib/methods/interp.c). The isotropic levels are
 * built one from the next, from level 0, so this spares the finest
 * anisotropic levels only; the memory estimate of the shears' budget
 * counts just the levels asked for. */
#define WT_SHEAR_FINEST_CELL 4
void wt_shear_of_index(int idx, int *transposed, int *s);   /* 0, 0 for index 0 */
int wt_shear_index(int transposed, int s);                  /* s != 0, |s| <= MAX */
/* How many periods the sheared texture's period spans along the axis the
 * shear extends: pw / gcd(pw, s ph mod pw) (transposed: ph / gcd(ph, t pw
 * mod ph)). */
size_t wt_shear_period_factor(int transposed, int s, size_t pw, size_t ph);
/* The sheared texture's period from the texture's (channels planes of pw *
 * ph floats): *out (malloc'd) of *out_pw x *out_ph. WT_ERR_SIZE beyond
 * WT_SHEAR_MAX_PERIODS. */
wt_status wt_shear_planes(int idx, const float *planes, size_t pw, size_t ph, int channels,
                          float **out, size_t *out_pw, size_t *out_ph);

/* Level (jx, jy), NULL when not built. */
static inline const wt_pyr_level *wt_pyramid_band(const wt_pyramid *p, int jx, int jy)
{
    if (jx < 0 || jy < 0 || jx > WT_PYRAMID_MAX_LEVELS || jy > WT_PYRAMID_MAX_LEVELS)
        return NULL;
    if (jx == jy)
        return jx <= p->levels ? &p->lv[jx] : NULL;
    return p->off[jx][jy];
}

/* Entry of lattice index k on an axis; -1 (bounded, border) when outside. */
static inline int64_t wt_pyr_entry(const wt_pyr_axis *a, int64_t k, int clamp)
{
    if (a->bounded) {
        int64_t e = k - a->first;
        if (e < 0)
            return clamp ? 0 : -1;
        if (e >= a->n)
            return clamp ? a->n - 1 : -1;
        return e;
    } else {
        int64_t m = k % a->period;
        if (m < 0)
            m += a->period;
        return (a->t * m) % a->period / a->stride;
    }
}

/* Level (jx, jy) known to be built (a warp's own levels, built before it
 * started): no look at `levels`, which a concurrent warp may be raising. */
static inline const wt_pyr_level *wt_pyramid_band_built(const wt_pyramid *p, int jx, int jy)
{
    return jx == jy ? &p->lv[jx] : p->off[jx][jy];
}

/* G_j at lattice point (kx, ky) into out[0..channels). */
void wt_pyramid_value(const wt_pyramid *p, int level, int64_t kx, int64_t ky, double *out);
/* The same for level (jx, jy), which must be built. */
void wt_pyramid_value_aniso(const wt_pyramid *p, int jx, int jy, int64_t kx, int64_t ky,
                            double *out);

#endif
