//! A run's report: joint states and wrenches at chosen times, compared with the analytic solution
//! where one exists, as a table for people and as JSON for programs.

use crate::error::{Error, Result};
use crate::model::Model;
use crate::reference::{Reference, ReferenceKind};
use crate::scenario::Scenario;
use crate::sim::{JointState, Simulation, StepResult};
use crate::sizing::{Sizing, SizingTracker};
use crate::wrench::JointWrench;
use nalgebra::Vector3;
use serde::Serialize;
use std::fmt::Write as _;
use std::sync::Arc;

/// The wrench convention in words (the same text as the crate docs).
pub const CONVENTION: &str = "wrench = force and moment that the parent link exerts on the child link through the joint, moment about the joint frame's origin (the child link frame's origin), in the joint frame's axes (force, torque) and in world axes (force_world, torque_world); actuation = its component along the joint axis (torque for revolute, force for prismatic); SI units";

/// How the sign of M12 relates to the paper's printed value.
pub const M12_SIGN_NOTE: &str = "M12 is the moment member 1 exerts on member 2 about +X (the direction in which phi2 grows). At t = 0.5 s it is -1.1454 N*m: the paper's eq. (18) gives the same value, but the paper prints \"0 - 0.324 + 1.47 = 1.146\", both terms with the opposite sign, i.e. the moment about -X (or the moment member 2 exerts on member 1). Same magnitude, opposite sign convention.";

fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// The analytic values for one joint.
#[derive(Clone, Debug, Serialize)]
pub struct AnalyticJoint {
    /// Closed-form Newton–Euler actuation.
    pub actuation: f64,
    pub force: [f64; 3],
    pub torque: [f64; 3],
    pub force_world: [f64; 3],
    pub torque_world: [f64; 3],
    /// The Lagrange (virtual work) effort, for joints A (M12) and B (F23).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lagrange: Option<f64>,
}

/// One joint at one report time.
#[derive(Clone, Debug, Serialize)]
pub struct JointReport {
    pub name: String,
    #[serde(rename = "type")]
    pub kind: &'static str,
    pub position: f64,
    pub velocity: f64,
    pub acceleration: f64,
    pub actuation: f64,
    /// The joint stop's part of the axial component (N·m or N): nonzero only for a free joint
    /// on its `<limit>` (see [`JointWrench::limit`]).
    pub limit: f64,
    pub force: [f64; 3],
    pub torque: [f64; 3],
    pub force_world: [f64; 3],
    pub torque_world: [f64; 3],
    /// The constraint part (wrench minus actuation), joint frame axes.
    pub constraint_force: [f64; 3],
    pub constraint_torque: [f64; 3],
    pub analytic: Option<AnalyticJoint>,
}

/// A simulated value next to its analytic value.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Comparison {
    pub simulated: f64,
    pub analytic: f64,
    pub difference: f64,
}

impl Comparison {
    fn new(simulated: f64, analytic: f64) -> Self {
        Comparison {
            simulated,
            analytic,
            difference: simulated - analytic,
        }
    }
}

/// The paper's two control efforts at one time.
#[derive(Clone, Debug, Serialize)]
pub struct SeedComparison {
    /// M12 (N·m, about +X), simulated vs Lagrange.
    pub m12: Comparison,
    /// F23 (N, along S3), simulated vs Lagrange.
    pub f23: Comparison,
}

/// Everything at one report time.
#[derive(Clone, Debug, Serialize)]
pub struct TimeReport {
    pub t: f64,
    pub joints: Vec<JointReport>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<SeedComparison>,
}

/// The largest deviation from the analytic solution over the whole run, for one joint.
#[derive(Clone, Debug, Serialize)]
pub struct JointError {
    pub name: String,
    /// max |simulated − analytic| of the actuation.
    pub actuation: f64,
    /// max over the run of |simulated − analytic| for each force component (joint axes).
    pub force: [f64; 3],
    pub torque: [f64; 3],
    /// The largest |analytic value| of each quantity over the run (the scale of the error).
    pub actuation_scale: f64,
    pub force_scale: [f64; 3],
    pub torque_scale: [f64; 3],
    /// Where the reference integrates the motion (runs with free joints): max |simulated −
    /// reference| of the joint position (rad or m) over the run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    /// As `position`, of the joint velocity (rad/s or m/s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity: Option<f64>,
    /// The joint is free (effort-driven or passive): its actuation, the applied effort less
    /// damping, may be near zero, so the table measures its error against the joint's largest
    /// load.
    pub free: bool,
}

fn max3(v: &[f64; 3]) -> f64 {
    v.iter().copied().fold(0.0, f64::max)
}

impl JointError {
    /// The joint's largest load over the run: of its actuation and of any force or torque
    /// component.
    pub fn load(&self) -> f64 {
        self.actuation_scale
            .max(max3(&self.force_scale))
            .max(max3(&self.torque_scale))
    }

    /// An error relative to `scale`, or, where the quantity is zero throughout in the reference
    /// (rounding noise in both), to a millionth of the joint's largest load.
    pub fn relative(&self, error: f64, scale: f64) -> f64 {
        let b = scale.max(1e-6 * self.load());
        if b > 0.0 { error / b } else { error }
    }

    /// The actuation's error relative to its largest magnitude; for a free joint, whose
    /// actuation (the applied effort less damping) may be near zero, relative to the joint's
    /// largest load.
    pub fn relative_actuation(&self) -> f64 {
        let scale = if self.free {
            self.load()
        } else {
            self.actuation_scale
        };
        self.relative(self.actuation, scale)
    }
}

/// A whole run's report.
#[derive(Clone, Debug, Serialize)]
pub struct RunReport {
    pub robot: String,
    pub source: String,
    pub dt: f64,
    pub duration: f64,
    pub steps: usize,
    pub convention: &'static str,
    /// What the simulation is compared with (`None` when the run skipped the reference).
    pub reference: Option<ReferenceKind>,
    pub times: Vec<TimeReport>,
    /// Instants whose wrenches and velocities were left out of `max_error` because a joint
    /// stop took an impact there (the position errors keep every instant).
    #[serde(skip_serializing_if = "is_zero")]
    pub impact_steps_skipped: usize,
    /// The Runge–Kutta substep (s) of the forward-dynamics reference, where the run has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference_substep: Option<f64>,
    /// Max errors against the analytic solution over every step, where one exists.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_error: Option<Vec<JointError>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub m12_sign: Option<&'static str>,
    /// What the run did that a user should know (e.g. a motion outside the joint limits).
    pub warnings: Vec<String>,
    /// What the loader accepted in the robot's URDF but a user should know (an impossible
    /// inertia, an ignored `<mimic>`, skipped elements), each with its file, element and line.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub load_warnings: Vec<crate::model::Warning>,
    /// Per joint: peaks, RMS, power, energy, bearing loads and the verdict against the URDF's
    /// ratings (see [`crate::sizing`]).
    pub sizing: Sizing,
}

/// Tracks the largest errors against a reference over a run.
#[derive(Clone, Debug)]
pub struct ErrorTracker {
    errors: Vec<JointError>,
    /// Steps left to skip in the wrench errors after a stop impact.
    skip: usize,
    /// Steps whose wrenches were not compared because of a stop impact.
    skipped: usize,
    /// The instant being recorded is one of them.
    skipping: bool,
}

impl ErrorTracker {
    /// A tracker for the joints of `model`.
    pub fn new(model: &Model) -> Self {
        ErrorTracker {
            errors: model
                .joints
                .iter()
                .map(|j| JointError {
                    name: j.name.clone(),
                    actuation: 0.0,
                    force: [0.0; 3],
                    torque: [0.0; 3],
                    actuation_scale: 0.0,
                    force_scale: [0.0; 3],
                    torque_scale: [0.0; 3],
                    position: None,
                    velocity: None,
                    free: false,
                })
                .collect(),
            skip: 0,
            skipped: 0,
            skipping: false,
        }
    }

    /// Notes a joint-stop impact at this instant, in the simulation or in the reference: the
    /// simulation lands a joint on its stop at the end of a step, the reference at the instant
    /// it arrives, so for up to a step one of them has stopped and the other not: their
    /// velocities differ by about the arrival velocity, and their wrenches by what that makes.
    /// This instant and the next are left out of the wrench and velocity errors (and counted);
    /// the position errors keep every instant.
    pub fn impact(&mut self) {
        self.skip = 2;
    }

    /// Marks the free joints of `scenario` (see [`JointError::free`]).
    pub fn mark_free(&mut self, scenario: &Scenario) {
        for (e, d) in self.errors.iter_mut().zip(&scenario.drives) {
            e.free = matches!(d, crate::scenario::Drive::Effort { .. });
        }
    }

    /// How many instants' wrenches were left out because of stop impacts.
    pub fn skipped(&self) -> usize {
        self.skipped
    }

    /// Records one instant: simulated and reference wrenches, one per joint.
    pub fn record(&mut self, sim: &[JointWrench], reference: &[JointWrench]) {
        self.skipping = self.skip > 0;
        if self.skipping {
            self.skip -= 1;
            self.skipped += 1;
            return;
        }
        for (j, r) in reference.iter().enumerate() {
            let (s, e) = (&sim[j], &mut self.errors[j]);
            e.actuation = e.actuation.max((s.actuation - r.actuation).abs());
            e.actuation_scale = e.actuation_scale.max(r.actuation.abs());
            for k in 0..3 {
                e.force[k] = e.force[k].max((s.force[k] - r.force[k]).abs());
                e.torque[k] = e.torque[k].max((s.torque[k] - r.torque[k]).abs());
                e.force_scale[k] = e.force_scale[k].max(r.force[k].abs());
                e.torque_scale[k] = e.torque_scale[k].max(r.torque[k].abs());
            }
        }
    }

    /// Records one instant's motion: simulated and reference joint states, one per joint (after
    /// [`Self::record`] of the same instant: velocities at a stop impact are left out).
    pub fn record_motion(&mut self, sim: &[JointState], reference: &[JointState]) {
        for ((s, r), e) in sim.iter().zip(reference).zip(&mut self.errors) {
            let p = e.position.get_or_insert(0.0);
            *p = p.max((s.position - r.position).abs());
            let v = e.velocity.get_or_insert(0.0);
            if !self.skipping {
                *v = v.max((s.velocity - r.velocity).abs());
            }
        }
    }

    /// The errors so far.
    pub fn errors(&self) -> &[JointError] {
        &self.errors
    }
}

/// Step indices of the report times; each must lie in [0, duration].
pub fn report_steps(scenario: &Scenario, at: &[f64]) -> Result<Vec<usize>> {
    let mut steps = Vec::new();
    for &t in at {
        if !t.is_finite() || t < -0.5 * scenario.dt || t > scenario.duration + 0.5 * scenario.dt {
            return Err(Error::scenario(
                "--at",
                format!(
                    "report time {t} s is outside the run (0 to {} s)",
                    scenario.duration
                ),
            ));
        }
        steps.push((t / scenario.dt).round().max(0.0) as usize);
    }
    if steps.is_empty() {
        steps.push(scenario.num_steps());
    }
    Ok(steps)
}

fn joint_reports(
    model: &Model,
    r: &StepResult,
    reference: Option<&[JointWrench]>,
    lagrange: Option<(usize, usize, f64, f64)>,
) -> Vec<JointReport> {
    model
        .joints
        .iter()
        .enumerate()
        .map(|(j, joint)| {
            let w = &r.wrenches[j];
            let s = &r.joints[j];
            let (cf, ct) = w.constraint(joint.kind, &joint.axis);
            let an = reference.map(|refw| {
                let aw = &refw[j];
                AnalyticJoint {
                    actuation: aw.actuation,
                    force: arr(&aw.force),
                    torque: arr(&aw.torque),
                    force_world: arr(&aw.force_world),
                    torque_world: arr(&aw.torque_world),
                    lagrange: match lagrange {
                        Some((a, _, m12, _)) if a == j => Some(m12),
                        Some((_, b, _, f23)) if b == j => Some(f23),
                        _ => None,
                    },
                }
            });
            JointReport {
                name: joint.name.clone(),
                kind: joint.kind.as_str(),
                position: s.position,
                velocity: s.velocity,
                acceleration: s.acceleration,
                actuation: w.actuation,
                limit: w.limit,
                force: arr(&w.force),
                torque: arr(&w.torque),
                force_world: arr(&w.force_world),
                torque_world: arr(&w.torque_world),
                constraint_force: arr(&cf),
                constraint_torque: arr(&ct),
                analytic: an,
            }
        })
        .collect()
}

/// Where and how often a run is logged.
#[derive(Clone, Debug)]
pub struct LogOptions {
    /// The MCAP file to write.
    pub path: std::path::PathBuf,
    /// Logging rate (Hz); `None` logs every step up to [`crate::log::DEFAULT_LOG_HZ`].
    pub hz: Option<f64>,
    /// Folders to find `package://` meshes in.
    pub package_paths: Vec<std::path::PathBuf>,
}

/// Options of a run besides the model and the scenario.
#[derive(Default)]
pub struct RunOptions<'a> {
    /// Report times (s); empty means the end of the run.
    pub at: &'a [f64],
    /// Write an MCAP log.
    pub log: Option<LogOptions>,
    /// Write plots (SVG) into this folder.
    pub plot: Option<std::path::PathBuf>,
    /// Checked every step; when set, the run stops (the log is finished) with
    /// [`Error::Interrupted`].
    pub interrupt: Option<&'a std::sync::atomic::AtomicBool>,
    /// Skip the analytic / Newton–Euler reference (no max-error columns, no `/analytic` and
    /// `/error` channels): for sweeps, where only the sizing numbers are wanted.
    pub skip_reference: bool,
    /// Called with (steps done, total steps) about every thousand steps and at the end.
    pub progress: Option<&'a dyn Fn(usize, usize)>,
}

/// What a finished log holds.
#[derive(Clone, Debug)]
pub struct LogSummary {
    pub path: std::path::PathBuf,
    pub messages: u64,
    pub warnings: Vec<String>,
}

/// Runs `scenario` on `model` and reports at the times `at` (no log).
pub fn simulate(model: Arc<Model>, scenario: Scenario, at: &[f64]) -> Result<RunReport> {
    simulate_with(
        model,
        scenario,
        &RunOptions {
            at,
            ..Default::default()
        },
    )
    .map(|(r, _)| r)
}

/// Runs `scenario` on `model` with the given options. If the run fails part-way (a diverging
/// step, a bad expression value, an interrupt), the log is still finished, holding every step
/// logged until then, and the error is returned.
pub fn simulate_with(
    model: Arc<Model>,
    scenario: Scenario,
    options: &RunOptions,
) -> Result<(RunReport, Option<LogSummary>)> {
    let steps = report_steps(&scenario, options.at)?;
    let mut reference = Reference::for_run(&model, &scenario)?;
    let seed_joints = reference.seed().map(|s| s.arm.joints);
    let mut tracker = ErrorTracker::new(&model);
    tracker.mark_free(&scenario);
    let mut sizing = SizingTracker::new(&model);
    let use_reference = !options.skip_reference;
    let mut times = Vec::new();
    let (dt, duration, n) = (scenario.dt, scenario.duration, scenario.num_steps());
    let gravity = scenario.gravity;
    let mut sim = Simulation::new(model.clone(), scenario)?;
    let mut log = match &options.log {
        Some(lo) => {
            let hz = lo
                .hz
                .unwrap_or_else(|| (1.0 / dt).min(crate::log::DEFAULT_LOG_HZ));
            if !hz.is_finite() || hz <= 0.0 {
                return Err(Error::scenario(
                    "--log-hz",
                    format!("the logging rate must be a positive number of Hz, got {hz}"),
                ));
            }
            let setup = crate::log::LogSetup {
                path: &lo.path,
                model: &model,
                scenario: sim.scenario(),
                stride: crate::log::stride_for(dt, hz),
                analytic: use_reference,
                motion: reference.motion().is_some(),
                package_paths: &lo.package_paths,
            };
            Some(crate::log::RunLog::create(
                &setup,
                use_reference && seed_joints.is_some(),
            )?)
        }
        None => None,
    };
    let all_joints: Vec<usize> = (0..model.joints.len()).collect();
    let mut plot = options
        .plot
        .as_ref()
        .map(|_| crate::plot::PlotData::new(&model, if use_reference { &all_joints } else { &[] }));
    // About a thousand points a line: smooth to the eye, small files.
    let plot_stride = (n / 1000).max(1);
    let outcome = sim.run(|r| {
        if let Some(flag) = options.interrupt
            && flag.load(std::sync::atomic::Ordering::Relaxed)
        {
            return Err(Error::Interrupted { time: r.time });
        }
        if let Some(p) = options.progress
            && (r.step % 1024 == 0 || r.step == n)
        {
            p(r.step, n);
        }
        sizing.record(&model, r);
        let (refw, lagrange) = if use_reference {
            reference.at(&model, &gravity, r)?;
            let lagrange = reference
                .lagrange()
                .zip(seed_joints)
                .map(|((m12, f23), sj)| (sj[1], sj[2], m12, f23));
            let refw = reference.wrenches();
            if !r.impulses.is_empty() || reference.impact() {
                tracker.impact();
            }
            tracker.record(&r.wrenches, refw);
            if let Some(m) = reference.motion() {
                tracker.record_motion(&r.joints, m);
            }
            (Some(refw), lagrange)
        } else {
            (None, None)
        };
        if let Some(l) = log.as_mut() {
            let motion = reference.motion().filter(|_| use_reference);
            l.log(
                r,
                refw,
                motion,
                lagrange.map(|(_, _, m, f)| (m, f)),
                r.step == n,
            )?;
        }
        if let Some(p) = plot
            .as_mut()
            .filter(|_| r.step % plot_stride == 0 || r.step == n)
        {
            p.t.push(r.time);
            for (j, joint) in model.joints.iter().enumerate() {
                let w = &r.wrenches[j];
                p.actuation[j].push(w.actuation);
                let (cf, ct) = w.constraint(joint.kind, &joint.axis);
                for k in 0..3 {
                    p.constraint[j][k].push(cf[k]);
                    p.constraint[j][k + 3].push(ct[k]);
                }
            }
            for (j, w) in refw.unwrap_or(&[]).iter().enumerate() {
                let value = match lagrange {
                    Some((a, _, m12, _)) if a == j => m12,
                    Some((_, b, _, f23)) if b == j => f23,
                    _ => w.actuation,
                };
                if let Some(v) = p.analytic[j].as_mut() {
                    v.push(value);
                }
            }
        }
        if steps.contains(&r.step) {
            let seed = lagrange.map(|(a, b, m12, f23)| SeedComparison {
                m12: Comparison::new(r.wrenches[a].actuation, m12),
                f23: Comparison::new(r.wrenches[b].actuation, f23),
            });
            let joints = joint_reports(&model, r, refw, lagrange);
            times.push(TimeReport {
                t: r.time,
                joints,
                seed,
            });
        }
        Ok(())
    });
    // The log is finished whatever happened, so it stays readable.
    let summary = match log {
        Some(l) => {
            let path = l.path().to_path_buf();
            let warnings = l.warnings.clone();
            let finished = l.finish();
            match (&outcome, finished) {
                (_, Ok(messages)) => Some(LogSummary {
                    path,
                    messages,
                    warnings,
                }),
                (Ok(()), Err(e)) => return Err(e),
                (Err(_), Err(_)) => None,
            }
        }
        None => None,
    };
    outcome?;
    if let (Some(dir), Some(p)) = (&options.plot, &plot) {
        crate::plot::write_plots(dir, &model, p)?;
    }
    times.sort_by(|a, b| a.t.total_cmp(&b.t));
    Ok((
        RunReport {
            robot: model.name.clone(),
            source: model.source.clone(),
            dt,
            duration,
            steps: n,
            convention: CONVENTION,
            times,
            reference: use_reference.then(|| reference.kind()),
            reference_substep: reference.substep().filter(|_| use_reference),
            impact_steps_skipped: tracker.skipped(),
            max_error: use_reference.then(|| tracker.errors().to_vec()),
            m12_sign: seed_joints.filter(|_| use_reference).map(|_| M12_SIGN_NOTE),
            warnings: sim.warnings(),
            load_warnings: model.warnings.clone(),
            sizing: sizing.finish(&model),
        },
        summary,
    ))
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

fn v3(v: &[f64; 3]) -> String {
    format!("{:>12.6} {:>12.6} {:>12.6}", v[0], v[1], v[2])
}

impl RunReport {
    /// The report as a table for a terminal.
    pub fn to_table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "kinetostat: robot \"{}\" from {}\n  dt = {} s, duration = {} s ({} steps)",
            self.robot, self.source, self.dt, self.duration, self.steps
        );
        let _ = writeln!(s, "  convention: {}", self.convention);
        for tr in &self.times {
            let _ = writeln!(s, "\nt = {} s", tr.t);
            if let Some(seed) = &tr.seed {
                let _ = writeln!(
                    s,
                    "  {:<30} {:>16} {:>16} {:>12}",
                    "control effort", "simulated", "analytic", "difference"
                );
                for (name, c) in [
                    ("M12 at A (N*m, about +X)", seed.m12),
                    ("F23 at B (N, along S3 = -X)", seed.f23),
                ] {
                    let _ = writeln!(
                        s,
                        "  {:<30} {:>16.10} {:>16.10} {:>12.3e}",
                        name, c.simulated, c.analytic, c.difference
                    );
                }
            }
            let _ = writeln!(
                s,
                "  {:<10} {:<10} {:>12} {:>12} {:>12} {:>12}",
                "joint", "type", "position", "velocity", "acceleration", "actuation"
            );
            for j in &tr.joints {
                let _ = writeln!(
                    s,
                    "  {:<10} {:<10} {:>12.6} {:>12.6} {:>12.6} {:>12.6}",
                    j.name, j.kind, j.position, j.velocity, j.acceleration, j.actuation
                );
            }
            for j in tr.joints.iter().filter(|j| j.limit != 0.0) {
                let unit = if j.kind == "prismatic" { "N" } else { "N*m" };
                let _ = writeln!(
                    s,
                    "  {} is on its joint stop, which carries {:.6} {unit} along the axis (not in its actuation)",
                    j.name, j.limit
                );
            }
            let _ = writeln!(
                s,
                "  reaction wrenches, parent on child, about the joint origin:\n  {:<10} {:<6} {:>38}   {:>38}",
                "joint", "axes", "force (N): x y z", "torque (N*m): x y z"
            );
            for j in &tr.joints {
                let _ = writeln!(
                    s,
                    "  {:<10} {:<6} {}   {}",
                    j.name,
                    "joint",
                    v3(&j.force),
                    v3(&j.torque)
                );
                let _ = writeln!(
                    s,
                    "  {:<10} {:<6} {}   {}",
                    "",
                    "world",
                    v3(&j.force_world),
                    v3(&j.torque_world)
                );
                if let Some(a) = &j.analytic {
                    let _ = writeln!(
                        s,
                        "  {:<10} {:<6} {}   {}",
                        "",
                        "ref",
                        v3(&a.force),
                        v3(&a.torque)
                    );
                }
            }
        }
        if let Some(errs) = &self.max_error {
            let _ = writeln!(
                s,
                "\nlargest |simulated - reference| over all {} steps; reference: {}.\n  Relative to the largest magnitude over the run of the actuation, and of any force or\n  torque component of that joint (a millionth of the joint's largest load where the\n  reference is zero throughout; for a free joint, whose actuation may be near zero, the\n  actuation's error is relative to the joint's largest load):",
                self.steps + 1,
                self.reference.map(|r| r.describe()).unwrap_or("none")
            );
            if let Some(h) = self.reference_substep {
                let _ = writeln!(
                    s,
                    "  The reference integrates the motion (RK4, substep {h} s); position and velocity are\n  the largest absolute deviations of the simulated motion from it (rad or m, rad/s or m/s)."
                );
            }
            if self.impact_steps_skipped > 0 {
                let _ = writeln!(
                    s,
                    "  The wrench and velocity errors leave out {} instants at joint-stop impacts: the\n  simulation stops a joint at the end of a step, the reference at the instant it arrives.",
                    self.impact_steps_skipped
                );
            }
            let width = errs
                .iter()
                .map(|e| e.name.len())
                .max()
                .unwrap_or(10)
                .max(10);
            for e in errs {
                let _ = write!(
                    s,
                    "  {:<width$} actuation {:.2e}   force {:.2e}   torque {:.2e}",
                    e.name,
                    e.relative_actuation(),
                    e.relative(max3(&e.force), max3(&e.force_scale)),
                    e.relative(max3(&e.torque), max3(&e.torque_scale)),
                );
                if let (Some(p), Some(v)) = (e.position, e.velocity) {
                    let _ = write!(s, "   position {p:.2e}   velocity {v:.2e}");
                }
                let _ = writeln!(s);
            }
        }
        let _ = writeln!(s, "\n{}", self.sizing.to_table().trim_end());
        if let Some(note) = self.m12_sign {
            let _ = writeln!(s, "\nsign of M12: {note}");
        }
        s
    }
}
