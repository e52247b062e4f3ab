//! A whole walk: the chapter's single-support cubics \[4.55\]–\[4.61\] chained over N
//! steps with alternating legs, joined by double-support phases, with a lateral weight
//! shift and the planned ZMP set point (section 5.6).

use nalgebra::{Vector2, Vector3};

use super::cubic::{Cubic, Derivative};
use super::single_support::{FootHeight, FootHeightParams, HipForward, HipForwardParams};
use crate::error::{Error, Interval, Result, finite, in_range, positive};
use crate::kinematics::Side;

/// The most samples [`Gait::times`] and [`Gait::sample_grid`] produce [-].
pub const MAX_GRID_SAMPLES: usize = 10_000_000;

/// Phase of the walk at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase {
    /// Both feet on the ground (also before the walk and after it). Code 0.
    DoubleSupport,
    /// Single support on the left foot (the right foot swings). Code 1.
    LeftSupport,
    /// Single support on the right foot (the left foot swings). Code 2.
    RightSupport,
}

impl Phase {
    /// Numeric code: 0 double support, 1 left foot standing, 2 right foot standing.
    pub fn code(self) -> u8 {
        match self {
            Phase::DoubleSupport => 0,
            Phase::LeftSupport => 1,
            Phase::RightSupport => 2,
        }
    }

    /// The standing foot in single support, `None` in double support.
    pub fn stance(self) -> Option<Side> {
        match self {
            Phase::DoubleSupport => None,
            Phase::LeftSupport => Some(Side::Left),
            Phase::RightSupport => Some(Side::Right),
        }
    }
}

/// Parameters of a walk. Times in [s], lengths in [m], world frame x forward, y left,
/// z up, the ground at z = 0. Foot positions are the sole points (under the ankles).
///
/// Timeline: an initial double support of `t_start` (the pelvis shifts over the first
/// stance foot, then holds for `t_hold`), then `steps` steps of period T = `period`,
/// each a single support of T_s = `t_s` (the chapter's `kT < t <= kT + T_s`) followed
/// by a double support of T − T_s (weight shift to the next stance foot, then the
/// hold), and after the last touch-down a final double support of
/// T − T_s + `t_end` back to the middle of the feet. Total: `t_start + N·T + t_end`.
///
/// Feet start side by side at x = 0; step k (0-based) puts the swing foot at
/// x = (k + 1)·L_s, except the last, which closes the feet (lands beside the stance
/// foot): the walk advances (N − 1)·L_s and the first and last steps are half steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitParams {
    /// Step length L_s [m] > 0: the distance between successive foot placements.
    pub step_length: f64,
    /// Step period T [s] > 0.
    pub period: f64,
    /// Single-support period T_s [s], in (0, T): the walk needs a double support.
    pub t_s: f64,
    /// End of the hip's second forward piece T_p [s], in (0, T] (\[4.56\]).
    pub t_p: f64,
    /// End of the hip's first forward piece T_1 [s], in (0, T_p) (\[4.56\]).
    pub t1: f64,
    /// Time of the swing foot's apex T_m [s], in (0, T_s) (\[4.61\]).
    pub t_m: f64,
    /// Apex height of the swing foot z_fm [m] > 0 (\[4.61\]).
    pub z_fm: f64,
    /// Hip forward velocity at lift-off v_xhs [m/s] (\[4.56\]).
    pub v_xhs: f64,
    /// Hip forward velocity at T_p, v_xhe [m/s] (\[4.56\]).
    pub v_xhe: f64,
    /// Hip forward acceleration at lift-off a_0 [m/s²] (\[4.56\]).
    pub a0: f64,
    /// Hip x relative to the stance foot at lift-off (x_hs − x_stance) [m].
    pub hip_x_start: f64,
    /// Hip x relative to the stance foot at T_1 (x_hl − x_stance) [m].
    pub hip_x_mid: f64,
    /// Hip x relative to the stance foot at T_p (x_he − x_stance) [m].
    pub hip_x_end: f64,
    /// Hip (pelvis origin) height above the ground [m] > 0; \[4.55\] with
    /// z_hs = z_he and zero end velocities, i.e. constant.
    pub hip_height: f64,
    /// Lateral weight shift: in single support the pelvis is at this multiple of the
    /// stance foot's y [-], in [0, 3] (about 1.3 for the Dany walker).
    pub lateral_shift: f64,
    /// Distance between the feet's centre lines in y [m] > 0.
    pub foot_spacing: f64,
    /// Number of steps N >= 1.
    pub steps: usize,
    /// Which foot stands during the first step.
    pub first_stance: Side,
    /// Initial double support [s] > t_hold: the weight shift onto the first stance foot.
    pub t_start: f64,
    /// Final double support after the last step's period [s] > 0.
    pub t_end: f64,
    /// Hold at the end of each double-support weight shift, before lift-off [s],
    /// in [0, min(t_start, T − T_s)).
    pub t_hold: f64,
}

impl GaitParams {
    /// A slow, quasi-static walk of the Dany walker: 4 steps of 3 cm,
    /// T = 1.8 s, T_s = 0.8 s, apex 12 mm at T_m = 0.4 s, pelvis at 1.3x the stance
    /// foot's y, hip 0.2 m high.
    pub const DANY_WALKER: GaitParams = GaitParams {
        step_length: 0.03,
        period: 1.8,
        t_s: 0.8,
        t_p: 0.8,
        t1: 0.4,
        t_m: 0.4,
        z_fm: 0.012,
        v_xhs: 0.01,
        v_xhe: 0.01,
        a0: 0.0,
        hip_x_start: 0.005,
        hip_x_mid: 0.01,
        hip_x_end: 0.015,
        hip_height: 0.2,
        lateral_shift: 1.3,
        foot_spacing: 0.08,
        steps: 4,
        first_stance: Side::Left,
        t_start: 1.0,
        t_end: 0.5,
        t_hold: 0.2,
    };
}

impl Default for GaitParams {
    fn default() -> Self {
        Self::DANY_WALKER
    }
}

/// One instant of a walk (positions [m], or their derivatives [m/s], [m/s²]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitSample {
    /// Pelvis origin (the hip point between the hip joints), world frame.
    pub hip: Vector3<f64>,
    /// Left sole point, world frame.
    pub left_foot: Vector3<f64>,
    /// Right sole point, world frame.
    pub right_foot: Vector3<f64>,
    /// Phase at this instant.
    pub phase: Phase,
    /// Planned ZMP set point (x, y) on the ground: the middle of the feet when standing,
    /// under the stance foot in single support, moving between them (same smooth profile
    /// as the weight shift) in double support. The balance controller tracks its y.
    pub zmp_ref: Vector2<f64>,
    /// Index of the current step (0-based), `None` before the first lift-off.
    pub step: Option<usize>,
}

/// A planned walk, sampled at any time without allocating.
///
/// Continuity (position and velocity are continuous everywhere, the walk starts and
/// ends at rest): the hip's forward position is the chapter's \[4.57\] (with E8) on
/// `[0, T_p]` of each step and a cubic Hermite join from (x_he, v_xhe) to the next
/// step's (x_hs, v_xhs) on `[T_p, T]`; the pelvis's lateral shift and the ZMP set point
/// are cubic Hermite pieces with zero end velocities; the feet are \[4.60\], \[4.61\].
/// The acceleration is NOT continuous at: lift-off and touch-down (feet: 6Δ/T_s² is
/// not 0; hip x: a_0 vs the join's end), T_1 and T_m (see the pieces), and the start and
/// end of each lateral shift. It is continuous inside every piece.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gait {
    p: GaitParams,
    hip_x: HipForward,
    /// Relative to the stance foot, on `[T_p, T]`, ends at `L_s + hip_x_start`.
    hip_x_join: Option<Cubic>,
    /// Relative to the last stance foot, `[T_p, T + t_end]`, ends at 0 at rest.
    hip_x_final: Cubic,
    /// `[0, t_start]`, from 0 at rest to hip_x_start at v_xhs.
    hip_x_initial: Cubic,
    foot_z: FootHeight,
    /// Unit step shapes 0 -> 1 with zero end velocities.
    shift_initial: Cubic,
    shift_between: Cubic,
    shift_final: Cubic,
    foot_x: Cubic,
}

impl Gait {
    /// Validates every parameter (errors name it and give the accepted range) and plans
    /// the walk.
    pub fn new(p: GaitParams) -> Result<Self> {
        positive("step_length", p.step_length)?;
        let t = positive("period", p.period)?;
        in_range("t_s", p.t_s, Interval::open(0.0, t))?;
        in_range("t_p", p.t_p, Interval::open_closed(0.0, t))?;
        in_range("t1", p.t1, Interval::open(0.0, p.t_p))?;
        in_range("t_m", p.t_m, Interval::open(0.0, p.t_s))?;
        positive("z_fm", p.z_fm)?;
        finite("v_xhs", p.v_xhs)?;
        finite("v_xhe", p.v_xhe)?;
        finite("a0", p.a0)?;
        finite("hip_x_start", p.hip_x_start)?;
        finite("hip_x_mid", p.hip_x_mid)?;
        finite("hip_x_end", p.hip_x_end)?;
        positive("hip_height", p.hip_height)?;
        in_range("lateral_shift", p.lateral_shift, Interval::closed(0.0, 3.0))?;
        positive("foot_spacing", p.foot_spacing)?;
        if p.steps == 0 {
            return Err(Error::OutOfRange {
                parameter: "steps",
                value: 0.0,
                accepted: Interval::closed_open(1.0, f64::INFINITY),
            });
        }
        positive("t_end", p.t_end)?;
        let hold_max = (t - p.t_s).min(finite("t_start", p.t_start)?);
        in_range("t_hold", p.t_hold, Interval::closed_open(0.0, hold_max))?;
        in_range(
            "t_start",
            p.t_start,
            Interval::open(p.t_hold, f64::INFINITY),
        )?;

        let hip_x = HipForward::build(HipForwardParams {
            x_hs: p.hip_x_start,
            x_hl: p.hip_x_mid,
            x_he: p.hip_x_end,
            v_xhs: p.v_xhs,
            v_xhe: p.v_xhe,
            a0: p.a0,
            t1: p.t1,
            t_p: p.t_p,
        });
        let next_start = p.step_length + p.hip_x_start;
        let hip_x_join = if p.t_p < t {
            Some(Cubic::hermite_unchecked(
                p.t_p,
                p.hip_x_end,
                p.v_xhe,
                t,
                next_start,
                p.v_xhs,
            ))
        } else {
            let scale = 1e-9 * (1.0 + next_start.abs() + p.v_xhs.abs());
            if p.steps > 1
                && ((p.hip_x_end - next_start).abs() > scale || (p.v_xhe - p.v_xhs).abs() > scale)
            {
                return Err(Error::Invalid {
                    parameter: "t_p",
                    message: "t_p = T leaves no double-support join for the hip: it needs \
                              hip_x_end = step_length + hip_x_start and v_xhe = v_xhs (or use t_p < T)",
                });
            }
            None
        };
        let hip_x_final =
            Cubic::hermite_unchecked(p.t_p, p.hip_x_end, p.v_xhe, t + p.t_end, 0.0, 0.0);
        let shift_end = p.t_start - p.t_hold;
        let hip_x_initial =
            Cubic::hermite_unchecked(0.0, 0.0, 0.0, p.t_start, p.hip_x_start, p.v_xhs);
        let foot_z = FootHeight::build(FootHeightParams {
            z_fs: 0.0,
            z_fm: p.z_fm,
            z_fe: 0.0,
            t_m: p.t_m,
            t_s: p.t_s,
        });
        // Finite parameters can still overflow a cubic (huge lengths, subnormal times).
        let ok = |c: Cubic| c.finite_over_piece("GaitParams");
        Ok(Self {
            p,
            hip_x: hip_x.finite_over_pieces("GaitParams")?,
            hip_x_join: hip_x_join.map(ok).transpose()?,
            hip_x_final: ok(hip_x_final)?,
            hip_x_initial: ok(hip_x_initial)?,
            foot_z: foot_z.finite_over_pieces("GaitParams")?,
            shift_initial: ok(Cubic::hermite_unchecked(0.0, 0.0, 0.0, shift_end, 1.0, 0.0))?,
            shift_between: ok(Cubic::hermite_unchecked(
                p.t_s,
                0.0,
                0.0,
                t - p.t_hold,
                1.0,
                0.0,
            ))?,
            shift_final: ok(Cubic::hermite_unchecked(
                p.t_s,
                0.0,
                0.0,
                t + p.t_end,
                1.0,
                0.0,
            ))?,
            foot_x: ok(Cubic::hermite_unchecked(0.0, 0.0, 0.0, p.t_s, 1.0, 0.0))?,
        })
    }

    /// The parameters the walk was planned from.
    pub fn params(&self) -> &GaitParams {
        &self.p
    }

    /// Total duration [s]: `t_start + N·T + t_end`.
    pub fn duration(&self) -> f64 {
        self.p.t_start + self.p.steps as f64 * self.p.period + self.p.t_end
    }

    /// Start time of step k [s] (its lift-off).
    pub fn step_start(&self, k: usize) -> f64 {
        self.p.t_start + k as f64 * self.p.period
    }

    fn stance_side(&self, k: usize) -> Side {
        if k.is_multiple_of(2) {
            self.p.first_stance
        } else {
            self.p.first_stance.other()
        }
    }

    /// Where step k's swing foot lands [m].
    fn landing(&self, k: usize) -> f64 {
        let n = self.p.steps;
        if k + 1 < n {
            (k + 1) as f64 * self.p.step_length
        } else {
            (n - 1) as f64 * self.p.step_length
        }
    }

    /// x of step k's stance foot [m].
    fn stance_x(&self, k: usize) -> f64 {
        if k == 0 { 0.0 } else { self.landing(k - 1) }
    }

    /// x of step k's swing foot at lift-off [m].
    fn swing_from(&self, k: usize) -> f64 {
        if k < 2 { 0.0 } else { self.landing(k - 2) }
    }

    fn foot_y(&self, side: Side) -> f64 {
        side.sign() * 0.5 * self.p.foot_spacing
    }

    /// The walk at time `t` [s] from its start: positions [m]. Before 0 and after
    /// [`Gait::duration`] the robot stands still (held constant). Allocation-free.
    #[inline]
    pub fn sample(&self, t: f64) -> GaitSample {
        self.eval(t, Derivative::Position)
    }

    /// Positions [m], velocities [m/s] or accelerations [m/s²] of the hip, both feet
    /// and the ZMP set point at time `t` [s] (phase and step as in [`Gait::sample`]).
    pub fn eval(&self, t: f64, d: Derivative) -> GaitSample {
        let p = &self.p;
        let pos = matches!(d, Derivative::Position);
        let k0 = if pos { 1.0 } else { 0.0 };
        let hip_z = p.hip_height * k0;
        let half = 0.5 * p.foot_spacing * k0;
        if t.is_nan() || t < p.t_start {
            // Initial double support: the weight shift onto the first stance foot.
            let tau = if t.is_nan() { 0.0 } else { t };
            let y_st = self.foot_y(p.first_stance);
            let s = self.shift_initial.eval(tau, d);
            return GaitSample {
                hip: Vector3::new(
                    self.hip_x_initial.eval(tau, d),
                    p.lateral_shift * y_st * s,
                    hip_z,
                ),
                left_foot: Vector3::new(0.0, half, 0.0),
                right_foot: Vector3::new(0.0, -half, 0.0),
                phase: Phase::DoubleSupport,
                zmp_ref: Vector2::new(0.0, y_st * s),
                step: None,
            };
        }
        let n = p.steps;
        let rel = t - p.t_start;
        let k = ((rel / p.period) as usize).min(n - 1);
        let tau = rel - k as f64 * p.period;
        let last = k + 1 == n;
        let stance = self.stance_side(k);
        let y_st = self.foot_y(stance);
        let x_st = self.stance_x(k);
        let x_from = self.swing_from(k);
        let x_to = self.landing(k);

        // Swing foot [4.60], [4.61]; the stance foot is still.
        let swing_x = x_from * k0 + (x_to - x_from) * self.foot_x.eval(tau, d);
        let swing_z = self.foot_z.eval(tau, d);
        let stance_foot = Vector3::new(x_st * k0, y_st * k0, 0.0);
        let swing_foot = Vector3::new(swing_x, -y_st * k0, swing_z);
        let (left_foot, right_foot) = match stance {
            Side::Left => (stance_foot, swing_foot),
            Side::Right => (swing_foot, stance_foot),
        };

        // Hip forward [4.57] (E8) and its double-support join.
        let hip_x_rel = if tau <= p.t_p {
            self.hip_x.eval(tau, d)
        } else if last {
            self.hip_x_final.eval(tau, d)
        } else {
            match &self.hip_x_join {
                Some(c) => c.eval(tau, d),
                None => self.hip_x.eval(tau, d),
            }
        };
        // Lateral shift and ZMP set point.
        let (shift, zmp_x) = if tau <= p.t_s {
            (if pos { 1.0 } else { 0.0 }, x_st * k0)
        } else if last {
            let u = self.shift_final.eval(tau, d);
            (k0 - u, x_st * k0)
        } else {
            let u = self.shift_between.eval(tau, d);
            (k0 - 2.0 * u, x_st * k0 + (x_to - x_st) * u)
        };
        let phase = if tau <= p.t_s {
            match stance {
                Side::Left => Phase::LeftSupport,
                Side::Right => Phase::RightSupport,
            }
        } else {
            Phase::DoubleSupport
        };
        // At the very end (t > duration) the phase is double support and all is held.
        let phase = if t > self.duration() {
            Phase::DoubleSupport
        } else {
            phase
        };
        GaitSample {
            hip: Vector3::new(x_st * k0 + hip_x_rel, p.lateral_shift * y_st * shift, hip_z),
            left_foot,
            right_foot,
            phase,
            zmp_ref: Vector2::new(zmp_x, y_st * shift),
            step: Some(k),
        }
    }

    /// Sample times `0, dt, 2dt, ...` up to and including the duration (the last sample
    /// is at the duration) [s]. `dt` must be in \[duration / [`MAX_GRID_SAMPLES`],
    /// duration\] (a finer grid would not fit in memory).
    #[cfg(feature = "alloc")]
    pub fn times(&self, dt: f64) -> Result<alloc::vec::Vec<f64>> {
        let dur = self.duration();
        in_range(
            "dt",
            dt,
            Interval::closed(dur / MAX_GRID_SAMPLES as f64, dur),
        )?;
        let n = (dur / dt + 1e-9) as usize;
        let mut ts: alloc::vec::Vec<f64> = (0..=n).map(|i| i as f64 * dt).collect();
        if dur - ts[n] > 1e-9 * dur {
            ts.push(dur);
        }
        Ok(ts)
    }

    /// The walk over the grid of [`Gait::times`].
    #[cfg(feature = "alloc")]
    pub fn sample_grid(&self, dt: f64) -> Result<alloc::vec::Vec<GaitSample>> {
        Ok(self
            .times(dt)?
            .into_iter()
            .map(|t| self.sample(t))
            .collect())
    }
}
