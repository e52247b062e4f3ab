//! The balance loop of the Dany walker (chapter section 5.5, Figure 5.15): a controller
//! of the lateral ZMP driving the hip-roll and ankle-roll servos.
//!
//! Measured signal ([`LateralSignal`]): the combined centre of pressure of the six foot
//! sensors \[4.9\] in the frame of the feet (the default), or the chapter's lateral total
//! P_ZMP1 − P_ZMP2 \[4.10\] (erratum E5: each foot's coordinate points outward, so
//! leaning left gives a positive total), which is undefined as soon as one foot unloads;
//! set point 0 when standing. The correction φ [rad] is applied to both
//! legs as a parallelogram, hip_roll = home + φ and ankle_roll = home − φ, which keeps the
//! feet flat and the pelvis parallel to the floor (correcting hips or ankles alone failed in
//! a soft-servo prototype of this loop). φ > 0 rolls the legs so the pelvis, and with it
//! the centre of mass, moves to the right (−y): it lowers the lateral total.
//!
//! With [`VerticalTorso`] the robot does what Figure 5.15 draws instead: it keeps its torso
//! vertical on the rolling floor by rolling the ankles with the floor and shortening the
//! uphill leg (the leg inverse kinematics), and φ moves the pelvis sideways over the feet.
//!
//! The laws: the incremental fuzzy PD accumulated into φ within ±`phi_limit` (erratum E7:
//! the output is an increment; clamping the accumulated command means no wind-up), a PID
//! with anti-windup as the baseline, or none (joints held at home).

use dany_core::control::{Pid, PidParams};
use dany_core::fuzzy::{FuzzyPdActuator, FuzzyPdParams};
use dany_core::kinematics::{LegAngles, LegGeometry, Side};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use crate::controller::{ControlInput, Controller};
use crate::error::Result;

/// Which law drives the roll joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BalanceLaw {
    /// No balance control: the roll joints hold their home targets.
    Off,
    /// The incremental fuzzy PD (section 5.5.4).
    FuzzyPd(FuzzyPdParams),
    /// A PID baseline \[4.34\] whose output is φ itself.
    Pid(PidParams),
}

impl BalanceLaw {
    /// A short name for reports ("off", "fuzzy_pd", "pid").
    pub fn name(&self) -> &'static str {
        match self {
            Self::Off => "off",
            Self::FuzzyPd(_) => "fuzzy_pd",
            Self::Pid(_) => "pid",
        }
    }
}

#[derive(Debug, Clone)]
enum LawState {
    Off,
    Fuzzy(FuzzyPdActuator),
    Pid(Pid),
}

/// Indices of the roll joints in the actuated-joint order: (hip roll, ankle roll) of the
/// left and right legs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RollJoints {
    /// Left and right hip roll.
    pub hip: [usize; 2],
    /// Left and right ankle roll.
    pub ankle: [usize; 2],
}

impl RollJoints {
    /// Finds the roll joints of the default naming (`left_hip_roll`, …) in `names`.
    pub fn find(names: &[&str]) -> Result<Self> {
        let find = |n: &str| -> Result<usize> {
            names
                .iter()
                .position(|x| *x == n)
                .ok_or_else(|| crate::Error::Unknown {
                    kind: "joint",
                    name: n.to_string(),
                    known: names.join(", "),
                })
        };
        Ok(Self {
            hip: [find("left_hip_roll")?, find("right_hip_roll")?],
            ankle: [find("left_ankle_roll")?, find("right_ankle_roll")?],
        })
    }
}

/// Which lateral ZMP the balance loop measures.
#[derive(Debug, Clone, PartialEq)]
pub enum LateralSignal {
    /// The chapter's lateral total P_ZMP1 − P_ZMP2 \[4.10\]: defined only while both
    /// feet carry load (it cannot see a weight shift onto one foot).
    LateralTotal,
    /// The combined centre of pressure of all the sensors \[4.9\], lateral coordinate
    /// in the frame of the feet (origin midway between them): `sensor_y[i]` is sensor i's
    /// lateral position in that frame [m]. Defined whenever the robot stands on its feet.
    CombinedCop {
        /// Lateral position of each sensor relative to the feet's midpoint [m].
        sensor_y: Vec<f64>,
    },
}

impl LateralSignal {
    /// The combined signal for the sensors of `sim` at its current pose (the feet's
    /// midpoint taken from the mean of the sensor positions).
    pub fn combined_for(sim: &crate::Simulation) -> Self {
        Self::CombinedCop {
            sensor_y: Self::sensor_lateral(sim),
        }
    }

    /// Each sensor's lateral position relative to the feet's midpoint (the mean of the
    /// sensor positions) at the current pose of `sim` \[m\].
    pub fn sensor_lateral(sim: &crate::Simulation) -> Vec<f64> {
        let p = sim.sensor_positions();
        let mid = p.iter().map(|s| s[1]).sum::<f64>() / p.len().max(1) as f64;
        p.iter().map(|s| s[1] - mid).collect()
    }

    /// The measurement from one controller input (None: no load).
    pub fn measure(&self, input: &ControlInput<'_>) -> Option<f64> {
        match self {
            Self::LateralTotal => input.lateral_total,
            Self::CombinedCop { .. } => self.measure_forces(input.sensor_forces),
        }
    }

    /// The combined centre of pressure's lateral coordinate \[m\] from the sensor readings
    /// `forces` \[N\] alone (None: below [`crate::sensing::MIN_FORCE`] of total load, a
    /// reading not finite, or the [`Self::LateralTotal`] signal, which needs each foot's
    /// centre of pressure).
    pub fn measure_forces(&self, forces: &[f64]) -> Option<f64> {
        match self {
            Self::LateralTotal => None,
            Self::CombinedCop { sensor_y } => {
                dany_core::zmp::centre_of_pressure(forces, sensor_y, crate::sensing::MIN_FORCE).ok()
            }
        }
    }
}

/// A torso (IMU) term added to the ZMP law's correction (not in the chapter): φ = φ_zmp − (`roll_gain`·roll + `rate_gain`·ω_x), with roll the
/// torso's roll from vertical \[rad\] and ω_x the gyroscope's roll rate \[rad/s\].
///
/// Why it helps: with both feet flat the parallelogram keeps the pelvis parallel to the
/// floor, so the torso roll measures the floor tilt (plus any tipping of the whole robot).
/// `roll_gain` = 1 would put the legs vertical in the world at once, which the ZMP loop alone
/// reaches only through a rate-limited integrator (and the centre of pressure is a
/// non-minimum-phase output of the centre-of-mass shift, so that integrator cannot be
/// fast). The ZMP law then only trims the remainder.
///
/// Tuned values ([`IMU_TUNED`]): roll_gain 0.8 (1.0 survives the same tilts but makes the
/// robot weaker than held joints against pushes: while the whole robot tips on a foot
/// edge, moving the pelvis back pushes the feet the other way), rate_gain 0.03 s (damps
/// the rocking when the floor stops; 0.1 falls at 10°, a negative gain weakens pushes).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ImuFeedback {
    /// Gain on the torso roll \[rad/rad\] (0: off).
    pub roll_gain: f64,
    /// Gain on the torso roll rate \[rad·s/rad\] (0: off).
    pub rate_gain: f64,
}

impl ImuFeedback {
    /// No IMU term.
    pub const OFF: Self = Self {
        roll_gain: 0.0,
        rate_gain: 0.0,
    };

    /// Checks the gains (finite).
    pub fn validate(&self) -> Result<()> {
        dany_core::error::finite("imu roll_gain", self.roll_gain)?;
        dany_core::error::finite("imu rate_gain", self.rate_gain)?;
        Ok(())
    }

    /// The term −(roll_gain·roll + rate_gain·ω_x) \[rad\] for one IMU reading; 0 for a
    /// reading that gives no finite term (the loop then runs on the ZMP alone).
    pub fn correction(&self, imu: &crate::controller::Imu) -> f64 {
        let term = -(self.roll_gain * imu.roll + self.rate_gain * imu.angular_velocity[0]);
        if term.is_finite() { term } else { 0.0 }
    }
}

/// Keeping the torso vertical on a floor that rolls (Figure 5.15 as the chapter draws it).
///
/// Each tick the floor's roll is estimated from what the robot measures, with the feet
/// flat on the floor: the torso's orientation (IMU) composed with each foot's orientation
/// relative to the pelvis (forward kinematics of the measured joint angles), the roll of
/// that product averaged over both feet, low-passed with `filter_time` and rate-limited
/// to `max_rate` (a robot tipping over a foot's edge turns its feet too, faster than a
/// floor; following it would roll the ankles with the fall). The legs then put
/// the soles where a level pelvis finds them on a floor rolled by the estimate: the feet,
/// which keep their distance along the floor, are `2·y·cos α` apart across and `2·y·sin α`
/// apart in height (the uphill leg shortened by all of it; the downhill ankle kept at its
/// home height, the home pose being within millimetres of full stretch; the pelvis sinks,
/// and sinks further if a leg is still out of reach), each sole rolled by α (ankle roll with
/// the floor), through [`LegGeometry::ik_rolled`]; the change from the home pose's angles is
/// added to the home targets. The balance law's φ no longer rolls the legs as a
/// parallelogram: it moves the pelvis sideways over the feet by `H·sin φ` (H the home
/// hip-to-sole height, 1.16 times the parallelogram's hip-to-ankle lever on the default
/// robot), without tilting the pelvis when the legs differ in length.
///
/// The joint ranges are the limit: the ankle roll carries the floor angle plus the hip roll
/// of the narrowing stance (about 6° at a 25° floor), so the ankle roll's range (±0.5 rad on
/// the default robot) binds first: the uphill ankle's target passes its stop from about 23°,
/// where φ's sideways shift and the servo's stop take up the rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalTorso {
    /// Time constant of the first-order low-pass filter on the floor-roll estimate \[s\]
    /// (0: unfiltered).
    pub filter_time: f64,
    /// Largest rate of change of the floor-roll estimate \[rad/s\] (> 0).
    pub max_rate: f64,
}

impl VerticalTorso {
    /// The tuned filter: 20 ms, at most 0.5 rad/s (29°/s, above the 25°/s of a ±25° tilt
    /// with 1 s ramps). The rate limit is what tells a rolling floor from a push: a robot
    /// tipping over a foot's edge turns its feet faster, and rolling the ankles with it
    /// speeds the fall (a 50 ms push survived: 0.19 N·s unlimited, 0.29 N·s at 0.5 rad/s,
    /// 0.34 N·s at 0.45 rad/s, with φ held).
    pub const TUNED: Self = Self {
        filter_time: 0.02,
        max_rate: 0.5,
    };

    /// Checks the filter time (finite, in \[0, 10\] \[s\]) and the rate (finite, > 0).
    pub fn validate(&self) -> Result<()> {
        dany_core::error::in_range(
            "filter_time",
            self.filter_time,
            dany_core::Interval::closed(0.0, 10.0),
        )?;
        dany_core::error::positive("max_rate", self.max_rate)?;
        dany_core::error::finite("max_rate", self.max_rate)?;
        Ok(())
    }
}

/// The running state of [`VerticalTorso`] inside a [`BalanceController`].
#[derive(Debug, Clone)]
struct Posture {
    settings: VerticalTorso,
    geometry: LegGeometry,
    legs: [[usize; 5]; 2],
    /// The home sole points in the pelvis frame (left, right) \[m\].
    home_sole: [Vector3<f64>; 2],
    /// The inverse kinematics of the home soles, flat: the reference of the changes.
    home_ik: [LegAngles; 2],
    /// Home hip-to-sole height \[m\] (the lever of φ).
    height: f64,
    /// The floor-roll estimate \[rad\] (None before the first tick).
    floor_roll: Option<f64>,
}

impl Posture {
    fn new(
        settings: VerticalTorso,
        geometry: LegGeometry,
        legs: [[usize; 5]; 2],
        home: &[f64],
    ) -> Result<Self> {
        settings.validate()?;
        let mut home_sole = [Vector3::zeros(); 2];
        let mut home_ik = [[0.0; 5]; 2];
        for (k, side) in [Side::Left, Side::Right].into_iter().enumerate() {
            let q: LegAngles = core::array::from_fn(|j| home[legs[k][j]]);
            home_sole[k] = geometry.fk(side, &q).position;
            home_ik[k] = geometry.ik_rolled(side, &home_sole[k], 0.0)?;
        }
        let height = -0.5 * (home_sole[0].z + home_sole[1].z);
        Ok(Self {
            settings,
            geometry,
            legs,
            home_sole,
            home_ik,
            height,
            floor_roll: None,
        })
    }

    /// The floor's roll \[rad\] as the feet measure it: torso orientation × each foot's
    /// orientation in the pelvis frame (measured joints), the roll of the product, averaged.
    fn measure_floor_roll(&self, input: &ControlInput<'_>) -> Option<f64> {
        let [w, x, y, z] = input.imu.orientation;
        let torso =
            UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)).to_rotation_matrix();
        let mut sum = 0.0;
        for (k, side) in [Side::Left, Side::Right].into_iter().enumerate() {
            let q: LegAngles = core::array::from_fn(|j| input.joint_positions[self.legs[k][j]]);
            let foot = torso.matrix() * self.geometry.fk(side, &q).rotation;
            sum += dany_core::math::atan2(foot[(2, 1)], foot[(2, 2)]);
        }
        let roll = 0.5 * sum;
        roll.is_finite().then_some(roll)
    }

    /// Updates the estimate from one tick's measurement.
    fn update(&mut self, input: &ControlInput<'_>) {
        let Some(measured) = self.measure_floor_roll(input) else {
            return;
        };
        let tau = self.settings.filter_time;
        self.floor_roll = Some(match self.floor_roll {
            Some(prev) => {
                let filtered = if tau > 0.0 {
                    prev + input.period / (tau + input.period) * (measured - prev)
                } else {
                    measured
                };
                // A floor turns slowly; a robot tipping over a foot's edge turns its feet fast.
                let step = self.settings.max_rate * input.period;
                prev + (filtered - prev).clamp(-step, step)
            }
            None => measured,
        });
    }

    /// Writes the leg targets for the current estimate and a sideways pelvis correction φ
    /// \[rad\] into `targets`. An unreachable pose leaves the targets as they are.
    fn apply(&self, home: &[f64], phi: f64, targets: &mut [f64]) {
        let alpha = self.floor_roll.unwrap_or(0.0);
        let (c, s) = (dany_core::math::cos(alpha), dany_core::math::sin(alpha));
        // The feet keep their distance along the floor: across c·(2y), in height s·(2y).
        let half = 0.5 * (self.home_sole[0].y - self.home_sole[1].y);
        let mid_y = 0.5 * (self.home_sole[0].y + self.home_sole[1].y);
        // φ > 0 moves the pelvis toward −y over the feet: the feet move +y in its frame.
        let shift = self.height * dany_core::math::sin(phi);
        // The downhill ankle stays at its home height under the pelvis (the home pose is
        // within a few millimetres of full stretch): a rolled sole is h·cos α below its
        // ankle, not h, and the uphill foot is 2y·sin α higher. The pelvis sinks by both.
        let sink = self.geometry.ankle_height * (1.0 - c) + half * s.abs();
        let mut legs = [[0.0; 5]; 2];
        // Still out of reach (a large φ on top): sink the pelvis by the excess, once.
        let mut extra = 0.0;
        for _attempt in 0..2 {
            let mut excess: f64 = 0.0;
            for (k, side) in [Side::Left, Side::Right].into_iter().enumerate() {
                let sign = side.sign();
                let foot = Vector3::new(
                    self.home_sole[k].x,
                    mid_y + sign * half * c + shift,
                    self.home_sole[k].z + sign * half * s + sink + extra,
                );
                match self.geometry.ik_rolled(side, &foot, alpha) {
                    Ok(q) => legs[k] = q,
                    Err(dany_core::Error::Unreachable { excess: e, .. }) => excess = excess.max(e),
                    Err(_) => return,
                }
            }
            if excess == 0.0 {
                for k in 0..2 {
                    for j in 0..5 {
                        let i = self.legs[k][j];
                        targets[i] = home[i] + (legs[k][j] - self.home_ik[k][j]);
                    }
                }
                return;
            }
            extra += excess + 1e-4;
        }
    }
}

/// The balance controller: tracks a lateral ZMP set point with the roll joints.
#[derive(Debug, Clone)]
pub struct BalanceController {
    state: LawState,
    joints: RollJoints,
    signal: LateralSignal,
    home: Vec<f64>,
    /// Set point of the lateral total [m] (0 standing).
    pub setpoint: f64,
    phi: f64,
    phi_law: f64,
    phi_limit: f64,
    imu: ImuFeedback,
    posture: Option<Posture>,
    recovery: Option<crate::recovery::RecoveryStep>,
}

impl BalanceController {
    /// A balance controller around the `home` targets [rad] (all actuated joints), with φ
    /// kept in ±`phi_limit` [rad] (> 0).
    pub fn new(
        law: BalanceLaw,
        joints: RollJoints,
        signal: LateralSignal,
        home: &[f64],
        phi_limit: f64,
    ) -> Result<Self> {
        dany_core::error::positive("phi_limit", phi_limit)?;
        let state = match law {
            BalanceLaw::Off => LawState::Off,
            BalanceLaw::FuzzyPd(p) => {
                LawState::Fuzzy(FuzzyPdActuator::new(p, 0.0, -phi_limit, phi_limit)?)
            }
            BalanceLaw::Pid(p) => LawState::Pid(Pid::new(p.with_limits(-phi_limit, phi_limit))?),
        };
        Ok(Self {
            state,
            joints,
            signal,
            home: home.to_vec(),
            setpoint: 0.0,
            phi: 0.0,
            phi_law: 0.0,
            phi_limit,
            imu: ImuFeedback::OFF,
            posture: None,
            recovery: None,
        })
    }

    /// The same controller with a recovery step (see [`crate::recovery`]): standing, the
    /// law runs; when the capture point leaves the feet, the step takes the legs over.
    pub fn with_recovery_step(mut self, step: crate::recovery::RecoveryStep) -> Self {
        self.recovery = Some(step);
        self
    }

    /// The recovery step, if the controller has one.
    pub fn recovery_step(&self) -> Option<&crate::recovery::RecoveryStep> {
        self.recovery.as_ref()
    }

    /// The same controller keeping the torso vertical (see [`VerticalTorso`]): `geometry`
    /// the robot's legs, `legs` the indices of each leg's five joints (left, right, in the
    /// order of [`LegAngles`]). Errors: a bad filter time, or a home pose whose soles the
    /// inverse kinematics cannot reach.
    pub fn keeping_vertical(
        mut self,
        settings: VerticalTorso,
        geometry: LegGeometry,
        legs: [[usize; 5]; 2],
    ) -> Result<Self> {
        self.posture = Some(Posture::new(settings, geometry, legs, &self.home)?);
        Ok(self)
    }

    /// The floor-roll estimate of the vertical-torso posture \[rad\] (None: the torso
    /// follows the floor, or no tick yet).
    pub fn floor_roll_estimate(&self) -> Option<f64> {
        self.posture.as_ref().and_then(|p| p.floor_roll)
    }

    /// The same controller with a torso (IMU) term added to φ (see [`ImuFeedback`]).
    /// Errors: a negative or non-finite gain.
    pub fn with_imu(mut self, imu: ImuFeedback) -> Result<Self> {
        imu.validate()?;
        self.imu = imu;
        Ok(self)
    }

    /// The IMU term in use.
    pub fn imu_feedback(&self) -> ImuFeedback {
        self.imu
    }

    /// The part of φ from the ZMP law alone [rad].
    pub fn phi_law(&self) -> f64 {
        self.phi_law
    }

    /// The current correction φ [rad].
    pub fn phi(&self) -> f64 {
        self.phi
    }

    /// The limit on |φ| [rad].
    pub fn phi_limit(&self) -> f64 {
        self.phi_limit
    }

    /// One update from a lateral ZMP measurement [m] (None: no load, hold φ), without
    /// the IMU term. Returns φ [rad]. Allocates nothing.
    pub fn update(&mut self, measured: Option<f64>) -> Result<f64> {
        self.update_law(measured, 0.0)?;
        self.phi = self.phi_law;
        Ok(self.phi)
    }

    /// One update from a lateral ZMP measurement [m] (None: no load, hold the law's part)
    /// and the torso IMU: φ = clamp(φ_law + IMU term, ±phi_limit) \[rad\]. Allocates
    /// nothing.
    pub fn update_with_imu(
        &mut self,
        measured: Option<f64>,
        imu: &crate::controller::Imu,
    ) -> Result<f64> {
        let extra = self.imu.correction(imu);
        self.update_law(measured, extra)?;
        self.phi = (self.phi_law + extra).clamp(-self.phi_limit, self.phi_limit);
        Ok(self.phi)
    }

    /// The law's update, with its limits moved so that φ_law + `extra` stays within
    /// ±phi_limit (tracking anti-windup: the law never accumulates what cannot be applied).
    fn update_law(&mut self, measured: Option<f64>, extra: f64) -> Result<()> {
        let Some(y) = measured else {
            // No load: hold, and let the next rate start afresh.
            match &mut self.state {
                LawState::Off => {}
                LawState::Fuzzy(c) => c.forget_previous_error(),
                LawState::Pid(c) => c.forget_previous_error(),
            }
            return Ok(());
        };
        // φ_law = −u, in [−L − extra, L − extra] ∩ [−L, L]: u in the mirror range.
        let l = self.phi_limit;
        let (lo, hi) = ((extra - l).clamp(-l, l), (extra + l).clamp(-l, l));
        // error = set point − y; a positive φ lowers y, so φ follows −(controller output).
        self.phi_law = match &mut self.state {
            LawState::Off => 0.0,
            LawState::Fuzzy(c) => {
                c.set_limits(lo, hi)?;
                -c.step(self.setpoint, y)?
            }
            LawState::Pid(c) => {
                c.set_output_limits(lo, hi)?;
                -c.step(self.setpoint, y)?
            }
        };
        Ok(())
    }

    /// The signal this controller measures.
    pub fn signal(&self) -> &LateralSignal {
        &self.signal
    }

    /// The roll joints this controller drives (indices into the targets).
    pub fn joints(&self) -> RollJoints {
        self.joints
    }

    /// Clears the law's state and the correction φ (a new start).
    fn restart_law(&mut self) {
        match &mut self.state {
            LawState::Off => {}
            LawState::Fuzzy(c) => c.reset(),
            LawState::Pid(c) => c.reset(),
        }
        self.phi = 0.0;
        self.phi_law = 0.0;
    }

    /// Writes the correction into `targets`: the parallelogram φ on the roll joints, or,
    /// keeping the torso vertical, the legs' pose for the floor and the pelvis shift φ.
    pub fn apply(&self, targets: &mut [f64]) {
        if let Some(posture) = &self.posture {
            posture.apply(&self.home, self.phi, targets);
            return;
        }
        for leg in 0..2 {
            let (h, a) = (self.joints.hip[leg], self.joints.ankle[leg]);
            targets[h] = self.home[h] + self.phi;
            targets[a] = self.home[a] - self.phi;
        }
    }
}

impl Controller for BalanceController {
    fn reset(&mut self) {
        self.restart_law();
        if let Some(p) = &mut self.posture {
            p.floor_roll = None;
        }
        if let Some(r) = &mut self.recovery {
            r.reset();
        }
    }

    fn tick(&mut self, input: &ControlInput<'_>, targets: &mut [f64]) -> Result<()> {
        let standing = self
            .recovery
            .as_ref()
            .is_none_or(|r| r.phase() == crate::recovery::RecoveryPhase::Standing);
        // While the recovery step has the legs, the law is paused (its φ kept).
        if standing {
            let measured = self.signal.measure(input);
            self.update_with_imu(measured, &input.imu)?;
            if let Some(p) = &mut self.posture {
                p.update(input);
            }
            self.apply(targets);
        }
        if let Some(r) = &mut self.recovery {
            let steps = r.steps();
            r.tick(input, targets)?;
            if r.steps() > steps {
                // A step has settled: the law starts over around the new stance.
                self.home.copy_from_slice(r.home());
                self.restart_law();
            }
        }
        Ok(())
    }
}

/// A tilting-floor scenario (Figure 5.15): the floor tilts in the frontal plane to
/// +`angle`, holds, goes to −`angle`, holds, and comes back to 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltScenario {
    /// Largest tilt [rad].
    pub angle: f64,
    /// Time to go from one angle to the next [s].
    pub ramp: f64,
    /// Time held at each angle [s].
    pub hold: f64,
    /// Time standing before the floor moves [s].
    pub settle: f64,
}

impl TiltScenario {
    /// The floor's (times [s], angles [rad]) profile.
    pub fn profile(&self) -> (Vec<f64>, Vec<f64>) {
        let (r, h, s) = (self.ramp, self.hold, self.settle);
        let mut times = vec![
            0.0,
            s,
            s + r,
            s + r + h,
            s + 3.0 * r + h,
            s + 3.0 * r + 2.0 * h,
            s + 4.0 * r + 2.0 * h,
        ];
        let a = self.angle;
        let mut angles = vec![0.0, 0.0, a, a, -a, -a, 0.0];
        if s == 0.0 {
            // No settle: the first two points coincide (the profile's times must increase).
            times.remove(0);
            angles.remove(0);
        }
        (times, angles)
    }

    /// Total length of the scenario [s] (with a last hold at 0).
    pub fn duration(&self) -> f64 {
        self.settle + 4.0 * self.ramp + 3.0 * self.hold
    }
}

/// What a balance run measured.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BalanceReport {
    /// Whether the robot fell.
    pub fell: bool,
    /// Simulated time reached [s].
    pub time: f64,
    /// Largest torso tilt from vertical [rad].
    pub max_torso_tilt: f64,
    /// Root mean square of the lateral ZMP error (lateral total − set point) [m].
    pub zmp_error_rms: f64,
    /// Smallest stability margin of the true ZMP in the support polygon [m] (negative:
    /// outside).
    pub min_margin: f64,
    /// Share of the controller ticks with the true ZMP inside the support polygon.
    pub inside_share: f64,
    /// Largest |φ| used [rad].
    pub max_phi: f64,
    /// Largest |servo torque| of any joint, sampled at the controller ticks \[N·m\].
    pub max_torque: f64,
    /// Wall-clock time of the run [s].
    pub wall_time: f64,
    /// The recovery step taken, if the controller has one and it stepped.
    pub step: Option<crate::recovery::StepTaken>,
}

/// Wraps a controller to accumulate a [`BalanceReport`] tick by tick.
struct Observed<'a> {
    inner: &'a mut BalanceController,
    report: BalanceReport,
    sum_sq: f64,
    measured: usize,
    ticks: usize,
    inside: usize,
}

impl Controller for Observed<'_> {
    fn reset(&mut self) {
        self.inner.reset();
    }
    fn tick(&mut self, input: &ControlInput<'_>, targets: &mut [f64]) -> Result<()> {
        self.inner.tick(input, targets)?;
        if let Some(y) = self.inner.signal.measure(input) {
            self.sum_sq += (y - self.inner.setpoint).powi(2);
            self.measured += 1;
        }
        self.ticks += 1;
        let imu = input.imu;
        let tilt = dany_core::math::acos(
            (dany_core::math::cos(imu.roll) * dany_core::math::cos(imu.pitch)).clamp(-1.0, 1.0),
        );
        self.report.max_torso_tilt = self.report.max_torso_tilt.max(tilt);
        self.report.max_phi = self.report.max_phi.max(self.inner.phi().abs());
        Ok(())
    }
}

/// Runs `controller` on `sim` for `duration` [s], measuring the balance figures; the
/// true ZMP margin is read from the simulation after each controller tick.
pub fn run_balance(
    sim: &mut crate::Simulation,
    controller: &mut BalanceController,
    duration: f64,
) -> Result<BalanceReport> {
    let start = std::time::Instant::now();
    let mut obs = Observed {
        inner: controller,
        report: BalanceReport {
            min_margin: f64::INFINITY,
            ..Default::default()
        },
        sum_sq: 0.0,
        measured: 0,
        ticks: 0,
        inside: 0,
    };
    let period = sim.config().control_period;
    let end = sim.time() + duration;
    let mut fell = false;
    while sim.time() < end - 1e-9 {
        let stats = sim.run(period, &mut obs, None)?;
        let torque = sim
            .joint_torques()
            .iter()
            .fold(0.0f64, |m, t| m.max(t.abs()));
        obs.report.max_torque = obs.report.max_torque.max(torque);
        match sim.true_support_margin(None) {
            Some(m) => {
                obs.report.min_margin = obs.report.min_margin.min(m);
                if m > 0.0 {
                    obs.inside += 1;
                }
            }
            None => obs.report.min_margin = obs.report.min_margin.min(f64::NEG_INFINITY),
        }
        if stats.fell {
            fell = true;
            break;
        }
    }
    let mut report = obs.report;
    report.fell = fell;
    report.time = sim.time();
    report.zmp_error_rms = if obs.measured > 0 {
        (obs.sum_sq / obs.measured as f64).sqrt()
    } else {
        0.0
    };
    report.inside_share = if obs.ticks > 0 {
        obs.inside as f64 / obs.ticks as f64
    } else {
        0.0
    };
    report.wall_time = start.elapsed().as_secs_f64();
    report.step = controller.recovery_step().and_then(|r| r.step_taken());
    Ok(report)
}

/// Fuzzy PD gains tuned for the default robot's stiff servos (30 N·m/rad) with the IMU
/// term [`IMU_TUNED`]: Ge = 50 /m, Gr = 0.5 s/m, L = 1, θ = 0.3 and Gu, inc below
/// (section 5.5.4, \[4.36\]–\[4.44\]).
pub const FUZZY_TUNED: FuzzyPdParams = FuzzyPdParams {
    gu: 0.003,
    inc: 0.00025,
    ..FuzzyPdParams::DANY_WALKER
};

/// Fuzzy PD gains for the vertical torso ([`VerticalTorso`]): the law only trims the
/// pelvis's sideways position over the feet, slowly: Gu = 0.0003 rad per tick (a tenth of
/// [`FUZZY_TUNED`]'s), inc = Gu / 12. Tilts of 5–28° scanned on the ±angle profile (1 s
/// ramps and holds): Gu = 0.0003 stands all of them with the torso within 2.5°; 0.0005
/// falls over at 28°, and 0.001 falls from 20° (it rocks the robot off its feet when the
/// floor stops).
pub const FUZZY_VERTICAL_TUNED: FuzzyPdParams = FuzzyPdParams {
    gu: 0.0003,
    inc: 0.0003 / 12.0,
    ..FUZZY_TUNED
};

/// The IMU term used with the tuned controllers.
pub const IMU_TUNED: ImuFeedback = ImuFeedback {
    roll_gain: 0.8,
    rate_gain: 0.03,
};

/// The PID baseline \[4.34\], integral-dominant with anti-windup:
/// Kp [rad/m], Ki [rad/(m·s)], Kd [rad·s/m] at 100 Hz.
pub const PID_TUNED: PidParams = PidParams::new(0.0, 2.0, 0.0, 0.01);

/// Everything needed to build a [`BalanceController`] for a simulation: the law, the
/// IMU term and the limit on |φ| \[rad\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BalanceSpec {
    /// The ZMP law.
    pub law: BalanceLaw,
    /// The torso (IMU) term (ignored for [`BalanceLaw::Off`]: held joints).
    pub imu: ImuFeedback,
    /// Limit on |φ| \[rad\] (> 0), the roll joints' range by default (0.5).
    pub phi_limit: f64,
    /// Keep the torso vertical (None: the torso follows the floor, the chapter's loop).
    pub vertical: Option<VerticalTorso>,
    /// Step to recover from a push (None: no step; see [`crate::recovery`]).
    pub recovery: Option<crate::recovery::RecoveryStepParams>,
}

impl BalanceSpec {
    /// Held joints.
    pub const OFF: Self = Self {
        law: BalanceLaw::Off,
        imu: ImuFeedback::OFF,
        phi_limit: 0.5,
        vertical: None,
        recovery: None,
    };
    /// The tuned fuzzy PD with the IMU term.
    pub const FUZZY: Self = Self {
        law: BalanceLaw::FuzzyPd(FUZZY_TUNED),
        imu: IMU_TUNED,
        phi_limit: 0.5,
        vertical: None,
        recovery: None,
    };
    /// The tuned PID baseline with the same IMU term.
    pub const PID: Self = Self {
        law: BalanceLaw::Pid(PID_TUNED),
        imu: IMU_TUNED,
        phi_limit: 0.5,
        vertical: None,
        recovery: None,
    };

    /// The tuned fuzzy PD keeping the torso vertical ([`VerticalTorso::TUNED`]). No IMU
    /// term: with the torso level its roll is the posture's residual, not the floor's, and
    /// feeding it to φ as well makes the two loops fight (falls at 25°).
    pub const FUZZY_VERTICAL: Self = Self {
        law: BalanceLaw::FuzzyPd(FUZZY_VERTICAL_TUNED),
        imu: ImuFeedback::OFF,
        phi_limit: 0.5,
        vertical: Some(VerticalTorso::TUNED),
        recovery: None,
    };

    /// The tuned spec for a law name ("off", "fuzzy_pd", "pid").
    pub fn named(name: &str) -> Result<Self> {
        match name {
            "off" => Ok(Self::OFF),
            "fuzzy_pd" => Ok(Self::FUZZY),
            "pid" => Ok(Self::PID),
            other => Err(crate::Error::Unknown {
                kind: "balance law",
                name: other.to_string(),
                known: "off, fuzzy_pd, pid".to_string(),
            }),
        }
    }

    /// Builds the controller for `sim` (its roll joints, its current targets as home,
    /// the combined centre of pressure as the signal).
    pub fn build(&self, sim: &crate::Simulation) -> Result<BalanceController> {
        let joints = RollJoints::find(&sim.joint_names())?;
        let home = sim.targets().to_vec();
        let signal = LateralSignal::combined_for(sim);
        // The law's sampling period is the simulation's controller period.
        let dt = sim.config().control_period;
        let law = match self.law {
            BalanceLaw::Off => BalanceLaw::Off,
            BalanceLaw::FuzzyPd(p) => BalanceLaw::FuzzyPd(FuzzyPdParams { dt, ..p }),
            BalanceLaw::Pid(p) => BalanceLaw::Pid(PidParams { dt, ..p }),
        };
        let c = BalanceController::new(law, joints, signal, &home, self.phi_limit)?;
        let c = match self.law {
            BalanceLaw::Off => c,
            _ => c.with_imu(self.imu)?,
        };
        let c = match self.vertical {
            None => c,
            Some(v) => {
                let legs = crate::walk::LegJoints::find(&sim.joint_names())?;
                c.keeping_vertical(v, sim.robot().leg_geometry()?, [legs.left, legs.right])?
            }
        };
        match self.recovery {
            None => Ok(c),
            Some(p) => {
                let step = crate::recovery::RecoveryStep::for_simulation(p, sim, &home)?;
                Ok(c.with_recovery_step(step))
            }
        }
    }
}

/// Runs the tilting-floor `scenario` about `axis` with `spec` on the default robot, with
/// `base` for everything but the floor. Returns the report and the simulation (its log).
pub fn run_tilt(
    spec: &BalanceSpec,
    scenario: &TiltScenario,
    axis: crate::TiltAxis,
    base: &crate::SimConfig,
) -> Result<(BalanceReport, crate::Simulation)> {
    scenario.validate()?;
    let (times, angles) = scenario.profile();
    let config = crate::SimConfig {
        floor: crate::Floor::Tilt {
            axis,
            times,
            angles,
        },
        ..base.clone()
    };
    let mut sim = crate::Simulation::dany_walker(config)?;
    let mut c = spec.build(&sim)?;
    let r = run_balance(&mut sim, &mut c, scenario.duration())?;
    Ok((r, sim))
}

impl TiltScenario {
    /// Checks the scenario: angle in (−1, 1) \[rad\], ramp and hold in (0, 10^5\] \[s\],
    /// settle in \[0, 10^5\] \[s\] (longer phases would make the profile's times
    /// coincide in floating point or the run exceed the simulator's step cap).
    pub fn validate(&self) -> Result<()> {
        const MAX_PHASE: f64 = 1e5;
        use dany_core::Interval;
        dany_core::error::in_range("angle", self.angle, Interval::open(-1.0, 1.0))?;
        dany_core::error::in_range("ramp", self.ramp, Interval::open_closed(0.0, MAX_PHASE))?;
        dany_core::error::in_range("hold", self.hold, Interval::open_closed(0.0, MAX_PHASE))?;
        dany_core::error::in_range("settle", self.settle, Interval::closed(0.0, MAX_PHASE))?;
        Ok(())
    }
}

/// A lateral push while standing on a flat (or `base`'s) floor: a force along ±y on the
/// torso at its centre of mass for `duration` \[s\] after `settle` \[s\], then `after` \[s\]
/// more to see whether the robot recovers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushScenario {
    /// Impulse \[N·s\] (the force is impulse / duration; its sign gives the direction,
    /// positive toward +y, the robot's left).
    pub impulse: f64,
    /// Push duration \[s\] (> 0; 0.05 in the prototype).
    pub duration: f64,
    /// Standing time before the push \[s\] (>= 0).
    pub settle: f64,
    /// Time after the push \[s\] (> 0).
    pub after: f64,
}

impl PushScenario {
    /// A 50 ms push of `impulse` \[N·s\] after 0.5 s, watched for 2 s.
    pub fn lateral(impulse: f64) -> Self {
        Self {
            impulse,
            duration: 0.05,
            settle: 0.5,
            after: 2.0,
        }
    }

    /// Checks the scenario: finite impulse, duration and after in (0, 10^5\] \[s\], settle
    /// in \[0, 10^5\] \[s\] (as the tilt scenario: longer runs would not end in a session).
    pub fn validate(&self) -> Result<()> {
        dany_core::error::finite("impulse", self.impulse)?;
        let long = dany_core::Interval::open_closed(0.0, 1e5);
        dany_core::error::in_range("push duration", self.duration, long)?;
        dany_core::error::in_range("settle", self.settle, dany_core::Interval::closed(0.0, 1e5))?;
        dany_core::error::in_range("after", self.after, long)?;
        Ok(())
    }
}

/// Runs a push scenario with `spec` on the default robot with `base` (its floor, sensor
/// model, seed). Returns the report and the simulation (its log).
pub fn run_push(
    spec: &BalanceSpec,
    push: &PushScenario,
    base: &crate::SimConfig,
) -> Result<(BalanceReport, crate::Simulation)> {
    run_push_along(spec, push, [0.0, 1.0], base)
}

/// [`run_push`] with the push along the unit vector `direction` (x, y) of the floor's
/// plane instead of +y (a negative impulse pushes the other way). Errors: `direction`
/// not a unit vector, a bad scenario.
pub fn run_push_along(
    spec: &BalanceSpec,
    push: &PushScenario,
    direction: [f64; 2],
    base: &crate::SimConfig,
) -> Result<(BalanceReport, crate::Simulation)> {
    push.validate()?;
    unit_direction(direction)?;
    let mut sim = crate::Simulation::dany_walker(base.clone())?;
    if push.impulse != 0.0 {
        let f = push.impulse / push.duration;
        let force = [direction[0] * f, direction[1] * f, 0.0];
        let p = crate::Push::on_root_com(sim.robot(), force, push.settle, push.duration);
        sim.add_push(p)?;
    }
    let mut c = spec.build(&sim)?;
    let r = run_balance(&mut sim, &mut c, push.settle + push.duration + push.after)?;
    Ok((r, sim))
}

/// Checks that `direction` is a unit vector (x, y) of the floor's plane.
fn unit_direction(direction: [f64; 2]) -> Result<()> {
    let norm = direction[0].hypot(direction[1]);
    if (norm - 1.0).abs() < 1e-9 {
        Ok(())
    } else {
        Err(crate::Error::Value {
            parameter: "direction".into(),
            value: format!("{direction:?} (norm {norm})"),
            accepted: "a unit vector (x, y) in the floor's plane".into(),
        })
    }
}

/// Standing time before the ramped force of [`ramp_push_until_fall`] starts \[s\].
pub const RAMP_PUSH_SETTLE: f64 = 0.5;

/// The ramped-force push protocol (a force grown until the fall, as Bit-Bots test push
/// recovery), standing on the default robot with `base`: after a 0.5 s settle, a
/// horizontal force on the pelvis at its centre of mass, along the unit `direction` (x, y)
/// of the world, grows from 0 at `rate` \[N/s\] (changing every controller tick, at the
/// tick's mean) until the robot falls or `max_time` \[s\] have passed. Returns what was
/// found and the simulation (its log: the run to the fall).
///
/// Errors: `rate` or `max_time` not positive, `direction` not a unit vector.
pub fn ramp_push_until_fall(
    spec: &BalanceSpec,
    direction: [f64; 2],
    rate: f64,
    max_time: f64,
    base: &crate::SimConfig,
) -> Result<(RampPush, crate::Simulation)> {
    dany_core::error::positive("rate", rate)?;
    dany_core::error::in_range(
        "max_time",
        max_time,
        dany_core::Interval::open_closed(0.0, 1e5),
    )?;
    unit_direction(direction)?;
    let mut sim = crate::Simulation::dany_walker(base.clone())?;
    let mut c = spec.build(&sim)?;
    let settle = RAMP_PUSH_SETTLE;
    sim.run(settle, &mut c, None)?;
    if sim.fallen() {
        // Fallen before the force started (a robot too weak to stand): no force needed.
        let found = RampPush {
            force_at_fall: Some(0.0),
            grown: 0.0,
            impulse: 0.0,
        };
        return Ok((found, sim));
    }
    let tick = sim.config().control_period;
    let ticks = (max_time / tick).round() as usize;
    for k in 0..ticks {
        let f = rate * (k as f64 + 0.5) * tick;
        let force = [direction[0] * f, direction[1] * f, 0.0];
        let p = crate::Push::on_root_com(sim.robot(), force, sim.time(), tick);
        sim.add_push(p)?;
        sim.run(tick, &mut c, None)?;
        if sim.fallen() {
            break;
        }
    }
    let grown = sim.time() - settle;
    let found = RampPush {
        force_at_fall: sim.fallen().then_some(rate * grown),
        grown,
        impulse: 0.5 * rate * grown * grown,
    };
    Ok((found, sim))
}

/// What the ramped-force push protocol found ([`ramp_push_until_fall`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RampPush {
    /// The force on the pelvis when the robot fell \[N\]; `None` if it still stood when
    /// the protocol's time was up.
    pub force_at_fall: Option<f64>,
    /// How long the force grew \[s\]: to the fall, or the protocol's whole time.
    pub grown: f64,
    /// The impulse given by then, ∫F dt = rate·grown²/2 \[N·s\].
    pub impulse: f64,
}

/// The largest 50 ms-style push along the unit `direction` (x, y) survived standing with
/// `spec`: the first fall of a scan of the impulse from `low` every `step` to `high`,
/// bisected to `tol` \[N·s\] ([`first_fall_limit`]: survival is not monotone once the
/// robot steps), each push lasting `duration` \[s\] after the 0.5 s settle and watched 2 s.
pub fn largest_push_along(
    spec: &BalanceSpec,
    duration: f64,
    direction: [f64; 2],
    (low, high, step, tol): (f64, f64, f64, f64),
    base: &crate::SimConfig,
) -> Result<Limit> {
    unit_direction(direction)?;
    first_fall_limit(low, high, step, tol, |impulse| {
        let p = PushScenario {
            duration,
            ..PushScenario::lateral(impulse)
        };
        Ok(!run_push_along(spec, &p, direction, base)?.0.fell)
    })
}

/// The result of a search for the largest value survived.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    /// Largest value found survived (the lower bound of the search if even that fell, in
    /// which case `survived_low` is false).
    pub survived: f64,
    /// Smallest value found to fall (the upper bound of the search if it never fell).
    pub fell: f64,
    /// Whether the lower bound of the search was survived.
    pub survived_low: bool,
    /// Whether the upper bound of the search fell (false: the limit is beyond it).
    pub fell_high: bool,
    /// Runs made.
    pub runs: usize,
}

impl Limit {
    /// The search's lower bound fell: nothing in the range is survived.
    fn fell_at_low(low: f64, runs: usize) -> Self {
        Self {
            survived: low,
            fell: low,
            survived_low: false,
            fell_high: true,
            runs,
        }
    }

    /// The search's upper bound was survived: the limit is beyond the range.
    fn survived_high(high: f64, runs: usize) -> Self {
        Self {
            survived: high,
            fell: high,
            survived_low: true,
            fell_high: false,
            runs,
        }
    }
}

/// The first fall in \[`low`, `high`\], for a survival that need not be monotone: `survives`
/// is tried at `low`, then upward every `step` (> 0) until the first fall, and the interval
/// between the last survived value and that fall is bisected to `tol` (> 0). The result is
/// the largest `x` below which every scanned value survived: a push that is survived only
/// above a fall (an island of survival) is not counted. A fall inside one scan step can be
/// missed. `high` is tried last when the scan reaches it without a fall.
pub fn first_fall_limit(
    low: f64,
    high: f64,
    step: f64,
    tol: f64,
    mut survives: impl FnMut(f64) -> Result<bool>,
) -> Result<Limit> {
    check_search(low, high, tol)?;
    dany_core::error::positive("step", step)?;
    if (high - low) / step > 1000.0 {
        return Err(dany_core::Error::Invalid {
            parameter: "step",
            message: "must be at least (high - low) / 1000",
        }
        .into());
    }
    let mut runs = 1;
    if !survives(low)? {
        return Ok(Limit::fell_at_low(low, runs));
    }
    let mut last = low;
    // At most 1000 steps (checked above); the last one is `high`.
    let steps = ((high - low) / step).ceil() as usize;
    for k in 1..=steps {
        // low + k·step, not a running sum: the scanned values are exact multiples.
        let x = if k == steps {
            high
        } else {
            low + k as f64 * step
        };
        runs += 1;
        if !survives(x)? {
            return bisect_between(last, x, tol, runs, survives);
        }
        last = x;
    }
    Ok(Limit::survived_high(high, runs))
}

/// Bisection for the largest `x` in \[`low`, `high`\] for which `survives(x)` holds,
/// to within `tol` (> 0), assuming survival is monotone (survived below, fell above).
/// Evaluates both ends first: if `high` survives or `low` falls, stops there.
pub fn bisect_limit(
    low: f64,
    high: f64,
    tol: f64,
    mut survives: impl FnMut(f64) -> Result<bool>,
) -> Result<Limit> {
    check_search(low, high, tol)?;
    let runs = 2;
    if survives(high)? {
        return Ok(Limit::survived_high(high, 1));
    }
    if !survives(low)? {
        return Ok(Limit::fell_at_low(low, runs));
    }
    bisect_between(low, high, tol, runs, survives)
}

/// Checks a search's bounds and tolerance: finite, `high` > `low`, `tol` > 0 and at least
/// 1e-6 of `high` − `low` (so that a bisection ends: at most 22 halvings).
fn check_search(low: f64, high: f64, tol: f64) -> Result<()> {
    dany_core::error::finite("low", low)?;
    dany_core::error::finite("high", high)?;
    dany_core::error::positive("tol", tol)?;
    if !(high > low) {
        return Err(dany_core::Error::Invalid {
            parameter: "low, high",
            message: "high must exceed low",
        }
        .into());
    }
    if tol < 1e-6 * (high - low) {
        return Err(dany_core::Error::Invalid {
            parameter: "tol",
            message: "must be at least 1e-6 of high - low (at most 22 runs)",
        }
        .into());
    }
    Ok(())
}

/// Bisects between `lo` (survived) and `hi` (fell) to `tol`; `runs` made so far.
fn bisect_between(
    mut lo: f64,
    mut hi: f64,
    tol: f64,
    mut runs: usize,
    mut survives: impl FnMut(f64) -> Result<bool>,
) -> Result<Limit> {
    while hi - lo > tol {
        let mid = 0.5 * (lo + hi);
        runs += 1;
        if survives(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(Limit {
        survived: lo,
        fell: hi,
        survived_low: true,
        fell_high: true,
        runs,
    })
}

/// The largest tilt angle \[rad\] in \[`low`, `high`\] that `spec` survives on the
/// tilting-floor profile with the given ramp, hold and settle times \[s\] (bisection to
/// `tol` \[rad\]).
pub fn largest_tilt(
    spec: &BalanceSpec,
    ramp: f64,
    hold: f64,
    settle: f64,
    bounds: (f64, f64, f64),
    base: &crate::SimConfig,
) -> Result<Limit> {
    largest_tilt_where(spec, (ramp, hold, settle), bounds, base, |r| !r.fell)
}

/// The largest tilt angle \[rad\] in \[`low`, `high`\] that `spec` stands with its torso
/// within `max_torso_tilt` \[rad\] of vertical throughout and without falling (bisection
/// to `tol` \[rad\]), on the profile of [`largest_tilt`].
pub fn largest_vertical_tilt(
    spec: &BalanceSpec,
    ramp: f64,
    hold: f64,
    settle: f64,
    max_torso_tilt: f64,
    bounds: (f64, f64, f64),
    base: &crate::SimConfig,
) -> Result<Limit> {
    dany_core::error::positive("max_torso_tilt", max_torso_tilt)?;
    largest_tilt_where(spec, (ramp, hold, settle), bounds, base, |r| {
        !r.fell && r.max_torso_tilt <= max_torso_tilt
    })
}

/// The largest tilt angle of the ±angle profile with (ramp, hold, settle) \[s\] whose
/// report passes `ok`, by bisection over (low, high, tol) \[rad\].
fn largest_tilt_where(
    spec: &BalanceSpec,
    (ramp, hold, settle): (f64, f64, f64),
    (low, high, tol): (f64, f64, f64),
    base: &crate::SimConfig,
    ok: impl Fn(&BalanceReport) -> bool,
) -> Result<Limit> {
    bisect_limit(low, high, tol, |angle| {
        let s = TiltScenario {
            angle,
            ramp,
            hold,
            settle,
        };
        Ok(ok(&run_tilt(spec, &s, crate::TiltAxis::X, base)?.0))
    })
}

/// The largest tilt rate \[rad/s\] in \[`low`, `high`\] that `spec` survives on the
/// tilting-floor profile to ±`angle` \[rad\] (ramp = angle / rate), bisection to `tol`
/// \[rad/s\].
pub fn largest_tilt_rate(
    spec: &BalanceSpec,
    angle: f64,
    hold: f64,
    settle: f64,
    (low, high, tol): (f64, f64, f64),
    base: &crate::SimConfig,
) -> Result<Limit> {
    dany_core::error::positive("angle", angle)?;
    dany_core::error::positive("low", low)?;
    bisect_limit(low, high, tol, |rate| {
        let s = TiltScenario {
            angle,
            ramp: angle / rate,
            hold,
            settle,
        };
        Ok(!run_tilt(spec, &s, crate::TiltAxis::X, base)?.0.fell)
    })
}

/// The largest lateral impulse \[N·s\] in \[`low`, `high`\] that `spec` survives (pushes
/// toward +y when `high` > 0; give negative bounds' magnitudes via `direction` = −1 to
/// push toward −y), bisection to `tol` \[N·s\].
pub fn largest_push(
    spec: &BalanceSpec,
    duration: f64,
    direction: f64,
    (low, high, tol): (f64, f64, f64),
    base: &crate::SimConfig,
) -> Result<Limit> {
    let sign = if direction < 0.0 { -1.0 } else { 1.0 };
    bisect_limit(low, high, tol, |impulse| {
        let p = PushScenario {
            duration,
            ..PushScenario::lateral(sign * impulse)
        };
        Ok(!run_push(spec, &p, base)?.0.fell)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The torso term −(roll_gain·roll + rate_gain·ω_x), and 0 for a reading without a
    /// finite term (the walk and the balance loop then run on the ZMP alone).
    #[test]
    fn the_imu_term_is_zero_for_a_reading_that_is_not_finite() {
        let imu = ImuFeedback {
            roll_gain: 0.8,
            rate_gain: 0.03,
        };
        let reading = |roll: f64, rate: f64| crate::controller::Imu {
            orientation: [1.0, 0.0, 0.0, 0.0],
            roll,
            pitch: 0.0,
            yaw: 0.0,
            angular_velocity: [rate, 0.0, 0.0],
        };
        assert!((imu.correction(&reading(0.1, 2.0)) + (0.08 + 0.06)).abs() < 1e-15);
        assert_eq!(imu.correction(&reading(f64::NAN, 2.0)), 0.0);
        assert_eq!(imu.correction(&reading(0.1, f64::INFINITY)), 0.0);
    }

    /// The first fall of a survival that is not monotone (the inward push on the chapter's
    /// gait: survived below 0.17, then again in 0.26–0.29 and 0.36–0.43): the scan finds
    /// 0.17 where a plain bisection returns the upper edge of the last island.
    #[test]
    fn the_first_fall_is_found_where_a_bisection_finds_an_island_edge() {
        let survives =
            |x: f64| Ok(x < 0.17 || (0.26..0.29).contains(&x) || (0.36..0.43).contains(&x));
        let scan = first_fall_limit(0.0, 1.5, 0.02, 0.005, survives).unwrap();
        assert!(scan.survived_low && scan.fell_high, "{scan:?}");
        assert!(scan.survived < 0.17 && scan.fell >= 0.17 && scan.fell - scan.survived <= 0.005);
        let plain = bisect_limit(0.0, 1.5, 0.005, survives).unwrap();
        assert!((plain.survived - 0.43).abs() < 0.005, "{plain:?}");
        // Monotone: the same limit as the bisection, to the tolerance.
        let monotone = |x: f64| Ok(x < 0.3141);
        let a = first_fall_limit(0.0, 1.5, 0.02, 0.001, monotone).unwrap();
        let b = bisect_limit(0.0, 1.5, 0.001, monotone).unwrap();
        assert!(
            (a.survived - b.survived).abs() <= 0.001 && a.survived < 0.3141 && a.fell >= 0.3141
        );
        // Survived throughout; fell at once; bad arguments named.
        let all = first_fall_limit(0.0, 1.0, 0.3, 0.01, |_| Ok(true)).unwrap();
        assert!(
            !all.fell_high && all.survived == 1.0 && all.runs == 5,
            "{all:?}"
        );
        let none = first_fall_limit(0.0, 1.0, 0.3, 0.01, |_| Ok(false)).unwrap();
        assert!(!none.survived_low && none.runs == 1, "{none:?}");
        for (lo, hi, step) in [(1.0, 0.0, 0.1), (0.0, 1.0, 0.0), (0.0, 1.0, 1e-6)] {
            let e = first_fall_limit(lo, hi, step, 0.01, |_| Ok(true)).unwrap_err();
            assert!(
                e.to_string().contains("high") || e.to_string().contains("step"),
                "{e}"
            );
        }
    }

    /// `spec`'s law on four roll joints with φ in ±0.5 rad and an IMU term −1·roll.
    fn roll_controller(spec: &BalanceSpec) -> BalanceController {
        let joints = RollJoints {
            hip: [0, 1],
            ankle: [2, 3],
        };
        BalanceController::new(
            spec.law,
            joints,
            LateralSignal::LateralTotal,
            &[0.0; 4],
            0.5,
        )
        .unwrap()
        .with_imu(ImuFeedback {
            roll_gain: 1.0,
            rate_gain: 0.0,
        })
        .unwrap()
    }

    /// An IMU reading of a torso rolled by `roll` \[rad\], at rest.
    fn imu_rolled(roll: f64) -> crate::controller::Imu {
        crate::controller::Imu {
            orientation: [1.0, 0.0, 0.0, 0.0],
            roll,
            pitch: 0.0,
            yaw: 0.0,
            angular_velocity: [0.0; 3],
        }
    }

    #[test]
    fn the_law_does_not_wind_up_behind_a_saturating_imu_term() {
        // The IMU term alone takes φ to its limit; a ZMP error asking for more must not
        // pile up in the law, so φ leaves the limit at once when the error turns.
        for spec in [BalanceSpec::FUZZY, BalanceSpec::PID] {
            let mut c = roll_controller(&spec);
            let imu = imu_rolled(-0.45);
            // The IMU term is +0.45 rad; the measured ZMP 3 cm above the set point makes
            // the law raise φ too (φ > 0 lowers y): φ saturates at +0.5.
            for _ in 0..500 {
                c.update_with_imu(Some(0.03), &imu).unwrap();
            }
            assert_eq!(c.phi(), 0.5);
            // The error turns: φ must come off the limit within a few ticks.
            let mut ticks = 0;
            while c.update_with_imu(Some(-0.03), &imu).unwrap() >= 0.5 && ticks < 1000 {
                ticks += 1;
            }
            assert!(ticks <= 3, "{:?}: {ticks} ticks at the limit", spec.law);
        }
        // The IMU term rises only after the law saturated on its own: what the law holds
        // beyond the new range is dropped too.
        for spec in [BalanceSpec::FUZZY, BalanceSpec::PID] {
            let mut c = roll_controller(&spec);
            let (level, rolled) = (imu_rolled(0.0), imu_rolled(-0.45));
            // The law alone drives φ to −0.5 (measured ZMP below the set point).
            for _ in 0..2000 {
                c.update_with_imu(Some(-0.03), &level).unwrap();
            }
            assert_eq!(c.phi(), -0.5, "{:?}", spec.law);
            // The IMU term jumps to +0.45: φ = φ_law + 0.45 >= −0.05 at once.
            let phi = c.update_with_imu(Some(-0.03), &rolled).unwrap();
            assert!(phi >= -0.05 - 1e-9, "{:?}: φ = {phi}", spec.law);
            // The error turns: φ rises within a few ticks.
            let start = c.update_with_imu(Some(0.03), &rolled).unwrap();
            let mut later = start;
            for _ in 0..3 {
                later = c.update_with_imu(Some(0.03), &rolled).unwrap();
            }
            assert!(later > start, "{:?}: φ {start} -> {later}", spec.law);
        }
    }

    #[test]
    fn a_tilt_profile_without_settle_starts_level_and_its_times_increase() {
        // Before: settle = 0 gave the times 0, 0, ... and the floor rejected the profile.
        for settle in [0.0, 0.5] {
            let s = TiltScenario {
                angle: 0.2,
                ramp: 1.0,
                hold: 2.0,
                settle,
            };
            let (t, a) = s.profile();
            assert_eq!((t[0], a[0]), (0.0, 0.0));
            assert!(t.windows(2).all(|w| w[1] > w[0]), "{t:?}");
            // Level until the settle ends, +angle after one ramp, -angle after three, level
            // again at the end (the hold times are between).
            assert_eq!(a[t.iter().position(|&x| x == settle + 1.0).unwrap()], 0.2);
            assert_eq!(a[t.iter().position(|&x| x == settle + 5.0).unwrap()], -0.2);
            assert_eq!(
                (*t.last().unwrap(), *a.last().unwrap()),
                (settle + 8.0, 0.0)
            );
        }
    }

    #[test]
    fn a_tilt_phase_beyond_its_range_is_rejected() {
        let ok = TiltScenario {
            angle: 0.1,
            ramp: 1.0,
            hold: 1.0,
            settle: 0.0,
        };
        assert!(ok.validate().is_ok());
        for bad in [
            TiltScenario { hold: 1e308, ..ok },
            TiltScenario { ramp: 1e6, ..ok },
            TiltScenario {
                settle: f64::NAN,
                ..ok
            },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }
}
