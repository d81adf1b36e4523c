#!/usr/bin/env python3
"""Tables of a `cambench reproduce` folder: DIR/tables/summary.md (Markdown) and summary.tex (LaTeX),
one row per policy from DIR/run/summary.csv, plus the false alarms and missed threats of design §14
counted from DIR/run/episodes.csv against `noop` on the same scenario and seed:

- false alarm: the policy burned although `noop` met every threshold (there was nothing to avoid);
- missed threat: `noop` did not meet the Pc threshold and neither did the policy (final Pc above it).

Usage: reproduce_tables.py DIR
"""
import csv
import os
import sys

PC_THRESHOLD = 1e-4  # design §8's collision-probability threshold (the paper preset's)

def fixed(value, digits):
    """value with `digits` decimals; a value that rounds to zero prints without a minus sign."""
    text = f"{value:.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0 else text


# (header, LaTeX header, function of a summary row and the alarm counts -> cell text)
def ci(row, key, digits):
    return (f"{fixed(float(row[key]), digits)} [{fixed(float(row[key + '_ci_low']), digits)}, "
            f"{fixed(float(row[key + '_ci_high']), digits)}]")


def percent(row, key):
    return fixed(100 * float(row[key]), 1)


def percent_ci(row, key):
    return (f"{fixed(100 * float(row[key]), 1)} [{fixed(100 * float(row[key + '_ci_low']), 1)}, "
            f"{fixed(100 * float(row[key + '_ci_high']), 1)}]")


COLUMNS = [
    ("policy", "policy", lambda r, a: r["policy"]),
    ("episodes", "episodes", lambda r, a: r["n"]),
    ("mean return [95% CI]", "mean return [95\\% CI]", lambda r, a: ci(r, "return_mean", 2)),
    ("IQM return [95% CI]", "IQM return [95\\% CI]", lambda r, a: ci(r, "return_iqm", 2)),
    ("collisions % [95% CI]", "collisions \\% [95\\% CI]", lambda r, a: percent_ci(r, "collision_rate")),
    ("thresholds met %", "thresholds met \\%", lambda r, a: percent(r, "thresholds_met_rate")),
    ("mean Pc", "mean $P_c$", lambda r, a: f"{float(r['pc_total_mean']):.3e}"),
    ("mean dv [m/s]", "mean $\\Delta v$ [m/s]", lambda r, a: fixed(float(r["dv_mean_mps"]), 3)),
    ("mean abs da [m]", "mean $|\\Delta a|$ [m]", lambda r, a: fixed(float(r["abs_da_mean_m"]), 1)),
    ("false alarms", "false alarms", lambda r, a: str(a[0])),
    ("missed threats", "missed threats", lambda r, a: str(a[1])),
]


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no rows")
    return rows


def alarms(episodes):
    """{policy: (false alarms, missed threats)} against noop's episode of the same scenario and seed."""
    noop = {(r["scenario_id"], r["seed"]): r for r in episodes if r["policy"] == "noop" and r["status"] == "ok"}
    counts = {}
    for r in episodes:
        if r["status"] != "ok":
            continue
        base = noop.get((r["scenario_id"], r["seed"]))
        false_alarm = missed = 0
        if base is not None:
            false_alarm = int(base["thresholds_met"] == "1" and int(r["n_burns"]) > 0)
            missed = int(float(base["pc_total"]) > PC_THRESHOLD and float(r["pc_total"]) > PC_THRESHOLD)
        fa, mt = counts.get(r["policy"], (0, 0))
        counts[r["policy"]] = (fa + false_alarm, mt + missed)
    return counts


def latex_escape(text):
    return text.replace("_", "\\_").replace("%", "\\%").replace("&", "\\&")


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    root = sys.argv[1]
    summary = read_csv(os.path.join(root, "run", "summary.csv"))
    counts = alarms(read_csv(os.path.join(root, "run", "episodes.csv")))
    cells = [[fn(r, counts.get(r["policy"], (0, 0))) for _, _, fn in COLUMNS] for r in summary]
    os.makedirs(os.path.join(root, "tables"), exist_ok=True)
    md = ["| " + " | ".join(h for h, _, _ in COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    md += ["| " + " | ".join(f"`{c}`" if k == 0 else c for k, c in enumerate(row)) + " |" for row in cells]
    tex = ["\\begin{tabular}{l" + "r" * (len(COLUMNS) - 1) + "}", "\\hline",
           " & ".join(t for _, t, _ in COLUMNS) + " \\\\", "\\hline"]
    tex += [" & ".join(latex_escape(c) if k == 0 else c for k, c in enumerate(row)) + " \\\\" for row in cells]
    tex += ["\\hline", "\\end{tabular}"]
    for name, lines in (("summary.md", md), ("summary.tex", tex)):
        path = os.path.join(root, "tables", name)
        with open(path + ".tmp", "w") as f:
            f.write("\n".join(lines) + "\n")
        os.replace(path + ".tmp", path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
