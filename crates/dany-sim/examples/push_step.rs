//! The recovery step from standing against 50 ms pushes on the pelvis, forward and
//! backward: `cargo run --release -p dany-sim --example push_step -- [law]` (law: off,
//! fuzzy_pd or pid; default off, held joints).
//!
//! For each direction, with and without the recovery step ([`dany_sim::recovery`]),
//! impulses from 0.02 to 1.2 N·s every 0.02 N·s, each watched for 2 s after the push:
//! printed are the first fall of the scan (the largest impulse below which everything
//! stood) and the map of the scan from 0.3 N·s on, every 0.04 N·s (`+` stands, `.`
//! falls). Deterministic (no sensor noise, fixed seed).
//!
//! The step's settings can be changed for a scan of them, each from
//! [`RecoveryStepParams::DANY_WALKER`]: `T` swing time \[s\], `H` clearance \[m\], `SINK`
//! \[m\], `CROUCH` \[rad\], `TRIG` trigger margin \[m\], `T2` settle time \[s\], `HZ` settle
//! height \[m\], `MAXSTEP` \[m\], `OVER` overshoot \[m\], `TDA` touch-down share \[-\]
//! (e.g. `T=0.14 H=0.02 cargo run ...`).

use dany_sim::SimConfig;
use dany_sim::balance::{BalanceSpec, PushScenario, run_push_along};
#[path = "common/tuned.rs"]
mod tuned;
use dany_sim::recovery::RecoveryStepParams;

fn main() -> dany_sim::Result<()> {
    let law = std::env::args().nth(1).unwrap_or_else(|| "off".into());
    let base = SimConfig::default();
    let mass = dany_sim::Simulation::dany_walker(base.clone())?
        .robot()
        .total_mass();
    println!("50 ms pushes on the pelvis, standing, law {law} (robot {mass:.3} kg)");
    println!(
        "| direction | recovery step | stands up to [N·s] | Δv [m/s] | scan 0.30..1.18 (every 0.04) |"
    );
    println!("|---|---|---|---|---|");
    for (name, d) in [("forward", [1.0, 0.0]), ("backward", [-1.0, 0.0])] {
        for step in [false, true] {
            let spec = BalanceSpec {
                recovery: step.then(|| tuned::tuned_from(RecoveryStepParams::DANY_WALKER)),
                ..BalanceSpec::named(&law)?
            };
            let mut first_fall = None;
            let mut map = String::new();
            for i in 1..=60 {
                let impulse = 0.02 * i as f64;
                let push = PushScenario::lateral(impulse);
                let stands = !run_push_along(&spec, &push, d, &base)?.0.fell;
                if !stands && first_fall.is_none() {
                    first_fall = Some(impulse);
                }
                if i >= 15 && i % 2 == 1 {
                    map.push(if stands { '+' } else { '.' });
                }
            }
            let up_to = first_fall.map_or(1.2, |f| f - 0.02);
            println!(
                "| {name} | {} | {up_to:.2} | {:.2} | `{map}` |",
                if step { "yes" } else { "no" },
                up_to / mass
            );
        }
    }
    Ok(())
}
