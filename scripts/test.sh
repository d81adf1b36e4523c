#!/usr/bin/env bash
# The README's test command: installs what cambench needs (Debian packages), configures, builds and
# runs the whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
cmake --preset release
cmake --build --preset release -j "${CAMBENCH_JOBS:-$(nproc)}"
ctest --preset release
