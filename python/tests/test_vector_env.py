"""VectorEnv: batched arrays, the same numbers on any thread count, Gymnasium's next-step autoreset."""

import unittest

import numpy as np

import cambench
from support import short_bank


def rollout(vec, steps, seed):
    rng = np.random.default_rng(seed)
    obs, info = vec.reset(seed=seed)
    out = [obs]
    for _ in range(steps):
        actions = np.where(rng.random(vec.num_envs) < 0.1, rng.integers(0, 625, vec.num_envs), 0)
        out.extend(vec.step(actions)[:3])
    return out


class VectorEnvTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.bank = short_bank(5, seed=4, randomised=0, window_days=0.05)

    def test_shapes(self):
        vec = cambench.VectorEnv(3, self.bank)
        obs, info = vec.reset(seed=0)
        self.assertEqual(obs.shape, (3, 43))
        self.assertEqual(vec.action_space.shape, (3,))
        self.assertEqual(vec.single_action_space.n, 625)
        obs, rewards, terminated, truncated, info = vec.step(np.zeros(3, dtype=np.int64))
        self.assertEqual(rewards.shape, (3,))
        self.assertEqual(terminated.dtype, np.bool_)
        self.assertFalse(truncated.any())
        self.assertEqual(info["fuel_left_mps"].shape, (3,))

    def test_the_same_arrays_on_one_and_two_threads(self):
        one = rollout(cambench.VectorEnv(4, self.bank, threads=1), 120, seed=8)
        two = rollout(cambench.VectorEnv(4, self.bank, threads=2), 120, seed=8)
        self.assertEqual(len(one), len(two))
        for a, b in zip(one, two):
            np.testing.assert_array_equal(a, b)

    def test_next_step_autoreset(self):
        vec = cambench.VectorEnv(2, self.bank)
        vec.reset(seed=1)
        ended_at = None
        for t in range(200):
            obs, rewards, terminated, _, info = vec.step(np.array([0, 0]))
            if ended_at is not None:
                # the step after the end: reset, action ignored, reward 0, a first observation
                self.assertTrue(info["reset"][ended])
                self.assertEqual(rewards[ended], 0.0)
                self.assertFalse(terminated[ended])
                self.assertEqual(info["time_s"][ended], 0.0)
                break
            if terminated.any():
                ended = int(np.flatnonzero(terminated)[0])
                ended_at = t
                self.assertTrue(info["_outcome_return"][ended])
                self.assertLess(info["outcome_return"][ended], 0.0)
                self.assertFalse(info["reset"][ended])
        self.assertIsNotNone(ended_at, "no episode ended in 200 steps")

    def test_continuous_actions(self):
        vec = cambench.VectorEnv(2, self.bank, actions="continuous", threads=2)
        vec.reset(seed=2)
        obs, rewards, terminated, _, info = vec.step(np.array([[0.0, 0.1, 0.0, -1.0], [0.0, 0.0, 0.0, 1.0]]))
        self.assertTrue(info["burned"][0])
        self.assertTrue(terminated[1])


if __name__ == "__main__":
    unittest.main()
