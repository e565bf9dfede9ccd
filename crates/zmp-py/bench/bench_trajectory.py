#!/usr/bin/env python3
"""Benchmark (not a test): K_Psi (eq. 8) and the ZMP (eqs. 3-4) over a 1e5-sample trajectory
of the desktop leg, vectorised in Rust versus a Python loop over the one-state forms; and the
controller's run() versus a loop over step().

Usage: python crates/zmp-py/bench/bench_trajectory.py [--samples N] [--repeat R]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import zmp


def best(f, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=100_000)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    t, r = args.samples, args.repeat

    leg = zmp.Leg.desktop()
    rng = np.random.default_rng(0)
    q = rng.uniform(-0.5, 0.5, (t, 2))
    qd = rng.uniform(-2, 2, (t, 2))
    qdd = rng.uniform(-10, 10, (t, 2))
    forces = rng.uniform(1, 4, (t, 4))
    rows = [(q[i], qd[i], qdd[i], forces[i]) for i in range(t)]

    print(f"zmp {zmp.__version__}, desktop leg, T = {t} samples, best of {r}")
    print(f"{'what':<34}{'vectorised':>14}{'Python loop':>14}{'ratio':>8}")
    cases = [
        ("K_Psi (angular_momentum)",
         lambda: leg.angular_momentum(q, qd),
         lambda: [leg.angular_momentum(a, b) for a, b, _, _ in rows]),
        ("ZMP from motion (zmp)",
         lambda: leg.zmp(q, qd, qdd),
         lambda: [leg.zmp(a, b, c) for a, b, c, _ in rows]),
    ]

    def ctl_run():
        zmp.MomentumController(leg).run(q, qd, forces, 0.001)

    def ctl_loop():
        c = zmp.MomentumController(leg)
        for a, b, _, f in rows:
            c.step(a, b, f, 0.001)

    cases.append(("controller (run vs step)", ctl_run, ctl_loop))
    for name, vec, loop in cases:
        tv = best(vec, r)
        tl = best(loop, max(1, r // 2))
        print(f"{name:<34}{tv / t * 1e9:>11.1f} ns{tl / t * 1e9:>11.1f} ns{tl / tv:>7.0f}x")
    # Both forms give the same numbers.
    k = leg.angular_momentum(q[:100], qd[:100])
    assert np.array_equal(k, [leg.angular_momentum(a, b) for a, b in zip(q[:100], qd[:100])])


if __name__ == "__main__":
    main()
