//! A parallel robot with closed chains (issue 22, point 6): the planar 3-RRR manipulator of
//! `robots/planar_3rrr.urdf` + `robots/planar_3rrr.toml`, a URDF tree (leg 1 carries the
//! platform, legs 2 and 3 end at their distal links) closed by two `[[closures]]` at the wrists of
//! legs 2 and 3, driven by its three base joints. Everything the simulator reports is checked, at
//! every step, against this file's own planar solution, derived by hand from the URDF's numbers.
//! Nothing here reads the simulator's solver, and nothing compares against the program's own
//! earlier output.
//!
//! # The reference
//!
//! Every axis is +Z and the robot moves in the world XY plane (gravity −Y, in the plane). Leg i
//! has its base point B_i, its proximal link at angle θ_i (the driver, its law's own derivatives
//! by hand), its elbow E_i = B_i + L1 e(θ_i), its distal link at angle ψ_i, and meets the
//! platform (frame origin o at P_1, angle φ, attachment points a_i in its frame) at
//! P_i = o + R(φ) a_i. The loop equations, six in the six unknowns x = (o, φ, ψ_1, ψ_2, ψ_3):
//!
//! `r_i(x) = B_i + L1 e(θ_i) + L2 e(ψ_i) − o − R(φ) a_i = 0`, i = 1, 2, 3.
//!
//! * **Positions**: Newton on r(x) = 0 from the home pose (platform centred and level), to the
//!   last bit ([`fk_positions`]). Second method (the self-check): the distance form, three
//!   equations `|o + R(φ) a_i − E_i|² = L2²` in (o, φ) only, by its own Newton ([`fk_circles`]),
//!   then ψ_i = the angle of P_i − E_i.
//! * **Rates, analytically**: r(x(t), θ(t)) = 0 differentiated once and twice,
//!   `J ẋ = −L1 θ̇_i e⊥(θ_i)` and
//!   `J ẍ = −(L1 θ̈_i e⊥(θ_i) − L1 θ̇_i² e(θ_i) − L2 ψ̇_i² e(ψ_i) + φ̇² R(φ) a_i)` per leg, with J = ∂r/∂x (rows per leg: −1 on o, −R(φ) a_i⊥ on φ,
//!   L2 e⊥(ψ_i) on ψ_i), two 6 × 6 solves by Gaussian elimination ([`kinematics`]). Checked
//!   against fourth-order differences of the positions, and by the loop itself: each distal tip's
//!   velocity and acceleration equal those of its attachment point on the platform.
//! * **Loads, the matrix method**: the 24 planar Newton–Euler equations of the eight moving
//!   bodies (three proximal, three distal links, the platform and its welded payload: force x,
//!   force y and moment about the centre of mass each) in the 24 unknowns (the three base pins'
//!   forces and input torques, the three elbows', the three wrists' pin forces, two of them the
//!   closures', and the payload weld's force and moment), one Gaussian elimination with partial
//!   pivoting per step ([`loads`]). Self-checked by two other methods: a sequential elimination
//!   (the platform with its payload as one body and each distal link's moment about its elbow
//!   give the wrist forces, a 6 × 6 solve; then every other load by force and moment balances,
//!   [`loads_sequential`]), and for the input torques the principle of virtual power, τ_i =
//!   Σ_bodies (m (a_c − g) · ∂v_c/∂θ̇_i + I α ∂ω/∂θ̇_i), which needs no pin force at all
//!   ([`torques_virtual_power`]).
//!
//! # What is compared
//!
//! Two planar loops of revolutes in 3-D are over-constrained: each revolute closure's five
//! constraints have rank 2 (its in-plane force), so the two give 10 constraints of rank 4, 6
//! redundant, and the out-of-plane reactions (force z, torque x and y) of every joint on the loops
//! are statically indeterminate. Only the determinate part is compared: the driven joints' torques,
//! every pin's in-plane force, and the payload weld's whole wrench (a leaf of the tree: all of it
//! determinate). The power balance `Σ τ_i θ̇_i = d(T + V)/dt` holds whatever the indeterminate
//! part, from link twists this file derives itself from the reported joint states (the helpers of
//! `common/link_energy.rs`; the planar helpers, shared with `closed_chains.rs`, are in
//! `common/planar.rs`).

use crate::common::link_energy::{energy_rates, link_motions};
use crate::common::loops::loop_gap;
use crate::common::planar::{
    Body2, Carries, Compare, Joint2, Motion2, V2, check_link_motions, check_pin, cross, d1, demand,
    gauss, perp, planar_solve, rot, samples, v2, wrap,
};
use kinetostat::dynamics::sim::Simulation;
use kinetostat::dynamics::wrench::JointWrench;
use kinetostat::model::Model;
use kinetostat::run::scenario_file::ScenarioFile;
use nalgebra::{Matrix3, Point3, Vector3};
use std::f64::consts::PI;
use std::path::PathBuf;
use std::sync::Arc;

/// Gravity's magnitude (m/s²), along −Y.
const G: f64 = 9.81;

/// Loads and rates against the closed form, relative to the run's largest magnitude of each
/// quantity. Both sides are exact to rounding: the reference's positions are Newton-converged to
/// the last bit and its rates and loads are small linear solves (a 6 × 6 and a 24 × 24, which its
/// two other load methods reproduce to 1e-15 relative); the simulator's loop positions are
/// converged to 1e-12 in the residual, its rates exact from the constraint Jacobian. 1e-10 leaves
/// a factor of 7 over the position bound below, and is eight orders below a modelling error (a
/// wrong inertia, a missing term, a wrong sign: 1e-3 to 1).
const REL_TOL: f64 = 1e-10;

/// Positions and the platform's pose (m, rad), absolute: Newton's 1e-12 residual over the loop
/// Jacobian's smallest singular value (the 6 × 6 ∂r/∂x of [`loop_equations`], at least 0.072 over
/// the run, computed when choosing the dimensions) is 1.4e-11; 1e-10 leaves a factor of 7.
const POS_TOL: f64 = 1e-10;

/// The closures' gap at the reported positions (the distance of each closure's two frame origins
/// by the model's forward kinematics, m), against the loop solve's stated convergence (issue 22,
/// point 2: 1e-12 in the residual, whose force rows are that distance's components).
const RESIDUAL_TOL: f64 = 1e-12;

fn robots() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots")
}

// ---------------------------------------------------------------------------------------------
// The robot (robots/planar_3rrr.urdf): the URDF's decimal numbers, as written there.

/// Proximal and distal link lengths (m): B_i → E_i and E_i → P_i.
const L1: f64 = 0.25;
const L2: f64 = 0.25;
/// 0.4 cos 30° and 0.1 cos 30°, to the URDF's digits.
const SB: f64 = 0.346410161513775;
const SP: f64 = 0.0866025403784439;
/// The base points B_i (m, world), at 90, 210 and 330 deg on a circle of 0.4 m.
const BASE: [[f64; 2]; 3] = [[0.0, 0.4], [-SB, -0.2], [SB, -0.2]];
/// The attachment points P_i in the platform's frame (its origin is P_1).
const ATTACH: [[f64; 2]; 3] = [[0.0, 0.0], [-SP, -0.15], [SP, -0.15]];
/// The platform's centre C in its frame (the attachment circle's centre, radius 0.1 m).
const CENTRE: [f64; 2] = [0.0, -0.1];
/// The payload's weld: at C (0.01 m above the plate), turned 0.5 rad about Z.
const MOUNT: [f64; 2] = [0.0, -0.1];
const MOUNT_YAW: f64 = 0.5;
/// The payload's CoM height above its weld (m): the only out-of-plane number of a determinate
/// load (the weld's moments about X and Y).
const PAYLOAD_COM_Z: f64 = 0.03;

const PROXIMAL: Body2 = Body2 {
    m: 0.6,
    c: [0.11, 0.006],
    izz: 3.5e-3,
};
const DISTAL: Body2 = Body2 {
    m: 0.4,
    c: [0.13, -0.005],
    izz: 2.2e-3,
};
const PLATFORM: Body2 = Body2 {
    m: 0.5,
    c: [0.004, -0.097],
    izz: 2.5e-3,
};
const PAYLOAD: Body2 = Body2 {
    m: 1.5,
    c: [0.01, 0.005],
    izz: 1.2e-3,
};

/// The drivers' laws of robots/planar_3rrr.toml: θ_i = θ_i0 + 0.15 sin(2π t + phase_i). The
/// home angles θ_i0 are the inverse kinematics of the platform centred at the world origin and
/// level, every elbow on the left of its leg's line B_i → P_i (seen from B_i): printed to 15
/// decimals into the file, and used here as printed.
const TH0: [f64; 3] = [-0.643501108793284, 1.450893993599911, -2.73789621118648];
const AMP: f64 = 0.15;
const PHASE: [f64; 3] = [0.0, 2.5, 1.0];
/// The laws as the file writes them (checked against it).
const LAWS: [&str; 3] = [
    "-0.643501108793284 + 0.15*sin(2*PI*t)",
    "1.450893993599911 + 0.15*sin(2*PI*t + 2.5)",
    "-2.737896211186480 + 0.15*sin(2*PI*t + 1.0)",
];

fn drivers(t: f64) -> [(f64, f64, f64); 3] {
    let w = 2.0 * PI;
    std::array::from_fn(|i| {
        let (s, c) = (w * t + PHASE[i]).sin_cos();
        (TH0[i] + AMP * s, AMP * w * c, -AMP * w * w * s)
    })
}

// ---------------------------------------------------------------------------------------------
// Planar mechanics (the rest is shared, in common/planar.rs).

fn p2(a: [f64; 2]) -> V2 {
    v2(a[0], a[1])
}

/// The unit vector at `angle` from +X.
fn e(angle: f64) -> V2 {
    v2(angle.cos(), angle.sin())
}

fn gravity2() -> V2 {
    v2(0.0, -G)
}

// ---------------------------------------------------------------------------------------------
// Kinematics.

/// The home pose: the platform's centre at the world origin, level (φ = 0, so o = −C), and the
/// distal angles of the working mode there (every elbow on the left of B_i → P_i). The start
/// guess of both position solves.
fn home() -> [f64; 6] {
    let mut x = [0.0, -CENTRE[1], 0.0, 0.0, 0.0, 0.0];
    for i in 0..3 {
        let (b, p) = (p2(BASE[i]), p2(ATTACH[i]) - p2(CENTRE));
        let d = p - b;
        let h = (L1 * L1 - d.norm_squared() / 4.0).sqrt();
        let elbow = b + d / 2.0 + perp(d.normalize()) * h;
        x[3 + i] = (p - elbow).y.atan2((p - elbow).x);
    }
    x
}

/// The loop equations' residual r(x) and Jacobian ∂r/∂x at the drivers' angles `th`, x = (o, φ,
/// ψ_1, ψ_2, ψ_3); rows 2 i, 2 i + 1 are leg i's.
fn loop_equations(th: [f64; 3], x: &[f64; 6]) -> ([f64; 6], [[f64; 6]; 6]) {
    let mut r = [0.0; 6];
    let mut j = [[0.0; 6]; 6];
    for i in 0..3 {
        let ra = rot(x[2], p2(ATTACH[i]));
        let res = p2(BASE[i]) + e(th[i]) * L1 + e(x[3 + i]) * L2 - v2(x[0], x[1]) - ra;
        let dphi = -perp(ra);
        let dpsi = perp(e(x[3 + i])) * L2;
        for k in 0..2 {
            r[2 * i + k] = res[k];
            j[2 * i + k][k] = -1.0;
            j[2 * i + k][2] = dphi[k];
            j[2 * i + k][3 + i] = dpsi[k];
        }
    }
    (r, j)
}

/// Solves J y = rhs (6 × 6).
fn solve6(j: &[[f64; 6]; 6], rhs: &[f64; 6]) -> [f64; 6] {
    let a = (0..6)
        .map(|r| {
            let mut row = j[r].to_vec();
            row.push(rhs[r]);
            row
        })
        .collect();
    gauss(a).try_into().unwrap()
}

/// The forward kinematics by Newton on the loop equations from the home pose: until the step is
/// below 1e-15 (then one more, to land at rounding). Asserts convergence.
fn fk_positions(th: [f64; 3]) -> [f64; 6] {
    let mut x = home();
    let mut small = 0;
    for _ in 0..50 {
        let (r, j) = loop_equations(th, &x);
        let dx = solve6(&j, &r.map(|v| -v));
        for k in 0..6 {
            x[k] += dx[k];
        }
        if dx.iter().all(|d| d.abs() < 1e-15) {
            small += 1;
            if small == 2 {
                let (r, _) = loop_equations(th, &x);
                assert!(r.iter().all(|v| v.abs() < 1e-15), "residual {r:?}");
                return x;
            }
        }
    }
    panic!("the loop equations did not converge at {th:?}");
}

/// The second position method: the distance form `|o + R(φ) a_i − E_i|² − L2² = 0` (three
/// equations in (o, φ), the distal angles eliminated), by Newton from the home pose; then ψ_i
/// from P_i − E_i.
fn fk_circles(th: [f64; 3]) -> [f64; 6] {
    let h = home();
    let mut y = [h[0], h[1], h[2]];
    let elbows: [V2; 3] = std::array::from_fn(|i| p2(BASE[i]) + e(th[i]) * L1);
    for _ in 0..60 {
        let mut a = vec![vec![0.0; 4]; 3];
        for i in 0..3 {
            let ra = rot(y[2], p2(ATTACH[i]));
            let d = v2(y[0], y[1]) + ra - elbows[i];
            a[i][0] = 2.0 * d.x;
            a[i][1] = 2.0 * d.y;
            a[i][2] = 2.0 * d.dot(&perp(ra));
            a[i][3] = -(d.norm_squared() - L2 * L2);
        }
        let dy = gauss(a);
        for k in 0..3 {
            y[k] += dy[k];
        }
        if dy.iter().all(|d| d.abs() < 1e-16) {
            break;
        }
    }
    let mut x = [y[0], y[1], y[2], 0.0, 0.0, 0.0];
    for i in 0..3 {
        let d = v2(y[0], y[1]) + rot(y[2], p2(ATTACH[i])) - elbows[i];
        x[3 + i] = d.y.atan2(d.x);
    }
    x
}

/// The closed-form kinematics at one instant: the drivers θ_i, the distal angles ψ_i, the
/// platform's angle φ, each (angle, rate, acceleration), and the platform frame's origin o (P_1)
/// with its velocity and acceleration.
#[derive(Clone, Copy, Debug)]
struct Kin {
    th: [(f64, f64, f64); 3],
    psi: [(f64, f64, f64); 3],
    phi: (f64, f64, f64),
    o: (V2, V2, V2),
}

/// The rates from the loop equations differentiated once and twice (see the module's text): two
/// 6 × 6 solves with the Newton Jacobian.
fn kinematics_of(th: [(f64, f64, f64); 3]) -> Kin {
    let angles = th.map(|t| t.0);
    let x = fk_positions(angles);
    let (_, j) = loop_equations(angles, &x);
    let mut rhs = [0.0; 6];
    for i in 0..3 {
        let v = perp(e(th[i].0)) * (-L1 * th[i].1);
        rhs[2 * i] = v.x;
        rhs[2 * i + 1] = v.y;
    }
    let xd = solve6(&j, &rhs);
    for i in 0..3 {
        let (t, td, tdd) = th[i];
        let ra = rot(x[2], p2(ATTACH[i]));
        let v = perp(e(t)) * (L1 * tdd)
            - e(t) * (L1 * td * td)
            - e(x[3 + i]) * (L2 * xd[3 + i] * xd[3 + i])
            + ra * (xd[2] * xd[2]);
        rhs[2 * i] = -v.x;
        rhs[2 * i + 1] = -v.y;
    }
    let xdd = solve6(&j, &rhs);
    Kin {
        th,
        psi: std::array::from_fn(|i| (x[3 + i], xd[3 + i], xdd[3 + i])),
        phi: (x[2], xd[2], xdd[2]),
        o: (v2(x[0], x[1]), v2(xd[0], xd[1]), v2(xdd[0], xdd[1])),
    }
}

fn kinematics(t: f64) -> Kin {
    kinematics_of(drivers(t))
}

/// The eight bodies' motions in their URDF frames: 0–2 the proximal links (at B_i, turned θ_i),
/// 3–5 the distal links (at E_i, turned ψ_i), 6 the platform (at P_1 by leg 1, turned φ), 7 the
/// payload (at the weld, turned φ + 0.5).
fn motions(k: &Kin) -> [Motion2; 8] {
    let prox: [Motion2; 3] = std::array::from_fn(|i| Motion2::about(p2(BASE[i]), k.th[i]));
    let dist: [Motion2; 3] = std::array::from_fn(|i| prox[i].carry(v2(L1, 0.0), k.psi[i]));
    let platform = dist[0].carry(v2(L2, 0.0), k.phi);
    let payload = platform.carry(p2(MOUNT), (k.phi.0 + MOUNT_YAW, k.phi.1, k.phi.2));
    [
        prox[0], prox[1], prox[2], dist[0], dist[1], dist[2], platform, payload,
    ]
}

const BODIES: [Body2; 8] = [
    PROXIMAL, PROXIMAL, PROXIMAL, DISTAL, DISTAL, DISTAL, PLATFORM, PAYLOAD,
];

/// The platform's pose: its centre C (world) and its angle.
fn platform_pose(k: &Kin) -> (V2, f64) {
    (k.o.0 + rot(k.phi.0, p2(CENTRE)), k.phi.0)
}

// ---------------------------------------------------------------------------------------------
// Loads.

/// The determinate loads, each what the first-named body exerts on the second.
#[derive(Clone, Copy, Debug)]
struct Loads {
    /// The input torques on the proximal links (N·m about +Z).
    tau: [f64; 3],
    /// Ground on proximal_i at B_i.
    base: [V2; 3],
    /// proximal_i on distal_i at E_i.
    elbow: [V2; 3],
    /// distal_i on the platform at P_i (i = 0: wrist_joint_1; 1, 2: the closures wrist_2, wrist_3).
    wrist: [V2; 3],
    /// The platform on the payload at the weld, and its moment about the weld (about +Z).
    weld: V2,
    weld_m: f64,
}

/// The matrix method: 24 equations, 24 unknowns, one elimination.
fn loads(k: &Kin) -> Loads {
    let m = motions(k);
    let pin = |parent, child, at| Joint2 {
        parent,
        child,
        at,
        carries: Carries::Pin,
    };
    let mut joints = Vec::new();
    for (i, prox) in m.iter().take(3).enumerate() {
        joints.push(Joint2 {
            parent: None,
            child: i,
            at: prox.o,
            carries: Carries::PinAndMoment,
        });
    }
    for i in 0..3 {
        joints.push(pin(Some(i), 3 + i, m[3 + i].o));
    }
    for i in 0..3 {
        joints.push(pin(Some(3 + i), 6, m[3 + i].point(v2(L2, 0.0))));
    }
    joints.push(Joint2 {
        parent: Some(6),
        child: 7,
        at: m[7].o,
        carries: Carries::PinAndMoment,
    });
    let bodies: Vec<_> = BODIES.iter().copied().zip(m).collect();
    let x = planar_solve(&bodies, &joints, gravity2());
    Loads {
        tau: std::array::from_fn(|i| x[i].1),
        base: std::array::from_fn(|i| x[i].0),
        elbow: std::array::from_fn(|i| x[3 + i].0),
        wrist: std::array::from_fn(|i| x[6 + i].0),
        weld: x[9].0,
        weld_m: x[9].1,
    }
}

/// The sequential elimination (the self-check's second method). The platform with its payload,
/// one rigid body, demands (F, M about o); distal link i demands (f_i, m_i about E_i), where its
/// elbow pin carries no moment. The wrist forces W_i (distal_i on the platform at P_i) then solve
/// `Σ W_i = F`, `Σ (P_i − o) × W_i = M`, `(P_i − E_i) × (−W_i) = m_i` (six equations); then the
/// elbows `f_i + W_i`, the base pins `f_prox,i + elbow_i` and the torques
/// `τ_i = M_prox,i(B_i) + (E_i − B_i) × elbow_i`; the weld: the payload's own demand.
fn loads_sequential(k: &Kin) -> Loads {
    let m = motions(k);
    let o = m[6].o;
    let (fp, mp) = demand(&PLATFORM, &m[6], o, gravity2());
    let (fl, ml) = demand(&PAYLOAD, &m[7], o, gravity2());
    let (f, mo) = (fp + fl, mp + ml);
    let elbows: [V2; 3] = std::array::from_fn(|i| m[3 + i].o);
    let tips: [V2; 3] = std::array::from_fn(|i| m[3 + i].point(v2(L2, 0.0)));
    let mut a = vec![vec![0.0; 7]; 6];
    for i in 0..3 {
        // Unknowns W_i = (a[.][2i], a[.][2i+1]).
        a[0][2 * i] = 1.0;
        a[1][2 * i + 1] = 1.0;
        let r = tips[i] - o;
        a[2][2 * i] = -r.y;
        a[2][2 * i + 1] = r.x;
        let (_, md) = demand(&DISTAL, &m[3 + i], elbows[i], gravity2());
        let q = tips[i] - elbows[i];
        a[3 + i][2 * i] = q.y;
        a[3 + i][2 * i + 1] = -q.x;
        a[3 + i][6] = md;
    }
    a[0][6] = f.x;
    a[1][6] = f.y;
    a[2][6] = mo;
    let w = gauss(a);
    let wrist: [V2; 3] = std::array::from_fn(|i| v2(w[2 * i], w[2 * i + 1]));
    let elbow: [V2; 3] =
        std::array::from_fn(|i| demand(&DISTAL, &m[3 + i], elbows[i], gravity2()).0 + wrist[i]);
    let base: [V2; 3] =
        std::array::from_fn(|i| demand(&PROXIMAL, &m[i], m[i].o, gravity2()).0 + elbow[i]);
    let tau = std::array::from_fn(|i| {
        let (_, mb) = demand(&PROXIMAL, &m[i], m[i].o, gravity2());
        mb + cross(elbows[i] - m[i].o, elbow[i])
    });
    let (weld, weld_m) = demand(&PAYLOAD, &m[7], m[7].o, gravity2());
    Loads {
        tau,
        base,
        elbow,
        wrist,
        weld,
        weld_m,
    }
}

/// The input torques by virtual power (the third method): for the velocity field of θ̇_i = 1 (the
/// other drivers held), every ideal joint's reaction does no work and τ_i equals the power of the
/// bodies' demands, `Σ_b m_b (a_c,b − g) · v_c,b + I_b α_b ω_b`.
fn torques_virtual_power(k: &Kin) -> [f64; 3] {
    let m = motions(k);
    std::array::from_fn(|i| {
        let th = std::array::from_fn(|j| (k.th[j].0, if i == j { 1.0 } else { 0.0 }, 0.0));
        let unit = motions(&kinematics_of(th));
        (0..8)
            .map(|b| {
                let body = &BODIES[b];
                let f = (m[b].acc(body.com()) - gravity2()) * body.m;
                f.dot(&unit[b].vel(body.com())) + body.izz * m[b].al * unit[b].w
            })
            .sum()
    })
}

/// The payload weld's whole wrench (platform on payload, about the weld's origin, world axes):
/// F = m (a_c − g) with no Z component, M = I_zz α ẑ + (c − W) × F, c − W with its height 0.03 m
/// (the payload's principal axes along Z: ω × I ω = 0 and I α is along Z).
fn weld_wrench(k: &Kin) -> (Vector3<f64>, Vector3<f64>) {
    let m = motions(k)[7];
    let (f, _) = demand(&PAYLOAD, &m, m.o, gravity2());
    let d = rot(m.th, PAYLOAD.com());
    let f3 = Vector3::new(f.x, f.y, 0.0);
    let r = Vector3::new(d.x, d.y, PAYLOAD_COM_Z);
    (
        f3,
        Vector3::new(0.0, 0.0, PAYLOAD.izz * m.al) + r.cross(&f3),
    )
}

// ---------------------------------------------------------------------------------------------
// The joint positions of the URDF tree.

const BASE_JOINTS: [&str; 3] = ["base_joint_1", "base_joint_2", "base_joint_3"];
const ELBOW_JOINTS: [&str; 3] = ["elbow_joint_1", "elbow_joint_2", "elbow_joint_3"];
const WRISTS: [&str; 3] = ["wrist_joint_1", "wrist_2", "wrist_3"];

/// The tree's joints (by name) from the closed form: base θ_i, elbow ψ_i − θ_i, leg 1's wrist
/// φ − ψ_1 (the payload weld has no coordinate).
fn states(k: &Kin) -> Vec<(&'static str, (f64, f64, f64))> {
    let minus = |a: (f64, f64, f64), b: (f64, f64, f64)| (a.0 - b.0, a.1 - b.1, a.2 - b.2);
    let mut s = Vec::new();
    for i in 0..3 {
        s.push((BASE_JOINTS[i], k.th[i]));
        s.push((ELBOW_JOINTS[i], minus(k.psi[i], k.th[i])));
    }
    s.push(("wrist_joint_1", minus(k.phi, k.psi[0])));
    s
}

fn q_of(model: &Model, states: &[(&str, (f64, f64, f64))]) -> Vec<f64> {
    let mut q = vec![0.0; model.joints.len()];
    for &(name, s) in states {
        q[model.joint_index(name).unwrap()] = s.0;
    }
    q
}

// ---------------------------------------------------------------------------------------------
// The closed form by itself.

/// The two position methods agree, the loops close, the assembly stays the home pose's (every
/// elbow left of its leg's line B_i → P_i), and the motion stays far from singularities: each
/// leg's elbow angle (|sin(ψ_i − θ_i)|, 0 when a leg is stretched or folded) and the platform's
/// Jacobian (rows: the distal line's direction and its moment arm about C over 0.1 m; singular
/// when the three distal lines meet in a point or are parallel, the parallel singularity).
#[test]
fn closed_form_3rrr_positions_two_ways() {
    let mut worst: f64 = 0.0;
    let (mut min_sin, mut max_cond): (f64, f64) = (1.0, 0.0);
    let (mut lo, mut hi) = ([f64::MAX; 3], [f64::MIN; 3]);
    let mut last: Option<[f64; 6]> = None;
    for t in samples(1001, 0.0, 1.0) {
        let th = drivers(t).map(|d| d.0);
        let (a, b) = (fk_positions(th), fk_circles(th));
        for k in 0..6 {
            worst = worst.max(if k < 2 {
                (a[k] - b[k]).abs()
            } else {
                wrap(a[k] - b[k]).abs()
            });
        }
        // The loops close: each distal tip on its attachment point (terms ≤ 0.4 m: 1e-15).
        let (r, _) = loop_equations(th, &a);
        assert!(r.iter().all(|v| v.abs() < 1e-15), "t = {t}: {r:?}");
        // Continuity: 1 ms moves nothing by more than a few mm or mrad.
        if let Some(l) = last {
            assert!(
                (0..6).all(|k| (a[k] - l[k]).abs() < 5e-3),
                "t = {t}: a jump"
            );
        }
        last = Some(a);
        let mut rows = Matrix3::zeros();
        for i in 0..3 {
            let elbow = p2(BASE[i]) + e(th[i]) * L1;
            let tip = elbow + e(a[3 + i]) * L2;
            // The working mode: the elbow on the left of B_i → P_i.
            assert!(
                cross(tip - p2(BASE[i]), elbow - p2(BASE[i])) > 0.0,
                "t = {t}: leg {i}'s elbow changed sides"
            );
            min_sin = min_sin.min((a[3 + i] - th[i]).sin().abs());
            let u = e(a[3 + i]);
            let centre = v2(a[0], a[1]) + rot(a[2], p2(CENTRE));
            rows[(i, 0)] = u.x;
            rows[(i, 1)] = u.y;
            rows[(i, 2)] = cross(tip - centre, u) / 0.1;
        }
        let sv = rows.singular_values();
        max_cond = max_cond.max(sv.max() / sv.min());
        let c = v2(a[0], a[1]) + rot(a[2], p2(CENTRE));
        for (j, v) in [c.x, c.y, a[2]].into_iter().enumerate() {
            lo[j] = lo[j].min(v);
            hi[j] = hi[j].max(v);
        }
    }
    println!("positions, Newton on the loop vs the distance form: {worst:.2e}");
    println!(
        "min |sin(elbow angle)| {min_sin:.4}, max condition of the platform Jacobian {max_cond:.4}"
    );
    println!(
        "platform centre x in [{:.5}, {:.5}] m, y in [{:.5}, {:.5}] m, angle in [{:.5}, {:.5}] rad",
        lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]
    );
    // Both are Newton-converged solutions of equations of order 0.1–1: a few roundings, 1e-14.
    assert!(worst < 1e-14);
    // The URDF's comment states these margins.
    assert!(min_sin > 0.89, "a leg near its singularity: {min_sin}");
    assert!(
        max_cond < 1.51,
        "the platform near a parallel singularity: {max_cond}"
    );
}

/// The rates against fourth-order differences of the positions (and of the rates), at 97
/// instants: bound 1e-7 of each quantity's scale, far above the differences' error (see [`d1`])
/// and far below a wrong term (≳ 1e-3). And exactly, by the loop: each distal tip's velocity and
/// acceleration are those of its attachment point on the platform (1e-12 of the scale: products
/// of order 1).
#[test]
fn closed_form_3rrr_rates_are_the_derivatives_of_its_positions() {
    let mut c = Compare::new("3-RRR rates vs differences", REL_TOL);
    for t in samples(97, 0.01, 0.99) {
        let k = kinematics(t);
        let q = |f: fn(&Kin) -> f64| move |t: f64| f(&kinematics(t));
        type Get = fn(&Kin) -> f64;
        let rows: [(&str, Get, Get); 12] = [
            ("phi'", |k| k.phi.0, |k| k.phi.1),
            ("phi''", |k| k.phi.1, |k| k.phi.2),
            ("ox'", |k| k.o.0.x, |k| k.o.1.x),
            ("ox''", |k| k.o.1.x, |k| k.o.2.x),
            ("oy'", |k| k.o.0.y, |k| k.o.1.y),
            ("oy''", |k| k.o.1.y, |k| k.o.2.y),
            ("psi1'", |k| k.psi[0].0, |k| k.psi[0].1),
            ("psi1''", |k| k.psi[0].1, |k| k.psi[0].2),
            ("psi2'", |k| k.psi[1].0, |k| k.psi[1].1),
            ("psi2''", |k| k.psi[1].1, |k| k.psi[1].2),
            ("psi3'", |k| k.psi[2].0, |k| k.psi[2].1),
            ("psi3''", |k| k.psi[2].1, |k| k.psi[2].2),
        ];
        for (name, of, rate) in rows {
            c.scalar(name, t, d1(&q(of), t), rate(&k));
        }
        for (i, d) in drivers(t).iter().enumerate() {
            let th_of = move |t: f64| drivers(t)[i].0;
            let thd_of = move |t: f64| drivers(t)[i].1;
            c.scalar(&format!("theta{}'", i + 1), t, d1(&th_of, t), d.1);
            c.scalar(&format!("theta{}''", i + 1), t, d1(&thd_of, t), d.2);
        }
    }
    c.set_tol(1e-7);
    c.finish();
    let mut c = Compare::new(
        "3-RRR rates: the loop's velocity and acceleration closure",
        REL_TOL,
    );
    for t in samples(201, 0.0, 1.0) {
        let m = motions(&kinematics(t));
        for i in 1..3 {
            let (tip, att) = (v2(L2, 0.0), p2(ATTACH[i]));
            c.add(
                "tip vs attachment velocity",
                t,
                (m[3 + i].vel(tip) - m[6].vel(att)).norm(),
                m[6].vel(att).norm(),
            );
            c.add(
                "tip vs attachment acceleration",
                t,
                (m[3 + i].acc(tip) - m[6].acc(att)).norm(),
                m[6].acc(att).norm(),
            );
        }
    }
    c.set_tol(1e-12);
    c.finish();
}

/// The loads three ways at 201 instants: the matrix method, the sequential elimination (every
/// load) and virtual power (the torques). Different orders of the same equations, or none of
/// the pin forces at all: they agree to rounding. 1e-12 of each quantity's scale: a 24 × 24
/// elimination (~1e-14) with room.
#[test]
fn closed_form_3rrr_loads_three_ways() {
    let mut c = Compare::new(
        "3-RRR loads: matrix method vs sequential vs virtual power",
        REL_TOL,
    );
    for t in samples(201, 0.0, 1.0) {
        let k = kinematics(t);
        let (m, s, vp) = (loads(&k), loads_sequential(&k), torques_virtual_power(&k));
        for i in 0..3 {
            c.scalar(&format!("tau{} (sequential)", i + 1), t, s.tau[i], m.tau[i]);
            let vp = vp[i];
            c.scalar(&format!("tau{} (virtual power)", i + 1), t, vp, m.tau[i]);
            for (n, x, y) in [
                ("base", s.base[i], m.base[i]),
                ("elbow", s.elbow[i], m.elbow[i]),
                ("wrist", s.wrist[i], m.wrist[i]),
            ] {
                c.planar(
                    &format!("{n}{} force", i + 1),
                    t,
                    &Vector3::new(x.x, x.y, 0.0),
                    y,
                );
            }
        }
        c.planar(
            "weld force",
            t,
            &Vector3::new(s.weld.x, s.weld.y, 0.0),
            m.weld,
        );
        c.scalar("weld moment", t, s.weld_m, m.weld_m);
        // The 3-D weld wrench's in-plane part is the planar one.
        let (f, mw) = weld_wrench(&k);
        c.planar("weld force (3-D form)", t, &f, m.weld);
        c.scalar("weld moment z (3-D form)", t, mw.z, m.weld_m);
    }
    c.set_tol(1e-12);
    c.finish();
}

/// A `[[closures]]` entry as the shipped file states it, read with the `toml` crate (not the
/// program's reader).
struct ShippedClosure {
    name: String,
    parent: String,
    parent_xyz: Vector3<f64>,
    child: String,
    child_xyz: Vector3<f64>,
}

/// The closed form against the URDF and the shipped scenario file, before any simulation:
/// * the constants here are the URDF's masses, CoMs and inertias (z), the payload's CoM height;
/// * at the closed-form joint positions the model's forward kinematics puts every link frame where
///   the planar motion says (origin and angle about Z, every Z axis along Z) and closes both loops
///   at the closure frames of the file;
/// * the file's laws are [`LAWS`], its closures the two wrists, its start positions `q0` the
///   closed form's at t = 0 (to the 15 decimals printed).
///
/// Tolerances: forward kinematics over lengths ≤ 0.7 m, a few rotations (rounding ~1e-16 m
/// each): 1e-13; the URDF's numbers parse from the same decimal text: exact, 1e-15 allows a
/// product with an identity rotation.
#[test]
fn closed_form_3rrr_poses_close_the_loops_in_the_urdf() {
    let model = Model::from_urdf_file(robots().join("planar_3rrr.urdf")).unwrap();
    let links: [(&str, Body2); 8] = [
        ("proximal_1", PROXIMAL),
        ("proximal_2", PROXIMAL),
        ("proximal_3", PROXIMAL),
        ("distal_1", DISTAL),
        ("distal_2", DISTAL),
        ("distal_3", DISTAL),
        ("platform", PLATFORM),
        ("payload", PAYLOAD),
    ];
    for (name, b) in &links {
        let l = &model.links[model.link_index(name).unwrap()];
        assert_eq!(l.mass, b.m, "{name} mass");
        assert!(
            (l.com - Vector3::new(b.c[0], b.c[1], l.com.z)).norm() < 1e-15,
            "{name} CoM {:?}",
            l.com
        );
        assert!(
            (l.inertia[(2, 2)] - b.izz).abs() < 1e-15,
            "{name} izz {}",
            l.inertia[(2, 2)]
        );
        // Principal axes along Z: no products of inertia with Z (the planar loads' assumption).
        assert_eq!((l.inertia[(0, 2)], l.inertia[(1, 2)]), (0.0, 0.0), "{name}");
    }
    let payload = &model.links[model.link_index("payload").unwrap()];
    assert_eq!(payload.com.z, PAYLOAD_COM_Z);
    let text = std::fs::read_to_string(robots().join("planar_3rrr.toml")).unwrap();
    let file: toml::Table = toml::from_str(&text).unwrap();
    let closures: Vec<ShippedClosure> = file["closures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let xyz = |k: &str| {
                let a = c[k].as_array().unwrap();
                Vector3::new(
                    a[0].as_float().unwrap(),
                    a[1].as_float().unwrap(),
                    a[2].as_float().unwrap(),
                )
            };
            assert_eq!(c["type"].as_str(), Some("revolute"));
            let axis = c["axis"].as_array().unwrap();
            assert_eq!(
                axis.iter()
                    .map(|v| v.as_float().unwrap())
                    .collect::<Vec<_>>(),
                [0.0, 0.0, 1.0]
            );
            ShippedClosure {
                name: c["name"].as_str().unwrap().to_string(),
                parent: c["parent"].as_str().unwrap().to_string(),
                parent_xyz: xyz("parent_xyz"),
                child: c["child"].as_str().unwrap().to_string(),
                child_xyz: xyz("child_xyz"),
            }
        })
        .collect();
    assert_eq!(
        closures.iter().map(|c| c.name.as_str()).collect::<Vec<_>>(),
        ["wrist_2", "wrist_3"]
    );
    for (i, c) in closures.iter().enumerate() {
        assert_eq!(c.parent, format!("distal_{}", i + 2));
        assert_eq!(c.child, "platform");
        assert_eq!(
            (c.child_xyz.x, c.child_xyz.y),
            (ATTACH[i + 1][0], ATTACH[i + 1][1])
        );
    }
    let joints = file["joints"].as_table().unwrap();
    for (i, law) in LAWS.iter().enumerate() {
        assert_eq!(joints[BASE_JOINTS[i]]["motion"].as_str(), Some(*law));
        assert_eq!(
            law.split(' ').next().unwrap().parse::<f64>().unwrap(),
            TH0[i]
        );
    }
    for t in samples(61, 0.0, 1.0) {
        let k = kinematics(t);
        let poses = model.forward_kinematics(&q_of(&model, &states(&k)));
        for ((name, _), mo) in links.iter().zip(motions(&k)) {
            let pose = poses[model.link_index(name).unwrap()];
            let o = pose.translation.vector;
            let z = pose.rotation * Vector3::z();
            let x = pose.rotation * Vector3::x();
            assert!(
                (v2(o.x, o.y) - mo.o).norm() < 1e-13
                    && (z - Vector3::z()).norm() < 1e-13
                    && wrap(x.y.atan2(x.x) - mo.th).abs() < 1e-13,
                "t = {t}: {name}'s frame at {o:?} turned {}, the closed form's at {:?} turned {}",
                x.y.atan2(x.x),
                mo.o,
                mo.th
            );
        }
        for c in &closures {
            let (p, ch) = (
                model.link_index(&c.parent).unwrap(),
                model.link_index(&c.child).unwrap(),
            );
            let gap =
                (poses[p] * Point3::from(c.parent_xyz)) - (poses[ch] * Point3::from(c.child_xyz));
            assert!(gap.norm() < 1e-13, "t = {t}: {} is {gap:?} apart", c.name);
        }
    }
    // q0 is printed to 15 decimals: within 1e-15 (half a unit of the last) plus rounding.
    let start = states(&kinematics(0.0));
    for (name, j) in joints {
        if let Some(q0) = j.get("q0").and_then(|v| v.as_float()) {
            let want = start.iter().find(|s| s.0 == name).unwrap().1.0;
            println!("{name}: q0 = {q0}, closed form {:.15}", wrap(want));
            assert!(
                wrap(q0 - want).abs() < 1e-14,
                "{name}: q0 = {q0}, the closed form's start {want:.15}"
            );
        }
    }
}

/// The twists of [`link_motions`] and the rates of [`energy_rates`] against central differences
/// (h = 1e-5) of the model's forward kinematics and of `common::link_energy::energies` along an arbitrary smooth
/// path of every joint of this URDF (the tree, with its fixed weld): second-order differences,
/// truncation ~1e-10 × the third derivative, rounding ε / h ≈ 1e-11: bound 1e-6 of each scale.
#[test]
fn closed_form_3rrr_link_motions_are_the_derivatives_of_the_poses() {
    let model = Model::from_urdf_file(robots().join("planar_3rrr.urdf")).unwrap();
    check_link_motions(&model, "planar_3rrr.urdf", &Vector3::new(0.0, -G, 0.0));
}

// ---------------------------------------------------------------------------------------------
// The simulator against the closed form.

/// Every out-of-plane component of the loops' joints and closures: indeterminate.
fn indeterminate_expected() -> Vec<(String, String)> {
    let mut v = Vec::new();
    for j in BASE_JOINTS.iter().chain(&ELBOW_JOINTS).chain(&WRISTS) {
        for comp in ["force z", "torque x", "torque y"] {
            v.push((j.to_string(), comp.to_string()));
        }
    }
    v.sort();
    v
}

#[test]
fn planar_3rrr_against_its_own_inverse_dynamics() {
    let f =
        ScenarioFile::read(&robots().join("planar_3rrr.toml")).unwrap_or_else(|e| panic!("{e}"));
    let model = Arc::new(f.model);
    let gravity = f.scenario.gravity;
    assert_eq!(gravity, Vector3::new(0.0, -G, 0.0));
    let closure_names: Vec<String> = f.scenario.closures.iter().map(|c| c.name.clone()).collect();
    let closure_defs = f.scenario.closures.clone();
    assert_eq!(closure_names, ["wrist_2", "wrist_3"]);
    let mut sim = Simulation::new(model.clone(), f.scenario).unwrap_or_else(|e| panic!("{e}"));

    let j = |n: &str| {
        model
            .joint_index(n)
            .unwrap_or_else(|| panic!("no joint {n}"))
    };
    let base = BASE_JOINTS.map(j);
    let elbow = ELBOW_JOINTS.map(j);
    let (wrist1, mount) = (j("wrist_joint_1"), j("payload_mount"));
    let platform = model.link_index("platform").unwrap();
    let tau_row = "torque scale (largest |tau_i|)";

    let mut c = Compare::new("planar_3rrr.toml", REL_TOL);
    let mut steps = 0;
    sim.run(|r| {
        steps += 1;
        let t = r.time;
        let k = kinematics(t);
        let l = loads(&k);
        // The platform's pose from the run's link pose.
        let pose = r.link_poses[platform];
        let centre = pose * Point3::new(CENTRE[0], CENTRE[1], 0.0);
        let x = pose.rotation * Vector3::x();
        let (c_cf, phi_cf) = platform_pose(&k);
        c.absolute(
            "platform centre (m)",
            t,
            (v2(centre.x, centre.y) - c_cf).norm(),
            POS_TOL,
        );
        c.absolute(
            "platform angle (rad)",
            t,
            wrap(x.y.atan2(x.x) - phi_cf).abs(),
            POS_TOL,
        );
        c.absolute(
            "platform tilt out of the plane (rad)",
            t,
            (pose.rotation * Vector3::z() - Vector3::z()).norm(),
            POS_TOL,
        );
        // The joint states.
        for (name, (q, qd, qdd)) in states(&k) {
            let js = &r.joints[j(name)];
            c.absolute(
                &format!("{name} position"),
                t,
                wrap(js.position - q).abs(),
                POS_TOL,
            );
            c.scalar(&format!("{name} velocity"), t, js.velocity, qd);
            c.scalar(&format!("{name} acceleration"), t, js.acceleration, qdd);
        }
        // The loads.
        for i in 0..3 {
            c.add(tau_row, t, 0.0, l.tau[i].abs());
            check_pin(
                &mut c,
                BASE_JOINTS[i],
                t,
                &r.wrenches[base[i]],
                l.base[i],
                Some(l.tau[i]),
                tau_row,
            );
            check_pin(
                &mut c,
                ELBOW_JOINTS[i],
                t,
                &r.wrenches[elbow[i]],
                l.elbow[i],
                None,
                tau_row,
            );
        }
        check_pin(
            &mut c,
            "wrist_joint_1",
            t,
            &r.wrenches[wrist1],
            l.wrist[0],
            None,
            tau_row,
        );
        for i in 0..2 {
            check_pin(
                &mut c,
                &format!("{} (closure)", WRISTS[i + 1]),
                t,
                &r.closures[i],
                l.wrist[i + 1],
                None,
                tau_row,
            );
        }
        // The payload weld: its whole wrench is determinate.
        let (wf, wm) = weld_wrench(&k);
        let w = &r.wrenches[mount];
        c.vector("payload_mount force (3-D)", t, &w.force_world, &wf);
        c.vector("payload_mount torque (3-D)", t, &w.torque_world, &wm);
        c.scalar("payload_mount torque z", t, w.torque_world.z, l.weld_m);
        // Each wrench's own-frame components are the world ones in the child's axes (the
        // closures' frames have the platform's axes).
        let frames = |w: &JointWrench, child: usize| {
            let rinv = r.link_poses[child].rotation.inverse();
            (
                (rinv * w.force_world - w.force).norm() + (rinv * w.torque_world - w.torque).norm(),
                w.force.norm() + w.torque.norm(),
            )
        };
        for (jt, w) in model.joints.iter().zip(&r.wrenches) {
            let (e, m) = frames(w, jt.child);
            c.add("joint wrench frames", t, e, m);
        }
        for w in &r.closures {
            let (e, m) = frames(w, platform);
            c.add("closure wrench frames", t, e, m);
        }
        // The loop residual, the poses against the model's forward kinematics at the reported
        // positions (rounding: 1e-12), the power balance.
        let q: Vec<f64> = r.joints.iter().map(|s| s.position).collect();
        c.absolute(
            "closure gap by forward kinematics (m)",
            t,
            loop_gap(&model, &closure_defs, &q),
            RESIDUAL_TOL,
        );
        let qd: Vec<f64> = r.joints.iter().map(|s| s.velocity).collect();
        let qdd: Vec<f64> = r.joints.iter().map(|s| s.acceleration).collect();
        let fk = model.forward_kinematics(&q);
        let pose_err = fk
            .iter()
            .zip(&r.link_poses)
            .map(|(a, b)| {
                (a.translation.vector - b.translation.vector)
                    .norm()
                    .max(a.rotation.angle_to(&b.rotation))
            })
            .fold(0.0, f64::max);
        c.absolute("link poses vs forward kinematics", t, pose_err, 1e-12);
        let ms = link_motions(&model, &q, &qd, &qdd);
        let (dt, dv) = energy_rates(&model, &ms, &gravity);
        let p_in: f64 = base
            .iter()
            .map(|&b| r.wrenches[b].actuation * r.joints[b].velocity)
            .sum();
        c.add(
            "power balance",
            t,
            (p_in - dt - dv).abs(),
            p_in.abs().max(dt.abs()).max(dv.abs()),
        );
        // And the closed form's own power balance (its torques, its rates).
        let p_cf: f64 = (0..3).map(|i| l.tau[i] * k.th[i].1).sum();
        c.add(
            "power balance (closed form's torques)",
            t,
            (p_cf - dt - dv).abs(),
            p_cf.abs().max(dt.abs()).max(dv.abs()),
        );
        Ok(())
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(steps, 1001);
    c.finish();

    let m = sim.mobility().expect("a closed chain reports its mobility");
    let mut ind: Vec<(String, String)> = m
        .indeterminate
        .iter()
        .map(|i| (i.element.clone(), i.component.to_string()))
        .collect();
    ind.sort();
    println!(
        "mobility: {} constraints, rank {}, {} redundant, dof {:?}, drivers {:?}, dependent {:?}",
        m.constraints, m.rank, m.redundant, m.dof, m.drivers, m.dependent
    );
    // Two revolute closures, five equations each. In the plane each keeps only its two in-plane
    // force directions independent (the loops' velocity rows along Z and about X and Y vanish
    // for motion about parallel Z axes): rank 2 + 2 = 4, 6 redundant; the seven loop joints less
    // the rank leave 3 degrees of freedom, the three drivers'.
    assert_eq!(m.constraints, 10);
    assert_eq!(m.rank, 4);
    assert_eq!(m.redundant, 6);
    assert_eq!(m.dof, 3);
    assert_eq!(ind, indeterminate_expected());
}
