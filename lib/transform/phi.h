/* The D6 scaling function at arbitrary points (lib/transform/phi.c). */
#ifndef WT_PHI_H
#define WT_PHI_H

/* phi(t), exact at dyadic points of step 2^-WT_PHI_TABLE_BITS, linear
 * between. */
#define WT_PHI_TABLE_BITS 12
double wt_phi(double t);

#endif
