#!/usr/bin/env bash
# A campaign of hostile inputs against the built `mjls` binary, end to end
# (issue 11): one case per class of the reliability campaign — each of bugs 1-7
# and each degraded class (exit codes, output equal to an input, zero/negative/
# NaN flags, unidentifiable data, input-file messages, caps, FIFO/device/
# symlink outputs, unwritable directories).
#
#   bash scripts/hostile_inputs.sh [MJLS] [WORKDIR]
#
# MJLS defaults to build/release/apps/mjls (build/sanitize/apps/mjls: the
# ASan + UBSan binary; the cases that need an address-space limit, `ulimit -v`,
# then run without it or are left out, as ASan reserves terabytes); WORKDIR (default: a new temporary
# directory, removed at the end) must be new or empty. Every case runs in its
# own directory and is judged:
#   PASS      the exit code expected; for a refusal (exit 2) or a numerical
#             failure (exit 3) stderr is one line holding the expected text
#             (after any "warning: " lines);
#             no sanitizer report; the directory afterwards holds exactly the
#             files the case may create or change (no partial output, no
#             *.tmp.* file, no input overwritten).
#   DEGRADED  exit code and files right, the message not (several lines, or
#             without the expected text).
#   FAIL      anything else: another exit code, a signal or a time-out, a
#             sanitizer report, a partial or missing output, a changed input.
# Prints one row per case and the totals; exits 1 unless every case passed.
# The CTest test `hostile_inputs` (tests/apps) runs it on the built binary, so
# the sanitize preset runs it on the ASan + UBSan binary.
set -uo pipefail

case "${1:-}" in
  -h|--help)
    sed -n '2,/^set -uo/{/^set -uo/d;s/^# \{0,1\}//;p}' "$0"
    exit 0 ;;
esac
root=$(cd "$(dirname "$0")/.." && pwd)
M=$(realpath "${1:-$root/build/release/apps/mjls}")
if [ ! -f "$M" ] || [ ! -x "$M" ]; then
  echo "hostile_inputs.sh: no executable mjls at $M (build it first, or give its path)" >&2
  exit 2
fi
if [ -n "${2:-}" ]; then
  W=$2
  mkdir -p "$W" && [ -z "$(ls -A "$W")" ] || { echo "hostile_inputs.sh: WORKDIR $W is not empty" >&2; exit 2; }
  W=$(realpath "$W")
  keep=1
else
  W=$(mktemp -d "${TMPDIR:-/tmp}/mjls-hostile.XXXXXX")
  keep=0
fi
IN=$W/in
mkdir -p "$IN"
export M IN
# Cases run from their directory with `timeout`; a case is given this long.
TIMEOUT=${HOSTILE_TIMEOUT:-120}

# ---- shared inputs ------------------------------------------------------------
cp "$root/examples/two_mode_rr.yaml" "$IN/p.yaml"
cp "$root/scenarios/identification_example.yaml" "$IN/s.yaml"
# A small robustness study (seconds, not minutes): 4 plants, a 2 x 2 grid.
sed -e 's/^  plants_per_mode: .*/  plants_per_mode: 4/' -e 's/^  grid: .*/  grid: [2, 2]/' \
    -e 's/^  duration: 10.0 .*/  duration: 0.5/' -e 's/^  horizon: 2500 .*/  horizon: 1500/' \
    "$root/scenarios/srpar_paper.yaml" > "$IN/small.yaml"
if ! "$M" simulate --scenario "$IN/s.yaml" --log "$IN/log.csv" --duration 8 --seed 3 --quiet; then
  echo "hostile_inputs.sh: mjls simulate failed: cannot prepare the inputs" >&2
  exit 1
fi
# The log with one column's values replaced: with_column FILE COLUMN AWK-EXPRESSION
with_column() {
  awk -F, -v OFS=, -v col="$2" "NR == 1 { print; next } { \$col = $3; print }" "$IN/log.csv" > "$IN/$1"
}
with_column force_1e300.csv 4 '"1e300"'
with_column force_1e160.csv 4 '"1e160"'
with_column force_1e155.csv 4 '"1e155"'
with_column force_neg_1e300.csv 4 '"-1e300"'
with_column phi_1e300.csv 3 '"1e300"'
with_column force_zero.csv 4 '0'
with_column force_const.csv 4 '5'
with_column noise.csv 3 'sin(NR * 12.9898) * 43758.5453 % 1'  # phi_l unrelated to F_s
with_column phi_inf.csv 3 '"inf"'
awk -F, -v OFS=, 'NR == 1 || NR > 3 { print; next } { print $1, $2, $3, "1e400" }' "$IN/log.csv" > "$IN/force_1e400.csv"
awk -F, -v OFS=, 'NR == 5 { $4 = "4.9e-324" } NR == 6 { $3 = "-2.2e-320" } { print }' "$IN/log.csv" > "$IN/subnormal.csv"
awk -F, -v OFS=, 'NR == 3 { t = $1 } NR == 4 { $1 = t } { print }' "$IN/log.csv" > "$IN/t_repeated.csv"
awk -F, -v OFS=, 'NR == 3 { $2 = 7 } { print }' "$IN/log.csv" > "$IN/mode_7.csv"
awk -F, -v OFS=, 'NR == 3 { $2 = "1.5" } { print }' "$IN/log.csv" > "$IN/mode_half.csv"
awk -F, -v OFS=, 'NR == 3 { $3 = "abc" } { print }' "$IN/log.csv" > "$IN/text_value.csv"
awk -F, -v OFS=, 'NR == 3 { print $1, $2, $3; next } { print }' "$IN/log.csv" > "$IN/short_row.csv"
awk -F, -v OFS=, 'NR == 1 { $4 = "F_x" } { print }' "$IN/log.csv" > "$IN/no_force.csv"
awk -F, -v OFS=, 'NR == 1 { $4 = "phi_l" } { print }' "$IN/log.csv" > "$IN/twice_column.csv"
awk -F, -v OFS=, 'NR == 1 { $4 = "F_s\033[31m\nx" } { print }' "$IN/log.csv" > "$IN/control_header.csv"
head -1 "$IN/log.csv" > "$IN/header_only.csv"
: > "$IN/empty.csv"
printf '\xEF\xBB\xBF' | cat - "$IN/log.csv" > "$IN/bom.csv"
sed 's/$/\r/' "$IN/log.csv" > "$IN/crlf.csv"
{ head -2 "$IN/log.csv"; printf '0.0\0004,1,0,0\n'; tail -n +4 "$IN/log.csv"; } > "$IN/nul.csv"
head -c 100000 /dev/urandom > "$IN/random.bin"
mkdir -p "$IN/dir"
# Problem and scenario variants.
problem_with() { sed "$2" "$IN/p.yaml" > "$IN/$1"; }
problem_with p_horizon.yaml 's/horizon: 2000/horizon: 2e9/'
problem_with p_horizon0.yaml 's/horizon: 2000/horizon: 0/'
problem_with p_subnormal.yaml 's/E_B: \[\[0.1\]\]/E_B: [[1e-310]]/'
problem_with p_beyond.yaml 's/E_B: \[\[0.1\]\]/E_B: [[1e400]]/'
problem_with p_nan.yaml 's/E_B: \[\[0.1\]\]/E_B: [[.nan]]/'
problem_with p_nonsym.yaml 's/terminal: 1.0e10/terminal: [[[1, 2, 0], [0, 1, 0], [0, 0, 1]], [[1, 0, 0], [0, 1, 0], [0, 0, 1]]]/'
{ cat "$IN/p.yaml"; printf -- '---\na: 1\n'; } > "$IN/p_two_docs.yaml"
{ cat "$IN/p.yaml"; printf '[1, 2]: 3\n'; } > "$IN/p_seq_key.yaml"
{ cat "$IN/p.yaml"; printf 'unknown_key: 1\n'; } > "$IN/p_unknown.yaml"
{ cat "$IN/p.yaml"; printf 'bad\001key: 1\n'; } > "$IN/p_control_key.yaml"
printf ', [1]]\na: 1\n' > "$IN/p_flow.yaml"
printf 'modes: [1, 2\n' > "$IN/p_syntax.yaml"
printf '42\n' > "$IN/p_scalar.yaml"
: > "$IN/p_empty.yaml"
{ printf '\xEF\xBB\xBF'; cat "$IN/p.yaml"; } > "$IN/p_bom.yaml"
bomb="a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]"
for k in 1 2 3 4 5 6 7 8 9; do
  p="*a$((k - 1))"
  bomb="$bomb"$'\n'"a$k: &a$k [$p, $p, $p, $p, $p, $p, $p, $p, $p, $p]"
done
printf '%s\n' "$bomb" > "$IN/bomb.yaml"
scenario_with() { sed "$2" "$IN/small.yaml" > "$IN/$1"; }
scenario_with sc_samples.yaml 's/^  uncertainty: derived .*/  uncertainty: derived\n  bound: {samples: 2000000000}/'
scenario_with sc_plants.yaml 's/^  plants_per_mode: .*/  plants_per_mode: 1000000000000/'
scenario_with sc_duration.yaml 's/^  duration: 0.5/  duration: 1e9/'
scenario_with sc_horizon.yaml 's/^  horizon: 1500/  horizon: 2000000000/'
scenario_with sc_neg_plants.yaml 's/^  plants_per_mode: .*/  plants_per_mode: -4/'
scenario_with sc_mu_nan.yaml 's/^  mu: 1.0e12 .*/  mu: .nan/'
{ cat "$IN/small.yaml"; printf -- '---\n'; } > "$IN/sc_two_docs.yaml"
"$M" design "$IN/p.yaml" --method lqr --json "$IN/gains.json" --quiet || exit 1
# Gains of the wrong size for the problem (stability --gains).
printf 'gains: [[[1, 2]]]\n' > "$IN/gains_bad.yaml"

# ---- the judge ------------------------------------------------------------------
n=0; pass=0; degraded=0; fail=0
rows=()
# One entry per file below a case directory: type, path and, for a regular file, its checksum.
listing() {
  (cd "$1" && find . -mindepth 1 \( -type f -printf 'f %P ' -exec sh -c 'md5sum < "$0" | cut -c1-32' {} \; \) \
     -o \( -type l -printf 'l %P -> %l\n' \) -o -printf '%y %P\n' | sort)
}

# c CLASS CASE EXIT TEXT MAY_WRITE COMMAND [SETUP]
#   EXIT: the expected exit code; TEXT: a fixed string stderr must contain (for
#   exit 0: stdout or stderr; "" for none); MAY_WRITE: space-separated glob
#   patterns of the paths (relative to the case directory) the command may
#   create or change, a pattern without '*' must be created or changed;
#   COMMAND and SETUP: bash, run in the case directory ($M: mjls, $IN: inputs).
c() {
  local class=$1 name=$2 want=$3 text=$4 may=$5 cmd=$6 setup=${7:-}
  n=$((n + 1))
  local d=$W/case$n
  mkdir -p "$d"
  if [ -n "$setup" ]; then (cd "$d" && eval "$setup") >/dev/null 2>&1; fi
  local before after code start
  before=$(listing "$d")
  start=$(date +%s.%N)
  (cd "$d" && timeout -k 5 "$TIMEOUT" bash -c "$cmd") >"$d.out" 2>"$d.err"
  code=$?
  local seconds
  seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
  after=$(listing "$d")
  local verdict=PASS why=""
  # What changed: entries of `after` not in `before`, and entries that went away.
  local changed gone
  changed=$(comm -13 <(printf '%s\n' "$before") <(printf '%s\n' "$after") | sed -E 's/^. //; s/ .*//')
  gone=$(comm -23 <(printf '%s\n' "$before") <(printf '%s\n' "$after") | sed -E 's/^. //; s/ .*//')
  if [ "$code" -ne "$want" ]; then
    verdict=FAIL
    why="exit $code, expected $want"
    [ "$code" -eq 124 ] && why="timed out after $TIMEOUT s"
    [ "$code" -gt 128 ] && why="killed by signal $((code - 128))"
  elif grep -qE 'AddressSanitizer|LeakSanitizer|runtime error:' "$d.err"; then
    verdict=FAIL
    why="sanitizer: $(grep -m1 -E 'SUMMARY|runtime error' "$d.err" | cut -c1-80)"
  fi
  # A path created, changed or removed must match a pattern of MAY_WRITE.
  local f p ok
  for f in $changed $gone; do
    [ "$verdict" = PASS ] || break
    ok=0
    for p in $may; do [[ $f == $p ]] && ok=1; done
    if [ $ok -eq 0 ]; then
      verdict=FAIL
      if ! printf '%s\n' "$gone" | grep -qxF "$f"; then why="wrote $f"
      elif printf '%s\n' "$changed" | grep -qxF "$f"; then why="changed $f"
      else why="removed $f"; fi
    fi
  done
  for p in $may; do
    [ "$verdict" = PASS ] || break
    [[ $p == *'*'* ]] && continue
    printf '%s\n' "$changed" | grep -qxF "$p" || { verdict=FAIL; why="did not write $p"; }
  done
  if [ "$verdict" = PASS ] && [ "$want" -ne 0 ]; then
    local lines  # warnings may come first; the reason is one line
    lines=$(grep -vc '^warning: ' "$d.err")
    if [ "$lines" -ne 1 ]; then
      verdict=DEGRADED; why="$lines lines on stderr besides warnings"
    elif [ -n "$text" ] && ! grep -qF -- "$text" "$d.err"; then
      verdict=DEGRADED; why="message without '$text'"
    fi
  elif [ "$verdict" = PASS ] && [ -n "$text" ] && ! grep -qF -- "$text" "$d.out" "$d.err"; then
    verdict=DEGRADED; why="output without '$text'"
  fi
  case $verdict in
    PASS) pass=$((pass + 1)) ;;
    DEGRADED) degraded=$((degraded + 1)) ;;
    FAIL) fail=$((fail + 1)) ;;
  esac
  rows+=("$(printf '%3d  %-9s %-16s %-54s %5.1f  %s' "$n" "$verdict" "$class" "$name" "$seconds" "$why")")
  if [ "$verdict" != PASS ]; then
    { echo "--- case $n ($class: $name): $verdict, $why"; echo "command: $cmd"; head -c 600 "$d.err"; } >> "$W/details.txt"
  fi
}

ID="\$M identify --scenario \$IN/s.yaml"
SIM="\$M simulate --scenario \$IN/s.yaml --quiet"
AN="\$M analyze --scenario \$IN/small.yaml --quiet"
REP="\$M reproduce --scenario \$IN/small.yaml --quiet --no-figures --threads 1"
. "$root/scripts/hostile_cases.sh"

# ---- the table -------------------------------------------------------------------
printf '%3s  %-9s %-16s %-54s %5s  %s\n' "#" RESULT CLASS CASE "s" DETAIL
printf '%s\n' "${rows[@]}"
echo "hostile_inputs.sh: $n cases: $pass PASS, $degraded DEGRADED, $fail FAIL ($M)"
if [ -s "$W/details.txt" ]; then cat "$W/details.txt"; fi
if [ $keep -eq 0 ]; then rm -rf "$W"; fi
[ "$fail" -eq 0 ] && [ "$degraded" -eq 0 ]
