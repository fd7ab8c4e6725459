"""mjls.analyze, mjls.identify and mjls.tune against the CLI's JSON, and their messages."""

import json
import os
import re
import subprocess
import tempfile
import unittest

import numpy as np

import mjls
from mjls_test_support import MJLS, keyword_message, plain, run_cli, source

PAPER = source("scenarios", "srpar_paper.yaml")
ID_SCENARIO = source("scenarios", "identification_example.yaml")


def without(d, *keys):
    return {k: v for k, v in d.items() if k not in keys}


class Analyze(unittest.TestCase):
    def test_equals_cli_json(self):
        for extra, kwargs in (([], {}), (["--controller", "rr", "--case", "minimal"], {"controller": "rr", "case": "minimal"}),
                              (["--gains", "paper-lqr", "--fractions-only"], {"gains": "paper-lqr", "fractions_only": True})):
            with self.subTest(flags=extra):
                code, expected, stderr = run_cli("analyze", "--scenario", PAPER, "--grid", "3,4", "--plants", "4",
                                                 "--threads", "2", "--quiet", *extra)
                self.assertEqual(code, 0, stderr)
                result = mjls.analyze(PAPER, grid=(3, 4), plants=4, threads=2, **kwargs)
                self.assertEqual(without(plain(result), "seconds", "arrays"), without(expected, "seconds"))
                arrays = result["arrays"]
                self.assertEqual(arrays["mss_stable_fraction"].shape, tuple(expected["study"]["grid"]))
                self.assertEqual(arrays["mss_stable_fraction"].ravel().tolist(),
                                 [p["mss_stable_fraction"] for p in expected["study"]["grid_points"]])
                self.assertEqual([arrays["K_v"][0], arrays["K_v"][-1]], expected["study"]["K_v"])
                # Three-valued counts: the K_v = 0 column (4 of 12 points, or all of the minimal case)
                # rests on the structural z = 1; every test is counted once per criterion.
                verdicts = result["study"]["verdicts"]
                tests = result["study"]["tests"]
                self.assertEqual(sum(verdicts["per_mode"].values()), tests)
                self.assertEqual(sum(verdicts["mean_square"].values()), tests)
                if not extra:  # the scenario's LQR design: its K_v = 0 loops are marginal
                    self.assertGreater(verdicts["per_mode"]["marginal_structural"], 0)
                self.assertLessEqual(verdicts["per_mode"]["marginal_structural"],
                                     tests if kwargs.get("case") == "minimal" else tests // 3)

    def test_gain_convention_declared_as_the_cli_flag(self):
        paper = mjls.analyze(PAPER, grid=(2, 2), plants=3, threads=1, gains="paper-lqr", fractions_only=True)
        with tempfile.TemporaryDirectory() as tmp:
            matlab = os.path.join(tmp, "matlab.json")  # the published gains as MATLAB's dlqr gives them: u = -K x
            with open(matlab, "w") as f:
                json.dump({"gains": [(-k).reshape(1, 4).tolist() for k in paper["gains"]]}, f)
            code, expected, stderr = run_cli("analyze", "--scenario", PAPER, "--grid", "2,2", "--plants", "3",
                                             "--threads", "1", "--quiet", "--fractions-only", "--gains", matlab,
                                             "--gain-convention", "u=-Kx")
            self.assertEqual(code, 0, stderr)
            result = mjls.analyze(PAPER, grid=(2, 2), plants=3, threads=1, gains=matlab, gain_convention="u=-Kx",
                                  fractions_only=True)
            self.assertEqual(without(plain(result), "seconds", "arrays"), without(expected, "seconds"))
            np.testing.assert_array_equal(result["gains"], paper["gains"])
            self.assertEqual(result["study"]["grid_points"], paper["study"]["grid_points"])
        code, _, stderr = run_cli("analyze", "--grid", "2,2", "--gains", "paper-lqr", "--gain-convention", "u=-Kx")
        self.assertEqual(code, 2, stderr)
        with self.assertRaises(ValueError) as raised:
            mjls.analyze(grid=(2, 2), gains="paper-lqr", gain_convention="u=-Kx")
        self.assertEqual(str(raised.exception), keyword_message(stderr))

    def test_radii_on_request_and_given_gains(self):
        design = mjls.design(os.path.join(self.tmp, "p.yaml"))
        result = mjls.analyze(PAPER, grid=(2, 2), plants=3, threads=1, radii=True, gains=design)
        radii = result["arrays"]["mss_radius"]
        self.assertEqual(radii.size, result["study"]["tests"])
        self.assertEqual(radii.max(), result["study"]["worst_mss_radius"])
        self.assertEqual(result["gains_source"], "python")
        np.testing.assert_array_equal(result["gains"], np.vstack([m["K"] for m in design["modes"]]))

    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.tmp = self._tmp.name
        subprocess.run([MJLS, "export", "--scenario", PAPER, "--problem", os.path.join(self.tmp, "p.yaml")],
                       check=True, capture_output=True)

    def tearDown(self):
        self._tmp.cleanup()

    def test_bad_input(self):
        for flags, kwargs in ((["--grid", "3"], {"grid": "3"}), (["--case", "max"], {"case": "max"}),
                              (["--gains", "paper-xx"], {"gains": "paper-xx"})):
            with self.subTest(flags=flags):
                code, _, stderr = run_cli("analyze", "--scenario", PAPER, *flags)
                self.assertEqual(code, 2)
                with self.assertRaises(ValueError) as caught:
                    mjls.analyze(PAPER, **kwargs)
                self.assertEqual(str(caught.exception), keyword_message(stderr))
        with self.assertRaisesRegex(ValueError, r"^gains: gains\[1\]: expected 1x4"):
            mjls.analyze(PAPER, gains=[[1.0, 2.0]] * 2)
        with self.assertRaisesRegex(ValueError, "^scenario: "):
            mjls.analyze({"robot": 1})
        # The CLI's checks, not pybind11's casts (plants=10**30 raised "Unable to cast", threads=0 ran).
        with self.assertRaisesRegex(ValueError, r"^plants: expected an integer >= 1, got 10+$"):
            mjls.analyze(PAPER, plants=10**30)
        with self.assertRaisesRegex(ValueError, r"^threads: expected an integer >= 1"):
            mjls.analyze(PAPER, threads=0)


class Identify(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.log = os.path.join(self._tmp.name, "a.csv")
        subprocess.run([MJLS, "simulate", "--scenario", ID_SCENARIO, "--log", self.log, "--duration", "12",
                        "--seed", "5", "--quiet"], check=True)

    def tearDown(self):
        self._tmp.cleanup()

    def test_path_and_columns_equal_cli_json(self):
        code, expected, stderr = run_cli("identify", self.log, "--scenario", ID_SCENARIO, "--threads", "2", "--quiet")
        self.assertEqual(code, 0, stderr)
        self.assertEqual(plain(mjls.identify(self.log, ID_SCENARIO, threads=2)), expected)
        data = np.genfromtxt(self.log, delimiter=",", names=True)
        columns = {name: data[name] for name in data.dtype.names}
        self.assertEqual(plain(mjls.identify([columns], ID_SCENARIO, threads=2)), expected)

    def test_bad_input(self):
        code, _, stderr = run_cli("identify", self.log, "--scenario", ID_SCENARIO, "--loss", "l1")
        self.assertEqual(code, 2)
        with self.assertRaises(ValueError) as caught:
            mjls.identify(self.log, ID_SCENARIO, loss="l1")
        self.assertEqual(str(caught.exception), keyword_message(stderr))
        t = np.arange(10) * 0.01
        with self.assertRaisesRegex(ValueError, r"^logs\[1\]:1: missing required column 'F_s'"):
            mjls.identify({"t": t, "mode": np.ones(10), "phi_l": t}, ID_SCENARIO)
        with self.assertRaisesRegex(ValueError, r"^logs\[1\]: column phi_l: expected 10 values \(as many as t\), got 9$"):
            mjls.identify({"t": t, "mode": np.ones(10), "phi_l": t[:9], "F_s": t}, ID_SCENARIO)
        with self.assertRaisesRegex(ValueError, r"^scenario: robot\.C_plat"):
            mjls.identify(self.log, {"robot": {"J_plat": 1.0}})


class Tune(unittest.TestCase):
    def test_equals_cli_json_and_scenario(self):
        with tempfile.TemporaryDirectory() as tmp:
            scenario = os.path.join(tmp, "scenario.yaml")
            with open(PAPER) as f:  # a 4 x 4 grid: a tuning run of a few seconds
                text = re.sub(r"grid: \[11, 11\]", "grid: [4, 4]", f.read())
            with open(scenario, "w") as f:
                f.write(text)
            out = os.path.join(tmp, "tuned.yaml")
            code, expected, stderr = run_cli("tune", "--scenario", scenario, "--plants", "4", "--threads", "2",
                                             "--max-evals", "4", "--validate-plants", "0", "--out", out, "--quiet")
            self.assertEqual(code, 0, stderr)
            result = mjls.tune(scenario, plants=4, threads=2, max_evals=4, validate_plants=0)
            with open(out) as f:
                self.assertEqual(result["tuned_scenario"], f.read())
            self.assertEqual(without(plain(result), "timing", "tuned_scenario"), without(expected, "timing"))
            # The tuned scenario's YAML text is a scenario argument (it was taken as a path), and it
            # records its controller, which analyze studies.
            studied = mjls.analyze(result["tuned_scenario"], grid=(2, 2), plants=2, threads=1)
            self.assertEqual(studied["controller"], "lqr")
            self.assertEqual(without(plain(studied), "seconds", "arrays", "scenario"),
                             without(plain(mjls.analyze(out, grid=(2, 2), plants=2, threads=1)), "seconds", "arrays",
                                     "scenario"))
        with self.assertRaisesRegex(ValueError, "^objective: expected stable-fraction"):
            mjls.tune(objective="fastest")
        with self.assertRaisesRegex(TypeError, "unexpected keyword argument 'max_eval'"):
            mjls.tune(max_eval=3)


if __name__ == "__main__":
    unittest.main()
