//! Bindings of `dany_core::trajectory`: interpolation [4.45]-[4.51], the single-support
//! cubics [4.55]-[4.61], the gait, and choosing the gait. Conversion only.

use dany_core::kinematics::{BipedMassModel, LegGeometry, Side};
use dany_core::trajectory::{
    self as tr, ChooseOptions, Derivative, FootForward, FootForwardParams, FootHeight,
    FootHeightParams, Gait, GaitCandidate, GaitParams, HipForward, HipForwardParams, HipHeight,
    HipHeightParams,
};
use numpy::PyUntypedArrayMethods;
use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::{DETACH_ABOVE, Input, check_finite, input, to_numpy};
use crate::errors::{DanyError, IntoPy};

/// Applies `f` to a float (returns a float) or to every element of an array-like
/// (returns an array of the same shape). Times must be finite.
fn map_t<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    f: impl Fn(f64) -> f64 + Send + Sync,
) -> PyResult<Bound<'py, PyAny>> {
    match input(t)? {
        Input::Scalar(x) => {
            check_finite("t", &[x])?;
            f(x).into_bound_py_any(py)
        }
        Input::Array(arr) => {
            let shape = arr.shape().to_vec();
            let data: Vec<f64> = arr.as_array().iter().copied().collect();
            check_finite("t", &data)?;
            let run = || data.iter().map(|&x| f(x)).collect::<Vec<f64>>();
            let out = if data.len() > DETACH_ABOVE {
                py.detach(run)
            } else {
                run()
            };
            to_numpy(py, out, &shape)
        }
    }
}

fn derivative(order: u32) -> PyResult<Derivative> {
    Derivative::from_order(order).py()
}

fn side(name: &str, s: &str) -> PyResult<Side> {
    match s {
        "left" | "l" => Ok(Side::Left),
        "right" | "r" => Ok(Side::Right),
        _ => Err(DanyError::new_err(format!(
            "{name} must be 'left' or 'right', got {s:?}"
        ))),
    }
}

fn side_name(s: Side) -> &'static str {
    match s {
        Side::Left => "left",
        Side::Right => "right",
    }
}

/// Coefficients a_0..a_n of the polynomial through the points (x[i], y[i]) [4.45]-[4.51].
///
/// Solved by Newton divided differences (not by inverting the Vandermonde matrix [4.48]).
/// The chapter's example [4.50]: ``interpolate([0, 1, 2, 3], [2, 1, 0, 5])`` gives
/// ``[2, 1, -3, 1]``.
///
/// Parameters
/// ----------
/// x : sequence of float
///     The n+1 nodes, e.g. times in [s]; distinct and finite.
/// y : sequence of float
///     The values at the nodes, e.g. positions in [m]; as many as `x`.
///
/// Returns
/// -------
/// ndarray, shape (n+1,)
///     a_0..a_n, lowest degree first (units of y / x^k).
#[pyfunction]
fn interpolate<'py>(py: Python<'py>, x: Vec<f64>, y: Vec<f64>) -> PyResult<Bound<'py, PyAny>> {
    let a = tr::interpolate_vec(&x, &y).py()?;
    let n = a.len();
    to_numpy(py, a, &[n])
}

/// Horner evaluation of a_0 + a_1 x + ... + a_n x^n.
///
/// Parameters
/// ----------
/// coefficients : sequence of float
///     a_0..a_n, lowest degree first (as from :func:`interpolate`) [units of y / x^k].
/// x : float or array_like
///     Where to evaluate, in the unit of the nodes (e.g. [s]).
///
/// Returns
/// -------
/// float or ndarray
///     The polynomial's values, shaped like `x`.
#[pyfunction]
fn polyval<'py>(
    py: Python<'py>,
    coefficients: Vec<f64>,
    x: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    check_finite("coefficients", &coefficients)?;
    map_t(py, x, move |v| tr::evaluate(&coefficients, v))
}

/// Hip height over the single-support phase, a cubic [4.52]-[4.55].
///
/// [4.53]'s printed "z_zhs, z_zhe" are the end velocities v_zhs, v_zhe. Held constant
/// outside [0, t_s].
///
/// Parameters
/// ----------
/// t : float or array_like
///     Time from the start of the step (the chapter's t - kT) in [s].
/// z_hs : float
///     Hip height at lift-off (t = 0) in [m].
/// z_he : float
///     Hip height at touch-down (t = t_s) in [m].
/// v_zhs : float
///     Vertical hip velocity at lift-off in [m/s].
/// v_zhe : float
///     Vertical hip velocity at touch-down in [m/s].
/// t_s : float
///     Single-support period T_s in [s], > 0.
/// derivative : int
///     0 position [m], 1 velocity [m/s], 2 acceleration [m/s^2].
///
/// Returns
/// -------
/// float or ndarray
///     z_h (or its derivative), shaped like `t`.
#[pyfunction]
#[pyo3(signature = (t, *, z_hs, z_he, v_zhs, v_zhe, t_s, derivative=0))]
#[allow(clippy::too_many_arguments)]
fn hip_z<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    z_hs: f64,
    z_he: f64,
    v_zhs: f64,
    v_zhe: f64,
    t_s: f64,
    derivative: u32,
) -> PyResult<Bound<'py, PyAny>> {
    let c = HipHeight::new(HipHeightParams {
        z_hs,
        z_he,
        v_zhs,
        v_zhe,
        t_s,
    })
    .py()?;
    let d = self::derivative(derivative)?;
    map_t(py, t, move |x| c.eval(x, d))
}

/// Hip forward position, two cubic pieces joined at T_1 [4.56]-[4.57].
///
/// The first piece starts at (x_hs, v_xhs, a0) and reaches x_hl at T_1; the second is
/// the cubic Hermite from (x_hl, v_xhl) at T_1 to (x_he, v_xhe) at T_p, v_xhl being the
/// first piece's velocity at T_1 (erratum E8: the printed [4.57] misses the end-velocity
/// term and fails its own end conditions). Held constant outside [0, t_p].
///
/// Parameters
/// ----------
/// t : float or array_like
///     Time from the start of the step in [s].
/// x_hs : float
///     Hip x at lift-off in [m].
/// x_hl : float
///     Hip x at T_1 in [m].
/// x_he : float
///     Hip x at T_p in [m].
/// v_xhs : float
///     Hip forward velocity at lift-off in [m/s].
/// v_xhe : float
///     Hip forward velocity at T_p in [m/s].
/// a0 : float
///     Hip forward acceleration at lift-off in [m/s^2].
/// t1 : float
///     End of the first piece T_1 in [s], in (0, t_p).
/// t_p : float
///     End of the second piece T_p in [s], > 0.
/// derivative : int
///     0 position [m], 1 velocity [m/s], 2 acceleration [m/s^2].
///
/// Returns
/// -------
/// float or ndarray
///     x_h (or its derivative), shaped like `t`.
#[pyfunction]
#[pyo3(signature = (t, *, x_hs, x_hl, x_he, v_xhs, v_xhe, a0, t1, t_p, derivative=0))]
#[allow(clippy::too_many_arguments)]
fn hip_x<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    x_hs: f64,
    x_hl: f64,
    x_he: f64,
    v_xhs: f64,
    v_xhe: f64,
    a0: f64,
    t1: f64,
    t_p: f64,
    derivative: u32,
) -> PyResult<Bound<'py, PyAny>> {
    let c = HipForward::new(HipForwardParams {
        x_hs,
        x_hl,
        x_he,
        v_xhs,
        v_xhe,
        a0,
        t1,
        t_p,
    })
    .py()?;
    let d = self::derivative(derivative)?;
    map_t(py, t, move |x| c.eval(x, d))
}

/// Swing-foot forward position, a cubic at rest at both ends [4.58]-[4.60].
///
/// Parameters
/// ----------
/// t : float or array_like
///     Time from the start of the step in [s].
/// x_fs : float
///     Foot x at lift-off in [m].
/// x_fe : float
///     Foot x at touch-down in [m].
/// t_s : float
///     Single-support period T_s in [s], > 0.
/// derivative : int
///     0 position [m], 1 velocity [m/s], 2 acceleration [m/s^2].
///
/// Returns
/// -------
/// float or ndarray
///     x_f (or its derivative), shaped like `t`.
#[pyfunction]
#[pyo3(signature = (t, *, x_fs, x_fe, t_s, derivative=0))]
fn foot_x<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    x_fs: f64,
    x_fe: f64,
    t_s: f64,
    derivative: u32,
) -> PyResult<Bound<'py, PyAny>> {
    let c = FootForward::new(FootForwardParams { x_fs, x_fe, t_s }).py()?;
    let d = self::derivative(derivative)?;
    map_t(py, t, move |x| c.eval(x, d))
}

/// Swing-foot height, two cubic pieces with the apex z_fm at T_m [4.61].
///
/// Parameters
/// ----------
/// t : float or array_like
///     Time from the start of the step in [s].
/// z_fs : float
///     Foot height at lift-off in [m].
/// z_fm : float
///     Apex height in [m].
/// z_fe : float
///     Foot height at touch-down in [m].
/// t_m : float
///     Time of the apex T_m in [s], in (0, t_s).
/// t_s : float
///     Single-support period T_s in [s], > 0.
/// derivative : int
///     0 position [m], 1 velocity [m/s], 2 acceleration [m/s^2].
///
/// Returns
/// -------
/// float or ndarray
///     z_f (or its derivative), shaped like `t`.
#[pyfunction]
#[pyo3(signature = (t, *, z_fs, z_fm, z_fe, t_m, t_s, derivative=0))]
#[allow(clippy::too_many_arguments)]
fn foot_z<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    z_fs: f64,
    z_fm: f64,
    z_fe: f64,
    t_m: f64,
    t_s: f64,
    derivative: u32,
) -> PyResult<Bound<'py, PyAny>> {
    let c = FootHeight::new(FootHeightParams {
        z_fs,
        z_fm,
        z_fe,
        t_m,
        t_s,
    })
    .py()?;
    let d = self::derivative(derivative)?;
    map_t(py, t, move |x| c.eval(x, d))
}

/// The default gait of `Gait()`: the walk's (the `[gait]` of `dany config`), one source for both.
const G: GaitParams = dany_sim::walk::WalkParams::DANY_WALKER_GAIT;

/// A planned walk: N alternating steps with double-support joins (section 5.6).
///
/// Each step is a single support of T_s with the chapter's cubics ([4.55]-[4.61]) and a
/// double support of T - T_s that shifts the weight sideways onto the next stance foot
/// and holds. The defaults are the default walk of the Dany walker (10 steps of 3 cm), the
/// ``[gait]`` of ``dany config`` (`dany.config.defaults()`).
///
/// Parameters
/// ----------
/// step_length : float
///     Step length L_s in [m], > 0 (distance between successive foot placements);
///     default 0.03.
/// period : float
///     Step period T in [s], > 0; default 1.8.
/// t_s : float
///     Single-support period T_s in [s], in (0, T); default 0.8.
/// t_p : float
///     End of the hip's second forward piece T_p in [s], in (0, T] [4.56]; default 0.8.
/// t1 : float
///     End of the hip's first forward piece T_1 in [s], in (0, T_p); default 0.4.
/// t_m : float
///     Time of the swing foot's apex T_m in [s], in (0, T_s) [4.61]; default 0.4.
/// z_fm : float
///     Apex height of the swing foot in [m], > 0; default 0.012.
/// v_xhs : float
///     Hip forward velocity at lift-off in [m/s]; default 0.02.
/// v_xhe : float
///     Hip forward velocity at T_p in [m/s]; default 0.02.
/// a0 : float
///     Hip forward acceleration at lift-off in [m/s^2]; default 0.
/// hip_x_start : float
///     Hip x ahead of the stance foot at lift-off (x_hs - x_stance) in [m]; default 0.015.
/// hip_x_mid : float
///     Hip x ahead of the stance foot at T_1 (x_hl - x_stance) in [m]; default 0.02.
/// hip_x_end : float
///     Hip x ahead of the stance foot at T_p (x_he - x_stance) in [m]; default 0.025.
/// hip_height : float
///     Hip (pelvis origin) height above the ground in [m], > 0, constant ([4.55] with
///     z_hs = z_he and zero end velocities); default 0.19.
/// lateral_shift : float
///     In single support the pelvis is at this multiple of the stance foot's y [-], in
///     [0, 3]; default 1.5.
/// foot_spacing : float
///     Distance between the feet's centre lines in y in [m], > 0; default 0.08.
/// steps : int
///     Number of steps N >= 1; default 10.
/// first_stance : {"left", "right"}
///     The foot that stands during the first step; default "left".
/// t_start : float
///     Initial double support (the first weight shift) in [s], > `t_hold`; default 1.
/// t_end : float
///     Final double support after the last step in [s], > 0; default 0.5.
/// t_hold : float
///     Hold at the end of each weight shift, before lift-off, in [s], in
///     [0, min(t_start, T - T_s)); default 0.2.
///
/// Raises
/// ------
/// dany.DanyError
///     A parameter out of its range (the message names it and the range).
#[pyclass(name = "Gait", module = "dany._dany", frozen)]
pub struct PyGait {
    pub(crate) inner: Gait,
}

pub(crate) fn params_dict<'py>(py: Python<'py>, p: &GaitParams) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("step_length", p.step_length)?;
    d.set_item("period", p.period)?;
    d.set_item("t_s", p.t_s)?;
    d.set_item("t_p", p.t_p)?;
    d.set_item("t1", p.t1)?;
    d.set_item("t_m", p.t_m)?;
    d.set_item("z_fm", p.z_fm)?;
    d.set_item("v_xhs", p.v_xhs)?;
    d.set_item("v_xhe", p.v_xhe)?;
    d.set_item("a0", p.a0)?;
    d.set_item("hip_x_start", p.hip_x_start)?;
    d.set_item("hip_x_mid", p.hip_x_mid)?;
    d.set_item("hip_x_end", p.hip_x_end)?;
    d.set_item("hip_height", p.hip_height)?;
    d.set_item("lateral_shift", p.lateral_shift)?;
    d.set_item("foot_spacing", p.foot_spacing)?;
    d.set_item("steps", p.steps)?;
    d.set_item("first_stance", side_name(p.first_stance))?;
    d.set_item("t_start", p.t_start)?;
    d.set_item("t_end", p.t_end)?;
    d.set_item("t_hold", p.t_hold)?;
    Ok(d)
}

fn samples_dict<'py>(
    py: Python<'py>,
    gait: &Gait,
    ts: Vec<f64>,
    d: Derivative,
) -> PyResult<Bound<'py, PyDict>> {
    check_finite("t", &ts)?;
    let n = ts.len();
    let g = *gait;
    let run = || {
        let (mut hip, mut lf, mut rf) = (
            Vec::with_capacity(3 * n),
            Vec::with_capacity(3 * n),
            Vec::with_capacity(3 * n),
        );
        let (mut phase, mut zmp, mut step) = (
            Vec::with_capacity(n),
            Vec::with_capacity(2 * n),
            Vec::with_capacity(n),
        );
        for &t in &ts {
            let s = g.eval(t, d);
            hip.extend_from_slice(s.hip.as_slice());
            lf.extend_from_slice(s.left_foot.as_slice());
            rf.extend_from_slice(s.right_foot.as_slice());
            phase.push(s.phase.code());
            zmp.extend_from_slice(s.zmp_ref.as_slice());
            step.push(s.step.map_or(-1i64, |k| k as i64));
        }
        (hip, lf, rf, phase, zmp, step)
    };
    let (hip, lf, rf, phase, zmp, step) = if n > DETACH_ABOVE {
        py.detach(run)
    } else {
        run()
    };
    let out = PyDict::new(py);
    out.set_item("t", to_numpy(py, ts, &[n])?)?;
    out.set_item("hip", to_numpy(py, hip, &[n, 3])?)?;
    out.set_item("left_foot", to_numpy(py, lf, &[n, 3])?)?;
    out.set_item("right_foot", to_numpy(py, rf, &[n, 3])?)?;
    out.set_item("phase", to_numpy(py, phase, &[n])?)?;
    out.set_item("zmp_ref", to_numpy(py, zmp, &[n, 2])?)?;
    out.set_item("step", to_numpy(py, step, &[n])?)?;
    Ok(out)
}

fn time_vec(t: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    Ok(match input(t)? {
        Input::Scalar(x) => vec![x],
        Input::Array(a) => a.as_array().iter().copied().collect(),
    })
}

#[pymethods]
impl PyGait {
    #[new]
    #[pyo3(signature = (*, step_length=G.step_length, period=G.period, t_s=G.t_s, t_p=G.t_p, t1=G.t1, t_m=G.t_m,
        z_fm=G.z_fm, v_xhs=G.v_xhs, v_xhe=G.v_xhe, a0=G.a0, hip_x_start=G.hip_x_start, hip_x_mid=G.hip_x_mid,
        hip_x_end=G.hip_x_end, hip_height=G.hip_height, lateral_shift=G.lateral_shift, foot_spacing=G.foot_spacing,
        steps=G.steps, first_stance="left", t_start=G.t_start, t_end=G.t_end, t_hold=G.t_hold))]
    #[pyo3(
        text_signature = "(*, step_length=0.03, period=1.8, t_s=0.8, t_p=0.8, t1=0.4, t_m=0.4, z_fm=0.012, v_xhs=0.02, v_xhe=0.02, a0=0.0, hip_x_start=0.015, hip_x_mid=0.02, hip_x_end=0.025, hip_height=0.19, lateral_shift=1.5, foot_spacing=0.08, steps=10, first_stance='left', t_start=1.0, t_end=0.5, t_hold=0.2)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        step_length: f64,
        period: f64,
        t_s: f64,
        t_p: f64,
        t1: f64,
        t_m: f64,
        z_fm: f64,
        v_xhs: f64,
        v_xhe: f64,
        a0: f64,
        hip_x_start: f64,
        hip_x_mid: f64,
        hip_x_end: f64,
        hip_height: f64,
        lateral_shift: f64,
        foot_spacing: f64,
        steps: usize,
        first_stance: &str,
        t_start: f64,
        t_end: f64,
        t_hold: f64,
    ) -> PyResult<Self> {
        let p = GaitParams {
            step_length,
            period,
            t_s,
            t_p,
            t1,
            t_m,
            z_fm,
            v_xhs,
            v_xhe,
            a0,
            hip_x_start,
            hip_x_mid,
            hip_x_end,
            hip_height,
            lateral_shift,
            foot_spacing,
            steps,
            first_stance: side("first_stance", first_stance)?,
            t_start,
            t_end,
            t_hold,
        };
        Ok(Self {
            inner: Gait::new(p).py()?,
        })
    }

    /// The ``[gait]`` of a settings file (read over the defaults and checked).
    ///
    /// Parameters
    /// ----------
    /// path : str
    ///     The TOML file (the format of ``dany config``; ``dany design`` saves it).
    #[staticmethod]
    fn from_toml(path: std::path::PathBuf) -> PyResult<Self> {
        let config = crate::config::load(Some(&path))?;
        Ok(Self {
            inner: Gait::new(config.gait_params().py()?).py()?,
        })
    }

    /// A settings file with this gait as its ``[gait]``, the other sections the defaults.
    ///
    /// Parameters
    /// ----------
    /// path : str, optional
    ///     Where to write it; the text is returned either way.
    #[pyo3(signature = (path=None))]
    fn to_toml(&self, path: Option<std::path::PathBuf>) -> PyResult<String> {
        let config = dany_sim::config::Config {
            gait: dany_sim::config::GaitSection::from_params(self.inner.params()),
            ..Default::default()
        };
        let text = config.to_toml();
        if let Some(p) = path {
            std::fs::write(&p, &text)
                .map_err(|e| DanyError::new_err(format!("{}: {e}", p.display())))?;
        }
        Ok(text)
    }

    /// Total duration of the walk in [s].
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// The parameters as a dict (the constructor's keywords).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        params_dict(py, self.inner.params())
    }

    /// Checks that both feet stay within the legs' reach over the whole walk (sampled
    /// every 10 ms); ``dany.walk.walk`` does it before walking.
    ///
    /// Parameters
    /// ----------
    /// legs : LegGeometry, optional
    ///     The legs (default: the Dany walker's, ``LegGeometry()``).
    ///
    /// Raises
    /// ------
    /// DanyError
    ///     The first pose out of reach, naming the gait's hip_height and step_length.
    #[pyo3(signature = (legs=None))]
    fn check_reach(
        &self,
        legs: Option<PyRef<'_, crate::kinematics::PyLegGeometry>>,
    ) -> PyResult<()> {
        let g = legs.map_or(LegGeometry::DANY_WALKER, |l| l.inner);
        dany_core::kinematics::check_gait_reach(&self.inner, &g).py()
    }

    /// Samples the walk at given times.
    ///
    /// Parameters
    /// ----------
    /// t : float or array_like, shape (T,)
    ///     Times from the start of the walk in [s].
    /// derivative : int
    ///     0 positions [m], 1 velocities [m/s], 2 accelerations [m/s^2].
    ///
    /// Returns
    /// -------
    /// dict of str to ndarray
    ///     ``t`` (T,) [s]; ``hip``, ``left_foot``, ``right_foot`` (T, 3) [m] (world
    ///     frame); ``phase`` (T,) (0 double support, 1 left foot standing, 2 right foot
    ///     standing); ``zmp_ref`` (T, 2) [m], the planned ZMP set point; ``step`` (T,),
    ///     the step index (-1 before the first).
    #[pyo3(signature = (t, derivative=0))]
    fn sample<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        derivative: u32,
    ) -> PyResult<Bound<'py, PyDict>> {
        let d = self::derivative(derivative)?;
        samples_dict(py, &self.inner, time_vec(t)?, d)
    }

    /// Samples the walk every `dt` from 0 to its duration.
    ///
    /// Parameters
    /// ----------
    /// dt : float
    ///     Sampling period in [s], > 0.
    /// derivative : int
    ///     0 positions [m], 1 velocities [m/s], 2 accelerations [m/s^2].
    ///
    /// Returns
    /// -------
    /// dict of str to ndarray
    ///     As for :meth:`sample`.
    #[pyo3(signature = (dt, derivative=0))]
    fn grid<'py>(&self, py: Python<'py>, dt: f64, derivative: u32) -> PyResult<Bound<'py, PyDict>> {
        let d = self::derivative(derivative)?;
        let ts = self.inner.times(dt).py()?;
        samples_dict(py, &self.inner, ts, d)
    }

    fn __repr__(&self) -> String {
        let p = self.inner.params();
        format!(
            "Gait(step_length={}, period={}, t_s={}, steps={}, duration={})",
            p.step_length,
            p.period,
            p.t_s,
            p.steps,
            self.inner.duration()
        )
    }
}

fn candidate(d: &Bound<'_, PyDict>) -> PyResult<GaitCandidate> {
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
                    "unknown candidate parameter {key:?}; known: period, t_s, t_p, t1, t_m, z_fm, v_xhs, v_xhe, step_length"
                )));
            }
        };
        *slot = Some(v);
    }
    Ok(c)
}

fn geometry_of(g: Option<PyRef<'_, crate::kinematics::PyLegGeometry>>) -> LegGeometry {
    g.map_or(LegGeometry::DANY_WALKER, |g| g.inner)
}

fn model_of(m: Option<PyRef<'_, crate::kinematics::PyBipedMassModel>>) -> BipedMassModel {
    m.map_or(BipedMassModel::DANY_WALKER, |m| m.inner)
}

/// Chooses the gaits that keep the ZMP criterion [4.8] (section 5.6, step 3).
///
/// Each candidate's multibody ZMP [4.5]-[4.6] (point-mass links through the leg's
/// inverse kinematics) is computed along the whole walk and compared with the support
/// polygon of the feet in contact.
///
/// Parameters
/// ----------
/// candidates : sequence of dict of str to float
///     Each a dict of some of ``period``, ``t_s``, ``t_p``, ``t1``, ``t_m`` [s],
///     ``z_fm``, ``step_length`` [m], ``v_xhs``, ``v_xhe`` [m/s]; the rest from `base`.
/// base : Gait, optional
///     The gait whose other parameters the candidates share; the default :class:`Gait`.
/// geometry : LegGeometry, optional
///     The leg; the Dany walker's by default.
/// model : BipedMassModel, optional
///     The link masses; the Dany walker's by default.
/// dt : float
///     Sampling period of the check in [s], > 0.
/// foot_length : float
///     Sole length in [m], > 0.
/// foot_width : float
///     Sole width in [m], > 0.
/// min_margin : float
///     Smallest accepted distance of the ZMP inside the polygon in [m].
///
/// Returns
/// -------
/// dict
///     ``accepted``: list of dicts ``index``, ``params``, ``worst_margin`` [m],
///     ``worst_time`` [s], best worst-case margin first; ``rejected``: the same plus
///     ``reason``.
#[pyfunction]
#[pyo3(signature = (candidates, base=None, *, geometry=None, model=None, dt=0.01, foot_length=0.10, foot_width=0.06, min_margin=0.0))]
#[allow(clippy::too_many_arguments)]
fn choose_gait<'py>(
    py: Python<'py>,
    candidates: Vec<Bound<'py, PyDict>>,
    base: Option<PyRef<'py, PyGait>>,
    geometry: Option<PyRef<'py, crate::kinematics::PyLegGeometry>>,
    model: Option<PyRef<'py, crate::kinematics::PyBipedMassModel>>,
    dt: f64,
    foot_length: f64,
    foot_width: f64,
    min_margin: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let cands = candidates
        .iter()
        .map(candidate)
        .collect::<PyResult<Vec<_>>>()?;
    let base = base.map_or(G, |b| *b.inner.params());
    let (geo, m) = (geometry_of(geometry), model_of(model));
    let opts = ChooseOptions {
        dt,
        foot_length,
        foot_width,
        min_margin,
        ..ChooseOptions::default()
    };
    let choice = py
        .detach(|| tr::choose_gait(&geo, &m, &opts, &base, &cands))
        .py()?;
    let out = PyDict::new(py);
    let acc = PyList::empty(py);
    for o in &choice.accepted {
        let d = PyDict::new(py);
        d.set_item("index", o.index)?;
        d.set_item("params", params_dict(py, &o.params)?)?;
        d.set_item("worst_margin", o.worst_margin)?;
        d.set_item("worst_time", o.worst_time)?;
        acc.append(d)?;
    }
    let rej = PyList::empty(py);
    for o in &choice.rejected {
        let d = PyDict::new(py);
        d.set_item("index", o.index)?;
        d.set_item("params", params_dict(py, &o.params)?)?;
        d.set_item("worst_margin", o.worst_margin)?;
        d.set_item("worst_time", o.worst_time)?;
        d.set_item(
            "reason",
            o.rejection
                .as_ref()
                .map(|r| r.to_string())
                .unwrap_or_default(),
        )?;
        rej.append(d)?;
    }
    out.set_item("accepted", acc)?;
    out.set_item("rejected", rej)?;
    Ok(out)
}

/// The multibody ZMP [4.5]-[4.6] of a gait and its support-polygon margin.
///
/// Parameters
/// ----------
/// gait : Gait
///     The walk.
/// geometry : LegGeometry, optional
///     The leg; the Dany walker's by default.
/// model : BipedMassModel, optional
///     The link masses; the Dany walker's by default.
/// dt : float
///     Sampling period in [s], > 0.
/// foot_length : float
///     Sole length in [m], > 0.
/// foot_width : float
///     Sole width in [m], > 0.
///
/// Returns
/// -------
/// dict of str to ndarray
///     ``t`` (T,) [s], ``zmp`` (T, 2) [m], ``margin`` (T,) [m] (positive inside);
///     ``dany.trajectory.gait_zmp`` returns it as a ``dany.results.GaitZmp``
///     (``plot()``, ``share_inside()``, ``to_pandas()``).
#[pyfunction]
#[pyo3(signature = (gait, *, geometry=None, model=None, dt=0.01, foot_length=0.10, foot_width=0.06))]
fn gait_zmp<'py>(
    py: Python<'py>,
    gait: PyRef<'py, PyGait>,
    geometry: Option<PyRef<'py, crate::kinematics::PyLegGeometry>>,
    model: Option<PyRef<'py, crate::kinematics::PyBipedMassModel>>,
    dt: f64,
    foot_length: f64,
    foot_width: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let (geo, m) = (geometry_of(geometry), model_of(model));
    let opts = ChooseOptions {
        dt,
        foot_length,
        foot_width,
        ..ChooseOptions::default()
    };
    let g = gait.inner;
    let tr = py.detach(|| tr::gait_zmp(&g, &geo, &m, &opts)).py()?;
    let n = tr.t.len();
    let out = PyDict::new(py);
    out.set_item("t", to_numpy(py, tr.t, &[n])?)?;
    out.set_item(
        "zmp",
        to_numpy(py, tr.zmp.into_iter().flatten().collect(), &[n, 2])?,
    )?;
    out.set_item("margin", to_numpy(py, tr.margin, &[n])?)?;
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(interpolate, m)?)?;
    m.add_function(wrap_pyfunction!(polyval, m)?)?;
    m.add_function(wrap_pyfunction!(hip_z, m)?)?;
    m.add_function(wrap_pyfunction!(hip_x, m)?)?;
    m.add_function(wrap_pyfunction!(foot_x, m)?)?;
    m.add_function(wrap_pyfunction!(foot_z, m)?)?;
    m.add_function(wrap_pyfunction!(choose_gait, m)?)?;
    m.add_function(wrap_pyfunction!(gait_zmp, m)?)?;
    m.add_class::<PyGait>()?;
    Ok(())
}
