//! The physics: the 3D rapier world of the robot ([`world`]), the planar sagittal and
//! frontal models ([`planar`]) and the floor under both ([`floor`]).

pub mod floor;
pub mod planar;
pub mod world;
