#!/usr/bin/env python3
"""The DRQN learning step in PyTorch against cambench's, measured in one run on one core.

The same step as BM_DrqnTrainStep/64/32/0: batch 64 x unroll 32 (+1 bootstrap step), 43 inputs,
hidden 128, 625 actions; target network forward without gradient, Huber loss on the taken actions'
Q, backpropagation, gradient-norm clipping, Adam, soft target update. torch uses one thread.
Runs cambench's benchmark binary before and after torch and reports the median ratio.
Skips (exit 77) without python3-torch.

usage: drqn_torch_bench.py CAMBENCH_MICRO_BENCH [--repetitions N]
"""
import argparse
import json
import statistics
import subprocess
import sys
import time

try:
    import torch
except ImportError:
    print("python3-torch is not installed: skipped")
    sys.exit(77)

INPUTS, HIDDEN, ACTIONS, BATCH, UNROLL = 43, 128, 625, 64, 32


class Network(torch.nn.Module):
    def __init__(self):
        super().__init__()
        self.lstm = torch.nn.LSTM(INPUTS, HIDDEN)
        self.head = torch.nn.Linear(HIDDEN, ACTIONS)

    def forward(self, x):
        out, _ = self.lstm(x)
        return self.head(out)


def torch_step_seconds(repetitions):
    torch.set_num_threads(1)
    torch.manual_seed(0)
    online, target = Network(), Network()
    optimizer = torch.optim.Adam(online.parameters(), lr=1e-4)
    x = torch.randn(UNROLL + 1, BATCH, INPUTS)
    actions = torch.randint(0, ACTIONS, (UNROLL, BATCH, 1))
    rewards = torch.randn(UNROLL, BATCH)
    not_done = torch.ones(UNROLL, BATCH)
    not_done[-1] = 0.0

    def step():
        q = online(x)[:UNROLL].gather(2, actions).squeeze(2)
        with torch.no_grad():
            y = rewards + 0.99 * not_done * target(x)[1:].max(dim=2).values
        loss = torch.nn.functional.huber_loss(q, y)
        optimizer.zero_grad()
        loss.backward()
        torch.nn.utils.clip_grad_norm_(online.parameters(), 10.0)
        optimizer.step()
        with torch.no_grad():
            for p, t in zip(online.parameters(), target.parameters()):
                t.mul_(0.9).add_(p, alpha=0.1)

    for _ in range(3):
        step()
    times = []
    for _ in range(repetitions):
        start = time.perf_counter()
        for _ in range(5):
            step()
        times.append((time.perf_counter() - start) / 5)
    return statistics.median(times)


def cambench_step_seconds(binary):
    out = subprocess.run([binary, "--benchmark_filter=BM_DrqnTrainStep/64/32/0$",
                          "--benchmark_repetitions=5", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    unit = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0}
    return statistics.median(b["real_time"] * unit[b["time_unit"]] for b in runs)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("micro_bench")
    parser.add_argument("--repetitions", type=int, default=7)
    args = parser.parse_args()
    ours_before = cambench_step_seconds(args.micro_bench)
    theirs = torch_step_seconds(args.repetitions)
    ours_after = cambench_step_seconds(args.micro_bench)
    ours = statistics.median([ours_before, ours_after])
    print(f"torch {torch.__version__} (1 thread): {theirs * 1e3:.1f} ms per learning step")
    print(f"cambench: {ours_before * 1e3:.1f} ms before, {ours_after * 1e3:.1f} ms after")
    print(f"ratio torch / cambench: {theirs / ours:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
