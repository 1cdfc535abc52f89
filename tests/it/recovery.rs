//! Run files of killed runs (issue 23, point 1): a child process logs the seed arm for a random
//! number of instants, waits until its writer thread has handed every message of them to the
//! file (`RunLog::sync`, which says how many), and is killed with SIGKILL while the file is
//! open: its last chunk unfinished, the compressor holding what it has not emitted yet.
//! `recover` must give back every message of the chunks finished before the kill and of the
//! cut chunk as far as its compression allows, byte for byte the messages of the same run left
//! to finish (runs are deterministic), and never more than was handed over.

use crate::common::cli::{TempDir, kinetostat, repo, text};
use kinetostat::dynamics::sim::Simulation;
use kinetostat::output::log::{self, Compression, LogSetup, RunLog};
use kinetostat::run::scenario_file::ScenarioFile;
use std::io::BufRead;
use std::path::Path;
use std::sync::Arc;

/// The seed arm's run logged at every millisecond for `seconds`, with `compression`, into
/// `path`: every step when `steps` is `None` (then the file is finished), else the first
/// `steps` steps and then the number of messages handed to the file, with the file left open.
fn seed_log(path: &Path, compression: Compression, seconds: f64, steps: Option<usize>) -> u64 {
    let f = ScenarioFile::read(&repo("robots/three_member.toml")).expect("the seed scenario");
    let model = Arc::new(f.model);
    let mut scenario = f.scenario;
    scenario.duration = seconds;
    let mut sim = Simulation::new(model.clone(), scenario).expect("the seed simulation");
    let dt = sim.scenario().dt;
    let stride = log::stride_for(dt, 1000.0);
    let setup = LogSetup {
        path,
        model: &model,
        scenario: sim.scenario(),
        stride,
        display_stride: log::display_stride_for(stride, dt, log::DEFAULT_DISPLAY_HZ),
        compression,
        analytic: false,
        motion: false,
        package_paths: &[],
        meshes: false,
        layout: false,
        reaction_joint: None,
    };
    let mut run_log = RunLog::create(&setup, false).expect("the run file");
    let n = sim.scenario().num_steps();
    let upto = steps.unwrap_or(n + 1).min(n + 1);
    for k in 0..upto {
        let r = sim.advance().expect("a seed step");
        run_log
            .log(r, None, None, None, k == n)
            .expect("a logged step");
    }
    match steps {
        None => run_log.finish().expect("the finished file").0,
        Some(_) => {
            let handed = run_log.sync().expect("the writer's count");
            std::mem::forget(run_log);
            handed
        }
    }
}

/// The child's side (run only by `a_killed_run_is_recovered`, as its own process): logs the
/// steps the environment names, prints how many messages the writer handed over, and waits to
/// be killed.
#[test]
#[ignore = "the child process of a_killed_run_is_recovered"]
fn killed_run_child() {
    let (Ok(path), Ok(comp), Ok(steps)) = (
        std::env::var("KINETOSTAT_KILL_PATH"),
        std::env::var("KINETOSTAT_KILL_COMPRESSION"),
        std::env::var("KINETOSTAT_KILL_STEPS"),
    ) else {
        return;
    };
    let comp = Compression::parse(&comp).expect("a compression");
    let steps: usize = steps.parse().expect("a step count");
    let handed = seed_log(Path::new(&path), comp, SECONDS, Some(steps));
    println!("\nhanded {handed}");
    std::io::Write::flush(&mut std::io::stdout()).expect("stdout");
    std::thread::sleep(std::time::Duration::from_secs(120));
}

/// The run's length: 3 s of the seed arm at dt = 1e-4 s, logged at 1 kHz (16 messages an
/// instant): about 48,000 messages in chunks of at most 0.5 s (`CHUNK_SPAN`) or 1 MiB.
const SECONDS: f64 = 3.0;

/// Every message of a run file in file order: (channel topic, log time, data).
fn messages(bytes: &[u8]) -> Vec<(String, u64, Vec<u8>)> {
    mcap::MessageStream::new(bytes)
        .expect("a readable file")
        .map(|m| {
            let m = m.expect("a message");
            (m.channel.topic.clone(), m.log_time, m.data.into_owned())
        })
        .collect()
}

/// Where each chunk of a finished file starts, in messages from the file's first.
fn chunk_starts(bytes: &[u8]) -> Vec<usize> {
    let summary = mcap::Summary::read(bytes)
        .expect("a summary")
        .expect("a finished file");
    let mut starts = Vec::new();
    let mut at = 0;
    for idx in &summary.chunk_indexes {
        starts.push(at);
        at += summary.stream_chunk(bytes, idx).expect("a chunk").count();
    }
    starts
}

#[test]
fn a_killed_run_is_recovered() {
    let dir = TempDir::new("recover");
    // Kill instants, in steps of 1e-4 s (a fixed pseudo-random draw over the run: inside the
    // first chunk, in the middle, near the end).
    let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
    let mut draw = |n: u64| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed % n
    };
    for (name, comp) in [
        ("zstd", Compression::Zstd),
        ("lz4", Compression::Lz4),
        ("none", Compression::None),
    ] {
        let whole = dir.path().join(format!("whole_{name}.mcap"));
        seed_log(&whole, comp, SECONDS, None);
        let whole_bytes = std::fs::read(&whole).unwrap();
        let all = messages(&whole_bytes);
        let starts = chunk_starts(&whole_bytes);
        assert!(starts.len() >= 6, "{name}: {} chunks", starts.len());
        for k in 0..3u64 {
            let steps = 1 + draw(29_000) as usize;
            let cut = dir.path().join(format!("cut_{name}_{k}.mcap"));
            let mut child = std::process::Command::new(std::env::current_exe().unwrap())
                .args([
                    "--exact",
                    "recovery::killed_run_child",
                    "--ignored",
                    "--nocapture",
                    "--test-threads=1",
                ])
                .env("KINETOSTAT_KILL_PATH", &cut)
                .env("KINETOSTAT_KILL_COMPRESSION", name)
                .env("KINETOSTAT_KILL_STEPS", steps.to_string())
                .stdout(std::process::Stdio::piped())
                .spawn()
                .expect("the child");
            let out = std::io::BufReader::new(child.stdout.take().unwrap());
            let handed: usize = out
                .lines()
                .map_while(Result::ok)
                .find_map(|l| {
                    // The harness prints the test's name on the same line first.
                    l.split("handed ").nth(1).map(|n| n.trim().parse().unwrap())
                })
                .expect("the child says what it handed over");
            // SIGKILL: nothing of the writer's runs after this.
            child.kill().unwrap();
            child.wait().unwrap();
            let what = format!("{name}, killed after step {steps} ({handed} messages handed over)");
            // inspect names the file for what it is.
            let inspected = kinetostat(dir.path(), &["inspect", cut.to_str().unwrap()]);
            let said = text(&inspected.stderr);
            assert!(!inspected.status.success(), "{what}: {said}");
            assert!(
                said.contains("unfinished run file") && said.contains("kinetostat recover"),
                "{what}: {said}"
            );
            let fixed = dir.path().join(format!("fixed_{name}_{k}.mcap"));
            let r = kinetostat::output::recover::recover(&cut, &fixed).expect("recovered");
            let got = messages(&std::fs::read(&fixed).unwrap());
            assert_eq!(got.len() as u64, r.kept(), "{what}");
            if k == 0 {
                // The command line says the same, and the file it writes holds the same.
                let by_cli = dir.path().join(format!("cli_{name}.mcap"));
                let o = kinetostat(
                    dir.path(),
                    &[
                        "recover",
                        cut.to_str().unwrap(),
                        "--out",
                        by_cli.to_str().unwrap(),
                    ],
                );
                let said = text(&o.stderr);
                assert!(o.status.success(), "{what}: {said}");
                assert!(
                    said.contains(&format!("kept {} messages up to t = ", got.len())),
                    "{what}: {said}"
                );
                assert!(messages(&std::fs::read(&by_cli).unwrap()) == got, "{what}");
            }
            // Never more than was handed over, each the finished run's message in its place.
            assert!(got.len() <= handed, "{what}: {} recovered", got.len());
            for (i, (a, b)) in got.iter().zip(&all).enumerate() {
                assert!(
                    a == b,
                    "{what}: message {i} differs from the finished run's"
                );
            }
            // Everything before the chunk the kill fell in (the one holding the last message
            // handed over).
            let current = starts
                .iter()
                .rev()
                .find(|&&s| s < handed)
                .copied()
                .unwrap_or(0);
            assert!(
                got.len() >= current,
                "{what}: {} recovered, the unfinished chunk starts at message {current}",
                got.len()
            );
            eprintln!(
                "{what}: {} recovered ({} lost; the chunk began at {current})",
                got.len(),
                handed - got.len()
            );
        }
    }
}

/// A full disk (Linux's /dev/full: every write fails with ENOSPC) and a folder that is a file:
/// a clear error naming the path and the system's reason, a failing exit status, no panic.
#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_and_a_file_for_a_folder_are_clear_errors() {
    let dir = TempDir::new("full-disk");
    let sweep = repo("robots/three_member_sweep.toml");
    let blocker = dir.path().join("plain_file");
    std::fs::write(&blocker, "not a folder").unwrap();
    let inside = blocker.join("run.mcap");
    for (args, path, reason) in [
        (
            vec!["simulate", "--out", "/dev/full", "--quiet"],
            "/dev/full",
            "No space left on device",
        ),
        (
            vec!["sweep", sweep.to_str().unwrap(), "--out", "/dev/full"],
            "/dev/full",
            "No space left on device",
        ),
        (
            vec!["simulate", "--out", inside.to_str().unwrap(), "--quiet"],
            blocker.to_str().unwrap(),
            "is a file, not a folder",
        ),
    ] {
        let out = kinetostat(dir.path(), &args);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains(path) && err.contains(reason) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}

/// What recover cannot read is an error naming the file and why, with a failing status: a file
/// that is not MCAP, and one cut before its first message.
#[test]
fn recover_refuses_what_it_cannot_read() {
    let dir = TempDir::new("recover-refuses");
    let not_mcap = dir.path().join("notes.mcap");
    std::fs::write(&not_mcap, "not a run file\n").unwrap();
    let whole = dir.path().join("whole.mcap");
    seed_log(&whole, Compression::Zstd, 0.01, None);
    let cut = dir.path().join("cut.mcap");
    std::fs::write(&cut, &std::fs::read(&whole).unwrap()[..20]).unwrap();
    for (file, why) in [
        (&not_mcap, "not an MCAP file"),
        (&cut, "nothing to recover"),
    ] {
        let out = kinetostat(dir.path(), &["recover", file.to_str().unwrap()]);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(
            err.contains(file.to_str().unwrap()) && err.contains(why),
            "{err}"
        );
    }
}

/// A disk that fills mid-run, as the file-size limit of `ulimit -f` makes one (writes past it
/// fail with EFBIG, SIGXFSZ ignored, as ENOSPC fails them on a full disk): the run stops with a
/// clear error naming the file and the system's reason, status 1, and what was written before
/// the error is recovered: every message up to a time inside the run.
#[cfg(target_os = "linux")]
#[test]
fn a_disk_that_fills_mid_run_leaves_a_recoverable_file() {
    let dir = TempDir::new("disk-fills");
    let log = dir.path().join("run.mcap");
    let script = format!(
        "trap '' XFSZ; ulimit -f 1000; exec '{}' simulate --duration 30 --out '{}' --quiet",
        env!("CARGO_BIN_EXE_kinetostat"),
        log.display()
    );
    let out = std::process::Command::new("sh")
        .args(["-c", &script])
        .current_dir(dir.path())
        .output()
        .expect("sh");
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains(log.to_str().unwrap())
            && err.contains("cannot write the run log")
            && err.contains("os error 27"),
        "{err}"
    );
    let fixed = dir.path().join("fixed.mcap");
    let r = kinetostat::output::recover::recover(&log, &fixed).expect("recovered");
    let last = r.scan.last_time.expect("messages");
    assert!(r.kept() > 1000 && last > 0.1 && last < 30.0, "{r:?}");
    assert_eq!(
        messages(&std::fs::read(&fixed).unwrap()).len() as u64,
        r.kept()
    );
}
