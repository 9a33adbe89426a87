#!/bin/sh
# Runs the OpenCL Check suite (small sizes) under Oclgrind, which checks the
# kernels for data races, out-of-bounds and uninitialised accesses and the
# host code for OpenCL API misuse.
# Usage: sh tests/oclgrind.sh BUILD/check_wavetex
# Fails when the tests fail, Oclgrind logged anything (the log is printed) or
# it reported a failing OpenCL API call.
# Without oclgrind: a notice and success, except under CI=true (failure).
set -u
bin=${1:?usage: sh tests/oclgrind.sh BUILD/check_wavetex}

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

tmp=$(mktemp -d "${TMPDIR:-/tmp}/wavetex-oclgrind.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT INT TERM
log="$tmp/oclgrind.log"
err="$tmp/stderr"
: > "$log"

# Oclgrind replaces the OpenCL runtime, so the tests see its one simulated
# device; their "opencl: testing device ..." lines say so.
echo "oclgrind: $(oclgrind --version 2>&1 | sed -n '/[0-9]/{p;q;}') on $bin"
# Oclgrind reopens (truncates) the --log file for every cl_context, which
# would keep only the last context's messages: hand it a pipe on fd 3 instead.
# Failing API calls are reported on stderr, not in the log: capture that too.
# WAVETEX_TEST_OCLGRIND=1 makes the tests skip the call that fails on purpose.
{
  (
    CK_RUN_SUITE=opencl CK_FORK=no CK_DEFAULT_TIMEOUT=600 WAVETEX_TEST_SMALL=1 \
      WAVETEX_TEST_OCLGRIND=1 \
      oclgrind --data-races --check-api --uninitialized --log /dev/fd/3 "$bin" \
      3>&1 1>&4 2>"$err" 4>&-
    echo $? > "$tmp/rc"
  ) | cat > "$log"
} 4>&1
rc=$(cat "$tmp/rc" 2>/dev/null || echo 127)

status=0
if [ "$rc" -ne 0 ]; then
  echo "oclgrind: test binary failed (exit $rc)"
  status=1
fi
if [ -s "$err" ]; then
  echo "oclgrind: stderr of the run:"
  cat "$err"
  if grep -q "runtime error detected" "$err"; then
    echo "oclgrind: an OpenCL API call failed (see above)"
    status=1
  fi
fi
if [ -s "$log" ]; then
  echo "oclgrind: diagnostics logged:"
  cat "$log"
  status=1
fi
if [ "$status" -eq 0 ]; then
  echo "oclgrind: clean"
fi
exit "$status"
