//! The controller interface of the simulation loop.
//!
//! A [`Controller`] runs at its own period (a multiple of the physics step, 10 ms by
//! default, like the robot's microcontroller). At each tick it gets what the robot's
//! firmware would have — time, the six force-sensor readings and what follows from them
//! (each foot's centre of pressure \[4.9\], the lateral total \[4.10\], the combined ZMP),
//! the servo positions and the IMU — and writes the joint position targets. The loop
//! then rate-limits the targets to the servos' speed limit and the servo law turns them
//! into torques until the next tick.
//!
//! A controller must allocate nothing in [`Controller::tick`] so that the same code can
//! run on the robot (dany-core's controllers do not).

use crate::error::Result;

/// What an IMU on the torso (the root link) reports.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Imu {
    /// Orientation of the torso in the world frame as a unit quaternion (w, x, y, z).
    pub orientation: [f64; 4],
    /// Roll about x \[rad\] (fixed-axis roll-pitch-yaw, R = Rz(yaw)·Ry(pitch)·Rx(roll)).
    pub roll: f64,
    /// Pitch about y \[rad\].
    pub pitch: f64,
    /// Yaw about z \[rad\].
    pub yaw: f64,
    /// Angular velocity in the torso frame, as a gyroscope measures it \[rad/s\].
    pub angular_velocity: [f64; 3],
}

/// Everything a controller sees at one tick. Joint arrays follow the model's actuated
/// joint order ([`crate::model::JOINT_NAMES`] for the default robot); sensor arrays follow
/// the model's sensor order; foot arrays follow [`crate::model::Robot::feet`] (left, right).
#[derive(Debug, Clone, Copy)]
pub struct ControlInput<'a> {
    /// Simulated time \[s\].
    pub time: f64,
    /// The controller period \[s\].
    pub period: f64,
    /// Measured joint positions \[rad\].
    pub joint_positions: &'a [f64],
    /// Measured joint velocities \[rad/s\].
    pub joint_velocities: &'a [f64],
    /// The joint targets in force before this tick \[rad\].
    pub joint_targets: &'a [f64],
    /// The force sensors' readings (after the sensor model) \[N\].
    pub sensor_forces: &'a [f64],
    /// Each sensor's contact point in its foot's frame (x, y) \[m\].
    pub sensor_points: &'a [[f64; 2]],
    /// Each foot's centre of pressure in its own frame from the readings \[4.9\] \[m\]
    /// (`None` without load).
    pub foot_cop: &'a [Option<[f64; 2]>],
    /// The lateral total P_ZMP1 − P_ZMP2 \[4.10\] (E5 convention) \[m\].
    pub lateral_total: Option<f64>,
    /// The combined ZMP in the world frame (x, y) from the readings \[m\].
    pub zmp: Option<[f64; 2]>,
    /// The torso IMU.
    pub imu: Imu,
}

/// A controller of the simulated robot.
///
/// ```
/// use dany_sim::controller::{ControlInput, Controller};
/// /// Bends both knees a little more, once per tick, up to 0.6 rad.
/// struct Crouch;
/// impl Controller for Crouch {
///     fn tick(&mut self, input: &ControlInput<'_>, targets: &mut [f64]) -> dany_sim::Result<()> {
///         for k in [2, 7] {
///             targets[k] = (input.joint_targets[k] + 0.001).min(0.6);
///         }
///         Ok(())
///     }
/// }
/// ```
pub trait Controller {
    /// Clears internal state (integrators, filters). The loop never calls it: call it
    /// when starting over.
    fn reset(&mut self) {}

    /// One controller tick: read `input`, write joint position targets \[rad\] into
    /// `targets` (pre-filled with the targets in force). Must not allocate. An error
    /// stops the run.
    fn tick(&mut self, input: &ControlInput<'_>, targets: &mut [f64]) -> Result<()>;
}

/// Holds a fixed pose: the targets given at construction (the home pose by default).
#[derive(Debug, Clone, PartialEq)]
pub struct HoldPose {
    /// The joint targets held \[rad\].
    pub targets: Vec<f64>,
}

impl HoldPose {
    /// Holds `targets` \[rad\].
    pub fn new(targets: Vec<f64>) -> Self {
        Self { targets }
    }
}

impl Controller for HoldPose {
    fn tick(&mut self, _input: &ControlInput<'_>, targets: &mut [f64]) -> Result<()> {
        let n = targets.len().min(self.targets.len());
        targets[..n].copy_from_slice(&self.targets[..n]);
        Ok(())
    }
}

/// Leaves the targets as they are (the loop still runs the servos and sensors).
#[derive(Debug, Clone, Copy, Default)]
pub struct NoController;

impl Controller for NoController {
    fn tick(&mut self, _input: &ControlInput<'_>, _targets: &mut [f64]) -> Result<()> {
        Ok(())
    }
}

impl<C: Controller + ?Sized> Controller for Box<C> {
    fn reset(&mut self) {
        (**self).reset()
    }
    fn tick(&mut self, input: &ControlInput<'_>, targets: &mut [f64]) -> Result<()> {
        (**self).tick(input, targets)
    }
}

impl<C: Controller + ?Sized> Controller for &mut C {
    fn reset(&mut self) {
        (**self).reset()
    }
    fn tick(&mut self, input: &ControlInput<'_>, targets: &mut [f64]) -> Result<()> {
        (**self).tick(input, targets)
    }
}

/// What the fixed-step loop drives: the 3D [`crate::Simulation`] and the planar
/// [`crate::planar::PlanarSimulation`] (one loop for both).
pub(crate) trait Plant {
    /// Physics steps taken so far.
    fn physics_steps(&self) -> u64;
    /// `(dt, steps per controller tick, steps per log row)`.
    fn timing(&self) -> (f64, usize, usize);
    /// The settings.
    fn settings(&self) -> &crate::world::SimConfig;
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
) -> Result<crate::world::RunStats> {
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
    let mut stats = crate::world::RunStats::default();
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
