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
//! run on the robot (dany-core's controllers do not). The loop itself is [`crate::run`].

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
