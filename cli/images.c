/* Image helpers shared by the commands: read, check, write, with messages. */
#include "cli.h"
#include "option_table.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

/* --max-pixels' help and range quote these. */
typedef char cli_max_pixels_is_2_to_the_28[WT_MAX_PIXELS == 268435456 ? 1 : -1];

int cli_input_limit(const cli_opts *o, wtio_limit *limit)
{
    const char *env = getenv("WAVETEX_MAX_PIXELS");
    long v = WTIO_DEFAULT_MAX_PIXELS;
    if (cli_opt_given(o, CLI_O_MAX_PIXELS))
        v = cli_opt_long(o, CLI_O_MAX_PIXELS, v);
    else if (env != NULL && *env != '\0' && /* empty: unset, as WAVETEX_WORK_LIMIT */
             cli_parse_long("WAVETEX_MAX_PIXELS", env, 1, (long)WT_MAX_PIXELS, &v) != 0)
        return CLI_EXIT_USAGE;
    limit->max_pixels = (unsigned long long)v;
    return CLI_EXIT_OK;
}

int cli_read_image(const char *path, const wtio_limit *limit, wtio_image *img)
{
    char err[1024];
    if (wtio_read(path, limit, img, err, sizeof err) != 0) {
        cli_error("%s", err);
        return CLI_EXIT_FAILURE;
    }
    return CLI_EXIT_OK;
}

int cli_check_channels(const char *path, const wtio_image *img)
{
    if (img->channels < 1 || img->channels > 4) {
        cli_error("'%s' has %d channels; wavetex handles 1 to 4", path, img->channels);
        return CLI_EXIT_FAILURE;
    }
    return CLI_EXIT_OK;
}

int cli_check_finite(const char *path, const wtio_image *img)
{
    const size_t c = (size_t)img->channels;
    const size_t n = (size_t)img->width * (size_t)img->height * c;
    size_t i;
    for (i = 0; i < n; ++i) {
        const float v = img->pixels[i];
        if (!isfinite(v)) {
            const size_t pixel = i / c;
            cli_error("'%s': pixel (x=%zu, y=%zu) channel %zu is %s; only finite values "
                      "can be transformed",
                      path, pixel % (size_t)img->width, pixel / (size_t)img->width, i % c,
                      isnan(v) ? "NaN" : (v > 0 ? "+infinity" : "-infinity"));
            return CLI_EXIT_FAILURE;
        }
    }
    return CLI_EXIT_OK;
}

int cli_check_out_path(const char *in, const char *out)
{
    struct stat a, b;
    if (in && (strcmp(in, out) == 0 ||
               (stat(in, &a) == 0 && stat(out, &b) == 0 && a.st_dev == b.st_dev &&
                a.st_ino == b.st_ino)))
        return cli_usage_error("OUT '%s' is the input file; choose another output", out);
    return cli_check_target(out);
}

/* Where path would be written: links followed (wtio_resolve_target), its
 * directory (stat) and its name in it. 0 when the directory is not there. */
static int written_at(const char *path, struct stat *dir, char *name, size_t cap)
{
    char real[PATH_MAX];
    char *slash;
    if (wtio_resolve_target(path, real, sizeof real, NULL, 0) != 0)
        return 0;
    slash = strrchr(real, '/');
    if (snprintf(name, cap, "%s", slash ? slash + 1 : real) >= (int)cap)
        return 0;
    if (slash)
        slash[slash == real] = '\0';   /* "/x" is in "/" */
    return stat(slash ? real : ".", dir) == 0;
}

int cli_same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    char na[PATH_MAX], nb[PATH_MAX];
    if (strcmp(a, b) == 0)
        return 1;
    if (stat(a, &sa) == 0 && stat(b, &sb) == 0)
        return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
    /* one is still to be made: the same name in the same directory */
    return written_at(a, &sa, na, sizeof na) && written_at(b, &sb, nb, sizeof nb) &&
           sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino && strcmp(na, nb) == 0;
}

int cli_check_distinct_files(const char *const names[], const char *const labels[], int n)
{
    int i, j;
    for (i = 0; i < n; ++i)
        for (j = i + 1; j < n; ++j)
            if (names[i] && names[j] && cli_same_file(names[i], names[j]))
                return cli_usage_error("%s '%s' and %s '%s' are the same file; give "
                                       "each its own name", labels[i], names[i], labels[j],
                                       names[j]);
    return CLI_EXIT_OK;
}

int cli_check_target(const char *out)
{
    char err[1024];
    if (wtio_check_target(out, err, sizeof err) != 0) {
        cli_error("%s", err);
        return CLI_EXIT_FAILURE;
    }
    return CLI_EXIT_OK;
}

int cli_check_output_channels(const char *out, int channels)
{
    /* Formats whose writers hold only some channel counts, checked before
     * the work: JPEG would turn 2 channels into RGB and drop a 4th, HDR
     * refuses anything but RGB only once the image is computed. */
    static const struct {
        const char *ext, *name, *holds, *instead;
        int mask; /* bit c: c channels held */
    } limits[] = {
        { ".pfm", "PFM", "1 or 3", ".exr or .tif", (1 << 1) | (1 << 3) },
        { ".jpg", "JPEG", "1 or 3", ".png, .exr or .tif", (1 << 1) | (1 << 3) },
        { ".jpeg", "JPEG", "1 or 3", ".png, .exr or .tif", (1 << 1) | (1 << 3) },
        { ".hdr", "HDR", "3", ".exr or .tif", 1 << 3 },
    };
    const char *ext = wtio_extension(out);
    size_t k;
    for (k = 0; k < sizeof limits / sizeof limits[0]; ++k) {
        const char *a = ext, *b = limits[k].ext;
        while (*a && *b && tolower((unsigned char)*a) == *b)
            ++a, ++b;
        if (*a || *b || channels < 0 || channels > 30 || (limits[k].mask & (1 << channels)))
            continue;
        return cli_usage_error("OUT '%s': %s holds %s channels, the image has %d; use %s", out,
                               limits[k].name, limits[k].holds, channels, limits[k].instead);
    }
    return CLI_EXIT_OK;
}

int cli_write_image(const char *path, const float *pixels, int width, int height,
                    int channels)
{
    char err[1024];
    cli_pixels_note_format(path, channels);
    if (wtio_write(path, pixels, width, height, channels, err, sizeof err) != 0) {
        cli_error("%s", err);
        return CLI_EXIT_FAILURE;
    }
    return CLI_EXIT_OK;
}

static int make_one_dir(const char *path)
{
    struct stat st;
    if (mkdir(path, 0777) == 0)
        return 0;
    if (errno == EEXIST && stat(path, &st) == 0 && S_ISDIR(st.st_mode))
        return 0;
    if (errno == EEXIST)
        errno = ENOTDIR;
    return -1;
}

int cli_make_dirs(const char *path)
{
    size_t len = strlen(path);
    char *buf;
    size_t i;
    if (len == 0) {
        cli_error("empty directory name");
        return CLI_EXIT_FAILURE;
    }
    buf = malloc(len + 1);
    if (buf == NULL) {
        cli_error("out of memory");
        return CLI_EXIT_FAILURE;
    }
    memcpy(buf, path, len + 1);
    for (i = 1; i <= len; ++i) {
        if (buf[i] == '/' || buf[i] == '\0') {
            const char saved = buf[i];
            if (i > 0 && buf[i - 1] == '/')
                continue; /* "a//b" */
            buf[i] = '\0';
            if (make_one_dir(buf) != 0) {
                cli_error("cannot create directory '%s': %s", buf, strerror(errno));
                free(buf);
                return CLI_EXIT_FAILURE;
            }
            buf[i] = saved;
        }
    }
    free(buf);
    return CLI_EXIT_OK;
}

int cli_take_in_out(int argc, char **argv, const char **in, const char **out)
{
    if (argc - optind < 2)
        return cli_usage_error(argc - optind == 0 ? "missing IN and OUT" : "missing OUT");
    if (argc - optind > 2)
        return cli_usage_error("unexpected argument '%s'", argv[optind + 2]);
    *in = argv[optind];
    *out = argv[optind + 1];
    return CLI_EXIT_OK;
}

int cli_check_output_format(const char *out)
{
    const char *ext;
    if (wtio_output_kind(out) != WTIO_KIND_UNKNOWN)
        return CLI_EXIT_OK;
    ext = wtio_extension(out);
    if (ext[0] == '\0') {
        struct stat st;
        /* a directory has no extension either: say what it is (exit 1, as
         * for a directory whose name has one, cli_check_target) */
        if (stat(out, &st) == 0 && S_ISDIR(st.st_mode)) {
            cli_error("cannot write '%s': is a directory", out);
            return CLI_EXIT_FAILURE;
        }
        if (*out && out[strlen(out) - 1] == '/')
            return cli_usage_error("OUT '%s' names a directory, not a file", out);
        return cli_usage_error("OUT '%s' has no extension to choose an image format", out);
    }
    if (wtio_unavailable()) {
        /* An installation problem, not a usage one. */
        cli_error("OUT '%s': '%s' files need OpenImageIO, which could not be loaded: %s", out,
                  ext, wtio_unavailable());
        return CLI_EXIT_FAILURE;
    }
    return cli_usage_error("OUT '%s': no image format writes '%s' files", out, ext);
}

int cli_check_texture_levels(size_t w, size_t h, int wrap, long levels_opt)
{
    size_t pw = w, ph = h;
    int max_levels = wt_texture_levels_max(w, h, (wt_wrap)wrap, &pw, &ph);
    if (levels_opt <= max_levels)
        return CLI_EXIT_OK;
    return cli_usage_error("--levels %ld: a %zux%zu period allows at most %d level%s (" CLI_TEXTURE_LEVEL_RULE ")",
                           levels_opt, pw, ph, max_levels, max_levels == 1 ? "" : "s");
}
