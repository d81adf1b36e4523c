#!/usr/bin/env python3
"""Cross-check `cambench propagate --line1 --line2` (cambench's SGP4) against python3-sgp4 on real TLEs.

Usage: sgp4_cross_check.py PATH/TO/cambench DATA_DIR. Exits 77 (skipped) when python3-sgp4 is absent.
python3-sgp4 is Brandon Rhodes' port of Vallado's SGP4 (WGS72, operation mode 'i'). Every 25th element
set of each snapshot in DATA_DIR/tle, and every deep-space one of the active catalog, over one day
from its epoch in hourly steps: positions must agree within 1 mm and velocities within 1 mm/s, and
both sides must stop with the same error code where SGP4 fails. Every 5th of those sets also in
operation mode 'a' (AFSPC), every 6 hours.
"""
import math
import pathlib
import subprocess
import sys

try:
    from sgp4.api import WGS72, Satrec
    from sgp4.earth_gravity import wgs72
    from sgp4.io import twoline2rv
    from sgp4.propagation import sgp4 as sgp4_propagate
except Exception as exc:  # the oracle is optional
    print(f"skipping: python3-sgp4 is not available ({exc})")
    sys.exit(77)

STEP_S = 3600.0
DURATION_S = 86400.0


def element_sets(path):
    """(name, line1, line2) of a three-line file."""
    lines = [line.rstrip("\r\n") for line in path.read_text().splitlines()]
    sets = []
    for i, line in enumerate(lines):
        if line.startswith("1 ") and i + 1 < len(lines) and lines[i + 1].startswith("2 "):
            sets.append((lines[i - 1].strip() if i > 0 else "", line, lines[i + 1]))
    return sets


def cambench_states(exe, line1, line2, mode="i", step_s=STEP_S):
    result = subprocess.run(
        [exe, "propagate", "--line1", line1, "--line2", line2, "--duration", str(DURATION_S), "--step", str(step_s),
         "--sgp4-mode", mode],
        capture_output=True, text=True)
    if result.returncode != 0:
        return None, result.stderr
    rows = [list(map(float, row.split(","))) for row in result.stdout.splitlines()[1:]]
    return rows, ""


def main():
    exe, data_dir = sys.argv[1], pathlib.Path(sys.argv[2]) / "tle"
    chosen = []
    for path in sorted(data_dir.glob("*.txt")):
        sets = element_sets(path)
        chosen += [(path.name,) + s for s in sets[::25]]
        if path.name.startswith("active"):
            # Periods of 225 min or more: SDP4 with the lunar-solar terms and the resonances.
            chosen += [(path.name,) + s for s in sets if float(s[2][52:63]) < 1440.0 / 225.0][::10]
    worst_r_m, worst_v_mps, compared, failures, deep = 0.0, 0.0, 0, 0, 0
    for file_name, name, line1, line2 in chosen:
        satrec = Satrec.twoline2rv(line1, line2, WGS72)
        deep += satrec.method == "d"
        rows, error = cambench_states(exe, line1, line2)
        expected_error = 0
        for k in range(int(DURATION_S / STEP_S) + 1):
            e, _, _ = satrec.sgp4_tsince(k * STEP_S / 60.0)
            if e != 0:
                expected_error = e
                break
        if rows is None:
            if expected_error == 0 or f"code {expected_error}" not in error:
                print(f"FAIL {file_name} {name}: cambench failed ({error.strip()}), python3-sgp4 code {expected_error}")
                failures += 1
            continue
        if expected_error != 0:
            print(f"FAIL {file_name} {name}: python3-sgp4 stops with code {expected_error}, cambench does not")
            failures += 1
            continue
        for row in rows:
            e, r_km, v_kmps = satrec.sgp4_tsince(row[0] / 60.0)
            dr = max(abs(row[1 + i] - 1000.0 * r_km[i]) for i in range(3))
            dv = max(abs(row[4 + i] - 1000.0 * v_kmps[i]) for i in range(3))
            worst_r_m, worst_v_mps = max(worst_r_m, dr), max(worst_v_mps, dv)
            compared += 1
            if dr > 1e-3 or dv > 1e-3 or not math.isfinite(dr + dv):
                print(f"FAIL {file_name} {name} t={row[0]} s: position off {dr} m, velocity {dv} m/s")
                failures += 1
                break
    print(f"{len(chosen)} element sets ({deep} deep-space), {compared} states: worst position difference "
          f"{worst_r_m:.3g} m, velocity {worst_v_mps:.3g} m/s; {failures} failures")

    # Operation mode 'a' against the library's own 'a' (its pure-Python path takes the mode).
    worst_a_m, compared_a = 0.0, 0
    for file_name, name, line1, line2 in chosen[::5]:
        rows, error = cambench_states(exe, line1, line2, mode="a", step_s=21600.0)
        satrec = twoline2rv(line1, line2, wgs72, opsmode="a")
        if rows is None:
            print(f"FAIL {file_name} {name}: cambench failed in mode a ({error.strip()})")
            failures += 1
            continue
        for row in rows:
            r_km, v_kmps = sgp4_propagate(satrec, row[0] / 60.0)
            dr = max(abs(row[1 + i] - 1000.0 * r_km[i]) for i in range(3))
            dv = max(abs(row[4 + i] - 1000.0 * v_kmps[i]) for i in range(3))
            worst_a_m = max(worst_a_m, dr)
            compared_a += 1
            if dr > 1e-3 or dv > 1e-3:
                print(f"FAIL {file_name} {name} mode a t={row[0]} s: position off {dr} m, velocity {dv} m/s")
                failures += 1
                break
    print(f"mode a: {len(chosen[::5])} element sets, {compared_a} states: worst position difference {worst_a_m:.3g} m")
    sys.exit(1 if failures or compared < 100 or compared_a < 20 else 0)


if __name__ == "__main__":
    main()
