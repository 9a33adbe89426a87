/* wavetex bench dwt: times the full forward 2-D decomposition. */
#include "cli.h"

#include <getopt.h>
#include <stdlib.h>
#include <string.h>

void cmd_bench_help(FILE *f)
{
    fprintf(f,
            "Usage: wavetex bench dwt --size N [--backend cpu|opencl]\n"
            "                         [--precision float|double] [--runs R] [--levels L]\n"
            "\n"
            "Times wt_dwt2d forward on a seeded synthetic N x N plane (uniform noise in\n"
            "[0, 1)): one untimed warm-up run (for OpenCL it builds the kernels), then R\n"
            "timed runs, each on a fresh copy of the plane (the copy is not timed). The\n"
            "time is wall clock (CLOCK_MONOTONIC) around the call, host-to-host for\n"
            "OpenCL. Prints the levels, backend and device, each run, and last a line\n"
            "'median_ms=<number>'.\n"
            "\n"
            "Options:\n"
            "  --size N        plane side, 1 to 16384 (required)\n"
            "  --backend B     cpu (default) or opencl (device from WAVETEX_DEVICE)\n"
            "  --precision P   float (default) or double\n"
            "  --runs R        timed runs, 1 to 1000 (default 7)\n"
            "  --levels L      levels (default: as many as the size allows)\n"
            "  -h, --help      show this help and exit\n"
            "\n"
            "Exit status: 0 ok; 1 device failure; 2 usage error.\n");
}

enum { OPT_SIZE = 256, OPT_BACKEND, OPT_PRECISION, OPT_RUNS, OPT_LEVELS };

static const char *const backend_names[] = { "cpu", "opencl", NULL };
static const char *const precision_names[] = { "float", "double", NULL };

static int compare_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

static int bench_dwt(int argc, char **argv)
{
    static const struct option longopts[] = {
        { "size", required_argument, NULL, OPT_SIZE },
        { "backend", required_argument, NULL, OPT_BACKEND },
        { "precision", required_argument, NULL, OPT_PRECISION },
        { "runs", required_argument, NULL, OPT_RUNS },
        { "levels", required_argument, NULL, OPT_LEVELS },
        { "help", no_argument, NULL, 'h' },
        { NULL, 0, NULL, 0 },
    };
    long size = -1, runs = 7, levels_opt = -1;
    int backend = WT_BACKEND_CPU, precision = WT_PRECISION_FLOAT;
    int c, r, rc = CLI_EXIT_FAILURE, levels, max_levels;
    size_t n, i, elem;
    void *source = NULL, *work = NULL;
    double *times = NULL, median;
    wt_context *ctx = NULL;
    wt_device_info dev;
    wt_status st;
    cli_rng rng;

    opterr = 0;
    while ((c = getopt_long(argc, argv, ":h", longopts, NULL)) != -1) {
        switch (c) {
        case OPT_SIZE:
            if (cli_parse_long("--size", optarg, 1, 16384, &size) != 0)
                return CLI_EXIT_USAGE;
            break;
        case OPT_BACKEND:
            if (cli_parse_choice("--backend", optarg, backend_names, &backend) != 0)
                return CLI_EXIT_USAGE;
            break;
        case OPT_PRECISION:
            if (cli_parse_choice("--precision", optarg, precision_names, &precision) != 0)
                return CLI_EXIT_USAGE;
            break;
        case OPT_RUNS:
            if (cli_parse_long("--runs", optarg, 1, 1000, &runs) != 0)
                return CLI_EXIT_USAGE;
            break;
        case OPT_LEVELS:
            if (cli_parse_long("--levels", optarg, 0, WT_MAX_LEVELS, &levels_opt) != 0)
                return CLI_EXIT_USAGE;
            break;
        case 'h':
            cmd_bench_help(stdout);
            return CLI_EXIT_OK;
        default:
            return cli_getopt_error(c, argv);
        }
    }
    if (optind < argc)
        return cli_usage_error("unexpected argument '%s'", argv[optind]);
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
    if (backend == WT_BACKEND_OPENCL) {
        if ((st = wt_context_opencl(ctx)) != WT_OK || (st = wt_context_device(ctx, &dev)) != WT_OK) {
            rc = cli_status_error(ctx, st, "OpenCL backend unavailable");
            goto done;
        }
    }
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
           size, size, precision_names[precision], levels, levels == 1 ? "" : "s",
           max_levels, (int)runs, runs == 1 ? "" : "s");
    if (backend == WT_BACKEND_OPENCL)
        printf("backend: opencl, device [%d] %s (%s)\n", dev.index, dev.device_name,
               dev.platform_name);
    else
        printf("backend: cpu\n");
    fflush(stdout);

    cli_progress_begin("bench", (int)runs + 1);
    memcpy(work, source, n * elem);
    st = wt_dwt2d(ctx, (wt_backend)backend, (wt_precision)precision, WT_FORWARD, work,
                  (size_t)size, (size_t)size, levels);
    if (st != WT_OK) {
        cli_progress_end();
        rc = cli_status_error(ctx, st, "warm-up run");
        goto done;
    }
    cli_progress_step(1);
    for (r = 0; r < (int)runs; ++r) {
        double t0, t1;
        memcpy(work, source, n * elem);
        t0 = cli_now_ms();
        st = wt_dwt2d(ctx, (wt_backend)backend, (wt_precision)precision, WT_FORWARD, work,
                      (size_t)size, (size_t)size, levels);
        t1 = cli_now_ms();
        if (st != WT_OK) {
            cli_progress_end();
            rc = cli_status_error(ctx, st, "run %d", r + 1);
            goto done;
        }
        times[r] = t1 - t0;
        cli_progress_step(r + 2);
    }
    cli_progress_end();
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

int cmd_bench(int argc, char **argv)
{
    if (argc < 2)
        return cli_usage_error("missing what to benchmark (dwt)");
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        cmd_bench_help(stdout);
        return CLI_EXIT_OK;
    }
    if (strcmp(argv[1], "dwt") == 0)
        return bench_dwt(argc - 1, argv + 1);
    if (argv[1][0] == '-')
        return cli_usage_error("unknown option '%s' (expected 'dwt' first)", argv[1]);
    return cli_usage_error("unknown benchmark '%s' (expected dwt)", argv[1]);
}
