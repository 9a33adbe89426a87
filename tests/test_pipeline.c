/* lib/warp/tiles.c: the output does not depend on the thread count or the
 * tile size; the OpenCL merge agrees with the C merge on every device; device
 * failures are statuses with a message. */
#include "suites.h"
#include "wavetex.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TEX 64
#define OUT 20

/* A 3-channel checkerboard on a perspective plane reaching towards the
 * horizon: sky, far, near and magnified pixels in one small view. */
typedef struct scene {
    wt_texture *tex;
    wt_mapping map;
    wt_prefilter filter;
} scene;

static void scene_make(scene *s)
{
    static float px[TEX * TEX * 3];
    static const double src[8] = { 0, 0, TEX, 0, TEX, TEX, 0, TEX };
    static const double dst[8] = { 7.5, 9.4, 12.5, 9.4, 20, 20, 0, 20 };
    int x, y;
    for (y = 0; y < TEX; y++)
        for (x = 0; x < TEX; x++) {
            float c = (float)((x / 4 + y / 4) % 2);
            px[(y * TEX + x) * 3] = c * 0.8f + 0.1f;
            px[(y * TEX + x) * 3 + 1] = c * 0.5f + 0.25f;
            px[(y * TEX + x) * 3 + 2] = 1 - c * 0.7f;
        }
    ck_assert_int_eq(wt_texture_create(NULL, px, TEX, TEX, 3, NULL, &s->tex), WT_OK);
    ck_assert_int_eq(wt_mapping_perspective(NULL, src, dst, &s->map), WT_OK);
    wt_prefilter_defaults(&s->filter, WT_FILTER_GAUSSIAN);
}

static void run(wt_context *ctx, const scene *s, const wt_warp_params *p, float *out,
                wt_warp_stats *stats)
{
    wt_status st = wt_warp(ctx, s->tex, &s->map, &s->filter, OUT, OUT, p, out, stats);
    ck_assert_msg(st == WT_OK, "warp: %s: %s", wt_status_name(st),
                  ctx ? wt_context_errmsg(ctx) : "");
}

static double max_abs_diff(const float *a, const float *b, size_t n)
{
    double m = 0;
    size_t i;
    for (i = 0; i < n; i++)
        if (fabs((double)a[i] - (double)b[i]) > m)
            m = fabs((double)a[i] - (double)b[i]);
    return m;
}

/* Bit for bit: each pixel is computed by the same code, whatever thread
 * takes it and whichever tile holds it. */
START_TEST(cpu_output_independent_of_threads_and_tiles)
{
    static const int threads[] = { 1, 2, 3 };
    static const size_t tiles[] = { 0, 1, 7, 50 };
    static float ref[OUT * OUT * 3], out[OUT * OUT * 3];
    scene s;
    wt_warp_params p;
    wt_warp_stats stats;
    size_t i, j;
    scene_make(&s);
    wt_warp_params_defaults(&p);
    p.method = WT_METHOD_WAVELET;   /* the pipeline of the wavelet method */
    p.threads = 1;
    run(NULL, &s, &p, ref, &stats);
    ck_assert_int_eq(stats.threads, 1);
    ck_assert_int_eq(stats.backend, WT_BACKEND_CPU);
    for (i = 0; i < sizeof threads / sizeof *threads; i++)
        for (j = 0; j < sizeof tiles / sizeof *tiles; j++) {
            p.threads = threads[i];
            p.tile_pixels = tiles[j];
            run(NULL, &s, &p, out, &stats);
            ck_assert_int_eq(stats.threads, threads[i]);
            ck_assert_msg(memcmp(ref, out, sizeof ref) == 0, "threads %d tile %zu differ",
                          threads[i], tiles[j]);
        }
    wt_texture_free(s.tex);
}
END_TEST

START_TEST(bad_execution_params)
{
    scene s;
    wt_warp_params p;
    wt_context *ctx;
    float out[OUT * OUT * 3];
    scene_make(&s);
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    wt_warp_params_defaults(&p);
    p.method = WT_METHOD_WAVELET;   /* the pipeline of the wavelet method */
    p.threads = -1;
    ck_assert_int_eq(wt_warp(ctx, s.tex, &s.map, &s.filter, OUT, OUT, &p, out, NULL),
                     WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "threads"));
    p.threads = 257;
    ck_assert_int_eq(wt_warp(ctx, s.tex, &s.map, &s.filter, OUT, OUT, &p, out, NULL),
                     WT_ERR_INVALID_ARGUMENT);
    wt_warp_params_defaults(&p);
    p.method = WT_METHOD_WAVELET;   /* the pipeline of the wavelet method */
    p.tile_pixels = (size_t)1 << 30;
    ck_assert_int_eq(wt_warp(ctx, s.tex, &s.map, &s.filter, OUT, OUT, &p, out, NULL),
                     WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "tile_pixels"));
    wt_warp_params_defaults(&p);
    p.method = WT_METHOD_WAVELET;   /* the pipeline of the wavelet method */
    p.backend = (wt_backend)7;
    ck_assert_int_eq(wt_warp(ctx, s.tex, &s.map, &s.filter, OUT, OUT, &p, out, NULL),
                     WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "backend"));
    wt_warp_params_defaults(&p);
    p.method = WT_METHOD_WAVELET;   /* the pipeline of the wavelet method */
    p.merge_precision = (wt_precision)5;
    ck_assert_int_eq(wt_warp(ctx, s.tex, &s.map, &s.filter, OUT, OUT, &p, out, NULL),
                     WT_ERR_INVALID_ARGUMENT);
    /* the device merge needs a context to open the device on */
    wt_warp_params_defaults(&p);
    p.method = WT_METHOD_WAVELET;   /* the pipeline of the wavelet method */
    p.backend = WT_BACKEND_OPENCL;
    ck_assert_int_eq(wt_warp(NULL, s.tex, &s.map, &s.filter, OUT, OUT, &p, out, NULL),
                     WT_ERR_NULL);
    wt_context_free(ctx);
    wt_texture_free(s.tex);
}
END_TEST

/* ---- OpenCL: every device. */
/* The output rule for finite input: a value beyond float's range
 * saturates to +-FLT_MAX, never infinity. A border of 3e38 beside texels
 * near 1 under lanczos3: where the negative lobe falls on the texels, the
 * normalised sum exceeds the border (3.5e38 > FLT_MAX); every method on the
 * CPU gives finite values, and the direct method reaches FLT_MAX exactly. */
START_TEST(outputs_beyond_float_saturate)
{
    static const wt_method methods[] = { WT_METHOD_DIRECT, WT_METHOD_INTERP, WT_METHOD_WAVELET,
                                         WT_METHOD_DIRECT_D6, WT_METHOD_EWA,
                                         WT_METHOD_TRILINEAR, WT_METHOD_BILINEAR };
    static const double h[9] = { 0.5, 0.1, 0, 0, 0.5, 0, 0, 0, 1 };
    enum { W = 48, H = 32, N = 24 };
    float px[W * H], out[N * N];
    wt_texture_params tp;
    wt_texture *tex = NULL;
    wt_mapping map;
    wt_prefilter filter;
    wt_warp_params p;
    size_t m, i;
    int x, y, saturated = 0;
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++)
            px[y * W + x] = (float)((x * 7 + y * 13) % 17) / 16.0f;
    wt_texture_params_defaults(&tp);
    tp.wrap = WT_WRAP_BORDER;
    ck_assert_int_eq(wt_texture_create(NULL, px, W, H, 1, &tp, &tex), WT_OK);
    ck_assert_int_eq(wt_mapping_homography(NULL, h, &map), WT_OK);
    wt_prefilter_defaults(&filter, WT_FILTER_LANCZOS3);
    for (m = 0; m < sizeof methods / sizeof methods[0]; m++) {
        wt_warp_params_defaults(&p);
        p.method = methods[m];
        p.backend = WT_BACKEND_CPU;
        p.border[0] = 3e38f;
        ck_assert_int_eq(wt_warp(NULL, tex, &map, &filter, N, N, &p, out, NULL), WT_OK);
        for (i = 0; i < N * N; i++) {
            ck_assert_msg(isfinite(out[i]), "%s: pixel %zu is %g", wt_method_name(methods[m]), i,
                          (double)out[i]);
            if (methods[m] == WT_METHOD_DIRECT && out[i] == FLT_MAX)
                saturated++;
        }
    }
    ck_assert_int_gt(saturated, 0);
    wt_texture_free(tex);
}
END_TEST

static int device_count(void)
{
    int n = 0;
    return wt_opencl_devices(NULL, 0, &n) == WT_OK ? n : 0;
}

static wt_context *open_index(int i)
{
    char buf[16];
    wt_context *ctx;
    wt_status st;
    snprintf(buf, sizeof buf, "%d", i);
    setenv("WAVETEX_DEVICE", buf, 1);
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    st = wt_context_opencl(ctx);
    ck_assert_msg(st == WT_OK, "device %d: %s", i, wt_context_errmsg(ctx));
    return ctx;
}

/* Double accumulation sums the same products in the same order as the C
 * merge with contraction off: the sums, hence the pixels, are identical
 * (asserted bit for bit). Float accumulation with Kahan compensation: the
 * sums carry a relative error of a few float ulps of the largest partial
 * sum; pixels are O(1) here, so 1e-5 absolute is ~80 ulps of 1. */
START_TEST(opencl_matches_cpu)
{
    static float cpu[OUT * OUT * 3], dev[OUT * OUT * 3], dev2[OUT * OUT * 3];
    const char *saved = getenv("WAVETEX_DEVICE");
    char *keep = saved ? strdup(saved) : NULL;
    int n = device_count(), d;
    scene s;
    wt_warp_params p;
    wt_warp_stats cs, ds;
    if (n == 0) {
        printf("pipeline: no OpenCL device, device merge not tested\n");
        free(keep);
        return;
    }
    scene_make(&s);
    wt_warp_params_defaults(&p);
    p.method = WT_METHOD_WAVELET;   /* the pipeline of the wavelet method */
    run(NULL, &s, &p, cpu, &cs);
    for (d = 0; d < n; d++) {
        wt_context *ctx = open_index(d);
        wt_device_info info;
        ck_assert_int_eq(wt_context_device(ctx, &info), WT_OK);
        printf("pipeline: device merge on [%d] %s (%s)\n", d, info.device_name,
               info.platform_name);
        p.backend = WT_BACKEND_OPENCL;
        p.merge_precision = WT_PRECISION_DOUBLE;
        p.tile_pixels = 64;
        run(ctx, &s, &p, dev, &ds);
        ck_assert_int_eq(ds.backend, WT_BACKEND_OPENCL);
        ck_assert(ds.merge_pairs_mean == cs.merge_pairs_mean);
        ck_assert(ds.merge_pairs_max == cs.merge_pairs_max);
        if (info.has_fp64) {
            ck_assert_int_eq(ds.merge_precision, WT_PRECISION_DOUBLE);
            ck_assert_msg(memcmp(cpu, dev, sizeof cpu) == 0, "device %d: double merge differs "
                          "by %g", d, max_abs_diff(cpu, dev, OUT * OUT * 3));
        } else {
            ck_assert_int_eq(ds.merge_precision, WT_PRECISION_FLOAT);
        }
        /* other tiles and threads: the same image again */
        p.tile_pixels = 7;
        p.threads = 1;
        run(ctx, &s, &p, dev2, &ds);
        ck_assert_msg(memcmp(dev, dev2, sizeof dev) == 0, "device %d: tile/thread dependence", d);
        p.threads = 0;
        p.tile_pixels = 0;
        p.merge_precision = WT_PRECISION_FLOAT;
        run(ctx, &s, &p, dev, &ds);
        ck_assert_int_eq(ds.merge_precision, WT_PRECISION_FLOAT);
        ck_assert_msg(max_abs_diff(cpu, dev, OUT * OUT * 3) <= 1e-5,
                      "device %d: float merge differs by %g", d,
                      max_abs_diff(cpu, dev, OUT * OUT * 3));
        wt_context_free(ctx);
    }
    if (keep)
        setenv("WAVETEX_DEVICE", keep, 1);
    else
        unsetenv("WAVETEX_DEVICE");
    free(keep);
    wt_texture_free(s.tex);
}
END_TEST

/* No such device: a status and a message naming the request, no output. */
START_TEST(missing_device_is_a_status)
{
    const char *saved = getenv("WAVETEX_DEVICE");
    char *keep = saved ? strdup(saved) : NULL;
    static float out[OUT * OUT * 3];
    wt_context *ctx;
    wt_warp_params p;
    wt_status st;
    scene s;
    scene_make(&s);
    setenv("WAVETEX_DEVICE", "no-such-device-anywhere", 1);
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    wt_warp_params_defaults(&p);
    p.method = WT_METHOD_WAVELET;   /* the pipeline of the wavelet method */
    p.backend = WT_BACKEND_OPENCL;
    st = wt_warp(ctx, s.tex, &s.map, &s.filter, OUT, OUT, &p, out, NULL);
    ck_assert_msg(st == WT_ERR_DEVICE_NOT_FOUND || st == WT_ERR_NO_OPENCL, "status %s",
                  wt_status_name(st));
    if (st == WT_ERR_DEVICE_NOT_FOUND)
        ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "no-such-device-anywhere"));
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "OpenCL merge"));
    wt_context_free(ctx);
    if (keep)
        setenv("WAVETEX_DEVICE", keep, 1);
    else
        unsetenv("WAVETEX_DEVICE");
    free(keep);
    wt_texture_free(s.tex);
}
END_TEST

Suite *suite_pipeline(void)
{
    Suite *s = suite_create("pipeline");
    TCase *tc = tcase_create("cpu");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, cpu_output_independent_of_threads_and_tiles);
    tcase_add_test(tc, bad_execution_params);
    tcase_add_test(tc, outputs_beyond_float_saturate);
    suite_add_tcase(s, tc);
    tc = tcase_create("device");
    /* cold kernel builds */
    tcase_set_timeout(tc, 600);
    tcase_set_tags(tc, "opencl");
    tcase_add_test(tc, opencl_matches_cpu);
    tcase_add_test(tc, missing_device_is_a_status);
    suite_add_tcase(s, tc);
    return s;
}
