//! The control surface of the fuzzy PD as a look-up table (section 5.5.1: "sampled at
//! a finite number of points … a look-up table … downloaded onto a read-only memory
//! chip").

use alloc::string::String;
use alloc::vec::Vec;
use core::fmt::Write;

use crate::Error;
use crate::error::{Result, finite, positive};
use crate::fuzzy::closed_form::fuzzy_pd;

/// The largest `oversample` accepted by [`ControlSurface::max_error`].
pub const MAX_OVERSAMPLE: usize = 64;

/// u\*(E, R) sampled on a regular grid over `[-E_max, E_max] × [-R_max, R_max]` and
/// evaluated by bilinear interpolation, inputs clamped to the grid.
///
/// With the default span ±L the clamping is exact: the memberships saturate at ±L,
/// so u\*(E, R) = u\*(clamp(E), clamp(R)). The table is row-major, `table[i·n_r + j]`
/// = u\*(e_axis\[i\], r_axis\[j\]).
#[derive(Debug, Clone, PartialEq)]
pub struct ControlSurface {
    l: f64,
    e_axis: Vec<f64>,
    r_axis: Vec<f64>,
    table: Vec<f64>,
}

impl ControlSurface {
    /// Samples the closed form \[4.44\] with `n_e × n_r` points (each >= 2) over
    /// ±`e_max`, ±`r_max` (> 0).
    pub fn new(l: f64, n_e: usize, n_r: usize, e_max: f64, r_max: f64) -> Result<Self> {
        positive("l", l)?;
        positive("e_max", e_max)?;
        positive("r_max", r_max)?;
        for (name, n) in [("n_e", n_e), ("n_r", n_r)] {
            if !(2..=4096).contains(&n) {
                return Err(Error::OutOfRange {
                    parameter: name,
                    value: n as f64,
                    accepted: crate::Interval::closed(2.0, 4096.0),
                });
            }
        }
        let axis = |n: usize, m: f64| -> Vec<f64> {
            (0..n)
                // m·(2i/(n−1) − 1), not −m + 2m·i/(n−1): no overflow for m near f64::MAX.
                .map(|i| m * (2.0 * i as f64 / (n - 1) as f64 - 1.0))
                .collect()
        };
        let e_axis = axis(n_e, e_max);
        let r_axis = axis(n_r, r_max);
        let table = e_axis
            .iter()
            .flat_map(|&e| r_axis.iter().map(move |&r| fuzzy_pd(e, r, l)))
            .collect();
        Ok(Self {
            l,
            e_axis,
            r_axis,
            table,
        })
    }

    /// The surface over ±L with `n` points per axis.
    pub fn square(l: f64, n: usize) -> Result<Self> {
        Self::new(l, n, n, l, l)
    }

    /// The constant L.
    pub fn l(&self) -> f64 {
        self.l
    }
    /// The grid of scaled errors E.
    pub fn e_axis(&self) -> &[f64] {
        &self.e_axis
    }
    /// The grid of scaled rates R.
    pub fn r_axis(&self) -> &[f64] {
        &self.r_axis
    }
    /// The samples, row-major (E rows, R columns).
    pub fn table(&self) -> &[f64] {
        &self.table
    }

    /// Bilinear interpolation of the table at (E, R), inputs clamped to the grid.
    /// Allocates nothing.
    pub fn eval(&self, e: f64, r: f64) -> Result<f64> {
        finite("E", e)?;
        finite("R", r)?;
        let (i, s) = locate(&self.e_axis, e);
        let (j, t) = locate(&self.r_axis, r);
        let n = self.r_axis.len();
        let v = |a: usize, b: usize| self.table[a * n + b];
        Ok((1.0 - s) * ((1.0 - t) * v(i, j) + t * v(i, j + 1))
            + s * ((1.0 - t) * v(i + 1, j) + t * v(i + 1, j + 1)))
    }

    /// The largest |table − closed form| over a grid `oversample` times finer than the
    /// table (cell centres and edges included), spanning the table's range [-].
    /// `oversample` must be in \[1, [`MAX_OVERSAMPLE`]\]; the fine grid is not stored.
    pub fn max_error(&self, oversample: usize) -> Result<f64> {
        if !(1..=MAX_OVERSAMPLE).contains(&oversample) {
            return Err(Error::OutOfRange {
                parameter: "oversample",
                value: oversample as f64,
                accepted: crate::Interval::closed(1.0, MAX_OVERSAMPLE as f64),
            });
        }
        // The fine grid is walked, not stored: 2·oversample sub-steps per cell plus the
        // last node of the axis.
        let k = oversample * 2;
        let fine = |axis: &[f64], idx: usize| -> f64 {
            let cell = idx / k;
            match axis.get(cell + 1) {
                Some(&hi) => {
                    let lo = axis[cell];
                    lo + (hi - lo) * (idx % k) as f64 / k as f64
                }
                None => axis[axis.len() - 1],
            }
        };
        let count = |axis: &[f64]| (axis.len() - 1) * k + 1;
        let mut worst: f64 = 0.0;
        for a in 0..count(&self.e_axis) {
            let e = fine(&self.e_axis, a);
            for b in 0..count(&self.r_axis) {
                let r = fine(&self.r_axis, b);
                worst = worst.max((self.eval(e, r)? - fuzzy_pd(e, r, self.l)).abs());
            }
        }
        Ok(worst)
    }

    /// The table as a C header for a microcontroller: the axes' limits, the samples as
    /// `float`, and a `static inline` bilinear evaluator `<name>_eval(e, r)` with the
    /// same clamping as [`eval`](Self::eval). `name` must be a C identifier.
    pub fn to_c_header(&self, name: &str) -> Result<String> {
        let valid = !name.is_empty()
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            && !name.starts_with(|c: char| c.is_ascii_digit());
        if !valid {
            return Err(Error::Invalid {
                parameter: "name",
                message: "must be a C identifier ([A-Za-z_][A-Za-z0-9_]*)",
            });
        }
        let (ne, nr) = (self.e_axis.len(), self.r_axis.len());
        let upper = name.to_ascii_uppercase();
        let mut s = String::new();
        let _ = writeln!(
            s,
            "/* Fuzzy PD control surface u*(E, R) of the Dany walker ([4.44]), generated by dany. */"
        );
        let _ = writeln!(
            s,
            "/* L = {:e}; E in [{:e}, {:e}] ({ne} points); R in [{:e}, {:e}] ({nr} points). */",
            self.l,
            self.e_axis[0],
            self.e_axis[ne - 1],
            self.r_axis[0],
            self.r_axis[nr - 1]
        );
        let _ = writeln!(s, "#ifndef {upper}_H\n#define {upper}_H\n");
        let _ = writeln!(s, "#define {upper}_NE {ne}\n#define {upper}_NR {nr}");
        let _ = writeln!(
            s,
            "static const float {name}_e_min = {:e}f, {name}_e_max = {:e}f;",
            self.e_axis[0],
            self.e_axis[ne - 1]
        );
        let _ = writeln!(
            s,
            "static const float {name}_r_min = {:e}f, {name}_r_max = {:e}f;",
            self.r_axis[0],
            self.r_axis[nr - 1]
        );
        let _ = writeln!(
            s,
            "static const float {name}_table[{upper}_NE][{upper}_NR] = {{"
        );
        for i in 0..ne {
            s.push_str("    {");
            for j in 0..nr {
                let _ = write!(
                    s,
                    "{:e}f{}",
                    self.table[i * nr + j] as f32,
                    if j + 1 < nr { ", " } else { "" }
                );
            }
            s.push_str(if i + 1 < ne { "},\n" } else { "}\n" });
        }
        s.push_str("};\n\n");
        let _ = writeln!(
            s,
            "/* Bilinear interpolation, inputs clamped to the table. */"
        );
        let _ = writeln!(s, "static inline float {name}_eval(float e, float r) {{");
        let _ = writeln!(
            s,
            "    float fe = (e - {name}_e_min) / ({name}_e_max - {name}_e_min) * ({upper}_NE - 1);"
        );
        let _ = writeln!(
            s,
            "    float fr = (r - {name}_r_min) / ({name}_r_max - {name}_r_min) * ({upper}_NR - 1);"
        );
        let _ = writeln!(s, "    int i, j;\n    float s, t;");
        let _ = writeln!(
            s,
            "    if (fe < 0.0f) fe = 0.0f;\n    if (fe > {upper}_NE - 1) fe = {upper}_NE - 1;"
        );
        let _ = writeln!(
            s,
            "    if (fr < 0.0f) fr = 0.0f;\n    if (fr > {upper}_NR - 1) fr = {upper}_NR - 1;"
        );
        let _ = writeln!(
            s,
            "    i = (int)fe; if (i > {upper}_NE - 2) i = {upper}_NE - 2;"
        );
        let _ = writeln!(
            s,
            "    j = (int)fr; if (j > {upper}_NR - 2) j = {upper}_NR - 2;"
        );
        let _ = writeln!(s, "    s = fe - i;\n    t = fr - j;");
        let _ = writeln!(
            s,
            "    return (1.0f - s) * ((1.0f - t) * {name}_table[i][j] + t * {name}_table[i][j + 1])"
        );
        let _ = writeln!(
            s,
            "         + s * ((1.0f - t) * {name}_table[i + 1][j] + t * {name}_table[i + 1][j + 1]);"
        );
        let _ = writeln!(s, "}}\n\n#endif /* {upper}_H */");
        Ok(s)
    }
}

/// Cell index and fraction of `x` on a regular axis, clamped.
fn locate(axis: &[f64], x: f64) -> (usize, f64) {
    let n = axis.len();
    let (lo, hi) = (axis[0], axis[n - 1]);
    // Halved first: a span wider than f64::MAX (−1e308..1e308) stays finite.
    let f =
        ((0.5 * x - 0.5 * lo) / (0.5 * hi - 0.5 * lo) * (n - 1) as f64).clamp(0.0, (n - 1) as f64);
    let i = (f as usize).min(n - 2);
    (i, f - i as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_exact_at_nodes_and_error_shrinks_with_resolution() {
        let s = ControlSurface::square(1.0, 21).unwrap();
        for (i, &e) in s.e_axis().iter().enumerate() {
            for (j, &r) in s.r_axis().iter().enumerate() {
                assert_eq!(s.table()[i * 21 + j], fuzzy_pd(e, r, 1.0));
                assert!((s.eval(e, r).unwrap() - fuzzy_pd(e, r, 1.0)).abs() < 1e-15);
            }
        }
        let coarse = ControlSurface::square(1.0, 11)
            .unwrap()
            .max_error(4)
            .unwrap();
        let fine = ControlSurface::square(1.0, 41)
            .unwrap()
            .max_error(4)
            .unwrap();
        assert!(fine < coarse / 3.0, "{coarse} -> {fine}");
        assert!(fine < 0.02, "{fine}");
    }

    #[test]
    fn clamping_outside_the_square_is_exact() {
        let s = ControlSurface::square(0.5, 33).unwrap();
        // In a saturated band the surface is linear in the other input and the grid
        // holds it exactly: E = 3 (clamped to 0.5), R on a node.
        let r = s.r_axis()[7];
        assert!((s.eval(3.0, r).unwrap() - fuzzy_pd(3.0, r, 0.5)).abs() < 1e-15);
        assert_eq!(s.eval(10.0, 10.0).unwrap(), 0.5);
        assert_eq!(s.eval(-10.0, 10.0).unwrap(), 0.0);
    }

    #[test]
    fn bad_parameters() {
        assert!(ControlSurface::square(0.0, 10).is_err());
        assert!(
            ControlSurface::square(1.0, 1)
                .unwrap_err()
                .to_string()
                .contains("n_e")
        );
        let s = ControlSurface::square(1.0, 5).unwrap();
        assert!(s.eval(f64::NAN, 0.0).is_err());
        assert!(s.to_c_header("9bad").is_err());
        assert!(s.to_c_header("ok name").is_err());
        assert!(s.max_error(0).is_err());
    }

    /// Regression: a huge `oversample` asked for a fine grid of ~10^10 points (an abort
    /// on allocation); it is now a range error and the fine grid is not stored.
    #[test]
    fn oversample_out_of_range_is_an_error() {
        let s = ControlSurface::square(1.0, 5).unwrap();
        for bad in [0, MAX_OVERSAMPLE + 1, usize::MAX] {
            match s.max_error(bad) {
                Err(Error::OutOfRange { parameter, .. }) => assert_eq!(parameter, "oversample"),
                other => panic!("{other:?}"),
            }
        }
        assert!(s.max_error(MAX_OVERSAMPLE).is_ok());
    }

    /// A 2×2 table over ±1 holds the corners u*(∓1, ∓1) = ∓1 and u*(±1, ∓1) = 0, so its
    /// bilinear interpolation is (E + R)/2. At (0.5, 0.5), a node of the fine grid for
    /// oversample 8 (steps of 1/8), the closed form is 1·1/(2·(2 − 0.5)) = 1/3: the
    /// error there is 1/2 − 1/3 = 1/6, so max_error must be at least that.
    #[test]
    fn max_error_of_a_coarse_table_is_at_least_a_hand_computed_one() {
        let s = ControlSurface::square(1.0, 2).unwrap();
        assert!((s.eval(0.5, 0.5).unwrap() - 0.5).abs() < 1e-15);
        let err = s.max_error(8).unwrap();
        assert!(err >= 1.0 / 6.0 - 1e-12, "{err}");
        assert!(err <= 1.0, "{err}");
    }

    /// Regression: e_max near f64::MAX made the axis −m + 2m·i/(n−1) = NaN.
    #[test]
    fn huge_span_gives_a_finite_axis() {
        let s = ControlSurface::new(1.0, 3, 3, f64::MAX, f64::MAX).unwrap();
        assert_eq!(s.e_axis(), &[-f64::MAX, 0.0, f64::MAX]);
        assert!(s.table().iter().all(|v| v.is_finite()));
        // Evaluation too: the node at the centre, finite at the edge.
        assert_eq!(s.eval(0.0, 0.0).unwrap(), s.table()[4]);
        assert!(s.eval(1e308, 0.0).unwrap().is_finite());
    }
}
