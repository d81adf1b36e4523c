#!/usr/bin/env bash
# Regenerates results/ from a full `cambench reproduce` (design §14; about 45 minutes on 2 cores): runs
# it in out/reproduce (kept: an interrupted run resumes there) and copies its small outputs — the
# summary, pairwise and configuration CSVs of the benchmark and of the study (whose episodes too),
# every training.csv and seeds.csv, the grid search, figures, tables, encounter geometry and
# provenance — into results/, and the declared configuration's models, gzipped, into
# results/models/, replacing what it wrote before (results/one-decision/ and results/ablation/ are
# scripts/one_decision_task.sh's and scripts/drqn_ablation.sh's, and stay). results/ is never edited
# by hand.
set -euo pipefail
cd "$(dirname "$0")/.."

cambench=$(bash scripts/build_cambench.sh)
out=${CAMBENCH_REPRODUCE_DIR:-out/reproduce}
"$cambench" reproduce --threads "$(nproc)" --out "$out"

rm -rf results/run results/study results/sweep results/drqn-*env* results/figures results/tables \
  results/models results/geometry.json results/reproduce.json
mkdir -p results/run results/study results/sweep
cp "$out"/run/{summary.csv,pairwise.csv,provenance.json} results/run/
cp "$out"/study/{episodes.csv,summary.csv,pairwise.csv,configurations.csv,provenance.json} results/study/
for d in "$out"/study/drawn-*-noop; do
  mkdir -p "results/study/$(basename "$d")"
  cp "$d"/{episodes.csv,summary.csv} "results/study/$(basename "$d")/"
done
for d in "$out"/drqn-*; do
  (cd "$out" && find "$(basename "$d")" \( -name training.csv -o -name seeds.csv \) -not -path '*/checkpoints/*') |
    while read -r f; do
      mkdir -p "results/$(dirname "$f")"
      cp "$out/$f" "results/$f"
    done
done
# The declared configuration's models, one per training seed: gzip -n, so that the same model
# gives the same bytes.
for m in "$out"/drqn-*env-declared/seed-*/model.json; do
  rel=${m#"$out"/}
  mkdir -p "results/models/$(dirname "$rel")"
  gzip -9 -n -c "$m" > "results/models/$rel.gz"
done
cp "$out"/sweep/sweep.csv results/sweep/
cp -r "$out"/figures "$out"/tables results/
cp "$out"/geometry.json "$out"/reproduce.json results/
echo "results/ regenerated from $out"
