#!/usr/bin/env bash
# ctest: `cambench reproduce --quick` as an MPI job of 3 processes writes the banks, tables, training
# logs and geometry of one process (every CSV, JSON Lines and geometry.json byte for byte; model files
# but for their provenance's host, date and command line). Skips (77) without mpirun.
#
# Usage: cluster_reproduce_test.sh CAMBENCH MPIEXEC
set -euo pipefail
cambench=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
mpiexec=${2:-mpirun}
command -v "$mpiexec" >/dev/null || { echo "no $mpiexec: skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAILED: $*"; exit 1; }
export OMPI_MCA_btl_vader_single_copy_mechanism=none

"$cambench" reproduce --quick --no-analysis --quiet --threads 2 --out one
timeout 1200 "$mpiexec" --allow-run-as-root --oversubscribe -np 3 \
  "$cambench" reproduce --quick --no-analysis --quiet --threads 1 --out job
compared=0
while IFS= read -r f; do
  cmp -s "one/$f" "job/$f" || fail "job/$f differs from one/$f"
  compared=$((compared + 1))
done < <(cd one && find . -type f \( -name '*.csv' -o -name '*.jsonl' -o -name geometry.json \) | sort)
[ "$compared" -ge 20 ] || fail "only $compared files to compare"
provenance='"date|"host|command_line|wall_s|"threads"|"processes"'
while IFS= read -r f; do
  cmp -s <(grep -Ev "$provenance" "one/$f") <(grep -Ev "$provenance" "job/$f") ||
    fail "job/$f differs from one/$f beyond its provenance"
done < <(cd one && find . -name model.json | sort)
echo "ok: $compared files the same"
