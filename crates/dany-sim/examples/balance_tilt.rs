//! The tilting-floor scenario (Figure 5.15) for each balance law:
//! `cargo run --release -p dany-sim --example balance_tilt -- [angle_deg]`.

use dany_core::control::PidParams;
use dany_core::fuzzy::FuzzyPdParams;
use dany_sim::balance::{
    BalanceController, BalanceLaw, LateralSignal, RollJoints, TiltScenario, run_balance,
};
use dany_sim::{Floor, SimConfig, Simulation, TiltAxis};

fn main() -> dany_sim::Result<()> {
    let angle_deg: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10.0);
    let arg = |i: usize, d: f64| {
        std::env::args()
            .nth(i)
            .and_then(|a| a.parse().ok())
            .unwrap_or(d)
    };
    let gu: f64 = arg(2, FuzzyPdParams::DANY_WALKER.gu);
    let ge: f64 = arg(3, FuzzyPdParams::DANY_WALKER.ge);
    let scenario = TiltScenario {
        angle: angle_deg.to_radians(),
        ramp: 1.0,
        hold: 1.0,
        settle: 0.5,
    };
    let (times, angles) = scenario.profile();
    for law in [
        BalanceLaw::Off,
        BalanceLaw::FuzzyPd(FuzzyPdParams {
            gu,
            ge,
            inc: gu / 12.0,
            ..FuzzyPdParams::DANY_WALKER
        }),
        BalanceLaw::Pid(PidParams::new(0.0, 2.0, 0.0, 0.01)),
    ] {
        let config = SimConfig {
            floor: Floor::Tilt {
                axis: TiltAxis::X,
                times: times.clone(),
                angles: angles.clone(),
            },
            ..SimConfig::default()
        };
        let mut sim = Simulation::dany_walker(config)?;
        let names = sim.joint_names();
        let joints = RollJoints::find(&names)?;
        let home = sim.targets().to_vec();
        let signal = if std::env::var("DANY_TOTAL").is_ok() {
            LateralSignal::LateralTotal
        } else {
            LateralSignal::combined_for(&sim)
        };
        let mut c = BalanceController::new(law, joints, signal, &home, 0.5)?;
        let r = run_balance(&mut sim, &mut c, scenario.duration())?;
        println!(
            "{:>9} {angle_deg:5.1} deg: fell {:5} t {:5.2} s, torso tilt {:5.1} deg, zmp rms {:6.2} mm, min margin {:6.1} mm, inside {:5.1} %, max phi {:5.3} rad, wall {:5.2} s",
            law.name(),
            r.fell,
            r.time,
            r.max_torso_tilt.to_degrees(),
            r.zmp_error_rms * 1e3,
            r.min_margin * 1e3,
            r.inside_share * 100.0,
            r.max_phi,
            r.wall_time
        );
    }
    Ok(())
}
