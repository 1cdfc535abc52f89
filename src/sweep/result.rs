//! A finished sweep's rows: how each run ended ([`RunStatus`]), one [`Row`] per run with its
//! sizing report, and the [`SweepResult`] that holds them, with the counts of failed and
//! exceeded runs. Writing, merging, choosing and plotting the results live in their own files.

use crate::output::sizing::Sizing;
use crate::sweep::grid::Shard;
use serde::{Deserialize, Serialize};

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// Finished within every rating.
    Ok,
    /// Finished, but a joint exceeded its URDF effort or velocity rating.
    Exceeded,
    /// Stopped with an error.
    Failed,
}

impl RunStatus {
    pub(super) fn as_str(self) -> &'static str {
        match self {
            RunStatus::Ok => "ok",
            RunStatus::Exceeded => "exceeded",
            RunStatus::Failed => "failed",
        }
    }
}

/// One run of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Position in the grid (the first parameter varies slowest).
    pub index: usize,
    /// One value per swept parameter, in the sweep's order.
    pub values: Vec<f64>,
    /// How the run ended: finished within the ratings, exceeded one, or failed.
    pub status: RunStatus,
    /// The error of a failed run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The run's sizing report (absent for a failed run).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sizing: Option<Sizing>,
    /// Per parameter, the name its value stands for where the values are names (a `motor`
    /// parameter's catalogue entry, whose `values` entry is then its 0-based position in the
    /// list), else `null`; empty when no parameter has names.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub labels: Vec<Option<String>>,
    /// With `check_reference`: the largest |simulated − reference| actuation error over the
    /// run, relative to the largest |reference actuation| of that joint (for a free joint, to its
    /// largest load: see [`crate::output::report::JointError::relative_actuation`]), worst joint.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_relative_error: Option<f64>,
    /// Per closure of the scenario (a closed-chain run): its peak loads over the run.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub closures: Vec<ClosurePeaks>,
}

/// A closure's peak loads over one run of a sweep (a closure bearing's sizing numbers).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClosurePeaks {
    /// The closure's name.
    pub name: String,
    /// Peak |force| (N) and when (s).
    pub peak_force: f64,
    /// When the peak force occurs (s).
    pub peak_force_t: f64,
    /// Peak |moment| about the closure origin (N·m).
    pub peak_moment: f64,
    /// When the peak moment occurs (s).
    pub peak_moment_t: f64,
}

/// A finished sweep.
#[derive(Clone, Debug, Serialize)]
pub struct SweepResult {
    /// Parameter names, in column order.
    pub parameters: Vec<String>,
    /// Joint names.
    pub joints: Vec<String>,
    /// One row per run made: every grid point, or those of the shard that ran.
    pub rows: Vec<Row>,
    /// Worker threads used.
    pub threads: usize,
    /// Wall-clock time of the runs (s).
    pub elapsed_s: f64,
    /// The number of points of the whole grid (`rows` holds them all unless a shard ran).
    pub grid_size: usize,
    /// The slice of the grid that ran, for a sharded sweep.
    pub shard: Option<Shard>,
}

impl SweepResult {
    /// Each joint's kind ("revolute", "fixed", ...), from the first finished run.
    pub(super) fn joint_kinds(&self) -> Vec<&str> {
        self.rows
            .iter()
            .find_map(|r| r.sizing.as_ref())
            .map(|sz| sz.joints.iter().map(|j| j.kind.as_ref()).collect())
            .unwrap_or_default()
    }

    /// Runs that failed.
    pub fn failed(&self) -> usize {
        self.rows
            .iter()
            .filter(|r| r.status == RunStatus::Failed)
            .count()
    }

    /// Runs that exceeded a rating.
    pub fn exceeded(&self) -> usize {
        self.rows
            .iter()
            .filter(|r| r.status == RunStatus::Exceeded)
            .count()
    }
}
