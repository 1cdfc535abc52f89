//! The immutable robot model: links, joints, inertias and frames, built once from URDF.
//!
//! Like Pinocchio's `Model`, a [`Model`] holds only what does not change while the robot moves;
//! per-step state and results live in [`crate::dynamics::sim`] and [`crate::dynamics::wrench`].
//!
//! Links and joints are stored in topological order: `links[0]` is the root, and the joint whose
//! child is `links[i]` (for `i >= 1`) is `joints[i - 1]`, so a parent always comes before its
//! children. Every frame follows URDF: the frame of a joint *is* the frame of its child link,
//! placed by the joint's `<origin>` in the parent link's frame at zero joint position; the joint
//! axis is expressed in that frame.

mod from_urdf;
mod parts;

use crate::error::{Error, Result};
pub use crate::model::warnings::{Warning, WarningKind};
use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};

/// The kind of a joint, as URDF names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JointKind {
    /// A weld: no degree of freedom.
    Fixed,
    /// Rotation about the axis, within limits.
    Revolute,
    /// Rotation about the axis, unlimited.
    Continuous,
    /// Translation along the axis.
    Prismatic,
}

impl JointKind {
    /// Number of degrees of freedom (0 or 1).
    pub fn ndofs(self) -> usize {
        match self {
            JointKind::Fixed => 0,
            _ => 1,
        }
    }

    /// The URDF name of the kind.
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Fixed => "fixed",
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
        }
    }

    /// True for revolute and continuous joints.
    pub fn is_rotational(self) -> bool {
        matches!(self, JointKind::Revolute | JointKind::Continuous)
    }
}

/// A joint's `<limit>` element.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimit {
    /// Lowest joint position (rad for a revolute joint, m for a prismatic one).
    pub lower: f64,
    /// Highest joint position (rad or m).
    pub upper: f64,
    /// Largest joint effort, as the URDF gives it (N·m or N); informational, never enforced.
    pub effort: f64,
    /// Largest joint speed, as the URDF gives it (rad/s or m/s); informational, never enforced.
    pub velocity: f64,
}

/// The shape of a visual, in URDF's terms.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// A box with these side lengths (m), centred on the visual frame.
    Box {
        /// Side lengths along the visual frame's X, Y, Z (m).
        size: Vector3<f64>,
    },
    /// A cylinder along the visual frame's Z axis.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length along Z (m).
        length: f64,
    },
    /// A capsule along Z (cylinder with hemispherical ends).
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Length along Z (m), as the URDF gives it.
        length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A mesh file, as written in the URDF (`package://`, relative or absolute), and its scale.
    Mesh {
        /// The file, as the URDF writes it.
        filename: String,
        /// Scale along the mesh's X, Y, Z.
        scale: Vector3<f64>,
    },
}

/// A link's `<visual>`: drawing only, never used by the dynamics.
#[derive(Clone, Debug)]
pub struct Visual {
    /// Pose of the visual in the link frame.
    pub origin: Isometry3<f64>,
    /// The shape drawn, in the visual frame.
    pub geometry: Geometry,
    /// RGBA colour from the visual's material (inline or named at robot level).
    pub color: Option<[f64; 4]>,
}

/// A rigid link: its mass properties in its own frame.
#[derive(Clone, Debug)]
pub struct Link {
    /// The link's name from `<link name=...>`.
    pub name: String,
    /// Mass in kg (zero for a massless frame such as a tool point).
    pub mass: f64,
    /// Centre of mass, in the link frame.
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, in the link frame's axes (kg·m²).
    pub inertia: Matrix3<f64>,
    /// The joint whose child this link is (`None` for the root).
    pub parent_joint: Option<usize>,
    /// The joints whose parent this link is.
    pub child_joints: Vec<usize>,
    /// Visual geometry, for drawing.
    pub visuals: Vec<Visual>,
}

impl Link {
    /// True if the link carries neither mass nor inertia.
    pub fn is_massless(&self) -> bool {
        self.mass == 0.0 && self.inertia.iter().all(|v| *v == 0.0)
    }
}

/// A `<mimic>`: this joint's position is `multiplier · q_leader + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mimic {
    /// Index of the leading joint.
    pub leader: usize,
    /// `dq / dq_leader` (1 when the URDF gives none).
    pub multiplier: f64,
    /// The position (rad or m) at `q_leader = 0` (0 when the URDF gives none).
    pub offset: f64,
}

/// A joint between a parent and a child link.
#[derive(Clone, Debug)]
pub struct Joint {
    /// The joint's name from `<joint name=...>`.
    pub name: String,
    /// The joint's type.
    pub kind: JointKind,
    /// Index of the parent link.
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// Pose of the joint frame (= the child link frame at zero position) in the parent link frame.
    pub origin: Isometry3<f64>,
    /// Unit motion axis in the joint frame (meaningless for fixed joints, set to +X there).
    pub axis: Vector3<f64>,
    /// The `<limit>` element, where one is given.
    pub limit: Option<JointLimit>,
    /// Viscous damping from `<dynamics damping=...>` (N·m·s/rad or N·s/m).
    pub damping: f64,
    /// Coulomb friction from `<dynamics friction=...>` (N·m for revolute and continuous
    /// joints, N for prismatic ones); 0 if absent.
    pub friction: f64,
    /// The mechanical reduction N of a ROS `SimpleTransmission` naming this joint, if the URDF
    /// has one: motor turns per joint turn; the sign gives the motor's direction.
    pub reduction: Option<f64>,
    /// The `<mimic>` element, where one is given.
    pub mimic: Option<Mimic>,
}

impl Joint {
    /// The pose of the child frame in the parent frame at joint position `q`.
    pub fn child_in_parent(&self, q: f64) -> Isometry3<f64> {
        match self.kind {
            JointKind::Fixed => self.origin,
            // The axis is a unit vector (the loader normalises it).
            JointKind::Revolute | JointKind::Continuous => Isometry3::from_parts(
                self.origin.translation,
                self.origin.rotation
                    * UnitQuaternion::from_axis_angle(&Unit::new_unchecked(self.axis), q),
            ),
            JointKind::Prismatic => Isometry3::from_parts(
                Translation3::from(
                    self.origin.translation.vector + self.origin.rotation * (self.axis * q),
                ),
                self.origin.rotation,
            ),
        }
    }
}

/// What the loader does with a moving link whose inertia no rigid body can have (a negative
/// principal moment, a principal moment above the sum of the other two, or a rotational
/// inertia without mass). Links that never move (the root and everything welded to it) are
/// never refused: their tensors cannot change any joint's wrench.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum InertiaPolicy {
    /// Load the tensor as given, as Pinocchio and urdfdom do, with a warning naming the link
    /// and the defect (a massless link's tensor is dropped: it is loaded massless).
    #[default]
    Warn,
    /// Refuse the file, naming every such link (`--strict-inertia`).
    Strict,
    /// Replace the tensor by the nearest physical one ([`crate::model::inertia::nearest_physical`]),
    /// with a warning giving the change (`--repair-inertia`).
    Repair,
}

/// How a URDF is checked while loading.
#[derive(Clone, Copy, Debug, Default)]
pub struct LoadOptions {
    /// What to do with a moving link whose inertia no rigid body can have.
    pub inertia: InertiaPolicy,
}

/// A robot: links and joints in topological order, root first.
#[derive(Clone, Debug)]
pub struct Model {
    /// The robot's name from `<robot name=...>`.
    pub name: String,
    /// Where the model came from (a path, or a label for embedded text); used in messages.
    pub source: String,
    /// Links, root first, each parent before its children.
    pub links: Vec<Link>,
    /// Joints; `joints[i]` is the parent joint of `links[i + 1]`.
    pub joints: Vec<Joint>,
    /// The URDF text the model was built from.
    pub urdf: String,
    /// What the loader accepted but a user should know: empty textures, then links' inertias,
    /// then joints' mimics, then the transmissions left out, then the skipped elements (the
    /// least of them).
    pub warnings: Vec<Warning>,
}

impl Model {
    /// Index of the link with this name.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Index of the joint with this name.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Index of the link with this name, or an error naming the context.
    pub fn require_link(&self, name: &str, context: &str) -> Result<usize> {
        self.link_index(name).ok_or_else(|| {
            Error::scenario(
                context,
                format!(
                    "unknown link \"{name}\" (the robot's links: {})",
                    self.links
                        .iter()
                        .map(|l| l.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })
    }

    /// Index of the joint with this name, or an error naming the context.
    pub fn require_joint(&self, name: &str, context: &str) -> Result<usize> {
        self.joint_index(name).ok_or_else(|| {
            Error::scenario(
                context,
                format!(
                    "unknown joint \"{name}\" (the robot's joints: {})",
                    self.joints
                        .iter()
                        .map(|j| j.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })
    }

    /// World poses of every link frame for the joint positions `q` (one per joint; fixed joints'
    /// entries are ignored), with the root at the identity.
    pub fn forward_kinematics(&self, q: &[f64]) -> Vec<Isometry3<f64>> {
        let mut poses = vec![Isometry3::identity(); self.links.len()];
        for (j, joint) in self.joints.iter().enumerate() {
            poses[joint.child] = poses[joint.parent] * joint.child_in_parent(q[j]);
        }
        poses
    }
}
