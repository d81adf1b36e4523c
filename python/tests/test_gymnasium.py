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


def disk_probability(plane, nodes=96):
    """The Gaussian mass of the combined hard-body disk at the origin, for a debris at the plane's
    (x, y) with its covariance: Gauss-Legendre in the radius, the trapezoid rule (exact for a periodic
    integrand to high order) in the angle. Written here, apart from cambench's Pc code."""
    c = np.array([[plane["cov_xx_m2"], plane["cov_xy_m2"]], [plane["cov_xy_m2"], plane["cov_yy_m2"]]])
    inverse = np.linalg.inv(c)
    r_nodes, r_weights = np.polynomial.legendre.leggauss(nodes)
    r = 0.5 * plane["hbr_m"] * (r_nodes + 1.0)
    theta = np.linspace(0.0, 2.0 * np.pi, 4 * nodes, endpoint=False)
    px = r[:, None] * np.cos(theta)[None, :] - plane["x_m"]
    py = r[:, None] * np.sin(theta)[None, :] - plane["y_m"]
    quadratic = inverse[0, 0] * px * px + 2 * inverse[0, 1] * px * py + inverse[1, 1] * py * py
    density = np.exp(-0.5 * quadratic) / (2 * np.pi * np.sqrt(np.linalg.det(c)))
    inner = (density * r[:, None]).sum(axis=1) * (2.0 * np.pi / theta.size)
    return float(0.5 * plane["hbr_m"] * (r_weights * inner).sum())


class RgbArrayTest(unittest.TestCase):
    def test_the_plane_is_the_one_the_pc_was_computed_in(self):
        env = cambench.CamEnv(shared_bank(), render_mode="rgb_array")
        checked = 0
        for seed in range(6):
            env.reset(seed=seed, options={"scenario": seed})
            for c in env.observation().predictions:
                if not c.found:
                    self.assertIsNone(c.encounter_plane)
                    continue
                plane = c.encounter_plane
                self.assertAlmostEqual(plane["y_m"], 0.0, delta=1e-9 * max(c.miss_m, 1.0))  # x along the miss
                self.assertAlmostEqual(plane["x_m"], c.miss_m, delta=1e-6 * max(c.miss_m, 1.0))
                self.assertEqual(plane["hbr_m"], c.hbr_m)
                if c.pc > 1e-6:
                    self.assertAlmostEqual(disk_probability(plane) / c.pc, 1.0, delta=1e-6)
                    checked += 1
        self.assertGreater(checked, 0, "no encounter with a Pc above 1e-6 in the bank")

    def test_the_picture_shows_the_most_dangerous_encounter(self):
        env = cambench.CamEnv(shared_bank(), render_mode="rgb_array")
        self.assertIn("rgb_array", env.metadata["render_modes"])
        with self.assertRaisesRegex(ValueError, "before reset"):
            env.render()
        for seed in range(6):
            _, info = env.reset(seed=seed, options={"scenario": seed})
            image = env.render()
            self.assertEqual((image.shape, image.dtype), ((400, 400, 3), np.uint8))
            found = [c for c in env.observation().predictions if c.found]
            if not found:
                continue
            worst = max(found, key=lambda c: (c.pc, -c.miss_m))  # the nearest of equal Pc
            self.assertEqual(worst.pc, info["predicted_pc_max"])
            expected = cambench.render.encounter_plane_image(worst.encounter_plane, worst.pc)
            np.testing.assert_array_equal(image, expected)

    def test_where_things_are_drawn(self):
        plane = {"x_m": 100.0, "y_m": 60.0, "cov_xx_m2": 40.0**2, "cov_xy_m2": 0.0, "cov_yy_m2": 20.0**2,
                 "hbr_m": 20.0}
        image = cambench.render.encounter_plane_image(plane, 1e-5, size=400)
        span = 1.15 * max(100 + 3.2 * 40, 60 + 3.2 * 20, 1.5 * 20)
        pixel = 2 * span / 400

        def at(x_m, y_m):
            return tuple(int(v) for v in image[int((span - y_m) / pixel), int((x_m + span) / pixel)])

        def ring(colour):  # red, paler than the dot
            return colour[0] > colour[1] + 100 and colour[0] > colour[2] + 100 and colour[1] > 39

        white, body, red = (255, 255, 255), (60, 60, 60), (214, 39, 40)
        self.assertEqual(at(5.0, 5.0), body)       # inside the hard-body disk
        self.assertEqual(at(30.0, 5.0), white)     # outside it
        self.assertEqual(at(100.0, 60.0), red)     # where the debris passes
        self.assertTrue(ring(at(140.0, 60.0)))     # its 1-sigma ring along x
        self.assertTrue(ring(at(100.0, 80.0)))     # ... along y
        self.assertTrue(ring(at(180.0, 60.0)))     # 2 sigma
        self.assertTrue(ring(at(220.0, 60.0)))     # 3 sigma
        self.assertEqual(at(160.0, 60.0), white)   # between the rings
        self.assertEqual(at(100.0, 90.0), white)
        self.assertLess(at(140.0, 60.0)[1], at(220.0, 60.0)[1])  # the rings fade outwards
        self.assertEqual(at(-100.0, 0.0)[0], 210)  # the axes
        # The Pc bar: 1e-5 is half of the ten decades from 1e-10 to 1.
        self.assertEqual(int((image[2] == np.array(red, dtype=np.uint8)).all(axis=1).sum()), 200)
        nothing = cambench.render.encounter_plane_image(None, 0.0)
        self.assertFalse((nothing[:6] == np.array(red, dtype=np.uint8)).all(axis=-1).any())

    def test_degenerate_covariances_still_draw(self):
        for cov in ((0.0, 0.0, 0.0), (1e6, 0.0, 0.0), (1.0, 1.0, 1.0), (float("nan"), 0.0, 1.0)):
            plane = {"x_m": 50.0, "y_m": 0.0, "cov_xx_m2": cov[0], "cov_xy_m2": cov[1], "cov_yy_m2": cov[2],
                     "hbr_m": 10.0}
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                image = cambench.render.encounter_plane_image(plane, 1e-3)
            self.assertEqual(image.shape, (400, 400, 3))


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

    def test_check_env_renders_without_warnings(self):
        for mode in ("ansi", "rgb_array"):
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                env = gymnasium.make("cambench/CamEnv-v0", bank=self.bank, render_mode=mode)
                self.assertEqual(env.render_mode, mode)
                check_env(env.unwrapped)  # renders after a reset and a step
                env.close()
            self.assertEqual([str(w.message) for w in caught], [], mode)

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
