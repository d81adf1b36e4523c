#!/usr/bin/env bash
# Installs every Debian package cambench needs (design §3). Idempotent: packages already present are not
# touched and `apt-get update` runs only when something is missing and the package lists are stale.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libsundials-dev libnlopt-cxx-dev
  libbenchmark-dev libgtest-dev libgmock-dev
  libcli11-dev nlohmann-json3-dev
  python3 python3-matplotlib python3-numpy
  pybind11-dev python3-dev python3-venv python3-pip
  libopenmpi-dev openmpi-bin
)
# Optional oracles are not installed here; tests that use them skip when absent.
if [ "${CAMBENCH_WITH_ORACLES:-0}" = 1 ]; then
  packages+=(python3-poliastro python3-sgp4)
fi
# clang with libFuzzer and the sanitizer runtimes, for scripts/fuzz.sh (CI runs it).
if [ "${CAMBENCH_WITH_FUZZ:-0}" = 1 ]; then
  packages+=(clang libclang-rt-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# Try without refreshing first: the lists may be fresh enough. Refresh once only if that fails.
if ! $sudo apt-get install -y --no-install-recommends "${missing[@]}"; then
  $sudo apt-get update
  $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi
