//! The tilting-floor scenario (Figure 5.15) for each balance law:
//! `cargo run --release -p dany-sim --example balance_tilt -- [angle_deg] [ramp_s]`, or
//! `-- angle|rate|push+|push-` for the limits, `-- vertical` for the largest tilt stood
//! with the torso kept vertical.
//!
//! Tuning knobs as environment variables (defaults: the tuned constants of
//! `dany_sim::balance`): `GU`, `GE`, `GR`, `INC`, `THETA` (fuzzy PD), `KP`, `KI`, `KD`
//! (PID), `KR`, `KW` (IMU roll and rate gains), `LAW=off|fuzzy_pd|pid` runs one law,
//! `SPEC=<name>` one spec of the limits, `VERTICAL` (set to anything) keeps the torso
//! vertical (`VerticalTorso`, filter time `TAU` [s], rate limit `RATE` [rad/s]), `TRACE=1`
//! prints φ, the CoP and the torso roll every 0.1 s.

use dany_core::control::PidParams;
use dany_core::fuzzy::FuzzyPdParams;
use dany_sim::balance::{
    BalanceLaw, BalanceSpec, FUZZY_TUNED, IMU_TUNED, ImuFeedback, PID_TUNED, TiltScenario,
    VerticalTorso, largest_push, largest_tilt, largest_tilt_rate, largest_vertical_tilt, run_tilt,
};
use dany_sim::{SimConfig, TiltAxis};

fn env(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// `VERTICAL=1`: the torso kept vertical (filter time `TAU` [s]).
fn vertical() -> Option<VerticalTorso> {
    std::env::var("VERTICAL").is_ok().then(|| VerticalTorso {
        filter_time: env("TAU", VerticalTorso::TUNED.filter_time),
        max_rate: env("RATE", VerticalTorso::TUNED.max_rate),
    })
}

fn specs() -> Vec<(&'static str, BalanceSpec)> {
    let imu = ImuFeedback {
        roll_gain: env("KR", IMU_TUNED.roll_gain),
        rate_gain: env("KW", IMU_TUNED.rate_gain),
    };
    let fuzzy = FuzzyPdParams {
        gu: env("GU", FUZZY_TUNED.gu),
        ge: env("GE", FUZZY_TUNED.ge),
        gr: env("GR", FUZZY_TUNED.gr),
        inc: env("INC", FUZZY_TUNED.inc),
        theta: env("THETA", FUZZY_TUNED.theta),
        ..FUZZY_TUNED
    };
    let pid = PidParams::new(
        env("KP", PID_TUNED.kp),
        env("KI", PID_TUNED.ki),
        env("KD", PID_TUNED.kd),
        0.01,
    );
    vec![
        (
            "off",
            BalanceSpec {
                vertical: vertical(),
                ..BalanceSpec::OFF
            },
        ),
        (
            "fuzzy_pd+imu",
            BalanceSpec {
                law: BalanceLaw::FuzzyPd(fuzzy),
                imu,
                phi_limit: 0.5,
                vertical: vertical(),
                recovery: None,
            },
        ),
        (
            "pid+imu",
            BalanceSpec {
                law: BalanceLaw::Pid(pid),
                imu,
                phi_limit: 0.5,
                vertical: vertical(),
                recovery: None,
            },
        ),
        (
            "fuzzy_pd",
            BalanceSpec {
                law: BalanceLaw::FuzzyPd(FuzzyPdParams::DANY_WALKER),
                imu: ImuFeedback::OFF,
                phi_limit: 0.5,
                vertical: vertical(),
                recovery: None,
            },
        ),
        (
            "pid",
            BalanceSpec {
                law: BalanceLaw::Pid(PidParams::new(0.0, 8.0, 0.0, 0.01)),
                imu: ImuFeedback::OFF,
                phi_limit: 0.5,
                vertical: vertical(),
                recovery: None,
            },
        ),
    ]
}

/// `vertical`: the largest tilt stood with the torso within 3° of vertical, for the tuned
/// vertical fuzzy PD and for the vertical posture with held φ, and the joints' largest
/// excursions at the first tilt past it (which range binds).
fn vertical_limits() -> dany_sim::Result<()> {
    let base = SimConfig::default();
    let names = dany_sim::JOINT_NAMES;
    let robot = dany_sim::Robot::dany_walker()?;
    for (name, spec) in [
        ("fuzzy_pd vertical", BalanceSpec::FUZZY_VERTICAL),
        (
            "off vertical",
            BalanceSpec {
                vertical: Some(VerticalTorso::TUNED),
                recovery: None,
                ..BalanceSpec::OFF
            },
        ),
    ] {
        let l = largest_vertical_tilt(
            &spec,
            1.0,
            1.0,
            0.5,
            3f64.to_radians(),
            (0.0, 40f64.to_radians(), 0.25f64.to_radians()),
            &base,
        )?;
        println!(
            "{name:>18}: torso within 3 deg up to {:.2} deg (past it at {:.2} deg, {} runs)",
            l.survived.to_degrees(),
            l.fell.to_degrees(),
            l.runs
        );
        let s = TiltScenario {
            angle: l.fell,
            ramp: 1.0,
            hold: 1.0,
            settle: 0.5,
        };
        let (r, sim) = run_tilt(&spec, &s, TiltAxis::X, &base)?;
        println!(
            "    at {:.2} deg: fell {}, torso tilt {:.1} deg; largest |q| / range per joint:",
            l.fell.to_degrees(),
            r.fell,
            r.max_torso_tilt.to_degrees()
        );
        for (j, n) in names.iter().enumerate() {
            let q = sim.log().column(&format!("q/{n}")).unwrap_or(&[]);
            let (lo, hi) = (robot.joints[j].lower, robot.joints[j].upper);
            let (qmin, qmax) = q
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            println!("      {n:>18}: [{qmin:7.3}, {qmax:7.3}] rad of [{lo:6.2}, {hi:6.2}]");
        }
    }
    Ok(())
}

fn limits(what: &str) -> dany_sim::Result<()> {
    if what == "vertical" {
        return vertical_limits();
    }
    let base = SimConfig::default();
    let only = std::env::var("SPEC").ok();
    for (name, spec) in specs() {
        if only.as_deref().is_some_and(|o| o != name) {
            continue;
        }
        let t0 = std::time::Instant::now();
        let l = match what {
            "angle" => largest_tilt(
                &spec,
                1.0,
                1.0,
                0.5,
                (0.0, 40f64.to_radians(), 0.25f64.to_radians()),
                &base,
            )?,
            "rate" => largest_tilt_rate(
                &spec,
                10f64.to_radians(),
                1.0,
                0.5,
                (0.05, 5.0, 0.01),
                &base,
            )?,
            "push+" => largest_push(&spec, 0.05, 1.0, (0.0, 1.5, 0.005), &base)?,
            _ => largest_push(&spec, 0.05, -1.0, (0.0, 1.5, 0.005), &base)?,
        };
        let scale = if what == "angle" {
            180.0 / core::f64::consts::PI
        } else {
            1.0
        };
        println!(
            "{what:>6} {name:>13}: survived {:8.3} fell {:8.3} (low ok {}, high fell {}, {} runs, {:.1} s)",
            l.survived * scale,
            l.fell * scale,
            l.survived_low,
            l.fell_high,
            l.runs,
            t0.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

fn main() -> dany_sim::Result<()> {
    if let Some(what) = std::env::args()
        .nth(1)
        .filter(|a| a.parse::<f64>().is_err())
    {
        return limits(&what);
    }
    let arg = |i: usize, d: f64| {
        std::env::args()
            .nth(i)
            .and_then(|a| a.parse().ok())
            .unwrap_or(d)
    };
    let angle_deg = arg(1, 10.0);
    let ramp = arg(2, 1.0);
    let imu = ImuFeedback {
        roll_gain: env("KR", IMU_TUNED.roll_gain),
        rate_gain: env("KW", IMU_TUNED.rate_gain),
    };
    let fuzzy = FuzzyPdParams {
        gu: env("GU", FUZZY_TUNED.gu),
        ge: env("GE", FUZZY_TUNED.ge),
        gr: env("GR", FUZZY_TUNED.gr),
        inc: env("INC", FUZZY_TUNED.inc),
        theta: env("THETA", FUZZY_TUNED.theta),
        ..FUZZY_TUNED
    };
    let pid = PidParams::new(
        env("KP", PID_TUNED.kp),
        env("KI", PID_TUNED.ki),
        env("KD", PID_TUNED.kd),
        0.01,
    );
    let scenario = TiltScenario {
        angle: angle_deg.to_radians(),
        ramp,
        hold: 1.0,
        settle: 0.5,
    };
    let only = std::env::var("LAW").ok();
    for spec in [
        BalanceSpec {
            vertical: vertical(),
            ..BalanceSpec::OFF
        },
        BalanceSpec {
            law: BalanceLaw::FuzzyPd(fuzzy),
            imu,
            phi_limit: 0.5,
            vertical: vertical(),
            recovery: None,
        },
        BalanceSpec {
            law: BalanceLaw::Pid(pid),
            imu,
            phi_limit: 0.5,
            vertical: vertical(),
            recovery: None,
        },
    ] {
        if only.as_deref().is_some_and(|l| l != spec.law.name()) {
            continue;
        }
        let (r, sim) = run_tilt(&spec, &scenario, TiltAxis::X, &SimConfig::default())?;
        println!(
            "{:>9} {angle_deg:5.1} deg: fell {:5} t {:5.2} s, torso tilt {:5.1} deg, zmp rms {:6.2} mm, min margin {:6.1} mm, inside {:5.1} %, max phi {:5.3} rad, wall {:5.2} s",
            spec.law.name(),
            r.fell,
            r.time,
            r.max_torso_tilt.to_degrees(),
            r.zmp_error_rms * 1e3,
            r.min_margin * 1e3,
            r.inside_share * 100.0,
            r.max_phi,
            r.wall_time
        );
        if std::env::var("TRACE").is_ok() {
            let log = sim.log();
            let col = |n: &str| log.column(n).unwrap_or(&[]);
            let (t, fl, roll, zy, m, hip) = (
                col("time"),
                col("floor_angle"),
                col("imu_roll"),
                col("zmp_y"),
                col("margin"),
                col("q/left_hip_roll"),
            );
            for i in (0..t.len()).step_by(10) {
                println!(
                    "  t {:5.2} floor {:6.1} roll {:6.1} hip {:6.3} zmp_y {:6.1} mm margin {:6.1} mm",
                    t[i],
                    fl[i].to_degrees(),
                    roll[i].to_degrees(),
                    hip[i],
                    zy[i] * 1e3,
                    m[i] * 1e3
                );
            }
        }
    }
    Ok(())
}
