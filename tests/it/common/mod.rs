//! Code shared by the tests.

pub mod bless;
pub mod cli;
pub mod link_energy;
pub mod loops;
pub mod pinocchio;
pub mod planar;
pub mod seed_actuator;
pub mod seed_laws;

/// The text of a caught panic's payload (a `&str` or a `String`; other payloads are named).
pub fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(non-text panic payload)".to_string()
    }
}
