#!/bin/sh
# The catalogue of extreme and bad input (docs/reliability.md): every case
# in tests/extremes/cases (one per line: class|name|exit|pattern|check|args)
# and the combinations of wrap x method x backend generated below, each run
# as `wavetex ARGS` in a work directory of fixtures made here.
#
#   exit     the expected exit status
#   pattern  an extended regular expression stderr must match ('-': any;
#            a nonzero exit must still print a message)
#   check    for exit 0, what the output must be: 'finite' (out.pfm exists,
#            every value finite), 'psnr>=N' (stdout's PSNR line at least N dB,
#            'inf' counting as above any N; implies finite), '-' nothing
#   args     the command line after `wavetex`, evaluated by the shell; it
#            may begin with 'ulimit ...;' or 'export NAME=VALUE;', run first
#            in the case's subshell
#
# A failing case must leave out.pfm uncreated; no case may change a fixture.
# Usage: sh tests/extremes/run.sh build/wavetex
# Environment: EXTREMES_OPENCL=0 leaves out the OpenCL combinations.
set -u
if [ $# -ne 1 ]; then
    echo "usage: sh tests/extremes/run.sh path/to/wavetex" >&2
    exit 2
fi
case $1 in /*) BIN=$1 ;; *) BIN=$(pwd)/$1 ;; esac
HERE=$(cd "$(dirname "$0")" && pwd)
PY=${PYTHON:-python3}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/wavetex-extremes.XXXXXX") || exit 1
trap 'chmod -R u+w "$WORK" 2>/dev/null; rm -rf "$WORK"' EXIT
trap 'exit 130' INT TERM
cd "$WORK" || exit 1
"$PY" "$HERE/fixtures.py" "$WORK" || { echo "extremes: the fixtures could not be made" >&2; exit 1; }
mkfifo fifo.pfm
mkdir dir.pfm
ln -s out.exr link-out.exr   # an alias of OUT that does not exist yet
printf 'keep me\n' >readonly.pfm && chmod 444 readonly.pfm
# Whole and half files of every format OpenImageIO writes here (setup.sh
# installs oiiotool; the PNG is wavetex's own, tagged sRGB): the half ones
# are cut in the middle of their data.
command -v oiiotool >/dev/null 2>&1 || { echo "extremes: oiiotool is needed (scripts/setup.sh)" >&2; exit 1; }
"$BIN" warp tex.pfm whole.png --scale 1 --backend cpu >/dev/null &&
    oiiotool tex.pfm -d uint8 --compression none -o whole.tif >/dev/null &&
    oiiotool tex.pfm -d uint8 --compression zip -o whole-zip.tif >/dev/null &&
    oiiotool tex.pfm -d uint8 -o whole.jpg >/dev/null &&
    oiiotool tex.pfm -d half -o whole.exr >/dev/null &&
    oiiotool tex.pfm -o whole.hdr >/dev/null &&
    oiiotool --pattern constant:color=0.5,0.25,0.75,1 8x8 4 -d float -o rgba.exr >/dev/null &&
    oiiotool --pattern constant:color=0.5,0.25 8x8 2 -d float -o two.exr >/dev/null &&
    oiiotool tex.pfm -d uint8 -o rec709.png >/dev/null ||
    { echo "extremes: oiiotool could not write the fixtures" >&2; exit 1; }
for f in png tif zip.tif jpg exr hdr; do
    src=whole.$f dst=half.$f
    [ "$f" = zip.tif ] && src=whole-zip.tif dst=half-zip.tif
    head -c $(($(wc -c <"$src") / 2)) "$src" >"$dst"
done
# A copy of the binary and its library without the image module
# (wavetex-oiio.so): the "module" cases run it as nomod/wavetex.
mkdir nomod && cp "$BIN" nomod/wavetex && cp "$(dirname "$BIN")"/libwavetex.so.[0-9]* nomod/ ||
    { echo "extremes: the module-less copy could not be made" >&2; exit 1; }
# The fixtures as they are (mode, and contents of the regular files), less
# the files the cases write.
snapshot() {
    for f in * .[!.]*; do
        [ -e "$f" ] || [ -L "$f" ] || continue
        case $f in out.pfm | out.png | out.hdr | out.exr | out.jpg | out.txt | err.txt) continue ;; esac
        if [ -f "$f" ] && [ ! -L "$f" ]; then
            echo "$(stat -c %A "$f") $f $(cksum <"$f")"
        else
            echo "$(stat -c %A "$f") $f"
        fi
    done
}
BEFORE=$(snapshot)

pass=0
fail=0
classes=""
failed=""
# A case's result counted: passed when WHY is empty, else failed with it.
verdict() {   # CLASS NAME WHY COMMAND
    classes="$classes
$1"
    if [ -z "$3" ]; then
        pass=$((pass + 1))
    else
        fail=$((fail + 1))
        failed="$failed $1/$2"
        echo "FAIL $1/$2: $3"
        echo "     $4" | cut -c1-300
    fi
}
# case CLASS NAME EXIT PATTERN CHECK ARGS
run_case() {
    _class=$1 _name=$2 _code=$3 _pat=$4 _check=$5 _args=$6
    _why=""
    rm -f out.pfm out.png out.hdr out.exr out.jpg
    # ARGS may begin with 'ulimit ...;' or 'export NAME=VALUE;': run first,
    # in the case's own subshell (a memory cap makes a bomb that is decoded
    # before it is sized fail by running out, rather than pass slowly).
    _pre=:
    case $_args in ulimit\ *\;* | export\ *\;*) _pre=${_args%%;*} _args=${_args#*;} ;; esac
    (eval "$_pre" && eval "\"\$BIN\" $_args") >out.txt 2>err.txt </dev/null
    _rc=$?
    [ "$_rc" = "$_code" ] || _why="exit $_rc, expected $_code"
    if [ -z "$_why" ] && [ "$_code" != 0 ]; then
        [ -s err.txt ] || _why="no message on stderr"
        for _o in out.pfm out.png out.hdr out.exr out.jpg; do
            [ -e "$_o" ] && _why="OUT ($_o) was created"
        done
    fi
    if [ -z "$_why" ] && [ "$_pat" != - ] && ! grep -Eq -- "$_pat" err.txt; then
        _why="stderr does not match /$_pat/: $(head -c 300 err.txt | head -n 2 | tr '\n' ' ')"
    fi
    if [ -z "$_why" ] && [ "$_code" = 0 ] && [ "$_check" != - ]; then
        _why=$("$PY" "$HERE/check.py" "$_check" out.pfm out.txt)
    fi
    verdict "$_class" "$_name" "$_why" "wavetex $_args"
}

while IFS='|' read -r class name code pat check args; do
    case $class in ''|'#'*) continue ;; esac
    run_case "$class" "$name" "$code" "$pat" "$check" "$args"
done <"$HERE/cases"

# Combinations: every wrap x method x backend on a scene inside the texture
# (footprints clear of its edges, so every wrap gives the same image), each
# against its reference at a bound below what it gives (measured: interp
# inf against direct; wavelet 65 against direct-d6; direct-d6 and direct 54
# against each other; EWA 43, trilinear 27, bilinear 18 against direct).
INSIDE="--homography 0.3,0.03,-3.3,-0.03,0.3,-2.7,0,0,1 --size 12x12"
backends=cpu
[ "${EXTREMES_OPENCL:-1}" = 1 ] && "$BIN" info --backend opencl >/dev/null 2>&1 && backends="cpu opencl"
for wrap in periodic mirror clamp border; do
    for spec in interp:direct:100 wavelet:direct-d6:60 direct-d6:direct:50 direct:direct-d6:50 \
                ewa:direct:40 trilinear:direct:25 bilinear:direct:15; do
        m=${spec%%:*} rest=${spec#*:}
        ref=${rest%%:*} bound=${rest#*:}
        for be in $backends; do
            run_case combination "$wrap-$m-$be" 0 - "psnr>=$bound" \
                "warp tex.pfm out.pfm $INSIDE --wrap $wrap --method $m --backend $be --compare $ref"
        done
    done
done
# Across the edge: clamp and border with the texel-centre methods, whose
# edge rules are direct's (interp to rounding), and with the D6 ones (their
# decomposition holds clamp's extension in a margin; measured on this scene:
# clamp wavelet 62 against direct-d6, direct-d6 and wavelet 54 against
# direct; border 52, 51, 49); periodic and mirror with the D6 ones.
EDGE="--homography 0.3,0.05,2,-0.05,0.3,3,0,0,1 --size 24x24"
for wrap in clamp "border --border 0.2,0.4,0.6"; do
    for spec in interp:direct:100 ewa:direct:25 trilinear:direct:15 bilinear:direct:10 \
                direct-d6:direct:45 wavelet:direct:45; do
        m=${spec%%:*} rest=${spec#*:}
        run_case edge "${wrap%% *}-$m" 0 - "psnr>=${rest#*:}" \
            "warp tex.pfm out.pfm $EDGE --wrap $wrap --method $m --backend cpu --compare ${rest%%:*}"
    done
    for be in $backends; do
        run_case edge "${wrap%% *}-wavelet-d6-$be" 0 - "psnr>=45" \
            "warp tex.pfm out.pfm $EDGE --wrap $wrap --method wavelet --backend $be --compare direct-d6"
    done
done
for wrap in periodic mirror; do
    run_case edge "$wrap-wavelet" 0 - "psnr>=55" \
        "warp tex.pfm out.pfm $EDGE --wrap $wrap --method wavelet --backend cpu --compare direct-d6"
    run_case edge "$wrap-interp" 0 - "psnr>=100" \
        "warp tex.pfm out.pfm $EDGE --wrap $wrap --method interp --backend cpu --compare direct"
done
# Clamp repeats the edge texels for every method: a texture whose left
# half is 0 and right half 1, shown at half size in the middle of the view
# (7.5 to 9 dB against direct when the D6 methods blended the opposite
# edge; 45.7 measured now, the rest the D6 model's smoothing of the middle
# step, which periodic shares).
for m in wavelet direct-d6; do
    run_case edge "clamp-halves-$m" 0 - "psnr>=40" \
        "warp halves.pfm out.pfm --scale 0.5 --size 32x32 --wrap clamp --method $m --backend cpu --compare direct"
done

# The OpenCL set-up is tried first in a child process (cli/device_probe.c):
# the runtime aborting there, as PoCL and LLVM do out of memory ("LLVM
# ERROR: out of memory", std::bad_alloc; tests/faults/cl_abort.c stands in,
# preloaded, at clBuildProgram or clCreateContext), is a device failure
# named as such: --fallback-cpu runs the C path, else exit 1.
CL_SHIM=$(dirname "$BIN")/cl_abort.so   # make check-extremes builds it beside the binary
if [ "$backends" = "cpu opencl" ] && [ -f "$CL_SHIM" ]; then
    ABORTED="the OpenCL set-up .*was ended by signal 6 .*LLVM ERROR: out of memory"
    run_case opencl-abort build-wavelet-fallback 0 \
        "note: OpenCL backend unavailable, using the C path \(--fallback-cpu\): $ABORTED" finite \
        "--version >/dev/null && LD_PRELOAD=\"\$CL_SHIM\" \"\$BIN\" warp tex.pfm out.pfm --scale 0.5 --method wavelet --backend opencl --fallback-cpu"
    run_case opencl-abort build-interp-fallback 0 "\(--fallback-cpu\): $ABORTED" finite \
        "--version >/dev/null && LD_PRELOAD=\"\$CL_SHIM\" \"\$BIN\" warp tex.pfm out.pfm --scale 0.5 --backend opencl --fallback-cpu"
    run_case opencl-abort build-opencl 1 "warp: OpenCL backend unavailable: $ABORTED" - \
        "--version >/dev/null && LD_PRELOAD=\"\$CL_SHIM\" \"\$BIN\" warp tex.pfm out.pfm --scale 0.5 --backend opencl"
    run_case opencl-abort context-default 1 "warp: OpenCL backend unavailable: $ABORTED" - \
        "--version >/dev/null && CL_ABORT_AT=context LD_PRELOAD=\"\$CL_SHIM\" \"\$BIN\" warp tex.pfm out.pfm --scale 0.5 --method wavelet"
    run_case opencl-abort context-dwt-fallback 0 "dwt: note: .*$ABORTED" finite \
        "--version >/dev/null && CL_ABORT_AT=context LD_PRELOAD=\"\$CL_SHIM\" \"\$BIN\" dwt gray.pfm out.pfm --fallback-cpu"
    run_case opencl-abort build-compress-fallback 0 "compress: note: .*$ABORTED" finite \
        "--version >/dev/null && LD_PRELOAD=\"\$CL_SHIM\" \"\$BIN\" compress gray.pfm out.pfm --keep 0.5 --backend opencl --fallback-cpu"
fi
# ---- Writes that are complete or absent (docs/reliability.md): a full file
# system (a 64 KiB tmpfs with 8 KiB left where this user may mount one, else
# the shim tests/extremes/write_fail.c), `ulimit -f`, a signal while the
# file is written (the shim holds the write until the signal comes), and
# the work bound's pilot killed with its parent. Each failing run must exit
# 1 (or 128 + the signal) naming the file system's reason, keep an existing
# OUT byte for byte, and leave no temporary.
WW=$WORK/writes
mkdir -p "$WW/full" "$WW/lim" "$WW/sig"
SHIM=$WW/write_fail.so
${CC:-cc} -std=c99 -O1 -shared -fPIC "$HERE/write_fail.c" -o "$SHIM" -ldl ||
    { echo "extremes: the write shim could not be built" >&2; exit 1; }
FULL_ENV="LD_PRELOAD=$SHIM WT_WRITE_ENOSPC_AFTER=4096"
if mount -t tmpfs -o size=64k tmpfs "$WW/full" 2>/dev/null; then
    trap 'umount "$WW/full" 2>/dev/null; chmod -R u+w "$WORK" 2>/dev/null; rm -rf "$WORK"' EXIT
    dd if=/dev/zero of="$WW/full/fill" bs=4096 count=14 2>/dev/null   # OUT takes a page
    FULL_ENV=
fi
[ -z "$FULL_ENV" ] || echo "extremes: no tmpfs could be mounted: the full file system is the shim"
# OUT holds 'keep me' before the run and must after it; CODE the exit,
# PATTERN what stderr says ('-': nothing asked).
write_check() {   # CODE PATTERN OUT RC
    if [ "$4" != "$1" ]; then
        echo "exit $4, expected $1"
    elif [ "$2" != - ] && ! grep -Eq -- "$2" err.txt; then
        echo "stderr does not match /$2/: $(head -c 300 err.txt | head -n 2 | tr '\n' ' ')"
    elif [ "$(cat "$3")" != "keep me" ]; then
        echo "OUT was changed"
    elif [ -n "$(find "$(dirname "$3")" -name '.wavetex-*')" ]; then
        echo "a temporary was left: $(find "$(dirname "$3")" -name '.wavetex-*' | head -1)"
    fi
}
write_case() {   # NAME CODE PATTERN OUT COMMAND...
    _n=$1 _c=$2 _p=$3 _o=$4
    shift 4
    printf 'keep me\n' >"$_o"
    "$@" >out.txt 2>err.txt </dev/null
    verdict writes "$_n" "$(write_check "$_c" "$_p" "$_o" $?)" "$*"
    find "$WW" -name '.wavetex-*' -exec rm -f {} +
    rm -f "$_o"
}
for spec in png:png png16:png:--type:uint16 jpg:jpg gif:gif jp2:jp2 rla:rla tga:tga bmp:bmp \
            sgi:sgi; do
    name=${spec%%:*} rest=${spec#*:}
    ext=${rest%%:*} extra=$(echo "${rest#"$ext"}" | tr ':' ' ')
    # shellcheck disable=SC2086
    write_case "full-$name" 1 "cannot write '.*': .*No space left on device" "$WW/full/o.$ext" \
        env $FULL_ENV "$BIN" warp noise.pfm "$WW/full/o.$ext" --scale 1 --backend cpu $extra
done
# The CSV (1 KB) fits in what is left: the last page taken, or the shim's
# budget 100 bytes.
dd if=/dev/zero of="$WW/full/fill2" bs=4096 count=1 2>/dev/null
# shellcheck disable=SC2086
write_case full-trade-csv 1 "cannot write '.*': No space left on device" "$WW/full/t.csv" \
    env $(echo "$FULL_ENV" | sed 's/=4096$/=100/') "$BIN" bench trade --texture noise.pfm \
    --scene rotation --size 16 --quick --no-cache --no-peers --csv "$WW/full/t.csv"
rm -f "$WW/full/fill2"
# shellcheck disable=SC2086
env $FULL_ENV "$BIN" demo --out "$WW/full/demo" --size 128 --warp-size 32 --backend cpu \
    >out.txt 2>err.txt </dev/null
rc=$? why=""
[ "$rc" = 1 ] || why="exit $rc, expected 1"
[ -z "$why" ] && ! grep -q "No space left on device" err.txt && why="stderr: $(head -c 200 err.txt)"
[ -z "$why" ] && [ -n "$(find "$WW/full/demo" -type f)" ] && why="files left: $(ls -a "$WW/full/demo")"
verdict writes full-demo "$why" "demo --out $WW/full/demo --size 128 --warp-size 32"
for ext in png pfm tif sgi; do
    write_case "ulimit-f-$ext" 1 "cannot write '.*': .*File too large" "$WW/lim/o.$ext" \
        sh -c 'ulimit -f 8 && exec "$@"' sh "$BIN" warp noise.pfm "$WW/lim/o.$ext" --scale 1 --backend cpu
done
# The signal is sent once the shim says the write has begun (it then waits):
# no race, whatever the machine's speed.
for spec in INT:130:png TERM:143:pfm HUP:129:tif PIPE:141:sgi; do
    sig=${spec%%:*} rest=${spec#*:}
    code=${rest%%:*} out=$WW/sig/o.${rest#*:}
    rm -f "$WW/stop"
    printf 'keep me\n' >"$out"
    env LD_PRELOAD="$SHIM" WT_WRITE_STOP="$WW/stop" "$BIN" warp noise.pfm "$out" --scale 1 \
        --backend cpu >out.txt 2>err.txt </dev/null &
    pid=$!
    i=0
    while [ ! -e "$WW/stop" ] && [ $i -lt 300 ]; do sleep 0.05; i=$((i + 1)); done
    kill -"$sig" "$pid" 2>/dev/null
    wait "$pid"
    verdict writes "signal-$sig" "$(write_check "$code" - "$out" $?)" "SIG$sig at the write of $out"
done
# The pilot child of a warp killed with SIGKILL: gone within 5 s (it would
# run its crops for minutes).
children_of() {
    for _d in /proc/[0-9]*; do
        { read -r _s <"$_d/stat"; } 2>/dev/null || continue   # it may have ended
        _s=${_s##*) } && _s=${_s#* }
        [ "${_s%% *}" = "$1" ] && echo "${_d#/proc/}"
    done
}
running() {   # PID: alive and not a zombie
    { read -r _s <"/proc/$1/stat"; } 2>/dev/null || return 1
    _s=${_s##*) }
    [ "${_s%% *}" != Z ]
}
WAVETEX_WORK_LIMIT=1000000 "$BIN" warp noise.pfm "$WW/pilot.pfm" --scale 0.0001 --size 64x64 \
    --method direct --horizon-periods 1e6 --backend cpu >out.txt 2>err.txt </dev/null &
pid=$! child="" i=0
while [ -z "$child" ] && [ $i -lt 300 ]; do child=$(children_of $pid); [ -n "$child" ] || sleep 0.05; i=$((i + 1)); done
kill -KILL $pid 2>/dev/null
wait $pid 2>/dev/null
why="no pilot child seen in 15 s"
if [ -n "$child" ]; then
    i=0
    while running "$child" && [ $i -lt 100 ]; do sleep 0.05; i=$((i + 1)); done
    why=""
    running "$child" && why="the pilot child $child still runs 5 s after its parent's SIGKILL" &&
        kill -KILL "$child"
fi
verdict writes pilot-dies-with-parent "$why" "SIGKILL to warp during its work-bound pilot"
write_case error-map-is-existing-out 2 "OUT '.*o\.exr' and --error-map '.*\./o\.exr' are the same file" \
    "$WW/o.exr" "$BIN" warp tex.pfm "$WW/o.exr" --error-map "$WW/./o.exr" --scale 0.5 --backend cpu
umount "$WW/full" 2>/dev/null
rm -rf "$WW"
rm -f out.txt err.txt

if [ "$(snapshot)" != "$BEFORE" ]; then
    fail=$((fail + 1))
    echo "FAIL fixtures: a case changed, added or removed a file:"
    snapshot >after.lst
    echo "$BEFORE" >before.lst
    diff before.lst after.lst | head
fi
left=$(find . -name '.wavetex-*' | head -3)
if [ -n "$left" ]; then
    fail=$((fail + 1))
    echo "FAIL temporary files left: $left"
fi
# Each class's count, for docs/reliability.md's table.
echo "extremes: by class:" $(echo "$classes" | sed '/^$/d' | sort | uniq -c | awk '{print $2 " " $1 ","}')
echo "extremes: $((pass + fail)) cases, $pass passed, $fail failed"
[ "$fail" = 0 ]
