//! A recovery step (beyond the chapter), from standing and while walking: standing, when a
//! push sends the capture point out of the feet's heel-to-toe extent, one foot steps to
//! where the capture point will be when it lands, and the robot then settles upright over
//! its new, split stance; walking, the swing foot's foothold is moved (below).
//!
//! Everything comes from what the robot measures: the joint encoders, the torso IMU and
//! the foot force sensors. The centre of mass and its velocity are estimated from the
//! stance foot ([`dany_core::kinematics::com_from_stance`]: ĉ = s + R·(c_p(q) − s_p(q))),
//! the capture point is ξ = ĉ + ċ/ω with ω = √(g/ĉ_z), and the feet's places in the world
//! are where they stood when the controller started (flat floor, no slip assumed).
//!
//! **When.** Standing, every tick: a step starts when ξ_x leaves the feet's heel-to-toe
//! interval by more than [`RecoveryStepParams::trigger_margin`].
//!
//! **Where.** While the centre of pressure sits at the support's edge e, the capture point
//! runs away as ξ(t) − e = (ξ(0) − e)·e^{ωt}. The swing foot (the less loaded one) is sent,
//! re-planned every tick, to the predicted ξ_x at its touch-down, at the same y, along a
//! smooth step (3s² − 2s³) with a lift of [`RecoveryStepParams::clearance`] (sin πs); the
//! stance knee bends by [`RecoveryStepParams::stance_crouch`] to lengthen the reach; a
//! target beyond the leg's reach is pulled back toward the hip.
//!
//! **Touch-down.** At the end of the swing, or earlier when the swing foot's sensors carry
//! [`RecoveryStepParams::touchdown_load`] after [`RecoveryStepParams::touchdown_after`] of
//! it. The feet's new places are taken from the kinematics then.
//!
//! **Settle.** Over [`RecoveryStepParams::settle_time`] the pelvis moves from where it
//! landed (turned as the IMU says) to upright over the capture point of the touch-down
//! (kept between the two feet; halfway across them sideways) at
//! [`RecoveryStepParams::settle_height`], and each foot from how it landed (a stance foot
//! tipped on its toe) to flat, turned down about the edge it stands on (leg inverse
//! kinematics). That pose is then the standing pose: the balance law resumes around it and
//! the capture point is watched again, so that a second push gets a second step.
//!
//! **While walking** ([`RecoveryStep::watch_walk`], [`crate::walk::WalkParams::recovery`]):
//! in single support the capture point is predicted to the planned touch-down, the ZMP
//! held at the stance foot's point nearest it
//! ([`dany_core::kinematics::predicted_capture_point`]); when it is
//! beyond the support the planned step makes (the hull of both feet's sensors, stretched
//! by [`RecoveryStepParams::walk_sagittal_margin`] along the walk), the swing foot goes
//! from where it is in the air to the planned foothold moved, on the axis the capture
//! point leaves by, to [`RecoveryStepParams::overshoot`] beyond it (sideways only
//! outward), the walk stops, and the settle above follows.
//!
//! Measured on the default robot (50 ms pushes on the pelvis, standing, held joints
//! otherwise; and the preview walk): see `BENCHMARKS.md` ("The recovery step", "The step
//! adjustment while walking"). Standing it acts in the sagittal plane only: the robot has
//! no hip yaw, so it cannot cross its legs, and a sideways push loads the very foot that
//! would have to step out. Walking, the swing foot is in the air and can land wider.

use dany_core::kinematics::{
    BipedMassModel, LegAngles, LegGeometry, Side, capture_point, com_from_stance,
    com_velocity_from_stance, natural_frequency, orientation, predicted_capture_point, rot_x,
    rot_y,
};
use nalgebra::{Vector2, Vector3};

use crate::controller::ControlInput;
use crate::error::Result;

/// Settings of the recovery step (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecoveryStepParams {
    /// Duration of the swing \[s\], in \[0.05, 1\].
    pub swing_time: f64,
    /// Lift of the swing foot at mid swing \[m\], in \[0, 0.05\].
    pub clearance: f64,
    /// How far below the floor the swing foot is aimed at the end of the swing \[m\], in
    /// \[0, 0.02\] (so that it lands rather than hovers).
    pub sink: f64,
    /// Extra bend of the stance leg during the swing \[rad\] (hip and ankle pitch by −it,
    /// the knee by twice it), in \[0, 0.4\].
    pub stance_crouch: f64,
    /// How far the capture point must be beyond the heel or toe line to step \[m\], in
    /// \[−0.05, 0.05\].
    pub trigger_margin: f64,
    /// Load on the swing foot's sensors taken as its touch-down \[N\], > 0.
    pub touchdown_load: f64,
    /// Share of the swing after which a load on the swing foot counts as its touch-down
    /// \[-\], in (0, 1\] (before it, a foot that drags is still swinging).
    pub touchdown_after: f64,
    /// Time to move the pelvis upright over the feet after the touch-down \[s\], in
    /// \[0.05, 10\].
    pub settle_time: f64,
    /// Height of the pelvis origin above the floor after the settle \[m\] (> 0; where the
    /// legs cannot reach their feet from it, they straighten toward them).
    pub settle_height: f64,
    /// How far beyond the predicted capture point the swing foot's sole point is aimed
    /// \[m\], in \[0, 0.1\] (the capture point then lands between the feet).
    pub overshoot: f64,
    /// Longest step, forward or backward, from where the swing foot stood \[m\], in
    /// (0, 0.3\] (while walking: the most the foothold moves from the walk's, on each axis).
    pub max_step: f64,
    /// While walking, how far the support the planned step makes is stretched forward
    /// and backward (along world x) before the predicted capture point is judged outside
    /// it \[m\], in \[0, 0.1\]: the walk's own next steps catch a smaller error along its
    /// way, and a step that stops the walk is then worse than none.
    pub walk_sagittal_margin: f64,
}

impl RecoveryStepParams {
    /// The settings measured on the default robot: a 0.12 s swing (its servos turn at most
    /// 6 rad/s), 30 mm lift, 10 mm sink, 0.1 rad stance crouch, a step as soon as the
    /// capture point leaves the feet and 10 mm beyond it, at most 0.15 m, a 1 N
    /// touch-down after half the swing, a 0.8 s settle to a 0.20 m pelvis (a scan of
    /// these around their values: `BENCHMARKS.md`, "The recovery step").
    pub const DANY_WALKER: Self = Self {
        swing_time: 0.12,
        clearance: 0.03,
        sink: 0.01,
        stance_crouch: 0.1,
        trigger_margin: 0.0,
        touchdown_load: 1.0,
        touchdown_after: 0.5,
        settle_time: 0.8,
        settle_height: 0.20,
        overshoot: 0.01,
        max_step: 0.15,
        walk_sagittal_margin: 0.04,
    };

    /// The settings measured on the default robot's preview walk (8 cm/s): those of
    /// [`Self::DANY_WALKER`] with a 0.18 s swing (the swing foot is already in the air,
    /// and a 0.12 s one lands short), a 0.18 m pelvis after the settle (the walk's hip
    /// height) and the support stretched by 4 cm along the walk (`push_walk` example:
    /// `BENCHMARKS.md`, "The step adjustment while walking").
    pub const DANY_WALKER_WALKING: Self = Self {
        swing_time: 0.18,
        settle_height: 0.18,
        ..Self::DANY_WALKER
    };

    /// Checks every field against its range (module documentation).
    pub fn validate(&self) -> Result<()> {
        use dany_core::Interval;
        use dany_core::error::{in_range, positive};
        in_range("swing_time", self.swing_time, Interval::closed(0.05, 1.0))?;
        in_range("clearance", self.clearance, Interval::closed(0.0, 0.05))?;
        in_range("sink", self.sink, Interval::closed(0.0, 0.02))?;
        in_range(
            "stance_crouch",
            self.stance_crouch,
            Interval::closed(0.0, 0.4),
        )?;
        in_range(
            "trigger_margin",
            self.trigger_margin,
            Interval::closed(-0.05, 0.05),
        )?;
        positive("touchdown_load", self.touchdown_load)?;
        in_range(
            "touchdown_after",
            self.touchdown_after,
            Interval::open_closed(0.0, 1.0),
        )?;
        in_range(
            "settle_time",
            self.settle_time,
            Interval::closed(0.05, 10.0),
        )?;
        positive("settle_height", self.settle_height)?;
        in_range("overshoot", self.overshoot, Interval::closed(0.0, 0.1))?;
        in_range("max_step", self.max_step, Interval::open_closed(0.0, 0.3))?;
        in_range(
            "walk_sagittal_margin",
            self.walk_sagittal_margin,
            Interval::closed(0.0, 0.1),
        )?;
        Ok(())
    }
}

impl Default for RecoveryStepParams {
    fn default() -> Self {
        Self::DANY_WALKER
    }
}

/// Where the recovery step is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RecoveryPhase {
    /// Standing: the balance law runs; the capture point is watched.
    Standing,
    /// Swinging `side`'s foot since `start` \[s\].
    Swing {
        /// The stepping foot.
        side: Side,
        /// When the swing started \[s\].
        start: f64,
    },
    /// Settling over the new stance since `start` \[s\] (the touch-down); standing again
    /// at its end.
    Settle {
        /// When the foot touched down \[s\].
        start: f64,
    },
}

/// A foot at the touch-down: its sole point (world) \[m\], its pitch from the floor
/// \[rad\], and where its sole point will be once it lies flat \[m\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct FootAtTouchdown {
    sole: Vector3<f64>,
    pitch: f64,
    flat: Vector3<f64>,
}

/// The state at the touch-down: the capture point's x \[m\], the pelvis origin (world)
/// \[m\], the torso's pitch and roll \[rad\], the feet (left, right).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Touchdown {
    capture_x: f64,
    pelvis: Vector3<f64>,
    pitch: f64,
    roll: f64,
    feet: [FootAtTouchdown; 2],
}

/// The step taken (see [`RecoveryStep::step_taken`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepTaken {
    /// The foot that stepped.
    pub side: Side,
    /// When it lifted \[s\] (while walking: when the step began, the foot already in the
    /// air).
    pub lift_off: f64,
    /// When it touched down \[s\].
    pub touch_down: f64,
    /// How far it moved along x \[m\] (estimated from the kinematics; + forward), from
    /// where it was when the step began.
    pub length: f64,
    /// How far it moved along y \[m\] (+ left), the same way.
    pub lateral: f64,
}

/// What the recovery step estimated at its last tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecoveryEstimate {
    /// The estimated centre of mass (world, the feet's frame at the start) \[m\].
    pub com: Vector3<f64>,
    /// Its estimated velocity \[m/s\].
    pub com_velocity: Vector3<f64>,
    /// The capture point (x, y) \[m\].
    pub capture_point: Vector2<f64>,
    /// The heel and toe lines (x) of the feet on the floor \[m\]: both standing, the
    /// stance foot during a swing.
    pub heel_toe: [f64; 2],
    /// During a swing, where the swing foot's sole point is aimed at its touch-down
    /// (x, y) \[m\] (NaN otherwise).
    pub aim: Vector2<f64>,
}

/// The recovery step's state (see the module documentation). Built by
/// [`crate::balance::BalanceController::with_recovery_step`]; allocation-free per tick.
#[derive(Debug, Clone)]
pub struct RecoveryStep {
    params: RecoveryStepParams,
    geometry: LegGeometry,
    mass: BipedMassModel,
    legs: [[usize; 5]; 2],
    /// The foot of each sensor (0 left, 1 right; other: neither).
    foot_of_sensor: Vec<usize>,
    home: Vec<f64>,
    /// Each foot's heel and toe lines in its own frame (x of its sensors) \[m\].
    edges: [[f64; 2]; 2],
    /// Each foot's right and left edges in its own frame (y of its sensors) \[m\].
    sides: [[f64; 2]; 2],
    /// Each foot's sensor points in its own frame (x, y) \[m\], [`MAX_FOOT_POINTS`] at
    /// most, and how many.
    points: [[[f64; 2]; MAX_FOOT_POINTS]; 2],
    counts: [usize; 2],
    /// Whether a foot has more sensors than [`MAX_FOOT_POINTS`].
    overflow: bool,
    /// While a step adjusted from a walk swings: where the walk meant the foot to land,
    /// from the stance sole (x, y) \[m\] (None: a step from standing).
    walk_aim: Option<Vector2<f64>>,
    /// Each foot's sole point in the world \[m\] (None until the first tick).
    feet: Option<[Vector3<f64>; 2]>,
    phase: RecoveryPhase,
    /// The swing's start place of the stepping foot \[m\].
    swing_from: Vector3<f64>,
    /// Whether the capture point left the feet over the toes (else over the heels).
    over_toes: bool,
    /// The state at the touch-down, where the settle starts.
    landed: Touchdown,
    taken: Option<StepTaken>,
    /// Steps completed (touched down and settled).
    steps: usize,
    estimate: RecoveryEstimate,
}

/// The most force sensors on one foot that the recovery step takes.
pub const MAX_FOOT_POINTS: usize = 8;

/// What one tick measures: the legs' angles, the torso's orientation, the feet's loads,
/// the stance foot and its sole point, the pelvis origin, the natural frequency ω \[1/s\]
/// and the capture point (world, the feet's frame) \[m\].
struct Measured {
    legs: (LegAngles, LegAngles),
    rot: nalgebra::Matrix3<f64>,
    load: [f64; 2],
    stance: Side,
    sole: Vector3<f64>,
    pelvis: Vector3<f64>,
    omega: f64,
    xi: Vector2<f64>,
}

/// Joint angles of one leg from an all-joint array.
fn leg(v: &[f64], idx: &[usize; 5]) -> LegAngles {
    core::array::from_fn(|k| v[idx[k]])
}

/// A stance foot pitched by more than this from the floor \[rad\] is taken to turn about
/// its toe or heel line.
const TIPPED: f64 = 0.02;

/// The pitch \[rad\] of a frame turned by `r` (its x axis's angle below the horizontal,
/// positive toe down), whatever its yaw.
fn pitch_of(r: &nalgebra::Matrix3<f64>) -> f64 {
    dany_core::math::atan2(-r[(2, 0)], dany_core::math::hypot(r[(0, 0)], r[(1, 0)]))
}

/// The index of `side`'s foot, leg and load (0 left, 1 right).
fn index(side: Side) -> usize {
    match side {
        Side::Left => 0,
        Side::Right => 1,
    }
}

impl RecoveryStep {
    /// A recovery step for a robot whose legs are `geometry` with the point masses
    /// `mass`, its legs' joints at `legs` (left, right; order of [`LegAngles`]) in the
    /// actuated-joint order, `foot_of_sensor` the foot (0 left, 1 right) of each force
    /// sensor and `sensor_points` its contact point in its foot's frame (x, y) \[m\],
    /// standing at the `home` targets \[rad\]. Errors: `params` out of range, a foot
    /// without a sensor.
    pub fn new(
        params: RecoveryStepParams,
        geometry: LegGeometry,
        mass: BipedMassModel,
        legs: [[usize; 5]; 2],
        foot_of_sensor: &[usize],
        sensor_points: &[[f64; 2]],
        home: &[f64],
    ) -> Result<Self> {
        params.validate()?;
        let mut edges = [[f64::INFINITY, f64::NEG_INFINITY]; 2];
        let mut sides = edges;
        let mut points = [[[0.0; 2]; MAX_FOOT_POINTS]; 2];
        let mut counts = [0; 2];
        let mut overflow = false;
        for (&foot, pt) in foot_of_sensor.iter().zip(sensor_points) {
            if let Some(e) = edges.get_mut(foot) {
                *e = [e[0].min(pt[0]), e[1].max(pt[0])];
                sides[foot] = [sides[foot][0].min(pt[1]), sides[foot][1].max(pt[1])];
                // More points than a walking step's hull takes: refused by watch_walk only.
                if counts[foot] == MAX_FOOT_POINTS {
                    overflow = true;
                } else {
                    points[foot][counts[foot]] = *pt;
                    counts[foot] += 1;
                }
            }
        }
        if edges.iter().flatten().any(|x| !x.is_finite()) {
            return Err(crate::Error::Value {
                parameter: "foot_of_sensor".into(),
                value: format!("{foot_of_sensor:?}"),
                accepted: "at least one sensor on each foot (0 left, 1 right)".into(),
            });
        }
        Ok(Self {
            edges,
            sides,
            points,
            counts,
            overflow,
            walk_aim: None,
            params,
            geometry,
            mass,
            legs,
            foot_of_sensor: foot_of_sensor.to_vec(),
            home: home.to_vec(),
            feet: None,
            phase: RecoveryPhase::Standing,
            swing_from: Vector3::zeros(),
            over_toes: true,
            landed: Touchdown::default(),
            taken: None,
            steps: 0,
            estimate: RecoveryEstimate {
                com: Vector3::zeros(),
                com_velocity: Vector3::zeros(),
                capture_point: Vector2::zeros(),
                heel_toe: [f64::NAN; 2],
                aim: Vector2::repeat(f64::NAN),
            },
        })
    }

    /// [`Self::new`] for `sim`'s robot: its legs' geometry and joints (the Dany walker's
    /// naming), the default point-mass model, its force sensors, standing at `home`
    /// \[rad\].
    pub fn for_simulation(
        params: RecoveryStepParams,
        sim: &crate::Simulation,
        home: &[f64],
    ) -> Result<Self> {
        let legs = crate::walk::LegJoints::find(&sim.joint_names())?;
        Self::new(
            params,
            sim.robot().leg_geometry()?,
            BipedMassModel::DANY_WALKER,
            [legs.left, legs.right],
            sim.sensor_feet(),
            sim.sensor_foot_points(),
            home,
        )
    }

    /// The settings.
    pub fn params(&self) -> &RecoveryStepParams {
        &self.params
    }

    /// Where the step is.
    pub fn phase(&self) -> RecoveryPhase {
        self.phase
    }

    /// The last step, once it has touched down (None before, or without a step).
    pub fn step_taken(&self) -> Option<StepTaken> {
        self.taken
    }

    /// Steps completed: touched down and settled.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The standing pose \[rad\]: the one given, then the last settle's.
    pub fn home(&self) -> &[f64] {
        &self.home
    }

    /// The last tick's estimate.
    pub fn estimate(&self) -> &RecoveryEstimate {
        &self.estimate
    }

    /// Back to standing, the feet to be found again at the next tick.
    pub fn reset(&mut self) {
        self.feet = None;
        self.phase = RecoveryPhase::Standing;
        self.walk_aim = None;
        self.taken = None;
        self.steps = 0;
    }

    /// Each foot's load from the sensors \[N\].
    fn loads(&self, forces: &[f64]) -> [f64; 2] {
        let mut load = [0.0; 2];
        for (&f, &foot) in forces.iter().zip(&self.foot_of_sensor) {
            if let Some(l) = load.get_mut(foot) {
                *l += f;
            }
        }
        load
    }

    /// The legs' angles, the torso's orientation and the feet's loads of this tick, the
    /// stance foot (`stance`, or standing the more loaded one) with the feet at `feet`
    /// (world) \[m\], and from them the centre of mass, the capture point and the pelvis
    /// origin (module documentation). Writes [`Self::estimate`] with the heel and toe
    /// lines of the feet `on_floor` (left, right).
    fn measure(
        &mut self,
        input: &ControlInput<'_>,
        stance: Option<Side>,
        feet: &[Vector3<f64>; 2],
        on_floor: [bool; 2],
    ) -> Result<Measured> {
        let g = self.geometry;
        let q = input.joint_positions;
        let (l, r) = (leg(q, &self.legs[0]), leg(q, &self.legs[1]));
        let dq = input.joint_velocities;
        let (dl, dr) = (leg(dq, &self.legs[0]), leg(dq, &self.legs[1]));
        let imu = input.imu;
        let rot = orientation(imu.roll, imu.pitch, imu.yaw);
        let gyro = Vector3::from(imu.angular_velocity);
        let load = self.loads(input.sensor_forces);
        let stance = stance.unwrap_or(if load[1] > load[0] {
            Side::Right
        } else {
            Side::Left
        });
        let si = index(stance);
        // A stance foot tipped onto its toe or heel turns about that edge, which stays on
        // the floor: its sole point is then found from the edge, not taken as still.
        let stance_pose = match stance {
            Side::Left => g.fk(stance, &l),
            Side::Right => g.fk(stance, &r),
        };
        let foot_rot = rot * stance_pose.rotation;
        let foot_pitch = pitch_of(&foot_rot);
        let sole = if foot_pitch.abs() > TIPPED {
            let [heel, toe] = self.edges[si];
            let edge = Vector3::new(if foot_pitch > 0.0 { toe } else { heel }, 0.0, 0.0);
            feet[si] + edge - foot_rot * edge
        } else {
            feet[si]
        };
        let com = com_from_stance(&g, &self.mass, stance, (&l, &r), &rot, &sole);
        let vel =
            com_velocity_from_stance(&g, &self.mass, stance, (&l, &r), (&dl, &dr), &rot, &gyro);
        let omega = natural_frequency(com.z.max(1e-3))?;
        let xi = capture_point(com.xy(), vel.xy(), omega);
        let mut heel_toe = [f64::INFINITY, f64::NEG_INFINITY];
        for foot in 0..2 {
            if on_floor[foot] {
                let [heel, toe] = self.edges[foot];
                heel_toe = [
                    heel_toe[0].min(feet[foot].x + heel),
                    heel_toe[1].max(feet[foot].x + toe),
                ];
            }
        }
        self.estimate = RecoveryEstimate {
            com,
            com_velocity: vel,
            capture_point: xi,
            heel_toe,
            aim: Vector2::repeat(f64::NAN),
        };
        Ok(Measured {
            // The pelvis origin from the stance foot.
            pelvis: sole - rot * stance_pose.position,
            legs: (l, r),
            rot,
            load,
            stance,
            sole,
            omega,
            xi,
        })
    }

    /// Each sole point (left, right) from the pelvis origin, turned as the torso's IMU says
    /// (world axes) \[m\]: the encoders' forward kinematics.
    fn soles_from_pelvis(&self, input: &ControlInput<'_>) -> [Vector3<f64>; 2] {
        let (g, imu, q) = (&self.geometry, input.imu, input.joint_positions);
        let rot = orientation(imu.roll, imu.pitch, imu.yaw);
        [Side::Left, Side::Right]
            .map(|side| rot * g.fk(side, &leg(q, &self.legs[index(side)])).position)
    }

    /// Each foot's sensor box, its heel and toe lines and its right and left edges
    /// (x range, y range), with its sole point at `at` \[m\].
    fn foot_box(&self, foot: usize, at: Vector2<f64>) -> ([f64; 2], [f64; 2]) {
        let ([heel, toe], [right, left]) = (self.edges[foot], self.sides[foot]);
        ([at.x + heel, at.x + toe], [at.y + right, at.y + left])
    }

    /// One tick: estimates the state, moves the phase on and, unless standing, writes the
    /// leg targets \[rad\] (standing, `targets` are the balance law's and left as they
    /// are). Returns whether the step owns the legs now.
    pub fn tick(&mut self, input: &ControlInput<'_>, targets: &mut [f64]) -> Result<bool> {
        let p = self.params;
        let g = self.geometry;
        let imu = input.imu;
        // The feet where they stand at the first tick: the lower sole on the floor.
        let feet = match self.feet {
            Some(f) => f,
            None => {
                let [a, b] = self.soles_from_pelvis(input);
                let down = Vector3::new(0.0, 0.0, a.z.min(b.z));
                *self.feet.insert([a - down, b - down])
            }
        };
        // The stance: the foot that does not swing; standing, the more loaded one. The
        // heel and toe lines of the feet on the floor: both standing (a foot that rocks
        // off its load for a moment still bounds the support), the stance foot while the
        // other swings.
        let (stance, on_floor) = match self.phase {
            RecoveryPhase::Swing { side, .. } => {
                let mut on = [true; 2];
                on[index(side)] = false;
                (Some(side.other()), on)
            }
            _ => (None, [true; 2]),
        };
        let m = self.measure(input, stance, &feet, on_floor)?;
        let Measured {
            legs: (l, r),
            rot,
            load,
            stance,
            pelvis,
            omega,
            xi,
            ..
        } = m;
        let heel_toe = self.estimate.heel_toe;
        let t = input.time;
        if self.phase == RecoveryPhase::Standing
            && (xi.x > heel_toe[1] + p.trigger_margin || xi.x < heel_toe[0] - p.trigger_margin)
        {
            let side = stance.other();
            self.swing_from = feet[index(side)];
            self.over_toes = xi.x > heel_toe[1] + p.trigger_margin;
            self.phase = RecoveryPhase::Swing { side, start: t };
        }
        match self.phase {
            RecoveryPhase::Standing => Ok(false),
            RecoveryPhase::Swing { side, start } => {
                let s = ((t + input.period - start) / p.swing_time).min(1.0);
                let from = self.swing_from;
                let world = match self.walk_aim {
                    None => {
                        // Where the capture point will be at the touch-down, the ZMP at
                        // the edge.
                        let edge = if self.over_toes {
                            heel_toe[1]
                        } else {
                            heel_toe[0]
                        };
                        let left = (start + p.swing_time - t).max(0.0);
                        let predicted = if edge.is_finite() {
                            edge + (xi.x - edge) * dany_core::math::exp(omega * left)
                        } else {
                            xi.x
                        };
                        let ahead = if self.over_toes { 1.0 } else { -1.0 };
                        let step = (predicted + ahead * p.overshoot - from.x)
                            .clamp(-p.max_step, p.max_step);
                        self.estimate.aim = Vector2::new(from.x + step, from.y);
                        let x = from.x + step * crate::walk::smoothstep(s);
                        let z = from.z
                            + p.clearance * dany_core::math::sin(core::f64::consts::PI * s)
                            - p.sink * s;
                        Vector3::new(x, from.y, z)
                    }
                    Some(planned) => {
                        let left = (start + p.swing_time - t).max(0.0);
                        let aim = self.walk_foothold(
                            side,
                            &feet[index(stance)],
                            planned,
                            xi,
                            omega,
                            left,
                        );
                        self.estimate.aim = aim;
                        let e = crate::walk::smoothstep(s);
                        let z = from.z * (1.0 - e)
                            + p.clearance * dany_core::math::sin(core::f64::consts::PI * s)
                            - p.sink * s;
                        Vector3::new(
                            from.x + (aim.x - from.x) * e,
                            from.y + (aim.y - from.y) * e,
                            z,
                        )
                    }
                };
                let local = rot.transpose() * (world - pelvis);
                // The sole flat on the floor: turned back by the torso's pitch and roll.
                let a = self.posed(side, &local, -imu.pitch, -imu.roll)?;
                self.write(side, &a, targets);
                // The stance knee bends to lengthen the reach.
                let c = p.stance_crouch * s;
                let st = self.legs[index(stance)];
                targets[st[1]] = self.home[st[1]] - c;
                targets[st[2]] = self.home[st[2]] + 2.0 * c;
                targets[st[3]] = self.home[st[3]] - c;
                if s >= 1.0 || (s > p.touchdown_after && load[index(side)] > p.touchdown_load) {
                    // Each foot where it is and how it is pitched, and where it will lie
                    // flat: turned down about its toe or heel line if it is tipped.
                    let mut feet_now = [FootAtTouchdown::default(); 2];
                    for foot in [Side::Left, Side::Right] {
                        let pose = match foot {
                            Side::Left => g.fk(foot, &l),
                            Side::Right => g.fk(foot, &r),
                        };
                        let turn = rot * pose.rotation;
                        let pitch = pitch_of(&turn);
                        let sole = pelvis + rot * pose.position;
                        let [heel, toe] = self.edges[index(foot)];
                        let edge = Vector3::new(if pitch > 0.0 { toe } else { heel }, 0.0, 0.0);
                        let mut flat = sole + turn * edge - edge;
                        flat.z = 0.0;
                        feet_now[index(foot)] = FootAtTouchdown { sole, pitch, flat };
                    }
                    self.feet = Some([feet_now[0].flat, feet_now[1].flat]);
                    self.taken = Some(StepTaken {
                        side,
                        lift_off: start,
                        touch_down: t,
                        length: feet_now[index(side)].flat.x - self.swing_from.x,
                        lateral: feet_now[index(side)].flat.y - self.swing_from.y,
                    });
                    self.landed = Touchdown {
                        capture_x: xi.x,
                        pelvis,
                        pitch: imu.pitch,
                        roll: imu.roll,
                        feet: feet_now,
                    };
                    self.phase = RecoveryPhase::Settle { start: t };
                    // A later step (from standing) is aimed as one.
                    self.walk_aim = None;
                }
                Ok(true)
            }
            RecoveryPhase::Settle { start } => {
                let s = ((t + input.period - start) / p.settle_time).min(1.0);
                let e = crate::walk::smoothstep(s);
                let d = self.landed;
                // Upright over the capture point of the touch-down, kept between the feet.
                let (lo, hi) = (feet[0].x.min(feet[1].x), feet[0].x.max(feet[1].x));
                let mid = 0.5 * (feet[0] + feet[1]);
                let goal = Vector3::new(d.capture_x.clamp(lo, hi), mid.y, p.settle_height);
                let at = d.pelvis + (goal - d.pelvis) * e;
                let (pitch, roll) = (d.pitch * (1.0 - e), d.roll * (1.0 - e));
                let turn = orientation(roll, pitch, 0.0);
                for side in [Side::Left, Side::Right] {
                    let f = d.feet[index(side)];
                    let sole = f.sole + (f.flat - f.sole) * e;
                    let local = turn.transpose() * (sole - at);
                    let a = self.posed(side, &local, f.pitch * (1.0 - e) - pitch, -roll)?;
                    self.write(side, &a, targets);
                }
                if s >= 1.0 {
                    // Standing again on the new stance: its pose is the new home, and the
                    // capture point is watched from the next tick on.
                    let n = self.home.len();
                    self.home.copy_from_slice(&targets[..n]);
                    self.steps += 1;
                    self.phase = RecoveryPhase::Standing;
                }
                Ok(true)
            }
        }
    }

    /// Where a step adjusted from a walk puts the swing foot `side`'s sole point (x, y)
    /// \[m\], the stance sole at `stance`: the walk's `planned` foothold, moved only as far
    /// as the capture point predicted `left` \[s\] ahead (the ZMP held at the stance
    /// foot's point nearest it, [`predicted_capture_point`]) needs: on an axis where it
    /// would be beyond the support of the two feet, the sole point goes
    /// [`RecoveryStepParams::overshoot`] beyond it. Sideways only outward (the legs
    /// cannot cross), and at most [`RecoveryStepParams::max_step`] from the plan on each
    /// axis.
    fn walk_foothold(
        &self,
        side: Side,
        stance: &Vector3<f64>,
        planned: Vector2<f64>,
        xi: Vector2<f64>,
        omega: f64,
        left: f64,
    ) -> Vector2<f64> {
        let p = self.params;
        let (si, wi) = (index(side.other()), index(side));
        let at = stance.xy();
        let (sx, sy) = self.foot_box(si, at);
        let xi_t = predicted_capture_point(xi, (sx, sy), omega, left);
        let mut aim = planned + at;
        let (wx, wy) = self.foot_box(wi, aim);
        let (lo, hi) = (sx[0].min(wx[0]), sx[1].max(wx[1]));
        if xi_t.x > hi {
            aim.x = xi_t.x + p.overshoot;
        } else if xi_t.x < lo {
            aim.x = xi_t.x - p.overshoot;
        }
        // Outward is +y for the left foot, −y for the right.
        let out = if side == Side::Left { 1.0 } else { -1.0 };
        let edge = if side == Side::Left { wy[1] } else { wy[0] };
        if out * (xi_t.y - edge) > 0.0 {
            aim.y = xi_t.y + out * p.overshoot;
        }
        let planned = planned + at;
        Vector2::new(
            aim.x.clamp(planned.x - p.max_step, planned.x + p.max_step),
            planned.y + out * (out * (aim.y - planned.y)).clamp(0.0, p.max_step),
        )
    }

    /// While walking, each tick of single support on `stance` (the swing foot meant to
    /// land at `planned` (x, y) from the stance sole \[m\] in `left` \[s\]): estimates
    /// the state from the stance sole and, when the capture point predicted at that
    /// touch-down ([`predicted_capture_point`]) is beyond the support the planned step
    /// makes (the hull of both feet's sensors) by more than
    /// [`RecoveryStepParams::trigger_margin`], starts a step of the swing foot from where
    /// it is, toward the planned foothold moved as far as the capture point needs (module
    /// documentation), taking the legs from the walk's `targets` (held as they are for the
    /// stance leg) and writing the step's. Returns whether the step took over; from then
    /// on [`Self::tick`] runs it.
    pub fn watch_walk(
        &mut self,
        input: &ControlInput<'_>,
        stance: Side,
        planned: Vector2<f64>,
        left: f64,
        targets: &mut [f64],
    ) -> Result<bool> {
        dany_core::error::finite("planned x", planned.x)?;
        dany_core::error::finite("planned y", planned.y)?;
        dany_core::error::finite("left", left)?;
        if self.overflow {
            return Err(crate::Error::Value {
                parameter: "foot_of_sensor".into(),
                value: format!("{:?}", self.foot_of_sensor),
                accepted: format!(
                    "at most {MAX_FOOT_POINTS} sensors on a foot to step while walking"
                ),
            });
        }
        let side = stance.other();
        let (si, wi) = (index(stance), index(side));
        // The feet from the stance sole, which is on the floor at the origin.
        let soles = self.soles_from_pelvis(input);
        let mut feet = soles.map(|f| f - soles[si]);
        let mut on_floor = [true; 2];
        on_floor[wi] = false;
        let m = self.measure(input, Some(stance), &feet, on_floor)?;
        // A stance foot tipped on an edge puts its sole point elsewhere: the swing foot
        // is where the pelvis estimated from that sole puts it.
        feet[wi] += m.sole - feet[si];
        // The support of the planned step, stretched along the walk by its margin.
        let mut pts = [[0.0; 2]; 4 * MAX_FOOT_POINTS];
        let mut n = 0;
        let ahead = self.params.walk_sagittal_margin;
        for (foot, at) in [(si, Vector2::zeros()), (wi, planned)] {
            for pt in &self.points[foot][..self.counts[foot]] {
                for dx in [-ahead, ahead] {
                    pts[n] = [at.x + pt[0] + dx, at.y + pt[1]];
                    n += 1;
                }
            }
        }
        let hull = dany_core::zmp::SupportPolygon::<{ 4 * MAX_FOOT_POINTS }>::new(&pts[..n])?;
        let xi_t =
            predicted_capture_point(m.xi, self.foot_box(si, Vector2::zeros()), m.omega, left);
        // (A NaN estimate takes no step.)
        let margin = hull.margin(xi_t.into());
        if !(margin < -self.params.trigger_margin) {
            return Ok(false);
        }
        self.feet = Some(feet);
        self.swing_from = feet[wi];
        self.walk_aim = Some(planned);
        let n = self.home.len().min(targets.len());
        self.home[..n].copy_from_slice(&targets[..n]);
        self.phase = RecoveryPhase::Swing {
            side,
            start: input.time,
        };
        self.tick(input, targets)
    }

    /// The leg's angles \[rad\] for the sole point at `local` (pelvis frame) with the sole
    /// turned from flat (in the pelvis frame) by `pitch` then `roll` \[rad\] about its
    /// ankle: the ankle point is where that turned sole puts it, reached by
    /// [`Self::reach`], and the ankle joints add the turn (to first order in the hip roll).
    fn posed(&self, side: Side, local: &Vector3<f64>, pitch: f64, roll: f64) -> Result<LegAngles> {
        let up = Vector3::new(0.0, 0.0, self.geometry.ankle_height);
        let turned = rot_y(pitch) * rot_x(roll);
        let mut a = self.reach(side, &(local + turned * up - up))?;
        a[3] += pitch;
        a[4] += roll;
        Ok(a)
    }

    /// The leg's inverse kinematics for the sole at `local` (pelvis frame), the target
    /// pulled toward under the hip (horizontally) until the leg reaches it.
    fn reach(&self, side: Side, local: &Vector3<f64>) -> Result<LegAngles> {
        let g = &self.geometry;
        if let Ok(a) = g.ik(side, local) {
            return Ok(a);
        }
        let hip = g.hip_point(side);
        let at = |m: f64| {
            Vector3::new(
                hip.x + m * (local.x - hip.x),
                hip.y + m * (local.y - hip.y),
                local.z,
            )
        };
        // Horizontally first; if even under the hip is too far, along the whole line.
        let line = |m: f64| hip + m * (local - hip);
        let pull: &dyn Fn(f64) -> Vector3<f64> = if g.ik(side, &at(0.0)).is_ok() {
            &at
        } else {
            &line
        };
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..40 {
            let m = 0.5 * (lo + hi);
            if g.ik(side, &pull(m)).is_ok() {
                lo = m;
            } else {
                hi = m;
            }
        }
        Ok(g.ik(side, &pull(lo))?)
    }

    fn write(&self, side: Side, a: &LegAngles, targets: &mut [f64]) {
        for (k, &j) in self.legs[index(side)].iter().enumerate() {
            targets[j] = a[k];
        }
    }
}
