//! The physics: what every model shares ([`core`]: the robot's state around the physics and
//! the methods on it), the 3D rapier world of the robot ([`world`]), the planar sagittal and
//! frontal models ([`planar`]) and the floor under both ([`floor`]).

pub mod core;
pub mod floor;
pub mod planar;
pub mod world;
