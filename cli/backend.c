/* The --backend cpu|opencl and --fallback-cpu rule, the same for every command:
 * not given: OpenCL when a device exists, else the C path with a note;
 * --backend opencl: a device failure is an error; --backend cpu: OpenCL is
 * never touched; --fallback-cpu turns a device failure (at the start or in
 * the middle of the work) into a note and the C path. */
#include "cli.h"
#include "option_table.h"

#include <stdarg.h>
#include <string.h>

void cli_backend_hint(void)
{
    fputs("Use '--backend cpu' for the C path, or '--fallback-cpu' to fall back to it "
          "when the device fails.\n",
          stderr);
}

void cli_backend_init(cli_backend *b)
{
    memset(b, 0, sizeof *b);
    b->requested = -1;
    b->backend = WT_BACKEND_CPU;
    b->probe_merge_precision = WT_PRECISION_DOUBLE;
}

void cli_backend_from_options(cli_backend *b, const cli_opts *o)
{
    cli_backend_init(b);
    /* --backend's index is the wt_backend value */
    b->requested = cli_opt_index(o, CLI_O_BACKEND, -1);
    b->fallback_cpu = cli_opt_given(o, CLI_O_FALLBACK_CPU);
}

const char *cli_backend_name(wt_backend backend)
{
    return backend == WT_BACKEND_OPENCL ? "opencl" : "cpu";
}

void cli_backend_describe(const cli_backend *b, char *buf, size_t cap)
{
    if (b->backend == WT_BACKEND_OPENCL && b->have_device)
        snprintf(buf, cap, "opencl, device [%d] %s (%s)", b->device.index,
                 b->device.device_name, b->device.platform_name);
    else if (b->chose_host)
        snprintf(buf, cap, "cpu (default: the OpenCL device [%d] %s is this machine's CPU, "
                 "where the C path is as fast; --backend opencl uses it)",
                 b->device.index, b->device.device_name);
    else if (b->device_failed)
        snprintf(buf, cap, "cpu (the OpenCL device failed; --fallback-cpu)");
    else
        snprintf(buf, cap, "%s", cli_backend_name(b->backend));
}

wt_backend cli_backend_double(const cli_backend *b)
{
    return b->backend == WT_BACKEND_OPENCL && b->have_device && b->device.has_fp64
               ? WT_BACKEND_OPENCL
               : WT_BACKEND_CPU;
}

int cli_device_status(wt_status st)
{
    switch (st) {
    case WT_ERR_NO_OPENCL:
    case WT_ERR_DEVICE_NOT_FOUND:
    case WT_ERR_NO_FP64:
    case WT_ERR_CL_BUILD:
    case WT_ERR_CL_RESOURCES:
    case WT_ERR_CL:
        return 1;
    default:
        return 0;
    }
}

static void print_note_prefix(void)
{
    cli_progress_end(); /* the note never lands on the progress bar's line */
    if (cli_command() != NULL)
        fprintf(stderr, "wavetex: %s: note: ", cli_command());
    else
        fprintf(stderr, "wavetex: note: ");
}

wt_status cli_backend_choose(cli_backend *b, wt_context *ctx, int needs_fp64,
                             wt_status *why_cpu)
{
    wt_status st;
    *why_cpu = WT_OK;
    b->have_device = 0;
    b->chose_host = 0;
    b->backend = WT_BACKEND_CPU;
    if (b->requested == WT_BACKEND_CPU)
        return WT_OK;
    /* An abort inside the OpenCL runtime ends a child, not the command. */
    if (b->probe != 0 && cli_device_probe(b) != 0) {
        b->device_failed = 1;
        if (b->fallback_cpu) {
            *why_cpu = WT_ERR_CL;
            return WT_OK;
        }
        return WT_ERR_CL;
    }
    st = wt_context_opencl(ctx);
    if (st == WT_OK)
        st = wt_context_device(ctx, &b->device);
    if (st == WT_OK) {
        b->have_device = 1;
        /* Unasked, a device without fp64 is no reason to fail work in double. */
        if (b->requested < 0 && needs_fp64 && !b->device.has_fp64) {
            *why_cpu = WT_ERR_NO_FP64;
            return WT_OK;
        }
        /* A CPU device runs on the host's own cores; where the command
         * measured its C path as fast (warp), the C path is the default. */
        if (b->requested < 0 && b->host_over_cpu_device && strcmp(b->device.type, "CPU") == 0) {
            b->chose_host = 1;
            return WT_OK;
        }
        b->backend = WT_BACKEND_OPENCL;
        return WT_OK;
    }
    /* Unasked, no OpenCL at all is the plain C path; anything else (a
     * WAVETEX_DEVICE that matches nothing, a device that cannot be opened)
     * is a failure the user should see, unless told to fall back. */
    if ((b->requested < 0 && st == WT_ERR_NO_OPENCL) || b->fallback_cpu) {
        *why_cpu = st;
        return WT_OK;
    }
    return st;
}

int cli_backend_resolve(cli_backend *b, wt_context *ctx, int needs_fp64)
{
    wt_status why_cpu;
    const wt_status st = cli_backend_choose(b, ctx, needs_fp64, &why_cpu);
    if (st != WT_OK && b->probe_failure[0] != '\0') {
        cli_error("OpenCL backend unavailable: %s", b->probe_failure);
        cli_backend_hint();
        return CLI_EXIT_FAILURE;
    }
    if (st != WT_OK) {
        cli_status_error(ctx, st, "OpenCL backend unavailable");
        cli_backend_hint();
        return CLI_EXIT_FAILURE;
    }
    if (why_cpu == WT_OK)
        return CLI_EXIT_OK;
    /* What happens first, then the detail, which may span lines (a build log). */
    print_note_prefix();
    if (why_cpu == WT_ERR_NO_FP64) {
        fprintf(stderr,
                "the OpenCL device has no double precision, using the C path "
                "(--backend cpu): device [%d] %s (%s)\n",
                b->device.index, b->device.device_name, b->device.platform_name);
    } else if (b->requested < 0 && why_cpu == WT_ERR_NO_OPENCL) {
        const char *detail = wt_context_errmsg(ctx);
        fprintf(stderr, "no OpenCL device, using the C path (--backend cpu): %s\n",
                detail[0] != '\0' ? detail : wt_status_string(why_cpu));
    } else {
        fprintf(stderr, "OpenCL backend unavailable, using the C path (--fallback-cpu): ");
        if (b->probe_failure[0] != '\0')
            fputs(b->probe_failure, stderr);
        else
            cli_print_status(ctx, why_cpu);
        fputc('\n', stderr);
    }
    return CLI_EXIT_OK;
}

int cli_backend_retry(cli_backend *b, const wt_context *ctx, wt_status st)
{
    if (st == WT_OK || b->backend != WT_BACKEND_OPENCL || !b->fallback_cpu ||
        !cli_device_status(st))
        return 0;
    print_note_prefix();
    fprintf(stderr, "the OpenCL device failed, redoing the work on the C path "
                    "(--fallback-cpu): ");
    cli_print_status(ctx, st);
    fputc('\n', stderr);
    b->backend = WT_BACKEND_CPU;
    b->device_failed = 1;
    return 1;
}

int cli_backend_error(const cli_backend *b, const wt_context *ctx, wt_status st,
                      const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    cli_status_verror(ctx, st, fmt, ap);
    va_end(ap);
    if (b->backend == WT_BACKEND_OPENCL && cli_device_status(st))
        cli_backend_hint();
    return CLI_EXIT_FAILURE;
}
