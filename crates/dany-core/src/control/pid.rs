//! P, PI, PD and PID controllers \[4.31\]–\[4.34\] in discrete time, with output limits
//! and anti-windup.

use super::Controller;
use crate::Error;
use crate::error::{Result, finite, non_negative, positive};

/// Parameters of a discrete PID controller u = Kp·e + Ki·∫e dt + Kd·ė \[4.34\].
///
/// P \[4.31\], PI \[4.32\] and PD \[4.33\] are the special cases with the other gains 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidParams {
    /// Proportional gain Kp [output unit / error unit], >= 0.
    pub kp: f64,
    /// Integral gain Ki [output unit / (error unit · s)], >= 0.
    pub ki: f64,
    /// Derivative gain Kd [output unit · s / error unit], >= 0.
    pub kd: f64,
    /// Sampling period [s], > 0.
    pub dt: f64,
    /// Lowest output (may be −inf).
    pub output_min: f64,
    /// Highest output (may be +inf).
    pub output_max: f64,
}

impl PidParams {
    /// A PID with no output limits.
    pub const fn new(kp: f64, ki: f64, kd: f64, dt: f64) -> Self {
        Self {
            kp,
            ki,
            kd,
            dt,
            output_min: f64::NEG_INFINITY,
            output_max: f64::INFINITY,
        }
    }

    /// The same gains with output limits `[min, max]`.
    pub const fn with_limits(self, min: f64, max: f64) -> Self {
        Self {
            output_min: min,
            output_max: max,
            ..self
        }
    }

    /// Checks every parameter.
    pub fn validate(&self) -> Result<()> {
        non_negative("kp", self.kp)?;
        non_negative("ki", self.ki)?;
        non_negative("kd", self.kd)?;
        positive("dt", self.dt)?;
        // +inf as a lower limit (or −inf as an upper one) would make every output infinite.
        if self.output_min.is_nan()
            || self.output_max.is_nan()
            || self.output_min > self.output_max
            || self.output_min == f64::INFINITY
            || self.output_max == f64::NEG_INFINITY
        {
            return Err(Error::Invalid {
                parameter: "output_min, output_max",
                message: "limits must be numbers with output_min <= output_max, \
                          output_min < +inf and output_max > -inf",
            });
        }
        Ok(())
    }
}

/// A discrete PID controller (P, PI, PD as special cases).
///
/// - integral by the rectangle rule, ∫e ≈ Σ e_k·dt;
/// - derivative of the error by a backward difference, 0 on the first tick after a
///   reset (no derivative kick);
/// - anti-windup by conditional integration: while the output is saturated, the
///   integral only moves in the direction that leaves saturation.
#[derive(Debug, Clone, PartialEq)]
pub struct Pid {
    params: PidParams,
    integral: f64,
    previous_error: Option<f64>,
}

impl Pid {
    /// A PID in its reset state.
    pub fn new(params: PidParams) -> Result<Self> {
        params.validate()?;
        Ok(Self {
            params,
            integral: 0.0,
            previous_error: None,
        })
    }

    /// A P controller u = Kp·e \[4.31\].
    pub fn p(kp: f64, dt: f64) -> Result<Self> {
        Self::new(PidParams::new(kp, 0.0, 0.0, dt))
    }

    /// A PI controller \[4.32\].
    pub fn pi(kp: f64, ki: f64, dt: f64) -> Result<Self> {
        Self::new(PidParams::new(kp, ki, 0.0, dt))
    }

    /// A PD controller \[4.33\].
    pub fn pd(kp: f64, kd: f64, dt: f64) -> Result<Self> {
        Self::new(PidParams::new(kp, 0.0, kd, dt))
    }

    /// The parameters.
    pub fn params(&self) -> &PidParams {
        &self.params
    }

    /// The integral of the error ∫e dt [error unit · s].
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// One tick: the output for this set point and measurement.
    #[inline]
    pub fn step(&mut self, setpoint: f64, measured: f64) -> Result<f64> {
        // Two finite inputs can differ by more than f64::MAX: every quantity saturates
        // at ±f64::MAX (as in the fuzzy PD), so that nothing becomes inf − inf = NaN.
        let big = |v: f64| v.clamp(-f64::MAX, f64::MAX);
        let error = big(finite("setpoint", setpoint)? - finite("measured", measured)?);
        let p = &self.params;
        let derivative = match self.previous_error {
            Some(previous) => big((error - previous) / p.dt),
            None => 0.0,
        };
        self.previous_error = Some(error);
        let candidate = big(self.integral + error * p.dt);
        let unsaturated = big(big(p.kp * error) + big(p.ki * candidate) + big(p.kd * derivative));
        let u = unsaturated.clamp(p.output_min, p.output_max);
        // Integrate unless saturated with the error pushing further out.
        let winding_up = (unsaturated > p.output_max && error > 0.0)
            || (unsaturated < p.output_min && error < 0.0);
        if !winding_up {
            self.integral = candidate;
        }
        Ok(u)
    }

    /// Moves the output limits to `[min, max]` (not NaN, min <= max), and brings the
    /// integral term Ki·∫e back inside them: tracking anti-windup when something added
    /// to the output downstream saturates first (nothing stays accumulated beyond what
    /// the new range can apply).
    pub fn set_output_limits(&mut self, min: f64, max: f64) -> Result<()> {
        let params = self.params.with_limits(min, max);
        params.validate()?;
        self.params = params;
        if params.ki > 0.0 {
            self.integral = self.integral.clamp(min / params.ki, max / params.ki);
        }
        Ok(())
    }

    /// Drops the previous error: after ticks without a measurement, the next derivative
    /// starts afresh at 0 instead of spanning the gap as one period.
    pub fn forget_previous_error(&mut self) {
        self.previous_error = None;
    }

    /// Back to the state after construction.
    pub fn reset(&mut self) {
        self.integral = 0.0;
        self.previous_error = None;
    }
}

impl Controller for Pid {
    fn step(&mut self, setpoint: f64, measured: f64) -> Result<f64> {
        Pid::step(self, setpoint, measured)
    }
    fn reset(&mut self) {
        Pid::reset(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[allow(unused_imports)]
    use crate::test_prelude::*;

    #[test]
    fn p_pi_pd_are_4_31_to_4_33() {
        let mut p = Pid::p(2.0, 0.1).unwrap();
        assert_eq!(p.step(1.0, 0.25).unwrap(), 1.5);
        let mut pi = Pid::pi(1.0, 10.0, 0.1).unwrap();
        // e = 1 twice: integral 0.1 then 0.2.
        assert!((pi.step(1.0, 0.0).unwrap() - (1.0 + 10.0 * 0.1)).abs() < 1e-12);
        assert!((pi.step(1.0, 0.0).unwrap() - (1.0 + 10.0 * 0.2)).abs() < 1e-12);
        let mut pd = Pid::pd(1.0, 0.5, 0.1).unwrap();
        assert_eq!(pd.step(1.0, 0.0).unwrap(), 1.0); // no derivative kick
        // e goes 1 -> 2: derivative 10 /s.
        assert!((pd.step(2.0, 0.0).unwrap() - (2.0 + 0.5 * 10.0)).abs() < 1e-12);
    }

    #[test]
    fn integral_controller_removes_steady_state_error_on_a_first_order_plant() {
        // Plant x' = -x + u, discretised exactly at dt: x+ = a x + (1 - a) u.
        let dt: f64 = 0.01;
        let a = (-dt).exp();
        let mut pid = Pid::new(PidParams::new(1.0, 2.0, 0.0, dt)).unwrap();
        let mut x = 0.0;
        for _ in 0..3000 {
            let u = pid.step(1.0, x).unwrap();
            x = a * x + (1.0 - a) * u;
        }
        assert!((x - 1.0).abs() < 1e-6, "x = {x}");
        // A pure P controller keeps the error 1/(1 + Kp).
        let mut p = Pid::p(1.0, dt).unwrap();
        let mut x = 0.0;
        for _ in 0..3000 {
            let u = p.step(1.0, x).unwrap();
            x = a * x + (1.0 - a) * u;
        }
        assert!((x - 0.5).abs() < 1e-6, "x = {x}");
    }

    #[test]
    fn inputs_at_the_ends_of_f64_give_a_finite_output() {
        // 1e308 − (−1e308) overflows: the error saturates, 0 · error is not NaN.
        let mut pid = Pid::new(PidParams::new(0.0, 2.0, 3.0, 0.01)).unwrap();
        for (r, y) in [(1e308, -1e308), (-1e308, 1e308), (1e308, -1e308)] {
            let u = pid.step(r, y).unwrap();
            assert!(u.is_finite(), "{u}");
        }
        assert!(pid.integral().is_finite());
    }

    #[test]
    fn moved_output_limits_hold_the_integral_and_bad_ones_are_refused() {
        let mut pid = Pid::new(PidParams::new(0.0, 1.0, 0.0, 0.1).with_limits(-1.0, 1.0)).unwrap();
        pid.set_output_limits(-1.0, 0.2).unwrap();
        for _ in 0..100 {
            assert!(pid.step(1.0, 0.0).unwrap() <= 0.2);
        }
        // The integral stopped at the new limit (Ki·I = 0.2), not at the old one.
        assert!(pid.integral() <= 0.2 + 0.1 + 1e-12, "{}", pid.integral());
        // An integral built up before the range narrowed is brought inside it.
        let mut pid = Pid::new(PidParams::new(0.0, 2.0, 0.0, 0.1).with_limits(-1.0, 1.0)).unwrap();
        for _ in 0..100 {
            pid.step(0.0, 1.0).unwrap();
        }
        assert!(
            (pid.integral() + 0.5).abs() < 0.1 + 1e-12,
            "{}",
            pid.integral()
        );
        pid.set_output_limits(-0.05, 1.0).unwrap();
        assert_eq!(pid.integral(), -0.025);
        assert!(pid.set_output_limits(1.0, -1.0).is_err());
        assert!(pid.set_output_limits(f64::NAN, 1.0).is_err());
    }

    #[test]
    fn anti_windup_keeps_the_integral_bounded() {
        let params = PidParams::new(0.0, 1.0, 0.0, 0.1).with_limits(-1.0, 1.0);
        let mut pid = Pid::new(params).unwrap();
        for _ in 0..1000 {
            assert!(pid.step(1.0, 0.0).unwrap() <= 1.0);
        }
        // The integral stopped once the output saturated (Ki·I = 1 at I = 1).
        assert!(pid.integral() <= 1.0 + 0.1, "{}", pid.integral());
        // and the output leaves saturation as soon as the error changes sign.
        assert!(pid.step(-1.0, 0.0).unwrap() < 1.0);
    }

    #[test]
    fn bad_parameters_are_named() {
        assert!(Pid::p(-1.0, 0.1).unwrap_err().to_string().contains("kp"));
        assert!(Pid::p(1.0, 0.0).unwrap_err().to_string().contains("dt"));
        assert!(Pid::new(PidParams::new(1.0, 0.0, 0.0, 0.1).with_limits(1.0, -1.0)).is_err());
        let mut p = Pid::p(1.0, 0.1).unwrap();
        assert!(p.step(f64::NAN, 0.0).is_err());
    }
}
