//! End to end on pseudo-terminals: the host loop (rustypot on the bus) against the virtual
//! robot (the simulator behind the servo end of the protocol and the sensor board).

use dany_robot::RobotFile;
use dany_robot::bus::{SensorBoard, ServoBus};
use dany_robot::hardware::{Job, RunOptions, StopReason, replay, run};
use dany_robot::virtual_robot::{VirtualOptions, VirtualRobot};
use dany_sim::config::Config;

/// One virtual robot at a time: each runs a real-time physics thread, and several at once
/// on a small machine (in a debug build) would fall behind real time.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn start(options: VirtualOptions) -> (VirtualRobot, RobotFile, std::sync::MutexGuard<'static, ()>) {
    let guard = ONE_AT_A_TIME.lock().unwrap_or_else(|p| p.into_inner());
    let mut file = RobotFile::dany_walker("", "");
    // A mirrored servo and an offset one: the wire carries servo angles, the loop joint angles.
    file.joint[5].direction = -1;
    file.joint[2].offset = 0.3;
    // Generous answer times: a debug build shares the machine with the simulator's threads.
    file.bus.timeout = 0.05;
    file.sensors.timeout = 0.01;
    let v = VirtualRobot::start(&file, options).unwrap();
    file.bus.port = v.servo_port().into();
    file.sensors.port = v.sensor_port().into();
    (v, file, guard)
}

#[test]
fn rustypot_finds_every_servo_and_reads_the_home_pose() {
    let (v, file, _g) = start(VirtualOptions::default());
    let mut bus = ServoBus::open(&file).unwrap();
    let sim = dany_sim::Simulation::dany_walker(dany_sim::SimConfig::default()).unwrap();
    let (mut q, mut qd) = (vec![0.0; 10], vec![0.0; 10]);
    bus.read_state(&mut q, &mut qd).unwrap();
    for k in 0..10 {
        assert!(bus.ping(k), "servo {k}");
        let info = bus.info(k).unwrap();
        assert_eq!(info.model, 1200);
        assert!((info.voltage - 7.4).abs() < 1e-9 && info.temperature == 30.0);
        // The settled pose: within 5 mrad of the home pose (the servos sag under the weight).
        assert!(
            (q[k] - sim.targets()[k]).abs() < 5e-3,
            "{k}: {} vs {}",
            q[k],
            sim.joint_positions()[k]
        );
        assert!((info.position - q[k]).abs() < 1e-12);
    }
    let mut board = SensorBoard::open(&file).unwrap();
    let f = board.poll().unwrap().expect("a frame");
    assert!(f.has_imu());
    let status = v.stop();
    assert!(status.served >= 21, "{status:?}");
    assert_eq!(status.parse_errors, Default::default());
    assert!(status.torque.iter().all(|t| !t));
}

#[test]
fn a_balance_run_on_the_wire_stands_logs_every_tick_and_replays_exactly() {
    let (v, file, _g) = start(VirtualOptions::default());
    let options = RunOptions {
        job: Job::Balance,
        duration: Some(1.5),
        config: Config::default(),
    };
    let mut calls = 0;
    let r = run(&file, &options, &mut |_| {
        calls += 1;
        true
    })
    .unwrap();
    let status = v.stop();
    assert_eq!(r.reason, StopReason::Done, "{r:?}");
    assert_eq!(r.ticks, 150);
    assert_eq!(calls, 15);
    assert!(r.torque_released && status.torque.iter().all(|t| !t));
    assert!(!status.fallen && status.time > 1.4, "{status:?}");
    assert_eq!(r.log.rows(), 150);
    assert!(r.missed_frames + r.missed_reads <= 2, "{r:?}");
    // Standing: the sensors carry the weight.
    let total: f64 = dany_robot::file::SENSOR_ORDER
        .iter()
        .map(|s| r.log.column(&format!("force/{s}")).unwrap()[149])
        .sum();
    let sim = dany_sim::Simulation::dany_walker(dany_sim::SimConfig::default()).unwrap();
    let weight = sim.robot().total_mass() * 9.81;
    assert!(
        (total - weight).abs() < 0.02 * weight,
        "{total} vs {weight}"
    );
    // Replay: the same targets, bit for bit.
    let replayed = replay(&r.log, Job::Balance, &options.config, &file).unwrap();
    for (k, j) in dany_sim::JOINT_NAMES.iter().enumerate() {
        assert_eq!(
            replayed[k],
            r.log.column(&format!("target/{j}")).unwrap(),
            "{j}"
        );
    }
}

#[test]
fn an_unplugged_sensor_board_stops_the_run_safely() {
    let (v, file, _g) = start(VirtualOptions {
        unplug_board_at: Some(0.5),
        ..Default::default()
    });
    let options = RunOptions {
        job: Job::Hold,
        duration: Some(3.0),
        config: Config::default(),
    };
    let r = run(&file, &options, &mut |_| true).unwrap();
    let status = v.stop();
    assert_eq!(r.reason, StopReason::SensorsSilent { missed: 4 }, "{r:?}");
    assert!(r.ticks < 80, "{}", r.ticks);
    assert!(r.torque_released && status.torque.iter().all(|t| !t));
    assert!(r.reason.to_string().contains("did not answer for 4 ticks"));
}

#[test]
fn a_missing_servo_is_named_before_the_first_tick() {
    let (v, mut file, _g) = start(VirtualOptions::default());
    file.joint[3].id = 42;
    let options = RunOptions {
        job: Job::Hold,
        duration: Some(1.0),
        config: Config::default(),
    };
    let e = run(&file, &options, &mut |_| true).unwrap_err().to_string();
    assert!(
        e.contains("servo 42 (left_ankle_pitch)") && e.contains("ping"),
        "{e}"
    );
    drop(v);
}

#[test]
fn check_names_what_does_not_answer() {
    let (v, mut file, _g) = start(VirtualOptions::default());
    let r = dany_robot::bus::check(&file).unwrap();
    assert!(r.ok(), "{r:?}");
    file.joint[7].id = 77;
    let r = dany_robot::bus::check(&file).unwrap();
    assert!(!r.ok());
    assert_eq!(r.servos[7].info, Err("does not answer its ping".into()));
    let (forces, _) = r.sensors.unwrap();
    assert!(forces.iter().sum::<f64>() > 10.0, "{forces:?}");
    drop(v);
}
