//! Bindings of `dany_sim::walk_sagittal`: the default robot walks in the 2D sagittal model
//! (issue 5). Conversion only.

use dany_core::trajectory::GaitParams;
use dany_sim::walk_sagittal::{SagittalWalkParams, SagittalWalkReport, walk_sagittal_dany_walker};
use dany_sim::{Floor, SimConfig, TiltAxis};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::IntoPy;
use crate::sim::{PyProgress, log_dict};
use crate::walk::{gait_first_stance, gait_float_field, unknown_gait_key};

/// Applies a dict of gait-parameter overrides (GaitParams field names) to `p` (the key is
/// checked before the value, unlike the 3D walk's).
fn sagittal_gait_overrides(p: &mut GaitParams, d: &Bound<'_, PyDict>) -> PyResult<()> {
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        if key == "steps" {
            p.steps = v.extract()?;
            continue;
        }
        if key == "first_stance" {
            p.first_stance = gait_first_stance(&v)?;
            continue;
        }
        let slot = gait_float_field(p, &key).ok_or_else(|| unknown_gait_key(&key))?;
        *slot = v.extract()?;
    }
    Ok(())
}

/// The report as a dict (SI units: m, s, rad).
fn sagittal_report_dict<'py>(
    py: Python<'py>,
    r: &SagittalWalkReport,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("steps", r.steps)?;
    d.set_item("planned_steps", r.planned_steps)?;
    d.set_item("distance", r.distance)?;
    d.set_item("planned_distance", r.planned_distance)?;
    d.set_item("fell", r.fell)?;
    d.set_item("fall_time", r.fall_time)?;
    d.set_item("single_support_time", r.single_support_time)?;
    d.set_item("single_support_inside_share", r.single_support_inside_share)?;
    d.set_item("min_margin", r.min_margin)?;
    d.set_item("worst_margin", r.worst_margin)?;
    d.set_item("worst_margin_all", r.worst_margin_all)?;
    d.set_item("zmp_error_rms", r.zmp_error_rms)?;
    d.set_item("max_torso_pitch", r.max_torso_pitch)?;
    d.set_item("sim_time", r.sim_time)?;
    d.set_item("wall_time", r.wall_time)?;
    d.set_item("real_time_factor", r.real_time_factor)?;
    Ok(d)
}

/// Walks the default robot in the 2D sagittal model; returns (report dict, log dict).
#[pyfunction]
#[pyo3(signature = (*, steps=None, step_length=None, gait=None, gravity_feedforward=1.0,
    settle=0.5, slope=0.0, seed=0, log_period=None, progress=None))]
fn walk_sagittal<'py>(
    py: Python<'py>,
    steps: Option<i64>,
    step_length: Option<f64>,
    gait: Option<Bound<'py, PyDict>>,
    gravity_feedforward: f64,
    settle: f64,
    slope: f64,
    seed: u64,
    log_period: Option<f64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    let mut params = SagittalWalkParams {
        gravity_feedforward,
        settle,
        ..SagittalWalkParams::DANY_WALKER
    };
    if let Some(g) = &gait {
        sagittal_gait_overrides(&mut params.gait, g)?;
    }
    if let Some(n) = steps {
        params.gait.steps = crate::errors::count("steps", n, 1)?;
    }
    if let Some(l) = step_length {
        params.gait.step_length = l;
    }
    let floor = if slope == 0.0 {
        Floor::Flat
    } else {
        Floor::Slope {
            axis: TiltAxis::Y,
            angle: slope,
        }
    };
    let config = SimConfig {
        floor,
        seed,
        log_period,
        ..SimConfig::default()
    };
    let mut progress = PyProgress::new(progress);
    let result = py.detach(|| {
        let mut cb = |f: f64| progress.report(f);
        walk_sagittal_dany_walker(config, &params, Some(&mut cb))
    });
    progress.finish()?;
    let (report, sim) = result.py()?;
    let d = sagittal_report_dict(py, &report)?;
    d.set_item("step_length", params.gait.step_length)?;
    d.set_item("period", params.gait.period)?;
    d.set_item("plane", "sagittal")?;
    Ok((d, log_dict(py, sim.log())?))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(walk_sagittal, m)?)?;
    Ok(())
}
