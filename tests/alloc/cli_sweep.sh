#!/bin/sh
# The CLI's allocation-failure sweep (docs/reliability.md): for each command
# below, every allocation of the whole process (the tool, the library and
# libc: stdio, fopen) is made to fail in turn, the Nth for N = 1 .. the
# count of a run without failures, by the LD_PRELOAD shim fail_alloc.so.
# Each run must
#   - exit 0 with OUT the image of the run without failures, or exit 1
#     with a message on stderr (never a signal, never the usage status 2);
#   - on exit 1, leave OUT as it was: absent where it was absent, the old
#     bytes where a file was there (every other run starts with one);
#   - leave no temporary file.
# Usage: sh tests/alloc/cli_sweep.sh path/to/wavetex path/to/fail_alloc.so
set -u
if [ $# -ne 2 ]; then
    echo "usage: sh tests/alloc/cli_sweep.sh path/to/wavetex path/to/fail_alloc.so" >&2
    exit 2
fi
case $1 in /*) BIN=$1 ;; *) BIN=$(pwd)/$1 ;; esac
case $2 in /*) SHIM=$2 ;; *) SHIM=$(pwd)/$2 ;; esac
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=$(mktemp -d "${TMPDIR:-/tmp}/wavetex-cli-sweep.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT
trap 'exit 130' INT TERM
cd "$WORK" || exit 1
python3 "$HERE/../extremes/fixtures.py" "$WORK" || { echo "cli-sweep: no fixtures" >&2; exit 1; }

# PFM in and out (the tool's own reader and writer), the C path, one
# thread: every run of a command makes the same allocations. The first
# runs the work bound's pilot (a child process, whose own allocations are
# not counted: a failure there leaves the warp unbounded, which the warp's
# result checks); the others skip it (--force) to keep the sweep short.
COMMANDS="warp tex.pfm out.pfm --scale 0.25 --size 8x8 --backend cpu --threads 1
warp tex.pfm out.pfm --rotate 20 --scale 0.3 --size 6x6 --method wavelet --wrap clamp --backend cpu --threads 1 --stats --force
warp gray.pfm out.pfm --perspective 0,0,0,2,48,0,8,2,48,32,8,8,0,32,0,8 --size 8x8 --method direct-d6 --compare direct --backend cpu --threads 1 --force
warp tex.pfm out.pfm --scale 0.2 --size 6x6 --method ewa --backend cpu --threads 1 --force
dwt gray.pfm out.pfm --backend cpu
compress tex.pfm out.pfm --keep 0.2 --backend cpu"

fail=0 runs=0 total=0
old() { printf 'the old OUT\n' >out.pfm; }
while IFS= read -r cmd; do
    rm -f out.pfm count
    # shellcheck disable=SC2086
    WT_ALLOC_COUNT=count LD_PRELOAD=$SHIM "$BIN" $cmd >/dev/null 2>err || {
        echo "FAIL $cmd: exit $? without failures: $(head -n 1 err)"
        fail=$((fail + 1))
        continue
    }
    mv out.pfm ref.pfm
    n=$(cat count)
    total=$((total + n))
    i=1
    while [ "$i" -le "$n" ]; do
        rm -f out.pfm
        [ $((i % 2)) = 0 ] && old
        # shellcheck disable=SC2086
        WT_ALLOC_FAIL=$i LD_PRELOAD=$SHIM "$BIN" $cmd >out.txt 2>err
        rc=$?
        why=
        case $rc in
        0) cmp -s out.pfm ref.pfm || why="exit 0 but OUT is not the image of the run without failures" ;;
        1) [ -s err ] || why="exit 1 with nothing on stderr"
           if [ $((i % 2)) = 0 ]; then
               [ "$(cat out.pfm 2>/dev/null)" = "the old OUT" ] || why="exit 1 but OUT was changed"
           else
               [ ! -e out.pfm ] || why="exit 1 but OUT was written"
           fi ;;
        *) why="exit $rc: $(head -n 1 err)" ;;
        esac
        for f in .wavetex-* *.tmp; do
            [ -e "$f" ] && why="${why:+$why; }left $f" && rm -f "$f"
        done
        if [ -n "$why" ]; then
            echo "FAIL $cmd: allocation $i of $n: $why"
            fail=$((fail + 1))
        fi
        runs=$((runs + 1))
        i=$((i + 1))
    done
done <<EOF
$COMMANDS
EOF
echo "cli-sweep: $(printf '%s\n' "$COMMANDS" | wc -l) commands, $total allocations, $runs runs, $fail failed"
[ "$fail" = 0 ]
