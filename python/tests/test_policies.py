"""Python policies in the benchmark: the ports of noop and threshold give the built-in policies' rows
byte for byte, conformance, error rows, thread counts, interruption and resumption, the CLI."""

import os
import signal
import subprocess
import sys
import unittest

import cambench
from cambench.policies import Noop, Threshold
from support import cli, folder, rows, short_bank


def by_policy(path):
    """{policy: [row without its policy column]} of an episodes.csv."""
    table = rows(path)
    out = {}
    for r in table[1:]:
        out.setdefault(r[0], []).append(r[1:])
    return out


class Overspends:
    name = "overspends"

    def reset(self, info):
        pass

    def act(self, obs):
        return (0.0, obs.fuel_left_mps + 1.0, 0.0, 3600.0)


class Peeks:
    name = "peeks"

    def reset(self, info):
        pass

    def act(self, obs):
        return 4 * 5 if obs.truth is not None else 0


class Fails:
    name = "fails"

    def reset(self, info):
        self.k = 0

    def act(self, obs):
        self.k += 1
        if self.k == 3:
            raise ZeroDivisionError("third decision")
        return (0.0, 0.0, 0.0, 3600.0)


class AnswersGarbage:
    name = "garbage"

    def reset(self, info):
        pass

    def act(self, obs):
        return "burn!"


class Counter:
    """A stateful instance: deep-copied for every episode, so its count starts at 0 each time."""

    name = "counter"

    def __init__(self):
        self.calls = 0

    def reset(self, info):
        pass

    def act(self, obs):
        self.calls += 1
        return (0.0, 0.001 * self.calls, 0.0, 0.0) if self.calls <= 2 else (0.0, 0.0, 0.0, -1.0)

    def describe(self):
        return "counts its decisions"


class Interrupts(Noop):
    """Sends the process Ctrl-C during its 3rd episode (the runner's episodes are made one at a time)."""

    name = "interrupts"
    episodes = 0

    def reset(self, info):
        Interrupts.episodes += 1
        if Interrupts.episodes == 3:
            os.kill(os.getpid(), signal.SIGINT)


class PythonPolicyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.bank = short_bank(4, seed=6)

    def run_folder(self, policies, **kw):
        out = os.path.join(folder(), "run")
        kw.setdefault("seeds", (0, 1))
        kw.setdefault("timings", False)
        cambench.run(self.bank, policies, out=out, **kw)
        return out

    def test_ports_give_the_built_in_rows_byte_for_byte(self):
        for preset in ("paper", "space-navigator"):
            out = self.run_folder(["noop", "threshold(pc=1e-6)", Noop, "cambench.policies:Threshold(pc=1e-6)"],
                                  preset=preset, threads=2)
            t = by_policy(os.path.join(out, "episodes.csv"))
            self.assertEqual(len(t["noop"]), 8)
            self.assertEqual(t["noop"], t["py-noop"], preset)
            self.assertEqual(t["threshold(pc=1e-6)"], t["py-threshold(pc=1e-6)"], preset)
            self.assertTrue(any(int(r[8]) > 0 for r in t["threshold(pc=1e-6)"]), "the threshold never burned")

    def test_the_command_line_runs_python_policies(self):
        path = os.path.join(folder(), "bank.jsonl")
        self.bank.save(path)
        out = os.path.join(folder(), "run")
        cli("run", "--bank", path, "--policy", "threshold(pc=1e-6)", "--python-policy",
            "cambench.policies:Threshold(pc=1e-6)", "--seeds", "0:1", "--no-timings", "--quiet", "--out", out)
        t = by_policy(os.path.join(out, "episodes.csv"))
        self.assertEqual(t["threshold(pc=1e-6)"], t["py-threshold(pc=1e-6)"])
        with open(os.path.join(out, "provenance.json")) as f:
            provenance = f.read()
        self.assertIn("policies.py fnv1a64", provenance)
        bad = cli("run", "--bank", path, "--python-policy", "no_such_module:X", "--out", os.path.join(folder(), "r"),
                  check=False)
        self.assertEqual(bad.returncode, 2)
        self.assertIn("No module named 'no_such_module'", bad.stderr)

    def test_the_documented_example_runs_from_its_file(self):
        """docs/python.md's Cautious (python/examples/cautious.py): conforms, and the command line loads
        it from its file with parameters; it burns on the bank's threats."""
        example = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples", "cautious.py")
        path = os.path.join(folder(), "bank.jsonl")
        self.bank.save(path)
        out = os.path.join(folder(), "run")
        cli("run", "--bank", path, "--python-policy", example + ":Cautious(pc=1e-6)", "--seeds", "0:1", "--no-timings",
            "--quiet", "--out", out)
        t = by_policy(os.path.join(out, "episodes.csv"))
        self.assertEqual(list(t), ["cautious(pc=1e-6)"])
        self.assertTrue(all(r[2] == "ok" for r in t["cautious(pc=1e-6)"]))
        self.assertTrue(any(int(r[8]) == 1 for r in t["cautious(pc=1e-6)"]))
        cls = cambench.policies.load_class(example + ":Cautious")
        self.assertEqual(sum(map(len, cambench.check_policy(cls).values())), 0)
        work = folder()
        package = os.path.dirname(os.path.dirname(os.path.abspath(cambench.__file__)))
        done = subprocess.run([sys.executable, example, "2"], cwd=work, capture_output=True, text=True,
                              env=dict(os.environ, PYTHONPATH=package))
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertTrue(os.path.exists(os.path.join(work, "cautious-run", "summary.csv")))

    def test_a_changed_module_is_another_run(self):
        """The module file's hash is in the run's fingerprint: the same folder refuses a changed policy
        instead of mixing its rows with the old one's."""
        d = folder()
        module = os.path.join(d, "mine.py")
        with open(module, "w") as f:
            f.write("from cambench.policies import Noop\n\nclass Mine(Noop):\n    name = 'mine'\n")
        out = os.path.join(d, "run")
        cambench.run(self.bank, [module + ":Mine"], out=out, seeds=0, timings=False)
        self.assertEqual(cambench.run(self.bank, [module + ":Mine"], out=out, seeds=0, timings=False)["resumed"], 4)
        with open(module, "a") as f:
            f.write("# changed\n")
        with self.assertRaisesRegex(ValueError, "another configuration \\(policy_details differ\\)"):
            cambench.run(self.bank, [module + ":Mine"], out=out, seeds=0, timings=False)

    def test_python_policies_pass_the_conformance_checks(self):
        for policy in (Noop, Threshold, Counter()):
            problems = cambench.check_policy(policy)
            self.assertEqual(set(problems), {"valid-actions", "deterministic", "truth-only-when-asked"})
            self.assertEqual(sum(map(len, problems.values())), 0, problems)
        self.assertTrue(cambench.check_policy(Overspends)["valid-actions"])
        self.assertTrue(cambench.check_policy(Peeks)["truth-only-when-asked"])
        self.assertIn("the policy failed", cambench.check_policy("nonexistent")["valid-actions"][0])

    def test_failures_become_error_rows_that_say_why(self):
        out = self.run_folder([Fails, AnswersGarbage], seeds=0)
        table = rows(os.path.join(out, "episodes.csv"))
        header = table[0]
        for r in table[1:]:
            record = dict(zip(header, r))
            self.assertEqual(record["status"], "error")
            if record["policy"] == "fails":
                self.assertIn("python policy 'fails': ZeroDivisionError: third decision", record["message"])
            else:
                self.assertIn("act() returned a bad action: expected", record["message"])

    def test_rows_do_not_depend_on_threads_and_instances_start_afresh(self):
        one = self.run_folder([Counter(), Threshold], threads=1)
        two = self.run_folder([Counter(), Threshold], threads=2)
        with open(os.path.join(one, "episodes.csv"), "rb") as a, open(os.path.join(two, "episodes.csv"), "rb") as b:
            self.assertEqual(a.read(), b.read())
        t = by_policy(os.path.join(one, "episodes.csv"))
        dv = {r[7] for r in t["counter"]}
        self.assertEqual(dv, {repr(0.003)}, "every episode of the instance burned 0.001 then 0.002 m/s")
        with open(os.path.join(one, "provenance.json")) as f:
            self.assertIn("counts its decisions", f.read())

    def test_ctrl_c_stops_the_run_and_the_same_call_resumes(self):
        out = os.path.join(folder(), "run")
        with self.assertRaises(KeyboardInterrupt):
            cambench.run(self.bank, [Interrupts], out=out, seeds=(0, 1), timings=False)
        self.assertFalse(os.path.exists(os.path.join(out, "episodes.csv")))
        self.assertTrue(os.path.exists(os.path.join(out, "episodes.csv.partial")) or os.listdir(out))
        report = cambench.run(self.bank, [Interrupts], out=out, seeds=(0, 1), timings=False)
        self.assertGreater(report["resumed"], 0)
        self.assertEqual(report["episodes"], 8)
        brief = "8 episode(s) in " + out + "/episodes.csv ("
        self.assertTrue(report["report"].startswith(brief), report["report"])
        whole = self.run_folder([Interrupts])
        with open(os.path.join(out, "episodes.csv"), "rb") as a, open(os.path.join(whole, "episodes.csv"), "rb") as b:
            self.assertEqual(a.read(), b.read())

    def test_bad_policies_are_refused_before_the_run(self):
        class NoAct:
            def reset(self, info):
                pass

        class BadNeeds(Noop):
            name = "bad-needs"
            needs = ("future",)

        with self.assertRaisesRegex(TypeError, "reset"):
            self.run_folder([object()])
        with self.assertRaisesRegex(TypeError, "no method act"):
            self.run_folder([NoAct])
        with self.assertRaisesRegex(ValueError, "taken"):
            self.run_folder([Noop, Noop()])
        with self.assertRaisesRegex(ValueError, "unknown parameter 'zz'"):
            self.run_folder(["cambench.policies:Threshold(zz=1)"])
        with self.assertRaisesRegex(ValueError, "needs: unknown 'future'"):
            self.run_folder([BadNeeds], seeds=0)

        class FailsToStart(Noop):
            name = "fails-to-start"

            def reset(self, info):
                raise RuntimeError("no model for " + info.preset)

        with self.assertRaisesRegex(ValueError, "fails-to-start: python policy 'fails-to-start': RuntimeError: no model"):
            self.run_folder([FailsToStart], seeds=0)


if __name__ == "__main__":
    unittest.main()
