//! One cubic piece of a trajectory and the derivative selector.

use crate::error::{Error, Interval, Result, finite};

/// Which derivative of a trajectory to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Derivative {
    /// Position [m].
    Position,
    /// Velocity [m/s].
    Velocity,
    /// Acceleration [m/s²].
    Acceleration,
}

impl Derivative {
    /// From the order 0, 1 or 2 (anything else is [`Error::OutOfRange`] on `derivative`).
    pub fn from_order(order: u32) -> Result<Self> {
        match order {
            0 => Ok(Self::Position),
            1 => Ok(Self::Velocity),
            2 => Ok(Self::Acceleration),
            _ => Err(Error::OutOfRange {
                parameter: "derivative",
                value: order as f64,
                accepted: Interval::closed(0.0, 2.0),
            }),
        }
    }
}

/// A cubic `p(t) = c0 + c1 s + c2 s² + c3 s³`, `s = t − t0`, on `[t0, t1]` \[4.54\],
/// HELD CONSTANT outside: before `t0` the position is `p(t0)` and after `t1` it is
/// `p(t1)`, with velocity and acceleration 0 there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cubic {
    t0: f64,
    t1: f64,
    c: [f64; 4],
}

impl Cubic {
    /// The cubic Hermite piece from position `p0` [m] and velocity `v0` [m/s] at `t0` [s]
    /// to `p1`, `v1` at `t1` [s] (`t1 > t0`, all finite, and the piece must not overflow
    /// f64, see [`Error::Invalid`]). This is the closed form of
    /// \[4.55\]: `c2 = (3(p1 − p0) − (2v0 + v1)h)/h²`, `c3 = (2(p0 − p1) + (v0 + v1)h)/h³`.
    pub fn hermite(t0: f64, p0: f64, v0: f64, t1: f64, p1: f64, v1: f64) -> Result<Self> {
        finite("t0", t0)?;
        finite("t1", t1)?;
        finite("p0", p0)?;
        finite("v0", v0)?;
        finite("p1", p1)?;
        finite("v1", v1)?;
        if t1 <= t0 {
            return Err(Error::OutOfRange {
                parameter: "t1",
                value: t1,
                accepted: Interval::open(t0, f64::INFINITY),
            });
        }
        Self::hermite_unchecked(t0, p0, v0, t1, p1, v1).finite_over_piece("p0, v0, p1, v1")
    }

    /// [`Cubic::hermite`] for callers that have validated their numbers.
    #[inline]
    pub(crate) fn hermite_unchecked(t0: f64, p0: f64, v0: f64, t1: f64, p1: f64, v1: f64) -> Self {
        let h = t1 - t0;
        let c2 = (3.0 * (p1 - p0) - (2.0 * v0 + v1) * h) / (h * h);
        let c3 = (2.0 * (p0 - p1) + (v0 + v1) * h) / (h * h * h);
        Self {
            t0,
            t1,
            c: [p0, v0, c2, c3],
        }
    }

    /// A cubic from its coefficients in local time `s = t − t0` on `[t0, t1]`.
    pub(crate) fn from_coefficients(t0: f64, t1: f64, c: [f64; 4]) -> Self {
        Self { t0, t1, c }
    }

    /// `Ok(self)` when the piece and its first two derivatives stay finite over
    /// `[t0, t1]` (so do Horner's intermediate sums), else [`Error::Invalid`] on
    /// `parameter`. Finite end conditions can still overflow: positions near f64::MAX
    /// or a piece of subnormal duration (1/h³).
    pub(crate) fn finite_over_piece(self, parameter: &'static str) -> Result<Self> {
        let h = (self.t1 - self.t0).max(1.0);
        let bound = self
            .c
            .iter()
            .rev()
            .fold(0.0_f64, |acc, &c| acc * h + c.abs());
        // 6·c3 is the largest coefficient factor (in the acceleration).
        if (6.0 * bound).is_finite() {
            Ok(self)
        } else {
            Err(Error::Invalid {
                parameter,
                message: "the cubic overflows f64: positions or velocities too large \
                          for the durations (or a duration too short)",
            })
        }
    }

    /// Start time [s].
    pub fn start(&self) -> f64 {
        self.t0
    }

    /// End time [s].
    pub fn end(&self) -> f64 {
        self.t1
    }

    /// Coefficients `c0..c3` in local time `s = t − t0`.
    pub fn coefficients(&self) -> [f64; 4] {
        self.c
    }

    /// Position [m] (or the piece's unit), velocity [/s] or acceleration [/s²] at `t` [s];
    /// held constant outside `[t0, t1]` (see the type's documentation).
    #[inline]
    pub fn eval(&self, t: f64, derivative: Derivative) -> f64 {
        let [c0, c1, c2, c3] = self.c;
        if t < self.t0 {
            return match derivative {
                Derivative::Position => c0,
                _ => 0.0,
            };
        }
        let outside = t > self.t1;
        let s = if outside {
            self.t1 - self.t0
        } else {
            t - self.t0
        };
        match derivative {
            Derivative::Position => c0 + s * (c1 + s * (c2 + s * c3)),
            _ if outside => 0.0,
            Derivative::Velocity => c1 + s * (2.0 * c2 + s * 3.0 * c3),
            Derivative::Acceleration => 2.0 * c2 + 6.0 * c3 * s,
        }
    }

    /// Position at `t` [s].
    #[inline]
    pub fn position(&self, t: f64) -> f64 {
        self.eval(t, Derivative::Position)
    }

    /// Velocity at `t` [s] (0 outside the piece).
    #[inline]
    pub fn velocity(&self, t: f64) -> f64 {
        self.eval(t, Derivative::Velocity)
    }

    /// Acceleration at `t` [s] (0 outside the piece).
    #[inline]
    pub fn acceleration(&self, t: f64) -> f64 {
        self.eval(t, Derivative::Acceleration)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_end_conditions_and_hold() {
        let c = Cubic::hermite(1.0, 0.2, -0.3, 3.0, 1.5, 0.7).unwrap();
        assert!((c.position(1.0) - 0.2).abs() < 1e-14);
        assert!((c.velocity(1.0) + 0.3).abs() < 1e-14);
        assert!((c.position(3.0) - 1.5).abs() < 1e-14);
        assert!((c.velocity(3.0) - 0.7).abs() < 1e-14);
        assert_eq!(c.position(0.0), 0.2);
        assert_eq!(c.velocity(0.0), 0.0);
        assert!((c.position(9.0) - 1.5).abs() < 1e-14);
        assert_eq!(c.acceleration(9.0), 0.0);
    }

    #[test]
    fn bad_interval() {
        assert!(matches!(
            Cubic::hermite(1.0, 0.0, 0.0, 1.0, 1.0, 0.0),
            Err(Error::OutOfRange {
                parameter: "t1",
                ..
            })
        ));
        assert!(Derivative::from_order(3).is_err());
    }

    /// Regression: finite end conditions with an overflowing cubic (positions near
    /// f64::MAX, or a subnormal duration, 1/h³ = inf) evaluated to NaN; now an error.
    #[test]
    fn overflowing_pieces_are_rejected() {
        assert!(matches!(
            Cubic::hermite(0.0, 1e308, 0.0, 0.8, 0.0, 0.0),
            Err(Error::Invalid { .. })
        ));
        assert!(matches!(
            Cubic::hermite(0.0, 0.0, 0.0, 1e-320, 1.0, 0.0),
            Err(Error::Invalid { .. })
        ));
        // A long, large but finite piece is fine: p(t1) = p1.
        let c = Cubic::hermite(0.0, 1e150, 0.0, 1e50, -1e150, 0.0).unwrap();
        assert_eq!(c.position(1e50), -1e150);
    }
}
