#!/usr/bin/env bash
# Builds the libFuzzer targets (cmake --preset fuzz: clang, ASan + UBSan) and
# runs each for SECONDS (default 60; first argument) on a seed corpus made from
# examples/, scenarios/ and a log simulated by the release build's mjls.
# Longer runs: bash scripts/fuzz.sh 3600. A finding is written as
# build/fuzz/corpus/<target>/{crash,leak,timeout,oom}-* and ends the script with a failure.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j2
corpus=build/fuzz/corpus
mkdir -p "$corpus/fuzz_problem_file" "$corpus/fuzz_log_csv" "$corpus/fuzz_scenario_file" "$corpus/fuzz_gains_file"
cp examples/*.yaml scenarios/*.yaml "$corpus/fuzz_problem_file/"
cp scenarios/*.yaml "$corpus/fuzz_scenario_file/"
printf 'gains: [[-0.07, -5.6, -0.33, 239.8], [-0.05, -4.1, -0.2, 120]]\n' > "$corpus/fuzz_gains_file/gains.yaml"
printf 'convention: u = -K x\ngains: [[0.07, 5.6, 0.33, -239.8], [[0.1, 0.2, 0.3]], [1, 2, 3, 4]]\n' \
  > "$corpus/fuzz_gains_file/matlab.yaml"
printf '{"gain_convention": "u = K x", "modes": [{"K": [[1, 2, 3, 4]]}, {"K": [[5, 6, 7, 8]]}]}\n' \
  > "$corpus/fuzz_gains_file/design.json"
# Every YAML reader gets a self-referential alias and deep nesting (a stack overflow once).
for target in fuzz_problem_file fuzz_scenario_file fuzz_gains_file; do
  printf 'transition: &a [*a]\nmodes: &m {F: *m}\n' > "$corpus/$target/alias_cycle.yaml"
  printf 'gains: %s%s\n' "$(printf '[%.0s' $(seq 70))" "$(printf ']%.0s' $(seq 70))" > "$corpus/$target/deep.yaml"
done
if [ -x build/release/apps/mjls ] && [ ! -f "$corpus/fuzz_log_csv/simulated.csv" ]; then
  build/release/apps/mjls simulate --scenario scenarios/identification_example.yaml \
    --log "$corpus/fuzz_log_csv/simulated.csv" --duration 2 --log-omega --log-tau-h --gaps 1 >/dev/null
fi
printf 't,mode,phi_l,F_s\n0,1,0.1,2\n0.002,2,0.2,3\n' > "$corpus/fuzz_log_csv/small.csv"
for target in fuzz_problem_file fuzz_scenario_file fuzz_gains_file fuzz_log_csv; do
  echo "scripts/fuzz.sh: $target for $seconds s"
  status=0
  (cd "$corpus/$target" && ASAN_OPTIONS=detect_leaks=1 "../../fuzz/$target" -max_total_time="$seconds" \
     -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 . > "../$target.log" 2>&1) || status=$?
  grep -E "stat::number_of_executed_units|Done|ERROR|SUMMARY|crash-" "$corpus/$target.log" || true
  if [ "$status" -ne 0 ]; then
    echo "scripts/fuzz.sh: $target exited $status (log: $corpus/$target.log)" >&2
    exit 1
  fi
  if compgen -G "$corpus/$target/crash-*" >/dev/null || compgen -G "$corpus/$target/leak-*" >/dev/null ||
     compgen -G "$corpus/$target/timeout-*" >/dev/null || compgen -G "$corpus/$target/oom-*" >/dev/null; then
    echo "scripts/fuzz.sh: $target found a failing input in $corpus/$target" >&2
    exit 1
  fi
done
