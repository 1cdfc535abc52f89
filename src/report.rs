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
///
/// Serialized with every negative zero written as `0.0` (through a wrapping serializer, at the
/// end of this file): JSON readers see the same zeros as the table.
#[derive(Clone, Debug, Serialize)]
#[serde(remote = "Self")]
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
    /// Embed the mesh files in the log (else `file://` URLs of this machine); default true.
    pub meshes: bool,
    /// Write a layout for the run beside the file (`run.mcap` → `run.layout.json`).
    pub layout: bool,
    /// The joint whose reaction components the layout plots (default: the base weld).
    pub reaction_joint: Option<usize>,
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
                meshes: lo.meshes,
                layout: lo.layout,
                reaction_joint: lo.reaction_joint,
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

// ---------------------------------------------------------------------------------------------
// Numbers and columns as text.

/// `v` in fixed notation with `prec` decimals (`{:.prec$}`), without the sign of a value that
/// rounds to zero at that precision: `-1e-9` and `-0.0` print as `0.000000`, never `-0.000000`.
pub fn fixed(v: f64, prec: usize) -> String {
    unsigned(format!("{v:.prec$}"))
}

/// `v` in exponent notation with `prec` decimals (`{:.prec$e}`), without the sign of a zero:
/// `-0.0` prints as `0.000e0`, never `-0.000e0`.
pub fn sci(v: f64, prec: usize) -> String {
    unsigned(format!("{v:.prec$e}"))
}

/// `v` with a negative zero made positive; every other value (NaN included) unchanged.
pub fn unsigned_zero(v: f64) -> f64 {
    if v == 0.0 { 0.0 } else { v }
}

/// A formatted number without its '-' where every digit of its mantissa is zero.
fn unsigned(text: String) -> String {
    match text.strip_prefix('-') {
        Some(rest)
            if rest
                .split(['e', 'E'])
                .next()
                .is_some_and(|m| m.bytes().all(|b| b == b'0' || b == b'.')) =>
        {
            rest.to_string()
        }
        _ => text,
    }
}

/// The length of `s` in characters: the unit in which `{:<w$}` pads.
pub(crate) fn chars(s: &str) -> usize {
    s.chars().count()
}

/// Column widths: each column's widest cell among `header` and `rows`, and at least `min`.
pub(crate) fn widths<R: AsRef<[String]>>(header: &[&str], min: &[usize], rows: &[R]) -> Vec<usize> {
    (0..header.len())
        .map(|k| {
            rows.iter()
                .filter_map(|r| r.as_ref().get(k))
                .map(|c| chars(c))
                .chain([chars(header[k]), min[k]])
                .max()
                .unwrap_or(0)
        })
        .collect()
}

/// One line of a table: two spaces, then the cells one space apart, each padded to its width
/// (left-aligned, or right-aligned where `right`), without trailing spaces.
pub(crate) fn write_row<C: AsRef<str>>(
    s: &mut String,
    cells: &[C],
    widths: &[usize],
    right: &[bool],
) {
    let mut line = String::from(" ");
    for ((c, &w), &r) in cells.iter().zip(widths).zip(right) {
        let c = c.as_ref();
        let _ = if r {
            write!(line, " {c:>w$}")
        } else {
            write!(line, " {c:<w$}")
        };
    }
    s.push_str(line.trim_end());
    s.push('\n');
}

/// A vector's three components, `fixed(_, 6)`.
fn v3(v: &[f64; 3]) -> [String; 3] {
    v.map(|x| fixed(x, 6))
}

impl RunReport {
    /// The report as a table for a terminal. Every column is as wide as its widest entry (joint
    /// names included), and no number prints as a negative zero.
    pub fn to_table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "kinetostat: robot \"{}\" from {}\n  dt = {} s, duration = {} s ({} steps)",
            self.robot,
            self.source,
            unsigned_zero(self.dt),
            unsigned_zero(self.duration),
            self.steps
        );
        let _ = writeln!(s, "  convention: {}", self.convention);
        for tr in &self.times {
            let _ = writeln!(s, "\nt = {} s", unsigned_zero(tr.t));
            if let Some(seed) = &tr.seed {
                let header = ["control effort", "simulated", "analytic", "difference"];
                let rows = [
                    ("M12 at A (N*m, about +X)", seed.m12),
                    ("F23 at B (N, along S3 = -X)", seed.f23),
                ]
                .map(|(name, c)| {
                    [
                        name.to_string(),
                        fixed(c.simulated, 10),
                        fixed(c.analytic, 10),
                        sci(c.difference, 3),
                    ]
                });
                let w = widths(&header, &[30, 16, 16, 12], &rows);
                let right = [false, true, true, true];
                write_row(&mut s, &header, &w, &right);
                for r in &rows {
                    write_row(&mut s, r, &w, &right);
                }
            }
            let header = [
                "joint",
                "type",
                "position",
                "velocity",
                "acceleration",
                "actuation",
            ];
            let rows: Vec<[String; 6]> = tr
                .joints
                .iter()
                .map(|j| {
                    [
                        j.name.clone(),
                        j.kind.to_string(),
                        fixed(j.position, 6),
                        fixed(j.velocity, 6),
                        fixed(j.acceleration, 6),
                        fixed(j.actuation, 6),
                    ]
                })
                .collect();
            let w = widths(&header, &[10, 10, 12, 12, 12, 12], &rows);
            let right = [false, false, true, true, true, true];
            write_row(&mut s, &header, &w, &right);
            for r in &rows {
                write_row(&mut s, r, &w, &right);
            }
            for j in tr.joints.iter().filter(|j| j.limit != 0.0) {
                let unit = if j.kind == "prismatic" { "N" } else { "N*m" };
                let _ = writeln!(
                    s,
                    "  {} is on its joint stop, which carries {} {unit} along the axis (not in its actuation)",
                    j.name,
                    fixed(j.limit, 6)
                );
            }
            let _ = writeln!(
                s,
                "  reaction wrenches, parent on child, about the joint origin:"
            );
            // Columns: joint, axes, force x y z, a gap (three spaces in all), torque x y z.
            let mut rows: Vec<[String; 9]> = Vec::new();
            let mut push = |name: &str, axes: &str, f: &[f64; 3], t: &[f64; 3]| {
                let [fx, fy, fz] = v3(f);
                let [tx, ty, tz] = v3(t);
                rows.push([
                    name.to_string(),
                    axes.to_string(),
                    fx,
                    fy,
                    fz,
                    String::new(),
                    tx,
                    ty,
                    tz,
                ]);
            };
            for j in &tr.joints {
                push(&j.name, "joint", &j.force, &j.torque);
                push("", "world", &j.force_world, &j.torque_world);
                if let Some(a) = &j.analytic {
                    push("", "ref", &a.force, &a.torque);
                }
            }
            let (force, torque) = ("force (N): x y z", "torque (N*m): x y z");
            let mut w = widths(
                &["joint", "axes", "", "", "", "", "", "", ""],
                &[10, 6, 12, 12, 12, 1, 12, 12, 12],
                &rows,
            );
            // Each group's label spans its three columns, right-aligned; a longer label widens
            // the group's first column.
            for (first, label) in [(2, force), (6, torque)] {
                let span = w[first] + w[first + 1] + w[first + 2] + 2;
                w[first] += chars(label).saturating_sub(span);
            }
            let groups = [
                w[0],
                w[1],
                w[2] + w[3] + w[4] + 2,
                w[5],
                w[6] + w[7] + w[8] + 2,
            ];
            write_row(
                &mut s,
                &["joint", "axes", force, "", torque],
                &groups,
                &[false, false, true, false, true],
            );
            let right = [false, false, true, true, true, false, true, true, true];
            for r in &rows {
                write_row(&mut s, r, &w, &right);
            }
        }
        if let Some(errs) = &self.max_error {
            let _ = writeln!(
                s,
                "\nlargest |simulated - reference| over all {} steps; reference: {}.\n  Relative to the largest magnitude over the run of the actuation, and of any force or\n  torque component of that joint (a millionth of the joint's largest load where the\n  reference is zero throughout; for a free joint, whose actuation may be near zero, the\n  actuation's error is relative to the joint's largest load):",
                self.steps + 1,
                self.reference.map(|r| r.describe()).unwrap_or("none")
            );
            if let Some(h) = self.reference_substep.map(unsigned_zero) {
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
            // name, actuation, force, torque, and where the reference integrates the motion,
            // position and velocity.
            let rows: Vec<Vec<String>> = errs
                .iter()
                .map(|e| {
                    let mut r = vec![
                        e.name.clone(),
                        sci(e.relative_actuation(), 2),
                        sci(e.relative(max3(&e.force), max3(&e.force_scale)), 2),
                        sci(e.relative(max3(&e.torque), max3(&e.torque_scale)), 2),
                    ];
                    if let (Some(p), Some(v)) = (e.position, e.velocity) {
                        r.extend([sci(p, 2), sci(v, 2)]);
                    }
                    r
                })
                .collect();
            let w = widths(&["", "", "", "", "", ""], &[10, 0, 0, 0, 0, 0], &rows);
            for r in &rows {
                let _ = write!(
                    s,
                    "  {:<w0$} actuation {:>w1$}   force {:>w2$}   torque {:>w3$}",
                    r[0],
                    r[1],
                    r[2],
                    r[3],
                    w0 = w[0],
                    w1 = w[1],
                    w2 = w[2],
                    w3 = w[3]
                );
                if let [p, v] = &r[4..] {
                    let _ = write!(
                        s,
                        "   position {p:>w4$}   velocity {v:>w5$}",
                        w4 = w[4],
                        w5 = w[5]
                    );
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

// ---------------------------------------------------------------------------------------------
// JSON without negative zeros.

impl Serialize for RunReport {
    /// As derived, through a serializer that writes every `-0.0` as `0.0`.
    fn serialize<S: serde::Serializer>(
        &self,
        serializer: S,
    ) -> std::result::Result<S::Ok, S::Error> {
        RunReport::serialize(self, NoNegativeZero(serializer))
    }
}

/// A serializer that writes every negative zero (f64 or f32) as a positive one and hands all
/// else, nested values included, to the serializer it wraps. Its compound states
/// (`SerializeSeq`, `SerializeStruct`, …) are the wrapped serializer's, wrapped the same way.
struct NoNegativeZero<S>(S);

/// A value to serialize through [`NoNegativeZero`].
struct Unsigned<'a, T: ?Sized>(&'a T);

impl<T: Serialize + ?Sized> Serialize for Unsigned<'_, T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        self.0.serialize(NoNegativeZero(s))
    }
}

macro_rules! forward {
    ($($method:ident($t:ty)),* $(,)?) => {
        $(fn $method(self, v: $t) -> std::result::Result<S::Ok, S::Error> {
            self.0.$method(v)
        })*
    };
}

impl<S: serde::Serializer> serde::Serializer for NoNegativeZero<S> {
    type Ok = S::Ok;
    type Error = S::Error;
    type SerializeSeq = NoNegativeZero<S::SerializeSeq>;
    type SerializeTuple = NoNegativeZero<S::SerializeTuple>;
    type SerializeTupleStruct = NoNegativeZero<S::SerializeTupleStruct>;
    type SerializeTupleVariant = NoNegativeZero<S::SerializeTupleVariant>;
    type SerializeMap = NoNegativeZero<S::SerializeMap>;
    type SerializeStruct = NoNegativeZero<S::SerializeStruct>;
    type SerializeStructVariant = NoNegativeZero<S::SerializeStructVariant>;

    forward!(
        serialize_bool(bool),
        serialize_i8(i8),
        serialize_i16(i16),
        serialize_i32(i32),
        serialize_i64(i64),
        serialize_i128(i128),
        serialize_u8(u8),
        serialize_u16(u16),
        serialize_u32(u32),
        serialize_u64(u64),
        serialize_u128(u128),
        serialize_char(char),
        serialize_str(&str),
        serialize_bytes(&[u8]),
        serialize_unit_struct(&'static str),
    );

    fn serialize_f32(self, v: f32) -> std::result::Result<S::Ok, S::Error> {
        self.0.serialize_f32(if v == 0.0 { 0.0 } else { v })
    }

    fn serialize_f64(self, v: f64) -> std::result::Result<S::Ok, S::Error> {
        self.0.serialize_f64(unsigned_zero(v))
    }

    fn serialize_none(self) -> std::result::Result<S::Ok, S::Error> {
        self.0.serialize_none()
    }

    fn serialize_some<T: ?Sized + Serialize>(self, v: &T) -> std::result::Result<S::Ok, S::Error> {
        self.0.serialize_some(&Unsigned(v))
    }

    fn serialize_unit(self) -> std::result::Result<S::Ok, S::Error> {
        self.0.serialize_unit()
    }

    fn serialize_unit_variant(
        self,
        name: &'static str,
        index: u32,
        variant: &'static str,
    ) -> std::result::Result<S::Ok, S::Error> {
        self.0.serialize_unit_variant(name, index, variant)
    }

    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        name: &'static str,
        v: &T,
    ) -> std::result::Result<S::Ok, S::Error> {
        self.0.serialize_newtype_struct(name, &Unsigned(v))
    }

    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        name: &'static str,
        index: u32,
        variant: &'static str,
        v: &T,
    ) -> std::result::Result<S::Ok, S::Error> {
        self.0
            .serialize_newtype_variant(name, index, variant, &Unsigned(v))
    }

    fn serialize_seq(
        self,
        len: Option<usize>,
    ) -> std::result::Result<Self::SerializeSeq, S::Error> {
        self.0.serialize_seq(len).map(NoNegativeZero)
    }

    fn serialize_tuple(self, len: usize) -> std::result::Result<Self::SerializeTuple, S::Error> {
        self.0.serialize_tuple(len).map(NoNegativeZero)
    }

    fn serialize_tuple_struct(
        self,
        name: &'static str,
        len: usize,
    ) -> std::result::Result<Self::SerializeTupleStruct, S::Error> {
        self.0.serialize_tuple_struct(name, len).map(NoNegativeZero)
    }

    fn serialize_tuple_variant(
        self,
        name: &'static str,
        index: u32,
        variant: &'static str,
        len: usize,
    ) -> std::result::Result<Self::SerializeTupleVariant, S::Error> {
        self.0
            .serialize_tuple_variant(name, index, variant, len)
            .map(NoNegativeZero)
    }

    fn serialize_map(
        self,
        len: Option<usize>,
    ) -> std::result::Result<Self::SerializeMap, S::Error> {
        self.0.serialize_map(len).map(NoNegativeZero)
    }

    fn serialize_struct(
        self,
        name: &'static str,
        len: usize,
    ) -> std::result::Result<Self::SerializeStruct, S::Error> {
        self.0.serialize_struct(name, len).map(NoNegativeZero)
    }

    fn serialize_struct_variant(
        self,
        name: &'static str,
        index: u32,
        variant: &'static str,
        len: usize,
    ) -> std::result::Result<Self::SerializeStructVariant, S::Error> {
        self.0
            .serialize_struct_variant(name, index, variant, len)
            .map(NoNegativeZero)
    }

    fn collect_str<T: ?Sized + std::fmt::Display>(
        self,
        v: &T,
    ) -> std::result::Result<S::Ok, S::Error> {
        self.0.collect_str(v)
    }

    fn is_human_readable(&self) -> bool {
        self.0.is_human_readable()
    }
}

impl<C: serde::ser::SerializeSeq> serde::ser::SerializeSeq for NoNegativeZero<C> {
    type Ok = C::Ok;
    type Error = C::Error;
    fn serialize_element<T: ?Sized + Serialize>(
        &mut self,
        v: &T,
    ) -> std::result::Result<(), C::Error> {
        self.0.serialize_element(&Unsigned(v))
    }
    fn end(self) -> std::result::Result<C::Ok, C::Error> {
        self.0.end()
    }
}

impl<C: serde::ser::SerializeTuple> serde::ser::SerializeTuple for NoNegativeZero<C> {
    type Ok = C::Ok;
    type Error = C::Error;
    fn serialize_element<T: ?Sized + Serialize>(
        &mut self,
        v: &T,
    ) -> std::result::Result<(), C::Error> {
        self.0.serialize_element(&Unsigned(v))
    }
    fn end(self) -> std::result::Result<C::Ok, C::Error> {
        self.0.end()
    }
}

impl<C: serde::ser::SerializeTupleStruct> serde::ser::SerializeTupleStruct for NoNegativeZero<C> {
    type Ok = C::Ok;
    type Error = C::Error;
    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        v: &T,
    ) -> std::result::Result<(), C::Error> {
        self.0.serialize_field(&Unsigned(v))
    }
    fn end(self) -> std::result::Result<C::Ok, C::Error> {
        self.0.end()
    }
}

impl<C: serde::ser::SerializeTupleVariant> serde::ser::SerializeTupleVariant for NoNegativeZero<C> {
    type Ok = C::Ok;
    type Error = C::Error;
    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        v: &T,
    ) -> std::result::Result<(), C::Error> {
        self.0.serialize_field(&Unsigned(v))
    }
    fn end(self) -> std::result::Result<C::Ok, C::Error> {
        self.0.end()
    }
}

impl<C: serde::ser::SerializeMap> serde::ser::SerializeMap for NoNegativeZero<C> {
    type Ok = C::Ok;
    type Error = C::Error;
    fn serialize_key<T: ?Sized + Serialize>(&mut self, k: &T) -> std::result::Result<(), C::Error> {
        self.0.serialize_key(&Unsigned(k))
    }
    fn serialize_value<T: ?Sized + Serialize>(
        &mut self,
        v: &T,
    ) -> std::result::Result<(), C::Error> {
        self.0.serialize_value(&Unsigned(v))
    }
    fn serialize_entry<K: ?Sized + Serialize, V: ?Sized + Serialize>(
        &mut self,
        k: &K,
        v: &V,
    ) -> std::result::Result<(), C::Error> {
        self.0.serialize_entry(&Unsigned(k), &Unsigned(v))
    }
    fn end(self) -> std::result::Result<C::Ok, C::Error> {
        self.0.end()
    }
}

impl<C: serde::ser::SerializeStruct> serde::ser::SerializeStruct for NoNegativeZero<C> {
    type Ok = C::Ok;
    type Error = C::Error;
    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        v: &T,
    ) -> std::result::Result<(), C::Error> {
        self.0.serialize_field(key, &Unsigned(v))
    }
    fn skip_field(&mut self, key: &'static str) -> std::result::Result<(), C::Error> {
        self.0.skip_field(key)
    }
    fn end(self) -> std::result::Result<C::Ok, C::Error> {
        self.0.end()
    }
}

impl<C: serde::ser::SerializeStructVariant> serde::ser::SerializeStructVariant
    for NoNegativeZero<C>
{
    type Ok = C::Ok;
    type Error = C::Error;
    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        v: &T,
    ) -> std::result::Result<(), C::Error> {
        self.0.serialize_field(key, &Unsigned(v))
    }
    fn skip_field(&mut self, key: &'static str) -> std::result::Result<(), C::Error> {
        self.0.skip_field(key)
    }
    fn end(self) -> std::result::Result<C::Ok, C::Error> {
        self.0.end()
    }
}
