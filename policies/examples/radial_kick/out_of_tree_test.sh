#!/usr/bin/env bash
# ctest: the example plug-in builds out of tree against the installed SDK alone (the `sdk` component,
# found with find_package), and `cambench run --plugin` runs its policy.
set -euo pipefail
build_dir=$1   # the cambench build tree to install
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build_dir" --prefix "$work/prefix" --component sdk > "$work/install.log"
cmake --install "$build_dir" --prefix "$work/cli" --component cli >> "$work/install.log"
# Nothing of the built-ins' internals is in the SDK.
for internal in drqn/drqn.h policies/builtins.h policies/burn_evaluator.h runner/runner.h; do
  [ ! -e "$work/prefix/include/cambench/$internal" ] || { echo "the SDK installs $internal"; exit 1; }
done
cmake -S "$here" -B "$work/build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
  > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
plugin="$work/build/radial_kick.so"
[ -f "$plugin" ] || { echo "no plug-in built"; exit 1; }

cambench="$work/cli/bin/cambench"
# Captured first: `| grep -q` would stop reading at the match, and cambench's next write would then
# die of SIGPIPE, failing the pipeline under pipefail whenever grep is the faster of the two.
listing=$("$cambench" policies --plugin "$plugin")
grep -q '^radial-kick,dv,number,0.5,' <<< "$listing" || { echo "policy not listed"; exit 1; }
"$cambench" generate --count 2 --seed 4 --param window_days=0.1 --out "$work/bank.jsonl" 2> /dev/null
"$cambench" run --bank "$work/bank.jsonl" --plugin "$plugin" --policy 'radial-kick(pc=1e-6)' --quiet \
  --out "$work/run" 2> /dev/null
[ "$(grep -c '^radial-kick(pc=1e-6),gen-4-[01],0,ok,' "$work/run/episodes.csv")" = 2 ] || {
  cat "$work/run/episodes.csv"; exit 1; }
echo "ok"
