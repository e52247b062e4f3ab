//! The walk controller's tick allocates nothing (a counting global allocator).

mod common;

use dany_sim::controller::{ControlInput, Controller, Imu};
use dany_sim::walk::{WalkController, WalkParams};
use dany_sim::{SimConfig, Simulation};

#[global_allocator]
static GLOBAL: common::Counting = common::Counting;

#[test]
fn walk_tick_allocates_nothing() {
    let sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let mut c = WalkController::new(WalkParams::DANY_WALKER, &sim).unwrap();
    let q = sim.joint_positions().to_vec();
    let qd = vec![0.0; q.len()];
    let targets0 = sim.targets().to_vec();
    let forces = vec![2.45; 6];
    let points: Vec<[f64; 2]> = vec![
        [-0.035, 0.0],
        [0.055, 0.025],
        [0.055, -0.025],
        [-0.035, 0.0],
        [0.055, -0.025],
        [0.055, 0.025],
    ];
    let cops = vec![Some([0.025, 0.0]), Some([0.025, 0.0])];
    let mut targets = targets0.clone();
    let n = common::allocations_in(|| {
        // 25 s of ticks: settle, every phase of the walk, and after its end.
        for k in 0..2500 {
            let input = ControlInput {
                time: k as f64 * 0.01,
                period: 0.01,
                joint_positions: &q,
                joint_velocities: &qd,
                joint_targets: &targets0,
                sensor_forces: &forces,
                sensor_points: &points,
                foot_cop: &cops,
                lateral_total: Some(0.0),
                zmp: Some([0.025, 0.0]),
                imu: Imu::default(),
            };
            c.tick(&input, &mut targets).unwrap();
        }
    });
    assert_eq!(n, 0, "{n} allocations in 2500 ticks");
    assert!(targets.iter().all(|t| t.is_finite()));
}
