#!/usr/bin/env bash
# The README's first command: installs, builds, and runs a quick end-to-end benchmark — a seeded
# bank of 30 generated conjunction scenarios (1 day, 3 debris, J2), every built-in policy over 2
# seeds with the paper's noisy observations — writing the result tables and a figure to
# out/quickstart/ (replacing an earlier quickstart's results).
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
cmake --preset release > /dev/null
cmake --build --preset release -j "${CAMBENCH_JOBS:-$(nproc)}" --target cambench
out=out/quickstart
mkdir -p "$out"

cambench=build/release/bench/cambench
# The default bank: the generator's defaults (SPEC §10) and a fixed seed, so every machine gets the
# same 30 scenarios byte for byte.
"$cambench" generate --count 30 --seed 2023 --threads "$(nproc)" --out "$out/bank.jsonl"
rm -rf "$out/run"
"$cambench" run --bank "$out/bank.jsonl" --policy noop --policy threshold --policy nlopt --policy cem \
  --seeds 0:1 --threads "$(nproc)" --preset paper --out "$out/run"
/usr/bin/python3 analysis/plot_episodes.py "$out/run/episodes.csv" "$out/episodes.png"

echo "wrote $out/run/{episodes,summary,pairwise}.csv, provenance.json and $out/episodes.png"
cut -d, -f1-4,8,11-14 "$out/run/summary.csv" | column -t -s,
