//! Walking (chapter section 5.6, Figure 5.21): the gait's cubic trajectories
//! \[4.55\]–\[4.61\] through the leg inverse kinematics drive the pitch joints, and the
//! incremental fuzzy PD (section 5.5.4) tracks a lateral ZMP set point that follows the
//! gait phase on the roll joints, on the same controller tick.
//!
//! - [`WalkController`]: the per-tick controller (allocation-free);
//! - [`run_walk`]: a whole walk in the simulator, measured as a [`WalkReport`] (steps,
//!   distance, fall, the true ZMP's margin in the support polygon in single support);
//! - [`choose_walk`]: the choice of the gait "in the loop" (section 5.6, step 3): every
//!   candidate is walked in simulation and the one with the best worst-case margin of the
//!   true ZMP in single support is kept; the others are reported with why they lost.
//!
//! How the targets are made, per tick at time t (relative to the walk's start):
//!
//! 1. the gait sample at t gives the pelvis and both sole points (world frame of the plan);
//! 2. [`LegGeometry::ik_world`] turns them into the five angles of each leg: hip pitch,
//!    knee and ankle pitch from the sagittal geometry, hip and ankle roll from the lateral
//!    geometry (the pelvis shifted over the stance foot; sole flat);
//! 3. gravity feed-forward: each joint target is offset by the
//!    static torque of the planned pose divided by that servo's stiffness, so that a
//!    position servo of finite stiffness ends at the planned angle under load;
//! 4. balance: φ from the fuzzy PD (or, as a baseline, a PID in incremental form) on the
//!    lateral ZMP error (set point: the gait's `zmp_ref`, the middle of the feet in double
//!    support, the stance foot in single support), plus an optional torso IMU term, is added
//!    as a parallelogram to both legs, hip roll + φ and ankle roll − φ (φ > 0 moves the
//!    pelvis toward −y and lowers the measured ZMP's y).

use dany_core::control::Pid;
use dany_core::fuzzy::{FuzzyPd, FuzzyPdParams};
use dany_core::kinematics::{
    ANKLE_PITCH, ANKLE_ROLL, BipedMassModel, HIP_PITCH, HIP_ROLL, KNEE, LegAngles, LegGeometry,
    Side,
};
use dany_core::trajectory::{
    Gait, GaitCandidate, GaitParams, GaitSample, Phase, PreviewGait, PreviewGaitParams,
};
use nalgebra::{Vector2, Vector3};

use crate::controller::{ControlInput, Controller};
use crate::error::Result;
use crate::floor::Floor;
use crate::run::SimConfig;
use crate::scenarios::balance::{BalanceLaw, ImuFeedback};
use crate::sensing::MIN_FORCE;
use crate::world::Simulation;

/// Standard gravity used by the feed-forward \[m/s²\].
const G: f64 = 9.81;

/// Indices of the five joints of each leg in the actuated-joint order, in the order of
/// [`LegAngles`] (hip roll, hip pitch, knee, ankle pitch, ankle roll).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LegJoints {
    /// Left leg.
    pub left: [usize; 5],
    /// Right leg.
    pub right: [usize; 5],
}

impl LegJoints {
    /// Finds the joints of the default naming (`left_hip_roll`, `left_hip_pitch`,
    /// `left_knee`, `left_ankle_pitch`, `left_ankle_roll`, then `right_…`) in `names`.
    pub fn find(names: &[&str]) -> Result<Self> {
        let find = |n: String| -> Result<usize> {
            names
                .iter()
                .position(|x| *x == n)
                .ok_or_else(|| crate::Error::Unknown {
                    kind: "joint",
                    name: n.clone(),
                    known: names.join(", "),
                })
        };
        let leg = |side: &str| -> Result<[usize; 5]> {
            let mut out = [0; 5];
            for (k, j) in ["hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"]
                .iter()
                .enumerate()
            {
                out[k] = find(format!("{side}_{j}"))?;
            }
            Ok(out)
        };
        Ok(Self {
            left: leg("left")?,
            right: leg("right")?,
        })
    }
}

/// Where the balance loop measures the lateral ZMP.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ZmpFrame {
    /// Relative to the feet (the default): each foot's centre of pressure \[4.9\] in its
    /// own frame, placed at that foot's planned position and weighted by the foot's load.
    /// Immune to a slow drift of the whole robot on the floor.
    #[default]
    Feet,
    /// The combined centre of pressure of all sensors in the world frame (the gait's
    /// origin is the world origin).
    World,
}

/// Settings of a walk: the gait, the balance loop and the feed-forward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkParams {
    /// The gait (world frame of the plan: feet start at x = 0, y = ±spacing/2).
    pub gait: GaitParams,
    /// The law of the lateral balance loop: the incremental fuzzy PD (the chapter's), a PID
    /// whose output increments are used as the fuzzy PD's are (a baseline), or
    /// [`BalanceLaw::Off`] (φ = 0). The law's sampling period is the simulation's
    /// controller period (its `dt` is replaced).
    pub balance: BalanceLaw,
    /// A torso IMU term added to φ (not in the chapter; [`ImuFeedback::OFF`] by default).
    pub imu: ImuFeedback,
    /// Largest |φ| \[rad\] (> 0).
    pub phi_limit: f64,
    /// Gain of the gravity feed-forward, in \[0, 2\] (0 off, 1 the full static torque).
    pub gravity_feedforward: f64,
    /// Time to move from the targets in force at the first tick to the gait's first pose,
    /// before the walk starts \[s\] (>= 0).
    pub settle: f64,
    /// Where the lateral ZMP is measured.
    pub zmp_frame: ZmpFrame,
    /// How the balance loop keeps its correction between phases.
    pub memory: BalanceMemory,
    /// How the balance loop reads the force sensors (swing-foot gating, dead sensors,
    /// filtering).
    pub sensing: WalkSensing,
    /// Which walking pattern makes the targets: the chapter's cubic gait (`gait`), or a
    /// dynamic walk planned from the ZMP by preview control.
    pub pattern: WalkPattern,
    /// The joint targets are taken from the plan this far ahead \[s\], in \[0, 0.2\]: a
    /// position servo of finite stiffness lags its target, and a dynamic walk's fast
    /// lateral sway needs the lead (0 for the cubic gait; 0.04 s for the preview walk).
    pub target_lead: f64,
    /// Foot force control: the legs' lengths trimmed so that the measured load of each
    /// foot follows the plan's (`None`: off).
    pub force_control: Option<ForceControl>,
    /// The feed-forward's ground force: `true`, m·(g + a) at the plan's ZMP reference
    /// with a the plan's COM acceleration (the preview walk, whose COM swings); `false`,
    /// the chapter's statics, m·g under the pose's COM (the cubic gait).
    pub planned_ground_force: bool,
    /// A step adjusted to recover from a push (None: off): in single support, when the
    /// capture point predicted at the planned touch-down is beyond the support the
    /// planned step makes, the swing foot goes where the capture point needs it, the walk
    /// stops and the robot settles on the two feet ([`crate::recovery`]).
    pub recovery: Option<crate::recovery::RecoveryStepParams>,
}

/// Foot force control (after Kajita et al., 2010): in double support the share of the
/// vertical load on each foot is set by the legs' lengths, not by the plan, because two
/// feet on the ground over-constrain the position servos. The controller measures the
/// left foot's share s = F_left / (F_left + F_right) from the force sensors, compares it
/// with the share the planned ZMP asks for (the lever rule between the soles; 1 or 0 in
/// single support) and integrates a leg-length difference Δ (left minus right),
/// Δ' = k·(s_plan − s) − Δ/τ, |Δ| ≤ limit: the left sole target is lowered by Δ/2 and
/// the right raised by Δ/2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceControl {
    /// Gain k \[m/s per unit of share\] (> 0).
    pub gain: f64,
    /// Leak time constant τ \[s\] (> 0): Δ returns to 0 without an error.
    pub time_constant: f64,
    /// Largest |Δ| \[m\] (> 0).
    pub limit: f64,
}

impl ForceControl {
    /// The preview walk's setting: k = 0.05 m/s, τ = 0.1 s, ±10 mm.
    pub const DEFAULT: Self = Self {
        gain: 0.05,
        time_constant: 0.1,
        limit: 0.01,
    };
}

/// The walking pattern of a walk.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum WalkPattern {
    /// The chapter's quasi-static cubic gait \[4.55\]–\[4.61\] of [`WalkParams::gait`]
    /// (the default).
    #[default]
    Cubic,
    /// A dynamic walk: the centre of mass planned from the footsteps by preview control
    /// of the ZMP on the cart-table model ([`PreviewGait`]); `gait` is not used.
    Preview(PreviewGaitParams),
}

/// A planned walk of either pattern, sampled without allocating.
// One plan per walk, built once: the size of the cubic gait's variant costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Plan {
    /// The chapter's cubic gait.
    Cubic(Gait),
    /// The preview-control walk.
    Preview(PreviewGait),
}

impl Plan {
    /// Plans `params` for the robot of leg `geometry` and `mass`.
    pub fn new(params: &WalkParams, geometry: &LegGeometry, mass: &BipedMassModel) -> Result<Self> {
        Ok(match params.pattern {
            WalkPattern::Cubic => Self::Cubic(Gait::new(params.gait)?),
            WalkPattern::Preview(p) => Self::Preview(PreviewGait::new(p, geometry, mass)?),
        })
    }

    /// The walk at time `t` \[s\].
    pub fn sample(&self, t: f64) -> GaitSample {
        match self {
            Self::Cubic(g) => g.sample(t),
            Self::Preview(g) => g.sample(t),
        }
    }

    /// Total time \[s\].
    pub fn duration(&self) -> f64 {
        match self {
            Self::Cubic(g) => g.duration(),
            Self::Preview(g) => g.duration(),
        }
    }

    /// Time at which step `k` lifts its swing foot \[s\].
    pub fn step_start(&self, k: usize) -> f64 {
        match self {
            Self::Cubic(g) => g.step_start(k),
            Self::Preview(g) => g.step_start(k),
        }
    }

    /// Time at which step `k`'s swing foot is planned to touch down \[s\].
    pub fn touch_down(&self, k: usize) -> f64 {
        match self {
            Self::Cubic(g) => g.step_start(k) + g.params().t_s,
            Self::Preview(g) => g.step_start(k) + g.params().single_support(),
        }
    }

    /// Steps planned.
    pub fn steps(&self) -> usize {
        match self {
            Self::Cubic(g) => g.params().steps,
            Self::Preview(g) => g.params().steps,
        }
    }

    /// Planned displacement of the feet's centre (x, y) \[m\].
    pub fn planned_displacement(&self) -> [f64; 2] {
        match self {
            Self::Cubic(g) => [
                (g.params().steps as f64 - 1.0) * g.params().step_length,
                0.0,
            ],
            Self::Preview(g) => g.planned_displacement().into(),
        }
    }

    /// Distance between the feet's centre lines \[m\].
    pub fn foot_spacing(&self) -> f64 {
        match self {
            Self::Cubic(g) => g.params().foot_spacing,
            Self::Preview(g) => g.params().foot_spacing,
        }
    }

    /// The planned acceleration of the centre of mass (x, y) at time `t` \[m/s²\]: the
    /// preview walk's; zero for the quasi-static cubic gait (and before the start).
    pub fn com_acceleration(&self, t: f64) -> Vector2<f64> {
        match self {
            Self::Cubic(_) => Vector2::zeros(),
            Self::Preview(g) if t >= 0.0 => g.com(t)[2],
            Self::Preview(_) => Vector2::zeros(),
        }
    }

    /// The cubic gait, if this is one.
    pub fn cubic(&self) -> Option<&Gait> {
        match self {
            Self::Cubic(g) => Some(g),
            Self::Preview(_) => None,
        }
    }
}

/// How the walk's balance loop reads the force sensors (issue 5, robustness: noise and a
/// dead sensor per foot). Not in the chapter; each option is off with its zero value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkSensing {
    /// In planned single support, ignore the swing foot's sensors (default true). A noisy
    /// sensor of a foot in the air reads the positive part of its noise (readings are
    /// clamped at 0): with 2 N of noise the three sensors of the lifted foot "carry" about
    /// 2.4 N, which pulls the measured lateral ZMP some 10 mm toward the swing foot.
    pub gate_swing_foot: bool,
    /// A sensor that reads below [`MIN_FORCE`] for this long \[s\] while the other sensors
    /// of its foot carry more than half the robot's weight is taken as dead (0: never),
    /// default 0.3 s. A healthy sensor reads 0 only while the foot's centre of pressure is on
    /// the line through the other two, the edge of the support polygon; a reading above
    /// [`MIN_FORCE`] clears the verdict at once. A dead sensor's force is estimated from
    /// the weight: the robot's weight (the mass model's) minus every live reading, shared
    /// among the dead sensors in proportion to the live load of their feet (in single
    /// support: all of it to the stance foot, as statics requires).
    pub dead_sensor_time: f64,
    /// Time constant \[s\] of a first-order low-pass on the measured lateral ZMP before
    /// the fuzzy PD (0: none, the default).
    pub zmp_filter: f64,
}

impl WalkSensing {
    /// The defaults: swing foot gated, dead sensors detected after 0.3 s, no filter.
    pub const DEFAULT: Self = Self {
        gate_swing_foot: true,
        dead_sensor_time: 0.3,
        zmp_filter: 0.0,
    };

    /// The raw readings: no gating, no dead-sensor detection, no filter.
    pub const RAW: Self = Self {
        gate_swing_foot: false,
        dead_sensor_time: 0.0,
        zmp_filter: 0.0,
    };
}

impl Default for WalkSensing {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// How the balance loop's accumulated correction φ is kept over the walk.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BalanceMemory {
    /// One φ for the whole walk (as in a soft-servo prototype of this loop): what was learnt
    /// over the left foot is carried over to the right foot, where it is wrong, and the
    /// loop has to unlearn it at every step.
    Single,
    /// One φ per support (standing on both feet, on the left foot, on the right foot),
    /// the default: the applied correction is the blend Σ w_i φ_i with weights from the
    /// planned ZMP set point (w_left = y_ref / (spacing/2) clamped to \[0, 1\], w_right
    /// likewise, w_both = 1 − w_left − w_right), and each fuzzy PD increment is shared
    /// out as φ_i += w_i·Δφ. In single support it is the plain loop on that foot's φ; the
    /// walk learns, step by step, the correction each stance foot needs.
    #[default]
    PerSupport,
}

impl WalkParams {
    /// The gait that walks the default robot (tuned in simulation, see BENCHMARKS.md): a
    /// crouched hip at 0.19 m, a 0.8 s weight shift + 0.2 s hold, T_s = 0.8 s, the
    /// pelvis at 1.5 × the stance foot's y (the prototype's 1.3 leaves this robot's COM
    /// 9 mm short of the stance foot: its swing leg is heavier) and 15–25 mm ahead of it,
    /// the swing apex 12 mm at T_m = 0.4 s, 10 steps of 3 cm.
    pub const DANY_WALKER_GAIT: GaitParams = GaitParams {
        step_length: 0.03,
        period: 1.8,
        t_s: 0.8,
        t_p: 0.8,
        t1: 0.4,
        t_m: 0.4,
        z_fm: 0.012,
        v_xhs: 0.02,
        v_xhe: 0.02,
        a0: 0.0,
        hip_x_start: 0.015,
        hip_x_mid: 0.02,
        hip_x_end: 0.025,
        hip_height: 0.19,
        lateral_shift: 1.5,
        foot_spacing: 0.08,
        steps: 10,
        first_stance: Side::Left,
        t_start: 1.0,
        t_end: 0.5,
        t_hold: 0.2,
    };

    /// Fuzzy PD gains of the walk (Gu = 0.004 rad per tick).
    pub const DANY_WALKER_BALANCE: FuzzyPdParams = FuzzyPdParams {
        gu: 0.004,
        inc: 0.0004,
        ..FuzzyPdParams::DANY_WALKER
    };

    /// The default walk of the Dany walker: [`WalkParams::DANY_WALKER_GAIT`] with the
    /// balance loop on, φ within ±0.3 rad, full gravity feed-forward, 0.5 s settle.
    pub const DANY_WALKER: WalkParams = WalkParams {
        gait: Self::DANY_WALKER_GAIT,
        balance: BalanceLaw::FuzzyPd(Self::DANY_WALKER_BALANCE),
        imu: ImuFeedback::OFF,
        phi_limit: 0.3,
        gravity_feedforward: 1.0,
        settle: 0.5,
        zmp_frame: ZmpFrame::Feet,
        memory: BalanceMemory::PerSupport,
        sensing: WalkSensing::DEFAULT,
        pattern: WalkPattern::Cubic,
        target_lead: 0.0,
        force_control: None,
        planned_ground_force: false,
        recovery: None,
    };

    /// The dynamic walk of the Dany walker: [`PreviewGaitParams::DANY_WALKER`] (8 cm/s),
    /// the feed-forward of the planned ground force, the targets 40 ms ahead and the foot
    /// force control; the chapter's lateral fuzzy PD is off (its gains are those of the
    /// slow walk, whose single support lasts 0.8 s, and it fights this walk's sway).
    pub const DANY_WALKER_PREVIEW: WalkParams = WalkParams {
        pattern: WalkPattern::Preview(PreviewGaitParams::DANY_WALKER),
        balance: BalanceLaw::Off,
        target_lead: 0.04,
        force_control: Some(ForceControl::DEFAULT),
        planned_ground_force: true,
        ..Self::DANY_WALKER
    };

    /// Total time of the walk, settle included \[s\].
    pub fn duration(&self) -> Result<f64> {
        let walk = match self.pattern {
            WalkPattern::Cubic => Gait::new(self.gait)?.duration(),
            WalkPattern::Preview(p) => {
                p.validate()?;
                p.duration()
            }
        };
        Ok(self.settle + walk)
    }
}

impl Default for WalkParams {
    fn default() -> Self {
        Self::DANY_WALKER
    }
}

/// What the walk controller did on its last tick (for logs and reports).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkTick {
    /// Time in the gait (negative while settling) \[s\].
    pub gait_time: f64,
    /// Phase of the gait.
    pub phase: Phase,
    /// Index of the current step (`None` before the first lift-off).
    pub step: Option<usize>,
    /// Lateral ZMP set point (in the frame of [`ZmpFrame`]) \[m\].
    pub setpoint: f64,
    /// Measured lateral ZMP (`None` without load) \[m\].
    pub measured: Option<f64>,
    /// Roll correction φ \[rad\].
    pub phi: f64,
}

/// The walking controller: gait + leg IK on the pitch joints, lateral geometry + fuzzy
/// PD on the roll joints, gravity feed-forward. [`Controller::tick`] allocates nothing.
#[derive(Debug, Clone)]
pub struct WalkController {
    params: WalkParams,
    plan: Plan,
    geometry: LegGeometry,
    mass: BipedMassModel,
    joints: LegJoints,
    stiffness: Vec<f64>,
    foot_of_sensor: Vec<usize>,
    law: WalkLaw,
    start: Option<f64>,
    home: Vec<f64>,
    /// φ of standing on both feet, on the left foot, on the right foot [rad].
    phis: [f64; 3],
    phi: f64,
    last: WalkTick,
    /// Per sensor: the readings with dead sensors estimated \[N\], ticks read below
    /// [`MIN_FORCE`] with a loaded foot, whether taken as dead.
    forces: Vec<f64>,
    low_ticks: Vec<u32>,
    dead: Vec<bool>,
    /// Per foot: the centre of pressure of `forces` in the foot's frame \[m\].
    cops: Vec<Option<[f64; 2]>>,
    /// The filtered measurement \[m\].
    filtered: Option<f64>,
    /// The leg-length difference of the foot force control, left minus right \[m\].
    leg_difference: f64,
    /// The step adjustment (None: off) and whether it has taken the legs from the walk.
    recovery: Option<crate::recovery::RecoveryStep>,
    recovering: bool,
}

/// The state of the walk's balance law.
#[derive(Debug, Clone)]
enum WalkLaw {
    Off,
    Fuzzy(FuzzyPd),
    /// A PID and its last output: its increments are shared out as the fuzzy PD's are.
    Pid(Pid, f64),
}

impl WalkLaw {
    /// The increment of the law's output for this error (set point − `measured`).
    fn increment(&mut self, setpoint: f64, measured: f64) -> Result<f64> {
        Ok(match self {
            Self::Off => 0.0,
            Self::Fuzzy(a) => a.step(setpoint, measured)?,
            Self::Pid(c, last) => {
                let u = c.step(setpoint, measured)?;
                let du = u - *last;
                *last = u;
                du
            }
        })
    }

    /// No measurement this tick: the next rate starts afresh.
    fn forget_previous_error(&mut self) {
        match self {
            Self::Off => {}
            Self::Fuzzy(a) => a.forget_previous_error(),
            Self::Pid(c, _) => c.forget_previous_error(),
        }
    }

    fn reset(&mut self) {
        match self {
            Self::Off => {}
            Self::Fuzzy(a) => a.reset(),
            Self::Pid(c, last) => {
                c.reset();
                *last = 0.0;
            }
        }
    }
}

/// Smooth 0 -> 1 with zero end slopes, for `s` in \[0, 1\].
pub(crate) fn smoothstep(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// Static joint torques \[N·m\] that the servos of one leg apply (on the foot side of each
/// joint, about the joint's axis) to hold the planned pose (pelvis upright) when that
/// foot carries the ground force `ground` \[N\] at `cop` (pelvis frame) \[m\]: minus the
/// moment about the joint of gravity on the links below it and of the ground force.
fn leg_static_torques(
    geometry: &LegGeometry,
    mass: &BipedMassModel,
    side: Side,
    q: &LegAngles,
    coms: &[Vector3<f64>; 3],
    ground: Vector3<f64>,
    cop: &Vector3<f64>,
) -> [f64; 5] {
    let p = geometry.points(side, q);
    let x = Vector3::x();
    let y = Vector3::y();
    let axes = [x, p.thigh * y, p.thigh * y, p.shank * y, p.foot * x];
    let points = [p.hip, p.hip, p.knee, p.ankle, p.ankle];
    // Links on the foot side of each joint: thigh (0), shank (1), foot (2).
    let first_link = [0, 0, 1, 2, 2];
    let masses = [mass.thigh_mass, mass.shank_mass, mass.foot_mass];
    let mut tau = [0.0; 5];
    for j in 0..5 {
        let mut m = (cop - points[j]).cross(&ground);
        for l in first_link[j]..3 {
            m += (coms[l] - points[j]).cross(&Vector3::new(0.0, 0.0, -masses[l] * G));
        }
        tau[j] = -axes[j].dot(&m);
    }
    tau
}

impl WalkController {
    /// A walk controller for the simulation `sim`'s robot (the Dany walker's joint
    /// naming and leg geometry, read from the model), with the default point-mass model
    /// for the feed-forward.
    ///
    /// Errors: invalid gait or balance parameters (named, with their range), φ limit
    /// <= 0, feed-forward gain outside \[0, 2\], settle < 0, missing joints.
    pub fn new(params: WalkParams, sim: &Simulation) -> Result<Self> {
        let robot = sim.robot();
        let geometry = robot.leg_geometry()?;
        let mass = BipedMassModel::DANY_WALKER;
        let plan = Plan::new(&params, &geometry, &mass)?;
        let names = sim.joint_names();
        let joints = LegJoints::find(&names)?;
        dany_core::error::positive("phi_limit", params.phi_limit)?;
        dany_core::error::in_range(
            "gravity_feedforward",
            params.gravity_feedforward,
            dany_core::Interval::closed(0.0, 2.0),
        )?;
        dany_core::error::non_negative("settle", params.settle)?;
        dany_core::error::non_negative("dead_sensor_time", params.sensing.dead_sensor_time)?;
        dany_core::error::non_negative("zmp_filter", params.sensing.zmp_filter)?;
        dany_core::error::in_range(
            "target_lead",
            params.target_lead,
            dany_core::Interval::closed(0.0, 0.2),
        )?;
        if let Some(fc) = params.force_control {
            dany_core::error::positive("force_control gain", fc.gain)?;
            dany_core::error::positive("force_control time_constant", fc.time_constant)?;
            dany_core::error::positive("force_control limit", fc.limit)?;
        }
        // The law's sampling period is the simulation's controller period.
        let dt = sim.config().control_period;
        let law = match params.balance {
            BalanceLaw::Off => WalkLaw::Off,
            BalanceLaw::FuzzyPd(p) => WalkLaw::Fuzzy(FuzzyPd::new(FuzzyPdParams { dt, ..p })?),
            BalanceLaw::Pid(p) => {
                WalkLaw::Pid(Pid::new(dany_core::control::PidParams { dt, ..p })?, 0.0)
            }
        };
        params.imu.validate()?;
        let stiffness: Vec<f64> = robot.actuated().map(|j| j.servo.stiffness).collect();
        let foot_of_sensor = (0..robot.sensors.len())
            .map(|s| {
                robot
                    .feet
                    .iter()
                    .position(|f| f.sensors.contains(&s))
                    .unwrap_or(usize::MAX)
            })
            .collect();
        let n = names.len();
        let ns = robot.sensors.len();
        let nf = robot.feet.len();
        Ok(Self {
            params,
            plan,
            geometry,
            mass,
            joints,
            stiffness,
            foot_of_sensor,
            law,
            start: None,
            home: vec![0.0; n],
            phis: [0.0; 3],
            phi: 0.0,
            last: WalkTick {
                gait_time: -params.settle,
                phase: Phase::DoubleSupport,
                step: None,
                setpoint: 0.0,
                measured: None,
                phi: 0.0,
            },
            forces: vec![0.0; ns],
            low_ticks: vec![0; ns],
            dead: vec![false; ns],
            cops: vec![None; nf],
            filtered: None,
            leg_difference: 0.0,
            recovering: false,
            // Its standing pose is the walk's at the step, taken then.
            recovery: params
                .recovery
                .map(|p| crate::recovery::RecoveryStep::for_simulation(p, sim, &vec![0.0; n]))
                .transpose()?,
        })
    }

    /// The step adjustment, if the walk has one (see [`WalkParams::recovery`]).
    pub fn recovery_step(&self) -> Option<&crate::recovery::RecoveryStep> {
        self.recovery.as_ref()
    }

    /// Whether the step adjustment has taken the legs (the walk has stopped).
    pub fn recovering(&self) -> bool {
        self.recovering
    }

    /// The planned walk.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The settings.
    pub fn params(&self) -> &WalkParams {
        &self.params
    }

    /// What the last tick did.
    pub fn last_tick(&self) -> &WalkTick {
        &self.last
    }

    /// Simulated time at which the walk's settle began (the first tick) \[s\].
    pub fn start_time(&self) -> Option<f64> {
        self.start
    }

    /// Gait time \[s\] at simulated time `time` \[s\] (negative while settling).
    pub fn gait_time(&self, time: f64) -> f64 {
        time - self.start.unwrap_or(time) - self.params.settle
    }

    /// The pose of both legs \[rad\] of the plan at gait time `t` \[s\] with the gravity
    /// feed-forward (no balance correction). Allocation-free.
    pub fn planned_targets(&self, s: &GaitSample) -> Result<(LegAngles, LegAngles)> {
        self.planned_targets_at(s, Vector2::zeros())
    }

    /// The targets of the plan's sample `s` at plan time `t` \[s\] with the feed-forward
    /// this walk uses: with [`WalkParams::planned_ground_force`], m·(g + a) at the plan's
    /// ZMP reference (a the plan's COM acceleration); otherwise the chapter's statics.
    fn targets_of(&self, s: &GaitSample, t: f64) -> Result<(LegAngles, LegAngles)> {
        if self.params.planned_ground_force {
            let acc = self.plan.com_acceleration(t);
            self.targets_with(s, acc, Some(s.zmp_ref))
        } else {
            self.planned_targets_at(s, Vector2::zeros())
        }
    }

    /// [`WalkController::planned_targets`] with the planned acceleration of the centre
    /// of mass `com_acc` (x, y) \[m/s²\] in the feed-forward (see
    /// [`WalkController::loaded_torques`]).
    pub fn planned_targets_at(
        &self,
        s: &GaitSample,
        com_acc: Vector2<f64>,
    ) -> Result<(LegAngles, LegAngles)> {
        self.targets_with(s, com_acc, None)
    }

    fn targets_with(
        &self,
        s: &GaitSample,
        com_acc: Vector2<f64>,
        planned_zmp: Option<Vector2<f64>>,
    ) -> Result<(LegAngles, LegAngles)> {
        let g = &self.geometry;
        let mut l = g.ik_world(Side::Left, &s.hip, &s.left_foot)?;
        let mut r = g.ik_world(Side::Right, &s.hip, &s.right_foot)?;
        let ff = self.params.gravity_feedforward;
        if ff > 0.0 {
            let (tl, tr) = self.torques_for(s, &l, &r, com_acc, planned_zmp);
            for k in 0..5 {
                l[k] += ff * tl[k] / self.stiffness[self.joints.left[k]];
                r[k] += ff * tr[k] / self.stiffness[self.joints.right[k]];
            }
        }
        Ok((l, r))
    }

    /// The static joint torques of the planned pose \[N·m\] (left, right), pelvis upright.
    /// The vertical load is shared between the feet in contact so that the ground force's
    /// centre of pressure lies under the centre of mass (statics): all of it on the stance
    /// foot in single support, split by the lateral position of the COM between the two
    /// soles in double support. Point masses of [`BipedMassModel::DANY_WALKER`].
    pub fn static_torques(
        &self,
        s: &GaitSample,
        l: &LegAngles,
        r: &LegAngles,
    ) -> ([f64; 5], [f64; 5]) {
        self.loaded_torques(s, l, r, Vector2::zeros())
    }

    /// The joint torques \[N·m\] (left, right) that hold the planned pose while the centre
    /// of mass accelerates horizontally by `com_acc` (x, y) \[m/s²\]: the ground force
    /// m·(g + a) acts at the cart-table ZMP, COM − (z_c/g)·a, instead of under the COM
    /// (the gravity of the links and the ground force; the links' own inertial forces
    /// are left out). With `com_acc` = 0 this is [`WalkController::static_torques`].
    pub fn loaded_torques(
        &self,
        s: &GaitSample,
        l: &LegAngles,
        r: &LegAngles,
        com_acc: Vector2<f64>,
    ) -> ([f64; 5], [f64; 5]) {
        self.torques_for(s, l, r, com_acc, None)
    }

    /// [`WalkController::loaded_torques`] with the ground force at the ZMP `planned_zmp`
    /// (world frame \[m\]) when given, instead of the cart-table ZMP of the pose's COM:
    /// in double support each foot's centre of pressure is its sole point shifted by the
    /// same offset, the one that puts the load-weighted mean on the ZMP.
    fn torques_for(
        &self,
        s: &GaitSample,
        l: &LegAngles,
        r: &LegAngles,
        com_acc: Vector2<f64>,
        planned_zmp: Option<Vector2<f64>>,
    ) -> ([f64; 5], [f64; 5]) {
        let zero = Vector3::zeros();
        let coms = self.mass.link_coms(&self.geometry, &zero, l, r);
        let masses = self.mass.masses();
        let mut com = Vector3::zeros();
        for i in 0..coms.len() {
            com += coms[i] * masses[i];
        }
        let weight = self.mass.total_mass() * G;
        com /= self.mass.total_mass();
        let sole_l = s.left_foot - s.hip;
        let sole_r = s.right_foot - s.hip;
        // The cart-table ZMP (the COM itself when not accelerating), the COM's height
        // taken over the lower sole.
        let lever = -(com.z - sole_l.z.min(sole_r.z)) / G;
        let zmp = match planned_zmp {
            Some(p) => p - s.hip.xy(),
            None => Vector2::new(com.x + lever * com_acc.x, com.y + lever * com_acc.y),
        };
        let mass = self.mass.total_mass();
        let force = |share: f64| {
            Vector3::new(
                share * mass * com_acc.x,
                share * mass * com_acc.y,
                share * weight,
            )
        };
        let share_l = Self::share_of(s, &sole_l, &sole_r, zmp.y);
        let shift = zmp - (share_l * sole_l.xy() + (1.0 - share_l) * sole_r.xy());
        let cop = |sole: &Vector3<f64>, single: bool| -> Vector3<f64> {
            if single {
                Vector3::new(zmp.x, zmp.y, sole.z)
            } else if planned_zmp.is_some() {
                Vector3::new(sole.x + shift.x, sole.y + shift.y, sole.z)
            } else {
                Vector3::new(zmp.x, sole.y, sole.z)
            }
        };
        let single = s.phase != Phase::DoubleSupport;
        let tl = leg_static_torques(
            &self.geometry,
            &self.mass,
            Side::Left,
            l,
            &[coms[1], coms[2], coms[3]],
            force(share_l),
            &cop(&sole_l, single),
        );
        let tr = leg_static_torques(
            &self.geometry,
            &self.mass,
            Side::Right,
            r,
            &[coms[4], coms[5], coms[6]],
            force(1.0 - share_l),
            &cop(&sole_r, single),
        );
        (tl, tr)
    }

    /// The share of the vertical load the left foot carries when the ZMP is at the
    /// lateral position `zmp_y` \[m\] between the soles `sole_l`, `sole_r` (any common
    /// frame): all of it on the stance foot in single support, by the lever rule in
    /// double support \[-\].
    fn share_of(s: &GaitSample, sole_l: &Vector3<f64>, sole_r: &Vector3<f64>, zmp_y: f64) -> f64 {
        match s.phase {
            Phase::LeftSupport => 1.0,
            Phase::RightSupport => 0.0,
            Phase::DoubleSupport => {
                let d = sole_l.y - sole_r.y;
                if d.abs() < 1e-9 {
                    0.5
                } else {
                    ((zmp_y - sole_r.y) / d).clamp(0.0, 1.0)
                }
            }
        }
    }

    /// The weights of the three supports' φ (both feet, left, right) at one sample: see
    /// [`BalanceMemory`]; always (1, 0, 0) with [`BalanceMemory::Single`].
    pub fn support_weights(&self, s: &GaitSample) -> [f64; 3] {
        match self.params.memory {
            BalanceMemory::Single => [1.0, 0.0, 0.0],
            BalanceMemory::PerSupport => {
                let half = 0.5 * self.plan.foot_spacing();
                // Relative to the middle of the feet (0 for the cubic gait; a sideways
                // walk moves it).
                let y = s.zmp_ref.y - 0.5 * (s.left_foot.y + s.right_foot.y);
                let wl = (y / half).clamp(0.0, 1.0);
                let wr = (-y / half).clamp(0.0, 1.0);
                [1.0 - wl - wr, wl, wr]
            }
        }
    }

    /// Which sensors the controller currently takes as dead (see
    /// [`WalkSensing::dead_sensor_time`]).
    pub fn dead_sensors(&self) -> &[bool] {
        &self.dead
    }

    /// Updates the dead-sensor verdicts from one input and fills the corrected readings
    /// and the feet's centres of pressure \[4.9\]. Allocation-free.
    fn condition(&mut self, input: &ControlInput<'_>) {
        let n = self.forces.len().min(input.sensor_forces.len());
        let weight = self.mass.total_mass() * G;
        let limit = if input.period > 0.0 {
            (self.params.sensing.dead_sensor_time / input.period).round() as u32
        } else {
            0
        };
        let mut foot_load = [0.0; 2];
        for i in 0..n {
            let foot = self.foot_of_sensor[i];
            if foot < 2 {
                foot_load[foot] += input.sensor_forces[i];
            }
        }
        let (mut live, mut dead_share) = (0.0, [0.0; 2]);
        for i in 0..n {
            let f = input.sensor_forces[i];
            let foot = self.foot_of_sensor[i];
            let others = if foot < 2 { foot_load[foot] - f } else { 0.0 };
            if f > MIN_FORCE {
                self.low_ticks[i] = 0;
                self.dead[i] = false;
            } else if limit > 0 && others > 0.5 * weight {
                self.low_ticks[i] = self.low_ticks[i].saturating_add(1);
                if self.low_ticks[i] >= limit {
                    self.dead[i] = true;
                }
            }
            if self.dead[i] && foot < 2 {
                dead_share[foot] = foot_load[foot];
            } else {
                live += f;
            }
        }
        let missing = (weight - live).max(0.0);
        let total_share = dead_share[0] + dead_share[1];
        // Dead sensors per foot, to share a foot's part among them.
        let mut count = [0usize; 2];
        for i in 0..n {
            let foot = self.foot_of_sensor[i];
            if self.dead[i] && foot < 2 {
                count[foot] += 1;
            }
        }
        for i in 0..n {
            let foot = self.foot_of_sensor[i];
            self.forces[i] = if self.dead[i] && foot < 2 && total_share > MIN_FORCE {
                missing * dead_share[foot] / total_share / count[foot] as f64
            } else {
                input.sensor_forces[i]
            };
        }
        let m = n.min(input.sensor_points.len());
        crate::sensing::foot_cops(
            &self.foot_of_sensor[..m],
            &input.sensor_points[..m],
            &self.forces[..m],
            &mut self.cops,
        );
    }

    /// The lateral ZMP measured from one input in the frame of [`WalkParams::zmp_frame`]
    /// \[m\] (`None` without load), from the readings as conditioned by
    /// [`WalkParams::sensing`] on the last tick (dead sensors estimated; the swing foot
    /// ignored in single support if gated). With [`ZmpFrame::World`] the simulator's
    /// combined ZMP of the raw readings is used as is.
    pub fn measure(&self, input: &ControlInput<'_>, s: &GaitSample) -> Option<f64> {
        match self.params.zmp_frame {
            ZmpFrame::World => input.zmp.map(|z| z[1]),
            ZmpFrame::Feet => {
                let mut load = [0.0; 2];
                for (i, &f) in self.forces.iter().enumerate() {
                    let foot = self.foot_of_sensor.get(i).copied().unwrap_or(usize::MAX);
                    if foot < 2 {
                        load[foot] += f;
                    }
                }
                if self.params.sensing.gate_swing_foot {
                    match s.phase {
                        Phase::LeftSupport => load[1] = 0.0,
                        Phase::RightSupport => load[0] = 0.0,
                        Phase::DoubleSupport => {}
                    }
                }
                let planned = [s.left_foot.y, s.right_foot.y];
                let (mut sum, mut w) = (0.0, 0.0);
                for foot in 0..2 {
                    if let Some(Some(c)) = self.cops.get(foot)
                        && load[foot] > MIN_FORCE
                    {
                        sum += load[foot] * (planned[foot] + c[1]);
                        w += load[foot];
                    }
                }
                (w > MIN_FORCE).then(|| sum / w)
            }
        }
    }
}

impl Controller for WalkController {
    fn reset(&mut self) {
        self.law.reset();
        self.start = None;
        self.recovering = false;
        if let Some(r) = &mut self.recovery {
            r.reset();
        }
        self.phis = [0.0; 3];
        self.phi = 0.0;
        self.low_ticks.fill(0);
        self.dead.fill(false);
        self.filtered = None;
        self.leg_difference = 0.0;
    }

    fn tick(&mut self, input: &ControlInput<'_>, targets: &mut [f64]) -> Result<()> {
        if self.start.is_none() {
            self.start = Some(input.time);
            let n = self.home.len().min(input.joint_targets.len());
            self.home[..n].copy_from_slice(&input.joint_targets[..n]);
        }
        let t = self.gait_time(input.time);
        if self.recovering
            && let Some(r) = &mut self.recovery
        {
            // The step has the legs; once it has settled, they hold its pose.
            if !r.tick(input, targets)? {
                let n = r.home().len().min(targets.len());
                targets[..n].copy_from_slice(&r.home()[..n]);
            }
            // The walk has stopped: its tick says so.
            self.last = WalkTick {
                gait_time: t,
                phase: Phase::DoubleSupport,
                step: None,
                measured: None,
                ..self.last
            };
            return Ok(());
        }
        let s = self.plan.sample(t.max(0.0));
        let lead = self.params.target_lead;
        // The plan `lead` ahead (the same sample without a lead: not sampled twice).
        let mut ahead = if lead > 0.0 {
            self.plan.sample((t + lead).max(0.0))
        } else {
            s
        };
        let as_planned = ahead;
        self.condition(input);
        if let Some(fc) = self.params.force_control
            && t >= 0.0
        {
            let mut load = [0.0; 2];
            for (i, &f) in self.forces.iter().enumerate() {
                if let Some(l) = load.get_mut(self.foot_of_sensor[i]) {
                    *l += f;
                }
            }
            let total = load[0] + load[1];
            let want = Self::share_of(&ahead, &ahead.left_foot, &ahead.right_foot, ahead.zmp_ref.y);
            if total > MIN_FORCE {
                let e = want - load[0] / total;
                self.leg_difference +=
                    input.period * (fc.gain * e - self.leg_difference / fc.time_constant);
                self.leg_difference = self.leg_difference.clamp(-fc.limit, fc.limit);
            }
            ahead.left_foot.z -= 0.5 * self.leg_difference;
            ahead.right_foot.z += 0.5 * self.leg_difference;
        }
        let (mut l, mut r) = match self.targets_of(&ahead, t + lead) {
            Ok(q) => q,
            // The force control's trim took a leg past its reach: the plan as planned.
            Err(_) if self.leg_difference != 0.0 => self.targets_of(&as_planned, t + lead)?,
            Err(e) => return Err(e),
        };
        let mut measured = self.measure(input, &s);
        let tau = self.params.sensing.zmp_filter;
        if let Some(y) = measured
            && tau > 0.0
        {
            let a = input.period / (tau + input.period);
            let f = self.filtered.map_or(y, |p| p + a * (y - p));
            self.filtered = Some(f);
            measured = Some(f);
        }
        let setpoint = s.zmp_ref.y;
        let w = self.support_weights(&s);
        let lim = self.params.phi_limit;
        match measured {
            Some(y) => {
                // error = set point − y; φ > 0 lowers y, so φ follows −(the increment).
                let du = -self.law.increment(setpoint, y)?;
                for i in 0..3 {
                    self.phis[i] = (self.phis[i] + w[i] * du).clamp(-lim, lim);
                }
            }
            // No measurement (the sensors gated off): the next rate starts afresh.
            None => self.law.forget_previous_error(),
        }
        let torso = self.params.imu.correction(&input.imu);
        self.phi = ((0..3).map(|i| w[i] * self.phis[i]).sum::<f64>() + torso).clamp(-lim, lim);
        for q in [&mut l, &mut r] {
            q[HIP_ROLL] += self.phi;
            q[ANKLE_ROLL] -= self.phi;
        }
        let blend = if self.params.settle > 0.0 && t < 0.0 {
            smoothstep(1.0 + t / self.params.settle)
        } else {
            1.0
        };
        for (q, idx) in [(&l, &self.joints.left), (&r, &self.joints.right)] {
            for k in [HIP_ROLL, HIP_PITCH, KNEE, ANKLE_PITCH, ANKLE_ROLL] {
                let h = self.home[idx[k]];
                targets[idx[k]] = h + blend * (q[k] - h);
            }
        }
        self.last = WalkTick {
            gait_time: t,
            phase: if t < 0.0 {
                Phase::DoubleSupport
            } else {
                s.phase
            },
            step: if t < 0.0 { None } else { s.step },
            setpoint,
            measured,
            phi: self.phi,
        };
        if let Some(r) = &mut self.recovery
            && t >= 0.0
            && let (Some(stance), Some(k)) = (s.phase.stance(), s.step)
        {
            let touch_down = self.plan.touch_down(k);
            let at_touch_down = self.plan.sample(touch_down);
            let (stance_sole, swing_sole) = match stance {
                Side::Left => (at_touch_down.left_foot, at_touch_down.right_foot),
                Side::Right => (at_touch_down.right_foot, at_touch_down.left_foot),
            };
            let planned = (swing_sole - stance_sole).xy();
            self.recovering = r.watch_walk(input, stance, planned, touch_down - t, targets)?;
        }
        Ok(())
    }
}

/// The servo targets and static torques of one pose of the legs, for a controller of
/// one's own (see [`pose_feedforward`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PoseFeedforward {
    /// Joint targets \[rad\] in the actuated-joint order: the leg inverse kinematics of
    /// the pose, each offset by its torque over its servo's stiffness times the gain (the
    /// joints outside the legs keep the simulation's current targets).
    pub targets: Vec<f64>,
    /// The torques \[N·m\] that hold the pose (0 outside the legs).
    pub torques: Vec<f64>,
    /// The inverse-kinematics angles without the feed-forward \[rad\] (the current targets
    /// outside the legs).
    pub angles: Vec<f64>,
}

/// The gravity feed-forward of the walk for any pose of `sim`'s robot (pelvis upright):
/// the pelvis and sole points of `sample` (world frame \[m\]) through the leg inverse
/// kinematics, the torques that hold the pose with the ground force m·(g + a) at the
/// cart-table ZMP (`com_acceleration` (x, y) \[m/s²\]; zero: statics) shared between the
/// feet by `sample.phase`, and the targets offset by `gain` (in \[0, 2\]) × torque /
/// stiffness, so that a position servo of finite stiffness ends at the angle. Errors: a
/// pose out of reach, a gain out of range, a robot without the Dany walker's leg joints.
pub fn pose_feedforward(
    sim: &Simulation,
    sample: &GaitSample,
    com_acceleration: [f64; 2],
    gain: f64,
) -> Result<PoseFeedforward> {
    let params = WalkParams {
        gravity_feedforward: gain,
        ..WalkParams::DANY_WALKER
    };
    let c = WalkController::new(params, sim)?;
    for v in com_acceleration {
        dany_core::error::finite("com_acceleration", v)?;
    }
    let g = &c.geometry;
    let l0 = g.ik_world(Side::Left, &sample.hip, &sample.left_foot)?;
    let r0 = g.ik_world(Side::Right, &sample.hip, &sample.right_foot)?;
    let acc = Vector2::new(com_acceleration[0], com_acceleration[1]);
    let (tl, tr) = c.loaded_torques(sample, &l0, &r0, acc);
    let (l, r) = c.planned_targets_at(sample, acc)?;
    let mut out = PoseFeedforward {
        targets: sim.targets().to_vec(),
        torques: vec![0.0; sim.targets().len()],
        angles: sim.targets().to_vec(),
    };
    for k in 0..5 {
        for (idx, q, q0, t) in [
            (c.joints.left[k], l[k], l0[k], tl[k]),
            (c.joints.right[k], r[k], r0[k], tr[k]),
        ] {
            out.targets[idx] = q;
            out.angles[idx] = q0;
            out.torques[idx] = t;
        }
    }
    Ok(out)
}

/// What a planned walk asks of the robot's ten leg joints, sampled every `dt` over the whole
/// walk (for the gait designer: section 5.6 chooses the gait parameters so that the robot
/// can follow them). Joints in leg order: left hip roll, hip pitch, knee, ankle pitch,
/// ankle roll, then the same on the right.
#[derive(Debug, Clone, PartialEq)]
pub struct JointDemand {
    /// Sample times \[s\].
    pub t: Vec<f64>,
    /// The joint names, in the order of the columns.
    pub names: Vec<String>,
    /// Joint angles from the leg inverse kinematics \[rad\] (NaN where unreachable).
    pub angles: Vec<[f64; 10]>,
    /// Joint velocities, central differences of `angles` \[rad/s\] (NaN next to an
    /// unreachable sample).
    pub velocities: Vec<[f64; 10]>,
    /// Static joint torques of the planned pose under gravity \[N·m\] (the load shared by
    /// the feet as [`WalkController::static_torques`]; NaN where unreachable).
    pub torques: Vec<[f64; 10]>,
    /// Whether both feet's targets are within the legs' reach.
    pub reachable: Vec<bool>,
    /// The URDF's `<limit lower>` and `<limit upper>` \[rad\].
    pub lower: [f64; 10],
    /// See `lower`.
    pub upper: [f64; 10],
    /// The URDF's `<limit effort>` \[N·m\].
    pub effort: [f64; 10],
    /// The URDF's `<limit velocity>` \[rad/s\].
    pub velocity_limit: [f64; 10],
}

/// The joint demand of the walk `params` on the robot of `sim`, every `dt` \[s\] (> 0,
/// at most 10^6 samples). Errors: a gait that cannot be built, a bad `dt`.
pub fn joint_demand(params: &WalkParams, sim: &Simulation, dt: f64) -> Result<JointDemand> {
    let c = WalkController::new(*params, sim)?;
    dany_core::error::positive("dt", dt)?;
    let duration = c.plan.duration();
    let n = (duration / dt).floor() as usize + 1;
    if n > 1_000_000 {
        return Err(crate::Error::Value {
            parameter: "dt".into(),
            value: format!("{dt} s"),
            accepted: format!("at least {} s for this {duration} s walk", duration / 1e6),
        });
    }
    let robot = sim.robot();
    let order: Vec<usize> = c
        .joints
        .left
        .iter()
        .chain(&c.joints.right)
        .copied()
        .collect();
    let actuated: Vec<&crate::model::Joint> = robot.actuated().collect();
    let joint = |k: usize| actuated[order[k]];
    let mut d = JointDemand {
        t: Vec::with_capacity(n),
        names: (0..10).map(|k| joint(k).name.clone()).collect(),
        angles: Vec::with_capacity(n),
        velocities: Vec::with_capacity(n),
        torques: Vec::with_capacity(n),
        reachable: Vec::with_capacity(n),
        lower: core::array::from_fn(|k| joint(k).lower),
        upper: core::array::from_fn(|k| joint(k).upper),
        effort: core::array::from_fn(|k| joint(k).servo.torque_limit),
        velocity_limit: core::array::from_fn(|k| joint(k).servo.speed_limit),
    };
    for i in 0..n {
        let t = i as f64 * dt;
        let s = c.plan.sample(t);
        let g = &c.geometry;
        let ik = g
            .ik_world(Side::Left, &s.hip, &s.left_foot)
            .and_then(|l| Ok((l, g.ik_world(Side::Right, &s.hip, &s.right_foot)?)));
        let ik: core::result::Result<_, dany_core::Error> = ik;
        let (angles, torques, ok) = match ik {
            Ok((l, r)) => {
                let (tl, tr) = if params.planned_ground_force {
                    c.torques_for(&s, &l, &r, c.plan.com_acceleration(t), Some(s.zmp_ref))
                } else {
                    c.static_torques(&s, &l, &r)
                };
                let a = core::array::from_fn(|k| if k < 5 { l[k] } else { r[k - 5] });
                let q = core::array::from_fn(|k| if k < 5 { tl[k] } else { tr[k - 5] });
                (a, q, true)
            }
            Err(_) => ([f64::NAN; 10], [f64::NAN; 10], false),
        };
        d.t.push(t);
        d.angles.push(angles);
        d.torques.push(torques);
        d.reachable.push(ok);
    }
    for i in 0..n {
        let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
        let span = (b - a) as f64 * dt;
        d.velocities.push(core::array::from_fn(|k| {
            if span > 0.0 {
                (d.angles[b][k] - d.angles[a][k]) / span
            } else {
                0.0
            }
        }));
    }
    Ok(d)
}

/// What a walk measured. Margins are those of the TRUE ZMP (the centre of pressure of
/// the true contact forces) in the support polygon (convex hull of the sensor contact
/// points carrying load), positive inside \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkReport {
    /// Steps completed: single-support phases whose swing foot came down without a fall.
    pub steps: usize,
    /// Steps planned.
    pub planned_steps: usize,
    /// Forward distance covered by the feet (the mean of the sensor points, end minus
    /// start) \[m\].
    pub distance: f64,
    /// Planned forward distance, (N − 1)·L_s \[m\].
    pub planned_distance: f64,
    /// Lateral drift of the feet (end minus start) \[m\].
    pub lateral_drift: f64,
    /// Planned lateral displacement of the feet (0 but for a sideways walk) \[m\].
    pub planned_lateral: f64,
    /// Largest joint speed as a share of its URDF `<limit velocity>` \[-\].
    pub peak_speed_use: f64,
    /// The joint of `peak_speed_use` (index in the actuated-joint order).
    pub peak_speed_joint: usize,
    /// Largest servo torque as a share of its URDF `<limit effort>` \[-\] (1: saturated).
    pub peak_torque_use: f64,
    /// The joint of `peak_torque_use` (index in the actuated-joint order).
    pub peak_torque_joint: usize,
    /// Whether the robot fell.
    pub fell: bool,
    /// When it fell \[s\] (simulated time).
    pub fall_time: Option<f64>,
    /// Time spent in planned single support \[s\].
    pub single_support_time: f64,
    /// Share of the single-support ticks with the true ZMP at least `min_margin` inside.
    pub single_support_inside_share: f64,
    /// The margin that counts as inside \[m\] (2 mm).
    pub min_margin: f64,
    /// Smallest true-ZMP margin in single support \[m\] (−∞ if it had no ZMP).
    pub worst_margin: f64,
    /// Smallest true-ZMP margin over the whole walk \[m\].
    pub worst_margin_all: f64,
    /// Largest |φ| used \[rad\].
    pub max_phi: f64,
    /// RMS of the lateral ZMP error (set point − measured) in single support \[m\].
    pub zmp_error_rms: f64,
    /// Simulated time \[s\].
    pub sim_time: f64,
    /// Wall-clock time \[s\].
    pub wall_time: f64,
    /// Simulated time / wall time.
    pub real_time_factor: f64,
    /// The step the step adjustment took, if it took one (the walk stopped there).
    pub recovery_step: Option<crate::recovery::StepTaken>,
}

/// The plan's phase of the controller tick that ended at gait time `t` \[s\] (the state
/// read after a tick is judged by the phase the tick ran in: a tick ending exactly on a
/// phase boundary belongs to the phase before it); double support while settling.
pub(crate) fn plan_phase(sample: impl Fn(f64) -> GaitSample, t: f64) -> Phase {
    let t = t - 1e-9;
    if t < 0.0 {
        Phase::DoubleSupport
    } else {
        sample(t).phase
    }
}

/// The index of the `side` foot among feet named `names` (the first whose name starts
/// with "left" or "right"; else 0 for the left and 1 for the right).
pub(crate) fn foot_by_side<'a>(names: impl IntoIterator<Item = &'a str>, side: Side) -> usize {
    let (prefix, fallback) = match side {
        Side::Left => ("left", 0),
        Side::Right => ("right", 1),
    };
    names
        .into_iter()
        .position(|n| n.starts_with(prefix))
        .unwrap_or(fallback)
}

fn feet_centre(sim: &Simulation) -> [f64; 2] {
    let p = sim.sensor_positions();
    let n = p.len().max(1) as f64;
    [
        p.iter().map(|s| s[0]).sum::<f64>() / n,
        p.iter().map(|s| s[1]).sum::<f64>() / n,
    ]
}

/// The inside threshold of the report: 2 mm \[m\].
pub const INSIDE_MARGIN: f64 = 0.002;

/// The tallies that the 3D and the sagittal walk runs keep tick by tick, written once:
/// completed steps, the worst margins, the single-support statistics, the fall and the
/// progress callback.
#[derive(Debug, Clone)]
pub(crate) struct WalkTally {
    /// Completed steps (single support giving way to double support).
    pub(crate) steps: usize,
    /// Worst single-support margin so far \[m\] (+∞ before the first).
    pub(crate) worst_margin: f64,
    /// Worst margin over all ticks so far \[m\] (+∞ before the first).
    pub(crate) worst_margin_all: f64,
    /// Time of the fall \[s\], if the robot fell.
    pub(crate) fall_time: Option<f64>,
    ss_ticks: usize,
    inside: usize,
    sq: f64,
    prev: Option<Phase>,
    swing_lifted: bool,
}

/// What a finished [`WalkTally`] gives the report.
#[derive(Debug, Clone, Copy)]
pub(crate) struct WalkSummary {
    /// Time in single support \[s\].
    pub(crate) single_support_time: f64,
    /// Share of the single-support ticks with the margin ≥ [`INSIDE_MARGIN`].
    pub(crate) single_support_inside_share: f64,
    /// RMS of the single-support ZMP error \[m\].
    pub(crate) zmp_error_rms: f64,
    /// Worst single-support margin \[m\] (−∞ without single support).
    pub(crate) worst_margin: f64,
    /// Simulated time of the run \[s\].
    pub(crate) sim_time: f64,
    /// Wall-clock time of the run \[s\].
    pub(crate) wall_time: f64,
    /// sim_time / wall_time.
    pub(crate) real_time_factor: f64,
}

impl WalkTally {
    /// Nothing counted yet.
    pub(crate) fn new() -> Self {
        Self {
            steps: 0,
            worst_margin: f64::INFINITY,
            worst_margin_all: f64::INFINITY,
            fall_time: None,
            ss_ticks: 0,
            inside: 0,
            sq: 0.0,
            prev: None,
            swing_lifted: false,
        }
    }

    /// Any tick: the margin over all ticks \[m\].
    pub(crate) fn margin_all(&mut self, margin: f64) {
        self.worst_margin_all = self.worst_margin_all.min(margin);
    }

    /// A single-support tick: its margin \[m\] and ZMP error (if measured) \[m\].
    pub(crate) fn single_support(&mut self, margin: f64, zmp_error: Option<f64>) {
        self.ss_ticks += 1;
        self.worst_margin = self.worst_margin.min(margin);
        if margin >= INSIDE_MARGIN {
            self.inside += 1;
        }
        if let Some(e) = zmp_error {
            self.sq += e.powi(2);
        }
    }

    /// A single-support tick: the true load on the swing foot \[N\]. A step counts only
    /// if its swing foot left the ground (carried at most [`MIN_FORCE`]) at some tick.
    pub(crate) fn swing_load(&mut self, load: f64) {
        if load <= MIN_FORCE {
            self.swing_lifted = true;
        }
    }

    /// The gait phase at the end of a tick (call it first, and not on the tick of a
    /// fall): a step is complete when single support, in which the swing foot left the
    /// ground, gives way to double support.
    pub(crate) fn phase(&mut self, phase: Phase) {
        let was_single = self.prev.is_some_and(|p| p != Phase::DoubleSupport);
        let single = phase != Phase::DoubleSupport;
        if was_single && !single && self.swing_lifted {
            self.steps += 1;
        }
        if single && !was_single {
            self.swing_lifted = false;
        }
        self.prev = Some(phase);
    }

    /// After a tick at `time` \[s\]: whether the run stops, because the robot `fell` or
    /// `progress` (given the fraction of `duration` \[s\] done since `t_begin` \[s\])
    /// returned false.
    pub(crate) fn stop(
        &mut self,
        fell: bool,
        time: f64,
        t_begin: f64,
        duration: f64,
        progress: &mut Option<&mut dyn FnMut(f64) -> bool>,
    ) -> bool {
        if fell {
            self.fall_time = Some(time);
            return true;
        }
        if let Some(cb) = progress.as_deref_mut()
            && !cb(((time - t_begin) / duration).min(1.0))
        {
            return true;
        }
        false
    }

    /// The summary of a run from `t_begin` to `t_end` \[s\] at the controller `period`
    /// \[s\], started on the wall clock at `wall`.
    pub(crate) fn finish(
        &self,
        period: f64,
        t_begin: f64,
        t_end: f64,
        wall: std::time::Instant,
    ) -> WalkSummary {
        let (mut share, mut rms, mut worst) = (0.0, 0.0, self.worst_margin);
        if self.ss_ticks > 0 {
            share = self.inside as f64 / self.ss_ticks as f64;
            rms = (self.sq / self.ss_ticks as f64).sqrt();
        } else {
            worst = f64::NEG_INFINITY;
        }
        let sim_time = t_end - t_begin;
        let wall_time = wall.elapsed().as_secs_f64();
        WalkSummary {
            single_support_time: self.ss_ticks as f64 * period,
            single_support_inside_share: share,
            zmp_error_rms: rms,
            worst_margin: worst,
            sim_time,
            wall_time,
            real_time_factor: sim_time / wall_time.max(1e-9),
        }
    }
}

/// Walks `params` on `sim` (from its current state) to the end of the gait, ticking the
/// [`WalkController`] at the controller period and reading the true ZMP margin after
/// every tick. `progress` gets the fraction done after every tick (false stops).
///
/// Errors: invalid settings, or a cubic gait whose feet leave the legs' reach at any of
/// its poses sampled every 10 ms (found before the walk starts, naming the gait's hip
/// height and step length).
pub fn run_walk(
    sim: &mut Simulation,
    params: &WalkParams,
    mut progress: Option<&mut dyn FnMut(f64) -> bool>,
) -> Result<WalkReport> {
    let wall = std::time::Instant::now();
    let mut c = WalkController::new(*params, sim)?;
    // A gait out of the legs' reach anywhere: said before the walk, naming the gait, not
    // at the tick that gets there.
    if let Some(g) = c.plan().cubic() {
        dany_core::kinematics::check_gait_reach(g, &c.geometry)?;
    }
    let duration = params.duration()?;
    let period = sim.config().control_period;
    let t_begin = sim.time();
    let end = t_begin + duration;
    let start_feet = feet_centre(sim);
    let planned = c.plan().planned_displacement();
    let mut report = WalkReport {
        steps: 0,
        planned_steps: c.plan().steps(),
        distance: 0.0,
        planned_distance: planned[0],
        lateral_drift: 0.0,
        planned_lateral: planned[1],
        peak_speed_use: 0.0,
        peak_speed_joint: 0,
        peak_torque_use: 0.0,
        peak_torque_joint: 0,
        fell: false,
        fall_time: None,
        single_support_time: 0.0,
        single_support_inside_share: 0.0,
        min_margin: INSIDE_MARGIN,
        worst_margin: f64::INFINITY,
        worst_margin_all: f64::INFINITY,
        max_phi: 0.0,
        zmp_error_rms: 0.0,
        sim_time: 0.0,
        wall_time: 0.0,
        real_time_factor: 0.0,
        recovery_step: None,
    };
    let r = sim.robot();
    let foot_names = || r.feet.iter().map(|f| r.links[f.link].name.as_str());
    let feet = [
        foot_by_side(foot_names(), Side::Left),
        foot_by_side(foot_names(), Side::Right),
    ];
    let limits: Vec<(f64, f64)> = r
        .actuated()
        .map(|j| (j.servo.speed_limit, j.servo.torque_limit))
        .collect();
    let mut tally = WalkTally::new();
    while sim.time() < end - 1e-9 {
        let stats = sim.run(period, &mut c, None)?;
        let tick = *c.last_tick();
        let speeds = sim.joint_velocities().iter();
        for (k, (v, tau)) in speeds.zip(sim.joint_torques()).enumerate() {
            let (vmax, tmax) = limits
                .get(k)
                .copied()
                .unwrap_or((f64::INFINITY, f64::INFINITY));
            if v.abs() / vmax > report.peak_speed_use {
                report.peak_speed_use = v.abs() / vmax;
                report.peak_speed_joint = k;
            }
            if tau.abs() / tmax > report.peak_torque_use {
                report.peak_torque_use = tau.abs() / tmax;
                report.peak_torque_joint = k;
            }
        }
        // The state is read at the end of the tick: so is the phase it is judged by (once a
        // step adjustment has stopped the walk, the robot stands on both feet).
        let phase = if c.recovering() {
            Phase::DoubleSupport
        } else {
            plan_phase(|t| c.plan().sample(t), c.gait_time(sim.time()))
        };
        if !stats.fell {
            tally.phase(phase);
        }
        // The support polygon is the hull of the contacts that carry load ([4.8]): a swing foot still on the ground is part of it, but then its step does
        // not count (`WalkTally::swing_load`).
        let m = sim.true_support_margin(None).unwrap_or(f64::NEG_INFINITY);
        tally.margin_all(m);
        report.max_phi = report.max_phi.max(tick.phi.abs());
        if let Some(side) = phase.stance() {
            let swing = match side {
                Side::Left => feet[1],
                Side::Right => feet[0],
            };
            tally.single_support(m, tick.measured.map(|y| tick.setpoint - y));
            tally.swing_load(sim.true_foot_load(swing));
        }
        if tally.stop(stats.fell, sim.time(), t_begin, duration, &mut progress) {
            break;
        }
    }
    let end_feet = feet_centre(sim);
    report.distance = end_feet[0] - start_feet[0];
    report.lateral_drift = end_feet[1] - start_feet[1];
    let s = tally.finish(period, t_begin, sim.time(), wall);
    report.steps = tally.steps;
    report.fell = tally.fall_time.is_some();
    report.fall_time = tally.fall_time;
    report.worst_margin_all = tally.worst_margin_all;
    report.worst_margin = s.worst_margin;
    report.single_support_time = s.single_support_time;
    report.single_support_inside_share = s.single_support_inside_share;
    report.zmp_error_rms = s.zmp_error_rms;
    report.sim_time = s.sim_time;
    report.wall_time = s.wall_time;
    report.real_time_factor = s.real_time_factor;
    report.recovery_step = c.recovery_step().and_then(|r| r.step_taken());
    Ok(report)
}

/// Whether a dynamic walk meets the bar: no fall, every step, the true ZMP at
/// least [`INSIDE_MARGIN`] inside for [`CHOICE_INSIDE_SHARE`] of single support, and the
/// distance (forward and sideways) within 10 % of the plan (5 mm for a walk in place).
pub fn walk_meets_criterion(r: &WalkReport) -> bool {
    let planned = r.planned_distance.hypot(r.planned_lateral);
    let off = (r.distance - r.planned_distance).hypot(r.lateral_drift - r.planned_lateral);
    !r.fell
        && r.steps == r.planned_steps
        && r.single_support_inside_share >= CHOICE_INSIDE_SHARE
        && off <= (0.1 * planned).max(0.005)
}

/// The fastest preview walk of `params` (its step length kept, the step time T = L / v)
/// that meets [`walk_meets_criterion`], by bisection of the speed v \[m/s\] in
/// \[`low`, `high`\] to within `tol` (a speed whose plan the legs cannot reach fails).
/// Errors: `params` not a preview walk, a bad range, a step time outside its range.
pub fn fastest_preview_walk(
    config: &SimConfig,
    params: &WalkParams,
    (low, high, tol): (f64, f64, f64),
) -> Result<crate::balance::Limit> {
    let WalkPattern::Preview(p) = params.pattern else {
        return Err(dany_core::Error::Invalid {
            parameter: "pattern",
            message: "the speed search needs a preview walk",
        }
        .into());
    };
    dany_core::error::positive("low", low)?;
    crate::balance::bisect_limit(low, high, tol, |v| {
        let walk = WalkParams {
            pattern: WalkPattern::Preview(p.at_speed(v * p.step_length.signum())?),
            ..*params
        };
        match walk_dany_walker(config.clone(), &walk, None) {
            Ok((r, _)) => Ok(walk_meets_criterion(&r)),
            // A sway too wide for the legs at this speed: a failure of the speed.
            Err(crate::Error::Core(dany_core::Error::Unreachable { .. })) => Ok(false),
            Err(e) => Err(e),
        }
    })
}

/// Share of single support the ZMP criterion asks of a gait chosen in the loop (the
/// issue's 95 %), with the true ZMP at least [`INSIDE_MARGIN`] inside.
pub const CHOICE_INSIDE_SHARE: f64 = 0.95;

/// Largest shortfall of the distance walked a gait chosen in the loop may have, as a
/// fraction of the plan (15 %).
pub const CHOICE_DISTANCE_TOLERANCE: f64 = 0.15;

/// Why a candidate gait's walk disqualifies it from the choice, if it does: a fall,
/// missing steps, a distance off the plan by more than [`CHOICE_DISTANCE_TOLERANCE`], or
/// the ZMP criterion kept for less than [`CHOICE_INSIDE_SHARE`] of single support.
fn candidate_failure(r: &WalkReport) -> Option<String> {
    if r.fell {
        return Some(format!(
            "fell at t = {:.2} s after {} steps (worst margin {:.1} mm)",
            r.fall_time.unwrap_or(r.sim_time),
            r.steps,
            r.worst_margin * 1e3
        ));
    }
    if r.steps < r.planned_steps {
        return Some(format!(
            "took {} of {} steps (a swing foot stayed on the ground)",
            r.steps, r.planned_steps
        ));
    }
    // (A one-step walk plans no distance: nothing to compare.)
    if r.planned_distance > 0.0
        && (r.distance - r.planned_distance).abs() > CHOICE_DISTANCE_TOLERANCE * r.planned_distance
    {
        return Some(format!(
            "walked {:.1} mm of {:.1} mm planned",
            r.distance * 1e3,
            r.planned_distance * 1e3
        ));
    }
    if r.single_support_inside_share < CHOICE_INSIDE_SHARE {
        return Some(format!(
            "ZMP criterion kept for {:.1} % of single support (< {:.0} %), worst margin {:.2} mm",
            r.single_support_inside_share * 100.0,
            CHOICE_INSIDE_SHARE * 100.0,
            r.worst_margin * 1e3
        ));
    }
    None
}

/// Builds the default robot with `config` and walks `params` on it; returns the report
/// and the simulation (for its log).
pub fn walk_dany_walker(
    config: SimConfig,
    params: &WalkParams,
    progress: Option<&mut dyn FnMut(f64) -> bool>,
) -> Result<(WalkReport, Simulation)> {
    let mut sim = Simulation::dany_walker(config)?;
    let report = run_walk(&mut sim, params, progress)?;
    Ok((report, sim))
}

/// Direction of a push in the world's horizontal plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PushDirection {
    /// Toward +y, the robot's left (the default).
    #[default]
    Left,
    /// Toward −y, the robot's right.
    Right,
    /// Toward +x, forward.
    Forward,
    /// Toward −x, backward.
    Backward,
}

impl PushDirection {
    /// The unit vector of the direction in the world's x, y \[-\].
    pub fn unit(self) -> [f64; 2] {
        match self {
            Self::Left => [0.0, 1.0],
            Self::Right => [0.0, -1.0],
            Self::Forward => [1.0, 0.0],
            Self::Backward => [-1.0, 0.0],
        }
    }

    /// The direction called `name` ("left", "right", "forward", "backward").
    pub fn named(name: &str) -> Result<Self> {
        Ok(match name {
            "left" => Self::Left,
            "right" => Self::Right,
            "forward" => Self::Forward,
            "backward" => Self::Backward,
            other => {
                return Err(crate::Error::Unknown {
                    kind: "push direction",
                    name: other.to_string(),
                    known: "left, right, forward, backward".to_string(),
                });
            }
        })
    }
}

/// A push on the torso during a walk (issue 5, robustness while walking): a constant
/// horizontal force at the torso's centre of mass for `duration` \[s\], of total impulse
/// `impulse` \[N·s\] (force = impulse / duration), starting at gait time `at` \[s\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkPush {
    /// Impulse \[N·s\] (>= 0).
    pub impulse: f64,
    /// Direction of the force.
    pub direction: PushDirection,
    /// Duration of the push \[s\] (> 0; 0.05 by default).
    pub duration: f64,
    /// Start of the push in gait time \[s\] (>= 0: after the settle, 0 is the walk's start).
    pub at: f64,
}

impl WalkPush {
    /// [`WalkPush::mid_single_support`] for either walking pattern of `params`: the
    /// cubic gait's, or the preview walk's (its step k lifts at t_start + k·T and stands on
    /// one foot for T − T_d).
    ///
    /// Errors: `step` not below the walk's number of steps, invalid parameters.
    pub fn at_mid_single_support(
        impulse: f64,
        direction: PushDirection,
        step: usize,
        params: &WalkParams,
    ) -> Result<Self> {
        let WalkPattern::Preview(p) = params.pattern else {
            return Self::mid_single_support(impulse, direction, step, &params.gait);
        };
        p.validate()?;
        Self::centred(
            impulse,
            direction,
            step,
            p.steps,
            p.step_start(step),
            p.single_support(),
        )
    }

    /// A 50 ms push centred in the single support of step `step` of `steps`, which
    /// lifts at gait time `start` and stands on one foot for `single` \[s\].
    fn centred(
        impulse: f64,
        direction: PushDirection,
        step: usize,
        steps: usize,
        start: f64,
        single: f64,
    ) -> Result<Self> {
        if step >= steps {
            return Err(dany_core::Error::OutOfRange {
                parameter: "push step",
                value: step as f64,
                accepted: dany_core::Interval::closed(0.0, steps as f64 - 1.0),
            }
            .into());
        }
        let duration = 0.05;
        Ok(Self {
            impulse,
            direction,
            duration,
            at: start + 0.5 * single - 0.5 * duration,
        })
    }

    /// A 50 ms push of `impulse` \[N·s\] toward `direction` whose middle falls in the
    /// middle of step `step`'s single support (gait time
    /// `step_start(step) + T_s/2 − 25 ms`).
    ///
    /// Errors: `step` not below the gait's number of steps, invalid gait.
    pub fn mid_single_support(
        impulse: f64,
        direction: PushDirection,
        step: usize,
        gait: &GaitParams,
    ) -> Result<Self> {
        let g = Gait::new(*gait)?;
        Self::centred(
            impulse,
            direction,
            step,
            gait.steps,
            g.step_start(step),
            gait.t_s,
        )
    }

    /// Checks the push: impulse >= 0, duration > 0, start >= 0 (all finite), and a finite
    /// force impulse / duration \[N\] (a huge impulse or a tiny duration overflows).
    pub fn validate(&self) -> Result<()> {
        dany_core::error::non_negative("push impulse", self.impulse)?;
        dany_core::error::positive("push duration", self.duration)?;
        dany_core::error::non_negative("push time", self.at)?;
        dany_core::error::finite(
            "push force (impulse / duration)",
            self.impulse / self.duration,
        )?;
        Ok(())
    }

    /// Schedules the push on `sim` for a walk of `params` that starts now (the walk
    /// controller's first tick at the simulation's current time, then `params.settle`).
    pub fn schedule(&self, sim: &mut Simulation, params: &WalkParams) -> Result<()> {
        self.validate()?;
        if self.impulse == 0.0 {
            return Ok(());
        }
        let u = self.direction.unit();
        let f = self.impulse / self.duration;
        let start = sim.time() + params.settle + self.at;
        let push =
            crate::Push::on_root_com(sim.robot(), [f * u[0], f * u[1], 0.0], start, self.duration);
        sim.add_push(push)
    }
}

/// Builds the default robot with `config`, schedules `push` (if any) and walks `params`;
/// returns the report and the simulation (for its log).
pub fn walk_dany_walker_pushed(
    config: SimConfig,
    params: &WalkParams,
    push: Option<&WalkPush>,
    progress: Option<&mut dyn FnMut(f64) -> bool>,
) -> Result<(WalkReport, Simulation)> {
    walk_robot_pushed(crate::Robot::dany_walker()?, config, params, push, progress)
}

/// [`walk_dany_walker_pushed`] on another model of the robot (a URDF with the default
/// robot's joint and foot names, e.g. with other masses or servos).
pub fn walk_robot_pushed(
    robot: crate::Robot,
    config: SimConfig,
    params: &WalkParams,
    push: Option<&WalkPush>,
    progress: Option<&mut dyn FnMut(f64) -> bool>,
) -> Result<(WalkReport, Simulation)> {
    let mut sim = Simulation::new(robot, config)?;
    if let Some(p) = push {
        p.schedule(&mut sim, params)?;
    }
    let report = run_walk(&mut sim, params, progress)?;
    Ok((report, sim))
}

/// The step \[N·s\] of the scan of [`largest_walk_push`]: finer than the gaps between
/// falls found while walking (an inward push on the chapter's gait falls at 0.18–0.24 and
/// 0.30–0.34 N·s and is survived in between).
pub const WALK_PUSH_SCAN_STEP: f64 = 0.02;

/// The largest impulse \[N·s\] in \[`low`, `high`\] of `push` (its direction, duration and
/// time kept, its impulse searched) below which the walk `params` on `config` survives
/// every push without a fall to its end: the first fall of a scan every
/// [`WALK_PUSH_SCAN_STEP`] from `low`, bisected to `tol` \[N·s\]
/// ([`crate::balance::first_fall_limit`]; survival is not monotone in the impulse for every
/// walk, so a plain bisection could return the upper edge of an island of survival).
pub fn largest_walk_push(
    config: &SimConfig,
    params: &WalkParams,
    push: &WalkPush,
    (low, high, tol): (f64, f64, f64),
) -> Result<crate::balance::Limit> {
    dany_core::error::non_negative("low", low)?;
    let mut template = *push;
    template.impulse = 0.0;
    template.validate()?;
    let step = WALK_PUSH_SCAN_STEP.max(tol);
    crate::balance::first_fall_limit(low, high, step, tol, |impulse| {
        let p = WalkPush {
            impulse,
            ..template
        };
        let (r, _) = walk_dany_walker_pushed(config.clone(), params, Some(&p), None)?;
        Ok(!r.fell)
    })
}

/// A slowly tilting floor for a walk: about `axis`, the angle goes linearly from 0 (held
/// until `start` \[s\]) to +`amplitude`, then to −`amplitude`, then back to 0, at `rate`
/// \[rad/s\], and stays flat. Simulated time, so `start` counts the settle.
///
/// Errors: |amplitude| not in (0, π/3), rate <= 0, start < 0.
pub fn tilting_floor(
    axis: crate::TiltAxis,
    amplitude: f64,
    rate: f64,
    start: f64,
) -> Result<Floor> {
    let a = amplitude.abs();
    dany_core::error::in_range(
        "tilt amplitude",
        a,
        dany_core::Interval::open(0.0, core::f64::consts::FRAC_PI_3),
    )?;
    dany_core::error::positive("tilt rate", rate)?;
    dany_core::error::non_negative("tilt start", start)?;
    let ramp = a / rate;
    let floor = Floor::Tilt {
        axis,
        times: vec![
            0.0,
            start.max(1e-6),
            start + ramp,
            start + 3.0 * ramp,
            start + 4.0 * ramp,
        ],
        angles: vec![0.0, 0.0, amplitude, -amplitude, 0.0],
    };
    Ok(floor)
}

/// One candidate of [`choose_walk`] and how it did.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkCandidateResult {
    /// Index in the candidate list.
    pub index: usize,
    /// The candidate's overrides.
    pub candidate: GaitCandidate,
    /// The walk's report, or `None` if the parameters were invalid.
    pub report: Option<WalkReport>,
    /// Why it was rejected (`None` for the chosen one): an invalid parameter, a fall
    /// (with its time), or a worse worst-case margin than the chosen one.
    pub rejected: Option<String>,
}

/// The outcome of [`choose_walk`].
#[derive(Debug, Clone, PartialEq)]
pub struct WalkChoice {
    /// Index of the chosen candidate (`None` if every candidate failed or was invalid).
    pub chosen: Option<usize>,
    /// Every candidate, in order.
    pub results: Vec<WalkCandidateResult>,
}

/// Chooses the gait in the loop (chapter section 5.6, implementation step 3): each
/// candidate (overrides of `base.gait`) is walked in a fresh simulation with `config`;
/// a candidate that fell, missed steps, walked more than 15 % off the planned distance
/// or kept the ZMP criterion for less than 95 % of single support is rejected, and among
/// the others the one with the largest worst-case true-ZMP margin in single support is
/// kept (ties: the larger inside share). The others are reported with why they were
/// rejected.
pub fn choose_walk(
    config: &SimConfig,
    base: &WalkParams,
    candidates: &[GaitCandidate],
) -> Result<WalkChoice> {
    if candidates.is_empty() {
        return Err(dany_core::Error::Empty {
            parameter: "candidates",
        }
        .into());
    }
    let mut results = Vec::with_capacity(candidates.len());
    for (index, c) in candidates.iter().enumerate() {
        let params = WalkParams {
            gait: c.apply(&base.gait),
            ..*base
        };
        let (report, rejected) = match walk_dany_walker(config.clone(), &params, None) {
            Ok((r, _)) => {
                let why = candidate_failure(&r);
                (Some(r), why)
            }
            Err(e) => (None, Some(format!("could not walk: {e}"))),
        };
        results.push(WalkCandidateResult {
            index,
            candidate: *c,
            report,
            rejected,
        });
    }
    let better = |a: &WalkReport, b: &WalkReport| {
        a.worst_margin > b.worst_margin
            || (a.worst_margin == b.worst_margin
                && a.single_support_inside_share > b.single_support_inside_share)
    };
    // A candidate that is not rejected has a report (it walked without falling).
    let mut chosen: Option<usize> = None;
    for r in &results {
        let Some(rep) = r.report.as_ref().filter(|_| r.rejected.is_none()) else {
            continue;
        };
        if chosen
            .and_then(|k| results[k].report.as_ref())
            .is_none_or(|best| better(rep, best))
        {
            chosen = Some(r.index);
        }
    }
    if let Some((k, best)) = chosen.and_then(|k| results[k].report.map(|b| (k, b))) {
        for r in &mut results {
            if r.index == k || r.rejected.is_some() {
                continue;
            }
            if let Some(rep) = &r.report {
                r.rejected = Some(format!(
                    "worst single-support margin {:.2} mm < {:.2} mm of candidate {k} \
                     (inside {:.0} % vs {:.0} %)",
                    rep.worst_margin * 1e3,
                    best.worst_margin * 1e3,
                    rep.single_support_inside_share * 100.0,
                    best.single_support_inside_share * 100.0
                ));
            }
        }
    }
    Ok(WalkChoice { chosen, results })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The walk's PID baseline gives its output as increments (shared out by support like
    /// the fuzzy PD's): summed, they are the positional PID [4.34] run on the same errors,
    /// and `reset` starts both afresh.
    #[test]
    fn the_pid_increments_sum_to_the_positional_pid() {
        let p = dany_core::control::PidParams::new(0.6, 2.0, 0.004, 0.01);
        let mut law = WalkLaw::Pid(Pid::new(p).unwrap(), 0.0);
        for round in 0..2 {
            let mut reference = Pid::new(p).unwrap();
            let mut sum = 0.0;
            for k in 0..200 {
                let y = 0.01 * (0.07 * k as f64).sin() + 0.002 * round as f64;
                sum += law.increment(0.0, y).unwrap();
                let u = reference.step(0.0, y).unwrap();
                assert!(
                    (sum - u).abs() < 1e-12,
                    "tick {k}: Σ increments {sum}, PID {u}"
                );
            }
            law.reset();
        }
        let mut off = WalkLaw::Off;
        assert_eq!(off.increment(0.0, 0.01).unwrap(), 0.0);
    }

    #[test]
    fn the_default_walk_is_within_every_joint_limit_and_an_unreachable_one_is_flagged() {
        let sim = Simulation::dany_walker(SimConfig::default()).unwrap();
        let d = joint_demand(&WalkParams::DANY_WALKER, &sim, 0.01).unwrap();
        assert!(d.reachable.iter().all(|&r| r));
        assert_eq!(d.names[0], "left_hip_roll");
        assert_eq!(d.names[7], "right_knee");
        for (i, a) in d.angles.iter().enumerate() {
            for k in 0..10 {
                assert!(
                    a[k] >= d.lower[k] && a[k] <= d.upper[k],
                    "{} at {}",
                    d.names[k],
                    d.t[i]
                );
                assert!(d.velocities[i][k].abs() < d.velocity_limit[k]);
                assert!(d.torques[i][k].abs() < d.effort[k]);
            }
        }
        // Standing on both feet at the start, the knees carry the weight: a static torque
        // that bends them (not zero), the same on both sides.
        assert!(d.torques[0][2].abs() > 0.01);
        assert!((d.torques[0][2] - d.torques[0][7]).abs() < 1e-9);
        let tall = WalkParams {
            gait: GaitParams {
                hip_height: 0.215,
                ..WalkParams::DANY_WALKER.gait
            },
            ..WalkParams::DANY_WALKER
        };
        let d = joint_demand(&tall, &sim, 0.01).unwrap();
        let out = d
            .reachable
            .iter()
            .position(|&r| !r)
            .expect("out of reach somewhere");
        assert!(d.angles[out].iter().all(|a| a.is_nan()));
        assert!(d.torques[out].iter().all(|a| a.is_nan()));
        assert!(joint_demand(&WalkParams::DANY_WALKER, &sim, 0.0).is_err());
    }

    #[test]
    fn a_candidate_gait_is_disqualified_by_a_fall_missing_steps_distance_or_the_zmp() {
        let good = WalkReport {
            steps: 10,
            planned_steps: 10,
            distance: 0.26,
            planned_distance: 0.27,
            lateral_drift: 0.0,
            planned_lateral: 0.0,
            peak_speed_use: 0.0,
            peak_speed_joint: 0,
            peak_torque_use: 0.0,
            peak_torque_joint: 0,
            fell: false,
            fall_time: None,
            single_support_time: 8.0,
            single_support_inside_share: 0.99,
            min_margin: INSIDE_MARGIN,
            worst_margin: 0.004,
            worst_margin_all: 0.004,
            max_phi: 0.0,
            zmp_error_rms: 0.0,
            sim_time: 20.0,
            wall_time: 1.0,
            real_time_factor: 20.0,
            recovery_step: None,
        };
        assert_eq!(candidate_failure(&good), None);
        let why = |r: WalkReport| candidate_failure(&r).unwrap();
        let fell = WalkReport {
            fell: true,
            fall_time: Some(3.0),
            ..good
        };
        assert!(why(fell).starts_with("fell at t = 3.00 s"));
        assert!(why(WalkReport { steps: 7, ..good }).starts_with("took 7 of 10 steps"));
        // 15 % of 270 mm is 40.5 mm: 229 mm is out, 230 mm in.
        assert!(
            why(WalkReport {
                distance: 0.229,
                ..good
            })
            .starts_with("walked 229.0 mm")
        );
        assert_eq!(
            candidate_failure(&WalkReport {
                distance: 0.230,
                ..good
            }),
            None
        );
        let zmp = WalkReport {
            single_support_inside_share: 0.94,
            ..good
        };
        assert!(why(zmp).starts_with("ZMP criterion kept for 94.0 %"));
        // One step plans no distance: a little drift is no failure.
        let one = WalkReport {
            steps: 1,
            planned_steps: 1,
            distance: 0.004,
            planned_distance: 0.0,
            ..good
        };
        assert_eq!(candidate_failure(&one), None);
    }

    #[test]
    fn a_step_counts_only_if_its_swing_foot_left_the_ground() {
        let mut t = WalkTally::new();
        let ds = Phase::DoubleSupport;
        // Settle, then a single support whose swing foot drags (1 N) all along.
        t.phase(ds);
        t.phase(Phase::LeftSupport);
        t.swing_load(1.0);
        t.swing_load(0.5);
        t.phase(ds);
        assert_eq!(t.steps, 0);
        // The next one lifts at one tick.
        t.phase(Phase::RightSupport);
        t.swing_load(1.0);
        t.swing_load(0.0);
        t.phase(Phase::RightSupport);
        t.swing_load(2.0);
        t.phase(ds);
        assert_eq!(t.steps, 1);
        // A lift in one single support does not carry over to the next.
        t.phase(Phase::LeftSupport);
        t.swing_load(3.0);
        t.phase(ds);
        assert_eq!(t.steps, 1);
    }

    #[test]
    fn smoothstep_ends_and_middle() {
        assert_eq!(smoothstep(-1.0), 0.0);
        assert_eq!(smoothstep(0.5), 0.5);
        assert_eq!(smoothstep(2.0), 1.0);
    }

    #[test]
    fn stance_torques_equal_the_weight_above_each_joint() {
        // Single support on the left foot: the foot-side formula (gravity below the joint
        // plus the ground force under the COM) equals the moment of the weight of
        // everything above the joint (torso, the swing leg, the links between), by statics.
        let sim = Simulation::dany_walker(SimConfig::default()).unwrap();
        let c = WalkController::new(WalkParams::DANY_WALKER, &sim).unwrap();
        let g = c.plan();
        let t = g.step_start(0) + 0.3;
        let s = g.sample(t);
        assert_eq!(s.phase, Phase::LeftSupport);
        let geo = c.geometry;
        let l = geo.ik_world(Side::Left, &s.hip, &s.left_foot).unwrap();
        let r = geo.ik_world(Side::Right, &s.hip, &s.right_foot).unwrap();
        let (tl, tr) = c.static_torques(&s, &l, &r);
        let coms = c.mass.link_coms(&geo, &Vector3::zeros(), &l, &r);
        let m = c.mass.masses();
        let p = geo.points(Side::Left, &l);
        let grav = |i: usize| Vector3::new(0.0, 0.0, -m[i] * G);
        // Hip roll about x through the hip point: above it are the torso (0) and the
        // right leg (4, 5, 6).
        let above: f64 = [0, 4, 5, 6]
            .iter()
            .map(|&i| Vector3::x().dot(&(coms[i] - p.hip).cross(&grav(i))))
            .sum();
        assert!(
            (tl[HIP_ROLL] - above).abs() < 1e-9,
            "{} vs {above}",
            tl[HIP_ROLL]
        );
        // Knee about the thigh's y through the knee: torso, right leg, left thigh (1).
        let axis = p.thigh * Vector3::y();
        let above: f64 = [0, 1, 4, 5, 6]
            .iter()
            .map(|&i| axis.dot(&(coms[i] - p.knee).cross(&grav(i))))
            .sum();
        assert!((tl[KNEE] - above).abs() < 1e-9, "{} vs {above}", tl[KNEE]);
        // The crouched stance knee must push (negative torque on the shank, knee > 0).
        assert!(l[KNEE] > 0.0 && tl[KNEE] < 0.0);
        // The swing leg hangs: its knee holds only the shank and foot, a small torque.
        assert!(tr[KNEE].abs() < 0.5 * tl[KNEE].abs(), "{tr:?} {tl:?}");
    }

    #[test]
    fn support_weights_follow_the_zmp_set_point() {
        let sim = Simulation::dany_walker(SimConfig::default()).unwrap();
        let c = WalkController::new(WalkParams::DANY_WALKER, &sim).unwrap();
        let g = c.plan().cubic().unwrap();
        let w = c.support_weights(&g.sample(0.0));
        assert_eq!(w, [1.0, 0.0, 0.0]);
        let w = c.support_weights(&g.sample(g.step_start(0) + 0.1));
        assert!((w[1] - 1.0).abs() < 1e-12 && w[0].abs() < 1e-12);
        let w = c.support_weights(&g.sample(g.step_start(1) + 0.1));
        assert!((w[2] - 1.0).abs() < 1e-12);
        let single = WalkController::new(
            WalkParams {
                memory: BalanceMemory::Single,
                ..WalkParams::DANY_WALKER
            },
            &sim,
        )
        .unwrap();
        assert_eq!(
            single.support_weights(&g.sample(g.step_start(1) + 0.1)),
            [1.0, 0.0, 0.0]
        );
    }

    #[test]
    fn leg_joints_of_the_default_naming() {
        let j = LegJoints::find(&crate::JOINT_NAMES).unwrap();
        assert_eq!(j.left, [0, 1, 2, 3, 4]);
        assert_eq!(j.right, [5, 6, 7, 8, 9]);
        let e = LegJoints::find(&["left_hip_roll"]).unwrap_err().to_string();
        assert!(e.contains("left_hip_pitch"), "{e}");
    }
}
