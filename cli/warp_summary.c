/* warp's resolved-warp summary (--verbose on stderr, --dry-run on stdout):
 * the homography, the sizes, the footprint range, the method and backend,
 * and a time estimate from a pilot warp of a few small crops, so that a long
 * warp can be judged, or called off, before it runs. */
#include "cli.h"

#include <math.h>
#include <string.h>
#include <unistd.h>

/* The footprint is sampled on at most this many pixel centres per axis. */
#define FOOTPRINT_GRID 64
/* The pilot: up to CLI_PILOT_CROPS crops of PILOT_SIDE x PILOT_SIDE pixels. */
#define PILOT_SIDE 16
/* It is not run where the work bound says it would take longer than this. */
#define PILOT_MAX_MS 2e3

/* Sample k of n over 0 .. size - 1, both ends included. */
static size_t grid_at(size_t k, size_t n, size_t size)
{
    return n > 1 ? (size_t)(((double)k * (double)(size - 1)) / (double)(n - 1) + 0.5) : size / 2;
}

void cli_footprint_range(const wt_mapping *map, size_t out_w, size_t out_h, cli_footprint *fp)
{
    const double *g = map->hinv, *h = map->h;
    size_t i, j;
    fp->grid_w = out_w < FOOTPRINT_GRID ? out_w : FOOTPRINT_GRID;
    fp->grid_h = out_h < FOOTPRINT_GRID ? out_h : FOOTPRINT_GRID;
    fp->beyond = 0;
    fp->s_min = HUGE_VAL;
    fp->s_max = 0.0;
    for (j = 0; j < fp->grid_h; ++j) {
        const double y = (double)grid_at(j, fp->grid_h, out_h) + 0.5;
        for (i = 0; i < fp->grid_w; ++i) {
            const double x = (double)grid_at(i, fp->grid_w, out_w) + 0.5;
            const double uu = g[0] * x + g[1] * y + g[2];
            const double vv = g[3] * x + g[4] * y + g[5];
            const double q = g[6] * x + g[7] * y + g[8];
            double u, v, a, b, c, d, p, m;
            /* A centre whose preimage is at infinity, or on the far side of
             * the horizon (W <= 0 there), has no footprint on the plane. */
            if (!(fabs(q) > 0.0)) {
                ++fp->beyond;
                continue;
            }
            u = uu / q;
            v = vv / q;
            if (!(h[6] * u + h[7] * v + h[8] > 0.0) || !isfinite(u) || !isfinite(v)) {
                ++fp->beyond;
                continue;
            }
            /* The Jacobian of (u, v) = (uu / q, vv / q) in (x, y). */
            a = (g[0] - u * g[6]) / q;
            b = (g[1] - u * g[7]) / q;
            c = (g[3] - v * g[6]) / q;
            d = (g[4] - v * g[7]) / q;
            /* Its singular values, (p + m) / 2 and |p - m| / 2, without the
             * cancellation of the eigenvalues of J^T J. */
            p = hypot(a + d, c - b);
            m = hypot(a - d, b + c);
            if (fabs(p - m) / 2 < fp->s_min)
                fp->s_min = fabs(p - m) / 2;
            if ((p + m) / 2 > fp->s_max)
                fp->s_max = (p + m) / 2;
        }
    }
    if (fp->beyond == fp->grid_w * fp->grid_h)
        fp->s_min = 0.0;
}

int cli_pilot_crops(size_t out_w, size_t out_h, size_t cw, size_t ch, size_t x0[CLI_PILOT_CROPS],
                    size_t y0[CLI_PILOT_CROPS])
{
    /* x spread as a Latin square over the y eighths, so that the crops see
     * every eighth of the rows (a horizon's cost varies with y, steeply
     * near it) and of the columns. */
    static const int fx[CLI_PILOT_CROPS] = { 1, 11, 5, 15, 3, 13, 7, 9 },
                     fy[CLI_PILOT_CROPS] = { 1, 3, 5, 7, 9, 11, 13, 15 };
    int n = 0, k, i;
    for (k = 0; k < CLI_PILOT_CROPS; ++k) {
        const size_t x = (out_w - cw) * (size_t)fx[k] / 16, y = (out_h - ch) * (size_t)fy[k] / 16;
        int overlaps = 0;
        /* Distinct pixels only: a small output gets fewer crops (one when
         * each would overlap the first). */
        for (i = 0; i < n; ++i)
            overlaps |= (x > x0[i] ? x - x0[i] : x0[i] - x) < cw &&
                        (y > y0[i] ? y - y0[i] : y0[i] - y) < ch;
        if (!overlaps) {
            x0[n] = x;
            y0[n] = y;
            ++n;
        }
    }
    return n;
}

wt_status cli_crop_mapping(wt_context *ctx, const wt_mapping *map, size_t x0, size_t y0,
                           wt_mapping *crop)
{
    const double *h = map->h, dx = (double)x0, dy = (double)y0;
    /* T(-x0, -y0) H: the crop's pixel (x, y) is the output's (x0 + x, y0 + y). */
    const double hc[9] = { h[0] - dx * h[6], h[1] - dx * h[7], h[2] - dx * h[8],
                           h[3] - dy * h[6], h[4] - dy * h[7], h[5] - dy * h[8],
                           h[6],             h[7],             h[8] };
    return wt_mapping_homography(ctx, hc, crop);
}

wt_status cli_warp_pilot(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                         const wt_prefilter *filter, size_t out_w, size_t out_h,
                         const wt_warp_params *params, cli_pilot *pilot)
{
    float out[PILOT_SIDE * PILOT_SIDE * 4]; /* the most channels there are */
    const size_t cw = out_w < PILOT_SIDE ? out_w : PILOT_SIDE;
    const size_t ch = out_h < PILOT_SIDE ? out_h : PILOT_SIDE;
    size_t x0[CLI_PILOT_CROPS], y0[CLI_PILOT_CROPS];
    double call_ms = 0.0, crop_ms = 0.0;
    wt_warp_params p = *params;
    wt_warp_stats stats;
    const int n = cli_pilot_crops(out_w, out_h, cw, ch, x0, y0);
    int k, pass;
    wt_status st;
    p.progress = NULL;
    p.progress_user = NULL;
    p.error_map = NULL;
    memset(pilot, 0, sizeof *pilot);
    pilot->crops = n;
    /* Pass 0 warms what the warp caches; pass 1 times each crop and a 1x1
     * warp at its corner, whose time is the call's own cost (setup, the
     * threads' start), paid once by the whole warp. */
    for (pass = 0; pass < 2; ++pass) {
        for (k = 0; k < n; ++k) {
            wt_mapping crop;
            double t0, t1;
            if ((st = cli_crop_mapping(ctx, map, x0[k], y0[k], &crop)) != WT_OK)
                return st;
            t0 = cli_now_ms();
            if (pass == 1 && (st = wt_warp(ctx, tex, &crop, filter, 1, 1, &p, out, NULL)) != WT_OK)
                return st;
            t1 = cli_now_ms();
            if ((st = wt_warp(ctx, tex, &crop, filter, cw, ch, &p, out, &stats)) != WT_OK)
                return st;
            if (pass == 1) {
                call_ms += t1 - t0;
                crop_ms += cli_now_ms() - t1;
                pilot->pixels += cw * ch;
                pilot->threads = stats.threads;
            }
        }
    }
    pilot->call_ms = call_ms / n;
    /* The rest is the pixels' (0 where timing noise leaves less). */
    pilot->pixel_ms = crop_ms > call_ms && pilot->pixels > (size_t)n
                          ? (crop_ms - call_ms) / (double)(pilot->pixels - (size_t)n)
                          : 0.0;
    return WT_OK;
}

int cli_thread_count(int requested)
{
    long n;
    if (requested > 0)
        return requested;
    n = sysconf(_SC_NPROCESSORS_ONLN);
    if (n < 1)
        n = 1;
    return n > CLI_MAX_THREADS ? CLI_MAX_THREADS : (int)n;
}

/* The pilot below costs more than PILOT_MAX_MS by the work bound's time
 * per pixel: its crops twice, and a 1x1 warp at each. */
static int pilot_costly(const cli_warp_plan *plan)
{
    size_t x0[CLI_PILOT_CROPS], y0[CLI_PILOT_CROPS];
    const size_t cw = plan->out_w < PILOT_SIDE ? plan->out_w : PILOT_SIDE;
    const size_t ch = plan->out_h < PILOT_SIDE ? plan->out_h : PILOT_SIDE;
    const int n = cli_pilot_crops(plan->out_w, plan->out_h, cw, ch, x0, y0);
    const double pixels = (double)n * (2.0 * (double)(cw * ch) + 1.0);
    return pixels * plan->work->pixel_ms / (double)plan->work->nmethods > PILOT_MAX_MS;
}

static void print_duration(FILE *f, double ms)
{
    char text[64];
    cli_format_duration(ms, text, sizeof text);
    fputs(text, f);
}

void cli_print_warp_plan(FILE *f, wt_context *ctx, const wt_texture *tex,
                         const cli_warp_plan *plan)
{
    const wt_warp_params *params = plan->params;
    const double *h = plan->map->h;
    const size_t total = plan->out_w * plan->out_h;
    cli_footprint fp;
    cli_pilot pilot;
    int c;
    wt_status st;

    fprintf(f, "wavetex: warp: resolved warp:\n");
    fprintf(f, "  mapping: %s", plan->mapping);
    if (plan->origin != NULL)
        fprintf(f, "; origin %s", plan->origin);
    fprintf(f, "\n");
    fprintf(f, "  homography: %.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", h[0], h[1], h[2],
            h[3], h[4], h[5], h[6], h[7], h[8]);
    fprintf(f, "  input: %s, %zux%zu, %d channel%s; levels %d, wrap %s\n", plan->in, plan->in_w,
            plan->in_h, plan->channels, plan->channels == 1 ? "" : "s", plan->levels,
            plan->wrap);
    fprintf(f, "  filter: %s", wt_prefilter_name(plan->filter->kind));
    if (plan->filter->kind == WT_FILTER_GAUSSIAN)
        fprintf(f, ", sigma %g", plan->filter->sigma);
    fprintf(f, ", radius %g\n", plan->filter->radius);
    fprintf(f, "  output: %zux%zu, method %s", plan->out_w, plan->out_h,
            cli_method_names[params->method]);
    if (params->method == WT_METHOD_WAVELET || params->method == WT_METHOD_INTERP)
        fprintf(f, ", tol %g", params->tol);
    if (params->method == WT_METHOD_INTERP)
        fprintf(f, ", model %s", params->model == WT_MODEL_D6 ? "d6" : "texel");
    if (params->method == WT_METHOD_EWA)
        fprintf(f, ", max aniso %g", params->max_aniso);
    fprintf(f, ", background ");
    for (c = 0; c < plan->channels; ++c)
        fprintf(f, "%s%g", c ? "," : "", (double)params->background[c]);
    fprintf(f, ", horizon periods %g\n", params->horizon_periods);

    cli_footprint_range(plan->map, plan->out_w, plan->out_h, &fp);
    if (fp.beyond == fp.grid_w * fp.grid_h)
        fprintf(f, "  footprint: none, all %zux%zu sampled pixel centres are beyond the horizon\n",
                fp.grid_w, fp.grid_h);
    else
        fprintf(f,
                "  footprint: %.4g to %.4g texels per output pixel (singular values of the "
                "inverse mapping's Jacobian at %zux%zu pixel centres; %zu of them beyond the "
                "horizon)\n",
                fp.s_min, fp.s_max, fp.grid_w, fp.grid_h, fp.beyond);

    if (plan->work && (cli_work_over(plan->work) || pilot_costly(plan))) {
        /* Past the limit, or pixels so costly that the pilot below would
         * take seconds: the work bound's estimate, not a longer pilot. */
        char why[512];
        cli_work_describe(plan->work, why, sizeof why);
        fprintf(f, "  backend: %s; threads %d\n", plan->backend, plan->work->threads);
        if (cli_work_over(plan->work))
            fprintf(f, "  estimate: %s: the warp needs --force\n", why);
        else
            fprintf(f, "  estimate: %s (the work bound's: a longer pilot would take more than "
                       "%.0f s)\n", why, PILOT_MAX_MS / 1e3);
        return;
    }
    if (plan->work) {
        char why[512];
        cli_work_describe(plan->work, why, sizeof why);
        fprintf(f, "  work bound: %s\n", why);
    }
    /* The pilot runs before the backend line, which gives the threads it used. */
    st = cli_warp_pilot(ctx, tex, plan->map, plan->filter, plan->out_w, plan->out_h, params,
                        &pilot);
    fprintf(f, "  backend: %s; threads %d\n", plan->backend,
            st == WT_OK ? pilot.threads : cli_thread_count(params->threads));
    if (st != WT_OK) {
        fprintf(f, "  estimate: unavailable (the pilot warp failed: %s (%s))\n",
                wt_status_string(st), wt_status_name(st));
    } else {
        fprintf(f, "  estimate: ");
        print_duration(f, pilot.call_ms + pilot.pixel_ms * (double)total);
        fprintf(f,
                " for %zu pixel%s (%.3g ms per call and %.3g ms per pixel, from %zu pilot "
                "pixel%s in %d crop%s)\n",
                total, total == 1 ? "" : "s", pilot.call_ms, pilot.pixel_ms, pilot.pixels,
                pilot.pixels == 1 ? "" : "s", pilot.crops, pilot.crops == 1 ? "" : "s");
    }
}
