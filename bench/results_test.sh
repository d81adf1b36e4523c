#!/usr/bin/env bash
# ctest: results/ is what its own files say. The study's table (results/tables/study.md and .csv) is
# written again from results/study/ by analysis/reproduce_study.py and must be the same bytes; and
# the declared configuration's kept models (results/models/, gzipped) are unpacked and played on the
# first two study scenarios (the held-out bank's, regenerated from reproduce.json's seed), where they
# must give the episodes results/study/episodes.csv recorded for them.
#
# Usage: results_test.sh CAMBENCH PYTHON RESULTS_DIR ANALYSIS_DIR
set -euo pipefail
cambench=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
python=$2
results=$(cd "$3" && pwd)
analysis=$(cd "$4" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAILED: $*"; exit 1; }

# 1. The study's table, again from its episodes.
mkdir -p "$work/table"
cp -r "$results/study" "$work/table/study"
"$python" "$analysis/reproduce_study.py" "$work/table"
for f in study.md study.csv; do
  cmp -s "$work/table/tables/$f" "$results/tables/$f" ||
    fail "results/tables/$f is not what analysis/reproduce_study.py writes from results/study/"
done

# 2. The kept models play the recorded episodes.
cd "$work"
models=()
while IFS= read -r gz; do
  rel=${gz#"$results"/models/}
  rel=${rel%.gz}
  mkdir -p "$(dirname "$rel")"
  gunzip -c "$gz" > "$rel"
  models+=(--policy "drqn(model=$rel)")
done < <(find "$results/models" -name 'model.json.gz' | sort)
[ "${#models[@]}" -ge 2 ] || fail "results/models/ holds no model.json.gz"
seed=$("$python" -c 'import json, sys; print(json.load(open(sys.argv[1]))["seed"] + 2)' "$results/reproduce.json")
"$cambench" generate --count 2 --seed "$seed" --param randomised=1 --out heldout.jsonl
"$cambench" run --bank heldout.jsonl "${models[@]}" --preset paper --no-timings --quiet --out run > /dev/null
"$python" - "$work/run/episodes.csv" "$results/study/episodes.csv" <<'PY'
import csv, sys
mine, recorded = (list(csv.DictReader(open(p, newline=""))) for p in sys.argv[1:])
by_key = {(r["policy"], r["scenario_id"], r["seed"]): r for r in recorded}
for r in mine:
    key = (r["policy"], r["scenario_id"], r["seed"])
    if key not in by_key:
        sys.exit(f"FAILED: results/study/episodes.csv has no episode {key}")
    ref = by_key[key]
    # Exact counts; returns and dv to 1e-9 relative (another CPU's vector code may round otherwise).
    for c in ("status", "n_burns", "collision", "thresholds_met", "n_decisions"):
        if r[c] != ref[c]:
            sys.exit(f"FAILED: {key}: {c} {r[c]}, results/study/episodes.csv {ref[c]}")
    for c in ("return", "dv_mps", "pc_total"):
        a, b = float(r[c]), float(ref[c])
        if abs(a - b) > 1e-9 * max(1.0, abs(b)):
            sys.exit(f"FAILED: {key}: {c} {a!r}, results/study/episodes.csv {b!r}")
print(f"ok: {len(mine)} episodes of the kept models as recorded")
PY
echo "ok: the study table is its episodes'; $(( ${#models[@]} / 2 )) models in results/models/"
