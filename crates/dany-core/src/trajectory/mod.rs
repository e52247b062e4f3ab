//! Walking trajectories (chapter section 5.6, \[4.45\]–\[4.61\]).
//!
//! - [`interpolate`](mod@interpolate): polynomial interpolation through n + 1 points
//!   \[4.45\]–\[4.51\] (Newton / Björck–Pereyra, not a Vandermonde inverse), Horner evaluation;
//! - [`cubic`]: one cubic piece, [`Derivative`];
//! - [`single_support`]: hip height \[4.55\], hip forward position \[4.56\]–\[4.57\]
//!   (erratum E8), swing-foot forward \[4.60\] and height \[4.61\];
//! - [`gait`]: a whole walk of N alternating steps with double-support joins, lateral
//!   weight shift and the planned ZMP set point;
//! - `preview` (feature `alloc`): a dynamic walk from the ZMP, the cart-table model with
//!   preview control (beyond the chapter);
//! - `choose` (feature `alloc`): choosing among candidate gaits by the ZMP criterion
//!   (section 5.6, implementation step 3).
//!
//! Times of the single-support pieces are relative to the step start (`t − kT`).

#[cfg(feature = "alloc")]
pub mod choose;
pub mod cubic;
pub mod gait;
pub mod interpolate;
#[cfg(feature = "alloc")]
pub mod preview;
pub mod single_support;

#[cfg(feature = "alloc")]
pub use choose::{
    CandidateOutcome, ChooseOptions, GaitCandidate, GaitChoice, Rejection, ZmpTrace, choose_gait,
    gait_zmp,
};
pub use cubic::{Cubic, Derivative};
pub use gait::{Gait, GaitParams, GaitSample, MAX_GRID_SAMPLES, Phase};
#[cfg(feature = "alloc")]
pub use interpolate::interpolate_vec;
pub use interpolate::{evaluate, interpolate};
#[cfg(feature = "alloc")]
pub use preview::{CartTable, PreviewController, PreviewGait, PreviewGaitParams, PreviewParams};
pub use single_support::{
    FootForward, FootForwardParams, FootHeight, FootHeightParams, HipForward, HipForwardParams,
    HipHeight, HipHeightParams,
};
