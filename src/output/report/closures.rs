//! The closures' part of a run's report: each closure's wrench at the report times, and over
//! the run its peak loads (the bearing loads a closure joint is sized for), the loop equations'
//! largest residual and the largest deviation from the reference.

use crate::drive::closure::Closure;
use crate::dynamics::closure::Mobility;
use crate::dynamics::wrench::JointWrench;
use crate::model::Model;
use crate::output::report::{fixed, sci};
use serde::Serialize;
use std::fmt::Write;

fn arr(v: &nalgebra::Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// One closure's wrench at one report time (the convention of `StepResult::closures`).
#[derive(Clone, Debug, Serialize)]
pub struct ClosureAtTime {
    /// The closure's name.
    pub name: String,
    /// Force on the child link, in the closure frame's axes (N).
    pub force: [f64; 3],
    /// Moment on the child link about the closure origin, in the closure frame's axes (N·m).
    pub torque: [f64; 3],
    /// The force in world axes (N).
    pub force_world: [f64; 3],
    /// The moment in world axes (N·m).
    pub torque_world: [f64; 3],
    /// The reference's force and moment (closure axes), where the run has a reference.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference: Option<[[f64; 3]; 2]>,
}

/// The closures at one instant, for the report.
pub(crate) fn at_time(
    closures: &[Closure],
    sim: &[JointWrench],
    reference: Option<&[JointWrench]>,
) -> Vec<ClosureAtTime> {
    closures
        .iter()
        .zip(sim)
        .enumerate()
        .map(|(i, (c, w))| ClosureAtTime {
            name: c.name.clone(),
            force: arr(&w.force),
            torque: arr(&w.torque),
            force_world: arr(&w.force_world),
            torque_world: arr(&w.torque_world),
            reference: reference
                .and_then(|r| r.get(i))
                .map(|r| [arr(&r.force), arr(&r.torque)]),
        })
        .collect()
}

/// One closure over the run.
#[derive(Clone, Debug, Serialize)]
pub struct ClosureSummary {
    /// The closure's name.
    pub name: String,
    /// Its type.
    pub kind: &'static str,
    /// The parent link's name.
    pub parent: String,
    /// The child link's name.
    pub child: String,
    /// The peak |force| over the run (N): the bearing's radial and axial load together.
    pub peak_force: f64,
    /// When it occurs (s).
    pub peak_force_at: f64,
    /// The peak |moment| about the closure origin (N·m).
    pub peak_moment: f64,
    /// When it occurs (s).
    pub peak_moment_at: f64,
    /// max |simulated − reference| over the run of any force component (N), where the run has
    /// a reference.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_error_force: Option<f64>,
    /// The same of any moment component (N·m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_error_torque: Option<f64>,
    /// Some of this closure's components are statically indeterminate (an over-constrained
    /// loop): its peaks then hold the minimum-norm choice of those, not physics alone.
    pub includes_indeterminate: bool,
}

/// The closures of a run.
#[derive(Clone, Debug, Serialize)]
pub struct ClosuresReport {
    /// Ranks, redundancy, drivers, dependent joints and the indeterminate components.
    pub mobility: Mobility,
    /// The largest residual of the loop equations over the run (m or rad). For loops that move
    /// freely ([`Mobility::free_dof`] > 0): the closure drift, the largest residual rapier's
    /// step leaves before the state is projected back onto the loops.
    pub max_residual: f64,
    /// Each closure over the run.
    pub closures: Vec<ClosureSummary>,
}

/// Collects [`ClosuresReport`] step by step.
pub(crate) struct ClosureTracker {
    report: ClosuresReport,
}

impl ClosureTracker {
    pub(crate) fn new(model: &Model, closures: &[Closure], mobility: Mobility) -> ClosureTracker {
        let indeterminate = |name: &str| mobility.indeterminate.iter().any(|i| i.element == name);
        let flags: Vec<bool> = closures.iter().map(|c| indeterminate(&c.name)).collect();
        ClosureTracker {
            report: ClosuresReport {
                mobility,
                max_residual: 0.0,
                closures: closures
                    .iter()
                    .zip(flags)
                    .map(|(c, includes_indeterminate)| ClosureSummary {
                        name: c.name.clone(),
                        kind: c.kind.as_str(),
                        parent: model.links[c.parent].name.clone(),
                        child: model.links[c.child].name.clone(),
                        peak_force: 0.0,
                        peak_force_at: 0.0,
                        peak_moment: 0.0,
                        peak_moment_at: 0.0,
                        max_error_force: None,
                        max_error_torque: None,
                        includes_indeterminate,
                    })
                    .collect(),
            },
        }
    }

    pub(crate) fn record(
        &mut self,
        t: f64,
        residual: f64,
        sim: &[JointWrench],
        reference: Option<&[JointWrench]>,
    ) {
        let r = &mut self.report;
        r.max_residual = r.max_residual.max(residual);
        for (i, (s, w)) in r.closures.iter_mut().zip(sim).enumerate() {
            let (f, m) = (w.force.norm(), w.torque.norm());
            if f > s.peak_force {
                (s.peak_force, s.peak_force_at) = (f, t);
            }
            if m > s.peak_moment {
                (s.peak_moment, s.peak_moment_at) = (m, t);
            }
            if let Some(e) = reference.and_then(|r| r.get(i)) {
                let ef = (w.force - e.force).amax();
                let et = (w.torque - e.torque).amax();
                s.max_error_force = Some(s.max_error_force.unwrap_or(0.0).max(ef));
                s.max_error_torque = Some(s.max_error_torque.unwrap_or(0.0).max(et));
            }
        }
    }

    pub(crate) fn finish(self) -> ClosuresReport {
        self.report
    }
}

impl ClosuresReport {
    /// The closures' lines of the terminal table.
    pub(crate) fn write_table(&self, s: &mut String) {
        let m = &self.mobility;
        let _ = writeln!(
            s,
            "\nclosures: {} constraint equations, {} independent ({} redundant); the loops' {} degree(s) of freedom driven by {}{}; passive loop joints {}; largest loop residual {} (m or rad){}",
            m.constraints,
            m.rank,
            m.redundant,
            m.dof,
            if m.drivers.is_empty() {
                "no driver".into()
            } else {
                m.drivers.join(", ")
            },
            if m.free_dof > 0 {
                format!(", {} moving freely", m.free_dof)
            } else {
                String::new()
            },
            if m.dependent.is_empty() {
                "none".into()
            } else {
                m.dependent.join(", ")
            },
            sci(self.max_residual, 2),
            if m.free_dof > 0 {
                ", the drift of rapier's step before each projection back onto the loops"
            } else {
                ""
            }
        );
        // A peak that prints as zero is rounding noise: its time means nothing.
        let at = |v: f64, t: f64| {
            if fixed(v, 6).trim_start_matches('-') == "0.000000" {
                String::new()
            } else {
                format!(" at t = {} s", crate::text::short(t))
            }
        };
        for c in &self.closures {
            let _ = write!(
                s,
                "  {} ({}, {} on {}): peak |F| {} N{}, peak |M| {} N*m{}",
                c.name,
                c.kind,
                c.parent,
                c.child,
                fixed(c.peak_force, 6),
                at(c.peak_force, c.peak_force_at),
                fixed(c.peak_moment, 6),
                at(c.peak_moment, c.peak_moment_at),
            );
            if let (Some(f), Some(t)) = (c.max_error_force, c.max_error_torque) {
                let _ = write!(
                    s,
                    "; largest |sim - ref| {} N, {} N*m",
                    sci(f, 2),
                    sci(t, 2)
                );
            }
            if c.includes_indeterminate {
                let _ = write!(
                    s,
                    " (over-constrained: the peaks include its indeterminate components, a minimum-norm choice)"
                );
            }
            let _ = writeln!(s);
        }
        if self.mobility.redundant > 0 {
            let _ = writeln!(
                s,
                "  (the joints' bearing loads in the sizing table include their indeterminate components too)"
            );
        }
    }
}
