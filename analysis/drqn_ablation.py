#!/usr/bin/env python3
"""The DRQN ablation's table (docs/drqn.md, "Ablation"), from the folder scripts/drqn_ablation.sh
fills:

- configurations.txt: one line per configuration, `name|drqn parameters|environment keys`;
- NAME/seed-S/eval.csv: each training seed's greedy evaluations on the validation bank;
- run-NAME/: the held-out run of NAME's models (episodes.csv, configurations.csv);
- run-controls/: the held-out run of noop, threshold and the other controls (episodes.csv).

A held-out episode is harmless when noop meets every threshold in it: burning there is needless.
For each configuration: the validation return (mean over the seeds of the last evaluation; the
declared configuration is the best by it, the first among ties: the held-out bank chooses nothing),
the held-out return with configurations.csv's crossed-bootstrap interval, collisions, the share of
harmless episodes with a burn, thresholds met, mean dv, the overestimation in the last fifth of the
trainings (the Q of the actions taken against the discounted return that followed, scaled units, as
in training.csv), and whether it meets the study's aim
(collisions at most threshold's, burns in at most 25 % of harmless episodes, every threshold met in
at least 80 % of episodes, mean dv at most 1 m/s). Controls get the same columns (their interval
from summary.csv). Writes OUT/ablation.csv and OUT/ablation.md.

Usage: drqn_ablation.py DIR OUT
"""
import csv
import glob
import os
import sys

from aim import meets_aim, rates
from episodes_table import number, read_episodes, read_table

FIELDS = {"return": float, "collision": int, "n_burns": int, "thresholds_met": int, "dv_mps": float}
COLUMNS = ["configuration", "change", "models", "n", "val_return_untrained", "val_return",
           "val_thresholds_met_rate", "return_mean", "return_mean_ci_low", "return_mean_ci_high",
           "return_iqm", "collision_rate", "harmless_episodes", "harmless_burn_rate",
           "thresholds_met_rate", "dv_mean_mps", "model_return_sd", "q_taken_tail", "discounted_return_tail",
           "meets_aim", "declared"]


def read_csv(path):
    return read_table(path, "has scripts/drqn_ablation.sh finished?")


def fail(message):
    sys.exit(f"drqn_ablation.py: {message}")


def validation(directory, name):
    """(untrained, final return, final thresholds-met rate), each the mean over the seeds' eval.csv."""
    paths = sorted(glob.glob(os.path.join(directory, name, "seed-*", "eval.csv")))
    if not paths:
        fail(f"{os.path.join(directory, name)}: no seed-*/eval.csv")
    first, last = [], []
    for path in paths:
        rows = read_csv(path)
        if len(rows) < 2:
            fail(f"{path}: fewer than two evaluations (an unfinished training?)")
        first.append(number(rows[0], "return_mean", path))
        last.append((number(rows[-1], "return_mean", path), number(rows[-1], "thresholds_met_rate", path)))
    mean = lambda values: sum(values) / len(values)
    return mean(first), mean([r for r, _ in last]), mean([t for _, t in last])


def overestimation(directory, name):
    """Over the last fifth of each seed's training.csv, then over the seeds: the mean Q of the actions
    taken and the mean discounted return that followed (scaled reward units). Every reward is a
    penalty, so a positive Q is overestimation by itself."""
    q, ret = [], []
    for path in sorted(glob.glob(os.path.join(directory, name, "seed-*", "training.csv"))):
        rows = read_csv(path)
        tail = rows[len(rows) - len(rows) // 5:] if len(rows) >= 5 else rows
        if not tail:
            fail(f"{path}: no episode")
        q.append(sum(number(r, "q_taken", path) for r in tail) / len(tail))
        ret.append(sum(number(r, "discounted_return", path) for r in tail) / len(tail))
    if not q:
        fail(f"{os.path.join(directory, name)}: no seed-*/training.csv")
    return sum(q) / len(q), sum(ret) / len(ret)


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    directory, out = argv
    configurations = []
    for line in open(os.path.join(directory, "configurations.txt")):
        if line.strip():
            name, params, extra = (line.rstrip("\n").split("|") + ["", ""])[:3]
            change = ", ".join(x for x in (params, extra and "env " + extra) if x) or "(the paper's defaults)"
            configurations.append((name, change))

    controls_csv = os.path.join(directory, "run-controls", "episodes.csv")
    if not os.path.isfile(controls_csv):
        fail(f"{controls_csv} does not exist (has scripts/drqn_ablation.sh finished?)")
    controls = read_episodes(controls_csv, FIELDS)
    if "noop" not in controls or "threshold" not in controls:
        fail(f"{controls_csv}: needs noop and threshold")
    harmless = {k for k, e in controls["noop"].items() if e["thresholds_met"] == 1}
    summary = {r["policy"]: r for r in read_csv(os.path.join(directory, "run-controls", "summary.csv"))}

    table = []
    for name, change in configurations:
        run = os.path.join(directory, "run-" + name)
        if not os.path.isdir(run):
            continue  # not run (CAMBENCH_ABL_ONLY)
        episodes = read_episodes(os.path.join(run, "episodes.csv"), FIELDS)
        config = [r for r in read_csv(os.path.join(run, "configurations.csv"))
                  if r["configuration"] == f"drqn(model={name}/seed-*/model.json)"]
        if len(config) != 1:
            fail(f"{run}/configurations.csv: no row drqn(model={name}/seed-*/model.json)")
        config = config[0]
        keys = set.intersection(*(set(e) for e in episodes.values())) & set(controls["noop"])
        if not keys:
            fail(f"{run}: no held-out episode shared by every model and noop")
        untrained, val_return, val_thresholds = validation(directory, name)
        row = {"configuration": name, "change": change, "models": len(episodes),
               "val_return_untrained": untrained, "val_return": val_return,
               "val_thresholds_met_rate": val_thresholds}
        for c in ("return_mean", "return_mean_ci_low", "return_mean_ci_high", "return_iqm", "model_return_sd"):
            row[c] = number(config, c, run + "/configurations.csv")
        row.update(rates(list(episodes.values()), sorted(keys), harmless))
        row["q_taken_tail"], row["discounted_return_tail"] = overestimation(directory, name)
        table.append(row)
    if not table:
        fail(f"{directory}: no run-NAME folder of a configuration in configurations.txt")

    keys = sorted(set(controls["noop"]))
    best = max(range(len(table)), key=lambda i: (table[i]["val_return"], -i))
    for i, row in enumerate(table):
        row["declared"] = int(i == best)
    control_rows = {}
    for policy in controls:
        s = summary.get(policy)
        if s is None:
            fail(f"{directory}/run-controls/summary.csv: no row {policy}")
        row = {"configuration": policy, "change": "control", "models": 1, "val_return_untrained": "",
               "val_return": "", "val_thresholds_met_rate": "", "model_return_sd": "", "q_taken_tail": "",
               "discounted_return_tail": "", "declared": 0}
        for c in ("return_mean", "return_mean_ci_low", "return_mean_ci_high", "return_iqm"):
            row[c] = number(s, c, "run-controls/summary.csv")
        row.update(rates([controls[policy]], [k for k in keys if k in controls[policy]], harmless))
        control_rows[policy] = row
    table += control_rows.values()
    threshold_collisions = control_rows["threshold"]["collision_rate"]
    for row in table:
        row["meets_aim"] = int(meets_aim(row, threshold_collisions))

    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "ablation.csv")
    with open(path + ".partial", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(table)
    os.replace(path + ".partial", path)

    def g(v, digits=4):
        return f"{v:.{digits}g}" if isinstance(v, float) else str(v)

    def pct(v):
        return "" if v == "" else f"{100 * v:.1f} %"

    lines = ["| configuration | change | validation return (untrained) | held-out return [95% CI] | IQM | "
             "collisions | burns, harmless | thresholds met | dv [m/s] | Q taken / return | aim |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in table:
        name = f"**{r['configuration']}** (declared)" if r["declared"] else f"`{r['configuration']}`"
        val = "" if r["val_return"] == "" else f"{g(r['val_return'])} ({g(r['val_return_untrained'])})"
        ret = f"{g(r['return_mean'])} [{g(r['return_mean_ci_low'])}, {g(r['return_mean_ci_high'])}]"
        q = "" if r["q_taken_tail"] == "" else f"{r['q_taken_tail']:.2f} / {r['discounted_return_tail']:.2f}"
        lines.append(f"| {name} | {r['change']} | {val} | {ret} | {g(r['return_iqm'])} | "
                     f"{pct(r['collision_rate'])} | {pct(r['harmless_burn_rate'])} | "
                     f"{pct(r['thresholds_met_rate'])} | {r['dv_mean_mps']:.3f} | {q} | "
                     f"{'met' if r['meets_aim'] else 'no'} |")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(out, "ablation.md.partial"), "w") as f:
        f.write(text)
    os.replace(os.path.join(out, "ablation.md.partial"), os.path.join(out, "ablation.md"))
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
