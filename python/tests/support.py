"""What the package's tests share: the cambench binary and data folder of this build (set by ctest),
small banks, and temporary folders."""

import atexit
import csv
import os
import shutil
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


_root = None


def folder():
    """A new empty folder inside one of this process's own, which is removed when the process exits
    (unless CAMBENCH_KEEP_TEST_FILES is set, to look at the files after a failure)."""
    global _root
    if _root is None:
        _root = tempfile.mkdtemp(prefix="cambench-python-test-")
        if not os.environ.get("CAMBENCH_KEEP_TEST_FILES"):
            atexit.register(shutil.rmtree, _root, True)
    return tempfile.mkdtemp(dir=_root)


def cli(*args, check=True):
    return subprocess.run([EXE, *args], capture_output=True, text=True, check=check)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))
