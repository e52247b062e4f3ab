//! # dany-sim
//!
//! The Dany walker simulator (placeholder until the simulator work lands).
#![warn(missing_docs)]

/// Errors of the simulator.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An error from the core math.
    #[error(transparent)]
    Core(#[from] dany_core::Error),
}
