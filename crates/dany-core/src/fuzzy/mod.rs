//! Fuzzy logic: the chapter's incremental fuzzy PD balance controller (section 5.5.4,
//! \[4.36\]–\[4.44\]) and the general inference engine it is an instance of.
//!
//! - [`membership`]: membership functions, including the saturating ramps of \[4.39\];
//! - [`operators`]: t-norms (Zadeh min \[4.42\], product, Lukasiewicz), s-norms (max,
//!   probabilistic sum, bounded sum = Lukasiewicz OR \[4.41\]) and implications
//!   (Mamdani min \[4.40\], product);
//! - [`closed_form`]: the 4-rule controller in closed form over its 20 input regions
//!   \[4.44\], and the same four rules evaluated directly with \[4.39\]–\[4.43\];
//! - [`incremental`]: the stateful incremental fuzzy PD controller (error \[4.37\], rate
//!   \[4.38\], incremental output gain \[4.36\]);
//! - `engine` (feature `alloc`): rule bases as data, rules parsed from text;
//! - `surface` (feature `alloc`): the control surface as a look-up table (section 5.5.1).

pub mod closed_form;
#[cfg(feature = "alloc")]
pub mod engine;
pub mod incremental;
pub mod membership;
pub mod operators;
#[cfg(feature = "alloc")]
pub mod surface;

pub use closed_form::{
    Region, fuzzy_pd, fuzzy_pd_by_region, fuzzy_pd_checked, fuzzy_pd_region, fuzzy_pd_rules_direct,
};
#[cfg(feature = "alloc")]
pub use engine::{Defuzzifier, Engine, Explanation, Rule, Term, Variable, fuzzy_pd_rules};
pub use incremental::{FuzzyPd, FuzzyPdActuator, FuzzyPdParams, RampMode};
pub use membership::MembershipFunction;
pub use operators::{Implication, SNorm, TNorm};
#[cfg(feature = "alloc")]
pub use surface::{ControlSurface, MAX_OVERSAMPLE};
