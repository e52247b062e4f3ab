//! A point-mass model of the biped, for the multibody ZMP \[4.5\]–\[4.6\] of a gait.

use nalgebra::Vector3;

use super::leg::{LegAngles, LegGeometry, Side};
use crate::error::{Interval, Result, finite, in_range, positive};

/// Number of links of [`BipedMassModel`]: torso, then thigh, shank, foot of the left
/// leg, then of the right leg.
pub const LINKS: usize = 7;

/// Masses [kg] and centres of mass of the biped's links (point masses: the link
/// inertias are left out, so the ZMP from this model drops the I·θ̈ terms of \[4.5\]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BipedMassModel {
    /// Torso and pelvis mass [kg].
    pub torso_mass: f64,
    /// Torso/pelvis COM in the pelvis frame [m].
    pub torso_com: Vector3<f64>,
    /// Mass of each thigh [kg].
    pub thigh_mass: f64,
    /// Thigh COM as a fraction of the thigh length from the hip point, in [0, 1].
    pub thigh_com: f64,
    /// Mass of each shank [kg].
    pub shank_mass: f64,
    /// Shank COM as a fraction of the shank length from the knee, in [0, 1].
    pub shank_com: f64,
    /// Mass of each foot (with its ankle servos) [kg].
    pub foot_mass: f64,
    /// Foot COM in the foot frame, from the ankle point [m].
    pub foot_com: Vector3<f64>,
}

impl BipedMassModel {
    /// The Dany walker's approximate masses: 1.5 kg in all, torso and
    /// pelvis 0.5 kg with its COM 6 cm above the hip line, per leg 0.2 kg thigh,
    /// 0.15 kg shank (COMs mid-link), 0.15 kg foot (COM 2 cm under the ankle point).
    pub const DANY_WALKER: BipedMassModel = BipedMassModel {
        torso_mass: 0.5,
        torso_com: Vector3::new(0.0, 0.0, 0.06),
        thigh_mass: 0.2,
        thigh_com: 0.5,
        shank_mass: 0.15,
        shank_com: 0.5,
        foot_mass: 0.15,
        foot_com: Vector3::new(0.0, 0.0, -0.02),
    };

    /// Checks every mass is > 0, the fractions in [0, 1] and all numbers finite.
    pub fn validate(&self) -> Result<()> {
        positive("torso_mass", self.torso_mass)?;
        positive("thigh_mass", self.thigh_mass)?;
        positive("shank_mass", self.shank_mass)?;
        positive("foot_mass", self.foot_mass)?;
        in_range("thigh_com", self.thigh_com, Interval::closed(0.0, 1.0))?;
        in_range("shank_com", self.shank_com, Interval::closed(0.0, 1.0))?;
        for v in self.torso_com.iter() {
            finite("torso_com", *v)?;
        }
        for v in self.foot_com.iter() {
            finite("foot_com", *v)?;
        }
        Ok(())
    }

    /// Total mass [kg].
    pub fn total_mass(&self) -> f64 {
        self.torso_mass + 2.0 * (self.thigh_mass + self.shank_mass + self.foot_mass)
    }

    /// Link masses [kg] in the order of [`BipedMassModel::link_coms`].
    pub fn masses(&self) -> [f64; LINKS] {
        let (t, s, f) = (self.thigh_mass, self.shank_mass, self.foot_mass);
        [self.torso_mass, t, s, f, t, s, f]
    }

    /// World positions [m] of the link COMs (torso, left thigh, shank, foot, right
    /// thigh, shank, foot) with the pelvis origin at `pelvis` [m], upright, yaw 0.
    pub fn link_coms(
        &self,
        geometry: &LegGeometry,
        pelvis: &Vector3<f64>,
        left: &LegAngles,
        right: &LegAngles,
    ) -> [Vector3<f64>; LINKS] {
        let mut out = [*pelvis + self.torso_com; LINKS];
        for (i, (side, q)) in [(Side::Left, left), (Side::Right, right)]
            .into_iter()
            .enumerate()
        {
            let p = geometry.points(side, q);
            out[1 + 3 * i] = pelvis + p.hip + (p.knee - p.hip) * self.thigh_com;
            out[2 + 3 * i] = pelvis + p.knee + (p.ankle - p.knee) * self.shank_com;
            out[3 + 3 * i] = pelvis + p.ankle + p.foot * self.foot_com;
        }
        out
    }

    /// Whole-body COM [m] for a pose (see [`BipedMassModel::link_coms`]).
    pub fn com(
        &self,
        geometry: &LegGeometry,
        pelvis: &Vector3<f64>,
        left: &LegAngles,
        right: &LegAngles,
    ) -> Vector3<f64> {
        let m = self.masses();
        let r = self.link_coms(geometry, pelvis, left, right);
        let mut s = Vector3::zeros();
        for i in 0..LINKS {
            s += r[i] * m[i];
        }
        s / self.total_mass()
    }
}

impl Default for BipedMassModel {
    fn default() -> Self {
        Self::DANY_WALKER
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn total_and_straight_leg_com() {
        let m = BipedMassModel::DANY_WALKER;
        assert!((m.total_mass() - 1.5).abs() < 1e-12);
        let g = LegGeometry::DANY_WALKER;
        let c = m.com(&g, &Vector3::new(0.0, 0.0, 0.22), &[0.0; 5], &[0.0; 5]);
        // By hand: torso 0.5·0.28, thighs 0.4·(0.22 − 0.0475), shanks 0.3·(0.22 − 0.1425),
        // feet 0.3·(0.03 − 0.02).
        let want = (0.5 * 0.28 + 0.4 * 0.1725 + 0.3 * 0.0775 + 0.3 * 0.01) / 1.5;
        assert!((c.z - want).abs() < 1e-12 && c.x.abs() < 1e-15 && c.y.abs() < 1e-15);
    }
}
