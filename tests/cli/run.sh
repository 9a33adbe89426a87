#!/bin/sh
# Golden tests of the wavetex command-line tool.
#
# Usage: sh tests/cli/run.sh build/wavetex
#        WAVETEX_UPDATE_GOLDEN=1 sh tests/cli/run.sh build/wavetex   (rewrite goldens)
#
# Each test runs the CLI in a scratch directory with relative file names, so
# messages do not depend on where it runs. Golden files are
# tests/cli/expected/NAME.out and NAME.err; a missing one means "empty".
# Every failure case also asserts: the documented exit status, a message on
# stderr starting "wavetex: ", nothing on stdout, OUT not created, a
# pre-existing OUT unchanged, IN unchanged, and no temporary file left behind.
# Prints PASS/FAIL/SKIP lines and last `cli: N passed, M failed`.
set -u

if [ $# -ne 1 ]; then
    echo "usage: sh tests/cli/run.sh path/to/wavetex" >&2
    exit 2
fi
BIN=$1
case $BIN in
/*) ;;
*) BIN=$(pwd)/$BIN ;;
esac
if [ ! -x "$BIN" ]; then
    echo "run.sh: $BIN is not an executable" >&2
    exit 2
fi

HERE=$(cd "$(dirname "$0")" && pwd)
EXP=$HERE/expected
TMP=$(mktemp -d "${TMPDIR:-/tmp}/wavetex-cli.XXXXXX") || exit 2
trap 'rm -rf "$TMP"' EXIT
trap 'exit 130' INT TERM
WORK=$TMP/work # where commands run
RES=$TMP/res   # their stdout/stderr
mkdir -p "$WORK" "$RES"
UPDATE=${WAVETEX_UPDATE_GOLDEN:-}

# Python (standard library only) writes the float test images and compares PFMs.
if [ -x /usr/bin/python3 ]; then
    PY=/usr/bin/python3
elif command -v python3 >/dev/null 2>&1; then
    PY=python3
else
    echo "run.sh: python3 is needed to write the float test images" >&2
    exit 2
fi
OIIOTOOL=
if command -v oiiotool >/dev/null 2>&1; then OIIOTOOL=oiiotool; fi

pass=0
fail=0
T=
WHY=

t_begin() { T=$1; WHY=; }
t_why() { WHY="${WHY}${WHY:+; }$1"; }
t_end() {
    if [ -z "$WHY" ]; then
        pass=$((pass + 1))
        echo "PASS $T"
    else
        fail=$((fail + 1))
        echo "FAIL $T: $WHY"
    fi
}
skip() { echo "SKIP $1: $2"; }

# run NAME CMD...: runs CMD in $WORK; stdout/stderr in $RES/NAME.{out,err}; status in RC.
run() {
    _n=$1
    shift
    (cd "$WORK" && "$@") >"$RES/$_n.out" 2>"$RES/$_n.err"
    RC=$?
}

# golden_stream NAME GOLDEN STREAM: compare $RES/NAME.STREAM (out or err) with
# expected/GOLDEN.STREAM.
golden_stream() {
    _got=$RES/$1.$3
    _want=$EXP/$2.$3
    if [ -n "$UPDATE" ]; then
        if [ -s "$_got" ]; then cp "$_got" "$_want"; else rm -f "$_want"; fi
        return
    fi
    if [ -f "$_want" ]; then
        if ! cmp -s "$_got" "$_want"; then
            t_why "std$3 differs from expected/$2.$3"
            diff "$_want" "$_got" | sed -n '1,12s/^/    /p'
        fi
    elif [ -s "$_got" ]; then
        t_why "unexpected std$3: $(head -n 2 "$_got" | tr '\n' ' ')"
    fi
}

# golden NAME [GOLDEN]: compare $RES/NAME.{out,err} with expected/GOLDEN.{out,err}.
golden() {
    golden_stream "$1" "${2:-$1}" out
    golden_stream "$1" "${2:-$1}" err
}

sum_of() {
    if [ -e "$WORK/$1" ]; then cksum <"$WORK/$1"; else echo absent; fi
}

no_temp_files() {
    _left=$(find "$WORK" -name '.wavetex-*' 2>/dev/null)
    if [ -n "$_left" ]; then
        t_why "temporary file left: $_left"
        find "$WORK" -name '.wavetex-*' -exec rm -f {} +
    fi
}

# expect_failure NAME CODE IN OUT PATTERN CMD...
#   IN, OUT: paths relative to $WORK, or - for none. PATTERN: empty to compare
#   stderr with the golden file, else an extended regex stderr must match
#   (for messages that quote third-party libraries).
expect_failure() {
    _name=$1 _code=$2 _in=$3 _out=$4 _pat=$5
    shift 5
    t_begin "$_name"
    _insum=-
    [ "$_in" != - ] && _insum=$(sum_of "$_in")
    [ "$_out" != - ] && rm -f "$WORK/$_out"
    run "$_name" "$@"
    [ "$RC" = "$_code" ] || t_why "exit $RC, expected $_code"
    [ -s "$RES/$_name.err" ] || t_why "no message on stderr"
    head -n 1 "$RES/$_name.err" | grep -q '^wavetex: ' || t_why "message does not start with 'wavetex: '"
    [ -s "$RES/$_name.out" ] && t_why "output on stdout"
    if [ -z "$_pat" ]; then
        golden "$_name"
    elif ! grep -Eq "$_pat" "$RES/$_name.err"; then
        t_why "stderr does not match /$_pat/: $(head -n 1 "$RES/$_name.err")"
    fi
    [ "$_out" != - ] && [ -e "$WORK/$_out" ] && t_why "OUT was created"
    if [ "$_out" != - ] && [ -d "$(dirname "$WORK/$_out")" ]; then
        # Again with OUT already there: it must stay as it was.
        printf 'pre-existing output\n' >"$WORK/$_out"
        _before=$(sum_of "$_out")
        run "$_name.again" "$@"
        [ "$RC" = "$_code" ] || t_why "with OUT present: exit $RC, expected $_code"
        [ "$(sum_of "$_out")" = "$_before" ] || t_why "pre-existing OUT was changed"
        rm -f "$WORK/$_out"
    fi
    [ "$_in" != - ] && [ "$(sum_of "$_in")" != "$_insum" ] && t_why "IN was changed"
    no_temp_files
    t_end
}

# expect_ok NAME CMD...: exit 0, nothing on stderr (stdout checked by the caller).
expect_ok() {
    _name=$1
    shift
    t_begin "$_name"
    run "$_name" "$@"
    [ "$RC" = 0 ] || t_why "exit $RC: $(head -n 2 "$RES/$_name.err" | tr '\n' ' ')"
    [ -s "$RES/$_name.err" ] && [ "$RC" = 0 ] && t_why "stderr: $(head -n 2 "$RES/$_name.err" | tr '\n' ' ')"
}

# pfm_max_diff A B [rel]: largest absolute difference of two PFM files ("shape"
# if they differ in size); with rel, largest |a - b| / max(|a|, |b|, 1e-3):
# relative, except that values near 0 (a black sky) count against 1e-3.
# Python standard library only.
pfm_max_diff() {
    "$PY" - "$WORK/$1" "$WORK/$2" "${3:-abs}" <<'EOF'
import struct, sys
def read(path):
    data = open(path, "rb").read()
    tokens, pos = [], 0
    while len(tokens) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        tokens.append(data[start:pos])
    pos += 1
    ch = {b"Pf": 1, b"PF": 3}[tokens[0]]
    w, h, scale = int(tokens[1]), int(tokens[2]), float(tokens[3])
    n = w * h * ch
    vals = struct.unpack(("<" if scale < 0 else ">") + "%df" % n, data[pos:pos + 4 * n])
    return (w, h, ch), vals
sa, a = read(sys.argv[1])
sb, b = read(sys.argv[2])
if sa != sb:
    print("shape")
elif sys.argv[3] == "rel":
    print("%.9g" % max(abs(x - y) / max(abs(x), abs(y), 1e-3) for x, y in zip(a, b)))
else:
    print("%.9g" % max(abs(x - y) for x, y in zip(a, b)))
EOF
}

# pfm_info FILE: "WxHxC" of a PFM.
pfm_info() {
    "$PY" - "$WORK/$1" <<'EOF'
import sys
data = open(sys.argv[1], "rb").read(64).split()
print("%sx%sx%d" % (data[1].decode(), data[2].decode(), {b"Pf": 1, b"PF": 3}[data[0]]))
EOF
}

# pfm_const_dev FILE V1,V2,V3: largest |pixel - V| / |V| over the channels of a PFM.
pfm_const_dev() {
    "$PY" - "$WORK/$1" "$2" <<'EOF'
import struct, sys
data = open(sys.argv[1], "rb").read()
want = [float(v) for v in sys.argv[2].split(",")]
tokens, pos = [], 0
while len(tokens) < 4:
    while data[pos:pos + 1].isspace():
        pos += 1
    start = pos
    while not data[pos:pos + 1].isspace():
        pos += 1
    tokens.append(data[start:pos])
pos += 1
ch = {b"Pf": 1, b"PF": 3}[tokens[0]]
n = int(tokens[1]) * int(tokens[2]) * ch
vals = struct.unpack(("<" if float(tokens[3]) < 0 else ">") + "%df" % n, data[pos:pos + 4 * n])
print("%.9g" % max(abs(v - want[i % ch]) / abs(want[i % ch]) for i, v in enumerate(vals)))
EOF
}

# pfm_pixel FILE X Y: the channels of pixel (X, Y) (row Y from the top), "%.6f" each.
pfm_pixel() {
    "$PY" - "$WORK/$1" "$2" "$3" <<'EOF'
import struct, sys
data = open(sys.argv[1], "rb").read()
tokens, pos = [], 0
while len(tokens) < 4:
    while data[pos:pos + 1].isspace():
        pos += 1
    start = pos
    while not data[pos:pos + 1].isspace():
        pos += 1
    tokens.append(data[start:pos])
pos += 1
ch = {b"Pf": 1, b"PF": 3}[tokens[0]]
w, h = int(tokens[1]), int(tokens[2])
x, y = int(sys.argv[2]), int(sys.argv[3])
at = pos + 4 * ch * ((h - 1 - y) * w + x)  # PFM stores the bottom row first
vals = struct.unpack(("<" if float(tokens[3]) < 0 else ">") + "%df" % ch, data[at:at + 4 * ch])
print(",".join("%.6f" % v for v in vals))
EOF
}

# lt A B: true when the number A < B.
lt() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a + 0 < b + 0) }'; }

# Tests about something other than the backend pass --backend cpu, so that
# they neither depend on this machine's OpenCL device nor see the note that
# the default backend prints without one; the backend tests at the end
# exercise the default rule.

# ---------------------------------------------------------------- inputs
make_inputs() {
    # Random PFMs (1 and 3 channels), one with a NaN, one with -inf, an odd size.
    "$PY" - "$WORK" <<'EOF'
import math, random, struct, sys, os
d = sys.argv[1]
def pfm(name, w, h, ch, bad=None):
    rnd = random.Random(name)
    px = [rnd.random() for _ in range(w * h * ch)]
    if bad is not None:
        x, y, c, v = bad
        px[(y * w + x) * ch + c] = v
    rows = [px[y * w * ch:(y + 1) * w * ch] for y in range(h)]
    with open(os.path.join(d, name), "wb") as f:
        f.write(b"%s\n%d %d\n-1.0\n" % (b"Pf" if ch == 1 else b"PF", w, h))
        for row in reversed(rows):
            f.write(struct.pack("<%df" % len(row), *row))
pfm("gray.pfm", 64, 48, 1)
pfm("rgb.pfm", 40, 104, 3)
pfm("nan.pfm", 12, 8, 3, (7, 5, 1, float("nan")))
pfm("inf.pfm", 16, 16, 1, (0, 3, 0, -math.inf))
pfm("odd.pfm", 33, 17, 1)
def pfm_pixels(name, w, h, ch, px):
    rows = [px[y * w * ch:(y + 1) * w * ch] for y in range(h)]
    with open(os.path.join(d, name), "wb") as f:
        f.write(b"%s\n%d %d\n-1.0\n" % (b"Pf" if ch == 1 else b"PF", w, h))
        for row in reversed(rows):
            f.write(struct.pack("<%df" % len(row), *row))
# warp: a 32x32 RGB checkerboard of 4x4 squares, a constant, a 4x4 probe.
checker = []
for y in range(32):
    for x in range(32):
        light = ((x // 8) + (y // 8)) % 2 == 0
        checker += [0.9, 0.8, 0.7] if light else [0.1, 0.2, 0.3]
pfm_pixels("checker.pfm", 32, 32, 3, checker)
pfm_pixels("const.pfm", 24, 16, 3, [0.25, 0.5, 0.75] * (24 * 16))
pfm("tiny.pfm", 4, 4, 1)
EOF
}

make_inputs
# A real PNG, written by the CLI itself, and a truncated copy of it.
(cd "$WORK" && "$BIN" demo --size 32 --warp-size 0 --out png --backend cpu >/dev/null 2>&1)
if [ -f "$WORK/png/original.png" ]; then
    cp "$WORK/png/original.png" "$WORK/image.png"
    head -c 600 "$WORK/image.png" >"$WORK/trunc.png"
fi
if [ -n "$OIIOTOOL" ]; then
    "$OIIOTOOL" --pattern constant:color=0.1,0.2,0.3,0.4,0.5 16x16 5 -d float -o "$WORK/five.exr" >/dev/null 2>&1
    "$OIIOTOOL" --pattern fill:top=0.1,0.2,0.3,1:bottom=0.9,0.8,0.7,0.5 24x24 4 -d float -o "$WORK/rgba.exr" >/dev/null 2>&1
fi

# ---------------------------------------------------------------- help, version
for t in "help:--help" "help-short:-h" "version:--version"; do
    name=${t%%:*}
    expect_ok "$name" "$BIN" "${t#*:}"
    golden "$name" "$([ "$name" = help-short ] && echo help || echo "$name")"
    t_end
done
for cmd in info dwt compress warp bench demo; do
    expect_ok "$cmd-help" "$BIN" "$cmd" --help
    golden "$cmd-help"
    t_end
    expect_ok "help-$cmd" "$BIN" help "$cmd"
    golden "help-$cmd" "$cmd-help"
    t_end
done
expect_ok "bench-dwt-help" "$BIN" bench dwt --help
golden "bench-dwt-help" "bench-help"
t_end
expect_ok "bench-warp-help" "$BIN" bench warp --help
golden "bench-warp-help" "bench-help"
t_end
expect_ok "bench-trade-help" "$BIN" bench trade --help
golden "bench-trade-help" "bench-trade-help"
t_end
# docs/cli.md's option reference is what --help prints (scripts/cli_options_doc.sh).
t_begin cli-options-doc
sh "$HERE/../../scripts/cli_options_doc.sh" "$BIN" --check >"$RES/options-doc.err" 2>&1 ||
    t_why "docs/cli.md's option reference is stale: $(head -n 1 "$RES/options-doc.err")"
t_end

# ---------------------------------------------------------------- usage errors (exit 2)
expect_failure no-command 2 - - "" "$BIN"
expect_failure unknown-command 2 - - "" "$BIN" frobnicate
expect_failure unknown-top-option 2 - - "" "$BIN" --frobnicate
expect_failure help-unknown-command 2 - - "" "$BIN" help frobnicate
expect_failure dwt-unknown-option 2 gray.pfm out.pfm "" "$BIN" dwt gray.pfm out.pfm --frobnicate
expect_failure dwt-unknown-short-option 2 gray.pfm out.pfm "" "$BIN" dwt -x gray.pfm out.pfm
expect_failure dwt-option-with-value 2 gray.pfm out.pfm "" "$BIN" dwt gray.pfm out.pfm --inverse=yes
expect_failure dwt-levels-missing-value 2 gray.pfm out.pfm "" "$BIN" dwt gray.pfm out.pfm --levels
expect_failure dwt-levels-abc 2 gray.pfm out.pfm "" "$BIN" dwt gray.pfm out.pfm --levels abc
expect_failure dwt-levels-3x 2 gray.pfm out.pfm "" "$BIN" dwt gray.pfm out.pfm --levels 3x
expect_failure dwt-levels-empty 2 gray.pfm out.pfm "" "$BIN" dwt gray.pfm out.pfm --levels=
expect_failure dwt-levels-1e999 2 gray.pfm out.pfm "" "$BIN" dwt gray.pfm out.pfm --levels 1e999
expect_failure dwt-levels-negative 2 gray.pfm out.pfm "" "$BIN" dwt gray.pfm out.pfm --levels -1
expect_failure dwt-levels-huge 2 gray.pfm out.pfm "" "$BIN" dwt gray.pfm out.pfm --levels 99999999999999999999
expect_failure dwt-levels-space 2 gray.pfm out.pfm "" "$BIN" dwt gray.pfm out.pfm --levels " 3"
expect_failure dwt-too-many-levels 2 gray.pfm out.pfm "" "$BIN" dwt gray.pfm out.pfm --levels 5
expect_failure dwt-odd-size-levels 2 odd.pfm out.pfm "" "$BIN" dwt odd.pfm out.pfm --levels 1
expect_failure dwt-bad-backend 2 gray.pfm out.pfm "" "$BIN" dwt gray.pfm out.pfm --backend gpu
expect_failure dwt-bad-precision 2 gray.pfm out.pfm "" "$BIN" dwt gray.pfm out.pfm --precision half
expect_failure dwt-missing-in-out 2 - - "" "$BIN" dwt
expect_failure dwt-missing-out 2 gray.pfm - "" "$BIN" dwt gray.pfm
expect_failure dwt-extra-argument 2 gray.pfm out.pfm "" "$BIN" dwt gray.pfm out.pfm extra
expect_failure dwt-png-output 2 gray.pfm out.png "" "$BIN" dwt gray.pfm out.png
expect_failure dwt-jpeg-output 2 gray.pfm out.jpg "" "$BIN" dwt gray.pfm out.jpg
expect_failure dwt-no-extension 2 gray.pfm out "" "$BIN" dwt gray.pfm out
expect_failure dwt-out-is-in 2 gray.pfm - "" "$BIN" dwt gray.pfm gray.pfm
expect_failure dwt-out-is-in-other-name 2 gray.pfm - "" "$BIN" dwt gray.pfm ./gray.pfm
if [ -f "$WORK/rgba.exr" ]; then
    expect_failure dwt-pfm-four-channels 2 rgba.exr out.pfm "" "$BIN" dwt rgba.exr out.pfm
else
    skip dwt-pfm-four-channels "no oiiotool to make a 4-channel image"
fi
expect_failure compress-no-budget 2 image.png out.png "" "$BIN" compress image.png out.png
expect_failure compress-both-budgets 2 image.png out.png "" "$BIN" compress image.png out.png --keep 0.1 --threshold 0.1
expect_failure compress-keep-abc 2 image.png out.png "" "$BIN" compress image.png out.png --keep abc
expect_failure compress-keep-1e999 2 image.png out.png "" "$BIN" compress image.png out.png --keep 1e999
expect_failure compress-keep-above-1 2 image.png out.png "" "$BIN" compress image.png out.png --keep 1.5
expect_failure compress-keep-negative 2 image.png out.png "" "$BIN" compress image.png out.png --keep -0.1
expect_failure compress-keep-nan 2 image.png out.png "" "$BIN" compress image.png out.png --keep nan
expect_failure compress-keep-empty 2 image.png out.png "" "$BIN" compress image.png out.png --keep ""
expect_failure compress-threshold-negative 2 image.png out.png "" "$BIN" compress image.png out.png --threshold -1
expect_failure compress-bad-wrap 2 image.png out.png "" "$BIN" compress image.png out.png --keep 0.1 --wrap clamp
expect_failure compress-too-many-levels 2 image.png out.png "" "$BIN" compress image.png out.png --keep 0.1 --levels 4
expect_failure compress-unknown-format 2 image.png out.xyz "" "$BIN" compress image.png out.xyz --keep 0.1
expect_failure bench-no-subcommand 2 - - "" "$BIN" bench
expect_failure bench-unknown 2 - - "" "$BIN" bench fft --size 64
expect_failure bench-no-size 2 - - "" "$BIN" bench dwt
expect_failure bench-size-abc 2 - - "" "$BIN" bench dwt --size abc
expect_failure bench-size-zero 2 - - "" "$BIN" bench dwt --size 0
expect_failure bench-size-3x 2 - - "" "$BIN" bench dwt --size 3x
expect_failure bench-runs-zero 2 - - "" "$BIN" bench dwt --size 64 --runs 0
expect_failure bench-too-many-levels 2 - - "" "$BIN" bench dwt --size 64 --levels 5
expect_failure demo-size-abc 2 - - "" "$BIN" demo --size abc --out demo-bad
expect_failure demo-size-small 2 - - "" "$BIN" demo --size 4 --out demo-bad
expect_failure info-extra-argument 2 - - "" "$BIN" info extra
[ -e "$WORK/demo-bad" ] && echo "FAIL demo-bad-size: created demo-bad" && fail=$((fail + 1))

# ---------------------------------------------------------------- runtime errors (exit 1)
expect_failure dwt-missing-input 1 - out.pfm "" "$BIN" dwt missing.pfm out.pfm
expect_failure dwt-input-is-directory 1 - out.pfm "" "$BIN" dwt png out.pfm
expect_failure compress-missing-input 1 - out.png "" "$BIN" compress missing.png out.png --keep 0.1
if [ -f "$WORK/trunc.png" ]; then
    expect_failure dwt-truncated-png 1 trunc.png out.pfm "^wavetex: dwt: cannot read 'trunc.png': .+" \
        "$BIN" dwt trunc.png out.pfm
    expect_failure compress-truncated-png 1 trunc.png out.png "^wavetex: compress: cannot read 'trunc.png': .+" \
        "$BIN" compress trunc.png out.png --keep 0.5
else
    skip truncated-png "the demo wrote no PNG"
fi
expect_failure dwt-nan-pixel 1 nan.pfm out.pfm "" "$BIN" dwt nan.pfm out.pfm
expect_failure dwt-inf-pixel 1 inf.pfm out.pfm "" "$BIN" dwt inf.pfm out.pfm
expect_failure dwt-inverse-nan-pixel 1 nan.pfm out.pfm "" "$BIN" dwt --inverse nan.pfm out.pfm
expect_failure compress-nan-pixel 1 nan.pfm out.png "" "$BIN" compress nan.pfm out.png --keep 0.5
if [ -f "$WORK/five.exr" ]; then
    expect_failure dwt-five-channels 1 five.exr out.exr "" "$BIN" dwt five.exr out.exr
    expect_failure compress-five-channels 1 five.exr out.exr "" "$BIN" compress five.exr out.exr --keep 1
else
    skip five-channels "no oiiotool to make a 5-channel image"
fi
expect_failure dwt-output-dir-missing 1 gray.pfm no/such/dir/out.exr "" "$BIN" dwt gray.pfm no/such/dir/out.exr --backend cpu
expect_failure compress-output-dir-missing 1 image.png no/such/dir/out.png "" "$BIN" compress image.png no/such/dir/out.png --keep 0.1 --backend cpu
mkdir -p "$WORK/adir.exr"
expect_failure dwt-output-is-directory 1 gray.pfm - "" "$BIN" dwt gray.pfm adir.exr --backend cpu
expect_failure demo-out-is-file 1 - - "" "$BIN" demo --size 16 --out image.png/sub --backend cpu

# ---------------------------------------------------------------- dwt success
# round_trip NAME IN MID TOL ARGS...: dwt IN MID ARGS, dwt --inverse MID back.pfm ARGS,
# then max |IN - back| < TOL, IN unchanged.
round_trip() {
    _name=$1 _in=$2 _mid=$3 _tol=$4
    shift 4
    _insum=$(sum_of "$_in")
    rm -f "$WORK/$_mid" "$WORK/back.pfm"
    expect_ok "$_name" "$BIN" dwt "$_in" "$_mid" --backend cpu "$@"
    golden "$_name"
    if [ "$RC" = 0 ]; then
        run "$_name.inverse" "$BIN" dwt --inverse "$_mid" back.pfm --backend cpu "$@"
        if [ "$RC" != 0 ]; then
            t_why "inverse: exit $RC: $(head -n 1 "$RES/$_name.inverse.err")"
        else
            _d=$(pfm_max_diff "$_in" back.pfm)
            if [ "$_d" = shape ] || ! lt "$_d" "$_tol"; then
                t_why "round trip differs: max |diff| = $_d (tolerance $_tol)"
            fi
        fi
    fi
    [ "$(sum_of "$_in")" = "$_insum" ] || t_why "IN was changed"
    no_temp_files
    t_end
}

# Values are in [0, 1): float32 rounding over the levels stays near 1e-6.
round_trip dwt-roundtrip-gray-pfm gray.pfm coef.pfm 1e-5
round_trip dwt-roundtrip-rgb-exr rgb.pfm coef.exr 1e-5
round_trip dwt-roundtrip-rgb-tif rgb.pfm coef.tif 1e-5 --levels 2
round_trip dwt-roundtrip-double gray.pfm coef.tiff 1e-6 --precision double
round_trip dwt-roundtrip-zero-levels odd.pfm coef.pfm 1e-30
round_trip dwt-roundtrip-one-level rgb.pfm coef.pfm 1e-5 --levels 1

# PFM is read in C (cli/image_io.c): a short or malformed file is an error
# naming the problem, and a big-endian file (positive scale) reads the same
# as a little-endian one.
printf 'PF\n4 4\n-1.0\n0123456789' >"$WORK/trunc.pfm"
expect_failure warp-truncated-pfm 1 trunc.pfm out.pfm \
    "^wavetex: warp: cannot read 'trunc.pfm': truncated PFM data \([0-9]+ x [0-9]+ x [13] floats need [0-9]+ bytes, the file holds [0-9]+ after its header\)$" \
    "$BIN" warp trunc.pfm out.pfm --homography 1,0,0,0,1,0,0,0,1
printf 'Pf\n4 x\n-1.0\n' >"$WORK/badhdr.pfm"
expect_failure warp-bad-pfm-header 1 badhdr.pfm out.pfm \
    "^wavetex: warp: cannot read 'badhdr.pfm': PFM height 'x' is not a positive integer$" \
    "$BIN" warp badhdr.pfm out.pfm --homography 1,0,0,0,1,0,0,0,1
printf 'Pf\n1 1\n1.0\n\077\000\000\000' >"$WORK/big.pfm"      # 0.5, big-endian
printf 'Pf\n1 1\n-1.0\n\000\000\000\077' >"$WORK/little.pfm"  # 0.5, little-endian
expect_ok warp-big-endian-pfm "$BIN" warp big.pfm big-out.pfm --homography 1,0,0,0,1,0,0,0,1 \
    --method direct --backend cpu
t_end
expect_ok warp-little-endian-pfm "$BIN" warp little.pfm little-out.pfm \
    --homography 1,0,0,0,1,0,0,0,1 --method direct --backend cpu
[ "$(pfm_max_diff big-out.pfm little-out.pfm)" = 0 ] || t_why "big- and little-endian PFM differ"
t_end

# On success a pre-existing OUT is replaced.
printf 'old\n' >"$WORK/replace.pfm"
expect_ok dwt-replaces-existing-out "$BIN" dwt gray.pfm replace.pfm --backend cpu
[ "$(head -c 2 "$WORK/replace.pfm")" = Pf ] || t_why "OUT was not replaced"
t_end

# ---------------------------------------------------------------- compress success
expect_ok compress-keep-all "$BIN" compress image.png recon.exr --keep 1 --backend cpu
psnr=$(sed -n 's/^PSNR: \([^ ]*\) dB$/\1/p' "$RES/compress-keep-all.out")
case $psnr in
inf) ;;
'') t_why "no PSNR line" ;;
*) lt 100 "$psnr" || t_why "PSNR $psnr dB, expected > 100" ;;
esac
grep -q '^kept: 1024 of 1024 positions (100.0000%)$' "$RES/compress-keep-all.out" || t_why "kept line wrong"
grep -q '^  level          s          h          v          d$' "$RES/compress-keep-all.out" || t_why "no per-band table"
[ -f "$WORK/recon.exr" ] || t_why "OUT not written"
t_end

expect_ok compress-keep-png "$BIN" compress image.png recon.png --keep 0.05 --backend cpu
grep -q '^kept: 51 of 1024 positions' "$RES/compress-keep-png.out" || t_why "expected round(0.05 * 1024) = 51 kept"
[ -f "$WORK/recon.png" ] || t_why "OUT not written"
t_end

expect_ok compress-threshold-mirror "$BIN" compress image.png recon-m.png --threshold 0.01 --wrap mirror --levels 2 --backend cpu
grep -q '^levels: 2; wrap: mirror; period: 64x64$' "$RES/compress-threshold-mirror.out" || t_why "levels/wrap line wrong"
[ -f "$WORK/recon-m.png" ] || t_why "OUT not written"
t_end

# ---------------------------------------------------------------- warp
# Scenes: ID is the identity; HORIZON (a 32x32 texture onto a 16x16 output)
# is a ground plane receding to a horizon at y = 4, the sky above it: texture
# (0,0) -> (0,16), (32,0) -> (16,16), (32,24) -> (12,10), (0,24) -> (4,10),
# i.e. H = [1/2 1/3 0; 0 1/6 16; 0 1/24 1] up to scale.
ID=1,0,0,0,1,0,0,0,1
HORIZON='0,0 0,16  32,0 16,16  32,24 12,10  0,24 4,10'
expect_failure warp-no-mapping 2 image.png out.png "" "$BIN" warp image.png out.png
expect_failure warp-both-mappings 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --perspective "$HORIZON"
expect_failure warp-missing-out 2 image.png - "" "$BIN" warp image.png --homography $ID
expect_failure warp-extra-argument 2 image.png out.png "" "$BIN" warp image.png out.png extra --homography $ID
expect_failure warp-out-is-in 2 image.png - "" "$BIN" warp image.png ./image.png --homography $ID
expect_failure warp-unknown-format 2 image.png out.xyz "" "$BIN" warp image.png out.xyz --homography $ID

# Finite values near FLT_MAX (docs/reliability.md): the decomposition is
# computed in double and stored in float, and coarse coefficients grow by 2
# per level, so a constant 5e37 (8e38 at level 4) is refused by name where
# it is needed (compress, the wavelet method), not stored as infinities that
# became NaN; interp and direct take it. dwt refuses what float32 cannot
# hold, in either precision. A warp's value beyond float's range (lanczos3's
# negative lobe between a 3e38 border and texels near 1) saturates to
# FLT_MAX: finite input, finite output.
"$PY" - "$WORK" <<'PYEOF'
import struct, sys
def write(name, w, h, vals):
    open(sys.argv[1] + "/" + name, "wb").write(b"Pf\n%d %d\n-1.0\n" % (w, h) + struct.pack("<%df" % len(vals), *vals))
write("huge.pfm", 64, 64, [5e37] * 4096)
write("huge-ramp.pfm", 64, 64, [2.7e38 * ((x * 7 + y * 3) % 11) / 10 for y in range(64) for x in range(64)])
PYEOF
expect_failure compress-beyond-float 1 huge.pfm out.pfm \
    "^wavetex: compress: decomposing 'huge\.pfm': values beyond the range the computation can store \(ERR_RANGE\): texture: its 4-level decomposition reaches 8e\+38, beyond the 3\.4e\+38 float holds \(texel values up to 5e\+37 given\)" \
    "$BIN" compress huge.pfm out.pfm --keep 0.5
expect_failure warp-wavelet-beyond-float 1 huge.pfm out.pfm "^wavetex: warp: warping \(wavelet method\): values beyond the range .* \(ERR_RANGE\)" \
    "$BIN" warp huge.pfm out.pfm --homography 0.5,0,0,0,0.5,0,0,0,1 --method wavelet --backend cpu
expect_failure dwt-beyond-float 1 huge-ramp.pfm out.pfm \
    "^wavetex: dwt: the forward transform of 'huge-ramp\.pfm' reaches beyond 3\.4e\+38 \(input values up to 2\.7e\+38\): OUT stores float32 and cannot hold it" \
    "$BIN" dwt huge-ramp.pfm out.pfm --backend cpu
expect_failure dwt-beyond-float-double 1 huge-ramp.pfm out.pfm "^wavetex: dwt: the forward transform of 'huge-ramp\.pfm' reaches beyond" \
    "$BIN" dwt huge-ramp.pfm out.pfm --backend cpu --precision double
for m in interp direct; do
    t_begin "warp-$m-near-float-max"
    run "warp-$m-near-float-max" "$BIN" warp huge.pfm "huge-$m.pfm" --homography 0.5,0,0,0,0.5,0,0,0,1 \
        --method $m --backend cpu --size 16x16
    [ "$RC" = 0 ] || t_why "exit $RC: $(head -n 1 "$RES/warp-$m-near-float-max.err")"
    d=$(pfm_max_diff huge.pfm "huge-$m.pfm" 2>/dev/null)
    [ "$d" = shape ] || t_why "expected a 16x16 output"
    "$PY" -c "
import struct, sys
data = open(sys.argv[1], 'rb').read().split(b'\n', 3)[3]
v = struct.unpack('<%df' % (len(data) // 4), data)
sys.exit(0 if all(abs(x - 5e37) <= 5e37 * 1e-6 for x in v) else 1)" "$WORK/huge-$m.pfm" ||
        t_why "the constant 5e37 did not come back within 1e-6 relative"
    rm -f "$WORK/huge-$m.pfm"
    t_end
done
t_begin warp-border-saturates
run warp-border-saturates "$BIN" warp checker.pfm sat.pfm --homography 0.5,0.1,0,0,0.5,0,0,0,1 --wrap border \
    --border 3e38 --filter lanczos3 --size 64x64 --method direct --backend cpu
[ "$RC" = 0 ] || t_why "exit $RC: $(head -n 1 "$RES/warp-border-saturates.err")"
"$PY" -c "
import math, struct, sys
data = open(sys.argv[1], 'rb').read().split(b'\n', 3)[3]
v = struct.unpack('<%df' % (len(data) // 4), data)
bad = sum(1 for x in v if not math.isfinite(x))
top = sum(1 for x in v if x == struct.unpack('<f', struct.pack('<I', 0x7f7fffff))[0])
print(bad, top)
sys.exit(0 if bad == 0 and top > 0 else 1)" "$WORK/sat.pfm" >"$RES/sat.txt" ||
    t_why "non-finite, saturated: $(cat "$RES/sat.txt")"
rm -f "$WORK/sat.pfm"
t_end

# OUT and IN as the file system has them, all checked before any work.
# A symbolic link is written through (its target replaced, the link kept),
# as cp and a shell's redirection do; an existing OUT keeps its
# permissions; a read-only one is refused, even for root.
t_begin warp-out-symlink
printf 'old\n' >"$WORK/link-target.pfm"
rm -f "$WORK/link.pfm" && ln -s link-target.pfm "$WORK/link.pfm"
run warp-out-symlink "$BIN" warp gray.pfm link.pfm --homography $ID --backend cpu
[ "$RC" = 0 ] || t_why "exit $RC: $(head -n 1 "$RES/warp-out-symlink.err")"
[ -L "$WORK/link.pfm" ] || t_why "the link was replaced by a file"
[ "$(head -c 2 "$WORK/link-target.pfm")" = Pf ] || t_why "the link's target was not written"
rm -f "$WORK/link.pfm" && ln -s missing-dir/x.pfm "$WORK/link.pfm"
run warp-out-symlink-dangling "$BIN" warp gray.pfm link.pfm --homography $ID --backend cpu
[ "$RC" = 1 ] || t_why "dangling link into a missing directory: exit $RC, expected 1"
grep -q "^wavetex: warp: cannot write 'link.pfm': directory 'missing-dir': " "$RES/warp-out-symlink-dangling.err" ||
    t_why "dangling: $(head -n 1 "$RES/warp-out-symlink-dangling.err")"
rm -f "$WORK/link.pfm" "$WORK/link-target.pfm"
no_temp_files
t_end
t_begin warp-out-keeps-mode
printf 'old\n' >"$WORK/mode.pfm" && chmod 600 "$WORK/mode.pfm"
run warp-out-keeps-mode "$BIN" warp gray.pfm mode.pfm --homography $ID --backend cpu
[ "$RC" = 0 ] || t_why "exit $RC"
[ "$(stat -c %a "$WORK/mode.pfm")" = 600 ] || t_why "mode $(stat -c %a "$WORK/mode.pfm"), expected 600"
[ "$(head -c 2 "$WORK/mode.pfm")" = Pf ] || t_why "not replaced"
rm -f "$WORK/mode.pfm"
t_end
t_begin warp-out-read-only
printf 'keep me\n' >"$WORK/ro.pfm" && chmod 444 "$WORK/ro.pfm"
run warp-out-read-only "$BIN" warp gray.pfm ro.pfm --homography $ID --backend cpu
[ "$RC" = 1 ] || t_why "exit $RC, expected 1"
grep -q "^wavetex: warp: cannot write 'ro.pfm': the file is read-only (mode 0444); make it writable or remove it first$" \
    "$RES/warp-out-read-only.err" || t_why "$(head -n 1 "$RES/warp-out-read-only.err")"
[ "$(cat "$WORK/ro.pfm")" = "keep me" ] || t_why "the read-only OUT was changed"
chmod 644 "$WORK/ro.pfm" && rm -f "$WORK/ro.pfm"
t_end
# The longest legal name (255 bytes) is written: the temporary name beside
# it is short; one byte more is refused naming the limit, before any work.
NAME255=$(printf '%0251d' 0).pfm
t_begin warp-out-name-255
run warp-out-name-255 "$BIN" warp gray.pfm "$NAME255" --homography $ID --backend cpu
[ "$RC" = 0 ] || t_why "exit $RC: $(head -c 300 "$RES/warp-out-name-255.err")"
[ -f "$WORK/$NAME255" ] || t_why "not written"
rm -f "$WORK/$NAME255"
no_temp_files
t_end
expect_failure warp-out-name-256 1 gray.pfm "0$NAME255" \
    "^wavetex: warp: cannot write '0+\[\.\.\. [0-9]+ bytes \.\.\.\]0+\.pfm': the file name has 256 bytes; this file system allows 255$" \
    "$BIN" warp gray.pfm "0$NAME255" --homography $ID
# OUT is checked before IN is read: a missing directory is named although
# IN does not exist either.
expect_failure warp-out-dir-first 1 - nodir/out.pfm \
    "^wavetex: warp: cannot write 'nodir/out\.pfm': directory 'nodir': No such file or directory$" \
    "$BIN" warp missing.pfm nodir/out.pfm --homography $ID
# IN that is a FIFO would block: refused at once.
rm -f "$WORK/fifo.pfm" && mkfifo "$WORK/fifo.pfm"
expect_failure warp-in-fifo 1 - out.pfm "^wavetex: warp: cannot read 'fifo\.pfm': is a FIFO; give an image file$" \
    "$BIN" warp fifo.pfm out.pfm --homography $ID
rm -f "$WORK/fifo.pfm"
# Options: a prefix of several long options is ambiguous, and says which;
# a unique prefix is the option (GNU getopt_long); a 100 KB value is named
# by its ends, not echoed.
expect_failure warp-option-ambiguous 2 gray.pfm out.pfm \
    "^wavetex: warp: option '--s' is ambiguous; it could be --size, --sigma, --stats, --shear, --scale$" \
    "$BIN" warp gray.pfm out.pfm --s 8x8 --homography $ID
t_begin warp-option-prefix
run warp-option-prefix "$BIN" warp gray.pfm prefix.pfm --homography $ID --siz 8x4 --backend cpu
[ "$RC" = 0 ] || t_why "exit $RC"
grep -q '^output: 8x4,' "$RES/warp-option-prefix.out" || t_why "$(grep '^output' "$RES/warp-option-prefix.out")"
rm -f "$WORK/prefix.pfm"
t_end
LONGARG=$(head -c 100000 /dev/zero | tr '\0' 7)
expect_failure warp-option-100k 2 gray.pfm out.pfm \
    "^wavetex: warp: --size: expected WIDTHxHEIGHT, e.g. 256x128, got '7{119}\[\.\.\. 99842 bytes \.\.\.\]7{39}'$" \
    "$BIN" warp gray.pfm out.pfm --homography $ID --size "$LONGARG"
t_begin warp-option-100k-short
[ "$(wc -c <"$RES/warp-option-100k.err")" -lt 400 ] || t_why "$(wc -c <"$RES/warp-option-100k.err") bytes on stderr"
t_end
expect_failure warp-unknown-option 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --frobnicate
expect_failure warp-homography-8-values 2 image.png out.png "" "$BIN" warp image.png out.png --homography 1,0,0,0,1,0,0,0
expect_failure warp-shear-out-of-range 2 image.png out.png "^wavetex: warp: --shear: 17 is out of range \(0 to 16\)$" "$BIN" warp image.png out.png --homography $ID --shear 17
expect_failure warp-homography-10-values 2 image.png out.png "" "$BIN" warp image.png out.png --homography 1,0,0,0,1,0,0,0,1,0
expect_failure warp-homography-nan 2 image.png out.png "" "$BIN" warp image.png out.png --homography 1,0,0,0,nan,0,0,0,1
expect_failure warp-homography-abc 2 image.png out.png "" "$BIN" warp image.png out.png --homography 1,0,0,0,1,0,0,0,abc
expect_failure warp-homography-empty-value 2 image.png out.png "" "$BIN" warp image.png out.png --homography 1,0,0,,1,0,0,0,1
expect_failure warp-homography-1e999 2 image.png out.png "" "$BIN" warp image.png out.png --homography 1e999,0,0,0,1,0,0,0,1
# The library's message follows the status; only the CLI's part is fixed.
expect_failure warp-homography-singular 2 image.png out.png \
    "^wavetex: warp: --homography: invalid argument \(ERR_INVALID_ARGUMENT\)" \
    "$BIN" warp image.png out.png --homography 1,2,3,2,4,6,0,0,1
expect_failure warp-homography-zero 2 image.png out.png \
    "^wavetex: warp: --homography: invalid argument \(ERR_INVALID_ARGUMENT\)" \
    "$BIN" warp image.png out.png --homography 0,0,0,0,0,0,0,0,0
expect_failure warp-perspective-3-pairs 2 image.png out.png "" "$BIN" warp image.png out.png --perspective '0,0 0,32  32,0 32,32  32,24 24,20'
expect_failure warp-perspective-5-pairs 2 image.png out.png "" "$BIN" warp image.png out.png --perspective "$HORIZON  1,1 2,2"
expect_failure warp-perspective-odd-points 2 image.png out.png "" "$BIN" warp image.png out.png --perspective "$HORIZON 1,1"
expect_failure warp-perspective-bad-number 2 image.png out.png "" "$BIN" warp image.png out.png --perspective '0,0 0,32  32,0 32,32  32,24 24,20  0,24 8,x'
expect_failure warp-perspective-three-numbers 2 image.png out.png "" "$BIN" warp image.png out.png --perspective '0,0 0,32  32,0,1 32,32  32,24 24,20  0,24 8,20'
expect_failure warp-perspective-one-number 2 image.png out.png "" "$BIN" warp image.png out.png --perspective '0,0 0,32  32 32,32  32,24 24,20  0,24 8,20'
expect_failure warp-perspective-inf 2 image.png out.png "" "$BIN" warp image.png out.png --perspective '0,0 0,32  32,0 32,32  32,24 24,20  0,24 inf,20'
expect_failure warp-perspective-empty 2 image.png out.png "" "$BIN" warp image.png out.png --perspective ''
expect_failure warp-perspective-collinear 2 image.png out.png \
    "^wavetex: warp: --perspective: invalid argument \(ERR_INVALID_ARGUMENT\)" \
    "$BIN" warp image.png out.png --perspective '0,0 0,0  1,1 1,1  2,2 2,2  3,3 3,3'
expect_failure warp-size-zero 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --size 0x16
expect_failure warp-size-zero-height 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --size 16x0
expect_failure warp-size-abc 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --size abc
expect_failure warp-size-no-height 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --size 16x
expect_failure warp-size-negative 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --size -4x4
expect_failure warp-size-side-too-large 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --size 2000000x1
expect_failure warp-size-too-many-pixels 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --size 1000000x1000000
expect_failure warp-unknown-filter 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --filter bicubic
expect_failure warp-sigma-zero 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --sigma 0
expect_failure warp-sigma-negative 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --sigma -0.5
expect_failure warp-sigma-nan 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --sigma nan
expect_failure warp-sigma-not-gaussian 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --filter box --sigma 0.5
expect_failure warp-sigma-before-filter 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --sigma 0.5 --filter tent
expect_failure warp-radius-zero 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --radius 0
expect_failure warp-radius-abc 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --radius abc
expect_failure warp-tol-zero 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --tol 0
expect_failure warp-tol-one 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --tol 1
expect_failure warp-tol-negative 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --tol -1e-3
expect_failure warp-tol-abc 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --tol abc
expect_failure warp-bad-method 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --method exact
expect_failure warp-bad-compare 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --compare wavelet
expect_failure warp-bad-wrap 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --wrap repeat
expect_failure warp-max-depth-17 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --max-depth 17
expect_failure warp-patch-levels-0 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --patch-levels 0
expect_failure warp-refine-tol-zero 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --refine-tol 0
expect_failure warp-filter-threshold-2 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --filter-threshold 2
expect_failure warp-keep-above-1 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --keep 1.5
expect_failure warp-too-many-levels 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --levels 4
expect_failure warp-horizon-periods-zero 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --horizon-periods 0
expect_failure warp-background-count 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --background 0.1,0.2
expect_failure warp-background-five 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --background 1,2,3,4,5
expect_failure warp-background-abc 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --background 0.1,abc,0.3
expect_failure warp-border-count 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --wrap border --border 1,1
expect_failure warp-border-without-wrap 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --border 1
if [ -f "$WORK/rgba.exr" ]; then
    expect_failure warp-pfm-four-channels 2 rgba.exr out.pfm "" "$BIN" warp rgba.exr out.pfm --homography $ID
else
    skip warp-pfm-four-channels "no oiiotool to make a 4-channel image"
fi
expect_failure warp-missing-input 1 - out.png "" "$BIN" warp missing.png out.png --homography $ID
# Without its OpenImageIO module (a copy of the binary and its library
# alone): other formats fail with a message naming the module, exit 1, and
# PFM still works.
mkdir -p "$TMP/nomod"
cp "$BIN" "$TMP/nomod/wavetex"
cp "$(dirname "$BIN")"/libwavetex.so.[0-9]* "$TMP/nomod/"   # the soname's file
if [ -f "$WORK/image.png" ]; then
    expect_failure warp-no-oiio-module 1 image.png out.pfm \
        "^wavetex: warp: cannot read 'image.png': OpenImageIO could not be loaded: wavetex-oiio.so was not found" \
        "$TMP/nomod/wavetex" warp image.png out.pfm --homography $ID --backend cpu
fi
expect_ok warp-no-oiio-module-pfm "$TMP/nomod/wavetex" warp gray.pfm nomod.pfm --homography $ID \
    --backend cpu
t_end
# A GIF keeps no alpha (OpenImageIO writes it opaque, its colours a palette):
# a 4-channel OUT .gif is written with a note; 3 channels without one.
if [ -f "$WORK/rgba.exr" ]; then
    t_begin warp-gif-alpha-note
    run warp-gif-alpha-note "$BIN" warp rgba.exr rgba.gif --homography $ID --backend cpu
    [ "$RC" = 0 ] || t_why "exit $RC, expected 0"
    [ -s "$WORK/rgba.gif" ] || t_why "OUT was not written"
    golden_stream warp-gif-alpha-note warp-gif-alpha-note err
    t_end
fi
if [ -f "$WORK/image.png" ]; then
    expect_ok warp-gif-rgb-no-note "$BIN" warp image.png image.gif --homography $ID --backend cpu
    t_end
fi
# Every command that needs a format beyond PFM says the module is missing
# (exit 1), before any work: dwt's OUT (it said ".exr cannot hold float32;
# use .exr", exit 2), and the demo's PNGs (no directory is made).
expect_failure dwt-no-oiio-module 1 gray.pfm out.exr "" "$TMP/nomod/wavetex" dwt gray.pfm out.exr
expect_failure demo-no-oiio-module 1 - nomod-demo/original.png \
    "^wavetex: demo: OUT '.*nomod-demo/original.png': '.png' files need OpenImageIO, which could not be loaded: wavetex-oiio.so was not found" \
    "$TMP/nomod/wavetex" demo --out "$WORK/nomod-demo" --size 16 --warp-size 0 --backend cpu
t_begin demo-no-oiio-module-no-directory
[ -e "$WORK/nomod-demo" ] && t_why "the demo made its directory"
t_end
expect_failure warp-nan-pixel 1 nan.pfm out.pfm "" "$BIN" warp nan.pfm out.pfm --homography $ID --method direct
expect_failure warp-output-dir-missing 1 image.png no/such/dir/out.png "" \
    "$BIN" warp image.png no/such/dir/out.png --homography $ID --method direct --backend cpu
# A failure of the resampler itself: exit 1 with the library's message. The
# direct method refuses a footprint of 10^11 texels (minify by 10^5, the
# horizon rule pushed out of the way) rather than run for hours.
expect_failure warp-library-refuses 1 checker.pfm out.pfm "^wavetex: warp: warping \(direct method\): [a-z]" \
    "$BIN" warp checker.pfm out.pfm --homography 1e-5,0,0,0,1e-5,0,0,0,1 --size 1x1 \
    --method direct --horizon-periods 1e12 --backend cpu
if [ -f "$WORK/five.exr" ]; then
    expect_failure warp-five-channels 1 five.exr out.exr "" "$BIN" warp five.exr out.exr --homography $ID
else
    skip warp-five-channels "no oiiotool to make a 5-channel image"
fi
expect_failure bench-warp-bad-scene 2 - - "" "$BIN" bench warp --scene sky
expect_failure bench-warp-bad-method 2 - - "" "$BIN" bench warp --method fast
expect_failure bench-warp-scale-zero 2 - - "" "$BIN" bench warp --scale 0
expect_failure bench-warp-size-zero 2 - - "" "$BIN" bench warp --size 0
expect_failure bench-warp-texture-small 2 - - "" "$BIN" bench warp --texture 4
expect_failure bench-warp-tol-zero 2 - - "" "$BIN" bench warp --tol 0
expect_failure bench-warp-extra-argument 2 - - "" "$BIN" bench warp extra
expect_failure bench-warp-aniso-horizon 2 - - "" "$BIN" bench warp --scene horizon --aniso 4
expect_failure bench-warp-angle-horizon 2 - - "" "$BIN" bench warp --scene horizon --angle 30
expect_failure bench-warp-aniso-below-one 2 - - "" "$BIN" bench warp --aniso 0.5
expect_failure bench-warp-angle-range 2 - - "" "$BIN" bench warp --angle 400
expect_failure bench-trade-size-small 2 - - "^wavetex: bench: --size: 4 is out of range \(8 to 2048\)$" "$BIN" bench trade --size 4
expect_failure bench-trade-bad-scene 2 - - "^wavetex: bench: --scene: invalid value 'sky'" "$BIN" bench trade --scene sky
expect_failure bench-trade-two-mappings 2 - - "^wavetex: bench: --scene, --perspective and --homography are exclusive$" \
    "$BIN" bench trade --scene steep --homography $ID
expect_failure bench-trade-cache-twice 2 - - "^wavetex: bench: --cache and --no-cache are exclusive$" \
    "$BIN" bench trade --cache "$WORK/cache" --no-cache
expect_failure bench-trade-missing-texture 1 - - "^wavetex: bench: .*nothere\.pfm" "$BIN" bench trade --texture nothere.pfm --quick
# A short run on a small image: the table (every method, the front marked),
# the CSV (a header and a row per point), the ground truth cached and then
# read back; a CSV path in a missing directory fails and leaves nothing.
rm -rf "$WORK/trade-cache"
# (the peer and the plot where scripts/setup.sh installed ImageMagick and gnuplot)
rm -f "$WORK/trade.svg" "$WORK/crops.svg"
# (OpenImageIO's warp runs through the module that make builds beside the tool)
trade_peer="imagemagick openimageio" trade_rows=11 trade_plot="--plot trade.svg --crops crops.svg"
convert -version 2>/dev/null | grep -q ImageMagick || { trade_peer=openimageio trade_rows=10; }
command -v gnuplot >/dev/null 2>&1 || trade_plot=
# shellcheck disable=SC2086
expect_ok bench-trade-quick "$BIN" bench trade --texture gray.pfm --scene rotation --size 16 --quick \
    --cache trade-cache --csv trade.csv $trade_plot
for m in interp wavelet ewa trilinear bilinear $trade_peer; do
    grep -Eq "^$m +" "$RES/bench-trade-quick.out" || t_why "no $m row in the table"
done
grep -q '^ground truth: direct, [0-9.]* ms, cached as trade-cache/trade-[0-9a-f]*\.pfm$' \
    "$RES/bench-trade-quick.out" || t_why "the ground truth was not cached"
grep -q ' \*$' "$RES/bench-trade-quick.out" || t_why "no point marked on the front"
[ "$(wc -l <"$WORK/trade.csv")" = "$trade_rows" ] || t_why "trade.csv has $(wc -l <"$WORK/trade.csv") lines, expected $trade_rows"
if [ -n "$trade_plot" ]; then
    head -c 5 "$WORK/trade.svg" 2>/dev/null | grep -q '^<?xml' || t_why "trade.svg is not an SVG file"
    head -c 5 "$WORK/crops.svg" 2>/dev/null | grep -q '^<?xml' || t_why "crops.svg is not an SVG file"
fi
ls "$WORK" | grep -q '\.tmp-' && t_why "a temporary file was left"
head -n 1 "$WORK/trade.csv" | grep -q '^scene,texture,size,method,knob,value,ms_median,psnr_db,max_abs,per_pixel,per_pixel_what,pareto$' ||
    t_why "unexpected CSV header"
t_end
expect_ok bench-trade-cached "$BIN" bench trade --texture gray.pfm --scene rotation --size 16 --quick \
    --cache trade-cache --no-peers
grep -q '^ground truth: direct, from the cache' "$RES/bench-trade-cached.out" || t_why "the cached ground truth was not used"
grep -Eq '^(imagemagick|openimageio)' "$RES/bench-trade-cached.out" && t_why "--no-peers ran a peer"
t_end
# --methods and --tols: only the rows asked for, interp at the tolerances given.
expect_ok bench-trade-methods "$BIN" bench trade --texture gray.pfm --scene rotation --size 16 --quick \
    --cache trade-cache --methods interp,openimageio --tols 0.02,0.002
[ "$(grep -Ec '^interp +tol +0\.0(2|02) ' "$RES/bench-trade-methods.out")" = 2 ] ||
    t_why "not the two interp rows at tol 0.02 and 0.002"
grep -Eq '^(wavelet|ewa|trilinear|bilinear|imagemagick) ' "$RES/bench-trade-methods.out" &&
    t_why "a method left out of --methods ran"
grep -q '^openimageio ' "$RES/bench-trade-methods.out" || t_why "no openimageio row"
t_end
expect_failure bench-trade-methods-bad 2 - - "^wavetex: bench: --methods: unknown method 'cubic' " \
    "$BIN" bench trade --methods interp,cubic
expect_failure bench-trade-tols-bad 2 - - "^wavetex: bench: --tols \(value 2\): 2 is out of range" "$BIN" bench trade --tols 0.01,2
expect_failure bench-trade-csv-no-dir 1 - nodir/trade.csv "^wavetex: bench: cannot write 'nodir/trade\.csv': directory 'nodir': No such file or directory" \
    "$BIN" bench trade --texture gray.pfm --scene rotation --size 16 --quick --no-cache --csv nodir/trade.csv

# warp_identity NAME IN TOL ARGS...: identity homography into id.pfm; max |IN - OUT| < TOL.
warp_identity() {
    _name=$1 _in=$2 _tol=$3
    shift 3
    _insum=$(sum_of "$_in")
    rm -f "$WORK/id.pfm"
    expect_ok "$_name" "$BIN" warp "$_in" id.pfm --homography $ID --backend cpu "$@"
    if [ "$RC" = 0 ]; then
        _d=$(pfm_max_diff "$_in" id.pfm)
        if [ "$_d" = shape ] || ! lt "$_d" "$_tol"; then
            t_why "identity warp differs from IN: max |diff| = $_d (tolerance $_tol)"
        fi
        grep -q '^wrote: id.pfm$' "$RES/$_name.out" || t_why "no 'wrote:' line"
    fi
    [ "$(sum_of "$_in")" = "$_insum" ] || t_why "IN was changed"
    no_temp_files
    t_end
}
# The box filter of radius 1/2 around a pixel centre holds exactly its own
# texel centre (the neighbours sit at distance 1): the direct sum returns IN up
# to float rounding. A gaussian of sigma 0.15 gives the neighbours a relative
# weight exp(-1/(2 * 0.15^2)) = 2e-10.
warp_identity warp-identity-box-direct gray.pfm 1e-6 --method direct --filter box
warp_identity warp-identity-gaussian-direct rgb.pfm 1e-6 --method direct --sigma 0.15
warp_identity warp-identity-mirror-direct rgb.pfm 1e-6 --method direct --filter box --wrap mirror
warp_identity warp-identity-clamp-direct gray.pfm 1e-6 --method direct --filter box --wrap clamp

expect_ok warp-size "$BIN" warp gray.pfm small.pfm --homography 0.5,0,0,0,0.5,0,0,0,1 --size 32x24 --method direct --backend cpu
[ "$(pfm_info small.pfm)" = 32x24x1 ] || t_why "OUT is $(pfm_info small.pfm), expected 32x24x1"
grep -q '^output: 32x24, method direct, ' "$RES/warp-size.out" || t_why "no output line"
t_end

# The detailed settings override --tol: a shallower quadtree changes the
# wavelet result (a coarser approximation of the warped filter).
expect_ok warp-depth-default "$BIN" warp gray.pfm depth8.pfm --homography 0.5,0.1,0,-0.1,0.5,0,0,0,1 --size 8x8 --backend cpu \
    --method wavelet
t_end
expect_ok warp-depth-override "$BIN" warp gray.pfm depth2.pfm --homography 0.5,0.1,0,-0.1,0.5,0,0,0,1 --size 8x8 --backend cpu \
    --method wavelet --tol 1e-3 --max-depth 2 --patch-levels 2 --refine-tol 1e-3 --filter-threshold 0
d=$(pfm_max_diff depth8.pfm depth2.pfm)
lt 1e-6 "$d" || t_why "--max-depth 2 gave the same image as the default (max diff $d)"
t_end

# The baselines: at the identity bilinear (and trilinear, at level 0) sit
# on the texel centres, so they give IN back to float rounding.
warp_identity warp-identity-bilinear rgb.pfm 1e-6 --method bilinear
warp_identity warp-identity-trilinear gray.pfm 1e-6 --method trilinear --wrap mirror
expect_failure warp-max-aniso-range 2 image.png out.png "^wavetex: warp: --max-aniso: 0.5 is out of range \(1 to 1024\)$" \
    "$BIN" warp image.png out.png --homography $ID --method ewa --max-aniso 0.5
expect_ok warp-ewa-stats "$BIN" warp gray.pfm ewa.pfm --homography 0.25,0.1,0,-0.1,0.25,0,0,0,1 --size 16x16 \
    --method ewa --max-aniso 4 --backend cpu --stats
grep -q '^output: 16x16, method ewa, max aniso 4, ' "$RES/warp-ewa-stats.out" || t_why "no output line naming ewa and its max aniso"
grep -Eq '^  texels per pixel: mean [0-9.]+, max [0-9]+$' "$RES/warp-ewa-stats.out" || t_why "no texels line"
t_end

# A constant texture with the same background, seen to the horizon: the
# constant everywhere (the weights are normalised), relative 1e-6.
for m in direct direct-d6 bilinear trilinear ewa; do
    rm -f "$WORK/const-out.pfm"
    expect_ok "warp-constant-horizon-$m" "$BIN" warp const.pfm const-out.pfm --backend cpu \
        --perspective "$HORIZON" --size 16x16 --background 0.25,0.5,0.75 --method $m
    if [ -f "$WORK/const-out.pfm" ]; then
        d=$(pfm_const_dev const-out.pfm 0.25,0.5,0.75)
        lt "$d" 1e-6 || t_why "relative deviation from the constant $d, expected < 1e-6"
    else
        t_why "OUT not written"
    fi
    t_end
done

# The same constant outside the texture (border colour, clamped edges) under a
# minification that shows the texture 2.7 times over: the constant again.
for t in "border:--wrap border --border 0.25,0.5,0.75" "clamp:--wrap clamp"; do
    rm -f "$WORK/const-out.pfm"
    # shellcheck disable=SC2086
    expect_ok "warp-constant-${t%%:*}" "$BIN" warp const.pfm const-out.pfm --backend cpu \
        --homography 0.375,0,0,0,0.375,0,0,0,1 --size 24x24 --method direct ${t#*:}
    if [ -f "$WORK/const-out.pfm" ]; then
        d=$(pfm_const_dev const-out.pfm 0.25,0.5,0.75)
        lt "$d" 1e-6 || t_why "relative deviation from the constant $d, expected < 1e-6"
    else
        t_why "OUT not written"
    fi
    # levels: clamp decomposes the texture with its 18-texel margin, 44x36
    lv=2; [ "${t%%:*}" = clamp ] && lv=3
    grep -q "^input: const.pfm, 24x16, 3 channels; levels $lv, wrap ${t%%:*}" \
        "$RES/warp-constant-${t%%:*}.out" || t_why "input line: $(head -n 1 "$RES/warp-constant-${t%%:*}.out")"
    if [ "${t%%:*}" = border ]; then
        grep -q ', wrap border, border 0.25,0.5,0.75$' "$RES/warp-constant-border.out" ||
            t_why "no border colour on the input line"
    fi
    t_end
done

# The wavelet method with clamp: the constant again (inside from the
# texture's representation, outside from the clamped edge).
rm -f "$WORK/const-out.pfm"
expect_ok warp-constant-clamp-wavelet "$BIN" warp const.pfm const-out.pfm --backend cpu \
    --homography 0.375,0,0,0,0.375,0,0,0,1 --size 24x24 --method wavelet --wrap clamp
if [ -f "$WORK/const-out.pfm" ]; then
    d=$(pfm_const_dev const-out.pfm 0.25,0.5,0.75)
    lt "$d" 1e-6 || t_why "relative deviation from the constant $d, expected < 1e-6"
else
    t_why "OUT not written"
fi
t_end

# Another border colour: it fills the output beyond the texture (which covers
# [0, 9) x [0, 6) here), the texture keeps its value well inside.
rm -f "$WORK/border-out.pfm"
expect_ok warp-border-colour "$BIN" warp const.pfm border-out.pfm --backend cpu \
    --homography 0.375,0,0,0,0.375,0,0,0,1 --size 24x24 --method direct --wrap border --border 1,0,0.5
if [ -f "$WORK/border-out.pfm" ]; then
    [ "$(pfm_pixel border-out.pfm 20 20)" = 1.000000,0.000000,0.500000 ] ||
        t_why "pixel (20, 20) is $(pfm_pixel border-out.pfm 20 20), expected the border 1,0,0.5"
    [ "$(pfm_pixel border-out.pfm 4 2)" = 0.250000,0.500000,0.750000 ] ||
        t_why "pixel (4, 2) is $(pfm_pixel border-out.pfm 4 2), expected the texture 0.25,0.5,0.75"
else
    t_why "OUT not written"
fi
t_end

# Ground truth against ground truth on a checkerboard plane to the horizon:
# the lines exist (the values vary with the library).
expect_ok warp-compare-stats-direct "$BIN" warp checker.pfm cmp.png --perspective "$HORIZON" --backend cpu \
    --size 16x16 --method direct-d6 --compare direct --stats
o=$RES/warp-compare-stats-direct.out
grep -Eq '^time direct-d6: [0-9]+\.[0-9]+ ms$' "$o" || t_why "no 'time direct-d6:' line"
grep -Eq '^time direct: [0-9]+\.[0-9]+ ms$' "$o" || t_why "no 'time direct:' line"
grep -Eq '^PSNR: ([0-9]+\.[0-9]+|inf) dB \(direct-d6 against direct, peak 1\)$' "$o" || t_why "no PSNR line"
grep -Eq '^max abs error: [0-9.e+-]+$' "$o" || t_why "no max abs error line"
grep -Eq '^stats direct-d6: 256 pixels$' "$o" || t_why "no stats line for direct-d6"
grep -Eq '^stats direct: 256 pixels$' "$o" || t_why "no stats line for direct"
[ "$(grep -Ec '^  texels per pixel: mean [0-9.]+, max [0-9]+$' "$o")" = 2 ] || t_why "expected 2 texels lines"
# The solved homography, up to scale.
sed -n 's/^homography: //p' "$o" | awk -F, '{
    split("0.5 0.333333333 0 0 0.166666667 16 0 0.0416666667 1", want, " ")
    bad = (NF != 9 || $9 == 0)
    for (i = 1; i <= 9 && !bad; i++) {
        d = $i / $9 - want[i]
        if (d < -1e-6 || d > 1e-6) bad = 1
    }
    seen = 1
} END { exit bad || !seen }' || t_why "homography line: $(grep '^homography' "$o")"
[ -f "$WORK/cmp.png" ] || t_why "OUT not written"
t_end

printf 'old\n' >"$WORK/replace.pfm"
expect_ok warp-replaces-existing-out "$BIN" warp gray.pfm replace.pfm --homography $ID --method direct --backend cpu
[ "$(head -c 2 "$WORK/replace.pfm")" = Pf ] || t_why "OUT was not replaced"
t_end

for scene in minify horizon; do
    expect_ok "bench-warp-direct-$scene" "$BIN" bench warp --method direct --scene $scene --scale 3 --size 8 --texture 32 --backend cpu
    o=$RES/bench-warp-direct-$scene.out
    tail -n 1 "$o" | grep -Eq '^us_per_pixel=[0-9]+(\.[0-9]+)?$' || t_why "last line is not us_per_pixel=<number>"
    grep -q '^pixels: 64$' "$o" || t_why "no pixels line"
    grep -Eq '^texels per pixel: mean [0-9.]+, max [0-9]+$' "$o" || t_why "no texels line"
    t_end
done

# ---------------------------------------------------------------- warp transforms
HORIZON_COMMAS=0,0,0,16,32,0,16,16,32,24,12,10,0,24,4,10
# --rotate, --scale, --translate and --affine compose into a homography, about
# the images' centres unless --origin corner. The direct method with the box
# filter of radius 1/2 returns the texel under each pixel centre (see
# warp_identity), so a quarter turn is the texels permuted, exactly.
if "$PY" -c 'import numpy' >/dev/null 2>&1; then
    # pfm_rot90_diff A B K: max |rot90(A, K) - B| by numpy (K = -1: clockwise).
    pfm_rot90_diff() {
        "$PY" - "$WORK/$1" "$WORK/$2" "$3" <<'EOF'
import sys
import numpy as np
def read(path):
    data = open(path, "rb").read()
    head = data.split(maxsplit=4)
    ch = {b"Pf": 1, b"PF": 3}[head[0]]
    w, h, scale = int(head[1]), int(head[2]), float(head[3])
    vals = np.frombuffer(data[len(data) - 4 * w * h * ch:], "<f4" if scale < 0 else ">f4")
    return vals.reshape(h, w, ch)[::-1]  # PFM stores the bottom row first
a, b = read(sys.argv[1]), read(sys.argv[2])
r = np.rot90(a, int(sys.argv[3]))
print("shape" if r.shape != b.shape else "%.9g" % np.abs(r - b).max())
EOF
    }
    # NAME:DEG:K:SIZE (the 33x17 IN turned a quarter is 17x33)
    for t in "90:90:-1:17x33" "minus-90:-90:1:17x33" "180:180:2:33x17" "450:450:-1:17x33"; do
        name=${t%%:*} t=${t#*:}
        deg=${t%%:*} t=${t#*:}
        k=${t%%:*} size=${t#*:}
        rm -f "$WORK/rot.pfm"
        expect_ok "warp-rotate-$name" "$BIN" warp odd.pfm rot.pfm --rotate "$deg" --size "$size" \
            --method direct --filter box --backend cpu
        d=$(pfm_rot90_diff odd.pfm rot.pfm "$k")
        [ "$d" = 0 ] || t_why "differs from numpy's rot90(IN, $k): $d"
        t_end
    done
else
    skip warp-rotate-90 "no numpy for the rotated reference"
fi

# --scale 0.5 on the 64x48 gray.pfm: T(32, 24) S T(-32, -24), bit for bit.
rm -f "$WORK/scale.pfm" "$WORK/scale-h.pfm"
expect_ok warp-scale-is-homography "$BIN" warp gray.pfm scale.pfm --scale 0.5 --backend cpu
run warp-scale-is-homography.h "$BIN" warp gray.pfm scale-h.pfm --homography 0.5,0,16,0,0.5,12,0,0,1 --backend cpu
[ "$RC" = 0 ] || t_why "the --homography run exited $RC"
cmp -s "$WORK/scale.pfm" "$WORK/scale-h.pfm" || t_why "--scale 0.5 differs from its homography"
grep -q '^homography: 0.5,0,16,0,0.5,12,0,0,1$' "$RES/warp-scale-is-homography.out" ||
    t_why "homography line: $(grep '^homography' "$RES/warp-scale-is-homography.out")"
t_end

# SXxSY and --affine, read off the resolved homography of --dry-run
# (NAME:OPTIONS:H; gray.pfm is 64x48, its centre (32, 24)).
for t in "scale-xy:--scale 2x0.5:2,0,-32,0,0.5,12,0,0,1" \
    "affine:--affine 1,0.5,2,0,1,-3:1,0.5,-10,0,1,-3,0,0,1" \
    "affine-corner:--affine 1,0.5,2,0,1,-3 --origin corner:1,0.5,2,0,1,-3,0,0,1" \
    "scale-size:--scale 2 --size 32x32:2,0,-48,0,2,-32,0,0,1"; do
    name=${t%%:*} t=${t#*:}
    # shellcheck disable=SC2086
    expect_ok "warp-transform-$name" "$BIN" warp gray.pfm none.pfm ${t%%:*} --dry-run --backend cpu
    grep -q "^  homography: ${t#*:}\$" "$RES/$T.out" ||
        t_why "homography line: $(grep 'homography' "$RES/$T.out")"
    t_end
done

# The order matters: --rotate 30 --translate 5,0 is T(5,0) R (turn, then move
# along x); --translate 5,0 --rotate 30 is R T(5,0) (move along the texture's
# u, then turn). Each is the image of its explicit homography (to float
# rounding of the matrix), and the two differ.
for order in "rotate-first:--rotate 30 --translate 5,0" "translate-first:--translate 5,0 --rotate 30"; do
    name=${order%%:*}
    hom=$("$PY" - "$name" <<'EOF'
import math, sys
c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
def t(x, y):
    return [[1, 0, x], [0, 1, y], [0, 0, 1]]
r = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
m = mul(t(5, 0), r) if sys.argv[1] == "rotate-first" else mul(r, t(5, 0))
h = mul(t(32, 24), mul(m, t(-32, -24)))
print(",".join("%.17g" % v for row in h for v in row))
EOF
)
    rm -f "$WORK/order-$name.pfm" "$WORK/order-$name-h.pfm"
    # shellcheck disable=SC2086
    expect_ok "warp-compose-$name" "$BIN" warp gray.pfm "order-$name.pfm" ${order#*:} --method direct --backend cpu
    run "warp-compose-$name.h" "$BIN" warp gray.pfm "order-$name-h.pfm" --homography "$hom" --method direct --backend cpu
    [ "$RC" = 0 ] || t_why "the --homography run exited $RC"
    d=$(pfm_max_diff "order-$name.pfm" "order-$name-h.pfm")
    { [ "$d" != shape ] && lt "$d" 1e-5; } || t_why "differs from --homography $hom: $d"
    t_end
done
t_begin warp-compose-order-matters
d=$(pfm_max_diff order-rotate-first.pfm order-translate-first.pfm)
{ [ "$d" != shape ] && lt 0.1 "$d"; } || t_why "the two orders gave images within $d"
t_end

# --origin corner: the matrices as written, H = M.
rm -f "$WORK/corner.pfm" "$WORK/corner-h.pfm"
expect_ok warp-origin-corner "$BIN" warp gray.pfm corner.pfm --origin corner --scale 2 --translate 3,2 --backend cpu
run warp-origin-corner.h "$BIN" warp gray.pfm corner-h.pfm --homography 2,0,3,0,2,2,0,0,1 --backend cpu
[ "$RC" = 0 ] || t_why "the --homography run exited $RC"
cmp -s "$WORK/corner.pfm" "$WORK/corner-h.pfm" || t_why "differs from --homography 2,0,3,0,2,2,0,0,1"
t_end

# ImageMagick's all-comma --perspective is the same mapping as the pairs.
rm -f "$WORK/persp-pairs.pfm" "$WORK/persp-commas.pfm"
expect_ok warp-perspective-commas "$BIN" warp checker.pfm persp-commas.pfm --size 16x16 --backend cpu \
    --perspective "$HORIZON_COMMAS"
run warp-perspective-pairs "$BIN" warp checker.pfm persp-pairs.pfm --size 16x16 --backend cpu --perspective "$HORIZON"
[ "$RC" = 0 ] || t_why "the pairs run exited $RC"
cmp -s "$WORK/persp-pairs.pfm" "$WORK/persp-commas.pfm" || t_why "differs from the pair form"
t_end

# --dry-run: the summary on stdout (its golden without the estimate's line,
# which holds times), exit 0, neither OUT nor the error map written.
ESTIMATE='^  estimate: ([0-9.e+]+ (ms|s)|[0-9]+ min [0-9]+ s) for [0-9]+ pixels? \([0-9.e+-]+ ms per call and [0-9.e+-]+ ms per pixel, from [0-9]+ pilot pixels? in [0-9]+ crops?\)$'
WORKLINE='^  work bound: [0-9.e+]+ (ms|s) for [0-9]+ pixels? on [0-9]+ threads? \([0-9.e+-]+ ms per pixel on one thread, from [0-9]+ pilot pixels at [0-9]+ places?\); the limit without --force is 10 min 00 s$'
rm -f "$WORK/dry.pfm" "$WORK/dry-err.pfm"
expect_ok warp-dry-run "$BIN" warp gray.pfm dry.pfm --rotate 30 --translate 5,0 --error-map dry-err.pfm \
    --dry-run --threads 2 --backend cpu
[ -e "$WORK/dry.pfm" ] && t_why "OUT was written"
[ -e "$WORK/dry-err.pfm" ] && t_why "the error map was written"
grep -Eq "$ESTIMATE" "$RES/warp-dry-run.out" || t_why "estimate line: $(grep estimate "$RES/warp-dry-run.out")"
grep -Eq "$WORKLINE" "$RES/warp-dry-run.out" || t_why "work bound line: $(grep 'work bound' "$RES/warp-dry-run.out")"
grep -v '^  estimate: \|^  work bound: ' "$RES/warp-dry-run.out" >"$RES/warp-dry-run-stable.out"
golden_stream warp-dry-run-stable warp-dry-run out
t_end

# --verbose: the same summary on stderr, and the same image and report as
# without it (but for the time).
rm -f "$WORK/verbose.pfm" "$WORK/quiet.pfm"
t_begin warp-verbose
run warp-verbose-quiet "$BIN" warp checker.pfm quiet.pfm --perspective "$HORIZON" --size 16x16 --threads 2 --backend cpu
[ "$RC" = 0 ] || t_why "without --verbose: exit $RC"
run warp-verbose "$BIN" warp checker.pfm verbose.pfm --perspective "$HORIZON" --size 16x16 --threads 2 --backend cpu --verbose
[ "$RC" = 0 ] || t_why "exit $RC: $(head -n 2 "$RES/warp-verbose.err" | tr '\n' ' ')"
cmp -s "$WORK/quiet.pfm" "$WORK/verbose.pfm" || t_why "--verbose changed the image"
grep -Eq "$ESTIMATE" "$RES/warp-verbose.err" || t_why "estimate line: $(grep estimate "$RES/warp-verbose.err")"
grep -Eq "$WORKLINE" "$RES/warp-verbose.err" || t_why "work bound line: $(grep 'work bound' "$RES/warp-verbose.err")"
grep -v '^  estimate: \|^  work bound: ' "$RES/warp-verbose.err" >"$RES/warp-verbose-stable.err"
golden_stream warp-verbose-stable warp-verbose err
[ "$(grep -v '^time \|^wrote: ' "$RES/warp-verbose.out")" = "$(grep -v '^time \|^wrote: ' "$RES/warp-verbose-quiet.out")" ] ||
    t_why "--verbose changed the report on stdout"
[ -s "$RES/warp-verbose-quiet.err" ] && t_why "stderr without --verbose: $(head -n 1 "$RES/warp-verbose-quiet.err")"
t_end

# The work bound: a warp of hours (--radius 1024 makes each interp pixel
# sample the whole 2048-pixel support: ~0.2 s each, 262144 pixels) is
# refused, exit 2, the estimate named, in about a second (the timeout is
# the check that it was not run); --dry-run prints that estimate instead
# of its longer pilot; WAVETEX_WORK_LIMIT lowers the limit, --force runs
# past it.
expect_failure warp-work-bound 2 checker.pfm out.pfm \
    '^wavetex: warp: this warp would take (about|more than) ([0-9]+ h [0-9]+ min|[0-9]+ min [0-9]+ s|[0-9.]+ days) for 262144 pixels on 2 threads \((at least )?[0-9.e+-]+ ms per pixel on one thread: the pilot stopped past the limit after [0-9.]+ m?s of CPU time, [0-7] of its 8 places timed(, one more running)?\); the limit without --force is 10 min 00 s; give --force to run it anyway' \
    timeout 120 "$BIN" warp checker.pfm out.pfm --scale 2 --size 512x512 --radius 1024 --threads 2 --backend cpu
t_begin warp-work-bound-dry-run
run warp-work-bound-dry-run timeout 120 "$BIN" warp checker.pfm out.pfm --scale 2 --size 512x512 --radius 1024 \
    --threads 2 --backend cpu --dry-run
[ "$RC" = 0 ] || t_why "exit $RC"
grep -Eq '^  estimate: (about|more than) [^;]* for 262144 pixels .*: the warp needs --force$' "$RES/warp-work-bound-dry-run.out" ||
    t_why "estimate line: $(grep estimate "$RES/warp-work-bound-dry-run.out")"
t_end
expect_failure warp-work-limit 2 checker.pfm out.pfm '^wavetex: warp: this warp would take .*; the limit without --force is 0\.001 ms; give --force' \
    env WAVETEX_WORK_LIMIT=1e-6 "$BIN" warp checker.pfm out.pfm --scale 0.5 --size 16x16 --backend cpu
expect_failure warp-work-limit-bad 2 checker.pfm out.pfm '^wavetex: warp: WAVETEX_WORK_LIMIT: -3 is out of range \(must be > 0\)' \
    env WAVETEX_WORK_LIMIT=-3 "$BIN" warp checker.pfm out.pfm --scale 0.5 --size 16x16 --backend cpu
rm -f "$WORK/forced.pfm" "$WORK/unforced.pfm"
t_begin warp-work-force
run warp-work-force env WAVETEX_WORK_LIMIT=1e-6 "$BIN" warp checker.pfm forced.pfm --scale 0.5 --size 16x16 --backend cpu --force
[ "$RC" = 0 ] || t_why "exit $RC: $(head -n 1 "$RES/warp-work-force.err")"
run warp-work-unforced "$BIN" warp checker.pfm unforced.pfm --scale 0.5 --size 16x16 --backend cpu
cmp -s "$WORK/forced.pfm" "$WORK/unforced.pfm" || t_why "--force changed the image"
t_end

# The work bound holds where a pixel alone is costly: a homography whose
# every footprint is 10^6 texels long (one direct-d6 pixel: ~20 s) is
# refused from the pilot's first pixel at its time so far (about 5 s of
# CPU time at the default limit, 1 s at 60 s), within memory that the D6
# integral keeps bounded (ulimit -v 600 MB: it used 2.7 GB before); before,
# the refusal took 68 s and 2.9 GB at a 60 s limit and none came in 120 s
# at the default.
t_begin warp-work-bound-pixel
rm -f "$WORK/out.pfm"
run warp-work-bound-pixel sh -c 'ulimit -v 600000 && WAVETEX_WORK_LIMIT=60 exec timeout 120 "$0" warp checker.pfm out.pfm --homography 1,1e6,0,0,1,0,0,0,1 --method direct-d6 --size 16x16 --backend cpu' "$BIN"
[ "$RC" = 2 ] || t_why "exit $RC: $(head -n 1 "$RES/warp-work-bound-pixel.err")"
grep -Eq '^wavetex: warp: this warp would take (about|more than) .* for 256 pixels .*the pilot stopped past the limit.*; the limit without --force is 1 min 00 s; give --force' "$RES/warp-work-bound-pixel.err" ||
    t_why "message: $(head -n 1 "$RES/warp-work-bound-pixel.err")"
[ -e "$WORK/out.pfm" ] && t_why "out.pfm was written"
t_end
# The estimate holds over an output a million pixels wide (1048576 x 256
# at scale 1: 6 s to 5 h 17 min over 12 runs before, when crops of 4x4
# pixels were timed by the wall clock beside a call of a millisecond):
# four --dry-run pilots agree within a factor of 2 (1.38 at most over 12
# runs measured on a machine shared with other work; docs/reliability.md).
t_begin warp-work-bound-spread
secs=""
for i in 1 2 3 4; do
    run warp-work-bound-spread timeout 60 "$BIN" warp checker.pfm out.pfm --scale 1 --size 1048576x256 --backend cpu --dry-run
    [ "$RC" = 0 ] || t_why "exit $RC"
    secs="$secs $(grep -E '^  (work bound|estimate): ' "$RES/warp-work-bound-spread.out" | head -n 1 |
        sed 's/ for [0-9]* pixels.*//' | awk '{ t = 0; for (k = 1; k < NF; k++) { u = $(k + 1)
            if (u == "ms") t += $k / 1000; else if (u == "s") t += $k; else if (u == "min") t += 60 * $k
            else if (u == "h") t += 3600 * $k; else if (u == "days") t += 86400 * $k } print t }')"
done
echo "$secs" | awk '{ lo = hi = $1; for (k = 2; k <= NF; k++) { if ($k < lo) lo = $k; if ($k > hi) hi = $k }
    exit !(NF == 4 && lo > 0 && hi <= 2 * lo) }' || t_why "estimates (s):$secs"
# and the estimate is the warp's CPU time over its threads: at 4096 x 256
# (about a second), the estimate times 2 against the warp's user and system
# time as the shell's `times` gives it, within a factor of 2.5 (0.9 measured;
# 10 to 100 times before).
run warp-work-bound-ratio "$BIN" warp checker.pfm out.pfm --scale 1 --size 4096x256 --backend cpu --threads 2 --dry-run
est=$(grep -E '^  work bound: ' "$RES/warp-work-bound-ratio.out" | sed 's/ for [0-9]* pixels.*//' |
    awk '{ t = 0; for (k = 1; k < NF; k++) { u = $(k + 1)
        if (u == "ms") t += $k / 1000; else if (u == "s") t += $k; else if (u == "min") t += 60 * $k } print t }')
cpu=$(cd "$WORK" && sh -c '"$0" warp checker.pfm ratio.pfm --scale 1 --size 4096x256 --backend cpu --threads 2 --force >/dev/null 2>&1; times' "$BIN" |
    sed -n 2p | awk '{ t = 0; for (k = 1; k <= 2; k++) { split($k, a, "m"); sub("s", "", a[2]); t += 60 * a[1] + a[2] } print t }')
rm -f "$WORK/ratio.pfm"
awk -v e="${est:-0}" -v c="${cpu:-0}" 'BEGIN { exit !(e > 0 && c > 0 && 2 * e <= 2.5 * c && 2.5 * 2 * e >= c) }' ||
    t_why "estimate ${est:-none} s on 2 threads against ${cpu:-none} s of CPU time"
t_end
# WAVETEX_WORK_LIMIT is read as every wavetex environment variable is
# (docs/cli.md, "Environment"): white space around the value is ignored,
# white space alone is unset, the rest is a number as an option's.
for t in "lead: 1e-6" "trail:1e-6 " "tab:	1e-6	"; do
    expect_failure "warp-work-limit-space-${t%%:*}" 2 checker.pfm out.pfm '^wavetex: warp: this warp would take .*; the limit without --force is 0\.001 ms; give --force' \
        env "WAVETEX_WORK_LIMIT=${t#*:}" "$BIN" warp checker.pfm out.pfm --scale 0.5 --size 16x16 --backend cpu
done
t_begin warp-work-limit-blank
run warp-work-limit-blank env "WAVETEX_WORK_LIMIT=  " "$BIN" warp checker.pfm out.pfm --scale 0.5 --size 16x16 --backend cpu --dry-run
[ "$RC" = 0 ] || t_why "exit $RC: $(head -n 1 "$RES/warp-work-limit-blank.err")"
grep -Eq '^  work bound: .*; the limit without --force is 10 min 00 s$' "$RES/warp-work-limit-blank.out" ||
    t_why "work bound line: $(grep 'work bound' "$RES/warp-work-limit-blank.out")"
t_end
expect_failure warp-work-limit-inner-space 2 checker.pfm out.pfm "^wavetex: warp: WAVETEX_WORK_LIMIT: invalid number '1 0'" \
    env "WAVETEX_WORK_LIMIT= 1 0 " "$BIN" warp checker.pfm out.pfm --scale 0.5 --size 16x16 --backend cpu

# Bad values: exit 2, nothing written, each with its message.
for t in "rotate-abc:--rotate abc" "rotate-nan:--rotate nan" "rotate-empty:--rotate=" \
    "scale-zero:--scale 0" "scale-negative:--scale -2" "scale-too-large:--scale 2e6" \
    "scale-inf:--scale inf" "scale-no-y:--scale 2x" "scale-y-zero:--scale 2x0" \
    "translate-one:--translate 5" "translate-three:--translate 1,2,3" "translate-abc:--translate 1,abc" \
    "affine-five:--affine 1,0,0,0,1" "affine-seven:--affine 1,0,0,0,1,0,0" "affine-nan:--affine 1,0,0,0,nan,0" \
    "origin-bad:--origin middle --rotate 10" "origin-without-transforms:--homography $ID --origin corner" \
    "rotate-with-homography:--rotate 30 --homography $ID" "scale-with-perspective:--perspective $HORIZON_COMMAS --scale 2" \
    "perspective-commas-15:--perspective 0,0,0,16,32,0,16,16,32,24,12,10,0,24,4" \
    "perspective-commas-17:--perspective 0,0,0,16,32,0,16,16,32,24,12,10,0,24,4,10,1" \
    "perspective-commas-abc:--perspective 0,0,0,16,32,0,16,16,32,24,12,10,0,24,4,abc"; do
    # shellcheck disable=SC2086
    expect_failure "warp-${t%%:*}" 2 image.png out.png "" "$BIN" warp image.png out.png ${t#*:} --backend cpu
done
expect_failure warp-affine-singular 2 image.png out.png \
    "^wavetex: warp: --affine 0,0,0,0,0,0: invalid argument \(ERR_INVALID_ARGUMENT\)" \
    "$BIN" warp image.png out.png --affine 0,0,0,0,0,0 --backend cpu
expect_failure warp-scale-singular 2 image.png out.png \
    "^wavetex: warp: --scale 1e-300 --rotate 5 --scale 1e-300: invalid argument \(ERR_INVALID_ARGUMENT\)" \
    "$BIN" warp image.png out.png --scale 1e-300 --rotate 5 --scale 1e-300 --backend cpu

# ---------------------------------------------------------------- warp, wavelet method
expect_ok warp-wavelet-tiny "$BIN" warp tiny.pfm tiny-out.pfm --homography $ID --method wavelet --backend cpu
[ "$(pfm_info tiny-out.pfm)" = 4x4x1 ] || t_why "OUT is $(pfm_info tiny-out.pfm), expected 4x4x1"
t_end
rm -f "$WORK/const-out.pfm"
expect_ok warp-constant-horizon-wavelet "$BIN" warp const.pfm const-out.pfm --backend cpu \
    --perspective "$HORIZON" --size 16x16 --background 0.25,0.5,0.75
if [ -f "$WORK/const-out.pfm" ]; then
    d=$(pfm_const_dev const-out.pfm 0.25,0.5,0.75)
    lt "$d" 1e-6 || t_why "relative deviation from the constant $d, expected < 1e-6"
else
    t_why "OUT not written"
fi
t_end

expect_ok warp-compare-stats-wavelet "$BIN" warp checker.pfm cmp.png --perspective "$HORIZON" --backend cpu \
    --method wavelet --size 16x16 --compare direct --stats
o=$RES/warp-compare-stats-wavelet.out
grep -Eq '^time wavelet: [0-9]+\.[0-9]+ ms$' "$o" || t_why "no 'time wavelet:' line"
grep -Eq '^time direct: [0-9]+\.[0-9]+ ms$' "$o" || t_why "no 'time direct:' line"
grep -Eq '^PSNR: ([0-9]+\.[0-9]+|inf) dB \(wavelet against direct, peak 1\)$' "$o" || t_why "no PSNR line"
grep -Eq '^max abs error: [0-9.e+-]+$' "$o" || t_why "no max abs error line"
grep -Eq '^stats wavelet: 256 pixels$' "$o" || t_why "no stats line for wavelet"
grep -Eq '^  patches per pixel: mean [0-9.]+, max [0-9]+$' "$o" || t_why "no patches line"
grep -Eq '^  filter coefficients per pixel: mean [0-9.]+, max [0-9]+$' "$o" || t_why "no filter coefficients line"
grep -Eq '^  merge pairs per pixel: mean [0-9.]+, max [0-9]+$' "$o" || t_why "no merge pairs line"
grep -Eq '^  time: filter build [0-9.]+ ms, merge [0-9.]+ ms, total [0-9.]+ ms$' "$o" || t_why "no time split line"
grep -Eq '^  texels per pixel: mean [0-9.]+, max [0-9]+$' "$o" || t_why "no texels line for direct"
t_end

# Against the D6 ground truth, which integrates the same texture model.
expect_ok warp-wavelet-vs-d6 "$BIN" warp checker.pfm cmp.pfm --perspective "$HORIZON" --backend cpu \
    --size 16x16 --compare direct-d6
psnr=$(sed -n 's/^PSNR: \([^ ]*\) dB .*/\1/p' "$RES/warp-wavelet-vs-d6.out")
case $psnr in
inf) ;;
'') t_why "no PSNR line" ;;
*) lt 40 "$psnr" || t_why "PSNR $psnr dB against direct-d6, expected > 40" ;;
esac
t_end

expect_ok warp-wavelet-keep "$BIN" warp image.png keep.png --homography 0.5,0,0,0,0.5,0,0,0,1 --size 16x16 --keep 0.1 --backend cpu
grep -Eq '; kept 102 of 1024 positions$' "$RES/warp-wavelet-keep.out" || t_why "no kept count on the input line"
[ -f "$WORK/keep.png" ] || t_why "OUT not written"
t_end

expect_ok bench-warp-wavelet "$BIN" bench warp --method wavelet --scene horizon --size 16 --texture 64 --backend cpu
tail -n 1 "$RES/bench-warp-wavelet.out" | grep -Eq '^us_per_pixel=[0-9]+(\.[0-9]+)?$' || t_why "last line is not us_per_pixel=<number>"
grep -Eq '^merge pairs per pixel: mean [0-9.]+, max [0-9]+$' "$RES/bench-warp-wavelet.out" || t_why "no merge pairs line"
t_end

# The default method of bench warp is interp.
for scene in minify horizon; do
    expect_ok "bench-warp-interp-$scene" "$BIN" bench warp --scene $scene --scale 3 --size 8 --texture 32 --backend cpu --threads 1
    o=$RES/bench-warp-interp-$scene.out
    head -n 1 "$o" | grep -Eq "^bench warp: method interp, scene $scene, .*, tol 0\.001, " || t_why "first line: $(head -n 1 "$o")"
    tail -n 1 "$o" | grep -Eq '^us_per_pixel=[0-9]+(\.[0-9]+)?$' || t_why "last line is not us_per_pixel=<number>"
    grep -q '^pixels: 64$' "$o" || t_why "no pixels line"
    grep -Eq '^sampled level: mean [0-9.]+, max [0-9]+; ' "$o" || t_why "no sampled level line"
    grep -Eq '^filter samples per pixel: mean [0-9.]+, max [0-9]+$' "$o" || t_why "no filter samples line"
    grep -Eq '^filter coefficients per pixel: mean [0-9.]+, max [0-9]+$' "$o" || t_why "no filter coefficients line"
    grep -Eq '^execution: 1 thread' "$o" || t_why "no execution line for 1 thread"
    t_end
done

# --aniso A --angle DEG: homography diag(1/S, 1/(S A)) R(-DEG), S^2 A texels per pixel.
expect_ok bench-warp-aniso "$BIN" bench warp --scale 2 --aniso 4 --angle 30 --size 8 --texture 32 --backend cpu \
    --horizon-periods 1e9
o=$RES/bench-warp-aniso.out
sed -n 's/^homography: //p' "$o" | awk -F, '{
    split("0.433012702 0.25 0 -0.0625 0.108253175 0 0 0 1", want, " ")
    bad = (NF != 9)
    for (i = 1; i <= 9 && !bad; i++) {
        d = $i - want[i]
        if (d < -1e-8 || d > 1e-8) bad = 1
    }
    seen = 1
} END { exit bad || !seen }' || t_why "homography line: $(grep '^homography' "$o")"
grep -q '^footprint: 16 texels per output pixel (2 along the short axis, 8 along the long one, angle 30 degrees)$' "$o" ||
    t_why "footprint line: $(grep '^footprint' "$o")"
tail -n 1 "$o" | grep -Eq '^us_per_pixel=[0-9]+(\.[0-9]+)?$' || t_why "last line is not us_per_pixel=<number>"
t_end
expect_ok bench-warp-aniso-axes "$BIN" bench warp --method direct --scale 2 --aniso 4 --size 4 --texture 32 --backend cpu
grep -q '^homography: 0.5,0,0,0,0.125,0,0,0,1$' "$RES/bench-warp-aniso-axes.out" ||
    t_why "homography line: $(grep '^homography' "$RES/bench-warp-aniso-axes.out")"
t_end

# ---------------------------------------------------------------- warp pixels: alpha, colour, types
# png_write KIND FILE: an 8-bit PNG written byte for byte (Python's zlib), so
# the stored values are exactly the ones named here. redgreen: 64x64 RGBA, a
# 32x32 opaque red square on fully transparent green (unassociated, as PNG
# stores it); checker: 64x64 RGB, 1-texel black and white squares (sRGB
# codes 0 and 255).
png_write() {
    "$PY" - "$1" "$WORK/$2" <<'EOF'
import struct, sys, zlib
kind, path = sys.argv[1], sys.argv[2]
n = 64
if kind == "redgreen":
    ctype = 6
    rows = [[v for x in range(n) for v in ((255, 0, 0, 255) if 16 <= x < 48 and 16 <= y < 48
                                            else (0, 255, 0, 0))] for y in range(n)]
else:
    ctype = 2
    rows = [[255 * ((x + y) % 2) for x in range(n) for _ in range(3)] for y in range(n)]
raw = b"".join(b"\0" + bytes(r) for r in rows)
def chunk(t, d):
    return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
open(path, "wb").write(b"\x89PNG\r\n\x1a\n" +
                       chunk(b"IHDR", struct.pack(">IIBBBBB", n, n, 8, ctype, 0, 0, 0)) +
                       chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
EOF
}

# png_values FILE: the stored integer values of each pixel, one pixel a line
# ("R G B A"), read by oiiotool without converting alpha.
png_values() {
    "$OIIOTOOL" --iconfig oiio:UnassociatedAlpha 1 --dumpdata "$WORK/$1" |
        sed -n 's/^ *Pixel ([0-9]*, [0-9]*): \([0-9 ]*\)(.*/\1/p'
}

if [ -z "$OIIOTOOL" ]; then
    skip warp-pixels "oiiotool (openimageio-tools) is not installed"
else
    png_write redgreen redgreen.png
    png_write checker checker8.png
    # An output pixel with any alpha shows only red: the transparent green
    # texels weigh alpha = 0 in the premultiplied average. Exact, not within
    # a tolerance: the green channel of a premultiplied average of texels
    # whose green times alpha is 0 is 0 before rounding.
    expect_ok warp-alpha-premultiplied "$BIN" warp redgreen.png redgreen-out.png --backend cpu \
        --homography 0.8,0,6.4,0,0.8,6.4,0,0,1
    png_values redgreen-out.png >"$RES/rg.values"
    awk '$4 > 0 && ($2 != 0 || $3 != 0) { bad++ } $4 > 0 && $4 < 255 { edge++ }
         END { exit !(NR == 4096 && bad == 0 && edge > 0) }' "$RES/rg.values" ||
        t_why "a pixel with alpha > 0 has green or blue, or no edge pixels: $(awk '$4 > 0 && $2 > 0' "$RES/rg.values" | head -n 1)"
    grep -q '^pixels: colour sRGB, filtered in linear light, written re-encoded; alpha channel 3, filtered premultiplied; output uint8$' \
        "$RES/warp-alpha-premultiplied.out" || t_why "pixels line: $(grep '^pixels' "$RES/warp-alpha-premultiplied.out")"
    t_end
    # The control: filtered as stored, the green bleeds into the edge, so
    # the test above can fail.
    expect_ok warp-alpha-no-premultiply "$BIN" warp redgreen.png redgreen-raw.png --backend cpu \
        --homography 0.8,0,6.4,0,0.8,6.4,0,0,1 --no-premultiply
    png_values redgreen-raw.png | awk '$4 > 0 && $2 > 0 { g++ } END { exit !(g > 0) }' ||
        t_why "no green at the edges without premultiplying"
    t_end

    # A 1-texel black and white checker minified 8x: the linear-light mean
    # 0.5, encoded back to sRGB, is 0.7354 = 187.5/255. Within one code (the
    # rounding of 187.5 and the filter's residual at the checker's frequency,
    # below 1e-6).
    expect_ok warp-srgb-mean "$BIN" warp checker8.png checker8-out.png --backend cpu \
        --homography 0.125,0,0,0,0.125,0,0,0,1 --size 8x8
    png_values checker8-out.png | awk '{ for (i = 1; i <= NF; i++) if ($i < 187 || $i > 188) bad++ }
         END { exit !(NR == 64 && bad == 0) }' ||
        t_why "not every value 187 or 188: $(png_values checker8-out.png | sort | uniq -c | head -n 3 | tr '\n' ' ')"
    t_end
    # The same as linear values: the encoded mean 127.5, within one code.
    expect_ok warp-srgb-as-linear "$BIN" warp checker8.png checker8-lin.png --backend cpu \
        --homography 0.125,0,0,0,0.125,0,0,0,1 --size 8x8 --colorspace linear
    png_values checker8-lin.png | awk '{ for (i = 1; i <= NF; i++) if ($i < 127 || $i > 128) bad++ }
         END { exit !(NR == 64 && bad == 0) }' ||
        t_why "not every value 127 or 128: $(png_values checker8-lin.png | sort | uniq -c | head -n 3 | tr '\n' ' ')"
    t_end
    # A float output holds the linear light itself: 0.5, within half's
    # precision (2^-11 relative) and the filter's residual.
    expect_ok warp-srgb-to-float "$BIN" warp checker8.png checker8-out.exr --backend cpu \
        --homography 0.125,0,0,0,0.125,0,0,0,1 --size 8x8
    "$OIIOTOOL" --info -v "$WORK/checker8-out.exr" >"$RES/exr.info"
    grep -q 'half openexr' "$RES/exr.info" || t_why "EXR is not half (the input is 8-bit; EXR holds half and float)"
    grep -q 'oiio:ColorSpace: "Linear"' "$RES/exr.info" || t_why "EXR not tagged Linear"
    "$OIIOTOOL" --dumpdata "$WORK/checker8-out.exr" | sed -n 's/^ *Pixel ([0-9]*, [0-9]*): //p' |
        awk '{ for (i = 1; i <= NF; i++) if ($i < 0.4995 || $i > 0.5005) bad++ } END { exit !(NR == 64 && bad == 0) }' ||
        t_why "EXR values not 0.5"
    t_end
    # --type uint16: the same mean at 16 bits, 0.735357 * 65535 = 48192.6,
    # within 2 codes.
    expect_ok warp-type-uint16 "$BIN" warp checker8.png checker8-16.png --backend cpu \
        --homography 0.125,0,0,0,0.125,0,0,0,1 --size 8x8 --type uint16
    "$OIIOTOOL" --info "$WORK/checker8-16.png" | grep -q 'uint16 png' || t_why "not a 16-bit PNG"
    png_values checker8-16.png | awk '{ for (i = 1; i <= NF; i++) if ($i < 48190 || $i > 48195) bad++ }
         END { exit !(NR == 64 && bad == 0) }' || t_why "16-bit values not 48192.6 +- 2"
    t_end

    # Metadata: the input's copyright and resolution carried, wavetex named,
    # an Exif orientation applied (the same image as the file turned upright
    # by oiiotool --reorient, bit for bit).
    "$OIIOTOOL" --pattern checker:width=4:height=4:color1=0.2,0.4,0.6:color2=1,0.5,0 24x16 3 -d float \
        --attrib Orientation 6 --attrib Copyright "wavetex test" --attrib:type=float XResolution 300 --attrib ResolutionUnit in \
        -o "$WORK/oriented.tif" >/dev/null 2>&1
    "$OIIOTOOL" "$WORK/oriented.tif" --reorient -o "$WORK/upright.tif" >/dev/null 2>&1
    expect_ok warp-orientation "$BIN" warp oriented.tif oriented-out.pfm --backend cpu \
        --homography 0.5,0,0,0,0.5,0,0,0,1
    grep -q '^input: oriented.tif, 16x24, 3 channels' "$RES/warp-orientation.out" || t_why "not read upright (16x24)"
    grep -q 'Exif orientation 6 applied$' "$RES/warp-orientation.out" || t_why "orientation not reported"
    run warp-upright "$BIN" warp upright.tif upright-out.pfm --backend cpu --homography 0.5,0,0,0,0.5,0,0,0,1
    [ "$(pfm_max_diff oriented-out.pfm upright-out.pfm)" = 0 ] || t_why "differs from the upright file's warp"
    t_end
    expect_ok warp-metadata "$BIN" warp oriented.tif meta-out.tif --backend cpu --homography 1,0,0,0,1,0,0,0,1
    "$OIIOTOOL" --info -v "$WORK/meta-out.tif" >"$RES/meta.info"
    grep -q 'Copyright: "wavetex test"' "$RES/meta.info" || t_why "copyright not carried"
    grep -q 'XResolution: 300' "$RES/meta.info" || t_why "resolution not carried"
    grep -q 'Orientation: 1' "$RES/meta.info" || t_why "orientation not reset to 1"
    grep -q 'Software: "wavetex ' "$RES/meta.info" || t_why "Software not wavetex"
    grep -q 'ImageDescription: "wavetex warp: method interp' "$RES/meta.info" || t_why "no ImageDescription"
    grep -q 'float tiff' "$RES/meta.info" || t_why "float input not written float"
    t_end

    # An 8-bit TIFF with associated alpha through the identity, premultiplied
    # or filtered as stored: the constant comes back code for code (decoding
    # and encoding divide alpha out and multiply it back alike).
    "$OIIOTOOL" --pattern constant:color=0.25,0.25,0.25,0.5 16x16 4 -d uint8 -o "$WORK/assoc.tif" >/dev/null 2>&1
    for opt in premultiply no-premultiply; do
        flag=
        [ "$opt" = no-premultiply ] && flag=--no-premultiply
        # shellcheck disable=SC2086
        expect_ok "warp-associated-tiff-$opt" "$BIN" warp assoc.tif assoc-out.tif --backend cpu --homography "$ID" $flag
        "$OIIOTOOL" --dumpdata "$WORK/assoc-out.tif" | sed -n 's/^ *Pixel ([0-9]*, [0-9]*): \([0-9 ]*\)(.*/\1/p' |
            awk '$1 != 64 || $2 != 64 || $3 != 64 || $4 != 128 { bad++ } END { exit !(NR == 256 && bad == 0) }' ||
            t_why "not 64 64 64 128 everywhere"
        t_end
    done

    # A file tagged Rec709 (what oiiotool tags a PNG made from a PFM):
    # decoded by BT.709's transfer and encoded back by it, so a constant
    # comes back as it was (value 100 of 255 everywhere), the tag kept.
    "$OIIOTOOL" --pattern constant:color=0.392157,0.392157,0.392157 8x8 3 -d uint8 \
        --attrib oiio:ColorSpace Rec709 -o "$WORK/rec709.png" >/dev/null 2>&1
    rm -f "$WORK/rec709-out.png"
    t_begin warp-colorspace-rec709
    run warp-colorspace-rec709 "$BIN" warp rec709.png rec709-out.png --backend cpu --homography "$ID"
    [ "$RC" = 0 ] || t_why "exit $RC: $(head -n 1 "$RES/warp-colorspace-rec709.err")"
    grep -q '^pixels: colour Rec709, filtered in linear light, written re-encoded; output uint8$' \
        "$RES/warp-colorspace-rec709.out" || t_why "pixels line: $(grep '^pixels' "$RES/warp-colorspace-rec709.out")"
    "$OIIOTOOL" --dumpdata "$WORK/rec709-out.png" | sed -n 's/^ *Pixel ([0-9]*, [0-9]*): \([0-9 ]*\)(.*/\1/p' |
        awk '$1 != 100 || $2 != 100 || $3 != 100 { bad++ } END { exit !(NR == 64 && bad == 0) }' ||
        t_why "not 100 100 100 everywhere"
    "$OIIOTOOL" --info -v "$WORK/rec709-out.png" | grep -q 'oiio:ColorSpace: "Rec709"' || t_why "tag not kept"
    t_end

    "$OIIOTOOL" --pattern constant:color=0.5,0.5,0.5 8x8 3 -d uint8 --attrib oiio:ColorSpace AdobeRGB \
        -o "$WORK/adobe.png" >/dev/null 2>&1
    expect_failure warp-colorspace-unsupported 1 adobe.png adobe-out.png "" \
        "$BIN" warp adobe.png adobe-out.png --backend cpu --homography 1,0,0,0,1,0,0,0,1
    expect_ok warp-colorspace-override "$BIN" warp adobe.png adobe-out.png --backend cpu \
        --homography 1,0,0,0,1,0,0,0,1 --colorspace linear
    [ -f "$WORK/adobe-out.png" ] || t_why "OUT not written"
    t_end
fi
# Channels the output format cannot hold: refused before any work, exit 2
# (JPEG would make 2 channels RGB and drop a 4th; HDR holds RGB only).
if [ -n "$OIIOTOOL" ]; then
    "$OIIOTOOL" --pattern constant:color=0.5,0.25 8x8 2 -d float -o "$WORK/grey-alpha.exr" >/dev/null 2>&1
    expect_failure warp-jpeg-two-channels 2 grey-alpha.exr out.jpg "" \
        "$BIN" warp grey-alpha.exr out.jpg --homography "$ID" --backend cpu
    expect_failure warp-hdr-two-channels 2 grey-alpha.exr out.hdr "" \
        "$BIN" warp grey-alpha.exr out.hdr --homography "$ID" --backend cpu
fi
# Values the output cannot hold: a note before they are written as it can
# (HDR's RGBE has no negatives: 0; half saturates at +-65504 rather than
# becoming infinite).
"$PY" - "$WORK/negative.pfm" "$WORK/large.pfm" <<'PYEOF'
import struct, sys
for path, v in zip(sys.argv[1:], (-0.5, 1e5)):
    with open(path, "wb") as f:
        f.write(b"PF\n8 8\n-1.0\n" + struct.pack("<192f", *([v] * 192)))
PYEOF
if [ -n "$OIIOTOOL" ]; then
    rm -f "$WORK/signed.hdr"
    t_begin warp-hdr-negative-note
    run warp-hdr-negative-note "$BIN" warp negative.pfm signed.hdr --homography "$ID" --backend cpu
    [ "$RC" = 0 ] || t_why "exit $RC"
    grep -q "^wavetex: warp: note: 192 of 192 values of OUT 'signed.hdr' are negative, which its format cannot hold: written as 0$" \
        "$RES/warp-hdr-negative-note.err" || t_why "stderr: $(head -n 1 "$RES/warp-hdr-negative-note.err")"
    t_end
    rm -f "$WORK/signed-half.exr"
    t_begin warp-half-beyond-note
    run warp-half-beyond-note "$BIN" warp large.pfm signed-half.exr --homography "$ID" --backend cpu --type half
    [ "$RC" = 0 ] || t_why "exit $RC"
    grep -q "^wavetex: warp: note: 192 of 192 values of OUT 'signed-half.exr' lie beyond half's +-65504: written as +-65504$" \
        "$RES/warp-half-beyond-note.err" || t_why "stderr: $(head -n 1 "$RES/warp-half-beyond-note.err")"
    "$OIIOTOOL" --stats "$WORK/signed-half.exr" 2>/dev/null | grep -q "inf" && t_why "infinities written"
    t_end
fi
# A file cut in half is an error, exit 1, not a picture with zeros: TIFF
# strips (uncompressed and zip), whose decoder returns success and says
# what it missed.
if [ -n "$OIIOTOOL" ]; then
    for comp in none zip; do
        "$OIIOTOOL" --pattern checker:width=8:height=8 128x128 3 -d uint8 --compression $comp \
            -o "$WORK/whole-$comp.tif" >/dev/null 2>&1
        size=$(wc -c <"$WORK/whole-$comp.tif")
        head -c $((size / 2)) "$WORK/whole-$comp.tif" >"$WORK/half-$comp.tif"
        expect_failure "warp-truncated-tiff-$comp" 1 "half-$comp.tif" out.png \
            "^wavetex: warp: cannot read 'half-$comp.tif': the file is damaged or cut short: " \
            "$BIN" warp "half-$comp.tif" out.png --homography "$ID" --backend cpu
    done
fi
# And a JPEG cut in half (libjpeg's "Premature end of JPEG file", a warning
# its reader passes on as an error).
if [ -n "$OIIOTOOL" ]; then
    "$OIIOTOOL" --pattern checker:width=8:height=8 128x128 3 -d uint8 -o "$WORK/whole.jpg" >/dev/null 2>&1
    head -c $(($(wc -c <"$WORK/whole.jpg") / 2)) "$WORK/whole.jpg" >"$WORK/half.jpg"
    expect_failure warp-truncated-jpeg 1 half.jpg out.png \
        "^wavetex: warp: cannot read 'half\.jpg': .*Premature end of JPEG file" \
        "$BIN" warp half.jpg out.png --homography "$ID" --backend cpu
fi
expect_failure warp-type-bad 2 tiny.pfm out.pfm "" "$BIN" warp tiny.pfm out.pfm --homography "$ID" --type int8
expect_failure warp-type-format 2 tiny.pfm out.jpg "" "$BIN" warp tiny.pfm out.jpg --homography "$ID" --type uint16
expect_failure warp-type-pfm 2 tiny.pfm out.pfm "" "$BIN" warp tiny.pfm out.pfm --homography "$ID" --type half
expect_failure warp-colorspace-bad 2 tiny.pfm out.pfm "" "$BIN" warp tiny.pfm out.pfm --homography "$ID" --colorspace rec709

# Any size with every method: odd, prime, 1 x N. interp against direct (the
# same texel model) to 100 dB: they agree to rounding (inf on these); the
# wavelet method against direct-d6 (its model) to 45 dB: it gives 52 to 67
# dB at the default tol on this texture, a broken level rule gives 20.
"$PY" - "$WORK" <<'PYEOF'
import struct, sys
for (w, h) in [(1, 7), (7, 1), (13, 1), (31, 17), (1, 1)]:
    vals = [(i * 37 % 11) / 10 for i in range(w * h)]
    open(sys.argv[1] + "/size-%dx%d.pfm" % (w, h), "wb").write(
        b"Pf\n%d %d\n-1.0\n" % (w, h) + struct.pack("<%df" % len(vals), *vals))
PYEOF
for size in 1x7 7x1 13x1 31x17 1x1; do
    t_begin "warp-size-$size"
    for m in interp:direct wavelet:direct-d6 ewa:direct trilinear:direct bilinear:direct direct-d6:direct; do
        run "warp-size-$size-${m%%:*}" "$BIN" warp "size-$size.pfm" size-out.pfm --backend cpu \
            --homography 0.3,0.1,0,-0.1,0.3,0,0,0,1 --size 8x8 --method "${m%%:*}" --compare "${m#*:}"
        [ "$RC" = 0 ] || t_why "${m%%:*}: exit $RC: $(head -n 1 "$RES/warp-size-$size-${m%%:*}.err")"
        psnr=$(sed -n 's/^PSNR: \([^ ]*\) dB .*/\1/p' "$RES/warp-size-$size-${m%%:*}.out")
        case ${m%%:*}:$psnr in
        *:) t_why "${m%%:*}: no PSNR line" ;;
        *:inf | ewa:* | trilinear:* | bilinear:* | direct-d6:*) ;;
        interp:*) lt 100 "$psnr" || t_why "interp: $psnr dB against direct, expected > 100" ;;
        wavelet:*) lt 45 "$psnr" || t_why "wavelet: $psnr dB against direct-d6, expected > 45" ;;
        esac
    done
    t_end
done

# A size whose sides do not halve evenly keeps the wavelet method's cost: a
# 255x255 texture (odd) minified 16x takes within 1.5x the filter
# coefficients per pixel of 256x256 (1.01x measured; the rule that stopped
# at an odd side gave 0 levels and 5.3x), at 60 dB or more against direct-d6
# (88 measured), and its decomposition holds 19 times its texels
# (--stats), 20 MB: warp says so; the evenly halving one says nothing.
"$PY" - "$WORK" <<'PYEOF'
import struct, sys
for n in (255, 256):
    vals = [((x * 7 + y * 13 + c * 5) % 17) / 16 for y in range(n) for x in range(n) for c in range(3)]
    open(sys.argv[1] + "/halve-%d.pfm" % n, "wb").write(
        b"PF\n%d %d\n-1.0\n" % (n, n) + struct.pack("<%df" % len(vals), *vals))
PYEOF
t_begin warp-wavelet-odd-size-cost
for n in 255 256; do
    run "warp-halve-$n" "$BIN" warp "halve-$n.pfm" halve-out.pfm --backend cpu --method wavelet \
        --homography 0.0625,0.01,0,-0.01,0.0625,0,0,0,1 --size 4x4 --compare direct-d6 --stats
    [ "$RC" = 0 ] || t_why "$n: exit $RC: $(head -n 1 "$RES/warp-halve-$n.err")"
    psnr=$(sed -n 's/^PSNR: \([^ ]*\) dB .*/\1/p' "$RES/warp-halve-$n.out")
    lt 60 "$psnr" || t_why "$n: $psnr dB against direct-d6, expected > 60"
done
grep -q '^  decomposition levels: 6, 1235475 coefficients per channel (19.00 times the period.s texels)$' \
    "$RES/warp-halve-255.out" || t_why "255: $(grep 'decomposition levels' "$RES/warp-halve-255.out")"
grep -q '^  decomposition levels: 6, 65536 coefficients per channel (1.00 times the period.s texels)$' \
    "$RES/warp-halve-256.out" || t_why "256: $(grep 'decomposition levels' "$RES/warp-halve-256.out")"
c_odd=$(sed -n 's/^  filter coefficients per pixel: mean \([0-9.]*\),.*/\1/p' "$RES/warp-halve-255.out")
c_even=$(sed -n 's/^  filter coefficients per pixel: mean \([0-9.]*\),.*/\1/p' "$RES/warp-halve-256.out")
awk -v a="$c_odd" -v b="$c_even" 'BEGIN { exit !(a > 0 && b > 0 && a < 1.5 * b) }' ||
    t_why "coefficients per pixel: $c_odd at 255x255 against $c_even at 256x256"
grep -q "^wavetex: warp: note: the 255x255 texture's decomposition holds 19.0 times its period's texels" \
    "$RES/warp-halve-255.err" || t_why "255 stderr: $(head -n 1 "$RES/warp-halve-255.err")"
[ -s "$RES/warp-halve-256.err" ] && t_why "256 stderr: $(head -n 1 "$RES/warp-halve-256.err")"
t_end

# The values --help gives as examples, read from the help itself: both forms
# of its --perspective example give the same image, and its homographies run.
t_begin warp-help-option-examples
"$BIN" warp --help >"$RES/help-examples.txt"
p1=$(grep -o "'0,0 16,8 [^']*'" "$RES/help-examples.txt" | tr -d "'")
p2=$(grep -oE '^ +0,0,16,8[0-9,]*$' "$RES/help-examples.txt" | tr -d ' ')
[ -n "$p1" ] && [ -n "$p2" ] || t_why "the --perspective examples were not found in the help"
run help-p1 "$BIN" warp checker.pfm help-p1.pfm --backend cpu --perspective "$p1" --size 64x64
[ "$RC" = 0 ] || t_why "pair form: exit $RC"
run help-p2 "$BIN" warp checker.pfm help-p2.pfm --backend cpu --perspective "$p2" --size 64x64
[ "$RC" = 0 ] || t_why "comma form: exit $RC"
[ "$(pfm_max_diff help-p1.pfm help-p2.pfm)" = 0 ] || t_why "the two forms differ"
for hom in $(sed -n 's/.*(identity:$//p; s/^ *\([0-9.,]*\); minify by 4: \([0-9.,]*\))$/\1 \2/p' "$RES/help-examples.txt"); do
    run help-hom "$BIN" warp checker.pfm help-hom.pfm --backend cpu --homography "$hom"
    [ "$RC" = 0 ] || t_why "--homography $hom: exit $RC"
done
grep -q '^ *1,0,0,0,1,0,0,0,1; minify by 4: 0.25,0,0,0,0.25,0,0,0,1)$' "$RES/help-examples.txt" ||
    t_why "the --homography examples were not found in the help"
t_end

# ---------------------------------------------------------------- bench, demo
expect_ok bench-cpu "$BIN" bench dwt --size 64 --runs 3 --backend cpu
tail -n 1 "$RES/bench-cpu.out" | grep -Eq '^median_ms=[0-9]+(\.[0-9]+)?$' || t_why "last line is not median_ms=<number>"
[ "$(grep -c '^run [0-9]*: ' "$RES/bench-cpu.out")" = 3 ] || t_why "expected 3 run lines"
grep -q '^backend: cpu$' "$RES/bench-cpu.out" || t_why "no backend line"
t_end

expect_ok demo-small "$BIN" demo --size 32 --warp-size 8 --out demo/nested --backend cpu
for f in original keep-0.005 keep-0.010 keep-0.020 keep-0.050 keep-0.100 keep-0.250 keep-1.000 \
    plane-wavelet plane-direct; do
    [ -f "$WORK/demo/nested/$f.png" ] || t_why "missing $f.png"
done
[ "$(grep -c 'keep-[0-9.]*\.png$' "$RES/demo-small.out")" = 7 ] || t_why "expected 7 budget rows"
grep -Eq '^  PSNR wavelet against direct: [0-9.]+ dB$' "$RES/demo-small.out" || t_why "no warp PSNR line"
grep -q 'merge pairs per pixel' "$RES/demo-small.out" || t_why "no wavelet cost line"
t_end
expect_failure demo-warp-size-big 2 - - "" "$BIN" demo --warp-size 2000 --out demo-bad

# ---------------------------------------------------------------- backends
# The rule, the same for every command (cli/backend.c): --backend not given:
# OpenCL when a device exists, else the C path with a note on stderr;
# --backend opencl: a device that cannot be used is an error (exit 1);
# --backend cpu: OpenCL is never touched; --fallback-cpu: a device failure,
# when opening it or during the work, is a note and the work on the C path.

# Usage errors on every command (dwt-bad-backend is above).
expect_failure compress-bad-backend 2 image.png out.png "" "$BIN" compress image.png out.png --keep 0.1 --backend bogus
expect_failure warp-bad-backend 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --backend bogus
expect_failure bench-dwt-bad-backend 2 - - "" "$BIN" bench dwt --size 64 --backend bogus
expect_failure bench-warp-bad-backend 2 - - "" "$BIN" bench warp --backend bogus
expect_failure demo-bad-backend 2 - - "" "$BIN" demo --out demo-bad --backend bogus
expect_failure info-bad-backend 2 - - "" "$BIN" info --backend bogus
expect_failure dwt-backend-missing-value 2 gray.pfm out.pfm "" "$BIN" dwt gray.pfm out.pfm --backend
expect_failure dwt-fallback-with-value 2 gray.pfm out.pfm "" "$BIN" dwt gray.pfm out.pfm --fallback-cpu=yes
expect_failure warp-threads-too-many 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --threads 257
expect_failure warp-threads-negative 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --threads -1
expect_failure warp-tile-abc 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --tile abc
expect_failure warp-tile-too-large 2 image.png out.png "" "$BIN" warp image.png out.png --homography $ID --tile 1048577
expect_failure bench-warp-threads-abc 2 - - "" "$BIN" bench warp --threads abc
[ -e "$WORK/demo-bad" ] && echo "FAIL demo-bad-backend: created demo-bad" && fail=$((fail + 1))

# --threads and --tile change how the work is split, not the image.
rm -f "$WORK/split.pfm" "$WORK/whole.pfm"
expect_ok warp-threads-tile "$BIN" warp checker.pfm split.pfm --perspective "$HORIZON" --size 16x16 \
    --threads 1 --tile 7 --stats --backend cpu
grep -Eq '^backend: cpu; threads 1$' "$RES/warp-threads-tile.out" || t_why "backend line: $(grep '^backend' "$RES/warp-threads-tile.out")"
grep -Eq '^  execution: 1 thread, on cpu$' "$RES/warp-threads-tile.out" || t_why "no execution line for 1 thread"
run warp-threads-default "$BIN" warp checker.pfm whole.pfm --perspective "$HORIZON" --size 16x16 --backend cpu
d=$(pfm_max_diff split.pfm whole.pfm)
[ "$d" = 0 ] || t_why "--threads 1 --tile 7 changed the image: max |diff| = $d"
t_end

# expect_note NAME CMD...: exit 0 and stderr exactly expected/NAME.err (the
# note); stdout is checked by the caller, who ends the test.
expect_note() {
    _name=$1
    shift
    t_begin "$_name"
    run "$_name" "$@"
    [ "$RC" = 0 ] || t_why "exit $RC: $(head -n 2 "$RES/$_name.err" | tr '\n' ' ')"
    golden_stream "$_name" "$_name" err
}

# Without any OpenCL platform: the default is the C path with a note, the
# output is written (the same as --backend cpu); --backend opencl is exit 1
# with nothing written, unless --fallback-cpu.
NOCL=/nonexistent-dir
expect_ok info-no-opencl env OCL_ICD_VENDORS=$NOCL "$BIN" info
golden info-no-opencl
t_end
t_begin info-no-opencl-opencl
run info-no-opencl-opencl env OCL_ICD_VENDORS=$NOCL "$BIN" info --backend opencl
[ "$RC" = 1 ] || t_why "exit $RC, expected 1"
golden_stream info-no-opencl-opencl info-no-opencl-opencl err
t_end
expect_ok dwt-no-opencl-cpu env OCL_ICD_VENDORS=$NOCL "$BIN" dwt gray.pfm nocl.pfm --backend cpu
golden dwt-no-opencl-cpu
[ -f "$WORK/nocl.pfm" ] || t_why "OUT not written"
t_end
rm -f "$WORK/nocl-default.pfm"
expect_note dwt-no-opencl-default env OCL_ICD_VENDORS=$NOCL "$BIN" dwt gray.pfm nocl-default.pfm
golden_stream dwt-no-opencl-default dwt-no-opencl-default out
d=$(pfm_max_diff nocl.pfm nocl-default.pfm)
[ "$d" = 0 ] || t_why "the default differs from --backend cpu: $d"
t_end
rm -f "$WORK/nocl-recon.pfm"
expect_note compress-no-opencl-default env OCL_ICD_VENDORS=$NOCL "$BIN" compress gray.pfm nocl-recon.pfm --keep 0.5
grep -q '^backend: cpu$' "$RES/compress-no-opencl-default.out" || t_why "no 'backend: cpu' line"
[ -f "$WORK/nocl-recon.pfm" ] || t_why "OUT not written"
t_end
rm -f "$WORK/nocl-warp.pfm"
expect_note warp-no-opencl-default env OCL_ICD_VENDORS=$NOCL "$BIN" warp checker.pfm nocl-warp.pfm \
    --perspective "$HORIZON" --size 16x16
grep -Eq '^backend: cpu; threads [0-9]+$' "$RES/warp-no-opencl-default.out" || t_why "no 'backend: cpu' line"
d=$(pfm_max_diff whole.pfm nocl-warp.pfm)
[ "$d" = 0 ] || t_why "the default differs from --backend cpu: $d"
t_end
expect_note bench-dwt-no-opencl-default env OCL_ICD_VENDORS=$NOCL "$BIN" bench dwt --size 16 --runs 1
grep -q '^backend: cpu$' "$RES/bench-dwt-no-opencl-default.out" || t_why "no 'backend: cpu' line"
t_end
expect_note bench-warp-no-opencl-default env OCL_ICD_VENDORS=$NOCL "$BIN" bench warp --method direct --size 4 --texture 16
grep -q '^backend: cpu$' "$RES/bench-warp-no-opencl-default.out" || t_why "no 'backend: cpu' line"
t_end
expect_note demo-no-opencl-default env OCL_ICD_VENDORS=$NOCL "$BIN" demo --size 16 --warp-size 4 --out demo-nocl
grep -q '^backend: cpu$' "$RES/demo-no-opencl-default.out" || t_why "no 'backend: cpu' line"
[ -f "$WORK/demo-nocl/plane-wavelet.png" ] || t_why "plane-wavelet.png not written"
t_end

expect_failure dwt-no-opencl-opencl 1 gray.pfm out.pfm "" \
    env OCL_ICD_VENDORS=$NOCL "$BIN" dwt gray.pfm out.pfm --backend opencl
expect_failure compress-no-opencl-opencl 1 gray.pfm out.pfm "" \
    env OCL_ICD_VENDORS=$NOCL "$BIN" compress gray.pfm out.pfm --keep 0.5 --backend opencl
expect_failure warp-no-opencl-opencl 1 checker.pfm out.pfm "" \
    env OCL_ICD_VENDORS=$NOCL "$BIN" warp checker.pfm out.pfm --homography $ID --backend opencl
expect_failure bench-no-opencl-opencl 1 - - "" \
    env OCL_ICD_VENDORS=$NOCL "$BIN" bench dwt --size 64 --backend opencl
expect_failure bench-warp-no-opencl-opencl 1 - - "" \
    env OCL_ICD_VENDORS=$NOCL "$BIN" bench warp --backend opencl
expect_failure demo-no-opencl-opencl 1 - - "" \
    env OCL_ICD_VENDORS=$NOCL "$BIN" demo --size 16 --out demo-nocl-opencl --backend opencl
[ -e "$WORK/demo-nocl-opencl" ] && echo "FAIL demo-no-opencl-opencl: created demo-nocl-opencl" && fail=$((fail + 1))
rm -f "$WORK/nocl-fallback.pfm"
expect_note dwt-no-opencl-fallback env OCL_ICD_VENDORS=$NOCL "$BIN" dwt gray.pfm nocl-fallback.pfm \
    --backend opencl --fallback-cpu
grep -q '^backend: cpu$' "$RES/dwt-no-opencl-fallback.out" || t_why "no 'backend: cpu' line"
d=$(pfm_max_diff nocl.pfm nocl-fallback.pfm)
[ "$d" = 0 ] || t_why "the fallback differs from --backend cpu: $d"
t_end

# With a device: info names the default backend; --backend cpu leaves it alone.
expect_ok info "$BIN" info
head -n 1 "$RES/info.out" | grep -q '^wavetex [0-9]' || t_why "no version line"
if grep -q '^OpenCL: no platform' "$RES/info.out"; then
    have_opencl=no
    grep -q '^default backend: cpu (no OpenCL device)$' "$RES/info.out" || t_why "no default backend line"
else
    have_opencl=yes
    grep -Eq '^OpenCL devices: [1-9]' "$RES/info.out" || t_why "no device count"
    grep -Eq '^  \[0\] (CPU|GPU|ACCEL|OTHER) ' "$RES/info.out" || t_why "no device line"
    grep -Eq '^selected: \[[0-9]+\] ' "$RES/info.out" || t_why "no selected line"
    grep -Eq '^default backend: opencl, device \[[0-9]+\] ' "$RES/info.out" || t_why "no default backend line"
fi
t_end
expect_ok info-backend-cpu "$BIN" info --backend cpu
grep -q '^backend: cpu (--backend cpu)$' "$RES/info-backend-cpu.out" || t_why "no 'backend: cpu' line"
grep -q '^selected:' "$RES/info-backend-cpu.out" && t_why "a device was opened"
t_end

if [ "$have_opencl" = yes ]; then
    # fp64 of the selected device: the decomposition (compress, warp) needs it.
    sel=$(sed -n 's/^selected: \[\([0-9]*\)\].*/\1/p' "$RES/info.out")
    have_fp64=$(awk -v sel="$sel" '/^  \[[0-9]+\] / { cur = substr($1, 2, length($1) - 2) }
        /fp64: yes/ && cur == sel { print "yes"; exit }' "$RES/info.out")

    # The device list goes to stdout first; only the error is checked here.
    t_begin info-bad-device
    run info-bad-device env WAVETEX_DEVICE=no-such-device-xyz "$BIN" info
    [ "$RC" = 1 ] || t_why "exit $RC, expected 1"
    grep -Eq "^wavetex: info: selecting a device \(WAVETEX_DEVICE=no-such-device-xyz\): " \
        "$RES/info-bad-device.err" || t_why "stderr: $(head -n 1 "$RES/info-bad-device.err")"
    t_end

    # WAVETEX_DEVICE matching nothing: the default backend is an error (the
    # user asked for a device), --fallback-cpu a note, --backend cpu silent.
    BADDEV="WAVETEX_DEVICE=no-such-device"
    NOTFOUND='WAVETEX_DEVICE matches no OpenCL device \(ERR_DEVICE_NOT_FOUND\): WAVETEX_DEVICE="no-such-device" matches no OpenCL device'
    for t in "dwt:gray.pfm:out.pfm:" "compress:gray.pfm:out.pfm:--keep 0.5" \
        "warp:checker.pfm:out.pfm:--homography $ID --size 8x8"; do
        cmd=${t%%:*} rest=${t#*:}
        in=${rest%%:*} rest=${rest#*:}
        out=${rest%%:*} args=${rest#*:}
        # shellcheck disable=SC2086
        expect_failure "$cmd-bad-device" 1 "$in" "$out" "^wavetex: $cmd: OpenCL backend unavailable: $NOTFOUND" \
            env "$BADDEV" "$BIN" $cmd "$in" "$out" $args
        t_begin "$cmd-bad-device-hint"
        grep -q "^Use '--backend cpu' for the C path, or '--fallback-cpu'" "$RES/$cmd-bad-device.err" ||
            t_why "no hint at --backend cpu and --fallback-cpu"
        t_end
        rm -f "$WORK/$out"
        t_begin "$cmd-bad-device-fallback"
        # shellcheck disable=SC2086
        run "$cmd-bad-device-fallback" env "$BADDEV" "$BIN" $cmd "$in" "$out" $args --fallback-cpu
        [ "$RC" = 0 ] || t_why "exit $RC, expected 0"
        grep -Eq "^wavetex: $cmd: note: OpenCL backend unavailable, using the C path \(--fallback-cpu\): $NOTFOUND" \
            "$RES/$cmd-bad-device-fallback.err" || t_why "stderr: $(head -n 1 "$RES/$cmd-bad-device-fallback.err")"
        [ "$(wc -l <"$RES/$cmd-bad-device-fallback.err")" -eq 1 ] || t_why "more than the note on stderr"
        grep -Eq '^backend: cpu(;|$)' "$RES/$cmd-bad-device-fallback.out" || t_why "no 'backend: cpu' line"
        [ -f "$WORK/$out" ] || t_why "OUT not written"
        t_end
        rm -f "$WORK/$out"
        # shellcheck disable=SC2086
        expect_ok "$cmd-bad-device-cpu" env "$BADDEV" "$BIN" $cmd "$in" "$out" $args --backend cpu
        [ -f "$WORK/$out" ] || t_why "OUT not written"
        t_end
        rm -f "$WORK/$out"
    done

    # warp's default leaves a CPU device for the C path (measured as fast on
    # the same cores); a GPU would be used. --backend opencl still uses it.
    sel=$("$BIN" info | sed -n 's/^selected: \[\([0-9]*\)\].*/\1/p')
    if [ -n "$sel" ] && "$BIN" info | grep -q "^  \[$sel\] CPU "; then
        expect_ok warp-default-cpu-device "$BIN" warp checker.pfm out.pfm --homography "$ID" --size 8x8
        grep -Eq '^backend: cpu \(default: the OpenCL device \[[0-9]+\] .* is this machine.s CPU, where the C path is as fast; --backend opencl uses it\); threads [0-9]+$' \
            "$RES/warp-default-cpu-device.out" || t_why "backend line: $(grep '^backend' "$RES/warp-default-cpu-device.out")"
        t_end
        rm -f "$WORK/out.pfm"
    fi

    # The default is OpenCL; the two backends compute the same transform.
    # Device names vary between machines: golden without them.
    rm -f "$WORK/ocl.pfm" "$WORK/back.pfm"
    expect_ok dwt-opencl-forward "$BIN" dwt rgb.pfm ocl.pfm
    grep -q '^backend: opencl, device \[' "$RES/dwt-opencl-forward.out" || t_why "no device line"
    sed 's/^backend: opencl, device .*/backend: opencl, device DEVICE/' "$RES/dwt-opencl-forward.out" \
        >"$RES/dwt-opencl-forward.tmp" && mv "$RES/dwt-opencl-forward.tmp" "$RES/dwt-opencl-forward.out"
    golden dwt-opencl-forward
    run dwt-opencl-cpu-inverse "$BIN" dwt --inverse ocl.pfm back.pfm --backend cpu
    d=$(pfm_max_diff rgb.pfm back.pfm)
    { [ "$d" != shape ] && lt "$d" 1e-5; } || t_why "OpenCL forward + CPU inverse differs: $d"
    run dwt-cpu-forward "$BIN" dwt rgb.pfm cpu.pfm --backend cpu
    # float32 on both: 1e-5 of the coefficients' scale (order 1), not of each
    d=$(pfm_max_diff cpu.pfm ocl.pfm)
    { [ "$d" != shape ] && lt "$d" 1e-5; } || t_why "OpenCL and CPU coefficients differ: $d"
    t_end
    if [ "$have_fp64" = yes ]; then
        expect_ok dwt-opencl-double "$BIN" dwt rgb.pfm ocl-d.pfm --precision double --backend opencl
        run dwt-cpu-double "$BIN" dwt rgb.pfm cpu-d.pfm --precision double --backend cpu
        d=$(pfm_max_diff cpu-d.pfm ocl-d.pfm rel)
        { [ "$d" != shape ] && lt "$d" 1e-5; } || t_why "OpenCL and CPU coefficients differ: relative $d"
        t_end

        expect_ok compress-opencl "$BIN" compress rgb.pfm recon-ocl.pfm --keep 0.2 --backend opencl
        grep -q '^backend: opencl, device \[' "$RES/compress-opencl.out" || t_why "no device line"
        run compress-cpu "$BIN" compress rgb.pfm recon-cpu.pfm --keep 0.2 --backend cpu
        d=$(pfm_max_diff recon-cpu.pfm recon-ocl.pfm rel)
        { [ "$d" != shape ] && lt "$d" 1e-5; } || t_why "OpenCL and CPU reconstructions differ: relative $d"
        t_end
    else
        skip dwt-opencl-double "the OpenCL device has no fp64"
    fi

    # The wavelet method's merge (and the decomposition) on the device: the
    # same image as on the CPU within 1e-5 relative, on a plane to the
    # horizon, a rotated minification of a mirrored texture and a clamped one.
    for t in "horizon:checker.pfm:--perspective:$HORIZON:--size 16x16" \
        "mirror:rgb.pfm:--homography:0.5,0.1,0,-0.1,0.5,0,0,0,1:--size 16x16 --wrap mirror" \
        "clamp:checker.pfm:--homography:0.375,0,0,0,0.375,0,0,0,1:--size 24x24 --wrap clamp"; do
        name=${t%%:*} rest=${t#*:}
        in=${rest%%:*} rest=${rest#*:}
        mopt=${rest%%:*} rest=${rest#*:}
        mval=${rest%%:*} args=${rest#*:}
        rm -f "$WORK/warp-ocl.pfm" "$WORK/warp-cpu.pfm"
        # shellcheck disable=SC2086
        expect_ok "warp-opencl-$name" "$BIN" warp "$in" warp-ocl.pfm "$mopt" "$mval" $args --stats --backend opencl \
            --method wavelet
        o=$RES/warp-opencl-$name.out
        grep -q '^backend: opencl, device \[' "$o" || t_why "no device line"
        grep -Eq '^  execution: [0-9]+ threads?, merge on opencl in (double|float \(compensated\))$' "$o" ||
            t_why "the merge did not run on OpenCL: $(grep '^  execution' "$o")"
        # shellcheck disable=SC2086
        run "warp-cpu-$name" "$BIN" warp "$in" warp-cpu.pfm "$mopt" "$mval" $args --backend cpu --method wavelet
        [ "$RC" = 0 ] || t_why "--backend cpu: exit $RC"
        d=$(pfm_max_diff warp-cpu.pfm warp-ocl.pfm rel)
        { [ "$d" != shape ] && lt "$d" 1e-5; } || t_why "OpenCL and CPU images differ: relative $d"
        t_end
    done

    # The interp method (the default) on the device, on the same scenes, in
    # both --interp-device modes: sample (the default: the device computes
    # the pixels whose support is wholly near, without details; the host the
    # others) against --backend cpu --max-depth 0, and merge (the host builds,
    # the device merges) against --backend cpu. The images are float: in
    # double the kernels differ from the C code by ~1e-15 relative, so the
    # pixels by at most a float rounding (6e-8); 1e-6 relative. Without fp64
    # the device works in float, good to ~1e-6 of the range (sampling;
    # tests/portability/port_interp.c): 2e-5.
    itol=1e-6
    [ "$have_fp64" = yes ] || itol=2e-5
    for t in "horizon:checker.pfm:--perspective:$HORIZON:--size 16x16" \
        "mirror:rgb.pfm:--homography:0.5,0.1,0,-0.1,0.5,0,0,0,1:--size 16x16 --wrap mirror" \
        "clamp:checker.pfm:--homography:0.375,0,0,0,0.375,0,0,0,1:--size 24x24 --wrap clamp"; do
        name=${t%%:*} rest=${t#*:}
        in=${rest%%:*} rest=${rest#*:}
        mopt=${rest%%:*} rest=${rest#*:}
        mval=${rest%%:*} args=${rest#*:}
        for mode in sample merge; do
            depth=
            [ "$mode" = sample ] && depth="--max-depth 0"
            rm -f "$WORK/warp-ocl.pfm" "$WORK/warp-cpu.pfm"
            # shellcheck disable=SC2086
            expect_ok "warp-opencl-interp-$mode-$name" "$BIN" warp "$in" warp-ocl.pfm "$mopt" "$mval" $args $depth \
                --stats --backend opencl --interp-device "$mode"
            o=$RES/warp-opencl-interp-$mode-$name.out
            grep -q '^backend: opencl, device \[' "$o" || t_why "no device line"
            grep -Eq '^output: .*, method interp,' "$o" || t_why "not the interp method"
            grep -Eq '^  execution: [0-9]+ threads?, on opencl$' "$o" ||
                t_why "the interp method did not run on OpenCL: $(grep '^  execution' "$o")"
            # shellcheck disable=SC2086
            run "warp-cpu-interp-$mode-$name" "$BIN" warp "$in" warp-cpu.pfm "$mopt" "$mval" $args $depth --backend cpu
            [ "$RC" = 0 ] || t_why "--backend cpu: exit $RC"
            d=$(pfm_max_diff warp-cpu.pfm warp-ocl.pfm rel)
            { [ "$d" != shape ] && lt "$d" "$itol"; } || t_why "OpenCL ($mode) and CPU images differ: relative $d"
            t_end
        done
    done
    expect_failure warp-interp-device-bad 2 checker.pfm out.pfm \
        "^wavetex: warp: --interp-device: invalid value 'gpu' \\(expected one of: sample, merge\\)" \
        "$BIN" warp checker.pfm out.pfm --homography $ID --interp-device gpu

    expect_ok bench-opencl "$BIN" bench dwt --size 64 --runs 2 --backend opencl
    tail -n 1 "$RES/bench-opencl.out" | grep -Eq '^median_ms=[0-9]+(\.[0-9]+)?$' || t_why "last line is not median_ms=<number>"
    grep -q '^backend: opencl, device \[' "$RES/bench-opencl.out" || t_why "no device line"
    t_end
    expect_ok bench-warp-opencl "$BIN" bench warp --method wavelet --scene horizon --size 8 --texture 32 --backend opencl
    grep -q '^backend: opencl, device \[' "$RES/bench-warp-opencl.out" || t_why "no device line"
    grep -Eq '^execution: [0-9]+ threads?, merge on opencl in ' "$RES/bench-warp-opencl.out" ||
        t_why "the merge did not run on OpenCL"
    t_end
    # The default method (interp) with --backend opencl.
    expect_ok bench-warp-interp-opencl "$BIN" bench warp --scene horizon --size 8 --texture 32 --backend opencl
    head -n 1 "$RES/bench-warp-interp-opencl.out" | grep -q '^bench warp: method interp, ' || t_why "not the interp method"
    grep -q '^backend: opencl, device \[' "$RES/bench-warp-interp-opencl.out" || t_why "no device line"
    tail -n 1 "$RES/bench-warp-interp-opencl.out" | grep -Eq '^us_per_pixel=[0-9]+(\.[0-9]+)?$' ||
        t_why "last line is not us_per_pixel=<number>"
    t_end
    expect_ok demo-opencl "$BIN" demo --size 16 --warp-size 4 --out demo-ocl
    grep -q '^backend: opencl, device \[' "$RES/demo-opencl.out" || t_why "no device line"
    [ -f "$WORK/demo-ocl/plane-wavelet.png" ] || t_why "plane-wavelet.png not written"
    t_end

    # A device that fails during the work (PoCL refuses the kernel build with a
    # bad option): exit 1 and nothing written, or with --fallback-cpu a note
    # and the CPU's result.
    if grep -q '^selected: .*(Portable Computing Language)' "$RES/info.out" && [ "$have_fp64" = yes ]; then
        BADBUILD=POCL_EXTRA_BUILD_FLAGS=-fno-such-option-xyz
        FAILED='OpenCL program build failed \(ERR_CL_BUILD\)'
        REDO='note: the OpenCL device failed, redoing the work on the C path \(--fallback-cpu\): '
        expect_failure dwt-device-fails 1 rgb.pfm out.pfm "^wavetex: dwt: forward transform of channel 0: $FAILED" \
            env "$BADBUILD" "$BIN" dwt rgb.pfm out.pfm
        rm -f "$WORK/redo.pfm"
        t_begin dwt-device-fails-fallback
        run dwt-device-fails-fallback env "$BADBUILD" "$BIN" dwt rgb.pfm redo.pfm --fallback-cpu
        [ "$RC" = 0 ] || t_why "exit $RC, expected 0"
        grep -Eq "^wavetex: dwt: $REDO$FAILED" "$RES/dwt-device-fails-fallback.err" ||
            t_why "stderr: $(head -n 1 "$RES/dwt-device-fails-fallback.err")"
        grep -q '^backend: cpu (the OpenCL device failed; --fallback-cpu)$' "$RES/dwt-device-fails-fallback.out" ||
            t_why "backend line: $(grep '^backend' "$RES/dwt-device-fails-fallback.out")"
        d=$(pfm_max_diff cpu.pfm redo.pfm)
        [ "$d" = 0 ] || t_why "differs from --backend cpu: $d"
        t_end

        expect_failure compress-device-fails 1 rgb.pfm out.pfm "^wavetex: compress: decomposing 'rgb.pfm': $FAILED" \
            env "$BADBUILD" "$BIN" compress rgb.pfm out.pfm --keep 0.2
        expect_failure warp-device-fails 1 checker.pfm out.pfm "^wavetex: warp: decomposing 'checker.pfm': $FAILED" \
            env "$BADBUILD" "$BIN" warp checker.pfm out.pfm --perspective "$HORIZON" --size 16x16 --method wavelet \
            --backend opencl
        rm -f "$WORK/redo.pfm"
        t_begin warp-device-fails-fallback
        run warp-device-fails-fallback env "$BADBUILD" "$BIN" warp checker.pfm redo.pfm \
            --perspective "$HORIZON" --size 16x16 --fallback-cpu --method wavelet --backend opencl
        [ "$RC" = 0 ] || t_why "exit $RC, expected 0"
        grep -Eq "^wavetex: warp: $REDO$FAILED" "$RES/warp-device-fails-fallback.err" ||
            t_why "stderr: $(head -n 1 "$RES/warp-device-fails-fallback.err")"
        grep -Eq '^backend: cpu \(the OpenCL device failed; --fallback-cpu\); threads [0-9]+$' \
            "$RES/warp-device-fails-fallback.out" || t_why "backend line: $(grep '^backend' "$RES/warp-device-fails-fallback.out")"
        run warp-device-fails-cpu "$BIN" warp checker.pfm whole-wavelet.pfm --perspective "$HORIZON" \
            --size 16x16 --backend cpu --method wavelet
        d=$(pfm_max_diff whole-wavelet.pfm redo.pfm)
        [ "$d" = 0 ] || t_why "differs from --backend cpu: $d"
        t_end

        # The merge alone failing: with --levels 0 the decomposition does no
        # device work and the merge's build comes first.
        # (warp leaves a CPU device for the C path unless --backend opencl.)
        ODDWARP="--homography 0.5,0.1,0,-0.1,0.5,0,0,0,1 --size 8x8 --levels 0 --method wavelet --backend opencl"
        # shellcheck disable=SC2086
        expect_failure warp-merge-fails 1 odd.pfm out.pfm "^wavetex: warp: warping \(wavelet method\): $FAILED" \
            env "$BADBUILD" "$BIN" warp odd.pfm out.pfm $ODDWARP
        rm -f "$WORK/redo.pfm" "$WORK/odd-cpu.pfm"
        t_begin warp-merge-fails-fallback
        # shellcheck disable=SC2086
        run warp-merge-fails-fallback env "$BADBUILD" "$BIN" warp odd.pfm redo.pfm $ODDWARP --fallback-cpu --stats
        [ "$RC" = 0 ] || t_why "exit $RC, expected 0"
        grep -Eq "^wavetex: warp: $REDO$FAILED" "$RES/warp-merge-fails-fallback.err" ||
            t_why "stderr: $(head -n 1 "$RES/warp-merge-fails-fallback.err")"
        grep -q '^  execution: .*, merge on cpu in double$' "$RES/warp-merge-fails-fallback.out" ||
            t_why "the merge was not redone on the CPU"
        # shellcheck disable=SC2086
        run warp-merge-cpu "$BIN" warp odd.pfm odd-cpu.pfm ${ODDWARP% --backend opencl} --backend cpu
        d=$(pfm_max_diff odd-cpu.pfm redo.pfm)
        [ "$d" = 0 ] || t_why "differs from --backend cpu: $d"
        t_end
    else
        skip device-fails "needs a PoCL device with fp64 (a bad POCL_EXTRA_BUILD_FLAGS fails its builds)"
    fi
else
    skip backend-opencl "no OpenCL device"
fi

echo "cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
