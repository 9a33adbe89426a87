/* The initial projection of paper Eq. (8) and its exact inverse.
 *
 * Forward (samples -> V0 coefficients), periodic with period n:
 *     T0[k] = sum_{n=1..4} phi(n) T[k + n]            (phi(0) = phi(5) = 0)
 * With S the shift (S x)[k] = x[k + 1] this is P = S q(S), where
 * q(z) = phi1 + phi2 z + phi3 z^2 + phi4 z^3. The roots of q all lie outside
 * the unit circle (|z| >= 3.39), so 1/q(z) = sum_m c_m z^m converges
 * geometrically and the inverse is a one-sided filter:
 *     T[k] = sum_{m>=0} c_m T0[k - 1 + m]
 * c_m < 3.39^-m / phi1, so WT_PROJ_TAPS terms reach below double rounding;
 * indices wrap mod n, which folds the series exactly for short periods. */
#include "common/d6.h"
#include "wavetex.h"

#include <stdlib.h>
#include <string.h>

#define WT_PROJ_TAPS 40

/* Power series of 1/q: c_0 = 1/phi1, c_m = -(phi2 c_{m-1} + phi3 c_{m-2}
 * + phi4 c_{m-3}) / phi1. Stable: every mode decays like 1/|root|^m. */
static void inverse_taps(double c[WT_PROJ_TAPS])
{
    const double p1 = WT_D6_PHI1, p2 = WT_D6_PHI2, p3 = WT_D6_PHI3, p4 = WT_D6_PHI4;
    int m;
    for (m = 0; m < WT_PROJ_TAPS; m++) {
        double acc = (m == 0) ? 1.0 : 0.0;
        if (m >= 1) acc -= p2 * c[m - 1];
        if (m >= 2) acc -= p3 * c[m - 2];
        if (m >= 3) acc -= p4 * c[m - 3];
        c[m] = acc / p1;
    }
}

/* One strided sequence; tmp holds n elements. */
static void project_1d(double *x, size_t step, size_t n, wt_direction dir,
                       const double *taps, double *tmp)
{
    size_t k, i;
    for (k = 0; k < n; k++)
        tmp[k] = x[k * step];
    if (dir == WT_FORWARD) {
        for (k = 0; k < n; k++) {
            double acc = 0;
            for (i = 1; i <= 4; i++)
                acc += wt_d6_phi[i] * tmp[(k + i) % n];
            x[k * step] = acc;
        }
    } else {
        for (k = 0; k < n; k++) {
            double acc = 0;
            size_t idx = (k + n - 1) % n;   /* k - 1 + m for m = 0 */
            for (i = 0; i < WT_PROJ_TAPS; i++) {
                acc += taps[i] * tmp[idx];
                if (++idx == n)
                    idx = 0;
            }
            x[k * step] = acc;
        }
    }
}

static int bad_dims(size_t w, size_t h)
{
    return w == 0 || h == 0 || w > WT_MAX_SIDE || h > WT_MAX_SIDE || w * h > 4 * WT_MAX_PIXELS;
}

wt_status wt_projection_1d(wt_direction direction, double *x, size_t n)
{
    double taps[WT_PROJ_TAPS], *tmp;
    if (!x)
        return WT_ERR_NULL;
    if (bad_dims(n, 1))
        return WT_ERR_SIZE;
    if (direction != WT_FORWARD && direction != WT_INVERSE)
        return WT_ERR_INVALID_ARGUMENT;
    tmp = malloc(n * sizeof *tmp);
    if (!tmp)
        return WT_ERR_OUT_OF_MEMORY;
    inverse_taps(taps);
    project_1d(x, 1, n, direction, taps, tmp);
    free(tmp);
    return WT_OK;
}

/* Separable: rows (x) then columns (y); the two commute. */
wt_status wt_projection(wt_direction direction, double *plane, size_t width, size_t height)
{
    double taps[WT_PROJ_TAPS], *tmp;
    size_t y, x;
    if (!plane)
        return WT_ERR_NULL;
    if (bad_dims(width, height))
        return WT_ERR_SIZE;
    if (direction != WT_FORWARD && direction != WT_INVERSE)
        return WT_ERR_INVALID_ARGUMENT;
    tmp = malloc((width > height ? width : height) * sizeof *tmp);
    if (!tmp)
        return WT_ERR_OUT_OF_MEMORY;
    inverse_taps(taps);
    for (y = 0; y < height; y++)
        project_1d(plane + y * width, 1, width, direction, taps, tmp);
    for (x = 0; x < width; x++)
        project_1d(plane + x, width, height, direction, taps, tmp);
    free(tmp);
    return WT_OK;
}
