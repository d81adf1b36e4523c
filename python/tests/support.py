"""What the package's tests share: the cambench binary and data folder of this build (set by ctest),
small banks, and temporary folders."""

import csv
import os
import subprocess
import tempfile

import cambench

EXE = os.environ.get("CAMBENCH_EXE", "cambench")
DATA = os.environ.get("CAMBENCH_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "data"))


def short_bank(count=3, seed=1, **params):
    """Scenarios of a tenth of a day (about 100 base steps), mixed threats."""
    params.setdefault("randomised", 1)
    params.setdefault("window_days", 0.1)
    if params["randomised"]:
        params.pop("window_days")  # randomised banks draw their own windows
    return cambench.generate(count, seed, **params)


def folder():
    return tempfile.mkdtemp(prefix="cambench-python-test-")


def cli(*args, check=True):
    return subprocess.run([EXE, *args], capture_output=True, text=True, check=check)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))
