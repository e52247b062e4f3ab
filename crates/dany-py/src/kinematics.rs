//! Bindings of `dany_core::kinematics`: the leg's FK/IK, the mass model and joint
//! trajectories of a gait. Conversion only.

use dany_core::kinematics::{self as kin, BipedMassModel, LegAngles, LegGeometry, Side};
use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{DETACH_ABOVE, as_f64_array, check_finite, to_numpy};
use crate::errors::{DanyError, IntoPy};

fn side(s: &str) -> PyResult<Side> {
    match s {
        "left" | "l" => Ok(Side::Left),
        "right" | "r" => Ok(Side::Right),
        _ => Err(DanyError::new_err(format!(
            "side must be 'left' or 'right', got {s:?}"
        ))),
    }
}

/// Rows of width `w` from an array of shape (w,) or (n, w); also returns whether the
/// input was a single row.
fn rows(name: &str, obj: &Bound<'_, PyAny>, w: usize) -> PyResult<(Vec<f64>, usize, bool)> {
    let a = as_f64_array(obj)?;
    let shape = a.shape().to_vec();
    let (n, single) = match shape.as_slice() {
        [k] if *k == w => (1, true),
        [n, k] if *k == w => (*n, false),
        _ => {
            return Err(DanyError::new_err(format!(
                "{name} must have shape ({w},) or (n, {w}), got {shape:?}"
            )));
        }
    };
    let data: Vec<f64> = a.as_array().iter().copied().collect();
    check_finite(name, &data)?;
    Ok((data, n, single))
}

const W: LegGeometry = LegGeometry::DANY_WALKER;

/// The leg of the Dany walker: lengths for the kinematics (hip roll, hip pitch, knee,
/// ankle pitch, ankle roll).
///
/// Pelvis frame x forward, y left, z up; hips at (0, +-hip_y, 0); all angles zero is the
/// straight leg with the sole flat.
///
/// Parameters
/// ----------
/// hip_y : float
///     Lateral offset of each hip from the pelvis origin in [m], >= 0; default 0.04.
/// thigh : float
///     Thigh length (hip to knee) in [m], > 0; default 0.095.
/// shank : float
///     Shank length (knee to ankle) in [m], > 0; default 0.095.
/// ankle_height : float
///     Height of the ankle point above the sole in [m], >= 0; default 0.03.
#[pyclass(name = "LegGeometry", module = "dany._dany", frozen)]
pub struct PyLegGeometry {
    pub(crate) inner: LegGeometry,
}

#[pymethods]
impl PyLegGeometry {
    #[new]
    #[pyo3(signature = (*, hip_y=W.hip_y, thigh=W.thigh, shank=W.shank, ankle_height=W.ankle_height))]
    #[pyo3(text_signature = "(*, hip_y=0.04, thigh=0.095, shank=0.095, ankle_height=0.03)")]
    fn new(hip_y: f64, thigh: f64, shank: f64, ankle_height: f64) -> PyResult<Self> {
        Ok(Self {
            inner: LegGeometry::new(hip_y, thigh, shank, ankle_height).py()?,
        })
    }
    /// Lateral hip offset in [m].
    #[getter]
    fn hip_y(&self) -> f64 {
        self.inner.hip_y
    }
    /// Thigh length in [m].
    #[getter]
    fn thigh(&self) -> f64 {
        self.inner.thigh
    }
    /// Shank length in [m].
    #[getter]
    fn shank(&self) -> f64 {
        self.inner.shank
    }
    /// Height of the ankle point above the sole in [m].
    #[getter]
    fn ankle_height(&self) -> f64 {
        self.inner.ankle_height
    }

    /// Inverse kinematics with the sole kept flat and the pelvis upright.
    ///
    /// Parameters
    /// ----------
    /// foot : array_like, shape (3,) or (n, 3)
    ///     Sole point(s) in [m], in the pelvis frame (or in the world frame with `pelvis`).
    /// side : {"left", "right"}
    ///     Which leg.
    /// pelvis : array_like, shape (3,) or (n, 3), optional
    ///     Pelvis position(s) in [m], world frame; the pelvis frame's origin when omitted.
    ///
    /// Returns
    /// -------
    /// ndarray, shape (5,) or (n, 5)
    ///     hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll in [rad] (knee >= 0).
    ///
    /// Raises
    /// ------
    /// dany.DanyError
    ///     An unreachable target, saying how far out of reach it is [m].
    #[pyo3(signature = (foot, side="left", pelvis=None))]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        foot: &Bound<'py, PyAny>,
        side: &str,
        pelvis: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let s = self::side(side)?;
        let (f, n, single) = rows("foot", foot, 3)?;
        let p = match pelvis {
            None => vec![0.0; 3],
            Some(p) => {
                let (p, m, _) = rows("pelvis", p, 3)?;
                if m != 1 && m != n {
                    return Err(DanyError::new_err(format!(
                        "pelvis has {m} rows, foot has {n}"
                    )));
                }
                p
            }
        };
        let g = self.inner;
        let run = || -> Result<Vec<f64>, dany_core::Error> {
            let mut out = Vec::with_capacity(5 * n);
            for i in 0..n {
                let j = if p.len() == 3 { 0 } else { 3 * i };
                let target = [
                    f[3 * i] - p[j],
                    f[3 * i + 1] - p[j + 1],
                    f[3 * i + 2] - p[j + 2],
                ];
                out.extend_from_slice(&g.ik(s, &target.into())?);
            }
            Ok(out)
        };
        let out = if n > DETACH_ABOVE {
            py.detach(run)
        } else {
            run()
        }
        .py()?;
        if single {
            to_numpy(py, out, &[5])
        } else {
            to_numpy(py, out, &[n, 5])
        }
    }

    /// Forward kinematics.
    ///
    /// Parameters
    /// ----------
    /// q : array_like, shape (5,) or (n, 5)
    ///     hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll in [rad].
    /// side : {"left", "right"}
    ///     Which leg.
    ///
    /// Returns
    /// -------
    /// tuple of ndarray
    ///     The sole position (3,) or (n, 3) in [m], pelvis frame, and the sole's rotation
    ///     matrix (3, 3) or (n, 3, 3).
    #[pyo3(signature = (q, side="left"))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        side: &str,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let s = self::side(side)?;
        let (q, n, single) = rows("q", q, 5)?;
        let (mut pos, mut rot) = (Vec::with_capacity(3 * n), Vec::with_capacity(9 * n));
        for i in 0..n {
            let qi: LegAngles = [
                q[5 * i],
                q[5 * i + 1],
                q[5 * i + 2],
                q[5 * i + 3],
                q[5 * i + 4],
            ];
            let f = self.inner.fk(s, &qi);
            pos.extend_from_slice(f.position.as_slice());
            // Row-major for numpy.
            rot.extend_from_slice(f.rotation.transpose().as_slice());
        }
        if single {
            Ok((to_numpy(py, pos, &[3])?, to_numpy(py, rot, &[3, 3])?))
        } else {
            Ok((to_numpy(py, pos, &[n, 3])?, to_numpy(py, rot, &[n, 3, 3])?))
        }
    }

    /// Shortest and longest hip-to-ankle distance in [m].
    fn reach(&self) -> (f64, f64) {
        self.inner.reach()
    }

    fn __repr__(&self) -> String {
        let g = self.inner;
        format!(
            "LegGeometry(hip_y={}, thigh={}, shank={}, ankle_height={})",
            g.hip_y, g.thigh, g.shank, g.ankle_height
        )
    }
}

const M: BipedMassModel = BipedMassModel::DANY_WALKER;

/// Point masses of the biped's links, for the multibody ZMP [4.5] (inertias left out).
///
/// Links: torso, then thigh, shank, foot of the left leg, then of the right leg. The
/// defaults are the Dany walker's (1.5 kg in all).
///
/// Parameters
/// ----------
/// torso_mass : float
///     Torso and pelvis mass in [kg], > 0; default 0.5.
/// torso_com : tuple of float
///     Torso/pelvis centre of mass (x, y, z) in the pelvis frame in [m]; default
///     (0, 0, 0.06).
/// thigh_mass : float
///     Mass of each thigh in [kg], > 0; default 0.2.
/// thigh_com : float
///     Thigh centre of mass as a fraction of the thigh length from the hip, in [0, 1];
///     default 0.5.
/// shank_mass : float
///     Mass of each shank in [kg], > 0; default 0.15.
/// shank_com : float
///     Shank centre of mass as a fraction of the shank length from the knee, in [0, 1];
///     default 0.5.
/// foot_mass : float
///     Mass of each foot (with its ankle servos) in [kg], > 0; default 0.15.
/// foot_com : tuple of float
///     Foot centre of mass (x, y, z) in the foot frame, from the ankle point, in [m];
///     default (0, 0, -0.02).
#[pyclass(name = "BipedMassModel", module = "dany._dany", frozen)]
pub struct PyBipedMassModel {
    pub(crate) inner: BipedMassModel,
}

#[pymethods]
impl PyBipedMassModel {
    #[new]
    #[pyo3(signature = (*, torso_mass=M.torso_mass, torso_com=(M.torso_com.x, M.torso_com.y, M.torso_com.z),
        thigh_mass=M.thigh_mass, thigh_com=M.thigh_com, shank_mass=M.shank_mass, shank_com=M.shank_com,
        foot_mass=M.foot_mass, foot_com=(M.foot_com.x, M.foot_com.y, M.foot_com.z)))]
    #[pyo3(
        text_signature = "(*, torso_mass=0.5, torso_com=(0.0, 0.0, 0.06), thigh_mass=0.2, thigh_com=0.5, shank_mass=0.15, shank_com=0.5, foot_mass=0.15, foot_com=(0.0, 0.0, -0.02))"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        torso_mass: f64,
        torso_com: (f64, f64, f64),
        thigh_mass: f64,
        thigh_com: f64,
        shank_mass: f64,
        shank_com: f64,
        foot_mass: f64,
        foot_com: (f64, f64, f64),
    ) -> PyResult<Self> {
        let m = BipedMassModel {
            torso_mass,
            torso_com: [torso_com.0, torso_com.1, torso_com.2].into(),
            thigh_mass,
            thigh_com,
            shank_mass,
            shank_com,
            foot_mass,
            foot_com: [foot_com.0, foot_com.1, foot_com.2].into(),
        };
        m.validate().py()?;
        Ok(Self { inner: m })
    }

    /// Total mass in [kg].
    #[getter]
    fn total_mass(&self) -> f64 {
        self.inner.total_mass()
    }

    /// Link masses (7,) in [kg]: torso, left thigh, shank, foot, right thigh, shank, foot.
    #[getter]
    fn masses<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_numpy(py, self.inner.masses().to_vec(), &[kin::LINKS])
    }

    /// The links' centres of mass in the world frame.
    ///
    /// Parameters
    /// ----------
    /// pelvis : sequence of float
    ///     Pelvis position (x, y, z) in [m], world frame (pelvis upright).
    /// left : sequence of float
    ///     The left leg's 5 joint angles in [rad].
    /// right : sequence of float
    ///     The right leg's 5 joint angles in [rad].
    /// geometry : LegGeometry, optional
    ///     The leg; the Dany walker's by default.
    ///
    /// Returns
    /// -------
    /// ndarray, shape (7, 3)
    ///     Centres of mass in [m], in the order of `masses`.
    #[pyo3(signature = (pelvis, left, right, geometry=None))]
    fn link_coms<'py>(
        &self,
        py: Python<'py>,
        pelvis: [f64; 3],
        left: [f64; 5],
        right: [f64; 5],
        geometry: Option<PyRef<'py, PyLegGeometry>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        check_finite("pelvis", &pelvis)?;
        check_finite("left", &left)?;
        check_finite("right", &right)?;
        let g = geometry.map_or(LegGeometry::DANY_WALKER, |g| g.inner);
        let r = self.inner.link_coms(&g, &pelvis.into(), &left, &right);
        to_numpy(
            py,
            r.iter().flat_map(|v| [v.x, v.y, v.z]).collect(),
            &[kin::LINKS, 3],
        )
    }
}

/// Joint angles of both legs along a gait, by inverse kinematics.
///
/// Parameters
/// ----------
/// gait : Gait
///     The walk.
/// dt : float
///     Sampling period in [s], > 0.
/// geometry : LegGeometry, optional
///     The leg; the Dany walker's by default.
///
/// Returns
/// -------
/// dict of str to ndarray
///     ``t`` (T,) [s], ``left`` (T, 5) and ``right`` (T, 5) [rad].
#[pyfunction]
#[pyo3(signature = (gait, dt=0.01, geometry=None))]
fn gait_joint_angles<'py>(
    py: Python<'py>,
    gait: PyRef<'py, crate::trajectory::PyGait>,
    dt: f64,
    geometry: Option<PyRef<'py, PyLegGeometry>>,
) -> PyResult<Bound<'py, PyDict>> {
    let g = geometry.map_or(LegGeometry::DANY_WALKER, |g| g.inner);
    let gait = gait.inner;
    let j = py.detach(|| kin::gait_joint_angles(&gait, &g, dt)).py()?;
    let n = j.t.len();
    let out = PyDict::new(py);
    out.set_item("t", to_numpy(py, j.t, &[n])?)?;
    out.set_item(
        "left",
        to_numpy(py, j.left.into_iter().flatten().collect(), &[n, 5])?,
    )?;
    out.set_item(
        "right",
        to_numpy(py, j.right.into_iter().flatten().collect(), &[n, 5])?,
    )?;
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyLegGeometry>()?;
    m.add_class::<PyBipedMassModel>()?;
    m.add_function(wrap_pyfunction!(gait_joint_angles, m)?)?;
    Ok(())
}
