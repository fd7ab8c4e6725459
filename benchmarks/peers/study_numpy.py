#!/usr/bin/python3
"""Vectorized NumPy peer of `mjls analyze` (variable impedance, both criteria).

Reads a spec written by spec.py (scenario constants + mjls's own gains) and runs
the same study as hri::RunRobustnessStudy, independently:
  1. perturbed human plants, eq. (23): per plant and mode, J_h, C_h, K_h drawn
     from N(nominal, (rel * nominal)^2), redrawn until J_h > 0, C_h >= 0, K_h >= 0
     (NumPy's own RNG: fractions agree with mjls within sampling error only);
  2. the SRPAR + human plant (eqs. 20-22), discretized here with a zero-order
     hold (matrix exponential of the augmented matrix; batched Pade-13 with
     scaling and squaring, Higham 2005), augmented with the force integrator;
  3. the impedance closed loop (eqs. 16-18) for every K_v x B_v grid point,
     A_i = F_i + B_i K_i + c B_r [-B_v -K_v] (C2 + D2 K_i);
  4. per-mode criterion max_i r(A_i) <= 1 + tol (paper eq. 19) and mean-square
     stability r(T) < 1 - tol, T the second-moment operator
     (T X)_j = sum_i p_ij A_i X_i A_i^T restricted to symmetric matrices
     (s * n(n+1)/2 = 20 unknowns; the same spectral radius as the n^2 form).
Radii come from batched numpy.linalg.eigvals over stacks of matrices.

--gains paper-lqr|paper-rr reads Table 3 or 5 from reference/paper_results.yaml
itself, and --gains FILE a JSON/YAML file {"gains": [[K1, K2, K3, K_int], ...]}
(or the JSON of `mjls design`, "modes": [{"K": [[...]]}]), instead of the spec's gains.

Prints a human summary and (with --json) writes fractions, per-plant fraction
variances (for the agreement rule of run.sh), tests, seconds, tests/s.
"""
import argparse
import json
import os
import sys
import time

import numpy as np

# Pade-13 coefficients and theta_13 of Higham (2005), "The scaling and squaring
# method for the matrix exponential revisited".
_B13 = np.array([64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
                 129060195264000.0, 10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0,
                 40840800.0, 960960.0, 16380.0, 182.0, 1.0])
_THETA13 = 5.371920351148152


def expm(M):
    """exp of every matrix in the stack M (..., n, n): Pade 13, scaling and squaring."""
    M = np.asarray(M, dtype=float)
    n = M.shape[-1]
    flat = M.reshape(-1, n, n)
    norms = np.abs(flat).sum(axis=-2).max(axis=-1)  # 1-norms
    s = np.maximum(0, np.ceil(np.log2(np.maximum(norms, 1e-300) / _THETA13))).astype(int)
    out = np.empty_like(flat)
    eye = np.eye(n)
    b = _B13
    for sv in np.unique(s):
        idx = np.nonzero(s == sv)[0]
        A = flat[idx] / 2.0 ** sv
        A2 = A @ A
        A4 = A2 @ A2
        A6 = A4 @ A2
        U = A @ (A6 @ (b[13] * A6 + b[11] * A4 + b[9] * A2) + b[7] * A6 + b[5] * A4 + b[3] * A2 + b[1] * eye)
        V = A6 @ (b[12] * A6 + b[10] * A4 + b[8] * A2) + b[6] * A6 + b[4] * A4 + b[2] * A2 + b[0] * eye
        R = np.linalg.solve(V - U, V + U)
        for _ in range(sv):
            R = R @ R
        out[idx] = R
    return out.reshape(M.shape)


def perturbed_humans(nominal, rel, plants, rng):
    """eq. (23): (plants, modes, 3) array of [J_h, C_h, K_h], truncated as mjls does."""
    nominal = np.asarray(nominal, dtype=float)            # (S, 3)
    sigma = np.abs(np.asarray(rel)[None, :] * nominal)     # (S, 3)
    h = nominal + sigma * rng.standard_normal((plants,) + nominal.shape)
    # J_h must stay > 0, C_h and K_h >= 0: redraw the (rare) offenders.
    while True:
        bad = np.zeros(h.shape, dtype=bool)
        bad[..., 0] = h[..., 0] <= 0.0
        bad[..., 1:] = h[..., 1:] < 0.0
        bad &= sigma[None, :, :] > 0.0
        if not bad.any():
            return h
        redraw = nominal + sigma * rng.standard_normal(h.shape)
        h = np.where(bad, redraw, h)


def discrete_plants(robot, humans, Ts):
    """ZOH-discretized augmented SRPAR + human plants: F (..., 4, 4), B (..., 4)."""
    J_h, C_h, K_h = humans[..., 0], humans[..., 1], humans[..., 2]
    J_l = robot["J_plat"] + J_h
    C_l = robot["C_plat"] + C_h
    K_l = K_h
    Ks, J = robot["K_s"], robot["jacobian"]
    M = robot["rho"] ** 2 * (robot["J_p"] + robot["N_p"] ** 2 * robot["J_m"])
    Bm = robot["rho"] ** 2 * (robot["C_p"] + robot["N_p"] ** 2 * robot["C_m"])
    rn = robot["rho"] * robot["N_p"]
    shape = J_h.shape
    # exp([A B; 0 0] T_s) = [e^{A T_s}, int_0^{T_s} e^{A t} dt B; 0, 1]
    aug = np.zeros(shape + (4, 4))
    aug[..., 0, 0] = -C_l / J_l
    aug[..., 0, 1] = -Ks / M - (K_l + Ks * J * J) / J_l
    aug[..., 1, 0] = 1.0
    aug[..., 2, 0] = -1.0 / (Ks * J)
    aug[..., 0, 3] = Ks / rn * (C_l / J_l - Bm / M) + rn * Ks * robot["C_m"] / M
    aug[..., 2, 3] = 1.0 / (rn * J)
    E = expm(aug * Ts)
    F = np.zeros(shape + (4, 4))
    F[..., :3, :3] = E[..., :3, :3]
    F[..., 3, 1] = -Ts        # x_int integrates r - F_s: C_a T_s, C_a = [0 -1 0]
    F[..., 3, 3] = 1.0
    B = np.zeros(shape + (4,))
    B[..., :3] = E[..., :3, 3]
    return F, B


def output_maps(robot):
    """C2 (2, 4) and D2 (2,) of z = [omega_l; phi_l] = C2 x + D2 omega_m (robot only)."""
    Ks, J = robot["K_s"], robot["jacobian"]
    rn = robot["rho"] * robot["N_p"]
    C2 = np.array([[-1.0 / (Ks * J), 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]])
    D2 = np.array([1.0 / (rn * J), 0.0])
    return C2, D2


def linspace(lo, hi, n):
    """As hri::Linspace: inclusive, exact end point, n = 1 gives lo."""
    if n == 1:
        return np.array([lo])
    v = lo + (hi - lo) * np.arange(n) / (n - 1)
    v[-1] = hi
    return v


class SecondMoment:
    """T (N, s*d, s*d), d = n(n+1)/2, from A (N, s, n, n): (T X)_j = sum_i p_ij A_i X_i A_i^T.

    Column (i, ab) holds the coordinates Y(r, c), r <= c, of A_i E_ab A_i^T with
    E_ab = e_a e_b^T + e_b e_a^T (a < b) or e_a e_a^T: Y(r, c) = A(r,a) A(c,b) + A(r,b) A(c,a)
    (a < b), A(r,a) A(c,a) (a = b). Block (j, i) is p_ij times that (as
    core::SymmetricSecondMomentOperator). The gathers are precomputed flat indices.
    """

    def __init__(self, n, P):
        self.n, self.P = n, np.asarray(P, dtype=float)
        r, c = np.triu_indices(n)           # rows (r, c) and columns (a, b) share this order
        self.d = d = r.size
        R, C = np.repeat(r, d), np.repeat(c, d)
        a, b = np.tile(r, d), np.tile(c, d)
        self.i1, self.i2 = R * n + a, C * n + b
        self.i3, self.i4 = R * n + b, C * n + a
        self.off = (a != b).astype(float)

    def __call__(self, A):
        N, s = A.shape[:2]
        d = self.d
        Af = A.reshape(N, s, self.n * self.n)
        Y = (Af[..., self.i1] * Af[..., self.i2] + self.off * (Af[..., self.i3] * Af[..., self.i4]))
        Y = Y.reshape(N, s, d, d)
        T = np.empty((N, s, d, s, d))
        for i in range(s):
            for j in range(s):
                np.multiply(Y[:, i], self.P[i, j], out=T[:, j, :, i, :])
        return T.reshape(N, s * d, s * d)


def radius(M):
    """Spectral radii of a stack of square matrices; non-finite input gives inf."""
    out = np.full(M.shape[0], np.inf)
    ok = np.isfinite(M).all(axis=(-2, -1))
    if ok.any():
        out[ok] = np.abs(np.linalg.eigvals(M[ok])).max(axis=-1)
    return out


def blas_info():
    """Which BLAS/LAPACK NumPy runs (threadpoolctl if present, else the mapped libraries)."""
    info = {}
    try:
        import threadpoolctl  # noqa: F401
        info["threadpoolctl"] = [
            {k: d.get(k) for k in ("internal_api", "version", "architecture", "num_threads", "filepath")}
            for d in threadpoolctl.threadpool_info()]
    except ImportError:
        info["threadpoolctl"] = None
    libs = set()
    try:
        with open("/proc/self/maps") as f:
            for line in f:
                p = line.split()[-1]
                base = os.path.basename(p)
                if any(k in base for k in ("blas", "lapack", "mkl", "blis")):
                    libs.add(os.path.realpath(p))
    except OSError:
        pass
    info["libraries"] = sorted(libs)
    info["env"] = {k: os.environ.get(k) for k in
                   ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE")}
    return info


REFERENCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "reference", "paper_results.yaml")


def load_gains(source):
    """(modes, 4) gains: paper-lqr / paper-rr (Tables 3, 5), or a JSON/YAML file."""
    import yaml  # JSON is YAML
    if source in ("paper-lqr", "paper-rr"):
        with open(REFERENCE) as f:
            paper = yaml.safe_load(f)
        return np.asarray(paper["lqr_gains" if source == "paper-lqr" else "rr_gains"], dtype=float)
    with open(source) as f:
        doc = yaml.safe_load(f)
    if "gains" in doc:
        rows = doc["gains"]
    else:
        rows = [np.asarray(m["K"], dtype=float).ravel() for m in doc["modes"]]
    return np.asarray(rows, dtype=float).reshape(len(rows), -1)


def run(spec, plants, seed, chunk):
    Ts = spec["sample_time"]
    robot = spec["robot"]
    P = np.asarray(spec["transition"], dtype=float)
    K = np.asarray(spec["gains"], dtype=float)              # (S, 4)
    S = K.shape[0]
    tol = spec["tolerance"]
    c = spec["reference_gain"]
    kv = linspace(spec["K_v"][0], spec["K_v"][1], spec["grid"][0])
    bv = linspace(spec["B_v"][0], spec["B_v"][1], spec["grid"][1])
    KV, BV = np.meshgrid(kv, bv, indexing="ij")              # point = iK * nB + iB, as mjls
    KV, BV = KV.ravel(), BV.ravel()
    G = KV.size

    t0 = time.perf_counter()
    rng = np.random.default_rng(seed)
    humans = perturbed_humans(spec["human_modes"], spec["relative_std"], plants, rng)   # (plants, S, 3)
    F, B = discrete_plants(robot, humans, Ts)                                          # (plants, S, 4, 4), (plants, S, 4)
    C2, D2 = output_maps(robot)
    A1 = F + B[..., :, None] * K[None, :, None, :]                                     # F + B K
    Z = C2[None, :, :] + D2[None, :, None] * K[:, None, :]                             # (S, 2, 4) rows omega_l, phi_l
    Br = np.array([0.0, 0.0, 0.0, Ts])
    Gw = c * Br[None, :, None] * Z[:, 0, None, :]                                      # (S, 4, 4)
    Gp = c * Br[None, :, None] * Z[:, 1, None, :]

    second_moment = SecondMoment(4, P)
    pm = np.empty((plants, G))
    ms = np.empty((plants, G))
    for p0 in range(0, plants, chunk):
        p1 = min(plants, p0 + chunk)
        # A[p, g, i] = A1[p, i] - B_v[g] Gw[i] - K_v[g] Gp[i]
        A = (A1[p0:p1, None] - BV[None, :, None, None, None] * Gw[None, None]
             - KV[None, :, None, None, None] * Gp[None, None])                          # (np, G, S, 4, 4)
        n = (p1 - p0) * G
        A = A.reshape(n, S, 4, 4)
        pm[p0:p1] = radius(A.reshape(n * S, 4, 4)).reshape(n, S).max(axis=1).reshape(p1 - p0, G)
        ms[p0:p1] = radius(second_moment(A)).reshape(p1 - p0, G)
    seconds = time.perf_counter() - t0

    stable_pm = pm <= 1.0 + tol
    stable_ms = ms < 1.0 - tol
    tests = plants * G
    per_plant_pm = stable_pm.mean(axis=1)
    per_plant_ms = stable_ms.mean(axis=1)
    return {
        "implementation": "numpy",
        "plants": plants,
        "grid": spec["grid"],
        "tests": tests,
        "seconds": seconds,
        "tests_per_second": tests / seconds,
        "per_mode_stable_fraction": float(stable_pm.mean()),
        "mss_stable_fraction": float(stable_ms.mean()),
        # Var over plants of the plant's stable fraction (over the grid): the
        # variance of the study fraction is this / plants (plants are i.i.d.,
        # grid points of one plant are not).
        "per_mode_per_plant_variance": float(per_plant_pm.var(ddof=1)) if plants > 1 else None,
        "mss_per_plant_variance": float(per_plant_ms.var(ddof=1)) if plants > 1 else None,
        "per_mode_only": int((stable_pm & ~stable_ms).sum()),
        "mss_only": int((stable_ms & ~stable_pm).sum()),
        "worst_per_mode_radius": float(pm.max()),
        "worst_mss_radius": float(ms.max()),
        "grid_worst_per_mode_radius": pm.max(axis=0).tolist(),
        "grid_worst_mss_radius": ms.max(axis=0).tolist(),
        "numpy": np.__version__,
        "blas": blas_info(),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("spec", help="spec JSON written by spec.py")
    ap.add_argument("--plants", type=int, default=0, help="perturbed plants (default: the spec's)")
    ap.add_argument("--seed", type=int, default=None, help="NumPy RNG seed (default: the spec's seed)")
    ap.add_argument("--chunk", type=int, default=32, help="plants per vectorized batch (memory vs overhead)")
    ap.add_argument("--json", help="write the result as JSON")
    ap.add_argument("--gains", help="paper-lqr, paper-rr or a gains file, instead of the spec's gains")
    args = ap.parse_args()
    with open(args.spec) as f:
        spec = json.load(f)
    if args.gains:
        spec["gains"] = load_gains(args.gains).tolist()
        if len(spec["gains"]) != len(spec["human_modes"]) or any(len(k) != 4 for k in spec["gains"]):
            raise SystemExit("study_numpy.py: --gains: expected one [K1, K2, K3, K_int] per mode")
    plants = args.plants if args.plants > 0 else spec["plants"]
    seed = spec["seed"] if args.seed is None else args.seed
    res = run(spec, plants, seed, max(1, args.chunk))
    print(f"numpy {res['numpy']}: {res['plants']} plants x {spec['grid'][0] * spec['grid'][1]} grid points = "
          f"{res['tests']} tests ({res['seconds']:.3f} s, {res['tests_per_second']:.0f} tests/s)")
    print(f"  stable (per-mode, max r(A_i) <= 1 + {spec['tolerance']:g}): {100 * res['per_mode_stable_fraction']:.4f} %,"
          f" worst radius {res['worst_per_mode_radius']:.10g}")
    print(f"  stable (mean-square, r(T) < 1 - {spec['tolerance']:g}): {100 * res['mss_stable_fraction']:.4f} %,"
          f" worst radius {res['worst_mss_radius']:.10g}")
    print(f"  per-mode stable but not MSS: {res['per_mode_only']} tests; MSS but not per-mode stable: "
          f"{res['mss_only']} tests")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(res, f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    sys.exit(main())
