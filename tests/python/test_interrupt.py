"""Ctrl-C stops mjls.tune and mjls.analyze within seconds with KeyboardInterrupt."""

import os
import signal
import subprocess
import sys
import time
import unittest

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


class Interrupt(unittest.TestCase):
    def interrupt(self, call):
        child = subprocess.Popen([sys.executable, "-c", CHILD.format(call=call)], stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, text=True, env=os.environ)
        try:
            self.assertEqual(child.stdout.readline().strip(), "running")
            time.sleep(1.5)  # inside the call
            self.assertIsNone(child.poll(), "the call ended before the interrupt")
            sent = time.monotonic()
            child.send_signal(signal.SIGINT)
            out, err = child.communicate(timeout=60)
            elapsed = time.monotonic() - sent
        finally:
            if child.poll() is None:
                child.kill()
                child.wait()
        self.assertEqual(child.returncode, 0, err)
        self.assertEqual(out.strip(), "KeyboardInterrupt", err)
        self.assertLess(elapsed, DEADLINE_S)

    def test_tune(self):
        self.interrupt("mjls.tune(plants=20, threads=1, max_evals=100000)")

    def test_tune_during_validation(self):
        # Two evaluations, then a validation on 20000 plants per mode.
        self.interrupt("mjls.tune(plants=4, threads=2, max_evals=2, validate_plants=20000)")

    def test_analyze(self):
        self.interrupt("mjls.analyze(plants=1000000, threads=2, fractions_only=True)")


if __name__ == "__main__":
    unittest.main()
