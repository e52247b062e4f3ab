//! Bindings of `dany_sim::firmware`: the balance loop as a C99 library, and the Rust loop
//! it equals, stepped from recorded inputs. Conversion only.

use dany_sim::firmware::{BalanceFirmware, BalanceLoop, CExport, CFloat, SENSORS};
use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays;
use crate::errors::{DanyError, IntoPy};

/// The default robot's balance loop, as the C export holds it (see `dany.firmware`).
///
/// The gains are the ``[balance]`` section (fuzzy PD, IMU term, phi_limit) of a settings
/// file over the defaults, at its ``[sim]`` control period; the sensor geometry and the
/// home roll angles are the default robot's.
///
/// Parameters
/// ----------
/// gains : str, optional
///     A settings TOML file; the built-in defaults when omitted.
#[pyclass(name = "BalanceFirmware", module = "dany._dany", frozen)]
struct PyBalanceFirmware {
    inner: BalanceFirmware,
    source: String,
}

/// A read-only (n,) or (n, k) f64 view of `obj` as a flat vector with its row count,
/// checked against `cols` columns (1 for a vector).
fn rows(name: &str, obj: &Bound<'_, PyAny>, cols: usize) -> PyResult<(Vec<f64>, usize)> {
    let a = arrays::as_f64_array(obj)?;
    let shape = a.shape().to_vec();
    let ok = match cols {
        1 => shape.len() == 1,
        k => shape.len() == 2 && shape[1] == k,
    };
    if !ok {
        let want = if cols == 1 {
            "(n,)".to_string()
        } else {
            format!("(n, {cols})")
        };
        return Err(DanyError::new_err(format!(
            "{name} must have shape {want}, got {shape:?}"
        )));
    }
    Ok((a.as_array().iter().copied().collect(), shape[0]))
}

#[pymethods]
impl PyBalanceFirmware {
    #[new]
    #[pyo3(signature = (gains=None))]
    fn new(gains: Option<std::path::PathBuf>) -> PyResult<Self> {
        let config = crate::config::load(gains.as_deref())?;
        let source = match &gains {
            Some(p) => format!("the settings file {}", p.display()),
            None => "the project's built-in defaults (`dany config`)".to_string(),
        };
        Ok(Self {
            inner: BalanceFirmware::dany_walker(&config).py()?,
            source,
        })
    }

    /// Every parameter with the C field name (``ge`` [1/m], ``dt_s`` [s], ``phi_limit_rad``
    /// [rad], ``sensor_x_m`` [m], ...).
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let f = &self.inner;
        let d = PyDict::new(py);
        d.set_item("ge", f.fuzzy.ge)?;
        d.set_item("gr", f.fuzzy.gr)?;
        d.set_item("gu", f.fuzzy.gu)?;
        d.set_item("l", f.fuzzy.l)?;
        d.set_item("dt_s", f.fuzzy.dt)?;
        d.set_item("theta", f.fuzzy.theta)?;
        d.set_item("inc", f.fuzzy.inc)?;
        d.set_item(
            "ramp_restart",
            f.fuzzy.ramp == dany_core::fuzzy::RampMode::Restart,
        )?;
        d.set_item("imu_roll_gain", f.imu.roll_gain)?;
        d.set_item("imu_rate_gain", f.imu.rate_gain)?;
        d.set_item("phi_limit_rad", f.phi_limit)?;
        d.set_item("min_force_n", f.min_force)?;
        d.set_item("sensor_x_m", f.sensor_x.to_vec())?;
        d.set_item("sensor_y_m", f.sensor_y.to_vec())?;
        d.set_item("sensor_lateral_m", f.sensor_lateral.to_vec())?;
        d.set_item("home_hip_roll_rad", f.home_hip_roll.to_vec())?;
        d.set_item("home_ankle_roll_rad", f.home_ankle_roll.to_vec())?;
        Ok(d)
    }

    /// The C99 library as (header file name, header text, source file name, source text).
    ///
    /// Parameters
    /// ----------
    /// name : str
    ///     Prefix of the files and of every C name, a lowercase C identifier.
    /// precision : str
    ///     ``"f32"`` (single precision) or ``"f64"`` (double precision).
    /// libm : bool
    ///     Whether the library may include ``<math.h>``.
    /// lut : int, optional
    ///     Points per axis (2 to 257) of a look-up table of the control surface that the
    ///     balance step uses in place of the closed form; the closed form when omitted.
    #[pyo3(signature = (name="dany", precision="f32", libm=true, lut=None))]
    fn c_library(
        &self,
        name: &str,
        precision: &str,
        libm: bool,
        lut: Option<i64>,
    ) -> PyResult<(String, String, String, String)> {
        let export = CExport {
            prefix: name.to_string(),
            float: CFloat::parse(precision).py()?,
            libm,
            lut: lut.map(|n| crate::errors::count("lut", n, 2)).transpose()?,
        };
        let lib = self.inner.c_library(&export, &self.source).py()?;
        Ok((lib.header_name, lib.header, lib.source_name, lib.source))
    }

    /// The Rust loop stepped from rest over recorded inputs, one row per tick.
    ///
    /// The same code as the simulated balance controller; the C step equals it (f64 to
    /// rounding).
    ///
    /// Parameters
    /// ----------
    /// forces : array_like
    ///     (n, 6) sensor readings in [N], order `dany.firmware.SENSOR_NAMES`.
    /// setpoint : array_like
    ///     (n,) lateral ZMP set points in [m].
    /// roll : array_like
    ///     (n,) torso roll from vertical in [rad].
    /// roll_rate : array_like
    ///     (n,) gyroscope roll rate in [rad/s].
    ///
    /// Returns
    /// -------
    /// dict
    ///     ``hip_roll``, ``ankle_roll`` (n, 2) [rad] (left, right), ``phi`` (n,) [rad],
    ///     ``zmp`` (n,) [m] (held without load) and ``measured`` (n,) bool.
    fn replay<'py>(
        &self,
        py: Python<'py>,
        forces: &Bound<'py, PyAny>,
        setpoint: &Bound<'py, PyAny>,
        roll: &Bound<'py, PyAny>,
        roll_rate: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (f, n) = rows("forces", forces, SENSORS)?;
        let mut columns = Vec::with_capacity(3);
        for (name, obj) in [
            ("setpoint", setpoint),
            ("roll", roll),
            ("roll_rate", roll_rate),
        ] {
            let (v, m) = rows(name, obj, 1)?;
            if m != n {
                return Err(DanyError::new_err(format!(
                    "{name} has {m} rows, forces has {n}: give one per tick"
                )));
            }
            columns.push(v);
        }
        let mut lp = BalanceLoop::new(&self.inner).py()?;
        let (mut hip, mut ankle) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
        let (mut phi, mut zmp, mut measured) = (vec![0.0; n], vec![0.0; n], vec![false; n]);
        for i in 0..n {
            let fi: &[f64; SENSORS] = f[SENSORS * i..SENSORS * (i + 1)]
                .try_into()
                .expect("six per row");
            let t = lp
                .step(fi, columns[0][i], columns[1][i], columns[2][i])
                .map_err(|e| DanyError::new_err(format!("tick {i}: {e}")))?;
            hip[2 * i..2 * i + 2].copy_from_slice(&t.hip_roll);
            ankle[2 * i..2 * i + 2].copy_from_slice(&t.ankle_roll);
            phi[i] = t.phi;
            zmp[i] = t.zmp;
            measured[i] = t.measured;
        }
        let d = PyDict::new(py);
        d.set_item("hip_roll", arrays::to_numpy(py, hip, &[n, 2])?)?;
        d.set_item("ankle_roll", arrays::to_numpy(py, ankle, &[n, 2])?)?;
        d.set_item("phi", arrays::to_numpy(py, phi, &[n])?)?;
        d.set_item("zmp", arrays::to_numpy(py, zmp, &[n])?)?;
        d.set_item("measured", numpy::PyArray1::from_vec(py, measured))?;
        Ok(d)
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyBalanceFirmware>()?;
    Ok(())
}
