//! The sagittal walk controller's tick allocates nothing (a counting global allocator),
//! and neither does the margin measure read after every tick.

mod common;

use dany_sim::SimConfig;
use dany_sim::controller::{ControlInput, Controller, Imu};
use dany_sim::planar::{PlanarSimulation, Plane};
use dany_sim::walk_sagittal::{SagittalWalkController, SagittalWalkParams, sagittal_true_margin};

#[global_allocator]
static GLOBAL: common::Counting = common::Counting;

#[test]
fn sagittal_walk_tick_allocates_nothing() {
    let sim = PlanarSimulation::dany_walker(Plane::Sagittal, SimConfig::default()).unwrap();
    let mut c = SagittalWalkController::new(SagittalWalkParams::DANY_WALKER, &sim).unwrap();
    let q = sim.joint_positions().to_vec();
    let qd = vec![0.0; q.len()];
    let targets0 = sim.targets().to_vec();
    let forces = vec![3.7; 4];
    let points: Vec<[f64; 2]> = vec![[-0.035, 0.0], [0.055, 0.0], [-0.035, 0.0], [0.055, 0.0]];
    let cops = vec![Some([0.01, 0.0]), Some([0.01, 0.0])];
    let mut targets = targets0.clone();
    // 25 s of ticks: the settle, every phase of the walk, and after its end.
    let mut margins = 0.0;
    let n = common::allocations_in(|| {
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
                zmp: Some([0.01, 0.0]),
                imu: Imu::default(),
            };
            c.tick(&input, &mut targets).unwrap();
            margins += sagittal_true_margin(&sim, Some(k % 2)).map_or(0.0, |m| m.1);
        }
    });
    assert_eq!(n, 0, "{n} allocations in 2500 ticks");
    assert!(targets.iter().all(|t| t.is_finite()) && margins.is_finite());
}
