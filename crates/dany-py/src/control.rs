//! Bindings of `dany_core::control`: the PID family, state feedback, state-space plants.

use dany_core::control::{DiscreteStateSpace, Pid, PidParams, StateFeedback};
use dany_core::nalgebra::DMatrix;
use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;

use crate::arrays;
use crate::errors::{DanyError, IntoPy};

/// A discrete PID controller [4.31]-[4.34] with output limits and anti-windup.
#[pyclass(name = "PID", module = "dany._dany")]
pub struct PyPid {
    inner: Pid,
}

#[pymethods]
impl PyPid {
    #[new]
    #[pyo3(signature = (kp, ki=0.0, kd=0.0, *, dt, output_min=f64::NEG_INFINITY, output_max=f64::INFINITY))]
    fn new(kp: f64, ki: f64, kd: f64, dt: f64, output_min: f64, output_max: f64) -> PyResult<Self> {
        let params = PidParams::new(kp, ki, kd, dt).with_limits(output_min, output_max);
        Ok(Self {
            inner: Pid::new(params).py()?,
        })
    }

    /// One tick: the output for this set point and measurement.
    fn step(&mut self, setpoint: f64, measured: f64) -> PyResult<f64> {
        self.inner.step(setpoint, measured).py()
    }

    /// Back to the reset state.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// The error integral [error unit * s].
    #[getter]
    fn integral(&self) -> f64 {
        self.inner.integral()
    }

    fn __repr__(&self) -> String {
        let p = self.inner.params();
        format!(
            "PID(kp={}, ki={}, kd={}, dt={}, output_min={}, output_max={})",
            p.kp, p.ki, p.kd, p.dt, p.output_min, p.output_max
        )
    }
}

/// Full state feedback u = -(k1 x1 + ... + kn xn) [4.35].
#[pyclass(name = "StateFeedback", module = "dany._dany")]
pub struct PyStateFeedback {
    inner: StateFeedback,
}

#[pymethods]
impl PyStateFeedback {
    #[new]
    fn new(gains: Vec<f64>) -> PyResult<Self> {
        Ok(Self {
            inner: StateFeedback::new(&gains).py()?,
        })
    }

    /// u = -k . x
    fn control(&self, x: Vec<f64>) -> PyResult<f64> {
        self.inner.control(&x).py()
    }

    /// The gains.
    #[getter]
    fn gains(&self) -> Vec<f64> {
        self.inner.gains().to_vec()
    }
}

fn matrix(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<DMatrix<f64>> {
    let a = arrays::as_f64_array(obj)?;
    let shape = a.shape().to_vec();
    let (r, c) = match shape.as_slice() {
        [r, c] => (*r, *c),
        [n] => (*n, 1),
        [] => (1, 1),
        _ => {
            return Err(DanyError::new_err(format!(
                "{name} must be a 2-D array, got shape {shape:?}"
            )));
        }
    };
    let data: Vec<f64> = a.as_array().iter().copied().collect();
    Ok(DMatrix::from_row_slice(r, c, &data))
}

fn matrix_to_numpy<'py>(py: Python<'py>, m: &DMatrix<f64>) -> PyResult<Bound<'py, PyAny>> {
    let data: Vec<f64> = (0..m.nrows())
        .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
        .collect();
    arrays::to_numpy(py, data, &[m.nrows(), m.ncols()])
}

/// A discrete linear plant x+ = A x + B u, y = C x + D u ([4.24]-[4.27]).
#[pyclass(name = "DiscreteStateSpace", module = "dany._dany")]
pub struct PyDiscreteStateSpace {
    inner: DiscreteStateSpace,
}

#[pymethods]
impl PyDiscreteStateSpace {
    #[new]
    fn new(
        a: &Bound<'_, PyAny>,
        b: &Bound<'_, PyAny>,
        c: &Bound<'_, PyAny>,
        d: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let inner = DiscreteStateSpace::new(
            matrix("A", a)?,
            matrix("B", b)?,
            matrix("C", c)?,
            matrix("D", d)?,
        )
        .py()?;
        Ok(Self { inner })
    }

    /// Zero-order-hold discretisation of x' = A x + B u, y = C x + D u at `dt` [s].
    #[staticmethod]
    fn from_continuous(
        a: &Bound<'_, PyAny>,
        b: &Bound<'_, PyAny>,
        c: &Bound<'_, PyAny>,
        d: &Bound<'_, PyAny>,
        dt: f64,
    ) -> PyResult<Self> {
        let inner = DiscreteStateSpace::from_continuous(
            matrix("A", a)?,
            matrix("B", b)?,
            matrix("C", c)?,
            matrix("D", d)?,
            dt,
        )
        .py()?;
        Ok(Self { inner })
    }

    /// y_{k+n} = a_0 y_k + ... + a_{n-1} y_{k+n-1} + b u_k [4.26].
    #[staticmethod]
    fn from_difference_equation(a: Vec<f64>, b: f64) -> PyResult<Self> {
        Ok(Self {
            inner: DiscreteStateSpace::from_difference_equation(&a, b).py()?,
        })
    }

    /// One sample: returns y_k and advances the state.
    fn step(&mut self, u: Vec<f64>) -> PyResult<Vec<f64>> {
        let mut y = vec![0.0; self.inner.outputs()];
        self.inner.step(&u, &mut y).py()?;
        Ok(y)
    }

    /// Simulates an input sequence of shape (T, p); returns outputs (T, m).
    fn simulate<'py>(
        &mut self,
        py: Python<'py>,
        u: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let arr = arrays::as_f64_array(u)?;
        let p = self.inner.inputs();
        let shape = arr.shape().to_vec();
        let steps = match shape.as_slice() {
            [t] if p == 1 => *t,
            [t, q] if *q == p => *t,
            _ => {
                return Err(DanyError::new_err(format!(
                    "u must have shape (T, {p}), got {shape:?}"
                )));
            }
        };
        let data: Vec<f64> = arr.as_array().iter().copied().collect();
        let y = self.inner.simulate(&data).py()?;
        arrays::to_numpy(py, y, &[steps, self.inner.outputs()])
    }

    /// The state x_k.
    #[getter]
    fn get_state(&self) -> Vec<f64> {
        self.inner.state().to_vec()
    }

    #[setter]
    fn set_state(&mut self, x: Vec<f64>) -> PyResult<()> {
        self.inner.set_state(&x).py()
    }

    /// The matrices (A, B, C, D) as numpy arrays.
    #[getter]
    fn matrices<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
    )> {
        let (a, b, c, d) = self.inner.matrices();
        Ok((
            matrix_to_numpy(py, a)?,
            matrix_to_numpy(py, b)?,
            matrix_to_numpy(py, c)?,
            matrix_to_numpy(py, d)?,
        ))
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPid>()?;
    m.add_class::<PyStateFeedback>()?;
    m.add_class::<PyDiscreteStateSpace>()?;
    Ok(())
}
