//! The log of a run, as named columns of `f64` (one row per log period).
//!
//! Column names (joint, sensor and foot names from the model):
//! `time` \[s\]; `base_x`, `base_y`, `base_z` \[m\] and `base_qw`, `base_qx`, `base_qy`,
//! `base_qz` (root link pose); `imu_roll`, `imu_pitch`, `imu_yaw` \[rad\];
//! `imu_wx`, `imu_wy`, `imu_wz` (body-frame angular velocity) \[rad/s\];
//! `q/<joint>` \[rad\], `qd/<joint>` \[rad/s\], `target/<joint>` \[rad\], `torque/<joint>` \[N·m\];
//! `force/<sensor>` (reading) and `true_force/<sensor>` \[N\]; `sensor_x/<sensor>`,
//! `sensor_y/<sensor>`, `sensor_z/<sensor>` (contact point, world) \[m\]; `cop_x/<foot>`, `cop_y/<foot>` (the
//! foot's centre of pressure \[4.9\] in its own frame, NaN without load) \[m\];
//! `contact/<foot>` (1 when loaded); `lateral_total` \[4.10\] \[m\]; `zmp_x`, `zmp_y`
//! (combined ZMP from the readings, world), `true_zmp_x`, `true_zmp_y` (from the true
//! normal forces) and `wrench_zmp_x`, `wrench_zmp_y` (\[4.1\]–\[4.4\] from the true contact
//! forces with friction) \[m\];
//! `com_x`, `com_y`, `com_z` (true COM) \[m\]; `margin` (signed distance of the ZMP from the
//! support polygon's edge, positive inside) \[m\]; `floor_angle` \[rad\];
//! `floor_roll`, `floor_pitch` (the floor's tilt about world x and world y: `floor_angle`
//! on its axis, 0 on the other) \[rad\]; per link (model order), `link/<link>/x`,
//! `link/<link>/y`, `link/<link>/z` (the link frame's origin, world) \[m\] and
//! `link/<link>/qw`, `link/<link>/qx`, `link/<link>/qy`, `link/<link>/qz` (its orientation).
//! The planar models log every robot link of their welded bodies, each link keeping its home
//! out-of-plane coordinate (so a sagittal run still shows the hips apart).

use crate::model::Robot;

/// Named columns of equal length.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Log {
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
    cursor: usize,
}

impl Log {
    /// An empty log with the given column names.
    pub fn new(names: Vec<String>) -> Self {
        let columns = names.iter().map(|_| Vec::new()).collect();
        Self {
            names,
            columns,
            cursor: 0,
        }
    }

    /// The columns of a simulation of `robot` (see the module documentation).
    pub fn for_robot(robot: &Robot) -> Self {
        let links: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
        let joints: Vec<&str> = robot.actuated().map(|j| j.name.as_str()).collect();
        let sensors: Vec<&str> = robot.sensors.iter().map(|s| s.name.as_str()).collect();
        let feet: Vec<&str> = robot
            .feet
            .iter()
            .map(|f| robot.links[f.link].name.as_str())
            .collect();
        Self::for_names(&joints, &sensors, &feet, &links)
    }

    /// The columns of a simulation with these joint, sensor, foot and link names (see the
    /// module documentation): the same layout for the 3D and the planar models.
    pub fn for_names(joints: &[&str], sensors: &[&str], feet: &[&str], links: &[&str]) -> Self {
        let mut n: Vec<String> = [
            "time",
            "base_x",
            "base_y",
            "base_z",
            "base_qw",
            "base_qx",
            "base_qy",
            "base_qz",
            "imu_roll",
            "imu_pitch",
            "imu_yaw",
            "imu_wx",
            "imu_wy",
            "imu_wz",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        for prefix in ["q", "qd", "target", "torque"] {
            n.extend(joints.iter().map(|j| format!("{prefix}/{j}")));
        }
        for prefix in ["force", "true_force"] {
            n.extend(sensors.iter().map(|s| format!("{prefix}/{s}")));
        }
        for s in sensors {
            n.push(format!("sensor_x/{s}"));
            n.push(format!("sensor_y/{s}"));
            n.push(format!("sensor_z/{s}"));
        }
        for f in feet {
            n.push(format!("cop_x/{f}"));
            n.push(format!("cop_y/{f}"));
        }
        for f in feet {
            n.push(format!("contact/{f}"));
        }
        n.extend(
            [
                "lateral_total",
                "zmp_x",
                "zmp_y",
                "true_zmp_x",
                "true_zmp_y",
                "wrench_zmp_x",
                "wrench_zmp_y",
                "com_x",
                "com_y",
                "com_z",
                "margin",
                "floor_angle",
                "floor_roll",
                "floor_pitch",
            ]
            .iter()
            .map(|s| s.to_string()),
        );
        for l in links {
            for c in LINK_COORDS {
                n.push(format!("link/{l}/{c}"));
            }
        }
        Self::new(n)
    }

    /// An empty log with the same columns as this one.
    pub fn empty_like(&self) -> Self {
        Self::new(self.names.clone())
    }

    /// Column names, in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }

    /// All columns, in the order of [`Log::names`].
    pub fn columns(&self) -> &[Vec<f64>] {
        &self.columns
    }

    /// Reserves room for `rows` more rows (so recording them does not allocate).
    pub fn reserve(&mut self, rows: usize) {
        for c in &mut self.columns {
            c.reserve(rows);
        }
    }

    /// Appends one row of values in column order (a log of another source than the
    /// simulator, e.g. the robot's). Allocates nothing within the reserved rows.
    ///
    /// Errors: a row whose length is not the number of columns.
    pub fn push_values(&mut self, values: &[f64]) -> crate::Result<()> {
        if values.len() != self.columns.len() {
            return Err(crate::Error::Value {
                parameter: "log row".into(),
                value: format!("{} values", values.len()),
                accepted: format!("{} (one per column)", self.columns.len()),
            });
        }
        for (c, &v) in self.columns.iter_mut().zip(values) {
            c.push(v);
        }
        Ok(())
    }

    /// A log of these columns (same lengths, checked).
    ///
    /// Errors: the names and columns differ in number, or the columns in length.
    pub fn from_columns(names: Vec<String>, columns: Vec<Vec<f64>>) -> crate::Result<Self> {
        let rows = columns.first().map_or(0, Vec::len);
        if names.len() != columns.len() || columns.iter().any(|c| c.len() != rows) {
            return Err(crate::Error::Value {
                parameter: "log".into(),
                value: format!("{} names, {} columns", names.len(), columns.len()),
                accepted: "one column per name, all of the same length".into(),
            });
        }
        Ok(Self {
            names,
            columns,
            cursor: 0,
        })
    }

    pub(crate) fn begin_row(&mut self) {
        self.cursor = 0;
    }

    pub(crate) fn push(&mut self, v: f64) {
        if let Some(c) = self.columns.get_mut(self.cursor) {
            c.push(v);
        }
        self.cursor += 1;
    }

    pub(crate) fn end_row(&mut self) {
        debug_assert_eq!(
            self.cursor,
            self.columns.len(),
            "a log row must fill every column"
        );
    }
}

/// The per-link log columns' suffixes, in the order of a [`LinkPose`].
const LINK_COORDS: [&str; 7] = ["x", "y", "z", "qw", "qx", "qy", "qz"];

/// A link frame's world pose as logged: origin x, y, z \[m\] then the orientation
/// quaternion w, x, y, z.
pub type LinkPose = [f64; 7];

/// One row of state, as the 3D and the planar simulations record it.
pub(crate) struct Row<'a> {
    pub time: f64,
    pub base_p: [f64; 3],
    pub base_q: [f64; 4],
    pub imu: crate::controller::Imu,
    pub q: &'a [f64],
    pub qd: &'a [f64],
    pub targets: &'a [f64],
    pub torque: &'a [f64],
    pub readings: &'a [f64],
    pub true_forces: &'a [f64],
    pub sensor_world: &'a [[f64; 3]],
    pub foot_cop: &'a [Option<[f64; 2]>],
    pub foot_of_sensor: &'a [usize],
    pub lateral: Option<f64>,
    pub zmp: Option<[f64; 2]>,
    pub true_zmp: Option<[f64; 2]>,
    pub wrench_zmp: Option<[f64; 2]>,
    pub com: [f64; 3],
    pub margin: Option<f64>,
    pub floor: f64,
    pub floor_axis: crate::floor::TiltAxis,
    pub links: &'a [LinkPose],
}

impl Log {
    /// Appends `row` in the column order of [`Log::for_names`].
    pub(crate) fn push_row(&mut self, r: &Row<'_>) {
        self.begin_row();
        self.push(r.time);
        for v in r.base_p.iter().chain(&r.base_q) {
            self.push(*v);
        }
        for v in [r.imu.roll, r.imu.pitch, r.imu.yaw] {
            self.push(v);
        }
        for v in r.imu.angular_velocity {
            self.push(v);
        }
        for s in [r.q, r.qd, r.targets, r.torque, r.readings, r.true_forces] {
            for v in s {
                self.push(*v);
            }
        }
        for p in r.sensor_world {
            self.push(p[0]);
            self.push(p[1]);
            self.push(p[2]);
        }
        for c in r.foot_cop {
            let c = c.unwrap_or([f64::NAN, f64::NAN]);
            self.push(c[0]);
            self.push(c[1]);
        }
        for fi in 0..r.foot_cop.len() {
            let total: f64 = r
                .foot_of_sensor
                .iter()
                .zip(r.readings)
                .filter(|(f, _)| **f == fi)
                .map(|(_, v)| *v)
                .sum();
            self.push(if total > crate::sensing::MIN_FORCE {
                1.0
            } else {
                0.0
            });
        }
        self.push(r.lateral.unwrap_or(f64::NAN));
        for z in [r.zmp, r.true_zmp, r.wrench_zmp] {
            let z = z.unwrap_or([f64::NAN, f64::NAN]);
            self.push(z[0]);
            self.push(z[1]);
        }
        for v in r.com {
            self.push(v);
        }
        self.push(r.margin.unwrap_or(f64::NAN));
        self.push(r.floor);
        let (roll, pitch) = match r.floor_axis {
            crate::floor::TiltAxis::X => (r.floor, 0.0),
            crate::floor::TiltAxis::Y => (0.0, r.floor),
        };
        self.push(roll);
        self.push(pitch);
        for l in r.links {
            for v in l {
                self.push(*v);
            }
        }
        self.end_row();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn link_and_floor_columns_follow_the_old_ones() {
        let log = Log::for_names(&["j"], &["s"], &["f"], &["a", "b"]);
        let names = log.names();
        let floor = names.iter().position(|n| n == "floor_angle").unwrap();
        assert_eq!(names[floor + 1], "floor_roll");
        assert_eq!(names[floor + 2], "floor_pitch");
        let links: Vec<&str> = names[floor + 3..].iter().map(String::as_str).collect();
        assert_eq!(links.len(), 14);
        assert_eq!(links[..3], ["link/a/x", "link/a/y", "link/a/z"]);
        assert_eq!(
            links[7..11],
            ["link/b/x", "link/b/y", "link/b/z", "link/b/qw"]
        );
        assert_eq!(links[13], "link/b/qz");
    }
}
