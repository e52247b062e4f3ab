//! Membership functions μ(x) ∈ \[0, 1\].

use crate::error::{Error, Result, finite};
use crate::math;

/// A membership function of a linguistic term.
///
/// All are piecewise linear except [`MembershipFunction::Gaussian`]; the engine's
/// centroid defuzzifier is exact for the piecewise-linear ones.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MembershipFunction {
    /// Saturating ramp rising from 0 at `start` to 1 at `end`, clipped to \[0, 1\]
    /// outside: the chapter's positive terms ep, rp of \[4.39\] with `start = -L`,
    /// `end = L`: μ = (L + x) / 2L.
    RampUp {
        /// Where μ starts to rise from 0.
        start: f64,
        /// Where μ reaches 1.
        end: f64,
    },
    /// Saturating ramp falling from 1 at `start` to 0 at `end`, clipped to \[0, 1\]:
    /// the chapter's negative terms en, rn of \[4.39\] with `start = -L`, `end = L`:
    /// μ = (L − x) / 2L.
    RampDown {
        /// Where μ starts to fall from 1.
        start: f64,
        /// Where μ reaches 0.
        end: f64,
    },
    /// Triangle with feet at `a`, `c` and apex (μ = 1) at `b`; `a <= b <= c`.
    Triangle {
        /// Left foot.
        a: f64,
        /// Apex.
        b: f64,
        /// Right foot.
        c: f64,
    },
    /// Trapezoid rising on `[a, b]`, 1 on `[b, c]`, falling on `[c, d]`.
    Trapezoid {
        /// Left foot.
        a: f64,
        /// Left shoulder.
        b: f64,
        /// Right shoulder.
        c: f64,
        /// Right foot.
        d: f64,
    },
    /// Gaussian exp(−(x − mean)² / 2σ²).
    Gaussian {
        /// Centre.
        mean: f64,
        /// Standard deviation, > 0.
        sigma: f64,
    },
    /// A singleton: μ = 1 at `x` and 0 elsewhere. As an output term it is the crisp
    /// value weighted by the centre of gravity \[4.43\].
    Singleton {
        /// The point.
        x: f64,
    },
}

impl MembershipFunction {
    /// Checks the parameters: finite, ordered, widths > 0 where a width divides, and
    /// the span from the first to the last point finite (no overflow of f64).
    pub fn validate(&self) -> Result<()> {
        let ordered = |names: &'static str, v: &[f64]| -> Result<()> {
            for &x in v {
                finite(names, x)?;
            }
            if !v.windows(2).all(|w| w[0] <= w[1]) {
                Err(Error::Invalid {
                    parameter: names,
                    message: "points must be in non-decreasing order",
                })
            } else if v.len() > 1 && !(v[v.len() - 1] - v[0]).is_finite() {
                // The degrees divide by these widths: an infinite one made every degree 0.
                Err(Error::Invalid {
                    parameter: names,
                    message: "the span from the first to the last point overflows f64",
                })
            } else {
                Ok(())
            }
        };
        match *self {
            Self::RampUp { start, end } | Self::RampDown { start, end } => {
                ordered("ramp (start, end)", &[start, end])?;
                if start == end {
                    return Err(Error::Invalid {
                        parameter: "ramp (start, end)",
                        message: "start and end must differ",
                    });
                }
                Ok(())
            }
            Self::Triangle { a, b, c } => ordered("triangle (a, b, c)", &[a, b, c]),
            Self::Trapezoid { a, b, c, d } => ordered("trapezoid (a, b, c, d)", &[a, b, c, d]),
            Self::Gaussian { mean, sigma } => {
                finite("gaussian mean", mean)?;
                crate::error::positive("gaussian sigma", sigma).map(|_| ())
            }
            Self::Singleton { x } => finite("singleton x", x).map(|_| ()),
        }
    }

    /// The membership degree μ(x) ∈ \[0, 1\].
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        match *self {
            Self::RampUp { start, end } => ((x - start) / (end - start)).clamp(0.0, 1.0),
            Self::RampDown { start, end } => ((end - x) / (end - start)).clamp(0.0, 1.0),
            Self::Triangle { a, b, c } => {
                if x < a || x > c {
                    0.0
                } else if x < b {
                    (x - a) / (b - a)
                } else if x > b {
                    (c - x) / (c - b)
                } else {
                    1.0
                }
            }
            Self::Trapezoid { a, b, c, d } => {
                if x < a || x > d {
                    0.0
                } else if x < b {
                    (x - a) / (b - a)
                } else if x > c {
                    (d - x) / (d - c)
                } else {
                    1.0
                }
            }
            Self::Gaussian { mean, sigma } => {
                let z = (x - mean) / sigma;
                math::exp(-0.5 * z * z)
            }
            Self::Singleton { x: p } => {
                if x == p {
                    1.0
                } else {
                    0.0
                }
            }
        }
    }

    /// The points where the function's slope changes (empty for a gaussian); used by
    /// the exact centroid. Returns how many of `out` were written (at most 4).
    pub fn knots(&self, out: &mut [f64; 4]) -> usize {
        match *self {
            Self::RampUp { start, end } | Self::RampDown { start, end } => {
                out[0] = start;
                out[1] = end;
                2
            }
            Self::Triangle { a, b, c } => {
                out[..3].copy_from_slice(&[a, b, c]);
                3
            }
            Self::Trapezoid { a, b, c, d } => {
                out.copy_from_slice(&[a, b, c, d]);
                4
            }
            Self::Gaussian { .. } => 0,
            Self::Singleton { x } => {
                out[0] = x;
                1
            }
        }
    }

    /// Whether the function is piecewise linear (all but the gaussian).
    pub fn is_piecewise_linear(&self) -> bool {
        !matches!(self, Self::Gaussian { .. })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[allow(unused_imports)]
    use crate::test_prelude::*;

    #[test]
    fn ramps_are_the_chapter_memberships_4_39() {
        let l = 0.7;
        let ep = MembershipFunction::RampUp { start: -l, end: l };
        let en = MembershipFunction::RampDown { start: -l, end: l };
        for &e in &[-0.7, -0.3, 0.0, 0.2, 0.69] {
            assert!((ep.eval(e) - (l + e) / (2.0 * l)).abs() < 1e-15);
            assert!((en.eval(e) - (l - e) / (2.0 * l)).abs() < 1e-15);
        }
        // clipped outside ±L
        assert_eq!(ep.eval(5.0), 1.0);
        assert_eq!(ep.eval(-5.0), 0.0);
        assert_eq!(en.eval(5.0), 0.0);
        assert_eq!(en.eval(-5.0), 1.0);
    }

    #[test]
    fn triangle_trapezoid_gaussian_values() {
        let t = MembershipFunction::Triangle {
            a: 0.0,
            b: 1.0,
            c: 3.0,
        };
        assert_eq!(t.eval(0.5), 0.5);
        assert_eq!(t.eval(2.0), 0.5);
        assert_eq!(t.eval(1.0), 1.0);
        assert_eq!(t.eval(-1.0), 0.0);
        let z = MembershipFunction::Trapezoid {
            a: 0.0,
            b: 1.0,
            c: 2.0,
            d: 4.0,
        };
        assert_eq!(z.eval(1.5), 1.0);
        assert_eq!(z.eval(3.0), 0.5);
        let g = MembershipFunction::Gaussian {
            mean: 1.0,
            sigma: 2.0,
        };
        assert!((g.eval(3.0) - (-0.5f64).exp()).abs() < 1e-15);
        // degenerate (crisp) triangle edge: apex equal to a foot
        let r = MembershipFunction::Triangle {
            a: 0.0,
            b: 0.0,
            c: 1.0,
        };
        assert_eq!(r.eval(0.0), 1.0);
    }

    #[test]
    fn validation_names_the_parameter() {
        let bad = MembershipFunction::Triangle {
            a: 1.0,
            b: 0.0,
            c: 2.0,
        };
        let msg = bad.validate().unwrap_err().to_string();
        assert!(msg.contains("triangle"), "{msg}");
        assert!(
            MembershipFunction::Gaussian {
                mean: 0.0,
                sigma: 0.0
            }
            .validate()
            .is_err()
        );
        assert!(
            MembershipFunction::RampUp {
                start: f64::NAN,
                end: 1.0
            }
            .validate()
            .is_err()
        );
    }

    /// Regression: a ramp over ±f64::MAX/… had an infinite width, every degree was
    /// (x − start)/inf = 0 and the engine silently returned its default.
    #[test]
    fn an_overflowing_span_is_rejected() {
        let big = 1e308;
        for mf in [
            MembershipFunction::RampUp {
                start: -big,
                end: big,
            },
            MembershipFunction::Triangle {
                a: -big,
                b: 0.0,
                c: big,
            },
        ] {
            assert!(
                matches!(mf.validate(), Err(Error::Invalid { .. })),
                "{mf:?}"
            );
        }
        assert!(
            MembershipFunction::RampUp {
                start: -1e307,
                end: 1e307
            }
            .validate()
            .is_ok()
        );
    }
}
