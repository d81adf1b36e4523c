#!/usr/bin/env python3
"""Figures of a `cambench reproduce` folder, written to DIR/figures/:

- training_curves.png  loss and return per training episode, DRQN on 1 vs many environments
                       (the paper's Figures 4-5; many: the paper's and the declared configuration,
                       each the mean over its training seeds), with a moving average;
- returns.png          the distribution of episode returns per policy on the held-out bank;
- pc_vs_dv.png         final total Pc against delta-v per episode, with the Pc and fuel thresholds;
- rates.png            collision rate and thresholds-met rate per policy with 95 % Wilson intervals;
- geometry.png         the encounter plane of one scenario before and after the DRQN's maneuver:
                       the miss, the combined covariance's 1/2/3-sigma ellipses, the hard-body radius;
- sweep_heatmap.png    the grid search's final mean training return.

Usage: reproduce_figures.py DIR
"""
import glob
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Ellipse  # noqa: E402
from reproduce_tables import read_csv  # noqa: E402  (beside this script)

PC_THRESHOLD = 1e-4   # design §8
FUEL_THRESHOLD = 10.0  # m/s, design §8's fuel threshold
PC_FLOOR = 1e-12      # Pc 0 drawn here on the log axis


def short(policy):
    """A label: `drqn(model=drqn-1env/model.json)` becomes `drqn 1env`, and
    `drqn(model=drqn-200env/seed-2023/model.json)` `drqn 200env seed-2023`; other specs stay."""
    if policy.startswith("drqn(model=") and policy.endswith(")"):
        parts = os.path.dirname(policy[len("drqn(model="):-1]).split("/")
        return "drqn " + " ".join(parts[-2:] if parts[-1].startswith("seed-") else parts[-1:]).replace("drqn-", "")
    return policy


def number(row, key, path):
    try:
        return float(row[key])
    except (KeyError, ValueError):
        sys.exit(f"{path}: field {key}: '{row.get(key)}' is not a number")


def save(fig, root, name):
    path = os.path.join(root, "figures", name)
    fig.savefig(path + ".tmp.png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    os.replace(path + ".tmp.png", path)


def moving_average(values, window):
    out = []
    for k in range(len(values)):
        part = [v for v in values[max(0, k - window + 1):k + 1] if not math.isnan(v)]
        out.append(sum(part) / len(part) if part else math.nan)
    return out


def seed_mean_curves(folder):
    """(episodes, mean loss, return) of a training folder: its training.csv, or the mean over the
    training seeds of its seed-*/training.csv (NaN losses, before learning starts, left out)."""
    paths = [os.path.join(folder, "training.csv")]
    if not os.path.isfile(paths[0]):
        paths = sorted(glob.glob(os.path.join(folder, "seed-*", "training.csv")))
        if not paths:
            sys.exit(f"{folder}: no training.csv and no seed-*/training.csv")
    tables = [read_csv(p) for p in paths]
    n = min(len(t) for t in tables)
    mean = lambda values: (sum(v for v in values if not math.isnan(v)) / sum(not math.isnan(v) for v in values)
                           if any(not math.isnan(v) for v in values) else math.nan)
    episodes = [int(r["episode"]) for r in tables[0][:n]]
    loss = [mean([float(t[k]["mean_loss"]) if t[k]["mean_loss"] else math.nan for t in tables]) for k in range(n)]
    ret = [mean([number(t[k], "return", p) for t, p in zip(tables, paths)]) for k in range(n)]
    return episodes, loss, ret, len(paths)


def training_curves(root):
    dirs = sorted(glob.glob(os.path.join(root, "drqn-*env")), key=lambda d: int(d.rsplit("-", 1)[1][:-3]))
    dirs += [d + "-declared" for d in dirs if os.path.isdir(d + "-declared")]
    fig, axes = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for d in dirs:
        episodes, loss, ret, seeds = seed_mean_curves(d)
        n_env = int(os.path.basename(d).split("-")[1][:-3])
        label = f"{n_env} environment" + ("s" if n_env != 1 else "")
        if d.endswith("-declared"):
            label += ", declared configuration"
        if seeds > 1:
            label += f" (mean of {seeds} training seeds)"
        window = max(1, len(episodes) // 20)
        line, = axes[0].plot(episodes, loss, alpha=0.3)
        axes[0].plot(episodes, moving_average(loss, window), color=line.get_color(), label=label)
        axes[1].plot(episodes, ret, alpha=0.3, color=line.get_color())
        axes[1].plot(episodes, moving_average(ret, window), color=line.get_color(), label=label)
    axes[0].set_ylabel("mean Huber loss per episode\n(scaled reward units)")
    axes[0].set_yscale("log")
    axes[1].set_ylabel("episode return")
    axes[1].set_yscale("symlog", linthresh=10)
    axes[1].set_xlabel("training episode")
    for ax in axes:
        ax.legend()
        ax.grid(alpha=0.3)
    axes[0].set_title("DRQN training (thin: per episode; thick: moving average)")
    save(fig, root, "training_curves.png")


def episodes_by_policy(root):
    path = os.path.join(root, "run", "episodes.csv")
    by_policy = {}
    for r in read_csv(path):
        if r["status"] != "ok":
            continue
        by_policy.setdefault(r["policy"], []).append(
            (number(r, "return", path), number(r, "pc_total", path), number(r, "dv_mps", path)))
    return by_policy


def returns(root, by_policy):
    names = list(by_policy)
    fig, ax = plt.subplots(figsize=(max(7, 1.4 * len(names)), 5))
    data = [[e[0] for e in by_policy[n]] for n in names]
    ax.boxplot(data, showfliers=False, whis=(5, 95))
    for k, values in enumerate(data, start=1):
        spread = [k + 0.25 * ((7 * j) % 13 / 13 - 0.5) for j in range(len(values))]  # deterministic jitter
        ax.scatter(spread, values, s=4, alpha=0.35)
    ax.set_xticks(range(1, len(names) + 1), [short(n).replace("(", "\n(") for n in names], fontsize=8)
    ax.set_yscale("symlog", linthresh=1)
    ax.set_ylim(top=0.5)  # returns are never positive
    ax.set_ylabel("episode return (symlog)")
    ax.set_title("Returns on the held-out bank (box: quartiles, whiskers: 5-95 %)")
    ax.grid(alpha=0.3, axis="y")
    save(fig, root, "returns.png")


def pc_vs_dv(root, by_policy):
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for name, eps in by_policy.items():
        ax.scatter([e[2] for e in eps], [max(e[1], PC_FLOOR) for e in eps], s=6, alpha=0.5, label=short(name))
    ax.axhline(PC_THRESHOLD, color="k", linestyle="--", linewidth=1)
    ax.axvline(FUEL_THRESHOLD, color="k", linestyle=":", linewidth=1)
    ax.text(0.01, PC_THRESHOLD * 1.5, "Pc threshold 1e-4", fontsize=8)
    ax.set_yscale("log")
    ax.set_xscale("symlog", linthresh=0.01)
    largest = max([e[2] for eps in by_policy.values() for e in eps] + [FUEL_THRESHOLD])
    ax.set_xlim(0, 1.3 * largest)  # delta-v is never negative
    ax.set_xlabel("delta-v used [m/s] (fuel threshold 10 m/s dotted)")
    ax.set_ylabel(f"final total Pc (0 drawn at {PC_FLOOR:g})")
    ax.legend(fontsize=7, markerscale=2)
    ax.grid(alpha=0.3)
    save(fig, root, "pc_vs_dv.png")


def wilson(successes, n, z=1.959963984540054):
    if n == 0:
        return (0.0, 0.0)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, centre - half), min(1.0, centre + half))


def rates(root):
    path = os.path.join(root, "run", "summary.csv")
    rows = read_csv(path)
    names = [short(r["policy"]) for r in rows]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
    for ax, key, title in ((axes[0], "collision_rate", "collision rate"),
                           (axes[1], "thresholds_met_rate", "thresholds met")):
        values, low, high = [], [], []
        for r in rows:
            v = number(r, key, path)
            if key == "collision_rate":
                lo, hi = number(r, key + "_ci_low", path), number(r, key + "_ci_high", path)
            else:  # summary.csv has the share; its Wilson interval from n
                n = int(r["n"]) - int(r["n_error"])
                lo, hi = wilson(round(v * n), n)
            values.append(100 * v)
            low.append(100 * (v - lo))
            high.append(100 * (hi - v))
        ax.barh(range(len(names)), values, xerr=[low, high], capsize=3, alpha=0.8)
        ax.set_title(f"{title}, % (95 % Wilson interval)")
        ax.grid(alpha=0.3, axis="x")
    axes[0].set_yticks(range(len(names)), names, fontsize=8)
    axes[0].invert_yaxis()
    save(fig, root, "rates.png")


def ellipse(ax, x, y, cxx, cxy, cyy, color, label):
    vals, vecs = eigen2(cxx, cxy, cyy)
    angle = math.degrees(math.atan2(vecs[1], vecs[0]))
    for k in (1, 2, 3):
        ax.add_patch(Ellipse((x, y), 2 * k * math.sqrt(max(vals[0], 0)), 2 * k * math.sqrt(max(vals[1], 0)),
                             angle=angle, fill=False, color=color, alpha=1.0 - 0.25 * k,
                             label=label if k == 1 else None))
    ax.plot([x], [y], "o", color=color)


def eigen2(cxx, cxy, cyy):
    """Eigenvalues (largest first) and the first eigenvector of a symmetric 2x2 matrix."""
    mean, diff = (cxx + cyy) / 2, (cxx - cyy) / 2
    r = math.hypot(diff, cxy)
    l1, l2 = mean + r, mean - r
    if abs(cxy) > 1e-300:
        v = (l1 - cyy, cxy)
    else:
        v = (1.0, 0.0) if cxx >= cyy else (0.0, 1.0)
    norm = math.hypot(*v)
    return (l1, l2), (v[0] / norm, v[1] / norm)


def geometry(root):
    with open(os.path.join(root, "geometry.json")) as f:
        g = json.load(f)
    fig, ax = plt.subplots(figsize=(6.5, 6.5))
    if not g.get("burned"):
        ax.text(0.5, 0.5, "no maneuver against a real threat\nin this reproduction", ha="center", va="center")
        ax.set_axis_off()
        save(fig, root, "geometry.png")
        return
    b, a = g["before"], g.get("after")
    encounters = [(b, "tab:red", "before (noop)")] + ([(a, "tab:blue", "after (the policy)")] if a else [])

    def draw(axis, which):
        for e, color, label in which:
            ellipse(axis, e["x_m"], e["y_m"], e["cov_xx_m2"], e["cov_xy_m2"], e["cov_yy_m2"], color,
                    f"{label}: miss {e['miss_m']:.0f} m, Pc {e['pc']:.2e}")
        axis.add_patch(Circle((0, 0), g["hbr_m"], color="k", alpha=0.6, label=f"hard-body radius {g['hbr_m']:.1f} m"))
        span = 1.15 * max(max(abs(e["x_m"]) + 3.2 * math.sqrt(e["cov_xx_m2"]),
                              abs(e["y_m"]) + 3.2 * math.sqrt(e["cov_yy_m2"]), 1.5 * g["hbr_m"]) for e, _, _ in which)
        axis.set_xlim(-span, span)
        axis.set_ylim(-span, span)
        axis.set_aspect("equal")
        axis.grid(alpha=0.3)

    draw(ax, encounters)
    ax.legend(fontsize=8, loc="upper left")
    # The unmaneuvered encounter close up: its covariance ellipses and the hard-body radius.
    inset = ax.inset_axes([0.57, 0.04, 0.4, 0.4])
    draw(inset, encounters[:1])
    inset.tick_params(labelsize=6)
    inset.set_title("before, close up", fontsize=7)
    dv = g["burn"]["dv_mps"]
    ax.set_title(f"{g['scenario_id']}, seed {g['seed']}: {g['policy']}\n"
                 f"first of {g['outcome']['n_burns']} burns (total {g['outcome']['dv_mps']:.2f} m/s): "
                 f"t = {g['burn']['time_s']:.0f} s, dv {g['burn']['dv_frame']} = ({dv[0]:g}, {dv[1]:g}, {dv[2]:g}) m/s",
                 fontsize=9)
    ax.set_xlabel("encounter plane x [m] (along noop's miss)")
    ax.set_ylabel("encounter plane y [m]")
    save(fig, root, "geometry.png")


def sweep_heatmap(root):
    path = os.path.join(root, "sweep", "sweep.csv")
    rows = read_csv(path)
    keys = [k for k in rows[0] if k not in ("point", "policy", "final_return", "final_loss", "wall_s")]
    if len(keys) != 2:
        sys.exit(f"{path}: a heatmap needs a grid of two keys, got {keys}")
    xs = list(dict.fromkeys(r[keys[1]] for r in rows))
    ys = list(dict.fromkeys(r[keys[0]] for r in rows))
    grid = [[math.nan] * len(xs) for _ in ys]
    for r in rows:
        grid[ys.index(r[keys[0]])][xs.index(r[keys[1]])] = number(r, "final_return", path)
    fig, ax = plt.subplots(figsize=(1.8 * len(xs) + 2, 1.2 * len(ys) + 2))
    image = ax.imshow(grid, cmap="viridis")
    for i, row in enumerate(grid):
        for j, v in enumerate(row):
            ax.text(j, i, f"{v:.1f}", ha="center", va="center", color="w", fontsize=9)
    ax.set_xticks(range(len(xs)), xs)
    ax.set_yticks(range(len(ys)), ys)
    ax.set_xlabel(keys[1])
    ax.set_ylabel(keys[0])
    ax.set_title("grid search: mean return of the last fifth of training")
    fig.colorbar(image, ax=ax)
    save(fig, root, "sweep_heatmap.png")


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    root = sys.argv[1]
    os.makedirs(os.path.join(root, "figures"), exist_ok=True)
    by_policy = episodes_by_policy(root)
    training_curves(root)
    returns(root, by_policy)
    pc_vs_dv(root, by_policy)
    rates(root)
    geometry(root)
    sweep_heatmap(root)
    return 0


if __name__ == "__main__":
    sys.exit(main())
