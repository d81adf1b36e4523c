#!/usr/bin/env python3
"""The one-decision task's table (docs/drqn.md, "The one-decision task"), from a `cambench run`
folder whose policies include:

- `noop` and one `blind(...)` burner: per episode, the hindsight decision is "burn" when the blind
  burn's return beat coasting (ties coast). With `noise=off` the observation is the truth, so this is
  the best decision anyone could make with the burn the agent has; with noise it is an upper bound;
- `threshold(pc=P,...)` rules: "burn iff a predicted Pc exceeds P";
- any number of learned policies (`drqn(...)`).

Writes OUT.csv (default: one_decision.csv in the run folder) with one row per policy: episodes, burn
rate, agreement with the rule at --rule-pc (default 1e-4), with the hindsight decision, with the
closest-agreeing rule and its P, mean return and collision rate; and prints it as a Markdown table.

Usage: one_decision.py RUN_DIR [--rule-pc P] [--out OUT.csv]
"""
import collections
import csv
import os
import re
import sys

from episodes_table import read_episodes as read_table


Episode = collections.namedtuple("Episode", "ret burned collided")


def read_episodes(path):
    """{policy: {(scenario, seed): Episode}} of the run's ok episodes."""
    table = read_table(path, {"return": float, "n_burns": int, "collision": int})
    return {policy: {k: Episode(v["return"], v["n_burns"] > 0, v["collision"] == 1) for k, v in rows.items()}
            for policy, rows in table.items()}


def rule_pc(policy):
    m = re.match(r"threshold\((?:.*,)?pc=([^,)]+)", policy)
    return float(m.group(1)) if m else None


def main(argv):
    if not argv or argv[0].startswith("-"):
        print(__doc__, file=sys.stderr)
        return 2
    run_dir = argv[0]
    reference_pc = 1e-4
    out = os.path.join(run_dir, "one_decision.csv")
    args = argv[1:]
    while args:
        if args[0] == "--rule-pc" and len(args) > 1:
            reference_pc = float(args[1])
        elif args[0] == "--out" and len(args) > 1:
            out = args[1]
        else:
            print(f"one_decision.py: unknown argument '{args[0]}'", file=sys.stderr)
            return 2
        args = args[2:]
    episodes_csv = os.path.join(run_dir, "episodes.csv")
    if not os.path.isfile(episodes_csv):
        print(f"one_decision.py: {episodes_csv} does not exist (a `cambench run` folder?)", file=sys.stderr)
        return 1
    episodes = read_episodes(episodes_csv)
    blind = [p for p in episodes if p.startswith("blind")]
    rules = {p: rule_pc(p) for p in episodes if rule_pc(p) is not None}
    reference = [p for p, pc in rules.items() if pc == reference_pc]
    if "noop" not in episodes or len(blind) != 1 or not reference:
        print(f"one_decision.py: {run_dir} needs noop, one blind(...) and threshold(pc={reference_pc:g},...)",
              file=sys.stderr)
        return 1
    coast, burn = episodes["noop"], episodes[blind[0]]
    keys = sorted(k for k in coast if k in burn and all(k in episodes[p] for p in episodes))
    if not keys:
        print(f"one_decision.py: {run_dir} has no episode every policy ran", file=sys.stderr)
        return 1
    hindsight = {k: burn[k].ret > coast[k].ret for k in keys}
    decisions = {p: {k: episodes[p][k].burned for k in keys} for p in episodes}
    decisions["hindsight"] = hindsight

    def agreement(a, b):
        return sum(decisions[a][k] == decisions[b][k] for k in keys) / len(keys)

    table = []
    for policy in episodes:
        rows = [episodes[policy][k] for k in keys]
        with_rules = {p: agreement(policy, p) for p in rules}
        closest = max(rules, key=lambda p: (with_rules[p], -rules[p]))
        table.append({
            "policy": policy,
            "n": len(keys),
            "burn_rate": sum(r.burned for r in rows) / len(keys),
            "agree_rule": with_rules[reference[0]],
            "agree_hindsight": agreement(policy, "hindsight"),
            "closest_rule_pc": rules[closest],
            "agree_closest_rule": with_rules[closest],
            "return_mean": sum(r.ret for r in rows) / len(keys),
            "collision_rate": sum(r.collided for r in rows) / len(keys),
        })
    chosen = [(burn if hindsight[k] else coast)[k] for k in keys]
    table.append({
        "policy": "hindsight (the better of noop and " + blind[0] + ")",
        "n": len(keys),
        "burn_rate": sum(hindsight.values()) / len(keys),
        "agree_rule": agreement("hindsight", reference[0]),
        "agree_hindsight": 1.0,
        "closest_rule_pc": "",
        "agree_closest_rule": "",
        "return_mean": sum(max(coast[k].ret, burn[k].ret) for k in keys) / len(keys),
        "collision_rate": sum(r.collided for r in chosen) / len(keys),
    })
    columns = list(table[0])
    tmp = out + ".partial"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, lineterminator="\n")
        w.writeheader()
        w.writerows(table)
    os.replace(tmp, out)

    def cell(v):
        return f"{v:.3g}" if isinstance(v, float) else str(v)

    print("| " + " | ".join(columns) + " |")
    print("|" + "---|" * len(columns))
    for row in table:
        print("| " + " | ".join(cell(row[c]) for c in columns) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
