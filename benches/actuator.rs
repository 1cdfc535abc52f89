//! What the actuator computations cost a run: the seed run end to end through the library
//! (`run::simulate`: the simulation, its reference, the error and sizing trackers), without and
//! with a motor and gearbox on joint A, measured in the same run.

use criterion::{Criterion, criterion_group, criterion_main};
use kinetostat::actuator::{Actuator, Efficiency};
use kinetostat::seed;
use std::sync::Arc;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let f = seed::scenario_file().unwrap();
    let model = Arc::new(f.model);
    let plain = f.scenario;
    let mut with = plain.clone();
    let a = model.joint_index("joint_a").unwrap();
    with.actuators[a] = Some(Actuator {
        ratio: 50.0,
        efficiency: Efficiency::Two([0.9, 0.8]),
        gear_inertia: 1e-6,
        gear_rated_torque: Some(2.0),
        gear_peak_torque: Some(5.0),
        max_input_speed: Some(300.0),
        rotor_inertia: 2e-6,
        rated_torque: Some(0.04),
        peak_torque: Some(0.1),
        no_load_speed: Some(400.0),
        max_speed: Some(350.0),
        kt: Some(0.05),
        resistance: Some(1.5),
        viscous: 1e-5,
        coulomb: 1e-3,
        joint_friction: 0.0,
        envelope_points: None,
    });
    let mut g = c.benchmark_group("seed_run_sizing");
    g.measurement_time(Duration::from_secs(8));
    g.sample_size(30);
    for (name, scenario) in [("no_actuator", &plain), ("with_actuator", &with)] {
        g.bench_function(name, |b| {
            b.iter(|| kinetostat::run::simulate(model.clone(), scenario.clone(), &[0.5]).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
