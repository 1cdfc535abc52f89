//! Every link's motion in 3-D from joint states (the tests' own recursion over the tree, apart
//! from the program's), and the robot's energies and their rates: for the power balances of the
//! closed-chain tests.

use kinetostat::model::{JointKind, Model};
use nalgebra::{Isometry3, Vector3};

/// One link's motion in world axes: its frame's pose, angular velocity and acceleration, and
/// its frame origin's velocity and acceleration.
#[derive(Clone, Copy, Debug)]
pub struct LinkMotion3 {
    pub pose: Isometry3<f64>,
    pub w: Vector3<f64>,
    pub dw: Vector3<f64>,
    pub v: Vector3<f64>,
    pub a: Vector3<f64>,
}

/// Every link's motion from the joint positions, velocities and accelerations (one per joint;
/// fixed joints' ignored). The poses are the model's forward kinematics; the twists are this
/// file's own recursion over the tree, root to leaves: with r the vector from the parent's origin
/// to the child's and k the joint axis in world axes,
/// `ω_c = ω_p + k q̇`, `α_c = α_p + k q̈ + ω_p × k q̇` (revolute), `v_c = v_p + ω_p × r (+ k q̇)`,
/// `a_c = a_p + α_p × r + ω_p × (ω_p × r) (+ k q̈ + 2 ω_p × k q̇)` (the terms in brackets for a
/// prismatic joint).
pub fn link_motions(model: &Model, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<LinkMotion3> {
    let poses = model.forward_kinematics(q);
    let mut m = vec![
        LinkMotion3 {
            pose: Isometry3::identity(),
            w: Vector3::zeros(),
            dw: Vector3::zeros(),
            v: Vector3::zeros(),
            a: Vector3::zeros(),
        };
        model.links.len()
    ];
    for (j, joint) in model.joints.iter().enumerate() {
        let p = m[joint.parent];
        let pose = poses[joint.child];
        let r = pose.translation.vector - poses[joint.parent].translation.vector;
        let k = pose.rotation * joint.axis;
        let mut c = LinkMotion3 {
            pose,
            w: p.w,
            dw: p.dw,
            v: p.v + p.w.cross(&r),
            a: p.a + p.dw.cross(&r) + p.w.cross(&p.w.cross(&r)),
        };
        match joint.kind {
            JointKind::Revolute | JointKind::Continuous => {
                c.w += k * qd[j];
                c.dw += k * qdd[j] + p.w.cross(&k) * qd[j];
            }
            JointKind::Prismatic => {
                c.v += k * qd[j];
                c.a += k * qdd[j] + p.w.cross(&k) * (2.0 * qd[j]);
            }
            JointKind::Fixed => {}
        }
        m[joint.child] = c;
    }
    m
}

/// (dT/dt, dV/dt) of the whole robot: `Σ m v_c · a_c + ω · (I_w α + ω × I_w ω)` and
/// `−Σ m g · v_c`, with `I_w = R I Rᵀ` and the CoM's velocity and acceleration from the frame
/// origin's by the rigid-body transport.
pub fn energy_rates(model: &Model, motions: &[LinkMotion3], g: &Vector3<f64>) -> (f64, f64) {
    let (mut dt, mut dv) = (0.0, 0.0);
    for (link, lm) in model.links.iter().zip(motions) {
        let rot = lm.pose.rotation.to_rotation_matrix();
        let d = rot * link.com;
        let vc = lm.v + lm.w.cross(&d);
        let ac = lm.a + lm.dw.cross(&d) + lm.w.cross(&lm.w.cross(&d));
        let iw = rot.matrix() * link.inertia * rot.matrix().transpose();
        dt += link.mass * vc.dot(&ac) + lm.w.dot(&(iw * lm.dw + lm.w.cross(&(iw * lm.w))));
        dv -= link.mass * g.dot(&vc);
    }
    (dt, dv)
}

/// (T, V): kinetic and potential energy, for the finite-difference self-check of
/// [`energy_rates`].
pub fn energies(model: &Model, motions: &[LinkMotion3], g: &Vector3<f64>) -> (f64, f64) {
    let (mut t, mut v) = (0.0, 0.0);
    for (link, lm) in model.links.iter().zip(motions) {
        let rot = lm.pose.rotation.to_rotation_matrix();
        let d = rot * link.com;
        let vc = lm.v + lm.w.cross(&d);
        let iw = rot.matrix() * link.inertia * rot.matrix().transpose();
        t += 0.5 * link.mass * vc.norm_squared() + 0.5 * lm.w.dot(&(iw * lm.w));
        v -= link.mass * g.dot(&(lm.pose.translation.vector + d));
    }
    (t, v)
}
