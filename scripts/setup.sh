#!/usr/bin/env bash
# Install what wavetex needs to build, test and benchmark, from Debian's packages
# (imagemagick: `convert`, the peer that scripts/bench_interp.sh and `bench trade`
# compare with; gnuplot-nox: the plot of `bench trade --plot`; abigail-tools:
# abidw and abidiff, for make abi-check; clang and libclang-rt-dev: libFuzzer
# and the sanitizers' runtimes, for make fuzz).
# Idempotent: when every package is already present it only checks and exits.
# Usage: scripts/setup.sh            (needs root or sudo when something is missing)
set -euo pipefail

PACKAGES=(
  build-essential pkg-config
  ocl-icd-opencl-dev opencl-headers pocl-opencl-icd clinfo oclgrind
  libopenimageio-dev openimageio-tools
  check
  python3-numpy python3-pywt
  imagemagick gnuplot-nox
  abigail-tools
  clang libclang-rt-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null 2>&1 || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
