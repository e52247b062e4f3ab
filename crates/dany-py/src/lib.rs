//! Python bindings of Dany: the extension module `dany._dany`.
//!
//! Conversion only: numpy arrays and floats in, numpy arrays and floats out, errors
//! mapped to Python exceptions once ([`errors`]). All the numbers are computed in
//! `dany-core` and `dany-sim`. One file per domain, each with a `register` function.
#![warn(missing_docs)]
// Python signatures with many keyword arguments and tuple returns are the interface.
#![allow(clippy::too_many_arguments, clippy::type_complexity)]

use pyo3::prelude::*;

mod arrays;
mod balance;
mod config;
mod control;
mod errors;
mod firmware;
mod fuzzy;
mod kinematics;
mod robot;
mod sim;
mod trajectory;
mod walk;
mod walk_sagittal;
mod zmp;

/// The extension module. The public API is re-exported by the `dany` package.
#[pymodule]
fn _dany(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    fuzzy::register(m)?;
    control::register(m)?;
    zmp::register(m)?;
    trajectory::register(m)?;
    kinematics::register(m)?;
    sim::register(m)?;
    config::register(m)?;
    firmware::register(m)?;
    robot::register(m)?;
    balance::register(m)?;
    walk::register(m)?;
    walk_sagittal::register(m)?;
    Ok(())
}
