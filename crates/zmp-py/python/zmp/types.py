"""``zmp.types``: a ``TypedDict`` for every dict zmp takes or returns, for type checkers.

Nothing here changes what zmp does: the dicts are plain ``dict`` objects at run time; these
classes tell ``mypy``/``pyright`` their keys and value types. ``tests/test_typing.py`` checks
each against the dicts zmp returns on several scenarios (the same keys, values of these
types). SI units throughout (the native docstrings give each key's unit).

``FloatArray`` is ``numpy.typing.NDArray[numpy.float64]``; ``State``, ``Trajectory``,
``ArrayLike``, ``Scalars`` and ``FloatOrArray`` are what the physics methods take and give.
"""

from __future__ import annotations

from typing import Any, Dict, List, Literal, Optional, Sequence, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

from ._status import Status

#: A float64 array (the physics methods' and the samples' arrays).
FloatArray = npt.NDArray[np.float64]

# --- what the physics methods take and give (the overloads of the stubs) -------------------

#: A numpy array of real numbers (float or int dtype; bool, complex and object are refused).
RealArray = npt.NDArray[Union[np.floating[Any], np.integer[Any]]]
#: One state of n joints: a float (n = 1) or n floats.
State = Union[float, Sequence[float]]
#: A trajectory of T states of n joints, as nested lists (numpy arrays are ``RealArray``).
Trajectory = Sequence[Sequence[float]]
#: Any argument of a physics method: one state, a trajectory, or a numpy array of either.
ArrayLike = Union[float, Sequence[float], Sequence[Sequence[float]], RealArray]
#: The result of a physics method given a numpy array: a float for one state, an array for
#: a trajectory.
FloatOrArray = Union[float, npt.NDArray[np.float64]]
#: One number per sample: a float for one sample, a sequence or an array for T samples.
Scalars = Union[float, Sequence[float], RealArray]



# --- the leg model (Leg(foot, links), Leg.from_dict, Leg.to_dict) -----------------------


class Foot(TypedDict):
    """The foot (link 0): ``mass`` kg, ``com`` (x, z) m from the ankle, ``ankle_height`` h m,
    ``sole`` (heel, toe, right, left) m, ``corners`` the four (x, y) sensor positions, m."""

    mass: float
    com: Tuple[float, float]
    ankle_height: float
    sole: Tuple[float, float, float, float]
    corners: List[Tuple[float, float]]


class Link(TypedDict):
    """A link: ``mass`` kg, ``inertia`` kg m² about its COM's y axis, ``com`` (x, z) m in the
    link frame, ``joint`` (x, z) m of its joint in the parent frame."""

    mass: float
    inertia: float
    com: Tuple[float, float]
    joint: Tuple[float, float]


class _LegParts(TypedDict):
    foot: Foot
    links: List[Link]


class LegParams(_LegParts, total=False):
    """``Leg.to_dict()`` (every key) and ``Leg.from_dict`` (``gravity`` may be left out:
    9.81 m/s²)."""

    gravity: Optional[float]


# --- Leg.forward_kinematics, FixedFootRig.read ---------------------------------------------


class Kinematics(TypedDict):
    """``Leg.forward_kinematics``: per link, (..., n, 2) arrays of (x, z) and (..., n)
    absolute pitch arrays."""

    joint: FloatArray
    com: FloatArray
    com_vel: FloatArray
    com_acc: FloatArray
    pitch: FloatArray
    pitch_rate: FloatArray
    pitch_acc: FloatArray


class RigReading(TypedDict):
    """``FixedFootRig.read()``: ideal sensors. ``q`` rad, ``qd`` rad/s, ``qdd`` rad/s² ((n,)),
    ``tangential`` and ``normal`` N, ``zmp`` m (NaN when unloaded), ``corner_forces`` (4,) N."""

    q: FloatArray
    qd: FloatArray
    qdd: FloatArray
    tangential: float
    normal: float
    zmp: float
    corner_forces: FloatArray


# --- the controller ------------------------------------------------------------------------


class PostureConfig(TypedDict, total=False):
    """The posture loop (``posture=``): ``x_ref`` m (default 0), ``rate`` 1/s (None: k/4)."""

    x_ref: float
    rate: Optional[float]


class JointFriction(TypedDict, total=False):
    """The joints' friction in the estimator's model: ``coulomb`` N m and ``viscous``
    N m s/rad per joint (ankle first; at most six, the rest 0), ``stiction_rate`` rad/s."""

    coulomb: List[float]
    viscous: List[float]
    stiction_rate: float


class EstimatorConfig(TypedDict, total=False):
    """The joint-state estimator (``estimator=``): ``angle_noise`` rad,
    ``acceleration_noise`` rad/s², ``friction`` (None: no friction in the model)."""

    angle_noise: float
    acceleration_noise: float
    friction: Optional[JointFriction]


class ObserverConfig(TypedDict, total=False):
    """The disturbance observer (``observer=``): ``rate`` 1/s (None: 4 k)."""

    rate: Optional[float]


class FaultConfig(TypedDict, total=False):
    """Fault detection's thresholds (``fault_detection=``): ``cell_tolerance`` N,
    ``cell_relative`` (a fraction), ``stale_time`` s, ``clear_time`` s, ``max_angle_step``
    rad, ``stale_motion`` rad, ``rate_cutoff`` Hz."""

    cell_tolerance: float
    cell_relative: float
    stale_time: float
    clear_time: float
    max_angle_step: float
    stale_motion: float
    rate_cutoff: float


#: ``tangential_force=``: how F_T is had (a Union of Literals, the same type as one Literal of
#: the three, so that it is a Union at run time too, as stubtest wants).
TangentialForce = Union[Literal["momentum_derivative"], Literal["zero"], Literal["model"]]


class _ControllerConfig(TypedDict):
    gain: float
    phi1: float
    sole_margin: float
    torque_limit: float
    min_normal_force: float
    dt: float
    tangential_force: TangentialForce
    calibration_gain: List[float]
    calibration_offset: List[float]
    posture: Optional[PostureConfig]
    estimator: Optional[EstimatorConfig]
    observer: Optional[ObserverConfig]
    fault_detection: Optional[FaultConfig]


class ControllerConfig(_ControllerConfig, total=False):
    """``MomentumController.config``: the configuration in force, the constructor's keywords
    (gain 1/s, phi1 m, sole_margin m, torque_limit N m, min_normal_force N, dt s).
    ``ft_cutoff`` (Hz) is there only with ``tangential_force == "momentum_derivative"``."""

    ft_cutoff: float


class StepDict(TypedDict):
    """``StepResult.to_dict()``: every field (N m, N m s, m, N as in ``StepResult``),
    ``status`` and the names of its ``flags``."""

    # <generated: step dict> (tests/tick_io.rs, from zmp-core's TickOutput::FIELDS)
    ankle_torque: float
    momentum: float
    delta_prime_law: float
    delta_prime: float
    zmp_command: float
    cop_x: float
    cop_y: float
    normal_force: float
    tangential_force: float
    gravity_moment: float
    momentum_reference: float
    disturbance: float
    # </generated: step dict>
    status: Status
    flags: List[str]


class ControllerRun(TypedDict):
    """``MomentumController.run()``: one (T,) float64 array per ``StepResult`` field and
    ``status`` as a (T,) uint32 array (``Status(int(bits))`` decodes one)."""

    # <generated: controller run> (tests/tick_io.rs, from zmp-core's TickOutput::FIELDS)
    ankle_torque: FloatArray
    momentum: FloatArray
    delta_prime_law: FloatArray
    delta_prime: FloatArray
    zmp_command: FloatArray
    cop_x: FloatArray
    cop_y: FloatArray
    normal_force: FloatArray
    tangential_force: FloatArray
    gravity_moment: FloatArray
    momentum_reference: FloatArray
    disturbance: FloatArray
    # </generated: controller run>
    status: npt.NDArray[np.uint32]


# --- the signal table and run_scenario -----------------------------------------------------


class Signal(TypedDict):
    """One column of the signal table (``zmp.signals``)."""

    path: str
    topic: str
    field: str
    unit: str
    description: str
    kind: Literal["float", "integer", "boolean"]


class Summary(TypedDict):
    """The figures ``zmp run`` prints, over every tick (``run_scenario(...)["summary"]``).
    ``None`` where a figure has no data or does not apply. ``ticks``; ``duration`` s;
    ``rms_zmp_error`` m; ``zmp_lag`` s; ``max_abs_k_error``, ``steady_state_error``,
    ``rms_k_estimate_error``, ``max_abs_k`` N m s; ``gain``, ``fitted_rate`` 1/s;
    ``overshoot`` (a fraction of the step); ``torque_jitter``, ``peak_ankle_torque`` N m;
    ``min_edge_distance`` m; ``saturation_time`` s; ``taps``, ``taps_survived``; ``fell``;
    ``fall_time`` s."""

    ticks: int
    duration: float
    rms_zmp_error: Optional[float]
    zmp_lag: float
    max_abs_k_error: float
    steady_state_error: Optional[float]
    gain: float
    fitted_rate: Optional[float]
    overshoot: Optional[float]
    torque_jitter: Optional[float]
    rms_k_estimate_error: float
    max_abs_k: float
    min_edge_distance: Optional[float]
    peak_ankle_torque: float
    saturation_time: float
    taps: int
    taps_survived: int
    fell: bool
    fall_time: Optional[float]


class Verdict(TypedDict):
    """One expectation of ``[expect]``: its ``key``, whether it held, ``measured <op> bound``."""

    key: str
    ok: bool
    detail: str


class DisturbanceEvent(TypedDict):
    """A tap started or ended: ``index`` in ``sim.disturbances``, the named ``point``."""

    time: float
    kind: Literal["disturbance_start", "disturbance_end"]
    index: int
    point: str


class CornerUnloadedFall(TypedDict):
    """The leg fell: ``corner`` carried too little for too long."""

    time: float
    kind: Literal["fall"]
    reason: Literal["corner_unloaded"]
    corner: int


class FootTiltedFall(TypedDict):
    """The leg fell: the foot tilted by ``angle`` rad, beyond ``fall.pitch_limit``."""

    time: float
    kind: Literal["fall"]
    reason: Literal["foot_tilted"]
    angle: float


class SaturationEvent(TypedDict):
    """A limit started or stopped clipping: ``source`` ``<joint>_motor``, ``ankle_law`` or
    ``fsr_<k>``."""

    time: float
    kind: Literal["saturation_start", "saturation_end"]
    source: str


class FaultEvent(TypedDict):
    """An injected fault (``sim.faults[index]``) started or ended: its kind ``fault``
    (``cell_dead``, ...) and the ``sensor`` it hits."""

    time: float
    kind: Literal["fault_start", "fault_end"]
    index: int
    fault: str
    sensor: str


#: One entry of ``run_scenario(...)["events"]`` (``time`` s, the end of the tick it was seen
#: in); ``event["kind"]`` tells which.
Event = Union[DisturbanceEvent, CornerUnloadedFall, FootTiltedFall, SaturationEvent, FaultEvent]


class _Metadata(TypedDict):
    scenario: str
    source: str
    seed: str
    zmp_version: str
    model: str
    robot: str
    joints: str
    dt: str
    gain: str
    sole_heel: str
    sole_toe: str
    figures: str


class Metadata(_Metadata, total=False):
    """The log's metadata record, every value a string: the scenario's name, its source,
    the seed, zmp's version, the model as the scenario names it, the robot, the joints
    (comma-separated), dt (s), the gain (1/s), the sole's heel and toe (m), the figures the
    scenario declares (comma-separated names, ``fig9,fig10,...``, what ``zmp plot`` redraws);
    ``git_revision`` when the build could tell."""

    git_revision: str


class RunResult(TypedDict):
    """``run_scenario``'s result. ``samples``: one (T,) array per column of
    ``zmp.signals(joint_names)`` (float64; ``sim.status`` uint32, ``sim.fallen`` bool);
    ``fall_time`` s or None."""

    samples: Dict[str, npt.NDArray[Any]]
    joint_names: List[str]
    events: List[Event]
    summary: Summary
    expectations: List[Verdict]
    fall_time: Optional[float]
    metadata: Metadata


class SweepRow(Summary):
    """One row of ``zmp.sweep`` (and of ``zmp sweep``'s CSV): its ``index`` in the plan, its
    ``seed``, every figure of ``Summary`` and ``expectations_ok`` (every expectation held). The swept keys (dotted
    paths such as ``"sim.controller.gain"``) are in the row too, under their own names, which
    a TypedDict cannot declare: read them through ``typing.cast(Mapping[str, object], row)``.
    """

    index: int
    seed: int
    expectations_ok: bool


__all__ = [
    "ArrayLike",
    "ControllerConfig",
    "ControllerRun",
    "CornerUnloadedFall",
    "DisturbanceEvent",
    "EstimatorConfig",
    "Event",
    "FaultConfig",
    "FaultEvent",
    "FloatArray",
    "FloatOrArray",
    "Foot",
    "FootTiltedFall",
    "Kinematics",
    "LegParams",
    "Link",
    "Metadata",
    "ObserverConfig",
    "PostureConfig",
    "RealArray",
    "RigReading",
    "RunResult",
    "SaturationEvent",
    "Scalars",
    "Signal",
    "State",
    "StepDict",
    "Summary",
    "SweepRow",
    "TangentialForce",
    "Trajectory",
    "Verdict",
]
