//! Recording a log row (with the per-link world poses) allocates nothing once the log has
//! room reserved: proven with a counting global allocator, for the 3D and planar models.

mod common;

use dany_sim::{PlanarSimulation, Plane, SimConfig, Simulation};

#[global_allocator]
static GLOBAL: common::Counting = common::Counting;

#[test]
fn recording_a_3d_log_row_allocates_nothing() {
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    for _ in 0..20 {
        sim.step().unwrap();
    }
    sim.reserve_log(100);
    let n = common::allocations_in(|| (0..100).for_each(|_| sim.record()));
    assert_eq!(n, 0, "{n} allocations in 100 rows");
    assert_eq!(sim.log().rows(), 100);
    let n = sim.robot().links.len();
    assert_eq!(sim.link_poses().len(), n);
    assert!(sim.log().column("link/left_foot/z").is_some());
}

#[test]
fn recording_a_planar_log_row_allocates_nothing() {
    for plane in [Plane::Sagittal, Plane::Frontal] {
        let mut sim = PlanarSimulation::dany_walker(plane, SimConfig::default()).unwrap();
        for _ in 0..20 {
            sim.step().unwrap();
        }
        sim.reserve_log(100);
        let n = common::allocations_in(|| (0..100).for_each(|_| sim.record()));
        assert_eq!(n, 0, "{plane:?}: {n} allocations in 100 rows");
        assert_eq!(sim.log().rows(), 100);
        assert_eq!(sim.link_poses().len(), sim.robot().links.len());
    }
}
