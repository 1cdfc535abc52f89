//! The command line's `--help` texts checked against what they describe (a check that the docs
//! match the program, not a physics result): every subcommand's help lists exactly the long
//! options it takes, the sweep's help names exactly the parameters the sweep code accepts,
//! `sweep merge --help` is merge's own, and `--out` creates a missing folder.

use crate::common::cli::{TempDir, kinetostat, repo, text};
use std::collections::BTreeSet;

/// The help of `args` (e.g. `["sweep", "--help"]`), which must succeed.
fn help(args: &[&str]) -> String {
    let o = kinetostat(&repo(""), args);
    assert!(o.status.success(), "{args:?}: {}", text(&o.stderr));
    text(&o.stdout)
}

/// The long options an option list of a help text shows (`  -q, --quiet`, `      --dt <DT>`).
fn long_options(help: &str) -> BTreeSet<String> {
    help.lines()
        .map(str::trim_start)
        .filter(|l| l.starts_with('-'))
        .filter_map(|l| {
            l.split([' ', ',', '='])
                .find(|w| w.starts_with("--"))
                .map(str::to_string)
        })
        .collect()
}

fn set(names: &[&str]) -> BTreeSet<String> {
    names.iter().map(|s| s.to_string()).collect()
}

#[test]
fn every_help_lists_exactly_the_options_its_command_takes() {
    // The options each command takes, as the reference documents them (hidden ones aside).
    let load = [
        "--strict-inertia",
        "--repair-inertia",
        "--all-warnings",
        "--quiet-warnings",
    ];
    let mut simulate = vec![
        "--scenario",
        "--dt",
        "--duration",
        "--at",
        "--json",
        "--out",
        "--log-hz",
        "--display-hz",
        "--compression",
        "--no-log",
        "--plot",
        "--package-path",
        "--no-meshes",
        "--reaction-joint",
        "--check-limits",
        "--check-reference",
        "--quiet",
        "--verbose",
        "--help",
    ];
    simulate.extend(load);
    let mut sweep = vec![
        "--shard",
        "--out",
        "--mcap-dir",
        "--plot",
        "--jobs",
        "--check-limits",
        "--quiet",
        "--help",
    ];
    sweep.extend(load);
    for (args, want) in [
        (vec!["simulate", "--help"], set(&simulate)),
        (vec!["sweep", "--help"], set(&sweep)),
        (
            vec!["sweep", "merge", "--help"],
            set(&["--out", "--plot", "--help"]),
        ),
        (vec!["inspect", "--help"], set(&["--help"])),
    ] {
        let got = long_options(&help(&args));
        // Both ways: an option without help, or help of an option that is gone, fails.
        assert_eq!(got, want, "{args:?}");
    }
}

#[test]
fn the_sweep_help_names_the_parameters_the_sweep_accepts() {
    let h = help(&["sweep", "--help"])
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    let key = "The parameters a [[vary]] table takes: ";
    let k = h.find(key).expect("the sweep's help lists its parameters") + key.len();
    let listed: Vec<&str> = h[k..h[k..].find('.').unwrap() + k].split(", ").collect();
    assert_eq!(listed, kinetostat::sweep::PARAMETERS, "{h}");
    // And the code accepts exactly those: each listed name is read as a parameter (its own
    // settings missing is another error), and another name is refused with this very list.
    let dir = TempDir::new("cli-help-parameters");
    let scenario = repo("robots/pendulum.toml");
    let refused = |name: &str| {
        let f = dir.path().join(format!("{name}.toml"));
        std::fs::write(
            &f,
            format!(
                "scenario = {:?}\n[[vary]]\nparameter = \"{name}\"\nvalues = [1.0]\n",
                scenario.display().to_string()
            ),
        )
        .unwrap();
        match kinetostat::sweep::SweepFile::read(&f) {
            Ok(_) => None,
            Err(e) => Some(e.to_string()).filter(|e| e.contains("is not one of")),
        }
    };
    for p in kinetostat::sweep::PARAMETERS {
        assert_eq!(refused(p), None, "{p}");
    }
    let e = refused("no_such_parameter").expect("an unknown parameter is refused");
    let quoted: Vec<String> = listed.iter().map(|p| format!("\"{p}\"")).collect();
    assert!(
        e.ends_with(&format!("is not one of {}", quoted.join(", "))),
        "{e}"
    );
}

#[test]
fn merge_help_is_merges_and_the_texts_say_what_the_code_does() {
    let m = help(&["sweep", "merge", "--help"]);
    assert!(m.contains("Usage: kinetostat sweep merge"), "{m}");
    // Its options are merge's: the sweep's --shard and --mcap-dir are not among them (the
    // description may name `sweep --shard`, which wrote the parts).
    let options: Vec<&str> = m
        .lines()
        .map(str::trim_start)
        .filter(|l| l.starts_with("--"))
        .collect();
    assert!(
        !options
            .iter()
            .any(|l| l.starts_with("--shard") || l.starts_with("--mcap-dir")),
        "{m}"
    );
    let s = help(&["simulate", "--help"])
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    // --at: the scenario's report_times, else the end; the built-in case's 0.5 s.
    assert!(s.contains("report_times") && s.contains("0.5 s"), "{s}");
    // --check-limits fails on an actuator's verdicts too (Sizing::exceeded lists them).
    assert!(s.contains("actuator fails a verdict"), "{s}");
}

#[test]
fn out_creates_a_missing_folder() {
    let dir = TempDir::new("cli-help-out");
    let o = kinetostat(
        dir.path(),
        &[
            "simulate",
            "--duration",
            "0.01",
            "--quiet",
            "--out",
            "some/new/dir/x.mcap",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(dir.path().join("some/new/dir/x.mcap").is_file());
    let sweep = dir.path().join("s.toml");
    std::fs::write(
        &sweep,
        format!(
            "scenario = {:?}\n[[vary]]\nparameter = \"time_scale\"\nvalues = [1.0]\n",
            repo("robots/pendulum.toml").display().to_string()
        ),
    )
    .unwrap();
    let o = kinetostat(
        dir.path(),
        &[
            "sweep",
            "s.toml",
            "--quiet",
            "-j",
            "1",
            "--out",
            "new/dir/x.csv",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(dir.path().join("new/dir/x.csv").is_file());
    assert!(dir.path().join("new/dir/x.json").is_file());
}
