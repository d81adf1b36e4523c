#!/usr/bin/env bash
# What the scripts here share: installs the Debian packages that are missing (setup.sh), configures and
# builds the release `cambench`, and prints its absolute path on stdout (the build's output goes to
# stderr). Usage: cambench=$(bash scripts/build_cambench.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh >&2
cmake --preset release > /dev/null
cmake --build --preset release -j "${CAMBENCH_JOBS:-$(nproc)}" --target cambench >&2
echo "$(pwd)/build/release/bench/cambench"
