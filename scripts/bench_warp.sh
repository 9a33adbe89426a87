#!/bin/sh
# Cost of the resampler against the size of the footprint: `wavetex bench warp`
# for the wavelet method and the direct ground truth (the texel-centre sum) on
# the built-in checkerboard texture (periodic), gaussian prefilter (sigma 0.5,
# radius 2), on the C path and one thread (per-pixel cost, not throughput;
# scripts/bench_pipeline.sh measures threads and the OpenCL merge).
#
# Usage: sh scripts/bench_warp.sh build/wavetex       (also run by make bench)
# Environment:
#   BENCH_WARP_TEXTURE  texture side (default 256)
#   BENCH_WARP_SIZE     output side of the wavelet runs and of the cheap direct
#                       runs (default 32)
#   BENCH_WARP_LIMIT    seconds: a direct run whose estimated time is larger
#                       is skipped and marked so in the table (default 60)
#
# Scenes:
#   minify S   uniform minification by S = 1, 3, 10, 30, 100, 300, 1000: an
#              output pixel covers S^2 texels. Run with --horizon-periods 1e9
#              so that no pixel is averaged by the horizon rule: every pixel
#              integrates its whole footprint (at S = 1000 a pixel covers 15
#              periods of a 256 texture).
#   horizon    a plane receding to a horizon a quarter of the way down, 1 texel
#              per pixel at the bottom row, the library's horizon rule.
# The direct method costs in proportion to S^2, so its output shrinks as S
# grows (at most 16x16 at S = 100, 8x8 from S = 300); its us/pixel does not
# depend on the pixel count. The estimate for a direct run is the last direct us/pixel times
# the growth of the footprint. One timed wt_warp call per cell (the texture
# decomposition is not timed); wall clock (CLOCK_MONOTONIC).
set -u

if [ $# -ne 1 ]; then
    echo "usage: sh scripts/bench_warp.sh path/to/wavetex" >&2
    exit 2
fi
BIN=$1
TEXTURE=${BENCH_WARP_TEXTURE:-256}
SIZE=${BENCH_WARP_SIZE:-32}
LIMIT=${BENCH_WARP_LIMIT:-60}
SCALES="1 3 10 30 100 300 1000"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/wavetex-bench-warp.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT
trap 'exit 130' INT TERM

echo "bench warp: texture ${TEXTURE}x${TEXTURE} checkerboard, gaussian sigma 0.5 radius 2;" \
    "$(nproc 2>/dev/null || echo '?') CPUs;" \
    "$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo 2>/dev/null | head -n 1)"

# run METHOD SCENE S N [ARGS...]: one bench; prints "us counts" or "failed".
run() {
    _log=$TMP/$1-$2-$3.log
    _m=$1 _scene=$2 _s=$3 _n=$4
    shift 4
    if "$BIN" bench warp --backend cpu --threads 1 --method "$_m" --scene "$_scene" \
        --scale "$_s" --size "$_n" \
        --texture "$TEXTURE" "$@" >"$_log" 2>&1; then
        _us=$(tail -n 1 "$_log" | sed -n 's/^us_per_pixel=//p')
        if [ "$_m" = wavelet ]; then
            _c=$(sed -n 's/^filter coefficients per pixel: mean \([0-9.]*\),.*/\1/p' "$_log")
        else
            _c=$(sed -n 's/^texels per pixel: mean \([0-9.]*\),.*/\1/p' "$_log")
        fi
        echo "${_us:-?} ${_c:-?}"
    else
        echo "failed: $(grep '^wavetex' "$_log" | head -n 1)" >&2
        echo "failed -"
    fi
}

# Results: one line per cell "scene S method out us count".
: >"$TMP/results"
last_us= last_s=
for s in $SCALES; do
    r=$(run wavelet minify "$s" "$SIZE" --horizon-periods 1e9)
    echo "minify $s wavelet ${SIZE}x${SIZE} $r" >>"$TMP/results"
    echo "minify S=$s wavelet ${SIZE}x${SIZE}: $r"

    n=$SIZE
    if [ "$s" -ge 300 ] && [ "$n" -gt 8 ]; then
        n=8
    elif [ "$s" -ge 100 ] && [ "$n" -gt 16 ]; then
        n=16
    fi
    skip=
    if [ -n "$last_us" ]; then
        est=$(awk -v us="$last_us" -v s0="$last_s" -v s="$s" -v n="$n" \
            'BEGIN { printf "%.0f", us * (s / s0) ^ 2 * n * n / 1e6 }')
        if [ "$est" -gt "$LIMIT" ]; then
            skip="skipped(~${est}s>${LIMIT}s)"
        fi
    fi
    if [ -n "$skip" ]; then
        echo "minify $s direct ${n}x${n} $skip -" >>"$TMP/results"
        echo "minify S=$s direct: $skip, estimated above ${LIMIT} s"
    else
        r=$(run direct minify "$s" "$n" --horizon-periods 1e9)
        echo "minify $s direct ${n}x${n} $r" >>"$TMP/results"
        echo "minify S=$s direct ${n}x${n}: $r"
        case ${r%% *} in
        failed) ;;
        *) last_us=${r%% *} last_s=$s ;;
        esac
    fi
done
for m in wavelet direct; do
    r=$(run $m horizon 1 "$SIZE")
    echo "horizon 1 $m ${SIZE}x${SIZE} $r" >>"$TMP/results"
    echo "horizon $m ${SIZE}x${SIZE}: $r"
done

# ---- table
awk '
{
    key = $1 " " $2
    if (!(key in seen)) { seen[key] = 1; order[++rows] = key }
    out[key, $3] = $4; us[key, $3] = $5; cnt[key, $3] = $6
}
END {
    printf "\n%-8s %6s %12s | %-34s | %s\n", "scene", "S", "texels/px", \
        "wavelet us/px (out, coefs/px)", "direct us/px (out, texels/px)"
    for (i = 1; i <= rows; i++) {
        split(order[i], k, " ")
        area = k[1] == "minify" ? sprintf("%.0f", k[2] * k[2]) : "varies"
        for (j = 1; j <= 2; j++) {
            m = j == 1 ? "wavelet" : "direct"
            c = us[order[i], m]
            if (c ~ /^[0-9.]+$/) cell[j] = sprintf("%11.3f (%s, %s)", c, out[order[i], m], cnt[order[i], m])
            else cell[j] = sprintf("%11s (%s)", c, out[order[i], m])
        }
        printf "%-8s %6s %12s | %-34s | %s\n", k[1], k[1] == "minify" ? k[2] : "-", area, cell[1], cell[2]
        if (k[1] == "minify" && us[order[i], "wavelet"] ~ /^[0-9.]+$/) {
            v = us[order[i], "wavelet"] + 0
            if (n == 0 || v > max) { max = v; smax = k[2] }
            if (n == 0 || v < min) { min = v; smin = k[2] }
            n++
        }
    }
    if (n > 0 && min > 0)
        printf "\nratio wavelet(max)/wavelet(min) over minify: %.2f (max at S=%s, min at S=%s)\n", \
            max / min, smax, smin
    else
        printf "\nratio wavelet(max)/wavelet(min) over minify: n/a\n"
}' "$TMP/results"
