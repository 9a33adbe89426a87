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
 * (lib/pyramid.h). */
#ifndef WT_INTERP_H
#define WT_INTERP_H

#include "pyramid.h"
#include "resample.h"

#include <stdint.h>

/* One filter row of one level: entries first .. end - 1. */
typedef struct wt_interp_seg {
    int32_t level;
    int64_t row;
    int32_t first, end;
} wt_interp_seg;

typedef struct wt_interp_rep {
    wt_interp_seg *seg;
    int64_t *col;
    double *val;        /* coefficient * 4^level: the entry's weight of a constant */
    size_t nseg, nent, cap_seg, cap_ent;
    int level;          /* the sampled level C */
    double weight;      /* sum of val: the near weight */
    double dropped;     /* sum of |val| of details computed and dropped, plus the
                           estimate for refinement stopped by max_depth */
    size_t samples;     /* evaluations of F */
} wt_interp_rep;

typedef struct wt_interp_work wt_interp_work;

wt_interp_work *wt_interp_work_create(void);   /* NULL: out of memory */
void wt_interp_work_free(wt_interp_work *w);
const wt_interp_rep *wt_interp_work_rep(const wt_interp_work *w);

/* The level rule at texture point (u, v): the largest C >= 0 with
 * 2^C <= alpha * sigma_eff * s_min, capped at max_level; 0 where the
 * Jacobian is not available. */
int wt_interp_level_at(const wt_scene *sc, double u, double v, int max_level);
/* The level rule at output pixel centre (x0, y0): -1 when the centre has no
 * near preimage (the pixel's level then comes from its footprint). */
int wt_interp_level_of_pixel(const wt_scene *sc, double x0, double y0, int max_level);

/* Builds the representation of pixel (x0, y0) into the work (levels capped
 * at max_level, the pyramid's). */
wt_status wt_interp_build(const wt_scene *sc, wt_interp_work *w, const wt_footprint *fp,
                          double x0, double y0, int max_level);

/* The sparse inner product with the pyramid: sum[c] += sum val * G. */
void wt_interp_merge(const wt_interp_rep *rep, const wt_pyramid *pyr, double sum[4]);

#endif
