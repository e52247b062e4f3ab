//! # dany-core
//!
//! The math of the thesis chapter "Robot's walking" (the *Dany walker* biped), with no
//! I/O: the incremental fuzzy PD balance controller and its baselines ([`fuzzy`],
//! [`control`]), the zero moment point and the support polygon ([`zmp`]), the cubic
//! walking trajectories ([`trajectory`]) and the leg kinematics ([`kinematics`]).
//!
//! Equation numbers such as \[4.44\] are the chapter's. Units are SI everywhere:
//! metres \[m\], seconds \[s\], radians \[rad\], newtons \[N\], newton-metres \[N·m\].
//!
//! Every per-tick path (a controller step, a ZMP estimate, a trajectory sample, an
//! inverse-kinematics solve) is deterministic and allocates nothing. Without the
//! default `std` feature the crate is `no_std`; the `alloc` feature adds the general
//! fuzzy engine, rule parsing, look-up tables and dynamically sized state-space models.
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;

// The unit tests run on a host with std even when the crate is built `no_std`
// (`cargo test -p dany-core --no-default-features --lib`): they may format messages.
#[cfg(test)]
extern crate std;

#[cfg(test)]
#[allow(unused_imports)]
pub(crate) mod test_prelude {
    pub use std::string::{String, ToString};
}

pub mod control;
pub mod error;
pub mod fuzzy;
pub mod kinematics;
pub mod math;
pub mod trajectory;
pub mod zmp;

pub use error::{Error, Interval, Result};

/// The linear algebra crate used in the public API (state-space matrices).
pub use nalgebra;
