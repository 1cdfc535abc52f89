//! Bad scenario files must give a clear error — naming the file, the element at fault and what is
//! wrong — and never a panic. One file per case in `tests/bad-input/scenarios/` (with the small
//! URDF and CSV files some of them need), one table row per file, one test per row; and the
//! command line on a few of them.
//!
//! Most faults show when the file is read (`ScenarioFile::read`); a few only while running
//! (`run::simulate`): an expression that is not finite at some step, a motion that leaves the
//! joint limits under `limits = "error"`. The expected phrases are the messages of
//! `src/run/scenario_file.rs`, `src/drive/scenario.rs`, `src/drive/motion.rs`, `src/drive/table.rs`, `src/model/` and
//! `src/dynamics/sim.rs`, in the shapes `src/error.rs` gives them.

use crate::common::panic_text;
use kinetostat::output::report::RunReport;
use kinetostat::run;
use kinetostat::run::scenario_file::ScenarioFile;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Arc;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/bad-input/scenarios");
/// The same folder, relative to the manifest directory (the command line's working directory).
const REL_DIR: &str = "tests/bad-input/scenarios";

fn scenario_path(file: &str) -> PathBuf {
    Path::new(DIR).join(file)
}

/// Where the fault of a case shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Stage {
    /// `ScenarioFile::read` refuses the file.
    Read,
    /// The file reads; `run::simulate` returns the error.
    Run,
    /// The file reads and the run succeeds, with a warning in `RunReport::warnings`.
    Warn,
    /// Only through the command line, in a child process: input that aborts the process (a
    /// stack overflow is not a panic and cannot be caught), which would take the test binary
    /// down. The command must end with an exit code (success, or failure with a message), not be
    /// killed.
    CliOnly,
}

/// One bad scenario file.
struct Case {
    /// The scenario file, in `tests/bad-input/scenarios/`.
    file: &'static str,
    stage: Stage,
    /// The file the message must name: the scenario file itself, or the file it refers to where
    /// the fault is (a CSV table, a URDF). Unused for run-time cases (`run::simulate` does not
    /// know the scenario file).
    names: &'static str,
    /// Substrings the message must contain besides the file name.
    expected: &'static [&'static str],
}

/// The substrings of `expected` that `message` lacks.
fn missing<'a>(message: &str, expected: &[&'a str]) -> Vec<&'a str> {
    expected
        .iter()
        .copied()
        .filter(|e| !message.contains(e))
        .collect()
}

/// Reads the case's file, without a panic.
fn read(case: &Case) -> kinetostat::Result<ScenarioFile> {
    let path = scenario_path(case.file);
    catch_unwind(AssertUnwindSafe(|| ScenarioFile::read(&path))).unwrap_or_else(|p| {
        panic!(
            "{}: ScenarioFile::read panicked instead of returning an error: {}",
            case.file,
            panic_text(p.as_ref())
        )
    })
}

/// Runs a scenario file that has been read, without a panic.
fn run(case: &Case, f: ScenarioFile) -> kinetostat::Result<RunReport> {
    catch_unwind(AssertUnwindSafe(|| {
        run::simulate(Arc::new(f.model), f.scenario, &[])
    }))
    .unwrap_or_else(|p| {
        panic!(
            "{}: run::simulate panicked instead of returning an error: {}",
            case.file,
            panic_text(p.as_ref())
        )
    })
}

fn check_scenario(case: &Case) {
    let file = case.file;
    if case.stage == Stage::CliOnly {
        if let Some(p) = cli_crash(case) {
            panic!("{p}");
        }
        return;
    }
    let (what, text, mut want) = match case.stage {
        Stage::Read => {
            let err = match read(case) {
                Ok(f) => panic!(
                    "{file}: ScenarioFile::read accepted a bad scenario (robot {:?}, dt {}, duration {})",
                    f.model.name, f.scenario.dt, f.scenario.duration
                ),
                Err(e) => e,
            };
            ("error message", err.to_string(), vec![case.names])
        }
        Stage::Run | Stage::Warn => {
            let f = read(case).unwrap_or_else(|e| {
                panic!("{file}: should read (its fault shows while running), but: {e}")
            });
            match (case.stage, run(case, f)) {
                (Stage::Run, Ok(r)) => panic!(
                    "{file}: run::simulate ran a bad scenario to the end ({} steps, warnings {:?})",
                    r.steps, r.warnings
                ),
                (Stage::Run, Err(e)) => ("error message", e.to_string(), vec![]),
                (_, Ok(r)) => ("warnings", r.warnings.join("\n    "), vec![]),
                (_, Err(e)) => panic!("{file}: the run should succeed with a warning, but: {e}"),
            }
        }
        Stage::CliOnly => unreachable!("checked above"),
    };
    want.extend_from_slice(case.expected);
    let lacking = missing(&text, &want);
    assert!(
        lacking.is_empty(),
        "{file}: the {what}\n    {text}\nlacks {lacking:?}"
    );
}

/// `other[0]` if there is one, else `default`.
const fn first_or(default: &'static str, other: &[&'static str]) -> &'static str {
    match other {
        [first, ..] => first,
        [] => default,
    }
}

/// One table row per scenario file of `tests/bad-input/scenarios/`, and one test per row.
/// `names "x"` where the message must name another file than the scenario (the one at fault).
macro_rules! scenario_cases {
    ($($test:ident: $stage:ident $file:literal $(names $names:literal)?
        => [$($expected:expr),* $(,)?];)*) => {
        const CASES: &[Case] = &[$(Case {
            file: $file,
            stage: Stage::$stage,
            names: first_or($file, &[$($names)?]),
            expected: &[$($expected),*],
        }),*];
        $(
            #[test]
            fn $test() {
                let case = CASES.iter().find(|c| c.file == $file).expect("in the table");
                check_scenario(case);
            }
        )*
    };
}

scenario_cases! {
    toml_syntax_error: Read "toml_syntax_error.toml" =>
        ["not a valid scenario file", "line 5"];
    unknown_top_level_key: Read "unknown_top_level_key.toml" =>
        ["not a valid scenario file", "unknown field", "durration", "line 5"];
    missing_dt: Read "missing_dt.toml" => ["not a valid scenario file", "missing field", "dt"];
    dt_zero: Read "dt_zero.toml" =>
        ["dt", "the time step must be a positive number of seconds, got 0"];
    dt_negative: Read "dt_negative.toml" =>
        ["dt", "the time step must be a positive number of seconds, got -0.001"];
    dt_longer_than_duration: Read "dt_longer_than_duration.toml" =>
        ["dt", "the time step 1 s is longer than the duration 0.5 s"];
    too_many_steps: Read "too_many_steps.toml" =>
        ["duration / dt", "1.000e18 steps exceed the limit of 1e8 steps of one run"];
    duration_not_whole_steps: Read "duration_not_whole_steps.toml" =>
        ["duration", "0.0105 s is not a whole number of steps of 0.001 s"];
    unknown_joint: Read "unknown_joint.toml" =>
        ["[joints.joint_x]", "unknown joint \"joint_x\"", "joint_a", "joint_b"];
    fixed_joint_driven: Read "fixed_joint_driven.toml" =>
        ["[joints.weld]", "is a fixed joint: it cannot be driven"];
    two_drives: Read "two_drives.toml" =>
        ["[joints.joint_a]", "needs exactly one of motion, table, effort, motor_torque, passive = true (got 2)"];
    expression_does_not_parse: Read "expression_does_not_parse.toml" =>
        ["\"sin(\"", "[joints.joint_a] motion", "does not parse"];
    expression_unknown_variable: Read "expression_unknown_variable.toml" =>
        ["\"2*x\"", "[joints.joint_a] motion", "names unknown variable \"x\"",
         "the only variable is t"];
    expression_not_finite_at_run_time: Run "expression_not_finite_at_run_time.toml" =>
        ["expression_not_finite_at_run_time.toml: [joints.joint_a]", "\"1/(t-0.25)\"",
         "at t = 0.25 s", "is inf, which is not finite"];
    ambiguous_unary_minus_power: Read "ambiguous_unary_minus_power.toml" =>
        ["\"-t^2\"", "[joints.joint_a] motion", "is ambiguous", "-(t^...)"];
    unknown_load_link: Read "unknown_load_link.toml" =>
        ["[[loads]] #1", "unknown link \"gripper_x\"", "gripper_d"];
    load_axes_unknown: Read "load_axes_unknown.toml" =>
        ["[[loads]] #1", "axes = \"base\" is not one of \"world\", \"link\""];
    gravity_nan: Read "gravity_nan.toml" => ["gravity", "has a non-finite component"];
    table_missing: Read "table_missing.toml" names "no_such_table.csv" =>
        ["[joints.joint_a] table = \"no_such_table.csv\"", "cannot read",
         "scenarios/no_such_table.csv", "relative to the file"];
    table_unsorted_times: Read "table_unsorted_times.toml" names "unsorted_times.csv" =>
        ["line 6", "time 0.02 s is earlier than time 0.03 s on line 5",
         "times must be strictly increasing"];
    table_duplicate_time: Read "table_duplicate_time.toml" names "duplicate_time.csv" =>
        ["line 6", "duplicate time 0.01 s (also on line 5)", "times must be strictly increasing"];
    table_does_not_cover_run: Read "table_does_not_cover_run.toml" =>
        ["[joints.joint_a]", "short_table.csv", "covers 0 s to 0.005 s",
         "not the whole run (0 to 0.01 s)"];
    mimic_joint_driven: Read "mimic_joint_driven.toml" =>
        ["[joints.j2]", "mimics joint \"j1\"", "drive the leader instead"];
    limits_error: Run "limits_error.toml" =>
        ["joint \"joint_a\"", "leaves its limits [-3.14159, 3.14159]", "at t = 0.8125 s",
         "q = 3.25"];
    limits_warn: Warn "limits_warn.toml" =>
        ["joint \"joint_a\"", "leaves its limits [-3.14159, 3.14159]", "from t = 0.8125 s"];
    effort_on_massless_subtree: Read "effort_on_massless_subtree.toml" =>
        ["joint \"j2\"", "effort-driven joint must move some mass", "link \"tip\"",
         "massless"];
    robot_missing: Read "robot_missing.toml" names "no_such_robot.urdf" =>
        ["robot = \"no_such_robot.urdf\"", "cannot read",
         "scenarios/no_such_robot.urdf", "relative to the file", "No such file"];
    expression_overflows_the_stack: CliOnly "expression_overflows_the_stack.toml" => [];
    log_compression_unknown: Read "log_compression_unknown.toml" =>
        ["[log] compression", "\"gzip\" is not one of \"zstd\", \"lz4\", \"none\""];
    log_display_hz_zero: Read "log_display_hz_zero.toml" =>
        ["[log] display_hz", "must be a positive number of Hz, got 0"];
}

fn files_on_disk() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(DIR)
        .expect("tests/bad-input/scenarios/ is readable")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Every scenario file in the folder has a row in the table, and every row a file; every other
/// file in the folder (a table, a robot) is used by one of the scenarios.
#[test]
fn table_covers_every_scenario_file() {
    let on_disk = files_on_disk();
    let scenarios: Vec<&String> = on_disk.iter().filter(|n| n.ends_with(".toml")).collect();
    let mut in_table: Vec<&str> = CASES.iter().map(|c| c.file).collect();
    in_table.sort();
    assert_eq!(scenarios, in_table, "scenario files on disk vs. table rows");
    let texts: Vec<String> = CASES
        .iter()
        .map(|c| std::fs::read_to_string(scenario_path(c.file)).unwrap())
        .collect();
    for other in on_disk.iter().filter(|n| !n.ends_with(".toml")) {
        assert!(
            texts.iter().any(|t| t.contains(&format!("\"{other}\""))),
            "{other} is in tests/bad-input/scenarios/ but no scenario there uses it"
        );
    }
}

/// Each file says at its top what is wrong with it (or, for a helper file, what it is for).
#[test]
fn every_scenario_file_starts_with_a_comment() {
    for name in files_on_disk() {
        let text = std::fs::read_to_string(scenario_path(&name)).unwrap();
        let opening = if name.ends_with(".urdf") { "<!--" } else { "#" };
        assert!(
            text.starts_with(opening),
            "{name} does not start with a comment ({opening}) saying what is wrong"
        );
    }
}

/// The helper files are valid by themselves, so the cases that use them fail for their own
/// fault only.
#[test]
fn helper_files_are_valid() {
    for robot in ["mimic.urdf", "massless_tip.urdf"] {
        kinetostat::model::Model::from_urdf_file(scenario_path(robot))
            .unwrap_or_else(|e| panic!("{robot} should load: {e}"));
    }
    kinetostat::drive::table::TableLaw::from_csv_file(&scenario_path("short_table.csv"), None)
        .unwrap_or_else(|e| panic!("short_table.csv should load: {e}"));
}

// ---------------------------------------------------------------------------------------------
// The command line.

fn kinetostat(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kinetostat"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the kinetostat binary runs")
}

/// The arguments `simulate --scenario tests/bad-input/scenarios/<file> --no-log`.
fn simulate_args(case: &Case) -> Vec<String> {
    let rel = format!("{REL_DIR}/{}", case.file);
    ["simulate", "--scenario", &rel, "--no-log"]
        .map(String::from)
        .to_vec()
}

/// `kinetostat simulate --scenario <file> --no-log` for the case: exits non-zero, without a
/// panic, with the library's message on stderr. Returns what is wrong, if anything.
fn cli_problem(case: &Case) -> Option<String> {
    let args = simulate_args(case);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = kinetostat(&args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let mut want = vec!["error"];
    // A file that fails to read names the file at fault; a run that fails names its
    // scenario file too.
    if matches!(case.stage, Stage::Read | Stage::Run) {
        want.push(case.names);
    }
    want.extend_from_slice(case.expected);
    let mut problems = Vec::new();
    if out.status.success() {
        problems.push("exited with success".to_string());
    }
    if out.status.code().is_none() {
        problems.push(format!("was killed ({})", out.status));
    }
    if stderr.contains("panicked") {
        problems.push("stderr contains \"panicked\"".to_string());
    }
    let lacking = missing(&stderr, &want);
    if !lacking.is_empty() {
        problems.push(format!("stderr lacks {lacking:?}"));
    }
    (!problems.is_empty()).then(|| {
        format!(
            "kinetostat {}: {}; status {}, stderr:\n{}",
            args.join(" "),
            problems.join(", "),
            out.status,
            stderr.trim_end()
        )
    })
}

/// For input that must not crash the command: it ends with an exit code, without a panic or a
/// stack overflow, and with a message naming the file if it fails. Returns what is wrong.
fn cli_crash(case: &Case) -> Option<String> {
    let args = simulate_args(case);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = kinetostat(&args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let mut problems = Vec::new();
    if out.status.code().is_none() {
        problems.push(format!("was killed ({})", out.status));
    }
    for bad in ["panicked", "overflowed its stack"] {
        if stderr.contains(bad) {
            problems.push(format!("stderr contains {bad:?}"));
        }
    }
    if !out.status.success() && (!stderr.contains("error") || !stderr.contains(case.file)) {
        problems.push("failed without an error message naming the file".to_string());
    }
    (!problems.is_empty()).then(|| {
        format!(
            "kinetostat {}: {}; status {}, stderr:\n{}",
            args.join(" "),
            problems.join(", "),
            out.status,
            stderr.trim_end()
        )
    })
}

#[test]
fn cli_simulate_bad_scenario_files() {
    let files = [
        "toml_syntax_error.toml",
        "unknown_top_level_key.toml",
        "dt_zero.toml",
        "unknown_joint.toml",
        "expression_does_not_parse.toml",
        "table_unsorted_times.toml",
        "robot_missing.toml",
        "table_missing.toml",
        "expression_not_finite_at_run_time.toml",
        "limits_error.toml",
    ];
    let problems: Vec<String> = files
        .iter()
        .map(|f| CASES.iter().find(|c| c.file == *f).expect("in the table"))
        .filter_map(cli_problem)
        .collect();
    assert!(problems.is_empty(), "\n{}", problems.join("\n\n"));
}

/// `limits = "warn"`: the run succeeds, and the warning reaches stderr.
#[test]
fn cli_simulate_limits_warn_succeeds_with_a_warning() {
    let rel = format!("{REL_DIR}/limits_warn.toml");
    let out = kinetostat(&["simulate", "--scenario", &rel, "--no-log"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() && !stderr.contains("panicked"),
        "status {}, stderr:\n{stderr}",
        out.status
    );
    let lacking = missing(
        &stderr,
        &["warning", "joint \"joint_a\"", "leaves its limits"],
    );
    assert!(lacking.is_empty(), "stderr\n{stderr}\nlacks {lacking:?}");
}
