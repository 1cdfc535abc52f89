//! **Layer 5: the outputs.** What a run's results become: the MCAP log and its Foxglove layout
//! ([`log`], [`layout`]), the printed and JSON report ([`report`]), the sizing report of the
//! joints' motors, gearboxes and bearings ([`sizing`]), plots (`plot`), and the summary of a
//! run file ([`inspect`]).
//!
//! May use: every layer below ([`crate::reference`], [`crate::dynamics`], [`crate::drive`],
//! [`crate::model`]), [`crate::error`], [`crate::text`]. Nothing here changes a result.

pub mod inspect;
pub mod layout;
pub mod log;
pub(crate) mod plot;
pub mod recover;
pub mod report;
pub mod sizing;
