/* wavetex warp: resample a texture through a perspective mapping with a
 * screen-space prefilter, by any method of the library (interp by
 * default), optionally against a ground truth (--compare), with per-pixel
 * statistics, bounded work and a dry run. */
#include "cli.h"
#include "option_table.h"

#include <ctype.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* warp's --help, its option lines from the table (cli/option_table.c). */
static const cli_opt warp_mapping_help[] = {
    CLI_O_WARP_HOMOGRAPHY, CLI_O_WARP_PERSPECTIVE, CLI_O_NOTE_TRANSFORMS, CLI_O_WARP_ROTATE,
    CLI_O_WARP_SCALE,      CLI_O_WARP_TRANSLATE,   CLI_O_WARP_AFFINE,     CLI_O_WARP_ORIGIN,
    CLI_O_END
};
static const cli_opt warp_options_help[] = {
    CLI_O_WARP_SIZE,         CLI_O_WARP_FILTER,       CLI_O_WARP_SIGMA,
    CLI_O_WARP_RADIUS,       CLI_O_WARP_METHOD,       CLI_O_WARP_MAX_ANISO,
    CLI_O_WARP_TOL,          CLI_O_WARP_ALPHA,        CLI_O_WARP_DETAIL_TOL,
    CLI_O_WARP_ANISO_LEVELS, CLI_O_WARP_SHEAR,        CLI_O_WARP_MODEL,
    CLI_O_WARP_ERROR_MAP,    CLI_O_WARP_REFINE_TOL,   CLI_O_WARP_PATCH_LEVELS,
    CLI_O_WARP_FILTER_THRESHOLD, CLI_O_WARP_MAX_DEPTH, CLI_O_WARP_KEEP,
    CLI_O_WARP_LEVELS,       CLI_O_WARP_WRAP,         CLI_O_WARP_BACKGROUND,
    CLI_O_WARP_BORDER,       CLI_O_WARP_HORIZON,      CLI_O_WARP_COMPARE,
    CLI_O_WARP_STATS,        CLI_O_COLORSPACE,        CLI_O_NO_PREMULTIPLY,
    CLI_O_TYPE,              CLI_O_BACKEND,           CLI_O_FALLBACK_CPU,
    CLI_O_NOTE_FALLBACK_WARP, CLI_O_THREADS,          CLI_O_TILE,
    CLI_O_WARP_MERGE_PRECISION, CLI_O_WARP_INTERP_DEVICE, CLI_O_WARP_VERBOSE,
    CLI_O_WARP_DRY_RUN,      CLI_O_WARP_FORCE,        CLI_O_MAX_PIXELS,
    CLI_O_HELP,              CLI_O_END
};

void cmd_warp_help(FILE *f)
{
    fprintf(f,
            "Usage: wavetex warp IN OUT (--homography H | --perspective POINTS |\n"
            "                            TRANSFORM... [--origin center|corner])\n"
            "                    [--verbose] [--dry-run] [--force]\n"
            "                    [--size WxH] [--filter NAME] [--sigma S] [--radius R]\n"
            "                    [--method interp|wavelet|direct|direct-d6|bilinear|\n"
            "                              trilinear|ewa] [--tol T] [--max-aniso A]\n"
            "                    [--model texel|d6] [--alpha A] [--detail-tol T]\n"
            "                    [--aniso-levels N] [--shear N]\n"
            "                    [--interp-device sample|merge]\n"
            "                    [--error-map FILE] [--keep F]\n"
            "                    [--levels N] [--wrap periodic|mirror|clamp|border]\n"
            "                    [--background C] [--border C] [--horizon-periods K]\n"
            "                    [--compare direct|direct-d6] [--stats]\n"
            "                    [--refine-tol T] [--patch-levels N]\n"
            "                    [--filter-threshold T] [--max-depth N]\n"
            "                    [--backend cpu|opencl] [--fallback-cpu] [--threads N]\n"
            "                    [--tile N] [--merge-precision double|float]\n"
            "                    [--colorspace auto|linear|srgb] [--no-premultiply]\n"
            "                    [--type uint8|uint16|half|float]\n"
            "\n"
            "Resamples the texture IN (1 to 4 channels) through a perspective mapping and\n"
            "writes OUT with the same channels (any format: 8-bit formats such as PNG get\n"
            "values clamped to [0, 1]). Each output pixel is the integral of the texture\n"
            "against the screen-space prefilter warped into texture space, divided by\n"
            "the integral of the prefilter; the part of the filter beyond the horizon\n"
            "takes the background colour.\n"
            "\n"
            "Conventions:\n"
            "  texel (i, j) covers [i, i+1) x [j, j+1) with its sample at the centre\n"
            "  (i + 1/2, j + 1/2); output pixel (x, y) is evaluated at its centre\n"
            "  (x + 1/2, y + 1/2); rows count from the top in IN and in OUT.\n"
            "  The homography H maps texture (u, v, 1) to output (X, Y, W), the output\n"
            "  point being (X/W, Y/W); the visible plane is where W > 0.\n"
            "\n"
            "Mapping (exactly one):\n");
    cli_options_help(f, warp_mapping_help);
    fprintf(f, "\n"
               "Options:\n");
    cli_options_help(f, warp_options_help);
    fprintf(f,
            "\n"
            "OpenCL runs the interp method (see --interp-device), the texture's\n"
            "decomposition where a method needs it (in double, where the device has\n"
            "fp64; else the CPU does) and the wavelet method's merge (in double where\n"
            "the device has fp64, else in float with compensated summation); the\n"
            "wavelet filters are built, and the direct methods run, on the host threads.\n"
            "\n"
            "A colour C is one number for all channels or one per channel, comma-separated.\n"
            "Input pixels must be finite. A progress bar, with the elapsed time and an\n"
            "estimate of the time left, is drawn on stderr when stderr is a terminal.\n"
            "\n"
            "The resolved warp (--verbose, --dry-run) is a line 'wavetex: warp: resolved\n"
            "warp:' and lines indented by two spaces: mapping (how it was given; the\n"
            "transforms and their origin), homography (as --homography takes it), input,\n"
            "filter, output (size, method, tol), footprint (the smallest and largest\n"
            "singular value of the inverse mapping's Jacobian, in texels per output\n"
            "pixel, at up to 64x64 pixel centres where W > 0, and how many of those\n"
            "centres lie beyond the horizon), backend, and estimate: the time of the\n"
            "warp (not of --compare) from a pilot warp of up to 8 crops of 16x16 output\n"
            "pixels, as the time of a 1x1 call plus the time per pixel beyond it\n"
            "(one-time work such as building the texture's pyramid is done before the\n"
            "timing and not counted).\n"
            "\n"
            "The work bound: before the warp, a pilot in a child process times, in its\n"
            "CPU time, crops at up to 8 places of the output, each grown from 4x4 to at\n"
            "most 64x64 pixels until its pixels cost 4 ms beyond a 1x1 warp (the call's\n"
            "own cost), for each method, --compare's too, on the C path with one thread;\n"
            "the warp's estimate is their mean time per pixel times its pixels over its\n"
            "threads (the time on an otherwise idle machine). Past " CLI_WORK_LIMIT_TEXT "\n"
            "the warp is refused (exit 2, the estimate named) unless --force is given;\n"
            "the pilot stops once the places it has timed pass that, or after 2 s of CPU\n"
            "time once those and the one running do, so a warp of hours, or one pixel\n"
            "of seconds, is refused in seconds. WAVETEX_WORK_LIMIT=S sets the limit to S\n"
            "seconds.\n"
            "\n"
            "Exit status: 0 ok; 1 I/O, bad image data, a failure of the resampler or of\n"
            "the OpenCL device (none with --backend opencl, WAVETEX_DEVICE matching\n"
            "nothing, a build or run failure) without --fallback-cpu;\n"
            "2 usage error (bad option or number, singular homography, degenerate\n"
            "perspective points, colour count not matching the channels, a warp\n"
            "estimated past " CLI_WORK_LIMIT_TEXT " without --force).\n"
            "\n"
            "Examples (docs/cli.md has more, with pictures):\n"
            "  wavetex warp photo.png plane.png --size 512x384 --perspective '0,0 192,240  512,0 320,240  512,512 512,384  0,512 0,384'\n"
            "  wavetex warp photo.png turned.png --rotate 30 --scale 0.4 --size 256x256\n"
            "  wavetex warp photo.png thumb.png --scale 0.0625 --size 32x32 --compare direct\n"
            "  wavetex warp sprite.png sprite-turned.png --rotate 20 --scale 0.375 --size 48x48\n"
            "  wavetex warp tex.exr small.exr --homography 0.25,0,0,0,0.25,0,0,0,1 --size 128x128\n");
}

void cli_warp_bar_begin(cli_warp_bar *bar, const char *label, size_t rows)
{
    bar->rows = rows > (size_t)WT_MAX_SIDE ? (int)WT_MAX_SIDE : (int)rows;
    bar->last = 0;
    cli_progress_begin(label, bar->rows);
}

void cli_warp_progress(void *user, double fraction)
{
    cli_warp_bar *bar = user;
    int step;
    if (!(fraction >= 0.0))
        fraction = 0.0;
    if (fraction > 1.0)
        fraction = 1.0;
    step = (int)(fraction * bar->rows + 0.5);
    if (step > bar->last) {
        bar->last = step;
        cli_progress_step(step);
    }
}

void cli_print_warp_stats(const char *indent, wt_method method, const wt_warp_stats *s)
{
    if (method == WT_METHOD_WAVELET) {
        printf("%spatches per pixel: mean %.2f, max %.0f\n", indent, s->patches_mean,
               s->patches_max);
        printf("%sfilter coefficients per pixel: mean %.2f, max %.0f\n", indent,
               s->filter_coefs_mean, s->filter_coefs_max);
        printf("%smerge pairs per pixel: mean %.2f, max %.0f\n", indent, s->merge_pairs_mean,
               s->merge_pairs_max);
        printf("%stime: filter build %.3f ms, merge %.3f ms, total %.3f ms\n", indent,
               1e3 * s->build_seconds, 1e3 * s->merge_seconds, 1e3 * s->total_seconds);
        if (s->backend == WT_BACKEND_OPENCL)
            printf("%stime on OpenCL: packing %.3f ms, transfers %.3f ms\n", indent,
                   1e3 * s->pack_seconds, 1e3 * s->transfer_seconds);
        printf("%sexecution: %d thread%s, merge on %s in %s\n", indent, s->threads,
               s->threads == 1 ? "" : "s", cli_backend_name(s->backend),
               s->merge_precision == WT_PRECISION_FLOAT ? "float (compensated)" : "double");
    } else if (method == WT_METHOD_INTERP) {
        printf("%ssampled level: mean %.2f, max %.0f; pyramid levels 0..%d, %.1f MiB\n", indent,
               s->level_mean, s->level_max, s->pyramid_levels,
               (double)s->pyramid_bytes / 1048576.0);
        printf("%sfilter samples per pixel: mean %.2f, max %.0f\n", indent, s->samples_mean,
               s->samples_max);
        printf("%ssheared: %zu pixels, %d shear%s\n", indent, s->sheared_pixels, s->shears,
               s->shears == 1 ? "" : "s");
        printf("%sfilter coefficients per pixel: mean %.2f, max %.0f\n", indent,
               s->filter_coefs_mean, s->filter_coefs_max);
        printf("%serror estimate: mean %.3g, max %.3g\n", indent, s->error_mean, s->error_max);
        printf("%stime: filter build %.3f ms, merge %.3f ms, total %.3f ms\n", indent,
               1e3 * s->build_seconds, 1e3 * s->merge_seconds, 1e3 * s->total_seconds);
        printf("%sexecution: %d thread%s, on %s\n", indent, s->threads,
               s->threads == 1 ? "" : "s", cli_backend_name(s->backend));
    } else {
        printf("%stexels per pixel: mean %.2f, max %.0f\n", indent, s->texels_mean,
               s->texels_max);
        printf("%stime: total %.3f ms\n", indent, 1e3 * s->total_seconds);
        printf("%sexecution: %d thread%s\n", indent, s->threads, s->threads == 1 ? "" : "s");
    }
}

/* A colour option (--background, --border): 1 value or one per channel. */
static int check_colour(const char *option, const cli_opt_value *c, int channels, float out[4])
{
    int i;
    for (i = 0; i < 4; ++i)
        out[i] = 0.0f;
    if (!c->given)
        return CLI_EXIT_OK;
    if (c->count != 1 && c->count != channels)
        return cli_usage_error("%s: %d values for a %d-channel image (give 1 or %d)", option,
                               c->count, channels, channels);
    for (i = 0; i < channels; ++i)
        out[i] = (float)c->list[c->count == 1 ? 0 : i];
    return CLI_EXIT_OK;
}

/* Usage error for a mapping the library refused, with its detail. */
static int mapping_error(const wt_context *ctx, wt_status st, const char *option)
{
    const char *detail = wt_context_errmsg(ctx);
    return cli_usage_error("%s: %s (%s)%s%s", option, wt_status_string(st), wt_status_name(st),
                           detail[0] ? ": " : "", detail);
}

/* One wt_warp call with the progress bar; *ms receives the wall time. */
static wt_status run_warp(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                          const wt_prefilter *filter, size_t w, size_t h,
                          wt_warp_params *params, const char *label, float *out,
                          wt_warp_stats *stats, double *ms)
{
    cli_warp_bar bar;
    double t0;
    wt_status st;
    params->progress = cli_warp_progress;
    params->progress_user = &bar;
    cli_warp_bar_begin(&bar, label, h);
    t0 = cli_now_ms();
    st = wt_warp(ctx, tex, map, filter, w, h, params, out, stats);
    *ms = cli_now_ms() - t0;
    cli_progress_end();
    params->progress = NULL;
    params->progress_user = NULL;
    return st;
}

static void print_colour(const char *name, const float *c, int channels)
{
    int i;
    printf("%s ", name);
    for (i = 0; i < channels; ++i)
        printf("%s%g", i ? "," : "", (double)c[i]);
}

int cmd_warp(int argc, char **argv)
{
    cli_opts o;
    double hom[9];
    const double *src, *dst; /* --perspective's points */
    int have_hom, have_persp, have_size, have_sigma, have_radius;
    int have_keep, have_tol, have_horizon, stats_opt;
    int method, compare, wrap, model;
    double sigma, radius, tol, keep, horizon;
    /* detailed settings; negative = not given, taken from --tol */
    double refine_tol, filter_threshold, alpha, detail_tol, max_aniso;
    const char *error_map;
    float *error_values = NULL;
    long patch_levels, max_depth, aniso_levels, shear;
    int tex_levels = 0;
    long levels_opt, threads, tile;
    int merge_precision, interp_device;
    size_t out_w = 0, out_h = 0, w, h, count, i;
    const char *filter_name;
    const cli_opt_value *background, *border;
    const char *in, *out;
    wtio_image img;
    wtio_limit limit;   /* IN's size, checked from its header (cli/image_size.c) */
    cli_pixel_opts pixel_opts;
    cli_pixel_state pixel_state;
    char history[1024];
    wt_context *ctx = NULL;
    wt_texture *tex = NULL;
    wt_texture_params tp;
    wt_compress_params cp;
    wt_compress_report report;
    wt_mapping map;
    wt_prefilter filter;
    wt_warp_params params;
    wt_warp_stats stats, ref_stats;
    float *result = NULL, *reference = NULL;
    double ms = 0.0, ref_ms = 0.0, psnr = 0.0, max_err = 0.0;
    cli_backend be;
    char backend_text[400];
    int rc;
    wt_status st;
    /* The common transforms, composed once the sizes are known. */
    const cli_transforms *xforms = &o.transforms;
    int origin_corner, have_origin, verbose, dry_run, force;
    cli_work work;
    int have_work = 0;
    wt_texture_info tinfo;   /* wavelet, direct-d6: filled before the warp */
    char mapping_text[512];

    wtio_image_init(&img);
    if ((rc = cli_options_parse(argc, argv, CLI_CMD_WARP, cmd_warp_help, &o)) != CLI_OPTS_PARSED)
        return rc;
    if ((rc = cli_input_limit(&o, &limit)) != CLI_EXIT_OK)
        return rc;
    have_hom = cli_opt_given(&o, CLI_O_WARP_HOMOGRAPHY);
    if (have_hom)
        memcpy(hom, o.v[CLI_O_WARP_HOMOGRAPHY].list, sizeof hom);
    have_persp = cli_opt_given(&o, CLI_O_WARP_PERSPECTIVE);
    src = o.v[CLI_O_WARP_PERSPECTIVE].list;
    dst = src + 8;
    have_size = cli_opt_given(&o, CLI_O_WARP_SIZE);
    if (have_size) {
        out_w = o.v[CLI_O_WARP_SIZE].w;
        out_h = o.v[CLI_O_WARP_SIZE].h;
    }
    filter_name = cli_opt_string(&o, CLI_O_WARP_FILTER, "gaussian");
    have_sigma = cli_opt_given(&o, CLI_O_WARP_SIGMA);
    sigma = cli_opt_double(&o, CLI_O_WARP_SIGMA, 0.0);
    have_radius = cli_opt_given(&o, CLI_O_WARP_RADIUS);
    radius = cli_opt_double(&o, CLI_O_WARP_RADIUS, 0.0);
    method = cli_opt_index(&o, CLI_O_WARP_METHOD, WT_METHOD_INTERP);
    have_tol = cli_opt_given(&o, CLI_O_WARP_TOL);
    tol = cli_opt_double(&o, CLI_O_WARP_TOL, 0.0);
    have_keep = cli_opt_given(&o, CLI_O_WARP_KEEP);
    keep = cli_opt_double(&o, CLI_O_WARP_KEEP, 1.0);
    levels_opt = cli_opt_long(&o, CLI_O_WARP_LEVELS, -1);
    wrap = cli_opt_index(&o, CLI_O_WARP_WRAP, WT_WRAP_PERIODIC); /* wt_wrap's order */
    background = &o.v[CLI_O_WARP_BACKGROUND];
    border = &o.v[CLI_O_WARP_BORDER];
    have_horizon = cli_opt_given(&o, CLI_O_WARP_HORIZON);
    horizon = cli_opt_double(&o, CLI_O_WARP_HORIZON, 0.0);
    max_aniso = cli_opt_double(&o, CLI_O_WARP_MAX_ANISO, -1.0);
    /* --compare direct|direct-d6: the method, or -1 for none */
    compare = cli_opt_index(&o, CLI_O_WARP_COMPARE, -1);
    if (compare >= 0)
        compare = compare == 0 ? WT_METHOD_DIRECT : WT_METHOD_DIRECT_D6;
    stats_opt = cli_opt_given(&o, CLI_O_WARP_STATS);
    refine_tol = cli_opt_double(&o, CLI_O_WARP_REFINE_TOL, -1.0);
    filter_threshold = cli_opt_double(&o, CLI_O_WARP_FILTER_THRESHOLD, -1.0);
    patch_levels = cli_opt_long(&o, CLI_O_WARP_PATCH_LEVELS, -1);
    max_depth = cli_opt_long(&o, CLI_O_WARP_MAX_DEPTH, -1);
    alpha = cli_opt_double(&o, CLI_O_WARP_ALPHA, -1.0);
    detail_tol = cli_opt_double(&o, CLI_O_WARP_DETAIL_TOL, -1.0);
    /* the choices are in wt_texel_model's, wt_precision's and
     * wt_interp_device's orders */
    model = cli_opt_index(&o, CLI_O_WARP_MODEL, WT_MODEL_TEXEL);
    merge_precision = cli_opt_index(&o, CLI_O_WARP_MERGE_PRECISION, WT_PRECISION_DOUBLE);
    interp_device = cli_opt_index(&o, CLI_O_WARP_INTERP_DEVICE, WT_INTERP_DEVICE_SAMPLE);
    error_map = cli_opt_string(&o, CLI_O_WARP_ERROR_MAP, NULL);
    threads = cli_opt_long(&o, CLI_O_THREADS, 0);
    tile = cli_opt_long(&o, CLI_O_TILE, 0);
    shear = cli_opt_long(&o, CLI_O_WARP_SHEAR, -1);
    aniso_levels = cli_opt_long(&o, CLI_O_WARP_ANISO_LEVELS, -1);
    have_origin = cli_opt_given(&o, CLI_O_WARP_ORIGIN);
    origin_corner = cli_opt_index(&o, CLI_O_WARP_ORIGIN, 0);
    verbose = cli_opt_given(&o, CLI_O_WARP_VERBOSE);
    dry_run = cli_opt_given(&o, CLI_O_WARP_DRY_RUN);
    force = cli_opt_given(&o, CLI_O_WARP_FORCE);
    cli_pixel_opts_from_options(&pixel_opts, &o);
    cli_backend_from_options(&be, &o);
    /* On a CPU device (PoCL) the interp warp measured no faster than the C
     * path on the same cores (docs/cli.md, "Defaults"), so unasked it runs
     * there. */
    be.host_over_cpu_device = 1;
    if ((rc = cli_take_in_out(argc, argv, &in, &out)) != CLI_EXIT_OK)
        return rc;
    if (xforms->count > 0 && (have_hom || have_persp))
        return cli_usage_error("%s cannot be combined with %s (the transforms compose with "
                               "each other, not with a homography)",
                               cli_transform_option(xforms->op[0].kind),
                               have_hom ? "--homography" : "--perspective");
    if (have_hom + have_persp + (xforms->count > 0) != 1)
        return cli_usage_error("give exactly one of --homography H, --perspective POINTS and "
                               "transforms (--rotate, --scale, --translate, --affine)");
    if (have_origin && xforms->count == 0)
        return cli_usage_error("--origin applies only to the transforms (--rotate, --scale, "
                               "--translate, --affine)");
    if (wt_prefilter_by_name(filter_name, &filter) != WT_OK)
        return cli_usage_error("--filter: unknown filter '%s'", filter_name);
    if (have_sigma && filter.kind != WT_FILTER_GAUSSIAN)
        return cli_usage_error("--sigma applies only to --filter gaussian (the filter is %s)",
                               filter_name);
    if (have_sigma)
        filter.sigma = sigma;
    if (have_radius)
        filter.radius = radius;
    if (border->given && wrap != WT_WRAP_BORDER)
        return cli_usage_error("--border applies only to --wrap border");
    {
        /* the error map would replace OUT, or OUT the error map */
        const char *const files[] = { out, error_map };
        static const char *const labels[] = { "OUT", "--error-map" };
        if ((rc = cli_check_distinct_files(files, labels, 2)) != CLI_EXIT_OK)
            return rc;
    }
    if (error_map && ((rc = cli_check_output_format(error_map)) != CLI_EXIT_OK ||
                      (rc = cli_check_out_path(in, error_map)) != CLI_EXIT_OK))
        return rc;
    if (error_map && method != WT_METHOD_INTERP) {
        cli_usage_error("--error-map: the error estimate comes from the interp method "
                        "(this run uses %s)", cli_method_names[method]);
        return CLI_EXIT_USAGE;
    }
    if ((rc = cli_check_output_format(out)) != CLI_EXIT_OK)
        return rc;
    if ((rc = cli_pixels_check_output(out, &pixel_opts)) != CLI_EXIT_OK)
        return rc;
    if ((rc = cli_check_out_path(in, out)) != CLI_EXIT_OK)
        return rc;

    if ((st = wt_context_create(&ctx)) != WT_OK)
        return cli_status_error(NULL, st, "creating a context");
    /* The transforms need the input's size: their mapping comes after the read. */
    st = xforms->count > 0 ? WT_OK
         : have_hom       ? wt_mapping_homography(ctx, hom, &map)
                          : wt_mapping_perspective(ctx, src, dst, &map);
    if (st != WT_OK) {
        rc = mapping_error(ctx, st, have_hom ? "--homography" : "--perspective");
        wt_context_free(ctx);
        return rc;
    }

    if ((rc = cli_read_image(in, &limit, &img)) != CLI_EXIT_OK)
        goto done;
    if ((rc = cli_check_channels(in, &img)) != CLI_EXIT_OK ||
        (rc = cli_check_output_channels(out, img.channels)) != CLI_EXIT_OK)
        goto done;
    w = (size_t)img.width;
    h = (size_t)img.height;
    if (!have_size) {
        out_w = w;
        out_h = h;
    }
    if (xforms->count > 0) {
        cli_transform_homography(xforms, origin_corner, w, h, out_w, out_h, hom);
        cli_transform_describe(xforms, mapping_text, sizeof mapping_text);
        if ((st = wt_mapping_homography(ctx, hom, &map)) != WT_OK) {
            rc = mapping_error(ctx, st, mapping_text);
            goto done;
        }
    }
    if ((rc = cli_check_texture_levels(w, h, wrap, levels_opt)) != CLI_EXIT_OK)
        goto done;
    wt_warp_params_defaults(&params);
    if (have_tol)
        wt_warp_params_set_tol(&params, tol);
    if (refine_tol >= 0)
        params.refine_tol = refine_tol;
    if (filter_threshold >= 0)
        params.filter_threshold = filter_threshold;
    if (patch_levels >= 0)
        params.patch_levels = (int)patch_levels;
    if (max_depth >= 0)
        params.max_depth = (int)max_depth;
    if (alpha >= 0)
        params.interp_alpha = alpha;
    if (aniso_levels >= 0)
        params.aniso_levels = (int)aniso_levels;
    if (shear >= 0)
        params.interp_shear = (int)shear;
    if (detail_tol >= 0)
        params.detail_tol = detail_tol;
    params.model = (wt_texel_model)model;
    if (have_horizon)
        params.horizon_periods = horizon;
    if (max_aniso >= 0)
        params.max_aniso = max_aniso;
    params.threads = (int)threads;
    params.tile_pixels = (size_t)tile;
    params.merge_precision = (wt_precision)merge_precision;
    params.interp_device = (wt_interp_device)interp_device;
    if ((rc = check_colour("--background", background, img.channels, params.background)) !=
            CLI_EXIT_OK ||
        (rc = check_colour("--border", border, img.channels, params.border)) != CLI_EXIT_OK)
        goto done;
    if ((rc = cli_check_finite(in, &img)) != CLI_EXIT_OK)
        goto done;
    if ((rc = cli_pixels_decode(in, &img, &pixel_opts, &pixel_state)) != CLI_EXIT_OK)
        goto done;

    /* The merge runs in float where the device has no fp64, so an OpenCL
     * device is used without it; only the decomposition then stays on the CPU. */
    /* The device programs this warp builds, first tried in a child. */
    be.probe = CLI_PROBE_OPEN | (method == WT_METHOD_INTERP ? CLI_PROBE_INTERP : 0u) |
               (method == WT_METHOD_WAVELET ? CLI_PROBE_MERGE : 0u) |
               (method == WT_METHOD_WAVELET || method == WT_METHOD_DIRECT_D6 ||
                        compare == WT_METHOD_DIRECT_D6 || have_keep
                    ? CLI_PROBE_DWT_DOUBLE
                    : 0u);
    be.probe_channels = img.channels;
    be.probe_merge_precision = (wt_precision)merge_precision;
    be.probe_interp_device = (wt_interp_device)interp_device;
    if ((rc = cli_backend_resolve(&be, ctx, 0)) != CLI_EXIT_OK)
        goto done;
    wt_texture_params_defaults(&tp);
    tp.wrap = (wt_wrap)wrap;
    tp.project = 1;
    tp.levels = levels_opt >= 0 ? (int)levels_opt : WT_LEVELS_MAX;
    /* Only the wavelet and direct-d6 methods and --keep use the texture's
     * decomposition; interp and direct never build it, so it is not asked
     * of the device for them. */
    tp.backend = method == WT_METHOD_WAVELET || method == WT_METHOD_DIRECT_D6 ||
                         compare == WT_METHOD_DIRECT_D6 || have_keep
                     ? cli_backend_double(&be)
                     : WT_BACKEND_CPU;
    st = wt_texture_create(ctx, img.pixels, w, h, img.channels, &tp, &tex);
    if (cli_backend_retry(&be, ctx, st)) {
        tp.backend = be.backend;
        st = wt_texture_create(ctx, img.pixels, w, h, img.channels, &tp, &tex);
    }
    if (st != WT_OK) {
        rc = cli_backend_error(&be, ctx, st, "decomposing '%s'", in);
        goto done;
    }
    if (have_keep) {
        wt_compress_params_defaults(&cp);
        cp.mode = WT_KEEP_FRACTION;
        cp.keep_fraction = keep;
        if ((st = wt_texture_compress(ctx, tex, &cp, &report)) != WT_OK) {
            rc = cli_status_error(ctx, st, "compressing");
            goto done;
        }
    }
    /* The level count for the report, without wt_texture_get_info, which
     * would build the decomposition that interp and direct never use. */
    tex_levels = levels_opt >= 0 ? (int)levels_opt
                                 : wt_texture_levels_max(w, h, (wt_wrap)wrap, NULL, NULL);
    if (method == WT_METHOD_WAVELET || method == WT_METHOD_DIRECT_D6 ||
        (method == WT_METHOD_INTERP && model == WT_MODEL_D6) || compare == WT_METHOD_DIRECT_D6) {
        /* The decomposition those methods use, built here by a 1x1 warp on
         * the C path (its failure said as the warp's, with the library's
         * detail), before the work bound's pilot, whose child would
         * otherwise build it and throw it away. The warp is the identity's,
         * whose one pixel is cheap: the mapping's own first pixel may be
         * one the work bound refuses (a footprint millions of texels long). */
        static const double identity[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
        wt_mapping cheap;
        wt_warp_params wp = params;
        float one[4];
        /* the method whose warp builds it: the main one if it needs it,
         * else --compare's direct-d6 */
        const int main_needs = method == WT_METHOD_WAVELET || method == WT_METHOD_DIRECT_D6 ||
                               (method == WT_METHOD_INTERP && model == WT_MODEL_D6);
        int m = main_needs ? method : compare;
        wp.method = (wt_method)m;
        wp.backend = WT_BACKEND_CPU;
        wp.error_map = NULL;
        if ((st = wt_mapping_homography(ctx, identity, &cheap)) != WT_OK ||
            (st = wt_warp(ctx, tex, &cheap, &filter, 1, 1, &wp, one, NULL)) != WT_OK) {
            rc = cli_status_error(ctx, st, "warping (%s method%s)", cli_method_names[m],
                                  m == method ? "" : ", for --compare");
            goto done;
        }
        if ((st = wt_texture_get_info(tex, &tinfo)) != WT_OK) {
            rc = cli_status_error(ctx, st, "decomposing '%s'", in);
            goto done;
        }
    }
    if (!force) {
        /* The work bound (cli/work_bound.c): refused past the limit. */
        int methods[2], nmethods = 0;
        wt_warp_params wp = params;
        methods[nmethods++] = method;
        if (compare >= 0)
            methods[nmethods++] = compare;
        double limit_ms;
        if (cli_work_limit(&limit_ms) != 0) {
            rc = CLI_EXIT_USAGE;
            goto done;
        }
        have_work = cli_work_bound(ctx, tex, &map, &filter, out_w, out_h, &wp, methods,
                                   nmethods, cli_thread_count((int)threads), limit_ms, &work);
    }
    if (verbose || dry_run) {
        /* The summary; --dry-run stops after it, with nothing written. */
        cli_warp_plan plan;
        wt_warp_params pp = params;
        pp.method = (wt_method)method;
        pp.backend = be.backend;
        plan.in = in;
        plan.in_w = w;
        plan.in_h = h;
        plan.out_w = out_w;
        plan.out_h = out_h;
        plan.channels = img.channels;
        plan.levels = tex_levels;
        plan.wrap = cli_opt_choices(CLI_O_WARP_WRAP)[wrap];
        plan.mapping = xforms->count > 0 ? mapping_text
                       : have_hom       ? "--homography"
                                        : "--perspective";
        plan.origin = xforms->count == 0 ? NULL : origin_corner ? "corner" : "center";
        plan.map = &map;
        plan.filter = &filter;
        plan.params = &pp;
        cli_backend_describe(&be, backend_text, sizeof backend_text);
        plan.backend = backend_text;
        plan.work = have_work ? &work : NULL;
        cli_print_warp_plan(dry_run ? stdout : stderr, ctx, tex, &plan);
        if (dry_run) {
            rc = CLI_EXIT_OK;
            goto done;
        }
    }
    if (have_work && cli_work_over(&work)) {
        char why[512];
        cli_work_describe(&work, why, sizeof why);
        rc = cli_usage_error("this warp would take %s; give --force to run it anyway, or "
                             "ask for less work (a smaller --size or --radius, a larger "
                             "--tol, another --method)", why);
        goto done;
    }
    if (method == WT_METHOD_WAVELET) {
        /* Its decomposition (built above, where the warp would build it) can
         * hold several times the texels when a side does not halve evenly
         * (docs/math.md, section 6): said where that is over 4 times and
         * over 16 MB. */
        const wt_texture_info ti = tinfo;
        if ((double)ti.coefficients > 4.0 * (double)ti.period_w * (double)ti.period_h &&
            ti.bytes > (size_t)16000000)
            cli_error("note: the %zux%zu texture's decomposition holds %.1f times its "
                      "period's texels (%zu coefficients per channel, %.0f MB): a side that "
                      "does not halve evenly keeps its length at each level; --levels N "
                      "holds fewer", w, h,
                      (double)ti.coefficients / ((double)ti.period_w * (double)ti.period_h),
                      ti.coefficients, (double)ti.bytes / 1e6);
    }
    count = out_w * out_h * (size_t)img.channels;
    result = malloc(count * sizeof *result);
    if (compare >= 0)
        reference = malloc(count * sizeof *reference);
    if (error_map)
        error_values = malloc(out_w * out_h * sizeof *error_values);
    if (result == NULL || (compare >= 0 && reference == NULL) ||
        (error_map && error_values == NULL)) {
        cli_error("out of memory for a %zux%zu output", out_w, out_h);
        rc = CLI_EXIT_FAILURE;
        goto done;
    }
    params.method = (wt_method)method;
    params.backend = be.backend;
    params.error_map = error_values;
    st = run_warp(ctx, tex, &map, &filter, out_w, out_h, &params, "warp", result, &stats, &ms);
    if (cli_backend_retry(&be, ctx, st)) {
        params.backend = be.backend;
        st = run_warp(ctx, tex, &map, &filter, out_w, out_h, &params, "warp", result, &stats,
                      &ms);
    }
    if (st != WT_OK) {
        rc = cli_backend_error(&be, ctx, st, "warping (%s method)", cli_method_names[method]);
        goto done;
    }
    if (compare >= 0) {
        params.method = (wt_method)compare;
        params.error_map = NULL;
        st = run_warp(ctx, tex, &map, &filter, out_w, out_h, &params, cli_method_names[compare],
                      reference, &ref_stats, &ref_ms);
        if (st != WT_OK) {
            rc = cli_backend_error(&be, ctx, st, "warping (%s method, for --compare)",
                                   cli_method_names[compare]);
            goto done;
        }
        if ((st = wt_psnr(reference, result, count, 1.0, &psnr)) != WT_OK) {
            rc = cli_status_error(ctx, st, "computing the PSNR");
            goto done;
        }
        for (i = 0; i < count; ++i) {
            const double d = fabs((double)result[i] - (double)reference[i]);
            if (d > max_err)
                max_err = d;
        }
    }
    snprintf(history, sizeof history,
             "wavetex warp: method %s, filter %s, homography "
             "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g",
             cli_method_names[method], wt_prefilter_name(filter.kind), map.h[0], map.h[1],
             map.h[2], map.h[3], map.h[4], map.h[5], map.h[6], map.h[7], map.h[8]);
    if ((rc = cli_pixels_write(out, result, (int)out_w, (int)out_h, img.channels, &img,
                               &pixel_opts, &pixel_state, history)) != CLI_EXIT_OK)
        goto done;
    if (error_map &&
        (rc = cli_write_image(error_map, error_values, (int)out_w, (int)out_h, 1)) != CLI_EXIT_OK)
        goto done;

    printf("input: %s, %zux%zu, %d channel%s; levels %d, wrap %s", in, w, h, img.channels,
           img.channels == 1 ? "" : "s", tex_levels, cli_opt_choices(CLI_O_WARP_WRAP)[wrap]);
    if (wrap == WT_WRAP_BORDER) {
        printf(", ");
        print_colour("border", params.border, img.channels);
    }
    if (have_keep)
        printf("; kept %zu of %zu positions", report.kept, report.coefficients);
    printf("\n");
    /* Only where the file's values were converted (a PFM, linear and
     * without alpha, is filtered as stored). */
    if (pixel_state.decoded || pixel_state.alpha_channel >= 0 || img.orientation != 1) {
        char pixels_text[256];
        cli_pixels_describe(out, &pixel_opts, &pixel_state, pixels_text, sizeof pixels_text);
        printf("pixels: %s", pixels_text);
        if (img.orientation != 1)
            printf("; Exif orientation %d applied", img.orientation);
        printf("\n");
    }
    printf("homography: %.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", map.h[0], map.h[1],
           map.h[2], map.h[3], map.h[4], map.h[5], map.h[6], map.h[7], map.h[8]);
    printf("filter: %s", wt_prefilter_name(filter.kind));
    if (filter.kind == WT_FILTER_GAUSSIAN)
        printf(", sigma %g", filter.sigma);
    printf(", radius %g\n", filter.radius);
    printf("output: %zux%zu, method %s", out_w, out_h, cli_method_names[method]);
    if (method == WT_METHOD_WAVELET || method == WT_METHOD_INTERP)
        printf(", tol %g", params.tol);
    if (method == WT_METHOD_INTERP)
        printf(", model %s", params.model == WT_MODEL_D6 ? "d6" : "texel");
    if (method == WT_METHOD_EWA)
        printf(", max aniso %g", params.max_aniso);
    printf(", ");
    print_colour("background", params.background, img.channels);
    printf(", horizon periods %g\n", params.horizon_periods);
    cli_backend_describe(&be, backend_text, sizeof backend_text);
    printf("backend: %s; threads %d", backend_text, stats.threads);
    /* Only where a decomposition was asked of a device without fp64 (interp
     * and direct build none). */
    if (be.backend == WT_BACKEND_OPENCL && cli_backend_double(&be) == WT_BACKEND_CPU &&
        (method == WT_METHOD_WAVELET || method == WT_METHOD_DIRECT_D6 ||
         compare == WT_METHOD_DIRECT_D6 || have_keep))
        printf("; decomposition on %s (the device has no fp64)", cli_backend_name(tp.backend));
    printf("\n");
    printf("time %s: %.3f ms\n", cli_method_names[method], ms);
    if (compare >= 0) {
        printf("time %s: %.3f ms\n", cli_method_names[compare], ref_ms);
        if (isinf(psnr))
            printf("PSNR: inf dB (%s against %s, peak 1)\n", cli_method_names[method],
                   cli_method_names[compare]);
        else
            printf("PSNR: %.2f dB (%s against %s, peak 1)\n", psnr, cli_method_names[method],
                   cli_method_names[compare]);
        printf("max abs error: %.6g\n", max_err);
    }
    if (stats_opt) {
        printf("stats %s: %zu pixels\n", cli_method_names[method], stats.pixels);
        cli_print_warp_stats("  ", (wt_method)method, &stats);
        if (method == WT_METHOD_WAVELET)
            printf("  decomposition levels: %d, %zu coefficients per channel (%.2f times "
                   "the period's texels)\n", tinfo.levels, tinfo.coefficients,
                   (double)tinfo.coefficients / ((double)tinfo.period_w * (double)tinfo.period_h));
        if (compare >= 0) {
            printf("stats %s: %zu pixels\n", cli_method_names[compare], ref_stats.pixels);
            cli_print_warp_stats("  ", (wt_method)compare, &ref_stats);
        }
    }
    printf("wrote: %s\n", out);
    if (error_map)
        printf("wrote: %s (error estimate)\n", error_map);
    rc = CLI_EXIT_OK;
done:
    free(result);
    free(reference);
    free(error_values);
    wt_texture_free(tex);
    wt_context_free(ctx);
    wtio_image_free(&img);
    return rc;
}
