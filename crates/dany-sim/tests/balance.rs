//! The balance loop on a tilting floor (Figure 5.15): physical outcomes.

use dany_core::fuzzy::FuzzyPdParams;
use dany_sim::balance::{
    BalanceController, BalanceLaw, BalanceReport, LateralSignal, RollJoints, TiltScenario,
    run_balance,
};
use dany_sim::{Floor, SimConfig, Simulation, TiltAxis};

/// Fuzzy PD gains for the default robot's stiff servos (Gu lower than the soft-servo
/// prototype's 0.006 of DESIGN.md section 8).
const GAINS: FuzzyPdParams = FuzzyPdParams {
    gu: 0.003,
    inc: 0.00025,
    ..FuzzyPdParams::DANY_WALKER
};

fn tilt(law: BalanceLaw, deg: f64) -> BalanceReport {
    let scenario = TiltScenario {
        angle: deg.to_radians(),
        ramp: 1.0,
        hold: 1.0,
        settle: 0.3,
    };
    let (times, angles) = scenario.profile();
    let config = SimConfig {
        floor: Floor::Tilt {
            axis: TiltAxis::X,
            times,
            angles,
        },
        ..SimConfig::default()
    };
    let mut sim = Simulation::dany_walker(config).unwrap();
    let joints = RollJoints::find(&sim.joint_names()).unwrap();
    let home = sim.targets().to_vec();
    let signal = LateralSignal::combined_for(&sim);
    let mut c = BalanceController::new(law, joints, signal, &home, 0.5).unwrap();
    run_balance(&mut sim, &mut c, scenario.duration()).unwrap()
}

#[test]
fn fuzzy_pd_keeps_the_zmp_closer_to_the_middle_than_held_joints_on_a_10_degree_tilt() {
    let off = tilt(BalanceLaw::Off, 10.0);
    let fuzzy = tilt(BalanceLaw::FuzzyPd(GAINS), 10.0);
    assert!(!fuzzy.fell, "{fuzzy:?}");
    assert!(fuzzy.inside_share > 0.99, "{fuzzy:?}");
    assert!(
        fuzzy.zmp_error_rms < 0.85 * off.zmp_error_rms,
        "fuzzy {fuzzy:?}\noff {off:?}"
    );
    assert!(
        fuzzy.min_margin > off.min_margin,
        "fuzzy {fuzzy:?}\noff {off:?}"
    );
    assert!(fuzzy.max_phi > 0.05 && fuzzy.max_phi <= 0.5);
}

#[test]
fn fuzzy_pd_outlasts_held_joints_on_a_15_degree_tilt() {
    let off = tilt(BalanceLaw::Off, 15.0);
    let fuzzy = tilt(BalanceLaw::FuzzyPd(GAINS), 15.0);
    assert!(off.fell, "{off:?}");
    assert!(fuzzy.time > off.time + 1.5, "fuzzy {fuzzy:?}\noff {off:?}");
}

#[test]
fn a_positive_correction_moves_the_centre_of_pressure_right() {
    // phi > 0 (hip roll +, ankle roll -) shifts the pelvis toward -y: the measured
    // lateral CoP must move toward -y. This fixes the sign of the loop.
    let measure = |phi: f64| {
        let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
        let joints = RollJoints::find(&sim.joint_names()).unwrap();
        let home = sim.targets().to_vec();
        let signal = LateralSignal::combined_for(&sim);
        let mut t = home.clone();
        for leg in 0..2 {
            t[joints.hip[leg]] += phi;
            t[joints.ankle[leg]] -= phi;
        }
        sim.set_targets(&t).unwrap();
        let mut hold = dany_sim::controller::HoldPose::new(t);
        sim.run(1.5, &mut hold, None).unwrap();
        let LateralSignal::CombinedCop { sensor_y } = signal else {
            unreachable!()
        };
        dany_core::zmp::centre_of_pressure(sim.sensor_forces(), &sensor_y, 0.1).unwrap()
    };
    let (minus, zero, plus) = (measure(-0.1), measure(0.0), measure(0.1));
    assert!(zero.abs() < 2e-3, "{zero}");
    assert!(
        plus < zero - 3e-3 && minus > zero + 3e-3,
        "{minus} {zero} {plus}"
    );
}
