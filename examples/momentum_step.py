#!/usr/bin/env python3
"""Momentum step on the analytic desktop leg: K_Psi follows a step of K_ref (paper eq. 15).

The desktop leg (paper Fig. 8) stands on a fixed, flat foot (zmp.FixedFootRig: the chain's
exact dynamics, ideal sensors). The momentum controller (eq. 14) drives the ankle from the
encoder angles and rates and the four corner forces; a PD loop holds the knee. At t = 0.2 s
K_ref steps from 0 to 0.005 N m s (the paper's Fig. 13 value); K follows with time
constant 1/k. Plots K and K_ref, and the ZMP command against the sole, to momentum_step.png.

Usage: python examples/momentum_step.py [--out FILE] [--gain K] [--duration S]
"""

from __future__ import annotations

import argparse

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import zmp  # noqa: E402
from zmp.types import FloatArray  # noqa: E402


def simulate(
    gain: float, duration: float, dt: float = 0.001
) -> tuple[zmp.Leg, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """The closed loop for `duration` s at tick `dt` s with gain `gain` (1/s): the leg, the
    times (s), K_ref and K (N m s), the ZMP command (m) and the ankle torque (N m)."""
    leg = zmp.Leg.desktop()
    ctl = zmp.MomentumController(leg, gain=gain, dt=dt)
    rig = zmp.FixedFootRig(leg, [0.0, 0.0])
    steps = int(round(duration / dt))
    t = np.arange(steps, dtype=np.float64) * dt
    k_ref = np.where(t >= 0.2, 0.005, 0.0)
    k, zmp_cmd, torque = np.zeros(steps), np.zeros(steps), np.zeros(steps)
    for i in range(steps):
        s = rig.read()
        r = ctl.step(s["q"], s["qd"], s["corner_forces"], k_ref[i])
        k[i], zmp_cmd[i], torque[i] = r.momentum, r.zmp_command, r.ankle_torque
        knee = -30.0 * s["q"][1] - 1.5 * s["qd"][1]
        rig.advance([r.ankle_torque, knee], dt, substeps=2)
    return leg, t, k_ref, k, zmp_cmd, torque


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--out", default="momentum_step.png")
    parser.add_argument("--gain", type=float, default=10.0, help="k, 1/s")
    parser.add_argument("--duration", type=float, default=1.0, help="s")
    args = parser.parse_args()

    leg, t, k_ref, k, zmp_cmd, torque = simulate(args.gain, args.duration)
    heel, toe, _, _ = leg.sole
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    ax1.plot(t, k_ref * 1e3, "k--", label="K_ref")
    ax1.plot(t, k * 1e3, label="K_Psi")
    ax1.set_ylabel("K [mN m s]")
    ax1.legend()
    ax1.set_title(f"Momentum step, desktop leg, k = {args.gain:g} /s")
    ax2.plot(t, zmp_cmd * 1e3, label="ZMP command")
    ax2.axhline(heel * 1e3, color="grey", lw=0.5)
    ax2.axhline(toe * 1e3, color="grey", lw=0.5)
    ax2.set_ylabel("x [mm]")
    ax2.set_xlabel("t [s]")
    ax2.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    after = t >= 0.2 + 3.0 / args.gain
    err = np.abs(k[after] - k_ref[after]).max() if after.any() else float("nan")
    print(f"wrote {args.out}; |K - K_ref| after 3 time constants <= {err:.2e} N m s")


if __name__ == "__main__":
    main()
