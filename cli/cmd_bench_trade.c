/* wavetex bench trade: for one scene, every method over a sweep of its knob
 * (interp and wavelet over tol, ewa over max_aniso, trilinear and bilinear
 * once): the median wall time of wt_warp, the PSNR and largest error
 * against the ground truth (`direct`, cached by its parameters), the work
 * per pixel, and which points are on the Pareto front (no other point both
 * faster and more accurate). A table on stdout, optionally a CSV. */
#include "cli.h"
#include "option_table.h"
#include "out_file.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <spawn.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const char *const texture_names[] = { "photo", "checker", NULL };
/* --methods' names (cli/option_table.c), in this order: */
enum {
    TM_INTERP,
    TM_WAVELET,
    TM_EWA,
    TM_TRILINEAR,
    TM_BILINEAR,
    TM_IMAGEMAGICK,
    TM_OPENIMAGEIO,
    TM_COUNT
};

static const cli_opt trade_help[] = {
    CLI_O_TRADE_TEXTURE, CLI_O_TRADE_SCENE,   CLI_O_TRADE_PERSPECTIVE, CLI_O_TRADE_HOMOGRAPHY,
    CLI_O_TRADE_SIZE,    CLI_O_TRADE_FILTER,  CLI_O_TRADE_RUNS,        CLI_O_TRADE_THREADS,
    CLI_O_TRADE_CSV,     CLI_O_TRADE_PLOT,    CLI_O_TRADE_CROPS,       CLI_O_TRADE_METHODS,
    CLI_O_TRADE_TOLS,    CLI_O_TRADE_NO_PEERS, CLI_O_TRADE_CACHE,      CLI_O_TRADE_NO_CACHE,
    CLI_O_TRADE_QUICK,   CLI_O_MAX_PIXELS,    CLI_O_HELP,          CLI_O_END
};

void cmd_bench_trade_help(FILE *f)
{
    fprintf(f,
            "Usage: wavetex bench trade [--texture photo|checker|FILE]\n"
            "                           [--scene plane|steep|rotation|horizon |\n"
            "                            --perspective P | --homography H]\n"
            "                           [--size N] [--filter NAME] [--runs R] [--threads N]\n"
            "                           [--csv FILE] [--plot FILE] [--crops FILE]\n"
            "                           [--cache DIR | --no-cache]\n"
            "                           [--methods LIST] [--tols LIST] [--no-peers] [--quick]\n"
            "\n"
            "bench trade: the trade between time and error for one warp. Every method\n"
            "runs on the same scene over a sweep of its knob: interp and wavelet over\n"
            "--tol, ewa over --max-aniso, trilinear and bilinear once. For each point:\n"
            "the median wall time of wt_warp over R runs (the wavelet method: one run),\n"
            "the PSNR (peak 1, all channels) and the largest absolute error against the\n"
            "ground truth, the work per pixel (interp: filter samples; wavelet: filter\n"
            "coefficients; the baselines: texels read), and whether the point is on the\n"
            "Pareto front (no other point both faster and at least as accurate). The\n"
            "ground truth is `direct` (the texel-centre sum of the warped prefilter, the\n"
            "model of ewa and of ImageMagick) on every core, cached by its parameters.\n"
            "Peers (gaussian prefilter only), when installed: ImageMagick's EWA distort\n"
            "(convert -distort Perspective), timed as a process (PFM read and write\n"
            "included), and OpenImageIO's warp (ImageBufAlgo::warp, what oiiotool --warp\n"
            "runs, with periodic wrap and the same gaussian), timed around the call; it\n"
            "is left out where its footprints, which it filters whole up to the horizon,\n"
            "would read over 2e10 texels.\n"
            "Prints the scene and a table; --csv writes the same rows as CSV, --plot\n"
            "draws them with gnuplot.\n"
            "\n"
            "Options of bench trade:\n");
    cli_options_help(f, trade_help);
    fprintf(f, "All work runs on the C path.\n");
}

/* One point of the sweep. */
typedef struct trade_point {
    wt_method method;   /* for the library's methods */
    const char *name;   /* the method's name, or the peer's ("imagemagick") */
    const char *knob;   /* "tol", "max_aniso" or "-" */
    double value;
    double ms;
    double psnr, max_abs, per_pixel;
    const char *per_pixel_what;
    int front;
    float *image;       /* the output, kept for --crops at the chosen points */
} trade_point;

/* The point of each method whose image --crops shows: the defaults. */
static int crop_chosen(const trade_point *p)
{
    return (p->method == WT_METHOD_INTERP && p->value == 1e-3) ||
           (p->method == WT_METHOD_WAVELET && p->value == 1e-2) ||
           (p->method == WT_METHOD_EWA && p->value == 8) || p->method == WT_METHOD_TRILINEAR ||
           p->method == WT_METHOD_BILINEAR || strcmp(p->name, "imagemagick") == 0 ||
           strcmp(p->name, "openimageio") == 0;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* FNV-1a, 64 bits, over bytes: the ground truth's cache key. */
static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= b[i];
        h *= UINT64_C(0x100000001b3);
    }
    return h;
}

/* The built-in scenes on an n x n output of a w x h texture (the views of
 * scripts/bench_interp.sh). */
static wt_status scene_mapping(wt_context *ctx, int scene, double n, double w, double h,
                               wt_mapping *map)
{
    if (scene == 0) {
        /* docs/performance.md's plane, every output point times n / 64 */
        const double s = n / 64;
        const double src[8] = { 0, 0, w, 0, w, h, 0, h };
        const double dst[8] = { 24 * s, 30 * s, 40 * s, 30 * s, 64 * s, 64 * s, 0, 64 * s };
        return wt_mapping_perspective(ctx, src, dst, map);
    }
    if (scene == 2) {
        const double c = cos(M_PI / 6) / 4, s = sin(M_PI / 6) / 4;
        const double hm[9] = { c, -s, n / 2 - (c * w - s * h) / 2,
                               s, c,  n / 2 - (s * w + c * h) / 2,
                               0, 0,  1 };
        return wt_mapping_homography(ctx, hm, map);
    }
    {
        /* a ground plane, a texel per pixel at the bottom row, the horizon
         * at row yh; the anisotropy at row y is (n - yh) / (y - yh) */
        const double yh = scene == 3 ? n / 4 : -n / 19, d = n - yh;
        const double hm[9] = { 1, 0.5 * n / d, 0.5 * n - w / 2, 0, yh / d, n, 0, 1 / d, 1 };
        return wt_mapping_homography(ctx, hm, map);
    }
}

static double psnr_of(const float *ref, const float *a, size_t n, double *max_abs)
{
    double se = 0, mx = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        const double d = (double)a[i] - ref[i];
        se += d * d;
        mx = fmax(mx, fabs(d));
    }
    *max_abs = mx;
    return se > 0 ? 10 * log10((double)n / se) : INFINITY;
}

/* The ground truth: from the cache when a file of this key is there, else
 * computed (and kept when a cache is in use). */
static int ground_truth(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                        const wt_prefilter *f, size_t n, int channels, int threads,
                        const char *cache_file, float *out, double *ms)
{
    wt_warp_params p;
    wt_warp_stats st;
    wt_status s;
    double t0;
    if (cache_file) {
        wtio_image img;
        char err[256];
        memset(&img, 0, sizeof img);
        if (access(cache_file, R_OK) == 0 && wtio_read(cache_file, NULL, &img, err, sizeof err) == 0 &&
            img.width == (int)n && img.height == (int)n && img.channels == channels) {
            memcpy(out, img.pixels, n * n * (size_t)channels * sizeof *out);
            wtio_image_free(&img);
            *ms = -1;
            return CLI_EXIT_OK;
        }
        wtio_image_free(&img);
    }
    wt_warp_params_defaults(&p);
    p.method = WT_METHOD_DIRECT;
    p.threads = threads;
    t0 = cli_now_ms();
    s = wt_warp(ctx, tex, map, f, n, n, &p, out, &st);
    *ms = cli_now_ms() - t0;
    if (s != WT_OK)
        return cli_status_error(ctx, s, "the ground truth (direct)");
    if (cache_file && cli_write_image(cache_file, out, (int)n, (int)n, channels) != CLI_EXIT_OK)
        cli_error("note: the ground truth was not cached (the run goes on)");
    return CLI_EXIT_OK;
}

/* The cache file's name for these parameters, or NULL (no cache). */
static char *cache_name(const char *dir, uint64_t key)
{
    const size_t len = strlen(dir) + 64;
    char *s = malloc(len);
    if (s)
        snprintf(s, len, "%s/trade-%016llx.pfm", dir, (unsigned long long)key);
    return s;
}

static void print_value(FILE *f, double v, int width)
{
    if (isinf(v))
        fprintf(f, "%*s", width, "inf");
    else
        fprintf(f, "%*.2f", width, v);
}

/* Runs argv (PATH searched) with its output sent to /dev/null; the exit
 * status, -1 when it could not start or was killed. *ms: its wall time. */
static int run_quiet(char *const argv[], double *ms)
{
    posix_spawn_file_actions_t fa;
    pid_t pid;
    int status, rc;
    double t0;
    if (posix_spawn_file_actions_init(&fa) != 0)
        return -1;
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    t0 = cli_now_ms();
    rc = posix_spawnp(&pid, argv[0], &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0)
        return -1;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return -1;
    if (ms)
        *ms = cli_now_ms() - t0;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static char *path_in(const char *dir, const char *name)
{
    const size_t len = strlen(dir) + strlen(name) + 2;
    char *s = malloc(len);
    if (s)
        snprintf(s, len, "%s/%s", dir, name);
    return s;
}

/* ImageMagick's EWA distort on the same scene, as scripts/bench_interp.sh
 * runs it: `convert IN.pfm -virtual-pixel tile -mattecolor black -filter
 * Gaussian -define filter:sigma=S -define distort:viewport=NxN+0+0
 * -distort Perspective POINTS OUT.pfm`, POINTS the texture's corners and
 * their images. Its time is the process's (reading and writing the PFM
 * files included). 0 and *p filled, or 1 with *why saying why it was
 * skipped. */
static int peer_imagemagick(const char *dir, const float *texels, size_t w, size_t h,
                            int channels, const wt_mapping *map, const wt_prefilter *f, size_t n,
                            int runs, const float *ref, trade_point *p, float *keep,
                            const char **why)
{
    static char *version[] = { "convert", "-version", NULL };
    char sigma[64], viewport[96], points[512], *in = path_in(dir, "magick-in.pfm"),
                                               *out = path_in(dir, "magick-out.pfm");
    double times[99];
    wtio_image img;
    char err[256];
    int k, r, used = 0, ok = 0;
    memset(&img, 0, sizeof img);
    *why = NULL;
    if (!in || !out)
        *why = "out of memory";
    else if (f->kind != WT_FILTER_GAUSSIAN || fabs(f->radius - 4 * f->sigma) > 1e-12)
        *why = "it runs with the gaussian prefilter of radius 4 sigma only";
    else if (channels != 1 && channels != 3)
        *why = "it runs on 1- and 3-channel textures only (PFM)";
    else if (run_quiet(version, NULL) != 0)
        *why = "convert is not installed (sh scripts/setup.sh installs imagemagick)";
    else if (wtio_write(in, texels, (int)w, (int)h, channels, err, sizeof err) != 0)
        *why = "its input could not be written";
    for (k = 0; k < 4 && !*why; k++) {
        const double u = (k == 1 || k == 2) ? (double)w : 0, v = k >= 2 ? (double)h : 0;
        const double *H = map->h, W = H[6] * u + H[7] * v + H[8];
        if (!(W > 0)) {
            *why = "a texture corner lies beyond the horizon (no -distort Perspective points)";
            break;
        }
        used += snprintf(points + used, sizeof points - (size_t)used, "%s%g,%g %.10g,%.10g",
                         k ? "  " : "", u, v, (H[0] * u + H[1] * v + H[2]) / W,
                         (H[3] * u + H[4] * v + H[5]) / W);
    }
    if (!*why) {
        char *argv[] = { "convert", in, "-virtual-pixel", "tile", "-mattecolor", "black",
                         "-filter", "Gaussian", "-define", sigma, "-define", viewport,
                         "-distort", "Perspective", points, out, NULL };
        snprintf(sigma, sizeof sigma, "filter:sigma=%.17g", f->sigma);
        snprintf(viewport, sizeof viewport, "distort:viewport=%zux%zu+0+0", n, n);
        for (r = 0; r < runs && !*why; r++)
            if (run_quiet(argv, &times[r]) != 0)
                *why = "convert failed";
        if (!*why && (wtio_read(out, NULL, &img, err, sizeof err) != 0 || img.width != (int)n ||
                      img.height != (int)n || img.channels != channels))
            *why = "its output could not be read back";
    }
    if (!*why) {
        qsort(times, (size_t)runs, sizeof *times, cmp_double);
        p->ms = runs % 2 ? times[runs / 2] : 0.5 * (times[runs / 2 - 1] + times[runs / 2]);
        p->psnr = psnr_of(ref, img.pixels, n * n * (size_t)channels, &p->max_abs);
        if (keep)
            memcpy(keep, img.pixels, n * n * (size_t)channels * sizeof *keep);
        ok = 1;
    }
    wtio_image_free(&img);
    if (in)
        remove(in);
    if (out)
        remove(out);
    free(in);
    free(out);
    return ok ? 0 : 1;
}

/* Texel reads of OpenImageIO's warp for the scene: per output pixel, as
 * its filtered_sample sizes the footprint, (2 r_s + 1)(2 r_t + 1) with r_s
 * = max(1, |ds/dx|, |ds/dy|) times the filter's radius (likewise t) at the
 * centre's preimage through the inverse, taken as it does, without a
 * horizon: the count that says whether it can run in reasonable time. */
static double oiio_texel_reads(const double *hi, size_t n, double radius)
{
    double total = 0;
    size_t x, y;
    for (y = 0; y < n; y++)
        for (x = 0; x < n; x++) {
            const double px = (double)x + 0.5, py = (double)y + 0.5;
            const double a = hi[0] * px + hi[1] * py + hi[2], b = hi[3] * px + hi[4] * py + hi[5];
            const double w = hi[6] * px + hi[7] * py + hi[8];
            double s, t, rs, rt;
            if (w == 0)
                continue;
            s = a / w;
            t = b / w;
            rs = fmax(1, fmax(fabs((hi[0] - s * hi[6]) / w), fabs((hi[1] - s * hi[7]) / w)));
            rt = fmax(1, fmax(fabs((hi[3] - t * hi[6]) / w), fabs((hi[4] - t * hi[7]) / w)));
            total += (2 * rs * radius + 1) * (2 * rt * radius + 1);
        }
    return total;
}

/* Texel reads above which the OpenImageIO peer is left out: about a
 * minute on this kind of machine (a few ns a read). */
#define OIIO_MAX_READS 2e10

/* OpenImageIO's warp on the same scene (ImageBufAlgo::warp, the function
 * `oiiotool --warp` calls, through the CLI's OpenImageIO module): periodic
 * wrap, which oiiotool's --warp does not offer (it warps with black
 * outside), and a filter equal to the gaussian prefilter (OpenImageIO's
 * named gaussian is cut at 2 sigma). Timed around the call, R runs. 0 and
 * *p filled, or 1 with *why saying why it was skipped. */
static int peer_openimageio(const float *texels, size_t w, size_t h, int channels,
                            const wt_mapping *map, const wt_prefilter *f, size_t n, int runs,
                            int threads, const float *ref, trade_point *p, float *keep,
                            char *why, size_t whylen)
{
    const size_t values = n * n * (size_t)channels;
    float *out = malloc(values * sizeof *out);
    double times[99], reads;
    char err[512];
    int r;
    why[0] = '\0';
    if (!out)
        snprintf(why, whylen, "out of memory");
    else if (f->kind != WT_FILTER_GAUSSIAN)
        snprintf(why, whylen, "it runs with the gaussian prefilter only");
    else if (map->forward)
        snprintf(why, whylen, "it runs with homographies only");
    else if ((reads = oiio_texel_reads(map->hinv, n, f->radius)) > OIIO_MAX_READS)
        snprintf(why, whylen,
                 "it would read %.3g texels (its warp filters each footprint whole, up to "
                 "the horizon and beyond)",
                 reads);
    for (r = 0; r < runs && !why[0]; r++)
        if (wtio_warp_peer(texels, (int)w, (int)h, channels, map->h, 2, f->sigma, f->radius,
                           (int)n, (int)n, threads, out, &times[r], err, sizeof err) != 0)
            snprintf(why, whylen, "%s", err);
    if (!why[0]) {
        qsort(times, (size_t)runs, sizeof *times, cmp_double);
        p->ms = runs % 2 ? times[runs / 2] : 0.5 * (times[runs / 2 - 1] + times[runs / 2]);
        p->psnr = psnr_of(ref, out, values, &p->max_abs);
        if (keep)
            memcpy(keep, out, values * sizeof *out);
    }
    free(out);
    return why[0] ? 1 : 0;
}

/* Runs gnuplot on SCRIPT, whose output is TMP, and moves TMP onto PATH
 * (what): CLI_EXIT_OK, or CLI_EXIT_FAILURE after a message. */
static int gnuplot_to(const char *script, const char *tmp, const char *path, const char *what)
{
    char *argv[] = { "gnuplot", (char *)(uintptr_t)script, NULL };
    const int st = run_quiet(argv, NULL);
    if (st != 0) {
        cli_error("gnuplot %s drawing %s (sh scripts/setup.sh installs gnuplot-nox)",
                  st < 0 ? "is not installed," : "failed", what);
        return CLI_EXIT_FAILURE;
    }
    if (rename(tmp, path) != 0) {
        cli_error("cannot write '%s': %s", path, strerror(errno));
        return CLI_EXIT_FAILURE;
    }
    return CLI_EXIT_OK;
}

/* The terminal line of a gnuplot script writing PATH, w x h: PNG (cairo)
 * for a name ending in .png, else SVG (its font a point larger). */
static void gnuplot_terminal(FILE *f, const char *path, int w, int h, int font)
{
    const size_t len = strlen(path);
    if (len > 4 && strcmp(path + len - 4, ".png") == 0)
        fprintf(f, "set terminal pngcairo size %d,%d font 'sans,%d'\n", w, h, font);
    else
        fprintf(f, "set terminal svg size %d,%d dynamic font 'sans,%d'\n", w, h, font + 1);
}

/* The plot, with gnuplot: time (log) against PSNR, a curve per method, the
 * peers and single points as points, the Pareto front dashed; PNG when PATH
 * ends in .png, else SVG, into PATH (replaced whole). PSNRs of inf are
 * drawn at 150 dB. */
static int plot_svg(const char *dir, const char *path, const char *title, const trade_point *pt,
                    int npt)
{
    /* a series each, in this order */
    const char *const *names = cli_opt_choices(CLI_O_TRADE_METHODS);
    /* gnuplot writes next to PATH, which then replaces PATH (one file system) */
    const size_t svg_len = strlen(path) + 32;
    char *dat = path_in(dir, "trade.dat"), *gp = path_in(dir, "trade.gp"), *svg = malloc(svg_len);
    FILE *f = NULL;
    int i, k, series = 0, front_index = -1, rc = CLI_EXIT_FAILURE, present[TM_COUNT] = { 0 };
    if (svg)
        snprintf(svg, svg_len, "%s.tmp-%ld", path, (long)getpid());
    if (!dat || !gp || !svg || !(f = fopen(dat, "w"))) {
        cli_error("cannot write the plot's data in %s", dir);
        goto done;
    }
    for (i = 0; i < TM_COUNT; i++) {
        for (k = 0; k < npt; k++)
            if (strcmp(pt[k].name, names[i]) == 0) {
                fprintf(f, "%.6g %.6g\n", pt[k].ms, isinf(pt[k].psnr) ? 150.0 : pt[k].psnr);
                present[i] = 1;
            }
        if (present[i]) {
            fprintf(f, "\n\n");
            series++;
        }
    }
    {
        /* the front, by time */
        int order[64], m = 0, a, b;
        for (k = 0; k < npt && m < 64; k++)
            if (pt[k].front)
                order[m++] = k;
        for (a = 1; a < m; a++)
            for (b = a; b > 0 && pt[order[b]].ms < pt[order[b - 1]].ms; b--) {
                const int t = order[b];
                order[b] = order[b - 1];
                order[b - 1] = t;
            }
        for (a = 0; a < m; a++)
            fprintf(f, "%.6g %.6g\n", pt[order[a]].ms,
                    isinf(pt[order[a]].psnr) ? 150.0 : pt[order[a]].psnr);
        front_index = series;
    }
    if (fclose(f) != 0) {
        f = NULL;
        cli_error("cannot write the plot's data in %s", dir);
        goto done;
    }
    f = fopen(gp, "w");
    if (!f) {
        cli_error("cannot write the plot's script in %s", dir);
        goto done;
    }
    gnuplot_terminal(f, path, 860, 560, 11);
    fprintf(f, "set output '%s'\n"
               "set title '%s' noenhanced\n"
               "set logscale x\n"
               "set xlabel 'wall time of the warp, ms (log)'\n"
               "set ylabel 'PSNR against direct, dB (inf at 150)'\n"
               "set key outside right top noenhanced\n"
               "set grid\n"
               "plot ",
            svg, title);
    for (i = 0, k = 0; i < TM_COUNT; i++) {
        if (!present[i])
            continue;
        fprintf(f, "'%s' index %d using 1:2 with %s pt %d ps 1.3 title '%s', ", dat, k,
                i <= 2 ? "linespoints" : "points", 5 + i, names[i]);
        k++;
    }
    fprintf(f, "'%s' index %d using 1:2 with lines dt 2 lc rgb 'black' title 'Pareto front'\n",
            dat, front_index);
    if (fclose(f) != 0) {
        f = NULL;
        cli_error("cannot write the plot's script in %s", dir);
        goto done;
    }
    f = NULL;
    rc = gnuplot_to(gp, svg, path, "the plot");
done:
    if (f)
        fclose(f);
    if (dat)
        remove(dat);
    if (gp)
        remove(gp);
    if (svg)
        remove(svg);
    free(dat);
    free(gp);
    free(svg);
    return rc;
}

/* The crops picture, with gnuplot: a c x c crop (c = min(n, 64)) of the
 * ground truth and of each method at its default point (crop_chosen), and
 * under each the absolute difference from the ground truth times
 * CROP_GAIN; the crop is where bilinear's error is largest (the aliasing
 * the prefilters are there to remove). PNG for a name ending in .png, else
 * SVG, into PATH (replaced whole). */
#define CROP_GAIN 20
static int crops_picture(const char *dir, const char *path, const float *ref, const trade_point *pt,
                         int npt, size_t n, int channels)
{
    const size_t c = n < 64 ? n : 64, step = c / 2 > 0 ? c / 2 : 1;
    const size_t svg_len = strlen(path) + 32;
    char *gp = path_in(dir, "crops.gp"), *svg = malloc(svg_len), name[64];
    const float *bil = NULL;
    size_t x0 = 0, y0 = 0, x, y, i, j;
    int k, panels = 1, rc = CLI_EXIT_FAILURE, made[32] = { 0 }, ref_made = 0;
    double worst = -1;
    FILE *f = NULL;
    if (svg)
        snprintf(svg, svg_len, "%s.tmp-%ld", path, (long)getpid());
    for (k = 0; k < npt; k++) {
        if (pt[k].image)
            panels++;
        if (pt[k].image && pt[k].method == WT_METHOD_BILINEAR && strcmp(pt[k].name, "bilinear") == 0)
            bil = pt[k].image;
    }
    /* where bilinear is worst, on a grid of half-crop steps */
    for (y = 0; bil && y + c <= n; y += step)
        for (x = 0; x + c <= n; x += step) {
            double e = 0;
            for (j = 0; j < c; j++)
                for (i = 0; i < c * (size_t)channels; i++) {
                    const size_t o = ((y + j) * n + x) * (size_t)channels + i;
                    e += fabs((double)bil[o] - ref[o]);
                }
            if (e > worst) {
                worst = e;
                x0 = x;
                y0 = y;
            }
        }
    if (!gp || !svg) {
        cli_error("out of memory");
        goto done;
    }
    /* each panel: c x c RGB float32 rows, top row first (gnuplot flips) */
    for (k = -1; k < npt; k++) {
        const float *im = k < 0 ? ref : pt[k].image;
        int d;
        if (!im)
            continue;
        for (d = 0; d < (k < 0 ? 1 : 2); d++) {
            char *file;
            snprintf(name, sizeof name, "crop-%d-%d.bin", k + 1, d);
            if (!(file = path_in(dir, name)) || !(f = fopen(file, "wb"))) {
                cli_error("cannot write the crops' data in %s", dir);
                free(file);
                goto done;
            }
            free(file);
            for (j = 0; j < c; j++)
                for (i = 0; i < c; i++) {
                    float rgb[3];
                    int ch;
                    for (ch = 0; ch < 3; ch++) {
                        const size_t o = ((y0 + j) * n + x0 + i) * (size_t)channels +
                                         (size_t)(channels == 1 ? 0 : ch < channels ? ch : 0);
                        double v = d ? CROP_GAIN * fabs((double)im[o] - ref[o]) : im[o];
                        rgb[ch] = (float)(255 * (v < 0 ? 0 : v > 1 ? 1 : v));
                    }
                    fwrite(rgb, sizeof rgb, 1, f);
                }
            if (fclose(f) != 0) {
                f = NULL;
                cli_error("cannot write the crops' data in %s", dir);
                goto done;
            }
            f = NULL;
            if (k < 0)
                ref_made = 1;
            else
                made[k] = 1;
        }
    }
    if (!(f = fopen(gp, "w"))) {
        cli_error("cannot write the crops' script in %s", dir);
        goto done;
    }
    gnuplot_terminal(f, path, 150 * panels, 330, 9);
    fprintf(f, "set output '%s'\n"
               "set multiplot layout 2,%d title 'crop %zux%zu at (%zu, %zu); second row: "
               "|difference from direct| x %d' noenhanced\n"
               "unset key; unset tics; unset border; set size ratio -1\n",
            svg, panels, c, c, x0, y0, CROP_GAIN);
    for (k = -1; k < npt; k++) {
        if (k < 0 ? !ref_made : !made[k])
            continue;
        if (k >= 0 && strcmp(pt[k].knob, "-") != 0)
            fprintf(f, "set title '%s %s %g' noenhanced\n", pt[k].name, pt[k].knob, pt[k].value);
        else
            fprintf(f, "set title '%s' noenhanced\n", k < 0 ? "direct" : pt[k].name);
        fprintf(f, "plot '%s/crop-%d-0.bin' binary array=(%zu,%zu) format='%%float32' flipy "
                   "with rgbimage\n",
                dir, k + 1, c, c);
    }
    fprintf(f, "set multiplot next\n");
    for (k = 0; k < npt; k++) {
        if (!made[k])
            continue;
        if (isinf(pt[k].psnr))
            fprintf(f, "set title 'inf dB (exact)' noenhanced\n");
        else
            fprintf(f, "set title '%.1f dB' noenhanced\n", pt[k].psnr);
        fprintf(f, "plot '%s/crop-%d-1.bin' binary array=(%zu,%zu) format='%%float32' flipy "
                   "with rgbimage\n",
                dir, k + 1, c, c);
    }
    fprintf(f, "unset multiplot\n");
    if (fclose(f) != 0) {
        f = NULL;
        cli_error("cannot write the crops' script in %s", dir);
        goto done;
    }
    f = NULL;
    rc = gnuplot_to(gp, svg, path, "the crops");
done:
    if (f)
        fclose(f);
    for (k = -1; k < npt; k++) {
        int d;
        for (d = 0; d < 2; d++) {
            char *file;
            snprintf(name, sizeof name, "crop-%d-%d.bin", k + 1, d);
            if ((file = path_in(dir, name)) != NULL) {
                remove(file);
                free(file);
            }
        }
    }
    if (gp)
        remove(gp);
    if (svg)
        remove(svg);
    free(gp);
    free(svg);
    return rc;
}

/* The CSV: its target checked before any work (a path that cannot be
 * written is an error before the table), its rows gathered in memory, and
 * the file written at the end as the images are (cli/out_file.h): complete
 * or absent. */
typedef struct csv_out {
    char *text;
    size_t len;
    FILE *f;   /* a memory stream onto text */
} csv_out;

static int csv_open(const char *path, csv_out *c)
{
    int rc;
    c->text = NULL;
    c->len = 0;
    c->f = NULL;
    if ((rc = cli_check_target(path)) != CLI_EXIT_OK)
        return rc;
    c->f = open_memstream(&c->text, &c->len);
    if (!c->f) {
        cli_error("out of memory");
        return CLI_EXIT_FAILURE;
    }
    return CLI_EXIT_OK;
}

static void csv_abandon(csv_out *c)
{
    if (c->f)
        fclose(c->f);
    free(c->text);
    c->f = NULL;
    c->text = NULL;
}

static int csv_finish(csv_out *c, const char *path, const char *scene, const char *texture,
                      size_t n, const trade_point *pt, int npt)
{
    FILE *f = c->f;
    char tmp[PATH_MAX + 64];
    int i, ok, e;
    fprintf(f, "scene,texture,size,method,knob,value,ms_median,psnr_db,max_abs,per_pixel,"
               "per_pixel_what,pareto\n");
    for (i = 0; i < npt; i++) {
        fprintf(f, "%s,%s,%zu,%s,%s,%.6g,%.3f,", scene, texture, n, pt[i].name,
                pt[i].knob, pt[i].value, pt[i].ms);
        if (isinf(pt[i].psnr))
            fprintf(f, "inf");
        else
            fprintf(f, "%.3f", pt[i].psnr);
        fprintf(f, ",%.6g,%.3f,%s,%d\n", pt[i].max_abs, pt[i].per_pixel, pt[i].per_pixel_what,
                pt[i].front);
    }
    ok = !ferror(f);
    ok = fclose(f) == 0 && ok;
    c->f = NULL;
    if (!ok) {
        cli_error("cannot write '%s': out of memory", path);
        return CLI_EXIT_FAILURE;
    }
    e = wtof_begin(path, tmp, sizeof tmp);
    if (e == 0)
        e = wtof_write(tmp, c->text, c->len);
    if (e == 0)
        e = wtof_sync(tmp);
    if (e == 0)
        e = wtof_commit(tmp, path);
    if (e != 0) {
        wtof_abandon(tmp);
        cli_error("cannot write '%s': %s", path, strerror(e));
        return CLI_EXIT_FAILURE;
    }
    return CLI_EXIT_OK;
}

int cli_bench_trade(int argc, char **argv)
{
    static const double tols_full[] = { 1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 1e-4, 1e-5, 1e-6 };
    static const double tols_quick[] = { 1e-2, 1e-3, 1e-5 };
    static const double wavelet_tols[] = { 1e-2, 1e-3 };
    static const double anisos_full[] = { 1, 2, 4, 8, 16, 32, 64 };
    static const double anisos_quick[] = { 1, 8 };
    cli_opts o;
    int texture = 0, scene, rc = CLI_EXIT_FAILURE, quick, no_cache;
    int have_hom, have_persp, no_peers;
    unsigned methods;
    double user_tols[16];
    int n_user_tols;
    const char *scene_label;
    int have_scene, channels = 3, npt = 0, i, k, nt, na;
    long size, runs, threads;
    const char *texture_file = NULL, *csv, *cache_dir, *texture_label, *plot;
    const char *crops;
    char tmpdir[4096] = "";
    char *cache_file = NULL, *cache_default = NULL;
    double hom[9], src[8], dst[8], gt_ms;
    size_t n, w = 0, h = 0, values;
    float *texels = NULL, *ref = NULL, *out = NULL;
    wt_context *ctx = NULL;
    wt_texture *tex = NULL;
    wt_texture_params tp;
    wt_mapping map;
    wt_prefilter filter;
    wtio_image img;
    wtio_limit limit;
    trade_point pt[40];
    csv_out csvf = { NULL, 0, NULL };
    wt_status st;

    memset(&img, 0, sizeof img);
    wt_prefilter_defaults(&filter, WT_FILTER_GAUSSIAN);
    if ((rc = cli_options_parse(argc, argv, CLI_CMD_BENCH_TRADE, cmd_bench_trade_help, &o)) !=
            CLI_OPTS_PARSED ||
        (rc = cli_options_no_operands(argc, argv)) != CLI_EXIT_OK ||
        (rc = cli_input_limit(&o, &limit)) != CLI_EXIT_OK)
        return rc;
    rc = CLI_EXIT_FAILURE;
    if (cli_opt_given(&o, CLI_O_TRADE_TEXTURE)) {
        const char *t = cli_opt_string(&o, CLI_O_TRADE_TEXTURE, NULL);
        if (strcmp(t, "photo") == 0 || strcmp(t, "checker") == 0)
            texture = strcmp(t, "photo") == 0 ? 0 : 1;
        else {
            texture = 2;
            texture_file = t;
        }
    }
    have_scene = cli_opt_given(&o, CLI_O_TRADE_SCENE);
    scene = cli_opt_index(&o, CLI_O_TRADE_SCENE, 0);
    have_persp = cli_opt_given(&o, CLI_O_TRADE_PERSPECTIVE);
    memcpy(src, o.v[CLI_O_TRADE_PERSPECTIVE].list, sizeof src);
    memcpy(dst, o.v[CLI_O_TRADE_PERSPECTIVE].list + 8, sizeof dst);
    have_hom = cli_opt_given(&o, CLI_O_TRADE_HOMOGRAPHY);
    memcpy(hom, o.v[CLI_O_TRADE_HOMOGRAPHY].list, sizeof hom);
    size = cli_opt_long(&o, CLI_O_TRADE_SIZE, -1);
    if (cli_opt_given(&o, CLI_O_TRADE_FILTER))
        wt_prefilter_by_name(cli_opt_string(&o, CLI_O_TRADE_FILTER, NULL), &filter);
    runs = cli_opt_long(&o, CLI_O_TRADE_RUNS, -1);
    threads = cli_opt_long(&o, CLI_O_TRADE_THREADS, 0);
    csv = cli_opt_string(&o, CLI_O_TRADE_CSV, NULL);
    cache_dir = cli_opt_string(&o, CLI_O_TRADE_CACHE, NULL);
    no_cache = cli_opt_given(&o, CLI_O_TRADE_NO_CACHE);
    quick = cli_opt_given(&o, CLI_O_TRADE_QUICK);
    no_peers = cli_opt_given(&o, CLI_O_TRADE_NO_PEERS);
    plot = cli_opt_string(&o, CLI_O_TRADE_PLOT, NULL);
    crops = cli_opt_string(&o, CLI_O_TRADE_CROPS, NULL);
    n_user_tols = o.v[CLI_O_TRADE_TOLS].count;
    memcpy(user_tols, o.v[CLI_O_TRADE_TOLS].list, sizeof user_tols);
    methods = (unsigned)cli_opt_long(&o, CLI_O_TRADE_METHODS, (1L << TM_COUNT) - 1);
    if (have_scene + have_hom + have_persp > 1)
        return cli_usage_error("--scene, --perspective and --homography are exclusive");
    scene_label = have_hom     ? "homography"
                  : have_persp ? "perspective"
                               : cli_opt_choices(CLI_O_TRADE_SCENE)[scene];
    if (no_cache && cache_dir)
        return cli_usage_error("--cache and --no-cache are exclusive");
    n = (size_t)(size > 0 ? size : quick ? 64 : 256);
    {
        /* before any work: no output replaces another or the texture read */
        const char *const files[] = { texture_file, csv, plot, crops };
        static const char *const labels[] = { "--texture", "--csv", "--plot", "--crops" };
        if ((rc = cli_check_distinct_files(files, labels, 4)) != CLI_EXIT_OK)
            return rc;
    }
    if (plot || crops) {
        /* before any work: a picture that cannot be drawn is an error now */
        static char *version[] = { "gnuplot", "--version", NULL };
        if (run_quiet(version, NULL) != 0) {
            cli_error("%s needs gnuplot, which is not installed (sh scripts/setup.sh "
                      "installs gnuplot-nox)",
                      plot ? "--plot" : "--crops");
            return CLI_EXIT_FAILURE;
        }
    }
    if (csv && (rc = csv_open(csv, &csvf)) != CLI_EXIT_OK)
        return rc;
    rc = CLI_EXIT_FAILURE;
    {
        /* a private directory for the peers' files and the plot's */
        const char *t = getenv("TMPDIR");
        snprintf(tmpdir, sizeof tmpdir, "%s/wavetex-trade-XXXXXX", t && *t ? t : "/tmp");
        if (!mkdtemp(tmpdir)) {
            cli_error("cannot make a temporary directory '%s': %s", tmpdir, strerror(errno));
            tmpdir[0] = '\0';
            goto done;
        }
    }
    if (runs < 0)
        runs = quick ? 1 : 3;

    /* The texture. */
    if (texture == 2) {
        if ((rc = cli_read_image(texture_file, &limit, &img)) != CLI_EXIT_OK ||
            (rc = cli_check_channels(texture_file, &img)) != CLI_EXIT_OK ||
            (rc = cli_check_finite(texture_file, &img)) != CLI_EXIT_OK)
            goto done;
        rc = CLI_EXIT_FAILURE;
        w = (size_t)img.width;
        h = (size_t)img.height;
        channels = img.channels;
        /* the file's name without its directory: the table's and the CSV's label */
        texture_label = strrchr(texture_file, '/') ? strrchr(texture_file, '/') + 1 : texture_file;
    } else {
        w = h = texture == 0 ? 256 : 128;
        texels = malloc(w * h * 3 * sizeof *texels);
        if (!texels) {
            cli_error("out of memory for the texture");
            goto done;
        }
        if (texture == 0)
            cli_demo_scene(texels, w, h);
        else
            cli_checker_texture(texels, w, 16, 20240611u);
        texture_label = texture_names[texture];
    }
    values = n * n * (size_t)channels;
    ref = malloc(values * sizeof *ref);
    out = malloc(values * sizeof *out);
    if (!ref || !out) {
        cli_error("out of memory for the %zux%zu output", n, n);
        goto done;
    }
    if ((st = wt_context_create(&ctx)) != WT_OK) {
        rc = cli_status_error(NULL, st, "creating a context");
        goto done;
    }
    wt_texture_params_defaults(&tp);
    tp.wrap = WT_WRAP_PERIODIC;
    tp.backend = WT_BACKEND_CPU;
    if ((st = wt_texture_create(ctx, texture == 2 ? img.pixels : texels, w, h, channels, &tp,
                                &tex)) != WT_OK) {
        rc = cli_status_error(ctx, st, "the texture");
        goto done;
    }
    st = have_hom     ? wt_mapping_homography(ctx, hom, &map)
         : have_persp ? wt_mapping_perspective(ctx, src, dst, &map)
                      : scene_mapping(ctx, scene, (double)n, (double)w, (double)h, &map);
    if (st != WT_OK) {
        rc = cli_status_error(ctx, st, "the mapping");
        goto done;
    }

    /* The ground truth's cache key: the texels, the scene, the filter. */
    if (!no_cache && (channels == 1 || channels == 3)) {
        uint64_t key = UINT64_C(0xcbf29ce484222325);
        const char *dir = cache_dir;
        const float *px = texture == 2 ? img.pixels : texels;
        const uint64_t dims[4] = { w, h, (uint64_t)channels, n };
        key = fnv(key, wt_version_string(), strlen(wt_version_string()));
        key = fnv(key, dims, sizeof dims);
        key = fnv(key, px, w * h * (size_t)channels * sizeof *px);
        key = fnv(key, map.h, sizeof map.h);
        key = fnv(key, &filter.kind, sizeof filter.kind);
        key = fnv(key, &filter.radius, sizeof filter.radius);
        key = fnv(key, &filter.sigma, sizeof filter.sigma);
        if (!dir) {
            const char *xdg = getenv("XDG_CACHE_HOME"), *home = getenv("HOME");
            const size_t len = (xdg && *xdg ? strlen(xdg) : home ? strlen(home) + 7 : 0) + 16;
            if ((xdg && *xdg) || home) {
                cache_default = malloc(len);
                if (cache_default) {
                    if (xdg && *xdg)
                        snprintf(cache_default, len, "%s/wavetex", xdg);
                    else
                        snprintf(cache_default, len, "%s/.cache/wavetex", home);
                }
                dir = cache_default;
            }
        }
        if (dir && cli_make_dirs(dir) == CLI_EXIT_OK)
            cache_file = cache_name(dir, key);
    }

    printf("bench trade: texture %s (%zux%zu, %d channel%s, periodic), scene %s, output %zux%zu, "
           "prefilter %s, %ld run%s per point, C path\n",
           texture_label, w, h, channels, channels == 1 ? "" : "s",
           scene_label, n, n,
           wt_prefilter_name(filter.kind), runs, runs == 1 ? "" : "s");
    printf("homography: %.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", map.h[0], map.h[1],
           map.h[2], map.h[3], map.h[4], map.h[5], map.h[6], map.h[7], map.h[8]);
    fflush(stdout);
    if ((rc = ground_truth(ctx, tex, &map, &filter, n, channels, (int)threads, cache_file, ref,
                           &gt_ms)) != CLI_EXIT_OK)
        goto done;
    rc = CLI_EXIT_FAILURE;
    if (gt_ms < 0)
        printf("ground truth: direct, from the cache (%s)\n", cache_file);
    else
        printf("ground truth: direct, %.1f ms%s%s\n", gt_ms, cache_file ? ", cached as " : "",
               cache_file ? cache_file : "");

    /* The points. */
    nt = n_user_tols ? n_user_tols
         : quick     ? (int)(sizeof tols_quick / sizeof *tols_quick)
                     : (int)(sizeof tols_full / sizeof *tols_full);
    na = quick ? (int)(sizeof anisos_quick / sizeof *anisos_quick)
               : (int)(sizeof anisos_full / sizeof *anisos_full);
    for (i = 0; i < nt && (methods & 1u << TM_INTERP); i++)
        pt[npt++] = (trade_point){ WT_METHOD_INTERP, "interp", "tol",
                                   n_user_tols ? user_tols[i]
                                   : quick     ? tols_quick[i]
                                               : tols_full[i],
                                   0, 0, 0, 0, "samples", 0, NULL };
    for (i = 0; i < (quick ? 1 : 2) && (methods & 1u << TM_WAVELET); i++)
        pt[npt++] = (trade_point){ WT_METHOD_WAVELET, "wavelet", "tol", wavelet_tols[i], 0, 0, 0, 0,
                                   "coefficients", 0, NULL };
    for (i = 0; i < na && (methods & 1u << TM_EWA); i++)
        pt[npt++] = (trade_point){ WT_METHOD_EWA, "ewa", "max_aniso",
                                   quick ? anisos_quick[i] : anisos_full[i], 0, 0, 0, 0,
                                   "texels", 0, NULL };
    if (methods & 1u << TM_TRILINEAR)
        pt[npt++] = (trade_point){ WT_METHOD_TRILINEAR, "trilinear", "-", 0, 0, 0, 0, 0, "texels",
                                   0, NULL };
    if (methods & 1u << TM_BILINEAR)
        pt[npt++] = (trade_point){ WT_METHOD_BILINEAR, "bilinear", "-", 0, 0, 0, 0, 0, "texels",
                                   0, NULL };

    cli_progress_begin("trade", npt);
    for (k = 0; k < npt; k++) {
        trade_point *p = &pt[k];
        const int nruns = p->method == WT_METHOD_WAVELET ? 1 : (int)runs;
        double times[99];
        wt_warp_params wp;
        wt_warp_stats ws;
        int r;
        wt_warp_params_defaults(&wp);
        wp.method = p->method;
        wp.threads = (int)threads;
        if (strcmp(p->knob, "tol") == 0)
            wt_warp_params_set_tol(&wp, p->value);
        else if (strcmp(p->knob, "max_aniso") == 0)
            wp.max_aniso = p->value;
        for (r = 0; r < nruns; r++) {
            const double t0 = cli_now_ms();
            st = wt_warp(ctx, tex, &map, &filter, n, n, &wp, out, &ws);
            times[r] = cli_now_ms() - t0;
            if (st != WT_OK) {
                cli_progress_end();
                rc = cli_status_error(ctx, st, "%s", wt_method_name(p->method));
                goto done;
            }
        }
        qsort(times, (size_t)nruns, sizeof *times, cmp_double);
        p->ms = nruns % 2 ? times[nruns / 2] : 0.5 * (times[nruns / 2 - 1] + times[nruns / 2]);
        p->psnr = psnr_of(ref, out, values, &p->max_abs);
        if (crops && crop_chosen(p)) {
            if (!(p->image = malloc(values * sizeof *p->image))) {
                cli_progress_end();
                cli_error("out of memory for the crops");
                goto done;
            }
            memcpy(p->image, out, values * sizeof *out);
        }
        p->per_pixel = p->method == WT_METHOD_INTERP    ? ws.samples_mean
                       : p->method == WT_METHOD_WAVELET ? ws.filter_coefs_mean
                                                        : ws.texels_mean;
        cli_progress_step(k + 1);
    }
    cli_progress_end();
    if (!no_peers && (methods & 1u << TM_IMAGEMAGICK)) {
        const char *why = NULL;
        trade_point *p = &pt[npt];
        *p = (trade_point){ WT_METHOD_DIRECT, "imagemagick", "-", 0, 0, 0, 0, 0, "-", 0, NULL };
        if (crops && !(p->image = malloc(values * sizeof *p->image))) {
            cli_error("out of memory for the crops");
            goto done;
        }
        if (peer_imagemagick(tmpdir, texture == 2 ? img.pixels : texels, w, h, channels, &map,
                             &filter, n, (int)runs, ref, p, p->image, &why) == 0) {
            npt++;
        } else {
            free(p->image);
            p->image = NULL;
            printf("peer imagemagick: skipped, %s\n", why);
        }
    }
    if (!no_peers && (methods & 1u << TM_OPENIMAGEIO)) {
        char why[640];
        trade_point *p = &pt[npt];
        *p = (trade_point){ WT_METHOD_DIRECT, "openimageio", "-", 0, 0, 0, 0, 0, "-", 0, NULL };
        if (crops && !(p->image = malloc(values * sizeof *p->image))) {
            cli_error("out of memory for the crops");
            goto done;
        }
        if (peer_openimageio(texture == 2 ? img.pixels : texels, w, h, channels, &map, &filter, n,
                             (int)runs, (int)threads, ref, p, p->image, why, sizeof why) == 0) {
            npt++;
        } else {
            free(p->image);
            p->image = NULL;
            printf("peer openimageio: skipped, %s\n", why);
        }
    }
    /* The Pareto front: no other point at most as slow and strictly more
     * accurate, or strictly faster and at least as accurate. */
    for (k = 0; k < npt; k++) {
        pt[k].front = 1;
        for (i = 0; i < npt && pt[k].front; i++)
            if (i != k && ((pt[i].ms <= pt[k].ms && pt[i].psnr > pt[k].psnr) ||
                           (pt[i].ms < pt[k].ms && pt[i].psnr >= pt[k].psnr)))
                pt[k].front = 0;
    }

    printf("\n%-11s %-10s %10s %10s %10s %12s  %-13s %s\n", "method", "knob", "value", "ms",
           "PSNR dB", "max abs", "per pixel", "front");
    for (k = 0; k < npt; k++) {
        char v[32];
        if (strcmp(pt[k].knob, "-") == 0)
            snprintf(v, sizeof v, "-");
        else
            snprintf(v, sizeof v, "%g", pt[k].value);
        printf("%-11s %-10s %10s %10.2f ", pt[k].name, pt[k].knob, v, pt[k].ms);
        print_value(stdout, pt[k].psnr, 10);
        printf(" %12.4g  ", pt[k].max_abs);
        if (strcmp(pt[k].per_pixel_what, "-") == 0)
            printf("%7s %-5s %s\n", "-", "", pt[k].front ? "*" : "");
        else
            printf("%7.1f %-5s %s\n", pt[k].per_pixel,
               strcmp(pt[k].per_pixel_what, "coefficients") == 0 ? "coefs" : pt[k].per_pixel_what,
               pt[k].front ? "*" : "");
    }
    if (csv && (rc = csv_finish(&csvf, csv, scene_label, texture_label, n, pt, npt)) !=
                   CLI_EXIT_OK)
        goto done;
    if (csv)
        printf("wrote: %s\n", csv);
    if (plot) {
        char title[512];
        fflush(stdout);
        snprintf(title, sizeof title, "%s on %s, %zux%zu", scene_label, texture_label, n, n);
        if ((rc = plot_svg(tmpdir, plot, title, pt, npt)) != CLI_EXIT_OK)
            goto done;
        printf("wrote: %s\n", plot);
    }
    if (crops) {
        fflush(stdout);
        if ((rc = crops_picture(tmpdir, crops, ref, pt, npt, n, channels)) != CLI_EXIT_OK)
            goto done;
        printf("wrote: %s\n", crops);
    }
    rc = CLI_EXIT_OK;
done:
    for (k = 0; k < npt; k++)
        free(pt[k].image);
    csv_abandon(&csvf);
    if (tmpdir[0])
        rmdir(tmpdir);
    free(texels);
    free(ref);
    free(out);
    free(cache_file);
    free(cache_default);
    wtio_image_free(&img);
    wt_texture_free(tex);
    wt_context_free(ctx);
    return rc;
}
