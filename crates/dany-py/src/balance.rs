//! Bindings of `dany_sim::balance`: the tilting-floor and push scenarios for a balance
//! law, and the searches for the largest tilt, tilt rate and push survived.

use dany_sim::balance::{
    BalanceLaw, BalanceReport, BalanceSpec, FUZZY_VERTICAL_TUNED, ImuFeedback, Limit, PushScenario,
    TiltScenario, VerticalTorso, largest_push, largest_push_along, largest_tilt, largest_tilt_rate,
    largest_vertical_tilt, ramp_push_until_fall, run_push_along, run_tilt,
};
use dany_sim::recovery::RecoveryStepParams;
use dany_sim::{SensorModel, SimConfig, Simulation, TiltAxis};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{DanyError, IntoPy};

/// The options shared by every balance function (a plain struct: no Python inside).
struct Options {
    spec: BalanceSpec,
    base: SimConfig,
}

/// The balance gains: a gains file (or the defaults) under the keyword overrides.
struct Gains {
    file: Option<std::path::PathBuf>,
    gu: Option<f64>,
    ge: Option<f64>,
    gr: Option<f64>,
    ki: Option<f64>,
    phi_limit: Option<f64>,
    roll_gain: Option<f64>,
    rate_gain: Option<f64>,
}

/// Builds the spec and the simulation settings. `keep_vertical`: the torso kept vertical
/// ([`VerticalTorso::TUNED`]), with the vertical fuzzy PD's output gain unless `gu` is
/// given and no IMU term unless a gain of it is given.
#[allow(clippy::too_many_arguments)]
fn options(
    law: &str,
    gains: Gains,
    imu: bool,
    keep_vertical: bool,
    noise_n: f64,
    dead: Vec<usize>,
    seed: u64,
    robot: dany_sim::RobotVariation,
) -> PyResult<Options> {
    let config = crate::config::load(gains.file.as_deref())?;
    let dt = config.sim.control_period;
    let law = match law {
        "off" => BalanceLaw::Off,
        "fuzzy_pd" => {
            let mut p = config.balance.fuzzy_pd.params(dt);
            // An explicit Gu brings its own ramp (inc = Gu / 12, the tuned ratio).
            if let Some(gu) = gains.gu {
                p.gu = gu;
                p.inc = gu / 12.0;
            } else if keep_vertical {
                p.gu = FUZZY_VERTICAL_TUNED.gu;
                p.inc = FUZZY_VERTICAL_TUNED.inc;
            }
            p.ge = gains.ge.unwrap_or(p.ge);
            p.gr = gains.gr.unwrap_or(p.gr);
            BalanceLaw::FuzzyPd(p)
        }
        "pid" => {
            let mut p = config.pid_params();
            p.ki = gains.ki.unwrap_or(p.ki);
            BalanceLaw::Pid(p)
        }
        other => {
            return Err(DanyError::new_err(format!(
                "law = `{other}` is unknown; known: off, fuzzy_pd, pid"
            )));
        }
    };
    let (roll_gain, rate_gain) = (
        gains.roll_gain.unwrap_or(config.balance.imu.roll_gain),
        gains.rate_gain.unwrap_or(config.balance.imu.rate_gain),
    );
    let phi_limit = gains.phi_limit.unwrap_or(config.balance.phi_limit);
    let explicit_imu = gains.roll_gain.is_some() || gains.rate_gain.is_some();
    let imu = if imu && (!keep_vertical || explicit_imu) {
        ImuFeedback {
            roll_gain,
            rate_gain,
        }
    } else {
        ImuFeedback::OFF
    };
    imu.validate().py()?;
    dany_core::error::non_negative("noise_n", noise_n).py()?;
    Ok(Options {
        spec: BalanceSpec {
            law,
            imu,
            phi_limit,
            vertical: keep_vertical.then_some(VerticalTorso::TUNED),
            recovery: None,
        },
        base: SimConfig {
            sensor: SensorModel {
                noise_std: if noise_n != 0.0 {
                    noise_n
                } else {
                    config.sensor.noise_std
                },
                dead,
                ..config.sensor_model()
            },
            seed,
            robot,
            ..config.sim_config().py()?
        },
    })
}

fn axis_of(axis: &str) -> PyResult<TiltAxis> {
    match axis {
        "x" => Ok(TiltAxis::X),
        "y" => Ok(TiltAxis::Y),
        other => Err(DanyError::new_err(format!(
            "axis = `{other}` is unknown; known: x, y"
        ))),
    }
}

fn report_dict<'py>(
    py: Python<'py>,
    law: &BalanceLaw,
    r: &BalanceReport,
    duration: f64,
    sim: Option<&Simulation>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("law", law.name())?;
    d.set_item("fell", r.fell)?;
    d.set_item("time", r.time)?;
    d.set_item("duration", duration)?;
    d.set_item("max_torso_tilt_deg", r.max_torso_tilt.to_degrees())?;
    d.set_item("zmp_error_rms_mm", r.zmp_error_rms * 1e3)?;
    d.set_item("min_margin_mm", r.min_margin * 1e3)?;
    d.set_item("inside_share", r.inside_share)?;
    d.set_item("max_phi", r.max_phi)?;
    d.set_item("max_torque_nm", r.max_torque)?;
    d.set_item("real_time_factor", r.time / r.wall_time.max(1e-9))?;
    d.set_item("step", step_dict(py, r.step.as_ref())?)?;
    if let Some(sim) = sim {
        d.set_item("log", crate::sim::log_dict(py, sim.log())?)?;
    }
    Ok(d)
}

/// The tilting-floor scenario (Figure 5.15) with one balance law.
///
/// Parameters
/// ----------
/// law : str
///     "off", "fuzzy_pd" or "pid".
/// angle : float
///     Largest floor tilt in [rad], |angle| < 1.
/// ramp : float
///     Time between tilt angles in [s].
/// hold : float
///     Time held at each angle in [s].
/// settle : float
///     Standing time before the floor moves in [s].
/// axis : str
///     "x" (frontal plane) or "y" (sagittal).
/// gu, ge, gr : float, optional
///     Fuzzy PD gains: Gu [rad] per tick (given, inc = Gu / 12), Ge in [1/m], Gr in
///     [s/m]; default from ``[balance.fuzzy_pd]`` (0.003, 50, 0.5; see ``dany config``).
/// ki : float, optional
///     PID integral gain in [rad/(m s)]; default from ``[balance.pid]`` (2).
/// phi_limit : float, optional
///     Limit of the roll correction in [rad]; default from ``[balance]`` (0.5).
/// gains : str, optional
///     A settings file (TOML, see `dany.config`) whose ``[balance]``, ``[sim]`` and
///     ``[sensor]`` replace the defaults; the keywords above override it.
/// imu : bool
///     Add the torso IMU term phi -= roll_gain * roll + rate_gain * roll_rate.
/// keep_vertical : bool
///     Keep the torso vertical on a rolling floor (Figure 5.15 as drawn): the ankles roll
///     with the floor estimated from the IMU and the joint encoders, the uphill leg is
///     shortened through the leg inverse kinematics, and phi moves the pelvis sideways by
///     H sin(phi) [m] instead of rolling the legs. The fuzzy PD then uses the vertical
///     gains (Gu 0.0003 [rad] per tick unless `gu` is given; a `gains` file's Gu is
///     replaced too) and no IMU term unless `roll_gain` or `rate_gain` is given.
/// roll_gain : float, optional
///     IMU roll gain in [rad/rad]; default from ``[balance.imu]`` (0.8).
/// rate_gain : float, optional
///     IMU roll-rate gain in [rad s/rad]; default from ``[balance.imu]`` (0.03).
/// noise_n : float
///     Force-sensor noise standard deviation in [N].
/// dead : sequence of int
///     Indices of dead sensors (they read 0).
/// seed : int
///     Sensor-noise seed.
/// stiffness_scale, damping_scale : float
///     Factors on every servo's stiffness and damping [-], in (0, 100].
/// mass_scale : float
///     Factor on every link's mass and inertia [-], in (0, 100].
/// servo_delay : float
///     Delay between a target and its arrival at the servos in [s], in [0, 0.5]
///     (a bus and a servo's processing), rounded to whole physics steps.
/// log : bool
///     Also return the run's log (dict of numpy arrays) under "log".
///
/// Returns
/// -------
/// dict
///     ``law``, ``fell``, ``time`` [s] (of the fall, or the end), ``duration`` [s],
///     ``max_torso_tilt_deg``, ``zmp_error_rms_mm``, ``min_margin_mm``, ``inside_share``
///     [-], ``max_phi`` [rad], ``max_torque_nm``, ``real_time_factor`` (and ``log``);
///     ``dany.balance`` returns it as a ``dany.results.BalanceResult``.
#[pyfunction]
#[pyo3(signature = (law, *, angle, ramp=1.0, hold=1.0, settle=0.5, axis="x", gu=None, ge=None, gr=None, ki=None, phi_limit=None, gains=None, imu=true, keep_vertical=false, roll_gain=None, rate_gain=None, noise_n=0.0, dead=Vec::new(), seed=0, stiffness_scale=1.0, damping_scale=1.0, mass_scale=1.0, servo_delay=0.0, log=false))]
#[pyo3(
    text_signature = "(law, *, angle, ramp=1.0, hold=1.0, settle=0.5, axis='x', gu=None, ge=None, gr=None, ki=None, phi_limit=None, gains=None, imu=True, keep_vertical=False, roll_gain=None, rate_gain=None, noise_n=0.0, dead=(), seed=0, stiffness_scale=1.0, damping_scale=1.0, mass_scale=1.0, servo_delay=0.0, log=False)"
)]
#[allow(clippy::too_many_arguments)]
fn balance_tilt<'py>(
    py: Python<'py>,
    law: &str,
    angle: f64,
    ramp: f64,
    hold: f64,
    settle: f64,
    axis: &str,
    gu: Option<f64>,
    ge: Option<f64>,
    gr: Option<f64>,
    ki: Option<f64>,
    phi_limit: Option<f64>,
    gains: Option<std::path::PathBuf>,
    imu: bool,
    keep_vertical: bool,
    roll_gain: Option<f64>,
    rate_gain: Option<f64>,
    noise_n: f64,
    dead: Vec<usize>,
    seed: u64,
    stiffness_scale: f64,
    damping_scale: f64,
    mass_scale: f64,
    servo_delay: f64,
    log: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let gains = Gains {
        file: gains,
        gu,
        ge,
        gr,
        ki,
        phi_limit,
        roll_gain,
        rate_gain,
    };
    let o = options(
        law,
        gains,
        imu,
        keep_vertical,
        noise_n,
        dead,
        seed,
        dany_sim::RobotVariation {
            stiffness_scale,
            damping_scale,
            mass_scale,
            servo_delay,
        },
    )?;
    let axis = axis_of(axis)?;
    let scenario = TiltScenario {
        angle,
        ramp,
        hold,
        settle,
    };
    let (report, sim) = py
        .detach(|| run_tilt(&o.spec, &scenario, axis, &o.base))
        .py()?;
    let d = report_dict(
        py,
        &o.spec.law,
        &report,
        scenario.duration(),
        log.then_some(&sim),
    )?;
    d.set_item("angle_deg", angle.to_degrees())?;
    Ok(d)
}

/// A push on the torso (at its centre of mass) while standing: 50 ms by default,
/// sideways by default.
///
/// Parameters
/// ----------
/// law : str
///     "off", "fuzzy_pd" or "pid".
/// impulse : float
///     Impulse in [N s] along `direction` (negative: the other way).
/// direction : str or (float, float)
///     "left" (+y, the default), "right", "forward", "backward", or a unit vector (x, y)
///     of the floor's plane.
/// recovery_step : bool
///     Step to recover when the capture point leaves the feet (``dany_sim::recovery``):
///     one foot steps to where the capture point will be, then the robot settles upright
///     over the new stance; forward and backward pushes (the robot cannot step
///     sideways: no hip yaw).
/// duration : float
///     Push duration in [s].
/// settle : float
///     Standing time before the push in [s].
/// after : float
///     Time watched after the push in [s].
/// gu, ge, gr : float, optional
///     Fuzzy PD gains: Gu [rad] per tick (given, inc = Gu / 12), Ge in [1/m], Gr in
///     [s/m]; default from ``[balance.fuzzy_pd]`` (0.003, 50, 0.5; see ``dany config``).
/// ki : float, optional
///     PID integral gain in [rad/(m s)]; default from ``[balance.pid]`` (2).
/// phi_limit : float, optional
///     Limit of the roll correction in [rad]; default from ``[balance]`` (0.5).
/// gains : str, optional
///     A settings file (TOML, see `dany.config`) whose ``[balance]``, ``[sim]`` and
///     ``[sensor]`` replace the defaults; the keywords above override it.
/// imu : bool
///     Add the torso IMU term phi -= roll_gain * roll + rate_gain * roll_rate.
/// keep_vertical : bool
///     Keep the torso vertical on a rolling floor (Figure 5.15 as drawn): the ankles roll
///     with the floor estimated from the IMU and the joint encoders, the uphill leg is
///     shortened through the leg inverse kinematics, and phi moves the pelvis sideways by
///     H sin(phi) [m] instead of rolling the legs. The fuzzy PD then uses the vertical
///     gains (Gu 0.0003 [rad] per tick unless `gu` is given; a `gains` file's Gu is
///     replaced too) and no IMU term unless `roll_gain` or `rate_gain` is given.
/// roll_gain : float, optional
///     IMU roll gain in [rad/rad]; default from ``[balance.imu]`` (0.8).
/// rate_gain : float, optional
///     IMU roll-rate gain in [rad s/rad]; default from ``[balance.imu]`` (0.03).
/// noise_n : float
///     Force-sensor noise standard deviation in [N].
/// dead : sequence of int
///     Indices of dead sensors (they read 0).
/// seed : int
///     Sensor-noise seed.
/// stiffness_scale, damping_scale : float
///     Factors on every servo's stiffness and damping [-], in (0, 100].
/// mass_scale : float
///     Factor on every link's mass and inertia [-], in (0, 100].
/// servo_delay : float
///     Delay between a target and its arrival at the servos in [s], in [0, 0.5]
///     (a bus and a servo's processing), rounded to whole physics steps.
/// log : bool
///     Also return the run's log (dict of numpy arrays) under "log".
///
/// Returns
/// -------
/// dict
///     ``law``, ``fell``, ``time`` [s] (of the fall, or the end), ``duration`` [s],
///     ``max_torso_tilt_deg``, ``zmp_error_rms_mm``, ``min_margin_mm``, ``inside_share``
///     [-], ``max_phi`` [rad], ``max_torque_nm``, ``real_time_factor``, ``step`` (None,
///     or the recovery step taken: ``side``, ``lift_off`` [s], ``touch_down`` [s],
///     ``length`` [m] along x, ``lateral`` [m] along y), ``impulse`` [N s] (and
///     ``log``); ``dany.balance`` returns it as a ``dany.results.BalanceResult``.
#[pyfunction]
#[pyo3(signature = (law, *, impulse, direction=PushDirection::Named("left".into()), recovery_step=false, duration=0.05, settle=0.5, after=2.0, gu=None, ge=None, gr=None, ki=None, phi_limit=None, gains=None, imu=true, keep_vertical=false, roll_gain=None, rate_gain=None, noise_n=0.0, dead=Vec::new(), seed=0, stiffness_scale=1.0, damping_scale=1.0, mass_scale=1.0, servo_delay=0.0, log=false))]
#[pyo3(
    text_signature = "(law, *, impulse, direction='left', recovery_step=False, duration=0.05, settle=0.5, after=2.0, gu=None, ge=None, gr=None, ki=None, phi_limit=None, gains=None, imu=True, keep_vertical=False, roll_gain=None, rate_gain=None, noise_n=0.0, dead=(), seed=0, stiffness_scale=1.0, damping_scale=1.0, mass_scale=1.0, servo_delay=0.0, log=False)"
)]
#[allow(clippy::too_many_arguments)]
fn balance_push<'py>(
    py: Python<'py>,
    law: &str,
    impulse: f64,
    direction: PushDirection,
    recovery_step: bool,
    duration: f64,
    settle: f64,
    after: f64,
    gu: Option<f64>,
    ge: Option<f64>,
    gr: Option<f64>,
    ki: Option<f64>,
    phi_limit: Option<f64>,
    gains: Option<std::path::PathBuf>,
    imu: bool,
    keep_vertical: bool,
    roll_gain: Option<f64>,
    rate_gain: Option<f64>,
    noise_n: f64,
    dead: Vec<usize>,
    seed: u64,
    stiffness_scale: f64,
    damping_scale: f64,
    mass_scale: f64,
    servo_delay: f64,
    log: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let gains = Gains {
        file: gains,
        gu,
        ge,
        gr,
        ki,
        phi_limit,
        roll_gain,
        rate_gain,
    };
    let o = options(
        law,
        gains,
        imu,
        keep_vertical,
        noise_n,
        dead,
        seed,
        dany_sim::RobotVariation {
            stiffness_scale,
            damping_scale,
            mass_scale,
            servo_delay,
        },
    )?;
    let mut o = o;
    o.spec.recovery = recovery_step.then_some(RecoveryStepParams::DANY_WALKER);
    let d = direction.vector()?;
    let push = PushScenario {
        impulse,
        duration,
        settle,
        after,
    };
    let (report, sim) = py
        .detach(|| run_push_along(&o.spec, &push, d, &o.base))
        .py()?;
    let d = report_dict(
        py,
        &o.spec.law,
        &report,
        settle + duration + after,
        log.then_some(&sim),
    )?;
    d.set_item("impulse", impulse)?;
    Ok(d)
}

/// A recovery step taken as a dict (``side``, ``lift_off`` and ``touch_down`` [s],
/// ``length`` and ``lateral`` [m]), or None.
pub(crate) fn step_dict<'py>(
    py: Python<'py>,
    step: Option<&dany_sim::recovery::StepTaken>,
) -> PyResult<Option<Bound<'py, PyDict>>> {
    let Some(s) = step else {
        return Ok(None);
    };
    let d = PyDict::new(py);
    let side = match s.side {
        dany_core::kinematics::Side::Left => "left",
        dany_core::kinematics::Side::Right => "right",
    };
    d.set_item("side", side)?;
    d.set_item("lift_off", s.lift_off)?;
    d.set_item("touch_down", s.touch_down)?;
    d.set_item("length", s.length)?;
    d.set_item("lateral", s.lateral)?;
    Ok(Some(d))
}

/// A push direction: a name or a unit vector (x, y) of the floor's plane.
#[derive(FromPyObject)]
enum PushDirection {
    Named(String),
    Vector([f64; 2]),
    /// Anything else: refused with the forms accepted.
    Other(Py<PyAny>),
}

impl PushDirection {
    /// The unit vector, or an error naming `direction` and the names accepted.
    fn vector(&self) -> PyResult<[f64; 2]> {
        match self {
            Self::Vector(v) => Ok(*v),
            Self::Named(name) => Ok(dany_sim::walk::PushDirection::named(name).py()?.unit()),
            Self::Other(obj) => {
                let value = Python::attach(|py| {
                    obj.bind(py)
                        .repr()
                        .map_or_else(|_| "?".into(), |r| r.to_string())
                });
                Err(dany_sim::Error::Value {
                    parameter: "direction".into(),
                    value,
                    accepted:
                        "\"forward\", \"backward\", \"left\", \"right\" or two numbers (x, y)"
                            .into(),
                })
                .py()
            }
        }
    }
}

/// The largest push on the torso survived standing, along one direction: the first
/// fall of a scan of the impulse (survival is not monotone once the robot steps: a push
/// stood only above one that fell is not counted), bisected to `tol`.
///
/// Parameters
/// ----------
/// law : str
///     "off", "fuzzy_pd" or "pid".
/// direction : str or (float, float)
///     "forward" (the default), "backward", "left", "right", or a unit vector (x, y).
/// recovery_step : bool
///     Step to recover when the capture point leaves the feet (see ``balance_push``).
/// duration : float
///     Push duration in [s].
/// low, high, step, tol : float
///     The scan's bounds and step, and the bisection's tolerance, in [N s]: high > low,
///     step >= (high - low) / 1000, tol >= 1e-6 (high - low).
/// gu, ge, gr : float, optional
///     Fuzzy PD gains: Gu [rad] per tick (given, inc = Gu / 12), Ge in [1/m], Gr in
///     [s/m]; default from ``[balance.fuzzy_pd]`` (0.003, 50, 0.5; see ``dany config``).
/// ki : float, optional
///     PID integral gain in [rad/(m s)]; default from ``[balance.pid]`` (2).
/// phi_limit : float, optional
///     Limit of the roll correction in [rad]; default from ``[balance]`` (0.5).
/// gains : str, optional
///     A settings file (TOML, see `dany.config`) whose ``[balance]``, ``[sim]`` and
///     ``[sensor]`` replace the defaults; the keywords above override it.
/// imu : bool
///     Add the torso IMU term phi -= roll_gain * roll + rate_gain * roll_rate.
/// keep_vertical : bool
///     Keep the torso vertical on a rolling floor (Figure 5.15 as drawn): the ankles roll
///     with the floor estimated from the IMU and the joint encoders, the uphill leg is
///     shortened through the leg inverse kinematics, and phi moves the pelvis sideways by
///     H sin(phi) [m] instead of rolling the legs. The fuzzy PD then uses the vertical
///     gains (Gu 0.0003 [rad] per tick unless `gu` is given; a `gains` file's Gu is
///     replaced too) and no IMU term unless `roll_gain` or `rate_gain` is given.
/// roll_gain : float, optional
///     IMU roll gain in [rad/rad]; default from ``[balance.imu]`` (0.8).
/// rate_gain : float, optional
///     IMU roll-rate gain in [rad s/rad]; default from ``[balance.imu]`` (0.03).
/// noise_n : float
///     Force-sensor noise standard deviation in [N].
/// dead : sequence of int
///     Indices of dead sensors (they read 0).
/// seed : int
///     Sensor-noise seed.
/// stiffness_scale, damping_scale : float
///     Factors on every servo's stiffness and damping [-], in (0, 100].
/// mass_scale : float
///     Factor on every link's mass and inertia [-], in (0, 100].
/// servo_delay : float
///     Delay between a target and its arrival at the servos in [s], in [0, 0.5]
///     (a bus and a servo's processing), rounded to whole physics steps.
///
/// Returns
/// -------
/// dict
///     ``law``, ``what`` ("push"), ``direction`` (x, y), ``recovery_step``, ``survived``
///     and ``fell`` [N s] (the largest impulse below which every scanned push was stood,
///     the smallest that fell), ``survived_delta_v`` and ``fell_delta_v`` [m/s] (the
///     same over the robot's mass), ``survived_low``, ``fell_high``, ``runs``;
///     ``dany.balance`` returns it as a ``dany.results.LimitResult``.
#[pyfunction]
#[pyo3(signature = (law, *, direction=PushDirection::Named("forward".into()), recovery_step=false, duration=0.05, low=0.0, high=1.2, step=0.02, tol=0.005, gu=None, ge=None, gr=None, ki=None, phi_limit=None, gains=None, imu=true, keep_vertical=false, roll_gain=None, rate_gain=None, noise_n=0.0, dead=Vec::new(), seed=0, stiffness_scale=1.0, damping_scale=1.0, mass_scale=1.0, servo_delay=0.0))]
#[pyo3(
    text_signature = "(law, *, direction='forward', recovery_step=False, duration=0.05, low=0.0, high=1.2, step=0.02, tol=0.005, gu=None, ge=None, gr=None, ki=None, phi_limit=None, gains=None, imu=True, keep_vertical=False, roll_gain=None, rate_gain=None, noise_n=0.0, dead=(), seed=0, stiffness_scale=1.0, damping_scale=1.0, mass_scale=1.0, servo_delay=0.0)"
)]
#[allow(clippy::too_many_arguments)]
fn balance_push_limit<'py>(
    py: Python<'py>,
    law: &str,
    direction: PushDirection,
    recovery_step: bool,
    duration: f64,
    low: f64,
    high: f64,
    step: f64,
    tol: f64,
    gu: Option<f64>,
    ge: Option<f64>,
    gr: Option<f64>,
    ki: Option<f64>,
    phi_limit: Option<f64>,
    gains: Option<std::path::PathBuf>,
    imu: bool,
    keep_vertical: bool,
    roll_gain: Option<f64>,
    rate_gain: Option<f64>,
    noise_n: f64,
    dead: Vec<usize>,
    seed: u64,
    stiffness_scale: f64,
    damping_scale: f64,
    mass_scale: f64,
    servo_delay: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let d = direction.vector()?;
    let gains = Gains {
        file: gains,
        gu,
        ge,
        gr,
        ki,
        phi_limit,
        roll_gain,
        rate_gain,
    };
    let mut o = options(
        law,
        gains,
        imu,
        keep_vertical,
        noise_n,
        dead,
        seed,
        dany_sim::RobotVariation {
            stiffness_scale,
            damping_scale,
            mass_scale,
            servo_delay,
        },
    )?;
    o.spec.recovery = recovery_step.then_some(RecoveryStepParams::DANY_WALKER);
    let (l, mass) = py
        .detach(|| -> dany_sim::Result<(Limit, f64)> {
            let l = largest_push_along(&o.spec, duration, d, (low, high, step, tol), &o.base)?;
            let mass = Simulation::dany_walker(o.base.clone())?
                .robot()
                .total_mass();
            Ok((l, mass))
        })
        .py()?;
    let out = PyDict::new(py);
    out.set_item("law", o.spec.law.name())?;
    out.set_item("what", "push")?;
    out.set_item("direction", (d[0], d[1]))?;
    out.set_item("recovery_step", recovery_step)?;
    out.set_item("survived", l.survived)?;
    out.set_item("fell", l.fell)?;
    out.set_item("survived_delta_v", l.survived / mass)?;
    out.set_item("fell_delta_v", l.fell / mass)?;
    out.set_item("survived_low", l.survived_low)?;
    out.set_item("fell_high", l.fell_high)?;
    out.set_item("runs", l.runs)?;
    Ok(out)
}

/// The ramped-force push protocol, standing: after a 0.5 s settle, a horizontal force
/// on the pelvis at its centre of mass grows from 0 at `rate` until the robot falls or
/// `max_time` has passed (the force changes every controller tick, at the tick's mean).
///
/// Parameters
/// ----------
/// law : str
///     "off", "fuzzy_pd" or "pid".
/// direction : str or (float, float)
///     "left", "right", "forward", "backward", or a unit vector (x, y) of the floor's
///     plane (x forward, y to the robot's left).
/// rate : float
///     Growth of the force in [N/s], > 0.
/// max_time : float
///     Longest time the force grows in [s], in (0, 1e5].
/// recovery_step : bool
///     Step to recover when the capture point leaves the feet (see ``balance_push``).
/// gu, ge, gr : float, optional
///     Fuzzy PD gains: Gu [rad] per tick (given, inc = Gu / 12), Ge in [1/m], Gr in
///     [s/m]; default from ``[balance.fuzzy_pd]`` (0.003, 50, 0.5; see ``dany config``).
/// ki : float, optional
///     PID integral gain in [rad/(m s)]; default from ``[balance.pid]`` (2).
/// phi_limit : float, optional
///     Limit of the roll correction in [rad]; default from ``[balance]`` (0.5).
/// gains : str, optional
///     A settings file (TOML, see `dany.config`) whose ``[balance]``, ``[sim]`` and
///     ``[sensor]`` replace the defaults; the keywords above override it.
/// imu : bool
///     Add the torso IMU term phi -= roll_gain * roll + rate_gain * roll_rate.
/// keep_vertical : bool
///     Keep the torso vertical on a rolling floor (Figure 5.15 as drawn): the ankles roll
///     with the floor estimated from the IMU and the joint encoders, the uphill leg is
///     shortened through the leg inverse kinematics, and phi moves the pelvis sideways by
///     H sin(phi) [m] instead of rolling the legs. The fuzzy PD then uses the vertical
///     gains (Gu 0.0003 [rad] per tick unless `gu` is given; a `gains` file's Gu is
///     replaced too) and no IMU term unless `roll_gain` or `rate_gain` is given.
/// roll_gain : float, optional
///     IMU roll gain in [rad/rad]; default from ``[balance.imu]`` (0.8).
/// rate_gain : float, optional
///     IMU roll-rate gain in [rad s/rad]; default from ``[balance.imu]`` (0.03).
/// noise_n : float
///     Force-sensor noise standard deviation in [N].
/// dead : sequence of int
///     Indices of dead sensors (they read 0).
/// seed : int
///     Sensor-noise seed.
/// stiffness_scale, damping_scale : float
///     Factors on every servo's stiffness and damping [-], in (0, 100].
/// mass_scale : float
///     Factor on every link's mass and inertia [-], in (0, 100].
/// servo_delay : float
///     Delay between a target and its arrival at the servos in [s], in [0, 0.5]
///     (a bus and a servo's processing), rounded to whole physics steps.
/// log : bool
///     Also return the run's log (dict of numpy arrays) under "log": the settle and the
///     ramp, to the fall.
///
/// Returns
/// -------
/// dict
///     ``law``, ``direction`` (x, y), ``rate`` [N/s], ``settle`` [s] (when the force
///     starts), ``fell``, ``force_at_fall`` [N] (None if the robot still stood at
///     `max_time`), ``grown`` [s] (how long the force grew), ``impulse`` [N s] (the
///     impulse given by then, rate grown^2 / 2) (and ``log``); ``dany.balance`` returns
///     it as a ``dany.results.PushRampResult``.
#[pyfunction]
#[pyo3(signature = (law, *, direction, rate=1.0, max_time=20.0, recovery_step=false, gu=None, ge=None, gr=None, ki=None, phi_limit=None, gains=None, imu=true, keep_vertical=false, roll_gain=None, rate_gain=None, noise_n=0.0, dead=Vec::new(), seed=0, stiffness_scale=1.0, damping_scale=1.0, mass_scale=1.0, servo_delay=0.0, log=false))]
#[pyo3(
    text_signature = "(law, *, direction, rate=1.0, max_time=20.0, recovery_step=False, gu=None, ge=None, gr=None, ki=None, phi_limit=None, gains=None, imu=True, keep_vertical=False, roll_gain=None, rate_gain=None, noise_n=0.0, dead=(), seed=0, stiffness_scale=1.0, damping_scale=1.0, mass_scale=1.0, servo_delay=0.0, log=False)"
)]
#[allow(clippy::too_many_arguments)]
fn balance_push_ramp<'py>(
    py: Python<'py>,
    law: &str,
    direction: PushDirection,
    rate: f64,
    max_time: f64,
    recovery_step: bool,
    gu: Option<f64>,
    ge: Option<f64>,
    gr: Option<f64>,
    ki: Option<f64>,
    phi_limit: Option<f64>,
    gains: Option<std::path::PathBuf>,
    imu: bool,
    keep_vertical: bool,
    roll_gain: Option<f64>,
    rate_gain: Option<f64>,
    noise_n: f64,
    dead: Vec<usize>,
    seed: u64,
    stiffness_scale: f64,
    damping_scale: f64,
    mass_scale: f64,
    servo_delay: f64,
    log: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let d = direction.vector()?;
    let gains = Gains {
        file: gains,
        gu,
        ge,
        gr,
        ki,
        phi_limit,
        roll_gain,
        rate_gain,
    };
    let o = options(
        law,
        gains,
        imu,
        keep_vertical,
        noise_n,
        dead,
        seed,
        dany_sim::RobotVariation {
            stiffness_scale,
            damping_scale,
            mass_scale,
            servo_delay,
        },
    )?;
    let mut o = o;
    o.spec.recovery = recovery_step.then_some(RecoveryStepParams::DANY_WALKER);
    let (found, sim) = py
        .detach(|| ramp_push_until_fall(&o.spec, d, rate, max_time, &o.base))
        .py()?;
    let out = PyDict::new(py);
    out.set_item("law", o.spec.law.name())?;
    out.set_item("direction", (d[0], d[1]))?;
    out.set_item("rate", rate)?;
    out.set_item("settle", dany_sim::balance::RAMP_PUSH_SETTLE)?;
    out.set_item("fell", found.force_at_fall.is_some())?;
    out.set_item("force_at_fall", found.force_at_fall)?;
    out.set_item("grown", found.grown)?;
    out.set_item("impulse", found.impulse)?;
    if log {
        out.set_item("log", crate::sim::log_dict(py, sim.log())?)?;
    }
    Ok(out)
}

/// The largest tilt, tilt rate or push survived, by bisection (monotone survival assumed).
///
/// Parameters
/// ----------
/// law : str
///     "off", "fuzzy_pd" or "pid".
/// what : str
///     "angle" (tilt in [rad]), "rate" (tilt rate in [rad/s] to +-angle), "push" (impulse
///     in [N s], the smaller of both directions) or "vertical" (tilt in [rad] stood with the
///     torso within `max_torso_tilt` of vertical throughout; use with ``keep_vertical``).
/// low, high, tol : float
///     Search bounds and tolerance, in the unit of `what`.
/// angle : float
///     Tilt of the rate search in [rad].
/// ramp, hold, settle : float
///     Tilt profile times in [s].
/// duration : float
///     Push duration in [s].
/// max_torso_tilt : float
///     Largest torso tilt from vertical of the "vertical" search in [rad] (default 3 deg).
/// gu, ge, gr : float, optional
///     Fuzzy PD gains: Gu [rad] per tick (given, inc = Gu / 12), Ge in [1/m], Gr in
///     [s/m]; default from ``[balance.fuzzy_pd]`` (0.003, 50, 0.5; see ``dany config``).
/// ki : float, optional
///     PID integral gain in [rad/(m s)]; default from ``[balance.pid]`` (2).
/// phi_limit : float, optional
///     Limit of the roll correction in [rad]; default from ``[balance]`` (0.5).
/// gains : str, optional
///     A settings file (TOML, see `dany.config`) whose ``[balance]``, ``[sim]`` and
///     ``[sensor]`` replace the defaults; the keywords above override it.
/// imu : bool
///     Add the torso IMU term phi -= roll_gain * roll + rate_gain * roll_rate.
/// keep_vertical : bool
///     Keep the torso vertical on a rolling floor (Figure 5.15 as drawn): the ankles roll
///     with the floor estimated from the IMU and the joint encoders, the uphill leg is
///     shortened through the leg inverse kinematics, and phi moves the pelvis sideways by
///     H sin(phi) [m] instead of rolling the legs. The fuzzy PD then uses the vertical
///     gains (Gu 0.0003 [rad] per tick unless `gu` is given; a `gains` file's Gu is
///     replaced too) and no IMU term unless `roll_gain` or `rate_gain` is given.
/// roll_gain : float, optional
///     IMU roll gain in [rad/rad]; default from ``[balance.imu]`` (0.8).
/// rate_gain : float, optional
///     IMU roll-rate gain in [rad s/rad]; default from ``[balance.imu]`` (0.03).
/// noise_n : float
///     Force-sensor noise standard deviation in [N].
/// dead : sequence of int
///     Indices of dead sensors (they read 0).
/// seed : int
///     Sensor-noise seed.
/// stiffness_scale, damping_scale : float
///     Factors on every servo's stiffness and damping [-], in (0, 100].
/// mass_scale : float
///     Factor on every link's mass and inertia [-], in (0, 100].
/// servo_delay : float
///     Delay between a target and its arrival at the servos in [s], in [0, 0.5]
///     (a bus and a servo's processing), rounded to whole physics steps.
///
/// Returns
/// -------
/// dict
///     ``law``, ``what``, ``survived`` and ``fell`` (the largest value survived and the
///     smallest that fell, in the unit of ``what``), ``survived_low``, ``fell_high``,
///     ``runs``; ``dany.balance`` returns it as a ``dany.results.LimitResult``.
#[pyfunction]
#[pyo3(signature = (law, what, *, low, high, tol, angle=0.17453292519943295, ramp=1.0, hold=1.0, settle=0.5, duration=0.05, max_torso_tilt=0.05235987755982988, gu=None, ge=None, gr=None, ki=None, phi_limit=None, gains=None, imu=true, keep_vertical=false, roll_gain=None, rate_gain=None, noise_n=0.0, dead=Vec::new(), seed=0, stiffness_scale=1.0, damping_scale=1.0, mass_scale=1.0, servo_delay=0.0))]
#[pyo3(
    text_signature = "(law, what, *, low, high, tol, angle=0.17453292519943295, ramp=1.0, hold=1.0, settle=0.5, duration=0.05, max_torso_tilt=0.05235987755982988, gu=None, ge=None, gr=None, ki=None, phi_limit=None, gains=None, imu=True, keep_vertical=False, roll_gain=None, rate_gain=None, noise_n=0.0, dead=(), seed=0, stiffness_scale=1.0, damping_scale=1.0, mass_scale=1.0, servo_delay=0.0)"
)]
#[allow(clippy::too_many_arguments)]
fn balance_limit<'py>(
    py: Python<'py>,
    law: &str,
    what: &str,
    low: f64,
    high: f64,
    tol: f64,
    angle: f64,
    ramp: f64,
    hold: f64,
    settle: f64,
    duration: f64,
    max_torso_tilt: f64,
    gu: Option<f64>,
    ge: Option<f64>,
    gr: Option<f64>,
    ki: Option<f64>,
    phi_limit: Option<f64>,
    gains: Option<std::path::PathBuf>,
    imu: bool,
    keep_vertical: bool,
    roll_gain: Option<f64>,
    rate_gain: Option<f64>,
    noise_n: f64,
    dead: Vec<usize>,
    seed: u64,
    stiffness_scale: f64,
    damping_scale: f64,
    mass_scale: f64,
    servo_delay: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let gains = Gains {
        file: gains,
        gu,
        ge,
        gr,
        ki,
        phi_limit,
        roll_gain,
        rate_gain,
    };
    let o = options(
        law,
        gains,
        imu,
        keep_vertical,
        noise_n,
        dead,
        seed,
        dany_sim::RobotVariation {
            stiffness_scale,
            damping_scale,
            mass_scale,
            servo_delay,
        },
    )?;
    let bounds = (low, high, tol);
    let l: Limit = match what {
        "angle" => py
            .detach(|| largest_tilt(&o.spec, ramp, hold, settle, bounds, &o.base))
            .py()?,
        "rate" => py
            .detach(|| largest_tilt_rate(&o.spec, angle, hold, settle, bounds, &o.base))
            .py()?,
        "vertical" => py
            .detach(|| {
                largest_vertical_tilt(&o.spec, ramp, hold, settle, max_torso_tilt, bounds, &o.base)
            })
            .py()?,
        "push" => py
            .detach(|| -> dany_sim::Result<Limit> {
                let a = largest_push(&o.spec, duration, 1.0, bounds, &o.base)?;
                let b = largest_push(&o.spec, duration, -1.0, bounds, &o.base)?;
                Ok(if b.survived < a.survived {
                    Limit {
                        runs: a.runs + b.runs,
                        ..b
                    }
                } else {
                    Limit {
                        runs: a.runs + b.runs,
                        ..a
                    }
                })
            })
            .py()?,
        other => {
            return Err(DanyError::new_err(format!(
                "what = `{other}` is unknown; known: angle, rate, push, vertical"
            )));
        }
    };
    let d = PyDict::new(py);
    d.set_item("law", o.spec.law.name())?;
    d.set_item("what", what)?;
    d.set_item("survived", l.survived)?;
    d.set_item("fell", l.fell)?;
    d.set_item("survived_low", l.survived_low)?;
    d.set_item("fell_high", l.fell_high)?;
    d.set_item("runs", l.runs)?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(balance_tilt, m)?)?;
    m.add_function(wrap_pyfunction!(balance_push, m)?)?;
    m.add_function(wrap_pyfunction!(balance_push_ramp, m)?)?;
    m.add_function(wrap_pyfunction!(balance_push_limit, m)?)?;
    m.add_function(wrap_pyfunction!(balance_limit, m)?)?;
    Ok(())
}
