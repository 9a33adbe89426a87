#!/bin/sh
# Regenerates docs/trade.md: `wavetex bench trade` on every built-in scene
# (the photograph-like texture, 256 x 256 output, three runs per point) and
# on a real photograph (below), its plots, crops, CSVs and tables in
# docs/trade/, and a paragraph per run read off the CSV: the fastest point
# at each accuracy, the Pareto front, and the ratio to ImageMagick at equal
# or better PSNR.
#
# The photograph: astronaut.png of scikit-image's sample data (Eileen
# Collins, from NASA's Great Images database, released into the public
# domain), as Debian's python3-skimage ships it; `apt-get download` fetches
# the package (no root, nothing installed), dpkg-deb extracts the file, and
# ImageMagick crops 256 x 256 texels of it (the face) into a PFM (-strip:
# the PNG's comment would become a PFM comment line, which PFM has not). Without
# the network the photograph's runs are left out with a line saying so.
#
# Usage: sh scripts/trade.sh build/wavetex       (make trade; about 15 minutes)
#        TRADE_QUICK=1 sh scripts/trade.sh build/wavetex   (--quick runs into a
#        temporary directory, docs/ untouched: checks the script)
#        TRADE_REUSE=1 ...   keeps the runs whose table docs/trade/NAME.txt is
#        there (rebuilds the page, runs only what is missing)
# Exit status: 0 when every run ran, 1 when one failed, 2 on a usage error.
set -u
if [ $# -ne 1 ] || [ ! -x "$1" ]; then
    echo "usage: sh scripts/trade.sh path/to/wavetex (run make first)" >&2
    exit 2
fi
BIN=$1
QUICK=${TRADE_QUICK:-0}
SCENES="plane steep rotation horizon"
if [ "$QUICK" = 1 ]; then
    OUT=$(mktemp -d "${TMPDIR:-/tmp}/wavetex-trade-doc.XXXXXX") || exit 1
    ARGS="--quick"
else
    OUT=docs
    ARGS="--size 256 --runs 3"
fi
mkdir -p "$OUT/trade" || exit 1
TMP=$(mktemp -d "${TMPDIR:-/tmp}/wavetex-trade.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT
status=0

# run NAME SCENE [ARGS...]: one bench trade into docs/trade/NAME.{csv,svg,txt}.
run() {
    _n=$1 _s=$2
    shift 2
    if [ "${TRADE_REUSE:-0}" = 1 ] && [ -s "$OUT/trade/$_n.txt" ] && [ -s "$OUT/trade/$_n.csv" ]; then
        echo "$_n: kept" >&2
        return 0
    fi
    echo "$_n ..." >&2
    # shellcheck disable=SC2086
    if "$BIN" bench trade --scene "$_s" $ARGS "$@" --csv "$OUT/trade/$_n.csv" \
        --plot "$OUT/trade/$_n.svg" --crops "$OUT/trade/$_n-crops.svg" >"$TMP/$_n.out"; then
        mv "$TMP/$_n.out" "$OUT/trade/$_n.txt"
    else
        echo "trade: $_n failed" >&2
        rm -f "$OUT/trade/$_n.txt"
        status=1
    fi
}

for s in $SCENES; do
    run "$s" "$s"
done

# The photograph (see the head of this file).
PHOTO_SCENES="plane steep"
photo=
if sh "$(dirname "$0")/fetch_photo.sh" "$TMP" &&
    convert "$TMP/astronaut.png" -strip -crop 256x256+128+16 +repage "$TMP/astronaut-256.pfm" 2>/dev/null; then
    photo=$TMP/astronaut-256.pfm
    PHOTO_VERSION=$(cat "$TMP/astronaut.version")
fi
for s in $PHOTO_SCENES; do
    if [ -n "$photo" ]; then
        run "photo-$s" "$s" --texture "$photo"
    elif [ ! -s "$OUT/trade/photo-$s.txt" ]; then
        echo "trade: the photograph could not be fetched (python3-skimage); photo-$s left out" >&2
    fi
done

# read_off CSV: the paragraph of one scene.
read_off() {
    awk -F, 'NR > 1 {
        n++; m[n] = $4; k[n] = $5; v[n] = $6; t[n] = $7 + 0; p[n] = ($8 == "inf") ? 1e9 : $8 + 0
        f[n] = $12 + 0
    }
    function label(i) { return k[i] == "-" ? m[i] : m[i] " (" k[i] " " v[i] ")" }
    function db(i) { return p[i] >= 1e9 ? "inf" : sprintf("%.1f", p[i]) }
    END {
        split("30 40 45 50 60 70 80 90 100", th, " ")
        printf "Fastest point at or above each accuracy:"
        sep = " "
        for (j = 1; j <= 9; j++) {
            best = 0
            for (i = 1; i <= n; i++)
                if (p[i] >= th[j] && (best == 0 || t[i] < t[best])) best = i
            if (best) { printf "%s%d dB: %s, %.1f ms", sep, th[j], label(best), t[best]; sep = "; " }
        }
        print "."
        ok = 1; front = ""; sep = ""
        for (i = 1; i <= n; i++)
            if (f[i]) {
                front = front sep label(i) " " db(i) " dB"
                sep = ", "
                if (p[i] >= 45 && m[i] != "interp") ok = 0
            }
        printf "Pareto front: %s. Goal, interp on the front at every accuracy of 45 dB and above: %s.\n", front, ok ? "**yes**" : "**no**"
        peer("imagemagick", "ImageMagick", "a process")
        peer("openimageio", "OpenImageIO", "the call")
    }
    function peer(name, title, timed,    im, i, best) {
        im = 0
        for (i = 1; i <= n; i++) if (m[i] == name) im = i
        if (!im) {
            printf "%s did not run (the line above says why).\n", title
            return
        }
        best = 0
        for (i = 1; i <= n; i++)
            if (m[i] == "interp" && p[i] >= p[im] && (best == 0 || t[i] < t[best])) best = i
        if (best)
            printf "%s: %s dB in %.0f ms (%s); interp at equal or better PSNR: %s, %s dB in %.1f ms, **%.1fx** faster.\n", title, db(im), t[im], timed, label(best), db(best), t[best], t[im] / t[best]
        else
            printf "%s: %s dB in %.0f ms; no interp point reaches it.\n", title, db(im), t[im]
    }' "$1"
}

{
    echo "# The trade between time and error"
    echo
    echo "Generated by \`make trade\` (\`sh scripts/trade.sh build/wavetex\`) on"
    echo "$(date -u +%Y-%m-%d), $(nproc 2>/dev/null || echo '?') CPUs ($(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo 2>/dev/null | head -n 1)), $("$BIN" --version | head -n 1)."
    echo "Each scene: \`wavetex bench trade --scene S $ARGS --csv docs/trade/S.csv"
    echo "--plot docs/trade/S.svg --crops docs/trade/S-crops.svg\` (docs/cli.md,"
    echo "\`bench trade\`; the table is also in docs/trade/S.txt): the 256 x 256"
    echo "photograph-like texture (\`wavetex demo\`'s scene, periodic), the gaussian"
    echo "prefilter (sigma 0.5, radius 2), every method over its knob on every core,"
    echo "the median of three runs per point (the wavelet method: one), PSNR and"
    echo "largest error against \`direct\`. The library's methods are timed around"
    echo "\`wt_warp\`; the peers are ImageMagick's EWA distort, timed as a process"
    echo "(PFM reading and writing included), and OpenImageIO's warp"
    echo "(\`ImageBufAlgo::warp\`, what \`oiiotool --warp\` runs, with periodic wrap"
    echo "and the same gaussian), timed around the call. Times on this machine move"
    echo "by 10 to 20 % between runs; a point on the front (\`*\`) has no other point"
    echo "that is at most as slow and more accurate."
    for n in $SCENES photo-plane photo-steep; do
        echo
        case $n in
        plane) echo "## plane: a plane to a horizon inside the image" ;;
        steep) echo "## steep: a plane whose horizon is just above the image (anisotropy 1 to 20)" ;;
        rotation) echo "## rotation: 30 degrees, minified 4x" ;;
        horizon) echo "## horizon: a ground plane, the horizon a quarter of the way down" ;;
        photo-*)
            echo "## ${n#photo-}, on a photograph"
            echo
            echo "The ${n#photo-} scene on 256 x 256 texels of astronaut.png (Eileen Collins;"
            echo "NASA, public domain) from scikit-image's sample data as Debian's"
            echo "python3-skimage ${PHOTO_VERSION:-} ships it, cropped at +128+16 (scripts/trade.sh)."
            ;;
        esac
        echo
        if [ ! -s "$OUT/trade/$n.txt" ]; then
            echo "(not run: see scripts/trade.sh)"
            continue
        fi
        echo "![$n: time against PSNR](trade/$n.svg)"
        echo
        if [ -s "$OUT/trade/$n-crops.svg" ]; then
            echo "![$n: crops of each method and their errors](trade/$n-crops.svg)"
            echo
        fi
        echo '```'
        sed -n '/^method /,$p' "$OUT/trade/$n.txt" | grep -v '^wrote: '
        echo '```'
        echo
        # a peer left out, and why (printed before the table)
        if grep -q '^peer ' "$OUT/trade/$n.txt"; then
            grep '^peer ' "$OUT/trade/$n.txt" | sed 's/^peer \([a-z]*\): skipped, /The \1 peer was left out: /; s/$/./'
            echo
        fi
        read_off "$OUT/trade/$n.csv"
    done
} >"$TMP/trade.md"
mv "$TMP/trade.md" "$OUT/trade.md"
echo "wrote: $OUT/trade.md" >&2
exit $status
