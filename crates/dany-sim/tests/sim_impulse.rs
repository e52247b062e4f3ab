//! The impulse-joint (maximal coordinates) 3D model, [`JointModel::Impulse`]: standing
//! statics from first principles (Σ normal forces = m·g, centre of pressure under the COM),
//! the joints holding together, and determinism.

use dany_sim::world::JointModel;
use dany_sim::{HoldPose, Robot, SimConfig, Simulation};

const G: f64 = 9.81;

fn settle(secs: f64) -> Simulation {
    let mut sim = Simulation::dany_walker_with(SimConfig::default(), JointModel::Impulse).unwrap();
    assert_eq!(sim.joint_model(), JointModel::Impulse);
    let mut hold = HoldPose::new(sim.targets().to_vec());
    sim.run(secs, &mut hold, None).unwrap();
    sim
}

#[test]
fn impulse_joints_standing_carry_m_g_with_the_cop_under_the_com() {
    let sim = settle(1.5);
    let mg = Robot::dany_walker().unwrap().total_mass() * G;
    let total: f64 = sim.true_sensor_forces().iter().sum();
    assert!((total - mg).abs() < 0.01 * mg, "sum {total} N, m g {mg} N");
    let zmp = sim.true_zmp().unwrap();
    let com = sim.com();
    let d = ((zmp[0] - com[0]).powi(2) + (zmp[1] - com[1]).powi(2)).sqrt();
    assert!(d < 0.002, "CoP {zmp:?} COM {com:?}");
    // Left and right share the load (the first three sensors are the left foot's).
    let left: f64 = sim.true_sensor_forces()[..3].iter().sum();
    assert!(
        (left / total - 0.5).abs() < 0.05,
        "left share {}",
        left / total
    );
    // Feet flat: every sensor point within 0.5 mm of the floor, torso upright (< 0.5 deg).
    for p in sim.sensor_positions() {
        assert!(p[2].abs() < 5e-4, "sensor at z = {} m", p[2]);
    }
    let (_, q) = sim.base_pose();
    let tilt = (1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]))
        .clamp(-1.0, 1.0)
        .acos();
    assert!(tilt < 0.5f64.to_radians(), "torso tilt {tilt} rad");
}

#[test]
fn impulse_joints_hold_together_and_track_their_targets() {
    let sim = settle(1.5);
    assert!(
        sim.joint_separation() < 5e-4,
        "{} m",
        sim.joint_separation()
    );
    assert!(
        sim.joint_misalignment() < 5e-3,
        "{} rad",
        sim.joint_misalignment()
    );
    // Static servo error = torque / stiffness; the torques of standing are small.
    for (q, t) in sim.joint_positions().iter().zip(sim.targets()) {
        assert!((q - t).abs() < 0.01, "q {q} target {t}");
    }
    // The multibody has no joint error by construction.
    let mb = Simulation::dany_walker(SimConfig::default()).unwrap();
    assert_eq!(mb.joint_separation(), 0.0);
    assert_eq!(mb.joint_misalignment(), 0.0);
}

#[test]
fn impulse_joints_are_deterministic() {
    let a = settle(0.5);
    let b = settle(0.5);
    assert_eq!(a.joint_positions(), b.joint_positions());
    assert_eq!(a.true_sensor_forces(), b.true_sensor_forces());
    assert_eq!(a.base_pose(), b.base_pose());
}
