/* The interp method on the OpenCL device (kernels/methods/interp.cl): the texture
 * pyramid resident on the device for the whole warp, and two ways to use
 * it, both with two slots so that the host works on one tile while the
 * device runs the other:
 *
 *   merge   the host builds each pixel's representation (lib/methods/interp.h) and
 *           packs a tile of them; the device sums them against the pyramid
 *           (wt_interp_merge's sums, to rounding);
 *   sample  the device does the whole near part of a pixel for a homography
 *           and a built-in filter: the level rule, F on the level-C lattice
 *           inside the support's preimage and the sum against the pyramid,
 *           i.e. the C path with max_depth = 0; the pixels it cannot do like
 *           the C path come back flagged, for the host.
 *
 * Packed layout of a tile (every index 32-bit):
 *   pixel p:   its segments are segs[pix[2p] .. pix[2p+1])
 *   segment s: segs[4s .. 4s+3] = { band, row, first entry, end entry }, a
 *              segment of the representation in its order (so that the device
 *              sums in the C merge's order); band = jy * stride + jx for the
 *              pyramid's level (jx, jy) (stride: wt_interp_band_stride)
 *   entry e:   col[e], val[e]
 * Rows and columns are lattice indices reduced so that they fit 32 bits and
 * map to the same stored entry (wt_interp_reduce): k mod period on periodic
 * axes, k clamped into [first - 1, first + n] on bounded ones (so that
 * outside stays outside).
 *
 * Device side of the pyramid: per band (jx, jy), at jy * stride + jx, 16
 * int64 { x: bounded, n, period, log2 stride, t, first; y: the same; offset
 * of the band's values; 1 when the band exists; 0, 0 }, the values of every
 * band concatenated (channels interleaved), as double where the
 * accumulation is double, else float; and the border colour. */
#ifndef WT_INTERP_OPENCL_H
#define WT_INTERP_OPENCL_H

#include "methods/interp.h"
#include "scene/scene.h"

#include <stdint.h>

typedef struct wt_interp_pack {
    int32_t *segs, *col;
    double *val;
    size_t nseg, nent, cap_seg, cap_ent;
} wt_interp_pack;

void wt_interp_pack_reset(wt_interp_pack *p);
void wt_interp_pack_free(wt_interp_pack *p);
/* Lattice index k of an axis reduced to 32 bits, mapping to the same entry. */
int32_t wt_interp_reduce(const wt_pyr_axis *a, int64_t k);
/* 1 + the largest jx or jy of the scene's levels (jx, jy) (sc->band, the
 * pyramid's bands when the warp started): the stride of the band ids. */
int wt_interp_band_stride(const wt_scene *sc);
/* Appends rep's segments (their levels among the scene's bands); *first and
 * *end receive the pixel's segment range within the pack. WT_ERR_SIZE when
 * the pack would pass 32-bit indices, WT_ERR_INVALID_ARGUMENT for a level
 * the scene lacks. */
wt_status wt_interp_pack_add(wt_interp_pack *p, const wt_interp_rep *rep, const wt_scene *sc,
                             int32_t *first, int32_t *end);
/* Appends src to dst; *seg_shift receives the amount to add to the segment
 * ranges of src's pixels. */
wt_status wt_interp_pack_append(wt_interp_pack *dst, const wt_interp_pack *src,
                                int32_t *seg_shift);
/* The merge kernel's C reference on packed data: per pixel p of n, the sums
 * (4 per pixel, channels beyond the pyramid's 0) and the entries summed. */
void wt_interp_pack_cpu(const wt_interp_pack *pack, const int32_t *pix, int32_t n,
                        const wt_scene *sc, double *sums, int32_t *pairs);

/* 1 when the sampling kernel can do the scene's pixels: a homography (no
 * callbacks) and a built-in prefilter. */
int wt_cl_interp_can_sample(const wt_scene *sc);
/* The level rule's alpha * sigma_eff for the scene's filter, as
 * lib/methods/interp_filter.c computes it (its filter_scale). */
double wt_cl_interp_alpha_scale(const wt_scene *sc);

/* Flags of a pixel the sampling leaves to the host (info[4p]). */
#define WT_CL_INTERP_FLAG_SKY 1      /* a corner of the support square has no visible preimage */
#define WT_CL_INTERP_FLAG_FAR 2      /* |det D tau| below far_det (with a margin) at a corner */
#define WT_CL_INTERP_FLAG_LEVEL 4    /* the level rule within rounding of a power of two */
#define WT_CL_INTERP_FLAG_WEIGHT 8   /* no weight and not done on the device (float, the D6
                                        model): the C path takes the nearest texel */
#define WT_CL_INTERP_FLAG_EDGE 16    /* float: a sample within rounding of a filter's jump */
#define WT_CL_INTERP_FLAG_RANGE 32   /* coordinates too large for the lattice arithmetic */
#define WT_CL_INTERP_FLAG_MODEL 64   /* the D6 model magnified: direct-d6 (wt_interp_subtexel) */

typedef struct wt_cl_interp wt_cl_interp;

typedef struct wt_cl_interp_times {
    double transfer_seconds;   /* writes and reads (profiling events) */
    double kernel_seconds;
} wt_cl_interp_times;

/* Opens the context's device, builds kernels/methods/interp.cl for the pyramid's
 * channel count and uploads the scene's bands of the pyramid (sc->band; sc
 * must outlive the handle)
 * and, when wt_cl_interp_can_sample, the scene's mapping and filter.
 * precision: WT_PRECISION_DOUBLE uses double where the device has fp64
 * (else float, compensated); WT_PRECISION_FLOAT always float. *used
 * receives the one chosen. Failures carry the detail on ctx. */
wt_status wt_cl_interp_create(wt_context *ctx, const wt_scene *sc, wt_precision precision,
                              wt_cl_interp **out, wt_precision *used);
void wt_cl_interp_free(wt_cl_interp *m);   /* waits for the device; accepts NULL */

/* Merge: starts the merge of n pixels in `slot` (0 or 1); the host arrays
 * are copied at once. finish waits and returns the sums (4 per pixel) and
 * the entries summed per pixel; adds its times to *times (may be NULL). */
wt_status wt_cl_interp_merge_start(wt_cl_interp *m, int slot, const wt_interp_pack *pack,
                                   const int32_t *pix, int32_t n);
wt_status wt_cl_interp_merge_finish(wt_cl_interp *m, int slot, double *sums, int32_t *pairs,
                                    wt_cl_interp_times *times);

/* Sample: starts the pixels first .. first + n - 1 (row-major indices of the
 * scene's output) in `slot`. finish waits and returns per pixel the sums
 * (4), the weight, and info (4: flags, the levels jx | jy << 16, samples,
 * non-zero samples); a pixel with flags != 0 is the host's to compute. */
wt_status wt_cl_interp_sample_start(wt_cl_interp *m, int slot, size_t first, int32_t n);
wt_status wt_cl_interp_sample_finish(wt_cl_interp *m, int slot, double *sums, double *weight,
                                     int32_t *info, wt_cl_interp_times *times);

#endif
