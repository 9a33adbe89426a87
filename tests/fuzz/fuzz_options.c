/* libFuzzer harness: the CLI's option parsers (cli/options.c,
 * cli/transform.c) on arbitrary text: numbers, sizes, lists, choices,
 * --perspective's pairs and the transforms. Each must return 0 with values
 * in the asked range or -1 after a message (stderr goes to /dev/null
 * while a parser runs). */
#include "cli.h"
#include "fuzz_util.h"

#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int null_fd = -1, saved_fd = -1;

static void quiet(int on)
{
    if (null_fd < 0) {
        null_fd = open("/dev/null", O_WRONLY);
        saved_fd = dup(2);
    }
    if (null_fd >= 0 && saved_fd >= 0)
        dup2(on ? null_fd : saved_fd, 2);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const choices[] = { "periodic", "mirror", "clamp", "border", NULL };
    char *text;
    long l;
    double d, list[16];
    size_t w, h;
    int count, which, i;
    double src[8], dst[8];
    cli_transforms t;
    if (size == 0)
        return 0;
    which = data[0] % 9;
    text = malloc(size);
    if (!text)
        return 0;
    memcpy(text, data + 1, size - 1);
    text[size - 1] = '\0';
    cli_set_command("fuzz");
    quiet(1);
    switch (which) {
    case 0:
        if (cli_parse_long("--levels", text, 0, 30, &l) == 0 && (l < 0 || l > 30))
            abort();
        break;
    case 1:
        if (cli_parse_double("--tol", text, 1e-12, 0.5, &d) == 0 && !(d >= 1e-12 && d <= 0.5))
            abort();
        break;
    case 2:
        if (cli_parse_positive("--sigma", text, 1024, 1, &d) == 0 && !(d > 0 && d <= 1024))
            abort();
        break;
    case 3:
        if (cli_parse_size("--size", text, &w, &h) == 0 &&
            (w < 1 || h < 1 || w > WT_MAX_SIDE || h > WT_MAX_SIDE || w * h > WT_MAX_PIXELS))
            abort();
        break;
    case 4:
        if (cli_parse_double_list("--border", text, -1e30, 1e30, NULL, list, 16, &count) == 0) {
            if (count < 1 || count > 16)
                abort();
            for (i = 0; i < count; i++)
                if (!(list[i] >= -1e30 && list[i] <= 1e30))
                    abort();
        }
        break;
    case 5:
        if (cli_parse_choice("--wrap", text, choices, &i) == 0 && (i < 0 || i > 3))
            abort();
        break;
    case 6:
        if (cli_parse_perspective(text, src, dst) == 0)
            for (i = 0; i < 8; i++)
                if (!isfinite(src[i]) || !isfinite(dst[i]))
                    abort();
        break;
    default: {
        double hom[9];
        t.count = 0;
        if (cli_transform_add(&t, (cli_transform_kind)((data[0] / 9) % 4), text) == 0) {
            cli_transform_homography(&t, data[0] & 1, 64, 48, 32, 32, hom);
            for (i = 0; i < 9; i++)
                if (isnan(hom[i]))
                    abort();
        }
        break;
    }
    }
    quiet(0);
    free(text);
    return 0;
}
