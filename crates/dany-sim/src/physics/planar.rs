//! The planar models with rapier2d: the sagittal model (x–z plane: hip pitch, knee and
//! ankle pitch per leg; heel and toe contacts) and the frontal model (y–z plane: hip roll
//! and ankle roll per leg; inner and outer edge contacts), both derived from the same
//! [`Robot`] as the 3D simulation.
//!
//! Derivation ([`PlanarModel::from_robot`]): the robot is placed at its home pose; joints
//! whose axis is normal to the plane are kept, joints whose axis lies in the plane (and
//! fixed joints) are frozen at their home position, and the links they connect are welded
//! into one planar body (mass and centre of mass summed, the inertia about the plane's
//! normal by the parallel-axis theorem). Each foot's sensors are projected onto the plane;
//! its two extreme points along the plane's horizontal axis become the foot's two contacts
//! (sensors at the same extreme are merged into one contact: in 2D three collinear sensors
//! are statically indeterminate). The force of a merged contact corresponds to the sum of
//! the 3D sensors it replaces.
//!
//! Shared with the 3D model, from one source: the servo law ([`crate::model::Servo`]), the
//! sensor model ([`crate::sensing::SensorBank`]), each foot's centre of pressure \[4.9\] and
//! the lateral total \[4.10\], the log layout ([`Log::for_names`]), the
//! [`crate::Controller`] trait with [`crate::ControlInput`], the fixed-step loop, and every
//! method of [`RobotSim`] that does not depend on the physics. Every output keeps the 3D shape (world
//! x, y, z; quaternions), with the out-of-plane coordinate 0.

use crate::physics::core::{Physics, RobotSim};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use rapier2d::prelude::*;

use crate::controller::Imu;
use crate::error::{Error, Result};
use crate::floor::{Floor, TiltAxis};
use crate::log::{LinkPose, Log};
use crate::model::{JointKind, Robot, Servo};
use crate::run::SimConfig;
use crate::sensing::{MIN_FORCE, SensorBank};

/// The plane of a planar model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plane {
    /// The x–z plane (forward and up): pitch joints, heel and toe contacts.
    Sagittal,
    /// The y–z plane (left and up): roll joints, inner and outer edge contacts.
    Frontal,
}

impl Plane {
    /// The plane's horizontal world axis u (x for sagittal, y for frontal); v is world z.
    pub fn u_axis(self) -> Vector3<f64> {
        match self {
            Plane::Sagittal => Vector3::x(),
            Plane::Frontal => Vector3::y(),
        }
    }

    /// The plane's normal n = u × z (−y for sagittal, +x for frontal): a planar angle
    /// (counter-clockwise from u toward z) is a rotation about n \[rad\].
    pub fn normal(self) -> Vector3<f64> {
        self.u_axis().cross(&Vector3::z())
    }

    /// The name: `"sagittal"` or `"frontal"`.
    pub fn name(self) -> &'static str {
        match self {
            Plane::Sagittal => "sagittal",
            Plane::Frontal => "frontal",
        }
    }

    fn project(self, p: &Vector3<f64>) -> [f64; 2] {
        [p.dot(&self.u_axis()), p.z]
    }

    /// A planar point (u, v) as a world point (x, y, z), out-of-plane coordinate 0 \[m\].
    pub fn lift(self, u: f64, v: f64) -> [f64; 3] {
        match self {
            Plane::Sagittal => [u, 0.0, v],
            Plane::Frontal => [0.0, u, v],
        }
    }

    /// The floor tilt axis that acts in this plane.
    pub fn tilt_axis(self) -> TiltAxis {
        match self {
            Plane::Sagittal => TiltAxis::Y,
            Plane::Frontal => TiltAxis::X,
        }
    }

    /// Planar angle of a rotation by +1 rad about the tilt axis (world +y or +x).
    fn tilt_sign(self) -> f64 {
        match self {
            Plane::Sagittal => -1.0,
            Plane::Frontal => 1.0,
        }
    }
}

/// A rigid planar body: one or more robot links welded together.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarBody {
    /// Name of its first link.
    pub name: String,
    /// Indices of the welded links in [`Robot::links`].
    pub links: Vec<usize>,
    /// Origin of the body frame (its first link's origin) at home, planar world (u, v) \[m\]
    /// with the root at (0, 0); body axes are the world's at home.
    pub origin: [f64; 2],
    /// Mass \[kg\].
    pub mass: f64,
    /// Centre of mass in the body frame (u, v) \[m\].
    pub com: [f64; 2],
    /// Moment of inertia about the plane's normal through the centre of mass \[kg·m²\].
    pub inertia: f64,
}

/// A kept (in-plane) joint.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarJoint {
    /// The robot joint's name.
    pub name: String,
    /// Index in [`Robot::joints`].
    pub joint: usize,
    /// Parent body index.
    pub parent: usize,
    /// Child body index.
    pub child: usize,
    /// The joint point in the parent body frame (u, v) \[m\] (the child frame's origin).
    pub anchor: [f64; 2],
    /// +1 or −1: the joint axis (world, at home) dotted with the plane's normal; the planar
    /// angle is `sign · (q − home)`.
    pub sign: f64,
    /// Home position \[rad\].
    pub home: f64,
    /// Lower limit \[rad\].
    pub lower: f64,
    /// Upper limit \[rad\].
    pub upper: f64,
    /// The servo.
    pub servo: Servo,
}

/// A planar ground contact (a force sensor, or several merged).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarSensor {
    /// `<foot>_heel`/`<foot>_toe` (sagittal) or `<foot>_inner`/`<foot>_outer` (frontal),
    /// `<foot>` the foot link's name without a trailing `_foot`.
    pub name: String,
    /// Index of its foot in [`PlanarModel::feet`].
    pub foot: usize,
    /// Contact point in the body frame (u, v) \[m\].
    pub point: [f64; 2],
    /// Ball radius \[m\].
    pub radius: f64,
    /// Contact point in the 3D foot link frame (x, y), out-of-plane coordinate 0 \[m\].
    pub foot_point: [f64; 2],
    /// The 3D sensors it stands for (indices in [`Robot::sensors`]).
    pub merged: Vec<usize>,
}

/// A foot of the planar model.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarFoot {
    /// The foot link's name.
    pub name: String,
    /// Its body index.
    pub body: usize,
    /// Its contacts (indices in [`PlanarModel::sensors`]): the lower u first.
    pub sensors: Vec<usize>,
}

/// A planar model derived from a [`Robot`] (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarModel {
    /// The plane.
    pub plane: Plane,
    /// Bodies; body 0 holds the root link.
    pub bodies: Vec<PlanarBody>,
    /// Kept joints, parent before child.
    pub joints: Vec<PlanarJoint>,
    /// Contacts.
    pub sensors: Vec<PlanarSensor>,
    /// Feet, in [`Robot::feet`] order.
    pub feet: Vec<PlanarFoot>,
    /// Body of each robot link.
    pub body_of_link: Vec<usize>,
    /// Each robot link's pose at home (root at the origin).
    pub link_poses: Vec<Isometry3<f64>>,
}

fn model_err(robot: &Robot, element: String, message: String) -> Error {
    Error::Model {
        file: robot.source.clone(),
        element,
        message,
    }
}

impl PlanarModel {
    /// Derives the planar model of `robot` in `plane`.
    ///
    /// Errors ([`Error::Model`]): a movable joint whose axis is neither normal to the plane
    /// nor in it; a foot whose sensors have no extent along the plane.
    pub fn from_robot(robot: &Robot, plane: Plane) -> Result<Self> {
        let poses = robot.home_link_poses();
        let n = plane.normal();
        let mut body_of_link = vec![usize::MAX; robot.links.len()];
        body_of_link[robot.root] = 0;
        let mut groups: Vec<Vec<usize>> = vec![vec![robot.root]];
        let mut kept: Vec<(usize, f64)> = Vec::new();
        for (ji, j) in robot.joints.iter().enumerate() {
            let s = if j.kind == JointKind::Fixed {
                0.0
            } else {
                (poses[j.child].rotation * j.axis).dot(&n)
            };
            if s.abs() > 1.0 - 1e-6 {
                body_of_link[j.child] = groups.len();
                groups.push(vec![j.child]);
                kept.push((ji, s.signum()));
            } else if s.abs() < 1e-6 {
                let g = body_of_link[j.parent];
                body_of_link[j.child] = g;
                groups[g].push(j.child);
            } else {
                return Err(model_err(
                    robot,
                    format!("joint \"{}\"", j.name),
                    format!(
                        "its axis is neither normal to the {} plane nor in it: no planar model",
                        plane.name()
                    ),
                ));
            }
        }
        let bodies: Vec<PlanarBody> = groups
            .iter()
            .map(|links| {
                let origin = plane.project(&poses[links[0]].translation.vector);
                let mut mass = 0.0;
                let mut c = [0.0; 2];
                let pts: Vec<[f64; 2]> = links
                    .iter()
                    .map(|&l| {
                        let p = poses[l] * Point3::from(robot.links[l].inertial.com);
                        plane.project(&p.coords)
                    })
                    .collect();
                for (&l, p) in links.iter().zip(&pts) {
                    let m = robot.links[l].inertial.mass;
                    mass += m;
                    c[0] += m * p[0];
                    c[1] += m * p[1];
                }
                c = [c[0] / mass, c[1] / mass];
                let mut inertia = 0.0;
                for (&l, p) in links.iter().zip(&pts) {
                    let inr = &robot.links[l].inertial;
                    let r = poses[l].rotation.to_rotation_matrix();
                    let world = r.matrix() * inr.inertia * r.matrix().transpose();
                    let d = [p[0] - c[0], p[1] - c[1]];
                    inertia += n.dot(&(world * n)) + inr.mass * (d[0] * d[0] + d[1] * d[1]);
                }
                PlanarBody {
                    name: robot.links[links[0]].name.clone(),
                    links: links.clone(),
                    origin,
                    mass,
                    com: [c[0] - origin[0], c[1] - origin[1]],
                    inertia,
                }
            })
            .collect();
        let joints = kept
            .iter()
            .map(|&(ji, sign)| {
                let j = &robot.joints[ji];
                let (parent, child) = (body_of_link[j.parent], body_of_link[j.child]);
                let a = plane.project(&poses[j.child].translation.vector);
                let o = bodies[parent].origin;
                PlanarJoint {
                    name: j.name.clone(),
                    joint: ji,
                    parent,
                    child,
                    anchor: [a[0] - o[0], a[1] - o[1]],
                    sign,
                    home: j.home,
                    lower: j.lower,
                    upper: j.upper,
                    servo: j.servo,
                }
            })
            .collect();
        let mut sensors = Vec::new();
        let mut feet = Vec::new();
        for (fi, f) in robot.feet.iter().enumerate() {
            let body = body_of_link[f.link];
            let o = bodies[body].origin;
            let local: Vec<[f64; 2]> = f
                .sensors
                .iter()
                .map(|&s| {
                    let p = poses[f.link] * Point3::from(robot.sensors[s].point);
                    let q = plane.project(&p.coords);
                    [q[0] - o[0], q[1] - o[1]]
                })
                .collect();
            let umin = local.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
            let umax = local.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
            let fname = robot.links[f.link].name.clone();
            if !(umax - umin > 1e-6) {
                return Err(model_err(
                    robot,
                    format!("link \"{fname}\""),
                    format!(
                        "the foot's sensors have no extent along the {} plane: no heel/toe or edge contacts",
                        plane.name()
                    ),
                ));
            }
            let prefix = fname
                .strip_suffix("_foot")
                .filter(|p| !p.is_empty())
                .unwrap_or(&fname)
                .to_string();
            let outward_is_max = poses[f.link].translation.vector.dot(&plane.u_axis()) >= 0.0;
            let mut ids = Vec::new();
            for (k, target) in [umin, umax].into_iter().enumerate() {
                let members: Vec<usize> = (0..local.len())
                    .filter(|&i| (local[i][0] - target).abs() < 1e-6)
                    .collect();
                let m = members.len() as f64;
                let point = [
                    members.iter().map(|&i| local[i][0]).sum::<f64>() / m,
                    members.iter().map(|&i| local[i][1]).sum::<f64>() / m,
                ];
                let radius = members
                    .iter()
                    .map(|&i| robot.sensors[f.sensors[i]].radius)
                    .sum::<f64>()
                    / m;
                let fx = members
                    .iter()
                    .map(|&i| robot.sensors[f.sensors[i]].point.x)
                    .sum::<f64>()
                    / m;
                let fy = members
                    .iter()
                    .map(|&i| robot.sensors[f.sensors[i]].point.y)
                    .sum::<f64>()
                    / m;
                let (suffix, foot_point) = match plane {
                    Plane::Sagittal => (if k == 0 { "heel" } else { "toe" }, [fx, 0.0]),
                    Plane::Frontal => (
                        if (k == 1) == outward_is_max {
                            "outer"
                        } else {
                            "inner"
                        },
                        [0.0, fy],
                    ),
                };
                ids.push(sensors.len());
                sensors.push(PlanarSensor {
                    name: format!("{prefix}_{suffix}"),
                    foot: fi,
                    point,
                    radius,
                    foot_point,
                    merged: members.iter().map(|&i| f.sensors[i]).collect(),
                });
            }
            feet.push(PlanarFoot {
                name: fname,
                body,
                sensors: ids,
            });
        }
        Ok(Self {
            plane,
            bodies,
            joints,
            sensors,
            feet,
            body_of_link,
            link_poses: poses,
        })
    }

    /// Total mass \[kg\] (equal to the robot's).
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }
}

#[derive(Clone)]
struct Slot {
    handle: MultibodyJointHandle,
    link_id: usize,
    assembly_id: usize,
}

/// The spatial axis of a revolute multibody joint's coordinate in rapier2d (the angle).
const SPRING_AXIS: usize = 2;

/// The floor line's unit normal in the plane (u, v) at time `t` \[s\]: the floor body is
/// turned by `tilt_sign · angle`.
fn floor_normal(floor: &Floor, plane: Plane, t: f64) -> [f64; 2] {
    let (s, c) = (plane.tilt_sign() * floor.angle_at(t)).sin_cos();
    [-s, c]
}

const GROUP_SENSOR: Group = Group::GROUP_1;
const GROUP_FLOOR: Group = Group::GROUP_2;

/// As the 3D `contact_force_on`: the force of a contact pair on collider `on` over the
/// last step, in the plane (u, v) \[N\]; the friction impulse is along the solver's
/// tangent, the normal direction turned by +90 degrees.
fn contact_force_on(pair: &ContactPair, on: ColliderHandle, dt: f64) -> [f64; 2] {
    let sign = if pair.collider1 == on { 1.0 } else { -1.0 };
    let mut f = Vector::ZERO;
    for m in pair.solver_manifolds() {
        let dir = -m.data.normal;
        let tangent = Vector::new(-dir.y, dir.x);
        for p in &m.points {
            f += dir * p.data.impulse + tangent * p.data.tangent_impulse[0];
        }
    }
    [f.x, f.y].map(|c| sign * c as f64 / dt)
}

fn v2(p: [f64; 2]) -> Vector {
    Vector::new(p[0] as f32, p[1] as f32)
}

crate::world::copyable_physics_world!();

/// A planar (rapier2d) simulation of a robot standing on a floor (see the module
/// documentation). Its methods mirror [`crate::Simulation`]'s, with the same units.
pub type PlanarSimulation = RobotSim<RapierPlanar>;

/// The rapier2d side of a planar simulation ([`PlanarSimulation`]): the planar model, the
/// world, the bodies and joints in it, the contacts' colliders and the floor's body.
#[derive(Clone)]
pub struct RapierPlanar {
    model: PlanarModel,
    world: World,
    bodies: Vec<RigidBodyHandle>,
    slots: Vec<Slot>,
    sensor_colliders: Vec<ColliderHandle>,
    floor_body: RigidBodyHandle,
    floor_collider: ColliderHandle,
    /// Each contact's coordinate along the plane \[m\].
    sensor_u: Vec<f64>,
    // Per robot link: its origin in its body's frame (u, v) [m], its home out-of-plane
    // coordinate [m] and its home orientation.
    link_local: Vec<([f64; 2], f64, UnitQuaternion<f64>)>,
}

impl PlanarSimulation {
    /// The default robot (the Dany walker) in `plane` with `config`.
    pub fn dany_walker(plane: Plane, config: SimConfig) -> Result<Self> {
        Self::new(Robot::dany_walker()?, plane, config)
    }

    /// Builds the rapier2d world of `robot`'s planar model in `plane`, at the home pose
    /// with its lowest contact touching the floor.
    ///
    /// Errors: those of [`crate::Simulation::new`] (dt, periods, sensor model indices now
    /// referring to [`PlanarSimulation::sensor_names`], friction, iterations, fall tilt); a
    /// tilting or sloped floor whose axis does not act in the plane; the errors of
    /// [`PlanarModel::from_robot`].
    pub fn new(mut robot: Robot, plane: Plane, config: SimConfig) -> Result<Self> {
        let (steps_per_tick, steps_per_log) = config.validate()?;
        config.robot.apply(&mut robot);
        if config.floor != Floor::Flat && config.floor.axis() != plane.tilt_axis() {
            return Err(dany_core::Error::Invalid {
                parameter: "floor axis",
                message: "a planar floor tilts in its plane only: accepted y (sagittal), x (frontal)",
            }
            .into());
        }
        let model = PlanarModel::from_robot(&robot, plane)?;
        let n_s = model.sensors.len();
        let bank = SensorBank::new(config.sensor.clone(), n_s, config.dt, config.seed)?;

        // As in 3D: the home pose turned with the floor as it is at t = 0 (feet flat on a
        // slope), heights above the floor line (normal n), the lowest sensor lifted to a
        // tenth of a millimetre above it.
        let start_angle = plane.tilt_sign() * config.floor.angle_at(0.0);
        let (sa, ca) = start_angle.sin_cos();
        let turn = |p: [f64; 2]| [ca * p[0] - sa * p[1], sa * p[0] + ca * p[1]];
        let n0 = floor_normal(&config.floor, plane, 0.0);
        let height = |p: [f64; 2]| n0[0] * p[0] + n0[1] * p[1];
        let lowest = model
            .sensors
            .iter()
            .map(|s| {
                let o = model.bodies[model.feet[s.foot].body].origin;
                height(turn([o[0] + s.point[0], o[1] + s.point[1]]))
            })
            .fold(f64::INFINITY, f64::min);
        let lift = (1e-4 - lowest) / n0[1];
        let root = turn(model.bodies[0].origin);
        let home_height = height([root[0], root[1] + lift]);

        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, -9.81);
        world.integration_parameters.dt = config.dt as f32;
        world.integration_parameters.num_solver_iterations = config.solver_iterations;
        // As in 3D: recompute contacts every step (a tilting floor moves the normals).
        world.integration_parameters.contact_recycling = false;

        // As in 3D: a massless half-plane through the body origin, no edges.
        let floor_body = world.insert_body(
            RigidBodyBuilder::kinematic_position_based()
                .rotation((plane.tilt_sign() * config.floor.angle_at(0.0)) as f32)
                .can_sleep(false),
        );
        let floor_collider = world.insert_collider(
            ColliderBuilder::halfspace(rapier2d::na::Unit::new_unchecked(Vector::Y))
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

        let mut bodies = Vec::with_capacity(model.bodies.len());
        for b in &model.bodies {
            let mprops = MassProperties::new(v2(b.com), b.mass as f32, b.inertia as f32);
            let o = turn(b.origin);
            let rb = RigidBodyBuilder::dynamic()
                .translation(Vector::new(o[0] as f32, (o[1] + lift) as f32))
                .rotation(start_angle as f32)
                .additional_mass_properties(mprops)
                .can_sleep(false);
            bodies.push(world.insert_body(rb));
        }
        let mut sensor_colliders = Vec::with_capacity(n_s);
        for s in &model.sensors {
            let c = ColliderBuilder::ball(s.radius as f32)
                .translation(v2([s.point[0], s.point[1] + s.radius]))
                .density(0.0)
                .friction(config.friction as f32)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .restitution(0.0)
                .collision_groups(InteractionGroups::new(
                    GROUP_SENSOR,
                    GROUP_FLOOR,
                    InteractionTestMode::And,
                ));
            sensor_colliders.push(world.insert_collider(c, Some(bodies[model.feet[s.foot].body])));
        }
        let mut handles = Vec::with_capacity(model.joints.len());
        for j in &model.joints {
            // No rapier motor: the servo is a joint spring (see `PlanarSimulation::step`).
            let mut b = RevoluteJointBuilder::new()
                .local_anchor1(v2(j.anchor))
                .local_anchor2(Vector::ZERO);
            if j.lower.is_finite() && j.upper.is_finite() {
                let a = j.sign * (j.lower - j.home);
                let c = j.sign * (j.upper - j.home);
                b = b.limits([a.min(c) as f32, a.max(c) as f32]);
            }
            let h = world
                .multibody_joints
                .insert(bodies[j.parent], bodies[j.child], b.build(), true)
                .ok_or_else(|| Error::Model {
                    file: robot.source.clone(),
                    element: format!("joint \"{}\"", j.name),
                    message: "rapier2d rejected the joint (not a tree?)".into(),
                })?;
            handles.push(h);
        }
        let mut slots = Vec::with_capacity(handles.len());
        for (k, &h) in handles.iter().enumerate() {
            let (mb, link_id) = world
                .multibody_joints
                .get_mut(h)
                .ok_or_else(|| model_err(&robot, "multibody".into(), "joint lost".into()))?;
            let assembly_id = mb.link(link_id).map(|l| l.assembly_id()).unwrap_or(0);
            mb.damping_mut()[assembly_id] = 0.0;
            mb.armature_mut()[assembly_id] = model.joints[k].servo.armature as f32;
            slots.push(Slot {
                handle: h,
                link_id,
                assembly_id,
            });
        }
        if let Some(&h) = handles.first()
            && let Some((mb, _)) = world.multibody_joints.get_mut(h)
        {
            // The free root's damping too: no artificial damping anywhere.
            for d in mb.damping_mut().iter_mut() {
                *d = 0.0;
            }
        }

        let n_j = model.joints.len();
        let home: Vec<f64> = model.joints.iter().map(|j| j.home).collect();
        let joint_names: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
        let sensor_names: Vec<&str> = model.sensors.iter().map(|s| s.name.as_str()).collect();
        let foot_names: Vec<&str> = model.feet.iter().map(|f| f.name.as_str()).collect();
        let link_names: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
        let log = Log::for_names(&joint_names, &sensor_names, &foot_names, &link_names);
        let link_local: Vec<([f64; 2], f64, UnitQuaternion<f64>)> = model
            .link_poses
            .iter()
            .zip(&model.body_of_link)
            .map(|(pose, &b)| {
                let p = pose.translation.vector;
                let uv = plane.project(&p);
                let o = model.bodies[b].origin;
                let off = match plane {
                    Plane::Sagittal => p.y,
                    Plane::Frontal => p.x,
                };
                ([uv[0] - o[0], uv[1] - o[1]], off, pose.rotation)
            })
            .collect();
        let n_links = link_local.len();
        let sensor_local = model.sensors.iter().map(|s| s.foot_point).collect();
        let foot_of_sensor = model.sensors.iter().map(|s| s.foot).collect();
        let n_feet = model.feet.len();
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
            q: vec![0.0; n_j],
            qd: vec![0.0; n_j],
            torque: vec![0.0; n_j],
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
            physics: RapierPlanar {
                model,
                world: World(world),
                bodies,
                slots,
                sensor_colliders,
                floor_body,
                floor_collider,
                sensor_u: vec![0.0; n_s],
                link_local,
            },
        };
        sim.read_state()?;
        Ok(sim)
    }

    /// The planar model.
    pub fn model(&self) -> &PlanarModel {
        &self.physics.model
    }

    /// The plane.
    pub fn plane(&self) -> Plane {
        self.physics.model.plane
    }

    /// Names of the kept (actuated) joints, in the order of every joint array.
    pub fn joint_names(&self) -> Vec<&str> {
        self.physics
            .model
            .joints
            .iter()
            .map(|j| j.name.as_str())
            .collect()
    }

    /// Names of the planar contacts, in the order of every sensor array.
    pub fn sensor_names(&self) -> Vec<&str> {
        self.physics
            .model
            .sensors
            .iter()
            .map(|s| s.name.as_str())
            .collect()
    }

    /// Sets the target of the joint called `name` \[rad\]; a joint of the robot that is
    /// frozen in this plane is an [`Error::Unknown`] naming the planar joints.
    pub fn set_target(&mut self, name: &str, target: f64) -> Result<()> {
        dany_core::error::finite("target", target)?;
        let k = self
            .physics
            .model
            .joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| Error::Unknown {
                kind: "planar joint",
                name: name.to_string(),
                known: self.joint_names().join(", "),
            })?;
        let j = &self.physics.model.joints[k];
        self.targets[k] = target.clamp(j.lower, j.upper);
        Ok(())
    }

    fn root_angle(&self) -> (f64, f64) {
        let rb = &self.physics.world.bodies[self.physics.bodies[0]];
        // A multibody link's `angvel` is one step old (see `Simulation::imu`): the free
        // root's generalized velocity 2 is its rate now.
        let w = self
            .physics
            .slots
            .first()
            .and_then(|s| self.physics.world.multibody_joints.get(s.handle))
            .map_or(rb.angvel(), |(mb, _)| mb.generalized_velocity()[2]);
        (rb.rotation().angle() as f64, w as f64)
    }

    /// The robot's physical state now, in world coordinates (see
    /// [`crate::world::RobotState`]; the out-of-plane components are 0).
    pub fn state(&self) -> crate::world::RobotState {
        let (base_position, base_orientation) = self.base_pose();
        let n = self.physics.model.plane.normal();
        let (a, w) = self.root_angle();
        let v = match self.physics.slots.first() {
            Some(s) => {
                let (mb, _) = self
                    .physics
                    .world
                    .multibody_joints
                    .get(s.handle)
                    .expect("the multibody exists");
                let v = mb.generalized_velocity();
                [v[0] as f64, v[1] as f64]
            }
            None => {
                let l = self.physics.world.bodies[self.physics.bodies[0]].linvel();
                [l.x as f64, l.y as f64]
            }
        };
        // The root's generalized velocity is its centre of mass's: back to its origin.
        let c = self.root_com_offset(a);
        let origin = [v[0] + w * c[1], v[1] - w * c[0]];
        crate::world::RobotState {
            base_position,
            base_orientation,
            base_linear_velocity: self.physics.model.plane.lift(origin[0], origin[1]),
            base_angular_velocity: (n * w).into(),
            joint_positions: self.q.clone(),
            joint_velocities: self.qd.clone(),
        }
    }

    /// The root body's centre of mass relative to its origin at angle `a`, plane (u, v) \[m\].
    fn root_com_offset(&self, a: f64) -> [f64; 2] {
        let c = self.physics.model.bodies[0].com;
        let (s, co) = a.sin_cos();
        [co * c[0] - s * c[1], s * c[0] + co * c[1]]
    }

    /// Places the robot in `state`, as [`crate::Simulation::set_state`]: the base position
    /// and velocities must lie in the plane (out-of-plane components 0) and the base
    /// orientation and angular velocity must turn about the plane's normal.
    pub fn set_state(&mut self, state: &crate::world::RobotState, hold: bool) -> Result<()> {
        let limits: Vec<(&str, f64, f64)> = (0..self.q.len())
            .map(|k| {
                let (lo, hi) = self.joint_limits(k);
                (self.physics.model.joints[k].name.as_str(), lo, hi)
            })
            .collect();
        let rot = state.check(&limits)?;
        let plane = self.physics.model.plane;
        let n = plane.normal();
        let out_of_plane = |name: &str, v: [f64; 3]| -> Result<()> {
            if Vector3::from(v).dot(&n).abs() > 1e-9 {
                return Err(Error::Value {
                    parameter: name.into(),
                    value: format!("{v:?}"),
                    accepted: format!(
                        "a vector in the {} plane (0 along its normal)",
                        plane.name()
                    ),
                });
            }
            Ok(())
        };
        out_of_plane("base_position", state.base_position)?;
        out_of_plane("base_linear_velocity", state.base_linear_velocity)?;
        let wv = Vector3::from(state.base_angular_velocity);
        if (wv - n * wv.dot(&n)).norm() > 1e-9 {
            return Err(Error::Value {
                parameter: "base_angular_velocity".into(),
                value: format!("{wv:?}"),
                accepted: format!("a rotation rate about the {} plane's normal", plane.name()),
            });
        }
        let axis = rot.axis().map_or(n, |a| a.into_inner());
        let a = rot.angle() * axis.dot(&n).signum();
        if rot.angle() > 1e-12 && axis.cross(&n).norm() > 1e-6 {
            return Err(Error::Value {
                parameter: "base_orientation".into(),
                value: format!("{:?}", state.base_orientation),
                accepted: format!("a rotation about the {} plane's normal", plane.name()),
            });
        }
        let [u, v] = plane.project(&Vector3::from(state.base_position));
        // The root's centre of mass from its origin, for its generalized velocity.
        let c = self.root_com_offset(a);
        let w = &mut *self.physics.world;
        w.bodies[self.physics.bodies[0]]
            .set_position(Pose::new(Vector::new(u as f32, v as f32), a as f32), true);
        let Some(first) = self.physics.slots.first() else {
            return self.read_state();
        };
        let (mb, _) = w
            .multibody_joints
            .get_mut(first.handle)
            .expect("the multibody exists");
        let mut disp = vec![0.0f32; mb.ndofs()];
        for ((s, j), &q) in self
            .physics
            .slots
            .iter()
            .zip(&self.physics.model.joints)
            .zip(&state.joint_positions)
        {
            let now = mb.link(s.link_id).expect("link exists").joint.coords()[2];
            disp[s.assembly_id] = (j.sign * (q - j.home)) as f32 - now;
        }
        mb.apply_displacements(&disp);
        mb.forward_kinematics(&w.bodies, true);
        mb.update_rigid_bodies(&mut w.bodies, true);
        let omega = wv.dot(&n);
        let vo = plane.project(&Vector3::from(state.base_linear_velocity));
        let mut gv = mb.generalized_velocity_mut();
        gv[0] = (vo[0] - omega * c[1]) as f32;
        gv[1] = (vo[1] + omega * c[0]) as f32;
        gv[2] = omega as f32;
        for ((s, j), &qd) in self
            .physics
            .slots
            .iter()
            .zip(&self.physics.model.joints)
            .zip(&state.joint_velocities)
        {
            gv[s.assembly_id] = (j.sign * qd) as f32;
        }
        if hold {
            self.targets.copy_from_slice(&state.joint_positions);
            self.arrived.copy_from_slice(&state.joint_positions);
            self.delay.fill(&state.joint_positions);
            self.motor_targets.copy_from_slice(&state.joint_positions);
        }
        self.read_state()
    }

    fn weighted_u(&self, forces: &[f64]) -> Option<f64> {
        let total: f64 = forces.iter().sum();
        if !(total > MIN_FORCE) {
            return None;
        }
        Some(
            self.physics
                .sensor_u
                .iter()
                .zip(forces)
                .map(|(u, f)| u * f)
                .sum::<f64>()
                / total,
        )
    }

    fn lift_xy(&self, u: f64) -> [f64; 2] {
        let p = self.physics.model.plane.lift(u, 0.0);
        [p[0], p[1]]
    }

    fn unstable(&self, location: String, message: String) -> Error {
        Error::Unstable {
            time: self.time,
            step: self.step,
            location,
            message,
        }
    }

    fn read_state(&mut self) -> Result<()> {
        let dt = self.config.dt;
        for (k, s) in self.physics.slots.iter().enumerate() {
            let j = &self.physics.model.joints[k];
            let (mb, _) = self
                .physics
                .world
                .multibody_joints
                .get(s.handle)
                .ok_or_else(|| self.unstable("multibody".into(), "joint lost".into()))?;
            let link = mb
                .link(s.link_id)
                .ok_or_else(|| self.unstable("multibody".into(), "link lost".into()))?;
            let q = j.home + j.sign * link.joint.coords()[2] as f64;
            let qd = j.sign * mb.generalized_velocity()[s.assembly_id] as f64;
            if !q.is_finite() || !qd.is_finite() || qd.abs() > 1e3 {
                return Err(self.unstable(
                    format!("joint \"{}\"", j.name),
                    format!("q = {q} rad, qd = {qd} rad/s"),
                ));
            }
            self.q[k] = q;
            self.qd[k] = qd;
            self.torque[k] = j.servo.torque(self.motor_targets[k], q, qd);
        }
        let t = self.physics.world.bodies[self.physics.bodies[0]].translation();
        if !(t.x.is_finite() && t.y.is_finite() && t.x.abs() < 1e3 && t.y.abs() < 1e3) {
            return Err(self.unstable(
                format!("body \"{}\"", self.physics.model.bodies[0].name),
                format!("position ({}, {}) m", t.x, t.y),
            ));
        }
        let plane = self.physics.model.plane;
        for (i, &c) in self.physics.sensor_colliders.iter().enumerate() {
            let (f, force) = match self
                .physics
                .world
                .narrow_phase
                .contact_pair(c, self.physics.floor_collider)
            {
                Some(pair) => {
                    let [u, v] = contact_force_on(pair, c, dt);
                    (pair.total_impulse_magnitude() as f64 / dt, plane.lift(u, v))
                }
                None => (0.0, [0.0; 3]),
            };
            self.contact_force[i] = force;
            if !f.is_finite() || f > 1e5 {
                return Err(self.unstable(
                    format!("sensor \"{}\"", self.physics.model.sensors[i].name),
                    format!("force {f} N"),
                ));
            }
            self.true_forces[i] = f;
            let spec = &self.physics.model.sensors[i];
            let rb = &self.physics.world.bodies
                [self.physics.bodies[self.physics.model.feet[spec.foot].body]];
            let w = rb.position().transform_point(v2(spec.point));
            self.physics.sensor_u[i] = w.x as f64;
            self.sensor_world[i] = plane.lift(w.x as f64, w.y as f64);
        }
        self.process_sensors();
        Ok(())
    }

    /// The pose now of robot link `link` (an index into the robot's links, see
    /// [`Robot::link_index`]): position \[m\] and orientation quaternion (w, x, y, z) in
    /// the world frame, welded links moving with their planar body at their home
    /// out-of-plane coordinate. Panics for no such link.
    pub fn link_pose(&self, link: usize) -> LinkPose {
        let plane = self.physics.model.plane;
        let n = nalgebra::Unit::new_unchecked(plane.normal());
        let (rel, off, home_rot) = &self.physics.link_local[link];
        let rb =
            &self.physics.world.bodies[self.physics.bodies[self.physics.model.body_of_link[link]]];
        let t = rb.translation();
        let a = rb.rotation().angle() as f64;
        let (s, c) = (a.sin(), a.cos());
        let u = t.x as f64 + c * rel[0] - s * rel[1];
        let v = t.y as f64 + s * rel[0] + c * rel[1];
        let mut p = plane.lift(u, v);
        match plane {
            Plane::Sagittal => p[1] = *off,
            Plane::Frontal => p[0] = *off,
        }
        let q = UnitQuaternion::from_axis_angle(&n, a) * home_rot;
        [p[0], p[1], p[2], q.w, q.i, q.j, q.k]
    }
}

impl Physics for RapierPlanar {
    /// The torso IMU: the root body's orientation (a rotation about the plane's normal) and
    /// body-frame angular velocity.
    fn imu(sim: &PlanarSimulation) -> Imu {
        let (a, w) = sim.root_angle();
        let n = sim.physics.model.plane.normal();
        let uq = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(n), a);
        let (roll, pitch, yaw) = uq.euler_angles();
        Imu {
            orientation: [uq.w, uq.i, uq.j, uq.k],
            roll,
            pitch,
            yaw,
            angular_velocity: [n.x * w, n.y * w, n.z * w],
        }
    }

    /// The base (root body) position \[m\] and orientation quaternion (w, x, y, z).
    fn base_pose(sim: &PlanarSimulation) -> ([f64; 3], [f64; 4]) {
        let rb = &sim.physics.world.bodies[sim.physics.bodies[0]];
        let t = rb.translation();
        let imu = sim.imu();
        (
            sim.physics.model.plane.lift(t.x as f64, t.y as f64),
            imu.orientation,
        )
    }

    /// The true centre of mass in the world frame (out-of-plane coordinate 0) \[m\].
    fn com(sim: &PlanarSimulation) -> [f64; 3] {
        let mut c = [0.0; 2];
        let mut m = 0.0;
        // From the model's mass properties and the body poses (rapier's world-space centre
        // of mass is only updated by a step).
        for (b, &h) in sim.physics.model.bodies.iter().zip(&sim.physics.bodies) {
            let p = sim.physics.world.bodies[h]
                .position()
                .transform_point(v2(b.com));
            let mi = b.mass;
            c[0] += mi * p.x as f64;
            c[1] += mi * p.y as f64;
            m += mi;
        }
        sim.physics.model.plane.lift(c[0] / m, c[1] / m)
    }

    /// The combined ZMP from the readings, world (x, y), out-of-plane coordinate 0 \[m\].
    fn zmp(sim: &PlanarSimulation) -> Option<[f64; 2]> {
        sim.weighted_u(&sim.readings).map(|u| sim.lift_xy(u))
    }

    /// The combined centre of pressure from the true contact forces \[m\].
    fn true_zmp(sim: &PlanarSimulation) -> Option<[f64; 2]> {
        sim.weighted_u(&sim.true_forces).map(|u| sim.lift_xy(u))
    }

    /// Signed distance of the combined ZMP from the ends of the support interval (the span
    /// of the loaded contacts along the plane) \[4.8\], positive inside \[m\].
    fn support_margin(sim: &PlanarSimulation) -> Option<f64> {
        let z = sim.weighted_u(&sim.readings)?;
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for (&u, &f) in sim.physics.sensor_u.iter().zip(&sim.readings) {
            if f > MIN_FORCE {
                lo = lo.min(u);
                hi = hi.max(u);
            }
        }
        Some((z - lo).min(hi - z))
    }

    /// Whether the robot has fallen: torso tilt beyond `fall_tilt`, or the pelvis below
    /// half its home height.
    fn fallen(sim: &PlanarSimulation) -> bool {
        let (a, _) = sim.root_angle();
        let t = sim.physics.world.bodies[sim.physics.bodies[0]].translation();
        let n = floor_normal(&sim.config.floor, sim.physics.model.plane, sim.time);
        let height = n[0] * t.x as f64 + n[1] * t.y as f64;
        a.abs() > sim.config.fall_tilt || height < 0.5 * sim.home_height
    }

    /// One physics step of `dt` (as [`crate::Simulation::step`]).
    fn step(sim: &mut PlanarSimulation) -> Result<()> {
        let dt = sim.config.dt;
        let (t_next, t_mid) = sim.next_step_times();
        let plane = sim.physics.model.plane;
        if matches!(sim.config.floor, Floor::Tilt { .. }) {
            let a = plane.tilt_sign() * sim.config.floor.angle_at(t_next);
            sim.physics.world.bodies[sim.physics.floor_body]
                .set_next_kinematic_rotation(Rotation::new(a as f32));
        }
        // Bodies are touched (and so marked modified for rapier) only when a force is to
        // be applied or cleared.
        let pushing = sim.pushing_at(t_mid);
        for (bi, &h) in sim.physics.bodies.iter().enumerate() {
            if !pushing && !sim.forces_applied {
                break;
            }
            let rb = &mut sim.physics.world.bodies[h];
            // Rapier keeps user forces and torques until they are cleared.
            rb.reset_forces(false);
            rb.reset_torques(false);
            for p in &sim.pushes {
                if sim.physics.model.body_of_link[p.link] != bi || !p.acts_at(t_mid) {
                    continue;
                }
                let w = sim.physics.model.link_poses[p.link] * Point3::from(p.point);
                let q = plane.project(&w.coords);
                let o = sim.physics.model.bodies[bi].origin;
                let world_point = rb
                    .position()
                    .transform_point(v2([q[0] - o[0], q[1] - o[1]]));
                let f = plane.project(&Vector3::from(p.force));
                rb.add_force_at_point(v2(f), world_point, true);
            }
        }
        let mut saturated_any = false;
        // Servos as in the 3D simulation (the delay line, `Servo::drive`).
        sim.delay.step(&sim.targets, &mut sim.arrived);
        for (k, s) in sim.physics.slots.iter().enumerate() {
            let j = &sim.physics.model.joints[k];
            let target = j
                .servo
                .rate_limited(sim.motor_targets[k], sim.arrived[k], dt);
            sim.motor_targets[k] = target;
            let drive = j.servo.drive(target, sim.q[k], sim.qd[k], j.lower, j.upper);
            if let Some((mb, _)) = sim
                .physics
                .world
                .multibody_joints
                .get_mut_internal(s.handle)
            {
                mb.damping_mut()[s.assembly_id] = drive.damping as f32;
                if let Some(link) = mb.link_mut(s.link_id) {
                    let rest = j.sign * (target - j.home);
                    link.joint
                        .set_spring(SPRING_AXIS, drive.stiffness as f32, rest as f32);
                    link.joint
                        .data
                        .limit_axes
                        .set(JointAxesMask::ANG_X, drive.at_limit);
                }
            }
            if let Some(tau) = drive.saturated {
                saturated_any = true;
                // The planar angle is sign · (q − home): a torque τ on q is sign · τ on it.
                let torque = (j.sign * tau) as f32;
                sim.physics.world.bodies[sim.physics.bodies[j.child]].add_torque(torque, true);
                sim.physics.world.bodies[sim.physics.bodies[j.parent]].add_torque(-torque, true);
            }
        }
        sim.physics.world.step();
        sim.finish_step(t_next, pushing || saturated_any);
        sim.read_state()
    }

    /// The lower and upper limits of planar joint `k` \[rad\].
    fn joint_limits(sim: &PlanarSimulation, k: usize) -> (f64, f64) {
        let j = &sim.physics.model.joints[k];
        (j.lower, j.upper)
    }

    /// Appends the current state as one row of the log (the link poses: as 3D's, welded
    /// links moving with their body at their home out-of-plane coordinate).
    fn record(sim: &mut PlanarSimulation) {
        for i in 0..sim.link_world.len() {
            sim.link_world[i] = sim.link_pose(i);
        }
        let plane = sim.physics.model.plane;
        sim.push_log_row(plane.tilt_axis());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sagittal_model_keeps_the_pitch_joints_and_welds_the_rest() {
        let r = Robot::dany_walker().unwrap();
        let m = PlanarModel::from_robot(&r, Plane::Sagittal).unwrap();
        let names: Vec<&str> = m.joints.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "left_hip_pitch",
                "left_knee",
                "left_ankle_pitch",
                "right_hip_pitch",
                "right_knee",
                "right_ankle_pitch"
            ]
        );
        assert_eq!(m.bodies.len(), 7);
        assert!((m.total_mass() - r.total_mass()).abs() < 1e-12);
        let s: Vec<&str> = m.sensors.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(s, ["left_heel", "left_toe", "right_heel", "right_toe"]);
        // The toe contact stands for both toe corners, at their mean point.
        assert_eq!(m.sensors[1].merged.len(), 2);
        assert!((m.sensors[1].foot_point[0] - 0.055).abs() < 1e-12);
    }

    #[test]
    fn frontal_model_keeps_the_roll_joints_with_inner_and_outer_edges() {
        let r = Robot::dany_walker().unwrap();
        let m = PlanarModel::from_robot(&r, Plane::Frontal).unwrap();
        assert_eq!(m.joints.len(), 4);
        assert_eq!(m.bodies.len(), 5);
        let s: Vec<&str> = m.sensors.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(
            s,
            ["left_inner", "left_outer", "right_outer", "right_inner"]
        );
        // Left foot outward is +y, right foot outward is −y (in their own frames).
        assert!(m.sensors[1].foot_point[1] > 0.0 && m.sensors[2].foot_point[1] < 0.0);
        // Parallel axis: a welded body's inertia is at least that of its parts about the
        // plane normal through their own centres of mass.
        let leg = &m.bodies[1];
        assert_eq!(leg.links.len(), 4);
        assert!(leg.inertia > 4.0 * 7.5e-6);
    }
}
