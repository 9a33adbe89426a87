/* Image files for the CLI (cli/image_io.h): PFM read and written here, every
 * other format through the OpenImageIO module (cli/image_io_oiio.cpp,
 * wavetex-oiio.so), loaded with dlopen the first time a file needs it.
 * OpenImageIO pulls in a few hundred shared libraries whose loading costs
 * 0.2 to 0.4 s per process on the development machine; a run on PFM files
 * (the benchmarks', and any pipeline of float images) does not pay it. */
#define _POSIX_C_SOURCE 200809L
#include "image_io.h"
#include "image_io_oiio.h"
#include "out_file.h"

#include <ctype.h>
#include <dlfcn.h>
#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#define MODULE_NAME "wavetex-oiio.so"

static void set_err(char *err, size_t errlen, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void set_err(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    if (!err || errlen == 0)
        return;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

/* ---- The OpenImageIO module. */

static struct {
    int tried, ok;
    int (*read)(const char *, const wtio_limit *, wtio_header_check, wtio_image *, char *,
                size_t);
    int (*output_kind)(const char *);
    int (*write)(const char *, const char *, const float *, int, int, int,
                 const wtio_write_opts *, wtio_sink, void *, char *, size_t);
    void (*meta_free)(void *);
    int (*warp)(const float *, int, int, int, const double *, int, double, double, int, int, int,
                float *, double *, char *, size_t);
    char why[PATH_MAX + 256];   /* why it could not be loaded */
} oiio;

/* Opens dir/rel and resolves the module's functions; 0 when it is not there. */
static int module_try(const char *dir, const char *rel)
{
    char path[PATH_MAX];
    void *h;
    int (*abi)(void);
    if (snprintf(path, sizeof path, "%s/%s", dir, rel) >= (int)sizeof path)
        return 0;
    if (access(path, F_OK) != 0)
        return 0;
    h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        snprintf(oiio.why, sizeof oiio.why, "%s", dlerror());
        return 0;
    }
    /* POSIX: a function pointer may be converted from dlsym's void *. */
    *(void **)&abi = dlsym(h, "wtio_oiio_abi");
    *(void **)&oiio.read = dlsym(h, "wtio_oiio_read");
    *(void **)&oiio.output_kind = dlsym(h, "wtio_oiio_output_kind");
    *(void **)&oiio.write = dlsym(h, "wtio_oiio_write");
    *(void **)&oiio.warp = dlsym(h, "wtio_oiio_warp");
    *(void **)&oiio.meta_free = dlsym(h, "wtio_oiio_meta_free");
    if (!abi || !oiio.read || !oiio.output_kind || !oiio.write || !oiio.warp || !oiio.meta_free ||
        abi() != WTIO_OIIO_ABI) {
        snprintf(oiio.why, sizeof oiio.why, "%s is not the module of this wavetex (ABI %d)",
                 path, WTIO_OIIO_ABI);
        dlclose(h);
        return 0;
    }
    return 1;
}

/* The module sits next to the executable (the build tree) or in
 * ../lib/wavetex from it (make install: PREFIX/bin and PREFIX/lib/wavetex). */
static int module_load(void)
{
    char exe[PATH_MAX];
    ssize_t n;
    if (oiio.tried)
        return oiio.ok;
    oiio.tried = 1;
    snprintf(oiio.why, sizeof oiio.why, "%s was not found next to the wavetex executable "
             "or in ../lib/wavetex from it", MODULE_NAME);
    n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        char *slash;
        exe[n] = '\0';
        slash = strrchr(exe, '/');
        if (slash) {
            *slash = '\0';
            oiio.ok = module_try(exe, MODULE_NAME) || module_try(exe, "../lib/wavetex/" MODULE_NAME);
        }
    }
    return oiio.ok;
}

const char *wtio_unavailable(void)
{
    return oiio.tried && !oiio.ok ? oiio.why : NULL;
}

/* ---- PFM: "PF" (RGB) or "Pf" (grey), width, height, a scale whose sign
 * gives the byte order (negative: little-endian), one whitespace byte, then
 * float32 rows from the bottom row up. The scale's magnitude is not applied
 * (as OpenImageIO and ImageMagick read it). */

static int host_little(void)
{
    const uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 1;
}

/* A PFM file: its first two bytes are "PF" or "Pf" and a whitespace follows. */
static int is_pfm(FILE *f)
{
    unsigned char m[3];
    int yes = fread(m, 1, 3, f) == 3 && m[0] == 'P' && (m[1] == 'F' || m[1] == 'f') &&
              isspace(m[2]);
    rewind(f);
    return yes;
}

/* The next whitespace-separated header token into tok; 0 at the end. */
static int token(FILE *f, char *tok, size_t cap)
{
    int ch;
    size_t n = 0;
    while ((ch = fgetc(f)) != EOF && isspace(ch))
        ;
    while (ch != EOF && !isspace(ch)) {
        if (n + 1 < cap)
            tok[n++] = (char)ch;
        ch = fgetc(f);
    }
    tok[n] = '\0';
    return n > 0;   /* the whitespace after the token is consumed */
}

static int read_pfm(FILE *f, const char *path, const wtio_limit *limit, wtio_image *out,
                    char *err, size_t errlen)
{
    char magic[8], ws[32], hs[32], ss[64], *end;
    long w, h;
    double scale;
    size_t row, total, y, i;
    float *px;
    wtio_header hdr;
    if (!token(f, magic, sizeof magic) || !token(f, ws, sizeof ws) || !token(f, hs, sizeof hs) ||
        !token(f, ss, sizeof ss)) {
        set_err(err, errlen, "cannot read '%s': truncated PFM header", path);
        return -1;
    }
    errno = 0;
    w = strtol(ws, &end, 10);
    if (*end || errno || w <= 0) {
        set_err(err, errlen, "cannot read '%s': PFM width '%s' is not a positive integer", path, ws);
        return -1;
    }
    h = strtol(hs, &end, 10);
    if (*end || errno || h <= 0) {
        set_err(err, errlen, "cannot read '%s': PFM height '%s' is not a positive integer", path,
                hs);
        return -1;
    }
    scale = strtod(ss, &end);
    if (*end || !(scale == scale) || scale == 0) {
        set_err(err, errlen, "cannot read '%s': PFM scale '%s' is not a non-zero number", path, ss);
        return -1;
    }
    out->channels = magic[1] == 'F' ? 3 : 1;
    /* Sized before anything is allocated; the pixels are read straight
     * into the float image, so the decoder holds nothing more. */
    memset(&hdr, 0, sizeof hdr);
    hdr.width = (unsigned long long)w;
    hdr.height = (unsigned long long)h;
    hdr.channels = (unsigned long long)out->channels;
    hdr.type = "float";
    if (wtio_check_header(limit, path, &hdr, err, errlen) != 0)
        return -1;
    row = (size_t)w * (size_t)out->channels;
    total = row * (size_t)h;
    {
        /* The data the header promises must be in the file before it is
         * allocated: a short file is said to be one, not an out-of-memory. */
        long here = ftell(f);
        struct stat st;
        if (here >= 0 && fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) &&
            (unsigned long long)(st.st_size - here) < (unsigned long long)total * sizeof(float)) {
            set_err(err, errlen, "cannot read '%s': truncated PFM data (%ld x %ld x %d floats "
                    "need %llu bytes, the file holds %llu after its header)", path, w, h,
                    out->channels, (unsigned long long)total * sizeof(float),
                    (unsigned long long)(st.st_size - here));
            return -1;
        }
    }
    px = malloc(total * sizeof *px);
    if (!px) {
        set_err(err, errlen, "cannot read '%s': out of memory for its %ld x %ld x %d float32 "
                "pixels (%zu bytes)", path, w, h, out->channels, total * sizeof *px);
        return -1;
    }
    /* Bottom row first in the file, top row first in memory. */
    for (y = 0; y < (size_t)h; y++) {
        size_t got = fread(px + ((size_t)h - 1 - y) * row, sizeof(float), row, f);
        if (got != row) {
            if (ferror(f))
                set_err(err, errlen, "cannot read '%s': %s", path, strerror(errno));
            else
                set_err(err, errlen, "cannot read '%s': truncated PFM data (%zu of %zu rows)",
                        path, y, (size_t)h);
            free(px);
            return -1;
        }
    }
    if ((scale < 0) != host_little()) {
        for (i = 0; i < total; i++) {
            unsigned char b[4], t;
            memcpy(b, &px[i], 4);
            t = b[0], b[0] = b[3], b[3] = t;
            t = b[1], b[1] = b[2], b[2] = t;
            memcpy(&px[i], b, 4);
        }
    }
    out->width = (int)w;
    out->height = (int)h;
    out->pixels = px;
    return 0;
}

/* What a file is, for messages: "a FIFO", "a device", ... */
static const char *file_kind(mode_t m)
{
    return S_ISFIFO(m) ? "a FIFO" : S_ISCHR(m) ? "a character device" : S_ISBLK(m) ? "a block device"
         : S_ISSOCK(m) ? "a socket" : S_ISDIR(m) ? "a directory" : "not a regular file";
}

int wtio_read(const char *path, const wtio_limit *limit, wtio_image *out, char *err,
              size_t errlen)
{
    struct stat st;
    FILE *f;
    int rc;
    if (!out || !path) {
        set_err(err, errlen, "internal error: NULL argument");
        return -1;
    }
    wtio_image_init(out);
    if (stat(path, &st) != 0) {
        set_err(err, errlen, "cannot read '%s': %s", path, strerror(errno));
        return -1;
    }
    if (S_ISDIR(st.st_mode)) {
        set_err(err, errlen, "cannot read '%s': is a directory", path);
        return -1;
    }
    if (!S_ISREG(st.st_mode)) {
        /* A FIFO or device would block or never end. */
        set_err(err, errlen, "cannot read '%s': is %s; give an image file", path,
                file_kind(st.st_mode));
        return -1;
    }
    if (access(path, R_OK) != 0) {
        set_err(err, errlen, "cannot read '%s': %s", path, strerror(errno));
        return -1;
    }
    f = S_ISREG(st.st_mode) ? fopen(path, "rb") : NULL;
    if (S_ISREG(st.st_mode) && !f) {
        set_err(err, errlen, "cannot read '%s': %s", path, strerror(errno));
        return -1;
    }
    if (f && is_pfm(f)) {
        rc = read_pfm(f, path, limit, out, err, errlen);
        fclose(f);
        return rc;
    }
    if (f)
        fclose(f);
    if (!module_load()) {
        set_err(err, errlen, "cannot read '%s': OpenImageIO could not be loaded: %s", path,
                oiio.why);
        return -1;
    }
    return oiio.read(path, limit, wtio_check_header, out, err, errlen);
}

void wtio_image_init(wtio_image *img)
{
    memset(img, 0, sizeof *img);
    img->type = WTIO_TYPE_FLOAT;
    img->alpha_channel = -1;
    img->alpha_associated = 1;
    img->orientation = 1;
}

void wtio_image_free(wtio_image *img)
{
    if (!img)
        return;
    free(img->pixels);
    /* meta is only ever made by the module, so it is loaded when set. */
    if (img->meta && oiio.ok)
        oiio.meta_free(img->meta);
    wtio_image_init(img);
}

const char *wtio_extension(const char *path)
{
    const char *slash, *name, *dot;
    if (!path)
        return "";
    slash = strrchr(path, '/');
    name = slash ? slash + 1 : path;
    dot = strrchr(name, '.');
    return !dot || dot == name ? "" : dot;
}

static int is_pfm_name(const char *path)
{
    const char *e = wtio_extension(path);
    return strlen(e) == 4 && e[0] == '.' && tolower((unsigned char)e[1]) == 'p' &&
           tolower((unsigned char)e[2]) == 'f' && tolower((unsigned char)e[3]) == 'm';
}

wtio_kind wtio_output_kind(const char *path)
{
    if (is_pfm_name(path))
        return WTIO_KIND_FLOAT;
    if (!*wtio_extension(path) || !module_load())
        return WTIO_KIND_UNKNOWN;
    return (wtio_kind)oiio.output_kind(path);
}

int wtio_resolve_target(const char *path, char *real, size_t cap, char *err, size_t errlen)
{
    char cur[PATH_MAX], link[PATH_MAX];
    int hops;
    if (snprintf(cur, sizeof cur, "%s", path) >= (int)sizeof cur) {
        set_err(err, errlen, "cannot write '%.200s...': the name is longer than %d bytes",
                path, PATH_MAX - 1);
        return -1;
    }
    for (hops = 0; hops < 40; hops++) {
        struct stat st;
        ssize_t n;
        if (lstat(cur, &st) != 0 || !S_ISLNK(st.st_mode)) {
            if (snprintf(real, cap, "%s", cur) >= (int)cap) {
                set_err(err, errlen, "cannot write '%s': the link's target is too long", path);
                return -1;
            }
            return 0;
        }
        n = readlink(cur, link, sizeof link - 1);
        if (n < 0) {
            set_err(err, errlen, "cannot write '%s': reading the link: %s", path, strerror(errno));
            return -1;
        }
        link[n] = '\0';
        if (link[0] == '/' || !strrchr(cur, '/')) {
            if (snprintf(cur, sizeof cur, "%s", link) >= (int)sizeof cur)
                break;
        } else {
            char next[PATH_MAX];
            const int dirlen = (int)(strrchr(cur, '/') - cur + 1);
            if (snprintf(next, sizeof next, "%.*s%s", dirlen, cur, link) >= (int)sizeof next)
                break;
            memcpy(cur, next, sizeof next);
        }
    }
    set_err(err, errlen, "cannot write '%s': too many levels of symbolic links, or a target "
            "name too long", path);
    return -1;
}

/* For every format, before either writer and before any work: the target
 * (links followed: wtio_resolve_target) is a file name in an existing,
 * writable directory, not a directory or special file, not read-only, and
 * its name leaves room for the temporary one. `shown` is the name the user
 * gave, for messages. */
static int check_target(const char *shown, const char *path, char *err, size_t errlen)
{
    struct stat st;
    const char *slash = strrchr(path, '/');
    char dir[PATH_MAX], tmp[PATH_MAX];
    long name_max;
    if (!*path || (slash && slash[1] == '\0')) {
        set_err(err, errlen, "cannot write '%s': not a file name", shown);
        return -1;
    }
    if (stat(path, &st) == 0) {
        if (!S_ISREG(st.st_mode)) {
            set_err(err, errlen, "cannot write '%s': is %s", shown, file_kind(st.st_mode));
            return -1;
        }
        /* Even where the owner (root) could: a file nobody may write is kept. */
        if ((st.st_mode & 0222) == 0 || access(path, W_OK) != 0) {
            set_err(err, errlen, "cannot write '%s': the file is read-only (mode %04o); make it "
                    "writable or remove it first", shown, (unsigned)(st.st_mode & 07777));
            return -1;
        }
    }
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else if (slash == path)
        snprintf(dir, sizeof dir, "/");
    else
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    if (stat(dir, &st) != 0) {
        set_err(err, errlen, "cannot write '%s': directory '%s': %s", shown, dir, strerror(errno));
        return -1;
    }
    if (!S_ISDIR(st.st_mode)) {
        set_err(err, errlen, "cannot write '%s': '%s' is not a directory", shown, dir);
        return -1;
    }
    if (access(dir, W_OK | X_OK) != 0) {
        set_err(err, errlen, "cannot write '%s': directory '%s': %s", shown, dir, strerror(errno));
        return -1;
    }
    name_max = pathconf(dir, _PC_NAME_MAX);
    if (name_max > 0 && strlen(slash ? slash + 1 : path) > (size_t)name_max) {
        set_err(err, errlen, "cannot write '%s': the file name has %zu bytes; this file system "
                "allows %ld", shown, strlen(slash ? slash + 1 : path), name_max);
        return -1;
    }
    if (!wtof_temp_name(path, tmp, sizeof tmp) ||
        (name_max > 0 && strlen(strrchr(tmp, '/') ? strrchr(tmp, '/') + 1 : tmp) > (size_t)name_max)) {
        set_err(err, errlen, "cannot write '%s': the name is too long for wavetex's temporary "
                "file beside it (.wavetex-PID and the extension)", shown);
        return -1;
    }
    return 0;
}

int wtio_check_target(const char *path, char *err, size_t errlen)
{
    char real[PATH_MAX];
    if (wtio_resolve_target(path, real, sizeof real, err, errlen) != 0)
        return -1;
    return check_target(path, real, err, errlen);
}

/* PFM into tmp (cli/out_file.h names and removes it); 0 or -1 with a message. */
static int write_pfm(const char *path, const char *tmp, const float *pixels, int width,
                     int height, int channels, char *err, size_t errlen)
{
    const size_t row = (size_t)width * (size_t)channels;
    FILE *f;
    int ok, y, e;
    if (channels != 1 && channels != 3) {
        set_err(err, errlen, "cannot write '%s': PFM holds 1 or 3 channels, not %d; use .exr or .tif",
                path, channels);
        return -1;
    }
    f = fopen(tmp, "wb");
    if (!f) {
        set_err(err, errlen, "cannot write '%s': cannot create the file: %s", path,
                strerror(errno));
        return -1;
    }
    ok = fprintf(f, "%s\n%d %d\n%s\n", channels == 1 ? "Pf" : "PF", width, height,
                 host_little() ? "-1.0" : "1.0") > 0;
    for (y = height - 1; ok && y >= 0; --y)
        ok = fwrite(pixels + (size_t)y * row, sizeof(float), row, f) == row;
    e = errno;
    /* fclose flushes what stdio still holds: its failure is the write's */
    if (fclose(f) != 0 && ok) {
        ok = 0;
        e = errno;
    }
    if (!ok) {
        set_err(err, errlen, "cannot write '%s': %s", path, strerror(e));
        return -1;
    }
    return 0;
}

const char *wtio_type_name(wtio_type t)
{
    static const char *const names[] = { "auto", "uint8", "uint16", "half", "float", "other" };
    return t >= WTIO_TYPE_AUTO && t <= WTIO_TYPE_OTHER ? names[t] : "other";
}

/* Extension in lower case into buf ("" when none or too long). */
static void lower_extension(const char *path, char *buf, size_t cap)
{
    const char *e = wtio_extension(path);
    size_t i;
    buf[0] = '\0';
    if (strlen(e) >= cap)
        return;
    for (i = 0; e[i]; ++i)
        buf[i] = (char)tolower((unsigned char)e[i]);
    buf[i] = '\0';
}

static int ext_in(const char *ext, const char *const *list)
{
    for (; *list; ++list)
        if (strcmp(ext, *list) == 0)
            return 1;
    return 0;
}

/* Formats whose writers store 8 bits only; their alpha, where they have
 * one, is unassociated. */
static const char *const eight_bit[] = { ".jpg", ".jpeg", ".bmp", ".gif", ".ico", ".webp",
                                         ".tga", NULL };

int wtio_output_types(const char *path)
{
    static const char *const to_16[] = { ".png", ".ppm", ".pgm", ".pnm", NULL };
    const int u8 = WTIO_TYPE_BIT(WTIO_TYPE_UINT8), u16 = WTIO_TYPE_BIT(WTIO_TYPE_UINT16);
    const int hf = WTIO_TYPE_BIT(WTIO_TYPE_HALF), fl = WTIO_TYPE_BIT(WTIO_TYPE_FLOAT);
    char ext[16];
    lower_extension(path, ext, sizeof ext);
    if (strcmp(ext, ".pfm") == 0)
        return fl;
    if (strcmp(ext, ".exr") == 0)
        return hf | fl;
    if (strcmp(ext, ".tif") == 0 || strcmp(ext, ".tiff") == 0)
        return u8 | u16 | hf | fl;
    if (ext_in(ext, to_16))
        return u8 | u16;
    if (ext_in(ext, eight_bit))
        return u8;
    /* Any other writer (.hdr ...) is handed float32 and stores what it can. */
    return wtio_output_kind(path) == WTIO_KIND_UNKNOWN ? 0 : fl;
}

wtio_type wtio_output_type_for(const char *path, wtio_type in)
{
    /* The input's type, else the nearest that holds at least its precision,
     * else the most precise the format has. */
    static const wtio_type order[6][4] = {
        { WTIO_TYPE_FLOAT, WTIO_TYPE_HALF, WTIO_TYPE_UINT16, WTIO_TYPE_UINT8 }, /* auto */
        { WTIO_TYPE_UINT8, WTIO_TYPE_UINT16, WTIO_TYPE_HALF, WTIO_TYPE_FLOAT },
        { WTIO_TYPE_UINT16, WTIO_TYPE_FLOAT, WTIO_TYPE_HALF, WTIO_TYPE_UINT8 },
        { WTIO_TYPE_HALF, WTIO_TYPE_FLOAT, WTIO_TYPE_UINT16, WTIO_TYPE_UINT8 },
        { WTIO_TYPE_FLOAT, WTIO_TYPE_HALF, WTIO_TYPE_UINT16, WTIO_TYPE_UINT8 },
        { WTIO_TYPE_FLOAT, WTIO_TYPE_HALF, WTIO_TYPE_UINT16, WTIO_TYPE_UINT8 }, /* other */
    };
    const int mask = wtio_output_types(path);
    int i;
    if (in < WTIO_TYPE_AUTO || in > WTIO_TYPE_OTHER)
        in = WTIO_TYPE_FLOAT;
    for (i = 0; i < 4; ++i)
        if (mask & WTIO_TYPE_BIT(order[in][i]))
            return order[in][i];
    return WTIO_TYPE_FLOAT;
}

int wtio_output_alpha_unassociated(const char *path)
{
    char ext[16];
    lower_extension(path, ext, sizeof ext);
    return strcmp(ext, ".png") == 0 || ext_in(ext, eight_bit);
}

int wtio_write(const char *path, const float *pixels, int width, int height, int channels,
               char *err, size_t errlen)
{
    return wtio_write_ex(path, pixels, width, height, channels, NULL, err, errlen);
}

/* The module's encoded bytes into the temporary (cli/out_file.h). */
static int sink_to_temp(void *tmp, const void *bytes, size_t n)
{
    return wtof_write((const char *)tmp, bytes, n);
}

/* Why a write may have failed where the writer did not say: the file at
 * the size limit (`ulimit -f`; a writer that seeks may stop short of it,
 * so a limit below the image's raw size counts too), or the file system
 * full. 0: neither. */
static int write_cause(const char *tmp, double raw_bytes)
{
    struct statvfs fs;
    struct stat st;
    struct rlimit rl;
    char dir[PATH_MAX];
    const char *slash = strrchr(tmp, '/');
    if (stat(tmp, &st) == 0 && getrlimit(RLIMIT_FSIZE, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY &&
        ((rlim_t)st.st_size >= rl.rlim_cur || raw_bytes >= (double)rl.rlim_cur))
        return EFBIG;
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else
        snprintf(dir, sizeof dir, "%.*s", slash == tmp ? 1 : (int)(slash - tmp), tmp);
    if (statvfs(dir, &fs) == 0 && fs.f_bavail == 0)
        return ENOSPC;
    return 0;
}

/* The writers proper, on the resolved target, into tmp. */
static int write_resolved(const char *path, const char *tmp, const float *pixels, int width,
                          int height, int channels, const wtio_write_opts *opts, char *err,
                          size_t errlen)
{
    wtio_write_opts o;
    if (is_pfm_name(path))
        return write_pfm(path, tmp, pixels, width, height, channels, err, errlen);
    if (!module_load()) {
        set_err(err, errlen, "cannot write '%s': OpenImageIO could not be loaded: %s", path,
                oiio.why);
        return -1;
    }
    if (opts) {
        o = *opts;
    } else {
        /* wtio_write: 8 bits for the 8-bit formats, float32 for the others,
         * alpha as given. */
        memset(&o, 0, sizeof o);
        o.alpha_channel = -1;
        o.alpha_associated = 0;
    }
    if (o.type == WTIO_TYPE_AUTO)
        o.type = opts ? wtio_output_type_for(path, WTIO_TYPE_AUTO)
                      : (wtio_output_kind(path) == WTIO_KIND_INTEGER ? WTIO_TYPE_UINT8
                                                                    : WTIO_TYPE_FLOAT);
    return oiio.write(path, tmp, pixels, width, height, channels, &o, sink_to_temp,
                      (void *)(uintptr_t)tmp, err, errlen);
}

/* Written, flushed to the disk, given the old file's permissions, renamed:
 * every step checked, and on any failure the temporary removed and the
 * file system's reason named. */
static int write_complete(const char *path, const char *real, const float *pixels, int width,
                          int height, int channels, const wtio_write_opts *opts, char *err,
                          size_t errlen)
{
    char tmp[PATH_MAX + 64];
    struct stat old;
    const int existed = stat(real, &old) == 0;
    int e;
    if (wtof_begin(real, tmp, sizeof tmp) != 0) {
        set_err(err, errlen, "cannot write '%s': the name is too long", path);
        return -1;
    }
    if (write_resolved(real, tmp, pixels, width, height, channels, opts, err, errlen) != 0) {
        const int cause = write_cause(tmp, (double)width * height * channels * sizeof(float));
        const size_t len = err ? strlen(err) : 0;
        if (cause && err && !strstr(err, strerror(cause)))
            set_err(err + len, errlen - len, " (%s)", strerror(cause));
        wtof_abandon(tmp);
        return -1;
    }
    e = wtof_sync(tmp);
    /* The new file replaces the old one: it keeps the old one's permissions. */
    if (e == 0 && existed && chmod(tmp, old.st_mode & 07777) != 0) {
        set_err(err, errlen, "cannot write '%s': could not keep its permissions %04o: %s", path,
                (unsigned)(old.st_mode & 07777), strerror(errno));
        wtof_abandon(tmp);
        return -1;
    }
    if (e == 0)
        e = wtof_commit(tmp, real);
    if (e != 0) {
        set_err(err, errlen, "cannot write '%s': %s", path, strerror(e));
        wtof_abandon(tmp);
        return -1;
    }
    return 0;
}

int wtio_write_ex(const char *path, const float *pixels, int width, int height, int channels,
                  const wtio_write_opts *opts, char *err, size_t errlen)
{
    char real[PATH_MAX];
    if (!path) {
        set_err(err, errlen, "internal error: NULL path");
        return -1;
    }
    if (width <= 0 || height <= 0 || channels <= 0 || !pixels) {
        set_err(err, errlen, "cannot write '%s': empty image", path);
        return -1;
    }
    /* A link is written through: the file it names is replaced, as `cp`
     * and a shell's redirection do, and the link stays a link. */
    if (wtio_resolve_target(path, real, sizeof real, err, errlen) != 0 ||
        check_target(path, real, err, errlen) != 0)
        return -1;
    if (opts && opts->type != WTIO_TYPE_AUTO &&
        !(wtio_output_types(path) & WTIO_TYPE_BIT(opts->type))) {
        set_err(err, errlen, "cannot write '%s': its format does not hold %s pixels", path,
                wtio_type_name(opts->type));
        return -1;
    }
    return write_complete(path, real, pixels, width, height, channels, opts, err, errlen);
}

int wtio_warp_peer(const float *texels, int width, int height, int channels, const double h[9],
                   int wrap, double sigma, double radius, int out_w, int out_h, int threads,
                   float *out, double *ms, char *err, size_t errlen)
{
    if (!module_load()) {
        set_err(err, errlen, "OpenImageIO's warp needs the module: %s", oiio.why);
        return -1;
    }
    return oiio.warp(texels, width, height, channels, h, wrap, sigma, radius, out_w, out_h,
                     threads, out, ms, err, errlen);
}
