"""Ctrl-C stops a long explanation with KeyboardInterrupt (the GIL is released while Rust
works, so the signal is handled while it runs)."""

import signal
import subprocess
import sys
import time

SCRIPT = r"""
import sys, time
import htnc
def slow(x):
    time.sleep(0.02)
    return True
d = htnc.load("(defdomain s ((:operator (!a ?x) () () ()) (:method (p ?x) ((slow ?x)) ((!a ?x)))))",
              hooks={"slow": (slow, "test", 1)})
obs = {"actions": [["!a", i] for i in range(5000)]}
print("ready", flush=True)
try:
    d.explain(obs)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
print("finished", flush=True)
"""


def test_ctrl_c_interrupts_a_long_explanation():
    p = subprocess.Popen([sys.executable, "-c", SCRIPT], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(0.5)
    started = time.monotonic()
    p.send_signal(signal.SIGINT)
    # The whole explanation would take 100 s; an interrupted one stops at its next check.
    out, _ = p.communicate(timeout=60)
    assert (p.returncode, out.strip()) == (3, "interrupted")
    assert time.monotonic() - started < 30
