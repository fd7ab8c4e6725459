"""mjls.mode_radii, mss_radius, mss_stable, stability against an independent NumPy computation."""

import os
import tempfile
import unittest

import numpy as np

import mjls
from mjls_test_support import plain, run_cli


def kronecker_radius(A, P):
    """r_sigma of T = (P' kron I) blkdiag(A_i kron A_i), the second-moment operator (Costa et al. 2005)."""
    s, n = len(A), A[0].shape[0]
    blocks = np.zeros((s * n * n, s * n * n))
    for i, Ai in enumerate(A):
        blocks[i * n * n:(i + 1) * n * n, i * n * n:(i + 1) * n * n] = np.kron(Ai, Ai)
    T = np.kron(P.T, np.eye(n * n)) @ blocks
    return max(abs(np.linalg.eigvals(T)))


def random_loop(rng, s, n):
    P = rng.random((s, s)) + 0.05
    P /= P.sum(axis=1, keepdims=True)
    A = [rng.normal(size=(n, n)) * rng.uniform(0.2, 0.8) for _ in range(s)]
    return A, P


class MeanSquareRadius(unittest.TestCase):
    def test_random_loops_equal_the_kronecker_operator(self):
        rng = np.random.default_rng(12)
        for trial in range(60):
            s, n = int(rng.integers(1, 5)), int(rng.integers(1, 5))
            A, P = random_loop(rng, s, n)
            expected = kronecker_radius(A, P)
            with self.subTest(trial=trial, s=s, n=n):
                self.assertLess(abs(mjls.mss_radius(A, P) - expected), 1e-12 * max(1.0, expected))
                self.assertEqual(mjls.mss_stable(A, P), expected < 1 - 1e-9)
                np.testing.assert_allclose(mjls.mode_radii(A), [max(abs(np.linalg.eigvals(a))) for a in A],
                                           rtol=1e-12, atol=1e-14)

    def test_lists_and_tolerance(self):
        A = [[[0.5, 1.0], [0.0, 0.5]], [[1.05, 0.0], [0.0, 0.2]]]
        P = [[0.9, 0.1], [0.9, 0.1]]
        r = mjls.mss_radius(A, P)
        self.assertAlmostEqual(r, kronecker_radius([np.array(a) for a in A], np.array(P)), delta=1e-12)
        self.assertTrue(mjls.mss_stable(A, P, tol=0.0) == (r < 1))
        self.assertFalse(mjls.mss_stable(A, P, tol=1 - r + 1e-6))

    def test_bad_input(self):
        A = [np.eye(2), np.eye(2)]
        cases = [
            (lambda: mjls.mss_radius(A, np.eye(3)), r"^P: expected 2x2 \(one row and column per matrix of A\), got 3x3$"),
            (lambda: mjls.mss_radius([np.eye(2), np.ones((2, 3))], np.eye(2)), r"^A\[2\]: expected 2x2"),
            (lambda: mjls.mss_radius(A, [[0.5, 0.6], [0.5, 0.5]]), r"^P: transition"),
            (lambda: mjls.mode_radii([]), r"^A: expected a non-empty list of matrices"),
            (lambda: mjls.mode_radii([np.zeros((2, 2, 2))]), r"^A\[1\]: expected a 2-D matrix"),
            (lambda: mjls.mode_radii([np.eye(2), np.array([[np.nan, 0], [0, 1]])]), r"^A\[2\]: expected finite numbers"),
            (lambda: mjls.mss_stable(A, np.eye(2) * 0.5 + 0.25, tol=1.5), r"^tol: expected a number in \[0, 1\)$"),
        ]
        for i, (call, message) in enumerate(cases):
            with self.subTest(case=i):
                with self.assertRaisesRegex(ValueError, message):
                    call()


class ThreeValuedVerdicts(unittest.TestCase):
    def test_radius_within_rounding_of_one_is_undecided(self):
        P = np.ones((1, 1))
        for r in (1 - 1e-14, 1 + 1e-14):
            with self.subTest(r=r):
                result = mjls.stability([np.diag([r, 0.5])], P)
                for criterion in ("per_mode", "mean_square"):
                    self.assertEqual(result[criterion]["verdict"], "undecided")
                    self.assertFalse(result[criterion]["stable"])
                    self.assertLess(result[criterion]["radius_bound"], 1e-15)
                exact = mjls.stability([np.diag([r, 0.5])], P, tol=0.0)
                self.assertEqual(exact["per_mode"]["verdict"], "stable" if r < 1 else "unstable")
                self.assertEqual(exact["modes"][0]["verdict"], exact["per_mode"]["verdict"])

    def test_bound_is_the_eigenvalue_condition_closed_form(self):
        # A = [a c; 0 d]: kappa(a) = sqrt(1 + (c / (a - d))^2), bound = kappa * 2 eps ||A||_F.
        a, c, d = 0.9, 50.0, 0.5
        A = np.array([[a, c], [0.0, d]])
        expected = np.sqrt(1 + (c / (a - d)) ** 2) * 2 * np.finfo(float).eps * np.linalg.norm(A)
        bound = mjls.stability([A], np.ones((1, 1)))["per_mode"]["radius_bound"]
        self.assertAlmostEqual(bound / expected, 1.0, delta=1e-3)

    def test_jordan_block_at_one_is_unstable(self):
        J = np.array([[1.0, 1.0], [0.0, 1.0]])
        result = mjls.stability([J, J], np.full((2, 2), 0.5))
        for criterion in ("per_mode", "mean_square"):
            self.assertEqual(result[criterion]["verdict"], "unstable")
            self.assertTrue(result[criterion]["jordan_block_at_one"])
        self.assertEqual(mjls.stability([np.eye(2)], np.ones((1, 1)))["per_mode"]["verdict"], "undecided")


def pair_kronecker_radius(P, Psi, A):
    """r_sigma of the pair chain (i, l) -> (j, m) with probability P[i, j] Psi[j, m], x' = A[i][l] x."""
    s = len(A)
    pairs = [(i, l) for i in range(s) for l in range(s)]
    Pt = np.array([[P[i, j] * Psi[j, m] for (j, m) in pairs] for (i, _) in pairs])
    return kronecker_radius([A[i][l] for (i, l) in pairs], Pt)


class Detector(unittest.TestCase):
    def test_pair_radius_equals_the_kronecker_operator(self):
        rng = np.random.default_rng(24)
        for trial in range(20):
            s, n = 2 + trial % 2, 2 + trial % 3
            P = rng.random((s, s)) + 0.05
            P[np.arange(s), (np.arange(s) + 1) % s] += 2.0  # not symmetric
            P /= P.sum(axis=1, keepdims=True)
            Psi = np.eye(s) * 2 + rng.random((s, s))
            Psi /= Psi.sum(axis=1, keepdims=True)
            F = [rng.normal(size=(n, n)) * 0.5 for _ in range(s)]
            B = [rng.normal(size=(n, 1)) for _ in range(s)]
            K = [rng.normal(size=(1, n)) * 0.3 for _ in range(s)]
            A = [[F[i] + B[i] @ K[l] for l in range(s)] for i in range(s)]
            expected = pair_kronecker_radius(P, Psi, A)
            result = mjls.stability(A, P, detector=Psi)
            with self.subTest(trial=trial):
                self.assertLess(abs(result["detector"]["mean_square"]["radius"] - expected), 1e-11 * max(1, expected))
                plain = mjls.stability([A[i][i] for i in range(s)], P)
                self.assertEqual(result["mean_square"], plain["mean_square"])

    def test_same_as_the_cli(self):
        # The scalar i.i.d. case of tests/apps/system_commands_test.cc: a crossing at e* = 0.094 / 0.54.
        P = np.array([[0.4, 0.6], [0.4, 0.6]])
        Psi = np.array([[0.9, 0.1], [0.05, 0.95]])
        f, b, k = [2.0, 0.5], [1.0, 2.0], [-0.5, -0.2]
        A = [[np.array([[f[i] + b[i] * k[l]]]) for l in range(2)] for i in range(2)]
        result = mjls.stability(A, P, detector=Psi)
        with tempfile.TemporaryDirectory() as tmp:
            problem, gains, psi = (os.path.join(tmp, name) for name in ("p.yaml", "g.yaml", "psi.yaml"))
            with open(problem, "w") as out:
                out.write("transition: [[0.4, 0.6], [0.4, 0.6]]\nmodes:\n  - {F: [[2.0]], B: [[1.0]]}\n"
                          "  - {F: [[0.5]], B: [[2.0]]}\n")
            with open(gains, "w") as out:
                out.write("gains: [[-0.5], [-0.2]]\n")
            with open(psi, "w") as out:
                out.write("detector: [[0.9, 0.1], [0.05, 0.95]]\n")
            code, cli, stderr = run_cli("stability", problem, "--gains", gains, "--detector", psi)
        self.assertEqual(code, 0, stderr)
        del cli["detector"]["file"]
        self.assertEqual(plain(result["detector"]), cli["detector"])
        self.assertLess(result["detector"]["tolerance"]["error_rate"], 0.094 / 0.54)

    def test_bad_detector(self):
        A = [[np.eye(1) * 0.5, np.eye(1) * 0.6], [np.eye(1) * 0.1, np.eye(1) * 0.2]]
        P = np.full((2, 2), 0.5)
        cases = [
            (lambda: mjls.stability(A, P, detector=[[0.9, 0.1], [0.2, 0.7]]),
             r"^detector: row 2 sums to 0.9, expected 1"),
            (lambda: mjls.stability(A, P, detector=np.eye(3)), r"^detector: expected 2x2"),
            (lambda: mjls.stability([np.eye(1), np.eye(1)], P, detector=np.eye(2)),
             r"^A\[1\]: expected a non-empty list"),
            (lambda: mjls.stability([A[0], A[1][:1]], P, detector=np.eye(2)), r"^A\[2\]: with detector, expected 2"),
        ]
        for i, (call, message) in enumerate(cases):
            with self.subTest(case=i):
                with self.assertRaisesRegex(ValueError, message):
                    call()


class SecondMomentBound(unittest.TestCase):
    """The CLI's bound on s*n^2 (mjls stability; core::CheckSecondMomentSize), with its message.

    Without it, mss_radius of 2 modes of 23 states returned a number after the operator's
    eigenvalues, and n = 120 took more than 120 s and 3.3 GB."""

    def test_mss_radius_mss_stable_and_stability_refuse_what_the_cli_refuses(self):
        P = np.array([[0.6, 0.4], [0.4, 0.6]])
        big = [0.5 * np.eye(23), 0.5 * np.eye(23)]
        message = (r"^A: 2 modes of 23 states give a second-moment operator of size s\*n\^2 = 1058, "
                   r"more than the limit of mjls, 1024")
        for name, call in [("mss_radius", lambda: mjls.mss_radius(big, P)),
                           ("mss_stable", lambda: mjls.mss_stable(big, P)),
                           ("stability", lambda: mjls.stability(big, P))]:
            with self.subTest(function=name):
                with self.assertRaisesRegex(ValueError, message):
                    call()
        # With a detector, the pair chain has s^2 = 4 modes: 4 * 17^2 = 1156 > 1024.
        cross = [[0.5 * np.eye(17), 0.5 * np.eye(17)], [0.5 * np.eye(17), 0.5 * np.eye(17)]]
        with self.assertRaisesRegex(ValueError, r"detector: 4 pair modes \(i, l\) of 17 states give a "
                                                r"second-moment operator of size s\*n\^2 = 1156"):
            mjls.stability(cross, P, detector=[[0.9, 0.1], [0.1, 0.9]])
        # At the bound (2 modes of 22 states: 968), a radius.
        self.assertAlmostEqual(mjls.mss_radius([0.5 * np.eye(22), 0.5 * np.eye(22)], P), 0.25, places=12)


if __name__ == "__main__":
    unittest.main()
