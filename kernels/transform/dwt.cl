/* One level of the periodic D6 lifting transform, separable passes over the
 * top-left w x h block of a plane with row stride `stride` (elements).
 *
 * Built with -DREAL=float, or -DREAL=double -DWT_FP64. The WT_D6_* lifting
 * constants come from lib/common/d6.h through the prelude wt_cl_program puts ahead of
 * this file. Each work-item produces one output pair and recomputes the few
 * lifting intermediates of its neighbours that it needs, so a pass is one
 * kernel with no barriers (pure lifting steps, not a convolution).
 *
 * Forward, per 1-D line of n = 2 * m samples, s[l] = x[2l], d[l] = x[2l+1],
 * indices mod m:
 *   s1[l] = s[l] + A d[l]
 *   d1[l] = d[l] + B s1[l+1] + B1 s1[l]
 *   s2[l] = s1[l] + G d1[l] + G1 d1[l-1]
 *   d2[l] = d1[l] + D s2[l]
 *   out[l] = Z s2[l+1],  out[m + l] = -d2[l+1] / Z    ("natural" indexing)
 * so output pair l reads x[2l .. 2l+5]. The inverse undoes the steps in
 * reverse order; its pair l reads approximations and details l-2 .. l.
 */
#ifdef WT_FORCE_BUILD_ERROR
#error forced build error for tests
#endif

#ifndef REAL
#error define REAL: -DREAL=float or -DREAL=double -DWT_FP64
#endif

#ifdef WT_FP64
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#define K(c) (c)
#else
/* Float literals: a double constant would need cl_khr_fp64 (a warning, so an
 * error under -Werror, on devices without it). */
#define K_CAT(a, b) a##b
#define K_F(c) (K_CAT(c, f))
#define K(c) K_F(c)
#endif

#define LA K(WT_D6_A)
#define LB K(WT_D6_B)
#define LB1 K(WT_D6_B1)
#define LG K(WT_D6_G)
#define LG1 K(WT_D6_G1)
#define LD K(WT_D6_D)
#define LZ K(WT_D6_Z)
#define LZINV K(WT_D6_ZINV)

/* Forward pair from (s, d) at l, l+1, l+2. */
void fwd_pair(REAL s0, REAL d0, REAL s1, REAL d1, REAL s2, REAL d2, REAL *a, REAL *c);
void fwd_pair(REAL s0, REAL d0, REAL s1, REAL d1, REAL s2, REAL d2, REAL *a, REAL *c)
{
    REAL t0 = s0 + LA * d0;        /* s1[l]   */
    REAL t1 = s1 + LA * d1;        /* s1[l+1] */
    REAL t2 = s2 + LA * d2;        /* s1[l+2] */
    REAL e0 = d0 + LB * t1 + LB1 * t0; /* d1[l]   */
    REAL e1 = d1 + LB * t2 + LB1 * t1; /* d1[l+1] */
    REAL u1 = t1 + LG * e1 + LG1 * e0; /* s2[l+1] */
    REAL v1 = e1 + LD * u1;            /* d2[l+1] */
    *a = LZ * u1;
    *c = -v1 * LZINV;
}

/* Inverse pair: (a, c) at l-2, l-1, l -> x[2l], x[2l+1]. */
void inv_pair(REAL a0, REAL c0, REAL a1, REAL c1, REAL a2, REAL c2, REAL *xe, REAL *xo);
void inv_pair(REAL a0, REAL c0, REAL a1, REAL c1, REAL a2, REAL c2, REAL *xe, REAL *xo)
{
    REAL u0 = a0 * LZINV, v0 = -LZ * c0; /* s2, d2 at l-1 */
    REAL u1 = a1 * LZINV, v1 = -LZ * c1; /* at l   */
    REAL u2 = a2 * LZINV, v2 = -LZ * c2; /* at l+1 */
    REAL e0 = v0 - LD * u0;              /* d1[l-1] */
    REAL e1 = v1 - LD * u1;              /* d1[l]   */
    REAL e2 = v2 - LD * u2;              /* d1[l+1] */
    REAL t1 = u1 - LG * e1 - LG1 * e0;   /* s1[l]   */
    REAL t2 = u2 - LG * e2 - LG1 * e1;   /* s1[l+1] */
    REAL d = e1 - LB * t2 - LB1 * t1;    /* d[l] */
    *xo = d;
    *xe = t1 - LA * d;                   /* s[l] */
}

/* Row pass: work-item (l, y), l along x so neighbours read neighbouring memory. */
kernel void dwt_rows_fwd(global const REAL *src, global REAL *dst, uint stride, uint w, uint h)
{
    uint l = get_global_id(0), y = get_global_id(1), m = w / 2;
    uint l1, l2;
    global const REAL *in;
    REAL a, c;
    if (l >= m || y >= h)
        return;
    l1 = l + 1 == m ? 0 : l + 1;
    l2 = l1 + 1 == m ? 0 : l1 + 1;
    in = src + y * stride;
    fwd_pair(in[2 * l], in[2 * l + 1], in[2 * l1], in[2 * l1 + 1], in[2 * l2], in[2 * l2 + 1],
             &a, &c);
    dst[y * stride + l] = a;
    dst[y * stride + m + l] = c;
}

/* Column pass: work-item (x, l), x fastest so a row of work-items reads one
 * contiguous stretch of each input row. */
kernel void dwt_cols_fwd(global const REAL *src, global REAL *dst, uint stride, uint w, uint h)
{
    uint x = get_global_id(0), l = get_global_id(1), m = h / 2;
    uint l1, l2;
    REAL a, c;
    if (x >= w || l >= m)
        return;
    l1 = l + 1 == m ? 0 : l + 1;
    l2 = l1 + 1 == m ? 0 : l1 + 1;
    fwd_pair(src[(2 * l) * stride + x], src[(2 * l + 1) * stride + x],
             src[(2 * l1) * stride + x], src[(2 * l1 + 1) * stride + x],
             src[(2 * l2) * stride + x], src[(2 * l2 + 1) * stride + x], &a, &c);
    dst[l * stride + x] = a;
    dst[(m + l) * stride + x] = c;
}

kernel void dwt_rows_inv(global const REAL *src, global REAL *dst, uint stride, uint w, uint h)
{
    uint l = get_global_id(0), y = get_global_id(1), m = w / 2;
    uint p1, p2;
    global const REAL *in;
    REAL xe, xo;
    if (l >= m || y >= h)
        return;
    p1 = l == 0 ? m - 1 : l - 1;   /* l - 1 mod m */
    p2 = p1 == 0 ? m - 1 : p1 - 1; /* l - 2 mod m */
    in = src + y * stride;
    inv_pair(in[p2], in[m + p2], in[p1], in[m + p1], in[l], in[m + l], &xe, &xo);
    dst[y * stride + 2 * l] = xe;
    dst[y * stride + 2 * l + 1] = xo;
}

kernel void dwt_cols_inv(global const REAL *src, global REAL *dst, uint stride, uint w, uint h)
{
    uint x = get_global_id(0), l = get_global_id(1), m = h / 2;
    uint p1, p2;
    REAL xe, xo;
    if (x >= w || l >= m)
        return;
    p1 = l == 0 ? m - 1 : l - 1;
    p2 = p1 == 0 ? m - 1 : p1 - 1;
    inv_pair(src[p2 * stride + x], src[(m + p2) * stride + x], src[p1 * stride + x],
             src[(m + p1) * stride + x], src[l * stride + x], src[(m + l) * stride + x], &xe,
             &xo);
    dst[(2 * l) * stride + x] = xe;
    dst[(2 * l + 1) * stride + x] = xo;
}
