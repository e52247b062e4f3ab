//! Fuzzy logic operators: t-norms (AND), s-norms (OR, aggregation) and implications.

/// A t-norm: the fuzzy AND.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TNorm {
    /// Zadeh's AND, min(a, b) \[4.42\].
    #[default]
    Minimum,
    /// Algebraic product a·b.
    Product,
    /// Lukasiewicz AND, max(a + b − 1, 0).
    Lukasiewicz,
}

impl TNorm {
    /// Applies the t-norm.
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Self::Minimum => a.min(b),
            Self::Product => a * b,
            Self::Lukasiewicz => (a + b - 1.0).max(0.0),
        }
    }
}

/// An s-norm (t-conorm): the fuzzy OR, also used to aggregate rules with the same
/// consequent.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SNorm {
    /// Zadeh's OR, max(a, b).
    #[default]
    Maximum,
    /// Probabilistic sum a + b − a·b.
    ProbabilisticSum,
    /// Bounded sum, Lukasiewicz OR, min(a + b, 1) \[4.41\].
    BoundedSum,
}

impl SNorm {
    /// Applies the s-norm.
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Self::Maximum => a.max(b),
            Self::ProbabilisticSum => a + b - a * b,
            Self::BoundedSum => (a + b).min(1.0),
        }
    }
}

/// How a rule's firing strength shapes its consequent set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Implication {
    /// Mamdani: the consequent clipped at the strength, min(a, b) \[4.40\].
    #[default]
    Minimum,
    /// Larsen: the consequent scaled by the strength, a·b.
    Product,
}

impl Implication {
    /// Applies the implication to a firing strength `a` and a consequent degree `b`.
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Self::Minimum => a.min(b),
            Self::Product => a * b,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Every t-norm is commutative, bounded by min, has 1 as identity, and maps
        /// [0,1]² into [0,1]; every s-norm is commutative, bounded below by max, has 0
        /// as identity (the axioms of t-norms and t-conorms).
        #[test]
        fn norm_axioms(a in 0.0f64..=1.0, b in 0.0f64..=1.0) {
            for t in [TNorm::Minimum, TNorm::Product, TNorm::Lukasiewicz] {
                let v = t.apply(a, b);
                prop_assert!((v - t.apply(b, a)).abs() < 1e-15);
                prop_assert!(v <= a.min(b) + 1e-15 && v >= -1e-15);
                prop_assert!((t.apply(a, 1.0) - a).abs() < 1e-15);
            }
            for s in [SNorm::Maximum, SNorm::ProbabilisticSum, SNorm::BoundedSum] {
                let v = s.apply(a, b);
                prop_assert!((v - s.apply(b, a)).abs() < 1e-15);
                prop_assert!(v >= a.max(b) - 1e-15 && v <= 1.0 + 1e-15);
                prop_assert!((s.apply(a, 0.0) - a).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn lukasiewicz_or_is_4_41() {
        assert_eq!(SNorm::BoundedSum.apply(0.7, 0.6), 1.0);
        assert!((SNorm::BoundedSum.apply(0.2, 0.3) - 0.5).abs() < 1e-15);
    }
}
