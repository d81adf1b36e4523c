#!/usr/bin/env python3
"""The examples as a user runs them: train the small DQN for a few episodes, then benchmark it against
nlopt. Skips (exit 77) without python3-torch."""

import atexit
import os
import shutil
import subprocess
import sys
import tempfile

try:
    import torch  # noqa: F401
except ImportError:
    print("python3-torch is not installed: skipped")
    sys.exit(77)

examples = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples")
work = tempfile.mkdtemp(prefix="cambench-examples-")
if not os.environ.get("CAMBENCH_KEEP_TEST_FILES"):
    atexit.register(shutil.rmtree, work, True)
model = os.path.join(work, "dqn.pt")
train = subprocess.run([sys.executable, os.path.join(examples, "dqn_train.py"), "--episodes", "3", "--scenarios", "4",
                        "--out", model], capture_output=True, text=True)
print(train.stdout, train.stderr)
assert train.returncode == 0, "dqn_train.py failed"
assert train.stdout.count("episode ") == 3 and os.path.exists(model)
bench = subprocess.run([sys.executable, os.path.join(examples, "benchmark_torch_policy.py"), model, "--scenarios", "3",
                        "--seeds", "1", "--out", os.path.join(work, "run")], capture_output=True, text=True)
print(bench.stdout, bench.stderr)
assert bench.returncode == 0, "benchmark_torch_policy.py failed"
assert "9 episodes (0 failed)" in bench.stdout, "every episode must run"
assert "torch-dqn beats nlopt on a paired episode with probability" in bench.stdout
print("ok")
