//! Float functions that work with and without `std` (libm provides them in `no_std`).
//!
//! `std`'s methods compile to the same instructions where the CPU has them; libm is
//! the portable fallback for a microcontroller.

macro_rules! unary {
    ($($(#[$doc:meta])* $name:ident => $libm:ident;)*) => {$(
        $(#[$doc])*
        #[inline(always)]
        pub fn $name(x: f64) -> f64 {
            #[cfg(feature = "std")]
            { x.$name() }
            #[cfg(not(feature = "std"))]
            { libm::$libm(x) }
        }
    )*};
}

unary! {
    /// Square root.
    sqrt => sqrt;
    /// Sine of an angle [rad].
    sin => sin;
    /// Cosine of an angle [rad].
    cos => cos;
    /// Arc cosine [rad].
    acos => acos;
    /// Arc sine [rad].
    asin => asin;
    /// Exponential.
    exp => exp;
    /// Largest integer not above.
    floor => floor;
    /// Smallest integer not below.
    ceil => ceil;
    /// Nearest integer, half away from zero.
    round => round;
}

/// Four-quadrant arc tangent of `y / x` [rad].
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        y.atan2(x)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::atan2(y, x)
    }
}

/// `sqrt(x² + y²)` without undue overflow.
#[inline(always)]
pub fn hypot(x: f64, y: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.hypot(y)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::hypot(x, y)
    }
}
