"""Type stubs of the extension module ``dany._dany`` (hand-written, checked by stubtest)."""

import math
import os
from collections.abc import Callable, Mapping, Sequence
from typing import Any, final, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray
from typing_extensions import disjoint_base

# Everything the extension exports (pyo3 builds the runtime __all__; stubtest checks that the
# two lists agree: add a name here when you add a #[pyfunction] or #[pyclass]).
__all__ = [
    "__version__",
    "DanyError",
    "BalanceFirmware",
    "VirtualRobot",
    "board_frame",
    "board_request",
    "robot_check",
    "robot_file_toml",
    "robot_replay",
    "robot_run",
    "model_urdf",
    "robot_sensor_codes",
    "gait_joint_demand",
    "fuzzy_pd",
    "fuzzy_pd_region",
    "fuzzy_pd_rules",
    "FuzzyPD",
    "FuzzyPDActuator",
    "Engine",
    "ControlSurface",
    "PID",
    "StateFeedback",
    "DiscreteStateSpace",
    "ZMP_DEFAULT_MIN_FORCE",
    "zmp_from_wrenches",
    "zmp_from_multibody",
    "zmp_from_com",
    "zmp_from_ankle_torque",
    "zmp_lateral_total",
    "zmp_from_sensors",
    "zmp_combined",
    "zmp_foot_corners",
    "SupportPolygon",
    "SupportInterval",
    "interpolate",
    "polyval",
    "hip_z",
    "hip_x",
    "foot_x",
    "foot_z",
    "choose_gait",
    "gait_zmp",
    "Gait",
    "LegGeometry",
    "BipedMassModel",
    "gait_joint_angles",
    "Simulation",
    "Snapshot",
    "config_toml",
    "balance_tilt",
    "balance_push",
    "balance_push_ramp",
    "balance_push_limit",
    "balance_limit",
    "walk",
    "walk_choose",
    "walk_sagittal",
    "walk_push_limit",
]

__version__: str

class DanyError(ValueError):
    """A parameter is out of range, not finite, mismatched or malformed. A ValueError."""

# --- fuzzy ---
@overload
def fuzzy_pd(e: float, r: float, l: float) -> float: ...
@overload
def fuzzy_pd(e: ArrayLike, r: ArrayLike, l: float) -> NDArray[np.float64]:
    """Crisp output u* of the 4-rule fuzzy PD in closed form [4.44].

    Parameters
    ----------
    e : float or array_like
        Scaled error E = Ge * error [-] (dimensionless).
    r : float or array_like
        Scaled rate R = Gr * rate [-] (broadcast against `e`).
    l : float
        Membership constant L = H > 0 [-] [4.39].

    Returns
    -------
    float or ndarray
        u* in [-L, L]; an array when either input is one.
    """

@overload
def fuzzy_pd_region(e: float, r: float, l: float) -> int: ...
@overload
def fuzzy_pd_region(e: ArrayLike, r: ArrayLike, l: float) -> NDArray[np.int64]:
    """The region IC1..IC20 of [4.44] holding (E, R), as 1..20.

    Parameters
    ----------
    e : float or array_like
        Scaled error E = Ge * error [-] (dimensionless).
    r : float or array_like
        Scaled rate R = Gr * rate [-] (broadcast against `e`).
    l : float
        Membership constant L = H > 0 [-] [4.39].
    """

@overload
def fuzzy_pd_rules(e: float, r: float, l: float) -> float: ...
@overload
def fuzzy_pd_rules(e: ArrayLike, r: ArrayLike, l: float) -> NDArray[np.float64]:
    """u* from the four rules through the general engine ([4.39]-[4.43]).

    Parameters
    ----------
    e : float or array_like
        Scaled error E = Ge * error [-] (dimensionless).
    r : float or array_like
        Scaled rate R = Gr * rate [-] (broadcast against `e`).
    l : float
        Membership constant L = H > 0 [-] [4.39].
    """

@final
class FuzzyPD:
    """The incremental fuzzy PD controller [4.36]-[4.44].

    Parameters
    ----------
    ge : float
        Error gain Ge [1/m] (per unit of the measurement), > 0; default 50.
    gr : float
        Rate gain Gr [s/m], >= 0; default 0.5.
    gu : float
        Output gain Gu [rad] per tick (the output's unit), > 0; default 0.006.
    l : float
        Membership constant L = H > 0 [-] (dimensionless) [4.39]; default 1.
    dt : float
        Sampling period in [s], > 0 (the rate [4.38] divides by it); default 0.01.
    theta : float
        Error boundary on |E| [-], >= 0 [4.36]; default 0.3.
    inc : float
        Increment of the incremental gain G_inc per tick [rad] (the unit of `gu`), > 0;
        default 0.0005.
    restart : bool
        Restart the gain ramp each time |E| returns inside theta (erratum E6); default False.

    Examples
    --------
    >>> c = FuzzyPD(ge=50.0, gr=0.5, gu=0.006, dt=0.01)
    >>> dphi = c.step(0.0, 0.004)  # set point and measured lateral ZMP [m] -> increment [rad]
    """

    def __new__(
        cls,
        *,
        ge: float = 50.0,
        gr: float = 0.5,
        gu: float = 0.006,
        l: float = 1.0,
        dt: float = 0.01,
        theta: float = 0.3,
        inc: float = 0.0005,
        restart: bool = False,
    ) -> FuzzyPD: ...
    def step(self, setpoint: float, measured: float) -> float:
        """One tick: the output increment.

        Parameters
        ----------
        setpoint : float
            Wanted value of the measurement (e.g. the lateral ZMP in [m]).
        measured : float
            Measured plant output y [4.37], in the unit of `setpoint` (e.g. [m]).

        Returns
        -------
        float
            The output increment Gu * u* (e.g. [rad]) [4.36] (erratum E7).
        """
    def run(self, setpoints: ArrayLike, measured: ArrayLike) -> NDArray[np.float64]:
        """Runs `step` over arrays, in order; returns the increments.

        Parameters
        ----------
        setpoints : array_like
            Set points, one per tick (e.g. the lateral ZMP in [m]).
        measured : array_like
            Measurements, one per tick, in the unit of `setpoints` (e.g. [m]); broadcast
            against `setpoints`.

        Returns
        -------
        ndarray
            The output increments (e.g. [rad]), one per tick.
        """
    def reset(self) -> None:
        """Back to the reset state (no previous error, G_inc = 0)."""
    @property
    def incremental_gain(self) -> float:
        """The current incremental gain G_inc."""
    @property
    def params(self) -> dict[str, float]:
        """The parameters."""

@final
class FuzzyPDActuator:
    """The incremental fuzzy PD accumulated into a command kept in [min, max].

    Parameters
    ----------
    ge, gr, gu, l, dt, theta, inc, restart
        As for :class:`FuzzyPD` (same defaults).
    initial : float
        Initial command, in the output's unit (e.g. [rad]); default 0.
    min : float
        Lowest command (e.g. [rad]); default -inf.
    max : float
        Highest command (e.g. [rad]); default +inf.
    """

    def __new__(
        cls,
        *,
        ge: float = 50.0,
        gr: float = 0.5,
        gu: float = 0.006,
        l: float = 1.0,
        dt: float = 0.01,
        theta: float = 0.3,
        inc: float = 0.0005,
        restart: bool = False,
        initial: float = 0.0,
        min: float = -math.inf,
        max: float = math.inf,
    ) -> FuzzyPDActuator: ...
    def step(self, setpoint: float, measured: float) -> float:
        """One tick: adds the increment and returns the command.

        Parameters
        ----------
        setpoint : float
            Wanted value of the measurement (e.g. the lateral ZMP in [m]).
        measured : float
            Measured plant output, in the unit of `setpoint` (e.g. [m]).

        Returns
        -------
        float
            The new command (e.g. [rad]), within [min, max].
        """
    def reset(self) -> None:
        """Back to the reset state and the initial command."""
    @property
    def command(self) -> float:
        """The current command."""
    @property
    def params(self) -> dict[str, float]:
        """The parameters."""

@final
class Engine:
    """A general fuzzy inference engine; rules are text.

    Parameters
    ----------
    inputs : dict
        ``{name: {"range": (min, max), "terms": {term: ("triangle", a, b, c), ...}}}``;
        kinds: ramp_up, ramp_down, triangle, trapezoid, gaussian, singleton.
    outputs : dict
        Same form; an optional ``"default"`` is returned when no rule fires.
    rules : list of str
        ``"if error is ep and rate is rn then output is oz [with 0.5]"``.
    conjunction : str
        AND: "min" (Zadeh), "product", "lukasiewicz".
    disjunction : str
        OR: "max", "probabilistic_sum", "bounded_sum".
    implication : str
        "min" (Mamdani) or "product".
    aggregation : str
        How rules are joined: "max", "probabilistic_sum", "bounded_sum" (Lukasiewicz).
    defuzzifier : str
        "weighted_average" (centre of gravity over singletons [4.43]) or "centroid".
    """

    def __new__(
        cls,
        inputs: dict[str, Any],
        outputs: dict[str, Any],
        rules: Sequence[str],
        *,
        conjunction: str = "min",
        disjunction: str = "max",
        implication: str = "min",
        aggregation: str = "max",
        defuzzifier: str = "weighted_average",
    ) -> Engine: ...
    @staticmethod
    def fuzzy_pd(l: float) -> Engine:
        """The chapter's 4-rule controller on inputs ``error`` and ``rate``.

        Parameters
        ----------
        l : float
            Membership constant L = H > 0 [-] (dimensionless) [4.39].
        """
    def add_rule(self, rule: str) -> None:
        """Adds a rule written as text.

        Parameters
        ----------
        rule : str
            The rule.
        """
    @property
    def input_names(self) -> list[str]:
        """Input variable names, in order."""
    @property
    def output_names(self) -> list[str]:
        """Output variable names, in order."""
    @property
    def rules(self) -> list[str]:
        """The rules' texts."""
    def evaluate(self, inputs: dict[str, float]) -> dict[str, float]:
        """Evaluates for inputs given by name.

        Parameters
        ----------
        inputs : dict
            ``{input name: value}``.
        """
    def evaluate_array(self, inputs: ArrayLike) -> NDArray[np.float64]:
        """Evaluates many points: (n, n_inputs) in, (n, n_outputs) out.

        Parameters
        ----------
        inputs : array_like
            Shape (n, n_inputs), columns in the order of `input_names`, each in the unit
            of its variable's range [-].
        """
    def explain(self, inputs: dict[str, float]) -> dict[str, Any]:
        """Input degrees, rule firing strengths, outputs and aggregated sets.

        Parameters
        ----------
        inputs : dict
            ``{input name: value}``.
        """

@final
class ControlSurface:
    """The control surface u*(E, R) as a look-up table (section 5.5.1).

    Parameters
    ----------
    l : float
        Membership constant L = H > 0 [-] (dimensionless) [4.39].
    n_e : int
        Points along E, >= 2.
    n_r : int
        Points along R, >= 2.
    e_max : float, optional
        Half-span in E [-] (default L; beyond L the surface is saturated).
    r_max : float, optional
        Half-span in R [-] (default L).
    """

    def __new__(
        cls, l: float, n_e: int = 33, n_r: int = 33, e_max: float | None = None, r_max: float | None = None
    ) -> ControlSurface: ...
    @overload
    def eval(self, e: float, r: float) -> float: ...
    @overload
    def eval(self, e: ArrayLike, r: ArrayLike) -> NDArray[np.float64]:
        """Bilinear interpolation of the table.

        Parameters
        ----------
        e : float or array_like
            Scaled error E = Ge * error [-] (dimensionless).
        r : float or array_like
            Scaled rate R = Gr * rate [-] (broadcast against `e`).
        """
    def max_error(self, oversample: int = 4) -> float:
        """Largest |table - closed form| on a grid `oversample` times finer.

        Parameters
        ----------
        oversample : int
            Refinement factor, >= 1.
        """
    def to_c_header(self, name: str = "dany_surface") -> str:
        """The table as a C header with ``<name>_eval(e, r)``.

        Parameters
        ----------
        name : str
            A C identifier.
        """
    @property
    def l(self) -> float:
        """The constant L."""
    @property
    def e_axis(self) -> NDArray[np.float64]:
        """Grid of E, shape (n_e,)."""
    @property
    def r_axis(self) -> NDArray[np.float64]:
        """Grid of R, shape (n_r,)."""
    @property
    def table(self) -> NDArray[np.float64]:
        """Samples, shape (n_e, n_r)."""

# --- control ---
@final
class PID:
    """Discrete PID [4.31]-[4.34] with output limits and anti-windup.

    Parameters
    ----------
    kp : float
        Proportional gain [output unit / error unit], >= 0.
    ki : float
        Integral gain [output unit / (error unit s)], >= 0.
    kd : float
        Derivative gain [output unit s / error unit], >= 0.
    dt : float
        Sampling period in [s], > 0.
    output_min : float
        Lowest output [output unit] (e.g. [rad]); default -inf.
    output_max : float
        Highest output [output unit]; default +inf. The integral stops growing while
        the output is held at a limit (anti-windup).
    """

    def __new__(
        cls,
        kp: float,
        ki: float = 0.0,
        kd: float = 0.0,
        *,
        dt: float,
        output_min: float = -math.inf,
        output_max: float = math.inf,
    ) -> PID: ...
    def step(self, setpoint: float, measured: float) -> float:
        """One tick.

        Parameters
        ----------
        setpoint : float
            Wanted value [error unit] (e.g. the lateral ZMP in [m]).
        measured : float
            Measured value [error unit]; the error is ``setpoint - measured``.

        Returns
        -------
        float
            The output [output unit], within [output_min, output_max].
        """
    def reset(self) -> None:
        """Back to the reset state."""
    @property
    def integral(self) -> float:
        """The error integral."""

@final
class StateFeedback:
    """u = -(k1 x1 + ... + kn xn) [4.35].

    Parameters
    ----------
    gains : sequence of float
        k1..kn [output unit / state unit], one per state variable.
    """

    def __new__(cls, gains: Sequence[float]) -> StateFeedback: ...
    def control(self, x: Sequence[float]) -> float:
        """u = -k . x.

        Parameters
        ----------
        x : sequence of float
            The state x1..xn [state units], as many as `gains`.

        Returns
        -------
        float
            u [output unit].
        """
    @property
    def gains(self) -> list[float]:
        """The gains."""

@final
class DiscreteStateSpace:
    """x+ = A x + B u, y = C x + D u [4.24]-[4.27].

    Parameters
    ----------
    a, b, c, d : array_like
        System matrices [-] (in the plant's own units of state, input and output):
        A (n, n), B (n, p), C (m, n), D (m, p).
    """

    def __new__(cls, a: ArrayLike, b: ArrayLike, c: ArrayLike, d: ArrayLike) -> DiscreteStateSpace: ...
    @staticmethod
    def from_continuous(a: ArrayLike, b: ArrayLike, c: ArrayLike, d: ArrayLike, dt: float) -> DiscreteStateSpace:
        """Zero-order-hold discretisation of x' = A x + B u [4.24].

        Parameters
        ----------
        a, b, c, d : array_like
            Continuous system matrices [-] (A in [1/s], B in [state unit / (input unit s)],
            C and D in the output's units), shapes as for the constructor.
        dt : float
            Sampling period in [s], > 0.
        """
    @staticmethod
    def from_difference_equation(a: Sequence[float], b: float) -> DiscreteStateSpace:
        """y_{k+n} = a_0 y_k + ... + a_{n-1} y_{k+n-1} + b u_k [4.26].

        Parameters
        ----------
        a : sequence of float
            a_0..a_{n-1} [-] (dimensionless).
        b : float
            Input gain [output unit / input unit].
        """
    def step(self, u: Sequence[float]) -> list[float]:
        """Returns y_k and advances the state.

        Parameters
        ----------
        u : sequence of float
            Input u_k (length p) [input units].
        """
    def simulate(self, u: ArrayLike) -> NDArray[np.float64]:
        """Simulates inputs (T, p); returns outputs (T, m).

        Parameters
        ----------
        u : array_like
            Inputs, shape (T, p) (or (T,) when p = 1) [input units], one row per period.
        """
    @property
    def state(self) -> list[float]:
        """The state x_k."""
    @state.setter
    def state(self, x: Sequence[float]) -> None: ...
    @property
    def matrices(
        self,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """(A, B, C, D)."""

# --- sim ---
@disjoint_base
class Simulation:
    """The Dany walker simulator (rapier3d); documented in ``dany.sim.Simulation``."""

    def __new__(
        cls,
        model: str | None = None,
        *,
        dim: str = "3d",
        dt: float = 1e-3,
        control_period: float = 0.01,
        log_period: float | None = None,
        seed: int = 0,
        noise_std: float = 0.0,
        bias: float = 0.0,
        cutoff_hz: float | None = None,
        adc_step: float = 0.0,
        full_scale: float = math.inf,
        dead_sensors: str | Sequence[str] | None = None,
        floor: str = "flat",
        floor_axis: str = "x",
        floor_angle: float = 0.0,
        floor_times: Sequence[float] | None = None,
        floor_angles: Sequence[float] | None = None,
        friction: float = 1.0,
        solver_iterations: int = 1,
        fall_tilt: float = 1.0,
        stop_on_fall: bool = True,
        realtime: bool = False,
        loads: Sequence[tuple[str, float, tuple[float, float, float]]] = (),
        torque_limits: dict[str, float] | None = None,
        joints: str = "multibody",
        link_masses: dict[str, float] | None = None,
        servos: dict[str, dict[str, float]] | None = None,
        link_inertias: dict[str, Sequence[float]] | None = None,
    ) -> Simulation: ...
    @property
    def dim(self) -> str:
        """The model: "3d", "sagittal" or "frontal"."""
    @property
    def joints(self) -> str | None:
        """How the 3D links are joined: "multibody" or "impulse" (None for a planar model)."""
    @property
    def time(self) -> float:
        """Simulated time [s]."""
    @property
    def dt(self) -> float:
        """Physics time step [s]."""
    @property
    def control_period(self) -> float:
        """Controller period [s]."""
    @property
    def joint_names(self) -> list[str]:
        """Names of the actuated joints."""
    @property
    def sensor_names(self) -> list[str]:
        """Names of the force sensors."""
    @property
    def foot_names(self) -> list[str]:
        """Names of the feet."""
    @property
    def link_names(self) -> list[str]:
        """Names of the links."""
    @property
    def total_mass(self) -> float:
        """Total mass [kg]."""
    def link_inertial(self, name: str) -> dict[str, Any]:
        """The mass properties of a link as the simulation uses them.

        Parameters
        ----------
        name : str
            The link (see `link_names`).

        Returns
        -------
        dict
            ``mass`` [kg], ``com`` (3,) the centre of mass in the link frame [m], ``inertia``
            (3, 3) the tensor about the centre of mass in the link frame's axes [kg m^2].
        """
    def leg_geometry(self) -> dict[str, float]:
        """hip_y, thigh, shank, ankle_height [m] from the model."""
    def sensor_points_local(self) -> NDArray[np.float64]:
        """Sensor contact points in their foot frames, shape (n, 3) [m]."""
    @property
    def q(self) -> NDArray[np.float64]:
        """Joint positions [rad]."""
    @property
    def qd(self) -> NDArray[np.float64]:
        """Joint velocities [rad/s]."""
    @property
    def targets(self) -> NDArray[np.float64]:
        """Joint targets [rad]."""
    @property
    def torques(self) -> NDArray[np.float64]:
        """Servo torques [N m]."""
    @property
    def sensor_forces(self) -> NDArray[np.float64]:
        """Sensor readings [N]."""
    @property
    def true_sensor_forces(self) -> NDArray[np.float64]:
        """True normal contact forces [N]."""
    @property
    def com(self) -> list[float]:
        """True centre of mass [m]."""
    @property
    def zmp(self) -> list[float] | None:
        """Combined ZMP (x, y) [m]."""
    @property
    def lateral_total(self) -> float | None:
        """Lateral total of [4.10], in [m]."""
    @property
    def support_margin(self) -> float | None:
        """ZMP margin inside the support polygon [m]."""
    @property
    def fallen(self) -> bool:
        """Whether the robot has fallen."""
    @property
    def base_pose(self) -> tuple[list[float], list[float]]:
        """Base position [m] and quaternion (w, x, y, z)."""
    def imu(self) -> dict[str, Any]:
        """Torso IMU reading."""
    def set_targets(self, targets: ArrayLike | dict[str, float]) -> None:
        """Sets the servos' position targets.

        Parameters
        ----------
        targets : array_like or dict of str to float
            All targets in the order of `joint_names`, or some of them by joint name, in
            [rad]; finite.
        """
    def push(
        self,
        link: str,
        force: Sequence[float],
        duration: float,
        start: float | None = None,
        point: Sequence[float] = (0.0, 0.0, 0.0),
    ) -> None:
        """Schedules a push: a constant force on a link for a while.

        Parameters
        ----------
        link : str
            Name of the pushed link (see `link_names`).
        force : sequence of float
            The force (x, y, z) in [N], world frame.
        duration : float
            How long it acts, in [s], > 0.
        start : float, optional
            When it starts, simulated time in [s]; now when omitted.
        point : sequence of float
            Point of application (x, y, z) in the link frame in [m]; the link's origin by
            default.
        """
    def pose_feedforward(
        self,
        hip: Sequence[float],
        left_foot: Sequence[float],
        right_foot: Sequence[float],
        *,
        support: str = "double",
        com_acceleration: tuple[float, float] = (0.0, 0.0),
        gain: float = 1.0,
    ) -> dict[str, NDArray[np.float64]]:
        """The walk's gravity feed-forward for a pose of one's own (3D model).

        The pelvis and both sole points go through the leg inverse kinematics (pelvis
        upright); the torques that hold that pose are those of gravity on the legs and of
        the ground force m (g + a) at the cart-table ZMP, COM - (z_c / g) a (under the COM
        when ``com_acceleration`` is zero), all on the standing foot in single support,
        shared by the lever rule in double support; each servo's target is the angle plus
        ``gain`` x torque / stiffness, so that a position servo of finite stiffness ends at
        the angle under that load. This is what ``walk`` does on every tick.

        Parameters
        ----------
        hip : sequence of float
            Pelvis origin (x, y, z), world frame, in [m].
        left_foot : sequence of float
            Left sole point (x, y, z), world frame, in [m].
        right_foot : sequence of float
            Right sole point (x, y, z), world frame, in [m].
        support : str
            "double" (both feet down, default), "left" or "right" (the standing foot).
        com_acceleration : tuple of float
            Horizontal acceleration (x, y) of the centre of mass in [m/s^2] (0: statics).
        gain : float
            Feed-forward gain in [0, 2] (0: the inverse kinematics alone, 1: full).

        Returns
        -------
        dict
            ``targets`` (servo targets [rad]), ``torques`` (holding torques [N m]) and
            ``angles`` (inverse-kinematics angles [rad]), each one value per joint in the
            order of `joint_names` (joints outside the legs keep their current targets).
        """
    def step(self, n: int = 1) -> None:
        """Advances physics steps without a controller (the targets stay as set).

        Parameters
        ----------
        n : int
            Number of physics steps of `dt` [s] each, >= 0 (0 does nothing).
        """
    def run(
        self,
        duration: float,
        controller: Any = None,
        progress: Any = None,
    ) -> dict[str, Any]:
        """Runs for `duration` [s] with a controller."""
    def log(self) -> dict[str, NDArray[np.float64]]:
        """The log as a dict of arrays, one row per log period.

        Columns: ``time`` [s]; the base pose ``base_x|y|z`` [m], ``base_qw|qx|qy|qz``; the
        IMU ``imu_roll|pitch|yaw`` [rad], ``imu_wx|wy|wz`` [rad/s]; per joint ``q/<joint>``
        [rad], ``qd/<joint>`` [rad/s], ``target/<joint>`` [rad], ``torque/<joint>`` [N m];
        per sensor the force [N]; each foot's centre of pressure [4.9], the lateral total
        [4.10], the combined and the true ZMP, the true COM [m], the support margin [m];
        the floor angle ``floor_roll``, ``floor_pitch`` [rad]; per link its origin
        ``link/<link>/x|y|z`` [m] and orientation ``link/<link>/qw|qx|qy|qz``. In the planar
        models the out-of-plane coordinates are 0, except the link origins, which keep their
        home out-of-plane coordinate. Also per sensor ``sensor_x|y|z/<sensor>`` (contact
        point, world) [m], and ``wrench_zmp_x|y`` (the ZMP [4.1]-[4.4] of the true contact
        forces with friction) [m].
        """
    @property
    def state(self) -> dict[str, NDArray[np.float64]]:
        """The robot's physical state.

        Returns
        -------
        dict of str to ndarray
            ``base_position`` (3,) [m] and ``base_orientation`` (4,) quaternion (w, x, y, z)
            of the base link's frame; ``base_linear_velocity`` (3,) [m/s], the velocity of
            that frame's origin, and ``base_angular_velocity`` (3,) [rad/s], world frame;
            ``joint_positions`` [rad] and ``joint_velocities`` [rad/s] in the order of
            `joint_names`. In a planar model the out-of-plane components are 0.
        """
    def set_state(self, state: Mapping[str, ArrayLike], hold: bool = True) -> None:
        """Places the robot in a state.

        Parameters
        ----------
        state : dict of str to array_like
            Keys of `state`, values in [m], [m/s], [rad], [rad/s] (missing keys keep their
            current values). The quaternion must be
            of unit norm (within 1e-3), the joint positions within the joints' limits; in a
            planar model the position and velocities must lie in the plane and the rotation
            turn about its normal.
        hold : bool
            The servos' targets become the joint positions (otherwise they stay as set).

        Raises
        ------
        dany.DanyError
            Naming the key (and the joint) and the accepted range; the 3D model with
            ``joints="impulse"`` refuses to have its state set.
        """
    def reset(self, state: Mapping[str, ArrayLike] | None = None, hold: bool = True) -> None:
        """Starts over with the same model and settings.

        Time 0, an empty log, no pushes, the sensor filters and noise from the seed, the
        robot at home, or in `state` (see `set_state`).

        Parameters
        ----------
        state : dict of str to array_like, optional
            The start state, as `set_state` takes it (values in [m], [m/s], [rad],
            [rad/s]); the home pose when omitted.
        hold : bool
            As in `set_state`.
        """
    def snapshot(self) -> Snapshot:
        """Saves everything that evolves, to go back to with `restore`.

        Returns
        -------
        Snapshot
            The rapier world with its contacts, the sensor filters and noise generator, the
            servos' targets, pushes and the log (not a Python controller's own state).
        """
    def restore(self, snapshot: Snapshot) -> None:
        """Goes back to a snapshot: running on repeats the saved run bit for bit.

        Parameters
        ----------
        snapshot : Snapshot
            From `snapshot` of a simulation of the same model kind (3D or planar).
        """
    @property
    def sensor_positions(self) -> NDArray[np.float64]:
        """Each sensor's contact point, world frame, shape (n_sensors, 3) [m]."""
    @property
    def contact_forces(self) -> NDArray[np.float64]:
        """The floor's force on each sensor over the last step, shape (n_sensors, 3) [N].

        World frame: the normal force (`true_sensor_forces` is its size) plus friction.
        """
    @property
    def sensor_feet(self) -> list[str]:
        """The foot (a name of `foot_names`) of each sensor, in the order of `sensor_names`."""
    def foot_wrenches(self) -> dict[str, tuple[NDArray[np.float64], NDArray[np.float64]]]:
        """Each foot's ground-reaction wrench from its sensors' contact forces.

        Returns
        -------
        dict of str to (ndarray, ndarray)
            Foot name -> (force (3,) [N], moment about the world origin (3,) [N m]), world
            frame.
        """
    @property
    def wrench_zmp(self) -> list[float] | None:
        """The ZMP [4.1]-[4.4] on the plane z = 0 of the true contact forces with friction.

        (x, y) [m], or None without load; on a flat floor the true centre of pressure.
        """
    def link_pose(self, name: str) -> tuple[list[float], list[float]]:
        """The pose of a link now.

        Parameters
        ----------
        name : str
            A name of `link_names`.

        Returns
        -------
        (list of float, list of float)
            Position (x, y, z) [m] and quaternion (w, x, y, z), world frame.
        """

@final
class Snapshot:
    """A saved state of a `Simulation` (`Simulation.snapshot`, `Simulation.restore`).

    Not built directly: calling ``Snapshot()`` raises TypeError.
    """

    def __new__(cls) -> Snapshot: ...

# --- end sim ---

def config_toml(path: str | None = None) -> str:
    """The default robot's settings as commented TOML (see `dany.config`).

    Parameters
    ----------
    path : str, optional
        A settings file read over the defaults (checked); the defaults when omitted.
    """

# --- firmware ---
@final
class BalanceFirmware:
    """The default robot's balance loop, as the C export holds it (see `dany.firmware`).

    The gains are the ``[balance]`` section (fuzzy PD, IMU term, phi_limit) of a settings
    file over the defaults, at its ``[sim]`` control period; the sensor geometry and the
    home roll angles are the default robot's.

    Parameters
    ----------
    gains : str, optional
        A settings TOML file; the built-in defaults when omitted.
    """

    def __new__(cls, gains: str | None = None) -> BalanceFirmware: ...
    def params(self) -> dict[str, Any]:
        """Every parameter with the C field name (``ge`` [1/m], ``dt_s`` [s], ``phi_limit_rad``
        [rad], ``sensor_x_m`` [m], ...)."""

    def c_library(
        self, name: str = "dany", precision: str = "f32", libm: bool = True, lut: int | None = None
    ) -> tuple[str, str, str, str]:
        """The C99 library as (header file name, header text, source file name, source text).

        Parameters
        ----------
        name : str
            Prefix of the files and of every C name, a lowercase C identifier.
        precision : str
            ``"f32"`` (single precision) or ``"f64"`` (double precision).
        libm : bool
            Whether the library may include ``<math.h>``.
        lut : int, optional
            Points per axis (2 to 257) of a look-up table of the control surface that the
            balance step uses in place of the closed form; the closed form when omitted.
        """

    def replay(self, forces: ArrayLike, setpoint: ArrayLike, roll: ArrayLike, roll_rate: ArrayLike) -> dict[str, Any]:
        """The Rust loop stepped from rest over recorded inputs, one row per tick.

        The same code as the simulated balance controller; the C step equals it (f64 to
        rounding).

        Parameters
        ----------
        forces : array_like
            (n, 6) sensor readings in [N], order `dany.firmware.SENSOR_NAMES`.
        setpoint : array_like
            (n,) lateral ZMP set points in [m].
        roll : array_like
            (n,) torso roll from vertical in [rad].
        roll_rate : array_like
            (n,) gyroscope roll rate in [rad/s].

        Returns
        -------
        dict
            ``hip_roll``, ``ankle_roll`` (n, 2) [rad] (left, right), ``phi`` (n,) [rad],
            ``zmp`` (n,) [m] (held without load) and ``measured`` (n,) bool.
        """

# --- trajectory ---
def interpolate(x: Sequence[float] | ArrayLike, y: Sequence[float] | ArrayLike) -> NDArray[np.float64]:
    """Coefficients a_0..a_n of the polynomial through the points (x[i], y[i]) [4.45]-[4.51].

    Solved by Newton divided differences (not by inverting the Vandermonde matrix [4.48]).
    The chapter's example [4.50]: ``interpolate([0, 1, 2, 3], [2, 1, 0, 5])`` gives
    ``[2, 1, -3, 1]``.

    Parameters
    ----------
    x : sequence of float
        The n+1 nodes, e.g. times in [s]; distinct and finite.
    y : sequence of float
        The values at the nodes, e.g. positions in [m]; as many as `x`.

    Returns
    -------
    ndarray, shape (n+1,)
        a_0..a_n, lowest degree first (units of y / x^k).
    """

@overload
def polyval(coefficients: Sequence[float], x: float) -> float: ...
@overload
def polyval(coefficients: Sequence[float], x: ArrayLike) -> NDArray[np.float64]:
    """Horner evaluation of a_0 + a_1 x + ... + a_n x^n.

    Parameters
    ----------
    coefficients : sequence of float
        a_0..a_n, lowest degree first (as from :func:`interpolate`) [units of y / x^k].
    x : float or array_like
        Where to evaluate, in the unit of the nodes (e.g. [s]).

    Returns
    -------
    float or ndarray
        The polynomial's values, shaped like `x`.
    """

@overload
def hip_z(
    t: float, *, z_hs: float, z_he: float, v_zhs: float, v_zhe: float, t_s: float, derivative: int = 0
) -> float: ...
@overload
def hip_z(
    t: ArrayLike, *, z_hs: float, z_he: float, v_zhs: float, v_zhe: float, t_s: float, derivative: int = 0
) -> NDArray[np.float64]:
    """Hip height over the single-support phase, a cubic [4.52]-[4.55].

    [4.53]'s printed "z_zhs, z_zhe" are the end velocities v_zhs, v_zhe. Held constant
    outside [0, t_s].

    Parameters
    ----------
    t : float or array_like
        Time from the start of the step (the chapter's t - kT) in [s].
    z_hs : float
        Hip height at lift-off (t = 0) in [m].
    z_he : float
        Hip height at touch-down (t = t_s) in [m].
    v_zhs : float
        Vertical hip velocity at lift-off in [m/s].
    v_zhe : float
        Vertical hip velocity at touch-down in [m/s].
    t_s : float
        Single-support period T_s in [s], > 0.
    derivative : int
        0 position [m], 1 velocity [m/s], 2 acceleration [m/s^2].

    Returns
    -------
    float or ndarray
        z_h (or its derivative), shaped like `t`.
    """

@overload
def hip_x(
    t: float,
    *,
    x_hs: float,
    x_hl: float,
    x_he: float,
    v_xhs: float,
    v_xhe: float,
    a0: float,
    t1: float,
    t_p: float,
    derivative: int = 0,
) -> float: ...
@overload
def hip_x(
    t: ArrayLike,
    *,
    x_hs: float,
    x_hl: float,
    x_he: float,
    v_xhs: float,
    v_xhe: float,
    a0: float,
    t1: float,
    t_p: float,
    derivative: int = 0,
) -> NDArray[np.float64]:
    """Hip forward position, two cubic pieces joined at T_1 [4.56]-[4.57].

    The first piece starts at (x_hs, v_xhs, a0) and reaches x_hl at T_1; the second is
    the cubic Hermite from (x_hl, v_xhl) at T_1 to (x_he, v_xhe) at T_p, v_xhl being the
    first piece's velocity at T_1 (erratum E8: the printed [4.57] misses the end-velocity
    term and fails its own end conditions). Held constant outside [0, t_p].

    Parameters
    ----------
    t : float or array_like
        Time from the start of the step in [s].
    x_hs : float
        Hip x at lift-off in [m].
    x_hl : float
        Hip x at T_1 in [m].
    x_he : float
        Hip x at T_p in [m].
    v_xhs : float
        Hip forward velocity at lift-off in [m/s].
    v_xhe : float
        Hip forward velocity at T_p in [m/s].
    a0 : float
        Hip forward acceleration at lift-off in [m/s^2].
    t1 : float
        End of the first piece T_1 in [s], in (0, t_p).
    t_p : float
        End of the second piece T_p in [s], > 0.
    derivative : int
        0 position [m], 1 velocity [m/s], 2 acceleration [m/s^2].

    Returns
    -------
    float or ndarray
        x_h (or its derivative), shaped like `t`.
    """

@overload
def foot_x(t: float, *, x_fs: float, x_fe: float, t_s: float, derivative: int = 0) -> float: ...
@overload
def foot_x(t: ArrayLike, *, x_fs: float, x_fe: float, t_s: float, derivative: int = 0) -> NDArray[np.float64]:
    """Swing-foot forward position, a cubic at rest at both ends [4.58]-[4.60].

    Parameters
    ----------
    t : float or array_like
        Time from the start of the step in [s].
    x_fs : float
        Foot x at lift-off in [m].
    x_fe : float
        Foot x at touch-down in [m].
    t_s : float
        Single-support period T_s in [s], > 0.
    derivative : int
        0 position [m], 1 velocity [m/s], 2 acceleration [m/s^2].

    Returns
    -------
    float or ndarray
        x_f (or its derivative), shaped like `t`.
    """

@overload
def foot_z(
    t: float, *, z_fs: float, z_fm: float, z_fe: float, t_m: float, t_s: float, derivative: int = 0
) -> float: ...
@overload
def foot_z(
    t: ArrayLike, *, z_fs: float, z_fm: float, z_fe: float, t_m: float, t_s: float, derivative: int = 0
) -> NDArray[np.float64]:
    """Swing-foot height, two cubic pieces with the apex z_fm at T_m [4.61].

    Parameters
    ----------
    t : float or array_like
        Time from the start of the step in [s].
    z_fs : float
        Foot height at lift-off in [m].
    z_fm : float
        Apex height in [m].
    z_fe : float
        Foot height at touch-down in [m].
    t_m : float
        Time of the apex T_m in [s], in (0, t_s).
    t_s : float
        Single-support period T_s in [s], > 0.
    derivative : int
        0 position [m], 1 velocity [m/s], 2 acceleration [m/s^2].

    Returns
    -------
    float or ndarray
        z_f (or its derivative), shaped like `t`.
    """

@final
class Gait:
    """A planned walk: N alternating steps with double-support joins (section 5.6).

    Each step is a single support of T_s with the chapter's cubics ([4.55]-[4.61]) and a
    double support of T - T_s that shifts the weight sideways onto the next stance foot
    and holds. The defaults are the default walk of the Dany walker (10 steps of 3 cm), the
    ``[gait]`` of ``dany config`` (`dany.config.defaults()`).

    Parameters
    ----------
    step_length : float
        Step length L_s in [m], > 0 (distance between successive foot placements);
        default 0.03.
    period : float
        Step period T in [s], > 0; default 1.8.
    t_s : float
        Single-support period T_s in [s], in (0, T); default 0.8.
    t_p : float
        End of the hip's second forward piece T_p in [s], in (0, T] [4.56]; default 0.8.
    t1 : float
        End of the hip's first forward piece T_1 in [s], in (0, T_p); default 0.4.
    t_m : float
        Time of the swing foot's apex T_m in [s], in (0, T_s) [4.61]; default 0.4.
    z_fm : float
        Apex height of the swing foot in [m], > 0; default 0.012.
    v_xhs : float
        Hip forward velocity at lift-off in [m/s]; default 0.02.
    v_xhe : float
        Hip forward velocity at T_p in [m/s]; default 0.02.
    a0 : float
        Hip forward acceleration at lift-off in [m/s^2]; default 0.
    hip_x_start : float
        Hip x ahead of the stance foot at lift-off (x_hs - x_stance) in [m]; default 0.015.
    hip_x_mid : float
        Hip x ahead of the stance foot at T_1 (x_hl - x_stance) in [m]; default 0.02.
    hip_x_end : float
        Hip x ahead of the stance foot at T_p (x_he - x_stance) in [m]; default 0.025.
    hip_height : float
        Hip (pelvis origin) height above the ground in [m], > 0, constant ([4.55] with
        z_hs = z_he and zero end velocities); default 0.19.
    lateral_shift : float
        In single support the pelvis is at this multiple of the stance foot's y [-], in
        [0, 3]; default 1.5.
    foot_spacing : float
        Distance between the feet's centre lines in y in [m], > 0; default 0.08.
    steps : int
        Number of steps N >= 1; default 10.
    first_stance : {"left", "right"}
        The foot that stands during the first step; default "left".
    t_start : float
        Initial double support (the first weight shift) in [s], > `t_hold`; default 1.
    t_end : float
        Final double support after the last step in [s], > 0; default 0.5.
    t_hold : float
        Hold at the end of each weight shift, before lift-off, in [s], in
        [0, min(t_start, T - T_s)); default 0.2.

    Raises
    ------
    dany.DanyError
        A parameter out of its range (the message names it and the range).
    """

    def __new__(
        cls,
        *,
        step_length: float = 0.03,
        period: float = 1.8,
        t_s: float = 0.8,
        t_p: float = 0.8,
        t1: float = 0.4,
        t_m: float = 0.4,
        z_fm: float = 0.012,
        v_xhs: float = 0.02,
        v_xhe: float = 0.02,
        a0: float = 0.0,
        hip_x_start: float = 0.015,
        hip_x_mid: float = 0.02,
        hip_x_end: float = 0.025,
        hip_height: float = 0.19,
        lateral_shift: float = 1.5,
        foot_spacing: float = 0.08,
        steps: int = 10,
        first_stance: str = "left",
        t_start: float = 1.0,
        t_end: float = 0.5,
        t_hold: float = 0.2,
    ) -> Gait: ...
    @staticmethod
    def from_toml(path: str) -> Gait:
        """The ``[gait]`` of a settings file (read over the defaults and checked).

        Parameters
        ----------
        path : str
            The TOML file (the format of ``dany config``; ``dany design`` saves it).
        """
    def to_toml(self, path: str | None = None) -> str:
        """A settings file with this gait as its ``[gait]``, the other sections the defaults.

        Parameters
        ----------
        path : str, optional
            Where to write it; the text is returned either way.
        """
    @property
    def duration(self) -> float:
        """Total duration of the walk in [s]."""
    @property
    def params(self) -> dict[str, Any]:
        """The parameters as a dict (the constructor's keywords)."""
    def check_reach(self, legs: LegGeometry | None = None) -> None:
        """Checks that both feet stay within the legs' reach over the whole walk (sampled
        every 10 ms); ``dany.walk.walk`` does it before walking.

        Parameters
        ----------
        legs : LegGeometry, optional
            The legs (default: the Dany walker's, ``LegGeometry()``).

        Raises
        ------
        DanyError
            The first pose out of reach, naming the gait's hip_height and step_length.
        """
    def sample(self, t: ArrayLike, derivative: int = 0) -> dict[str, NDArray[Any]]:
        """Samples the walk at given times.

        Parameters
        ----------
        t : float or array_like, shape (T,)
            Times from the start of the walk in [s].
        derivative : int
            0 positions [m], 1 velocities [m/s], 2 accelerations [m/s^2].

        Returns
        -------
        dict of str to ndarray
            ``t`` (T,) [s]; ``hip``, ``left_foot``, ``right_foot`` (T, 3) [m] (world
            frame); ``phase`` (T,) (0 double support, 1 left foot standing, 2 right foot
            standing); ``zmp_ref`` (T, 2) [m], the planned ZMP set point; ``step`` (T,),
            the step index (-1 before the first).
        """
    def grid(self, dt: float, derivative: int = 0) -> dict[str, NDArray[Any]]:
        """Samples the walk every `dt` from 0 to its duration.

        Parameters
        ----------
        dt : float
            Sampling period in [s], > 0.
        derivative : int
            0 positions [m], 1 velocities [m/s], 2 accelerations [m/s^2].

        Returns
        -------
        dict of str to ndarray
            As for :meth:`sample`.
        """

def gait_joint_demand(gait: Gait, dt: float = 0.005) -> dict[str, Any]:
    """What a gait asks of the default robot's ten leg joints, every `dt`.

    Parameters
    ----------
    gait : Gait
        The walk.
    dt : float
        Sampling period in [s], > 0.

    Returns
    -------
    dict
        ``t`` (T,) [s]; ``names`` (10 joints, left leg then right: hip roll, hip pitch,
        knee, ankle pitch, ankle roll); ``angles`` (T, 10) [rad] through the leg inverse
        kinematics (NaN where out of reach), ``velocities`` (T, 10) [rad/s] (central
        differences), ``torques`` (T, 10) [N m] (static, under gravity), ``reachable`` (T,);
        the URDF limits ``lower``, ``upper`` [rad], ``effort`` [N m], ``velocity_limit``
        [rad/s].
    """

def choose_gait(
    candidates: Sequence[dict[str, float]],
    base: Gait | None = None,
    *,
    geometry: LegGeometry | None = None,
    model: BipedMassModel | None = None,
    dt: float = 0.01,
    foot_length: float = 0.10,
    foot_width: float = 0.06,
    min_margin: float = 0.0,
) -> dict[str, list[dict[str, Any]]]:
    """Chooses the gaits that keep the ZMP criterion [4.8] (section 5.6, step 3).

    Each candidate's multibody ZMP [4.5]-[4.6] (point-mass links through the leg's
    inverse kinematics) is computed along the whole walk and compared with the support
    polygon of the feet in contact.

    Parameters
    ----------
    candidates : sequence of dict of str to float
        Each a dict of some of ``period``, ``t_s``, ``t_p``, ``t1``, ``t_m`` [s],
        ``z_fm``, ``step_length`` [m], ``v_xhs``, ``v_xhe`` [m/s]; the rest from `base`.
    base : Gait, optional
        The gait whose other parameters the candidates share; the default :class:`Gait`.
    geometry : LegGeometry, optional
        The leg; the Dany walker's by default.
    model : BipedMassModel, optional
        The link masses; the Dany walker's by default.
    dt : float
        Sampling period of the check in [s], > 0.
    foot_length : float
        Sole length in [m], > 0.
    foot_width : float
        Sole width in [m], > 0.
    min_margin : float
        Smallest accepted distance of the ZMP inside the polygon in [m].

    Returns
    -------
    dict
        ``accepted``: list of dicts ``index``, ``params``, ``worst_margin`` [m],
        ``worst_time`` [s], best worst-case margin first; ``rejected``: the same plus
        ``reason``.
    """

def gait_zmp(
    gait: Gait,
    *,
    geometry: LegGeometry | None = None,
    model: BipedMassModel | None = None,
    dt: float = 0.01,
    foot_length: float = 0.10,
    foot_width: float = 0.06,
) -> dict[str, NDArray[np.float64]]:
    """The multibody ZMP [4.5]-[4.6] of a gait and its support-polygon margin.

    Parameters
    ----------
    gait : Gait
        The walk.
    geometry : LegGeometry, optional
        The leg; the Dany walker's by default.
    model : BipedMassModel, optional
        The link masses; the Dany walker's by default.
    dt : float
        Sampling period in [s], > 0.
    foot_length : float
        Sole length in [m], > 0.
    foot_width : float
        Sole width in [m], > 0.

    Returns
    -------
    dict of str to ndarray
        ``t`` (T,) [s], ``zmp`` (T, 2) [m], ``margin`` (T,) [m] (positive inside);
        ``dany.trajectory.gait_zmp`` returns it as a ``dany.results.GaitZmp``
        (``plot()``, ``share_inside()``, ``to_pandas()``).
    """

# --- end trajectory ---

# --- kinematics ---
@final
class LegGeometry:
    """The leg of the Dany walker: lengths for the kinematics (hip roll, hip pitch, knee,
    ankle pitch, ankle roll).

    Pelvis frame x forward, y left, z up; hips at (0, +-hip_y, 0); all angles zero is the
    straight leg with the sole flat.

    Parameters
    ----------
    hip_y : float
        Lateral offset of each hip from the pelvis origin in [m], >= 0; default 0.04.
    thigh : float
        Thigh length (hip to knee) in [m], > 0; default 0.095.
    shank : float
        Shank length (knee to ankle) in [m], > 0; default 0.095.
    ankle_height : float
        Height of the ankle point above the sole in [m], >= 0; default 0.03.
    """

    def __new__(
        cls, *, hip_y: float = 0.04, thigh: float = 0.095, shank: float = 0.095, ankle_height: float = 0.03
    ) -> LegGeometry: ...
    @property
    def hip_y(self) -> float:
        """Lateral hip offset in [m]."""
    @property
    def thigh(self) -> float:
        """Thigh length in [m]."""
    @property
    def shank(self) -> float:
        """Shank length in [m]."""
    @property
    def ankle_height(self) -> float:
        """Height of the ankle point above the sole in [m]."""
    def ik(self, foot: ArrayLike, side: str = "left", pelvis: ArrayLike | None = None) -> NDArray[np.float64]:
        """Inverse kinematics with the sole kept flat and the pelvis upright.

        Parameters
        ----------
        foot : array_like, shape (3,) or (n, 3)
            Sole point(s) in [m], in the pelvis frame (or in the world frame with `pelvis`).
        side : {"left", "right"}
            Which leg.
        pelvis : array_like, shape (3,) or (n, 3), optional
            Pelvis position(s) in [m], world frame; the pelvis frame's origin when omitted.

        Returns
        -------
        ndarray, shape (5,) or (n, 5)
            hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll in [rad] (knee >= 0).

        Raises
        ------
        dany.DanyError
            An unreachable target, saying how far out of reach it is [m].
        """
    def fk(self, q: ArrayLike, side: str = "left") -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Forward kinematics.

        Parameters
        ----------
        q : array_like, shape (5,) or (n, 5)
            hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll in [rad].
        side : {"left", "right"}
            Which leg.

        Returns
        -------
        tuple of ndarray
            The sole position (3,) or (n, 3) in [m], pelvis frame, and the sole's rotation
            matrix (3, 3) or (n, 3, 3).
        """
    def reach(self) -> tuple[float, float]:
        """Shortest and longest hip-to-ankle distance in [m]."""

@final
class BipedMassModel:
    """Point masses of the biped's links, for the multibody ZMP [4.5] (inertias left out).

    Links: torso, then thigh, shank, foot of the left leg, then of the right leg. The
    defaults are the Dany walker's (1.5 kg in all).

    Parameters
    ----------
    torso_mass : float
        Torso and pelvis mass in [kg], > 0; default 0.5.
    torso_com : tuple of float
        Torso/pelvis centre of mass (x, y, z) in the pelvis frame in [m]; default
        (0, 0, 0.06).
    thigh_mass : float
        Mass of each thigh in [kg], > 0; default 0.2.
    thigh_com : float
        Thigh centre of mass as a fraction of the thigh length from the hip, in [0, 1];
        default 0.5.
    shank_mass : float
        Mass of each shank in [kg], > 0; default 0.15.
    shank_com : float
        Shank centre of mass as a fraction of the shank length from the knee, in [0, 1];
        default 0.5.
    foot_mass : float
        Mass of each foot (with its ankle servos) in [kg], > 0; default 0.15.
    foot_com : tuple of float
        Foot centre of mass (x, y, z) in the foot frame, from the ankle point, in [m];
        default (0, 0, -0.02).
    """

    def __new__(
        cls,
        *,
        torso_mass: float = 0.5,
        torso_com: tuple[float, float, float] = (0.0, 0.0, 0.06),
        thigh_mass: float = 0.2,
        thigh_com: float = 0.5,
        shank_mass: float = 0.15,
        shank_com: float = 0.5,
        foot_mass: float = 0.15,
        foot_com: tuple[float, float, float] = (0.0, 0.0, -0.02),
    ) -> BipedMassModel: ...
    @property
    def total_mass(self) -> float:
        """Total mass in [kg]."""
    @property
    def masses(self) -> NDArray[np.float64]:
        """Link masses (7,) in [kg]: torso, left thigh, shank, foot, right thigh, shank, foot."""
    def link_coms(
        self,
        pelvis: Sequence[float],
        left: Sequence[float],
        right: Sequence[float],
        geometry: LegGeometry | None = None,
    ) -> NDArray[np.float64]:
        """The links' centres of mass in the world frame.

        Parameters
        ----------
        pelvis : sequence of float
            Pelvis position (x, y, z) in [m], world frame (pelvis upright).
        left : sequence of float
            The left leg's 5 joint angles in [rad].
        right : sequence of float
            The right leg's 5 joint angles in [rad].
        geometry : LegGeometry, optional
            The leg; the Dany walker's by default.

        Returns
        -------
        ndarray, shape (7, 3)
            Centres of mass in [m], in the order of `masses`.
        """

def gait_joint_angles(
    gait: Gait, dt: float = 0.01, geometry: LegGeometry | None = None
) -> dict[str, NDArray[np.float64]]:
    """Joint angles of both legs along a gait, by inverse kinematics.

    Parameters
    ----------
    gait : Gait
        The walk.
    dt : float
        Sampling period in [s], > 0.
    geometry : LegGeometry, optional
        The leg; the Dany walker's by default.

    Returns
    -------
    dict of str to ndarray
        ``t`` (T,) [s], ``left`` (T, 5) and ``right`` (T, 5) [rad].
    """

# --- end kinematics ---

# --- zmp ---
ZMP_DEFAULT_MIN_FORCE: float

def zmp_from_wrenches(
    points: ArrayLike, forces: ArrayLike, torques: ArrayLike | None = None, min_force: float = 1e-3
) -> Any:
    """ZMP of forces at points plus free torques [4.1]-[4.4] (see dany.zmp.from_wrenches)."""

def zmp_from_multibody(
    masses: ArrayLike,
    positions: ArrayLike,
    accelerations: ArrayLike,
    inertias: ArrayLike | None = None,
    angular_accelerations: ArrayLike | None = None,
    g: float = 9.81,
    min_force: float = 1e-3,
) -> Any:
    """ZMP of a multibody [4.5]-[4.6] (see dany.zmp.from_multibody)."""

def zmp_from_com(
    com: ArrayLike, com_acceleration: ArrayLike, mass: float, g: float = 9.81, min_force: float = 1e-3
) -> Any:
    """Cart-table ZMP from the centre of mass (see dany.zmp.from_com)."""

def zmp_from_ankle_torque(
    ankle_torque: ArrayLike,
    vertical_force: ArrayLike,
    horizontal_force: ArrayLike | None = None,
    ankle_height: ArrayLike | None = None,
    min_force: float = 1e-3,
) -> Any:
    """Sagittal ZMP from the ankle pitch torque [4.7] (see dany.zmp.from_ankle_torque)."""

def zmp_lateral_total(p1: Any, p2: Any) -> Any:
    """The chapter's lateral total P1 - P2 [4.10] (see dany.zmp.lateral_total)."""

def zmp_from_sensors(forces: ArrayLike, positions: ArrayLike, min_force: float = 1e-3) -> Any:
    """Centre of pressure of force sensors [4.9] (see dany.zmp.from_sensors)."""

def zmp_combined(
    cop1: ArrayLike | None,
    force1: ArrayLike,
    cop2: ArrayLike | None,
    force2: ArrayLike,
    min_force: float = 1e-3,
) -> Any:
    """Force-weighted ZMP of both feet, world frame (see dany.zmp.combined)."""

def zmp_foot_corners(centre: tuple[float, float], yaw: float, length: float, width: float) -> NDArray[np.float64]:
    """The four corners (4, 2) [m] of a rectangular sole (see dany.zmp.foot_corners)."""

@final
class SupportPolygon:
    """The support polygon [4.8]: the convex hull of ground contact points (x, y) [m].

    Built from points of shape (n, 2) or (n, 3) (z dropped), any number; the hull keeps
    at most 64 vertices. Degenerate hulls (one point, a segment) have no inside: their
    margin is minus the distance to them.

    Parameters
    ----------
    points : array_like, shape (n, 2) or (n, 3)
        Ground contact points (sensor points, sole corners of the feet in contact) in
        [m], world frame; n >= 1, finite.
    """

    def __new__(cls, points: ArrayLike) -> SupportPolygon: ...
    def contains(self, p: ArrayLike) -> Any:
        """Whether a point is inside (boundary included): the ZMP criterion [4.8].

        Parameters
        ----------
        p : array_like, shape (2,), (3,), (T, 2) or (T, 3)
            Point(s) (x, y[, z]) in [m]; z is ignored.

        Returns
        -------
        bool or ndarray of bool, shape (T,)
        """

    def margin(self, p: ArrayLike) -> Any:
        """Signed distance from p to the boundary (the stability margin).

        Parameters
        ----------
        p : array_like, shape (2,), (3,), (T, 2) or (T, 3)
            Point(s) (x, y[, z]) in [m]; z is ignored.

        Returns
        -------
        float or ndarray, shape (T,)
            Distance in [m]: positive inside, negative outside.
        """

    @property
    def vertices(self) -> NDArray[np.float64]:
        """The hull's vertices (k, 2) [m], counter-clockwise."""

    @property
    def is_degenerate(self) -> bool:
        """True for a point or a segment."""

    def __len__(self) -> int: ...

@final
class SupportInterval:
    """The sagittal ZMP criterion [4.8]: x in (min, max) = (-x_a, x_b) [m].

    Parameters
    ----------
    min : float
        Rear end -x_a in [m].
    max : float
        Front end x_b in [m], >= `min`.
    """

    def __new__(cls, min: float, max: float) -> SupportInterval: ...
    def contains(self, x: ArrayLike) -> Any:
        """Whether x is inside, ends included.

        Parameters
        ----------
        x : float or array_like
            Sagittal ZMP position(s) in [m].

        Returns
        -------
        bool or ndarray of bool
        """

    def margin(self, x: ArrayLike) -> Any:
        """Signed distance to the nearer end.

        Parameters
        ----------
        x : float or array_like
            Sagittal ZMP position(s) in [m].

        Returns
        -------
        float or ndarray
            Distance in [m]: positive inside, negative outside.
        """

    @property
    def min(self) -> float:
        """Rear end [m]."""

    @property
    def max(self) -> float:
        """Front end [m]."""

# --- end zmp ---

# --- balance ---
def balance_tilt(
    law: str,
    *,
    angle: float,
    ramp: float = 1.0,
    hold: float = 1.0,
    settle: float = 0.5,
    axis: str = "x",
    gu: float | None = None,
    ge: float | None = None,
    gr: float | None = None,
    ki: float | None = None,
    phi_limit: float | None = None,
    gains: str | None = None,
    imu: bool = True,
    keep_vertical: bool = False,
    roll_gain: float | None = None,
    rate_gain: float | None = None,
    noise_n: float = 0.0,
    dead: Sequence[int] = (),
    seed: int = 0,
    stiffness_scale: float = 1.0,
    damping_scale: float = 1.0,
    mass_scale: float = 1.0,
    servo_delay: float = 0.0,
    log: bool = False,
) -> dict[str, Any]:
    """The tilting-floor scenario (Figure 5.15) with one balance law.

    Parameters
    ----------
    law : str
        "off", "fuzzy_pd" or "pid".
    angle : float
        Largest floor tilt in [rad], |angle| < 1.
    ramp : float
        Time between tilt angles in [s].
    hold : float
        Time held at each angle in [s].
    settle : float
        Standing time before the floor moves in [s].
    axis : str
        "x" (frontal plane) or "y" (sagittal).
    gu, ge, gr : float, optional
        Fuzzy PD gains: Gu [rad] per tick (given, inc = Gu / 12), Ge in [1/m], Gr in
        [s/m]; default from ``[balance.fuzzy_pd]`` (0.003, 50, 0.5; see ``dany config``).
    ki : float, optional
        PID integral gain in [rad/(m s)]; default from ``[balance.pid]`` (2).
    phi_limit : float, optional
        Limit of the roll correction in [rad]; default from ``[balance]`` (0.5).
    gains : str, optional
        A settings file (TOML, see `dany.config`) whose ``[balance]``, ``[sim]`` and
        ``[sensor]`` replace the defaults; the keywords above override it.
    imu : bool
        Add the torso IMU term phi -= roll_gain * roll + rate_gain * roll_rate.
    keep_vertical : bool
        Keep the torso vertical on a rolling floor (Figure 5.15 as drawn): the ankles roll
        with the floor estimated from the IMU and the joint encoders, the uphill leg is
        shortened through the leg inverse kinematics, and phi moves the pelvis sideways by
        H sin(phi) [m] instead of rolling the legs. The fuzzy PD then uses the vertical
        gains (Gu 0.0003 [rad] per tick unless `gu` is given; a `gains` file's Gu is
        replaced too) and no IMU term unless `roll_gain` or `rate_gain` is given.
    roll_gain : float, optional
        IMU roll gain in [rad/rad]; default from ``[balance.imu]`` (0.8).
    rate_gain : float, optional
        IMU roll-rate gain in [rad s/rad]; default from ``[balance.imu]`` (0.03).
    noise_n : float
        Force-sensor noise standard deviation in [N].
    dead : sequence of int
        Indices of dead sensors (they read 0).
    seed : int
        Sensor-noise seed.
    stiffness_scale, damping_scale : float
        Factors on every servo's stiffness and damping [-], in (0, 100].
    mass_scale : float
        Factor on every link's mass and inertia [-], in (0, 100].
    servo_delay : float
        Delay between a target and its arrival at the servos in [s], in [0, 0.5]
        (a bus and a servo's processing), rounded to whole physics steps.
    log : bool
        Also return the run's log (dict of numpy arrays) under "log".

    Returns
    -------
    dict
        ``law``, ``fell``, ``time`` [s] (of the fall, or the end), ``duration`` [s],
        ``max_torso_tilt_deg``, ``zmp_error_rms_mm``, ``min_margin_mm``, ``inside_share``
        [-], ``max_phi`` [rad], ``max_torque_nm``, ``real_time_factor`` (and ``log``);
        ``dany.balance`` returns it as a ``dany.results.BalanceResult``.
    """

def balance_push(
    law: str,
    *,
    impulse: float,
    direction: str | tuple[float, float] = "left",
    recovery_step: bool = False,
    duration: float = 0.05,
    settle: float = 0.5,
    after: float = 2.0,
    gu: float | None = None,
    ge: float | None = None,
    gr: float | None = None,
    ki: float | None = None,
    phi_limit: float | None = None,
    gains: str | None = None,
    imu: bool = True,
    keep_vertical: bool = False,
    roll_gain: float | None = None,
    rate_gain: float | None = None,
    noise_n: float = 0.0,
    dead: Sequence[int] = (),
    seed: int = 0,
    stiffness_scale: float = 1.0,
    damping_scale: float = 1.0,
    mass_scale: float = 1.0,
    servo_delay: float = 0.0,
    log: bool = False,
) -> dict[str, Any]:
    """A push on the torso (at its centre of mass) while standing: 50 ms by default,
    sideways by default.

    Parameters
    ----------
    law : str
        "off", "fuzzy_pd" or "pid".
    impulse : float
        Impulse in [N s] along `direction` (negative: the other way).
    direction : str or (float, float)
        "left" (+y, the default), "right", "forward", "backward", or a unit vector (x, y)
        of the floor's plane.
    recovery_step : bool
        Step to recover when the capture point leaves the feet (``dany_sim::recovery``):
        one foot steps to where the capture point will be, then the robot settles upright
        over the new stance; forward and backward pushes (the robot cannot step
        sideways: no hip yaw).
    duration : float
        Push duration in [s].
    settle : float
        Standing time before the push in [s].
    after : float
        Time watched after the push in [s].
    gu, ge, gr : float, optional
        Fuzzy PD gains: Gu [rad] per tick (given, inc = Gu / 12), Ge in [1/m], Gr in
        [s/m]; default from ``[balance.fuzzy_pd]`` (0.003, 50, 0.5; see ``dany config``).
    ki : float, optional
        PID integral gain in [rad/(m s)]; default from ``[balance.pid]`` (2).
    phi_limit : float, optional
        Limit of the roll correction in [rad]; default from ``[balance]`` (0.5).
    gains : str, optional
        A settings file (TOML, see `dany.config`) whose ``[balance]``, ``[sim]`` and
        ``[sensor]`` replace the defaults; the keywords above override it.
    imu : bool
        Add the torso IMU term phi -= roll_gain * roll + rate_gain * roll_rate.
    keep_vertical : bool
        Keep the torso vertical on a rolling floor (Figure 5.15 as drawn): the ankles roll
        with the floor estimated from the IMU and the joint encoders, the uphill leg is
        shortened through the leg inverse kinematics, and phi moves the pelvis sideways by
        H sin(phi) [m] instead of rolling the legs. The fuzzy PD then uses the vertical
        gains (Gu 0.0003 [rad] per tick unless `gu` is given; a `gains` file's Gu is
        replaced too) and no IMU term unless `roll_gain` or `rate_gain` is given.
    roll_gain : float, optional
        IMU roll gain in [rad/rad]; default from ``[balance.imu]`` (0.8).
    rate_gain : float, optional
        IMU roll-rate gain in [rad s/rad]; default from ``[balance.imu]`` (0.03).
    noise_n : float
        Force-sensor noise standard deviation in [N].
    dead : sequence of int
        Indices of dead sensors (they read 0).
    seed : int
        Sensor-noise seed.
    stiffness_scale, damping_scale : float
        Factors on every servo's stiffness and damping [-], in (0, 100].
    mass_scale : float
        Factor on every link's mass and inertia [-], in (0, 100].
    servo_delay : float
        Delay between a target and its arrival at the servos in [s], in [0, 0.5]
        (a bus and a servo's processing), rounded to whole physics steps.
    log : bool
        Also return the run's log (dict of numpy arrays) under "log".

    Returns
    -------
    dict
        ``law``, ``fell``, ``time`` [s] (of the fall, or the end), ``duration`` [s],
        ``max_torso_tilt_deg``, ``zmp_error_rms_mm``, ``min_margin_mm``, ``inside_share``
        [-], ``max_phi`` [rad], ``max_torque_nm``, ``real_time_factor``, ``step`` (None,
        or the recovery step taken: ``side``, ``lift_off`` [s], ``touch_down`` [s],
        ``length`` [m] along x, ``lateral`` [m] along y), ``impulse`` [N s] (and
        ``log``); ``dany.balance`` returns it as a ``dany.results.BalanceResult``.
    """

def balance_push_ramp(
    law: str,
    *,
    direction: str | tuple[float, float],
    rate: float = 1.0,
    max_time: float = 20.0,
    recovery_step: bool = False,
    gu: float | None = None,
    ge: float | None = None,
    gr: float | None = None,
    ki: float | None = None,
    phi_limit: float | None = None,
    gains: str | None = None,
    imu: bool = True,
    keep_vertical: bool = False,
    roll_gain: float | None = None,
    rate_gain: float | None = None,
    noise_n: float = 0.0,
    dead: Sequence[int] = (),
    seed: int = 0,
    stiffness_scale: float = 1.0,
    damping_scale: float = 1.0,
    mass_scale: float = 1.0,
    servo_delay: float = 0.0,
    log: bool = False,
) -> dict[str, Any]:
    """The ramped-force push protocol, standing: after a 0.5 s settle, a horizontal force
    on the pelvis at its centre of mass grows from 0 at `rate` until the robot falls or
    `max_time` has passed (the force changes every controller tick, at the tick's mean).

    Parameters
    ----------
    law : str
        "off", "fuzzy_pd" or "pid".
    direction : str or (float, float)
        "left", "right", "forward", "backward", or a unit vector (x, y) of the floor's
        plane (x forward, y to the robot's left).
    rate : float
        Growth of the force in [N/s], > 0.
    max_time : float
        Longest time the force grows in [s], in (0, 1e5].
    recovery_step : bool
        Step to recover when the capture point leaves the feet (see ``balance_push``).
    gu, ge, gr : float, optional
        Fuzzy PD gains: Gu [rad] per tick (given, inc = Gu / 12), Ge in [1/m], Gr in
        [s/m]; default from ``[balance.fuzzy_pd]`` (0.003, 50, 0.5; see ``dany config``).
    ki : float, optional
        PID integral gain in [rad/(m s)]; default from ``[balance.pid]`` (2).
    phi_limit : float, optional
        Limit of the roll correction in [rad]; default from ``[balance]`` (0.5).
    gains : str, optional
        A settings file (TOML, see `dany.config`) whose ``[balance]``, ``[sim]`` and
        ``[sensor]`` replace the defaults; the keywords above override it.
    imu : bool
        Add the torso IMU term phi -= roll_gain * roll + rate_gain * roll_rate.
    keep_vertical : bool
        Keep the torso vertical on a rolling floor (Figure 5.15 as drawn): the ankles roll
        with the floor estimated from the IMU and the joint encoders, the uphill leg is
        shortened through the leg inverse kinematics, and phi moves the pelvis sideways by
        H sin(phi) [m] instead of rolling the legs. The fuzzy PD then uses the vertical
        gains (Gu 0.0003 [rad] per tick unless `gu` is given; a `gains` file's Gu is
        replaced too) and no IMU term unless `roll_gain` or `rate_gain` is given.
    roll_gain : float, optional
        IMU roll gain in [rad/rad]; default from ``[balance.imu]`` (0.8).
    rate_gain : float, optional
        IMU roll-rate gain in [rad s/rad]; default from ``[balance.imu]`` (0.03).
    noise_n : float
        Force-sensor noise standard deviation in [N].
    dead : sequence of int
        Indices of dead sensors (they read 0).
    seed : int
        Sensor-noise seed.
    stiffness_scale, damping_scale : float
        Factors on every servo's stiffness and damping [-], in (0, 100].
    mass_scale : float
        Factor on every link's mass and inertia [-], in (0, 100].
    servo_delay : float
        Delay between a target and its arrival at the servos in [s], in [0, 0.5]
        (a bus and a servo's processing), rounded to whole physics steps.
    log : bool
        Also return the run's log (dict of numpy arrays) under "log": the settle and the
        ramp, to the fall.

    Returns
    -------
    dict
        ``law``, ``direction`` (x, y), ``rate`` [N/s], ``settle`` [s] (when the force
        starts), ``fell``, ``force_at_fall`` [N] (None if the robot still stood at
        `max_time`), ``grown`` [s] (how long the force grew), ``impulse`` [N s] (the
        impulse given by then, rate grown^2 / 2) (and ``log``); ``dany.balance`` returns
        it as a ``dany.results.PushRampResult``.
    """

def balance_push_limit(
    law: str,
    *,
    direction: str | tuple[float, float] = "forward",
    recovery_step: bool = False,
    duration: float = 0.05,
    low: float = 0.0,
    high: float = 1.2,
    step: float = 0.02,
    tol: float = 0.005,
    gu: float | None = None,
    ge: float | None = None,
    gr: float | None = None,
    ki: float | None = None,
    phi_limit: float | None = None,
    gains: str | None = None,
    imu: bool = True,
    keep_vertical: bool = False,
    roll_gain: float | None = None,
    rate_gain: float | None = None,
    noise_n: float = 0.0,
    dead: Sequence[int] = (),
    seed: int = 0,
    stiffness_scale: float = 1.0,
    damping_scale: float = 1.0,
    mass_scale: float = 1.0,
    servo_delay: float = 0.0,
) -> dict[str, Any]:
    """The largest push on the torso survived standing, along one direction: the first
    fall of a scan of the impulse (survival is not monotone once the robot steps: a push
    stood only above one that fell is not counted), bisected to `tol`.

    Parameters
    ----------
    law : str
        "off", "fuzzy_pd" or "pid".
    direction : str or (float, float)
        "forward" (the default), "backward", "left", "right", or a unit vector (x, y).
    recovery_step : bool
        Step to recover when the capture point leaves the feet (see ``balance_push``).
    duration : float
        Push duration in [s].
    low, high, step, tol : float
        The scan's bounds and step, and the bisection's tolerance, in [N s]: high > low,
        step >= (high - low) / 1000, tol >= 1e-6 (high - low).
    gu, ge, gr : float, optional
        Fuzzy PD gains: Gu [rad] per tick (given, inc = Gu / 12), Ge in [1/m], Gr in
        [s/m]; default from ``[balance.fuzzy_pd]`` (0.003, 50, 0.5; see ``dany config``).
    ki : float, optional
        PID integral gain in [rad/(m s)]; default from ``[balance.pid]`` (2).
    phi_limit : float, optional
        Limit of the roll correction in [rad]; default from ``[balance]`` (0.5).
    gains : str, optional
        A settings file (TOML, see `dany.config`) whose ``[balance]``, ``[sim]`` and
        ``[sensor]`` replace the defaults; the keywords above override it.
    imu : bool
        Add the torso IMU term phi -= roll_gain * roll + rate_gain * roll_rate.
    keep_vertical : bool
        Keep the torso vertical on a rolling floor (Figure 5.15 as drawn): the ankles roll
        with the floor estimated from the IMU and the joint encoders, the uphill leg is
        shortened through the leg inverse kinematics, and phi moves the pelvis sideways by
        H sin(phi) [m] instead of rolling the legs. The fuzzy PD then uses the vertical
        gains (Gu 0.0003 [rad] per tick unless `gu` is given; a `gains` file's Gu is
        replaced too) and no IMU term unless `roll_gain` or `rate_gain` is given.
    roll_gain : float, optional
        IMU roll gain in [rad/rad]; default from ``[balance.imu]`` (0.8).
    rate_gain : float, optional
        IMU roll-rate gain in [rad s/rad]; default from ``[balance.imu]`` (0.03).
    noise_n : float
        Force-sensor noise standard deviation in [N].
    dead : sequence of int
        Indices of dead sensors (they read 0).
    seed : int
        Sensor-noise seed.
    stiffness_scale, damping_scale : float
        Factors on every servo's stiffness and damping [-], in (0, 100].
    mass_scale : float
        Factor on every link's mass and inertia [-], in (0, 100].
    servo_delay : float
        Delay between a target and its arrival at the servos in [s], in [0, 0.5]
        (a bus and a servo's processing), rounded to whole physics steps.

    Returns
    -------
    dict
        ``law``, ``what`` ("push"), ``direction`` (x, y), ``recovery_step``, ``survived``
        and ``fell`` [N s] (the largest impulse below which every scanned push was stood,
        the smallest that fell), ``survived_delta_v`` and ``fell_delta_v`` [m/s] (the
        same over the robot's mass), ``survived_low``, ``fell_high``, ``runs``;
        ``dany.balance`` returns it as a ``dany.results.LimitResult``.
    """

def balance_limit(
    law: str,
    what: str,
    *,
    low: float,
    high: float,
    tol: float,
    angle: float = 0.17453292519943295,
    ramp: float = 1.0,
    hold: float = 1.0,
    settle: float = 0.5,
    duration: float = 0.05,
    max_torso_tilt: float = 0.05235987755982988,
    gu: float | None = None,
    ge: float | None = None,
    gr: float | None = None,
    ki: float | None = None,
    phi_limit: float | None = None,
    gains: str | None = None,
    imu: bool = True,
    keep_vertical: bool = False,
    roll_gain: float | None = None,
    rate_gain: float | None = None,
    noise_n: float = 0.0,
    dead: Sequence[int] = (),
    seed: int = 0,
    stiffness_scale: float = 1.0,
    damping_scale: float = 1.0,
    mass_scale: float = 1.0,
    servo_delay: float = 0.0,
) -> dict[str, Any]:
    """The largest tilt, tilt rate or push survived, by bisection (monotone survival assumed).

    Parameters
    ----------
    law : str
        "off", "fuzzy_pd" or "pid".
    what : str
        "angle" (tilt in [rad]), "rate" (tilt rate in [rad/s] to +-angle), "push" (impulse
        in [N s], the smaller of both directions) or "vertical" (tilt in [rad] stood with the
        torso within `max_torso_tilt` of vertical throughout; use with ``keep_vertical``).
    low, high, tol : float
        Search bounds and tolerance, in the unit of `what`.
    angle : float
        Tilt of the rate search in [rad].
    ramp, hold, settle : float
        Tilt profile times in [s].
    duration : float
        Push duration in [s].
    max_torso_tilt : float
        Largest torso tilt from vertical of the "vertical" search in [rad] (default 3 deg).
    gu, ge, gr : float, optional
        Fuzzy PD gains: Gu [rad] per tick (given, inc = Gu / 12), Ge in [1/m], Gr in
        [s/m]; default from ``[balance.fuzzy_pd]`` (0.003, 50, 0.5; see ``dany config``).
    ki : float, optional
        PID integral gain in [rad/(m s)]; default from ``[balance.pid]`` (2).
    phi_limit : float, optional
        Limit of the roll correction in [rad]; default from ``[balance]`` (0.5).
    gains : str, optional
        A settings file (TOML, see `dany.config`) whose ``[balance]``, ``[sim]`` and
        ``[sensor]`` replace the defaults; the keywords above override it.
    imu : bool
        Add the torso IMU term phi -= roll_gain * roll + rate_gain * roll_rate.
    keep_vertical : bool
        Keep the torso vertical on a rolling floor (Figure 5.15 as drawn): the ankles roll
        with the floor estimated from the IMU and the joint encoders, the uphill leg is
        shortened through the leg inverse kinematics, and phi moves the pelvis sideways by
        H sin(phi) [m] instead of rolling the legs. The fuzzy PD then uses the vertical
        gains (Gu 0.0003 [rad] per tick unless `gu` is given; a `gains` file's Gu is
        replaced too) and no IMU term unless `roll_gain` or `rate_gain` is given.
    roll_gain : float, optional
        IMU roll gain in [rad/rad]; default from ``[balance.imu]`` (0.8).
    rate_gain : float, optional
        IMU roll-rate gain in [rad s/rad]; default from ``[balance.imu]`` (0.03).
    noise_n : float
        Force-sensor noise standard deviation in [N].
    dead : sequence of int
        Indices of dead sensors (they read 0).
    seed : int
        Sensor-noise seed.
    stiffness_scale, damping_scale : float
        Factors on every servo's stiffness and damping [-], in (0, 100].
    mass_scale : float
        Factor on every link's mass and inertia [-], in (0, 100].
    servo_delay : float
        Delay between a target and its arrival at the servos in [s], in [0, 0.5]
        (a bus and a servo's processing), rounded to whole physics steps.

    Returns
    -------
    dict
        ``law``, ``what``, ``survived`` and ``fell`` (the largest value survived and the
        smallest that fell, in the unit of ``what``), ``survived_low``, ``fell_high``,
        ``runs``; ``dany.balance`` returns it as a ``dany.results.LimitResult``.
    """

# --- walk ---

def walk(
    *,
    steps: int | None = None,
    step_length: float | None = None,
    balance: bool | None = None,
    gait: dict[str, Any] | Gait | None = None,
    gu: float | None = None,
    ge: float | None = None,
    gr: float | None = None,
    phi_limit: float | None = None,
    gravity_feedforward: float | None = None,
    settle: float | None = None,
    config: str | None = None,
    memory: str = "per_support",
    zmp_frame: str = "feet",
    slope: float = 0.0,
    seed: int = 0,
    log_period: float | None = None,
    progress: Any = None,
    slope_axis: str = "x",
    tilt: float = 0.0,
    tilt_rate: float = 0.008726646259971648,
    noise_std: float = 0.0,
    sensor_cutoff_hz: float | None = None,
    dead_sensors: list[str] | None = None,
    raw_sensing: bool = False,
    push_impulse: float = 0.0,
    push_time: float | None = None,
    push_step: int | None = None,
    push_direction: str = "left",
    push_duration: float = 0.05,
    model: str | os.PathLike[str] | None = None,
    pattern: str = "cubic",
    speed: float | None = None,
    direction: str = "forward",
    law: str = "fuzzy_pd",
    imu: bool = False,
    recovery_step: bool = False,
) -> tuple[dict[str, Any], dict[str, NDArray[np.float64]]]:
    """The default robot walks in the 3D simulator (Figure 5.21).

    The gait's cubics [4.55]-[4.61] through the leg inverse kinematics drive the pitch
    joints (with a gravity feed-forward), and the incremental fuzzy PD tracks the lateral
    ZMP set point of the gait phase on the roll joints (parallelogram correction).

    Parameters
    ----------
    steps : int, optional
        Number of steps (default 10).
    step_length : float, optional
        Step length in [m] (default 0.03).
    balance : bool, optional
        Run the balance loop (False: roll joints from the lateral geometry alone); default
        from ``[walk]`` (on).
    gait : dict or Gait, optional
        Overrides of the gait parameters by name (``hip_height`` [m], ``period`` [s],
        ``lateral_shift`` [-], ...; see ``dany.trajectory.Gait``) over ``[gait]``, or a
        ``Gait`` (all of its parameters; ``steps`` and ``step_length``, when given,
        override its own).
    gu : float, optional
        Fuzzy PD output gain Gu in [rad] per tick (given, inc = Gu / 10); default from
        ``[walk.fuzzy_pd]`` (0.004; see ``dany config``).
    ge : float, optional
        Fuzzy PD error gain Ge in [1/m]; default from ``[walk.fuzzy_pd]`` (50).
    gr : float, optional
        Fuzzy PD rate gain Gr in [s/m]; default from ``[walk.fuzzy_pd]`` (0.5).
    phi_limit : float, optional
        Limit of the roll correction in [rad]; default from ``[walk]`` (0.3).
    gravity_feedforward : float, optional
        Gain of the gravity feed-forward in [-] (0 off, 1 full static torque / stiffness);
        default from ``[walk]`` (1).
    settle : float, optional
        Time to move from the home pose to the gait's first pose in [s]; default from
        ``[walk]`` (0.5).
    config : str, optional
        A settings file (TOML, see `dany.config`) whose ``[gait]``, ``[walk]``, ``[sim]``
        and ``[sensor]`` replace the defaults; the keywords above override it.
    memory : str
        "per_support" (one correction per stance foot, default) or "single".
    zmp_frame : str
        "feet" (measured relative to the feet, default) or "world".
    slope : float
        Frontal-plane floor slope in [rad] (0: flat).
    seed : int
        Sensor-noise seed.
    log_period : float, optional
        Log period in [s] (default: the controller period, 0.01 s).
    progress : callable, optional
        Called with the fraction done in [-] about 100 times; returning False stops.
    slope_axis : str
        Axis of ``slope`` or ``tilt``: "x" (frontal plane, default) or "y" (sagittal).
    tilt : float
        Amplitude of a slowly tilting floor in [rad] (0: none): 0 -> +tilt -> -tilt -> 0,
        starting 1 s after the settle. Exclusive with ``slope``.
    tilt_rate : float
        Rate of the tilting floor in [rad/s] (default 0.5 deg/s).
    noise_std : float
        Standard deviation of the force sensors' Gaussian noise in [N] (per 1 ms sample).
    sensor_cutoff_hz : float, optional
        Cut-off of the sensors' first-order low-pass in [Hz] (None: no filter).
    dead_sensors : list of str, optional
        Names of sensors that read 0 (e.g. ``["left_toe_out", "right_toe_out"]``).
    raw_sensing : bool
        Use the raw readings in the balance loop (no swing-foot gating, no dead-sensor
        detection), for comparison.
    push_impulse : float
        Impulse of a horizontal push at the torso's centre of mass in [N s] (0: none).
    push_time : float, optional
        Start of the push in gait time in [s] (default: mid single support of ``push_step``).
    push_step : int, optional
        Step whose mid single support is pushed when ``push_time`` is None, in
        [0, steps - 1] (default: step 2, or the last step of a shorter walk).
    push_direction : str
        "left" (+y), "right" (-y), "forward" (+x) or "backward" (-x).
    push_duration : float
        Duration of the push in [s] (> 0).
    model : str or path, optional
        Another model file of the robot (a URDF with the Dany walker's joint, foot and
        sensor names, e.g. a changed copy of ``dany.models.path()``); default the built-in.
    pattern : str
        "cubic" (the chapter's quasi-static gait, default) or "preview": a dynamic walk
        whose centre of mass is planned from the footsteps by preview control of the ZMP
        on the cart-table model, with the planned ground force in the feed-forward, the
        targets 40 ms ahead and foot force control from the sensors (20 steps of 0.04 m
        at 0.08 m/s by default; ``steps`` and ``step_length`` apply, the ``gait``
        overrides do not; the lateral fuzzy PD runs only with ``balance=True``).
    speed : float, optional
        Preview walk only: mean speed in [m/s] (> 0; the step time is step_length /
        speed, in [0.2, 5] s); default 0.08.
    direction : str
        Preview walk only: "forward" (default), "backward", or "left" / "right"
        (sideways steps of ``step_length``, at most 0.05 m; the robot has no hip yaw,
        so it cannot turn).
    law : str
        Law of the balance loop when it is on: "fuzzy_pd" (the chapter's incremental fuzzy
        PD with the ``[walk.fuzzy_pd]`` gains and the Gu, Ge, Gr keywords; default), "pid"
        (the ``[balance.pid]`` gains, its output increments used as the fuzzy PD's) or "off"
        (the loop off, as ``balance=False``).
    imu : bool
        Add the torso IMU term of ``[balance.imu]`` to the correction (default False).
    recovery_step : bool
        Adjust the step to recover from a push (the walking settings of
        ``dany_sim::recovery``): in single support, when the capture point predicted at
        the planned touch-down is beyond the support the planned step makes, the swing foot
        lands where it needs to, the walk stops and the robot settles on both feet
        (measured on ``pattern="preview"``). Default False.

    Returns
    -------
    tuple of (dict, dict)
        The report (steps, distance [m], planned_distance [m], lateral_drift [m],
        planned_lateral [m], fell, fall_time [s], single_support_inside_share,
        worst_margin [m], peak_speed_use and peak_torque_use [-] (the largest share of a
        joint's URDF speed and effort limit, with the joint's name in peak_speed_joint and
        peak_torque_joint), real_time_factor, recovery_step (None, or the step taken:
        side, lift_off [s], touch_down [s], length [m] along x, lateral [m] along y), ...)
        and the log (column name -> numpy array). ``dany.walk.walk`` returns them as a ``dany.results.WalkResult``: it
        unpacks as this pair, and adds attribute access with units (``result.report.fell``),
        ``plot()``, ``animate()``, ``to_pandas()`` and ``to_dict()``.
    """

def walk_choose(
    candidates: list[dict[str, float]],
    *,
    steps: int | None = None,
    step_length: float | None = None,
    balance: bool | None = None,
    gait: dict[str, Any] | Gait | None = None,
    gu: float | None = None,
    ge: float | None = None,
    gr: float | None = None,
    phi_limit: float | None = None,
    gravity_feedforward: float | None = None,
    settle: float | None = None,
    config: str | None = None,
    memory: str = "per_support",
    zmp_frame: str = "feet",
    slope: float = 0.0,
    seed: int = 0,
) -> dict[str, Any]:
    """Chooses the gait in the loop (section 5.6, step 3).

    Every candidate is walked in simulation; among those that do not fall, the one with
    the largest worst-case margin of the true ZMP in single support is kept.

    Parameters
    ----------
    candidates : list of dict
        Overrides of period [s], t_s [s], t_p [s], t1 [s], t_m [s], z_fm [m],
        v_xhs [m/s], v_xhe [m/s], step_length [m].
    steps : int, optional
        Number of steps of each trial walk (default 10).
    step_length : float, optional
        Base step length in [m].
    balance : bool, optional
        Run the balance loop; default from ``[walk]``.
    gait : dict or Gait, optional
        Overrides of the base gait parameters by name, or a ``Gait``.
    gu : float, optional
        Fuzzy PD output gain Gu in [rad] per tick; default from ``[walk.fuzzy_pd]``.
    ge : float, optional
        Fuzzy PD error gain Ge in [1/m]; default from ``[walk.fuzzy_pd]``.
    gr : float, optional
        Fuzzy PD rate gain Gr in [s/m]; default from ``[walk.fuzzy_pd]``.
    phi_limit : float, optional
        Limit of the roll correction in [rad]; default from ``[walk]``.
    gravity_feedforward : float, optional
        Gain of the gravity feed-forward in [-]; default from ``[walk]``.
    settle : float, optional
        Settle time before each walk in [s]; default from ``[walk]``.
    config : str, optional
        A settings file (TOML, see `dany.config`) replacing the defaults.
    memory : str
        "per_support" or "single".
    zmp_frame : str
        "feet" or "world".
    slope : float
        Frontal-plane floor slope in [rad].
    seed : int
        Sensor-noise seed.

    Returns
    -------
    dict
        ``chosen`` (index or None) and ``results``: per candidate its ``index``,
        ``candidate``, ``report`` (as from :func:`walk`, None if invalid) and
        ``rejected`` (why, None for the chosen one); ``dany.walk.walk_choose`` returns it
        as a ``dany.results.WalkChoice`` (``.best``, the reports as ``WalkReport``).
    """

def walk_push_limit(
    *,
    steps: int = 5,
    balance: bool | None = None,
    push_step: int = 2,
    push_time: float | None = None,
    push_direction: str = "left",
    push_duration: float = 0.05,
    low: float = 0.0,
    high: float = 1.5,
    tol: float = 0.01,
    noise_std: float = 0.0,
    dead_sensors: list[str] | None = None,
    slope: float = 0.0,
    slope_axis: str = "x",
    seed: int = 0,
    pattern: str = "cubic",
    speed: float | None = None,
    law: str = "fuzzy_pd",
    imu: bool = False,
    config: str | None = None,
    gu: float | None = None,
    ge: float | None = None,
    gr: float | None = None,
    recovery_step: bool = False,
) -> dict[str, Any]:
    """The largest push below which every push is survived while walking: the first fall of
    a scan of the impulse every 0.02 N s from ``low``, bisected to ``tol``.

    Survival is not always monotone in the impulse: pushed inward, the chapter's gait with
    its balance loop falls at 0.18-0.24 N s, survives 0.26-0.28 N s and falls again at
    0.30-0.34 N s; this search returns 0.16 N s where a plain bisection returned the upper
    edge of the last island (0.43 N s). A fall narrower than the scan step can be missed.

    Parameters
    ----------
    steps : int
        Steps of each trial walk.
    balance : bool, optional
        Run the balance loop (default: on for the cubic gait, off for the preview walk).
    push_step : int
        Step whose mid single support is pushed (when ``push_time`` is None).
    push_time : float, optional
        Start of the push in gait time in [s].
    push_direction : str
        "left", "right", "forward" or "backward".
    push_duration : float
        Duration of the push in [s].
    low : float
        Lower bound of the impulse in [N s].
    high : float
        Upper bound of the impulse in [N s].
    tol : float
        Tolerance of the bisection in [N s].
    noise_std : float
        Sensor noise in [N].
    dead_sensors : list of str, optional
        Names of dead sensors.
    slope : float
        Floor slope in [rad].
    slope_axis : str
        "x" or "y".
    seed : int
        Sensor-noise seed.
    pattern : str
        "cubic" (the chapter's gait, default) or "preview" (the dynamic walk; its lateral
        fuzzy PD runs only with ``balance=True``, which defaults to off for it).
    speed : float, optional
        Preview walk only: mean speed in [m/s] (default 0.08).
    law : str
        Law of the balance loop: "fuzzy_pd" (default), "pid" or "off" (see `walk`).
    imu : bool
        Add the torso IMU term of ``[balance.imu]`` (default False).
    config : str, optional
        A settings file (TOML, see `dany.config`) whose sections replace the defaults
        (e.g. tuned ``[balance.pid]`` and ``[balance.imu]`` gains).
    gu : float, optional
        Output gain of the walk's fuzzy PD in [rad] (its ramp inc = Gu / 10); default from
        ``[walk.fuzzy_pd]``.
    ge : float, optional
        Error gain of the walk's fuzzy PD in [1/m]; default from ``[walk.fuzzy_pd]``.
    gr : float, optional
        Rate gain of the walk's fuzzy PD in [s/m]; default from ``[walk.fuzzy_pd]``.
    recovery_step : bool
        Adjust the step to recover (``dany_sim::recovery``, the walking settings): in single
        support, when the capture point predicted at the planned touch-down is beyond the
        support the planned step makes, the swing foot lands where it needs to, the walk
        stops and the robot settles on both feet. Default False.

    Returns
    -------
    dict
        ``survived`` and ``fell`` [N s], ``survived_delta_v`` and ``fell_delta_v`` (the
        impulses over the robot's mass, the velocity the push gives it) [m/s],
        ``survived_low``, ``fell_high``, ``runs``, ``push_time`` [s], ``balance``,
        ``pattern``, ``recovery_step``; ``dany.walk.walk_push_limit`` returns it as a
        ``dany.results.WalkPushLimit`` (attribute access).
    """

# --- end walk ---

# --- walk_sagittal ---

def walk_sagittal(
    *,
    steps: int | None = None,
    step_length: float | None = None,
    gait: dict[str, Any] | None = None,
    gravity_feedforward: float = 1.0,
    settle: float = 0.5,
    slope: float = 0.0,
    seed: int = 0,
    log_period: float | None = None,
    progress: Any = None,
) -> tuple[dict[str, Any], dict[str, NDArray[np.float64]]]:
    """The default robot walks in the 2D sagittal model (x-z plane, rapier2d).

    The same gait as :func:`walk` (cubics [4.55]-[4.61] through the leg inverse
    kinematics, with a gravity feed-forward) drives the hip-pitch, knee and ankle-pitch
    servos; the roll joints are frozen and there is no lateral loop (the robot cannot fall
    sideways in this plane). The ZMP criterion [4.8] is checked on the stance foot's
    support interval (heel to toe contact).

    Parameters
    ----------
    steps : int, optional
        Number of steps (default 10).
    step_length : float, optional
        Step length in [m] (default 0.03).
    gait : dict, optional
        Overrides of the gait parameters by name (``hip_height`` [m], ``period`` [s],
        ...; see ``dany.trajectory.Gait``); the lateral ones have no effect in this plane.
    gravity_feedforward : float
        Gain of the gravity feed-forward in [-] (0 off, 1 full static torque / stiffness).
    settle : float
        Time to move from the home pose to the gait's first pose in [s].
    slope : float
        Sagittal floor slope in [rad], a rotation about +y (positive: downhill ahead).
    seed : int
        Sensor-noise seed.
    log_period : float, optional
        Log period in [s] (default: the controller period, 0.01 s).
    progress : callable, optional
        Called with the fraction done in [-] about 100 times; returning False stops.

    Returns
    -------
    tuple of (dict, dict)
        The report (steps, planned_steps, distance [m], planned_distance [m], fell,
        fall_time [s], single_support_time [s], single_support_inside_share, min_margin
        [m], worst_margin [m], worst_margin_all [m], zmp_error_rms [m], max_torso_pitch
        [rad], sim_time [s], wall_time [s], real_time_factor, step_length [m], period
        [s], plane) and the log (column name -> numpy array).
    """

# --- end walk_sagittal ---

# --- robot ---
def robot_file_toml(
    path: str | os.PathLike[str] | None = None,
    bus_port: str = "/dev/ttyUSB0",
    sensor_port: str = "/dev/ttyACM0",
    offsets: Sequence[float] | None = None,
    calibration: Sequence[Mapping[str, float]] | None = None,
) -> str:
    """The default robot file as TOML on these ports; with ``path``, that file (checked),
    with new servo ``offsets`` [rad] or sensor ``calibration`` if given. See ``dany.robot``."""

def robot_check(robot: str | os.PathLike[str]) -> dict[str, Any]:
    """Pings every servo and reads the sensor board. See ``dany.robot.check``."""

def robot_run(
    robot: str | os.PathLike[str],
    job: str = "balance",
    duration: float | None = None,
    settings: str | os.PathLike[str] | None = None,
    status: Callable[[int, float, float, float | None, float | None], bool | None] | None = None,
) -> dict[str, Any]:
    """Runs a job on the robot of a robot file. See ``dany.robot.run``."""

def robot_replay(
    log: Mapping[str, NDArray[np.float64]],
    robot: str | os.PathLike[str],
    job: str = "balance",
    settings: str | os.PathLike[str] | None = None,
) -> dict[str, NDArray[np.float64]]:
    """Replays a robot log's inputs through the job's controller. See ``dany.robot.replay``."""

def model_urdf(name: str = "dany_walker") -> str:
    """The URDF text of a built-in robot model. See ``dany.models``."""

def robot_sensor_codes(robot: str | os.PathLike[str], frames: int = 50) -> list[float]:
    """The mean ADC codes [-] (board channel order) of ``frames`` frames of the sensor board
    alone (the servo bus is not opened)."""

def board_frame(seq: int, codes: Sequence[int], flags: int = 0, imu: Sequence[float] | None = None) -> bytes:
    """One sensor-board frame (40 bytes): sequence number, six ADC codes, flags, and the
    IMU (roll, pitch [rad], gyro x, y, z [rad/s]) or None. See ``docs/hardware.md``."""

def board_request() -> bytes:
    """The host's 6-byte request for one sensor frame."""

@final
class VirtualRobot:
    """The default robot simulated in real time behind two pseudo-terminals: the servo end
    of the Dynamixel protocol 2.0 bus and the sensor board, wired as the robot file says.

    The simulation starts when a servo's torque is switched on. Use as a context manager,
    or call :meth:`stop`.

    Parameters
    ----------
    robot : str or path
        The robot file (servo ids, directions, offsets, the sensor order and calibration).
    floor : str
        ``"flat"``, ``"slope"`` (fixed, ``angle``) or ``"tilt"`` (the tilting floor: to
        +angle, hold, to -angle, hold, back to 0).
    angle : float
        Slope or largest tilt in [rad].
    axis : str
        Tilt axis, ``"x"`` (frontal plane) or ``"y"``.
    ramp : float
        Tilt ramp time in [s].
    hold : float
        Tilt hold time in [s].
    settle : float
        Time before the floor moves in [s].
    noise_n : float
        Sensor noise standard deviation in [N] (0: the settings file's).
    seed : int
        Noise seed.
    unplug_board_at : float, optional
        Simulated time in [s] from which the sensor board stops answering.
    corrupt_board_every : int, optional
        Every n-th sensor frame [-] is sent with one byte flipped (a noisy line).
    settings : str or path, optional
        A settings TOML whose ``[sim]`` and ``[sensor]`` replace the defaults.
    """

    def __new__(
        cls,
        robot: str | os.PathLike[str],
        floor: str = "flat",
        angle: float = 0.0,
        axis: str = "x",
        ramp: float = 1.0,
        hold: float = 1.0,
        settle: float = 0.5,
        noise_n: float = 0.0,
        seed: int = 0,
        unplug_board_at: float | None = None,
        corrupt_board_every: int | None = None,
        settings: str | os.PathLike[str] | None = None,
    ) -> VirtualRobot: ...
    @property
    def servo_port(self) -> str:
        """The servo bus's device path."""
    @property
    def sensor_port(self) -> str:
        """The sensor board's device path."""
    def status(self) -> dict[str, Any]:
        """The status: time_s, torque (per servo), fallen, base_m, served, refused, parse_errors,
        frames, late_steps, error."""
    def stop(self) -> dict[str, Any]:
        """Stops the simulation and returns the final status (idempotent)."""
    def __enter__(self) -> VirtualRobot: ...
    def __exit__(self, t: object, v: object, tb: object) -> bool: ...

# --- end robot ---
