#!/usr/bin/env bash
# The one-decision task of docs/drqn.md ("The one-decision task"): one observation an hour
# before the first nominal TCA, then burn or coast to the end. Trains the DRQN in a few
# configurations (several training seeds each) on a randomised bank, evaluates every model with the
# Pc-threshold rules, noop and a blind burner on a held-out bank, and writes the agreement table
# (analysis/one_decision.py) into results/one-decision/. About 40 minutes on 2 cores; the folder OUT
# (default out/one-decision) is kept, and a second run reuses its finished trainings.
#
# Usage: scripts/one_decision_task.sh [OUT]
#   CAMBENCH_OD_EPISODES (default 4000), CAMBENCH_OD_SEEDS (default 0:2)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

cambench=$(bash scripts/build_cambench.sh)
out=${1:-out/one-decision}
episodes=${CAMBENCH_OD_EPISODES:-4000}
seeds=${CAMBENCH_OD_SEEDS:-0:2}
threads=$(nproc)
mkdir -p "$out"
cd "$out"

# Banks: training, validation and held-out, from the randomised generator (threats and harmless
# passes), disjoint by seed.
[ -f train.jsonl ] || "$cambench" generate --count 1000 --seed 11 --param randomised=1 --threads "$threads" --out train.jsonl
[ -f val.jsonl ] || "$cambench" generate --count 300 --seed 12 --param randomised=1 --threads "$threads" --out val.jsonl
[ -f heldout.jsonl ] || "$cambench" generate --count 1000 --seed 13 --param randomised=1 --threads "$threads" --out heldout.jsonl

task=(--env max_decisions=1 --env first_decision_lead_s=3600 --env burn_cost=1)
# name | drqn parameters | extra environment keys (training and evaluation)
configurations=(
  "grid|train_every=1|"
  "two-actions|train_every=1,explore=factored,actions=0+75|"
  "two-actions-mse|train_every=1,explore=factored,actions=0+75,huber=1000|"
  "two-actions-rescaled|train_every=1,explore=factored,actions=0+75,value_rescale=1,reward_scale=1,huber=1000,lr=3e-4|"
  "two-actions-rescaled-no-noise|train_every=1,explore=factored,actions=0+75,value_rescale=1,reward_scale=1,huber=1000,lr=3e-4|noise=off"
)

rules=(--policy noop --policy "blind(dv=0.1,direction=T,at_hours=0)")
for pc in 1e-2 1e-3 1e-4 1e-5 1e-6 1e-8 1e-10 1e-15 1e-30; do
  rules+=(--policy "threshold(pc=$pc,dv=0.1,direction=T,lead_hours=1000,max_burns=1)")
done

for entry in "${configurations[@]}"; do
  IFS='|' read -r name params extra <<< "$entry"
  env=("${task[@]}")
  [ -z "$extra" ] || env+=(--env "$extra")
  if [ ! -f "$name/seeds.csv" ]; then
    "$cambench" train --policy "drqn($params)" --bank train.jsonl --episodes "$episodes" --seeds "$seeds" \
      "${env[@]}" --eval-bank val.jsonl --eval-every $((episodes / 8)) --checkpoint-every 0 \
      --threads "$threads" --no-timings --quiet --out "$name/model.json"
  fi
  models=()
  for m in "$name"/seed-*/model.json; do models+=(--policy "drqn(model=$m)"); done
  "$cambench" run --bank heldout.jsonl "${rules[@]}" "${models[@]}" "${env[@]}" --threads "$threads" \
    --no-timings --quiet --out "run-$name" > /dev/null
  /usr/bin/python3 "$root/analysis/one_decision.py" "run-$name" > "run-$name/one_decision.md"
done

mkdir -p "$root/results/one-decision"
for entry in "${configurations[@]}"; do
  IFS='|' read -r name _ _ <<< "$entry"
  cp "run-$name/one_decision.csv" "$root/results/one-decision/$name.csv"
  mkdir -p "$root/results/one-decision/$name"
  for d in "$name"/seed-*; do cp "$d/eval.csv" "$root/results/one-decision/$name/$(basename "$d")-eval.csv"; done
  # The last fifth of each training: the Q of the actions taken against the discounted return that
  # followed (scaled units; for value_rescale, h^-1 of the output), and the share of episodes burning.
  /usr/bin/python3 - "$name" "$root/results/one-decision/$name/training_tail.csv" <<'PY'
import csv, glob, sys
name, out = sys.argv[1], sys.argv[2]
with open(out, "w", newline="") as f:
    w = csv.writer(f, lineterminator="\n")
    w.writerow(["seed", "episodes", "q_taken_mean", "discounted_return_mean", "burn_share"])
    for path in sorted(glob.glob(name + "/seed-*/training.csv")):
        rows = list(csv.DictReader(open(path)))
        tail = rows[len(rows) - len(rows) // 5:]
        mean = lambda key: sum(float(r[key]) for r in tail) / len(tail)
        w.writerow([path.split("/")[1][5:], len(tail), f"{mean('q_taken'):.6g}",
                    f"{mean('discounted_return'):.6g}", f"{sum(int(r['burns']) > 0 for r in tail) / len(tail):.6g}"])
PY
  echo "## $name"
  cat "run-$name/one_decision.md"
done
echo "results/one-decision/ regenerated from $out"
