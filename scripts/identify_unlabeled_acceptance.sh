#!/usr/bin/env bash
# Acceptance run of `mjls identify` on logs without a mode column (docs/
# identification.md, "Acceptance"): simulated 30 s, 500 Hz, noisy two-mode logs of
# a person no test uses (dwell 0.8-3 s, 16384-count encoder, 2 N force noise,
# 0.5 % force outliers of up to 50 N). The mode column is cut from each log
# before `identify --modes 2`; the simulated labels are kept only to score it.
# Prints per seed the worst relative parameter error and the fraction of
# samples labelled correctly; exits 1 unless every parameter is within 5 % and
# at least 95 % of the samples are labelled correctly.
#
# usage: scripts/identify_unlabeled_acceptance.sh [OUTDIR] [SEEDS...]
#        (MJLS: the binary, default build/release/apps/mjls)
set -euo pipefail
MJLS=${MJLS:-build/release/apps/mjls}
out=${1:-$(mktemp -d)}
shift || true
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(201 202 203)
mkdir -p "$out"
cp "$(dirname "$0")/identify_unlabeled_person.yaml" "$out/person.yaml"
status=0
for seed in "${seeds[@]}"; do
  "$MJLS" simulate --log "$out/truth_$seed.csv" --scenario "$out/person.yaml" --duration 30 --sample-rate 500 \
    --segment-min 0.8 --segment-max 3 --initial-mode 0 --encoder-counts 16384 --force-noise 2 \
    --outlier-rate 0.005 --seed "$seed" --quiet
  cut -d, -f1,3- "$out/truth_$seed.csv" > "$out/raw_$seed.csv"   # drop the mode column
  "$MJLS" identify "$out/raw_$seed.csv" --modes 2 --scenario "$out/person.yaml" --json "$out/id_$seed.json" \
    --labels-out "$out/labels_$seed.csv" --quiet
  python3 - "$out" "$seed" <<'PY' || status=1
import csv, json, sys
out, seed = sys.argv[1], sys.argv[2]
truth = [{"J_h": 0.015, "C_h": 0.6, "K_h": 25.0}, {"J_h": 0.05, "C_h": 2.5, "K_h": 120.0}]  # by increasing K_h
true_to_k = {1: 2, 2: 1}
j = json.load(open(f"{out}/id_{seed}.json"))
worst = max(abs(m[p] - t[p]) / t[p] for m, t in zip(j["modes"], truth) for p in ("J_h", "C_h", "K_h"))
true_modes = [true_to_k[int(r["mode"])] for r in csv.DictReader(open(f"{out}/truth_{seed}.csv"))]
decoded = [int(r["mode"]) for r in csv.DictReader(open(f"{out}/labels_{seed}.csv"))]
acc = sum(a == b for a, b in zip(true_modes, decoded)) / len(true_modes)
P = j["transition"]["per_sample"]
print(f"seed {seed}: worst parameter error {100 * worst:.2f} %, labelled correctly {100 * acc:.2f} %, "
      f"P12 {P[0][1]:.3g}, P21 {P[1][0]:.3g}, decoded dwell {j['decoded_run_s'][0]:.2f} / {j['decoded_run_s'][1]:.2f} s, "
      f"chain dwell {j['dwell_time_s'][0]:.2f} / {j['dwell_time_s'][1]:.2f} s")
sys.exit(0 if worst <= 0.05 and acc >= 0.95 else 1)
PY
done
exit $status
