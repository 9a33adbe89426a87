/* D6 filter arrays; the scalar constants live in d6.h. */
#include "common/d6.h"

const double wt_d6_h[6] = { WT_D6_H0, WT_D6_H1, WT_D6_H2, WT_D6_H3, WT_D6_H4, WT_D6_H5 };
const double wt_d6_g[6] = { WT_D6_H5, -WT_D6_H4, WT_D6_H3, -WT_D6_H2, WT_D6_H1, -WT_D6_H0 };
const double wt_d6_phi[6] = { 0.0, WT_D6_PHI1, WT_D6_PHI2, WT_D6_PHI3, WT_D6_PHI4, 0.0 };
