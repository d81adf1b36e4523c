#!/usr/bin/env bash
# ctest: the ablation table (analysis/drqn_ablation.py) of a small folder laid out as
# scripts/drqn_ablation.sh lays it out (two tiny configurations of two training seeds, the controls):
# one row per configuration and control, the declared one the best on validation, the trainings' Q
# against their returns, noop never burns
# and meets every threshold exactly in the harmless episodes, blind burns in all of them, the aim
# column agrees with its four conditions, and the counts match the runs; a missing controls run and
# a truncated episodes.csv are refused naming what is wrong, with no table written.
set -euo pipefail
cambench=$(realpath "$1")
python=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

"$cambench" generate --count 8 --seed 5 --param randomised=1 --param window_days=0.2 --out train.jsonl 2> /dev/null
"$cambench" generate --count 3 --seed 6 --param randomised=1 --param window_days=0.2 --out val.jsonl 2> /dev/null
"$cambench" generate --count 10 --seed 7 --param randomised=1 --param window_days=0.2 --out heldout.jsonl 2> /dev/null
printf '%s\n' "small|hidden=8,batch=4,unroll=4,learning_starts=1|" "clip|hidden=8,batch=4,unroll=4,learning_starts=1,lr=1e-2|deviation_clip=2" \
  > configurations.txt
while IFS='|' read -r name params extra; do
  env=(--preset paper)
  [ -z "$extra" ] || env+=(--env "$extra")
  "$cambench" train --policy "drqn($params)" --bank train.jsonl --episodes 4 --seeds 1:2 "${env[@]}" \
    --eval-bank val.jsonl --eval-every 4 --checkpoint-every 0 --no-timings --quiet --out "$name/model.json" 2> /dev/null
  "$cambench" run --bank heldout.jsonl --policy "drqn(model=$name/seed-1/model.json)" \
    --policy "drqn(model=$name/seed-2/model.json)" "${env[@]}" --no-timings --quiet --out "run-$name" > /dev/null 2>&1
done < configurations.txt
"$cambench" run --bank heldout.jsonl --policy noop --policy threshold --policy blind --preset paper --no-timings \
  --quiet --out run-controls > /dev/null 2>&1

"$python" "$here/drqn_ablation.py" . table > table.md
"$python" - table/ablation.csv small/seed-1/eval.csv small/seed-2/eval.csv clip/seed-1/eval.csv clip/seed-2/eval.csv <<'PY'
import csv, sys
rows = {r["configuration"]: r for r in csv.DictReader(open(sys.argv[1]))}
assert list(rows) == ["small", "clip", "noop", "threshold", "blind"], list(rows)
f = lambda r, c: float(r[c])
def last_return(path):
    return float(list(csv.DictReader(open(path)))[-1]["return_mean"])
val = {"small": (last_return(sys.argv[2]) + last_return(sys.argv[3])) / 2,
       "clip": (last_return(sys.argv[4]) + last_return(sys.argv[5])) / 2}
for name in val:
    assert abs(f(rows[name], "val_return") - val[name]) < 1e-9 * (1 + abs(val[name])), (name, rows[name])
    assert rows[name]["models"] == "2" and rows[name]["n"] == "20", rows[name]
def tail_mean(path, column):  # 4 episodes: the whole training is its "last fifth"
    values = [float(r[column]) for r in csv.DictReader(open(path))]
    return sum(values) / len(values)
for column in ("q_taken", "discounted_return"):
    want = (tail_mean("small/seed-1/training.csv", column) + tail_mean("small/seed-2/training.csv", column)) / 2
    assert abs(f(rows["small"], column + "_tail") - want) < 1e-12, (column, rows["small"], want)
declared = [n for n, r in rows.items() if r["declared"] == "1"]
assert declared == [max(val, key=lambda n: (val[n], n == "small"))], (declared, val)
noop, threshold, blind = rows["noop"], rows["threshold"], rows["blind"]
assert noop["n"] == "10" and f(noop, "harmless_burn_rate") == 0 and f(noop, "dv_mean_mps") == 0
assert f(noop, "thresholds_met_rate") == int(noop["harmless_episodes"]) / 10, noop
assert int(noop["harmless_episodes"]) > 0 and f(blind, "harmless_burn_rate") == 1, blind
assert rows["clip"]["change"] == "hidden=8,batch=4,unroll=4,learning_starts=1,lr=1e-2, env deviation_clip=2"
for r in rows.values():
    aim = (f(r, "collision_rate") <= f(threshold, "collision_rate") and f(r, "harmless_burn_rate") <= 0.25
           and f(r, "thresholds_met_rate") >= 0.8 and f(r, "dv_mean_mps") <= 1)
    assert r["meets_aim"] == str(int(aim)), r
    assert f(r, "return_mean_ci_low") <= f(r, "return_mean") <= f(r, "return_mean_ci_high"), r
PY
[ "$(grep -c '^| ' table.md)" = 6 ] || { cat table.md; exit 1; }
grep -q '(declared)' table.md || { cat table.md; exit 1; }

refused() {  # refused DIR MESSAGE
  if "$python" "$here/drqn_ablation.py" "$1" "$1/table" > /dev/null 2> err.txt; then echo "$1 was accepted"; exit 1; fi
  grep -qF "$2" err.txt || { cat err.txt; exit 1; }
  [ ! -e "$1/table/ablation.csv" ] || { echo "$1: a table was written"; exit 1; }
}
mkdir no-controls truncated
cp -r configurations.txt small clip run-small run-clip no-controls/
cp -r configurations.txt small clip run-small run-clip run-controls truncated/
refused no-controls "no-controls/run-controls/episodes.csv does not exist"
# The last row cut after its ninth field (dv_mps), as an interrupted write would leave it.
sed -i '$s/^\(\([^,]*,\)\{8\}[^,]*\),.*/\1/' truncated/run-clip/episodes.csv
refused truncated "truncated/run-clip/episodes.csv:21: field n_burns: missing (a truncated row?)"
echo "ok"
