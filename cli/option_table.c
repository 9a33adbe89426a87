/* The table of every option of every wavetex command (cli/option_table.h).
 *
 * One row per option: its long name, the argument's name in --help (none
 * for a flag), how the argument is parsed (a kind and its bounds, or a
 * custom function for the irregular ones), its --help text and the commands
 * that take it. cli/option_parse.c parses argv and prints --help from it, so
 * an option is parsed in one place and documented in one place; docs/cli.md's
 * option reference is generated from --help (scripts/cli_options_doc.sh).
 *
 * The rows are in the order of enum cli_opt (designated initializers), which
 * is each command's getopt_long order. A help text is the lines --help
 * prints after the name column, without the indentation; "%g" stands for a
 * library default, read when the help is printed (help_values), so that the
 * help follows the library.
 *
 * To add an option: a row id in enum cli_opt (at its place in getopt_long's
 * order), a row here, the id in the command's --help list(s) (next to its
 * prose, in cli/cmd_*.c), and the command reads it with cli_opt_long() and
 * friends after cli_options_parse(); then rerun scripts/cli_options_doc.sh
 * for docs/cli.md. Checks that involve several options stay in the command. */
#include "option_table.h"

#include <float.h>
#include <math.h>
#include <string.h>


const char *const cli_method_names[] = { "wavelet",  "direct",    "direct-d6", "interp",
                                         "bilinear", "trilinear", "ewa",       NULL };

static const char *const backend_names[] = { "cpu", "opencl", NULL }; /* wt_backend's order */
static const char *const precision_names[] = { "float", "double", NULL }; /* wt_precision's */
static const char *const warp_wrap_names[] = { "periodic", "mirror", "clamp", "border", NULL };
static const char *const compress_wrap_names[] = { "periodic", "mirror", NULL };
static const char *const compare_names[] = { "direct", "direct-d6", NULL };
static const char *const model_names[] = { "texel", "d6", NULL }; /* wt_texel_model's */
/* wt_interp_device's order */
static const char *const interp_device_names[] = { "sample", "merge", NULL };
static const char *const origin_names[] = { "center", "corner", NULL };
static const char *const hom_names[] = { "h00", "h01", "h02", "h10", "h11",
                                         "h12", "h20", "h21", "h22" };
/* cli_colorspace's order */
static const char *const colorspace_names[] = { "auto", "linear", "srgb", NULL };
/* In wtio_type's order from WTIO_TYPE_UINT8. */
static const char *const type_names[] = { "uint8", "uint16", "half", "float", NULL };
static const char *const bench_scene_names[] = { "minify", "horizon", NULL };
static const char *const trade_scene_names[] = { "plane", "steep", "rotation", "horizon", NULL };
/* --methods: the library's methods and the peers, in bench trade's table's order */
static const char *const trade_method_names[] = { "interp", "wavelet", "ewa", "trilinear",
                                                  "bilinear", "imagemagick", "openimageio",
                                                  NULL };

/* Largest --sigma and --radius, in output pixels. */
#define MAX_FILTER_SIZE 1024.0

/* ---- The irregular options' parsers. */

static int parse_warp_homography(const char *option, const char *arg, cli_opt_value *v,
                                 cli_opts *all)
{
    (void)all;
    if (cli_parse_double_list(option, arg, -HUGE_VAL, HUGE_VAL, hom_names, v->list, 9,
                              &v->count) != 0)
        return -1;
    if (v->count != 9) {
        cli_usage_error("--homography: expected 9 comma-separated numbers "
                        "(row-major h00,h01,h02,h10,h11,h12,h20,h21,h22), got %d",
                        v->count);
        return -1;
    }
    return 0;
}

static int parse_trade_homography(const char *option, const char *arg, cli_opt_value *v,
                                  cli_opts *all)
{
    (void)all;
    if (cli_parse_double_list(option, arg, -1e300, 1e300, NULL, v->list, 9, &v->count) != 0)
        return -1;
    if (v->count != 9) {
        cli_usage_error("--homography: expected 9 numbers, got %d", v->count);
        return -1;
    }
    return 0;
}

/* src[8] in list[0..7], dst[8] in list[8..15]. */
static int parse_perspective(const char *option, const char *arg, cli_opt_value *v,
                             cli_opts *all)
{
    (void)option;
    (void)all;
    return cli_parse_perspective(arg, v->list, v->list + 8);
}

/* The names of every built-in filter, for messages: "gaussian, box, ...". */
static void filter_list(char *buf, size_t cap)
{
    size_t used = 0;
    int k;
    buf[0] = '\0';
    for (k = WT_FILTER_GAUSSIAN; k < WT_FILTER_USER; ++k) {
        const int n = snprintf(buf + used, cap - used, "%s%s", k ? ", " : "",
                               wt_prefilter_name((wt_filter_kind)k));
        if (n < 0 || (size_t)n >= cap - used)
            break;
        used += (size_t)n;
    }
}

static int parse_warp_filter(const char *option, const char *arg, cli_opt_value *v,
                             cli_opts *all)
{
    wt_prefilter filter;
    char names[160];
    (void)option;
    (void)v;
    (void)all;
    if (wt_prefilter_by_name(arg, &filter) == WT_OK)
        return 0;
    filter_list(names, sizeof names);
    cli_usage_error("--filter: unknown filter '%s' (expected one of: %s)", arg, names);
    return -1;
}

static int parse_trade_filter(const char *option, const char *arg, cli_opt_value *v,
                              cli_opts *all)
{
    wt_prefilter filter;
    (void)option;
    (void)v;
    (void)all;
    if (wt_prefilter_by_name(arg, &filter) == WT_OK)
        return 0;
    cli_usage_error("--filter: unknown prefilter '%s'", arg);
    return -1;
}

/* --rotate, --scale, --translate, --affine: appended to all->transforms, in
 * the order given; the kind is the one cli/transform.c names `option`. */
static int parse_transform(const char *option, const char *arg, cli_opt_value *v,
                           cli_opts *all)
{
    int k = CLI_TRANSFORM_ROTATE;
    (void)v;
    while (k < CLI_TRANSFORM_AFFINE && strcmp(cli_transform_option((cli_transform_kind)k),
                                              option) != 0)
        ++k;
    return cli_transform_add(&all->transforms, (cli_transform_kind)k, arg);
}

static int parse_demo_out(const char *option, const char *arg, cli_opt_value *v,
                          cli_opts *all)
{
    (void)option;
    (void)v;
    (void)all;
    if (arg[0] != '\0')
        return 0;
    cli_usage_error("--out: empty directory name");
    return -1;
}

/* --methods' comma-separated names into v->l, a bit per trade_method_names
 * entry. */
static int parse_trade_methods(const char *option, const char *arg, cli_opt_value *v,
                               cli_opts *all)
{
    const char *p = arg;
    (void)option;
    (void)all;
    v->l = 0;
    for (;;) {
        const char *end = strchr(p, ',');
        const size_t len = end ? (size_t)(end - p) : strlen(p);
        int k;
        for (k = 0; trade_method_names[k]; k++)
            if (strlen(trade_method_names[k]) == len && strncmp(trade_method_names[k], p, len) == 0)
                break;
        if (!trade_method_names[k]) {
            cli_usage_error("--methods: unknown method '%.*s' (interp, wavelet, ewa, "
                            "trilinear, bilinear, imagemagick, openimageio)",
                            (int)(len > 64 ? 64 : len), p);
            return -1;
        }
        v->l |= 1L << k;
        if (!end)
            return 0;
        p = end + 1;
    }
}

/* ---- The library defaults that --help quotes. */

static void gaussian_sigma(double v[CLI_HELP_VALUES_MAX])
{
    wt_prefilter g;
    wt_prefilter_defaults(&g, WT_FILTER_GAUSSIAN);
    v[0] = g.sigma;
}

/* In the order the help names them. */
static void filter_radii(double v[CLI_HELP_VALUES_MAX])
{
    static const wt_filter_kind kinds[] = { WT_FILTER_GAUSSIAN, WT_FILTER_BOX,
                                            WT_FILTER_TENT,     WT_FILTER_RAISED_COSINE,
                                            WT_FILTER_MITCHELL, WT_FILTER_LANCZOS3,
                                            WT_FILTER_DISC };
    size_t k;
    for (k = 0; k < sizeof kinds / sizeof kinds[0]; ++k) {
        wt_prefilter g;
        wt_prefilter_defaults(&g, kinds[k]);
        v[k] = g.radius;
    }
}

static void default_tol(double v[CLI_HELP_VALUES_MAX])
{
    wt_warp_params d;
    wt_warp_params_defaults(&d);
    v[0] = d.tol;
}

static void default_max_aniso(double v[CLI_HELP_VALUES_MAX])
{
    wt_warp_params d;
    wt_warp_params_defaults(&d);
    v[0] = d.max_aniso;
}

static void default_horizon_periods(double v[CLI_HELP_VALUES_MAX])
{
    wt_warp_params d;
    wt_warp_params_defaults(&d);
    v[0] = d.horizon_periods;
}

/* ---- The table. */

#define W CLI_CMD_WARP
#define BW CLI_CMD_BENCH_WARP

const cli_opt_row cli_option_rows[CLI_O_COUNT] = {
    /* ---- warp: the mapping */
    [CLI_O_WARP_HOMOGRAPHY] = {
        .name = "homography", .metavar = "H", .kind = CLI_KIND_CUSTOM,
        .parse = parse_warp_homography, .commands = W,
        .help = "nine comma-separated numbers, row-major:\n"
                "h00,h01,h02,h10,h11,h12,h20,h21,h22 (identity:\n"
                "1,0,0,0,1,0,0,0,1; minify by 4: 0.25,0,0,0,0.25,0,0,0,1)" },
    [CLI_O_WARP_PERSPECTIVE] = {
        .name = "perspective", .metavar = "P", .kind = CLI_KIND_CUSTOM,
        .parse = parse_perspective, .commands = W,
        .help = "four pairs 'u,v x,y', a texture point then the output\n"
                "point it goes to, as ImageMagick's -distort\n"
                "Perspective (source, then destination), e.g.\n"
                "'0,0 16,8  64,0 48,8  64,64 64,64  0,64 0,64'; or\n"
                "ImageMagick's form, 16 comma-separated numbers\n"
                "u1,v1,x1,y1,...,u4,v4,x4,y4, e.g.\n"
                "0,0,16,8,64,0,48,8,64,64,64,64,0,64,0,64" },
    [CLI_O_NOTE_TRANSFORMS] = {
        .label = "TRANSFORM...", .kind = CLI_KIND_NOTE, .commands = W,
        .help = "one or more of the next four, each as often as wanted;\n"
                "they compose in the order given, the first given\n"
                "acting on the texture first (M = A_n ... A_1):" },
    [CLI_O_WARP_ROTATE] = {
        .name = "rotate", .metavar = "DEG", .kind = CLI_KIND_CUSTOM,
        .parse = parse_transform, .commands = W,
        .help = "rotate by DEG degrees, clockwise on screen (rows count\n"
                "down; as ImageMagick's -rotate): [cos -sin; sin cos]" },
    [CLI_O_WARP_SCALE] = {
        .name = "scale", .metavar = "S|SXxSY", .kind = CLI_KIND_CUSTOM,
        .parse = parse_transform, .commands = W,
        .help = "scale by S, or by SX along x and SY along y; S > 1\n"
                "magnifies; each in (0, 1e6]" },
    [CLI_O_WARP_TRANSLATE] = {
        .name = "translate", .metavar = "X,Y", .kind = CLI_KIND_CUSTOM,
        .parse = parse_transform, .commands = W,
        .help = "move by (X, Y) output pixels" },
    [CLI_O_WARP_AFFINE] = {
        .name = "affine", .metavar = "a,b,c,d,e,f", .kind = CLI_KIND_CUSTOM,
        .parse = parse_transform, .commands = W,
        .help = "X = a u + b v + c, Y = d u + e v + f (the first two\n"
                "rows of a homography)" },
    [CLI_O_WARP_ORIGIN] = {
        .name = "origin", .metavar = "O", .kind = CLI_KIND_CHOICE, .choices = origin_names,
        .commands = W,
        .help = "where the transforms act: center (default), about the\n"
                "images' centres, H = T(ow/2, oh/2) M T(-w/2, -h/2)\n"
                "(IN w x h, OUT ow x oh, T a translation); corner,\n"
                "about their top-left corners, H = M" },

    /* ---- warp: the other options */
    [CLI_O_WARP_SIZE] = {
        .name = "size", .metavar = "WxH", .kind = CLI_KIND_SIZE, .commands = W,
        .help = "output size (default: the size of IN)" },
    [CLI_O_WARP_FILTER] = {
        .name = "filter", .metavar = "NAME", .kind = CLI_KIND_CUSTOM,
        .parse = parse_warp_filter, .commands = W,
        .help = "prefilter: gaussian (default), box, tent, raised-cosine,\n"
                "mitchell, lanczos3, disc" },
    [CLI_O_WARP_SIGMA] = {
        .name = "sigma", .metavar = "S", .kind = CLI_KIND_POSITIVE, .max = MAX_FILTER_SIZE,
        .max_inclusive = 1, .commands = W, .help_values = gaussian_sigma,
        .help = "gaussian standard deviation, output pixels (default %g)" },
    [CLI_O_WARP_RADIUS] = {
        .name = "radius", .metavar = "R", .kind = CLI_KIND_POSITIVE, .max = MAX_FILTER_SIZE,
        .max_inclusive = 1, .commands = W, .help_values = filter_radii,
        .help = "support radius in output pixels (defaults: gaussian %g,\n"
                "box %g, tent %g, raised-cosine %g, mitchell %g,\n"
                "lanczos3 %g, disc %g)" },
    [CLI_O_WARP_METHOD] = {
        .name = "method", .metavar = "M", .kind = CLI_KIND_CHOICE, .choices = cli_method_names,
        .commands = W,
        .help = "interp (default): the warped filter sampled on the\n"
                "lattice of a texture pyramid level chosen per pixel,\n"
                "with details of the interpolating transform where one\n"
                "level is not enough; wavelet: the paper's method;\n"
                "direct: ground truth, the sum over texel centres of the\n"
                "texel times the warped filter; direct-d6: ground truth,\n"
                "the integral of the warped filter against the D6\n"
                "reconstruction; baselines (texel model): bilinear,\n"
                "the bilinear interpolant at the centre's preimage (no\n"
                "prefilter); trilinear, a box-filtered MIP pyramid at\n"
                "the footprint's larger axis, as GPUs do; ewa, the\n"
                "elliptical weighted average on the MIP pyramid with\n"
                "the prefilter's profile (after pbrt-v4)" },
    [CLI_O_WARP_MAX_ANISO] = {
        .name = "max-aniso", .metavar = "A", .kind = CLI_KIND_DOUBLE, .min = 1, .max = 1024,
        .commands = W, .help_values = default_max_aniso,
        .help = "ewa: the ellipse's major axis is at most A times its\n"
                "minor (the minor is lengthened), 1..1024 (default %g)" },
    [CLI_O_WARP_TOL] = {
        .name = "tol", .metavar = "T", .kind = CLI_KIND_POSITIVE, .max = 1.0, .commands = W,
        .help_values = default_tol,
        .help = "quality, 0 < T < 1 (default %g); sets --alpha and\n"
                "--detail-tol (interp) and the next three (wavelet),\n"
                "each of which overrides it:" },
    [CLI_O_WARP_ALPHA] = {
        .name = "alpha", .metavar = "A", .kind = CLI_KIND_POSITIVE, .max = 64.0, .commands = W,
        .help = "interp level rule: the lattice step is at most A times\n"
                "the prefilter's scale along each footprint axis,\n"
                "0 < A < 64 (default: min(2.2, (tol / 1e-3)^(1/6));\n"
                "at most 1.5 for lanczos3 and mitchell)" },
    [CLI_O_WARP_DETAIL_TOL] = {
        .name = "detail-tol", .metavar = "T", .kind = CLI_KIND_DOUBLE, .min = 0, .max = 1,
        .commands = W,
        .help = "interp: keep a detail where its weight exceeds T times\n"
                "the pixel's weight, 0 <= T <= 1 (default: tol / 10;\n"
                "at most 1e-3 for lanczos3 and mitchell)" },
    [CLI_O_WARP_ANISO_LEVELS] = {
        .name = "aniso-levels", .metavar = "N", .kind = CLI_KIND_LONG, .min = 0, .max = 16,
        .commands = W,
        .help = "interp: the lattice steps along u and v may differ by\n"
                "up to 2^N, so that a footprint stretched along an\n"
                "axis samples at its own scale along each, 0..16\n"
                "(default 6; 0: one step, the short axis's)" },
    [CLI_O_WARP_SHEAR] = {
        .name = "shear", .metavar = "N", .kind = CLI_KIND_LONG, .min = 0, .max = 16,
        .commands = W,
        .help = "interp: a footprint along a diagonal of the texture\n"
                "may sample in the texture sheared by an integer up\n"
                "to N texels per row or column (the same texels,\n"
                "re-indexed; texel model, periodic and mirror wraps),\n"
                "0..16 (default 16; 0: never)" },
    [CLI_O_WARP_MODEL] = {
        .name = "model", .metavar = "M", .kind = CLI_KIND_CHOICE, .choices = model_names,
        .commands = W,
        .help = "interp's texture model: texel (default; the texel-centre\n"
                "sum, as direct) or d6 (the D6 reconstruction, as\n"
                "direct-d6; periodic and mirror wraps)" },
    [CLI_O_WARP_ERROR_MAP] = {
        .name = "error-map", .metavar = "FILE", .kind = CLI_KIND_STRING, .commands = W,
        .help = "interp: also write the per-pixel error estimate (what\n"
                "the tolerance dropped, in the texture's units) as a\n"
                "1-channel image" },
    [CLI_O_WARP_REFINE_TOL] = {
        .name = "refine-tol", .metavar = "T", .kind = CLI_KIND_POSITIVE, .max = 1.0,
        .commands = W,
        .help = "refine a quadtree cell while its largest error times\n"
                "its area exceeds T times the filter's integral\n"
                "(default: tol)" },
    [CLI_O_WARP_PATCH_LEVELS] = {
        .name = "patch-levels", .metavar = "N", .kind = CLI_KIND_LONG, .min = 1, .max = 6,
        .commands = W,
        .help = "truncation of the interpolant's representation,\n"
                "1..6 (default: 2 above tol 3e-3, 3 down to 3e-4, else 4)" },
    [CLI_O_WARP_FILTER_THRESHOLD] = {
        .name = "filter-threshold", .metavar = "T", .kind = CLI_KIND_DOUBLE, .min = 0,
        .max = 1, .commands = W,
        .help = "drop filter coefficients below T times the largest\n"
                "(default: tol / 10)" },
    [CLI_O_WARP_MAX_DEPTH] = {
        .name = "max-depth", .metavar = "N", .kind = CLI_KIND_LONG, .min = 0, .max = 16,
        .commands = W,
        .help = "wavelet: bound on the quadtree depth, 1..16; interp:\n"
                "levels of details below the sampled one, 0..16\n"
                "(0: the samples alone) (default 8)" },
    [CLI_O_WARP_KEEP] = {
        .name = "keep", .metavar = "F", .kind = CLI_KIND_DOUBLE, .min = 0, .max = 1,
        .commands = W,
        .help = "first keep only round(F * positions) largest coefficient\n"
                "positions of the texture, F in [0, 1] (default: all);\n"
                "the wavelet and interp methods see the result, the\n"
                "direct methods read the texels and the uncompressed\n"
                "D6 model" },
    [CLI_O_WARP_LEVELS] = {
        .name = "levels", .metavar = "N", .kind = CLI_KIND_LONG, .min = 0,
        .max = WT_MAX_LEVELS, .commands = W,
        .help = "decomposition levels (default: as many as the period\n"
                "allows; a level halves each side, rounding up, while\n"
                "it is >= 6)" },
    [CLI_O_WARP_WRAP] = {
        .name = "wrap", .metavar = "W", .kind = CLI_KIND_CHOICE, .choices = warp_wrap_names,
        .commands = W,
        .help = "beyond the texture: periodic (default), mirror, clamp\n"
                "(the edge texels repeat) or border (the --border\n"
                "colour)" },
    [CLI_O_WARP_BACKGROUND] = {
        .name = "background", .metavar = "C", .kind = CLI_KIND_LIST, .min = -FLT_MAX,
        .max = FLT_MAX, .capacity = 4, .commands = W,
        .help = "colour beyond the horizon (default 0)" },
    [CLI_O_WARP_BORDER] = {
        .name = "border", .metavar = "C", .kind = CLI_KIND_LIST, .min = -FLT_MAX,
        .max = FLT_MAX, .capacity = 4, .commands = W,
        .help = "colour outside the texture for --wrap border (default 0)" },
    [CLI_O_WARP_HORIZON] = {
        .name = "horizon-periods", .metavar = "K", .kind = CLI_KIND_POSITIVE, .max = HUGE_VAL,
        .max_inclusive = 1, .commands = W, .help_values = default_horizon_periods,
        .help = "an output pixel that covers more than K texture periods\n"
                "gets the texture's average there (K > 0, default %g)" },
    [CLI_O_WARP_COMPARE] = {
        .name = "compare", .metavar = "M", .kind = CLI_KIND_CHOICE, .choices = compare_names,
        .commands = W,
        .help = "also run the ground truth M (direct or direct-d6) on the\n"
                "same scene; print the PSNR of OUT against it (peak 1.0),\n"
                "the largest absolute difference and both times" },
    [CLI_O_WARP_STATS] = {
        .name = "stats", .kind = CLI_KIND_FLAG, .commands = W,
        .help = "per output pixel, mean and max: sampled level, filter\n"
                "samples, coefficients and the error estimate (interp),\n"
                "quadtree patches, filter coefficients and merge pairs\n"
                "(wavelet), texels summed (direct); the time in filter\n"
                "build and in merge (on\n"
                "OpenCL also packing and transfers); the threads used\n"
                "and where the merge ran, in what precision" },
    [CLI_O_NOTE_FALLBACK_WARP] = {
        .label = "", .kind = CLI_KIND_NOTE, .commands = W,
        .help = "(warp: without --backend, an OpenCL device that is\n"
                "this machine's CPU, such as PoCL's, is left for the\n"
                "C path, which is as fast on the same cores; a GPU is\n"
                "used)" },
    [CLI_O_WARP_MERGE_PRECISION] = {
        .name = "merge-precision", .metavar = "P", .kind = CLI_KIND_CHOICE,
        .choices = precision_names, .commands = W,
        .help = "accumulation of the OpenCL merge: double (default,\n"
                "where the device has fp64) or float (compensated)" },
    [CLI_O_WARP_INTERP_DEVICE] = {
        .name = "interp-device", .metavar = "D", .kind = CLI_KIND_CHOICE,
        .choices = interp_device_names, .commands = W,
        .help = "interp on OpenCL: sample (default: the device samples\n"
                "the filter of every pixel that needs no details, the\n"
                "host does the others) or merge (the host builds every\n"
                "filter, the device merges); the same image either way" },
    [CLI_O_WARP_VERBOSE] = {
        .name = "verbose", .kind = CLI_KIND_FLAG, .commands = W,
        .help = "print the resolved warp (below) on stderr before the\n"
                "work starts" },
    [CLI_O_WARP_DRY_RUN] = {
        .name = "dry-run", .kind = CLI_KIND_FLAG, .commands = W,
        .help = "read IN, resolve the warp and print it on stdout, then\n"
                "exit 0 without writing OUT or the error map" },
    [CLI_O_WARP_FORCE] = {
        .name = "force", .kind = CLI_KIND_FLAG, .commands = W,
        .help = "run a warp estimated to take more than " CLI_WORK_LIMIT_TEXT "\n"
                "(below: the work bound)" },

    /* ---- warp and bench warp */
    [CLI_O_THREADS] = {
        .name = "threads", .metavar = "N", .kind = CLI_KIND_LONG, .min = 0,
        .max = CLI_MAX_THREADS, .commands = W | BW,
        .help = "host worker threads, 0 (default: every core) to " CLI_XSTR(CLI_MAX_THREADS) },
    [CLI_O_TILE] = {
        .name = "tile", .metavar = "N", .kind = CLI_KIND_LONG, .min = 0, .max = CLI_MAX_TILE,
        .commands = W | BW,
        .help = "output pixels per tile, 0 (default: " CLI_XSTR(CLI_DEFAULT_TILE) ") to "
                CLI_XSTR(CLI_MAX_TILE) },

    /* ---- bench warp */
    [CLI_O_BWARP_METHOD] = {
        .name = "method", .metavar = "M", .kind = CLI_KIND_CHOICE, .choices = cli_method_names,
        .commands = BW,
        .help = "interp (default), wavelet, direct, direct-d6 or the\n"
                "baselines bilinear, trilinear, ewa (as warp's)" },
    [CLI_O_BWARP_SCENE] = {
        .name = "scene", .metavar = "S", .kind = CLI_KIND_CHOICE, .choices = bench_scene_names,
        .commands = BW, .help = "minify (default) or horizon" },
    [CLI_O_BWARP_SCALE] = {
        .name = "scale", .metavar = "S", .kind = CLI_KIND_DOUBLE, .min = 0.01, .max = 100000.0,
        .commands = BW,
        .help = "texels per output pixel along an axis, 0.01 to 100000\n"
                "(default 1)" },
    [CLI_O_BWARP_ANISO] = {
        .name = "aniso", .metavar = "A", .kind = CLI_KIND_DOUBLE, .min = 1.0, .max = 100000.0,
        .commands = BW,
        .help = "minify only: anisotropy, the footprint stretched by A\n"
                "along v, 1 to 100000 (default 1)" },
    [CLI_O_BWARP_ANGLE] = {
        .name = "angle", .metavar = "DEG", .kind = CLI_KIND_DOUBLE, .min = -360.0, .max = 360.0,
        .commands = BW,
        .help = "minify only: the footprint's axes rotated by DEG\n"
                "degrees in the texture, -360 to 360 (default 0)" },
    [CLI_O_BWARP_SIZE] = {
        .name = "size", .metavar = "N", .kind = CLI_KIND_LONG, .min = 1, .max = 4096,
        .commands = BW, .help = "output side, 1 to 4096 (default 64)" },
    [CLI_O_BWARP_TEXTURE] = {
        .name = "texture", .metavar = "N", .kind = CLI_KIND_LONG, .min = 8, .max = 8192,
        .commands = BW, .help = "texture side, 8 to 8192 (default 256)" },
    [CLI_O_BWARP_TOL] = {
        .name = "tol", .metavar = "T", .kind = CLI_KIND_POSITIVE, .max = 1.0, .commands = BW,
        .help_values = default_tol,
        .help = "quality knob of interp and wavelet, 0 < T < 1\n"
                "(default %g)" },
    [CLI_O_BWARP_HORIZON] = {
        .name = "horizon-periods", .metavar = "K", .kind = CLI_KIND_POSITIVE, .max = HUGE_VAL,
        .max_inclusive = 1, .commands = BW, .help_values = default_horizon_periods,
        .help = "an output pixel covering more than K texture periods\n"
                "gets the texture's average (default %g); a large K\n"
                "makes minify integrate the whole S^2 footprint at\n"
                "every S" },

    /* ---- dwt */
    [CLI_O_DWT_LEVELS] = {
        .name = "levels", .metavar = "N", .kind = CLI_KIND_LONG, .min = 0,
        .max = WT_MAX_LEVELS, .commands = CLI_CMD_DWT,
        .help = "levels to take (default: as many as the size allows;\n"
                "a level is taken along an axis while its size is\n"
                "even and >= 6, and a 2-D transform takes the smaller\n"
                "count of the two axes)" },
    [CLI_O_DWT_INVERSE] = {
        .name = "inverse", .kind = CLI_KIND_FLAG, .commands = CLI_CMD_DWT,
        .help = "read a layout written by 'wavetex dwt' (same --levels)\n"
                "and write the image it came from" },
    [CLI_O_DWT_PRECISION] = {
        .name = "precision", .metavar = "P", .kind = CLI_KIND_CHOICE,
        .choices = precision_names, .commands = CLI_CMD_DWT,
        .help = "float (default) or double: the plane is converted to\n"
                "double, transformed and converted back to float\n"
                "(on OpenCL it needs fp64: without it the default\n"
                "backend is cpu)" },

    /* ---- compress */
    [CLI_O_COMPRESS_KEEP] = {
        .name = "keep", .metavar = "FRACTION", .kind = CLI_KIND_DOUBLE, .min = 0, .max = 1,
        .commands = CLI_CMD_COMPRESS,
        .help = "keep round(FRACTION * positions) largest, FRACTION in [0, 1]" },
    [CLI_O_COMPRESS_THRESHOLD] = {
        .name = "threshold", .metavar = "T", .kind = CLI_KIND_DOUBLE, .min = 0, .max = HUGE_VAL,
        .commands = CLI_CMD_COMPRESS, .help = "keep positions of magnitude > T, T >= 0" },
    [CLI_O_COMPRESS_LEVELS] = {
        .name = "levels", .metavar = "N", .kind = CLI_KIND_LONG, .min = 0,
        .max = WT_MAX_LEVELS, .commands = CLI_CMD_COMPRESS,
        .help = "levels (default: as many as the period allows; a level\n"
                "halves each side, rounding up, while it is >= 6)" },
    [CLI_O_COMPRESS_WRAP] = {
        .name = "wrap", .metavar = "W", .kind = CLI_KIND_CHOICE, .choices = compress_wrap_names,
        .commands = CLI_CMD_COMPRESS,
        .help = "periodic (default): IN is one period; mirror: the\n"
                "symmetric 2w x 2h extension of IN is decomposed" },

    /* ---- demo */
    [CLI_O_DEMO_OUT] = {
        .name = "out", .metavar = "DIR", .kind = CLI_KIND_CUSTOM, .parse = parse_demo_out,
        .commands = CLI_CMD_DEMO, .help = "output directory (default: demo-out)" },
    [CLI_O_DEMO_SIZE] = {
        .name = "size", .metavar = "N", .kind = CLI_KIND_LONG, .min = 8, .max = 8192,
        .commands = CLI_CMD_DEMO, .help = "scene side, 8 to 8192 (default 512)" },
    [CLI_O_DEMO_WARP_SIZE] = {
        .name = "warp-size", .metavar = "M", .kind = CLI_KIND_LONG, .min = 0, .max = 1024,
        .commands = CLI_CMD_DEMO,
        .help = "side of the warped image, 0 (no warp) to 1024\n"
                "(default 64)" },

    /* ---- bench dwt */
    [CLI_O_BDWT_SIZE] = {
        .name = "size", .metavar = "N", .kind = CLI_KIND_LONG, .min = 1, .max = 16384,
        .commands = CLI_CMD_BENCH_DWT, .help = "plane side, 1 to 16384 (required)" },
    [CLI_O_BDWT_PRECISION] = {
        .name = "precision", .metavar = "P", .kind = CLI_KIND_CHOICE,
        .choices = precision_names, .commands = CLI_CMD_BENCH_DWT,
        .help = "float (default) or double (on OpenCL it needs fp64:\n"
                "without it the default backend is cpu)" },
    [CLI_O_BDWT_RUNS] = {
        .name = "runs", .metavar = "R", .kind = CLI_KIND_LONG, .min = 1, .max = 1000,
        .commands = CLI_CMD_BENCH_DWT, .help = "timed runs, 1 to 1000 (default 7)" },
    [CLI_O_BDWT_LEVELS] = {
        .name = "levels", .metavar = "L", .kind = CLI_KIND_LONG, .min = 0,
        .max = WT_MAX_LEVELS, .commands = CLI_CMD_BENCH_DWT,
        .help = "levels (default: as many as the size allows)" },

    /* ---- bench trade */
    [CLI_O_TRADE_TEXTURE] = {
        .name = "texture", .metavar = "T", .kind = CLI_KIND_STRING,
        .commands = CLI_CMD_BENCH_TRADE,
        .help = "photo (default: the 256x256 photograph-like scene of\n"
                "'wavetex demo', periodic), checker (128x128, squares\n"
                "of 8 texels, periodic) or an image FILE (1 to 4\n"
                "channels, periodic)" },
    [CLI_O_TRADE_SCENE] = {
        .name = "scene", .metavar = "S", .kind = CLI_KIND_CHOICE, .choices = trade_scene_names,
        .commands = CLI_CMD_BENCH_TRADE,
        .help = "plane (default: a plane to a horizon inside the\n"
                "image), steep (horizon just above the image,\n"
                "anisotropy 1 to 20), rotation (30 degrees, minified\n"
                "4x), horizon (horizon a quarter of the way down)" },
    [CLI_O_TRADE_PERSPECTIVE] = {
        .name = "perspective", .metavar = "P", .kind = CLI_KIND_CUSTOM,
        .parse = parse_perspective, .commands = CLI_CMD_BENCH_TRADE,
        .help = "instead of --scene: four pairs 'u,v x,y' (as warp's)" },
    [CLI_O_TRADE_HOMOGRAPHY] = {
        .name = "homography", .metavar = "H", .kind = CLI_KIND_CUSTOM,
        .parse = parse_trade_homography, .commands = CLI_CMD_BENCH_TRADE,
        .help = "instead of --scene: nine numbers (as warp's)" },
    [CLI_O_TRADE_SIZE] = {
        .name = "size", .metavar = "N", .kind = CLI_KIND_LONG, .min = 8, .max = 2048,
        .commands = CLI_CMD_BENCH_TRADE,
        .help = "output N x N, 8..2048 (default 256; --quick 64)" },
    [CLI_O_TRADE_FILTER] = {
        .name = "filter", .metavar = "NAME", .kind = CLI_KIND_CUSTOM,
        .parse = parse_trade_filter, .commands = CLI_CMD_BENCH_TRADE,
        .help = "prefilter (default gaussian, sigma 0.5, radius 2)" },
    [CLI_O_TRADE_RUNS] = {
        .name = "runs", .metavar = "R", .kind = CLI_KIND_LONG, .min = 1, .max = 99,
        .commands = CLI_CMD_BENCH_TRADE,
        .help = "timed runs per point, 1..99 (default 3; --quick 1)" },
    [CLI_O_TRADE_THREADS] = {
        .name = "threads", .metavar = "N", .kind = CLI_KIND_LONG, .min = 0,
        .max = CLI_MAX_THREADS, .commands = CLI_CMD_BENCH_TRADE,
        .help = "worker threads, 0 = every core (default 0)" },
    [CLI_O_TRADE_CSV] = {
        .name = "csv", .metavar = "FILE", .kind = CLI_KIND_STRING,
        .commands = CLI_CMD_BENCH_TRADE,
        .help = "also write the rows as CSV (replaced whole, or not at\n"
                "all when the run fails)" },
    [CLI_O_TRADE_CACHE] = {
        .name = "cache", .metavar = "DIR", .kind = CLI_KIND_STRING,
        .commands = CLI_CMD_BENCH_TRADE,
        .help = "where the ground truth is kept (default\n"
                "$XDG_CACHE_HOME/wavetex, else ~/.cache/wavetex;\n"
                "1- and 3-channel textures)" },
    [CLI_O_TRADE_NO_CACHE] = {
        .name = "no-cache", .kind = CLI_KIND_FLAG, .commands = CLI_CMD_BENCH_TRADE,
        .help = "compute the ground truth every time" },
    [CLI_O_TRADE_QUICK] = {
        .name = "quick", .kind = CLI_KIND_FLAG, .commands = CLI_CMD_BENCH_TRADE,
        .help = "a short run: size 64, one run per point, fewer points" },
    [CLI_O_TRADE_NO_PEERS] = {
        .name = "no-peers", .kind = CLI_KIND_FLAG, .commands = CLI_CMD_BENCH_TRADE,
        .help = "leave the peers out" },
    [CLI_O_TRADE_PLOT] = {
        .name = "plot", .metavar = "FILE", .kind = CLI_KIND_STRING,
        .commands = CLI_CMD_BENCH_TRADE,
        .help = "time (log) against PSNR, a curve per method, the Pareto\n"
                "front dashed, drawn by gnuplot: PNG for a name ending\n"
                "in .png, else SVG (replaced whole)" },
    [CLI_O_TRADE_CROPS] = {
        .name = "crops", .metavar = "FILE", .kind = CLI_KIND_STRING,
        .commands = CLI_CMD_BENCH_TRADE,
        .help = "a crop of the ground truth and of each method at its\n"
                "default (interp tol 1e-3, wavelet 1e-2, ewa 8, the\n"
                "peer), each with its difference from the ground\n"
                "truth times 20 below, where bilinear errs most;\n"
                "gnuplot, PNG or SVG as --plot" },
    [CLI_O_TRADE_METHODS] = {
        .name = "methods", .metavar = "LIST", .kind = CLI_KIND_CUSTOM,
        .parse = parse_trade_methods, .choices = trade_method_names,
        .commands = CLI_CMD_BENCH_TRADE,
        .help = "only these, comma-separated: interp, wavelet, ewa,\n"
                "trilinear, bilinear, imagemagick, openimageio\n"
                "(default: all)" },
    [CLI_O_TRADE_TOLS] = {
        .name = "tols", .metavar = "LIST", .kind = CLI_KIND_LIST, .min = 1e-12, .max = 1,
        .capacity = 16, .commands = CLI_CMD_BENCH_TRADE,
        .help = "interp's tolerances, comma-separated, 1e-12..1, at\n"
                "most 16 (default 0.1,0.03,0.01,0.003,0.001,1e-4,\n"
                "1e-5,1e-6; --quick 0.01,0.001,1e-5)" },

    /* ---- the backend (cli/backend.c) */
    [CLI_O_BACKEND] = {
        .name = "backend", .metavar = "B", .kind = CLI_KIND_CHOICE, .choices = backend_names,
        .commands = CLI_CMD_ALL_BACKEND,
        .help = "opencl or cpu (default: opencl when a device exists,\n"
                "else cpu with a note on stderr); the device is the\n"
                "one WAVETEX_DEVICE selects (see 'wavetex info')" },
    [CLI_O_FALLBACK_CPU] = {
        .name = "fallback-cpu", .kind = CLI_KIND_FLAG, .commands = CLI_CMD_ALL_BACKEND,
        .help = "when the OpenCL device cannot be opened or fails\n"
                "during the work, say so on stderr and do the work on\n"
                "the C path (default: exit 1)" },

    /* ---- pixels as files hold them (cli/pixels.c) */
    [CLI_O_COLORSPACE] = {
        .name = "colorspace", .metavar = "C", .kind = CLI_KIND_CHOICE,
        .choices = colorspace_names, .commands = W,
        .help = "how IN's values encode light: auto (default: sRGB for\n"
                "8- and 16-bit files tagged sRGB or untagged, linear for\n"
                "half and float files and files tagged linear; a file\n"
                "tagged GammaX.Y or Rec709 by its own curve), srgb\n"
                "(decoded to linear light before filtering, encoded back\n"
                "for 8- and 16-bit outputs) or linear (filtered as\n"
                "they are)" },
    [CLI_O_NO_PREMULTIPLY] = {
        .name = "no-premultiply", .kind = CLI_KIND_FLAG, .commands = W,
        .help = "filter an alpha channel like any other; by default an\n"
                "image with alpha is filtered premultiplied (colour times\n"
                "alpha) and written in OUT's convention (PNG, TGA, GIF,\n"
                "WebP: unassociated; EXR, TIFF: associated)" },
    [CLI_O_TYPE] = {
        .name = "type", .metavar = "T", .kind = CLI_KIND_CHOICE, .choices = type_names,
        .commands = W,
        .help = "OUT's data type: uint8, uint16, half or float (default:\n"
                "IN's, where OUT's format holds it, else the nearest it\n"
                "holds); integer types are clamped to [0, 1] and rounded" },

    /* ---- every command that reads an image (cli/image_size.c) */
    [CLI_O_MAX_PIXELS] = {
        .name = "max-pixels", .metavar = "N", .kind = CLI_KIND_LONG, .min = 1,
        .max = (double)WT_MAX_PIXELS,
        .commands = W | CLI_CMD_DWT | CLI_CMD_COMPRESS | CLI_CMD_BENCH_TRADE,
        .help = "read an image only when its header claims at most N\n"
                "pixels (1 to 268435456; default: WAVETEX_MAX_PIXELS,\n"
                "else " CLI_XSTR(WTIO_DEFAULT_MAX_PIXELS) ", 8192 x 8192) and its decode fits in the\n"
                "memory this process can have (docs/reliability.md)" },

    /* ---- every command */
    [CLI_O_HELP] = {
        .name = "help", .label = "-h, --help", .kind = CLI_KIND_HELP,
        .commands = CLI_CMD_ALL_BACKEND | CLI_CMD_BENCH_TRADE,
        .help = "show this help and exit" },
};
