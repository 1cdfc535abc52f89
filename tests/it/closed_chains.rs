//! Closed kinematic chains (issue 22): the slider-crank, the crank-rocker four-bar and the
//! palletizer's parallelogram arm of `robots/`, each a URDF tree cut open at one pin plus a
//! `[[closures]]` entry, against closed forms derived in this file, by hand, from the URDF
//! numbers. Nothing here reads the simulator's solver, and no test compares against the
//! program's own earlier output.
//!
//! # The references
//!
//! All three mechanisms move in the world XY plane (Y up, gravity −Y in the plane, every axis
//! +Z), so their determinate loads are those of the planar Newton–Euler equations. Each body's
//! planar motion is closed-form in the drivers' laws (θ, θ̇, θ̈ are the laws' own derivatives,
//! taken by hand here):
//!
//! * **slider-crank** (crank r, rod l, piston on the X axis through the crank pivot): the rod's
//!   angle `φ = −asin(r sin θ / l)`, the wrist pin `x = r cos θ + l cos φ
//!   = r cos θ + √(l² − r² sin² θ)`; from `r sin θ + l sin φ = 0` differentiated once and twice,
//!   `φ̇ = −r θ̇ cos θ / (l cos φ)`, `φ̈ = (r θ̇² sin θ − r θ̈ cos θ + l φ̇² sin φ) / (l cos φ)`,
//!   `ẋ = −r θ̇ sin θ − l φ̇ sin φ`, `ẍ = −r θ̈ sin θ − r θ̇² cos θ − l φ̈ sin φ − l φ̇² cos φ`.
//!   Loads by the textbook's sequential elimination (piston, then rod, then crank; see
//!   [`sc_loads`]).
//! * **four-bar** (ground d, crank a, coupler b, rocker c; loop `a e^{iθ2} + b e^{iθ3} −
//!   c e^{iθ4} − d = 0`): θ4 and θ3 by Freudenstein's equation in half-angle form (the open
//!   branch), the rates from the loop differentiated once and twice (two 2×2 solves by Cramer's
//!   rule); the loads by the matrix method: the nine planar equations of the three moving links
//!   (two force and one moment balance each, about the centres of mass) in the nine unknowns
//!   (four pin forces and the input torque), one Gaussian elimination per step ([`planar_solve`]).
//! * **parallelogram arm**: the forearm and the tool keep the drive lever's angle ψ, the rod the
//!   upper arm's angle θ1 (exactly, by the parallelogram); the rod's pin force from two moment
//!   balances, of the forearm with the tool about the elbow and of the rod about its lever pin
//!   ([`pa_loads`]), then every other load by force and moment balances.
//!
//! Each closed form is checked by itself first (`closed_form_*` tests): its rates against finite
//! differences of its positions, its loads against a second method (the slider-crank's and the
//! parallelogram's sequential forms against the matrix method, the four-bar's matrix against a
//! sequential elimination, Freudenstein against the intersection of two circles), and its poses
//! against the URDF: the model's forward kinematics at the closed-form joint positions closes
//! every loop at the closure frames of the scenario files.
//!
//! # What is compared
//!
//! A planar loop of revolutes (and a prismatic) is over-constrained in 3-D: three constraints are
//! redundant and the out-of-plane reactions (force z, torque x and y) are statically
//! indeterminate; the simulator reports a minimum-norm choice of them. Only the determinate part
//! is compared: the drivers' torques about their axes and every pin's in-plane force (and the
//! slider's and the weld's in-plane moment). The out-of-plane part is checked through the
//! mobility report only.
//!
//! The power balance `Σ_drivers actuation · q̇ = d/dt (T + V)` (no external loads here) holds
//! whatever the indeterminate part (the reactions of ideal joints do no work). `dT/dt = Σ m v_c ·
//! a_c + ω · (I_w α + ω × I_w ω)` and `dV/dt = −Σ m g · v_c` are computed from the link poses of
//! the model's forward kinematics at the *reported* joint positions and from link twists and
//! their rates that this file derives itself from the reported q, q̇, q̈ and the joints' axes and
//! origins ([`link_motions`], checked against finite differences of the poses).

use kinetostat::dynamics::sim::Simulation;
use kinetostat::dynamics::wrench::JointWrench;
use kinetostat::model::{JointKind, Model};
use kinetostat::run::scenario_file::{RobotSource, ScenarioFile};
use nalgebra::{Isometry3, Vector2, Vector3};
use std::f64::consts::PI;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Gravity's magnitude in all three scenarios (m/s²), along −Y.
const G: f64 = 9.81;

/// The simulated determinate loads and kinematics against the closed forms, relative to the
/// run's largest magnitude of each quantity. Both sides are exact up to rounding: the
/// simulator's loop positions are Newton-converged (to 1e-12 in the residual, which with these
/// loops' smallest Jacobian singular values of about 0.1–0.2 m moves an angle by at most
/// ~1e-11 rad, and Newton's quadratic convergence usually lands far below), its rates solve the
/// constraint Jacobian exactly, and its wrenches come from one linear solve over a handful of
/// bodies (condition numbers of 10²–10³: rounding of ~1e-13 relative). The closed forms are
/// a few dozen floating-point operations each (~1e-15). 1e-10 leaves a factor of 10 over the
/// worst of these and is still eight orders below any modelling error (a wrong inertia, a
/// missing term, a wrong sign gives 1e-3 to 1).
const REL_TOL: f64 = 1e-10;

/// The loop joints' reported positions (rad or m) against the closed form: Newton's 1e-12 m
/// residual divided by the smallest Jacobian singular value (≥ 0.1 m here) is 1e-11; 1e-10
/// leaves a factor of 10.
const POS_TOL: f64 = 1e-10;

/// The tool's orientation over the parallelogram arm's run (rad): the bound. The tool's
/// angle is θ1 + q_elbow, with q_elbow = −θ1 from the loop solve: its error is the loop
/// solve's, which Newton's last (quadratically converging) iteration puts at rounding, ~1e-15.
const TOOL_LEVEL_TOL: f64 = 1e-12;

/// The closures' position residual the simulator reports, against its stated convergence of
/// Newton on the loop equations (issue 22, point 2).
const RESIDUAL_TOL: f64 = 1e-12;

fn robots() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots")
}

// ---------------------------------------------------------------------------------------------
// Planar mechanics.

type V2 = Vector2<f64>;

fn v2(x: f64, y: f64) -> V2 {
    V2::new(x, y)
}

/// `v` turned by `angle` (rad) about +Z.
fn rot(angle: f64, v: V2) -> V2 {
    let (s, c) = angle.sin_cos();
    v2(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// ẑ × v.
fn perp(v: V2) -> V2 {
    v2(-v.y, v.x)
}

/// The Z component of a × b.
fn cross(a: V2, b: V2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Gravity in the plane: (0, −9.81) m/s².
fn gravity2() -> V2 {
    v2(0.0, -G)
}

/// An angle difference brought into (−π, π]: continuous joints may report their angle modulo 2π.
fn wrap(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w == -PI { PI } else { w }
}

/// A rigid body's planar mass properties: mass (kg), CoM in its frame (m), moment of inertia
/// about the CoM about Z (kg·m²). The other inertia components never enter the in-plane loads:
/// for ω = ω ẑ, (I α + ω × I ω)_z = I_zz α.
#[derive(Clone, Copy, Debug)]
struct Body2 {
    m: f64,
    c: [f64; 2],
    izz: f64,
}

impl Body2 {
    fn com(&self) -> V2 {
        v2(self.c[0], self.c[1])
    }
}

/// A body's planar motion: the angle of its frame from +X and its rates, and its frame origin
/// with its velocity and acceleration.
#[derive(Clone, Copy, Debug)]
struct Motion2 {
    th: f64,
    w: f64,
    al: f64,
    o: V2,
    vo: V2,
    ao: V2,
}

impl Motion2 {
    /// A body turning about a fixed point `o`.
    fn about(o: V2, (th, w, al): (f64, f64, f64)) -> Motion2 {
        Motion2 {
            th,
            w,
            al,
            o,
            vo: V2::zeros(),
            ao: V2::zeros(),
        }
    }

    /// The world position of the point `p` of the body's frame.
    fn point(&self, p: V2) -> V2 {
        self.o + rot(self.th, p)
    }

    fn vel(&self, p: V2) -> V2 {
        self.vo + perp(rot(self.th, p)) * self.w
    }

    fn acc(&self, p: V2) -> V2 {
        let d = rot(self.th, p);
        self.ao + perp(d) * self.al - d * (self.w * self.w)
    }

    /// A body pinned to this one at its point `p`, with its own angle and rates.
    fn carry(&self, p: V2, (th, w, al): (f64, f64, f64)) -> Motion2 {
        Motion2 {
            th,
            w,
            al,
            o: self.point(p),
            vo: self.vel(p),
            ao: self.acc(p),
        }
    }
}

/// What the rest of the mechanism must exert on a body for its motion under gravity: the
/// resultant force `m (a_c − g)` and the resultant moment about the point `x`,
/// `I α + (c − x) × m (a_c − g)`.
fn demand(b: &Body2, s: &Motion2, x: V2) -> (V2, f64) {
    let f = (s.acc(b.com()) - gravity2()) * b.m;
    (f, b.izz * s.al + cross(s.point(b.com()) - x, f))
}

/// What a planar joint transmits: its unknowns.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Carries {
    /// A passive pin: Fx, Fy.
    Pin,
    /// A driven revolute or a weld: Fx, Fy and the moment Mz.
    PinAndMoment,
    /// A passive slider along X: Fy and Mz (no force along its axis).
    SliderX,
}

/// A planar joint between `parent` (None: the ground) and `child`, at the world point `at`.
#[derive(Clone, Copy, Debug)]
struct Joint2 {
    parent: Option<usize>,
    child: usize,
    at: V2,
    carries: Carries,
}

/// The matrix method: the 3 n planar Newton–Euler equations of n moving bodies (force x, force y,
/// moment about the CoM) in the joints' unknowns, solved by Gaussian elimination with partial
/// pivoting. Returns per joint the force on its child and the moment about `at` (zero where the
/// joint carries none).
fn planar_solve(bodies: &[(Body2, Motion2)], joints: &[Joint2]) -> Vec<(V2, f64)> {
    let n = 3 * bodies.len();
    // Columns of each joint's unknowns: (Fx, Fy, Mz), None where it carries no such component.
    let mut cols = Vec::new();
    let mut next = 0;
    for j in joints {
        let mut take = |yes: bool| {
            yes.then(|| {
                next += 1;
                next - 1
            })
        };
        let fx = take(j.carries != Carries::SliderX);
        let fy = take(true);
        let mz = take(j.carries != Carries::Pin);
        cols.push([fx, fy, mz]);
    }
    assert_eq!(next, n, "the planar system is not square");
    let mut a = vec![vec![0.0; n + 1]; n];
    for (k, (b, s)) in bodies.iter().enumerate() {
        let c = s.point(b.com());
        let f = (s.acc(b.com()) - gravity2()) * b.m;
        a[3 * k][n] = f.x;
        a[3 * k + 1][n] = f.y;
        a[3 * k + 2][n] = b.izz * s.al;
    }
    for (j, col) in joints.iter().zip(&cols) {
        let mut on = |k: usize, sign: f64| {
            let r = j.at - bodies[k].1.point(bodies[k].0.com());
            if let Some(cx) = col[0] {
                a[3 * k][cx] += sign;
                a[3 * k + 2][cx] += -sign * r.y;
            }
            if let Some(cy) = col[1] {
                a[3 * k + 1][cy] += sign;
                a[3 * k + 2][cy] += sign * r.x;
            }
            if let Some(cm) = col[2] {
                a[3 * k + 2][cm] += sign;
            }
        };
        on(j.child, 1.0);
        if let Some(p) = j.parent {
            on(p, -1.0);
        }
    }
    let x = gauss(a);
    cols.iter()
        .map(|c| {
            let get = |i: Option<usize>| i.map_or(0.0, |i| x[i]);
            (v2(get(c[0]), get(c[1])), get(c[2]))
        })
        .collect()
}

/// Solves the augmented n × (n + 1) system by Gaussian elimination with partial pivoting.
fn gauss(mut a: Vec<Vec<f64>>) -> Vec<f64> {
    let n = a.len();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .unwrap();
        a.swap(k, p);
        assert!(a[k][k].abs() > 1e-12, "singular planar system");
        for i in k + 1..n {
            let f = a[i][k] / a[k][k];
            if f != 0.0 {
                let pivot_row = a[k].clone();
                for (x, y) in a[i].iter_mut().zip(&pivot_row).skip(k) {
                    *x -= f * y;
                }
            }
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| a[k][j] * x[j]).sum();
        x[k] = (a[k][n] - s) / a[k][k];
    }
    x
}

// ---------------------------------------------------------------------------------------------
// The slider-crank (robots/slider_crank.urdf).

const SC_R: f64 = 0.05;
const SC_L: f64 = 0.2;
const SC_CRANK: Body2 = Body2 {
    m: 1.2,
    c: [-0.012, 0.004],
    izz: 1.9e-3,
};
const SC_ROD: Body2 = Body2 {
    m: 0.6,
    c: [0.07, 0.006],
    izz: 2.45e-3,
};
const SC_PISTON: Body2 = Body2 {
    m: 0.4,
    c: [0.008, -0.003],
    izz: 4e-4,
};

/// The slider-crank's closed-form kinematics at crank angle θ and its rates.
#[derive(Clone, Copy, Debug)]
struct ScKin {
    th: (f64, f64, f64),
    phi: (f64, f64, f64),
    x: (f64, f64, f64),
}

fn sc_kinematics(th: (f64, f64, f64)) -> ScKin {
    let (t, td, tdd) = th;
    let (r, l) = (SC_R, SC_L);
    let (st, ct) = t.sin_cos();
    let s = r * st / l;
    let phi = -s.asin();
    let (sp, cp) = (-s, (1.0 - s * s).sqrt());
    let phid = -r * td * ct / (l * cp);
    let phidd = (r * td * td * st - r * tdd * ct + l * phid * phid * sp) / (l * cp);
    let x = r * ct + (l * l - r * r * st * st).sqrt();
    let xd = -r * td * st - l * phid * sp;
    let xdd = -r * tdd * st - r * td * td * ct - l * phidd * sp - l * phid * phid * cp;
    ScKin {
        th,
        phi: (phi, phid, phidd),
        x: (x, xd, xdd),
    }
}

/// The planar motions of crank, rod and piston (their URDF frames: crank at O turned θ, rod at
/// the crank pin A turned φ, piston at the wrist pin B, not turning).
fn sc_motions(k: &ScKin) -> [Motion2; 3] {
    let crank = Motion2::about(V2::zeros(), k.th);
    let rod = crank.carry(v2(SC_R, 0.0), k.phi);
    let piston = Motion2 {
        th: 0.0,
        w: 0.0,
        al: 0.0,
        o: v2(k.x.0, 0.0),
        vo: v2(k.x.1, 0.0),
        ao: v2(k.x.2, 0.0),
    };
    [crank, rod, piston]
}

/// The slider-crank's determinate loads, each what the first-named body exerts on the second.
#[derive(Clone, Copy, Debug)]
struct ScLoads {
    /// The crank torque (N·m about +Z).
    tau: f64,
    /// Ground on crank at O.
    f01: V2,
    /// Crank on rod at the crank pin A.
    f12: V2,
    /// Rod on piston at the wrist pin B.
    f23: V2,
    /// Cylinder wall on piston, at B: (0, N), no force along the (frictionless, passive) slider.
    f03: V2,
    /// The wall's moment on the piston about B (N·m about +Z).
    m03: f64,
}

/// The textbook's sequential elimination. Piston: the slider carries nothing along X, so the
/// rod's pin force has `F23x = m3 (a3 − g)_x`; the wall's normal force and moment follow from the
/// piston's y-balance and its moment about B. Rod: its moment about A, where the crank pin
/// carries no moment, `(B − A) × (−F23) = M2_A`, gives `F23y`; its force balance gives F12.
/// Crank: its force balance gives F01, its moment about O the torque `τ = M1_O + A × F12`.
fn sc_loads(k: &ScKin) -> ScLoads {
    let [crank, rod, piston] = sc_motions(k);
    let a = crank.point(v2(SC_R, 0.0));
    let b = piston.o;
    let (f3, m3_b) = demand(&SC_PISTON, &piston, b);
    let (f2, m2_a) = demand(&SC_ROD, &rod, a);
    let (f1, m1_o) = demand(&SC_CRANK, &crank, V2::zeros());
    let ab = b - a;
    let f23x = f3.x;
    let f23y = (ab.y * f23x - m2_a) / ab.x;
    let f23 = v2(f23x, f23y);
    let f03 = v2(0.0, f3.y - f23y);
    let f12 = f2 + f23;
    let f01 = f1 + f12;
    ScLoads {
        tau: m1_o + cross(a, f12),
        f01,
        f12,
        f23,
        f03,
        m03: m3_b,
    }
}

/// The same loads by the matrix method (the self-check's second method).
fn sc_loads_matrix(k: &ScKin) -> ScLoads {
    let [crank, rod, piston] = sc_motions(k);
    let a = crank.point(v2(SC_R, 0.0));
    let joints = [
        Joint2 {
            parent: None,
            child: 0,
            at: V2::zeros(),
            carries: Carries::PinAndMoment,
        },
        Joint2 {
            parent: Some(0),
            child: 1,
            at: a,
            carries: Carries::Pin,
        },
        Joint2 {
            parent: Some(1),
            child: 2,
            at: piston.o,
            carries: Carries::Pin,
        },
        Joint2 {
            parent: None,
            child: 2,
            at: piston.o,
            carries: Carries::SliderX,
        },
    ];
    let x = planar_solve(
        &[(SC_CRANK, crank), (SC_ROD, rod), (SC_PISTON, piston)],
        &joints,
    );
    ScLoads {
        tau: x[0].1,
        f01: x[0].0,
        f12: x[1].0,
        f23: x[2].0,
        f03: x[3].0,
        m03: x[3].1,
    }
}

// ---------------------------------------------------------------------------------------------
// The four-bar (robots/four_bar.urdf).

const FB_A: f64 = 0.10;
const FB_B: f64 = 0.28;
const FB_C: f64 = 0.25;
const FB_D: f64 = 0.30;
const FB_CRANK: Body2 = Body2 {
    m: 0.5,
    c: [0.04, 0.008],
    izz: 6e-4,
};
const FB_COUPLER: Body2 = Body2 {
    m: 1.2,
    c: [0.12, 0.04],
    izz: 1.1e-2,
};
const FB_ROCKER: Body2 = Body2 {
    m: 0.9,
    c: [0.12, -0.01],
    izz: 5e-3,
};

/// The four-bar's closed-form kinematics: crank θ2, coupler θ3, rocker θ4, each (angle, rate,
/// acceleration).
#[derive(Clone, Copy, Debug)]
struct FbKin {
    th2: (f64, f64, f64),
    th3: (f64, f64, f64),
    th4: (f64, f64, f64),
}

/// Freudenstein's equation for the open branch (B above the line O2O4). Eliminating θ3 from the
/// loop, `|c e^{iθ4} + d − a e^{iθ2}|² = b²`, gives `K1 cos θ4 − K2 cos θ2 + K3 = cos(θ2 − θ4)`
/// with K1 = d/a, K2 = d/c, K3 = (a² − b² + c² + d²)/(2ac); with t = tan(θ4/2) it is the
/// quadratic `A t² + B t + C = 0`, A = cos θ2 − K1 − K2 cos θ2 + K3, B = −2 sin θ2,
/// C = K1 − (K2 + 1) cos θ2 + K3. Eliminating θ4 instead gives for u = tan(θ3/2)
/// `D u² + E u + F = 0`, K4 = d/b, K5 = (c² − d² − a² − b²)/(2ab), D = cos θ2 − K1 + K4 cos θ2 +
/// K5, E = −2 sin θ2, F = K1 + (K4 − 1) cos θ2 + K5. The open branch takes the root with −√ in
/// both (A and D are negative for these dimensions at every θ2, so the roots never pass
/// through infinity). Returns (θ3, θ4).
fn fb_positions(th2: f64) -> (f64, f64) {
    let (a, b, c, d) = (FB_A, FB_B, FB_C, FB_D);
    let (s2, c2) = th2.sin_cos();
    let (k1, k2, k3) = (d / a, d / c, (a * a - b * b + c * c + d * d) / (2.0 * a * c));
    let (qa, qb, qc) = (c2 - k1 - k2 * c2 + k3, -2.0 * s2, k1 - (k2 + 1.0) * c2 + k3);
    let th4 = 2.0 * ((-qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa)).atan();
    let (k4, k5) = (d / b, (c * c - d * d - a * a - b * b) / (2.0 * a * b));
    let (qd, qe, qf) = (c2 - k1 + k4 * c2 + k5, -2.0 * s2, k1 + (k4 - 1.0) * c2 + k5);
    let th3 = 2.0 * ((-qe - (qe * qe - 4.0 * qd * qf).sqrt()) / (2.0 * qd)).atan();
    (th3, th4)
}

/// The four-bar's kinematics. The loop `a e2 + b e3 − c e4 = d` (e_k = e^{iθk}) differentiated
/// once: `b θ̇3 e3 − c θ̇4 e4 = −a θ̇2 e2`; twice: `b θ̈3 e3 − c θ̈4 e4 = −a θ̈2 e2 − i (a θ̇2² e2 +
/// b θ̇3² e3 − c θ̇4² e4)`. Both are 2×2 systems with the matrix [[b cos θ3, −c cos θ4], [b sin θ3,
/// −c sin θ4]] (determinant b c sin(θ3 − θ4), never zero in a crank-rocker: it is the
/// transmission angle), solved by Cramer's rule.
fn fb_kinematics(th2: (f64, f64, f64)) -> FbKin {
    let (a, b, c) = (FB_A, FB_B, FB_C);
    let (t2, w2, al2) = th2;
    let (t3, t4) = fb_positions(t2);
    let (s2, c2) = t2.sin_cos();
    let (s3, c3) = t3.sin_cos();
    let (s4, c4) = t4.sin_cos();
    let (m11, m12, m21, m22) = (b * c3, -c * c4, b * s3, -c * s4);
    let det = m11 * m22 - m12 * m21;
    let solve = |r1: f64, r2: f64| ((r1 * m22 - m12 * r2) / det, (m11 * r2 - m21 * r1) / det);
    let (w3, w4) = solve(-a * w2 * c2, -a * w2 * s2);
    // −i (x + i y) = y − i x: the real part of −i Σ is Σ's imaginary part, and so on.
    let (sx, sy) = (
        a * w2 * w2 * c2 + b * w3 * w3 * c3 - c * w4 * w4 * c4,
        a * w2 * w2 * s2 + b * w3 * w3 * s3 - c * w4 * w4 * s4,
    );
    let (al3, al4) = solve(-a * al2 * c2 + sy, -a * al2 * s2 - sx);
    FbKin {
        th2,
        th3: (t3, w3, al3),
        th4: (t4, w4, al4),
    }
}

/// Crank at O2 turned θ2, coupler at A turned θ3, rocker at O4 = (d, 0) turned θ4.
fn fb_motions(k: &FbKin) -> [Motion2; 3] {
    let crank = Motion2::about(V2::zeros(), k.th2);
    let coupler = crank.carry(v2(FB_A, 0.0), k.th3);
    let rocker = Motion2::about(v2(FB_D, 0.0), k.th4);
    [crank, coupler, rocker]
}

/// The four-bar's determinate loads, each what the first-named body exerts on the second.
#[derive(Clone, Copy, Debug)]
struct FbLoads {
    /// The input torque on the crank (N·m about +Z).
    tau: f64,
    /// Ground on crank at O2.
    f01: V2,
    /// Crank on coupler at A.
    f12: V2,
    /// Coupler on rocker at B (the closure).
    f23: V2,
    /// Ground on rocker at O4.
    f03: V2,
}

/// The matrix method (the textbook's nine equations, solved as one linear system).
fn fb_loads(k: &FbKin) -> FbLoads {
    let [crank, coupler, rocker] = fb_motions(k);
    let a = crank.point(v2(FB_A, 0.0));
    let b = coupler.point(v2(FB_B, 0.0));
    let joints = [
        Joint2 {
            parent: None,
            child: 0,
            at: V2::zeros(),
            carries: Carries::PinAndMoment,
        },
        Joint2 {
            parent: Some(0),
            child: 1,
            at: a,
            carries: Carries::Pin,
        },
        Joint2 {
            parent: Some(1),
            child: 2,
            at: b,
            carries: Carries::Pin,
        },
        Joint2 {
            parent: None,
            child: 2,
            at: v2(FB_D, 0.0),
            carries: Carries::Pin,
        },
    ];
    let x = planar_solve(
        &[(FB_CRANK, crank), (FB_COUPLER, coupler), (FB_ROCKER, rocker)],
        &joints,
    );
    FbLoads {
        tau: x[0].1,
        f01: x[0].0,
        f12: x[1].0,
        f23: x[2].0,
        f03: x[3].0,
    }
}

/// The same loads by sequential elimination (the self-check's second method): the rocker's
/// moment about O4, `(B − O4) × F23 = M3_O4`, and the coupler's about A, `(B − A) × (−F23) =
/// M2_A`, give F23 (Cramer); the force balances give F03, F12 and F01; the crank's moment about
/// O2 the torque.
fn fb_loads_sequential(k: &FbKin) -> FbLoads {
    let [crank, coupler, rocker] = fb_motions(k);
    let o4 = v2(FB_D, 0.0);
    let a = crank.point(v2(FB_A, 0.0));
    let b = coupler.point(v2(FB_B, 0.0));
    let (f1, m1) = demand(&FB_CRANK, &crank, V2::zeros());
    let (f2, m2) = demand(&FB_COUPLER, &coupler, a);
    let (f3, m3) = demand(&FB_ROCKER, &rocker, o4);
    // p × F = m3 and q × F = −m2, with p = B − O4, q = B − A: rows (−p.y, p.x), (−q.y, q.x).
    let (p, q) = (b - o4, b - a);
    let det = cross(p, q);
    let f23 = v2((m3 * q.x + m2 * p.x) / -det, (-m2 * -p.y - m3 * -q.y) / -det);
    let f03 = f3 - f23;
    let f12 = f2 + f23;
    let f01 = f1 + f12;
    FbLoads {
        tau: m1 + cross(a, f12),
        f01,
        f12,
        f23,
        f03,
    }
}

// ---------------------------------------------------------------------------------------------
// The parallelogram arm (robots/parallelogram_arm.urdf).

/// The shoulder axis S in the plane (m).
const PA_S: [f64; 2] = [0.0, 0.6];
/// Upper arm S→E, and the rod Q→P (m).
const PA_L1: f64 = 0.8;
/// Elbow to tool flange E→W (m).
const PA_L2: f64 = 1.0;
/// The levers S→Q and E→P (m), along −X of the drive lever's and the forearm's frames.
const PA_E: f64 = 0.25;
const PA_UPPER: Body2 = Body2 {
    m: 12.0,
    c: [0.35, 0.02],
    izz: 0.75,
};
const PA_FOREARM: Body2 = Body2 {
    m: 8.0,
    c: [0.35, 0.015],
    izz: 0.8,
};
const PA_TOOL: Body2 = Body2 {
    m: 6.0,
    c: [0.02, -0.15],
    izz: 0.06,
};
const PA_LEVER: Body2 = Body2 {
    m: 3.0,
    c: [-0.1, 0.01],
    izz: 0.03,
};
const PA_ROD: Body2 = Body2 {
    m: 2.0,
    c: [0.4, 0.0],
    izz: 0.1067,
};

/// The shipped scenario's shoulder law θ1 = 1.35 − 0.3 cos(π t) and its derivatives by hand.
fn pa_shoulder(t: f64) -> (f64, f64, f64) {
    let (s, c) = (PI * t).sin_cos();
    (1.35 - 0.3 * c, 0.3 * PI * s, 0.3 * PI * PI * c)
}

/// The moving-lever variant's elbow-drive law ψ = 0.2 sin(2 t) and its derivatives.
fn pa_drive_moving(t: f64) -> (f64, f64, f64) {
    let (s, c) = (2.0 * t).sin_cos();
    (0.2 * s, 0.4 * c, -0.8 * s)
}

/// The arm's motions from the drivers' laws: upper arm at S turned θ1; drive lever at S turned
/// ψ; forearm at E turned ψ (it keeps the lever's angle: the parallelogram); tool at W turned ψ
/// (welded, rpy 0); rod at Q turned θ1 (parallel to the upper arm).
fn pa_motions(th1: (f64, f64, f64), psi: (f64, f64, f64)) -> [Motion2; 5] {
    let s = v2(PA_S[0], PA_S[1]);
    let upper = Motion2::about(s, th1);
    let lever = Motion2::about(s, psi);
    let forearm = upper.carry(v2(PA_L1, 0.0), psi);
    let tool = forearm.carry(v2(PA_L2, 0.0), psi);
    let rod = lever.carry(v2(-PA_E, 0.0), th1);
    [upper, forearm, tool, lever, rod]
}

/// The arm's loads, each what the first-named body exerts on the second.
#[derive(Clone, Copy, Debug)]
struct PaLoads {
    /// Shoulder torque on the upper arm (N·m about +Z) and ground's force on it at S.
    tau_s: f64,
    f_s: V2,
    /// Upper arm on forearm at E.
    f_e: V2,
    /// Forearm on tool at W, and its moment about W.
    f_t: V2,
    m_t: f64,
    /// Elbow-drive torque on the lever and ground's force on it at S.
    tau_d: f64,
    f_d: V2,
    /// Lever on rod at Q.
    f_q: V2,
    /// Rod on forearm at P (the closure).
    f_p: V2,
}

/// The rod's pin force from two moment balances, then the rest by force and moment balances.
/// The forearm with the tool, about the elbow E (where the elbow pin carries no moment):
/// `(P − E) × F_P = M_f`, M_f the moment they demand about E. The rod, about its lever pin Q:
/// `(P − Q) × (−F_P) = M_r`. A 2×2 system in F_P, regular while the parallelogram is not flat
/// (determinant (P − E) × (P − Q) = e L1 sin(θ1 − ψ)). With a massless rod M_r = 0 and F_P lies
/// along the rod: the two-force member. Then: the tool's weld `F_T = f_tool`, `M_T = M_tool,W`;
/// the elbow `F_E = f_forearm + f_tool − F_P`; the rod's other pin `F_Q = f_rod + F_P`; the
/// shoulder `F_S = f_upper + F_E`, `τ_S = M_upper,S + (E − S) × F_E`; the elbow drive `F_D =
/// f_lever + F_Q`, `τ_D = M_lever,S + (Q − S) × F_Q`.
fn pa_loads(th1: (f64, f64, f64), psi: (f64, f64, f64)) -> PaLoads {
    let [upper, forearm, tool, lever, rod] = pa_motions(th1, psi);
    let (s, e, w, q) = (upper.o, forearm.o, tool.o, rod.o);
    let p = forearm.point(v2(-PA_E, 0.0));
    let (ff, mf) = demand(&PA_FOREARM, &forearm, e);
    let (ft, mt_e) = demand(&PA_TOOL, &tool, e);
    let (_, mt_w) = demand(&PA_TOOL, &tool, w);
    let (fr, mr) = demand(&PA_ROD, &rod, q);
    let (fu, mu) = demand(&PA_UPPER, &upper, s);
    let (fl, ml) = demand(&PA_LEVER, &lever, s);
    // u × F = m_f + m_t (u = P − E) and v × F = −m_r (v = P − Q): rows (−u.y, u.x), (−v.y, v.x).
    let (u, v) = (p - e, p - q);
    let (r1, r2) = (mf + mt_e, -mr);
    let det = -u.y * v.x + u.x * v.y;
    let f_p = v2((r1 * v.x - u.x * r2) / det, (-u.y * r2 + v.y * r1) / det);
    let f_e = ff + ft - f_p;
    let f_q = fr + f_p;
    PaLoads {
        tau_s: mu + cross(e - s, f_e),
        f_s: fu + f_e,
        f_e,
        f_t: ft,
        m_t: mt_w,
        tau_d: ml + cross(q - s, f_q),
        f_d: fl + f_q,
        f_q,
        f_p,
    }
}

/// The same loads by the matrix method (the self-check's second method).
fn pa_loads_matrix(th1: (f64, f64, f64), psi: (f64, f64, f64)) -> PaLoads {
    let ms = pa_motions(th1, psi);
    let [upper, forearm, tool, _lever, rod] = ms;
    let p = forearm.point(v2(-PA_E, 0.0));
    let j = |parent, child, at, carries| Joint2 {
        parent,
        child,
        at,
        carries,
    };
    // Bodies: 0 upper arm, 1 forearm, 2 tool, 3 lever, 4 rod.
    let joints = [
        j(None, 0, upper.o, Carries::PinAndMoment),
        j(Some(0), 1, forearm.o, Carries::Pin),
        j(Some(1), 2, tool.o, Carries::PinAndMoment),
        j(None, 3, upper.o, Carries::PinAndMoment),
        j(Some(3), 4, rod.o, Carries::Pin),
        j(Some(4), 1, p, Carries::Pin),
    ];
    let bodies = [
        (PA_UPPER, ms[0]),
        (PA_FOREARM, ms[1]),
        (PA_TOOL, ms[2]),
        (PA_LEVER, ms[3]),
        (PA_ROD, ms[4]),
    ];
    let x = planar_solve(&bodies, &joints);
    PaLoads {
        tau_s: x[0].1,
        f_s: x[0].0,
        f_e: x[1].0,
        f_t: x[2].0,
        m_t: x[2].1,
        tau_d: x[3].1,
        f_d: x[3].0,
        f_q: x[4].0,
        f_p: x[5].0,
    }
}

// ---------------------------------------------------------------------------------------------
// Link motion in 3-D from joint states, and the energy rates.

/// One link's motion in world axes: its frame's pose, angular velocity and acceleration, and
/// its frame origin's velocity and acceleration.
#[derive(Clone, Copy, Debug)]
struct LinkMotion3 {
    pose: Isometry3<f64>,
    w: Vector3<f64>,
    dw: Vector3<f64>,
    v: Vector3<f64>,
    a: Vector3<f64>,
}

/// Every link's motion from the joint positions, velocities and accelerations (one per joint;
/// fixed joints' ignored). The poses are the model's forward kinematics; the twists are this
/// file's own recursion over the tree, root to leaves: with r the vector from the parent's origin
/// to the child's and k the joint axis in world axes,
/// `ω_c = ω_p + k q̇`, `α_c = α_p + k q̈ + ω_p × k q̇` (revolute), `v_c = v_p + ω_p × r (+ k q̇)`,
/// `a_c = a_p + α_p × r + ω_p × (ω_p × r) (+ k q̈ + 2 ω_p × k q̇)` (the terms in brackets for a
/// prismatic joint).
fn link_motions(model: &Model, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<LinkMotion3> {
    let poses = model.forward_kinematics(q);
    let mut m = vec![
        LinkMotion3 {
            pose: Isometry3::identity(),
            w: Vector3::zeros(),
            dw: Vector3::zeros(),
            v: Vector3::zeros(),
            a: Vector3::zeros(),
        };
        model.links.len()
    ];
    for (j, joint) in model.joints.iter().enumerate() {
        let p = m[joint.parent];
        let pose = poses[joint.child];
        let r = pose.translation.vector - poses[joint.parent].translation.vector;
        let k = pose.rotation * joint.axis;
        let mut c = LinkMotion3 {
            pose,
            w: p.w,
            dw: p.dw,
            v: p.v + p.w.cross(&r),
            a: p.a + p.dw.cross(&r) + p.w.cross(&p.w.cross(&r)),
        };
        match joint.kind {
            JointKind::Revolute | JointKind::Continuous => {
                c.w += k * qd[j];
                c.dw += k * qdd[j] + p.w.cross(&k) * qd[j];
            }
            JointKind::Prismatic => {
                c.v += k * qd[j];
                c.a += k * qdd[j] + p.w.cross(&k) * (2.0 * qd[j]);
            }
            JointKind::Fixed => {}
        }
        m[joint.child] = c;
    }
    m
}

/// (dT/dt, dV/dt) of the whole robot: `Σ m v_c · a_c + ω · (I_w α + ω × I_w ω)` and
/// `−Σ m g · v_c`, with `I_w = R I Rᵀ` and the CoM's velocity and acceleration from the frame
/// origin's by the rigid-body transport.
fn energy_rates(model: &Model, motions: &[LinkMotion3], g: &Vector3<f64>) -> (f64, f64) {
    let (mut dt, mut dv) = (0.0, 0.0);
    for (link, lm) in model.links.iter().zip(motions) {
        let rot = lm.pose.rotation.to_rotation_matrix();
        let d = rot * link.com;
        let vc = lm.v + lm.w.cross(&d);
        let ac = lm.a + lm.dw.cross(&d) + lm.w.cross(&lm.w.cross(&d));
        let iw = rot.matrix() * link.inertia * rot.matrix().transpose();
        dt += link.mass * vc.dot(&ac) + lm.w.dot(&(iw * lm.dw + lm.w.cross(&(iw * lm.w))));
        dv -= link.mass * g.dot(&vc);
    }
    (dt, dv)
}

/// (T, V): kinetic and potential energy, for the finite-difference self-check of
/// [`energy_rates`].
fn energies(model: &Model, motions: &[LinkMotion3], g: &Vector3<f64>) -> (f64, f64) {
    let (mut t, mut v) = (0.0, 0.0);
    for (link, lm) in model.links.iter().zip(motions) {
        let rot = lm.pose.rotation.to_rotation_matrix();
        let d = rot * link.com;
        let vc = lm.v + lm.w.cross(&d);
        let iw = rot.matrix() * link.inertia * rot.matrix().transpose();
        t += 0.5 * link.mass * vc.norm_squared() + 0.5 * lm.w.dot(&(iw * lm.w));
        v -= link.mass * g.dot(&(lm.pose.translation.vector + d));
    }
    (t, v)
}
