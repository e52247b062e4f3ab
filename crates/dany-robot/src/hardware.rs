//! The hardware loop: the simulator's controllers against the servo bus and the sensor
//! board, at the robot file's period; its stop conditions, its log, and the offline replay
//! of a log.
//!
//! Each tick (period T, deadline k·T after the start): read every servo's velocity and
//! position (one sync read) and one sensor frame; build the same [`ControlInput`] as the
//! simulator (each foot's centre of pressure \[4.9\], the lateral total \[4.10\], the
//! combined ZMP in the feet's home frame, the IMU); let the controller write the joint
//! targets (checked finite, clamped to the joint limits); write them as goal positions
//! (one sync write); log the row; check the stop conditions. The controller's time is the
//! nominal k·T, so that a replay of the log reproduces it bit for bit.

use std::time::{Duration, Instant};

use dany_sim::config::Config;
use dany_sim::controller::{ControlInput, Controller, Imu};
use dany_sim::sensing::{MIN_FORCE, centre_of_pressure, foot_cops, lateral_total, support_margin};
use dany_sim::{Log, Simulation};

use crate::board::CHANNELS;
use crate::bus::{SensorBoard, ServoBus};
use crate::error::{Error, Result};
use crate::file::{OnStop, RobotFile};

/// What the loop runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Job {
    /// Hold the home pose.
    Hold,
    /// The tilting-floor balance loop: the tuned fuzzy PD with the IMU term (`[balance]`).
    Balance,
    /// The chapter's walk (`[gait]`, `[walk]`).
    Walk,
}

impl Job {
    /// The job of a name: "hold", "balance", "walk".
    pub fn named(name: &str) -> Result<Self> {
        match name {
            "hold" => Ok(Self::Hold),
            "balance" => Ok(Self::Balance),
            "walk" => Ok(Self::Walk),
            other => Err(Error::Value {
                parameter: "job".into(),
                value: format!("`{other}`"),
                accepted: "hold, balance, walk".into(),
            }),
        }
    }

    /// The job's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Hold => "hold",
            Self::Balance => "balance",
            Self::Walk => "walk",
        }
    }
}

/// What the host knows of the robot: the default model's geometry, home pose and limits.
#[derive(Debug, Clone)]
pub struct HostModel {
    /// Joint names (model order).
    pub joints: Vec<String>,
    /// Sensor names (model order).
    pub sensors: Vec<String>,
    /// Foot link names.
    pub feet: Vec<String>,
    /// The home pose \[rad\].
    pub home: Vec<f64>,
    /// Joint limits \[rad\].
    pub limits: Vec<(f64, f64)>,
    /// Each sensor's point in its foot's frame (x, y) \[m\].
    pub sensor_points: Vec<[f64; 2]>,
    /// Each sensor's foot (index into `feet`).
    pub foot_of_sensor: Vec<usize>,
    /// Each sensor's point at the home pose in the frame of the feet (x, y) \[m\].
    pub sensor_home: Vec<[f64; 2]>,
    /// Controller period \[s\].
    pub period: f64,
}

/// Builds the job's controller (the simulator's own) and the host model, for the settings
/// `config` at the robot file's loop period.
pub fn controller(
    job: Job,
    config: &Config,
    file: &RobotFile,
) -> Result<(Box<dyn Controller + Send>, HostModel)> {
    let period = file.control.period;
    let sim = Simulation::dany_walker(dany_sim::SimConfig {
        control_period: period,
        ..config.sim_config()?
    })?;
    let robot = sim.robot();
    let joints: Vec<String> = sim.joint_names().iter().map(|s| s.to_string()).collect();
    let limits = robot
        .actuated()
        .zip(&file.joint)
        .map(|(j, f)| (f.lower.unwrap_or(j.lower), f.upper.unwrap_or(j.upper)))
        .collect();
    let positions = sim.sensor_positions();
    let (mx, my) = positions
        .iter()
        .fold((0.0, 0.0), |(x, y), p| (x + p[0], y + p[1]));
    let n = positions.len().max(1) as f64;
    let model = HostModel {
        sensors: sim.sensor_names().iter().map(|s| s.to_string()).collect(),
        feet: robot
            .feet
            .iter()
            .map(|f| robot.links[f.link].name.clone())
            .collect(),
        home: sim.targets().to_vec(),
        limits,
        sensor_points: sim.sensor_foot_points().to_vec(),
        foot_of_sensor: sim.sensor_feet().to_vec(),
        sensor_home: positions
            .iter()
            .map(|p| [p[0] - mx / n, p[1] - my / n])
            .collect(),
        period,
        joints,
    };
    let c: Box<dyn Controller + Send> = match job {
        Job::Hold => Box::new(dany_sim::HoldPose::new(model.home.clone())),
        Job::Balance => Box::new(config.balance_spec("fuzzy_pd", true)?.build(&sim)?),
        Job::Walk => Box::new(dany_sim::walk::WalkController::new(
            config.walk_params()?,
            &sim,
        )?),
    };
    Ok((c, model))
}

/// The measured values that enter one tick, and the targets that leave it.
#[derive(Debug, Clone)]
pub struct TickState {
    /// Joint positions \[rad\].
    pub q: Vec<f64>,
    /// Joint velocities \[rad/s\].
    pub qd: Vec<f64>,
    /// Joint targets: those in force before the tick, then the tick's \[rad\].
    pub targets: Vec<f64>,
    /// Sensor forces, model order \[N\].
    pub forces: Vec<f64>,
    /// Each foot's centre of pressure \[4.9\] (foot frame) \[m\].
    pub foot_cop: Vec<Option<[f64; 2]>>,
    /// The lateral total \[4.10\] \[m\].
    pub lateral: Option<f64>,
    /// The combined ZMP in the feet's home frame \[m\].
    pub zmp: Option<[f64; 2]>,
    /// Its margin inside the home support polygon (every sensor of the loaded feet) \[m\].
    pub margin: Option<f64>,
    /// The IMU.
    pub imu: Imu,
    scratch: Vec<f64>,
}

/// The IMU of the board's roll and pitch \[rad\] and gyro \[rad/s\] (yaw 0; the
/// orientation is Rz(0)·Ry(pitch)·Rx(roll) as a quaternion w, x, y, z).
pub fn imu_of(roll: f64, pitch: f64, gyro: [f64; 3]) -> Imu {
    let (sr, cr) = (0.5 * roll).sin_cos();
    let (sp, cp) = (0.5 * pitch).sin_cos();
    Imu {
        orientation: [cr * cp, sr * cp, cr * sp, -sr * sp],
        roll,
        pitch,
        yaw: 0.0,
        angular_velocity: gyro,
    }
}

impl HostModel {
    /// A tick state at the home pose, no load.
    pub fn state(&self) -> TickState {
        let n = self.joints.len();
        TickState {
            q: self.home.clone(),
            qd: vec![0.0; n],
            targets: self.home.clone(),
            forces: vec![0.0; self.sensors.len()],
            foot_cop: vec![None; self.feet.len()],
            lateral: None,
            zmp: None,
            margin: None,
            imu: imu_of(0.0, 0.0, [0.0; 3]),
            scratch: vec![0.0; n],
        }
    }

    /// One controller tick at nominal time `time` \[s\] on `s` (its q, qd, forces and IMU
    /// filled in): the derived signals, the controller, the checked and clamped targets.
    /// Allocates nothing itself.
    pub fn tick(&self, c: &mut dyn Controller, time: f64, s: &mut TickState) -> Result<()> {
        foot_cops(
            &self.foot_of_sensor,
            &self.sensor_points,
            &s.forces,
            &mut s.foot_cop,
        );
        s.lateral = if s.foot_cop.len() >= 2 {
            lateral_total(s.foot_cop[0].map(|c| c[1]), s.foot_cop[1].map(|c| c[1]))
        } else {
            None
        };
        s.zmp = centre_of_pressure(&self.sensor_home, &s.forces, MIN_FORCE);
        // The support polygon: every sensor of each loaded foot (the ZMP of non-negative
        // readings cannot leave it; tipping shows as the ZMP on its edge).
        let mut load = [0.0; 2];
        for (k, &f) in s.forces.iter().enumerate() {
            if let Some(l) = load.get_mut(self.foot_of_sensor[k]) {
                *l += f.max(0.0);
            }
        }
        s.margin = s.zmp.and_then(|z| {
            let mut pts = [[0.0; 2]; CHANNELS];
            let mut n = 0;
            for (k, p) in self.sensor_home.iter().enumerate() {
                if load
                    .get(self.foot_of_sensor[k])
                    .is_some_and(|&l| l > MIN_FORCE)
                    && n < CHANNELS
                {
                    pts[n] = *p;
                    n += 1;
                }
            }
            support_margin(&pts[..n], z)
        });
        let input = ControlInput {
            time,
            period: self.period,
            joint_positions: &s.q,
            joint_velocities: &s.qd,
            joint_targets: &s.targets,
            sensor_forces: &s.forces,
            sensor_points: &self.sensor_points,
            foot_cop: &s.foot_cop,
            lateral_total: s.lateral,
            zmp: s.zmp,
            imu: s.imu,
        };
        s.scratch.copy_from_slice(&s.targets);
        c.tick(&input, &mut s.scratch)?;
        for (k, &t) in s.scratch.iter().enumerate() {
            if !t.is_finite() {
                return Err(dany_sim::Error::Controller {
                    time,
                    message: format!("target of {} is {t}", self.joints[k]),
                }
                .into());
            }
            let (lo, hi) = self.limits[k];
            s.targets[k] = t.clamp(lo, hi);
        }
        Ok(())
    }

    /// The log's column names: the simulator's for what the robot measures (`time`,
    /// `imu_*`, `q/`, `qd/`, `target/`, `force/`, `cop_x|y/`, `contact/`, `lateral_total`,
    /// `zmp_x|y`, `margin`), plus the tick's timing (`wall_time`, `tick_jitter`,
    /// `tick_io`, `tick_compute` \[s\]), `sensor_fresh` (1 when this tick's frame came)
    /// and the raw codes `adc/<sensor>`.
    pub fn log_names(&self) -> Vec<String> {
        let mut n: Vec<String> = [
            "time",
            "wall_time",
            "tick_jitter",
            "tick_io",
            "tick_compute",
            "sensor_fresh",
            "imu_roll",
            "imu_pitch",
            "imu_yaw",
            "imu_wx",
            "imu_wy",
            "imu_wz",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        for p in ["q", "qd", "target"] {
            n.extend(self.joints.iter().map(|j| format!("{p}/{j}")));
        }
        for p in ["force", "adc"] {
            n.extend(self.sensors.iter().map(|s| format!("{p}/{s}")));
        }
        for f in &self.feet {
            n.push(format!("cop_x/{f}"));
            n.push(format!("cop_y/{f}"));
        }
        n.extend(self.feet.iter().map(|f| format!("contact/{f}")));
        n.extend(["lateral_total", "zmp_x", "zmp_y", "margin"].map(String::from));
        n
    }

    /// One log row of `s` with zero timing and codes (for tests of the row's cost).
    #[doc(hidden)]
    pub fn log_row_for_test(&self, s: &TickState, row: &mut Vec<f64>) {
        self.log_row(s, [0.0; 6], &[0.0; CHANNELS], row);
    }

    fn log_row(&self, s: &TickState, head: [f64; 6], adc: &[f64], row: &mut Vec<f64>) {
        row.clear();
        row.extend_from_slice(&head);
        let i = &s.imu;
        row.extend_from_slice(&[i.roll, i.pitch, i.yaw]);
        row.extend_from_slice(&i.angular_velocity);
        for v in [&s.q, &s.qd, &s.targets, &s.forces] {
            row.extend_from_slice(v);
        }
        row.extend_from_slice(adc);
        for c in &s.foot_cop {
            row.extend_from_slice(&c.unwrap_or([f64::NAN; 2]));
        }
        for f in 0..self.feet.len() {
            let load: f64 = (0..s.forces.len())
                .filter(|&k| self.foot_of_sensor[k] == f)
                .map(|k| s.forces[k])
                .sum();
            row.push((load > MIN_FORCE) as u8 as f64);
        }
        let z = s.zmp.unwrap_or([f64::NAN; 2]);
        row.extend_from_slice(&[
            s.lateral.unwrap_or(f64::NAN),
            z[0],
            z[1],
            s.margin.unwrap_or(f64::NAN),
        ]);
    }
}

/// Why a run stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason {
    /// The duration asked for was reached.
    Done,
    /// Stopped by the caller (Ctrl-C).
    Interrupted,
    /// The torso tilted beyond `fall_tilt` \[rad\].
    Fall {
        /// The tilt measured \[rad\].
        tilt: f64,
    },
    /// The ZMP stayed within `zmp_edge` of the support polygon's edge for more than
    /// `edge_ticks` ticks: the robot is tipping over an edge of its feet.
    ZmpAtEdge {
        /// The margin measured \[m\].
        margin: f64,
    },
    /// The servo bus failed.
    Servo(String),
    /// The sensor board did not answer for more than `max_missed` ticks in a row.
    SensorsSilent {
        /// Ticks missed in a row.
        missed: u32,
    },
    /// The sensor board's port failed.
    SensorPort(String),
    /// The controller failed.
    Controller(String),
}

impl core::fmt::Display for StopReason {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Done => write!(f, "done: the duration was reached"),
            Self::Interrupted => write!(f, "interrupted"),
            Self::Fall { tilt } => write!(f, "fall: the torso tilted {:.1} deg", tilt.to_degrees()),
            Self::ZmpAtEdge { margin } => write!(
                f,
                "tipping: the ZMP stayed at the edge of the feet ({:.1} mm inside)",
                margin * 1e3
            ),
            Self::Servo(m) => write!(f, "servo bus error: {m}"),
            Self::SensorsSilent { missed } => {
                write!(
                    f,
                    "the sensor board did not answer for {missed} ticks in a row"
                )
            }
            Self::SensorPort(m) => write!(f, "sensor board port error: {m}"),
            Self::Controller(m) => write!(f, "controller error: {m}"),
        }
    }
}

/// The live status of a run (every 10th tick).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Status {
    /// Ticks done.
    pub tick: u64,
    /// Nominal time \[s\].
    pub time: f64,
    /// This tick's start minus its deadline \[s\].
    pub jitter: f64,
    /// The combined ZMP (feet's home frame) \[m\].
    pub zmp: Option<[f64; 2]>,
    /// Its margin \[m\].
    pub margin: Option<f64>,
}

/// The distribution of tick start times about their deadlines \[s\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Jitter {
    /// Median.
    pub median: f64,
    /// 95th percentile.
    pub p95: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest.
    pub max: f64,
    /// Share of ticks within 1 ms of their deadline \[-\].
    pub within_1ms: f64,
}

impl Jitter {
    /// The distribution of `values` \[s\] (sorted in place).
    pub fn of(values: &mut [f64]) -> Self {
        if values.is_empty() {
            return Self::default();
        }
        values.sort_by(f64::total_cmp);
        let at = |q: f64| values[((values.len() as f64 * q) as usize).min(values.len() - 1)];
        Self {
            median: at(0.5),
            p95: at(0.95),
            p99: at(0.99),
            max: values[values.len() - 1],
            within_1ms: values.iter().filter(|v| v.abs() <= 1e-3).count() as f64
                / values.len() as f64,
        }
    }
}

/// What a run did.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// Why it stopped.
    pub reason: StopReason,
    /// Ticks run.
    pub ticks: u64,
    /// The log (one row per tick).
    pub log: Log,
    /// Tick start jitter.
    pub jitter: Jitter,
    /// Median time of a tick's bus and board I/O \[s\].
    pub io_median: f64,
    /// Median time of a tick's controller \[s\].
    pub compute_median: f64,
    /// Sensor frames that did not come in time.
    pub missed_frames: u64,
    /// Servo sync reads that got no valid answer in time.
    pub missed_reads: u64,
    /// Rejected sensor frames and bytes.
    pub frame_errors: crate::board::FrameErrors,
    /// Whether the torque was switched off at the end (read back from every servo).
    pub torque_released: bool,
    /// Servo-bus bytes per tick (computed from the packets sent and answered).
    pub bus_bytes_per_tick: usize,
    /// Each sensor's smallest reading over the run, model order \[N\].
    pub sensor_min: Vec<f64>,
    /// Zero drifts beyond the file's `drift_warning`: a reading below −drift_warning, or,
    /// in a walk (where each foot swings free), a sensor never below +drift_warning.
    pub drift_warnings: Vec<String>,
}

/// Options of [`run`].
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The job.
    pub job: Job,
    /// How long \[s\] (`None`: the walk's length, or until interrupted).
    pub duration: Option<f64>,
    /// The settings (gait, gains): [`Config::default`] or a settings file.
    pub config: Config,
}

/// Moves the servos from `from` to `to` \[rad\] over the file's ramp time (smoothstep, one
/// goal per loop period).
fn ramp_to_home(bus: &mut ServoBus, from: &[f64], to: &[f64], file: &RobotFile) -> Result<()> {
    let period = file.control.period;
    let n = (file.control.ramp / period).round() as u64;
    let t0 = Instant::now();
    let mut goal = from.to_vec();
    for k in 1..=n {
        sleep_until(t0 + Duration::from_secs_f64(k as f64 * period));
        let x = k as f64 / n as f64;
        let w = x * x * (3.0 - 2.0 * x);
        for j in 0..goal.len() {
            goal[j] = from[j] + w * (to[j] - from[j]);
        }
        bus.write_goals(&goal)?;
    }
    Ok(())
}

/// Sleeps until `deadline` (the last 200 µs spinning, for a sharp start).
fn sleep_until(deadline: Instant) {
    let now = Instant::now();
    if deadline > now + Duration::from_micros(200) {
        std::thread::sleep(deadline - now - Duration::from_micros(200));
    }
    while Instant::now() < deadline {
        std::hint::spin_loop();
    }
}

/// Runs `options.job` on the robot of `file` until the duration, a stop condition or
/// `status` returning false (called every 10th tick). Then the torque is released or
/// held as the file says.
///
/// Errors (before the first tick): a port that does not open, a servo that does not
/// answer its ping (named), a sensor board that does not answer. After the first tick
/// every failure is a [`StopReason`] and the run returns its report.
pub fn run(
    file: &RobotFile,
    options: &RunOptions,
    status: &mut dyn FnMut(&Status) -> bool,
) -> Result<RunReport> {
    let (mut c, model) = controller(options.job, &options.config, file)?;
    let duration = match (options.duration, options.job) {
        (Some(d), _) => Some(d),
        (None, Job::Walk) => Some(options.config.walk_params()?.duration()?),
        (None, _) => None,
    };
    if let Some(d) = duration {
        dany_core::error::in_range("duration", d, dany_core::Interval::closed(0.0, 1e6))?;
    }
    let mut bus = ServoBus::open(file)?;
    let mut board = SensorBoard::open(file)?;
    for k in 0..file.joint.len() {
        if !bus.ping(k) {
            return Err(Error::Servo {
                id: file.joint[k].id,
                joint: file.joint[k].name.clone(),
                message: "does not answer its ping".into(),
            });
        }
    }
    if board.poll()?.is_none() {
        return Err(Error::port(
            &file.sensors.port,
            "the sensor board does not answer",
        ));
    }
    let channel = file.channel_of_sensor();
    let cal = &file.sensors.calibration;
    let period = file.control.period;
    let ticks = duration.map(|d| (d / period).round() as u64);
    let mut log = Log::new(model.log_names());
    // A run of unknown length reserves a minute and grows (rarely, amortised) past it.
    let reserve = ticks.unwrap_or((60.0 / period) as u64).min(1 << 22) as usize;
    log.reserve(reserve + 1);
    let mut row = Vec::with_capacity(log.names().len());
    let mut jitters = Vec::with_capacity(reserve);
    let (mut io_times, mut compute_times) = (jitters.clone(), jitters.clone());
    let mut s = model.state();
    let mut adc = [0.0; CHANNELS];
    // Torque on where the servos are (no jump to a stale goal), then a ramp to the home pose.
    let start_pose = bus.read_positions()?;
    bus.write_goals(&start_pose)?;
    bus.set_torque(true)?;
    if let Err(e) = ramp_to_home(&mut bus, &start_pose, &model.home, file) {
        let released = file.control.on_stop == OnStop::Release && bus.release();
        return Err(Error::port(
            &file.bus.port,
            format!("{e} (during the ramp to the home pose; torque released: {released})"),
        ));
    }
    let (mut missed_in_row, mut missed_total) = (0u32, 0u64);
    let mut edge_in_row = 0u32;
    let (mut bus_missed_in_row, mut bus_missed_total) = (0u32, 0u64);
    let mut sensor_min = vec![f64::INFINITY; CHANNELS];
    let t0 = Instant::now() + Duration::from_secs_f64(period);
    let mut k: u64 = 0;
    let reason = loop {
        if ticks.is_some_and(|n| k >= n) {
            break StopReason::Done;
        }
        let deadline = t0 + Duration::from_secs_f64(k as f64 * period);
        sleep_until(deadline);
        let start = Instant::now();
        let jitter = start.duration_since(deadline).as_secs_f64();
        // A servo's own error stops at once; a lost answer holds the last positions for up to
        // max_missed ticks in a row (a noisy line), as a lost sensor frame does.
        match bus.read_state(&mut s.q, &mut s.qd) {
            Ok(()) => bus_missed_in_row = 0,
            Err(e @ Error::Servo { .. }) => break StopReason::Servo(e.to_string()),
            Err(e) => {
                bus_missed_in_row += 1;
                bus_missed_total += 1;
                if bus_missed_in_row > file.control.max_missed {
                    break StopReason::Servo(format!("{e} ({bus_missed_in_row} ticks in a row)"));
                }
            }
        }
        let frame = match board.poll() {
            Ok(f) => f,
            Err(e) => break StopReason::SensorPort(e.to_string()),
        };
        let fresh = frame.is_some();
        if let Some(f) = frame {
            missed_in_row = 0;
            for m in 0..CHANNELS {
                let code = f.codes[channel[m]];
                adc[m] = code as f64;
                s.forces[m] = cal[channel[m]].force(code);
                sensor_min[m] = sensor_min[m].min(s.forces[m]);
            }
            s.imu = if f.has_imu() {
                imu_of(f.roll as f64, f.pitch as f64, f.gyro.map(|g| g as f64))
            } else {
                imu_of(0.0, 0.0, [0.0; 3])
            };
        } else {
            missed_in_row += 1;
            missed_total += 1;
        }
        let io_read = start.elapsed();
        let time = k as f64 * period;
        if let Err(e) = model.tick(c.as_mut(), time, &mut s) {
            break StopReason::Controller(e.to_string());
        }
        let compute = start.elapsed() - io_read;
        let write = bus.write_goals(&s.targets);
        let io = start.elapsed() - compute;
        let head = [
            time,
            start.duration_since(t0).as_secs_f64(),
            jitter,
            io.as_secs_f64(),
            compute.as_secs_f64(),
            fresh as u8 as f64,
        ];
        model.log_row(&s, head, &adc, &mut row);
        if let Err(e) = log.push_values(&row) {
            break StopReason::Controller(e.to_string());
        }
        jitters.push(jitter);
        io_times.push(io.as_secs_f64());
        compute_times.push(compute.as_secs_f64());
        k += 1;
        if let Err(e) = write {
            break StopReason::Servo(e.to_string());
        }
        if missed_in_row > file.control.max_missed {
            break StopReason::SensorsSilent {
                missed: missed_in_row,
            };
        }
        let tilt = s.imu.roll.abs().max(s.imu.pitch.abs());
        if tilt > file.control.fall_tilt {
            break StopReason::Fall { tilt };
        }
        match s.margin {
            Some(m) if options.job != Job::Walk && m < file.control.zmp_edge => {
                edge_in_row += 1;
                if edge_in_row > file.control.edge_ticks {
                    break StopReason::ZmpAtEdge { margin: m };
                }
            }
            _ => edge_in_row = 0,
        }
        if k.is_multiple_of(10)
            && !status(&Status {
                tick: k,
                time,
                jitter,
                zmp: s.zmp,
                margin: s.margin,
            })
        {
            break StopReason::Interrupted;
        }
    };
    let torque_released = match file.control.on_stop {
        OnStop::Release => bus.release(),
        OnStop::Hold => false,
    };
    let median = |v: &mut Vec<f64>| Jitter::of(v).median;
    let limit = file.sensors.drift_warning;
    let mut drift_warnings = Vec::new();
    for (m, &lo) in sensor_min.iter().enumerate() {
        let name = &model.sensors[m];
        if lo < -limit {
            drift_warnings.push(format!(
                "{name} read {lo:.2} N: its zero drifted by more than {limit} N (recalibrate)"
            ));
        } else if options.job == Job::Walk && k > 0 && lo > limit {
            drift_warnings.push(format!(
                "{name} never read below {lo:.2} N while its foot swung: its zero drifted by more than {limit} N"
            ));
        }
    }
    Ok(RunReport {
        reason,
        ticks: k,
        log,
        jitter: Jitter::of(&mut jitters),
        io_median: median(&mut io_times),
        compute_median: median(&mut compute_times),
        missed_frames: missed_total,
        missed_reads: bus_missed_total,
        frame_errors: board.errors(),
        torque_released,
        bus_bytes_per_tick: ServoBus::bytes_per_tick(file.joint.len()),
        sensor_min,
        drift_warnings,
    })
}

/// Replays a robot log through the job's controller offline: each row's logged inputs
/// (q, qd, forces, IMU, nominal time) into a fresh controller, targets starting from the
/// home pose. Returns the replayed targets, one `Vec` per joint (model order), which equal
/// the logged `target/<joint>` columns bit for bit when the log, the job and the settings
/// are the run's.
///
/// Errors: a column missing from the log.
pub fn replay(log: &Log, job: Job, config: &Config, file: &RobotFile) -> Result<Vec<Vec<f64>>> {
    let (mut c, model) = controller(job, config, file)?;
    let col = |name: &str| {
        log.column(name).ok_or_else(|| Error::Value {
            parameter: "log".into(),
            value: format!("no column `{name}`"),
            accepted: "a log written by dany robot run".into(),
        })
    };
    let time = col("time")?;
    let q: Vec<&[f64]> = model
        .joints
        .iter()
        .map(|j| col(&format!("q/{j}")))
        .collect::<Result<_>>()?;
    let qd: Vec<&[f64]> = model
        .joints
        .iter()
        .map(|j| col(&format!("qd/{j}")))
        .collect::<Result<_>>()?;
    let f: Vec<&[f64]> = model
        .sensors
        .iter()
        .map(|s| col(&format!("force/{s}")))
        .collect::<Result<_>>()?;
    let imu: Vec<&[f64]> = ["imu_roll", "imu_pitch", "imu_wx", "imu_wy", "imu_wz"]
        .iter()
        .map(|n| col(n))
        .collect::<Result<_>>()?;
    let mut s = model.state();
    let mut out = vec![Vec::with_capacity(time.len()); model.joints.len()];
    for r in 0..time.len() {
        for k in 0..q.len() {
            s.q[k] = q[k][r];
            s.qd[k] = qd[k][r];
        }
        for m in 0..f.len() {
            s.forces[m] = f[m][r];
        }
        s.imu = imu_of(imu[0][r], imu[1][r], [imu[2][r], imu[3][r], imu[4][r]]);
        model.tick(c.as_mut(), time[r], &mut s)?;
        for k in 0..out.len() {
            out[k].push(s.targets[k]);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_imu_quaternion_is_the_simulators_convention() {
        // Roll about x then pitch about y: R = Ry(pitch)·Rx(roll); check the rotated z axis.
        let (roll, pitch) = (0.3_f64, -0.2_f64);
        let [w, x, y, z] = imu_of(roll, pitch, [0.0; 3]).orientation;
        assert!((w * w + x * x + y * y + z * z - 1.0).abs() < 1e-12);
        // Third column of the rotation matrix of the quaternion.
        let col = [
            2.0 * (x * z + w * y),
            2.0 * (y * z - w * x),
            1.0 - 2.0 * (x * x + y * y),
        ];
        let expected = [
            pitch.sin() * roll.cos(),
            -roll.sin(),
            pitch.cos() * roll.cos(),
        ];
        for i in 0..3 {
            assert!(
                (col[i] - expected[i]).abs() < 1e-12,
                "{col:?} vs {expected:?}"
            );
        }
    }

    #[test]
    fn the_jitter_distribution() {
        let mut v = vec![0.0002, -0.0001, 0.002, 0.0005];
        let j = Jitter::of(&mut v);
        assert_eq!(j.max, 0.002);
        assert_eq!(j.within_1ms, 0.75);
    }

    #[test]
    fn jobs_by_name() {
        for j in [Job::Hold, Job::Balance, Job::Walk] {
            assert_eq!(Job::named(j.name()), Ok(j));
        }
        assert!(
            Job::named("dance")
                .unwrap_err()
                .to_string()
                .contains("hold, balance, walk")
        );
    }
}
