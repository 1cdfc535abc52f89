//! The per-instant solve of the loops: the residuals and velocity rows at given poses, Newton on
//! the positions (damped when assembling, quasi-Newton with the last instant's factor along a
//! run), and the passive joints' rates (see the module above for the method).

use super::factor::Factor;
use super::kinematics::{self, Frames, Row};
use super::{Loops, MAX_NEWTON, POSITION_TOLERANCE, PREDICTION_TOLERANCE, names};
use crate::error::{Error, Result};
use crate::model::{JointKind, Model};
use nalgebra::{DMatrix, DVector, Isometry3, Vector3};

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

/// Link poses at `q` into `out` again after only the joints in `moved` (in the model's order)
/// changed position: the children of those joints, and nothing else, are placed again.
fn poses_update(model: &Model, q: &[f64], moved: &[usize], out: &mut [Isometry3<f64>]) {
    for &j in moved {
        let joint = &model.joints[j];
        out[joint.child] = out[joint.parent] * joint.child_in_parent(q[j]);
    }
}

/// A relative unit twist (angular, linear) of a closure per unit rate of a joint.
type Twist = (Vector3<f64>, Vector3<f64>);

/// The buffers of the per-instant solve, kept between instants (a step allocates nothing).
#[derive(Default)]
pub(super) struct Work {
    /// G's entries (m × columns, column-major).
    g: Vec<f64>,
    /// Each closure's relative unit twist per loop joint (closure-major), from the rates'
    /// closure pass, for γ.
    twists: Vec<Twist>,
    /// Each row's world direction at the instant's poses, and each closure's frames there.
    pub(super) dirs: Vec<Vector3<f64>>,
    pub(super) frames: Vec<Frames>,
    rhs: Vec<f64>,
    /// The residuals at the instant's poses.
    phi_now: Vec<f64>,
    x: Vec<f64>,
    lsq: Vec<f64>,
    step: Vec<f64>,
    /// The Newton iterations' own Jacobian, directions and factor, once they refactor.
    newton_g: Vec<f64>,
    newton_dirs: Vec<Vector3<f64>>,
    newton: Factor,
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

    /// The velocity rows' columns for `joints` at `poses` into `g` (m × joints.len(),
    /// column-major), and each row's world direction into `dirs`.
    fn jacobian_into(
        &self,
        model: &Model,
        poses: &[Isometry3<f64>],
        joints: &[usize],
        g: &mut Vec<f64>,
        dirs: &mut Vec<Vector3<f64>>,
    ) {
        let m = self.m;
        g.clear();
        g.resize(m * joints.len(), 0.0);
        dirs.clear();
        let mut k = 0;
        for (c, rows) in self.closures.iter().zip(&self.rows) {
            let f = Frames::at(c, poses);
            let p = f.p();
            // The rows' directions: fixed in the parent-side frame, turned by one matrix.
            let ra = f.a.rotation.to_rotation_matrix();
            dirs.extend(rows.iter().map(|&row| match row {
                Row::Force(d) | Row::Moment(d) => ra * d,
                Row::UniversalMoment => f.direction(c, row),
            }));
            for (col, &j) in joints.iter().enumerate() {
                let (w, v) = kinematics::unit_twist(model, &self.on_path, poses, c, j, &p);
                for (i, &row) in rows.iter().enumerate() {
                    g[col * m + k + i] = match row {
                        Row::Force(_) => dirs[k + i].dot(&v),
                        _ => dirs[k + i].dot(&w),
                    };
                }
            }
            k += rows.len();
        }
    }

    /// The velocity rows' columns for `joints` at `poses` (m × joints.len()).
    pub(super) fn jacobian(
        &self,
        model: &Model,
        poses: &[Isometry3<f64>],
        joints: &[usize],
    ) -> DMatrix<f64> {
        let (mut g, mut dirs) = (Vec::new(), Vec::new());
        self.jacobian_into(model, poses, joints, &mut g, &mut dirs);
        DMatrix::from_vec(self.m, joints.len(), g)
    }

    /// Newton on φ = 0 in the dependent coordinates of `q`; the largest |φ| reached and the
    /// iterations taken. With `quasi`, the iterations start with the last instant's factored
    /// G_d (an O(dt) older Jacobian: linear convergence at a rate of about dt times the loop's
    /// angular speed) and refactor only where a step gains less than tenfold. Between the
    /// iterations only the links the dependent joints move are placed again.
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
        if phi.len() != self.m {
            phi = DVector::zeros(self.m);
        }
        // The last iterate's residual, and its passive coordinates (in `saved`).
        let mut prev: Option<f64> = None;
        let mut saved = std::mem::take(&mut self.saved);
        let mut poses = std::mem::take(&mut self.poses);
        let mut work = self.work_solve.take().unwrap_or_default();
        let mut fresh = !quasi || !self.factored;
        // Whether this solve refactored (its factor in `work.newton`; the instant's factor in
        // `self.factor` stays for the loads).
        let mut own = false;
        let mut outcome = (f64::INFINITY, MAX_NEWTON);
        poses_into(model, q, &mut poses);
        for it in 0..=MAX_NEWTON {
            if it > 0 {
                poses_update(model, q, &self.newton_joints, &mut poses);
            }
            self.residuals(&poses, &mut phi);
            let res = phi.amax();
            if it == 0 {
                self.guess_residual = res;
            }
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
                        poses_update(model, q, &self.newton_joints, &mut poses);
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
            let ok = if !quasi {
                let g = self.jacobian(model, &poses, &self.dependent);
                match min_norm_solve(g, &phi) {
                    Some(x) => {
                        work.step.clear();
                        work.step.extend(x.iter());
                        true
                    }
                    None => false,
                }
            } else {
                if fresh {
                    // Its own buffers: `g`, `dirs` and `frames` hold the instant's, for the
                    // loads.
                    let (g, dirs) = (&mut work.newton_g, &mut work.newton_dirs);
                    self.jacobian_into(model, &poses, &self.dependent, g, dirs);
                    work.newton
                        .factor(&work.newton_g, self.m, self.dependent.len());
                    own = true;
                }
                let factor = if own { &work.newton } else { &self.factor };
                factor
                    .least_squares(phi.as_slice(), &mut work.step, &mut work.lsq, false)
                    .is_some()
            };
            if !ok || work.step.iter().any(|x| !x.is_finite()) {
                outcome = (res, it);
                break;
            }
            prev = Some(res);
            saved.clear();
            saved.extend(self.dependent.iter().map(|&j| q[j]));
            for (i, &j) in self.dependent.iter().enumerate() {
                q[j] -= work.step[i];
            }
            // Along a run, a guess already within the tolerance gets one step, which leaves
            // a residual of order |φ| dt ω, and no second evaluation: the residual reached is
            // measured on the poses the run steps to, at the next instant (`rates`).
            let tiny = work.step.iter().all(|x| x.abs() <= 1e-10);
            if quasi && it == 0 && res <= POSITION_TOLERANCE && tiny {
                outcome = (res, 1);
                break;
            }
            // Assembling (no previous instant to start near): a step that does not lower the
            // residual is halved until it does, so that a start pose near a singular one (a
            // stretched linkage: a Jacobian of nearly lower rank, a huge step) still reaches an
            // assembly. Along a run the guess is within O(dt⁴) and full steps are taken.
            if !quasi {
                let mut scale = 1.0;
                for _ in 0..40 {
                    poses_update(model, q, &self.newton_joints, &mut poses);
                    self.residuals(&poses, &mut phi);
                    let trial = phi.amax();
                    if trial.is_finite() && trial < res {
                        break;
                    }
                    scale *= 0.5;
                    for ((i, &j), &x) in self.dependent.iter().enumerate().zip(&saved) {
                        q[j] = x - scale * work.step[i];
                    }
                }
            }
        }
        self.poses = poses;
        self.phi = phi;
        self.saved = saved;
        self.work_solve = Some(work);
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
            let dirs: Vec<Vector3<f64>> = rows.iter().map(|&r| f.direction(c, r)).collect();
            kinematics::psi_dot(
                c,
                rows,
                &f,
                &dirs,
                poses,
                &motions,
                (w_rel, v_rel),
                &mut gamma,
            );
        }
        self.motions = motions;
        let out = DVector::from_column_slice(&gamma);
        self.gamma = gamma;
        out
    }

    /// The dependent joints' velocities and accelerations at the instant of `poses`, from
    /// every other joint's `qd`, `qdd` (written into `qd`, `qdd`), and the Newton correction
    /// of the dependent positions there (`correction`); an error at a singular pose. `false`
    /// (nothing solved) where the poses are the predictor's alone and its residual exceeds
    /// [`PREDICTION_TOLERANCE`]: the positions must be solved ([`Loops::solve_now`]) and set
    /// again.
    pub(crate) fn rates(
        &mut self,
        model: &Model,
        poses: &[Isometry3<f64>],
        qd: &mut [f64],
        qdd: &mut [f64],
        t: f64,
    ) -> Result<bool> {
        let nd = self.dependent.len();
        let m = self.m;
        let mut w = self.work_solve.take().unwrap_or_default();
        let res = self.instant(model, poses, &mut w);
        if self.predicted_only && !res.is_nan() {
            self.predicted = res;
        }
        // A guess taken alone is held to a tenth of the tolerance (what Newton's iterate would
        // reach is not left in the positions).
        if self.predicted_only && res.is_finite() && res > PREDICTION_TOLERANCE {
            self.work_solve = Some(w);
            return Ok(false);
        }
        if res.is_nan() || res > POSITION_TOLERANCE {
            self.work_solve = Some(w);
            return Err(Error::scenario(
                "closures",
                format!(
                    "the loop equations do not converge at t = {t} s (a residual of {res:.3e} on the poses reached): the mechanism cannot follow its drivers there (a limit of its workspace, a dead centre or toggle of the passive joints {}, or a step too long for the motion)",
                    names(model, &self.dependent),
                ),
            ));
        }
        self.residual_now = res;
        w.phi_now.clear();
        w.phi_now.extend_from_slice(&w.lsq[..m]);
        self.factor.factor(&w.g[..m * nd], m, nd);
        self.factored = true;
        let mut result = self.rates_from_factor(model, poses, qd, qdd, t, &mut w);
        if result.is_ok() {
            // The positions' Newton step at this instant, for the next instant's guess.
            match self
                .factor
                .least_squares(&w.phi_now, &mut w.step, &mut w.lsq, false)
            {
                Some(_) => {
                    for (i, &j) in self.dependent.iter().enumerate() {
                        self.correction[j] = -w.step[i];
                    }
                }
                None => {
                    result = Err(Error::scenario(
                        "closures",
                        "the loop's position correction failed",
                    ))
                }
            }
        }
        self.work_solve = Some(w);
        result.map(|()| true)
    }

    /// The dependent positions of `q` solved again at the current instant (a predictor that
    /// missed, see [`Loops::rates`]), from their values there; an error where Newton does not
    /// converge.
    pub(crate) fn solve_now(&mut self, model: &Model, q: &mut [f64], t: f64) -> Result<()> {
        self.predicted_only = false;
        self.predicted = f64::INFINITY;
        self.advance_positions(model, q, t, false)
    }

    /// One pass over the closures at the instant's `poses`: their frames, the rows' world
    /// directions, the loops' residual there (returned: the position solve's outcome on the
    /// poses the run reached), each closure's relative unit twist per loop joint and G's
    /// columns for the loop joints, into `w`.
    fn instant(&self, model: &Model, poses: &[Isometry3<f64>], w: &mut Work) -> f64 {
        let (m, nl) = (self.m, self.loop_joints.len());
        w.g.clear();
        w.g.resize(m * nl, 0.0);
        w.dirs.clear();
        w.frames.clear();
        w.twists.clear();
        w.twists.resize(
            self.closures.len() * nl,
            (Vector3::zeros(), Vector3::zeros()),
        );
        w.lsq.clear();
        w.lsq.resize(m, 0.0);
        let mut k = 0;
        for (ci, (c, rows)) in self.closures.iter().zip(&self.rows).enumerate() {
            let f = Frames::at(c, poses);
            let (ra, rb) = (
                f.a.rotation.to_rotation_matrix(),
                f.b.rotation.to_rotation_matrix(),
            );
            let n = rows.len();
            f.residuals_turned(c, rows, &ra, &rb, &mut w.lsq[k..k + n]);
            w.dirs.extend(rows.iter().map(|&row| match row {
                Row::Force(d) | Row::Moment(d) => ra * d,
                Row::UniversalMoment => (rb * c.axis2).cross(&(ra * c.axis)),
            }));
            let p = f.p();
            for &(col, sign) in &self.paths[ci] {
                let joint = &model.joints[self.loop_joints[col]];
                let pose = &poses[joint.child];
                let u = pose.rotation * joint.axis;
                let (tw, tv) = match joint.kind {
                    JointKind::Prismatic => (Vector3::zeros(), u * sign),
                    _ => (u * sign, u.cross(&(p - pose.translation.vector)) * sign),
                };
                w.twists[ci * nl + col] = (tw, tv);
                let g = &mut w.g[col * m + k..col * m + k + n];
                for ((gi, &row), d) in g.iter_mut().zip(rows).zip(&w.dirs[k..k + n]) {
                    *gi = match row {
                        Row::Force(_) => d.dot(&tv),
                        _ => d.dot(&tw),
                    };
                }
            }
            w.frames.push(f);
            k += n;
        }
        w.lsq.iter().fold(0.0f64, |a, x| a.max(x.abs()))
    }

    fn rates_from_factor(
        &mut self,
        model: &Model,
        poses: &[Isometry3<f64>],
        qd: &mut [f64],
        qdd: &mut [f64],
        t: f64,
        w: &mut Work,
    ) -> Result<()> {
        let (m, nd) = (self.m, self.dependent.len());
        let cond = self.factor.conditioning();
        if cond.is_nan() || cond <= 1e-8 {
            return Err(Error::scenario(
                "closures",
                format!(
                    "the mechanism reaches a singular pose at t = {t} s (a dead centre or toggle: the drivers lose control of the passive joints {}; the loop Jacobian's conditioning is {cond:.3e})",
                    names(model, &self.dependent),
                ),
            ));
        }
        // −G_p q̇_p, the drivers' part of the rows.
        w.rhs.clear();
        w.rhs.resize(m, 0.0);
        for (col, &j) in self.drivers.iter().enumerate() {
            let g = &w.g[(nd + col) * m..(nd + col + 1) * m];
            for (r, gi) in w.rhs.iter_mut().zip(g) {
                *r -= gi * qd[j];
            }
        }
        let left = self
            .factor
            .least_squares(&w.rhs, &mut w.x, &mut w.lsq, true)
            .ok_or_else(|| Error::scenario("closures", "the loop's rate solve failed"))?;
        // The rows must be consistent: drivers the loops do not allow leave a residual the
        // passive joints cannot take (the ranks at the start pose may hide it).
        let scale = w.rhs.iter().fold(0.0f64, |a, r| a.max(r.abs()));
        if left > 1e-9 * scale.max(1e-300) && left > 1e-12 {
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
            qd[j] = w.x[i];
            qdd[j] = 0.0;
        }
        // γ: the rows' time derivative with the dependent accelerations at zero, the relative
        // twists from the Jacobian's (every joint off the loops moves both links alike).
        let mut motions = std::mem::take(&mut self.motions);
        crate::dynamics::wrench::link_motions_at_origins(model, poses, qd, qdd, &mut motions);
        let mut gamma = std::mem::take(&mut self.gamma);
        gamma.clear();
        let nl = self.loop_joints.len();
        let mut k = 0;
        for (ci, (c, rows)) in self.closures.iter().zip(&self.rows).enumerate() {
            let f = &w.frames[ci];
            let (mut w_rel, mut v_rel) = (Vector3::zeros(), Vector3::zeros());
            for &(col, _) in &self.paths[ci] {
                let (tw, tv) = w.twists[ci * nl + col];
                let v = qd[self.loop_joints[col]];
                w_rel += tw * v;
                v_rel += tv * v;
            }
            let dirs = &w.dirs[k..k + rows.len()];
            kinematics::psi_dot(
                c,
                rows,
                f,
                dirs,
                poses,
                &motions,
                (w_rel, v_rel),
                &mut gamma,
            );
            k += rows.len();
        }
        self.motions = motions;
        for g in gamma.iter_mut() {
            *g = -*g;
        }
        let solved = self
            .factor
            .least_squares(&gamma, &mut w.x, &mut w.lsq, false);
        self.gamma = gamma;
        solved
            .ok_or_else(|| Error::scenario("closures", "the loop's acceleration solve failed"))?;
        for (i, &j) in self.dependent.iter().enumerate() {
            qdd[j] = w.x[i];
        }
        for &j in &self.dependent {
            self.qd[j] = qd[j];
            self.qdd[j] = qdd[j];
        }
        Ok(())
    }

    /// The dependent joints' positions at the next instant, solved from `q` (every joint's
    /// position there, the dependent ones' guesses), into `q_next`; an error naming the instant
    /// where Newton does not converge. With `guess_alone` (no joint's dynamics is integrated
    /// with the step's positions, so a guess that misses can still be set right at its instant),
    /// a guess whose last residual was within [`PREDICTION_TOLERANCE`] is taken as it is (its
    /// residual is measured at the next instant, [`Loops::rates`]).
    pub(crate) fn advance_positions(
        &mut self,
        model: &Model,
        q: &mut [f64],
        t: f64,
        guess_alone: bool,
    ) -> Result<()> {
        self.predicted_only = guess_alone && self.predicted <= PREDICTION_TOLERANCE;
        if !self.predicted_only {
            let (res, iters) = self.solve_positions(model, q, true);
            self.predicted = self.guess_residual;
            if res.is_nan() || res > POSITION_TOLERANCE {
                return Err(Error::scenario(
                    "closures",
                    format!(
                        "the loop equations do not converge at t = {t} s (residual {res:.3e} after {iters} Newton steps): the mechanism cannot follow its drivers there (a limit of its workspace, a dead centre or toggle of the passive joints {}, drivers the loops do not allow away from the start pose, where a singular pose can hide it, or a step too long for the motion); the loop Jacobian's conditioning one step before was {:.3e} (it falls towards 0 at a singular pose)",
                        names(model, &self.dependent),
                        if self.factored {
                            self.factor.conditioning()
                        } else {
                            f64::NAN
                        }
                    ),
                ));
            }
        }
        for &j in &self.dependent {
            self.q_next[j] = q[j];
        }
        Ok(())
    }
}
