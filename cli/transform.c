/* warp's mapping options as text: the common transforms (--rotate,
 * --scale, --translate, --affine), each parsed into a 2x3 affine matrix
 * while the options are read, so a bad value is refused before IN is (the
 * homography is composed once the input and output sizes are known: the
 * centre convention needs them), and --perspective's point pairs. */
#include "cli.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const transform_options[] = { "--rotate", "--scale", "--translate",
                                                  "--affine" };

/* The largest --scale factor: far beyond any useful magnification, and a
 * bound that keeps the composed matrix finite for a few dozen of them. */
#define MAX_SCALE 1e6

/* cos and sin of an angle in degrees, exact at multiples of 90 degrees, so
 * that --rotate 90 permutes the texels instead of mixing them with the
 * 6e-17 that cos(pi / 2) gives. */
static void cos_sin_degrees(double deg, double *c, double *s)
{
    static const double quarter[4][2] = { { 1, 0 }, { 0, 1 }, { -1, 0 }, { 0, -1 } };
    const double pi = 3.14159265358979323846;
    double r = fmod(deg, 360.0);
    if (r < 0)
        r += 360.0;
    if (r == 0.0 || r == 90.0 || r == 180.0 || r == 270.0) {
        const int q = (int)(r / 90.0);
        *c = quarter[q][0];
        *s = quarter[q][1];
        return;
    }
    *c = cos(r * (pi / 180.0));
    *s = sin(r * (pi / 180.0));
}

/* --scale S or SXxSY (x as in --size), each in (0, MAX_SCALE]. */
static int parse_scale(const char *text, double *sx, double *sy)
{
    const char *x = strchr(text, 'x');
    char part[128];
    size_t len;
    if (x == NULL) {
        if (cli_parse_positive("--scale", text, MAX_SCALE, 1, sx) != 0)
            return -1;
        *sy = *sx;
        return 0;
    }
    len = (size_t)(x - text);
    if (len >= sizeof part) {
        cli_usage_error("--scale: expected S or SXxSY, e.g. 2 or 2x0.5, got '%s'", text);
        return -1;
    }
    memcpy(part, text, len);
    part[len] = '\0';
    if (cli_parse_positive("--scale (x)", part, MAX_SCALE, 1, sx) != 0 ||
        cli_parse_positive("--scale (y)", x + 1, MAX_SCALE, 1, sy) != 0)
        return -1;
    return 0;
}

static void set_affine(double m[6], double a, double b, double c, double d, double e,
                       double f)
{
    m[0] = a;
    m[1] = b;
    m[2] = c;
    m[3] = d;
    m[4] = e;
    m[5] = f;
}

int cli_transform_add(cli_transforms *t, cli_transform_kind kind, const char *text)
{
    static const char *const xy_names[] = { "x", "y" };
    static const char *const affine_names[] = { "a", "b", "c", "d", "e", "f" };
    cli_transform *op;
    double v[6], c, s;
    int n;
    if (t->count >= CLI_MAX_TRANSFORMS) {
        cli_usage_error("%s: at most %d transforms (--rotate, --scale, --translate, --affine) "
                        "may be given",
                        transform_options[kind], CLI_MAX_TRANSFORMS);
        return -1;
    }
    op = &t->op[t->count];
    op->kind = kind;
    op->text = text;
    switch (kind) {
    case CLI_TRANSFORM_ROTATE:
        if (cli_parse_double("--rotate", text, -HUGE_VAL, HUGE_VAL, &v[0]) != 0)
            return -1;
        cos_sin_degrees(v[0], &c, &s);
        set_affine(op->m, c, -s, 0, s, c, 0);
        break;
    case CLI_TRANSFORM_SCALE:
        if (parse_scale(text, &v[0], &v[1]) != 0)
            return -1;
        set_affine(op->m, v[0], 0, 0, 0, v[1], 0);
        break;
    case CLI_TRANSFORM_TRANSLATE:
        if (cli_parse_double_list("--translate", text, -HUGE_VAL, HUGE_VAL, xy_names, v, 2,
                                  &n) != 0)
            return -1;
        if (n != 2) {
            cli_usage_error("--translate: expected X,Y (two comma-separated numbers, in output "
                            "pixels), got %d",
                            n);
            return -1;
        }
        set_affine(op->m, 1, 0, v[0], 0, 1, v[1]);
        break;
    case CLI_TRANSFORM_AFFINE:
        if (cli_parse_double_list("--affine", text, -HUGE_VAL, HUGE_VAL, affine_names, v, 6,
                                  &n) != 0)
            return -1;
        if (n != 6) {
            cli_usage_error("--affine: expected 6 comma-separated numbers a,b,c,d,e,f "
                            "(X = a u + b v + c, Y = d u + e v + f), got %d",
                            n);
            return -1;
        }
        memcpy(op->m, v, sizeof op->m);
        break;
    }
    ++t->count;
    return 0;
}

/* c = a * b, 3x3 row-major. */
static void mul3(const double a[9], const double b[9], double c[9])
{
    double r[9];
    int i, j;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            r[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    memcpy(c, r, sizeof r);
}

void cli_transform_homography(const cli_transforms *t, int origin_corner, size_t w, size_t h,
                              size_t out_w, size_t out_h, double hom[9])
{
    double a[9] = { 0, 0, 0, 0, 0, 0, 0, 0, 1 };
    int i, k;
    for (i = 0; i < 9; ++i)
        hom[i] = i % 4 == 0 ? 1.0 : 0.0;
    /* M = A_n ... A_1: the first given acts on the texture first. */
    for (k = 0; k < t->count; ++k) {
        memcpy(a, t->op[k].m, 6 * sizeof a[0]);
        mul3(a, hom, hom);
    }
    if (!origin_corner) {
        /* About the centres: T(out_w/2, out_h/2) M T(-w/2, -h/2). */
        const double to_centre[9] = { 1, 0, -0.5 * (double)w, 0, 1, -0.5 * (double)h, 0, 0, 1 };
        const double from_centre[9] = { 1, 0, 0.5 * (double)out_w, 0, 1, 0.5 * (double)out_h,
                                        0, 0, 1 };
        mul3(hom, to_centre, hom);
        mul3(from_centre, hom, hom);
    }
}

void cli_transform_describe(const cli_transforms *t, char *buf, size_t cap)
{
    size_t used = 0;
    int k;
    buf[0] = '\0';
    for (k = 0; k < t->count; ++k) {
        const int n = snprintf(buf + used, cap - used, "%s%s %s", k ? " " : "",
                               transform_options[t->op[k].kind], t->op[k].text);
        if (n < 0 || (size_t)n >= cap - used)
            break;
        used += (size_t)n;
    }
}

const char *cli_transform_option(cli_transform_kind kind)
{
    return transform_options[kind];
}

/* ImageMagick's "u1,v1,x1,y1,...,u4,v4,x4,y4" (what convert -distort
 * Perspective takes): 16 numbers, each texture point then its output point. */
static int parse_perspective_commas(const char *word, size_t len, double src[8],
                                    double dst[8])
{
    static const char *const names[16] = { "u1", "v1", "x1", "y1", "u2", "v2", "x2", "y2",
                                            "u3", "v3", "x3", "y3", "u4", "v4", "x4", "y4" };
    double v[16];
    char *buf;
    size_t i;
    int n = 1, k, bad;
    for (i = 0; i < len; ++i)
        n += word[i] == ',';
    if (n != 16) {
        cli_usage_error("--perspective: expected 16 comma-separated numbers "
                        "u1,v1,x1,y1,...,u4,v4,x4,y4 (each texture point, then the output "
                        "point it goes to) or 4 pairs 'u,v x,y'; got %d values",
                        n);
        return -1;
    }
    if ((buf = malloc(len + 1)) == NULL) {
        /* Not a usage error: exit 1 at once (nothing is written yet). */
        cli_error("--perspective: out of memory");
        exit(CLI_EXIT_FAILURE);
    }
    memcpy(buf, word, len);
    buf[len] = '\0';
    bad = cli_parse_double_list("--perspective", buf, -HUGE_VAL, HUGE_VAL, names, v, 16, &n);
    free(buf);
    if (bad != 0)
        return -1;
    for (k = 0; k < 4; ++k) {
        src[2 * k] = v[4 * k];
        src[2 * k + 1] = v[4 * k + 1];
        dst[2 * k] = v[4 * k + 2];
        dst[2 * k + 1] = v[4 * k + 3];
    }
    return 0;
}

/* "u,v x,y  u,v x,y  u,v x,y  u,v x,y" -> src[8], dst[8]: 8 points, each two
 * comma-separated numbers, separated by white space; or, one word with more
 * than one comma, ImageMagick's all-comma form. */
int cli_parse_perspective(const char *text, double src[8], double dst[8])
{
    static const char *const coords[2][2] = { { "u", "v" }, { "x", "y" } };
    const char *p = text;
    char token[128], label[96];
    int points = 0, k;
    {
        /* One word (white space around it aside) with two commas or more. */
        const char *word = text, *end;
        size_t i, len, commas = 0;
        int space = 0;
        while (isspace((unsigned char)*word))
            ++word;
        end = word + strlen(word);
        while (end > word && isspace((unsigned char)end[-1]))
            --end;
        len = (size_t)(end - word);
        for (i = 0; i < len; ++i) {
            space |= isspace((unsigned char)word[i]);
            commas += word[i] == ',';
        }
        if (!space && commas >= 2)
            return parse_perspective_commas(word, len, src, dst);
    }
    while (*p != '\0') {
        const char *start;
        char *comma;
        size_t len;
        while (isspace((unsigned char)*p))
            ++p;
        if (*p == '\0')
            break;
        start = p;
        while (*p != '\0' && !isspace((unsigned char)*p))
            ++p;
        len = (size_t)(p - start);
        if (points >= 8) {
            ++points;
            continue; /* only counted, for the message */
        }
        if (len >= sizeof token) {
            cli_usage_error("--perspective: pair %d, %s point is too long", points / 2 + 1,
                            points % 2 ? "output" : "texture");
            return -1;
        }
        memcpy(token, start, len);
        token[len] = '\0';
        comma = strchr(token, ',');
        if (comma == NULL || strchr(comma + 1, ',') != NULL) {
            cli_usage_error("--perspective: pair %d, %s point '%s': expected two numbers 'a,b'",
                            points / 2 + 1, points % 2 ? "output" : "texture", token);
            return -1;
        }
        *comma = '\0';
        for (k = 0; k < 2; ++k) {
            double *dest = points % 2 ? &dst[points - 1 + k] : &src[points + k];
            snprintf(label, sizeof label, "--perspective (pair %d, %s)", points / 2 + 1,
                     coords[points % 2][k]);
            if (cli_parse_double(label, k ? comma + 1 : token, -HUGE_VAL, HUGE_VAL, dest) != 0)
                return -1;
        }
        ++points;
    }
    if (points != 8) {
        cli_usage_error("--perspective: expected 4 pairs 'u,v x,y' (a texture point, then the "
                        "output point), 8 points in all; got %d",
                        points);
        return -1;
    }
    return 0;
}
