#!/bin/sh
# The OpenCL merge and the pipelined host against the C path: a warp of the
# checkerboard plane of docs/performance.md (128 x 128 RGB, 8-texel squares,
# periodic) scaled to an N x N output, gaussian prefilter (sigma 0.5,
# radius 2), the wavelet method. Three runs of `wavetex warp --stats`:
#   cpu-1     the C path on one thread (the baseline)
#   cpu-all   the C path on every core
#   opencl    filters built on every core while the device merges the
#             previous tile (double accumulation where the device has fp64)
#   opencl-float  the same with float accumulation (Kahan-compensated)
# and a table of the time split (filter build and C merge are summed over
# threads; the device merge is the kernel time from profiling events) with
# the ratios the issue asks for. The images of the three runs are compared.
#
# Usage: sh scripts/bench_pipeline.sh build/wavetex     (also run by make bench)
# Environment:
#   BENCH_PIPELINE_SIZE  output side (default 1024)
#   BENCH_PIPELINE_TOL   --tol of the runs (default 1e-2; 1e-3, the library's
#                        default, costs about 3x more per pixel)
#   BENCH_PIPELINE_SKIP_SINGLE=1  skip the one-thread run (the longest)
set -u

if [ $# -ne 1 ]; then
    echo "usage: sh scripts/bench_pipeline.sh path/to/wavetex" >&2
    exit 2
fi
BIN=$1
N=${BENCH_PIPELINE_SIZE:-1024}
TOL=${BENCH_PIPELINE_TOL:-1e-2}
PY=${PYTHON:-/usr/bin/python3}
TMP=$(mktemp -d "${TMPDIR:-/tmp}/wavetex-bench-pipeline.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT
trap 'exit 130' INT TERM

"$PY" - "$TMP/checker.pfm" <<'EOF' || exit 1
import sys
import numpy as np
n = 128
y, x = np.indices((n, n))
c = ((y // 8 + x // 8) % 2).astype(np.float32)
img = np.stack([c * 0.8 + 0.1, c * 0.5 + 0.25, 1 - c * 0.7], -1).astype('<f4')
open(sys.argv[1], 'wb').write(b'PF\n128 128\n-1.0\n' + img[::-1].tobytes())
EOF

# The plane of docs/performance.md (64 x 64 there), every output point x N/64.
PERSP=$(awk -v n="$N" 'BEGIN { s = n / 64;
    printf "0,0 %g,%g  128,0 %g,%g  128,128 %g,%g  0,128 0,%g",
           24 * s, 30 * s, 40 * s, 30 * s, 64 * s, 64 * s, 64 * s }')

echo "bench pipeline: ${N}x${N} warp of a 128x128 checkerboard plane, tol $TOL;" \
    "$(nproc 2>/dev/null || echo '?') CPUs;" \
    "$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo 2>/dev/null | head -n 1)"
echo "perspective: $PERSP"

# run NAME ARGS...: one warp; its --stats output in $TMP/NAME.log
run() {
    _name=$1
    shift
    echo "running $_name ..." >&2
    if ! "$BIN" warp "$TMP/checker.pfm" "$TMP/$_name.pfm" --method wavelet --size "${N}x${N}" --tol "$TOL" \
        --perspective "$PERSP" --stats "$@" >"$TMP/$_name.log" 2>&1; then
        echo "bench pipeline: $_name failed:" >&2
        cat "$TMP/$_name.log" >&2
        return 1
    fi
}

# field NAME SED-EXPR: a number from the run's log
field() {
    sed -n "$2" "$TMP/$1.log" | head -n 1
}

status=0
if [ "${BENCH_PIPELINE_SKIP_SINGLE:-0}" != 1 ]; then
    run cpu-1 --backend cpu --threads 1 || status=1
fi
run cpu-all --backend cpu --threads 0 || status=1
run opencl --backend opencl --threads 0 || status=1
run opencl-float --backend opencl --threads 0 --merge-precision float || status=1
[ "$status" -eq 0 ] || exit 1

grep -h '^backend:' "$TMP/opencl.log"
printf '\n| run | threads | total ms | filter build ms | merge ms | packing ms | transfers ms |\n'
printf '|---|---:|---:|---:|---:|---:|---:|\n'
for r in cpu-1 cpu-all opencl opencl-float; do
    [ -f "$TMP/$r.log" ] || continue
    total=$(field "$r" 's/^  time: .* total \([0-9.]*\) ms.*/\1/p')
    build=$(field "$r" 's/^  time: filter build \([0-9.]*\) ms.*/\1/p')
    merge=$(field "$r" 's/^  time: .* merge \([0-9.]*\) ms.*/\1/p')
    pack=$(field "$r" 's/^  time on OpenCL: packing \([0-9.]*\) ms.*/\1/p')
    xfer=$(field "$r" 's/^  time on OpenCL: .* transfers \([0-9.]*\) ms.*/\1/p')
    thr=$(field "$r" 's/^  execution: \([0-9]*\) thread.*/\1/p')
    printf '| %s | %s | %s | %s | %s | %s | %s |\n' "$r" "${thr:-?}" "${total:-?}" \
        "${build:-?}" "${merge:-?}" "${pack:--}" "${xfer:--}"
    eval "total_$(echo "$r" | tr - _)=\${total:-0} merge_$(echo "$r" | tr - _)=\${merge:-0}"
done
echo
# Ratios: the device merge (kernel time) against the C merge summed over
# threads (= its one-thread time); end to end against one thread.
awk -v t1="${total_cpu_1:-0}" -v ta="$total_cpu_all" -v to="$total_opencl" \
    -v m1="${merge_cpu_1:-0}" -v ma="$merge_cpu_all" -v mo="$merge_opencl" \
    -v mf="$merge_opencl_float" 'BEGIN {
    mc = m1 > 0 ? m1 : ma;
    printf "merge: C %.1f ms (one-thread time), OpenCL kernel %.1f ms: OpenCL/C speed %.2fx (goal >= 1)\n",
           mc, mo, (mo > 0 ? mc / mo : 0);
    printf "merge kernel: double accumulation %.1f ms, float (compensated) %.1f ms\n", mo, mf;
    if (t1 > 0) {
        printf "end to end against one thread: cpu-all %.2fx, opencl %.2fx (goal >= 1.8)\n",
               (ta > 0 ? t1 / ta : 0), (to > 0 ? t1 / to : 0);
    }
}'
"$PY" - "$TMP" <<'EOF'
import sys, os
import numpy as np
def read(path):
    with open(path, 'rb') as f:
        kind = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        ch = 3 if kind == b'PF' else 1
        data = np.frombuffer(f.read(), dtype='<f4' if scale < 0 else '>f4')
    return data.reshape(h, w, ch).astype(np.float64)
d = sys.argv[1]
ref = read(os.path.join(d, 'opencl.pfm'))
for r in ('cpu-1', 'cpu-all', 'opencl-float'):
    p = os.path.join(d, r + '.pfm')
    if os.path.exists(p):
        diff = np.abs(read(p) - ref).max()
        print("image %s against opencl: max abs difference %.3g%s" %
              (r, diff, " (identical)" if diff == 0 else ""))
sys.stdout.flush()
EOF
