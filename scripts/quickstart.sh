#!/usr/bin/env bash
# The README's first command: installs, builds, and runs the paper's experiments at quick sizes
# (`cambench reproduce --quick`, about 2 minutes on 2 cores after the build): seeded banks of mixed
# threats, the DRQN trained on 1 and on 20 environments, a small hyperparameter grid, every policy on
# a held-out bank over 2 seeds, then the figures and tables — all in out/quickstart/ (replacing an
# earlier quickstart's results).
set -euo pipefail
cd "$(dirname "$0")/.."

cambench=$(bash scripts/build_cambench.sh)
out=out/quickstart
rm -rf "$out"
"$cambench" reproduce --quick --threads "$(nproc)" --out "$out"

echo "wrote $out: run/{episodes,summary,pairwise}.csv, figures/*.png, tables/summary.{md,tex}"
cat "$out/tables/summary.md"
