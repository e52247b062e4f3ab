//! Bindings of `dany_sim::balance`: the tilting-floor scenario for a balance law.

use dany_core::control::PidParams;
use dany_core::fuzzy::FuzzyPdParams;
use dany_sim::balance::{
    BalanceController, BalanceLaw, LateralSignal, RollJoints, TiltScenario, run_balance,
};
use dany_sim::{Floor, SimConfig, Simulation, TiltAxis};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::IntoPy;

/// Runs the tilting-floor scenario (Figure 5.15) with one balance law and returns the
/// report as a dict.
#[pyfunction]
#[pyo3(signature = (law, *, angle, ramp=1.0, hold=1.0, settle=0.5, axis="x", gu=0.003, ge=50.0, gr=0.5, ki=2.0, phi_limit=0.5, seed=0))]
fn balance_tilt<'py>(
    py: Python<'py>,
    law: &str,
    angle: f64,
    ramp: f64,
    hold: f64,
    settle: f64,
    axis: &str,
    gu: f64,
    ge: f64,
    gr: f64,
    ki: f64,
    phi_limit: f64,
    seed: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let law = match law {
        "off" => BalanceLaw::Off,
        "fuzzy_pd" => BalanceLaw::FuzzyPd(FuzzyPdParams {
            gu,
            ge,
            gr,
            inc: gu / 12.0,
            ..FuzzyPdParams::DANY_WALKER
        }),
        "pid" => BalanceLaw::Pid(PidParams::new(0.0, ki, 0.0, 0.01)),
        other => {
            return Err(PyValueError::new_err(format!(
                "law = `{other}` is unknown; known: off, fuzzy_pd, pid"
            )));
        }
    };
    let axis = match axis {
        "x" => TiltAxis::X,
        "y" => TiltAxis::Y,
        other => {
            return Err(PyValueError::new_err(format!(
                "axis = `{other}` is unknown; known: x, y"
            )));
        }
    };
    for (name, v) in [("ramp", ramp), ("hold", hold)] {
        dany_core::error::positive(name, v).py()?;
    }
    dany_core::error::non_negative("settle", settle).py()?;
    dany_core::error::in_range("angle", angle, dany_core::Interval::open(-1.0, 1.0)).py()?;
    let scenario = TiltScenario {
        angle,
        ramp,
        hold,
        settle,
    };
    let report = py
        .detach(|| -> dany_sim::Result<_> {
            let (times, angles) = scenario.profile();
            let config = SimConfig {
                floor: Floor::Tilt {
                    axis,
                    times,
                    angles,
                },
                seed,
                ..SimConfig::default()
            };
            let mut sim = Simulation::dany_walker(config)?;
            let joints = RollJoints::find(&sim.joint_names())?;
            let home = sim.targets().to_vec();
            let signal = LateralSignal::combined_for(&sim);
            let mut c = BalanceController::new(law, joints, signal, &home, phi_limit)?;
            run_balance(&mut sim, &mut c, scenario.duration())
        })
        .py()?;
    let d = PyDict::new(py);
    d.set_item("law", law.name())?;
    d.set_item("angle_deg", angle.to_degrees())?;
    d.set_item("fell", report.fell)?;
    d.set_item("time", report.time)?;
    d.set_item("duration", scenario.duration())?;
    d.set_item("max_torso_tilt_deg", report.max_torso_tilt.to_degrees())?;
    d.set_item("zmp_error_rms_mm", report.zmp_error_rms * 1e3)?;
    d.set_item("min_margin_mm", report.min_margin * 1e3)?;
    d.set_item("inside_share", report.inside_share)?;
    d.set_item("max_phi", report.max_phi)?;
    d.set_item("real_time_factor", report.time / report.wall_time.max(1e-9))?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(balance_tilt, m)?)?;
    Ok(())
}
