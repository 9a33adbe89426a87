/* The OpenImageIO module of the CLI's image files (cli/image_io_oiio.cpp,
 * built as wavetex-oiio.so next to the wavetex binary, installed in
 * $(PREFIX)/lib/wavetex): cli/image_io.c loads it with dlopen the first time
 * a file needs a format other than PFM, and looks these symbols up by name.
 * Each function has the contract of the wtio_ function of the same name
 * (cli/image_io.h), called after cli/image_io.c's checks: the input exists,
 * is no directory and is readable; the output image is not empty and its
 * name a file name in an existing directory. */
#ifndef WAVETEX_CLI_IMAGE_IO_OIIO_H
#define WAVETEX_CLI_IMAGE_IO_OIIO_H

#include "image_io.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Raised with any change to the functions below; the loader refuses a
 * module that reports another value. */
#define WTIO_OIIO_ABI 4
int wtio_oiio_abi(void);

/* wtio_check_header, which cli/image_io.c hands the module so that the
 * rule stays in one place (cli/image_size.c). */
typedef int (*wtio_header_check)(const wtio_limit *limit, const char *path,
                                 wtio_header *h, char *err, size_t errlen);
/* wtio_read: the header's size goes to check(limit, ...) before any pixel
 * is allocated. */
int wtio_oiio_read(const char *path, const wtio_limit *limit, wtio_header_check check,
                   wtio_image *out, char *err, size_t errlen);
int wtio_oiio_output_kind(const char *path);   /* a wtio_kind */
/* Where the encoded file goes: 0, or the errno of the failed write. */
typedef int (*wtio_sink)(void *ctx, const void *bytes, size_t n);
/* Encodes the image in the format of path's extension (opts never NULL,
 * opts->type resolved, not AUTO) and puts the file at tmp, which the caller
 * then flushes and renames over path. A writer that can encode into memory
 * (OpenImageIO's IOProxy) does, and the bytes go to sink(sink_ctx, ...),
 * which creates tmp; any other writer writes tmp itself, which is then read
 * back and checked (it decodes without error to the same size and channels
 * and, for a lossless format, the same values). 0, or -1 with a message. */
int wtio_oiio_write(const char *path, const char *tmp, const float *pixels, int width,
                    int height, int channels, const wtio_write_opts *opts, wtio_sink sink,
                    void *sink_ctx, char *err, size_t errlen);
/* Frees a wtio_image.meta that wtio_oiio_read made (NULL accepted). */
void wtio_oiio_meta_free(void *meta);
/* wtio_warp_peer (cli/image_io.h). */
int wtio_oiio_warp(const float *texels, int width, int height, int channels, const double h[9],
                   int wrap, double sigma, double radius, int out_w, int out_h, int threads,
                   float *out, double *ms, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
