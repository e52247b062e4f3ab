//! Bindings of `dany-robot`: the robot file, `check`, the hardware loop, the replay of a
//! log and the virtual robot. Conversion only.

use std::path::{Path, PathBuf};

use dany_robot::RobotFile;
use dany_robot::hardware::{Job, RunOptions, StopReason};
use dany_robot::virtual_robot::{VirtualOptions, VirtualRobot, VirtualStatus};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::DanyError;

fn robot_err(e: dany_robot::Error) -> PyErr {
    DanyError::new_err(e.to_string())
}

/// The robot file at `path`, checked.
fn load(path: &Path) -> PyResult<RobotFile> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| DanyError::new_err(format!("{}: {e}", path.display())))?;
    RobotFile::from_toml(&text, &path.display().to_string()).map_err(robot_err)
}

/// The default robot file as TOML on these ports; with ``path``, that file (checked),
/// with new servo ``offsets`` [rad] or sensor ``calibration`` if given. See ``dany.robot``.
#[pyfunction]
#[pyo3(signature = (path=None, bus_port="/dev/ttyUSB0", sensor_port="/dev/ttyACM0", offsets=None, calibration=None))]
fn robot_file_toml(
    path: Option<PathBuf>,
    bus_port: &str,
    sensor_port: &str,
    offsets: Option<Vec<f64>>,
    calibration: Option<Vec<std::collections::HashMap<String, f64>>>,
) -> PyResult<String> {
    let Some(p) = path else {
        return Ok(RobotFile::dany_walker(bus_port, sensor_port).to_toml());
    };
    let mut file = load(&p)?;
    if let Some(o) = offsets {
        if o.len() != file.joint.len() {
            return Err(DanyError::new_err(format!(
                "offsets: {} values given, accepted {} (one per joint)",
                o.len(),
                file.joint.len()
            )));
        }
        for (j, v) in file.joint.iter_mut().zip(o) {
            j.offset = v;
        }
    }
    if let Some(c) = calibration {
        if c.len() != file.sensors.calibration.len() {
            return Err(DanyError::new_err(format!(
                "calibration: {} entries given, accepted {} (one per board channel)",
                c.len(),
                file.sensors.calibration.len()
            )));
        }
        for (slot, m) in file.sensors.calibration.iter_mut().zip(c) {
            let get = |k: &str| {
                m.get(k)
                    .copied()
                    .ok_or_else(|| DanyError::new_err(format!("calibration: `{k}` missing")))
            };
            *slot = dany_robot::board::Calibration {
                zero: get("zero")?,
                gain: get("gain")?,
                quadratic: m.get("quadratic").copied().unwrap_or(0.0),
            };
        }
    }
    file.validate(&p.display().to_string()).map_err(robot_err)?;
    Ok(file.to_toml())
}

/// Pings every servo and reads the sensor board. See ``dany.robot.check``.
#[pyfunction]
fn robot_check<'py>(py: Python<'py>, robot: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let file = load(&robot)?;
    let r = py
        .detach(|| dany_robot::bus::check(&file))
        .map_err(robot_err)?;
    let d = PyDict::new(py);
    let servos = pyo3::types::PyList::empty(py);
    for s in &r.servos {
        let e = PyDict::new(py);
        e.set_item("id", s.id)?;
        e.set_item("joint", &s.joint)?;
        match &s.info {
            Ok(i) => {
                e.set_item("model", i.model)?;
                e.set_item("position_rad", i.position)?;
                e.set_item("temperature_c", i.temperature)?;
                e.set_item("voltage_v", i.voltage)?;
                e.set_item("error", py.None())?;
            }
            Err(m) => e.set_item("error", m)?,
        }
        servos.append(e)?;
    }
    d.set_item("servos", servos)?;
    let s = PyDict::new(py);
    match &r.sensors {
        Ok((forces, f)) => {
            s.set_item("forces_n", forces.clone())?;
            s.set_item("codes", f.codes.to_vec())?;
            s.set_item("seq", f.seq)?;
            s.set_item("imu", f.has_imu())?;
            s.set_item("roll_rad", f.roll as f64)?;
            s.set_item("pitch_rad", f.pitch as f64)?;
            s.set_item("error", py.None())?;
        }
        Err(m) => s.set_item("error", m)?,
    }
    d.set_item("sensors", s)?;
    d.set_item("ok", r.ok())?;
    Ok(d)
}

fn reason_name(r: &StopReason) -> &'static str {
    match r {
        StopReason::Done => "done",
        StopReason::Interrupted => "interrupted",
        StopReason::Fall { .. } => "fall",
        StopReason::ZmpAtEdge { .. } => "zmp_edge",
        StopReason::Servo(_) => "servo",
        StopReason::SensorsSilent { .. } => "sensors_silent",
        StopReason::SensorPort(_) => "sensor_port",
        StopReason::Controller(_) => "controller",
    }
}

/// Runs a job on the robot of a robot file. See ``dany.robot.run``.
#[pyfunction]
#[pyo3(signature = (robot, job="balance", duration=None, settings=None, status=None))]
fn robot_run<'py>(
    py: Python<'py>,
    robot: PathBuf,
    job: &str,
    duration: Option<f64>,
    settings: Option<PathBuf>,
    status: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let file = load(&robot)?;
    let options = RunOptions {
        job: Job::named(job).map_err(robot_err)?,
        duration,
        config: crate::config::load(settings.as_deref())?,
    };
    let callable = status.map(Bound::unbind);
    let mut error: Option<PyErr> = None;
    let report = py.detach(|| {
        dany_robot::hardware::run(&file, &options, &mut |s| {
            Python::attach(|py| {
                if let Err(e) = py.check_signals() {
                    error = Some(e);
                    return false;
                }
                let Some(c) = &callable else { return true };
                let zmp = s.zmp.map(|z| z[1]);
                match c.bind(py).call1((s.tick, s.time, s.jitter, zmp, s.margin)) {
                    Ok(r) => !r.extract::<bool>().is_ok_and(|b| !b),
                    Err(e) => {
                        error = Some(e);
                        false
                    }
                }
            })
        })
    });
    let r = report.map_err(robot_err)?;
    let d = PyDict::new(py);
    d.set_item("reason", reason_name(&r.reason))?;
    d.set_item("message", r.reason.to_string())?;
    d.set_item("ticks", r.ticks)?;
    d.set_item("jitter_median_s", r.jitter.median)?;
    d.set_item("jitter_p95_s", r.jitter.p95)?;
    d.set_item("jitter_p99_s", r.jitter.p99)?;
    d.set_item("jitter_max_s", r.jitter.max)?;
    d.set_item("within_1ms", r.jitter.within_1ms)?;
    d.set_item("io_median_s", r.io_median)?;
    d.set_item("compute_median_s", r.compute_median)?;
    d.set_item("missed_frames", r.missed_frames)?;
    d.set_item("missed_reads", r.missed_reads)?;
    let fe = r.frame_errors;
    d.set_item(
        "frame_errors",
        (fe.crc, fe.version, fe.out_of_order, fe.skipped_bytes),
    )?;
    d.set_item("torque_released", r.torque_released)?;
    d.set_item("bus_bytes_per_tick", r.bus_bytes_per_tick)?;
    d.set_item("sensor_min_n", r.sensor_min.clone())?;
    d.set_item("drift_warnings", r.drift_warnings.clone())?;
    d.set_item("log", crate::sim::log_dict(py, &r.log)?)?;
    // An exception of the status callable (KeyboardInterrupt included) was a stop: the
    // run is over and the torque handled; the exception goes on after the report is kept.
    if let Some(e) = error
        && !e.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py)
    {
        return Err(e);
    }
    Ok(d)
}

/// Replays a robot log's inputs through the job's controller. See ``dany.robot.replay``.
#[pyfunction]
#[pyo3(signature = (log, robot, job="balance", settings=None))]
fn robot_replay<'py>(
    py: Python<'py>,
    log: &Bound<'py, PyDict>,
    robot: PathBuf,
    job: &str,
    settings: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let file = load(&robot)?;
    let config = crate::config::load(settings.as_deref())?;
    let mut names = Vec::new();
    let mut columns = Vec::new();
    for (k, v) in log.iter() {
        let name: String = k.extract()?;
        let a = crate::arrays::as_f64_array(&v)?;
        names.push(name);
        columns.push(a.as_array().iter().copied().collect::<Vec<f64>>());
    }
    let log = dany_sim::Log::from_columns(names, columns).map_err(crate::errors::sim_err)?;
    let job = Job::named(job).map_err(robot_err)?;
    let out = py
        .detach(|| dany_robot::hardware::replay(&log, job, &config, &file))
        .map_err(robot_err)?;
    let d = PyDict::new(py);
    for (j, col) in dany_sim::JOINT_NAMES.iter().zip(&out) {
        d.set_item(format!("target/{j}"), numpy::PyArray1::from_slice(py, col))?;
    }
    Ok(d)
}

/// The mean ADC codes [-] (board channel order) of ``frames`` frames of the sensor board
/// alone (the servo bus is not opened).
#[pyfunction]
#[pyo3(signature = (robot, frames=50))]
fn robot_sensor_codes(py: Python<'_>, robot: PathBuf, frames: u32) -> PyResult<Vec<f64>> {
    let file = load(&robot)?;
    if frames == 0 {
        return Err(DanyError::new_err("frames = 0: accepted an integer >= 1"));
    }
    py.detach(|| {
        let mut board = dany_robot::bus::SensorBoard::open(&file)?;
        let mut sum = [0.0; dany_robot::board::CHANNELS];
        for _ in 0..frames {
            let f = board.poll()?.ok_or_else(|| {
                dany_robot::Error::port(&file.sensors.port, "the sensor board does not answer")
            })?;
            for (s, &c) in sum.iter_mut().zip(&f.codes) {
                *s += c as f64;
            }
        }
        Ok(sum.iter().map(|s| s / frames as f64).collect())
    })
    .map_err(robot_err)
}

/// One sensor-board frame (40 bytes): sequence number, six ADC codes, flags, and the
/// IMU (roll, pitch [rad], gyro x, y, z [rad/s]) or None. See ``docs/hardware.md``.
#[pyfunction]
#[pyo3(signature = (seq, codes, flags=0, imu=None))]
fn board_frame<'py>(
    py: Python<'py>,
    seq: u16,
    codes: [u16; 6],
    flags: u8,
    imu: Option<[f32; 5]>,
) -> Bound<'py, pyo3::types::PyBytes> {
    let mut f = dany_robot::board::SensorFrame {
        seq,
        flags,
        codes,
        ..Default::default()
    };
    match imu {
        Some(i) => {
            f.flags |= dany_robot::board::FLAG_IMU;
            (f.roll, f.pitch, f.gyro) = (i[0], i[1], [i[2], i[3], i[4]]);
        }
        None => f.flags &= !dany_robot::board::FLAG_IMU,
    }
    pyo3::types::PyBytes::new(py, &f.encode())
}

/// The host's 6-byte request for one sensor frame.
#[pyfunction]
fn board_request(py: Python<'_>) -> Bound<'_, pyo3::types::PyBytes> {
    pyo3::types::PyBytes::new(py, &dany_robot::board::REQUEST)
}

/// The default robot simulated in real time behind two pseudo-terminals: the servo end
/// of the Dynamixel protocol 2.0 bus and the sensor board, wired as the robot file says.
///
/// The simulation starts when a servo's torque is switched on. Use as a context manager,
/// or call :meth:`stop`.
///
/// Parameters
/// ----------
/// robot : str or path
///     The robot file (servo ids, directions, offsets, the sensor order and calibration).
/// floor : str
///     ``"flat"``, ``"slope"`` (fixed, ``angle``) or ``"tilt"`` (the tilting floor: to
///     +angle, hold, to -angle, hold, back to 0).
/// angle : float
///     Slope or largest tilt in [rad].
/// axis : str
///     Tilt axis, ``"x"`` (frontal plane) or ``"y"``.
/// ramp : float
///     Tilt ramp time in [s].
/// hold : float
///     Tilt hold time in [s].
/// settle : float
///     Time before the floor moves in [s].
/// noise_n : float
///     Sensor noise standard deviation in [N] (0: the settings file's).
/// seed : int
///     Noise seed.
/// unplug_board_at : float, optional
///     Simulated time in [s] from which the sensor board stops answering.
/// corrupt_board_every : int, optional
///     Every n-th sensor frame [-] is sent with one byte flipped (a noisy line).
/// settings : str or path, optional
///     A settings TOML whose ``[sim]`` and ``[sensor]`` replace the defaults.
#[pyclass(name = "VirtualRobot", module = "dany._dany")]
struct PyVirtualRobot {
    inner: Option<VirtualRobot>,
    last: VirtualStatus,
}

fn status_dict<'py>(py: Python<'py>, s: &VirtualStatus) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("time_s", s.time)?;
    d.set_item("torque", s.torque.clone())?;
    d.set_item("fallen", s.fallen)?;
    d.set_item("base_m", s.base.to_vec())?;
    d.set_item("served", s.served)?;
    d.set_item("refused", s.refused)?;
    let p = s.parse_errors;
    d.set_item("parse_errors", (p.crc, p.length, p.skipped_bytes))?;
    d.set_item("frames", s.frames)?;
    d.set_item("late_steps", s.late_steps)?;
    d.set_item("error", s.error.clone())?;
    Ok(d)
}

#[pymethods]
impl PyVirtualRobot {
    #[new]
    #[pyo3(signature = (robot, floor="flat", angle=0.0, axis="x", ramp=1.0, hold=1.0, settle=0.5, noise_n=0.0, seed=0, unplug_board_at=None, corrupt_board_every=None, settings=None))]
    fn new(
        robot: PathBuf,
        floor: &str,
        angle: f64,
        axis: &str,
        ramp: f64,
        hold: f64,
        settle: f64,
        noise_n: f64,
        seed: u64,
        unplug_board_at: Option<f64>,
        corrupt_board_every: Option<u32>,
        settings: Option<PathBuf>,
    ) -> PyResult<Self> {
        use crate::errors::IntoPy;
        let file = load(&robot)?;
        let config = crate::config::load(settings.as_deref())?;
        let axis = match axis {
            "x" => dany_sim::TiltAxis::X,
            "y" => dany_sim::TiltAxis::Y,
            other => {
                return Err(DanyError::new_err(format!(
                    "axis = `{other}` is unknown; known: x, y"
                )));
            }
        };
        let floor = match floor {
            "flat" => dany_sim::Floor::Flat,
            "slope" => dany_sim::Floor::Slope { axis, angle },
            "tilt" => {
                let s = dany_sim::balance::TiltScenario {
                    angle,
                    ramp,
                    hold,
                    settle,
                };
                s.validate().py()?;
                let (times, angles) = s.profile();
                dany_sim::Floor::Tilt {
                    axis,
                    times,
                    angles,
                }
            }
            other => {
                return Err(DanyError::new_err(format!(
                    "floor = `{other}` is unknown; known: flat, slope, tilt"
                )));
            }
        };
        dany_core::error::non_negative("noise_n", noise_n).py()?;
        if let Some(t) = unplug_board_at {
            dany_core::error::non_negative("unplug_board_at", t).py()?;
        }
        let base = config.sim_config().py()?;
        let sim = dany_sim::SimConfig {
            floor,
            seed,
            sensor: dany_sim::SensorModel {
                noise_std: if noise_n != 0.0 {
                    noise_n
                } else {
                    base.sensor.noise_std
                },
                ..base.sensor.clone()
            },
            ..base
        };
        let inner = VirtualRobot::start(
            &file,
            VirtualOptions {
                sim,
                unplug_board_at,
                corrupt_board_every,
            },
        )
        .map_err(robot_err)?;
        Ok(Self {
            inner: Some(inner),
            last: VirtualStatus::default(),
        })
    }

    /// The servo bus's device path.
    #[getter]
    fn servo_port(&self) -> PyResult<String> {
        self.running().map(|v| v.servo_port().to_string())
    }

    /// The sensor board's device path.
    #[getter]
    fn sensor_port(&self) -> PyResult<String> {
        self.running().map(|v| v.sensor_port().to_string())
    }

    /// The status: time_s, torque (per servo), fallen, base_m, served, refused, parse_errors,
    /// frames, late_steps, error.
    fn status<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        match &self.inner {
            Some(v) => status_dict(py, &v.status()),
            None => status_dict(py, &self.last),
        }
    }

    /// Stops the simulation and returns the final status (idempotent).
    fn stop<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        if let Some(v) = self.inner.take() {
            self.last = py.detach(|| v.stop());
        }
        status_dict(py, &self.last)
    }

    fn __enter__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    fn __exit__<'py>(
        &mut self,
        py: Python<'py>,
        _t: Option<Bound<'py, PyAny>>,
        _v: Option<Bound<'py, PyAny>>,
        _tb: Option<Bound<'py, PyAny>>,
    ) -> PyResult<bool> {
        self.stop(py)?;
        Ok(false)
    }
}

impl PyVirtualRobot {
    fn running(&self) -> PyResult<&VirtualRobot> {
        self.inner
            .as_ref()
            .ok_or_else(|| DanyError::new_err("the virtual robot is stopped"))
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(robot_file_toml, m)?)?;
    m.add_function(wrap_pyfunction!(robot_check, m)?)?;
    m.add_function(wrap_pyfunction!(robot_run, m)?)?;
    m.add_function(wrap_pyfunction!(robot_replay, m)?)?;
    m.add_function(wrap_pyfunction!(board_frame, m)?)?;
    m.add_function(wrap_pyfunction!(robot_sensor_codes, m)?)?;
    m.add_function(wrap_pyfunction!(board_request, m)?)?;
    m.add_class::<PyVirtualRobot>()?;
    Ok(())
}
