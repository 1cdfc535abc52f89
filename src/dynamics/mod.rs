//! **Layer 3: the dynamics.** The one place that uses rapier: the model built into a rapier
//! multibody, stepped under a scenario ([`sim`]), with joint stops and friction, and every
//! joint's reaction wrench extracted from the simulated motion ([`wrench`], where the wrench
//! convention is stated once for the whole crate).
//!
//! May use: [`crate::drive`], [`crate::model`], [`crate::error`], [`crate::text`], and rapier.
//!
//! Closed loops, contacts and geometry queries belong here: they change what rapier is asked
//! to step and what each step measures.

pub mod closure;
pub mod sim;
pub mod wrench;
