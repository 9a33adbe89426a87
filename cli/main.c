/* wavetex: command-line front end of the wavetex library.
 * `wavetex COMMAND [OPTION]... ARG...`; see `wavetex --help` and docs/cli.md. */
#include "cli.h"
#include "out_file.h"

#include <fcntl.h>
#include <string.h>
#include <unistd.h>

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    void (*help)(FILE *f);
    const char *summary;
} command;

static const command commands[] = {
    { "info", cmd_info, cmd_info_help,
      "version, OpenCL platforms and devices, and the device selected" },
    { "dwt", cmd_dwt, cmd_dwt_help,
      "forward or inverse 2-D D6 wavelet transform of an image (Mallat layout)" },
    { "compress", cmd_compress, cmd_compress_help,
      "keep the largest coefficients of a texture and write its reconstruction" },
    { "warp", cmd_warp, cmd_warp_help,
      "resample a texture through a perspective mapping (default: interp)" },
    { "bench", cmd_bench, cmd_bench_help,
      "time the transform, the resampler or the trade (bench dwt|warp|trade)" },
    { "demo", cmd_demo, cmd_demo_help,
      "compress a built-in scene at several budgets and write PNGs" },
};
#define COMMAND_COUNT (sizeof commands / sizeof commands[0])

static void main_help(FILE *f)
{
    size_t i;
    fprintf(f,
            "Usage: wavetex COMMAND [OPTION]... [ARG]...\n"
            "       wavetex --help | --version\n"
            "\n"
            "Wavelet (Daubechies D6) decomposition, compression, reconstruction and\n"
            "space-variant resampling of textures, after Borac & Fiume, \"Wavelet Based\n"
            "Texture Resampling\".\n"
            "\n"
            "Commands:\n");
    for (i = 0; i < COMMAND_COUNT; ++i)
        fprintf(f, "  %-9s  %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "  %-9s  %s\n", "help", "help COMMAND is the same as COMMAND --help");
    fprintf(f,
            "\n"
            "Options:\n"
            "  -h, --help     show this help and exit\n"
            "  -V, --version  show the version and exit\n"
            "\n"
            "Each command has its own --help, e.g. 'wavetex dwt --help'.\n"
            "Images: PFM natively; EXR, TIFF, PNG, JPEG, ... through OpenImageIO.\n"
            "\n"
            "Backend (every command):\n"
            "  --backend B     opencl or cpu (default: opencl when a device exists, else\n"
            "                  cpu with a note on stderr)\n"
            "  --fallback-cpu  a device that cannot be opened or fails during the work\n"
            "                  is a note on stderr and the work runs on the C path\n"
            "                  (default: exit 1)\n"
            "\n"
            "Environment:\n"
            "  WAVETEX_DEVICE  the OpenCL device: its index in 'wavetex info', or a\n"
            "                  case-insensitive part of its device or platform name\n"
            "                  (default: the first CPU device, else the first device)\n"
            "\n"
            "Exit status:\n"
            "  0  success\n"
            "  1  runtime failure (file I/O, bad image data such as NaN, the OpenCL device\n"
            "     without --fallback-cpu)\n"
            "  2  usage error (unknown command or option, bad number, missing argument)\n");
}

static void print_version(void)
{
    printf("wavetex %s (libwavetex %s)\n", WT_VERSION_STRING, wt_version_string());
}

static const command *find_command(const char *name)
{
    size_t i;
    for (i = 0; i < COMMAND_COUNT; ++i)
        if (strcmp(commands[i].name, name) == 0)
            return &commands[i];
    return NULL;
}

static int help_command(int argc, char **argv)
{
    const command *cmd;
    if (argc < 2) {
        main_help(stdout);
        return CLI_EXIT_OK;
    }
    if (argc > 2)
        return cli_usage_error("help: unexpected argument '%s'", argv[2]);
    cmd = find_command(argv[1]);
    if (cmd == NULL)
        return cli_usage_error("help: unknown command '%s'", argv[1]);
    cmd->help(stdout);
    return CLI_EXIT_OK;
}

int main(int argc, char **argv)
{
    const command *cmd;
    const char *first;
    int rc;
    if (argc < 2)
        return cli_usage_error("missing command (one of: info, dwt, compress, warp, bench, demo)");
    first = argv[1];
    if (strcmp(first, "--help") == 0 || strcmp(first, "-h") == 0) {
        main_help(stdout);
        return CLI_EXIT_OK;
    }
    if (strcmp(first, "--version") == 0 || strcmp(first, "-V") == 0) {
        print_version();
        return CLI_EXIT_OK;
    }
    if (strcmp(first, "help") == 0)
        return help_command(argc - 1, argv + 1);
    if (first[0] == '-' && first[1] != '\0')
        return cli_usage_error("unknown option '%s'", first);
    cmd = find_command(first);
    if (cmd == NULL)
        return cli_usage_error("unknown command '%s'", first);
    cli_set_command(cmd->name);
    /* What a command prints comes after its files are written: with
     * standard output closed it would fail only once OUT was replaced. */
    if (fcntl(STDOUT_FILENO, F_GETFL) < 0) {
        cli_error("standard output is closed; give it a file or /dev/null");
        return CLI_EXIT_FAILURE;
    }
    wtof_ignore_file_size_signal();
    rc = cmd->run(argc - 1, argv + 1);
    if (fflush(stdout) != 0 && rc == CLI_EXIT_OK) {
        cli_error("cannot write to standard output");
        rc = CLI_EXIT_FAILURE;
    }
    return rc;
}
