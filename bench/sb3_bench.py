#!/usr/bin/env python3
"""Stable-Baselines3 PPO's environment steps per second on cambench: cambench.sb3.VecEnv(n) on 1 and 2
C++ threads against SB3's own DummyVecEnv and SubprocVecEnv of n CamEnvs, in one process, one after
the other, each the best of `--repeats` trainings. Needs stable_baselines3 and torch importable.

PyTorch runs on --torch-threads threads (default 1, as docs/python.md advises for policies beside
the environment's threads; on the 2-core VM 2 torch threads changed no rate beyond the runs' spread).

Usage: sb3_bench.py [--envs 8] [--steps 2048] [--repeats 2] [--torch-threads 1] [--env KEY=VALUE ...]
"""

import argparse
import json
import time

import cambench
import cambench.sb3
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv


def steps_per_second(make, steps, repeats):
    best = 0.0
    for _ in range(repeats):
        vec = make()
        try:
            model = PPO("MlpPolicy", vec, n_steps=max(16, steps // (4 * vec.num_envs)), batch_size=64, n_epochs=1,
                        seed=0, device="cpu")
            start = time.perf_counter()
            model.learn(steps)
            best = max(best, model.num_timesteps / (time.perf_counter() - start))
        finally:
            vec.close()
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--envs", type=int, default=8)
    parser.add_argument("--steps", type=int, default=2048)
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--torch-threads", type=int, default=1)
    parser.add_argument("--env", action="append", default=[], metavar="KEY=VALUE")
    args = parser.parse_args()
    torch.set_num_threads(args.torch_threads)
    env = dict(kv.split("=", 1) for kv in args.env)
    bank = cambench.generate(50, seed=1, randomised=1, threads=2)
    n = args.envs
    candidates = {
        "cambench.sb3.VecEnv, 1 thread": lambda: cambench.sb3.VecEnv(n, bank, env=env, threads=1),
        "cambench.sb3.VecEnv, 2 threads": lambda: cambench.sb3.VecEnv(n, bank, env=env, threads=2),
        "DummyVecEnv": lambda: DummyVecEnv([lambda: cambench.CamEnv(bank, env=env) for _ in range(n)]),
        "SubprocVecEnv (forkserver)": lambda: SubprocVecEnv([lambda: cambench.CamEnv(bank, env=env)
                                                             for _ in range(n)], start_method="forkserver"),
    }
    result = {"envs": n, "steps": args.steps, "torch_threads": args.torch_threads, "env": env,
              "steps_per_s": {name: steps_per_second(make, args.steps, args.repeats) for name, make in candidates.items()}}
    rates = result["steps_per_s"]
    result["threads_2_vs_1"] = rates["cambench.sb3.VecEnv, 2 threads"] / rates["cambench.sb3.VecEnv, 1 thread"]
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
