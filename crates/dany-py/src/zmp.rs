//! Bindings of `dany_core::zmp`: the ZMP [4.1]-[4.10] and the support polygon [4.8].
//!
//! Conversion only. Each function takes one sample (arrays of shape `(n, 3)` and so
//! on) or a time series (a leading axis `T`, `(T, n, 3)`), broadcasting inputs that
//! have no time axis over those that do. One sample without a ZMP gives `None`; a time
//! series gives NaN in the samples without one.

use std::borrow::Cow;

use dany_core::Error;
use dany_core::zmp as core;
use numpy::{PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;

use crate::arrays::{DETACH_ABOVE, as_f64_array, check_finite, to_numpy};
use crate::errors::{DanyError, IntoPy};

/// Capacity of the Python `SupportPolygon` (vertices of the hull).
const PY_POLYGON_CAPACITY: usize = 64;
type Polygon = core::SupportPolygon<PY_POLYGON_CAPACITY>;

fn bad(msg: String) -> PyErr {
    DanyError::new_err(msg)
}

/// One input of per-item rows: shape `(n, *item)` for one sample or `(T, n, *item)`
/// for a series, flattened in C order.
struct Rows<'a> {
    data: Cow<'a, [f64]>,
    series: Option<usize>,
    n: usize,
    /// Numbers per item (the product of `item`, 1 for scalars per item).
    width: usize,
}

impl Rows<'_> {
    /// The flat data of sample `t` (the only sample when not a series).
    fn at(&self, t: usize) -> &[f64] {
        let len = self.n * self.width;
        if self.series.is_some() {
            &self.data[t * len..(t + 1) * len]
        } else {
            &self.data[..]
        }
    }
}

/// The array's numbers in C (row-major) order: borrowed when the array is C-contiguous
/// (numpy's `as_slice` would also take a Fortran-ordered array, in memory order).
fn flat<'a>(arr: &'a PyReadonlyArrayDyn<'_, f64>) -> Cow<'a, [f64]> {
    let view = arr.as_array();
    match view.to_slice() {
        Some(s) => Cow::Borrowed(s),
        None => Cow::Owned(view.iter().copied().collect()),
    }
}

/// Reads `arr` as rows of `item` numbers (`item` = `[]` for one number per row, `[3]`
/// for points), checking the shape and that every number is finite.
fn rows<'a>(
    name: &str,
    arr: &'a PyReadonlyArrayDyn<'_, f64>,
    item: &[usize],
) -> PyResult<Rows<'a>> {
    let shape = arr.shape();
    let expected = || {
        let it: Vec<String> = item.iter().map(|k| k.to_string()).collect();
        let tail = if it.is_empty() {
            String::new()
        } else {
            format!(", {}", it.join(", "))
        };
        format!("{name} must have shape (n{tail}) or (T, n{tail}), got {shape:?}")
    };
    let lead = shape
        .len()
        .checked_sub(item.len())
        .ok_or_else(|| bad(expected()))?;
    if &shape[lead..] != item || !(lead == 1 || lead == 2) {
        return Err(bad(expected()));
    }
    let (series, n) = if lead == 1 {
        (None, shape[0])
    } else {
        (Some(shape[0]), shape[1])
    };
    if n == 0 {
        return Err(bad(format!("{name} must not be empty (shape {shape:?})")));
    }
    let data = flat(arr);
    check_finite(name, &data)?;
    Ok(Rows {
        data,
        series,
        n,
        width: item.iter().product(),
    })
}

/// The common number of samples of the inputs that are series, and the number of items
/// every input must share.
fn common(inputs: &[(&str, &Rows<'_>)]) -> PyResult<(Option<usize>, usize)> {
    let (first_name, first) = inputs[0];
    let mut series: Option<(&str, usize)> = None;
    for &(name, r) in inputs {
        if r.n != first.n {
            return Err(bad(format!(
                "{name} has {} items, {first_name} has {}: one per link or point",
                r.n, first.n
            )));
        }
        if let Some(t) = r.series {
            match series {
                Some((other, t0)) if t0 != t => {
                    return Err(bad(format!("{name} has {t} samples, {other} has {t0}")));
                }
                _ => series = Some((name, t)),
            }
        }
    }
    Ok((series.map(|s| s.1), first.n))
}

/// Runs `f` on every sample (`samples` of them, or 1), with the GIL released when
/// the work is large. `NoVerticalLoad` becomes NaN; any other error is raised.
fn run_series<const D: usize, F>(
    py: Python<'_>,
    samples: usize,
    work: usize,
    f: F,
) -> PyResult<Vec<f64>>
where
    F: Fn(usize) -> Result<[f64; D], Error> + Send + Sync,
{
    let go = || -> Result<Vec<f64>, Error> {
        let mut out = Vec::with_capacity(samples * D);
        for t in 0..samples {
            match f(t) {
                Ok(z) => out.extend_from_slice(&z),
                Err(Error::NoVerticalLoad { .. }) => out.extend_from_slice(&[f64::NAN; D]),
                Err(e) => return Err(e),
            }
        }
        Ok(out)
    };
    let out = if work > DETACH_ABOVE {
        py.detach(go)
    } else {
        go()
    };
    out.py()
}

/// A single result: `None` without a ZMP, else the value (a float for `D = 1`, an
/// array of shape `(D,)` otherwise).
fn single<'py, const D: usize>(
    py: Python<'py>,
    r: Result<[f64; D], Error>,
) -> PyResult<Bound<'py, PyAny>> {
    match r {
        Ok(z) if D == 1 => z[0].into_bound_py_any(py),
        Ok(z) => to_numpy(py, z.to_vec(), &[D]),
        Err(Error::NoVerticalLoad { .. }) => Ok(py.None().into_bound(py)),
        Err(e) => Err(e).py(),
    }
}

/// Finishes a function: one sample or a series of shape `(T, D)` (`(T,)` for `D = 1`).
fn finish<'py, const D: usize, F>(
    py: Python<'py>,
    series: Option<usize>,
    work: usize,
    f: F,
) -> PyResult<Bound<'py, PyAny>>
where
    F: Fn(usize) -> Result<[f64; D], Error> + Send + Sync,
{
    match series {
        None => single(py, f(0)),
        Some(t) => {
            let out = run_series(py, t, work, f)?;
            if D == 1 {
                to_numpy(py, out, &[t])
            } else {
                to_numpy(py, out, &[t, D])
            }
        }
    }
}

fn points3(data: &[f64]) -> &[[f64; 3]] {
    data.as_chunks::<3>().0
}

/// ZMP of forces at points plus free torques [4.1]-[4.4] (see dany.zmp.from_wrenches).
#[pyfunction]
#[pyo3(signature = (points, forces, torques=None, min_force=core::DEFAULT_MIN_FORCE))]
#[pyo3(text_signature = "(points, forces, torques=None, min_force=0.001)")]
fn zmp_from_wrenches<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    forces: &Bound<'py, PyAny>,
    torques: Option<&Bound<'py, PyAny>>,
    min_force: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let (pa, fa) = (as_f64_array(points)?, as_f64_array(forces)?);
    let ta = torques.map(as_f64_array).transpose()?;
    let p = rows("points", &pa, &[3])?;
    let f = rows("forces", &fa, &[3])?;
    let t = ta.as_ref().map(|a| rows("torques", a, &[3])).transpose()?;
    let mut all = vec![("points", &p), ("forces", &f)];
    if let Some(t) = &t {
        all.push(("torques", t));
    }
    let (series, n) = common(&all)?;
    finish(py, series, series.unwrap_or(1) * n, |k| {
        core::from_wrenches(
            points3(p.at(k)),
            points3(f.at(k)),
            t.as_ref().map(|t| points3(t.at(k))),
            min_force,
        )
    })
}

/// ZMP of a multibody [4.5]-[4.6] (see dany.zmp.from_multibody).
#[pyfunction]
#[pyo3(signature = (masses, positions, accelerations, inertias=None, angular_accelerations=None, g=core::STANDARD_GRAVITY, min_force=core::DEFAULT_MIN_FORCE))]
#[pyo3(
    text_signature = "(masses, positions, accelerations, inertias=None, angular_accelerations=None, g=9.81, min_force=0.001)"
)]
#[allow(clippy::too_many_arguments)]
fn zmp_from_multibody<'py>(
    py: Python<'py>,
    masses: &Bound<'py, PyAny>,
    positions: &Bound<'py, PyAny>,
    accelerations: &Bound<'py, PyAny>,
    inertias: Option<&Bound<'py, PyAny>>,
    angular_accelerations: Option<&Bound<'py, PyAny>>,
    g: f64,
    min_force: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let (ma, pa, aa) = (
        as_f64_array(masses)?,
        as_f64_array(positions)?,
        as_f64_array(accelerations)?,
    );
    let ia = inertias.map(as_f64_array).transpose()?;
    let wa = angular_accelerations.map(as_f64_array).transpose()?;
    let m = rows("masses", &ma, &[])?;
    let p = rows("positions", &pa, &[3])?;
    let a = rows("accelerations", &aa, &[3])?;
    let i = ia.as_ref().map(|x| rows("inertias", x, &[3])).transpose()?;
    let w = wa
        .as_ref()
        .map(|x| rows("angular_accelerations", x, &[3]))
        .transpose()?;
    let mut all = vec![("masses", &m), ("positions", &p), ("accelerations", &a)];
    if let Some(i) = &i {
        all.push(("inertias", i));
    }
    if let Some(w) = &w {
        all.push(("angular_accelerations", w));
    }
    let (series, n) = common(&all)?;
    finish(py, series, series.unwrap_or(1) * n, |k| {
        core::from_multibody(
            m.at(k),
            points3(p.at(k)),
            points3(a.at(k)),
            i.as_ref().map(|i| points3(i.at(k))),
            w.as_ref().map(|w| points3(w.at(k))),
            g,
            min_force,
        )
    })
}

/// One point per sample: shape `(3,)` or `(T, 3)`.
fn vector3<'a>(name: &str, arr: &'a PyReadonlyArrayDyn<'_, f64>) -> PyResult<Rows<'a>> {
    let shape = arr.shape();
    if shape.last() != Some(&3) || shape.len() > 2 {
        return Err(bad(format!(
            "{name} must have shape (3,) or (T, 3), got {shape:?}"
        )));
    }
    let data = flat(arr);
    check_finite(name, &data)?;
    Ok(Rows {
        data,
        series: (shape.len() == 2).then(|| shape[0]),
        n: 1,
        width: 3,
    })
}

/// Cart-table ZMP from the centre of mass (see dany.zmp.from_com).
#[pyfunction]
#[pyo3(signature = (com, com_acceleration, mass, g=core::STANDARD_GRAVITY, min_force=core::DEFAULT_MIN_FORCE))]
#[pyo3(text_signature = "(com, com_acceleration, mass, g=9.81, min_force=0.001)")]
fn zmp_from_com<'py>(
    py: Python<'py>,
    com: &Bound<'py, PyAny>,
    com_acceleration: &Bound<'py, PyAny>,
    mass: f64,
    g: f64,
    min_force: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let (ca, aa) = (as_f64_array(com)?, as_f64_array(com_acceleration)?);
    let c = vector3("com", &ca)?;
    let a = vector3("com_acceleration", &aa)?;
    let (series, _) = common(&[("com", &c), ("com_acceleration", &a)])?;
    let at = |r: &Rows<'_>, k: usize| -> [f64; 3] { points3(r.at(k))[0] };
    finish(py, series, series.unwrap_or(1), |k| {
        core::from_com(mass, at(&c, k), at(&a, k), g, min_force)
    })
}

/// Broadcasts array-likes together (numpy rules); returns the flat data and the shape
/// (`None` when every input is a number).
fn broadcast<'py>(
    py: Python<'py>,
    inputs: &[(&str, &Bound<'py, PyAny>)],
    finite: &[bool],
) -> PyResult<(Vec<Vec<f64>>, Option<Vec<usize>>)> {
    let arrays: Vec<PyReadonlyArrayDyn<'py, f64>> = inputs
        .iter()
        .map(|(_, x)| as_f64_array(x))
        .collect::<PyResult<_>>()?;
    let all_scalar = arrays.iter().all(|a| a.ndim() == 0);
    let np = py.import("numpy")?;
    let objs: Vec<Bound<'py, PyAny>> = arrays.iter().map(|a| a.as_any().clone()).collect();
    let b = np
        .getattr("broadcast_arrays")?
        .call1(pyo3::types::PyTuple::new(py, &objs)?)
        .map_err(|_| {
            let shapes: Vec<String> = inputs
                .iter()
                .zip(&arrays)
                .map(|((n, _), a)| format!("{n} {:?}", a.shape()))
                .collect();
            bad(format!(
                "shapes do not broadcast together: {}",
                shapes.join(", ")
            ))
        })?;
    let mut out = Vec::new();
    let mut shape = Vec::new();
    for (k, item) in b.try_iter()?.enumerate() {
        let arr = as_f64_array(&item?)?;
        shape = arr.shape().to_vec();
        let data: Vec<f64> = arr.as_array().iter().copied().collect();
        if finite[k] {
            check_finite(inputs[k].0, &data)?;
        }
        out.push(data);
    }
    Ok((out, (!all_scalar).then_some(shape)))
}

fn scalar_or_array<'py>(
    py: Python<'py>,
    values: Vec<f64>,
    shape: Option<Vec<usize>>,
) -> PyResult<Bound<'py, PyAny>> {
    match shape {
        None if values[0].is_nan() => Ok(py.None().into_bound(py)),
        None => values[0].into_bound_py_any(py),
        Some(s) => to_numpy(py, values, &s),
    }
}

/// Sagittal ZMP from the ankle pitch torque [4.7] (see dany.zmp.from_ankle_torque).
#[pyfunction]
#[pyo3(signature = (ankle_torque, vertical_force, horizontal_force=None, ankle_height=None, min_force=core::DEFAULT_MIN_FORCE))]
#[pyo3(
    text_signature = "(ankle_torque, vertical_force, horizontal_force=None, ankle_height=None, min_force=0.001)"
)]
fn zmp_from_ankle_torque<'py>(
    py: Python<'py>,
    ankle_torque: &Bound<'py, PyAny>,
    vertical_force: &Bound<'py, PyAny>,
    horizontal_force: Option<&Bound<'py, PyAny>>,
    ankle_height: Option<&Bound<'py, PyAny>>,
    min_force: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let zero = 0.0f64.into_bound_py_any(py)?;
    let (hf, ah) = (
        horizontal_force.unwrap_or(&zero).clone(),
        ankle_height.unwrap_or(&zero).clone(),
    );
    let inputs = [
        ("ankle_torque", ankle_torque),
        ("vertical_force", vertical_force),
        ("horizontal_force", &hf),
        ("ankle_height", &ah),
    ];
    let (d, shape) = broadcast(py, &inputs, &[true; 4])?;
    let n = d[0].len();
    let out = run_series(py, n, n, |k| {
        core::from_ankle_torque(d[0][k], d[1][k], d[2][k], d[3][k], min_force).map(|x| [x])
    })?;
    scalar_or_array(py, out, shape)
}

/// The chapter's lateral total P1 - P2 [4.10] (see dany.zmp.lateral_total).
#[pyfunction]
fn zmp_lateral_total<'py>(
    py: Python<'py>,
    p1: &Bound<'py, PyAny>,
    p2: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let none = |x: &Bound<'py, PyAny>| -> PyResult<Bound<'py, PyAny>> {
        if x.is_none() {
            f64::NAN.into_bound_py_any(py)
        } else {
            Ok(x.clone())
        }
    };
    let (p1, p2) = (none(p1)?, none(p2)?);
    let (d, shape) = broadcast(py, &[("p1", &p1), ("p2", &p2)], &[false, false])?;
    let mut out = Vec::with_capacity(d[0].len());
    for (&a, &b) in d[0].iter().zip(&d[1]) {
        // NaN marks a foot without a centre of pressure: the total has none either.
        out.push(if a.is_nan() || b.is_nan() {
            f64::NAN
        } else {
            core::lateral_total(a, b).py()?
        });
    }
    scalar_or_array(py, out, shape)
}

/// Centre of pressure of force sensors [4.9] (see dany.zmp.from_sensors).
#[pyfunction]
#[pyo3(signature = (forces, positions, min_force=core::DEFAULT_MIN_FORCE))]
#[pyo3(text_signature = "(forces, positions, min_force=0.001)")]
fn zmp_from_sensors<'py>(
    py: Python<'py>,
    forces: &Bound<'py, PyAny>,
    positions: &Bound<'py, PyAny>,
    min_force: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let (fa, pa) = (as_f64_array(forces)?, as_f64_array(positions)?);
    let f = rows("forces", &fa, &[])?;
    let ps = pa.shape().to_vec();
    // Positions: (n,) or (T, n) one coordinate per sensor; (n, d) or (T, n, d) points.
    let per_sample_1d = f.series.is_some() && ps.len() == 2 && ps == fa.shape();
    let item: Vec<usize> = match ps.len() {
        1 => vec![],
        2 if per_sample_1d => vec![],
        2 | 3 => vec![ps[ps.len() - 1]],
        _ => vec![0],
    };
    if item.first().is_some_and(|&d| !(1..=3).contains(&d)) {
        return Err(bad(format!(
            "positions must have shape (n,), (n, d), (T, n) or (T, n, d) with d in 1..3 and n = {} sensors, got {ps:?}",
            f.n
        )));
    }
    let p = rows("positions", &pa, &item)?;
    let (series, n) = common(&[("forces", &f), ("positions", &p)])?;
    let work = series.unwrap_or(1) * n;
    macro_rules! points {
        ($d:literal) => {
            finish(py, series, work, |k| {
                core::centre_of_pressure(f.at(k), p.at(k).as_chunks::<$d>().0, min_force)
            })
        };
    }
    match item.first() {
        None => finish(py, series, work, |k| {
            core::centre_of_pressure(f.at(k), p.at(k), min_force).map(|x| [x])
        }),
        Some(1) => points!(1),
        Some(2) => points!(2),
        _ => points!(3),
    }
}

/// Force-weighted ZMP of both feet, world frame (see dany.zmp.combined).
#[pyfunction]
#[pyo3(signature = (cop1, force1, cop2, force2, min_force=core::DEFAULT_MIN_FORCE))]
#[pyo3(text_signature = "(cop1, force1, cop2, force2, min_force=0.001)")]
fn zmp_combined<'py>(
    py: Python<'py>,
    cop1: &Bound<'py, PyAny>,
    force1: &Bound<'py, PyAny>,
    cop2: &Bound<'py, PyAny>,
    force2: &Bound<'py, PyAny>,
    min_force: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let cop = |name: &str, x: &Bound<'py, PyAny>| -> PyResult<Bound<'py, PyAny>> {
        // A lifted foot's centre of pressure may be None (one sample).
        if x.is_none() {
            to_numpy(py, vec![f64::NAN; 2], &[2])
        } else {
            Ok(as_f64_array(x)?.as_any().clone())
        }
        .and_then(|a| {
            let s = as_f64_array(&a)?.shape().to_vec();
            if s.last() != Some(&2) || s.len() > 2 {
                return Err(bad(format!(
                    "{name} must have shape (2,) or (T, 2), got {s:?}"
                )));
            }
            Ok(a)
        })
    };
    let (c1, c2) = (cop("cop1", cop1)?, cop("cop2", cop2)?);
    // Broadcast the forces against the cops' leading axis: give them a trailing axis.
    let np = py.import("numpy")?;
    let expand = |x: &Bound<'py, PyAny>| {
        np.getattr("expand_dims")?
            .call1((as_f64_array(x)?.as_any().clone(), -1))
    };
    let (f1, f2) = (expand(force1)?, expand(force2)?);
    let inputs = [
        ("cop1", &c1),
        ("force1", &f1),
        ("cop2", &c2),
        ("force2", &f2),
    ];
    let (d, shape) = broadcast(py, &inputs, &[false, true, false, true])?;
    let shape = shape.unwrap_or_default();
    if shape.len() > 2 {
        return Err(bad(format!(
            "force1 and force2 must be numbers or of shape (T,), got shape {shape:?}"
        )));
    }
    let series = (shape.len() == 2).then(|| shape[0]);
    let samples = series.unwrap_or(1);
    finish(py, series, samples, |k| {
        let (a, b) = (2 * k, 2 * k + 1);
        core::combined(
            [d[0][a], d[0][b]],
            d[1][a],
            [d[2][a], d[2][b]],
            d[3][a],
            min_force,
        )
    })
}

/// The four corners (4, 2) [m] of a rectangular sole (see dany.zmp.foot_corners).
#[pyfunction]
fn zmp_foot_corners<'py>(
    py: Python<'py>,
    centre: [f64; 2],
    yaw: f64,
    length: f64,
    width: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let c = core::foot_corners(centre, yaw, length, width).py()?;
    to_numpy(py, c.as_flattened().to_vec(), &[4, 2])
}

/// Ground points `(k, 2)` or `(k, 3)` (z dropped) as `(x, y)` pairs.
fn ground_points(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<(Vec<[f64; 2]>, Vec<usize>)> {
    let arr = as_f64_array(obj)?;
    let shape = arr.shape().to_vec();
    let d = *shape.last().unwrap_or(&0);
    if !(d == 2 || d == 3) {
        return Err(bad(format!(
            "{name} must have a last axis of 2 (x, y) or 3 (x, y, z), got shape {shape:?}"
        )));
    }
    let data = flat(&arr);
    check_finite(name, &data)?;
    let pts = data.chunks_exact(d).map(|c| [c[0], c[1]]).collect();
    Ok((pts, shape[..shape.len() - 1].to_vec()))
}

/// The support polygon [4.8]: the convex hull of ground contact points (x, y) [m].
///
/// Built from points of shape (n, 2) or (n, 3) (z dropped), any number; the hull keeps
/// at most 64 vertices. Degenerate hulls (one point, a segment) have no inside: their
/// margin is minus the distance to them.
///
/// Parameters
/// ----------
/// points : array_like, shape (n, 2) or (n, 3)
///     Ground contact points (sensor points, sole corners of the feet in contact) in
///     [m], world frame; n >= 1, finite.
#[pyclass(name = "SupportPolygon", module = "dany._dany", frozen)]
struct PySupportPolygon {
    inner: Polygon,
}

#[pymethods]
impl PySupportPolygon {
    #[new]
    fn new(points: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (pts, lead) = ground_points("points", points)?;
        if lead.len() != 1 {
            return Err(bad("points must have shape (n, 2) or (n, 3)".to_string()));
        }
        Ok(Self {
            inner: Polygon::from_many(&pts).py()?,
        })
    }

    /// Whether a point is inside (boundary included): the ZMP criterion [4.8].
    ///
    /// Parameters
    /// ----------
    /// p : array_like, shape (2,), (3,), (T, 2) or (T, 3)
    ///     Point(s) (x, y[, z]) in [m]; z is ignored.
    ///
    /// Returns
    /// -------
    /// bool or ndarray of bool, shape (T,)
    fn contains<'py>(&self, py: Python<'py>, p: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (pts, lead) = ground_points("p", p)?;
        if lead.is_empty() {
            return self.inner.contains(pts[0]).into_bound_py_any(py);
        }
        to_numpy(
            py,
            pts.iter()
                .map(|&q| self.inner.contains(q))
                .collect::<Vec<bool>>(),
            &lead,
        )
    }

    /// Signed distance from p to the boundary (the stability margin).
    ///
    /// Parameters
    /// ----------
    /// p : array_like, shape (2,), (3,), (T, 2) or (T, 3)
    ///     Point(s) (x, y[, z]) in [m]; z is ignored.
    ///
    /// Returns
    /// -------
    /// float or ndarray, shape (T,)
    ///     Distance in [m]: positive inside, negative outside.
    fn margin<'py>(&self, py: Python<'py>, p: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (pts, lead) = ground_points("p", p)?;
        if lead.is_empty() {
            return self.inner.margin(pts[0]).into_bound_py_any(py);
        }
        to_numpy(
            py,
            pts.iter()
                .map(|&q| self.inner.margin(q))
                .collect::<Vec<f64>>(),
            &lead,
        )
    }

    /// The hull's vertices (k, 2) [m], counter-clockwise.
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = self.inner.vertices();
        to_numpy(py, v.as_flattened().to_vec(), &[v.len(), 2])
    }

    /// True for a point or a segment.
    #[getter]
    fn is_degenerate(&self) -> bool {
        self.inner.is_degenerate()
    }

    fn __len__(&self) -> usize {
        self.inner.vertices().len()
    }

    fn __repr__(&self) -> String {
        format!("SupportPolygon({:?})", self.inner.vertices())
    }
}

/// The sagittal ZMP criterion [4.8]: x in (min, max) = (-x_a, x_b) [m].
///
/// Parameters
/// ----------
/// min : float
///     Rear end -x_a in [m].
/// max : float
///     Front end x_b in [m], >= `min`.
#[pyclass(name = "SupportInterval", module = "dany._dany", frozen)]
struct PySupportInterval {
    inner: core::SupportInterval,
}

#[pymethods]
impl PySupportInterval {
    #[new]
    fn new(min: f64, max: f64) -> PyResult<Self> {
        Ok(Self {
            inner: core::SupportInterval::new(min, max).py()?,
        })
    }

    /// Whether x is inside, ends included.
    ///
    /// Parameters
    /// ----------
    /// x : float or array_like
    ///     Sagittal ZMP position(s) in [m].
    ///
    /// Returns
    /// -------
    /// bool or ndarray of bool
    fn contains<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let arr = as_f64_array(x)?;
        let data = flat(&arr);
        check_finite("x", &data)?;
        if arr.ndim() == 0 {
            return self.inner.contains(data[0]).into_bound_py_any(py);
        }
        to_numpy(
            py,
            data.iter()
                .map(|&v| self.inner.contains(v))
                .collect::<Vec<bool>>(),
            arr.shape(),
        )
    }

    /// Signed distance to the nearer end.
    ///
    /// Parameters
    /// ----------
    /// x : float or array_like
    ///     Sagittal ZMP position(s) in [m].
    ///
    /// Returns
    /// -------
    /// float or ndarray
    ///     Distance in [m]: positive inside, negative outside.
    fn margin<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let arr = as_f64_array(x)?;
        let data = flat(&arr);
        check_finite("x", &data)?;
        if arr.ndim() == 0 {
            return self.inner.margin(data[0]).into_bound_py_any(py);
        }
        to_numpy(
            py,
            data.iter()
                .map(|&v| self.inner.margin(v))
                .collect::<Vec<f64>>(),
            arr.shape(),
        )
    }

    /// Rear end [m].
    #[getter]
    fn min(&self) -> f64 {
        self.inner.min
    }

    /// Front end [m].
    #[getter]
    fn max(&self) -> f64 {
        self.inner.max
    }

    fn __repr__(&self) -> String {
        format!(
            "SupportInterval(min={}, max={})",
            self.inner.min, self.inner.max
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ZMP_DEFAULT_MIN_FORCE", core::DEFAULT_MIN_FORCE)?;
    m.add_function(wrap_pyfunction!(zmp_from_wrenches, m)?)?;
    m.add_function(wrap_pyfunction!(zmp_from_multibody, m)?)?;
    m.add_function(wrap_pyfunction!(zmp_from_com, m)?)?;
    m.add_function(wrap_pyfunction!(zmp_from_ankle_torque, m)?)?;
    m.add_function(wrap_pyfunction!(zmp_lateral_total, m)?)?;
    m.add_function(wrap_pyfunction!(zmp_from_sensors, m)?)?;
    m.add_function(wrap_pyfunction!(zmp_combined, m)?)?;
    m.add_function(wrap_pyfunction!(zmp_foot_corners, m)?)?;
    m.add_class::<PySupportPolygon>()?;
    m.add_class::<PySupportInterval>()?;
    Ok(())
}
