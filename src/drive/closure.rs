//! Loop closures: joints a URDF's tree lacks, declared in a scenario (`[[closures]]`).
//!
//! URDF describes trees. A mechanism with a loop (a four-bar, a slider-crank, a palletizer's
//! parallelogram) ships with the loop cut open at one joint. A [`Closure`] puts that joint back:
//! a frame on the parent link and the same frame on the child link, which coincide (up to the
//! joint's own free motion) when the loop is closed, and the joint's type, which says which
//! relative motions of the two frames are free.
//!
//! The closure's wrench follows the project's one convention ([`crate::dynamics::wrench`]):
//! what the parent link exerts on the child link through the closure, about the origin of the
//! closure frame on the child, in that frame's axes.

use crate::error::{Error, Result};
use crate::model::Model;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;

/// The type of a closure joint: which relative motions of its two frames are free.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClosureKind {
    /// Rotation about `axis`: 5 constraints (3 forces, 2 moments).
    Revolute,
    /// Translation along `axis`: 5 constraints (2 forces, 3 moments).
    Prismatic,
    /// Every rotation: 3 constraints (3 forces).
    Spherical,
    /// Rotations about `axis` (on the parent) and `axis2` (on the child), perpendicular:
    /// 4 constraints (3 forces, the moment about `axis × axis2`).
    Universal,
    /// No relative motion: 6 constraints.
    Fixed,
}

impl ClosureKind {
    /// The name used in scenario files.
    pub fn as_str(self) -> &'static str {
        match self {
            ClosureKind::Revolute => "revolute",
            ClosureKind::Prismatic => "prismatic",
            ClosureKind::Spherical => "spherical",
            ClosureKind::Universal => "universal",
            ClosureKind::Fixed => "fixed",
        }
    }

    /// The number of constraint equations (6 minus the joint's degrees of freedom).
    pub fn constraints(self) -> usize {
        match self {
            ClosureKind::Revolute | ClosureKind::Prismatic => 5,
            ClosureKind::Spherical => 3,
            ClosureKind::Universal => 4,
            ClosureKind::Fixed => 6,
        }
    }
}

/// A loop-closing joint, resolved against a model.
#[derive(Clone, Debug)]
pub struct Closure {
    /// The closure's name (unique among closures and the model's joints).
    pub name: String,
    /// Its type.
    pub kind: ClosureKind,
    /// The parent link (model index).
    pub parent: usize,
    /// The child link (model index).
    pub child: usize,
    /// The closure frame in the parent link's frame.
    pub frame_in_parent: Isometry3<f64>,
    /// The closure frame in the child link's frame.
    pub frame_in_child: Isometry3<f64>,
    /// The joint axis in the closure frame (unit; revolute, prismatic, universal).
    pub axis: Vector3<f64>,
    /// The universal joint's second axis in the closure frame (unit, perpendicular to `axis`),
    /// carried by the child.
    pub axis2: Vector3<f64>,
}

/// Per joint of `model`: whether it lies on a loop of `closures` (it moves one of a closure's
/// two links and not the other, and is not fixed).
pub fn on_loops(model: &Model, closures: &[Closure]) -> Vec<bool> {
    // moves[l][j]: joint j is between the root and link l (joints[l - 1] is link l's parent).
    let nj = model.joints.len();
    let mut moves = vec![vec![false; nj]; model.links.len()];
    for (j, joint) in model.joints.iter().enumerate() {
        let mut row = moves[joint.parent].clone();
        row[j] = true;
        moves[joint.child] = row;
    }
    (0..nj)
        .map(|j| {
            model.joints[j].kind != crate::model::JointKind::Fixed
                && closures
                    .iter()
                    .any(|c| moves[c.parent][j] != moves[c.child][j])
        })
        .collect()
}

/// A `[[closures]]` entry as written in a scenario file.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct ClosureSpec {
    /// The closure's name.
    pub name: String,
    /// `revolute`, `continuous` (the same), `prismatic`, `spherical`, `universal` or `fixed`.
    #[serde(rename = "type")]
    pub kind: String,
    /// The parent link's name.
    pub parent: String,
    /// The closure frame's origin in the parent link's frame (m).
    pub parent_xyz: Option<[f64; 3]>,
    /// The closure frame's roll, pitch, yaw in the parent link's frame (rad, URDF order).
    pub parent_rpy: Option<[f64; 3]>,
    /// The child link's name.
    pub child: String,
    /// The closure frame's origin in the child link's frame (m).
    pub child_xyz: Option<[f64; 3]>,
    /// The closure frame's roll, pitch, yaw in the child link's frame (rad).
    pub child_rpy: Option<[f64; 3]>,
    /// The axis in the closure frame (revolute, prismatic, universal).
    pub axis: Option<[f64; 3]>,
    /// The universal joint's second axis in the closure frame.
    pub axis2: Option<[f64; 3]>,
}

fn frame(xyz: Option<[f64; 3]>, rpy: Option<[f64; 3]>) -> Isometry3<f64> {
    let [x, y, z] = xyz.unwrap_or([0.0; 3]);
    let [r, p, w] = rpy.unwrap_or([0.0; 3]);
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, p, w),
    )
}

fn unit(v: [f64; 3], ctx: &str, key: &str) -> Result<Vector3<f64>> {
    let v = Vector3::from(v);
    let n = v.norm();
    if !n.is_finite() || n < 1e-12 {
        return Err(Error::scenario(
            format!("{ctx} {key}"),
            format!(
                "must be a finite, non-zero direction, got [{}, {}, {}]",
                v.x, v.y, v.z
            ),
        ));
    }
    Ok(v / n)
}

impl ClosureSpec {
    /// The closure against `model`; `ctx` names the entry in messages (e.g.
    /// `file.toml: [[closures]] "pin"`).
    pub fn resolve(&self, model: &Model, ctx: &str) -> Result<Closure> {
        let kind = match self.kind.as_str() {
            "revolute" | "continuous" => ClosureKind::Revolute,
            "prismatic" => ClosureKind::Prismatic,
            "spherical" => ClosureKind::Spherical,
            "universal" => ClosureKind::Universal,
            "fixed" => ClosureKind::Fixed,
            other => {
                return Err(Error::scenario(
                    format!("{ctx} type"),
                    format!(
                        "\"{other}\" is not one of revolute, continuous, prismatic, spherical, universal, fixed"
                    ),
                ));
            }
        };
        if self.name.trim().is_empty() {
            return Err(Error::scenario(format!("{ctx} name"), "must not be empty"));
        }
        if model.joint_index(&self.name).is_some() {
            return Err(Error::scenario(
                format!("{ctx} name"),
                format!(
                    "\"{}\" is already a joint of the robot; a closure needs a name of its own",
                    self.name
                ),
            ));
        }
        let parent = model.require_link(&self.parent, &format!("{ctx} parent"))?;
        let child = model.require_link(&self.child, &format!("{ctx} child"))?;
        if parent == child {
            return Err(Error::scenario(
                format!("{ctx} child"),
                format!(
                    "is the parent link \"{}\" itself: a closure joins two different links",
                    self.child
                ),
            ));
        }
        if let Some(j) = model.joints.iter().find(|j| {
            (j.parent == parent && j.child == child) || (j.parent == child && j.child == parent)
        }) {
            return Err(Error::scenario(
                format!("{ctx} child"),
                format!(
                    "links \"{}\" and \"{}\" are already joined by the robot's joint \"{}\"; a closure closes a loop between links the tree joins only through others",
                    self.parent, self.child, j.name
                ),
            ));
        }
        for (key, v) in [
            ("parent_xyz", self.parent_xyz),
            ("parent_rpy", self.parent_rpy),
            ("child_xyz", self.child_xyz),
            ("child_rpy", self.child_rpy),
        ] {
            if let Some(v) = v
                && v.iter().any(|x| !x.is_finite())
            {
                return Err(Error::scenario(
                    format!("{ctx} {key}"),
                    format!("must be finite numbers, got {v:?}"),
                ));
            }
        }
        let needs_axis = matches!(
            kind,
            ClosureKind::Revolute | ClosureKind::Prismatic | ClosureKind::Universal
        );
        let axis = match (self.axis, needs_axis) {
            (Some(a), true) => unit(a, ctx, "axis")?,
            (None, true) => {
                return Err(Error::scenario(
                    format!("{ctx} axis"),
                    format!("a {} closure needs an axis", kind.as_str()),
                ));
            }
            (Some(_), false) => {
                return Err(Error::scenario(
                    format!("{ctx} axis"),
                    format!("a {} closure has no axis", kind.as_str()),
                ));
            }
            (None, false) => Vector3::x(),
        };
        let axis2 = match (self.axis2, kind == ClosureKind::Universal) {
            (Some(a), true) => {
                let a2 = unit(a, ctx, "axis2")?;
                if axis.dot(&a2).abs() > 1e-9 {
                    return Err(Error::scenario(
                        format!("{ctx} axis2"),
                        format!(
                            "must be perpendicular to axis (their cosine is {:.3e})",
                            axis.dot(&a2)
                        ),
                    ));
                }
                a2
            }
            (None, true) => {
                return Err(Error::scenario(
                    format!("{ctx} axis2"),
                    "a universal closure needs axis2, perpendicular to axis",
                ));
            }
            (Some(_), false) => {
                return Err(Error::scenario(
                    format!("{ctx} axis2"),
                    "only a universal closure has a second axis",
                ));
            }
            (None, false) => Vector3::y(),
        };
        Ok(Closure {
            name: self.name.clone(),
            kind,
            parent,
            child,
            frame_in_parent: frame(self.parent_xyz, self.parent_rpy),
            frame_in_child: frame(self.child_xyz, self.child_rpy),
            axis,
            axis2,
        })
    }
}
