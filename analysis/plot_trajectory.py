#!/usr/bin/env python3
"""Figure of a `cambench propagate` trajectory: altitude over time and the orbit seen from above.

Usage: plot_trajectory.py TRAJECTORY.csv OUT.png [--radius R_M]
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

EXPECTED_HEADER = ["t_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"]


def read_trajectory(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or rows[0] != EXPECTED_HEADER:
        sys.exit(f"{path}:1: expected header {','.join(EXPECTED_HEADER)}")
    columns = {name: [] for name in EXPECTED_HEADER}
    for line_number, row in enumerate(rows[1:], start=2):
        if len(row) != len(EXPECTED_HEADER):
            sys.exit(f"{path}:{line_number}: expected {len(EXPECTED_HEADER)} fields, got {len(row)}")
        for name, value in zip(EXPECTED_HEADER, row):
            try:
                columns[name].append(float(value))
            except ValueError:
                sys.exit(f"{path}:{line_number}: field {name}: '{value}' is not a number")
    return columns


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("trajectory")
    parser.add_argument("output")
    parser.add_argument("--radius", type=float, default=6378136.3, help="Earth radius in metres (egm96)")
    args = parser.parse_args()

    c = read_trajectory(args.trajectory)
    hours = [t / 3600.0 for t in c["t_s"]]
    altitude_km = [((x * x + y * y + z * z) ** 0.5 - args.radius) / 1e3 for x, y, z in zip(c["x_m"], c["y_m"], c["z_m"])]

    fig, (ax_alt, ax_xy) = plt.subplots(1, 2, figsize=(11, 4.5))
    ax_alt.plot(hours, altitude_km, lw=1.2)
    ax_alt.set_xlabel("time since epoch [h]")
    ax_alt.set_ylabel("altitude above the equatorial radius [km]")
    ax_alt.grid(alpha=0.3)
    ax_xy.plot([x / 1e3 for x in c["x_m"]], [y / 1e3 for y in c["y_m"]], lw=0.8)
    earth = plt.Circle((0, 0), args.radius / 1e3, fill=False, ls="--", color="grey", label="equatorial radius")
    ax_xy.add_patch(earth)
    ax_xy.legend(loc="upper right", fontsize="small")
    ax_xy.set_aspect("equal")
    ax_xy.set_xlabel("x [km]")
    ax_xy.set_ylabel("y [km]")
    ax_xy.set_title("orbit projected on the equatorial plane")
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)


if __name__ == "__main__":
    main()
