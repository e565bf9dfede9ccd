"""``zmp.Status``: the status flags of a controller tick, a real ``enum.IntFlag``.

The members are zmp-core's flags (``crates/zmp-core/src/status.rs``, ``Status::NAMED``),
spelled out here so that type checkers see them (``mypy --strict`` accepts
``zmp.Status.SATURATED``); ``tests/test_typing.py`` fails if a name or a bit here ever differs
from the native module's ``STATUS_FLAGS``, which is built from ``Status::NAMED``.
"""

from __future__ import annotations

import enum


class Status(enum.IntFlag):
    """Status flags of a controller tick (paper Section 4 safe output), zmp-core's bits.

    CLAMPED (the wanted ZMP left the sole less its margin), SATURATED (ankle torque limit,
    N m), UNLOADED (F_N below the minimum, N), INVALID_JOINT / INVALID_FORCE /
    INVALID_REFERENCE (a non-finite input), OVERFLOW (finite inputs too large to compute
    with), INVALID_TORQUE (a non-finite joint torque: the estimator predicted without its
    model; the law still applies). Any INVALID_* but INVALID_TORQUE, OVERFLOW or UNLOADED: the
    law was not applied and the torque is the safe zero. With fault detection on: CELL_STUCK,
    CELL_IMPLAUSIBLE, ENCODER_JUMP, ENCODER_STALE, INPUT_REPEATED, the fallbacks
    CELLS_DEGRADED and SAFE_MODE, and per sensor CELL<k>_EXCLUDED (k = 0..3) and
    ENCODER<j>_DISTRUSTED (joint j = 0..5, the ankle 0).

    ``StepResult.status`` is a ``Status``; ``Status(bits)`` decodes the uint32 ``status``
    arrays of ``MomentumController.run`` and ``run_scenario``'s ``sim.status`` column. A
    ``Status`` is an ``int``: it compares, masks and pickles as its bits. Bits without a flag
    are kept (and named by nothing), as in zmp-core.
    """

    # <generated: status flags> (tests/tick_io.rs, from zmp-core's Status::FLAGS)
    #: Nothing to report: the law was applied as computed.
    OK = 0
    #: The wanted ZMP lay outside the sole minus its margin and was moved onto that edge.
    CLAMPED = 1 << 0
    #: The ankle torque exceeded its limit and was saturated.
    SATURATED = 1 << 1
    #: The total normal force was below the minimum: the foot is not (reliably) on the ground.
    UNLOADED = 1 << 2
    #: A joint angle or rate was not finite.
    INVALID_JOINT = 1 << 3
    #: A corner force reading was not finite.
    INVALID_FORCE = 1 << 4
    #: The momentum reference ``K_ref`` was not finite.
    INVALID_REFERENCE = 1 << 5
    #: Finite but extreme inputs overflowed (a sum of cell forces, a moment, ``K_Psi`` from
    #: rates near the largest float, an angle sum, the ``F_T`` difference, the law's division
    #: by ``F_N``): each output that would not be finite is zero, and the ankle torque is the
    #: safe zero.
    OVERFLOW = 1 << 6
    #: A joint torque of the input (the last hold's, read by the estimator) was not finite:
    #: the estimator predicted without the model that tick. The law is still applied, so
    #: this flag is not part of ``Status::INVALID``.
    INVALID_TORQUE = 1 << 7
    #: Fault detection (``faults``): a loaded cell held a bit-identical reading for
    #: ``stale_time`` while another cell's changed (stuck).
    CELL_STUCK = 1 << 8
    #: Fault detection: the two cells of a pair disagreed beyond the tolerance (a dead,
    #: biased, spiking or noisy cell); the model named the faulty one.
    CELL_IMPLAUSIBLE = 1 << 9
    #: Fault detection: a joint angle jumped beyond ``max_angle_step`` in one tick; the jump
    #: was absorbed as an offset.
    ENCODER_JUMP = 1 << 10
    #: Fault detection: a joint angle held while its rate said it moved; it is dead-reckoned.
    ENCODER_STALE = 1 << 11
    #: Fault detection: every reading was bit for bit the last tick's (a dropped tick): the
    #: last output is repeated and nothing is updated.
    INPUT_REPEATED = 1 << 12
    #: Fallback: a cell is excluded and its partner stands in for it (``F_N`` and the CoP from
    #: the other three). The law is applied.
    CELLS_DEGRADED = 1 << 13
    #: Fallback: both cells of a pair are excluded: ``F_N`` is the weight and the CoP comes
    #: from eq. (6) with the commanded torque. The law is applied.
    SAFE_MODE = 1 << 14
    #: Fault detection: corner cell 0 is not believed this tick.
    CELL0_EXCLUDED = 1 << 16
    #: Fault detection: corner cell 1 is not believed this tick.
    CELL1_EXCLUDED = 1 << 17
    #: Fault detection: corner cell 2 is not believed this tick.
    CELL2_EXCLUDED = 1 << 18
    #: Fault detection: corner cell 3 is not believed this tick.
    CELL3_EXCLUDED = 1 << 19
    #: Fault detection: the encoder of joint 0 (the ankle) is not trusted this tick.
    ENCODER0_DISTRUSTED = 1 << 20
    #: Fault detection: the encoder of joint 1 is not trusted this tick.
    ENCODER1_DISTRUSTED = 1 << 21
    #: Fault detection: the encoder of joint 2 is not trusted this tick.
    ENCODER2_DISTRUSTED = 1 << 22
    #: Fault detection: the encoder of joint 3 is not trusted this tick.
    ENCODER3_DISTRUSTED = 1 << 23
    #: Fault detection: the encoder of joint 4 is not trusted this tick.
    ENCODER4_DISTRUSTED = 1 << 24
    #: Fault detection: the encoder of joint 5 is not trusted this tick.
    ENCODER5_DISTRUSTED = 1 << 25
    # </generated: status flags>
