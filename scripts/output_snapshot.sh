#!/usr/bin/env bash
# Runs a fixed set of mjls commands (reproduce, analyze LQR and RR, design LQR and RR,
# calibrate, simulate, identify) with one binary into OUTDIR, so that two binaries can be
# compared file by file: "results unchanged" in docs/ means that
#   scripts/output_snapshot.sh OLD/mjls old && scripts/output_snapshot.sh build/release/apps/mjls new
#   diff -r old new
# differs only in wall-clock fields (timing.json, "seconds").
# Usage: scripts/output_snapshot.sh MJLS_BINARY OUTDIR
set -uo pipefail
if [ $# -ne 2 ]; then sed -n '2,8p' "$0" >&2; exit 2; fi
mjls=$(realpath "$1"); src=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$2" && cd "$2" || exit 2
[ -x "$mjls" ] && [ ! -d "$mjls" ] || { echo "output_snapshot.sh: no executable mjls at $1" >&2; exit 2; }
run() { local name=$1; shift; "$mjls" "$@" >/dev/null 2>&1; echo "$name: exit $?"; }
run reproduce reproduce --out "$PWD/repro"
run "analyze lqr" analyze --controller lqr --plants 50 --json analyze_lqr.json --csv analyze_lqr.csv
run "analyze rr" analyze --controller rr --case minimal --plants 50 --json analyze_rr.json
run "design rr" design "$src/examples/two_mode_rr.yaml" --method rr --json design_rr.json
run "design lqr" design "$src/examples/two_mode_rr.yaml" --method lqr --json design_lqr.json
run calibrate calibrate --no-fit --json calib.json
run "calibrate mu" calibrate --no-fit --mu-sweep 1e2,1e6,inf --json calib_mu.json
run simulate simulate --log sim.csv --phi-noise 1e-4 --duration 20
run identify identify sim.csv --json identify.json --scenario-out identified.yaml
