#!/usr/bin/python3
"""Medians, agreement checks and the table of run.sh.

Inputs (all written by run.sh into one work directory):
  mjls_<k>.json, numpy_<k>.json, octave_<k>.json   repetition k of each implementation
  wall_<impl>_<k>                                   wall-clock seconds of that process
  exact_mjls.json, exact_numpy.json, exact_octave.json   the zero-spread runs (optional)

Agreement rule (fractions, both criteria). A study fraction is the mean over
N i.i.d. plants of f_p, plant p's stable fraction over the G grid points. The
grid points of one plant are correlated (a stable plant tends to be stable at
neighbouring K_v, B_v), so the variance of the study fraction is NOT
p(1-p)/(N G) but Var(f_p)/N exactly. Two implementations with independent RNGs
and N1, N2 plants: Var(delta) = Var(f_p) (1/N1 + 1/N2). Var(f_p) is estimated
by the peers' pooled sample variance of their per-plant fractions (weights
N_k - 1; mjls does not export per-plant results; under agreement all sample
the same distribution, and pooling keeps a small peer sample, e.g. Octave's,
from a degenerate zero variance). The
check is |delta| <= 4 * SE; four standard errors keep the false-alarm rate of the
four checks (2 peers x 2 criteria) below ~3e-4. The conservative bound that
needs no variance, Var(f_p) <= p(1-p) (equality when every plant is stable on
all or none of the grid), is printed alongside.

Exactness check (zero spread: every plant is the nominal one): each peer's
worst radius per grid point must equal mjls's to 1e-8 relative, for both
criteria. This checks the discretization, the closed loop and the operator
without sampling error.
"""
import glob
import json
import math
import os
import statistics
import sys

Z = 4.0
EXACT_RTOL = 1e-8


def load(path):
    with open(path) as f:
        return json.load(f)


def mjls_summary(d):
    s = d["study"]
    return {"plants": s["plants"], "tests": s["tests"], "seconds": d["seconds"],
            "per_mode": s["per_mode_stable_fraction"], "mss": s["mss_stable_fraction"],
            # --fractions-only (the verdict path) writes no radii.
            "grid_pm": [g.get("worst_per_mode_radius") for g in s["grid_points"]],
            "grid_ms": [g.get("worst_mss_radius") for g in s["grid_points"]]}


def peer_summary(d):
    return {"plants": d["plants"], "tests": d["tests"], "seconds": d["seconds"],
            "per_mode": d["per_mode_stable_fraction"], "mss": d["mss_stable_fraction"],
            "var_per_mode": d["per_mode_per_plant_variance"], "var_mss": d["mss_per_plant_variance"],
            "grid_pm": d.get("grid_worst_per_mode_radius"), "grid_ms": d.get("grid_worst_mss_radius"),
            "raw": d}


def runs(work, impl):
    files = sorted(glob.glob(os.path.join(work, f"{impl}_[0-9]*.json")))
    out = []
    for f in files:
        k = os.path.basename(f)[len(impl) + 1:-5]
        d = load(f)
        s = mjls_summary(d) if impl == "mjls" else peer_summary(d)
        wall = os.path.join(work, f"wall_{impl}_{k}")
        s["wall"] = float(open(wall).read()) if os.path.exists(wall) else float("nan")
        out.append(s)
    return out


def main():
    work = sys.argv[1]
    impls = ["mjls", "numpy", "octave"]
    all_runs = {i: runs(work, i) for i in impls}
    all_runs = {i: r for i, r in all_runs.items() if r}
    if "mjls" not in all_runs:
        raise SystemExit("compare.py: no mjls runs in " + work)
    ok = True

    # Fractions are the same in every repetition of one implementation (fixed seeds).
    ref = all_runs["mjls"][0]
    print("Fractions (stable tests / tests):")
    print(f"  {'implementation':<15} {'plants':>7} {'per-mode':>10} {'mean-square':>12}")
    for impl, r in all_runs.items():
        print(f"  {impl:<15} {r[0]['plants']:>7} {100 * r[0]['per_mode']:>9.4f}% {100 * r[0]['mss']:>11.4f}%")
    print()
    peers = [r[0] for impl, r in all_runs.items() if impl != "mjls"]
    pooled = {}
    for var in ("var_per_mode", "var_mss"):
        num = sum((p["plants"] - 1) * p[var] for p in peers if p[var] is not None)
        den = sum(p["plants"] - 1 for p in peers if p[var] is not None)
        pooled[var] = num / den if den > 0 else float("nan")
    print(f"Agreement with mjls: |delta| <= {Z:g} SE, SE = sqrt(Var(f_p) (1/N_mjls + 1/N_peer)), Var(f_p) = the")
    print(f"  peers' pooled sample variance of per-plant stable fractions: per-mode {pooled['var_per_mode']:.5f},"
          f" mean-square {pooled['var_mss']:.5f} (README):")
    for impl, r in all_runs.items():
        if impl == "mjls":
            continue
        s = r[0]
        for crit, key, var in (("per-mode", "per_mode", "var_per_mode"), ("mean-square", "mss", "var_mss")):
            delta = s[key] - ref[key]
            v = pooled[var]
            inv = 1.0 / ref["plants"] + 1.0 / s["plants"]
            se = math.sqrt(v * inv)
            p = 0.5 * (s[key] + ref[key])
            se_cons = math.sqrt(p * (1 - p) * inv)
            passed = abs(delta) <= Z * se + 1e-12
            ok &= passed
            zs = delta / se if se > 0 else (0.0 if delta == 0 else float("inf"))
            print(f"  {impl:<7} {crit:<12} delta {100 * delta:+8.4f} pp, SE {100 * se:.4f} pp, z {zs:+6.2f}"
                  f"  -> {'agrees' if passed else 'DISAGREES'}"
                  f"  (conservative SE sqrt(p(1-p)(1/N1+1/N2)) = {100 * se_cons:.4f} pp)")
    print()

    exact = os.path.join(work, "exact_mjls.json")
    if os.path.exists(exact):
        m = mjls_summary(load(exact))
        print(f"Exactness (zero spread, nominal plant on every grid point): worst radius per grid point vs mjls,"
              f" tolerance {EXACT_RTOL:g} relative:")
        for impl in ("numpy", "octave"):
            f = os.path.join(work, f"exact_{impl}.json")
            if not os.path.exists(f):
                continue
            p = peer_summary(load(f))
            worst = 0.0
            for a, b in zip(m["grid_pm"] + m["grid_ms"], p["grid_pm"] + p["grid_ms"]):
                worst = max(worst, abs(a - b) / max(1.0, abs(a)))
            same_n = len(p["grid_pm"]) == len(m["grid_pm"])
            passed = same_n and worst <= EXACT_RTOL
            ok &= passed
            print(f"  {impl:<7} max relative |delta r| = {worst:.2e} over {2 * len(m['grid_pm'])} radii"
                  f"  -> {'agrees' if passed else 'DISAGREES'}")
        print()

    print("Speed, one thread each; seconds = the implementation's own study time (median of "
          f"{len(all_runs['mjls'])} runs), wall = whole process (median):")
    print()
    print("| implementation | plants | tests | seconds | tests/s | ratio to mjls | wall s |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    med = {}
    for impl, r in all_runs.items():
        sec = statistics.median(x["seconds"] for x in r)
        wall = statistics.median(x["wall"] for x in r)
        med[impl] = (r[0]["tests"], sec, r[0]["tests"] / sec, wall, r[0]["plants"])
    base = med["mjls"][2]
    for impl, (tests, sec, tps, wall, plants) in med.items():
        print(f"| {impl} | {plants} | {tests} | {sec:.3f} | {tps:.0f} | {tps / base:.3f} | {wall:.2f} |")
    print()
    if "numpy" in all_runs:
        b = all_runs["numpy"][0]["raw"]["blas"]
        print(f"NumPy {all_runs['numpy'][0]['raw']['numpy']}: BLAS/LAPACK loaded: {', '.join(b['libraries']) or '?'};"
              f" threadpoolctl: {b['threadpoolctl'] if b['threadpoolctl'] is not None else 'not installed'};"
              f" env {b['env']}")
    if "octave" in all_runs:
        o = all_runs["octave"][0]["raw"]
        print(f"Octave {o['octave']}: BLAS {o['blas']}; LAPACK {o['lapack']}")
    print()
    print("all checks passed" if ok else "SOME CHECKS FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
