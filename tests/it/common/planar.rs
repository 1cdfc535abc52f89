//! Helpers shared by the planar closed-chain tests (`closed_chains.rs`, `parallel_3rrr.rs`):
//! planar bodies and motions, the matrix method, the table of worst errors a run is checked
//! with, finite differences, and the self-check of the link motions.

use crate::common::link_energy::{energies, energy_rates, link_motions};
use kinetostat::dynamics::wrench::JointWrench;
use kinetostat::model::Model;
use nalgebra::{Vector2, Vector3};
use std::f64::consts::PI;

// ---------------------------------------------------------------------------------------------
// Planar mechanics.

pub type V2 = Vector2<f64>;

pub fn v2(x: f64, y: f64) -> V2 {
    V2::new(x, y)
}

/// `v` turned by `angle` (rad) about +Z.
pub fn rot(angle: f64, v: V2) -> V2 {
    let (s, c) = angle.sin_cos();
    v2(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// ẑ × v.
pub fn perp(v: V2) -> V2 {
    v2(-v.y, v.x)
}

/// The Z component of a × b.
pub fn cross(a: V2, b: V2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// An angle difference brought into (−π, π]: continuous joints may report their angle modulo 2π.
pub fn wrap(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w == -PI { PI } else { w }
}

/// A rigid body's planar mass properties: mass (kg), CoM in its frame (m), moment of inertia
/// about the CoM about Z (kg·m²). The other inertia components never enter the in-plane loads:
/// for ω = ω ẑ, (I α + ω × I ω)_z = I_zz α.
#[derive(Clone, Copy, Debug)]
pub struct Body2 {
    pub m: f64,
    pub c: [f64; 2],
    pub izz: f64,
}

impl Body2 {
    pub fn com(&self) -> V2 {
        v2(self.c[0], self.c[1])
    }
}

/// A body's planar motion: the angle of its frame from +X and its rates, and its frame origin
/// with its velocity and acceleration.
#[derive(Clone, Copy, Debug)]
pub struct Motion2 {
    pub th: f64,
    pub w: f64,
    pub al: f64,
    pub o: V2,
    pub vo: V2,
    pub ao: V2,
}

impl Motion2 {
    /// A body turning about a fixed point `o`.
    pub fn about(o: V2, (th, w, al): (f64, f64, f64)) -> Motion2 {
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
    pub fn point(&self, p: V2) -> V2 {
        self.o + rot(self.th, p)
    }

    pub fn vel(&self, p: V2) -> V2 {
        self.vo + perp(rot(self.th, p)) * self.w
    }

    pub fn acc(&self, p: V2) -> V2 {
        let d = rot(self.th, p);
        self.ao + perp(d) * self.al - d * (self.w * self.w)
    }

    /// A body pinned to this one at its point `p`, with its own angle and rates.
    pub fn carry(&self, p: V2, (th, w, al): (f64, f64, f64)) -> Motion2 {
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

/// What the rest of the mechanism must exert on a body for its motion under the gravity `g`
/// (in the plane): the resultant force `m (a_c − g)` and the resultant moment about the point
/// `x`, `I α + (c − x) × m (a_c − g)`.
pub fn demand(b: &Body2, s: &Motion2, x: V2, g: V2) -> (V2, f64) {
    let f = (s.acc(b.com()) - g) * b.m;
    (f, b.izz * s.al + cross(s.point(b.com()) - x, f))
}

/// What a planar joint transmits: its unknowns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Carries {
    /// A passive pin: Fx, Fy.
    Pin,
    /// A driven revolute or a weld: Fx, Fy and the moment Mz.
    PinAndMoment,
    /// A passive slider along X: Fy and Mz (no force along its axis).
    SliderX,
}

/// A planar joint between `parent` (None: the ground) and `child`, at the world point `at`.
#[derive(Clone, Copy, Debug)]
pub struct Joint2 {
    pub parent: Option<usize>,
    pub child: usize,
    pub at: V2,
    pub carries: Carries,
}

/// The matrix method: the 3 n planar Newton–Euler equations of n moving bodies (force x, force y,
/// moment about the CoM) under the gravity `g` (in the plane) in the joints' unknowns, solved by
/// Gaussian elimination with partial pivoting. Returns per joint the force on its child and the
/// moment about `at` (zero where the joint carries none).
pub fn planar_solve(bodies: &[(Body2, Motion2)], joints: &[Joint2], g: V2) -> Vec<(V2, f64)> {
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
        let f = (s.acc(b.com()) - g) * b.m;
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
pub fn gauss(mut a: Vec<Vec<f64>>) -> Vec<f64> {
    let n = a.len();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .unwrap();
        a.swap(k, p);
        assert!(a[k][k].abs() > 1e-12, "singular system");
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
// Comparing.

/// The worst error of one quantity over a run.
#[derive(Clone, Debug, Default)]
struct Row {
    name: String,
    /// The largest |simulated − closed form| (vector norm for vectors).
    err: f64,
    /// Its time.
    at: f64,
    /// The run's largest magnitude of the quantity (closed form).
    scale: f64,
    /// For a quantity that must vanish: the row whose scale it is measured against.
    against: Option<String>,
    /// The bound on err / scale (the [`Compare`]'s `tol` unless set).
    tol: f64,
}

/// Every compared quantity of one run, asserted together at the end (so a failure lists them
/// all).
pub struct Compare {
    what: String,
    /// The bound on err / scale of a new row.
    tol: f64,
    rows: Vec<Row>,
}

impl Compare {
    /// A comparison named `what` whose rows are bound by `tol` (relative) unless set otherwise.
    pub fn new(what: &str, tol: f64) -> Compare {
        Compare {
            what: what.to_string(),
            tol,
            rows: Vec::new(),
        }
    }

    fn row(&mut self, name: &str) -> &mut Row {
        if let Some(i) = self.rows.iter().position(|r| r.name == name) {
            &mut self.rows[i]
        } else {
            self.rows.push(Row {
                name: name.to_string(),
                tol: self.tol,
                ..Row::default()
            });
            self.rows.last_mut().unwrap()
        }
    }

    /// One sample of an error `err` of a quantity of magnitude `mag`.
    pub fn add(&mut self, name: &str, t: f64, err: f64, mag: f64) {
        let r = self.row(name);
        assert!(err.is_finite(), "{name} at t = {t}: not finite");
        if err > r.err {
            r.err = err;
            r.at = t;
        }
        r.scale = r.scale.max(mag);
    }

    pub fn scalar(&mut self, name: &str, t: f64, sim: f64, cf: f64) {
        self.add(name, t, (sim - cf).abs(), cf.abs());
    }

    pub fn planar(&mut self, name: &str, t: f64, sim: &Vector3<f64>, cf: V2) {
        self.add(name, t, (v2(sim.x, sim.y) - cf).norm(), cf.norm());
    }

    pub fn vector(&mut self, name: &str, t: f64, sim: &Vector3<f64>, cf: &Vector3<f64>) {
        self.add(name, t, (sim - cf).norm(), cf.norm());
    }

    /// A quantity that must vanish, measured against another row's scale.
    pub fn zero(&mut self, name: &str, t: f64, value: f64, against: &str) {
        self.add(name, t, value.abs(), 0.0);
        self.row(name).against = Some(against.to_string());
    }

    /// An absolute bound `tol` (positions, residuals): the scale is 1.
    pub fn absolute(&mut self, name: &str, t: f64, err: f64, tol: f64) {
        self.add(name, t, err, 1.0);
        self.row(name).tol = tol;
    }

    /// The bound `tol` for every row added so far.
    pub fn set_tol(&mut self, tol: f64) {
        for r in &mut self.rows {
            r.tol = tol;
        }
    }

    /// Prints every row and asserts each relative error is within its bound.
    pub fn finish(&self) {
        println!("{}: worst errors", self.what);
        let mut bad = Vec::new();
        for r in &self.rows {
            let scale = match &r.against {
                Some(o) => self.rows.iter().find(|x| &x.name == o).unwrap().scale,
                None => r.scale,
            };
            // A quantity that is zero all along (a held driver's rates): absolute.
            let scale = if scale == 0.0 && r.against.is_none() {
                1.0
            } else {
                scale
            };
            assert!(scale > 0.0, "{}: {} has no scale", self.what, r.name);
            let rel = r.err / scale;
            println!(
                "  {:<44} {:>10.3e} of {:>10.3e} = {:>9.2e} (t = {:.3})",
                r.name, r.err, scale, rel, r.at
            );
            if rel.is_nan() || rel > r.tol {
                bad.push(format!(
                    "{} {rel:.2e} (bound {:.0e}) at t = {:.3}",
                    r.name, r.tol, r.at
                ));
            }
        }
        assert!(bad.is_empty(), "{}: beyond the bounds: {bad:?}", self.what);
    }
}

/// The determinate in-plane part of a pin's (a driver's, a closure's) wrench against the closed
/// form: the in-plane force and the moment about Z (the torque for a driver, which must also be
/// its actuation; zero at a passive pin, measured against the row `moment_scale`).
pub fn check_pin(
    c: &mut Compare,
    name: &str,
    t: f64,
    w: &JointWrench,
    force: V2,
    torque: Option<f64>,
    moment_scale: &str,
) {
    c.planar(&format!("{name} in-plane force"), t, &w.force_world, force);
    match torque {
        Some(tau) => {
            c.scalar(&format!("{name} torque z"), t, w.torque_world.z, tau);
            c.scalar(&format!("{name} actuation"), t, w.actuation, tau);
        }
        None => {
            c.zero(
                &format!("{name} torque z (passive)"),
                t,
                w.torque_world.z,
                moment_scale,
            );
            c.zero(
                &format!("{name} actuation (passive)"),
                t,
                w.actuation,
                moment_scale,
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Differences.

/// `n` evenly spaced instants from `t0` to `t1`, both included.
pub fn samples(n: usize, t0: f64, t1: f64) -> Vec<f64> {
    (0..n)
        .map(|i| t0 + (t1 - t0) * i as f64 / (n - 1) as f64)
        .collect()
}

/// The fourth-order central difference `(−f(t+2h) + 8 f(t+h) − 8 f(t−h) + f(t−2h)) / 12h`,
/// h = 5e-4: truncation `h⁴ f⁽⁵⁾ / 30`, rounding `ε |f| / h` ≈ 1e-12 of the scale. The
/// truncation: in `closed_chains.rs`, measured at 5.4e-8 of the derivative's scale with h = 1e-3
/// (the four-bar's θ4'' at θ̇2 = 12 rad/s), so ~3.4e-9 here; in `parallel_3rrr.rs`, with f⁽⁵⁾
/// about (2π)⁴ times the derivative for the drivers' 1 Hz sines, ~3e-11 relative (measured: at
/// most 2.1e-10 of the scale, the loop's response being less smooth than a sine).
pub fn d1(f: &dyn Fn(f64) -> f64, t: f64) -> f64 {
    let h = 5e-4;
    (-f(t + 2.0 * h) + 8.0 * f(t + h) - 8.0 * f(t - h) + f(t - 2.0 * h)) / (12.0 * h)
}

/// The twists of [`link_motions`] and the rates of [`energy_rates`] (gravity `g`) against
/// central differences (h = 1e-5) of the model's forward kinematics and of [`energies`], along
/// an arbitrary smooth path of every joint of `model` (the tree only: no loop needed), at 21
/// instants over 2 s. Second-order differences: truncation h² × the third derivative, rounding
/// ε / h: bound 1e-6 of each scale. `urdf` names the model in the report.
pub fn check_link_motions(model: &Model, urdf: &str, g: &Vector3<f64>) {
    let path = |t: f64| {
        let n = model.joints.len();
        let mut s = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            let (w, a, p) = (1.3 + 0.7 * j as f64, 0.4 + 0.1 * j as f64, 0.3 * j as f64);
            s.0[j] = a * (w * t + p).sin() + 0.05 * j as f64;
            s.1[j] = a * w * (w * t + p).cos();
            s.2[j] = -a * w * w * (w * t + p).sin();
        }
        s
    };
    let at = |t: f64| {
        let (q, qd, qdd) = path(t);
        link_motions(model, &q, &qd, &qdd)
    };
    let h = 1e-5;
    let mut c = Compare::new(&format!("{urdf}: link motions vs differences"), 1e-6);
    for t in samples(21, 0.0, 2.0) {
        let (m, mp, mm) = (at(t), at(t + h), at(t - h));
        for i in 1..model.links.len() {
            let name = &model.links[i].name;
            let dp = (mp[i].pose.translation.vector - mm[i].pose.translation.vector) / (2.0 * h);
            let dr =
                (mp[i].pose.rotation * mm[i].pose.rotation.inverse()).scaled_axis() / (2.0 * h);
            let dv = (mp[i].v - mm[i].v) / (2.0 * h);
            let dw = (mp[i].w - mm[i].w) / (2.0 * h);
            c.add(&format!("{name} v"), t, (m[i].v - dp).norm(), m[i].v.norm());
            c.add(
                &format!("{name} omega"),
                t,
                (m[i].w - dr).norm(),
                m[i].w.norm(),
            );
            c.add(&format!("{name} a"), t, (m[i].a - dv).norm(), m[i].a.norm());
            c.add(
                &format!("{name} alpha"),
                t,
                (m[i].dw - dw).norm(),
                m[i].dw.norm(),
            );
        }
        let (dt, dv) = energy_rates(model, &m, g);
        let ((tp, vp), (tm, vm)) = (energies(model, &mp, g), energies(model, &mm, g));
        c.scalar("dT/dt", t, (tp - tm) / (2.0 * h), dt);
        c.scalar("dV/dt", t, (vp - vm) / (2.0 * h), dv);
    }
    c.finish();
}
