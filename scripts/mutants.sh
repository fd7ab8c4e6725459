#!/usr/bin/env bash
# Mutation testing of the mjls suite (issue 29): applies plausible bugs to the
# production code one at a time, rebuilds incrementally, and requires the
# default suite (ctest -LE slow) to fail on each. Not run in CI (it takes about
# 40-60 minutes on two loaded cores); run it after changing a test or the code a mutant sits in.
#
#   scripts/mutants.sh                 every mutant; writes the results into docs/testing.md
#   scripts/mutants.sh C1 I2 ...       only those; their rows in docs/testing.md are replaced
#   scripts/mutants.sh --check         only checks that every patch applies (no build)
#   scripts/mutants.sh --no-baseline   skips the run of the unmutated suite
#   scripts/mutants.sh --refresh-doc   fills the doc's "first failing test" from the last run's logs
#
# Environment: MJLS_MUTANTS_BUILD (a configured build directory, default build/release),
# MJLS_MUTANTS_JOBS (default 2), MJLS_MUTANTS_DOC (default docs/testing.md).
# Each patch replaces one exact string that must occur exactly once in its file
# (else the script stops: the code moved, the mutant must be updated). The
# source is restored on every exit (trap), and rebuilt once at the end.
# Exit status: 0 every mutant killed, 1 a mutant survived or did not build,
# 2 bad usage or a failing unmutated suite.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MJLS_MUTANTS_BUILD:-$ROOT/build/release}"
JOBS="${MJLS_MUTANTS_JOBS:-2}"
DOC="${MJLS_MUTANTS_DOC:-$ROOT/docs/testing.md}"
LOGS="$BUILD/mutants"

IDS=() LIBS=() FILES=() OLDS=() NEWS=() WHATS=()
mutant() { IDS+=("$1"); LIBS+=("$2"); FILES+=("$3"); OLDS+=("$4"); NEWS+=("$5"); WHATS+=("$6"); }

# ---- the mutants: id, library, file, exact original text, replacement, what it models
mutant C1 core core/src/recursion_driver.h \
  'Psi += chain.p(i, j) * P[j];' 'Psi += chain.p(j, i) * P[j];' \
  'transposed chain in the Riccati coupling Ψ_i = Σ_j p_ij P_j (eq. 4)'
mutant C2 core core/src/stability.cc \
  'T.block(j * n2, i * n2, n2, n2) = chain.p(i, j) * kron;' \
  'T.block(j * n2, i * n2, n2, n2) = chain.p(j, i) * kron;' \
  'transposed chain in the n²-form second-moment operator 𝒯 (core::SecondMomentOperator)'
mutant C3 core core/src/markov_chain.cc \
  'const double leave = sample_time / d;' 'const double leave = sample_time / (d + sample_time);' \
  'off-by-one: a mean dwell converted to a per-step chain counts one sample too many'
mutant C4 core core/src/stability.cc \
  'const double band = tolerance + radius_bound;' 'const double band = 100 * tolerance + radius_bound;' \
  'changed tolerance: the undecided band of a radius verdict 100 × wider'
mutant H2 hri hri/src/srpar.cc \
  ' + rn * r.K_s * r.C_m / M;' ';' \
  'dropped motor-damping term rn·K_s·C_m/M of the SRPAR input matrix'
mutant H3 hri hri/src/srpar.cc \
  'return plant.F + plant.B * K + c * plant.B_r' 'return plant.F - plant.B * K + c * plant.B_r' \
  'wrong gain sign convention in the impedance closed loop (F − BK)'
mutant I1 identification identification/src/load_model.h \
  'return (u - C * w - K * p) * inv_J;' 'return (u - C * w - 1.01 * K * p) * inv_J;' \
  '1 % stiffness error in the load model shared by the log generator and the fitter'
mutant I2 identification identification/src/transition_estimate.cc \
  'e.counts(log.mode[k - 1] - 1, log.mode[k] - 1) += 1.0;' \
  'e.counts(log.mode[k] - 1, log.mode[k - 1] - 1) += 1.0;' \
  'transposed transition counts (to, from) in the chain estimated from labels'
mutant T1 tuning tuning/src/tune.cc \
  'if (better) best_ = &stored;' 'if (better && best_ == nullptr) best_ = &stored;' \
  'best-point bookkeeping: the best stays the first feasible point (the start)'
mutant O1 io io/src/scenario_file.cc \
  'out[1] = ReadDouble(node[1], where + "[1]");' 'out[1] = ReadDouble(node[0], where + "[1]");' \
  'io parsing: the upper end of a [lo, hi] range read from the lower entry'

usage() { sed -n '2,19p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 2; }

CHECK_ONLY=0 BASELINE=1 REFRESH=0 SELECTED=()
for arg in "$@"; do
  case "$arg" in
    --check) CHECK_ONLY=1 ;;
    --no-baseline) BASELINE=0 ;;
    --refresh-doc) REFRESH=1 ;;
    -h|--help) usage ;;
    -*) echo "mutants.sh: unknown option $arg" >&2; usage ;;
    *) SELECTED+=("$arg") ;;
  esac
done
for id in "${SELECTED[@]+"${SELECTED[@]}"}"; do
  [[ " ${IDS[*]} " == *" $id "* ]] || { echo "mutants.sh: no mutant $id (have: ${IDS[*]})" >&2; exit 2; }
done
FULL=$(( ${#SELECTED[@]} == 0 ))

# ---- applying and restoring
BACKUP="" TARGET=""
restore() {
  if [[ -n "$TARGET" ]]; then
    cat "$BACKUP" >"$TARGET"  # new mtime: the next build recompiles what the mutant touched
    rm -f "$BACKUP"
    TARGET=""
  fi
}
trap 'restore' EXIT
trap 'restore; echo "mutants.sh: interrupted; source restored (build/ holds mutant objects until the next build)" >&2; exit 130' INT TERM HUP

# apply FILE OLD NEW: replaces the one occurrence of OLD; fails unless there is exactly one.
apply() {
  BACKUP="$(mktemp)"
  cp "$ROOT/$1" "$BACKUP"
  TARGET="$ROOT/$1"
  python3 - "$ROOT/$1" "$2" "$3" <<'EOF'
import sys
path, old, new = sys.argv[1:4]
text = open(path, encoding="utf-8").read()
n = text.count(old)
if n != 1:
    sys.exit(f"mutants.sh: {path}: expected the text once, found it {n} times: {old}")
open(path, "w", encoding="utf-8").write(text.replace(old, new))
EOF
}

build() { cmake --build "$BUILD" -j "$JOBS" >"$1" 2>&1; }
# In declaration order (core's unit tests first), not by the last run's costs (the long
# end-to-end tests first): a mutant is then usually killed within seconds.
suite() {
  rm -f "$BUILD/Testing/Temporary/CTestCostData.txt"
  ctest --test-dir "$BUILD" -LE slow -j "$JOBS" --stop-on-failure --timeout 900 >"$1" 2>&1
}
first_failure() {  # the first failing test's name in a ctest log ("\t 23 - Name (Failed)")
  sed -n 's/^[[:space:]]*[0-9]* - \([^ ]*\) (.*/\1/p' "$1" | head -n 1
}

if (( REFRESH )); then
  python3 - "$DOC" "$LOGS" <<'EOF'
import os, re, sys
doc, logs = sys.argv[1:3]
text = open(doc, encoding="utf-8").read()
def fill(m):
    cells = m.group(0).split("|")
    log = os.path.join(logs, cells[1].strip() + ".test.log")
    if cells[5].strip() == "killed" and not cells[6].strip() and os.path.exists(log):
        found = re.search(r"^\s*\d+ - (\S+) \(", open(log, encoding="utf-8").read(), re.M)
        if found:
            cells[6] = f" `{found.group(1)}` "
    return "|".join(cells)
open(doc, "w", encoding="utf-8").write(re.sub(r"^\| [A-Z]\d+ \|.*$", fill, text, flags=re.M))
EOF
  exit 0
fi

if (( CHECK_ONLY )); then
  for k in "${!IDS[@]}"; do
    apply "${FILES[$k]}" "${OLDS[$k]}" "${NEWS[$k]}" || exit 2
    restore
    echo "${IDS[$k]}: applies (${FILES[$k]})"
  done
  exit 0
fi

[[ -f "$BUILD/CMakeCache.txt" ]] || { echo "mutants.sh: $BUILD is not a configured build (cmake --preset release)" >&2; exit 2; }
mkdir -p "$LOGS"
start_all=$(date +%s)
if (( BASELINE )); then
  echo "baseline: building and running the unmutated suite"
  build "$LOGS/baseline.build.log" || { echo "mutants.sh: the unmutated tree does not build ($LOGS/baseline.build.log)" >&2; exit 2; }
  suite "$LOGS/baseline.test.log" || { echo "mutants.sh: the unmutated suite fails ($LOGS/baseline.test.log)" >&2; exit 2; }
fi

# The doc's section: a full run rewrites the table; a run of some mutants (after a new
# test for a survivor) replaces their rows and records the rerun under the full run.
# write_doc MODE: 1 a finished full run, p a full run in progress (after each mutant),
# 0 a run of some mutants.
write_doc() {
  commit="$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  git -C "$ROOT" diff --quiet HEAD -- . ':!docs/testing.md' 2>/dev/null || commit="$commit + local changes"
  rows="$(mktemp)"
  printf '%s\n' "${ROWS[@]}" >"$rows"
  local minutes=$(( ($(date +%s) - start_all + 59) / 60 ))
  python3 - "$DOC" "$rows" "$1" "$JOBS" "$minutes" "$commit" "$(nproc)" "$BASELINE" "${IDS[*]}" \
  "$(date -u '+%Y-%m-%d %H:%M UTC')" <<'EOF'
import os, re, sys
doc, rows_file, full, jobs, minutes, commit, cores, baseline, order, now = sys.argv[1:11]
progress = full == "p"
full = full in ("1", "p")
new = {r.split("|")[1].strip(): r for r in open(rows_file, encoding="utf-8").read().splitlines() if r}
text = open(doc, encoding="utf-8").read() if os.path.exists(doc) else "# Testing\n\n"
pattern = re.compile(r"<!-- BEGIN mutants.sh.*?<!-- END mutants.sh -->\n", re.S)
old = pattern.search(text)
rows, full_line, reruns = {}, None, []
if old and not full:
    lines = old.group(0).splitlines()
    for n, line in enumerate(lines):
        if line.startswith("| ") and not line.startswith("| id ") and line.split("|")[1].strip():
            rows[line.split("|")[1].strip()] = line
        elif line.startswith("Last full run:"):
            full_line = line
            if n + 1 < len(lines) and lines[n + 1].startswith("`scripts/mutants.sh`:"):  # an older layout
                full_line += " " + re.sub(r"\*\*\d+ of \d+ killed\*\* ", "", lines[n + 1])
        elif line.startswith("Rerun:"):
            reruns.append(line)
if not full and full_line is None:
    sys.exit("mutants.sh: no full run in " + doc + " to update (run every mutant first)")
rows_before = dict(rows)
rows.update(new)
ordered = [rows[i] for i in order.split() if i in rows]
killed = sum(1 for r in ordered if r.split("|")[5].strip() == "killed")
if progress:
    full_line = (f"Full run in progress: {len(new)} of {len(order.split())} mutants run in {minutes} min "
                 f"(at {now}, commit {commit}, {cores} cores).")
elif full:
    full_line = (f"Last full run: {now}, commit {commit}, {cores} cores, {minutes} min "
                 f"(unmutated suite run first: {'yes' if baseline == '1' else 'no'}).")
else:
    was = [f"{i} ({rows_before[i].split('|')[5].strip()} before)" if i in rows_before else i for i in new]
    reruns.append(f"Rerun: {', '.join(was)} at {now}, commit {commit}, {minutes} min.")
section = "\n".join([
    "<!-- BEGIN mutants.sh: this section is written by scripts/mutants.sh; do not edit by hand -->",
    "## Mutation testing", "",
    "`scripts/mutants.sh` applies each mutant below to the production code alone, rebuilds",
    f"incrementally and runs `ctest -LE slow -j {jobs} --stop-on-failure`; a mutant is killed when",
    "the suite fails. It is not run in CI (too slow: 40-60 minutes on two loaded cores); run it after",
    "changing a test or the code a mutant sits in (`scripts/mutants.sh ID...` reruns some and updates",
    "their rows). It exits non-zero if any mutant it ran survived.", "",
    full_line, *reruns, "",
    f"**{killed} of {len(ordered)} mutants killed.**", "",
    "| id | library | file | mutation | result | first failing test | time |",
    "|---|---|---|---|---|---|---|", *ordered,
    "<!-- END mutants.sh -->", ""])
text = pattern.sub(lambda m: section, text) if old else text.rstrip("\n") + "\n\n" + section
open(doc, "w", encoding="utf-8").write(text)
EOF
  rm -f "$rows"
}

ROWS=() killed=0 total=0 bad=0
for k in "${!IDS[@]}"; do
  id="${IDS[$k]}"
  if (( ! FULL )) && [[ " ${SELECTED[*]} " != *" $id "* ]]; then continue; fi
  total=$((total + 1))
  t0=$(date +%s)
  apply "${FILES[$k]}" "${OLDS[$k]}" "${NEWS[$k]}" || exit 2
  if ! build "$LOGS/$id.build.log"; then
    result="did not build" by="" bad=$((bad + 1))
  elif suite "$LOGS/$id.test.log"; then
    result="SURVIVED" by="" bad=$((bad + 1))
  else
    result="killed" by="$(first_failure "$LOGS/$id.test.log")" killed=$((killed + 1))
  fi
  restore
  secs=$(( $(date +%s) - t0 ))
  printf '%-3s %-15s %-14s %4ds  %s\n' "$id" "${LIBS[$k]}" "$result" "$secs" "$by"
  ROWS+=("| $id | ${LIBS[$k]} | \`${FILES[$k]}\` | ${WHATS[$k]} | $result | ${by:+\`$by\`} | $secs s |")
  if (( FULL )); then write_doc p; fi
done

echo "rebuilding the restored source"
build "$LOGS/restored.build.log" || echo "mutants.sh: warning: the restored tree did not rebuild ($LOGS/restored.build.log)" >&2
minutes=$(( ($(date +%s) - start_all + 59) / 60 ))
echo "killed $killed of $total mutants in $minutes min"

write_doc "$FULL"
echo "updated $DOC"
(( bad == 0 ))
