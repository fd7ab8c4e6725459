"""The NumPy peer on the very plants mjls studies: each test's radius and each verdict.

benchmarks/peers/study_numpy.py is written independently of mjls: its own zero-order
hold (Pade 13 with scaling and squaring, Higham 2005), its own closed loop (eqs. 16-18)
and second-moment operator (on symmetric matrices, s n(n+1)/2 unknowns, where mjls
uses n^2), and LAPACK's eigenvalues. Drawing its own humans, it could only be
compared with mjls in fractions within sampling error (issue 29: 6 of 8 fractions fixed
by structure, the other two within 0.0035 against +-0.03). Here it is given the humans
mjls drew (tests/python/study_humans.cc prints hri::StudyScenario's own draws) and
the gains mjls studied, and must give every test's per-mode radius max_i r(A_i) and
mean-square radius r(T) within the tolerance stated below, and every verdict (per-mode
r <= 1 + tol, mean-square r < 1 - tol) the same: the count of stable tests at each grid
point equal (a test whose radius lies within twice that tolerance of the threshold may
count either way; at most 2 % of the tests).

The cases are not saturated: K_v starts above 0 (the K_v = 0 column is marginal by
structure, an eigenvalue at 1 for every plant), and the test asserts that under each
criterion a grid point holds stable and unstable tests alike and the stable fraction is
within (0.05, 0.95). Seen failing: a dropped motor-damping term rn K_s C_m / M in the
SRPAR input matrix (hri/src/srpar.cc) fails all three cases.
"""

import json
import os
import subprocess
import sys
import unittest

import numpy as np
import yaml

import mjls
from mjls_test_support import source

sys.path.insert(0, source("benchmarks", "peers"))
import study_numpy  # noqa: E402

SCENARIO = source("scenarios", "srpar_paper.yaml")
PLANTS = 60

# Radii of the same matrices by two discretizations and two eigen-solvers: how far
# apart may they be? mjls states an error bound with every radius (radius_bound of
# mjls.stability: to first order kappa n eps ||M||_F from the condition number kappa of
# each eigenvalue of the balanced matrix, Wilkinson); it is taken here on the peer's own
# matrices, and the radii must agree within BOUND_FACTOR times it plus RELATIVE_FLOOR r.
# The two discretizations (mjls's ZOH, the peer's Pade 13) differ in the last bits of
# entries spanning ten decades; most radii agree to 1e-10 (median 4e-11 to 6e-13). Near
# a coalescing pair of eigenvalues the first-order bound underestimates: radii differ by
# up to 2.6e-6 where the bound is 1.4e-6 (the factor 10 covers it), and by 6e-8 where it
# is 2.5e-9 (the floor, 1e-7, covers that: the largest such difference measured). A
# dropped plant term moves radii by 2.6e-4 to 4e-2 in these cases.
BOUND_FACTOR = 10.0
RELATIVE_FLOOR = 1e-7


def study_humans(plants):
    out = subprocess.run([os.environ["MJLS_STUDY_HUMANS"], SCENARIO, str(plants)], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)


def peer_radii(sc, humans, gains, K_v, B_v, reference_gain):
    """Per-test radii (plants, points) of the NumPy peer: point = iK * nB + iB, as mjls."""
    robot = {k: float(v) for k, v in sc["robot"].items()}
    Ts = float(sc["sample_time"])
    P = np.asarray(sc["transition"], dtype=float)
    F, B = study_numpy.discrete_plants(robot, np.asarray(humans, dtype=float), Ts)
    C2, D2 = study_numpy.output_maps(robot)
    K = np.asarray(gains, dtype=float).reshape(len(gains), 4)
    A1 = F + B[..., :, None] * K[None, :, None, :]
    Z = C2[None, :, :] + D2[None, :, None] * K[:, None, :]
    Br = np.array([0.0, 0.0, 0.0, Ts])
    Gw = reference_gain * Br[None, :, None] * Z[:, 0, None, :]
    Gp = reference_gain * Br[None, :, None] * Z[:, 1, None, :]
    KV, BV = np.meshgrid(K_v, B_v, indexing="ij")
    KV, BV = KV.ravel(), BV.ravel()
    A = (A1[:, None] - BV[None, :, None, None, None] * Gw[None, None]
         - KV[None, :, None, None, None] * Gp[None, None])         # (plants, points, S, 4, 4)
    plants, points, S = A.shape[:3]
    flat = A.reshape(plants * points, S, 4, 4)
    per_mode = study_numpy.radius(flat.reshape(-1, 4, 4)).reshape(plants * points, S).max(axis=1)
    mss = study_numpy.radius(study_numpy.SecondMoment(4, P)(flat))
    # mjls's error bound of each radius, on the peer's matrices.
    verdicts = [mjls.stability(list(loop), P) for loop in flat]
    per_mode_bound = np.array([v["per_mode"]["radius_bound"] for v in verdicts])
    mss_bound = np.array([v["mean_square"]["radius_bound"] for v in verdicts])
    shape = (plants, points)
    return (per_mode.reshape(shape), per_mode_bound.reshape(shape)), (mss.reshape(shape), mss_bound.reshape(shape))


class NumpyPeerOnTheSamePlants(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(SCENARIO) as f:
            cls.sc = yaml.safe_load(f)
        cls.drawn = study_humans(PLANTS)

    def compare(self, name, K_v, B_v, grid, gains=None, controller=None):
        sc = dict(self.sc, robustness=dict(self.sc["robustness"], K_v=list(K_v), B_v=list(B_v), grid=list(grid)))
        res = mjls.analyze(yaml.safe_dump(sc), controller=controller, gains=gains, plants=PLANTS, radii=True,
                           threads=2)
        study, arrays = res["study"], res["arrays"]
        K_v, B_v = np.asarray(arrays["K_v"]), np.asarray(arrays["B_v"])
        self.assertGreater(K_v.min(), 0.0, "the structural K_v = 0 column is excluded")
        points = K_v.size * B_v.size
        ours_pm = np.asarray(arrays["per_mode_radius"]).reshape(PLANTS, points)  # test = plant * points + point
        ours_ms = np.asarray(arrays["mss_radius"]).reshape(PLANTS, points)
        gain_rows = np.asarray(res["gains"], dtype=float)  # the gains studied, u = K x
        reference_gain = 1.0 if res["reference"] == "torque" else 1.0 / float(self.sc["robot"]["jacobian"])
        (peer_pm, bound_pm), (peer_ms, bound_ms) = peer_radii(self.sc, self.drawn["humans"], gain_rows, K_v, B_v,
                                                              reference_gain)
        allowed = {}
        for criterion, ours, peer, bound in (("per-mode", ours_pm, peer_pm, bound_pm),
                                             ("mean-square", ours_ms, peer_ms, bound_ms)):
            allowed[criterion] = BOUND_FACTOR * bound + RELATIVE_FLOOR * peer
            excess = np.abs(ours - peer) / allowed[criterion]
            worst = np.unravel_index(np.argmax(excess), excess.shape)
            self.assertLessEqual(excess.max(), 1.0, f"{name}: {criterion} radius of plant {worst[0]}, point "
                                 f"{worst[1]}: mjls {ours[worst]!r}, numpy {peer[worst]!r}, allowed "
                                 f"{allowed[criterion][worst]:.3g}")

        tol = float(study["tolerance"])
        ours_count = {"per-mode": np.rint(np.asarray(arrays["per_mode_stable_fraction"]) * PLANTS).astype(int),
                      "mean-square": np.rint(np.asarray(arrays["mss_stable_fraction"]) * PLANTS).astype(int)}
        peer_count = {}
        for criterion, peer, stable in (("per-mode", peer_pm, peer_pm <= 1.0 + tol),
                                        ("mean-square", peer_ms, peer_ms < 1.0 - tol)):
            # A test whose radius is within twice its allowance of the threshold has no
            # verdict both sides must share (mjls calls some of them undecided): such a
            # test may count either way; every other verdict must be the same.
            threshold = 1.0 + tol if criterion == "per-mode" else 1.0 - tol
            open_ = np.abs(peer - threshold) <= 2 * allowed[criterion]
            self.assertLessEqual(open_.mean(), 0.02, f"{name}: {criterion}: too many tests at the threshold")
            lo = (stable & ~open_).sum(axis=0).reshape(K_v.size, B_v.size)
            hi = lo + open_.sum(axis=0).reshape(K_v.size, B_v.size)
            ours = ours_count[criterion]
            self.assertTrue(((lo <= ours) & (ours <= hi)).all(),
                            f"{name}: {criterion} stable tests per point: mjls {ours.tolist()}, numpy "
                            f"{lo.tolist()} (+ up to {(hi - lo).tolist()} at the threshold)")
            peer_count[criterion] = lo
        # Not saturated: under each criterion, grid points where some plants are stable and others
        # not, and a stable fraction far from 0 and 1.
        for criterion, count in peer_count.items():
            mixed = ((count > 0) & (count < PLANTS)).sum()
            self.assertGreaterEqual(mixed, 1, f"{name}: {criterion} verdicts saturated")
            self.assertTrue(0.05 < count.sum() / count.size / PLANTS < 0.95, f"{name}: {criterion} fraction")
        return res

    # The scenario's LQR design with damping from 10 to 13.4 N m s/rad: the per-mode
    # boundary near B_v = 11.5, the mean-square one across the whole B_v range.
    def test_lqr_design_across_the_damping_boundary(self):
        self.compare("lqr, B_v 10..13.4", (5.0, 100.0), (10.0, 13.4), (4, 8), controller="lqr")

    # Without damping (B_v = 0): the per-mode boundary near K_v = 60, the mean-square one near 90.
    def test_lqr_design_across_the_stiffness_boundary(self):
        self.compare("lqr, B_v 0", (55.0, 95.0), (0.0, 1.0), (9, 1), controller="lqr")

    # The published gains of Table 3 (read by mjls) on this robot: both boundaries in B_v 20..40.
    def test_published_lqr_gains(self):
        self.compare("paper-lqr", (5.0, 100.0), (20.0, 40.0), (3, 5), gains="paper-lqr")


if __name__ == "__main__":
    unittest.main()
