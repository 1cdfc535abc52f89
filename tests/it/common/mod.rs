//! Code shared by the tests.

pub mod bless;
pub mod cli;
pub mod link_energy;
pub mod pinocchio;
pub mod seed_actuator;
pub mod seed_laws;
