/* Inputs sized before they are decoded (cli/image_io.h, wtio_check_header):
 * a file's header can claim any size in a few bytes (a 198-byte TIFF claims
 * 31623 x 31623, a 281 KB PNG 17000 x 17000 of zeros), and decoding first
 * cost seconds and gigabytes before the size was refused. Each reader
 * (PFM in cli/image_io.c, every other format in cli/image_io_oiio.cpp)
 * fills a wtio_header from the header alone and asks here, before any
 * pixel is allocated.
 *
 * The rule, in this order:
 *  - every side at most WT_MAX_SIDE and at most WT_MAX_PIXELS pixels: what
 *    the library takes (wt_texture_create, wt_dwt2d), so larger files were
 *    only ever decoded to be refused;
 *  - at most the limit's pixels decoded (default WTIO_DEFAULT_MAX_PIXELS; the
 *    CLI's --max-pixels and WAVETEX_MAX_PIXELS raise it up to WT_MAX_PIXELS),
 *    counting the sides of a tiled file rounded up to whole tiles (a 16 x 16
 *    TIFF in one tile of 65536 x 65536 decodes 2^32 pixels);
 *  - the memory the decode needs within what this process can have. The
 *    decode needs the float32 image (W x H x C x 4 bytes), the decoder's
 *    buffers (twice the pixels decoded in the file's own type: OpenImageIO's
 *    PNG reader and a TIFF in one strip hold the whole image as stored, and
 *    the conversion to float a second copy of what it converts at once) and,
 *    for an Exif orientation other than 1, a second float32 image; what the
 *    process can have is the smallest of the machine's physical memory, the
 *    address space left under `ulimit -v` (RLIMIT_AS) and the data left
 *    under `ulimit -d`. */
#define _POSIX_C_SOURCE 200809L
#include "image_io.h"
#include "wavetex.h"

#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <sys/resource.h>
#include <unistd.h>

static unsigned long long sat_mul(unsigned long long a, unsigned long long b)
{
    return a != 0 && b > ULLONG_MAX / a ? ULLONG_MAX : a * b;
}

static unsigned long long sat_add(unsigned long long a, unsigned long long b)
{
    return b > ULLONG_MAX - a ? ULLONG_MAX : a + b;
}

static unsigned long long round_up(unsigned long long v, unsigned long long step)
{
    return step <= 1 || v % step == 0 ? v : sat_add(v, step - v % step);
}

/* "976.6 MiB", "512 bytes"; past 2^64, "more than 2^64 bytes". */
static const char *human(unsigned long long v, char *buf, size_t cap)
{
    static const char *const unit[] = { "KiB", "MiB", "GiB", "TiB", "PiB", "EiB" };
    double x = (double)v;
    int u = -1;
    if (v == ULLONG_MAX) {
        snprintf(buf, cap, "more than 2^64 bytes");
        return buf;
    }
    while (x >= 1024.0 && u < 5) {
        x /= 1024.0;
        ++u;
    }
    if (u < 0)
        snprintf(buf, cap, "%llu bytes", v);
    else
        snprintf(buf, cap, "%.1f %s", x, unit[u]);
    return buf;
}

/* The process's size as /proc/self/statm gives it (field 1: the address
 * space, field 6: data and stack), in bytes; 0 where it cannot be read. */
static unsigned long long statm_field(int field, unsigned long long page)
{
    unsigned long long v[7] = { 0 };
    FILE *f = fopen("/proc/self/statm", "r");
    if (!f)
        return 0;
    if (fscanf(f, "%llu %llu %llu %llu %llu %llu %llu", &v[0], &v[1], &v[2], &v[3], &v[4],
               &v[5], &v[6]) != 7)
        v[field - 1] = 0;
    fclose(f);
    return sat_mul(v[field - 1], page);
}

/* What the process can still allocate, and what bounds it, for messages. */
static unsigned long long memory_left(const char **what)
{
    static const struct {
        int resource, statm;
        const char *name;
    } limits[] = {
        { RLIMIT_AS, 1, "the address space left under this process's limit (ulimit -v)" },
        { RLIMIT_DATA, 6, "the data left under this process's limit (ulimit -d)" },
    };
    const long page = sysconf(_SC_PAGESIZE), pages = sysconf(_SC_PHYS_PAGES);
    unsigned long long best = ULLONG_MAX;
    size_t k;
    *what = "this machine's physical memory";
    if (page > 0 && pages > 0)
        best = sat_mul((unsigned long long)pages, (unsigned long long)page);
    for (k = 0; k < sizeof limits / sizeof limits[0]; ++k) {
        struct rlimit r;
        unsigned long long used, left;
        if (getrlimit(limits[k].resource, &r) != 0 || r.rlim_cur == RLIM_INFINITY)
            continue;
        used = page > 0 ? statm_field(limits[k].statm, (unsigned long long)page) : 0;
        left = (unsigned long long)r.rlim_cur > used ? (unsigned long long)r.rlim_cur - used : 0;
        if (left < best) {
            best = left;
            *what = limits[k].name;
        }
    }
    return best;
}

static int refuse(char *err, size_t errlen, const char *path, const wtio_header *h,
                  const char *fmt, ...) __attribute__((format(printf, 5, 6)));
/* "cannot read 'PATH': its header claims W x H x C (P pixels)" and the rest. */
static int refuse(char *err, size_t errlen, const char *path, const wtio_header *h,
                  const char *fmt, ...)
{
    va_list ap;
    int n;
    if (!err || errlen == 0)
        return -1;
    n = snprintf(err, errlen, "cannot read '%s': its header claims %llu x %llu x %llu (", path,
                 h->width, h->height, h->channels);
    if (sat_mul(h->width, h->height) == ULLONG_MAX)
        n += n >= 0 && (size_t)n < errlen ? snprintf(err + n, errlen - (size_t)n,
                                                     "more than 2^64 pixels)")
                                          : 0;
    else
        n += n >= 0 && (size_t)n < errlen ? snprintf(err + n, errlen - (size_t)n,
                                                     "%llu pixels)", h->width * h->height)
                                          : 0;
    if (n < 0 || (size_t)n >= errlen)
        return -1;
    va_start(ap, fmt);
    vsnprintf(err + n, errlen - (size_t)n, fmt, ap);
    va_end(ap);
    return -1;
}

int wtio_check_header(const wtio_limit *limit, const char *path, wtio_header *h, char *err,
                      size_t errlen)
{
    const unsigned long long max_pixels =
        limit && limit->max_pixels ? limit->max_pixels : WTIO_DEFAULT_MAX_PIXELS;
    const unsigned long long pixels = sat_mul(h->width, h->height);
    /* A tiled decoder decodes whole tiles: the sides rounded up to them. */
    const unsigned long long decoded = sat_mul(round_up(h->width, h->tile_width),
                                               round_up(h->height, h->tile_height));
    unsigned long long image, decoder, need, left;
    const char *bound;
    char a[64], b[64], c[64], d[64], tiles[64];
    if (h->width == 0 || h->height == 0 || h->channels == 0)
        return refuse(err, errlen, path, h, ", an empty image");
    if (h->width > WT_MAX_SIDE || h->height > WT_MAX_SIDE)
        return refuse(err, errlen, path, h, "; wavetex takes sides up to %zu",
                      (size_t)WT_MAX_SIDE);
    if (pixels > WT_MAX_PIXELS)
        return refuse(err, errlen, path, h, ", more than the %zu (2^28) wavetex takes",
                      (size_t)WT_MAX_PIXELS);
    tiles[0] = '\0';
    if (decoded != pixels)
        snprintf(tiles, sizeof tiles, " in tiles of %llu x %llu, %llu pixels decoded",
                 h->tile_width, h->tile_height, decoded);
    if (decoded > max_pixels)
        return refuse(err, errlen, path, h, "%s, more than the limit of %llu; --max-pixels N "
                      "or WAVETEX_MAX_PIXELS=N raise it (up to %zu)", tiles, max_pixels,
                      (size_t)WT_MAX_PIXELS);
    image = sat_mul(sat_mul(pixels, h->channels), sizeof(float));
    decoder = sat_mul(sat_mul(decoded, h->file_pixel_bytes), 2);
    need = sat_add(sat_add(image, decoder), h->turned ? image : 0);
    left = memory_left(&bound);
    h->need = need;
    h->left = left;
    h->bound = bound;
    if (need <= left)
        return 0;
    return refuse(err, errlen, path, h, " of %s%s; decoding it needs %llu bytes (%s: %s of "
                  "float32 pixels%s, %s for the decoder), more than %s, %llu bytes (%s)",
                  h->type ? h->type : "its type", tiles, need, human(need, a, sizeof a),
                  human(image, b, sizeof b), h->turned ? " twice, to turn them" : "",
                  human(decoder, c, sizeof c), bound, left, human(left, d, sizeof d));
}
