#!/usr/bin/env python3
"""The DRQN study's table of a `cambench reproduce` folder (docs/drqn.md, "Results"): every model of
DIR/study/ (the first held-out scenarios, seed 0) beside the controls, written to DIR/tables/study.md
and study.csv, one row per

- control (noop, threshold, random, blind) and single-environment DRQN (the planted hit, and each
  environment drawn from the training bank, with whether noop meets every threshold on it:
  DIR/study/drawn-K-noop/), from study/summary.csv;
- many-environment configuration (the paper's, the declared one), over its training seeds, from
  study/configurations.csv (crossed-bootstrap intervals over seeds and scenarios);

with the collision rate, the share of harmless episodes (noop meets every threshold) with a burn,
thresholds met, mean dv and whether the row meets the study's aim (aim.py).

Usage: reproduce_study.py DIR
"""
import csv
import os
import re
import sys

from aim import meets_aim, rates
from episodes_table import number, read_episodes, read_table

FIELDS = {"return": float, "collision": int, "n_burns": int, "thresholds_met": int, "dv_mps": float,
          "pc_total": float}
COLUMNS = ["policy", "trained_on", "models", "n", "return_mean", "return_mean_ci_low", "return_mean_ci_high",
           "return_iqm", "collision_rate", "harmless_episodes", "harmless_burn_rate", "thresholds_met_rate",
           "dv_mean_mps", "meets_aim"]
CONTROLS = ["noop", "threshold", "random", "blind"]
SEED = re.compile(r"/seed-[0-9]+/")  # configurations.csv's seed-* part


def read_csv(path):
    return read_table(path, "has the reproduction's study step finished?")


def fail(message):
    sys.exit(f"reproduce_study.py: {message}")


def model_of(policy):
    return policy[len("drqn(model="):-1] if policy.startswith("drqn(model=") and policy.endswith(")") else ""


def drawn_environment(study, folder):
    """'gen-... (harmless|threat, noop Pc x)' for a drawn environment's folder name drqn-1env-drawn-K."""
    k = folder.rsplit("-", 1)[1]
    path = os.path.join(study, f"drawn-{k}-noop", "episodes.csv")
    noop = read_episodes(path, FIELDS).get("noop", {})
    if len(noop) != 1:
        fail(f"{path}: expected noop's one episode")
    (scenario, _), e = next(iter(noop.items()))
    kind = "harmless" if e["thresholds_met"] else "threat"
    return f"{scenario} ({kind}: noop Pc {e['pc_total']:.2g})"


def main(argv):
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    root = argv[0]
    study = os.path.join(root, "study")
    episodes_csv = os.path.join(study, "episodes.csv")
    if not os.path.isfile(episodes_csv):
        fail(f"{episodes_csv} does not exist (has the reproduction's study step finished?)")
    episodes = read_episodes(episodes_csv, FIELDS)
    if "noop" not in episodes or "threshold" not in episodes:
        fail(f"{episodes_csv}: needs noop and threshold")
    harmless = {k for k, e in episodes["noop"].items() if e["thresholds_met"] == 1}
    summary_path = os.path.join(study, "summary.csv")
    configurations_path = os.path.join(study, "configurations.csv")
    summary = {r["policy"]: r for r in read_csv(summary_path)}
    configurations = read_csv(configurations_path)
    in_configuration = {p for p in summary if SEED.search(model_of(p))}

    table = []
    for policy in CONTROLS + [p for p in summary if model_of(p) and p not in in_configuration]:
        if policy not in summary or policy not in episodes:
            fail(f"{study}: no episodes of {policy}")
        folder = os.path.dirname(model_of(policy))
        trained_on = ("" if not folder else "a planted hit" if folder == "drqn-1env"
                      else drawn_environment(study, folder) if "-drawn-" in folder else folder)
        row = {"policy": policy, "trained_on": trained_on, "models": 1}
        for c in ("return_mean", "return_mean_ci_low", "return_mean_ci_high", "return_iqm"):
            row[c] = number(summary[policy], c, summary_path)
        row.update(rates([episodes[policy]], sorted(episodes[policy]), harmless))
        table.append(row)
    for config in configurations:
        name = config["configuration"]
        models = sorted(p for p in in_configuration if SEED.sub("/seed-*/", p) == name)
        if len(models) != int(number(config, "models", configurations_path)):
            fail(f"{configurations_path}: {name}: {config['models']} models, the study ran {len(models)}")
        keys = set.intersection(*(set(episodes[p]) for p in models))
        declared = os.path.dirname(os.path.dirname(model_of(name))).endswith("-declared")
        row = {"policy": name, "models": len(models),
               "trained_on": "the training bank, " + ("the declared configuration" if declared else "the paper's")}
        for c in ("return_mean", "return_mean_ci_low", "return_mean_ci_high", "return_iqm"):
            row[c] = number(config, c, configurations_path)
        row.update(rates([episodes[p] for p in models], sorted(keys), harmless))
        if row["n"] != int(number(config, "n", configurations_path)):
            fail(f"{configurations_path}: {name}: n {config['n']}, the episodes give {row['n']}")
        table.append(row)
    threshold_collisions = table[CONTROLS.index("threshold")]["collision_rate"]
    for row in table:
        row["meets_aim"] = int(meets_aim(row, threshold_collisions))

    out = os.path.join(root, "tables")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "study.csv.partial"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(table)
    os.replace(os.path.join(out, "study.csv.partial"), os.path.join(out, "study.csv"))

    def g(v):
        return f"{v:.4g}"

    def pct(v):
        return "" if v == "" else f"{100 * v:.1f} %"

    lines = ["| policy | trained on | models | episodes | return [95% CI] | IQM | collisions | "
             "burns, harmless | thresholds met | dv [m/s] | aim |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in table:
        lines.append(f"| `{r['policy']}` | {r['trained_on']} | {r['models']} | {r['n']} | "
                     f"{g(r['return_mean'])} [{g(r['return_mean_ci_low'])}, {g(r['return_mean_ci_high'])}] | "
                     f"{g(r['return_iqm'])} | {pct(r['collision_rate'])} | {pct(r['harmless_burn_rate'])} | "
                     f"{pct(r['thresholds_met_rate'])} | {r['dv_mean_mps']:.3f} | "
                     f"{'met' if r['meets_aim'] else 'no'} |")
    with open(os.path.join(out, "study.md.partial"), "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(os.path.join(out, "study.md.partial"), os.path.join(out, "study.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
