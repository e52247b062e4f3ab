//! Bindings of `dany_sim::walk_sagittal`: the default robot walks in the 2D sagittal model
//! (issue 5). Conversion only.

use dany_core::kinematics::Side;
use dany_core::trajectory::GaitParams;
use dany_sim::walk_sagittal::{SagittalWalkParams, SagittalWalkReport, walk_sagittal_dany_walker};
use dany_sim::{Floor, SimConfig, TiltAxis};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{DanyError, IntoPy};
use crate::sim::{PyProgress, log_dict};

const SAGITTAL_GAIT_KEYS: &str = "step_length, period, t_s, t_p, t1, t_m, z_fm, v_xhs, v_xhe, \
     a0, hip_x_start, hip_x_mid, hip_x_end, hip_height, lateral_shift, foot_spacing, steps, \
     first_stance, t_start, t_end, t_hold";

/// Applies a dict of gait-parameter overrides (GaitParams field names) to `p`.
fn sagittal_gait_overrides(p: &mut GaitParams, d: &Bound<'_, PyDict>) -> PyResult<()> {
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        if key == "steps" {
            p.steps = v.extract()?;
            continue;
        }
        if key == "first_stance" {
            let s: String = v.extract()?;
            p.first_stance = match s.as_str() {
                "left" => Side::Left,
                "right" => Side::Right,
                other => {
                    return Err(DanyError::new_err(format!(
                        "first_stance = {other:?}: accepted \"left\" or \"right\""
                    )));
                }
            };
            continue;
        }
        let slot = match key.as_str() {
            "step_length" => &mut p.step_length,
            "period" => &mut p.period,
            "t_s" => &mut p.t_s,
            "t_p" => &mut p.t_p,
            "t1" => &mut p.t1,
            "t_m" => &mut p.t_m,
            "z_fm" => &mut p.z_fm,
            "v_xhs" => &mut p.v_xhs,
            "v_xhe" => &mut p.v_xhe,
            "a0" => &mut p.a0,
            "hip_x_start" => &mut p.hip_x_start,
            "hip_x_mid" => &mut p.hip_x_mid,
            "hip_x_end" => &mut p.hip_x_end,
            "hip_height" => &mut p.hip_height,
            "lateral_shift" => &mut p.lateral_shift,
            "foot_spacing" => &mut p.foot_spacing,
            "t_start" => &mut p.t_start,
            "t_end" => &mut p.t_end,
            "t_hold" => &mut p.t_hold,
            _ => {
                return Err(DanyError::new_err(format!(
                    "unknown gait parameter {key:?}; known: {SAGITTAL_GAIT_KEYS}"
                )));
            }
        };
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
    steps: Option<usize>,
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
        params.gait.steps = n;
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
