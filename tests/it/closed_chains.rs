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

use crate::common::link_energy::{energy_rates, link_motions};
use crate::common::loops::loop_gap;
use crate::common::panic_text;
use crate::common::planar::{
    Body2, Carries, Compare, Joint2, Motion2, V2, check_link_motions, check_pin, cross, d1, demand,
    planar_solve, rot, samples, v2, wrap,
};
use kinetostat::dynamics::sim::Simulation;
use kinetostat::dynamics::wrench::JointWrench;
use kinetostat::model::{JointKind, Model};
use kinetostat::run::scenario_file::{RobotSource, ScenarioFile};
use nalgebra::{Isometry3, Vector3};
use std::f64::consts::PI;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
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

/// The tool's orientation over the parallelogram arm's run (rad): the bound, asserted as
/// stated. The tool's angle is θ1 + q_elbow, with q_elbow = −θ1 from the loop solve, so its error
/// is the loop solve's: at most the loop residual over the forearm's 0.25 m lever. The
/// tolerance, 1e-12 m, could leave 4e-12 rad; the positions the run takes are the quintic
/// guess where its residual stays within a tenth of that (1e-13 m: 4e-13 rad), Newton's
/// converged iterate (rounding) elsewhere (docs/closed-chains.md, "What a step does"), and this
/// bound holds them to the figure.
const TOOL_LEVEL_TOL: f64 = 1e-12;

/// The closures' gap at the reported positions (the distance between each closure's two frame
/// origins by the model's forward kinematics, m), against the stated convergence of Newton on
/// the loop equations (issue 22, point 2: 1e-12 in the residual, whose force rows are that
/// distance's components).
const RESIDUAL_TOL: f64 = 1e-12;

fn robots() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots")
}

/// Gravity in the plane: (0, −9.81) m/s².
fn gravity2() -> V2 {
    v2(0.0, -G)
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
    let (f3, m3_b) = demand(&SC_PISTON, &piston, b, gravity2());
    let (f2, m2_a) = demand(&SC_ROD, &rod, a, gravity2());
    let (f1, m1_o) = demand(&SC_CRANK, &crank, V2::zeros(), gravity2());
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
        gravity2(),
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
    let (k1, k2, k3) = (
        d / a,
        d / c,
        (a * a - b * b + c * c + d * d) / (2.0 * a * c),
    );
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
        &[
            (FB_CRANK, crank),
            (FB_COUPLER, coupler),
            (FB_ROCKER, rocker),
        ],
        &joints,
        gravity2(),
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
    let (f1, m1) = demand(&FB_CRANK, &crank, V2::zeros(), gravity2());
    let (f2, m2) = demand(&FB_COUPLER, &coupler, a, gravity2());
    let (f3, m3) = demand(&FB_ROCKER, &rocker, o4, gravity2());
    // p × F = m3 and q × F = −m2, with p = B − O4, q = B − A: rows (−p.y, p.x), (−q.y, q.x).
    let (p, q) = (b - o4, b - a);
    let det = cross(p, q);
    let f23 = v2((m3 * q.x + m2 * p.x) / det, (m2 * p.y + m3 * q.y) / det);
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
    let (ff, mf) = demand(&PA_FOREARM, &forearm, e, gravity2());
    let (ft, mt_e) = demand(&PA_TOOL, &tool, e, gravity2());
    let (_, mt_w) = demand(&PA_TOOL, &tool, w, gravity2());
    let (fr, mr) = demand(&PA_ROD, &rod, q, gravity2());
    let (fu, mu) = demand(&PA_UPPER, &upper, s, gravity2());
    let (fl, ml) = demand(&PA_LEVER, &lever, s, gravity2());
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
    let x = planar_solve(&bodies, &joints, gravity2());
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
// Running the simulator.

/// One instant of a run, as reported.
struct Step {
    t: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    wrenches: Vec<JointWrench>,
    closures: Vec<JointWrench>,
    poses: Vec<Isometry3<f64>>,
    /// The closures' gap at `q`, by the model's forward kinematics ([`loop_gap`]).
    gap: f64,
}

/// The mobility report, copied out of the simulation.
struct Mob {
    constraints: usize,
    rank: usize,
    redundant: usize,
    indeterminate: Vec<(String, String)>,
}

struct Run {
    model: Arc<Model>,
    gravity: Vector3<f64>,
    closures: Vec<String>,
    mobility: Option<Mob>,
    steps: Vec<Step>,
}

impl Run {
    fn joint(&self, name: &str) -> usize {
        self.model
            .joint_index(name)
            .unwrap_or_else(|| panic!("no joint {name}"))
    }

    fn link(&self, name: &str) -> usize {
        self.model
            .link_index(name)
            .unwrap_or_else(|| panic!("no link {name}"))
    }

    fn closure(&self, name: &str) -> usize {
        self.closures
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("no closure {name}"))
    }
}

fn simulate(f: ScenarioFile) -> Run {
    let model = Arc::new(f.model);
    let gravity = f.scenario.gravity;
    let closures = f.scenario.closures.iter().map(|c| c.name.clone()).collect();
    let defs = f.scenario.closures.clone();
    let mut sim = Simulation::new(model.clone(), f.scenario).unwrap_or_else(|e| panic!("{e}"));
    let mut steps = Vec::new();
    sim.run(|r| {
        steps.push(Step {
            t: r.time,
            q: r.joints.iter().map(|j| j.position).collect(),
            qd: r.joints.iter().map(|j| j.velocity).collect(),
            qdd: r.joints.iter().map(|j| j.acceleration).collect(),
            wrenches: r.wrenches.clone(),
            closures: r.closures.clone(),
            poses: r.link_poses.clone(),
            gap: loop_gap(
                &model,
                &defs,
                &r.joints.iter().map(|j| j.position).collect::<Vec<_>>(),
            ),
        });
        Ok(())
    })
    .unwrap_or_else(|e| panic!("{e}"));
    let mobility = sim.mobility().map(|m| Mob {
        constraints: m.constraints,
        rank: m.rank,
        redundant: m.redundant,
        indeterminate: m
            .indeterminate
            .iter()
            .map(|i| (i.element.clone(), i.component.to_string()))
            .collect(),
    });
    Run {
        model,
        gravity,
        closures,
        mobility,
        steps,
    }
}

fn run_file(file: &str) -> Run {
    simulate(ScenarioFile::read(&robots().join(file)).unwrap_or_else(|e| panic!("{file}: {e}")))
}

/// A scenario given as text, its robot read from `robots/`.
fn run_text(text: &str) -> Run {
    simulate(parse(text).unwrap_or_else(|e| panic!("{e}\n{text}")))
}

fn parse(text: &str) -> kinetostat::Result<ScenarioFile> {
    ScenarioFile::parse(
        text,
        "closed_chains.toml",
        Some(&robots()),
        RobotSource::Files,
    )
}

// ---------------------------------------------------------------------------------------------
// Comparing.

/// The reported joint states against the closed form's (q, q̇, q̈) by joint name: positions
/// absolute (angles modulo 2π), rates relative.
fn check_states(c: &mut Compare, run: &Run, s: &Step, states: &[(&str, (f64, f64, f64))]) {
    for &(name, (q, qd, qdd)) in states {
        let j = run.joint(name);
        let dq = if run.model.joints[j].kind == JointKind::Prismatic {
            s.q[j] - q
        } else {
            wrap(s.q[j] - q)
        };
        c.absolute(&format!("{name} position"), s.t, dq.abs(), POS_TOL);
        c.scalar(&format!("{name} velocity"), s.t, s.qd[j], qd);
        c.scalar(&format!("{name} acceleration"), s.t, s.qdd[j], qdd);
    }
}

/// What every closed-chain run must show besides its closed form: the loop residual within
/// Newton's stated convergence, the reported poses those of the model's forward kinematics at
/// the reported positions (so the twists derived from them are the simulator's motion), each
/// wrench's joint-frame components the world ones turned into the child's frame (closures: the
/// child-side closure frame, here the child link's axes), and the power balance
/// `Σ_drivers actuation q̇ = d(T + V)/dt`, relative to the largest of its three terms over the
/// run.
fn check_common(c: &mut Compare, run: &Run, s: &Step, drivers: &[&str], closures: &[(&str, &str)]) {
    c.absolute(
        "closure gap by forward kinematics (m)",
        s.t,
        s.gap,
        RESIDUAL_TOL,
    );
    let fk = run.model.forward_kinematics(&s.q);
    let pose_err = fk
        .iter()
        .zip(&s.poses)
        .map(|(a, b)| {
            (a.translation.vector - b.translation.vector)
                .norm()
                .max(a.rotation.angle_to(&b.rotation))
        })
        .fold(0.0, f64::max);
    // The poses are composed from the same positions by the same kind of products: rounding,
    // ~1e-16 m and rad; 1e-12 says "the same poses".
    c.absolute("link poses vs forward kinematics", s.t, pose_err, 1e-12);
    let frames = |w: &JointWrench, child: usize| {
        let r = s.poses[child].rotation.inverse();
        (
            (r * w.force_world - w.force).norm() + (r * w.torque_world - w.torque).norm(),
            w.force.norm() + w.torque.norm(),
        )
    };
    for (j, w) in run.model.joints.iter().zip(&s.wrenches) {
        let (e, m) = frames(w, j.child);
        c.add("joint wrench frames", s.t, e, m);
    }
    for &(name, child) in closures {
        let (e, m) = frames(&s.closures[run.closure(name)], run.link(child));
        c.add("closure wrench frames", s.t, e, m);
    }
    let ms = link_motions(&run.model, &s.q, &s.qd, &s.qdd);
    let (dt, dv) = energy_rates(&run.model, &ms, &run.gravity);
    let p_in: f64 = drivers
        .iter()
        .map(|n| {
            let j = run.joint(n);
            s.wrenches[j].actuation * s.qd[j]
        })
        .sum();
    c.add(
        "power balance",
        s.t,
        (p_in - dt - dv).abs(),
        p_in.abs().max(dt.abs()).max(dv.abs()),
    );
}

/// The out-of-plane components: statically indeterminate in a planar loop.
const OUT_OF_PLANE: [&str; 3] = ["force z", "torque x", "torque y"];

/// The mobility report: `redundant` redundant constraints, rank + redundant = constraints, and
/// every indeterminate component an out-of-plane one of an element of the loop (in-plane
/// components are determinate, and so is everything off the loop).
fn check_mobility(run: &Run, redundant: usize, loop_elements: &[&str]) {
    let m = run
        .mobility
        .as_ref()
        .expect("a closed chain reports its mobility");
    println!(
        "mobility: {} constraints, rank {}, {} redundant; indeterminate: {:?}",
        m.constraints, m.rank, m.redundant, m.indeterminate
    );
    assert_eq!(m.redundant, redundant, "redundant constraints");
    assert_eq!(m.rank + m.redundant, m.constraints);
    assert!(
        m.indeterminate.len() >= redundant,
        "{redundant} redundant constraints leave at least as many indeterminate components, got {:?}",
        m.indeterminate
    );
    for (element, component) in &m.indeterminate {
        assert!(
            OUT_OF_PLANE.contains(&component.as_str()),
            "{element} {component}: an in-plane component is determinate"
        );
        assert!(
            loop_elements.contains(&element.as_str()),
            "{element} {component}: not an element of the loop {loop_elements:?}"
        );
    }
}

fn minus(a: (f64, f64, f64), b: (f64, f64, f64)) -> (f64, f64, f64) {
    (a.0 - b.0, a.1 - b.1, a.2 - b.2)
}

// ---------------------------------------------------------------------------------------------
// The closed forms' joint positions (the URDF trees' coordinates).

fn sc_states(k: &ScKin) -> [(&'static str, (f64, f64, f64)); 3] {
    [
        ("crank_joint", k.th),
        ("rod_joint", minus(k.phi, k.th)),
        ("slider_joint", k.x),
    ]
}

fn fb_states(k: &FbKin) -> [(&'static str, (f64, f64, f64)); 3] {
    [
        ("crank_joint", k.th2),
        ("coupler_joint", minus(k.th3, k.th2)),
        ("rocker_joint", k.th4),
    ]
}

fn pa_states(th1: (f64, f64, f64), psi: (f64, f64, f64)) -> [(&'static str, (f64, f64, f64)); 4] {
    [
        ("shoulder", th1),
        ("elbow", minus(psi, th1)),
        ("elbow_drive", psi),
        ("rod_joint", minus(th1, psi)),
    ]
}

/// The joint position vector (model order) from named values; the others zero.
fn q_of(model: &Model, states: &[(&str, (f64, f64, f64))], which: usize) -> Vec<f64> {
    let mut q = vec![0.0; model.joints.len()];
    for &(name, s) in states {
        q[model.joint_index(name).unwrap()] = [s.0, s.1, s.2][which];
    }
    q
}

// ---------------------------------------------------------------------------------------------
// The closed forms by themselves.

/// Rates against differences of the quantity they are the rate of: `pairs` gives, per name,
/// the claimed rate and the function to difference. Bound 1e-7 of the run's scale: some 30
/// times the difference's truncation (see [`d1`]), and far below a wrong term (≳ 1e-3).
/// A rate's name, the rate, and the function it is the rate of.
type RateOf<'a> = (&'a str, &'a dyn Fn(f64) -> f64, &'a dyn Fn(f64) -> f64);

fn check_rates(what: &str, ts: &[f64], pairs: &[RateOf]) {
    let mut c = Compare::new(what, REL_TOL);
    for &t in ts {
        for (name, rate, of) in pairs {
            c.scalar(name, t, d1(*of, t), rate(t));
        }
    }
    c.set_tol(1e-7);
    c.finish();
}

/// The crank spinning up: θ = 10 t + 3 t² (so θ̈ ≠ 0 exercises every term).
fn sc_spin_up(t: f64) -> (f64, f64, f64) {
    (10.0 * t + 3.0 * t * t, 10.0 + 6.0 * t, 6.0)
}

fn sc_constant(t: f64) -> (f64, f64, f64) {
    (10.0 * t, 10.0, 0.0)
}

/// The four-bar's shipped law θ2 = 2π t.
fn fb_constant(t: f64) -> (f64, f64, f64) {
    (2.0 * PI * t, 2.0 * PI, 0.0)
}

fn fb_spin_up(t: f64) -> (f64, f64, f64) {
    (2.0 * PI * t + 2.0 * t * t, 2.0 * PI + 4.0 * t, 4.0)
}

fn pa_held(_: f64) -> (f64, f64, f64) {
    (0.0, 0.0, 0.0)
}

#[test]
fn closed_form_slider_crank_rates_are_the_derivatives_of_its_positions() {
    let k = |t: f64| sc_kinematics(sc_spin_up(t));
    check_rates(
        "slider-crank rates vs differences",
        &samples(97, 0.01, 1.5),
        &[
            ("phi'", &|t| k(t).phi.1, &|t| k(t).phi.0),
            ("phi''", &|t| k(t).phi.2, &|t| k(t).phi.1),
            ("x'", &|t| k(t).x.1, &|t| k(t).x.0),
            ("x''", &|t| k(t).x.2, &|t| k(t).x.1),
        ],
    );
    // The loop itself: the rod's tip on the cylinder's line, at the rod's length from the pin
    // (sums of terms ≤ 0.25 m: rounding ~1e-16 m; 1e-15 allows a few).
    for t in samples(97, 0.0, 1.5) {
        let k = k(t);
        let a = rot(k.th.0, v2(SC_R, 0.0));
        let b = a + rot(k.phi.0, v2(SC_L, 0.0));
        assert!(
            (b - v2(k.x.0, 0.0)).norm() < 1e-15,
            "t = {t}: {b:?} vs {}",
            k.x.0
        );
    }
}

#[test]
fn closed_form_four_bar_freudenstein_against_two_circles() {
    let (a, b, c, d) = (FB_A, FB_B, FB_C, FB_D);
    let mut worst: f64 = 0.0;
    for th2 in samples(721, 0.0, 2.0 * PI) {
        let (th3, th4) = fb_positions(th2);
        // B where the circle of radius b about A meets the circle of radius c about O4, on the
        // side of the line A→O4 that turns counterclockwise from it (the open branch: at
        // θ2 = 0, B above the ground line).
        let pa = rot(th2, v2(a, 0.0));
        let s = v2(d, 0.0) - pa;
        let gamma = ((b * b + s.norm_squared() - c * c) / (2.0 * b * s.norm())).acos();
        let th3_c = s.y.atan2(s.x) + gamma;
        let pb = pa + rot(th3_c, v2(b, 0.0));
        let th4_c = (pb.y).atan2(pb.x - d);
        worst = worst
            .max(wrap(th3 - th3_c).abs())
            .max(wrap(th4 - th4_c).abs());
        // Four terms ≤ 0.3 m: rounding ~1e-16 m, 1e-15 allows a few.
        let loop_residual = pa + rot(th3, v2(b, 0.0)) - rot(th4, v2(c, 0.0)) - v2(d, 0.0);
        assert!(
            loop_residual.norm() < 1e-15,
            "θ2 = {th2}: {loop_residual:?}"
        );
        assert!(
            (1.62..2.50).contains(&th4),
            "θ2 = {th2}: the rocker at {th4}"
        );
    }
    println!("Freudenstein vs two circles: {worst:.2e} rad");
    // Both are a few roundings of angles of order 1: 1e-13 rad.
    assert!(worst < 1e-13);
}

#[test]
fn closed_form_four_bar_rates_are_the_derivatives_of_its_angles() {
    let k = |t: f64| fb_kinematics(fb_spin_up(t));
    check_rates(
        "four-bar rates vs differences",
        &samples(97, 0.01, 1.5),
        &[
            ("theta3'", &|t| k(t).th3.1, &|t| k(t).th3.0),
            ("theta3''", &|t| k(t).th3.2, &|t| k(t).th3.1),
            ("theta4'", &|t| k(t).th4.1, &|t| k(t).th4.0),
            ("theta4''", &|t| k(t).th4.2, &|t| k(t).th4.1),
        ],
    );
}

/// Each mechanism's loads by two methods, at many instants: the sequential elimination and the
/// matrix method are different orders of the same equations, so they agree to rounding. 1e-12
/// of each quantity's scale: a 15 × 15 elimination and a dozen products (~1e-14) with room.
#[test]
fn closed_form_loads_two_ways() {
    let mut c = Compare::new("closed forms: sequential vs matrix method", REL_TOL);
    for t in samples(201, 0.0, 1.5) {
        let (s, m) = (
            sc_loads(&sc_kinematics(sc_spin_up(t))),
            sc_loads_matrix(&sc_kinematics(sc_spin_up(t))),
        );
        c.scalar("slider-crank tau", t, m.tau, s.tau);
        for (n, x, y) in [
            ("slider-crank F01", m.f01, s.f01),
            ("slider-crank F12", m.f12, s.f12),
            ("slider-crank F23", m.f23, s.f23),
            ("slider-crank F03", m.f03, s.f03),
        ] {
            c.planar(n, t, &Vector3::new(x.x, x.y, 0.0), y);
        }
        c.scalar("slider-crank M03", t, m.m03, s.m03);
        let k = fb_kinematics(fb_spin_up(t));
        let (m, s) = (fb_loads(&k), fb_loads_sequential(&k));
        c.scalar("four-bar tau", t, m.tau, s.tau);
        for (n, x, y) in [
            ("four-bar F01", m.f01, s.f01),
            ("four-bar F12", m.f12, s.f12),
            ("four-bar F23", m.f23, s.f23),
            ("four-bar F03", m.f03, s.f03),
        ] {
            c.planar(n, t, &Vector3::new(x.x, x.y, 0.0), y);
        }
        for (variant, psi) in [("held", pa_held(t)), ("moving", pa_drive_moving(t))] {
            let (s, m) = (
                pa_loads(pa_shoulder(t), psi),
                pa_loads_matrix(pa_shoulder(t), psi),
            );
            c.scalar(&format!("arm ({variant}) tau_s"), t, m.tau_s, s.tau_s);
            c.scalar(&format!("arm ({variant}) tau_d"), t, m.tau_d, s.tau_d);
            c.scalar(&format!("arm ({variant}) M_T"), t, m.m_t, s.m_t);
            for (n, x, y) in [
                ("F_S", m.f_s, s.f_s),
                ("F_E", m.f_e, s.f_e),
                ("F_T", m.f_t, s.f_t),
                ("F_D", m.f_d, s.f_d),
                ("F_Q", m.f_q, s.f_q),
                ("F_P", m.f_p, s.f_p),
            ] {
                c.planar(
                    &format!("arm ({variant}) {n}"),
                    t,
                    &Vector3::new(x.x, x.y, 0.0),
                    y,
                );
            }
        }
    }
    c.set_tol(1e-12);
    c.finish();
}

/// A `[[closures]]` entry and the passive joints' start positions as the shipped scenario file
/// states them, read with the `toml` crate (not the program's reader).
struct ShippedClosure {
    parent: String,
    parent_xyz: Vector3<f64>,
    child: String,
    child_xyz: Vector3<f64>,
    q0: Vec<(String, f64)>,
}

fn shipped_closure(file: &str) -> ShippedClosure {
    let t: toml::Table = toml::from_str(&std::fs::read_to_string(robots().join(file)).unwrap())
        .unwrap_or_else(|e| panic!("{file}: {e}"));
    let c = &t["closures"].as_array().unwrap()[0];
    let xyz = |k: &str| {
        let a = c[k].as_array().unwrap();
        Vector3::new(
            a[0].as_float().unwrap(),
            a[1].as_float().unwrap(),
            a[2].as_float().unwrap(),
        )
    };
    let q0 = t["joints"]
        .as_table()
        .unwrap()
        .iter()
        .filter_map(|(n, j)| Some((n.clone(), j.get("q0")?.as_float()?)))
        .collect();
    assert_eq!(c["type"].as_str(), Some("revolute"));
    let axis = c["axis"].as_array().unwrap();
    assert_eq!(axis[2].as_float(), Some(1.0));
    ShippedClosure {
        parent: c["parent"].as_str().unwrap().to_string(),
        parent_xyz: xyz("parent_xyz"),
        child: c["child"].as_str().unwrap().to_string(),
        child_xyz: xyz("child_xyz"),
        q0,
    }
}

/// The closed forms against the URDFs and the shipped scenario files, before any simulation:
/// * the constants of this file are the URDFs' masses, CoMs and inertias (z);
/// * at the closed-form joint positions, the model's forward kinematics puts every link frame
///   where the planar motion says (origin and angle about Z, all axes along Z), and closes the
///   loop: the closure frame's origin on the parent and on the child coincide;
/// * the scenario files' start positions `q0` are the closed form's at t = 0.
///
/// Tolerances: the forward kinematics of lengths ≤ 1.3 m composes a few rotations (rounding
/// ~1e-16 m each): 1e-13; the URDFs' numbers are parsed from the same decimal text: exact to
/// the last bit, 1e-15 allows a product with an identity rotation.
#[test]
fn closed_form_poses_close_the_loops_in_the_urdfs() {
    type States = Vec<(&'static str, (f64, f64, f64))>;
    struct Mech {
        urdf: &'static str,
        toml: &'static str,
        links: Vec<(&'static str, Body2)>,
        states: Box<dyn Fn(f64) -> (States, Vec<Motion2>)>,
    }
    let mechs = [
        Mech {
            urdf: "slider_crank.urdf",
            toml: "slider_crank.toml",
            links: vec![("crank", SC_CRANK), ("rod", SC_ROD), ("piston", SC_PISTON)],
            states: Box::new(|t| {
                let k = sc_kinematics(sc_spin_up(t));
                (sc_states(&k).to_vec(), sc_motions(&k).to_vec())
            }),
        },
        Mech {
            urdf: "four_bar.urdf",
            toml: "four_bar.toml",
            links: vec![
                ("crank", FB_CRANK),
                ("coupler", FB_COUPLER),
                ("rocker", FB_ROCKER),
            ],
            states: Box::new(|t| {
                let k = fb_kinematics(fb_spin_up(t));
                (fb_states(&k).to_vec(), fb_motions(&k).to_vec())
            }),
        },
        Mech {
            urdf: "parallelogram_arm.urdf",
            toml: "parallelogram_arm.toml",
            links: vec![
                ("upper_arm", PA_UPPER),
                ("forearm", PA_FOREARM),
                ("tool", PA_TOOL),
                ("drive_lever", PA_LEVER),
                ("rod", PA_ROD),
            ],
            states: Box::new(|t| {
                let (th1, psi) = (pa_shoulder(t), pa_drive_moving(t));
                (pa_states(th1, psi).to_vec(), pa_motions(th1, psi).to_vec())
            }),
        },
    ];
    for m in &mechs {
        let model = Model::from_urdf_file(robots().join(m.urdf)).unwrap();
        for (name, b) in &m.links {
            let l = &model.links[model.link_index(name).unwrap()];
            assert_eq!(l.mass, b.m, "{}: {name} mass", m.urdf);
            assert!(
                (l.com - Vector3::new(b.c[0], b.c[1], l.com.z)).norm() < 1e-15,
                "{}: {name} CoM {:?}",
                m.urdf,
                l.com
            );
            assert!(
                (l.inertia[(2, 2)] - b.izz).abs() < 1e-15,
                "{}: {name} izz {}",
                m.urdf,
                l.inertia[(2, 2)]
            );
        }
        let shipped = shipped_closure(m.toml);
        let (p, ch) = (
            model.link_index(&shipped.parent).unwrap(),
            model.link_index(&shipped.child).unwrap(),
        );
        for t in samples(61, 0.0, 1.5) {
            let (states, motions) = (m.states)(t);
            let poses = model.forward_kinematics(&q_of(&model, &states, 0));
            for ((name, _), mo) in m.links.iter().zip(&motions) {
                let pose = poses[model.link_index(name).unwrap()];
                let o = pose.translation.vector;
                let z = pose.rotation * Vector3::z();
                let x = pose.rotation * Vector3::x();
                assert!(
                    (v2(o.x, o.y) - mo.o).norm() < 1e-13
                        && (z - Vector3::z()).norm() < 1e-13
                        && wrap(x.y.atan2(x.x) - mo.th).abs() < 1e-13,
                    "{} at t = {t}: {name}'s frame at {o:?} turned {}, the closed form's at {:?} turned {}",
                    m.urdf,
                    x.y.atan2(x.x),
                    mo.o,
                    mo.th
                );
            }
            let gap = (poses[p] * nalgebra::Point3::from(shipped.parent_xyz))
                - (poses[ch] * nalgebra::Point3::from(shipped.child_xyz));
            assert!(
                gap.norm() < 1e-13,
                "{} at t = {t}: the closure frames are {:?} apart",
                m.toml,
                gap
            );
        }
        // The files give q0 to 16 significant digits: within 1e-15 of the closed form's start.
        let (states, _) = (m.states)(0.0);
        for (name, q0) in &shipped.q0 {
            let want = states.iter().find(|s| s.0 == name).unwrap().1.0;
            assert!(
                (q0 - want).abs() < 1e-14,
                "{}: {name} q0 = {q0}, the closed form's start {want}",
                m.toml
            );
        }
    }
}

/// The twists of [`link_motions`] and the rates of [`energy_rates`] against central differences
/// (h = 1e-5) of the model's forward kinematics and of `common::link_energy::energies`, along an arbitrary smooth
/// path of every joint (the tree only: no loop needed), for a tree with continuous, prismatic and
/// (parallelogram arm) fixed joints. Second-order differences: truncation h² × the third
/// derivative, ~1e-10 × 10³ here, rounding ε / h ≈ 1e-11: bound 1e-6 of each scale.
#[test]
fn closed_form_link_motions_are_the_derivatives_of_the_poses() {
    for urdf in [
        "slider_crank.urdf",
        "four_bar.urdf",
        "parallelogram_arm.urdf",
        "double_pendulum.urdf",
        "cart_pendulum.urdf",
    ] {
        let model = Model::from_urdf_file(robots().join(urdf)).unwrap();
        check_link_motions(&model, urdf, &Vector3::new(0.0, -G, 0.0));
    }
}

// ---------------------------------------------------------------------------------------------
// The simulator against the closed forms.

fn check_slider_crank(run: &Run, law: fn(f64) -> (f64, f64, f64), what: &str) {
    let mut c = Compare::new(what, REL_TOL);
    let (crank, rod, slider) = (
        run.joint("crank_joint"),
        run.joint("rod_joint"),
        run.joint("slider_joint"),
    );
    let pin = run.closure("wrist_pin");
    let tau = "crank_joint torque z";
    for s in &run.steps {
        let k = sc_kinematics(law(s.t));
        let l = sc_loads(&k);
        check_states(&mut c, run, s, &sc_states(&k));
        check_pin(
            &mut c,
            "crank_joint",
            s.t,
            &s.wrenches[crank],
            l.f01,
            Some(l.tau),
            tau,
        );
        check_pin(&mut c, "rod_joint", s.t, &s.wrenches[rod], l.f12, None, tau);
        check_pin(
            &mut c,
            "wrist_pin (closure)",
            s.t,
            &s.closures[pin],
            l.f23,
            None,
            tau,
        );
        // The slider: the wall's normal force and moment; along X (its axis) it carries the
        // passive joint's actuation, nothing.
        let w = &s.wrenches[slider];
        c.planar("slider_joint in-plane force", s.t, &w.force_world, l.f03);
        c.scalar("slider_joint torque z", s.t, w.torque_world.z, l.m03);
        c.zero(
            "slider_joint actuation (passive)",
            s.t,
            w.actuation,
            "slider_joint in-plane force",
        );
        check_common(&mut c, run, s, &["crank_joint"], &[("wrist_pin", "piston")]);
    }
    c.finish();
}

#[test]
fn slider_crank_against_the_planar_closed_form() {
    let run = run_file("slider_crank.toml");
    assert_eq!(run.steps.len(), 1001);
    check_mobility(
        &run,
        3,
        &["crank_joint", "rod_joint", "slider_joint", "wrist_pin"],
    );
    check_slider_crank(&run, sc_constant, "slider_crank.toml");
}

/// The same slider-crank spinning up, θ = 10 t + 3 t²: the crank's angular acceleration enters
/// every load.
#[test]
fn slider_crank_spinning_up() {
    let text = std::fs::read_to_string(robots().join("slider_crank.toml")).unwrap();
    let text = replaced(&text, "motion = \"10*t\"", "motion = \"10*t + 3*t^2\"");
    check_slider_crank(&run_text(&text), sc_spin_up, "slider-crank spinning up");
}

/// The slider-crank at a step fifty times longer (half a radian of crank a step): the
/// kinematics are solved at each instant, so every step still matches the closed form. The
/// predictor is then coarse and Newton refactors its Jacobian on the way, which must not touch
/// what the instant's loads are solved with (it did once: errors of 0.5 relative at t = 0.6).
#[test]
fn slider_crank_at_a_long_step() {
    let text = std::fs::read_to_string(robots().join("slider_crank.toml")).unwrap();
    let text = replaced(&text, "dt = 1e-3", "dt = 0.05");
    let run = run_text(&text);
    assert_eq!(run.steps.len(), 21);
    check_slider_crank(&run, sc_constant, "slider-crank at dt = 0.05 s");
}

fn replaced(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{from:?} is not in the text");
    text.replace(from, to)
}

fn check_four_bar(run: &Run, law: fn(f64) -> (f64, f64, f64), what: &str) {
    let mut c = Compare::new(what, REL_TOL);
    let (crank, coupler, rocker) = (
        run.joint("crank_joint"),
        run.joint("coupler_joint"),
        run.joint("rocker_joint"),
    );
    let pin = run.closure("coupler_rocker");
    let tau = "crank_joint torque z";
    for s in &run.steps {
        let k = fb_kinematics(law(s.t));
        let l = fb_loads(&k);
        check_states(&mut c, run, s, &fb_states(&k));
        check_pin(
            &mut c,
            "crank_joint",
            s.t,
            &s.wrenches[crank],
            l.f01,
            Some(l.tau),
            tau,
        );
        check_pin(
            &mut c,
            "coupler_joint",
            s.t,
            &s.wrenches[coupler],
            l.f12,
            None,
            tau,
        );
        check_pin(
            &mut c,
            "coupler_rocker (closure)",
            s.t,
            &s.closures[pin],
            l.f23,
            None,
            tau,
        );
        check_pin(
            &mut c,
            "rocker_joint",
            s.t,
            &s.wrenches[rocker],
            l.f03,
            None,
            tau,
        );
        check_common(
            &mut c,
            run,
            s,
            &["crank_joint"],
            &[("coupler_rocker", "rocker")],
        );
    }
    c.finish();
}

const FOUR_BAR_LOOP: [&str; 4] = [
    "crank_joint",
    "coupler_joint",
    "rocker_joint",
    "coupler_rocker",
];

#[test]
fn four_bar_against_the_matrix_method() {
    let run = run_file("four_bar.toml");
    assert_eq!(run.steps.len(), 1001);
    check_mobility(&run, 3, &FOUR_BAR_LOOP);
    check_four_bar(&run, fb_constant, "four_bar.toml");
}

/// The determinate part does not depend on the choice of joints: with a spherical closure
/// instead of the revolute (one redundancy left, the pin's z-force against the joints' moments),
/// the input torque and the in-plane pin forces are the same closed form. Spinning up, so the
/// crank's acceleration enters too.
#[test]
fn four_bar_with_a_spherical_closure_has_the_same_determinate_loads() {
    let text = std::fs::read_to_string(robots().join("four_bar.toml")).unwrap();
    let text = replaced(&text, "type = \"revolute\"", "type = \"spherical\"");
    let text = replaced(&text, "axis = [0.0, 0.0, 1.0]\n", "");
    let text = replaced(&text, "motion = \"2*PI*t\"", "motion = \"2*PI*t + 2*t^2\"");
    let run = run_text(&text);
    check_mobility(&run, 1, &FOUR_BAR_LOOP);
    check_four_bar(&run, fb_spin_up, "four-bar, spherical closure, spinning up");
}

/// The crank's law of `four_bar_with_a_kinked_law_stays_on_its_closed_form`: 2π rad/s, then
/// from t = 0.4003 s a constant 6 rad/s² more (q and q̇ continuous, q̈ jumps off the time grid).
fn fb_kinked(t: f64) -> (f64, f64, f64) {
    let (q, qd, qdd) = fb_constant(t);
    let s = t - 0.4003;
    if s > 0.0 {
        (q + 3.0 * s * s, qd + 6.0 * s, qdd + 6.0)
    } else {
        (q, qd, qdd)
    }
}

/// A driver whose acceleration jumps: the passive joints' guess for t = 0.401 s (a quintic
/// through the smooth motion before) misses the crank's extra 3 (0.0007 s)² = 1.5e-6 rad, so
/// the loop there is off by about that times the crank's 0.1 m (1e-7 m, far beyond 1e-12). That
/// instant's positions are solved again and set in the simulation before anything is reported
/// (docs/closed-chains.md, "What a step does"), and every instant, the kink's included, is on
/// the closed form within the same bounds as the smooth runs'.
#[test]
fn four_bar_with_a_kinked_law_stays_on_its_closed_form() {
    let text = std::fs::read_to_string(robots().join("four_bar.toml")).unwrap();
    let text = replaced(
        &text,
        "motion = \"2*PI*t\"",
        "motion = \"2*PI*t + if(t > 0.4003, 3*(t - 0.4003)^2, 0)\"",
    );
    let run = run_text(&text);
    assert_eq!(run.steps.len(), 1001);
    check_four_bar(
        &run,
        fb_kinked,
        "four-bar, a crank law whose acceleration jumps",
    );
}

fn check_parallelogram(run: &Run, psi_law: fn(f64) -> (f64, f64, f64), what: &str) {
    let mut c = Compare::new(what, REL_TOL);
    let j = |n| run.joint(n);
    let (shoulder, elbow, drive, rod, weld) = (
        j("shoulder"),
        j("elbow"),
        j("elbow_drive"),
        j("rod_joint"),
        j("tool_joint"),
    );
    let (pin, tool) = (run.closure("rod_pin"), run.link("tool"));
    let tau = "shoulder torque z";
    for s in &run.steps {
        let (th1, psi) = (pa_shoulder(s.t), psi_law(s.t));
        let l = pa_loads(th1, psi);
        check_states(&mut c, run, s, &pa_states(th1, psi));
        let w = &s.wrenches;
        check_pin(
            &mut c,
            "shoulder",
            s.t,
            &w[shoulder],
            l.f_s,
            Some(l.tau_s),
            tau,
        );
        check_pin(
            &mut c,
            "elbow_drive",
            s.t,
            &w[drive],
            l.f_d,
            Some(l.tau_d),
            tau,
        );
        check_pin(&mut c, "elbow", s.t, &w[elbow], l.f_e, None, tau);
        check_pin(&mut c, "rod_joint", s.t, &w[rod], l.f_q, None, tau);
        check_pin(
            &mut c,
            "rod_pin (closure)",
            s.t,
            &s.closures[pin],
            l.f_p,
            None,
            tau,
        );
        c.planar(
            "tool_joint in-plane force",
            s.t,
            &w[weld].force_world,
            l.f_t,
        );
        c.scalar("tool_joint torque z", s.t, w[weld].torque_world.z, l.m_t);
        // The rod's force along its line (tension positive, on the forearm towards the lever
        // end Q: the rod's direction is θ1 from P back to Q reversed).
        let u = v2(th1.0.cos(), th1.0.sin());
        let f = s.closures[pin].force_world;
        c.scalar(
            "rod_pin force along the rod",
            s.t,
            -(f.x * u.x + f.y * u.y),
            -l.f_p.dot(&u),
        );
        // The tool keeps the drive lever's angle ψ: level (the identity) when ψ = 0.
        let want = nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), psi.0);
        c.absolute(
            "tool orientation (rad)",
            s.t,
            s.poses[tool].rotation.angle_to(&want),
            TOOL_LEVEL_TOL,
        );
        check_common(
            &mut c,
            run,
            s,
            &["shoulder", "elbow_drive"],
            &[("rod_pin", "forearm")],
        );
    }
    c.finish();
}

const ARM_LOOP: [&str; 5] = ["shoulder", "elbow", "elbow_drive", "rod_joint", "rod_pin"];

#[test]
fn parallelogram_arm_keeps_the_tool_level() {
    let run = run_file("parallelogram_arm.toml");
    assert_eq!(run.steps.len(), 1001);
    check_mobility(&run, 3, &ARM_LOOP);
    check_parallelogram(&run, pa_held, "parallelogram_arm.toml");
}

/// The elbow drive moving too (ψ = 0.2 sin 2t): the tool turns with the lever, exactly, and both
/// motors do work in the power balance.
#[test]
fn parallelogram_arm_with_a_moving_elbow_drive() {
    let text = std::fs::read_to_string(robots().join("parallelogram_arm.toml")).unwrap();
    let text = replaced(&text, "motion = \"0\"", "motion = \"0.2*sin(2*t)\"");
    let run = run_text(&text);
    check_mobility(&run, 3, &ARM_LOOP);
    check_parallelogram(
        &run,
        pa_drive_moving,
        "parallelogram arm, elbow drive moving",
    );
}

// ---------------------------------------------------------------------------------------------
// Bad input.

/// Reads the scenario, builds the simulation and runs it: the first error's message, or None if
/// all of it succeeds. (The faults of the declaration show when the file is read; those of the
/// loop's assembly and mobility may show when the simulation is built: either is accepted.)
fn outcome(text: &str) -> Option<String> {
    let r = catch_unwind(AssertUnwindSafe(|| -> Result<(), String> {
        let f = parse(text).map_err(|e| e.to_string())?;
        let mut sim = Simulation::new(Arc::new(f.model), f.scenario).map_err(|e| e.to_string())?;
        sim.run(|_| Ok(())).map_err(|e| e.to_string())
    }));
    match r {
        Ok(r) => r.err(),
        Err(p) => panic!(
            "panicked instead of returning an error: {}\n{text}",
            panic_text(p.as_ref())
        ),
    }
}

fn error_of(text: &str) -> String {
    outcome(text).unwrap_or_else(|| panic!("accepted a bad scenario:\n{text}"))
}

/// The message contains every one of `all` and at least one of `any` (if given).
fn assert_names(msg: &str, all: &[&str], any: &[&str]) {
    let lacking: Vec<_> = all.iter().filter(|w| !msg.contains(*w)).collect();
    assert!(
        lacking.is_empty(),
        "the message\n    {msg}\nlacks {lacking:?}"
    );
    assert!(
        any.is_empty() || any.iter().any(|w| msg.contains(w)),
        "the message\n    {msg}\nnames none of {any:?}"
    );
    println!("ok: {msg}");
}

/// The slider-crank scenario, short, with `closures` for its [[closures]].
fn slider_crank_with(closures: &str) -> String {
    format!(
        "robot = \"slider_crank.urdf\"\ndt = 1e-3\nduration = 0.01\ngravity = [0.0, -9.81, 0.0]\n\
         [joints.crank_joint]\nmotion = \"10*t\"\n\
         [joints.rod_joint]\npassive = true\n\
         [joints.slider_joint]\npassive = true\nq0 = 0.25\n{closures}"
    )
}

const WRIST_PIN: &str = "[[closures]]\nname = \"wrist_pin\"\ntype = \"revolute\"\n\
    parent = \"rod\"\nparent_xyz = [0.2, 0.0, 0.0]\nchild = \"piston\"\n\
    axis = [0.0, 0.0, 1.0]\n";

fn wrist_pin_with(from: &str, to: &str) -> String {
    slider_crank_with(&replaced(WRIST_PIN, from, to))
}

/// The four-bar scenario, short, with `joints` for its [joints] and its closure.
fn four_bar_with(joints: &str, closure: &str) -> String {
    format!(
        "robot = \"four_bar.urdf\"\ndt = 1e-3\nduration = 0.01\ngravity = [0.0, -9.81, 0.0]\n\
         {joints}{closure}"
    )
}

const FB_JOINTS: &str = "[joints.crank_joint]\nmotion = \"2*PI*t\"\n\
    [joints.coupler_joint]\npassive = true\nq0 = 1.048228227344990\n\
    [joints.rocker_joint]\npassive = true\nq0 = 1.814192416271976\n";

const FB_PIN: &str = "[[closures]]\nname = \"coupler_rocker\"\ntype = \"revolute\"\n\
    parent = \"coupler\"\nparent_xyz = [0.28, 0.0, 0.01]\nchild = \"rocker\"\n\
    child_xyz = [0.25, 0.0, 0.0]\naxis = [0.0, 0.0, 1.0]\n";

/// The templates the bad cases alter run as they are.
#[test]
fn bad_input_templates_run() {
    assert_eq!(outcome(&slider_crank_with(WRIST_PIN)), None);
    assert_eq!(outcome(&four_bar_with(FB_JOINTS, FB_PIN)), None);
}

#[test]
fn bad_closure_unknown_link() {
    let msg = error_of(&wrist_pin_with("parent = \"rod\"", "parent = \"conrod\""));
    assert_names(&msg, &["wrist_pin", "parent", "conrod"], &[]);
}

#[test]
fn bad_closure_between_a_link_and_itself() {
    let msg = error_of(&wrist_pin_with("child = \"piston\"", "child = \"rod\""));
    assert_names(&msg, &["wrist_pin", "\"rod\"", "itself"], &[]);
}

#[test]
fn bad_closure_between_links_a_tree_joint_joins() {
    let msg = error_of(&wrist_pin_with(
        "parent = \"rod\"\nparent_xyz = [0.2, 0.0, 0.0]\nchild = \"piston\"",
        "parent = \"crank\"\nparent_xyz = [0.05, 0.0, 0.02]\nchild = \"rod\"",
    ));
    assert_names(&msg, &["wrist_pin", "rod_joint", "already joined"], &[]);
}

#[test]
fn bad_closure_zero_axis() {
    let msg = error_of(&wrist_pin_with(
        "axis = [0.0, 0.0, 1.0]",
        "axis = [0.0, 0.0, 0.0]",
    ));
    assert_names(&msg, &["wrist_pin", "axis"], &[]);
}

#[test]
fn bad_closure_non_finite_axis() {
    for bad in ["[nan, 0.0, 1.0]", "[0.0, inf, 1.0]"] {
        let msg = error_of(&wrist_pin_with(
            "axis = [0.0, 0.0, 1.0]",
            &format!("axis = {bad}"),
        ));
        assert_names(&msg, &["wrist_pin", "axis"], &[]);
    }
}

#[test]
fn bad_closure_missing_axis() {
    let msg = error_of(&wrist_pin_with("axis = [0.0, 0.0, 1.0]\n", ""));
    assert_names(&msg, &["wrist_pin", "axis"], &[]);
}

#[test]
fn bad_closure_unknown_type() {
    let msg = error_of(&wrist_pin_with("type = \"revolute\"", "type = \"helical\""));
    assert_names(&msg, &["wrist_pin", "type", "helical"], &[]);
}

#[test]
fn bad_closure_universal_axes_not_perpendicular() {
    let msg = error_of(&wrist_pin_with(
        "type = \"revolute\"",
        "type = \"universal\"\naxis2 = [0.0, 0.6, 0.8]",
    ));
    assert_names(&msg, &["wrist_pin", "axis2"], &[]);
}

#[test]
fn bad_closure_name_of_a_joint_or_twice() {
    let msg = error_of(&wrist_pin_with(
        "name = \"wrist_pin\"",
        "name = \"rod_joint\"",
    ));
    assert_names(&msg, &["rod_joint", "already a joint"], &[]);
    let twice = WRIST_PIN.to_string() + WRIST_PIN;
    let msg = error_of(&slider_crank_with(&twice));
    assert_names(&msg, &["wrist_pin", "same name"], &[]);
}

/// A coupler of 0.03 m between the crank pin and a rocker of 0.25 m whose pivots are 0.2 m apart
/// at θ2 = 0: the two circles nest (0.25 − 0.03 > 0.2), the loop cannot close (by 0.02 m at
/// best).
#[test]
fn bad_closure_loop_that_cannot_assemble() {
    let pin = replaced(
        FB_PIN,
        "parent_xyz = [0.28, 0.0, 0.01]",
        "parent_xyz = [0.03, 0.0, 0.01]",
    );
    let msg = error_of(&four_bar_with(FB_JOINTS, &pin));
    assert_names(&msg, &["coupler_rocker", "assemble"], &[]);
    // It gives the residual, of the gap's order: the largest component of a gap of at least
    // 0.02 m is at least 0.02 / √3 m.
    let residual: f64 = msg
        .split("residual of ")
        .nth(1)
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no residual in: {msg}"));
    assert!(
        residual >= 0.02 / 3f64.sqrt(),
        "residual {residual} in: {msg}"
    );
}

/// The crank and the rocker both prescribed: one degree of freedom, two drivers.
#[test]
fn bad_closure_loop_with_too_many_drivers() {
    let joints = replaced(
        FB_JOINTS,
        "[joints.rocker_joint]\npassive = true\nq0 = 1.814192416271976\n",
        "[joints.rocker_joint]\nmotion = \"1.814192416271976\"\n",
    );
    let msg = error_of(&four_bar_with(&joints, FB_PIN));
    assert_names(&msg, &["crank_joint", "rocker_joint"], &[]);
}

/// No driver on the loop: it moves freely (`tests/it/free_chains.rs` checks that motion), and
/// its mobility says so: one degree of freedom, none driven.
#[test]
fn a_loop_without_a_driver_moves_freely() {
    let joints = replaced(
        FB_JOINTS,
        "[joints.crank_joint]\nmotion = \"2*PI*t\"\n",
        "[joints.crank_joint]\npassive = true\nq0 = 0.5\n",
    );
    assert!(outcome(&four_bar_with(&joints, FB_PIN)).is_none());
    let f = parse(&four_bar_with(&joints, FB_PIN)).unwrap();
    let sim = Simulation::new(Arc::new(f.model), f.scenario).unwrap();
    let m = sim.mobility().unwrap();
    assert_eq!((m.dof, m.free_dof, m.drivers.len()), (1, 1, 0), "{m:?}");
}

/// A `<mimic>` that describes the loop's own motion, kept beside the closure: the
/// parallelogram's elbow made to mimic the shoulder (q_elbow = −q_shoulder, which the
/// parallelogram gives exactly with the drive lever held at 0). The run goes on, says that the
/// closure carries the load, and every joint's and the closure's wrench is the plain run's (the
/// same mechanism, the same passive joints) to rounding: 1e-12 of each run's largest load.
#[test]
fn a_consistent_mimic_kept_on_the_loop_leaves_the_load_to_the_closure() {
    let dir = std::env::temp_dir().join(format!("kinetostat-kept-mimic-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = std::fs::read_to_string(robots().join("parallelogram_arm.urdf")).unwrap();
    let at = urdf.find("<joint name=\"elbow\"").unwrap();
    let end = at + urdf[at..].find("</joint>").unwrap();
    let mut mimicked = urdf.clone();
    mimicked.insert_str(
        end,
        "<mimic joint=\"shoulder\" multiplier=\"-1\" offset=\"0\"/>\n",
    );
    std::fs::write(dir.join("parallelogram_arm.urdf"), &mimicked).unwrap();
    let plain = std::fs::read_to_string(robots().join("parallelogram_arm.toml")).unwrap();
    let kept = plain.replace("[joints.elbow]\npassive = true\nq0 = -1.05\n", "");
    assert_ne!(kept, plain);
    let wrenches = |f: ScenarioFile| {
        let mut sim = Simulation::new(Arc::new(f.model), f.scenario).unwrap();
        let notes = sim.warnings();
        let mut out: Vec<Vec<JointWrench>> = Vec::new();
        sim.run(|r| {
            out.push(r.wrenches.iter().chain(&r.closures).cloned().collect());
            Ok(())
        })
        .unwrap();
        (out, notes)
    };
    let read = |text: &str, d: &std::path::Path| {
        ScenarioFile::parse(text, "kept.toml", Some(d), RobotSource::Files).unwrap()
    };
    let (a, notes) = wrenches(read(&kept, &dir));
    let (b, _) = wrenches(read(&plain, &robots()));
    assert!(
        notes
            .iter()
            .any(|n| n.contains("\"elbow\" keeps its <mimic>")
                && n.contains("the closure carries the load")),
        "{notes:?}"
    );
    let scale = b
        .iter()
        .flatten()
        .map(|w| w.force.norm().max(w.torque.norm()))
        .fold(0.0, f64::max);
    let worst = a
        .iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(x, y)| (x.force - y.force).norm().max((x.torque - y.torque).norm()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-12 * scale, "{worst:e} against {scale}");
    // A mimic of another motion (multiplier −0.9) is refused, with the difference.
    std::fs::write(
        dir.join("parallelogram_arm.urdf"),
        mimicked.replace("multiplier=\"-1\"", "multiplier=\"-0.9\""),
    )
    .unwrap();
    let f = read(&kept, &dir);
    let err = Simulation::new(Arc::new(f.model), f.scenario)
        .err()
        .expect("a mimic that disagrees with the loop")
        .to_string();
    assert!(
        err.contains("elbow") && err.contains("disagrees") && err.contains("mimic = false"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A URDF whose `<mimic>` stands in for the loop (the four-bar's rocker made to mimic its
/// crank, as a loop cut open and "closed" by a mimic would be): with the closure the scenario
/// declares, keeping the mimic is refused with the key that switches it off; with
/// `mimic = false` the run is the plain four-bar's: its crank torque is the same at every step,
/// to rounding (the same mechanism, the same motion: 1e-12 N·m against a 1.8 N·m peak).
#[test]
fn a_mimic_standing_in_for_the_loop_is_switched_off() {
    let dir = std::env::temp_dir().join(format!("kinetostat-closure-mimic-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = std::fs::read_to_string(robots().join("four_bar.urdf")).unwrap();
    let at = urdf.find("<joint name=\"rocker_joint\"").unwrap();
    let end = at + urdf[at..].find("</joint>").unwrap();
    let mut mimicked = urdf.clone();
    mimicked.insert_str(
        end,
        "<mimic joint=\"crank_joint\" multiplier=\"0.5\" offset=\"1.8\"/>\n",
    );
    std::fs::write(dir.join("four_bar.urdf"), mimicked).unwrap();
    let plain = std::fs::read_to_string(robots().join("four_bar.toml")).unwrap();
    let read = |text: &str| ScenarioFile::parse(text, "mimic.toml", Some(&dir), RobotSource::Files);
    let err = match read(&plain) {
        Ok(f) => Simulation::new(Arc::new(f.model), f.scenario)
            .err()
            .expect("a loop held by a closure and a mimic is refused")
            .to_string(),
        Err(e) => e.to_string(),
    };
    assert!(
        err.contains("rocker_joint") && err.contains("mimic = false"),
        "{err}"
    );
    let switched = plain.replace(
        "[joints.rocker_joint]\n",
        "[joints.rocker_joint]\nmimic = false\n",
    );
    assert_ne!(switched, plain);
    let torques = |f: ScenarioFile| {
        let model = Arc::new(f.model);
        let crank = model.joint_index("crank_joint").unwrap();
        let mut out = Vec::new();
        let mut sim = Simulation::new(model, f.scenario).unwrap();
        sim.run(|r| {
            out.push(r.wrenches[crank].actuation);
            Ok(())
        })
        .unwrap();
        out
    };
    // Against the closed form (the matrix method), as the plain four-bar is.
    check_four_bar(
        &simulate(read(&switched).unwrap()),
        fb_constant,
        "four_bar.toml with the URDF's mimic switched off",
    );
    let a = torques(read(&switched).unwrap());
    let b = torques(ScenarioFile::read(&robots().join("four_bar.toml")).unwrap());
    assert_eq!(a.len(), b.len());
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-12,
        "crank torque with the mimic switched off differs by {worst:e} N*m"
    );
    // mimic = false on a joint without one, and mimic = true, are refused by name.
    let e = read(&switched.replace(
        "[joints.crank_joint]\n",
        "[joints.crank_joint]\nmimic = false\n",
    ))
    .expect_err("no <mimic> to switch off")
    .to_string();
    assert!(e.contains("crank_joint") && e.contains("no <mimic>"), "{e}");
    let e = read(&switched.replace("mimic = false", "mimic = true"))
        .expect_err("mimic = true is refused")
        .to_string();
    assert!(e.contains("only mimic = false"), "{e}");
}

/// A sweep over a closed chain carries each closure's peak loads, one column set per closure
/// (wiring, not physics: the columns of the unscaled run are the single run's own report), and
/// `time_scale` applies to a loop whose passive joints follow its drivers.
#[test]
fn a_sweep_carries_the_closures_peak_loads() {
    use kinetostat::sweep::{SweepFile, SweepOptions};
    let dir = std::env::temp_dir().join(format!("kinetostat-closure-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = robots().join("four_bar.toml");
    let text = format!(
        "scenario = '{}'\nout = 'fb.csv'\n[[vary]]\nparameter = 'time_scale'\nvalues = [1.0, 2.0]\n",
        base.display()
    );
    let path = dir.join("fb_sweep.toml");
    std::fs::write(&path, text).unwrap();
    let res = SweepFile::read(&path)
        .unwrap()
        .run(&SweepOptions {
            jobs: Some(1),
            mcap_dir: None,
            progress: None,
            shard: None,
        })
        .unwrap();
    let header = res.header();
    for s in ["peak_force", "peak_force_t", "peak_moment", "peak_moment_t"] {
        assert!(
            header.contains(&format!("coupler_rocker.{s}")),
            "{header:?}"
        );
    }
    let f = ScenarioFile::read(&base).unwrap();
    let report = kinetostat::run::simulate(Arc::new(f.model), f.scenario, &[]).unwrap();
    let single = &report.closures.as_ref().unwrap().closures[0];
    // The planar four-bar's closure has indeterminate components: its peaks say so.
    assert!(single.includes_indeterminate);
    let row = &res.rows[0].closures[0];
    assert_eq!(row.name, "coupler_rocker");
    assert_eq!(row.peak_force, single.peak_force);
    assert_eq!(row.peak_force_t, single.peak_force_at);
    // Run twice as slowly, the same path needs less force at the pin (inertia falls by 4,
    // gravity stays), and the run is twice as long.
    let slow = &res.rows[1].closures[0];
    assert!(slow.peak_force < row.peak_force && slow.peak_force > 0.0);
    assert!(res.rows[1].sizing.as_ref().unwrap().duration > 1.9);
}

/// The slider-crank driven from its piston towards top dead centre (x = r + l = 0.25 m at
/// t = 0.5 s): past it the loop has no solution, and the run stops there with an error naming
/// the instant, the passive joints and the Jacobian's conditioning falling towards zero, never
/// NaN.
#[test]
fn a_driver_pushing_the_loop_through_its_dead_centre_stops_the_run() {
    let text = std::fs::read_to_string(robots().join("slider_crank.toml"))
        .unwrap()
        .replace(
            "[joints.crank_joint]\nmotion = \"10*t\"",
            "[joints.crank_joint]\npassive = true\nq0 = 0.3",
        )
        .replace(
            "[joints.slider_joint]\npassive = true\nq0 = 0.25",
            "[joints.slider_joint]\nmotion = \"0.24 + 0.02*t\"",
        );
    assert!(text.contains("0.24 + 0.02*t") && text.contains("q0 = 0.3"));
    let f = ScenarioFile::parse(&text, "piston.toml", Some(&robots()), RobotSource::Files).unwrap();
    let mut sim = Simulation::new(Arc::new(f.model), f.scenario).unwrap();
    let mut last = 0.0;
    let err = sim
        .run(|r| {
            assert!(
                r.wrenches
                    .iter()
                    .all(|w| w.force_world.iter().all(|x| x.is_finite()))
            );
            last = r.time;
            Ok(())
        })
        .expect_err("the loop cannot pass its dead centre")
        .to_string();
    assert!(
        err.contains("t = 0.501 s") && err.contains("crank_joint") && err.contains("conditioning"),
        "{err}"
    );
    assert!((0.49..=0.5).contains(&last), "{last}");
}

/// Every joint's crank-side numbers of a run, and the run itself, for the cut-elsewhere tests.
fn crank_torques_and_runs(
    f: ScenarioFile,
) -> (Vec<f64>, Vec<kinetostat::dynamics::sim::StepResult>) {
    let model = Arc::new(f.model);
    let crank = model.joint_index("crank_joint").unwrap();
    let mut sim = Simulation::new(model, f.scenario).unwrap();
    let (mut tau, mut runs) = (Vec::new(), Vec::new());
    sim.run(|r| {
        tau.push(r.wrenches[crank].actuation);
        runs.push(r.clone());
        Ok(())
    })
    .unwrap();
    (tau, runs)
}

/// The slider-crank cut at the piston's slide instead of the wrist pin: the tree is then
/// world → crank → rod → piston (the wrist pin a continuous joint), and a prismatic closure
/// along world X holds the piston to its line. The mechanism is the same, so at every step the
/// crank torque is the same as in robots/slider_crank.toml (whose crank torque the planar closed
/// form above checks), and the prismatic closure carries what the original's slider joint did:
/// the same in-plane force and moment on the piston, about the same point (the piston frame's
/// origin), to rounding of the 3-4 N loads (1e-12).
#[test]
fn a_prismatic_closure_carries_what_the_slide_did() {
    let dir = std::env::temp_dir().join(format!("kinetostat-prismatic-cut-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = std::fs::read_to_string(robots().join("slider_crank.urdf")).unwrap();
    let old = "  <joint name=\"slider_joint\" type=\"prismatic\">\n    <parent link=\"world\"/>\n    <child link=\"piston\"/>\n    <origin xyz=\"0 0 0.02\" rpy=\"0 0 0\"/>\n    <axis xyz=\"1 0 0\"/>\n    <limit lower=\"-0.5\" upper=\"1.0\" effort=\"10000\" velocity=\"100\"/>\n  </joint>";
    assert!(
        urdf.contains(old),
        "the slider joint as robots/slider_crank.urdf has it"
    );
    let cut = urdf.replace(
        old,
        "  <joint name=\"slider_joint\" type=\"continuous\">\n    <parent link=\"rod\"/>\n    <child link=\"piston\"/>\n    <origin xyz=\"0.2 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 0 1\"/>\n  </joint>",
    );
    std::fs::write(dir.join("slider_crank.urdf"), cut).unwrap();
    let toml = std::fs::read_to_string(robots().join("slider_crank.toml")).unwrap();
    let at = toml.find("[[closures]]").unwrap();
    let text = toml[..at].replace(
        "[joints.slider_joint]\npassive = true\nq0 = 0.25",
        "[joints.slider_joint]\npassive = true\nq0 = 0.0",
    ) + "[[closures]]\nname = \"slide\"\ntype = \"prismatic\"\nparent = \"world\"\nparent_xyz = [0.0, 0.0, 0.02]\nchild = \"piston\"\naxis = [1.0, 0.0, 0.0]\n";
    assert!(text.contains("q0 = 0.0\n") && !text.contains("wrist_pin"));
    let f = ScenarioFile::parse(&text, "cut.toml", Some(&dir), RobotSource::Files).unwrap();
    let (tau_cut, runs_cut) = crank_torques_and_runs(f);
    let original = ScenarioFile::read(&robots().join("slider_crank.toml")).unwrap();
    let slider = original.model.joint_index("slider_joint").unwrap();
    let (tau, runs) = crank_torques_and_runs(original);
    assert_eq!(tau.len(), tau_cut.len());
    let (mut e_tau, mut e_force, mut e_moment) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..tau.len() {
        e_tau = e_tau.max((tau[k] - tau_cut[k]).abs());
        let (slide, held) = (&runs_cut[k].closures[0], &runs[k].wrenches[slider]);
        e_force = e_force.max((slide.force_world.y - held.force_world.y).abs());
        e_moment = e_moment.max((slide.torque_world.z - held.torque_world.z).abs());
        // Along the slide, neither carries anything.
        assert!(slide.force_world.x.abs() < 1e-12 && held.actuation.abs() < 1e-12);
    }
    println!(
        "prismatic cut: crank torque {e_tau:.2e} N*m, slide force {e_force:.2e} N, moment {e_moment:.2e} N*m"
    );
    assert!(e_tau < 1e-12 && e_force < 1e-12 && e_moment < 1e-12);
}

/// The four-bar closed by a universal joint (about Z on the coupler, about the rocker's X on the
/// rocker) instead of a revolute: the planar motion needs only the rotation about Z, so the
/// mechanism moves the same, its crank torque is the same at every step (the determinate part
/// does not depend on the closure's type), and the loop has 2 redundant constraints (4
/// constraints of rank 2) where the revolute had 3.
#[test]
fn a_universal_closure_leaves_the_planar_loads_as_they_were() {
    let toml = std::fs::read_to_string(robots().join("four_bar.toml")).unwrap();
    let universal =
        toml.replace("type = \"revolute\"", "type = \"universal\"") + "axis2 = [1.0, 0.0, 0.0]\n";
    assert!(universal.contains("universal"));
    let read =
        |t: &str| ScenarioFile::parse(t, "u.toml", Some(&robots()), RobotSource::Files).unwrap();
    let f = read(&universal);
    let model = Arc::new(f.model.clone());
    let sim = Simulation::new(model, f.scenario.clone()).unwrap();
    let m = sim.mobility().unwrap();
    assert_eq!((m.constraints, m.rank, m.redundant, m.dof), (4, 2, 2, 1));
    // Against the closed form (the matrix method): the in-plane loads are the revolute's.
    check_four_bar(
        &simulate(read(&universal)),
        fb_constant,
        "four_bar.toml with a universal closure",
    );
    let (tau_u, _) = crank_torques_and_runs(f);
    let (tau, _) = crank_torques_and_runs(read(&toml));
    let worst = tau
        .iter()
        .zip(&tau_u)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!("universal closure: crank torque differs by {worst:.2e} N*m");
    assert!(worst < 1e-12, "{worst:e}");
}

/// Two inputs a review found unguarded: a closure between links the tree already holds
/// rigidly (fixed joints only between them: no loop moves), and a `<mimic>` follower, off the
/// loop, of a loop's passive joint (the coupling would not see the loop solve's motion, and the
/// follower would move on its own). Each is refused by name, never a panic or a silent run.
#[test]
fn a_rigid_closure_and_a_mimic_of_a_loop_joint_are_refused() {
    let dir = std::env::temp_dir().join(format!(
        "kinetostat-closure-refusals-{}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let inertial = "<inertial><mass value=\"1\"/><inertia ixx=\"1e-2\" ixy=\"0\" ixz=\"0\" iyy=\"1e-2\" iyz=\"0\" izz=\"1e-2\"/></inertial>";
    std::fs::write(
        dir.join("rigid.urdf"),
        format!(
            "<robot name=\"rigid\"><link name=\"world\"/>\
             <joint name=\"j1\" type=\"fixed\"><parent link=\"world\"/><child link=\"a\"/><origin xyz=\"0 0 1\"/></joint><link name=\"a\">{inertial}</link>\
             <joint name=\"j2\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/><origin xyz=\"1 0 0\"/></joint><link name=\"b\">{inertial}</link>\
             <joint name=\"j3\" type=\"revolute\"><parent link=\"b\"/><child link=\"c\"/><origin xyz=\"1 0 0\"/><axis xyz=\"0 0 1\"/><limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"10\"/></joint><link name=\"c\">{inertial}</link></robot>"
        ),
    )
    .unwrap();
    let text = "robot = \"rigid.urdf\"\ndt = 1e-3\nduration = 0.01\n[joints.j3]\nmotion = \"t\"\n[[closures]]\nname = \"weld\"\ntype = \"fixed\"\nparent = \"world\"\nparent_xyz = [1.0, 0.0, 1.0]\nchild = \"b\"\n";
    let f = ScenarioFile::parse(text, "rigid.toml", Some(&dir), RobotSource::Files).unwrap();
    let err = Simulation::new(Arc::new(f.model), f.scenario)
        .err()
        .expect("a closure across fixed joints only is refused")
        .to_string();
    assert!(err.contains("\"weld\"") && err.contains("rigidly"), "{err}");

    // The four-bar with a flag on its rocker that mimics the rocker joint.
    let urdf = std::fs::read_to_string(robots().join("four_bar.urdf")).unwrap();
    let end = urdf.rfind("</robot>").unwrap();
    let flag = format!(
        "<joint name=\"flag_joint\" type=\"revolute\"><parent link=\"rocker\"/><child link=\"flag\"/><origin xyz=\"0.1 0 0.03\"/><axis xyz=\"0 0 1\"/><limit lower=\"-6\" upper=\"6\" effort=\"10\" velocity=\"100\"/><mimic joint=\"rocker_joint\"/></joint><link name=\"flag\">{inertial}</link>\n"
    );
    std::fs::write(
        dir.join("four_bar.urdf"),
        format!("{}{flag}{}", &urdf[..end], &urdf[end..]),
    )
    .unwrap();
    let toml = std::fs::read_to_string(robots().join("four_bar.toml")).unwrap();
    let f = ScenarioFile::parse(&toml, "flag.toml", Some(&dir), RobotSource::Files).unwrap();
    let err = Simulation::new(Arc::new(f.model), f.scenario)
        .err()
        .expect("a mimic of a loop's passive joint is refused")
        .to_string();
    assert!(
        err.contains("flag_joint") && err.contains("rocker_joint") && err.contains("mimic = false"),
        "{err}"
    );
}

/// Assembling from a poor start guess: the four-bar's passive joints at 0.05 rad each, near the
/// stretched (singular) pose, where full Newton steps overshoot and stall. Halving the steps that
/// do not lower the residual reaches the open branch, whose angles at t = 0 the closed-form
/// position analysis gives (θ3 − θ2 = 1.048228227344990 and θ4 = 1.814192416271976 rad, the
/// shipped file's q0): to 1e-12 rad, the loop tolerance carried to the angles.
#[test]
fn assembly_from_a_poor_guess_reaches_the_open_branch() {
    let text = std::fs::read_to_string(robots().join("four_bar.toml"))
        .unwrap()
        .replace("q0 = 1.048228227344990", "q0 = 0.05")
        .replace("q0 = 1.814192416271976", "q0 = 0.05");
    assert_eq!(text.matches("q0 = 0.05").count(), 2);
    let f = ScenarioFile::parse(&text, "guess.toml", Some(&robots()), RobotSource::Files).unwrap();
    let model = Arc::new(f.model);
    let (coupler, rocker) = (
        model.joint_index("coupler_joint").unwrap(),
        model.joint_index("rocker_joint").unwrap(),
    );
    let mut sim = Simulation::new(model, f.scenario).unwrap();
    let r = sim.advance().unwrap();
    let (q3, q4) = (r.joints[coupler].position, r.joints[rocker].position);
    assert!(
        (q3 - 1.048_228_227_344_99).abs() < 1e-12 && (q4 - 1.814_192_416_271_976).abs() < 1e-12,
        "assembled at ({q3}, {q4})"
    );
}

/// A closure frame given upside down on the child (its axis antiparallel to the parent's when
/// closed: rpy = (π, 0, 0)) still names the same revolute line: the run is the shipped
/// four-bar's, its crank torque the same at every step to rounding (1e-12 N·m of 1.8 N·m), and
/// the redundancy the same.
#[test]
fn a_closure_frame_given_upside_down_is_the_same_revolute() {
    let toml = std::fs::read_to_string(robots().join("four_bar.toml")).unwrap();
    let flipped = toml.replace(
        "child_xyz = [0.25, 0.0, 0.0]",
        "child_xyz = [0.25, 0.0, 0.0]\nchild_rpy = [3.141592653589793, 0.0, 0.0]",
    );
    assert_ne!(flipped, toml);
    let read =
        |t: &str| ScenarioFile::parse(t, "f.toml", Some(&robots()), RobotSource::Files).unwrap();
    let f = read(&flipped);
    let sim = Simulation::new(Arc::new(f.model.clone()), f.scenario.clone()).unwrap();
    assert_eq!(sim.mobility().unwrap().redundant, 3);
    let (a, _) = crank_torques_and_runs(f);
    let (b, _) = crank_torques_and_runs(read(&toml));
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-12, "{worst:e}");
}
