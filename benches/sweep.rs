//! A sweep of 1,000 seed runs (dt = 1e-4, 0.5 s each, logging off, no reference), serial and on
//! every core, measured in the same run: the total time and the parallel speed-up.
//!
//! The runs differ in the magnitude of the force at D (0.5 to 1.5 times the paper's), so each
//! is a full seed run with its sizing report.

use criterion::{Criterion, criterion_group, criterion_main};
use kinetostat::seed;
use kinetostat::sweep::{Parameter, Sweep, SweepOptions, Vary};
use std::hint::black_box;
use std::time::Duration;

const RUNS: usize = 1000;

fn sweep() -> Sweep {
    let model = seed::model().unwrap();
    let scenario = seed::scenario(&model, seed::DT, seed::DURATION).unwrap();
    let vary = vec![Vary {
        name: "load_scale".into(),
        parameter: Parameter::LoadScale { load: None },
        values: (0..RUNS)
            .map(|i| 0.5 + i as f64 / (RUNS - 1) as f64)
            .collect(),
    }];
    Sweep::from_parts(model, scenario, vary, false).unwrap()
}

fn bench(c: &mut Criterion) {
    let s = sweep();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut g = c.benchmark_group("sweep_1000_seed_runs");
    g.sample_size(10);
    g.warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(20));
    g.bench_function(format!("parallel_{cores}_threads"), |b| {
        b.iter(|| {
            let r = s.run(&SweepOptions::default()).unwrap();
            assert_eq!(r.failed(), 0);
            black_box(r)
        })
    });
    g.bench_function("serial", |b| {
        b.iter(|| {
            black_box(
                s.run(&SweepOptions {
                    jobs: Some(1),
                    ..Default::default()
                })
                .unwrap(),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
