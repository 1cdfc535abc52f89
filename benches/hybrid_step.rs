//! What the right hybrid dynamics cost: the UR5 with three joints prescribed and its wrist
//! passive (robots/ur5_hybrid.toml), per step with every reaction wrench, with the prescribed
//! joints' accelerations handed to rapier (right) and without them (rapier's unpatched
//! behaviour, wrong), in one run.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let (model, scenario) = common::robot_scenario("ur5_hybrid.toml");
    let mut g = c.benchmark_group("hybrid_step");
    g.measurement_time(Duration::from_secs(5));
    for (name, hybrid) in [
        ("with_prescribed_accelerations", true),
        ("without_them_as_before", false),
    ] {
        g.bench_function(name, |b| {
            b.iter_custom(|n| {
                common::time_steps(&model, &scenario, n, |s| s.set_hybrid_accelerations(hybrid))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
