#!/usr/bin/env bash
# Installs what plumb needs from Debian 12 packages, and nothing when all is
# there (idempotent, quiet). Works on a bare Debian 12 (debootstrap minbase).
# Usage: scripts/setup.sh [--tests]
#   (no flag)  build and run plumb, including `plumb demo`: compiler, CMake,
#              make, the libraries, gnuplot (the report's figures)
#   --tests    also what ./scripts/dev test builds and runs: GoogleTest and
#              Google Benchmark (PLUMB_BUILD_TESTS, PLUMB_BUILD_BENCHMARKS),
#              the Cortex-M4F cross compiler with newlib and QEMU to run
#              its image (PLUMB_BUILD_FIRMWARE_CROSS), Chromium with fonts (the
#              report's browser tests), Clang with libFuzzer and LLVM's
#              symbolizer (the sanitizer build and the fuzzers,
#              PLUMB_BUILD_FUZZERS, docs/testing.md); the Python module's
#              headers, pybind11 and pytest (PLUMB_BUILD_PYTHON, docs/python.md);
#              and for the benchmark scripts in bench/: hyperfine,
#              /usr/bin/time, Python 3 with NumPy
set -euo pipefail

packages=(g++ cmake make pkg-config libeigen3-dev libboost-dev libcli11-dev nlohmann-json3-dev libfmt-dev
          libgeographiclib-dev gnuplot-nox)
if [[ "${1:-}" == "--tests" ]]; then
  packages+=(googletest libgtest-dev libbenchmark-dev gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm
             chromium fonts-liberation poppler-utils clang libclang-rt-14-dev llvm hyperfine time python3 python3-numpy
             python3-dev pybind11-dev python3-pytest)
elif [[ -n "${1:-}" ]]; then
  echo "usage: scripts/setup.sh [--tests]" >&2
  exit 2
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

echo "setup: installing ${missing[*]}" >&2
SUDO=""
[[ $(id -u) -ne 0 ]] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq >/dev/null
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
