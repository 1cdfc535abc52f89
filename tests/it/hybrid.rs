//! Hybrid dynamics: a free (passive) joint carried by a prescribed one. The free joint moves
//! only through what the prescribed joint's motion does to it, the `−M_fk q̈_k` term of
//! `M_ff q̈_f = τ_f − D_f q̇_f − b_f − M_fk q̈_k` (../shared/PHYSICS.md, "Prescribed and free joints
//! together"). Every reference here is independent of the crate: a closed-form equation of
//! motion derived by hand (Lagrange) from the URDF numbers, integrated by the test's own RK4 at
//! a fine step, or a conservation law (the power balance).
//!
//! # How the simulation is expected to converge
//!
//! rapier integrates the free joints by semi-implicit Euler, `v_{n+1} = v_n + dt·a(t_n, q_n, v_n)`,
//! `q_{n+1} = q_n + dt·v_{n+1}` (src/dynamics/sim.rs: the prescribed joints enter with their laws'
//! accelerations at t_n and their secant velocities over the step): first order. A free joint's
//! reported velocity is `v_n`, within `O(dt)` of the true one at t_n, and its acceleration is
//! the dynamics' own at the reported state (src/dynamics/sim/explicit.rs); the reaction wrenches
//! are computed from them (inverse dynamics), so they converge with the state as `O(dt)`, and so
//! does the power balance. A passive joint's own actuation is its damping torque `−d·q̇` of the
//! reported state to rounding, whatever the step: that is asserted to rounding. Every other
//! check below runs at dt = 1e-3 and dt = 1e-4 and asserts:
//!
//! * **order**: the error shrinks at least 5-fold for the 10-fold smaller step. Order one gives
//!   10 asymptotically; 5 leaves room for the `O(dt²)` remainder still present at dt = 1e-3.
//!   (The bug this file was written for leaves errors that do not shrink at all.)
//! * **the a-priori bound**: err(dt) ≤ C·dt at both steps, with C computed before the run
//!   from the RK4 truth alone (`Solution::bounds`): semi-implicit Euler's one-step defects,
//!   `dt²/2·q̈` in position and `dt²/2·q⃛` in velocity, summed over the run without growth and
//!   doubled for the feedback through the state, then carried to each extracted quantity by the
//!   chain rule of its closed form. (A Gronwall bound, `dt·T·(max|q̈| + max|q⃛|/λ)·e^{λT}` with
//!   λ² the stiffness, would not assume that errors do not grow, but is useless here: for the
//!   double pendulum it is 2.3 rad at dt = 1e-4, for a swing of 0.5 rad, because a stable
//!   pendulum does not grow errors like e^{λT}.)
//!
//! Where the free joint's equation has no velocity term and its acceleration vanishes at t = 0
//! (the cart-pendulum: θ̈ = f(t, θ), θ(0) = 0, ẍ(0) = 0), semi-implicit Euler's positions are
//! those of Störmer–Verlet, `q_{n+1} − 2 q_n + q_{n−1} = dt² f(t_n, q_n)`, whose only first-order
//! defect, the first step's `dt²/2 · f(0)`, is zero: θ then converges as O(dt²) (measured: a
//! ratio of 100). The tests ask only for the first order the scheme guarantees in general.
//!
//! The RK4 references run at h = 1e-5 (ten sub-steps per sample of the fine run); RK4's global
//! error is `O(h⁴)`, near rounding here. Each reference is checked against a run at h = 2e-5:
//! the two must agree to 1e-12 (RK4's error at h = 2e-5 is 16 times that at 1e-5, so this bounds
//! the fine one by about 1e-13), below the smallest simulation error measured here (5e-9 rad,
//! the cart-pendulum at dt = 1e-4), so the reference's own error never matters.

use kinetostat::drive::motion::TimeFunction;
use kinetostat::drive::scenario::{Drive, Scenario};
use kinetostat::dynamics::sim::Simulation;
use kinetostat::model::Model;
use kinetostat::run::scenario_file::ScenarioFile;
use std::path::PathBuf;
use std::sync::Arc;

const G: f64 = 9.81;
const T_END: f64 = 1.0;
const DTS: [f64; 2] = [1e-3, 1e-4];
/// The fine step of the RK4 references, and the sample spacing they are stored at.
const RK4_SUBSTEPS: usize = 10;
const REF_SAMPLE: f64 = 1e-4;
/// The smallest error ratio between dt = 1e-3 and dt = 1e-4 accepted as first order.
const MIN_RATIO: f64 = 5.0;
/// Rounding of a passive joint's actuation, relative to the torque scale of its chain: one
/// Newton–Euler pass over a few links sums some tens of products, each within ε = 2.2e-16 of
/// its magnitude, and the accelerations come from one solve with the mass matrix (condition
/// number below 10² for these chains): 2.2e-16 · 10 · 10² ≈ 2e-13. Before the accelerations were
/// those of the reported state, the residue was 1e-4 to 1e-3 of the scale at dt = 1e-3.
const PASSIVE_ROUNDING: f64 = 2e-13;

fn robots() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots")
}

// ---------------------------------------------------------------------------------------------
// The test's own integrator.

/// The solution of `q̈ = acc(t, q, q̇)` by classic RK4, stored at `t_i = i·sample`, i = 0..=n:
/// position, velocity and the acceleration the equation gives there.
struct Solution {
    sample: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

impl Solution {
    fn rk4(
        acc: &dyn Fn(f64, f64, f64) -> f64,
        (q0, v0): (f64, f64),
        sample: f64,
        n: usize,
        substeps: usize,
    ) -> Solution {
        let h = sample / substeps as f64;
        let (mut q, mut v) = (q0, v0);
        let mut s = Solution {
            sample,
            q: vec![q0],
            qd: vec![v0],
            qdd: vec![acc(0.0, q0, v0)],
        };
        for i in 0..n {
            for k in 0..substeps {
                let t = i as f64 * sample + k as f64 * h;
                let (k1q, k1v) = (v, acc(t, q, v));
                let (k2q, k2v) = (
                    v + h / 2.0 * k1v,
                    acc(t + h / 2.0, q + h / 2.0 * k1q, v + h / 2.0 * k1v),
                );
                let (k3q, k3v) = (
                    v + h / 2.0 * k2v,
                    acc(t + h / 2.0, q + h / 2.0 * k2q, v + h / 2.0 * k2v),
                );
                let (k4q, k4v) = (v + h * k3v, acc(t + h, q + h * k3q, v + h * k3v));
                q += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
                v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            }
            let t = (i + 1) as f64 * sample;
            s.q.push(q);
            s.qd.push(v);
            s.qdd.push(acc(t, q, v));
        }
        s
    }

    /// The reference for an equation of motion over 0..T_END, after checking that halving the
    /// number of sub-steps changes it by less than 1e-10 (so its own error is negligible).
    fn reference(acc: &dyn Fn(f64, f64, f64) -> f64, y0: (f64, f64)) -> Solution {
        let n = (T_END / REF_SAMPLE).round() as usize;
        let fine = Solution::rk4(acc, y0, REF_SAMPLE, n, RK4_SUBSTEPS);
        let coarse = Solution::rk4(acc, y0, REF_SAMPLE, n, RK4_SUBSTEPS / 2);
        let diff = fine
            .q
            .iter()
            .zip(&coarse.q)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!("RK4 reference: h = 1e-5 vs 2e-5 differ by {diff:.3e} at most");
        assert!(diff < 1e-12, "RK4 reference not converged: {diff:.3e}");
        fine
    }

    /// The sample at time t (a multiple of the sample spacing).
    fn at(&self, t: f64) -> (f64, f64, f64) {
        let i = (t / self.sample).round() as usize;
        assert!(
            (i as f64 * self.sample - t).abs() < 1e-9 * self.sample.max(t),
            "t = {t} is not a reference sample"
        );
        (self.q[i], self.qd[i], self.qdd[i])
    }
}

// ---------------------------------------------------------------------------------------------
// Running the crate.

/// One instant of a run with one prescribed joint k and one free joint f.
#[derive(Clone, Copy, Debug)]
struct Sample {
    t: f64,
    /// Prescribed joint: position, velocity, actuation.
    qk: f64,
    vk: f64,
    tau_k: f64,
    /// Free joint: position, velocity, actuation.
    qf: f64,
    vf: f64,
    tau_f: f64,
}

fn simulate(model: Model, scenario: Scenario, prescribed: &str, free: &str) -> Vec<Sample> {
    let k = model.joint_index(prescribed).expect("prescribed joint");
    let f = model.joint_index(free).expect("free joint");
    let mut sim = Simulation::new(Arc::new(model), scenario).unwrap();
    let mut out = Vec::new();
    sim.run(|r| {
        out.push(Sample {
            t: r.time,
            qk: r.joints[k].position,
            vk: r.joints[k].velocity,
            tau_k: r.wrenches[k].actuation,
            qf: r.joints[f].position,
            vf: r.joints[f].velocity,
            tau_f: r.wrenches[f].actuation,
        });
        Ok(())
    })
    .unwrap();
    out
}

/// `model` with `prescribed` following `law` and `free` passive (no applied effort) from
/// (q0, v0), under gravity −Z, for T_END at step dt.
fn run_hybrid(
    model: Model,
    prescribed: &str,
    law: &str,
    free: &str,
    (q0, v0): (f64, f64),
    dt: f64,
) -> Vec<Sample> {
    let mut scenario = Scenario::hold_still(&model, dt, T_END);
    scenario.gravity = nalgebra::Vector3::new(0.0, 0.0, -G);
    scenario
        .set_drive(
            &model,
            prescribed,
            Drive::Prescribed(TimeFunction::parse(law, "hybrid test law").unwrap()),
        )
        .unwrap();
    scenario
        .set_drive(
            &model,
            free,
            Drive::Effort {
                effort: TimeFunction::constant(0.0),
                q0,
                v0,
            },
        )
        .unwrap();
    let samples = simulate(model, scenario, prescribed, free);
    assert_eq!(samples.len(), (T_END / dt).round() as usize + 1);
    samples
}

/// max over the run of |a(sample) − b(sample)|, and the time it occurs.
fn max_err(samples: &[Sample], err: impl Fn(&Sample) -> f64) -> (f64, f64) {
    samples
        .iter()
        .map(|s| (err(s).abs(), s.t))
        .fold((0.0, 0.0), |m, e| if e.0 > m.0 { e } else { m })
}

/// Prints and checks a pair of errors at dt = 1e-3, 1e-4: the order (module docs), and the
/// absolute a-priori bound `err(dt) ≤ c·dt` at both steps, `c` derived from the RK4 truth
/// before the run (see [`Solution::bounds`] and each caller).
fn check_convergence(what: &str, errs: [f64; 2], c: f64) {
    let ratio = errs[0] / errs[1];
    println!(
        "{what}: max error {:.3e} at dt = 1e-3, {:.3e} at dt = 1e-4, ratio {ratio:.2} \
         (a-priori bound C*dt: {:.3e}, {:.3e}; C = {c:.3e})",
        errs[0],
        errs[1],
        c * DTS[0],
        c * DTS[1],
    );
    assert!(
        ratio >= MIN_RATIO,
        "{what}: error {:.3e} -> {:.3e}, ratio {ratio:.2} < {MIN_RATIO}: not first order",
        errs[0],
        errs[1]
    );
    for (e, dt) in errs.into_iter().zip(DTS) {
        assert!(
            e <= c * dt,
            "{what}: error {e:.3e} at dt = {dt:e} above the a-priori bound C*dt = {:.3e} \
             (C = {c:.3e})",
            c * dt
        );
    }
}

/// The a-priori first-order constants of semi-implicit Euler on `q̈ = acc(t, q, q̇)`, from the
/// truth (`truth`, the RK4 solution) and a quantity `y = out(t, (q, q̇, q̈))` extracted from
/// the state as the crate does (inverse dynamics on the reported state and acceleration).
///
/// One step of semi-implicit Euler from the true state, `v₁ = v₀ + dt·a₀`, `q₁ = q₀ + dt·v₁`,
/// differs from the true solution by `dt²/2·q⃛` in velocity and `dt²/2·q̈` in position (Taylor).
/// Summed over the `T/dt` steps of the run without amplification (a stable pendulum does not
/// grow its errors; the module docs explain why the Gronwall factor is not used), with the
/// velocity error integrated into the position over `T`, and doubled for the part of the error
/// that the state feeds back through `acc` over the run:
///   `C_v = 2 · T/2 · max|q⃛|`,  `C_q = 2 · T/2 · (max|q̈| + T·max|q⃛|)`.
/// The reported acceleration is `acc(t_n, q_n, v_n)` exactly (src/dynamics/sim/explicit.rs), so its
/// error is `|∂acc/∂q|·e_q + |∂acc/∂q̇|·e_v`, and that of `y` follows by the chain rule:
///   `C_y = max_t (|∂y/∂q + ∂y/∂q̈ ∂acc/∂q|·C_q + |∂y/∂q̇ + ∂y/∂q̈ ∂acc/∂q̇|·C_v)`,
/// the partial derivatives by central differences (step 1e-6) along the truth.
struct Bounds {
    c_q: f64,
    c_v: f64,
    c_y: f64,
}

impl Solution {
    fn bounds(
        &self,
        acc: &dyn Fn(f64, f64, f64) -> f64,
        out: &dyn Fn(f64, (f64, f64, f64)) -> f64,
    ) -> Bounds {
        let max_qdd = self.qdd.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        let max_jerk = self
            .qdd
            .windows(3)
            .map(|w| ((w[2] - w[0]) / (2.0 * self.sample)).abs())
            .fold(0.0f64, f64::max);
        let c_v = 2.0 * T_END / 2.0 * max_jerk;
        let c_q = 2.0 * T_END / 2.0 * (max_qdd + T_END * max_jerk);
        let h = 1e-6;
        let mut c_y = 0.0f64;
        for i in 0..self.q.len() {
            let t = i as f64 * self.sample;
            let (q, v, a) = (self.q[i], self.qd[i], self.qdd[i]);
            let a_q = (acc(t, q + h, v) - acc(t, q - h, v)) / (2.0 * h);
            let a_v = (acc(t, q, v + h) - acc(t, q, v - h)) / (2.0 * h);
            let y_q = (out(t, (q + h, v, a)) - out(t, (q - h, v, a))) / (2.0 * h);
            let y_v = (out(t, (q, v + h, a)) - out(t, (q, v - h, a))) / (2.0 * h);
            let y_a = (out(t, (q, v, a + h)) - out(t, (q, v, a - h))) / (2.0 * h);
            c_y = c_y.max((y_q + y_a * a_q).abs() * c_q + (y_v + y_a * a_v).abs() * c_v);
        }
        Bounds { c_q, c_v, c_y }
    }
}

// ---------------------------------------------------------------------------------------------
// The cart-pendulum (robots/cart_pendulum.urdf).
//
// Bob at (x + l sin θ, −l cos θ) (the pivot's axis is −Y, so θ > 0 swings the bob towards +X).
// T = ½ (M + m) ẋ² + m l cos θ ẋ θ̇ + ½ (m l² + I) θ̇², V = −m g l cos θ. Lagrange:
//   θ:  (m l² + I) θ̈ = −m g l sin θ − m l ẍ cos θ
//   x:  F = (M + m) ẍ + m l (θ̈ cos θ − θ̇² sin θ)      (the cart motor's force along +X)

const CART_M: f64 = 2.0;
const BOB_M: f64 = 1.0;
const BOB_L: f64 = 0.5;
const BOB_I: f64 = 1e-6;
const CART_LAW: &str = "0.2*sin(3*t)";
/// θ(1 s) for x = 0.2 sin 3t, from rest, as published in ../shared/PHYSICS.md (3 digits).
const PUBLISHED_THETA_1S: f64 = 0.265;

fn cart_x(t: f64) -> (f64, f64, f64) {
    (
        0.2 * (3.0 * t).sin(),
        0.6 * (3.0 * t).cos(),
        -1.8 * (3.0 * t).sin(),
    )
}

fn cart_pendulum_acc(t: f64, th: f64, _thd: f64) -> f64 {
    let xdd = cart_x(t).2;
    (-BOB_M * G * BOB_L * th.sin() - BOB_M * BOB_L * xdd * th.cos())
        / (BOB_M * BOB_L * BOB_L + BOB_I)
}

fn cart_force(t: f64, (th, thd, thdd): (f64, f64, f64)) -> f64 {
    let xdd = cart_x(t).2;
    (CART_M + BOB_M) * xdd + BOB_M * BOB_L * (thdd * th.cos() - thd * thd * th.sin())
}

fn cart_model() -> Model {
    let path = robots().join("cart_pendulum.urdf");
    Model::from_urdf_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// (a) The cart-pendulum's swing θ(t) and the cart's motor force against the closed form.
#[test]
fn cart_pendulum_swing_and_cart_force() {
    let reference = Solution::reference(&cart_pendulum_acc, (0.0, 0.0));
    let theta_1s = reference.at(T_END).0;
    println!("RK4: theta(1 s) = {theta_1s:.6} rad (published {PUBLISHED_THETA_1S})");
    // The published value has three digits: it stands for 0.265 ± 0.0005.
    assert!(
        (theta_1s - PUBLISHED_THETA_1S).abs() <= 5e-4,
        "the closed form's theta(1 s) = {theta_1s} is not the published {PUBLISHED_THETA_1S}"
    );
    let bounds = reference.bounds(&cart_pendulum_acc, &cart_force);
    println!(
        "a-priori constants: C_q {:.4e} rad/s, C_v {:.4e} rad/s^2, C_F {:.4e} N/s",
        bounds.c_q, bounds.c_v, bounds.c_y
    );
    let (mut e_theta, mut e_force, mut e_pivot) = ([0.0; 2], [0.0; 2], [0.0; 2]);
    let mut theta_end = [0.0; 2];
    for (i, dt) in DTS.into_iter().enumerate() {
        let s = run_hybrid(cart_model(), "cart", CART_LAW, "pivot", (0.0, 0.0), dt);
        // The cart is prescribed: it is on its law (a sanity check of the set-up, not of the
        // dynamics).
        let (e_x, _) = max_err(&s, |s| s.qk - cart_x(s.t).0);
        let (e_v, _) = max_err(&s, |s| s.vk - cart_x(s.t).1);
        assert!(
            e_x < 1e-12 && e_v < 1e-12,
            "cart off its law: {e_x:e} m, {e_v:e} m/s"
        );
        let (et, at_t) = max_err(&s, |s| s.qf - reference.at(s.t).0);
        let (ef, at_f) = max_err(&s, |s| s.tau_k - cart_force(s.t, reference.at(s.t)));
        // The pivot is frictionless: its actuation (the moment the cart exerts on the bob
        // about the axis) is zero to rounding.
        let (ep, at_p) = max_err(&s, |s| s.tau_f);
        let last = s.last().unwrap();
        theta_end[i] = last.qf;
        println!(
            "dt = {dt:e}: max|theta err| {et:.3e} rad at t = {at_t:.4}, max|F err| {ef:.3e} N at \
             t = {at_f:.4}, max|pivot actuation| {ep:.3e} N*m at t = {at_p:.4}, theta(1 s) = {:.6}",
            last.qf
        );
        e_theta[i] = et;
        e_force[i] = ef;
        e_pivot[i] = ep;
    }
    check_convergence("cart-pendulum theta", e_theta, bounds.c_q);
    check_convergence("cart force F", e_force, bounds.c_y);
    // The pivot is frictionless and nothing drives it: its actuation is zero to rounding of
    // the bob's gravity moment m·g·l, at either step.
    let scale = BOB_M * G * BOB_L;
    for (e, dt) in e_pivot.into_iter().zip(DTS) {
        assert!(
            e <= PASSIVE_ROUNDING * scale,
            "pivot actuation {e:.3e} N*m at dt = {dt:e}, above rounding {:.3e}",
            PASSIVE_ROUNDING * scale
        );
    }
    // θ(1 s) at dt = 1e-4 is the published value within its three digits and the run's error.
    assert!(
        (theta_end[1] - PUBLISHED_THETA_1S).abs() <= 5e-4 + e_theta[1],
        "theta(1 s) = {} at dt = 1e-4, published {PUBLISHED_THETA_1S}",
        theta_end[1]
    );
}

// ---------------------------------------------------------------------------------------------
// A planar double pendulum, the first joint prescribed, the second free.
//
// robots/double_pendulum.urdf is spatial (its two axes are neither parallel to each other nor
// to a world axis), so it has no short closed form for the elbow alone; this variant keeps its
// masses (1.5 kg, 0.8 kg) on two parallel axes (+Y), with CoM offsets off the links' centre
// lines and inertial frames pitched about Y (which leaves the moment about Y equal to iyy).
//
// Angles about +Y; a rotation by φ about Y takes (x, z) to (x cos φ + z sin φ, −x sin φ + z cos φ).
// Shoulder at the origin, elbow at R(q1) d2, CoMs at R(q1) c1 and R(q1) d2 + R(q1 + q2) c2 (xz
// parts; the y offsets of the CoMs lie along the axes and change nothing). With
//   J1 = I1 + m1 |c1|², K2 = I2 + m2 |c2|²                       (I_i = the link's iyy)
//   h(q2) = d2 · R(q2) c2 = A cos q2 + B sin q2,  A = d2x c2x + d2z c2z,  B = d2x c2z − d2z c2x
// the kinetic energy is T = ½ M11 q̇1² + M12 q̇1 q̇2 + ½ M22 q̇2² with
//   M11 = J1 + m2 |d2|² + K2 + 2 m2 h,  M12 = K2 + m2 h,  M22 = K2,
// and V = g [m1 z_c1 + m2 z_c2], z_c1 = −c1x sin q1 + c1z cos q1,
// z_c2 = −d2x sin q1 + d2z cos q1 − c2x sin q12 + c2z cos q12 (q12 = q1 + q2). Lagrange, with
// the elbow's damping torque −d q̇2:
//   elbow:    K2 q̈2 = −(K2 + m2 h) q̈1 + m2 h' q̇1² − ∂V/∂q2 − d q̇2
//   shoulder: τ1 = M11 q̈1 + M12 q̈2 + m2 h' (2 q̇1 q̇2 + q̇2²) + ∂V/∂q1
// with h' = −A sin q2 + B cos q2, ∂V/∂q2 = −g m2 (c2x cos q12 + c2z sin q12),
// ∂V/∂q1 = −g [m1 (c1x cos q1 + c1z sin q1) + m2 (d2x cos q1 + d2z sin q1)] + ∂V/∂q2.

const M1: f64 = 1.5;
const C1: (f64, f64, f64) = (0.03, 0.02, -0.25);
const I1: f64 = 0.033;
const D2: (f64, f64, f64) = (0.02, 0.0, -0.5);
const M2: f64 = 0.8;
const C2: (f64, f64, f64) = (-0.04, -0.01, -0.2);
const I2: f64 = 0.011;
const SHOULDER_LAW: &str = "0.5*sin(2*t)";
const ELBOW_START: (f64, f64) = (0.3, 0.0);
/// The elbow's damping in the energy-balance variant (N·m·s/rad).
const ELBOW_DAMPING: f64 = 0.05;

fn shoulder(t: f64) -> (f64, f64, f64) {
    (
        0.5 * (2.0 * t).sin(),
        (2.0 * t).cos(),
        -2.0 * (2.0 * t).sin(),
    )
}

/// The planar double pendulum, the elbow damped by `damping` (none written when zero).
fn planar_double_pendulum(damping: f64) -> Model {
    let dynamics = if damping > 0.0 {
        format!(r#"<dynamics damping="{damping}"/>"#)
    } else {
        String::new()
    };
    let (c1, d2, c2) = (C1, D2, C2);
    let urdf = format!(
        r#"<?xml version="1.0"?>
<robot name="planar_double_pendulum">
  <link name="world"/>
  <joint name="shoulder" type="revolute">
    <parent link="world"/><child link="upper_arm"/>
    <origin xyz="0 0 2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.3" upper="6.3" effort="100" velocity="20"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="{} {} {}" rpy="0 0.2 0"/>
      <mass value="{M1}"/>
      <inertia ixx="0.032" ixy="0" ixz="0" iyy="{I1}" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/>
    <origin xyz="{} {} {}" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.3" upper="6.3" effort="100" velocity="20"/>
    {dynamics}
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="{} {} {}" rpy="0 -0.3 0"/>
      <mass value="{M2}"/>
      <inertia ixx="0.012" ixy="0" ixz="0" iyy="{I2}" iyz="0" izz="0.002"/>
    </inertial>
  </link>
</robot>
"#,
        c1.0, c1.1, c1.2, d2.0, d2.1, d2.2, c2.0, c2.1, c2.2
    );
    Model::from_urdf_str(&urdf, "planar double pendulum (tests/it/hybrid.rs)").unwrap()
}

/// The closed form's pieces at (q1, q2): (M11, M12, M22, h', ∂V/∂q1, ∂V/∂q2).
fn planar_terms(q1: f64, q2: f64) -> (f64, f64, f64, f64, f64, f64) {
    let j1 = I1 + M1 * (C1.0 * C1.0 + C1.2 * C1.2);
    let k2 = I2 + M2 * (C2.0 * C2.0 + C2.2 * C2.2);
    let d2sq = D2.0 * D2.0 + D2.2 * D2.2;
    let a = D2.0 * C2.0 + D2.2 * C2.2;
    let b = D2.0 * C2.2 - D2.2 * C2.0;
    let h = a * q2.cos() + b * q2.sin();
    let hp = -a * q2.sin() + b * q2.cos();
    let q12 = q1 + q2;
    let dv2 = -G * M2 * (C2.0 * q12.cos() + C2.2 * q12.sin());
    let dv1 = -G
        * (M1 * (C1.0 * q1.cos() + C1.2 * q1.sin()) + M2 * (D2.0 * q1.cos() + D2.2 * q1.sin()))
        + dv2;
    let m11 = j1 + M2 * d2sq + k2 + 2.0 * M2 * h;
    let m12 = k2 + M2 * h;
    (m11, m12, k2, hp, dv1, dv2)
}

/// The elbow's acceleration, the shoulder on its law.
fn elbow_acc(damping: f64) -> impl Fn(f64, f64, f64) -> f64 {
    move |t, q2, q2d| {
        let (q1, q1d, q1dd) = shoulder(t);
        let (_, m12, m22, hp, _, dv2) = planar_terms(q1, q2);
        (-m12 * q1dd + M2 * hp * q1d * q1d - dv2 - damping * q2d) / m22
    }
}

/// The shoulder's motor torque.
fn shoulder_torque(t: f64, (q2, q2d, q2dd): (f64, f64, f64)) -> f64 {
    let (q1, q1d, q1dd) = shoulder(t);
    let (m11, m12, _, hp, dv1, _) = planar_terms(q1, q2);
    m11 * q1dd + m12 * q2dd + M2 * hp * (2.0 * q1d * q2d + q2d * q2d) + dv1
}

/// Kinetic plus potential energy (V = 0 with both joints at zero), from the closed form.
fn planar_energy(q1: f64, q1d: f64, q2: f64, q2d: f64) -> f64 {
    let (m11, m12, m22, _, _, _) = planar_terms(q1, q2);
    let kinetic = 0.5 * m11 * q1d * q1d + m12 * q1d * q2d + 0.5 * m22 * q2d * q2d;
    let q12 = q1 + q2;
    let z1 = -C1.0 * q1.sin() + C1.2 * q1.cos();
    let z2 = -D2.0 * q1.sin() + D2.2 * q1.cos() - C2.0 * q12.sin() + C2.2 * q12.cos();
    kinetic + G * (M1 * (z1 - C1.2) + M2 * (z2 - D2.2 - C2.2))
}

/// (b) The double pendulum's elbow, free, under the prescribed shoulder: its angle and the
/// shoulder's torque against the closed form.
#[test]
fn double_pendulum_free_elbow_under_prescribed_shoulder() {
    let acc = elbow_acc(0.0);
    let reference = Solution::reference(&acc, ELBOW_START);
    let bounds = reference.bounds(&acc, &shoulder_torque);
    let (mut e_q, mut e_tau, mut e_elbow) = ([0.0; 2], [0.0; 2], [0.0; 2]);
    for (i, dt) in DTS.into_iter().enumerate() {
        let s = run_hybrid(
            planar_double_pendulum(0.0),
            "shoulder",
            SHOULDER_LAW,
            "elbow",
            ELBOW_START,
            dt,
        );
        let (eq, at_q) = max_err(&s, |s| s.qf - reference.at(s.t).0);
        let (et, at_t) = max_err(&s, |s| s.tau_k - shoulder_torque(s.t, reference.at(s.t)));
        let (ee, at_e) = max_err(&s, |s| s.tau_f);
        println!(
            "dt = {dt:e}: max|q2 err| {eq:.3e} rad at t = {at_q:.4}, max|tau1 err| {et:.3e} N*m at \
             t = {at_t:.4}, max|elbow actuation| {ee:.3e} N*m at t = {at_e:.4}, q2(1 s) = {:.6} \
             (RK4 {:.6})",
            s.last().unwrap().qf,
            reference.at(T_END).0
        );
        e_q[i] = eq;
        e_tau[i] = et;
        e_elbow[i] = ee;
    }
    check_convergence("double pendulum q2", e_q, bounds.c_q);
    check_convergence("shoulder torque tau1", e_tau, bounds.c_y);
    // The elbow is free and undamped: its actuation is zero to rounding of the chain's
    // gravity moment, at either step.
    let scale = G * (M1 * 0.25 + M2 * 0.7);
    for (e, dt) in e_elbow.into_iter().zip(DTS) {
        assert!(
            e <= PASSIVE_ROUNDING * scale,
            "elbow actuation {e:.3e} N*m at dt = {dt:e}, above rounding {:.3e}",
            PASSIVE_ROUNDING * scale
        );
    }
}

/// The damped planar double pendulum's runs at both steps.
fn damped_runs() -> [Vec<Sample>; 2] {
    DTS.map(|dt| {
        run_hybrid(
            planar_double_pendulum(ELBOW_DAMPING),
            "shoulder",
            SHOULDER_LAW,
            "elbow",
            ELBOW_START,
            dt,
        )
    })
}

/// Trapezoidal ∫ f dt over the samples.
fn trapezoid(s: &[Sample], f: impl Fn(&Sample) -> f64) -> f64 {
    s.windows(2)
        .map(|w| 0.5 * (w[1].t - w[0].t) * (f(&w[0]) + f(&w[1])))
        .sum()
}

/// (c) Energy balance under a prescribed shoulder with a damped free elbow:
/// ∫ τ1 q̇1 dt = ΔE + ∫ d q̇2² dt. The energy is the closed form's, from the URDF numbers, on the
/// simulated state at the two ends; the shoulder's velocity is its law's. The residual is the
/// integrator's O(dt) energy error (semi-implicit Euler is first order in a driven,
/// dissipative system), plus the trapezoid's O(dt²).
#[test]
fn energy_balance_of_a_driven_damped_chain() {
    let mut rel = [0.0; 2];
    let mut scale_fine = f64::INFINITY;
    for (i, s) in damped_runs().iter().enumerate() {
        let work = trapezoid(s, |s| s.tau_k * s.vk);
        let scale = trapezoid(s, |s| (s.tau_k * s.vk).abs());
        let dissipated = trapezoid(s, |s| ELBOW_DAMPING * s.vf * s.vf);
        let (a, b) = (s.first().unwrap(), s.last().unwrap());
        let de = planar_energy(b.qk, b.vk, b.qf, b.vf) - planar_energy(a.qk, a.vk, a.qf, a.vf);
        let residual = work - de - dissipated;
        rel[i] = residual.abs() / scale;
        scale_fine = scale_fine.min(scale);
        println!(
            "dt = {:e}: work {work:.6} J, dE {de:.6} J, dissipated {dissipated:.6} J, residual \
             {residual:.3e} J = {:.3e} of int|tau1 qd1| dt = {scale:.6} J",
            DTS[i], rel[i]
        );
        assert!(dissipated > 0.0 && scale > 0.0);
    }
    check_convergence("energy residual (relative)", rel, energy_bound(scale_fine));
}

/// The a-priori constant of the energy residual, relative to `scale` (the smallest
/// ∫|τ1 q̇1| dt of the runs). The residual `W − ΔE − D` is zero on the truth; on the run each
/// term is off by its state's first-order error ([`Solution::bounds`]):
/// * the work `∫ τ1 q̇1 dt` (q̇1 is the law's, exact) by at most `T · max|q̇1| · C_τ`;
/// * ΔE (exact at t = 0) by `max|∂E/∂q2| · C_q + max|∂E/∂q̇2| · C_v` at the end;
/// * the dissipation `∫ d q̇2² dt` by `2 d · T · max|q̇2| · C_v`;
/// * the trapezoid on the work, `T·dt²/12·max|P̈|` (P = τ1 q̇1), which is `≤ (T·1e-3/12·max|P̈|)·dt`
///   at both steps.
///
/// All per unit dt. Evaluated along the damped elbow's RK4 truth.
fn energy_bound(scale: f64) -> f64 {
    let acc = elbow_acc(ELBOW_DAMPING);
    let truth = Solution::reference(&acc, ELBOW_START);
    let b = truth.bounds(&acc, &shoulder_torque);
    let h = 1e-6;
    let (mut qd1, mut qd2, mut e_q, mut e_v) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut power = Vec::with_capacity(truth.q.len());
    for i in 0..truth.q.len() {
        let t = i as f64 * truth.sample;
        let (q1, v1, _) = shoulder(t);
        let (q2, v2, a2) = (truth.q[i], truth.qd[i], truth.qdd[i]);
        qd1 = qd1.max(v1.abs());
        qd2 = qd2.max(v2.abs());
        e_q = e_q.max(
            ((planar_energy(q1, v1, q2 + h, v2) - planar_energy(q1, v1, q2 - h, v2)) / (2.0 * h))
                .abs(),
        );
        e_v = e_v.max(
            ((planar_energy(q1, v1, q2, v2 + h) - planar_energy(q1, v1, q2, v2 - h)) / (2.0 * h))
                .abs(),
        );
        power.push(shoulder_torque(t, (q2, v2, a2)) * v1);
    }
    let p_dd = power
        .windows(3)
        .map(|w| ((w[2] - 2.0 * w[1] + w[0]) / (truth.sample * truth.sample)).abs())
        .fold(0.0f64, f64::max);
    let c = T_END * qd1 * b.c_y
        + e_q * b.c_q
        + e_v * b.c_v
        + 2.0 * ELBOW_DAMPING * T_END * qd2 * b.c_v
        + T_END * DTS[0] / 12.0 * p_dd;
    c / scale
}

/// (d) The damped elbow's actuation (what the upper arm exerts on the forearm about the axis)
/// is its damping torque −d q̇2 of the reported state, to rounding, at either step (rapier's
/// implicit damping acts on the step's end velocity; the reported acceleration is the state's
/// own, src/dynamics/sim/explicit.rs).
#[test]
fn passive_joint_actuation_is_its_damping() {
    let mut errs = [0.0; 2];
    for (i, s) in damped_runs().iter().enumerate() {
        let (e, at) = max_err(s, |s| s.tau_f + ELBOW_DAMPING * s.vf);
        let peak = s
            .iter()
            .map(|s| (ELBOW_DAMPING * s.vf).abs())
            .fold(0.0, f64::max);
        println!(
            "dt = {:e}: max|elbow actuation + d qd2| {e:.3e} N*m at t = {at:.4} (max|d qd2| \
             {peak:.3e})",
            DTS[i]
        );
        errs[i] = e;
    }
    let scale = G * (M1 * 0.25 + M2 * 0.7);
    for (e, dt) in errs.into_iter().zip(DTS) {
        assert!(
            e <= PASSIVE_ROUNDING * scale,
            "damped elbow: |actuation + d qd2| {e:.3e} N*m at dt = {dt:e}, above rounding {:.3e}",
            PASSIVE_ROUNDING * scale
        );
    }
}

/// (e) robots/cart_pendulum.toml loads and runs through the scenario-file reader, and ends at
/// the closed form's θ(1 s) within the a-priori first-order bound `C_q·dt` of its step
/// ([`Solution::bounds`], from the RK4 truth); and, as an order check (not a bound), its error
/// at the file's step is at most a fifth of the same file's at dt = 1e-3 (the module docs'
/// order criterion, a tenth of the step giving at least a fifth of the error).
#[test]
fn cart_pendulum_scenario_file() {
    let path = robots().join("cart_pendulum.toml");
    let reference = Solution::reference(&cart_pendulum_acc, (0.0, 0.0));
    let theta_1s = reference.at(T_END).0;
    let run = |dt: Option<f64>| {
        let f = ScenarioFile::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut scenario = f.scenario;
        if let Some(dt) = dt {
            scenario.dt = dt;
        }
        assert!(matches!(
            scenario.drives[f.model.joint_index("cart").unwrap()],
            Drive::Prescribed(_)
        ));
        assert!(matches!(
            scenario.drives[f.model.joint_index("pivot").unwrap()],
            Drive::Effort { q0, v0, .. } if q0 == 0.0 && v0 == 0.0
        ));
        let dt = scenario.dt;
        assert_eq!(scenario.duration, T_END);
        let s = simulate(f.model, scenario, "cart", "pivot");
        let last = *s.last().unwrap();
        assert!((last.t - T_END).abs() < 1e-9, "ends at {}", last.t);
        (dt, last.qf)
    };
    let (dt, theta) = run(None);
    assert_eq!(dt, 1e-4, "the file's step");
    let (_, theta_coarse) = run(Some(1e-3));
    let err = (theta - theta_1s).abs();
    let err_coarse = (theta_coarse - theta_1s).abs();
    let bound = reference.bounds(&cart_pendulum_acc, &cart_force).c_q * dt;
    println!(
        "{}: theta(1 s) = {theta:.6} rad at dt = {dt:e}, RK4 {theta_1s:.6}, error {err:.3e} \
         (at dt = 1e-3: {err_coarse:.3e}; a-priori bound C_q*dt = {bound:.3e})",
        path.display()
    );
    assert!(
        err <= bound,
        "theta(1 s) = {theta} vs {theta_1s}: error {err:.3e} over the a-priori bound {bound:.3e}"
    );
    assert!(
        err <= err_coarse / MIN_RATIO,
        "theta(1 s): error {err:.3e} at dt = {dt:e}, {err_coarse:.3e} at 1e-3: not first order"
    );
}

/// A free joint carrying a link whose tensor has a negative principal moment is refused (its
/// mass matrix can be indefinite); the same link behind prescribed joints only is run (its
/// wrenches are Newton–Euler's, defined for any tensor), and `--repair-inertia`'s model runs
/// free.
#[test]
fn a_free_joint_carrying_a_negative_principal_moment_is_refused_unless_repaired() {
    use kinetostat::model::{InertiaPolicy, LoadOptions};
    let text = std::fs::read_to_string(robots().join("cart_pendulum.urdf")).unwrap();
    let bad = r#"<inertia ixx="1e-6" ixy="0" ixz="0" iyy="-1e-6" iyz="0" izz="1e-6"/>"#;
    let text = text.replacen(
        r#"<inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>"#,
        bad,
        1,
    );
    assert!(text.contains(bad), "the bob's tensor was replaced");
    let free_pivot = |model: &Model| {
        let mut s = Scenario::hold_still(model, 1e-3, 0.01);
        s.set_drive(
            model,
            "pivot",
            Drive::Effort {
                effort: TimeFunction::constant(0.0),
                q0: 0.1,
                v0: 0.0,
            },
        )
        .unwrap();
        s
    };
    let model = Model::from_urdf_str(&text, "negative_bob.urdf").unwrap();
    let err = Simulation::new(Arc::new(model.clone()), free_pivot(&model))
        .err()
        .expect("a free joint carrying a negative moment is refused")
        .to_string();
    for want in [
        "\"pivot\"",
        "\"bob\"",
        "negative principal moment",
        "--repair-inertia",
    ] {
        assert!(err.contains(want), "{want:?} not in: {err}");
    }
    // Prescribed only: runs.
    let held = Scenario::hold_still(&model, 1e-3, 0.01);
    Simulation::new(Arc::new(model), held).expect("prescribed joints carry any tensor");
    // Repaired: runs free.
    let repair = LoadOptions {
        inertia: InertiaPolicy::Repair,
    };
    let model = Model::from_urdf_str_with(&text, "negative_bob.urdf", &repair).unwrap();
    Simulation::new(Arc::new(model.clone()), free_pivot(&model)).expect("the repaired bob swings");
}
