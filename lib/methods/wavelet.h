/* Internal pieces of the wavelet method (paper section 6): the precomputed
 * representation of the interpolant rho, the filter built per pixel, and the
 * merge of Fig. 1. Coordinates here are wavelet coordinates t = u - 1/2
 * (texture coordinate minus half a texel), in which phi_{0,k} = phi(t - k).
 * docs/resampling.md states the design. */
#ifndef WT_WAVELET_H
#define WT_WAVELET_H

#include "merge/merge.h"
#include "methods/method.h"
#include "wavetex.h"

/* rho(t) = (1 + cos(pi t)) / 2 on [-1, 1], 0 elsewhere (paper Eq. 12). */
double wt_rho(double t);

/* A 1-D table: coefficients c[m], m = m0 .. m0 + n - 1. */
typedef struct wt_rho_table {
    int m0, n;
    double *c;
} wt_rho_table;

/* Level-0 coefficients of a patch of half-width 2^l whose centre sits at
 * fraction f = r 2^l (0 <= f < 1) past an integer:
 *     c[m] = < rho((t - f) / 2^l), phi(t - m) >.
 * Tables exist for WT_RHO_MIN_LEVEL <= l <= patch_levels; for l >= 0 only
 * r = 0. Computed on first use and kept (not thread-safe: one warp at a
 * time per scene). */
#define WT_RHO_MIN_LEVEL (-16)

typedef struct wt_rho_tables wt_rho_tables;
wt_rho_tables *wt_rho_tables_create(int patch_levels);
void wt_rho_tables_free(wt_rho_tables *t);
/* NULL on out of memory. */
const wt_rho_table *wt_rho_table_get(wt_rho_tables *t, int l, unsigned r);
/* The same coefficients by direct quadrature (no cache): for tests. */
wt_status wt_rho_coefficients(int l, double f, wt_rho_table *out);
void wt_rho_table_clear(wt_rho_table *t);

/* ---- The filter's representation for one pixel. */
typedef struct wt_filter_build wt_filter_build;

/* The representation itself, wt_filter_rep, is the merge's input
 * (lib/merge/merge.h). */

wt_filter_build *wt_filter_build_create(void);
void wt_filter_build_free(wt_filter_build *b);
/* Builds the filter representation of the pixel centred at (x0, y0) into
 * rep; near_integral is the integral of F_near (refinement stops when a
 * cell's error times its area is below refine_tol times it). rep's CRS
 * arrays are reused between calls (free them with wt_crs_free). */
wt_status wt_filter_build_run(wt_filter_build *b, const wt_scene *sc, wt_rho_tables *tables,
                              const wt_footprint *fp, double x0, double y0,
                              double near_integral, wt_filter_rep *rep, int *depth_reached);

/* The wavelet method's pixel (lib/methods/wavelet.c). Work buffers are per
 * thread. */
typedef struct wt_wavelet_work wt_wavelet_work;
wt_wavelet_work *wt_wavelet_work_create(const wt_scene *sc);   /* NULL: out of memory */
void wt_wavelet_work_free(wt_wavelet_work *w);
/* Builds the pixel's filter into the work (wt_wavelet_work_rep) and returns
 * what needs no merge: *weight = W_near, and in sum[] the part of the near
 * integral outside the texture (border, clamp), else 0. */
wt_status wt_pixel_wavelet_build(const wt_scene *sc, wt_wavelet_work *w, const wt_footprint *fp,
                                 double x0, double y0, double sum[4], double *weight,
                                 wt_pixel_stats *st);
/* Adds the C merge of the built filter with the texture into sum[]. */
void wt_pixel_wavelet_merge(const wt_scene *sc, const wt_wavelet_work *w, double sum[4],
                            wt_pixel_stats *st);
const wt_filter_rep *wt_wavelet_work_rep(const wt_wavelet_work *w);


#endif
