/* wavetex info: version, OpenCL platforms and devices, the device selected. */
#include "cli.h"
#include "option_table.h"

#include <stdlib.h>

static const cli_opt info_help[] = { CLI_O_BACKEND, CLI_O_FALLBACK_CPU, CLI_O_HELP,
                                     CLI_O_END };

void cmd_info_help(FILE *f)
{
    fprintf(f,
            "Usage: wavetex info [--backend cpu|opencl] [--fallback-cpu]\n"
            "\n"
            "Prints the wavetex version, every OpenCL device of every platform (index,\n"
            "type, name, platform, OpenCL version, double precision, compute units,\n"
            "global memory), the device that WAVETEX_DEVICE selects (an index in\n"
            "this list or a case-insensitive part of a device or platform name;\n"
            "default: the first CPU device, else the first device) and the backend\n"
            "the other commands use with the same --backend and --fallback-cpu: a line\n"
            "'default backend: ...' without --backend, 'backend: ...' with it.\n"
            "\n"
            "Without any OpenCL platform it says so and exits 0: the CPU path works,\n"
            "and it is the default backend.\n"
            "\n"
            "Options:\n");
    cli_options_help(f, info_help);
    fprintf(f,
            "\n"
            "Exit status: 0 ok; 1 WAVETEX_DEVICE matches no device, the device cannot\n"
            "be opened, or --backend opencl without a device (each without\n"
            "--fallback-cpu); 2 usage error.\n");
}

static void print_device(const wt_device_info *d)
{
    printf("  [%d] %-5s %s\n", d->index, d->type, d->device_name);
    printf("      platform %d: %s\n", d->platform_index, d->platform_name);
    printf("      version: %s; driver: %s\n", d->device_version, d->driver_version);
    printf("      fp64: %s; compute units: %d; global memory: %.1f MiB; max work-group: %zu\n",
           d->has_fp64 ? "yes" : "no", d->compute_units,
           (double)d->global_mem_bytes / (1024.0 * 1024.0), d->max_work_group_size);
}

int cmd_info(int argc, char **argv)
{
    cli_opts o;
    wt_device_info first[16];
    wt_device_info *infos = first;
    wt_context *ctx = NULL;
    wt_status st, why_cpu;
    const char *env;
    int count = 0, shown, i, parsed;
    cli_backend be;
    char backend_text[400];

    if ((parsed = cli_options_parse(argc, argv, CLI_CMD_INFO, cmd_info_help, &o)) !=
            CLI_OPTS_PARSED ||
        (parsed = cli_options_no_operands(argc, argv)) != CLI_EXIT_OK)
        return parsed;
    cli_backend_from_options(&be, &o);

    printf("wavetex %s (libwavetex %s)\n", WT_VERSION_STRING, wt_version_string());

    st = wt_opencl_devices(first, (int)(sizeof first / sizeof first[0]), &count);
    if (st == WT_ERR_NO_OPENCL || (st == WT_OK && count == 0)) {
        printf("OpenCL: no platform or device found; the CPU path is available "
               "(--backend cpu)\n");
        count = 0;
    } else if (st != WT_OK) {
        return cli_status_error(NULL, st, "listing OpenCL devices");
    }
    shown = count;
    if (count > (int)(sizeof first / sizeof first[0])) {
        infos = malloc((size_t)count * sizeof *infos);
        if (infos == NULL) {
            infos = first;
            shown = (int)(sizeof first / sizeof first[0]);
        } else if ((st = wt_opencl_devices(infos, count, &shown)) != WT_OK) {
            free(infos);
            return cli_status_error(NULL, st, "listing OpenCL devices");
        }
        if (shown > count)
            shown = count;
    }
    if (count > 0) {
        printf("OpenCL devices: %d\n", count);
        for (i = 0; i < shown; ++i)
            print_device(&infos[i]);
    }
    if (infos != first)
        free(infos);

    /* The same rule as the commands that compute, without their notes: the
     * answer goes to stdout. */
    env = getenv("WAVETEX_DEVICE");
    if ((st = wt_context_create(&ctx)) != WT_OK)
        return cli_status_error(NULL, st, "creating a context");
    st = cli_backend_choose(&be, ctx, 0, &why_cpu);
    if (st != WT_OK) {
        cli_status_error(ctx, st, "selecting a device (WAVETEX_DEVICE=%s)",
                         env != NULL ? env : "unset");
        cli_backend_hint();
        wt_context_free(ctx);
        return CLI_EXIT_FAILURE;
    }
    if (be.have_device)
        printf("selected: [%d] %s (%s); WAVETEX_DEVICE=%s\n", be.device.index,
               be.device.device_name, be.device.platform_name, env != NULL ? env : "unset");
    cli_backend_describe(&be, backend_text, sizeof backend_text);
    printf("%s: %s", be.requested < 0 ? "default backend" : "backend", backend_text);
    if (be.requested == WT_BACKEND_CPU)
        printf(" (--backend cpu)");
    else if (why_cpu == WT_ERR_NO_OPENCL && be.requested < 0)
        printf(" (no OpenCL device)");
    else if (why_cpu != WT_OK)
        printf(" (--fallback-cpu: %s)", wt_status_string(why_cpu));
    printf("\n");
    wt_context_free(ctx);
    return CLI_EXIT_OK;
}
