//! **Layer 4: the references.** What each run is checked against, computed without rapier:
//! the seed arm's closed form ([`analytic`]), recursive Newton–Euler inverse dynamics
//! ([`rnea`]) and an independent forward-dynamics integration for free joints ([`forward`]), and for closed chains a Newton–Euler pass with
//! the closure wrenches solved for (and, where the loops move freely, an integration of their
//! constrained dynamics);
//! [`Reference`] picks the one that applies to a run and steps it beside the simulation.
//!
//! May use: [`crate::drive`], [`crate::model`], [`crate::error`], [`crate::text`], and from
//! [`crate::dynamics`] only the result types and the wrench convention, never the rapier world.
//! No file of this layer names rapier in code.

pub mod analytic;
mod closed;
mod closed_forward;
pub mod forward;
mod of_run;
pub mod rnea;

pub use of_run::*;
