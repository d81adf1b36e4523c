#!/usr/bin/env bash
# ctest: `cambench reproduce --quick` as an MPI job of 3 processes writes the banks, tables, training
# logs and geometry of one process (every CSV, JSON Lines and geometry.json byte for byte; model files
# but for their provenance's host, date and command line). Skips (77) without mpirun.
#
# Usage: cluster_reproduce_test.sh CAMBENCH MPIEXEC
source "$(dirname "${BASH_SOURCE[0]}")/cluster_test_setup.sh"

"$cambench" reproduce --quick --no-analysis --quiet --threads 2 --out one
job 3 "$cambench" reproduce --quick --no-analysis --quiet --threads 1 --out job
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
