//! The 3D and sagittal walk controllers' ticks allocate nothing (a counting global
//! allocator), and neither does the sagittal margin read after every tick.

mod common;

use dany_sim::controller::{ControlInput, Controller, Imu};
use dany_sim::planar::{PlanarSimulation, Plane};
use dany_sim::walk::{WalkController, WalkParams};
use dany_sim::walk_sagittal::{SagittalWalkController, SagittalWalkParams, sagittal_true_margin};
use dany_sim::{SimConfig, Simulation};

#[global_allocator]
static GLOBAL: common::Counting = common::Counting;

/// A robot standing still on its sensors, as a controller sees it.
struct Standing {
    q: Vec<f64>,
    targets: Vec<f64>,
    forces: Vec<f64>,
    points: Vec<[f64; 2]>,
    cop: [f64; 2],
}

impl Standing {
    /// Allocations in 2500 ticks of 10 ms (25 s: the settle, every phase of the walk, and
    /// after its end) of `tick`, given the input, the targets to write and the tick index.
    fn allocations_in_ticks(
        &self,
        mut tick: impl FnMut(&ControlInput<'_>, &mut [f64], usize),
    ) -> usize {
        let qd = vec![0.0; self.q.len()];
        let cops = vec![Some(self.cop), Some(self.cop)];
        let mut targets = self.targets.clone();
        let n = common::allocations_in(|| {
            for k in 0..2500 {
                let input = ControlInput {
                    time: k as f64 * 0.01,
                    period: 0.01,
                    joint_positions: &self.q,
                    joint_velocities: &qd,
                    joint_targets: &self.targets,
                    sensor_forces: &self.forces,
                    sensor_points: &self.points,
                    foot_cop: &cops,
                    lateral_total: Some(0.0),
                    zmp: Some(self.cop),
                    imu: Imu::default(),
                };
                tick(&input, &mut targets, k);
            }
        });
        assert!(targets.iter().all(|t| t.is_finite()));
        n
    }
}

#[test]
fn walk_tick_allocates_nothing() {
    for params in [WalkParams::DANY_WALKER, WalkParams::DANY_WALKER_PREVIEW] {
        walk_tick_of(params);
    }
}

#[test]
fn a_walk_with_the_step_adjustment_allocates_nothing_through_its_step() {
    // A trigger margin that takes the first single support for a push: the watch, the
    // swing, the settle and the standing after it all run in the 2500 ticks.
    let params = WalkParams {
        recovery: Some(dany_sim::recovery::RecoveryStepParams {
            trigger_margin: -0.05,
            ..dany_sim::recovery::RecoveryStepParams::DANY_WALKER_WALKING
        }),
        ..WalkParams::DANY_WALKER_PREVIEW
    };
    let c = walk_tick_of(params);
    assert!(c.recovering());
    let r = c.recovery_step().unwrap();
    // (The margin takes every standing tick for a push too: it steps again and again.)
    assert!(r.steps() >= 1, "{:?}", r.phase());
}

/// The cubic walk and the preview walk (its plan is made once, in `new`): the controller
/// after its ticks.
fn walk_tick_of(params: WalkParams) -> WalkController {
    let sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let mut c = WalkController::new(params, &sim).unwrap();
    let standing = Standing {
        q: sim.joint_positions().to_vec(),
        targets: sim.targets().to_vec(),
        forces: vec![2.45; 6],
        points: vec![
            [-0.035, 0.0],
            [0.055, 0.025],
            [0.055, -0.025],
            [-0.035, 0.0],
            [0.055, -0.025],
            [0.055, 0.025],
        ],
        cop: [0.025, 0.0],
    };
    let n = standing.allocations_in_ticks(|input, targets, _| c.tick(input, targets).unwrap());
    assert_eq!(n, 0, "{n} allocations in 2500 ticks");
    c
}

#[test]
fn sagittal_walk_tick_allocates_nothing() {
    let sim = PlanarSimulation::dany_walker(Plane::Sagittal, SimConfig::default()).unwrap();
    let mut c = SagittalWalkController::new(SagittalWalkParams::DANY_WALKER, &sim).unwrap();
    let standing = Standing {
        q: sim.joint_positions().to_vec(),
        targets: sim.targets().to_vec(),
        forces: vec![3.7; 4],
        points: vec![[-0.035, 0.0], [0.055, 0.0], [-0.035, 0.0], [0.055, 0.0]],
        cop: [0.01, 0.0],
    };
    let mut margins = 0.0;
    let n = standing.allocations_in_ticks(|input, targets, k| {
        c.tick(input, targets).unwrap();
        margins += sagittal_true_margin(&sim, Some(k % 2)).map_or(0.0, |m| m.1);
    });
    assert_eq!(n, 0, "{n} allocations in 2500 ticks");
    assert!(margins.is_finite());
}
