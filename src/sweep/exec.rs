//! Running a sweep: [`SweepOptions`] (worker threads, per-run logs, progress, a shard), one
//! run per grid point through the run layer's pipeline, in parallel on a rayon pool or serially
//! with `jobs = 1`. A run that fails is a row with its error; the others are unaffected.

use crate::error::{Error, Result};
use crate::run::{LogOptions, RunOptions, simulate_with};
use crate::sweep::grid::{Shard, Sweep};
use crate::sweep::result::{Row, RunStatus, SweepResult};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

/// How a sweep runs.
#[derive(Default)]
pub struct SweepOptions<'a> {
    /// Worker threads (`None`: one per core).
    pub jobs: Option<usize>,
    /// Write each run's MCAP log into this folder.
    pub mcap_dir: Option<PathBuf>,
    /// Called with (runs done, total runs) as runs finish, from any worker thread.
    pub progress: Option<&'a (dyn Fn(usize, usize) + Sync)>,
    /// Run only the K-th of N slices of the grid, `Some(Shard { k, n })` (see [`Shard`]).
    pub shard: Option<Shard>,
}

impl Sweep {
    fn run_one(&self, index: usize, mcap_dir: Option<&Path>) -> Row {
        let values = self.values_at(index);
        let labels = self.labels_at(&values);
        let failed = |e: Error| Row {
            index,
            values: values.clone(),
            status: RunStatus::Failed,
            error: Some(e.to_string()),
            sizing: None,
            labels: labels.clone(),
            max_relative_error: None,
            closures: Vec::new(),
        };
        let (model, scenario) = match self.instance(&values) {
            Ok(x) => x,
            Err(e) => return failed(e),
        };
        let options = RunOptions {
            skip_reference: !self.check_reference,
            log: mcap_dir.map(|d| LogOptions::new(d.join(format!("run_{index:04}.mcap")))),
            ..Default::default()
        };
        match simulate_with(Arc::new(model), scenario, &options) {
            Ok((report, _)) => {
                let max_relative_error = report.max_error.as_ref().map(|errs| {
                    errs.iter()
                        .filter(|e| e.load() > 0.0)
                        .map(|e| e.relative_actuation())
                        .fold(0.0, f64::max)
                });
                let exceeded = !report.sizing.exceeded().is_empty();
                Row {
                    index,
                    values,
                    status: if exceeded {
                        RunStatus::Exceeded
                    } else {
                        RunStatus::Ok
                    },
                    error: None,
                    sizing: Some(report.sizing),
                    labels,
                    max_relative_error,
                    closures: report
                        .closures
                        .iter()
                        .flat_map(|c| &c.closures)
                        .map(|c| crate::sweep::result::ClosurePeaks {
                            name: c.name.clone(),
                            peak_force: c.peak_force,
                            peak_force_t: c.peak_force_at,
                            peak_moment: c.peak_moment,
                            peak_moment_t: c.peak_moment_at,
                        })
                        .collect(),
                }
            }
            Err(e) => failed(e),
        }
    }

    /// Runs every point of the grid, in parallel unless `options.jobs` is 1.
    pub fn run(&self, options: &SweepOptions) -> Result<SweepResult> {
        let indices: Vec<usize> = (0..self.len())
            .filter(|&i| options.shard.is_none_or(|s| s.holds(i)))
            .collect();
        self.run_indices(&indices, options)
    }

    /// Runs the grid points `indices` (each below [`Self::len`]), in parallel unless
    /// `options.jobs` is 1; the rows come in the order of `indices`.
    pub fn run_indices(&self, indices: &[usize], options: &SweepOptions) -> Result<SweepResult> {
        if let Some(&i) = indices.iter().find(|&&i| i >= self.len()) {
            return Err(Error::scenario(
                &self.source,
                format!("has no grid point {i}: its grid has {} points", self.len()),
            ));
        }
        if let Some(d) = &options.mcap_dir {
            std::fs::create_dir_all(d).map_err(|e| Error::Output {
                path: d.clone(),
                what: "the run logs' folder",
                message: e.to_string(),
            })?;
        }
        let n = indices.len();
        let done = AtomicUsize::new(0);
        let start = std::time::Instant::now();
        let work = |&i: &usize| {
            let row = self.run_one(i, options.mcap_dir.as_deref());
            let k = done.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(p) = options.progress {
                p(k, n);
            }
            row
        };
        let (rows, threads) = match options.jobs {
            Some(1) => (indices.iter().map(work).collect::<Vec<_>>(), 1),
            jobs => {
                use rayon::prelude::*;
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(jobs.unwrap_or(0))
                    // A run needs more than the 2 MiB default in unoptimised builds (the main
                    // thread has 8 MiB); 16 MiB is address space, touched only as used.
                    .stack_size(16 << 20)
                    .build()
                    .map_err(|e| Error::scenario("--jobs", e.to_string()))?;
                let threads = pool.current_num_threads();
                (
                    pool.install(|| indices.par_iter().map(work).collect::<Vec<_>>()),
                    threads,
                )
            }
        };
        Ok(SweepResult {
            parameters: self.vary.iter().map(|v| v.name.clone()).collect(),
            joints: self.model.joints.iter().map(|j| j.name.clone()).collect(),
            rows,
            threads,
            elapsed_s: start.elapsed().as_secs_f64(),
            grid_size: self.len(),
            shard: options.shard,
        })
    }
}
