/* The interp method (docs/resampling.md, section 4): the warped filter in
 * the basis of D6's autocorrelation Phi, whose coefficients are samples.
 *
 * Per pixel: the level C from the footprint's short axis (the level rule),
 * F sampled on the level-C lattice over the footprint, and, where the
 * samples show that level C does not resolve F (edges of box and disc
 * filters, the horizon cut, strongly nonlinear mappings), details of the
 * interpolating transform at finer levels, kept where they exceed the
 * tolerance. The representation is a CRS per level (lattice rows, ascending
 * columns, coefficients times 4^j so that they are screen-space weights),
 * and the pixel is its sparse inner product with the texture's pyramid
 * (lib/texture/pyramid.h). */
#ifndef WT_INTERP_H
#define WT_INTERP_H

#include "texture/pyramid.h"
#include "scene/scene.h"

#include <stdint.h>

/* The level rule's relative slack (level_for in lib/methods/interp_filter.c; the
 * OpenCL kernels get the same value as a build option). */
#define WT_INTERP_LEVEL_SLACK 1e-9

/* One filter row of one level: entries first .. end - 1. */
/* One filter row of one level (level along u, level_y along v; equal
 * unless the pixel samples anisotropically, params.aniso_levels > 0). */
typedef struct wt_interp_seg {
    int32_t level, level_y;
    int64_t row;
    int32_t first, end;
} wt_interp_seg;

typedef struct wt_interp_rep {
    wt_interp_seg *seg;
    int64_t *col;
    double *val;        /* coefficient * 4^level: the entry's weight of a constant */
    size_t nseg, nent, cap_seg, cap_ent;
    int level;          /* the sampled level C (the finer of the two axes') */
    int level_x, level_y; /* the sampled level along u and along v */
    double weight;      /* sum of val: the near weight */
    double dropped;     /* sum of |val| of details computed and dropped, plus the
                           estimate for refinement stopped by max_depth */
    size_t samples;     /* evaluations of F */
    int incomplete;     /* a sheared scene lacked a level the pixel asked for
                           (interp_pixel, lib/methods/interp.c, then builds
                           it in the texture's own) */
} wt_interp_rep;

typedef struct wt_interp_work wt_interp_work;

wt_interp_work *wt_interp_work_create(void);   /* NULL: out of memory */
void wt_interp_work_free(wt_interp_work *w);
const wt_interp_rep *wt_interp_work_rep(const wt_interp_work *w);

/* sigma_eff: the scale in output pixels over which the prefilter varies
 * (the level rule's unit; lib/methods/interp_filter.c says why each). */
double wt_interp_filter_scale(const wt_prefilter *f);
/* Whether the level rule is the interpolation error of a smooth filter
 * (all built-in kinds but box, disc and a gaussian with sigma >= R/2, whose
 * sigma_eff is their radius's and whose edges are the details' work; user
 * functions are unknown): only
 * those spend the rule's error budget on one axis (wt_interp_levels_at). */
int wt_interp_filter_smooth(const wt_prefilter *f);
/* Whether the prefilter may be negative (lanczos3, mitchell, and user
 * functions, which are unknown). */
int wt_interp_filter_signed(const wt_prefilter *f);
/* The prefilter's jump at the edge of its support over its peak (1 for
 * box and disc, exp(-R^2 / 2 sigma^2) for the gaussian, 0 for the filters
 * that reach 0 continuously). */
double wt_interp_edge_ratio(const wt_prefilter *f);

/* The level rule at texture point (u, v), levels along u and v capped at
 * max_level: isotropic (aniso_levels = 0), the largest C >= 0 with
 * 2^C <= alpha * sigma_eff * s_min for both; else one per axis from the
 * Jacobian's column along it, |jx - jy| <= aniso_levels. 0 where the Jacobian
 * is not available. */
void wt_interp_levels_at(const wt_scene *sc, double u, double v, int max_level, int *jx,
                         int *jy);
/* The levels pixel (x0, y0) samples at, as its build chooses them: the
 * coarsest the rule asks at its probe and at four points inside the
 * prefilter's support, or the finest where the two differ by one. Returns
 * 0 when none of those points is near. */
int wt_interp_levels_of_pixel(const wt_scene *sc, double x0, double y0, int max_level,
                              int level[2]);
/* The pre-pass's view of pixel (x0, y0): 0 when none of its support is
 * near (it has no build: level and build all 0), else 1 with level[] as
 * wt_interp_levels_of_pixel's (zeros when it returns 0), build[4] the
 * levels its build samples at and refines to (finest x, y, then sampled x,
 * y; all 0 without a probe) and *has_probe, with the probe in (*u, *v). */
int wt_interp_pixel_levels(const wt_scene *sc, double x0, double y0, int max_level,
                           int level[2], int build[4], int *has_probe, double *u, double *v);

/* A pixel's plan (wt_scene.plan): build levels of 5 bits each (at most
 * WT_PYRAMID_MAX_LEVELS, 30), its shear index in 7, a bit that it is set. */
static inline uint32_t wt_interp_plan_make(const int build[4], int shear)
{
    return (uint32_t)build[0] | (uint32_t)build[1] << 5 | (uint32_t)build[2] << 10 |
           (uint32_t)build[3] << 15 | (uint32_t)shear << 20 | UINT32_C(1) << 31;
}
static inline int wt_interp_plan_shear(uint32_t plan)
{
    return (int)(plan >> 20 & 127);
}
/* fp's levels from the plan (fp from wt_interp_footprint). */
static inline void wt_interp_plan_apply(uint32_t plan, wt_footprint *fp)
{
    int t;
    for (t = 0; t < 4; t++)
        fp->levels[t] = (int)(plan >> (5 * t) & 31);
    fp->planned = 1;
}

/* The footprint of pixel (x0, y0) for a homography without
 * wt_footprint_of's search: the near part of the support square is the
 * square cut by one line (section 4 of docs/resampling.md), whose preimage
 * gives the box; sky and far weights by wt_footprint_far's quadrature when
 * the line cuts the square. Returns 0 (fp untouched) for user callbacks. */
int wt_interp_footprint(const wt_scene *sc, double x0, double y0, wt_footprint *fp);

/* The pixel's footprint as interp and the baselines take it: from the near
 * polygon (wt_interp_footprint, then the pre-pass's levels when `plan` is
 * not 0), else by wt_footprint_of's search. */
wt_status wt_interp_pixel_footprint(const wt_scene *sc, uint32_t plan, double x0, double y0,
                                    wt_footprint *fp);

/* Whether the level rule asks, at the pixel's probe or the four points of
 * wt_interp_levels_of_pixel, for a lattice finer
 * than the texels (magnification): the D6 model then integrates the pixel
 * like direct-d6, since its pyramid starts at the texel lattice. */
int wt_interp_subtexel(const wt_scene *sc, const wt_footprint *fp, double x0, double y0);

/* The probe of pixel (x0, y0), where its level rule is read: the centre's
 * preimage when it is near, else (a homography) the near polygon's vertex
 * mean. 0 when there is none. */
int wt_interp_probe(const wt_scene *sc, double x0, double y0, double *u, double *v);

/* The Jacobian of homography h at texture point (u, v), output pixels per
 * texel, row-major: J[0] = dx/du, J[1] = dx/dv, J[2] = dy/du, J[3] = dy/dv.
 * 0 where the point is not visible (W <= 0). */
int wt_interp_homography_jacobian(const double h[9], double u, double v, double J[4]);
/* The same for any mapping: central differences over 1e-3 texel for
 * callbacks. */
int wt_interp_map_jacobian(const wt_mapping *m, double u, double v, double J[4]);

/* ---- Integer shears (lib/methods/interp_shear.c; the sheared textures and the
 * index are lib/texture/pyramid.h's). */
/* M with H M the sheared texture's homography (the texture point of the
 * sheared one's point, a centre to a centre). */
void wt_interp_shear_matrix(int idx, double M[9]);
/* Whether the scene may use shear idx (params.interp_shear, and a sheared
 * period of at most WT_SHEAR_MAX_PERIODS periods). */
int wt_interp_shear_allowed(const wt_scene *sc, int idx);
/* Whether the scene's settings let any pixel be sheared (interp_shear > 0,
 * the texel model, a periodic or mirror wrap); the kind of mapping and the
 * levels are wt_interp_shear_choose's to check. */
int wt_interp_shears_apply(const wt_scene *sc);
/* The shear for pixel (x0, y0) of a homography scene: the one that at
 * least halves the samples the level rule asks at the probe, 0 for none
 * (or where shears do not apply: callbacks, clamp and border, the D6
 * model, isotropic levels). *saving (may be NULL): an estimate of the
 * samples it saves. */
int wt_interp_shear_choose(const wt_scene *sc, double x0, double y0, double *saving);
/* The same for the pixel whose probe (wt_interp_probe) is (u, v). */
int wt_interp_shear_at_probe(const wt_scene *sc, double u, double v, double *saving);

/* Builds the representation of pixel (x0, y0) into the work (levels capped
 * at max_level, the pyramid's). */
wt_status wt_interp_build(const wt_scene *sc, wt_interp_work *w, const wt_footprint *fp,
                          double x0, double y0, int max_level);

/* The sparse inner product with the pyramid: sum[c] += sum val * G. */
void wt_interp_merge(const wt_interp_rep *rep, const wt_pyramid *pyr, double sum[4]);

#endif
