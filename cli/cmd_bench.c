/* wavetex bench: bench dwt times the full forward 2-D decomposition, bench
 * warp the resampler on a built-in checkerboard. */
#include "cli.h"

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void cmd_bench_help(FILE *f)
{
    wt_warp_params d;
    wt_warp_params_defaults(&d);
    fprintf(f,
            "Usage: wavetex bench dwt --size N [--backend cpu|opencl] [--fallback-cpu]\n"
            "                         [--precision float|double] [--runs R] [--levels L]\n"
            "       wavetex bench warp [--method interp|wavelet|direct|direct-d6|bilinear|\n"
            "                                    trilinear|ewa]\n"
            "                          [--scene minify|horizon] [--scale S] [--size N]\n"
            "                          [--aniso A] [--angle DEG]\n"
            "                          [--texture N] [--tol T] [--horizon-periods K]\n"
            "                          [--backend cpu|opencl] [--fallback-cpu]\n"
            "                          [--threads N] [--tile N]\n"
            "       wavetex bench trade [OPTION]...   (see 'wavetex bench trade --help')\n"
            "\n"
            "bench dwt: times wt_dwt2d forward on a seeded synthetic N x N plane (uniform\n"
            "noise in [0, 1)): one untimed warm-up run (for OpenCL it builds the kernels),\n"
            "then R timed runs, each on a fresh copy of the plane (the copy is not timed).\n"
            "The time is wall clock (CLOCK_MONOTONIC) around the call, host-to-host for\n"
            "OpenCL. Prints the levels, backend and device, each run, and last a line\n"
            "'median_ms=<number>'. When the device fails and --fallback-cpu is given, the\n"
            "runs start again on the CPU (a second 'backend:' line says so).\n"
            "\n"
            "Options of bench dwt:\n"
            "  --size N            plane side, 1 to 16384 (required)\n"
            "  --precision P       float (default) or double (on OpenCL it needs fp64:\n"
            "                      without it the default backend is cpu)\n"
            "  --runs R            timed runs, 1 to 1000 (default 7)\n"
            "  --levels L          levels (default: as many as the size allows)\n");
    cli_backend_help(f);
    fprintf(f,
            "  -h, --help          show this help and exit\n"
            "\n"
            "bench warp: times one wt_warp call (gaussian prefilter, sigma 0.5, radius 2)\n"
            "of a seeded RGB checkerboard texture (8 x 8 squares, periodic, decomposed\n"
            "with all levels; the decomposition is not timed) onto an N x N output.\n"
            "Scene minify: minification by S, homography diag(1/S, 1/S, 1), so an output\n"
            "pixel covers S^2 texels; with --aniso A it is diag(1/S, 1/(S A), 1) (S\n"
            "texels per pixel along u, S A along v: S^2 A texels), with --angle DEG\n"
            "those footprint axes rotated by DEG in the texture. Scene horizon: a plane\n"
            "receding to a horizon at a quarter of the height from the top, S texels per\n"
            "pixel at the bottom row, sky (background 0) above. Prints the scene,\n"
            "pixels, the time, the time per pixel, the backend and the per-pixel counts\n"
            "of wt_warp_stats, and last a line 'us_per_pixel=<number>' (microseconds of\n"
            "wall clock per output pixel). The backend runs the decomposition (where the\n"
            "device has fp64) and the merge, as for 'wavetex warp'.\n"
            "\n"
            "Options of bench warp:\n"
            "  --method M          interp (default), wavelet, direct, direct-d6 or the\n"
            "                      baselines bilinear, trilinear, ewa (as warp's)\n"
            "  --scene S           minify (default) or horizon\n"
            "  --scale S           texels per output pixel along an axis, 0.01 to 100000\n"
            "                      (default 1)\n"
            "  --aniso A           minify only: anisotropy, the footprint stretched by A\n"
            "                      along v, 1 to 100000 (default 1)\n"
            "  --angle DEG         minify only: the footprint's axes rotated by DEG\n"
            "                      degrees in the texture, -360 to 360 (default 0)\n"
            "  --size N            output side, 1 to 4096 (default 64)\n"
            "  --texture N         texture side, 8 to 8192 (default 256)\n"
            "  --tol T             quality knob of interp and wavelet, 0 < T < 1\n"
            "                      (default %g)\n"
            "  --horizon-periods K an output pixel covering more than K texture periods\n"
            "                      gets the texture's average (default %g); a large K\n"
            "                      makes minify integrate the whole S^2 footprint at\n"
            "                      every S\n"
            "  --threads N         host worker threads, 0 (default: every core) to 256\n"
            "  --tile N            output pixels per tile, 0 (default: 1024) to 1048576\n",
            d.tol, d.horizon_periods);
    cli_backend_help(f);
    fprintf(f,
            "\n"
            "Exit status: 0 ok; 1 resampler failure, or the OpenCL device (none with\n"
            "--backend opencl, WAVETEX_DEVICE matching nothing, a build or run failure)\n"
            "without --fallback-cpu; 2 usage error.\n");
}

enum { OPT_SIZE = 256, OPT_PRECISION, OPT_RUNS, OPT_LEVELS };

static const char *const precision_names[] = { "float", "double", NULL };

static int compare_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

/* One untimed warm-up, then `runs` timed runs of the forward transform of a
 * fresh copy of `source`; *failed is the run that failed (0: the warm-up). */
static wt_status time_dwt(wt_context *ctx, wt_backend backend, wt_precision precision,
                          const void *source, void *work, size_t side, int levels,
                          double *times, int runs, int *failed)
{
    const size_t bytes = side * side * (precision == WT_PRECISION_DOUBLE ? sizeof(double)
                                                                         : sizeof(float));
    wt_status st;
    int r;
    cli_progress_begin("bench", runs + 1);
    memcpy(work, source, bytes);
    st = wt_dwt2d(ctx, backend, precision, WT_FORWARD, work, side, side, levels);
    if (st != WT_OK) {
        cli_progress_end();
        *failed = 0;
        return st;
    }
    cli_progress_step(1);
    for (r = 0; r < runs; ++r) {
        double t0, t1;
        memcpy(work, source, bytes);
        t0 = cli_now_ms();
        st = wt_dwt2d(ctx, backend, precision, WT_FORWARD, work, side, side, levels);
        t1 = cli_now_ms();
        if (st != WT_OK) {
            cli_progress_end();
            *failed = r + 1;
            return st;
        }
        times[r] = t1 - t0;
        cli_progress_step(r + 2);
    }
    cli_progress_end();
    return WT_OK;
}

static int bench_dwt(int argc, char **argv)
{
    static const struct option longopts[] = {
        { "size", required_argument, NULL, OPT_SIZE },
        { "precision", required_argument, NULL, OPT_PRECISION },
        { "runs", required_argument, NULL, OPT_RUNS },
        { "levels", required_argument, NULL, OPT_LEVELS },
        CLI_BACKEND_LONGOPTS,
        { "help", no_argument, NULL, 'h' },
        { NULL, 0, NULL, 0 },
    };
    long size = -1, runs = 7, levels_opt = -1;
    int precision = WT_PRECISION_FLOAT;
    int c, r, rc = CLI_EXIT_FAILURE, levels, max_levels;
    size_t n, i, elem;
    void *source = NULL, *work = NULL;
    double *times = NULL, median;
    wt_context *ctx = NULL;
    wt_status st;
    cli_rng rng;
    cli_backend be;
    char backend_text[400];
    int failed_run = 0;

    cli_backend_init(&be);
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":h", longopts, NULL)) != -1) {
        switch (c) {
        case OPT_SIZE:
            if (cli_parse_long("--size", optarg, 1, 16384, &size) != 0)
                return CLI_EXIT_USAGE;
            break;
        case CLI_OPT_BACKEND:
        case CLI_OPT_FALLBACK_CPU:
            if (cli_backend_option(&be, c, optarg) != 0)
                return CLI_EXIT_USAGE;
            break;
        case OPT_PRECISION:
            if (cli_parse_choice("--precision", optarg, precision_names, &precision) != 0)
                return CLI_EXIT_USAGE;
            break;
        case OPT_RUNS:
            if (cli_parse_long("--runs", optarg, 1, 1000, &runs) != 0)
                return CLI_EXIT_USAGE;
            break;
        case OPT_LEVELS:
            if (cli_parse_long("--levels", optarg, 0, WT_MAX_LEVELS, &levels_opt) != 0)
                return CLI_EXIT_USAGE;
            break;
        case 'h':
            cmd_bench_help(stdout);
            return CLI_EXIT_OK;
        default:
            return cli_getopt_error(c, argv, longopts);
        }
    }
    if (optind < argc)
        return cli_usage_error("unexpected argument '%s'", argv[optind]);
    if (size < 0)
        return cli_usage_error("missing --size N");
    n = (size_t)size * (size_t)size;
    max_levels = wt_dwt_levels_2d((size_t)size, (size_t)size);
    if (levels_opt > max_levels)
        return cli_usage_error("--levels %ld: a %ldx%ld plane allows at most %d level%s (" CLI_LEVEL_RULE ")",
                               levels_opt, size, size, max_levels, max_levels == 1 ? "" : "s");
    levels = levels_opt >= 0 ? (int)levels_opt : max_levels;

    if ((st = wt_context_create(&ctx)) != WT_OK)
        return cli_status_error(NULL, st, "creating a context");
    if ((rc = cli_backend_resolve(&be, ctx, precision == WT_PRECISION_DOUBLE)) != CLI_EXIT_OK)
        goto done;
    rc = CLI_EXIT_FAILURE;
    elem = precision == WT_PRECISION_DOUBLE ? sizeof(double) : sizeof(float);
    source = malloc(n * elem);
    work = malloc(n * elem);
    times = malloc((size_t)runs * sizeof *times);
    if (source == NULL || work == NULL || times == NULL) {
        cli_error("out of memory for a %ldx%ld plane", size, size);
        goto done;
    }
    cli_rng_seed(&rng, 12345u);
    for (i = 0; i < n; ++i) {
        const double v = cli_rng_uniform(&rng);
        if (precision == WT_PRECISION_DOUBLE)
            ((double *)source)[i] = v;
        else
            ((float *)source)[i] = (float)v;
    }

    printf("bench dwt: %ldx%ld %s, %d level%s (max %d), %d timed run%s after 1 warm-up\n",
           size, size, precision_names[precision], levels, levels == 1 ? "" : "s",
           max_levels, (int)runs, runs == 1 ? "" : "s");
    cli_backend_describe(&be, backend_text, sizeof backend_text);
    printf("backend: %s\n", backend_text);
    fflush(stdout);

    /* On a device failure with --fallback-cpu every run is redone on the
     * CPU: the times of one median all come from one backend. */
    for (;;) {
        st = time_dwt(ctx, be.backend, (wt_precision)precision, source, work, (size_t)size,
                      levels, times, (int)runs, &failed_run);
        if (!cli_backend_retry(&be, ctx, st))
            break;
        cli_backend_describe(&be, backend_text, sizeof backend_text);
        printf("backend: %s\n", backend_text);
        fflush(stdout);
    }
    if (st != WT_OK) {
        if (failed_run == 0)
            rc = cli_backend_error(&be, ctx, st, "warm-up run");
        else
            rc = cli_backend_error(&be, ctx, st, "run %d", failed_run);
        goto done;
    }
    for (r = 0; r < (int)runs; ++r)
        printf("run %d: %.3f ms\n", r + 1, times[r]);
    qsort(times, (size_t)runs, sizeof *times, compare_double);
    median = runs % 2 ? times[runs / 2] : 0.5 * (times[runs / 2 - 1] + times[runs / 2]);
    printf("median_ms=%.3f\n", median);
    rc = CLI_EXIT_OK;
done:
    free(source);
    free(work);
    free(times);
    wt_context_free(ctx);
    return rc;
}

enum {
    OPT_METHOD = 300,
    OPT_SCENE,
    OPT_SCALE,
    OPT_WSIZE,
    OPT_TEXTURE,
    OPT_TOL,
    OPT_HORIZON,
    OPT_THREADS,
    OPT_TILE,
    OPT_ANISO,
    OPT_ANGLE
};

static const char *const scene_names[] = { "minify", "horizon", NULL };

/* The horizon scene on an n x n output: with W = 1 + v / D, texture (u, v) goes
 * to x = n/2 + (u - uc) / (S W), y = yh + (n - yh) / W: v = 0 is the bottom
 * edge, v -> infinity the horizon row yh = n / 4; D = (n - yh) S makes the
 * bottom row isotropic at S texels per pixel. uc centres the texture. */
static void horizon_homography(double n, double scale, double texture, double hm[9])
{
    const double yh = 0.25 * n, d = (n - yh) * scale, uc = 0.5 * texture;
    hm[0] = 1.0 / scale;
    hm[1] = 0.5 * n / d;
    hm[2] = 0.5 * n - uc / scale;
    hm[3] = 0.0;
    hm[4] = yh / d;
    hm[5] = n;
    hm[6] = 0.0;
    hm[7] = 1.0 / d;
    hm[8] = 1.0;
}

static int bench_warp(int argc, char **argv)
{
    static const struct option longopts[] = {
        { "method", required_argument, NULL, OPT_METHOD },
        { "scene", required_argument, NULL, OPT_SCENE },
        { "scale", required_argument, NULL, OPT_SCALE },
        { "size", required_argument, NULL, OPT_WSIZE },
        { "texture", required_argument, NULL, OPT_TEXTURE },
        { "tol", required_argument, NULL, OPT_TOL },
        { "horizon-periods", required_argument, NULL, OPT_HORIZON },
        { "threads", required_argument, NULL, OPT_THREADS },
        { "tile", required_argument, NULL, OPT_TILE },
        { "aniso", required_argument, NULL, OPT_ANISO },
        { "angle", required_argument, NULL, OPT_ANGLE },
        CLI_BACKEND_LONGOPTS,
        { "help", no_argument, NULL, 'h' },
        { NULL, 0, NULL, 0 },
    };
    int method = WT_METHOD_INTERP, scene = 0, c, rc = CLI_EXIT_FAILURE;
    long size = 64, side = 256, threads = 0, tile = 0;
    double scale = 1.0, tol = -1.0, horizon = -1.0, aniso = 1.0, angle = 0.0, hm[9], t0, ms,
           pixels;
    int aniso_given = 0, angle_given = 0;
    float *texels = NULL, *out = NULL;
    wt_context *ctx = NULL;
    wt_texture *tex = NULL;
    wt_texture_params tp;
    wt_texture_info info;
    wt_mapping map;
    wt_prefilter filter;
    wt_warp_params params;
    wt_warp_stats stats;
    cli_warp_bar bar;
    wt_status st;
    cli_backend be;
    char backend_text[400];

    cli_backend_init(&be);
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":h", longopts, NULL)) != -1) {
        switch (c) {
        case OPT_METHOD:
            if (cli_parse_choice("--method", optarg, cli_method_names, &method) != 0)
                return CLI_EXIT_USAGE;
            break;
        case OPT_SCENE:
            if (cli_parse_choice("--scene", optarg, scene_names, &scene) != 0)
                return CLI_EXIT_USAGE;
            break;
        case OPT_SCALE:
            if (cli_parse_double("--scale", optarg, 0.01, 100000.0, &scale) != 0)
                return CLI_EXIT_USAGE;
            break;
        case OPT_WSIZE:
            if (cli_parse_long("--size", optarg, 1, 4096, &size) != 0)
                return CLI_EXIT_USAGE;
            break;
        case OPT_TEXTURE:
            if (cli_parse_long("--texture", optarg, 8, 8192, &side) != 0)
                return CLI_EXIT_USAGE;
            break;
        case OPT_TOL:
            if (cli_parse_positive("--tol", optarg, 1.0, 0, &tol) != 0)
                return CLI_EXIT_USAGE;
            break;
        case OPT_HORIZON:
            if (cli_parse_positive("--horizon-periods", optarg, HUGE_VAL, 1, &horizon) != 0)
                return CLI_EXIT_USAGE;
            break;
        case OPT_THREADS:
            if (cli_parse_long("--threads", optarg, 0, CLI_MAX_THREADS, &threads) != 0)
                return CLI_EXIT_USAGE;
            break;
        case OPT_TILE:
            if (cli_parse_long("--tile", optarg, 0, CLI_MAX_TILE, &tile) != 0)
                return CLI_EXIT_USAGE;
            break;
        case OPT_ANISO:
            if (cli_parse_double("--aniso", optarg, 1.0, 100000.0, &aniso) != 0)
                return CLI_EXIT_USAGE;
            aniso_given = 1;
            break;
        case OPT_ANGLE:
            if (cli_parse_double("--angle", optarg, -360.0, 360.0, &angle) != 0)
                return CLI_EXIT_USAGE;
            angle_given = 1;
            break;
        case CLI_OPT_BACKEND:
        case CLI_OPT_FALLBACK_CPU:
            if (cli_backend_option(&be, c, optarg) != 0)
                return CLI_EXIT_USAGE;
            break;
        case 'h':
            cmd_bench_help(stdout);
            return CLI_EXIT_OK;
        default:
            return cli_getopt_error(c, argv, longopts);
        }
    }
    if (optind < argc)
        return cli_usage_error("unexpected argument '%s'", argv[optind]);
    if (scene != 0 && (aniso_given || angle_given))
        return cli_usage_error("%s applies to the minify scene only",
                               aniso_given ? "--aniso" : "--angle");

    texels = malloc((size_t)side * (size_t)side * 3 * sizeof *texels);
    out = malloc((size_t)size * (size_t)size * 3 * sizeof *out);
    if (texels == NULL || out == NULL) {
        cli_error("out of memory for the texture or the output");
        goto done;
    }
    cli_checker_texture(texels, (size_t)side, 8, 20240611u);
    if ((st = wt_context_create(&ctx)) != WT_OK) {
        rc = cli_status_error(NULL, st, "creating a context");
        goto done;
    }
    if ((rc = cli_backend_resolve(&be, ctx, 0)) != CLI_EXIT_OK)
        goto done;
    rc = CLI_EXIT_FAILURE;
    wt_texture_params_defaults(&tp);
    tp.wrap = WT_WRAP_PERIODIC;
    tp.project = 1;
    tp.backend = cli_backend_double(&be);
    st = wt_texture_create(ctx, texels, (size_t)side, (size_t)side, 3, &tp, &tex);
    if (cli_backend_retry(&be, ctx, st)) {
        tp.backend = be.backend;
        st = wt_texture_create(ctx, texels, (size_t)side, (size_t)side, 3, &tp, &tex);
    }
    if (st == WT_OK)
        st = wt_texture_get_info(tex, &info);
    if (st != WT_OK) {
        rc = cli_backend_error(&be, ctx, st, "decomposing the texture");
        goto done;
    }
    if (scene == 0) {
        /* diag(1/S, 1/(S A)) R(-angle): the inverse takes the output's x and y
         * axes to S (cos, sin) and S A (-sin, cos) in the texture. */
        const double th = angle * (M_PI / 180.0);
        const double co = angle_given ? cos(th) : 1.0, si = angle_given ? sin(th) : 0.0;
        memset(hm, 0, sizeof hm);
        hm[0] = co / scale;
        hm[1] = si / scale;
        hm[3] = si != 0.0 ? -si / (scale * aniso) : 0.0;   /* not -0 */
        hm[4] = co / (scale * aniso);
        hm[8] = 1.0;
    } else {
        horizon_homography((double)size, scale, (double)side, hm);
    }
    if ((st = wt_mapping_homography(ctx, hm, &map)) != WT_OK) {
        rc = cli_status_error(ctx, st, "the %s mapping", scene_names[scene]);
        goto done;
    }
    wt_prefilter_defaults(&filter, WT_FILTER_GAUSSIAN);
    wt_warp_params_defaults(&params);
    if (tol > 0.0)
        wt_warp_params_set_tol(&params, tol);
    if (horizon > 0.0)
        params.horizon_periods = horizon;
    params.method = (wt_method)method;
    params.backend = be.backend;
    params.threads = (int)threads;
    params.tile_pixels = (size_t)tile;
    params.progress = cli_warp_progress;
    params.progress_user = &bar;

    printf("bench warp: method %s, scene %s, scale %g, output %ldx%ld, texture %ldx%ld "
           "checkerboard (periodic, %d levels)",
           cli_method_names[method], scene_names[scene], scale, size, size, side, side,
           info.levels);
    if (method == WT_METHOD_WAVELET || method == WT_METHOD_INTERP)
        printf(", tol %g", params.tol);
    printf(", horizon periods %g\n", params.horizon_periods);
    printf("homography: %.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", map.h[0], map.h[1],
           map.h[2], map.h[3], map.h[4], map.h[5], map.h[6], map.h[7], map.h[8]);
    if (scene == 0 && (aniso_given || angle_given))
        printf("footprint: %g texels per output pixel (%g along the short axis, %g along "
               "the long one, angle %g degrees)\n",
               scale * scale * aniso, scale, scale * aniso, angle);
    else if (scene == 0)
        printf("footprint: %g texels per output pixel\n", scale * scale);
    cli_backend_describe(&be, backend_text, sizeof backend_text);
    printf("backend: %s", backend_text);
    if (be.backend == WT_BACKEND_OPENCL && tp.backend == WT_BACKEND_CPU)
        printf("; decomposition on %s (the device has no fp64)", cli_backend_name(tp.backend));
    printf("\n");
    fflush(stdout);

    /* On a device failure with --fallback-cpu the call is timed again on the CPU. */
    for (;;) {
        cli_warp_bar_begin(&bar, "bench", (size_t)size);
        t0 = cli_now_ms();
        st = wt_warp(ctx, tex, &map, &filter, (size_t)size, (size_t)size, &params, out, &stats);
        ms = cli_now_ms() - t0;
        cli_progress_end();
        if (!cli_backend_retry(&be, ctx, st))
            break;
        params.backend = be.backend;
        cli_backend_describe(&be, backend_text, sizeof backend_text);
        printf("backend: %s\n", backend_text);
        fflush(stdout);
    }
    if (st != WT_OK) {
        rc = cli_backend_error(&be, ctx, st, "warping (%s method)", cli_method_names[method]);
        goto done;
    }
    pixels = (double)size * (double)size;
    printf("pixels: %.0f\n", pixels);
    printf("wall time: %.3f ms\n", ms);
    printf("wall time per pixel: %.3f us\n", 1e3 * ms / pixels);
    cli_print_warp_stats("", (wt_method)method, &stats);
    printf("us_per_pixel=%.3f\n", 1e3 * ms / pixels);
    rc = CLI_EXIT_OK;
done:
    free(texels);
    free(out);
    wt_texture_free(tex);
    wt_context_free(ctx);
    return rc;
}

int cmd_bench(int argc, char **argv)
{
    if (argc < 2)
        return cli_usage_error("missing what to benchmark (dwt, warp or trade)");
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        cmd_bench_help(stdout);
        return CLI_EXIT_OK;
    }
    if (strcmp(argv[1], "dwt") == 0)
        return bench_dwt(argc - 1, argv + 1);
    if (strcmp(argv[1], "warp") == 0)
        return bench_warp(argc - 1, argv + 1);
    if (strcmp(argv[1], "trade") == 0)
        return cli_bench_trade(argc - 1, argv + 1);
    if (argv[1][0] == '-')
        return cli_usage_error("unknown option '%s' (expected 'dwt', 'warp' or 'trade' first)",
                               argv[1]);
    return cli_usage_error("unknown benchmark '%s' (expected dwt, warp or trade)", argv[1]);
}
