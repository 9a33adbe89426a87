/* The precomputed wavelet representation of the interpolant rho (paper
 * section 6.1), reindexed per patch. A patch of half-width 2^l at a dyadic
 * position has, at level 0, the coefficients of one table shifted by an
 * integer (l >= 0) or one of 2^-l tables (l < 0, the fraction of the
 * position); coarser patches reuse the l = patch_levels table scaled by
 * 2^(j/2) at level j = l - patch_levels (lib/methods/wavelet_filter.c). */
#include "methods/wavelet.h"
#include "transform/phi.h"

#include <math.h>
#include <stdlib.h>

#define RHO_PI 3.14159265358979323846

double wt_rho(double t)
{
    if (t <= -1.0 || t >= 1.0)
        return 0.0;
    return 0.5 * (1.0 + cos(RHO_PI * t));
}

void wt_rho_table_clear(wt_rho_table *t)
{
    if (!t)
        return;
    free(t->c);
    t->c = NULL;
    t->n = 0;
}

/* c[m] = integral of rho((t - f)/s) phi(t - m) dt by the trapezoid rule on a
 * dyadic grid fine enough that phi is read at its exact dyadic values (step
 * 2^-WT_PHI_TABLE_BITS) for patches wider than 2^-4, and 256 steps across
 * smaller ones. rho is C1 and vanishes with its slope at both ends, so the
 * end terms drop out. */
wt_status wt_rho_coefficients(int l, double f, wt_rho_table *out)
{
    double s = ldexp(1.0, l), step = ldexp(1.0, -WT_PHI_TABLE_BITS);
    double lo = f - s, hi = f + s;
    long nodes, i;
    int m;
    out->c = NULL;
    out->n = 0;
    if (step > s / 256.0)
        step = s / 256.0;
    out->m0 = (int)floor(lo) - 5;
    out->n = (int)ceil(hi) - out->m0 + 1;
    out->c = calloc((size_t)out->n, sizeof *out->c);
    if (!out->c)
        return WT_ERR_OUT_OF_MEMORY;
    nodes = (long)floor((hi - lo) / step + 0.5);
    for (i = 1; i < nodes; i++) {
        double t = lo + (double)i * step, w = wt_rho((t - f) / s) * step;
        int mlo = (int)floor(t) - 4, mhi = (int)floor(t);
        for (m = mlo; m <= mhi; m++)
            out->c[m - out->m0] += w * wt_phi(t - m);
    }
    return WT_OK;
}

struct wt_rho_tables {
    int patch_levels;
    /* l in [WT_RHO_MIN_LEVEL, patch_levels]; for l < 0, 2^-l fractions. */
    wt_rho_table *by_level[WT_MAX_LEVELS - WT_RHO_MIN_LEVEL + 1];
    unsigned count[WT_MAX_LEVELS - WT_RHO_MIN_LEVEL + 1];
};

wt_rho_tables *wt_rho_tables_create(int patch_levels)
{
    wt_rho_tables *t = calloc(1, sizeof *t);
    if (t)
        t->patch_levels = patch_levels;
    return t;
}

void wt_rho_tables_free(wt_rho_tables *t)
{
    size_t i;
    unsigned r;
    if (!t)
        return;
    for (i = 0; i < sizeof t->by_level / sizeof t->by_level[0]; i++) {
        if (!t->by_level[i])
            continue;
        for (r = 0; r < t->count[i]; r++)
            wt_rho_table_clear(&t->by_level[i][r]);
        free(t->by_level[i]);
    }
    free(t);
}

const wt_rho_table *wt_rho_table_get(wt_rho_tables *t, int l, unsigned r)
{
    int slot = l - WT_RHO_MIN_LEVEL;
    wt_rho_table *e;
    if (l < WT_RHO_MIN_LEVEL || l > t->patch_levels)
        return NULL;
    if (!t->by_level[slot]) {
        unsigned count = l < 0 ? 1u << (unsigned)(-l) : 1u;
        t->by_level[slot] = calloc(count, sizeof *t->by_level[slot]);
        if (!t->by_level[slot])
            return NULL;
        t->count[slot] = count;
    }
    if (r >= t->count[slot])
        return NULL;
    e = &t->by_level[slot][r];
    if (!e->c && wt_rho_coefficients(l, l < 0 ? ldexp((double)r, l) : 0.0, e) != WT_OK)
        return NULL;
    return e;
}
