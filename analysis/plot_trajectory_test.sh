#!/usr/bin/env bash
# ctest: `cambench propagate` piped into analysis/plot_trajectory.py gives a valid PNG, and a malformed
# CSV is rejected with its line number.
set -euo pipefail
cambench=$1
python=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$cambench" propagate --state 7000000,0,0,0,7546,0 --duration 6000 --step 600 > "$work/t.csv"
"$python" "$here/plot_trajectory.py" "$work/t.csv" "$work/t.png"
[ "$(head -c 8 "$work/t.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || { echo "not a PNG"; exit 1; }
[ "$(stat -c %s "$work/t.png")" -gt 10000 ] || { echo "PNG suspiciously small"; exit 1; }

printf 't_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n0,1,2,3,4,5,6\n60,1,2,x,4,5,6\n' > "$work/bad.csv"
if "$python" "$here/plot_trajectory.py" "$work/bad.csv" "$work/bad.png" 2> "$work/err.txt"; then
  echo "malformed CSV was accepted"; exit 1
fi
grep -q "bad.csv:3: field z_m: 'x' is not a number" "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
[ ! -e "$work/bad.png" ] || { echo "a figure was written for bad input"; exit 1; }
echo "ok"
