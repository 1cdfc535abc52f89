//! The reference of a closed-chain run: the closures' wrenches and every joint's, by a path of
//! its own.
//!
//! The motion is the run's: the drivers' laws (evaluated by the independent path), and the
//! passive loop joints' motion as the simulation's loop solve gave it (its kinematics are
//! checked apart: by the closures' residual the run reports, and by the tests' closed forms).
//! What is checked here is the statics and dynamics on that motion, with nothing shared with
//! the simulation's solve (`crate::dynamics::closure`): no constraint Jacobian is formed.
//! The generalized force of a unit closure wrench on the loop's passive joints is read off
//! this layer's own recursive Newton–Euler pass ([`Rnea`]) with the wrench applied to the
//! closure's two links, at rest and without gravity; the closure wrenches λ that leave each
//! passive joint carrying only its damping and effort are the (minimum-norm) solution of that
//! linear system; and a last pass with them gives every joint's wrench.

use crate::drive::closure::{Closure, ClosureKind};
use crate::drive::scenario::{Drive, Scenario};
use crate::dynamics::wrench::{AppliedLoad, JointWrench};
use crate::error::{Error, Result};
use crate::model::{JointKind, Model};
use crate::reference::rnea::Rnea;
use nalgebra::{DMatrix, DVector, Isometry3, Vector3};

/// One closure's constraint directions at some poses, in world axes: the forces' and the
/// moments'. Written from the closure's definition, apart from the simulation's rows.
fn directions(c: &Closure, poses: &[Isometry3<f64>]) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
    let xa = poses[c.parent] * c.frame_in_parent;
    let xb = poses[c.child] * c.frame_in_child;
    let ra = xa.rotation;
    let axis = ra * c.axis;
    // Any two unit vectors normal to the axis span the same constraint space.
    let n1 = {
        let t = if axis.z.abs() < 0.9 {
            Vector3::z()
        } else {
            Vector3::x()
        };
        t.cross(&axis).normalize()
    };
    let n2 = axis.cross(&n1);
    let world = [Vector3::x(), Vector3::y(), Vector3::z()];
    match c.kind {
        ClosureKind::Revolute => (world.to_vec(), vec![n1, n2]),
        ClosureKind::Prismatic => (vec![n1, n2], world.to_vec()),
        ClosureKind::Spherical => (world.to_vec(), vec![]),
        ClosureKind::Universal => (world.to_vec(), vec![axis.cross(&(xb.rotation * c.axis2))]),
        ClosureKind::Fixed => (world.to_vec(), world.to_vec()),
    }
}

/// The closed-chain reference's constants and workspace.
pub(crate) struct ClosedReference {
    closures: Vec<Closure>,
    /// The loops' passive joints.
    passive: Vec<usize>,
    damping: Vec<f64>,
    pub(crate) closure_wrenches: Vec<JointWrench>,
    tmp: Vec<JointWrench>,
}

impl ClosedReference {
    pub(crate) fn new(model: &Model, scenario: &Scenario) -> Option<ClosedReference> {
        if scenario.closures.is_empty() {
            return None;
        }
        // A joint is on a loop when it moves one of a closure's links and not the other.
        let moves = |j: usize, link: usize| {
            let mut l = link;
            while l != 0 {
                if l == j + 1 {
                    return true;
                }
                l = model.joints[l - 1].parent;
            }
            false
        };
        let passive = (0..model.joints.len())
            .filter(|&j| {
                // Passive, or a <mimic> follower the loop holds too (the closure then carries
                // the load, as in the simulation: the mimic stands for no part).
                model.joints[j].kind != JointKind::Fixed
                    && (matches!(scenario.drives[j], Drive::Effort { .. })
                        || model.joints[j].mimic.is_some())
                    && scenario
                        .closures
                        .iter()
                        .any(|c| moves(j, c.parent) != moves(j, c.child))
            })
            .collect();
        Some(ClosedReference {
            closures: scenario.closures.clone(),
            passive,
            damping: model.joints.iter().map(|j| j.damping).collect(),
            closure_wrenches: Vec::new(),
            tmp: vec![JointWrench::default(); model.joints.len()],
        })
    }

    /// Unit closure wrenches (one per constraint component) as loads on both links.
    fn unit_loads(&self, poses: &[Isometry3<f64>]) -> Vec<(usize, Vec<AppliedLoad>)> {
        let mut out = Vec::new();
        for (ci, c) in self.closures.iter().enumerate() {
            let p = (poses[c.child] * c.frame_in_child).translation.vector;
            let (forces, moments) = directions(c, poses);
            let pair = |f: Vector3<f64>, m: Vector3<f64>| {
                vec![
                    AppliedLoad {
                        link: c.child,
                        point: p,
                        force: f,
                        torque: m,
                    },
                    AppliedLoad {
                        link: c.parent,
                        point: p,
                        force: -f,
                        torque: -m,
                    },
                ]
            };
            for f in forces {
                out.push((ci, pair(f, Vector3::zeros())));
            }
            for m in moments {
                out.push((ci, pair(Vector3::zeros(), m)));
            }
        }
        out
    }

    /// Every joint's wrench into `out` at the state (q, q̇, q̈) with the applied `loads`, the
    /// closures' wrenches solved for; efforts of the passive joints in `effort`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn solve(
        &mut self,
        model: &Model,
        rnea: &mut Rnea,
        (q, qd, qdd): (&[f64], &[f64], &[f64]),
        gravity: &Vector3<f64>,
        loads: &[AppliedLoad],
        effort: &[f64],
        out: &mut [JointWrench],
    ) -> Result<()> {
        let nj = model.joints.len();
        let zeros = vec![0.0; nj];
        rnea.motion(model, q, &zeros, &zeros, &Vector3::zeros());
        let poses = rnea.link_poses().to_vec();
        let units = self.unit_loads(&poses);
        // a[k][i]: the generalized force of unit wrench i on passive joint k (at rest, no
        // gravity, the Newton–Euler axial load is minus it).
        let mut a = DMatrix::zeros(self.passive.len(), units.len());
        for (i, (_, l)) in units.iter().enumerate() {
            rnea.motion(model, q, &zeros, &zeros, &Vector3::zeros());
            rnea.forces(l, &mut self.tmp);
            for (k, &j) in self.passive.iter().enumerate() {
                a[(k, i)] = -self.tmp[j].actuation;
            }
        }
        rnea.motion(model, q, qd, qdd, gravity);
        rnea.forces(loads, &mut self.tmp);
        let b = DVector::from_iterator(
            self.passive.len(),
            self.passive
                .iter()
                .map(|&j| self.tmp[j].actuation - (effort[j] - self.damping[j] * qd[j])),
        );
        let lambda = if a.nrows() == 0 || a.ncols() == 0 {
            DVector::zeros(units.len())
        } else {
            a.svd(true, true)
                .solve(&b, 1e-12)
                .map_err(|e| Error::scenario("closures (reference)", e))?
        };
        let mut all = loads.to_vec();
        self.closure_wrenches.clear();
        self.closure_wrenches
            .resize(self.closures.len(), JointWrench::default());
        for (i, (ci, l)) in units.iter().enumerate() {
            let w = &mut self.closure_wrenches[*ci];
            w.force_world += l[0].force * lambda[i];
            w.torque_world += l[0].torque * lambda[i];
        }
        for (c, w) in self.closures.iter().zip(self.closure_wrenches.iter_mut()) {
            let xb = poses[c.child] * c.frame_in_child;
            let p = xb.translation.vector;
            all.push(AppliedLoad {
                link: c.child,
                point: p,
                force: w.force_world,
                torque: w.torque_world,
            });
            all.push(AppliedLoad {
                link: c.parent,
                point: p,
                force: -w.force_world,
                torque: -w.torque_world,
            });
            w.force = xb.rotation.inverse() * w.force_world;
            w.torque = xb.rotation.inverse() * w.torque_world;
        }
        rnea.motion(model, q, qd, qdd, gravity);
        rnea.forces(&all, out);
        Ok(())
    }
}
