//! A motor and gearbox on the seed arm's joint A, against the closed form: the joint's effort
//! M12(t) from the Lagrange solution (`SeedArm`, checked against the paper's numbers in
//! tests/seed.rs), its motion from the hand-differentiated law, and the motor side worked out
//! here by hand: ω = N φ̇, τ_m = M12/(N η_d) where the motor drives (M12 φ̇ ≥ 0), M12 η_b/N
//! where it is driven back, + (J_r + J_g) N φ̈ + c_v ω + c_c sign ω; I = τ_m/k_t.

use kinetostat::analytic::SeedArm;
use kinetostat::scenario_file::{RobotSource, ScenarioFile};
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::path::Path;
use std::sync::Arc;

const N: f64 = 50.0;
const ETA_D: f64 = 0.9;
const ETA_B: f64 = 0.8;
const J: f64 = 2e-6 + 1e-6;
const CV: f64 = 1e-5;
const CC: f64 = 1e-3;
const KT: f64 = 0.05;
const R: f64 = 1.5;
const DT: f64 = 1e-4;
const T: f64 = 1.5;

fn scenario(peak_torque: f64, no_load_speed: f64) -> String {
    format!(
        r#"robot = "three_member.urdf"
dt = {DT}
duration = {T}
limits = "warn"
[joints.joint_a]
motion = "-0.4*cos(PI*t/2)^2"
[joints.joint_a.actuator]
ratio = {N}
efficiency = [{ETA_D}, {ETA_B}]
rotor_inertia = 2e-6
gear_inertia = 1e-6
viscous = {CV}
coulomb = {CC}
kt = {KT}
resistance = {R}
peak_torque = {peak_torque}
rated_torque = 0.04
no_load_speed = {no_load_speed}
[joints.joint_b]
motion = "1.2 - 8*t^3"
[[loads]]
link = "gripper_d"
force = [2.0, -3.0, 4.0]
[log]
enabled = false
"#
    )
}

// The laws and their derivatives, differentiated by hand.
#[path = "common/seed_laws.rs"]
mod seed_laws;
use seed_laws::{phi2, s3};

fn sizing(text: &str) -> kinetostat::sizing::ActuatorSizing {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    let f = ScenarioFile::parse(text, "actuator.toml", Some(&dir), RobotSource::Files).unwrap();
    let report = kinetostat::run::simulate(Arc::new(f.model), f.scenario, &[]).unwrap();
    let a = report
        .sizing
        .joints
        .iter()
        .find(|j| j.name == "joint_a")
        .unwrap();
    a.actuator.clone().expect("joint_a has an actuator")
}

/// The motor's torque, speed and current at t, by hand from the closed form.
fn by_hand(arm: &SeedArm, t: f64) -> (f64, f64, f64, bool) {
    let (p, pd, pdd) = phi2(t);
    let m12 = arm.solve((p, pd, pdd), s3(t)).m12;
    let w = N * pd;
    let driving = m12 * pd >= 0.0;
    let load = if driving {
        m12 / (N * ETA_D)
    } else {
        m12 * ETA_B / N
    };
    let fric = CV * w
        + if w > 0.0 {
            CC
        } else if w < 0.0 {
            -CC
        } else {
            0.0
        };
    let tau = load + J * N * pdd + fric;
    (tau, w, tau / KT, driving)
}

#[test]
fn the_motor_side_of_the_seed_arm_matches_the_closed_form() {
    let model = kinetostat::seed::model().unwrap();
    let arm = SeedArm::from_model(&model, 9.81, Vector3::new(2.0, -3.0, 4.0)).unwrap();
    let n = (T / DT).round() as usize;
    let (mut peak, mut peak_t, mut peak_w, mut peak_i) = (0.0f64, 0.0, 0.0f64, 0.0f64);
    let (mut sq, mut cu) = (0.0, 0.0);
    let (mut driving, mut back) = (0, 0);
    let mut prev: Option<(f64, f64)> = None;
    for k in 0..=n {
        let t = k as f64 / 10_000.0;
        let (tau, w, i, d) = by_hand(&arm, t);
        if d {
            driving += 1
        } else {
            back += 1
        }
        if tau.abs() > peak {
            (peak, peak_t) = (tau.abs(), t);
        }
        peak_w = peak_w.max(w.abs());
        peak_i = peak_i.max(i.abs());
        let (t2, c) = (tau * tau, i * i * R);
        if let Some((t2p, cp)) = prev {
            sq += 0.5 * DT * (t2 + t2p);
            cu += 0.5 * DT * (c + cp);
        }
        prev = Some((t2, c));
    }
    // Over 1.5 s the power flows both ways through the gearbox (φ̇ changes sign at t = 1 s).
    assert!(driving > 1000 && back > 1000, "{driving} {back}");
    let a = sizing(&scenario(0.1, 400.0));
    let rms = (sq / T).sqrt();
    // The simulated M12 equals the closed form to 1e-12 relative (tests/seed.rs); the motor
    // numbers are sums of such samples on the same grid.
    let rel = |x: f64, y: f64| (x - y).abs() <= 1e-9 * y.abs().max(1e-12);
    assert!(
        rel(a.peak_torque.value, peak),
        "{} vs {peak}",
        a.peak_torque.value
    );
    assert!((a.peak_torque.time - peak_t).abs() < 1e-12);
    assert!(rel(a.rms_torque, rms), "{} vs {rms}", a.rms_torque);
    assert!(rel(a.peak_speed.value, peak_w));
    assert!(rel(a.peak_current.unwrap().value, peak_i));
    assert!(
        rel(a.copper_loss.unwrap(), cu),
        "{:?} vs {cu}",
        a.copper_loss
    );
    // The ratings: margins are (rating - peak) / rating.
    let c = a.motor_peak.unwrap();
    assert!(c.pass && rel(c.margin, (0.1 - peak) / 0.1));
    let c = a.motor_rms.unwrap();
    assert!(c.pass == (rms <= 0.04) && rel(c.margin, (0.04 - rms) / 0.04));
}

/// The envelope |τ_m| ≤ τ_peak (1 − |ω|/ω₀): a peak torque just above the worst point's need
/// passes with the margin the closed form gives, one just below fails.
#[test]
fn the_envelope_passes_just_inside_and_fails_just_outside() {
    let model = kinetostat::seed::model().unwrap();
    let arm = SeedArm::from_model(&model, 9.81, Vector3::new(2.0, -3.0, 4.0)).unwrap();
    let w0 = 400.0;
    // The peak torque that puts the worst point exactly on the envelope:
    // τ_peak = max over the run of |τ_m| / (1 − |ω|/ω₀).
    let n = (T / DT).round() as usize;
    let need = (0..=n)
        .map(|k| {
            let (tau, w, _, _) = by_hand(&arm, k as f64 / 10_000.0);
            tau.abs() / (1.0 - w.abs() / w0)
        })
        .fold(0.0f64, f64::max);
    let inside = sizing(&scenario(need * 1.001, w0)).envelope.unwrap();
    assert!(inside.pass, "{inside:?}");
    // The smallest margin is 1 − need/τ_peak at the worst point.
    assert!(
        (inside.margin - (1.0 - 1.0 / 1.001)).abs() < 1e-9,
        "{inside:?}"
    );
    let outside = sizing(&scenario(need * 0.999, w0)).envelope.unwrap();
    assert!(!outside.pass, "{outside:?}");
    assert!(
        (outside.margin - (1.0 - 1.0 / 0.999)).abs() < 1e-9,
        "{outside:?}"
    );
}

/// Bad actuator numbers name the table and the key.
#[test]
fn bad_actuator_numbers_are_refused() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    for (from, to, want) in [
        (
            "ratio = 50\n",
            "ratio = 0\n",
            "ratio = 0 must be a positive number",
        ),
        (
            "efficiency = [0.9, 0.8]",
            "efficiency = 1.2",
            "efficiency (driving) = 1.2 must be in (0, 1]",
        ),
        ("kt = 0.05", "kt = -1", "kt = -1 must be a positive number"),
        (
            "kt = 0.05",
            "kt = 0.05\nvoltage = 24",
            "unknown field `voltage`",
        ),
    ] {
        let text = scenario(0.1, 400.0).replace(from, to);
        let e = ScenarioFile::parse(&text, "actuator.toml", Some(&dir), RobotSource::Files)
            .err()
            .unwrap_or_else(|| panic!("{to} accepted"))
            .to_string();
        assert!(e.contains(want), "{to}: {e}");
    }
}

/// `--plot` draws the motor's operating-point chart: a PNG of the charts' stated size
/// (1100 × 640) and an SVG naming the envelope, the rated torque and the RMS point.
#[test]
fn the_operating_point_chart_is_drawn() {
    let dir =
        std::env::temp_dir().join(format!("kinetostat-actuator-chart-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    let text = scenario(0.1, 400.0).replace(
        "robot = \"three_member.urdf\"",
        &format!("robot = {:?}", robots.join("three_member.urdf").display()),
    );
    std::fs::write(dir.join("a.toml"), text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_kinetostat"))
        .current_dir(&dir)
        .args(["simulate", "--scenario", "a.toml", "--plot", "plots", "-q"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let png = std::fs::read(dir.join("plots/joint_a_motor.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let (w, h) = (
        u32::from_be_bytes(png[16..20].try_into().unwrap()),
        u32::from_be_bytes(png[20..24].try_into().unwrap()),
    );
    assert_eq!((w, h), (1100, 640));
    let svg = std::fs::read_to_string(dir.join("plots/joint_a_motor.svg")).unwrap();
    for label in [
        "peak envelope",
        "rated (continuous) torque",
        "RMS point",
        "joint_a operating points",
    ] {
        assert!(svg.contains(label), "{label}");
    }
    // A joint without an actuator has no such chart.
    assert!(!dir.join("plots/joint_b_motor.png").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The sweep parameter `gear_ratio` sets the actuator's ratio: each row's motor numbers are
/// those of its ratio (the peak motor speed is N·max|φ̇| = N·0.2π exactly), and a ratio whose
/// motor torque passes its peak rating is "ok" where a smaller one that exceeds it is
/// "exceeded".
#[test]
fn a_gear_ratio_sweep_runs_each_ratio() {
    let dir = std::env::temp_dir().join(format!("kinetostat-gear-sweep-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    let base = scenario(0.1, 400.0)
        .replace(
            "robot = \"three_member.urdf\"",
            &format!("robot = {:?}", robots.join("three_member.urdf").display()),
        )
        .replace("duration = 1.5", "duration = 0.5");
    std::fs::write(dir.join("base.toml"), base).unwrap();
    std::fs::write(
        dir.join("ratio.toml"),
        "scenario = \"base.toml\"\n[[vary]]\nparameter = \"gear_ratio\"\njoint = \"joint_a\"\nvalues = [5.0, 50.0]\n",
    )
    .unwrap();
    let f = kinetostat::sweep::SweepFile::read(&dir.join("ratio.toml")).unwrap();
    let res = f
        .run(&kinetostat::sweep::SweepOptions {
            jobs: Some(1),
            mcap_dir: None,
            progress: None,
            shard: None,
        })
        .unwrap();
    assert_eq!(res.parameters, ["gear_ratio(joint_a)"]);
    for (row, n) in res.rows.iter().zip([5.0, 50.0]) {
        let a = row.sizing.as_ref().unwrap().joints[1]
            .actuator
            .clone()
            .unwrap();
        assert_eq!(a.ratio, n);
        let w = n * 0.2 * PI;
        assert!(
            (a.peak_speed.value - w).abs() < 1e-9 * w,
            "{} vs {w}",
            a.peak_speed.value
        );
    }
    // At N = 5 the joint drives the motor back (M12 < 0 < φ̇ on 0..0.5 s): the motor must
    // hold up to |M12|·0.8/5 ≈ 0.18 N·m, over its 0.1 N·m peak.
    assert_eq!(res.rows[0].status, kinetostat::sweep::RunStatus::Exceeded);
    assert_eq!(res.rows[1].status, kinetostat::sweep::RunStatus::Ok);
    // A sweep over the ratio of a joint without an actuator is refused, naming it.
    std::fs::write(
        dir.join("bad.toml"),
        "scenario = \"base.toml\"\n[[vary]]\nparameter = \"gear_ratio\"\njoint = \"joint_b\"\nvalues = [5.0]\n",
    )
    .unwrap();
    let e = kinetostat::sweep::SweepFile::read(&dir.join("bad.toml"))
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("joint \"joint_b\" has no actuator in the base scenario"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
