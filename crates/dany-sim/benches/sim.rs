//! Steps per second of the 3D Dany walker standing at dt = 1 ms, one thread.
//!
//! Run: `cargo bench -p dany-sim --bench sim -- --quick`. Each iteration is one physics
//! step (the reported time per iteration is the inverse of the steps/s).

use criterion::{Criterion, criterion_group, criterion_main};
use dany_sim::world::JointModel;
use dany_sim::{HoldPose, PlanarSimulation, Plane, SimConfig, Simulation};

fn standing(c: &mut Criterion) {
    for iterations in [1usize, 2, 4] {
        let config = SimConfig {
            solver_iterations: iterations,
            ..SimConfig::default()
        };
        let mut sim = Simulation::dany_walker(config).unwrap();
        let mut hold = HoldPose::new(sim.targets().to_vec());
        sim.run(0.3, &mut hold, None).unwrap();
        c.bench_function(&format!("stand_3d_step_dt1ms_iter{iterations}"), |b| {
            b.iter(|| sim.step().unwrap())
        });
    }
    // The same robot joined by impulse joints (maximal coordinates).
    for iterations in [1usize, 2, 4] {
        let config = SimConfig {
            solver_iterations: iterations,
            ..SimConfig::default()
        };
        let mut sim = Simulation::dany_walker_with(config, JointModel::Impulse).unwrap();
        let mut hold = HoldPose::new(sim.targets().to_vec());
        sim.run(0.3, &mut hold, None).unwrap();
        c.bench_function(
            &format!("stand_3d_impulse_step_dt1ms_iter{iterations}"),
            |b| b.iter(|| sim.step().unwrap()),
        );
    }
    // A whole controller tick: 10 physics steps and the hold-pose controller.
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    let mut scratch = vec![0.0; 10];
    c.bench_function("stand_3d_control_tick_10_steps", |b| {
        b.iter(|| {
            sim.control_tick(&mut hold, &mut scratch).unwrap();
            for _ in 0..10 {
                sim.step().unwrap();
            }
        })
    });
}

fn planar(c: &mut Criterion) {
    for plane in [Plane::Sagittal, Plane::Frontal] {
        let mut sim = PlanarSimulation::dany_walker(plane, SimConfig::default()).unwrap();
        let mut hold = HoldPose::new(sim.targets().to_vec());
        sim.run(0.3, &mut hold, None).unwrap();
        c.bench_function(&format!("stand_{}_step_dt1ms", plane.name()), |b| {
            b.iter(|| sim.step().unwrap())
        });
    }
}

criterion_group!(benches, standing, planar);
criterion_main!(benches);
