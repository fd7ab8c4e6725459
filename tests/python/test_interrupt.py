"""Ctrl-C stops mjls.tune and mjls.analyze within seconds with KeyboardInterrupt; their progress= callback."""

import os
import signal
import subprocess
import sys
import time
import unittest

import mjls

# The child: prints "running", then a call that would take minutes; on
# KeyboardInterrupt prints "KeyboardInterrupt" and exits 0.
CHILD = """
import sys
import mjls
print("running", flush=True)
try:
    {call}
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
    sys.exit(0)
print("finished", flush=True)
sys.exit(1)
"""

# How long after SIGINT the child must have exited; the calls check every 50 ms
# and stop after one tuning evaluation or one plant per thread.
DEADLINE_S = 5.0


CALLS = {
    "tune": "mjls.tune(plants=20, threads=1, max_evals=100000)",
    # Two evaluations, then a validation on 20000 plants per mode.
    "tune_during_validation": "mjls.tune(plants=4, threads=2, max_evals=2, validate_plants=20000)",
    "analyze": "mjls.analyze(plants=1000000, threads=2, fractions_only=True)",
}


def interrupt(call):
    """Runs `call` in a child, sends SIGINT 1.5 s in; (seconds until it exited, exit code, stdout, stderr, running)."""
    child = subprocess.Popen([sys.executable, "-c", CHILD.format(call=call)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=os.environ)
    try:
        started = child.stdout.readline().strip() == "running"
        time.sleep(1.5)  # inside the call
        running = started and child.poll() is None
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=60)
        return time.monotonic() - sent, child.returncode, out.strip(), err, running
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()


class Interrupt(unittest.TestCase):
    def check(self, name):
        elapsed, code, out, err, running = interrupt(CALLS[name])
        self.assertTrue(running, "the call ended before the interrupt: " + err)
        self.assertEqual(code, 0, err)
        self.assertEqual(out, "KeyboardInterrupt", err)
        self.assertLess(elapsed, DEADLINE_S)

    def test_tune(self):
        self.check("tune")

    def test_tune_during_validation(self):
        self.check("tune_during_validation")

    def test_analyze(self):
        self.check("analyze")


class Progress(unittest.TestCase):
    def test_analyze_counts_plants_to_the_total(self):
        calls = []
        result = mjls.analyze(plants=300, grid=(3, 3), threads=2, fractions_only=True,
                              progress=lambda done, total: calls.append((done, total)))
        self.assertEqual(calls[-1], (300, 300))
        self.assertEqual(sorted(calls), calls)  # the count only grows, one call per new count
        self.assertEqual(len(set(calls)), len(calls))
        self.assertEqual(result["study"]["tests"], 300 * 9)

    def test_tune_counts_evaluations(self):
        calls = []
        result = mjls.tune(plants=4, threads=2, max_evals=6, validate_plants=0,
                           progress=lambda done, total: calls.append((done, total)))
        self.assertEqual(calls[-1], (result["evaluations"], 6))

    def test_an_exception_in_the_callback_abandons_the_call(self):
        def stop(done, total):
            raise RuntimeError("enough after %d of %d" % (done, total))
        start = time.monotonic()
        with self.assertRaisesRegex(RuntimeError, r"^enough after \d+ of 1000000$"):
            mjls.analyze(plants=1000000, threads=2, fractions_only=True, progress=stop)
        with self.assertRaisesRegex(RuntimeError, r"^enough after \d+ of 100000$"):
            mjls.tune(plants=20, threads=1, max_evals=100000, progress=stop)
        self.assertLess(time.monotonic() - start, 2 * DEADLINE_S)
        with self.assertRaisesRegex(ValueError, r"^progress: expected None or a callable progress\(done, total\)$"):
            mjls.analyze(progress=3)


if __name__ == "__main__":
    # --measure: the time from SIGINT to the child's exit, per call (docs/python.md).
    if sys.argv[1:] == ["--measure"]:
        for name, call in CALLS.items():
            elapsed, code, out, _, running = interrupt(call)
            print("%-24s %.3f s  exit %d  %s%s" % (name, elapsed, code, out, "" if running else "  (ended early)"))
    else:
        unittest.main()
