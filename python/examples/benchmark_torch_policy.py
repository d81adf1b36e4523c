#!/usr/bin/env python3
"""Benchmarks a trained PyTorch Q-network (dqn_train.py's) against nlopt and noop with cambench.run:
the same paired scenarios and noise for every policy, then the paired comparison from pairwise.csv.

    PYTHONPATH=build/release/python /usr/bin/python3 python/examples/benchmark_torch_policy.py dqn.pt --out bench-run
"""

import argparse
import csv
import hashlib
import io
import os

import torch

import cambench
from dqn_train import q_network


class TorchQPolicy:
    """Greedy on a Q-network over the design §9 features; the paper's 625-action grid."""

    name = "torch-dqn"
    needs = ("features",)

    def __init__(self, path):
        saved = torch.load(path)
        self.net = q_network(saved["features"])
        self.net.load_state_dict(saved["state_dict"])
        self.net.eval()
        buffer = io.BytesIO()
        torch.save(saved["state_dict"], buffer)
        self.weights = hashlib.sha256(buffer.getvalue()).hexdigest()[:16]

    def describe(self):  # recorded in the run's fingerprint: other weights, another run
        return f"weights sha256 {self.weights}"

    def reset(self, info):
        pass

    def act(self, observation):
        with torch.no_grad():
            return int(self.net(torch.as_tensor(observation.features, dtype=torch.float32)).argmax())


def main():
    parser = argparse.ArgumentParser(description="Benchmark a torch policy against nlopt")
    parser.add_argument("model", help="dqn_train.py's weights")
    parser.add_argument("--scenarios", type=int, default=10, help="held-out bank size (generated, randomised)")
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--out", default="torch-vs-nlopt")
    args = parser.parse_args()
    torch.set_num_threads(1)  # the runner's threads run episodes in parallel; Python runs one call at a time
    bank = cambench.generate(args.scenarios, 13, randomised=1)
    report = cambench.run(bank, ["noop", "nlopt", TorchQPolicy(args.model)], out=args.out,
                          seeds=(0, args.seeds - 1), threads=args.threads)
    print(f"{report['episodes']} episodes ({report['errors']} failed) in {args.out}")
    with open(os.path.join(args.out, "summary.csv"), newline="") as f:
        for row in csv.DictReader(f):
            print(f"{row['policy']:>10}: return mean {float(row['return_mean']):9.4f} "
                  f"[{float(row['return_mean_ci_low']):.4f}, {float(row['return_mean_ci_high']):.4f}], "
                  f"collisions {float(row['collision_rate']):.1%}, dv {float(row['dv_mean_mps']):.3f} m/s")
    with open(os.path.join(args.out, "pairwise.csv"), newline="") as f:
        for row in csv.DictReader(f):
            if (row["policy_a"], row["policy_b"]) == ("torch-dqn", "nlopt"):
                print(f"torch-dqn beats nlopt on a paired episode with probability {float(row['prob_improvement']):.2f} "
                      f"[{float(row['ci_low']):.2f}, {float(row['ci_high']):.2f}] over {row['n_pairs']} pairs")

if __name__ == "__main__":
    main()
