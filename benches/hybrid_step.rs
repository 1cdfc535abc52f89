//! What the right hybrid dynamics cost: the UR5 with three joints prescribed and its wrist
//! passive (robots/ur5_hybrid.toml), per step with every reaction wrench, with the prescribed
//! joints' accelerations handed to rapier (right) and without them (rapier's unpatched
//! behaviour, wrong), in one run.

use criterion::{Criterion, criterion_group, criterion_main};
use kinetostat::scenario_file::ScenarioFile;
use kinetostat::sim::Simulation;
use std::hint::black_box;
use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

fn time_steps(iters: u64, hybrid: bool) -> Duration {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/ur5_hybrid.toml");
    let f = ScenarioFile::read(&path).unwrap();
    let model = Arc::new(f.model);
    let steps = f.scenario.num_steps() as u64;
    let mut total = Duration::ZERO;
    let mut done = 0u64;
    while done < iters {
        let mut sim = Simulation::new(model.clone(), f.scenario.clone()).unwrap();
        sim.set_hybrid_accelerations(hybrid);
        let n = (iters - done).min(steps);
        let start = Instant::now();
        for _ in 0..n {
            black_box(sim.advance().unwrap());
        }
        total += start.elapsed();
        done += n;
    }
    total
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("hybrid_step");
    g.measurement_time(Duration::from_secs(5));
    g.bench_function("with_prescribed_accelerations", |b| {
        b.iter_custom(|n| time_steps(n, true))
    });
    g.bench_function("without_them_as_before", |b| {
        b.iter_custom(|n| time_steps(n, false))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
