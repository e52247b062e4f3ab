//! Bindings of `dany_core::fuzzy`: the closed form, the engine, the stateful
//! controller and the look-up table.

use dany_core::fuzzy::{
    self as core_fuzzy, ControlSurface, Defuzzifier, Engine, FuzzyPd, FuzzyPdActuator,
    FuzzyPdParams, Implication, MembershipFunction, RampMode, SNorm, TNorm, Term, Variable,
};
use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::arrays::{self, map2};
use crate::errors::{DanyError, IntoPy};

fn check_l(l: f64) -> PyResult<()> {
    dany_core::error::positive("l", l).map(|_| ()).py()
}

/// Crisp output u* of the 4-rule fuzzy PD in closed form [4.44].
///
/// Parameters
/// ----------
/// e : float or array_like
///     Scaled error E = Ge * error [-] (dimensionless).
/// r : float or array_like
///     Scaled rate R = Gr * rate [-] (broadcast against `e`).
/// l : float
///     Membership constant L = H > 0 [-] [4.39].
///
/// Returns
/// -------
/// float or ndarray
///     u* in [-L, L]; an array when either input is one.
#[pyfunction]
fn fuzzy_pd<'py>(
    py: Python<'py>,
    e: &Bound<'py, PyAny>,
    r: &Bound<'py, PyAny>,
    l: f64,
) -> PyResult<Bound<'py, PyAny>> {
    check_l(l)?;
    map2(py, ("E", "R"), e, r, move |x, y| {
        core_fuzzy::fuzzy_pd(x, y, l)
    })
}

/// The region IC1..IC20 of [4.44] holding (E, R), as 1..20.
///
/// Parameters
/// ----------
/// e : float or array_like
///     Scaled error E = Ge * error [-] (dimensionless).
/// r : float or array_like
///     Scaled rate R = Gr * rate [-] (broadcast against `e`).
/// l : float
///     Membership constant L = H > 0 [-] [4.39].
#[pyfunction]
fn fuzzy_pd_region<'py>(
    py: Python<'py>,
    e: &Bound<'py, PyAny>,
    r: &Bound<'py, PyAny>,
    l: f64,
) -> PyResult<Bound<'py, PyAny>> {
    check_l(l)?;
    map2(py, ("E", "R"), e, r, move |x, y| {
        // Inputs are checked finite and l > 0 before this runs: the region exists.
        core_fuzzy::fuzzy_pd_region(x, y, l)
            .map(|g| g.number() as i64)
            .unwrap_or(0)
    })
}

/// u* from the four rules through the general engine ([4.39]-[4.43]).
///
/// Parameters
/// ----------
/// e : float or array_like
///     Scaled error E = Ge * error [-] (dimensionless).
/// r : float or array_like
///     Scaled rate R = Gr * rate [-] (broadcast against `e`).
/// l : float
///     Membership constant L = H > 0 [-] [4.39].
#[pyfunction]
fn fuzzy_pd_rules<'py>(
    py: Python<'py>,
    e: &Bound<'py, PyAny>,
    r: &Bound<'py, PyAny>,
    l: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let mut engine = Engine::fuzzy_pd(l).py()?;
    map2(py, ("E", "R"), e, r, move |x, y| {
        let mut out = [0.0];
        // Inputs are checked finite before this runs, the engine has 2 inputs, 1 output.
        engine
            .evaluate(&[x, y], &mut out)
            .map(|_| out[0])
            .unwrap_or(0.0)
    })
}

/// The controller's parameters from the Python keywords (checked by `FuzzyPd::new`).
fn fuzzy_params(
    ge: f64,
    gr: f64,
    gu: f64,
    l: f64,
    dt: f64,
    theta: f64,
    inc: f64,
    restart: bool,
) -> FuzzyPdParams {
    FuzzyPdParams {
        ge,
        gr,
        gu,
        l,
        dt,
        theta,
        inc,
        ramp: ramp_mode(restart),
    }
}

fn ramp_mode(restart: bool) -> RampMode {
    if restart {
        RampMode::Restart
    } else {
        RampMode::Hold
    }
}

fn params_dict<'py>(py: Python<'py>, p: &FuzzyPdParams) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("ge", p.ge)?;
    d.set_item("gr", p.gr)?;
    d.set_item("gu", p.gu)?;
    d.set_item("l", p.l)?;
    d.set_item("dt", p.dt)?;
    d.set_item("theta", p.theta)?;
    d.set_item("inc", p.inc)?;
    d.set_item("restart", p.ramp == RampMode::Restart)?;
    Ok(d)
}

const D: FuzzyPdParams = FuzzyPdParams::DANY_WALKER;

/// The incremental fuzzy PD controller [4.36]-[4.44].
///
/// Parameters
/// ----------
/// ge : float
///     Error gain Ge [1/m] (per unit of the measurement), > 0; default 50.
/// gr : float
///     Rate gain Gr [s/m], >= 0; default 0.5.
/// gu : float
///     Output gain Gu [rad] per tick (the output's unit), > 0; default 0.006.
/// l : float
///     Membership constant L = H > 0 [-] (dimensionless) [4.39]; default 1.
/// dt : float
///     Sampling period in [s], > 0 (the rate [4.38] divides by it); default 0.01.
/// theta : float
///     Error boundary on |E| [-], >= 0 [4.36]; default 0.3.
/// inc : float
///     Increment of the incremental gain G_inc per tick [rad] (the unit of `gu`), > 0;
///     default 0.0005.
/// restart : bool
///     Restart the gain ramp each time |E| returns inside theta (erratum E6); default False.
///
/// Examples
/// --------
/// >>> c = FuzzyPD(ge=50.0, gr=0.5, gu=0.006, dt=0.01)
/// >>> dphi = c.step(0.0, 0.004)  # set point and measured lateral ZMP [m] -> increment [rad]
#[pyclass(name = "FuzzyPD", module = "dany._dany")]
pub struct PyFuzzyPd {
    inner: FuzzyPd,
}

#[pymethods]
impl PyFuzzyPd {
    #[new]
    #[pyo3(signature = (*, ge=D.ge, gr=D.gr, gu=D.gu, l=D.l, dt=D.dt, theta=D.theta, inc=D.inc, restart=false))]
    #[pyo3(
        text_signature = "(*, ge=50.0, gr=0.5, gu=0.006, l=1.0, dt=0.01, theta=0.3, inc=0.0005, restart=False)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        ge: f64,
        gr: f64,
        gu: f64,
        l: f64,
        dt: f64,
        theta: f64,
        inc: f64,
        restart: bool,
    ) -> PyResult<Self> {
        let params = fuzzy_params(ge, gr, gu, l, dt, theta, inc, restart);
        Ok(Self {
            inner: FuzzyPd::new(params).py()?,
        })
    }

    /// One tick: the output increment.
    ///
    /// Parameters
    /// ----------
    /// setpoint : float
    ///     Wanted value of the measurement (e.g. the lateral ZMP in [m]).
    /// measured : float
    ///     Measured plant output y [4.37], in the unit of `setpoint` (e.g. [m]).
    ///
    /// Returns
    /// -------
    /// float
    ///     The output increment Gu * u* (e.g. [rad]) [4.36] (erratum E7).
    fn step(&mut self, setpoint: f64, measured: f64) -> PyResult<f64> {
        self.inner.step(setpoint, measured).py()
    }

    /// Runs `step` over arrays, in order; returns the increments.
    ///
    /// Parameters
    /// ----------
    /// setpoints : array_like
    ///     Set points, one per tick (e.g. the lateral ZMP in [m]).
    /// measured : array_like
    ///     Measurements, one per tick, in the unit of `setpoints` (e.g. [m]); broadcast
    ///     against `setpoints`.
    ///
    /// Returns
    /// -------
    /// ndarray
    ///     The output increments (e.g. [rad]), one per tick.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        setpoints: &Bound<'py, PyAny>,
        measured: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let inner = &mut self.inner;
        map2(
            py,
            ("setpoints", "measured"),
            setpoints,
            measured,
            |s, m| inner.step_error(s - m),
        )
    }

    /// Back to the reset state (no previous error, G_inc = 0).
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// The current incremental gain G_inc.
    #[getter]
    fn incremental_gain(&self) -> f64 {
        self.inner.incremental_gain()
    }

    /// The parameters.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        params_dict(py, self.inner.params())
    }

    fn __repr__(&self) -> String {
        let p = self.inner.params();
        format!(
            "FuzzyPD(ge={}, gr={}, gu={}, l={}, dt={}, theta={}, inc={}, restart={})",
            p.ge,
            p.gr,
            p.gu,
            p.l,
            p.dt,
            p.theta,
            p.inc,
            if p.ramp == RampMode::Restart {
                "True"
            } else {
                "False"
            }
        )
    }
}

/// The incremental fuzzy PD accumulated into a command kept in [min, max].
///
/// Parameters
/// ----------
/// ge, gr, gu, l, dt, theta, inc, restart
///     As for :class:`FuzzyPD` (same defaults).
/// initial : float
///     Initial command, in the output's unit (e.g. [rad]); default 0.
/// min : float
///     Lowest command (e.g. [rad]); default -inf.
/// max : float
///     Highest command (e.g. [rad]); default +inf.
#[pyclass(name = "FuzzyPDActuator", module = "dany._dany")]
pub struct PyFuzzyPdActuator {
    inner: FuzzyPdActuator,
}

#[pymethods]
impl PyFuzzyPdActuator {
    #[new]
    #[pyo3(signature = (*, ge=D.ge, gr=D.gr, gu=D.gu, l=D.l, dt=D.dt, theta=D.theta, inc=D.inc, restart=false, initial=0.0, min=f64::NEG_INFINITY, max=f64::INFINITY))]
    #[pyo3(
        text_signature = "(*, ge=50.0, gr=0.5, gu=0.006, l=1.0, dt=0.01, theta=0.3, inc=0.0005, restart=False, initial=0.0, min=-math.inf, max=math.inf)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        ge: f64,
        gr: f64,
        gu: f64,
        l: f64,
        dt: f64,
        theta: f64,
        inc: f64,
        restart: bool,
        initial: f64,
        min: f64,
        max: f64,
    ) -> PyResult<Self> {
        let params = fuzzy_params(ge, gr, gu, l, dt, theta, inc, restart);
        // ±inf in the right place means no limit; +inf as the lower limit (or −inf as
        // the upper) is refused by the actuator as it stands.
        let (lo, hi) = (
            if min == f64::NEG_INFINITY {
                f64::MIN
            } else {
                min
            },
            if max == f64::INFINITY { f64::MAX } else { max },
        );
        Ok(Self {
            inner: FuzzyPdActuator::new(params, initial, lo, hi).py()?,
        })
    }

    /// One tick: adds the increment and returns the command.
    ///
    /// Parameters
    /// ----------
    /// setpoint : float
    ///     Wanted value of the measurement (e.g. the lateral ZMP in [m]).
    /// measured : float
    ///     Measured plant output, in the unit of `setpoint` (e.g. [m]).
    ///
    /// Returns
    /// -------
    /// float
    ///     The new command (e.g. [rad]), within [min, max].
    fn step(&mut self, setpoint: f64, measured: f64) -> PyResult<f64> {
        self.inner.step(setpoint, measured).py()
    }

    /// Back to the reset state and the initial command.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// The current command.
    #[getter]
    fn command(&self) -> f64 {
        self.inner.command()
    }

    /// The parameters.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        params_dict(py, self.inner.controller().params())
    }
}

fn membership(spec: &Bound<'_, PyAny>, term: &str) -> PyResult<MembershipFunction> {
    let tuple = spec.cast::<PyTuple>().map_err(|_| {
        DanyError::new_err(format!(
            "term `{term}`: expected a tuple like (\"triangle\", a, b, c), got {spec}"
        ))
    })?;
    if tuple.is_empty() {
        return Err(DanyError::new_err(format!(
            "term `{term}`: empty tuple; expected a kind and its numbers, like (\"triangle\", a, b, c)"
        )));
    }
    let kind: String = tuple.get_item(0)?.extract()?;
    let nums: Vec<f64> = tuple
        .iter()
        .skip(1)
        .map(|v| v.extract::<f64>())
        .collect::<PyResult<_>>()?;
    let want = |n: usize| -> PyResult<()> {
        if nums.len() == n {
            Ok(())
        } else {
            Err(DanyError::new_err(format!(
                "term `{term}`: {kind} takes {n} numbers, got {}",
                nums.len()
            )))
        }
    };
    let mf = match kind.as_str() {
        "ramp_up" => {
            want(2)?;
            MembershipFunction::RampUp {
                start: nums[0],
                end: nums[1],
            }
        }
        "ramp_down" => {
            want(2)?;
            MembershipFunction::RampDown {
                start: nums[0],
                end: nums[1],
            }
        }
        "triangle" => {
            want(3)?;
            MembershipFunction::Triangle {
                a: nums[0],
                b: nums[1],
                c: nums[2],
            }
        }
        "trapezoid" => {
            want(4)?;
            MembershipFunction::Trapezoid {
                a: nums[0],
                b: nums[1],
                c: nums[2],
                d: nums[3],
            }
        }
        "gaussian" => {
            want(2)?;
            MembershipFunction::Gaussian {
                mean: nums[0],
                sigma: nums[1],
            }
        }
        "singleton" => {
            want(1)?;
            MembershipFunction::Singleton { x: nums[0] }
        }
        other => {
            return Err(DanyError::new_err(format!(
                "term `{term}`: unknown membership `{other}`; known: ramp_up, ramp_down, triangle, trapezoid, gaussian, singleton"
            )));
        }
    };
    Ok(mf)
}

fn variables(spec: &Bound<'_, PyDict>) -> PyResult<Vec<Variable>> {
    let mut out = Vec::new();
    for (name, v) in spec.iter() {
        let name: String = name.extract()?;
        let v = v.cast::<PyDict>().map_err(|_| {
            DanyError::new_err(format!(
                "variable `{name}`: expected a dict with `range` and `terms`"
            ))
        })?;
        let range: (f64, f64) = v
            .get_item("range")?
            .ok_or_else(|| DanyError::new_err(format!("variable `{name}`: missing `range`")))?
            .extract()?;
        let terms_obj = v
            .get_item("terms")?
            .ok_or_else(|| DanyError::new_err(format!("variable `{name}`: missing `terms`")))?;
        let terms_dict = terms_obj.cast::<PyDict>().map_err(|_| {
            DanyError::new_err(format!("variable `{name}`: `terms` must be a dict"))
        })?;
        let mut terms = Vec::new();
        for (tname, tspec) in terms_dict.iter() {
            let tname: String = tname.extract()?;
            terms.push(Term::new(&tname, membership(&tspec, &tname)?));
        }
        let mut var = Variable::new(&name, range, terms);
        if let Some(d) = v.get_item("default")? {
            var.default = d.extract()?;
        }
        out.push(var);
    }
    Ok(out)
}

fn choose<T: Copy>(parameter: &str, value: &str, options: &[(&str, T)]) -> PyResult<T> {
    options
        .iter()
        .find(|(n, _)| *n == value)
        .map(|(_, v)| *v)
        .ok_or_else(|| {
            let known: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
            DanyError::new_err(format!(
                "{parameter} = `{value}` is unknown; known: {}",
                known.join(", ")
            ))
        })
}

/// A general fuzzy inference engine; rules are text.
///
/// Parameters
/// ----------
/// inputs : dict
///     ``{name: {"range": (min, max), "terms": {term: ("triangle", a, b, c), ...}}}``;
///     kinds: ramp_up, ramp_down, triangle, trapezoid, gaussian, singleton.
/// outputs : dict
///     Same form; an optional ``"default"`` is returned when no rule fires.
/// rules : list of str
///     ``"if error is ep and rate is rn then output is oz [with 0.5]"``.
/// conjunction : str
///     AND: "min" (Zadeh), "product", "lukasiewicz".
/// disjunction : str
///     OR: "max", "probabilistic_sum", "bounded_sum".
/// implication : str
///     "min" (Mamdani) or "product".
/// aggregation : str
///     How rules are joined: "max", "probabilistic_sum", "bounded_sum" (Lukasiewicz).
/// defuzzifier : str
///     "weighted_average" (centre of gravity over singletons [4.43]) or "centroid".
#[pyclass(name = "Engine", module = "dany._dany")]
pub struct PyEngine {
    inner: Engine,
}

#[pymethods]
impl PyEngine {
    #[new]
    #[pyo3(signature = (inputs, outputs, rules, *, conjunction="min", disjunction="max", implication="min", aggregation="max", defuzzifier="weighted_average"))]
    fn new(
        inputs: &Bound<'_, PyDict>,
        outputs: &Bound<'_, PyDict>,
        rules: Vec<String>,
        conjunction: &str,
        disjunction: &str,
        implication: &str,
        aggregation: &str,
        defuzzifier: &str,
    ) -> PyResult<Self> {
        let mut e = Engine::new(variables(inputs)?, variables(outputs)?).py()?;
        let tnorms = [
            ("min", TNorm::Minimum),
            ("product", TNorm::Product),
            ("lukasiewicz", TNorm::Lukasiewicz),
        ];
        let snorms = [
            ("max", SNorm::Maximum),
            ("probabilistic_sum", SNorm::ProbabilisticSum),
            ("bounded_sum", SNorm::BoundedSum),
        ];
        e.conjunction = choose("conjunction", conjunction, &tnorms)?;
        e.disjunction = choose("disjunction", disjunction, &snorms)?;
        e.implication = choose(
            "implication",
            implication,
            &[
                ("min", Implication::Minimum),
                ("product", Implication::Product),
            ],
        )?;
        e.aggregation = choose("aggregation", aggregation, &snorms)?;
        e.defuzzifier = choose(
            "defuzzifier",
            defuzzifier,
            &[
                ("weighted_average", Defuzzifier::WeightedAverage),
                ("centroid", Defuzzifier::Centroid),
            ],
        )?;
        for r in &rules {
            e.add_rule(r).py()?;
        }
        Ok(Self { inner: e })
    }

    /// The chapter's 4-rule controller on inputs ``error`` and ``rate``.
    ///
    /// Parameters
    /// ----------
    /// l : float
    ///     Membership constant L = H > 0 [-] (dimensionless) [4.39].
    #[staticmethod]
    fn fuzzy_pd(l: f64) -> PyResult<Self> {
        Ok(Self {
            inner: Engine::fuzzy_pd(l).py()?,
        })
    }

    /// Adds a rule written as text.
    ///
    /// Parameters
    /// ----------
    /// rule : str
    ///     The rule.
    fn add_rule(&mut self, rule: &str) -> PyResult<()> {
        self.inner.add_rule(rule).py()
    }

    /// Input variable names, in order.
    #[getter]
    fn input_names(&self) -> Vec<String> {
        self.inner.inputs().iter().map(|v| v.name.clone()).collect()
    }

    /// Output variable names, in order.
    #[getter]
    fn output_names(&self) -> Vec<String> {
        self.inner
            .outputs()
            .iter()
            .map(|v| v.name.clone())
            .collect()
    }

    /// The rules' texts.
    #[getter]
    fn rules(&self) -> Vec<String> {
        self.inner
            .rules()
            .iter()
            .map(|r| r.text().to_string())
            .collect()
    }

    /// Evaluates for inputs given by name.
    ///
    /// Parameters
    /// ----------
    /// inputs : dict
    ///     ``{input name: value}``.
    fn evaluate<'py>(
        &mut self,
        py: Python<'py>,
        inputs: &Bound<'py, PyDict>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let x = self.ordered_inputs(inputs)?;
        let mut out = vec![0.0; self.inner.outputs().len()];
        self.inner.evaluate(&x, &mut out).py()?;
        let d = PyDict::new(py);
        for (v, y) in self.inner.outputs().iter().zip(out) {
            d.set_item(&v.name, y)?;
        }
        Ok(d)
    }

    /// Evaluates many points: (n, n_inputs) in, (n, n_outputs) out.
    ///
    /// Parameters
    /// ----------
    /// inputs : array_like
    ///     Shape (n, n_inputs), columns in the order of `input_names`, each in the unit
    ///     of its variable's range [-].
    fn evaluate_array<'py>(
        &mut self,
        py: Python<'py>,
        inputs: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let arr = arrays::as_f64_array(inputs)?;
        let (ni, no) = (self.inner.inputs().len(), self.inner.outputs().len());
        let shape = arr.shape().to_vec();
        if shape.len() != 2 || shape[1] != ni {
            return Err(DanyError::new_err(format!(
                "inputs must have shape (n, {ni}), got {shape:?}"
            )));
        }
        let x: Vec<f64> = arr.as_array().iter().copied().collect();
        arrays::check_finite("inputs", &x)?;
        let engine = &mut self.inner;
        let out = py.detach(|| -> Result<Vec<f64>, dany_core::Error> {
            let mut out = vec![0.0; shape[0] * no];
            for (xi, yi) in x.chunks_exact(ni).zip(out.chunks_exact_mut(no)) {
                engine.evaluate(xi, yi)?;
            }
            Ok(out)
        });
        arrays::to_numpy(py, out.py()?, &[shape[0], no])
    }

    /// Input degrees, rule firing strengths, outputs and aggregated sets.
    ///
    /// Parameters
    /// ----------
    /// inputs : dict
    ///     ``{input name: value}``.
    fn explain<'py>(
        &mut self,
        py: Python<'py>,
        inputs: &Bound<'py, PyDict>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let x = self.ordered_inputs(inputs)?;
        let ex = self.inner.explain(&x).py()?;
        let d = PyDict::new(py);
        let degrees = PyDict::new(py);
        for (v, deg) in self.inner.inputs().iter().zip(&ex.input_degrees) {
            let t = PyDict::new(py);
            for (term, mu) in v.terms.iter().zip(deg) {
                t.set_item(&term.name, *mu)?;
            }
            degrees.set_item(&v.name, t)?;
        }
        d.set_item("input_degrees", degrees)?;
        d.set_item(
            "firing_strengths",
            arrays::to_numpy(
                py,
                ex.firing_strengths.clone(),
                &[ex.firing_strengths.len()],
            )?,
        )?;
        let outs = PyDict::new(py);
        let agg = PyDict::new(py);
        for ((v, y), set) in self
            .inner
            .outputs()
            .iter()
            .zip(&ex.outputs)
            .zip(&ex.aggregated)
        {
            outs.set_item(&v.name, *y)?;
            let flat: Vec<f64> = set.iter().flat_map(|&(a, b)| [a, b]).collect();
            agg.set_item(&v.name, arrays::to_numpy(py, flat, &[set.len(), 2])?)?;
        }
        d.set_item("outputs", outs)?;
        d.set_item("aggregated", agg)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "Engine(inputs={:?}, outputs={:?}, rules={})",
            self.input_names(),
            self.output_names(),
            self.inner.rules().len()
        )
    }
}

impl PyEngine {
    fn ordered_inputs(&self, inputs: &Bound<'_, PyDict>) -> PyResult<Vec<f64>> {
        let names = self.input_names();
        for key in inputs.keys() {
            let k: String = key.extract()?;
            if !names.contains(&k) {
                return Err(DanyError::new_err(format!(
                    "unknown input variable `{k}`; known: {}",
                    names.join(", ")
                )));
            }
        }
        names
            .iter()
            .map(|n| {
                inputs
                    .get_item(n)?
                    .ok_or_else(|| {
                        DanyError::new_err(format!(
                            "missing input `{n}`; needed: {}",
                            names.join(", ")
                        ))
                    })?
                    .extract::<f64>()
            })
            .collect()
    }
}

/// The control surface u*(E, R) as a look-up table (section 5.5.1).
///
/// Parameters
/// ----------
/// l : float
///     Membership constant L = H > 0 [-] (dimensionless) [4.39].
/// n_e : int
///     Points along E, >= 2.
/// n_r : int
///     Points along R, >= 2.
/// e_max : float, optional
///     Half-span in E [-] (default L; beyond L the surface is saturated).
/// r_max : float, optional
///     Half-span in R [-] (default L).
#[pyclass(name = "ControlSurface", module = "dany._dany")]
pub struct PyControlSurface {
    inner: ControlSurface,
}

#[pymethods]
impl PyControlSurface {
    #[new]
    #[pyo3(signature = (l, n_e=33, n_r=33, e_max=None, r_max=None))]
    fn new(
        l: f64,
        n_e: usize,
        n_r: usize,
        e_max: Option<f64>,
        r_max: Option<f64>,
    ) -> PyResult<Self> {
        let inner =
            ControlSurface::new(l, n_e, n_r, e_max.unwrap_or(l), r_max.unwrap_or(l)).py()?;
        Ok(Self { inner })
    }

    /// Bilinear interpolation of the table.
    ///
    /// Parameters
    /// ----------
    /// e : float or array_like
    ///     Scaled error E = Ge * error [-] (dimensionless).
    /// r : float or array_like
    ///     Scaled rate R = Gr * rate [-] (broadcast against `e`).
    fn eval<'py>(
        &self,
        py: Python<'py>,
        e: &Bound<'py, PyAny>,
        r: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let s = &self.inner;
        map2(py, ("E", "R"), e, r, |x, y| s.eval(x, y).unwrap_or(0.0))
    }

    /// Largest |table - closed form| on a grid `oversample` times finer.
    ///
    /// Parameters
    /// ----------
    /// oversample : int
    ///     Refinement factor, >= 1.
    #[pyo3(signature = (oversample=4))]
    fn max_error(&self, py: Python<'_>, oversample: usize) -> PyResult<f64> {
        let s = &self.inner;
        py.detach(|| s.max_error(oversample)).py()
    }

    /// The table as a C header with ``<name>_eval(e, r)``.
    ///
    /// Parameters
    /// ----------
    /// name : str
    ///     A C identifier.
    #[pyo3(signature = (name="dany_surface"))]
    fn to_c_header(&self, name: &str) -> PyResult<String> {
        self.inner.to_c_header(name).py()
    }

    /// The constant L.
    #[getter]
    fn l(&self) -> f64 {
        self.inner.l()
    }

    /// Grid of E, shape (n_e,).
    #[getter]
    fn e_axis<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arrays::to_numpy(
            py,
            self.inner.e_axis().to_vec(),
            &[self.inner.e_axis().len()],
        )
    }

    /// Grid of R, shape (n_r,).
    #[getter]
    fn r_axis<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arrays::to_numpy(
            py,
            self.inner.r_axis().to_vec(),
            &[self.inner.r_axis().len()],
        )
    }

    /// Samples, shape (n_e, n_r).
    #[getter]
    fn table<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arrays::to_numpy(
            py,
            self.inner.table().to_vec(),
            &[self.inner.e_axis().len(), self.inner.r_axis().len()],
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(fuzzy_pd, m)?)?;
    m.add_function(wrap_pyfunction!(fuzzy_pd_region, m)?)?;
    m.add_function(wrap_pyfunction!(fuzzy_pd_rules, m)?)?;
    m.add_class::<PyFuzzyPd>()?;
    m.add_class::<PyFuzzyPdActuator>()?;
    m.add_class::<PyEngine>()?;
    m.add_class::<PyControlSurface>()?;
    Ok(())
}
