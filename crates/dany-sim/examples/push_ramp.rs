//! The ramped-force push protocol (the way Bit-Bots test push recovery: a force that grows
//! until the robot falls), standing, for each balance law and direction:
//! `cargo run --release -p dany-sim --example push_ramp -- [rate_N_per_s] [max_s]`
//! (defaults 1 N/s and 20 s).
//!
//! After a 0.5 s settle, a horizontal force on the pelvis at its centre of mass grows from 0
//! at `rate` \[N/s\] (it changes every 10 ms controller tick, at the tick's mean) until the
//! robot falls or `max_s` have passed. Printed per law and direction: the force at the fall
//! \[N\], how long it had grown \[s\] and the impulse given, ∫F dt = rate·T²/2 \[N·s\].
//! Deterministic (no sensor noise, fixed seed).

use dany_sim::SimConfig;
use dany_sim::balance::{BalanceSpec, ramp_push_until_fall};

fn main() -> dany_sim::Result<()> {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let rate = args.first().copied().unwrap_or(1.0);
    let max_s = args.get(1).copied().unwrap_or(20.0);
    println!("force ramp {rate} N/s on the pelvis, standing, until the fall (at most {max_s} s)");
    println!("| law | direction | force at the fall [N] | time [s] | impulse [N·s] |");
    println!("|---|---|---|---|---|");
    let directions = [
        ("left", [0.0, 1.0]),
        ("right", [0.0, -1.0]),
        ("forward", [1.0, 0.0]),
        ("backward", [-1.0, 0.0]),
    ];
    for (name, spec) in [
        ("held joints", BalanceSpec::OFF),
        ("fuzzy PD + IMU", BalanceSpec::FUZZY),
        ("PID + IMU", BalanceSpec::PID),
    ] {
        for (dir, d) in directions {
            let (r, _) = ramp_push_until_fall(&spec, d, rate, max_s, &SimConfig::default())?;
            match r.force_at_fall {
                Some(force) => println!(
                    "| {name} | {dir} | {force:.2} | {:.2} | {:.2} |",
                    r.grown, r.impulse
                ),
                None => println!(
                    "| {name} | {dir} | > {:.2} (stands) | > {max_s} | |",
                    rate * max_s
                ),
            }
        }
    }
    Ok(())
}
