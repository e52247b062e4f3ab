//! The 3D simulation of a robot model with rapier3d: the multibody, the servos, the foot
//! force sensors, the floor's body, pushes, the IMU, the state and snapshots. The floor's
//! geometry is [`crate::floor`], the fixed-step loop and its settings [`crate::run`].

use crate::physics::core::{Physics, RobotSim};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

use crate::controller::Imu;
use crate::error::{Error, Result};
use crate::log::{LinkPose, Log};
use crate::model::{JointKind, Robot};
use crate::sensing::{self, MAX_SUPPORT_POINTS, MIN_FORCE, SensorBank};

// The floor and the loop's settings have their own modules; these names stay reachable here.
pub use crate::floor::{Floor, TiltAxis};
pub use crate::run::{RunStats, SimConfig, steps_per};

/// A push: a force applied for a while at a point of a link.
#[derive(Debug, Clone, PartialEq)]
pub struct Push {
    /// Index of the link in [`Robot::links`] (see [`Robot::link_index`]).
    pub link: usize,
    /// Point of application in the link frame \[m\].
    pub point: [f64; 3],
    /// Force in the world frame \[N\].
    pub force: [f64; 3],
    /// Start time \[s\].
    pub start: f64,
    /// Duration \[s\] (> 0); the impulse is `force · duration` \[N·s\].
    pub duration: f64,
}

impl Push {
    /// A push on `robot`'s root link (the pelvis) at its centre of mass, where the balance
    /// and walking scenarios push: `force` \[N\] (world frame) from `start` \[s\] for
    /// `duration` \[s\].
    pub fn on_root_com(robot: &Robot, force: [f64; 3], start: f64, duration: f64) -> Self {
        let com = robot.links[robot.root].inertial.com;
        Self {
            link: robot.root,
            point: [com.x, com.y, com.z],
            force,
            start,
            duration,
        }
    }

    /// Whether the push acts on the physics step whose midpoint is `t_mid` \[s\]: the
    /// steps whose midpoint lies in `[start, start + duration)`.
    pub fn acts_at(&self, t_mid: f64) -> bool {
        t_mid >= self.start && t_mid < self.start + self.duration
    }
}

/// How the links of the 3D model are joined in rapier.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JointModel {
    /// Reduced coordinates: one rapier multibody on a floating base (the default). Joints
    /// cannot drift apart; the servo armature enters the joint-space mass matrix exactly,
    /// and so does the servo law: rapier's implicit joint spring and damper (backward
    /// Euler, the contacts solved against the servo-stiffened mass matrix), with the
    /// saturated ±τ_max applied as a torque pair instead when the law exceeds it.
    ///
    /// That formulation replaced rapier's force-based joint motors, which are constraint
    /// rows solved by the same single PGS sweep as the contacts: 15 % faster per step
    /// (42 against 49 µs), the motor and inert limit rows gone, and the open-loop gait
    /// tracks its targets closely enough to walk a 3° frontal slope it fell on before.
    #[default]
    Multibody,
    /// Maximal coordinates: every link a free rigid body, joined by rapier impulse joints
    /// (the multibody's frames and limits, with rapier's force-based motors as the servos).
    /// Joints hold by constraint
    /// stabilisation, so they separate slightly under load; the servo armature is added to
    /// the child link's inertia about the joint axis (a rotor turning with the child link).
    ///
    /// Measured (`cargo bench -p dany-sim --bench sim`): 2.4x faster than the multibody
    /// (17.3 µs against 40.9 µs per 1 ms standing step), standing forces within 1 % of m·g and
    /// the feet flat, joint separation about 0.16 mm; but the balance and walking
    /// controllers tuned on the multibody fall with it (the first single support topples),
    /// so it is not the default.
    ///
    /// Why it falls (10-step walk, compared step by step with the multibody): it is not the
    /// contact nor the joint separation (0.09 mm), but the solve. With one solver iteration
    /// and one PGS sweep the impulses of the 11-link chain do not converge: the stance hip
    /// roll servo lags its target by 0.10 rad at 1.2 s (0.02 rad in the multibody), the
    /// joint axes tilt by 1° (`joint_misalignment` 0.018 rad), the torso rolls off at
    /// 1.53 s. Warm-starting joints, 4 stabilisation iterations, 30–1000 Hz contacts change
    /// nothing; 4 substeps × 4 PGS sweeps walk the 10 steps (ZMP inside for only 61 % of
    /// single support, 9 cm lateral drift) but cost 2.1 s against 1.2 s for the multibody
    /// (figures from before the multibody's servos became joint springs).
    /// The armature as child-link inertia is not the servo's joint-space inertia (0.001
    /// kg·m², up to 130 times the small links'), yet the exact joint-space form (a
    /// backward-Euler inertial term folded into the motor's damping and target velocity)
    /// falls earlier, in double support, for the same lack of convergence.
    Impulse,
}

#[derive(Clone)]
struct JointSlot {
    handle: MultibodyJointHandle,
    link_id: usize,
    assembly_id: usize,
}

/// The spatial axis of a revolute multibody joint's coordinate in rapier (angular x).
const SPRING_AXIS: usize = 3;

/// Natural frequency of the contact softness with impulse joints \[Hz\] (rapier's default
/// is 30 Hz; see [`JointModel::Impulse`]).
const IMPULSE_CONTACT_FREQUENCY: f32 = 300.0;

/// One actuated impulse joint: its handle, its two bodies and its frames on them.
#[derive(Clone)]
struct ImpulseSlot {
    handle: ImpulseJointHandle,
    body1: RigidBodyHandle,
    body2: RigidBodyHandle,
    frame1: Pose,
    frame2: Pose,
}

/// A rapier world that can be copied: its state (bodies, colliders, joints and
/// multibodies, contacts with their warm-start impulses, islands, the broad phase) is
/// cloned; the pipelines and the CCD solver are workspaces and start anew. Used as the
/// `PhysicsWorld` it derefs to.
macro_rules! copyable_physics_world {
    () => {
        struct World(PhysicsWorld);

        impl Clone for World {
            fn clone(&self) -> Self {
                let w = &self.0;
                World(PhysicsWorld {
                    gravity: w.gravity,
                    integration_parameters: w.integration_parameters,
                    physics_pipeline: PhysicsPipeline::new(),
                    collision_pipeline: CollisionPipeline::new(),
                    islands: w.islands.clone(),
                    broad_phase: w.broad_phase.clone(),
                    narrow_phase: w.narrow_phase.clone(),
                    bodies: w.bodies.clone(),
                    colliders: w.colliders.clone(),
                    impulse_joints: w.impulse_joints.clone(),
                    multibody_joints: w.multibody_joints.clone(),
                    soft_bodies: w.soft_bodies.clone(),
                    ccd_solver: CCDSolver::new(),
                })
            }
        }

        impl std::ops::Deref for World {
            type Target = PhysicsWorld;
            fn deref(&self) -> &PhysicsWorld {
                &self.0
            }
        }

        impl std::ops::DerefMut for World {
            fn deref_mut(&mut self) -> &mut PhysicsWorld {
                &mut self.0
            }
        }
    };
}
pub(crate) use copyable_physics_world;

copyable_physics_world!();

/// The physical state of the simulated robot: the floating base's pose and twist and the
/// actuated joints' positions and velocities ([`Simulation::state`],
/// [`Simulation::set_state`]). Values pass through rapier's single precision.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotState {
    /// Position of the base (root link) frame's origin, world frame \[m\].
    pub base_position: [f64; 3],
    /// Orientation of the base, a unit quaternion (w, x, y, z).
    pub base_orientation: [f64; 4],
    /// Velocity of the base frame's origin, world frame \[m/s\].
    pub base_linear_velocity: [f64; 3],
    /// Angular velocity of the base, world frame \[rad/s\].
    pub base_angular_velocity: [f64; 3],
    /// Position of each actuated joint \[rad\].
    pub joint_positions: Vec<f64>,
    /// Velocity of each actuated joint \[rad/s\].
    pub joint_velocities: Vec<f64>,
}

impl RobotState {
    /// Checks the lengths, that every value is finite, the quaternion's norm and each joint
    /// position against its joint's (name, lower, upper) limits \[rad\]; returns the
    /// normalised orientation.
    pub(crate) fn check(&self, joints: &[(&str, f64, f64)]) -> Result<UnitQuaternion<f64>> {
        use dany_core::error::{finite, same_length};
        same_length("joint_positions", joints.len(), self.joint_positions.len())?;
        same_length(
            "joint_velocities",
            joints.len(),
            self.joint_velocities.len(),
        )?;
        for &v in &self.base_position {
            finite("base_position", v)?;
        }
        for &v in &self.base_linear_velocity {
            finite("base_linear_velocity", v)?;
        }
        for &v in &self.base_angular_velocity {
            finite("base_angular_velocity", v)?;
        }
        for (&q, &qd) in self.joint_positions.iter().zip(&self.joint_velocities) {
            finite("joint_positions", q)?;
            finite("joint_velocities", qd)?;
        }
        let [w, x, y, z] = self.base_orientation;
        let q = nalgebra::Quaternion::new(w, x, y, z);
        let norm = q.norm();
        if !(norm.is_finite() && (norm - 1.0).abs() < 1e-3) {
            return Err(Error::Value {
                parameter: "base_orientation".into(),
                value: format!("{:?} (norm {norm})", self.base_orientation),
                accepted: "a unit quaternion (w, x, y, z), norm within 1e-3 of 1".into(),
            });
        }
        for (&(name, lo, hi), &q) in joints.iter().zip(&self.joint_positions) {
            if !(lo..=hi).contains(&q) {
                return Err(Error::Value {
                    parameter: format!("joint_positions[\"{name}\"]"),
                    value: format!("{q} rad"),
                    accepted: format!("[{lo}, {hi}] rad (the joint's limits)"),
                });
            }
        }
        Ok(UnitQuaternion::from_quaternion(q))
    }
}

/// A saved state of a simulation ([`Simulation::snapshot`],
/// [`crate::PlanarSimulation::snapshot`]): everything that evolves, the rapier world with
/// its contacts and warm-start impulses, the sensor filters and noise generator, the
/// servos' targets, pushes and the log. Restoring it and running on repeats the run bit
/// for bit.
#[derive(Clone)]
pub struct Snapshot<S>(pub(crate) Box<S>);

/// The 3D simulation of a robot standing on a floor: the shared state of [`RobotSim`] and
/// the rapier3d side, [`Rapier3d`].
pub type Simulation = RobotSim<Rapier3d>;

/// The rapier3d side of the 3D simulation ([`Simulation`]): the world, the robot's bodies
/// and joints in it, the sensors' colliders and the floor's body.
#[derive(Clone)]
pub struct Rapier3d {
    world: World,
    bodies: Vec<RigidBodyHandle>,
    slots: Vec<JointSlot>,
    impulse_slots: Vec<ImpulseSlot>,
    impulse_fixed: Vec<ImpulseSlot>,
    joint_model: JointModel,
    /// The robot joint of each actuated joint.
    actuated: Vec<usize>,
    sensor_colliders: Vec<ColliderHandle>,
    floor_body: RigidBodyHandle,
    floor_collider: ColliderHandle,
}

fn v3(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

fn quat(r: &UnitQuaternion<f64>) -> Rotation {
    Rotation::from_xyzw(r.i as f32, r.j as f32, r.k as f32, r.w as f32).normalize()
}

fn pose(iso: &Isometry3<f64>) -> Pose {
    Pose::from_parts(v3(&iso.translation.vector), quat(&iso.rotation))
}

const GROUP_SENSOR: Group = Group::GROUP_1;
const GROUP_FLOOR: Group = Group::GROUP_2;

/// The force of a contact pair on collider `on` over the last step, world frame \[N\]:
/// the normal impulses along the manifold normal and the friction impulses, divided by
/// `dt`. rapier keeps each contact's step total of the friction impulse in its tangent
/// basis (not stored) and the last solver substep's friction impulse as a world vector:
/// the force takes its direction from the latter and its size from the former (exact with
/// one substep, the default).
fn contact_force_on(pair: &ContactPair, on: ColliderHandle, dt: f64) -> [f64; 3] {
    // The impulses act on collider1's body along −normal (normal: from 1 to 2).
    let sign = if pair.collider1 == on { 1.0 } else { -1.0 };
    let mut f = Vector::ZERO;
    for m in pair.solver_manifolds() {
        for p in &m.points {
            f -= m.data.normal * p.data.impulse;
            let w = p.data.warmstart_tangent_world;
            let size = p.data.tangent_impulse.norm();
            if size > 0.0 && w.length() > 0.0 {
                f += w.normalize() * size;
            }
        }
    }
    [f.x, f.y, f.z].map(|c| sign * c as f64 / dt)
}

impl Simulation {
    /// The default robot (the Dany walker) with `config`.
    pub fn dany_walker(config: SimConfig) -> Result<Self> {
        Self::new(Robot::dany_walker()?, config)
    }

    /// Builds the rapier world for `robot`: a multibody with a floating base at the home
    /// pose, its lowest sensor touching the floor.
    ///
    /// Errors: `dt` outside (0, 0.01] \[s\], a controller or log period that is not a whole
    /// multiple of `dt`, a bad sensor model or floor profile, friction < 0, zero solver
    /// iterations, a fall tilt outside (0, π].
    pub fn new(robot: Robot, config: SimConfig) -> Result<Self> {
        Self::with_joint_model(robot, config, JointModel::default())
    }

    /// The default robot (the Dany walker) with `config`, joined as `joints`.
    pub fn dany_walker_with(config: SimConfig, joints: JointModel) -> Result<Self> {
        Self::with_joint_model(Robot::dany_walker()?, config, joints)
    }

    /// As [`Simulation::new`], with the links joined as `joints` (a multibody or impulse
    /// joints, see [`JointModel`]). Same errors as [`Simulation::new`].
    pub fn with_joint_model(
        mut robot: Robot,
        config: SimConfig,
        joints: JointModel,
    ) -> Result<Self> {
        let (steps_per_tick, steps_per_log) = config.validate()?;
        config.robot.apply(&mut robot);
        let bank = SensorBank::new(
            config.sensor.clone(),
            robot.sensors.len(),
            config.dt,
            config.seed,
        )?;

        // Forward kinematics at the home pose, pelvis at the origin.
        let n_links = robot.links.len();
        let mut link_pose = robot.home_link_poses();
        // The robot stands aligned with the floor as it is at t = 0: on a slope (or a tilt
        // profile that starts tilted) the home pose is turned with the floor about its axis,
        // feet flat on it, as held joints stand on a floor ramped to that angle. (An upright
        // start dropped the downhill foot onto its edge: 10 degrees fell in 0.5 s.)
        let floor_rot = config.floor.rotation_f64(0.0);
        for p in &mut link_pose {
            *p = floor_rot * *p;
        }
        // Heights above the floor plane (through the origin, normal n), sloped or not.
        let n0 = config.floor.normal(0.0);
        let lowest = robot
            .sensors
            .iter()
            .map(|s| n0.dot(&(link_pose[s.link] * nalgebra::Point3::from(s.point)).coords))
            .fold(f64::INFINITY, f64::min);
        // Straight up until the lowest sensor is a tenth of a millimetre above the floor:
        // the robot settles onto it.
        let lift = Vector3::new(0.0, 0.0, (1e-4 - lowest) / n0.z);
        for p in &mut link_pose {
            p.translation.vector += lift;
        }

        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -9.81);
        world.integration_parameters.dt = config.dt as f32;
        world.integration_parameters.num_solver_iterations = config.solver_iterations;
        // Contact recycling keeps a pair's contact normal and points frozen while the pair
        // moves less than 5 cm: far too coarse for a 0.3 m robot on a tilting floor (the
        // normals stayed vertical while the floor tilted). Always recompute contacts.
        world.integration_parameters.contact_recycling = false;
        if joints == JointModel::Impulse {
            // Rapier's contact softness is a spring relative to the effective mass of the
            // contact: a lone foot body (maximal coordinates) instead of the whole robot
            // (multibody), so the default 30 Hz let the heel sink 4 mm and the robot pitch
            // 2 degrees back. Stiffen it so the feet stay flat as in the multibody.
            let f = IMPULSE_CONTACT_FREQUENCY;
            world
                .integration_parameters
                .contact_softness
                .natural_frequency = f;
            world
                .integration_parameters
                .static_contact_softness
                .natural_frequency = f;
        }

        // Floor: a kinematic half-space whose boundary plane passes through the body origin,
        // the point the floor turns about. It has no edges, and no mass: its centre of mass
        // is the body origin, so the contacts see a surface point move as the floor's
        // rotation about its axis says. (A 10 cm slab of density 1 put the centre of mass
        // 5 cm below the surface: the contacts turned about it, and the feet slid across a
        // tilting floor by 50 mm per radian.)
        let floor_body = world.insert_body(
            RigidBodyBuilder::kinematic_position_based()
                .rotation(Vector::ZERO)
                .can_sleep(false),
        );
        let floor_collider = world.insert_collider(
            ColliderBuilder::halfspace(rapier3d::na::Unit::new_unchecked(Vector::Z))
                .density(0.0)
                .friction(config.friction as f32)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .restitution(0.0)
                .collision_groups(InteractionGroups::new(
                    GROUP_FLOOR,
                    GROUP_SENSOR,
                    InteractionTestMode::And,
                )),
            Some(floor_body),
        );
        {
            let rot = config.floor.rotation(0.0);
            let fb = &mut world.bodies[floor_body];
            fb.set_position(Pose::from_rotation(rot), true);
        }

        // Links as dynamic bodies with their URDF mass properties.
        let mut bodies = Vec::with_capacity(n_links);
        for (i, link) in robot.links.iter().enumerate() {
            let inr = &link.inertial;
            let mut m = inr.inertia;
            if joints == JointModel::Impulse
                && let Some(j) = robot
                    .joints
                    .iter()
                    .find(|j| j.child == i && j.kind != JointKind::Fixed)
            {
                // The rotor's inertia about the joint axis (child frame), see JointModel::Impulse.
                let a = j.axis.normalize();
                m += a * a.transpose() * j.servo.armature;
            }
            let mat = Matrix::from_cols_array(&[
                m[(0, 0)] as f32,
                m[(1, 0)] as f32,
                m[(2, 0)] as f32,
                m[(0, 1)] as f32,
                m[(1, 1)] as f32,
                m[(2, 1)] as f32,
                m[(0, 2)] as f32,
                m[(1, 2)] as f32,
                m[(2, 2)] as f32,
            ]);
            let mprops = MassProperties::with_inertia_matrix(v3(&inr.com), inr.mass as f32, mat);
            let rb = RigidBodyBuilder::dynamic()
                .pose(pose(&link_pose[i]))
                .additional_mass_properties(mprops)
                .can_sleep(false);
            bodies.push(world.insert_body(rb));
        }
        // Sensor balls: the only ground contacts.
        let mut sensor_colliders = Vec::with_capacity(robot.sensors.len());
        for s in &robot.sensors {
            let centre = s.point + Vector3::new(0.0, 0.0, s.radius);
            let c = ColliderBuilder::ball(s.radius as f32)
                .translation(v3(&centre))
                .density(0.0)
                .friction(config.friction as f32)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .restitution(0.0)
                .collision_groups(InteractionGroups::new(
                    GROUP_SENSOR,
                    GROUP_FLOOR,
                    InteractionTestMode::And,
                ));
            sensor_colliders.push(world.insert_collider(c, Some(bodies[s.link])));
        }

        // Joints, parent before child (the model's joint order is topological).
        let mut handles = Vec::with_capacity(robot.joints.len());
        let mut impulse_slots = Vec::new();
        let mut impulse_fixed = Vec::new();
        for j in &robot.joints {
            let data: GenericJoint = if j.kind == JointKind::Fixed {
                GenericJointBuilder::new(JointAxesMask::LOCKED_FIXED_AXES)
                    .local_frame1(Pose::from_parts(
                        v3(&j.origin_xyz),
                        quat(&UnitQuaternion::from_rotation_matrix(&j.origin_rot)),
                    ))
                    .build()
            } else {
                // Rapier's revolute joint turns about the joint frame's x axis: align x with the axis.
                let align = GenericJoint::complete_ang_frame(v3(&j.axis));
                let frame1 = Pose::from_parts(
                    v3(&j.origin_xyz),
                    quat(&UnitQuaternion::from_rotation_matrix(&j.origin_rot)) * align,
                );
                let mut b = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                    .local_frame1(frame1)
                    .local_frame2(Pose::from_rotation(align));
                if joints == JointModel::Impulse {
                    // The multibody's servos are joint springs (see `Simulation::step`).
                    b = b
                        .motor_model(JointAxis::AngX, MotorModel::ForceBased)
                        .motor_position(
                            JointAxis::AngX,
                            j.home as f32,
                            j.servo.stiffness as f32,
                            j.servo.damping as f32,
                        )
                        .motor_max_force(JointAxis::AngX, j.servo.torque_limit as f32);
                }
                if j.kind == JointKind::Revolute {
                    b = b.limits(JointAxis::AngX, [j.lower as f32, j.upper as f32]);
                }
                b.build()
            };
            if joints == JointModel::Impulse {
                // The bodies already sit at the home pose (forward kinematics above).
                let (frame1, frame2) = (data.local_frame1, data.local_frame2);
                let h = world
                    .impulse_joints
                    .insert(bodies[j.parent], bodies[j.child], data, true);
                let slot = ImpulseSlot {
                    handle: h,
                    body1: bodies[j.parent],
                    body2: bodies[j.child],
                    frame1,
                    frame2,
                };
                if j.kind == JointKind::Fixed {
                    impulse_fixed.push(slot);
                } else {
                    impulse_slots.push(slot);
                }
                continue;
            }
            let h = world
                .multibody_joints
                .insert(bodies[j.parent], bodies[j.child], data, true)
                .ok_or_else(|| Error::Model {
                    file: robot.source.clone(),
                    element: format!("joint \"{}\"", j.name),
                    message: "rapier rejected the joint (not a tree?)".into(),
                })?;
            handles.push(h);
        }
        let actuated: Vec<usize> = (0..robot.joints.len())
            .filter(|&i| robot.joints[i].kind != JointKind::Fixed)
            .collect();

        // Home pose in the multibody's coordinates, armature, no artificial damping.
        let mut slots = Vec::with_capacity(actuated.len());
        if joints == JointModel::Multibody {
            let (mb, _) = world
                .multibody_joints
                .get_mut(handles[0])
                .expect("the multibody exists");
            mb.forward_kinematics(&world.bodies, true);
            let ndofs = mb.ndofs();
            let mut disp = vec![0.0f32; ndofs];
            for &ji in &actuated {
                let h = handles[ji];
                let link_id = world.multibody_joints.get(h).expect("joint exists").1;
                let (mb, _) = world.multibody_joints.get_mut(h).expect("joint exists");
                let link = mb.link(link_id).expect("link exists");
                let assembly_id = link.assembly_id();
                disp[assembly_id] = robot.joints[ji].home as f32;
                slots.push(JointSlot {
                    handle: h,
                    link_id,
                    assembly_id,
                });
            }
            let (mb, _) = world
                .multibody_joints
                .get_mut(handles[0])
                .expect("the multibody exists");
            mb.apply_displacements(&disp);
            mb.forward_kinematics(&world.bodies, true);
            mb.update_rigid_bodies(&mut world.bodies, true);
            for d in mb.damping_mut().iter_mut() {
                *d = 0.0;
            }
            for (s, &ji) in slots.iter().zip(&actuated) {
                mb.armature_mut()[s.assembly_id] = robot.joints[ji].servo.armature as f32;
            }
        }

        let n_act = actuated.len();
        let n_s = robot.sensors.len();
        let home: Vec<f64> = actuated.iter().map(|&i| robot.joints[i].home).collect();
        let foot_of_sensor: Vec<usize> = (0..n_s)
            .map(|s| {
                robot
                    .feet
                    .iter()
                    .position(|f| f.sensors.contains(&s))
                    .unwrap_or(0)
            })
            .collect();
        let sensor_local = robot
            .sensors
            .iter()
            .map(|s| [s.point.x, s.point.y])
            .collect();
        let log = Log::for_robot(&robot);
        let home_height = n0.dot(&link_pose[robot.root].translation.vector);
        let n_feet = robot.feet.len();
        let delay = crate::run::DelayLine::new(config.robot.servo_delay, config.dt, &home);
        let mut sim = Self {
            robot,
            config,
            steps_per_tick,
            steps_per_log,
            targets: home.clone(),
            arrived: home.clone(),
            delay,
            motor_targets: home,
            q: vec![0.0; n_act],
            qd: vec![0.0; n_act],
            torque: vec![0.0; n_act],
            true_forces: vec![0.0; n_s],
            readings: vec![0.0; n_s],
            sensor_local,
            sensor_world: vec![[0.0; 3]; n_s],
            contact_force: vec![[0.0; 3]; n_s],
            foot_of_sensor,
            bank,
            foot_cop: vec![None; n_feet],
            pushes: Vec::new(),
            forces_applied: false,
            time: 0.0,
            step: 0,
            home_height,
            link_world: vec![[0.0; 7]; n_links],
            log,
            physics: Rapier3d {
                world: World(world),
                bodies,
                slots,
                impulse_slots,
                impulse_fixed,
                joint_model: joints,
                actuated,
                sensor_colliders,
                floor_body,
                floor_collider,
            },
        };
        sim.read_state()?;
        Ok(sim)
    }

    /// How the links are joined (multibody or impulse joints).
    pub fn joint_model(&self) -> JointModel {
        self.physics.joint_model
    }

    /// The largest separation of a joint's two frame origins \[m\] (0 for a multibody: its
    /// joints cannot drift apart; with impulse joints the constraint error).
    pub fn joint_separation(&self) -> f64 {
        let mut worst = 0.0f64;
        for s in self
            .physics
            .impulse_slots
            .iter()
            .chain(&self.physics.impulse_fixed)
        {
            let a = self.physics.world.bodies[s.body1].position() * s.frame1.translation;
            let b = self.physics.world.bodies[s.body2].position() * s.frame2.translation;
            worst = worst.max((a - b).length() as f64);
        }
        worst
    }

    /// The largest angular error of a joint \[rad\]: the tilt of a revolute joint's axis
    /// between its two links, or the whole relative rotation of a fixed joint (0 for a
    /// multibody).
    pub fn joint_misalignment(&self) -> f64 {
        let mut worst = 0.0f64;
        let fixed = self.physics.impulse_fixed.iter().map(|s| (s, true));
        for (s, is_fixed) in self
            .physics
            .impulse_slots
            .iter()
            .map(|s| (s, false))
            .chain(fixed)
        {
            let r1 = self.physics.world.bodies[s.body1].rotation() * s.frame1.rotation;
            let r2 = self.physics.world.bodies[s.body2].rotation() * s.frame2.rotation;
            let err = if is_fixed {
                r1.angle_between(r2) as f64
            } else {
                (r1 * Vector::X).angle_between(r2 * Vector::X) as f64
            };
            worst = worst.max(err);
        }
        worst
    }

    /// Names of the actuated joints, in the order of every joint array.
    pub fn joint_names(&self) -> Vec<&str> {
        self.physics
            .actuated
            .iter()
            .map(|&i| self.robot.joints[i].name.as_str())
            .collect()
    }

    /// Names of the sensors, in the order of every sensor array.
    pub fn sensor_names(&self) -> Vec<&str> {
        self.robot.sensors.iter().map(|s| s.name.as_str()).collect()
    }

    /// Sets the target of the joint called `name` \[rad\].
    pub fn set_target(&mut self, name: &str, target: f64) -> Result<()> {
        dany_core::error::finite("target", target)?;
        let ji = self.robot.joint_index(name)?;
        let k = self
            .physics
            .actuated
            .iter()
            .position(|&a| a == ji)
            .ok_or_else(|| Error::Unknown {
                kind: "actuated joint",
                name: name.to_string(),
                known: self.joint_names().join(", "),
            })?;
        let j = &self.robot.joints[ji];
        self.targets[k] = target.clamp(j.lower, j.upper);
        Ok(())
    }

    /// The robot's physical state now (see [`RobotState`]).
    pub fn state(&self) -> RobotState {
        let (base_position, base_orientation) = self.base_pose();
        let root = &self.physics.world.bodies[self.physics.bodies[self.robot.root]];
        // rapier's linear velocity of a body is its centre of mass's: the multibody's
        // generalized velocity (the link velocities are written back only by the next step).
        let (v_com, w) = match self.physics.slots.first() {
            Some(s) => {
                let (mb, _) = self
                    .physics
                    .world
                    .multibody_joints
                    .get(s.handle)
                    .expect("the multibody exists");
                let v = mb.generalized_velocity();
                (
                    Vector3::new(v[0] as f64, v[1] as f64, v[2] as f64),
                    Vector3::new(v[3] as f64, v[4] as f64, v[5] as f64),
                )
            }
            None => {
                let (l, a) = (root.linvel(), root.angvel());
                (
                    Vector3::new(l.x as f64, l.y as f64, l.z as f64),
                    Vector3::new(a.x as f64, a.y as f64, a.z as f64),
                )
            }
        };
        let v_origin = v_com - w.cross(&self.root_com_offset(&base_orientation));
        RobotState {
            base_position,
            base_orientation,
            base_linear_velocity: v_origin.into(),
            base_angular_velocity: w.into(),
            joint_positions: self.q.clone(),
            joint_velocities: self.qd.clone(),
        }
    }

    /// The base's centre of mass relative to its frame origin, world frame, for the
    /// orientation (w, x, y, z) \[m\].
    fn root_com_offset(&self, orientation: &[f64; 4]) -> Vector3<f64> {
        let [w, x, y, z] = *orientation;
        let r = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        r * self.robot.links[self.robot.root].inertial.com
    }

    /// Places the robot in `state` (base pose and twist, joint positions and velocities);
    /// with `hold`, the servos' targets (commanded and rate-limited) become the joint
    /// positions, otherwise they are left as they are. Time, the log, pushes and the sensor
    /// filters go on. Errors: a joint position outside its limits, bad lengths, a value
    /// that is not finite, a quaternion that is not unit, and the impulse joint model
    /// (only the multibody's state can be set).
    pub fn set_state(&mut self, state: &RobotState, hold: bool) -> Result<()> {
        let limits: Vec<(&str, f64, f64)> = (0..self.physics.actuated.len())
            .map(|k| {
                let (lo, hi) = self.joint_limits(k);
                (
                    self.robot.joints[self.physics.actuated[k]].name.as_str(),
                    lo,
                    hi,
                )
            })
            .collect();
        let rot = state.check(&limits)?;
        if self.physics.joint_model != JointModel::Multibody {
            return Err(Error::Value {
                parameter: "joints".into(),
                value: "\"impulse\"".into(),
                accepted: "\"multibody\" (the state of impulse joints cannot be set)".into(),
            });
        }
        // The root's centre of mass from its origin, for its generalized velocity.
        let com = self.root_com_offset(&state.base_orientation);
        let w = &mut *self.physics.world;
        let root = self.physics.bodies[self.robot.root];
        let p = Vector3::from(state.base_position);
        w.bodies[root].set_position(Pose::from_parts(v3(&p), quat(&rot)), true);
        let Some(first) = self.physics.slots.first() else {
            return self.read_state();
        };
        let (mb, _) = w
            .multibody_joints
            .get_mut(first.handle)
            .expect("the multibody exists");
        let mut disp = vec![0.0f32; mb.ndofs()];
        for (s, &q) in self.physics.slots.iter().zip(&state.joint_positions) {
            let now = mb.link(s.link_id).expect("link exists").joint.coords()[3];
            disp[s.assembly_id] = q as f32 - now;
        }
        mb.apply_displacements(&disp);
        mb.forward_kinematics(&w.bodies, true);
        mb.update_rigid_bodies(&mut w.bodies, true);
        let wv = Vector3::from(state.base_angular_velocity);
        let v_com = Vector3::from(state.base_linear_velocity) + wv.cross(&com);
        let mut v = mb.generalized_velocity_mut();
        for a in 0..3 {
            v[a] = v_com[a] as f32;
            v[3 + a] = wv[a] as f32;
        }
        for (s, &qd) in self.physics.slots.iter().zip(&state.joint_velocities) {
            v[s.assembly_id] = qd as f32;
        }
        if hold {
            self.targets.copy_from_slice(&state.joint_positions);
            self.arrived.copy_from_slice(&state.joint_positions);
            self.delay.fill(&state.joint_positions);
            self.motor_targets.copy_from_slice(&state.joint_positions);
        }
        self.read_state()
    }

    fn weighted(points: &[[f64; 3]], forces: &[f64]) -> Option<[f64; 2]> {
        let mut pts = [[0.0; 2]; MAX_SUPPORT_POINTS];
        let n = points.len().min(MAX_SUPPORT_POINTS);
        for i in 0..n {
            pts[i] = [points[i][0], points[i][1]];
        }
        sensing::centre_of_pressure(&pts[..n], &forces[..n], MIN_FORCE)
    }

    /// Signed distance of the true ZMP (the centre of pressure of the true contact
    /// forces) from the edge of the true support polygon, positive inside \[m\]: the
    /// convex hull of the loaded contact points of every foot (`foot` None), or of foot
    /// `foot` (an index into [`Robot::feet`]) alone, the polygon of single support, in
    /// which a swing foot still carrying load pulls the ZMP off the stance foot. `None`
    /// without load. Allocation-free.
    pub fn true_support_margin(&self, foot: Option<usize>) -> Option<f64> {
        let zmp = self.true_zmp()?;
        let mut pts = [[0.0; 2]; MAX_SUPPORT_POINTS];
        let mut n = 0;
        for ((p, &f), &k) in self
            .sensor_world
            .iter()
            .zip(&self.true_forces)
            .zip(&self.foot_of_sensor)
        {
            if f > MIN_FORCE && foot.is_none_or(|foot| foot == k) && n < MAX_SUPPORT_POINTS {
                pts[n] = [p[0], p[1]];
                n += 1;
            }
        }
        sensing::support_margin(&pts[..n], zmp)
    }

    fn unstable(&self, location: &str, message: &str) -> Error {
        Error::Unstable {
            time: self.time,
            step: self.step,
            location: location.to_string(),
            message: message.to_string(),
        }
    }

    fn read_state(&mut self) -> Result<()> {
        let dt = self.config.dt;
        // Joints.
        if self.physics.joint_model == JointModel::Impulse {
            self.read_impulse_joints()?;
        }
        for (k, s) in self.physics.slots.iter().enumerate() {
            let (mb, _) = self
                .physics
                .world
                .multibody_joints
                .get(s.handle)
                .ok_or_else(|| self.unstable("multibody", "joint lost"))?;
            let link = mb
                .link(s.link_id)
                .ok_or_else(|| self.unstable("multibody", "link lost"))?;
            let q = link.joint.coords()[3] as f64;
            let qd = mb.generalized_velocity()[s.assembly_id] as f64;
            if !q.is_finite() || !qd.is_finite() || qd.abs() > 1e3 {
                let name = self.robot.joints[self.physics.actuated[k]].name.clone();
                return Err(self.unstable(
                    &format!("joint \"{name}\""),
                    &format!("q = {q} rad, qd = {qd} rad/s"),
                ));
            }
            self.q[k] = q;
            self.qd[k] = qd;
            let servo = self.robot.joints[self.physics.actuated[k]].servo;
            self.torque[k] = servo.torque(self.motor_targets[k], q, qd);
        }
        // Base.
        let (p, _) = self.base_pose();
        if !p.iter().all(|v| v.is_finite() && v.abs() < 1e3) {
            let name = self.robot.links[self.robot.root].name.clone();
            return Err(self.unstable(&format!("link \"{name}\""), &format!("position {p:?} m")));
        }
        // Sensors.
        for (i, &c) in self.physics.sensor_colliders.iter().enumerate() {
            let (f, force) = match self
                .physics
                .world
                .narrow_phase
                .contact_pair(c, self.physics.floor_collider)
            {
                Some(pair) => (
                    pair.total_impulse_magnitude() as f64 / dt,
                    contact_force_on(pair, c, dt),
                ),
                None => (0.0, [0.0; 3]),
            };
            self.contact_force[i] = force;
            if !f.is_finite() || f > 1e5 {
                let name = self.robot.sensors[i].name.clone();
                return Err(self.unstable(&format!("sensor \"{name}\""), &format!("force {f} N")));
            }
            self.true_forces[i] = f;
            let spec = &self.robot.sensors[i];
            let rb = &self.physics.world.bodies[self.physics.bodies[spec.link]];
            let w = rb.position().transform_point(Vector::new(
                spec.point.x as f32,
                spec.point.y as f32,
                spec.point.z as f32,
            ));
            self.sensor_world[i] = [w.x as f64, w.y as f64, w.z as f64];
        }
        self.process_sensors();
        Ok(())
    }

    /// Joint angles and rates of the impulse joints from the two bodies' poses: the twist
    /// about the joint axis (frame x) of frame 2 relative to frame 1, and the relative
    /// angular velocity along that axis.
    fn read_impulse_joints(&mut self) -> Result<()> {
        for (k, s) in self.physics.impulse_slots.iter().enumerate() {
            let b1 = &self.physics.world.bodies[s.body1];
            let b2 = &self.physics.world.bodies[s.body2];
            let r1 = b1.rotation() * s.frame1.rotation;
            let r2 = b2.rotation() * s.frame2.rotation;
            let mut rel = r1.inverse() * r2;
            if rel.w < 0.0 {
                rel = -rel;
            }
            let q = 2.0 * (rel.x as f64).atan2(rel.w as f64);
            let axis = r1 * Vector::X;
            let qd = axis.dot(b2.angvel() - b1.angvel()) as f64;
            if !q.is_finite() || !qd.is_finite() || qd.abs() > 1e3 {
                let name = self.robot.joints[self.physics.actuated[k]].name.clone();
                return Err(Error::Unstable {
                    time: self.time,
                    step: self.step,
                    location: format!("joint \"{name}\""),
                    message: format!("q = {q} rad, qd = {qd} rad/s"),
                });
            }
            self.q[k] = q;
            self.qd[k] = qd;
            let servo = self.robot.joints[self.physics.actuated[k]].servo;
            self.torque[k] = servo.torque(self.motor_targets[k], q, qd);
        }
        Ok(())
    }

    /// The pose now of link `link` (an index into the robot's links, see
    /// [`Robot::link_index`]): position \[m\] and orientation quaternion (w, x, y, z) in
    /// the world frame. Panics for no such link.
    pub fn link_pose(&self, link: usize) -> LinkPose {
        let rb = &self.physics.world.bodies[self.physics.bodies[link]];
        let (t, r) = (rb.translation(), *rb.rotation());
        [
            t.x as f64, t.y as f64, t.z as f64, r.w as f64, r.x as f64, r.y as f64, r.z as f64,
        ]
    }
}

impl Physics for Rapier3d {
    /// The torso IMU: orientation and body-frame angular velocity of the root link.
    fn imu(sim: &Simulation) -> Imu {
        let rb = &sim.physics.world.bodies[sim.physics.bodies[sim.robot.root]];
        let r = *rb.rotation();
        let (w, x, y, z) = (r.w as f64, r.x as f64, r.y as f64, r.z as f64);
        let uq = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        let (roll, pitch, yaw) = uq.euler_angles();
        // Rapier writes a multibody's velocities back to its links' bodies only at the start
        // of the next step (a link's `angvel` is one step old): read the floating base's
        // generalized velocity (its angular part, world frame) instead.
        let world_w = match sim.physics.slots.first() {
            Some(s) => match sim.physics.world.multibody_joints.get(s.handle) {
                Some((mb, _)) => {
                    let v = mb.generalized_velocity();
                    Vector3::new(v[3] as f64, v[4] as f64, v[5] as f64)
                }
                None => Vector3::zeros(),
            },
            None => {
                let wv = rb.angvel();
                Vector3::new(wv.x as f64, wv.y as f64, wv.z as f64)
            }
        };
        let body = uq.inverse() * world_w;
        Imu {
            orientation: [w, x, y, z],
            roll,
            pitch,
            yaw,
            angular_velocity: [body.x, body.y, body.z],
        }
    }

    /// The base (root link) position \[m\] and orientation quaternion (w, x, y, z).
    fn base_pose(sim: &Simulation) -> ([f64; 3], [f64; 4]) {
        let rb = &sim.physics.world.bodies[sim.physics.bodies[sim.robot.root]];
        let t = rb.translation();
        let r = *rb.rotation();
        (
            [t.x as f64, t.y as f64, t.z as f64],
            [r.w as f64, r.x as f64, r.y as f64, r.z as f64],
        )
    }

    /// The true centre of mass of the robot in the world frame \[m\].
    fn com(sim: &Simulation) -> [f64; 3] {
        let mut c = [0.0; 3];
        let mut m = 0.0;
        // From the model's mass properties and the link poses (rapier's world-space centre
        // of mass is only updated by a step: the first log row would read NaN).
        for (link, &h) in sim.robot.links.iter().zip(&sim.physics.bodies) {
            let p = sim.physics.world.bodies[h]
                .position()
                .transform_point(v3(&link.inertial.com));
            let mi = link.inertial.mass;
            c[0] += mi * p.x as f64;
            c[1] += mi * p.y as f64;
            c[2] += mi * p.z as f64;
            m += mi;
        }
        [c[0] / m, c[1] / m, c[2] / m]
    }

    /// The combined ZMP in the world frame from the readings: force-weighted over every
    /// sensor of both feet (E5's physical combined ZMP) \[m\]; `None` without load.
    fn zmp(sim: &Simulation) -> Option<[f64; 2]> {
        Simulation::weighted(&sim.sensor_world, &sim.readings)
    }

    /// The combined centre of pressure from the true contact forces \[m\].
    fn true_zmp(sim: &Simulation) -> Option<[f64; 2]> {
        Simulation::weighted(&sim.sensor_world, &sim.true_forces)
    }

    /// Signed distance of the combined ZMP from the edge of the support polygon (the
    /// convex hull of the loaded sensors' contact points), positive inside \[m\].
    fn support_margin(sim: &Simulation) -> Option<f64> {
        let zmp = sim.zmp()?;
        let mut pts = [[0.0; 2]; MAX_SUPPORT_POINTS];
        let mut n = 0;
        for (p, &f) in sim.sensor_world.iter().zip(&sim.readings) {
            if f > MIN_FORCE && n < MAX_SUPPORT_POINTS {
                pts[n] = [p[0], p[1]];
                n += 1;
            }
        }
        sensing::support_margin(&pts[..n], zmp)
    }

    /// Whether the robot has fallen: torso tilt beyond `fall_tilt`, or the pelvis below
    /// half its home height above the floor plane.
    fn fallen(sim: &Simulation) -> bool {
        let (p, r) = sim.base_pose();
        let height = sim.config.floor.normal(sim.time).dot(&Vector3::from(p));
        // Tilt of the body z axis from the world z axis.
        let cz = 1.0 - 2.0 * (r[1] * r[1] + r[2] * r[2]);
        let tilt = cz.clamp(-1.0, 1.0).acos();
        tilt > sim.config.fall_tilt || height < 0.5 * sim.home_height
    }

    /// One physics step of `dt`: floor motion, pushes, servo targets, rapier, then the state,
    /// the sensors and the servo torques are read back. A NaN or a runaway value stops with
    /// [`Error::Unstable`].
    fn step(sim: &mut Simulation) -> Result<()> {
        let dt = sim.config.dt;
        let (t_next, t_mid) = sim.next_step_times();
        // Floor.
        if matches!(sim.config.floor, Floor::Tilt { .. }) {
            let rot = sim.config.floor.rotation(t_next);
            sim.physics.world.bodies[sim.physics.floor_body].set_next_kinematic_rotation(rot);
        }
        // Pushes.
        let pushing = sim.pushing_at(t_mid);
        for (i, &h) in sim.physics.bodies.iter().enumerate() {
            if !pushing && !sim.forces_applied {
                break;
            }
            let rb = &mut sim.physics.world.bodies[h];
            // Rapier keeps user forces and torques until they are cleared (and `reset_forces`
            // clears forces only): this step's pushes and servo torques start from zero.
            rb.reset_forces(false);
            rb.reset_torques(false);
            for p in &sim.pushes {
                // A push acts on the steps whose midpoint lies in its window.
                if p.link == i && p.acts_at(t_mid) {
                    let world_point = rb.position().transform_point(Vector::new(
                        p.point[0] as f32,
                        p.point[1] as f32,
                        p.point[2] as f32,
                    ));
                    rb.add_force_at_point(
                        Vector::new(p.force[0] as f32, p.force[1] as f32, p.force[2] as f32),
                        world_point,
                        true,
                    );
                }
            }
        }
        // Servo targets as they arrive after the transport delay, rate-limited to the speed
        // limit.
        sim.delay.step(&sim.targets, &mut sim.arrived);
        for (k, s) in sim.physics.impulse_slots.iter().enumerate() {
            let servo = sim.robot.joints[sim.physics.actuated[k]].servo;
            sim.motor_targets[k] = servo.rate_limited(sim.motor_targets[k], sim.arrived[k], dt);
            if let Some(joint) = sim.physics.world.impulse_joints.get_mut(s.handle, false) {
                joint.data.set_motor_position(
                    JointAxis::AngX,
                    sim.motor_targets[k] as f32,
                    servo.stiffness as f32,
                    servo.damping as f32,
                );
            }
        }
        let mut saturated_any = false;
        // Multibody servos: the servo law k·(q* − q) − d·q̇ as rapier's implicit joint spring
        // and damper, ±τ_max as a torque pair once saturated, limit rows only at the limits
        // (`Servo::drive`).
        for (k, s) in sim.physics.slots.iter().enumerate() {
            let joint = &sim.robot.joints[sim.physics.actuated[k]];
            let target = joint
                .servo
                .rate_limited(sim.motor_targets[k], sim.arrived[k], dt);
            sim.motor_targets[k] = target;
            let (lower, upper) = match joint.kind {
                JointKind::Revolute => (joint.lower, joint.upper),
                _ => (f64::NEG_INFINITY, f64::INFINITY),
            };
            let drive = joint.servo.drive(target, sim.q[k], sim.qd[k], lower, upper);
            if let Some((mb, _)) = sim
                .physics
                .world
                .multibody_joints
                .get_mut_internal(s.handle)
            {
                mb.damping_mut()[s.assembly_id] = drive.damping as f32;
                if let Some(link) = mb.link_mut(s.link_id) {
                    link.joint
                        .set_spring(SPRING_AXIS, drive.stiffness as f32, target as f32);
                    link.joint
                        .data
                        .limit_axes
                        .set(JointAxesMask::ANG_X, drive.at_limit);
                }
            }
            if let Some(tau) = drive.saturated {
                saturated_any = true;
                let child = &mut sim.physics.world.bodies[sim.physics.bodies[joint.child]];
                let torque = child.rotation() * v3(&joint.axis) * tau as f32;
                child.add_torque(torque, true);
                sim.physics.world.bodies[sim.physics.bodies[joint.parent]]
                    .add_torque(-torque, true);
            }
        }
        sim.physics.world.step();
        sim.finish_step(t_next, pushing || saturated_any);
        sim.read_state()
    }

    /// The lower and upper limits of actuated joint `k` \[rad\].
    fn joint_limits(sim: &Simulation, k: usize) -> (f64, f64) {
        let j = &sim.robot.joints[sim.physics.actuated[k]];
        (j.lower, j.upper)
    }

    /// Appends the current state as one row of the log.
    fn record(sim: &mut Simulation) {
        for i in 0..sim.link_world.len() {
            sim.link_world[i] = sim.link_pose(i);
        }
        sim.push_log_row(sim.config.floor.axis());
    }
}
