#!/bin/sh
# make examples-check: examples/ built and run against a staged install, as a
# user of the installed library would (pkg-config wavetex), and the version
# numbers checked against each other.
# Usage: scripts/examples_check.sh STAGE PREFIX OUTDIR
#   STAGE   the DESTDIR that `make install` filled (absolute)
#   PREFIX  the PREFIX it was installed with (e.g. /usr/local)
#   OUTDIR  where the example programs are built
# Environment: CC (default cc), PYTHON (default /usr/bin/python3), WERROR=1
# adds -Werror to the examples' build.
set -eu

[ $# -eq 3 ] || { echo "usage: $0 STAGE PREFIX OUTDIR" >&2; exit 2; }
stage=$1
prefix=$2
out=$3
root=$stage$prefix
cc=${CC:-cc}
python=${PYTHON:-/usr/bin/python3}
werror=""
[ "${WERROR:-0}" = 1 ] && werror=-Werror

fail() {
    echo "examples-check: FAILED: $*" >&2
    exit 1
}

# Prints a command, then runs it.
run() {
    echo "+ $*"
    "$@"
}

# run_to FILE CMD...: prints CMD, runs it with its output in FILE and on stdout.
run_to() {
    f=$1
    shift
    echo "+ $*"
    rc=0
    "$@" >"$f" 2>&1 || rc=$?
    sed 's/^/    /' "$f"
    return $rc
}

mkdir -p "$out"
# The .pc file says prefix=PREFIX; the staged copy is found by redefining it.
PKG_CONFIG_PATH=$root/lib/pkgconfig
export PKG_CONFIG_PATH
echo "+ export PKG_CONFIG_PATH=$PKG_CONFIG_PATH"
pc_prefix="--define-variable=prefix=$root"
cflags=$(pkg-config "$pc_prefix" --cflags wavetex) || fail "pkg-config --cflags wavetex"
libs=$(pkg-config "$pc_prefix" --libs wavetex) || fail "pkg-config --libs wavetex"
echo "  pkg-config $pc_prefix --cflags --libs wavetex: $cflags $libs"

# shellcheck disable=SC2086 # cflags and libs are lists of words
run "$cc" -std=c99 -Wall -Wextra -pedantic -Wshadow -Wstrict-prototypes \
    -Wmissing-prototypes $werror $cflags examples/warp_plane.c -o "$out/warp_plane" $libs -lm
# shellcheck disable=SC2086
run "$cc" -std=c99 -Wall -Wextra -pedantic $werror $cflags examples/layout.c -o "$out/layout"

LD_LIBRARY_PATH=$root/lib
export LD_LIBRARY_PATH
echo "+ export LD_LIBRARY_PATH=$LD_LIBRARY_PATH"
loaded=$(ldd "$out/warp_plane" | sed -n 's/^[[:space:]]*\(libwavetex[^ ]*\) => \([^ ]*\).*/\1 => \2/p')
echo "  warp_plane loads $loaded"
case $loaded in
    *"=> $root/lib/"*) ;;
    *) fail "warp_plane does not load the staged library ($loaded)" ;;
esac

run_to "$out/warp_plane.out" "$out/warp_plane" || fail "examples/warp_plane.c (exit $rc)"

layout=$("$out/layout") || fail "examples/layout.c"
echo "+ WAVETEX_EXAMPLE_LAYOUT=\$($out/layout)  # $(echo "$layout" | wc -w) sizes and offsets"
WAVETEX_EXAMPLE_LAYOUT=$layout
export WAVETEX_EXAMPLE_LAYOUT
run_to "$out/warp_plane_py.out" "$python" examples/warp_plane.py "$pc_prefix" ||
    fail "examples/warp_plane.py (exit $rc)"

# The same library, inputs and settings: the same PSNR and the same image.
for what in "PSNR interp against direct" "CRC-32 of the interp image"; do
    c_line=$(grep "^$what" "$out/warp_plane.out") || fail "warp_plane printed no '$what'"
    py_line=$(grep "^$what" "$out/warp_plane_py.out") || fail "warp_plane.py printed no '$what'"
    [ "$c_line" = "$py_line" ] || fail "C and Python differ: '$c_line' against '$py_line'"
done
echo "  C and Python agree: PSNR and CRC-32 identical"

# One version everywhere (include/wavetex.h's WT_VERSION_*, read by the Makefile).
pc_version=$(pkg-config "$pc_prefix" --modversion wavetex)
cli_line=$("$root/bin/wavetex" --version)
cli_version=$(echo "$cli_line" | sed -n 's/^wavetex \([^ ]*\) (libwavetex \([^ )]*\))$/\1/p')
cli_lib_version=$(echo "$cli_line" | sed -n 's/^wavetex \([^ ]*\) (libwavetex \([^ )]*\))$/\2/p')
ex_line=$(head -n 1 "$out/warp_plane.out")
ex_lib_version=$(echo "$ex_line" | sed -n 's/^libwavetex \([^ ]*\) (header \([^ )]*\))$/\1/p')
ex_header_version=$(echo "$ex_line" | sed -n 's/^libwavetex \([^ ]*\) (header \([^ )]*\))$/\2/p')
soname=$(readelf -d "$root/lib/libwavetex.so" | sed -n 's/.*Library soname: \[\(.*\)\].*/\1/p')
soname_major=${soname##*.so.}
echo "  versions: .pc $pc_version; wavetex --version: '$cli_line';" \
    "wt_version_string() $ex_lib_version, installed header $ex_header_version; soname $soname"
for v in "$cli_version" "$cli_lib_version" "$ex_lib_version" "$ex_header_version"; do
    [ "$v" = "$pc_version" ] || fail "versions disagree (see the line above)"
done
[ "$soname_major" = "${pc_version%%.*}" ] ||
    fail "soname $soname does not carry the major of version $pc_version"
echo "examples-check: passed (version $pc_version, soname $soname)"
