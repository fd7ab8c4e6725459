#!/bin/bash
# The scaling table of docs/performance.md ("Scaling"): time per test of the verdict path
# vs n and s (core::AssessBatch), vs plants and grid points, 1 -> 2 threads
# (analysis_benchmark, 5 repetitions: median, min, max), and 1 -> 2 MPI ranks
# (`mjls analyze --fractions-only`, 5 runs each: the study's "seconds" from the
# JSON, median, min, max). The machine's load average is printed before and
# after: on a shared machine the wall times are only as good as it was idle.
# Usage: benchmarks/scaling.sh [BUILD_DIR]   (default build/release)
set -euo pipefail
build=${1:-build/release}
reps=5
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "load at start: $(cut -d' ' -f1-3 /proc/loadavg)"

"$build/benchmarks/analysis_benchmark" --benchmark_filter='BM_BatchScaling|BM_StudyScaling' \
  --benchmark_repetitions=$reps --benchmark_report_aggregates_only=true \
  --benchmark_out="$out/bench.json" --benchmark_out_format=json >/dev/null 2>&1
python3 - "$out/bench.json" <<'PY'
import json, sys
unit = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}  # to µs
rows, tests = {}, {}
runs = [b for b in json.load(open(sys.argv[1]))["benchmarks"] if b.get("run_type") == "aggregate"]
for b in runs:  # tests per iteration (constant), from the median's rate
    if b["aggregate_name"] == "median":
        tests[b["run_name"]] = b["items_per_second"] * b["real_time"] * unit[b["time_unit"]] * 1e-6
for b in runs:
    if b["aggregate_name"] in ("median", "min", "max"):
        u = unit[b["time_unit"]] / tests[b["run_name"]]
        rows.setdefault(b["run_name"], {})[b["aggregate_name"]] = (u * b["real_time"], u * b["cpu_time"])
print("| benchmark | µs per test (wall): median | min | max | CPU of the calling thread: median |")
print("|---|---:|---:|---:|---:|")
for name, a in rows.items():
    print(f"| {name} | {a['median'][0]:.3g} | {a['min'][0]:.3g} | {a['max'][0]:.3g} | {a['median'][1]:.3g} |")
PY

mjls="$build/apps/mjls"
if ! command -v mpirun >/dev/null; then
  echo "mpirun not found: no MPI rows" >&2
  exit 0
fi
flags=(--oversubscribe)
[ "$(id -u)" = 0 ] && flags+=(--allow-run-as-root)
for np in 1 2; do
  for k in $(seq $reps); do
    mpirun -q "${flags[@]}" -np $np "$mjls" analyze --fractions-only --threads 1 \
      --json "$out/np$np.$k.json" >/dev/null
  done
done
python3 - "$out" $reps <<'PY'
import json, statistics, sys
d, reps = sys.argv[1], int(sys.argv[2])
print("| `mpirun -np N mjls analyze --fractions-only --threads 1` | study s: median | min | max | µs per test (median) |")
print("|---|---:|---:|---:|---:|")
for np in (1, 2):
    runs = [json.load(open(f"{d}/np{np}.{k}.json")) for k in range(1, reps + 1)]
    s = [r["seconds"] for r in runs]
    tests = runs[0]["study"]["tests"]
    print(f"| N = {np} | {statistics.median(s):.3f} | {min(s):.3f} | {max(s):.3f} | {1e6 * statistics.median(s) / tests:.2f} |")
PY
echo "load at end: $(cut -d' ' -f1-3 /proc/loadavg)"
