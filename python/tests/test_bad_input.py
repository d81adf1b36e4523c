"""Garbage in, a Python exception out that names what was expected; never a crash."""

import os
import unittest

import numpy as np

import cambench
from support import folder, short_bank


class BadInputTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.bank = short_bank(2, seed=7)

    def test_actions_of_the_wrong_type_or_shape(self):
        env = cambench.CamEnv(self.bank)
        env.reset(seed=0)
        for action, error, words in [
            ("0", TypeError, "expected an int in \\[0, 625\\)"),
            (1.5, TypeError, "expected an int"),
            (None, TypeError, "expected an int"),
            (True, TypeError, "expected an int"),
            ([0, 0, 0, 0], TypeError, "expected an int"),
            (625, ValueError, "outside \\[0, 625\\)"),
            (-1, ValueError, "outside"),
            (2**70, ValueError, "out of range"),
            (np.array(1.5), TypeError, "expected an int"),
            (np.float64(2.0), TypeError, "expected an int"),
            (np.bool_(True), TypeError, "expected an int"),
            (np.array([3.0]), TypeError, "expected an int"),
            (np.array([3, 4]), TypeError, "expected an int"),
        ]:
            with self.assertRaisesRegex(error, words, msg=repr(action)):
                env.step(action)
        env.step(np.int64(3))  # numpy integers are integers
        env.step(np.array(0))
        env.step(np.array([7]))  # a 1-element array, as SB3's DQN gives one
        cont = cambench.CamEnv(self.bank, actions="continuous")
        cont.reset(seed=0)
        for action, error in [(3, TypeError), ([1, 2], ValueError), ([[0, 0, 0, 0]], ValueError),
                              ([0, float("nan"), 0, 0], ValueError), ("abcd", TypeError), ([0, 0, "x", 0], TypeError),
                              (object(), TypeError), ([0, 1.5, 0, 0], ValueError), ([0, 0, 0, -2], ValueError)]:
            with self.assertRaises(error, msg=repr(action)):
                cont.step(action)
        cont.step((0, 0, 0, 0))
        # The raw units stay reachable, and keep their own checks.
        with self.assertRaisesRegex(ValueError, "at least 1 s"):
            cont.step_native([0, 0, 0, 0.5])
        cont.step_native([0, 0, 0, 600.0])

    def test_steps_out_of_order(self):
        env = cambench.CamEnv(self.bank)
        with self.assertRaisesRegex(ValueError, "before reset"):
            env.step(0)
        with self.assertRaisesRegex(ValueError, "before reset"):
            env.observation()
        env.reset(seed=1)
        _, _, terminated, _, _ = env.step(4)  # wait index 4: no further decision
        self.assertTrue(terminated)
        with self.assertRaisesRegex(ValueError, "after the episode ended"):
            env.step(0)
        env.close()
        with self.assertRaisesRegex(ValueError, "closed"):
            env.reset()

    def test_environment_options(self):
        with self.assertRaisesRegex(ValueError, "unknown.*valid") as e:
            cambench.CamEnv(self.bank, env={"noize": 1})
        self.assertIn("base_step_s", str(e.exception))
        with self.assertRaisesRegex(ValueError, "base_step_s"):
            cambench.CamEnv(self.bank, env={"base_step_s": -3})
        with self.assertRaisesRegex(ValueError, "base_step_s"):
            cambench.CamEnv(self.bank, env={"base_step_s": float("inf")})
        with self.assertRaises(TypeError):
            cambench.CamEnv(self.bank, env={"base_step_s": [1]})
        with self.assertRaises(TypeError):
            cambench.CamEnv(self.bank, env={3: 1})
        with self.assertRaisesRegex(ValueError, "preset.*paper"):
            cambench.CamEnv(self.bank, preset="nope")
        with self.assertRaisesRegex(ValueError, "actions must be one of"):
            cambench.CamEnv(self.bank, actions="both")

    def test_reset_options(self):
        env = cambench.CamEnv(self.bank)
        with self.assertRaisesRegex(ValueError, "unknown 'scenery'.*valid: scenario"):
            env.reset(options={"scenery": 0})
        with self.assertRaises(KeyError):
            env.reset(options={"scenario": "no-such-id"})
        with self.assertRaises(IndexError):
            env.reset(options={"scenario": 2})
        with self.assertRaises(TypeError):
            env.reset(options={"scenario": 1.0})
        with self.assertRaisesRegex(ValueError, "not both"):
            env.reset(options={"noise_seed": 1, "benchmark_seed": 1})
        with self.assertRaisesRegex(ValueError, "noise_seed"):
            env.reset(options={"noise_seed": -1})

    def test_banks(self):
        with self.assertRaises(TypeError):
            cambench.CamEnv(42)
        path = os.path.join(folder(), "empty.jsonl")
        open(path, "w").close()
        with self.assertRaisesRegex(ValueError, "no scenario"):
            cambench.CamEnv(path)
        with open(path, "wb") as f:
            f.write(b"\x00\xff garbage\n")
        with self.assertRaisesRegex(cambench.BankError, path + ":1:1: a NUL byte: not a text file"):
            cambench.CamEnv(path)
        # Whatever is wrong with the file, the error is the bank's.
        with self.assertRaisesRegex(cambench.BankError, "is a directory, not a file"):
            cambench.load_bank(folder())
        with self.assertRaisesRegex(cambench.BankError, "/dev/zero:1:1: a NUL byte"):
            cambench.load_bank("/dev/zero")
        self.assertEqual(self.bank[np.int64(1)].id, self.bank.ids[1])
        for key in (np.array(1.5), 1.0, True, None):
            with self.assertRaises(TypeError, msg=repr(key)):
                self.bank[key]
        with self.assertRaises(TypeError):
            cambench.CamEnv(self.bank, env={"base_step_s": np.array(2.5)})
        text = self.bank.text()
        with self.assertRaises(cambench.BankError):
            cambench.parse_bank(text[: len(text) // 2])  # cut inside a line

    def test_vector_env(self):
        with self.assertRaisesRegex(ValueError, "1..4096"):
            cambench.VectorEnv(0, self.bank)
        with self.assertRaisesRegex(ValueError, "threads"):
            cambench.VectorEnv(2, self.bank, threads=0)
        vec = cambench.VectorEnv(2, self.bank)
        with self.assertRaisesRegex(ValueError, "before reset"):
            vec.step([0, 0])
        vec.reset(seed=0)
        with self.assertRaisesRegex(ValueError, "shape \\(2,\\)"):
            vec.step([0, 0, 0])
        with self.assertRaisesRegex(TypeError, "integer"):
            vec.step([0.5, 1.0])
        with self.assertRaisesRegex(ValueError, "outside"):
            vec.step([0, 700])
        with self.assertRaises(ValueError):
            vec.reset(options={"scenario": 0})

    def test_two_threads_on_one_environment(self):
        """A second Python thread stepping the same environment gets an error, never a data race."""
        import threading

        env = cambench.CamEnv(self.bank)
        env.reset(seed=0)
        problems = []

        def hammer():
            for _ in range(200):
                try:
                    if env.step(0)[2]:
                        env.reset()
                except RuntimeError as e:
                    if "in use by another thread" not in str(e):
                        problems.append(e)
                except ValueError as e:  # the other thread ended the episode between our check and step
                    if "after the episode ended" not in str(e):
                        problems.append(e)

        threads = [threading.Thread(target=hammer) for _ in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual(problems, [])

    def test_run_arguments(self):
        out = os.path.join(folder(), "run")
        with self.assertRaisesRegex(ValueError, "last seed is before"):
            cambench.run(self.bank, ["noop"], out=out, seeds=(3, 1))
        with self.assertRaises(TypeError):
            cambench.run(self.bank, "noop", out=out)
        with self.assertRaisesRegex(ValueError, "unknown policy|valid"):
            cambench.run(self.bank, ["nope"], out=out)
        with self.assertRaisesRegex(ValueError, "threads"):
            cambench.run(self.bank, ["noop"], out=out, threads=10**6)
        with self.assertRaisesRegex(ValueError, "--env"):
            cambench.run(self.bank, ["noop"], out=out, env={"noise": "maybe"})
        # Seeds the command line could not read back from the folder's record.
        with self.assertRaisesRegex(ValueError, r"the first seed must be an int in \[0, 9223372036854775807\]"):
            cambench.run(self.bank, ["noop"], out=out, seeds=(2**63, 2**63))
        self.assertFalse(os.path.exists(out), "nothing is written before every check has passed")

    def test_generator_seeds(self):
        for seed in (2**64 - 1, 2**63, -1, True, np.bool_(True), 1.0, "1", None):
            with self.assertRaisesRegex(ValueError, r"seed must be an int in \[0, 9223372036854775807\], got",
                                        msg=repr(seed)):
                cambench.generate(1, seed)
        self.assertEqual(cambench.generate(1, np.uint64(2**63 - 1)).text(), cambench.generate(1, 2**63 - 1).text())


if __name__ == "__main__":
    unittest.main()
