// The OpenImageIO half of the CLI's image files (cli/image_io.h), built as
// the module wavetex-oiio.so that cli/image_io.c loads on first use, so that
// a run that reads and writes only PFM never loads OpenImageIO and its few
// hundred shared libraries. Every entry point catches all C++ exceptions, so
// none reaches the C code that calls it.
#include "image_io_oiio.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/filter.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

void set_err(char *err, size_t errlen, const std::string &msg)
{
    if (err == nullptr || errlen == 0)
        return;
    std::snprintf(err, errlen, "%s", msg.c_str());
}

// OpenImageIO messages may end in a newline or hold several lines; keep them
// on one line, the lines joined by "; ".
std::string tidy(const std::string &s)
{
    std::string out;
    size_t start = 0;
    while (start <= s.size()) {
        size_t end = s.find('\n', start);
        if (end == std::string::npos)
            end = s.size();
        std::string line = s.substr(start, end - start);
        while (!line.empty() && (line.back() == '\r' || line.back() == ' '))
            line.pop_back();
        if (!line.empty())
            out += (out.empty() ? "" : "; ") + line;
        start = end + 1;
    }
    return out;
}

// Codec libraries (libpng, libjpeg) print their own complaints on stderr;
// OpenImageIO's error text repeats them. While one of these is alive, fd 2
// goes to a temporary file; release() restores it and returns what was said.
class StderrCapture {
public:
    StderrCapture()
    {
        std::fflush(stderr);
        tmp_ = std::tmpfile();
        if (tmp_ == nullptr)
            return;
        saved_ = ::dup(STDERR_FILENO);
        if (saved_ < 0 || ::dup2(::fileno(tmp_), STDERR_FILENO) < 0) {
            if (saved_ >= 0)
                ::close(saved_);
            saved_ = -1;
            std::fclose(tmp_);
            tmp_ = nullptr;
        }
    }
    ~StderrCapture() { release(); }
    StderrCapture(const StderrCapture &) = delete;
    StderrCapture &operator=(const StderrCapture &) = delete;

    std::string release()
    {
        std::string text;
        if (tmp_ == nullptr)
            return text;
        std::fflush(stderr);
        ::dup2(saved_, STDERR_FILENO);
        ::close(saved_);
        saved_ = -1;
        std::rewind(tmp_);
        char buf[512];
        size_t got;
        while ((got = std::fread(buf, 1, sizeof buf, tmp_)) > 0 && text.size() < 65536)
            text.append(buf, got);
        std::fclose(tmp_);
        tmp_ = nullptr;
        return text;
    }

private:
    std::FILE *tmp_ = nullptr;
    int saved_ = -1;
};

// After a successful call, pass on what the codec said (warnings).
void replay(const std::string &text)
{
    if (!text.empty())
        std::fwrite(text.data(), 1, text.size(), stderr);
}

std::string with_detail(const std::string &what, const std::string &detail)
{
    std::string d = tidy(detail);
    return d.empty() ? what : what + ": " + d;
}

std::string lower(std::string s)
{
    for (char &c : s)
        c = (char)std::tolower((unsigned char)c);
    return s;
}

// The extension of path including the dot ("" when none), as wtio_extension.
std::string extension_of(const char *path)
{
    if (path == nullptr)
        return "";
    const char *slash = std::strrchr(path, '/');
    const char *name = slash ? slash + 1 : path;
    const char *dot = std::strrchr(name, '.');
    return dot == nullptr || dot == name ? "" : dot;
}

bool is_float_extension(const std::string &ext)
{
    const std::string e = lower(ext);
    return e == ".exr" || e == ".tif" || e == ".tiff" || e == ".pfm";
}

bool is_8bit_extension(const std::string &ext)
{
    static const char *const list[] = { ".png", ".jpg", ".jpeg", ".bmp", ".tga", ".gif",
                                        ".webp", ".ppm", ".pgm", ".pnm", ".ico" };
    const std::string e = lower(ext);
    for (const char *x : list)
        if (e == x)
            return true;
    return false;
}

wtio_type type_of(OIIO::TypeDesc t)
{
    switch (t.basetype) {
    case OIIO::TypeDesc::UINT8: return WTIO_TYPE_UINT8;
    case OIIO::TypeDesc::UINT16: return WTIO_TYPE_UINT16;
    case OIIO::TypeDesc::HALF: return WTIO_TYPE_HALF;
    case OIIO::TypeDesc::FLOAT: return WTIO_TYPE_FLOAT;
    default: return WTIO_TYPE_OTHER;
    }
}

// The stored w x h image as displayed under Exif orientation o (2..8): the
// displayed pixel (x, y) is stored at (sx, sy); for o >= 5 the displayed
// image is h wide and w high. Rows (0th row, 0th column) after the Exif
// table: 2 top/right, 3 bottom/right, 4 bottom/left, 5 left/top,
// 6 right/top, 7 right/bottom, 8 left/bottom.
template <class P> bool reorient(P &pixels, size_t w, size_t h, size_t c, int o)
{
    float *src = pixels.get();
    std::unique_ptr<float, void (*)(void *)> dst((float *)std::malloc(w * h * c * sizeof(float)),
                                                 std::free);
    if (!dst)
        return false;
    const size_t dw = o >= 5 ? h : w, dh = o >= 5 ? w : h;
    for (size_t y = 0; y < dh; ++y)
        for (size_t x = 0; x < dw; ++x) {
            size_t sx = x, sy = y;
            switch (o) {
            case 2: sx = w - 1 - x; break;
            case 3: sx = w - 1 - x; sy = h - 1 - y; break;
            case 4: sy = h - 1 - y; break;
            case 5: sx = y; sy = x; break;
            case 6: sx = y; sy = h - 1 - x; break;
            case 7: sx = w - 1 - y; sy = h - 1 - x; break;
            case 8: sx = w - 1 - y; sy = x; break;
            default: break;
            }
            std::memcpy(dst.get() + (y * dw + x) * c, src + (sy * w + sx) * c, c * sizeof(float));
        }
    pixels.reset(dst.release());
    return true;
}

// What the header of the open file says of subimage 0, MIP level 0 (what
// read_image decodes). OpenImageIO holds sides in ints: a TIFF's 32-bit
// side past 2^31 arrives negative, and is the header's value as unsigned
// (the caller refuses a negative side of any other format as it reads).
wtio_header header_of(OIIO::ImageInput &in, const OIIO::ImageSpec &spec, int orientation)
{
    wtio_header h;
    std::memset(&h, 0, sizeof h);
    h.width = (uint32_t)spec.width;
    h.height = (uint32_t)spec.height;
    h.channels = (uint32_t)spec.nchannels;
    h.tile_width = (uint32_t)spec.tile_width;
    h.tile_height = (uint32_t)spec.tile_height;
    // The decoder's buffer holds a pixel in the file's type; libjpeg keeps
    // a progressive JPEG's DCT coefficients whole, 2 bytes a sample.
    unsigned long long bytes = 0;
    for (int c = 0; c < spec.nchannels; ++c)
        bytes += spec.channelformat(c).size();
    if (std::strcmp(in.format_name(), "jpeg") == 0)
        bytes = std::max(bytes, 2 * h.channels);
    h.file_pixel_bytes = bytes;
    h.turned = orientation != 1;
    // OpenImageIO calls a 32-bit integer "uint" and "int".
    h.type = spec.format.basetype == OIIO::TypeDesc::UINT32  ? "uint32"
             : spec.format.basetype == OIIO::TypeDesc::INT32 ? "int32"
                                                             : spec.format.c_str();
    return h;
}

std::string out_of_memory(const char *path, const wtio_header &h)
{
    return std::string("cannot read '") + path + "': out of memory decoding its " +
           std::to_string(h.width) + " x " + std::to_string(h.height) + " x " +
           std::to_string(h.channels) + " pixels of " + (h.type ? h.type : "its type") +
           " (the decode needs " + std::to_string(h.need) + " bytes, within " +
           std::to_string(h.left) + ": " + (h.bound ? h.bound : "the memory left") + ")";
}

unsigned le16(const unsigned char *p) { return p[0] | (unsigned)p[1] << 8; }
unsigned be16(const unsigned char *p) { return (unsigned)p[0] << 8 | p[1]; }
unsigned long long be32(const unsigned char *p)
{
    return (unsigned long long)p[0] << 24 | (unsigned long long)p[1] << 16 | be16(p + 2);
}

// A JPEG's frame header, from the markers after SOI: each FF xx with a
// 16-bit length, up to the first SOFn.
bool sniff_jpeg(std::FILE *f, wtio_header *h)
{
    unsigned char m[10];
    while (std::fread(m, 1, 4, f) == 4 && m[0] == 0xFF) {
        const unsigned marker = m[1], len = be16(m + 2);
        const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 &&
                         marker != 0xC8 && marker != 0xCC;
        if (sof) {
            if (len < 8 || std::fread(m, 1, 6, f) != 6)
                return false;
            h->height = be16(m + 1);
            h->width = be16(m + 3);
            h->channels = m[5];
            h->file_pixel_bytes = 2 * h->channels;
            h->type = "uint8";
            return true;
        }
        if (len < 2 || std::fseek(f, (long)len - 2, SEEK_CUR) != 0)
            return false;
    }
    return false;
}

// A JPEG 2000 codestream's SIZ segment at p (after its marker and length):
// the image area less its offset, Csiz components.
void j2k_size(const unsigned char *p, wtio_header *h)
{
    const unsigned long long x = be32(p + 2), y = be32(p + 6), x0 = be32(p + 10),
                             y0 = be32(p + 14);
    h->width = x > x0 ? x - x0 : 0;
    h->height = y > y0 ? y - y0 : 0;
    h->channels = be16(p + 34);
    h->file_pixel_bytes = 4 * h->channels;
}

// A JP2 file's boxes, from `at` in b (got bytes): the image header box
// ('ihdr': height, width, components) inside the 'jp2h' box.
bool jp2_size(const unsigned char *b, size_t got, size_t at, wtio_header *h)
{
    while (at + 8 <= got) {
        const unsigned long long len = be32(b + at);
        if (std::memcmp(b + at + 4, "jp2h", 4) == 0)
            return jp2_size(b, std::min(got, (size_t)(at + len)), at + 8, h);
        if (std::memcmp(b + at + 4, "ihdr", 4) == 0 && at + 18 <= got) {
            h->height = be32(b + at + 8);
            h->width = be32(b + at + 12);
            h->channels = be16(b + at + 16);
            h->file_pixel_bytes = 4 * h->channels;
            return true;
        }
        if (len < 8)
            return false;
        at += (size_t)len;
    }
    return false;
}

// Readers that decode in ImageInput::open, before the spec can be checked:
// GIF (the whole first frame on a canvas of the screen's size), WebP (the
// whole image), progressive JPEG (libjpeg keeps every DCT coefficient,
// 2 bytes a sample, and reads every scan in jpeg_start_decompress) and
// JPEG 2000 (OpenJPEG decodes the image, 4 bytes a sample). Their headers
// are read here first; true when `path` is one of them and *h is what its
// header claims.
bool sniff_format(const char *path, wtio_header *h)
{
    unsigned char b[4096] = { 0 };
    std::unique_ptr<std::FILE, int (*)(std::FILE *)> f(std::fopen(path, "rb"), std::fclose);
    // A header shorter than b leaves zeros, which claim nothing.
    const size_t got = f ? std::fread(b, 1, sizeof b, f.get()) : 0;
    if (got < 10)
        return false;
    std::memset(h, 0, sizeof *h);
    h->channels = 4; // GIF and WebP come as RGBA
    h->file_pixel_bytes = 4;
    h->type = "uint8";
    if (std::memcmp(b, "GIF87a", 6) == 0 || std::memcmp(b, "GIF89a", 6) == 0) {
        h->width = le16(b + 6);
        h->height = le16(b + 8);
        return true;
    }
    if (std::memcmp(b, "RIFF", 4) == 0 && std::memcmp(b + 8, "WEBP", 4) == 0) {
        const unsigned char *d = b + 20; // the first chunk's data
        if (std::memcmp(b + 12, "VP8X", 4) == 0) {
            h->width = 1 + (d[4] | (unsigned long long)d[5] << 8 | (unsigned long long)d[6] << 16);
            h->height = 1 + (d[7] | (unsigned long long)d[8] << 8 | (unsigned long long)d[9] << 16);
        } else if (std::memcmp(b + 12, "VP8L", 4) == 0 && d[0] == 0x2F) {
            const unsigned long long bits = d[1] | (unsigned)d[2] << 8 | (unsigned)d[3] << 16 |
                                            (unsigned long long)d[4] << 24;
            h->width = 1 + (bits & 0x3FFF);
            h->height = 1 + ((bits >> 14) & 0x3FFF);
        } else if (std::memcmp(b + 12, "VP8 ", 4) == 0 && d[3] == 0x9D && d[4] == 0x01 &&
                   d[5] == 0x2A) {
            h->width = le16(d + 6) & 0x3FFF;
            h->height = le16(d + 8) & 0x3FFF;
        } else {
            return false;
        }
        return true;
    }
    if (b[0] == 0xFF && b[1] == 0xD8) {
        std::fseek(f.get(), 2, SEEK_SET);
        return sniff_jpeg(f.get(), h);
    }
    if (b[0] == 0xFF && b[1] == 0x4F && b[2] == 0xFF && b[3] == 0x51) {
        j2k_size(b + 6, h);
        return true;
    }
    if (std::memcmp(b, "\0\0\0\x0cjP  \r\n\x87\n", 12) == 0)
        return jp2_size(b, got, 12, h);
    return false;
}

// A side of 0 (a GIF screen of 0 x 0, a JPEG whose height comes later, in a
// DNL marker) claims nothing here: the reader's spec is checked after open.
bool sniff_header(const char *path, wtio_header *h)
{
    return sniff_format(path, h) && h->width > 0 && h->height > 0 && h->channels > 0;
}

// The file exists, is no directory and is readable: cli/image_io.c checked.
// *hdr is filled once the header is read (for the caller's messages).
int read_impl(const char *path, const wtio_limit *limit, wtio_header_check check,
              wtio_header *hdr, wtio_image *out, char *err, size_t errlen)
{
    // Alpha as stored: OpenImageIO would otherwise premultiply PNG's alpha.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    if (sniff_header(path, hdr) && check(limit, path, hdr, err, errlen) != 0)
        return -1;
    StderrCapture capture;
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) {
        const std::string said = capture.release();
        std::string detail = OIIO::geterror();
        set_err(err, errlen, with_detail(std::string("cannot read '") + path + "'",
                                         detail.empty() ? said : detail));
        return -1;
    }
    const OIIO::ImageSpec spec = in->spec(); // a copy: `in` is closed before the end
    if (spec.deep) {
        set_err(err, errlen, std::string("cannot read '") + path + "': deep images are not supported");
        return -1;
    }
    if (spec.depth > 1) {
        set_err(err, errlen, std::string("cannot read '") + path + "': a volume (" +
                std::to_string((uint32_t)spec.width) + " x " + std::to_string((uint32_t)spec.height) +
                " x " + std::to_string((uint32_t)spec.depth) + " voxels); wavetex reads 2-D images");
        return -1;
    }
    int orientation = spec.get_int_attribute("Orientation", 1);
    if (orientation < 1 || orientation > 8)
        orientation = 1; // not a valid Exif value: taken as stored
    // Sized before anything is allocated or decoded.
    if ((spec.width < 0 || spec.height < 0 || spec.nchannels < 0) &&
        std::strcmp(in->format_name(), "tiff") != 0) {
        set_err(err, errlen, std::string("cannot read '") + path + "': its header reads as " +
                std::to_string(spec.width) + " x " + std::to_string(spec.height) + " x " +
                std::to_string(spec.nchannels) + ", not a size");
        return -1;
    }
    *hdr = header_of(*in, spec, orientation);
    if (check(limit, path, hdr, err, errlen) != 0)
        return -1;
    const size_t w = (size_t)spec.width, h = (size_t)spec.height, c = (size_t)spec.nchannels;
    // Owned here until handed over, so an exception cannot leak it.
    std::unique_ptr<float, void (*)(void *)> pixels(
        (float *)std::malloc(w * h * c * sizeof(float)), std::free);
    if (!pixels) {
        set_err(err, errlen, out_of_memory(path, *hdr));
        return -1;
    }
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.get())) {
        std::string detail = in->geterror();
        if (detail.empty())
            detail = OIIO::geterror();
        in.reset(); // closing may say more; still captured
        const std::string said = capture.release();
        if (detail.empty())
            detail = said;
        set_err(err, errlen, with_detail(std::string("cannot read '") + path + "'", detail));
        return -1;
    }
    // A decoder that read short (a file cut off) may still return true and
    // leave zeros; what it said is an error then, not a picture.
    if (in->has_error()) {
        std::string detail = in->geterror();
        in.reset();
        const std::string said = capture.release();
        set_err(err, errlen, with_detail(std::string("cannot read '") + path +
                                             "': the file is damaged or cut short",
                                         detail.empty() ? said : detail));
        return -1;
    }
    in.reset();
    replay(capture.release());
    std::unique_ptr<OIIO::ImageSpec> meta(new OIIO::ImageSpec(spec));
    if (orientation != 1) {
        if (!reorient(pixels, w, h, c, orientation)) {
            set_err(err, errlen, out_of_memory(path, *hdr));
            return -1;
        }
    }
    const bool swap = orientation >= 5;
    out->width = swap ? spec.height : spec.width;
    out->height = swap ? spec.width : spec.height;
    out->channels = spec.nchannels;
    out->type = type_of(spec.format);
    out->alpha_channel = spec.alpha_channel >= 0 && spec.alpha_channel < spec.nchannels
                             ? spec.alpha_channel
                             : -1;
    // With the hint above, OpenImageIO says 1 where it returned the file's
    // unassociated alpha as stored (PNG, TGA, TIFF marked so).
    out->alpha_associated = spec.get_int_attribute("oiio:UnassociatedAlpha", 0) == 0;
    std::snprintf(out->colorspace, sizeof out->colorspace, "%s",
                  spec.get_string_attribute("oiio:ColorSpace").c_str());
    out->gamma = spec.get_float_attribute("oiio:Gamma", 0.0f);
    out->orientation = orientation;
    out->pixels = pixels.release();
    out->meta = meta.release();
    return 0;
}

// Replaces every mention of the temporary file in a message by the target.
std::string mention_target(std::string msg, const std::string &tmp, const std::string &target)
{
    const size_t slash = tmp.find_last_of('/');
    const std::string tmp_name = slash == std::string::npos ? tmp : tmp.substr(slash + 1);
    const size_t tslash = target.find_last_of('/');
    const std::string target_name =
        tslash == std::string::npos ? target : target.substr(tslash + 1);
    for (const auto &pair : { std::make_pair(tmp, target), std::make_pair(tmp_name, target_name) }) {
        size_t at = 0;
        while ((at = msg.find(pair.first, at)) != std::string::npos) {
            msg.replace(at, pair.first.size(), pair.second);
            at += pair.second.size();
        }
    }
    return msg;
}

// Whether an attribute of the input describes the picture (carried over)
// rather than the stored layout, which the new file states anew.
bool carried(const std::string &name)
{
    static const char *const keep_prefix[] = { "Exif:", "IPTC:", "GPS:", "XMP:" };
    static const char *const keep[] = { "XResolution", "YResolution", "ResolutionUnit",
                                        "PixelAspectRatio", "Copyright", "Artist",
                                        "ImageDescription", "DateTime", "DocumentName",
                                        "HostComputer", "Keywords", "ICCProfile" };
    // Exif fields of the layout, wrong once the size changed.
    static const char *const drop[] = { "Exif:PixelXDimension", "Exif:PixelYDimension",
                                        "Exif:ColorSpace" };
    for (const char *d : drop)
        if (name == d)
            return false;
    for (const char *k : keep)
        if (name == k)
            return true;
    for (const char *p : keep_prefix)
        if (name.compare(0, std::strlen(p), p) == 0)
            return true;
    return false;
}

OIIO::TypeDesc desc_of(wtio_type t)
{
    switch (t) {
    case WTIO_TYPE_UINT8: return OIIO::TypeDesc::UINT8;
    case WTIO_TYPE_UINT16: return OIIO::TypeDesc::UINT16;
    case WTIO_TYPE_HALF: return OIIO::TypeDesc::HALF;
    default: return OIIO::TypeDesc::FLOAT;
    }
}

// Formats whose writer (no IOProxy) is checked by reading the file back
// with the same values: they store what they are given without loss.
bool lossless_without_ioproxy(const std::string &format)
{
    static const char *const list[] = { "tiff", "rla", "sgi", "ico", "fits", "zfile" };
    for (const char *f : list)
        if (format == f)
            return true;
    return false;
}

// A file a writer wrote itself, read back: "" when it decodes without error
// to the spec's size and channels and, where lossless, to `data` (of
// data_type) as the writer converts it to the file's type; else what is
// wrong. The codecs' complaints are the caller's capture's.
std::string read_back_problem(const std::string &tmp, const OIIO::ImageSpec &spec,
                              OIIO::TypeDesc data_type, const void *data, bool lossless)
{
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(tmp, &config);
    if (!in) {
        const std::string e = OIIO::geterror();
        return "the file written does not decode" + (e.empty() ? "" : ": " + e);
    }
    const OIIO::ImageSpec &got = in->spec();
    // A writer may add channels (ICO stores RGB as RGBA): the given ones
    // must be there, and are what is compared.
    if (got.width != spec.width || got.height != spec.height || got.nchannels < spec.nchannels)
        return "the file written reads back as " + std::to_string(got.width) + "x" +
               std::to_string(got.height) + "x" + std::to_string(got.nchannels) + ", not " +
               std::to_string(spec.width) + "x" + std::to_string(spec.height) + "x" +
               std::to_string(spec.nchannels);
    const OIIO::TypeDesc stored = got.format;
    const size_t n = (size_t)spec.width * (size_t)spec.height * (size_t)spec.nchannels;
    std::vector<unsigned char> back(n * stored.size()), want(n * stored.size());
    if (!in->read_image(0, 0, 0, spec.nchannels, stored, back.data()) || in->has_error())
        return "the file written does not decode: " + in->geterror();
    if (!lossless)
        return "";
    if (!OIIO::convert_pixel_values(data_type, data, stored, want.data(), (int)n) || back != want)
        return "the file written reads back with other values than were written";
    return "";
}

int write_impl(const char *path, const char *tmp_path, const float *pixels, int width,
               int height, int channels, const wtio_write_opts *opts, wtio_sink sink,
               void *sink_ctx, char *err, size_t errlen)
{
    // The image is not empty, the target is a file name in an existing
    // directory and opts->type is one the format holds: cli/image_io.c
    // checked (check_target, wtio_write_ex).
    const std::string target(path);
    const wtio_kind kind = (wtio_kind)wtio_oiio_output_kind(path);
    if (kind == WTIO_KIND_UNKNOWN) {
        set_err(err, errlen, "cannot write '" + target + "': no image format for the extension '" +
                extension_of(path) + "'");
        return -1;
    }

    const std::string tmp(tmp_path);
    auto out = OIIO::ImageOutput::create(tmp);
    if (!out) {
        set_err(err, errlen, with_detail("cannot write '" + target + "'",
                                         mention_target(OIIO::geterror(), tmp, target)));
        return -1;
    }

    const size_t n = (size_t)width * (size_t)height * (size_t)channels;
    const wtio_type type = opts->type;
    OIIO::ImageSpec spec(width, height, channels, desc_of(type));
    std::vector<unsigned char> bytes;
    std::vector<unsigned short> words;
    const void *data = pixels;
    OIIO::TypeDesc data_type = OIIO::TypeDesc::FLOAT;
    // Integer types: clamped to [0, 1] and rounded to nearest here, so the
    // rule is ours, not the writer's; half and float go as float (the
    // writer rounds float to half to nearest).
    if (type == WTIO_TYPE_UINT8 || type == WTIO_TYPE_UINT16) {
        const float top = type == WTIO_TYPE_UINT8 ? 255.0f : 65535.0f;
        if (type == WTIO_TYPE_UINT8)
            bytes.resize(n);
        else
            words.resize(n);
        for (size_t i = 0; i < n; ++i) {
            float v = pixels[i];
            if (!(v > 0.0f)) // also maps NaN to 0
                v = 0.0f;
            if (v > 1.0f)
                v = 1.0f;
            const long q = std::lround(v * top);
            if (type == WTIO_TYPE_UINT8)
                bytes[i] = (unsigned char)q;
            else
                words[i] = (unsigned short)q;
        }
        data = type == WTIO_TYPE_UINT8 ? (const void *)bytes.data() : (const void *)words.data();
        data_type = desc_of(type);
    }
    if (opts->meta != nullptr) {
        const OIIO::ImageSpec *in = static_cast<const OIIO::ImageSpec *>(opts->meta);
        for (const auto &p : in->extra_attribs)
            if (carried(p.name().string()))
                spec.attribute(p.name().string(), p.type(), p.data());
    }
    if (opts->alpha_channel >= 0 && opts->alpha_channel < channels) {
        spec.alpha_channel = opts->alpha_channel;
        spec.channelnames[(size_t)opts->alpha_channel] = "A";
    }
    // The pixels go as given: 1 tells OpenImageIO not to un-premultiply them
    // itself (cli/pixels.c did what the format's convention asks).
    spec.attribute("oiio:UnassociatedAlpha", opts->alpha_associated ? 0 : 1);
    if (opts->colorspace != nullptr)
        spec.attribute("oiio:ColorSpace", opts->colorspace);
    if (opts->gamma > 0)
        spec.attribute("oiio:Gamma", (float)opts->gamma);
    if (opts->software != nullptr)
        spec.attribute("Software", opts->software);
    // What was done, after what the input's history says (as oiiotool
    // records its commands).
    if (opts->description != nullptr) {
        std::string history = spec.get_string_attribute("Exif:ImageHistory");
        history += (history.empty() ? "" : "\n") + std::string(opts->description);
        spec.attribute("Exif:ImageHistory", history);
        // TIFF keeps no Exif history; its description says it where the
        // input gave none.
        if (spec.get_string_attribute("ImageDescription").empty())
            spec.attribute("ImageDescription", opts->description);
    }

    // Into memory where the writer can (then every byte reaches the file
    // through the sink's checked writes), else into tmp by the writer.
    // TIFF's writer claims the IOProxy but writes a file without its
    // directory into one (OpenImageIO 2.4.7: "missing required ImageLength"
    // on reading it back), so it writes its file itself.
    OIIO::Filesystem::IOVecOutput memory;
    const std::string format = out->format_name();
    const bool in_memory =
        format != "tiff" && out->supports("ioproxy") && out->set_ioproxy(&memory);
    StderrCapture capture;
    bool ok = out->open(tmp, spec);
    std::string detail;
    if (ok) {
        ok = out->write_image(data_type, data);
        if (!ok)
            detail = out->geterror();
        if (!out->close() && ok) {
            ok = false;
            detail = out->geterror();
        }
    } else {
        detail = out->geterror();
    }
    out.reset();
    if (ok && !in_memory)
        detail = read_back_problem(tmp, spec, data_type, data, lossless_without_ioproxy(format));
    const std::string said = capture.release();
    if (!ok || !detail.empty()) {
        if (detail.empty())
            detail = OIIO::geterror();
        if (detail.empty())
            detail = said;
        set_err(err, errlen,
                with_detail("cannot write '" + target + "'", mention_target(detail, tmp, target)));
        return -1;
    }
    if (in_memory) {
        const std::vector<unsigned char> &bytes = memory.buffer();
        const int e = bytes.empty() ? EIO : sink(sink_ctx, bytes.data(), bytes.size());
        if (e != 0) {
            set_err(err, errlen, "cannot write '" + target + "': " + std::strerror(e));
            return -1;
        }
    }
    replay(said);
    return 0;
}

// wavetex's gaussian prefilter as an OpenImageIO filter: the same sigma and
// cut, in output pixels (Filter2D's width is the support's diameter).
// OpenImageIO's own "gaussian" of width W has sigma W / 4 and is cut at
// W / 2 = 2 sigma, so it could not be the same filter.
class CutGaussian final : public OIIO::Filter2D {
public:
    CutGaussian(float sigma, float radius)
        : Filter2D(2 * radius, 2 * radius), k_(-0.5f / (sigma * sigma)), r2_(radius * radius)
    {
    }
    float operator()(float x, float y) const override
    {
        const float d = x * x + y * y;
        return d < r2_ ? std::exp(k_ * d) : 0.0f;
    }
    OIIO::string_view name() const override { return "wavetex-gaussian"; }

private:
    float k_, r2_;
};

int warp_impl(const float *texels, int width, int height, int channels, const double h[9],
              int wrap, double sigma, double radius, int out_w, int out_h, int threads,
              float *out, double *ms, char *err, size_t errlen)
{
    static const OIIO::ImageBuf::WrapMode wraps[4] = {
        OIIO::ImageBuf::WrapBlack, OIIO::ImageBuf::WrapClamp, OIIO::ImageBuf::WrapPeriodic,
        OIIO::ImageBuf::WrapMirror
    };
    if (texels == nullptr || h == nullptr || out == nullptr || wrap < 0 || wrap > 3 ||
        width < 1 || height < 1 || channels < 1 || out_w < 1 || out_h < 1) {
        set_err(err, errlen, "internal error: bad arguments to OpenImageIO's warp");
        return -1;
    }
    // Both images wrap the caller's memory (rows from the top, as wavetex's).
    OIIO::ImageBuf src(OIIO::ImageSpec(width, height, channels, OIIO::TypeDesc::FLOAT),
                       const_cast<float *>(texels));
    OIIO::ImageBuf dst(OIIO::ImageSpec(out_w, out_h, channels, OIIO::TypeDesc::FLOAT), out);
    // Imath's row-vector convention, (u, v, 1) M = (X, Y, W): M is h transposed.
    float M[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            M[j][i] = (float)h[3 * i + j];
    CutGaussian filter((float)sigma, (float)radius);
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = OIIO::ImageBufAlgo::warp(dst, src, M, &filter, false, wraps[wrap],
                                             OIIO::ROI(), threads);
    const auto t1 = std::chrono::steady_clock::now();
    if (!ok) {
        set_err(err, errlen, "OpenImageIO's warp: " + tidy(dst.geterror()));
        return -1;
    }
    if (ms != nullptr)
        *ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    return 0;
}

} // namespace

extern "C" {

int wtio_oiio_abi(void)
{
    return WTIO_OIIO_ABI;
}

int wtio_oiio_read(const char *path, const wtio_limit *limit, wtio_header_check check,
                   wtio_image *out, char *err, size_t errlen)
{
    wtio_header hdr;
    if (out == nullptr || path == nullptr || check == nullptr) {
        set_err(err, errlen, "internal error: NULL argument");
        return -1;
    }
    std::memset(&hdr, 0, sizeof hdr);
    out->width = out->height = out->channels = 0;
    out->pixels = nullptr;
    try {
        return read_impl(path, limit, check, &hdr, out, err, errlen);
    } catch (const std::bad_alloc &) {
        // Within the limit, and still more than the allocator gave.
        set_err(err, errlen, hdr.width > 0 ? out_of_memory(path, hdr)
                                           : std::string("cannot read '") + path +
                                                 "': out of memory reading its header");
    } catch (const std::exception &e) {
        set_err(err, errlen, std::string("cannot read '") + path + "': " + e.what());
    } catch (...) {
        set_err(err, errlen, std::string("cannot read '") + path + "': unknown error");
    }
    std::free(out->pixels);
    out->pixels = nullptr;
    return -1;
}

int wtio_oiio_output_kind(const char *path)
{
    try {
        const std::string ext = extension_of(path);
        if (ext.empty())
            return WTIO_KIND_UNKNOWN;
        if (is_float_extension(ext))
            return WTIO_KIND_FLOAT;
        // Ask OpenImageIO whether some writer claims the extension.
        auto out = OIIO::ImageOutput::create("x" + ext);
        if (!out) {
            (void)OIIO::geterror(); // consume it, or OpenImageIO prints it at exit
            return WTIO_KIND_UNKNOWN;
        }
        return is_8bit_extension(ext) ? WTIO_KIND_INTEGER : WTIO_KIND_OTHER;
    } catch (...) {
        return WTIO_KIND_UNKNOWN;
    }
}

void wtio_oiio_meta_free(void *meta)
{
    delete static_cast<OIIO::ImageSpec *>(meta);
}

int wtio_oiio_write(const char *path, const char *tmp, const float *pixels, int width,
                    int height, int channels, const wtio_write_opts *opts, wtio_sink sink,
                    void *sink_ctx, char *err, size_t errlen)
{
    if (path == nullptr || tmp == nullptr || sink == nullptr) {
        set_err(err, errlen, "internal error: NULL argument");
        return -1;
    }
    // The caller removes tmp on failure, whatever wrote it.
    try {
        return write_impl(path, tmp, pixels, width, height, channels, opts, sink, sink_ctx, err,
                          errlen);
    } catch (const std::exception &e) {
        set_err(err, errlen, std::string("cannot write '") + path + "': " + e.what());
    } catch (...) {
        set_err(err, errlen, std::string("cannot write '") + path + "': unknown error");
    }
    return -1;
}

int wtio_oiio_warp(const float *texels, int width, int height, int channels, const double h[9],
                   int wrap, double sigma, double radius, int out_w, int out_h, int threads,
                   float *out, double *ms, char *err, size_t errlen)
{
    try {
        return warp_impl(texels, width, height, channels, h, wrap, sigma, radius, out_w, out_h,
                         threads, out, ms, err, errlen);
    } catch (const std::exception &e) {
        set_err(err, errlen, std::string("OpenImageIO's warp: ") + e.what());
    } catch (...) {
        set_err(err, errlen, "OpenImageIO's warp: unknown error");
    }
    return -1;
}

} // extern "C"
