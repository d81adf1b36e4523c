#!/usr/bin/env python3
"""A small PyTorch DQN trained on cambench's CamEnv: the paper's 625-action grid, the design §9
features, experience replay and a target network. A sketch to start from, not the paper's DRQN
(`cambench train` is that).

    PYTHONPATH=build/release/python /usr/bin/python3 python/examples/dqn_train.py --episodes 5 --out dqn.pt

The TD target bootstraps with (1 - terminated): CamEnv's episodes end (terminated) at the window's
end, where the return is complete; it never truncates (docs/python.md).
"""

import argparse
import collections
import random

import numpy as np
import torch
from torch import nn

import cambench


def q_network(features, actions=625, hidden=64):
    return nn.Sequential(nn.Linear(features, hidden), nn.ReLU(), nn.Linear(hidden, hidden), nn.ReLU(),
                         nn.Linear(hidden, actions))


def train(env, episodes, seed, gamma=0.99, batch=64, lr=1e-3, sync_every=200, eps_start=1.0, eps_end=0.05):
    torch.manual_seed(seed)
    rng = random.Random(seed)
    net = q_network(env.observation_space.shape[0])
    target = q_network(env.observation_space.shape[0])
    target.load_state_dict(net.state_dict())
    optimiser = torch.optim.Adam(net.parameters(), lr=lr)
    replay = collections.deque(maxlen=20000)
    steps, returns = 0, []
    for episode in range(episodes):
        obs, _ = env.reset(seed=seed + episode)
        eps = eps_start + (eps_end - eps_start) * episode / max(1, episodes - 1)
        total, terminated = 0.0, False
        while not terminated:
            if rng.random() < eps:
                # explore mostly by coasting: a random burn every step would empty the tank
                action = rng.randrange(625) if rng.random() < 0.05 else 0
            else:
                with torch.no_grad():
                    action = int(net(torch.as_tensor(obs, dtype=torch.float32)).argmax())
            next_obs, reward, terminated, truncated, info = env.step(action)
            replay.append((obs, action, reward, next_obs, float(terminated)))
            obs, total, steps = next_obs, total + reward, steps + 1
            if len(replay) >= batch:
                o, a, r, o2, done = map(np.array, zip(*rng.sample(replay, batch)))
                o, o2 = torch.as_tensor(o, dtype=torch.float32), torch.as_tensor(o2, dtype=torch.float32)
                q = net(o).gather(1, torch.as_tensor(a).long().unsqueeze(1)).squeeze(1)
                with torch.no_grad():
                    y = torch.as_tensor(r, dtype=torch.float32) + gamma * (1 - torch.as_tensor(done, dtype=torch.float32)) * target(o2).max(1).values
                loss = nn.functional.smooth_l1_loss(q, y)
                optimiser.zero_grad()
                loss.backward()
                optimiser.step()
            if steps % sync_every == 0:
                target.load_state_dict(net.state_dict())
        returns.append(total)
        print(f"episode {episode}: return {total:.4f}, dv {info['outcome']['dv_mps']:.3f} m/s, "
              f"Pc {info['outcome']['pc_total']:.3g}, {info['outcome']['n_decisions']} decisions", flush=True)
    return net, returns


def main():
    parser = argparse.ArgumentParser(description="Train a small DQN on CamEnv")
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--scenarios", type=int, default=20, help="training bank size (generated, randomised)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default="dqn.pt", help="where the trained Q-network's weights go")
    args = parser.parse_args()
    torch.set_num_threads(1)
    bank = cambench.generate(args.scenarios, 11, randomised=1)
    env = cambench.CamEnv(bank)
    net, returns = train(env, args.episodes, args.seed)
    torch.save({"features": env.observation_space.shape[0], "state_dict": net.state_dict()}, args.out)
    print(f"trained {args.episodes} episode(s); mean return {np.mean(returns):.4f}; weights in {args.out}")


if __name__ == "__main__":
    main()
