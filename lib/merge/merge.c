/* The sparse inner product of paper Fig. 1: for every row the filter and
 * the texture share, walk both sorted rows and add the products of matching
 * columns. Each filter row starts from a binary search into the texture row
 * (wt_crs_row_lower_bound), so a long texture row is not scanned from its
 * start, and stops after the filter row's last entry. */
#include "merge/merge.h"

size_t wt_crs_merge_row(const int32_t *col, const float *val, int32_t f, int32_t f_end,
                        const wt_crs *texture, int32_t row, double *sum)
{
    size_t pairs = 0;
    int32_t ch = texture->channels;
    int32_t t = wt_crs_row_lower_bound(texture, row, col[f]);
    int32_t t_end = texture->row_ptr[row - texture->start_row + 1];
    while (f < f_end && t < t_end) {
        int32_t fc = col[f], tc = texture->col_ind[t];
        if (fc < tc) {
            f++;
        } else if (tc < fc) {
            t++;
        } else {
            double w = val[f];
            const float *tv = texture->vals + (size_t)t * (size_t)ch;
            int32_t c;
            for (c = 0; c < ch; c++)
                sum[c] += w * (double)tv[c];
            pairs++;
            f++;
            t++;
        }
    }
    return pairs;
}

size_t wt_crs_merge(const wt_crs *filter, const wt_crs *texture, double *sum)
{
    size_t pairs = 0;
    int32_t row;
    if (filter->nnz == 0 || texture->nnz == 0)
        return 0;
    for (row = filter->start_row; row <= filter->end_row; row++) {
        int32_t f = filter->row_ptr[row - filter->start_row];
        int32_t f_end = filter->row_ptr[row - filter->start_row + 1];
        if (f == f_end || row < texture->start_row || row > texture->end_row)
            continue;
        pairs += wt_crs_merge_row(filter->col_ind, filter->vals, f, f_end, texture, row, sum);
    }
    return pairs;
}
