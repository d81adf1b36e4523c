#!/usr/bin/env python3
"""Diagnostics of DRQN trainings (`cambench train --eval-bank ... --eval-every K`), one figure each:

- DIR/learning_curve.png  greedy evaluation on the validation bank against training episodes: mean
                          return, collision rate, thresholds-met rate, no-burn share, mean delta-v;
- DIR/overestimation.png  per training episode, the online network's Q of the actions it took against
                          the discounted return that followed (same scaled units; Q above the return
                          is overestimation), with moving averages;
- DIR/actions.png         the greedy actions of the last evaluation, counted by their burn (none or
                          its direction) and by their wait.

DIR is a training folder (training.csv, eval.csv, eval_actions.csv beside the model) or a folder of
several (seed-*/ or sweep/K/): each training is drawn in its own colour.

Usage: training_diagnostics.py DIR [OUT_DIR]
"""
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from reproduce_figures import moving_average, number  # noqa: E402  (beside this script)
from reproduce_tables import read_csv  # noqa: E402

EVAL_PANELS = [("return_mean", "mean return"), ("collision_rate", "collision rate"),
               ("thresholds_met_rate", "thresholds met"), ("no_burn_rate", "no-burn share"),
               ("dv_mean_mps", "mean dv [m/s]")]


def trainings(root):
    """The training folders under root (root itself when it holds training.csv), with a label each."""
    if os.path.exists(os.path.join(root, "training.csv")):
        return [(root, os.path.basename(os.path.normpath(root)))]
    found = sorted(os.path.dirname(p) for p in glob.glob(os.path.join(root, "**", "training.csv"), recursive=True))
    if not found:
        sys.exit(f"{root}: no training.csv in it or below it")
    return [(d, os.path.relpath(d, root)) for d in found]


def save(fig, out, name):
    path = os.path.join(out, name)
    fig.savefig(path + ".tmp.png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    os.replace(path + ".tmp.png", path)


def learning_curve(runs, out):
    fig, axes = plt.subplots(1, len(EVAL_PANELS), figsize=(4 * len(EVAL_PANELS), 3.4))
    drawn = 0
    for folder, label in runs:
        path = os.path.join(folder, "eval.csv")
        if not os.path.exists(path):
            continue
        rows = read_csv(path)
        episodes = [number(r, "episode", path) for r in rows]
        for ax, (key, title) in zip(axes, EVAL_PANELS):
            ax.plot(episodes, [number(r, key, path) for r in rows], marker="o", ms=3, label=label)
            ax.set_title(title)
            ax.set_xlabel("training episodes")
        drawn += 1
    if drawn == 0:
        plt.close(fig)
        return False
    axes[0].set_yscale("symlog", linthresh=1.0)
    axes[0].legend(fontsize=7)
    fig.suptitle("greedy evaluation on the validation bank", y=1.04)
    save(fig, out, "learning_curve.png")
    return True


def overestimation(runs, out):
    fig, ax = plt.subplots(figsize=(7, 4))
    for k, (folder, label) in enumerate(runs):
        path = os.path.join(folder, "training.csv")
        rows = read_csv(path)
        episodes = [number(r, "episode", path) for r in rows]
        q = [number(r, "q_taken", path) for r in rows]
        g = [number(r, "discounted_return", path) for r in rows]
        window = max(1, len(rows) // 20)
        colour = f"C{k % 10}"
        ax.plot(episodes, moving_average(q, window), color=colour, label=f"{label}: Q of the actions taken")
        ax.plot(episodes, moving_average(g, window), color=colour, ls="--", label=f"{label}: discounted return")
    ax.set_xlabel("training episode")
    ax.set_ylabel("scaled reward units (moving average)")
    ax.set_yscale("symlog", linthresh=0.1)
    ax.legend(fontsize=7)
    ax.set_title("Q against the return that followed (above it: overestimation)")
    save(fig, out, "overestimation.png")


def burn_direction(row, path):
    dv = [number(row, k, path) for k in ("dv_r_mps", "dv_t_mps", "dv_n_mps")]
    if all(v == 0.0 for v in dv):
        return "no burn"
    axis = max(range(3), key=lambda i: abs(dv[i]))
    return ("+" if dv[axis] > 0 else "-") + "RTN"[axis] + (" (mixed)" if sum(v != 0.0 for v in dv) > 1 else "")


def actions(runs, out):
    by_burn, by_wait = {}, {}
    for folder, _ in runs:
        path = os.path.join(folder, "eval_actions.csv")
        if not os.path.exists(path):
            continue
        rows = read_csv(path)
        if not rows:
            continue
        last = max(number(r, "episode", path) for r in rows)
        for r in rows:
            if number(r, "episode", path) != last:
                continue
            n = number(r, "decisions", path)
            burn = burn_direction(r, path)
            wait = number(r, "wait_days", path)
            by_burn[burn] = by_burn.get(burn, 0) + n
            key = "coast" if wait < 0 else ("base step" if wait == 0 else f"{wait:g} d")
            by_wait[key] = by_wait.get(key, 0) + n
    if not by_burn:
        return False
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 3.6))
    names = sorted(by_burn, key=lambda k: (k != "no burn", k))
    a.bar(range(len(names)), [by_burn[k] for k in names])
    a.set_xticks(range(len(names)))
    a.set_xticklabels(names, rotation=45, ha="right", fontsize=7)
    a.set_title("greedy actions by burn (last evaluation)")
    waits = sorted(by_wait)
    b.bar(range(len(waits)), [by_wait[k] for k in waits])
    b.set_xticks(range(len(waits)))
    b.set_xticklabels(waits)
    b.set_title("by wait")
    for ax in (a, b):
        ax.set_ylabel("decisions")
    save(fig, out, "actions.png")
    return True


def main():
    if len(sys.argv) not in (2, 3):
        print(__doc__)
        return 2
    root = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) == 3 else root
    os.makedirs(out, exist_ok=True)
    runs = trainings(root)
    overestimation(runs, out)
    drew_eval = learning_curve(runs, out)
    drew_actions = actions(runs, out)
    if not (drew_eval and drew_actions):
        print("no eval.csv: learning_curve.png and actions.png need cambench train --eval-bank", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
