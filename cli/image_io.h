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

/* A file's data type, as stored (wtio_image.type) or asked for on output. */
typedef enum wtio_type {
    WTIO_TYPE_AUTO = 0,   /* output: the input's type where the format holds it */
    WTIO_TYPE_UINT8 = 1,
    WTIO_TYPE_UINT16 = 2,
    WTIO_TYPE_HALF = 3,
    WTIO_TYPE_FLOAT = 4,
    WTIO_TYPE_OTHER = 5   /* input only: another type (int32, double, ...), read as float */
} wtio_type;
#define WTIO_TYPE_BIT(t) (1 << (t))

typedef struct wtio_image {
    int width;
    int height;
    int channels;   /* every channel of the file, whatever the count */
    float *pixels;  /* width * height * channels floats; free with wtio_image_free */
    /* What the file says of its pixels, for cli/pixels.c and the output's
     * metadata. */
    wtio_type type;           /* stored data type (PFM: float) */
    int alpha_channel;        /* the channel OpenImageIO names alpha, -1 none */
    int alpha_associated;     /* 1: stored colour is premultiplied by alpha (EXR) */
    char colorspace[64];      /* oiio:ColorSpace as read ("" when none said) */
    double gamma;             /* oiio:Gamma when the space is "GammaCorrected", else 0 */
    int orientation;          /* the file's Exif orientation 1..8, already applied */
    void *meta;               /* the module's copy of the file's metadata; NULL (PFM) */
} wtio_image;

/* What a file's header says of the pixels a read would decode (subimage 0,
 * MIP level 0), before any is decoded: sides and channels as the header
 * states them (a 32-bit side past 2^31 as its unsigned value, not the
 * negative int OpenImageIO holds), and what the decoder itself holds
 * besides the float image (cli/image_size.c states the rule). */
typedef struct wtio_header {
    unsigned long long width, height, channels;
    unsigned long long file_pixel_bytes;  /* a pixel as the decoder holds it; 0: no buffer */
    unsigned long long tile_width, tile_height; /* 0: not tiled */
    int turned;                           /* an Exif orientation copies the image once more */
    const char *type;                     /* the stored type, for messages ("uint8", ...) */
    /* Set by wtio_check_header: the bytes decoding takes, those the process
     * could still have and what bounds them, for a later out-of-memory. */
    unsigned long long need, left;
    const char *bound;
} wtio_header;

/* How large an input a read decodes: at most max_pixels pixels (1 to
 * WT_MAX_PIXELS; 0: WTIO_DEFAULT_MAX_PIXELS), and never more memory than
 * this process can have (cli/image_size.c). */
typedef struct wtio_limit {
    unsigned long long max_pixels;
} wtio_limit;
#define WTIO_DEFAULT_MAX_PIXELS 67108864 /* 2^26: 8192 x 8192 */

/* 0 when a read of the image `h` describes fits `limit` (NULL: the
 * default), else -1 with a message naming path, the claimed size and the
 * limit it passes. */
int wtio_check_header(const wtio_limit *limit, const char *path, wtio_header *h, char *err,
                      size_t errlen);

/* Reads subimage 0, MIP level 0, all channels, converted to float (8/16-bit
 * integer files map to [0, 1]; alpha and colour are returned as stored, never
 * premultiplied or linearised; cli/pixels.c does that). A file whose Exif
 * orientation is not 1 is returned as displayed (rotated or flipped), with
 * `orientation` saying which it was. A decoder that reports a short or
 * damaged file is an error. The header's size is checked against `limit`
 * (wtio_check_header; NULL: the default) before any pixel is allocated or
 * decoded. The file is only read. */
int wtio_read(const char *path, const wtio_limit *limit, wtio_image *out, char *err,
              size_t errlen);

void wtio_image_free(wtio_image *img); /* accepts NULL; clears the struct, frees meta */
void wtio_image_init(wtio_image *img);  /* an empty image: no pixels, no alpha */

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
 * WTIO_KIND_INTEGER, float32 handed to the writer for WTIO_KIND_OTHER. The
 * image goes first to a hidden temporary file in the same directory
 * (".wavetex-PID" and the extension, cli/out_file.h) that is renamed over
 * `path` only once every write, the flush to the disk and the close
 * succeeded (and, for a writer that writes its file itself, the file read
 * back): on failure, or a fatal signal meanwhile, `path` is neither
 * created nor changed, the temporary file is removed and the message
 * names the file system's reason (No space left on device, File too
 * large). */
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

/* How wtio_write_ex stores the pixels and what it says of them. */
typedef struct wtio_write_opts {
    wtio_type type;           /* AUTO: as wtio_write; else one of wtio_output_types */
    int alpha_channel;        /* -1: none */
    int alpha_associated;     /* how the given pixels hold alpha (tags the file) */
    const char *colorspace;   /* oiio:ColorSpace to record, NULL: none */
    double gamma;             /* > 0: oiio:Gamma to record with it */
    const void *meta;         /* an input's wtio_image.meta to carry over, or NULL */
    const char *software;     /* "Software", or NULL */
    const char *description;  /* what was done, added to Exif:ImageHistory, or NULL */
} wtio_write_opts;

/* The name OUT writes to: symbolic links followed to the file they name
 * (which may not exist yet). 0, or -1 with a message. */
int wtio_resolve_target(const char *path, char *real, size_t cap, char *err, size_t errlen);
/* Whether OUT can be written, checked before any work: a file name in an
 * existing, writable directory, not a directory, FIFO or device, not
 * read-only, with room for the temporary name beside it. wtio_write_ex
 * checks it again; an existing OUT keeps its permissions. */
int wtio_check_target(const char *path, char *err, size_t errlen);

/* wtio_write with opts (NULL: exactly wtio_write). Integer types are
 * rounded to nearest after clamping to [0, 1]; half and float are not
 * clamped. Carried metadata: resolution, copyright, artist, description,
 * date, Exif and IPTC fields, less what describes the pixels' layout
 * (sizes, orientation, compression, which the written file states anew). */
int wtio_write_ex(const char *path, const float *pixels, int width, int height, int channels,
                  const wtio_write_opts *opts, char *err, size_t errlen);

/* The data types the writer of path's extension holds (WTIO_TYPE_BIT of
 * each), 0 when none is known; and the type `AUTO` resolves to for an input
 * of type `in`. */
int wtio_output_types(const char *path);
wtio_type wtio_output_type_for(const char *path, wtio_type in);
/* "uint8", "uint16", "half", "float", "other" ("auto" for AUTO). */
const char *wtio_type_name(wtio_type t);
/* 1 when path's format stores alpha unassociated (PNG, TGA, GIF, WebP, ICO,
 * BMP), 0 when associated (EXR, TIFF) or it has no alpha (PFM, HDR, JPEG). */
int wtio_output_alpha_unassociated(const char *path);

#ifdef __cplusplus
}
#endif

#endif
