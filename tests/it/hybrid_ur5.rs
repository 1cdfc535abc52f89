//! A 6-axis arm with prescribed and free joints: the UR5 (robots/ur5.urdf) with its shoulder
//! and elbow prescribed, its three wrist joints passive with viscous damping, a payload's weight
//! at the flange (world axes) and a torque in the flange's own axes. The simulation is compared
//! with the independent forward-dynamics reference (src/reference/forward.rs: RK4, its own error O(h⁴)
//! with h ≤ 1 ms, far below the simulation's), and must converge to it at first order.

use kinetostat::dynamics::sim::Simulation;
use kinetostat::model::Model;
use kinetostat::reference::{Reference, ReferenceKind};
use kinetostat::run::scenario_file::{RobotSource, ScenarioFile};
use std::path::PathBuf;
use std::sync::Arc;

const DAMPING: f64 = 0.05;

fn case(dt: f64) -> (Arc<Model>, kinetostat::drive::scenario::Scenario) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots");
    let mut urdf = std::fs::read_to_string(dir.join("ur5.urdf")).unwrap();
    // Damping on the three wrist joints (the 4th to 6th <dynamics> of the file, in joint order).
    let tag = "<dynamics damping=\"0.0\" friction=\"0.0\"/>";
    let mut at = 0;
    for k in 0..6 {
        let i = urdf[at..].find(tag).expect("six joints with <dynamics>") + at;
        if k >= 3 {
            let new = format!("<dynamics damping=\"{DAMPING}\" friction=\"0.0\"/>");
            urdf.replace_range(i..i + tag.len(), &new);
        }
        at = i + 1;
    }
    let tmp = std::env::temp_dir().join(format!("kinetostat-hybrid-ur5-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    std::fs::write(tmp.join("ur5_damped.urdf"), urdf).unwrap();
    let text = format!(
        r#"robot = "ur5_damped.urdf"
dt = {dt}
duration = 1.0
[joints.shoulder_pan_joint]
motion = "0.8*sin(1.5*t)"
[joints.shoulder_lift_joint]
motion = "-1.2 + 0.5*sin(2*t)"
[joints.elbow_joint]
motion = "1.0 - 0.6*cos(1.7*t)"
[joints.wrist_1_joint]
passive = true
q0 = -1.0
[joints.wrist_2_joint]
passive = true
q0 = 1.5
v0 = 0.5
[joints.wrist_3_joint]
passive = true
[[loads]]
link = "tool0"
point = [0.0, 0.0, 0.05]
force = [0.0, 0.0, -19.62]
axes = "world"
[[loads]]
link = "tool0"
point = [0.0, 0.0, 0.0]
force = [0.0, 0.0, 0.0]
torque = [0.0, 0.0, "0.2*sin(4*t)"]
axes = "link"
"#
    );
    let f = ScenarioFile::parse(&text, "ur5_hybrid.toml", Some(&tmp), RobotSource::Files).unwrap();
    (Arc::new(f.model), f.scenario)
}

/// Max over the run and over the wrist joints of |q − q_ref|, |q̇ − q̇_ref| and of the passive
/// joints' |actuation + d·q̇| (the motor carries nothing), and of the prescribed joints'
/// |actuation − actuation_ref|; and the reference's max |q̈| and max |q⃛| over the wrist joints
/// (q⃛ by differences of q̈ between instants).
/// (position, velocity, passive actuation, prescribed actuation) errors, and the reference's
/// (max|q̈|, max|q⃛|, max|prescribed actuation|).
type Errors = ((f64, f64, f64, f64), (f64, f64, f64));

fn errors(dt: f64) -> Errors {
    let (model, scenario) = case(dt);
    let gravity = scenario.gravity;
    let wrist: Vec<usize> = ["wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]
        .iter()
        .map(|n| model.joint_index(n).unwrap())
        .collect();
    let arm: Vec<usize> = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint"]
        .iter()
        .map(|n| model.joint_index(n).unwrap())
        .collect();
    let mut reference = Reference::for_run(&model, &scenario).unwrap();
    assert_eq!(reference.kind(), ReferenceKind::ForwardDynamics);
    let mut sim = Simulation::new(model.clone(), scenario).unwrap();
    let (mut eq, mut ev, mut ed, mut ea) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut max_acc, mut max_jerk, mut scale) = (0.0f64, 0.0f64, 0.0f64);
    let mut prev_acc: Option<Vec<f64>> = None;
    sim.run(|r| {
        let refw = reference.at(&model, &gravity, r)?.to_vec();
        let m = reference
            .motion()
            .expect("a forward reference has a motion");
        let acc: Vec<f64> = wrist.iter().map(|&j| m[j].acceleration).collect();
        for (k, a) in acc.iter().enumerate() {
            max_acc = max_acc.max(a.abs());
            if let Some(p) = &prev_acc {
                max_jerk = max_jerk.max(((a - p[k]) / dt).abs());
            }
        }
        prev_acc = Some(acc);
        for &j in &wrist {
            eq = eq.max((r.joints[j].position - m[j].position).abs());
            ev = ev.max((r.joints[j].velocity - m[j].velocity).abs());
            ed = ed.max((r.wrenches[j].actuation + DAMPING * r.joints[j].velocity).abs());
            // The reference's own passive actuation is exactly its damping.
            assert!((refw[j].actuation + DAMPING * m[j].velocity).abs() < 1e-9);
        }
        for &j in &arm {
            ea = ea.max((r.wrenches[j].actuation - refw[j].actuation).abs());
            scale = scale.max(refw[j].actuation.abs());
        }
        Ok(())
    })
    .unwrap();
    ((eq, ev, ed, ea), (max_acc, max_jerk, scale))
}

#[test]
fn the_ur5_with_a_passive_wrist_converges_to_the_reference_at_first_order() {
    let (coarse, (_, _, scale)) = errors(1e-3);
    let (fine, (max_acc, max_jerk, _)) = errors(1e-4);
    // The a-priori first-order constants from the reference's motion (the derivation is
    // tests/it/hybrid.rs's `Solution::bounds`): semi-implicit Euler's one-step defects are
    // dt²/2·q⃛ in velocity and dt²/2·q̈ in position; summed over T/dt steps without
    // amplification, the velocity error integrated over T, doubled for the part the state
    // feeds back: C_v = T·max|q⃛|, C_q = T·(max|q̈| + T·max|q⃛|), T = 1 s. The prescribed
    // joints' actuations keep the order check (their constant would need the wrist's
    // sensitivity through the whole arm). The passive wrist's actuation is its damping torque
    // of the reported state to rounding (src/dynamics/sim/explicit.rs), checked apart below.
    let t_end = 1.0;
    let c_v = t_end * max_jerk;
    let c_q = t_end * (max_acc + t_end * max_jerk);
    println!(
        "reference: max|q̈| {max_acc:.3e}, max|q⃛| {max_jerk:.3e}; C_q {c_q:.3e}, C_v {c_v:.3e}"
    );
    let bounds = [Some(c_q), Some(c_v), None];
    // Rounding, relative to the arm's largest actuation: a Newton–Euler pass over the UR5's
    // eleven links sums about a hundred products (ε = 2.2e-16 each) and the accelerations come
    // from one solve with the wrist's 3×3 mass matrix: 2e-13 of the scale is some ten times
    // what a sum of that length can lose. Before, the residue was 7e-3 N·m at dt = 1e-3.
    let rounding = 2e-13 * scale;
    for (e, dt) in [(coarse.2, 1e-3), (fine.2, 1e-4)] {
        assert!(
            e <= rounding,
            "passive wrist: |actuation + d q̇| {e:.3e} N·m at dt = {dt:e}, above rounding \
             {rounding:.3e} (2e-13 of {scale:.3} N·m)"
        );
    }
    println!("UR5, passive damped wrist: dt = 1e-3: {coarse:?}; dt = 1e-4: {fine:?}");
    let names = ["wrist position", "wrist velocity", "prescribed actuation"];
    let c = [coarse.0, coarse.1, coarse.3];
    let f = [fine.0, fine.1, fine.3];
    for k in 0..3 {
        // First order: a tenth of the step gives a tenth of the error (10); 5 allows for the
        // higher-order terms still visible at dt = 1e-3.
        let ratio = c[k] / f[k];
        assert!(
            ratio >= 5.0,
            "{}: error {:.3e} at dt = 1e-3, {:.3e} at 1e-4 (ratio {ratio:.2}): not first order",
            names[k],
            c[k],
            f[k]
        );
        // The absolute a-priori bound C·dt at both steps, where one is derived (above).
        if let Some(bound) = bounds[k] {
            for (e, dt) in [(c[k], 1e-3), (f[k], 1e-4)] {
                assert!(
                    e <= bound * dt,
                    "{}: error {e:.3e} at dt = {dt:e} above the a-priori C*dt = {:.3e}",
                    names[k],
                    bound * dt
                );
            }
        }
    }
    // Before the hybrid fix the wrist was off by tenths of a radian whatever the step.
    assert!(
        fine.0 < 1e-3,
        "wrist position error {:.3e} rad at dt = 1e-4",
        fine.0
    );
}
