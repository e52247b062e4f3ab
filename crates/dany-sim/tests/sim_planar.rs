//! The planar models: they stay in their plane, standing carries m·g with the centre of
//! pressure under the centre of mass, and they agree with the 3D model in the quasi-static
//! case (centre of pressure, load share between heel and toe or left and right, servo
//! torques).

mod gyro;

use dany_sim::model::Robot;
use dany_sim::{Floor, HoldPose, PlanarSimulation, Plane, SimConfig, Simulation, TiltAxis};

const G: f64 = 9.81;

fn tail_mean(log: &dany_sim::Log, name: &str, window: usize) -> f64 {
    let c = log
        .column(name)
        .unwrap_or_else(|| panic!("no column {name}"));
    let s = &c[c.len() - window..];
    s.iter().sum::<f64>() / s.len() as f64
}

fn settle_2d(robot: Robot, plane: Plane, seconds: f64) -> PlanarSimulation {
    let mut sim = PlanarSimulation::new(robot, plane, SimConfig::default()).unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    let stats = sim.run(seconds, &mut hold, None).unwrap();
    assert!(!stats.fell, "the planar robot fell while standing");
    sim
}

fn settle_3d(robot: Robot, seconds: f64) -> Simulation {
    let mut sim = Simulation::new(robot, SimConfig::default()).unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    assert!(!sim.run(seconds, &mut hold, None).unwrap().fell);
    sim
}

fn sum_forces(log: &dany_sim::Log, names: &[String], filter: &str) -> f64 {
    names
        .iter()
        .filter(|n| n.contains(filter))
        .map(|n| tail_mean(log, &format!("force/{n}"), 20))
        .sum()
}

#[test]
fn both_planes_stand_carrying_m_g_with_the_cop_under_the_com() {
    for plane in [Plane::Sagittal, Plane::Frontal] {
        let robot = Robot::dany_walker().unwrap();
        let mg = robot.total_mass() * G;
        let sim = settle_2d(robot, plane, 1.5);
        let log = sim.log();
        let names: Vec<String> = sim.sensor_names().iter().map(|s| s.to_string()).collect();
        let total = sum_forces(log, &names, "");
        assert!(
            (total - mg).abs() < 0.01 * mg,
            "{plane:?}: {total} N vs m g {mg} N"
        );
        let (z, c) = match plane {
            Plane::Sagittal => ("zmp_x", "com_x"),
            Plane::Frontal => ("zmp_y", "com_y"),
        };
        let d = tail_mean(log, z, 20) - tail_mean(log, c, 20);
        assert!(d.abs() < 0.002, "{plane:?}: CoP - COM = {d} m");
        assert!(sim.support_margin().unwrap() > 0.01);
    }
}

#[test]
fn they_stay_in_their_plane() {
    for (plane, out) in [(Plane::Sagittal, "base_y"), (Plane::Frontal, "base_x")] {
        let sim = settle_2d(Robot::dany_walker().unwrap(), plane, 0.5);
        let log = sim.log();
        assert!(log.column(out).unwrap().iter().all(|&v| v == 0.0));
        let cz = log.column("com_z").unwrap();
        assert!(cz.iter().all(|v| v.is_finite()), "{:?}", &cz[..3]);
        // The torso only turns about the plane's normal: the quaternion's other parts are 0.
        let (qa, qb) = match plane {
            Plane::Sagittal => ("base_qx", "base_qz"),
            Plane::Frontal => ("base_qy", "base_qz"),
        };
        for name in [qa, qb] {
            assert!(
                log.column(name).unwrap().iter().all(|&v| v == 0.0),
                "{name}"
            );
        }
        for p in sim.sensor_positions() {
            let o = if plane == Plane::Sagittal { p[1] } else { p[0] };
            assert_eq!(o, 0.0);
        }
    }
}

#[test]
fn sagittal_agrees_with_3d_on_cop_heel_share_and_knee_torque() {
    let s2 = settle_2d(Robot::dany_walker().unwrap(), Plane::Sagittal, 1.5);
    let s3 = settle_3d(Robot::dany_walker().unwrap(), 1.5);
    let n2: Vec<String> = s2.sensor_names().iter().map(|s| s.to_string()).collect();
    let n3: Vec<String> = s3.sensor_names().iter().map(|s| s.to_string()).collect();
    let (l2, l3) = (s2.log(), s3.log());
    // CoP relative to the feet: both put the foot's ankle at the same x at home.
    let cop2 = tail_mean(l2, "zmp_x", 20) - tail_mean(l2, "com_x", 20);
    let cop3 = tail_mean(l3, "zmp_x", 20) - tail_mean(l3, "com_x", 20);
    assert!((cop2 - cop3).abs() < 0.002, "2D {cop2} 3D {cop3}");
    let com2 = tail_mean(l2, "com_x", 20) - tail_mean(l2, "sensor_x/left_heel", 20);
    let com3 = tail_mean(l3, "com_x", 20) - tail_mean(l3, "sensor_x/left_heel", 20);
    assert!(
        (com2 - com3).abs() < 0.002,
        "COM ahead of the heel: 2D {com2} 3D {com3}"
    );
    // Heel share: statics of a beam on two supports (heel, toe) in both models.
    let heel2 = sum_forces(l2, &n2, "heel") / sum_forces(l2, &n2, "");
    let heel3 = sum_forces(l3, &n3, "heel") / sum_forces(l3, &n3, "");
    assert!(
        (heel2 - heel3).abs() < 0.03,
        "heel share 2D {heel2} 3D {heel3}"
    );
    let lever = (0.055 - (com3 + (-0.035))) / 0.09;
    assert!(
        (heel3 - lever).abs() < 0.03,
        "3D heel share {heel3} vs lever rule {lever}"
    );
    // Same servo torques holding the pose (the sign of each joint's coordinate is kept).
    for name in ["left_knee", "left_hip_pitch", "left_ankle_pitch"] {
        let t2 = tail_mean(l2, &format!("torque/{name}"), 20);
        let t3 = tail_mean(l3, &format!("torque/{name}"), 20);
        assert!(
            (t2 - t3).abs() < 0.1 * t3.abs() + 0.01,
            "{name}: 2D {t2} N m, 3D {t3} N m"
        );
    }
}

#[test]
fn frontal_agrees_with_3d_on_a_side_load() {
    let loaded = || {
        let mut r = Robot::dany_walker().unwrap();
        let pelvis = r.link_index("pelvis").unwrap();
        r.add_point_mass(pelvis, 0.2, [0.0, 0.04, 0.05]).unwrap();
        r
    };
    let s2 = settle_2d(loaded(), Plane::Frontal, 1.5);
    let s3 = settle_3d(loaded(), 1.5);
    let n2: Vec<String> = s2.sensor_names().iter().map(|s| s.to_string()).collect();
    let n3: Vec<String> = s3.sensor_names().iter().map(|s| s.to_string()).collect();
    let (l2, l3) = (s2.log(), s3.log());
    let (z2, z3) = (tail_mean(l2, "zmp_y", 20), tail_mean(l3, "zmp_y", 20));
    assert!((z2 - z3).abs() < 0.002, "zmp_y 2D {z2} 3D {z3}");
    let left2 = sum_forces(l2, &n2, "left") / sum_forces(l2, &n2, "");
    let left3 = sum_forces(l3, &n3, "left") / sum_forces(l3, &n3, "");
    assert!(
        (left2 - left3).abs() < 0.03,
        "left share 2D {left2} 3D {left3}"
    );
    assert!(left2 > 0.55);
    let total = sum_forces(l2, &n2, "");
    assert!((total - 1.7 * G).abs() < 0.01 * 1.7 * G);
}

#[test]
fn frontal_tilt_shifts_the_load_downhill_and_floor_axis_is_checked() {
    let floor = Floor::Tilt {
        axis: TiltAxis::X,
        times: vec![0.2, 0.7],
        angles: vec![0.0, 0.05],
    };
    let mut sim = PlanarSimulation::dany_walker(
        Plane::Frontal,
        SimConfig {
            floor,
            ..SimConfig::default()
        },
    )
    .unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    assert!(!sim.run(1.2, &mut hold, None).unwrap().fell);
    let total: f64 = sim.true_sensor_forces().iter().sum();
    let expect = 1.5 * G * 0.05f64.cos();
    assert!(
        (total - expect).abs() < 0.02 * expect,
        "{total} vs {expect}"
    );
    assert!(sim.zmp().unwrap()[1] < sim.com()[1] + 0.002);
    // A sagittal model cannot tilt about x.
    let bad = PlanarSimulation::dany_walker(
        Plane::Sagittal,
        SimConfig {
            floor: Floor::Slope {
                axis: TiltAxis::X,
                angle: 0.1,
            },
            ..SimConfig::default()
        },
    );
    assert!(bad.is_err());
    // Frozen joints are not planar joints.
    let mut s = PlanarSimulation::dany_walker(Plane::Sagittal, SimConfig::default()).unwrap();
    assert!(s.set_target("left_hip_roll", 0.1).is_err());
    assert!(s.set_target("left_knee", f64::NAN).is_err());
}

#[test]
fn planar_runs_are_deterministic() {
    let run = || {
        let mut s = PlanarSimulation::dany_walker(
            Plane::Sagittal,
            SimConfig {
                seed: 3,
                sensor: dany_sim::SensorModel {
                    noise_std: 0.05,
                    ..Default::default()
                },
                ..SimConfig::default()
            },
        )
        .unwrap();
        let mut hold = HoldPose::new(s.targets().to_vec());
        s.run(0.3, &mut hold, None).unwrap();
        s.take_log()
    };
    let (a, b) = (run(), run());
    for (ca, cb) in a.columns().iter().zip(b.columns()) {
        assert!(ca.iter().zip(cb).all(|(x, y)| x.to_bits() == y.to_bits()));
    }
}

#[test]
fn a_saturated_planar_servo_resists_with_its_torque_limit() {
    // As in 3D: the knees give way more slowly the larger their torque limit (the torque
    // pair's sign follows the planar angle's sign convention).
    let knee_after = |torque_limit: f64| {
        let mut robot = Robot::dany_walker().unwrap();
        for name in ["left_knee", "right_knee"] {
            let i = robot.joint_index(name).unwrap();
            robot.joints[i].servo.torque_limit = torque_limit;
        }
        let config = SimConfig {
            stop_on_fall: false,
            ..SimConfig::default()
        };
        let mut sim = PlanarSimulation::new(robot, Plane::Sagittal, config).unwrap();
        let k = sim
            .joint_names()
            .iter()
            .position(|n| *n == "left_knee")
            .unwrap();
        let mut hold = HoldPose::new(sim.targets().to_vec());
        sim.run(0.12, &mut hold, None).unwrap();
        sim.joint_positions()[k]
    };
    let (free, weak, stronger) = (knee_after(1e-6), knee_after(0.03), knee_after(0.06));
    assert!(
        free > weak + 0.01 && weak > stronger + 0.01 && stronger > 0.4 + 0.01,
        "knee after 0.12 s: free {free}, 0.03 N·m {weak}, 0.06 N·m {stronger}"
    );
}

#[test]
fn a_planar_push_off_the_centre_of_mass_ends_with_the_push() {
    let run = |push: bool| {
        let robot = Robot::dany_walker().unwrap();
        let mut sim = PlanarSimulation::new(robot, Plane::Frontal, SimConfig::default()).unwrap();
        if push {
            let pelvis = sim.robot().link_index("pelvis").unwrap();
            sim.add_push(dany_sim::Push {
                link: pelvis,
                point: [0.0, 0.0, 0.10],
                force: [0.0, 1.0, 0.0],
                start: 0.2,
                duration: 0.05,
            })
            .unwrap();
        }
        let mut hold = HoldPose::new(sim.targets().to_vec());
        assert!(!sim.run(1.5, &mut hold, None).unwrap().fell);
        sim.imu().roll
    };
    let (pushed, still) = (run(true), run(false));
    assert!(
        (pushed - still).abs() < 0.2f64.to_radians(),
        "torso roll {pushed} rad after the push, {still} rad without"
    );
}

#[test]
fn the_planar_gyro_reads_the_rate_of_this_step() {
    for plane in [Plane::Frontal, Plane::Sagittal] {
        let robot = Robot::dany_walker().unwrap();
        let mut sim = PlanarSimulation::new(robot, plane, SimConfig::default()).unwrap();
        let pelvis = sim.robot().link_index("pelvis").unwrap();
        sim.add_push(gyro::pelvis_push(pelvis, [8.0, 8.0, 0.0]))
            .unwrap();
        let dt = sim.config().dt;
        gyro::assert_gyro_sees_the_push_at_once(dt, &format!("{plane:?}"), || {
            sim.step().unwrap();
            sim.imu()
        });
    }
}

#[test]
fn planar_contact_forces_with_friction_hold_the_weight_on_a_slope() {
    // As in 3D: on a 5 degree slope in its plane, the floor's forces on the sensors (normal
    // and friction) add up to m g straight up, and their normal parts are the sensor forces.
    for (plane, axis) in [
        (Plane::Sagittal, TiltAxis::Y),
        (Plane::Frontal, TiltAxis::X),
    ] {
        let floor = Floor::Slope {
            axis,
            angle: 5f64.to_radians(),
        };
        let n = floor.normal(0.0);
        let config = SimConfig {
            floor,
            ..SimConfig::default()
        };
        let mut sim = PlanarSimulation::dany_walker(plane, config).unwrap();
        let mut hold = HoldPose::new(sim.targets().to_vec());
        assert!(!sim.run(1.0, &mut hold, None).unwrap().fell);
        let mg = 1.5 * 9.81;
        let mut total = nalgebra::Vector3::zeros();
        for (c, &fn_) in sim.contact_forces().iter().zip(sim.true_sensor_forces()) {
            let c = nalgebra::Vector3::from(*c);
            assert!(
                (c.dot(&n) - fn_).abs() < 1e-3 * mg,
                "{plane:?}: {c:?} vs {fn_} N"
            );
            total += c;
        }
        let up = nalgebra::Vector3::new(0.0, 0.0, mg);
        assert!((total - up).norm() < 0.01 * mg, "{plane:?}: {total:?}");
    }
}

#[test]
fn a_planar_snapshot_restores_a_run_bit_for_bit() {
    let mut sim = PlanarSimulation::dany_walker(Plane::Sagittal, SimConfig::default()).unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    sim.run(0.3, &mut hold, None).unwrap();
    let saved = sim.snapshot();
    sim.run(0.3, &mut hold, None).unwrap();
    let first = sim.log().clone();
    sim.restore(&saved);
    sim.run(0.3, &mut hold, None).unwrap();
    let second = sim.log();
    assert_eq!(first.names(), second.names());
    for (a, b) in first.columns().iter().zip(second.columns()) {
        assert!(a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()));
    }
}

#[test]
fn a_planar_robot_placed_in_the_air_falls_with_its_momentum_and_reads_back_its_state() {
    for plane in [Plane::Sagittal, Plane::Frontal] {
        let mut sim = PlanarSimulation::dany_walker(plane, SimConfig::default()).unwrap();
        let mut s = sim.state();
        s.base_position[2] += 0.2;
        let u = plane.lift(1.0, 0.0);
        s.base_linear_velocity = [0.5 * u[0], 0.5 * u[1], 0.0];
        let n = plane.normal();
        s.base_angular_velocity = [0.3 * n.x, 0.3 * n.y, 0.3 * n.z];
        s.joint_velocities[0] = 0.2;
        sim.set_state(&s, true).unwrap();
        let back = sim.state();
        for (a, b) in [
            (&back.base_position[..], &s.base_position[..]),
            (&back.base_linear_velocity[..], &s.base_linear_velocity[..]),
            (
                &back.base_angular_velocity[..],
                &s.base_angular_velocity[..],
            ),
            (&back.joint_positions[..], &s.joint_positions[..]),
            (&back.joint_velocities[..], &s.joint_velocities[..]),
        ] {
            assert!(
                a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-5),
                "{plane:?}: {a:?} vs {b:?}"
            );
        }
        // Free fall: the centre of mass moves as its momentum and gravity say.
        s.base_angular_velocity = [0.0; 3];
        s.joint_velocities[0] = 0.0;
        sim.set_state(&s, true).unwrap();
        let c0 = sim.com();
        let mut hold = HoldPose::new(sim.targets().to_vec());
        sim.run(0.15, &mut hold, None).unwrap();
        let c1 = sim.com();
        let moved = [c1[0] - c0[0], c1[1] - c0[1], c1[2] - c0[2]];
        let expect = [
            0.5 * 0.15 * u[0],
            0.5 * 0.15 * u[1],
            -0.5 * 9.81 * 0.15 * 0.15,
        ];
        for a in 0..3 {
            assert!(
                (moved[a] - expect[a]).abs() < 1e-3,
                "{plane:?}: {moved:?} vs {expect:?}"
            );
        }
        // Out of the plane: refused by name.
        let mut bad = sim.state();
        bad.base_position = [0.1, 0.1, 0.3];
        let e = sim.set_state(&bad, true).unwrap_err().to_string();
        assert!(e.contains("base_position") && e.contains("plane"), "{e}");
    }
}
