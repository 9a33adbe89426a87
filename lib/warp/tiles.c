/* The loop over output pixels: tiles of pixels, worker threads that take
 * small chunks of a tile, and for the OpenCL merge a two-slot pipeline in
 * which the workers build (and pack) the filters of tile t while the device
 * merges tile t - 1 (the wavelet method, and interp with
 * WT_INTERP_DEVICE_MERGE). With WT_INTERP_DEVICE_SAMPLE the device computes
 * the pixels of tile t + 1 whole (kernels/methods/interp.cl) while the workers do
 * the pixels of tile t that it left to the host.
 *
 * Each pixel is computed by the same code whatever the thread count or the
 * tile size, and nothing is summed across pixels, so the output is the same
 * bit for bit; only the statistics' sums may differ in their last digits. */
#include "common/clock.h"
#include "common/context.h"
#include "common/parallel.h"
#include "merge/merge_tile.h"
#include "methods/interp.h"
#include "methods/interp_opencl.h"
#include "methods/wavelet.h"
#include "warp/warp.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Pixels a worker takes at a time: small enough to balance cheap sky rows
 * against costly near ones, large enough that the lock is rare. */
#define CHUNK 8
/* Pixels per tile of the sampling kernel when tile_pixels is 0: one launch
 * costs tens of microseconds on PoCL, a pixel a few. */
#define SAMPLE_TILE 4096

typedef struct accum {
    double sum, max;
} accum;

static void accum_add(accum *a, double x)
{
    a->sum += x;
    if (x > a->max)
        a->max = x;
}

static void accum_merge(accum *a, const accum *b)
{
    a->sum += b->sum;
    if (b->max > a->max)
        a->max = b->max;
}

typedef struct worker_stats {
    accum patches, coefs, pairs, texels, samples, level, error;
    size_t sheared;
    double build_s, merge_s, pack_s;
} worker_stats;

static void stats_merge(worker_stats *a, const worker_stats *b)
{
    accum_merge(&a->patches, &b->patches);
    accum_merge(&a->coefs, &b->coefs);
    accum_merge(&a->pairs, &b->pairs);
    accum_merge(&a->texels, &b->texels);
    accum_merge(&a->samples, &b->samples);
    accum_merge(&a->level, &b->level);
    accum_merge(&a->error, &b->error);
    a->sheared += b->sheared;
    a->build_s += b->build_s;
    a->merge_s += b->merge_s;
    a->pack_s += b->pack_s;
}

/* One tile being built. */
typedef struct tile_job {
    const wt_scene *sc;
    size_t first, count;        /* pixel indices first .. first + count - 1 */
    int device;                 /* 1: pack the filters, 0: merge here */
    /* Sampled on the device (interp, WT_INTERP_DEVICE_SAMPLE): per pixel its
     * sums (4), weight and info (4: flags, level, samples, non-zero
     * samples); a flagged pixel is computed here in full. NULL otherwise. */
    const double *dev_sums, *dev_weight;
    const int32_t *dev_info;
    wt_pixel_part *parts;       /* count entries */
    int32_t *pix;               /* device: 2 per pixel, ranges in the worker's pack */
    unsigned short *worker_of;  /* device: which worker's pack holds the pixel */
    float *out;                 /* the whole output; written here when !device */
    pthread_mutex_t lock;
    size_t next;                /* next chunk start (relative), under lock */
    int failed;                 /* stop taking chunks, under lock */
} tile_job;

typedef struct worker {
    tile_job *job;
    int id;
    void *work;                 /* the method's work_create (NULL: none) */
    wt_merge_pack pack;
    wt_interp_pack ipack;       /* interp, device merge */
    worker_stats stats;
    wt_status st;
    size_t fail_pixel;          /* absolute index of the first failure */
    wt_footprint fail_fp;
} worker;

static void *worker_run(void *arg)
{
    worker *w = arg;
    tile_job *job = w->job;
    const wt_scene *sc = job->sc;
    const int nc = sc->tex.channels;
    for (;;) {
        size_t start, end, i;
        pthread_mutex_lock(&job->lock);
        start = job->failed ? job->count : job->next;
        job->next = start + CHUNK < job->count ? start + CHUNK : job->count;
        end = job->next;
        pthread_mutex_unlock(&job->lock);
        if (start >= end)
            break;
        for (i = start; i < end; i++) {
            size_t p = job->first + i, x = p % sc->out_w, y = p / sc->out_w;
            wt_pixel_stats ps;
            wt_footprint fp;
            wt_status st = WT_OK;
            if (job->dev_info && job->dev_info[4 * i] == 0) {
                /* The device's pixel: its near part is the whole pixel. */
                const int32_t *info = job->dev_info + 4 * i;
                int c;
                memset(&ps, 0, sizeof ps);
                memset(&fp, 0, sizeof fp);
                for (c = 0; c < 4; c++)
                    job->parts[i].num[c] = job->dev_sums[4 * i + (size_t)c];
                job->parts[i].den = job->dev_weight[i];
                /* the finer of the two axes' levels, as the C path counts it */
                ps.level = (info[1] & 0xffff) < (info[1] >> 16) ? info[1] & 0xffff : info[1] >> 16;
                ps.samples = (size_t)info[2];
                ps.filter_coefs = ps.merge_pairs = (size_t)info[3];
            } else {
                st = wt_warp_pixel(sc, w->work, !job->device, x, y, &job->parts[i], &ps, &fp);
            }
            if (st == WT_OK && job->device) {
                double t0 = wt_seconds_now();
                job->worker_of[i] = (unsigned short)w->id;
                if (fp.has_near && sc->params.method == WT_METHOD_WAVELET) {
                    st = wt_merge_pack_add(&w->pack, wt_wavelet_work_rep(w->work),
                                           &job->pix[2 * i], &job->pix[2 * i + 1]);
                } else if (ps.merge_pending) {
                    /* interp_near (lib/methods/interp.c) left this pixel's representation
                     * to be merged (not where it took the nearest texel or
                     * direct-d6, whose sums are in the part already). */
                    st = wt_interp_pack_add(&w->ipack, wt_interp_work_rep(w->work), sc,
                                            &job->pix[2 * i], &job->pix[2 * i + 1]);
                } else {
                    job->pix[2 * i] = job->pix[2 * i + 1] = 0;
                }
                w->stats.pack_s += wt_seconds_now() - t0;
            }
            if (st != WT_OK) {
                if (w->st == WT_OK || p < w->fail_pixel) {
                    w->st = st;
                    w->fail_pixel = p;
                    w->fail_fp = fp;
                }
                pthread_mutex_lock(&job->lock);
                job->failed = 1;
                pthread_mutex_unlock(&job->lock);
                return NULL;
            }
            if (!job->device)
                wt_warp_pixel_value(sc, x, y, &job->parts[i], job->out + p * (size_t)nc);
            accum_add(&w->stats.patches, (double)ps.patches);
            accum_add(&w->stats.coefs, (double)ps.filter_coefs);
            accum_add(&w->stats.pairs, (double)ps.merge_pairs);
            accum_add(&w->stats.texels, (double)ps.texels);
            accum_add(&w->stats.samples, (double)ps.samples);
            accum_add(&w->stats.level, (double)ps.level);
            accum_add(&w->stats.error, ps.error);
            w->stats.sheared += (size_t)ps.sheared;
            if (sc->params.error_map)
                sc->params.error_map[p] = (float)ps.error;
            w->stats.build_s += ps.build_seconds;
            w->stats.merge_s += ps.merge_seconds;
        }
    }
    return NULL;
}

/* Builds one tile on every worker (the calling thread runs the first). */
static wt_status build_tile(wt_context *ctx, const wt_scene *sc, tile_job *job, worker *workers,
                            int nworkers)
{
    pthread_t threads[WT_WARP_MAX_THREADS];
    int started[WT_WARP_MAX_THREADS];
    int i, failed_at = -1;
    const char *method;
    job->next = 0;
    job->failed = 0;
    for (i = 0; i < nworkers; i++) {
        workers[i].job = job;
        workers[i].st = WT_OK;
        wt_merge_pack_reset(&workers[i].pack);
        wt_interp_pack_reset(&workers[i].ipack);
    }
    for (i = 1; i < nworkers; i++)
        started[i] = pthread_create(&threads[i], NULL, worker_run, &workers[i]) == 0;
    worker_run(&workers[0]);
    for (i = 1; i < nworkers; i++) {
        if (started[i])
            pthread_join(threads[i], NULL);
        else
            worker_run(&workers[i]);   /* no thread: the caller does its share */
    }
    for (i = 0; i < nworkers; i++)
        if (workers[i].st != WT_OK &&
            (failed_at < 0 || workers[i].fail_pixel < workers[failed_at].fail_pixel))
            failed_at = i;
    if (failed_at < 0)
        return WT_OK;
    {
        const worker *w = &workers[failed_at];
        size_t x = w->fail_pixel % sc->out_w, y = w->fail_pixel / sc->out_w;
        method = sc->method->name;
        if (w->st == WT_ERR_SIZE)
            return wt_fail(ctx, w->st,
                           "warp: pixel (%zu, %zu): footprint box [%g, %g] x [%g, %g] is too "
                           "large for the %s method (lower horizon_periods)",
                           x, y, w->fail_fp.u0, w->fail_fp.u1, w->fail_fp.v0, w->fail_fp.v1,
                           method);
        return wt_fail(ctx, w->st, "warp: pixel (%zu, %zu): the %s method failed: %s", x, y,
                       method, wt_status_string(w->st));
    }
}

/* The device of a warp: the wavelet method's merge, or the interp method's
 * (merge or sampling), with the packs of a tile and the device times. */
typedef struct device_run {
    wt_cl_merge *wm;
    wt_cl_interp *im;
    wt_merge_pack all;
    wt_interp_pack iall;
    wt_cl_merge_times wtimes;
    wt_cl_interp_times itimes;
    double pack_s;
} device_run;

/* Device side of a tile: packs of every worker into one, then the start. */
static wt_status start_tile(device_run *d, int slot, tile_job *job, worker *workers,
                            int nworkers)
{
    int32_t shift[WT_WARP_MAX_THREADS];
    double t0 = wt_seconds_now();
    size_t i;
    int k;
    wt_status st;
    if (d->im)
        wt_interp_pack_reset(&d->iall);
    else
        wt_merge_pack_reset(&d->all);
    for (k = 0; k < nworkers; k++) {
        st = d->im ? wt_interp_pack_append(&d->iall, &workers[k].ipack, &shift[k])
                   : wt_merge_pack_append(&d->all, &workers[k].pack, &shift[k]);
        if (st != WT_OK)
            return st;
    }
    for (i = 0; i < job->count; i++) {
        job->pix[2 * i] += shift[job->worker_of[i]];
        job->pix[2 * i + 1] += shift[job->worker_of[i]];
    }
    d->pack_s += wt_seconds_now() - t0;
    return d->im ? wt_cl_interp_merge_start(d->im, slot, &d->iall, job->pix, (int32_t)job->count)
                 : wt_cl_merge_start(d->wm, slot, &d->all, job->pix, (int32_t)job->count);
}

/* Adds the device sums to the tile's parts and writes its pixels. */
static wt_status finish_tile(device_run *d, int slot, const wt_scene *sc, const tile_job *job,
                             double *sums, int32_t *pairs, float *out, worker_stats *stats)
{
    const int nc = sc->tex.channels;
    size_t i;
    int c;
    wt_status st = d->im ? wt_cl_interp_merge_finish(d->im, slot, sums, pairs, &d->itimes)
                         : wt_cl_merge_finish(d->wm, slot, sums, pairs, &d->wtimes);
    if (st != WT_OK)
        return st;
    for (i = 0; i < job->count; i++) {
        size_t p = job->first + i;
        wt_pixel_part part = job->parts[i];
        for (c = 0; c < 4; c++)
            part.num[c] += sums[4 * i + (size_t)c];
        wt_warp_pixel_value(sc, p % sc->out_w, p / sc->out_w, &part, out + p * (size_t)nc);
        accum_add(&stats->pairs, (double)pairs[i]);
    }
    return WT_OK;
}

/* Keeps the device's detail and says where it came from. */
static wt_status setup_failed(wt_context *ctx, wt_status st, const char *what)
{
    char detail[WT_ERRMSG_CAP / 2];
    snprintf(detail, sizeof detail, "%s", wt_context_errmsg(ctx));
    return wt_fail(ctx, st, "warp: the OpenCL %s could not be set up: %s", what,
                   detail[0] ? detail : wt_status_string(st));
}

/* interp, WT_INTERP_DEVICE_SAMPLE: the device computes tile t + 1 while the
 * workers write tile t, computing in full the pixels the device flagged. */
static wt_status run_sampled(wt_context *ctx, const wt_scene *sc, device_run *d, tile_job *jb,
                             worker *workers, int nworkers, size_t tile, size_t total)
{
    const size_t ntiles = (total + tile - 1) / tile;
    double *sums = malloc(4 * tile * sizeof *sums), *weight = malloc(tile * sizeof *weight);
    int32_t *info = malloc(4 * tile * sizeof *info);
    wt_status st = WT_OK;
    size_t t;
    if (!sums || !weight || !info)
        st = wt_fail(ctx, WT_ERR_OUT_OF_MEMORY, "warp: out of memory for tiles of %zu pixels",
                     tile);
    if (st == WT_OK)
        st = wt_cl_interp_sample_start(d->im, 0, 0, (int32_t)(total < tile ? total : tile));
    for (t = 0; t < ntiles && st == WT_OK; t++) {
        jb->first = t * tile;
        jb->count = total - jb->first < tile ? total - jb->first : tile;
        st = wt_cl_interp_sample_finish(d->im, (int)(t & 1), sums, weight, info, &d->itimes);
        if (st == WT_OK && t + 1 < ntiles) {
            size_t next = (t + 1) * tile;
            st = wt_cl_interp_sample_start(d->im, (int)((t + 1) & 1), next,
                                           (int32_t)(total - next < tile ? total - next : tile));
        }
        if (st != WT_OK)
            break;
        jb->dev_sums = sums;
        jb->dev_weight = weight;
        jb->dev_info = info;
        st = build_tile(ctx, sc, jb, workers, nworkers);
        if (st == WT_OK && sc->params.progress)
            sc->params.progress(sc->params.progress_user,
                                (double)(jb->first + jb->count) / (double)total);
    }
    jb->dev_sums = jb->dev_weight = NULL;
    jb->dev_info = NULL;
    free(sums);
    free(weight);
    free(info);
    return st;
}

wt_status wt_warp_run(wt_context *ctx, const wt_scene *sc, float *out, wt_warp_stats *stats)
{
    const size_t total = sc->out_w * sc->out_h;
    const int wavelet = sc->params.method == WT_METHOD_WAVELET;
    const int interp = sc->params.method == WT_METHOD_INTERP;
    const int opencl = sc->params.backend == WT_BACKEND_OPENCL;
    /* interp SAMPLE needs a homography and a built-in filter; otherwise the
     * device merges what the host builds, as with MERGE. */
    const int sampling = interp && opencl &&
                         sc->params.interp_device == WT_INTERP_DEVICE_SAMPLE &&
                         wt_cl_interp_can_sample(sc);
    const int device = opencl && (wavelet || (interp && !sampling));
    const size_t tile = sc->params.tile_pixels ? sc->params.tile_pixels
                        : sampling               ? SAMPLE_TILE
                                                 : WT_WARP_DEFAULT_TILE;
    const int nworkers = wt_warp_thread_count(sc->params.threads);
    worker *workers;
    tile_job job[2];
    device_run dev;
    wt_precision used = WT_PRECISION_DOUBLE;
    worker_stats total_stats, device_stats;
    double *sums = NULL;
    int32_t *pairs = NULL, *pix = NULL;
    wt_status st = WT_OK;
    size_t t, ntiles = (total + tile - 1) / tile;
    int k, in_flight = 0, lock_ok[2] = { 0, 0 };

    if (sc->params.interp_device != WT_INTERP_DEVICE_SAMPLE &&
        sc->params.interp_device != WT_INTERP_DEVICE_MERGE)
        return wt_fail(ctx, WT_ERR_INVALID_ARGUMENT,
                       "warp: unknown interp_device %d (SAMPLE 0 or MERGE 1)",
                       (int)sc->params.interp_device);
    workers = calloc((size_t)nworkers, sizeof *workers);
    memset(&dev, 0, sizeof dev);
    memset(&total_stats, 0, sizeof total_stats);
    memset(&device_stats, 0, sizeof device_stats);
    memset(job, 0, sizeof job);
    if (!workers)
        return wt_fail(ctx, WT_ERR_OUT_OF_MEMORY, "warp: out of memory for %d workers", nworkers);
    for (k = 0; k < 2; k++) {
        job[k].sc = sc;
        job[k].device = device;
        job[k].out = out;
        job[k].parts = malloc(tile * sizeof *job[k].parts);
        job[k].worker_of = malloc(tile * sizeof *job[k].worker_of);
        lock_ok[k] = pthread_mutex_init(&job[k].lock, NULL) == 0;
        if (!job[k].parts || !job[k].worker_of || !lock_ok[k])
            st = wt_fail(ctx, WT_ERR_OUT_OF_MEMORY, "warp: out of memory for tiles of %zu pixels",
                         tile);
    }
    if (st == WT_OK && device) {
        pix = malloc(2 * tile * sizeof *pix);
        sums = malloc(4 * tile * sizeof *sums);
        pairs = malloc(tile * sizeof *pairs);
        if (!pix || !sums || !pairs)
            st = wt_fail(ctx, WT_ERR_OUT_OF_MEMORY, "warp: out of memory for tiles of %zu pixels",
                         tile);
        job[0].pix = job[1].pix = pix;   /* copied to the device at each start */
    }
    for (k = 0; k < nworkers && st == WT_OK; k++) {
        workers[k].id = k;
        if (sc->method->work_create && !(workers[k].work = sc->method->work_create(sc)))
            st = wt_fail(ctx, WT_ERR_OUT_OF_MEMORY,
                         "warp: out of memory for the %s method's work buffers", sc->method->name);
    }
    if (st == WT_OK && device && wavelet) {
        st = wt_cl_merge_create(ctx, sc->texture, sc->params.merge_precision, &dev.wm, &used);
        if (st != WT_OK)
            st = setup_failed(ctx, st, "merge");
    }
    if (st == WT_OK && (sampling || (device && interp))) {
        st = wt_cl_interp_create(ctx, sc, sc->params.merge_precision, &dev.im, &used);
        if (st != WT_OK)
            st = setup_failed(ctx, st, "interp method");
    }

    if (st == WT_OK && sampling)
        st = run_sampled(ctx, sc, &dev, &job[0], workers, nworkers, tile, total);
    for (t = 0; t < ntiles && st == WT_OK && !sampling; t++) {
        tile_job *jb = &job[t & 1];
        jb->first = t * tile;
        jb->count = total - jb->first < tile ? total - jb->first : tile;
        /* With the device, this overlaps the merge of tile t - 1. */
        st = build_tile(ctx, sc, jb, workers, nworkers);
        if (st == WT_OK && device && in_flight) {
            st = finish_tile(&dev, (int)((t - 1) & 1), sc, &job[(t - 1) & 1], sums, pairs, out,
                             &device_stats);
            in_flight = 0;
            if (st == WT_OK && sc->params.progress)
                sc->params.progress(sc->params.progress_user, (double)job[(t - 1) & 1].first /
                                                                  (double)total);
        }
        if (st == WT_OK && device) {
            st = start_tile(&dev, (int)(t & 1), jb, workers, nworkers);
            in_flight = st == WT_OK;
        }
        if (st == WT_OK && !device && sc->params.progress)
            sc->params.progress(sc->params.progress_user,
                                (double)(jb->first + jb->count) / (double)total);
    }
    if (st == WT_OK && device && in_flight) {
        st = finish_tile(&dev, (int)((ntiles - 1) & 1), sc, &job[(ntiles - 1) & 1], sums, pairs,
                         out, &device_stats);
        if (st == WT_OK && sc->params.progress)
            sc->params.progress(sc->params.progress_user, 1.0);
    }
    if (st != WT_OK && (dev.wm || dev.im) && wt_context_errmsg(ctx)[0] == '\0')
        wt_fail(ctx, st, "warp: the OpenCL %s failed: %s",
                dev.wm ? "merge" : sampling ? "interp sampling" : "interp merge",
                wt_status_string(st));

    for (k = 0; k < nworkers; k++) {
        stats_merge(&total_stats, &workers[k].stats);
        if (sc->method->work_free)
            sc->method->work_free(workers[k].work);
        wt_merge_pack_free(&workers[k].pack);
        wt_interp_pack_free(&workers[k].ipack);
    }
    wt_cl_merge_free(dev.wm);
    wt_cl_interp_free(dev.im);
    wt_merge_pack_free(&dev.all);
    wt_interp_pack_free(&dev.iall);
    for (k = 0; k < 2; k++) {
        free(job[k].parts);
        free(job[k].worker_of);
        if (lock_ok[k])
            pthread_mutex_destroy(&job[k].lock);
    }
    free(workers);
    free(pix);
    free(sums);
    free(pairs);
    if (st != WT_OK || !stats)
        return st;

    if (device) {
        /* The device's pairs, and the host's for the pixels merged there
         * (interp: the sheared ones; every other pixel counts 0 there). */
        accum_merge(&device_stats.pairs, &total_stats.pairs);
        total_stats.pairs = device_stats.pairs;
    }
    memset(stats, 0, sizeof *stats);
    stats->pixels = total;
    stats->patches_mean = total_stats.patches.sum / (double)total;
    stats->patches_max = total_stats.patches.max;
    stats->filter_coefs_mean = total_stats.coefs.sum / (double)total;
    stats->filter_coefs_max = total_stats.coefs.max;
    stats->merge_pairs_mean = total_stats.pairs.sum / (double)total;
    stats->merge_pairs_max = total_stats.pairs.max;
    stats->texels_mean = total_stats.texels.sum / (double)total;
    stats->texels_max = total_stats.texels.max;
    stats->samples_mean = total_stats.samples.sum / (double)total;
    stats->samples_max = total_stats.samples.max;
    stats->level_mean = total_stats.level.sum / (double)total;
    stats->level_max = total_stats.level.max;
    stats->error_mean = total_stats.error.sum / (double)total;
    stats->error_max = total_stats.error.max;
    if (sc->pyramid) {
        int sh, levels;
        size_t bytes;
        /* Under the texture's lock: another warp may be extending them. */
        wt_texture_pyramid_usage(sc->texture, sc->pyramid, &stats->pyramid_levels,
                                 &stats->pyramid_bytes);
        /* The sheared textures' pyramids count in the memory. */
        for (sh = 1; sh < WT_SHEAR_COUNT; sh++)
            if (sc->shear[sh] && sc->shear[sh]->pyramid) {
                stats->shears++;
                wt_texture_pyramid_usage(sc->shear[sh]->texture, sc->shear[sh]->pyramid, &levels,
                                         &bytes);
                stats->pyramid_bytes += bytes;
            }
    }
    stats->sheared_pixels = total_stats.sheared;
    /* Sampling: build is the host's part (the pixels it computed in full),
     * merge the kernel's time (sampling and sum together). */
    stats->build_seconds = total_stats.build_s;
    stats->merge_seconds = device || sampling
                               ? dev.wtimes.kernel_seconds + dev.itimes.kernel_seconds +
                                     (sampling ? total_stats.merge_s : 0)
                               : total_stats.merge_s;
    stats->transfer_seconds = dev.wtimes.transfer_seconds + dev.itimes.transfer_seconds;
    stats->pack_seconds = total_stats.pack_s + dev.pack_s;
    stats->threads = nworkers;
    stats->backend = device || sampling ? WT_BACKEND_OPENCL : WT_BACKEND_CPU;
    stats->merge_precision = device || sampling ? used : WT_PRECISION_DOUBLE;
    return WT_OK;
}
