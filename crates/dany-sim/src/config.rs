//! The one source of the default robot's settings, and their TOML file format.
//!
//! [`Config::default`] gathers, section by section, the values that the simulator's
//! scenarios use: the physics and loop (`[sim]`), the force-sensor model (`[sensor]`), the
//! walk's gait (`[gait]`, [`WalkParams::DANY_WALKER_GAIT`]) and the walk's loop (`[walk]`,
//! `[walk.fuzzy_pd]`), the tilting-floor balance (`[balance]`, `[balance.fuzzy_pd]`,
//! `[balance.pid]`, `[balance.imu]`), and the chapter's fuzzy PD on its own
//! (`[fuzzy_pd]`, [`FuzzyPdParams::DANY_WALKER`]). [`Config::to_toml`] writes them with the
//! unit and meaning of every key; [`Config::from_toml`] reads a file that gives any subset
//! of them (the rest keep their defaults), refuses unknown keys by name and checks every
//! value. A gait file (`dany walk --gait`) and a gains file (`dany balance --gains`) are
//! such files.

use dany_core::control::PidParams;
use dany_core::fuzzy::FuzzyPdParams;
use dany_core::kinematics::Side;
use dany_core::trajectory::{Gait, GaitParams};
use serde::{Deserialize, Serialize};

use crate::balance::{FUZZY_TUNED, IMU_TUNED, ImuFeedback, PID_TUNED};
use crate::error::{Error, Result};
use crate::run::SimConfig;
use crate::sensing::SensorModel;
use crate::walk::WalkParams;

/// One section: a struct with serde defaults from the constants, and each key's unit and
/// meaning for the commented TOML.
macro_rules! section {
    ($(#[$meta:meta])* $name:ident { $($field:ident : $ty:ty = $default:expr, $unit:literal, $doc:literal;)* }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields, default)]
        pub struct $name {
            $(#[doc = $doc] #[doc = ""] #[doc = $unit] pub $field: $ty,)*
        }

        impl Default for $name {
            fn default() -> Self {
                Self { $($field: $default,)* }
            }
        }

        impl $name {
            /// Each key with its unit and meaning.
            pub const KEYS: &'static [(&'static str, &'static str, &'static str)] =
                &[$((stringify!($field), $unit, $doc)),*];
        }
    };
}

const W: WalkParams = WalkParams::DANY_WALKER;
const GW: GaitParams = WalkParams::DANY_WALKER_GAIT;
const FW: FuzzyPdParams = WalkParams::DANY_WALKER_BALANCE;
const FC: FuzzyPdParams = FuzzyPdParams::DANY_WALKER;

section! {
    /// `[sim]`: physics and the fixed-step loop.
    SimSection {
        dt: f64 = 1e-3, "[s]", "physics time step, in (0, 0.01]";
        control_period: f64 = 0.01, "[s]", "controller period, a whole multiple of dt";
        friction: f64 = 1.0, "[-]", "friction coefficient of the sensor balls on the floor";
        solver_iterations: usize = 1, "[-]", "rapier solver iterations (substeps) per step";
        fall_tilt: f64 = 1.0, "[rad]", "torso tilt beyond which the robot counts as fallen";
    }
}

section! {
    /// `[sensor]`: the foot force sensors' model.
    SensorSection {
        noise_std: f64 = 0.0, "[N]", "Gaussian noise, standard deviation";
        bias: f64 = 0.0, "[N]", "constant bias";
        cutoff_hz: f64 = 0.0, "[Hz]", "first-order low-pass cut-off (0: no filter)";
        adc_step: f64 = 0.0, "[N]", "ADC resolution (0: none)";
        full_scale: f64 = f64::INFINITY, "[N]", "saturation";
    }
}

section! {
    /// `[gait]`: the walk's gait, the parameters of [4.55]-[4.61] (section 5.6).
    GaitSection {
        step_length: f64 = GW.step_length, "[m]", "step length L";
        period: f64 = GW.period, "[s]", "step period T (one single plus one double support)";
        t_s: f64 = GW.t_s, "[s]", "single-support time T_s";
        t_p: f64 = GW.t_p, "[s]", "hip forward piece time T_p [4.57]";
        t1: f64 = GW.t1, "[s]", "hip mid time T_1 [4.57]";
        t_m: f64 = GW.t_m, "[s]", "swing-foot apex time T_m [4.61]";
        z_fm: f64 = GW.z_fm, "[m]", "swing-foot apex height z_fm [4.61]";
        v_xhs: f64 = GW.v_xhs, "[m/s]", "hip velocity at the start of single support v_xhs [4.55]";
        v_xhe: f64 = GW.v_xhe, "[m/s]", "hip velocity at its end v_xhe [4.57]";
        a0: f64 = GW.a0, "[m/s^2]", "hip acceleration at the start a0";
        hip_x_start: f64 = GW.hip_x_start, "[m]", "hip x at the start of single support, from the stance foot";
        hip_x_mid: f64 = GW.hip_x_mid, "[m]", "hip x at T_1";
        hip_x_end: f64 = GW.hip_x_end, "[m]", "hip x at the end of single support";
        hip_height: f64 = GW.hip_height, "[m]", "hip (pelvis) height";
        lateral_shift: f64 = GW.lateral_shift, "[-]", "pelvis y in single support, a multiple of the stance foot's y";
        foot_spacing: f64 = GW.foot_spacing, "[m]", "distance between the feet's centre lines";
        steps: usize = GW.steps, "[-]", "number of steps";
        first_stance: String = "left".into(), "[-]", "\"left\" or \"right\": the first stance foot";
        t_start: f64 = GW.t_start, "[s]", "double support before the first step";
        t_end: f64 = GW.t_end, "[s]", "double support after the last step";
        t_hold: f64 = GW.t_hold, "[s]", "hold of the lateral shift";
    }
}

section! {
    /// Gains of an incremental fuzzy PD (section 5.5.4), at the controller period.
    FuzzyGains {
        ge: f64 = FC.ge, "[1/m]", "error gain Ge [4.37]";
        gr: f64 = FC.gr, "[s/m]", "rate gain Gr [4.38]";
        gu: f64 = FC.gu, "[rad]", "output gain Gu per tick [4.36]";
        l: f64 = FC.l, "[-]", "membership breadth L [4.39]";
        theta: f64 = FC.theta, "[-]", "threshold theta of the incremental gain (E6)";
        inc: f64 = FC.inc, "[rad]", "increment of the output gain per tick beyond theta (E6)";
    }
}

section! {
    /// `[balance.pid]`: the PID baseline [4.34].
    PidGains {
        kp: f64 = PID_TUNED.kp, "[rad/m]", "proportional gain";
        ki: f64 = PID_TUNED.ki, "[rad/(m s)]", "integral gain";
        kd: f64 = PID_TUNED.kd, "[rad s/m]", "derivative gain";
    }
}

section! {
    /// `[balance.imu]`: the torso (IMU) term of the balance loop.
    ImuGains {
        roll_gain: f64 = IMU_TUNED.roll_gain, "[-]", "phi -= roll_gain * torso roll";
        rate_gain: f64 = IMU_TUNED.rate_gain, "[s]", "phi -= rate_gain * torso roll rate";
    }
}

/// `[walk]`: the walk's loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WalkSection {
    /// Whether the fuzzy PD balance loop runs on the roll joints.
    pub balance: bool,
    /// Limit on |φ| \[rad\].
    pub phi_limit: f64,
    /// Gravity feed-forward gain \[-\] (0 off, 1 the static torque over the stiffness).
    pub gravity_feedforward: f64,
    /// Standing time before the gait starts \[s\].
    pub settle: f64,
    /// `[walk.fuzzy_pd]`: the walk's balance gains.
    pub fuzzy_pd: FuzzyGains,
}

impl WalkSection {
    /// Each key with its unit and meaning.
    pub const KEYS: &'static [(&'static str, &'static str, &'static str)] = &[
        (
            "balance",
            "[-]",
            "run the fuzzy PD balance loop on the roll joints",
        ),
        ("phi_limit", "[rad]", "limit on the roll correction |phi|"),
        (
            "gravity_feedforward",
            "[-]",
            "gravity feed-forward gain (0 off, 1 static torque / servo stiffness)",
        ),
        ("settle", "[s]", "standing time before the gait starts"),
    ];
}

impl Default for WalkSection {
    fn default() -> Self {
        Self {
            balance: W.balance != crate::scenarios::balance::BalanceLaw::Off,
            phi_limit: W.phi_limit,
            gravity_feedforward: W.gravity_feedforward,
            settle: W.settle,
            fuzzy_pd: FuzzyGains::from_params(&FW),
        }
    }
}

/// `[balance]`: the tilting-floor balance (Figure 5.15).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BalanceSection {
    /// Limit on |φ| \[rad\].
    pub phi_limit: f64,
    /// `[balance.fuzzy_pd]`: the fuzzy PD's gains.
    pub fuzzy_pd: FuzzyGains,
    /// `[balance.pid]`: the PID baseline's gains.
    pub pid: PidGains,
    /// `[balance.imu]`: the torso term.
    pub imu: ImuGains,
}

impl BalanceSection {
    /// Each key with its unit and meaning.
    pub const KEYS: &'static [(&'static str, &'static str, &'static str)] =
        &[("phi_limit", "[rad]", "limit on the roll correction |phi|")];
}

impl GaitSection {
    /// The section holding the gait `p`.
    pub fn from_params(p: &GaitParams) -> Self {
        Self {
            step_length: p.step_length,
            period: p.period,
            t_s: p.t_s,
            t_p: p.t_p,
            t1: p.t1,
            t_m: p.t_m,
            z_fm: p.z_fm,
            v_xhs: p.v_xhs,
            v_xhe: p.v_xhe,
            a0: p.a0,
            hip_x_start: p.hip_x_start,
            hip_x_mid: p.hip_x_mid,
            hip_x_end: p.hip_x_end,
            hip_height: p.hip_height,
            lateral_shift: p.lateral_shift,
            foot_spacing: p.foot_spacing,
            steps: p.steps,
            first_stance: match p.first_stance {
                Side::Left => "left".into(),
                Side::Right => "right".into(),
            },
            t_start: p.t_start,
            t_end: p.t_end,
            t_hold: p.t_hold,
        }
    }
}

impl Default for BalanceSection {
    fn default() -> Self {
        Self {
            phi_limit: 0.5,
            fuzzy_pd: FuzzyGains::from_params(&FUZZY_TUNED),
            pid: PidGains::default(),
            imu: ImuGains::default(),
        }
    }
}

impl FuzzyGains {
    /// The gains of `p` (its period left out).
    pub fn from_params(p: &FuzzyPdParams) -> Self {
        Self {
            ge: p.ge,
            gr: p.gr,
            gu: p.gu,
            l: p.l,
            theta: p.theta,
            inc: p.inc,
        }
    }

    /// The controller's parameters at period `dt` \[s\].
    pub fn params(&self, dt: f64) -> FuzzyPdParams {
        FuzzyPdParams {
            ge: self.ge,
            gr: self.gr,
            gu: self.gu,
            l: self.l,
            theta: self.theta,
            inc: self.inc,
            dt,
            ..FuzzyPdParams::DANY_WALKER
        }
    }
}

/// The default robot's settings, section by section (see the module documentation).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    /// `[sim]`.
    pub sim: SimSection,
    /// `[sensor]`.
    pub sensor: SensorSection,
    /// `[gait]`.
    pub gait: GaitSection,
    /// `[walk]` and `[walk.fuzzy_pd]`.
    pub walk: WalkSection,
    /// `[balance]` and its subsections.
    pub balance: BalanceSection,
    /// `[fuzzy_pd]`: the chapter's fuzzy PD on its own (`FuzzyPD()`, `dany fuzzy`).
    pub fuzzy_pd: FuzzyGains,
}

impl Config {
    /// Reads a TOML text that gives any subset of the keys; the others keep their
    /// defaults. `source` names the text in errors (a path, or `"<string>"`).
    ///
    /// Errors: malformed TOML or an unknown key ([`Error::Model`], naming the line and the
    /// key) and every value out of its range (as [`Config::validate`]).
    pub fn from_toml(text: &str, source: &str) -> Result<Self> {
        let syntax = |e: toml::de::Error| Error::Model {
            file: source.to_string(),
            element: e
                .span()
                .map(|s| format!("line {}", text[..s.start].matches('\n').count() + 1))
                .unwrap_or_else(|| "the file".into()),
            message: e.message().to_string(),
        };
        // A strict read first: malformed TOML and unknown keys, with their line.
        toml::from_str::<Config>(text).map_err(syntax)?;
        // Then the file's keys over the defaults, table by table: a partial subsection
        // (`[walk.fuzzy_pd]` with only `ge`) keeps its own section's defaults for the rest.
        let file: toml::Table = toml::from_str(text).map_err(syntax)?;
        let mut merged = toml::Table::try_from(Config::default()).expect("the defaults serialize");
        merge(&mut merged, file);
        let config: Config = merged.try_into().map_err(syntax)?;
        config.validate().map_err(|e| match e {
            Error::Model {
                element, message, ..
            } => Error::Model {
                file: source.to_string(),
                element,
                message,
            },
            other => other,
        })?;
        Ok(config)
    }

    /// Checks every value: the simulation and sensor settings, the gait (the trajectories
    /// must be buildable), the three sets of fuzzy PD gains, the PID and the IMU term. An
    /// error names the section (`[walk.fuzzy_pd]: ...`).
    pub fn validate(&self) -> Result<()> {
        let sections: [(&str, &dyn Fn() -> Result<()>); 7] = [
            ("[sim]", &|| self.sim_config()?.validate().map(|_| ())),
            ("[sensor]", &|| self.sensor_model().validate(0)),
            ("[gait]", &|| self.check_gait()),
            ("[walk.fuzzy_pd]", &|| {
                Ok(self
                    .walk
                    .fuzzy_pd
                    .params(self.sim.control_period)
                    .validate()?)
            }),
            ("[balance.fuzzy_pd]", &|| {
                Ok(self
                    .balance
                    .fuzzy_pd
                    .params(self.sim.control_period)
                    .validate()?)
            }),
            ("[fuzzy_pd]", &|| {
                Ok(self.fuzzy_pd.params(self.sim.control_period).validate()?)
            }),
            ("[walk] and [balance]", &|| self.check_loops()),
        ];
        for (section, check) in sections {
            check().map_err(|e| Error::Model {
                file: "<settings>".into(),
                element: section.into(),
                message: e.to_string(),
            })?;
        }
        Ok(())
    }

    /// The gait must be buildable and the pelvis below the straight leg's reach.
    fn check_gait(&self) -> Result<()> {
        Gait::new(self.gait_params()?)?;
        let leg = dany_core::kinematics::LegGeometry::DANY_WALKER;
        let reach = leg.thigh + leg.shank + leg.ankle_height;
        if !(self.gait.hip_height > 0.0 && self.gait.hip_height < reach) {
            return Err(Error::Value {
                parameter: "hip_height".into(),
                value: format!("{} m", self.gait.hip_height),
                accepted: format!("(0, {reach}) m, below the straight leg's reach"),
            });
        }
        Ok(())
    }

    /// The PID, the IMU term and the walk's and balance's loop settings.
    fn check_loops(&self) -> Result<()> {
        self.pid_params().validate()?;
        self.imu().validate()?;
        dany_core::error::positive("walk.phi_limit", self.walk.phi_limit)?;
        dany_core::error::in_range(
            "walk.gravity_feedforward",
            self.walk.gravity_feedforward,
            dany_core::error::Interval::closed(0.0, 2.0),
        )?;
        dany_core::error::non_negative("walk.settle", self.walk.settle)?;
        dany_core::error::in_range(
            "balance.phi_limit",
            self.balance.phi_limit,
            dany_core::error::Interval::open(0.0, core::f64::consts::FRAC_PI_2),
        )?;
        Ok(())
    }

    /// The simulation settings (a flat floor, the `[sim]` and `[sensor]` sections).
    pub fn sim_config(&self) -> Result<SimConfig> {
        Ok(SimConfig {
            dt: self.sim.dt,
            control_period: self.sim.control_period,
            sensor: self.sensor_model(),
            friction: self.sim.friction,
            solver_iterations: self.sim.solver_iterations,
            fall_tilt: self.sim.fall_tilt,
            ..SimConfig::default()
        })
    }

    /// The balance loop of `[balance]` for a law ("off", "fuzzy_pd", "pid"), with the IMU
    /// term of `[balance.imu]` when `imu` (the limit on |φ| from `[balance]`).
    ///
    /// Errors: an unknown law, named with the known ones.
    pub fn balance_spec(&self, law: &str, imu: bool) -> Result<crate::balance::BalanceSpec> {
        use crate::balance::BalanceLaw;
        let dt = self.sim.control_period;
        let law = match law {
            "off" => BalanceLaw::Off,
            "fuzzy_pd" => BalanceLaw::FuzzyPd(self.balance.fuzzy_pd.params(dt)),
            "pid" => BalanceLaw::Pid(self.pid_params()),
            other => {
                return Err(Error::Unknown {
                    kind: "balance law",
                    name: other.to_string(),
                    known: "off, fuzzy_pd, pid".into(),
                });
            }
        };
        Ok(crate::balance::BalanceSpec {
            law,
            imu: if imu { self.imu() } else { ImuFeedback::OFF },
            phi_limit: self.balance.phi_limit,
            vertical: None,
            recovery: None,
        })
    }

    /// The sensor model of `[sensor]` (no dead sensors).
    pub fn sensor_model(&self) -> SensorModel {
        let s = &self.sensor;
        SensorModel {
            noise_std: s.noise_std,
            bias: s.bias,
            cutoff_hz: (s.cutoff_hz > 0.0).then_some(s.cutoff_hz),
            adc_step: s.adc_step,
            full_scale: s.full_scale,
            dead: Vec::new(),
        }
    }

    /// The gait of `[gait]`.
    pub fn gait_params(&self) -> Result<GaitParams> {
        let g = &self.gait;
        let first_stance = match g.first_stance.as_str() {
            "left" => Side::Left,
            "right" => Side::Right,
            other => {
                return Err(Error::Value {
                    parameter: "gait.first_stance".into(),
                    value: format!("{other:?}"),
                    accepted: "\"left\" or \"right\"".into(),
                });
            }
        };
        Ok(GaitParams {
            step_length: g.step_length,
            period: g.period,
            t_s: g.t_s,
            t_p: g.t_p,
            t1: g.t1,
            t_m: g.t_m,
            z_fm: g.z_fm,
            v_xhs: g.v_xhs,
            v_xhe: g.v_xhe,
            a0: g.a0,
            hip_x_start: g.hip_x_start,
            hip_x_mid: g.hip_x_mid,
            hip_x_end: g.hip_x_end,
            hip_height: g.hip_height,
            lateral_shift: g.lateral_shift,
            foot_spacing: g.foot_spacing,
            steps: g.steps,
            first_stance,
            t_start: g.t_start,
            t_end: g.t_end,
            t_hold: g.t_hold,
        })
    }

    /// The walk of `[gait]` and `[walk]` (the rest of [`WalkParams::DANY_WALKER`]).
    pub fn walk_params(&self) -> Result<WalkParams> {
        let w = &self.walk;
        Ok(WalkParams {
            gait: self.gait_params()?,
            balance: if w.balance {
                crate::balance::BalanceLaw::FuzzyPd(w.fuzzy_pd.params(self.sim.control_period))
            } else {
                crate::balance::BalanceLaw::Off
            },
            phi_limit: w.phi_limit,
            gravity_feedforward: w.gravity_feedforward,
            settle: w.settle,
            ..WalkParams::DANY_WALKER
        })
    }

    /// The PID baseline of `[balance.pid]` at the controller period.
    pub fn pid_params(&self) -> PidParams {
        let p = &self.balance.pid;
        PidParams::new(p.kp, p.ki, p.kd, self.sim.control_period)
    }

    /// The torso term of `[balance.imu]`.
    pub fn imu(&self) -> ImuFeedback {
        ImuFeedback {
            roll_gain: self.balance.imu.roll_gain,
            rate_gain: self.balance.imu.rate_gain,
        }
    }

    /// The settings as TOML, every key with its unit and meaning as a comment; reading
    /// it back with [`Config::from_toml`] gives `self`.
    pub fn to_toml(&self) -> String {
        let mut out = String::from(
            "# Dany: the default robot's settings (the Dany walker). SI units; a file may give\n\
             # any subset of these keys, the others keep these values.\n",
        );
        let value = |v: &toml::Value| -> String {
            match v {
                toml::Value::Float(f) if f.is_infinite() => {
                    if *f > 0.0 {
                        "inf".into()
                    } else {
                        "-inf".into()
                    }
                }
                toml::Value::Float(f) if f.fract() == 0.0 && f.abs() < 1e15 => format!("{f:.1}"),
                other => other.to_string(),
            }
        };
        let mut table =
            |name: &str, doc: &str, section: toml::Table, keys: &[(&str, &str, &str)]| {
                out.push_str(&format!("\n# {doc}\n[{name}]\n"));
                for (key, unit, meaning) in keys {
                    if let Some(v) = section.get(*key) {
                        out.push_str(&format!("{key} = {}  # {unit} {meaning}\n", value(v)));
                    }
                }
            };
        let t = |v: &dyn erased::Section| v.table();
        table(
            "sim",
            "Physics and the fixed-step loop.",
            t(&self.sim),
            SimSection::KEYS,
        );
        table(
            "sensor",
            "The foot force sensors' model.",
            t(&self.sensor),
            SensorSection::KEYS,
        );
        table(
            "gait",
            "The walk's gait [4.55]-[4.61] (dany walk, dany walk --gait FILE).",
            t(&self.gait),
            GaitSection::KEYS,
        );
        table("walk", "The walk's loop.", t(&self.walk), WalkSection::KEYS);
        table(
            "walk.fuzzy_pd",
            "The walk's balance gains (incremental fuzzy PD, section 5.5.4).",
            t(&self.walk.fuzzy_pd),
            FuzzyGains::KEYS,
        );
        table(
            "balance",
            "The tilting-floor balance, Figure 5.15 (dany balance, dany balance --gains FILE).",
            t(&self.balance),
            BalanceSection::KEYS,
        );
        table(
            "balance.fuzzy_pd",
            "The balance fuzzy PD's gains (with the IMU term).",
            t(&self.balance.fuzzy_pd),
            FuzzyGains::KEYS,
        );
        table(
            "balance.pid",
            "The PID baseline [4.34].",
            t(&self.balance.pid),
            PidGains::KEYS,
        );
        table(
            "balance.imu",
            "The torso (IMU) term: phi -= roll_gain * roll + rate_gain * roll rate.",
            t(&self.balance.imu),
            ImuGains::KEYS,
        );
        table(
            "fuzzy_pd",
            "The chapter's fuzzy PD on its own (dany.fuzzy.FuzzyPD(), dany fuzzy).",
            t(&self.fuzzy_pd),
            FuzzyGains::KEYS,
        );
        out
    }
}

/// Puts the keys of `over` into `base`, recursing into tables that both have.
fn merge(base: &mut toml::Table, over: toml::Table) {
    for (k, v) in over {
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

mod erased {
    /// A section as a TOML table (for the commented writer).
    pub trait Section {
        fn table(&self) -> toml::Table;
    }

    impl<T: serde::Serialize> Section for T {
        fn table(&self) -> toml::Table {
            toml::Table::try_from(self).expect("a section serializes to a table")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_the_scenarios_constants() {
        let c = Config::default();
        assert_eq!(c.walk_params().unwrap(), WalkParams::DANY_WALKER);
        assert_eq!(
            c.balance.fuzzy_pd.params(0.01),
            FUZZY_TUNED,
            "balance gains"
        );
        assert_eq!(c.fuzzy_pd.params(0.01), FuzzyPdParams::DANY_WALKER);
        assert_eq!(c.pid_params(), PID_TUNED);
        assert_eq!(c.imu(), IMU_TUNED);
        assert_eq!(c.sim_config().unwrap(), SimConfig::default());
        assert_eq!(c.sensor_model(), SensorModel::default());
    }

    #[test]
    fn the_toml_reads_back_to_the_same_settings() {
        let mut c = Config::default();
        c.gait.step_length = 0.025;
        c.balance.pid.ki = 3.5;
        c.sensor.full_scale = 40.0;
        let text = c.to_toml();
        assert!(
            text.contains("step_length = 0.025  # [m] step length L"),
            "{text}"
        );
        assert_eq!(Config::from_toml(&text, "<string>").unwrap(), c);
        let d = Config::default().to_toml();
        assert!(d.contains("full_scale = inf"), "{d}");
        assert_eq!(
            Config::from_toml(&d, "<string>").unwrap(),
            Config::default()
        );
    }

    #[test]
    fn a_partial_file_keeps_the_other_defaults() {
        let c =
            Config::from_toml("[gait]\nsteps = 3\n[balance.pid]\nki = 4.0\n", "g.toml").unwrap();
        assert_eq!(c.gait.steps, 3);
        assert_eq!(c.balance.pid.ki, 4.0);
        let d = Config::default();
        assert_eq!(c.gait.period, d.gait.period);
        assert_eq!(c.walk, d.walk);
        assert_eq!(Config::from_toml("", "empty.toml").unwrap(), d);
        // A partial subsection keeps its own section's defaults, not another section's.
        let c = Config::from_toml("[balance.fuzzy_pd]\nge = 60.0\n", "g.toml").unwrap();
        assert_eq!(c.balance.fuzzy_pd.ge, 60.0);
        assert_eq!(c.balance.fuzzy_pd.gu, FUZZY_TUNED.gu);
        assert_eq!(c.balance.fuzzy_pd.inc, FUZZY_TUNED.inc);
        let c = Config::from_toml("[walk.fuzzy_pd]\ngr = 0.4\n", "g.toml").unwrap();
        assert_eq!(c.walk.fuzzy_pd.gu, WalkParams::DANY_WALKER_BALANCE.gu);
    }

    #[test]
    fn bad_files_are_refused_by_key_and_line() {
        let e = Config::from_toml("[gait]\nsteps = 3\nstep_lenght = 0.02\n", "g.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("g.toml") && e.contains("line 3") && e.contains("step_lenght"),
            "{e}"
        );
        let e = Config::from_toml("[gait]\nhip_height = 0.5\n", "g.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("hip") || e.contains("reach"), "{e}");
        let e = Config::from_toml("[walk.fuzzy_pd]\ngu = -1.0\n", "g.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("g.toml: [walk.fuzzy_pd]") && e.contains("gu"),
            "{e}"
        );
        let e = Config::from_toml("[sim]\ndt = 0.5\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("dt"), "{e}");
        let e = Config::from_toml("[gait]\nfirst_stance = \"middle\"\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("first_stance"), "{e}");
        let e = Config::from_toml("[gait\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("s.toml"), "{e}");
    }
}
