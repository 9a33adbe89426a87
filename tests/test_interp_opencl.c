/* The interp method with the OpenCL backend (lib/methods/interp_opencl.c,
 * kernels/methods/interp.cl, lib/warp/tiles.c), on every device, against the C
 * path:
 *   MERGE:  the host builds, the device merges: in double the same sums in
 *           the same order as the C merge, so the same image bit for bit;
 *           in float within 1e-5 (pixels of O(1): ~80 float ulps of 1);
 *   SAMPLE: the device does the pixels whose support is wholly near, with
 *           no details: against the C path with max_depth = 0, within
 *           1e-9 absolute in double (pixels of O(1); the kernel differs from
 *           the C code only in the last bits of exp, sin and cos, ~1e-15,
 *           and the image is float) and 1e-5 in float (F in float, about
 *           1e-6 relative, tests/portability/port_interp.c);
 * (both texel models); the statistics (backend, precision, levels and
 * samples as the C path counts them), the error map written for every
 * pixel, tiles and threads
 * not changing the image, user mappings falling back to MERGE, and a bad
 * interp_device. WAVETEX_TEST_SMALL=1 keeps the sizes for Oclgrind
 * (tests/oclgrind.sh); each warp opens a context of its own there. */
#include "suites.h"
#include "wavetex.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TOL_MERGE_FLOAT 1e-5
#define TOL_SAMPLE_DOUBLE 1e-9
#define TOL_SAMPLE_FLOAT 1e-5

#define TEX 32
#define OUT_FULL 24
#define OUT_SMALL 10

static int small_mode(void)
{
    const char *s = getenv("WAVETEX_TEST_SMALL");
    return s && *s && strcmp(s, "0") != 0;
}

static size_t out_side(void)
{
    return small_mode() ? OUT_SMALL : OUT_FULL;
}

/* A 3-channel checkerboard; wrap as asked, a plane to the horizon (sky,
 * far, near and magnified pixels; mapping 1), a rotated minification (0) or
 * a steep plane, magnified up to ~4 times at the bottom and minified at the
 * top (2). */
typedef struct scene {
    wt_texture *tex;
    wt_mapping map;
    wt_prefilter filter;
    size_t out;
} scene;

static void scene_make(scene *s, wt_wrap wrap, int mapping, wt_filter_kind kind)
{
    static float px[TEX * TEX * 3];
    const double o = (double)out_side();
    const double src[8] = { 0, 0, TEX, 0, TEX, TEX, 0, TEX };
    const double plane[8] = { 0.375 * o, 0.47 * o, 0.625 * o, 0.47 * o, o, o, 0, o };
    const double turn[8] = { 0.2 * o, 0.1 * o, 0.9 * o, 0.3 * o, 0.7 * o, 1.0 * o, 0, 0.8 * o };
    const double zoom[8] = { 0.375 * o, 0.25 * o, 0.625 * o, 0.25 * o, 3 * o, o, -2 * o, o };
    wt_texture_params tp;
    int x, y;
    for (y = 0; y < TEX; y++)
        for (x = 0; x < TEX; x++) {
            float c = (float)((x / 4 + y / 4) % 2);
            px[(y * TEX + x) * 3] = c * 0.8f + 0.1f;
            px[(y * TEX + x) * 3 + 1] = c * 0.5f + 0.25f + 0.01f * (float)x;
            px[(y * TEX + x) * 3 + 2] = 1 - c * 0.7f - 0.01f * (float)y;
        }
    wt_texture_params_defaults(&tp);
    tp.wrap = wrap;
    ck_assert_int_eq(wt_texture_create(NULL, px, TEX, TEX, 3, &tp, &s->tex), WT_OK);
    ck_assert_int_eq(wt_mapping_perspective(NULL, src, mapping == 1 ? plane
                                                      : mapping == 2 ? zoom
                                                                     : turn, &s->map),
                     WT_OK);
    wt_prefilter_defaults(&s->filter, kind);
    s->out = out_side();
}

static int device_count(void)
{
    int n = 0;
    return wt_opencl_devices(NULL, 0, &n) == WT_OK ? n : 0;
}

/* WAVETEX_DEVICE is restored after each test. */
static char *saved_device;
static int had_device;

static void env_save(void)
{
    const char *v = getenv("WAVETEX_DEVICE");
    had_device = v != NULL;
    free(saved_device);
    saved_device = v ? strdup(v) : NULL;
}

static void env_restore(void)
{
    if (had_device && saved_device)
        setenv("WAVETEX_DEVICE", saved_device, 1);
    else
        unsetenv("WAVETEX_DEVICE");
    free(saved_device);
    saved_device = NULL;
}

static wt_context *open_index(int i, wt_device_info *info)
{
    char buf[16];
    wt_context *ctx;
    wt_status st;
    snprintf(buf, sizeof buf, "%d", i);
    setenv("WAVETEX_DEVICE", buf, 1);
    ck_assert_int_eq(wt_context_create(&ctx), WT_OK);
    st = wt_context_opencl(ctx);
    ck_assert_msg(st == WT_OK, "device %d: %s", i, wt_context_errmsg(ctx));
    ck_assert_int_eq(wt_context_device(ctx, info), WT_OK);
    return ctx;
}

/* One warp on device d (a context of its own: Oclgrind wants one per device
 * call, see fresh_contexts in tests/test_opencl.c) or on the CPU (d < 0). */
static void warp_on(int d, const scene *s, const wt_warp_params *p, float *out,
                    wt_warp_stats *stats)
{
    wt_context *ctx = NULL;
    wt_device_info info;
    wt_warp_params q = *p;
    wt_status st;
    if (d >= 0)
        ctx = open_index(d, &info);
    q.backend = d >= 0 ? WT_BACKEND_OPENCL : WT_BACKEND_CPU;
    st = wt_warp(ctx, s->tex, &s->map, &s->filter, s->out, s->out, &q, out, stats);
    ck_assert_msg(st == WT_OK, "warp on %d: %s: %s", d, wt_status_name(st),
                  ctx ? wt_context_errmsg(ctx) : "");
    wt_context_free(ctx);
}

static double max_abs_diff(const float *a, const float *b, size_t n)
{
    double m = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        double d = fabs((double)a[i] - (double)b[i]);
        if (!(d <= m))
            m = d;   /* NaN too */
    }
    return m;
}

static int has_fp64(int d)
{
    wt_device_info *infos;
    int n = device_count(), r;
    infos = calloc((size_t)n, sizeof *infos);
    ck_assert_ptr_nonnull(infos);
    ck_assert_int_eq(wt_opencl_devices(infos, n, &n), WT_OK);
    r = infos[d].has_fp64;
    free(infos);
    return r;
}

static const wt_wrap wraps[] = { WT_WRAP_PERIODIC, WT_WRAP_MIRROR, WT_WRAP_CLAMP,
                                 WT_WRAP_BORDER };

/* MERGE: the same image as the CPU, bit for bit in double. */
START_TEST(merge_matches_cpu)
{
    int n = device_count(), d, w, prec;
    if (n == 0) {
        printf("interp_opencl: no OpenCL device, not tested\n");
        return;
    }
    /* every wrap, then the D6 model magnified (direct-d6 pixels among the
     * merged ones) */
    for (w = 0; w < 5; w++) {
        scene s;
        size_t count;
        float *cpu, *dev;
        wt_warp_params p;
        wt_warp_stats cs, ds;
        scene_make(&s, wraps[w % 4], w == 4 ? 2 : w % 2 == 0, w == 2 ? WT_FILTER_BOX : WT_FILTER_GAUSSIAN);
        count = s.out * s.out * 3;
        cpu = malloc(count * sizeof *cpu);
        dev = malloc(count * sizeof *dev);
        ck_assert(cpu && dev);
        wt_warp_params_defaults(&p);
        p.border[0] = 0.3f;
        p.border[1] = 0.6f;
        p.border[2] = 0.9f;
        p.interp_device = WT_INTERP_DEVICE_MERGE;
        p.tile_pixels = 37;   /* several tiles in the pipeline */
        if (w == 4)
            p.model = WT_MODEL_D6;
        warp_on(-1, &s, &p, cpu, &cs);
        for (d = 0; d < n; d++)
            for (prec = 1; prec >= 0; prec--) {
                p.merge_precision = prec ? WT_PRECISION_DOUBLE : WT_PRECISION_FLOAT;
                warp_on(d, &s, &p, dev, &ds);
                ck_assert_int_eq(ds.backend, WT_BACKEND_OPENCL);
                ck_assert(ds.samples_mean == cs.samples_mean);
                ck_assert(ds.level_mean == cs.level_mean);
                ck_assert_msg(ds.merge_pairs_mean == cs.merge_pairs_mean,
                              "merge pairs %.17g, C %.17g", ds.merge_pairs_mean,
                              cs.merge_pairs_mean);
                if (prec && has_fp64(d)) {
                    ck_assert_int_eq(ds.merge_precision, WT_PRECISION_DOUBLE);
                    ck_assert_msg(memcmp(cpu, dev, count * sizeof *cpu) == 0,
                                  "device %d wrap %d: double merge differs by %g", d, w,
                                  max_abs_diff(cpu, dev, count));
                } else {
                    ck_assert_int_eq(ds.merge_precision, WT_PRECISION_FLOAT);
                    ck_assert_msg(max_abs_diff(cpu, dev, count) <= TOL_MERGE_FLOAT,
                                  "device %d wrap %d: float merge differs by %g", d, w,
                                  max_abs_diff(cpu, dev, count));
                }
            }
        free(cpu);
        free(dev);
        wt_texture_free(s.tex);
    }
}
END_TEST

/* SAMPLE: the C path with max_depth = 0, every wrap and filter kind. */
START_TEST(sample_matches_cpu_depth0)
{
    static const wt_filter_kind kinds[] = { WT_FILTER_GAUSSIAN, WT_FILTER_BOX, WT_FILTER_TENT,
                                            WT_FILTER_RAISED_COSINE, WT_FILTER_MITCHELL,
                                            WT_FILTER_LANCZOS3, WT_FILTER_DISC };
    const int nk = small_mode() ? 3 : (int)(sizeof kinds / sizeof *kinds);
    int n = device_count(), d, k, prec;
    if (n == 0)
        return;
    for (k = 0; k < nk; k++) {
        scene s;
        size_t count, i;
        float *cpu, *dev, *emap;
        wt_warp_params p;
        wt_warp_stats cs, ds;
        scene_make(&s, wraps[k % 4], k % 3 == 2 ? 2 : k % 2 == 0, kinds[k]);
        count = s.out * s.out * 3;
        cpu = malloc(count * sizeof *cpu);
        dev = malloc(count * sizeof *dev);
        emap = malloc(s.out * s.out * sizeof *emap);
        ck_assert(cpu && dev && emap);
        wt_warp_params_defaults(&p);
        p.border[0] = p.border[1] = p.border[2] = 0.5f;
        p.max_depth = 0;
        /* the D6 model where it applies (its magnified pixels are the host's) */
        if (wraps[k % 4] == WT_WRAP_MIRROR)
            p.model = WT_MODEL_D6;
        ck_assert_int_eq(p.interp_device, WT_INTERP_DEVICE_SAMPLE);   /* the default */
        warp_on(-1, &s, &p, cpu, &cs);
        for (d = 0; d < n; d++)
            for (prec = 1; prec >= 0; prec--) {
                const int dbl = prec && has_fp64(d);
                const double tol = dbl ? TOL_SAMPLE_DOUBLE : TOL_SAMPLE_FLOAT;
                double e;
                p.merge_precision = prec ? WT_PRECISION_DOUBLE : WT_PRECISION_FLOAT;
                p.error_map = emap;
                for (i = 0; i < s.out * s.out; i++)
                    emap[i] = NAN;
                warp_on(d, &s, &p, dev, &ds);
                p.error_map = NULL;
                ck_assert_int_eq(ds.backend, WT_BACKEND_OPENCL);
                ck_assert_int_eq(ds.merge_precision,
                                 dbl ? WT_PRECISION_DOUBLE : WT_PRECISION_FLOAT);
                e = max_abs_diff(cpu, dev, count);
                ck_assert_msg(e <= tol, "device %d %s, kind %d: differs from max_depth 0 by %g",
                              d, dbl ? "double" : "float", (int)kinds[k], e);
                /* The levels are the C path's; in double the samples too. */
                ck_assert_msg(ds.level_mean == cs.level_mean && ds.level_max == cs.level_max,
                              "device %d kind %d: levels %g/%g, C %g/%g", d, (int)kinds[k],
                              ds.level_mean, ds.level_max, cs.level_mean, cs.level_max);
                if (dbl)
                    ck_assert_msg(fabs(ds.samples_mean - cs.samples_mean) <=
                                      1e-9 * cs.samples_mean,
                                  "device %d kind %d: samples %g, C %g", d, (int)kinds[k],
                                  ds.samples_mean, cs.samples_mean);
                for (i = 0; i < s.out * s.out; i++)
                    ck_assert_msg(isfinite(emap[i]) && emap[i] >= 0,
                                  "device %d: error map pixel %zu not written", d, i);
            }
        free(cpu);
        free(dev);
        free(emap);
        wt_texture_free(s.tex);
    }
}
END_TEST

/* A gaussian wider than half its radius is a disc to the level rule
 * (lib/methods/interp_filter.c, wt_interp_filter_scale and _smooth, which
 * the kernel reads as P_ALPHA and P_SMOOTH): with max_depth 0 the device's
 * levels and image are the C path's (the tolerances of
 * sample_matches_cpu_depth0), and with the details at tol 1e-4 the image is
 * at 60 dB or more from direct (tests/test_interp.c,
 * gaussian_sigma_against_radius, says why that tol; with sigma as the
 * gaussian's scale the rotated view at sigma 4, radius 2 gave 41.6 dB).
 * The small outputs of Oclgrind's run (WAVETEX_TEST_SMALL) are a different
 * scene, at 58.3 dB on the C path as on the device for sigma 4, radius 2
 * on the plane: there the device is asked for the C path's PSNR within
 * 0.1 dB (both images within the sample tolerance of each other give it). */
START_TEST(wide_gaussian_matches_cpu)
{
    static const double sr[3][2] = { { 4, 2 }, { 16, 1 }, { 1.5, 2 } };
    int n = device_count(), d, k, mapping;
    if (n == 0)
        return;
    for (k = 0; k < 3; k++)
        for (mapping = 0; mapping <= 2; mapping += 2) {
            scene s;
            size_t count;
            float *cpu, *dev, *ref;
            double cpu_db;
            wt_warp_params p;
            wt_warp_stats cs, ds;
            scene_make(&s, WT_WRAP_PERIODIC, mapping, WT_FILTER_GAUSSIAN);
            s.filter.sigma = sr[k][0];
            s.filter.radius = sr[k][1];
            count = s.out * s.out * 3;
            cpu = malloc(count * sizeof *cpu);
            dev = malloc(count * sizeof *dev);
            ref = malloc(count * sizeof *ref);
            ck_assert(cpu && dev && ref);
            wt_warp_params_defaults(&p);
            p.max_depth = 0;
            warp_on(-1, &s, &p, cpu, &cs);
            wt_warp_params_defaults(&p);
            p.method = WT_METHOD_DIRECT;
            warp_on(-1, &s, &p, ref, NULL);
            wt_warp_params_defaults(&p);
            wt_warp_params_set_tol(&p, 1e-4);
            warp_on(-1, &s, &p, dev, NULL);
            ck_assert_int_eq(wt_psnr(ref, dev, count, 1.0, &cpu_db), WT_OK);
            for (d = 0; d < n; d++) {
                const double tol = has_fp64(d) ? TOL_SAMPLE_DOUBLE : TOL_SAMPLE_FLOAT;
                double e, db;
                wt_warp_params_defaults(&p);
                p.max_depth = 0;
                warp_on(d, &s, &p, dev, &ds);
                e = max_abs_diff(cpu, dev, count);
                ck_assert_msg(e <= tol && ds.level_mean == cs.level_mean &&
                                  ds.level_max == cs.level_max,
                              "device %d sigma %g radius %g mapping %d: max_depth 0 differs by "
                              "%g, levels %g/%g, C %g/%g", d, sr[k][0], sr[k][1], mapping, e,
                              ds.level_mean, ds.level_max, cs.level_mean, cs.level_max);
                wt_warp_params_defaults(&p);
                wt_warp_params_set_tol(&p, 1e-4);
                warp_on(d, &s, &p, dev, NULL);
                ck_assert_int_eq(wt_psnr(ref, dev, count, 1.0, &db), WT_OK);
                ck_assert_msg(small_mode() ? db >= cpu_db - 0.1 : db >= 60,
                              "device %d sigma %g radius %g mapping %d: %.2f dB from direct "
                              "(the C path %.2f dB)", d, sr[k][0], sr[k][1], mapping, db, cpu_db);
            }
            free(cpu);
            free(dev);
            free(ref);
            wt_texture_free(s.tex);
        }
}
END_TEST

/* Footprints along a diagonal (4 x 120 texels at 45 degrees) sample in a
 * sheared texture on the host (lib/methods/interp_shear.c): the SAMPLE kernel
 * leaves them to it (FLAG_SHEAR) and MERGE merges them on the host, so
 * both modes give the C path's image, the same pixels sheared; bit for bit
 * in double where every pixel is the host's, as here. */
START_TEST(sheared_pixels_match_cpu)
{
    int n = device_count(), d, mode;
    scene s;
    size_t count;
    float *cpu, *dev;
    wt_warp_params p;
    wt_warp_stats cs, ds;
    const double a = 0.25 / sqrt(2.0), b = 1.0 / 120 / sqrt(2.0);
    /* x = diag(1/4, 1/120) R(45 degrees) u, centred */
    const double h[9] = { a, -a, 0.5 * (double)out_side(), b, b, 0.5 * (double)out_side(),
                          0, 0, 1 };
    if (n == 0)
        return;
    scene_make(&s, WT_WRAP_PERIODIC, 0, WT_FILTER_GAUSSIAN);
    ck_assert_int_eq(wt_mapping_homography(NULL, h, &s.map), WT_OK);
    count = s.out * s.out * 3;
    cpu = malloc(count * sizeof *cpu);
    dev = malloc(count * sizeof *dev);
    ck_assert(cpu && dev);
    wt_warp_params_defaults(&p);
    p.horizon_periods = 1e6;   /* summed, not averaged */
    warp_on(-1, &s, &p, cpu, &cs);
    ck_assert_msg(cs.sheared_pixels == s.out * s.out, "C path: %zu pixels sheared",
                  cs.sheared_pixels);
    for (d = 0; d < n; d++)
        for (mode = 0; mode < 2; mode++) {
            p.interp_device = mode ? WT_INTERP_DEVICE_MERGE : WT_INTERP_DEVICE_SAMPLE;
            warp_on(d, &s, &p, dev, &ds);
            ck_assert_uint_eq(ds.sheared_pixels, cs.sheared_pixels);
            ck_assert_msg(memcmp(cpu, dev, count * sizeof *cpu) == 0,
                          "device %d mode %d: differs from the C path by %g", d, mode,
                          max_abs_diff(cpu, dev, count));
        }
    free(cpu);
    free(dev);
    wt_texture_free(s.tex);
}
END_TEST

/* SAMPLE with the default max_depth: the device's pixels have no details,
 * the host's (sky, far parts) have them; against the default C path the
 * difference is what the details add (measured, and bounded loosely). */
START_TEST(sample_against_default_and_tiles)
{
    int n = device_count(), d;
    scene s;
    size_t count;
    float *cpu, *dev, *dev2;
    wt_warp_params p;
    wt_warp_stats cs, ds;
    double e;
    if (n == 0)
        return;
    scene_make(&s, WT_WRAP_PERIODIC, 1, WT_FILTER_GAUSSIAN);
    count = s.out * s.out * 3;
    cpu = malloc(count * sizeof *cpu);
    dev = malloc(count * sizeof *dev);
    dev2 = malloc(count * sizeof *dev2);
    ck_assert(cpu && dev && dev2);
    wt_warp_params_defaults(&p);
    warp_on(-1, &s, &p, cpu, &cs);
    for (d = 0; d < n; d++) {
        p.threads = 0;
        p.tile_pixels = 0;
        warp_on(d, &s, &p, dev, &ds);
        e = max_abs_diff(cpu, dev, count);
        printf("interp_opencl: device %d: SAMPLE against the default C path (with details): "
               "max |diff| %.3g\n", d, e);
        /* What the details add where the level does not resolve F (the
         * checkerboard's edges on coarse levels near the horizon): 0.051
         * measured here on PoCL, of a range of 0.9; a bound that catches a
         * wrong pixel, not the details' size. */
        ck_assert_msg(e <= 0.15, "device %d: SAMPLE differs from the default by %g", d, e);
        /* tiles and threads do not change the image */
        p.threads = 1;
        p.tile_pixels = 7;
        warp_on(d, &s, &p, dev2, &ds);
        ck_assert_msg(memcmp(dev, dev2, count * sizeof *dev) == 0,
                      "device %d: tile/thread dependence", d);
    }
    free(cpu);
    free(dev);
    free(dev2);
    wt_texture_free(s.tex);
}
END_TEST

/* A user mapping: SAMPLE cannot run it and merges on the device instead. */
static int fwd(void *user, double u, double v, double *x, double *y)
{
    (void)user;
    *x = 0.4 * u + 0.05 * v + 1;
    *y = -0.05 * u + 0.4 * v + 2;
    return 1;
}
static int jac(void *user, double u, double v, double *det)
{
    (void)user;
    (void)u;
    (void)v;
    *det = 0.4 * 0.4 + 0.05 * 0.05;
    return 1;
}
static int inv(void *user, double x, double y, double *u, double *v)
{
    const double det = 0.4 * 0.4 + 0.05 * 0.05;
    (void)user;
    x -= 1;
    y -= 2;
    *u = (0.4 * x - 0.05 * y) / det;
    *v = (0.05 * x + 0.4 * y) / det;
    return 1;
}

START_TEST(user_mapping_and_bad_mode)
{
    int n = device_count();
    scene s;
    size_t count;
    float *cpu, *dev;
    wt_warp_params p;
    wt_warp_stats cs, ds;
    wt_context *ctx;
    wt_device_info info;
    if (n == 0)
        return;
    scene_make(&s, WT_WRAP_PERIODIC, 0, WT_FILTER_GAUSSIAN);
    ck_assert_int_eq(wt_mapping_callbacks(NULL, fwd, jac, inv, NULL, &s.map), WT_OK);
    count = s.out * s.out * 3;
    cpu = malloc(count * sizeof *cpu);
    dev = malloc(count * sizeof *dev);
    ck_assert(cpu && dev);
    wt_warp_params_defaults(&p);
    warp_on(-1, &s, &p, cpu, &cs);
    warp_on(0, &s, &p, dev, &ds);
    ck_assert_int_eq(ds.backend, WT_BACKEND_OPENCL);
    ck_assert_msg(max_abs_diff(cpu, dev, count) <= (has_fp64(0) ? 0 : TOL_MERGE_FLOAT),
                  "user mapping: differs by %g", max_abs_diff(cpu, dev, count));
    /* an unknown mode */
    ctx = open_index(0, &info);
    p.backend = WT_BACKEND_OPENCL;
    p.interp_device = (wt_interp_device)5;
    ck_assert_int_eq(wt_warp(ctx, s.tex, &s.map, &s.filter, s.out, s.out, &p, dev, NULL),
                     WT_ERR_INVALID_ARGUMENT);
    ck_assert_ptr_nonnull(strstr(wt_context_errmsg(ctx), "interp_device"));
    wt_context_free(ctx);
    free(cpu);
    free(dev);
    wt_texture_free(s.tex);
}
END_TEST

Suite *suite_interp_opencl(void)
{
    Suite *s = suite_create("interp_opencl");
    TCase *tc = tcase_create("device");
    tcase_set_tags(tc, "opencl");
    /* cold kernel builds, and Oclgrind */
    tcase_set_timeout(tc, 600);
    tcase_add_checked_fixture(tc, env_save, env_restore);
    tcase_add_test(tc, merge_matches_cpu);
    tcase_add_test(tc, sample_matches_cpu_depth0);
    tcase_add_test(tc, wide_gaussian_matches_cpu);
    tcase_add_test(tc, sample_against_default_and_tiles);
    tcase_add_test(tc, sheared_pixels_match_cpu);
    tcase_add_test(tc, user_mapping_and_bad_mode);
    suite_add_tcase(s, tc);
    return s;
}
