//! The command line: the arguments (clap), one function per subcommand, and the exit
//! status. Everything it does is the library's; this layer parses, calls and prints.

use clap::{Parser, Subcommand};
use kinetostat::model::{InertiaPolicy, LoadOptions, Model, WarningKind};
use kinetostat::run::scenario_file::{LogSpec, ScenarioFile, hold_still_scenario};
use kinetostat::{Error, run::seed};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(Parser)]
#[command(
    name = "kinetostat",
    version,
    allow_negative_numbers = true,
    about = "Rigid-multibody simulation of robot manipulators on rapier, with every joint's reaction wrench checked against the analytic solution"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate a robot and report joint states and reaction wrenches.
    ///
    /// With no argument, runs the built-in scenario (robots/three_member.toml): the seed paper's
    /// three-member manipulator (phi2 = -0.4 cos^2(pi t/2), S3 = 1.2 - 8 t^3, F = (2, -3, 4) N at
    /// the gripper D), compared with the Lagrange solution. With --scenario, runs a scenario
    /// file. With a URDF alone, holds every joint still at zero (or at the nearest limit) under
    /// gravity and reports what each joint carries (dt = 1e-3 s, 0.01 s unless given).
    #[command(allow_negative_numbers = true)]
    Simulate {
        /// A URDF file to hold still (default: the built-in scenario).
        #[arg(conflicts_with = "scenario")]
        robot: Option<PathBuf>,
        /// A scenario file (TOML).
        #[arg(long, value_name = "FILE.toml")]
        scenario: Option<PathBuf>,
        /// Time step in seconds (default: the scenario's).
        #[arg(long)]
        dt: Option<f64>,
        /// Simulated time in seconds (default: the scenario's).
        #[arg(long)]
        duration: Option<f64>,
        /// Report time in seconds (repeatable; default: the scenario file's report_times, else
        /// the end of the run; the built-in case reports at 0.5 s, or at the end with
        /// --duration).
        #[arg(long = "at", value_name = "T")]
        at: Vec<f64>,
        /// Print the report as JSON on stdout.
        #[arg(long)]
        json: bool,
        /// Write the run to this MCAP file (default: ROBOTNAME.mcap in the working directory).
        #[arg(long, value_name = "FILE.mcap")]
        out: Option<PathBuf>,
        /// Logging rate in Hz (default: every step up to 1 kHz, then decimated to 1 kHz).
        #[arg(long, value_name = "HZ")]
        log_hz: Option<f64>,
        /// Rate in Hz of the 3D view's arrows and labels (/loads, /labels), drawn in their links'
        /// frames so they move with them in between (default: 100 Hz, capped at the logging
        /// rate; every number they show is on its own channel at the logging rate).
        #[arg(long, value_name = "HZ")]
        display_hz: Option<f64>,
        /// Compression of the log's chunks: zstd (default, smallest), lz4 (faster to write,
        /// larger), none.
        #[arg(long, value_name = "KIND", value_parser = ["zstd", "lz4", "none"])]
        compression: Option<String>,
        /// Do not write a log.
        #[arg(long, conflicts_with_all = ["out", "log_hz", "display_hz", "compression"])]
        no_log: bool,
        /// Write plots (SVG and PNG) of every joint's effort and constraint components into DIR.
        #[arg(long, value_name = "DIR")]
        plot: Option<PathBuf>,
        /// A folder to look for package:// meshes in (repeatable; searched before
        /// ROS_PACKAGE_PATH and AMENT_PREFIX_PATH).
        #[arg(long, value_name = "DIR")]
        package_path: Vec<PathBuf>,
        /// Do not embed the mesh files in the log: name them by file:// URLs of this machine
        /// (a smaller file, whose meshes only Foxglove desktop on this machine shows).
        #[arg(long)]
        no_meshes: bool,
        /// The joint whose reaction components the run's layout (NAME.layout.json, written
        /// beside the log) plots; default: the base weld, the root's first joint.
        #[arg(long, value_name = "JOINT")]
        reaction_joint: Option<String>,
        #[command(flatten)]
        load: LoadFlags,
        /// Exit with a failure status if any joint exceeds its URDF <limit effort> or
        /// <limit velocity>, or its actuator fails a verdict (motor peak or RMS torque, motor
        /// speed, torque-speed envelope, gearbox peak or RMS torque, gearbox input speed); the
        /// sizing report says which and by how much.
        #[arg(long)]
        check_limits: bool,
        /// Exit with a failure status if the run's reference failed part-way (the run itself
        /// goes to its end either way, and the report says from when it has no reference and
        /// why).
        #[arg(long)]
        check_reference: bool,
        /// No progress bar.
        #[arg(long, short)]
        quiet: bool,
        /// List every mesh that cannot be drawn (by default, one line counts them).
        #[arg(long, short)]
        verbose: bool,
    },
    /// Run a scenario over a grid of parameters in parallel, and write one row per run with its
    /// sizing report.
    ///
    /// The parameters a [[vary]] table takes: payload, time_scale, load_scale, link_mass,
    /// joint_origin, joint_offset, gear_ratio, motor.
    ///
    /// `sweep FILE --shard K/N` runs the K-th of N slices of the grid (for batch schedulers:
    /// Slurm job arrays, Kubernetes Indexed Jobs); `sweep merge PART.csv... --out FILE.csv` joins
    /// the parts into the whole sweep's results, as one unsharded run writes them.
    Sweep {
        /// A sweep file (TOML), e.g. robots/three_member_sweep.toml; or `merge` followed by the
        /// parts' CSV files.
        #[arg(required = true, num_args = 1.., value_name = "FILE")]
        files: Vec<PathBuf>,
        /// Run only the K-th of N deterministic, balanced slices of the grid (1 <= K <= N): the
        /// grid points whose index is K-1 modulo N. Default output: the sweep's CSV name with
        /// .part-K-of-N before .csv.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// The CSV file to write (default: the sweep file's `out`, relative to the sweep file,
        /// else SWEEP.csv in the working directory, where SWEEP is the sweep file's name). A JSON file with
        /// the same rows is written next to it, with the extension .json.
        #[arg(long, value_name = "FILE.csv")]
        out: Option<PathBuf>,
        /// Also write each run's MCAP log into DIR (run_0000.mcap, ...).
        #[arg(long, value_name = "DIR")]
        mcap_dir: Option<PathBuf>,
        /// Write the sweep's summary plots (SVG and PNG) into DIR.
        #[arg(long, value_name = "DIR")]
        plot: Option<PathBuf>,
        /// Number of worker threads (default, or 0: one per core; 1 runs serially).
        #[arg(long, short = 'j')]
        jobs: Option<usize>,
        /// Exit with a failure status if any run failed, exceeded a joint's URDF effort or
        /// velocity rating, or failed a verdict of a joint's actuator.
        #[arg(long)]
        check_limits: bool,
        /// No progress bar.
        #[arg(long, short)]
        quiet: bool,
        #[command(flatten)]
        load: LoadFlags,
    },
    /// Summarise a run file: channels, schemas, message counts, time range, scenario metadata.
    Inspect {
        /// An MCAP file written by `simulate`.
        file: PathBuf,
    },
    /// Make a run file whole that was never finished (a run killed, out of memory, a power
    /// cut): every message that can be read, in order, with the attachments and metadata, into
    /// a new indexed file.
    Recover {
        /// The unfinished MCAP file.
        file: PathBuf,
        /// The file to write (default: FILE with `.recovered.mcap` for `.mcap`); the layout
        /// beside FILE, if any, is copied beside it.
        #[arg(long, value_name = "FILE.mcap")]
        out: Option<PathBuf>,
    },
}

/// `kinetostat sweep merge`: its own command line, so that `sweep merge --help` describes it.
#[derive(Parser)]
#[command(
    name = "kinetostat sweep merge",
    about = "Join the parts of a sharded sweep (the CSV files that sweep --shard K/N wrote, each with its JSON beside it) into the whole sweep's results, as one unsharded run writes them"
)]
struct MergeCli {
    /// The parts' CSV files (the JSON file beside each, same name with .json, is what is read).
    #[arg(required = true, num_args = 1.., value_name = "PART.csv")]
    parts: Vec<PathBuf>,
    /// The merged CSV file to write (required); a JSON file with the same rows is written next
    /// to it, with the extension .json.
    #[arg(long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    /// Write the merged sweep's summary plots (SVG and PNG) into DIR.
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
    /// For running a sweep, refused here with a message that says so.
    #[arg(long, hide = true)]
    shard: Option<String>,
    /// For running a sweep, refused here.
    #[arg(long, hide = true)]
    mcap_dir: Option<PathBuf>,
    /// For running a sweep, refused here.
    #[arg(long, short = 'j', hide = true)]
    jobs: Option<usize>,
    /// Accepted for the sweep's sake; merging has no limits to check.
    #[arg(long, hide = true)]
    check_limits: bool,
    /// Accepted for the sweep's sake; merging shows no progress bar.
    #[arg(long, short, hide = true)]
    quiet: bool,
}

/// How a robot's URDF is loaded, and how its warnings are shown.
#[derive(clap::Args)]
struct LoadFlags {
    /// Refuse a moving link whose inertia no rigid body can have (a negative principal moment,
    /// one above the sum of the other two, or a tensor without mass). By default such a tensor
    /// is loaded as given, with a warning; links that never move are never refused.
    #[arg(long, conflicts_with = "repair_inertia")]
    strict_inertia: bool,
    /// Replace every inertia tensor no rigid body can have by the nearest physical one
    /// (Frobenius norm); the warning gives the change.
    #[arg(long)]
    repair_inertia: bool,
    /// Before --strict-inertia, this loaded such tensors as given; that is now the default.
    #[arg(long, hide = true)]
    allow_nonphysical_inertia: bool,
    /// Print one line counting the robot's load warnings instead of the warnings.
    #[arg(long, conflicts_with = "all_warnings")]
    quiet_warnings: bool,
    /// Print every load warning (by default, at most 10 and a count of the rest).
    #[arg(long)]
    all_warnings: bool,
}

impl LoadFlags {
    fn policy(&self) -> Option<InertiaPolicy> {
        if self.strict_inertia {
            Some(InertiaPolicy::Strict)
        } else if self.repair_inertia {
            Some(InertiaPolicy::Repair)
        } else if self.allow_nonphysical_inertia {
            Some(InertiaPolicy::Warn)
        } else {
            None
        }
    }

    /// Prints the model's load warnings as these flags ask.
    fn print(&self, model: &Model) {
        const SHOWN: usize = 10;
        let w = &model.warnings;
        if w.is_empty() {
            return;
        }
        let kinds = || {
            let mut counts: Vec<(&str, usize)> = Vec::new();
            for x in w {
                let k = warning_kind(x.kind);
                match counts.iter_mut().find(|(n, _)| *n == k) {
                    Some(c) => c.1 += 1,
                    None => counts.push((k, 1)),
                }
            }
            counts
                .iter()
                .map(|(k, n)| format!("{n} × {k}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        if self.quiet_warnings {
            eprintln!(
                "kinetostat: {}: {} load warning{} ({}); run without --quiet-warnings to see them",
                model.source,
                w.len(),
                if w.len() == 1 { "" } else { "s" },
                kinds()
            );
            return;
        }
        let shown = if self.all_warnings {
            w.len()
        } else {
            SHOWN.min(w.len())
        };
        for x in &w[..shown] {
            eprintln!("kinetostat: warning: {x}");
        }
        if shown < w.len() {
            eprintln!(
                "kinetostat: … and {} more load warnings ({} in all: {}); --all-warnings prints every one, --quiet-warnings only a count",
                w.len() - shown,
                w.len(),
                kinds()
            );
        }
    }
}

fn warning_kind(k: WarningKind) -> &'static str {
    match k {
        WarningKind::ImmobileInertia => "about links that never move",
        WarningKind::NonphysicalInertia => "impossible inertia loaded as given",
        WarningKind::RepairedInertia => "inertia repaired",
        WarningKind::MasslessInertia => "massless link with an inertia",
        WarningKind::IgnoredMimic => "mimic ignored",
        WarningKind::IgnoredTransmission => "transmission ignored",
        WarningKind::EmptyTexture => "empty texture ignored",
        WarningKind::SkippedElement => "elements skipped",
    }
}

mod output;
mod run;
use output::*;
use run::run;

/// The arguments with a negative number in scientific notation joined to the option before it
/// (`--dt -1e-3` becomes `--dt=-1e-3`): clap takes `-1e-3` for short options, though it reads
/// `-0.001` as a number, and the program's own check should say what is wrong with the value.
fn joined_negative_numbers(
    args: impl Iterator<Item = std::ffi::OsString>,
) -> Vec<std::ffi::OsString> {
    let mut out: Vec<std::ffi::OsString> = Vec::new();
    let mut args = args.into_iter();
    for a in args.by_ref() {
        // After a bare `--` everything is a value as it stands.
        if a == "--" {
            out.push(a);
            break;
        }
        let negative = a
            .to_str()
            .is_some_and(|s| s.starts_with('-') && s.parse::<f64>().is_ok());
        if let Some(prev) = out.last_mut()
            && negative
            && let Some(p) = prev.to_str()
            && p.starts_with("--")
            && p.len() > 2
            && !p.contains('=')
        {
            let joined = format!("{p}={}", a.to_string_lossy());
            *prev = joined.into();
            continue;
        }
        out.push(a);
    }
    out.extend(args);
    out
}

pub(crate) fn main() -> ExitCode {
    let args = joined_negative_numbers(std::env::args_os());
    let result =
        if args.get(1).is_some_and(|a| a == "sweep") && args.get(2).is_some_and(|a| a == "merge") {
            let m = MergeCli::parse_from(
                std::iter::once(std::ffi::OsString::from("kinetostat sweep merge"))
                    .chain(args[3..].iter().cloned()),
            );
            merge_sweep(&m.parts, m.out, m.plot, m.shard, m.mcap_dir, m.jobs)
        } else {
            run(Cli::parse_from(args))
        };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("kinetostat: error: {e}");
            ExitCode::FAILURE
        }
    }
}
