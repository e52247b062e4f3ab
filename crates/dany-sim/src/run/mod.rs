//! The fixed-step loop shared by the 3D and planar simulations: its settings
//! ([`SimConfig`]), the loop itself (controller ticks at their period, physics every `dt`,
//! a log row every log period) and its statistics ([`RunStats`]).
//!
//! The controller interface ([`controller`]) and the log of a run ([`log`]) live here too.

pub mod controller;
pub mod log;

use crate::controller::Controller;
use crate::error::Result;
use crate::floor::Floor;
use crate::sensing::SensorModel;

/// Changes to the robot for robustness studies, applied when a simulation is built: every
/// servo's stiffness and damping, and every link's mass and inertia, scaled by a factor,
/// and a transport delay between a target and the servos (a bus and a servo's processing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotVariation {
    /// Factor on every servo's position stiffness \[-\], in (0, 100] (default 1).
    pub stiffness_scale: f64,
    /// Factor on every servo's damping \[-\], in (0, 100] (default 1).
    pub damping_scale: f64,
    /// Factor on every link's mass and inertia \[-\], in (0, 100] (default 1).
    pub mass_scale: f64,
    /// Delay between a target and its arrival at the servos \[s\], in \[0, 0.5\] (default
    /// 0), rounded to whole physics steps.
    pub servo_delay: f64,
}

impl RobotVariation {
    /// The robot as its model says.
    pub const NONE: Self = Self {
        stiffness_scale: 1.0,
        damping_scale: 1.0,
        mass_scale: 1.0,
        servo_delay: 0.0,
    };

    /// Checks the factors (each in (0, 100]) and the delay (in \[0, 0.5\] s).
    pub fn validate(&self) -> Result<()> {
        let range = dany_core::Interval::open_closed(0.0, 100.0);
        dany_core::error::in_range("stiffness_scale", self.stiffness_scale, range)?;
        dany_core::error::in_range("damping_scale", self.damping_scale, range)?;
        dany_core::error::in_range("mass_scale", self.mass_scale, range)?;
        dany_core::error::in_range(
            "servo_delay",
            self.servo_delay,
            dany_core::Interval::closed(0.0, 0.5),
        )?;
        Ok(())
    }

    /// Applies the factors to `robot`.
    pub fn apply(&self, robot: &mut crate::model::Robot) {
        for j in &mut robot.joints {
            j.servo.stiffness *= self.stiffness_scale;
            j.servo.damping *= self.damping_scale;
        }
        for l in &mut robot.links {
            l.inertial.mass *= self.mass_scale;
            l.inertial.inertia *= self.mass_scale;
        }
    }
}

impl Default for RobotVariation {
    fn default() -> Self {
        Self::NONE
    }
}

/// The servos' transport delay: the targets of `delay` physics steps ago. A ring of
/// `delay + 1` target vectors, allocated once.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DelayLine {
    ring: Vec<f64>,
    n: usize,
    slots: usize,
    head: usize,
}

impl DelayLine {
    /// A line of `delay` \[s\] at steps of `dt` \[s\] for `targets` (the line starts full of
    /// them).
    pub(crate) fn new(delay: f64, dt: f64, targets: &[f64]) -> Self {
        let slots = (delay / dt).round() as usize + 1;
        let mut line = Self {
            ring: vec![0.0; slots * targets.len()],
            n: targets.len(),
            slots,
            head: 0,
        };
        line.fill(targets);
        line
    }

    /// Every slot holds `targets` (after a state is set with held targets).
    pub(crate) fn fill(&mut self, targets: &[f64]) {
        for c in self.ring.chunks_mut(self.n.max(1)) {
            c.copy_from_slice(targets);
        }
    }

    /// Pushes this step's `targets` and writes those of `delay` steps ago into `out`.
    /// Allocates nothing.
    pub(crate) fn step(&mut self, targets: &[f64], out: &mut [f64]) {
        if self.slots == 1 {
            out.copy_from_slice(targets);
            return;
        }
        let n = self.n;
        self.ring[self.head * n..(self.head + 1) * n].copy_from_slice(targets);
        let oldest = (self.head + 1) % self.slots;
        out.copy_from_slice(&self.ring[oldest * n..(oldest + 1) * n]);
        self.head = oldest;
    }
}

/// Settings of a simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// Physics time step \[s\] (default 1e-3), in (0, 0.01].
    pub dt: f64,
    /// Controller period \[s\] (default 0.01): a whole multiple of `dt`.
    pub control_period: f64,
    /// Log period \[s\] (default: the controller period): a whole multiple of `dt`.
    pub log_period: Option<f64>,
    /// Seed of the sensor noise (same seed, same run).
    pub seed: u64,
    /// The force sensor model.
    pub sensor: SensorModel,
    /// The floor.
    pub floor: Floor,
    /// Friction coefficient between the sensor balls and the floor (default 1.0).
    pub friction: f64,
    /// Solver iterations (rapier substeps) per step (default 1: standing statics, slopes and
    /// tilts agree with 2 and 4 substeps to well under 1 %, at 1.7x and 3x the speed).
    pub solver_iterations: usize,
    /// Torso tilt beyond which the robot counts as fallen \[rad\] (default 1.0).
    pub fall_tilt: f64,
    /// Stop a run when the robot falls (default true).
    pub stop_on_fall: bool,
    /// Pace runs to the wall clock (one controller period of simulated time per period of
    /// real time) and count deadline misses (default false).
    pub realtime: bool,
    /// Changes to the robot's servos and masses (default none).
    pub robot: RobotVariation,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            control_period: 0.01,
            log_period: None,
            seed: 0,
            sensor: SensorModel::default(),
            floor: Floor::Flat,
            friction: 1.0,
            solver_iterations: 1,
            fall_tilt: 1.0,
            stop_on_fall: true,
            realtime: false,
            robot: RobotVariation::NONE,
        }
    }
}

impl SimConfig {
    /// Checks every setting (for the 3D and the planar models alike) and returns the
    /// physics steps per controller tick and per log row.
    pub fn validate(&self) -> Result<(usize, usize)> {
        dany_core::error::in_range("dt", self.dt, dany_core::Interval::open_closed(0.0, 0.01))?;
        let steps_per_tick = steps_per("control_period", self.control_period, self.dt)?;
        let steps_per_log = steps_per(
            "log_period",
            self.log_period.unwrap_or(self.control_period),
            self.dt,
        )?;
        self.floor.validate()?;
        self.robot.validate()?;
        dany_core::error::non_negative("friction", self.friction)?;
        // The accepted range is enforced, not only named: 10^9 iterations would hang a step.
        if !(1..=64).contains(&self.solver_iterations) {
            return Err(dany_core::Error::OutOfRange {
                parameter: "solver_iterations",
                value: self.solver_iterations as f64,
                accepted: dany_core::Interval::closed(1.0, 64.0),
            }
            .into());
        }
        dany_core::error::in_range(
            "fall_tilt",
            self.fall_tilt,
            dany_core::Interval::open_closed(0.0, core::f64::consts::PI),
        )?;
        // The robot starts turned with the floor: at or beyond the fall tilt it would count
        // as fallen before its first step.
        let start = self.floor.angle_at(0.0).abs();
        if start >= self.fall_tilt {
            return Err(crate::error::Error::Value {
                parameter: "floor angle at t = 0".into(),
                value: format!("{start} rad"),
                accepted: format!(
                    "below fall_tilt = {} rad (the robot starts turned with the floor)",
                    self.fall_tilt
                ),
            });
        }
        Ok((steps_per_tick, steps_per_log))
    }
}

/// The number of `dt` steps in `period`, or an error if it is not a whole multiple.
pub fn steps_per(parameter: &'static str, period: f64, dt: f64) -> Result<usize> {
    dany_core::error::positive(parameter, period)?;
    let n = (period / dt).round();
    if n < 1.0 || ((n * dt) - period).abs() > 1e-9 * period.max(dt) {
        return Err(dany_core::Error::Invalid {
            parameter,
            message: "must be a whole multiple of the physics step dt",
        }
        .into());
    }
    Ok(n as usize)
}

/// Statistics of a run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunStats {
    /// Controller ticks run.
    pub ticks: usize,
    /// Physics steps run.
    pub steps: u64,
    /// Median compute time of one controller tick (its physics steps included) \[s\].
    pub tick_median: f64,
    /// 99th percentile of the tick compute time \[s\].
    pub tick_p99: f64,
    /// Longest tick compute time \[s\].
    pub tick_max: f64,
    /// Ticks whose compute time exceeded the controller period.
    pub deadline_misses: usize,
    /// Whether the robot fell (and, with `stop_on_fall`, the run stopped).
    pub fell: bool,
}

/// What the fixed-step loop drives: the 3D [`crate::Simulation`] and the planar
/// [`crate::planar::PlanarSimulation`] (one loop for both).
pub(crate) trait Plant {
    /// Physics steps taken so far.
    fn physics_steps(&self) -> u64;
    /// `(dt, steps per controller tick, steps per log row)`.
    fn timing(&self) -> (f64, usize, usize);
    /// The settings.
    fn settings(&self) -> &SimConfig;
    /// Number of actuated joints.
    fn num_joints(&self) -> usize;
    /// One physics step.
    fn physics_step(&mut self) -> Result<()>;
    /// One controller tick.
    fn tick(&mut self, controller: &mut dyn Controller, scratch: &mut [f64]) -> Result<()>;
    /// Appends one log row.
    fn record_row(&mut self);
    /// Whether the robot has fallen.
    fn has_fallen(&self) -> bool;
    /// The log.
    fn log_mut(&mut self) -> &mut crate::log::Log;
}

/// The most physics steps one run may take [-] (about 11.6 days at 1 ms).
pub const MAX_RUN_STEPS: u64 = 1_000_000_000;

/// The most log rows and tick times reserved before a run [-].
const MAX_RESERVED: usize = 1 << 22;

/// The fixed-step loop shared by every model: `controller` ticks every controller period
/// (the first tick at the current time), physics every `dt`, a log row every log period;
/// per-tick compute times, deadline misses, optional wall-clock pacing, fall detection.
pub(crate) fn run_fixed_step<P: Plant>(
    sim: &mut P,
    duration: f64,
    controller: &mut dyn Controller,
    mut progress: Option<&mut dyn FnMut(f64) -> bool>,
) -> Result<RunStats> {
    use std::time::{Duration, Instant};
    let (dt, per_tick, per_log) = sim.timing();
    // At most MAX_RUN_STEPS physics steps per call: a longer (or infinite) duration
    // would overflow the step count and the buffers' capacity.
    dany_core::error::in_range(
        "duration",
        duration,
        dany_core::Interval::closed(0.0, MAX_RUN_STEPS as f64 * dt),
    )?;
    let (per_tick, per_log) = (per_tick as u64, per_log as u64);
    let total_steps = (duration / dt).round() as u64;
    let ticks = total_steps.div_ceil(per_tick) as usize;
    let rows = total_steps.div_ceil(per_log) as usize + 1;
    // Reserved up front so that the loop does not allocate; very long runs grow
    // (rarely, amortised) past this cap instead of asking for it all at once.
    sim.log_mut().reserve(rows.min(MAX_RESERVED));
    let mut times: Vec<f64> = Vec::with_capacity(ticks.min(MAX_RESERVED));
    let mut scratch = vec![0.0; sim.num_joints()];
    let mut stats = RunStats::default();
    let config = sim.settings();
    let (realtime, stop_on_fall) = (config.realtime, config.stop_on_fall);
    let period = Duration::from_secs_f64(config.control_period);
    let t0 = Instant::now();
    let mut done = 0u64;
    if sim.physics_steps() == 0 && sim.log_mut().rows() == 0 {
        sim.record_row();
    }
    while done < total_steps {
        let tick_start = Instant::now();
        if sim.physics_steps().is_multiple_of(per_tick) {
            sim.tick(controller, &mut scratch)?;
        }
        let mut n = 0;
        while done < total_steps && (n == 0 || !sim.physics_steps().is_multiple_of(per_tick)) {
            sim.physics_step()?;
            done += 1;
            n += 1;
            if sim.physics_steps().is_multiple_of(per_log) {
                sim.record_row();
            }
        }
        let elapsed = tick_start.elapsed();
        times.push(elapsed.as_secs_f64());
        stats.ticks += 1;
        if elapsed > period {
            stats.deadline_misses += 1;
        }
        if realtime {
            let deadline = t0 + period * stats.ticks as u32;
            let now = Instant::now();
            if deadline > now {
                std::thread::sleep(deadline - now);
            }
        }
        if sim.has_fallen() {
            stats.fell = true;
            if stop_on_fall {
                break;
            }
        }
        if let Some(cb) = progress.as_deref_mut()
            && !cb(done as f64 / total_steps.max(1) as f64)
        {
            break;
        }
    }
    stats.steps = done;
    times.sort_by(|a, b| a.total_cmp(b));
    if !times.is_empty() {
        stats.tick_median = times[times.len() / 2];
        stats.tick_p99 = times[((times.len() as f64 * 0.99) as usize).min(times.len() - 1)];
        stats.tick_max = times[times.len() - 1];
    }
    Ok(stats)
}
