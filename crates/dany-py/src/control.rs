//! Bindings of `dany_core::control`: the PID family, state feedback, state-space plants.

use dany_core::control::{DiscreteStateSpace, Pid, PidParams, StateFeedback};
use dany_core::nalgebra::DMatrix;
use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;

use crate::arrays;
use crate::errors::{DanyError, IntoPy};

/// Discrete PID [4.31]-[4.34] with output limits and anti-windup.
///
/// Parameters
/// ----------
/// kp : float
///     Proportional gain [output unit / error unit], >= 0.
/// ki : float
///     Integral gain [output unit / (error unit s)], >= 0.
/// kd : float
///     Derivative gain [output unit s / error unit], >= 0.
/// dt : float
///     Sampling period in [s], > 0.
/// output_min : float
///     Lowest output [output unit] (e.g. [rad]); default -inf.
/// output_max : float
///     Highest output [output unit]; default +inf. The integral stops growing while
///     the output is held at a limit (anti-windup).
#[pyclass(name = "PID", module = "dany._dany")]
pub struct PyPid {
    inner: Pid,
}

#[pymethods]
impl PyPid {
    #[new]
    #[pyo3(signature = (kp, ki=0.0, kd=0.0, *, dt, output_min=f64::NEG_INFINITY, output_max=f64::INFINITY))]
    #[pyo3(
        text_signature = "(kp, ki=0.0, kd=0.0, *, dt, output_min=-math.inf, output_max=math.inf)"
    )]
    fn new(kp: f64, ki: f64, kd: f64, dt: f64, output_min: f64, output_max: f64) -> PyResult<Self> {
        let params = PidParams::new(kp, ki, kd, dt).with_limits(output_min, output_max);
        Ok(Self {
            inner: Pid::new(params).py()?,
        })
    }

    /// One tick.
    ///
    /// Parameters
    /// ----------
    /// setpoint : float
    ///     Wanted value [error unit] (e.g. the lateral ZMP in [m]).
    /// measured : float
    ///     Measured value [error unit]; the error is ``setpoint - measured``.
    ///
    /// Returns
    /// -------
    /// float
    ///     The output [output unit], within [output_min, output_max].
    fn step(&mut self, setpoint: f64, measured: f64) -> PyResult<f64> {
        self.inner.step(setpoint, measured).py()
    }

    /// Back to the reset state.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// The error integral.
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

/// u = -(k1 x1 + ... + kn xn) [4.35].
///
/// Parameters
/// ----------
/// gains : sequence of float
///     k1..kn [output unit / state unit], one per state variable.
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

    /// u = -k . x.
    ///
    /// Parameters
    /// ----------
    /// x : sequence of float
    ///     The state x1..xn [state units], as many as `gains`.
    ///
    /// Returns
    /// -------
    /// float
    ///     u [output unit].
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

/// x+ = A x + B u, y = C x + D u [4.24]-[4.27].
///
/// Parameters
/// ----------
/// a, b, c, d : array_like
///     System matrices [-] (in the plant's own units of state, input and output):
///     A (n, n), B (n, p), C (m, n), D (m, p).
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

    /// Zero-order-hold discretisation of x' = A x + B u [4.24].
    ///
    /// Parameters
    /// ----------
    /// a, b, c, d : array_like
    ///     Continuous system matrices [-] (A in [1/s], B in [state unit / (input unit s)],
    ///     C and D in the output's units), shapes as for the constructor.
    /// dt : float
    ///     Sampling period in [s], > 0.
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
    ///
    /// Parameters
    /// ----------
    /// a : sequence of float
    ///     a_0..a_{n-1} [-] (dimensionless).
    /// b : float
    ///     Input gain [output unit / input unit].
    #[staticmethod]
    fn from_difference_equation(a: Vec<f64>, b: f64) -> PyResult<Self> {
        Ok(Self {
            inner: DiscreteStateSpace::from_difference_equation(&a, b).py()?,
        })
    }

    /// Returns y_k and advances the state.
    ///
    /// Parameters
    /// ----------
    /// u : sequence of float
    ///     Input u_k (length p) [input units].
    fn step(&mut self, u: Vec<f64>) -> PyResult<Vec<f64>> {
        let mut y = vec![0.0; self.inner.outputs()];
        self.inner.step(&u, &mut y).py()?;
        Ok(y)
    }

    /// Simulates inputs (T, p); returns outputs (T, m).
    ///
    /// Parameters
    /// ----------
    /// u : array_like
    ///     Inputs, shape (T, p) (or (T,) when p = 1) [input units], one row per period.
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

    /// (A, B, C, D).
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
