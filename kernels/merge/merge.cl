/* The per-pixel sparse merge of paper Fig. 1 (lib/merge/merge.c is the C
 * reference; lib/merge/merge_tile.h states the packed layout). One work-item per
 * output pixel: for each of its filter rows (segments), the texture row of
 * the same level, subband and row index is entered by binary search at the
 * segment's first column, then both sorted rows are walked together.
 *
 * WT_ACC_DOUBLE: double accumulators (needs cl_khr_fp64), the same sums in
 * the same order as the C merge. Otherwise float accumulators with Kahan
 * compensation. Contraction to fma is off so that the double path rounds
 * like the C code. */
#pragma OPENCL FP_CONTRACT OFF

/* The texture's channel count, fixed at build time so that the channel
 * loop unrolls and the sums stay in registers. */
#ifndef WT_CHANNELS
#error "build with -DWT_CHANNELS=1..4"
#endif

#ifdef WT_ACC_DOUBLE
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
typedef double acc_t;
#else
typedef float acc_t;
#endif

/* First index in [lo, hi) with col[index] >= c (hi when none). */
static int lower_bound(__global const int *col, int lo, int hi, int c)
{
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (col[mid] < c)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

__kernel void wt_merge(__global const int *pix,       /* 2 per pixel: segment range */
                       __global const int *segs,      /* 4 per segment */
                       __global const int *ent_col,
                       __global const float *ent_val,
                       __global const int *bands,     /* 4 per band */
                       const int nbands,
                       __global const int *tex_row_ptr,
                       __global const int *tex_col,
                       __global const float *tex_val, /* WT_CHANNELS per entry */
                       const int npix,
                       __global acc_t *out_sum,       /* 4 per pixel */
                       __global int *out_pairs)
{
    const int p = (int)get_global_id(0);
    acc_t sum[4] = { 0, 0, 0, 0 };
#ifndef WT_ACC_DOUBLE
    acc_t comp[4] = { 0, 0, 0, 0 };
#endif
    int pairs = 0, s, c;
    if (p >= npix)
        return;
    for (s = pix[2 * p]; s < pix[2 * p + 1]; s++) {
        const int band = segs[4 * s], row = segs[4 * s + 1];
        int f = segs[4 * s + 2];
        const int f_end = segs[4 * s + 3];
        int start_row, end_row, rp, t, t_end;
        if (band < 0 || band >= nbands)
            continue;
        start_row = bands[4 * band];
        end_row = bands[4 * band + 1];
        if (f == f_end || row < start_row || row > end_row)
            continue;
        rp = bands[4 * band + 2] + (row - start_row);
        t_end = tex_row_ptr[rp + 1];
        t = lower_bound(tex_col, tex_row_ptr[rp], t_end, ent_col[f]);
        while (f < f_end && t < t_end) {
            const int fc = ent_col[f], tc = tex_col[t];
            if (fc < tc) {
                f++;
            } else if (tc < fc) {
                t++;
            } else {
                const acc_t w = (acc_t)ent_val[f];
                for (c = 0; c < WT_CHANNELS; c++) {
#ifdef WT_ACC_DOUBLE
                    sum[c] += w * (acc_t)tex_val[t * WT_CHANNELS + c];
#else
                    /* Kahan: comp holds what the last addition lost. */
                    const acc_t y = w * tex_val[t * WT_CHANNELS + c] - comp[c];
                    const acc_t z = sum[c] + y;
                    comp[c] = (z - sum[c]) - y;
                    sum[c] = z;
#endif
                }
                pairs++;
                f++;
                t++;
            }
        }
    }
    for (c = 0; c < 4; c++)
        out_sum[4 * p + c] = sum[c];
    out_pairs[p] = pairs;
}
