/* The filters of one tile of output pixels, packed for the merge kernel
 * (kernels/merge/merge.cl), and the device side of the merge (lib/merge/merge_opencl.c).
 *
 * Packed layout (every index 32-bit):
 *   pixel p:   its segments are segs[pix[2p] .. pix[2p+1])
 *   segment s: segs[4s .. 4s+3] = { band, row, first entry, end entry }, one
 *              non-empty filter row of one level and subband, band = 4 j + b
 *              (b as wt_subband); within a pixel, segments come in the order
 *              wt_crs_merge visits them (level, subband, row), so the device
 *              sums in the same order as the C merge
 *   entry e:   col[e], val[e] (columns ascending within a segment)
 * The texture side is every CRS matrix of the texture concatenated: band
 * table bands[4 bi .. 4 bi + 3] = { start_row, end_row, row_ptr offset, 0 }
 * (an empty band has end_row < start_row), row pointers already offset into
 * the concatenated col/val arrays. */
#ifndef WT_MERGE_TILE_H
#define WT_MERGE_TILE_H

#include "merge/merge.h"
#include "wavetex.h"

typedef struct wt_merge_pack {
    int32_t *segs, *col;
    float *val;
    size_t nseg, nent, cap_seg, cap_ent;
} wt_merge_pack;

void wt_merge_pack_reset(wt_merge_pack *p);
void wt_merge_pack_free(wt_merge_pack *p);
/* Appends the non-empty rows of rep's bands 0..rep->levels; *first and
 * *end receive the pixel's segment range within the pack. */
wt_status wt_merge_pack_add(wt_merge_pack *p, const wt_filter_rep *rep, int32_t *first,
                            int32_t *end);

/* Appends src to dst; *seg_shift receives the amount to add to the segment
 * ranges of src's pixels. */
wt_status wt_merge_pack_append(wt_merge_pack *dst, const wt_merge_pack *src, int32_t *seg_shift);

/* The C reference of the kernel on packed data: per pixel p of n, the sums
 * (4 per pixel, channels beyond the texture's 0) and the merge pairs. */
void wt_merge_pack_cpu(const wt_merge_pack *pack, const int32_t *pix, int32_t n,
                       const wt_texture *tex, double *sums, int32_t *pairs);

/* ---- The device merge. Two slots, so that a tile can be packed into one
 * while the device merges the other. */
typedef struct wt_cl_merge wt_cl_merge;

typedef struct wt_cl_merge_times {
    double transfer_seconds;   /* writes and reads (profiling events) */
    double kernel_seconds;
} wt_cl_merge_times;

/* Opens the context's device (wt_context_opencl), builds the kernel and
 * uploads every CRS matrix of `tex`. precision: WT_PRECISION_DOUBLE uses
 * double accumulators where the device has fp64 (else float, compensated);
 * WT_PRECISION_FLOAT always float, compensated. *used receives the one
 * chosen. Failures carry the detail on ctx. */
wt_status wt_cl_merge_create(wt_context *ctx, const wt_texture *tex, wt_precision precision,
                             wt_cl_merge **out, wt_precision *used);
void wt_cl_merge_free(wt_cl_merge *m);   /* waits for the device; accepts NULL */

/* Starts the merge of n pixels in `slot` (0 or 1): copies pix (2n), the
 * pack's segments and entries to the device and enqueues the kernel and the
 * reads, without waiting. The host arrays are copied at once (the caller may
 * reuse them). */
wt_status wt_cl_merge_start(wt_cl_merge *m, int slot, const wt_merge_pack *pack,
                            const int32_t *pix, int32_t n);
/* Waits for `slot`'s merge and returns its sums (4 per pixel) and pairs;
 * adds its times to *times (may be NULL). */
wt_status wt_cl_merge_finish(wt_cl_merge *m, int slot, double *sums, int32_t *pairs,
                             wt_cl_merge_times *times);

#endif
