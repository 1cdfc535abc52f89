//! The free joints' accelerations at the reported state.
//!
//! rapier's step is semi-implicit: it solves `(M + dt·D + A + dt·G) Δv/dt = f(q_n, v_n)`, where
//! `G` linearises the gyroscopic and Coriolis terms, so its velocity increment over the step is
//! not the acceleration of the state (q_n, v_n) it started from. Reported with that state, the
//! increment leaves a residue of O(dt) in every wrench: an undamped passive joint "transmits"
//! a few mN·m that no joint without a motor can carry (16 mN·m on the hybrid UR5's wrist at
//! dt = 2e-3 s, halving with dt).
//!
//! The dynamics at the reported state are linear in the free joints' accelerations:
//! for every free dof f, the axial component of the Newton–Euler wrench (what the joint
//! transmits, `wrench::reactions`) plus the armature's `A_f q̈_f` must equal what acts on the dof
//! besides the links' inertia: the effort, the damping `−D_f q̇_f` at the reported velocity, the
//! Coulomb friction and the stop's load of the step. At rapier's accelerations the difference
//! is a residual `r = (M + A)(q̈ − q̈*)`, with q̈* the accelerations of the state. rapier's own
//! factorised `M + dt·D + A` (`Multibody::solve_augmented_mass`) gives q̈ − q̈* exactly: in one
//! solve where no free joint is damped, and otherwise through the small system
//! `(I − S·dt·D) x = S r`, `S` that inverse, whose columns are needed only for the damped dofs.
//!
//! The trajectory is rapier's; only the accelerations reported with each state change, by
//! O(dt), and every wrench of that instant is then the wrench of that state. A passive joint
//! without damping reports zero to rounding, with damping `−D q̇`. Free joints held by
//! `<mimic>` couplings are left with rapier's increments: the couplings' own generalized forces
//! would have to join the balance, and they are not separated from the solver's.

use super::*;
use crate::dynamics::wrench;

impl Simulation {
    /// Replaces the effort joints' accelerations in `self.qdd` (rapier's increments over the
    /// step) by the accelerations of the state at t_n; `torque[j]` is the effort applied on
    /// free joint j's dof this step (N·m or N, after any gearbox).
    pub(super) fn explicit_accelerations(&mut self, torque: &[f64]) {
        let mb = self
            .multibody_joints
            .get_multibody(self.multibody)
            .expect("multibody");
        let free: Vec<(usize, usize)> = self
            .scenario
            .drives
            .iter()
            .enumerate()
            .filter_map(|(j, d)| match (d, self.dof[j]) {
                (Drive::Effort { .. }, Some(k)) => Some((j, k)),
                _ => None,
            })
            .collect();
        if free.is_empty() || !mb.couplings().is_empty() {
            return;
        }
        wrench::link_motions(
            &self.model,
            &self.curr.poses,
            &self.qd,
            &self.qdd,
            &mut self.motions,
        );
        wrench::reactions(
            &self.model,
            &self.curr.poses,
            &self.motions,
            &self.scenario.gravity,
            &self.applied,
            &mut self.result.wrenches,
        );
        let nd = mb.ndofs();
        let (damping, armature) = (mb.damping(), mb.armature());
        let dt = self.scenario.dt;
        let mut r = nalgebra::DVector::<f64>::zeros(nd);
        for &(j, k) in &free {
            let acting =
                torque[j] - damping[k] * self.qd[j] + self.result.friction[j] + self.stop_force[j];
            r[k] = self.result.wrenches[j].actuation + armature[k] * self.qdd[j] - acting;
        }
        let mut x = r;
        mb.solve_augmented_mass(&mut x);
        let damped: Vec<usize> = free
            .iter()
            .map(|&(_, k)| k)
            .filter(|&k| damping[k] != 0.0)
            .collect();
        if !damped.is_empty() {
            let mut system = nalgebra::DMatrix::<f64>::identity(nd, nd);
            let mut col = nalgebra::DVector::<f64>::zeros(nd);
            for &k in &damped {
                col.fill(0.0);
                col[k] = dt * damping[k];
                mb.solve_augmented_mass(&mut col);
                let mut c = system.column_mut(k);
                c -= &col;
            }
            // I − S·dt·D is invertible: S·dt·D is similar to a symmetric matrix with
            // eigenvalues in [0, 1) (dt·D ≥ 0 against the positive definite M + A).
            match system.lu().solve(&x) {
                Some(y) if y.iter().all(|v| v.is_finite()) => x = y,
                _ => return,
            }
        }
        if x.iter().all(|v| v.is_finite()) {
            for &(j, k) in &free {
                self.qdd[j] -= x[k];
            }
        }
    }
}
