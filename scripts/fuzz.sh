#!/bin/sh
# Runs the libFuzzer harnesses of tests/fuzz/ (make fuzz, make fuzz-regress).
# Usage: sh scripts/fuzz.sh BUILD_DIR SECONDS NAME...
#   SECONDS > 0: each harness fuzzes that long from tests/fuzz/corpus/NAME,
#   adding what it finds there; a crash is copied to tests/fuzz/crashes/NAME-*
#   and fails the run. SECONDS = 0: replay the corpus and the saved crashes
#   once (a regression run: every saved input must now pass).
# FUZZ_RUNS=N (make fuzz-long): each harness stops after N executions
# instead, SECONDS being its cap; falling short of N fails the run.
# Prints, per harness, the executions, their time and rate and the corpus
# size, and the total.
# -entropic_scale_per_exec_time=1: libFuzzer mutates its quicker inputs more
# often (up to 30 times), so the few that take seconds keep their place in
# the corpus without taking most of the time (docs/reliability.md).
# -timeout=20: an input running 20 s, some ten times the slowest of the
# corpora (2 s under ASan on a loaded machine), is saved and fails the run
# as a crash does.
set -u
if [ $# -lt 3 ]; then
    echo "usage: sh scripts/fuzz.sh BUILD_DIR SECONDS NAME..." >&2
    exit 2
fi
BUILD=$1 SECONDS_EACH=$2
shift 2
ROOT=$(cd "$(dirname "$0")/.." && pwd)
LOG=$(mktemp -d "${TMPDIR:-/tmp}/wavetex-fuzz.XXXXXX") || exit 1
trap 'rm -rf "$LOG"' EXIT
total=0
failed=0
for name in "$@"; do
    bin=$BUILD/fuzz_$name
    corpus=$ROOT/tests/fuzz/corpus/$name
    mkdir -p "$corpus" "$ROOT/tests/fuzz/crashes"
    if [ "$SECONDS_EACH" = 0 ]; then
        # -runs=0 on the corpus directory runs every file in it once; the
        # saved crashes are files, run one by one (libFuzzer takes either
        # directories or files, not both), as they were found: without the
        # bounds a harness sets on its cost while fuzzing (fuzz_warp.c)
        # (-artifact_prefix: libFuzzer's slow-unit-* and crash-* files go to
        # the log directory, not the current one, the repository's root).
        "$bin" -runs=0 -artifact_prefix="$LOG/$name-" "$corpus" >"$LOG/$name.txt" 2>&1
        rc=$?
        for c in "$ROOT"/tests/fuzz/crashes/"$name"-*; do
            [ -f "$c" ] || continue
            WAVETEX_FUZZ_UNBOUNDED=1 "$bin" -artifact_prefix="$LOG/$name-" "$c" >>"$LOG/$name.txt" 2>&1 || rc=1
        done
        n=$(ls "$corpus" | wc -l)
        if [ "$rc" = 0 ]; then
            echo "fuzz $name: replayed $n corpus inputs and the saved crashes: pass"
        else
            echo "fuzz $name: FAILED replaying (log below)"
            tail -n 30 "$LOG/$name.txt"
            failed=1
        fi
        continue
    fi
    "$bin" -max_total_time="$SECONDS_EACH" ${FUZZ_RUNS:+-runs="$FUZZ_RUNS"} -timeout=20 \
        -rss_limit_mb=2048 -max_len=4096 -entropic_scale_per_exec_time=1 \
        -print_final_stats=1 -artifact_prefix="$LOG/$name-" "$corpus" >"$LOG/$name.txt" 2>&1
    rc=$?
    runs=$(sed -n 's/^stat::number_of_executed_units: *\([0-9]*\).*/\1/p' "$LOG/$name.txt" | tail -n 1)
    secs=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$LOG/$name.txt" | tail -n 1)
    secs=${secs:-$SECONDS_EACH}
    runs=${runs:-0}
    total=$((total + runs))
    if [ "$rc" != 0 ]; then
        for a in "$LOG/$name"-*; do
            [ -f "$a" ] && cp "$a" "$ROOT/tests/fuzz/crashes/$name-$(basename "$a" | sed "s/^$name-//")"
        done
        echo "fuzz $name: FOUND A FAILURE after $runs executions (saved under tests/fuzz/crashes/):"
        grep -E "ERROR|SUMMARY|#[0-9]+ 0x" "$LOG/$name.txt" | head -n 20
        failed=1
    else
        echo "fuzz $name: $runs executions in ${secs:-?} s ($(awk -v r="$runs" -v s="${secs:-1}" 'BEGIN { printf "%.0f", r / (s > 0 ? s : 1) }')/s), corpus $(ls "$corpus" | wc -l) inputs, nothing found"
        if [ -n "${FUZZ_RUNS:-}" ] && [ "$runs" -lt "$FUZZ_RUNS" ]; then
            echo "fuzz $name: FELL SHORT of $FUZZ_RUNS executions within the cap of $SECONDS_EACH s"
            failed=1
        fi
    fi
done
[ "$SECONDS_EACH" = 0 ] || echo "fuzz: $total executions in all"
exit $failed
