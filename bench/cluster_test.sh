#!/usr/bin/env bash
# ctest: `cambench run` spread over an MPI job writes the bytes of one process with one thread, for
# 3 processes with 1 and 2 threads each, and as shards merged; a training sweep writes the bytes of
# one process; a folder cut short, or left by a job that lost a rank, is completed by such a job; a
# run that fails before its first episode (bad input on rank 0) ends the job with rank 0's message
# and exit code instead of leaving the workers waiting; another command runs once. Skips (77)
# without mpirun.
#
# Usage: cluster_test.sh CAMBENCH MPIEXEC
source "$(dirname "${BASH_SOURCE[0]}")/cluster_test_setup.sh"
same() {
  for f in episodes.csv summary.csv pairwise.csv; do
    cmp -s "$1/$f" "$2/$f" || fail "$2/$f differs from $1/$f"
  done
}

"$cambench" generate --count 8 --seed 5 --param randomised=1 --param window_days=0.3 --out bank.jsonl
policies=(--policy noop --policy threshold --policy "cem(samples=16,iterations=2)")
"$cambench" run --bank bank.jsonl "${policies[@]}" --seeds 0:1 --threads 1 --no-timings --quiet --out one

for threads in 1 2; do
  job 3 "$cambench" run --bank bank.jsonl "${policies[@]}" --seeds 0:1 --threads "$threads" --no-timings \
    --quiet --out "job-$threads"
  same one "job-$threads"
  grep -q '"processes": 3' "job-$threads/provenance.json" || fail "provenance.json does not record 3 processes"
done

# Rows lost from the end (a run killed after writing them): the job computes the missing ones.
cp -r one cut
head -c 4000 one/episodes.csv > cut/episodes.csv
rm cut/summary.csv
job 3 "$cambench" run --bank bank.jsonl "${policies[@]}" --seeds 0:1 --threads 2 --no-timings --quiet --out cut
same one cut

# A worker killed mid-run: mpirun stops the job naming the rank, the folder keeps whole rows and no
# summary, and the same command (with another N) resumes it to the same bytes.
"$cambench" generate --count 60 --seed 8 --param randomised=1 --out big.jsonl
big=(--bank big.jsonl --policy noop --policy threshold --policy nlopt --no-timings --quiet)
"$cambench" run "${big[@]}" --threads 2 --out big-one
set +e
job 3 "$cambench" run "${big[@]}" --threads 1 --out big-killed 2> killed.err &
launcher=$!
for _ in $(seq 1 1200); do
  [ -f big-killed/episodes.csv.partial ] && [ "$(wc -l < big-killed/episodes.csv.partial)" -ge 7 ] && break
  sleep 0.05
done
victim=""
for p in $(pgrep -f "out big-killed"); do
  grep -qz '^OMPI_COMM_WORLD_RANK=2$' "/proc/$p/environ" 2> /dev/null && victim=$p
done
[ -n "$victim" ] && kill -9 "$victim"
wait "$launcher"
code=$?
set -e
[ -n "$victim" ] || fail "rank 2 was not found running (the job ended first?)"
[ "$code" != 0 ] || fail "a job that lost a rank exited 0"
grep -q "rank 2" killed.err || fail "the job did not name the rank it lost: $(cat killed.err)"
[ ! -e big-killed/summary.csv ] || fail "a killed job wrote summary.csv"
[ -e big-killed/episodes.csv.partial ] || fail "a killed job left no partial table"
job 2 "$cambench" run "${big[@]}" --threads 2 --out big-killed
same big-one big-killed

# Shards (each an MPI job here) merge into the same bytes.
for k in 0 1; do
  job 3 "$cambench" run --bank bank.jsonl "${policies[@]}" --seeds 0:1 --threads 1 --no-timings --quiet \
    --shard "$k/2" --out "shard-$k"
done
"$cambench" merge shard-0 shard-1 --out merged
same one merged

# A training sweep over the ranks: the same sweep.csv, and every point's training.csv.
train=(--policy "drqn(hidden=8,batch=4,unroll=4,learning_starts=1,train_every=2)" --bank bank.jsonl
       --episodes 4 --sweep "lr=1e-3,1e-4;tau=0.1,0.5" --no-timings --quiet)
"$cambench" train "${train[@]}" --threads 1 --out train-one/model.json
job 3 "$cambench" train "${train[@]}" --threads 2 --out train-job/model.json
for f in sweep.csv training.csv sweep/0/training.csv sweep/1/training.csv sweep/2/training.csv sweep/3/training.csv; do
  cmp -s "train-one/$f" "train-job/$f" || fail "train-job/$f differs from train-one/$f"
done

# Bad input: rank 0's message and exit code, nothing written, no worker left waiting (the timeout).
set +e
job 3 "$cambench" run --bank bank.jsonl --policy 'noop(wait=1)' --out bad 2> bad.err
code=$?
set -e
[ "$code" = 2 ] || fail "a bad policy spec in a job exited $code, not 2"
grep -q "unknown parameter 'wait'" bad.err || fail "the job did not say what was wrong: $(cat bad.err)"
[ ! -e bad ] || fail "a refused run left a folder"

# Another command runs on rank 0 alone.
job 3 "$cambench" generate --count 2 --seed 1 --out two.jsonl 2> generate.err
[ "$(wc -l < two.jsonl)" = 2 ] || fail "generate under mpirun wrote $(wc -l < two.jsonl) lines"
grep -q "runs in one of the job's 3 processes" generate.err || fail "generate did not say it runs once"
echo "ok"
