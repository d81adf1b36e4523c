#!/usr/bin/env python3
"""cambench's SGP4 against python3-sgp4 in one run on one core: evaluations per second.

The same element sets and the same pattern as BM_Sgp4 (one evaluation a minute through a day): Vallado's
28057 (near earth) and 08195 (Molniya, 12 h resonance). Runs cambench's benchmark binary before and
after python3-sgp4 and reports the ratio of the medians. On Debian python3-sgp4 is pure Python (its C++
accelerator is not packaged; `accelerated` below says which one ran). Skips (exit 77) without it.

usage: sgp4_python_bench.py CAMBENCH_MICRO_BENCH [--seconds S]
"""
import argparse
import json
import statistics
import subprocess
import sys
import time

try:
    from sgp4.api import WGS72, Satrec, accelerated
except ImportError:
    print("python3-sgp4 is not installed: skipped")
    sys.exit(77)

SETS = {
    "near_earth": ("1 28057U 03049A   06177.78615833  .00000060  00000-0  35940-4 0  1836",
                   "2 28057  98.4283 247.6961 0000884  88.1964 271.9322 14.35478080140550"),
    "deep_space_resonant": ("1 08195U 75081A   06176.33215444  .00000099  00000-0  11873-3 0   813",
                            "2 08195  64.1586 279.0717 6877146 264.7651  20.2257  2.00491383225656"),
}


def cambench_rates(exe):
    out = subprocess.run([exe, "--benchmark_filter=BM_Sgp4/", "--benchmark_format=json"],
                         capture_output=True, text=True, check=True).stdout
    return {b["name"].split("/")[1]: b["items_per_second"] for b in json.loads(out)["benchmarks"]}


def python_rate(lines, seconds):
    satrec = Satrec.twoline2rv(lines[0], lines[1], WGS72)
    count, minutes, start = 0, 0.0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        for _ in range(1000):
            satrec.sgp4_tsince(minutes)
            minutes = 0.0 if minutes >= 1440.0 else minutes + 1.0
        count += 1000
    return count / (time.perf_counter() - start)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("micro_bench")
    parser.add_argument("--seconds", type=float, default=2.0)
    args = parser.parse_args()
    before = cambench_rates(args.micro_bench)
    python = {name: python_rate(lines, args.seconds) for name, lines in SETS.items()}
    after = cambench_rates(args.micro_bench)
    print(f"python3-sgp4 accelerated: {accelerated}")
    for name in SETS:
        ours = statistics.median([before[name], after[name]])
        print(f"{name}: cambench {ours / 1e6:.3f} M/s (runs {before[name] / 1e6:.3f}, {after[name] / 1e6:.3f}), "
              f"python3-sgp4 {python[name] / 1e6:.4f} M/s, ratio {ours / python[name]:.0f}x")


if __name__ == "__main__":
    main()
