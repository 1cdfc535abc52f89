//! Code shared by the tests.

pub mod pinocchio;
