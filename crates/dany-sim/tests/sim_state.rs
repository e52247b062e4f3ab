//! The state API of the 3D simulation: the robot placed by its state moves as first
//! principles say (free fall, momentum), the state reads back what was set, and bad states
//! are refused by name.

use dany_sim::world::{JointModel, RobotState};
use dany_sim::{Floor, HoldPose, SimConfig, Simulation, TiltAxis};

const G: f64 = 9.81;

fn standing() -> Simulation {
    Simulation::dany_walker(SimConfig::default()).unwrap()
}

fn lifted(sim: &Simulation, dz: f64) -> RobotState {
    let mut s = sim.state();
    s.base_position[2] += dz;
    s
}

#[test]
fn the_state_reads_back_what_was_set() {
    let mut sim = standing();
    let mut s = lifted(&sim, 0.1);
    s.base_linear_velocity = [0.3, -0.2, 0.1];
    s.base_angular_velocity = [0.5, -0.4, 0.3];
    s.joint_positions[3] += 0.1;
    s.joint_velocities[2] = 0.7;
    sim.set_state(&s, true).unwrap();
    let back = sim.state();
    let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-5);
    assert!(close(&back.base_position, &s.base_position), "{back:?}");
    assert!(close(&back.base_orientation, &s.base_orientation));
    assert!(
        close(&back.base_linear_velocity, &s.base_linear_velocity),
        "{back:?}"
    );
    assert!(close(&back.base_angular_velocity, &s.base_angular_velocity));
    assert!(close(&back.joint_positions, &s.joint_positions));
    assert!(close(&back.joint_velocities, &s.joint_velocities));
    // Held: the servos' targets are the new joint positions.
    assert!(close(sim.targets(), &s.joint_positions));
    assert!(close(sim.motor_targets(), &s.joint_positions));
}

#[test]
fn a_robot_placed_in_the_air_falls_freely_with_its_momentum() {
    // 0.2 m above the floor, moving at 0.5 m/s forward: for 0.15 s its centre of mass
    // falls by g t^2 / 2 and moves by v t (held joints move no mass overall).
    let mut sim = standing();
    let mut s = lifted(&sim, 0.2);
    s.base_linear_velocity = [0.5, 0.0, 0.0];
    sim.set_state(&s, true).unwrap();
    let c0 = sim.com();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    let t = 0.15;
    sim.run(t, &mut hold, None).unwrap();
    let c1 = sim.com();
    assert!((c1[0] - c0[0] - 0.5 * t).abs() < 1e-3, "{c0:?} -> {c1:?}");
    assert!(
        (c1[2] - c0[2] + 0.5 * G * t * t).abs() < 1e-3,
        "{c0:?} -> {c1:?}"
    );
    assert!(sim.true_sensor_forces().iter().all(|&f| f == 0.0));
}

#[test]
fn the_base_velocity_is_the_frame_origin_s() {
    // Spinning about x at 1 rad/s with the origin at rest: over one step the origin stays
    // (gravity adds g dt in z), while the pelvis's centre of mass 5 cm above it moves at
    // 5 cm/s sideways.
    let mut sim = standing();
    let mut s = lifted(&sim, 0.2);
    s.base_angular_velocity = [1.0, 0.0, 0.0];
    sim.set_state(&s, true).unwrap();
    let p0 = sim.base_pose().0;
    sim.step().unwrap();
    let p1 = sim.base_pose().0;
    let dt = sim.config().dt;
    let vy = (p1[1] - p0[1]) / dt;
    assert!(vy.abs() < 0.005, "origin moved at {vy} m/s sideways");
}

#[test]
fn placed_aligned_with_a_slope_the_robot_stands_on_it() {
    // A 10 degree slope about x: the state of the start (feet flat on it) is also reached
    // by placing the robot of a flat-floor simulation turned and raised by hand.
    let angle = 10f64.to_radians();
    let floor = Floor::Slope {
        axis: TiltAxis::X,
        angle,
    };
    let mut sim = Simulation::dany_walker(SimConfig {
        floor,
        ..SimConfig::default()
    })
    .unwrap();
    let mut s = sim.state();
    s.base_position[2] += 0.002;
    sim.set_state(&s, true).unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    let stats = sim.run(1.5, &mut hold, None).unwrap();
    assert!(!stats.fell);
    let total: f64 = sim.true_sensor_forces().iter().sum();
    assert!(
        (total - 1.5 * G * angle.cos()).abs() < 0.02 * 1.5 * G,
        "{total} N"
    );
}

#[test]
fn bad_states_are_refused_by_name() {
    let mut sim = standing();
    let good = sim.state();
    let mut s = good.clone();
    s.joint_positions.pop();
    let e = sim.set_state(&s, true).unwrap_err().to_string();
    assert!(e.contains("joint_positions"), "{e}");
    let mut s = good.clone();
    s.base_linear_velocity[1] = f64::NAN;
    let e = sim.set_state(&s, true).unwrap_err().to_string();
    assert!(e.contains("base_linear_velocity"), "{e}");
    let mut s = good.clone();
    s.base_orientation = [2.0, 0.0, 0.0, 0.0];
    let e = sim.set_state(&s, true).unwrap_err().to_string();
    assert!(e.contains("base_orientation") && e.contains("unit"), "{e}");
    let mut s = good.clone();
    let knee = sim
        .joint_names()
        .iter()
        .position(|n| *n == "left_knee")
        .unwrap();
    s.joint_positions[knee] = 5.0;
    let e = sim.set_state(&s, true).unwrap_err().to_string();
    assert!(e.contains("left_knee") && e.contains("limits"), "{e}");
    // Nothing was changed by the refused states.
    assert_eq!(sim.state(), good);
    let mut imp = Simulation::dany_walker_with(SimConfig::default(), JointModel::Impulse).unwrap();
    let e = imp.set_state(&imp.state(), true).unwrap_err().to_string();
    assert!(e.contains("multibody"), "{e}");
}
