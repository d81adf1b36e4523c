#!/usr/bin/env bash
# ctest: a small `cambench run` drawn by analysis/plot_episodes.py gives a valid PNG; a malformed
# table is rejected with its line number and leaves no figure.
set -euo pipefail
cambench=$1
python=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$cambench" generate --count 3 --seed 1 --param window_days=0.1 --out "$work/bank.jsonl" 2> /dev/null
"$cambench" run --bank "$work/bank.jsonl" --policy noop --policy 'noop(wait_days=-1)' --seeds 0:1 \
  --quiet --out "$work/run" 2> /dev/null
"$python" "$here/plot_episodes.py" "$work/run/episodes.csv" "$work/e.png"
[ "$(head -c 8 "$work/e.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || { echo "not a PNG"; exit 1; }
[ "$(stat -c %s "$work/e.png")" -gt 10000 ] || { echo "PNG suspiciously small"; exit 1; }

{ head -n 2 "$work/run/episodes.csv"; head -n 2 "$work/run/episodes.csv" | tail -n 1 | sed 's/,ok,[^,]*,/,ok,x,/'; } > "$work/bad.csv"
if "$python" "$here/plot_episodes.py" "$work/bad.csv" "$work/bad.png" 2> "$work/err.txt"; then
  echo "malformed table was accepted"; exit 1
fi
grep -q "bad.csv:3: field return: 'x' is not a number" "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
[ ! -e "$work/bad.png" ] || { echo "a figure was written for bad input"; exit 1; }
echo "ok"
