//! The log of a run, as named columns of `f64` (one row per log period).
//!
//! Column names (joint, sensor and foot names from the model):
//! `time` \[s\]; `base_x`, `base_y`, `base_z` \[m\] and `base_qw`, `base_qx`, `base_qy`,
//! `base_qz` (root link pose); `imu_roll`, `imu_pitch`, `imu_yaw` \[rad\];
//! `imu_wx`, `imu_wy`, `imu_wz` (body-frame angular velocity) \[rad/s\];
//! `q/<joint>` \[rad\], `qd/<joint>` \[rad/s\], `target/<joint>` \[rad\], `torque/<joint>` \[N·m\];
//! `force/<sensor>` (reading) and `true_force/<sensor>` \[N\]; `sensor_x/<sensor>`,
//! `sensor_y/<sensor>` (contact point, world) \[m\]; `cop_x/<foot>`, `cop_y/<foot>` (the
//! foot's centre of pressure \[4.9\] in its own frame, NaN without load) \[m\];
//! `contact/<foot>` (1 when loaded); `lateral_total` \[4.10\] \[m\]; `zmp_x`, `zmp_y`
//! (combined ZMP from the readings, world) and `true_zmp_x`, `true_zmp_y` \[m\];
//! `com_x`, `com_y`, `com_z` (true COM) \[m\]; `margin` (signed distance of the ZMP from the
//! support polygon's edge, positive inside) \[m\]; `floor_angle` \[rad\].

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
        let joints: Vec<&str> = robot.actuated().map(|j| j.name.as_str()).collect();
        for prefix in ["q", "qd", "target", "torque"] {
            n.extend(joints.iter().map(|j| format!("{prefix}/{j}")));
        }
        for prefix in ["force", "true_force"] {
            n.extend(robot.sensors.iter().map(|s| format!("{prefix}/{}", s.name)));
        }
        for s in &robot.sensors {
            n.push(format!("sensor_x/{}", s.name));
            n.push(format!("sensor_y/{}", s.name));
        }
        for f in &robot.feet {
            let name = &robot.links[f.link].name;
            n.push(format!("cop_x/{name}"));
            n.push(format!("cop_y/{name}"));
        }
        for f in &robot.feet {
            n.push(format!("contact/{}", robot.links[f.link].name));
        }
        n.extend(
            [
                "lateral_total",
                "zmp_x",
                "zmp_y",
                "true_zmp_x",
                "true_zmp_y",
                "com_x",
                "com_y",
                "com_z",
                "margin",
                "floor_angle",
            ]
            .iter()
            .map(|s| s.to_string()),
        );
        Self::new(n)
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
