//! The balance loop as a C99 library for the robot's microcontroller (`dany export-c`).
//!
//! The chapter's incremental fuzzy PD runs on the Dany walker's microcontroller (section
//! 5.5.4). [`BalanceFirmware`] holds everything that loop needs — the fuzzy PD's gains
//! \[4.36\]–\[4.44\], the IMU term, the limit on φ, the sensor geometry and the home roll
//! angles of the default robot — and [`BalanceFirmware::c_library`] writes it as a
//! self-contained C99 library (a header and a source, no heap, no global state, no libc
//! beyond `<stdint.h>`, `<stdbool.h>` and optionally `<math.h>`).
//!
//! The C computes what [`BalanceController`] computes with the fuzzy PD law and the
//! combined centre of pressure as its signal, operation for operation, so that the f64
//! export equals the Rust core to rounding: [`BalanceLoop`] steps the Rust controller from
//! the same raw inputs as the C step (six readings, a set point, the IMU's roll and roll
//! rate), which is how the golden tests compare the two.

use dany_core::fuzzy::{FuzzyPdParams, RampMode};

use crate::balance::{BalanceController, BalanceLaw, ImuFeedback, LateralSignal, RollJoints};
use crate::config::Config;
use crate::error::{Error, Result};

/// The number of force sensors the exported loop reads: three under each foot.
pub const SENSORS: usize = 6;

/// The arithmetic of a C export.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CFloat {
    /// `float`: for a part with a single-precision FPU (Cortex-M4F) or none.
    #[default]
    F32,
    /// `double`: equal to the Rust core to rounding.
    F64,
}

impl CFloat {
    /// Parses `"f32"` or `"f64"`.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "f32" => Ok(Self::F32),
            "f64" => Ok(Self::F64),
            other => Err(Error::Value {
                parameter: "precision".into(),
                value: format!("{other:?}"),
                accepted: "\"f32\" or \"f64\"".into(),
            }),
        }
    }

    fn c_type(self) -> &'static str {
        match self {
            Self::F32 => "float",
            Self::F64 => "double",
        }
    }
}

/// How to write the C library.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CExport {
    /// The prefix of every name and of the file names (`dany` gives `dany.h`, `dany.c`,
    /// `dany_balance_step`): a lowercase C identifier of at most 31 characters.
    pub prefix: String,
    /// The arithmetic.
    pub float: CFloat,
    /// Whether the library may use `<math.h>` (`fabs`, `isfinite`); without it the two
    /// are written out and the library needs no library at all.
    pub libm: bool,
    /// With `Some(n)`, the balance step evaluates u\* from a look-up table of n × n
    /// samples (2 ≤ n ≤ 257) instead of the closed form, for a board without an FPU
    /// (see [`unit_surface`]).
    pub lut: Option<usize>,
}

/// The largest table accepted for [`CExport::lut`], per axis.
pub const MAX_LUT_POINTS: usize = 257;

/// The unit control surface of a look-up-table export: u\*(E, R; L = 1) sampled on n × n
/// points over \[−1, 1\]² ([`dany_core::fuzzy::ControlSurface::square`]). u\* is
/// homogeneous, u\*(kE, kR; kL) = k·u\*(E, R; L), so the C evaluates
/// L·table(E/L, R/L) for any L. Returns the surface and its largest interpolation error
/// over a grid 8 times finer, as a fraction of L.
pub fn unit_surface(n: usize) -> Result<(dany_core::fuzzy::ControlSurface, f64)> {
    dany_core::error::in_range(
        "lut",
        n as f64,
        dany_core::Interval::closed(2.0, MAX_LUT_POINTS as f64),
    )?;
    let surface = dany_core::fuzzy::ControlSurface::square(1.0, n)?;
    let error = surface.max_error(8)?;
    Ok((surface, error))
}

impl Default for CExport {
    fn default() -> Self {
        Self {
            prefix: "dany".into(),
            float: CFloat::F32,
            libm: true,
            lut: None,
        }
    }
}

impl CExport {
    /// Checks the prefix.
    pub fn validate(&self) -> Result<()> {
        let p = &self.prefix;
        let ok = !p.is_empty()
            && p.len() <= 31
            && p.starts_with(|c: char| c.is_ascii_lowercase() || c == '_')
            && p.chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        if !ok {
            return Err(Error::Value {
                parameter: "name".into(),
                value: format!("{p:?}"),
                accepted: "a lowercase C identifier ([a-z_][a-z0-9_]*), 1 to 31 characters".into(),
            });
        }
        Ok(())
    }
}

/// A generated C library: `<prefix>.h` and `<prefix>.c`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CLibrary {
    /// The header's file name.
    pub header_name: String,
    /// The header.
    pub header: String,
    /// The source's file name.
    pub source_name: String,
    /// The source.
    pub source: String,
}

/// The balance loop's parameters, as the C library's `balance_params` holds them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BalanceFirmware {
    /// The incremental fuzzy PD (its `dt` is the loop's tick period \[s\]).
    pub fuzzy: FuzzyPdParams,
    /// The torso (IMU) term.
    pub imu: ImuFeedback,
    /// Limit on |φ| \[rad\].
    pub phi_limit: f64,
    /// Least total load for a measurement \[N\] (the simulator's
    /// [`crate::sensing::MIN_FORCE`]).
    pub min_force: f64,
    /// Each sensor's x in its foot's frame \[m\] (sensor order of the simulator).
    pub sensor_x: [f64; SENSORS],
    /// Each sensor's y in its foot's frame \[m\].
    pub sensor_y: [f64; SENSORS],
    /// Each sensor's lateral position from the midpoint between the feet, home pose \[m\].
    pub sensor_lateral: [f64; SENSORS],
    /// Left and right hip-roll home angles \[rad\].
    pub home_hip_roll: [f64; 2],
    /// Left and right ankle-roll home angles \[rad\].
    pub home_ankle_roll: [f64; 2],
}

impl BalanceFirmware {
    /// The default robot's balance loop with the `[balance]` gains of `config` (the fuzzy
    /// PD, the IMU term, φ's limit) at its `[sim]` control period, and the sensor geometry
    /// and home pose of the robot in a simulation of `config`.
    pub fn dany_walker(config: &Config) -> Result<Self> {
        let sim = crate::Simulation::dany_walker(config.sim_config()?)?;
        let feet = sim.sensor_feet();
        if feet != [0, 0, 0, 1, 1, 1] {
            return Err(Error::Value {
                parameter: "the robot's sensors".into(),
                value: format!("feet {feet:?}"),
                accepted: "three sensors under the left foot, then three under the right".into(),
            });
        }
        let local = sim.sensor_foot_points();
        let sensor_y = LateralSignal::sensor_lateral(&sim);
        let joints = RollJoints::find(&sim.joint_names())?;
        let home = sim.targets();
        let fw = Self {
            fuzzy: config.balance.fuzzy_pd.params(config.sim.control_period),
            imu: config.imu(),
            phi_limit: config.balance.phi_limit,
            min_force: crate::sensing::MIN_FORCE,
            sensor_x: core::array::from_fn(|i| local[i][0]),
            sensor_y: core::array::from_fn(|i| local[i][1]),
            sensor_lateral: core::array::from_fn(|i| sensor_y[i]),
            home_hip_roll: joints.hip.map(|j| home[j]),
            home_ankle_roll: joints.ankle.map(|j| home[j]),
        };
        fw.validate()?;
        Ok(fw)
    }

    /// Checks what the C library's `balance_init` checks, with the same rules: every value
    /// finite, the gains (Ge, Gu, inc, dt > 0; Gr, θ ≥ 0), L > 0, φ's limit > 0, the
    /// minimum load > 0, and each foot's three sensors spanning at least 1 mm².
    pub fn validate(&self) -> Result<()> {
        use dany_core::error::{finite, positive};
        self.fuzzy.validate()?;
        self.imu.validate()?;
        positive("phi_limit", self.phi_limit)?;
        positive("min_force", self.min_force)?;
        let arrays: [(&'static str, &[f64]); 5] = [
            ("sensor_x", &self.sensor_x),
            ("sensor_y", &self.sensor_y),
            ("sensor_lateral", &self.sensor_lateral),
            ("home_hip_roll", &self.home_hip_roll),
            ("home_ankle_roll", &self.home_ankle_roll),
        ];
        for (name, values) in arrays {
            for &v in values {
                finite(name, v)?;
            }
        }
        for (foot, side) in ["left", "right"].iter().enumerate() {
            let (x, y) = (&self.sensor_x[3 * foot..], &self.sensor_y[3 * foot..]);
            let area2 = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
            if !(area2.abs() >= 2e-6) {
                return Err(Error::Value {
                    parameter: format!("the {side} foot's sensors"),
                    value: format!("a triangle of {:.3e} m²", area2.abs() / 2.0),
                    accepted: "three sensors not on one line (at least 1 mm²)".into(),
                });
            }
        }
        Ok(())
    }

    /// The Rust controller this loop is: the fuzzy PD law with the IMU term on the
    /// combined centre of pressure, driving targets ordered left hip roll, left ankle roll,
    /// right hip roll, right ankle roll.
    pub fn controller(&self) -> Result<BalanceController> {
        self.validate()?;
        let joints = RollJoints {
            hip: [0, 2],
            ankle: [1, 3],
        };
        let home = [
            self.home_hip_roll[0],
            self.home_ankle_roll[0],
            self.home_hip_roll[1],
            self.home_ankle_roll[1],
        ];
        let signal = LateralSignal::CombinedCop {
            sensor_y: self.sensor_lateral.to_vec(),
        };
        BalanceController::new(
            BalanceLaw::FuzzyPd(self.fuzzy),
            joints,
            signal,
            &home,
            self.phi_limit,
        )?
        .with_imu(self.imu)
    }

    /// The C library of this loop; `source` names where the parameters came from (a
    /// settings file, or the built-in defaults), for the generated comments.
    pub fn c_library(&self, export: &CExport, source: &str) -> Result<CLibrary> {
        export.validate()?;
        self.validate()?;
        let p = export.prefix.as_str();
        let pu = p.to_ascii_uppercase();
        let f32 = export.float == CFloat::F32;
        let lit = |x: f64| {
            let s = format!("{x:?}");
            let s = if s.contains(['.', 'e', 'E']) {
                s
            } else {
                format!("{s}.0")
            };
            format!("{pu}_R({s})")
        };
        let mut defaults = String::new();
        let mut set = |field: &str, value: String| {
            defaults.push_str(&format!("    p->{field} = {value};\n"));
        };
        let f = &self.fuzzy;
        for (field, value) in [
            ("ge", f.ge),
            ("gr", f.gr),
            ("gu", f.gu),
            ("l", f.l),
            ("dt_s", f.dt),
            ("theta", f.theta),
            ("inc", f.inc),
        ] {
            set(field, lit(value));
        }
        set(
            "ramp_restart",
            (if f.ramp == RampMode::Restart {
                "true"
            } else {
                "false"
            })
            .into(),
        );
        set("imu_roll_gain", lit(self.imu.roll_gain));
        set("imu_rate_gain", lit(self.imu.rate_gain));
        set("phi_limit_rad", lit(self.phi_limit));
        set("min_force_n", lit(self.min_force));
        let arrays: [(&str, &[f64]); 5] = [
            ("sensor_x_m", &self.sensor_x),
            ("sensor_y_m", &self.sensor_y),
            ("sensor_lateral_m", &self.sensor_lateral),
            ("home_hip_roll_rad", &self.home_hip_roll),
            ("home_ankle_roll_rad", &self.home_ankle_roll),
        ];
        for (field, values) in arrays {
            for (i, &v) in values.iter().enumerate() {
                set(&format!("{field}[{i}]"), lit(v));
            }
        }
        let (math_include, math_funcs) = if export.libm {
            let fabs = if f32 { "fabsf" } else { "fabs" };
            (
                "#include <math.h>".to_string(),
                format!(
                    "static {p}_real {p}_abs({p}_real x)\n{{\n    return {fabs}(x);\n}}\n\n\
                     static bool {p}_finite({p}_real x)\n{{\n    return isfinite(x) != 0;\n}}\n"
                ),
            )
        } else {
            (
                "/* No <math.h>: |x| and the finiteness test are written out below. */".into(),
                format!(
                    "static {p}_real {p}_abs({p}_real x)\n{{\n    return x < 0 ? -x : x;\n}}\n\n\
                     /* x - x is 0 for a finite x and NaN for an infinite or NaN x. */\n\
                     static bool {p}_finite({p}_real x)\n{{\n    return (x - x) == (x - x);\n}}\n"
                ),
            )
        };
        let (lut_decl, lut_def, surface) = match export.lut {
            None => (String::new(), String::new(), format!("{p}_fuzzy_pd")),
            Some(n) => {
                let (table, error) = unit_surface(n)?;
                let decl = format!(
                    "/** The look-up-table form of u*, used by the balance step in place of the\n \
                     *  closed form: u*(E, R; 1) sampled on {n} x {n} points over [-1, 1]^2,\n \
                     *  bilinear, times L (u* is homogeneous). Largest error from the closed\n \
                     *  form: {error:.3e} L. */\n\
                     #define {pu}_LUT_N {n}\n\
                     {p}_real {p}_fuzzy_pd_lut({p}_real e, {p}_real r, {p}_real l);\n\n"
                );
                let mut rows = String::new();
                let v = table.table();
                for i in 0..n {
                    let row: Vec<String> = (0..n).map(|j| lit(v[i * n + j])).collect();
                    rows.push_str(&format!("    {{{}}},\n", row.join(", ")));
                }
                let def = format!(
                    "/* u*(E, R; 1) on the grid E_i = -1 + 2i/(N-1), R_j = -1 + 2j/(N-1). */\n\
                     static const {p}_real {p}_surface[{pu}_LUT_N][{pu}_LUT_N] = {{\n{rows}}};\n\n\
                     {p}_real {p}_fuzzy_pd_lut({p}_real e, {p}_real r, {p}_real l)\n{{\n    \
                     const {p}_real half_span = {half};\n    \
                     {p}_real fe = ({p}_clamp(e / l, -{one}, {one}) + {one}) * half_span;\n    \
                     {p}_real fr = ({p}_clamp(r / l, -{one}, {one}) + {one}) * half_span;\n    \
                     int i = (int)fe;\n    int j = (int)fr;\n    {p}_real s, t;\n    \
                     if (i > {pu}_LUT_N - 2) {{\n        i = {pu}_LUT_N - 2;\n    }}\n    \
                     if (j > {pu}_LUT_N - 2) {{\n        j = {pu}_LUT_N - 2;\n    }}\n    \
                     s = fe - ({p}_real)i;\n    t = fr - ({p}_real)j;\n    \
                     return l * (({one} - s) * (({one} - t) * {p}_surface[i][j] + t * {p}_surface[i][j + 1])\n                \
                     + s * (({one} - t) * {p}_surface[i + 1][j] + t * {p}_surface[i + 1][j + 1]));\n}}\n\n",
                    half = lit(0.5 * (n - 1) as f64),
                    one = lit(1.0),
                );
                (decl, def, format!("{p}_fuzzy_pd_lut"))
            }
        };
        let fill = |template: &str| {
            template
                .replace("@PU@", &pu)
                .replace("@P@", p)
                .replace("@VERSION@", env!("CARGO_PKG_VERSION"))
                .replace("@REAL@", export.float.c_type())
                .replace(
                    "@LIBM_NOTE@",
                    if export.libm {
                        ""
                    } else {
                        ", without <math.h>"
                    },
                )
                .replace("@MATH_H@", if export.libm { " and <math.h>" } else { "" })
                .replace("@SOURCE@", source)
                .replace("@MATH_INCLUDE@", &math_include)
                .replace("@MATH_FUNCS@", &math_funcs)
                .replace("@LIT_MACRO@", if f32 { "x##f" } else { "x" })
                .replace(
                    "@REAL_MAX@",
                    if f32 {
                        "3.40282347e+38f"
                    } else {
                        "1.7976931348623157e+308"
                    },
                )
                .replace("@NO_OVERFLOW_L@", if f32 { "1e18f" } else { "1e150" })
                .replace("@DEFAULTS@", &defaults)
                .replace("@LUT_DECL@", &lut_decl)
                .replace("@LUT_DEF@", &lut_def)
                .replace("@SURFACE@", &surface)
        };
        Ok(CLibrary {
            header_name: format!("{p}.h"),
            header: fill(include_str!("firmware/balance.h.in")),
            source_name: format!("{p}.c"),
            source: fill(include_str!("firmware/balance.c.in")),
        })
    }
}

/// One tick of [`BalanceLoop`]: what the C library's `balance_step_imu` writes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirmwareTick {
    /// Left and right hip-roll targets \[rad\].
    pub hip_roll: [f64; 2],
    /// Left and right ankle-roll targets \[rad\].
    pub ankle_roll: [f64; 2],
    /// The correction φ \[rad\].
    pub phi: f64,
    /// The last measured lateral ZMP \[m\] (held without load; 0 before the first).
    pub zmp: f64,
    /// Whether this tick measured (the C library's `OK`; otherwise `HELD`).
    pub measured: bool,
}

/// The Rust balance controller stepped from raw inputs, as the C library is: the
/// reference of the golden tests, and a replay of recorded sensor forces.
#[derive(Debug, Clone)]
pub struct BalanceLoop {
    controller: BalanceController,
    targets: [f64; 4],
    zmp: f64,
}

impl BalanceLoop {
    /// The loop of `firmware`, at rest.
    pub fn new(firmware: &BalanceFirmware) -> Result<Self> {
        Ok(Self {
            controller: firmware.controller()?,
            targets: [0.0; 4],
            zmp: 0.0,
        })
    }

    /// One tick: the six readings `forces` \[N\], the lateral ZMP set point \[m\], the
    /// torso roll \[rad\] and roll rate \[rad/s\]. The same code as a simulated
    /// controller tick ([`crate::Controller::tick`] of [`BalanceController`]). Allocates
    /// nothing. Errors: a set point that is not finite while a measurement is made.
    pub fn step(
        &mut self,
        forces: &[f64; SENSORS],
        setpoint: f64,
        roll: f64,
        roll_rate: f64,
    ) -> Result<FirmwareTick> {
        let measured = self.controller.signal().measure_forces(forces);
        self.controller.setpoint = setpoint;
        let imu = crate::Imu {
            roll,
            angular_velocity: [roll_rate, 0.0, 0.0],
            ..Default::default()
        };
        let phi = self.controller.update_with_imu(measured, &imu)?;
        self.controller.apply(&mut self.targets);
        if let Some(y) = measured {
            self.zmp = y;
        }
        let t = &self.targets;
        Ok(FirmwareTick {
            hip_roll: [t[0], t[2]],
            ankle_roll: [t[1], t[3]],
            phi,
            zmp: self.zmp,
            measured: measured.is_some(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn firmware() -> BalanceFirmware {
        BalanceFirmware::dany_walker(&Config::default()).unwrap()
    }

    #[test]
    fn the_default_robot_has_three_sensors_per_foot_around_its_ankles() {
        let fw = firmware();
        // Left sensors on the left of the midpoint, right ones on the right, symmetric.
        for i in 0..3 {
            assert!(fw.sensor_lateral[i] > 0.0 && fw.sensor_lateral[i + 3] < 0.0);
            assert!((fw.sensor_lateral[i] + fw.sensor_lateral[i + 3]).abs() < 1e-6);
        }
        assert_eq!(fw.fuzzy, crate::balance::FUZZY_TUNED);
        assert_eq!(fw.imu, crate::balance::IMU_TUNED);
    }

    #[test]
    fn bad_parameters_are_refused_naming_them() {
        let mut fw = firmware();
        fw.sensor_x[2] = fw.sensor_x[0];
        fw.sensor_y[2] = fw.sensor_y[0];
        let msg = fw.validate().unwrap_err().to_string();
        assert!(msg.contains("left foot's sensors"), "{msg}");
        let mut fw = firmware();
        fw.phi_limit = 0.0;
        assert!(fw.validate().unwrap_err().to_string().contains("phi_limit"));
        let mut fw = firmware();
        fw.fuzzy.l = f64::NAN;
        assert!(fw.validate().is_err());
        let bad = CExport {
            prefix: "My-Robot".into(),
            ..CExport::default()
        };
        let msg = firmware().c_library(&bad, "x").unwrap_err().to_string();
        assert!(msg.contains("name") && msg.contains("identifier"), "{msg}");
        assert!(
            CFloat::parse("f16")
                .unwrap_err()
                .to_string()
                .contains("precision")
        );
    }

    #[test]
    fn the_library_carries_the_prefix_and_the_gains() {
        let lib = firmware()
            .c_library(
                &CExport {
                    prefix: "bot".into(),
                    float: CFloat::F64,
                    libm: false,
                    lut: None,
                },
                "tests",
            )
            .unwrap();
        assert_eq!(lib.header_name, "bot.h");
        assert!(
            lib.header
                .contains("int bot_balance_step(bot_balance_state *s")
        );
        assert!(lib.header.contains("typedef double bot_real;"));
        assert!(!lib.header.contains('@') && !lib.source.contains('@'));
        assert!(!lib.source.contains("#include <math.h>"));
        assert!(
            lib.source.contains("p->gu = BOT_R(0.003);"),
            "{}",
            lib.source
        );
    }

    /// The replay is the simulated controller: stepping it from the inputs of a closed
    /// loop gives the closed loop's outputs exactly.
    #[test]
    fn the_replay_reproduces_a_simulated_tilt_exactly() {
        let fw = firmware();
        let scenario = crate::balance::TiltScenario {
            angle: 0.15,
            ramp: 0.5,
            hold: 0.3,
            settle: 0.2,
        };
        let (times, angles) = scenario.profile();
        let config = crate::SimConfig {
            floor: crate::Floor::Tilt {
                axis: crate::TiltAxis::X,
                times,
                angles,
            },
            ..crate::SimConfig::default()
        };
        let mut sim = crate::Simulation::dany_walker(config).unwrap();
        let closed = crate::balance::BalanceSpec::FUZZY.build(&sim).unwrap();
        struct Recorder {
            inner: BalanceController,
            ticks: Vec<([f64; 6], f64, f64, f64)>,
        }
        impl crate::Controller for Recorder {
            fn reset(&mut self) {
                self.inner.reset();
            }
            fn tick(&mut self, input: &crate::ControlInput<'_>, targets: &mut [f64]) -> Result<()> {
                self.inner.tick(input, targets)?;
                let f: [f64; 6] = input.sensor_forces.try_into().unwrap();
                self.ticks.push((
                    f,
                    input.imu.roll,
                    input.imu.angular_velocity[0],
                    self.inner.phi(),
                ));
                Ok(())
            }
        }
        let mut rec = Recorder {
            inner: closed,
            ticks: Vec::new(),
        };
        sim.run(scenario.duration(), &mut rec, None).unwrap();
        assert!(rec.ticks.len() > 150);
        let mut replay = BalanceLoop::new(&fw).unwrap();
        let mut moved = 0.0f64;
        for (forces, roll, rate, phi) in &rec.ticks {
            let t = replay.step(forces, 0.0, *roll, *rate).unwrap();
            assert_eq!(t.phi, *phi);
            assert_eq!(t.hip_roll[0], fw.home_hip_roll[0] + phi);
            moved = moved.max(phi.abs());
        }
        assert!(moved > 0.05, "the loop worked: |phi| up to {moved}");
    }
}
