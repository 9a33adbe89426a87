/* The merge alone, on an idle machine: the C merge of the warp (lib/merge/merge.c,
 * per pixel and band) against the OpenCL kernel on the same filters, packed
 * as the pipeline packs them. In a warp the kernel shares the cores with the
 * threads that build the next tile, so its time there is not the kernel's
 * own; this program builds the filters first (untimed), then times each
 * merge with nothing else running.
 *
 * Scene: the checkerboard plane of scripts/bench_pipeline.sh (128 x 128 RGB,
 * 8-texel squares) at N x N output, every STRIDE-th tile of 1024 pixels.
 * Usage: build/merge_bench [N [TOL [STRIDE]]]   (defaults 1024, 1e-2, 16)
 * Prints per work-group size (0: the library's default) the kernel time (profiling events), the wall
 * time of start + finish, and the ratio against the C merge. */
#include "common/context.h"
#include "merge/merge.h"
#include "merge/merge_tile.h"
#include "methods/wavelet.h"
#include "scene/scene.h"
#include "common/clock.h"
#include "warp/warp.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TILE 1024

static int fail(wt_context *ctx, const char *what, wt_status st)
{
    fprintf(stderr, "merge_bench: %s: %s: %s\n", what, wt_status_name(st),
            ctx ? wt_context_errmsg(ctx) : "");
    return 1;
}

int main(int argc, char **argv)
{
    const int n_out = argc > 1 ? atoi(argv[1]) : 1024;
    const double tol = argc > 2 ? atof(argv[2]) : 1e-2;
    const int stride = argc > 3 ? atoi(argv[3]) : 16;
    static const size_t wgs[] = { 0, 1, 8, 32, 64, 256 };
    static float px[128 * 128 * 3];
    double src[8] = { 0, 0, 128, 0, 128, 128, 0, 128 }, dst[8], s, c_seconds = 0, check = 0;
    wt_context *ctx = NULL;
    wt_texture *tex = NULL;
    wt_mapping map;
    wt_prefilter filter;
    wt_warp_params params;
    wt_scene sc;
    wt_wavelet_work *work;
    wt_merge_pack *packs;
    int32_t **pix, *pairs;
    double *sums;
    size_t ntiles_all, ntiles, t, i, entries = 0, pixels = 0;
    wt_status st;
    int x, y, prec;

    if (n_out < 16 || stride < 1 || !(tol > 0)) {
        fprintf(stderr, "usage: merge_bench [N >= 16 [TOL > 0 [STRIDE >= 1]]]\n");
        return 2;
    }
    for (y = 0; y < 128; y++)
        for (x = 0; x < 128; x++) {
            float c = (float)((x / 8 + y / 8) % 2);
            px[(y * 128 + x) * 3] = c * 0.8f + 0.1f;
            px[(y * 128 + x) * 3 + 1] = c * 0.5f + 0.25f;
            px[(y * 128 + x) * 3 + 2] = 1 - c * 0.7f;
        }
    s = n_out / 64.0;
    dst[0] = 24 * s; dst[1] = 30 * s; dst[2] = 40 * s; dst[3] = 30 * s;
    dst[4] = 64 * s; dst[5] = 64 * s; dst[6] = 0; dst[7] = 64 * s;
    if ((st = wt_context_create(&ctx)) != WT_OK)
        return fail(NULL, "context", st);
    if ((st = wt_texture_create(ctx, px, 128, 128, 3, NULL, &tex)) != WT_OK)
        return fail(ctx, "texture", st);
    if ((st = wt_mapping_perspective(ctx, src, dst, &map)) != WT_OK)
        return fail(ctx, "mapping", st);
    wt_prefilter_defaults(&filter, WT_FILTER_GAUSSIAN);
    wt_warp_params_defaults(&params);
    params.method = WT_METHOD_WAVELET;   /* the merge of the wavelet method */
    wt_warp_params_set_tol(&params, tol);
    if ((st = wt_scene_init(ctx, tex, &map, &filter, (size_t)n_out, (size_t)n_out, &params,
                            &sc)) != WT_OK)
        return fail(ctx, "scene", st);

    ntiles_all = ((size_t)n_out * (size_t)n_out + TILE - 1) / TILE;
    ntiles = (ntiles_all + (size_t)stride - 1) / (size_t)stride;
    packs = calloc(ntiles, sizeof *packs);
    pix = calloc(ntiles, sizeof *pix);
    sums = malloc(4 * TILE * sizeof *sums);
    pairs = malloc(TILE * sizeof *pairs);
    work = wt_wavelet_work_create(&sc);
    if (!packs || !pix || !sums || !pairs || !work)
        return fail(ctx, "allocation", WT_ERR_OUT_OF_MEMORY);

    /* Build every sampled tile's filters (untimed) and time the C merge of
     * each pixel right after its build, as the CPU path does. */
    fprintf(stderr, "merge_bench: building the filters of %zu tiles ...\n", ntiles);
    for (t = 0; t < ntiles; t++) {
        size_t first = t * (size_t)stride * TILE;
        size_t count = (size_t)n_out * (size_t)n_out - first < TILE
                           ? (size_t)n_out * (size_t)n_out - first : TILE;
        pix[t] = malloc(2 * TILE * sizeof **pix);
        if (!pix[t])
            return fail(ctx, "allocation", WT_ERR_OUT_OF_MEMORY);
        for (i = 0; i < TILE; i++)
            pix[t][2 * i] = pix[t][2 * i + 1] = 0;
        for (i = 0; i < count; i++) {
            size_t p = first + i;
            wt_pixel_part part;
            wt_pixel_stats ps;
            wt_footprint fp;
            double sum[4] = { 0, 0, 0, 0 }, t0;
            st = wt_warp_pixel(&sc, work, 0, p % (size_t)n_out, p / (size_t)n_out, &part, &ps,
                               &fp);
            if (st != WT_OK)
                return fail(ctx, "pixel", st);
            if (!fp.has_near)
                continue;
            t0 = wt_seconds_now();
            wt_pixel_wavelet_merge(&sc, work, sum, NULL);
            c_seconds += wt_seconds_now() - t0;
            check += sum[0];
            if ((st = wt_merge_pack_add(&packs[t], wt_wavelet_work_rep(work), &pix[t][2 * i],
                                        &pix[t][2 * i + 1])) != WT_OK)
                return fail(ctx, "pack", st);
        }
        entries += packs[t].nent;
        pixels += count;
    }
    printf("merge bench: %dx%d plane, tol %g, %zu of %zu tiles of %d pixels (%zu pixels, "
           "%.0f filter entries per pixel)\n",
           n_out, n_out, tol, ntiles, ntiles_all, TILE, pixels, (double)entries / (double)pixels);
    printf("C merge (lib/merge/merge.c, one thread): %.1f ms, %.2f us per pixel\n", 1e3 * c_seconds,
           1e6 * c_seconds / (double)pixels);
    {
        double t0 = wt_seconds_now();
        for (t = 0; t < ntiles; t++)
            wt_merge_pack_cpu(&packs[t], pix[t], TILE, tex, sums, pairs);
        printf("C merge on the packed tiles (lib/merge/merge_tile.c, one thread): %.1f ms\n",
               1e3 * (wt_seconds_now() - t0));
    }

    for (prec = 1; prec >= 0; prec--) {
        size_t g;
        for (g = 0; g < sizeof wgs / sizeof *wgs; g++) {
            wt_cl_merge *m = NULL;
            wt_cl_merge_times times = { 0, 0 };
            wt_precision used;
            double t0, wall, dev_check = 0;
            if ((st = wt_context_set_work_group(ctx, wgs[g], wgs[g] ? 1 : 0)) != WT_OK)
                return fail(ctx, "work group", st);
            st = wt_cl_merge_create(ctx, tex, (wt_precision)prec, &m, &used);
            if (st != WT_OK)
                return fail(ctx, "OpenCL merge", st);
            /* warm-up: the first launch pays for the kernel's setup */
            if ((st = wt_cl_merge_start(m, 0, &packs[0], pix[0], TILE)) != WT_OK ||
                (st = wt_cl_merge_finish(m, 0, sums, pairs, NULL)) != WT_OK)
                return fail(ctx, "OpenCL merge", st);
            t0 = wt_seconds_now();
            for (t = 0; t < ntiles; t++) {
                if ((st = wt_cl_merge_start(m, 0, &packs[t], pix[t], TILE)) != WT_OK ||
                    (st = wt_cl_merge_finish(m, 0, sums, pairs, &times)) != WT_OK)
                    return fail(ctx, "OpenCL merge", st);
                for (i = 0; i < TILE; i++)
                    dev_check += sums[4 * i];
            }
            wall = wt_seconds_now() - t0;
            printf("OpenCL merge, %s accumulation, work-group %s%zu: kernel %.1f ms (C/kernel "
                   "%.2fx), with transfers %.1f ms wall (C/wall %.2fx)%s\n",
                   used == WT_PRECISION_DOUBLE ? "double" : "float",
                   wgs[g] ? "" : "the library's default (8 on CPU devices) ", wgs[g], 1e3 * times.kernel_seconds, c_seconds / times.kernel_seconds,
                   1e3 * wall, c_seconds / wall,
                   fabs(dev_check - check) <= 1e-6 * fabs(check) ? "" : " SUMS DIFFER");
            wt_cl_merge_free(m);
        }
    }
    for (t = 0; t < ntiles; t++) {
        wt_merge_pack_free(&packs[t]);
        free(pix[t]);
    }
    free(packs);
    free(pix);
    free(sums);
    free(pairs);
    wt_wavelet_work_free(work);
    wt_scene_release(&sc);
    wt_texture_free(tex);
    wt_context_free(ctx);
    return 0;
}
