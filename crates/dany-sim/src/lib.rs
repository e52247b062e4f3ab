//! # dany-sim
//!
//! The Dany walker simulator, one folder per kind of piece:
//!
//! - the robot model from a URDF file with a small Dany extension ([`model`]);
//! - the physics ([`physics`]): the state and methods every model shares
//!   ([`physics::core`]: [`RobotSim`] over a [`Physics`]), a rapier3d world with the robot as
//!   a multibody on a floating base, hobby servos, foot force sensors and pushes
//!   ([`world`]), the planar models ([`planar`]), the floor ([`floor`]);
//! - sensing: the force sensors' model and the centres of pressure ([`sensing`]);
//! - the fixed-step loop with its settings and statistics ([`run`]), the controller
//!   interface ([`controller`]) and the log as columns ([`log`]);
//! - the scenarios ([`scenarios`]): [`balance`], [`walk`], [`walk_sagittal`];
//! - the default robot's settings as TOML ([`config`]) and the balance loop's C export
//!   ([`firmware`]).
//!
//! The modules keep their old paths at the crate root (`dany_sim::world`, `dany_sim::walk`).
//!
//! Units are SI: \[m\], \[s\], \[rad\], \[N\], \[N·m\]. World frame: x forward, y left, z up,
//! gravity (0, 0, −9.81) m/s². Equation numbers such as \[4.9\] are the thesis chapter's.
#![warn(missing_docs)]
// `!(x > 0.0)` is deliberate throughout: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod config;
pub mod error;
pub mod firmware;
pub mod model;
pub mod physics;
pub mod run;
pub mod scenarios;
pub mod sensing;

// The modules at their old paths (`dany_sim::world`, `dany_sim::walk`, ...).
pub use physics::{floor, planar, world};
pub use run::{controller, log};
pub use scenarios::{balance, recovery, walk, walk_sagittal};

pub use controller::{ControlInput, Controller, HoldPose, Imu, NoController};
pub use error::{Error, Result};
pub use floor::{Floor, TiltAxis};
pub use log::Log;
pub use model::{JOINT_NAMES, Robot};
pub use physics::core::{Physics, RobotSim};
pub use planar::{PlanarSimulation, Plane};
pub use run::{RobotVariation, RunStats, SimConfig};
pub use sensing::SensorModel;
pub use world::{JointModel, Push, Simulation};
