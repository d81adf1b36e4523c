#!/usr/bin/env bash
# ctest: `cambench reproduce --quick` twice with the same seed gives the same CSVs, tables, encounter
# geometry and models byte for byte (the models but for their provenance's host, date and command
# line); its figures are valid images and every number in its tables is the CSVs' (check_reproduction.py).
# The first run is one process on 2 threads. The second is one process on 1 thread or, given an MPI
# launcher, a job of 3 processes on 1 thread each: one comparison covers both the thread count and the
# MPI job (docs/cluster.md), at the cost of two reproductions instead of four.
#
# Usage: reproduce_test.sh CAMBENCH PYTHON [MPIEXEC]
set -euo pipefail
cambench=$1
python=$2
mpiexec=${3:-}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$cambench" reproduce --quick --threads 2 --quiet --python "$python" --out "$work/a"
if [ -n "$mpiexec" ]; then
  # CI runs as root on 2 cores; containers often forbid the cross-memory attach of Open MPI's vader.
  OMPI_MCA_btl_vader_single_copy_mechanism=none timeout 1500 "$mpiexec" --allow-run-as-root \
    --oversubscribe -np 3 "$cambench" reproduce --quick --threads 1 --quiet --python "$python" --out "$work/b"
  second="a job of 3 processes"
else
  "$cambench" reproduce --quick --threads 1 --quiet --python "$python" --out "$work/b"
  second="one thread"
fi
"$python" "$here/check_reproduction.py" "$work/a"
cd "$work/a"
files=$(find . \( -name '*.csv' -o -name '*.md' -o -name '*.tex' -o -name 'geometry.json' -o -name '*.jsonl' \) | sort)
[ "$(echo "$files" | wc -l)" -ge 20 ] || { echo "expected more outputs: $files"; exit 1; }
for f in $files; do
  cmp -s "$f" "$work/b/$f" || { echo "differs between 2 threads and $second: $f"; exit 1; }
done
models=$(find . -name model.json | sort)
[ -n "$models" ] || { echo "no model.json written"; exit 1; }
provenance='"date|"host|command_line|wall_s|"threads"|"processes"'
for f in $models; do
  cmp -s <(grep -Ev "$provenance" "$f") <(grep -Ev "$provenance" "$work/b/$f") ||
    { echo "differs between 2 threads and $second beyond its provenance: $f"; exit 1; }
done
echo "ok: $(echo "$files" | wc -l) files and $(echo "$models" | wc -l) models the same on 2 threads and on $second"
