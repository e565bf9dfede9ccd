"""zmp: ZMP and angular-momentum control of a standing leg, from Rust (zmp-core).

The paper: "A new control method for walking robots based on angular momentum". The ground
reaction of a standing foot acts at the zero moment point (ZMP, eqs. 1-4); the ankle motor
puts it where it wants (eqs. 5-7), and the ZMP is the actuating signal of a feedback loop on
the angular momentum K about a point Psi a depth phi1 below the ankle (eqs. 8-14), so that
dK/dt = k (K_ref - K) (eq. 15).

Convention (REP-103): x forward, y left, z up; motion in the x-z plane; angles, rates,
torques and angular momenta about +y (a positive pitch tilts an upright link forward, the
paper's counter-clockwise quantities are our negative ones). Origin at the ankle, sole at
z = -h. SI units throughout.

- ``Leg``: the model (``Leg.desktop()``, ``Leg(foot, links)``, ``Leg.from_dict``), with
  ``forward_kinematics``, ``center_of_mass``, ``angular_momentum`` (K_Psi, eq. 8),
  ``gravity_moment``, ``ground_reaction``, ``zmp`` (eqs. 3-4), ``center_of_pressure``,
  ``ankle_torque`` (eqs. 5-6), ``inverse_dynamics`` ...: one state ((n,) arrays) or a
  trajectory ((T, n) arrays), looped in Rust.
- ``MomentumController``: eq. 14 per tick (``step``) or over arrays (``run``).
- ``FixedFootRig``: the analytic leg on a fixed foot, to close the loop without a simulator.
- ``run_scenario``: a TOML scenario (dict, text, path or built-in name) in the rapier
  simulation exactly as ``zmp run`` runs it; every signal back as numpy arrays.
- ``sweep``: a scenario over a grid of values and seeds, serially or on any
  ``concurrent.futures.Executor`` (a process pool, a Dask cluster): the rows of ``zmp sweep``.
- ``signals``: the signal table: the name, unit and description of every sample column.
- ``load_model``, ``sim_defaults``: the simulator's model (a URDF as zmp-sim loads it) and
  its default configuration as dicts, to build the same robot in another engine.
- ``to_dataframe``: a result as a pandas ``DataFrame`` (pandas is optional).
- ``types``: a ``TypedDict`` for every dict zmp takes or returns (``types.RunResult``, ...).
- ``Status``: the controller's status flags (an ``enum.IntFlag``); ``ZmpError`` and its
  subclasses ``ConfigError``, ``ModelError``, ``InputError`` (each also a ``ValueError``), ``SimulationError`` (also a
  ``RuntimeError``), ``FileError`` (also an ``OSError``) and ``InternalError`` (also a
  ``RuntimeError``: a bug in zmp, a Rust panic; no ``PanicException`` reaches Python).
"""

from __future__ import annotations

from . import types
from ._zmp import (
    DETACH_THRESHOLD,
    SWEEP_LIMITS,
    ConfigError,
    FileError,
    FixedFootRig,
    InputError,
    InternalError,
    Leg,
    ModelError,
    MomentumController,
    SimulationError,
    StepResult,
    ZmpError,
    __version__,
    builtin_scenarios,
    load_model,
    run_scenario,
    signals,
    sim_defaults,
)
from ._dataframe import to_dataframe
from ._status import Status
from ._sweep import sweep

__all__ = [
    "DETACH_THRESHOLD",
    "SWEEP_LIMITS",
    "ConfigError",
    "FileError",
    "FixedFootRig",
    "InputError",
    "InternalError",
    "Leg",
    "ModelError",
    "MomentumController",
    "SimulationError",
    "Status",
    "StepResult",
    "ZmpError",
    "__version__",
    "builtin_scenarios",
    "load_model",
    "run_scenario",
    "signals",
    "sim_defaults",
    "sweep",
    "to_dataframe",
    "types",
]
