//! The immutable robot model: links, joints, inertias and frames, built once from URDF.
//!
//! Like Pinocchio's `Model`, a [`Model`] holds only what does not change while the robot moves;
//! per-step state and results live in [`crate::sim`] and [`crate::wrench`].
//!
//! Links and joints are stored in topological order: `links[0]` is the root, and the joint whose
//! child is `links[i]` (for `i >= 1`) is `joints[i - 1]`, so a parent always comes before its
//! children. Every frame follows URDF: the frame of a joint *is* the frame of its child link,
//! placed by the joint's `<origin>` in the parent link's frame at zero joint position; the joint
//! axis is expressed in that frame.

use crate::error::{Error, Result};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use std::collections::HashMap;
use std::path::Path;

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
    pub lower: f64,
    pub upper: f64,
    pub effort: f64,
    pub velocity: f64,
}

/// The shape of a visual, in URDF's terms.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// A box with these side lengths (m), centred on the visual frame.
    Box { size: Vector3<f64> },
    /// A cylinder along the visual frame's Z axis.
    Cylinder { radius: f64, length: f64 },
    /// A capsule along Z (cylinder with hemispherical ends).
    Capsule { radius: f64, length: f64 },
    /// A sphere.
    Sphere { radius: f64 },
    /// A mesh file, as written in the URDF (`package://`, relative or absolute), and its scale.
    Mesh {
        filename: String,
        scale: Vector3<f64>,
    },
}

/// A link's `<visual>`: drawing only, never used by the dynamics.
#[derive(Clone, Debug)]
pub struct Visual {
    /// Pose of the visual in the link frame.
    pub origin: Isometry3<f64>,
    pub geometry: Geometry,
    /// RGBA colour from the visual's material (inline or named at robot level).
    pub color: Option<[f64; 4]>,
}

/// A rigid link: its mass properties in its own frame.
#[derive(Clone, Debug)]
pub struct Link {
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
    pub multiplier: f64,
    pub offset: f64,
}

/// A joint between a parent and a child link.
#[derive(Clone, Debug)]
pub struct Joint {
    pub name: String,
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
    /// The `<mimic>` element, where one is given.
    pub mimic: Option<Mimic>,
}

impl Joint {
    /// The pose of the child frame in the parent frame at joint position `q`.
    pub fn child_in_parent(&self, q: f64) -> Isometry3<f64> {
        match self.kind {
            JointKind::Fixed => self.origin,
            JointKind::Revolute | JointKind::Continuous => {
                self.origin
                    * Isometry3::from_parts(
                        Translation3::identity(),
                        UnitQuaternion::from_scaled_axis(self.axis * q),
                    )
            }
            JointKind::Prismatic => {
                self.origin
                    * Isometry3::from_parts(
                        Translation3::from(self.axis * q),
                        UnitQuaternion::identity(),
                    )
            }
        }
    }
}

/// How strictly a URDF is checked while loading.
#[derive(Clone, Copy, Debug)]
pub struct LoadOptions {
    /// Refuse inertia tensors whose principal moments violate the triangle inequality (no rigid
    /// body has them). With `false` they are loaded as given and listed in
    /// [`Model::warnings`]; some published URDFs (the Allegro hand's) have such tensors.
    /// A tensor that is not positive semi-definite is refused either way.
    pub physical_inertia: bool,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            physical_inertia: true,
        }
    }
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
    /// What the loader accepted but a user should know (e.g. a non-physical inertia allowed by
    /// [`LoadOptions::physical_inertia`] = false).
    pub warnings: Vec<String>,
}

fn vec3(v: &urdf_rs::Vec3) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let r = Rotation3::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]);
    Isometry3::from_parts(
        Translation3::from(vec3(&p.xyz)),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl Model {
    /// Reads and builds a model from a URDF file, with the default (strict) checks.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Model> {
        Model::from_urdf_file_with(path, &LoadOptions::default())
    }

    /// Builds a model from URDF text with the default (strict) checks; `source_name` labels it
    /// in error messages.
    pub fn from_urdf_str(text: &str, source_name: &str) -> Result<Model> {
        Model::from_urdf_str_with(text, source_name, &LoadOptions::default())
    }

    /// Reads and builds a model from a URDF file.
    pub fn from_urdf_file_with(path: impl AsRef<Path>, options: &LoadOptions) -> Result<Model> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Model::from_urdf_str_with(&text, &path.display().to_string(), options)
    }

    /// Builds a model from URDF text; `source_name` labels it in error messages.
    pub fn from_urdf_str_with(
        text: &str,
        source_name: &str,
        options: &LoadOptions,
    ) -> Result<Model> {
        crate::urdf_check::check(text, source_name)?;
        // urdf-rs reports some malformed input by panicking deep in its XML layer; that must not
        // reach the user as a panic.
        let parsed = std::panic::catch_unwind(|| urdf_rs::read_from_string(text));
        let robot = match parsed {
            Ok(Ok(r)) => r,
            Ok(Err(e)) => {
                return Err(Error::UrdfSyntax {
                    source_name: source_name.to_string(),
                    message: e.to_string(),
                });
            }
            Err(_) => {
                return Err(Error::UrdfSyntax {
                    source_name: source_name.to_string(),
                    message: "the XML parser could not read this text".into(),
                });
            }
        };
        Model::from_urdf_robot(&robot, text, source_name, options)
    }

    fn from_urdf_robot(
        robot: &urdf_rs::Robot,
        text: &str,
        src: &str,
        options: &LoadOptions,
    ) -> Result<Model> {
        if robot.links.is_empty() {
            return Err(Error::model(src, "robot", "the robot has no <link>"));
        }
        // Links by name, with duplicate detection.
        let mut link_by_name: HashMap<&str, usize> = HashMap::new();
        for (i, l) in robot.links.iter().enumerate() {
            if l.name.is_empty() {
                return Err(Error::model(src, format!("link #{}", i + 1), "has no name"));
            }
            if link_by_name.insert(l.name.as_str(), i).is_some() {
                return Err(Error::model(
                    src,
                    format!("link \"{}\"", l.name),
                    "is defined twice",
                ));
            }
        }
        let mut joint_names: HashMap<&str, usize> = HashMap::new();
        let mut parent_of: Vec<Option<usize>> = vec![None; robot.links.len()]; // urdf joint index
        for (j, uj) in robot.joints.iter().enumerate() {
            let el = format!("joint \"{}\"", uj.name);
            if joint_names.insert(uj.name.as_str(), j).is_some() {
                return Err(Error::model(src, el, "is defined twice"));
            }
            match uj.joint_type {
                urdf_rs::JointType::Floating
                | urdf_rs::JointType::Planar
                | urdf_rs::JointType::Spherical => {
                    let kind = format!("{:?}", uj.joint_type).to_lowercase();
                    return Err(Error::model(
                        src,
                        el,
                        format!(
                            "joint type \"{kind}\" is not supported (supported: revolute, continuous, prismatic, fixed)"
                        ),
                    ));
                }
                _ => {}
            }
            let parent = *link_by_name.get(uj.parent.link.as_str()).ok_or_else(|| {
                Error::model(
                    src,
                    el.clone(),
                    format!("names an unknown parent link \"{}\"", uj.parent.link),
                )
            })?;
            let child = *link_by_name.get(uj.child.link.as_str()).ok_or_else(|| {
                Error::model(
                    src,
                    el.clone(),
                    format!("names an unknown child link \"{}\"", uj.child.link),
                )
            })?;
            if parent == child {
                return Err(Error::model(
                    src,
                    el,
                    "has the same link as parent and child",
                ));
            }
            if let Some(prev) = parent_of[child] {
                return Err(Error::model(
                    src,
                    format!("link \"{}\"", uj.child.link),
                    format!(
                        "has two parents: it is the child of joint \"{}\" and of joint \"{}\"",
                        robot.joints[prev].name, uj.name
                    ),
                ));
            }
            parent_of[child] = Some(j);
        }
        let roots: Vec<usize> = (0..robot.links.len())
            .filter(|i| parent_of[*i].is_none())
            .collect();
        if roots.is_empty() {
            return Err(Error::model(
                src,
                "robot",
                "the joints form a kinematic loop: every link has a parent, so there is no root",
            ));
        }
        if roots.len() > 1 {
            let names: Vec<String> = roots
                .iter()
                .map(|r| format!("\"{}\"", robot.links[*r].name))
                .collect();
            return Err(Error::model(
                src,
                "robot",
                format!(
                    "has {} root links ({}); a robot must be one tree with one root",
                    roots.len(),
                    names.join(", ")
                ),
            ));
        }
        // Breadth-first order from the root.
        let mut children_of: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
        for (j, uj) in robot.joints.iter().enumerate() {
            children_of[link_by_name[uj.parent.link.as_str()]].push(j);
        }
        let mut order = vec![roots[0]];
        let mut joint_order = Vec::new();
        let mut k = 0;
        while k < order.len() {
            for &j in &children_of[order[k]] {
                joint_order.push(j);
                order.push(link_by_name[robot.joints[j].child.link.as_str()]);
            }
            k += 1;
        }
        if order.len() != robot.links.len() {
            let missing: Vec<String> = (0..robot.links.len())
                .filter(|i| !order.contains(i))
                .map(|i| format!("\"{}\"", robot.links[i].name))
                .collect();
            return Err(Error::model(
                src,
                "robot",
                format!(
                    "the joints form a kinematic loop: links {} are not reachable from the root \"{}\"",
                    missing.join(", "),
                    robot.links[roots[0]].name
                ),
            ));
        }
        let mut new_index = vec![0usize; robot.links.len()];
        for (n, &o) in order.iter().enumerate() {
            new_index[o] = n;
        }

        let mut links = Vec::with_capacity(order.len());
        // Non-physical inertias, all of them, so a user can mend the file in one go.
        let mut nonphysical: Vec<(String, String)> = Vec::new();
        for &o in &order {
            let (mut link, problem) = Self::build_link(&robot.links[o], src)?;
            link.visuals = Self::build_visuals(&robot.links[o], &robot.materials);
            if let Some(p) = problem {
                nonphysical.push((link.name.clone(), p));
            }
            links.push(link);
        }
        let mut warnings = Vec::new();
        if !nonphysical.is_empty() {
            if options.physical_inertia {
                let (first, msg) = &nonphysical[0];
                let others: Vec<String> = nonphysical[1..]
                    .iter()
                    .map(|(n, _)| format!("\"{n}\""))
                    .collect();
                let also = if others.is_empty() {
                    String::new()
                } else {
                    format!("; links {} have the same problem", others.join(", "))
                };
                return Err(Error::model(
                    src,
                    format!("link \"{first}\""),
                    format!(
                        "{msg}{also} (to load such tensors as given, as Pinocchio does, allow non-physical inertias)"
                    ),
                ));
            }
            for (n, m) in &nonphysical {
                warnings.push(format!("{src}: link \"{n}\": {m}; loaded as given"));
            }
        }
        let mut joints = Vec::with_capacity(joint_order.len());
        for (n, &j) in joint_order.iter().enumerate() {
            let uj = &robot.joints[j];
            let joint = Self::build_joint(
                uj,
                new_index[link_by_name[uj.parent.link.as_str()]],
                new_index[link_by_name[uj.child.link.as_str()]],
                robot.version.as_deref(),
                src,
            )?;
            debug_assert_eq!(joint.child, n + 1);
            links[joint.parent].child_joints.push(n);
            links[joint.child].parent_joint = Some(n);
            joints.push(joint);
        }
        // Mimics name their leader by joint name; resolve once every joint has its index.
        for (n, &j) in joint_order.iter().enumerate() {
            let uj = &robot.joints[j];
            let Some(m) = &uj.mimic else { continue };
            let el = format!("joint \"{}\"", uj.name);
            let leader = joint_order
                .iter()
                .position(|&k| robot.joints[k].name == m.joint)
                .ok_or_else(|| {
                    Error::model(
                        src,
                        el.clone(),
                        format!("<mimic> names an unknown joint \"{}\"", m.joint),
                    )
                })?;
            if leader == n {
                return Err(Error::model(src, el, "<mimic> names the joint itself"));
            }
            if robot.joints[joint_order[leader]].mimic.is_some() {
                return Err(Error::model(
                    src,
                    el,
                    format!(
                        "<mimic> names joint \"{}\", which itself mimics another joint; mimic the first leader directly",
                        m.joint
                    ),
                ));
            }
            if joints[n].kind == JointKind::Fixed || joints[leader].kind == JointKind::Fixed {
                return Err(Error::model(src, el, "<mimic> needs two movable joints"));
            }
            let multiplier = m.multiplier.unwrap_or(1.0);
            let offset = m.offset.unwrap_or(0.0);
            if !multiplier.is_finite() || !offset.is_finite() {
                return Err(Error::model(
                    src,
                    el,
                    "<mimic> multiplier and offset must be finite",
                ));
            }
            joints[n].mimic = Some(Mimic {
                leader,
                multiplier,
                offset,
            });
        }
        Ok(Model {
            name: robot.name.clone(),
            source: src.to_string(),
            links,
            joints,
            urdf: text.to_string(),
            warnings,
        })
    }

    /// The link, and the reason its inertia is not physical if it is not.
    fn build_link(l: &urdf_rs::Link, src: &str) -> Result<(Link, Option<String>)> {
        let el = format!("link \"{}\"", l.name);
        let inertial = &l.inertial;
        let mass = inertial.mass.value;
        if !mass.is_finite() {
            return Err(Error::model(src, el, format!("mass {mass} is not finite")));
        }
        if mass < 0.0 {
            return Err(Error::model(src, el, format!("mass {mass} kg is negative")));
        }
        let o = &inertial.origin;
        if !all_finite(&o.xyz.0) || !all_finite(&o.rpy.0) {
            return Err(Error::model(
                src,
                el,
                "<inertial><origin> has a non-finite value",
            ));
        }
        let i = &inertial.inertia;
        let vals = [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
        if !all_finite(&vals) {
            return Err(Error::model(src, el, "<inertia> has a non-finite value"));
        }
        let local = Matrix3::new(
            i.ixx, i.ixy, i.ixz, //
            i.ixy, i.iyy, i.iyz, //
            i.ixz, i.iyz, i.izz,
        );
        let frame = pose(o);
        let r = frame.rotation.to_rotation_matrix();
        let inertia = r.matrix() * local * r.matrix().transpose();
        if mass == 0.0 && vals.iter().any(|v| *v != 0.0) {
            return Err(Error::model(
                src,
                el,
                "has zero mass but a non-zero inertia tensor",
            ));
        }
        let mut problem = None;
        if mass > 0.0 {
            let eig = local.symmetric_eigen().eigenvalues;
            let scale = eig.amax().max(f64::MIN_POSITIVE);
            let tol = 1e-9 * scale;
            if eig.iter().any(|e| *e < -tol) {
                return Err(Error::model(
                    src,
                    el,
                    format!(
                        "<inertia> is not positive semi-definite (principal moments {:.6e}, {:.6e}, {:.6e})",
                        eig[0], eig[1], eig[2]
                    ),
                ));
            }
            for k in 0..3 {
                let (a, b, c) = (eig[k], eig[(k + 1) % 3], eig[(k + 2) % 3]);
                if a > b + c + tol {
                    problem = Some(format!(
                        "<inertia> violates the triangle inequality: principal moment {a:.6e} exceeds the sum of the other two ({b:.6e} + {c:.6e}), which no rigid body can have"
                    ));
                    break;
                }
            }
        }
        let link = Link {
            name: l.name.clone(),
            mass,
            com: frame.translation.vector,
            inertia,
            parent_joint: None,
            child_joints: Vec::new(),
            visuals: Vec::new(),
        };
        Ok((link, problem))
    }

    fn build_visuals(l: &urdf_rs::Link, materials: &[urdf_rs::Material]) -> Vec<Visual> {
        l.visual
            .iter()
            .map(|v| {
                let geometry = match &v.geometry {
                    urdf_rs::Geometry::Box { size } => Geometry::Box { size: vec3(size) },
                    urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
                        radius: *radius,
                        length: *length,
                    },
                    urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule {
                        radius: *radius,
                        length: *length,
                    },
                    urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
                    urdf_rs::Geometry::Mesh { filename, scale } => Geometry::Mesh {
                        filename: filename.clone(),
                        scale: scale
                            .as_ref()
                            .map(vec3)
                            .unwrap_or(Vector3::new(1.0, 1.0, 1.0)),
                    },
                };
                let color = v.material.as_ref().and_then(|m| {
                    m.color
                        .as_ref()
                        .or_else(|| {
                            materials
                                .iter()
                                .find(|g| g.name == m.name)
                                .and_then(|g| g.color.as_ref())
                        })
                        .map(|c| c.rgba.0)
                });
                Visual {
                    origin: pose(&v.origin),
                    geometry,
                    color,
                }
            })
            .collect()
    }

    fn build_joint(
        uj: &urdf_rs::Joint,
        parent: usize,
        child: usize,
        version: Option<&str>,
        src: &str,
    ) -> Result<Joint> {
        let el = format!("joint \"{}\"", uj.name);
        let kind = match uj.joint_type {
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            _ => unreachable!("unsupported kinds are rejected before"),
        };
        if !all_finite(&uj.origin.xyz.0) || !all_finite(&uj.origin.rpy.0) {
            return Err(Error::model(src, el, "<origin> has a non-finite value"));
        }
        let raw = vec3(&uj.axis.xyz);
        let axis = if kind == JointKind::Fixed {
            Vector3::x()
        } else {
            if !all_finite(raw.as_slice()) {
                return Err(Error::model(
                    src,
                    el,
                    format!("<axis xyz> ({}, {}, {}) is not finite", raw.x, raw.y, raw.z),
                ));
            }
            let n = raw.norm();
            if n < 1e-12 {
                return Err(Error::model(
                    src,
                    el,
                    format!(
                        "<axis xyz> ({}, {}, {}) is zero: a joint needs a direction",
                        raw.x, raw.y, raw.z
                    ),
                ));
            }
            raw / n
        };
        let l = &uj.limit;
        // urdf-rs fills an absent <limit> with zeros (URDF < 1.2) or infinities (>= 1.2).
        let has_limit = kind != JointKind::Fixed
            && kind != JointKind::Continuous
            && !(l.lower == 0.0 && l.upper == 0.0 && l.effort == 0.0 && l.velocity == 0.0)
            && !(version.is_some() && l.lower == f64::NEG_INFINITY && l.upper == f64::INFINITY);
        let limit = if has_limit {
            if l.lower.is_nan() || l.upper.is_nan() || l.lower > l.upper {
                return Err(Error::model(
                    src,
                    el,
                    format!("<limit> lower {} is above upper {}", l.lower, l.upper),
                ));
            }
            Some(JointLimit {
                lower: l.lower,
                upper: l.upper,
                effort: l.effort,
                velocity: l.velocity,
            })
        } else if kind != JointKind::Fixed
            && ((l.effort.is_finite() && l.effort > 0.0)
                || (l.velocity.is_finite() && l.velocity > 0.0))
        {
            // No position limits (a continuous joint, or URDF 1.2's infinite lower/upper), but
            // the actuator may have ratings.
            Some(JointLimit {
                lower: f64::NEG_INFINITY,
                upper: f64::INFINITY,
                effort: l.effort,
                velocity: l.velocity,
            })
        } else {
            None
        };
        let damping = uj.dynamics.as_ref().map(|d| d.damping).unwrap_or(0.0);
        if !damping.is_finite() || damping < 0.0 {
            return Err(Error::model(
                src,
                el,
                format!("<dynamics damping> {damping} must be finite and non-negative"),
            ));
        }
        Ok(Joint {
            name: uj.name.clone(),
            kind,
            parent,
            child,
            origin: pose(&uj.origin),
            axis,
            limit,
            damping,
            mimic: None,
        })
    }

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
