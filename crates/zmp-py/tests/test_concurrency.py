"""Threads and signals: one MomentumController shared by several Python threads works (each
call runs whole, one at a time; never pyo3's "Already borrowed"), and Ctrl-C (SIGINT)
interrupts a long batch call within milliseconds, not when it ends.

The Ctrl-C checks run in a child interpreter (a KeyboardInterrupt that arrived late would
otherwise stop the whole pytest session) which prints its measurements as JSON."""

from __future__ import annotations

import json
import subprocess
import sys
import threading

import numpy as np
import pytest

import zmp
from conftest import random_states


def _inputs(leg, t, seed):
    q, qd, _ = random_states(leg, t, seed=seed)
    forces = np.random.default_rng(seed).uniform(1.0, 6.0, (t, 4))
    return q, qd, forces


@pytest.mark.parametrize("tangential_force", ["zero", "momentum_derivative"])
def test_one_controller_many_threads(tangential_force):
    leg = zmp.Leg.desktop()
    ctl = zmp.MomentumController(leg, tangential_force=tangential_force)
    t = 4 * zmp.DETACH_THRESHOLD  # long enough that run() releases the GIL
    q, qd, forces = _inputs(leg, t, seed=2)
    errors: list[BaseException] = []
    runs: list[dict] = []
    steps: list[zmp.StepResult] = []

    def runner():
        try:
            for _ in range(6):
                runs.append(ctl.run(q, qd, forces))
        except BaseException as e:  # noqa: BLE001 - reported below
            errors.append(e)

    def stepper():
        try:
            for i in range(3000):
                steps.append(ctl.step(q[i], qd[i], forces[i]))
                if i % 500 == 0:
                    ctl.reset()
                    _ = ctl.config, repr(ctl)
        except BaseException as e:  # noqa: BLE001
            errors.append(e)

    threads = [threading.Thread(target=f) for f in (runner, runner, stepper, stepper)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors, [repr(e) for e in errors]
    assert len(runs) == 12 and len(steps) == 6000
    if tangential_force == "zero":
        # Without the F_T filter the controller has no state: every result is the one of a
        # fresh controller, whatever the interleaving.
        want = zmp.MomentumController(leg, tangential_force="zero").run(q, qd, forces)
        for r in runs:
            for k in want:
                np.testing.assert_array_equal(r[k], want[k])
    else:
        # Runs are whole: each one starts from a state another call left, so its ticks after
        # the filter's first use equal a serial run from that state; at least their finiteness
        # and status are those of a serial run.
        for r in runs:
            assert np.isfinite(r["ankle_torque"]).all()


_CHILD = r"""
import json, os, signal, sys, threading, time
import numpy as np
import zmp

which = sys.argv[1]
six = zmp.Leg.desktop().to_dict()
six["links"] += [dict(mass=0.1, inertia=1e-4, com=(0.0, 0.05), joint=(0.0, 0.1))] * 4
leg = zmp.Leg.from_dict(six)
n = leg.n_joints
rng = np.random.default_rng(0)
q0, qd0, f0 = rng.uniform(-0.3, 0.3, n), rng.uniform(-1, 1, n), np.array([2.0, 3.0, 2.5, 3.5])

def call(t):
    q = np.broadcast_to(q0, (t, n))
    if which == "forward_dynamics":
        return leg.forward_dynamics(q, qd0, qd0)
    if which == "forward_kinematics":
        return leg.forward_kinematics(q, qd0, qd0)
    if which == "run":
        ctl = zmp.MomentumController(leg)
        return ctl.run(q, np.broadcast_to(qd0, (t, n)), np.broadcast_to(f0, (t, 4)))
    raise SystemExit("unknown " + which)

# Rows per second, from a batch long enough to run in chunks.
t0 = 200_000
start = time.perf_counter()
call(t0)
rate = t0 / (time.perf_counter() - start)
# A call of about `want` s, capped so that its input copy stays below ~0.6 GB.
bytes_per_row = {"run": 8 * (2 * n + 4), "forward_dynamics": 8 * n, "forward_kinematics": 8 * n}[which]
want = float(sys.argv[2])
t = int(min(want * rate, 6e8 / bytes_per_row))
expected = t / rate
delay = 0.3
sent = []
# Python's own SIGINT handler, as a terminal's Ctrl-C finds it: a child of a process that
# ignores SIGINT (a background job of a non-interactive shell) inherits the ignoring, and
# Python then leaves it ignored.
signal.signal(signal.SIGINT, signal.default_int_handler)
def fire():
    sent.append(time.perf_counter())
    os.kill(os.getpid(), signal.SIGINT)
timer = threading.Timer(delay, fire)
start = time.perf_counter()
timer.start()
try:
    call(t)
    outcome = "finished"
except KeyboardInterrupt:
    outcome = "KeyboardInterrupt"
end = time.perf_counter()
timer.join()
print(json.dumps(dict(outcome=outcome, rows=t, rate=rate, expected=expected,
                      latency=end - sent[0], elapsed=end - start)))
"""


@pytest.mark.parametrize(
    "which, seconds",
    [("forward_dynamics", 6.0), ("forward_kinematics", 6.0), ("run", 6.0)],
)
def test_ctrl_c_interrupts_a_long_batch(which, seconds):
    out = subprocess.run(
        [sys.executable, "-c", _CHILD, which, str(seconds)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    # The call would have taken a second or more (the memory cap shortens it from the wanted
    # 6 s on a fast machine), and the interrupt ended it much
    # sooner. A second suffices: the interrupt comes at 0.3 s, so a call that ignored it would
    # end 0.7 s or more after it, past the 0.5 s the latency may take.
    assert r["expected"] >= 1.0, r
    assert r["outcome"] == "KeyboardInterrupt", r
    assert r["latency"] < 0.5, r
    assert r["elapsed"] < r["expected"] / 2, r
    print(which, r)
