//! The balance loop of the Dany walker (chapter section 5.5, Figure 5.15): a controller
//! of the lateral ZMP driving the hip-roll and ankle-roll servos.
//!
//! Measured signal ([`LateralSignal`]): the combined centre of pressure of the six foot
//! sensors \[4.9\] in the frame of the feet (the default), or the chapter's lateral total
//! P_ZMP1 − P_ZMP2 \[4.10\] (erratum E5: each foot's coordinate points outward, so
//! leaning left gives a positive total), which is undefined as soon as one foot unloads;
//! set point 0 when standing. The correction φ [rad] is applied to both
//! legs as a parallelogram, hip_roll = home + φ and ankle_roll = home − φ, which keeps the
//! feet flat and the pelvis parallel to the floor (DESIGN.md section 8: correcting hips or
//! ankles alone failed in the prototype). φ > 0 rolls the legs so the pelvis, and with it
//! the centre of mass, moves to the right (−y): it lowers the lateral total.
//!
//! The laws: the incremental fuzzy PD accumulated into φ within ±`phi_limit` (erratum E7:
//! the output is an increment; clamping the accumulated command means no wind-up), a PID
//! with anti-windup as the baseline, or none (joints held at home).

use dany_core::control::{Pid, PidParams};
use dany_core::fuzzy::{FuzzyPdActuator, FuzzyPdParams};

use crate::controller::{ControlInput, Controller};
use crate::error::Result;

/// Which law drives the roll joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BalanceLaw {
    /// No balance control: the roll joints hold their home targets.
    Off,
    /// The incremental fuzzy PD (section 5.5.4).
    FuzzyPd(FuzzyPdParams),
    /// A PID baseline \[4.34\] whose output is φ itself.
    Pid(PidParams),
}

impl BalanceLaw {
    /// A short name for reports ("off", "fuzzy_pd", "pid").
    pub fn name(&self) -> &'static str {
        match self {
            Self::Off => "off",
            Self::FuzzyPd(_) => "fuzzy_pd",
            Self::Pid(_) => "pid",
        }
    }
}

#[derive(Debug, Clone)]
enum LawState {
    Off,
    Fuzzy(FuzzyPdActuator),
    Pid(Pid),
}

/// Indices of the roll joints in the actuated-joint order: (hip roll, ankle roll) of the
/// left and right legs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RollJoints {
    /// Left and right hip roll.
    pub hip: [usize; 2],
    /// Left and right ankle roll.
    pub ankle: [usize; 2],
}

impl RollJoints {
    /// Finds the roll joints of the default naming (`left_hip_roll`, …) in `names`.
    pub fn find(names: &[&str]) -> Result<Self> {
        let find = |n: &str| -> Result<usize> {
            names
                .iter()
                .position(|x| *x == n)
                .ok_or_else(|| crate::Error::Unknown {
                    kind: "joint",
                    name: n.to_string(),
                    known: names.join(", "),
                })
        };
        Ok(Self {
            hip: [find("left_hip_roll")?, find("right_hip_roll")?],
            ankle: [find("left_ankle_roll")?, find("right_ankle_roll")?],
        })
    }
}

/// Which lateral ZMP the balance loop measures.
#[derive(Debug, Clone, PartialEq)]
pub enum LateralSignal {
    /// The chapter's lateral total P_ZMP1 − P_ZMP2 \[4.10\]: defined only while both
    /// feet carry load (it cannot see a weight shift onto one foot).
    LateralTotal,
    /// The combined centre of pressure of all the sensors \[4.9\], lateral coordinate
    /// in the frame of the feet (origin midway between them): `sensor_y[i]` is sensor i's
    /// lateral position in that frame [m]. Defined whenever the robot stands on its feet.
    CombinedCop {
        /// Lateral position of each sensor relative to the feet's midpoint [m].
        sensor_y: Vec<f64>,
    },
}

impl LateralSignal {
    /// The combined signal for the sensors of `sim` at its current pose (the feet's
    /// midpoint taken from the mean of the sensor positions).
    pub fn combined_for(sim: &crate::Simulation) -> Self {
        let p = sim.sensor_positions();
        let mid = p.iter().map(|s| s[1]).sum::<f64>() / p.len().max(1) as f64;
        Self::CombinedCop {
            sensor_y: p.iter().map(|s| s[1] - mid).collect(),
        }
    }

    /// The measurement from one controller input (None: no load).
    pub fn measure(&self, input: &ControlInput<'_>) -> Option<f64> {
        match self {
            Self::LateralTotal => input.lateral_total,
            Self::CombinedCop { sensor_y } => dany_core::zmp::centre_of_pressure(
                input.sensor_forces,
                sensor_y,
                crate::sensing::MIN_FORCE,
            )
            .ok(),
        }
    }
}

/// The balance controller: tracks a lateral ZMP set point with the roll joints.
#[derive(Debug, Clone)]
pub struct BalanceController {
    state: LawState,
    joints: RollJoints,
    signal: LateralSignal,
    home: Vec<f64>,
    /// Set point of the lateral total [m] (0 standing).
    pub setpoint: f64,
    phi: f64,
    phi_limit: f64,
}

impl BalanceController {
    /// A balance controller around the `home` targets [rad] (all actuated joints), with φ
    /// kept in ±`phi_limit` [rad] (> 0).
    pub fn new(
        law: BalanceLaw,
        joints: RollJoints,
        signal: LateralSignal,
        home: &[f64],
        phi_limit: f64,
    ) -> Result<Self> {
        dany_core::error::positive("phi_limit", phi_limit)?;
        let state = match law {
            BalanceLaw::Off => LawState::Off,
            BalanceLaw::FuzzyPd(p) => {
                LawState::Fuzzy(FuzzyPdActuator::new(p, 0.0, -phi_limit, phi_limit)?)
            }
            BalanceLaw::Pid(p) => LawState::Pid(Pid::new(p.with_limits(-phi_limit, phi_limit))?),
        };
        Ok(Self {
            state,
            joints,
            signal,
            home: home.to_vec(),
            setpoint: 0.0,
            phi: 0.0,
            phi_limit,
        })
    }

    /// The current correction φ [rad].
    pub fn phi(&self) -> f64 {
        self.phi
    }

    /// The limit on |φ| [rad].
    pub fn phi_limit(&self) -> f64 {
        self.phi_limit
    }

    /// One update from a lateral ZMP measurement [m] (None: no load, hold φ).
    /// Returns φ [rad]. Allocates nothing.
    pub fn update(&mut self, measured: Option<f64>) -> Result<f64> {
        let Some(y) = measured else {
            return Ok(self.phi);
        };
        // error = set point − y; a positive φ lowers y, so φ follows −(controller output).
        self.phi = match &mut self.state {
            LawState::Off => 0.0,
            LawState::Fuzzy(c) => -c.step(self.setpoint, y)?,
            LawState::Pid(c) => -c.step(self.setpoint, y)?,
        };
        Ok(self.phi)
    }

    /// Writes the parallelogram correction into `targets`.
    pub fn apply(&self, targets: &mut [f64]) {
        for leg in 0..2 {
            let (h, a) = (self.joints.hip[leg], self.joints.ankle[leg]);
            targets[h] = self.home[h] + self.phi;
            targets[a] = self.home[a] - self.phi;
        }
    }
}

impl Controller for BalanceController {
    fn reset(&mut self) {
        match &mut self.state {
            LawState::Off => {}
            LawState::Fuzzy(c) => c.reset(),
            LawState::Pid(c) => c.reset(),
        }
        self.phi = 0.0;
    }

    fn tick(&mut self, input: &ControlInput<'_>, targets: &mut [f64]) -> Result<()> {
        let measured = self.signal.measure(input);
        self.update(measured)?;
        self.apply(targets);
        Ok(())
    }
}

/// A tilting-floor scenario (Figure 5.15): the floor tilts in the frontal plane to
/// +`angle`, holds, goes to −`angle`, holds, and comes back to 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltScenario {
    /// Largest tilt [rad].
    pub angle: f64,
    /// Time to go from one angle to the next [s].
    pub ramp: f64,
    /// Time held at each angle [s].
    pub hold: f64,
    /// Time standing before the floor moves [s].
    pub settle: f64,
}

impl TiltScenario {
    /// The floor's (times [s], angles [rad]) profile.
    pub fn profile(&self) -> (Vec<f64>, Vec<f64>) {
        let (r, h, s) = (self.ramp, self.hold, self.settle);
        let times = vec![
            0.0,
            s,
            s + r,
            s + r + h,
            s + 3.0 * r + h,
            s + 3.0 * r + 2.0 * h,
            s + 4.0 * r + 2.0 * h,
        ];
        let a = self.angle;
        (times, vec![0.0, 0.0, a, a, -a, -a, 0.0])
    }

    /// Total length of the scenario [s] (with a last hold at 0).
    pub fn duration(&self) -> f64 {
        self.settle + 4.0 * self.ramp + 3.0 * self.hold
    }
}

/// What a balance run measured.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BalanceReport {
    /// Whether the robot fell.
    pub fell: bool,
    /// Simulated time reached [s].
    pub time: f64,
    /// Largest torso tilt from vertical [rad].
    pub max_torso_tilt: f64,
    /// Root mean square of the lateral ZMP error (lateral total − set point) [m].
    pub zmp_error_rms: f64,
    /// Smallest stability margin of the true ZMP in the support polygon [m] (negative:
    /// outside).
    pub min_margin: f64,
    /// Share of the controller ticks with the true ZMP inside the support polygon.
    pub inside_share: f64,
    /// Largest |φ| used [rad].
    pub max_phi: f64,
    /// Wall-clock time of the run [s].
    pub wall_time: f64,
}

/// Wraps a controller to accumulate a [`BalanceReport`] tick by tick.
struct Observed<'a> {
    inner: &'a mut BalanceController,
    report: BalanceReport,
    sum_sq: f64,
    ticks: usize,
    inside: usize,
}

impl Controller for Observed<'_> {
    fn reset(&mut self) {
        self.inner.reset();
    }
    fn tick(&mut self, input: &ControlInput<'_>, targets: &mut [f64]) -> Result<()> {
        self.inner.tick(input, targets)?;
        if let Some(y) = self.inner.signal.measure(input) {
            self.sum_sq += (y - self.inner.setpoint).powi(2);
        }
        self.ticks += 1;
        let imu = input.imu;
        let tilt = dany_core::math::acos(
            (dany_core::math::cos(imu.roll) * dany_core::math::cos(imu.pitch)).clamp(-1.0, 1.0),
        );
        self.report.max_torso_tilt = self.report.max_torso_tilt.max(tilt);
        self.report.max_phi = self.report.max_phi.max(self.inner.phi().abs());
        Ok(())
    }
}

/// Runs `controller` on `sim` for `duration` [s], measuring the balance figures; the
/// true ZMP margin is read from the simulation after each controller tick.
pub fn run_balance(
    sim: &mut crate::Simulation,
    controller: &mut BalanceController,
    duration: f64,
) -> Result<BalanceReport> {
    let start = std::time::Instant::now();
    let mut obs = Observed {
        inner: controller,
        report: BalanceReport {
            min_margin: f64::INFINITY,
            ..Default::default()
        },
        sum_sq: 0.0,
        ticks: 0,
        inside: 0,
    };
    let period = sim.config().control_period;
    let end = sim.time() + duration;
    let mut fell = false;
    while sim.time() < end - 1e-9 {
        let stats = sim.run(period, &mut obs, None)?;
        match sim.support_margin() {
            Some(m) => {
                obs.report.min_margin = obs.report.min_margin.min(m);
                if m > 0.0 {
                    obs.inside += 1;
                }
            }
            None => obs.report.min_margin = obs.report.min_margin.min(f64::NEG_INFINITY),
        }
        if stats.fell {
            fell = true;
            break;
        }
    }
    let mut report = obs.report;
    report.fell = fell;
    report.time = sim.time();
    report.zmp_error_rms = if obs.ticks > 0 {
        (obs.sum_sq / obs.ticks as f64).sqrt()
    } else {
        0.0
    };
    report.inside_share = if obs.ticks > 0 {
        obs.inside as f64 / obs.ticks as f64
    } else {
        0.0
    };
    report.wall_time = start.elapsed().as_secs_f64();
    Ok(report)
}
