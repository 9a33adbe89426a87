/* libFuzzer harness: image reading through the CLI's adapter (cli/image_io.c
 * and the OpenImageIO module next to this executable): the input's bytes as
 * a file of the format its first byte picks. A read must succeed with a
 * consistent image or fail with a message; never crash. */
#include "image_io.h"

#include <stdint.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const ext[] = { ".pfm", ".png", ".exr", ".tif", ".jpg", ".hdr", ".bmp",
                                       ".tga" };
    char path[64], err[512];
    wtio_image img;
    FILE *f;
    size_t i;
    if (size == 0)
        return 0;
    snprintf(path, sizeof path, "/tmp/wavetex-fuzz-%ld%s", (long)getpid(),
             ext[data[0] % (sizeof ext / sizeof ext[0])]);
    f = fopen(path, "wb");
    if (!f)
        return 0;
    fwrite(data + 1, 1, size - 1, f);
    fclose(f);
    err[0] = '\0';
    if (wtio_read(path, NULL, &img, err, sizeof err) == 0) {
        if (img.width <= 0 || img.height <= 0 || img.channels <= 0 || !img.pixels)
            abort();
        /* every pixel readable (ASan checks the extent) */
        volatile float sink = 0;
        for (i = 0; i < (size_t)img.width * (size_t)img.height * (size_t)img.channels; i++)
            sink += img.pixels[i];
        (void)sink;
        wtio_image_free(&img);
    } else if (err[0] == '\0') {
        abort();   /* a failure must say why */
    }
    remove(path);
    return 0;
}
