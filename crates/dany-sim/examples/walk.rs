//! The default robot walks (Figure 5.21), with the balance loop on and off, on the flat
//! floor and under the disturbances of issue 5 (pushes, sensor noise, dead sensors,
//! slopes, a slowly tilting floor):
//!
//! `cargo run --release -p dany-sim --example walk -- [scenario] [steps]`
//!
//! with `scenario` one of `flat` (default), `noise`, `dead`, `slope-x`, `slope-y`, `tilt`,
//! `push` (the largest lateral push survived in mid single support, both directions),
//! `all` (every one of them), `tick` (the controller tick alone).

use dany_sim::controller::{ControlInput, Controller, Imu};
use dany_sim::walk::{
    PushDirection, WalkParams, WalkPush, largest_walk_push, tilting_floor, walk_dany_walker,
};
use dany_sim::{Floor, SensorModel, SimConfig, Simulation, TiltAxis};

fn line(name: &str, balance: bool, r: &dany_sim::walk::WalkReport) {
    println!(
        "| {name:<22} | {:<3} | {:>2}/{:<2} | {:>5.1} | {:<5} | {:>5.1} % | {:>6.2} | {:>6.3} | {:>5.2} | {:>3.0} |",
        if balance { "on" } else { "off" },
        r.steps,
        r.planned_steps,
        r.distance * 1e3,
        if r.fell {
            format!("{:.1}s", r.fall_time.unwrap_or(r.sim_time))
        } else {
            "no".into()
        },
        r.single_support_inside_share * 100.0,
        r.worst_margin * 1e3,
        r.max_phi,
        r.zmp_error_rms * 1e3,
        r.real_time_factor
    );
}

fn scenario(name: &str, params: &WalkParams) -> dany_sim::Result<Option<SimConfig>> {
    let base = SimConfig::default();
    let deg = |d: f64| d.to_radians();
    Ok(Some(match name {
        "flat" => base,
        "noise" => SimConfig {
            sensor: SensorModel {
                noise_std: 2.0,
                ..SensorModel::default()
            },
            ..base
        },
        "dead" => SimConfig {
            // One toe sensor per foot, the outer one: the worst for the lateral CoP.
            sensor: SensorModel {
                dead: vec![1, 4],
                ..SensorModel::default()
            },
            ..base
        },
        "dead-heel" => SimConfig {
            sensor: SensorModel {
                dead: vec![0, 3],
                ..SensorModel::default()
            },
            ..base
        },
        "slope-x" => SimConfig {
            floor: Floor::Slope {
                axis: TiltAxis::X,
                angle: deg(3.0),
            },
            ..base
        },
        "slope-y" => SimConfig {
            floor: Floor::Slope {
                axis: TiltAxis::Y,
                angle: deg(3.0),
            },
            ..base
        },
        "tilt" => SimConfig {
            floor: tilting_floor(TiltAxis::X, deg(3.0), deg(0.5), params.settle + 1.0)?,
            ..base
        },
        _ => return Ok(None),
    }))
}

fn main() -> dany_sim::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map(String::as_str).unwrap_or("flat");
    let mut params = WalkParams::DANY_WALKER;
    if let Some(n) = args.get(2).and_then(|a| a.parse().ok()) {
        params.gait.steps = n;
    }
    let off = WalkParams {
        balance: dany_sim::balance::BalanceLaw::Off,
        ..params
    };
    let names: Vec<&str> = if which == "all" {
        vec![
            "flat",
            "noise",
            "dead",
            "dead-heel",
            "slope-x",
            "slope-y",
            "tilt",
            "push",
        ]
    } else {
        vec![which]
    };
    println!(
        "| scenario               | bal | steps | dist mm | fell | inside | worst mm | max phi | rms mm | RTF |"
    );
    for name in names {
        if name == "push" {
            for dir in [PushDirection::Left, PushDirection::Right] {
                for (p, on) in [(&params, true), (&off, false)] {
                    let push = WalkPush::mid_single_support(0.0, dir, 2, &p.gait)?;
                    let lim = largest_walk_push(&SimConfig::default(), p, &push, (0.0, 1.5, 0.01))?;
                    println!(
                        "push {dir:?} at mid single support of step 2 (left stance), balance {}: \
                         survives {:.2} N·s, falls at {:.2} N·s ({} runs)",
                        if on { "on" } else { "off" },
                        lim.survived,
                        lim.fell,
                        lim.runs
                    );
                }
            }
            continue;
        }
        if name == "tick" {
            tick(&params)?;
            continue;
        }
        let Some(config) = scenario(name, &params)? else {
            eprintln!("unknown scenario {name}");
            continue;
        };
        for (p, on) in [(&params, true), (&off, false)] {
            let (r, _) = walk_dany_walker(config.clone(), p, None)?;
            line(name, on, &r);
        }
    }
    Ok(())
}

/// The controller tick alone (gait sample, 2 x IK, feed-forward, fuzzy PD), on a
/// synthetic input, over a whole walk.
fn tick(params: &WalkParams) -> dany_sim::Result<()> {
    let sim = Simulation::dany_walker(SimConfig::default())?;
    let mut c = dany_sim::walk::WalkController::new(*params, &sim)?;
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
