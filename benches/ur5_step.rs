//! Per-step cost of the 6-axis arm (robots/ur5.toml: all six joints moving, payload at the
//! flange), with every joint's reaction wrench, and with extraction off, in one run.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let (model, scenario) = common::robot_scenario("ur5.toml");
    let mut g = c.benchmark_group("ur5_step");
    g.measurement_time(Duration::from_secs(5));
    for (name, extract) in [("with_reactions", true), ("extraction_off", false)] {
        g.bench_function(name, |b| {
            b.iter_custom(|n| {
                common::time_steps(&model, &scenario, n, |s| s.set_extraction(extract))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
