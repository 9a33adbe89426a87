/* Shared pieces of the wavetex command-line tool: exit codes, messages,
 * strict option parsing, image helpers, progress bar, synthetic images. */
#ifndef WAVETEX_CLI_H
#define WAVETEX_CLI_H

#include "image_io.h"
#include "wavetex.h"

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* Exit status, documented in `wavetex --help`. */
#define CLI_EXIT_OK 0
#define CLI_EXIT_FAILURE 1 /* runtime: I/O, OpenCL device, bad image data */
#define CLI_EXIT_USAGE 2   /* unknown option, bad number, missing argument */

/* A macro's value as a string literal, for help texts. */
#define CLI_STR_(x) #x
#define CLI_XSTR(x) CLI_STR_(x)

#if defined(__GNUC__)
#define CLI_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define CLI_PRINTF(a, b)
#endif

/* ---- Messages (cli/options.c). Every message reads "wavetex: CMD: ...". */
void cli_set_command(const char *name); /* NULL: messages read "wavetex: ..." */
const char *cli_command(void);
void cli_error(const char *fmt, ...) CLI_PRINTF(1, 2);
/* Prints the message and the --help hint; returns CLI_EXIT_USAGE. */
int cli_usage_error(const char *fmt, ...) CLI_PRINTF(1, 2);
/* "WHAT: <status message> (NAME)[: <context detail>]"; returns CLI_EXIT_FAILURE. */
int cli_status_error(const wt_context *ctx, wt_status st, const char *fmt, ...)
    CLI_PRINTF(3, 4);
int cli_status_verror(const wt_context *ctx, wt_status st, const char *fmt, va_list ap)
    CLI_PRINTF(3, 0);
/* "<status message> (NAME)[: <context detail>]" on stderr, no newline. */
void cli_print_status(const wt_context *ctx, wt_status st);

/* ---- Strict parsing: the whole text must be the number, in [min, max].
 * On failure print a usage message naming `option` and return -1. */
int cli_parse_long(const char *option, const char *text, long min, long max, long *out);
int cli_parse_double(const char *option, const char *text, double min, double max,
                     double *out);
/* One of `choices` (NULL-terminated); *out = its index. */
int cli_parse_choice(const char *option, const char *text, const char *const *choices,
                     int *out);
/* A number in (0, max] (max_inclusive) or (0, max). */
int cli_parse_positive(const char *option, const char *text, double max, int max_inclusive,
                       double *out);
/* 1 to `capacity` comma-separated numbers, each in [min, max]; *count = how many.
 * Messages name value i as names[i] (capacity entries) or, names NULL, "value i+1". */
int cli_parse_double_list(const char *option, const char *text, double min, double max,
                          const char *const *names, double *out, int capacity, int *count);
/* "WIDTHxHEIGHT", each side 1 .. WT_MAX_SIDE, at most WT_MAX_PIXELS pixels. */
int cli_parse_size(const char *option, const char *text, size_t *width, size_t *height);

/* getopt_long reported '?' or ':' (opterr = 0, optstring starting with ':'):
 * print which option was unknown or lacks its argument; CLI_EXIT_USAGE. */
struct option;
int cli_getopt_error(int c, char **argv, const struct option *longopts);

/* ---- Backend choice, the same for every command (cli/backend.c).
 * --backend not given: OpenCL when a device exists, else the C path with a
 * note on stderr. --backend opencl: a device failure is an error (exit 1).
 * --backend cpu: OpenCL is never touched. --fallback-cpu: a device failure,
 * when opening it or during the work, is a note and the work runs on the C
 * path. WAVETEX_DEVICE picks the device. */
typedef struct cli_backend {
    int requested;          /* -1: --backend not given, else a wt_backend */
    int fallback_cpu;       /* --fallback-cpu */
    wt_backend backend;     /* where the work runs (after cli_backend_resolve) */
    int have_device;        /* the device was opened: `device` is valid */
    int device_failed;      /* cli_backend_retry moved the work to the CPU */
    int host_over_cpu_device; /* set by the command: unasked, a CPU device is left
                                 for the C path (warp: measured as fast or faster
                                 on the same cores, docs/cli.md) */
    int chose_host;         /* the rule above sent the work to the C path */
    wt_device_info device;
    /* The set-up tried first in a child process (cli/device_probe.c): what
     * the command will build (CLI_PROBE_* bits, 0: no child), for images of
     * probe_channels channels and the warp's merge precision and interp
     * device; probe_failure says why the child died ("" when it did not). */
    unsigned probe;
    int probe_channels;
    wt_precision probe_merge_precision;
    wt_interp_device probe_interp_device;
    char probe_failure[768];
} cli_backend;

/* What the child of cli_device_probe sets up: the device always, then
 * the programs of the transforms (float, double), of the interp method's
 * device part and of the wavelet method's merge. */
#define CLI_PROBE_OPEN 1u
#define CLI_PROBE_DWT_FLOAT 2u
#define CLI_PROBE_DWT_DOUBLE 4u
#define CLI_PROBE_INTERP 8u
#define CLI_PROBE_MERGE 16u
/* Opens the device and builds b->probe's programs in a child process; 0
 * when the child ended normally (its statuses are the command's to meet
 * again), -1 when it was killed by a signal or could not be started, with
 * b->probe_failure saying so. */
int cli_device_probe(cli_backend *b);

void cli_backend_init(cli_backend *b);
/* cli_backend_init, then --backend and --fallback-cpu as parsed
 * (cli/option_table.h). */
struct cli_opts;
void cli_backend_from_options(cli_backend *b, const struct cli_opts *o);
/* Applies the rule, opening the device unless --backend cpu, and prints the
 * note when the work goes to the C path. `needs_fp64`: the work is in double,
 * so a device without fp64 sends an unasked backend to the C path. Returns
 * CLI_EXIT_OK or CLI_EXIT_FAILURE (message printed). */
int cli_backend_resolve(cli_backend *b, wt_context *ctx, int needs_fp64);
/* The rule without printing (for info): WT_OK with b->backend set and
 * *why_cpu the status that sent the work to the C path (WT_OK: none, or
 * --backend cpu), or the failure that the rule makes an error. */
wt_status cli_backend_choose(cli_backend *b, wt_context *ctx, int needs_fp64,
                             wt_status *why_cpu);
/* 1 when `st`, returned by work on the OpenCL backend, is a device failure
 * and --fallback-cpu was given: prints a note and sets b->backend to the CPU;
 * the caller then redoes the work. 0 otherwise (also for WT_OK). */
int cli_backend_retry(cli_backend *b, const wt_context *ctx, wt_status st);
/* cli_status_error, plus a hint at --backend cpu and --fallback-cpu when a
 * device failure stopped work on the OpenCL backend. CLI_EXIT_FAILURE. */
int cli_backend_error(const cli_backend *b, const wt_context *ctx, wt_status st,
                      const char *fmt, ...) CLI_PRINTF(4, 5);
/* Where work in double can run: OpenCL only on a device with fp64. */
wt_backend cli_backend_double(const cli_backend *b);
/* The line after a device error: "Use '--backend cpu' ... '--fallback-cpu' ...". */
void cli_backend_hint(void);
/* WT_ERR_NO_OPENCL, DEVICE_NOT_FOUND, NO_FP64, CL_BUILD, CL_RESOURCES, CL. */
int cli_device_status(wt_status st);
const char *cli_backend_name(wt_backend backend); /* "cpu", "opencl" */
/* "cpu", "opencl, device [I] NAME (PLATFORM)", or after cli_backend_retry
 * "cpu (the OpenCL device failed; --fallback-cpu)". */
void cli_backend_describe(const cli_backend *b, char *buf, size_t cap);

/* ---- Images (cli/images.c). Each prints its own error and returns an exit
 * status (0 when fine). */
/* The largest input a command reads (cli/image_size.c): --max-pixels, else
 * WAVETEX_MAX_PIXELS, else WTIO_DEFAULT_MAX_PIXELS. CLI_EXIT_USAGE after a
 * message naming the variable when it is not an integer in range. */
int cli_input_limit(const struct cli_opts *o, wtio_limit *limit);
/* wtio_read under `limit`. */
int cli_read_image(const char *path, const wtio_limit *limit, wtio_image *img);
/* Rejects channel counts outside 1..4 (the library's range). */
int cli_check_channels(const char *path, const wtio_image *img);
/* Rejects NaN/infinity, naming the first bad pixel (x, y, channel). */
int cli_check_finite(const char *path, const wtio_image *img);
/* Usage error when `out` names the same file as `in` (it would be replaced;
 * in may be NULL), then cli_check_target. */
int cli_check_out_path(const char *in, const char *out);
/* Whether a and b name one file through any alias (links, "./", "..",
 * hard links): the same device and inode where both exist, else the same
 * name once links and directories are resolved. */
int cli_same_file(const char *a, const char *b);
/* Before any work: no two of the n files a command reads or writes
 * (names[i], NULL when not given, called labels[i] in the message) are one
 * file; a usage error naming both otherwise. */
int cli_check_distinct_files(const char *const names[], const char *const labels[], int n);
/* OUT writable, before any work (wtio_check_target): exit 1 with its
 * message otherwise. */
int cli_check_target(const char *out);
/* The two operands IN OUT left after option parsing (argv[optind..]);
 * a usage error when there are fewer or more. */
int cli_take_in_out(int argc, char **argv, const char **in, const char **out);
/* A usage error unless some image format writes OUT's extension. */
int cli_check_output_format(const char *out);
/* A usage error when --levels exceeds what the decomposed period allows: the
 * w x h image, or its 2w x 2h extension for the mirror wrap. */
int cli_check_texture_levels(size_t w, size_t h, int wrap, long levels_opt);
/* Usage error when OUT's format cannot hold `channels` (PFM: 1 or 3). */
int cli_check_output_channels(const char *out, int channels);
int cli_write_image(const char *path, const float *pixels, int width, int height,
                    int channels);
/* mkdir -p. */
int cli_make_dirs(const char *path);

/* ---- Pixels as files hold them (cli/pixels.c). The library filters numbers;
 * the warp command first turns a file's values into linear light with
 * premultiplied (associated) alpha, so that the filter averages light and
 * a transparent texel's colour weighs nothing, and turns the result back
 * into the output format's convention. */
typedef enum cli_colorspace {
    CLI_CS_AUTO = 0,   /* sRGB for 8/16-bit files tagged sRGB or untagged; float: linear */
    CLI_CS_LINEAR = 1, /* the values as they are */
    CLI_CS_SRGB = 2    /* sRGB-encoded, whatever the file says */
} cli_colorspace;

typedef struct cli_pixel_opts {
    int premultiply;            /* 0 with --no-premultiply */
    cli_colorspace colorspace;  /* --colorspace */
    wtio_type type;             /* --type; AUTO: the input's, where the format holds it */
} cli_pixel_opts;

/* What decoding did, so that the output is encoded back the same way. */
typedef struct cli_pixel_state {
    int decoded;                /* colour channels were turned into linear light */
    double gamma;               /* > 0: by v^gamma (a "GammaCorrected" file); else sRGB */
    int rec709;                 /* 1: by BT.709's transfer (a "Rec709" file) */
    char space[64];             /* the input's space as reported ("sRGB", "linear", ...) */
    int alpha_channel;          /* -1: none */
    int premultiplied;          /* colour holds alpha times colour while filtering */
    int associated_on_read;     /* the file's alpha was unassociated and was associated */
    wtio_type in_type;
} cli_pixel_state;

/* The defaults, then --no-premultiply, --colorspace and --type as parsed. */
void cli_pixel_opts_from_options(cli_pixel_opts *p, const struct cli_opts *o);
/* Usage error when --type names a type OUT's format does not hold. */
int cli_pixels_check_output(const char *out, const cli_pixel_opts *o);
/* Into linear light and premultiplied alpha, in place; an exit status (1
 * with a message naming a colour space wavetex does not convert). */
int cli_pixels_decode(const char *path, wtio_image *img, const cli_pixel_opts *o,
                      cli_pixel_state *s);
/* A note before OUT is written where its format drops what the image has
 * (a GIF of 4 channels: OpenImageIO writes it opaque, its colours a
 * palette of at most 256). */
void cli_pixels_note_format(const char *out, int channels);
/* Encodes `pixels` (changed in place) into OUT's convention and writes it
 * with the input's metadata and `description`; an exit status. */
int cli_pixels_write(const char *out, float *pixels, int width, int height, int channels,
                     const wtio_image *in, const cli_pixel_opts *o, const cli_pixel_state *s,
                     const char *description);
/* The output type and a line for the report: "colour sRGB, filtered in linear
 * light; alpha channel 3, premultiplied; written uint8". */
wtio_type cli_pixels_output_type(const char *out, const cli_pixel_opts *o,
                                 const cli_pixel_state *s);
void cli_pixels_describe(const char *out, const cli_pixel_opts *o, const cli_pixel_state *s,
                         char *buf, size_t cap);

/* ---- Levels: the rule, for messages. */
#define CLI_LEVEL_RULE \
    "a level is taken along an axis while its size is even and >= 6; a 2-D " \
    "transform takes the smaller count of the two axes"
/* A texture's decomposition (wt_texture_levels_max): any size has levels. */
#define CLI_TEXTURE_LEVEL_RULE \
    "a level halves each side of the period, rounding up, while it is >= 6 (an odd " \
    "side keeps its length); the 2-D count is the smaller of the two axes"

/* ---- Progress bar on stderr, shown only when stderr is a terminal (cli/progress.c). */
void cli_progress_begin(const char *label, int total);
void cli_progress_step(int done);
void cli_progress_end(void);

/* ---- Synthetic images (cli/synth.c). */
typedef struct cli_rng {
    uint64_t state;
} cli_rng;
void cli_rng_seed(cli_rng *rng, uint64_t seed);
double cli_rng_uniform(cli_rng *rng); /* [0, 1) */
/* The demo scene: width x height RGB in [0, 1], deterministic. */
void cli_demo_scene(float *rgb, size_t width, size_t height);
/* A side x side RGB checkerboard of cells x cells squares (cells even: it tiles
 * periodically); each square a seeded colour, light and dark squares
 * alternating. Deterministic for a seed. */
void cli_checker_texture(float *rgb, size_t side, size_t cells, uint64_t seed);

/* ---- Resampling helpers shared by warp and bench warp (cli/cmd_warp.c). */
/* "wavelet", "direct", "direct-d6", ..., NULL: indexed by wt_method
 * (cli/option_table.c: --method's choices). */
extern const char *const cli_method_names[];
/* params.progress for wt_warp: draws cli/progress.c's bar in output rows.
 * user points to a cli_warp_bar from cli_warp_bar_begin(); end the bar with
 * cli_progress_end(). */
typedef struct cli_warp_bar {
    int rows, last;
} cli_warp_bar;
void cli_warp_bar_begin(cli_warp_bar *bar, const char *label, size_t rows);
void cli_warp_progress(void *user, double fraction);
/* The per-pixel counts and time split of one wt_warp call, lines indented by
 * `indent`: quadtree patches, filter coefficients, merge pairs and the
 * build/merge split for the wavelet method, texels for the direct ones. */
void cli_print_warp_stats(const char *indent, wt_method method, const wt_warp_stats *s);
/* --perspective's "u,v x,y" pairs (four), or ImageMagick's 16 comma-separated
 * numbers "u1,v1,x1,y1,...", into src[8] and dst[8]; -1 after a usage message. */
int cli_parse_perspective(const char *text, double src[8], double dst[8]);

/* ---- warp's common transforms (cli/transform.c). Parsed during option
 * parsing, so that their syntax is checked before IN is read; composed into
 * the homography once the input and output sizes are known. */
typedef enum cli_transform_kind {
    CLI_TRANSFORM_ROTATE,    /* --rotate DEG: clockwise on screen (y points down) */
    CLI_TRANSFORM_SCALE,     /* --scale S | SXxSY: S > 1 magnifies */
    CLI_TRANSFORM_TRANSLATE, /* --translate X,Y: output pixels */
    CLI_TRANSFORM_AFFINE     /* --affine a,b,c,d,e,f: X = a u + b v + c, Y = d u + e v + f */
} cli_transform_kind;
#define CLI_MAX_TRANSFORMS 64
typedef struct cli_transform {
    cli_transform_kind kind;
    const char *text; /* the argument as given (argv's storage), for messages */
    double m[6];      /* the affine map's two rows */
} cli_transform;
typedef struct cli_transforms {
    int count;
    cli_transform op[CLI_MAX_TRANSFORMS];
} cli_transforms;
/* Parses one option's argument and appends it; -1 after a usage message. */
int cli_transform_add(cli_transforms *t, cli_transform_kind kind, const char *text);
/* The homography of the list: M = A_n ... A_1 (the first given acts first);
 * about the centres H = T(out_w/2, out_h/2) M T(-w/2, -h/2), or with
 * origin_corner H = M. */
void cli_transform_homography(const cli_transforms *t, int origin_corner, size_t w, size_t h,
                              size_t out_w, size_t out_h, double hom[9]);
/* "--rotate 30 --translate 5,0": the list as given, for messages. */
void cli_transform_describe(const cli_transforms *t, char *buf, size_t cap);
const char *cli_transform_option(cli_transform_kind kind); /* "--rotate", ... */

/* ---- warp's resolved-warp summary, for --verbose and --dry-run
 * (cli/warp_summary.c): what will run, before it runs. */
typedef struct cli_warp_plan {
    const char *in;           /* IN, as given */
    size_t in_w, in_h, out_w, out_h;
    int channels, levels;     /* levels: as the input line of the report */
    const char *wrap;         /* its name */
    const char *mapping;      /* how H was given: "--homography", the transforms, ... */
    const char *origin;       /* the transforms' --origin; NULL without them */
    const wt_mapping *map;
    const wt_prefilter *filter;
    const wt_warp_params *params; /* with the run's method and backend */
    const char *backend;      /* cli_backend_describe's text */
    const struct cli_work *work; /* the work bound's result; NULL: none (--force) */
} cli_warp_plan;
/* The footprint range over a grid of at most 64x64 pixel centres: the
 * singular values of the inverse mapping's Jacobian (texels per output pixel)
 * where W > 0; `beyond` counts the sampled centres beyond the horizon. */
typedef struct cli_footprint {
    size_t grid_w, grid_h, beyond;
    double s_min, s_max; /* smallest and largest singular value (0 when none) */
} cli_footprint;
void cli_footprint_range(const wt_mapping *map, size_t out_w, size_t out_h, cli_footprint *fp);
/* Times the warp on up to 4 crops of 16x16 output pixels at spread positions
 * (each its own wt_warp through T(-x0, -y0) H, so it sees the same pixels),
 * after one untimed pass over them (what the warp caches: the texture's
 * pyramid levels, device programs). A warp of N pixels is then estimated at
 * call_ms + N pixel_ms. */
typedef struct cli_pilot {
    int crops, threads; /* threads: what the warp used */
    size_t pixels;      /* pixels timed */
    double call_ms;     /* a call's own cost: a 1x1 warp at each crop's corner */
    double pixel_ms;    /* the crops' time beyond it, per pixel */
} cli_pilot;
/* Where a pilot's crops of cw x ch pixels sit: up to CLI_PILOT_CROPS, one
 * in each eighth of the rows and of the columns, the overlapping ones
 * dropped; returns how many. */
#define CLI_PILOT_CROPS 8
int cli_pilot_crops(size_t out_w, size_t out_h, size_t cw, size_t ch, size_t x0[CLI_PILOT_CROPS],
                    size_t y0[CLI_PILOT_CROPS]);
/* The mapping of the crop whose pixel (0, 0) is the output's (x0, y0). */
wt_status cli_crop_mapping(wt_context *ctx, const wt_mapping *map, size_t x0, size_t y0,
                           wt_mapping *crop);
wt_status cli_warp_pilot(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                         const wt_prefilter *filter, size_t out_w, size_t out_h,
                         const wt_warp_params *params, cli_pilot *pilot);
/* Prints the summary to f, the pilot included: a first line
 * "wavetex: warp: resolved warp:", then lines indented by two spaces. */
void cli_print_warp_plan(FILE *f, wt_context *ctx, const wt_texture *tex,
                         const cli_warp_plan *plan);

/* bench trade (cli/cmd_bench_trade.c): argv[0] is "trade". */
int cli_bench_trade(int argc, char **argv);
void cmd_bench_trade_help(FILE *f);

/* The work bound (cli/work_bound.c): a pilot in a child process times
 * crops of the output's pixels at up to 8 places, for each of `methods`
 * (at most 2), on the C path with one thread, in the child's CPU time, and
 * is stopped as soon as they put the warp past limit_ms. Returns 1 with *w
 * filled (complete, or stopped), 0 when there is no estimate (no child, or
 * its warp failed: the warp itself then says why). */
struct cli_work {
    double limit_ms;
    double estimate_ms;   /* the warp on `threads` threads */
    double pixel_ms;      /* per pixel, all methods, one thread */
    size_t total;         /* the output's pixels */
    size_t timed;         /* pilot pixels timed */
    int planned, places;  /* places planned and timed (x methods; a running one included) */
    int threads, nmethods, complete, stopped;
    int partial;          /* ended at its CPU budget, under the limit by the places timed */
    int lower;            /* stopped while a place ran: estimate_ms is a lower bound */
    double pilot_ms;      /* the pilot's CPU time */
};
typedef struct cli_work cli_work;
int cli_work_bound(wt_context *ctx, const wt_texture *tex, const wt_mapping *map,
                   const wt_prefilter *filter, size_t out_w, size_t out_h,
                   const wt_warp_params *params, const int *methods, int nmethods, int threads,
                   double limit_ms, cli_work *w);
/* Whether the warp is past the limit: the pilot was stopped, or its
 * estimate passes it. */
int cli_work_over(const cli_work *w);
/* "about 13 h 2 min for 262144 pixels on 2 threads (...)" */
void cli_work_describe(const cli_work *w, char *buf, size_t len);
/* The warp's time limit without --force, in minutes (--help says it from
 * CLI_WORK_LIMIT_TEXT) and in milliseconds. */
#define CLI_WORK_LIMIT_MIN 10
#define CLI_WORK_LIMIT_TEXT CLI_XSTR(CLI_WORK_LIMIT_MIN) " minutes"
#define CLI_WORK_LIMIT_MS (CLI_WORK_LIMIT_MIN * 60e3)
/* The limit in force: CLI_WORK_LIMIT_MS, or WAVETEX_WORK_LIMIT seconds;
 * -1 after a usage message naming a bad WAVETEX_WORK_LIMIT. */
int cli_work_limit(double *limit_ms);
/* The threads a warp uses, by the library's rule (0: every online core). */
int cli_thread_count(int requested);

/* ---- Environment. */
/* The variable `name` by the rule of every wavetex environment variable
 * (docs/cli.md, "Environment"): its value less leading and trailing white
 * space (in buf, of cap bytes); NULL when unset or nothing is left. */
const char *cli_env(const char *name, char *buf, size_t cap);

/* ---- Time. */
double cli_now_ms(void); /* CLOCK_MONOTONIC */
/* "0.562 ms", "3.2 s", "3 min 20 s", "13 h 2 min", "4.2 days" */
void cli_format_duration(double ms, char *buf, size_t len);

/* ---- Commands: argv[0] is the command name. */
int cmd_info(int argc, char **argv);
int cmd_dwt(int argc, char **argv);
int cmd_compress(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_demo(int argc, char **argv);
int cmd_warp(int argc, char **argv);

void cmd_info_help(FILE *f);
void cmd_dwt_help(FILE *f);
void cmd_compress_help(FILE *f);
void cmd_bench_help(FILE *f);
void cmd_demo_help(FILE *f);
void cmd_warp_help(FILE *f);

/* --threads and --tile bounds, as wt_warp_params takes them (threads 0 =
 * every core; tile 0 = the library's 1024). */
#define CLI_MAX_THREADS 256
#define CLI_DEFAULT_TILE 1024
#define CLI_MAX_TILE 1048576

#endif
