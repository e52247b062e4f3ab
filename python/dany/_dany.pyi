"""Type stubs of the extension module ``dany._dany`` (hand-written, checked by stubtest)."""

from collections.abc import Sequence
from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

__version__: str

class DanyError(ValueError):
    """A parameter is out of range, not finite, mismatched or malformed."""

# --- fuzzy ---
@overload
def fuzzy_pd(e: float, r: float, l: float) -> float: ...
@overload
def fuzzy_pd(e: ArrayLike, r: ArrayLike, l: float) -> NDArray[np.float64]:
    """Crisp output u* of the 4-rule fuzzy PD in closed form [4.44].

    Parameters
    ----------
    e : float or array_like
        Scaled error E = Ge * error.
    r : float or array_like
        Scaled rate R = Gr * rate (broadcast against `e`).
    l : float
        Membership constant L = H > 0 [4.39].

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
        Scaled error E.
    r : float or array_like
        Scaled rate R.
    l : float
        Membership constant L > 0.
    """

@overload
def fuzzy_pd_rules(e: float, r: float, l: float) -> float: ...
@overload
def fuzzy_pd_rules(e: ArrayLike, r: ArrayLike, l: float) -> NDArray[np.float64]:
    """u* from the four rules through the general engine ([4.39]-[4.43]).

    Parameters
    ----------
    e : float or array_like
        Scaled error E.
    r : float or array_like
        Scaled rate R.
    l : float
        Membership constant L > 0.
    """

class FuzzyPD:
    """The incremental fuzzy PD controller [4.36]-[4.44].

    Parameters
    ----------
    ge : float
        Error gain Ge [1/m] (per unit of the measurement), > 0.
    gr : float
        Rate gain Gr [s/m], >= 0.
    gu : float
        Output gain Gu (output unit, e.g. [rad] per tick), > 0.
    l : float
        Membership constant L = H > 0.
    dt : float
        Sampling period in [s], > 0 (the rate [4.38] divides by it).
    theta : float
        Error boundary on |E|, >= 0 [4.36].
    inc : float
        Increment of the incremental gain per tick, > 0.
    restart : bool
        Restart the gain ramp each time |E| returns inside theta (erratum E6).
    """

    def __init__(
        self,
        *,
        ge: float = 50.0,
        gr: float = 0.5,
        gu: float = 0.006,
        l: float = 1.0,
        dt: float = 0.01,
        theta: float = 0.3,
        inc: float = 0.0005,
        restart: bool = False,
    ) -> None: ...
    def step(self, setpoint: float, measured: float) -> float:
        """One tick: the output increment.

        Parameters
        ----------
        setpoint : float
            Wanted value of the measurement (e.g. the lateral ZMP in [m]).
        measured : float
            Measured plant output y [4.37].
        """
    def run(self, setpoints: ArrayLike, measured: ArrayLike) -> NDArray[np.float64]:
        """Runs `step` over arrays, in order; returns the increments.

        Parameters
        ----------
        setpoints : array_like
            Set points, one per tick.
        measured : array_like
            Measurements, one per tick (broadcast against `setpoints`).
        """
    def reset(self) -> None:
        """Back to the reset state (no previous error, G_inc = 0)."""
    @property
    def incremental_gain(self) -> float:
        """The current incremental gain G_inc."""
    @property
    def params(self) -> dict[str, float]:
        """The parameters."""

class FuzzyPDActuator:
    """The incremental fuzzy PD accumulated into a command kept in [min, max].

    Parameters
    ----------
    ge, gr, gu, l, dt, theta, inc, restart
        As for :class:`FuzzyPD`.
    initial : float
        Initial command.
    min : float
        Lowest command.
    max : float
        Highest command.
    """

    def __init__(
        self,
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
        min: float = ...,
        max: float = ...,
    ) -> None: ...
    def step(self, setpoint: float, measured: float) -> float:
        """One tick: adds the increment and returns the command.

        Parameters
        ----------
        setpoint : float
            Wanted value of the measurement.
        measured : float
            Measured plant output.
        """
    def reset(self) -> None:
        """Back to the reset state and the initial command."""
    @property
    def command(self) -> float:
        """The current command."""
    @property
    def params(self) -> dict[str, float]:
        """The parameters."""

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

    def __init__(
        self,
        inputs: dict[str, Any],
        outputs: dict[str, Any],
        rules: Sequence[str],
        *,
        conjunction: str = "min",
        disjunction: str = "max",
        implication: str = "min",
        aggregation: str = "max",
        defuzzifier: str = "weighted_average",
    ) -> None: ...
    @staticmethod
    def fuzzy_pd(l: float) -> Engine:
        """The chapter's 4-rule controller on inputs ``error`` and ``rate``.

        Parameters
        ----------
        l : float
            Membership constant L > 0.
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
            Shape (n, n_inputs), columns in the order of `input_names`.
        """
    def explain(self, inputs: dict[str, float]) -> dict[str, Any]:
        """Input degrees, rule firing strengths, outputs and aggregated sets.

        Parameters
        ----------
        inputs : dict
            ``{input name: value}``.
        """

class ControlSurface:
    """The control surface u*(E, R) as a look-up table (section 5.5.1).

    Parameters
    ----------
    l : float
        Membership constant L > 0.
    n_e : int
        Points along E, >= 2.
    n_r : int
        Points along R, >= 2.
    e_max : float, optional
        Half-span in E (default L; beyond L the surface is saturated).
    r_max : float, optional
        Half-span in R (default L).
    """

    def __init__(
        self, l: float, n_e: int = 33, n_r: int = 33, e_max: float | None = None, r_max: float | None = None
    ) -> None: ...
    @overload
    def eval(self, e: float, r: float) -> float: ...
    @overload
    def eval(self, e: ArrayLike, r: ArrayLike) -> NDArray[np.float64]:
        """Bilinear interpolation of the table.

        Parameters
        ----------
        e : float or array_like
            Scaled error E.
        r : float or array_like
            Scaled rate R.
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
class PID:
    """Discrete PID [4.31]-[4.34] with output limits and anti-windup.

    Parameters
    ----------
    kp : float
        Proportional gain, >= 0.
    ki : float
        Integral gain [1/s], >= 0.
    kd : float
        Derivative gain [s], >= 0.
    dt : float
        Sampling period in [s], > 0.
    output_min : float
        Lowest output.
    output_max : float
        Highest output.
    """

    def __init__(
        self,
        kp: float,
        ki: float = 0.0,
        kd: float = 0.0,
        *,
        dt: float,
        output_min: float = ...,
        output_max: float = ...,
    ) -> None: ...
    def step(self, setpoint: float, measured: float) -> float:
        """One tick.

        Parameters
        ----------
        setpoint : float
            Wanted value.
        measured : float
            Measured value.
        """
    def reset(self) -> None:
        """Back to the reset state."""
    @property
    def integral(self) -> float:
        """The error integral."""

class StateFeedback:
    """u = -(k1 x1 + ... + kn xn) [4.35].

    Parameters
    ----------
    gains : sequence of float
        k1..kn.
    """

    def __init__(self, gains: Sequence[float]) -> None: ...
    def control(self, x: Sequence[float]) -> float:
        """u = -k . x.

        Parameters
        ----------
        x : sequence of float
            The state.
        """
    @property
    def gains(self) -> list[float]:
        """The gains."""

class DiscreteStateSpace:
    """x+ = A x + B u, y = C x + D u [4.24]-[4.27].

    Parameters
    ----------
    a, b, c, d : array_like
        System matrices: A (n, n), B (n, p), C (m, n), D (m, p).
    """

    def __init__(self, a: ArrayLike, b: ArrayLike, c: ArrayLike, d: ArrayLike) -> None: ...
    @staticmethod
    def from_continuous(
        a: ArrayLike, b: ArrayLike, c: ArrayLike, d: ArrayLike, dt: float
    ) -> DiscreteStateSpace:
        """Zero-order-hold discretisation of x' = A x + B u [4.24].

        Parameters
        ----------
        a, b, c, d : array_like
            Continuous system matrices.
        dt : float
            Sampling period in [s], > 0.
        """
    @staticmethod
    def from_difference_equation(a: Sequence[float], b: float) -> DiscreteStateSpace:
        """y_{k+n} = a_0 y_k + ... + a_{n-1} y_{k+n-1} + b u_k [4.26].

        Parameters
        ----------
        a : sequence of float
            a_0..a_{n-1}.
        b : float
            Input gain.
        """
    def step(self, u: Sequence[float]) -> list[float]:
        """Returns y_k and advances the state.

        Parameters
        ----------
        u : sequence of float
            Input u_k (length p).
        """
    def simulate(self, u: ArrayLike) -> NDArray[np.float64]:
        """Simulates inputs (T, p); returns outputs (T, m).

        Parameters
        ----------
        u : array_like
            Inputs, shape (T, p) (or (T,) when p = 1).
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
class Simulation:
    """The Dany walker simulator (rapier3d); documented in ``dany.sim.Simulation``."""

    def __init__(
        self,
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
        full_scale: float = ...,
        dead_sensors: Sequence[str] = ...,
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
        loads: Sequence[tuple[str, float, tuple[float, float, float]]] = ...,
        torque_limits: dict[str, float] | None = None,
    ) -> None: ...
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
        """Lateral total [4.10] [m]."""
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
        """Sets joint targets [rad]."""
    def push(
        self,
        link: str,
        force: Sequence[float],
        duration: float,
        start: float | None = None,
        point: Sequence[float] = ...,
    ) -> None:
        """Schedules a push [N] for `duration` [s]."""
    def step(self, n: int = 1) -> None:
        """Advances n physics steps."""
    def run(
        self,
        duration: float,
        controller: Any = None,
        progress: Any = None,
    ) -> dict[str, Any]:
        """Runs for `duration` [s] with a controller."""
    def log(self) -> dict[str, NDArray[np.float64]]:
        """The log as a dict of arrays."""

# --- end sim ---

# --- trajectory ---
def interpolate(x: Sequence[float] | ArrayLike, y: Sequence[float] | ArrayLike) -> NDArray[np.float64]:
    """Coefficients a_0..a_n [4.45]-[4.51] of the polynomial through (x[i], y[i])."""

@overload
def polyval(coefficients: Sequence[float], x: float) -> float: ...
@overload
def polyval(coefficients: Sequence[float], x: ArrayLike) -> NDArray[np.float64]:
    """Horner evaluation of a_0 + a_1 x + ... + a_n x^n."""

@overload
def hip_z(t: float, *, z_hs: float, z_he: float, v_zhs: float, v_zhe: float, t_s: float, derivative: int = 0) -> float: ...
@overload
def hip_z(t: ArrayLike, *, z_hs: float, z_he: float, v_zhs: float, v_zhe: float, t_s: float, derivative: int = 0) -> NDArray[np.float64]:
    """Hip height [m] (or [m/s], [m/s^2]) at t [s] from the step start [4.55]."""

@overload
def hip_x(t: float, *, x_hs: float, x_hl: float, x_he: float, v_xhs: float, v_xhe: float, a0: float, t1: float, t_p: float, derivative: int = 0) -> float: ...
@overload
def hip_x(t: ArrayLike, *, x_hs: float, x_hl: float, x_he: float, v_xhs: float, v_xhe: float, a0: float, t1: float, t_p: float, derivative: int = 0) -> NDArray[np.float64]:
    """Hip forward position [m] at t [s] [4.56]-[4.57] (E8)."""

@overload
def foot_x(t: float, *, x_fs: float, x_fe: float, t_s: float, derivative: int = 0) -> float: ...
@overload
def foot_x(t: ArrayLike, *, x_fs: float, x_fe: float, t_s: float, derivative: int = 0) -> NDArray[np.float64]:
    """Swing-foot forward position [m] at t [s] [4.60]."""

@overload
def foot_z(t: float, *, z_fs: float, z_fm: float, z_fe: float, t_m: float, t_s: float, derivative: int = 0) -> float: ...
@overload
def foot_z(t: ArrayLike, *, z_fs: float, z_fm: float, z_fe: float, t_m: float, t_s: float, derivative: int = 0) -> NDArray[np.float64]:
    """Swing-foot height [m] at t [s], apex z_fm at t_m [4.61]."""

class Gait:
    """A planned walk: N alternating steps, double-support joins, lateral weight shift."""

    def __init__(
        self,
        *,
        step_length: float = 0.03,
        period: float = 1.8,
        t_s: float = 0.8,
        t_p: float = 0.8,
        t1: float = 0.4,
        t_m: float = 0.4,
        z_fm: float = 0.012,
        v_xhs: float = 0.01,
        v_xhe: float = 0.01,
        a0: float = 0.0,
        hip_x_start: float = 0.005,
        hip_x_mid: float = 0.01,
        hip_x_end: float = 0.015,
        hip_height: float = 0.2,
        lateral_shift: float = 1.3,
        foot_spacing: float = 0.08,
        steps: int = 4,
        first_stance: str = "left",
        t_start: float = 1.0,
        t_end: float = 0.5,
        t_hold: float = 0.2,
    ) -> None: ...
    @property
    def duration(self) -> float:
        """Total duration [s]."""
    @property
    def params(self) -> dict[str, Any]:
        """The parameters as a dict."""
    def sample(self, t: ArrayLike, derivative: int = 0) -> dict[str, NDArray[Any]]:
        """t, hip (T,3), left_foot, right_foot (T,3), phase (T,), zmp_ref (T,2), step (T,)."""
    def grid(self, dt: float, derivative: int = 0) -> dict[str, NDArray[Any]]:
        """Like sample, every dt [s] from 0 to the duration."""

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
    """Candidates keeping the multibody ZMP in the support polygon, best first; rejected with reasons."""

def gait_zmp(
    gait: Gait,
    *,
    geometry: LegGeometry | None = None,
    model: BipedMassModel | None = None,
    dt: float = 0.01,
    foot_length: float = 0.10,
    foot_width: float = 0.06,
) -> dict[str, NDArray[np.float64]]:
    """Multibody ZMP (T,2) [m] of a gait and its support-polygon margin (T,) [m]."""
# --- end trajectory ---

# --- kinematics ---
class LegGeometry:
    """Leg lengths [m]: hip_y, thigh, shank, ankle_height (Dany walker by default)."""

    def __init__(self, *, hip_y: float = 0.04, thigh: float = 0.095, shank: float = 0.095, ankle_height: float = 0.03) -> None: ...
    @property
    def hip_y(self) -> float: ...
    @property
    def thigh(self) -> float: ...
    @property
    def shank(self) -> float: ...
    @property
    def ankle_height(self) -> float: ...
    def ik(self, foot: ArrayLike, side: str = "left", pelvis: ArrayLike | None = None) -> NDArray[np.float64]:
        """Sole point(s) (3,) or (n,3) [m] -> joint angles (5,) or (n,5) [rad]."""
    def fk(self, q: ArrayLike, side: str = "left") -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Joint angles (5,) or (n,5) [rad] -> sole position [m] and rotation, pelvis frame."""
    def reach(self) -> tuple[float, float]:
        """Shortest and longest hip-to-ankle distance [m]."""

class BipedMassModel:
    """Point masses [kg] of the links and their COMs."""

    def __init__(
        self,
        *,
        torso_mass: float = 0.5,
        torso_com: tuple[float, float, float] = (0.0, 0.0, 0.06),
        thigh_mass: float = 0.2,
        thigh_com: float = 0.5,
        shank_mass: float = 0.15,
        shank_com: float = 0.5,
        foot_mass: float = 0.15,
        foot_com: tuple[float, float, float] = (0.0, 0.0, -0.02),
    ) -> None: ...
    @property
    def total_mass(self) -> float: ...
    @property
    def masses(self) -> NDArray[np.float64]: ...
    def link_coms(
        self,
        pelvis: Sequence[float],
        left: Sequence[float],
        right: Sequence[float],
        geometry: LegGeometry | None = None,
    ) -> NDArray[np.float64]:
        """World link COMs (7,3) [m]."""

def gait_joint_angles(gait: Gait, dt: float = 0.01, geometry: LegGeometry | None = None) -> dict[str, NDArray[np.float64]]:
    """t (T,), left (T,5), right (T,5) [rad] along a gait."""
# --- end kinematics ---

# --- zmp ---
from typing import final as _final

ZMP_DEFAULT_MIN_FORCE: float

def zmp_from_wrenches(
    points: ArrayLike, forces: ArrayLike, torques: ArrayLike | None = None, min_force: float = ...
) -> Any:
    """ZMP of forces at points plus free torques [4.1]-[4.4] (see dany.zmp.from_wrenches)."""

def zmp_from_multibody(
    masses: ArrayLike,
    positions: ArrayLike,
    accelerations: ArrayLike,
    inertias: ArrayLike | None = None,
    angular_accelerations: ArrayLike | None = None,
    g: float = ...,
    min_force: float = ...,
) -> Any:
    """ZMP of a multibody [4.5]-[4.6] (see dany.zmp.from_multibody)."""

def zmp_from_com(
    com: ArrayLike, com_acceleration: ArrayLike, mass: float, g: float = ..., min_force: float = ...
) -> Any:
    """Cart-table ZMP from the centre of mass (see dany.zmp.from_com)."""

def zmp_from_ankle_torque(
    ankle_torque: ArrayLike,
    vertical_force: ArrayLike,
    horizontal_force: ArrayLike | None = None,
    ankle_height: ArrayLike | None = None,
    min_force: float = ...,
) -> Any:
    """Sagittal ZMP from the ankle pitch torque [4.7] (see dany.zmp.from_ankle_torque)."""

def zmp_lateral_total(p1: Any, p2: Any) -> Any:
    """The chapter's lateral total P1 - P2 [4.10] (see dany.zmp.lateral_total)."""

def zmp_from_sensors(forces: ArrayLike, positions: ArrayLike, min_force: float = ...) -> Any:
    """Centre of pressure of force sensors [4.9] (see dany.zmp.from_sensors)."""

def zmp_combined(
    cop1: ArrayLike | None,
    force1: ArrayLike,
    cop2: ArrayLike | None,
    force2: ArrayLike,
    min_force: float = ...,
) -> Any:
    """Force-weighted ZMP of both feet, world frame (see dany.zmp.combined)."""

def zmp_foot_corners(
    centre: tuple[float, float], yaw: float, length: float, width: float
) -> NDArray[np.float64]:
    """The four corners (4, 2) [m] of a rectangular sole (see dany.zmp.foot_corners)."""

@_final
class SupportPolygon:
    """The support polygon [4.8]: the convex hull of ground contact points (x, y) [m].

    Built from points of shape (n, 2) or (n, 3) (z dropped), any number; the hull keeps
    at most 64 vertices. Degenerate hulls (one point, a segment) have no inside: their
    margin is minus the distance to them.
    """

    def __new__(cls, points: ArrayLike) -> SupportPolygon: ...
    def contains(self, p: ArrayLike) -> Any:
        """Whether p, shape (2,)/(3,) or (T, 2)/(T, 3), is inside (boundary included)."""

    def margin(self, p: ArrayLike) -> Any:
        """Signed distance [m] from p to the boundary: positive inside, negative outside."""

    @property
    def vertices(self) -> NDArray[np.float64]:
        """The hull's vertices (k, 2) [m], counter-clockwise."""

    @property
    def is_degenerate(self) -> bool:
        """True for a point or a segment."""

    def __len__(self) -> int: ...

@_final
class SupportInterval:
    """The sagittal ZMP criterion [4.8]: x in (min, max) = (-x_a, x_b) [m]."""

    def __new__(cls, min: float, max: float) -> SupportInterval: ...
    def contains(self, x: ArrayLike) -> Any:
        """Whether x is inside, ends included."""

    def margin(self, x: ArrayLike) -> Any:
        """Signed distance [m] to the nearer end: positive inside."""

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
    gu: float = 0.003,
    ge: float = 50.0,
    gr: float = 0.5,
    ki: float = 2.0,
    phi_limit: float = 0.5,
    seed: int = 0,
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
    gu, ge, gr : float
        Fuzzy PD gains.
    ki : float
        PID integral gain.
    phi_limit : float
        Limit of the roll correction in [rad].
    seed : int
        Sensor-noise seed.
    """
