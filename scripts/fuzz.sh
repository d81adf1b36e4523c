#!/usr/bin/env bash
# Builds the libFuzzer harnesses (fuzz/, the `fuzz` preset: clang, AddressSanitizer + UBSan) and runs
# each on its seeds for a bounded time: the published CDMs and Space Navigator files of data/, and
# seeds the code makes (fuzz/make_seeds.cpp). A finding (crash, sanitizer report, a broken property,
# a hang past the timeout, memory past the limit) fails the script and leaves the input that caused
# it under build/fuzz/findings/. Usage: scripts/fuzz.sh [SECONDS_PER_TARGET] (default 10).
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${1:-10}"
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ] || [ "$seconds" -gt 3600 ]; then
  echo "fuzz: SECONDS_PER_TARGET must be a whole number in 1..3600, got '$seconds'" >&2
  exit 2
fi

CAMBENCH_WITH_FUZZ=1 bash scripts/setup.sh
cmake --preset fuzz
cmake --build --preset fuzz -j "${CAMBENCH_JOBS:-$(nproc)}"

bin=build/fuzz/fuzz
work=build/fuzz/corpus
findings=build/fuzz/findings
rm -rf "$work"
mkdir -p "$work" "$findings"
"$bin/cambench_fuzz_seeds" "$work"
mkdir -p "$work/cdm" "$work/space_navigator"
cp data/cdm/cara/* data/cdm/ccsds-examples/* "$work/cdm/"
cp data/space-navigator/*.env "$work/space_navigator/"
# The real snapshots are larger than -max_len: seeds of 20 near-earth sets and of 20 deep-space ones
# (mean motion under 6.4 rev/day) from them.
mkdir -p "$work/tle"
head -60 data/tle/iridium-33-debris.txt > "$work/tle/near-earth.txt"
awk 'NR % 3 == 1 { name = $0 } NR % 3 == 2 { one = $0 } NR % 3 == 0 && substr($0, 53, 11) + 0 < 6.4 && n++ < 20 {
  print name; print one; print }' data/tle/active-2023-185.txt > "$work/tle/deep-space.txt"

# Leaks are findings too; the longest seed (a CDM) is 8 KB, a generated bank line 3 KB.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
for target in cdm bank_line space_navigator spec drqn_model q_values tle; do
  log="build/fuzz/$target.log"
  max_len=16384
  [ "$target" = drqn_model ] && max_len=65536
  if "$bin/cambench_fuzz_$target" "$work/$target" -max_total_time="$seconds" -max_len="$max_len" \
      -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$findings/$target-" \
      >"$log" 2>&1; then
    result=ok
  else
    result=FINDING
    status=1
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  echo "fuzz: $target: ${runs:-?} executions in ${seconds} s, corpus $(ls "$work/$target" | wc -l) inputs: $result"
  if [ "$result" != ok ]; then
    grep -E "ERROR|SUMMARY|runtime error|deadly signal|Test unit written" "$log" | head -20 >&2 || true
    echo "fuzz: the whole log is $log" >&2
  fi
done
exit "$status"
