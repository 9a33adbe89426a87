#!/bin/sh
# make abi-check / make abi-baseline (docs/abi.md): the exported ABI of
# libwavetex (functions, and the types they reach as declared in include/)
# against the checked-in baseline, with libabigail's abidw and abidiff.
# Usage: scripts/abi_check.sh check|baseline BASELINE LIBRARY
#   check     fails on any change to an exported function or type reported
#             by abidiff, unless the library's soname was raised from the
#             baseline's; added functions pass (they are listed)
#   baseline  writes BASELINE from LIBRARY
# LIBRARY needs DWARF (built with -g; the Makefile sees to it).
set -eu

[ $# -eq 3 ] || { echo "usage: $0 check|baseline BASELINE LIBRARY" >&2; exit 2; }
mode=$1
baseline=$2
lib=$3
headers=include

fail() {
    echo "abi-check: FAILED: $*" >&2
    exit 1
}

for tool in abidw abidiff readelf; do
    command -v "$tool" >/dev/null 2>&1 ||
        fail "$tool not found (abidw, abidiff: Debian's abigail-tools, in scripts/setup.sh)"
done
[ -f "$lib" ] || fail "no library $lib"
readelf -S "$lib" | grep -q '\.debug_info' ||
    fail "$lib has no DWARF (.debug_info): build it with -g"

# The public interface only: exported symbols, types defined under include/,
# no source locations or build paths (the file stays the same from any tree).
ABIDW_FLAGS="--headers-dir $headers --drop-private-types --drop-undefined-syms \
--exported-interfaces-only --no-show-locs --no-comp-dir-path --no-corpus-path"
# No --headers-dir2 here: the baseline has no source locations, and with
# headers given abidiff takes location-less types for private ones and
# filters their changes out. The baseline holds public types only anyway,
# and the opaque structs (wt_context, wt_texture), declared only in the
# header, are seen defined in the library: a harmless change, not reported.
ABIDIFF_FLAGS="--exported-interfaces-only"

soname_of_lib() {
    readelf -d "$1" | sed -n 's/.*Library soname: \[\(.*\)\].*/\1/p'
}
soname_of_abi() {
    sed -n "s/^<abi-corpus .*soname='\([^']*\)'.*/\1/p" "$1" | head -n 1
}

lib_soname=$(soname_of_lib "$lib")
[ -n "$lib_soname" ] || fail "$lib has no soname"

if [ "$mode" = baseline ]; then
    mkdir -p "$(dirname "$baseline")"
    echo "+ abidw $ABIDW_FLAGS $lib --out-file $baseline"
    # shellcheck disable=SC2086
    abidw $ABIDW_FLAGS "$lib" --out-file "$baseline.tmp" || fail "abidw"
    mv "$baseline.tmp" "$baseline"
    echo "abi-baseline: $baseline written ($lib_soname, $(grep -c '<elf-symbol ' "$baseline") symbols)"
    exit 0
fi
[ "$mode" = check ] || { echo "usage: $0 check|baseline BASELINE LIBRARY" >&2; exit 2; }

[ -f "$baseline" ] || fail "no baseline $baseline (make abi-baseline writes it)"
base_soname=$(soname_of_abi "$baseline")
[ -n "$base_soname" ] || fail "$baseline records no soname"

report=$(mktemp)
trap 'rm -f "$report"' EXIT
# Changes other than additions (abidiff's exit status is a bit mask: 1 error,
# 2 usage, 4 ABI change, 8 incompatible change).
echo "+ abidiff $ABIDIFF_FLAGS --no-added-syms $baseline $lib"
rc=0
# shellcheck disable=SC2086
abidiff $ABIDIFF_FLAGS --no-added-syms "$baseline" "$lib" >"$report" 2>&1 || rc=$?
[ $((rc & 3)) -eq 0 ] || { cat "$report"; fail "abidiff could not compare (exit $rc)"; }

if [ "$lib_soname" != "$base_soname" ]; then
    cat "$report"
    base_major=${base_soname##*.so.}
    lib_major=${lib_soname##*.so.}
    case $base_major$lib_major in
        *[!0-9]*) fail "sonames $base_soname and $lib_soname do not end in a number" ;;
    esac
    [ "$lib_major" -gt "$base_major" ] ||
        fail "soname went from $base_soname to $lib_soname: it may only be raised"
    echo "abi-check: passed: the soname was raised from $base_soname to $lib_soname, so" \
        "incompatible changes are allowed (exit $rc above); regenerate the baseline with" \
        "'make abi-baseline' and commit abi/libwavetex.abi with the change"
    exit 0
fi

if [ "$rc" -ne 0 ]; then
    cat "$report"
    fail "the ABI of $lib_soname changed against $baseline (abidiff exit $rc:" \
        "$([ $((rc & 8)) -ne 0 ] && echo incompatible || echo a change to an exported function or type))." \
        "Either undo the change, or raise WT_VERSION_MAJOR in include/wavetex.h (the soname)" \
        "and run 'make abi-baseline'; a change reviewed as compatible is accepted by" \
        "'make abi-baseline' in the same commit (docs/abi.md)"
fi

# Additions only: compatible, listed so they can be recorded.
rc=0
# shellcheck disable=SC2086
abidiff $ABIDIFF_FLAGS "$baseline" "$lib" >"$report" 2>&1 || rc=$?
if [ "$rc" -ne 0 ]; then
    cat "$report"
    echo "abi-check: passed ($lib_soname): only additions, which are compatible;" \
        "record them with 'make abi-baseline'"
else
    echo "abi-check: passed ($lib_soname): the exported ABI equals $baseline" \
        "($(grep -c '<elf-symbol ' "$baseline") symbols)"
fi
