//! A dynamic walk planned from the ZMP (beyond the chapter): the cart-table model with
//! preview control of the zero moment point (Kajita et al., 2003), and a walking pattern
//! that plans the centre of mass from a footstep plan with it.
//!
//! The chapter's cubic gait ([`super::Gait`]) is quasi-static: the pelvis is carried over
//! the stance foot before the swing foot lifts, so each step takes about 1.8 s. A dynamic
//! walk lets the centre of mass (COM) swing and fall toward the next foot, and asks only
//! that the ZMP stay in the support polygon: the COM motion is found from the ZMP that the
//! feet allow.
//!
//! **Cart-table model.** A point mass at the constant height z_c over the ground, moving
//! horizontally, has its ZMP at
//!
//! ```text
//!     p = x − (z_c / g)·ẍ                       (per horizontal axis)
//! ```
//!
//! (the ZMP of [4.5]–[4.8] for one mass with z̈ = 0). With the jerk u = x⃛ as input and the
//! state X = (x, ẋ, ẍ), sampled every Δt, the model is exact:
//! X_{k+1} = A X_k + B u_k, p_k = C X_k with A = [[1, Δt, Δt²/2], [0, 1, Δt], [0, 0, 1]],
//! B = (Δt³/6, Δt²/2, Δt), C = (1, 0, −z_c/g).
//!
//! **Preview control.** The jerk minimizes Σ Q·(p − p_ref)² + R·Δu² over an infinite
//! horizon given the reference N_L samples ahead. With the integral of the ZMP error in
//! the state (the augmented system Ã = [[1, CA], [0, A]], B̃ = (CB, B), I⃗ = (1, 0, 0, 0)),
//! P solves the discrete algebraic Riccati equation
//!
//! ```text
//!     P = ÃᵀPÃ − ÃᵀPB̃ (R + B̃ᵀPB̃)⁻¹ B̃ᵀPÃ + diag(Q, 0, 0, 0)
//! ```
//!
//! and with K = (R + B̃ᵀPB̃)⁻¹ B̃ᵀPÃ = (G_i, G_x), Ã_c = Ã − B̃K, X̃₁ = −Ã_cᵀ P I⃗,
//! X̃_j = Ã_cᵀ X̃_{j−1}, the preview gains G_p(1) = −G_i, G_p(j) = (R + B̃ᵀPB̃)⁻¹ B̃ᵀ X̃_{j−1}:
//!
//! ```text
//!     u_k = −G_i Σ_{i≤k} (p_i − p_ref,i) − G_x X_k − Σ_{j=1..N_L} G_p(j) p_ref,k+j
//! ```
//!
//! **The pattern** ([`PreviewGait`]): footsteps from a step length (forward or backward),
//! a sideways step and the foot spacing; the ZMP reference held at a point of the stance
//! foot in single support (`zmp_forward` ahead of the sole point, where the Dany walker's
//! triangle of sensors is widest), moved with a smooth step from foot to foot in double
//! support; the COM from the preview controller on both axes; the pelvis placed (for a
//! constant hip height) so that the multibody COM of the whole pose — legs through the
//! inverse kinematics, [`BipedMassModel`] — is the planned COM; the swing foot on a
//! minimum-jerk path forward and a height 64·h·s³(1 − s)³ (zero velocity and acceleration
//! at lift-off and touch-down, the apex h at mid-swing).

use alloc::vec::Vec;

use nalgebra::{Matrix3, Matrix4, RowVector3, RowVector4, Vector2, Vector3, Vector4};

use super::gait::{GaitSample, Phase};
use crate::error::{Error, Interval, Result, finite, in_range, positive};
use crate::kinematics::{BipedMassModel, LINKS, LegGeometry, Side};
use crate::math;

/// The most steps a preview walk plans (its plan is made, and kept, before it starts).
pub const MAX_STEPS: usize = 10_000;

/// Standard gravity of the cart-table model \[m/s²\].
pub const GRAVITY: f64 = 9.81;

/// The cart-table model of one horizontal axis: a mass at the constant height
/// `com_height` \[m\] driven by its jerk, sampled every `dt` \[s\] (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartTable {
    /// Height of the centre of mass z_c \[m\], in (0, 10\].
    pub com_height: f64,
    /// Sampling period Δt \[s\], in (0, 1\].
    pub dt: f64,
}

impl CartTable {
    /// A checked model. Errors name `com_height` or `dt` and their range.
    pub fn new(com_height: f64, dt: f64) -> Result<Self> {
        in_range("com_height", com_height, Interval::open_closed(0.0, 10.0))?;
        in_range("dt", dt, Interval::open_closed(0.0, 1.0))?;
        Ok(Self { com_height, dt })
    }

    /// State matrix A of X = (x, ẋ, ẍ) \[-\].
    pub fn a(&self) -> Matrix3<f64> {
        let t = self.dt;
        Matrix3::new(1.0, t, 0.5 * t * t, 0.0, 1.0, t, 0.0, 0.0, 1.0)
    }

    /// Input vector B of the jerk.
    pub fn b(&self) -> Vector3<f64> {
        let t = self.dt;
        Vector3::new(t * t * t / 6.0, 0.5 * t * t, t)
    }

    /// Output row C: the ZMP p = C·X \[m\].
    pub fn c(&self) -> RowVector3<f64> {
        RowVector3::new(1.0, 0.0, -self.com_height / GRAVITY)
    }

    /// The ZMP \[m\] of the state `x` (position \[m\], velocity \[m/s\], acceleration
    /// \[m/s²\]).
    pub fn zmp(&self, x: &Vector3<f64>) -> f64 {
        (self.c() * x)[0]
    }

    /// The state after one period of constant jerk `u` \[m/s³\].
    pub fn step(&self, x: &Vector3<f64>, u: f64) -> Vector3<f64> {
        self.a() * x + self.b() * u
    }
}

/// Weights and horizon of the preview controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreviewParams {
    /// How far ahead the ZMP reference is used \[s\], in \[Δt, 10\]. The preview gains
    /// fade about as e^(−ωt), ω = √(g/z_c): about 7/ω (1 s for z_c = 0.15 m) leaves
    /// 10⁻³ of the first gain.
    pub preview_time: f64,
    /// Weight Q of the squared ZMP error \[1/m²\] (> 0).
    pub zmp_weight: f64,
    /// Weight R of the squared jerk increment \[s⁶/m²\] (> 0).
    pub jerk_weight: f64,
}

impl PreviewParams {
    /// Kajita et al.'s weights (Q = 1, R = 10⁻⁶) and a 1 s preview.
    pub const DEFAULT: Self = Self {
        preview_time: 1.0,
        zmp_weight: 1.0,
        jerk_weight: 1e-6,
    };
}

impl Default for PreviewParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Most iterations of the Riccati recursion before it is declared not converged.
const RICCATI_ITERATIONS: usize = 200_000;

/// The preview controller of one cart-table axis: the Riccati solution and the gains.
#[derive(Debug, Clone, PartialEq)]
pub struct PreviewController {
    model: CartTable,
    params: PreviewParams,
    riccati: Matrix4<f64>,
    gain_integral: f64,
    gain_state: RowVector3<f64>,
    gain_preview: Vec<f64>,
}

/// The augmented model (Ã, B̃) of the ZMP error's integral and the state.
fn augmented(model: &CartTable) -> (Matrix4<f64>, Vector4<f64>) {
    let (a, b, c) = (model.a(), model.b(), model.c());
    let ca = c * a;
    let cb = (c * b)[0];
    let mut at = Matrix4::zeros();
    at[(0, 0)] = 1.0;
    for j in 0..3 {
        at[(0, j + 1)] = ca[j];
        for i in 0..3 {
            at[(i + 1, j + 1)] = a[(i, j)];
        }
    }
    let bt = Vector4::new(cb, b[0], b[1], b[2]);
    (at, bt)
}

impl PreviewController {
    /// Solves the Riccati equation and computes the gains for `model` and `params`.
    ///
    /// Errors: a preview time outside \[Δt, 10\] s, weights that are not > 0, or a Riccati
    /// recursion that does not converge.
    pub fn new(model: CartTable, params: PreviewParams) -> Result<Self> {
        let model = CartTable::new(model.com_height, model.dt)?;
        in_range(
            "preview_time",
            params.preview_time,
            Interval::closed(model.dt, 10.0),
        )?;
        positive("zmp_weight", params.zmp_weight)?;
        positive("jerk_weight", params.jerk_weight)?;
        let (a, b) = augmented(&model);
        let mut q = Matrix4::zeros();
        q[(0, 0)] = params.zmp_weight;
        let r = params.jerk_weight;
        let mut p = q;
        let mut converged = false;
        for _ in 0..RICCATI_ITERATIONS {
            let pb = p * b;
            let s = r + b.dot(&pb);
            let bpa: RowVector4<f64> = pb.transpose() * a;
            let mut next = a.transpose() * p * a - bpa.transpose() * bpa / s + q;
            next = 0.5 * (next + next.transpose());
            let change = (next - p).norm();
            p = next;
            if change <= 1e-13 * p.norm().max(1.0) {
                converged = true;
                break;
            }
        }
        if !converged || !p.iter().all(|v| v.is_finite()) {
            return Err(Error::Invalid {
                parameter: "zmp_weight, jerk_weight, dt, com_height",
                message: "the preview controller's Riccati recursion did not converge \
                          (try weights closer to Q = 1, R = 1e-6, or a longer dt)",
            });
        }
        let pb = p * b;
        let s = r + b.dot(&pb);
        let k: RowVector4<f64> = pb.transpose() * a / s;
        let ac = a - b * k;
        let n = math::round(params.preview_time / model.dt).max(1.0) as usize;
        let mut gain_preview = Vec::with_capacity(n);
        gain_preview.push(-k[0]);
        let mut e1 = Vector4::zeros();
        e1[0] = 1.0;
        let mut x = -(ac.transpose() * p * e1);
        for _ in 1..n {
            gain_preview.push(b.dot(&x) / s);
            x = ac.transpose() * x;
        }
        Ok(Self {
            model,
            params,
            riccati: p,
            gain_integral: k[0],
            gain_state: RowVector3::new(k[1], k[2], k[3]),
            gain_preview,
        })
    }

    /// The model.
    pub fn model(&self) -> &CartTable {
        &self.model
    }

    /// The weights and horizon.
    pub fn params(&self) -> &PreviewParams {
        &self.params
    }

    /// The solution P of the Riccati equation (augmented state: error integral, x, ẋ, ẍ).
    pub fn riccati(&self) -> &Matrix4<f64> {
        &self.riccati
    }

    /// G_i, the gain on the integral of the ZMP error \[1/(m·s³)·m\].
    pub fn gain_integral(&self) -> f64 {
        self.gain_integral
    }

    /// G_x, the state gains.
    pub fn gain_state(&self) -> RowVector3<f64> {
        self.gain_state
    }

    /// G_p(1..=N_L), the preview gains of the reference 1..=N_L samples ahead.
    pub fn gain_preview(&self) -> &[f64] {
        &self.gain_preview
    }

    /// The closed-loop matrix Ã − B̃K of the augmented system (its eigenvalues are inside
    /// the unit circle).
    pub fn closed_loop(&self) -> Matrix4<f64> {
        let (a, b) = augmented(&self.model);
        let k = RowVector4::new(
            self.gain_integral,
            self.gain_state[0],
            self.gain_state[1],
            self.gain_state[2],
        );
        a - b * k
    }

    /// The COM states (x \[m\], ẋ \[m/s\], ẍ \[m/s²\]) at every sample of `zmp_ref` \[m\]
    /// (one per Δt), from the state `start`; past its end the reference is held at its
    /// last value. Errors: an empty or non-finite reference.
    pub fn plan(&self, zmp_ref: &[f64], start: Vector3<f64>) -> Result<Vec<Vector3<f64>>> {
        if zmp_ref.is_empty() {
            return Err(Error::Empty {
                parameter: "zmp_ref",
            });
        }
        for &v in zmp_ref {
            finite("zmp_ref", v)?;
        }
        for &v in start.iter() {
            finite("start", v)?;
        }
        // The model is invariant under a shift of the horizontal origin, the truncated
        // preview sum is not quite (G_x,1 + Σ G_p ≈ 5·10⁻⁴·G_x,1 for a 1 s preview): the
        // plan is made relative to the first reference, so a constant reference keeps the
        // COM at rest on it.
        let origin = zmp_ref[0];
        let n = zmp_ref.len();
        let mut out = Vec::with_capacity(n);
        let mut x = start - Vector3::new(origin, 0.0, 0.0);
        let mut integral = 0.0;
        for k in 0..n {
            integral += self.model.zmp(&x) - (zmp_ref[k] - origin);
            let mut u = -self.gain_integral * integral - (self.gain_state * x)[0];
            for (j, g) in self.gain_preview.iter().enumerate() {
                u -= g * (zmp_ref[(k + j + 1).min(n - 1)] - origin);
            }
            out.push(x + Vector3::new(origin, 0.0, 0.0));
            x = self.model.step(&x, u);
        }
        Ok(out)
    }
}

/// A dynamic walk's footsteps and timing. Lengths \[m\], times \[s\], world frame x
/// forward, y left; feet start side by side at x = 0, y = ±spacing/2.
///
/// Timeline: an initial double support `t_start` (the ZMP moves onto the first stance
/// foot in its second half), then `steps` steps of `step_time` T, each a single support of
/// T − `double_support` followed by a double support of `double_support` (the ZMP moves
/// to the foot that just landed), and a final double support `t_end` (the ZMP back to the
/// middle of the feet). Step k puts the swing foot `step_length` ahead of the stance foot
/// (behind it if negative) and, if its side is the side of `lateral_step`, that much
/// further out; the last step closes the feet beside the stance foot. The walk covers
/// (N − 1)·L forward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreviewGaitParams {
    /// Forward distance between successive foot placements L \[m\], in \[−0.1, 0.1\]
    /// (negative: backward).
    pub step_length: f64,
    /// Sideways distance per step of the leading foot \[m\], in \[−0.05, 0.05\] (positive:
    /// to the left).
    pub lateral_step: f64,
    /// Step period T \[s\], in \[0.2, 5\].
    pub step_time: f64,
    /// Double support at the end of each step \[s\], in (0, T/2\].
    pub double_support: f64,
    /// Swing foot apex height h \[m\], in (0, 0.05\].
    pub swing_height: f64,
    /// Pelvis (hip point) height above the ground \[m\] > 0, constant.
    pub hip_height: f64,
    /// Distance between the feet's centre lines \[m\] > 0.
    pub foot_spacing: f64,
    /// ZMP reference in single support: this far ahead of the stance foot's sole point
    /// \[m\], in \[−0.1, 0.1\].
    pub zmp_forward: f64,
    /// Number of steps N, in \[1, [`MAX_STEPS`]\].
    pub steps: usize,
    /// Which foot stands during the first step.
    pub first_stance: Side,
    /// Initial double support \[s\], in \[0.2, 10\].
    pub t_start: f64,
    /// Final double support \[s\], in \[0.2, 10\].
    pub t_end: f64,
    /// Planning period \[s\], in \[0.0005, 0.05\] (the pattern is interpolated linearly
    /// between its samples).
    pub dt: f64,
    /// The preview controller's weights and horizon.
    pub preview: PreviewParams,
    /// Passes of the multibody correction (Kajita's second stage), in 0..=5: each plans
    /// the COM again so that the multibody ZMP of the poses, not the cart table's, follows
    /// the reference.
    pub corrections: usize,
}

impl PreviewGaitParams {
    /// A dynamic walk of the Dany walker at 8 cm/s: 20 steps of 4 cm every 0.5 s
    /// (0.1 s of double support), the swing apex 15 mm, the pelvis 0.18 m high, the ZMP
    /// 35 mm ahead of the ankle in single support (the incentre of the Dany walker's
    /// triangle of sensors is 36 mm ahead).
    pub const DANY_WALKER: Self = Self {
        step_length: 0.04,
        lateral_step: 0.0,
        step_time: 0.5,
        double_support: 0.1,
        swing_height: 0.015,
        hip_height: 0.18,
        foot_spacing: 0.08,
        zmp_forward: 0.035,
        steps: 20,
        first_stance: Side::Left,
        t_start: 1.5,
        t_end: 1.0,
        dt: 0.005,
        preview: PreviewParams::DEFAULT,
        corrections: 2,
    };

    /// These parameters with the step time for the forward `speed` \[m/s\] at their step
    /// length (T = |L| / |v|; the sign of the speed sets the direction). Errors: a zero
    /// step length or speed, or a step time outside \[0.2, 5\] s.
    pub fn at_speed(self, speed: f64) -> Result<Self> {
        finite("speed", speed)?;
        let v = speed.abs();
        if v == 0.0 {
            return Err(Error::OutOfRange {
                parameter: "speed",
                value: speed,
                accepted: Interval::open(0.0, f64::INFINITY),
            });
        }
        let l = self.step_length.abs();
        positive("step_length", l)?;
        let t = l / v;
        in_range(
            "step_time (step length / speed)",
            t,
            Interval::closed(0.2, 5.0),
        )?;
        let ratio = self.double_support / self.step_time;
        Ok(Self {
            step_length: l * speed.signum(),
            step_time: t,
            double_support: ratio * t,
            ..self
        })
    }

    /// Checks every parameter; errors name it and its range.
    pub fn validate(&self) -> Result<()> {
        in_range("step_length", self.step_length, Interval::closed(-0.1, 0.1))?;
        in_range(
            "lateral_step",
            self.lateral_step,
            Interval::closed(-0.05, 0.05),
        )?;
        in_range("step_time", self.step_time, Interval::closed(0.2, 5.0))?;
        in_range(
            "double_support",
            self.double_support,
            Interval::open_closed(0.0, 0.5 * self.step_time),
        )?;
        in_range(
            "swing_height",
            self.swing_height,
            Interval::open_closed(0.0, 0.05),
        )?;
        positive("hip_height", self.hip_height)?;
        positive("foot_spacing", self.foot_spacing)?;
        in_range("zmp_forward", self.zmp_forward, Interval::closed(-0.1, 0.1))?;
        if self.steps == 0 || self.steps > MAX_STEPS {
            return Err(Error::OutOfRange {
                parameter: "steps",
                value: self.steps as f64,
                accepted: Interval::closed(1.0, MAX_STEPS as f64),
            });
        }
        in_range("t_start", self.t_start, Interval::closed(0.2, 10.0))?;
        in_range("t_end", self.t_end, Interval::closed(0.2, 10.0))?;
        in_range("dt", self.dt, Interval::closed(0.0005, 0.05))?;
        if self.corrections > 5 {
            return Err(Error::OutOfRange {
                parameter: "corrections",
                value: self.corrections as f64,
                accepted: Interval::closed(0.0, 5.0),
            });
        }
        Ok(())
    }

    /// Mean forward speed of the steps, L / T \[m/s\].
    pub fn speed(&self) -> f64 {
        self.step_length / self.step_time
    }

    /// Time at which step `k` lifts its swing foot, t_start + k·T \[s\].
    pub fn step_start(&self, k: usize) -> f64 {
        self.t_start + k as f64 * self.step_time
    }

    /// Single-support time of a step, T − T_d \[s\].
    pub fn single_support(&self) -> f64 {
        self.step_time - self.double_support
    }

    /// Total time of the walk, t_start + N·T + t_end \[s\].
    pub fn duration(&self) -> f64 {
        self.step_start(self.steps) + self.t_end
    }
}

impl Default for PreviewGaitParams {
    fn default() -> Self {
        Self::DANY_WALKER
    }
}

/// Smooth 0 → 1 with zero end velocity and acceleration (minimum jerk), `s` in \[0, 1\].
fn min_jerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// A planned dynamic walk: footsteps, ZMP reference, the COM from preview control and
/// the pelvis that puts the multibody COM there. [`PreviewGait::sample`] allocates
/// nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct PreviewGait {
    p: PreviewGaitParams,
    com_height: f64,
    /// Sole points (x, y) of the feet after each step: `feet[0]` the start, `feet[k + 1]`
    /// after step k; index 0 left, 1 right.
    feet: Vec<[Vector2<f64>; 2]>,
    /// Per planning sample: the COM (x, y) \[m\] and its velocity, acceleration.
    com: Vec<[Vector3<f64>; 2]>,
    /// Per planning sample: the pelvis (x, y) \[m\].
    pelvis: Vec<Vector2<f64>>,
}

impl PreviewGait {
    /// Plans the walk `params` for a robot of leg `geometry` and `mass`.
    ///
    /// Errors: invalid parameters (named, with their range), a pose out of the legs'
    /// reach, or a preview controller that cannot be built.
    pub fn new(
        params: PreviewGaitParams,
        geometry: &LegGeometry,
        mass: &BipedMassModel,
    ) -> Result<Self> {
        params.validate()?;
        mass.validate()?;
        let p = params;
        let half = 0.5 * p.foot_spacing;
        let mut feet = Vec::with_capacity(p.steps + 1);
        let mut now = [Vector2::new(0.0, half), Vector2::new(0.0, -half)];
        feet.push(now);
        for k in 0..p.steps {
            let stance = Self::stance_of(&p, k);
            let (st, sw, out) = match stance {
                Side::Left => (0, 1, -1.0),
                Side::Right => (1, 0, 1.0),
            };
            let last = k + 1 == p.steps;
            let leading = p.lateral_step * out > 0.0;
            let mut target = now[st] + Vector2::new(0.0, out * p.foot_spacing);
            if !last {
                target.x += p.step_length;
                if leading {
                    target.y += p.lateral_step;
                }
            }
            now[sw] = target;
            feet.push(now);
        }
        let mut gait = Self {
            p,
            com_height: 0.0,
            feet,
            com: Vec::new(),
            pelvis: Vec::new(),
        };
        // The COM height of the standing pose: the cart table's height.
        let s0 = gait.feet_and_zmp(0.0);
        let pelvis0 = Vector3::new(0.0, 0.0, p.hip_height);
        let l = geometry.ik_world(Side::Left, &pelvis0, &s0.left_foot)?;
        let r = geometry.ik_world(Side::Right, &pelvis0, &s0.right_foot)?;
        gait.com_height = mass.com(geometry, &pelvis0, &l, &r).z;
        let model = CartTable::new(gait.com_height, p.dt)?;
        let control = PreviewController::new(model, p.preview)?;
        let n = math::ceil(gait.duration() / p.dt) as usize + 1;
        let mut refs = [Vec::with_capacity(n), Vec::with_capacity(n)];
        for i in 0..n {
            let z = gait.feet_and_zmp(i as f64 * p.dt).zmp_ref;
            refs[0].push(z.x);
            refs[1].push(z.y);
        }
        let plan_x = control.plan(&refs[0], Vector3::new(refs[0][0], 0.0, 0.0))?;
        let plan_y = control.plan(&refs[1], Vector3::new(refs[1][0], 0.0, 0.0))?;
        gait.com = plan_x
            .into_iter()
            .zip(plan_y)
            .map(|(x, y)| [x, y])
            .collect();
        gait.pelvis = gait.pelvis_for_com(geometry, mass)?;
        // Kajita's second stage: the multibody ZMP of these poses differs from the cart
        // table's (the legs swing); the preview controller plans a COM correction that
        // moves the ZMP by the difference, and the pelvis is placed again.
        for _ in 0..p.corrections {
            let actual = gait.multibody_zmp(geometry, mass)?;
            let zero = Vector3::zeros();
            let dx: Vec<f64> = (0..n).map(|i| refs[0][i] - actual[i].x).collect();
            let dy: Vec<f64> = (0..n).map(|i| refs[1][i] - actual[i].y).collect();
            let (cx, cy) = (control.plan(&dx, zero)?, control.plan(&dy, zero)?);
            for i in 0..n {
                gait.com[i][0] += cx[i];
                gait.com[i][1] += cy[i];
            }
            gait.pelvis = gait.pelvis_for_com(geometry, mass)?;
        }
        Ok(gait)
    }

    /// The pelvis (x, y) at every planning sample that puts the multibody COM of the
    /// pose on the planned COM (a fixed point: the legs' COM offset from the pelvis
    /// depends on the pelvis only through the feet's relative positions).
    fn pelvis_for_com(
        &self,
        geometry: &LegGeometry,
        mass: &BipedMassModel,
    ) -> Result<Vec<Vector2<f64>>> {
        let z = self.p.hip_height;
        let mut offset = Vector2::zeros();
        let mut out = Vec::with_capacity(self.com.len());
        for (i, c) in self.com.iter().enumerate() {
            let s = self.feet_and_zmp(i as f64 * self.p.dt);
            let target = Vector2::new(c[0][0], c[1][0]);
            let mut pelvis = target - offset;
            // Converged to 1 nm: the multibody ZMP takes second differences of these
            // positions, in which a 0.1 mm step would read as metres per second squared.
            for k in 0..50 {
                let h = Vector3::new(pelvis.x, pelvis.y, z);
                let l = geometry.ik_world(Side::Left, &h, &s.left_foot)?;
                let r = geometry.ik_world(Side::Right, &h, &s.right_foot)?;
                let c = mass.com(geometry, &h, &l, &r);
                offset = Vector2::new(c.x, c.y) - pelvis;
                let next = target - offset;
                let change = (next - pelvis).norm();
                pelvis = next;
                if change < 1e-9 {
                    break;
                }
                if k == 49 {
                    return Err(Error::Invalid {
                        parameter: "hip_height",
                        message: "the pelvis that puts the multibody COM on the plan was not \
                                  found (50 iterations)",
                    });
                }
            }
            out.push(pelvis);
        }
        Ok(out)
    }

    /// The multibody ZMP \[4.5\]–\[4.6\] (point masses) of the planned poses at every
    /// planning sample, the links' accelerations from second differences (those of the
    /// neighbouring sample at the ends).
    fn multibody_zmp(
        &self,
        geometry: &LegGeometry,
        mass: &BipedMassModel,
    ) -> Result<Vec<Vector2<f64>>> {
        let n = self.pelvis.len();
        let masses = mass.masses();
        let mut links = Vec::with_capacity(n);
        for (i, pelvis) in self.pelvis.iter().enumerate() {
            let s = self.feet_and_zmp(i as f64 * self.p.dt);
            let h = Vector3::new(pelvis.x, pelvis.y, self.p.hip_height);
            let l = geometry.ik_world(Side::Left, &h, &s.left_foot)?;
            let r = geometry.ik_world(Side::Right, &h, &s.right_foot)?;
            links.push(mass.link_coms(geometry, &h, &l, &r));
        }
        let dt2 = self.p.dt * self.p.dt;
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            let k = i.clamp(1, n.saturating_sub(2).max(1));
            let (a, b, c) = (k - 1, k, (k + 1).min(n - 1));
            let (mut f, mut mx, mut my) = (0.0, 0.0, 0.0);
            for j in 0..LINKS {
                let acc = (links[c][j] - 2.0 * links[b][j] + links[a][j]) / dt2;
                let r = links[i][j];
                let w = masses[j] * (acc.z + GRAVITY);
                f += w;
                mx += w * r.x - masses[j] * acc.x * r.z;
                my += w * r.y - masses[j] * acc.y * r.z;
            }
            out.push(Vector2::new(mx / f, my / f));
        }
        Ok(out)
    }

    fn stance_of(p: &PreviewGaitParams, k: usize) -> Side {
        match (p.first_stance, k % 2) {
            (s, 0) => s,
            (Side::Left, _) => Side::Right,
            (Side::Right, _) => Side::Left,
        }
    }

    /// The settings.
    pub fn params(&self) -> &PreviewGaitParams {
        &self.p
    }

    /// Height of the cart table: the COM height of the standing pose \[m\].
    pub fn com_height(&self) -> f64 {
        self.com_height
    }

    /// Total time of the walk, t_start + N·T + t_end \[s\].
    pub fn duration(&self) -> f64 {
        self.p.duration()
    }

    /// Time at which step `k` lifts its swing foot \[s\].
    pub fn step_start(&self, k: usize) -> f64 {
        self.p.step_start(k)
    }

    /// Single-support time of a step, T − double support \[s\].
    pub fn single_support(&self) -> f64 {
        self.p.single_support()
    }

    /// The sole points (x, y) \[m\] of both feet (left, right) after `k` steps (k = 0:
    /// the start), for k in 0..=N.
    pub fn footsteps(&self) -> &[[Vector2<f64>; 2]] {
        &self.feet
    }

    /// Planned displacement of the feet's centre, end minus start \[m\].
    pub fn planned_displacement(&self) -> Vector2<f64> {
        let (a, b) = (self.feet[0], self.feet[self.feet.len() - 1]);
        0.5 * (b[0] + b[1] - a[0] - a[1])
    }

    /// The planned COM at time `t` \[s\] (linear between planning samples): position
    /// (x, y) \[m\], velocity \[m/s\], acceleration \[m/s²\].
    pub fn com(&self, t: f64) -> [Vector2<f64>; 3] {
        let (i, w) = self.index(t);
        let j = (i + 1).min(self.com.len() - 1);
        let at = |k: usize| {
            let a = self.com[i][0][k] + w * (self.com[j][0][k] - self.com[i][0][k]);
            let b = self.com[i][1][k] + w * (self.com[j][1][k] - self.com[i][1][k]);
            Vector2::new(a, b)
        };
        [at(0), at(1), at(2)]
    }

    fn index(&self, t: f64) -> (usize, f64) {
        let last = self.pelvis.len() - 1;
        let u = if t.is_nan() {
            0.0
        } else {
            (t / self.p.dt).max(0.0)
        };
        let i = (math::floor(u) as usize).min(last);
        let w = if i == last { 0.0 } else { u - i as f64 };
        (i, w)
    }

    /// Feet, phase, step and ZMP reference at time `t` (the pelvis left at the origin).
    fn feet_and_zmp(&self, t: f64) -> GaitSample {
        let p = &self.p;
        let zmp_of =
            |feet: &[Vector2<f64>; 2], side: usize| feet[side] + Vector2::new(p.zmp_forward, 0.0);
        let centre = |feet: &[Vector2<f64>; 2]| 0.5 * (zmp_of(feet, 0) + zmp_of(feet, 1));
        let lift = |v: Vector2<f64>, z: f64| Vector3::new(v.x, v.y, z);
        let n = p.steps;
        let t = if t.is_nan() { 0.0 } else { t };
        let side_index = |s: Side| match s {
            Side::Left => 0,
            Side::Right => 1,
        };
        if t < p.t_start {
            let f = &self.feet[0];
            let st = side_index(p.first_stance);
            let u = min_jerk((t - 0.5 * p.t_start) / (0.5 * p.t_start));
            return GaitSample {
                hip: Vector3::zeros(),
                left_foot: lift(f[0], 0.0),
                right_foot: lift(f[1], 0.0),
                phase: Phase::DoubleSupport,
                zmp_ref: centre(f) + u * (zmp_of(f, st) - centre(f)),
                step: None,
            };
        }
        let rel = t - p.t_start;
        let k = ((rel / p.step_time) as usize).min(n - 1);
        let tau = rel - k as f64 * p.step_time;
        let stance = Self::stance_of(p, k);
        let (st, sw) = match stance {
            Side::Left => (0, 1),
            Side::Right => (1, 0),
        };
        let before = &self.feet[k];
        let after = &self.feet[k + 1];
        let t_ss = self.single_support();
        if tau < t_ss && t <= self.duration() {
            let s = tau / t_ss;
            let swing = before[sw] + min_jerk(s) * (after[sw] - before[sw]);
            let z = 64.0 * p.swing_height * {
                let b = s * (1.0 - s);
                b * b * b
            };
            let mut feet = [lift(before[0], 0.0), lift(before[1], 0.0)];
            feet[sw] = lift(swing, z);
            return GaitSample {
                hip: Vector3::zeros(),
                left_foot: feet[0],
                right_foot: feet[1],
                phase: match stance {
                    Side::Left => Phase::LeftSupport,
                    Side::Right => Phase::RightSupport,
                },
                zmp_ref: zmp_of(before, st),
                step: Some(k),
            };
        }
        // Double support after the touch-down of step k: the ZMP to the next stance
        // foot (the one that landed), or back to the middle after the last step.
        let from = zmp_of(after, st);
        let (to, span) = if k + 1 < n {
            (zmp_of(after, sw), p.double_support)
        } else {
            (centre(after), p.double_support + 0.5 * p.t_end)
        };
        let u = min_jerk((tau - t_ss) / span);
        GaitSample {
            hip: Vector3::zeros(),
            left_foot: lift(after[0], 0.0),
            right_foot: lift(after[1], 0.0),
            phase: Phase::DoubleSupport,
            zmp_ref: from + u * (to - from),
            step: Some(k),
        }
    }

    /// The walk at time `t` \[s\]: pelvis, feet, phase, step and ZMP reference. Held at
    /// the start before 0 and at the end after [`PreviewGait::duration`].
    pub fn sample(&self, t: f64) -> GaitSample {
        let mut s = self.feet_and_zmp(t);
        let (i, w) = self.index(t);
        let j = (i + 1).min(self.pelvis.len() - 1);
        let xy = self.pelvis[i] + w * (self.pelvis[j] - self.pelvis[i]);
        s.hip = Vector3::new(xy.x, xy.y, self.p.hip_height);
        s
    }
}
