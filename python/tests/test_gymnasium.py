"""What Gymnasium's and Stable-Baselines3's users rely on: spaces that hold exactly what step() takes
and returns, info whose shapes do not change between scenarios, and environments that pickle. The
checks with gymnasium itself run when it can be imported and are skipped otherwise."""

import copy
import pickle
import unittest
import warnings

import numpy as np

import cambench

try:
    import gymnasium
    from gymnasium.utils.env_checker import check_env
except ImportError:  # pragma: no cover - depends on the machine
    gymnasium = None


_BANK = None


def shared_bank():
    """One randomised bank for every test here (one to five debris), made once: generating is the slow
    part under the sanitizers."""
    global _BANK
    if _BANK is None:
        _BANK = cambench.generate(6, 5, randomised=1)
    return _BANK


def episode(env, seed, steps=None):
    """Observations and infos of one episode with the action space's own samples."""
    env.action_space.seed(seed)
    obs, info = env.reset(seed=seed)
    seen = [(obs, info)]
    terminated = False
    while not terminated and (steps is None or len(seen) <= steps):
        obs, _, terminated, _, info = env.step(env.action_space.sample())
        seen.append((obs, info))
    return seen


class SpacesTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.bank = shared_bank()

    def test_every_observation_lies_in_the_space(self):
        # Episodes of up to 25 steps (the observation after the last step included when they end):
        # both presets, both feature sets, both action modes and both dtypes.
        configs = [(preset, obs_set, actions, dtype) for preset in ("paper", "space-navigator")
                   for obs_set in ("relative", "raw")
                   for actions, dtype in (("discrete", np.float64), ("continuous", np.float32))]
        configs += [("paper", "relative", "discrete", np.float32), ("paper", "relative", "continuous", np.float64)]
        for preset, obs_set, actions, dtype in configs:
            env = cambench.CamEnv(self.bank, preset=preset, env={"obs": obs_set}, actions=actions, dtype=dtype)
            self.assertEqual(env.observation_space.dtype, dtype)
            self.assertTrue(np.all(np.isfinite(env.observation_space.low)))
            self.assertTrue(np.all(np.isfinite(env.observation_space.high)))
            for k, (obs, _) in enumerate(episode(env, seed=len(preset) + len(actions), steps=25)):
                self.assertEqual(obs.dtype, dtype)
                self.assertTrue(env.observation_space.contains(obs),
                                f"{preset} {obs_set} {actions} {dtype.__name__} step {k}: "
                                f"{obs[(obs < env.observation_space.low) | (obs > env.observation_space.high)]}")

    def test_the_vector_env_has_the_same_spaces(self):
        vec = cambench.VectorEnv(3, self.bank, actions="continuous", dtype=np.float32)
        env = cambench.CamEnv(self.bank, actions="continuous", dtype=np.float32)
        np.testing.assert_array_equal(vec.single_observation_space.low, env.observation_space.low)
        np.testing.assert_array_equal(vec.single_observation_space.high, env.observation_space.high)
        self.assertEqual(vec.observation_space.shape, (3,) + env.observation_space.shape)
        self.assertEqual(vec.action_space.shape, (3, 4))
        obs, _ = vec.reset(seed=1)
        vec.action_space.seed(2)
        for _ in range(5):
            self.assertTrue(vec.observation_space.contains(obs))
            obs, _, _, _, _ = vec.step(vec.action_space.sample())

    def test_the_info_keeps_its_shapes(self):
        # Scenarios with one to five debris: the per-slot arrays stay as long as the features' slots.
        bank = shared_bank()
        counts = {len(s.objects) - 1 for s in bank}
        self.assertGreater(len(counts), 1, "the bank should mix debris counts")
        env = cambench.CamEnv(bank)
        slots = int(env.options["feature_slots"])
        shapes = None
        for index in range(len(bank)):
            _, info = env.reset(options={"scenario": index, "noise_seed": 1})
            here = {k: np.shape(v) for k, v in info.items()}
            shapes = shapes or here
            self.assertEqual(here, shapes, bank[index].id)
            self.assertEqual(info["predicted_pc"].shape, (slots,))
            self.assertEqual(info["predicted_debris"].shape, (slots,))
            # The slots hold the most dangerous encounters first; an empty one is (0, -1).
            predictions = env.observation().predictions
            found = sorted((c.pc for c in predictions if c.found), reverse=True)[:slots]
            np.testing.assert_array_equal(info["predicted_pc"][: len(found)], found)
            self.assertTrue(np.all(info["predicted_debris"][len(found):] == -1))
            self.assertEqual(info["predicted_pc_max"], max(found, default=0.0))


class RenderTest(unittest.TestCase):
    def test_ansi_is_a_line_per_step(self):
        env = cambench.CamEnv(shared_bank(), render_mode="ansi")
        self.assertIn("ansi", env.metadata["render_modes"])
        with self.assertRaisesRegex(ValueError, "before reset"):
            env.render()
        env.reset(seed=0)
        self.assertRegex(env.render(), r"decision 0 .*pc_max")
        terminated = False
        while not terminated:
            _, reward, terminated, _, _ = env.step(3)  # coast 0.1 day
            line = env.render()
            self.assertTrue(line.endswith("\n") and line.count("\n") == 1)
            self.assertIn(f"reward {reward:.6g}", line)
        self.assertIn("end: return", line)
        self.assertIsNone(cambench.CamEnv(shared_bank()).render())
        with self.assertRaisesRegex(ValueError, "render_mode"):
            cambench.CamEnv(shared_bank(), render_mode="human")


class PickleTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.bank = shared_bank()

    def test_a_bank_and_a_scenario_pickle_by_their_text(self):
        copy_ = pickle.loads(pickle.dumps(self.bank))
        self.assertEqual(copy_.text(), self.bank.text())
        self.assertEqual(copy_.name, self.bank.name)
        scenario = pickle.loads(pickle.dumps(self.bank[1]))
        self.assertEqual(scenario.to_json(), self.bank[1].to_json())
        self.assertEqual(copy.deepcopy(self.bank).ids, self.bank.ids)

    def test_an_environment_pickles_at_the_start_of_its_episode(self):
        env = cambench.CamEnv(self.bank, preset="space-navigator", env={"burn_cost": 0.25}, actions="continuous",
                              dtype=np.float32, max_dv_mps=0.3)
        fresh = pickle.loads(pickle.dumps(env))  # not yet reset: so is the copy
        with self.assertRaisesRegex(ValueError, "before reset"):
            fresh.step(np.zeros(4))
        first, _ = env.reset(seed=4)
        env.step(np.array([0.5, 0.0, 0.0, -1.0]))
        for twin in (pickle.loads(pickle.dumps(env)), copy.deepcopy(env)):
            self.assertEqual(twin.options, env.options)
            self.assertEqual(twin.observation_space, env.observation_space)
            self.assertEqual(twin.action_space, env.action_space)
            self.assertEqual(twin.scenario.id, env.scenario.id)
            np.testing.assert_array_equal(twin.observation().features.astype(np.float32), first)
            # The same generator state: the next episodes drawn are the same.
            a, _ = twin.reset()
            b, _ = copy.deepcopy(env).reset()
            np.testing.assert_array_equal(a, b)


class VectorEnvTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.bank = shared_bank()

    def test_seeds_options_and_attributes(self):
        vec = cambench.VectorEnv(3, self.bank)
        a, _ = vec.reset(seed=9)
        b, _ = vec.reset(seed=[9, 9, 9])
        np.testing.assert_array_equal(a, b)
        c, _ = vec.reset(seed=[9, 10, 9])
        np.testing.assert_array_equal(c[[0, 2]], a[[0, 2]])
        with self.assertRaises(ValueError):
            vec.reset(seed=[1, 2])
        obs, info = vec.reset(seed=1, options={"scenario": [0, self.bank.ids[2], 3], "noise_seed": 5})
        self.assertEqual(list(info["scenario_index"]), [0, 2, 3])
        self.assertEqual(vec.get_attr("scenario_index"), (0, 2, 3))
        self.assertEqual([s.id for s in vec.get_attr("scenario")], [self.bank.ids[k] for k in (0, 2, 3)])
        env = cambench.CamEnv(self.bank)
        first, _ = env.reset(options={"scenario": 2, "noise_seed": 5})
        np.testing.assert_array_equal(obs[1], first)
        self.assertEqual(vec.get_attr("preset"), ("paper",) * 3)
        observations = vec.call("observation")
        np.testing.assert_array_equal(observations[1].features, first)
        with self.assertRaises(AttributeError):
            vec.get_attr("nonsense")
        with self.assertRaises(AttributeError):
            vec.set_attr("preset", "space-navigator")
        with self.assertRaises(ValueError):
            vec.reset(options={"scenario": 0})
        with self.assertRaises(IndexError):
            vec.reset(options={"scenario": 9, "noise_seed": 1})
        vec.close()
        self.assertTrue(vec.closed)


@unittest.skipIf(gymnasium is None, "gymnasium is not installed")
class GymnasiumTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.bank = shared_bank()

    def test_check_env_passes_without_warnings(self):
        for preset in ("paper", "space-navigator"):
            for actions in ("discrete", "continuous"):
                with warnings.catch_warnings(record=True) as caught:
                    warnings.simplefilter("always")
                    env = gymnasium.make("cambench/CamEnv-v0", bank=self.bank, preset=preset, actions=actions)
                    self.assertEqual(env.spec.id, "cambench/CamEnv-v0")
                    check_env(env.unwrapped)
                    env.close()
                self.assertEqual([str(w.message) for w in caught], [], f"{preset} {actions}")

    def test_the_vector_env_is_gymnasiums(self):
        vec = cambench.VectorEnv(2, self.bank, actions="continuous", threads=2)
        self.assertIsInstance(vec, gymnasium.vector.VectorEnv)
        wrapped = gymnasium.wrappers.vector.RecordEpisodeStatistics(vec)
        wrapped.reset(seed=0)
        ended = False
        for _ in range(300):
            _, _, terminated, _, info = wrapped.step(np.tile([0.0, 0.0, 0.0, 1.0], (2, 1)))  # wait to the end
            if terminated.any():
                ended = True
                self.assertIn("episode", info)
                break
        self.assertTrue(ended)
        wrapped.close()

    def test_gymnasiums_vector_envs_stack_the_infos(self):
        bank = shared_bank()
        factories = [lambda: cambench.CamEnv(bank) for _ in range(3)]
        for vec in (gymnasium.vector.SyncVectorEnv(factories),
                    gymnasium.vector.AsyncVectorEnv(factories, context="spawn")):
            try:
                obs, info = vec.reset(seed=3)
                self.assertEqual(info["predicted_pc"].shape, (3, 3))
                for _ in range(4):
                    obs, _, _, _, info = vec.step(vec.action_space.sample())
                self.assertTrue(vec.observation_space.contains(obs))
            finally:
                vec.close()


if __name__ == "__main__":
    unittest.main()
