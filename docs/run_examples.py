#!/usr/bin/env python3
"""Runs the examples of a document (ctest), so that a guide cannot drift from what the tool does.

A block marked

    <!-- run -->
    ```sh
    $ command ...
    an output line
    ...
    ```

is run line by line: each `$ ` line is a bash command (in one scratch folder shared by the whole
document, with `cambench` on PATH and `data/` in it pointing at the repository's data/ folder, as
from the repository's root), which must
exit 0. The lines after a command are its expected output (stdout and stderr together): each must
appear in the output, in order; `...` stands for any number of lines. A `<!-- run: exit N -->` block's
commands must exit N instead.

Usage: run_examples.py CAMBENCH DATA_DIR DOC.md...
"""
import os
import re
import subprocess
import sys
import tempfile

BLOCK = re.compile(r"<!-- run(?:: exit (?P<exit>\d+))? -->\n```sh\n(?P<body>.*?)```\n", re.S)


def check_output(expected, output):
    """Expected lines appear in order among the output's lines ('...' skips)."""
    lines = output.splitlines()
    at = 0
    for want in expected:
        if want == "...":
            continue
        while at < len(lines) and lines[at].rstrip() != want.rstrip():
            at += 1
        if at == len(lines):
            return want
        at += 1
    return None


def main():
    if len(sys.argv) < 4:
        print(__doc__)
        return 2
    cambench, data = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    failures = commands = 0
    with tempfile.TemporaryDirectory() as tmp:
        work = os.path.join(tmp, "work")
        os.makedirs(work)
        os.symlink(data, os.path.join(work, "data"))
        bindir = os.path.join(tmp, "bin")
        os.makedirs(bindir)
        os.symlink(cambench, os.path.join(bindir, "cambench"))
        env = dict(os.environ, PATH=bindir + os.pathsep + os.environ.get("PATH", ""))
        for doc in sys.argv[3:]:
            text = open(doc).read()
            for block in BLOCK.finditer(text):
                line_number = text[:block.start()].count("\n") + 3
                want_exit = int(block.group("exit") or 0)
                steps = []
                for line in block.group("body").splitlines():
                    if line.startswith("$ "):
                        steps.append((line[2:], []))
                    elif steps:
                        steps[-1][1].append(line)
                for command, expected in steps:
                    commands += 1
                    r = subprocess.run(["bash", "-c", command], cwd=work, env=env, capture_output=True, text=True)
                    output = r.stdout + r.stderr
                    missing = check_output(expected, output)
                    if r.returncode != want_exit or missing is not None:
                        failures += 1
                        why = (f"exit {r.returncode}, expected {want_exit}" if r.returncode != want_exit
                               else f"missing output line: {missing}")
                        print(f"{doc}:{line_number}: `{command}`: {why}\n--- output ---\n{output}---")
    print(f"{commands} example commands, {failures} failed")
    return 1 if failures or commands == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
