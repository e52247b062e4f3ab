//! # dany-sim
//!
//! The Dany walker simulator: the robot model from a URDF file with a small Dany extension
//! ([`model`]), a rapier3d world with the robot as a multibody on a floating base, hobby
//! servos, foot force sensors and pushes ([`world`]; planar models in [`planar`]), the floor
//! ([`floor`]), the fixed-step loop with its settings and statistics ([`run`]), controllers
//! at their own period ([`controller`]), the log as columns ([`log`]), the default robot's
//! settings as TOML ([`config`]) and the scenarios ([`balance`], [`walk`], [`walk_sagittal`]).
//!
//! Units are SI: \[m\], \[s\], \[rad\], \[N\], \[N·m\]. World frame: x forward, y left, z up,
//! gravity (0, 0, −9.81) m/s². Equation numbers such as \[4.9\] are the thesis chapter's.
#![warn(missing_docs)]
// `!(x > 0.0)` is deliberate throughout: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod balance;
pub mod config;
pub mod controller;
pub mod error;
pub mod firmware;
pub mod floor;
pub mod log;
pub mod model;
pub mod planar;
pub mod run;
pub mod sensing;
pub mod walk;
pub mod walk_sagittal;
pub mod world;

pub use controller::{ControlInput, Controller, HoldPose, Imu, NoController};
pub use error::{Error, Result};
pub use floor::{Floor, TiltAxis};
pub use log::Log;
pub use model::{JOINT_NAMES, Robot};
pub use planar::{PlanarSimulation, Plane};
pub use run::{RobotVariation, RunStats, SimConfig};
pub use sensing::SensorModel;
pub use world::{JointModel, Push, Simulation};
