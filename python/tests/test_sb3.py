"""Stable-Baselines3 on cambench: its env checker on CamEnv, cambench.sb3.VecEnv's conventions (same-step
reset, terminal_observation, TimeLimit.truncated), the same episodes on any thread count, and PPO and
DQN training on it. Skipped unless stable_baselines3 (and torch) can be imported."""

import unittest
import warnings

import numpy as np

import cambench
from support import short_bank

try:
    import stable_baselines3
    from stable_baselines3.common.env_checker import check_env
    from stable_baselines3.common.vec_env import SubprocVecEnv, VecMonitor

    import cambench.sb3
except ImportError:  # pragma: no cover - depends on the machine
    stable_baselines3 = None


@unittest.skipIf(stable_baselines3 is None, "stable_baselines3 is not installed")
class Sb3Test(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.bank = short_bank(4, seed=21)

    def test_check_env_passes_without_warnings(self):
        for preset in ("paper", "space-navigator"):
            for actions in ("discrete", "continuous"):
                with warnings.catch_warnings(record=True) as caught:
                    warnings.simplefilter("always")
                    check_env(cambench.CamEnv(self.bank, preset=preset, actions=actions))
                self.assertEqual([str(w.message) for w in caught], [], f"{preset} {actions}")

    def test_an_ended_episode_resets_within_the_step(self):
        vec = cambench.sb3.VecEnv(2, self.bank, actions="continuous", threads=2)
        vec.set_options([{"scenario": 1, "noise_seed": 3}, {"scenario": 2, "noise_seed": 4}])
        obs = vec.reset()
        lone = cambench.CamEnv(self.bank, actions="continuous")
        first, _ = lone.reset(options={"scenario": 1, "noise_seed": 3})
        np.testing.assert_array_equal(obs[0], first)
        rng = np.random.default_rng(5)
        for _ in range(400):
            action = rng.uniform(-1, 1, (2, 4)).astype(np.float32)
            action[:, 3] = np.minimum(action[:, 3], 0.5)
            obs, rewards, dones, infos = vec.step(action)
            expected, reward, terminated, truncated, _ = lone.step(action[0])
            self.assertAlmostEqual(rewards[0], reward, places=4)  # SB3's rewards are float32
            self.assertEqual(dones[0], terminated or truncated)
            self.assertFalse(infos[0]["TimeLimit.truncated"])
            if dones[0]:
                np.testing.assert_array_equal(infos[0]["terminal_observation"], expected)
                self.assertIn("outcome", infos[0])
                self.assertEqual(vec.env_method("observation", indices=[0])[0].decision, 0)  # already the next
                break
            np.testing.assert_array_equal(obs[0], expected)
        else:
            self.fail("the episode did not end in 400 steps")

    def test_the_same_episodes_on_any_thread_count(self):
        runs = []
        for threads in (1, 2):
            vec = cambench.sb3.VecEnv(3, self.bank, threads=threads)
            vec.seed(11)
            trace = [vec.reset()]
            rng = np.random.default_rng(2)
            for _ in range(60):
                obs, rewards, dones, _ = vec.step(rng.integers(0, 625, 3))
                trace += [obs, rewards, dones]
            runs.append(trace)
        for a, b in zip(*runs):
            np.testing.assert_array_equal(a, b)

    def test_ppo_and_dqn_train_on_it(self):
        from stable_baselines3 import DQN, PPO

        continuous = VecMonitor(cambench.sb3.VecEnv(4, self.bank, actions="continuous", threads=2))
        PPO("MlpPolicy", continuous, n_steps=32, batch_size=64, n_epochs=1, seed=0, device="cpu").learn(256)
        discrete = VecMonitor(cambench.sb3.VecEnv(2, self.bank, threads=2))
        DQN("MlpPolicy", discrete, learning_starts=32, buffer_size=1000, seed=0, device="cpu").learn(128)

    def test_subproc_vec_env_of_camenvs_holding_a_bank(self):
        bank = self.bank
        vec = SubprocVecEnv([lambda: cambench.CamEnv(bank) for _ in range(2)], start_method="forkserver")
        try:
            vec.reset()
            for _ in range(3):
                vec.step(np.array([0, 0]))
        finally:
            vec.close()


if __name__ == "__main__":
    unittest.main()
