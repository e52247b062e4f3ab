//! The step adjustment of the dynamic walk against 50 ms pushes at mid single support:
//! `cargo run --release -p dany-sim --example push_walk -- [steps]` (default 20 steps of
//! the preview walk at 8 cm/s, the push in the middle step's single support).
//!
//! For each direction (left and right are outward and inward of the stance foot), with
//! and without the step adjustment ([`dany_sim::recovery`], [`WalkParams::recovery`]),
//! impulses every 0.02 N·s from 0.02 N·s: printed are the first fall of the scan (the
//! largest impulse below which every walk stood), the map of the scan (`+` stands, `.`
//! falls, `s` stands with a step taken) and the step of the largest impulse stood.
//! Deterministic. The step's settings: as `push_step` (`T`, `H`, `SINK`, `CROUCH`, `TRIG`,
//! `T2`, `HZ`, `MAXSTEP`, `OVER`, `TDA`, `WALKX`, from
//! [`dany_sim::recovery::RecoveryStepParams::DANY_WALKER_WALKING`]); `MAX` the scan's end
//! \[N·s\] (0.8); `ONLY=DIR` one direction; `NOBASE=1` without the runs without the
//! adjustment; `SPEED` the preview walk's speed \[m/s\] at its 4 cm steps (0.08); `CUBIC=1`
//! the chapter's cubic gait instead; `AT=impulse DIR=dir` prints one pushed walk tick by
//! tick instead.

#[path = "common/tuned.rs"]
mod tuned;

use dany_core::trajectory::PreviewGaitParams;
use dany_sim::SimConfig;
use dany_sim::walk::{PushDirection, WalkParams, WalkPattern, WalkPush, walk_dany_walker_pushed};

/// The walking settings with the environment's overrides.
fn walking() -> dany_sim::recovery::RecoveryStepParams {
    tuned::tuned_from(dany_sim::recovery::RecoveryStepParams::DANY_WALKER_WALKING)
}

fn main() -> dany_sim::Result<()> {
    let steps: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(20);
    let max: f64 = std::env::var("MAX")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0.8);
    let speed: Option<f64> = std::env::var("SPEED").ok().and_then(|v| v.parse().ok());
    let gait = PreviewGaitParams {
        steps,
        ..PreviewGaitParams::DANY_WALKER
    };
    let gait = match speed {
        Some(v) => gait.at_speed(v)?,
        None => gait,
    };
    let base = if std::env::var("CUBIC").is_ok() {
        WalkParams {
            gait: dany_core::trajectory::GaitParams {
                steps,
                ..WalkParams::DANY_WALKER.gait
            },
            ..WalkParams::DANY_WALKER
        }
    } else {
        WalkParams {
            pattern: WalkPattern::Preview(gait),
            ..WalkParams::DANY_WALKER_PREVIEW
        }
    };
    let mass = dany_sim::Robot::dany_walker()?.total_mass();
    let k = steps / 2;
    if let Ok(at) = std::env::var("AT") {
        let impulse: f64 = at.parse().unwrap_or(0.3);
        let dir = PushDirection::named(&std::env::var("DIR").unwrap_or_else(|_| "left".into()))?;
        return trace(&base, impulse, dir, k);
    }
    let name = match base.pattern {
        WalkPattern::Preview(g) => format!("preview walk at {:.1} cm/s", 100.0 * g.speed()),
        WalkPattern::Cubic => "the chapter's cubic gait".into(),
    };
    println!("{name}, {steps} steps, 50 ms push at mid single support of step {k}");
    println!(
        "| direction | step adjustment | stands up to [N·s] | Δv [m/s] | scan (every 0.02) | step at the limit (x, y) [mm] |"
    );
    println!("|---|---|---|---|---|---|");
    for dir in [
        PushDirection::Left,
        PushDirection::Right,
        PushDirection::Forward,
        PushDirection::Backward,
    ] {
        let only = std::env::var("ONLY").ok();
        if only.is_some_and(|o| PushDirection::named(&o).ok() != Some(dir)) {
            continue;
        }
        let base_too = std::env::var("NOBASE").is_err();
        for adjust in [false, true] {
            if !adjust && !base_too {
                continue;
            }
            let params = WalkParams {
                recovery: adjust.then(walking),
                ..base
            };
            let mut first_fall = None;
            let mut map = String::new();
            let mut last_step = None;
            let n = (max / 0.02).round() as usize;
            for i in 1..=n {
                let impulse = 0.02 * i as f64;
                let push = WalkPush::at_mid_single_support(impulse, dir, k, &params)?;
                let (r, _) =
                    walk_dany_walker_pushed(SimConfig::default(), &params, Some(&push), None)?;
                if r.fell && first_fall.is_none() {
                    first_fall = Some(impulse);
                }
                if !r.fell && first_fall.is_none() {
                    last_step = r.recovery_step;
                }
                map.push(match (r.fell, r.recovery_step.is_some()) {
                    (true, _) => '.',
                    (false, true) => 's',
                    (false, false) => '+',
                });
            }
            let up_to = first_fall.map_or(max, |f| f - 0.02);
            let step = last_step.map_or("-".into(), |s| {
                format!("{:.0}, {:.0}", s.length * 1e3, s.lateral * 1e3)
            });
            println!(
                "| {dir:?} | {} | {up_to:.2} | {:.2} | `{map}` | {step} |",
                if adjust { "yes" } else { "no" },
                up_to / mass
            );
        }
    }
    Ok(())
}

/// One pushed walk with the step adjustment, every tick from the push to 3 s after it:
/// time, phase, the estimate (COM, capture point) against the simulator's COM.
fn trace(base: &WalkParams, impulse: f64, dir: PushDirection, k: usize) -> dany_sim::Result<()> {
    use dany_sim::Controller;
    let params = WalkParams {
        recovery: Some(walking()),
        ..*base
    };
    let mut sim = dany_sim::Simulation::dany_walker(SimConfig::default())?;
    let push = WalkPush::at_mid_single_support(impulse, dir, k, &params)?;
    push.schedule(&mut sim, &params)?;
    let mut c = dany_sim::walk::WalkController::new(params, &sim)?;
    c.reset();
    let period = sim.config().control_period;
    let end = params.duration()?;
    while sim.time() < end {
        let stats = sim.run(period, &mut c, None)?;
        let t = c.gait_time(sim.time());
        if t < push.at - 0.02 || t > push.at + 3.0 {
            continue;
        }
        let r = c.recovery_step().expect("on");
        let e = r.estimate();
        let com = sim.com();
        let (lf, rf) = (
            sim.link_pose(sim.robot().feet[0].link),
            sim.link_pose(sim.robot().feet[1].link),
        );
        println!(
            "t {:.3} {:?} rec {} com ({:.1} {:.1}) vel ({:.0} {:.0}) xi ({:.1} {:.1}) heel-toe ({:.1} {:.1}) aim ({:.0} {:.0}) swing-stance ({:.0} {:.0}) true com ({:.1} {:.1} {:.1}) fell {}",
            t - push.at,
            r.phase(),
            c.recovering(),
            e.com.x * 1e3,
            e.com.y * 1e3,
            e.com_velocity.x * 1e3,
            e.com_velocity.y * 1e3,
            e.capture_point.x * 1e3,
            e.capture_point.y * 1e3,
            e.heel_toe[0] * 1e3,
            e.heel_toe[1] * 1e3,
            e.aim.x * 1e3,
            e.aim.y * 1e3,
            (rf[0] - lf[0]) * 1e3,
            (rf[1] - lf[1]) * 1e3,
            com[0] * 1e3,
            com[1] * 1e3,
            com[2] * 1e3,
            stats.fell
        );
        if stats.fell {
            break;
        }
    }
    println!("step {:?}", c.recovery_step().and_then(|r| r.step_taken()));
    Ok(())
}
