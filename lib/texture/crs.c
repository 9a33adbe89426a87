/* Compressed Row Storage with the paper's fields (section 4): startRow,
 * endRow, rowPtr, colInd, vals. rowPtr is indexed from startRow and ends with
 * the sentinel nnz, which the merge of Fig. 1 reads as rowPtr[row + 1]. */
#include "texture/crs.h"

#include <stdlib.h>
#include <string.h>

void wt_crs_free(wt_crs *m)
{
    if (!m)
        return;
    free(m->row_ptr);
    free(m->col_ind);
    free(m->vals);
    m->row_ptr = NULL;
    m->col_ind = NULL;
    m->vals = NULL;
    m->nnz = 0;
    m->start_row = 0;
    m->end_row = -1;
}

static int stored(const float *planes, size_t plane_size, int channels, size_t at,
                  const unsigned char *keep)
{
    int ch;
    if (keep)
        return keep[at] != 0;
    for (ch = 0; ch < channels; ch++)
        if (planes[(size_t)ch * plane_size + at] != 0.0f)
            return 1;
    return 0;
}

wt_status wt_crs_build(wt_crs *out, const float *planes, size_t plane_size, int channels,
                       size_t stride, size_t x0, size_t y0, int32_t rows, int32_t cols,
                       const unsigned char *keep)
{
    int32_t r, c, first = -1, last = -1, nnz = 0, e;
    memset(out, 0, sizeof *out);
    out->rows = rows;
    out->cols = cols;
    out->channels = channels;
    out->end_row = -1;
    for (r = 0; r < rows; r++) {
        int32_t in_row = 0;
        for (c = 0; c < cols; c++)
            in_row += stored(planes, plane_size, channels, (y0 + r) * stride + x0 + c, keep);
        if (in_row) {
            if (first < 0)
                first = r;
            last = r;
            nnz += in_row;
        }
    }
    if (first < 0) {
        out->row_ptr = calloc(1, sizeof *out->row_ptr);
        return out->row_ptr ? WT_OK : WT_ERR_OUT_OF_MEMORY;
    }
    out->start_row = first;
    out->end_row = last;
    out->nnz = nnz;
    out->row_ptr = malloc((size_t)(last - first + 2) * sizeof *out->row_ptr);
    out->col_ind = malloc((size_t)nnz * sizeof *out->col_ind);
    out->vals = malloc((size_t)nnz * (size_t)channels * sizeof *out->vals);
    if (!out->row_ptr || !out->col_ind || !out->vals) {
        wt_crs_free(out);
        return WT_ERR_OUT_OF_MEMORY;
    }
    e = 0;
    for (r = first; r <= last; r++) {
        out->row_ptr[r - first] = e;
        for (c = 0; c < cols; c++) {
            size_t at = (y0 + r) * stride + x0 + c;
            int ch;
            if (!stored(planes, plane_size, channels, at, keep))
                continue;
            out->col_ind[e] = c;
            for (ch = 0; ch < channels; ch++)
                out->vals[(size_t)e * channels + ch] = planes[(size_t)ch * plane_size + at];
            e++;
        }
    }
    out->row_ptr[last - first + 1] = e;
    return WT_OK;
}

void wt_crs_scatter(const wt_crs *m, double *planes, size_t plane_size, size_t stride,
                    size_t x0, size_t y0)
{
    int32_t r, e;
    for (r = m->start_row; r <= m->end_row; r++) {
        for (e = m->row_ptr[r - m->start_row]; e < m->row_ptr[r - m->start_row + 1]; e++) {
            size_t at = (y0 + r) * stride + x0 + m->col_ind[e];
            int ch;
            for (ch = 0; ch < m->channels; ch++)
                planes[(size_t)ch * plane_size + at] += m->vals[(size_t)e * m->channels + ch];
        }
    }
}

int32_t wt_crs_row_lower_bound(const wt_crs *m, int32_t row, int32_t col)
{
    int32_t lo, hi;
    if (!m || m->nnz == 0)
        return 0;
    if (row < m->start_row)
        return 0;
    if (row > m->end_row)
        return m->nnz;
    lo = m->row_ptr[row - m->start_row];
    hi = m->row_ptr[row - m->start_row + 1];
    while (lo < hi) {   /* first index in [lo, hi) with col_ind >= col */
        int32_t mid = lo + (hi - lo) / 2;
        if (m->col_ind[mid] < col)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

size_t wt_crs_bytes(const wt_crs *m)
{
    size_t rows;
    if (!m)
        return 0;
    rows = m->nnz ? (size_t)(m->end_row - m->start_row + 2) : 1;
    return sizeof *m + rows * sizeof(int32_t) + (size_t)m->nnz * sizeof(int32_t) +
           (size_t)m->nnz * (size_t)m->channels * sizeof(float);
}
