//! The one error type of dany-core, and the checks that produce it.

use core::fmt;

#[cfg(feature = "alloc")]
use alloc::string::String;

/// A result whose error is [`Error`].
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// An interval of accepted values, printed the mathematical way: `(0, 0.8]`, `[0, inf)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower bound (may be `-inf`).
    pub min: f64,
    /// Upper bound (may be `inf`).
    pub max: f64,
    /// Whether `min` itself is accepted.
    pub min_inclusive: bool,
    /// Whether `max` itself is accepted.
    pub max_inclusive: bool,
}

impl Interval {
    /// The open interval `(min, max)`.
    pub const fn open(min: f64, max: f64) -> Self {
        Self {
            min,
            max,
            min_inclusive: false,
            max_inclusive: false,
        }
    }
    /// The closed interval `[min, max]`.
    pub const fn closed(min: f64, max: f64) -> Self {
        Self {
            min,
            max,
            min_inclusive: true,
            max_inclusive: true,
        }
    }
    /// `(min, max]`.
    pub const fn open_closed(min: f64, max: f64) -> Self {
        Self {
            min,
            max,
            min_inclusive: false,
            max_inclusive: true,
        }
    }
    /// `[min, max)`.
    pub const fn closed_open(min: f64, max: f64) -> Self {
        Self {
            min,
            max,
            min_inclusive: true,
            max_inclusive: false,
        }
    }
    /// `(0, inf)`: strictly positive.
    pub const POSITIVE: Self = Self::open(0.0, f64::INFINITY);
    /// `[0, inf)`: non-negative.
    pub const NON_NEGATIVE: Self = Self::closed_open(0.0, f64::INFINITY);

    /// Whether `value` lies in the interval (NaN never does).
    pub fn contains(&self, value: f64) -> bool {
        let above = if self.min_inclusive {
            value >= self.min
        } else {
            value > self.min
        };
        let below = if self.max_inclusive {
            value <= self.max
        } else {
            value < self.max
        };
        above && below
    }
}

impl fmt::Display for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let open = if self.min_inclusive { '[' } else { '(' };
        let close = if self.max_inclusive { ']' } else { ')' };
        write!(f, "{open}{}, {}{close}", self.min, self.max)
    }
}

/// Everything that can go wrong in dany-core. Each variant names the parameter at
/// fault and what would have been accepted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is outside its accepted interval.
    #[error("{parameter} = {value} is out of range: accepted {accepted}")]
    OutOfRange {
        /// The parameter's name, as in the API.
        parameter: &'static str,
        /// The value given.
        value: f64,
        /// The values accepted.
        accepted: Interval,
    },
    /// A number is NaN or infinite.
    #[error("{parameter} must be a finite number, got {value}")]
    NotFinite {
        /// The parameter's name, as in the API.
        parameter: &'static str,
        /// The value given.
        value: f64,
    },
    /// Two inputs that must have matching lengths do not.
    #[error("{parameter} has length {found}, expected {expected}")]
    LengthMismatch {
        /// The parameter's name, as in the API.
        parameter: &'static str,
        /// The length needed.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// An input must not be empty.
    #[error("{parameter} must not be empty")]
    Empty {
        /// The parameter's name, as in the API.
        parameter: &'static str,
    },
    /// Interpolation nodes must be distinct (a Vandermonde system is singular otherwise, \[4.48\]).
    #[error(
        "interpolation nodes x[{first}] and x[{second}] are both {value}: nodes must be distinct"
    )]
    RepeatedNode {
        /// Index of the first of the two equal nodes.
        first: usize,
        /// Index of the second.
        second: usize,
        /// Their common value.
        value: f64,
    },
    /// An inverse-kinematics target the leg cannot reach.
    #[error(
        "{what} is out of reach: {distance:.4} m from the hip pitch joint, the leg reaches \
         [{min_reach:.4}, {max_reach:.4}] m ({excess:.4} m too {})",
        if .distance > .max_reach { "far" } else { "close" }
    )]
    Unreachable {
        /// What was asked for (for example "foot target").
        what: &'static str,
        /// Distance asked for [m].
        distance: f64,
        /// Shortest reachable distance [m].
        min_reach: f64,
        /// Longest reachable distance [m].
        max_reach: f64,
        /// How far outside the reachable band the target is [m].
        excess: f64,
    },
    /// There is no ZMP: the vertical load is below the minimum force.
    #[error(
        "no zero moment point: total vertical force {vertical_force} N is below the minimum {min_force} N"
    )]
    NoVerticalLoad {
        /// The total vertical force found [N].
        vertical_force: f64,
        /// The minimum accepted [N].
        min_force: f64,
    },
    /// Something is not well formed (a message explains what).
    #[error("{parameter}: {message}")]
    Invalid {
        /// The parameter's name, as in the API.
        parameter: &'static str,
        /// What is wrong.
        message: &'static str,
    },
    /// A rule of a fuzzy rule base could not be read.
    #[cfg(feature = "alloc")]
    #[error("rule {rule} `{text}`: {message} at word {word} (`{found}`)")]
    Rule {
        /// Index of the rule in the rule base.
        rule: usize,
        /// The rule's text.
        text: String,
        /// Index of the offending word (0-based).
        word: usize,
        /// The offending word (empty at the end of the text).
        found: String,
        /// What was expected there, or what is wrong.
        message: String,
    },
    /// A name that is not defined (a variable, a term, a joint).
    #[cfg(feature = "alloc")]
    #[error("unknown {kind} `{name}`; known: {known}")]
    Unknown {
        /// What kind of name ("input variable", "term", ...).
        kind: &'static str,
        /// The name given.
        name: String,
        /// The names that would have been valid, comma separated.
        known: String,
    },
}

/// Checks a number is finite.
#[inline]
pub fn finite(parameter: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NotFinite { parameter, value })
    }
}

/// Checks a number is finite and lies in `accepted`.
#[inline]
pub fn in_range(parameter: &'static str, value: f64, accepted: Interval) -> Result<f64> {
    finite(parameter, value)?;
    if accepted.contains(value) {
        Ok(value)
    } else {
        Err(Error::OutOfRange {
            parameter,
            value,
            accepted,
        })
    }
}

/// Checks a number is finite and strictly positive.
#[inline]
pub fn positive(parameter: &'static str, value: f64) -> Result<f64> {
    in_range(parameter, value, Interval::POSITIVE)
}

/// Checks a number is finite and not negative.
#[inline]
pub fn non_negative(parameter: &'static str, value: f64) -> Result<f64> {
    in_range(parameter, value, Interval::NON_NEGATIVE)
}

/// Checks two lengths match.
#[inline]
pub fn same_length(parameter: &'static str, expected: usize, found: usize) -> Result<()> {
    if expected == found {
        Ok(())
    } else {
        Err(Error::LengthMismatch {
            parameter,
            expected,
            found,
        })
    }
}
