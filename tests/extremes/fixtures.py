"""Fixtures of tests/extremes/run.sh, written into the directory argv[1]:
PFM textures of every size and value class the cases use, and files that
are not images or are damaged. Standard library only; deterministic."""
import math
import os
import struct
import sys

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
