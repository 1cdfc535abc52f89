//! The closures' wrenches λ and what they do to the tree's joints.
//!
//! With the motion known, the tree's Newton–Euler pass without the closures gives each
//! dependent joint's axial load Q_d. The closure wrenches (parent link on child link at P,
//! one component per constraint row) add `−(G_dᵀ λ)` to it, and what remains must be what acts
//! on the joint besides its links' inertia: its applied effort less its damping, τ_d. So
//! `G_dᵀ λ = Q_d − τ_d`, solved with the QR factors of G_d the rates were solved with: uniquely
//! where the constraints are independent, otherwise the minimum-norm λ. λ acts on both links
//! of each closure, and every joint's wrench, the drivers' actuations included, is the tree's
//! answer under them: the backward pass is linear in the loads, so what λ adds is added to the
//! first pass's wrenches (`wrench::superpose`) on the joints between the root and the
//! closures' links.

use super::Loops;
use super::kinematics::{Frames, Row};
use super::{Indeterminate, names};
use crate::dynamics::wrench::{AppliedLoad, JointWrench, LinkMotion};
use crate::error::{Error, Result};
use crate::model::Model;
use nalgebra::{DMatrix, Isometry3, Vector3};

const COMPONENTS: [&str; 6] = [
    "force x", "force y", "force z", "torque x", "torque y", "torque z",
];

impl Loops {
    /// The loads λ puts on the two links of every closure (world axes, at P), appended to
    /// `out`, and each closure's wrench in `wrenches`.
    pub(super) fn apply(
        &self,
        poses: &[Isometry3<f64>],
        lambda: &[f64],
        out: &mut Vec<AppliedLoad>,
        wrenches: &mut Vec<JointWrench>,
    ) {
        let frames: Vec<Frames> = self.closures.iter().map(|c| Frames::at(c, poses)).collect();
        let dirs: Vec<Vector3<f64>> = self
            .closures
            .iter()
            .zip(&self.rows)
            .zip(&frames)
            .flat_map(|((c, rows), f)| rows.iter().map(move |&r| f.direction(c, r)))
            .collect();
        self.apply_at(&frames, &dirs, lambda, out, wrenches);
    }

    /// [`Loops::apply`] with the closures' frames and their rows' world directions given.
    fn apply_at(
        &self,
        frames: &[Frames],
        dirs: &[Vector3<f64>],
        lambda: &[f64],
        out: &mut Vec<AppliedLoad>,
        wrenches: &mut Vec<JointWrench>,
    ) {
        wrenches.clear();
        let mut k = 0;
        for ((c, rows), f) in self.closures.iter().zip(&self.rows).zip(frames) {
            let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
            for &row in rows {
                let d = dirs[k];
                match row {
                    Row::Force(_) => force += d * lambda[k],
                    _ => torque += d * lambda[k],
                }
                k += 1;
            }
            let p = f.p();
            out.push(AppliedLoad {
                link: c.child,
                point: p,
                force,
                torque,
            });
            out.push(AppliedLoad {
                link: c.parent,
                point: p,
                force: -force,
                torque: -torque,
            });
            let rt = f.b.rotation.inverse();
            wrenches.push(JointWrench {
                force: rt * force,
                torque: rt * torque,
                force_world: force,
                torque_world: torque,
                actuation: 0.0,
                limit: 0.0,
            });
        }
    }

    /// The closure wrenches of the instant whose rates were last solved ([`Loops::rates`]):
    /// `tree` holds the tree's wrenches without them (from `wrench::reactions`), `qd` the
    /// joints' velocities. The closures' loads are appended to `loads` and their wrenches
    /// written to `closures` (at the rates' poses); the caller adds what the loads do to the
    /// tree's joints (`wrench::superpose`).
    pub(crate) fn solve_loads(
        &mut self,
        model: &Model,
        tree: &[JointWrench],
        qd: &[f64],
        t: f64,
        loads: &mut Vec<AppliedLoad>,
        closures: &mut Vec<JointWrench>,
    ) -> Result<()> {
        debug_assert!(self.factored, "the rates are solved before the loads");
        let mut b = std::mem::take(&mut self.load_rhs);
        b.clear();
        for &j in &self.dependent {
            let acting = self.effort(j, t)? - model.joints[j].damping * qd[j];
            b.push(tree[j].actuation - acting);
        }
        let mut lambda = std::mem::take(&mut self.load_lambda);
        let solved = self.factor.min_norm(&b, &mut lambda);
        self.load_rhs = b;
        if !solved {
            self.load_lambda = lambda;
            return Err(Error::scenario(
                "closures",
                "the closure wrenches' solve failed",
            ));
        }
        if lambda.iter().any(|x| !x.is_finite()) {
            return Err(Error::Diverged {
                step: 0,
                time: t,
                message: format!(
                    "the closure wrenches became non-finite (loop joints {})",
                    names(model, &self.dependent)
                ),
            });
        }
        // At the poses of the rates' solve: its frames and directions.
        let w = self
            .work_solve
            .as_ref()
            .expect("the solve's buffers are back");
        self.apply_at(&w.frames, &w.dirs, &lambda, loads, closures);
        self.load_lambda = lambda;
        Ok(())
    }

    /// The reaction components that the redundant constraints leave indeterminate: those that
    /// any λ in the null space of G_dᵀ changes (the tree's pass with such a λ alone, no motion,
    /// no gravity, and the closures' own components).
    pub(super) fn indeterminate(
        &self,
        model: &Model,
        poses: &[Isometry3<f64>],
        gd: &DMatrix<f64>,
        redundant: usize,
    ) -> Vec<Indeterminate> {
        // The null space of G_dᵀ: the eigenvectors of G_d G_dᵀ of its `redundant` smallest
        // eigenvalues, the count the rank of G gave (one threshold for both).
        let gram = gd * gd.transpose();
        let eig = gram.symmetric_eigen();
        let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
        order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
        let mut seen = vec![[false; 6]; model.joints.len() + self.closures.len()];
        let motions = vec![LinkMotion::default(); model.links.len()];
        for &i in order.iter().take(redundant) {
            let v = eig.eigenvectors.column(i).into_owned();
            let (mut loads, mut own) = (Vec::new(), Vec::new());
            self.apply(poses, v.as_slice(), &mut loads, &mut own);
            let mut tree = Vec::new();
            crate::dynamics::wrench::reactions(
                model,
                poses,
                &motions,
                &Vector3::zeros(),
                &loads,
                &mut tree,
            );
            let parts = |w: &JointWrench| {
                [
                    w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z,
                ]
            };
            let all: Vec<[f64; 6]> = tree.iter().chain(&own).map(parts).collect();
            let scale = all
                .iter()
                .flat_map(|a| a.iter())
                .fold(0.0f64, |m, x| m.max(x.abs()));
            for (e, a) in all.iter().enumerate() {
                for (k, x) in a.iter().enumerate() {
                    if x.abs() > 1e-8 * scale {
                        seen[e][k] = true;
                    }
                }
            }
        }
        let mut out = Vec::new();
        for (e, s) in seen.iter().enumerate() {
            let element = if e < model.joints.len() {
                model.joints[e].name.clone()
            } else {
                self.closures[e - model.joints.len()].name.clone()
            };
            for (k, &hit) in s.iter().enumerate() {
                if hit {
                    out.push(Indeterminate {
                        element: element.clone(),
                        component: COMPONENTS[k],
                    });
                }
            }
        }
        out
    }
}
