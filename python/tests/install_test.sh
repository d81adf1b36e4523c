#!/usr/bin/env bash
# ctest python_install: the package as its users install it, then used from outside the source and
# build trees:
# - `pip install --no-build-isolation .` into a venv (Debian's pip, setuptools and wheel, no network;
#   the venv sees Debian's numpy), here from this build's native module (CAMBENCH_BUILD_DIR) so as not
#   to compile the project a second time: `import cambench` and the `cambench` command of the venv,
#   whose `run --python-policy` runs the policy in-process;
# - `cmake --install` of the binary and the package to a prefix: the installed binary hands a run with a
#   Python policy to the installed package, not to the build's;
# and both give the build's own episodes byte for byte. Skips (77) without python3-venv.
#
# Usage: install_test.sh SOURCE_DIR BUILD_DIR PYTHON
set -euo pipefail
unset PYTHONPATH  # what is imported must be what was installed
src=$1
build=$(cd "$2" && pwd)
python=$3
fail() { echo "FAILED: $*"; exit 1; }
"$python" -c "import ensurepip, venv" 2>/dev/null || { echo "no venv for $python (python3-venv): skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

"$python" -m venv --system-site-packages venv
CAMBENCH_BUILD_DIR="$build" venv/bin/pip install --no-build-isolation --no-index --quiet "$src" ||
  fail "pip install"
where=$(venv/bin/python -c "import cambench; print(cambench.__file__)")
case "$where" in "$work/venv/"*) ;; *) fail "the venv imports cambench from $where" ;; esac
venv/bin/python - <<'PY'
import cambench
env = cambench.CamEnv(cambench.generate(2, 1, randomised=1), render_mode="rgb_array")
obs, info = env.reset(seed=0)
assert env.observation_space.contains(obs)
assert env.render().shape == (400, 400, 3)
PY

# A Python policy that says which package ran it.
cat > where.py <<'PY'
import os

import cambench


class Where:
    name = "where"
    parameters = {}
    needs = ()

    def reset(self, info):
        with open(os.environ["WHERE_FILE"], "w") as f:
            f.write(cambench.__file__)

    def act(self, obs):
        return 0
PY
"$build/bench/cambench" generate --count 2 --seed 3 --param randomised=1 --out bank.jsonl
run=(run --bank bank.jsonl --policy noop --python-policy where.py:Where --no-timings --quiet)
WHERE_FILE=$work/build.txt "$build/bench/cambench" "${run[@]}" --out by-build
case "$(cat build.txt)" in "$build/python/"*) ;; *) fail "the build's cambench ran $(cat build.txt)" ;; esac

WHERE_FILE=$work/pip.txt venv/bin/cambench "${run[@]}" --out by-pip
case "$(cat pip.txt)" in "$work/venv/"*) ;; *) fail "pip's cambench ran $(cat pip.txt)" ;; esac

cmake --install "$build" --prefix "$work/prefix" --component cli >/dev/null
cmake --install "$build" --prefix "$work/prefix" --component python >/dev/null
WHERE_FILE=$work/installed.txt env -u PYTHONPATH prefix/bin/cambench "${run[@]}" --out by-install
case "$(cat installed.txt)" in "$work/prefix/"*) ;; *) fail "the installed cambench ran $(cat installed.txt)" ;; esac

for out in by-pip by-install; do
  cmp -s by-build/episodes.csv $out/episodes.csv || fail "$out/episodes.csv differs from the build's"
done
echo "ok: pip's and cmake --install's packages run outside the build, the build's episodes byte for byte"
