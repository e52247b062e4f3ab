//! Foot force sensors: the sensor model (noise, bias, low-pass, ADC, dead sensor), the
//! centre of pressure of a foot \[4.9\], the lateral total \[4.10\], the combined ZMP and the
//! support polygon margin. Everything here works on slices and fixed arrays and allocates
//! nothing per sample.

use crate::error::Result;
use dany_core::error::{non_negative, positive};

/// Most sensor points the support polygon helper takes (all feet together).
pub const MAX_SUPPORT_POINTS: usize = 16;

/// Default minimum vertical force for a centre of pressure to exist \[N\].
pub const MIN_FORCE: f64 = 0.05;

/// How the force sensors distort the true contact force.
///
/// Applied in this order at every physics step, per sensor: first-order low-pass of the
/// true normal force, plus bias, plus Gaussian noise, clamp to `\[0, full_scale\]`,
/// quantisation to `adc_step`; a dead sensor reads 0.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorModel {
    /// Standard deviation of the additive Gaussian noise \[N\] (0 = none).
    pub noise_std: f64,
    /// Constant offset added to every reading \[N\].
    pub bias: f64,
    /// Cut-off frequency of the first-order low-pass filter \[Hz\] (`None` = no filter).
    pub cutoff_hz: Option<f64>,
    /// ADC resolution \[N\] (0 = no quantisation).
    pub adc_step: f64,
    /// Full scale: readings saturate at this value \[N\].
    pub full_scale: f64,
    /// Indices of dead sensors (they read 0).
    pub dead: Vec<usize>,
}

impl Default for SensorModel {
    fn default() -> Self {
        Self {
            noise_std: 0.0,
            bias: 0.0,
            cutoff_hz: None,
            adc_step: 0.0,
            full_scale: f64::INFINITY,
            dead: Vec::new(),
        }
    }
}

impl SensorModel {
    /// An ideal sensor: the true normal force.
    pub fn ideal() -> Self {
        Self::default()
    }

    /// Checks the parameters (noise and ADC step >= 0, cut-off > 0, full scale > 0, bias finite).
    pub fn validate(&self, num_sensors: usize) -> Result<()> {
        non_negative("noise_std", self.noise_std)?;
        dany_core::error::finite("bias", self.bias)?;
        if let Some(fc) = self.cutoff_hz {
            positive("cutoff_hz", fc)?;
        }
        non_negative("adc_step", self.adc_step)?;
        if !(self.full_scale > 0.0) {
            return Err(dany_core::Error::OutOfRange {
                parameter: "full_scale",
                value: self.full_scale,
                accepted: dany_core::Interval::open_closed(0.0, f64::INFINITY),
            }
            .into());
        }
        for &d in &self.dead {
            if d >= num_sensors {
                return Err(dany_core::Error::OutOfRange {
                    parameter: "dead sensor index",
                    value: d as f64,
                    accepted: dany_core::Interval::closed(0.0, num_sensors as f64 - 1.0),
                }
                .into());
            }
        }
        Ok(())
    }
}

/// A small deterministic random number generator (SplitMix64) with Gaussian samples.
#[derive(Debug, Clone)]
pub struct Rng {
    state: u64,
    spare: Option<f64>,
}

impl Rng {
    /// A generator from a seed; the same seed gives the same sequence on every platform.
    pub fn new(seed: u64) -> Self {
        Self {
            state: seed ^ 0x9E37_79B9_7F4A_7C15,
            spare: None,
        }
    }

    /// A uniform `u64`.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal sample (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        let u1 = self.uniform();
        let u2 = self.uniform();
        let r = (-2.0 * u1.ln()).sqrt();
        let a = 2.0 * core::f64::consts::PI * u2;
        self.spare = Some(r * a.sin());
        r * a.cos()
    }
}

/// Per-sensor state of the sensor model (the low-pass filter memory).
#[derive(Debug, Clone)]
pub struct SensorBank {
    model: SensorModel,
    alpha: f64,
    filtered: Vec<f64>,
    dead: Vec<bool>,
    rng: Rng,
    started: bool,
}

impl SensorBank {
    /// A bank of `n` sensors sampled every `dt` \[s\] with the given model and noise seed.
    pub fn new(model: SensorModel, n: usize, dt: f64, seed: u64) -> Result<Self> {
        model.validate(n)?;
        let alpha = match model.cutoff_hz {
            None => 1.0,
            Some(fc) => {
                // Exact discretisation of a first-order lag with time constant 1/(2π fc).
                let x = -2.0 * core::f64::consts::PI * fc * dt;
                1.0 - x.exp()
            }
        };
        let mut dead = vec![false; n];
        for &d in &model.dead {
            dead[d] = true;
        }
        Ok(Self {
            model,
            alpha,
            filtered: vec![0.0; n],
            dead,
            rng: Rng::new(seed),
            started: false,
        })
    }

    /// The sensor model.
    pub fn model(&self) -> &SensorModel {
        &self.model
    }

    /// Turns true normal forces \[N\] into readings \[N\] (same length). Allocates nothing.
    pub fn process(&mut self, true_forces: &[f64], readings: &mut [f64]) {
        let m = &self.model;
        for i in 0..true_forces
            .len()
            .min(readings.len())
            .min(self.filtered.len())
        {
            let f = if self.started {
                self.filtered[i] + self.alpha * (true_forces[i] - self.filtered[i])
            } else {
                true_forces[i]
            };
            self.filtered[i] = f;
            let mut r = f + m.bias;
            if m.noise_std > 0.0 {
                r += m.noise_std * self.rng.normal();
            }
            r = r.clamp(0.0, m.full_scale);
            if m.adc_step > 0.0 {
                // The nearest code at or below full scale (rounding could step past it).
                let top = (m.full_scale / m.adc_step).floor();
                r = (r / m.adc_step).round().min(top) * m.adc_step;
            }
            if self.dead[i] {
                r = 0.0;
            }
            readings[i] = r;
        }
        self.started = true;
    }
}

/// Centre of pressure of a set of sensors \[4.9\]: p = Σ F_i p_i / Σ F_i over the sensor
/// points p_i (any frame, x and y) with readings F_i \[N\]; `None` when Σ F_i <
/// `min_force` (no vertical load, so no centre of pressure) or an input is not finite.
/// Delegates to [`dany_core::zmp::centre_of_pressure`].
pub fn centre_of_pressure(points: &[[f64; 2]], forces: &[f64], min_force: f64) -> Option<[f64; 2]> {
    dany_core::zmp::centre_of_pressure(forces, points, min_force).ok()
}

/// The chapter's lateral total \[4.10\]: P_ZMP1 − P_ZMP2, where P_ZMP1 is the left foot's
/// lateral centre of pressure in its own frame (y positive outward, to the left) and
/// P_ZMP2 the right foot's measured outward too (its frame's −y), following erratum E5 so
/// that a lean toward the left foot gives a positive total \[m\]. `None` when a foot has no
/// centre of pressure. Delegates to [`dany_core::zmp::lateral_total`].
pub fn lateral_total(left_cop_y: Option<f64>, right_cop_y: Option<f64>) -> Option<f64> {
    match (left_cop_y, right_cop_y) {
        (Some(l), Some(r)) => dany_core::zmp::lateral_total(l, -r).ok(),
        _ => None,
    }
}

/// Signed distance of `p` from the boundary of the convex hull of `points` \[m\]: positive
/// inside, negative outside; for one point or a segment minus the distance to it; `None`
/// without points or with more than [`MAX_SUPPORT_POINTS`]. Delegates to
/// [`dany_core::zmp::SupportPolygon`]; allocates nothing.
pub fn support_margin(points: &[[f64; 2]], p: [f64; 2]) -> Option<f64> {
    let poly = dany_core::zmp::SupportPolygon::<MAX_SUPPORT_POINTS>::new(points).ok()?;
    Some(poly.margin(p))
}

/// Each foot's centre of pressure \[4.9\] in its own frame from the readings: sensor `s`
/// belongs to foot `foot_of_sensor[s]`, sits at `points[s]` (foot frame, x, y) \[m\] and reads
/// `forces[s]` \[N\]; `out[f]` is `None` without load (below [`MIN_FORCE`]). Shared by the 3D
/// and the planar simulations. Allocates nothing.
pub fn foot_cops(
    foot_of_sensor: &[usize],
    points: &[[f64; 2]],
    forces: &[f64],
    out: &mut [Option<[f64; 2]>],
) {
    for (fi, cop) in out.iter_mut().enumerate() {
        let mut pts = [[0.0; 2]; MAX_SUPPORT_POINTS];
        let mut fs = [0.0; MAX_SUPPORT_POINTS];
        let mut n = 0;
        for (s, &fo) in foot_of_sensor.iter().enumerate() {
            if fo == fi && n < MAX_SUPPORT_POINTS && s < points.len() && s < forces.len() {
                pts[n] = points[s];
                fs[n] = forces[s];
                n += 1;
            }
        }
        *cop = centre_of_pressure(&pts[..n], &fs[..n], MIN_FORCE);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cop_of_a_single_loaded_sensor_is_that_sensor() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [0.0, 2.0]];
        assert_eq!(
            centre_of_pressure(&pts, &[0.0, 3.0, 0.0], 0.05),
            Some([1.0, 0.0])
        );
        assert_eq!(centre_of_pressure(&pts, &[0.0, 0.0, 0.0], 0.05), None);
        let c = centre_of_pressure(&pts, &[1.0, 1.0, 2.0], 0.05).unwrap();
        assert!((c[0] - 0.25).abs() < 1e-15 && (c[1] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn margin_of_unit_square() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
        assert!((support_margin(&sq, [0.5, 0.5]).unwrap() - 0.5).abs() < 1e-12);
        assert!((support_margin(&sq, [0.9, 0.5]).unwrap() - 0.1).abs() < 1e-12);
        assert!((support_margin(&sq, [1.5, 0.5]).unwrap() + 0.5).abs() < 1e-12);
        assert!((support_margin(&sq, [2.0, 2.0]).unwrap() + 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(support_margin(&[], [0.0, 0.0]), None);
    }

    #[test]
    fn lateral_total_sign_follows_e5() {
        // Lean left: left CoP outward (+y in the left frame), right CoP inward (+y in the right frame).
        assert!(lateral_total(Some(0.01), Some(0.01)).unwrap() > 0.0);
        assert_eq!(lateral_total(None, Some(0.0)), None);
    }

    #[test]
    fn sensor_model_order_and_dead() {
        let model = SensorModel {
            bias: 0.3,
            adc_step: 0.5,
            full_scale: 4.0,
            dead: vec![2],
            ..SensorModel::default()
        };
        let mut bank = SensorBank::new(model, 3, 1e-3, 1).unwrap();
        let mut out = [0.0; 3];
        bank.process(&[1.0, 10.0, 2.0], &mut out);
        assert_eq!(out, [1.5, 4.0, 0.0]);
    }

    #[test]
    fn adc_codes_stay_at_or_below_full_scale() {
        // 4.3 N full scale in 0.5 N codes: a saturated sensor reads 4.0 N, not 4.5 N.
        let model = SensorModel {
            adc_step: 0.5,
            full_scale: 4.3,
            ..SensorModel::default()
        };
        let mut bank = SensorBank::new(model, 2, 1e-3, 1).unwrap();
        let mut out = [0.0; 2];
        bank.process(&[10.0, 4.26], &mut out);
        assert_eq!(out, [4.0, 4.0]);
    }

    #[test]
    fn low_pass_step_response_reaches_63_percent_at_tau() {
        let fc = 10.0;
        let dt = 1e-4;
        let model = SensorModel {
            cutoff_hz: Some(fc),
            ..SensorModel::default()
        };
        let mut bank = SensorBank::new(model, 1, dt, 0).unwrap();
        let mut out = [0.0];
        bank.process(&[0.0], &mut out);
        let tau = 1.0 / (2.0 * core::f64::consts::PI * fc);
        let n = (tau / dt).round() as usize;
        for _ in 0..n {
            bank.process(&[1.0], &mut out);
        }
        assert!(
            (out[0] - (1.0 - (-1.0f64).exp())).abs() < 5e-3,
            "{}",
            out[0]
        );
    }

    #[test]
    fn gaussian_noise_has_the_asked_spread() {
        let mut rng = Rng::new(42);
        let n = 20000;
        let (mut s, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let x = rng.normal();
            s += x;
            s2 += x * x;
        }
        let mean = s / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(
            mean.abs() < 0.03 && (var - 1.0).abs() < 0.05,
            "{mean} {var}"
        );
    }

    #[test]
    fn bad_sensor_model_is_rejected() {
        assert!(
            SensorModel {
                noise_std: -1.0,
                ..SensorModel::default()
            }
            .validate(3)
            .is_err()
        );
        assert!(
            SensorModel {
                cutoff_hz: Some(0.0),
                ..SensorModel::default()
            }
            .validate(3)
            .is_err()
        );
        assert!(
            SensorModel {
                dead: vec![3],
                ..SensorModel::default()
            }
            .validate(3)
            .is_err()
        );
    }
}
