//! The scenarios the chapter runs: balance on the tilting floor and against pushes
//! ([`balance`]), the 3D walk ([`walk`]) and the sagittal walk ([`walk_sagittal`]).

pub mod balance;
pub mod walk;
pub mod walk_sagittal;
