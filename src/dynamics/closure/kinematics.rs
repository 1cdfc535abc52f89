//! The closures' constraint equations on the tree: their residual φ(q), their velocity rows
//! G(q) (G q̇ = 0) and the rest of their time derivative, γ (G q̈ + γ = 0).
//!
//! Each closure has two frames: `X_A` on the parent link A and `X_B` on the child link B (world
//! poses `pose[A]·frame_in_parent`, `pose[B]·frame_in_child`), and P, the origin of `X_B`.
//! Its constraint rows, each a direction fixed in A (or, for the universal's moment, made of
//! both axes), in world axes:
//!
//! | row | residual φ | velocity row ψ = G q̇ |
//! | --- | --- | --- |
//! | force along d (fixed in A) | d · (P_B − P_A) | d · (v_B(P) − v_A(P)) |
//! | moment about e ⊥ axis (revolute) | e · (a_A × a_B) | e · (ω_B − ω_A) |
//! | moment about e (prismatic, fixed) | e · log(R_Aᵀ R_B) | e · (ω_B − ω_A) |
//! | moment about e = b_B × a_A (universal) | a_A · b_B | e · (ω_B − ω_A) |
//!
//! with v_L(P) the velocity of link L's material point at P, a the axis and b the universal's
//! second axis. On the closed loop, ψ is the exact time derivative of φ (the points and axes
//! coincide there), and the time derivative of ψ along the motion is
//!
//! * force rows: `d · (a_B(P) − a_A(P)) + 2 (ω_A × d) · (v_B(P) − v_A(P))` (the last term is
//!   non-zero only where the closure slides: prismatic);
//! * moment rows, e fixed in A: `e · (α_B − α_A) + (ω_A × e) · (ω_B − ω_A)`;
//! * the universal's: `e · (α_B − α_A) + ė · (ω_B − ω_A)`, `ė = (ω_B × b_B) × a_A + b_B × (ω_A × a_A)`,
//!
//! with a_L(P) the acceleration of L's material point at P: all from the links' velocities and
//! accelerations (`wrench::link_motions`), exactly, never by differencing. γ is that derivative
//! with the dependent joints' accelerations set to zero.

use crate::drive::closure::{Closure, ClosureKind};
use crate::dynamics::wrench::LinkMotion;
use crate::model::{JointKind, Model};
use nalgebra::{Isometry3, Rotation3, UnitQuaternion, Vector3};

/// Two unit vectors completing `a` (unit) to a right-handed orthonormal basis.
pub(super) fn perpendiculars(a: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let helper = if a.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = a.cross(&helper).normalize();
    let e2 = a.cross(&e1);
    (e1, e2)
}

/// What a constraint row holds against.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Row {
    /// A force along this direction of the closure frame (parent side).
    Force(Vector3<f64>),
    /// A moment about this direction of the closure frame (parent side).
    Moment(Vector3<f64>),
    /// The universal joint's moment about `b_B × a_A`.
    UniversalMoment,
}

/// The rows of one closure, in the order of its λ components.
pub(super) fn rows(c: &Closure) -> Vec<Row> {
    let xyz = [Vector3::x(), Vector3::y(), Vector3::z()];
    let (e1, e2) = perpendiculars(&c.axis);
    let mut r: Vec<Row> = match c.kind {
        ClosureKind::Prismatic => vec![Row::Force(e1), Row::Force(e2)],
        _ => xyz.iter().map(|d| Row::Force(*d)).collect(),
    };
    match c.kind {
        ClosureKind::Revolute => r.extend([Row::Moment(e1), Row::Moment(e2)]),
        ClosureKind::Prismatic | ClosureKind::Fixed => {
            r.extend(xyz.iter().map(|e| Row::Moment(*e)))
        }
        ClosureKind::Universal => r.push(Row::UniversalMoment),
        ClosureKind::Spherical => {}
    }
    r
}

/// One closure's frames at some link poses.
#[derive(Clone, Copy, Debug)]
pub(super) struct Frames {
    pub(super) a: Isometry3<f64>,
    pub(super) b: Isometry3<f64>,
}

impl Frames {
    pub(super) fn at(c: &Closure, poses: &[Isometry3<f64>]) -> Frames {
        Frames {
            a: poses[c.parent] * c.frame_in_parent,
            b: poses[c.child] * c.frame_in_child,
        }
    }

    /// The point P (the child-side frame's origin).
    pub(super) fn p(&self) -> Vector3<f64> {
        self.b.translation.vector
    }

    /// A row's direction in world axes (force or moment).
    pub(super) fn direction(&self, c: &Closure, row: Row) -> Vector3<f64> {
        match row {
            Row::Force(d) | Row::Moment(d) => self.a.rotation * d,
            Row::UniversalMoment => {
                let a = self.a.rotation * c.axis;
                let b = self.b.rotation * c.axis2;
                b.cross(&a)
            }
        }
    }

    /// Every row's residual φ, in row order, into `out` (the frames' rotations and the
    /// closure's axes turned once for all its rows).
    pub(super) fn residuals(&self, c: &Closure, rows: &[Row], out: &mut [f64]) {
        let ra = self.a.rotation.to_rotation_matrix();
        let rb = self.b.rotation.to_rotation_matrix();
        self.residuals_turned(c, rows, &ra, &rb, out);
    }

    /// [`Frames::residuals`] with the frames' rotations given as matrices.
    pub(super) fn residuals_turned(
        &self,
        c: &Closure,
        rows: &[Row],
        ra: &Rotation3<f64>,
        rb: &Rotation3<f64>,
        out: &mut [f64],
    ) {
        let dp = self.b.translation.vector - self.a.translation.vector;
        let turned = match c.kind {
            ClosureKind::Revolute => {
                // e · (a_A × a_B) vanishes with the axes antiparallel too, where its derivative
                // is −e · ω_rel: the sign keeps φ's Jacobian the velocity rows' on both sides.
                let (aa, ab) = (ra * c.axis, rb * c.axis);
                aa.cross(&ab) * if aa.dot(&ab) < 0.0 { -1.0 } else { 1.0 }
            }
            ClosureKind::Prismatic | ClosureKind::Fixed => {
                let rel: UnitQuaternion<f64> = self.a.rotation.inverse() * self.b.rotation;
                rel.scaled_axis()
            }
            _ => Vector3::zeros(),
        };
        for (o, &row) in out.iter_mut().zip(rows) {
            *o = match row {
                Row::Force(d) => (ra * d).dot(&dp),
                Row::Moment(e) if c.kind == ClosureKind::Revolute => (ra * e).dot(&turned),
                Row::Moment(e) => e.dot(&turned),
                Row::UniversalMoment => (ra * c.axis).dot(&(rb * c.axis2)),
            };
        }
    }
}

/// The tree joints between the root and each link: `on_path[l][j]` is true when joint j moves
/// link l.
pub(super) fn ancestry(model: &Model) -> Vec<Vec<bool>> {
    let nl = model.links.len();
    let nj = model.joints.len();
    let mut on = vec![vec![false; nj]; nl];
    for (j, joint) in model.joints.iter().enumerate() {
        let (p, c) = (joint.parent, joint.child);
        let mut row = on[p].clone();
        row[j] = true;
        on[c] = row;
    }
    on
}

/// The relative twist of B against A at P per unit rate of joint j (angular, linear), in world
/// axes: `(χ_B(j) − χ_A(j))` times the joint's unit twist at P.
pub(super) fn unit_twist(
    model: &Model,
    on_path: &[Vec<bool>],
    poses: &[Isometry3<f64>],
    c: &Closure,
    j: usize,
    p: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let joint = &model.joints[j];
    let sign = f64::from(u8::from(on_path[c.child][j])) - f64::from(u8::from(on_path[c.parent][j]));
    if sign == 0.0 {
        return (Vector3::zeros(), Vector3::zeros());
    }
    let pose = &poses[joint.child];
    let u = pose.rotation * joint.axis;
    match joint.kind {
        JointKind::Revolute | JointKind::Continuous => {
            (u * sign, u.cross(&(p - pose.translation.vector)) * sign)
        }
        JointKind::Prismatic => (Vector3::zeros(), u * sign),
        JointKind::Fixed => (Vector3::zeros(), Vector3::zeros()),
    }
}

/// The acceleration of link `l`'s material point at `p`.
fn point_acc(m: &LinkMotion, origin: &Vector3<f64>, p: &Vector3<f64>) -> Vector3<f64> {
    let r = p - origin;
    m.origin_acc + m.angacc.cross(&r) + m.angvel.cross(&m.angvel.cross(&r))
}

/// The time derivative of every row's ψ for one closure, given the links' motions (with
/// whatever accelerations they were computed from), the rows' world directions `dirs` and the
/// relative twist at P (ω_rel, v_rel), in row order.
#[allow(clippy::too_many_arguments)]
pub(super) fn psi_dot(
    c: &Closure,
    rows: &[Row],
    frames: &Frames,
    dirs: &[Vector3<f64>],
    poses: &[Isometry3<f64>],
    motions: &[LinkMotion],
    rel: (Vector3<f64>, Vector3<f64>),
    out: &mut Vec<f64>,
) {
    let (ma, mb) = (&motions[c.parent], &motions[c.child]);
    let p = frames.p();
    let acc_rel = point_acc(mb, &poses[c.child].translation.vector, &p)
        - point_acc(ma, &poses[c.parent].translation.vector, &p);
    let alpha_rel = mb.angacc - ma.angacc;
    let (w_rel, v_rel) = rel;
    let wa = ma.angvel;
    for (&row, e) in rows.iter().zip(dirs) {
        let x = match row {
            Row::Force(_) => e.dot(&acc_rel) + 2.0 * wa.cross(e).dot(&v_rel),
            Row::Moment(_) => e.dot(&alpha_rel) + wa.cross(e).dot(&w_rel),
            Row::UniversalMoment => {
                let a = frames.a.rotation * c.axis;
                let b = frames.b.rotation * c.axis2;
                let e_dot = mb.angvel.cross(&b).cross(&a) + b.cross(&wa.cross(&a));
                e.dot(&alpha_rel) + e_dot.dot(&w_rel)
            }
        };
        out.push(x);
    }
}
