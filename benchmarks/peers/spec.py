#!/usr/bin/python3
"""Write the study specification shared by the peers (study_numpy.py, study_octave.m).

Everything a peer needs to run exactly mjls's variable-impedance robustness
study, in one JSON file:
  - from the scenario YAML: sample time, robot constants, nominal human modes,
    transition matrix, relative std of eq. (23), seed;
  - from mjls's own `analyze --json` output (variable or minimal case): the
    gains K_i designed on the nominal plant or given by `--gains` (so every
    implementation studies the same controller; study_numpy.py --gains reads
    published gains itself), the K_v and B_v ranges, the grid, the tolerance
    and the reference conversion.
No number is invented here: the peers discretize, close the loop and compute
the radii themselves.

Usage: spec.py --scenario scenarios/srpar_paper.yaml --mjls-json a.json --out spec.json
"""
import argparse
import json

import yaml


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", required=True, help="scenario YAML (the one mjls analyzed)")
    ap.add_argument("--mjls-json", required=True, help="output of `mjls analyze --json` on that scenario")
    ap.add_argument("--out", required=True, help="spec JSON to write")
    args = ap.parse_args()

    with open(args.scenario) as f:
        sc = yaml.safe_load(f)
    with open(args.mjls_json) as f:
        run = json.load(f)
    study = run["study"]  # the variable case, or the minimal one (a 1 x 1 grid at K_v = B_v = 0)

    robot = {k: float(v) for k, v in sc["robot"].items()}
    spec = {
        "source": {"scenario": args.scenario, "mjls_json": args.mjls_json, "case": run["case"],
                   "controller": run["controller"], "horizon": run.get("horizon"),
                   "gains_source": run.get("gains_source")},
        "sample_time": float(sc["sample_time"]),
        "robot": robot,
        # c in r = c * tau_d: 1 for the torque reference (eq. 15 literally), 1/J for force.
        "reference": run["reference"],
        "reference_gain": 1.0 if run["reference"] == "torque" else 1.0 / robot["jacobian"],
        "human_modes": [[float(h["J_h"]), float(h["C_h"]), float(h["K_h"])] for h in sc["human_modes"]],
        "transition": [[float(x) for x in row] for row in sc["transition"]],
        "relative_std": [float(sc["robustness"]["relative_std"][k]) for k in ("J_h", "C_h", "K_h")],
        "seed": int(sc["robustness"]["seed"]),
        "plants": int(study["plants"]),
        "K_v": [float(x) for x in study["K_v"]],
        "B_v": [float(x) for x in study["B_v"]],
        "grid": [int(x) for x in study["grid"]],
        "tolerance": float(study["tolerance"]),
        "gains": [[float(x) for x in row] for row in run["gains"]],
    }
    if len(spec["gains"]) != len(spec["human_modes"]) or len(spec["transition"]) != len(spec["human_modes"]):
        raise SystemExit("spec.py: expected one gain and one transition row per human mode")
    with open(args.out, "w") as f:
        json.dump(spec, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
