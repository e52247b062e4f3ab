//! # dany-robot
//!
//! From the simulator to the robot. The Dany walker's servos sit on a Dynamixel
//! protocol 2.0 bus and its six foot force sensors (plus an IMU) on a small sensor
//! board with its own serial line. This crate holds:
//!
//! - [`file`]: the robot file (`robot.toml`): the ports, each joint's servo id, direction,
//!   zero offset and limits, the sensor order and calibration, the loop period and what to
//!   do on a stop;
//! - [`board`]: the sensor board's binary frame (documented in `docs/hardware.md`, with a
//!   reference board-side implementation in C under `board/`);
//! - [`dxl`]: the *servo* end of Dynamixel protocol 2.0 (instruction parsing, status
//!   packets, an XL330 control table), written independently of the host side;
//! - [`bus`]: the *host* end: the servo bus through the `rustypot` crate and the sensor
//!   board through `serialport`;
//! - [`hardware`]: the fixed-period loop that runs the simulator's controllers (the same
//!   [`dany_sim::Controller`] trait, so a controller cannot tell a simulated robot from a
//!   real one) against the bus and the board, its stop conditions, its log and the
//!   offline replay of a log;
//! - [`virtual_robot`]: the 3D simulator served in real time on pseudo-terminals: it
//!   answers as the servos and the sensor board do, so the host loop is tested end to end
//!   packet by packet without hardware.
//!
//! Units are SI: \[m\], \[s\], \[rad\], \[N\].
#![warn(missing_docs)]
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod board;
pub mod bus;
pub mod crc;
pub mod dxl;
pub mod error;
pub mod file;
pub mod hardware;
pub mod virtual_robot;

pub use error::{Error, Result};
pub use file::RobotFile;
