//! The dynamic walk (preview control of the ZMP) on the default robot:
//!
//! `cargo run --release -p dany-sim --example walk_preview -- [speed m/s] [step mm] [steps]`
//!
//! Environment: `DIR=forward|backward|left|right`, `GU` (the lateral fuzzy PD on, with
//! this Gu), `KF=0` (foot force control off), `LEAD` target lead [s], `DS` double-support
//! share of the step [-], `H` swing apex [m], `HIP` hip height [m], `ZX` ZMP ahead of the
//! ankle [m], `STATIC=1` (the chapter's static feed-forward instead of the planned ground
//! force), `PUSH=1` (the largest push survived at mid single support, each way, against the
//! chapter's gait), `DIAG=1` (the true ZMP and COM against the plan, per tenth of a step).

use dany_core::fuzzy::FuzzyPdParams;
use dany_core::kinematics::Side;
use dany_core::trajectory::PreviewGaitParams;
use dany_sim::SimConfig;
use dany_sim::Simulation;
use dany_sim::walk::{
    Plan, PushDirection, WalkController, WalkParams, WalkPattern, WalkPush, fastest_preview_walk,
    largest_walk_push, walk_dany_walker,
};

fn env(name: &str) -> Option<f64> {
    std::env::var(name).ok().and_then(|v| v.parse().ok())
}

fn main() -> dany_sim::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let speed: f64 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(0.08);
    let step_mm: f64 = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(40.0);
    let steps: usize = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(20);
    let dir = std::env::var("DIR").unwrap_or_else(|_| "forward".into());
    let mut p = PreviewGaitParams {
        steps,
        ..PreviewGaitParams::DANY_WALKER
    };
    if let Some(v) = env("DS") {
        p.double_support = v * p.step_time;
    }
    if let Some(v) = env("H") {
        p.swing_height = v;
    }
    if let Some(v) = env("HIP") {
        p.hip_height = v;
    }
    if let Some(v) = env("ZX") {
        p.zmp_forward = v;
    }
    p.step_length = step_mm * 1e-3;
    let mut p = p.at_speed(speed)?;
    match dir.as_str() {
        "backward" => p.step_length = -p.step_length.abs(),
        "left" | "right" => {
            p.lateral_step = if dir == "left" { 1.0 } else { -1.0 } * p.step_length.abs();
            p.first_stance = if dir == "left" {
                Side::Right
            } else {
                Side::Left
            };
            p.step_length = 0.0;
        }
        _ => {}
    }
    let mut params = WalkParams {
        pattern: WalkPattern::Preview(p),
        ..WalkParams::DANY_WALKER_PREVIEW
    };
    if let Some(gu) = env("GU") {
        params.balance = dany_sim::balance::BalanceLaw::FuzzyPd(FuzzyPdParams {
            gu,
            inc: gu / 10.0,
            ..WalkParams::DANY_WALKER_BALANCE
        });
    }
    if let Some(v) = env("LEAD") {
        params.target_lead = v;
    }
    if env("KF") == Some(0.0) {
        params.force_control = None;
    }
    if env("STATIC") == Some(1.0) {
        params.planned_ground_force = false;
    }
    println!(
        "{dir}: L = {:.1} mm, lateral {:.1} mm, T = {:.3} s (double support {:.3} s), {} steps",
        p.step_length * 1e3,
        p.lateral_step * 1e3,
        p.step_time,
        p.double_support,
        p.steps
    );
    if std::env::var("PUSH").is_ok() {
        // The largest 50 ms push at mid single support of the middle step, each way
        // (the first fall of a scan, bisected to 0.01 N·s), this walk against the chapter's cubic gait.
        let step = p.steps / 2;
        let mass = dany_sim::Robot::dany_walker()?.total_mass();
        for dir in [
            PushDirection::Left,
            PushDirection::Right,
            PushDirection::Forward,
            PushDirection::Backward,
        ] {
            for (name, walk) in [("preview", &params), ("cubic", &WalkParams::DANY_WALKER)] {
                let k = if name == "cubic" { 2 } else { step };
                let push = WalkPush::at_mid_single_support(0.0, dir, k, walk)?;
                let lim = largest_walk_push(&SimConfig::default(), walk, &push, (0.0, 1.5, 0.01))?;
                println!(
                    "{name:>7} walk, push {dir:?} at mid single support of step {k}: survives {:.2} N·s \
                     (Δv {:.3} m/s), falls at {:.2} N·s ({} runs)",
                    lim.survived,
                    lim.survived / mass,
                    lim.fell,
                    lim.runs
                );
            }
        }
        return Ok(());
    }
    if std::env::var("FASTEST").is_ok() {
        let lim = fastest_preview_walk(
            &SimConfig::default(),
            &params,
            (p.speed().abs(), p.step_length.abs() / 0.25, 0.002),
        )?;
        if !lim.survived_low {
            println!(
                "the start speed {:.3} m/s does not meet the criterion",
                p.speed().abs()
            );
            return Ok(());
        }
        println!(
            "fastest speed meeting the criterion at L = {:.0} mm: {:.3} m/s (fails at {:.3}; {} runs)",
            p.step_length.abs() * 1e3,
            lim.survived,
            lim.fell,
            lim.runs
        );
        return Ok(());
    }
    if std::env::var("DIAG").is_ok() {
        return diagnose(&params);
    }
    let (r, sim) = walk_dany_walker(SimConfig::default(), &params, None)?;
    let names = sim.joint_names();
    println!(
        "peak joint speed {:.0} % of its limit ({}), peak torque {:.0} % ({})",
        r.peak_speed_use * 100.0,
        names[r.peak_speed_joint],
        r.peak_torque_use * 100.0,
        names[r.peak_torque_joint]
    );
    println!(
        "steps {}/{}, distance {:.1} mm of {:.1} (lateral {:.1} of {:.1}), fell {:?}, \
         inside {:.1} %, worst {:.2} mm, max phi {:.3}, rms {:.2} mm, {:.0}x real time",
        r.steps,
        r.planned_steps,
        r.distance * 1e3,
        r.planned_distance * 1e3,
        r.lateral_drift * 1e3,
        r.planned_lateral * 1e3,
        r.fall_time,
        r.single_support_inside_share * 100.0,
        r.worst_margin * 1e3,
        r.max_phi,
        r.zmp_error_rms * 1e3,
        r.real_time_factor
    );
    Ok(())
}

/// Per tenth of a step: the mean true ZMP and COM minus the plan's, in [mm].
fn diagnose(params: &WalkParams) -> dany_sim::Result<()> {
    let mut sim = Simulation::dany_walker(SimConfig::default())?;
    let mut c = WalkController::new(*params, &sim)?;
    let period = sim.config().control_period;
    let end = params.duration()?;
    let Plan::Preview(g) = c.plan().clone() else {
        return Ok(());
    };
    let mut acc = vec![[0.0f64; 5]; 10];
    let mut row = 0;
    while sim.time() < end {
        sim.run(period, &mut c, None)?;
        let t = c.gait_time(sim.time());
        if t < g.step_start(2) || t > g.step_start(g.params().steps - 1) {
            continue;
        }
        let s = g.sample(t);
        let k = s.step.unwrap_or(0);
        let tau = t - g.step_start(k);
        let bin = ((tau / g.params().step_time * 10.0) as usize).min(9);
        let side = if k % 2 == 0 { 1.0 } else { -1.0 };
        let foot_link = sim.robot().feet[if side > 0.0 { 0 } else { 1 }].link;
        let f = sim.link_pose(foot_link);
        let planned = if side > 0.0 {
            s.left_foot
        } else {
            s.right_foot
        };
        let (fx, fy) = (f[0] - planned.x, f[1] - planned.y);
        let z = sim.true_zmp().unwrap_or([f64::NAN; 2]);
        let z = [z[0] - fx, z[1] - fy];
        let com = sim.com();
        let com = [com[0] - fx, com[1] - fy];
        let pc = g.com(t)[0];
        if k == 6 && std::env::var("TICKS").is_ok() {
            let swing = sim.true_foot_load(if side > 0.0 { 1 } else { 0 });
            let stance = sim.true_foot_load(if side > 0.0 { 0 } else { 1 });
            println!(
                "tau {tau:.2} {:?} zmp {:>6.1} {:>6.1} ref {:>6.1} {:>6.1} load st {stance:.1} sw {swing:.1} margin {:.1}",
                s.phase,
                z[0] * 1e3,
                z[1] * 1e3,
                s.zmp_ref.x * 1e3,
                s.zmp_ref.y * 1e3,
                sim.true_support_margin(None).unwrap_or(f64::NAN) * 1e3
            );
        }
        let a = &mut acc[bin];
        a[0] += z[0] - s.zmp_ref.x;
        a[1] += side * (z[1] - s.zmp_ref.y);
        a[2] += com[0] - pc.x;
        a[3] += side * (com[1] - pc.y);
        a[4] += 1.0;
        row += 1;
        if sim.fallen() {
            println!("fell at {t:.2}");
            break;
        }
    }
    println!(
        "relative to the stance foot; {row} ticks; bin: zmp dx, dy (toward the swing side: -), com dx, dy [mm]"
    );
    for (i, a) in acc.iter().enumerate() {
        let n = a[4].max(1.0);
        println!(
            "{:>3.1}: {:>6.1} {:>6.1} | {:>6.1} {:>6.1}",
            i as f64 / 10.0,
            a[0] / n * 1e3,
            a[1] / n * 1e3,
            a[2] / n * 1e3,
            a[3] / n * 1e3
        );
    }
    Ok(())
}
