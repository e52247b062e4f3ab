//! The host end of the wire: the servo bus through `rustypot` (Dynamixel protocol 2.0)
//! and the sensor board through `serialport`.

use std::io::{Read, Write};
use std::time::{Duration, Instant};

use rustypot::DynamixelProtocolHandler;
use serialport::SerialPort;

use crate::board::{FrameParser, REQUEST, SensorFrame};
use crate::dxl::xl330;
use crate::error::{Error, Result};
use crate::file::RobotFile;

/// Opens a serial port, naming it in the error.
fn open(path: &str, baud: u32, timeout: f64) -> Result<Box<dyn SerialPort>> {
    serialport::new(path, baud)
        .timeout(Duration::from_secs_f64(timeout))
        .open()
        .map_err(|e| Error::port(path, e))
}

/// What a servo reports about itself ([`ServoBus::info`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ServoInfo {
    /// Bus id.
    pub id: u8,
    /// The joint it drives.
    pub joint: String,
    /// Model number (1200: XL330-M288).
    pub model: u16,
    /// Joint angle \[rad\] (from the present position, direction and offset).
    pub position: f64,
    /// Temperature \[°C\].
    pub temperature: f64,
    /// Input voltage \[V\].
    pub voltage: f64,
}

/// The servo bus.
pub struct ServoBus {
    port: Box<dyn SerialPort>,
    path: String,
    dph: DynamixelProtocolHandler,
    ids: Vec<u8>,
    joints: Vec<String>,
    directions: Vec<f64>,
    offsets: Vec<f64>,
    goal: Vec<Vec<u8>>,
}

impl ServoBus {
    /// Opens the bus of `file`.
    pub fn open(file: &RobotFile) -> Result<Self> {
        let b = &file.bus;
        Ok(Self {
            port: open(&b.port, b.baud, b.timeout)?,
            path: b.port.clone(),
            dph: DynamixelProtocolHandler::v2(),
            ids: file.ids(),
            joints: file.joint.iter().map(|j| j.name.clone()).collect(),
            directions: file.joint.iter().map(|j| j.direction as f64).collect(),
            offsets: file.joint.iter().map(|j| j.offset).collect(),
            goal: vec![vec![0; 4]; file.joint.len()],
        })
    }

    /// The servo ids, joint order.
    pub fn ids(&self) -> &[u8] {
        &self.ids
    }

    fn bus_err(&self, e: impl core::fmt::Display) -> Error {
        Error::port(&self.path, e)
    }

    fn servo_err(&self, k: usize, e: impl core::fmt::Display) -> Error {
        Error::Servo {
            id: self.ids[k],
            joint: self.joints[k].clone(),
            message: e.to_string(),
        }
    }

    /// Whether servo `k` (joint order) answers a ping.
    pub fn ping(&mut self, k: usize) -> bool {
        matches!(self.dph.ping(self.port.as_mut(), self.ids[k]), Ok(true))
    }

    /// Reads what servo `k` reports about itself.
    pub fn info(&mut self, k: usize) -> Result<ServoInfo> {
        let id = self.ids[k];
        let mut read = |addr: u16, len: u8| {
            self.dph
                .read(self.port.as_mut(), id, addr as u8, len)
                .map_err(|e| e.to_string())
        };
        let r = (|| -> core::result::Result<ServoInfo, String> {
            let m = read(xl330::MODEL_NUMBER, 2)?;
            let p = read(xl330::PRESENT_POSITION, 4)?;
            let v = read(xl330::PRESENT_INPUT_VOLTAGE, 2)?;
            let t = read(xl330::PRESENT_TEMPERATURE, 1)?;
            let ticks = i32::from_le_bytes(
                p.get(..4)
                    .and_then(|s| s.try_into().ok())
                    .ok_or("short answer")?,
            );
            Ok(ServoInfo {
                id,
                joint: String::new(),
                model: u16::from_le_bytes([m[0], m[1]]),
                position: xl330::angle_of(ticks),
                temperature: t[0] as f64,
                voltage: u16::from_le_bytes([v[0], v[1]]) as f64 * 0.1,
            })
        })();
        match r {
            Ok(mut info) => {
                info.joint = self.joints[k].clone();
                info.position = (info.position - self.offsets[k]) * self.directions[k];
                Ok(info)
            }
            Err(e) => Err(self.servo_err(k, e)),
        }
    }

    /// Switches every servo's torque on or off (one sync write).
    pub fn set_torque(&mut self, on: bool) -> Result<()> {
        let data: Vec<Vec<u8>> = self.ids.iter().map(|_| vec![on as u8]).collect();
        self.dph
            .sync_write(
                self.port.as_mut(),
                &self.ids,
                xl330::TORQUE_ENABLE as u8,
                &data,
            )
            .map_err(|e| self.bus_err(e))
    }

    /// Every servo's torque enable, read back (one sync read).
    pub fn torque_states(&mut self) -> Result<Vec<bool>> {
        let answers = self
            .dph
            .sync_read(self.port.as_mut(), &self.ids, xl330::TORQUE_ENABLE as u8, 1)
            .map_err(|e| self.bus_err(e))?;
        Ok(answers
            .iter()
            .map(|a| a.first().is_some_and(|&b| b != 0))
            .collect())
    }

    /// Switches the torque off and reads it back: true when every servo says it is off.
    pub fn release(&mut self) -> bool {
        self.set_torque(false).is_ok()
            && self
                .torque_states()
                .is_ok_and(|t| t.len() == self.ids.len() && t.iter().all(|on| !on))
    }

    /// Reads every servo's joint angle \[rad\] and velocity \[rad/s\] (one sync read of
    /// present velocity and position).
    pub fn read_state(&mut self, positions: &mut [f64], velocities: &mut [f64]) -> Result<()> {
        let answers = self
            .dph
            .sync_read(
                self.port.as_mut(),
                &self.ids,
                xl330::PRESENT_VELOCITY as u8,
                8,
            )
            .map_err(|e| self.bus_err(e))?;
        for (k, a) in answers.iter().enumerate().take(positions.len()) {
            if a.len() != 8 {
                return Err(self.bus_err(format!(
                    "servo {} answered {} bytes, 8 expected",
                    self.ids[k],
                    a.len()
                )));
            }
            let v = i32::from_le_bytes([a[0], a[1], a[2], a[3]]);
            let p = i32::from_le_bytes([a[4], a[5], a[6], a[7]]);
            let d = self.directions[k];
            positions[k] = (xl330::angle_of(p) - self.offsets[k]) * d;
            velocities[k] = v as f64 * xl330::VELOCITY_UNIT * d;
        }
        Ok(())
    }

    /// Reads every servo's joint angle \[rad\] (velocities dropped).
    pub fn read_positions(&mut self) -> Result<Vec<f64>> {
        let n = self.ids.len();
        let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
        self.read_state(&mut q, &mut qd)?;
        Ok(q)
    }

    /// Writes every servo's goal from joint angles \[rad\] (one sync write).
    pub fn write_goals(&mut self, angles: &[f64]) -> Result<()> {
        for (k, &a) in angles.iter().enumerate().take(self.goal.len()) {
            let t = xl330::ticks_of(self.directions[k] * a + self.offsets[k]);
            self.goal[k].copy_from_slice(&t.to_le_bytes());
        }
        self.dph
            .sync_write(
                self.port.as_mut(),
                &self.ids,
                xl330::GOAL_POSITION as u8,
                &self.goal,
            )
            .map_err(|e| self.bus_err(e))
    }

    /// Bytes on the wire per control tick for `n` servos: the sync write of the goals,
    /// the sync read of velocity and position, and the `n` status packets.
    pub fn bytes_per_tick(n: usize) -> usize {
        let sync_write = 7 + 1 + 4 + n * 5 + 2;
        let sync_read = 7 + 1 + 4 + n + 2;
        let status = n * (7 + 1 + 1 + 8 + 2);
        sync_write + sync_read + status
    }
}

/// The sensor board.
pub struct SensorBoard {
    port: Box<dyn SerialPort>,
    path: String,
    parser: FrameParser,
    timeout: Duration,
    /// Requests that got no valid frame in time.
    pub timeouts: u64,
}

impl SensorBoard {
    /// Opens the board of `file`.
    pub fn open(file: &RobotFile) -> Result<Self> {
        let s = &file.sensors;
        Ok(Self {
            // Short reads: the poll loop keeps its own deadline.
            port: open(&s.port, s.baud, 0.0005)?,
            path: s.port.clone(),
            parser: FrameParser::default(),
            timeout: Duration::from_secs_f64(s.timeout),
            timeouts: 0,
        })
    }

    /// Frames rejected so far.
    pub fn errors(&self) -> crate::board::FrameErrors {
        self.parser.errors
    }

    /// Requests one frame and waits for it up to the file's timeout: `Ok(None)` when
    /// none came (counted in [`Self::timeouts`]), an error if the port fails.
    /// Allocates nothing.
    pub fn poll(&mut self) -> Result<Option<SensorFrame>> {
        let _ = self.port.clear(serialport::ClearBuffer::Input);
        self.parser.clear();
        self.port
            .write_all(&REQUEST)
            .map_err(|e| Error::port(&self.path, e))?;
        let deadline = Instant::now() + self.timeout;
        let mut buf = [0u8; 64];
        loop {
            if let Some(f) = self.parser.next_frame() {
                return Ok(Some(f));
            }
            if Instant::now() >= deadline {
                self.timeouts += 1;
                return Ok(None);
            }
            let room = self.parser.room().min(buf.len());
            match self.port.read(&mut buf[..room]) {
                Ok(n) => self.parser.push(&buf[..n]),
                Err(e) if e.kind() == std::io::ErrorKind::TimedOut => {}
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => return Err(Error::port(&self.path, e)),
            }
        }
    }
}

/// One servo's line of [`check`].
#[derive(Debug, Clone, PartialEq)]
pub struct ServoCheck {
    /// Bus id.
    pub id: u8,
    /// Joint.
    pub joint: String,
    /// What it reported, or why not.
    pub info: core::result::Result<ServoInfo, String>,
}

/// What [`check`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    /// Every servo of the file, joint order.
    pub servos: Vec<ServoCheck>,
    /// The sensor board's frame (forces in model order \[N\] with its frame), or why not.
    pub sensors: core::result::Result<(Vec<f64>, SensorFrame), String>,
}

impl CheckReport {
    /// Whether everything answered.
    pub fn ok(&self) -> bool {
        self.servos.iter().all(|s| s.info.is_ok()) && self.sensors.is_ok()
    }
}

/// Pings every servo of `file` and reads what it reports (model, position, temperature,
/// voltage), and reads one frame of the sensor board; whatever does not answer is named
/// in the report, not an error. Errors: a port that does not open.
pub fn check(file: &RobotFile) -> Result<CheckReport> {
    let mut bus = ServoBus::open(file)?;
    let servos = (0..file.joint.len())
        .map(|k| ServoCheck {
            id: file.joint[k].id,
            joint: file.joint[k].name.clone(),
            info: if bus.ping(k) {
                bus.info(k).map_err(|e| e.to_string())
            } else {
                Err("does not answer its ping".into())
            },
        })
        .collect();
    let sensors = match SensorBoard::open(file) {
        Ok(mut board) => match board.poll() {
            Ok(Some(f)) => {
                let ch = file.channel_of_sensor();
                let forces = (0..crate::board::CHANNELS)
                    .map(|m| file.sensors.calibration[ch[m]].force(f.codes[ch[m]]))
                    .collect();
                Ok((forces, f))
            }
            Ok(None) => Err("the sensor board does not answer".into()),
            Err(e) => Err(e.to_string()),
        },
        Err(e) => Err(e.to_string()),
    };
    Ok(CheckReport { servos, sensors })
}
