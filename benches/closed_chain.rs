//! Per-step cost of a driven closed chain against the same tree without its closures, in one
//! run: each example of `robots/` as given (the loop solve, the closure wrenches and what they
//! add to the joints' wrenches), and the same URDF with the closures removed and the loop's
//! passive joints prescribed instead (a smooth law each), which is the tree's own cost. The
//! issue's goal is a ratio of at most 2. Also the two examples whose loops move freely, as
//! they are.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use kinetostat::drive::motion::TimeFunction;
use kinetostat::drive::scenario::Drive;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("closed_chain");
    g.measurement_time(Duration::from_secs(4));
    for file in [
        "four_bar.toml",
        "slider_crank.toml",
        "parallelogram_arm.toml",
    ] {
        let (model, closed) = common::robot_scenario(file);
        let mut tree = closed.clone();
        tree.closures.clear();
        for d in tree.drives.iter_mut() {
            if let Drive::Effort { q0, .. } = d {
                let law = format!("{q0} + 0.1*sin(t)");
                *d = Drive::Prescribed(TimeFunction::parse(&law, "bench").unwrap());
            }
        }
        let name = file.trim_end_matches(".toml");
        g.bench_function(format!("{name}/closed"), |b| {
            b.iter_custom(|n| common::time_steps(&model, &closed, n, |_| {}))
        });
        g.bench_function(format!("{name}/tree"), |b| {
            b.iter_custom(|n| common::time_steps(&model, &tree, n, |_| {}))
        });
    }
    // Loops that move freely: rapier's step with the closures as impulse joints, the
    // projection back onto the loops and the constrained accelerations of each state (no tree
    // without the closures moves the same way: the cost is given as it is).
    for file in ["four_bar_swing.toml", "slider_crank_effort.toml"] {
        let (model, free) = common::robot_scenario(file);
        let name = file.trim_end_matches(".toml");
        g.bench_function(format!("{name}/free"), |b| {
            b.iter_custom(|n| common::time_steps(&model, &free, n, |_| {}))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
