"""Fixtures of tests/extremes/run.sh, written into the directory argv[1]:
PFM textures of every size and value class the cases use, and files that
are not images or are damaged. Standard library only; deterministic."""
import math
import os
import struct
import sys
import zlib

d = sys.argv[1]


def pfm(name, w, h, ch, value):
    """value(x, y, c) -> float; rows stored bottom-up as PFM has them."""
    rows = []
    for y in range(h):
        rows.append([value(x, y, c) for x in range(w) for c in range(ch)])
    with open(os.path.join(d, name), "wb") as f:
        f.write(b"%s\n%d %d\n-1.0\n" % (b"Pf" if ch == 1 else b"PF", w, h))
        for row in reversed(rows):
            f.write(struct.pack("<%df" % len(row), *row))


def smooth(x, y, c):
    return [0.5 + 0.4 * ((x * 3 + y * 5) % 13) / 12, 0.3 + 0.2 * ((x + y) % 7) / 6,
            ((x // 8 + y // 8) % 2) * 0.8 + 0.1][c % 3]


def raw(name, data):
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


pfm("tex.pfm", 64, 64, 3, smooth)
pfm("gray.pfm", 48, 32, 1, lambda x, y, c: ((x * 7 + y * 13) % 17) / 16)
for w, h in [(1, 1), (1, 40), (40, 1), (33, 17), (31, 17), (2, 2), (7, 5)]:
    pfm("size-%dx%d.pfm" % (w, h), w, h, 1, lambda x, y, c: ((x * 7 + y * 13) % 17) / 16)
# Value classes.
pfm("huge.pfm", 64, 64, 1, lambda x, y, c: 5e37)
pfm("huge-ramp.pfm", 64, 64, 1, lambda x, y, c: 2.7e38 * ((x * 7 + y * 3) % 11) / 10)
pfm("max-alternating.pfm", 32, 32, 1, lambda x, y, c: 3.4e38 if (x + y) % 2 else -3.4e38)
pfm("tiny.pfm", 32, 32, 1, lambda x, y, c: 1e-38 * (1 + (x * 5 + y) % 9))
pfm("denormal.pfm", 32, 32, 1, lambda x, y, c: 1e-42 * (1 + (x + y) % 5))
pfm("negative.pfm", 32, 32, 3, lambda x, y, c: -smooth(x, y, c))
pfm("zero.pfm", 32, 32, 1, lambda x, y, c: 0.0)
pfm("nan.pfm", 16, 16, 1, lambda x, y, c: float("nan") if (x, y) == (3, 4) else 0.5)
pfm("inf.pfm", 16, 16, 1, lambda x, y, c: -math.inf if (x, y) == (0, 9) else 0.5)
pfm("four.pfm", 8, 8, 1, lambda x, y, c: 0.25)
# The c32: a 32 x 32 checkerboard of 4-texel squares, 3 channels.
pfm("c32.pfm", 32, 32, 3, lambda x, y, c: 0.9 - 0.1 * c if (x // 4 + y // 4) % 2 else 0.1)
# Left half black, right half white: clamp's two edges differ.
# Incompressible: every format's file of it outgrows the full file system
# of the write cases (4 KiB left after OUT).
pfm("noise.pfm", 128, 128, 3,
    lambda x, y, c: ((x * 7919 + y * 104729 + c * 31337) * 2654435761 % 2**32) / 2**32)
pfm("halves.pfm", 32, 32, 1, lambda x, y, c: 0.0 if x < 16 else 1.0)
# Damaged or not images.
raw("empty.pfm", b"")
raw("text.png", b"this is not an image\n")
raw("random.exr", bytes((i * 97 + 13) % 256 for i in range(4096)))
raw("header-negative.pfm", b"Pf\n-4 4\n-1.0\n" + b"\0" * 64)
raw("header-zero.pfm", b"Pf\n0 0\n-1.0\n")
raw("header-huge.pfm", b"Pf\n2000000 1\n-1.0\n" + b"\0" * 64)
raw("header-pixels.pfm", b"Pf\n100000 100000\n-1.0\n" + b"\0" * 64)
raw("header-scale-zero.pfm", b"Pf\n2 2\n0.0\n" + b"\0" * 16)
raw("header-garbage.pfm", b"Pf\nfour four\n-1.0\n" + b"\0" * 64)
raw("header-kind.pfm", b"PX\n2 2\n-1.0\n" + b"\0" * 16)
raw("short.pfm", b"Pf\n8 8\n-1.0\n" + b"\0" * 100)
raw("long.pfm", b"Pf\n2 2\n-1.0\n" + b"\0" * 64)


# ---- Bombs: headers that claim far more pixels than their files hold,
# each to be refused from its header before a pixel is allocated
# (cli/image_size.c). A few hundred bytes each.
def tiff(name, w, h, spp=1, bps=8, tile=None):
    """A little-endian TIFF claiming w x h (spp samples of bps bits), one
    strip (or one tile of `tile`) of 16 zero bytes."""
    data = b"\0" * 16
    tags = {256: (4, w), 257: (4, h), 258: (3, bps), 259: (3, 1), 262: (3, 1 if spp == 1 else 2),
            277: (3, spp), 284: (3, 1)}
    if tile:
        tags.update({322: (4, tile[0]), 323: (4, tile[1]), 324: (4, 0), 325: (4, len(data))})
    else:
        tags.update({273: (4, 0), 278: (4, h), 279: (4, len(data))})
    data_at = 8 + 2 + 12 * len(tags) + 4
    ifd = struct.pack("<H", len(tags))
    for tag in sorted(tags):
        kind, value = tags[tag]
        value = data_at if tag in (273, 324) else value
        ifd += struct.pack("<HHIHH" if kind == 3 else "<HHII", tag, kind, 1, value,
                           *([0] if kind == 3 else []))
    raw(name, b"II*\0" + struct.pack("<I", 8) + ifd + struct.pack("<I", 0) + data)


def png(name, w, h):
    """IHDR claiming w x h grey, then an IDAT of a few compressed zeros."""
    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body +
                struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))
    raw(name, b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)) +
        chunk(b"IDAT", zlib.compress(b"\0" * 1024)) + chunk(b"IEND", b""))


def exr(name, w, h):
    """A scanline ZIP EXR whose data window is w x h, with its line offset
    table (one chunk per 16 lines, every entry the one empty chunk)."""
    def attr(n, kind, body):
        return n + b"\0" + kind + b"\0" + struct.pack("<i", len(body)) + body
    head = b"\x76\x2f\x31\x01" + struct.pack("<I", 2)
    head += attr(b"channels", b"chlist", b"Y\0" + struct.pack("<iB3xii", 1, 0, 1, 1) + b"\0")
    head += attr(b"compression", b"compression", b"\x03")
    head += attr(b"dataWindow", b"box2i", struct.pack("<iiii", 0, 0, w - 1, h - 1))
    head += attr(b"displayWindow", b"box2i", struct.pack("<iiii", 0, 0, w - 1, h - 1))
    head += attr(b"lineOrder", b"lineOrder", b"\0")
    head += attr(b"pixelAspectRatio", b"float", struct.pack("<f", 1))
    head += attr(b"screenWindowCenter", b"v2f", struct.pack("<ff", 0, 0))
    head += attr(b"screenWindowWidth", b"float", struct.pack("<f", 1)) + b"\0"
    chunks = (h + 15) // 16
    end = len(head) + 8 * chunks
    raw(name, head + struct.pack("<%dQ" % chunks, *([end] * chunks)) + struct.pack("<ii", 0, 0))


def jpeg(name, w, h, sof):
    """SOI, a quantisation table, a frame header (sof: 0xC0 baseline, 0xC2
    progressive) claiming w x h grey, Huffman tables, a scan of zeros."""
    def seg(marker, body):
        return b"\xff" + bytes([marker]) + struct.pack(">H", len(body) + 2) + body
    huff = bytes([1] + [0] * 15) + b"\0"
    raw(name, b"\xff\xd8" + seg(0xDB, b"\0" + b"\1" * 64) +
        seg(sof, struct.pack(">BHHB", 8, h, w, 1) + b"\x01\x11\x00") +
        seg(0xC4, b"\x00" + huff) + seg(0xC4, b"\x10" + huff) +
        seg(0xDA, b"\x01\x01\x00" + (b"\x00\x3f\x00" if sof == 0xC0 else b"\x00\x00\x00")) +
        b"\0" * 64 + b"\xff\xd9")


tiff("bomb-31623.tif", 31623, 31623)              # as the report's 198-byte TIFF
tiff("bomb-5e9.tif", 100000, 50000)               # more than 2^32 pixels
tiff("bomb-u32.tif", 4294967295, 1)               # a side past 2^31 (was "-1x1x1")
tiff("bomb-tiles.tif", 16, 16, tile=(65536, 65536))  # 16 x 16 in one 2^32-pixel tile
tiff("bomb-memory.tif", 8000, 8000, spp=4, bps=32)  # within the pixels, not the memory
png("bomb-17000.png", 17000, 17000)
exr("bomb-1e10.exr", 100000, 100000)
jpeg("bomb-progressive.jpg", 65000, 65000, 0xC2)  # decoded in OpenImageIO's open
raw("bomb.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 60000 +X 60000\n" + b"\0" * 64)
raw("bomb-8200.pfm", b"Pf\n8200 8200\n-1.0\n" + b"\0" * 64)
raw("bomb.gif", b"GIF89a" + struct.pack("<HHBBB", 65535, 65535, 0x80, 0, 0) + b"\0\0\0\xff\xff\xff" +
    b"\x2c" + struct.pack("<HHHHB", 0, 0, 65535, 65535, 0) + b"\x02\x02\x44\x01\x00\x3b")
vp8l = b"\x2f" + struct.pack("<I", 16383 | 16383 << 14 | 1 << 28) + b"\0" * 16
raw("bomb.webp", b"RIFF" + struct.pack("<I", 12 + len(vp8l)) + b"WEBP" + b"VP8L" +
    struct.pack("<I", len(vp8l)) + vp8l)
# Just above the default limit (8193 x 8192 > 2^26) and whole: a sparse
# file of zeros, 268 MB long and a few KB on disk.
with open(os.path.join(d, "above-default.pfm"), "wb") as f:
    f.write(b"Pf\n8193 8192\n-1.0\n")
    f.truncate(f.tell() + 8193 * 8192 * 4)
# JPEG 2000, decoded in OpenImageIO's open: a codestream (SIZ claiming
# 60000 x 60000 grey, one tile, COD, QCD, an empty tile) and the same in a
# JP2 file's boxes.
def j2k_segment(marker, body):
    return struct.pack(">HH", marker, len(body) + 2) + body


j2k = (b"\xff\x4f" +
       j2k_segment(0xFF51, struct.pack(">HIIIIIIIIH", 0, 60000, 60000, 0, 0, 60000, 60000, 0, 0, 1) +
                   b"\x07\x01\x01") +
       j2k_segment(0xFF52, b"\x00\x00" + struct.pack(">H", 1) + b"\x00\x05\x04\x04\x00\x00") +
       j2k_segment(0xFF5C, b"\x00" * 17) +
       j2k_segment(0xFF90, struct.pack(">HIBB", 0, 30, 0, 1)) + b"\xff\x93" + b"\0" * 16 + b"\xff\xd9")
raw("bomb.j2k", j2k)


def jp2_box(kind, body):
    return struct.pack(">I", len(body) + 8) + kind + body


raw("bomb.jp2", b"\0\0\0\x0cjP  \r\n\x87\n" + jp2_box(b"ftyp", b"jp2 \0\0\0\0jp2 ") +
    jp2_box(b"jp2h", jp2_box(b"ihdr", struct.pack(">IIHBBBB", 60000, 60000, 1, 7, 7, 0, 0)) +
            jp2_box(b"colr", b"\x01\x00\x00" + struct.pack(">I", 17))) + jp2_box(b"jp2c", j2k))
