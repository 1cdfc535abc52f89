//! The loops' part of a step: the passive loop joints' motion at t_n from the drivers' (their
//! velocities and accelerations, exactly), and their positions at t_{n+1} (Newton), before
//! rapier is handed the kinematic joints' velocities (`crate::dynamics::closure`).

use super::*;
use crate::error::Result;

impl Simulation {
    /// Solves the loops at t_n (rates) and for t_{n+1} (positions); nothing without closures.
    pub(super) fn solve_loops(&mut self, t: f64, t_next: f64) -> Result<()> {
        let Some(loops) = self.loops.as_mut() else {
            return Ok(());
        };
        let nj = self.model.joints.len();
        let dt = self.scenario.dt;
        if self.n > 0 {
            for &j in &loops.dependent {
                loops.q[j] = loops.q_next[j];
            }
        }
        loops.residual_now = loops.residual;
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
                    (Drive::Prescribed(law), _) => (_, qd[j], qdd[j]) = law.eval3(t)?,
                    (Drive::Effort { .. }, Some(k)) => qd[j] = v[k],
                    _ => {}
                }
            }
        }
        loops.rates(&self.model, &self.curr.poses, &mut qd, &mut qdd, t)?;
        // The positions at t_{n+1}: the drivers on their laws, the passive joints from their
        // Taylor step (the jerk from the last two accelerations: a guess within O(dt⁴) of the
        // solution, which Newton then takes to rounding in a few iterations); past the run's
        // end (nothing reported) the Taylor step alone.
        for &j in &loops.dependent {
            let jerk = if self.n > 0 {
                (qdd[j] - loops.qdd_prev[j]) / dt
            } else {
                0.0
            };
            q[j] += dt * qd[j] + 0.5 * dt * dt * qdd[j] + dt * dt * dt / 6.0 * jerk;
            loops.qdd_prev[j] = qdd[j];
        }
        if self.n < self.last {
            for &j in &loops.drivers {
                if let Drive::Prescribed(law) = &self.scenario.drives[j] {
                    q[j] = law.value(t_next)?;
                }
            }
            loops.advance_positions(&self.model, &mut q, t_next)?;
        } else {
            for &j in &loops.dependent {
                loops.q_next[j] = q[j];
            }
        }
        loops.work = (q, qd, qdd);
        Ok(())
    }
}
