#!/usr/bin/env bash
# ctest: the one-decision table (analysis/one_decision.py) of a small run with a tiny trained DRQN:
# every policy's row, noop never burns and blind always does, the rule agrees with itself, the
# hindsight row with itself, and noop's agreement with hindsight is one minus hindsight's burn rate;
# a run without a blind burner, a truncated row and a field that is not a number are refused naming
# what is wrong (file, line, field), with no table written.
set -euo pipefail
cambench=$1
python=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
task=(--env max_decisions=1 --env first_decision_lead_s=3600 --env burn_cost=1)

"$cambench" generate --count 12 --seed 5 --param randomised=1 --param window_days=0.2 --out "$work/bank.jsonl" 2> /dev/null
"$cambench" train --policy 'drqn(hidden=8,batch=4,unroll=1,learning_starts=1,train_every=1,actions=0+75)' \
  --bank "$work/bank.jsonl" --episodes 6 "${task[@]}" --checkpoint-every 0 --no-timings --quiet \
  --out "$work/model.json" 2> /dev/null
"$cambench" run --bank "$work/bank.jsonl" --policy noop --policy 'blind(dv=0.1,direction=T,at_hours=0)' \
  --policy 'threshold(pc=1e-4,lead_hours=1000,max_burns=1)' --policy 'threshold(pc=1e-8,lead_hours=1000,max_burns=1)' \
  --policy "drqn(model=$work/model.json)" --seeds 0:1 "${task[@]}" --no-timings --quiet --out "$work/run" > /dev/null 2>&1
"$python" "$here/one_decision.py" "$work/run" > "$work/table.md"
"$python" - "$work/run/one_decision.csv" <<'PY'
import csv, sys
rows = {r["policy"]: r for r in csv.DictReader(open(sys.argv[1]))}
assert len(rows) == 6, list(rows)
hindsight = next(r for p, r in rows.items() if p.startswith("hindsight"))
noop, blind = rows["noop"], next(r for p, r in rows.items() if p.startswith("blind"))
rule = next(r for p, r in rows.items() if "pc=1e-4" in p)
assert all(int(r["n"]) == 24 for r in rows.values()), [r["n"] for r in rows.values()]
assert float(noop["burn_rate"]) == 0 and float(blind["burn_rate"]) == 1, (noop, blind)
assert float(rule["agree_rule"]) == 1 and float(hindsight["agree_hindsight"]) == 1
assert abs(float(noop["agree_hindsight"]) - (1 - float(hindsight["burn_rate"]))) < 1e-12
assert float(rule["closest_rule_pc"]) == 1e-4 and float(rule["agree_closest_rule"]) == 1
assert float(hindsight["return_mean"]) >= max(float(noop["return_mean"]), float(blind["return_mean"]))
PY
grep -q '^| noop | 24 | 0 |' "$work/table.md" || { cat "$work/table.md"; exit 1; }

"$cambench" run --bank "$work/bank.jsonl" --policy noop --policy 'threshold(pc=1e-4)' "${task[@]}" \
  --no-timings --quiet --out "$work/incomplete" > /dev/null 2>&1
refused() {  # refused DIR MESSAGE
  if "$python" "$here/one_decision.py" "$1" > /dev/null 2> "$work/err.txt"; then echo "$1 was accepted"; exit 1; fi
  grep -qF "$2" "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
  [ ! -e "$1/one_decision.csv" ] || { echo "$1: a table was written"; exit 1; }
}
mkdir "$work/truncated" "$work/malformed"
# The last row cut after its ninth field (dv_mps), as an interrupted write would leave it.
sed '$s/^\(\([^,]*,\)\{8\}[^,]*\),.*/\1/' "$work/run/episodes.csv" > "$work/truncated/episodes.csv"
refused "$work/incomplete" "needs noop, one blind(...) and threshold(pc=0.0001,...)"
refused "$work/truncated" "truncated/episodes.csv:121: field n_burns: missing (a truncated row?)"
sed '3s/,ok,[^,]*,/,ok,x,/' "$work/run/episodes.csv" > "$work/malformed/episodes.csv"
refused "$work/malformed" "malformed/episodes.csv:3: field return: 'x' is not a number"
echo "ok"
