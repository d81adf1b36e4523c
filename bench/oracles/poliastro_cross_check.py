#!/usr/bin/env python3
"""Cross-check `cambench propagate` (CVODE, J2) against poliastro's Cowell integration with J2.

Usage: poliastro_cross_check.py PATH/TO/cambench. Exits 77 (skipped) when poliastro is not installed.
Same constants on both sides (poliastro's Earth: k, R, J2), poliastro at rtol 1e-13, over one day.
"""
import subprocess
import sys

try:
    import numpy as np
    from astropy import units as u
    from poliastro.bodies import Earth
    from poliastro.core.perturbations import J2_perturbation
    from poliastro.core.propagation import func_twobody
    from poliastro.twobody import Orbit
    from poliastro.twobody.propagation import CowellPropagator
except Exception as exc:  # the oracle is optional
    print(f"skipping: poliastro is not available ({exc})")
    sys.exit(77)

DURATION_S = 86400.0


def leo_state(position_m, speed_factor, tilt_rad):
    """A LEO state: the position given, velocity perpendicular to it at speed_factor x circular speed."""
    r = np.array(position_m)
    r_hat = r / np.linalg.norm(r)
    # In-plane direction perpendicular to r, tilted about r by tilt_rad away from the equatorial plane.
    east = np.cross([0.0, 0.0, 1.0], r_hat)
    east /= np.linalg.norm(east)
    north = np.cross(r_hat, east)
    direction = np.cos(tilt_rad) * east + np.sin(tilt_rad) * north
    v = speed_factor * np.sqrt(3.986004418e14 / np.linalg.norm(r)) * direction
    return tuple(float(x) for x in np.concatenate([r, v]))


STATES = [
    leo_state((7000000.0, 0.0, 0.0), 1.0, 0.8),
    leo_state((-4200000.0, 5100000.0, 1200000.0), 1.02, 1.7),
    leo_state((3000000.0, -2000000.0, 6000000.0), 0.99, -0.4),
]


def poliastro_final(state):
    # poliastro integrates in km and km/s; cambench gets the same constants in SI units.
    k = Earth.k.to_value(u.m**3 / u.s**2)
    R = Earth.R.to_value(u.m)
    R_km = Earth.R.to_value(u.km)
    J2 = Earth.J2.value

    def f(t0, u_, k_):
        du_kep = func_twobody(t0, u_, k_)
        ax, ay, az = J2_perturbation(t0, u_, k_, J2=J2, R=R_km)
        return du_kep + np.array([0, 0, 0, ax, ay, az])

    orbit = Orbit.from_vectors(Earth, np.array(state[:3]) * u.m, np.array(state[3:]) * u.m / u.s)
    final = orbit.propagate(DURATION_S * u.s, method=CowellPropagator(rtol=1e-13, f=f))
    return np.concatenate([final.r.to_value(u.m), final.v.to_value(u.m / u.s)]), k, R, J2


def cambench_final(exe, state, k, R, J2):
    cmd = [exe, "propagate", "--state", ",".join(repr(x) for x in state), "--duration", str(DURATION_S),
           "--step", str(DURATION_S), "--force-model", "j2", "--mu", repr(k), "--radius", repr(R),
           "--j2", repr(J2)]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip().splitlines()
    return np.array([float(x) for x in out[-1].split(",")[1:]])


def main():
    exe = sys.argv[1]
    worst = 0.0
    for state in STATES:
        reference, k, R, J2 = poliastro_final(state)
        ours = cambench_final(exe, state, k, R, J2)
        error_m = float(np.linalg.norm(ours[:3] - reference[:3]))
        worst = max(worst, error_m)
        print(f"state {state}: |dr| = {error_m:.4f} m after {DURATION_S:.0f} s")
    if worst >= 1.0:
        print(f"FAIL: worst position difference {worst:.4f} m >= 1 m")
        return 1
    print(f"ok: worst position difference {worst:.4f} m < 1 m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
