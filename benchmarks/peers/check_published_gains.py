#!/usr/bin/python3
"""The published gains (Tables 3 and 5) on the scenario's robot: mjls against NumPy.

For each table (paper-lqr, paper-rr) and case (minimal, variable impedance) this
runs `mjls analyze --gains TABLE --case CASE --fractions-only`, then the
independent NumPy study (study_numpy.py, its own RNG, its own discretization
and radii, the published gains read by itself from reference/paper_results.yaml)
on the same scenario and plant count, and checks that the per-mode and
mean-square stable fractions agree within --tolerance (absolute, default 0.03).
These are the fractions `mjls reproduce` writes as results.json
published_gains.{lqr,rr}.{minimal,variable,mss_minimal,mss_variable} when the
plant count is the scenario's.

Exit 0 when all eight fractions agree, 1 otherwise (a table says which).
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import study_numpy  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mjls", required=True, help="the mjls binary")
    ap.add_argument("--scenario", required=True, help="scenario YAML (e.g. scenarios/srpar_paper.yaml)")
    ap.add_argument("--plants", type=int, default=0, help="plants per study (default: the scenario's)")
    ap.add_argument("--tolerance", type=float, default=0.03, help="largest |mjls - numpy| per fraction")
    ap.add_argument("--out", required=True, help="directory for the intermediate JSON files")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)

    failures = 0
    print(f"{'gains':10} {'case':9} {'criterion':9} {'mjls':>9} {'numpy':>9} {'diff':>8}")
    for table in ("paper-lqr", "paper-rr"):
        for case in ("minimal", "variable"):
            stem = os.path.join(args.out, f"{table}_{case}")
            cmd = [args.mjls, "analyze", "--scenario", args.scenario, "--gains", table, "--case", case,
                   "--fractions-only", "--threads", "2", "--json", stem + ".mjls.json"]
            if args.plants > 0:
                cmd += ["--plants", str(args.plants)]
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            subprocess.run([sys.executable, os.path.join(HERE, "spec.py"), "--scenario", args.scenario,
                            "--mjls-json", stem + ".mjls.json", "--out", stem + ".spec.json"], check=True)
            with open(stem + ".mjls.json") as f:
                ours = json.load(f)["study"]
            with open(stem + ".spec.json") as f:
                spec = json.load(f)
            spec["gains"] = study_numpy.load_gains(table).tolist()  # read independently of mjls
            peer = study_numpy.run(spec, spec["plants"], spec["seed"], 32)
            for criterion, key in (("per-mode", "per_mode_stable_fraction"), ("MSS", "mss_stable_fraction")):
                diff = ours[key] - peer[key]
                ok = abs(diff) <= args.tolerance
                failures += not ok
                print(f"{table:10} {case:9} {criterion:9} {ours[key]:9.4f} {peer[key]:9.4f} {diff:+8.4f}"
                      f"{'' if ok else '  DIFFERS (> %g)' % args.tolerance}")
    print("all fractions agree" if failures == 0 else f"{failures} fraction(s) differ by more than {args.tolerance}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
