//! A sweep's results as files: the CSV columns (one set of sizing columns per joint), the
//! number formatting that reads back to the same f64, and the JSON file that holds every
//! number exactly, which [`SweepResult::merge`] reads back.

use crate::error::{Error, Result};
use crate::output::sizing::JointSizing;
use crate::sweep::best::{Best, Worst};
use crate::sweep::grid::{Shard, short};
use crate::sweep::result::{Row, SweepResult};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The sizing columns of each joint, in CSV order: (suffix, value).
fn joint_columns(j: &JointSizing) -> [(&'static str, f64); 19] {
    let margin =
        |c: Option<crate::output::sizing::LimitCheck>| c.map(|c| c.margin).unwrap_or(f64::NAN);
    // A fixed joint has no effort, velocity or power: those columns stay empty.
    let m = |x: f64| if j.kind == "fixed" { f64::NAN } else { x };
    [
        ("peak_effort", m(j.peak_effort.value)),
        ("peak_effort_t", m(j.peak_effort.time)),
        ("rms_effort", m(j.rms_effort)),
        ("peak_velocity", m(j.peak_velocity.value)),
        ("peak_velocity_t", m(j.peak_velocity.time)),
        ("peak_power", m(j.peak_power.value)),
        ("peak_power_t", m(j.peak_power.time)),
        ("energy", m(j.energy)),
        ("net_work", m(j.net_work)),
        ("peak_constraint_force", j.peak_constraint_force.value),
        ("peak_constraint_force_t", j.peak_constraint_force.time),
        ("peak_constraint_moment", j.peak_constraint_moment.value),
        ("peak_constraint_moment_t", j.peak_constraint_moment.time),
        ("effort_margin", margin(j.effort_limit)),
        ("velocity_margin", margin(j.velocity_limit)),
        ("peak_stop_load", m(j.peak_stop_load.value)),
        ("stop_impulse", m(j.stop_impulse)),
        ("peak_impact_force", j.peak_impact_force.value),
        ("peak_impact_moment", j.peak_impact_moment.value),
    ]
}

const COLUMN_SUFFIXES: [&str; 19] = [
    "peak_effort",
    "peak_effort_t",
    "rms_effort",
    "peak_velocity",
    "peak_velocity_t",
    "peak_power",
    "peak_power_t",
    "energy",
    "net_work",
    "peak_constraint_force",
    "peak_constraint_force_t",
    "peak_constraint_moment",
    "peak_constraint_moment_t",
    "effort_margin",
    "velocity_margin",
    "peak_stop_load",
    "stop_impulse",
    "peak_impact_force",
    "peak_impact_moment",
];

/// The columns of each closure of a closed-chain sweep, after the joints'.
const CLOSURE_SUFFIXES: [&str; 4] = ["peak_force", "peak_force_t", "peak_moment", "peak_moment_t"];

fn out_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Output {
        path: path.to_path_buf(),
        what: "the sweep results",
        message: e.to_string(),
    }
}

/// Formats a number for the CSV: shortest text that reads back to the same f64; empty for NaN
/// (a quantity that does not apply).
fn num(x: f64) -> String {
    if x.is_nan() { String::new() } else { short(x) }
}

/// A sweep's JSON file: what [`SweepResult::write_json`] writes and
/// [`SweepResult::merge`] reads back.
#[derive(Serialize, Deserialize)]
pub(super) struct Out {
    pub(super) parameters: Vec<String>,
    pub(super) joints: Vec<String>,
    pub(super) grid_size: usize,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub(super) shard: Option<Shard>,
    /// Recomputed from the rows when read back.
    #[serde(skip_deserializing)]
    pub(super) worst: Vec<Worst>,
    /// Recomputed from the rows when read back, like `worst`.
    #[serde(skip_deserializing)]
    pub(super) best: Vec<Best>,
    pub(super) rows: Vec<Row>,
}

impl SweepResult {
    /// The CSV header.
    pub fn header(&self) -> Vec<String> {
        let mut h = vec!["run".to_string()];
        h.extend(self.parameters.iter().cloned());
        h.push("status".into());
        h.push("error".into());
        h.push("max_relative_error".into());
        for j in &self.joints {
            for s in COLUMN_SUFFIXES {
                h.push(format!("{j}.{s}"));
            }
        }
        for c in self.closure_names() {
            for s in CLOSURE_SUFFIXES {
                h.push(format!("{c}.{s}"));
            }
        }
        h
    }

    /// The closures' names (a closed-chain sweep's), from the first run that has them.
    fn closure_names(&self) -> Vec<String> {
        self.rows
            .iter()
            .find(|r| !r.closures.is_empty())
            .map(|r| r.closures.iter().map(|c| c.name.clone()).collect())
            .unwrap_or_default()
    }

    /// The CSV records, one per run, in grid order.
    pub fn records(&self) -> Vec<Vec<String>> {
        let closures = self.closure_names();
        self.rows
            .iter()
            .map(|r| {
                let mut rec = vec![r.index.to_string()];
                // A named value (a motor's catalogue entry) by its name.
                rec.extend(
                    r.values
                        .iter()
                        .enumerate()
                        .map(|(k, v)| match r.labels.get(k) {
                            Some(Some(name)) => name.clone(),
                            _ => num(*v),
                        }),
                );
                rec.push(r.status.as_str().into());
                rec.push(r.error.clone().unwrap_or_default());
                rec.push(r.max_relative_error.map(num).unwrap_or_default());
                for j in 0..self.joints.len() {
                    match &r.sizing {
                        // Times are step multiples k·dt: printed as such (0.95, not the
                        // 0.9500000000000001 that 19 × 0.05 is in binary).
                        Some(s) => rec.extend(joint_columns(&s.joints[j]).iter().map(|c| {
                            if c.0.ends_with("_t") && !c.1.is_nan() {
                                crate::text::short(c.1)
                            } else {
                                num(c.1)
                            }
                        })),
                        None => {
                            rec.extend(std::iter::repeat_n(String::new(), COLUMN_SUFFIXES.len()))
                        }
                    }
                }
                for name in &closures {
                    match r.closures.iter().find(|c| &c.name == name) {
                        Some(c) => rec.extend([
                            num(c.peak_force),
                            crate::text::short(c.peak_force_t),
                            num(c.peak_moment),
                            crate::text::short(c.peak_moment_t),
                        ]),
                        None => {
                            rec.extend(std::iter::repeat_n(String::new(), CLOSURE_SUFFIXES.len()))
                        }
                    }
                }
                rec
            })
            .collect()
    }

    /// Writes the rows as CSV.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        let text = self.to_csv()?;
        std::fs::write(path, text).map_err(|e| out_err(path, e))
    }

    /// The rows as the CSV text [`Self::write_csv`] writes.
    pub fn to_csv(&self) -> Result<String> {
        let here = Path::new("the sweep results");
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(self.header())
            .map_err(|e| out_err(here, e))?;
        for rec in self.records() {
            w.write_record(rec).map_err(|e| out_err(here, e))?;
        }
        let bytes = w.into_inner().map_err(|e| out_err(here, e))?;
        String::from_utf8(bytes).map_err(|e| out_err(here, e))
    }

    /// Writes the rows (and the worst cases) as JSON.
    pub fn write_json(&self, path: &Path) -> Result<()> {
        let text = self.to_json()?;
        std::fs::write(path, text).map_err(|e| out_err(path, e))
    }

    /// The rows and the worst cases as the JSON text [`Self::write_json`] writes.
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string_pretty(&Out {
            parameters: self.parameters.clone(),
            joints: self.joints.clone(),
            grid_size: self.grid_size,
            shard: self.shard,
            worst: self.worst(),
            best: self.best(),
            rows: self.rows.clone(),
        })
        .map_err(|e| out_err(Path::new("the sweep results"), e))
    }
}
