//! Bindings of `dany_sim::balance`: the tilting-floor and push scenarios for a balance
//! law, and the searches for the largest tilt, tilt rate and push survived.

use dany_sim::balance::{
    BalanceLaw, BalanceReport, BalanceSpec, ImuFeedback, Limit, PushScenario, TiltScenario,
    largest_push, largest_tilt, largest_tilt_rate, run_push, run_tilt,
};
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

fn options(
    law: &str,
    gains: Gains,
    imu: bool,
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
    let imu = if imu {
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
    if let Some(sim) = sim {
        d.set_item("log", crate::sim::log_dict(py, sim.log())?)?;
    }
    Ok(d)
}

/// Runs the tilting-floor scenario (Figure 5.15) with one balance law and returns the
/// report as a dict (with the run's log as numpy arrays under "log" if `log`).
#[pyfunction]
#[pyo3(signature = (law, *, angle, ramp=1.0, hold=1.0, settle=0.5, axis="x", gu=None, ge=None, gr=None, ki=None, phi_limit=None, gains=None, imu=true, roll_gain=None, rate_gain=None, noise_n=0.0, dead=Vec::new(), seed=0, stiffness_scale=1.0, damping_scale=1.0, mass_scale=1.0, servo_delay=0.0, log=false))]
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

/// A lateral push on the torso while standing: `impulse` [N·s] over `duration` [s]
/// (positive toward +y). Returns the report as a dict.
#[pyfunction]
#[pyo3(signature = (law, *, impulse, duration=0.05, settle=0.5, after=2.0, gu=None, ge=None, gr=None, ki=None, phi_limit=None, gains=None, imu=true, roll_gain=None, rate_gain=None, noise_n=0.0, dead=Vec::new(), seed=0, stiffness_scale=1.0, damping_scale=1.0, mass_scale=1.0, servo_delay=0.0, log=false))]
#[allow(clippy::too_many_arguments)]
fn balance_push<'py>(
    py: Python<'py>,
    law: &str,
    impulse: f64,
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
    let push = PushScenario {
        impulse,
        duration,
        settle,
        after,
    };
    let (report, sim) = py.detach(|| run_push(&o.spec, &push, &o.base)).py()?;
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

/// The largest tilt angle [rad] ("angle", profile ramp/hold/settle), tilt rate [rad/s]
/// ("rate", to ±`angle`) or lateral push [N·s] ("push", both directions, the smaller)
/// survived, by bisection between `low` and `high` to `tol`. Returns a dict.
#[pyfunction]
#[pyo3(signature = (law, what, *, low, high, tol, angle=0.17453292519943295, ramp=1.0, hold=1.0, settle=0.5, duration=0.05, gu=None, ge=None, gr=None, ki=None, phi_limit=None, gains=None, imu=true, roll_gain=None, rate_gain=None, noise_n=0.0, dead=Vec::new(), seed=0, stiffness_scale=1.0, damping_scale=1.0, mass_scale=1.0, servo_delay=0.0))]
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
    gu: Option<f64>,
    ge: Option<f64>,
    gr: Option<f64>,
    ki: Option<f64>,
    phi_limit: Option<f64>,
    gains: Option<std::path::PathBuf>,
    imu: bool,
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
                "what = `{other}` is unknown; known: angle, rate, push"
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
    m.add_function(wrap_pyfunction!(balance_limit, m)?)?;
    Ok(())
}
