//! Closed chains that move freely (issue 22, point 5).

use crate::common::link_energy::{energies, energy_rates, link_motions};
use kinetostat::dynamics::sim::Simulation;
use kinetostat::reference::Reference;
use kinetostat::run::scenario_file::{RobotSource, ScenarioFile};
use std::path::PathBuf;
use std::sync::Arc;

fn robots() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots")
}

const SWING: &str = r#"
robot = "four_bar.urdf"
dt = 1e-3
duration = 1.0
gravity = [0.0, -9.81, 0.0]

[joints.crank_joint]
passive = true
q0 = 0.5

[joints.coupler_joint]
passive = true
q0 = 0.6

[joints.rocker_joint]
passive = true
q0 = 1.8

[[closures]]
name = "coupler_rocker"
type = "revolute"
parent = "coupler"
parent_xyz = [0.28, 0.0, 0.01]
child = "rocker"
child_xyz = [0.25, 0.0, 0.0]
axis = [0.0, 0.0, 1.0]
"#;

#[test]
fn debug_swing() {
    let f = ScenarioFile::parse(SWING, "swing.toml", Some(&robots()), RobotSource::Files).unwrap();
    let model = Arc::new(f.model);
    let g = f.scenario.gravity;
    let mut reference = Reference::for_run(&model, &f.scenario).unwrap();
    let mut sim = Simulation::new(model.clone(), f.scenario).unwrap();
    sim.run(|r| {
        let q: Vec<f64> = r.joints.iter().map(|s| s.position).collect();
        let qd: Vec<f64> = r.joints.iter().map(|s| s.velocity).collect();
        let qdd: Vec<f64> = r.joints.iter().map(|s| s.acceleration).collect();
        let m = link_motions(&model, &q, &qd, &qdd);
        let (t, v) = energies(&model, &m, &g);
        let (dt_, dv) = energy_rates(&model, &m, &g);
        reference.at(&model, &g, r).unwrap();
        let rm = reference.motion().unwrap();
        let rq: Vec<f64> = rm.iter().map(|s| s.position).collect();
        let rqd: Vec<f64> = rm.iter().map(|s| s.velocity).collect();
        let rqdd: Vec<f64> = rm.iter().map(|s| s.acceleration).collect();
        let mr = link_motions(&model, &rq, &rqd, &rqdd);
        let (rt, rv) = energies(&model, &mr, &g);
        let (rdt, rdv) = energy_rates(&model, &mr, &g);
        if r.step % 100 == 0 {
            println!(
                "t={:.3} simE={:.9} rate={:.2e} refE={:.9} rate={:.2e} q={:?} rq={:?} qdd={:?} rqdd={:?}",
                r.time, t + v, dt_ + dv, rt + rv, rdt + rdv, q, rq, qdd, rqdd
            );
        }
        Ok(())
    })
    .unwrap();
}
