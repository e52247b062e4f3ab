//! The robot file, `robot.toml`: how the Dany walker is wired.
//!
//! ```toml
//! [bus]                      # the servo bus
//! port = "/dev/ttyUSB0"
//! baud = 1000000             # [bit/s]
//! protocol = "dynamixel2"    # Dynamixel protocol 2.0 (X series)
//! model = "xl330"
//! timeout = 0.005            # [s] per answer
//!
//! [[joint]]                  # one per actuated joint, model order
//! name = "left_hip_roll"
//! id = 1
//! direction = 1              # servo angle = direction * joint angle + offset
//! offset = 0.0               # [rad]
//! # lower, upper [rad]: default the URDF's limits
//!
//! [sensors]                  # the foot-sensor board
//! port = "/dev/ttyACM0"
//! baud = 1000000             # [bit/s]
//! timeout = 0.003            # [s] per frame
//! order = ["left_heel", ...] # the sensor name of each board channel
//! calibration = [{ zero = 100.0, gain = 0.01 }, ...]  # per channel, N = gain*(code-zero)
//! drift_warning = 0.5        # [N] zero drift that is reported
//!
//! [loop]
//! period = 0.01              # [s]
//! on_stop = "release"        # or "hold": the servos' torque after a stop
//! fall_tilt = 0.6            # [rad] torso tilt that stops the run (IMU)
//! zmp_edge = 0.002           # [m] ZMP this close to the support polygon's edge ...
//! edge_ticks = 5             # ... for more ticks in a row than this stops the run (tipping)
//! max_missed = 3             # sensor frames that may go missing in a row
//! ramp = 1.0                 # [s] from the present pose to the home pose before the job
//! ```
//!
//! [`RobotFile::dany_walker`] is the default robot's file ([`RobotFile::to_toml`] writes
//! it); [`RobotFile::from_toml`] reads one and checks it against the model.

use crate::board::{CHANNELS, Calibration};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// `[bus]`: the servo bus.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BusSection {
    /// Serial port path.
    pub port: String,
    /// Baud rate \[bit/s\].
    #[serde(default = "default_baud")]
    pub baud: u32,
    /// Protocol: "dynamixel2".
    #[serde(default = "default_protocol")]
    pub protocol: String,
    /// Servo model: "xl330".
    #[serde(default = "default_model")]
    pub model: String,
    /// Time a servo's answer may take \[s\].
    #[serde(default = "default_bus_timeout")]
    pub timeout: f64,
}

/// `[[joint]]`: one servo.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSection {
    /// The joint's name in the model.
    pub name: String,
    /// The servo's bus id (0..=252).
    pub id: u8,
    /// +1 or −1: servo angle = direction · joint angle + offset.
    #[serde(default = "one")]
    pub direction: i8,
    /// Servo angle at the joint's zero \[rad\].
    #[serde(default)]
    pub offset: f64,
    /// Lower limit \[rad\] (default: the model's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lower: Option<f64>,
    /// Upper limit \[rad\] (default: the model's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub upper: Option<f64>,
}

/// `[sensors]`: the foot-sensor board.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSection {
    /// Serial port path.
    pub port: String,
    /// Baud rate \[bit/s\].
    #[serde(default = "default_baud")]
    pub baud: u32,
    /// Time a frame may take \[s\].
    #[serde(default = "default_sensor_timeout")]
    pub timeout: f64,
    /// The model's sensor name of each board channel.
    pub order: Vec<String>,
    /// Each channel's calibration.
    #[serde(default = "default_calibration")]
    pub calibration: Vec<Calibration>,
    /// A zero drift (unloaded reading) beyond this is reported \[N\].
    #[serde(default = "default_drift")]
    pub drift_warning: f64,
}

/// What the servos do when a run stops.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OnStop {
    /// Torque off (the robot goes limp; put it down first).
    Release,
    /// Torque on at the last goal positions.
    Hold,
}

/// `[loop]`: the control loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoopSection {
    /// Controller period \[s\].
    #[serde(default = "default_period")]
    pub period: f64,
    /// The servos after a stop.
    #[serde(default = "default_on_stop")]
    pub on_stop: OnStop,
    /// Torso tilt (IMU) that stops the run \[rad\].
    #[serde(default = "default_fall_tilt")]
    pub fall_tilt: f64,
    /// A ZMP closer than this to the edge of the support polygon (all sensors of the
    /// loaded feet) counts as tipping \[m\].
    #[serde(default = "default_zmp_edge")]
    pub zmp_edge: f64,
    /// Ticks in a row of tipping that stop the run (balance and hold).
    #[serde(default = "default_edge_ticks")]
    pub edge_ticks: u32,
    /// Sensor frames that may be missing in a row before the run stops.
    #[serde(default = "default_max_missed")]
    pub max_missed: u32,
    /// Time to move from the present pose to the home pose, torque on, before the job
    /// starts \[s\] (0: none).
    #[serde(default = "default_ramp")]
    pub ramp: f64,
}

impl Default for LoopSection {
    fn default() -> Self {
        Self {
            period: default_period(),
            on_stop: default_on_stop(),
            fall_tilt: default_fall_tilt(),
            zmp_edge: default_zmp_edge(),
            edge_ticks: default_edge_ticks(),
            max_missed: default_max_missed(),
            ramp: default_ramp(),
        }
    }
}

fn default_baud() -> u32 {
    1_000_000
}
fn default_protocol() -> String {
    "dynamixel2".into()
}
fn default_model() -> String {
    "xl330".into()
}
fn default_bus_timeout() -> f64 {
    0.005
}
fn default_sensor_timeout() -> f64 {
    0.003
}
fn one() -> i8 {
    1
}
fn default_calibration() -> Vec<Calibration> {
    vec![Calibration::DEFAULT; CHANNELS]
}
fn default_drift() -> f64 {
    0.5
}
fn default_period() -> f64 {
    0.01
}
fn default_on_stop() -> OnStop {
    OnStop::Release
}
fn default_fall_tilt() -> f64 {
    0.6
}
fn default_zmp_edge() -> f64 {
    0.002
}
fn default_edge_ticks() -> u32 {
    5
}
fn default_ramp() -> f64 {
    1.0
}
fn default_max_missed() -> u32 {
    3
}

/// The robot file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotFile {
    /// The servo bus.
    pub bus: BusSection,
    /// The servos, in the model's actuated-joint order.
    pub joint: Vec<JointSection>,
    /// The sensor board.
    pub sensors: SensorSection,
    /// The loop.
    #[serde(default, rename = "loop")]
    pub control: LoopSection,
}

impl RobotFile {
    /// The default robot's file: servo ids 1–10 in the model's joint order, directions +1,
    /// no offsets, the sensor channels in the model's sensor order with the default
    /// calibration, on `bus_port` and `sensor_port`.
    pub fn dany_walker(bus_port: &str, sensor_port: &str) -> Self {
        Self {
            bus: BusSection {
                port: bus_port.into(),
                baud: default_baud(),
                protocol: default_protocol(),
                model: default_model(),
                timeout: default_bus_timeout(),
            },
            joint: dany_sim::JOINT_NAMES
                .iter()
                .enumerate()
                .map(|(i, n)| JointSection {
                    name: n.to_string(),
                    id: i as u8 + 1,
                    direction: 1,
                    offset: 0.0,
                    lower: None,
                    upper: None,
                })
                .collect(),
            sensors: SensorSection {
                port: sensor_port.into(),
                baud: default_baud(),
                timeout: default_sensor_timeout(),
                order: SENSOR_ORDER.iter().map(|s| s.to_string()).collect(),
                calibration: default_calibration(),
                drift_warning: default_drift(),
            },
            control: LoopSection::default(),
        }
    }

    /// Reads a robot file's text; `source` names it in errors.
    pub fn from_toml(text: &str, source: &str) -> Result<Self> {
        let file: Self = toml::from_str(text).map_err(|e| Error::File {
            file: source.to_string(),
            key: e
                .span()
                .map(|s| format!("line {}", text[..s.start].matches('\n').count() + 1))
                .unwrap_or_else(|| "the file".into()),
            message: e.message().to_string(),
        })?;
        file.validate(source)?;
        Ok(file)
    }

    /// The file as TOML.
    pub fn to_toml(&self) -> String {
        let body = toml::to_string(self).unwrap_or_default();
        format!(
            "# A Dany walker robot file (dany robot check|run|sim FILE).\n\
             # Units: [s], [rad], [N]; servo angle = direction * joint angle + offset;\n\
             # sensor force [N] = gain * (code - zero) + quadratic * (code - zero)^2.\n\n{body}"
        )
    }

    /// Checks every value against its range and the default model (joint and sensor
    /// names, each exactly once; distinct ids; the protocol and model supported).
    pub fn validate(&self, source: &str) -> Result<()> {
        let bad = |key: String, message: String| Error::File {
            file: source.to_string(),
            key,
            message,
        };
        if self.bus.protocol != "dynamixel2" {
            return Err(bad(
                "bus.protocol".into(),
                format!(
                    "`{}` is not supported; accepted: dynamixel2",
                    self.bus.protocol
                ),
            ));
        }
        if self.bus.model != "xl330" {
            return Err(bad(
                "bus.model".into(),
                format!("`{}` is not supported; accepted: xl330", self.bus.model),
            ));
        }
        let positive = |key: &str, v: f64, max: f64| {
            if v > 0.0 && v <= max {
                Ok(())
            } else {
                Err(bad(
                    key.into(),
                    format!("{v} is out of range: accepted (0, {max}]"),
                ))
            }
        };
        positive("bus.timeout", self.bus.timeout, 1.0)?;
        positive("sensors.timeout", self.sensors.timeout, 1.0)?;
        positive("loop.period", self.control.period, 1.0)?;
        positive("loop.fall_tilt", self.control.fall_tilt, 1.5)?;
        positive("loop.zmp_edge", self.control.zmp_edge, 0.1)?;
        if !(self.control.ramp >= 0.0 && self.control.ramp <= 60.0) {
            return Err(bad(
                "loop.ramp".into(),
                format!(
                    "{} is out of range: accepted [0, 60] [s]",
                    self.control.ramp
                ),
            ));
        }
        // The simulator's controllers run at a whole number of its 1 ms physics steps.
        let steps = self.control.period / 1e-3;
        if !((steps - steps.round()).abs() < 1e-9 * steps.max(1.0)) {
            return Err(bad(
                "loop.period".into(),
                format!(
                    "{} s is not a whole number of milliseconds: accepted a multiple of 0.001 s",
                    self.control.period
                ),
            ));
        }
        positive("sensors.drift_warning", self.sensors.drift_warning, 1e3)?;
        for (k, b) in [
            ("bus.baud", self.bus.baud),
            ("sensors.baud", self.sensors.baud),
        ] {
            if !(9600..=4_500_000).contains(&b) {
                return Err(bad(
                    k.into(),
                    format!("{b} is out of range: accepted 9600..=4500000 [bit/s]"),
                ));
            }
        }
        if self.joint.len() != dany_sim::JOINT_NAMES.len() {
            return Err(bad(
                "joint".into(),
                format!(
                    "{} joints given: accepted one [[joint]] per actuated joint of the model ({})",
                    self.joint.len(),
                    dany_sim::JOINT_NAMES.join(", ")
                ),
            ));
        }
        for (i, j) in self.joint.iter().enumerate() {
            let key = |f: &str| format!("joint[{i}].{f}");
            if j.name != dany_sim::JOINT_NAMES[i] {
                return Err(bad(
                    key("name"),
                    format!(
                        "`{}`: accepted `{}` (the model's joint order)",
                        j.name,
                        dany_sim::JOINT_NAMES[i]
                    ),
                ));
            }
            if j.id > 252 {
                return Err(bad(
                    key("id"),
                    format!("{} is out of range: accepted 0..=252", j.id),
                ));
            }
            if let Some(o) = self.joint[..i].iter().position(|p| p.id == j.id) {
                return Err(bad(key("id"), format!("{} is also joint[{o}]'s id", j.id)));
            }
            if j.direction != 1 && j.direction != -1 {
                return Err(bad(
                    key("direction"),
                    format!("{}: accepted 1 or -1", j.direction),
                ));
            }
            if !(j.offset.abs() < core::f64::consts::PI) {
                return Err(bad(
                    key("offset"),
                    format!("{} is out of range: accepted (-pi, pi) [rad]", j.offset),
                ));
            }
            for (f, v) in [("lower", j.lower), ("upper", j.upper)] {
                if let Some(v) = v
                    && !(v.abs() <= core::f64::consts::PI)
                {
                    return Err(bad(
                        key(f),
                        format!("{v} is out of range: accepted [-pi, pi] [rad]"),
                    ));
                }
            }
            if let (Some(l), Some(u)) = (j.lower, j.upper)
                && !(l < u)
            {
                return Err(bad(key("lower"), format!("{l} is not below upper = {u}")));
            }
        }
        let s = &self.sensors;
        if s.order.len() != CHANNELS || s.calibration.len() != CHANNELS {
            return Err(bad(
                "sensors".into(),
                format!(
                    "order has {} and calibration {} entries: accepted {CHANNELS} each (one per board channel)",
                    s.order.len(),
                    s.calibration.len()
                ),
            ));
        }
        for (i, n) in s.order.iter().enumerate() {
            if !SENSOR_ORDER.contains(&n.as_str()) {
                return Err(bad(
                    format!("sensors.order[{i}]"),
                    format!(
                        "`{n}` is not a sensor of the model; known: {}",
                        SENSOR_ORDER.join(", ")
                    ),
                ));
            }
            if s.order[..i].contains(n) {
                return Err(bad(
                    format!("sensors.order[{i}]"),
                    format!("`{n}` is listed twice"),
                ));
            }
        }
        for (i, c) in s.calibration.iter().enumerate() {
            if !(c.gain > 0.0 && c.gain.is_finite()) {
                return Err(bad(
                    format!("sensors.calibration[{i}].gain"),
                    format!("{}: accepted > 0 [N/code]", c.gain),
                ));
            }
            if !(c.zero.is_finite() && c.quadratic.is_finite()) {
                return Err(bad(
                    format!("sensors.calibration[{i}]"),
                    "zero and quadratic must be finite".into(),
                ));
            }
        }
        Ok(())
    }

    /// For each model sensor (model order), its board channel.
    pub fn channel_of_sensor(&self) -> [usize; CHANNELS] {
        let mut out = [0; CHANNELS];
        for (m, name) in SENSOR_ORDER.iter().enumerate() {
            out[m] = self
                .sensors
                .order
                .iter()
                .position(|n| n == name)
                .unwrap_or(m);
        }
        out
    }

    /// The servo ids in joint order.
    pub fn ids(&self) -> Vec<u8> {
        self.joint.iter().map(|j| j.id).collect()
    }
}

/// The default model's sensors, in model order.
pub const SENSOR_ORDER: [&str; CHANNELS] = [
    "left_heel",
    "left_toe_out",
    "left_toe_in",
    "right_heel",
    "right_toe_out",
    "right_toe_in",
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_file_round_trips_through_toml() {
        let f = RobotFile::dany_walker("/dev/a", "/dev/b");
        let text = f.to_toml();
        assert_eq!(RobotFile::from_toml(&text, "x").unwrap(), f);
    }

    #[test]
    fn bad_files_name_the_key() {
        let f = RobotFile::dany_walker("/dev/a", "/dev/b");
        let text = f.to_toml();
        let cases = [
            (text.replacen("id = 2", "id = 1", 1), "joint[1].id"),
            (
                text.replacen("direction = 1", "direction = 2", 1),
                "joint[0].direction",
            ),
            (
                text.replacen("period = 0.01", "period = -1.0", 1),
                "loop.period",
            ),
            (
                text.replacen("\"left_heel\"", "\"left_hand\"", 1),
                "sensors.order[0]",
            ),
            (
                text.replacen("protocol = \"dynamixel2\"", "protocol = \"dynamixel1\"", 1),
                "bus.protocol",
            ),
            (text.replacen("[bus]", "[bus]\nspeed = 3", 1), "line"),
            (
                text.replacen("on_stop = \"release\"", "on_stop = \"drop\"", 1),
                "line",
            ),
        ];
        for (t, key) in cases {
            let e = RobotFile::from_toml(&t, "robot.toml")
                .unwrap_err()
                .to_string();
            assert!(
                e.starts_with("robot.toml: ") && e.contains(key),
                "{key}: {e}"
            );
        }
    }

    #[test]
    fn the_model_sensor_order_is_the_simulators() {
        let sim = dany_sim::Simulation::dany_walker(dany_sim::SimConfig::default()).unwrap();
        assert_eq!(sim.sensor_names(), SENSOR_ORDER.to_vec());
        let mut f = RobotFile::dany_walker("a", "b");
        f.sensors.order.swap(0, 5);
        let ch = f.channel_of_sensor();
        assert_eq!((ch[0], ch[5], ch[1]), (5, 0, 1));
    }
}
