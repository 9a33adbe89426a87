#!/bin/sh
# The pictures of docs/cli.md's recipes (docs/recipes/): runs every example
# of the docs and --help (tests/cli/examples.sh, which prints each one's
# wall time) with photo.png a photograph, then copies the recipes' outputs,
# enlarged where they are small (nearest neighbour, so the pixels show) and
# laid on a grey checkerboard where they have alpha.
#
# Usage: sh scripts/recipes.sh build/wavetex      (make recipes)
# The photograph: astronaut.png of scikit-image's sample data (Eileen
# Collins, NASA, public domain; scripts/fetch_photo.sh), its top-left 512 x
# 512; without network, the scene of `wavetex demo`.
set -u

if [ $# -ne 1 ]; then
    echo "usage: sh scripts/recipes.sh path/to/wavetex" >&2
    exit 2
fi
BIN=$1
OUT=docs/recipes
TMP=$(mktemp -d "${TMPDIR:-/tmp}/wavetex-recipes.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT
trap 'exit 130' INT TERM

photo=
if sh "$(dirname "$0")/fetch_photo.sh" "$TMP" &&
    convert "$TMP/astronaut.png" -strip -crop 512x512+0+0 +repage "$TMP/photo.png"; then
    photo=$TMP/photo.png
    echo "recipes: photo.png is astronaut.png (scikit-image $(cat "$TMP/astronaut.version")), 512 x 512"
else
    echo "recipes: astronaut.png could not be fetched; photo.png is the demo scene"
fi
EXAMPLES_PHOTO=$photo EXAMPLES_KEEP=$TMP/run sh tests/cli/examples.sh "$BIN" || exit 1

mkdir -p "$OUT"
# show NAME SCALE: $TMP/run/NAME.png to $OUT/NAME.png, enlarged SCALE times,
# over a checkerboard when it has alpha.
show() {
    _in=$TMP/run/$1.png
    [ -f "$_in" ] || { echo "recipes: $1.png was not written by the examples" >&2; exit 1; }
    _size=$(identify -format '%wx%h' "$_in")
    convert -size "$_size" pattern:checkerboard -fill '#a0a0a0' -opaque black \
        "$_in" -composite -filter point -resize "$2" "$OUT/$1.png"
}
convert "$TMP/run/photo.png" -resize 50% "$OUT/photo.png"
show sprite 100%
show plane 100%
show turned 100%
show thumb 800%
show sprite-turned 400%
show sprite-stored 400%
ls -l "$OUT"
