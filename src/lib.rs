//! # kinetostat
//!
//! A rigid-multibody simulator for robot manipulator dynamics, built on rapier (f64). It loads a
//! robot from URDF into an immutable [`model::Model`], drives its joints along prescribed motion
//! laws or applied efforts ([`scenario::Scenario`]), steps it in rapier ([`sim::Simulation`]), and
//! measures every step the full reaction wrench passed through every joint
//! ([`wrench`]: the convention is stated there, once). [`analytic`] holds the closed-form
//! solution of the seed paper's three-member manipulator, which the tests compare against.

pub mod actuator;
pub mod analytic;
mod compiled;
pub mod error;
pub mod forward;
pub mod inertia;
pub mod inspect;
pub mod layout;
pub mod log;
pub mod meshes;
pub mod model;
pub mod motion;
pub mod plot;
pub mod reference;
pub mod report;
pub mod rnea;
pub mod run;
pub mod scenario;
pub mod scenario_file;
pub mod seed;
pub mod sim;
pub mod sizing;
pub mod sweep;
pub mod table;
pub mod text;
mod urdf_read;
pub mod warnings;
pub mod wrench;

pub use error::{Error, Result};
