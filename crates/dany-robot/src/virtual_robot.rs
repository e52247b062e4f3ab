//! The virtual robot: the 3D simulator on the other end of the wire.
//!
//! [`VirtualRobot::start`] opens two pseudo-terminals and serves, in real time, the servo
//! bus (the servo end of Dynamixel protocol 2.0, [`crate::dxl`], one XL330 per joint with
//! the robot file's id, direction and offset) and the sensor board ([`crate::board`]: each
//! request answered with the simulated sensor readings as ADC codes through the robot
//! file's calibration, and the torso IMU). A host opens the two device paths
//! ([`VirtualRobot::servo_port`], [`VirtualRobot::sensor_port`]) as it would open the
//! robot's.
//!
//! Three threads: physics (one step of `dt` every `dt` of wall-clock time; the simulation
//! starts when the first servo's torque is switched on, so the host's start is the
//! simulation's t = 0), the bus and the board. A servo with its torque off follows its own
//! position (the spring does no work; the damping stays). Before it is served, the robot
//! settles on its feet for [`SETTLE`] with held joints, and that pose starts a fresh
//! simulation at t = 0.

use std::io::{Read, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use serialport::{SerialPort, TTYPort};

use crate::board::{CHANNELS, FLAG_IMU, FLAG_SATURATED, REQUEST, SensorFrame};
use crate::dxl::{Parser, ServoEnd, VirtualServo, xl330};
use crate::error::{Error, Result};
use crate::file::RobotFile;

/// Options of the virtual robot.
#[derive(Debug, Clone, Default)]
pub struct VirtualOptions {
    /// The simulation's settings (floor, sensor model, pushes are added by the caller).
    pub sim: dany_sim::SimConfig,
    /// The board stops answering from this simulated time on \[s\] (unplugged).
    pub unplug_board_at: Option<f64>,
    /// Every n-th sensor frame is sent with one byte flipped (a noisy line).
    pub corrupt_board_every: Option<u32>,
}

/// What the virtual robot did.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VirtualStatus {
    /// Simulated time \[s\] (0 until the first torque-on).
    pub time: f64,
    /// Each servo's torque (joint order).
    pub torque: Vec<bool>,
    /// Whether the simulated robot has fallen.
    pub fallen: bool,
    /// The pelvis frame's position (world) \[m\].
    pub base: [f64; 3],
    /// Instruction packets served.
    pub served: u64,
    /// Instruction packets refused (unknown instruction, bad parameters).
    pub refused: u64,
    /// Broken packets dropped by the servo end.
    pub parse_errors: crate::dxl::ParseErrors,
    /// Sensor frames sent.
    pub frames: u64,
    /// Physics steps that started more than 1 ms late.
    pub late_steps: u64,
    /// A simulation error, if one stopped the physics.
    pub error: Option<String>,
}

/// How long the robot settles on its feet before it is served \[s\].
pub const SETTLE: f64 = 0.3;

struct Shared {
    running: AtomicBool,
    state: Mutex<State>,
}

struct State {
    servos: ServoEnd,
    readings: Vec<f64>,
    imu: dany_sim::Imu,
    status: VirtualStatus,
}

fn lock(m: &Mutex<State>) -> MutexGuard<'_, State> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// The virtual robot (stops when dropped).
pub struct VirtualRobot {
    shared: Arc<Shared>,
    threads: Vec<JoinHandle<()>>,
    servo_path: String,
    sensor_path: String,
}

fn pty() -> Result<(TTYPort, TTYPort, String)> {
    let (mut master, slave) = TTYPort::pair().map_err(|e| Error::port("pty", e))?;
    let name = slave
        .name()
        .ok_or_else(|| Error::port("pty", "the pseudo-terminal has no name"))?;
    master
        .set_timeout(Duration::from_millis(20))
        .map_err(|e| Error::port(&name, e))?;
    Ok((master, slave, name))
}

impl VirtualRobot {
    /// Starts the simulation of the default robot wired as `file` says.
    pub fn start(file: &RobotFile, options: VirtualOptions) -> Result<Self> {
        // The robot stands before the host starts: the pose the simulator settles to in
        // SETTLE with held joints (feet on the floor, the weight on the sensors), placed in
        // a fresh simulation at t = 0 so that the floor's script starts with the host.
        let mut settled = dany_sim::Simulation::dany_walker(options.sim.clone())?;
        for _ in 0..(SETTLE / settled.config().dt).round() as usize {
            settled.step()?;
        }
        let mut sim = dany_sim::Simulation::dany_walker(options.sim.clone())?;
        sim.set_state(&settled.state(), false)?;
        let (bus_master, bus_slave, servo_path) = pty()?;
        let (board_master, board_slave, sensor_path) = pty()?;
        let directions: Vec<f64> = file.joint.iter().map(|j| j.direction as f64).collect();
        let offsets: Vec<f64> = file.joint.iter().map(|j| j.offset).collect();
        let mut servos: Vec<VirtualServo> = file
            .joint
            .iter()
            .map(|j| VirtualServo::xl330(j.id))
            .collect();
        let q = sim.joint_positions().to_vec();
        for (k, s) in servos.iter_mut().enumerate() {
            let t = xl330::ticks_of(directions[k] * q[k] + offsets[k]);
            s.set_present(t, 0);
            s.table[xl330::GOAL_POSITION as usize..xl330::GOAL_POSITION as usize + 4]
                .copy_from_slice(&t.to_le_bytes());
        }
        let n_sensors = sim.sensor_names().len();
        let shared = Arc::new(Shared {
            running: AtomicBool::new(true),
            state: Mutex::new(State {
                servos: ServoEnd {
                    servos,
                    ..Default::default()
                },
                readings: vec![0.0; n_sensors],
                imu: sim.imu(),
                status: VirtualStatus::default(),
            }),
        });
        sim.step()?; // the readings of the home pose
        {
            let mut st = lock(&shared.state);
            st.readings.copy_from_slice(sim.sensor_forces());
        }
        let mut threads = Vec::new();
        // Physics.
        {
            let shared = shared.clone();
            let (dirs, offs) = (directions.clone(), offsets.clone());
            threads.push(std::thread::spawn(move || {
                physics(sim, &shared, &dirs, &offs)
            }));
        }
        // Servo bus.
        {
            let shared = shared.clone();
            threads.push(std::thread::spawn(move || {
                serve_bus(bus_master, bus_slave, &shared)
            }));
        }
        // Sensor board.
        {
            let shared = shared.clone();
            let channel_sensor: Vec<usize> = file
                .sensors
                .order
                .iter()
                .map(|n| {
                    crate::file::SENSOR_ORDER
                        .iter()
                        .position(|m| m == n)
                        .unwrap_or(0)
                })
                .collect();
            let cal = file.sensors.calibration.clone();
            let line = BoardLine {
                unplug_at: options.unplug_board_at,
                corrupt_every: options.corrupt_board_every.filter(|&n| n > 0),
            };
            threads.push(std::thread::spawn(move || {
                serve_board(
                    board_master,
                    board_slave,
                    &shared,
                    &channel_sensor,
                    &cal,
                    line,
                )
            }));
        }
        Ok(Self {
            shared,
            threads,
            servo_path,
            sensor_path,
        })
    }

    /// The servo bus's device path.
    pub fn servo_port(&self) -> &str {
        &self.servo_path
    }

    /// The sensor board's device path.
    pub fn sensor_port(&self) -> &str {
        &self.sensor_path
    }

    /// The current status.
    pub fn status(&self) -> VirtualStatus {
        let st = lock(&self.shared.state);
        let mut s = st.status.clone();
        s.torque = st
            .servos
            .servos
            .iter()
            .map(VirtualServo::torque_enabled)
            .collect();
        s.served = st.servos.served;
        s.refused = st.servos.refused;
        s
    }

    /// Stops the threads and returns the final status.
    pub fn stop(mut self) -> VirtualStatus {
        self.shutdown();
        self.status()
    }

    fn shutdown(&mut self) {
        self.shared.running.store(false, Ordering::SeqCst);
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

impl Drop for VirtualRobot {
    fn drop(&mut self) {
        self.shutdown();
    }
}

fn physics(mut sim: dany_sim::Simulation, shared: &Shared, dirs: &[f64], offs: &[f64]) {
    let dt = sim.config().dt;
    let n = dirs.len();
    let mut targets = sim.targets().to_vec();
    // Wait for the first torque-on.
    while shared.running.load(Ordering::SeqCst) {
        if lock(&shared.state)
            .servos
            .servos
            .iter()
            .any(VirtualServo::torque_enabled)
        {
            break;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    let start = Instant::now();
    let mut k: u64 = 0;
    while shared.running.load(Ordering::SeqCst) {
        let due = start + Duration::from_secs_f64(k as f64 * dt);
        let now = Instant::now();
        if due > now {
            std::thread::sleep(due - now);
        } else if now - due > Duration::from_millis(1) {
            lock(&shared.state).status.late_steps += 1;
        }
        {
            let st = lock(&shared.state);
            let q = sim.joint_positions();
            for (j, s) in st.servos.servos.iter().enumerate().take(n) {
                targets[j] = if s.torque_enabled() {
                    (xl330::angle_of(s.i32_at(xl330::GOAL_POSITION)) - offs[j]) * dirs[j]
                } else {
                    q[j]
                };
            }
        }
        let stepped = sim.set_targets(&targets).and_then(|_| sim.step());
        let mut st = lock(&shared.state);
        if let Err(e) = stepped {
            st.status.error = Some(e.to_string());
            break;
        }
        let (q, qd) = (sim.joint_positions(), sim.joint_velocities());
        for (j, s) in st.servos.servos.iter_mut().enumerate().take(n) {
            let angle = dirs[j] * q[j] + offs[j];
            let vel = (dirs[j] * qd[j] / xl330::VELOCITY_UNIT).round() as i32;
            s.set_present(xl330::ticks_of(angle), vel);
        }
        st.readings.copy_from_slice(sim.sensor_forces());
        st.imu = sim.imu();
        st.status.time = sim.time();
        st.status.fallen = sim.fallen();
        st.status.base = sim.base_pose().0;
        k += 1;
    }
}

fn serve_bus(mut port: TTYPort, _slave: TTYPort, shared: &Shared) {
    let mut parser = Parser::default();
    let mut buf = [0u8; 512];
    let mut out = Vec::with_capacity(1024);
    while shared.running.load(Ordering::SeqCst) {
        match port.read(&mut buf) {
            Ok(n) if n > 0 => parser.push(&buf[..n]),
            Ok(_) => continue,
            Err(e) if e.kind() == std::io::ErrorKind::TimedOut => continue,
            Err(_) => {
                std::thread::sleep(Duration::from_millis(5));
                continue;
            }
        }
        while let Some(p) = parser.next_packet() {
            out.clear();
            lock(&shared.state).servos.handle(&p, &mut out);
            if !out.is_empty() {
                let _ = port.write_all(&out);
            }
        }
        lock(&shared.state).status.parse_errors = parser.errors;
    }
}

/// What goes wrong on the board's line.
#[derive(Clone, Copy)]
struct BoardLine {
    unplug_at: Option<f64>,
    corrupt_every: Option<u32>,
}

fn serve_board(
    mut port: TTYPort,
    _slave: TTYPort,
    shared: &Shared,
    channel_sensor: &[usize],
    cal: &[crate::board::Calibration],
    line: BoardLine,
) {
    let mut sent: u64 = 0;
    let mut pending: Vec<u8> = Vec::with_capacity(64);
    let mut buf = [0u8; 64];
    let mut seq: u16 = 0;
    while shared.running.load(Ordering::SeqCst) {
        match port.read(&mut buf) {
            Ok(n) if n > 0 => pending.extend_from_slice(&buf[..n]),
            Ok(_) => continue,
            Err(e) if e.kind() == std::io::ErrorKind::TimedOut => continue,
            Err(_) => {
                std::thread::sleep(Duration::from_millis(5));
                continue;
            }
        }
        while let Some(i) = pending.windows(REQUEST.len()).position(|w| w == REQUEST) {
            pending.drain(..i + REQUEST.len());
            let frame = {
                let mut st = lock(&shared.state);
                if line.unplug_at.is_some_and(|t| st.status.time >= t) {
                    None
                } else {
                    let mut f = SensorFrame {
                        seq,
                        flags: FLAG_IMU,
                        roll: st.imu.roll as f32,
                        pitch: st.imu.pitch as f32,
                        gyro: st.imu.angular_velocity.map(|g| g as f32),
                        ..Default::default()
                    };
                    for c in 0..CHANNELS {
                        let (code, sat) = cal[c].code(st.readings[channel_sensor[c]]);
                        f.codes[c] = code;
                        if sat {
                            f.flags |= FLAG_SATURATED;
                        }
                    }
                    st.status.frames += 1;
                    Some(f)
                }
            };
            if let Some(f) = frame {
                seq = seq.wrapping_add(1);
                sent += 1;
                let mut bytes = f.encode();
                if line
                    .corrupt_every
                    .is_some_and(|n| sent.is_multiple_of(n as u64))
                {
                    bytes[10] ^= 0x10;
                }
                let _ = port.write_all(&bytes);
            }
        }
        if pending.len() > 256 {
            let keep = pending.len() - REQUEST.len();
            pending.drain(..keep);
        }
    }
}
