//! The centre of mass's state as the robot can estimate it (joint encoders, the torso
//! IMU, the stance foot where it stands: `dany_core::kinematics::state`) against the
//! simulator's own: rapier's bodies with the URDF's inertials, not the point-mass
//! model the estimate uses. The preview walk at 8 cm/s, pushed at mid single support.

use dany_core::kinematics::{
    BipedMassModel, LegAngles, Side, capture_point, com_from_stance, com_velocity_from_stance,
    natural_frequency, orientation,
};
use dany_sim::walk::{PushDirection, WalkController, WalkParams, WalkPush};
use dany_sim::{SimConfig, Simulation};
use nalgebra::{UnitQuaternion, Vector2, Vector3};

/// Per control tick after the settle: (estimated COM, true COM) [m], (estimated COM
/// velocity, true COM velocity by a central difference over the tick) [m/s], and the
/// stance foot's true yaw [rad].
type Rows = Vec<([Vector3<f64>; 2], [Vector3<f64>; 2], f64)>;

fn walk(push: Option<(f64, PushDirection)>, ticks: usize) -> Rows {
    let params = WalkParams::DANY_WALKER_PREVIEW;
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    if let Some((impulse, dir)) = push {
        let p = WalkPush::at_mid_single_support(impulse, dir, 4, &params).unwrap();
        p.schedule(&mut sim, &params).unwrap();
    }
    let mut c = WalkController::new(params, &sim).unwrap();
    let period = sim.config().control_period;
    let geometry = sim.robot().leg_geometry().unwrap();
    let mass = BipedMassModel::DANY_WALKER;
    let feet: Vec<usize> = sim.robot().feet.iter().map(|f| f.link).collect();
    let mut est = Vec::new();
    let mut truth = Vec::new();
    for _ in 0..ticks {
        sim.run(period, &mut c, None).unwrap();
        assert!(!sim.fallen());
        let q = sim.joint_positions();
        let dq = sim.joint_velocities();
        let leg = |v: &[f64], k: usize| -> LegAngles { core::array::from_fn(|i| v[k + i]) };
        let (l, r, dl, dr) = (leg(q, 0), leg(q, 5), leg(dq, 0), leg(dq, 5));
        let i = usize::from(sim.true_foot_load(1) > sim.true_foot_load(0));
        let side = [Side::Left, Side::Right][i];
        let pose = sim.link_pose(feet[i]);
        let foot = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            pose[3], pose[4], pose[5], pose[6],
        ));
        let ankle = Vector3::new(pose[0], pose[1], pose[2]);
        let sole = ankle + foot * Vector3::new(0.0, 0.0, -geometry.ankle_height);
        let imu = sim.imu();
        let rot = orientation(imu.roll, imu.pitch, imu.yaw);
        let gyro = Vector3::from(imu.angular_velocity);
        let p = com_from_stance(&geometry, &mass, side, (&l, &r), &rot, &sole);
        let v = com_velocity_from_stance(&geometry, &mass, side, (&l, &r), (&dl, &dr), &rot, &gyro);
        est.push((p, v, foot.euler_angles().2));
        truth.push(Vector3::from(sim.com()));
    }
    let settle = (params.settle / period) as usize + 1;
    (settle..ticks - 1)
        .map(|k| {
            let v = (truth[k + 1] - truth[k - 1]) / (2.0 * period);
            ([est[k].0, truth[k]], [est[k].1, v], est[k].2)
        })
        .collect()
}

fn worst(rows: &Rows) -> (f64, f64, f64) {
    let pos = rows
        .iter()
        .map(|r| (r.0[0] - r.0[1]).xy().norm())
        .fold(0.0, f64::max);
    let n = rows.len() as f64;
    let vel = (rows
        .iter()
        .map(|r| (r.1[0] - r.1[1]).xy().norm_squared())
        .sum::<f64>()
        / n)
        .sqrt();
    let yaw = rows.iter().map(|r| r.2.abs()).fold(0.0, f64::max);
    eprintln!("worst position error {pos:.5} m, velocity error {vel:.5} m/s RMS, yaw {yaw:.3} rad");
    (pos, vel, yaw)
}

#[test]
fn walking_the_estimate_follows_the_simulators_com_within_2_mm_and_8_mm_per_s() {
    // 4.5 s: the settle, the weight shift and six steps. Measured: 1.4 mm worst (the
    // point masses against the URDF's inertials), 5.0 mm/s RMS.
    let rows = walk(None, 450);
    let (pos, vel, _) = worst(&rows);
    assert!(pos < 0.002, "worst position error {pos} m");
    assert!(vel < 0.008, "velocity error {vel} m/s RMS");
}

#[test]
fn pushed_and_turning_on_its_foot_the_estimate_still_follows_the_simulator() {
    // A 0.3 N·s backward push at mid single support of step 4 turns the robot about
    // its stance foot by 0.17 rad (the three sensor balls give little grip in yaw): the
    // IMU's yaw is in the estimate (without it: 10.7 mm worst). Measured: 1.4 mm worst,
    // 10.6 mm/s RMS, the capture point 1.8 mm RMS.
    let rows = walk(Some((0.3, PushDirection::Backward)), 450);
    let (pos, vel, yaw) = worst(&rows);
    assert!(yaw > 0.1, "the push turns the foot: {yaw} rad");
    assert!(pos < 0.002, "worst position error {pos} m");
    assert!(vel < 0.015, "velocity error {vel} m/s RMS");
    // The capture points of both agree as well (ω of a 0.2 m pendulum).
    let omega = natural_frequency(0.2).unwrap();
    let xi = |p: &Vector3<f64>, v: &Vector3<f64>| capture_point(p.xy(), v.xy(), omega);
    let err: Vec<Vector2<f64>> = rows
        .iter()
        .map(|r| xi(&r.0[0], &r.1[0]) - xi(&r.0[1], &r.1[1]))
        .collect();
    let rms = (err.iter().map(|e| e.norm_squared()).sum::<f64>() / err.len() as f64).sqrt();
    eprintln!("capture point error {rms:.5} m RMS");
    assert!(rms < 0.0025, "capture point error {rms} m RMS");
}
