/* Pixels as files hold them (cli/cli.h): colour encoding and alpha.
 *
 * A resampling filter averages its inputs, and an average means something
 * only for linear light with associated alpha: averaging sRGB-encoded
 * values darkens a fine black and white pattern (its mean 0.5 encodes to
 * 0.735, not 0.5), and averaging unassociated colour lets the colour of
 * fully transparent texels bleed into the edges of opaque ones. So the
 * warp decodes what it reads into that form and encodes its result back
 * into the convention of the output format, as OpenImageIO's own
 * conversions (oiio:ColorSpace, oiio:UnassociatedAlpha) describe them. */
#include "cli.h"
#include "option_table.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

void cli_pixel_opts_from_options(cli_pixel_opts *p, const cli_opts *o)
{
    p->premultiply = !cli_opt_given(o, CLI_O_NO_PREMULTIPLY);
    /* --colorspace's choices are in cli_colorspace's order, --type's in
     * wtio_type's from WTIO_TYPE_UINT8 */
    p->colorspace = (cli_colorspace)cli_opt_index(o, CLI_O_COLORSPACE, CLI_CS_AUTO);
    p->type = cli_opt_given(o, CLI_O_TYPE)
                  ? (wtio_type)(WTIO_TYPE_UINT8 + cli_opt_index(o, CLI_O_TYPE, 0))
                  : WTIO_TYPE_AUTO;
}

/* "uint8, uint16" for a mask of wtio_output_types. */
static void type_list(int mask, char *buf, size_t cap)
{
    size_t used = 0;
    int t;
    buf[0] = '\0';
    for (t = WTIO_TYPE_UINT8; t <= WTIO_TYPE_FLOAT; ++t) {
        int n;
        if (!(mask & WTIO_TYPE_BIT(t)))
            continue;
        n = snprintf(buf + used, cap - used, "%s%s", used ? ", " : "",
                     wtio_type_name((wtio_type)t));
        if (n < 0 || (size_t)n >= cap - used)
            break;
        used += (size_t)n;
    }
}

int cli_pixels_check_output(const char *out, const cli_pixel_opts *o)
{
    const int mask = wtio_output_types(out);
    char list[64];
    if (o->type == WTIO_TYPE_AUTO || (mask & WTIO_TYPE_BIT(o->type)))
        return CLI_EXIT_OK;
    type_list(mask, list, sizeof list);
    return cli_usage_error("--type %s: the format of '%s' does not hold %s pixels (it holds %s)",
                           wtio_type_name(o->type), out, wtio_type_name(o->type),
                           list[0] ? list : "none wavetex knows");
}

/* The sRGB transfer functions (IEC 61966-2-1), extended to values outside
 * [0, 1] by their own formulas, so a float file forced to sRGB keeps its
 * negatives linear and its highlights on the power curve. */
static double srgb_to_linear(double v)
{
    return v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4);
}

static double linear_to_srgb(double v)
{
    return v <= 0.0031308 ? v * 12.92 : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

/* ITU-R BT.709's transfer function (what OpenImageIO's "Rec709" colour
 * space names): V = 4.5 L below L = 0.018, else 1.099 L^0.45 - 0.099; the
 * linear part serves negatives. */
static double rec709_to_linear(double v)
{
    return v < 0.081 ? v / 4.5 : pow((v + 0.099) / 1.099, 1.0 / 0.45);
}

static double linear_to_rec709(double v)
{
    return v < 0.018 ? v * 4.5 : 1.099 * pow(v, 0.45) - 0.099;
}

static double gamma_to_linear(double v, double g)
{
    return v > 0 ? pow(v, g) : v;
}

static double linear_to_gamma(double v, double g)
{
    return v > 0 ? pow(v, 1.0 / g) : v;
}

/* Lower-case copy of s into buf. */
static void lower_copy(const char *s, char *buf, size_t cap)
{
    size_t i;
    for (i = 0; s[i] && i + 1 < cap; ++i)
        buf[i] = (char)tolower((unsigned char)s[i]);
    buf[i] = '\0';
}

/* What the file's colour-space name means: 1 sRGB, 0 linear, 2 a pure
 * gamma (*gamma set), 3 BT.709's transfer, -1 a space wavetex does not
 * convert. */
static int classify_space(const char *name, double file_gamma, double *gamma)
{
    char cs[64];
    lower_copy(name, cs, sizeof cs);
    *gamma = 0;
    if (strstr(cs, "lin") != NULL || strcmp(cs, "raw") == 0 || strcmp(cs, "scene_linear") == 0)
        return 0;
    if (strstr(cs, "srgb") != NULL)
        return 1;
    if (strcmp(cs, "rec709") == 0 || strcmp(cs, "bt709") == 0 || strcmp(cs, "rec.709") == 0)
        return 3;
    if (strncmp(cs, "gamma", 5) == 0) {
        double g = file_gamma;
        if (!(g > 0)) {
            char *end;
            g = strtod(cs + 5, &end);
        }
        if (!(g > 0.1 && g < 10))
            return -1;
        *gamma = g;
        return fabs(g - 1.0) < 1e-6 ? 0 : 2;
    }
    return -1;
}

int cli_pixels_decode(const char *path, wtio_image *img, const cli_pixel_opts *o,
                      cli_pixel_state *s)
{
    const size_t c = (size_t)img->channels;
    const size_t n = (size_t)img->width * (size_t)img->height;
    const int a = img->alpha_channel >= 0 && img->alpha_channel < img->channels
                      ? img->alpha_channel
                      : -1;
    const int integer = img->type == WTIO_TYPE_UINT8 || img->type == WTIO_TYPE_UINT16;
    size_t i, k;
    int kind;
    memset(s, 0, sizeof *s);
    s->alpha_channel = a;
    s->in_type = img->type;
    if (o->colorspace == CLI_CS_SRGB) {
        kind = 1;
    } else if (o->colorspace == CLI_CS_LINEAR) {
        kind = 0;
    } else if (img->colorspace[0] == '\0') {
        kind = integer; /* what 8- and 16-bit pictures without a tag are */
    } else {
        kind = classify_space(img->colorspace, img->gamma, &s->gamma);
        if (kind < 0) {
            cli_error("'%s' says its colour space is '%s', which wavetex does not convert; "
                      "give --colorspace linear (filter the values as they are) or "
                      "--colorspace srgb",
                      path, img->colorspace);
            return CLI_EXIT_FAILURE;
        }
        /* A float file tagged sRGB is taken at its word; so is an integer
         * file tagged linear. */
    }
    s->decoded = kind != 0;
    s->rec709 = kind == 3;
    snprintf(s->space, sizeof s->space, "%s",
             kind == 1 ? "sRGB" : kind >= 2 ? img->colorspace : "linear");
    s->premultiplied = a >= 0 && o->premultiply;
    s->associated_on_read = s->premultiplied && !img->alpha_associated;
    if (!s->decoded && !s->associated_on_read)
        return CLI_EXIT_OK;
    for (i = 0; i < n; ++i) {
        float *px = img->pixels + i * c;
        const double alpha = a >= 0 ? px[a] : 1.0;
        /* Stored associated colour is decoded as colour: divided by alpha
         * first (where it is not 0), multiplied again after. */
        const int undo = s->decoded && a >= 0 && img->alpha_associated && alpha > 0;
        for (k = 0; k < c; ++k) {
            double v;
            if ((int)k == a)
                continue;
            v = px[k];
            if (undo)
                v /= alpha;
            if (s->decoded)
                v = kind == 2   ? gamma_to_linear(v, s->gamma)
                    : kind == 3 ? rec709_to_linear(v)
                                : srgb_to_linear(v);
            if (undo || (s->premultiplied && !img->alpha_associated))
                v *= alpha;
            px[k] = (float)v;
        }
    }
    return CLI_EXIT_OK;
}

wtio_type cli_pixels_output_type(const char *out, const cli_pixel_opts *o,
                                 const cli_pixel_state *s)
{
    return o->type != WTIO_TYPE_AUTO ? o->type : wtio_output_type_for(out, s->in_type);
}

/* Whether the output's colour is encoded back (integer types keep the
 * input's encoding; half and float files hold linear light). */
static int encodes(wtio_type t, const cli_pixel_state *s)
{
    return s->decoded && (t == WTIO_TYPE_UINT8 || t == WTIO_TYPE_UINT16);
}

/* Values the output cannot hold, said in a note before they are written:
 * half saturates at +-65504 (here: the conversion would make them
 * infinite), and a format that stores neither float nor integer samples
 * (HDR's RGBE) writes negatives as 0. Integer types clamp to [0, 1], as
 * --help says, without a note (a sharpening filter's ringing does it on
 * ordinary images). */
static void note_range(const char *out, float *px, size_t count, wtio_type type)
{
    const float half_max = 65504.0f;
    size_t i, beyond = 0;
    if (type == WTIO_TYPE_HALF) {
        for (i = 0; i < count; ++i)
            if (px[i] > half_max || px[i] < -half_max) {
                px[i] = px[i] > 0 ? half_max : -half_max;
                ++beyond;
            }
        if (beyond)
            cli_error("note: %zu of %zu values of OUT '%s' lie beyond half's +-65504: "
                      "written as +-65504", beyond, count, out);
    } else if (type == WTIO_TYPE_FLOAT && wtio_output_kind(out) == WTIO_KIND_OTHER) {
        for (i = 0; i < count; ++i)
            beyond += px[i] < 0;
        if (beyond)
            cli_error("note: %zu of %zu values of OUT '%s' are negative, which its format "
                      "cannot hold: written as 0", beyond, count, out);
    }
}

void cli_pixels_note_format(const char *out, int channels)
{
    /* Measured: OpenImageIO's GIF writer stores alpha 0 and 0.5 as 255
     * (and takes 3 or 4 channels only). */
    if (channels == 4 && strcasecmp(wtio_extension(out), ".gif") == 0)
        cli_error("note: GIF keeps no alpha: OUT '%s' is written opaque (its fourth channel "
                  "dropped), its colours a palette of at most 256; use .png or .tif to keep "
                  "alpha", out);
}

int cli_pixels_write(const char *out, float *pixels, int width, int height, int channels,
                     const wtio_image *in, const cli_pixel_opts *o, const cli_pixel_state *s,
                     const char *description)
{
    const size_t c = (size_t)channels;
    const size_t n = (size_t)width * (size_t)height;
    const int a = s->alpha_channel < channels ? s->alpha_channel : -1;
    const wtio_type type = cli_pixels_output_type(out, o, s);
    const int encode = encodes(type, s);
    /* Premultiplied while filtering: unassociated again for formats whose
     * convention it is (PNG ...), kept for EXR and TIFF. */
    const int unassociate = s->premultiplied && a >= 0 && wtio_output_alpha_unassociated(out);
    const int associated_out = a >= 0 && (s->premultiplied ? !unassociate : in->alpha_associated);
    /* The filtered colour holds alpha times colour: premultiplied here, or
     * associated as the file stored it (--no-premultiply), which decoding
     * divided out and multiplied back in the same way. */
    const int associated_work = a >= 0 && (s->premultiplied || in->alpha_associated);
    char software[64], err[1024];
    wtio_write_opts wo;
    size_t i, k;
    if (encode || unassociate) {
        for (i = 0; i < n; ++i) {
            float *px = pixels + i * c;
            const double alpha = a >= 0 ? px[a] : 1.0;
            /* Colour is encoded unassociated, then associated again where
             * the output keeps associated alpha, as cli_pixels_decode did in
             * reverse. A premultiplied pixel of alpha 0 has no colour: 0. */
            const int divide = associated_work && alpha > 0;
            for (k = 0; k < c; ++k) {
                double v;
                if ((int)k == a)
                    continue;
                v = px[k];
                if (divide)
                    v /= alpha;
                else if (associated_work && s->premultiplied)
                    v = 0.0;
                if (encode)
                    v = s->gamma > 0 ? linear_to_gamma(v, s->gamma)
                        : s->rec709  ? linear_to_rec709(v)
                                     : linear_to_srgb(v);
                if (divide && !unassociate)
                    v *= alpha;
                px[k] = (float)v;
            }
        }
    }
    note_range(out, pixels, n * c, type);
    cli_pixels_note_format(out, channels);
    memset(&wo, 0, sizeof wo);
    wo.type = type;
    wo.alpha_channel = a;
    wo.alpha_associated = associated_out;
    if (encode) {
        wo.colorspace = s->gamma > 0 || s->rec709 ? in->colorspace : "sRGB";
        wo.gamma = s->gamma;
    } else {
        wo.colorspace = s->decoded ? "Linear" : (in->colorspace[0] ? in->colorspace : NULL);
    }
    wo.meta = in->meta;
    snprintf(software, sizeof software, "wavetex %s", wt_version_string());
    wo.software = software;
    wo.description = description;
    if (wtio_write_ex(out, pixels, width, height, channels, &wo, err, sizeof err) != 0) {
        cli_error("%s", err);
        return CLI_EXIT_FAILURE;
    }
    return CLI_EXIT_OK;
}

void cli_pixels_describe(const char *out, const cli_pixel_opts *o, const cli_pixel_state *s,
                         char *buf, size_t cap)
{
    const wtio_type type = cli_pixels_output_type(out, o, s);
    int n;
    if (s->decoded)
        n = snprintf(buf, cap, "colour %s, filtered in linear light, written %s", s->space,
                     encodes(type, s) ? "re-encoded" : "linear");
    else
        n = snprintf(buf, cap, "colour %s, filtered as stored", s->space);
    if (n < 0 || (size_t)n >= cap)
        return;
    if (s->alpha_channel >= 0)
        n += snprintf(buf + n, cap - (size_t)n, "; alpha channel %d, %s", s->alpha_channel,
                      s->premultiplied ? "filtered premultiplied" : "filtered as stored");
    if (n < 0 || (size_t)n >= cap)
        return;
    snprintf(buf + n, cap - (size_t)n, "; output %s", wtio_type_name(type));
}
