//! Reruns are byte-identical (issue 23, point 5): the same inputs, run twice by the command
//! line, give the same bytes in every output: the report's JSON on stdout, the run file, its
//! layout, a sweep's CSV and JSON. Runs with free joints (rapier's dynamics, the RK4 reference)
//! and with loops that move freely are among them. No output carries a wall-clock stamp.

use crate::common::cli::{TempDir, kinetostat, repo, text};

/// Runs `args` in `dir` twice, each time reading `files` (relative to `dir`) back, and asserts
/// that stdout and every file are the same bytes.
fn twice(dir: &std::path::Path, args: &[&str], files: &[&str]) {
    let mut outputs: Vec<Vec<Vec<u8>>> = Vec::new();
    for _ in 0..2 {
        for f in files {
            let _ = std::fs::remove_file(dir.join(f));
        }
        let out = kinetostat(dir, args);
        assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
        let mut got = vec![out.stdout];
        for f in files {
            got.push(std::fs::read(dir.join(f)).unwrap_or_else(|e| panic!("{args:?}: {f}: {e}")));
        }
        outputs.push(got);
    }
    for (i, (a, b)) in outputs[0].iter().zip(&outputs[1]).enumerate() {
        let what = if i == 0 { "stdout" } else { files[i - 1] };
        assert!(!a.is_empty(), "{args:?}: {what} is empty");
        if a != b {
            let at = a.iter().zip(b).position(|(x, y)| x != y);
            panic!(
                "{args:?}: {what} differs between two runs ({} vs {} bytes, first at {at:?})",
                a.len(),
                b.len()
            );
        }
    }
}

#[test]
fn reruns_give_the_same_bytes() {
    let dir = TempDir::new("reruns");
    let d = dir.path();
    let scenario = |f: &str| repo(&format!("robots/{f}")).to_str().unwrap().to_string();
    let (ur5, swing, sweep) = (
        scenario("ur5_hybrid.toml"),
        scenario("four_bar_swing.toml"),
        scenario("three_member_sweep.toml"),
    );
    twice(
        d,
        &["simulate", "--json", "--out", "seed.mcap", "--quiet"],
        &["seed.mcap", "seed.layout.json"],
    );
    twice(
        d,
        &[
            "simulate",
            "--scenario",
            &ur5,
            "--duration",
            "0.2",
            "--json",
            "--out",
            "ur5.mcap",
            "--no-meshes",
            "--quiet",
        ],
        &["ur5.mcap", "ur5.layout.json"],
    );
    twice(
        d,
        &[
            "simulate",
            "--scenario",
            &swing,
            "--duration",
            "0.05",
            "--json",
            "--out",
            "swing.mcap",
            "--quiet",
        ],
        &["swing.mcap", "swing.layout.json"],
    );
    twice(
        d,
        &["sweep", &sweep, "--out", "sweep.csv"],
        &["sweep.csv", "sweep.json"],
    );
}
