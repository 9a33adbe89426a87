/* wavetex dwt: forward or inverse 2-D D6 transform of every channel of an image. */
#include "cli.h"
#include "option_table.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const cli_opt dwt_help[] = { CLI_O_DWT_LEVELS,  CLI_O_DWT_INVERSE,  CLI_O_DWT_PRECISION,
                                    CLI_O_BACKEND,     CLI_O_FALLBACK_CPU, CLI_O_MAX_PIXELS,
                                    CLI_O_HELP,        CLI_O_END };

void cmd_dwt_help(FILE *f)
{
    fprintf(f,
            "Usage: wavetex dwt IN OUT [--levels N] [--inverse] [--backend cpu|opencl]\n"
            "                   [--fallback-cpu] [--precision float|double]\n"
            "\n"
            "Periodic 2-D Daubechies D6 (3 vanishing moments, orthonormal) wavelet\n"
            "transform of each channel of IN, written to OUT as float32, all channels.\n"
            "OUT must be a format that stores float32 exactly: .exr, .tif, .tiff or\n"
            ".pfm (PFM holds 1 or 3 channels).\n"
            "\n"
            "Options:\n");
    cli_options_help(f, dwt_help);
    fprintf(f,
            "\n"
            "Layout (Mallat): the coarsest scaling block s is at the top left. At level j,\n"
            "with block size w_j x h_j (w_j = width / 2^j), the detail blocks are\n"
            "  v = psi(x) phi(y)  at columns [w_j, 2 w_j), rows [0, h_j)       top right\n"
            "  h = phi(x) psi(y)  at columns [0, w_j),     rows [h_j, 2 h_j)   bottom left\n"
            "  d = psi(x) psi(y)  at columns [w_j, 2 w_j), rows [h_j, 2 h_j)   bottom right\n"
            "Rows are numbered from the top of the image.\n"
            "\n"
            "Shift convention: coefficient k of a level-j block is <x, phi_{j,k}> with\n"
            "phi_{j,k} supported on [2^j k, 2^j (k + 5)] (\"natural\" indexing).\n"
            "PyWavelets relation: pywt.wavedec2(x, 'db3', mode='periodization', level=L)\n"
            "arranged by pywt.coeffs_to_array equals the output of this command for\n"
            "np.roll(x, (-2, -2), axis=(0, 1)), each block (s and every h, v, d) then\n"
            "rolled by (+2, +2) in its own coordinates; pywt's cH, cV, cD are h, v, d.\n"
            "In 1-D: pywt level-j coefficient o = ours(x shifted left by 2)[(o - 2) mod n_j].\n"
            "\n"
            "Input pixels must be finite; 1 to 4 channels.\n"
            "\n"
            "Exit status: 0 ok; 1 I/O, bad image data (NaN, infinity, channel count) or\n"
            "the OpenCL device (none with --backend opencl, WAVETEX_DEVICE matching\n"
            "nothing, a build or run failure) without --fallback-cpu; 2 usage error (bad\n"
            "option or number, too many levels, OUT format).\n");
}

/* Transforms channel `ch` of the interleaved image in place. */
static wt_status transform_channel(wt_context *ctx, wt_backend backend, wt_precision prec,
                                   wt_direction dir, float *pixels, size_t w, size_t h,
                                   size_t channels, size_t ch, int levels, void *plane)
{
    const size_t n = w * h;
    size_t i;
    wt_status st;
    if (prec == WT_PRECISION_FLOAT) {
        float *p = plane;
        for (i = 0; i < n; ++i)
            p[i] = pixels[i * channels + ch];
    } else {
        double *p = plane;
        for (i = 0; i < n; ++i)
            p[i] = (double)pixels[i * channels + ch];
    }
    st = wt_dwt2d(ctx, backend, prec, dir, plane, w, h, levels);
    if (st != WT_OK)
        return st;
    if (prec == WT_PRECISION_FLOAT) {
        const float *p = plane;
        for (i = 0; i < n; ++i)
            pixels[i * channels + ch] = p[i];
    } else {
        const double *p = plane;
        for (i = 0; i < n; ++i)
            pixels[i * channels + ch] = (float)p[i];
    }
    return WT_OK;
}

int cmd_dwt(int argc, char **argv)
{
    cli_opts o;
    long levels_opt;
    int inverse, precision;
    cli_backend be;
    char backend_text[400];
    const char *in, *out;
    wtio_image img;
    wtio_limit limit;
    wt_context *ctx = NULL;
    void *plane = NULL;
    int max_levels, levels, rc;
    size_t ch, w, h;
    double in_peak = 0;
    wt_status st;

    wtio_image_init(&img);
    if ((rc = cli_options_parse(argc, argv, CLI_CMD_DWT, cmd_dwt_help, &o)) != CLI_OPTS_PARSED ||
        (rc = cli_input_limit(&o, &limit)) != CLI_EXIT_OK)
        return rc;
    levels_opt = cli_opt_long(&o, CLI_O_DWT_LEVELS, -1);
    inverse = cli_opt_given(&o, CLI_O_DWT_INVERSE);
    /* --precision's choices are in wt_precision's order */
    precision = cli_opt_index(&o, CLI_O_DWT_PRECISION, WT_PRECISION_FLOAT);
    cli_backend_from_options(&be, &o);
    if ((rc = cli_take_in_out(argc, argv, &in, &out)) != CLI_EXIT_OK)
        return rc;
    if (wtio_output_kind(out) != WTIO_KIND_FLOAT) {
        const char *ext = wtio_extension(out);
        if (ext[0] == '\0')
            return cli_usage_error("OUT '%s' has no extension; use .exr, .tif, .tiff or .pfm "
                                   "(formats that hold float32)",
                                   out);
        /* Without the image module only PFM is known: an installation
         * problem (exit 1), not a format that cannot hold float32. */
        if (wtio_unavailable())
            return cli_check_output_format(out);
        return cli_usage_error("OUT '%s': format '%s' cannot hold float32 coefficients; use "
                               ".exr, .tif, .tiff or .pfm",
                               out, ext);
    }
    if ((rc = cli_check_out_path(in, out)) != CLI_EXIT_OK)
        return rc;

    if ((rc = cli_read_image(in, &limit, &img)) != CLI_EXIT_OK)
        return rc;
    if ((rc = cli_check_channels(in, &img)) != CLI_EXIT_OK ||
        (rc = cli_check_output_channels(out, img.channels)) != CLI_EXIT_OK)
        goto done;
    w = (size_t)img.width;
    h = (size_t)img.height;
    max_levels = wt_dwt_levels_2d(w, h);
    if (levels_opt > max_levels) {
        rc = cli_usage_error("--levels %ld: a %zux%zu image allows at most %d level%s (" CLI_LEVEL_RULE ")",
                             levels_opt, w, h, max_levels, max_levels == 1 ? "" : "s");
        goto done;
    }
    levels = levels_opt >= 0 ? (int)levels_opt : max_levels;
    if ((rc = cli_check_finite(in, &img)) != CLI_EXIT_OK)
        goto done;
    for (ch = 0; ch < w * h * (size_t)img.channels; ++ch)
        if (fabs(img.pixels[ch]) > in_peak)
            in_peak = fabs(img.pixels[ch]);

    if ((st = wt_context_create(&ctx)) != WT_OK) {
        rc = cli_status_error(NULL, st, "creating a context");
        goto done;
    }
    be.probe = CLI_PROBE_OPEN |
               (precision == WT_PRECISION_DOUBLE ? CLI_PROBE_DWT_DOUBLE : CLI_PROBE_DWT_FLOAT);
    if ((rc = cli_backend_resolve(&be, ctx, precision == WT_PRECISION_DOUBLE)) != CLI_EXIT_OK)
        goto done;
    plane = malloc(w * h * (precision == WT_PRECISION_DOUBLE ? sizeof(double) : sizeof(float)));
    if (plane == NULL) {
        cli_error("out of memory for a %zux%zu plane", w, h);
        rc = CLI_EXIT_FAILURE;
        goto done;
    }
    for (ch = 0; ch < (size_t)img.channels; ++ch) {
        st = transform_channel(ctx, be.backend, (wt_precision)precision,
                               inverse ? WT_INVERSE : WT_FORWARD, img.pixels, w, h,
                               (size_t)img.channels, ch, levels, plane);
        /* A failed channel is left as it was: redo it (and the rest) on the
         * CPU; the channels done on the device hold the same transform. */
        if (cli_backend_retry(&be, ctx, st))
            st = transform_channel(ctx, be.backend, (wt_precision)precision,
                                   inverse ? WT_INVERSE : WT_FORWARD, img.pixels, w, h,
                                   (size_t)img.channels, ch, levels, plane);
        if (st != WT_OK) {
            rc = cli_backend_error(&be, ctx, st, "%s transform of channel %zu",
                                   inverse ? "inverse" : "forward", ch);
            goto done;
        }
    }
    {
        /* Finite input, and yet a coefficient beyond float's range (coarse
         * ones grow by up to 2 per level): OUT, float32, cannot hold it,
         * so nothing is written. */
        const size_t n = w * h * (size_t)img.channels;
        size_t i;
        for (i = 0; i < n && isfinite(img.pixels[i]); ++i)
            ;
        if (i < n) {
            cli_error("the %s transform of '%s' reaches beyond %.3g (input values up to %.3g): "
                      "OUT stores float32 and cannot hold it; scale the image down or take "
                      "fewer levels", inverse ? "inverse" : "forward", in, (double)FLT_MAX,
                      in_peak);
            rc = CLI_EXIT_FAILURE;
            goto done;
        }
    }
    if ((rc = cli_write_image(out, img.pixels, img.width, img.height, img.channels)) !=
        CLI_EXIT_OK)
        goto done;
    printf("%s: %zux%zu, %d channel%s, %d level%s, %s, %s, %s -> %s\n",
           inverse ? "inverse" : "forward", w, h, img.channels, img.channels == 1 ? "" : "s",
           levels, levels == 1 ? "" : "s", cli_backend_name(be.backend),
           cli_opt_choices(CLI_O_DWT_PRECISION)[precision], in, out);
    cli_backend_describe(&be, backend_text, sizeof backend_text);
    printf("backend: %s\n", backend_text);
    rc = CLI_EXIT_OK;
done:
    free(plane);
    wt_context_free(ctx);
    wtio_image_free(&img);
    return rc;
}
