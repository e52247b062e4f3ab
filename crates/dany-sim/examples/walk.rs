//! The default robot walks (Figure 5.21), with the balance loop on and off:
//! `cargo run --release -p dany-sim --example walk -- [steps] [step_length_mm]`.

use dany_sim::Simulation;
use dany_sim::controller::{ControlInput, Controller, Imu};
use dany_sim::walk::{WalkController, WalkParams, walk_dany_walker};
use dany_sim::{Floor, SimConfig, TiltAxis};

fn main() -> dany_sim::Result<()> {
    let arg = |i: usize, d: f64| {
        std::env::args()
            .nth(i)
            .and_then(|a| a.parse().ok())
            .unwrap_or(d)
    };
    let mut params = WalkParams::DANY_WALKER;
    params.gait.steps = arg(1, params.gait.steps as f64) as usize;
    params.gait.step_length = arg(2, params.gait.step_length * 1e3) * 1e-3;
    params.gait.hip_height = arg(3, params.gait.hip_height);
    params.gravity_feedforward = arg(4, params.gravity_feedforward);
    params.gait.hip_x_start = arg(5, params.gait.hip_x_start);
    params.gait.hip_x_mid = arg(6, params.gait.hip_x_mid);
    params.gait.hip_x_end = arg(7, params.gait.hip_x_end);
    params.gait.lateral_shift = arg(8, params.gait.lateral_shift);
    for balance in [true, false] {
        let p = WalkParams {
            balance: if balance { params.balance } else { None },
            ..params
        };
        let slope_deg = arg(9, 0.0);
        let config = SimConfig {
            floor: if slope_deg == 0.0 {
                Floor::Flat
            } else {
                Floor::Slope {
                    axis: TiltAxis::X,
                    angle: slope_deg.to_radians(),
                }
            },
            ..SimConfig::default()
        };
        let (r, _) = walk_dany_walker(config, &p, None)?;
        println!(
            "balance {:<5} steps {}/{} distance {:.1}/{:.1} mm drift {:.1} mm fell {} ({:?}) \
             inside {:.1} % worst {:.2} mm (all {:.2}) max phi {:.3} rms {:.2} mm RTF {:.0}",
            if balance { "on" } else { "off" },
            r.steps,
            r.planned_steps,
            r.distance * 1e3,
            r.planned_distance * 1e3,
            r.lateral_drift * 1e3,
            r.fell,
            r.fall_time,
            r.single_support_inside_share * 100.0,
            r.worst_margin * 1e3,
            r.worst_margin_all * 1e3,
            r.max_phi,
            r.zmp_error_rms * 1e3,
            r.real_time_factor
        );
    }
    // The controller tick alone (gait sample, 2 x IK, feed-forward, fuzzy PD), on a
    // synthetic input, over a whole walk.
    let sim = Simulation::dany_walker(SimConfig::default())?;
    let mut c = WalkController::new(params, &sim)?;
    let q = sim.joint_positions().to_vec();
    let targets0 = sim.targets().to_vec();
    let mut targets = targets0.clone();
    let forces = [2.45; 6];
    let cops = [Some([0.025, 0.0]), Some([0.025, 0.0])];
    let n = (params.duration()? / 0.01) as usize;
    let t0 = std::time::Instant::now();
    for k in 0..n {
        let input = ControlInput {
            time: k as f64 * 0.01,
            period: 0.01,
            joint_positions: &q,
            joint_velocities: &q,
            joint_targets: &targets0,
            sensor_forces: &forces,
            sensor_points: &[],
            foot_cop: &cops,
            lateral_total: None,
            zmp: None,
            imu: Imu::default(),
        };
        c.tick(&input, &mut targets)?;
    }
    let per_tick = t0.elapsed().as_secs_f64() / n as f64;
    println!("walk controller tick: {:.2} us ({n} ticks)", per_tick * 1e6);
    Ok(())
}
