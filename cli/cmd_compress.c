/* wavetex compress: decompose a texture, keep the largest coefficients,
 * reconstruct, report what was kept and the PSNR. */
#include "cli.h"
#include "option_table.h"

#include <math.h>
#include <stdlib.h>

static const cli_opt compress_help[] = { CLI_O_COMPRESS_KEEP,   CLI_O_COMPRESS_THRESHOLD,
                                         CLI_O_COMPRESS_LEVELS, CLI_O_COMPRESS_WRAP,
                                         CLI_O_BACKEND,         CLI_O_FALLBACK_CPU,
                                         CLI_O_MAX_PIXELS,      CLI_O_HELP,
                                         CLI_O_END };

void cmd_compress_help(FILE *f)
{
    fprintf(f,
            "Usage: wavetex compress IN OUT (--keep FRACTION | --threshold T)\n"
            "                        [--levels N] [--wrap periodic|mirror]\n"
            "                        [--backend cpu|opencl] [--fallback-cpu]\n"
            "\n"
            "Decomposes IN (1 to 4 channels) as a texture: the Eq. (8) initial projection,\n"
            "then the periodic 2-D D6 decomposition of every channel. Keeps the largest\n"
            "coefficient positions (magnitude = L2 norm over the channels), reconstructs\n"
            "the image from them and writes it to OUT (any format: 8-bit formats such as\n"
            "PNG get values clamped to [0, 1]). Prints the positions kept, their fraction\n"
            "of all positions, the bytes of the sparse (CRS) storage, the PSNR against IN\n"
            "(peak 1.0; \"inf\" when exact), the positions kept per level and subband\n"
            "and the backend of the decomposition (in double: OpenCL needs fp64).\n"
            "\n"
            "Options (exactly one of --keep and --threshold):\n");
    cli_options_help(f, compress_help);
    fprintf(f,
            "\n"
            "Exit status: 0 ok; 1 I/O, bad image data (NaN, infinity, channel count) or\n"
            "the OpenCL device (none with --backend opencl, WAVETEX_DEVICE matching\n"
            "nothing, no fp64, a build or run failure) without --fallback-cpu; 2 usage\n"
            "error.\n");
}

static const char band_letters[4] = { 's', 'h', 'v', 'd' };

static void print_report(const wt_compress_report *r)
{
    int j, b;
    printf("kept per level and subband:\n");
    printf("  level %10c %10c %10c %10c\n", band_letters[0], band_letters[1], band_letters[2],
           band_letters[3]);
    for (j = r->levels; j >= (r->levels == 0 ? 0 : 1) && j <= WT_MAX_LEVELS; --j) {
        printf("  %5d", j);
        for (b = 0; b < 4; ++b) {
            const int exists = b == WT_SUBBAND_S ? j == r->levels : j >= 1;
            if (exists)
                printf(" %10zu", r->kept_per_band[j][b]);
            else
                printf(" %10s", "-");
        }
        printf("\n");
    }
}

int cmd_compress(int argc, char **argv)
{
    cli_opts o;
    double keep, threshold, psnr = 0.0;
    int have_keep, have_threshold, wrap;
    long levels_opt;
    const char *in, *out;
    wtio_image img;
    wtio_limit limit;
    wt_context *ctx = NULL;
    wt_texture *tex = NULL;
    wt_texture_params tp;
    wt_texture_info info;
    wt_compress_params cp;
    wt_compress_report report;
    float *recon = NULL;
    cli_backend be;
    char backend_text[400];
    size_t w, h, n;
    int rc;
    wt_status st;

    wtio_image_init(&img);
    if ((rc = cli_options_parse(argc, argv, CLI_CMD_COMPRESS, cmd_compress_help, &o)) !=
            CLI_OPTS_PARSED ||
        (rc = cli_input_limit(&o, &limit)) != CLI_EXIT_OK)
        return rc;
    have_keep = cli_opt_given(&o, CLI_O_COMPRESS_KEEP);
    keep = cli_opt_double(&o, CLI_O_COMPRESS_KEEP, -1.0);
    have_threshold = cli_opt_given(&o, CLI_O_COMPRESS_THRESHOLD);
    threshold = cli_opt_double(&o, CLI_O_COMPRESS_THRESHOLD, -1.0);
    levels_opt = cli_opt_long(&o, CLI_O_COMPRESS_LEVELS, -1);
    wrap = cli_opt_index(&o, CLI_O_COMPRESS_WRAP, WT_WRAP_PERIODIC); /* wt_wrap's order */
    cli_backend_from_options(&be, &o);
    if ((rc = cli_take_in_out(argc, argv, &in, &out)) != CLI_EXIT_OK)
        return rc;
    if (have_keep + have_threshold != 1)
        return cli_usage_error("give exactly one of --keep FRACTION and --threshold T");
    if ((rc = cli_check_output_format(out)) != CLI_EXIT_OK)
        return rc;
    if ((rc = cli_check_out_path(in, out)) != CLI_EXIT_OK)
        return rc;

    if ((rc = cli_read_image(in, &limit, &img)) != CLI_EXIT_OK)
        return rc;
    if ((rc = cli_check_channels(in, &img)) != CLI_EXIT_OK ||
        (rc = cli_check_output_channels(out, img.channels)) != CLI_EXIT_OK)
        goto done;
    w = (size_t)img.width;
    h = (size_t)img.height;
    /* The decomposed period: the image, or its 2w x 2h mirror extension. */
    if ((rc = cli_check_texture_levels(w, h, wrap, levels_opt)) != CLI_EXIT_OK)
        goto done;
    if ((rc = cli_check_finite(in, &img)) != CLI_EXIT_OK)
        goto done;

    if ((st = wt_context_create(&ctx)) != WT_OK) {
        rc = cli_status_error(NULL, st, "creating a context");
        goto done;
    }
    be.probe = CLI_PROBE_OPEN | CLI_PROBE_DWT_DOUBLE;
    if ((rc = cli_backend_resolve(&be, ctx, 1)) != CLI_EXIT_OK)
        goto done;
    wt_texture_params_defaults(&tp);
    tp.wrap = (wt_wrap)wrap;
    tp.project = 1;
    tp.levels = levels_opt >= 0 ? (int)levels_opt : WT_LEVELS_MAX;
    tp.backend = be.backend;
    st = wt_texture_create(ctx, img.pixels, w, h, img.channels, &tp, &tex);
    if (cli_backend_retry(&be, ctx, st)) {
        tp.backend = be.backend;
        st = wt_texture_create(ctx, img.pixels, w, h, img.channels, &tp, &tex);
    }
    if (st != WT_OK) {
        rc = cli_backend_error(&be, ctx, st, "decomposing '%s'", in);
        goto done;
    }
    wt_compress_params_defaults(&cp);
    if (have_keep) {
        cp.mode = WT_KEEP_FRACTION;
        cp.keep_fraction = keep;
    } else {
        cp.mode = WT_KEEP_THRESHOLD;
        cp.threshold = threshold;
    }
    if ((st = wt_texture_compress(ctx, tex, &cp, &report)) != WT_OK) {
        rc = cli_status_error(ctx, st, "compressing");
        goto done;
    }
    if ((st = wt_texture_get_info(tex, &info)) != WT_OK) {
        rc = cli_status_error(ctx, st, "texture info");
        goto done;
    }
    n = w * h * (size_t)img.channels;
    recon = malloc(n * sizeof *recon);
    if (recon == NULL) {
        cli_error("out of memory for the reconstruction");
        rc = CLI_EXIT_FAILURE;
        goto done;
    }
    if ((st = wt_texture_reconstruct(tex, recon)) != WT_OK) {
        rc = cli_status_error(ctx, st, "reconstructing");
        goto done;
    }
    if ((st = wt_psnr(img.pixels, recon, n, 1.0, &psnr)) != WT_OK) {
        rc = cli_status_error(ctx, st, "computing the PSNR");
        goto done;
    }
    if ((rc = cli_write_image(out, recon, img.width, img.height, img.channels)) != CLI_EXIT_OK)
        goto done;

    printf("input: %s, %zux%zu, %d channel%s\n", in, w, h, img.channels,
           img.channels == 1 ? "" : "s");
    printf("levels: %d; wrap: %s; period: %zux%zu\n", report.levels,
           cli_opt_choices(CLI_O_COMPRESS_WRAP)[wrap], info.period_w, info.period_h);
    if (have_keep)
        printf("budget: keep fraction %g\n", keep);
    else
        printf("budget: magnitude > %g\n", threshold);
    printf("kept: %zu of %zu positions (%.4f%%)\n", report.kept, report.coefficients,
           report.coefficients ? 100.0 * (double)report.kept / (double)report.coefficients : 0.0);
    printf("bytes: %zu\n", report.bytes);
    if (isinf(psnr))
        printf("PSNR: inf dB\n");
    else
        printf("PSNR: %.2f dB\n", psnr);
    print_report(&report);
    cli_backend_describe(&be, backend_text, sizeof backend_text);
    printf("backend: %s\n", backend_text);
    printf("wrote: %s\n", out);
    rc = CLI_EXIT_OK;
done:
    free(recon);
    wt_texture_free(tex);
    wt_context_free(ctx);
    wtio_image_free(&img);
    return rc;
}
