/* The D6 scaling function at arbitrary points: a table at the dyadic points
 * m 2^-B of [0, 5] (B = WT_PHI_TABLE_BITS), linear interpolation between.
 * The table is exact (to double rounding) at its nodes: it starts from phi
 * at the integers (lib/common/d6.h) and fills each finer level from the coarser one
 * by the two-scale relation phi(t) = sqrt 2 sum_k h[k] phi(2t - k), whose
 * right-hand side only needs nodes of the previous level. */
#include "transform/phi.h"
#include "common/d6.h"

#include <math.h>
#include <pthread.h>

#define PHI_SCALE (1 << WT_PHI_TABLE_BITS)   /* nodes per unit */
#define PHI_NODES (5 * PHI_SCALE + 1)        /* t = 0 .. 5 inclusive */

static double phi_tab[PHI_NODES];
/* pthread_once makes the first call from any thread build the table once;
 * later calls only read it. */
static pthread_once_t phi_once = PTHREAD_ONCE_INIT;

static double node(long i)
{
    return (i <= 0 || i >= PHI_NODES - 1) ? 0.0 : phi_tab[i];
}

static void build_table(void)
{
    const double s2 = sqrt(2.0);
    long i;
    int k, level;
    for (i = 0; i < PHI_NODES; i++)
        phi_tab[i] = 0.0;
    for (k = 0; k <= 5; k++)
        phi_tab[(long)k * PHI_SCALE] = wt_d6_phi[k];
    /* Level L adds the odd multiples of step = 2^(B - L); phi(2t - k) at
     * those points is at index 2i - k 2^B, an even multiple of step, i.e. a
     * node of level L - 1. */
    for (level = 1; level <= WT_PHI_TABLE_BITS; level++) {
        long step = (long)PHI_SCALE >> level;
        for (i = step; i < PHI_NODES - 1; i += 2 * step) {
            double sum = 0;
            for (k = 0; k < 6; k++)
                sum += wt_d6_h[k] * node(2 * i - (long)k * PHI_SCALE);
            phi_tab[i] = s2 * sum;
        }
    }
}

double wt_phi(double t)
{
    double x, f;
    long i;
    pthread_once(&phi_once, build_table);
    if (!(t > 0.0 && t < 5.0))
        return 0.0;
    x = t * PHI_SCALE;
    i = (long)x;   /* floor: x > 0 */
    f = x - (double)i;
    return phi_tab[i] + f * (node(i + 1) - phi_tab[i]);
}
