#!/bin/sh
# Benchmarks the full forward 2-D D6 decomposition of wavetex against
# PyWavelets' wavedec2(x, 'db3', mode='periodization').
#
# Usage: sh scripts/bench.sh build/wavetex       (make bench)
# Environment: BENCH_SIZE (default 2048), BENCH_RUNS (default 7); BENCH_WARP=0
# skips the resampling benchmark that follows (scripts/bench_warp.sh),
# BENCH_PIPELINE=0 the OpenCL merge benchmark after it (scripts/bench_pipeline.sh).
#
# wavetex: `wavetex bench dwt --size N --backend B --precision P`: one warm-up
# run, then the median of BENCH_RUNS timed in-place transforms with the most
# levels the size allows (host to host for OpenCL).
# PyWavelets (/usr/bin/python3, when numpy and pywt import): one warm-up, then
# the median of BENCH_RUNS wavedec2 calls on an N x N float32 and float64 array,
# at our level count and at pywt's default (dwt_max_level), reported apart.
# pywt's time excludes coeffs_to_array (it returns a list of arrays), which
# favours pywt. Ratios are pywt / wavetex: above 1 means wavetex is faster.
set -u

if [ $# -ne 1 ]; then
    echo "usage: sh scripts/bench.sh path/to/wavetex" >&2
    exit 2
fi
BIN=$1
SIZE=${BENCH_SIZE:-2048}
RUNS=${BENCH_RUNS:-7}
PY=/usr/bin/python3
TMP=$(mktemp -d "${TMPDIR:-/tmp}/wavetex-bench.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT
trap 'exit 130' INT TERM

echo "bench: size ${SIZE}x${SIZE}, ${RUNS} timed runs each; $(nproc 2>/dev/null || echo '?') CPUs;" \
    "$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo 2>/dev/null | head -n 1)"

# ours NAME BACKEND PRECISION: runs the CLI benchmark; records NAME's median in $TMP/results.
LEVELS=
ours() {
    _name=$1
    if "$BIN" bench dwt --size "$SIZE" --runs "$RUNS" --backend "$2" --precision "$3" \
        >"$TMP/$_name.log" 2>&1; then
        _median=$(tail -n 1 "$TMP/$_name.log" | sed -n 's/^median_ms=//p')
        _levels=$(sed -n 's/^bench dwt: .*, \([0-9]*\) levels\{0,1\} (max.*/\1/p' "$TMP/$_name.log")
        [ -n "$_levels" ] && LEVELS=$_levels
        _dev=$(sed -n 's/^backend: //p' "$TMP/$_name.log")
        echo "$_name: $_dev, median $_median ms"
        echo "$_name $_median" >>"$TMP/results"
    else
        echo "$_name: failed: $(grep '^wavetex' "$TMP/$_name.log" | head -n 1)"
        echo "$_name n/a" >>"$TMP/results"
    fi
}

: >"$TMP/results"
ours wavetex-cpu-float cpu float
ours wavetex-cpu-double cpu double
ours wavetex-opencl-float opencl float
ours wavetex-opencl-double opencl double

if [ -z "$LEVELS" ]; then
    echo "bench: the wavetex benchmark did not run" >&2
    exit 1
fi

if [ -x "$PY" ] && "$PY" -c 'import numpy, pywt' >/dev/null 2>&1; then
    "$PY" - "$SIZE" "$RUNS" "$LEVELS" >>"$TMP/results" <<'EOF'
import statistics, sys, time, warnings
import numpy as np
import pywt
size, runs, levels = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
default = pywt.dwt_max_level(size, pywt.Wavelet("db3").dec_len)
x64 = np.random.default_rng(12345).random((size, size))
for dtype in ("float32", "float64"):
    x = x64.astype(dtype)
    for name, level in (("ours", levels), ("default", default)):
        times = []
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "level too high" at our level count
            for r in range(runs + 1):
                t0 = time.perf_counter()
                pywt.wavedec2(x, "db3", mode="periodization", level=level)
                t1 = time.perf_counter()
                if r > 0:  # the first call is the warm-up
                    times.append((t1 - t0) * 1e3)
        print("pywt-%s-L%s-%s %.3f" % (dtype, level, name, statistics.median(times)))
EOF
    echo "pywt $("$PY" -c 'import pywt; print(pywt.__version__)'), numpy $("$PY" -c 'import numpy; print(numpy.__version__)')"
else
    echo "bench: PyWavelets cannot be imported by $PY; no comparison"
fi

# ---- table
awk -v levels="$LEVELS" '
{ name[NR] = $1; ms[NR] = $2; idx[$1] = NR }
END {
    printf "\n%-34s %12s\n", "case (levels " levels " unless noted)", "median ms"
    for (i = 1; i <= NR; i++) printf "%-34s %12s\n", name[i], ms[i]
    printf "\nratio pywt / wavetex (> 1: wavetex faster; goal >= 4):\n"
    for (i = 1; i <= NR; i++) {
        if (name[i] !~ /^pywt-/) continue
        prec = (name[i] ~ /float32/) ? "float" : "double"
        for (j = 1; j <= NR; j++) {
            if (name[j] !~ /^wavetex-/ || name[j] !~ ("-" prec "$")) continue
            if (ms[j] == "n/a" || ms[j] + 0 <= 0) r = "n/a"; else r = sprintf("%.2f", ms[i] / ms[j])
            printf "  %-30s / %-22s %8s\n", name[i], name[j], r
        }
    }
}' "$TMP/results"

# ---- resampling cost against the footprint (scripts/bench_warp.sh)
if [ "${BENCH_WARP:-1}" != 0 ]; then
    echo
    sh "$(dirname "$0")/bench_warp.sh" "$BIN"
fi

# ---- the OpenCL merge and the pipelined host (scripts/bench_pipeline.sh)
if [ "${BENCH_PIPELINE:-1}" != 0 ]; then
    echo
    sh "$(dirname "$0")/bench_pipeline.sh" "$BIN"
fi
