"""Type stubs of the native module zmp._zmp (re-exported by zmp). SI units throughout;
REP-103 axes (x forward, z up); angles, rates, torques and momenta about +y.

The physics methods are overloaded on what they are given: one state as a float (one
joint) or a list/tuple of floats gives a ``float``; a trajectory as a list of lists gives a
float64 array; a numpy array may be either (its shape decides at run time), so it gives
``float | NDArray[np.float64]`` (narrow with ``isinstance``, or use ``np.asarray``)."""

import os
from typing import (
    Any,
    Dict,
    Iterable,
    Iterator,
    List,
    Literal,
    Mapping,
    Optional,
    Sequence,
    Tuple,
    Union,
    final,
    overload,
)

import numpy as np
import numpy.typing as npt

from ._status import Status
from .types import (
    ArrayLike,
    ControllerConfig,
    ControllerRun,
    EstimatorConfig,
    FaultConfig,
    FloatOrArray,
    Foot,
    Kinematics,
    LegParams,
    Link,
    ObserverConfig,
    PostureConfig,
    RigReading,
    RunResult,
    Scalars,
    Signal,
    State,
    StepDict,
    TangentialForce,
    Trajectory,
)

__version__: str
#: Batches of at least this many samples release the GIL while computing.
DETACH_THRESHOLD: int
#: ``(name, bit)`` of every controller status flag, from zmp-core (``zmp.Status`` spells
#: them out).
STATUS_FLAGS: List[Tuple[str, int]]
#: The limits of a sweep, the same as ``zmp sweep``'s: ``{"seeds": 1000000, "keys": 32,
#: "points": 1000000}`` (the most seeds, swept keys and points one sweep may have).
SWEEP_LIMITS: Dict[str, int]

class ZmpError(Exception):
    """Base class of every error raised by zmp."""

class ConfigError(ZmpError, ValueError):
    """A controller configuration is refused (gain, phi1, margins, limits, dt, ...)."""

class ModelError(ZmpError, ValueError):
    """A leg model is not physical, or cannot be built or loaded."""

class InputError(ZmpError, ValueError):
    """An argument has the wrong shape or type, or a value not allowed (NaN)."""

class SimulationError(ZmpError, RuntimeError):
    """A simulation could not be built or run (the physics engine refused it)."""

class FileError(ZmpError, OSError):
    """A file (a scenario, a model, a log) could not be read or written."""

class InternalError(ZmpError, RuntimeError):
    """A bug in zmp: Rust code panicked (the message says where). Please report it."""

@final
class Leg:
    """A planar leg: the foot (link 0) and 1 to 6 links on revolute joints about +y
    (joint 0 = ankle); origin at the ankle, sole at z = -h. ``Leg(foot, links, gravity)``
    from explicit parameters (kg, m, kg m², m/s²) or ``Leg.desktop()`` (paper Fig. 8).

    Physics methods take one state ((n,) arrays; a float for n = 1) or a trajectory
    ((T, n) arrays) and return a float / (k,) array or a (T,) / (T, k) array. Arrays are read
    row by row in any layout (C or Fortran order, strided, reversed, either byte order);
    they must hold real numbers (float or int: a bool, complex, object or text array is
    InputError). Long batches release the GIL and stop on Ctrl-C (KeyboardInterrupt)."""

    def __new__(
        cls, foot: Foot, links: Sequence[Link], gravity: Optional[float] = None
    ) -> Leg: ...
    @staticmethod
    def desktop() -> Leg:
        """zmp-core's reference desktop leg (paper Fig. 8, models/leg.urdf), 2 joints."""
    @staticmethod
    def from_urdf(path: Union[str, "os.PathLike[str]"], gravity: Optional[float] = None) -> Leg:
        """A leg from a URDF file, by the simulator's loader (models/leg.urdf conventions);
        a missing or unsupported file raises ModelError."""
    @staticmethod
    def from_dict(d: LegParams) -> Leg:
        """A leg from the dict of ``to_dict()``."""
    def to_dict(self) -> LegParams:
        """The parameters: ``gravity`` (m/s²), ``foot``, ``links`` (kg, m, kg m²)."""
    @property
    def n_joints(self) -> int:
        """Number of joints n (joint 0 = ankle)."""
    @property
    def gravity(self) -> float:
        """g, m/s²."""
    @property
    def ankle_height(self) -> float:
        """h, m."""
    @property
    def total_mass(self) -> float:
        """Mass of foot and links, kg."""
    @property
    def sole(self) -> Tuple[float, float, float, float]:
        """(heel, toe, right, left), m."""
    @property
    def corners(self) -> npt.NDArray[np.float64]:
        """(4, 2) corner sensor positions (x, y), m."""
    def forward_kinematics(
        self, q: ArrayLike, qd: Optional[ArrayLike] = None, qdd: Optional[ArrayLike] = None
    ) -> Kinematics:
        """Forward kinematics, foot flat (inputs of eqs. 1-4, 8): joint, com (m), com_vel
        (m/s), com_acc (m/s²) as (..., n, 2); pitch (rad), pitch_rate (rad/s), pitch_acc
        (rad/s²) as (..., n)."""
    def center_of_mass(self, q: ArrayLike) -> npt.NDArray[np.float64]:
        """Centre of mass (x, z) of foot and links, m: (2,) or (T, 2)."""
    def linear_momentum(self, q: ArrayLike, qd: ArrayLike) -> npt.NDArray[np.float64]:
        """sum m_i (xd_i, zd_i), kg m/s: (2,) or (T, 2)."""
    @overload
    def angular_momentum(self, q: State, qd: State, phi1: Optional[float] = None) -> float: ...
    @overload
    def angular_momentum(
        self, q: Trajectory, qd: ArrayLike, phi1: Optional[float] = None
    ) -> npt.NDArray[np.float64]: ...
    @overload
    def angular_momentum(
        self, q: ArrayLike, qd: Trajectory, phi1: Optional[float] = None
    ) -> npt.NDArray[np.float64]: ...
    @overload
    def angular_momentum(
        self, q: ArrayLike, qd: ArrayLike, phi1: Optional[float] = None
    ) -> FloatOrArray:
        """K_Psi about Psi = (0, -phi1) (eq. 8), N m s; phi1 (m) defaults to h."""
    @overload
    def angular_momentum_about(self, q: State, qd: State, point: Sequence[float]) -> float: ...
    @overload
    def angular_momentum_about(
        self, q: Trajectory, qd: ArrayLike, point: ArrayLike
    ) -> npt.NDArray[np.float64]: ...
    @overload
    def angular_momentum_about(
        self, q: ArrayLike, qd: Trajectory, point: ArrayLike
    ) -> npt.NDArray[np.float64]: ...
    @overload
    def angular_momentum_about(self, q: ArrayLike, qd: ArrayLike, point: ArrayLike) -> FloatOrArray:
        """Angular momentum about the point (x, z) (m), N m s (eq. 8 for any point)."""
    @overload
    def gravity_moment(self, q: State) -> float: ...
    @overload
    def gravity_moment(self, q: Trajectory) -> npt.NDArray[np.float64]: ...
    @overload
    def gravity_moment(self, q: ArrayLike) -> FloatOrArray:
        """g sum m_i x_i (eqs. 8-14), N m."""
    def ground_reaction(
        self, q: ArrayLike, qd: Optional[ArrayLike] = None, qdd: Optional[ArrayLike] = None
    ) -> npt.NDArray[np.float64]:
        """(F_T, F_N) from motion (eqs. 3-4), N: (2,) or (T, 2)."""
    @overload
    def zmp(self, q: State, qd: Optional[State] = None, qdd: Optional[State] = None) -> float: ...
    @overload
    def zmp(
        self, q: Trajectory, qd: Optional[ArrayLike] = None, qdd: Optional[ArrayLike] = None
    ) -> npt.NDArray[np.float64]: ...
    @overload
    def zmp(
        self, q: ArrayLike, qd: Optional[ArrayLike] = None, qdd: Optional[ArrayLike] = None
    ) -> FloatOrArray:
        """ZMP from motion (eqs. 3-4), m; NaN where F_N <= 0."""
    @overload
    def momentum_and_zmp(
        self,
        q: State,
        qd: State,
        qdd: Optional[State] = None,
        phi1: Optional[float] = None,
    ) -> Tuple[float, float]: ...
    @overload
    def momentum_and_zmp(
        self,
        q: Trajectory,
        qd: ArrayLike,
        qdd: Optional[ArrayLike] = None,
        phi1: Optional[float] = None,
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    @overload
    def momentum_and_zmp(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        qdd: Optional[ArrayLike] = None,
        phi1: Optional[float] = None,
    ) -> Tuple[FloatOrArray, FloatOrArray]:
        """(K_Psi (eq. 8, N m s), ZMP from motion (eqs. 3-4, m; NaN where F_N <= 0)) from one
        forward kinematics per sample, bit for bit ``angular_momentum`` and ``zmp``."""
    def center_of_pressure(
        self, corner_forces: ArrayLike, min_normal_force: Optional[float] = None
    ) -> npt.NDArray[np.float64]:
        """(x, y, F_N) (m, m, N) from four corner forces (N) (Section 3); x, y NaN when
        unloaded. (3,) or (T, 3)."""
    def corner_forces_for(
        self, normal: Scalars, x: Scalars, y: Scalars
    ) -> npt.NDArray[np.float64]:
        """Corner forces (N) for a normal force (N, >= 0) at (x, y) (m): (4,) or (T, 4)."""
    @overload
    def ankle_torque(self, zmp: float, tangential: float, normal: float) -> float: ...
    @overload
    def ankle_torque(
        self, zmp: Sequence[float], tangential: Scalars, normal: Scalars
    ) -> npt.NDArray[np.float64]: ...
    @overload
    def ankle_torque(
        self, zmp: Scalars, tangential: Sequence[float], normal: Scalars
    ) -> npt.NDArray[np.float64]: ...
    @overload
    def ankle_torque(
        self, zmp: Scalars, tangential: Scalars, normal: Sequence[float]
    ) -> npt.NDArray[np.float64]: ...
    @overload
    def ankle_torque(self, zmp: Scalars, tangential: Scalars, normal: Scalars) -> FloatOrArray:
        """tau = m_0 g x_0 - h F_T - F_N p (eqs. 5-6), N m, for a ZMP p (m)."""
    @overload
    def ankle_torque_for_point_p(self, delta_prime: float, tangential: float, normal: float, phi1: Optional[float] = None) -> float: ...
    @overload
    def ankle_torque_for_point_p(
        self, delta_prime: Sequence[float], tangential: Scalars, normal: Scalars, phi1: Optional[float] = None
    ) -> npt.NDArray[np.float64]: ...
    @overload
    def ankle_torque_for_point_p(
        self, delta_prime: Scalars, tangential: Sequence[float], normal: Scalars, phi1: Optional[float] = None
    ) -> npt.NDArray[np.float64]: ...
    @overload
    def ankle_torque_for_point_p(
        self, delta_prime: Scalars, tangential: Scalars, normal: Sequence[float], phi1: Optional[float] = None
    ) -> npt.NDArray[np.float64]: ...
    @overload
    def ankle_torque_for_point_p(self, delta_prime: Scalars, tangential: Scalars, normal: Scalars, phi1: Optional[float] = None) -> FloatOrArray:
        """tau = m_0 g x_0 - phi1 F_T - F_N delta' (eq. 6 with phi1 for h), N m."""
    @overload
    def zmp_for_ankle_torque(self, tau: float, tangential: float, normal: float) -> float: ...
    @overload
    def zmp_for_ankle_torque(
        self, tau: Sequence[float], tangential: Scalars, normal: Scalars
    ) -> npt.NDArray[np.float64]: ...
    @overload
    def zmp_for_ankle_torque(
        self, tau: Scalars, tangential: Sequence[float], normal: Scalars
    ) -> npt.NDArray[np.float64]: ...
    @overload
    def zmp_for_ankle_torque(
        self, tau: Scalars, tangential: Scalars, normal: Sequence[float]
    ) -> npt.NDArray[np.float64]: ...
    @overload
    def zmp_for_ankle_torque(self, tau: Scalars, tangential: Scalars, normal: Scalars) -> FloatOrArray:
        """The ZMP (m) an ankle torque (N m) produces (eq. 5); normal must be > 0."""
    def inverse_dynamics(
        self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike
    ) -> npt.NDArray[np.float64]:
        """Joint torques (N m) on a fixed foot: (n,) or (T, n)."""
    def forward_dynamics(
        self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike
    ) -> npt.NDArray[np.float64]:
        """Joint accelerations (rad/s²) on a fixed foot: (n,) or (T, n)."""

@final
class StepResult:
    """One controller tick (eq. 14): torque (N m), K estimate (N m s), point P and ZMP
    command (m), CoP (m), F_N and F_T (N), gravity moment (N m), status bits and names."""

    # <generated: step result> (tests/tick_io.rs, from zmp-core's TickOutput::FIELDS)
    def __new__(
        cls,
        ankle_torque: float,
        momentum: float,
        delta_prime_law: float,
        delta_prime: float,
        zmp_command: float,
        cop_x: float,
        cop_y: float,
        normal_force: float,
        tangential_force: float,
        gravity_moment: float,
        momentum_reference: float,
        disturbance: float,
        status: int,
    ) -> StepResult:
        """The result of these values (what unpickling calls); ``status`` an int of 32 bits."""
    @property
    def ankle_torque(self) -> float:
        """Ankle torque to command (on the shank, about +y), after saturation: ``tau = m_0 g x_0 - phi1 F_T - F_N delta'`` (eq. 6 with ``phi1`` for ``h``). Unit: N m."""
    @property
    def momentum(self) -> float:
        """``K_Psi``, the angular momentum about ``Psi`` from the encoders (eq. 8; 0 if the encoders are invalid). Unit: N m s."""
    @property
    def delta_prime_law(self) -> float:
        """Point P from the law (eq. 14) before the sole clamp, ``delta'_law``. Unit: m."""
    @property
    def delta_prime(self) -> float:
        """Point P after the sole clamp, ``delta'``. Unit: m."""
    @property
    def zmp_command(self) -> float:
        """The ZMP on the ground the commanded torque produces, after clamp and saturation (eqs. 5-6). Unit: m."""
    @property
    def cop_x(self) -> float:
        """Measured centre of pressure x (0 when unloaded or invalid). Unit: m."""
    @property
    def cop_y(self) -> float:
        """Measured centre of pressure y (0 when unloaded or invalid). Unit: m."""
    @property
    def normal_force(self) -> float:
        """Measured total normal force ``F_N`` (0 when invalid). Unit: N."""
    @property
    def tangential_force(self) -> float:
        """Estimated tangential force ``F_T``. Unit: N."""
    @property
    def gravity_moment(self) -> float:
        """Gravity moment ``G = g sum_i m_i x_i`` (eq. 12). Unit: N m."""
    @property
    def momentum_reference(self) -> float:
        """The momentum reference the law followed: the input's ``K_ref`` plus the posture loop's term (0 when the reference or the encoders are invalid). Unit: N m s."""
    @property
    def disturbance(self) -> float:
        """The disturbance observer's estimate of the unmodelled moment ``d`` in ``dK/dt = G - F_N delta' + d`` (0 without the observer). Unit: N m."""
    # </generated: step result>
    @property
    def status(self) -> Status:
        """The status flags (an ``enum.IntFlag``, so an ``int`` of zmp-core's bits)."""
    @property
    def flags(self) -> List[str]:
        """Names of the status flags set."""
    @property
    def law_applied(self) -> bool:
        """True if the law was applied (foot loaded, inputs valid)."""
    def to_dict(self) -> StepDict:
        """Every field as a dict, plus ``flags``."""

@final
class MomentumController:
    """The momentum controller (Section 4, eq. 14 with gain k; eq. 15 closed loop).
    Keywords left out take zmp-core's defaults for the leg; ``calibration_gain`` (N per raw
    unit) must be finite and > 0. Usable from several threads: each call runs whole, one at
    a time."""

    def __new__(
        cls,
        leg: Leg,
        *,
        gain: Optional[float] = ...,
        phi1: Optional[float] = ...,
        sole_margin: Optional[float] = ...,
        torque_limit: Optional[float] = ...,
        min_normal_force: Optional[float] = ...,
        dt: Optional[float] = ...,
        tangential_force: Optional[TangentialForce] = ...,
        ft_cutoff: Optional[float] = ...,
        calibration_gain: Optional[Sequence[float]] = ...,
        calibration_offset: Optional[Sequence[float]] = ...,
        posture: Optional[PostureConfig] = ...,
        estimator: Optional[EstimatorConfig] = ...,
        observer: Optional[ObserverConfig] = ...,
        fault_detection: Union[bool, FaultConfig, None] = ...,
    ) -> MomentumController: ...
    @staticmethod
    def from_config(leg: Leg, config: Mapping[str, Any]) -> MomentumController:
        """A controller from the dict of ``config`` (any subset of the constructor's
        keywords)."""
    @property
    def leg(self) -> Leg: ...
    @property
    def config(self) -> ControllerConfig:
        """The configuration in force (SI units)."""
    def reset(self) -> None:
        """Forget every filter's state (F_T, estimator, observer)."""
    def step(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        corner_forces: ArrayLike,
        k_ref: float = 0.0,
        torques: Optional[ArrayLike] = None,
    ) -> StepResult:
        """One tick: q (rad), qd (rad/s) of shape (n,), 4 corner forces (N), K_ref (N m s),
        the joint torques of the last hold (N m, (n,); read by the estimator)."""
    def run(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        corner_forces: ArrayLike,
        k_ref: Optional[ArrayLike] = None,
        torques: Optional[ArrayLike] = None,
    ) -> ControllerRun:
        """Tick over (T, n), (T, n), (T, 4) arrays, K_ref (float or (T,)) and the torques of
        the hold before each tick ((n,) or (T, n)); (T,) results."""

@final
class FixedFootRig:
    """The leg on a fixed, flat foot under held joint torques (RK4), ideal sensors."""

    q: npt.NDArray[np.float64]
    qd: npt.NDArray[np.float64]
    def __new__(
        cls,
        leg: Leg,
        q: ArrayLike,
        qd: Optional[ArrayLike] = None,
        tau: Optional[ArrayLike] = None,
    ) -> FixedFootRig: ...
    @property
    def leg(self) -> Leg: ...
    @property
    def tau(self) -> npt.NDArray[np.float64]:
        """Joint torques applied now, N m."""
    def read(self) -> RigReading:
        """Ideal sensor readings: q, qd, qdd, tangential, normal (N), zmp (m), corner_forces."""
    def advance(self, tau: ArrayLike, dt: float, substeps: Optional[int] = None) -> None:
        """Apply tau (N m) for dt (s) in ``substeps`` RK4 steps (an integer, 1 to 100000;
        else InputError; default 1)."""


def run_scenario(
    scenario: Union[Mapping[str, Any], str, "os.PathLike[str]"],
    seed: Optional[int] = None,
    mcap: Optional[Union[str, "os.PathLike[str]"]] = None,
    *,
    columns: Optional[Sequence[str]] = None,
    every: Optional[int] = None,
    max_steps: Optional[int] = None,
    encoding: Optional[Literal["json", "protobuf"]] = None,
    overwrite: bool = False,
) -> RunResult:
    """Run a scenario (a dict with the TOML structure, a TOML text, a path, or a built-in name)
    in the rapier simulation exactly as ``zmp run`` does (paper Sections 3-4), the interpreter
    released. Returns a ``zmp.types.RunResult``: ``{"samples": {column: (T,) array},
    "joint_names": [...], "events": [...], "summary": {...}, "expectations": [...],
    "fall_time": float | None, "metadata": {...}}``; SI units; the samples are float64 but
    ``sim.status`` (uint32) and ``sim.fallen`` (bool). ``mcap``
    writes the log ``zmp run -o`` writes, by the same rules (docs/outputs.md): written beside
    and renamed when finished, never over the scenario or the model, over an existing file
    only with ``overwrite=True`` and only if it is a finished MCAP log. ``columns`` selects the sample columns returned,
    ``every`` keeps every n-th tick (memory: 8 bytes per column per kept tick), ``max_steps``
    bounds ticks x substeps, ``encoding`` (``"json"`` or ``"protobuf"``) replaces the
    scenario's ``[output] encoding`` of the log. Raises ConfigError for a bad scenario or keyword (a dict's error
    names the key path, e.g. ``sim.controller.gain``), ModelError for a bad model, InputError
    for an unknown column, FileError when a file cannot be read or written; Ctrl-C raises
    KeyboardInterrupt within about 10 ms."""
    ...

def builtin_scenarios() -> List[Tuple[str, str]]:
    """The built-in scenarios as (name, description) pairs, as ``zmp list`` prints them."""
    ...

def signals(joint_names: Sequence[str]) -> List[Signal]:
    """The logged signals of a model with these joint names (URDF names in chain order, e.g.
    ``run["joint_names"]``), one dict per column: ``path`` (the key in ``samples``, the MCAP
    message path without its leading slash: ``momentum.true``, ``joints.knee.angle``,
    ``corner_forces.raw[0]``), ``topic``, ``field``, ``unit``, ``description`` and ``kind``
    (``float``, ``integer`` or ``boolean``)."""

def load_model(path: Union[str, "os.PathLike[str]"]) -> dict[str, Any]:
    """The simulator's model of a URDF file or ``"builtin:leg"`` as zmp-sim loads it: ``name``,
    ``bodies`` (foot first: ``name``, ``mass`` kg, ``com`` (x, y, z) m, ``inertia`` 3x3 kg m^2
    about the COM), ``joints`` (ankle first: ``name``, ``origin`` m, ``limits`` rad or None,
    ``effort`` N m, ``damping`` N m s/rad, ``friction`` N m), ``sole`` (``heel``, ``toe``,
    ``right``, ``left``, m), ``ankle_height`` m, ``corners`` (four (x, y), m), ``points``
    (``name``, ``body``, ``offset`` m). Raises ModelError for a missing or refused file."""
    ...

def sim_defaults() -> dict[str, Any]:
    """The simulator's default configuration (a scenario's ``[sim]`` table with every key at
    its default): ``dt`` s, ``substeps``, ``gravity`` m/s^2, ``ground`` (``friction``,
    ``corner_radius`` m, ``contact_frequency`` Hz,
    ``contact_damping_ratio``), ``sensors``, ``controller``, ..."""
    ...

# Sweeps (``zmp.sweep`` in ``zmp/_sweep.py`` calls these). A point is a plain dict (it
# pickles); a row is a ``types.SweepRow`` plus the swept keys.
@final
class SweepPoints:
    """The points of a sweep, made one at a time as they are taken (memory does not depend
    on the number of points): ``len()``, ``points[i]`` and iteration give each as a dict
    (it pickles), in grid order."""

    def __len__(self) -> int: ...
    def __getitem__(self, key: int, /) -> dict[str, Any]: ...
    def __iter__(self) -> Iterator[dict[str, Any]]: ...

def sweep_points(
    scenario: Union[dict[str, Any], str, "os.PathLike[str]"],
    grid: dict[str, Sequence[Any]],
    *,
    seeds: Optional[Iterable[int]] = None,
    max_steps: Optional[int] = None,
) -> SweepPoints:
    """The points of a sweep, validated before any runs, made one at a time in grid order
    (the first key the outermost loop, the seeds innermost); ``seeds`` any iterable of ints
    (a ``range`` is held as its ends). Raises ConfigError for a bad key or value (naming
    both) or a sweep past ``SWEEP_LIMITS``, ModelError for a bad model."""
    ...

def sweep_run(point: dict[str, Any]) -> dict[str, Any]:
    """Runs one point of ``sweep_points`` (the interpreter released) and returns its row:
    ``index``, ``seed``, the swept keys, the summary figures (SI units, None without data)
    and ``expectations_ok``, in that order. Ctrl-C raises KeyboardInterrupt."""
