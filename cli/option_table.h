/* The CLI's options, one table for every command (cli/option_table.c): each
 * row is one option of one or more commands, with what --help says of it,
 * how its argument is parsed and which commands take it. The generic parser
 * (cli/option_parse.c) builds getopt_long's array from it, parses each
 * argument as it comes and hands the command a cli_opts; --help prints its
 * rows from it; docs/cli.md's option reference is that --help's output
 * (scripts/cli_options_doc.sh). */
#ifndef WAVETEX_CLI_OPTION_TABLE_H
#define WAVETEX_CLI_OPTION_TABLE_H

#include "cli.h"

#include <stdio.h>

/* The commands, as bits of a row's `commands`. */
enum {
    CLI_CMD_INFO = 1u << 0,
    CLI_CMD_DWT = 1u << 1,
    CLI_CMD_COMPRESS = 1u << 2,
    CLI_CMD_WARP = 1u << 3,
    CLI_CMD_BENCH_DWT = 1u << 4,
    CLI_CMD_BENCH_WARP = 1u << 5,
    CLI_CMD_BENCH_TRADE = 1u << 6,
    CLI_CMD_DEMO = 1u << 7,
    CLI_CMD_ALL_BACKEND = CLI_CMD_INFO | CLI_CMD_DWT | CLI_CMD_COMPRESS | CLI_CMD_WARP |
                          CLI_CMD_BENCH_DWT | CLI_CMD_BENCH_WARP | CLI_CMD_DEMO
};

/* The rows. Their order is getopt_long's order for every command, which
 * shows where an abbreviation is ambiguous ("it could be --size, --sigma,
 * ..."): a command's options keep the order they always had. An option
 * whose meaning, bounds or help differs between commands (--size, --levels,
 * --tol, ...) has a row per command, named after it. */
typedef enum cli_opt {
    /* warp, before --threads */
    CLI_O_WARP_HOMOGRAPHY,
    CLI_O_WARP_PERSPECTIVE,
    CLI_O_WARP_SIZE,
    CLI_O_WARP_FILTER,
    CLI_O_WARP_SIGMA,
    CLI_O_WARP_RADIUS,
    CLI_O_WARP_METHOD,
    CLI_O_WARP_TOL,
    CLI_O_WARP_KEEP,
    CLI_O_WARP_LEVELS,
    CLI_O_WARP_WRAP,
    CLI_O_WARP_BACKGROUND,
    CLI_O_WARP_BORDER,
    CLI_O_WARP_HORIZON,
    CLI_O_WARP_MAX_ANISO,
    CLI_O_WARP_COMPARE,
    CLI_O_WARP_STATS,
    CLI_O_WARP_REFINE_TOL,
    CLI_O_WARP_PATCH_LEVELS,
    CLI_O_WARP_FILTER_THRESHOLD,
    CLI_O_WARP_MAX_DEPTH,
    /* bench warp, before --threads */
    CLI_O_BWARP_METHOD,
    CLI_O_BWARP_SCENE,
    CLI_O_BWARP_SCALE,
    CLI_O_BWARP_SIZE,
    CLI_O_BWARP_TEXTURE,
    CLI_O_BWARP_TOL,
    CLI_O_BWARP_HORIZON,
    /* warp and bench warp */
    CLI_O_THREADS,
    CLI_O_TILE,
    /* warp, after --tile */
    CLI_O_WARP_MERGE_PRECISION,
    CLI_O_WARP_INTERP_DEVICE,
    CLI_O_WARP_ANISO_LEVELS,
    CLI_O_WARP_SHEAR,
    CLI_O_WARP_ALPHA,
    CLI_O_WARP_DETAIL_TOL,
    CLI_O_WARP_MODEL,
    CLI_O_WARP_ERROR_MAP,
    CLI_O_WARP_ROTATE, /* the four transforms: in cli_transform_kind's order */
    CLI_O_WARP_SCALE,
    CLI_O_WARP_TRANSLATE,
    CLI_O_WARP_AFFINE,
    CLI_O_WARP_ORIGIN,
    CLI_O_WARP_VERBOSE,
    CLI_O_WARP_DRY_RUN,
    CLI_O_WARP_FORCE,
    /* bench warp, after --tile */
    CLI_O_BWARP_ANISO,
    CLI_O_BWARP_ANGLE,
    /* dwt */
    CLI_O_DWT_LEVELS,
    CLI_O_DWT_INVERSE,
    CLI_O_DWT_PRECISION,
    /* compress */
    CLI_O_COMPRESS_KEEP,
    CLI_O_COMPRESS_THRESHOLD,
    CLI_O_COMPRESS_LEVELS,
    CLI_O_COMPRESS_WRAP,
    /* demo */
    CLI_O_DEMO_OUT,
    CLI_O_DEMO_SIZE,
    CLI_O_DEMO_WARP_SIZE,
    /* bench dwt */
    CLI_O_BDWT_SIZE,
    CLI_O_BDWT_PRECISION,
    CLI_O_BDWT_RUNS,
    CLI_O_BDWT_LEVELS,
    /* bench trade */
    CLI_O_TRADE_TEXTURE,
    CLI_O_TRADE_SCENE,
    CLI_O_TRADE_PERSPECTIVE,
    CLI_O_TRADE_HOMOGRAPHY,
    CLI_O_TRADE_SIZE,
    CLI_O_TRADE_FILTER,
    CLI_O_TRADE_RUNS,
    CLI_O_TRADE_THREADS,
    CLI_O_TRADE_CSV,
    CLI_O_TRADE_CACHE,
    CLI_O_TRADE_NO_CACHE,
    CLI_O_TRADE_QUICK,
    CLI_O_TRADE_NO_PEERS,
    CLI_O_TRADE_PLOT,
    CLI_O_TRADE_CROPS,
    CLI_O_TRADE_METHODS,
    CLI_O_TRADE_TOLS,
    /* every command but bench trade (cli/backend.c) */
    CLI_O_BACKEND,
    CLI_O_FALLBACK_CPU,
    /* warp's pixel conventions (cli/pixels.c) */
    CLI_O_NO_PREMULTIPLY,
    CLI_O_COLORSPACE,
    CLI_O_TYPE,
    /* every command that reads an image (cli/image_size.c) */
    CLI_O_MAX_PIXELS,
    /* every command */
    CLI_O_HELP,
    /* lines of --help that are no option */
    CLI_O_NOTE_TRANSFORMS,   /* warp's "TRANSFORM..." */
    CLI_O_NOTE_FALLBACK_WARP, /* warp's addendum to --fallback-cpu */
    CLI_O_COUNT
} cli_opt;

/* Ends a list of rows for cli_options_help. */
#define CLI_O_END CLI_O_COUNT

typedef enum cli_opt_kind {
    CLI_KIND_NOTE = 0,  /* help text only, no option */
    CLI_KIND_FLAG,      /* no argument */
    CLI_KIND_HELP,      /* -h, --help: prints the page, exit 0 */
    CLI_KIND_LONG,      /* an integer in [min, max] (value.l) */
    CLI_KIND_DOUBLE,    /* a number in [min, max] (value.d) */
    CLI_KIND_POSITIVE,  /* a number in (0, max] with max_inclusive, else (0, max) (value.d) */
    CLI_KIND_CHOICE,    /* one of `choices` (value.choice: its index) */
    CLI_KIND_LIST,      /* 1 to `capacity` comma-separated numbers in [min, max], named
                           by `choices` or NULL (value.list, value.count) */
    CLI_KIND_SIZE,      /* WIDTHxHEIGHT (value.w, value.h) */
    CLI_KIND_STRING,    /* any text, a path (value.arg) */
    CLI_KIND_CUSTOM     /* `parse` */
} cli_opt_kind;

/* What one option's arguments came to; the last given wins. */
#define CLI_OPT_LIST_MAX 16
typedef struct cli_opt_value {
    int given;              /* how many times */
    const char *arg;        /* the last argument, as given (argv's storage) */
    long l;
    double d;
    int choice;
    size_t w, h;
    int count;
    double list[CLI_OPT_LIST_MAX]; /* also --perspective: src[8], then dst[8] */
} cli_opt_value;

/* A command's parsed options, indexed by cli_opt. */
typedef struct cli_opts {
    cli_opt_value v[CLI_O_COUNT];
    cli_transforms transforms; /* warp's --rotate, --scale, ... in the order given */
} cli_opts;

/* A custom parser: 0, or -1 after a usage message. `option` is "--name". */
typedef int (*cli_opt_parse_fn)(const char *option, const char *arg, cli_opt_value *v,
                                cli_opts *all);

/* The most "%g" a row's help text holds (see help_values). */
#define CLI_HELP_VALUES_MAX 8

typedef struct cli_opt_row {
    const char *name;           /* without "--"; NULL for a note */
    const char *metavar;        /* the argument in --help; NULL: the option takes none */
    cli_opt_kind kind;
    double min, max;            /* LONG, DOUBLE, LIST: [min, max]; POSITIVE: the max */
    int max_inclusive;          /* POSITIVE */
    int capacity;               /* LIST */
    const char *const *choices; /* CHOICE: NULL-terminated; LIST: a name per value, or NULL */
    cli_opt_parse_fn parse;     /* CUSTOM */
    const char *label;          /* --help's left column, when not "--name METAVAR" */
    /* --help's text, lines separated by '\n'; each "%g" is the next of the
     * values help_values gives (library defaults, read when printed). */
    const char *help;
    void (*help_values)(double v[CLI_HELP_VALUES_MAX]);
    unsigned commands;          /* CLI_CMD_* bits */
} cli_opt_row;

extern const cli_opt_row cli_option_rows[CLI_O_COUNT];

/* cli_options_parse's result when the command goes on. */
#define CLI_OPTS_PARSED (-1)

/* Parses argv's options for `command` (one CLI_CMD_* bit) into *o, each as
 * it comes, leaving optind at the first operand. Returns CLI_OPTS_PARSED;
 * CLI_EXIT_OK after printing help(stdout) for -h or --help; CLI_EXIT_USAGE
 * after a message (an unknown option, a bad value: the first one given). */
int cli_options_parse(int argc, char **argv, unsigned command, void (*help)(FILE *f),
                      cli_opts *o);

/* After cli_options_parse, for a command without operands: a usage error
 * naming the first argument left, else CLI_EXIT_OK. */
int cli_options_no_operands(int argc, char **argv);

/* Prints the rows of `list` (ended by CLI_O_END) as --help shows them:
 * "  --name ARG" padded to column 22, the text's further lines indented to it. */
void cli_options_help(FILE *f, const cli_opt *list);

/* An option's value, or `dflt` when it was not given. */
long cli_opt_long(const cli_opts *o, cli_opt id, long dflt);
double cli_opt_double(const cli_opts *o, cli_opt id, double dflt);
int cli_opt_index(const cli_opts *o, cli_opt id, int dflt);
const char *cli_opt_string(const cli_opts *o, cli_opt id, const char *dflt);
int cli_opt_given(const cli_opts *o, cli_opt id);
/* A CHOICE row's names (NULL-terminated). */
const char *const *cli_opt_choices(cli_opt id);

#endif
