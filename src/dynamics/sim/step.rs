//! The step: [`Simulation::advance`] resolves the loads, hands the efforts, the prescribed
//! joints' velocities and accelerations to rapier, steps it, applies the friction and the
//! joint stops, and hands the state at t_n to the wrench extraction; [`Simulation::run`]
//! steps a whole scenario.

use super::*;
use crate::drive::scenario::{Drive, LimitPolicy, LoadAxes};
use crate::dynamics::wrench::{self, AppliedLoad};
use crate::error::{Error, Result};
use crate::text::short;
use nalgebra::Vector3;

impl Simulation {
    /// The loads at time t, resolved in world axes on the current link poses.
    fn resolve_loads(&mut self, t: f64) -> Result<()> {
        self.applied.clear();
        for load in &self.scenario.loads {
            let pose = &self.curr.poses[load.link];
            let (f, m) = load.eval(t)?;
            let (f, m) = match load.axes {
                LoadAxes::World => (f, m),
                LoadAxes::Link => (pose.rotation * f, pose.rotation * m),
            };
            self.applied.push(AppliedLoad {
                link: load.link,
                point: (pose * nalgebra::Point3::from(load.point)).coords,
                force: f,
                torque: m,
            });
        }
        Ok(())
    }

    /// Steps rapier from t_n to t_{n+1} and returns the results at t_n.
    pub fn advance(&mut self) -> Result<&StepResult> {
        let dt = self.scenario.dt;
        let n = self.n;
        let t = self.grid.at(n);
        let t_next = self.grid.at(n + 1);
        let nj = self.model.joints.len();
        self.qd.resize(nj, 0.0);
        self.qdd.resize(nj, 0.0);
        self.laws.clear();
        self.laws.resize(nj, None);
        let use_pipeline = !self.kinematic_only || self.force_pipeline;
        self.solve_loops(t, t_next)?;
        if use_pipeline {
            for b in &self.body {
                if let Some(rb) = self.bodies.get_mut(*b) {
                    rb.reset_forces(false);
                    rb.reset_torques(false);
                }
            }
        }
        {
            let mb = self
                .multibody_joints
                .get_multibody_mut(self.multibody)
                .expect("multibody");
            let mut v = mb.generalized_velocity_mut();
            for (j, d) in self.scenario.drives.iter().enumerate() {
                match (d, self.dof[j]) {
                    (Drive::Prescribed(law), Some(k)) => {
                        // The law's own derivatives at t_n, and the velocity that lands rapier's
                        // integrator exactly on the law at t_{n+1} (a loop's passive joint: the
                        // loop solve's, and a driven loop's drivers' laws as it evaluated them,
                        // `solve_loops`).
                        let dependent = self.loops.as_ref().filter(|l| l.from_loops[j]);
                        let (q, qd, qdd) = match dependent {
                            Some(l) => (l.q[j], l.qd[j], l.qdd[j]),
                            None => law.eval3(t)?,
                        };
                        self.qd[j] = qd;
                        self.qdd[j] = qdd;
                        self.laws[j] = Some([q, qd, qdd]);
                        // The last instant's step goes past the run: the law is not asked
                        // beyond its end (it may not be defined there); rapier is carried on
                        // along the law's Taylor polynomial, which no reported number uses.
                        let q_next = if let Some(l) = dependent {
                            l.q_next[j]
                        } else if n < self.last {
                            law.value(t_next)?
                        } else {
                            q + qd * dt + 0.5 * qdd * dt * dt
                        };
                        // Each instant's own position against the limits, t_0 to t_N.
                        let joint = &self.model.joints[j];
                        if let (Some(beyond), Some(l)) = (limit_excess(joint, q), joint.limit) {
                            if self.scenario.limit_policy == LimitPolicy::Error {
                                return Err(Error::scenario(
                                    format!("motion of joint \"{}\"", joint.name),
                                    format!(
                                        "leaves its limits [{}, {}] {unit} at t = {} s (q = {} {unit})",
                                        short(l.lower),
                                        short(l.upper),
                                        short(t),
                                        short(q),
                                        unit = if joint.kind.is_rotational() {
                                            "rad"
                                        } else {
                                            "m"
                                        },
                                    ),
                                ));
                            }
                            record_excursion(&mut self.limit_excursions, nj, j, t, beyond);
                        }
                        let step = q_next - self.curr.q[j];
                        v[k] = step / dt;
                        if self.kin_acc.len() <= k {
                            self.kin_acc.resize(k + 1, 0.0);
                        }
                        self.kin_acc[k] = qdd;
                        if self.disp.len() <= k {
                            self.disp.resize(k + 1, 0.0);
                        }
                        self.disp[k] = step;
                    }
                    (Drive::Effort { .. }, Some(k)) => {
                        self.qd[j] = v[k];
                    }
                    _ => {
                        self.qd[j] = 0.0;
                        self.qdd[j] = 0.0;
                    }
                }
            }
        }
        self.result.motors.clear();
        self.result.motors.resize(nj, None);
        self.result.friction.clear();
        self.result.friction.resize(nj, 0.0);
        self.effort_torque.clear();
        self.effort_torque.resize(nj, 0.0);
        for (j, d) in self.scenario.drives.iter().enumerate() {
            if let Drive::Effort { effort, .. } = d {
                let mut tau = effort.value(t)?;
                // With an actuator, the effort is the motor's torque, through the gearbox on the
                // side the power flows through (from q̇ and the last step's q̈).
                if let Some(a) = &self.scenario.actuators[j] {
                    let side = a.side(a.input_torque(tau, self.qd[j], self.qdd[j]), self.qd[j]);
                    self.drive[j] = (tau, side);
                    tau = a.joint_torque(tau, side);
                }
                self.effort_torque[j] = tau;
                let joint = &self.model.joints[j];
                let pose = &self.curr.poses[joint.child];
                let axis = pose.rotation * joint.axis;
                let (c, p) = (joint.child, joint.parent);
                if joint.kind.is_rotational() {
                    let m = to_rapier_vec(&(axis * tau));
                    self.bodies[self.body[c]].add_torque(m, false);
                    self.bodies[self.body[p]].add_torque(-m, false);
                } else {
                    // Equal and opposite forces at one point: a pure generalized force.
                    let f = axis * tau;
                    let at = pose.translation.vector;
                    for (link, sign) in [(c, 1.0), (p, -1.0)] {
                        let com = self.curr.poses[link]
                            * nalgebra::Point3::from(self.model.links[link].com);
                        let rb = &mut self.bodies[self.body[link]];
                        rb.add_force(to_rapier_vec(&(f * sign)), false);
                        rb.add_torque(to_rapier_vec(&(at - com.coords).cross(&(f * sign))), false);
                    }
                }
            }
        }
        self.resolve_loads(t)?;
        // rapier only needs the loads where it computes dynamics.
        for l in self.applied.iter().filter(|_| use_pipeline) {
            let com =
                self.curr.poses[l.link] * nalgebra::Point3::from(self.model.links[l.link].com);
            let rb = &mut self.bodies[self.body[l.link]];
            rb.add_force(to_rapier_vec(&l.force), false);
            rb.add_torque(
                to_rapier_vec(&((l.point - com.coords).cross(&l.force) + l.torque)),
                false,
            );
        }
        if !use_pipeline {
            let mb = self
                .multibody_joints
                .get_multibody_mut(self.multibody)
                .expect("multibody");
            self.disp.resize(mb.ndofs(), 0.0);
            mb.apply_displacements(&self.disp);
            // Poses only: this path reads nothing else (vendored rapier's patch 3).
            mb.forward_kinematics_poses(&self.bodies, false);
        } else {
            {
                // The prescribed joints' accelerations, which rapier's patched multibody puts
                // into the free dofs' bias (the −M_fk·q̈_k of a moving base).
                let mb = self
                    .multibody_joints
                    .get_multibody_mut(self.multibody)
                    .expect("multibody");
                self.kin_acc.resize(mb.ndofs(), 0.0);
                let mut a = mb.kinematic_accelerations_mut();
                for (k, x) in self.kin_acc.iter().enumerate() {
                    a[k] = if self.hybrid { *x } else { 0.0 };
                }
                // A free joint's actuator on this step's side: its reflected inertia, viscous
                // and Coulomb friction (rapier rebuilds the mass matrix every step).
                for (i, &(j, k)) in self.actuated_free.iter().enumerate() {
                    let act = self.scenario.actuators[j].as_ref().expect("an actuator");
                    let side = self.drive[j].1;
                    mb.armature_mut()[k] = act.armature(side);
                    mb.damping_mut()[k] = act.joint_damping + act.joint_viscous(side);
                    self.friction.set_bound(i, act.joint_coulomb(side));
                }
                self.stops.v_prev.clear();
                self.stops.v_prev.extend(mb.generalized_velocity().iter());
            }
            self.pipeline.step(
                self.gravity,
                &self.params,
                &mut self.islands,
                &mut self.broad_phase,
                &mut self.narrow_phase,
                &mut self.bodies,
                &mut self.colliders,
                &mut self.impulse_joints,
                &mut self.multibody_joints,
                &mut self.soft_bodies,
                &mut self.ccd,
                &(),
                &(),
            );
            let mb = self
                .multibody_joints
                .get_multibody_mut(self.multibody)
                .expect("multibody");
            self.friction
                .apply(mb, &self.bodies, dt, &mut self.result.friction)
                .map_err(|message| Error::Diverged {
                    step: n,
                    time: t,
                    message,
                })?;
            self.stops
                .enforce(mb, &self.bodies, dt, &mut self.stop_force)
                .map_err(|message| Error::Diverged {
                    step: n,
                    time: t,
                    message,
                })?;
            // The snapshot reads the multibody's links; the rigid bodies follow them at the
            // start of the next step (the pipeline's own forward kinematics), which is all the
            // friction's correction needs.
            if self.stops.moved {
                mb.update_rigid_bodies(&mut self.bodies, true);
            }
        }
        // Effort joints: rapier's own increment over the step, (v_{n+1} - v_n) / dt ...
        {
            let mb = self
                .multibody_joints
                .get_multibody(self.multibody)
                .expect("multibody");
            let v = mb.generalized_velocity();
            for (j, d) in self.scenario.drives.iter().enumerate() {
                if let (Drive::Effort { .. }, Some(k)) = (d, self.dof[j]) {
                    // An impact's velocity jump is not an acceleration: it is reported as
                    // impulses (below), and the wrenches keep the smooth motion.
                    let jump = self.stops.dv_impact.get(k).copied().unwrap_or(0.0);
                    self.qdd[j] = (v[k] - jump - self.qd[j]) / dt;
                }
            }
        }
        // ... replaced by the accelerations of the state at t_n (`explicit.rs`).
        // With loops that move freely, the constrained dynamics of the state (`closure::free`).
        if let Some(loops) = self.loops.as_mut().filter(|l| l.free) {
            loops
                .free_accelerations(
                    &self.model,
                    &self.curr.poses,
                    &self.qd,
                    &mut self.qdd,
                    &self.scenario.gravity,
                    &self.applied,
                    &self.effort_torque,
                    t,
                )
                .map_err(|e| at_step(e, n))?;
        } else if use_pipeline {
            let torque = std::mem::take(&mut self.effort_torque);
            self.explicit_accelerations(&torque);
            self.effort_torque = torque;
        }
        // Results at t_n.
        let r = &mut self.result;
        r.step = n;
        r.time = t;
        r.closure_residual = self.loops.as_ref().map_or(0.0, |l| l.residual_now);
        r.closures.clear();
        r.joints.clear();
        for j in 0..nj {
            r.joints.push(JointState {
                position: self.curr.q[j],
                velocity: self.qd[j],
                acceleration: self.qdd[j],
            });
        }
        r.link_poses.clone_from(&self.curr.poses);
        r.loads.clone_from(&self.applied);
        r.laws.clone_from(&self.laws);
        if self.extract {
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
            // The closures' wrenches, and what their loads add to every joint's.
            if let Some(loops) = self.loops.as_mut() {
                let loads = &mut self.closure_loads;
                loads.clear();
                if loops.free {
                    loops.free_loads(&self.curr.poses, loads, &mut self.result.closures);
                } else {
                    loops.solve_loads(
                        &self.model,
                        &self.result.wrenches,
                        &self.qd,
                        t,
                        loads,
                        &mut self.result.closures,
                    )?;
                }
                wrench::superpose(
                    &self.model,
                    &self.curr.poses,
                    loads,
                    &mut self.result.wrenches,
                );
            }
            // The stop's part of the axial component is its own, not the motor's.
            for (w, s) in self.result.wrenches.iter_mut().zip(&self.stop_force) {
                w.actuation -= s;
                w.limit = *s;
            }
            // A prescribed joint's motor supplies its effort.
            for (j, a) in self.scenario.actuators.iter().enumerate() {
                if let (Some(a), Drive::Prescribed(_)) = (a, &self.scenario.drives[j]) {
                    let (w, s) = (&self.result.wrenches[j], &self.result.joints[j]);
                    self.result.motors[j] = Some(a.motor(w.actuation, s.velocity, s.acceleration));
                }
            }
        }
        // A free joint's motor: its torque as given, the gearbox's output as on a prescribed
        // joint (the effort plus the joint's friction and damping), or without the wrenches the
        // gearbox's own N s τ_in.
        for &(j, _) in &self.actuated_free {
            let act = self.scenario.actuators[j].as_ref().expect("an actuator");
            let (torque, side) = self.drive[j];
            let st = &self.result.joints[j];
            let output = if self.extract {
                act.output(self.result.wrenches[j].actuation, st.velocity)
            } else {
                act.ratio * side * act.input_torque(torque, st.velocity, st.acceleration)
            };
            self.result.motors[j] = Some(act.driven(torque, st.velocity, output));
        }
        // An impact at a stop: the impulses every joint passed (the Newton–Euler pass on the
        // velocity jump alone: no velocity products, gravity or loads act in an instant).
        self.result.impulses.clear();
        if self.stops.impact {
            let mut jump = vec![0.0; nj];
            for (j, d) in self.dof.iter().enumerate() {
                if let Some(k) = d {
                    jump[j] = self.stops.dv_impact[*k];
                }
            }
            let zero = vec![0.0; nj];
            let mut motions = Vec::new();
            wrench::link_motions(&self.model, &self.curr.poses, &zero, &jump, &mut motions);
            wrench::reactions(
                &self.model,
                &self.curr.poses,
                &motions,
                &Vector3::zeros(),
                &[],
                &mut self.result.impulses,
            );
            for (w, s) in self
                .result
                .impulses
                .iter_mut()
                .zip(&self.stops.impact_impulse)
            {
                w.actuation -= s;
                w.limit = *s;
            }
        }
        let finite = self.result.joints.iter().all(|s| {
            s.position.is_finite() && s.velocity.is_finite() && s.acceleration.is_finite()
        }) && self.result.wrenches.iter().all(|w| {
            w.force_world.iter().all(|v| v.is_finite())
                && w.torque_world.iter().all(|v| v.is_finite())
        });
        // The state at t_{n+1}.
        let mut curr = std::mem::take(&mut self.curr);
        self.read_snapshot_into(&mut curr);
        self.curr = curr;
        if n < self.last && self.curr.q.iter().all(|v| v.is_finite()) {
            self.project_loops(t_next).map_err(|e| at_step(e, n + 1))?;
        }
        let next_finite = self.curr.q.iter().all(|v| v.is_finite())
            && self.curr.poses.iter().all(|p| {
                p.translation.vector.iter().all(|v| v.is_finite())
                    && p.rotation.coords.iter().all(|v| v.is_finite())
            });
        if !finite || !next_finite {
            return Err(Error::Diverged {
                step: if finite { n + 1 } else { n },
                time: if finite { t_next } else { t },
                message: "a joint state, link pose or reaction became non-finite".into(),
            });
        }
        self.n += 1;
        Ok(&self.result)
    }

    /// Runs the whole scenario, calling `f` with the results at every instant t = 0 .. duration.
    pub fn run(&mut self, mut f: impl FnMut(&StepResult) -> Result<()>) -> Result<()> {
        let steps = self.scenario.num_steps();
        while self.n <= steps {
            let r = self.advance()?;
            f(r)?;
        }
        Ok(())
    }
}
/// How far `q` lies outside the joint's `<limit>` range, when it does (beyond rounding).
fn limit_excess(joint: &crate::model::Joint, q: f64) -> Option<f64> {
    let l = joint.limit?;
    let beyond = (l.lower - q).max(q - l.upper);
    (beyond > 1e-12 * (1.0 + l.upper.abs().max(l.lower.abs()))).then_some(beyond)
}

/// Notes that joint `j` (of `nj`) is `beyond` outside its limits at `t`: the first time and the
/// largest excursion are kept.
fn record_excursion(
    excursions: &mut Vec<Option<(f64, f64)>>,
    nj: usize,
    j: usize,
    t: f64,
    beyond: f64,
) {
    excursions.resize(nj, None);
    let e = excursions[j].get_or_insert((t, beyond));
    e.1 = e.1.max(beyond);
}

/// A divergence error of the loops' solve, placed at its step.
fn at_step(e: Error, n: usize) -> Error {
    match e {
        Error::Diverged { time, message, .. } => Error::Diverged {
            step: n,
            time,
            message,
        },
        other => other,
    }
}
