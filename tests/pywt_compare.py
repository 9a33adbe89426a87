#!/usr/bin/python3
"""Compares wavetex's 2-D D6 transform with PyWavelets.

Usage: /usr/bin/python3 tests/pywt_compare.py --lib build/libwavetex.so --cli build/wavetex

(a) The shared library through ctypes: wt_dwt2d(NULL, WT_BACKEND_CPU, precision,
    WT_FORWARD, plane, width, height, levels) on seeded random images of several
    shapes, every level count the size allows, float32 and float64; the inverse
    is checked against the input and against PyWavelets' coefficients.
(b) The CLI: `wavetex dwt in.pfm out.pfm --precision float|double` on 1- and
    3-channel PFM files written here; the output read back and compared per channel.

The relation (docs/cli.md, `wavetex dwt --help`): with L levels,
    pywt.coeffs_to_array(pywt.wavedec2(x, 'db3', mode='periodization', level=L))
equals our Mallat output for np.roll(x, (-2, -2), axis=(0, 1)) once every block
(s and each h, v, d) is rolled by (+2, +2) in its own coordinates. pywt's cH,
cV, cD are our h (bottom left), v (top right), d (bottom right).

Prints one line per case, then `pywt: N passed, M failed`; exit status 1 on any
failure. When numpy or pywt cannot be imported: exit 1 if CI=true, else 0.
"""
import argparse
import ctypes
import os
import subprocess
import sys
import tempfile
import warnings

try:
    import numpy as np
    import pywt
except ImportError as exc:  # pragma: no cover - depends on the machine
    print("pywt: cannot import numpy/pywt (%s); skipping the PyWavelets comparison" % exc)
    sys.exit(1 if os.environ.get("CI", "").lower() == "true" else 0)

WT_BACKEND_CPU = 0
WT_PRECISION_FLOAT, WT_PRECISION_DOUBLE = 0, 1
WT_FORWARD, WT_INVERSE = 0, 1

# Tolerances, relative to the largest coefficient magnitude of the case:
#  - float64: both sides compute the same orthonormal transform in double; the
#    only differences are rounding (lifting here, convolution in pywt), a few
#    ulps per level, far below 1e-12 of the largest coefficient.
#  - float32: our float result is compared with the exact (float64) pywt
#    coefficients of the same float32 input; float32 rounding (eps 6e-8) over
#    a handful of lifting steps per level and up to 5 levels stays well under
#    2e-6 of the largest coefficient, while any indexing or filter error would
#    be of the order of the coefficients themselves.
TOL = {"float64": 1e-12, "float32": 2e-6}

SHAPES = [(64, 64), (96, 96), (96, 48), (40, 104), (48, 96)]  # (width, height)


class Results:
    def __init__(self):
        self.passed = 0
        self.failed = 0

    def check(self, name, err, tol):
        ok = bool(np.isfinite(err)) and err <= tol
        if ok:
            self.passed += 1
        else:
            self.failed += 1
        print("%s %s: rel_err=%.3g (tol %.0e)" % ("PASS" if ok else "FAIL", name, err, tol))
        return ok

    def fail(self, name, why):
        self.failed += 1
        print("FAIL %s: %s" % (name, why))


def levels_1d(n):
    """The library's rule: a level is taken while n is even and >= 6."""
    levels = 0
    while n % 2 == 0 and n >= 6:
        n //= 2
        levels += 1
    return levels


def levels_2d(width, height):
    return min(levels_1d(width), levels_1d(height))


def pywt_array(x, levels):
    """pywt's periodized db3 decomposition of x (float64), as one array."""
    with warnings.catch_warnings():
        # pywt warns that deep levels "experience boundary effects"; with
        # periodization that is expected and harmless.
        warnings.simplefilter("ignore")
        coeffs = pywt.wavedec2(x, "db3", mode="periodization", level=levels)
    arr, _ = pywt.coeffs_to_array(coeffs)
    return arr


def blocks(width, height, levels):
    """(row0, col0, rows, cols) of every block of the Mallat layout."""
    out = []
    for j in range(1, levels + 1):
        w, h = width >> j, height >> j
        out.append((0, w, h, w))   # v: top right
        out.append((h, 0, h, w))   # h: bottom left
        out.append((h, w, h, w))   # d: bottom right
    w, h = width >> levels, height >> levels
    out.append((0, 0, h, w))       # s: coarsest, top left
    return out


def roll_blocks(arr, levels, shift):
    """Rolls each block of a Mallat layout by (shift, shift) in its own coordinates."""
    height, width = arr.shape
    out = arr.copy()
    for r0, c0, h, w in blocks(width, height, levels):
        out[r0:r0 + h, c0:c0 + w] = np.roll(arr[r0:r0 + h, c0:c0 + w], (shift, shift),
                                            axis=(0, 1))
    return out


def ours_to_pywt(ours, levels):
    return roll_blocks(ours, levels, 2)


def pywt_to_ours(arr, levels):
    return roll_blocks(arr, levels, -2)


def rel_err(a, b):
    scale = float(np.max(np.abs(b)))
    if scale == 0.0:
        scale = 1.0
    return float(np.max(np.abs(np.asarray(a, np.float64) - np.asarray(b, np.float64)))) / scale


# ---------------------------------------------------------------- (a) ctypes

def load_library(path):
    lib = ctypes.CDLL(os.path.abspath(path))
    lib.wt_dwt2d.restype = ctypes.c_int
    lib.wt_dwt2d.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_int,
                             ctypes.c_void_p, ctypes.c_size_t, ctypes.c_size_t, ctypes.c_int]
    lib.wt_status_name.restype = ctypes.c_char_p
    lib.wt_status_name.argtypes = [ctypes.c_int]
    return lib


def lib_dwt2d(lib, plane, direction, levels):
    """Runs wt_dwt2d on a copy of `plane` (float32 or float64, shape (h, w))."""
    data = np.ascontiguousarray(plane).copy()
    precision = WT_PRECISION_DOUBLE if data.dtype == np.float64 else WT_PRECISION_FLOAT
    height, width = data.shape
    st = lib.wt_dwt2d(None, WT_BACKEND_CPU, precision, direction,
                      data.ctypes.data_as(ctypes.c_void_p), width, height, levels)
    if st != 0:
        raise RuntimeError("wt_dwt2d returned %s" % lib.wt_status_name(st).decode())
    return data


def library_cases(lib, res):
    rng = np.random.default_rng(20240611)
    for width, height in SHAPES:
        x64 = rng.standard_normal((height, width))
        for dtype in ("float64", "float32"):
            x = x64.astype(dtype)
            xd = x.astype(np.float64)  # the exact input, for the reference
            tol = TOL[dtype]
            for levels in range(1, levels_2d(width, height) + 1):
                name = "lib %s %dx%d L=%d" % (dtype, width, height, levels)
                ref = pywt_array(xd, levels)
                try:
                    ours = lib_dwt2d(lib, np.roll(x, (-2, -2), axis=(0, 1)), WT_FORWARD, levels)
                except RuntimeError as exc:
                    res.fail(name + " forward", str(exc))
                    continue
                res.check(name + " forward vs pywt", rel_err(ours_to_pywt(ours, levels), ref),
                          tol)
                # Inverse of our own output gives the (shifted) input back.
                back = lib_dwt2d(lib, ours, WT_INVERSE, levels)
                res.check(name + " inverse(forward)",
                          rel_err(np.roll(back, (2, 2), axis=(0, 1)), xd), tol)
                # Inverse of pywt's coefficients, moved into our layout.
                coefs = pywt_to_ours(ref, levels).astype(dtype)
                back = lib_dwt2d(lib, coefs, WT_INVERSE, levels)
                res.check(name + " inverse(pywt coefficients)",
                          rel_err(np.roll(back, (2, 2), axis=(0, 1)), xd), tol)


# ---------------------------------------------------------------- (b) the CLI

def write_pfm(path, img):
    """img: (h, w) or (h, w, 3) float32, top row first. Little-endian PFM."""
    img = np.asarray(img, dtype="<f4")
    if img.ndim == 2:
        magic, height, width = b"Pf", img.shape[0], img.shape[1]
    else:
        assert img.shape[2] == 3
        magic, height, width = b"PF", img.shape[0], img.shape[1]
    with open(path, "wb") as f:
        f.write(magic + b"\n%d %d\n-1.0\n" % (width, height))
        f.write(img[::-1].tobytes())  # PFM stores the bottom row first


def read_pfm(path):
    with open(path, "rb") as f:
        data = f.read()
    tokens, pos = [], 0
    while len(tokens) < 4:  # magic, width, height, scale, each ended by whitespace
        while data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        tokens.append(data[start:pos])
    pos += 1  # the single whitespace character after the scale
    magic, width, height, scale = tokens[0], int(tokens[1]), int(tokens[2]), float(tokens[3])
    channels = {b"Pf": 1, b"PF": 3}[magic]
    dtype = "<f4" if scale < 0 else ">f4"
    count = width * height * channels
    arr = np.frombuffer(data, dtype=dtype, count=count, offset=pos).astype(np.float32)
    shape = (height, width) if channels == 1 else (height, width, 3)
    return arr.reshape(shape)[::-1].copy()


def cli_cases(cli, res):
    rng = np.random.default_rng(7)
    cases = [((64, 48), 1, None), ((40, 104), 3, None), ((96, 96), 3, 2)]
    with tempfile.TemporaryDirectory(prefix="wavetex-pywt-") as tmp:
        for (width, height), channels, levels in cases:
            shape = (height, width) if channels == 1 else (height, width, channels)
            img = rng.random(shape).astype(np.float32)
            src = os.path.join(tmp, "in-%dx%dx%d.pfm" % (width, height, channels))
            write_pfm(src, img)
            use_levels = levels if levels is not None else levels_2d(width, height)
            planes = img[..., None] if channels == 1 else img
            for precision in ("float", "double"):
                name = "cli %s %dx%d %dch L=%d" % (precision, width, height, channels,
                                                   use_levels)
                dst = os.path.join(tmp, "out-%s.pfm" % precision)
                cmd = [cli, "dwt", src, dst, "--precision", precision]
                if levels is not None:
                    cmd += ["--levels", str(levels)]
                proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
                if proc.returncode != 0:
                    res.fail(name, "exit %d: %s" % (proc.returncode,
                                                    proc.stderr.decode().strip()))
                    continue
                out = read_pfm(dst)
                out = out[..., None] if channels == 1 else out
                if out.shape != planes.shape:
                    res.fail(name, "output shape %s, expected %s" % (out.shape, planes.shape))
                    continue
                # The output is float32 for both precisions: float32 tolerance.
                for ch in range(channels):
                    x = np.roll(planes[..., ch].astype(np.float64), (2, 2), axis=(0, 1))
                    # Our output for x shifted left by 2 is pywt's for x; so our
                    # output for the file's plane p is pywt's for roll(p, +2).
                    ref = pywt_array(x, use_levels)
                    res.check("%s channel %d" % (name, ch),
                              rel_err(ours_to_pywt(out[..., ch], use_levels), ref),
                              TOL["float32"])
                os.remove(dst)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--lib", required=True, help="path of libwavetex.so")
    ap.add_argument("--cli", required=True, help="path of the wavetex executable")
    args = ap.parse_args()

    res = Results()
    try:
        lib = load_library(args.lib)
    except OSError as exc:
        res.fail("load %s" % args.lib, str(exc))
    else:
        library_cases(lib, res)
    if os.access(args.cli, os.X_OK):
        cli_cases(os.path.abspath(args.cli), res)
    else:
        res.fail("cli", "%s is not executable" % args.cli)
    print("pywt: %d passed, %d failed" % (res.passed, res.failed))
    return 1 if res.failed else 0


if __name__ == "__main__":
    sys.exit(main())
