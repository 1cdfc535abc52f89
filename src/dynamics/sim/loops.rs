//! The loops' part of a step: the passive loop joints' motion at t_n from the drivers' (their
//! velocities and accelerations, exactly), and their positions at t_{n+1} (Newton), before
//! rapier is handed the kinematic joints' velocities (`crate::dynamics::closure`).

use super::*;
use crate::error::Result;

impl Simulation {
    /// Solves the loops at t_n (rates) and for t_{n+1} (positions); nothing without closures.
    /// Where the positions reached are a predictor's that missed the tolerance, they are solved
    /// at t_n and set in rapier first.
    pub(super) fn solve_loops(&mut self, t: f64, t_next: f64) -> Result<()> {
        if self.solve_loops_at(t, t_next)? {
            return Ok(());
        }
        self.repair_loops(t)?;
        // Newton's positions now: the rates either solve or fail with their own error.
        self.solve_loops_at(t, t_next).map(|_| ())
    }

    /// The dependent joints' positions at t_n solved from the predictor's and set in rapier
    /// (its poses and the snapshot follow).
    fn repair_loops(&mut self, t: f64) -> Result<()> {
        let loops = self.loops.as_mut().expect("loops");
        let mut q = self.curr.q.clone();
        for &j in &loops.dependent {
            q[j] = loops.q[j];
        }
        loops.solve_now(&self.model, &mut q, t)?;
        let mb = self
            .multibody_joints
            .get_multibody_mut(self.multibody)
            .expect("multibody");
        mb.apply_displacements(&displacement(
            mb.ndofs(),
            &self.dof,
            &loops.dependent,
            &q,
            &self.curr.q,
        ));
        mb.forward_kinematics(&self.bodies, false);
        mb.update_rigid_bodies(&mut self.bodies, true);
        let mut curr = std::mem::take(&mut self.curr);
        self.read_snapshot_into(&mut curr);
        self.curr = curr;
        Ok(())
    }

    /// [`Simulation::solve_loops`] on the poses as they are; `false` where they must be
    /// solved again first.
    fn solve_loops_at(&mut self, t: f64, t_next: f64) -> Result<bool> {
        let Some(loops) = self.loops.as_mut() else {
            return Ok(true);
        };
        let nj = self.model.joints.len();
        let dt = self.scenario.dt;
        if self.n > 0 {
            for &j in &loops.dependent {
                loops.q[j] = loops.q_next[j];
            }
        }
        loops.residual_now = loops.residual;
        // Loops that move freely are rapier's (with the projection after each step).
        if loops.free {
            return Ok(true);
        }
        // Every other joint's rates at t_n: a prescribed joint's from its law, a free joint's
        // velocity from rapier (its acceleration does not enter the loops' relative motion).
        let (mut q, mut qd, mut qdd) = std::mem::take(&mut loops.work);
        q.clone_from(&self.curr.q);
        qd.clear();
        qd.resize(nj, 0.0);
        qdd.clear();
        qdd.resize(nj, 0.0);
        {
            let mb = self
                .multibody_joints
                .get_multibody(self.multibody)
                .expect("multibody");
            let v = mb.generalized_velocity();
            for (j, d) in self.scenario.drives.iter().enumerate() {
                if loops.is_dependent[j] {
                    q[j] = loops.q[j];
                    continue;
                }
                match (d, self.dof[j]) {
                    (Drive::Prescribed(law), _) => {
                        let (x, v, a) = law.eval3(t)?;
                        (qd[j], qdd[j]) = (v, a);
                        // A driver's law at t_n, kept for the step (`advance`).
                        if loops.from_loops[j] {
                            (loops.q[j], loops.qd[j], loops.qdd[j]) = (x, v, a);
                        }
                    }
                    (Drive::Effort { .. }, Some(k)) => qd[j] = v[k],
                    _ => {}
                }
            }
        }
        if !loops.rates(&self.model, &self.curr.poses, &mut qd, &mut qdd, t)? {
            loops.work = (q, qd, qdd);
            return Ok(false);
        }
        // A kept mimic against the loop, at the positions the instant reached.
        loops.check_mimics(&self.model, &q, t)?;
        // The positions at t_{n+1}: the drivers on their laws, the passive joints from the
        // quintic through this instant's and the last one's positions (each with its Newton
        // correction at its instant), velocities and accelerations (exact to O(dt⁶): within
        // rounding on the examples, and Newton takes it there where it is not); at the first
        // instant, from its Taylor step. Past the run's end (nothing reported) the guess alone.
        for &j in &loops.dependent {
            let (q1, v1, a1) = (self.curr.q[j] + loops.correction[j], qd[j], qdd[j]);
            q[j] = if self.n > 0 {
                let (q0, v0, a0) = (loops.q_prev[j], loops.qd_prev[j], loops.qdd_prev[j]);
                32.0 * q1 - 31.0 * q0 - dt * (16.0 * v1 + 14.0 * v0)
                    + dt * dt * (4.0 * a1 - 2.0 * a0)
            } else {
                q1 + dt * v1 + 0.5 * dt * dt * a1
            };
            loops.q_prev[j] = q1;
            loops.qd_prev[j] = v1;
            loops.qdd_prev[j] = a1;
        }
        if self.n < self.last {
            for &j in &loops.drivers {
                if let Drive::Prescribed(law) = &self.scenario.drives[j] {
                    q[j] = law.value(t_next)?;
                    loops.q_next[j] = q[j];
                }
            }
            // The guess alone only where every joint is prescribed: beside free joints the
            // step's positions enter their dynamics, and a guess that missed could not be
            // set right afterwards.
            loops.advance_positions(&self.model, &mut q, t_next, self.kinematic_only)?;
        } else {
            for &j in &loops.dependent {
                loops.q_next[j] = q[j];
            }
            // Past the run's end the drivers' laws are not asked (see `advance`).
            for &j in &loops.drivers {
                loops.q_next[j] = loops.q[j] + dt * loops.qd[j] + 0.5 * dt * dt * loops.qdd[j];
            }
        }
        loops.work = (q, qd, qdd);
        Ok(true)
    }
}

impl Simulation {
    /// Free loops: the state just stepped to t_{n+1} projected back onto the loops (positions,
    /// then velocities, of the free joints), written back into rapier, the drift before
    /// it kept as the next instant's closure residual; an error where a free joint has left its
    /// `<limit>` range (no stop acts beside free loops).
    pub(super) fn project_loops(&mut self, t_next: f64) -> Result<()> {
        let Some(loops) = self.loops.as_mut().filter(|l| l.free) else {
            return Ok(());
        };
        let nj = self.model.joints.len();
        let mut q = self.curr.q.clone();
        let mut qd = vec![0.0; nj];
        {
            let mb = self
                .multibody_joints
                .get_multibody(self.multibody)
                .expect("multibody");
            let v = mb.generalized_velocity();
            for (j, d) in self.scenario.drives.iter().enumerate() {
                match (d, self.dof[j]) {
                    (Drive::Prescribed(law), _) => qd[j] = law.eval3(t_next)?.1,
                    (Drive::Effort { .. }, Some(k)) => qd[j] = v[k],
                    _ => {}
                }
            }
        }
        let drift = loops.project(&self.model, &mut q, &mut qd, t_next)?;
        loops.residual = drift;
        for &j in &loops.free_joints {
            let joint = &self.model.joints[j];
            if let Some(l) = joint.limit
                && (q[j] < l.lower || q[j] > l.upper)
            {
                return Err(crate::error::Error::scenario(
                    format!("joint \"{}\"", joint.name),
                    format!(
                        "moves freely beside the closed loops and reaches its <limit> range [{}, {}] at t = {} s (q = {}): joint stops beside loops that move freely are not supported yet (widen the limit, or make the joint continuous, if the mechanism does not really stop there)",
                        l.lower, l.upper, t_next, q[j]
                    ),
                ));
            }
        }
        let mb = self
            .multibody_joints
            .get_multibody_mut(self.multibody)
            .expect("multibody");
        // Every free joint: the mass metric moves those beside the loops too (an impulse on the
        // loop pushes what carries it).
        mb.apply_displacements(&displacement(
            mb.ndofs(),
            &self.dof,
            &loops.free_joints,
            &q,
            &self.curr.q,
        ));
        {
            let mut v = mb.generalized_velocity_mut();
            for &j in &loops.free_joints {
                if let Some(k) = self.dof[j] {
                    v[k] = qd[j];
                }
            }
        }
        mb.forward_kinematics(&self.bodies, false);
        mb.update_rigid_bodies(&mut self.bodies, true);
        let mut curr = std::mem::take(&mut self.curr);
        self.read_snapshot_into(&mut curr);
        self.curr = curr;
        Ok(())
    }
}

/// The generalized displacement (one entry per rapier dof) that takes `joints` from their
/// positions in `from` to those in `to` (indexed by joint), the other dofs held.
fn displacement(
    ndofs: usize,
    dof: &[Option<usize>],
    joints: &[usize],
    to: &[f64],
    from: &[f64],
) -> Vec<f64> {
    let mut disp = vec![0.0; ndofs];
    for &j in joints {
        if let Some(k) = dof[j] {
            disp[k] = to[j] - from[j];
        }
    }
    disp
}
