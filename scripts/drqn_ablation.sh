#!/usr/bin/env bash
# The DRQN ablation of docs/drqn.md ("Ablation"): from the paper's defaults, one factor at a
# time, several training seeds each, on the full task (preset paper, the randomised bank of
# `cambench reproduce`). Every model is evaluated greedily on a validation bank (eval.csv, which picks
# the declared configuration) and on a held-out bank beside the controls; analysis/drqn_ablation.py
# writes the table into results/ablation/. About 80 minutes on 2 cores with the defaults; the folder
# OUT (default out/ablation) is kept, and a second run reuses its finished trainings and runs.
#
# Usage: scripts/drqn_ablation.sh [OUT]
#   CAMBENCH_ABL_EPISODES (default 200, the paper's budget), CAMBENCH_ABL_SEEDS (default 1:5),
#   CAMBENCH_ABL_EVAL_EVERY (validation every K episodes; default: before and after training),
#   CAMBENCH_ABL_HELDOUT (held-out scenarios, default 300: the first of reproduce's 1,000),
#   CAMBENCH_ABL_ONLY (a configuration's name: only it, its seeds side by side, e.g. the declared one
#   at a larger budget; needs CAMBENCH_ABL_RESULTS), CAMBENCH_ABL_RESULTS (default results/ablation)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

out=${1:-out/ablation}
episodes=${CAMBENCH_ABL_EPISODES:-200}
seeds=${CAMBENCH_ABL_SEEDS:-1:5}
heldout=${CAMBENCH_ABL_HELDOUT:-300}
eval_every=${CAMBENCH_ABL_EVAL_EVERY:-$episodes}
only=${CAMBENCH_ABL_ONLY:-}
results=$root/${CAMBENCH_ABL_RESULTS:-results/ablation}
lanes=$(nproc)
threads=1  # per configuration: the lanes run configurations side by side
if [ -n "$only" ] && [ -z "${CAMBENCH_ABL_RESULTS:-}" ]; then
  echo "drqn_ablation.sh: CAMBENCH_ABL_ONLY needs CAMBENCH_ABL_RESULTS (a folder of its own: results/ablation/ holds the whole table)" >&2
  exit 2
fi
cambench=$(bash scripts/build_cambench.sh)
mkdir -p "$out"
cd "$out"

# Banks: reproduce's training and held-out banks (master seed 2023: seeds 2024 and 2025), and a
# validation bank disjoint from both.
[ -f train.jsonl ] || "$cambench" generate --count 200 --seed 2024 --param randomised=1 --out train.jsonl
[ -f val.jsonl ] || "$cambench" generate --count 100 --seed 2031 --param randomised=1 --out val.jsonl
[ -f heldout.jsonl ] || "$cambench" generate --count "$heldout" --seed 2025 --param randomised=1 --out heldout.jsonl

# name | drqn parameters (one factor changed from the defaults) | environment keys
configurations=(
  "paper||"
  "explore-factored|explore=factored|"
  "time-limit-bootstrap|time_limit=bootstrap|"
  "prev-action|prev_action=1|"
  "replay-transitions|replay_unit=transitions|"
  "double-dqn|double_dqn=1|"
  "reward-scale-0.001|reward_scale=0.001|"
  "value-rescale|value_rescale=1|"
  "lr-1e-3|lr=1e-3|"
  "tau-0.01|tau=0.01|"
  "deviation-clip-1||deviation_clip=1"
  "q-init-neg1|q_init=-1|"
  "q-max-0|q_max=0|"
  "q-max-0-q-init-neg1|q_max=0,q_init=-1|"
  "q-max-0-tau-0.01|q_max=0,tau=0.01|"
)
printf '%s\n' "${configurations[@]}" > configurations.txt
if [ -n "$only" ]; then
  if ! grep -q "^$only|" configurations.txt; then
    echo "drqn_ablation.sh: CAMBENCH_ABL_ONLY=$only is not a configuration; they are: $(cut -d'|' -f1 configurations.txt | tr '\n' ' ')" >&2
    exit 2
  fi
  threads=$lanes  # its seeds side by side
  lanes=1
fi

# One configuration: its trainings and then its held-out run, on $threads threads.
configuration() {
  local name=$1 params=$2 extra=$3
  local env=(--preset paper)
  [ -z "$extra" ] || env+=(--env "$extra")
  if [ ! -f "$name/seeds.csv" ]; then
    "$cambench" train --policy "drqn($params)" --bank train.jsonl --episodes "$episodes" --seeds "$seeds" \
      "${env[@]}" --eval-bank val.jsonl --eval-every "$eval_every" --checkpoint-every 0 \
      --threads "$threads" --no-timings --quiet --out "$name/model.json"
  fi
  local models=()
  for m in "$name"/seed-*/model.json; do models+=(--policy "drqn(model=$m)"); done
  "$cambench" run --bank heldout.jsonl "${models[@]}" "${env[@]}" --threads "$threads" --no-timings \
    --quiet --out "run-$name" > /dev/null
}

# The controls, on the same held-out episodes (seed 0).
controls() {
  "$cambench" run --bank heldout.jsonl --policy noop --policy threshold --policy random --policy blind \
    --preset paper --threads 1 --no-timings --quiet --out run-controls > /dev/null
}

# Two (nproc) lanes, each a configuration at a time; a failure stops the script.
pids=()
launch() {
  while [ "$(jobs -rp | wc -l)" -ge "$lanes" ]; do wait -n; done
  "$@" &
  pids+=($!)
}
launch controls
for entry in "${configurations[@]}"; do
  IFS='|' read -r name params extra <<< "$entry"
  [ -z "$only" ] || [ "$name" = "$only" ] || continue
  launch configuration "$name" "$params" "$extra"
done
for pid in "${pids[@]}"; do wait "$pid"; done

mkdir -p "$results"
/usr/bin/python3 "$root/analysis/drqn_ablation.py" . "$results"
for entry in "${configurations[@]}"; do
  IFS='|' read -r name _ _ <<< "$entry"
  [ -d "$name" ] || continue
  mkdir -p "$results/$name"
  for d in "$name"/seed-*; do cp "$d/eval.csv" "$results/$name/$(basename "$d")-eval.csv"; done
  [ -z "$only" ] || /usr/bin/python3 "$root/analysis/training_diagnostics.py" "$name" "$results/$name" > /dev/null
done
cat "$results/ablation.md"
echo "${results#"$root"/}/ regenerated from $out"
