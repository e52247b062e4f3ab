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

/// The default robot walks in the 2D sagittal model (x-z plane, rapier2d).
///
/// The same gait as :func:`walk` (cubics [4.55]-[4.61] through the leg inverse
/// kinematics, with a gravity feed-forward) drives the hip-pitch, knee and ankle-pitch
/// servos; the roll joints are frozen and there is no lateral loop (the robot cannot fall
/// sideways in this plane). The ZMP criterion [4.8] is checked on the stance foot's
/// support interval (heel to toe contact).
///
/// Parameters
/// ----------
/// steps : int, optional
///     Number of steps (default 10).
/// step_length : float, optional
///     Step length in [m] (default 0.03).
/// gait : dict, optional
///     Overrides of the gait parameters by name (``hip_height`` [m], ``period`` [s],
///     ...; see ``dany.trajectory.Gait``); the lateral ones have no effect in this plane.
/// gravity_feedforward : float
///     Gain of the gravity feed-forward in [-] (0 off, 1 full static torque / stiffness).
/// settle : float
///     Time to move from the home pose to the gait's first pose in [s].
/// slope : float
///     Sagittal floor slope in [rad], a rotation about +y (positive: downhill ahead).
/// seed : int
///     Sensor-noise seed.
/// log_period : float, optional
///     Log period in [s] (default: the controller period, 0.01 s).
/// progress : callable, optional
///     Called with the fraction done in [-] about 100 times; returning False stops.
///
/// Returns
/// -------
/// tuple of (dict, dict)
///     The report (steps, planned_steps, distance [m], planned_distance [m], fell,
///     fall_time [s], single_support_time [s], single_support_inside_share, min_margin
///     [m], worst_margin [m], worst_margin_all [m], zmp_error_rms [m], max_torso_pitch
///     [rad], sim_time [s], wall_time [s], real_time_factor, step_length [m], period
///     [s], plane) and the log (column name -> numpy array).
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
