/* wavetex demo: the main job on a built-in scene: decompose a texture once,
 * compress it at several budgets, report size and PSNR, write the images;
 * then warp a checkerboard plane towards the horizon with the interp and
 * wavelet methods and the direct ground truth, and report their agreement
 * and cost. */
#include "cli.h"
#include "option_table.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double budgets[] = { 0.005, 0.01, 0.02, 0.05, 0.10, 0.25, 1.0 };
#define BUDGET_COUNT (sizeof budgets / sizeof budgets[0])

static const cli_opt demo_help[] = { CLI_O_DEMO_OUT, CLI_O_DEMO_SIZE,    CLI_O_DEMO_WARP_SIZE,
                                     CLI_O_BACKEND,  CLI_O_FALLBACK_CPU, CLI_O_HELP,
                                     CLI_O_END };

void cmd_demo_help(FILE *f)
{
    fprintf(f,
            "Usage: wavetex demo [--out DIR] [--size N] [--warp-size M]\n"
            "                    [--backend cpu|opencl] [--fallback-cpu]\n"
            "\n"
            "Generates a deterministic N x N RGB scene (a checkerboard, smooth colour\n"
            "ramps, a zone plate and rings, with a little seeded noise), decomposes it\n"
            "as a periodic texture (Eq. (8) projection, full D6 decomposition) and keeps\n"
            "0.5%%, 1%%, 2%%, 5%%, 10%%, 25%% and 100%% of the coefficient positions.\n"
            "Prints keep %%, positions kept, bytes of the sparse storage and PSNR (peak\n"
            "1.0), and writes DIR/original.png and DIR/keep-F.png per budget (F the kept\n"
            "fraction, e.g. keep-0.010.png). DIR is created when missing.\n"
            "\n"
            "Then warps a 128 x 128 checkerboard (16 x 16 squares, seeded colours) on a\n"
            "perspective plane towards the horizon onto an M x M image, gaussian\n"
            "prefilter (sigma 0.5, radius 2), with the wavelet method at the default tol\n"
            "and with the direct ground truth (texel-centre sum); prints the PSNR between\n"
            "them, both times and the per-pixel counts, and writes DIR/plane-wavelet.png\n"
            "and DIR/plane-direct.png.\n"
            "\n"
            "The backend runs the decompositions (where the device has fp64) and the\n"
            "wavelet method's merge, as for 'wavetex warp'.\n"
            "\n"
            "Options:\n");
    cli_options_help(f, demo_help);
    fprintf(f,
            "\n"
            "Exit status: 0 ok; 1 I/O failure, or the OpenCL device (none with --backend\n"
            "opencl, WAVETEX_DEVICE matching nothing, a build or run failure) without\n"
            "--fallback-cpu; 2 usage error.\n");
}

static int join_path(char *buf, size_t cap, const char *dir, const char *name)
{
    const size_t len = strlen(dir);
    const int n = snprintf(buf, cap, "%s%s%s", dir, len > 0 && dir[len - 1] == '/' ? "" : "/",
                           name);
    if (n < 0 || (size_t)n >= cap) {
        cli_error("path too long: '%s/%s'", dir, name);
        return -1;
    }
    return 0;
}


/* The resampler part of the demo: the same plane by the interp method (the
 * library's default), the paper's wavelet method and the direct ground truth. */
static int demo_warp(wt_context *ctx, cli_backend *be, const char *dir, size_t side)
{
    enum { TEX = 128 };
    /* texture corners to output points, in units of the output side */
    static const double dst_unit[8] = { 0.375, 0.47, 0.625, 0.47, 1.0, 1.0, 0.0, 1.0 };
    static const double src[8] = { 0, 0, TEX, 0, TEX, TEX, 0, TEX };
    enum { NM = 3 };
    static const wt_method methods[NM] = { WT_METHOD_INTERP, WT_METHOD_WAVELET, WT_METHOD_DIRECT };
    static const char *const files[NM] = { "plane-interp.png", "plane-wavelet.png",
                                           "plane-direct.png" };
    double dst[8], psnr[2];
    float *texels = malloc((size_t)TEX * TEX * 3 * sizeof *texels);
    float *out[NM] = { NULL, NULL, NULL };
    wt_texture *tex = NULL;
    wt_texture_params tp;
    wt_mapping map;
    wt_prefilter filter;
    wt_warp_params params;
    wt_warp_stats stats[NM];
    char path[4096];
    int i, rc = CLI_EXIT_FAILURE;
    const wt_backend backend_before = be->backend;
    wt_status st;

    for (i = 0; i < 8; i++)
        dst[i] = dst_unit[i] * (double)side;
    for (i = 0; i < NM; i++)
        out[i] = malloc(side * side * 3 * sizeof *out[i]);
    if (!texels || !out[0] || !out[1] || !out[2]) {
        cli_error("out of memory for the warp");
        goto done;
    }
    cli_checker_texture(texels, TEX, 16, 7);
    wt_texture_params_defaults(&tp);
    tp.backend = cli_backend_double(be);
    st = wt_texture_create(ctx, texels, TEX, TEX, 3, &tp, &tex);
    if (cli_backend_retry(be, ctx, st)) {
        tp.backend = be->backend;
        st = wt_texture_create(ctx, texels, TEX, TEX, 3, &tp, &tex);
    }
    if (st == WT_OK)
        st = wt_mapping_perspective(ctx, src, dst, &map);
    if (st != WT_OK) {
        cli_backend_error(be, ctx, st, "setting up the warp");
        goto done;
    }
    wt_prefilter_defaults(&filter, WT_FILTER_GAUSSIAN);
    cli_progress_begin("demo warp", NM);
    for (i = 0; i < NM; i++) {
        wt_warp_params_defaults(&params);
        params.method = methods[i];
        params.backend = be->backend;
        st = wt_warp(ctx, tex, &map, &filter, side, side, &params, out[i], &stats[i]);
        if (cli_backend_retry(be, ctx, st)) {
            params.backend = be->backend;
            st = wt_warp(ctx, tex, &map, &filter, side, side, &params, out[i], &stats[i]);
        }
        if (st != WT_OK) {
            cli_progress_end();
            cli_backend_error(be, ctx, st, "warping");
            goto done;
        }
        if (join_path(path, sizeof path, dir, files[i]) != 0 ||
            cli_write_image(path, out[i], (int)side, (int)side, 3) != CLI_EXIT_OK) {
            cli_progress_end();
            goto done;
        }
        cli_progress_step(i + 1);
    }
    cli_progress_end();
    wt_psnr(out[2], out[0], side * side * 3, 1.0, &psnr[0]);
    wt_psnr(out[2], out[1], side * side * 3, 1.0, &psnr[1]);
    printf("\ndemo warp: %dx%d checkerboard on a plane towards the horizon, %zux%zu output, "
           "gaussian sigma 0.5\n", TEX, TEX, side, side);
    printf("  interp (tol %g):  %9.1f ms, %.0f filter samples, %.0f coefficients per pixel  "
           "%s\n", params.tol, 1e3 * stats[0].total_seconds, stats[0].samples_mean,
           stats[0].filter_coefs_mean, files[0]);
    printf("  wavelet (tol %g): %9.1f ms, %.0f patches, %.0f filter coefficients, %.0f merge "
           "pairs per pixel  %s\n", params.tol, 1e3 * stats[1].total_seconds,
           stats[1].patches_mean, stats[1].filter_coefs_mean, stats[1].merge_pairs_mean,
           files[1]);
    printf("  direct:            %9.1f ms, %.0f texels per pixel  %s\n",
           1e3 * stats[2].total_seconds, stats[2].texels_mean, files[2]);
    if (be->backend != backend_before) {
        char backend_text[400];
        cli_backend_describe(be, backend_text, sizeof backend_text);
        printf("  backend: %s\n", backend_text);
    }
    for (i = 0; i < 2; i++) {
        if (isinf(psnr[i]))
            printf("  PSNR %s against direct: inf\n", i ? "wavelet" : "interp");
        else
            printf("  PSNR %s against direct: %.2f dB\n", i ? "wavelet" : "interp", psnr[i]);
    }
    printf("  interp is %.0fx faster than wavelet here\n",
           stats[1].total_seconds / stats[0].total_seconds);
    rc = CLI_EXIT_OK;
done:
    wt_texture_free(tex);
    free(texels);
    for (i = 0; i < NM; i++)
        free(out[i]);
    return rc;
}

int cmd_demo(int argc, char **argv)
{
    cli_opts o;
    const char *dir;
    long size, warp_size;
    float *scene = NULL, *recon = NULL;
    wt_context *ctx = NULL;
    wt_texture *tex = NULL;
    wt_texture_params tp;
    wt_texture_info info;
    wt_compress_params cp;
    wt_compress_report reports[BUDGET_COUNT];
    double psnrs[BUDGET_COUNT];
    char path[4096], name[64];
    size_t n, b;
    int parsed, rc = CLI_EXIT_FAILURE;
    wt_status st;
    cli_backend be;
    char backend_text[400];

    if ((parsed = cli_options_parse(argc, argv, CLI_CMD_DEMO, cmd_demo_help, &o)) !=
            CLI_OPTS_PARSED ||
        (parsed = cli_options_no_operands(argc, argv)) != CLI_EXIT_OK)
        return parsed;
    dir = cli_opt_string(&o, CLI_O_DEMO_OUT, "demo-out");
    size = cli_opt_long(&o, CLI_O_DEMO_SIZE, 512);
    warp_size = cli_opt_long(&o, CLI_O_DEMO_WARP_SIZE, 64);
    cli_backend_from_options(&be, &o);

    n = (size_t)size * (size_t)size * 3;
    scene = malloc(n * sizeof *scene);
    recon = malloc(n * sizeof *recon);
    if (scene == NULL || recon == NULL) {
        cli_error("out of memory for a %ldx%ld scene", size, size);
        goto done;
    }
    /* The backend first: a device error leaves no directory or image behind. */
    if ((st = wt_context_create(&ctx)) != WT_OK) {
        cli_status_error(NULL, st, "creating a context");
        goto done;
    }
    be.probe = CLI_PROBE_OPEN | CLI_PROBE_DWT_DOUBLE | CLI_PROBE_INTERP | CLI_PROBE_MERGE;
    be.probe_channels = 3;
    if (cli_backend_resolve(&be, ctx, 0) != CLI_EXIT_OK)
        goto done;
    /* The images are PNGs: without the image module, say so before any
     * directory is made or work done. */
    if (join_path(path, sizeof path, dir, "original.png") != 0 ||
        cli_check_output_format(path) != CLI_EXIT_OK)
        goto done;
    if (cli_make_dirs(dir) != CLI_EXIT_OK)
        goto done;
    cli_progress_begin("demo", (int)BUDGET_COUNT + 1);
    cli_demo_scene(scene, (size_t)size, (size_t)size);
    if (join_path(path, sizeof path, dir, "original.png") != 0 ||
        cli_write_image(path, scene, (int)size, (int)size, 3) != CLI_EXIT_OK)
        goto done_progress;
    wt_texture_params_defaults(&tp);
    tp.project = 1;
    tp.backend = cli_backend_double(&be);
    st = wt_texture_create(ctx, scene, (size_t)size, (size_t)size, 3, &tp, &tex);
    if (cli_backend_retry(&be, ctx, st)) {
        tp.backend = be.backend;
        st = wt_texture_create(ctx, scene, (size_t)size, (size_t)size, 3, &tp, &tex);
    }
    if (st == WT_OK)
        st = wt_texture_get_info(tex, &info);
    if (st != WT_OK) {
        cli_backend_error(&be, ctx, st, "decomposing the scene");
        goto done_progress;
    }
    cli_progress_step(1);

    for (b = 0; b < BUDGET_COUNT; ++b) {
        wt_compress_params_defaults(&cp);
        cp.mode = WT_KEEP_FRACTION;
        cp.keep_fraction = budgets[b];
        if ((st = wt_texture_compress(ctx, tex, &cp, &reports[b])) != WT_OK) {
            cli_status_error(ctx, st, "compressing at %g", budgets[b]);
            goto done_progress;
        }
        if ((st = wt_texture_reconstruct(tex, recon)) != WT_OK ||
            (st = wt_psnr(scene, recon, n, 1.0, &psnrs[b])) != WT_OK) {
            cli_status_error(ctx, st, "reconstructing at %g", budgets[b]);
            goto done_progress;
        }
        snprintf(name, sizeof name, "keep-%.3f.png", budgets[b]);
        if (join_path(path, sizeof path, dir, name) != 0 ||
            cli_write_image(path, recon, (int)size, (int)size, 3) != CLI_EXIT_OK)
            goto done_progress;
        cli_progress_step((int)b + 2);
    }
    cli_progress_end();

    printf("demo: %ldx%ld RGB scene, %d levels, periodic, %zu positions; images in %s\n", size,
           size, info.levels, info.coefficients, dir);
    cli_backend_describe(&be, backend_text, sizeof backend_text);
    printf("backend: %s", backend_text);
    if (be.backend == WT_BACKEND_OPENCL && tp.backend == WT_BACKEND_CPU)
        printf("; decompositions on %s (the device has no fp64)", cli_backend_name(tp.backend));
    printf("\n");
    printf("%8s %12s %12s %10s  %s\n", "keep %", "kept", "bytes", "PSNR dB", "file");
    printf("%8s %12s %12s %10s  %s\n", "", "", "", "", "original.png");
    for (b = 0; b < BUDGET_COUNT; ++b) {
        char psnr_text[32];
        if (isinf(psnrs[b]))
            snprintf(psnr_text, sizeof psnr_text, "inf");
        else
            snprintf(psnr_text, sizeof psnr_text, "%.2f", psnrs[b]);
        snprintf(name, sizeof name, "keep-%.3f.png", budgets[b]);
        printf("%7.1f%% %12zu %12zu %10s  %s\n", 100.0 * budgets[b], reports[b].kept,
               reports[b].bytes, psnr_text, name);
    }
    rc = warp_size > 0 ? demo_warp(ctx, &be, dir, (size_t)warp_size) : CLI_EXIT_OK;
    goto done;
done_progress:
    cli_progress_end();
done:
    wt_texture_free(tex);
    wt_context_free(ctx);
    free(scene);
    free(recon);
    return rc;
}
