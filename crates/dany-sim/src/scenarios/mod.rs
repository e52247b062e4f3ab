//! The scenarios the chapter runs: balance on the tilting floor and against pushes
//! ([`balance`]), the recovery step from standing ([`recovery`]), the 3D walk ([`walk`]) and the sagittal walk ([`walk_sagittal`]).

pub mod balance;
pub mod recovery;
pub mod walk;
pub mod walk_sagittal;
