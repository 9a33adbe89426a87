#!/bin/sh
# Checks that two builds of wavetex warp alike, byte for byte: the same
# warps (every method on every wrap, affine and perspective, magnified and
# minified, C path and OpenCL, interp's device modes, the D6 model,
# --compare, --stats) run with both binaries must give identical images,
# identical exit codes and identical reports (timings and paths aside).
# For refactors that must not change behaviour.
# Usage: scripts/compare_builds.sh OLD_BINARY NEW_BINARY
# Prints each scene that differs and a summary; exit 1 when any differs.
set -u
OLD=$1
NEW=$2
D=$(mktemp -d "${TMPDIR:-/tmp}/wavetex-compare.XXXXXX")
trap 'rm -rf "$D"' EXIT
"$OLD" demo --out "$D/demo" --size 96 --warp-size 0 --backend cpu >/dev/null 2>&1 ||
    { echo "compare_builds: $OLD demo failed" >&2; exit 2; }
IN=$D/demo/original.png
P='0,0 20,40  96,0 76,40  96,96 96,96  0,96 0,96'
# Reports without what legitimately differs between runs: times and file names.
norm() { sed -e 's/old[0-9]*\./X./; s/new[0-9]*\./X./' -e '/time\|ms\|per pixel\|estimate/d' "$1"; }
n=0
bad=0
run() {
    n=$((n + 1))
    "$OLD" warp "$IN" "$D/old$n.pfm" "$@" >"$D/old$n.txt" 2>&1
    r1=$?
    "$NEW" warp "$IN" "$D/new$n.pfm" "$@" >"$D/new$n.txt" 2>&1
    r2=$?
    if [ "$r1" != "$r2" ] || [ "$(norm "$D/old$n.txt")" != "$(norm "$D/new$n.txt")" ] ||
        { [ "$r1" = 0 ] && ! cmp -s "$D/old$n.pfm" "$D/new$n.pfm"; }; then
        echo "differs: scene $n: warp $* (exit $r1, $r2)"
        bad=$((bad + 1))
    fi
}
for m in interp wavelet direct direct-d6 bilinear trilinear ewa; do
    for w in periodic mirror clamp border; do
        b=""
        [ "$w" = border ] && b="--border 0.3"
        # shellcheck disable=SC2086
        run --method $m --wrap $w --perspective "$P" --size 64x64 $b --backend cpu --force
    done
    run --method $m --rotate 30 --scale 0.3 --size 48x48 --backend cpu --force
    run --method $m --rotate 45 --scale 2.5 --size 40x40 --backend cpu --force
    run --method $m --rotate 30 --scale 0.3 --size 48x48 --backend opencl --fallback-cpu --force
done
run --method interp --model d6 --perspective "$P" --size 64x64 --backend cpu
run --method interp --model d6 --rotate 20 --scale 3 --size 64x64 --backend cpu --tol 1e-5
run --method interp --affine 0.3,0.25,0,0.05,0.4,0 --size 64x64 --backend cpu
run --method interp --affine 0.3,0.25,0,0.05,0.4,0 --size 64x64 --backend opencl --fallback-cpu \
    --interp-device merge
run --method interp --perspective "$P" --size 64x64 --backend opencl --fallback-cpu \
    --interp-device sample
run --method wavelet --perspective "$P" --size 48x48 --backend opencl --fallback-cpu \
    --merge-precision float
run --method interp --filter lanczos3 --rotate 10 --scale 0.5 --size 48x48 --backend cpu --threads 1
run --method wavelet --filter box --scale 0.5 --size 48x48 --backend cpu --keep 0.3
run --method interp --perspective "$P" --size 64x64 --compare direct --backend cpu
run --method interp --rotate 33 --scale 0.2 --size 32x32 --stats --backend cpu
echo "compare_builds: $n scenes, $bad differ"
[ "$bad" = 0 ]
