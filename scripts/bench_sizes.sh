#!/bin/sh
# Cost per output pixel against the texture's size: a photograph cut to
# 512 x 512, to 451 x 300 (an odd width, as cameras and crops give) and to
# 509 x 307 (both prime), each warped with the same minification by 8 onto
# 32 x 32 pixels, so every pixel has the same footprint. interp's pyramid
# takes any size, and so does the wavelet method's decomposition (a level
# of an odd side keeps its length: docs/math.md, section 6).
#
# Usage: sh scripts/bench_sizes.sh build/wavetex      (make bench-sizes)
# Environment: SIZES_RUNS (default 3): the median of that many runs.
# The photograph: astronaut.png of scikit-image's sample data
# (scripts/fetch_photo.sh); without network, the built-in demo scene.
# Prints a row per size and method: coefficients per pixel (mean), the
# per-pixel work (filter build and merge, summed over threads, from
# --stats), the warp's wall time per pixel (which also holds the texture's
# pyramid or decomposition, built once per warp), and the ratios to the
# 512 x 512 row.
set -u

if [ $# -ne 1 ]; then
    echo "usage: sh scripts/bench_sizes.sh path/to/wavetex" >&2
    exit 2
fi
BIN=$1
RUNS=${SIZES_RUNS:-3}
TMP=$(mktemp -d "${TMPDIR:-/tmp}/wavetex-sizes.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT
trap 'exit 130' INT TERM

if sh "$(dirname "$0")/fetch_photo.sh" "$TMP"; then
    src=$TMP/astronaut.png
    label="astronaut.png (scikit-image)"
else
    "$BIN" demo --size 512 --warp-size 0 --out "$TMP/demo" --backend cpu >/dev/null || exit 1
    src=$TMP/demo/original.png
    label="the demo scene (astronaut.png could not be fetched)"
fi
echo "bench sizes: $label, minified 8x onto 32x32, median of $RUNS runs, --backend cpu"
printf '%-9s %-8s %9s %12s %14s %13s  %s\n' size method D6-levels coefs/pixel "work us/pixel" "wall us/pixel" "ratios to 512x512 (coefs, work, wall)"
for method in interp wavelet; do
    base_c=
    base_t=
    base_w=
    for size in 512x512 451x300 509x307; do
        convert "$src" -crop "$size+0+0" +repage "$TMP/in.png" || exit 1
        times=
        works=
        for r in $(seq "$RUNS"); do
            "$BIN" warp "$TMP/in.png" "$TMP/out.pfm" --method $method --backend cpu \
                --homography 0.125,0,0,0,0.125,0,0,0,1 --size 32x32 --stats \
                >"$TMP/run.txt" 2>"$TMP/run.err" || { cat "$TMP/run.err" >&2; exit 1; }
            times="$times $(sed -n "s/^time $method: \([0-9.]*\) ms$/\1/p" "$TMP/run.txt")"
            works="$works $(sed -n 's/^  time: filter build \([0-9.]*\) ms, merge \([0-9.]*\) ms,.*/\1 \2/p' "$TMP/run.txt" | awk '{ print $1 + $2 }')"
        done
        ms=$(echo "$times" | tr ' ' '\n' | sed '/^$/d' | sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')
        wms=$(echo "$works" | tr ' ' '\n' | sed '/^$/d' | sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')
        coefs=$(sed -n 's/^  filter coefficients per pixel: mean \([0-9.]*\),.*/\1/p' "$TMP/run.txt")
        levels=$(sed -n 's/^input: .*; levels \([0-9]*\), .*/\1/p' "$TMP/run.txt")
        us=$(awk -v m="$ms" 'BEGIN { printf "%.2f", m * 1000 / 1024 }')
        wus=$(awk -v m="$wms" 'BEGIN { printf "%.2f", m * 1000 / 1024 }')
        [ -z "$base_c" ] && base_c=$coefs && base_t=$us && base_w=$wus
        printf '%-9s %-8s %9s %12s %14s %13s  %.2fx, %.2fx, %.2fx\n' "$size" $method "$levels" "$coefs" "$wus" "$us" \
            "$(awk -v a="$coefs" -v b="$base_c" 'BEGIN { print a / b }')" \
            "$(awk -v a="$wus" -v b="$base_w" 'BEGIN { print a / b }')" \
            "$(awk -v a="$us" -v b="$base_t" 'BEGIN { print a / b }')"
    done
done
