//! Bindings of `dany_sim::walk`: the default robot walks (Figure 5.21), and the choice of
//! the gait in the loop (section 5.6, step 3). Conversion only.

use dany_core::kinematics::Side;
use dany_core::trajectory::{GaitCandidate, GaitParams, PreviewGaitParams};
use dany_sim::balance::{BalanceLaw, ImuFeedback};
use dany_sim::walk::{
    BalanceMemory, PushDirection, WalkParams, WalkPattern, WalkPush, WalkReport, ZmpFrame,
    choose_walk, largest_walk_push, tilting_floor,
};
use dany_sim::{Floor, SensorModel, SimConfig, TiltAxis};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::{DanyError, IntoPy};
use crate::sim::{PyProgress, log_dict};

const GAIT_KEYS: &str = "step_length, period, t_s, t_p, t1, t_m, z_fm, v_xhs, v_xhe, a0, \
     hip_x_start, hip_x_mid, hip_x_end, hip_height, lateral_shift, foot_spacing, steps, \
     first_stance, t_start, t_end, t_hold";

/// The `first_stance` override: "left" or "right".
pub(crate) fn gait_first_stance(v: &Bound<'_, PyAny>) -> PyResult<Side> {
    let s: String = v.extract()?;
    match s.as_str() {
        "left" => Ok(Side::Left),
        "right" => Ok(Side::Right),
        other => Err(DanyError::new_err(format!(
            "first_stance = {other:?}: accepted \"left\" or \"right\""
        ))),
    }
}

/// The real-valued GaitParams field called `key` (`None`: not one).
pub(crate) fn gait_float_field<'a>(p: &'a mut GaitParams, key: &str) -> Option<&'a mut f64> {
    Some(match key {
        "step_length" => &mut p.step_length,
        "period" => &mut p.period,
        "t_s" => &mut p.t_s,
        "t_p" => &mut p.t_p,
        "t1" => &mut p.t1,
        "t_m" => &mut p.t_m,
        "z_fm" => &mut p.z_fm,
        "v_xhs" => &mut p.v_xhs,
        "v_xhe" => &mut p.v_xhe,
        "a0" => &mut p.a0,
        "hip_x_start" => &mut p.hip_x_start,
        "hip_x_mid" => &mut p.hip_x_mid,
        "hip_x_end" => &mut p.hip_x_end,
        "hip_height" => &mut p.hip_height,
        "lateral_shift" => &mut p.lateral_shift,
        "foot_spacing" => &mut p.foot_spacing,
        "t_start" => &mut p.t_start,
        "t_end" => &mut p.t_end,
        "t_hold" => &mut p.t_hold,
        _ => return None,
    })
}

/// The error for a key that is no gait parameter.
pub(crate) fn unknown_gait_key(key: &str) -> PyErr {
    DanyError::new_err(format!(
        "unknown gait parameter {key:?}; known: {GAIT_KEYS}"
    ))
}

/// Applies a dict of gait-parameter overrides (GaitParams field names) to `p`.
fn walk_gait_overrides(p: &mut GaitParams, d: &Bound<'_, PyDict>) -> PyResult<()> {
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        match key.as_str() {
            "steps" => p.steps = v.extract()?,
            "first_stance" => p.first_stance = gait_first_stance(&v)?,
            _ => {
                let x: f64 = v.extract()?;
                let slot = gait_float_field(p, &key).ok_or_else(|| unknown_gait_key(&key))?;
                *slot = x;
            }
        }
    }
    Ok(())
}

fn walk_candidate(d: &Bound<'_, PyDict>) -> PyResult<GaitCandidate> {
    let mut c = GaitCandidate::default();
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        let v: f64 = v.extract()?;
        let slot = match key.as_str() {
            "period" => &mut c.period,
            "t_s" => &mut c.t_s,
            "t_p" => &mut c.t_p,
            "t1" => &mut c.t1,
            "t_m" => &mut c.t_m,
            "z_fm" => &mut c.z_fm,
            "v_xhs" => &mut c.v_xhs,
            "v_xhe" => &mut c.v_xhe,
            "step_length" => &mut c.step_length,
            _ => {
                return Err(DanyError::new_err(format!(
                    "unknown candidate parameter {key:?}; known: period, t_s, t_p, t1, t_m, \
                     z_fm, v_xhs, v_xhe, step_length"
                )));
            }
        };
        *slot = Some(v);
    }
    Ok(c)
}

fn walk_candidate_dict<'py>(py: Python<'py>, c: &GaitCandidate) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in [
        ("period", c.period),
        ("t_s", c.t_s),
        ("t_p", c.t_p),
        ("t1", c.t1),
        ("t_m", c.t_m),
        ("z_fm", c.z_fm),
        ("v_xhs", c.v_xhs),
        ("v_xhe", c.v_xhe),
        ("step_length", c.step_length),
    ] {
        if let Some(v) = v {
            d.set_item(k, v)?;
        }
    }
    Ok(d)
}

/// The report as a dict (SI units: m, s, rad).
fn walk_report_dict<'py>(
    py: Python<'py>,
    r: &WalkReport,
    joint_names: &[&str],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("steps", r.steps)?;
    d.set_item("planned_steps", r.planned_steps)?;
    d.set_item("distance", r.distance)?;
    d.set_item("planned_distance", r.planned_distance)?;
    d.set_item("lateral_drift", r.lateral_drift)?;
    d.set_item("planned_lateral", r.planned_lateral)?;
    d.set_item("peak_speed_use", r.peak_speed_use)?;
    d.set_item("peak_speed_joint", joint_names.get(r.peak_speed_joint))?;
    d.set_item("peak_torque_use", r.peak_torque_use)?;
    d.set_item("peak_torque_joint", joint_names.get(r.peak_torque_joint))?;
    d.set_item("fell", r.fell)?;
    d.set_item("fall_time", r.fall_time)?;
    d.set_item("single_support_time", r.single_support_time)?;
    d.set_item("single_support_inside_share", r.single_support_inside_share)?;
    d.set_item("min_margin", r.min_margin)?;
    d.set_item("worst_margin", r.worst_margin)?;
    d.set_item("worst_margin_all", r.worst_margin_all)?;
    d.set_item("max_phi", r.max_phi)?;
    d.set_item("zmp_error_rms", r.zmp_error_rms)?;
    d.set_item("sim_time", r.sim_time)?;
    d.set_item("wall_time", r.wall_time)?;
    d.set_item("real_time_factor", r.real_time_factor)?;
    Ok(d)
}

/// The disturbances of a walk from the keyword arguments (issue 5, robustness).
struct WalkDisturbances<'a> {
    slope_axis: &'a str,
    tilt: f64,
    tilt_rate: f64,
    noise_std: f64,
    sensor_cutoff_hz: Option<f64>,
    dead_sensors: Vec<String>,
    raw_sensing: bool,
}

impl Default for WalkDisturbances<'_> {
    fn default() -> Self {
        Self {
            slope_axis: "x",
            tilt: 0.0,
            tilt_rate: 0.5f64.to_radians(),
            noise_std: 0.0,
            sensor_cutoff_hz: None,
            dead_sensors: Vec::new(),
            raw_sensing: false,
        }
    }
}

fn walk_axis(name: &str) -> PyResult<TiltAxis> {
    match name {
        "x" => Ok(TiltAxis::X),
        "y" => Ok(TiltAxis::Y),
        other => Err(DanyError::new_err(format!(
            "slope_axis = {other:?}: accepted \"x\" (frontal plane) or \"y\" (sagittal plane)"
        ))),
    }
}

/// The push from its keyword arguments (None without impulse).
fn walk_push(
    params: &WalkParams,
    impulse: f64,
    time: Option<f64>,
    step: usize,
    direction: &str,
    duration: f64,
) -> PyResult<Option<WalkPush>> {
    let direction = PushDirection::named(direction).py()?;
    let mut p = WalkPush::at_mid_single_support(impulse, direction, step, params).py()?;
    p.duration = duration;
    if let Some(t) = time {
        p.at = t;
    }
    p.validate().py()?;
    Ok((impulse != 0.0).then_some(p))
}

/// The ``gait`` keyword: a dict of overrides, or a ``Gait`` (all its parameters).
fn gait_overrides<'py>(
    py: Python<'py>,
    gait: Option<Bound<'py, PyAny>>,
) -> PyResult<Option<Bound<'py, PyDict>>> {
    let Some(g) = gait else {
        return Ok(None);
    };
    if let Ok(d) = g.cast::<PyDict>() {
        return Ok(Some(d.clone()));
    }
    if let Ok(gait) = g.cast::<crate::trajectory::PyGait>() {
        return crate::trajectory::params_dict(py, gait.get().inner.params()).map(Some);
    }
    Err(pyo3::exceptions::PyTypeError::new_err(format!(
        "gait: expected a dict of gait parameters by name or a dany.trajectory.Gait, got {}",
        g.get_type().name()?
    )))
}

/// Builds the walk settings and the simulation settings from the keyword arguments.
/// The walk's loop: the settings file (or the defaults) and the keyword overrides.
struct WalkLoop {
    config: dany_sim::config::Config,
    balance: Option<bool>,
    /// The balance loop's law when it is on: "fuzzy_pd" (the `[walk.fuzzy_pd]` gains under
    /// the Gu, Ge, Gr keywords), "pid" (the `[balance.pid]` gains) or "off" (the loop off,
    /// as `balance=False`).
    law: String,
    /// The torso IMU term of `[balance.imu]` on.
    imu: bool,
    gu: Option<f64>,
    ge: Option<f64>,
    gr: Option<f64>,
    phi_limit: Option<f64>,
    gravity_feedforward: Option<f64>,
    settle: Option<f64>,
}

impl WalkLoop {
    /// The defaults under the keywords (balance; Gu, Ge, Gr, phi_limit, feed-forward, settle).
    fn keywords(balance: Option<bool>, v: [Option<f64>; 6]) -> Self {
        let [gu, ge, gr, phi_limit, gravity_feedforward, settle] = v;
        Self {
            config: dany_sim::config::Config::default(),
            balance,
            law: "fuzzy_pd".into(),
            imu: false,
            gu,
            ge,
            gr,
            phi_limit,
            gravity_feedforward,
            settle,
        }
    }
}

fn walk_setup(
    steps: Option<usize>,
    step_length: Option<f64>,
    lp: &WalkLoop,
    gait: Option<&Bound<'_, PyDict>>,
    memory: &str,
    zmp_frame: &str,
    slope: f64,
    seed: u64,
    log_period: Option<f64>,
    dist: &WalkDisturbances<'_>,
) -> PyResult<(WalkParams, SimConfig)> {
    let mut p = lp.config.walk_params().py()?;
    if let Some(g) = gait {
        walk_gait_overrides(&mut p.gait, g)?;
    }
    if let Some(n) = steps {
        p.gait.steps = n;
    }
    if let Some(l) = step_length {
        p.gait.step_length = l;
    }
    // An explicit Gu brings its own ramp (inc = Gu / 10, the default walk's ratio).
    let mut gains = lp.config.walk.fuzzy_pd.params(lp.config.sim.control_period);
    if let Some(gu) = lp.gu {
        gains.gu = gu;
        gains.inc = gu / 10.0;
    }
    gains.ge = lp.ge.unwrap_or(gains.ge);
    gains.gr = lp.gr.unwrap_or(gains.gr);
    p.balance = match (
        lp.balance.unwrap_or(lp.config.walk.balance),
        lp.law.as_str(),
    ) {
        (false, _) | (_, "off") => BalanceLaw::Off,
        (true, "fuzzy_pd") => BalanceLaw::FuzzyPd(gains),
        (true, "pid") => BalanceLaw::Pid(lp.config.pid_params()),
        (true, other) => {
            return Err(DanyError::new_err(format!(
                "law = {other:?}: accepted \"fuzzy_pd\", \"pid\" or \"off\""
            )));
        }
    };
    p.imu = if lp.imu {
        lp.config.imu()
    } else {
        ImuFeedback::OFF
    };
    p.phi_limit = lp.phi_limit.unwrap_or(p.phi_limit);
    p.gravity_feedforward = lp.gravity_feedforward.unwrap_or(p.gravity_feedforward);
    p.settle = lp.settle.unwrap_or(p.settle);
    p.memory = match memory {
        "per_support" => BalanceMemory::PerSupport,
        "single" => BalanceMemory::Single,
        other => {
            return Err(DanyError::new_err(format!(
                "memory = {other:?}: accepted \"per_support\" or \"single\""
            )));
        }
    };
    p.zmp_frame = match zmp_frame {
        "feet" => ZmpFrame::Feet,
        "world" => ZmpFrame::World,
        other => {
            return Err(DanyError::new_err(format!(
                "zmp_frame = {other:?}: accepted \"feet\" or \"world\""
            )));
        }
    };
    if dist.raw_sensing {
        p.sensing = dany_sim::walk::WalkSensing::RAW;
    }
    let axis = walk_axis(dist.slope_axis)?;
    if slope != 0.0 && dist.tilt != 0.0 {
        return Err(DanyError::new_err(
            "slope and tilt: give one of them (a fixed slope or a slowly tilting floor)",
        ));
    }
    let floor = if dist.tilt != 0.0 {
        tilting_floor(axis, dist.tilt, dist.tilt_rate, p.settle + 1.0).py()?
    } else if slope == 0.0 {
        Floor::Flat
    } else {
        Floor::Slope { axis, angle: slope }
    };
    let robot = dany_sim::Robot::dany_walker().py()?;
    let mut dead = Vec::with_capacity(dist.dead_sensors.len());
    for name in &dist.dead_sensors {
        match robot.sensors.iter().position(|s| &s.name == name) {
            Some(i) => dead.push(i),
            None => {
                let known: Vec<&str> = robot.sensors.iter().map(|s| s.name.as_str()).collect();
                return Err(DanyError::new_err(format!(
                    "unknown sensor {name:?} in dead_sensors; known: {}",
                    known.join(", ")
                )));
            }
        }
    }
    // The settings file's physics and sensor model; the keywords add noise and a filter.
    let base = lp.config.sim_config().py()?;
    let config = SimConfig {
        floor,
        seed,
        log_period,
        sensor: SensorModel {
            noise_std: if dist.noise_std != 0.0 {
                dist.noise_std
            } else {
                base.sensor.noise_std
            },
            cutoff_hz: dist.sensor_cutoff_hz.or(base.sensor.cutoff_hz),
            dead,
            ..base.sensor.clone()
        },
        ..base
    };
    Ok((p, config))
}

/// The default robot walks in the 3D simulator (Figure 5.21).
///
/// The gait's cubics [4.55]-[4.61] through the leg inverse kinematics drive the pitch
/// joints (with a gravity feed-forward), and the incremental fuzzy PD tracks the lateral
/// ZMP set point of the gait phase on the roll joints (parallelogram correction).
///
/// Parameters
/// ----------
/// steps : int, optional
///     Number of steps (default 10).
/// step_length : float, optional
///     Step length in [m] (default 0.03).
/// balance : bool, optional
///     Run the balance loop (False: roll joints from the lateral geometry alone); default
///     from ``[walk]`` (on).
/// gait : dict or Gait, optional
///     Overrides of the gait parameters by name (``hip_height`` [m], ``period`` [s],
///     ``lateral_shift`` [-], ...; see ``dany.trajectory.Gait``) over ``[gait]``, or a
///     ``Gait`` (all of its parameters; ``steps`` and ``step_length``, when given,
///     override its own).
/// gu : float, optional
///     Fuzzy PD output gain Gu in [rad] per tick (given, inc = Gu / 10); default from
///     ``[walk.fuzzy_pd]`` (0.004; see ``dany config``).
/// ge : float, optional
///     Fuzzy PD error gain Ge in [1/m]; default from ``[walk.fuzzy_pd]`` (50).
/// gr : float, optional
///     Fuzzy PD rate gain Gr in [s/m]; default from ``[walk.fuzzy_pd]`` (0.5).
/// phi_limit : float, optional
///     Limit of the roll correction in [rad]; default from ``[walk]`` (0.3).
/// gravity_feedforward : float, optional
///     Gain of the gravity feed-forward in [-] (0 off, 1 full static torque / stiffness);
///     default from ``[walk]`` (1).
/// settle : float, optional
///     Time to move from the home pose to the gait's first pose in [s]; default from
///     ``[walk]`` (0.5).
/// config : str, optional
///     A settings file (TOML, see `dany.config`) whose ``[gait]``, ``[walk]``, ``[sim]``
///     and ``[sensor]`` replace the defaults; the keywords above override it.
/// memory : str
///     "per_support" (one correction per stance foot, default) or "single".
/// zmp_frame : str
///     "feet" (measured relative to the feet, default) or "world".
/// slope : float
///     Frontal-plane floor slope in [rad] (0: flat).
/// seed : int
///     Sensor-noise seed.
/// log_period : float, optional
///     Log period in [s] (default: the controller period, 0.01 s).
/// progress : callable, optional
///     Called with the fraction done in [-] about 100 times; returning False stops.
/// slope_axis : str
///     Axis of ``slope`` or ``tilt``: "x" (frontal plane, default) or "y" (sagittal).
/// tilt : float
///     Amplitude of a slowly tilting floor in [rad] (0: none): 0 -> +tilt -> -tilt -> 0,
///     starting 1 s after the settle. Exclusive with ``slope``.
/// tilt_rate : float
///     Rate of the tilting floor in [rad/s] (default 0.5 deg/s).
/// noise_std : float
///     Standard deviation of the force sensors' Gaussian noise in [N] (per 1 ms sample).
/// sensor_cutoff_hz : float, optional
///     Cut-off of the sensors' first-order low-pass in [Hz] (None: no filter).
/// dead_sensors : list of str, optional
///     Names of sensors that read 0 (e.g. ``["left_toe_out", "right_toe_out"]``).
/// raw_sensing : bool
///     Use the raw readings in the balance loop (no swing-foot gating, no dead-sensor
///     detection), for comparison.
/// push_impulse : float
///     Impulse of a horizontal push at the torso's centre of mass in [N s] (0: none).
/// push_time : float, optional
///     Start of the push in gait time in [s] (default: mid single support of ``push_step``).
/// push_step : int, optional
///     Step whose mid single support is pushed when ``push_time`` is None, in
///     [0, steps - 1] (default: step 2, or the last step of a shorter walk).
/// push_direction : str
///     "left" (+y), "right" (-y), "forward" (+x) or "backward" (-x).
/// push_duration : float
///     Duration of the push in [s] (> 0).
/// model : str or path, optional
///     Another model file of the robot (a URDF with the Dany walker's joint, foot and
///     sensor names, e.g. a changed copy of ``dany.models.path()``); default the built-in.
/// pattern : str
///     "cubic" (the chapter's quasi-static gait, default) or "preview": a dynamic walk
///     whose centre of mass is planned from the footsteps by preview control of the ZMP
///     on the cart-table model, with the planned ground force in the feed-forward, the
///     targets 40 ms ahead and foot force control from the sensors (20 steps of 0.04 m
///     at 0.08 m/s by default; ``steps`` and ``step_length`` apply, the ``gait``
///     overrides do not; the lateral fuzzy PD runs only with ``balance=True``).
/// speed : float, optional
///     Preview walk only: mean speed in [m/s] (> 0; the step time is step_length /
///     speed, in [0.2, 5] s); default 0.08.
/// direction : str
///     Preview walk only: "forward" (default), "backward", or "left" / "right"
///     (sideways steps of ``step_length``, at most 0.05 m; the robot has no hip yaw,
///     so it cannot turn).
/// law : str
///     Law of the balance loop when it is on: "fuzzy_pd" (the chapter's incremental fuzzy
///     PD with the ``[walk.fuzzy_pd]`` gains and the Gu, Ge, Gr keywords; default), "pid"
///     (the ``[balance.pid]`` gains, its output increments used as the fuzzy PD's) or "off"
///     (the loop off, as ``balance=False``).
/// imu : bool
///     Add the torso IMU term of ``[balance.imu]`` to the correction (default False).
/// recovery_step : bool
///     Adjust the step to recover from a push (the walking settings of
///     ``dany_sim::recovery``): in single support, when the capture point predicted at
///     the planned touch-down is beyond the support the planned step makes, the swing foot
///     lands where it needs to, the walk stops and the robot settles on both feet
///     (measured on ``pattern="preview"``). Default False.
///
/// Returns
/// -------
/// tuple of (dict, dict)
///     The report (steps, distance [m], planned_distance [m], lateral_drift [m],
///     planned_lateral [m], fell, fall_time [s], single_support_inside_share,
///     worst_margin [m], peak_speed_use and peak_torque_use [-] (the largest share of a
///     joint's URDF speed and effort limit, with the joint's name in peak_speed_joint and
///     peak_torque_joint), real_time_factor, recovery_step (None, or the step taken:
///     side, lift_off [s], touch_down [s], length [m] along x, lateral [m] along y), ...)
///     and the log (column name -> numpy array). ``dany.walk.walk`` returns them as a ``dany.results.WalkResult``: it
///     unpacks as this pair, and adds attribute access with units (``result.report.fell``),
///     ``plot()``, ``animate()``, ``to_pandas()`` and ``to_dict()``.
#[pyfunction]
#[pyo3(signature = (*, steps=None, step_length=None, balance=None, gait=None, gu=None, ge=None,
    gr=None, phi_limit=None, gravity_feedforward=None, settle=None, config=None, memory="per_support",
    zmp_frame="feet", slope=0.0, seed=0, log_period=None, progress=None, slope_axis="x",
    tilt=0.0, tilt_rate=0.008726646259971648, noise_std=0.0, sensor_cutoff_hz=None,
    dead_sensors=None, raw_sensing=false, push_impulse=0.0, push_time=None, push_step=None,
    push_direction="left", push_duration=0.05, model=None, pattern="cubic", speed=None,
    direction="forward", law="fuzzy_pd", imu=false, recovery_step=false))]
#[allow(clippy::too_many_arguments)]
fn walk<'py>(
    py: Python<'py>,
    steps: Option<i64>,
    step_length: Option<f64>,
    balance: Option<bool>,
    gait: Option<Bound<'py, PyAny>>,
    gu: Option<f64>,
    ge: Option<f64>,
    gr: Option<f64>,
    phi_limit: Option<f64>,
    gravity_feedforward: Option<f64>,
    settle: Option<f64>,
    config: Option<std::path::PathBuf>,
    memory: &str,
    zmp_frame: &str,
    slope: f64,
    seed: u64,
    log_period: Option<f64>,
    progress: Option<Bound<'py, PyAny>>,
    slope_axis: &str,
    tilt: f64,
    tilt_rate: f64,
    noise_std: f64,
    sensor_cutoff_hz: Option<f64>,
    dead_sensors: Option<Vec<String>>,
    raw_sensing: bool,
    push_impulse: f64,
    push_time: Option<f64>,
    push_step: Option<usize>,
    push_direction: &str,
    push_duration: f64,
    model: Option<std::path::PathBuf>,
    pattern: &str,
    speed: Option<f64>,
    direction: &str,
    law: &str,
    imu: bool,
    recovery_step: bool,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    let gait = gait_overrides(py, gait)?;
    let cubic_settings = gait.is_some() || config.is_some();
    let robot = match &model {
        Some(p) => dany_sim::Robot::from_file(p).py()?,
        None => dany_sim::Robot::dany_walker().py()?,
    };
    let dist = WalkDisturbances {
        slope_axis,
        tilt,
        tilt_rate,
        noise_std,
        sensor_cutoff_hz,
        dead_sensors: dead_sensors.unwrap_or_default(),
        raw_sensing,
    };
    let (params, config) = walk_setup(
        steps
            .map(|n| crate::errors::count("steps", n, 1))
            .transpose()?,
        step_length,
        &WalkLoop {
            config: crate::config::load(config.as_deref())?,
            law: law.to_string(),
            imu,
            ..WalkLoop::keywords(
                balance,
                [gu, ge, gr, phi_limit, gravity_feedforward, settle],
            )
        },
        gait.as_ref(),
        memory,
        zmp_frame,
        slope,
        seed,
        log_period,
        &dist,
    )?;
    let mut params = params;
    walk_pattern(
        &mut params,
        pattern,
        cubic_settings,
        (steps, step_length, speed, direction),
        balance,
    )?;
    params.recovery =
        recovery_step.then_some(dany_sim::recovery::RecoveryStepParams::DANY_WALKER_WALKING);
    let push = if push_impulse != 0.0 {
        let steps = match params.pattern {
            WalkPattern::Cubic => params.gait.steps,
            WalkPattern::Preview(g) => g.steps,
        };
        // Default: step 2, or the last one of a shorter walk; a step asked for must exist
        // (with `push_time` given the step is not used).
        let last = steps.saturating_sub(1);
        let push_step = match push_step {
            None => 2.min(last),
            Some(_) if push_time.is_some() => 0,
            Some(k) if k > last => {
                return Err(DanyError::new_err(format!(
                    "push_step = {k}: accepted [0, {last}] (a step of the walk)"
                )));
            }
            Some(k) => k,
        };
        walk_push(
            &params,
            push_impulse,
            push_time,
            push_step,
            push_direction,
            push_duration,
        )?
    } else {
        None
    };
    let mut progress = PyProgress::new(progress);
    let result = py.detach(|| {
        let mut cb = |f: f64| progress.report(f);
        dany_sim::walk::walk_robot_pushed(robot, config, &params, push.as_ref(), Some(&mut cb))
    });
    progress.finish()?;
    let (report, sim) = result.py()?;
    let d = walk_report_dict(py, &report, &sim.joint_names())?;
    d.set_item("balance", params.balance != BalanceLaw::Off)?;
    d.set_item("law", params.balance.name())?;
    d.set_item("imu", params.imu != ImuFeedback::OFF)?;
    match params.pattern {
        WalkPattern::Cubic => {
            d.set_item("pattern", "cubic")?;
            d.set_item("step_length", params.gait.step_length)?;
            d.set_item("period", params.gait.period)?;
        }
        WalkPattern::Preview(g) => {
            d.set_item("pattern", "preview")?;
            d.set_item("step_length", g.step_length)?;
            d.set_item("lateral_step", g.lateral_step)?;
            d.set_item("period", g.step_time)?;
            // The steps' speed: |L| / T, or sideways |lateral step| / 2T (only every
            // other step moves the feet out).
            let speed = g.step_length.abs().max(0.5 * g.lateral_step.abs()) / g.step_time;
            d.set_item("speed", speed)?;
        }
    }
    d.set_item("push_impulse", push.map_or(0.0, |p| p.impulse))?;
    d.set_item("push_time", push.map(|p| p.at))?;
    d.set_item(
        "recovery_step",
        crate::balance::step_dict(py, report.recovery_step.as_ref())?,
    )?;
    Ok((d, log_dict(py, sim.log())?))
}

/// The walking pattern `pattern` ("cubic" or "preview") on `p`: the preview walk's
/// steps, step length, speed and direction (`cubic_settings`: a gait or settings file was
/// given, which only the cubic gait takes), or a check that the cubic gait was given none
/// of them.
fn walk_pattern(
    p: &mut WalkParams,
    pattern: &str,
    cubic_settings: bool,
    (steps, step_length, speed, direction): (Option<i64>, Option<f64>, Option<f64>, &str),
    balance: Option<bool>,
) -> PyResult<()> {
    match pattern {
        "cubic" if speed.is_some() || direction != "forward" => Err(DanyError::new_err(
            "speed and direction are the preview walk's: give pattern=\"preview\"",
        )),
        "cubic" => Ok(()),
        "preview" if cubic_settings => Err(DanyError::new_err(
            "gait and config set the cubic gait: the preview walk takes steps, step_length, \
             speed and direction",
        )),
        "preview" => preview_walk(p, steps, step_length, speed, direction, balance),
        other => Err(DanyError::new_err(format!(
            "pattern = {other:?}: accepted \"cubic\" (the chapter's gait) or \"preview\" (the \
             dynamic walk planned from the ZMP)"
        ))),
    }
}

/// Turns `p` into the preview walk of the Dany walker: `steps` (default 20), `step_length`
/// \[m\] (default 0.04; its size only, `direction` gives the sign or the side), `speed`
/// \[m/s\] (default 0.08: T = L / v), the balance loop only if asked for.
fn preview_walk(
    p: &mut WalkParams,
    steps: Option<i64>,
    step_length: Option<f64>,
    speed: Option<f64>,
    direction: &str,
    balance: Option<bool>,
) -> PyResult<()> {
    let base = WalkParams::DANY_WALKER_PREVIEW;
    let WalkPattern::Preview(mut g) = base.pattern else {
        unreachable!("the preview default is a preview walk")
    };
    if let Some(n) = steps {
        g.steps = crate::errors::count("steps", n, 1)?;
    }
    if let Some(l) = step_length {
        if l.is_nan() || l <= 0.0 || l > 0.1 {
            return Err(DanyError::new_err(format!(
                "step_length = {l} m is out of range: accepted (0, 0.1] m (the direction gives the sign)"
            )));
        }
        g.step_length = l;
    }
    if let Some(v) = speed
        && (v.is_nan() || v <= 0.0)
    {
        return Err(DanyError::new_err(format!(
            "speed = {v} m/s is out of range: accepted > 0 m/s (the direction gives the sign)"
        )));
    }
    // The default walk's speed (8 cm/s) at any step length: T = L / v.
    g = g
        .at_speed(speed.unwrap_or(PreviewGaitParams::DANY_WALKER.speed()))
        .py()?;
    match direction {
        "forward" => {}
        "backward" => g.step_length = -g.step_length,
        "left" | "right" => {
            if g.step_length > 0.05 {
                return Err(DanyError::new_err(format!(
                    "step_length = {} m is out of range for a sideways walk: accepted (0, 0.05] m",
                    g.step_length
                )));
            }
            let left = direction == "left";
            g.lateral_step = if left { 1.0 } else { -1.0 } * g.step_length;
            g.first_stance = if left { Side::Right } else { Side::Left };
            g.step_length = 0.0;
        }
        other => {
            return Err(DanyError::new_err(format!(
                "direction = {other:?}: accepted \"forward\", \"backward\", \"left\" or \"right\""
            )));
        }
    }
    p.pattern = WalkPattern::Preview(g);
    p.target_lead = base.target_lead;
    p.force_control = base.force_control;
    p.planned_ground_force = base.planned_ground_force;
    if balance != Some(true) {
        p.balance = BalanceLaw::Off;
    }
    Ok(())
}

/// Chooses the gait in the loop (section 5.6, step 3).
///
/// Every candidate is walked in simulation; among those that do not fall, the one with
/// the largest worst-case margin of the true ZMP in single support is kept.
///
/// Parameters
/// ----------
/// candidates : list of dict
///     Overrides of period [s], t_s [s], t_p [s], t1 [s], t_m [s], z_fm [m],
///     v_xhs [m/s], v_xhe [m/s], step_length [m].
/// steps : int, optional
///     Number of steps of each trial walk (default 10).
/// step_length : float, optional
///     Base step length in [m].
/// balance : bool, optional
///     Run the balance loop; default from ``[walk]``.
/// gait : dict or Gait, optional
///     Overrides of the base gait parameters by name, or a ``Gait``.
/// gu : float, optional
///     Fuzzy PD output gain Gu in [rad] per tick; default from ``[walk.fuzzy_pd]``.
/// ge : float, optional
///     Fuzzy PD error gain Ge in [1/m]; default from ``[walk.fuzzy_pd]``.
/// gr : float, optional
///     Fuzzy PD rate gain Gr in [s/m]; default from ``[walk.fuzzy_pd]``.
/// phi_limit : float, optional
///     Limit of the roll correction in [rad]; default from ``[walk]``.
/// gravity_feedforward : float, optional
///     Gain of the gravity feed-forward in [-]; default from ``[walk]``.
/// settle : float, optional
///     Settle time before each walk in [s]; default from ``[walk]``.
/// config : str, optional
///     A settings file (TOML, see `dany.config`) replacing the defaults.
/// memory : str
///     "per_support" or "single".
/// zmp_frame : str
///     "feet" or "world".
/// slope : float
///     Frontal-plane floor slope in [rad].
/// seed : int
///     Sensor-noise seed.
///
/// Returns
/// -------
/// dict
///     ``chosen`` (index or None) and ``results``: per candidate its ``index``,
///     ``candidate``, ``report`` (as from :func:`walk`, None if invalid) and
///     ``rejected`` (why, None for the chosen one); ``dany.walk.walk_choose`` returns it
///     as a ``dany.results.WalkChoice`` (``.best``, the reports as ``WalkReport``).
#[pyfunction]
#[pyo3(signature = (candidates, *, steps=None, step_length=None, balance=None, gait=None,
    gu=None, ge=None, gr=None, phi_limit=None, gravity_feedforward=None, settle=None, config=None,
    memory="per_support", zmp_frame="feet", slope=0.0, seed=0))]
fn walk_choose<'py>(
    py: Python<'py>,
    candidates: &Bound<'py, PyList>,
    steps: Option<i64>,
    step_length: Option<f64>,
    balance: Option<bool>,
    gait: Option<Bound<'py, PyAny>>,
    gu: Option<f64>,
    ge: Option<f64>,
    gr: Option<f64>,
    phi_limit: Option<f64>,
    gravity_feedforward: Option<f64>,
    settle: Option<f64>,
    config: Option<std::path::PathBuf>,
    memory: &str,
    zmp_frame: &str,
    slope: f64,
    seed: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let gait = gait_overrides(py, gait)?;
    let (params, config) = walk_setup(
        steps
            .map(|n| crate::errors::count("steps", n, 1))
            .transpose()?,
        step_length,
        &WalkLoop {
            config: crate::config::load(config.as_deref())?,
            ..WalkLoop::keywords(
                balance,
                [gu, ge, gr, phi_limit, gravity_feedforward, settle],
            )
        },
        gait.as_ref(),
        memory,
        zmp_frame,
        slope,
        seed,
        None,
        &WalkDisturbances::default(),
    )?;
    let mut cands = Vec::with_capacity(candidates.len());
    for c in candidates.iter() {
        cands.push(walk_candidate(c.cast::<PyDict>()?)?);
    }
    let choice = py.detach(|| choose_walk(&config, &params, &cands)).py()?;
    let out = PyDict::new(py);
    out.set_item("chosen", choice.chosen)?;
    let results = PyList::empty(py);
    for r in &choice.results {
        let d = PyDict::new(py);
        d.set_item("index", r.index)?;
        d.set_item("candidate", walk_candidate_dict(py, &r.candidate)?)?;
        match &r.report {
            Some(rep) => {
                d.set_item("report", walk_report_dict(py, rep, &dany_sim::JOINT_NAMES)?)?
            }
            None => d.set_item("report", py.None())?,
        }
        d.set_item("rejected", r.rejected.clone())?;
        results.append(d)?;
    }
    out.set_item("results", results)?;
    Ok(out)
}

/// The largest push below which every push is survived while walking: the first fall of
/// a scan of the impulse every 0.02 N s from ``low``, bisected to ``tol``.
///
/// Survival is not always monotone in the impulse: pushed inward, the chapter's gait with
/// its balance loop falls at 0.18-0.24 N s, survives 0.26-0.28 N s and falls again at
/// 0.30-0.34 N s; this search returns 0.16 N s where a plain bisection returned the upper
/// edge of the last island (0.43 N s). A fall narrower than the scan step can be missed.
///
/// Parameters
/// ----------
/// steps : int
///     Steps of each trial walk.
/// balance : bool, optional
///     Run the balance loop (default: on for the cubic gait, off for the preview walk).
/// push_step : int
///     Step whose mid single support is pushed (when ``push_time`` is None).
/// push_time : float, optional
///     Start of the push in gait time in [s].
/// push_direction : str
///     "left", "right", "forward" or "backward".
/// push_duration : float
///     Duration of the push in [s].
/// low : float
///     Lower bound of the impulse in [N s].
/// high : float
///     Upper bound of the impulse in [N s].
/// tol : float
///     Tolerance of the bisection in [N s].
/// noise_std : float
///     Sensor noise in [N].
/// dead_sensors : list of str, optional
///     Names of dead sensors.
/// slope : float
///     Floor slope in [rad].
/// slope_axis : str
///     "x" or "y".
/// seed : int
///     Sensor-noise seed.
/// pattern : str
///     "cubic" (the chapter's gait, default) or "preview" (the dynamic walk; its lateral
///     fuzzy PD runs only with ``balance=True``, which defaults to off for it).
/// speed : float, optional
///     Preview walk only: mean speed in [m/s] (default 0.08).
/// law : str
///     Law of the balance loop: "fuzzy_pd" (default), "pid" or "off" (see `walk`).
/// imu : bool
///     Add the torso IMU term of ``[balance.imu]`` (default False).
/// config : str, optional
///     A settings file (TOML, see `dany.config`) whose sections replace the defaults
///     (e.g. tuned ``[balance.pid]`` and ``[balance.imu]`` gains).
/// gu : float, optional
///     Output gain of the walk's fuzzy PD in [rad] (its ramp inc = Gu / 10); default from
///     ``[walk.fuzzy_pd]``.
/// ge : float, optional
///     Error gain of the walk's fuzzy PD in [1/m]; default from ``[walk.fuzzy_pd]``.
/// gr : float, optional
///     Rate gain of the walk's fuzzy PD in [s/m]; default from ``[walk.fuzzy_pd]``.
/// recovery_step : bool
///     Adjust the step to recover (``dany_sim::recovery``, the walking settings): in single
///     support, when the capture point predicted at the planned touch-down is beyond the
///     support the planned step makes, the swing foot lands where it needs to, the walk
///     stops and the robot settles on both feet. Default False.
///
/// Returns
/// -------
/// dict
///     ``survived`` and ``fell`` [N s], ``survived_delta_v`` and ``fell_delta_v`` (the
///     impulses over the robot's mass, the velocity the push gives it) [m/s],
///     ``survived_low``, ``fell_high``, ``runs``, ``push_time`` [s], ``balance``,
///     ``pattern``, ``recovery_step``; ``dany.walk.walk_push_limit`` returns it as a
///     ``dany.results.WalkPushLimit`` (attribute access).
#[pyfunction]
#[pyo3(signature = (*, steps=5, balance=None, push_step=2, push_time=None, push_direction="left",
    push_duration=0.05, low=0.0, high=1.5, tol=0.01, noise_std=0.0, dead_sensors=None,
    slope=0.0, slope_axis="x", seed=0, pattern="cubic", speed=None, law="fuzzy_pd", imu=false,
    config=None, gu=None, ge=None, gr=None, recovery_step=false))]
#[allow(clippy::too_many_arguments)]
fn walk_push_limit<'py>(
    py: Python<'py>,
    steps: usize,
    balance: Option<bool>,
    push_step: usize,
    push_time: Option<f64>,
    push_direction: &str,
    push_duration: f64,
    low: f64,
    high: f64,
    tol: f64,
    noise_std: f64,
    dead_sensors: Option<Vec<String>>,
    slope: f64,
    slope_axis: &str,
    seed: u64,
    pattern: &str,
    speed: Option<f64>,
    law: &str,
    imu: bool,
    config: Option<std::path::PathBuf>,
    gu: Option<f64>,
    ge: Option<f64>,
    gr: Option<f64>,
    recovery_step: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let dist = WalkDisturbances {
        slope_axis,
        noise_std,
        dead_sensors: dead_sensors.unwrap_or_default(),
        ..WalkDisturbances::default()
    };
    let (mut params, config) = walk_setup(
        Some(steps),
        None,
        &WalkLoop {
            config: crate::config::load(config.as_deref())?,
            law: law.to_string(),
            imu,
            ..WalkLoop::keywords(
                Some(balance.unwrap_or(pattern != "preview")),
                [gu, ge, gr, None, None, None],
            )
        },
        None,
        "per_support",
        "feet",
        slope,
        seed,
        None,
        &dist,
    )?;
    walk_pattern(
        &mut params,
        pattern,
        false,
        (Some(steps as i64), None, speed, "forward"),
        balance,
    )?;
    params.recovery =
        recovery_step.then_some(dany_sim::recovery::RecoveryStepParams::DANY_WALKER_WALKING);
    let direction = PushDirection::named(push_direction).py()?;
    let mut push = WalkPush::at_mid_single_support(0.0, direction, push_step, &params).py()?;
    push.duration = push_duration;
    if let Some(t) = push_time {
        push.at = t;
    }
    let mass = dany_sim::Robot::dany_walker().py()?.total_mass();
    let lim = py
        .detach(|| largest_walk_push(&config, &params, &push, (low, high, tol)))
        .py()?;
    let d = PyDict::new(py);
    d.set_item("survived", lim.survived)?;
    d.set_item("fell", lim.fell)?;
    d.set_item("survived_low", lim.survived_low)?;
    d.set_item("fell_high", lim.fell_high)?;
    d.set_item("runs", lim.runs)?;
    d.set_item("survived_delta_v", lim.survived / mass)?;
    d.set_item("fell_delta_v", lim.fell / mass)?;
    d.set_item("push_time", push.at)?;
    d.set_item("balance", params.balance != BalanceLaw::Off)?;
    d.set_item("law", params.balance.name())?;
    d.set_item("imu", params.imu != ImuFeedback::OFF)?;
    d.set_item("recovery_step", recovery_step)?;
    d.set_item("pattern", pattern)?;
    Ok(d)
}

/// What a gait asks of the default robot's ten leg joints, every `dt`.
///
/// Parameters
/// ----------
/// gait : Gait
///     The walk.
/// dt : float
///     Sampling period in [s], > 0.
///
/// Returns
/// -------
/// dict
///     ``t`` (T,) [s]; ``names`` (10 joints, left leg then right: hip roll, hip pitch,
///     knee, ankle pitch, ankle roll); ``angles`` (T, 10) [rad] through the leg inverse
///     kinematics (NaN where out of reach), ``velocities`` (T, 10) [rad/s] (central
///     differences), ``torques`` (T, 10) [N m] (static, under gravity), ``reachable`` (T,);
///     the URDF limits ``lower``, ``upper`` [rad], ``effort`` [N m], ``velocity_limit``
///     [rad/s].
#[pyfunction]
#[pyo3(signature = (gait, dt=0.005))]
fn gait_joint_demand<'py>(
    py: Python<'py>,
    gait: &crate::trajectory::PyGait,
    dt: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let params = WalkParams {
        gait: *gait.inner.params(),
        ..WalkParams::DANY_WALKER
    };
    let sim = dany_sim::Simulation::dany_walker(SimConfig::default()).py()?;
    let d = dany_sim::walk::joint_demand(&params, &sim, dt).py()?;
    let n = d.t.len();
    let flat = |rows: &[[f64; 10]]| rows.iter().flatten().copied().collect::<Vec<f64>>();
    let out = PyDict::new(py);
    out.set_item("t", crate::arrays::to_numpy(py, d.t.clone(), &[n])?)?;
    out.set_item("names", d.names.clone())?;
    out.set_item(
        "angles",
        crate::arrays::to_numpy(py, flat(&d.angles), &[n, 10])?,
    )?;
    out.set_item(
        "velocities",
        crate::arrays::to_numpy(py, flat(&d.velocities), &[n, 10])?,
    )?;
    out.set_item(
        "torques",
        crate::arrays::to_numpy(py, flat(&d.torques), &[n, 10])?,
    )?;
    out.set_item(
        "reachable",
        numpy::PyArray1::from_vec(py, d.reachable.clone()),
    )?;
    out.set_item("lower", d.lower.to_vec())?;
    out.set_item("upper", d.upper.to_vec())?;
    out.set_item("effort", d.effort.to_vec())?;
    out.set_item("velocity_limit", d.velocity_limit.to_vec())?;
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(gait_joint_demand, m)?)?;
    m.add_function(wrap_pyfunction!(walk, m)?)?;
    m.add_function(wrap_pyfunction!(walk_push_limit, m)?)?;
    m.add_function(wrap_pyfunction!(walk_choose, m)?)?;
    Ok(())
}
