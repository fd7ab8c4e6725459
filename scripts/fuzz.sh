#!/usr/bin/env bash
# Builds the libFuzzer targets (cmake --preset fuzz: clang, ASan + UBSan), then
#  1. replays every committed input through its target, once each: the seeds
#     made from examples/ and scenarios/, fuzz/seeds/<target>/ and the inputs
#     that once failed, fuzz/findings/<target>/ (a finding fixed stays fixed);
#  2. runs each target for SECONDS (default 60; first argument) on its
#     corpus, build/fuzz/corpus/<target> (kept between runs) plus those seeds.
# Longer runs: bash scripts/fuzz.sh 3600. A failing replay, or a finding written
# as build/fuzz/corpus/<target>/{crash,leak,timeout,oom}-*, ends the script with
# a failure; copy a finding into fuzz/findings/<target>/ once it is fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
targets="fuzz_problem_file fuzz_scenario_file fuzz_bench_suite fuzz_gains_file fuzz_log_csv fuzz_tune_history fuzz_mat_log
  fuzz_python_arguments"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j2
seeds=build/fuzz/seeds  # rebuilt on every run from committed files only
corpus=build/fuzz/corpus
rm -rf "$seeds"
for target in $targets; do
  mkdir -p "$seeds/$target" "$corpus/$target"
  for dir in fuzz/seeds/$target fuzz/findings/$target; do
    if [ -d "$dir" ]; then cp "$dir"/* "$seeds/$target/"; fi
  done
done
cp examples/*.yaml scenarios/*.yaml "$seeds/fuzz_problem_file/"
cp scenarios/*.yaml "$seeds/fuzz_scenario_file/"
cp benchmarks/suites/*.yaml "$seeds/fuzz_bench_suite/"
printf 'gains: [[-0.07, -5.6, -0.33, 239.8], [-0.05, -4.1, -0.2, 120]]\n' > "$seeds/fuzz_gains_file/gains.yaml"
printf 'convention: u = -K x\ngains: [[0.07, 5.6, 0.33, -239.8], [[0.1, 0.2, 0.3]], [1, 2, 3, 4]]\n' \
  > "$seeds/fuzz_gains_file/matlab.yaml"
printf '{"gain_convention": "u = K x", "modes": [{"K": [[1, 2, 3, 4]]}, {"K": [[5, 6, 7, 8]]}]}\n' \
  > "$seeds/fuzz_gains_file/design.json"
# Every YAML reader gets a self-referential alias and deep nesting (a stack overflow once).
for target in fuzz_problem_file fuzz_scenario_file fuzz_bench_suite fuzz_gains_file; do
  printf 'transition: &a [*a]\nmodes: &m {F: *m}\n' > "$seeds/$target/alias_cycle.yaml"
  printf 'gains: %s%s\n' "$(printf '[%.0s' $(seq 70))" "$(printf ']%.0s' $(seq 70))" > "$seeds/$target/deep.yaml"
done
printf 't,mode,phi_l,F_s\n0,1,0.1,2\n0.002,2,0.2,3\n' > "$seeds/fuzz_log_csv/small.csv"
if [ -x build/release/apps/mjls ]; then
  build/release/apps/mjls simulate --scenario scenarios/identification_example.yaml \
    --log "$seeds/fuzz_log_csv/simulated.csv" --duration 2 --log-omega --log-tau-h --gaps 1 >/dev/null
fi

# Per target: fuzz_mat_log lets a failing malloc return NULL, as it does in the release build
# (matio asks for what a damaged v7.3 file's dimensions claim, e.g. 128 GB, gets NULL and the file
# is refused in milliseconds); memory actually used stays bounded by -rss_limit_mb.
options() {
  case $1 in
    fuzz_mat_log) echo "-malloc_limit_mb=1048576" ;;
    *) echo "" ;;
  esac
}
asan() {
  case $1 in
    fuzz_mat_log) echo "detect_leaks=1:allocator_may_return_null=1" ;;
    *) echo "detect_leaks=1" ;;
  esac
}

for target in $targets; do
  inputs=("$seeds/$target"/*)
  echo "scripts/fuzz.sh: $target: replaying ${#inputs[@]} committed inputs"
  # shellcheck disable=SC2046
  if ! ASAN_OPTIONS=$(asan "$target") "build/fuzz/fuzz/$target" -rss_limit_mb=2048 -timeout=10 $(options "$target") \
       "${inputs[@]}" \
       > "$corpus/$target.replay.log" 2>&1; then
    grep -E "ERROR|SUMMARY|Running:" "$corpus/$target.replay.log" | tail -5 >&2 || true
    echo "scripts/fuzz.sh: $target fails on a committed input (log: $corpus/$target.replay.log)" >&2
    exit 1
  fi
done

for target in $targets; do
  echo "scripts/fuzz.sh: $target for $seconds s"
  status=0
  # shellcheck disable=SC2046
  (cd "$corpus/$target" && ASAN_OPTIONS=$(asan "$target") "../../fuzz/$target" -max_total_time="$seconds" \
     -rss_limit_mb=2048 -timeout=10 $(options "$target") -print_final_stats=1 . "../../seeds/$target" \
     > "../$target.log" 2>&1) ||
    status=$?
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
