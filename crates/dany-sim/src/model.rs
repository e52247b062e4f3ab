//! The robot model: a URDF file with a small Dany extension, read into [`Robot`].
//!
//! The default robot (the Dany walker, described in `docs/robot.md`) is
//! `crates/dany-sim/models/dany_walker.urdf`, embedded in the library with `include_str!`
//! so that it ships inside the Python wheel. The file's header comment documents the
//! `dany:` extension elements (servo parameters, force-sensor points, home pose).
//!
//! URDF conventions used here: a joint's `<origin xyz rpy>` places the child link frame in
//! the parent link frame at q = 0, with `rpy` fixed-axis roll-pitch-yaw,
//! R = Rz(yaw)·Ry(pitch)·Rx(roll); the joint rotates the child frame about `<axis>`
//! (a unit vector in the joint/child frame) by q \[rad\], right-hand rule.

use std::collections::HashMap;

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::error::{Error, Result};

pub use dany_core::kinematics::LegGeometry;

/// The default model file's text (the Dany walker).
pub const DANY_WALKER_URDF: &str = include_str!("../models/dany_walker.urdf");
/// The label used for the embedded model in error messages.
pub const DANY_WALKER_LABEL: &str = "<embedded dany_walker.urdf>";

/// The names of the ten joints of the Dany walker, in the order of every joint array of the
/// simulator's default model: left leg top to bottom, then the right leg.
pub const JOINT_NAMES: [&str; 10] = [
    "left_hip_roll",
    "left_hip_pitch",
    "left_knee",
    "left_ankle_pitch",
    "left_ankle_roll",
    "right_hip_roll",
    "right_hip_pitch",
    "right_knee",
    "right_ankle_pitch",
    "right_ankle_roll",
];

/// Mass properties of a link, in the link frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Inertial {
    /// Mass \[kg\] (> 0).
    pub mass: f64,
    /// Centre of mass in the link frame \[m\].
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, in the link frame's axes \[kg·m²\].
    pub inertia: Matrix3<f64>,
}

/// One rigid link.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// The URDF link name.
    pub name: String,
    /// Mass, centre of mass and inertia.
    pub inertial: Inertial,
}

/// Kind of a joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// A revolute joint with position limits (URDF `revolute`).
    Revolute,
    /// A revolute joint without position limits (URDF `continuous`).
    Continuous,
    /// A rigid connection (URDF `fixed`): no degree of freedom, no servo.
    Fixed,
}

/// A hobby position servo: PD position loop with a torque limit and a speed limit.
///
/// The torque it applies is τ = clamp(k·(q* − q) − d·q̇, −τ_max, τ_max) \[N·m\], where the
/// motor target q* follows the commanded target at most `speed_limit` \[rad/s\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Servo {
    /// Position stiffness k \[N·m/rad\].
    pub stiffness: f64,
    /// Velocity damping d \[N·m·s/rad\].
    pub damping: f64,
    /// Reflected rotor inertia added to the joint \[kg·m²\].
    pub armature: f64,
    /// Torque limit τ_max \[N·m\] (the URDF `<limit effort>`).
    pub torque_limit: f64,
    /// Speed limit of the target \[rad/s\] (the URDF `<limit velocity>`).
    pub speed_limit: f64,
}

impl Servo {
    /// The servo law, shared by the 3D and the planar simulations: the torque the servo
    /// applies at motor target `target` \[rad\], position `q` \[rad\] and velocity `qd`
    /// \[rad/s\], τ = clamp(k·(q* − q) − d·q̇, −τ_max, τ_max) \[N·m\].
    pub fn torque(&self, target: f64, q: f64, qd: f64) -> f64 {
        (self.stiffness * (target - q) - self.damping * qd)
            .clamp(-self.torque_limit, self.torque_limit)
    }

    /// How a simulator drives this servo over the next step, at motor target `target`
    /// \[rad\], position `q` \[rad\], velocity `qd` \[rad/s\] and joint limits `lower`,
    /// `upper` \[rad\] (infinite for none).
    ///
    /// The simulators run an unsaturated servo as a joint spring-damper integrated implicitly
    /// in the multibody's mass matrix (stable at any stiffness, and coupled exactly to the
    /// contacts within the step); a servo the law would drive past its torque limit applies
    /// ±τ_max instead. A joint-limit constraint row is only needed at the limit: rapier's
    /// row is inert inside the range, so switching it on within [`LIMIT_MARGIN`] of a limit
    /// changes nothing but the work.
    pub fn drive(&self, target: f64, q: f64, qd: f64, lower: f64, upper: f64) -> ServoDrive {
        let tau = self.stiffness * (target - q) - self.damping * qd;
        let at_limit = q <= lower + LIMIT_MARGIN || q >= upper - LIMIT_MARGIN;
        if tau.abs() > self.torque_limit {
            ServoDrive {
                stiffness: 0.0,
                damping: 0.0,
                saturated: Some(tau.clamp(-self.torque_limit, self.torque_limit)),
                at_limit,
            }
        } else {
            ServoDrive {
                stiffness: self.stiffness,
                damping: self.damping,
                saturated: None,
                at_limit,
            }
        }
    }

    /// The motor target after one step of `dt` \[s\]: it moves from `current` toward the
    /// commanded `target` \[rad\] at most `speed_limit · dt` \[rad\].
    pub fn rate_limited(&self, current: f64, target: f64, dt: f64) -> f64 {
        let max_step = self.speed_limit * dt;
        current + (target - current).clamp(-max_step, max_step)
    }
}

/// How close to a joint limit its constraint row is switched on \[rad\] (any margin >= 0
/// gives the same physics; see [`Servo::drive`]).
pub const LIMIT_MARGIN: f64 = 0.02;

/// What a simulator applies for one servo over the next step ([`Servo::drive`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoDrive {
    /// Stiffness of the implicit joint spring, whose rest position is the motor target
    /// \[N·m/rad\] (0 when saturated).
    pub stiffness: f64,
    /// Damping of the implicit joint damper \[N·m·s/rad\] (0 when saturated).
    pub damping: f64,
    /// The saturated torque ±τ_max to apply as a torque pair on the joint's two links
    /// \[N·m\], `None` inside the limit.
    pub saturated: Option<f64>,
    /// Whether the joint is at (or within [`LIMIT_MARGIN`] of) a limit: its limit row is
    /// needed.
    pub at_limit: bool,
}

/// One joint between a parent and a child link.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The URDF joint name.
    pub name: String,
    /// Revolute, continuous or fixed.
    pub kind: JointKind,
    /// Index of the parent link in [`Robot::links`].
    pub parent: usize,
    /// Index of the child link in [`Robot::links`].
    pub child: usize,
    /// Position of the child frame's origin in the parent frame at q = 0 \[m\].
    pub origin_xyz: Vector3<f64>,
    /// Orientation of the child frame in the parent frame at q = 0 (from URDF `rpy`).
    pub origin_rot: Rotation3<f64>,
    /// Unit rotation axis in the child frame.
    pub axis: Vector3<f64>,
    /// Lower position limit \[rad\] (`-inf` for continuous and fixed joints).
    pub lower: f64,
    /// Upper position limit \[rad\] (`inf` for continuous and fixed joints).
    pub upper: f64,
    /// The servo driving the joint.
    pub servo: Servo,
    /// Home position \[rad\] (`dany:home`, 0 when absent).
    pub home: f64,
}

/// A foot force sensor: a contact point under a sole.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorSpec {
    /// The sensor's name.
    pub name: String,
    /// Index of the foot link in [`Robot::links`].
    pub link: usize,
    /// Contact point on the sole, in the foot link frame \[m\].
    pub point: Vector3<f64>,
    /// Radius of the ball that simulates the sensor \[m\]; its centre is `radius` above `point`.
    pub radius: f64,
}

/// A foot: a link carrying force sensors.
#[derive(Debug, Clone, PartialEq)]
pub struct Foot {
    /// Index of the foot link in [`Robot::links`].
    pub link: usize,
    /// Indices of its sensors in [`Robot::sensors`].
    pub sensors: Vec<usize>,
}

/// A robot read from a model file: links, the joint tree, servos, sensors and home pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// The URDF robot name.
    pub name: String,
    /// Where the model came from (a path or [`DANY_WALKER_LABEL`]), for error messages.
    pub source: String,
    /// All links; the root is [`Robot::root`].
    pub links: Vec<Link>,
    /// All joints, ordered so that a joint's parent link is the root or the child of an
    /// earlier joint (a topological order of the tree).
    pub joints: Vec<Joint>,
    /// Index of the root link (the floating base).
    pub root: usize,
    /// All force sensors, in file order.
    pub sensors: Vec<SensorSpec>,
    /// The feet (links with sensors), in order of their first sensor in the file.
    pub feet: Vec<Foot>,
}

fn model_err(file: &str, element: impl Into<String>, message: impl Into<String>) -> Error {
    Error::Model {
        file: file.to_string(),
        element: element.into(),
        message: message.into(),
    }
}

fn parse_floats<const N: usize>(
    file: &str,
    element: &str,
    attr: &str,
    text: &str,
) -> Result<[f64; N]> {
    let mut out = [0.0; N];
    let mut count = 0;
    for word in text.split_whitespace() {
        if count == N {
            return Err(model_err(
                file,
                element,
                format!("{attr}=\"{text}\": expected {N} numbers"),
            ));
        }
        let v: f64 = word.parse().map_err(|_| {
            model_err(
                file,
                element,
                format!("{attr}=\"{text}\": `{word}` is not a number"),
            )
        })?;
        if !v.is_finite() {
            return Err(model_err(
                file,
                element,
                format!("{attr}=\"{text}\": numbers must be finite"),
            ));
        }
        out[count] = v;
        count += 1;
    }
    if count != N {
        return Err(model_err(
            file,
            element,
            format!("{attr}=\"{text}\": expected {N} numbers"),
        ));
    }
    Ok(out)
}

fn attr_f64(
    file: &str,
    element: &str,
    node: roxmltree::Node<'_, '_>,
    attr: &str,
) -> Result<Option<f64>> {
    match node.attribute(attr) {
        None => Ok(None),
        Some(t) => Ok(Some(parse_floats::<1>(file, element, attr, t)?[0])),
    }
}

fn required_f64(
    file: &str,
    element: &str,
    node: roxmltree::Node<'_, '_>,
    attr: &str,
) -> Result<f64> {
    attr_f64(file, element, node, attr)?
        .ok_or_else(|| model_err(file, element, format!("missing attribute `{attr}`")))
}

/// URDF `rpy` (fixed-axis roll, pitch, yaw) to a rotation: R = Rz(yaw)·Ry(pitch)·Rx(roll).
pub fn rpy_to_rotation(rpy: [f64; 3]) -> Rotation3<f64> {
    let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), rpy[0]);
    let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), rpy[1]);
    let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), rpy[2]);
    rz * ry * rx
}

fn origin_of(
    file: &str,
    element: &str,
    node: roxmltree::Node<'_, '_>,
) -> Result<(Vector3<f64>, Rotation3<f64>)> {
    match node.children().find(|c| c.has_tag_name("origin")) {
        None => Ok((Vector3::zeros(), Rotation3::identity())),
        Some(o) => {
            let xyz = match o.attribute("xyz") {
                Some(t) => parse_floats::<3>(file, element, "origin xyz", t)?,
                None => [0.0; 3],
            };
            let rpy = match o.attribute("rpy") {
                Some(t) => parse_floats::<3>(file, element, "origin rpy", t)?,
                None => [0.0; 3],
            };
            Ok((Vector3::from(xyz), rpy_to_rotation(rpy)))
        }
    }
}

fn is_dany(node: &roxmltree::Node<'_, '_>, name: &str) -> bool {
    node.is_element() && node.tag_name().name() == name && {
        let ns = node.tag_name().namespace();
        ns.is_some_and(|n| n.contains("dany"))
            || node.lookup_prefix(ns.unwrap_or("")) == Some("dany")
    }
}

impl Robot {
    /// The default robot, the Dany walker, from the embedded model file.
    pub fn dany_walker() -> Result<Self> {
        Self::from_urdf_str(DANY_WALKER_URDF, DANY_WALKER_LABEL)
    }

    /// Reads a model file (URDF with the Dany extension) from `path`.
    pub fn from_file(path: impl AsRef<std::path::Path>) -> Result<Self> {
        let path = path.as_ref();
        let label = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: label.clone(),
            message: e.to_string(),
        })?;
        Self::from_urdf_str(&text, &label)
    }

    /// Reads a model from URDF text; `source` names it in error messages.
    ///
    /// Errors ([`Error::Model`], naming the element and `source`): malformed XML, a link or
    /// joint without a name or with a duplicate name, a joint naming an unknown link, a joint
    /// graph that is not a tree (a link with two parents, a cycle, several roots), a mass
    /// <= 0, an inertia that is not symmetric positive definite, a movable joint without
    /// positive effort and velocity limits, a servo without positive stiffness, fewer than
    /// three sensors on a foot (or none at all), and `dany:` elements naming unknown joints
    /// or links.
    pub fn from_urdf_str(text: &str, source: &str) -> Result<Self> {
        let file = source;
        let doc = roxmltree::Document::parse(text)
            .map_err(|e| model_err(file, "XML", format!("malformed XML: {e}")))?;
        let robot = doc.root_element();
        if !robot.has_tag_name("robot") {
            return Err(model_err(
                file,
                format!("<{}>", robot.tag_name().name()),
                "the root element must be <robot>",
            ));
        }
        let name = robot.attribute("name").unwrap_or("robot").to_string();

        // Links.
        let mut links = Vec::new();
        let mut link_index: HashMap<String, usize> = HashMap::new();
        for node in robot.children().filter(|n| n.has_tag_name("link")) {
            let lname = node
                .attribute("name")
                .ok_or_else(|| model_err(file, "<link>", "missing attribute `name`"))?;
            let element = format!("link \"{lname}\"");
            if link_index.contains_key(lname) {
                return Err(model_err(file, element, "duplicate link name"));
            }
            let inertial = Self::read_inertial(file, &element, node)?;
            link_index.insert(lname.to_string(), links.len());
            links.push(Link {
                name: lname.to_string(),
                inertial,
            });
        }
        if links.is_empty() {
            return Err(model_err(file, "<robot>", "no <link> elements"));
        }

        // Servo defaults.
        let mut default_servo = (None, None, None);
        let mut servo_overrides: Vec<(String, roxmltree::Node<'_, '_>)> = Vec::new();
        for node in robot.children().filter(|n| is_dany(n, "servo")) {
            match node.attribute("joint") {
                None => {
                    let el = "dany:servo (defaults)";
                    default_servo = (
                        attr_f64(file, el, node, "stiffness")?,
                        attr_f64(file, el, node, "damping")?,
                        attr_f64(file, el, node, "armature")?,
                    );
                }
                Some(j) => servo_overrides.push((j.to_string(), node)),
            }
        }

        // Joints.
        let mut raw_joints = Vec::new();
        let mut joint_names: HashMap<String, usize> = HashMap::new();
        let mut parent_of: Vec<Option<usize>> = vec![None; links.len()];
        for node in robot.children().filter(|n| n.has_tag_name("joint")) {
            let jname = node
                .attribute("name")
                .ok_or_else(|| model_err(file, "<joint>", "missing attribute `name`"))?;
            let element = format!("joint \"{jname}\"");
            if joint_names.contains_key(jname) {
                return Err(model_err(file, element, "duplicate joint name"));
            }
            let kind = match node.attribute("type") {
                Some("revolute") => JointKind::Revolute,
                Some("continuous") => JointKind::Continuous,
                Some("fixed") => JointKind::Fixed,
                Some(other) => {
                    return Err(model_err(
                        file,
                        element,
                        format!(
                            "joint type `{other}` is not supported: accepted revolute, continuous, fixed"
                        ),
                    ));
                }
                None => return Err(model_err(file, element, "missing attribute `type`")),
            };
            let link_ref = |tag: &str| -> Result<usize> {
                let n = node
                    .children()
                    .find(|c| c.has_tag_name(tag))
                    .ok_or_else(|| model_err(file, &element, format!("missing <{tag}>")))?;
                let l = n
                    .attribute("link")
                    .ok_or_else(|| model_err(file, &element, format!("<{tag}> has no `link`")))?;
                link_index.get(l).copied().ok_or_else(|| {
                    model_err(
                        file,
                        &element,
                        format!("<{tag} link=\"{l}\">: no such link"),
                    )
                })
            };
            let parent = link_ref("parent")?;
            let child = link_ref("child")?;
            if parent == child {
                return Err(model_err(
                    file,
                    element,
                    "not a tree: parent and child are the same link",
                ));
            }
            if let Some(other) = parent_of[child] {
                let other_name: &String = &raw_joints
                    .iter()
                    .map(|j: &Joint| &j.name)
                    .nth(other)
                    .cloned()
                    .unwrap_or_default();
                return Err(model_err(
                    file,
                    element,
                    format!(
                        "not a tree: link \"{}\" already has a parent through joint \"{other_name}\"",
                        links[child].name
                    ),
                ));
            }
            parent_of[child] = Some(raw_joints.len());
            let (origin_xyz, origin_rot) = origin_of(file, &element, node)?;
            let axis = match node.children().find(|c| c.has_tag_name("axis")) {
                None => Vector3::x(),
                Some(a) => Vector3::from(parse_floats::<3>(
                    file,
                    &element,
                    "axis xyz",
                    a.attribute("xyz").unwrap_or("1 0 0"),
                )?),
            };
            let norm = axis.norm();
            if norm < 1e-9 {
                return Err(model_err(file, element, "axis must not be zero"));
            }
            let axis = axis / norm;
            let limit = node.children().find(|c| c.has_tag_name("limit"));
            let (mut lower, mut upper, mut effort, mut velocity) =
                (f64::NEG_INFINITY, f64::INFINITY, 0.0, 0.0);
            if let Some(l) = limit {
                effort = attr_f64(file, &element, l, "effort")?.unwrap_or(0.0);
                velocity = attr_f64(file, &element, l, "velocity")?.unwrap_or(0.0);
                if kind == JointKind::Revolute {
                    lower = attr_f64(file, &element, l, "lower")?.unwrap_or(0.0);
                    upper = attr_f64(file, &element, l, "upper")?.unwrap_or(0.0);
                }
            }
            if kind == JointKind::Revolute && !(lower < upper) {
                return Err(model_err(
                    file,
                    element,
                    format!("limit lower = {lower} must be below upper = {upper}"),
                ));
            }
            if kind != JointKind::Fixed {
                if !(effort > 0.0) {
                    return Err(model_err(
                        file,
                        element,
                        format!("<limit effort> = {effort} N·m: accepted (0, inf)"),
                    ));
                }
                if !(velocity > 0.0) {
                    return Err(model_err(
                        file,
                        element,
                        format!("<limit velocity> = {velocity} rad/s: accepted (0, inf)"),
                    ));
                }
            }
            let servo = Servo {
                stiffness: default_servo.0.unwrap_or(30.0),
                damping: default_servo.1.unwrap_or(0.5),
                armature: default_servo.2.unwrap_or(0.0),
                torque_limit: effort,
                speed_limit: velocity,
            };
            joint_names.insert(jname.to_string(), raw_joints.len());
            raw_joints.push(Joint {
                name: jname.to_string(),
                kind,
                parent,
                child,
                origin_xyz,
                origin_rot,
                axis,
                lower,
                upper,
                servo,
                home: 0.0,
            });
        }

        // The tree: exactly one root, every link reachable from it.
        let roots: Vec<usize> = (0..links.len())
            .filter(|&i| parent_of[i].is_none())
            .collect();
        if roots.len() != 1 {
            let names: Vec<&str> = roots.iter().map(|&i| links[i].name.as_str()).collect();
            return Err(model_err(
                file,
                "<robot>",
                format!(
                    "not a tree: {} links have no parent ({}); exactly one root is accepted",
                    roots.len(),
                    names.join(", ")
                ),
            ));
        }
        let root = roots[0];
        let mut order = Vec::with_capacity(raw_joints.len());
        let mut stack = vec![root];
        let mut reached = vec![false; links.len()];
        reached[root] = true;
        while let Some(l) = stack.pop() {
            for (ji, j) in raw_joints.iter().enumerate() {
                if j.parent == l && !reached[j.child] {
                    reached[j.child] = true;
                    order.push(ji);
                    stack.push(j.child);
                }
            }
        }
        if let Some(i) = (0..links.len()).find(|&i| !reached[i]) {
            return Err(model_err(
                file,
                format!("link \"{}\"", links[i].name),
                "not a tree: the link is on a cycle, not reachable from the root",
            ));
        }
        order.sort_unstable();
        let mut joints: Vec<Joint> = Vec::with_capacity(raw_joints.len());
        // Keep file order when it is already topological; otherwise fall back to BFS order.
        let file_order_ok = {
            let mut seen = vec![false; links.len()];
            seen[root] = true;
            raw_joints.iter().all(|j| {
                let ok = seen[j.parent];
                seen[j.child] = true;
                ok
            })
        };
        if file_order_ok {
            joints.extend(raw_joints.iter().cloned());
        } else {
            let mut seen = vec![false; links.len()];
            seen[root] = true;
            while joints.len() < raw_joints.len() {
                for j in &raw_joints {
                    if seen[j.parent] && !seen[j.child] {
                        seen[j.child] = true;
                        joints.push(j.clone());
                    }
                }
            }
        }
        let find_joint = |joints: &[Joint], name: &str, element: &str| -> Result<usize> {
            joints.iter().position(|j| j.name == name).ok_or_else(|| {
                let known: Vec<&str> = joints.iter().map(|j| j.name.as_str()).collect();
                model_err(
                    file,
                    element,
                    format!("unknown joint `{name}`; known: {}", known.join(", ")),
                )
            })
        };

        // Servo overrides.
        for (jname, node) in servo_overrides {
            let element = format!("dany:servo joint=\"{jname}\"");
            let ji = find_joint(&joints, &jname, &element)?;
            let s = &mut joints[ji].servo;
            if let Some(v) = attr_f64(file, &element, node, "stiffness")? {
                s.stiffness = v;
            }
            if let Some(v) = attr_f64(file, &element, node, "damping")? {
                s.damping = v;
            }
            if let Some(v) = attr_f64(file, &element, node, "armature")? {
                s.armature = v;
            }
        }
        for j in &joints {
            if j.kind == JointKind::Fixed {
                continue;
            }
            let element = format!("dany:servo of joint \"{}\"", j.name);
            if !(j.servo.stiffness > 0.0) {
                return Err(model_err(
                    file,
                    element,
                    format!(
                        "stiffness = {} N·m/rad: accepted (0, inf)",
                        j.servo.stiffness
                    ),
                ));
            }
            if !(j.servo.damping >= 0.0) || !(j.servo.armature >= 0.0) {
                return Err(model_err(
                    file,
                    element,
                    "damping and armature: accepted [0, inf)",
                ));
            }
        }

        // Home pose.
        for node in robot.children().filter(|n| is_dany(n, "home")) {
            let jname = node
                .attribute("joint")
                .ok_or_else(|| model_err(file, "dany:home", "missing attribute `joint`"))?;
            let element = format!("dany:home joint=\"{jname}\"");
            let ji = find_joint(&joints, jname, &element)?;
            let q = required_f64(file, &element, node, "position")?;
            let j = &mut joints[ji];
            if !(q >= j.lower && q <= j.upper) {
                return Err(model_err(
                    file,
                    element,
                    format!(
                        "position = {q} rad is outside the joint limits [{}, {}]",
                        j.lower, j.upper
                    ),
                ));
            }
            j.home = q;
        }

        // Sensors and feet.
        let mut sensors: Vec<SensorSpec> = Vec::new();
        let mut feet: Vec<Foot> = Vec::new();
        for node in robot.children().filter(|n| is_dany(n, "sensor")) {
            let sname = node
                .attribute("name")
                .ok_or_else(|| model_err(file, "dany:sensor", "missing attribute `name`"))?;
            let element = format!("dany:sensor name=\"{sname}\"");
            if sensors.iter().any(|s| s.name == sname) {
                return Err(model_err(file, element, "duplicate sensor name"));
            }
            let lname = node
                .attribute("link")
                .ok_or_else(|| model_err(file, &element, "missing attribute `link`"))?;
            let link = *link_index.get(lname).ok_or_else(|| {
                model_err(file, &element, format!("link=\"{lname}\": no such link"))
            })?;
            let xyz = parse_floats::<3>(
                file,
                &element,
                "xyz",
                node.attribute("xyz")
                    .ok_or_else(|| model_err(file, &element, "missing attribute `xyz`"))?,
            )?;
            let radius = attr_f64(file, &element, node, "radius")?.unwrap_or(0.004);
            if !(radius > 0.0) {
                return Err(model_err(
                    file,
                    element,
                    format!("radius = {radius} m: accepted (0, inf)"),
                ));
            }
            let idx = sensors.len();
            sensors.push(SensorSpec {
                name: sname.to_string(),
                link,
                point: Vector3::from(xyz),
                radius,
            });
            match feet.iter_mut().find(|f| f.link == link) {
                Some(f) => f.sensors.push(idx),
                None => feet.push(Foot {
                    link,
                    sensors: vec![idx],
                }),
            }
        }
        if feet.is_empty() {
            return Err(model_err(
                file,
                "<robot>",
                "missing sensors: no dany:sensor elements (each foot needs at least 3)",
            ));
        }
        for f in &feet {
            let element = format!("link \"{}\"", links[f.link].name);
            if f.sensors.len() < 3 {
                return Err(model_err(
                    file,
                    element,
                    format!(
                        "missing sensors: the foot has {} dany:sensor, at least 3 non-collinear are needed",
                        f.sensors.len()
                    ),
                ));
            }
            let p0 = sensors[f.sensors[0]].point;
            let max_area = f
                .sensors
                .iter()
                .flat_map(|&a| f.sensors.iter().map(move |&b| (a, b)))
                .map(|(a, b)| {
                    (sensors[a].point - p0)
                        .cross(&(sensors[b].point - p0))
                        .norm()
                })
                .fold(0.0, f64::max);
            if max_area < 1e-8 {
                return Err(model_err(
                    file,
                    element,
                    "the foot's sensors are collinear: at least 3 non-collinear are needed",
                ));
            }
        }

        Ok(Self {
            name,
            source: source.to_string(),
            links,
            joints,
            root,
            sensors,
            feet,
        })
    }

    fn read_inertial(file: &str, element: &str, node: roxmltree::Node<'_, '_>) -> Result<Inertial> {
        let inertial = node
            .children()
            .find(|c| c.has_tag_name("inertial"))
            .ok_or_else(|| {
                model_err(
                    file,
                    element,
                    "missing <inertial> (every link needs a mass > 0)",
                )
            })?;
        let (com, rot) = origin_of(file, element, inertial)?;
        let mass_node = inertial
            .children()
            .find(|c| c.has_tag_name("mass"))
            .ok_or_else(|| model_err(file, element, "missing <mass>"))?;
        let mass = required_f64(file, element, mass_node, "value")?;
        if !(mass > 0.0) {
            return Err(model_err(
                file,
                element,
                format!("mass = {mass} kg: accepted (0, inf)"),
            ));
        }
        let inode = inertial
            .children()
            .find(|c| c.has_tag_name("inertia"))
            .ok_or_else(|| model_err(file, element, "missing <inertia>"))?;
        let g = |a: &str| -> Result<f64> { Ok(attr_f64(file, element, inode, a)?.unwrap_or(0.0)) };
        let (ixx, iyy, izz, ixy, ixz, iyz) = (
            g("ixx")?,
            g("iyy")?,
            g("izz")?,
            g("ixy")?,
            g("ixz")?,
            g("iyz")?,
        );
        let local = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
        let inertia = rot.matrix() * local * rot.matrix().transpose();
        // Positive definite (Sylvester's criterion).
        let m1 = inertia[(0, 0)];
        let m2 = inertia[(0, 0)] * inertia[(1, 1)] - inertia[(0, 1)] * inertia[(1, 0)];
        let m3 = inertia.determinant();
        if !(m1 > 0.0 && m2 > 0.0 && m3 > 0.0) {
            return Err(model_err(
                file,
                element,
                "<inertia> must be positive definite",
            ));
        }
        Ok(Inertial { mass, com, inertia })
    }

    /// Sets the mass of link `name` to `mass` \[kg\] (> 0, finite), its inertia scaled with it
    /// (the same shape, a denser or lighter material).
    ///
    /// Errors: an unknown link (named with the known ones), a mass out of range.
    pub fn set_link_mass(&mut self, name: &str, mass: f64) -> Result<()> {
        let i = self.link_index(name)?;
        if !(mass > 0.0 && mass.is_finite()) {
            return Err(Error::Value {
                parameter: format!("link_masses[{name:?}]"),
                value: format!("{mass} kg"),
                accepted: "(0, inf) [kg]".into(),
            });
        }
        let inr = &mut self.links[i].inertial;
        inr.inertia *= mass / inr.mass;
        inr.mass = mass;
        Ok(())
    }

    /// Sets the inertia tensor of link `name` about its centre of mass, in the link
    /// frame's axes \[kg·m²\]: symmetric, positive definite, and physical (each principal
    /// moment at most the sum of the other two, as for any body).
    ///
    /// Errors: an unknown link (named with the known ones), a tensor that is not finite,
    /// symmetric, positive definite or physical.
    pub fn set_link_inertia(&mut self, name: &str, inertia: Matrix3<f64>) -> Result<()> {
        let i = self.link_index(name)?;
        let bad = |why: &str| Error::Value {
            parameter: format!("link_inertias[{name:?}]"),
            value: format!(
                "[{:?}, {:?}, {:?}] kg m^2 (rows)",
                inertia.row(0).iter().collect::<Vec<_>>(),
                inertia.row(1).iter().collect::<Vec<_>>(),
                inertia.row(2).iter().collect::<Vec<_>>()
            ),
            accepted: why.into(),
        };
        if !inertia.iter().all(|v| v.is_finite()) {
            return Err(bad("finite values"));
        }
        let scale = inertia.norm().max(f64::MIN_POSITIVE);
        if (inertia - inertia.transpose()).norm() > 1e-12 * scale {
            return Err(bad("a symmetric tensor (ixy = iyx, ...)"));
        }
        let moments = inertia.symmetric_eigenvalues();
        if moments.iter().any(|&m| !(m > 0.0)) {
            return Err(bad(
                "a positive definite tensor (every principal moment > 0)",
            ));
        }
        let sum = moments.sum();
        if moments.iter().any(|&m| m > sum - m + 1e-12 * scale) {
            return Err(bad(
                "a physical tensor (each principal moment at most the sum of the other two)",
            ));
        }
        self.links[i].inertial.inertia = inertia;
        Ok(())
    }

    /// Sets one parameter of the servo of joint `name`: `key` is `stiffness` \[N·m/rad\],
    /// `damping` \[N·m·s/rad\], `torque_limit` \[N·m\], `speed_limit` \[rad/s\] (each > 0) or
    /// `armature` \[kg·m²\] (≥ 0).
    ///
    /// Errors: an unknown joint or key (named with the known ones), a value out of range.
    pub fn set_servo(&mut self, name: &str, key: &str, value: f64) -> Result<()> {
        let i = self.joint_index(name)?;
        let s = &mut self.joints[i].servo;
        let (slot, min_ok, unit) = match key {
            "stiffness" => (&mut s.stiffness, value > 0.0, "(0, inf) [N m/rad]"),
            "damping" => (&mut s.damping, value > 0.0, "(0, inf) [N m s/rad]"),
            "torque_limit" => (&mut s.torque_limit, value > 0.0, "(0, inf) [N m]"),
            "speed_limit" => (&mut s.speed_limit, value > 0.0, "(0, inf) [rad/s]"),
            "armature" => (&mut s.armature, value >= 0.0, "[0, inf) [kg m^2]"),
            other => {
                return Err(Error::Unknown {
                    kind: "servo parameter",
                    name: other.to_string(),
                    known: "stiffness, damping, torque_limit, speed_limit, armature".into(),
                });
            }
        };
        if !(min_ok && value.is_finite()) {
            return Err(Error::Value {
                parameter: format!("servos[{name:?}][{key:?}]"),
                value: value.to_string(),
                accepted: unit.into(),
            });
        }
        *slot = value;
        Ok(())
    }

    /// Adds a point mass `mass` \[kg\] at `point` \[m\] (link frame) to link `link` (a load, a
    /// battery, a weight on one side): the link's mass, centre of mass and inertia about the
    /// new centre of mass change as the parallel-axis theorem says.
    pub fn add_point_mass(&mut self, link: usize, mass: f64, point: [f64; 3]) -> Result<()> {
        dany_core::error::positive("mass", mass)?;
        for v in point {
            dany_core::error::finite("point", v)?;
        }
        if link >= self.links.len() {
            return Err(dany_core::Error::OutOfRange {
                parameter: "link",
                value: link as f64,
                accepted: dany_core::Interval::closed(0.0, self.links.len() as f64 - 1.0),
            }
            .into());
        }
        let inr = &mut self.links[link].inertial;
        let p = Vector3::from(point);
        let m0 = inr.mass;
        let m = m0 + mass;
        let c = (inr.com * m0 + p * mass) / m;
        let shift =
            |d: Vector3<f64>, mm: f64| (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * mm;
        inr.inertia = inr.inertia + shift(inr.com - c, m0) + shift(p - c, mass);
        inr.mass = m;
        inr.com = c;
        Ok(())
    }

    /// Every link's pose in the world frame at the home pose, the root link's frame at the
    /// origin (forward kinematics through the joint tree) \[m\].
    pub fn home_link_poses(&self) -> Vec<nalgebra::Isometry3<f64>> {
        use nalgebra::{Isometry3, Translation3, UnitQuaternion};
        let mut link_pose = vec![Isometry3::<f64>::identity(); self.links.len()];
        for j in &self.joints {
            let rot = if j.kind == JointKind::Fixed {
                UnitQuaternion::identity()
            } else {
                UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(j.axis), j.home)
            };
            let local = Isometry3::from_parts(
                Translation3::from(j.origin_xyz),
                UnitQuaternion::from_rotation_matrix(&j.origin_rot) * rot,
            );
            link_pose[j.child] = link_pose[j.parent] * local;
        }
        link_pose
    }

    /// Total mass \[kg\].
    pub fn total_mass(&self) -> f64 {
        self.links.iter().map(|l| l.inertial.mass).sum()
    }

    /// Index of the joint called `name` in [`Robot::joints`], or [`Error::Unknown`].
    pub fn joint_index(&self, name: &str) -> Result<usize> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| Error::Unknown {
                kind: "joint",
                name: name.to_string(),
                known: self
                    .joints
                    .iter()
                    .map(|j| j.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// Index of the link called `name` in [`Robot::links`], or [`Error::Unknown`].
    pub fn link_index(&self, name: &str) -> Result<usize> {
        self.links
            .iter()
            .position(|l| l.name == name)
            .ok_or_else(|| Error::Unknown {
                kind: "link",
                name: name.to_string(),
                known: self
                    .links
                    .iter()
                    .map(|l| l.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// The movable joints (revolute or continuous), in [`Robot::joints`] order: the order
    /// of every joint array of the simulator.
    pub fn actuated(&self) -> impl Iterator<Item = &Joint> {
        self.joints.iter().filter(|j| j.kind != JointKind::Fixed)
    }

    /// The leg geometry used by dany-core's kinematics, read from this model: `hip_y` the
    /// left hip's lateral offset in the pelvis frame, `thigh` the hip-pitch-to-knee
    /// distance, `shank` the knee-to-ankle-pitch distance, `ankle_height` the distance from
    /// the ankle point down to the sole (the left foot's sensor contact points) \[m\].
    ///
    /// Needs the Dany walker's joint names (`left_hip_roll`, `left_hip_pitch`, `left_knee`,
    /// `left_ankle_pitch`, `left_ankle_roll`) and sensors on the left foot.
    pub fn leg_geometry(&self) -> Result<LegGeometry> {
        let j = |n: &str| -> Result<&Joint> { Ok(&self.joints[self.joint_index(n)?]) };
        let hip_roll = j("left_hip_roll")?;
        let hip_pitch = j("left_hip_pitch")?;
        let knee = j("left_knee")?;
        let ankle_pitch = j("left_ankle_pitch")?;
        let ankle_roll = j("left_ankle_roll")?;
        let foot = ankle_roll.child;
        let sole = self
            .sensors
            .iter()
            .find(|s| s.link == foot)
            .ok_or_else(|| {
                model_err(
                    &self.source,
                    format!("link \"{}\"", self.links[foot].name),
                    "missing sensors: no sole points for the ankle height",
                )
            })?;
        let hip_y = hip_roll.origin_xyz.y + hip_pitch.origin_xyz.y;
        let thigh = knee.origin_xyz.norm();
        let shank = ankle_pitch.origin_xyz.norm();
        let ankle_height = -(sole.point.z + ankle_roll.origin_xyz.z);
        Ok(LegGeometry {
            hip_y,
            thigh,
            shank,
            ankle_height,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn servo_drive_is_a_spring_inside_the_torque_limit_and_a_constant_torque_outside() {
        let servo = Servo {
            stiffness: 30.0,
            damping: 0.1,
            armature: 0.001,
            torque_limit: 1.5,
            speed_limit: 6.0,
        };
        // 30 · 0.04 − 0.1 · 1 = 1.1 N·m: inside.
        let d = servo.drive(0.04, 0.0, 1.0, -1.0, 1.0);
        assert_eq!((d.stiffness, d.damping, d.saturated), (30.0, 0.1, None));
        assert!(!d.at_limit);
        // 30 · 0.1 = 3 N·m: saturated at +1.5, and at −1.5 the other way.
        let d = servo.drive(0.1, 0.0, 0.0, -1.0, 1.0);
        assert_eq!((d.stiffness, d.damping, d.saturated), (0.0, 0.0, Some(1.5)));
        assert_eq!(servo.drive(-0.1, 0.0, 0.0, -1.0, 1.0).saturated, Some(-1.5));
        // The servo law's torque is the same, clamped.
        assert_eq!(servo.torque(0.1, 0.0, 0.0), 1.5);
        // Limit rows: within LIMIT_MARGIN of a limit or past it; never without limits.
        assert!(
            servo
                .drive(0.0, 1.0 - LIMIT_MARGIN, 0.0, -1.0, 1.0)
                .at_limit
        );
        assert!(servo.drive(0.0, -1.2, 0.0, -1.0, 1.0).at_limit);
        assert!(!servo.drive(0.0, 0.97, 0.0, -1.0, 1.0).at_limit);
        assert!(
            !servo
                .drive(0.0, 1e9, 0.0, f64::NEG_INFINITY, f64::INFINITY)
                .at_limit
        );
    }

    #[test]
    fn default_model_matches_design_figures() {
        let r = Robot::dany_walker().unwrap();
        assert_eq!(r.links.len(), 11);
        assert_eq!(r.actuated().count(), 10);
        for (j, name) in r.actuated().zip(JOINT_NAMES) {
            assert_eq!(j.name, name);
            assert_eq!(j.servo.torque_limit, 1.5);
            assert_eq!(j.servo.speed_limit, 6.0);
        }
        assert!((r.total_mass() - 1.5).abs() < 1e-12);
        assert_eq!(r.links[r.root].name, "pelvis");
        assert_eq!(r.feet.len(), 2);
        assert_eq!(r.sensors.len(), 6);
    }

    #[test]
    fn rpy_is_fixed_axis_zyx() {
        // Roll 90° then yaw 90° (fixed axes): the body y axis goes to world z, then stays.
        let r = rpy_to_rotation([
            core::f64::consts::FRAC_PI_2,
            0.0,
            core::f64::consts::FRAC_PI_2,
        ]);
        let y = r * Vector3::y();
        assert!((y - Vector3::z()).norm() < 1e-12);
        let x = r * Vector3::x();
        assert!((x - Vector3::y()).norm() < 1e-12);
    }
}
