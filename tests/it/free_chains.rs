//! Closed chains that move freely (issue 22, point 5): loops with fewer drivers than degrees of
//! freedom, integrated by rapier with each closure an impulse joint and projected back onto the
//! loops after every step, against the forward-dynamics reference (RK4 on the constrained
//! equations, its own constraint rows) and against conservation laws computed here.
//!
//! What the method says, and what is asserted:
//!
//! * **Order.** rapier's step is first order (semi-implicit Euler), and the projection (Newton
//!   on the positions, the mass-metric impulse on the velocities) removes an O(dt²) drift per
//!   step without changing that: the deviation from the reference halves with dt (the ratio of
//!   successive errors within [1.8, 2.2]). The reference's own error is O(h⁴) at h ≤ 1 ms,
//!   far below the smallest deviation compared (1.2e-3 rad).
//! * **Drift.** What rapier's impulse joint leaves per step is second order: the largest
//!   residual before the projection falls four-fold per halving of dt ([3.5, 4.5]), and at
//!   dt = 1e-3 s it is under 2e-8 m (7.3e-9 measured). After the projection the reported poses
//!   close the loop to 1e-12 m, checked with the model's forward kinematics here.
//! * **Power at every instant.** The accelerations reported with a state are the state's own
//!   constrained dynamics, so at every step the input power equals d/dt (T + V) computed here
//!   from the reported q, q̇, q̈ (`common::link_energy`), to 1e-10 of the run's largest |dT/dt|
//!   (the solve is a few small dense systems: rounding of 1e-13).
//! * **Energy over the run.** A passive undamped four-bar conserves T + V. The reference keeps it
//!   to 1e-8 of T + V at h = 1 ms (3.3e-9 measured), falling 16-fold per halved substep (RK4's
//!   fourth order: [12, 20] asserted); the run's semi-implicit step does not conserve it, and
//!   its deviation is first order: it halves with dt ([1.7, 2.3]; 2.5e-4 of T + V at
//!   dt = 1e-3 s over the swing of 1 s).

use crate::common::link_energy::{energies, energy_rates, link_motions};
use crate::common::loops::loop_gap;
use kinetostat::dynamics::sim::Simulation;
use kinetostat::reference::{Reference, ReferenceKind};
use kinetostat::run::scenario_file::{RobotSource, ScenarioFile};
use std::path::PathBuf;
use std::sync::Arc;

fn robots() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots")
}

/// One run's measures against the reference and the conservation laws.
#[derive(Debug, Default)]
struct Measures {
    /// The largest |q_sim − q_ref| over the run and the free joints (rad or m).
    position: f64,
    /// The largest closure drift before projection (m or rad), reported by the run.
    drift: f64,
    /// The largest loop gap of the reported poses, by the model's kinematics here (m).
    gap: f64,
    /// The largest |P_in − d(T+V)/dt − P_loads| of the run's reported states, and the run's
    /// largest |dT/dt|.
    power: f64,
    power_scale: f64,
    /// The largest |E − E(0)| of the run and of the reference, and E(0) (J).
    energy_sim: f64,
    energy_ref: f64,
    energy0: f64,
    /// Every joint's actuation against what acts on it (its effort; zero for a passive one),
    /// the largest difference, and the largest load magnitude of the run.
    actuation: f64,
    load_scale: f64,
    /// At t = 0 (the same state): the largest |q̈_sim − q̈_ref|, and the largest |q̈|.
    acc0: f64,
    acc0_scale: f64,
    /// Every joint's position at the last instant: the run's and the reference's.
    last: Vec<f64>,
    last_ref: Vec<f64>,
}

fn measure(text: &str, dt: f64, duration: f64, efforts: &[(&str, f64)]) -> Measures {
    let text = text
        .lines()
        .map(|l| {
            if l.starts_with("dt = ") {
                format!("dt = {dt}")
            } else if l.starts_with("duration = ") {
                format!("duration = {duration}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let f = ScenarioFile::parse(&text, "free.toml", Some(&robots()), RobotSource::Files)
        .unwrap_or_else(|e| panic!("{e}"));
    let model = Arc::new(f.model.clone());
    let g = f.scenario.gravity;
    let mut reference = Reference::for_run(&model, &f.scenario).unwrap();
    assert_eq!(reference.kind(), ReferenceKind::ClosedChainForward);
    let mut sim = Simulation::new(model.clone(), f.scenario.clone()).unwrap();
    assert!(sim.mobility().is_some_and(|m| m.free_dof == 1));
    let effort: Vec<f64> = model
        .joints
        .iter()
        .map(|j| {
            efforts
                .iter()
                .find(|(n, _)| *n == j.name)
                .map_or(0.0, |e| e.1)
        })
        .collect();
    let mut m = Measures::default();
    let mut e0 = None;
    let mut e0_ref = None;
    sim.run(|r| {
        let q: Vec<f64> = r.joints.iter().map(|s| s.position).collect();
        let qd: Vec<f64> = r.joints.iter().map(|s| s.velocity).collect();
        let qdd: Vec<f64> = r.joints.iter().map(|s| s.acceleration).collect();
        let lm = link_motions(&model, &q, &qd, &qdd);
        let (t, v) = energies(&model, &lm, &g);
        let (dt_, dv) = energy_rates(&model, &lm, &g);
        // The loads' power: force · velocity of its point (no torques here).
        let p_loads: f64 = r
            .loads
            .iter()
            .map(|l| {
                let k = &lm[l.link];
                let vp = k.v + k.w.cross(&(l.point - k.pose.translation.vector));
                l.force.dot(&vp) + l.torque.dot(&k.w)
            })
            .sum();
        let p_in: f64 = effort.iter().zip(&qd).map(|(e, v)| e * v).sum();
        m.power = m.power.max((p_in + p_loads - dt_ - dv).abs());
        m.power_scale = m.power_scale.max(dt_.abs());
        let e = t + v;
        let e0v = *e0.get_or_insert(e);
        m.energy0 = e0v;
        m.energy_sim = m.energy_sim.max((e - e0v).abs());
        m.drift = m.drift.max(r.closure_residual);
        m.gap = m.gap.max(loop_gap(&model, &f.scenario.closures, &q));
        for (j, w) in r.wrenches.iter().enumerate() {
            m.actuation = m.actuation.max((w.actuation - effort[j]).abs());
            m.load_scale = m.load_scale.max(w.force.norm()).max(w.torque.norm());
        }
        reference.at(&model, &g, r).unwrap();
        let rm = reference.motion().expect("a reference motion");
        for (s, x) in r.joints.iter().zip(rm) {
            m.position = m.position.max((s.position - x.position).abs());
            if r.step == 0 {
                m.acc0 = m.acc0.max((s.acceleration - x.acceleration).abs());
                m.acc0_scale = m.acc0_scale.max(x.acceleration.abs());
            }
        }
        let rq: Vec<f64> = rm.iter().map(|s| s.position).collect();
        m.last.clone_from(&q);
        m.last_ref.clone_from(&rq);
        let rqd: Vec<f64> = rm.iter().map(|s| s.velocity).collect();
        let rqdd: Vec<f64> = rm.iter().map(|s| s.acceleration).collect();
        let (rt, rv) = energies(&model, &link_motions(&model, &rq, &rqd, &rqdd), &g);
        let er0 = *e0_ref.get_or_insert(rt + rv);
        m.energy_ref = m.energy_ref.max((rt + rv - er0).abs());
        Ok(())
    })
    .unwrap();
    m
}

fn swing() -> String {
    std::fs::read_to_string(robots().join("four_bar_swing.toml")).unwrap()
}

fn slider_crank() -> String {
    std::fs::read_to_string(robots().join("slider_crank_effort.toml")).unwrap()
}

/// The ratio of successive errors at halved steps lies in `range`.
fn assert_ratio(what: &str, errors: &[f64], range: (f64, f64)) {
    for w in errors.windows(2) {
        let r = w[0] / w[1];
        assert!(
            (range.0..=range.1).contains(&r),
            "{what}: errors {errors:?}, ratio {r} outside {range:?}"
        );
    }
}

#[test]
fn passive_four_bar_converges_to_the_reference_at_first_order() {
    let runs: Vec<Measures> = [2e-3, 1e-3, 5e-4]
        .iter()
        .map(|&dt| measure(&swing(), dt, 1.0, &[]))
        .collect();
    let pos: Vec<f64> = runs.iter().map(|m| m.position).collect();
    assert_ratio("position vs the reference", &pos, (1.8, 2.2));
    // 2.4e-3 rad measured at dt = 1e-3 over the swing of 1 s.
    assert!(pos[1] < 5e-3, "{pos:?}");
    let drift: Vec<f64> = runs.iter().map(|m| m.drift).collect();
    assert_ratio("closure drift", &drift, (3.5, 4.5));
    assert!(drift[1] < 2e-8, "{drift:?}");
    for m in &runs {
        assert!(
            m.gap < 1e-12,
            "the reported poses leave the loop open: {m:?}"
        );
        // The same state at t = 0: two independent solves of the constrained dynamics.
        assert!(m.acc0 < 1e-12 * m.acc0_scale, "{m:?}");
        // A passive joint without damping carries nothing along its axis.
        assert!(m.actuation < 1e-12 * m.load_scale, "{m:?}");
        assert!(m.power < 1e-10 * m.power_scale, "{m:?}");
    }
    // The reference's RK4 at h = 1 ms (the first two runs) and 0.5 ms (the third): 3.3e-9 and
    // 2.1e-10 of T + V measured, a fourth-order fall (16×).
    assert!(runs[1].energy_ref < 1e-8 * runs[1].energy0, "{:?}", runs[1]);
    let r = runs[1].energy_ref / runs[2].energy_ref;
    assert!(
        (12.0..=20.0).contains(&r),
        "the reference's energy error falls {r}× per halved substep, not 16×"
    );
    let energy: Vec<f64> = runs.iter().map(|m| m.energy_sim).collect();
    assert_ratio("the run's energy deviation", &energy, (1.7, 2.3));
}

#[test]
fn slider_crank_driven_by_an_effort_balances_its_power_at_every_step() {
    let runs: Vec<Measures> = [2e-3, 1e-3]
        .iter()
        .map(|&dt| measure(&slider_crank(), dt, 0.5, &[("crank_joint", 0.2)]))
        .collect();
    let pos: Vec<f64> = runs.iter().map(|m| m.position).collect();
    assert_ratio("position vs the reference", &pos, (1.8, 2.2));
    for m in &runs {
        assert!(m.gap < 1e-12, "{m:?}");
        assert!(m.acc0 < 1e-12 * m.acc0_scale, "{m:?}");
        // The crank carries its effort, the rod and the piston nothing.
        assert!(m.actuation < 1e-12 * m.load_scale, "{m:?}");
        assert!(m.power < 1e-10 * m.power_scale, "{m:?}");
    }
}

/// A planar loop of revolutes is over-constrained; closing it with a spherical joint instead
/// removes two of the three redundancies and none of the motion.
#[test]
fn spherical_closure_swings_like_the_revolute() {
    let text = swing()
        .replace("type = \"revolute\"", "type = \"spherical\"")
        .replace("axis = [0.0, 0.0, 1.0]\n", "");
    let m = measure(&text, 1e-3, 0.5, &[]);
    assert!(m.gap < 1e-12 && m.power < 1e-10 * m.power_scale, "{m:?}");
    let revolute = measure(&swing(), 1e-3, 0.5, &[]);
    let apart = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    // The two references, each integrating its own constraint rows, give one motion to their
    // RK4 error (~1e-9 rad here; measured: the same to the last bit, the moment rows' columns
    // being zero in the plane).
    let refs = apart(&m.last_ref, &revolute.last_ref);
    assert!(
        refs < 1e-8,
        "references apart by {refs:e}: {m:?} {revolute:?}"
    );
    // The two runs give one motion to a tenth of their first-order deviation from the reference
    // (measured: 1.3e-5 rad apart against a deviation of 4.5e-4 rad over 0.5 s at dt = 1e-3 s;
    // rapier's solve of the two impulse joints differs, the physics does not).
    let runs = apart(&m.last, &revolute.last);
    assert!(
        runs < 0.1 * revolute.position.max(1e-12) + 1e-9,
        "runs apart by {runs:e}: {m:?} {revolute:?}"
    );
}

fn error_of(text: &str) -> String {
    match ScenarioFile::parse(text, "free.toml", Some(&robots()), RobotSource::Files) {
        Err(e) => e.to_string(),
        Ok(f) => {
            let mut sim = match Simulation::new(Arc::new(f.model), f.scenario) {
                Ok(s) => s,
                Err(e) => return e.to_string(),
            };
            sim.run(|_| Ok(())).expect_err("an error").to_string()
        }
    }
}

#[test]
fn free_loops_refuse_what_they_do_not_cover() {
    // A stop beside free loops.
    let dir = std::env::temp_dir().join(format!("kinetostat-free-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = std::fs::read_to_string(robots().join("four_bar.urdf"))
        .unwrap()
        .replace(
            "lower=\"-3.2\" upper=\"3.2\"",
            "lower=\"1.5\" upper=\"1.7\"",
        );
    std::fs::write(dir.join("four_bar.urdf"), urdf).unwrap();
    let limited =
        ScenarioFile::parse(&swing(), "free.toml", Some(&dir), RobotSource::Files).unwrap();
    let err = Simulation::new(Arc::new(limited.model), limited.scenario)
        .and_then(|mut s| s.run(|_| Ok(())))
        .expect_err("the rocker reaches its limit")
        .to_string();
    assert!(
        err.contains("rocker_joint")
            && err.contains("[1.5, 1.7]")
            && err.contains("not supported yet"),
        "{err}"
    );
    // An actuator on a free joint beside free loops.
    let text = swing().replace(
        "[joints.crank_joint]\npassive = true",
        "[joints.crank_joint]\npassive = true\nactuator = { ratio = 10.0 }",
    );
    let e = error_of(&text);
    assert!(e.contains("actuator") && e.contains("crank_joint"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The four-bar on a cart that slides freely along X: a free joint beside the free loop, which
/// the loop's projection moves too (the mass metric couples the cart to the linkage: an impulse
/// on the loop pushes the cart). Its motion converges to the reference at first order like the
/// linkage's, and the cart joint carries nothing along its axis.
#[test]
fn a_free_joint_beside_the_free_loop_follows_the_reference() {
    let dir = std::env::temp_dir().join(format!("kinetostat-free-cart-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = std::fs::read_to_string(robots().join("four_bar.urdf"))
        .unwrap()
        .replace(
            "<link name=\"world\"/>",
            "<link name=\"ground\"/>\n  <joint name=\"cart_joint\" type=\"prismatic\">\n    <parent link=\"ground\"/>\n    <child link=\"world\"/>\n    <axis xyz=\"1 0 0\"/>\n    <limit lower=\"-10\" upper=\"10\" effort=\"1\" velocity=\"100\"/>\n  </joint>\n  <link name=\"world\">\n    <inertial>\n      <mass value=\"2.0\"/>\n      <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/>\n    </inertial>\n  </link>",
        );
    assert!(urdf.contains("cart_joint"));
    std::fs::write(dir.join("four_bar.urdf"), urdf).unwrap();
    let text = swing().replace(
        "robot = \"four_bar.urdf\"",
        &format!("robot = \"{}\"", dir.join("four_bar.urdf").display()),
    ) + "\n[joints.cart_joint]\npassive = true\n";
    let runs: Vec<Measures> = [2e-3, 1e-3, 5e-4]
        .iter()
        .map(|&dt| measure(&text, dt, 1.0, &[]))
        .collect();
    let _ = std::fs::remove_dir_all(&dir);
    let pos: Vec<f64> = runs.iter().map(|m| m.position).collect();
    assert_ratio("position vs the reference", &pos, (1.8, 2.2));
    for m in &runs {
        assert!(m.gap < 1e-12 && m.acc0 < 1e-12 * m.acc0_scale, "{m:?}");
        assert!(m.actuation < 1e-12 * m.load_scale, "{m:?}");
        assert!(m.power < 1e-10 * m.power_scale, "{m:?}");
    }
}

/// What the viewer opens for a free closed chain: the joint positions plotted against the
/// reference's own motion, and a 3-D view framed on where the links went during the run (the
/// layout is made before the run, when only the start pose of a free joint is known, and framed
/// again at its end). Every link origin of the run, by the model's kinematics at the simulated
/// positions, lies within the camera's sphere: the target and the distance / 3.5 the layout
/// frames (`output::layout`).
#[test]
fn the_free_runs_layout_shows_its_motion_and_frames_it() {
    use crate::common::cli::{TempDir, kinetostat, repo, text};
    let dir = TempDir::new("free-layout");
    let out = dir.path().join("swing.mcap");
    let o = kinetostat(
        dir.path(),
        &[
            "simulate",
            "--scenario",
            repo("robots/four_bar_swing.toml").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let layout: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("swing.layout.json")).unwrap(),
    )
    .unwrap();
    let config = &layout["configById"];
    let paths: Vec<&str> = config["Plot!joint_positions"]["paths"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["value"].as_str().unwrap())
        .collect();
    for j in 0..3 {
        assert!(
            paths.contains(&format!("/analytic/joint_states.joints[{j}].position").as_str()),
            "{paths:?}"
        );
    }
    let camera = &config["3D!kinetostat"]["cameraState"];
    let radius = camera["distance"].as_f64().unwrap() / 3.5;
    let c: Vec<f64> = camera["targetOffset"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let centre = nalgebra::Vector3::new(c[0], c[1], c[2]);
    let f = ScenarioFile::read(&robots().join("four_bar_swing.toml")).unwrap();
    let model = Arc::new(f.model);
    let mut sim = Simulation::new(model.clone(), f.scenario).unwrap();
    let mut farthest: f64 = 0.0;
    sim.run(|r| {
        let q: Vec<f64> = r.joints.iter().map(|s| s.position).collect();
        for p in model.forward_kinematics(&q) {
            farthest = farthest.max((p.translation.vector - centre).norm());
        }
        Ok(())
    })
    .unwrap();
    assert!(
        farthest <= radius,
        "a link origin {farthest} m from the view's centre, radius {radius} m"
    );
}
