#!/usr/bin/env bash
# Two runs of the same binary on the same machine write the same bytes: every
# file of scripts/output_snapshot.sh (reproduce with its report and figures,
# analyze, design, calibrate, simulate, identify) plus stability and export,
# compared with cmp; only wall-clock fields may differ ("seconds" lines of the
# JSON files, and timing.json, which holds nothing else).
# Usage: rerun_identity.sh MJLS WORK_DIR
set -euo pipefail
mjls=$(realpath "$1") work=$2 src=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work" && mkdir -p "$work" && cd "$work"
for run in one two; do
  bash "$src/scripts/output_snapshot.sh" "$mjls" "$run" > "$run.exits"
  (cd "$run" && "$mjls" stability "$src/examples/two_mode_rr.yaml" --gains design_rr.json --json stability.json >/dev/null
   "$mjls" export --problem export.yaml >/dev/null)
done
cmp one.exits two.exits
grep -q "reproduce: exit 0" one.exits || { echo "FAIL: reproduce did not run"; exit 1; }
failures=0 files=0
while IFS= read -r -d '' f; do
  rel=${f#one/}
  files=$((files + 1))
  [ -e "two/$rel" ] || { echo "FAIL: $rel only in the first run"; failures=$((failures + 1)); continue; }
  case "$rel" in
    */timing.json|timing.json) continue ;;
    *.json) cmp <(grep -v '"seconds":' "$f") <(grep -v '"seconds":' "two/$rel") \
              || { echo "FAIL: $rel differs"; failures=$((failures + 1)); } ;;
    *) cmp "$f" "two/$rel" || { echo "FAIL: $rel differs"; failures=$((failures + 1)); } ;;
  esac
done < <(find one -type f -print0)
[ "$(find two -type f | wc -l)" -eq "$files" ] || { echo "FAIL: the runs wrote different sets of files"; failures=$((failures + 1)); }
[ "$files" -ge 40 ] || { echo "FAIL: only $files files written"; failures=$((failures + 1)); }
echo "$files files compared, $failures differ"
[ "$failures" -eq 0 ]
