//! The forward-dynamics reference of a closed chain that moves freely: the motion its free
//! joints should have, integrated here without rapier and without the simulation's loop solve
//! (`crate::dynamics::closure`).
//!
//! # Constraints
//!
//! Each closure is written from its definition as scalar functions φ of the link poses, with
//! `p_A`, `p_B` the origins of the closure's frames on the parent link A and the child link B,
//! and `R_A`, `R_B` their rotations:
//!
//! | closure | rows |
//! | --- | --- |
//! | revolute | `e_k · (p_B − p_A)` (world x, y, z); `(R_A n_i) · (R_B a)`, n₁, n₂ ⊥ a |
//! | spherical | `e_k · (p_B − p_A)` |
//! | universal | `e_k · (p_B − p_A)`; `(R_A a) · (R_B b)` |
//! | prismatic | `(R_A n_i) · (p_B − p_A)`; `(R_A y)·(R_B z)`, `(R_A z)·(R_B x)`, `(R_A x)·(R_B y)` |
//! | fixed | `e_k · (p_B − p_A)`; the prismatic's three orientation rows |
//!
//! Every row is `u · w` for a vector u carried by one link (or constant) and w by another (or
//! a difference of two material points), so its first and second time derivatives are
//! `u̇·w + u·ẇ` and `ü·w + 2 u̇·ẇ + u·ẅ`, with `u̇ = ω × u`, `ü = α × u + ω × (ω × u)` for a
//! carried vector and a material point's velocity and acceleration for a point. The links'
//! angular and linear velocities and accelerations (world axes, at their origins) come from a
//! recursion of this module's own over the joints. G (φ̇ = G q̇) has one column per joint: φ̇
//! with that joint's unit rate alone; γ is φ̈ at the state's velocities with the free joints'
//! accelerations at zero (the prescribed joints' from their laws), so `G_f q̈_f = −γ`.
//!
//! # Dynamics and integration
//!
//! With the free joints' mass matrix M (columns from this layer's recursive Newton–Euler pass,
//! [`Rnea`], at unit accelerations), their bias b (the same pass at the state, free
//! accelerations zero, gravity and loads on) and τ their effort less damping:
//! `M q̈ + b = τ + G_fᵀ λ`, `G_f q̈ = −γ`, solved by the Schur complement (minimum-norm λ where
//! the constraints are redundant: q̈ is unique either way). Classic RK4 on the free joints'
//! (q, q̇) in substeps `h = dt / ceil(dt / 1 ms)`, each followed by a projection onto the loops:
//! Newton on φ = 0 with minimum-norm steps (to 1e-13), then q̇ −= G_f⁺ φ̇. The projection
//! removes the drift without changing the order: the global error is O(h⁴), ~1e-9 rad after
//! seconds for linkages of a few rad/s at h = 1 ms, below the simulation's first-order error by
//! five orders or more.
//!
//! Not covered here (the simulation refuses them beside free loops too): actuators on free
//! joints, free `<mimic>` followers, joint stops.

use crate::drive::closure::{Closure, ClosureKind};
use crate::drive::motion::TimeFunction;
use crate::drive::scenario::{Drive, Load, Scenario};
use crate::dynamics::wrench::{AppliedLoad, JointWrench};
use crate::error::{Error, Result};
use crate::model::{JointKind, Model};
use crate::reference::rnea::Rnea;
use nalgebra::{DMatrix, DVector, Isometry3, Vector3};

type V3 = Vector3<f64>;

/// The longest substep (s).
const H_MAX: f64 = 1e-3;
/// The projection's position tolerance (m or rad).
const TOL: f64 = 1e-13;

/// One side of a constraint row: what is dotted.
#[derive(Clone, Copy, Debug)]
enum Side {
    /// A constant world vector.
    World(V3),
    /// A vector fixed in the closure frame on link A (parent) or B (child).
    OnA(V3),
    OnB(V3),
    /// p_B − p_A.
    Gap,
}

/// The motion of one link: angular velocity, velocity of its origin, angular acceleration,
/// acceleration of its origin (world axes).
#[derive(Clone, Copy, Debug, Default)]
struct Motion {
    w: V3,
    v: V3,
    al: V3,
    a: V3,
}

/// A row's value, rate and second rate.
type Jet = (f64, f64, f64);

/// A vector's value, rate and second rate.
type VJet = (V3, V3, V3);

/// The closed-chain forward reference (see the module docs).
pub(crate) struct ClosedForward {
    closures: Vec<Closure>,
    rows: Vec<(usize, Side, Side)>,
    free: Vec<usize>,
    laws: Vec<Option<TimeFunction>>,
    efforts: Vec<Option<TimeFunction>>,
    damping: Vec<f64>,
    gravity: V3,
    loads: Vec<Load>,
    rnea: Rnea,
    grid: crate::drive::time::TimeGrid,
    k: usize,
    step: Option<usize>,
    t: f64,
    /// Every joint's state (the free joints' integrated, the prescribed ones' from the laws).
    pub(crate) q: Vec<f64>,
    pub(crate) qd: Vec<f64>,
    pub(crate) qdd: Vec<f64>,
    /// The efforts on the free joints at the current instant (for the wrenches).
    pub(crate) effort: Vec<f64>,
    /// The loads at the current instant, on this reference's poses.
    pub(crate) applied: Vec<AppliedLoad>,
    wrenches: Vec<JointWrench>,
}

impl ClosedForward {
    /// The reference of a run whose loops leave degrees of freedom to its passive joints;
    /// `None` for a run without closures or whose loops are fully driven.
    pub(crate) fn new(model: &Model, scenario: &Scenario) -> Result<Option<ClosedForward>> {
        if scenario.closures.is_empty() {
            return Ok(None);
        }
        let nj = model.joints.len();
        let free: Vec<usize> = (0..nj)
            .filter(|&j| {
                model.joints[j].kind != JointKind::Fixed
                    && matches!(scenario.drives[j], Drive::Effort { .. })
            })
            .collect();
        let mut rows = Vec::new();
        for (ci, c) in scenario.closures.iter().enumerate() {
            let world = [V3::x(), V3::y(), V3::z()];
            let a = c.axis.normalize();
            let helper = if a.x.abs() < 0.9 { V3::x() } else { V3::y() };
            let n1 = a.cross(&helper).normalize();
            let n2 = a.cross(&n1);
            let orientation = [
                (Side::OnA(V3::y()), Side::OnB(V3::z())),
                (Side::OnA(V3::z()), Side::OnB(V3::x())),
                (Side::OnA(V3::x()), Side::OnB(V3::y())),
            ];
            let mut add = |u: Side, w: Side| rows.push((ci, u, w));
            match c.kind {
                ClosureKind::Prismatic => {
                    add(Side::OnA(n1), Side::Gap);
                    add(Side::OnA(n2), Side::Gap);
                }
                _ => world.iter().for_each(|e| add(Side::World(*e), Side::Gap)),
            }
            match c.kind {
                ClosureKind::Revolute => {
                    add(Side::OnA(n1), Side::OnB(a));
                    add(Side::OnA(n2), Side::OnB(a));
                }
                ClosureKind::Universal => add(Side::OnA(a), Side::OnB(c.axis2.normalize())),
                ClosureKind::Prismatic | ClosureKind::Fixed => {
                    orientation.iter().for_each(|(u, w)| add(*u, *w))
                }
                ClosureKind::Spherical => {}
            }
        }
        let mut me = ClosedForward {
            closures: scenario.closures.clone(),
            rows,
            laws: scenario
                .drives
                .iter()
                .map(|d| match d {
                    Drive::Prescribed(l) => Some(l.clone()),
                    _ => None,
                })
                .collect(),
            efforts: scenario
                .drives
                .iter()
                .map(|d| match d {
                    Drive::Effort { effort, .. } => Some(effort.clone()),
                    _ => None,
                })
                .collect(),
            damping: model.joints.iter().map(|j| j.damping).collect(),
            gravity: scenario.gravity,
            loads: scenario.loads.clone(),
            rnea: Rnea::new(model),
            grid: crate::drive::time::TimeGrid::new(scenario.dt),
            k: (scenario.dt / H_MAX).ceil().max(1.0) as usize,
            step: None,
            t: 0.0,
            q: vec![0.0; nj],
            qd: vec![0.0; nj],
            qdd: vec![0.0; nj],
            effort: vec![0.0; nj],
            applied: Vec::new(),
            wrenches: vec![JointWrench::default(); nj],
            free,
        };
        for (j, d) in scenario.drives.iter().enumerate() {
            if let Drive::Effort { q0, v0, .. } = d {
                (me.q[j], me.qd[j]) = (*q0, *v0);
            }
        }
        me.set_prescribed(0.0)?;
        let guess = me.q.clone();
        // A loop that cannot close is the simulation's error to report (its own assembly says
        // why); this reference then has nothing to integrate.
        if me.project(model).is_err() {
            return Ok(None);
        }
        // A free mechanism: the loops' rows leave the free loop joints some freedom.
        let poses = me.poses(model, &me.q.clone());
        let g = me.jacobian(model, &poses);
        let scale = g.amax();
        let on_loop: Vec<usize> = (0..me.free.len())
            .filter(|&i| g.column(i).amax() > 1e-9 * scale)
            .collect();
        let sub = |cols: &[usize]| DMatrix::from_fn(g.nrows(), cols.len(), |r, c| g[(r, cols[c])]);
        let full = rank(&sub(&on_loop));
        if full >= on_loop.len() {
            return Ok(None);
        }
        // The start: the first loop joints (model order) that leave the rest determined are
        // held at their q0, the others solved from their guesses.
        let mut solved = on_loop.clone();
        let mut held = 0;
        for &c in &on_loop {
            if held == on_loop.len() - full {
                break;
            }
            let rest: Vec<usize> = solved.iter().copied().filter(|&k| k != c).collect();
            if rank(&sub(&rest)) == full {
                solved = rest;
                held += 1;
            }
        }
        me.q = guess;
        me.newton(model, &solved)?;
        me.project(model)?;
        Ok(Some(me))
    }

    /// The prescribed joints' state at `t`, from their laws (the independent evaluation).
    fn set_prescribed(&mut self, t: f64) -> Result<()> {
        for (j, law) in self.laws.iter().enumerate() {
            if let Some(law) = law {
                (self.q[j], self.qd[j], self.qdd[j]) = law.eval3_independent(t)?;
            }
        }
        Ok(())
    }

    /// Every link's motion at (q, q̇, q̈), from `poses` at q, by a recursion over the joints.
    fn motions(model: &Model, poses: &[Isometry3<f64>], qd: &[f64], qdd: &[f64]) -> Vec<Motion> {
        let mut m = vec![Motion::default(); model.links.len()];
        for (j, joint) in model.joints.iter().enumerate() {
            let p = m[joint.parent];
            let r = poses[joint.child].translation.vector - poses[joint.parent].translation.vector;
            let axis = poses[joint.child].rotation * joint.axis;
            let mut c = Motion {
                w: p.w,
                v: p.v + p.w.cross(&r),
                al: p.al,
                a: p.a + p.al.cross(&r) + p.w.cross(&p.w.cross(&r)),
            };
            match joint.kind {
                JointKind::Revolute | JointKind::Continuous => {
                    c.w += axis * qd[j];
                    c.al += axis * qdd[j] + p.w.cross(&(axis * qd[j]));
                }
                JointKind::Prismatic => {
                    c.v += axis * qd[j];
                    c.a += axis * qdd[j] + p.w.cross(&(axis * qd[j])) * 2.0;
                }
                JointKind::Fixed => {}
            }
            m[joint.child] = c;
        }
        m
    }

    /// Every row's value, rate and second rate at `poses` with the links' `motions`.
    fn rows_at(&self, poses: &[Isometry3<f64>], motions: &[Motion]) -> Vec<Jet> {
        let carried = |u: V3, m: &Motion| -> VJet {
            let du = m.w.cross(&u);
            (u, du, m.al.cross(&u) + m.w.cross(&du))
        };
        let point = |p: V3, link: usize| -> VJet {
            let m = &motions[link];
            let r = p - poses[link].translation.vector;
            (
                p,
                m.v + m.w.cross(&r),
                m.a + m.al.cross(&r) + m.w.cross(&m.w.cross(&r)),
            )
        };
        self.rows
            .iter()
            .map(|&(ci, u, w)| {
                let c = &self.closures[ci];
                let xa = poses[c.parent] * c.frame_in_parent;
                let xb = poses[c.child] * c.frame_in_child;
                let side = |s: Side| -> VJet {
                    match s {
                        Side::World(e) => (e, V3::zeros(), V3::zeros()),
                        Side::OnA(x) => carried(xa.rotation * x, &motions[c.parent]),
                        Side::OnB(x) => carried(xb.rotation * x, &motions[c.child]),
                        Side::Gap => {
                            let (pb, vb, ab) = point(xb.translation.vector, c.child);
                            let (pa, va, aa) = point(xa.translation.vector, c.parent);
                            (pb - pa, vb - va, ab - aa)
                        }
                    }
                };
                let (u, w) = (side(u), side(w));
                (
                    u.0.dot(&w.0),
                    u.1.dot(&w.0) + u.0.dot(&w.1),
                    u.2.dot(&w.0) + 2.0 * u.1.dot(&w.1) + u.0.dot(&w.2),
                )
            })
            .collect()
    }

    /// The poses at `q` (this layer's own kinematics).
    fn poses(&mut self, model: &Model, q: &[f64]) -> Vec<Isometry3<f64>> {
        let zeros = vec![0.0; q.len()];
        self.rnea.motion(model, q, &zeros, &zeros, &V3::zeros());
        self.rnea.link_poses().to_vec()
    }

    /// G's columns of the free joints at the link `poses` (rows × free).
    fn jacobian(&self, model: &Model, poses: &[Isometry3<f64>]) -> DMatrix<f64> {
        let nj = model.joints.len();
        let mut g = DMatrix::zeros(self.rows.len(), self.free.len());
        let zeros = vec![0.0; nj];
        let mut unit = vec![0.0; nj];
        for (k, &j) in self.free.iter().enumerate() {
            unit[j] = 1.0;
            let m = Self::motions(model, poses, &unit, &zeros);
            unit[j] = 0.0;
            for (i, r) in self.rows_at(poses, &m).iter().enumerate() {
                g[(i, k)] = r.1;
            }
        }
        g
    }

    /// Projects the free joints' state onto the loops (Newton, then the velocities).
    fn project(&mut self, model: &Model) -> Result<()> {
        let all: Vec<usize> = (0..self.free.len()).collect();
        self.newton(model, &all)?;
        let nj = self.q.len();
        let zeros = vec![0.0; nj];
        let q = self.q.clone();
        let poses = self.poses(model, &q);
        let m = Self::motions(model, &poses, &self.qd, &zeros);
        let psi = DVector::from_iterator(
            self.rows.len(),
            self.rows_at(&poses, &m).iter().map(|r| r.1),
        );
        let g = self.jacobian(model, &poses);
        let dv = pinv_solve(g, &psi)?;
        for (i, &j) in self.free.iter().enumerate() {
            self.qd[j] -= dv[i];
        }
        Ok(())
    }

    /// Newton on φ = 0 in the free joints `cols` (indices into `free`), minimum-norm steps.
    fn newton(&mut self, model: &Model, cols: &[usize]) -> Result<()> {
        let nj = self.q.len();
        let zeros = vec![0.0; nj];
        let mut res = f64::INFINITY;
        for _ in 0..50 {
            let q = self.q.clone();
            let poses = self.poses(model, &q);
            let m = Self::motions(model, &poses, &zeros, &zeros);
            let phi = DVector::from_iterator(
                self.rows.len(),
                self.rows_at(&poses, &m).iter().map(|r| r.0),
            );
            res = phi.amax();
            if res <= TOL {
                break;
            }
            let g = self.jacobian(model, &poses);
            let g = DMatrix::from_fn(g.nrows(), cols.len(), |r, c| g[(r, cols[c])]);
            let dq = pinv_solve(g, &phi)?;
            for (i, &c) in cols.iter().enumerate() {
                self.q[self.free[c]] -= dq[i];
            }
        }
        if res.is_nan() || res > TOL {
            return Err(Error::Diverged {
                step: self.step.unwrap_or(0),
                time: self.t,
                message: format!(
                    "in the closed-chain forward reference (RK4, no rapier) the loops cannot be closed (residual {res:.3e} m or rad)"
                ),
            });
        }
        Ok(())
    }

    /// The free joints' accelerations at time `t` and the current (q, q̇), into `qdd`.
    fn accelerations(&mut self, model: &Model, t: f64) -> Result<()> {
        let nj = self.q.len();
        let nf = self.free.len();
        let q = self.q.clone();
        let poses = self.poses(model, &q);
        super::of_run::resolve_loads(&self.loads, &poses, t, &mut self.applied)?;
        for (j, e) in self.efforts.iter().enumerate() {
            if let Some(e) = e {
                self.effort[j] = e.value_independent(t)?;
            }
        }
        let zeros = vec![0.0; nj];
        let mut unit = vec![0.0; nj];
        let mut m = DMatrix::zeros(nf, nf);
        for (k, &jk) in self.free.iter().enumerate() {
            unit[jk] = 1.0;
            self.rnea.compute(
                model,
                &q,
                &zeros,
                &unit,
                &V3::zeros(),
                &[],
                &mut self.wrenches,
            );
            unit[jk] = 0.0;
            for (i, &ji) in self.free.iter().enumerate() {
                m[(i, k)] = self.wrenches[ji].actuation;
            }
        }
        for &j in &self.free {
            self.qdd[j] = 0.0;
        }
        let (qd, qdd) = (self.qd.clone(), self.qdd.clone());
        let applied = std::mem::take(&mut self.applied);
        self.rnea.compute(
            model,
            &q,
            &qd,
            &qdd,
            &self.gravity,
            &applied,
            &mut self.wrenches,
        );
        self.applied = applied;
        let r = DVector::from_iterator(
            nf,
            self.free
                .iter()
                .map(|&j| self.effort[j] - self.damping[j] * qd[j] - self.wrenches[j].actuation),
        );
        let mo = Self::motions(model, &poses, &qd, &qdd);
        let gamma = DVector::from_iterator(
            self.rows.len(),
            self.rows_at(&poses, &mo).iter().map(|r| r.2),
        );
        let g = self.jacobian(model, &poses);
        let fail = || {
            Error::Diverged {
            step: self.step.unwrap_or(0),
            time: t,
            message: "in the closed-chain forward reference (RK4, no rapier) the free joints' mass matrix is not positive definite (or not finite)".into(),
        }
        };
        let chol = m.cholesky().ok_or_else(fail)?;
        let y = chol.solve(&g.transpose());
        let u = chol.solve(&r);
        let lambda = pinv_solve(&g * &y, &(-gamma - &g * &u))?;
        let a = u + y * lambda;
        for (i, &j) in self.free.iter().enumerate() {
            self.qdd[j] = a[i];
        }
        Ok(())
    }

    /// The state at t_0 on the first call, then t_1, t_2, … (q, qd, qdd, effort, applied).
    pub(crate) fn advance(&mut self, model: &Model) -> Result<()> {
        let step = self.step.map_or(0, |s| s + 1);
        if step > 0 {
            let t0 = self.grid.at(step - 1);
            let t1 = self.grid.at(step);
            let h = (t1 - t0) / self.k as f64;
            for s in 0..self.k {
                let ts = t0 + s as f64 * h;
                self.rk4(model, ts, h)?;
            }
            self.t = t1;
        }
        self.step = Some(step);
        self.set_prescribed(self.t)?;
        self.accelerations(model, self.t)?;
        let finite = self
            .free
            .iter()
            .all(|&j| self.q[j].is_finite() && self.qd[j].is_finite() && self.qdd[j].is_finite());
        if !finite {
            return Err(Error::Diverged {
                step,
                time: self.t,
                message: "in the closed-chain forward reference (RK4, no rapier) a free joint's state became non-finite".into(),
            });
        }
        Ok(())
    }

    /// One RK4 substep from `t` of length `h`, then the projection.
    fn rk4(&mut self, model: &Model, t: f64, h: f64) -> Result<()> {
        let (q0, v0) = (self.q.clone(), self.qd.clone());
        let mut kq = Vec::new();
        let mut kv = Vec::new();
        for (stage, c) in [0.0, 0.5, 0.5, 1.0].into_iter().enumerate() {
            if stage > 0 {
                let (pq, pv): (&Vec<f64>, &Vec<f64>) = (&kq[stage - 1], &kv[stage - 1]);
                for &j in &self.free {
                    self.q[j] = q0[j] + c * h * pq[j];
                    self.qd[j] = v0[j] + c * h * pv[j];
                }
            }
            let ts = t + c * h;
            self.set_prescribed(ts)?;
            self.accelerations(model, ts)?;
            kq.push(self.qd.clone());
            kv.push(self.qdd.clone());
        }
        for &j in &self.free {
            self.q[j] = q0[j] + h / 6.0 * (kq[0][j] + 2.0 * kq[1][j] + 2.0 * kq[2][j] + kq[3][j]);
            self.qd[j] = v0[j] + h / 6.0 * (kv[0][j] + 2.0 * kv[1][j] + 2.0 * kv[2][j] + kv[3][j]);
        }
        self.set_prescribed(t + h)?;
        self.project(model)
    }
}

/// The rank of `g` (singular values above 1e-9 of the largest).
fn rank(g: &DMatrix<f64>) -> usize {
    if g.nrows() == 0 || g.ncols() == 0 {
        return 0;
    }
    let s = g.clone().svd(false, false).singular_values;
    let top = s.max();
    s.iter().filter(|&&x| x > 1e-9 * top.max(1e-300)).count()
}

/// The minimum-norm least-squares solution of `a x = b` (singular values below 1e-10 of the
/// largest as zero).
fn pinv_solve(a: DMatrix<f64>, b: &DVector<f64>) -> Result<DVector<f64>> {
    if a.ncols() == 0 {
        return Ok(DVector::zeros(0));
    }
    let svd = a.svd(true, true);
    let eps = (1e-10 * svd.singular_values.max()).max(1e-300);
    svd.solve(b, eps)
        .map_err(|e| Error::scenario("closures (reference)", e))
}
