//! The one mapping from Rust errors to Python exceptions.
//!
//! Every parameter error is a `dany.DanyError`, a subclass of `ValueError`, so that
//! `except ValueError` works as users expect.

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    _dany,
    DanyError,
    PyValueError,
    "A parameter is out of range, not finite, mismatched or malformed. A ValueError."
);

/// A count given from Python (any int) as a `usize`, at least `min`: a negative count is
/// an error naming the parameter, not an OverflowError.
pub fn count(parameter: &str, value: i64, min: i64) -> PyResult<usize> {
    if value < min {
        return Err(DanyError::new_err(format!(
            "{parameter} = {value}: accepted an integer >= {min}"
        )));
    }
    usize::try_from(value)
        .map_err(|_| DanyError::new_err(format!("{parameter} = {value}: too large")))
}

/// Converts a dany-core error into a Python exception.
pub fn core_err(e: dany_core::Error) -> PyErr {
    DanyError::new_err(e.to_string())
}

/// Converts a dany-sim error into a Python exception.
pub fn sim_err(e: dany_sim::Error) -> PyErr {
    DanyError::new_err(e.to_string())
}

/// Extension trait: `.py()?` on a core or sim result.
pub trait IntoPy<T> {
    /// Maps the error to a Python exception.
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for Result<T, dany_core::Error> {
    fn py(self) -> PyResult<T> {
        self.map_err(core_err)
    }
}

impl<T> IntoPy<T> for Result<T, dany_sim::Error> {
    fn py(self) -> PyResult<T> {
        self.map_err(sim_err)
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("DanyError", m.py().get_type::<DanyError>())?;
    Ok(())
}
