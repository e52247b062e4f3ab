//! The incremental fuzzy PD controller of the Dany walker (section 5.5.4).

use crate::control::Controller;
use crate::error::{Result, finite, non_negative, positive};
use crate::fuzzy::closed_form::fuzzy_pd;

/// What the incremental gain G_inc does when |E| comes back inside θ (erratum E6:
/// Figure 5.10, the flow of G_inc, is missing from the chapter).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RampMode {
    /// G_inc keeps its value: once ramped up it stays up until [`FuzzyPd::reset`]
    /// (the literal reading of \[4.36\]; the default).
    #[default]
    Hold,
    /// G_inc restarts from 0 on every tick with |E| <= θ, so each excursion outside
    /// θ ramps up afresh.
    Restart,
}

/// Parameters of the incremental fuzzy PD controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FuzzyPdParams {
    /// Error gain Ge [1/unit of the measurement], > 0: E = Ge·error.
    pub ge: f64,
    /// Rate gain Gr [s/unit of the measurement], >= 0: R = Gr·rate.
    pub gr: f64,
    /// Output gain Gu [unit of the output per unit of u\*], > 0 \[4.36\].
    pub gu: f64,
    /// The membership constant L = H > 0 \[4.39\], \[4.43\].
    pub l: f64,
    /// Sampling period sp [s], > 0, used by the rate \[4.38\].
    pub dt: f64,
    /// Error boundary θ on the scaled error |E|, >= 0 \[4.36\].
    pub theta: f64,
    /// Increment `inc` of the incremental gain per tick, > 0 \[4.36\].
    pub inc: f64,
    /// Behaviour of G_inc when |E| returns inside θ.
    pub ramp: RampMode,
}

impl FuzzyPdParams {
    /// The gains that balance the default robot on a tilting floor in simulation: Ge = 50 /m, Gr = 0.5 s/m, Gu = 0.006 rad, L = 1,
    /// θ = 0.3, inc = 0.0005, at 100 Hz.
    pub const DANY_WALKER: Self = Self {
        ge: 50.0,
        gr: 0.5,
        gu: 0.006,
        l: 1.0,
        dt: 0.01,
        theta: 0.3,
        inc: 0.0005,
        ramp: RampMode::Hold,
    };

    /// Checks every parameter (finite, and in its range).
    pub fn validate(&self) -> Result<()> {
        positive("ge", self.ge)?;
        non_negative("gr", self.gr)?;
        positive("gu", self.gu)?;
        positive("l", self.l)?;
        positive("dt", self.dt)?;
        non_negative("theta", self.theta)?;
        positive("inc", self.inc)?;
        Ok(())
    }
}

impl Default for FuzzyPdParams {
    fn default() -> Self {
        Self::DANY_WALKER
    }
}

/// The stateful incremental fuzzy PD controller: each [`step`](FuzzyPd::step) returns
/// an output *increment* u = gain · u\*(Ge·error, Gr·rate).
///
/// - error = set point − y, with y the measured plant output (the ZMP), \[4.37\]
///   (erratum E7: the chapter says "the controller output");
/// - rate = (current error − previous error) / sp on unscaled errors \[4.38\]; 0 on the
///   first tick after a reset (no derivative kick);
/// - u\* from the four rules, in closed form \[4.44\];
/// - output gain \[4.36\], as read in erratum E6: G_inc = 0 after a reset; on a tick
///   with |E| > θ the gain is G_inc, then G_inc grows by `inc`, capped at Gu; on a tick
///   with |E| <= θ the gain is Gu (and, with [`RampMode::Restart`], G_inc returns to 0).
///
/// A step allocates nothing and costs a few nanoseconds.
#[derive(Debug, Clone, PartialEq)]
pub struct FuzzyPd {
    params: FuzzyPdParams,
    previous_error: Option<f64>,
    g_inc: f64,
}

impl FuzzyPd {
    /// A controller in its reset state.
    pub fn new(params: FuzzyPdParams) -> Result<Self> {
        params.validate()?;
        Ok(Self {
            params,
            previous_error: None,
            g_inc: 0.0,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &FuzzyPdParams {
        &self.params
    }

    /// The current incremental gain G_inc.
    pub fn incremental_gain(&self) -> f64 {
        self.g_inc
    }

    /// One controller tick: the output increment (in the unit of G_u, e.g. \[rad\] for a
    /// joint) for this set point and measurement (both in one unit, e.g. \[m\] for a
    /// ZMP). Errors on non-finite input (the state is then left unchanged).
    #[inline]
    pub fn step(&mut self, setpoint: f64, measured: f64) -> Result<f64> {
        let error = finite("setpoint", setpoint)? - finite("measured", measured)?;
        Ok(self.step_error(error))
    }

    /// One tick from an already formed, finite error = set point − measurement \[4.37\].
    /// An error beyond ±f64::MAX (two finite inputs can differ by more) saturates there,
    /// as does the rate: u\* saturates long before, and nothing becomes NaN.
    #[inline]
    pub fn step_error(&mut self, error: f64) -> f64 {
        let error = error.clamp(-f64::MAX, f64::MAX);
        let p = &self.params;
        let rate = match self.previous_error {
            Some(previous) => (error - previous) / p.dt,
            None => 0.0,
        };
        // Finite even when the difference overflows (Gr = 0 times inf would be NaN).
        let rate = rate.clamp(-f64::MAX, f64::MAX);
        self.previous_error = Some(error);
        let e = p.ge * error;
        let u_star = fuzzy_pd(e, p.gr * rate, p.l);
        let gain = if e.abs() > p.theta {
            let g = self.g_inc;
            self.g_inc = (self.g_inc + p.inc).min(p.gu);
            g
        } else {
            if p.ramp == RampMode::Restart {
                self.g_inc = 0.0;
            }
            p.gu
        };
        gain * u_star
    }

    /// Back to the state after construction: no previous error, G_inc = 0.
    pub fn reset(&mut self) {
        self.previous_error = None;
        self.g_inc = 0.0;
    }

    /// Drops the previous error (keeping G_inc): after ticks without a measurement, the
    /// next rate \[4.38\] starts afresh at 0 instead of spanning the gap as one period.
    pub fn forget_previous_error(&mut self) {
        self.previous_error = None;
    }
}

impl Controller for FuzzyPd {
    fn step(&mut self, setpoint: f64, measured: f64) -> Result<f64> {
        FuzzyPd::step(self, setpoint, measured)
    }
    fn reset(&mut self) {
        FuzzyPd::reset(self)
    }
}

/// The incremental fuzzy PD with its increments accumulated into an actuator command
/// kept between limits (erratum E7: the balance loop adds the increment to the joint
/// command). The command is clamped after each increment, so nothing winds up: the
/// first increment of the opposite sign moves the command back at once.
#[derive(Debug, Clone, PartialEq)]
pub struct FuzzyPdActuator {
    controller: FuzzyPd,
    command: f64,
    initial: f64,
    min: f64,
    max: f64,
}

/// Command limits: finite, min <= max.
fn check_limits(min: f64, max: f64) -> Result<()> {
    finite("min", min)?;
    finite("max", max)?;
    if min > max {
        return Err(crate::Error::Invalid {
            parameter: "min, max",
            message: "min must not exceed max",
        });
    }
    Ok(())
}

impl FuzzyPdActuator {
    /// An accumulating controller starting at `initial`, kept in `[min, max]`.
    pub fn new(params: FuzzyPdParams, initial: f64, min: f64, max: f64) -> Result<Self> {
        let controller = FuzzyPd::new(params)?;
        check_limits(min, max)?;
        crate::error::in_range("initial", initial, crate::Interval::closed(min, max))?;
        Ok(Self {
            controller,
            command: initial,
            initial,
            min,
            max,
        })
    }

    /// One tick: adds the increment and returns the new command.
    #[inline]
    pub fn step(&mut self, setpoint: f64, measured: f64) -> Result<f64> {
        let du = self.controller.step(setpoint, measured)?;
        self.command = (self.command + du).clamp(self.min, self.max);
        Ok(self.command)
    }

    /// The current command.
    pub fn command(&self) -> f64 {
        self.command
    }

    /// Moves the command limits to `[min, max]` (finite, min <= max), clamping the
    /// command into them: tracking anti-windup when something added to the command
    /// downstream saturates first (the command then never accumulates past what can be
    /// applied).
    pub fn set_limits(&mut self, min: f64, max: f64) -> Result<()> {
        check_limits(min, max)?;
        self.min = min;
        self.max = max;
        self.command = self.command.clamp(min, max);
        Ok(())
    }

    /// Drops the inner controller's previous error (see
    /// [`FuzzyPd::forget_previous_error`]); the command stays.
    pub fn forget_previous_error(&mut self) {
        self.controller.forget_previous_error();
    }

    /// The inner incremental controller.
    pub fn controller(&self) -> &FuzzyPd {
        &self.controller
    }

    /// Resets the controller and the command to its initial value.
    pub fn reset(&mut self) {
        self.controller.reset();
        self.command = self.initial;
    }
}

impl Controller for FuzzyPdActuator {
    fn step(&mut self, setpoint: f64, measured: f64) -> Result<f64> {
        FuzzyPdActuator::step(self, setpoint, measured)
    }
    fn reset(&mut self) {
        FuzzyPdActuator::reset(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[allow(unused_imports)]
    use crate::test_prelude::*;

    #[test]
    fn moved_limits_clamp_the_command_and_bad_limits_are_refused() {
        let mut a = FuzzyPdActuator::new(params(), 0.4, -0.5, 0.5).unwrap();
        a.set_limits(-0.5, 0.1).unwrap();
        assert_eq!(a.command(), 0.1);
        assert!(a.set_limits(0.2, 0.1).is_err());
        assert!(a.set_limits(f64::NAN, 0.1).is_err());
        // Refused limits leave the state as it was.
        assert_eq!(a.command(), 0.1);
    }

    #[test]
    fn forgetting_the_previous_error_restarts_the_rate_at_zero() {
        // After a gap the rate term starts at 0: the step equals a fresh controller's.
        let mut a = FuzzyPd::new(params()).unwrap();
        a.step(0.0, 0.01).unwrap();
        a.forget_previous_error();
        let after_gap = a.step(0.0, -0.02).unwrap();
        let mut fresh = FuzzyPd::new(params()).unwrap();
        fresh.step(0.0, 0.01).unwrap();
        let mut no_rate = FuzzyPd::new(FuzzyPdParams {
            gr: 0.0,
            ..params()
        })
        .unwrap();
        no_rate.step(0.0, 0.01).unwrap();
        assert_eq!(after_gap, no_rate.step(0.0, -0.02).unwrap());
        assert_ne!(after_gap, fresh.step(0.0, -0.02).unwrap());
    }

    fn params() -> FuzzyPdParams {
        FuzzyPdParams {
            ge: 2.0,
            gr: 0.1,
            gu: 0.5,
            l: 1.0,
            dt: 0.01,
            theta: 0.3,
            inc: 0.2,
            ramp: RampMode::Hold,
        }
    }

    #[test]
    fn first_tick_has_no_rate_and_later_ticks_use_4_38() {
        let mut c = FuzzyPd::new(params()).unwrap();
        // error 0.1 -> E = 0.2 <= θ: gain Gu, rate 0.
        let u0 = c.step(0.1, 0.0).unwrap();
        assert!((u0 - 0.5 * fuzzy_pd(0.2, 0.0, 1.0)).abs() < 1e-15);
        // error 0.12: rate = 0.02 / 0.01 = 2 /s, R = 0.2.
        let u1 = c.step(0.12, 0.0).unwrap();
        assert!((u1 - 0.5 * fuzzy_pd(0.24, 0.2, 1.0)).abs() < 1e-15);
    }

    #[test]
    fn incremental_gain_ramps_outside_theta_and_caps_at_gu() {
        let mut c = FuzzyPd::new(params()).unwrap();
        // error 1 -> E = 2 > θ, constant error so rate 0 after the first tick.
        let gains: [f64; 5] =
            core::array::from_fn(|_| c.step(1.0, 0.0).unwrap() / fuzzy_pd(2.0, 0.0, 1.0));
        let want = [0.0, 0.2, 0.4, 0.5, 0.5];
        for (g, w) in gains.iter().zip(want) {
            assert!((g - w).abs() < 1e-12, "{gains:?}");
        }
        // Back inside θ: full gain Gu; Hold keeps G_inc at its value.
        let u = c.step(0.1, 0.0).unwrap();
        assert!(u.is_finite());
        assert_eq!(c.incremental_gain(), 0.5);
        c.reset();
        assert_eq!(c.incremental_gain(), 0.0);
    }

    #[test]
    fn restart_mode_resets_the_ramp_inside_theta() {
        let mut c = FuzzyPd::new(FuzzyPdParams {
            ramp: RampMode::Restart,
            ..params()
        })
        .unwrap();
        c.step(1.0, 0.0).unwrap();
        c.step(1.0, 0.0).unwrap();
        assert!(c.incremental_gain() > 0.0);
        c.step(0.0, 0.0).unwrap();
        assert_eq!(c.incremental_gain(), 0.0);
    }

    #[test]
    fn actuator_clamps_without_windup() {
        let mut a = FuzzyPdActuator::new(params(), 0.0, -0.1, 0.1).unwrap();
        for _ in 0..100 {
            a.step(1.0, 0.0).unwrap();
        }
        assert_eq!(a.command(), 0.1);
        // One tick of opposite error moves the command off the limit at once.
        let c = a.step(-1.0, 0.0).unwrap();
        assert!(c < 0.1, "{c}");
    }

    #[test]
    fn bad_parameters_are_named() {
        let cases: [(FuzzyPdParams, &str); 6] = [
            (FuzzyPdParams { l: 0.0, ..params() }, "l = 0"),
            (
                FuzzyPdParams {
                    dt: -0.01,
                    ..params()
                },
                "dt",
            ),
            (
                FuzzyPdParams {
                    theta: -1.0,
                    ..params()
                },
                "theta",
            ),
            (
                FuzzyPdParams {
                    inc: 0.0,
                    ..params()
                },
                "inc",
            ),
            (
                FuzzyPdParams {
                    ge: f64::NAN,
                    ..params()
                },
                "ge",
            ),
            (
                FuzzyPdParams {
                    gu: 0.0,
                    ..params()
                },
                "gu",
            ),
        ];
        for (p, name) in cases {
            let msg = FuzzyPd::new(p).unwrap_err().to_string();
            assert!(msg.contains(name), "{msg}");
        }
        let mut c = FuzzyPd::new(params()).unwrap();
        assert!(
            c.step(f64::NAN, 0.0)
                .unwrap_err()
                .to_string()
                .contains("setpoint")
        );
        assert!(
            c.step(0.0, f64::INFINITY)
                .unwrap_err()
                .to_string()
                .contains("measured")
        );
        assert!(FuzzyPdActuator::new(params(), 1.0, -0.1, 0.1).is_err());
        assert!(FuzzyPdActuator::new(params(), 0.0, 0.1, -0.1).is_err());
    }

    /// Regression: set point and measurement both finite but their difference beyond
    /// f64::MAX gave an infinite error, then inf − inf = NaN for the rate and a NaN
    /// increment; with Gr = 0, 0·inf was NaN too. The error saturates: a huge positive
    /// error with no rate is region IC9 with R = 0, u* = L/2, times G_u (G_inc is 0 on
    /// the first tick, so that one is 0).
    #[test]
    fn overflowing_error_saturates_instead_of_nan() {
        for gr in [0.0, 0.1] {
            let mut c = FuzzyPd::new(FuzzyPdParams { gr, ..params() }).unwrap();
            let big = f64::MAX;
            let u0 = c.step(big, -big).unwrap();
            let u1 = c.step(big, -big).unwrap();
            let u2 = c.step(-big, big).unwrap();
            assert_eq!(u0, 0.0);
            // G_inc = inc = 0.2 on the second tick; rate 0 -> u* = L/2.
            assert!((u1 - 0.2 * 0.5).abs() < 1e-15, "{u1}");
            assert!(u2.is_finite() && u2 <= 0.0, "{u2}");
        }
    }
}
