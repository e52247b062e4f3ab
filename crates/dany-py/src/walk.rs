//! Bindings of `dany_sim::walk`: the default robot walks (Figure 5.21), and the choice of
//! the gait in the loop (section 5.6, step 3). Conversion only.

use dany_core::kinematics::Side;
use dany_core::trajectory::{GaitCandidate, GaitParams};
use dany_sim::walk::{
    BalanceMemory, WalkParams, WalkReport, ZmpFrame, choose_walk, walk_dany_walker,
};
use dany_sim::{Floor, SimConfig, TiltAxis};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::{DanyError, IntoPy};

const GAIT_KEYS: &str = "step_length, period, t_s, t_p, t1, t_m, z_fm, v_xhs, v_xhe, a0, \
     hip_x_start, hip_x_mid, hip_x_end, hip_height, lateral_shift, foot_spacing, steps, \
     first_stance, t_start, t_end, t_hold";

/// Applies a dict of gait-parameter overrides (GaitParams field names) to `p`.
fn walk_gait_overrides(p: &mut GaitParams, d: &Bound<'_, PyDict>) -> PyResult<()> {
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        match key.as_str() {
            "steps" => p.steps = v.extract()?,
            "first_stance" => {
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
            }
            _ => {
                let x: f64 = v.extract()?;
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
                            "unknown gait parameter {key:?}; known: {GAIT_KEYS}"
                        )));
                    }
                };
                *slot = x;
            }
        }
    }
    Ok(())
}

fn walk_candidate(d: &Bound<'_, PyDict>) -> PyResult<GaitCandidate> {
    let mut c = GaitCandidate::default();
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        let v: f64 = v.extract()?;
        let slot = match key.as_str() {
            "period" => &mut c.period,
            "t_s" => &mut c.t_s,
            "t_p" => &mut c.t_p,
            "t1" => &mut c.t1,
            "t_m" => &mut c.t_m,
            "z_fm" => &mut c.z_fm,
            "v_xhs" => &mut c.v_xhs,
            "v_xhe" => &mut c.v_xhe,
            "step_length" => &mut c.step_length,
            _ => {
                return Err(DanyError::new_err(format!(
                    "unknown candidate parameter {key:?}; known: period, t_s, t_p, t1, t_m, \
                     z_fm, v_xhs, v_xhe, step_length"
                )));
            }
        };
        *slot = Some(v);
    }
    Ok(c)
}

fn walk_candidate_dict<'py>(py: Python<'py>, c: &GaitCandidate) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in [
        ("period", c.period),
        ("t_s", c.t_s),
        ("t_p", c.t_p),
        ("t1", c.t1),
        ("t_m", c.t_m),
        ("z_fm", c.z_fm),
        ("v_xhs", c.v_xhs),
        ("v_xhe", c.v_xhe),
        ("step_length", c.step_length),
    ] {
        if let Some(v) = v {
            d.set_item(k, v)?;
        }
    }
    Ok(d)
}

/// The report as a dict (SI units: m, s, rad).
fn walk_report_dict<'py>(py: Python<'py>, r: &WalkReport) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("steps", r.steps)?;
    d.set_item("planned_steps", r.planned_steps)?;
    d.set_item("distance", r.distance)?;
    d.set_item("planned_distance", r.planned_distance)?;
    d.set_item("lateral_drift", r.lateral_drift)?;
    d.set_item("fell", r.fell)?;
    d.set_item("fall_time", r.fall_time)?;
    d.set_item("single_support_time", r.single_support_time)?;
    d.set_item("single_support_inside_share", r.single_support_inside_share)?;
    d.set_item("min_margin", r.min_margin)?;
    d.set_item("worst_margin", r.worst_margin)?;
    d.set_item("worst_margin_all", r.worst_margin_all)?;
    d.set_item("max_phi", r.max_phi)?;
    d.set_item("zmp_error_rms", r.zmp_error_rms)?;
    d.set_item("sim_time", r.sim_time)?;
    d.set_item("wall_time", r.wall_time)?;
    d.set_item("real_time_factor", r.real_time_factor)?;
    Ok(d)
}

/// Builds the walk settings and the simulation settings from the keyword arguments.
fn walk_setup(
    steps: Option<usize>,
    step_length: Option<f64>,
    balance: bool,
    gait: Option<&Bound<'_, PyDict>>,
    gu: f64,
    ge: f64,
    gr: f64,
    phi_limit: f64,
    gravity_feedforward: f64,
    settle: f64,
    memory: &str,
    zmp_frame: &str,
    slope: f64,
    seed: u64,
    log_period: Option<f64>,
) -> PyResult<(WalkParams, SimConfig)> {
    let mut p = WalkParams::DANY_WALKER;
    if let Some(g) = gait {
        walk_gait_overrides(&mut p.gait, g)?;
    }
    if let Some(n) = steps {
        p.gait.steps = n;
    }
    if let Some(l) = step_length {
        p.gait.step_length = l;
    }
    p.balance = balance.then_some(dany_core::fuzzy::FuzzyPdParams {
        gu,
        ge,
        gr,
        inc: gu / 10.0,
        ..WalkParams::DANY_WALKER_BALANCE
    });
    p.phi_limit = phi_limit;
    p.gravity_feedforward = gravity_feedforward;
    p.settle = settle;
    p.memory = match memory {
        "per_support" => BalanceMemory::PerSupport,
        "single" => BalanceMemory::Single,
        other => {
            return Err(DanyError::new_err(format!(
                "memory = {other:?}: accepted \"per_support\" or \"single\""
            )));
        }
    };
    p.zmp_frame = match zmp_frame {
        "feet" => ZmpFrame::Feet,
        "world" => ZmpFrame::World,
        other => {
            return Err(DanyError::new_err(format!(
                "zmp_frame = {other:?}: accepted \"feet\" or \"world\""
            )));
        }
    };
    let floor = if slope == 0.0 {
        Floor::Flat
    } else {
        Floor::Slope {
            axis: TiltAxis::X,
            angle: slope,
        }
    };
    let config = SimConfig {
        floor,
        seed,
        log_period,
        ..SimConfig::default()
    };
    Ok((p, config))
}

/// Walks the default robot (Figure 5.21); returns (report dict, log dict of arrays).
#[pyfunction]
#[pyo3(signature = (*, steps=None, step_length=None, balance=true, gait=None, gu=0.004, ge=50.0,
    gr=0.5, phi_limit=0.3, gravity_feedforward=1.0, settle=0.5, memory="per_support",
    zmp_frame="feet", slope=0.0, seed=0, log_period=None, progress=None))]
fn walk<'py>(
    py: Python<'py>,
    steps: Option<usize>,
    step_length: Option<f64>,
    balance: bool,
    gait: Option<Bound<'py, PyDict>>,
    gu: f64,
    ge: f64,
    gr: f64,
    phi_limit: f64,
    gravity_feedforward: f64,
    settle: f64,
    memory: &str,
    zmp_frame: &str,
    slope: f64,
    seed: u64,
    log_period: Option<f64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    let (params, config) = walk_setup(
        steps,
        step_length,
        balance,
        gait.as_ref(),
        gu,
        ge,
        gr,
        phi_limit,
        gravity_feedforward,
        settle,
        memory,
        zmp_frame,
        slope,
        seed,
        log_period,
    )?;
    let progress = progress.map(|p| p.unbind());
    let (report, sim) = py
        .detach(|| {
            let mut next = 0.0;
            let mut cb = |f: f64| -> bool {
                if f + 1e-12 < next {
                    return true;
                }
                next = f + 0.01;
                match &progress {
                    None => true,
                    Some(p) => Python::attach(|py| match p.bind(py).call1((f,)) {
                        Ok(r) => !(r.extract::<bool>().is_ok_and(|b| !b)),
                        Err(e) => {
                            e.print(py);
                            false
                        }
                    }),
                }
            };
            walk_dany_walker(config, &params, Some(&mut cb))
        })
        .py()?;
    let d = walk_report_dict(py, &report)?;
    d.set_item("balance", balance)?;
    d.set_item("step_length", params.gait.step_length)?;
    d.set_item("period", params.gait.period)?;
    let log = PyDict::new(py);
    let l = sim.log();
    for (name, col) in l.names().iter().zip(l.columns()) {
        log.set_item(name, PyArray1::from_slice(py, col))?;
    }
    Ok((d, log))
}

/// Chooses the gait in the loop: walks every candidate (a dict of overrides of period,
/// t_s, t_p, t1, t_m, z_fm, v_xhs, v_xhe, step_length) and keeps the best worst-case
/// true-ZMP margin in single support.
#[pyfunction]
#[pyo3(signature = (candidates, *, steps=None, step_length=None, balance=true, gait=None,
    gu=0.004, ge=50.0, gr=0.5, phi_limit=0.3, gravity_feedforward=1.0, settle=0.5,
    memory="per_support", zmp_frame="feet", slope=0.0, seed=0))]
fn walk_choose<'py>(
    py: Python<'py>,
    candidates: &Bound<'py, PyList>,
    steps: Option<usize>,
    step_length: Option<f64>,
    balance: bool,
    gait: Option<Bound<'py, PyDict>>,
    gu: f64,
    ge: f64,
    gr: f64,
    phi_limit: f64,
    gravity_feedforward: f64,
    settle: f64,
    memory: &str,
    zmp_frame: &str,
    slope: f64,
    seed: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let (params, config) = walk_setup(
        steps,
        step_length,
        balance,
        gait.as_ref(),
        gu,
        ge,
        gr,
        phi_limit,
        gravity_feedforward,
        settle,
        memory,
        zmp_frame,
        slope,
        seed,
        None,
    )?;
    let mut cands = Vec::with_capacity(candidates.len());
    for c in candidates.iter() {
        cands.push(walk_candidate(c.cast::<PyDict>()?)?);
    }
    let choice = py.detach(|| choose_walk(&config, &params, &cands)).py()?;
    let out = PyDict::new(py);
    out.set_item("chosen", choice.chosen)?;
    let results = PyList::empty(py);
    for r in &choice.results {
        let d = PyDict::new(py);
        d.set_item("index", r.index)?;
        d.set_item("candidate", walk_candidate_dict(py, &r.candidate)?)?;
        match &r.report {
            Some(rep) => d.set_item("report", walk_report_dict(py, rep)?)?,
            None => d.set_item("report", py.None())?,
        }
        d.set_item("rejected", r.rejected.clone())?;
        results.append(d)?;
    }
    out.set_item("results", results)?;
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(walk, m)?)?;
    m.add_function(wrap_pyfunction!(walk_choose, m)?)?;
    Ok(())
}
