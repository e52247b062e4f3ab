//! Classic control baselines for the fuzzy PD (section 5.5.1): P, PI, PD, PID
//! \[4.31\]–\[4.34\], full state feedback \[4.35\], and discrete linear state-space
//! plants \[4.24\]–\[4.27\] to simulate in tests and examples.

mod pid;
#[cfg(feature = "alloc")]
mod state_space;

pub use pid::{Pid, PidParams};
#[cfg(feature = "alloc")]
pub use state_space::{DiscreteStateSpace, StateFeedback};

use crate::error::Result;

/// The step interface shared by every single-input single-output controller here
/// (the fuzzy PD, its accumulating form, and the PID family), so that a balance loop
/// or a test can swap them.
pub trait Controller {
    /// One controller tick: the output for this set point and measurement.
    /// Errors on non-finite input, leaving the state unchanged.
    fn step(&mut self, setpoint: f64, measured: f64) -> Result<f64>;
    /// Back to the state after construction.
    fn reset(&mut self);
}
