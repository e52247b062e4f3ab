//! Walking in the 2D sagittal model (chapter section 5.6, Figure 5.21, in the x–z plane):
//! the same gait as the 3D walk ([`crate::walk::WalkParams::DANY_WALKER_GAIT`]), its cubic
//! hip and swing-foot trajectories \[4.55\]–\[4.61\] through the leg inverse kinematics,
//! driving the pitch joints (hip pitch, knee, ankle pitch) of the sagittal
//! [`PlanarSimulation`], with the gravity feed-forward of `crate::walk` (step 3 there).
//!
//! There is no lateral loop: in the sagittal plane the robot cannot fall sideways, so the
//! gait's lateral pelvis shift and the fuzzy PD on the roll joints (frozen in this model)
//! have nothing to act on. The gait's lateral coordinates are ignored: each sole is placed
//! straight under its hip point (hip roll 0).
//!
//! - [`SagittalWalkController`]: the per-tick controller (allocation-free);
//! - [`run_walk_sagittal`]: a whole walk, measured as a [`SagittalWalkReport`] (steps,
//!   distance vs planned, fall, the share of single support with the true ZMP at least
//!   2 mm inside the stance foot's support interval \[4.8\], worst margin, real-time
//!   factor), the same figures as the 3D [`crate::walk::WalkReport`].

use dany_core::kinematics::{
    ANKLE_PITCH, BipedMassModel, HIP_PITCH, KNEE, LegAngles, LegGeometry, Side,
};
use dany_core::trajectory::{Gait, GaitParams, GaitSample, Phase};
use nalgebra::Vector3;

use crate::controller::{ControlInput, Controller};
use crate::error::Result;
use crate::planar::{PlanarSimulation, Plane};
use crate::run::SimConfig;
use crate::sensing::MIN_FORCE;
use crate::walk::{INSIDE_MARGIN, WalkParams, WalkTally, foot_by_side, plan_phase, smoothstep};

/// Standard gravity used by the feed-forward \[m/s²\].
const G: f64 = 9.81;

/// The three sagittal joints of a leg, in this order: hip pitch, knee, ankle pitch.
const PITCH: [usize; 3] = [HIP_PITCH, KNEE, ANKLE_PITCH];

/// Indices of the pitch joints of each leg in the planar simulation's joint order, in the
/// order hip pitch, knee, ankle pitch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SagittalJoints {
    /// Left leg.
    pub left: [usize; 3],
    /// Right leg.
    pub right: [usize; 3],
}

impl SagittalJoints {
    /// Finds `left_hip_pitch`, `left_knee`, `left_ankle_pitch`, then `right_…` in `names`.
    ///
    /// Errors: [`crate::Error::Unknown`] naming the missing joint and the known ones.
    pub fn find(names: &[&str]) -> Result<Self> {
        let leg =
            |side: &str| -> Result<[usize; 3]> {
                let mut out = [0; 3];
                for (k, j) in ["hip_pitch", "knee", "ankle_pitch"].iter().enumerate() {
                    let n = format!("{side}_{j}");
                    out[k] = names.iter().position(|x| *x == n).ok_or_else(|| {
                        crate::Error::Unknown {
                            kind: "joint",
                            name: n.clone(),
                            known: names.join(", "),
                        }
                    })?;
                }
                Ok(out)
            };
        Ok(Self {
            left: leg("left")?,
            right: leg("right")?,
        })
    }
}

/// Settings of a sagittal walk: the gait and the feed-forward (no balance loop).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SagittalWalkParams {
    /// The gait (its lateral coordinates are not used in this plane).
    pub gait: GaitParams,
    /// Gain of the gravity feed-forward, in \[0, 2\] (0 off, 1 the full static torque).
    pub gravity_feedforward: f64,
    /// Time to move from the targets in force at the first tick to the gait's first pose,
    /// before the walk starts \[s\] (>= 0).
    pub settle: f64,
}

impl SagittalWalkParams {
    /// The default: the 3D walk's gait [`WalkParams::DANY_WALKER_GAIT`] (10 steps of 3 cm,
    /// T = 1.8 s, T_s = 0.8 s, hip at 0.19 m), full gravity feed-forward, 0.5 s settle: the
    /// same plan as [`WalkParams::DANY_WALKER`], so the two models compare one to one.
    pub const DANY_WALKER: SagittalWalkParams = SagittalWalkParams {
        gait: WalkParams::DANY_WALKER_GAIT,
        gravity_feedforward: 1.0,
        settle: 0.5,
    };

    /// Total time of the walk, settle included \[s\]. Errors: an invalid gait.
    pub fn duration(&self) -> Result<f64> {
        Ok(self.settle + Gait::new(self.gait)?.duration())
    }
}

impl Default for SagittalWalkParams {
    fn default() -> Self {
        Self::DANY_WALKER
    }
}

/// What the sagittal walk controller did on its last tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SagittalTick {
    /// Time in the gait (negative while settling) \[s\].
    pub gait_time: f64,
    /// Phase of the gait (double support while settling).
    pub phase: Phase,
    /// Index of the current step (`None` before the first lift-off).
    pub step: Option<usize>,
    /// The gait's forward ZMP reference \[m\] (world x of the plan).
    pub zmp_ref_x: f64,
}

/// The sagittal walking controller: gait + leg IK on the six pitch joints, with the
/// gravity feed-forward. [`Controller::tick`] allocates nothing.
#[derive(Debug, Clone)]
pub struct SagittalWalkController {
    params: SagittalWalkParams,
    gait: Gait,
    geometry: LegGeometry,
    mass: BipedMassModel,
    joints: SagittalJoints,
    /// Servo stiffness of each planar joint \[N·m/rad\].
    stiffness: Vec<f64>,
    start: Option<f64>,
    home: Vec<f64>,
    last: SagittalTick,
}

/// Static pitch torques \[N·m\] (hip pitch, knee, ankle pitch) that one leg's servos apply
/// to hold the pose `q` (pelvis upright at the origin) when the foot carries the vertical
/// force `load` \[N\] at forward position `cop_x` \[m\] (pelvis frame, on the sole): minus
/// the moment about +y, through each joint, of gravity on the links below it and of the
/// ground force. `coms` are the thigh, shank and foot centres of mass \[m\].
fn pitch_static_torques(
    geometry: &LegGeometry,
    mass: &BipedMassModel,
    side: Side,
    q: &LegAngles,
    coms: &[Vector3<f64>; 3],
    load: f64,
    cop_x: f64,
) -> [f64; 3] {
    let p = geometry.points(side, q);
    let points = [p.hip, p.knee, p.ankle];
    let masses = [mass.thigh_mass, mass.shank_mass, mass.foot_mass];
    let cop = Vector3::new(cop_x, p.sole.y, p.sole.z);
    let ground = Vector3::new(0.0, 0.0, load);
    let mut tau = [0.0; 3];
    for j in 0..3 {
        let mut m = (cop - points[j]).cross(&ground);
        for l in j..3 {
            m += (coms[l] - points[j]).cross(&Vector3::new(0.0, 0.0, -masses[l] * G));
        }
        tau[j] = -m.y;
    }
    tau
}

impl SagittalWalkController {
    /// A sagittal walk controller for `sim`'s robot (joint naming and leg geometry read
    /// from the model; the point masses of [`BipedMassModel::DANY_WALKER`] for the
    /// feed-forward, as in 3D).
    ///
    /// Errors: `sim` not in the sagittal plane, an invalid gait (named, with its range), a
    /// feed-forward gain outside \[0, 2\], settle < 0, missing joints.
    pub fn new(params: SagittalWalkParams, sim: &PlanarSimulation) -> Result<Self> {
        if sim.plane() != Plane::Sagittal {
            return Err(dany_core::Error::Invalid {
                parameter: "plane",
                message: "the sagittal walk needs a sagittal planar simulation: accepted Plane::Sagittal",
            }
            .into());
        }
        let gait = Gait::new(params.gait)?;
        let geometry = sim.robot().leg_geometry()?;
        let names = sim.joint_names();
        let joints = SagittalJoints::find(&names)?;
        dany_core::error::in_range(
            "gravity_feedforward",
            params.gravity_feedforward,
            dany_core::Interval::closed(0.0, 2.0),
        )?;
        dany_core::error::non_negative("settle", params.settle)?;
        let stiffness: Vec<f64> = sim
            .model()
            .joints
            .iter()
            .map(|j| j.servo.stiffness)
            .collect();
        let n = names.len();
        Ok(Self {
            params,
            gait,
            geometry,
            mass: BipedMassModel::DANY_WALKER,
            joints,
            stiffness,
            start: None,
            home: vec![0.0; n],
            last: SagittalTick {
                gait_time: -params.settle,
                phase: Phase::DoubleSupport,
                step: None,
                zmp_ref_x: 0.0,
            },
        })
    }

    /// The planned walk.
    pub fn gait(&self) -> &Gait {
        &self.gait
    }

    /// The settings.
    pub fn params(&self) -> &SagittalWalkParams {
        &self.params
    }

    /// What the last tick did.
    pub fn last_tick(&self) -> &SagittalTick {
        &self.last
    }

    /// Gait time \[s\] at simulated time `time` \[s\] (negative while settling).
    pub fn gait_time(&self, time: f64) -> f64 {
        time - self.start.unwrap_or(time) - self.params.settle
    }

    /// The five angles of each leg \[rad\] (left, right) of the plan at one gait sample,
    /// sagittal: each sole at the gait's forward and vertical position relative to the
    /// pelvis, straight under its hip point (so both roll angles are 0). Allocation-free.
    ///
    /// Errors: an unreachable foot ([`dany_core::Error::Unreachable`]).
    pub fn leg_angles(&self, s: &GaitSample) -> Result<(LegAngles, LegAngles)> {
        let g = &self.geometry;
        let rel = |side: Side, foot: &Vector3<f64>| {
            Vector3::new(foot.x - s.hip.x, side.sign() * g.hip_y, foot.z - s.hip.z)
        };
        let l = g.ik(Side::Left, &rel(Side::Left, &s.left_foot))?;
        let r = g.ik(Side::Right, &rel(Side::Right, &s.right_foot))?;
        Ok((l, r))
    }

    /// The vertical load on the left foot as a share of the weight, in \[0, 1\]: 1 on the
    /// left foot, 0 on the right, and in double support the split that puts the ground
    /// force under the centre of mass `com_x` along x (statics, lever rule between the two
    /// soles at `sole_l_x`, `sole_r_x` \[m\]; half and half when they are level).
    fn left_share(phase: Phase, com_x: f64, sole_l_x: f64, sole_r_x: f64) -> f64 {
        match phase {
            Phase::LeftSupport => 1.0,
            Phase::RightSupport => 0.0,
            Phase::DoubleSupport => {
                let d = sole_l_x - sole_r_x;
                if d.abs() < 1e-3 {
                    0.5
                } else {
                    ((com_x - sole_r_x) / d).clamp(0.0, 1.0)
                }
            }
        }
    }

    /// The static pitch torques of the planned pose \[N·m\] (left, right; hip pitch, knee,
    /// ankle pitch), pelvis upright: the weight on the stance foot under the centre of mass
    /// in single support; in double support shared by the lever rule along x, each foot's
    /// load under its own sole point (under the COM when the feet are level).
    pub fn static_torques(
        &self,
        s: &GaitSample,
        l: &LegAngles,
        r: &LegAngles,
    ) -> ([f64; 3], [f64; 3]) {
        let zero = Vector3::zeros();
        let coms = self.mass.link_coms(&self.geometry, &zero, l, r);
        let masses = self.mass.masses();
        let mut com_x = 0.0;
        for i in 0..coms.len() {
            com_x += coms[i].x * masses[i];
        }
        com_x /= self.mass.total_mass();
        let weight = self.mass.total_mass() * G;
        let (xl, xr) = (s.left_foot.x - s.hip.x, s.right_foot.x - s.hip.x);
        let share = Self::left_share(s.phase, com_x, xl, xr);
        let level = s.phase == Phase::DoubleSupport && (xl - xr).abs() < 1e-3;
        let (cl, cr) = match s.phase {
            Phase::DoubleSupport if !level => (xl, xr),
            _ => (com_x, com_x),
        };
        let tl = pitch_static_torques(
            &self.geometry,
            &self.mass,
            Side::Left,
            l,
            &[coms[1], coms[2], coms[3]],
            share * weight,
            cl,
        );
        let tr = pitch_static_torques(
            &self.geometry,
            &self.mass,
            Side::Right,
            r,
            &[coms[4], coms[5], coms[6]],
            (1.0 - share) * weight,
            cr,
        );
        (tl, tr)
    }

    /// The planned pitch targets \[rad\] (left, right; hip pitch, knee, ankle pitch) at one
    /// gait sample, with the gravity feed-forward: each target offset by its static torque
    /// over its servo's stiffness. Allocation-free.
    pub fn planned_targets(&self, s: &GaitSample) -> Result<([f64; 3], [f64; 3])> {
        let (l, r) = self.leg_angles(s)?;
        let mut tl = [l[HIP_PITCH], l[KNEE], l[ANKLE_PITCH]];
        let mut tr = [r[HIP_PITCH], r[KNEE], r[ANKLE_PITCH]];
        let ff = self.params.gravity_feedforward;
        if ff > 0.0 {
            let (ql, qr) = self.static_torques(s, &l, &r);
            for k in 0..3 {
                tl[k] += ff * ql[k] / self.stiffness[self.joints.left[k]];
                tr[k] += ff * qr[k] / self.stiffness[self.joints.right[k]];
            }
        }
        Ok((tl, tr))
    }
}

impl Controller for SagittalWalkController {
    fn reset(&mut self) {
        self.start = None;
    }

    fn tick(&mut self, input: &ControlInput<'_>, targets: &mut [f64]) -> Result<()> {
        if self.start.is_none() {
            self.start = Some(input.time);
            let n = self.home.len().min(input.joint_targets.len());
            self.home[..n].copy_from_slice(&input.joint_targets[..n]);
        }
        let t = self.gait_time(input.time);
        let s = self.gait.sample(t.max(0.0));
        let (l, r) = self.planned_targets(&s)?;
        let blend = if self.params.settle > 0.0 && t < 0.0 {
            smoothstep(1.0 + t / self.params.settle)
        } else {
            1.0
        };
        for (q, idx) in [(&l, &self.joints.left), (&r, &self.joints.right)] {
            for k in 0..PITCH.len() {
                let h = self.home[idx[k]];
                targets[idx[k]] = h + blend * (q[k] - h);
            }
        }
        self.last = SagittalTick {
            gait_time: t,
            phase: if t < 0.0 {
                Phase::DoubleSupport
            } else {
                s.phase
            },
            step: if t < 0.0 { None } else { s.step },
            zmp_ref_x: s.zmp_ref.x,
        };
        Ok(())
    }
}

/// What a sagittal walk measured: the figures of the 3D [`crate::walk::WalkReport`] that
/// exist in this plane. Margins are those of the TRUE ZMP (the centre of pressure of the
/// true contact forces) along x, positive inside \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SagittalWalkReport {
    /// Steps completed: single-support phases whose swing foot came down without a fall.
    pub steps: usize,
    /// Steps planned.
    pub planned_steps: usize,
    /// Forward distance covered by the feet (the mean of the contact points, end minus
    /// start) \[m\].
    pub distance: f64,
    /// Planned forward distance, (N − 1)·L_s \[m\] (as in 3D).
    pub planned_distance: f64,
    /// Whether the robot fell.
    pub fell: bool,
    /// When it fell \[s\] (simulated time).
    pub fall_time: Option<f64>,
    /// Time spent in planned single support \[s\].
    pub single_support_time: f64,
    /// Share of the single-support ticks with the true ZMP at least `min_margin` inside
    /// the stance foot's support interval (−x_a, x_b) \[4.8\] (heel to toe contact).
    pub single_support_inside_share: f64,
    /// The margin that counts as inside \[m\] (2 mm, [`INSIDE_MARGIN`]).
    pub min_margin: f64,
    /// Smallest true-ZMP margin in the stance foot's interval in single support \[m\]
    /// (−∞ if it had no ZMP).
    pub worst_margin: f64,
    /// Smallest true-ZMP margin over the whole walk, in the span of the loaded contacts
    /// \[m\].
    pub worst_margin_all: f64,
    /// RMS of the true ZMP's distance from the gait's forward ZMP reference in single
    /// support \[m\].
    pub zmp_error_rms: f64,
    /// Largest |torso pitch| over the walk \[rad\].
    pub max_torso_pitch: f64,
    /// Simulated time \[s\].
    pub sim_time: f64,
    /// Wall-clock time \[s\].
    pub wall_time: f64,
    /// Simulated time / wall time.
    pub real_time_factor: f64,
}

/// The true ZMP's forward position \[m\] and its margin \[m\] in the support interval
/// \[4.8\] of the foot `stance` (index in the model's feet; its heel-to-toe span of
/// contacts), or, with `stance = None`, in the span of the contacts carrying load; positive
/// inside. `None` without vertical load. Allocation-free.
pub fn sagittal_true_margin(sim: &PlanarSimulation, stance: Option<usize>) -> Option<(f64, f64)> {
    let z = sim.true_zmp()?[0];
    let model = sim.model();
    let forces = sim.true_sensor_forces();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, p) in sim.sensor_positions().iter().enumerate() {
        let counts = match stance {
            Some(f) => model.sensors[i].foot == f,
            None => forces[i] > MIN_FORCE,
        };
        if counts {
            lo = lo.min(p[0]);
            hi = hi.max(p[0]);
        }
    }
    if !(hi >= lo) {
        return Some((z, f64::NEG_INFINITY));
    }
    Some((z, (z - lo).min(hi - z)))
}

fn contacts_mean_x(sim: &PlanarSimulation) -> f64 {
    let p = sim.sensor_positions();
    p.iter().map(|s| s[0]).sum::<f64>() / p.len().max(1) as f64
}

/// Index of the foot of `side` in the model's feet (by the foot link's name starting with
/// `left`/`right`; [`crate::model::Robot::feet`] order left, right otherwise).
fn foot_index(sim: &PlanarSimulation, side: Side) -> usize {
    foot_by_side(sim.model().feet.iter().map(|f| f.name.as_str()), side)
}

/// Walks `params` on the sagittal `sim` (from its current state) to the end of the gait,
/// ticking the [`SagittalWalkController`] at the controller period and reading the true
/// ZMP margin after every tick. `progress` gets the fraction done after every tick (false
/// stops).
///
/// Errors: those of [`SagittalWalkController::new`] and of the simulation.
pub fn run_walk_sagittal(
    sim: &mut PlanarSimulation,
    params: &SagittalWalkParams,
    mut progress: Option<&mut dyn FnMut(f64) -> bool>,
) -> Result<SagittalWalkReport> {
    let wall = std::time::Instant::now();
    let mut c = SagittalWalkController::new(*params, sim)?;
    let duration = params.duration()?;
    let period = sim.config().control_period;
    let t_begin = sim.time();
    let end = t_begin + duration;
    let start_x = contacts_mean_x(sim);
    let feet = [foot_index(sim, Side::Left), foot_index(sim, Side::Right)];
    let mut report = SagittalWalkReport {
        steps: 0,
        planned_steps: params.gait.steps,
        distance: 0.0,
        planned_distance: (params.gait.steps as f64 - 1.0) * params.gait.step_length,
        fell: false,
        fall_time: None,
        single_support_time: 0.0,
        single_support_inside_share: 0.0,
        min_margin: INSIDE_MARGIN,
        worst_margin: f64::INFINITY,
        worst_margin_all: f64::INFINITY,
        zmp_error_rms: 0.0,
        max_torso_pitch: 0.0,
        sim_time: 0.0,
        wall_time: 0.0,
        real_time_factor: 0.0,
    };
    let mut tally = WalkTally::new();
    while sim.time() < end - 1e-9 {
        let stats = sim.run(period, &mut c, None)?;
        let tick = *c.last_tick();
        // The state is read at the end of the tick: so is the phase it is judged by.
        let phase = plan_phase(|t| c.gait().sample(t), c.gait_time(sim.time()));
        if !stats.fell {
            tally.phase(phase);
        }
        let all = sagittal_true_margin(sim, None).map_or(f64::NEG_INFINITY, |m| m.1);
        tally.margin_all(all);
        report.max_torso_pitch = report.max_torso_pitch.max(sim.imu().pitch.abs());
        if let Some(side) = phase.stance() {
            let (foot, swing) = match side {
                Side::Left => (feet[0], feet[1]),
                Side::Right => (feet[1], feet[0]),
            };
            tally.swing_load(sim.true_foot_load(swing));
            let (m, z) = match sagittal_true_margin(sim, Some(foot)) {
                Some((z, m)) => (m, Some(z)),
                None => (f64::NEG_INFINITY, None),
            };
            tally.single_support(m, z.map(|z| z - tick.zmp_ref_x));
        }
        if tally.stop(stats.fell, sim.time(), t_begin, duration, &mut progress) {
            break;
        }
    }
    report.distance = contacts_mean_x(sim) - start_x;
    let s = tally.finish(period, t_begin, sim.time(), wall);
    report.steps = tally.steps;
    report.fell = tally.fall_time.is_some();
    report.fall_time = tally.fall_time;
    report.worst_margin = s.worst_margin;
    report.worst_margin_all = tally.worst_margin_all;
    if report.worst_margin_all == f64::INFINITY {
        // No tick was taken: no margin was ever measured.
        report.worst_margin_all = f64::NEG_INFINITY;
    }
    report.single_support_time = s.single_support_time;
    report.single_support_inside_share = s.single_support_inside_share;
    report.zmp_error_rms = s.zmp_error_rms;
    report.sim_time = s.sim_time;
    report.wall_time = s.wall_time;
    report.real_time_factor = s.real_time_factor;
    Ok(report)
}

/// Builds the default robot's sagittal model with `config` and walks `params` on it;
/// returns the report and the simulation (for its log).
///
/// Errors: those of [`PlanarSimulation::dany_walker`] and [`run_walk_sagittal`].
pub fn walk_sagittal_dany_walker(
    config: SimConfig,
    params: &SagittalWalkParams,
    progress: Option<&mut dyn FnMut(f64) -> bool>,
) -> Result<(SagittalWalkReport, PlanarSimulation)> {
    let mut sim = PlanarSimulation::dany_walker(Plane::Sagittal, config)?;
    let report = run_walk_sagittal(&mut sim, params, progress)?;
    Ok((report, sim))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joints_of_the_sagittal_model() {
        let sim = PlanarSimulation::dany_walker(Plane::Sagittal, SimConfig::default()).unwrap();
        let j = SagittalJoints::find(&sim.joint_names()).unwrap();
        assert_eq!(j.left, [0, 1, 2]);
        assert_eq!(j.right, [3, 4, 5]);
        let e = SagittalJoints::find(&["left_hip_pitch"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("left_knee"), "{e}");
    }

    #[test]
    fn lever_rule_in_double_support() {
        let s = SagittalWalkController::left_share;
        assert_eq!(s(Phase::LeftSupport, 0.3, 0.0, 0.0), 1.0);
        assert_eq!(s(Phase::RightSupport, 0.3, 0.0, 0.0), 0.0);
        assert_eq!(s(Phase::DoubleSupport, 0.0, 0.0, 0.0), 0.5);
        // COM a quarter of the way from the right sole to the left one: a quarter of the
        // weight on the left foot.
        assert!((s(Phase::DoubleSupport, 0.01, 0.04, 0.0) - 0.25).abs() < 1e-12);
        assert_eq!(s(Phase::DoubleSupport, 0.09, 0.04, 0.0), 1.0);
    }

    #[test]
    fn stance_pitch_torques_equal_the_weight_above_each_joint() {
        // Single support on the left foot with the ground force under the COM: the
        // foot-side moment (ground force and the links below) equals the moment of the
        // weight of everything above the joint (statics).
        let sim = PlanarSimulation::dany_walker(Plane::Sagittal, SimConfig::default()).unwrap();
        let c = SagittalWalkController::new(SagittalWalkParams::DANY_WALKER, &sim).unwrap();
        let g = *c.gait();
        let s = g.sample(g.step_start(0) + 0.3);
        assert_eq!(s.phase, Phase::LeftSupport);
        let (l, r) = c.leg_angles(&s).unwrap();
        assert_eq!(l[0], 0.0);
        assert!(l[4].abs() < 1e-15 && r[0].abs() < 1e-15);
        let (tl, tr) = c.static_torques(&s, &l, &r);
        let coms = c.mass.link_coms(&c.geometry, &Vector3::zeros(), &l, &r);
        let m = c.mass.masses();
        let p = c.geometry.points(Side::Left, &l);
        let above = |pt: Vector3<f64>, links: &[usize]| -> f64 {
            links
                .iter()
                .map(|&i| (coms[i] - pt).cross(&Vector3::new(0.0, 0.0, -m[i] * G)).y)
                .sum()
        };
        assert!((tl[0] - above(p.hip, &[0, 4, 5, 6])).abs() < 1e-9);
        assert!((tl[1] - above(p.knee, &[0, 1, 4, 5, 6])).abs() < 1e-9);
        assert!((tl[2] - above(p.ankle, &[0, 1, 2, 4, 5, 6])).abs() < 1e-9);
        // The crouched stance knee pushes; the swing knee holds only shank and foot.
        assert!(l[KNEE] > 0.0 && tl[1] < 0.0);
        assert!(tr[1].abs() < 0.5 * tl[1].abs(), "{tr:?} {tl:?}");
    }

    #[test]
    fn the_frontal_plane_is_rejected() {
        let sim = PlanarSimulation::dany_walker(Plane::Frontal, SimConfig::default()).unwrap();
        let e = SagittalWalkController::new(SagittalWalkParams::DANY_WALKER, &sim)
            .unwrap_err()
            .to_string();
        assert!(e.contains("plane") && e.contains("Sagittal"), "{e}");
    }
}
