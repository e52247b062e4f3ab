//! Bindings of the simulator: `dany._dany.Simulation` (conversion only; the physics is
//! dany-sim's).

use dany_core::trajectory::{GaitSample, Phase};
use numpy::{IntoPyArray, PyArray1, PyUntypedArrayMethods};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use dany_sim::model::Robot;
use dany_sim::world::JointModel;
use dany_sim::{
    ControlInput, Controller, Floor, PlanarSimulation, Plane, Push, SensorModel, SimConfig,
    Simulation, TiltAxis,
};

use crate::errors::{DanyError, IntoPy};

fn axis_of(name: &str) -> PyResult<TiltAxis> {
    match name {
        "x" | "X" => Ok(TiltAxis::X),
        "y" | "Y" => Ok(TiltAxis::Y),
        other => Err(DanyError::new_err(format!(
            "floor_axis = {other:?}: accepted \"x\" (frontal plane) or \"y\" (sagittal plane)"
        ))),
    }
}

fn arr<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A Python callable as a controller: called with a dict of the tick's inputs, returns
/// the new targets (array-like of length n_joints, a dict name -> target, or None to keep).
struct PyController {
    callable: Py<PyAny>,
    names: Vec<String>,
    /// The exception the callable raised, re-raised as it is after the run (the run
    /// itself stops with a controller error).
    raised: std::sync::Arc<std::sync::Mutex<Option<PyErr>>>,
}

impl Controller for PyController {
    fn tick(&mut self, input: &ControlInput<'_>, targets: &mut [f64]) -> dany_sim::Result<()> {
        Python::attach(|py| -> PyResult<()> {
            let d = PyDict::new(py);
            d.set_item("time", input.time)?;
            d.set_item("period", input.period)?;
            d.set_item("q", arr(py, input.joint_positions))?;
            d.set_item("qd", arr(py, input.joint_velocities))?;
            d.set_item("targets", arr(py, input.joint_targets))?;
            d.set_item("forces", arr(py, input.sensor_forces))?;
            let cops = PyList::empty(py);
            for c in input.foot_cop {
                match c {
                    Some(c) => cops.append((c[0], c[1]))?,
                    None => cops.append(py.None())?,
                }
            }
            d.set_item("foot_cop", cops)?;
            d.set_item("lateral_total", input.lateral_total)?;
            d.set_item("zmp", input.zmp.map(|z| (z[0], z[1])))?;
            d.set_item("imu_orientation", input.imu.orientation.to_vec())?;
            d.set_item("imu_rpy", (input.imu.roll, input.imu.pitch, input.imu.yaw))?;
            d.set_item("imu_angular_velocity", input.imu.angular_velocity.to_vec())?;
            let out = self.callable.bind(py).call1((d,))?;
            if out.is_none() {
                return Ok(());
            }
            if let Ok(map) = out.cast::<PyDict>() {
                for (k, v) in map.iter() {
                    let name: String = k.extract()?;
                    let i = self.names.iter().position(|n| *n == name).ok_or_else(|| {
                        DanyError::new_err(format!(
                            "unknown joint `{name}`; known: {}",
                            self.names.join(", ")
                        ))
                    })?;
                    targets[i] = v.extract()?;
                }
                return Ok(());
            }
            let v: Vec<f64> = out.extract()?;
            if v.len() != targets.len() {
                return Err(DanyError::new_err(format!(
                    "controller returned {} targets, expected {}",
                    v.len(),
                    targets.len()
                )));
            }
            targets.copy_from_slice(&v);
            Ok(())
        })
        .map_err(|e| {
            let message = e.to_string();
            if let Ok(mut slot) = self.raised.lock() {
                slot.get_or_insert(e);
            }
            dany_sim::Error::Controller {
                time: input.time,
                message,
            }
        })
    }
}

/// The Dany walker simulator (rapier3d); documented in ``dany.sim.Simulation``.
#[pyclass(name = "Simulation", module = "dany._dany", subclass)]
pub struct PySimulation {
    sim: Inner,
}

/// The 3D model or a planar one: every method dispatches to the same-named Rust method.
enum Inner {
    D3(Box<Simulation>),
    D2(Box<PlanarSimulation>),
}

macro_rules! each {
    ($inner:expr, $s:ident => $e:expr) => {
        match $inner {
            Inner::D3($s) => $e,
            Inner::D2($s) => $e,
        }
    };
}

#[pymethods]
impl PySimulation {
    #[new]
    #[pyo3(signature = (model=None, *, dim="3d", dt=1e-3, control_period=0.01, log_period=None, seed=0,
        noise_std=0.0, bias=0.0, cutoff_hz=None, adc_step=0.0, full_scale=f64::INFINITY, dead_sensors=None,
        floor="flat", floor_axis="x", floor_angle=0.0, floor_times=None, floor_angles=None,
        friction=1.0, solver_iterations=1, fall_tilt=1.0, stop_on_fall=true, realtime=false, loads=Vec::new(),
        torque_limits=None, joints="multibody", link_masses=None, servos=None, link_inertias=None))]
    #[pyo3(
        text_signature = "(model=None, *, dim='3d', dt=0.001, control_period=0.01, log_period=None, seed=0, noise_std=0.0, bias=0.0, cutoff_hz=None, adc_step=0.0, full_scale=math.inf, dead_sensors=None, floor='flat', floor_axis='x', floor_angle=0.0, floor_times=None, floor_angles=None, friction=1.0, solver_iterations=1, fall_tilt=1.0, stop_on_fall=True, realtime=False, loads=(), torque_limits=None, joints='multibody', link_masses=None, servos=None, link_inertias=None)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        model: Option<std::path::PathBuf>,
        dim: &str,
        dt: f64,
        control_period: f64,
        log_period: Option<f64>,
        seed: u64,
        noise_std: f64,
        bias: f64,
        cutoff_hz: Option<f64>,
        adc_step: f64,
        full_scale: f64,
        dead_sensors: Option<Bound<'_, PyAny>>,
        floor: &str,
        floor_axis: &str,
        floor_angle: f64,
        floor_times: Option<Vec<f64>>,
        floor_angles: Option<Vec<f64>>,
        friction: f64,
        solver_iterations: usize,
        fall_tilt: f64,
        stop_on_fall: bool,
        realtime: bool,
        loads: Vec<(String, f64, [f64; 3])>,
        torque_limits: Option<Bound<'_, PyDict>>,
        joints: &str,
        link_masses: Option<std::collections::HashMap<String, f64>>,
        servos: Option<std::collections::HashMap<String, std::collections::HashMap<String, f64>>>,
        link_inertias: Option<std::collections::HashMap<String, Vec<f64>>>,
    ) -> PyResult<Self> {
        let plane = match dim {
            "3d" | "3D" => None,
            "sagittal" => Some(Plane::Sagittal),
            "frontal" => Some(Plane::Frontal),
            other => {
                return Err(DanyError::new_err(format!(
                    "dim = {other:?}: accepted \"3d\", \"sagittal\", \"frontal\""
                )));
            }
        };
        let joint_model = match joints {
            "multibody" => JointModel::Multibody,
            "impulse" => JointModel::Impulse,
            other => {
                return Err(DanyError::new_err(format!(
                    "joints = {other:?}: accepted \"multibody\", \"impulse\""
                )));
            }
        };
        if plane.is_some() && joint_model != JointModel::Multibody {
            return Err(DanyError::new_err(format!(
                "joints = {joints:?} with dim = {dim:?}: the planar models accept only \"multibody\""
            )));
        }
        let mut robot = match model {
            None => Robot::dany_walker().py()?,
            Some(p) => Robot::from_file(&p).py()?,
        };
        for (link, mass, point) in loads {
            let i = robot.link_index(&link).py()?;
            robot.add_point_mass(i, mass, point).py()?;
        }
        if let Some(tl) = torque_limits {
            for (k, v) in tl.iter() {
                let name: String = k.extract()?;
                let limit: f64 = v.extract()?;
                let i = robot.joint_index(&name).py()?;
                if !(limit > 0.0 && limit.is_finite()) {
                    return Err(DanyError::new_err(format!(
                        "torque_limits[{name:?}] = {limit} N m: accepted (0, inf)"
                    )));
                }
                robot.joints[i].servo.torque_limit = limit;
            }
        }
        for (link, mass) in link_masses.unwrap_or_default() {
            robot.set_link_mass(&link, mass).py()?;
        }
        // After the masses: an inertia given is the one used.
        for (link, v) in link_inertias.unwrap_or_default() {
            let inertia = match v[..] {
                [ixx, iyy, izz] => dany_core::nalgebra::Matrix3::from_diagonal(
                    &dany_core::nalgebra::Vector3::new(ixx, iyy, izz),
                ),
                [ixx, ixy, ixz, iyy, iyz, izz] => {
                    dany_core::nalgebra::Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
                }
                _ => {
                    return Err(DanyError::new_err(format!(
                        "link_inertias[{link:?}]: {} values; accepted 3 (ixx, iyy, izz) or 6 \
                         (ixx, ixy, ixz, iyy, iyz, izz, the URDF's order) in [kg m^2]",
                        v.len()
                    )));
                }
            };
            robot.set_link_inertia(&link, inertia).py()?;
        }
        for (joint, params) in servos.unwrap_or_default() {
            for (key, value) in params {
                robot.set_servo(&joint, &key, value).py()?;
            }
        }
        let sensor_names: Vec<String> = match plane {
            None => robot.sensors.iter().map(|s| s.name.clone()).collect(),
            Some(p) => dany_sim::planar::PlanarModel::from_robot(&robot, p)
                .py()?
                .sensors
                .iter()
                .map(|s| s.name.clone())
                .collect(),
        };
        // One name or a list of names.
        let dead_sensors: Vec<String> = match &dead_sensors {
            None => Vec::new(),
            Some(v) => match v.extract::<String>() {
                Ok(name) => vec![name],
                Err(_) => v.extract().map_err(|_| {
                    DanyError::new_err(
                        "dead_sensors: expected a sensor name or a list of names (see sensor_names)",
                    )
                })?,
            },
        };
        let mut dead = Vec::with_capacity(dead_sensors.len());
        for name in dead_sensors {
            let i = sensor_names
                .iter()
                .position(|s| *s == name)
                .ok_or_else(|| {
                    DanyError::new_err(format!(
                        "unknown sensor `{name}`; known: {}",
                        sensor_names.join(", ")
                    ))
                })?;
            dead.push(i);
        }
        // Checked even for a flat floor, which ignores it: a typo must not pass silently.
        axis_of(floor_axis)?;
        // Settings of another kind of floor are refused, not ignored.
        if floor != "slope" && floor_angle != 0.0 {
            return Err(DanyError::new_err(format!(
                "floor_angle = {floor_angle} rad is for floor=\"slope\" (floor = {floor:?}; a tilting floor takes floor_times and floor_angles)"
            )));
        }
        if floor != "tilt" && (floor_times.is_some() || floor_angles.is_some()) {
            return Err(DanyError::new_err(format!(
                "floor_times and floor_angles are for floor=\"tilt\" (floor = {floor:?})"
            )));
        }
        let floor = match floor {
            "flat" => Floor::Flat,
            "slope" => Floor::Slope {
                axis: axis_of(floor_axis)?,
                angle: floor_angle,
            },
            "tilt" => Floor::Tilt {
                axis: axis_of(floor_axis)?,
                times: floor_times
                    .ok_or_else(|| DanyError::new_err("floor=\"tilt\" needs floor_times [s]"))?,
                angles: floor_angles
                    .ok_or_else(|| DanyError::new_err("floor=\"tilt\" needs floor_angles [rad]"))?,
            },
            other => {
                return Err(DanyError::new_err(format!(
                    "floor = {other:?}: accepted \"flat\", \"slope\", \"tilt\""
                )));
            }
        };
        let config = SimConfig {
            dt,
            control_period,
            log_period,
            seed,
            sensor: SensorModel {
                noise_std,
                bias,
                cutoff_hz,
                adc_step,
                full_scale,
                dead,
            },
            floor,
            friction,
            solver_iterations,
            fall_tilt,
            stop_on_fall,
            realtime,
            robot: dany_sim::RobotVariation::NONE,
        };
        let sim = match plane {
            None => Inner::D3(Box::new(
                Simulation::with_joint_model(robot, config, joint_model).py()?,
            )),
            Some(p) => Inner::D2(Box::new(PlanarSimulation::new(robot, p, config).py()?)),
        };
        Ok(Self { sim })
    }

    /// The model: "3d", "sagittal" or "frontal".
    #[getter]
    fn dim(&self) -> &'static str {
        match &self.sim {
            Inner::D3(_) => "3d",
            Inner::D2(s) => s.plane().name(),
        }
    }

    /// How the 3D links are joined: "multibody" or "impulse" (None for a planar model).
    #[getter]
    fn joints(&self) -> Option<&'static str> {
        match &self.sim {
            Inner::D3(s) => Some(match s.joint_model() {
                JointModel::Multibody => "multibody",
                JointModel::Impulse => "impulse",
            }),
            Inner::D2(_) => None,
        }
    }

    /// Simulated time [s].
    #[getter]
    fn time(&self) -> f64 {
        each!(&self.sim, s => s.time())
    }

    /// Physics time step [s].
    #[getter]
    fn dt(&self) -> f64 {
        each!(&self.sim, s => s.config()).dt
    }

    /// Controller period [s].
    #[getter]
    fn control_period(&self) -> f64 {
        each!(&self.sim, s => s.config()).control_period
    }

    /// Names of the actuated joints.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        each!(&self.sim, s => s.joint_names().iter().map(|n| n.to_string()).collect())
    }

    /// Names of the force sensors.
    #[getter]
    fn sensor_names(&self) -> Vec<String> {
        each!(&self.sim, s => s.sensor_names().iter().map(|n| n.to_string()).collect())
    }

    /// Names of the feet.
    #[getter]
    fn foot_names(&self) -> Vec<String> {
        let r = self.robot();
        r.feet
            .iter()
            .map(|f| r.links[f.link].name.clone())
            .collect()
    }

    /// Names of the links.
    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.robot().links.iter().map(|l| l.name.clone()).collect()
    }

    /// Total mass [kg].
    #[getter]
    fn total_mass(&self) -> f64 {
        self.robot().total_mass()
    }

    /// The mass properties of a link as the simulation uses them.
    ///
    /// Parameters
    /// ----------
    /// name : str
    ///     The link (see `link_names`).
    ///
    /// Returns
    /// -------
    /// dict
    ///     ``mass`` [kg], ``com`` (3,) the centre of mass in the link frame [m], ``inertia``
    ///     (3, 3) the tensor about the centre of mass in the link frame's axes [kg m^2].
    fn link_inertial<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyDict>> {
        let robot = self.robot();
        let i = robot.link_index(name).py()?;
        let inr = &robot.links[i].inertial;
        let d = PyDict::new(py);
        d.set_item("mass", inr.mass)?;
        d.set_item(
            "com",
            crate::arrays::to_numpy(py, inr.com.as_slice().to_vec(), &[3])?,
        )?;
        // Row-major (nalgebra stores columns; the tensor is symmetric either way).
        let rows: Vec<f64> = (0..3)
            .flat_map(|r| (0..3).map(move |c| (r, c)))
            .map(|(r, c)| inr.inertia[(r, c)])
            .collect();
        d.set_item("inertia", crate::arrays::to_numpy(py, rows, &[3, 3])?)?;
        Ok(d)
    }

    /// hip_y, thigh, shank, ankle_height [m] from the model.
    fn leg_geometry<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let g = self.robot().leg_geometry().py()?;
        let d = PyDict::new(py);
        d.set_item("hip_y", g.hip_y)?;
        d.set_item("thigh", g.thigh)?;
        d.set_item("shank", g.shank)?;
        d.set_item("ankle_height", g.ankle_height)?;
        Ok(d)
    }

    /// Sensor contact points in their foot frames, shape (n, 3) [m].
    fn sensor_points_local<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v: Vec<f64> = match &self.sim {
            Inner::D3(sim) => sim
                .robot()
                .sensors
                .iter()
                .flat_map(|s| [s.point.x, s.point.y, s.point.z])
                .collect(),
            Inner::D2(sim) => {
                let z: Vec<f64> = sim
                    .model()
                    .sensors
                    .iter()
                    .map(|s| sim.robot().sensors[s.merged[0]].point.z)
                    .collect();
                sim.model()
                    .sensors
                    .iter()
                    .zip(z)
                    .flat_map(|(s, z)| [s.foot_point[0], s.foot_point[1], z])
                    .collect()
            }
        };
        let n = v.len() / 3;
        crate::arrays::to_numpy(py, v, &[n, 3])
    }

    /// Joint positions [rad].
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr(py, each!(&self.sim, s => s.joint_positions()))
    }

    /// Joint velocities [rad/s].
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr(py, each!(&self.sim, s => s.joint_velocities()))
    }

    /// Joint targets [rad].
    #[getter]
    fn targets<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr(py, each!(&self.sim, s => s.targets()))
    }

    /// Servo torques [N m].
    #[getter]
    fn torques<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr(py, each!(&self.sim, s => s.joint_torques()))
    }

    /// Sensor readings [N].
    #[getter]
    fn sensor_forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr(py, each!(&self.sim, s => s.sensor_forces()))
    }

    /// True normal contact forces [N].
    #[getter]
    fn true_sensor_forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr(py, each!(&self.sim, s => s.true_sensor_forces()))
    }

    /// True centre of mass [m].
    #[getter]
    fn com(&self) -> [f64; 3] {
        each!(&self.sim, s => s.com())
    }

    /// Combined ZMP (x, y) [m].
    #[getter]
    fn zmp(&self) -> Option<[f64; 2]> {
        each!(&self.sim, s => s.zmp())
    }

    /// Lateral total of [4.10], in [m].
    #[getter]
    fn lateral_total(&self) -> Option<f64> {
        each!(&self.sim, s => s.lateral_total())
    }

    /// ZMP margin inside the support polygon [m].
    #[getter]
    fn support_margin(&self) -> Option<f64> {
        each!(&self.sim, s => s.support_margin())
    }

    /// Whether the robot has fallen.
    #[getter]
    fn fallen(&self) -> bool {
        each!(&self.sim, s => s.fallen())
    }

    /// Base position [m] and quaternion (w, x, y, z).
    #[getter]
    fn base_pose(&self) -> ([f64; 3], [f64; 4]) {
        each!(&self.sim, s => s.base_pose())
    }

    /// Torso IMU reading.
    fn imu<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let i = each!(&self.sim, s => s.imu());
        let d = PyDict::new(py);
        d.set_item("orientation", i.orientation.to_vec())?;
        d.set_item("roll", i.roll)?;
        d.set_item("pitch", i.pitch)?;
        d.set_item("yaw", i.yaw)?;
        d.set_item("angular_velocity", i.angular_velocity.to_vec())?;
        Ok(d)
    }

    /// Sets the servos' position targets.
    ///
    /// Parameters
    /// ----------
    /// targets : array_like or dict of str to float
    ///     All targets in the order of `joint_names`, or some of them by joint name, in
    ///     [rad]; finite.
    fn set_targets(&mut self, targets: &Bound<'_, PyAny>) -> PyResult<()> {
        if let Ok(map) = targets.cast::<PyDict>() {
            for (k, v) in map.iter() {
                let name: String = k.extract()?;
                let value: f64 = v.extract()?;
                each!(&mut self.sim, s => s.set_target(&name, value)).py()?;
            }
            return Ok(());
        }
        let a = crate::arrays::as_f64_array(targets)?;
        if a.ndim() != 1 {
            return Err(DanyError::new_err(format!(
                "targets: expected a 1-D array of joint targets [rad], got shape {:?}",
                a.shape()
            )));
        }
        // Any strides: iterate rather than require a contiguous buffer.
        let v: Vec<f64> = a.as_array().iter().copied().collect();
        each!(&mut self.sim, s => s.set_targets(&v)).py()
    }

    /// Schedules a push: a constant force on a link for a while.
    ///
    /// Parameters
    /// ----------
    /// link : str
    ///     Name of the pushed link (see `link_names`).
    /// force : sequence of float
    ///     The force (x, y, z) in [N], world frame.
    /// duration : float
    ///     How long it acts, in [s], > 0.
    /// start : float, optional
    ///     When it starts, simulated time in [s]; now when omitted.
    /// point : sequence of float
    ///     Point of application (x, y, z) in the link frame in [m]; the link's origin by
    ///     default.
    #[pyo3(signature = (link, force, duration, start=None, point=vec![0.0, 0.0, 0.0]))]
    #[pyo3(text_signature = "($self, link, force, duration, start=None, point=(0.0, 0.0, 0.0))")]
    fn push(
        &mut self,
        link: &str,
        force: Vec<f64>,
        duration: f64,
        start: Option<f64>,
        point: Vec<f64>,
    ) -> PyResult<()> {
        let three = |name: &str, unit: &str, v: &[f64]| -> PyResult<[f64; 3]> {
            <[f64; 3]>::try_from(v).map_err(|_| {
                DanyError::new_err(format!(
                    "{name}: expected (x, y, z) in {unit}, got {} values",
                    v.len()
                ))
            })
        };
        let (force, point) = (
            three("force", "[N]", &force)?,
            three("point", "[m]", &point)?,
        );
        let l = self.robot().link_index(link).py()?;
        let start = start.unwrap_or(each!(&self.sim, s => s.time()));
        let push = Push {
            link: l,
            point,
            force,
            start,
            duration,
        };
        each!(&mut self.sim, s => s.add_push(push)).py()
    }

    /// The walk's gravity feed-forward for a pose of one's own (3D model).
    ///
    /// The pelvis and both sole points go through the leg inverse kinematics (pelvis
    /// upright); the torques that hold that pose are those of gravity on the legs and of
    /// the ground force m (g + a) at the cart-table ZMP, COM - (z_c / g) a (under the COM
    /// when ``com_acceleration`` is zero), all on the standing foot in single support,
    /// shared by the lever rule in double support; each servo's target is the angle plus
    /// ``gain`` x torque / stiffness, so that a position servo of finite stiffness ends at
    /// the angle under that load. This is what ``walk`` does on every tick.
    ///
    /// Parameters
    /// ----------
    /// hip : sequence of float
    ///     Pelvis origin (x, y, z), world frame, in [m].
    /// left_foot : sequence of float
    ///     Left sole point (x, y, z), world frame, in [m].
    /// right_foot : sequence of float
    ///     Right sole point (x, y, z), world frame, in [m].
    /// support : str
    ///     "double" (both feet down, default), "left" or "right" (the standing foot).
    /// com_acceleration : tuple of float
    ///     Horizontal acceleration (x, y) of the centre of mass in [m/s^2] (0: statics).
    /// gain : float
    ///     Feed-forward gain in [0, 2] (0: the inverse kinematics alone, 1: full).
    ///
    /// Returns
    /// -------
    /// dict
    ///     ``targets`` (servo targets [rad]), ``torques`` (holding torques [N m]) and
    ///     ``angles`` (inverse-kinematics angles [rad]), each one value per joint in the
    ///     order of `joint_names` (joints outside the legs keep their current targets).
    #[pyo3(signature = (hip, left_foot, right_foot, *, support="double", com_acceleration=(0.0, 0.0), gain=1.0))]
    #[pyo3(
        text_signature = "($self, hip, left_foot, right_foot, *, support='double', com_acceleration=(0.0, 0.0), gain=1.0)"
    )]
    fn pose_feedforward<'py>(
        &self,
        py: Python<'py>,
        hip: Vec<f64>,
        left_foot: Vec<f64>,
        right_foot: Vec<f64>,
        support: &str,
        com_acceleration: (f64, f64),
        gain: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let Inner::D3(sim) = &self.sim else {
            return Err(DanyError::new_err(
                "pose_feedforward: the feed-forward is the 3D walk's (dim=\"3d\")",
            ));
        };
        let point = |name: &str, v: &[f64]| -> PyResult<dany_core::nalgebra::Vector3<f64>> {
            let a = <[f64; 3]>::try_from(v).map_err(|_| {
                DanyError::new_err(format!(
                    "{name}: expected (x, y, z) in [m], got {} values",
                    v.len()
                ))
            })?;
            Ok(dany_core::nalgebra::Vector3::from(a))
        };
        let phase = match support {
            "double" => Phase::DoubleSupport,
            "left" => Phase::LeftSupport,
            "right" => Phase::RightSupport,
            other => {
                return Err(DanyError::new_err(format!(
                    "support = {other:?}: accepted \"double\", \"left\" or \"right\" (the foot standing)"
                )));
            }
        };
        let sample = GaitSample {
            hip: point("hip", &hip)?,
            left_foot: point("left_foot", &left_foot)?,
            right_foot: point("right_foot", &right_foot)?,
            phase,
            zmp_ref: dany_core::nalgebra::Vector2::zeros(),
            step: None,
        };
        let acc = [com_acceleration.0, com_acceleration.1];
        let f = dany_sim::walk::pose_feedforward(sim, &sample, acc, gain).py()?;
        let d = PyDict::new(py);
        d.set_item("targets", f.targets.into_pyarray(py))?;
        d.set_item("torques", f.torques.into_pyarray(py))?;
        d.set_item("angles", f.angles.into_pyarray(py))?;
        Ok(d)
    }

    /// Advances physics steps without a controller (the targets stay as set).
    ///
    /// Parameters
    /// ----------
    /// n : int
    ///     Number of physics steps of `dt` [s] each, >= 0 (0 does nothing).
    #[pyo3(signature = (n=1))]
    fn step(&mut self, py: Python<'_>, n: i64) -> PyResult<()> {
        let n = crate::errors::count("n", n, 0)?;
        let sim = &mut self.sim;
        py.detach(|| -> dany_sim::Result<()> {
            for _ in 0..n {
                each!(&mut *sim, s => s.step())?;
            }
            Ok(())
        })
        .py()
    }

    /// Runs for `duration` [s] with a controller.
    #[pyo3(signature = (duration, controller=None, progress=None))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        duration: f64,
        controller: Option<Bound<'py, PyAny>>,
        progress: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let names = self.joint_names();
        let raised = std::sync::Arc::new(std::sync::Mutex::new(None));
        let mut boxed: Box<dyn Controller + Send> = match &controller {
            None => Box::new(dany_sim::HoldPose::new(
                each!(&self.sim, s => s.targets()).to_vec(),
            )),
            Some(c) if c.extract::<String>().is_ok_and(|s| s == "hold") => Box::new(
                dany_sim::HoldPose::new(each!(&self.sim, s => s.targets()).to_vec()),
            ),
            Some(c) if c.is_callable() => Box::new(PyController {
                callable: c.clone().unbind(),
                names,
                raised: raised.clone(),
            }),
            Some(_) => {
                return Err(PyTypeError::new_err(
                    "controller must be None, \"hold\" or a callable",
                ));
            }
        };
        let mut progress = PyProgress::new(progress);
        let sim = &mut self.sim;
        let stats = py.detach(|| {
            let mut cb = |f: f64| progress.report(f);
            each!(&mut *sim, s => s.run(duration, boxed.as_mut(), Some(&mut cb)))
        });
        progress.finish()?;
        // The controller's own exception (a KeyboardInterrupt, a bug in it) as it was.
        if let Some(e) = raised.lock().ok().and_then(|mut slot| slot.take()) {
            return Err(e);
        }
        let stats = stats.py()?;
        let d = PyDict::new(py);
        d.set_item("ticks", stats.ticks)?;
        d.set_item("steps", stats.steps)?;
        d.set_item("tick_median", stats.tick_median)?;
        d.set_item("tick_p99", stats.tick_p99)?;
        d.set_item("tick_max", stats.tick_max)?;
        d.set_item("deadline_misses", stats.deadline_misses)?;
        d.set_item("fell", stats.fell)?;
        Ok(d)
    }

    /// The log as a dict of arrays, one row per log period.
    ///
    /// Columns: ``time`` [s]; the base pose ``base_x|y|z`` [m], ``base_qw|qx|qy|qz``; the
    /// IMU ``imu_roll|pitch|yaw`` [rad], ``imu_wx|wy|wz`` [rad/s]; per joint ``q/<joint>``
    /// [rad], ``qd/<joint>`` [rad/s], ``target/<joint>`` [rad], ``torque/<joint>`` [N m];
    /// per sensor the force [N]; each foot's centre of pressure [4.9], the lateral total
    /// [4.10], the combined and the true ZMP, the true COM [m], the support margin [m];
    /// the floor angle ``floor_roll``, ``floor_pitch`` [rad]; per link its origin
    /// ``link/<link>/x|y|z`` [m] and orientation ``link/<link>/qw|qx|qy|qz``. In the planar
    /// models the out-of-plane coordinates are 0, except the link origins, which keep their
    /// home out-of-plane coordinate. Also per sensor ``sensor_x|y|z/<sensor>`` (contact
    /// point, world) [m], and ``wrench_zmp_x|y`` (the ZMP [4.1]-[4.4] of the true contact
    /// forces with friction) [m].
    fn log<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        log_dict(py, each!(&self.sim, s => s.log()))
    }

    /// The robot's physical state.
    ///
    /// Returns
    /// -------
    /// dict of str to ndarray
    ///     ``base_position`` (3,) [m] and ``base_orientation`` (4,) quaternion (w, x, y, z)
    ///     of the base link's frame; ``base_linear_velocity`` (3,) [m/s], the velocity of
    ///     that frame's origin, and ``base_angular_velocity`` (3,) [rad/s], world frame;
    ///     ``joint_positions`` [rad] and ``joint_velocities`` [rad/s] in the order of
    ///     `joint_names`. In a planar model the out-of-plane components are 0.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let st = each!(&self.sim, s => s.state());
        let d = PyDict::new(py);
        d.set_item("base_position", arr(py, &st.base_position))?;
        d.set_item("base_orientation", arr(py, &st.base_orientation))?;
        d.set_item("base_linear_velocity", arr(py, &st.base_linear_velocity))?;
        d.set_item("base_angular_velocity", arr(py, &st.base_angular_velocity))?;
        d.set_item("joint_positions", arr(py, &st.joint_positions))?;
        d.set_item("joint_velocities", arr(py, &st.joint_velocities))?;
        Ok(d)
    }

    /// Places the robot in a state.
    ///
    /// Parameters
    /// ----------
    /// state : dict of str to array_like
    ///     Keys of `state`, values in [m], [m/s], [rad], [rad/s] (missing keys keep their
    ///     current values). The quaternion must be
    ///     of unit norm (within 1e-3), the joint positions within the joints' limits; in a
    ///     planar model the position and velocities must lie in the plane and the rotation
    ///     turn about its normal.
    /// hold : bool
    ///     The servos' targets become the joint positions (otherwise they stay as set).
    ///
    /// Raises
    /// ------
    /// dany.DanyError
    ///     Naming the key (and the joint) and the accepted range; the 3D model with
    ///     ``joints="impulse"`` refuses to have its state set.
    #[pyo3(signature = (state, hold=true))]
    fn set_state(&mut self, state: &Bound<'_, PyDict>, hold: bool) -> PyResult<()> {
        let st = self.state_from(state)?;
        each!(&mut self.sim, s => s.set_state(&st, hold)).py()
    }

    /// Starts over with the same model and settings.
    ///
    /// Time 0, an empty log, no pushes, the sensor filters and noise from the seed, the
    /// robot at home, or in `state` (see `set_state`).
    ///
    /// Parameters
    /// ----------
    /// state : dict of str to array_like, optional
    ///     The start state, as `set_state` takes it (values in [m], [m/s], [rad],
    ///     [rad/s]); the home pose when omitted.
    /// hold : bool
    ///     As in `set_state`.
    #[pyo3(signature = (state=None, hold=true))]
    fn reset(&mut self, state: Option<&Bound<'_, PyDict>>, hold: bool) -> PyResult<()> {
        let fresh = match &self.sim {
            Inner::D3(s) => Inner::D3(Box::new(
                Simulation::with_joint_model(
                    s.robot().clone(),
                    s.config().clone(),
                    s.joint_model(),
                )
                .py()?,
            )),
            Inner::D2(s) => Inner::D2(Box::new(
                PlanarSimulation::new(s.robot().clone(), s.plane(), s.config().clone()).py()?,
            )),
        };
        let old = std::mem::replace(&mut self.sim, fresh);
        if let Some(state) = state
            && let Err(e) = self.set_state(state, hold)
        {
            self.sim = old;
            return Err(e);
        }
        Ok(())
    }

    /// Saves everything that evolves, to go back to with `restore`.
    ///
    /// Returns
    /// -------
    /// Snapshot
    ///     The rapier world with its contacts, the sensor filters and noise generator, the
    ///     servos' targets, pushes and the log (not a Python controller's own state).
    fn snapshot(&self) -> PySnapshot {
        PySnapshot(match &self.sim {
            Inner::D3(s) => SnapshotInner::D3(s.snapshot()),
            Inner::D2(s) => SnapshotInner::D2(s.snapshot()),
        })
    }

    /// Goes back to a snapshot: running on repeats the saved run bit for bit.
    ///
    /// Parameters
    /// ----------
    /// snapshot : Snapshot
    ///     From `snapshot` of a simulation of the same model kind (3D or planar).
    fn restore(&mut self, snapshot: &PySnapshot) -> PyResult<()> {
        match (&mut self.sim, &snapshot.0) {
            (Inner::D3(s), SnapshotInner::D3(snap)) => s.restore(snap),
            (Inner::D2(s), SnapshotInner::D2(snap)) => s.restore(snap),
            _ => {
                return Err(DanyError::new_err(
                    "snapshot: taken from a 3D simulation and restored into a planar one, or the reverse",
                ));
            }
        }
        Ok(())
    }

    /// Each sensor's contact point, world frame, shape (n_sensors, 3) [m].
    #[getter]
    fn sensor_positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        rows3(py, each!(&self.sim, s => s.sensor_positions()))
    }

    /// The floor's force on each sensor over the last step, shape (n_sensors, 3) [N].
    ///
    /// World frame: the normal force (`true_sensor_forces` is its size) plus friction.
    #[getter]
    fn contact_forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        rows3(py, each!(&self.sim, s => s.contact_forces()))
    }

    /// The foot (a name of `foot_names`) of each sensor, in the order of `sensor_names`.
    #[getter]
    fn sensor_feet(&self) -> Vec<String> {
        let feet = self.foot_names();
        each!(&self.sim, s => s.sensor_feet())
            .iter()
            .map(|&k| feet[k].clone())
            .collect()
    }

    /// Each foot's ground-reaction wrench from its sensors' contact forces.
    ///
    /// Returns
    /// -------
    /// dict of str to (ndarray, ndarray)
    ///     Foot name -> (force (3,) [N], moment about the world origin (3,) [N m]), world
    ///     frame.
    fn foot_wrenches<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, name) in self.foot_names().iter().enumerate() {
            let (f, m) = each!(&self.sim, s => s.foot_wrench(k));
            d.set_item(name, (arr(py, &f), arr(py, &m)))?;
        }
        Ok(d)
    }

    /// The ZMP [4.1]-[4.4] on the plane z = 0 of the true contact forces with friction.
    ///
    /// (x, y) [m], or None without load; on a flat floor the true centre of pressure.
    #[getter]
    fn wrench_zmp(&self) -> Option<[f64; 2]> {
        each!(&self.sim, s => s.wrench_zmp())
    }

    /// The pose of a link now.
    ///
    /// Parameters
    /// ----------
    /// name : str
    ///     A name of `link_names`.
    ///
    /// Returns
    /// -------
    /// (list of float, list of float)
    ///     Position (x, y, z) [m] and quaternion (w, x, y, z), world frame.
    fn link_pose(&self, name: &str) -> PyResult<([f64; 3], [f64; 4])> {
        let i = self.robot().link_index(name).py()?;
        let p = each!(&self.sim, s => s.link_pose(i));
        Ok(([p[0], p[1], p[2]], [p[3], p[4], p[5], p[6]]))
    }
}

/// Rows of three as an (n, 3) array.
fn rows3<'py>(py: Python<'py>, rows: &[[f64; 3]]) -> PyResult<Bound<'py, PyAny>> {
    let v: Vec<f64> = rows.iter().flatten().copied().collect();
    crate::arrays::to_numpy(py, v, &[rows.len(), 3])
}

/// A saved state of a `Simulation` (`Simulation.snapshot`, `Simulation.restore`).
///
/// Not built directly: calling ``Snapshot()`` raises TypeError.
#[pyclass(name = "Snapshot", module = "dany._dany", frozen)]
pub struct PySnapshot(SnapshotInner);

#[pymethods]
impl PySnapshot {
    /// Snapshots come from `Simulation.snapshot()`.
    #[new]
    fn new() -> PyResult<Self> {
        Err(PyTypeError::new_err(
            "a Snapshot comes from Simulation.snapshot(), it is not built directly",
        ))
    }
}

enum SnapshotInner {
    D3(dany_sim::world::Snapshot<Simulation>),
    D2(dany_sim::world::Snapshot<PlanarSimulation>),
}

impl PySimulation {
    /// A `RobotState` from a dict; missing keys keep the current values.
    fn state_from(&self, d: &Bound<'_, PyDict>) -> PyResult<dany_sim::world::RobotState> {
        let mut st = each!(&self.sim, s => s.state());
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            let vec = |n: Option<usize>| -> PyResult<Vec<f64>> {
                let a = crate::arrays::as_f64_array(&v)?;
                let v: Vec<f64> = a.as_array().iter().copied().collect();
                if a.ndim() != 1 || n.is_some_and(|n| v.len() != n) {
                    return Err(DanyError::new_err(format!(
                        "state[{key:?}]: expected a 1-D array{}, got shape {:?}",
                        n.map_or(String::new(), |n| format!(" of {n} values")),
                        a.shape()
                    )));
                }
                Ok(v)
            };
            let three = |v: Vec<f64>| [v[0], v[1], v[2]];
            match key.as_str() {
                "base_position" => st.base_position = three(vec(Some(3))?),
                "base_orientation" => {
                    let q = vec(Some(4))?;
                    st.base_orientation = [q[0], q[1], q[2], q[3]];
                }
                "base_linear_velocity" => st.base_linear_velocity = three(vec(Some(3))?),
                "base_angular_velocity" => st.base_angular_velocity = three(vec(Some(3))?),
                "joint_positions" => st.joint_positions = vec(None)?,
                "joint_velocities" => st.joint_velocities = vec(None)?,
                other => {
                    return Err(DanyError::new_err(format!(
                        "state: unknown key {other:?}; accepted base_position, base_orientation, \
                         base_linear_velocity, base_angular_velocity, joint_positions, joint_velocities"
                    )));
                }
            }
        }
        Ok(st)
    }
}

/// A log as a dict of 1-D numpy arrays (column name -> values); shared by the simulator,
/// walking and balance bindings.
pub(crate) fn log_dict<'py>(py: Python<'py>, log: &dany_sim::Log) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, col) in log.names().iter().zip(log.columns()) {
        d.set_item(name, arr(py, col))?;
    }
    Ok(d)
}

/// A Python progress callable driven from a run without the GIL (shared by `run`, `walk`
/// and `walk_sagittal`): [`PyProgress::report`] calls it with the fraction done (0..1)
/// about 100 times; it returning False stops the run; an exception it raises stops the
/// run and is kept, and [`PyProgress::finish`] re-raises it after the run.
pub(crate) struct PyProgress {
    callable: Option<Py<PyAny>>,
    next: f64,
    error: Option<PyErr>,
}

impl PyProgress {
    /// Wraps the optional callable.
    pub(crate) fn new(callable: Option<Bound<'_, PyAny>>) -> Self {
        Self {
            callable: callable.map(Bound::unbind),
            next: 0.0,
            error: None,
        }
    }

    /// Reports `fraction` done (calls the callable at most every 1 %); false stops the run.
    pub(crate) fn report(&mut self, fraction: f64) -> bool {
        if self.error.is_some() {
            return false;
        }
        if fraction + 1e-12 < self.next {
            return true;
        }
        self.next = fraction + 0.01;
        let Some(p) = &self.callable else {
            return true;
        };
        Python::attach(|py| match p.bind(py).call1((fraction,)) {
            Ok(r) => !r.extract::<bool>().is_ok_and(|b| !b),
            Err(e) => {
                self.error = Some(e);
                false
            }
        })
    }

    /// The exception the callable raised, if any.
    pub(crate) fn finish(self) -> PyResult<()> {
        self.error.map_or(Ok(()), Err)
    }
}

impl PySimulation {
    fn robot(&self) -> &Robot {
        each!(&self.sim, s => s.robot())
    }
}

/// The URDF text of a built-in robot model. See ``dany.models``.
#[pyfunction]
#[pyo3(signature = (name="dany_walker"))]
fn model_urdf(name: &str) -> PyResult<&'static str> {
    match name {
        "dany_walker" => Ok(dany_sim::model::DANY_WALKER_URDF),
        other => Err(crate::errors::DanyError::new_err(format!(
            "model `{other}` is unknown; known: dany_walker"
        ))),
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(model_urdf, m)?)?;
    m.add_class::<PySimulation>()?;
    m.add_class::<PySnapshot>()?;
    Ok(())
}
