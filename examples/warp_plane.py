#!/usr/bin/env python3
"""warp_plane.py: examples/warp_plane.c through ctypes alone (no compiled module).

Loads the installed libwavetex (its directory from `pkg-config --variable=libdir
wavetex`, the file its soname, libwavetex.so.1), builds the same seeded 128 x 128
RGB checkerboard, warps it onto a 64 x 64 plane towards the horizon with a
gaussian prefilter by the default method (interp) and by the `direct` ground
truth, and prints the PSNR between them and a CRC-32 of the interp image's
float bytes: the same numbers as the C program, to the bit.

Usage: warp_plane.py [PKG_CONFIG_ARGUMENT...]
  e.g. warp_plane.py --define-variable=prefix=/stage/usr/local for a staged
  install (the arguments go to pkg-config before --variable=libdir).

When WAVETEX_EXAMPLE_LAYOUT holds the line examples/layout.c prints (make
examples-check sets it), the ctypes structs below are checked against it, size
and every field offset, before any call.

Exit status 0 when every call succeeds and the PSNR is above MIN_PSNR_DB.
"""
import ctypes
import os
import subprocess
import sys
import zlib

# The ABI these declarations mirror: a library with another soname may lay its
# structs out differently, so it is not loaded.
SONAME = "libwavetex.so.1"

TEX, SQUARE, OUT, CHANNELS = 128, 16, 64, 3
SEED = 12345
# As warp_plane.c: interp at its default tol is 60-80 dB from `direct` on such
# scenes; a real error (wrong mapping or filter) gives 10-30 dB.
MIN_PSNR_DB = 50.0

# Enum values from include/wavetex.h (C enums are int-sized here; checked below).
WT_OK = 0
WT_FILTER_GAUSSIAN = 0
WT_METHOD_DIRECT = 1

c_double_p = ctypes.POINTER(ctypes.c_double)

# ---- The structs, field for field as include/wavetex.h declares them.
MAP_FORWARD = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_double,
                               ctypes.c_double, c_double_p, c_double_p)
MAP_JACOBIAN_DET = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_double,
                                    ctypes.c_double, c_double_p)
MAP_INVERSE = MAP_FORWARD
FILTER_EVAL = ctypes.CFUNCTYPE(ctypes.c_double, ctypes.c_void_p, ctypes.c_double)
PROGRESS = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_double)


class wt_mapping(ctypes.Structure):
    _fields_ = [
        ("h", ctypes.c_double * 9),
        ("hinv", ctypes.c_double * 9),
        ("det", ctypes.c_double),
        ("forward", MAP_FORWARD),
        ("jacobian_det", MAP_JACOBIAN_DET),
        ("inverse", MAP_INVERSE),
        ("user", ctypes.c_void_p),
    ]


class wt_prefilter(ctypes.Structure):
    _fields_ = [
        ("kind", ctypes.c_int),            # wt_filter_kind
        ("sigma", ctypes.c_double),
        ("radius", ctypes.c_double),
        ("eval", FILTER_EVAL),
        ("user", ctypes.c_void_p),
        ("reserved", ctypes.c_uint64 * 3),  # room to grow (docs/abi.md)
    ]


class wt_warp_params(ctypes.Structure):
    _fields_ = [
        ("method", ctypes.c_int),          # wt_method
        ("background", ctypes.c_float * 4),
        ("border", ctypes.c_float * 4),
        ("tol", ctypes.c_double),
        ("refine_tol", ctypes.c_double),
        ("patch_levels", ctypes.c_int),
        ("filter_threshold", ctypes.c_double),
        ("max_depth", ctypes.c_int),
        ("model", ctypes.c_int),           # wt_texel_model
        ("interp_alpha", ctypes.c_double),
        ("aniso_levels", ctypes.c_int),
        ("interp_shear", ctypes.c_int),
        ("detail_tol", ctypes.c_double),
        ("error_map", ctypes.POINTER(ctypes.c_float)),
        ("interp_device", ctypes.c_int),   # wt_interp_device
        ("max_aniso", ctypes.c_double),
        ("horizon_periods", ctypes.c_double),
        ("progress", PROGRESS),
        ("progress_user", ctypes.c_void_p),
        ("backend", ctypes.c_int),         # wt_backend
        ("threads", ctypes.c_int),
        ("tile_pixels", ctypes.c_size_t),
        ("merge_precision", ctypes.c_int),  # wt_precision
        ("reserved", ctypes.c_uint64 * 10),  # room to grow (docs/abi.md)
    ]


MIRRORED = (wt_mapping, wt_prefilter, wt_warp_params)


def check_layout(text):
    """Compares the ctypes layouts with `NAME=VALUE` words from examples/layout.c."""
    c = {}
    for word in text.split():
        name, _, value = word.partition("=")
        c[name] = int(value)
    problems = []
    if c.get("enum.sizeof") != ctypes.sizeof(ctypes.c_int):
        problems.append("enum: C %s bytes, ctypes c_int %d" %
                        (c.get("enum.sizeof"), ctypes.sizeof(ctypes.c_int)))
    for cls in MIRRORED:
        sname = cls.__name__
        if c.get(sname + ".sizeof") != ctypes.sizeof(cls):
            problems.append("%s: sizeof C %s, ctypes %d" %
                            (sname, c.get(sname + ".sizeof"), ctypes.sizeof(cls)))
        c_fields = {k[len(sname) + 1:] for k in c
                    if k.startswith(sname + ".") and k != sname + ".sizeof"}
        py_fields = {f[0] for f in cls._fields_}
        if c_fields != py_fields:
            problems.append("%s: fields only in C %s, only in ctypes %s" %
                            (sname, sorted(c_fields - py_fields), sorted(py_fields - c_fields)))
        for f in cls._fields_:
            off = getattr(cls, f[0]).offset
            if f[0] in c_fields and c[sname + "." + f[0]] != off:
                problems.append("%s.%s: offset C %d, ctypes %d" %
                                (sname, f[0], c[sname + "." + f[0]], off))
    for p in problems:
        print("warp_plane.py: layout mismatch: " + p, file=sys.stderr)
    if problems:
        sys.exit(1)
    print("ctypes layouts match the header: " + ", ".join(
        "%s (%d bytes)" % (cls.__name__, ctypes.sizeof(cls)) for cls in MIRRORED))


def load_library(pkg_config_args):
    cmd = ["pkg-config"] + pkg_config_args + ["--variable=libdir", "wavetex"]
    try:
        libdir = subprocess.run(cmd, check=True, stdout=subprocess.PIPE,
                                universal_newlines=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError) as e:
        sys.exit("warp_plane.py: %s failed: %s" % (" ".join(cmd), e))
    if not libdir:
        sys.exit("warp_plane.py: pkg-config gave no libdir for wavetex")
    path = os.path.join(libdir, SONAME)
    print("loading " + path)
    lib = ctypes.CDLL(path)

    P = ctypes.POINTER
    vp, sz, st = ctypes.c_void_p, ctypes.c_size_t, ctypes.c_int
    float_p = P(ctypes.c_float)
    protos = {
        "wt_version_string": (ctypes.c_char_p, []),
        "wt_status_string": (ctypes.c_char_p, [st]),
        "wt_status_name": (ctypes.c_char_p, [st]),
        "wt_context_create": (st, [P(vp)]),
        "wt_context_free": (None, [vp]),
        "wt_context_errmsg": (ctypes.c_char_p, [vp]),
        # params: NULL for the defaults
        "wt_texture_create": (st, [vp, float_p, sz, sz, ctypes.c_int, vp, P(vp)]),
        "wt_texture_free": (None, [vp]),
        "wt_mapping_perspective": (st, [vp, c_double_p, c_double_p, P(wt_mapping)]),
        "wt_prefilter_defaults": (None, [P(wt_prefilter), ctypes.c_int]),
        "wt_warp_params_defaults": (None, [P(wt_warp_params)]),
        # stats: NULL
        "wt_warp": (st, [vp, vp, P(wt_mapping), P(wt_prefilter), sz, sz,
                         P(wt_warp_params), float_p, vp]),
        "wt_psnr": (st, [float_p, float_p, sz, ctypes.c_double, c_double_p]),
    }
    for name, (restype, argtypes) in protos.items():
        fn = getattr(lib, name)
        fn.restype = restype
        fn.argtypes = argtypes
    return lib


def make_texture():
    """The texture of warp_plane.c, value for value (doubles rounded to float)."""
    n = TEX // SQUARE
    state = SEED
    colour = []
    for i in range(n * n):
        light = ((i % n) + (i // n)) % 2
        rgb = []
        for _ in range(CHANNELS):
            state = (state * 1664525 + 1013904223) & 0xFFFFFFFF
            rgb.append((0.6 if light else 0.05) + 0.35 * ((state >> 8) / 16777216.0))
        colour.append(rgb)
    px = (ctypes.c_float * (TEX * TEX * CHANNELS))()
    k = 0
    for y in range(TEX):
        row = colour[(y // SQUARE) * n:(y // SQUARE + 1) * n]
        for x in range(TEX):
            for v in row[x // SQUARE]:
                px[k] = v
                k += 1
    return px


def main():
    layout = os.environ.get("WAVETEX_EXAMPLE_LAYOUT")
    if layout:
        check_layout(layout)
    else:
        print("ctypes layouts not checked (WAVETEX_EXAMPLE_LAYOUT unset; "
              "make examples-check sets it)")
    lib = load_library(sys.argv[1:])
    print("libwavetex %s" % lib.wt_version_string().decode())

    ctx = ctypes.c_void_p()
    tex = ctypes.c_void_p()

    def check(status, what):
        if status != WT_OK:
            msg = lib.wt_context_errmsg(ctx).decode() if ctx else ""
            sys.exit("warp_plane.py: %s: %s (%s)%s" % (
                what, lib.wt_status_string(status).decode(),
                lib.wt_status_name(status).decode(), ": " + msg if msg else ""))

    try:
        check(lib.wt_context_create(ctypes.byref(ctx)), "wt_context_create")
        texels = make_texture()
        check(lib.wt_texture_create(ctx, texels, TEX, TEX, CHANNELS, None, ctypes.byref(tex)),
              "wt_texture_create")
        src = (ctypes.c_double * 8)(0, 0, TEX, 0, TEX, TEX, 0, TEX)
        dst = (ctypes.c_double * 8)(0.3 * OUT, 0.3 * OUT, 0.7 * OUT, 0.3 * OUT,
                                    1.0 * OUT, 1.0 * OUT, 0.0, 1.0 * OUT)
        mapping = wt_mapping()
        check(lib.wt_mapping_perspective(ctx, src, dst, ctypes.byref(mapping)),
              "wt_mapping_perspective")
        prefilter = wt_prefilter()
        lib.wt_prefilter_defaults(ctypes.byref(prefilter), WT_FILTER_GAUSSIAN)

        n_out = OUT * OUT * CHANNELS
        interp = (ctypes.c_float * n_out)()
        direct = (ctypes.c_float * n_out)()
        params = wt_warp_params()
        lib.wt_warp_params_defaults(ctypes.byref(params))  # interp, tol 1e-3
        check(lib.wt_warp(ctx, tex, ctypes.byref(mapping), ctypes.byref(prefilter), OUT, OUT,
                          ctypes.byref(params), interp, None), "wt_warp (interp)")
        params.method = WT_METHOD_DIRECT
        check(lib.wt_warp(ctx, tex, ctypes.byref(mapping), ctypes.byref(prefilter), OUT, OUT,
                          ctypes.byref(params), direct, None), "wt_warp (direct)")
        psnr = ctypes.c_double()
        check(lib.wt_psnr(direct, interp, n_out, 1.0, ctypes.byref(psnr)), "wt_psnr")
    finally:
        lib.wt_texture_free(tex)
        lib.wt_context_free(ctx)

    print("%dx%d RGB checkerboard (seed %d) on a plane to the horizon, %dx%d output, "
          "gaussian sigma %g" % (TEX, TEX, SEED, OUT, OUT, prefilter.sigma))
    print("PSNR interp against direct: %.2f dB (threshold %.0f dB)" % (psnr.value, MIN_PSNR_DB))
    print("CRC-32 of the interp image: %08x" % zlib.crc32(bytes(interp)))
    if not psnr.value > MIN_PSNR_DB:
        sys.exit("warp_plane.py: PSNR %.2f dB is not above %.0f dB" % (psnr.value, MIN_PSNR_DB))
    return 0


if __name__ == "__main__":
    sys.exit(main())
