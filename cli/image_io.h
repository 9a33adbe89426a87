/* Image files for the CLI: PFM read and written in C (cli/image_io.c), every
 * other format through a small adapter over OpenImageIO (cli/image_io_oiio.cpp),
 * a module loaded on first use.
 *
 * Pixels are float32, channels interleaved, row-major, top row first, as the
 * library expects. Every call returns 0 on success or -1 with a message
 * (naming the file, with OpenImageIO's own error text) in err. No C++
 * exception crosses this boundary. */
#ifndef WAVETEX_CLI_IMAGE_IO_H
#define WAVETEX_CLI_IMAGE_IO_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wtio_image {
    int width;
    int height;
    int channels;   /* every channel of the file, whatever the count */
    float *pixels;  /* width * height * channels floats; free with wtio_image_free */
} wtio_image;

/* Reads subimage 0, MIP level 0, all channels, converted to float (8/16-bit
 * integer files map to [0, 1]; alpha is returned as stored, never
 * premultiplied). The file is only read. */
int wtio_read(const char *path, wtio_image *out, char *err, size_t errlen);

void wtio_image_free(wtio_image *img); /* accepts NULL; clears the struct */

/* What the extension of `path` selects when writing. */
typedef enum wtio_kind {
    WTIO_KIND_UNKNOWN = 0, /* OpenImageIO has no writer for it */
    WTIO_KIND_FLOAT = 1,   /* stores float32 exactly: .exr .tif .tiff .pfm */
    WTIO_KIND_INTEGER = 2, /* 8-bit only (.png .jpg .jpeg .bmp .tga .gif .webp
                              .ppm .pgm .pnm .ico): written 8-bit, clamped */
    WTIO_KIND_OTHER = 3    /* another writer (.hdr ...): given float32, it stores
                              the nearest its format allows */
} wtio_kind;

wtio_kind wtio_output_kind(const char *path);

/* Why formats other than PFM are unavailable (the OpenImageIO module,
 * cli/image_io_oiio.h, was looked for and could not be loaded), or NULL. */
const char *wtio_unavailable(void);

/* The extension of path including the dot ("" when none); points into path. */
const char *wtio_extension(const char *path);

/* Writes float pixels to `path`, the format chosen by the extension: float32
 * for WTIO_KIND_FLOAT, 8-bit with values clamped to [0, 1] and rounded for
 * WTIO_KIND_INTEGER, float32 handed to the writer for WTIO_KIND_OTHER. The image goes first to a hidden temporary file in the same
 * directory (".wavetex-PID-NAME", same extension) that is renamed over
 * `path` only once complete: on failure `path` is neither created nor
 * changed, and the temporary file is removed. */
/* OpenImageIO's warp (ImageBufAlgo::warp, what `oiiotool --warp` runs) of
 * the texture (width x height, channels floats a texel, rows from the
 * top) through the homography h (texture (u, v, 1) to output, row-major,
 * wavetex's pixel-centre conventions) onto out_w x out_h floats in out,
 * with a gaussian filter of standard deviation sigma cut at radius (in
 * output pixels, as wavetex's prefilter), wrap 0 black, 1 clamp, 2
 * periodic, 3 mirror, on threads threads (0: OpenImageIO's default). *ms:
 * the call's wall time. 0, or -1 with a message in err. */
int wtio_warp_peer(const float *texels, int width, int height, int channels, const double h[9],
                   int wrap, double sigma, double radius, int out_w, int out_h, int threads,
                   float *out, double *ms, char *err, size_t errlen);

int wtio_write(const char *path, const float *pixels, int width, int height,
               int channels, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
