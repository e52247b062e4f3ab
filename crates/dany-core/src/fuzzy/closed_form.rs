//! The chapter's 4-rule fuzzy PD controller in closed form \[4.44\], its 20 input
//! regions, and the same four rules evaluated directly with \[4.39\]–\[4.43\].
//!
//! Inputs are the *scaled* error E = Ge·error and rate R = Gr·rate; `l` is the
//! constant L of the memberships \[4.39\], with the output singletons at ±H and H = L.
//! The crisp output u\* lies in \[−L, L\].

use crate::error::{Result, finite, positive};
use crate::fuzzy::operators::{SNorm, TNorm};

/// The 20 input regions IC1–IC20 of \[4.44\] (Figure 5.14, missing from the text).
///
/// Inside the square |E| ≤ L, |R| ≤ L the diagonals and the axes cut eight
/// triangles; outside it come eight bands and four corners. The group-to-formula
/// map is the chapter's; the numbering inside each group is Dany's own:
///
/// | region | where | u\* |
/// |---|---|---|
/// | IC1 | 0 ≤ R ≤ E ≤ L | L(E+R) / 2(2L−\|E\|) |
/// | IC2 | 0 < −R ≤ E ≤ L | same |
/// | IC5 | −L ≤ E ≤ R ≤ 0, E < 0 | same |
/// | IC6 | 0 < R ≤ −E ≤ L | same |
/// | IC3 | 0 ≤ E < R ≤ L | L(E+R) / 2(2L−\|R\|) |
/// | IC4 | 0 < −E < R ≤ L | same |
/// | IC7 | −L ≤ R < E ≤ 0 | same |
/// | IC8 | 0 < E < −R ≤ L | same |
/// | IC9, IC10 | E > L; 0 ≤ R ≤ L, −L ≤ R < 0 | (L + R)/2 |
/// | IC11, IC12 | R > L; 0 ≤ E ≤ L, −L ≤ E < 0 | (L + E)/2 |
/// | IC13, IC14 | E < −L; 0 ≤ R ≤ L, −L ≤ R < 0 | (−L + R)/2 |
/// | IC15, IC16 | R < −L; 0 ≤ E ≤ L, −L ≤ E < 0 | (−L + E)/2 |
/// | IC17 | E > L, R > L | L |
/// | IC18 | E < −L, R > L | 0 |
/// | IC19 | E < −L, R < −L | −L |
/// | IC20 | E > L, R < −L | 0 |
///
/// On a boundary the region is the first in this order that contains it; the formulas
/// agree there because u\* is continuous.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
#[allow(missing_docs)]
pub enum Region {
    IC1 = 1,
    IC2,
    IC3,
    IC4,
    IC5,
    IC6,
    IC7,
    IC8,
    IC9,
    IC10,
    IC11,
    IC12,
    IC13,
    IC14,
    IC15,
    IC16,
    IC17,
    IC18,
    IC19,
    IC20,
}

impl Region {
    /// The region's number, 1–20.
    pub fn number(self) -> u8 {
        self as u8
    }
}

/// The crisp output u\* of the 4-rule fuzzy PD controller, in closed form \[4.44\].
///
/// `e` = Ge·error and `r` = Gr·rate are the scaled inputs, `l` = L = H > 0. With the
/// inputs clipped to ±L (the memberships saturate there), all 20 regions of \[4.44\]
/// are one expression, u\* = L(Ê + R̂) / 2(2L − max(|Ê|, |R̂|)), which this function
/// evaluates without branches (it vectorises). No checks: see [`fuzzy_pd_checked`].
#[inline(always)]
pub fn fuzzy_pd(e: f64, r: f64, l: f64) -> f64 {
    let ec = e.clamp(-l, l);
    let rc = r.clamp(-l, l);
    let m = ec.abs().max(rc.abs());
    let u = if l <= NO_OVERFLOW_L {
        // One division; L·(Ê + R̂) <= 2L² cannot overflow below this L.
        l * (ec + rc) / (2.0 * (2.0 * l - m))
    } else {
        // The same expression on inputs normalised by L (in [−1, 1]), so nothing
        // overflows for L up to f64::MAX (2L would). L is loop-invariant in a batch,
        // so the branch is taken the same way for every point.
        l * ((ec / l + rc / l) / (2.0 * (2.0 - m / l)))
    };
    // The clamp only removes rounding at the corners: |u*| <= L exactly.
    u.clamp(-l, l)
}

/// Below this L the direct form of [`fuzzy_pd`] cannot overflow (2L² < f64::MAX).
const NO_OVERFLOW_L: f64 = 1e150;

/// [`fuzzy_pd`] with its inputs checked: finite `e`, `r`, and `l > 0`.
pub fn fuzzy_pd_checked(e: f64, r: f64, l: f64) -> Result<f64> {
    finite("E", e)?;
    finite("R", r)?;
    positive("l", l)?;
    Ok(fuzzy_pd(e, r, l))
}

/// The region IC1–IC20 of \[4.44\] that holds the scaled inputs (see [`Region`]).
pub fn fuzzy_pd_region(e: f64, r: f64, l: f64) -> Result<Region> {
    finite("E", e)?;
    finite("R", r)?;
    positive("l", l)?;
    use Region::*;
    let inside_e = e.abs() <= l;
    let inside_r = r.abs() <= l;
    Ok(match (inside_e, inside_r) {
        (true, true) => {
            if r.abs() <= e.abs() && e != 0.0 {
                // E > 0: R = 0 is IC1's; E < 0: R = 0 is IC5's (first in the table).
                match (e > 0.0, if e > 0.0 { r >= 0.0 } else { r > 0.0 }) {
                    (true, true) => IC1,
                    (true, false) => IC2,
                    (false, false) => IC5,
                    (false, true) => IC6,
                }
            } else if e == 0.0 && r == 0.0 {
                IC1
            } else {
                // R > 0: E = 0 is IC3's; R < 0: E = 0 is IC7's (first in the table).
                match (r > 0.0, if r > 0.0 { e >= 0.0 } else { e > 0.0 }) {
                    (true, true) => IC3,
                    (true, false) => IC4,
                    (false, false) => IC7,
                    (false, true) => IC8,
                }
            }
        }
        (false, true) => match (e > 0.0, r >= 0.0) {
            (true, true) => IC9,
            (true, false) => IC10,
            (false, true) => IC13,
            (false, false) => IC14,
        },
        (true, false) => match (r > 0.0, e >= 0.0) {
            (true, true) => IC11,
            (true, false) => IC12,
            (false, true) => IC15,
            (false, false) => IC16,
        },
        (false, false) => match (e > 0.0, r > 0.0) {
            (true, true) => IC17,
            (false, true) => IC18,
            (false, false) => IC19,
            (true, false) => IC20,
        },
    })
}

/// The formula of \[4.44\] for `region`, as printed in the chapter (for the region of
/// the inputs it equals [`fuzzy_pd`]).
pub fn fuzzy_pd_by_region(e: f64, r: f64, l: f64, region: Region) -> f64 {
    use Region::*;
    match region {
        IC1 | IC2 | IC5 | IC6 => l * (e + r) / (2.0 * (2.0 * l - e.abs())),
        IC3 | IC4 | IC7 | IC8 => l * (e + r) / (2.0 * (2.0 * l - r.abs())),
        IC9 | IC10 => 0.5 * (l + r),
        IC11 | IC12 => 0.5 * (l + e),
        IC13 | IC14 => 0.5 * (-l + r),
        IC15 | IC16 => 0.5 * (-l + e),
        IC17 => l,
        IC19 => -l,
        IC18 | IC20 => 0.0,
    }
}

/// The four rules evaluated directly, the way the chapter derives \[4.44\]:
/// memberships \[4.39\] clipped to \[0, 1\], Zadeh AND \[4.42\], Mamdani implication
/// \[4.40\] on singleton consequents, R2 ∪ R3 by the Lukasiewicz OR \[4.41\], centre of
/// gravity over the singletons −H, 0, H \[4.43\], with H = L.
///
/// - R1: if error is ep and rate is rp then output is op
/// - R2: if error is ep and rate is rn then output is oz
/// - R3: if error is en and rate is rp then output is oz
/// - R4: if error is en and rate is rn then output is on
pub fn fuzzy_pd_rules_direct(e: f64, r: f64, l: f64) -> Result<f64> {
    finite("E", e)?;
    finite("R", r)?;
    positive("l", l)?;
    // (L ± x)/2L written as 1/2 ± x/2L: no overflow of 2L for L near f64::MAX.
    let mu = |x: f64, sign: f64| (0.5 + 0.5 * sign * (x / l)).clamp(0.0, 1.0);
    let (ep, en, rp, rn) = (mu(e, 1.0), mu(e, -1.0), mu(r, 1.0), mu(r, -1.0));
    let and = TNorm::Minimum;
    let r1 = and.apply(ep, rp);
    let r2 = and.apply(ep, rn);
    let r3 = and.apply(en, rp);
    let r4 = and.apply(en, rn);
    let zero = SNorm::BoundedSum.apply(r2, r3);
    let h = l;
    // The memberships of each input sum to 1, so r1 + zero + r4 >= 1/2: no 0/0.
    Ok((-h * r4 + 0.0 * zero + h * r1) / (r4 + zero + r1))
}

#[cfg(test)]
mod tests {
    use super::*;
    #[allow(unused_imports)]
    use crate::test_prelude::*;
    use proptest::prelude::*;

    fn region_strategy() -> impl Strategy<Value = (f64, f64, f64)> {
        (0.05f64..5.0).prop_flat_map(|l| (-4.0 * l..4.0 * l, -4.0 * l..4.0 * l, Just(l)))
    }

    #[test]
    fn printed_formula_per_region_matches_at_a_point_of_each_region() {
        let l = 1.0;
        let points = [
            (0.5, 0.2, Region::IC1),
            (0.5, -0.2, Region::IC2),
            (0.2, 0.5, Region::IC3),
            (-0.2, 0.5, Region::IC4),
            (-0.5, -0.2, Region::IC5),
            (-0.5, 0.2, Region::IC6),
            (-0.2, -0.5, Region::IC7),
            (0.2, -0.5, Region::IC8),
            // Boundaries: the first region of the table that holds the point.
            (0.5, 0.0, Region::IC1),
            (-0.5, 0.0, Region::IC5),
            (0.0, 0.5, Region::IC3),
            (0.0, -0.5, Region::IC7),
            (2.0, 0.5, Region::IC9),
            (2.0, -0.5, Region::IC10),
            (0.5, 2.0, Region::IC11),
            (-0.5, 2.0, Region::IC12),
            (-2.0, 0.5, Region::IC13),
            (-2.0, -0.5, Region::IC14),
            (0.5, -2.0, Region::IC15),
            (-0.5, -2.0, Region::IC16),
            (2.0, 2.0, Region::IC17),
            (-2.0, 2.0, Region::IC18),
            (-2.0, -2.0, Region::IC19),
            (2.0, -2.0, Region::IC20),
        ];
        let mut seen = [false; 21];
        for (e, r, want) in points {
            let got = fuzzy_pd_region(e, r, l).unwrap();
            assert_eq!(got, want, "({e}, {r})");
            seen[got.number() as usize] = true;
            let printed = fuzzy_pd_by_region(e, r, l, got);
            let direct = fuzzy_pd_rules_direct(e, r, l).unwrap();
            assert!(
                (printed - direct).abs() < 1e-15,
                "{got:?}: {printed} vs {direct}"
            );
            assert!((fuzzy_pd(e, r, l) - direct).abs() < 1e-15);
        }
        assert!(seen[1..].iter().all(|&s| s), "every region reached");
    }

    #[test]
    fn hand_computed_value() {
        // E = 0.3, R = 0.1, L = 1: R1 = 0.55, R4 = 0.35, R2 ∪ R3 = 0.45 + 0.35 = 0.8,
        // u* = (0.55 − 0.35) / 1.7.
        let want = 0.2 / 1.7;
        assert!((fuzzy_pd_rules_direct(0.3, 0.1, 1.0).unwrap() - want).abs() < 1e-15);
        assert!((fuzzy_pd(0.3, 0.1, 1.0) - want).abs() < 1e-15);
    }

    #[test]
    fn bad_input_is_an_error_naming_the_parameter() {
        assert!(
            fuzzy_pd_checked(f64::NAN, 0.0, 1.0)
                .unwrap_err()
                .to_string()
                .contains('E')
        );
        assert!(
            fuzzy_pd_region(0.0, f64::INFINITY, 1.0)
                .unwrap_err()
                .to_string()
                .contains('R')
        );
        let msg = fuzzy_pd_rules_direct(0.0, 0.0, 0.0)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("l = 0") && msg.contains("(0, inf)"), "{msg}");
        assert!(fuzzy_pd_checked(0.0, 0.0, -1.0).is_err());
    }

    proptest! {
        #[test]
        fn closed_form_equals_the_four_rules((e, r, l) in region_strategy()) {
            let direct = fuzzy_pd_rules_direct(e, r, l).unwrap();
            prop_assert!((fuzzy_pd(e, r, l) - direct).abs() <= 1e-12 * l);
            let region = fuzzy_pd_region(e, r, l).unwrap();
            prop_assert!((fuzzy_pd_by_region(e, r, l, region) - direct).abs() <= 1e-12 * l);
        }

        #[test]
        fn odd_bounded_monotone((e, r, l) in region_strategy(), de in 0.0f64..1.0, dr in 0.0f64..1.0) {
            let u = fuzzy_pd(e, r, l);
            prop_assert!((u + fuzzy_pd(-e, -r, l)).abs() <= 1e-15 * l);
            prop_assert!(u.abs() <= l);
            prop_assert!(fuzzy_pd(e + de * l, r, l) >= u - 1e-15 * l);
            prop_assert!(fuzzy_pd(e, r + dr * l, l) >= u - 1e-15 * l);
        }

        /// Continuity: a small step in the inputs makes a small step in u*; the
        /// surface is Lipschitz with constant ≤ 1 in each input (slope of (L+R)/2 is
        /// 1/2; inside the square the steepest slope is at the corners).
        #[test]
        fn continuous((e, r, l) in region_strategy(), t in -1.0f64..1.0, s in -1.0f64..1.0) {
            let h = 1e-7 * l;
            let du = (fuzzy_pd(e + t * h, r + s * h, l) - fuzzy_pd(e, r, l)).abs();
            prop_assert!(du <= 2.0 * h * (1.0 + 1e-6) + 1e-14 * l);
        }
    }

    /// Walk along every boundary between regions (the diagonals, the axes, the lines
    /// |E| = L and |R| = L) and check both sides agree.
    #[test]
    fn continuous_across_every_region_boundary() {
        let l = 0.8;
        let eps = 1e-9;
        let n = 400;
        for i in 0..=n {
            let s = -3.0 * l + 6.0 * l * i as f64 / n as f64;
            let lines: [(f64, f64, f64, f64); 6] = [
                (s, s, 1.0, -1.0),  // diagonal E = R, crossed along (1, -1)
                (s, -s, 1.0, 1.0),  // diagonal E = −R
                (0.0, s, 1.0, 0.0), // E = 0
                (s, 0.0, 0.0, 1.0), // R = 0
                (l, s, 1.0, 0.0),   // E = L
                (s, -l, 0.0, 1.0),  // R = −L
            ];
            for (e, r, de, dr) in lines {
                let a = fuzzy_pd(e - eps * de, r - eps * dr, l);
                let b = fuzzy_pd(e + eps * de, r + eps * dr, l);
                assert!((a - b).abs() < 1e-8, "jump at ({e}, {r}): {a} vs {b}");
                let ra = fuzzy_pd_region(e - eps * de, r - eps * dr, l).unwrap();
                let rb = fuzzy_pd_region(e + eps * de, r + eps * dr, l).unwrap();
                let pa = fuzzy_pd_by_region(e - eps * de, r - eps * dr, l, ra);
                let pb = fuzzy_pd_by_region(e + eps * de, r + eps * dr, l, rb);
                assert!(
                    (pa - pb).abs() < 1e-8,
                    "printed formulas jump at ({e}, {r}) {ra:?}/{rb:?}"
                );
            }
        }
    }

    /// Regression: with L near f64::MAX, 2L overflowed and u* was NaN. First principles:
    /// u* is homogeneous, u*(kE, kR; kL) = k·u*(E, R; L), and the printed formulas give
    /// u*(L/2, 0) = L·(L/2)/(2·(3L/2)) = L/6 and u*(L, L) = L.
    #[test]
    fn huge_l_does_not_overflow() {
        let l = f64::MAX;
        assert_eq!(fuzzy_pd(l, l, l), l);
        assert_eq!(fuzzy_pd(-l, -l, l), -l);
        assert_eq!(fuzzy_pd(l, -l, l), 0.0);
        let u = fuzzy_pd(0.5 * l, 0.0, l);
        assert!((u / l - 1.0 / 6.0).abs() < 1e-15, "{u}");
        let direct = fuzzy_pd_rules_direct(0.5 * l, 0.0, l).unwrap();
        assert!((direct / l - 1.0 / 6.0).abs() < 1e-15, "{direct}");
        for &(e, r) in &[(0.3, 0.1), (-0.7, 0.2), (1.5, -0.4), (0.0, 0.9)] {
            let k = 1e300;
            let big = fuzzy_pd(k * e, k * r, k);
            assert!((big / k - fuzzy_pd(e, r, 1.0)).abs() < 1e-15, "{e} {r}");
        }
    }
}
