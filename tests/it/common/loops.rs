//! The closures' gap at reported joint positions, by the model's forward kinematics (not the
//! run's own residual): the tests' check that the reported motion closes its loops.

use kinetostat::drive::closure::Closure;
use kinetostat::model::Model;
use nalgebra::Point3;

/// The largest distance between the origins of each closure's two frames, the parent link's and
/// the child link's, at the joint positions `q` (m). A closed loop has 0 to rounding.
pub fn loop_gap(model: &Model, closures: &[Closure], q: &[f64]) -> f64 {
    let poses = model.forward_kinematics(q);
    closures
        .iter()
        .map(|c| {
            let a = poses[c.parent] * (c.frame_in_parent * Point3::origin());
            let b = poses[c.child] * (c.frame_in_child * Point3::origin());
            (a - b).norm()
        })
        .fold(0.0, f64::max)
}
