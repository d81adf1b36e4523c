#!/usr/bin/env python3
"""Checks a `cambench reproduce` folder (ctest): every figure is a PNG that matplotlib reads back with
content, and every number in tables/summary.md and summary.tex equals the CSVs' to the digits shown
(summary.csv's columns; false alarms and missed threats recounted here from episodes.csv), and so
does every number of the study's tables/study.md (study/summary.csv for one model,
study/configurations.csv for a configuration's training seeds; burns in harmless episodes recounted
here from study/episodes.csv).

Usage: check_reproduction.py DIR
"""
import csv
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402

FIGURES = ["training_curves.png", "returns.png", "pc_vs_dv.png", "rates.png", "geometry.png", "sweep_heatmap.png"]
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e[-+]\d+)?")


def fail(message):
    print(f"FAILED: {message}")
    sys.exit(1)


def check_figures(root):
    for name in FIGURES:
        path = os.path.join(root, "figures", name)
        with open(path, "rb") as f:
            if f.read(8) != b"\x89PNG\r\n\x1a\n":
                fail(f"{path}: not a PNG")
        image = matplotlib.image.imread(path)
        if image.shape[0] < 200 or image.shape[1] < 200 or float(image[..., :3].std()) < 0.01:
            fail(f"{path}: {image.shape[1]} x {image.shape[0]}, std {float(image[..., :3].std()):.4f}: empty?")


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def expected_rows(root):
    """Per policy, the numbers its table row must show, as (value, how it was rounded)."""
    summary = read_rows(os.path.join(root, "run", "summary.csv"))
    episodes = read_rows(os.path.join(root, "run", "episodes.csv"))
    noop = {(r["scenario_id"], r["seed"]): r for r in episodes if r["policy"] == "noop"}
    rows = {}
    for s in summary:
        p = s["policy"]
        mine = [r for r in episodes if r["policy"] == p and r["status"] == "ok"]
        false_alarms = sum(1 for r in mine if noop[(r["scenario_id"], r["seed"])]["thresholds_met"] == "1"
                           and int(r["n_burns"]) > 0)
        missed = sum(1 for r in mine if float(noop[(r["scenario_id"], r["seed"])]["pc_total"]) > 1e-4
                     and float(r["pc_total"]) > 1e-4)
        values = [float(s["n"])]
        for key in ("return_mean", "return_iqm"):
            values += [float(s[key]), float(s[key + "_ci_low"]), float(s[key + "_ci_high"])]
        values += [100 * float(s[k]) for k in ("collision_rate", "collision_rate_ci_low", "collision_rate_ci_high")]
        values += [100 * float(s["thresholds_met_rate"]), float(s["pc_total_mean"]), float(s["dv_mean_mps"]),
                   float(s["abs_da_mean_m"]), false_alarms, missed]
        rows[p] = values
    return rows


def shown_equal(text, value):
    """|shown - value| within half a unit of the last digit shown (relative for e-notation)."""
    shown = float(text)
    if "e" in text:
        mantissa = text.split("e")[0]
        digits = len(mantissa.split(".")[1]) if "." in mantissa else 0
        return abs(shown - value) <= 0.5 * 10 ** (-digits) * 10 ** int(text.split("e")[1]) * (1 + 1e-9)
    digits = len(text.split(".")[1]) if "." in text else 0
    return abs(shown - value) <= 0.5 * 10 ** (-digits) * (1 + 1e-9)


def expected_study_rows(root):
    """Per study.md row (a policy, or a configuration's seed-* label), the numbers after its first
    two cells: models, episodes, return mean and its interval, IQM, collisions %, harmless episodes
    with a burn %, thresholds met %, mean dv."""
    study = os.path.join(root, "study")
    episodes = [r for r in read_rows(os.path.join(study, "episodes.csv")) if r["status"] == "ok"]
    harmless = {(r["scenario_id"], r["seed"]) for r in episodes if r["policy"] == "noop" and r["thresholds_met"] == "1"}
    seed = re.compile(r"/seed-[0-9]+/")

    def harmless_burns(members):
        calm = [r for r in episodes if r["policy"] in members and (r["scenario_id"], r["seed"]) in harmless]
        return 100 * sum(int(r["n_burns"]) > 0 for r in calm) / len(calm) if calm else None

    def numbers(row, models, members):
        values = [models, float(row["n"])]
        values += [float(row[k]) for k in ("return_mean", "return_mean_ci_low", "return_mean_ci_high", "return_iqm")]
        values += [100 * float(row["collision_rate"]), harmless_burns(members),
                   100 * float(row["thresholds_met_rate"]), float(row["dv_mean_mps"])]
        return [v for v in values if v is not None]

    summary = read_rows(os.path.join(study, "summary.csv"))
    rows = {s["policy"]: numbers(s, 1, {s["policy"]}) for s in summary if not seed.search(s["policy"])}
    for c in read_rows(os.path.join(study, "configurations.csv")):
        members = {s["policy"] for s in summary if seed.sub("/seed-*/", s["policy"]) == c["configuration"]}
        rows[c["configuration"]] = numbers(c, float(c["models"]), members)
    return rows


def check_table(path, rows, separator, policy_of, skip_cells=0):
    with open(path) as f:
        lines = [l for l in f.read().splitlines() if separator in l]
    seen = 0
    for line in lines:
        cells = [c.strip() for c in line.strip("| \\").split(separator)]
        policy = policy_of(cells[0])
        if policy not in rows:
            continue
        numbers = [m for c in cells[1 + skip_cells:] for m in NUMBER.findall(c)]
        expected = rows[policy]
        if len(numbers) != len(expected):
            fail(f"{path}: {policy}: {len(numbers)} numbers, expected {len(expected)}")
        for k, (text, value) in enumerate(zip(numbers, expected)):
            if not shown_equal(text, value):
                fail(f"{path}: {policy}: number {k + 1} is {text}, the CSVs give {value!r}")
        seen += 1
    if seen != len(rows):
        fail(f"{path}: {seen} policy rows, summary.csv has {len(rows)}")


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    root = sys.argv[1]
    check_figures(root)
    rows = expected_rows(root)
    check_table(os.path.join(root, "tables", "summary.md"), rows, "|", lambda c: c.strip("`"))
    check_table(os.path.join(root, "tables", "summary.tex"), rows, "&", lambda c: c.replace("\\_", "_"))
    study_rows = expected_study_rows(root)
    check_table(os.path.join(root, "tables", "study.md"), study_rows, "|", lambda c: c.strip("`"), skip_cells=1)
    print(f"ok: {len(FIGURES)} figures, {len(rows)} policies in both tables, {len(study_rows)} rows in the study's")
    return 0


if __name__ == "__main__":
    sys.exit(main())
