#!/usr/bin/env python3
"""The Python package's costs: the overhead of CamEnv.step from Python against the same
steps made in C++ by a twin environment, and VectorEnv's throughput on 1 and 2 threads.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_env_bench.py [--quick] [--env features=fast]

Every figure is a ratio against a baseline measured in the same run (the machines are shared): the
best of several alternating repetitions of each side.
"""

import argparse
import json
import os
import platform
import time

import numpy as np

import cambench


def actions_for(rng, n):
    """Mostly coasting one base step, now and then a small burn: a learner's episode."""
    burns = [((r * 5 + t) * 5 + 0) * 5 for r in range(5) for t in range(5)][1:]
    return [int(rng.choice(burns)) if rng.random() < 0.05 else 0 for _ in range(n)]


def step_overhead(bank, repeats, scenarios, env_options):
    env = cambench.CamEnv(bank, env=env_options)
    rng = np.random.default_rng(5)
    python_s, cxx_s, steps = 0.0, 0.0, 0
    for scenario in range(scenarios):
        actions = actions_for(rng, 2000)
        best_py, best_cxx = float("inf"), float("inf")
        for _ in range(repeats):
            env.reset(options={"scenario": scenario, "noise_seed": 7})
            n = 0
            start = time.perf_counter()
            for a in actions:
                _, _, terminated, _, _ = env.step(a)
                n += 1
                if terminated:
                    break
            best_py = min(best_py, time.perf_counter() - start)
            seconds, made = env._env._time_steps(scenario, 7, actions)
            assert made == n, (made, n)
            best_cxx = min(best_cxx, seconds)
        python_s += best_py
        cxx_s += best_cxx
        steps += n
    return {"steps": steps, "cxx_us_per_step": 1e6 * cxx_s / steps, "python_us_per_step": 1e6 * python_s / steps,
            "overhead": python_s / cxx_s - 1.0}


def vector_throughput(bank, n_envs, steps, repeats, env_options):
    out = {}
    for threads in (1, 2):
        vec = cambench.VectorEnv(n_envs, bank, env=env_options, threads=threads)
        best = float("inf")
        for _ in range(repeats):
            vec.reset(seed=11)
            actions = np.zeros(n_envs, dtype=np.int64)
            start = time.perf_counter()
            for _ in range(steps):
                vec.step(actions)
            best = min(best, time.perf_counter() - start)
        out[threads] = n_envs * steps / best
    return {"envs": n_envs, "steps": steps, "steps_per_s_1_thread": out[1], "steps_per_s_2_threads": out[2],
            "speedup_2_vs_1": out[2] / out[1]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="small sizes (a smoke run)")
    parser.add_argument("--env", action="append", default=[], metavar="KEY=VALUE",
                        help="an environment option (repeatable), e.g. features=fast")
    args = parser.parse_args()
    env_options = dict(item.split("=", 1) for item in args.env)
    bank = cambench.generate(8, 1, randomised=1)
    report = {
        "context": {"machine": platform.machine(), "cpus": os.cpu_count(), "python": platform.python_version(),
                    "numpy": np.__version__, "cambench": cambench.build_info()},
        "preset": "paper",
        "env": env_options,
        "step_overhead": step_overhead(bank, 2 if args.quick else 5, 1 if args.quick else 4, env_options),
        "vector_env": vector_throughput(bank, 8, 20 if args.quick else 300, 1 if args.quick else 3, env_options),
    }
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
