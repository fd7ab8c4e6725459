#!/usr/bin/env bash
# Byte-compares what two `mjls` binaries write for `mjls identify` (--json,
# --mat, --scenario-out, --labels-out, stdout, stderr without the progress
# lines, and the exit code; --threads 1) on simulated labeled logs, the same
# logs without their mode column (--modes 2, --modes auto, --bootstrap,
# --ignore-mode-column, two logs) and refused inputs. Prints one line per case; exits 1 if any differs.
#
# usage: scripts/identify_compare.sh OLD_MJLS NEW_MJLS [OUTDIR]
set -uo pipefail
old=$(realpath "$1"); new=$(realpath "$2")
id_scenario=$(realpath "$(dirname "$0")/../scenarios/identification_example.yaml")
out=${3:-$(mktemp -d)}
mkdir -p "$out" && cd "$out" || exit 2
cat > chain.yaml <<'YAML'
sample_time: 0.002
robot: {J_plat: 0.05, C_plat: 0.5, jacobian: 0.1}
human_modes:
  - {J_h: 0.08, C_h: 5.0, K_h: 200.0}
  - {J_h: 0.02, C_h: 0.5, K_h: 20.0}
transition: [[0, 1], [1, 0]]
YAML
"$old" simulate --scenario "$id_scenario" --log lab.csv --duration 12 --seed 5 --quiet || exit 2
"$old" simulate --scenario chain.yaml --log lab2.csv --duration 10 --seed 3 --segment-min 0.8 --segment-max 3 \
  --encoder-counts 16384 --force-noise 1 --outlier-rate 0.005 --quiet || exit 2
cut -d, -f1,3- lab2.csv > raw.csv   # without the mode column
cut -d, -f1,3- lab.csv > raw1.csv
status=0
i=0
while read -r args; do
  i=$((i + 1))
  for which in old new; do
    bin=$old; [ "$which" = new ] && bin=$new
    rm -rf "$which$i" && mkdir "$which$i"
    (cd "$which$i" && eval "'$bin' identify $args --threads 1 --json o.json --scenario-out s.yaml" > stdout 2> log
     echo $? > exit_code
     grep -v '^mjls identify: ' log > stderr; rm log)  # progress lines depend on timing, not on results
  done
  if diff -r "old$i" "new$i" > /dev/null; then
    echo "same      [$i] exit $(cat "new$i/exit_code"), $(ls "new$i" | tr '\n' ' ')<- $args"
  else
    echo "DIFFERENT [$i] $args"; diff -r "old$i" "new$i" | head -5; status=1
  fi
done <<ARGS
../lab.csv --scenario '$id_scenario'
../lab.csv --scenario '$id_scenario' --loss cauchy --interpolation linear --mat o.mat
../raw.csv --modes 2 --scenario ../chain.yaml --labels-out l.csv
../raw.csv --modes auto --scenario ../chain.yaml --labels-out l.csv
../raw.csv --modes 2 --bootstrap 2 --seed 7 --scenario ../chain.yaml --labels-out l.csv --mat o.mat
../lab2.csv --modes 2 --ignore-mode-column --scenario ../chain.yaml --labels-out l.csv
../raw1.csv --modes 2 --scenario '$id_scenario' --labels-out l.csv
../lab.csv ../lab2.csv --ignore-mode-column --modes 2 --labels-out l.csv
../raw.csv --scenario ../chain.yaml
../raw.csv --modes 0 --scenario ../chain.yaml
../raw.csv --modes 9 --scenario ../chain.yaml
../lab.csv --modes auto
../lab.csv --bootstrap 3
../lab.csv --labels-out l.csv
../lab.csv --bootstrap 1
../raw.csv ../lab.csv --modes 2
../lab.csv --loss l1 --modes x
ARGS
exit $status
