"""CamEnv: Gymnasium's API on the C++ environment, the benchmark's noise, what ends an episode."""

import math
import os
import types
import unittest

import numpy as np

import cambench
from support import cli, folder, rows, short_bank


def play(env, actions, **reset):
    obs, info = env.reset(**reset)
    trace = [(obs, info)]
    total = 0.0
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a(obs) if callable(a) else a)
        trace.append((obs, reward, terminated, truncated, info))
        total += reward
        if terminated:
            return trace, total
    while True:
        obs, reward, terminated, truncated, info = env.step(0)
        trace.append((obs, reward, terminated, truncated, info))
        total += reward
        if terminated:
            return trace, total


class CamEnvTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.bank = short_bank(4, seed=3)

    def test_spaces_and_first_observation(self):
        env = cambench.CamEnv(self.bank)
        self.assertEqual(env.action_space.n, 625)
        self.assertEqual(env.observation_space.shape, (43,))
        self.assertEqual(env.observation_space.dtype, np.float64)
        obs, info = env.reset(seed=1)
        self.assertEqual(obs.shape, (43,))
        self.assertEqual(obs.dtype, np.float64)
        self.assertTrue(env.observation_space.contains(obs))
        self.assertTrue(env.action_space.contains(env.action_space.sample()))
        self.assertFalse(env.action_space.contains(625))
        for key in ("time_s", "step_s", "burned", "fuel_left_mps", "predicted_pc", "predicted_pc_max"):
            self.assertIn(key, info)
        self.assertNotIn("outcome", info)
        self.assertEqual(info["fuel_left_mps"], 10.0)
        full = env.observation()
        self.assertEqual(full.protected_state.shape, (6,))
        self.assertEqual(full.debris_states.shape, (full.n_debris, 6))
        self.assertEqual(full.debris_covariances.shape, (full.n_debris, 6, 6))
        self.assertEqual(len(full.predictions), full.n_debris)
        np.testing.assert_array_equal(full.features, obs)

    def test_seeding_as_gymnasium_defines_it(self):
        env = cambench.CamEnv(self.bank)
        a = play(env, [], seed=42)[1]
        b = play(env, [], seed=42)[1]
        self.assertEqual(a, b)
        # np_random continues without a seed; the same seed starts it again
        env.reset(seed=5)
        draws = [env.reset()[1]["scenario_id"] for _ in range(6)]
        env.reset(seed=5)
        self.assertEqual(draws, [env.reset()[1]["scenario_id"] for _ in range(6)])
        self.assertEqual(env.np_random_seed, 5)
        with self.assertRaises(ValueError):
            env.reset(seed=-1)

    def test_an_episode_ends_terminated_with_its_outcome(self):
        env = cambench.CamEnv(self.bank)
        trace, total = play(env, [300, 0, 0], options={"scenario": 1, "noise_seed": 3})
        *middle, last = trace[1:]
        self.assertTrue(all(not t[2] and not t[3] for t in middle))
        obs, reward, terminated, truncated, info = last
        self.assertTrue(terminated)
        self.assertFalse(truncated)
        outcome = info["outcome"]
        self.assertTrue(trace[1][4]["burned"])
        self.assertAlmostEqual(outcome["dv_mps"], 0.05 * math.sqrt(2), places=12)
        self.assertEqual(outcome["n_burns"], 1)
        self.assertEqual(outcome["n_decisions"], len(trace) - 1)
        # the step rewards sum to the episode's return (the shaping is exact up to rounding)
        self.assertAlmostEqual(total, outcome["return"], delta=1e-9 * max(1.0, abs(total)))
        self.assertEqual(env.scenario.id, self.bank[1].id)
        with self.assertRaisesRegex(ValueError, "after the episode ended"):
            env.step(0)

    def test_benchmark_seed_gives_the_benchmarks_episode(self):
        """reset(options={"benchmark_seed": s}) shows the noise `cambench run --seeds s` shows: noop's
        return is the one in episodes.csv, to the digit."""
        d = folder()
        path = os.path.join(d, "bank.jsonl")
        self.bank.save(path)
        out = os.path.join(d, "run")
        cli("run", "--bank", path, "--policy", "threshold(pc=1e-6)", "--seeds", "2:3", "--no-timings", "--quiet",
            "--out", out)
        table = rows(os.path.join(out, "episodes.csv"))
        header = table[0]
        env = cambench.CamEnv(self.bank, actions="continuous")
        threshold = cambench.policies.Threshold(pc=1e-6)
        for row in table[1:]:
            record = dict(zip(header, row))
            env.reset(options={"scenario": record["scenario_id"], "benchmark_seed": int(record["seed"])})
            threshold.reset(types.SimpleNamespace(dv_frame="rtn"))
            while True:
                _, _, terminated, _, info = env.step_native(threshold.act(env.observation()))
                if terminated:
                    break
            self.assertEqual(repr(info["outcome"]["return"]), repr(float(record["return"])), record)
            self.assertEqual(info["outcome"]["n_burns"], int(record["n_burns"]))

    def test_continuous_actions(self):
        env = cambench.CamEnv(self.bank, actions="continuous", env={"noise": False}, max_dv_mps=0.5)
        self.assertEqual(env.action_space.shape, (4,))
        self.assertEqual(env.action_space.dtype, np.float32)
        self.assertTrue(np.all(env.action_space.low == -1) and np.all(env.action_space.high == 1))
        self.assertEqual(env.options["noise"], "off")
        env.reset(seed=0)
        # a[3] = -1: one base step; the burn is a[0:3] * max_dv_mps.
        _, _, terminated, _, info = env.step(np.array([0.0, 0.04, 0.0, -1.0], np.float32))
        self.assertFalse(terminated)
        self.assertAlmostEqual(info["step_s"], float(env.options["base_step_s"]), places=6)
        self.assertTrue(info["burned"])
        # a[3] = +1: the bank's longest window, so the episode ends.
        _, _, terminated, _, info = env.step(np.array([0.0, 0.0, 0.0, 1.0]))
        self.assertTrue(terminated)
        self.assertAlmostEqual(info["outcome"]["dv_mps"], 0.02, places=6)
        # Every action of the box is a step the environment takes.
        env.action_space.seed(3)
        for _ in range(3):
            env.reset(seed=1)
            terminated = False
            while not terminated:
                _, _, terminated, _, _ = env.step(env.action_space.sample())

    def test_environment_options_as_the_command_line_takes_them(self):
        env = cambench.CamEnv(self.bank, preset="space-navigator", env={"base_step_s": 120, "burn_cost": 0.5})
        self.assertEqual(env.options["base_step_s"], "120")
        self.assertEqual(env.options["burn_cost"], "0.5")
        self.assertEqual(dict(cambench.environment_options("paper", {"burn_cost": 0.5}))["burn_cost"], "0.5")
        self.assertIn("max_decisions", cambench.environment_keys())


if __name__ == "__main__":
    unittest.main()
