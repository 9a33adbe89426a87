/* wavetex bench: bench dwt times the full forward 2-D decomposition, bench
 * warp the resampler on a built-in checkerboard. */
#include "cli.h"
#include "option_table.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* The option lines of the help page, from cli/option_table.c. */
static const cli_opt bench_dwt_help[] = {
    CLI_O_BDWT_SIZE, CLI_O_BDWT_PRECISION, CLI_O_BDWT_RUNS, CLI_O_BDWT_LEVELS,
    CLI_O_BACKEND,   CLI_O_FALLBACK_CPU,   CLI_O_HELP,      CLI_O_END
};
static const cli_opt bench_warp_help[] = {
    CLI_O_BWARP_METHOD,  CLI_O_BWARP_SCENE,   CLI_O_BWARP_SCALE,  CLI_O_BWARP_ANISO,
    CLI_O_BWARP_ANGLE,   CLI_O_BWARP_SIZE,    CLI_O_BWARP_TEXTURE, CLI_O_BWARP_TOL,
    CLI_O_BWARP_HORIZON, CLI_O_THREADS,       CLI_O_TILE,         CLI_O_BACKEND,
    CLI_O_FALLBACK_CPU,  CLI_O_END
};

void cmd_bench_help(FILE *f)
{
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
            "Options of bench dwt:\n");
    cli_options_help(f, bench_dwt_help);
    fprintf(f,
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
            "Options of bench warp:\n");
    cli_options_help(f, bench_warp_help);
    fprintf(f,
            "\n"
            "Exit status: 0 ok; 1 resampler failure, or the OpenCL device (none with\n"
            "--backend opencl, WAVETEX_DEVICE matching nothing, a build or run failure)\n"
            "without --fallback-cpu; 2 usage error.\n");
}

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
    cli_opts o;
    long size, runs, levels_opt;
    int precision;
    int r, rc = CLI_EXIT_FAILURE, levels, max_levels;
    size_t n, i, elem;
    void *source = NULL, *work = NULL;
    double *times = NULL, median;
    wt_context *ctx = NULL;
    wt_status st;
    cli_rng rng;
    cli_backend be;
    char backend_text[400];
    int failed_run = 0;

    if ((rc = cli_options_parse(argc, argv, CLI_CMD_BENCH_DWT, cmd_bench_help, &o)) !=
            CLI_OPTS_PARSED ||
        (rc = cli_options_no_operands(argc, argv)) != CLI_EXIT_OK)
        return rc;
    size = cli_opt_long(&o, CLI_O_BDWT_SIZE, -1);
    runs = cli_opt_long(&o, CLI_O_BDWT_RUNS, 7);
    levels_opt = cli_opt_long(&o, CLI_O_BDWT_LEVELS, -1);
    /* --precision's choices are in wt_precision's order */
    precision = cli_opt_index(&o, CLI_O_BDWT_PRECISION, WT_PRECISION_FLOAT);
    cli_backend_from_options(&be, &o);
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
    be.probe = CLI_PROBE_OPEN |
               (precision == WT_PRECISION_DOUBLE ? CLI_PROBE_DWT_DOUBLE : CLI_PROBE_DWT_FLOAT);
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
           size, size, cli_opt_choices(CLI_O_BDWT_PRECISION)[precision], levels,
           levels == 1 ? "" : "s", max_levels, (int)runs, runs == 1 ? "" : "s");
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
    cli_opts o;
    const char *const *scene_names = cli_opt_choices(CLI_O_BWARP_SCENE);
    int method, scene, rc = CLI_EXIT_FAILURE;
    long size, side, threads, tile;
    double scale, tol, horizon, aniso, angle, hm[9], t0, ms, pixels;
    int aniso_given, angle_given;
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

    if ((rc = cli_options_parse(argc, argv, CLI_CMD_BENCH_WARP, cmd_bench_help, &o)) !=
            CLI_OPTS_PARSED ||
        (rc = cli_options_no_operands(argc, argv)) != CLI_EXIT_OK)
        return rc;
    rc = CLI_EXIT_FAILURE;
    method = cli_opt_index(&o, CLI_O_BWARP_METHOD, WT_METHOD_INTERP);
    scene = cli_opt_index(&o, CLI_O_BWARP_SCENE, 0);
    scale = cli_opt_double(&o, CLI_O_BWARP_SCALE, 1.0);
    size = cli_opt_long(&o, CLI_O_BWARP_SIZE, 64);
    side = cli_opt_long(&o, CLI_O_BWARP_TEXTURE, 256);
    tol = cli_opt_double(&o, CLI_O_BWARP_TOL, -1.0);
    horizon = cli_opt_double(&o, CLI_O_BWARP_HORIZON, -1.0);
    threads = cli_opt_long(&o, CLI_O_THREADS, 0);
    tile = cli_opt_long(&o, CLI_O_TILE, 0);
    aniso_given = cli_opt_given(&o, CLI_O_BWARP_ANISO);
    aniso = cli_opt_double(&o, CLI_O_BWARP_ANISO, 1.0);
    angle_given = cli_opt_given(&o, CLI_O_BWARP_ANGLE);
    angle = cli_opt_double(&o, CLI_O_BWARP_ANGLE, 0.0);
    cli_backend_from_options(&be, &o);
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
    be.probe = CLI_PROBE_OPEN;   /* the device; its programs are built in the run */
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
