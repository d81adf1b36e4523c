#!/usr/bin/env bash
# The README's first command: installs, builds, and runs the worked example — a one-day J2
# propagation of a LEO satellite — writing a CSV and a figure to out/quickstart/.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
cmake --preset release > /dev/null
cmake --build --preset release -j "${CAMBENCH_JOBS:-$(nproc)}" --target cambench
mkdir -p out/quickstart

cambench=build/release/bench/cambench
# A 7000 km circular orbit inclined 45 degrees, one day under J2, a row every 5 minutes.
"$cambench" propagate --state 7000000,0,0,0,5335.865,5335.865 --duration 86400 --step 300 \
  --force-model j2 > out/quickstart/propagate.csv.tmp
mv out/quickstart/propagate.csv.tmp out/quickstart/propagate.csv
/usr/bin/python3 analysis/plot_trajectory.py out/quickstart/propagate.csv out/quickstart/trajectory.png

echo "wrote out/quickstart/propagate.csv ($(($(wc -l < out/quickstart/propagate.csv) - 1)) rows) and out/quickstart/trajectory.png"
head -n 3 out/quickstart/propagate.csv
echo "..."
tail -n 1 out/quickstart/propagate.csv
