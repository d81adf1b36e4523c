#!/usr/bin/env bash
# ctest: two tiny trainings with evaluation (cambench train --seeds --eval-bank) drawn by
# analysis/training_diagnostics.py give three valid PNGs; a malformed eval.csv is rejected naming the
# file and the field.
set -euo pipefail
cambench=$1
python=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$cambench" generate --count 2 --seed 1 --param window_days=0.2 --out "$work/bank.jsonl" 2> /dev/null
"$cambench" generate --count 2 --seed 2 --param window_days=0.2 --out "$work/validation.jsonl" 2> /dev/null
"$cambench" train --policy 'drqn(hidden=8,batch=4,unroll=4,learning_starts=1)' --bank "$work/bank.jsonl" \
  --episodes 6 --seeds 0:1 --eval-bank "$work/validation.jsonl" --eval-every 3 --checkpoint-every 0 \
  --no-timings --quiet --out "$work/train/model.json" 2> /dev/null
"$python" "$here/training_diagnostics.py" "$work/train" "$work/figures"
for f in learning_curve overestimation actions; do
  png="$work/figures/$f.png"
  [ "$(head -c 8 "$png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || { echo "$f: not a PNG"; exit 1; }
  [ "$(stat -c %s "$png")" -gt 10000 ] || { echo "$f: PNG suspiciously small"; exit 1; }
done

sed -i '3s/^\([0-9]*\),[^,]*,/\1,x,/' "$work/train/seed-1/eval.csv"
if "$python" "$here/training_diagnostics.py" "$work/train" "$work/bad" 2> "$work/err.txt"; then
  echo "malformed eval.csv was accepted"; exit 1
fi
grep -q "seed-1/eval.csv: field return_mean: 'x' is not a number" "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
echo "ok"
