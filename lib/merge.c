/* The sparse inner product of paper Fig. 1: for every row the filter and
 * the texture share, walk both sorted rows and add the products of matching
 * columns. Each filter row starts from a binary search into the texture row
 * (wt_crs_row_lower_bound), so a long texture row is not scanned from its
 * start, and stops after the filter row's last entry. */
#include "merge.h"

size_t wt_crs_merge(const wt_crs *filter, const wt_crs *texture, double *sum)
{
    size_t pairs = 0;
    int32_t row, ch = texture->channels;
    if (filter->nnz == 0 || texture->nnz == 0)
        return 0;
    for (row = filter->start_row; row <= filter->end_row; row++) {
        int32_t f = filter->row_ptr[row - filter->start_row];
        int32_t f_end = filter->row_ptr[row - filter->start_row + 1];
        int32_t t, t_end;
        if (f == f_end || row < texture->start_row || row > texture->end_row)
            continue;
        t = wt_crs_row_lower_bound(texture, row, filter->col_ind[f]);
        t_end = texture->row_ptr[row - texture->start_row + 1];
        while (f < f_end && t < t_end) {
            int32_t fc = filter->col_ind[f], tc = texture->col_ind[t];
            if (fc < tc) {
                f++;
            } else if (tc < fc) {
                t++;
            } else {
                double w = filter->vals[f];
                const float *tv = texture->vals + (size_t)t * (size_t)ch;
                int32_t c;
                for (c = 0; c < ch; c++)
                    sum[c] += w * (double)tv[c];
                pairs++;
                f++;
                t++;
            }
        }
    }
    return pairs;
}
