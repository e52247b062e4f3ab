//! Array helpers shared by the bindings: floats or numpy arrays in, the same out.

use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{Element, PyArrayDyn, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyInt};

use crate::errors::DanyError;

/// Above this many elements the GIL is released while Rust computes.
pub const DETACH_ABOVE: usize = 16_384;

/// A float, or an `f64` numpy array (any other array-like is converted by `numpy.asarray`).
pub enum Input<'py> {
    /// A Python number.
    Scalar(f64),
    /// An array.
    Array(PyReadonlyArrayDyn<'py, f64>),
}

/// Reads a number or an array-like as `f64`.
pub fn input<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Input<'py>> {
    if obj.is_instance_of::<PyFloat>() || obj.is_instance_of::<PyInt>() {
        return Ok(Input::Scalar(obj.extract::<f64>()?));
    }
    Ok(Input::Array(as_f64_array(obj)?))
}

/// Any array-like as a read-only `f64` numpy array (no copy when it already is one).
pub fn as_f64_array<'py>(obj: &Bound<'py, PyAny>) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    if let Ok(a) = obj.extract::<PyReadonlyArrayDyn<'py, f64>>() {
        return Ok(a);
    }
    let np = obj.py().import("numpy")?;
    let converted = np.getattr("asarray")?.call1((obj, "float64"))?;
    converted.extract::<PyReadonlyArrayDyn<'py, f64>>()
}

/// A ValueError naming `name` and the index of its first non-finite element.
pub fn check_finite(name: &str, values: &[f64]) -> PyResult<()> {
    // One branch-free pass (it vectorises); the index is looked for only on failure.
    let bad = values.iter().fold(false, |acc, v| acc | !v.is_finite());
    if bad {
        let i = values.iter().position(|v| !v.is_finite()).unwrap_or(0);
        return Err(crate::errors::DanyError::new_err(format!(
            "{name} must be finite: element {i} is {}",
            values[i]
        )));
    }
    Ok(())
}

/// The numpy broadcast shape of two shapes, or a ValueError naming both parameters.
pub fn broadcast_shape(
    a_name: &str,
    a: &[usize],
    b_name: &str,
    b: &[usize],
) -> PyResult<Vec<usize>> {
    let n = a.len().max(b.len());
    let mut out = vec![0; n];
    for k in 0..n {
        let da = if k + a.len() >= n {
            a[k + a.len() - n]
        } else {
            1
        };
        let db = if k + b.len() >= n {
            b[k + b.len() - n]
        } else {
            1
        };
        out[k] = match (da, db) {
            (x, y) if x == y => x,
            (1, y) => y,
            (x, 1) => x,
            _ => {
                return Err(DanyError::new_err(format!(
                    "{a_name} with shape {a:?} and {b_name} with shape {b:?} do not broadcast together"
                )));
            }
        };
    }
    Ok(out)
}

/// A Vec as a numpy array of the given shape, without a copy.
pub fn to_numpy<'py, T: Element>(
    py: Python<'py>,
    data: Vec<T>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let arr = ArrayD::from_shape_vec(IxDyn(shape), data)
        .map_err(|e| DanyError::new_err(format!("internal shape error: {e}")))?;
    Ok(PyArrayDyn::from_owned_array(py, arr).into_any())
}

/// Applies `f` elementwise to two floats or arrays with numpy broadcasting:
/// two numbers give a number, anything else an array. Inputs must be finite.
/// `f` runs without the GIL on large arrays.
pub fn map2<'py, T, F>(
    py: Python<'py>,
    names: (&str, &str),
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    mut f: F,
) -> PyResult<Bound<'py, PyAny>>
where
    T: Element + Copy + Default + Send + for<'a> IntoPyObject<'a>,
    F: FnMut(f64, f64) -> T + Send,
{
    let (ia, ib) = (input(a)?, input(b)?);
    if let (Input::Scalar(x), Input::Scalar(y)) = (&ia, &ib) {
        check_finite(names.0, &[*x])?;
        check_finite(names.1, &[*y])?;
        return f(*x, *y).into_bound_py_any(py);
    }
    let (sa, sb) = (a_shape(&ia), a_shape(&ib));
    let shape = broadcast_shape(names.0, &sa, names.1, &sb)?;
    let n: usize = shape.iter().product();
    let (owned_a, owned_b);
    let xa: &[f64] = match flat(&ia, &shape) {
        Some(s) => s,
        None => {
            owned_a = broadcast_copy(&ia, &shape);
            &owned_a
        }
    };
    let xb: &[f64] = match flat(&ib, &shape) {
        Some(s) => s,
        None => {
            owned_b = broadcast_copy(&ib, &shape);
            &owned_b
        }
    };
    // `f` may carry state (a controller stepping tick by tick): it is called in C order.
    let mut run = |xa: &[f64], xb: &[f64]| -> Vec<T> {
        let mut out = vec![T::default(); n];
        match (xa.len(), xb.len()) {
            (1, _) if n != 1 => out.iter_mut().zip(xb).for_each(|(o, &y)| *o = f(xa[0], y)),
            (_, 1) if n != 1 => out.iter_mut().zip(xa).for_each(|(o, &x)| *o = f(x, xb[0])),
            _ => out
                .iter_mut()
                .zip(xa.iter().zip(xb))
                .for_each(|(o, (&x, &y))| *o = f(x, y)),
        }
        out
    };
    check_finite(names.0, xa)?;
    check_finite(names.1, xb)?;
    let out = if n > DETACH_ABOVE {
        py.detach(|| run(xa, xb))
    } else {
        run(xa, xb)
    };
    to_numpy(py, out, &shape)
}

fn a_shape(i: &Input<'_>) -> Vec<usize> {
    match i {
        Input::Scalar(_) => vec![],
        Input::Array(arr) => arr.shape().to_vec(),
    }
}

/// The input as a flat slice when no copy is needed: a number, or a contiguous
/// array that already has the broadcast shape (or a single element).
fn flat<'a>(i: &'a Input<'_>, shape: &[usize]) -> Option<&'a [f64]> {
    match i {
        Input::Scalar(x) => Some(std::slice::from_ref(x)),
        // ndarray's as_slice is C order only (numpy's would also accept Fortran order).
        Input::Array(arr) if arr.shape() == shape || arr.len() == 1 => arr.as_array().to_slice(),
        Input::Array(_) => None,
    }
}

/// The input broadcast to `shape`, copied in C order.
fn broadcast_copy(i: &Input<'_>, shape: &[usize]) -> Vec<f64> {
    match i {
        Input::Scalar(x) => vec![*x],
        Input::Array(arr) => {
            let a = arr.as_array();
            a.broadcast(IxDyn(shape))
                .map(|v| v.iter().copied().collect())
                .unwrap_or_default()
        }
    }
}
