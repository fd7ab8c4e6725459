#!/usr/bin/env bash
# `mpirun -np N mjls analyze|tune` against one process, file by file (cmp):
# the CSV, YAML and history files byte for byte, the JSON files byte for byte
# once their wall-clock lines ("seconds") are dropped, and stdout after its
# first line (which carries the time). One process runs --threads 2, the MPI
# runs --threads 1 per rank, so the total of threads ("threads" in JSON) agrees.
# Also: rank 1 prints nothing (stdout would come twice), bad input exits 2
# with one line from rank 0, and srun tasks without MPI are refused.
# Usage: mpi_bit_identity.sh MJLS MPIEXEC WORK_DIR
set -euo pipefail
mjls=$1 mpiexec=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work"

launch=("$mpiexec" -q --oversubscribe)
if [ "$(id -u)" -eq 0 ]; then launch+=(--allow-run-as-root); fi
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
same() { cmp "$1" "$2" || fail "$1 and $2 differ"; }
same_json() {
  grep -v '"seconds":' "$1" > "$1.untimed"
  grep -v '"seconds":' "$2" > "$2.untimed"
  grep -q '"threads"\|"best"' "$1.untimed" || fail "$1: not a study or tune JSON"
  same "$1.untimed" "$2.untimed"
}
same_stdout() {
  [ "$(wc -l < "$1")" -eq "$(wc -l < "$2")" ] || fail "$2: $(wc -l < "$2") lines, expected $(wc -l < "$1") (a rank other than 0 printed?)"
  cmp <(tail -n +2 "$1") <(tail -n +2 "$2") || fail "stdout of $1 and $2 differ"
}

# Each run in its own directory with the same file names (stdout names them).
# analyze: 7 plants (uneven blocks over 2 and 3 ranks), a 3 x 4 grid.
study=(analyze --grid 3,4 --plants 7 --json study.json --csv study.csv)
mkdir one two three
(cd one && "$mjls" "${study[@]}" --threads 2 > analyze.out)
(cd two && "${launch[@]}" -np 2 "$mjls" "${study[@]}" --threads 1 > analyze.out)
(cd three && "${launch[@]}" -np 3 "$mjls" "${study[@]}" --threads 1 > analyze.out)
for dir in two three; do
  same one/study.csv "$dir/study.csv"
  same_stdout one/analyze.out "$dir/analyze.out"
done
same_json one/study.json two/study.json  # 3 ranks x 1 thread are 3 threads in all:
cmp <(grep -v '"seconds":\|"threads":' one/study.json) <(grep -v '"seconds":\|"threads":' three/study.json) ||
  fail "one/study.json and three/study.json differ beyond seconds and threads"

# tune: worst-radius keeps every test's radii (the gathered ones feed the
# smooth surrogate), a few BOBYQA evaluations, a validation study.
tune=(tune --objective worst-radius --max-evals 6 --plants 5 --validate-plants 4
      --out tuned.yaml --json tune.json --history history.csv)
(cd one && "$mjls" "${tune[@]}" --threads 2 > tune.out 2> /dev/null)
(cd two && "${launch[@]}" -np 2 "$mjls" "${tune[@]}" --threads 1 > tune.out 2> /dev/null)
same one/tuned.yaml two/tuned.yaml
same one/history.csv two/history.csv
same_json one/tune.json two/tune.json
same one/tune.out two/tune.out

# Bad input: exit 2, one line on stderr (rank 0's), under mpirun too.
set +e
"${launch[@]}" -np 2 "$mjls" analyze --grid 0,1 > bad.out 2> bad.err
code=$?
set -e
[ "$code" -eq 2 ] || fail "bad input: exit $code, expected 2"
[ "$(wc -l < bad.err)" -eq 1 ] || fail "bad input: $(wc -l < bad.err) lines on stderr, expected 1: $(cat bad.err)"

# Several Slurm tasks without an MPI launch (plain srun): refused, not run N times.
set +e
SLURM_STEP_NUM_TASKS=2 SLURM_PROCID=0 "$mjls" analyze --grid 1,1 --plants 2 > srun.out 2> srun.err
code=$?
set -e
[ "$code" -eq 2 ] || fail "srun without MPI: exit $code, expected 2"
grep -q "srun --mpi=pmix" srun.err || fail "srun without MPI: $(cat srun.err)"

if [ "$failures" -gt 0 ]; then
  echo "$failures check(s) failed in $work" >&2
  exit 1
fi
echo "mpi_bit_identity: 1 process and 2 (and 3) MPI processes agree"
