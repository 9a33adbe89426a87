#!/bin/sh
# The photograph the benchmarks and the recipes use: astronaut.png of
# scikit-image's sample data (Eileen Collins, NASA, public domain, 512 x 512
# RGB), taken from Debian's python3-skimage package without installing it
# (apt-get download, then the one file out of the .deb).
#
# Usage: sh scripts/fetch_photo.sh DIR
# Writes DIR/astronaut.png and DIR/astronaut.version (the package's version);
# exit 1 when the package cannot be fetched (no network).
set -u
if [ $# -ne 1 ]; then
    echo "usage: sh scripts/fetch_photo.sh DIR" >&2
    exit 2
fi
DIR=$1
mkdir -p "$DIR/deb" || exit 1
(cd "$DIR/deb" && apt-get download python3-skimage >/dev/null 2>&1) || exit 1
dpkg-deb --fsys-tarfile "$DIR"/deb/python3-skimage_*.deb |
    tar -x -O ./usr/lib/python3/dist-packages/skimage/data/astronaut.png >"$DIR/astronaut.png" 2>/dev/null &&
    [ -s "$DIR/astronaut.png" ] || exit 1
dpkg-deb -f "$DIR"/deb/python3-skimage_*.deb Version >"$DIR/astronaut.version"
rm -rf "$DIR/deb"
