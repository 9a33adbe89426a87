/* libFuzzer harness: the mapping constructors from arbitrary doubles (any
 * bit pattern). A homography accepted must have a finite inverse whose
 * product with H is the identity up to scale, checked on a point; a
 * perspective accepted must send its four source points to their
 * destinations. */
#include "fuzz_util.h"
#include "wavetex.h"

#include <math.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* x = H p, homogeneous, divided by w; 0 where w is 0 or not finite. */
static int apply(const double h[9], double u, double v, double *x, double *y)
{
    double w = h[6] * u + h[7] * v + h[8];
    if (!(w != 0) || !isfinite(w))
        return 0;
    *x = (h[0] * u + h[1] * v + h[2]) / w;
    *y = (h[3] * u + h[4] * v + h[5]) / w;
    return isfinite(*x) && isfinite(*y);
}

/* ||H||_inf ||H^-1||_inf of an accepted mapping, as given. */
static double condition(const wt_mapping *m)
{
    double nh = 0, ni = 0;
    int r;
    for (r = 0; r < 3; r++) {
        nh = fmax(nh, fabs(m->h[3 * r]) + fabs(m->h[3 * r + 1]) + fabs(m->h[3 * r + 2]));
        ni = fmax(ni, fabs(m->hinv[3 * r]) + fabs(m->hinv[3 * r + 1]) + fabs(m->hinv[3 * r + 2]));
    }
    return nh * ni;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_bytes b = { data, size };
    const int mode = fuzz_u8(&b) % 3;
    double h[9], src[8], dst[8];
    wt_mapping m;
    int i, k;
    if (mode == 0) {
        for (i = 0; i < 9; i++)
            h[i] = fuzz_double_bits(&b);
    } else if (mode == 1) {
        /* near-singular and badly scaled matrices: small integers times a
         * common power of two */
        int e = (int)fuzz_range(&b, -1000, 1000);
        for (i = 0; i < 9; i++)
            h[i] = ldexp((double)fuzz_range(&b, -3, 3), e);
    } else {
        for (i = 0; i < 8; i++) {
            src[i] = fuzz_u8(&b) & 1 ? fuzz_double_bits(&b) : (double)fuzz_range(&b, -8, 8);
            dst[i] = fuzz_u8(&b) & 1 ? fuzz_double_bits(&b) : (double)fuzz_range(&b, -8, 8);
        }
        if (wt_mapping_perspective(NULL, src, dst, &m) == WT_OK) {
            for (i = 0; i < 9; i++)
                if (!isfinite(m.h[i]) || !isfinite(m.hinv[i]))
                    fuzz_fail("perspective: H or its inverse not finite", m.h, 9);
            double big = 0;
            for (i = 0; i < 8; i++)
                big = fmax(big, fmax(fabs(src[i]), fabs(dst[i])));
            /* Points meeting their destinations: checked where every
             * coordinate is moderate (a set mixing 1e161 with 8 determines
             * its small points only to 1e161 times double's precision) and
             * the solved H's condition number is at most 1e8 (two points 2
             * apart sent 1.5e-8 apart make the solve lose 8 digits). */
            for (i = 0; i < 4 && big < 1e6 && condition(&m) <= 1e8; i++) {
                double x, y, scale;
                if (!apply(m.h, src[2 * i], src[2 * i + 1], &x, &y))
                    continue;   /* a point at the mapping's horizon */
                /* the set's magnitude, not the point's own: a fit's error is
                 * relative to the largest coordinate it solves for (a point
                 * at 7e-9 beside one at 4.6e5 misses by 1e-6, a fuzz input) */
                for (scale = 1, k = 0; k < 8; k++)
                    scale = fmax(scale, 1 + fabs(dst[k]));
                if (fabs(x - dst[2 * i]) > 1e-6 * scale || fabs(y - dst[2 * i + 1]) > 1e-6 * scale)
                    if (fabs(dst[2 * i]) < 1e12 && fabs(dst[2 * i + 1]) < 1e12 &&
                        fabs(src[2 * i]) < 1e12 && fabs(src[2 * i + 1]) < 1e12) {
                        double v[16];
                        memcpy(v, src, sizeof src);
                        memcpy(v + 8, dst, sizeof dst);
                        fuzz_fail("perspective: a point misses its destination", v, 16);
                    }
            }
        }
        return 0;
    }
    if (wt_mapping_homography(NULL, h, &m) == WT_OK) {
        double x, y, u, v;
        for (i = 0; i < 9; i++)
            if (!isfinite(m.hinv[i]))
                fuzz_fail("homography: inverse not finite", h, 9);
        /* H^-1 H p = p on a point both map finitely (relative to their size) */
        double lo = INFINITY, hi = 0;
        for (i = 0; i < 9; i++)
            if (m.h[i] != 0) {
                lo = fmin(lo, fabs(m.h[i]));
                hi = fmax(hi, fabs(m.h[i]));
            }
        /* Only for matrices whose entries lie within 1e12 of each other,
         * whose condition number (as given) is at most 1e8, so that the
         * round trip keeps 1e-8 of p (double's 1e-16 times it), and whose
         * mapped point is representable: with entries from 1 down to
         * 1e-150, or rows parallel to 1e-9, the map sends the unit square
         * onto nearly a line, and no inverse recovers p from its image to
         * 1e-3. Such matrices are checked above for a finite inverse. */
        if (lo >= 1e-12 * hi && condition(&m) <= 1e8 && apply(m.h, 0.5, 0.25, &x, &y) &&
            apply(m.hinv, x, y, &u, &v) &&
            fabs(x) < 1e100 && fabs(y) < 1e100 && fabs(x) > 1e-100 && fabs(y) > 1e-100 &&
            (fabs(u - 0.5) > 1e-3 || fabs(v - 0.25) > 1e-3))
            fuzz_fail("homography: H^-1 H p is not p", h, 9);
    }
    return 0;
}
