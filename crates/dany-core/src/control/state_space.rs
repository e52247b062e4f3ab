//! Discrete linear state-space models \[4.24\]–\[4.27\] and full state feedback \[4.35\].

use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector};

use crate::Error;
use crate::error::{Result, finite, positive, same_length};

fn check_matrix(parameter: &'static str, m: &DMatrix<f64>, rows: usize, cols: usize) -> Result<()> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(Error::Invalid {
            parameter,
            message: "matrix has the wrong shape for the system (A: n×n, B: n×p, C: m×n, D: m×p)",
        });
    }
    for &v in m.iter() {
        finite(parameter, v)?;
    }
    Ok(())
}

/// A discrete linear time-invariant plant x_{k+1} = A x_k + B u_k, y_k = C x_k + D u_k,
/// the discrete form of \[4.24\].
///
/// Build it directly, from a continuous model \[4.24\] by zero-order hold
/// ([`from_continuous`](Self::from_continuous)), or from an n-th order difference
/// equation \[4.26\] ([`from_difference_equation`](Self::from_difference_equation)).
/// [`step`](Self::step) allocates nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteStateSpace {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
    x: DVector<f64>,
    next: DVector<f64>,
}

impl DiscreteStateSpace {
    /// A plant with n states, p inputs and m outputs, starting at x = 0.
    pub fn new(a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>, d: DMatrix<f64>) -> Result<Self> {
        let n = a.nrows();
        if n == 0 {
            return Err(Error::Empty { parameter: "A" });
        }
        let (p, m) = (b.ncols(), c.nrows());
        if p == 0 {
            return Err(Error::Empty { parameter: "B" });
        }
        if m == 0 {
            return Err(Error::Empty { parameter: "C" });
        }
        check_matrix("A", &a, n, n)?;
        check_matrix("B", &b, n, p)?;
        check_matrix("C", &c, m, n)?;
        check_matrix("D", &d, m, p)?;
        Ok(Self {
            a,
            b,
            c,
            d,
            x: DVector::zeros(n),
            next: DVector::zeros(n),
        })
    }

    /// The zero-order-hold discretisation of ẋ = A x + B u, y = C x + D u \[4.24\] at the
    /// sampling period `dt` [s]: A_d = e^{A dt}, B_d = ∫₀^dt e^{A s} ds B, from the
    /// exponential of the augmented matrix \[\[A, B\], \[0, 0\]\]·dt.
    pub fn from_continuous(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
        dt: f64,
    ) -> Result<Self> {
        positive("dt", dt)?;
        let n = a.nrows();
        let p = b.ncols();
        if p == 0 {
            return Err(Error::Empty { parameter: "B" });
        }
        check_matrix("A", &a, n, n)?;
        check_matrix("B", &b, n, p)?;
        let mut m = DMatrix::zeros(n + p, n + p);
        m.view_mut((0, 0), (n, n)).copy_from(&(&a * dt));
        m.view_mut((0, n), (n, p)).copy_from(&(&b * dt));
        let e = m.exp();
        let ad = e.view((0, 0), (n, n)).into_owned();
        let bd = e.view((0, n), (n, p)).into_owned();
        Self::new(ad, bd, c, d)
    }

    /// The n-th order single-input single-output difference equation \[4.26\] in its
    /// linear form y_{k+n} = a_0 y_k + a_1 y_{k+1} + … + a_{n−1} y_{k+n−1} + b u_k, as a
    /// state-space model with x_k = (y_k, …, y_{k+n−1}) and output y_k.
    pub fn from_difference_equation(a: &[f64], b: f64) -> Result<Self> {
        let n = a.len();
        if n == 0 {
            return Err(Error::Empty { parameter: "a" });
        }
        finite("b", b)?;
        let mut am = DMatrix::zeros(n, n);
        for i in 0..n - 1 {
            am[(i, i + 1)] = 1.0;
        }
        for (j, &aj) in a.iter().enumerate() {
            am[(n - 1, j)] = finite("a", aj)?;
        }
        let mut bm = DMatrix::zeros(n, 1);
        bm[(n - 1, 0)] = b;
        let mut cm = DMatrix::zeros(1, n);
        cm[(0, 0)] = 1.0;
        Self::new(am, bm, cm, DMatrix::zeros(1, 1))
    }

    /// Number of states n.
    pub fn states(&self) -> usize {
        self.a.nrows()
    }
    /// Number of inputs p.
    pub fn inputs(&self) -> usize {
        self.b.ncols()
    }
    /// Number of outputs m.
    pub fn outputs(&self) -> usize {
        self.c.nrows()
    }
    /// The state x_k.
    pub fn state(&self) -> &[f64] {
        self.x.as_slice()
    }
    /// The system matrices (A, B, C, D).
    pub fn matrices(&self) -> (&DMatrix<f64>, &DMatrix<f64>, &DMatrix<f64>, &DMatrix<f64>) {
        (&self.a, &self.b, &self.c, &self.d)
    }

    /// Sets the state x_k.
    pub fn set_state(&mut self, x: &[f64]) -> Result<()> {
        same_length("x", self.states(), x.len())?;
        for (xi, &v) in self.x.iter_mut().zip(x) {
            *xi = finite("x", v)?;
        }
        Ok(())
    }

    /// One sample: writes y_k = C x_k + D u_k into `y`, then advances
    /// x_{k+1} = A x_k + B u_k. Allocates nothing.
    pub fn step(&mut self, u: &[f64], y: &mut [f64]) -> Result<()> {
        same_length("u", self.inputs(), u.len())?;
        same_length("y", self.outputs(), y.len())?;
        for &v in u {
            finite("u", v)?;
        }
        for (i, yi) in y.iter_mut().enumerate() {
            let mut s = 0.0;
            for j in 0..self.states() {
                s += self.c[(i, j)] * self.x[j];
            }
            for j in 0..self.inputs() {
                s += self.d[(i, j)] * u[j];
            }
            *yi = s;
        }
        for i in 0..self.states() {
            let mut s = 0.0;
            for j in 0..self.states() {
                s += self.a[(i, j)] * self.x[j];
            }
            for j in 0..self.inputs() {
                s += self.b[(i, j)] * u[j];
            }
            self.next[i] = s;
        }
        core::mem::swap(&mut self.x, &mut self.next);
        if self.x.iter().any(|v| !v.is_finite()) {
            return Err(Error::Invalid {
                parameter: "state",
                message: "the state diverged to a non-finite value",
            });
        }
        Ok(())
    }

    /// Simulates `u.len() / inputs()` samples of a row-major input sequence, returning
    /// the row-major outputs.
    pub fn simulate(&mut self, u: &[f64]) -> Result<Vec<f64>> {
        let p = self.inputs();
        if !u.len().is_multiple_of(p) {
            return Err(Error::Invalid {
                parameter: "u",
                message: "length must be a multiple of the number of inputs",
            });
        }
        let steps = u.len() / p;
        let mut y = alloc::vec![0.0; steps * self.outputs()];
        for k in 0..steps {
            let m = self.outputs();
            self.step(&u[k * p..(k + 1) * p], &mut y[k * m..(k + 1) * m])?;
        }
        Ok(y)
    }
}

/// Full state feedback u = −(k_1 x_1 + … + k_n x_n) \[4.35\].
#[derive(Debug, Clone, PartialEq)]
pub struct StateFeedback {
    gains: Vec<f64>,
}

impl StateFeedback {
    /// A state-feedback law with gains k_1..k_n.
    pub fn new(gains: &[f64]) -> Result<Self> {
        if gains.is_empty() {
            return Err(Error::Empty { parameter: "gains" });
        }
        for &k in gains {
            finite("gains", k)?;
        }
        Ok(Self {
            gains: gains.to_vec(),
        })
    }

    /// The gains k_1..k_n.
    pub fn gains(&self) -> &[f64] {
        &self.gains
    }

    /// The control u = −k·x \[4.35\]. Allocates nothing.
    pub fn control(&self, x: &[f64]) -> Result<f64> {
        same_length("x", self.gains.len(), x.len())?;
        // Each product and the sum saturate at ±f64::MAX: inf − inf would be NaN.
        let big = |v: f64| v.clamp(-f64::MAX, f64::MAX);
        let mut u = 0.0;
        for (&k, &xi) in self.gains.iter().zip(x) {
            u = big(u - big(k * finite("x", xi)?));
        }
        Ok(u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plant_without_inputs_or_outputs_is_refused() {
        let a = DMatrix::from_row_slice(1, 1, &[0.5]);
        let none = DMatrix::<f64>::zeros(1, 0);
        let c = DMatrix::from_row_slice(1, 1, &[1.0]);
        assert!(DiscreteStateSpace::new(a.clone(), none.clone(), c, DMatrix::zeros(1, 0)).is_err());
        let b = DMatrix::from_row_slice(1, 1, &[1.0]);
        assert!(
            DiscreteStateSpace::new(a.clone(), b, DMatrix::zeros(0, 1), DMatrix::zeros(0, 1))
                .is_err()
        );
        let c = DMatrix::from_row_slice(1, 1, &[1.0]);
        assert!(
            DiscreteStateSpace::from_continuous(a, none, c, DMatrix::zeros(1, 0), 0.1).is_err()
        );
    }

    #[test]
    fn zoh_of_a_double_integrator_is_exact() {
        let dt = 0.1;
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
        let d = DMatrix::zeros(1, 1);
        let s = DiscreteStateSpace::from_continuous(a, b, c, d, dt).unwrap();
        let (ad, bd, _, _) = s.matrices();
        let want_a = [1.0, dt, 0.0, 1.0];
        let want_b = [dt * dt / 2.0, dt];
        for i in 0..2 {
            for j in 0..2 {
                assert!((ad[(i, j)] - want_a[i * 2 + j]).abs() < 1e-14);
            }
            assert!((bd[(i, 0)] - want_b[i]).abs() < 1e-14);
        }
    }

    #[test]
    fn zoh_of_a_first_order_lag() {
        // x' = -x/τ + u/τ: x+ = e^{-dt/τ} x + (1 - e^{-dt/τ}) u.
        let (tau, dt) = (0.3, 0.01);
        let s = DiscreteStateSpace::from_continuous(
            DMatrix::from_element(1, 1, -1.0 / tau),
            DMatrix::from_element(1, 1, 1.0 / tau),
            DMatrix::from_element(1, 1, 1.0),
            DMatrix::zeros(1, 1),
            dt,
        )
        .unwrap();
        let (ad, bd, _, _) = s.matrices();
        let e = (-dt / tau).exp();
        assert!((ad[(0, 0)] - e).abs() < 1e-14);
        assert!((bd[(0, 0)] - (1.0 - e)).abs() < 1e-14);
    }

    #[test]
    fn difference_equation_reproduces_its_recursion_4_26() {
        // y_{k+2} = 0.5 y_k + 0.3 y_{k+1} + 2 u_k
        let mut s = DiscreteStateSpace::from_difference_equation(&[0.5, 0.3], 2.0).unwrap();
        s.set_state(&[1.0, -1.0]).unwrap();
        let u = [1.0, 0.0, 0.5, 0.0, 0.0];
        let y = s.simulate(&u).unwrap();
        let mut r = [1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        for k in 0..5 {
            r[k + 2] = 0.5 * r[k] + 0.3 * r[k + 1] + 2.0 * u[k];
        }
        for k in 0..5 {
            assert!((y[k] - r[k]).abs() < 1e-14, "k={k}: {} vs {}", y[k], r[k]);
        }
    }

    #[test]
    fn state_feedback_stabilises_a_double_integrator() {
        let dt = 0.01;
        let mut plant = DiscreteStateSpace::from_continuous(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
            DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
            DMatrix::identity(2, 2),
            DMatrix::zeros(2, 1),
            dt,
        )
        .unwrap();
        plant.set_state(&[1.0, 0.0]).unwrap();
        // Poles at -2, -3: u = -(6 x + 5 v).
        let k = StateFeedback::new(&[6.0, 5.0]).unwrap();
        let mut y = [0.0; 2];
        for _ in 0..1000 {
            let x = [plant.state()[0], plant.state()[1]];
            plant.step(&[k.control(&x).unwrap()], &mut y).unwrap();
        }
        assert!(plant.state()[0].abs() < 1e-3, "{:?}", plant.state());
        assert_eq!(k.control(&[1.0, 2.0]).unwrap(), -16.0);
    }

    #[test]
    fn bad_shapes_are_errors() {
        let bad = DiscreteStateSpace::new(
            DMatrix::zeros(2, 2),
            DMatrix::zeros(3, 1),
            DMatrix::zeros(1, 2),
            DMatrix::zeros(1, 1),
        );
        assert!(bad.unwrap_err().to_string().contains('B'));
        let mut s = DiscreteStateSpace::from_difference_equation(&[0.5], 1.0).unwrap();
        assert!(s.step(&[1.0, 2.0], &mut [0.0]).is_err());
        assert!(s.step(&[f64::NAN], &mut [0.0]).is_err());
        assert!(StateFeedback::new(&[]).is_err());
        assert!(
            StateFeedback::new(&[1.0])
                .unwrap()
                .control(&[1.0, 2.0])
                .is_err()
        );
        assert!(DiscreteStateSpace::from_difference_equation(&[], 1.0).is_err());
        // Products of opposite sign beyond f64::MAX: saturated, not inf − inf = NaN.
        let u = StateFeedback::new(&[1e308, 1e308])
            .unwrap()
            .control(&[1e308, -1e308])
            .unwrap();
        assert!(u.is_finite(), "{u}");
    }
}
