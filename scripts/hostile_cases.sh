# The cases of scripts/hostile_inputs.sh (sourced by it; see there for the
# judge). c CLASS CASE EXIT TEXT MAY_WRITE COMMAND [SETUP]

# ---- bug 1: identify on huge finite values: exit 3 with the reason, no --scenario-out
for f in force_1e300 force_1e160 force_neg_1e300 phi_1e300; do
  c bug1-huge "identify ${f/_/ = }" 3 "numerical failure" "" "$ID --quiet \$IN/$f.csv --scenario-out id.yaml"
done
c bug1-huge "identify F_s = 1e300, --json kept, no scenario" 3 "--scenario-out not written" "o.json" \
  "$ID --quiet \$IN/force_1e300.csv --json o.json --scenario-out id.yaml"

# ---- bug 2: devices, FIFOs and symlinks are written through, never replaced
c bug2-special "design --json onto a FIFO" 0 "" "got" \
  "cat pipe > got & \$M design \$IN/p.yaml --quiet --json pipe; code=\$?; wait; exit \$code" 'mkfifo pipe'
c bug2-special "analyze --csv onto a FIFO" 0 "" "got" \
  "cat pipe > got & $AN --plants 2 --csv pipe; code=\$?; wait; exit \$code" 'mkfifo pipe'
c bug2-special "simulate --log onto a FIFO" 0 "" "got" \
  "cat pipe > got & $SIM --log pipe --duration 1; code=\$?; wait; exit \$code" 'mkfifo pipe'
if [ "$(id -u)" -eq 0 ]; then
  c bug2-special "design --json onto a device node (mknod)" 0 "" "" \
    "\$M design \$IN/p.yaml --quiet --json null && test -c null" 'mknod null c 1 3'
  c bug2-special "identify --json onto a device node" 0 "" "" \
    "$ID --quiet \$IN/log.csv --json null && test -c null" 'mknod null c 1 3'
fi
c bug2-special "design --json /dev/stdout" 0 '"mss_spectral_radius"' "" "\$M design \$IN/p.yaml --quiet --json /dev/stdout"
c bug2-special "design --json onto a symlink" 0 "" "real/d.json" \
  "\$M design \$IN/p.yaml --quiet --json link.json && test -L link.json" 'mkdir real && echo old > real/d.json && ln -s real/d.json link.json'
c bug2-special "design --json onto a dangling symlink" 0 "" "real/d.json" \
  "\$M design \$IN/p.yaml --quiet --json link.json && test -L link.json" 'mkdir real && ln -s real/d.json link.json'
c bug2-special "design --json onto a symlink to a directory" 2 "--json" "" \
  "\$M design \$IN/p.yaml --quiet --json link" 'mkdir real && ln -s real link'
c bug2-special "design --json onto a symlink loop" 2 "cannot write a:" "" \
  "\$M design \$IN/p.yaml --quiet --json a" 'ln -s b a && ln -s a b'
c bug2-special "tune --out onto a symlink (history beside)" 2 "--out" "" \
  "\$M tune --scenario \$IN/small.yaml --quiet --plants 2 --max-evals 2 --out link/x.yaml" 'ln -s missing link'

# ---- bug 3: a command's outputs as a set; nothing written when one cannot be
c bug3-set "analyze --json ok --csv under a file" 2 "file/a.csv" "" "$AN --plants 2 --json a.json --csv file/a.csv" 'echo x > file'
c bug3-set "analyze --json ok --mat under a file" 2 "file/a.mat" "" "$AN --plants 2 --json a.json --mat file/a.mat" 'echo x > file'
c bug3-set "design --json ok --mat in /proc" 2 "/proc/" "" "\$M design \$IN/p.yaml --quiet --json a.json --mat /proc/a.mat"
c bug3-set "calibrate --no-fit --json ok --scenario-out bad" 2 "file/s.yaml" "" \
  "\$M calibrate --no-fit --quiet --json a.json --scenario-out file/s.yaml" 'echo x > file'
c bug3-set "identify --json ok --scenario-out bad" 2 "file/s.yaml" "" \
  "$ID --quiet \$IN/log.csv --json a.json --scenario-out file/s.yaml" 'echo x > file'
c bug3-set "identify --json ok --mat bad" 2 "file/a.mat" "" "$ID --quiet \$IN/log.csv --json a.json --mat file/a.mat" 'echo x > file'
c bug3-set "tune --out ok --json bad" 2 "file/t.json" "" \
  "\$M tune --scenario \$IN/small.yaml --quiet --plants 2 --max-evals 2 --out t.yaml --json file/t.json" 'echo x > file'
c bug3-set "tune --out ok --history bad" 2 "file/h.csv" "" \
  "\$M tune --scenario \$IN/small.yaml --quiet --plants 2 --max-evals 2 --out t.yaml --history file/h.csv" 'echo x > file'
c bug3-set "reproduce --out under a file" 2 "file/out" "" "$REP --out file/out" 'echo x > file'
c bug3-set "reproduce --out in /proc" 2 "/proc/" "" "$REP --out /proc/mjls-out"
c bug3-set "reproduce over a directory of other files" 2 "no results.json" "" "$REP --out out" 'mkdir out && echo mine > out/notes.txt'
c bug3-set "reproduce over an earlier run (swapped in)" 0 "" "out/*" \
  "$REP --out out && ! ls -a | grep -q staging" 'mkdir out && echo "{}" > out/results.json && echo stale > out/old.csv'
c bug3-set "SIGTERM during reproduce's write phase" 0 "" "" \
  "MJLS_TEST_WRITE_DELAY_MS=150 TMPDIR=\$PWD/t $REP --out out & pid=\$!; until ls -a | grep -q staging; do sleep 0.05; done; sleep 0.3; kill -TERM \$pid; wait \$pid; test \$? -eq 143 && test \"\$(cat out/results.json)\" = '{}' && ! ls -a | grep -q staging && test -z \"\$(ls t)\"" \
  'mkdir out t && echo "{}" > out/results.json'
c bug3-set "SIGINT during design's write (slowed)" 0 "" "" \
  "MJLS_TEST_WRITE_DELAY_MS=400 \$M design \$IN/p.yaml --quiet --json a.json --mat a.mat & pid=\$!; until ls -a | grep -q tmp; do sleep 0.02; done; kill -INT \$pid; wait \$pid; test \$? -eq 130"
c bug3-set "SIGTERM during analyze's write (slowed)" 0 "" "" \
  "MJLS_TEST_WRITE_DELAY_MS=400 $AN --plants 2 --json a.json --csv a.csv & pid=\$!; until ls -a | grep -q tmp; do sleep 0.02; done; kill -TERM \$pid; wait \$pid; test \$? -eq 143"

# ---- bug 4: threads
c bug4-threads "analyze --threads 10000 (capped, warned)" 0 "warning: --threads 10000 is above the" "" "$AN --plants 2 --threads 10000"
c bug4-threads "identify --threads 10000 (capped, warned)" 0 "is above the" "" "$ID --quiet \$IN/log.csv --threads 10000"
for cmd in "analyze --threads 0" "analyze --threads -1" "identify --threads 0 \$IN/log.csv" "reproduce --threads -1" \
           "calibrate --threads 0" "tune --out t.yaml --threads -2" "analyze --threads 1.5"; do
  c bug4-threads "${cmd/ \$IN\/log.csv/}" 2 "--threads" "" "\$M $cmd --scenario \$IN/small.yaml"
done
if ! grep -q __asan_init "$M" 2>/dev/null; then
  c bug4-threads "a thread that cannot be created (ulimit)" 3 "resource failure" "" \
    "ulimit -s 3000000; ulimit -v 4000000; $AN --plants 2 --threads 2"
fi

# ---- bug 5: TMPDIR reaches no shell (gnuplot is run with an argument vector)
if command -v gnuplot >/dev/null; then
  c bug5-shell "reproduce with an apostrophe and \$() in TMPDIR" 0 "" "out out/* t/*" \
    "TMPDIR=\"\$PWD/t/x'\\\$(touch pwned)'y\" \$M reproduce --scenario \$IN/small.yaml --quiet --threads 1 --out out; code=\$?; test ! -e pwned && exit \$code" \
    "mkdir -p \"t/x'\\\$(touch pwned)'y\""
fi

# ---- bug 6: caps checked before allocating (exit 2 naming the field)
LIM="ulimit -v 2000000 2>/dev/null;"
LIM1G="ulimit -v 1000000 2>/dev/null;"
grep -q __asan_init "$M" 2>/dev/null && LIM="" && LIM1G=""
c bug6-caps "identify --modes 2000000000" 2 "num_modes" "" "$LIM $ID \$IN/log.csv --modes 2000000000"
c bug6-caps "identify --modes 101" 2 "num_modes" "" "$ID \$IN/log.csv --modes 101"
c bug6-caps "simulate --gaps 1e9" 2 "gaps" "" "$LIM $SIM --log l.csv --gaps 1000000000"
c bug6-caps "simulate --duration 1e12" 2 "above the cap" "" "$LIM $SIM --log l.csv --duration 1e12"
c bug6-caps "simulate --sample-rate 1e12" 2 "above the cap" "" "$LIM $SIM --log l.csv --sample-rate 1e12"
c bug6-caps "simulate --gap-duration 1e12 --gaps 2" 2 "above the cap" "" "$LIM $SIM --log l.csv --gaps 2 --gap-duration 1e12"
c bug6-caps "design horizon: 2e9" 2 "horizon" "" "\$M design \$IN/p_horizon.yaml"
c bug6-caps "analyze rr.bound.samples: 2e9" 2 "rr.bound.samples" "" "$LIM \$M analyze --scenario \$IN/sc_samples.yaml --quiet"
c bug6-caps "analyze plants_per_mode: 1e12" 2 "plants_per_mode" "" "$LIM \$M analyze --scenario \$IN/sc_plants.yaml --quiet"
c bug6-caps "analyze --plants 2000000000" 2 "--plants: expected at most 333333333" "" "$LIM $AN --plants 2000000000"
c bug6-caps "analyze --grid 100000,100000" 2 "--grid: expected at most 1e+06 points" "" "$LIM $AN --grid 100000,100000"
c bug6-caps "reproduce simulation.duration: 1e9" 2 "simulation.duration" "" "$LIM \$M reproduce --scenario \$IN/sc_duration.yaml --quiet --no-figures --out out"
c bug6-caps "analyze lqr.horizon: 2e9" 2 "horizon" "" "$LIM \$M analyze --scenario \$IN/sc_horizon.yaml --quiet"
c bug6-caps "calibrate --horizon 2000000000" 2 "horizon" "" "$LIM \$M calibrate --no-fit --quiet --horizon 2000000000"
c bug6-caps "calibrate --max-horizon 2000000000" 2 "horizon" "" "$LIM \$M calibrate --quiet --fit-horizon --max-horizon 2000000000"
c bug6-caps "YAML alias bomb (1e9 nodes)" 2 "anchors and aliases" "" "$LIM \$M design \$IN/bomb.yaml"
c bug6-caps "scenario alias bomb" 2 "anchors and aliases" "" "$LIM \$M analyze --scenario \$IN/bomb.yaml"

# ---- bug 7: no silent wrong output
for v in inf -inf nan 1e400; do
  c bug7-silent "simulate --excitation $v" 2 "--excitation" "" "$SIM --log l.csv --excitation $v"
done
c bug7-silent "design rr: non-symmetric terminal" 2 "symmetric" "" "\$M design \$IN/p_nonsym.yaml --method rr --json d.json"
c bug7-silent "design lqr: non-symmetric terminal" 2 "symmetric" "" "\$M design \$IN/p_nonsym.yaml --method lqr --json d.json"
c bug7-silent "design: E_B NaN" 2 "E_B" "" "\$M design \$IN/p_nan.yaml --method rr --json d.json"
c bug7-silent "analyze: rr.mu NaN" 2 "mu" "" "\$M analyze --scenario \$IN/sc_mu_nan.yaml --controller rr --quiet"
c bug7-silent "identify: a log with inf" 2 "phi_l" "" "$ID \$IN/phi_inf.csv"
c bug7-silent "identify: a value beyond a double" 2 "1e400" "" "$ID \$IN/force_1e400.csv"

# ---- exit codes: every output that cannot be written is exit 2 naming the path
for cmd in "design \$IN/p.yaml --json nodir/a.json" "analyze --plants 2 --json nodir/a.json" \
           "calibrate --no-fit --json nodir/a.json" "identify \$IN/log.csv --scenario \$IN/s.yaml --json nodir/a.json" \
           "simulate --log nodir/l.csv" "tune --out nodir/t.yaml" "export --problem nodir/p.yaml" \
           "stability \$IN/p.yaml --gains \$IN/gains.json --json nodir/s.json"; do
  c exit-codes "${cmd%% *} into a missing directory" 2 "nodir/" "" "\$M $cmd --quiet"
done
c exit-codes "reproduce --out below missing directories (refused, none made)" 2 "does not exist" "" "$REP --out nodir/sub/out"
c exit-codes "design --json ./nodir/a.json (refused, none made)" 2 "directory ./nodir does not exist" "" "\$M design \$IN/p.yaml --json ./nodir/a.json"
c exit-codes "analyze --json into a missing absolute directory" 2 "does not exist" "" "$AN --plants 2 --json \$PWD/nodir/x/a.json"
c exit-codes "design --json is a directory" 2 "--json" "" "\$M design \$IN/p.yaml --json d" 'mkdir d'
c exit-codes "analyze --json ok --csv /dev/full (device first: no out.json)" 2 "/dev/full" "" \
  "$AN --plants 2 --grid 2,2 --json out.json --csv /dev/full"
c exit-codes "a self-referential YAML alias" 2 "refers to itself" "" "\$M design a.yaml" "printf 'transition: &a [*a]\\n' > a.yaml"
c same-path "tune --history = --scenario" 2 "--history" "" \
  "\$M tune --scenario s.yaml --plants 2 --max-evals 1 --out t.yaml --history s.yaml --quiet" 'cp $IN/small.yaml s.yaml'
c exit-codes "design --json in /sys" 2 "/sys/" "" "\$M design \$IN/p.yaml --json /sys/a.json"
c exit-codes "an unknown flag" 2 "--frobnicate" "" "\$M design \$IN/p.yaml --frobnicate"
c exit-codes "an unknown subcommand" 2 "frobnicate" "" "\$M frobnicate"
c exit-codes "a missing input file" 2 "missing.yaml" "" "\$M design missing.yaml"
c exit-codes "identify of a missing log" 2 "missing.csv" "" "$ID missing.csv"
c exit-codes "stability: gains of the wrong size" 2 "gains" "" "\$M stability \$IN/p.yaml --gains \$IN/gains_bad.yaml"

# ---- an output equal to an input, or two outputs to one path
c same-path "design --json = the problem" 2 "same file as input" "" "\$M design p.yaml --json p.yaml" 'cp $IN/p.yaml .'
c same-path "design --json = a hard link to the problem" 2 "same file as input" "" "\$M design p.yaml --json h.yaml" 'cp $IN/p.yaml . && ln p.yaml h.yaml'
c same-path "design --json = a symlink to the problem" 2 "same file as input" "" "\$M design p.yaml --json l.yaml" 'cp $IN/p.yaml . && ln -s p.yaml l.yaml'
c same-path "identify --json = the log" 2 "same file as input" "" "$ID log.csv --json log.csv" 'cp $IN/log.csv .'
c same-path "identify --scenario-out = --scenario" 2 "same file as input" "" "\$M identify \$IN/log.csv --scenario s.yaml --scenario-out s.yaml" 'cp $IN/s.yaml .'
c same-path "simulate --log = --scenario" 2 "same file as input" "" "\$M simulate --scenario s.yaml --log s.yaml" 'cp $IN/s.yaml .'
c same-path "tune --out = --scenario" 2 "same file as input" "" "\$M tune --scenario s.yaml --out s.yaml" 'cp $IN/small.yaml s.yaml'
c same-path "calibrate --scenario-out = --scenario" 2 "same file as input" "" "\$M calibrate --no-fit --scenario s.yaml --scenario-out s.yaml" 'cp $IN/small.yaml s.yaml'
c same-path "export --problem = --scenario" 2 "same file as input" "" "\$M export --scenario s.yaml --problem s.yaml" 'cp $IN/small.yaml s.yaml'
c same-path "analyze --json = --csv (./x)" 2 "--csv" "" "$AN --plants 2 --json x --csv ./x"
c same-path "identify --json = --mat" 2 "--mat" "" "$ID \$IN/log.csv --json x --mat x"
c same-path "reproduce --out = the scenario's directory" 2 "" "" "\$M reproduce --scenario s.yaml --quiet --no-figures --out ." 'cp $IN/small.yaml s.yaml'
c same-path "identify: the same log twice (symlink)" 2 "given twice" "" "$ID \$IN/log.csv b.csv" 'ln -s $IN/log.csv b.csv'
c same-path "identify: the same log twice (path)" 2 "given twice" "" "$ID \$IN/log.csv \$IN/../in/log.csv"

# ---- zero, negative and NaN flags are refused, not replaced by defaults
for flag in "analyze --plants 0" "analyze --plants -3" "analyze --plants nan" "analyze --grid 0,2" "analyze --grid 2,-1" \
            "calibrate --no-fit --horizon 0" "calibrate --no-fit --horizon -5" "calibrate --multistarts 0" \
            "calibrate --bound-factor nan" "calibrate --max-iterations 0" "tune --out t.yaml --plants 0" \
            "tune --out t.yaml --max-evals 0" "tune --out t.yaml --max-seconds -1" "tune --out t.yaml --starts 0" \
            "identify \$IN/log.csv --gap-factor nan" "identify \$IN/log.csv --gap-factor 0" "identify \$IN/log.csv --substeps 0" \
            "identify \$IN/log.csv --modes -1" "identify \$IN/log.csv --bootstrap 1" \
            "design \$IN/p.yaml --stability-tolerance nan" "design \$IN/p.yaml --stability-tolerance -1"; do
  name=${flag/\$IN\/log.csv /}
  c flags "${name/\$IN\/p.yaml /}" 2 "" "" "\$M $flag --quiet"
done
for flag in "--sample-rate -5" "--sample-rate nan" "--sample-rate 0" "--sample-rate inf" "--seed -1" "--duration 0" \
            "--duration -1" "--duration nan" "--gaps -1" "--segment-min 0" "--segment-min 3 --segment-max 1" \
            "--f-min 20 --f-max 1" "--phi-noise -1" "--force-noise nan" "--outlier-rate 2" "--initial-mode 9"; do
  c flags "simulate $flag" 2 "" "" "$SIM --log l.csv $flag"
done

# ---- identify on unidentifiable data: exit 3 with the reason, no --scenario-out
c unidentifiable "F_s = 0 (no input)" 3 "" "" "$ID --quiet \$IN/force_zero.csv --scenario-out id.yaml"
c unidentifiable "F_s constant" 3 "" "" "$ID --quiet \$IN/force_const.csv --scenario-out id.yaml"
c unidentifiable "phi_l pure noise" 3 "" "" "$ID --quiet \$IN/noise.csv --scenario-out id.yaml"
c unidentifiable "F_s = 1e155" 3 "" "" "$ID --quiet \$IN/force_1e155.csv --scenario-out id.yaml"
c unidentifiable "too few samples of a mode" 2 "too little data" "" "$ID \$IN/log.csv --modes 3"

# ---- input files: messages naming the file and the place
c messages "a non-string YAML key" 2 "expected a key name, got a sequence" "" "\$M design \$IN/p_seq_key.yaml"
c messages "an unknown problem key" 2 "unknown_key" "" "\$M design \$IN/p_unknown.yaml"
c messages "a control character in a YAML key" 2 "\\x01" "" "\$M design \$IN/p_control_key.yaml"
c messages "a directory as problem file" 2 "is a directory" "" "\$M design \$IN/dir"
c messages "a directory as scenario" 2 "is a directory" "" "\$M analyze --scenario \$IN/dir"
c messages "a directory as log" 2 "is a directory" "" "$ID \$IN/dir"
c messages "a second YAML document (problem)" 2 "one YAML document" "" "\$M design \$IN/p_two_docs.yaml"
c messages "a second YAML document (scenario)" 2 "one YAML document" "" "\$M analyze --scenario \$IN/sc_two_docs.yaml"
c messages "yaml-cpp's endless flow text (fuzz finding)" 2 "one YAML document" "" "\$M design \$IN/p_flow.yaml"
c messages "a YAML syntax error" 2 "p_syntax.yaml" "" "\$M design \$IN/p_syntax.yaml"
c messages "a YAML scalar as problem" 2 "p_scalar.yaml" "" "\$M design \$IN/p_scalar.yaml"
c messages "an empty problem file" 2 "p_empty.yaml" "" "\$M design \$IN/p_empty.yaml"
c messages "random bytes as problem" 2 "random.bin" "" "\$M design \$IN/random.bin"
c messages "random bytes as log" 2 "random.bin" "" "$ID \$IN/random.bin"
c messages "a BOM in a YAML file (accepted)" 0 "" "" "\$M design \$IN/p_bom.yaml --quiet"
c messages "a subnormal in YAML (accepted)" 0 "" "" "\$M design \$IN/p_subnormal.yaml --method rr --quiet"
c messages "a number beyond a double in YAML" 2 "1e400 is beyond the range of a double" "" "\$M design \$IN/p_beyond.yaml --method rr"
c messages "horizon: 0" 2 "horizon" "" "\$M design \$IN/p_horizon0.yaml"
c messages "negative plants_per_mode" 2 "plants_per_mode" "" "\$M analyze --scenario \$IN/sc_neg_plants.yaml --quiet"
c messages "a BOM in a CSV log (accepted)" 0 "" "" "$ID --quiet \$IN/bom.csv"
c messages "CRLF line ends in a CSV log (accepted)" 0 "" "" "$ID --quiet \$IN/crlf.csv"
c messages "subnormal values in a CSV log (accepted)" 0 "" "" "$ID --quiet \$IN/subnormal.csv"
c messages "a NUL byte in a CSV log" 2 "nul.csv:3: a NUL byte" "" "$ID \$IN/nul.csv"
c messages "an empty CSV log" 2 "empty.csv" "" "$ID \$IN/empty.csv"
c messages "a CSV log with a header only" 2 "header_only.csv" "" "$ID \$IN/header_only.csv"
c messages "a missing required column" 2 "F_s" "" "$ID \$IN/no_force.csv"
c messages "a column named twice" 2 "phi_l" "" "$ID \$IN/twice_column.csv"
c messages "a short row" 2 "short_row.csv:3" "" "$ID \$IN/short_row.csv"
c messages "text in a numeric column" 2 "text_value.csv:3" "" "$ID \$IN/text_value.csv"
c messages "t not increasing" 2 "t_repeated.csv:4" "" "$ID \$IN/t_repeated.csv"
c messages "a mode label outside 1..s" 2 "mode_7.csv" "" "$ID \$IN/mode_7.csv --modes 2"
c messages "a mode label that is not an integer" 2 "mode_half.csv:3" "" "$ID \$IN/mode_half.csv"
c messages "control characters in a CSV header" 2 "missing required column 'F_s'" "" "$ID \$IN/control_header.csv"
c messages "control characters in a flag value" 2 "\\n" "" "\$M design \$IN/p.yaml --method \"\$(printf 'rr\\nx\\033')\""
c messages "a bad --columns map" 2 "--columns" "" "$ID \$IN/log.csv --columns t"
c messages "a bad --loss" 2 "--loss" "" "$ID \$IN/log.csv --loss square"

# ---- issue 26, degraded items and fuzz findings
long=$(printf 'a%.0s' $(seq 250))
c issue26 "design --json a 255-byte file name (temporary fits NAME_MAX)" 0 "" "$long.json" \
  "\$M design \$IN/p.yaml --quiet --json $long.json"
c issue26 "analyze --json/--csv 253/254-byte names with one start" 0 "" "${long:1}.csv ${long:1}.json" \
  "$AN --plants 2 --grid 2,2 --json ${long:1}.json --csv ${long:1}.csv"
mkdir -p "$IN/badgnuplot"  # answers --version, fails on every script
printf '#!/bin/sh\n[ "$1" = --version ] && { echo "gnuplot 5.4"; exit 0; }\necho "line 3: broken" >&2\nexit 1\n' \
  > "$IN/badgnuplot/gnuplot"
chmod +x "$IN/badgnuplot/gnuplot"
c issue26 "reproduce with a gnuplot that fails: exit 3, one line, no out" 3 "gnuplot failed on figures/" "" \
  "PATH=\"\$IN/badgnuplot:\$PATH\" \$M reproduce --scenario \$IN/small.yaml --quiet --threads 1 --out out"
printf 't,phi_l,F_s\n0,0.1,2\n0.002,0.2,3\n0.004,0.15,2.5\n0.006,0.1,2\n' > "$IN/four.csv"
c issue26 "identify --modes auto on 4 samples: exit 2, one line" 2 "too little data: 4 samples" "" \
  "$ID \$IN/four.csv --modes auto --json o.json"
c issue26 "identify --modes 2 on 4 samples: exit 2" 2 "2 mode(s) need at least 400" "" \
  "$ID \$IN/four.csv --modes 2 --json o.json"
# fuzz_mat_log's finding: an element inside a variable claims 3.4 GB (29 s, 1.9 GB before).
cp "$root/fuzz/findings/fuzz_mat_log/mat_log_timeout_nested_length.mat" "$IN/nested_length.mat"
c issue26 "a MAT log whose data element claims 3.4 GB (fuzz finding)" 2 "an element claims 3388997760 bytes" "" \
  "$LIM1G $ID \$IN/nested_length.mat --json o.json"
# fuzz_tune_history's finding: a subnormal value, written by tune, was refused by --resume.
# (The last constraint is set; the row's check value, the last column, is then recomputed.)
cat > "$IN/recheck.py" <<'PY'
import sys  # recheck.py IN OUT: every row's check value (io::HistoryRowCheck, FNV-1a 64) recomputed
lines = open(sys.argv[1]).read().splitlines()
def fnv(text):
    h = 1469598103934665603
    for b in text.encode():
        h = ((h ^ b) * 1099511628211) % (1 << 64)
    return "%016x" % h
rows = [row[:row.rfind(",")] for row in lines[2:]]
open(sys.argv[2], "w").write("".join(l + "\n" for l in lines[:2] + [r + "," + fnv(lines[0] + "\n" + r) for r in rows]))
PY
c issue26 "tune --resume a history holding a subnormal value" 0 "" "y.yaml" \
  "\$M tune --scenario \$IN/small.yaml --quiet --plants 2 --max-evals 2 --validate-plants 0 --resume h.csv --out y.yaml" \
  "\$M tune --scenario \$IN/small.yaml --quiet --plants 2 --max-evals 2 --validate-plants 0 --history h0.csv --out x.yaml && awk -F, 'BEGIN { OFS = \",\" } NR == 3 { \$(NF - 1) = \"4.9406564584124654e-324\" } { print }' h0.csv > h1.csv && python3 \$IN/recheck.py h1.csv h.csv && rm -f x.yaml"
c issue26 "design --json /dev/stdout with stdout a pipe" 0 '"mss_spectral_radius"' "" \
  "\$M design \$IN/p.yaml --quiet --json /dev/stdout | cat; exit \${PIPESTATUS[0]}"
# Debian's HDF5 overflows a heap buffer reading this v7.3 file (fuzz_mat_log's finding): matio
# runs in a child process, so the overflow ends that process and the file is refused.
cp "$root/fuzz/findings/fuzz_mat_log/v73_hdf5_attribute_heap_overflow.mat" "$IN/hdf5_overflow.mat"
c issue26 "a v7.3 MAT log on which HDF5 overflows a heap buffer" 2 "cannot be read, the file is damaged (" "" \
  "$ID \$IN/hdf5_overflow.mat --json o.json --scenario-out p.yaml"
c issue26 "design /dev/zero: refused at the YAML size bound" 2 "larger than the limit of mjls for a YAML file" "" \
  "\$M design /dev/zero --json o.json"
c issue26 "design on a 50 MB YAML file: refused before reading" 2 "larger than the limit of mjls for a YAML file" \
  "" "\$M design big.yaml --json o.json" "yes '# a comment line' | head -c 50000000 > big.yaml"
# s·n² = 2 × 23² = 1058 > 1024: the second-moment operator's size bound of `mjls stability`.
awk 'BEGIN { n = 23; print "transition: [[0.6, 0.4], [0.4, 0.6]]\nmodes:";
  for (i = 0; i < 2; i++) { printf "  - F: ["; for (r = 0; r < n; r++) { printf "%s[", r ? ", " : "";
    for (k = 0; k < n; k++) printf "%s%s", k ? ", " : "", r == k ? 0.1 : 0; printf "]" } print "]" } }' \
  > "$IN/n23.yaml"
c issue26 "stability of 2 modes of 23 states: s*n^2 above its bound" 2 "more than the limit of mjls, 1024" "" \
  "\$M stability \$IN/n23.yaml --json o.json"

# ---- issue 26, third round: memory of --plants, edited histories, binary logs, --detector's bound
if [ -n "$LIM" ]; then  # an address-space limit of 2 GB (not under ASan)
  c issue26-r3 "analyze --plants 1e8 (6.4 GB) under a 2 GB limit: refused before allocating" 2 \
    "--plants: 100000000 plants of 2 modes (64 bytes a plant" "" \
    "$LIM $AN --grid 1,1 --fractions-only --plants 100000000 --json o.json"
  c issue26-r3 "tune --plants 1e8 under a 2 GB limit: refused before the first evaluation" 2 \
    "need about 6.4 GB of memory, more than the 2.0 GB" "" \
    "$LIM \$M tune --scenario \$IN/small.yaml --quiet --plants 100000000 --max-evals 2 --out t.yaml --history h.csv"
  c issue26-r3 "tune --validate-plants 1e8 under a 2 GB limit: refused before the search" 2 "--validate-plants: " "" \
    "$LIM \$M tune --scenario \$IN/small.yaml --quiet --plants 2 --validate-plants 100000000 --out t.yaml --history h.csv"
fi
c issue26-r3 "tune --resume of a history whose objective was edited" 2 "line 3: the row does not match its check value" \
  "" "\$M tune --scenario \$IN/small.yaml --quiet --plants 2 --max-evals 3 --validate-plants 0 --resume h.csv --out y.yaml" \
  "\$M tune --scenario \$IN/small.yaml --quiet --plants 2 --max-evals 2 --validate-plants 0 --history h0.csv --out x.yaml && awk -F, 'BEGIN { OFS = \",\" } NR == 3 { \$7 = \$7 + 0.125 } { print }' h0.csv > h.csv && rm -f x.yaml h0.csv"
c issue26-r3 "identify /dev/zero: refused on its first block" 2 "/dev/zero:1: a NUL byte (a binary file" "" \
  "$ID /dev/zero --json o.json"
c issue26-r3 "identify a 900 MB file of zeros: refused on its first block" 2 "z.csv:1: a NUL byte (a binary file" "" \
  "$LIM1G $ID z.csv --json o.json" "truncate -s 900000000 z.csv"
awk 'BEGIN { n = 17; print "transition: [[0.6, 0.4], [0.4, 0.6]]\nmodes:";
  for (i = 0; i < 2; i++) { printf "  - F: ["; for (r = 0; r < n; r++) { printf "%s[", r ? ", " : "";
    for (k = 0; k < n; k++) printf "%s%s", k ? ", " : "", r == k ? 0.1 : 0; printf "]" } print "]" } }' \
  > "$IN/n17.yaml"
printf 'detector: [[0.9, 0.1], [0.1, 0.9]]\n' > "$IN/psi.yaml"
c issue26-r3 "stability --detector: a pair chain of 4 x 17^2 = 1156 above the bound" 2 \
  "detector: 4 pair modes (i, l) of 17 states give a second-moment operator of size s*n^2 = 1156" "" \
  "\$M stability \$IN/n17.yaml --detector \$IN/psi.yaml --json o.json"
