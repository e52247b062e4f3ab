//! Steps the standing 3D Dany walker a given number of times, for profilers.
//!
//! Run: `cargo run --release -p dany-sim --example stand_steps -- 1000 [3d|sagittal|frontal]`.
//! Instruction counts per physics step, independent of the machine's load, are the
//! difference of two runs under `valgrind --tool=callgrind` (e.g. 1000 and 500 steps),
//! so that the set-up cancels.

use dany_sim::{HoldPose, PlanarSimulation, Plane, SimConfig, Simulation};

fn main() -> dany_sim::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let steps: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(1000);
    let model = args.get(2).map(String::as_str).unwrap_or("3d");
    let t0 = std::time::Instant::now();
    match model {
        "3d" => {
            let mut sim = Simulation::dany_walker(SimConfig::default())?;
            let mut hold = HoldPose::new(sim.targets().to_vec());
            sim.control_tick(&mut hold, &mut [0.0; 10])?;
            for _ in 0..steps {
                sim.step()?;
            }
        }
        name => {
            let plane = match name {
                "sagittal" => Plane::Sagittal,
                "frontal" => Plane::Frontal,
                other => panic!("model must be 3d, sagittal or frontal, not {other}"),
            };
            let mut sim = PlanarSimulation::dany_walker(plane, SimConfig::default())?;
            let mut hold = HoldPose::new(sim.targets().to_vec());
            sim.control_tick(&mut hold, &mut [0.0; 10])?;
            for _ in 0..steps {
                sim.step()?;
            }
        }
    }
    let dt = t0.elapsed().as_secs_f64();
    println!(
        "{steps} {model} steps in {dt:.3} s: {:.1} us per step",
        1e6 * dt / steps as f64
    );
    Ok(())
}
