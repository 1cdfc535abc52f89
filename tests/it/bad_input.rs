//! Bad input must give a clear error — naming the file, the element at fault and what is wrong —
//! and never a panic: the URDF loader (one file per case in `tests/bad-input/`), the motion-law
//! parser and the command line.
//!
//! The expected phrases are the messages of `src/model/`, `src/drive/motion.rs`, `src/drive/scenario.rs`
//! and `src/output/report.rs`, in the shapes `src/error.rs` gives them: they are the crate's contract.

use crate::common::panic_text;
use kinetostat::drive::motion::TimeFunction;
use kinetostat::model::{InertiaPolicy, LoadOptions, Model};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/bad-input");

fn bad_input(file: &str) -> PathBuf {
    Path::new(DIR).join(file)
}

/// The substrings of `expected` that `message` lacks.
fn missing<'a>(message: &str, expected: &[&'a str]) -> Vec<&'a str> {
    expected
        .iter()
        .copied()
        .filter(|e| !message.contains(e))
        .collect()
}

/// Loads `file` from `tests/bad-input/`; it must be refused, without a panic, with a message that
/// contains the file's name and every one of `expected`. The files are loaded with
/// `--strict-inertia`'s options, which refuse impossible inertia tensors on moving links (by
/// default they load with a warning: `tests/it/urdf_tolerance.rs`) and change nothing else.
fn check_urdf(file: &str, expected: &[&str]) {
    let path = bad_input(file);
    let strict = LoadOptions {
        inertia: InertiaPolicy::Strict,
    };
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        Model::from_urdf_file_with(&path, &strict)
    }));
    let result = match outcome {
        Ok(r) => r,
        Err(p) => panic!(
            "{file}: Model::from_urdf_file panicked instead of returning an error: {}",
            panic_text(p.as_ref())
        ),
    };
    let err = match result {
        Ok(m) => panic!(
            "{file}: accepted a bad URDF (robot {:?}, {} links, {} joints)",
            m.name,
            m.links.len(),
            m.joints.len()
        ),
        Err(e) => e,
    };
    let message = err.to_string();
    let mut want = vec![file];
    want.extend_from_slice(expected);
    let lacking = missing(&message, &want);
    assert!(
        lacking.is_empty(),
        "{file}: the error message\n    {message}\nlacks {lacking:?}"
    );
}

/// One table row per file of `tests/bad-input/`, and one test per row.
macro_rules! urdf_cases {
    ($($test:ident: $file:literal => [$($expected:expr),* $(,)?];)*) => {
        /// (file, expected substrings besides the file name)
        const URDF_CASES: &[(&str, &[&str])] = &[$(($file, &[$($expected),*])),*];
        $(
            #[test]
            fn $test() {
                check_urdf($file, &[$($expected),*]);
            }
        )*
    };
}

urdf_cases! {
    malformed_xml: "malformed_xml.urdf" => ["malformed URDF", "link"];
    unknown_child_link: "unknown_child_link.urdf" =>
        ["joint \"j2\"", "names an unknown child link \"nosuch\""];
    unknown_parent_link: "unknown_parent_link.urdf" =>
        ["joint \"j2\"", "names an unknown parent link \"nosuch\""];
    two_parents: "two_parents.urdf" =>
        ["link \"l2\"", "has two parents", "joint \"j2\"", "joint \"j3\""];
    kinematic_loop: "kinematic_loop.urdf" =>
        ["robot", "kinematic loop", "\"l2\"", "\"l3\"", "not reachable from the root \"base\""];
    kinematic_loop_no_root: "kinematic_loop_no_root.urdf" =>
        ["robot", "kinematic loop", "no root"];
    floating_joint: "floating_joint.urdf" =>
        ["joint \"j2\"", "joint type \"floating\" is not supported"];
    planar_joint: "planar_joint.urdf" =>
        ["joint \"j2\"", "joint type \"planar\" is not supported"];
    negative_mass: "negative_mass.urdf" => ["link \"l1\"", "mass -1 kg is negative"];
    nan_mass: "nan_mass.urdf" => ["link \"l1\"", "mass", "is not finite"];
    inertia_triangle_inequality: "inertia_triangle_inequality.urdf" =>
        ["link \"l1\"", "<inertia> violates the triangle inequality"];
    inertia_not_positive_definite: "inertia_not_positive_definite.urdf" =>
        ["link \"l1\"", "<inertia> is not positive semi-definite"];
    zero_axis: "zero_axis.urdf" => ["joint \"j1\"", "<axis xyz> (0, 0, 0) is zero"];
    two_roots: "two_roots.urdf" =>
        ["robot", "has 2 root links", "\"base\"", "\"orphan\"", "one root"];
    link_defined_twice: "link_defined_twice.urdf" => ["link \"l1\"", "is defined twice"];
    zero_mass_nonzero_inertia: "zero_mass_nonzero_inertia.urdf" =>
        ["link \"l1\"", "has zero mass but a non-zero inertia tensor"];
    limit_without_velocity: "limit_without_velocity.urdf" =>
        ["joint \"j1\" (line 4)", "<limit> at line 8 has no velocity attribute"];
    geometry_two_shapes: "geometry_two_shapes.urdf" =>
        ["link \"l1\" (line 10)", "<geometry> at line 15 has 2 shapes"];
    calibration_not_a_number: "calibration_not_a_number.urdf" =>
        ["joint \"j1\" (line 4)", "<calibration rising=\"abc\"> at line 8", "must be one number"];
}

/// Every file in `tests/bad-input/` has a row in the table, and every row a file.
#[test]
fn table_covers_every_bad_input_file() {
    let mut on_disk: Vec<String> = std::fs::read_dir(DIR)
        .expect("tests/bad-input/ is readable")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".urdf"))
        .collect();
    on_disk.sort();
    let mut in_table: Vec<String> = URDF_CASES.iter().map(|(f, _)| f.to_string()).collect();
    in_table.sort();
    assert_eq!(on_disk, in_table);
}

/// Each bad file says at its top what is wrong with it.
#[test]
fn every_bad_input_file_starts_with_a_comment() {
    for (file, _) in URDF_CASES {
        let text = std::fs::read_to_string(bad_input(file)).unwrap();
        assert!(
            text.trim_start().starts_with("<!-- BAD INPUT:"),
            "{file} does not start with a comment saying what is wrong"
        );
    }
}

/// The same robot as the bad files, without their fault: the cases fail for their fault only.
#[test]
fn the_bad_files_template_is_valid() {
    let text = r#"<robot name="bad">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
</robot>"#;
    let m = Model::from_urdf_str(text, "template").unwrap();
    assert_eq!((m.links.len(), m.joints.len()), (3, 2));
}

#[test]
fn missing_file_names_the_path_and_says_it_cannot_be_read() {
    let path = bad_input("does_not_exist.urdf");
    let err = Model::from_urdf_file(&path).expect_err("a missing file must be an error");
    let message = err.to_string();
    let p = path.display().to_string();
    let lacking = missing(&message, &[&p, "cannot read the file"]);
    assert!(
        lacking.is_empty(),
        "the error message\n    {message}\nlacks {lacking:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// Motion laws.

/// `TimeFunction::parse(text, context)` must return Err (no panic) with a message naming the
/// expression, its context and every one of `expected`.
fn check_law(text: &str, context: &str, expected: &[&str]) {
    let outcome = catch_unwind(|| TimeFunction::parse(text, context));
    let result = outcome.unwrap_or_else(|p| {
        panic!(
            "TimeFunction::parse({text:?}) panicked: {}",
            panic_text(p.as_ref())
        )
    });
    let err = match result {
        Ok(f) => panic!(
            "TimeFunction::parse({text:?}) accepted it (as {:?})",
            f.text()
        ),
        Err(e) => e,
    };
    let message = err.to_string();
    let quoted = format!("{text:?}");
    let mut want = vec![quoted.as_str(), context];
    want.extend_from_slice(expected);
    let lacking = missing(&message, &want);
    assert!(
        lacking.is_empty(),
        "{text:?}: the error message\n    {message}\nlacks {lacking:?}"
    );
}

#[test]
fn law_with_unknown_variable() {
    check_law(
        "2*x",
        "motion law of j1",
        &["names unknown variable \"x\"", "the only variable is t"],
    );
}

#[test]
fn law_that_does_not_parse() {
    check_law("sin(", "motion law of j1", &["does not parse"]);
}

#[test]
fn law_with_ambiguous_unary_minus_before_power() {
    check_law("-t^2", "motion law of j1", &["is ambiguous", "-(t^...)"]);
}

#[test]
fn law_that_is_not_finite_where_evaluated() {
    let text = "1/(t-0)";
    let f = TimeFunction::parse(text, "motion law of j1").expect("1/(t-0) parses");
    let outcome = catch_unwind(AssertUnwindSafe(|| f.value(0.0)));
    let result = outcome.unwrap_or_else(|p| {
        panic!(
            "TimeFunction::value(0.0) of {text:?} panicked: {}",
            panic_text(p.as_ref())
        )
    });
    let err = result.expect_err("1/(t-0) at t = 0 is not finite and must be an error");
    let message = err.to_string();
    let lacking = missing(&message, &["\"1/(t-0)\"", "at t = 0 s", "is not finite"]);
    assert!(
        lacking.is_empty(),
        "the error message\n    {message}\nlacks {lacking:?}"
    );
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

/// `kinetostat <args>` must exit non-zero, without a panic, with stderr containing every one of
/// `expected`. Returns a description of what is wrong, if anything.
fn cli_problem(args: &[&str], expected: &[&str]) -> Option<String> {
    let out = kinetostat(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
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
    let lacking = missing(&stderr, expected);
    if !lacking.is_empty() {
        problems.push(format!("stderr lacks {lacking:?}"));
    }
    if problems.is_empty() {
        None
    } else {
        Some(format!(
            "kinetostat {}: {}; status {}, stderr:\n{}",
            args.join(" "),
            problems.join(", "),
            out.status,
            stderr.trim_end()
        ))
    }
}

fn check_cli(args: &[&str], expected: &[&str]) {
    if let Some(p) = cli_problem(args, expected) {
        panic!("{p}");
    }
}

/// `kinetostat simulate tests/bad-input/<file> --strict-inertia` for every bad file: the
/// library's message on stderr, a failure exit status, no panic (the flag as in `check_urdf`).
#[test]
fn cli_simulate_bad_urdf_files() {
    let problems: Vec<String> = URDF_CASES
        .iter()
        .filter_map(|(file, expected)| {
            let rel = format!("tests/bad-input/{file}");
            let mut want = vec![rel.as_str(), "error"];
            want.extend_from_slice(expected);
            cli_problem(&["simulate", &rel, "--strict-inertia", "--no-log"], &want)
        })
        .collect();
    assert!(problems.is_empty(), "\n{}", problems.join("\n\n"));
}

#[test]
fn cli_simulate_missing_file() {
    check_cli(
        &["simulate", "/nonexistent.urdf"],
        &["/nonexistent.urdf", "cannot read the file"],
    );
}

#[test]
fn cli_dt_zero() {
    check_cli(&["simulate", "--dt", "0"], &["dt", "time step"]);
}

/// As a user types it: `--dt -1`.
#[test]
fn cli_dt_negative() {
    check_cli(&["simulate", "--dt", "-1"], &["dt", "time step"]);
}

/// With the value attached: `--dt=-1`.
#[test]
fn cli_dt_negative_attached() {
    check_cli(&["simulate", "--dt=-1"], &["dt", "time step"]);
}

#[test]
fn cli_dt_nan() {
    check_cli(&["simulate", "--dt", "nan"], &["dt", "time step"]);
}

#[test]
fn cli_at_outside_the_run() {
    check_cli(
        &["simulate", "--at", "7"],
        &["--at", "7", "outside the run"],
    );
}
