//! The chapter's single-support trajectories \[4.52\]–\[4.61\]: hip height, hip forward
//! position, swing-foot forward position and swing-foot height.
//!
//! Times are relative to the start of the step (the chapter's `t − kT`). Each piece
//! is HELD CONSTANT outside its phase: the position keeps its end value, velocity
//! and acceleration are 0 there.

use super::cubic::{Cubic, Derivative};
#[cfg(test)]
use crate::error::Error;
use crate::error::{Interval, Result, finite, positive};

fn in_open(parameter: &'static str, value: f64, min: f64, max: f64) -> Result<f64> {
    crate::error::in_range(parameter, value, Interval::open(min, max))
}

/// Parameters of the hip height cubic \[4.52\]–\[4.55\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HipHeightParams {
    /// Hip height at the start of single support, z_hs [m].
    pub z_hs: f64,
    /// Hip height at the end of single support, z_he [m].
    pub z_he: f64,
    /// Vertical hip velocity at the start, v_zhs [m/s] (printed "z_zhs" in \[4.53\], E8).
    pub v_zhs: f64,
    /// Vertical hip velocity at the end, v_zhe [m/s] (printed "z_zhe" in \[4.53\], E8).
    pub v_zhe: f64,
    /// Single-support period T_s [s], > 0.
    pub t_s: f64,
}

/// The hip height z_h(t) \[4.55\] over the single-support phase `[0, T_s]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HipHeight {
    cubic: Cubic,
}

impl HipHeight {
    /// Validates (`t_s > 0`, all finite, no overflow; errors name the chapter's symbol)
    /// and builds.
    pub fn new(p: HipHeightParams) -> Result<Self> {
        finite("z_hs", p.z_hs)?;
        finite("z_he", p.z_he)?;
        finite("v_zhs", p.v_zhs)?;
        finite("v_zhe", p.v_zhe)?;
        positive("t_s", p.t_s)?;
        Ok(Self {
            cubic: Cubic::hermite_unchecked(0.0, p.z_hs, p.v_zhs, p.t_s, p.z_he, p.v_zhe)
                .finite_over_piece("HipHeightParams")?,
        })
    }

    /// z_h [m], ż_h [m/s] or z̈_h [m/s²] at time `t` [s] from the step start \[4.55\].
    #[inline]
    pub fn eval(&self, t: f64, derivative: Derivative) -> f64 {
        self.cubic.eval(t, derivative)
    }
}

/// Parameters of the hip forward position \[4.56\]–\[4.57\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HipForwardParams {
    /// Hip x at the step start, x_hs [m].
    pub x_hs: f64,
    /// Hip x at T_1, x_hl [m].
    pub x_hl: f64,
    /// Hip x at T_p, x_he [m].
    pub x_he: f64,
    /// Hip x velocity at the step start, v_xhs [m/s].
    pub v_xhs: f64,
    /// Hip x velocity at T_p, v_xhe [m/s].
    pub v_xhe: f64,
    /// Hip x acceleration at the step start, a_0 [m/s²].
    pub a0: f64,
    /// End of the first piece T_1 [s], in (0, T_p).
    pub t1: f64,
    /// End of the second piece T_p [s], > 0.
    pub t_p: f64,
}

/// The hip forward position x_h(t) in two cubic pieces joined at T_1 \[4.56\]–\[4.57\].
///
/// First piece on `[0, T_1]` as printed: the cubic with x_hs, v_xhs, a_0 at 0 and x_hl
/// at T_1. Second piece on `[T_1, T_p]`, departing from the printed \[4.57\] (erratum
/// E8, which drops the end-velocity term and names it v_x2): the cubic Hermite from
/// (x_hl, v_xhl) at T_1 to (x_he, v_xhe) at T_p, where v_xhl is the first piece's
/// velocity at T_1. Position and velocity are continuous at T_1; the acceleration in
/// general is not (the chapter's conditions \[4.56\] leave no freedom for it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HipForward {
    first: Cubic,
    second: Cubic,
}

impl HipForward {
    /// Validates (`t_p > 0`, `0 < t1 < t_p`, all finite, no overflow) and builds.
    pub fn new(p: HipForwardParams) -> Result<Self> {
        finite("x_hs", p.x_hs)?;
        finite("x_hl", p.x_hl)?;
        finite("x_he", p.x_he)?;
        finite("v_xhs", p.v_xhs)?;
        finite("v_xhe", p.v_xhe)?;
        finite("a0", p.a0)?;
        positive("t_p", p.t_p)?;
        in_open("t1", p.t1, 0.0, p.t_p)?;
        Self::build(p).finite_over_pieces("HipForwardParams")
    }

    /// `Ok(self)` when neither piece overflows (see [`Cubic`]'s `finite_over_piece`).
    pub(crate) fn finite_over_pieces(self, parameter: &'static str) -> Result<Self> {
        self.first.finite_over_piece(parameter)?;
        self.second.finite_over_piece(parameter)?;
        Ok(self)
    }

    pub(crate) fn build(p: HipForwardParams) -> Self {
        let t1 = p.t1;
        let c3 = (p.x_hl - p.x_hs - p.v_xhs * t1 - 0.5 * p.a0 * t1 * t1) / (t1 * t1 * t1);
        let first = Cubic::from_coefficients(0.0, t1, [p.x_hs, p.v_xhs, 0.5 * p.a0, c3]);
        let v_xhl = first.velocity(t1);
        let second = Cubic::hermite_unchecked(t1, p.x_hl, v_xhl, p.t_p, p.x_he, p.v_xhe);
        Self { first, second }
    }

    /// The velocity v_xhl at T_1 [m/s] (the first piece's, E8).
    pub fn v_xhl(&self) -> f64 {
        self.first.velocity(self.first.end())
    }

    /// x_h [m], ẋ_h [m/s] or ẍ_h [m/s²] at time `t` [s] from the step start \[4.57\].
    /// At exactly T_1 the first piece is used (so the acceleration there is its one).
    #[inline]
    pub fn eval(&self, t: f64, derivative: Derivative) -> f64 {
        if t <= self.first.end() {
            self.first.eval(t, derivative)
        } else {
            self.second.eval(t, derivative)
        }
    }
}

/// Parameters of the swing-foot forward position \[4.58\]–\[4.60\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootForwardParams {
    /// Foot x at lift-off, x_fs [m].
    pub x_fs: f64,
    /// Foot x at touch-down, x_fe [m].
    pub x_fe: f64,
    /// Single-support period T_s [s], > 0.
    pub t_s: f64,
}

/// The swing-foot forward position x_f(t) \[4.60\]: zero velocity at both ends \[4.58\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootForward {
    cubic: Cubic,
}

impl FootForward {
    /// Validates (`t_s > 0`, all finite, no overflow of the cubic) and builds.
    pub fn new(p: FootForwardParams) -> Result<Self> {
        finite("x_fs", p.x_fs)?;
        finite("x_fe", p.x_fe)?;
        positive("t_s", p.t_s)?;
        Ok(Self {
            cubic: Cubic::hermite_unchecked(0.0, p.x_fs, 0.0, p.t_s, p.x_fe, 0.0)
                .finite_over_piece("FootForwardParams")?,
        })
    }

    /// x_f [m], ẋ_f [m/s] or ẍ_f [m/s²] at time `t` [s] from the step start \[4.60\].
    #[inline]
    pub fn eval(&self, t: f64, derivative: Derivative) -> f64 {
        self.cubic.eval(t, derivative)
    }
}

/// Parameters of the swing-foot height \[4.59\], \[4.61\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootHeightParams {
    /// Foot height at lift-off, z_fs [m].
    pub z_fs: f64,
    /// Apex height z_fm [m], reached at T_m.
    pub z_fm: f64,
    /// Foot height at touch-down, z_fe [m].
    pub z_fe: f64,
    /// Time of the apex T_m [s], in (0, T_s).
    pub t_m: f64,
    /// Single-support period T_s [s], > 0.
    pub t_s: f64,
}

/// The swing-foot height z_f(t) \[4.61\]: two cubics with zero velocity at 0, T_m and
/// T_s. Position and velocity are continuous at T_m; the acceleration is continuous
/// there only when (z_fm − z_fs)/T_m² = (z_fm − z_fe)/(T_s − T_m)².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootHeight {
    rise: Cubic,
    fall: Cubic,
}

impl FootHeight {
    /// Validates (`t_s > 0`, `0 < t_m < t_s`, all finite, no overflow) and builds.
    pub fn new(p: FootHeightParams) -> Result<Self> {
        finite("z_fs", p.z_fs)?;
        finite("z_fm", p.z_fm)?;
        finite("z_fe", p.z_fe)?;
        positive("t_s", p.t_s)?;
        in_open("t_m", p.t_m, 0.0, p.t_s)?;
        Self::build(p).finite_over_pieces("FootHeightParams")
    }

    /// `Ok(self)` when neither piece overflows (see [`Cubic`]'s `finite_over_piece`).
    pub(crate) fn finite_over_pieces(self, parameter: &'static str) -> Result<Self> {
        self.rise.finite_over_piece(parameter)?;
        self.fall.finite_over_piece(parameter)?;
        Ok(self)
    }

    pub(crate) fn build(p: FootHeightParams) -> Self {
        Self {
            rise: Cubic::hermite_unchecked(0.0, p.z_fs, 0.0, p.t_m, p.z_fm, 0.0),
            fall: Cubic::hermite_unchecked(p.t_m, p.z_fm, 0.0, p.t_s, p.z_fe, 0.0),
        }
    }

    /// z_f [m], ż_f [m/s] or z̈_f [m/s²] at time `t` [s] from the step start \[4.61\].
    #[inline]
    pub fn eval(&self, t: f64, derivative: Derivative) -> f64 {
        if t <= self.rise.end() {
            self.rise.eval(t, derivative)
        } else {
            self.fall.eval(t, derivative)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Derivative::*;

    #[test]
    fn hip_x_e8_end_conditions() {
        let p = HipForwardParams {
            x_hs: 0.0,
            x_hl: 0.02,
            x_he: 0.05,
            v_xhs: 0.01,
            v_xhe: 0.03,
            a0: 0.1,
            t1: 0.3,
            t_p: 0.8,
        };
        let h = HipForward::new(p).unwrap();
        assert!((h.eval(0.0, Position) - 0.0).abs() < 1e-15);
        assert!((h.eval(0.0, Velocity) - 0.01).abs() < 1e-15);
        assert!((h.eval(0.0, Acceleration) - 0.1).abs() < 1e-15);
        assert!((h.eval(0.3, Position) - 0.02).abs() < 1e-15);
        assert!((h.eval(0.8, Position) - 0.05).abs() < 1e-15);
        assert!((h.eval(0.8, Velocity) - 0.03).abs() < 1e-14);
    }

    #[test]
    fn errors_name_the_symbol() {
        let p = FootHeightParams {
            z_fs: 0.0,
            z_fm: 0.01,
            z_fe: 0.0,
            t_m: 0.9,
            t_s: 0.8,
        };
        assert!(matches!(
            FootHeight::new(p),
            Err(Error::OutOfRange {
                parameter: "t_m",
                ..
            })
        ));
        let p = HipHeightParams {
            z_hs: 0.2,
            z_he: 0.2,
            v_zhs: 0.0,
            v_zhe: 0.0,
            t_s: 0.0,
        };
        assert!(matches!(
            HipHeight::new(p),
            Err(Error::OutOfRange {
                parameter: "t_s",
                ..
            })
        ));
    }

    /// Regression: positions near f64::MAX or a subnormal T_s passed validation and the
    /// trajectories evaluated to NaN; each constructor now rejects them.
    #[test]
    fn overflowing_trajectories_are_rejected() {
        let bad = |r: Result<()>| assert!(matches!(r, Err(Error::Invalid { .. })), "{r:?}");
        bad(FootForward::new(FootForwardParams {
            x_fs: 1e308,
            x_fe: 0.03,
            t_s: 0.8,
        })
        .map(|_| ()));
        bad(FootForward::new(FootForwardParams {
            x_fs: 0.0,
            x_fe: 0.03,
            t_s: 1e-320,
        })
        .map(|_| ()));
        bad(FootHeight::new(FootHeightParams {
            z_fs: 0.0,
            z_fm: 1e308,
            z_fe: 0.0,
            t_m: 0.4,
            t_s: 0.8,
        })
        .map(|_| ()));
        bad(HipHeight::new(HipHeightParams {
            z_hs: -1e308,
            z_he: 0.2,
            v_zhs: 0.0,
            v_zhe: 0.0,
            t_s: 0.8,
        })
        .map(|_| ()));
        bad(HipForward::new(HipForwardParams {
            x_hs: 0.0,
            x_hl: 0.01,
            x_he: 0.02,
            v_xhs: 0.0,
            v_xhe: 0.0,
            a0: 0.0,
            t1: 1e-320,
            t_p: 0.8,
        })
        .map(|_| ()));
    }
}
