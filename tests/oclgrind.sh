#!/bin/sh
# Runs the OpenCL Check suites (small sizes: the transform's "opencl" and the
# interp method's "interp_opencl") under Oclgrind, which checks the kernels
# for data races, out-of-bounds and uninitialised accesses and the host code
# for OpenCL API misuse; then, when given, the portability program
# (tests/portability/) the same way.
# Usage: sh tests/oclgrind.sh BUILD/check_wavetex [BUILD/portability]
# Fails when a test binary fails, Oclgrind logged anything (the log is
# printed) or it reported a failing OpenCL API call.
# Without oclgrind: a notice and success, except under CI=true (failure).
set -u
bin=${1:?usage: sh tests/oclgrind.sh BUILD/check_wavetex [BUILD/portability]}
port=${2:-}

if ! command -v oclgrind >/dev/null 2>&1; then
  echo "oclgrind: not installed"
  if [ "${CI:-}" = true ]; then
    exit 1
  fi
  echo "oclgrind: skipping the kernel checks (install the oclgrind package; CI=true makes this an error)"
  exit 0
fi
if [ ! -x "$bin" ]; then
  echo "oclgrind: no test binary at $bin" >&2
  exit 1
fi
if [ -n "$port" ] && [ ! -x "$port" ]; then
  echo "oclgrind: no portability binary at $port" >&2
  exit 1
fi

tmp=$(mktemp -d "${TMPDIR:-/tmp}/wavetex-oclgrind.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT INT TERM

# Oclgrind replaces the OpenCL runtime, so the tests see its one simulated
# device; their "opencl: testing device ..." (portability: "device [0] ...")
# lines say so.
echo "oclgrind: $(oclgrind --version 2>&1 | sed -n '/[0-9]/{p;q;}')"

# run_checked NAME BINARY [VAR=value ...]: runs BINARY under Oclgrind's
# checks with the environment given; prints what went wrong and returns 1
# when it failed, Oclgrind logged anything or an API call failed.
# Oclgrind reopens (truncates) the --log file for every cl_context, which
# would keep only the last context's messages: hand it a pipe on fd 3 instead.
# Failing API calls are reported on stderr, not in the log: capture that too.
run_checked() {
  name=$1
  target=$2
  shift 2
  log="$tmp/$name.log"
  err="$tmp/$name.stderr"
  : > "$log"
  echo "oclgrind: running $target"
  {
    (
      env "$@" oclgrind --data-races --check-api --uninitialized --log /dev/fd/3 "$target" \
        3>&1 1>&4 2>"$err" 4>&-
      echo $? > "$tmp/$name.rc"
    ) | cat > "$log"
  } 4>&1
  rc=$(cat "$tmp/$name.rc" 2>/dev/null || echo 127)

  failed=0
  if [ "$rc" -ne 0 ]; then
    echo "oclgrind: $target failed (exit $rc)"
    failed=1
  fi
  if [ -s "$err" ]; then
    echo "oclgrind: stderr of $target:"
    cat "$err"
    if grep -q "runtime error detected" "$err"; then
      echo "oclgrind: an OpenCL API call failed (see above)"
      failed=1
    fi
  fi
  if [ -s "$log" ]; then
    echo "oclgrind: diagnostics logged for $target:"
    cat "$log"
    failed=1
  fi
  if [ "$failed" -eq 0 ]; then
    echo "oclgrind: $target clean"
  fi
  return "$failed"
}

status=0
# WAVETEX_TEST_OCLGRIND=1 makes the tests skip the call that fails on purpose
# and give every device call a cl_context of its own.
run_checked check "$bin" CK_RUN_SUITE=opencl CK_FORK=no CK_DEFAULT_TIMEOUT=600 \
  WAVETEX_TEST_SMALL=1 WAVETEX_TEST_OCLGRIND=1 || status=1
run_checked check-interp "$bin" CK_RUN_SUITE=interp_opencl CK_FORK=no CK_DEFAULT_TIMEOUT=600 \
  WAVETEX_TEST_SMALL=1 WAVETEX_TEST_OCLGRIND=1 || status=1
if [ -n "$port" ]; then
  run_checked portability "$port" WAVETEX_TEST_SMALL=1 WAVETEX_TEST_OCLGRIND=1 || status=1
fi
if [ "$status" -eq 0 ]; then
  echo "oclgrind: clean"
fi
exit "$status"
