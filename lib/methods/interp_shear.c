/* Integer shears of the texture for the interp method (docs/resampling.md,
 * section 4, "Footprints along a diagonal").
 *
 * The pyramid's lattices are axis-aligned: a footprint stretched along an
 * axis samples at its own scale along each (anisotropic levels), but one
 * stretched along a diagonal must sample at its short axis's scale along
 * both, and its samples grow with the anisotropy. With an integer s the
 * shear S = [[1, s], [0, 1]] maps texels to texels: texel n = S m of the
 * texture is texel m of the sheared texture T_s(m) = T(S m), a re-indexing,
 * so a pixel's texel-centre sum is the same sum over T_s with the filter
 * warped through H M, where M = [[1, s, -s/2], [0, 1, 0], [0, 0, 1]] takes
 * the centre m + 1/2 to S m + 1/2. A footprint along (s, 1) lies along v in
 * T_s, where the anisotropic levels follow it. The transposed family
 * S = [[1, 0], [t, 1]] (T_t(m) = T(m_u, m_v + t m_u), M = [[1, 0, 0], [t, 1,
 * -t/2], [0, 0, 1]]) puts a footprint along (1, t) along u. Between them
 * the directions atan(k) and atan(1/k) are exact; the largest miss is about
 * 9 degrees (between 26.6 and 45).
 *
 * The sheared textures themselves, and the index of a shear, are the
 * pyramid's (lib/texture/pyramid.h, wt_shear_planes); this file chooses a pixel's. */
#include "methods/interp.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

void wt_interp_shear_matrix(int idx, double M[9])
{
    int transposed, s;
    wt_shear_of_index(idx, &transposed, &s);
    memset(M, 0, 9 * sizeof *M);
    M[0] = M[4] = M[8] = 1;
    if (transposed) {
        M[3] = s;
        M[5] = -0.5 * s;
    } else {
        M[1] = s;
        M[2] = -0.5 * s;
    }
}

int wt_interp_shears_apply(const wt_scene *sc)
{
    return sc->params.interp_shear > 0 && sc->params.model == WT_MODEL_TEXEL &&
           sc->tex.wrap != WT_WRAP_CLAMP && sc->tex.wrap != WT_WRAP_BORDER;
}

int wt_interp_shear_allowed(const wt_scene *sc, int idx)
{
    int transposed, s;
    if (idx <= 0 || idx >= WT_SHEAR_COUNT)
        return 0;
    wt_shear_of_index(idx, &transposed, &s);
    return abs(s) <= sc->params.interp_shear &&
           wt_shear_period_factor(transposed, s, sc->tex.pw, sc->tex.ph) <= WT_SHEAR_MAX_PERIODS;
}

/* The lattice cell's area, in texels, that the level rule gives a pixel
 * whose Jacobian columns have norms na and nb (output pixels per texel):
 * steps alpha sigma_eff / n, at least 1 (magnified: the texel lattice), at
 * most 2^aniso_levels apart. The samples go as the footprint's area (the
 * shears' invariant) over this. */
static double cell_area(double k, double cap, double na, double nb)
{
    double su = na > 0 ? fmax(1.0, k / na) : 1, sv = nb > 0 ? fmax(1.0, k / nb) : 1;
    if (su > cap * sv)
        su = cap * sv;
    if (sv > cap * su)
        sv = cap * su;
    return su * sv;
}

int wt_interp_shear_choose(const wt_scene *sc, double x0, double y0, double *saving)
{
    double u, v;
    if (saving)
        *saving = 0;
    if (!wt_interp_shears_apply(sc) || sc->map.forward || sc->params.aniso_levels == 0 ||
        !wt_interp_probe(sc, x0, y0, &u, &v))
        return 0;
    return wt_interp_shear_at_probe(sc, u, v, saving);
}

int wt_interp_shear_at_probe(const wt_scene *sc, double u, double v, double *saving)
{
    const double k = sc->params.interp_alpha * wt_interp_filter_scale(&sc->filter);
    const double cap = (double)((int64_t)1 << sc->params.aniso_levels);
    double J[4], a[2], b[2], aa, bb, ab, na, nb, best, area, plain;
    int s, t, idx = 0;
    if (saving)
        *saving = 0;
    if (!wt_interp_shears_apply(sc) || sc->map.forward || sc->params.aniso_levels == 0 ||
        !wt_interp_homography_jacobian(sc->map.h, u, v, J))
        return 0;
    /* The Jacobian's columns at the probe (output pixels per texel along u
     * and v); sheared, they are a and s a + b (or a + t b and b). */
    a[0] = J[0];
    a[1] = J[2];
    b[0] = J[1];
    b[1] = J[3];
    aa = a[0] * a[0] + a[1] * a[1];
    bb = b[0] * b[0] + b[1] * b[1];
    ab = a[0] * b[0] + a[1] * b[1];
    na = sqrt(aa);
    nb = sqrt(bb);
    if (!(na > 0) || !(nb > 0) || !isfinite(na * nb))
        return 0;
    /* A shear where its cell is at least twice the plain one's (the samples
     * halve) and at least WT_SHEAR_FINEST_CELL texels, the finest its
     * pyramid is asked for. */
    plain = cell_area(k, cap, na, nb);
    best = fmax(2 * plain, WT_SHEAR_FINEST_CELL);
    s = (int)lround(fmin(fmax(-ab / aa, -WT_SHEAR_MAX), WT_SHEAR_MAX));
    t = (int)lround(fmin(fmax(-ab / bb, -WT_SHEAR_MAX), WT_SHEAR_MAX));
    if (s != 0 && wt_interp_shear_allowed(sc, wt_shear_index(0, s))) {
        area = cell_area(k, cap, na, sqrt(fmax(0.0, s * s * aa + 2 * s * ab + bb)));
        if (area >= best) {
            best = area;
            idx = wt_shear_index(0, s);
        }
    }
    if (t != 0 && wt_interp_shear_allowed(sc, wt_shear_index(1, t))) {
        area = cell_area(k, cap, sqrt(fmax(0.0, aa + 2 * t * ab + t * t * bb)), nb);
        if (area > best || (area >= best && idx == 0)) {
            best = area;
            idx = wt_shear_index(1, t);
        }
    }
    if (idx && saving) {
        /* The samples saved: the footprint's area in texels, (2 R)^2 over
         * |det D tau| = |a x b|, over each cell. */
        const double side = 2 * sc->filter_half_side;
        *saving = side * side / fabs(a[0] * b[1] - a[1] * b[0]) * (1 / plain - 1 / best);
    }
    return idx;
}
