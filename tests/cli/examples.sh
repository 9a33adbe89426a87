#!/bin/sh
# Runs every example the documentation shows, so none can drift from the
# tool: each ```sh block of README.md and docs/*.md (a block is one script,
# run with sh -e) and each command under "Examples" in a command's --help.
# They run in a scratch directory that holds the inputs the examples name:
#   photo.png    512 x 512 RGB, 8-bit sRGB: the scene of `wavetex demo`
#   tex.png      the same picture; tex.exr the same as half-float EXR
#   sprite.png   128 x 128 RGBA, 8-bit: a red disc and a blue bar on a fully
#                transparent green ground (unassociated, as PNG stores it)
#   checker.pfm  128 x 128 RGB float: 16 x 16 texel squares
# Each must exit 0 within its time limit (EXAMPLE_TIMEOUT, default 300 s)
# and write every image file it names that was not there before. Prints
# PASS/FAIL lines with each example's wall time and last `examples: N
# passed, M failed`.
# EXAMPLES_PHOTO=FILE: photo.png is FILE instead (scripts/recipes.sh gives
# a photograph); EXAMPLES_KEEP=DIR: the scratch directory is copied to DIR
# at the end (the recipes' pictures).
#
# Usage: sh tests/cli/examples.sh build/wavetex
set -u

if [ $# -ne 1 ]; then
    echo "usage: sh tests/cli/examples.sh path/to/wavetex" >&2
    exit 2
fi
BIN=$1
case $BIN in
/*) ;;
*) BIN=$(pwd)/$BIN ;;
esac
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
TMP=$(mktemp -d "${TMPDIR:-/tmp}/wavetex-examples.XXXXXX") || exit 2
trap 'rm -rf "$TMP"' EXIT
trap 'exit 130' INT TERM
LIMIT=${EXAMPLE_TIMEOUT:-300}
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
WORK=$TMP/work
BINDIR=$TMP/bin
mkdir -p "$WORK" "$BINDIR"
# The examples say `wavetex`: this build's, first on the PATH.
ln -s "$BIN" "$BINDIR/wavetex"
PATH=$BINDIR:$PATH
export PATH

# ---- the inputs
"$BIN" demo --size 512 --warp-size 0 --out "$TMP/demo" --backend cpu >/dev/null ||
    { echo "examples: wavetex demo failed" >&2; exit 1; }
cp "${EXAMPLES_PHOTO:-$TMP/demo/original.png}" "$WORK/photo.png"
cp "$TMP/demo/original.png" "$WORK/tex.png"
oiiotool "$WORK/photo.png" -d half -o "$WORK/tex.exr" >/dev/null 2>&1 ||
    { echo "examples: oiiotool could not write tex.exr" >&2; exit 1; }
"$PY" - "$WORK" <<'EOF'
import math, struct, sys, zlib
work = sys.argv[1]
def png(path, w, h, ctype, rows):
    raw = b"".join(b"\0" + bytes(r) for r in rows)
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    open(path, "wb").write(b"\x89PNG\r\n\x1a\n" +
                           chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, ctype, 0, 0, 0)) +
                           chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
n = 128
rows = []
for y in range(n):
    r = []
    for x in range(n):
        if math.hypot(x + 0.5 - 48, y + 0.5 - 64) < 32:
            r += (230, 20, 20, 255)
        elif 88 <= x < 104 and 24 <= y < 104:
            r += (20, 40, 230, 255)
        else:
            r += (0, 255, 0, 0)
    rows.append(r)
png(work + "/sprite.png", n, n, 6, rows)
vals = []
for y in range(n):
    for x in range(n):
        c = ((x // 16) + (y // 16)) % 2
        vals += [0.9, 0.8, 0.2] if c else [0.1, 0.2, 0.6]
open(work + "/checker.pfm", "wb").write(b"PF\n%d %d\n-1.0\n" % (n, n) +
                                       struct.pack("<%df" % len(vals), *vals))
EOF

# ---- the examples: each ```sh block one script, each --help example one
# line, as $TMP/ex/N.sh with its source in $TMP/ex/N.src
mkdir -p "$TMP/ex"
n=0
for f in "$ROOT"/README.md "$ROOT"/docs/*.md; do
    n=$(awk -v src="${f#"$ROOT"/}" -v dir="$TMP/ex" -v n="$n" '
        /^```/ {
            if (inb) { inb = 0; close(out) }
            else if ($0 ~ /^```sh *$/) { inb = 1; n++; out = dir "/" n ".sh"
                print src " line " NR + 1 > (dir "/" n ".src"); close(dir "/" n ".src") }
            next
        }
        inb { print > out }
        END { print n }' "$f")
done
for cmd in info dwt compress warp bench demo; do
    n=$("$BIN" "$cmd" --help | awk -v src="wavetex $cmd --help" -v dir="$TMP/ex" -v n="$n" '
        /^Examples[: (]/ { inex = 1; next }
        inex && /^[^ ]/ { inex = 0 }
        inex && /^  wavetex / {
            n++; line = $0; sub(/^  /, "", line)
            print line > (dir "/" n ".sh"); close(dir "/" n ".sh")
            print src > (dir "/" n ".src"); close(dir "/" n ".src")
        }
        END { print n }')
done

pass=0
fail=0
if [ "$n" -eq 0 ]; then
    echo "FAIL examples: none found (the docs' \`\`\`sh blocks and the --help Examples: sections)"
    exit 1
fi
i=0
while [ "$i" -lt "$n" ]; do
    i=$((i + 1))
    src=$(cat "$TMP/ex/$i.src")
    what=$(grep -v '^[[:space:]]*#' "$TMP/ex/$i.sh" | grep -m 1 . | cut -c 1-100)
    before=$(ls "$WORK")
    t0=$(date +%s.%N)
    (cd "$WORK" && timeout "$LIMIT" sh -e "$TMP/ex/$i.sh") >"$TMP/out.$i" 2>"$TMP/err.$i"
    rc=$?
    secs=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
    bad=
    [ "$rc" = 0 ] || bad="exit $rc"
    # Every image file the example names that was not there before must
    # have been written.
    for o in $(tr -s " \t'\"\\\\" '\n' <"$TMP/ex/$i.sh" | grep -E '^[A-Za-z0-9_./-]+\.(png|exr|pfm|tif|jpg)$' | sort -u); do
        if ! printf '%s\n' "$before" | grep -qx "$o" && [ ! -s "$WORK/$o" ] && [ -z "$bad" ]; then
            bad="$o was not written"
        fi
    done
    if [ -z "$bad" ]; then
        pass=$((pass + 1))
        echo "PASS example $i ($src, $secs s): $what"
    else
        fail=$((fail + 1))
        echo "FAIL example $i ($src): $bad: $what"
        sed -n '1,6s/^/    /p' "$TMP/err.$i"
    fi
done
if [ -n "${EXAMPLES_KEEP:-}" ]; then
    mkdir -p "$EXAMPLES_KEEP" && cp -R "$WORK"/. "$EXAMPLES_KEEP"/
fi
echo "examples: $pass passed, $fail failed"
[ "$fail" = 0 ]
