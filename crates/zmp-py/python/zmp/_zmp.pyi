"""Type stubs of the native module zmp._zmp (re-exported by zmp). SI units throughout;
REP-103 axes (x forward, z up); angles, rates, torques and momenta about +y."""

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[float, Sequence[float], Sequence[Sequence[float]], npt.NDArray[np.float64]]
FloatOrArray = Union[float, npt.NDArray[np.float64]]

__version__: str
#: Batches of at least this many samples release the GIL while computing.
DETACH_THRESHOLD: int
#: ``(name, bit)`` of every controller status flag, from zmp-core.
STATUS_FLAGS: List[Tuple[str, int]]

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

class Leg:
    """A planar leg: the foot (link 0) and 1 to 6 links on revolute joints about +y
    (joint 0 = ankle); origin at the ankle, sole at z = -h. ``Leg(foot, links, gravity)``
    from explicit parameters (kg, m, kg m², m/s²) or ``Leg.desktop()`` (paper Fig. 8).

    Physics methods take one state ((n,) arrays; a float for n = 1) or a trajectory
    ((T, n) arrays) and return a float / (k,) array or a (T,) / (T, k) array. Arrays are read
    row by row in any layout (C or Fortran order, strided, reversed, either byte order);
    they must hold real numbers (float or int: a bool, complex, object or text array is
    InputError). Long batches release the GIL and stop on Ctrl-C (KeyboardInterrupt)."""

    def __init__(
        self, foot: Dict[str, Any], links: List[Dict[str, Any]], gravity: Optional[float] = None
    ) -> None: ...
    @staticmethod
    def desktop() -> Leg:
        """zmp-core's reference desktop leg (paper Fig. 8, models/leg.urdf), 2 joints."""
    @staticmethod
    def from_urdf(path: Union[str, "os.PathLike[str]"], gravity: Optional[float] = None) -> Leg:
        """A leg from a URDF file, by the simulator's loader (models/leg.urdf conventions);
        a missing or unsupported file raises ModelError."""
    @staticmethod
    def from_dict(d: Dict[str, Any]) -> Leg:
        """A leg from the dict of ``to_dict()``."""
    def to_dict(self) -> Dict[str, Any]:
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
    ) -> Dict[str, npt.NDArray[np.float64]]:
        """Forward kinematics, foot flat (inputs of eqs. 1-4, 8): joint, com (m), com_vel
        (m/s), com_acc (m/s²) as (..., n, 2); pitch (rad), pitch_rate (rad/s), pitch_acc
        (rad/s²) as (..., n)."""
    def center_of_mass(self, q: ArrayLike) -> npt.NDArray[np.float64]:
        """Centre of mass (x, z) of foot and links, m: (2,) or (T, 2)."""
    def linear_momentum(self, q: ArrayLike, qd: ArrayLike) -> npt.NDArray[np.float64]:
        """sum m_i (xd_i, zd_i), kg m/s: (2,) or (T, 2)."""
    def angular_momentum(
        self, q: ArrayLike, qd: ArrayLike, phi1: Optional[float] = None
    ) -> FloatOrArray:
        """K_Psi about Psi = (0, -phi1) (eq. 8), N m s; phi1 (m) defaults to h."""
    def angular_momentum_about(
        self, q: ArrayLike, qd: ArrayLike, point: ArrayLike
    ) -> FloatOrArray:
        """Angular momentum about the point (x, z) (m), N m s (eq. 8 for any point)."""
    def gravity_moment(self, q: ArrayLike) -> FloatOrArray:
        """g sum m_i x_i (eqs. 8-14), N m."""
    def ground_reaction(
        self, q: ArrayLike, qd: Optional[ArrayLike] = None, qdd: Optional[ArrayLike] = None
    ) -> npt.NDArray[np.float64]:
        """(F_T, F_N) from motion (eqs. 3-4), N: (2,) or (T, 2)."""
    def zmp(
        self, q: ArrayLike, qd: Optional[ArrayLike] = None, qdd: Optional[ArrayLike] = None
    ) -> FloatOrArray:
        """ZMP from motion (eqs. 3-4), m; NaN where F_N <= 0."""
    def center_of_pressure(
        self, corner_forces: ArrayLike, min_normal_force: Optional[float] = None
    ) -> npt.NDArray[np.float64]:
        """(x, y, F_N) (m, m, N) from four corner forces (N) (Section 3); x, y NaN when
        unloaded. (3,) or (T, 3)."""
    def corner_forces_for(
        self, normal: ArrayLike, x: ArrayLike, y: ArrayLike
    ) -> npt.NDArray[np.float64]:
        """Corner forces (N) for a normal force (N, >= 0) at (x, y) (m): (4,) or (T, 4)."""
    def ankle_torque(
        self, zmp: ArrayLike, tangential: ArrayLike, normal: ArrayLike
    ) -> FloatOrArray:
        """tau = m_0 g x_0 - h F_T - F_N p (eqs. 5-6), N m, for a ZMP p (m)."""
    def ankle_torque_for_point_p(
        self,
        delta_prime: ArrayLike,
        tangential: ArrayLike,
        normal: ArrayLike,
        phi1: Optional[float] = None,
    ) -> FloatOrArray:
        """tau = m_0 g x_0 - phi1 F_T - F_N delta' (eq. 6 with phi1 for h), N m."""
    def zmp_for_ankle_torque(
        self, tau: ArrayLike, tangential: ArrayLike, normal: ArrayLike
    ) -> FloatOrArray:
        """The ZMP (m) an ankle torque (N m) produces (eq. 5); normal must be > 0."""
    def inverse_dynamics(
        self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike
    ) -> npt.NDArray[np.float64]:
        """Joint torques (N m) on a fixed foot: (n,) or (T, n)."""
    def forward_dynamics(
        self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike
    ) -> npt.NDArray[np.float64]:
        """Joint accelerations (rad/s²) on a fixed foot: (n,) or (T, n)."""

class StepResult:
    """One controller tick (eq. 14): torque (N m), K estimate (N m s), point P and ZMP
    command (m), CoP (m), F_N and F_T (N), gravity moment (N m), status bits and names."""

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
    status: int
    @property
    def flags(self) -> List[str]:
        """Names of the status flags set."""
    @property
    def law_applied(self) -> bool:
        """True if the law was applied (foot loaded, inputs valid)."""
    def to_dict(self) -> Dict[str, Any]:
        """Every field as a dict, plus ``flags``."""

class MomentumController:
    """The momentum controller (Section 4, eq. 14 with gain k; eq. 15 closed loop).
    Keywords left out take zmp-core's defaults for the leg; ``calibration_gain`` (N per raw
    unit) must be finite and > 0. Usable from several threads: each call runs whole, one at
    a time."""

    def __init__(
        self,
        leg: Leg,
        *,
        gain: Optional[float] = ...,
        phi1: Optional[float] = ...,
        sole_margin: Optional[float] = ...,
        torque_limit: Optional[float] = ...,
        min_normal_force: Optional[float] = ...,
        dt: Optional[float] = ...,
        tangential_force: Optional[str] = ...,
        ft_cutoff: Optional[float] = ...,
        calibration_gain: Optional[Sequence[float]] = ...,
        calibration_offset: Optional[Sequence[float]] = ...,
        posture: Optional[Dict[str, float]] = ...,
        estimator: Optional[Dict[str, float]] = ...,
        observer: Optional[Dict[str, float]] = ...,
        fault_detection: Union[bool, Dict[str, float], None] = ...,
    ) -> None: ...
    @staticmethod
    def from_config(leg: Leg, config: Dict[str, Any]) -> MomentumController:
        """A controller from the dict of ``config``."""
    @property
    def leg(self) -> Leg: ...
    @property
    def config(self) -> Dict[str, Any]:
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
    ) -> Dict[str, npt.NDArray[Any]]:
        """Tick over (T, n), (T, n), (T, 4) arrays, K_ref (float or (T,)) and the torques of
        the hold before each tick ((n,) or (T, n)); (T,) results."""

class FixedFootRig:
    """The leg on a fixed, flat foot under held joint torques (RK4), ideal sensors."""

    q: npt.NDArray[np.float64]
    qd: npt.NDArray[np.float64]
    def __init__(
        self,
        leg: Leg,
        q: ArrayLike,
        qd: Optional[ArrayLike] = None,
        tau: Optional[ArrayLike] = None,
    ) -> None: ...
    @property
    def leg(self) -> Leg: ...
    @property
    def tau(self) -> npt.NDArray[np.float64]:
        """Joint torques applied now, N m."""
    def read(self) -> Dict[str, Any]:
        """Ideal sensor readings: q, qd, qdd, tangential, normal (N), zmp (m), corner_forces."""
    def advance(self, tau: ArrayLike, dt: float, substeps: int = 1) -> None:
        """Apply tau (N m) for dt (s) in ``substeps`` RK4 steps (an integer, 1 to 100000;
        else InputError)."""


def run_scenario(
    scenario: Union[Dict[str, Any], str, "os.PathLike[str]"],
    seed: Optional[int] = None,
    mcap: Optional[Union[str, "os.PathLike[str]"]] = None,
    *,
    columns: Optional[List[str]] = None,
    every: Optional[int] = None,
    max_steps: Optional[int] = None,
) -> Dict[str, Any]:
    """Run a scenario (a dict with the TOML structure, a TOML text, a path, or a built-in name)
    in the rapier simulation exactly as ``zmp run`` does (paper Sections 3-4), the interpreter
    released. Returns ``{"samples": {column: (T,) array}, "events": [...], "summary": {...},
    "expectations": [...], "fall_time": float | None, "metadata": {...}}``; SI units. ``mcap``
    writes the log ``zmp run -o`` writes. ``columns`` selects the sample columns returned,
    ``every`` keeps every n-th tick (memory: 8 bytes per column per kept tick), ``max_steps``
    bounds ticks x substeps. Raises ConfigError for a bad scenario or keyword (a dict's error
    names the key path, e.g. ``sim.controller.gain``), ModelError for a bad model, InputError
    for an unknown column, FileError when a file cannot be read or written; Ctrl-C raises
    KeyboardInterrupt within about 10 ms."""
    ...

def builtin_scenarios() -> List[Tuple[str, str]]:
    """The built-in scenarios as (name, description) pairs, as ``zmp list`` prints them."""
    ...

def signals(joint_names: Sequence[str]) -> List[Dict[str, str]]:
    """The logged signals of a model with these joint names (URDF names in chain order, e.g.
    ``run["joint_names"]``), one dict per column: ``path`` (the key in ``samples``, the MCAP
    message path without its leading slash: ``momentum.true``, ``joints.knee.angle``,
    ``corner_forces.raw[0]``), ``topic``, ``field``, ``unit``, ``description`` and ``kind``
    (``float``, ``integer`` or ``boolean``)."""
    ...

# Sweeps (``zmp.sweep`` in ``zmp/_sweep.py`` calls these). A point and a row are typed
# ``Dict[str, Any]``: no ``SweepRow`` TypedDict yet (``zmp/types.py`` is not on main).
def sweep_points(
    scenario: Union[Dict[str, Any], str, "os.PathLike[str]"],
    grid: Dict[str, Sequence[Any]],
    *,
    seeds: Optional[Sequence[int]] = None,
    max_steps: Optional[int] = None,
) -> List[Dict[str, Any]]:
    """The points of a sweep, validated before any runs, as dicts (they pickle) in grid order
    (the first key the outermost loop, the seeds innermost). Raises ConfigError for a bad key
    or value (naming both), ModelError for a bad model."""
    ...

def sweep_run(point: Dict[str, Any]) -> Dict[str, Any]:
    """Runs one point of ``sweep_points`` (the interpreter released) and returns its row:
    ``index``, ``seed``, the swept keys, the summary figures (SI units, None without data)
    and ``expectations_ok``, in that order. Ctrl-C raises KeyboardInterrupt."""
