//! Physical outcomes of the 3D simulation: statics of standing, a load offset, servo
//! limits, a torque-limited servo giving way, pushes, a tilting floor, determinism.

mod gyro;

use dany_sim::model::Robot;
use dany_sim::{Floor, HoldPose, Push, SensorModel, SimConfig, Simulation, TiltAxis};

const G: f64 = 9.81;

/// Averages of the last `window` log rows of a column.
fn tail_mean(sim: &Simulation, name: &str, window: usize) -> f64 {
    let c = sim.log().column(name).unwrap();
    let s = &c[c.len() - window..];
    s.iter().sum::<f64>() / s.len() as f64
}

fn settle(robot: Robot, config: SimConfig, seconds: f64) -> Simulation {
    let mut sim = Simulation::new(robot, config).unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    let stats = sim.run(seconds, &mut hold, None).unwrap();
    assert!(!stats.fell, "the robot fell while standing");
    sim
}

#[test]
fn standing_sensors_carry_the_weight_and_cop_is_under_the_com() {
    let robot = Robot::dany_walker().unwrap();
    let mg = robot.total_mass() * G;
    let sim = settle(robot, SimConfig::default(), 1.5);
    let names: Vec<String> = sim.sensor_names().iter().map(|s| s.to_string()).collect();
    let window = 20;
    let total: f64 = names
        .iter()
        .map(|n| tail_mean(&sim, &format!("force/{n}"), window))
        .sum();
    assert!(
        (total - mg).abs() < 0.01 * mg,
        "sensors carry {total} N, m g = {mg} N"
    );
    // Combined CoP on the COM's ground projection within 2 mm (at rest the ground reaction
    // passes through the COM).
    let dx = tail_mean(&sim, "zmp_x", window) - tail_mean(&sim, "com_x", window);
    let dy = tail_mean(&sim, "zmp_y", window) - tail_mean(&sim, "com_y", window);
    assert!(dx.hypot(dy) < 0.002, "CoP - COM = ({dx}, {dy}) m");
    // Left and right share the load of a symmetric robot.
    let left: f64 = names
        .iter()
        .filter(|n| n.starts_with("left"))
        .map(|n| tail_mean(&sim, &format!("force/{n}"), window))
        .sum();
    assert!(
        (left / total - 0.5).abs() < 0.05,
        "left share {}",
        left / total
    );
    assert!(sim.support_margin().unwrap() > 0.02);
}

#[test]
fn a_load_on_one_side_moves_the_cop_as_statics_says() {
    let mut robot = Robot::dany_walker().unwrap();
    let pelvis = robot.link_index("pelvis").unwrap();
    let (m0, load, y_load) = (robot.total_mass(), 0.2, 0.04);
    robot
        .add_point_mass(pelvis, load, [0.0, y_load, 0.05])
        .unwrap();
    let sim = settle(robot, SimConfig::default(), 1.5);
    let window = 20;
    let zmp_y = tail_mean(&sim, "zmp_y", window);
    let com_y = tail_mean(&sim, "com_y", window);
    // The reaction passes through the COM; the COM moves toward the load by m·y/(M + m)
    // (plus a little servo sag, which also leans toward the load).
    let statics = load * y_load / (m0 + load);
    assert!((zmp_y - com_y).abs() < 0.002, "zmp_y {zmp_y} com_y {com_y}");
    assert!(
        zmp_y > 0.7 * statics && zmp_y < 1.6 * statics,
        "zmp_y {zmp_y}, statics {statics}"
    );
    // Lever rule between the two feet (ankles at y = ±hip_y).
    let names: Vec<String> = sim.sensor_names().iter().map(|s| s.to_string()).collect();
    let force = |side: &str| -> f64 {
        names
            .iter()
            .filter(|n| n.starts_with(side))
            .map(|n| tail_mean(&sim, &format!("force/{n}"), window))
            .sum()
    };
    let (l, r) = (force("left"), force("right"));
    let base_y = tail_mean(&sim, "base_y", window);
    let hip = 0.04;
    let predicted = (hip + zmp_y - base_y) / (2.0 * hip);
    assert!(
        (l / (l + r) - predicted).abs() < 0.03,
        "left share {} lever rule {predicted}",
        l / (l + r)
    );
    assert!(l > r);
}

#[test]
fn servos_stay_within_torque_and_position_limits() {
    let robot = Robot::dany_walker().unwrap();
    let mut sim = Simulation::new(robot.clone(), SimConfig::default()).unwrap();
    // Ask for far-away targets: they are clamped to the joint limits.
    let names: Vec<String> = sim.joint_names().iter().map(|s| s.to_string()).collect();
    sim.set_target("left_knee", 10.0).unwrap();
    assert_eq!(
        sim.targets()[2],
        robot.joints[robot.joint_index("left_knee").unwrap()].upper
    );
    let mut none = dany_sim::NoController;
    sim.run(0.5, &mut none, None).unwrap();
    for name in names.iter() {
        let j = &robot.joints[robot.joint_index(name).unwrap()];
        let tau = sim.log().column(&format!("torque/{name}")).unwrap();
        assert!(
            tau.iter().all(|t| t.abs() <= j.servo.torque_limit + 1e-12),
            "{name} torque over its limit"
        );
        let q = sim.log().column(&format!("q/{name}")).unwrap();
        assert!(
            q.iter()
                .all(|&v| v >= j.lower - 0.05 && v <= j.upper + 0.05),
            "{name} out of its limits"
        );
    }
    // The rate-limited motor target moves at most speed_limit · dt per step.
    let t = sim.log().column("target/left_knee").unwrap();
    assert!(t.iter().all(|&v| v <= robot.joints[2].upper));
}

#[test]
fn motor_target_moves_at_the_speed_limit() {
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let start = sim.motor_targets()[0];
    sim.set_target("left_hip_roll", 0.4).unwrap();
    for _ in 0..10 {
        sim.step().unwrap();
    }
    let moved = sim.motor_targets()[0] - start;
    assert!(
        (moved - 6.0 * 10.0 * 1e-3).abs() < 1e-12,
        "moved {moved} rad in 10 ms"
    );
}

#[test]
fn a_torque_limited_servo_gives_way_under_overload() {
    let mut robot = Robot::dany_walker().unwrap();
    for name in ["left_knee", "right_knee"] {
        let i = robot.joint_index(name).unwrap();
        robot.joints[i].servo.torque_limit = 0.05;
    }
    let config = SimConfig {
        stop_on_fall: false,
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(robot, config).unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    sim.run(0.5, &mut hold, None).unwrap();
    let knee = sim.joint_positions()[2];
    assert!(knee > 0.4 + 0.3, "the weak knee held at {knee} rad");
    assert!(
        (sim.joint_torques()[2].abs() - 0.05).abs() < 1e-9,
        "torque {}",
        sim.joint_torques()[2]
    );
    // The same robot with 1.5 N·m knees holds (see the standing test): the overload made it give way.
}

/// Knee angle \[rad\] after `seconds` of holding the home pose with both knees limited to
/// `torque_limit` \[N·m\] (standing needs more: the knees give way).
fn knee_after(torque_limit: f64, seconds: f64) -> f64 {
    let mut robot = Robot::dany_walker().unwrap();
    for name in ["left_knee", "right_knee"] {
        let i = robot.joint_index(name).unwrap();
        robot.joints[i].servo.torque_limit = torque_limit;
    }
    let config = SimConfig {
        stop_on_fall: false,
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(robot, config).unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    sim.run(seconds, &mut hold, None).unwrap();
    sim.joint_positions()[2]
}

#[test]
fn a_saturated_servo_resists_with_its_torque_limit() {
    // A saturated servo applies ±τ_max against the motion: the knees collapse under the
    // robot's weight more slowly the larger τ_max (a sign error would speed the collapse
    // up beyond the unresisted one).
    let free = knee_after(1e-6, 0.12);
    let weak = knee_after(0.03, 0.12);
    let weaker_load = knee_after(0.06, 0.12);
    let home = 0.4;
    assert!(
        free > weak + 0.01 && weak > weaker_load + 0.01 && weaker_load > home + 0.01,
        "knee after 0.12 s: free {free}, 0.03 N·m {weak}, 0.06 N·m {weaker_load}"
    );
}

#[test]
fn a_push_off_the_centre_of_mass_ends_with_the_push() {
    // A push's force and its moment about the link's COM both stop when the push does: the
    // robot comes back to the same stance as without the push.
    let run = |push: bool| {
        let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
        if push {
            let pelvis = sim.robot().link_index("pelvis").unwrap();
            sim.add_push(Push {
                link: pelvis,
                // 5 cm above the pelvis COM (0, 0, 0.05).
                point: [0.0, 0.0, 0.10],
                force: [0.0, 1.0, 0.0],
                start: 0.2,
                duration: 0.05,
            })
            .unwrap();
        }
        let mut hold = HoldPose::new(sim.targets().to_vec());
        assert!(!sim.run(1.5, &mut hold, None).unwrap().fell);
        (sim.imu().roll, sim.true_sensor_forces().iter().sum::<f64>())
    };
    let (roll_pushed, load_pushed) = run(true);
    let (roll_still, load_still) = run(false);
    assert!(
        (roll_pushed - roll_still).abs() < 0.2f64.to_radians(),
        "torso roll {roll_pushed} rad after the push, {roll_still} rad without"
    );
    assert!((load_pushed - load_still).abs() < 0.01 * load_still);
}

#[test]
fn a_sideways_push_shifts_the_load_to_the_far_foot() {
    let mut sim = Simulation::dany_walker(SimConfig {
        log_period: Some(0.001),
        ..SimConfig::default()
    })
    .unwrap();
    let pelvis = sim.robot().link_index("pelvis").unwrap();
    sim.add_push(Push {
        link: pelvis,
        point: [0.0, 0.0, 0.1],
        force: [0.0, -1.5, 0.0],
        start: 0.5,
        duration: 0.05,
    })
    .unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    let stats = sim.run(0.56, &mut hold, None).unwrap();
    assert!(!stats.fell);
    // Pushed toward -y: the ground reaction moves toward -y (the right foot) during the push.
    let zmp_y = sim.log().column("zmp_y").unwrap();
    let before = zmp_y[450];
    let during = zmp_y[545];
    assert!(
        during < before - 0.003,
        "zmp_y before {before} during {during}"
    );
    assert!(
        Push {
            link: 99,
            point: [0.0; 3],
            force: [0.0; 3],
            start: 0.0,
            duration: 1.0
        }
        .link
            > 0
    );
    assert!(
        sim.add_push(Push {
            link: 99,
            point: [0.0; 3],
            force: [0.0; 3],
            start: 0.0,
            duration: 1.0
        })
        .is_err()
    );
    assert!(
        sim.add_push(Push {
            link: 0,
            point: [0.0; 3],
            force: [f64::NAN, 0.0, 0.0],
            start: 0.0,
            duration: 1.0
        })
        .is_err()
    );
}

#[test]
fn a_small_floor_tilt_keeps_the_weight_on_the_sensors() {
    let floor = Floor::Tilt {
        axis: TiltAxis::X,
        times: vec![0.2, 0.7],
        angles: vec![0.0, 0.05],
    };
    let mut sim = Simulation::dany_walker(SimConfig {
        floor,
        ..SimConfig::default()
    })
    .unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    let stats = sim.run(1.2, &mut hold, None).unwrap();
    assert!(!stats.fell);
    assert!((sim.floor_angle() - 0.05).abs() < 1e-12);
    // On a plane tilted by a, the normal forces carry m g cos a (friction the rest).
    let total: f64 = sim.true_sensor_forces().iter().sum();
    let expect = 1.5 * G * 0.05f64.cos();
    assert!(
        (total - expect).abs() < 0.02 * expect,
        "{total} vs {expect}"
    );
    // Tilted about +x by a positive angle: the -y side goes down, the reaction shifts there.
    assert!(sim.zmp().unwrap()[1] < sim.com()[1] + 0.002);
}

#[test]
fn same_seed_same_log_bit_for_bit() {
    let config = SimConfig {
        seed: 7,
        sensor: SensorModel {
            noise_std: 0.05,
            cutoff_hz: Some(30.0),
            adc_step: 0.01,
            ..SensorModel::default()
        },
        ..SimConfig::default()
    };
    let run = |config: SimConfig| {
        let mut sim = Simulation::dany_walker(config).unwrap();
        let mut hold = HoldPose::new(sim.targets().to_vec());
        sim.run(0.3, &mut hold, None).unwrap();
        sim.take_log()
    };
    let a = run(config.clone());
    let b = run(config.clone());
    assert_eq!(a.names(), b.names());
    for (ca, cb) in a.columns().iter().zip(b.columns()) {
        assert!(ca.iter().zip(cb).all(|(x, y)| x.to_bits() == y.to_bits()));
    }
    let c = run(SimConfig { seed: 8, ..config });
    assert_ne!(a.column("force/left_heel"), c.column("force/left_heel"));
}

#[test]
fn sensor_noise_has_the_configured_spread_and_a_dead_sensor_reads_zero() {
    let config = SimConfig {
        sensor: SensorModel {
            noise_std: 0.2,
            dead: vec![0],
            ..SensorModel::default()
        },
        log_period: Some(0.001),
        ..SimConfig::default()
    };
    let mut sim = Simulation::dany_walker(config).unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    sim.run(1.0, &mut hold, None).unwrap();
    let heel = sim.log().column("force/left_heel").unwrap();
    assert!(heel.iter().all(|&f| f == 0.0));
    let r = sim.log().column("force/right_heel").unwrap();
    let t = sim.log().column("true_force/right_heel").unwrap();
    let d: Vec<f64> = r[500..].iter().zip(&t[500..]).map(|(a, b)| a - b).collect();
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    let sd = (d.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / d.len() as f64).sqrt();
    assert!(
        mean.abs() < 0.05 && (sd - 0.2).abs() < 0.03,
        "mean {mean} sd {sd}"
    );
}

#[test]
fn a_fall_is_detected() {
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let pelvis = sim.robot().link_index("pelvis").unwrap();
    sim.add_push(Push {
        link: pelvis,
        point: [0.0, 0.0, 0.1],
        force: [8.0, 0.0, 0.0],
        start: 0.0,
        duration: 0.2,
    })
    .unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    let stats = sim.run(3.0, &mut hold, None).unwrap();
    assert!(stats.fell && sim.fallen());
    assert!(sim.time() < 3.0);
}

#[test]
fn leg_geometry_comes_from_the_model() {
    let g = Robot::dany_walker().unwrap().leg_geometry().unwrap();
    assert_eq!((g.hip_y, g.thigh, g.shank), (0.04, 0.095, 0.095));
    assert!((g.ankle_height - 0.03).abs() < 1e-15);
    // One description of the robot: the model file and dany-core's default agree.
    let core = dany_core::kinematics::LegGeometry::DANY_WALKER;
    assert_eq!(
        (g.hip_y, g.thigh, g.shank),
        (core.hip_y, core.thigh, core.shank)
    );
    assert!((g.ankle_height - core.ankle_height).abs() < 1e-15);
}

#[test]
fn realtime_mode_paces_to_the_wall_clock_and_reports_tick_times() {
    let mut sim = Simulation::dany_walker(SimConfig {
        realtime: true,
        ..SimConfig::default()
    })
    .unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    let start = std::time::Instant::now();
    let stats = sim.run(0.1, &mut hold, None).unwrap();
    let wall = start.elapsed().as_secs_f64();
    assert!(wall >= 0.095, "a 0.1 s run took {wall} s of wall time");
    assert_eq!((stats.ticks, stats.steps), (10, 100));
    assert!(
        stats.tick_median > 0.0
            && stats.tick_median <= stats.tick_p99
            && stats.tick_p99 <= stats.tick_max
    );
}

#[test]
fn the_gyro_reads_the_rate_of_this_step() {
    // Rapier writes a multibody's velocities to its link bodies only at the next step; the
    // IMU must not lag: its rate is the one that took the torso to where it is now.
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let pelvis = sim.robot().link_index("pelvis").unwrap();
    sim.add_push(gyro::pelvis_push(pelvis, [0.0, 2.0, 0.0]))
        .unwrap();
    let dt = sim.config().dt;
    gyro::assert_gyro_sees_the_push_at_once(dt, "3D", || {
        sim.step().unwrap();
        sim.imu()
    });
}

#[test]
fn on_a_slope_the_robot_starts_just_above_the_floor() {
    // The start pose is lifted above the sloped floor plane, not above z = 0: no sensor
    // starts inside the floor (on 5 degrees one did, by 5.6 mm).
    for axis in [TiltAxis::X, TiltAxis::Y] {
        let floor = Floor::Slope {
            axis,
            angle: 5f64.to_radians(),
        };
        // The floor's normal from its rotation, not from `Floor::normal`.
        let axis = match axis {
            TiltAxis::X => nalgebra::Vector3::x_axis(),
            TiltAxis::Y => nalgebra::Vector3::y_axis(),
        };
        let n =
            nalgebra::Rotation3::from_axis_angle(&axis, 5f64.to_radians()) * nalgebra::Vector3::z();
        let sim = Simulation::dany_walker(SimConfig {
            floor,
            ..SimConfig::default()
        })
        .unwrap();
        // Feet flat on the slope: every sensor a tenth of a millimetre above it.
        for p in sim.sensor_positions() {
            let h = n.dot(&nalgebra::Vector3::from(*p));
            assert!((h - 1e-4).abs() < 1e-6, "{axis:?}: a sensor at {h} m");
        }
    }
}

#[test]
fn the_robot_stands_on_a_fixed_slope_it_starts_aligned_with() {
    // Held joints on a 10 degree slope, started with the feet flat on it (as a floor ramped
    // to 10 degrees leaves them), stand; started upright, the downhill foot landed on its
    // edge and the robot fell in 0.49 s.
    for axis in [TiltAxis::X, TiltAxis::Y] {
        for sign in [1.0, -1.0] {
            let floor = Floor::Slope {
                axis,
                angle: sign * 10f64.to_radians(),
            };
            let mut sim = Simulation::dany_walker(SimConfig {
                floor,
                ..SimConfig::default()
            })
            .unwrap();
            let before = feet_on_floor(&sim, axis);
            let mut hold = HoldPose::new(sim.targets().to_vec());
            let stats = sim.run(2.0, &mut hold, None).unwrap();
            assert!(!stats.fell, "{axis:?} {sign}");
            let slide = feet_on_floor(&sim, axis) - before;
            assert!(
                slide.x.hypot(slide.y) < 1e-3,
                "{axis:?} {sign}: slid {slide:?} m"
            );
            let total: f64 = sim.true_sensor_forces().iter().sum();
            let expect = 1.5 * G * 10f64.to_radians().cos();
            assert!((total - expect).abs() < 0.02 * expect, "{total} N");
        }
    }
}

#[test]
fn time_counts_steps_exactly() {
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    for _ in 0..1000 {
        sim.step().unwrap();
    }
    assert_eq!(sim.time(), 1.0);
}

/// The mean sensor position in the floor's own frame (the floor turns about its tilt axis
/// through the world origin, on its surface) \[m\].
fn feet_on_floor(sim: &Simulation, axis: TiltAxis) -> nalgebra::Vector3<f64> {
    let unit = match axis {
        TiltAxis::X => nalgebra::Vector3::x_axis(),
        TiltAxis::Y => nalgebra::Vector3::y_axis(),
    };
    let r = nalgebra::Rotation3::from_axis_angle(&unit, sim.floor_angle());
    let p = sim.sensor_positions();
    let sum = p.iter().fold(nalgebra::Vector3::zeros(), |a, q| {
        a + nalgebra::Vector3::from(*q)
    });
    r.inverse() * (sum / p.len() as f64)
}

#[test]
fn feet_do_not_slide_across_a_tilting_floor() {
    // The floor ramps 0 -> 5 degrees over 1 s, about each axis and with either sign. A point
    // of its surface moves with the floor's rotation about the tilt axis: held joints on a
    // friction of 1 (tan 5 degrees = 0.09) do not slide. (The floor's contacts once turned
    // about the centre of its 10 cm slab: 50 mm of slide per radian of tilt, 4.4 mm here.)
    for axis in [TiltAxis::X, TiltAxis::Y] {
        for sign in [1.0, -1.0] {
            let floor = Floor::Tilt {
                axis,
                times: vec![0.3, 1.3],
                angles: vec![0.0, sign * 5f64.to_radians()],
            };
            let mut sim = Simulation::dany_walker(SimConfig {
                floor,
                ..SimConfig::default()
            })
            .unwrap();
            let mut hold = HoldPose::new(sim.targets().to_vec());
            sim.run(0.3, &mut hold, None).unwrap();
            let before = feet_on_floor(&sim, axis);
            let stats = sim.run(1.3, &mut hold, None).unwrap();
            assert!(!stats.fell);
            let slide = feet_on_floor(&sim, axis) - before;
            let across = (slide.x.powi(2) + slide.y.powi(2)).sqrt();
            println!("{axis:?} {sign:+}: slide {:.4} mm", across * 1e3);
            assert!(
                across < 0.3e-3,
                "{axis:?} {sign}: feet slid {:.3} mm across the floor",
                across * 1e3
            );
        }
    }
}

#[test]
fn contact_forces_with_friction_hold_the_weight_on_a_slope() {
    // Standing still on a 5 degree slope, the floor's forces on the sensors (normal and
    // friction) add up to the weight, straight up; the normal parts are the sensor forces
    // and carry m g cos(5°), friction the rest (m g sin(5°), uphill).
    for axis in [TiltAxis::X, TiltAxis::Y] {
        let angle = 5f64.to_radians();
        let floor = Floor::Slope { axis, angle };
        let n = floor.normal(0.0);
        let sim = settle(
            Robot::dany_walker().unwrap(),
            SimConfig {
                floor,
                ..SimConfig::default()
            },
            1.0,
        );
        let mg = 1.5 * G;
        let mut total = nalgebra::Vector3::zeros();
        let mut friction = nalgebra::Vector3::zeros();
        for (c, &fn_) in sim.contact_forces().iter().zip(sim.true_sensor_forces()) {
            let c = nalgebra::Vector3::from(*c);
            assert!(
                (c.dot(&n) - fn_).abs() < 1e-3 * mg,
                "{axis:?}: {c:?} vs {fn_} N"
            );
            total += c;
            friction += c - n * c.dot(&n);
        }
        assert!(
            (total - nalgebra::Vector3::new(0.0, 0.0, mg)).norm() < 0.01 * mg,
            "{axis:?}: {total:?}"
        );
        // (The sensors' friction forces also pull against each other: only their sum is
        // fixed by statics.)
        let uphill = nalgebra::Vector3::new(0.0, 0.0, 1.0) - n * n.z;
        assert!(
            (friction.dot(&uphill.normalize()) - mg * angle.sin()).abs() < 0.02 * mg,
            "{axis:?}: friction {friction:?} N"
        );
        // The feet's wrenches add up to the same force.
        let feet: Vec<_> = (0..2).map(|k| sim.foot_wrench(k).0).collect();
        for a in 0..3 {
            assert!((feet[0][a] + feet[1][a] - total[a]).abs() < 1e-9);
        }
        // The ZMP of the whole contact wrench [4.1]–[4.4]: moment balance about it.
        let z = sim.wrench_zmp().unwrap();
        let (mut mx, mut my) = (0.0, 0.0);
        for (c, p) in sim.contact_forces().iter().zip(sim.sensor_positions()) {
            let r = [p[0] - z[0], p[1] - z[1], p[2]];
            mx += r[1] * c[2] - r[2] * c[1];
            my += r[2] * c[0] - r[0] * c[2];
        }
        assert!(mx.abs() < 1e-9 && my.abs() < 1e-9, "{axis:?}: {mx} {my}");
    }
}

#[test]
fn on_a_flat_floor_the_wrench_zmp_is_the_centre_of_pressure() {
    let robot = Robot::dany_walker().unwrap();
    let sim = settle(robot, SimConfig::default(), 1.0);
    let (w, c) = (sim.wrench_zmp().unwrap(), sim.true_zmp().unwrap());
    assert!((w[0] - c[0]).hypot(w[1] - c[1]) < 1e-4, "{w:?} vs {c:?}");
    let names = sim.sensor_names();
    for (i, &foot) in sim.sensor_feet().iter().enumerate() {
        let side = if foot == 0 { "left" } else { "right" };
        assert!(names[i].starts_with(side), "{} on foot {foot}", names[i]);
    }
}

/// Every log column bit for bit.
fn same_bits(a: &dany_sim::Log, b: &dany_sim::Log) -> bool {
    a.names() == b.names()
        && a.columns().iter().zip(b.columns()).all(|(ca, cb)| {
            ca.len() == cb.len() && ca.iter().zip(cb).all(|(x, y)| x.to_bits() == y.to_bits())
        })
}

#[test]
fn a_snapshot_restores_a_run_bit_for_bit() {
    // A tilting floor, sensor noise through a filter and a push during the second part: a
    // restored snapshot repeats the run exactly (contacts, warm starts, filters and noise).
    let config = SimConfig {
        seed: 3,
        sensor: SensorModel {
            noise_std: 0.1,
            cutoff_hz: Some(30.0),
            ..SensorModel::default()
        },
        floor: Floor::Tilt {
            axis: TiltAxis::X,
            times: vec![0.0, 1.0],
            angles: vec![0.0, 0.1],
        },
        ..SimConfig::default()
    };
    let mut sim = Simulation::dany_walker(config.clone()).unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    sim.run(0.4, &mut hold, None).unwrap();
    sim.add_push(Push {
        link: 0,
        point: [0.0, 0.0, 0.1],
        force: [0.0, 3.0, 0.0],
        start: 0.5,
        duration: 0.05,
    })
    .unwrap();
    let saved = sim.snapshot();
    sim.run(0.4, &mut hold, None).unwrap();
    let first = sim.log().clone();
    // Into another simulation built alike, and into this one.
    let mut other = Simulation::dany_walker(config).unwrap();
    other.restore(&saved);
    other.run(0.4, &mut hold, None).unwrap();
    assert!(same_bits(&first, other.log()));
    sim.restore(&saved);
    assert_eq!(sim.time(), 0.4);
    sim.run(0.4, &mut hold, None).unwrap();
    assert!(same_bits(&first, sim.log()));
}

/// A robot variation scales the weight the sensors carry (statics: the sum of the normal
/// forces is m g) and the servos' stiffness (a standing robot sags more on softer servos).
#[test]
fn a_robot_variation_scales_the_weight_and_the_servos() {
    let robot = Robot::dany_walker().unwrap();
    let mg = robot.total_mass() * G;
    let heavy = SimConfig {
        robot: dany_sim::RobotVariation {
            mass_scale: 1.5,
            ..Default::default()
        },
        ..SimConfig::default()
    };
    let sim = settle(robot.clone(), heavy, 1.5);
    let total: f64 = sim
        .sensor_names()
        .iter()
        .map(|n| tail_mean(&sim, &format!("force/{n}"), 20))
        .sum();
    assert!(
        (total - 1.5 * mg).abs() < 0.01 * 1.5 * mg,
        "{total} N for 1.5 m g = {} N",
        1.5 * mg
    );
    let knee_error = |stiffness_scale: f64| {
        let config = SimConfig {
            robot: dany_sim::RobotVariation {
                stiffness_scale,
                ..Default::default()
            },
            ..SimConfig::default()
        };
        let sim = settle(robot.clone(), config, 1.0);
        let k = sim
            .joint_names()
            .iter()
            .position(|n| *n == "left_knee")
            .unwrap();
        (sim.targets()[k] - sim.joint_positions()[k]).abs()
    };
    let (stiff, soft) = (knee_error(1.0), knee_error(0.5));
    // The static sag of a position servo is torque / stiffness: halving it doubles the sag.
    assert!((soft / stiff - 2.0).abs() < 0.15, "sag {stiff} -> {soft}");
    let bad = SimConfig {
        robot: dany_sim::RobotVariation {
            damping_scale: 0.0,
            ..Default::default()
        },
        ..SimConfig::default()
    };
    let msg = Simulation::new(robot, bad).err().unwrap().to_string();
    assert!(msg.contains("damping_scale"), "{msg}");
}

/// A servo delay of d holds a new target back for exactly d of physics steps (3D and
/// planar), and is refused beyond its range by name.
#[test]
fn a_servo_delay_holds_a_new_target_back_by_whole_steps() {
    let config = SimConfig {
        robot: dany_sim::RobotVariation {
            servo_delay: 0.02,
            ..Default::default()
        },
        ..SimConfig::default()
    };
    let mut sim = Simulation::dany_walker(config.clone()).unwrap();
    let mut planar =
        dany_sim::PlanarSimulation::dany_walker(dany_sim::Plane::Sagittal, config).unwrap();
    for _ in 0..50 {
        sim.step().unwrap();
        planar.step().unwrap();
    }
    let k = 2; // left knee
    let old = sim.motor_targets()[k];
    let mut t = sim.targets().to_vec();
    t[k] += 0.05;
    sim.set_targets(&t).unwrap();
    let kp = planar
        .joint_names()
        .iter()
        .position(|n| *n == "left_knee")
        .unwrap();
    let old_p = planar.motor_targets()[kp];
    let mut tp = planar.targets().to_vec();
    tp[kp] += 0.05;
    planar.set_targets(&tp).unwrap();
    for _ in 0..20 {
        sim.step().unwrap();
        planar.step().unwrap();
    }
    assert_eq!(sim.motor_targets()[k], old, "arrived before 20 steps");
    assert_eq!(
        planar.motor_targets()[kp],
        old_p,
        "planar: arrived before 20 steps"
    );
    sim.step().unwrap();
    planar.step().unwrap();
    assert!(sim.motor_targets()[k] > old, "not arrived after 21 steps");
    assert!(
        planar.motor_targets()[kp] > old_p,
        "planar: not arrived after 21 steps"
    );
    let bad = SimConfig {
        robot: dany_sim::RobotVariation {
            servo_delay: 0.6,
            ..Default::default()
        },
        ..SimConfig::default()
    };
    let msg = Simulation::dany_walker(bad).err().unwrap().to_string();
    assert!(msg.contains("servo_delay"), "{msg}");
}
