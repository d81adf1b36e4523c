"""Banks from Python: the bytes the command line writes, errors that name the line and field."""

import glob
import os
import unittest
import warnings

import cambench
from support import DATA, cli, folder


class BankTest(unittest.TestCase):
    def test_generate_gives_the_command_lines_bank(self):
        out = os.path.join(folder(), "bank.jsonl")
        cli("generate", "--count", "5", "--seed", "9", "--param", "n_debris=2", "--param", "window_days=0.5", "--out", out)
        bank = cambench.generate(5, 9, n_debris=2, window_days=0.5)
        with open(out) as f:
            self.assertEqual(bank.text(), f.read())
        self.assertEqual(len(bank), 5)
        self.assertEqual(bank.ids, [s.id for s in bank])
        # threads change nothing
        self.assertEqual(cambench.generate(5, 9, threads=2, n_debris=2, window_days=0.5).text(), bank.text())

    def test_load_index_iterate_save(self):
        d = folder()
        path = os.path.join(d, "bank.jsonl")
        cambench.generate(4, 2).save(path)
        bank = cambench.load_bank(path)
        self.assertEqual(bank.name, path)
        first = bank[0]
        self.assertEqual(bank[first.id].id, first.id)
        self.assertEqual(bank[-1].id, bank.ids[-1])
        self.assertIn(first.id, bank)
        self.assertEqual(bank.index(bank.ids[2]), 2)
        self.assertEqual(first.n_debris, 3)
        self.assertEqual(first.objects[0]["state"].shape, (6,))
        self.assertEqual(first.objects[0]["fuel_mps"], 10.0)
        self.assertEqual(cambench.parse_bank(first.to_json() + "\n")[0].to_json(), first.to_json())
        with self.assertRaises(IndexError):
            bank[4]
        with self.assertRaises(KeyError):
            bank["nonexistent"]
        with self.assertRaises(TypeError):
            bank[1.5]
        # a bank from scenarios; ids must stay unique
        self.assertEqual(len(cambench.Bank([bank[0], bank[1]])), 2)
        with self.assertRaisesRegex(ValueError, "appears twice"):
            cambench.Bank([bank[0], bank[0]])

    def test_importers_give_the_command_lines_banks(self):
        files = sorted(glob.glob(os.path.join(DATA, "space-navigator", "*.env")))[:3]
        self.assertTrue(files, DATA)
        out = os.path.join(folder(), "sn.jsonl")
        cli("import", "--format", "space-navigator", *files, "--out", out)
        with open(out) as f:
            self.assertEqual(cambench.import_space_navigator(files).text(), f.read())
        cdms = sorted(glob.glob(os.path.join(DATA, "cdm", "ccsds-examples", "*")))[:2]
        self.assertTrue(cdms)
        out = os.path.join(folder(), "cdm.jsonl")
        result = cli("import", "--format", "cdm", *cdms, "--out", out, check=False)
        if result.returncode == 0:
            with open(out) as f:
                self.assertEqual(cambench.import_cdm(cdms).text(), f.read())
        else:  # a CDM without an HBR needs one given, in both
            with self.assertRaises(ValueError):
                cambench.import_cdm(cdms)

    def test_cdm_covariance_notes_are_warnings(self):
        # CCSDS's CDMExample1 holds a velocity correlation of -1.44 (written as given, as the CLI says
        # on stderr); a CDM without such a defect warns of nothing.
        example = os.path.join(DATA, "cdm", "ccsds-examples", "CDMExample1.txt")
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            cambench.import_cdm(example, hbr_m=20.0)
        messages = [str(w.message) for w in caught if issubclass(w.category, UserWarning)]
        self.assertEqual(len(messages), 1, messages)
        self.assertIn(example, messages[0])
        self.assertIn("not positive semi-definite", messages[0])
        self.assertIn("written as given", messages[0])
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            cambench.import_cdm(os.path.join(DATA, "cdm", "ccsds-examples", "AlfanoTestCase01.cdm"), hbr_m=20.0)
        self.assertEqual([str(w.message) for w in caught], [])
        # Warnings made errors stop the import with the message.
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            with self.assertRaisesRegex(UserWarning, "not positive semi-definite"):
                cambench.import_cdm(example, hbr_m=20.0)

    def test_a_bank_that_does_not_parse_names_the_line(self):
        path = os.path.join(folder(), "bad.jsonl")
        good = cambench.generate(1, 1)[0].to_json()
        with open(path, "w") as f:
            f.write(good + "\n" + good.replace('"gen-1-0"', '"other"').replace('"end_s":', '"end_s":-') + "\n")
        with self.assertRaises(cambench.BankError) as e:
            cambench.load_bank(path)
        self.assertIn(path + ":2", str(e.exception))
        self.assertIn("end_s", str(e.exception))
        self.assertIsInstance(e.exception, ValueError)
        with self.assertRaisesRegex(cambench.BankError, "<string>:1"):
            cambench.parse_bank("{not json\n")
        with self.assertRaises(cambench.BankError) as e:
            cambench.load_bank(os.path.join(folder(), "missing.jsonl"))
        self.assertIn("missing.jsonl", str(e.exception))

    def test_bad_generator_parameters(self):
        with self.assertRaisesRegex(ValueError, "n_debris"):
            cambench.generate(2, 1, n_debris=-1)
        with self.assertRaisesRegex(ValueError, "valid"):
            cambench.generate(2, 1, no_such_parameter=1)
        with self.assertRaises(ValueError):
            cambench.generate(-1, 1)
        with self.assertRaises(TypeError):
            cambench.generate(2, 1, n_debris=[1])


if __name__ == "__main__":
    unittest.main()
