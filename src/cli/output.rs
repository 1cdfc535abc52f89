//! Where results go: the `--out` folders, the sweep's CSV and JSON, `sweep merge`, and the
//! progress bar on stderr.

use super::*;

/// Creates the folder `out` is to be written in (`--out some/new/dir/x.csv`), if it is missing;
/// `what` names the file in the error.
pub(super) fn parent_folder(out: &Path, what: &'static str) -> Result<(), Error> {
    match out.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => {
            // The nearest part of the path that exists must be a folder.
            if let Some(file) = dir.ancestors().find(|a| a.exists()).filter(|a| !a.is_dir()) {
                return Err(Error::Output {
                    path: out.to_path_buf(),
                    what,
                    message: format!(
                        "{} is a file, not a folder: the file cannot be made inside it",
                        file.display()
                    ),
                });
            }
            std::fs::create_dir_all(dir).map_err(|e| Error::Output {
                path: out.to_path_buf(),
                what,
                message: format!("cannot create its folder {}: {e}", dir.display()),
            })
        }
        _ => Ok(()),
    }
}

/// The JSON file written beside a sweep's CSV `out` (same name, `.json`).
pub(super) fn json_beside(out: &Path) -> Result<PathBuf, Error> {
    let json = out.with_extension("json");
    if json == out {
        return Err(Error::scenario(
            "--out",
            format!(
                "{}: give the CSV file's name; the JSON is written beside it with the extension .json",
                out.display()
            ),
        ));
    }
    Ok(json)
}

/// A sweep's results written and shown: the CSV, the JSON beside it, the summary on stdout and,
/// with `plot`, the summary plots.
pub(super) fn write_sweep_results(
    result: &kinetostat::sweep::SweepResult,
    out: &Path,
    json: &Path,
    plot: Option<&Path>,
) -> Result<(), Error> {
    result.write_csv(out)?;
    result.write_json(json)?;
    print!("{}", result.summary_table());
    if let Some(dir) = plot {
        let files = result.write_plots(dir)?;
        eprintln!(
            "kinetostat: {} plot files written to {}",
            files.len(),
            dir.display()
        );
    }
    Ok(())
}

/// `sweep merge PART.csv... --out FILE.csv`: the parts of a sharded sweep joined, written as
/// the whole sweep writes its results (CSV, JSON beside it, the summary, the plots).
pub(super) fn merge_sweep(
    parts: &[PathBuf],
    out: Option<PathBuf>,
    plot: Option<PathBuf>,
    shard: Option<String>,
    mcap_dir: Option<PathBuf>,
    jobs: Option<usize>,
) -> Result<(), Error> {
    if shard.is_some() || mcap_dir.is_some() || jobs.is_some() {
        return Err(Error::scenario(
            "sweep merge",
            "--shard, --mcap-dir and --jobs are for running a sweep, not for merging its parts",
        ));
    }
    let Some(out) = out else {
        return Err(Error::scenario(
            "sweep merge",
            "give the merged results' file with --out FILE.csv",
        ));
    };
    let json = json_beside(&out)?;
    parent_folder(&out, "the sweep results")?;
    if parts
        .iter()
        .any(|p| *p == out || p.with_extension("json") == json)
    {
        return Err(Error::scenario(
            "--out",
            format!(
                "{} is one of the parts: merge into another file",
                out.display()
            ),
        ));
    }
    let result = kinetostat::sweep::SweepResult::merge(parts)?;
    write_sweep_results(&result, &out, &json, plot.as_deref())?;
    eprintln!(
        "kinetostat: merged {} parts: {} runs ({} failed); wrote {} and {}",
        parts.len(),
        result.rows.len(),
        result.failed(),
        out.display(),
        json.display()
    );
    Ok(())
}

/// A progress bar on stderr, shown only when stderr is a terminal, `--quiet` is not given and
/// the work has lasted more than a second.
pub(super) struct Progress {
    bar: Option<indicatif::ProgressBar>,
    start: std::time::Instant,
    shown: std::sync::atomic::AtomicBool,
    /// The furthest position shown: sweep workers report out of order.
    furthest: std::sync::atomic::AtomicU64,
}

impl Progress {
    pub(super) fn new(quiet: bool, what: &'static str) -> Progress {
        use std::io::IsTerminal;
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let b = indicatif::ProgressBar::with_draw_target(
                None,
                indicatif::ProgressDrawTarget::hidden(),
            );
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{msg} [{elapsed_precise}] {wide_bar} {pos}/{len} (eta {eta})",
            ) {
                b.set_style(style);
            }
            b.set_message(what);
            b
        });
        Progress {
            bar,
            start: std::time::Instant::now(),
            shown: AtomicBool::new(false),
            furthest: std::sync::atomic::AtomicU64::new(0),
        }
    }

    pub(super) fn update(&self, done: u64, total: u64) {
        let Some(b) = &self.bar else { return };
        if !self.shown.load(Ordering::Relaxed)
            && self.start.elapsed().as_secs_f64() > 1.0
            && done < total
        {
            b.set_draw_target(indicatif::ProgressDrawTarget::stderr());
            self.shown.store(true, Ordering::Relaxed);
        }
        let done = self.furthest.fetch_max(done, Ordering::Relaxed).max(done);
        b.set_length(total);
        b.set_position(done);
    }

    pub(super) fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
