"""mjls.dlqr and mjls.dare against SciPy's solve_discrete_are, with MATLAB's and python-control's
semantics: u = -K x, K = (R + B'XB)^-1 (B'XA + N'), E = eig(A - B K). mjls's own gains are
u = K x, so mjls.dlqr's K is -K of mjls.design on the same system."""

import unittest

import numpy as np
import scipy.linalg

import mjls


def random_system(rng, n, m):
    A = rng.normal(size=(n, n)) * 1.2 / np.sqrt(n)  # often unstable
    B = rng.normal(size=(n, m))
    L = rng.normal(size=(n, n))
    Q = L @ L.T + 0.1 * np.eye(n)
    M = rng.normal(size=(m, m))
    R = M @ M.T + 0.5 * np.eye(m)
    return A, B, Q, R


class Dlqr(unittest.TestCase):
    def test_equals_scipy_on_random_systems(self):
        rng = np.random.default_rng(20261223)
        for trial in range(30):
            n, m = 2 + trial % 4, 1 + trial % 3
            A, B, Q, R = random_system(rng, n, m)
            N = 0.1 * rng.normal(size=(n, m)) if trial % 2 else None
            with self.subTest(trial=trial, n=n, m=m, cross=N is not None):
                X = scipy.linalg.solve_discrete_are(A, B, Q, R, s=N)
                G = np.linalg.solve(R + B.T @ X @ B, B.T @ X @ A + (0 if N is None else N.T))
                K, S, E = mjls.dlqr(A, B, Q, R, N)
                scale = np.linalg.norm(X)
                np.testing.assert_allclose(S, X, rtol=0, atol=1e-9 * scale)
                np.testing.assert_allclose(K, G, rtol=0, atol=1e-9 * max(1.0, np.linalg.norm(G)))
                self.assertTrue(np.all(np.abs(E) < 1.0))
                np.testing.assert_allclose(np.sort_complex(E), np.sort_complex(np.linalg.eigvals(A - B @ G)),
                                           atol=1e-9)
                X2, L2, G2 = mjls.dare(A, B, Q, R, N)
                np.testing.assert_array_equal(X2, S)
                np.testing.assert_array_equal(G2, K)

    def test_sign_is_minus_the_mjls_gain(self):
        A = np.array([[1.1, 0.3], [0.0, 0.95]])
        B = np.array([[0.0], [1.0]])
        K, _, _ = mjls.dlqr(A, B, np.eye(2), [[0.3]])
        design = mjls.design({"transition": [[1.0]], "modes": [{"F": A, "B": B}], "Q": np.eye(2), "R": 0.3,
                              "terminal": 0.0}, steady_state=True)
        np.testing.assert_allclose(K, -design["modes"][0]["K"], rtol=1e-10)

    def test_bad_input_and_no_stabilizing_solution(self):
        with self.assertRaisesRegex(ValueError, r"^B: expected 2 rows \(as A\)"):
            mjls.dlqr(np.eye(2), np.ones((3, 1)), np.eye(2), [[1.0]])
        with self.assertRaisesRegex(ValueError, r"^A: expected a square matrix"):
            mjls.dare(np.ones((2, 3)), np.ones((2, 1)), np.eye(2), [[1.0]])
        # An unstable mode the input cannot reach: no stabilizing solution (PBH names it).
        with self.assertRaises(mjls.NumericalError) as caught:
            mjls.dlqr(np.diag([1.5, 0.5]), np.array([[0.0], [1.0]]), np.eye(2), [[1.0]])
        self.assertIn("1.5", str(caught.exception))


if __name__ == "__main__":
    unittest.main()
