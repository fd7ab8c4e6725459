"""mjls.design against `mjls design --json`, the closed-form DARE, and the CLI's messages."""

import json
import os
import subprocess
import tempfile
import unittest

import numpy as np

import mjls
from mjls_test_support import MJLS, cli_message, keyword_message, plain, run_cli, source


def dare(F, B, Q, R, iterations=100000):
    """The stabilizing solution of P = Q + F'PF - F'PB (R + B'PB)^-1 B'PF by value iteration; K with u = K x."""
    P = Q.copy()
    for _ in range(iterations):
        G = np.linalg.solve(R + B.T @ P @ B, B.T @ P @ F)
        P_next = Q + F.T @ P @ F - F.T @ P @ B @ G
        if np.max(np.abs(P_next - P)) <= 1e-15 * np.max(np.abs(P_next)):
            P = P_next
            break
        P = P_next
    K = -np.linalg.solve(R + B.T @ P @ B, B.T @ P @ F)
    return P, K


class DesignEqualsCli(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        # The shipped problem, and the paper's SRPAR problem as `mjls export` writes it.
        paper = os.path.join(self.tmp.name, "srpar_problem.yaml")
        subprocess.run([MJLS, "export", "--scenario", source("scenarios", "srpar_paper.yaml"), "--problem", paper],
                       check=True, capture_output=True)
        self.problems = [source("examples", "two_mode_rr.yaml"), paper]

    def tearDown(self):
        self.tmp.cleanup()

    def check(self, path, method, steady_state):
        flags = ["design", path, "--method", method, "--quiet"] + (["--steady-state"] if steady_state else [])
        code, expected, stderr = run_cli(*flags)
        self.assertIn(code, (0, 3), stderr)
        if code == 0:
            result = mjls.design(path, method=method, steady_state=steady_state)
        else:
            with self.assertRaises(mjls.NumericalError) as caught:
                mjls.design(path, method=method, steady_state=steady_state)
            self.assertEqual(str(caught.exception), cli_message(stderr))
            result = caught.exception.result
        self.assertIsInstance(result["modes"][0]["K"], np.ndarray)
        self.assertEqual(plain(result), expected)  # every double, to the last bit

    def test_shipped_problems_every_method(self):
        for path in self.problems:
            for method, steady_state in (("lqr", False), ("lqr", True), ("rr", False)):
                with self.subTest(path=os.path.basename(path), method=method, steady_state=steady_state):
                    self.check(path, method, steady_state)

    def test_dict_with_numpy_arrays_equals_its_file(self):
        problem = {
            "transition": np.array([[0.6, 0.4], [0.4, 0.6]]),
            "modes": [{"F": np.array([[0.9, 0.1], [0.0, 0.8]]), "B": [[0.0], [0.5]]},
                      {"F": [[1.02, 0.0], [0.1, 0.7]], "B": np.array([[0.3], [1.0]])}],
            "Q": 1, "R": 0.1, "terminal": 1.0, "horizon": 5000, "tolerance": 1e-13,
        }
        path = os.path.join(self.tmp.name, "p.yaml")
        with open(path, "w") as f:  # JSON is YAML
            json.dump({k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in problem.items()}, f,
                      default=lambda a: a.tolist())
        _, expected, stderr = run_cli("design", path, "--quiet")
        self.assertEqual(plain(mjls.design(problem)), expected, stderr)


class OneModeIsTheDare(unittest.TestCase):
    F = np.array([[1.1, 0.3], [0.0, 0.95]])
    B = np.array([[0.0], [1.0]])
    Q = np.diag([2.0, 0.5])
    R = np.array([[0.3]])

    def problem(self):
        return {"transition": [[1.0]], "modes": [{"F": self.F, "B": self.B, "Q": self.Q, "R": self.R}],
                "terminal": 0.0, "horizon": 100000, "tolerance": 1e-14}

    def test_recursion_and_newton_kleinman_reach_the_dare(self):
        P, K = dare(self.F, self.B, self.Q, self.R)
        residual = self.Q + self.F.T @ P @ self.F - self.F.T @ P @ self.B @ np.linalg.solve(
            self.R + self.B.T @ P @ self.B, self.B.T @ P @ self.F) - P
        self.assertLess(np.max(np.abs(residual)), 1e-10 * np.max(np.abs(P)))
        for steady_state in (False, True):
            with self.subTest(steady_state=steady_state):
                result = mjls.design(self.problem(), steady_state=steady_state)
                mode = result["modes"][0]
                np.testing.assert_allclose(mode["P"], P, rtol=1e-9)
                np.testing.assert_allclose(mode["K"], K, rtol=1e-9)
                self.assertAlmostEqual(mode["spectral_radius"], max(abs(np.linalg.eigvals(self.F + self.B @ K))),
                                       delta=1e-12)
                self.assertTrue(result["mss_stable"])


class BadInputIsTheCliMessage(unittest.TestCase):
    def test_wrong_size_in_a_file_and_in_a_dict(self):
        problem = {"transition": [[0.5, 0.5], [0.5, 0.5]], "Q": 1, "R": 1,
                   "modes": [{"F": [[1.0, 0.1], [0.0, 1.0]], "B": [[0.0], [1.0]]},
                             {"F": [[1.0, 0.1], [0.0, 1.0]], "B": [[0.0], [1.0], [2.0]]}]}
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "bad.yaml")
            with open(path, "w") as f:
                json.dump(problem, f)
            code, data, stderr = run_cli("design", path)
            self.assertEqual((code, data), (2, None))
            message = cli_message(stderr)
            self.assertTrue(message.startswith(path + ": "), message)
            with self.assertRaises(ValueError) as from_file:
                mjls.design(path)
            self.assertEqual(str(from_file.exception), message)
            with self.assertRaises(ValueError) as from_dict:
                mjls.design(problem)
            self.assertEqual(str(from_dict.exception), "problem: " + message[len(path) + 2:])

    def test_flags(self):
        # The same message, naming the argument as each interface spells it.
        path = source("examples", "two_mode_rr.yaml")
        for flags, kwargs in ((["--method", "xx"], {"method": "xx"}),
                              (["--steady-state", "--method", "rr"], {"steady_state": True, "method": "rr"})):
            with self.subTest(flags=flags):
                code, _, stderr = run_cli("design", path, *flags)
                self.assertEqual(code, 2)
                with self.assertRaises(ValueError) as caught:
                    mjls.design(path, **kwargs)
                self.assertEqual(str(caught.exception),
                                 keyword_message(stderr))

    def test_not_a_problem(self):
        with self.assertRaisesRegex(ValueError, "^problem: expected a path, a dict in the problem-file schema, or its YAML text"):
            mjls.design(42)
        with self.assertRaisesRegex(ValueError, r"^problem\.modes\[1\]\.F: expected a dict, list"):
            mjls.design({"transition": [[1.0]], "modes": [{"F": object()}]})


if __name__ == "__main__":
    unittest.main()
