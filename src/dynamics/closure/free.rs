//! Closed chains that move freely: loops with fewer drivers than degrees of freedom (a passive
//! four-bar swinging under gravity, a slider-crank driven by an effort on its crank).
//!
//! rapier integrates them: the tree's free joints are free multibody joints, and every closure
//! is an impulse joint between its two links (`dynamics::sim`). Its solver holds the loop to
//! first order in dt, and an impulse joint drifts; after every step the state is projected back
//! onto the loops ([`Loops::project`]): the positions by Newton on φ = 0 with steps normal to
//! the loops in the mass metric (to 1e-12), then the velocities by the impulse that makes
//! G q̇ = 0, in the same metric. The drift before the projection is the run's closure residual.
//!
//! The accelerations reported with a state are the state's own
//! ([`Loops::free_accelerations`]): with M the mass matrix of the free joints and b their bias
//! (both from the tree's Newton–Euler pass: unit accelerations give M's columns, the state's
//! velocities with the free accelerations at zero give b, gravity, loads and the prescribed
//! joints' accelerations included), G the closures' velocity rows in the free joints and γ
//! the rest of their time derivative,
//!
//! ```text
//! M q̈ + b = τ − D q̇ + Gᵀ λ,   G q̈ = −γ
//! ```
//!
//! solved by the Schur complement: `(G M⁻¹ Gᵀ) λ = −γ − G M⁻¹ (τ − D q̇ − b)`, minimum-norm in λ
//! where constraints are redundant (q̈ is unique either way), then `q̈ = M⁻¹ (τ − D q̇ − b + Gᵀ λ)`.
//! λ is the closures' wrench of the instant (parent link on child link), and the tree's pass
//! under it gives every joint's wrench, so each passive joint carries its effort less its
//! damping to rounding.

use super::solve::{min_norm_solve, poses_into};
use super::{Loops, names};
use crate::dynamics::wrench::{self, AppliedLoad, JointWrench};
use crate::error::{Error, Result};
use crate::model::Model;
use nalgebra::{Cholesky, DMatrix, DVector, Dyn, Isometry3, Vector3};

impl Loops {
    /// The start pose of loops that move freely, assembled again from the start `guess` (every
    /// joint's): as many passive loop joints as the loops leave free are held at their `q0`,
    /// the first in the model's joint order that leave the others determined (the rank of
    /// their columns of G at the first assembly `q` stays G's), and Newton solves the others.
    /// So a passive four-bar released with its crank at q0 starts there.
    pub(super) fn assemble_free(
        &mut self,
        model: &Model,
        q: &mut [f64],
        guess: &[f64],
    ) -> Result<()> {
        let poses = model.forward_kinematics(q);
        let rank = |cols: &[usize]| -> usize {
            let g = self.jacobian(model, &poses, cols);
            if g.ncols() == 0 {
                return 0;
            }
            let s = g.svd(false, false).singular_values;
            let top = s.max();
            s.iter().filter(|&&x| x > 1e-9 * top.max(1e-300)).count()
        };
        let full = rank(&self.dependent);
        let mut solved = self.dependent.clone();
        let mut held = Vec::new();
        for &j in &self.dependent {
            if held.len() == self.mobility.free_dof {
                break;
            }
            let rest: Vec<usize> = solved.iter().copied().filter(|&k| k != j).collect();
            if rank(&rest) == full {
                solved = rest;
                held.push(j);
            }
        }
        q.copy_from_slice(guess);
        let all = std::mem::replace(&mut self.dependent, solved);
        let (res, iters) = self.solve_positions(model, q, false);
        self.dependent = all;
        if res.is_nan() || res > super::POSITION_TOLERANCE {
            return Err(Error::scenario(
                "closures",
                format!(
                    "the loop cannot assemble at t = 0 with the joints {} held at their q0 (they are the loops' free coordinates): the closure equations keep a residual of {res:.3e} (m or rad) after {iters} Newton steps; choose q0 values at which the mechanism can close, and give the other passive joints q0 guesses near the assembly you want",
                    names(model, &held)
                ),
            ));
        }
        self.held = held;
        Ok(())
    }

    /// Projects the state (`q`, `qd`: every joint's, the drivers' exact) onto the loops, moving
    /// the free joints only; returns the largest |φ| before the projection. An error
    /// where Newton cannot reach the loops (the run lost them).
    pub(crate) fn project(
        &mut self,
        model: &Model,
        q: &mut [f64],
        qd: &mut [f64],
        t: f64,
    ) -> Result<f64> {
        let mut poses = std::mem::take(&mut self.poses);
        let mut phi = std::mem::take(&mut self.phi);
        phi.resize_vertically_mut(self.m, 0.0);
        poses_into(model, q, &mut poses);
        self.residuals(&poses, &mut phi);
        let drift = phi.amax();
        // One metric for both corrections: M at the pose before them, factored once (any
        // positive definite metric makes φ = 0 and G q̇ = 0 exactly; this one differs from M
        // at the projected pose by the drift's order).
        let free = self.free_joints.clone();
        let fail = || Error::scenario("closures", "the loops' projection failed");
        let chol = mass_matrix(model, &poses, &free)
            .cholesky()
            .ok_or_else(fail)?;
        self.poses = poses;
        self.phi = phi;
        let (res, iters) = self.mass_metric_positions(model, q, &chol);
        if res.is_nan() || res > super::POSITION_TOLERANCE {
            return Err(Error::Diverged {
                step: 0,
                time: t,
                message: format!(
                    "the freely moving loops drifted off their closures (residual {drift:.3e} m or rad) and Newton could not bring them back ({res:.3e} after {iters} steps): shorten dt",
                ),
            });
        }
        // Velocities: the impulse that makes G q̇ = 0, in the mass metric (what an exact solve
        // of the velocity constraints gives): q̇_f −= M⁻¹ G_fᵀ (G_f M⁻¹ G_fᵀ)⁺ (G q̇).
        let poses = model.forward_kinematics(q);
        let all: Vec<usize> = (0..model.joints.len())
            .filter(|&j| model.joints[j].kind != crate::model::JointKind::Fixed)
            .collect();
        let g = self.jacobian(model, &poses, &all);
        let v = DVector::from_iterator(all.len(), all.iter().map(|&j| qd[j]));
        let psi = &g * v;
        // G_f: the free joints' columns of G (every free joint moves: none is fixed).
        let cols: Vec<usize> = free
            .iter()
            .map(|j| all.binary_search(j).expect("a free joint moves"))
            .collect();
        let gf = g.select_columns(&cols);
        let y = chol.solve(&gf.transpose());
        let mu = min_norm_solve(&gf * &y, &psi).ok_or_else(fail)?;
        let dv = y * mu;
        for (i, &j) in free.iter().enumerate() {
            qd[j] -= dv[i];
        }
        self.residual = res;
        Ok(drift)
    }

    /// Newton on φ = 0 in the free joints of `q`, each step the one of least kinetic metric,
    /// `δq = −M⁻¹ Gᵀ (G M⁻¹ Gᵀ)⁺ φ` (`chol`: M at the first pose, factored): the correction moves the state
    /// normal to the loops in the mass metric, as the velocities' impulse does, so that what
    /// rapier's step left along the loops is not changed by the projection. (A least-squares
    /// step in plain joint coordinates moves the state along the loops by the order of the
    /// drift at every step, an error of drift/dt over a run.) Returns the residual reached and
    /// the iterations taken.
    fn mass_metric_positions(
        &mut self,
        model: &Model,
        q: &mut [f64],
        chol: &Cholesky<f64, Dyn>,
    ) -> (f64, usize) {
        const POLISHED: f64 = 1e-15;
        let free = self.free_joints.clone();
        let mut poses = Vec::new();
        let mut phi = DVector::zeros(self.m);
        let mut prev = f64::INFINITY;
        let mut saved: Vec<f64> = free.iter().map(|&j| q[j]).collect();
        for it in 0..=super::MAX_NEWTON {
            poses_into(model, q, &mut poses);
            self.residuals(&poses, &mut phi);
            let res = phi.amax();
            if !res.is_finite() {
                return (f64::INFINITY, it);
            }
            if prev <= super::POSITION_TOLERANCE && res >= 0.5 * prev {
                if res > prev {
                    for (&j, &x) in free.iter().zip(&saved) {
                        q[j] = x;
                    }
                    return (prev, it);
                }
                return (res, it);
            }
            if res <= POLISHED || it == super::MAX_NEWTON {
                return (res, it);
            }
            let g = self.jacobian(model, &poses, &free);
            let y = chol.solve(&g.transpose());
            let Some(mu) = min_norm_solve(&g * &y, &phi) else {
                return (res, it);
            };
            let step = y * mu;
            if step.iter().any(|x| !x.is_finite()) {
                return (res, it);
            }
            saved.clear();
            saved.extend(free.iter().map(|&j| q[j]));
            for (i, &j) in free.iter().enumerate() {
                q[j] -= step[i];
            }
            prev = res;
        }
        (prev, super::MAX_NEWTON)
    }

    /// The free joints' accelerations at the state (`poses`, `qd`; `qdd` holds the prescribed
    /// joints' accelerations), written into `qdd`, and the closures' wrenches λ kept for
    /// [`Loops::free_loads`]. `effort[j]` is the effort applied on free joint j (its URDF
    /// damping acts besides).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn free_accelerations(
        &mut self,
        model: &Model,
        poses: &[Isometry3<f64>],
        qd: &[f64],
        qdd: &mut [f64],
        gravity: &Vector3<f64>,
        applied: &[AppliedLoad],
        effort: &[f64],
        t: f64,
    ) -> Result<()> {
        let free = self.free_joints.clone();
        let nf = free.len();
        let mut motions = Vec::new();
        let mut out: Vec<JointWrench> = Vec::new();
        let m = mass_matrix(model, poses, &free);
        // The bias: the state's velocities, the free accelerations at zero.
        for &j in &free {
            qdd[j] = 0.0;
        }
        wrench::link_motions(model, poses, qd, qdd, &mut motions);
        wrench::reactions(model, poses, &motions, gravity, applied, &mut out);
        let r = DVector::from_iterator(
            nf,
            free.iter()
                .map(|&j| effort[j] - model.joints[j].damping * qd[j] - out[j].actuation),
        );
        let gamma = self.gamma(model, poses, qd, qdd);
        let g = self.jacobian(model, poses, &free);
        let fail = |what: &str| Error::Diverged {
            step: 0,
            time: t,
            message: format!(
                "the constrained dynamics of the freely moving loops failed: {what} (free joints {})",
                super::names(model, &free)
            ),
        };
        let chol = m
            .cholesky()
            .ok_or_else(|| fail("the free joints' mass matrix is not positive definite"))?;
        let y = chol.solve(&g.transpose());
        let u = chol.solve(&r);
        let schur = &g * &y;
        let rhs = -gamma - &g * &u;
        let lambda = min_norm_solve(schur, &rhs).ok_or_else(|| fail("the closure wrenches"))?;
        let a = u + y * &lambda;
        if a.iter().chain(lambda.iter()).any(|x| !x.is_finite()) {
            return Err(fail("a non-finite acceleration or closure wrench"));
        }
        for (i, &j) in free.iter().enumerate() {
            qdd[j] = a[i];
        }
        self.lambda = lambda;
        Ok(())
    }

    /// The closure wrenches of the last [`Loops::free_accelerations`] as loads on their links.
    pub(crate) fn free_loads(
        &self,
        poses: &[Isometry3<f64>],
        loads: &mut Vec<AppliedLoad>,
        closures: &mut Vec<JointWrench>,
    ) {
        self.apply(poses, self.lambda.as_slice(), loads, closures);
    }
}

/// The mass matrix of the joints `free` at `poses`: its columns are the tree's Newton–Euler
/// axial loads at unit accelerations, at rest, without gravity or loads.
fn mass_matrix(model: &Model, poses: &[Isometry3<f64>], free: &[usize]) -> DMatrix<f64> {
    let nj = model.joints.len();
    let (mut motions, mut out) = (Vec::new(), Vec::new());
    let zero = vec![0.0; nj];
    let mut unit = vec![0.0; nj];
    let mut m = DMatrix::zeros(free.len(), free.len());
    for (k, &jk) in free.iter().enumerate() {
        unit[jk] = 1.0;
        wrench::link_motions(model, poses, &zero, &unit, &mut motions);
        wrench::reactions(model, poses, &motions, &Vector3::zeros(), &[], &mut out);
        unit[jk] = 0.0;
        for (i, &ji) in free.iter().enumerate() {
            m[(i, k)] = out[ji].actuation;
        }
    }
    m
}
