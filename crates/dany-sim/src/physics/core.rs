//! What the 3D and the planar simulations share: [`RobotSim`], the state around the physics
//! (joints, servos, sensors, pushes, the log) with the methods written once for both, over
//! a [`Physics`], the rapier side that each model implements ([`crate::world::Rapier3d`],
//! [`crate::planar::RapierPlanar`]). [`crate::Simulation`] and [`crate::PlanarSimulation`]
//! are the two instances.

use crate::controller::Imu;
use crate::error::Result;
use crate::log::{LinkPose, Log};
use crate::model::Robot;
use crate::run::SimConfig;
use crate::sensing::SensorBank;
use crate::world::{Push, Snapshot};

/// A simulated robot: the state that every model has (joint positions and velocities,
/// servo targets and torques, sensor forces and readings, pushes, time and the log) and
/// the physics `P` that moves it. Use it as [`crate::Simulation`] (3D) or
/// [`crate::PlanarSimulation`] (the sagittal and frontal models).
#[derive(Clone)]
pub struct RobotSim<P> {
    pub(crate) robot: Robot,
    pub(crate) config: SimConfig,
    pub(crate) steps_per_tick: usize,
    pub(crate) steps_per_log: usize,
    // Per actuated joint.
    pub(crate) targets: Vec<f64>,
    /// The targets as they reach the servos (after [`crate::RobotVariation::servo_delay`]).
    pub(crate) arrived: Vec<f64>,
    pub(crate) delay: crate::run::DelayLine,
    pub(crate) motor_targets: Vec<f64>,
    pub(crate) q: Vec<f64>,
    pub(crate) qd: Vec<f64>,
    pub(crate) torque: Vec<f64>,
    // Per sensor.
    pub(crate) true_forces: Vec<f64>,
    pub(crate) readings: Vec<f64>,
    pub(crate) sensor_local: Vec<[f64; 2]>,
    pub(crate) sensor_world: Vec<[f64; 3]>,
    /// The floor's force on each sensor ball, world frame (normal and friction) \[N\].
    pub(crate) contact_force: Vec<[f64; 3]>,
    pub(crate) foot_of_sensor: Vec<usize>,
    pub(crate) bank: SensorBank,
    // Per foot.
    pub(crate) foot_cop: Vec<Option<[f64; 2]>>,
    pub(crate) pushes: Vec<Push>,
    /// Whether the last step applied user forces or torques (pushes, saturated servos):
    /// they must be cleared before this one.
    pub(crate) forces_applied: bool,
    pub(crate) time: f64,
    pub(crate) step: u64,
    /// The pelvis's height above the floor plane at home \[m\] (the fall test's reference).
    pub(crate) home_height: f64,
    // Per link: the world pose written into each log row (filled by `record`).
    pub(crate) link_world: Vec<LinkPose>,
    pub(crate) log: Log,
    /// The rapier side.
    pub(crate) physics: P,
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for crate::world::Rapier3d {}
    impl Sealed for crate::planar::RapierPlanar {}
}

/// The rapier side of a model: what the methods of [`RobotSim`] that depend on the physics
/// ask of it. Implemented by [`crate::world::Rapier3d`] and
/// [`crate::planar::RapierPlanar`] (sealed). Call them through the methods of the same
/// names on [`crate::Simulation`] and [`crate::PlanarSimulation`] (`joint_limits` is
/// internal: [`RobotSim::set_targets`] and the controller tick clamp to it).
pub trait Physics: Clone + sealed::Sealed {
    /// One physics step of `dt`.
    fn step(sim: &mut RobotSim<Self>) -> Result<()>;
    /// Appends the current state as one row of the log.
    fn record(sim: &mut RobotSim<Self>);
    /// The lower and upper limits of actuated joint `k` \[rad\].
    fn joint_limits(sim: &RobotSim<Self>, k: usize) -> (f64, f64);
    /// The torso IMU.
    fn imu(sim: &RobotSim<Self>) -> Imu;
    /// The base's position \[m\] and orientation quaternion (w, x, y, z).
    fn base_pose(sim: &RobotSim<Self>) -> ([f64; 3], [f64; 4]);
    /// The true centre of mass in the world frame \[m\].
    fn com(sim: &RobotSim<Self>) -> [f64; 3];
    /// The combined ZMP from the readings \[m\].
    fn zmp(sim: &RobotSim<Self>) -> Option<[f64; 2]>;
    /// The combined centre of pressure of the true contact forces \[m\].
    fn true_zmp(sim: &RobotSim<Self>) -> Option<[f64; 2]>;
    /// The combined ZMP's signed distance from the support's edge, positive inside \[m\].
    fn support_margin(sim: &RobotSim<Self>) -> Option<f64>;
    /// Whether the robot has fallen.
    fn fallen(sim: &RobotSim<Self>) -> bool;
}

impl<P: Physics> RobotSim<P> {
    /// One physics step of `dt`: floor motion, pushes, servo targets, rapier, then the
    /// state, the sensors and the servo torques are read back. A NaN or a runaway value
    /// stops with [`crate::Error::Unstable`].
    pub fn step(&mut self) -> Result<()> {
        P::step(self)
    }

    /// Appends the current state as one row of the log (the link poses included).
    pub fn record(&mut self) {
        P::record(self)
    }

    /// The torso IMU: the root link's orientation and body-frame angular velocity (in a
    /// planar model, a rotation about the plane's normal).
    pub fn imu(&self) -> Imu {
        P::imu(self)
    }

    /// The base (root link) position \[m\] and orientation quaternion (w, x, y, z).
    pub fn base_pose(&self) -> ([f64; 3], [f64; 4]) {
        P::base_pose(self)
    }

    /// The true centre of mass of the robot in the world frame (out-of-plane coordinate 0
    /// in a planar model) \[m\].
    pub fn com(&self) -> [f64; 3] {
        P::com(self)
    }

    /// The combined ZMP in the world frame from the readings: force-weighted over every
    /// sensor of both feet (E5's physical combined ZMP) \[m\]; `None` without load.
    pub fn zmp(&self) -> Option<[f64; 2]> {
        P::zmp(self)
    }

    /// The combined centre of pressure from the true contact forces \[m\].
    pub fn true_zmp(&self) -> Option<[f64; 2]> {
        P::true_zmp(self)
    }

    /// Signed distance of the combined ZMP from the edge of the support polygon (the
    /// convex hull of the loaded sensors' contact points; in a planar model the span of
    /// the loaded contacts along the plane \[4.8\]), positive inside \[m\].
    pub fn support_margin(&self) -> Option<f64> {
        P::support_margin(self)
    }

    /// Whether the robot has fallen: torso tilt beyond `fall_tilt`, or the pelvis below
    /// half its home height above the floor plane.
    pub fn fallen(&self) -> bool {
        P::fallen(self)
    }

    /// The end and the midpoint of the next physics step \[s\]. Time is counted in steps (a
    /// running sum of dt drifts: after 1000 steps of 1 ms it is 1.0000000000000007 s, and a
    /// push window would catch one step too many).
    pub(crate) fn next_step_times(&self) -> (f64, f64) {
        let dt = self.config.dt;
        ((self.step + 1) as f64 * dt, self.time + 0.5 * dt)
    }

    /// Whether any push acts on the step whose midpoint is `t_mid` \[s\].
    pub(crate) fn pushing_at(&self, t_mid: f64) -> bool {
        self.pushes.iter().any(|p| p.acts_at(t_mid))
    }

    /// Ends a physics step that rapier has taken: the clock moves to `t_next` \[s\], and
    /// whether user forces were applied (a push, a saturated servo) is remembered, so
    /// that the next step clears them.
    pub(crate) fn finish_step(&mut self, t_next: f64, forces_applied: bool) {
        self.forces_applied = forces_applied;
        self.time = t_next;
        self.step += 1;
    }

    /// The lower and upper limits of actuated joint `k` \[rad\].
    pub(crate) fn joint_limits(&self, k: usize) -> (f64, f64) {
        P::joint_limits(self, k)
    }

    /// The robot model (in a planar model, the one it was derived from).
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The settings.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Simulated time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Physics steps taken.
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// Joint positions \[rad\], per actuated joint.
    pub fn joint_positions(&self) -> &[f64] {
        &self.q
    }

    /// Joint velocities \[rad/s\].
    pub fn joint_velocities(&self) -> &[f64] {
        &self.qd
    }

    /// Commanded joint targets \[rad\].
    pub fn targets(&self) -> &[f64] {
        &self.targets
    }

    /// The servos' rate-limited targets (what the position loops track now) \[rad\].
    pub fn motor_targets(&self) -> &[f64] {
        &self.motor_targets
    }

    /// Torque each servo applies, from the servo law
    /// τ = clamp(k·(q* − q) − d·q̇, ±τ_max) at the end of the last step \[N·m\].
    pub fn joint_torques(&self) -> &[f64] {
        &self.torque
    }

    /// Force-sensor (contact) readings after the sensor model \[N\].
    pub fn sensor_forces(&self) -> &[f64] {
        &self.readings
    }

    /// True normal contact force at each sensor: Σ normal impulses / dt \[N\].
    pub fn true_sensor_forces(&self) -> &[f64] {
        &self.true_forces
    }

    /// Total true contact force under foot `foot` (an index into the model's
    /// feet) \[N\]; 0 for no such foot.
    pub fn true_foot_load(&self, foot: usize) -> f64 {
        self.true_forces
            .iter()
            .zip(&self.foot_of_sensor)
            .filter(|&(_, &k)| k == foot)
            .map(|(f, _)| f)
            .sum()
    }

    /// Each sensor's contact point in the world frame (out-of-plane coordinate 0 in
    /// a planar model) \[m\].
    pub fn sensor_positions(&self) -> &[[f64; 3]] {
        &self.sensor_world
    }

    /// Each foot's centre of pressure in its own frame from the readings \[4.9\] \[m\].
    pub fn foot_cops(&self) -> &[Option<[f64; 2]>] {
        &self.foot_cop
    }

    /// Saves the current state: see [`Snapshot`].
    pub fn snapshot(&self) -> Snapshot<Self> {
        Snapshot(Box::new(self.clone()))
    }

    /// Goes back to a saved state (of this simulation or of one built with the same
    /// robot and settings): running on from it repeats the saved run bit for bit.
    pub fn restore(&mut self, snapshot: &Snapshot<Self>) {
        self.clone_from(&snapshot.0);
    }

    /// The foot (an index into the model's feet) that each sensor belongs to.
    pub fn sensor_feet(&self) -> &[usize] {
        &self.foot_of_sensor
    }

    /// Each sensor's contact point in its foot's frame, x and y \[m\] (where each
    /// foot's centre of pressure \[4.9\] is computed).
    pub fn sensor_foot_points(&self) -> &[[f64; 2]] {
        &self.sensor_local
    }

    /// The floor's force on each sensor over the last step, world frame: the
    /// normal force ([`Self::true_sensor_forces`] is its size) plus friction \[N\].
    pub fn contact_forces(&self) -> &[[f64; 3]] {
        &self.contact_force
    }

    /// The ground-reaction wrench on foot `foot` (an index into the model's feet)
    /// from its sensors' contact forces at their contact points: the force \[N\]
    /// and the moment about the world origin \[N·m\], world frame. Zero for no
    /// such foot.
    pub fn foot_wrench(&self, foot: usize) -> ([f64; 3], [f64; 3]) {
        let (mut f, mut m) = ([0.0; 3], [0.0; 3]);
        for ((c, p), &k) in self
            .contact_force
            .iter()
            .zip(&self.sensor_world)
            .zip(&self.foot_of_sensor)
        {
            if k != foot {
                continue;
            }
            for a in 0..3 {
                f[a] += c[a];
            }
            m[0] += p[1] * c[2] - p[2] * c[1];
            m[1] += p[2] * c[0] - p[0] * c[2];
            m[2] += p[0] * c[1] - p[1] * c[0];
        }
        (f, m)
    }

    /// The ZMP on the plane z = 0 of the true contact forces (normal and friction)
    /// at the sensors' contact points, \[4.1\]–\[4.4\] (`dany_core::zmp::from_wrenches`)
    /// \[m\]; `None` below 1 N of vertical load. On a flat floor it is the true
    /// centre of pressure ([`Self::true_zmp`]).
    pub fn wrench_zmp(&self) -> Option<[f64; 2]> {
        dany_core::zmp::from_wrenches(
            &self.sensor_world,
            &self.contact_force,
            None,
            crate::sensing::MIN_FORCE,
        )
        .ok()
    }

    /// The floor's current tilt angle \[rad\].
    pub fn floor_angle(&self) -> f64 {
        self.config.floor.angle_at(self.time)
    }

    /// The log recorded so far.
    pub fn log(&self) -> &crate::log::Log {
        &self.log
    }

    /// Reserves room in the log for `rows` more rows, so that [`Self::record`]
    /// allocates nothing for them (the run loop reserves for its own run).
    pub fn reserve_log(&mut self, rows: usize) {
        self.log.reserve(rows);
    }

    /// Takes the log out, leaving an empty one with the same columns.
    pub fn take_log(&mut self) -> crate::log::Log {
        let empty = self.log.empty_like();
        std::mem::replace(&mut self.log, empty)
    }

    /// Sets all joint targets \[rad\] (length = number of actuated joints, finite
    /// values; clamped to the joint limits).
    pub fn set_targets(&mut self, targets: &[f64]) -> crate::error::Result<()> {
        dany_core::error::same_length("targets", self.targets.len(), targets.len())?;
        for &t in targets {
            dany_core::error::finite("targets", t)?;
        }
        for (k, &t) in targets.iter().enumerate() {
            let (lower, upper) = P::joint_limits(self, k);
            self.targets[k] = t.clamp(lower, upper);
        }
        Ok(())
    }

    /// Schedules a push: `force` \[N\] at `point` \[m\] in the frame of link `link`
    /// (projected onto the plane in a planar model). Pushes that have ended are dropped
    /// (time only runs forward), so a push a tick, as a growing force takes, keeps the list
    /// short and allocates nothing once it has grown. Errors: link out of range,
    /// non-finite values, duration ≤ 0.
    pub fn add_push(&mut self, push: crate::world::Push) -> crate::error::Result<()> {
        if push.link >= self.robot.links.len() {
            return Err(dany_core::Error::OutOfRange {
                parameter: "push link",
                value: push.link as f64,
                accepted: dany_core::Interval::closed(0.0, self.robot.links.len() as f64 - 1.0),
            }
            .into());
        }
        for v in push.point.iter().chain(&push.force) {
            dany_core::error::finite("push", *v)?;
        }
        dany_core::error::finite("push start", push.start)?;
        dany_core::error::positive("push duration", push.duration)?;
        let now = self.time;
        self.pushes.retain(|p| p.start + p.duration > now);
        self.pushes.push(push);
        Ok(())
    }

    /// The lateral total \[4.10\] from the readings (E5 convention) \[m\] (0 in the
    /// sagittal plane, where every contact is on the foot's midline).
    pub fn lateral_total(&self) -> Option<f64> {
        if self.foot_cop.len() < 2 {
            return None;
        }
        crate::sensing::lateral_total(
            self.foot_cop[0].map(|c| c[1]),
            self.foot_cop[1].map(|c| c[1]),
        )
    }

    /// The sensor processing of one step: the sensor model on the true forces, then
    /// each foot's centre of pressure \[4.9\] in its own frame. Allocates nothing.
    pub fn process_sensors(&mut self) {
        self.bank.process(&self.true_forces, &mut self.readings);
        crate::sensing::foot_cops(
            &self.foot_of_sensor,
            &self.sensor_local,
            &self.readings,
            &mut self.foot_cop,
        );
    }

    /// One controller tick: builds the [`crate::ControlInput`] from the current
    /// state and lets `controller` write the targets (validated: finite, clamped to
    /// the joint limits). Allocates nothing itself.
    pub fn control_tick(
        &mut self,
        controller: &mut dyn crate::controller::Controller,
        scratch: &mut [f64],
    ) -> crate::error::Result<()> {
        let n = self.targets.len();
        let scratch = &mut scratch[..n];
        scratch.copy_from_slice(&self.targets);
        let input = crate::controller::ControlInput {
            time: self.time,
            period: self.config.control_period,
            joint_positions: &self.q,
            joint_velocities: &self.qd,
            joint_targets: &self.targets,
            sensor_forces: &self.readings,
            sensor_points: &self.sensor_local,
            foot_cop: &self.foot_cop,
            lateral_total: self.lateral_total(),
            zmp: self.zmp(),
            imu: self.imu(),
        };
        controller.tick(&input, scratch)?;
        for (k, &t) in scratch.iter().enumerate() {
            if !t.is_finite() {
                return Err(dany_core::Error::NotFinite {
                    parameter: "controller target",
                    value: t,
                }
                .into());
            }
            let (lower, upper) = P::joint_limits(self, k);
            self.targets[k] = t.clamp(lower, upper);
        }
        Ok(())
    }

    /// The world pose of every link frame (model order): origin x, y, z \[m\] and
    /// orientation quaternion w, x, y, z, as of the last log row (see
    /// [`crate::Log`]).
    pub fn link_poses(&self) -> &[crate::log::LinkPose] {
        &self.link_world
    }

    /// Appends the current state as one row of the log, the link poses already
    /// updated; `floor_axis` names the floor angle's axis.
    pub(crate) fn push_log_row(&mut self, floor_axis: crate::floor::TiltAxis) {
        let (base_p, base_q) = self.base_pose();
        let row = crate::log::Row {
            time: self.time,
            base_p,
            base_q,
            imu: self.imu(),
            q: &self.q,
            qd: &self.qd,
            targets: &self.targets,
            torque: &self.torque,
            readings: &self.readings,
            true_forces: &self.true_forces,
            sensor_world: &self.sensor_world,
            foot_cop: &self.foot_cop,
            foot_of_sensor: &self.foot_of_sensor,
            lateral: self.lateral_total(),
            zmp: self.zmp(),
            true_zmp: self.true_zmp(),
            wrench_zmp: self.wrench_zmp(),
            com: self.com(),
            margin: self.support_margin(),
            floor: self.floor_angle(),
            floor_axis,
            links: &self.link_world,
        };
        self.log.push_row(&row);
    }

    /// Runs for `duration` \[s\] with `controller` ticking every controller period
    /// (the first tick at the current time), recording the log every log period.
    /// `progress` is called after every tick with the fraction done; returning
    /// `false` stops the run.
    ///
    /// Errors: duration < 0 or not finite; a controller error; numerical blow-up.
    pub fn run(
        &mut self,
        duration: f64,
        controller: &mut dyn crate::controller::Controller,
        progress: Option<&mut dyn FnMut(f64) -> bool>,
    ) -> crate::error::Result<crate::run::RunStats> {
        crate::run::run_fixed_step(self, duration, controller, progress)
    }
}

impl<P: Physics> crate::run::Plant for RobotSim<P> {
    fn physics_steps(&self) -> u64 {
        self.step
    }
    fn timing(&self) -> (f64, usize, usize) {
        (self.config.dt, self.steps_per_tick, self.steps_per_log)
    }
    fn settings(&self) -> &crate::run::SimConfig {
        &self.config
    }
    fn num_joints(&self) -> usize {
        self.targets.len()
    }
    fn physics_step(&mut self) -> crate::error::Result<()> {
        self.step()
    }
    fn tick(
        &mut self,
        controller: &mut dyn crate::controller::Controller,
        scratch: &mut [f64],
    ) -> crate::error::Result<()> {
        self.control_tick(controller, scratch)
    }
    fn record_row(&mut self) {
        self.record()
    }
    fn has_fallen(&self) -> bool {
        self.fallen()
    }
    fn log_mut(&mut self) -> &mut crate::log::Log {
        &mut self.log
    }
}
