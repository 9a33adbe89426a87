/* Packing the filters of a tile for the merge kernel, and the kernel's C
 * reference on the packed data (layout: lib/merge/merge_tile.h). */
#include "merge/merge.h"
#include "merge/merge_tile.h"

#include <stdlib.h>
#include <string.h>

void wt_merge_pack_reset(wt_merge_pack *p)
{
    p->nseg = 0;
    p->nent = 0;
}

void wt_merge_pack_free(wt_merge_pack *p)
{
    if (!p)
        return;
    free(p->segs);
    free(p->col);
    free(p->val);
    memset(p, 0, sizeof *p);
}

/* Room for `seg` more segments and `ent` more entries. */
static wt_status reserve(wt_merge_pack *p, size_t seg, size_t ent)
{
    /* The kernel indexes with 32-bit ints. */
    if (p->nseg + seg > (size_t)INT32_MAX / 4 || p->nent + ent > (size_t)INT32_MAX)
        return WT_ERR_SIZE;
    if (p->nseg + seg > p->cap_seg) {
        size_t cap = p->cap_seg ? p->cap_seg : 256;
        int32_t *s;
        while (cap < p->nseg + seg)
            cap *= 2;
        s = realloc(p->segs, cap * 4 * sizeof *s);
        if (!s)
            return WT_ERR_OUT_OF_MEMORY;
        p->segs = s;
        p->cap_seg = cap;
    }
    if (p->nent + ent > p->cap_ent) {
        size_t cap = p->cap_ent ? p->cap_ent : 1024;
        int32_t *c;
        float *v;
        while (cap < p->nent + ent)
            cap *= 2;
        c = realloc(p->col, cap * sizeof *c);
        if (!c)
            return WT_ERR_OUT_OF_MEMORY;
        p->col = c;
        v = realloc(p->val, cap * sizeof *v);
        if (!v)
            return WT_ERR_OUT_OF_MEMORY;
        p->val = v;
        p->cap_ent = cap;
    }
    return WT_OK;
}

wt_status wt_merge_pack_add(wt_merge_pack *p, const wt_filter_rep *rep, int32_t *first,
                            int32_t *end)
{
    int j, b;
    *first = (int32_t)p->nseg;
    for (j = 0; j <= rep->levels; j++)
        for (b = 0; b < 4; b++) {
            const wt_crs *m = &rep->bands[j][b];
            int32_t row;
            wt_status st;
            if (m->nnz == 0)
                continue;
            st = reserve(p, (size_t)(m->end_row - m->start_row + 1), (size_t)m->nnz);
            if (st != WT_OK)
                return st;
            for (row = m->start_row; row <= m->end_row; row++) {
                int32_t f = m->row_ptr[row - m->start_row];
                int32_t f_end = m->row_ptr[row - m->start_row + 1];
                int32_t *s = p->segs + 4 * p->nseg;
                if (f == f_end)
                    continue;
                s[0] = 4 * j + b;
                s[1] = row;
                s[2] = (int32_t)p->nent;
                s[3] = (int32_t)p->nent + (f_end - f);
                memcpy(p->col + p->nent, m->col_ind + f, (size_t)(f_end - f) * sizeof *p->col);
                memcpy(p->val + p->nent, m->vals + f, (size_t)(f_end - f) * sizeof *p->val);
                p->nent += (size_t)(f_end - f);
                p->nseg++;
            }
        }
    *end = (int32_t)p->nseg;
    return WT_OK;
}

wt_status wt_merge_pack_append(wt_merge_pack *dst, const wt_merge_pack *src, int32_t *seg_shift)
{
    size_t i, ent_shift = dst->nent;
    wt_status st = reserve(dst, src->nseg, src->nent);
    if (st != WT_OK)
        return st;
    *seg_shift = (int32_t)dst->nseg;
    for (i = 0; i < src->nseg; i++) {
        const int32_t *s = src->segs + 4 * i;
        int32_t *d = dst->segs + 4 * (dst->nseg + i);
        d[0] = s[0];
        d[1] = s[1];
        d[2] = s[2] + (int32_t)ent_shift;
        d[3] = s[3] + (int32_t)ent_shift;
    }
    if (src->nent) {
        memcpy(dst->col + dst->nent, src->col, src->nent * sizeof *dst->col);
        memcpy(dst->val + dst->nent, src->val, src->nent * sizeof *dst->val);
    }
    dst->nseg += src->nseg;
    dst->nent += src->nent;
    return WT_OK;
}

void wt_merge_pack_cpu(const wt_merge_pack *pack, const int32_t *pix, int32_t n,
                       const wt_texture *tex, double *sums, int32_t *pairs)
{
    int32_t i, s;
    for (i = 0; i < n; i++) {
        double *sum = sums + 4 * (size_t)i;
        size_t count = 0;
        memset(sum, 0, 4 * sizeof *sum);
        for (s = pix[2 * i]; s < pix[2 * i + 1]; s++) {
            const int32_t *sg = pack->segs + 4 * (size_t)s;
            const wt_crs *tb = wt_texture_band(tex, sg[0] / 4, (wt_subband)(sg[0] % 4));
            if (!tb || tb->nnz == 0 || sg[2] == sg[3] || sg[1] < tb->start_row ||
                sg[1] > tb->end_row)
                continue;
            count += wt_crs_merge_row(pack->col, pack->val, sg[2], sg[3], tb, sg[1], sum);
        }
        pairs[i] = (int32_t)count;
    }
}
