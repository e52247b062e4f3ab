//! Leg kinematics: FK(IK(x)) = x over the reachable workspace, first-principles FK
//! checks, the knee sign, unreachable targets, link COMs.

use dany_core::Error;
use dany_core::kinematics::*;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

const G: LegGeometry = LegGeometry::DANY_WALKER;

#[test]
fn an_unrolled_sole_is_the_flat_ik_bit_for_bit() {
    let target = Vector3::new(0.01, 0.05, -0.19);
    assert_eq!(
        G.ik(Side::Left, &target).unwrap(),
        G.ik_rolled(Side::Left, &target, 0.0).unwrap()
    );
    assert!(G.ik_rolled(Side::Left, &target, f64::NAN).is_err());
}

#[test]
fn fk_by_hand() {
    // Hip pitch +90°: the straight leg points backward (−x).
    let f = G.fk(
        Side::Left,
        &[0.0, core::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0],
    );
    assert!((f.position - Vector3::new(-0.22, 0.04, 0.0)).norm() < 1e-12);
    // Hip roll +θ swings the leg toward +y.
    let th: f64 = 0.2;
    let f = G.fk(Side::Right, &[th, 0.0, 0.0, 0.0, -th]);
    // Sole flat (ankle roll −θ): the sole is 0.03 m straight under the ankle.
    assert!(
        (f.position - Vector3::new(0.0, -0.04 + 0.19 * th.sin(), -0.19 * th.cos() - 0.03)).norm()
            < 1e-12
    );
    assert!((f.rotation - Matrix3::identity()).norm() < 1e-12);
    // Knee 90°, hip −45°, ankle −45°: by the triangle, a foot under and ahead.
    let q = [
        0.0,
        -core::f64::consts::FRAC_PI_4,
        core::f64::consts::FRAC_PI_2,
        -core::f64::consts::FRAC_PI_4,
        0.0,
    ];
    let f = G.fk(Side::Left, &q);
    let s = core::f64::consts::FRAC_1_SQRT_2 * 0.095;
    // knee at (s, ·, −s); shank turned by +45° net: toward −x and down.
    assert!((f.position - Vector3::new(s - s, 0.04, -s - s - 0.03)).norm() < 1e-12);
    assert!((f.rotation - Matrix3::identity()).norm() < 1e-12);
}

proptest! {
    /// A sole rolled with the floor: the forward kinematics of the answer put the sole at
    /// the target, turned by rot_x(roll) (the foot flat on a floor rolled by that angle).
    #[test]
    fn fk_of_rolled_ik_is_the_rolled_sole(
        right in any::<bool>(),
        x in -0.06f64..0.06, y in -0.03f64..0.03, z in -0.2f64..-0.12,
        roll in -0.6f64..0.6,
    ) {
        let side = if right { Side::Right } else { Side::Left };
        let target = Vector3::new(x, side.sign() * 0.04 + y, z);
        let q = G.ik_rolled(side, &target, roll).unwrap();
        let f = G.fk(side, &q);
        prop_assert!((f.position - target).norm() < 1e-12, "{:?}", f.position - target);
        prop_assert!((f.rotation - rot_x(roll)).norm() < 1e-12);
        // The sum of the roll joints is the sole's roll; the pitch joints cancel.
        prop_assert!((q[HIP_ROLL] + q[ANKLE_ROLL] - roll).abs() < 1e-12);
        prop_assert!((q[HIP_PITCH] + q[KNEE] + q[ANKLE_PITCH]).abs() < 1e-12);
    }

    #[test]
    fn fk_of_ik_is_identity(
        right in any::<bool>(),
        x in -0.12f64..0.12, y in -0.08f64..0.08, z in -0.22f64..-0.05,
    ) {
        let side = if right { Side::Right } else { Side::Left };
        let target = Vector3::new(x, side.sign() * 0.04 + y, z);
        match G.ik(side, &target) {
            Ok(q) => {
                let f = G.fk(side, &q);
                prop_assert!((f.position - target).norm() < 1e-12, "{:?}", f.position - target);
                prop_assert!((f.rotation - Matrix3::identity()).norm() < 1e-12);
                prop_assert!(q[KNEE] >= 0.0);
                // The knee is ahead of the hip-ankle line.
                let pts = G.points(side, &q);
                let (ha, hk) = (pts.ankle - pts.hip, pts.knee - pts.hip);
                let n = (ha.cross(&Vector3::y())).normalize();
                // n = (hip→ankle) × y points forward for a leg hanging down.
                prop_assert!(hk.dot(&n) >= -1e-12);
            }
            Err(Error::Unreachable { distance, max_reach, excess, .. }) => {
                let d = (target + Vector3::new(0.0, 0.0, 0.03) - G.hip_point(side)).norm();
                prop_assert!((d - distance).abs() < 1e-12 && d > max_reach - 1e-12);
                prop_assert!((excess - (d - max_reach)).abs() < 1e-12);
            }
            Err(e) => prop_assert!(false, "{e}"),
        }
    }

    #[test]
    fn ik_of_fk_recovers_angles(
        roll in -0.4f64..0.4, pitch in -0.8f64..0.3, knee in 0.05f64..2.0,
    ) {
        let q = [roll, pitch, knee, -(pitch + knee), -roll];
        let f = G.fk(Side::Left, &q);
        let back = G.ik(Side::Left, &f.position).unwrap();
        for i in 0..5 {
            prop_assert!((back[i] - q[i]).abs() < 1e-9, "joint {i}: {} vs {}", back[i], q[i]);
        }
    }
}

#[test]
fn unreachable_message_says_how_far() {
    let e = G
        .ik(Side::Left, &Vector3::new(0.3, 0.04, -0.2))
        .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("out of reach") && msg.contains("too far"),
        "{msg}"
    );
    // Rounded figures, not the float's last digits.
    assert!(msg.contains("[0.0000, 0.1900] m"), "{msg}");
    // Closer than |thigh − shank| (a leg of unequal links), said so.
    let uneven = LegGeometry::new(0.04, 0.1, 0.06, 0.03).unwrap();
    let msg = uneven
        .ik(Side::Left, &Vector3::new(0.0, 0.04, -0.04))
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("too close") && msg.contains("[0.0400, 0.1600] m"),
        "{msg}"
    );
    assert!(matches!(
        G.ik(Side::Left, &Vector3::new(f64::NAN, 0.0, 0.0)),
        Err(Error::NotFinite { .. })
    ));
    assert!(LegGeometry::new(0.04, -0.1, 0.1, 0.03).is_err());
}

#[test]
fn com_moves_with_the_legs() {
    let m = BipedMassModel::DANY_WALKER;
    let pelvis = Vector3::new(0.1, 0.0, 0.2);
    // Both legs rolled by θ (parallelogram): the leg masses move sideways by l·sinθ·fraction.
    let th: f64 = 0.1;
    let q = [th, 0.0, 0.0, 0.0, -th];
    let c = m.com(&G, &pelvis, &q, &q);
    let leg = 0.2 * 0.0475 + 0.15 * (0.095 + 0.0475) + 0.15 * 0.19; // Σ m·(distance along the leg)
    let want_y = 2.0 * leg * th.sin() / 1.5;
    assert!((c.y - want_y).abs() < 1e-12, "{} vs {want_y}", c.y);
    assert!((c.x - 0.1).abs() < 1e-12);
    assert!(m.validate().is_ok());
    let bad = BipedMassModel {
        thigh_com: 1.5,
        ..m
    };
    assert!(matches!(
        bad.validate(),
        Err(Error::OutOfRange {
            parameter: "thigh_com",
            ..
        })
    ));
}

#[test]
fn a_gait_out_of_reach_is_found_before_it_is_walked() {
    use dany_core::kinematics::check_gait_reach;
    use dany_core::trajectory::{Gait, GaitParams};
    let ok = GaitParams {
        hip_height: 0.19,
        lateral_shift: 1.5,
        ..GaitParams::default()
    };
    check_gait_reach(&Gait::new(ok).unwrap(), &G).unwrap();
    // The pelvis 0.5 m up: 0.47 m from hip to ankle, the leg reaches 0.19 m.
    let tall = Gait::new(GaitParams {
        hip_height: 0.5,
        ..ok
    })
    .unwrap();
    let msg = check_gait_reach(&tall, &G).unwrap_err().to_string();
    assert!(
        msg.contains("hip_height") && msg.contains("0.2800 m too far"),
        "{msg}"
    );
    // A 0.3 m step: reachable standing, not at the end of the first step.
    let long = Gait::new(GaitParams {
        step_length: 0.3,
        ..ok
    })
    .unwrap();
    let e = check_gait_reach(&long, &G).unwrap_err();
    assert!(matches!(e, Error::Unreachable { .. }), "{e}");
    assert!(dany_core::kinematics::gait_pose(&long, &G, 0.0).is_ok());
}
