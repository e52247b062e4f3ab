//! Polynomial interpolation in the monomial basis \[4.45\]–\[4.51\].
//!
//! The chapter sets up the Vandermonde system \[4.47\] and notes it is regular when
//! the nodes are distinct \[4.48\]. Inverting that matrix is ill-conditioned, so this
//! module solves the same system the Björck–Pereyra way: Newton divided differences,
//! then conversion of the Newton form to the monomial coefficients a_0..a_n. The
//! result is the unique solution of \[4.47\].

use crate::error::{Error, Result, finite, same_length};

/// Coefficients `a_0..a_n` of the polynomial \[4.46\] through the points `(x[i], y[i])`,
/// written into `coefficients_out` (same length as `x`). Allocation-free.
///
/// Solves the Vandermonde system \[4.47\] by Newton divided differences and conversion
/// to the monomial basis (Björck–Pereyra), never by inverting the matrix. The nodes
/// need not be sorted but must be distinct ([`Error::RepeatedNode`]), finite, and
/// `x`, `y`, `coefficients_out` must have one common, non-zero length.
///
/// The chapter's example \[4.50\]: through (0, 2), (1, 1), (2, 0), (3, 5) the
/// coefficients are (2, 1, -3, 1), i.e. \[4.51\] P₃(x) = 2 + x − 3x² + x³.
pub fn interpolate(x: &[f64], y: &[f64], coefficients_out: &mut [f64]) -> Result<()> {
    if x.is_empty() {
        return Err(Error::Empty { parameter: "x" });
    }
    same_length("y", x.len(), y.len())?;
    same_length("coefficients_out", x.len(), coefficients_out.len())?;
    for &xi in x {
        finite("x", xi)?;
    }
    for &yi in y {
        finite("y", yi)?;
    }
    for i in 0..x.len() {
        for j in (i + 1)..x.len() {
            if x[i] == x[j] {
                return Err(Error::RepeatedNode {
                    first: i,
                    second: j,
                    value: x[i],
                });
            }
        }
    }
    let n = x.len() - 1;
    let c = coefficients_out;
    c.copy_from_slice(y);
    // Newton divided differences: c[i] = f[x_0, ..., x_i].
    for j in 1..=n {
        for i in (j..=n).rev() {
            c[i] = (c[i] - c[i - 1]) / (x[i] - x[i - j]);
        }
    }
    // Newton form -> monomial basis: q_k(x) = c_k + (x - x_k) q_{k+1}(x), with q_k's
    // coefficients stored in c[k..=n] (c[k] its constant term).
    for k in (0..n).rev() {
        for j in k..n {
            c[j] -= x[k] * c[j + 1];
        }
    }
    for (i, &ci) in c.iter().enumerate() {
        if !ci.is_finite() {
            let _ = i;
            return Err(Error::Invalid {
                parameter: "x",
                message: "nodes too close together: the coefficients overflow",
            });
        }
    }
    Ok(())
}

/// Like [`interpolate`], returning a new vector of the coefficients `a_0..a_n` \[4.46\].
#[cfg(feature = "alloc")]
pub fn interpolate_vec(x: &[f64], y: &[f64]) -> Result<alloc::vec::Vec<f64>> {
    let mut out = alloc::vec![0.0; x.len()];
    interpolate(x, y, &mut out)?;
    Ok(out)
}

/// Value at `x` of the polynomial \[4.46\] with coefficients `a_0..a_n`, by Horner's
/// scheme. An empty slice is the zero polynomial.
#[inline]
pub fn evaluate(coefficients: &[f64], x: f64) -> f64 {
    coefficients.iter().rev().fold(0.0, |acc, &a| acc * x + a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chapter_example_4_50() {
        let mut a = [0.0; 4];
        interpolate(&[0.0, 1.0, 2.0, 3.0], &[2.0, 1.0, 0.0, 5.0], &mut a).unwrap();
        for (got, want) in a.iter().zip([2.0, 1.0, -3.0, 1.0]) {
            assert!((got - want).abs() < 1e-13, "{a:?}");
        }
    }

    #[test]
    fn repeated_node_rejected() {
        let mut a = [0.0; 3];
        let e = interpolate(&[0.0, 1.0, 0.0], &[1.0, 2.0, 3.0], &mut a).unwrap_err();
        assert_eq!(
            e,
            Error::RepeatedNode {
                first: 0,
                second: 2,
                value: 0.0
            }
        );
    }

    #[test]
    fn length_and_empty_errors() {
        let mut a = [0.0; 2];
        assert!(matches!(
            interpolate(&[], &[], &mut []),
            Err(Error::Empty { parameter: "x" })
        ));
        assert!(matches!(
            interpolate(&[0.0, 1.0], &[1.0], &mut a),
            Err(Error::LengthMismatch { parameter: "y", .. })
        ));
        assert!(matches!(
            interpolate(&[0.0, f64::NAN], &[1.0, 2.0], &mut a),
            Err(Error::NotFinite { parameter: "x", .. })
        ));
    }

    #[test]
    fn horner() {
        assert_eq!(evaluate(&[2.0, 1.0, -3.0, 1.0], 3.0), 5.0);
        assert_eq!(evaluate(&[], 3.0), 0.0);
    }
}
