//! **Layer 1: the model.** The robot as an immutable description, built once from URDF: links,
//! joints, inertias, frames and meshes, with the loader's warnings.
//!
//! Like Pinocchio's `Model` or MuJoCo's `mjModel`, nothing here changes while the robot moves;
//! the per-step state lives in [`crate::dynamics`] and [`crate::reference`].
//!
//! May use: [`crate::error`], [`crate::text`]. Nothing else of the crate.
//!
//! A new kind of robot input (xacro, another description format) is read here and ends as a
//! [`Model`].

pub mod inertia;
pub mod meshes;
mod robot;
pub(crate) mod urdf_read;
pub(crate) mod warnings;

pub use robot::*;
