#!/usr/bin/env python3
"""Figure of a `cambench run`: per policy, the distribution of returns, total Pc and delta-v over its
episodes (one dot per episode, the median marked), from the run's episodes.csv.

Usage: plot_episodes.py RUN_DIR/episodes.csv OUT.png
"""
import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NEEDED = ["policy", "scenario_id", "seed", "status", "return", "pc_total", "dv_mps"]


def read_episodes(path):
    """{policy: {column: [values]}} over the rows with status ok, policies in file order."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        sys.exit(f"{path}:1: empty file")
    header = rows[0]
    missing = [c for c in NEEDED if c not in header]
    if missing:
        sys.exit(f"{path}:1: not an episodes table (missing {', '.join(missing)})")
    index = {name: header.index(name) for name in NEEDED}
    policies = {}
    for line_number, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            sys.exit(f"{path}:{line_number}: expected {len(header)} fields, got {len(row)}")
        if row[index["status"]] != "ok":
            continue
        values = policies.setdefault(row[index["policy"]], {"return": [], "pc_total": [], "dv_mps": []})
        for name in values:
            text = row[index[name]]
            try:
                values[name].append(float(text))
            except ValueError:
                sys.exit(f"{path}:{line_number}: field {name}: '{text}' is not a number")
    if not policies:
        sys.exit(f"{path}: no successful episode to plot")
    return policies


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("episodes")
    parser.add_argument("out")
    args = parser.parse_args()
    policies = read_episodes(args.episodes)
    names = list(policies)
    panels = [("return", "return (design §8 reward)", "symlog"), ("pc_total", "total Pc", "log"),
              ("dv_mps", "delta-v used [m/s]", "linear")]
    fig, axes = plt.subplots(1, 3, figsize=(4 + 2.2 * len(names), 4.2))
    for ax, (column, label, scale) in zip(axes, panels):
        for k, name in enumerate(names):
            values = policies[name][column]
            if scale == "log":
                values = [max(v, 1e-12) for v in values]
            # A deterministic jitter so that the figure is the same for the same table.
            xs = [k + 0.25 * math.sin(7.3 * i) for i in range(len(values))]
            ax.scatter(xs, values, s=8, alpha=0.5)
            ordered = sorted(values)
            ax.hlines(ordered[len(ordered) // 2], k - 0.35, k + 0.35, colors="black", linewidth=2)
        ax.set_xticks(range(len(names)))
        ax.set_xticklabels(names, rotation=20, ha="right", fontsize=8)
        ax.set_yscale(scale)
        if column == "return":
            ax.set_ylim(top=0.5)  # returns are never positive
        if column == "pc_total":
            ax.axhline(1e-4, color="red", linestyle="--", linewidth=1, label="threshold 1e-4")
            ax.legend(fontsize=7)
        ax.set_title(label, fontsize=10)
    fig.tight_layout()
    tmp = args.out + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    import os

    os.replace(tmp, args.out)


if __name__ == "__main__":
    main()
