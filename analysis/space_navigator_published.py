#!/usr/bin/env python3
"""Our policies beside Space Navigator's published methods on its 20 generated scenarios.

Space Navigator (Gremyachikh et al., 2019) published the total reward of each of its methods on each
of `collision_0.env` ... `collision_19.env` in the notebook kept byte for byte in
data/space-navigator-results/without_returning.ipynb: doing nothing, its baseline, CE, MCTS,
collinear grid search and collinear grid search tuned by CE (its last results table). This script
imports the scenarios, runs the policies with Space Navigator's model (`--preset space-navigator`:
two-body, Chen-Bai Pc, exact observations, the same reward), and prints, per scenario, the best
published method and return beside each policy's return, and how many scenarios each policy matches
or beats the best of them in (ties within the published values' float32 rounding, 1e-6 relative).

Usage: space_navigator_published.py --cambench CAMBENCH [--data DIR] [--policy SPEC ...]
           [--require POLICY=N ...]

`--require nlopt=18` exits 1 unless `nlopt` matches or beats the best published method in at least
18 scenarios (the ctest space_navigator_published uses it as a regression check).
"""
import argparse
import csv
import glob
import json
import os
import re
import subprocess
import sys
import tempfile

METHODS = ["without maneuvers", "baseline", "CE", "MCTS", "collinear_GS", "collinear_GS_tuned_by_CE"]
ROW = re.compile(r"^(collision_\d+)\s+(.*)$")


def published_returns(notebook):
    """{scenario: {method: return}} from the notebook's last table that has every method."""
    try:
        with open(notebook, encoding="utf-8") as f:
            cells = json.load(f)["cells"]
    except (OSError, ValueError, KeyError) as e:
        raise SystemExit(f"{notebook}: cannot be read as the published notebook ({e})")
    for cell in reversed(cells):
        for output in cell.get("outputs", []):
            text = "".join(output.get("text") or output.get("data", {}).get("text/plain", []))
            if "without maneuvers" not in text or "collinear_GS_tuned_by_CE" not in text:
                continue
            # pandas prints the table in blocks of columns: each block a header and 20 rows.
            table, columns = {}, []
            for line in text.splitlines():
                row = ROW.match(line.strip())
                if row:
                    try:
                        values = [float(v) for v in row.group(2).split()]
                    except ValueError:
                        break  # not a table of numbers
                    table.setdefault(row.group(1), []).extend(values)
                elif line.startswith(" "):  # a header line of column names
                    names = line.replace("\\", " ").split()
                    # Method names hold spaces ("without maneuvers"): join them back.
                    if names[:2] == ["without", "maneuvers"]:
                        names = ["without maneuvers"] + names[2:]
                    columns.extend(names)
            if columns == METHODS and len(table) == 20 and all(len(v) == len(METHODS) for v in table.values()):
                return {k: dict(zip(METHODS, v)) for k, v in table.items()}
    raise SystemExit(f"{notebook}: no results table with every method")


def run(cambench, data, policies, folder):
    files = sorted(glob.glob(os.path.join(data, "space-navigator", "collision_*.env")))
    if len(files) != 20:
        raise SystemExit(f"{data}/space-navigator: expected the 20 collision_*.env files, found {len(files)}")
    if not (os.path.isfile(cambench) and os.access(cambench, os.X_OK)):
        raise SystemExit(f"--cambench {cambench}: not an executable")
    bank = os.path.join(folder, "sn.jsonl")
    subprocess.run([cambench, "import", "--format", "space-navigator", *files, "--out", bank], check=True,
                   stdout=subprocess.DEVNULL)
    command = [cambench, "run", "--bank", bank, "--preset", "space-navigator", "--threads", "2", "--quiet",
               "--no-timings", "--out", os.path.join(folder, "run")]
    for p in policies:
        command += ["--policy", p]
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    returns = {}
    with open(os.path.join(folder, "run", "episodes.csv"), newline="") as f:
        for row in csv.DictReader(f):
            returns.setdefault(row["policy"], {})[row["scenario_id"]] = float(row["return"])
    return returns


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cambench", required=True)
    parser.add_argument("--data", default=os.path.join(os.path.dirname(__file__), "..", "data"))
    parser.add_argument("--policy", action="append", default=[])
    parser.add_argument("--require", action="append", default=[], help="POLICY=N")
    args = parser.parse_args()
    policies = args.policy or ["nlopt", "cem"]
    published = published_returns(os.path.join(args.data, "space-navigator-results", "without_returning.ipynb"))
    with tempfile.TemporaryDirectory() as folder:
        try:
            ours = run(args.cambench, args.data, policies, folder)
        except subprocess.CalledProcessError as e:
            raise SystemExit(f"{' '.join(e.cmd[:2])}: exit {e.returncode} (its message is above)")
    order = sorted(published, key=lambda k: int(k.split("_")[1]))
    print("| scenario | best published | return | " + " | ".join(f"`{p}`" for p in policies) + " |")
    print("|---|---|---|" + "---|" * len(policies))
    matched = {p: 0 for p in policies}
    for scenario in order:
        method, best = max(published[scenario].items(), key=lambda kv: kv[1])
        cells = []
        for p in policies:
            value = ours[p][scenario]
            at_least = value >= best - 1e-6 * abs(best)
            matched[p] += at_least
            cells.append(f"{value:.3f}" + ("" if at_least else " (below)"))
        print(f"| {scenario} | {method} | {best:.3f} | " + " | ".join(cells) + " |")
    for p in policies:
        print(f"`{p}` matches or beats the best published method in {matched[p]} of {len(order)} scenarios")
    failed = False
    for requirement in args.require:
        name, _, count = requirement.partition("=")
        if name not in matched:
            raise SystemExit(f"--require {requirement}: {name} is not among the policies run")
        if matched[name] < int(count):
            print(f"FAILED: {name} in {matched[name]}, fewer than {count}", file=sys.stderr)
            failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
