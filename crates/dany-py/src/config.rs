//! Bindings of `dany_sim::config`: the default robot's settings as TOML, and settings
//! files read over them. Conversion only.

use std::path::Path;

use dany_sim::config::Config;
use pyo3::prelude::*;

use crate::errors::{DanyError, IntoPy};

/// The settings of the file at `path` over the defaults, or the defaults.
pub(crate) fn load(path: Option<&Path>) -> PyResult<Config> {
    match path {
        None => Ok(Config::default()),
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| DanyError::new_err(format!("{}: {e}", p.display())))?;
            Config::from_toml(&text, &p.display().to_string()).py()
        }
    }
}

/// The default robot's settings as commented TOML (see `dany.config`).
///
/// Parameters
/// ----------
/// path : str, optional
///     A settings file read over the defaults (checked); the defaults when omitted.
#[pyfunction]
#[pyo3(signature = (path=None))]
fn config_toml(path: Option<std::path::PathBuf>) -> PyResult<String> {
    Ok(load(path.as_deref())?.to_toml())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(config_toml, m)?)?;
    Ok(())
}
