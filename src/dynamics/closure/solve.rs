//! The per-instant solve of the loops: the residuals and velocity rows at given poses, Newton on
//! the positions (damped when assembling, quasi-Newton with the last instant's factor along a
//! run), and the passive joints' rates (see the module above for the method).

use super::kinematics::{self, Frames, Row};
use super::{Loops, MAX_NEWTON, POSITION_TOLERANCE, names};
use crate::error::{Error, Result};
use crate::model::{JointKind, Model};
use nalgebra::{DMatrix, DVector, Isometry3, Vector3};

/// G_d = Q R (thin QR): least squares in the dependent rates, and the minimum-norm closure
/// wrenches, from one factorisation. Where G_d has full column rank (the loops fix every
/// passive joint), both are exact for consistent rows.
pub(super) struct Factor {
    q: DMatrix<f64>,
    r: DMatrix<f64>,
}

impl Factor {
    fn new(gd: DMatrix<f64>) -> Factor {
        let qr = gd.qr();
        Factor {
            q: qr.q(),
            r: qr.r(),
        }
    }

    /// The ratio of R's smallest to its largest diagonal entry (0 where G_d loses rank).
    fn conditioning(&self) -> f64 {
        let d = self.r.diagonal().map(f64::abs);
        if d.is_empty() {
            return 1.0;
        }
        d.min() / d.max().max(1e-300)
    }

    /// The x minimising |G_d x − rhs|.
    fn least_squares(&self, rhs: &DVector<f64>) -> Option<DVector<f64>> {
        self.r.solve_upper_triangular(&self.q.tr_mul(rhs))
    }

    /// The minimum-norm λ with G_dᵀ λ = b: λ = Q R⁻ᵀ b.
    pub(super) fn min_norm(&self, b: &DVector<f64>) -> Option<DVector<f64>> {
        self.r.tr_solve_upper_triangular(b).map(|y| &self.q * y)
    }
}

/// The minimum-norm least-squares x of `g x = rhs`, singular values below 1e-10 of the largest
/// taken as zero.
pub(super) fn min_norm_solve(g: DMatrix<f64>, rhs: &DVector<f64>) -> Option<DVector<f64>> {
    if g.ncols() == 0 {
        return Some(DVector::zeros(0));
    }
    let svd = g.svd(true, true);
    let eps = 1e-10 * svd.singular_values.max();
    svd.solve(rhs, eps.max(1e-300)).ok()
}

/// Link poses at `q` into `out` (the model's forward kinematics without allocating).
pub(super) fn poses_into(model: &Model, q: &[f64], out: &mut Vec<Isometry3<f64>>) {
    out.clear();
    out.resize(model.links.len(), Isometry3::identity());
    for (j, joint) in model.joints.iter().enumerate() {
        out[joint.child] = out[joint.parent] * joint.child_in_parent(q[j]);
    }
}

impl Loops {
    /// Every row's residual φ at `poses`.
    pub(super) fn residuals(&self, poses: &[Isometry3<f64>], out: &mut DVector<f64>) {
        let mut k = 0;
        for (c, rows) in self.closures.iter().zip(&self.rows) {
            let n = rows.len();
            Frames::at(c, poses).residuals(c, rows, &mut out.as_mut_slice()[k..k + n]);
            k += n;
        }
    }

    /// The velocity rows' columns for `joints` at `poses` (m × joints.len()).
    pub(super) fn jacobian(
        &self,
        model: &Model,
        poses: &[Isometry3<f64>],
        joints: &[usize],
    ) -> DMatrix<f64> {
        let mut g = DMatrix::zeros(self.m, joints.len());
        let mut k = 0;
        for (c, rows) in self.closures.iter().zip(&self.rows) {
            let f = Frames::at(c, poses);
            let p = f.p();
            // A closure has at most six rows: their world directions, once per closure.
            let mut dirs = [Vector3::zeros(); 6];
            for (d, &row) in dirs.iter_mut().zip(rows) {
                *d = f.direction(c, row);
            }
            for (col, &j) in joints.iter().enumerate() {
                let (w, v) = kinematics::unit_twist(model, &self.on_path, poses, c, j, &p);
                for (i, &row) in rows.iter().enumerate() {
                    g[(k + i, col)] = match row {
                        Row::Force(_) => dirs[i].dot(&v),
                        _ => dirs[i].dot(&w),
                    };
                }
            }
            k += rows.len();
        }
        g
    }

    /// Newton on φ = 0 in the dependent coordinates of `q`; the largest |φ| reached and the
    /// iterations taken. With `quasi`, the iterations start with the last instant's factored
    /// G_d (an O(dt) older Jacobian: linear convergence at a rate of about dt times the loop's
    /// angular speed) and refactor only where a step gains less than tenfold.
    pub(super) fn solve_positions(
        &mut self,
        model: &Model,
        q: &mut [f64],
        quasi: bool,
    ) -> (f64, usize) {
        // Newton is taken on past the tolerance until the residual is at rounding (POLISHED)
        // or stops falling, so that what the tolerance admits is not left in the positions;
        // the previous iterate is kept if a step made things worse.
        const POLISHED: f64 = 1e-15;
        let mut phi = std::mem::take(&mut self.phi);
        phi.resize_vertically_mut(self.m, 0.0);
        // The last iterate's residual, and its passive coordinates (in `saved`).
        let mut prev: Option<f64> = None;
        let mut saved = std::mem::take(&mut self.saved);
        let mut poses = std::mem::take(&mut self.poses);
        let mut fresh = !quasi || self.factor.is_none();
        // A factor of this solve's own, once it refactors (the instant's factor in
        // `self.factor` stays for the loads).
        let mut own: Option<Factor> = None;
        let mut outcome = (f64::INFINITY, MAX_NEWTON);
        for it in 0..=MAX_NEWTON {
            poses_into(model, q, &mut poses);
            self.residuals(&poses, &mut phi);
            let res = phi.amax();
            if !res.is_finite() {
                outcome = (f64::INFINITY, it);
                break;
            }
            if let Some(p) = prev {
                if p <= POSITION_TOLERANCE && res >= 0.5 * p {
                    outcome = if res > p {
                        for (&j, &x) in self.dependent.iter().zip(&saved) {
                            q[j] = x;
                        }
                        (p, it)
                    } else {
                        (res, it)
                    };
                    break;
                }
                // The old Jacobian converges too slowly here: refactor from now on.
                if !fresh && res > 0.1 * p {
                    fresh = true;
                }
            }
            if res <= POLISHED || it == MAX_NEWTON {
                outcome = (res, it);
                break;
            }
            // Assembling (loops that move freely included: more passive joints than independent
            // constraints): the minimum-norm Newton step, from the SVD.
            let step = if !quasi {
                let g = self.jacobian(model, &poses, &self.dependent);
                min_norm_solve(g, &phi)
            } else {
                if fresh {
                    let g = self.jacobian(model, &poses, &self.dependent);
                    own = Some(Factor::new(g));
                }
                let factor = if fresh {
                    own.as_ref()
                } else {
                    self.factor.as_ref()
                };
                factor.and_then(|f| f.least_squares(&phi))
            };
            let Some(step) = step else {
                outcome = (res, it);
                break;
            };
            if step.iter().any(|x| !x.is_finite()) {
                outcome = (res, it);
                break;
            }
            prev = Some(res);
            saved.clear();
            saved.extend(self.dependent.iter().map(|&j| q[j]));
            for (i, &j) in self.dependent.iter().enumerate() {
                q[j] -= step[i];
            }
            // Assembling (no previous instant to start near): a step that does not lower the
            // residual is halved until it does, so that a start pose near a singular one (a
            // stretched linkage: a Jacobian of nearly lower rank, a huge step) still reaches an
            // assembly. Along a run the guess is within O(dt⁴) and full steps are taken.
            if !quasi {
                let mut scale = 1.0;
                for _ in 0..40 {
                    poses_into(model, q, &mut poses);
                    self.residuals(&poses, &mut phi);
                    let trial = phi.amax();
                    if trial.is_finite() && trial < res {
                        break;
                    }
                    scale *= 0.5;
                    for ((i, &j), &x) in self.dependent.iter().enumerate().zip(&saved) {
                        q[j] = x - scale * step[i];
                    }
                }
            }
        }
        self.poses = poses;
        self.phi = phi;
        self.saved = saved;
        outcome
    }

    /// γ, the velocity rows' time derivative at the accelerations `qdd` (the unknown ones at
    /// zero): G q̈ + γ = 0 along the loops.
    pub(super) fn gamma(
        &mut self,
        model: &Model,
        poses: &[Isometry3<f64>],
        qd: &[f64],
        qdd: &[f64],
    ) -> DVector<f64> {
        let mut motions = std::mem::take(&mut self.motions);
        crate::dynamics::wrench::link_motions(model, poses, qd, qdd, &mut motions);
        let mut gamma = std::mem::take(&mut self.gamma);
        gamma.clear();
        for (c, rows) in self.closures.iter().zip(&self.rows) {
            let f = Frames::at(c, poses);
            let p = f.p();
            let (mut w_rel, mut v_rel) = (Vector3::zeros(), Vector3::zeros());
            for (j, joint) in model.joints.iter().enumerate() {
                if joint.kind != JointKind::Fixed {
                    let (w, v) = kinematics::unit_twist(model, &self.on_path, poses, c, j, &p);
                    w_rel += w * qd[j];
                    v_rel += v * qd[j];
                }
            }
            kinematics::psi_dot(c, rows, &f, poses, &motions, (w_rel, v_rel), &mut gamma);
        }
        self.motions = motions;
        let out = DVector::from_column_slice(&gamma);
        self.gamma = gamma;
        out
    }

    /// The dependent joints' velocities and accelerations at the instant of `poses`, from
    /// every other joint's `qd`, `qdd` (written into `qd`, `qdd`); an error at a singular pose.
    pub(crate) fn rates(
        &mut self,
        model: &Model,
        poses: &[Isometry3<f64>],
        qd: &mut [f64],
        qdd: &mut [f64],
        t: f64,
    ) -> Result<()> {
        let nd = self.dependent.len();
        let g = self.jacobian(model, poses, &self.loop_joints);
        let factor = Factor::new(g.columns(0, nd).into_owned());
        let cond = factor.conditioning();
        if cond.is_nan() || cond <= 1e-8 {
            return Err(Error::scenario(
                "closures",
                format!(
                    "the mechanism reaches a singular pose at t = {t} s (a dead centre or toggle: the drivers lose control of the passive joints {}; the loop Jacobian's conditioning is {cond:.3e})",
                    names(model, &self.dependent),
                ),
            ));
        }
        let vp = DVector::from_iterator(self.drivers.len(), self.drivers.iter().map(|&j| qd[j]));
        let rhs = -(g.columns(nd, self.drivers.len()) * vp);
        let vd = factor
            .least_squares(&rhs)
            .ok_or_else(|| Error::scenario("closures", "the loop's rate solve failed"))?;
        // The rows must be consistent: drivers the loops do not allow leave a residual the
        // passive joints cannot take (the ranks at the start pose may hide it).
        let left = (&factor.q * (&factor.r * &vd) - &rhs).amax();
        if left > 1e-9 * rhs.amax().max(1e-300) && left > 1e-12 {
            return Err(Error::scenario(
                "closures",
                format!(
                    "at t = {t} s the prescribed joints {} move the loops in a way the closures do not allow (a velocity residual of {left:.3e} that the passive joints {} cannot take): the drivers over-determine the mechanism here, though not at its start pose; make some of them passive",
                    names(model, &self.drivers),
                    names(model, &self.dependent)
                ),
            ));
        }
        for (i, &j) in self.dependent.iter().enumerate() {
            qd[j] = vd[i];
            qdd[j] = 0.0;
        }
        // γ: the rows' time derivative with the dependent accelerations at zero.
        let rhs = -self.gamma(model, poses, qd, qdd);
        let ad = factor
            .least_squares(&rhs)
            .ok_or_else(|| Error::scenario("closures", "the loop's acceleration solve failed"))?;
        for (i, &j) in self.dependent.iter().enumerate() {
            qdd[j] = ad[i];
        }
        for &j in &self.dependent {
            self.qd[j] = qd[j];
            self.qdd[j] = qdd[j];
        }
        self.factor = Some(factor);
        Ok(())
    }

    /// The dependent joints' positions at the next instant, solved from `q` (every joint's
    /// position there, the dependent ones' Taylor guesses), into `q_next`; an error naming the
    /// instant where Newton does not converge.
    pub(crate) fn advance_positions(&mut self, model: &Model, q: &mut [f64], t: f64) -> Result<()> {
        let (res, iters) = self.solve_positions(model, q, true);
        if res.is_nan() || res > POSITION_TOLERANCE {
            return Err(Error::scenario(
                "closures",
                format!(
                    "the loop equations do not converge at t = {t} s (residual {res:.3e} after {iters} Newton steps): the mechanism cannot follow its drivers there (a limit of its workspace, a dead centre or toggle of the passive joints {}, drivers the loops do not allow away from the start pose, where a singular pose can hide it, or a step too long for the motion); the loop Jacobian's conditioning one step before was {:.3e} (it falls towards 0 at a singular pose)",
                    names(model, &self.dependent),
                    self.factor.as_ref().map_or(f64::NAN, Factor::conditioning)
                ),
            ));
        }
        self.residual = res;
        for &j in &self.dependent {
            self.q_next[j] = q[j];
        }
        Ok(())
    }
}
