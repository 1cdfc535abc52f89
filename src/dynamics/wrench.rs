//! Joint reaction wrenches from the simulated motion: a free-body Newton–Euler pass.
//!
//! # The wrench convention (used everywhere in kinetostat)
//!
//! For every joint *J* with parent link *P* and child link *C*, the reaction wrench is
//! **the force and moment that P exerts on C through J, with the moment taken about the origin
//! `Jo` of the joint frame, expressed in the joint frame's axes** (the URDF joint frame, which is
//! the child link frame). In Drake's monogram notation it is `F_C_Jo_J`; it is Pinocchio's
//! `data.f[i]` after `rnea`, and Drake's `get_reaction_forces_output_port()`.
//! It is also given in world axes (`force_world`, `torque_world`: same moment point `Jo`).
//!
//! ```text
//!            parent P                     child C
//!        ┌────────────┐   joint J    ┌────────────────┐
//!        │            │──────●──────▶│   ● C's CoM     │
//!        └────────────┘      Jo      └────────────────┘
//!                     F_C_Jo_J = (f, τ): what P does to C, about Jo, in J's axes
//!   joint axis a (unit, in J's axes):
//!     revolute   actuation = τ · a   (the motor torque)
//!     prismatic  actuation = f · a   (the motor force)
//!     constraint part = the wrench minus its actuation component along a
//! ```
//!
//! # How it is computed
//!
//! The inputs are the simulated state at one instant: every link frame's world pose (from
//! rapier's forward kinematics of its integrated joint coordinates), every joint's velocity and
//! acceleration, gravity and the applied loads. A forward recursion over the tree gives each
//! link's angular velocity and acceleration and its centre of mass's acceleration (MuJoCo's
//! `cvel`/`cacc`); a backward Newton–Euler pass, from the leaves to the root, gives what each
//! parent must exert on its child. Nothing here knows the analytic solution.

use crate::model::{JointKind, Model};
use nalgebra::{Isometry3, Matrix3, Vector3};

/// One joint's reaction wrench at one instant (see the module docs for the convention).
#[derive(Clone, Copy, Debug, Default)]
pub struct JointWrench {
    /// Force on the child, in the joint frame's axes (N).
    pub force: Vector3<f64>,
    /// Moment on the child about the joint origin, in the joint frame's axes (N·m).
    pub torque: Vector3<f64>,
    /// The force in world axes (N).
    pub force_world: Vector3<f64>,
    /// The moment about the joint origin in world axes (N·m).
    pub torque_world: Vector3<f64>,
    /// The actuation: the component along the joint's motion axis (torque for a rotational
    /// joint, force for a prismatic joint; zero for a fixed joint), less the joint stop's part.
    pub actuation: f64,
    /// The joint stop's part of the component along the axis (N·m or N): what the stop at a
    /// `<limit>` of a free joint exerts while the joint rests against it (an impact is an
    /// impulse, reported apart: [`crate::dynamics::sim::StepResult::impulses`]). Zero away from the stops
    /// and for prescribed joints. The whole axial component is `actuation + limit`.
    pub limit: f64,
}

impl JointWrench {
    /// Every component NaN: where a wrench is not known (a reference lost part-way).
    pub fn nan() -> JointWrench {
        let v = Vector3::repeat(f64::NAN);
        JointWrench {
            force: v,
            torque: v,
            force_world: v,
            torque_world: v,
            actuation: f64::NAN,
            limit: f64::NAN,
        }
    }

    /// The constraint part: the wrench with its actuation component removed, in the joint
    /// frame's axes (force, torque).
    pub fn constraint(&self, kind: JointKind, axis: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        match kind {
            JointKind::Fixed => (self.force, self.torque),
            JointKind::Revolute | JointKind::Continuous => {
                (self.force, self.torque - axis * self.actuation)
            }
            JointKind::Prismatic => (self.force - axis * self.actuation, self.torque),
        }
    }
}

/// The motion of one link at one instant, in world axes.
#[derive(Clone, Copy, Debug, Default)]
pub struct LinkMotion {
    /// Centre of mass position (m).
    pub com: Vector3<f64>,
    /// Centre of mass acceleration (m/s²).
    pub com_acc: Vector3<f64>,
    /// Angular velocity (rad/s).
    pub angvel: Vector3<f64>,
    /// Angular acceleration (rad/s²).
    pub angacc: Vector3<f64>,
    /// Acceleration of the link frame's origin (m/s²).
    pub origin_acc: Vector3<f64>,
}

/// An external load on a link at one instant, resolved in world axes.
#[derive(Clone, Copy, Debug)]
pub struct AppliedLoad {
    /// Index of the link the load acts on, in model order.
    pub link: usize,
    /// Point of application in world coordinates (m).
    pub point: Vector3<f64>,
    /// Force in world axes (N).
    pub force: Vector3<f64>,
    /// Pure torque in world axes (N·m).
    pub torque: Vector3<f64>,
}

/// Link motions at one instant by the forward recursion over the tree (as MuJoCo computes
/// `cvel`/`cacc` from `qvel`/`qacc`): from each link frame's simulated world pose and each
/// joint's velocity `qd[j]` and acceleration `qdd[j]`. The root is at rest.
pub fn link_motions(
    model: &Model,
    poses: &[Isometry3<f64>],
    qd: &[f64],
    qdd: &[f64],
    out: &mut Vec<LinkMotion>,
) {
    link_motions_at_origins(model, poses, qd, qdd, out);
    centres_of_mass(model, poses, out);
}

/// Each link's centre of mass and its acceleration, from the link's motion at its origin.
pub fn centres_of_mass(model: &Model, poses: &[Isometry3<f64>], out: &mut [LinkMotion]) {
    for (i, link) in model.links.iter().enumerate() {
        let rc = poses[i].rotation * link.com;
        let m = &mut out[i];
        m.com = poses[i].translation.vector + rc;
        m.com_acc = m.origin_acc + m.angacc.cross(&rc) + m.angvel.cross(&m.angvel.cross(&rc));
    }
}

/// The links' motions at their origins after the joints' accelerations change by `delta`
/// (one entry per joint, most of them zero), the velocities unchanged: the accelerations are
/// linear in q̈, and each joint adds its axis's acceleration field to the links it carries
/// (`work`: one entry per link).
pub fn add_accelerations(
    model: &Model,
    poses: &[Isometry3<f64>],
    delta: impl Fn(usize) -> f64,
    work: &mut Vec<(Vector3<f64>, Vector3<f64>)>,
    out: &mut [LinkMotion],
) {
    work.clear();
    work.resize(model.links.len(), (Vector3::zeros(), Vector3::zeros()));
    for (j, joint) in model.joints.iter().enumerate() {
        let (p, c) = (joint.parent, joint.child);
        let (dal, da) = work[p];
        let dq = delta(j);
        if dq == 0.0 && dal == Vector3::zeros() && da == Vector3::zeros() {
            continue;
        }
        let r = poses[c].translation.vector - poses[p].translation.vector;
        let axis = poses[c].rotation * joint.axis;
        let mut al = dal;
        let mut a = da + dal.cross(&r);
        match joint.kind {
            JointKind::Fixed => {}
            JointKind::Revolute | JointKind::Continuous => al += axis * dq,
            JointKind::Prismatic => a += axis * dq,
        }
        work[c] = (al, a);
        out[c].angacc += al;
        out[c].origin_acc += a;
    }
}

/// [`link_motions`] without the centres of mass: each link's angular velocity, angular
/// acceleration and its frame origin's acceleration (`com`, `com_acc` left at zero).
pub fn link_motions_at_origins(
    model: &Model,
    poses: &[Isometry3<f64>],
    qd: &[f64],
    qdd: &[f64],
    out: &mut Vec<LinkMotion>,
) {
    out.clear();
    out.resize(model.links.len(), LinkMotion::default());
    for (j, joint) in model.joints.iter().enumerate() {
        let (p, c) = (joint.parent, joint.child);
        let (wp, alp) = (out[p].angvel, out[p].angacc);
        let r = poses[c].translation.vector - poses[p].translation.vector;
        let axis = poses[c].rotation * joint.axis;
        let mut w = wp;
        let mut al = alp;
        let mut a = out[p].origin_acc + alp.cross(&r) + wp.cross(&wp.cross(&r));
        match joint.kind {
            JointKind::Fixed => {}
            JointKind::Revolute | JointKind::Continuous => {
                w += axis * qd[j];
                // The axis turns with the parent: d(axis)/dt = wp x axis.
                al += axis * qdd[j] + wp.cross(&axis) * qd[j];
            }
            JointKind::Prismatic => {
                a += axis * qdd[j] + 2.0 * wp.cross(&axis) * qd[j];
            }
        }
        out[c].origin_acc = a;
        out[c].angvel = w;
        out[c].angacc = al;
    }
}

/// The Newton–Euler backward pass: every joint's reaction wrench from the links' motions,
/// their poses, gravity and the applied loads.
///
/// `out[j]` is the wrench of `model.joints[j]`.
pub fn reactions(
    model: &Model,
    poses: &[Isometry3<f64>],
    motions: &[LinkMotion],
    gravity: &Vector3<f64>,
    loads: &[AppliedLoad],
    out: &mut Vec<JointWrench>,
) {
    let n = model.joints.len();
    out.clear();
    out.resize(n, JointWrench::default());
    // Children come after parents, so a reverse sweep sees every child's wrench first.
    for j in (0..n).rev() {
        let joint = &model.joints[j];
        let c = joint.child;
        let link = &model.links[c];
        let m = &motions[c];
        let pose = &poses[c];
        let p = pose.translation.vector; // joint origin Jo
        let r = pose.rotation.to_rotation_matrix();
        let inertia: Matrix3<f64> = r.matrix() * link.inertia * r.matrix().transpose();
        // Newton and Euler for the child body: what the parent must supply.
        let inertial_force = link.mass * (m.com_acc - gravity);
        let mut f = inertial_force;
        let mut tau = inertia * m.angacc
            + m.angvel.cross(&(inertia * m.angvel))
            + (m.com - p).cross(&inertial_force);
        for l in loads.iter().filter(|l| l.link == c) {
            f -= l.force;
            tau -= (l.point - p).cross(&l.force) + l.torque;
        }
        for &k in &link.child_joints {
            let wk = out[k];
            let pk = poses[model.joints[k].child].translation.vector;
            f += wk.force_world;
            tau += wk.torque_world + (pk - p).cross(&wk.force_world);
        }
        let rt = r.transpose();
        let force = rt * f;
        let torque = rt * tau;
        let actuation = axial(joint, &force, &torque);
        out[j] = JointWrench {
            force,
            torque,
            force_world: f,
            torque_world: tau,
            actuation,
            limit: 0.0,
        };
    }
}

/// A wrench's component along its joint's axis (joint-frame force and torque): the torque's
/// for a revolute joint, the force's for a prismatic one.
fn axial(joint: &crate::model::Joint, force: &Vector3<f64>, torque: &Vector3<f64>) -> f64 {
    match joint.kind {
        JointKind::Fixed => 0.0,
        JointKind::Revolute | JointKind::Continuous => torque.dot(&joint.axis),
        JointKind::Prismatic => force.dot(&joint.axis),
    }
}

/// Adds what the loads `loads` alone put on the tree's joints to `out` (every joint's wrench
/// under the other loads, from [`reactions`]). The backward pass is linear in the loads, so a
/// load on link L at P changes exactly the joints between the root and L, each by the load
/// moved to that joint's origin: the same numbers as [`reactions`] with the loads included,
/// without passing through the links' inertia again.
pub fn superpose(
    model: &Model,
    poses: &[Isometry3<f64>],
    loads: &[AppliedLoad],
    out: &mut [JointWrench],
) {
    for l in loads {
        let mut link = l.link;
        while let Some(j) = model.links[link].parent_joint {
            let joint = &model.joints[j];
            let pose = &poses[joint.child];
            let w = &mut out[j];
            w.force_world -= l.force;
            w.torque_world -= (l.point - pose.translation.vector).cross(&l.force) + l.torque;
            let rt = pose.rotation.inverse();
            w.force = rt * w.force_world;
            w.torque = rt * w.torque_world;
            w.actuation = axial(joint, &w.force, &w.torque);
            link = joint.parent;
        }
    }
}

/// The wrench convention in words (the same text as the crate docs).
pub const CONVENTION: &str = "wrench = force and moment that the parent link exerts on the child link through the joint, moment about the joint frame's origin (the child link frame's origin), in the joint frame's axes (force, torque) and in world axes (force_world, torque_world); actuation = its component along the joint axis (torque for revolute, force for prismatic); SI units";
