"""mjls.simulate and mjls.export against the files of `mjls simulate --log` and `mjls export --problem`."""

import json
import os
import subprocess
import tempfile
import unittest

import numpy as np

import mjls
from mjls_test_support import MJLS, keyword_message, plain, run_cli, source

PAPER = source("scenarios", "srpar_paper.yaml")
ID_SCENARIO = source("scenarios", "identification_example.yaml")


def cli(*args):
    p = subprocess.run([MJLS, *args], capture_output=True, text=True)
    return p.returncode, p.stderr


class Simulate(unittest.TestCase):
    CASES = (
        ([], {}),
        (["--duration", "3", "--mean-dwell", "0.4,0.8", "--seed", "7"], {"duration": 3, "mean_dwell": [0.4, 0.8], "seed": 7}),
        (["--duration", "4", "--segment-min", "0.5", "--segment-max", "1", "--gaps", "2", "--log-omega",
          "--omega-noise", "0.01", "--tau-h", "0.2", "--log-tau-h", "--encoder-counts", "4096", "--sample-rate", "250"],
         {"duration": 4, "segment_min": 0.5, "segment_max": 1, "gaps": 2, "log_omega": True, "omega_noise": 0.01,
          "tau_h_amplitude": 0.2, "log_tau_h": True, "encoder_counts": 4096, "sample_rate": 250}),
    )

    def test_equals_the_cli_file(self):
        for flags, kwargs in self.CASES:
            with self.subTest(flags=flags), tempfile.TemporaryDirectory() as tmp:
                path = os.path.join(tmp, "log.csv")
                code, stderr = cli("simulate", "--log", path, "--quiet", *flags)
                self.assertEqual(code, 0, stderr)
                with open(path) as f:
                    text = f.read()
                result = mjls.simulate(**kwargs)
                self.assertEqual(result["csv"], text)
                columns = text.splitlines()[0].split(",")
                data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
                self.assertEqual(sorted(k for k in result if k in columns), sorted(columns))
                for i, name in enumerate(columns):
                    np.testing.assert_array_equal(result[name], data[:, i], err_msg=name)

    def test_the_chain_per_step_follows_the_mean_dwell(self):
        result = mjls.simulate(duration=1, mean_dwell=[0.5, 0.25])
        # p_ii = 1 - T_s / dwell at 500 Hz (core::PerStepChain), the jumps of the paper's 2-mode chain.
        np.testing.assert_allclose(np.diag(result["transition"]), [1 - 0.002 / 0.5, 1 - 0.002 / 0.25], rtol=0, atol=1e-15)
        self.assertEqual(result["sample_rate"], 500.0)

    def test_identify_on_the_result_equals_identify_on_the_cli_file(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "log.csv")
            code, stderr = cli("simulate", "--log", path, "--quiet", "--duration", "6", "--force-noise", "0.05")
            self.assertEqual(code, 0, stderr)
            code, expected, stderr = run_cli("identify", path, "--threads", "1")
            self.assertEqual(code, 0, stderr)
        result = mjls.identify([mjls.simulate(duration=6, force_noise=0.05)], threads=1)
        drop = ("logs", "source", "seconds")
        self.assertEqual({k: v for k, v in plain(result).items() if k not in drop},
                         {k: v for k, v in expected.items() if k not in drop})

    def test_a_scenario_as_a_dict(self):
        scenario = {"robot": {"J_plat": 0.05, "C_plat": 0.2, "jacobian": 0.03},
                    "human_modes": [{"J_h": 0.02, "C_h": 1.0, "K_h": 30.0}], "transition": [[1.0]],
                    "sample_time": 0.004}
        result = mjls.simulate(scenario, duration=1)
        self.assertEqual(result["sample_rate"], 250.0)
        self.assertEqual(result["scenario"], "scenario (dict)")
        self.assertEqual(set(result["mode"].tolist()), {1})

    def test_bad_input_gives_the_cli_message(self):
        for flags, kwargs in ((["--f-min", "5", "--f-max", "1"], {"f_min": 5, "f_max": 1}),
                              (["--sample-rate", "0"], {"sample_rate": 0}),
                              (["--duration", "-1"], {"duration": -1}),
                              (["--mean-dwell", "1", "--segment-min", "1"], {"mean_dwell": 1, "segment_min": 1}),
                              (["--mean-dwell", "0.001"], {"mean_dwell": 0.001})):
            with self.subTest(flags=flags), tempfile.TemporaryDirectory() as tmp:
                code, stderr = cli("simulate", "--log", os.path.join(tmp, "x.csv"), *flags)
                self.assertEqual(code, 2, stderr)
                self.assertEqual(os.listdir(tmp), [])
                with self.assertRaises(ValueError) as raised:
                    mjls.simulate(**kwargs)
                self.assertEqual(str(raised.exception), keyword_message(stderr))
        with self.assertRaises(TypeError):
            mjls.simulate(durations=1)
        with self.assertRaisesRegex(ValueError, "^log_omega: expected True or False"):
            mjls.simulate(log_omega=1)


class Export(unittest.TestCase):
    def test_equals_the_cli_file_and_designs_its_gains(self):
        for scenario in (None, PAPER):
            with self.subTest(scenario=scenario), tempfile.TemporaryDirectory() as tmp:
                path = os.path.join(tmp, "problem.yaml")
                code, stderr = cli("export", "--problem", path, "--quiet", *(["--scenario", scenario] if scenario else []))
                self.assertEqual(code, 0, stderr)
                with open(path) as f:
                    text = f.read()
                result = mjls.export(scenario)
                self.assertEqual(result["problem"], text)
                self.assertEqual((result["modes"], result["states"], result["inputs"]), (2, 4, 1))
                code, expected, stderr = run_cli("design", path, "--method", "lqr")
                self.assertEqual(code, 0, stderr)
                self.assertEqual(plain(mjls.design(result["problem"], method="lqr")), expected)
                # RR-DMJLS on the nominal plant is not MSS (docs/reproduction.md, Fig. 4(b)): exit 3 with its JSON.
                code, expected, stderr = run_cli("design", path, "--method", "rr")
                self.assertEqual(code, 3, stderr)
                with self.assertRaises(mjls.NumericalError) as raised:
                    mjls.design(result["problem"], method="rr")
                self.assertEqual(plain(raised.exception.result), expected)

    def test_an_invalid_scenario_gives_the_cli_message(self):
        with tempfile.TemporaryDirectory() as tmp:
            bad = os.path.join(tmp, "bad.yaml")
            with open(PAPER) as f:
                text = f.read()
            with open(bad, "w") as f:
                f.write(text.replace("horizon:", "horizon: -3 #"))
            code, stderr = cli("export", "--scenario", bad, "--problem", os.path.join(tmp, "p.yaml"))
            self.assertEqual(code, 2, stderr)
            with self.assertRaises(ValueError) as raised:
                mjls.export(bad)
            self.assertEqual(str(raised.exception), keyword_message(stderr))


class Calibrate(unittest.TestCase):
    def test_equals_cli_json_and_scenario(self):
        for flags, kwargs in ((["--free", "K_s,jacobian", "--multistarts", "2", "--threads", "2"],
                               {"free": ["K_s", "jacobian"], "multistarts": 2, "threads": 2}),
                              (["--no-fit", "--mu-sweep", "1,inf", "--scenario", PAPER],
                               {"fit": False, "mu_sweep": [1, float("inf")], "scenario": PAPER})):
            with self.subTest(flags=flags), tempfile.TemporaryDirectory() as tmp:
                yaml_path = os.path.join(tmp, "calibrated.yaml")
                code, expected, stderr = run_cli("calibrate", "--quiet", "--scenario-out", yaml_path, *flags)
                self.assertEqual(code, 0, stderr)
                scenario = kwargs.pop("scenario", None)
                result = mjls.calibrate(scenario, **kwargs)
                with open(yaml_path) as f:
                    self.assertEqual(result.pop("scenario_out"), f.read())
                self.assertEqual(plain(result), expected)

    def test_bad_input_gives_the_cli_message(self):
        for flags, kwargs in ((["--free", "K_s,bogus"], {"free": "K_s,bogus"}),
                              (["--bound-factor", "0.5"], {"bound_factor": 0.5}),
                              (["--min-horizon", "100", "--max-horizon", "10", "--fit-horizon"],
                               {"min_horizon": 100, "max_horizon": 10, "fit_horizon": True})):
            with self.subTest(flags=flags):
                code, stderr = cli("calibrate", *flags)
                self.assertEqual(code, 2, stderr)
                with self.assertRaises(ValueError) as raised:
                    mjls.calibrate(**kwargs)
                self.assertEqual(str(raised.exception), keyword_message(stderr))


class Personalize(unittest.TestCase):
    REGION = ["--K-v", "10:100", "--B-v", "0:0", "--grid", "5,1", "--plants", "200", "--threads", "2"]
    KEYWORDS = {"K_v": (10, 100), "B_v": (0, 0), "grid": (5, 1), "plants": 200, "threads": 2}

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.log = os.path.join(cls.tmp.name, "person.csv")
        code, stderr = cli("simulate", "--log", cls.log, "--quiet", "--duration", "20", "--force-noise", "0.05")
        assert code == 0, stderr

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_files_equal_the_cli_directory(self):
        for flags, kwargs in (([], {}), (["--tune-evals", "4", "--tune-plants", "5"], {"tune_evals": 4, "tune_plants": 5})):
            with self.subTest(flags=flags):
                out = os.path.join(self.tmp.name, "out")
                code, stderr = cli("personalize", self.log, "--out", out, "--quiet", *self.REGION, *flags)
                self.assertEqual(code, 0, stderr)
                result = mjls.personalize(self.log, **self.KEYWORDS, **kwargs)
                self.assertEqual(sorted(result["files"]), sorted(os.listdir(out)))
                for name, text in result["files"].items():
                    with open(os.path.join(out, name)) as f:
                        expected = f.read()
                    if name == "tuning.json":  # its wall time differs
                        self.assertEqual(json.loads(text)["best"], json.loads(expected)["best"])
                        continue
                    self.assertEqual(text, expected, name)
                self.assertEqual(plain(result["certificate"]), json.loads(result["files"]["certificate.json"]))
                self.assertEqual(result["person"], result["files"]["person.yaml"])
                self.assertEqual("tuned" in result, bool(kwargs))

    def test_no_safe_region_gives_the_cli_message(self):
        code, stderr = cli("personalize", self.log, "--out", os.path.join(self.tmp.name, "none"), "--K-v", "0:100",
                           "--plants", "50", "--grid", "3,2")
        self.assertEqual(code, 3, stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp.name, "none")))
        with self.assertRaises(mjls.NumericalError) as raised:
            mjls.personalize(self.log, K_v=(0, 100), plants=50, grid=(3, 2))
        self.assertEqual(str(raised.exception), keyword_message(stderr))
        with self.assertRaises(ValueError) as raised:
            mjls.personalize(self.log, tune_evals=-1)
        code, stderr = cli("personalize", self.log, "--out", os.path.join(self.tmp.name, "none"), "--tune-evals", "-1")
        self.assertEqual(str(raised.exception), keyword_message(stderr))


if __name__ == "__main__":
    unittest.main()
