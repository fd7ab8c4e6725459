#!/usr/bin/env bash
# Peers, side by side in one run: mjls, NumPy and Octave on the default
# variable-impedance robustness study (both criteria), one thread each.
# Checks that the peers' fractions agree with mjls's within sampling error and
# that, without spread, their radii equal mjls's; prints a speed table.
# See benchmarks/peers/README.md. Needs `bash scripts/setup.sh --peers`.
#
# Usage: benchmarks/peers/run.sh [options]
#   --mjls PATH          the mjls binary (default: $MJLS or build/release/apps/mjls)
#   --scenario FILE      scenario (default: scenarios/srpar_paper.yaml, mjls's embedded default)
#   --controller C       lqr (default) or rr: the gains mjls designs and the peers study
#   --plants N           plants for mjls and NumPy (default: the scenario's, 1000)
#   --octave-plants N    plants for Octave (default: 250; it is the slowest: tests/s is the comparable figure)
#   --reps R             repetitions; the table shows medians (default: 3)
#   --peer-lapack DIR    prepend DIR to LD_LIBRARY_PATH of the peers (e.g. /usr/lib/x86_64-linux-gnu/lapack
#                        for Debian's reference LAPACK instead of the update-alternatives choice)
#   --keep DIR           write the work files to DIR (default: a temporary directory, removed)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
mjls="${MJLS:-$root/build/release/apps/mjls}"
scenario="$root/scenarios/srpar_paper.yaml"
controller=lqr
plants=""
octave_plants=250
reps=3
peer_lapack=""
keep=""
while [ $# -gt 0 ]; do
  case "$1" in
    --mjls) mjls="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --controller) controller="$2"; shift 2 ;;
    --plants) plants="$2"; shift 2 ;;
    --octave-plants) octave_plants="$2"; shift 2 ;;
    --reps) reps="$2"; shift 2 ;;
    --peer-lapack) peer_lapack="$2"; shift 2 ;;
    --keep) keep="$2"; shift 2 ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "run.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done

py=/usr/bin/python3   # Debian's python3 with python3-numpy and python3-yaml (not the pyenv one on PATH)
[ -x "$mjls" ] || { echo "run.sh: no mjls binary at $mjls (--mjls PATH or MJLS=...)" >&2; exit 2; }
"$py" -c 'import numpy, yaml' 2>/dev/null ||
  { echo "run.sh: $py lacks numpy or yaml: bash scripts/setup.sh --peers" >&2; exit 2; }
command -v octave-cli >/dev/null || { echo "run.sh: octave-cli not found: bash scripts/setup.sh --peers" >&2; exit 2; }

if [ -n "$keep" ]; then
  work="$keep"; mkdir -p "$work"
else
  work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
fi

# One thread everywhere. OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE may be set on
# this machine and slow OpenBLAS: unset for the peers only.
peer_env=(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
          MKL_NUM_THREADS=1 BLIS_NUM_THREADS=1)
if [ -n "$peer_lapack" ]; then peer_env+=("LD_LIBRARY_PATH=$peer_lapack${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"); fi

mjls_flags=(analyze --threads 1 --scenario "$scenario" --controller "$controller")
if "$mjls" analyze --help | grep -q -- '--fractions-only'; then mjls_flags+=(--fractions-only); fi
[ -n "$plants" ] && mjls_flags+=(--plants "$plants")

now() { date +%s.%N; }
timed() {  # timed NAME COMMAND...: run, store the wall seconds in $work/wall_NAME
  local name="$1"; shift
  local t0 t1; t0=$(now)
  "$@"
  t1=$(now)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.6f\n", b - a }' > "$work/wall_$name"
}
octave_run() {  # octave_run SPEC PLANTS OUT: Octave's exit sometimes prints a spurious "ignoring
  # const execution_exception" line on stderr (rc 0); keep stderr, show it only on failure.
  if ! "${peer_env[@]}" octave-cli --norc -q "$here/study_octave.m" "$1" "$2" "$3" 2> "$3.err"; then
    cat "$3.err" >&2; return 1
  fi
}

echo "== mjls: $("$mjls" --version 2>/dev/null | head -1), scenario $scenario, controller $controller; ${mjls_flags[*]:1}"
# The spec: the scenario's constants and mjls's own gains (a one-plant run designs them).
"$mjls" analyze --threads 1 --scenario "$scenario" --controller "$controller" --plants 1 \
  --json "$work/design.json" > /dev/null
"$py" "$here/spec.py" --scenario "$scenario" --mjls-json "$work/design.json" --out "$work/spec.json"
n_plants=${plants:-$("$py" -c 'import sys, yaml; print(yaml.safe_load(open(sys.argv[1]))["robustness"]["plants_per_mode"])' "$scenario")}

for k in $(seq 1 "$reps"); do
  echo "-- repetition $k/$reps"
  timed "mjls_$k" "$mjls" "${mjls_flags[@]}" --json "$work/mjls_$k.json"
  timed "numpy_$k" "${peer_env[@]}" "$py" "$here/study_numpy.py" "$work/spec.json" --plants "$n_plants" \
    --json "$work/numpy_$k.json"
  timed "octave_$k" octave_run "$work/spec.json" "$octave_plants" "$work/octave_$k.json"
done

# Exactness: zero spread, so every plant is the nominal one; radii must match mjls's.
"$py" - "$scenario" "$work/zero.yaml" <<'EOF'
import re, sys
text = open(sys.argv[1]).read()
text, n = re.subn(r"(?m)^(\s*)relative_std:.*$", r"\1relative_std: {J_h: 0.0, C_h: 0.0, K_h: 0.0}", text)
if n != 1:
    sys.exit("run.sh: expected one robustness.relative_std line in the scenario")
open(sys.argv[2], "w").write(text)
EOF
"$mjls" analyze --threads 1 --scenario "$work/zero.yaml" --controller "$controller" --plants 1 \
  --json "$work/exact_mjls.json" > /dev/null
"$py" "$here/spec.py" --scenario "$work/zero.yaml" --mjls-json "$work/exact_mjls.json" --out "$work/zero_spec.json"
"${peer_env[@]}" "$py" "$here/study_numpy.py" "$work/zero_spec.json" --plants 1 --json "$work/exact_numpy.json" > /dev/null
octave_run "$work/zero_spec.json" 1 "$work/exact_octave.json" > /dev/null

echo
"$py" "$here/compare.py" "$work"
