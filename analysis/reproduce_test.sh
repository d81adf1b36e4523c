#!/usr/bin/env bash
# ctest: `cambench reproduce --quick` twice with the same seed, on 2 threads and on 1, gives the same
# CSVs, tables and encounter geometry byte for byte; its figures are valid images and every number in
# its tables is the CSVs' (check_reproduction.py).
set -euo pipefail
cambench=$1
python=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$cambench" reproduce --quick --threads 2 --quiet --python "$python" --out "$work/a"
"$cambench" reproduce --quick --threads 1 --quiet --python "$python" --out "$work/b"
"$python" "$here/check_reproduction.py" "$work/a"
cd "$work/a"
files=$(find . \( -name '*.csv' -o -name '*.md' -o -name '*.tex' -o -name 'geometry.json' -o -name '*.jsonl' \) | sort)
[ "$(echo "$files" | wc -l)" -ge 14 ] || { echo "expected more outputs: $files"; exit 1; }
for f in $files; do
  cmp -s "$f" "$work/b/$f" || { echo "differs between the two reproductions: $f"; exit 1; }
done
echo "ok: $(echo "$files" | wc -l) files identical"
