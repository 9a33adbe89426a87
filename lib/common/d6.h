/* D6 (Daubechies, 3 vanishing moments) constants at full precision, in one
 * place. Values verified against PyWavelets 'db3' and closed forms; see
 * docs/math.md and shared notes. */
#ifndef WT_D6_H
#define WT_D6_H

/* Low-pass synthesis filter h = PyWavelets rec_lo; sum h = sqrt(2), sum h^2 = 1. */
#define WT_D6_H0  0.33267055295008263
#define WT_D6_H1  0.80689150931109250
#define WT_D6_H2  0.45987750211849154
#define WT_D6_H3 -0.13501102001025458
#define WT_D6_H4 -0.08544127388202666
#define WT_D6_H5  0.03522629188570953

/* Lifting factorisation (Daubechies & Sweldens 1998), even samples s, odd d:
 *   s[l] += A d[l];  d[l] += B s[l+1] + B1 s[l];
 *   s[l] += G d[l] + G1 d[l-1];  d[l] += D s[l];  a = Z s;  c = -d / Z.
 * The result (a, c) at l is PyWavelets' periodized index l, i.e. the natural
 * coefficient at l - 1 (see docs/math.md). */
#define WT_D6_A   -0.41228659505180555431
#define WT_D6_B   -1.56513627963083462359
#define WT_D6_B1   0.35238765767485546932
#define WT_D6_G    0.02845908957971689586
#define WT_D6_G1   0.49215184488773900096
#define WT_D6_D   -0.38962038997193677800
#define WT_D6_Z    1.91820294623953488323
#define WT_D6_ZINV 0.52132127205852251359

/* Scaling function at the integers (support [0, 5]; phi(0) = phi(5) = 0), sum 1. */
/* Eigenvector (eigenvalue 1) of M[n][m] = sqrt(2) h[2n - m], n, m = 1..4,
 * normalised to sum 1, to double precision (power iteration in double). */
#define WT_D6_PHI1  1.2863350694256965
#define WT_D6_PHI2 -0.3858369610458755
#define WT_D6_PHI3  0.09526754600378079
#define WT_D6_PHI4  0.004234345616398084

/* The D6 two-scale filters as arrays (lib/common/d6.c). */
extern const double wt_d6_h[6];      /* low-pass  h[k] */
extern const double wt_d6_g[6];      /* high-pass g[k] = (-1)^k h[5-k] (rec_hi) */
extern const double wt_d6_phi[6];    /* phi(0..5) */

#endif
