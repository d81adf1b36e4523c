#!/usr/bin/env bash
# Regenerates results/ from a full `cambench reproduce` (design §14; about an hour on 2 cores): runs it
# in out/reproduce (kept: an interrupted run resumes there) and copies its small outputs — the
# summary, pairwise and training CSVs, the grid search, figures, tables, encounter geometry and
# provenance — into results/, replacing what it wrote before (results/one-decision/ and
# results/ablation/ are scripts/one_decision_task.sh's and scripts/drqn_ablation.sh's, and stay).
# results/ is never edited by hand.
set -euo pipefail
cd "$(dirname "$0")/.."

cambench=$(bash scripts/build_cambench.sh)
out=${CAMBENCH_REPRODUCE_DIR:-out/reproduce}
"$cambench" reproduce --threads "$(nproc)" --out "$out"

rm -rf results/run results/sweep results/drqn-*env results/figures results/tables results/geometry.json \
  results/reproduce.json
mkdir -p results/run results/sweep
cp "$out"/run/{summary.csv,pairwise.csv,provenance.json} results/run/
for d in "$out"/drqn-*env; do
  mkdir -p "results/$(basename "$d")"
  cp "$d/training.csv" "results/$(basename "$d")/"
done
cp "$out"/sweep/sweep.csv results/sweep/
cp -r "$out"/figures "$out"/tables results/
cp "$out"/geometry.json "$out"/reproduce.json results/
echo "results/ regenerated from $out"
