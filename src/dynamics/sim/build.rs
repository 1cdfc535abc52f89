//! Building the rapier world from the model: one rigid body per link with its mass
//! properties, one multibody joint per URDF joint (kinematic for a prescribed joint), the
//! DoF couplings of `<mimic>` joints, the actuators' armature and damping, the joint stops and
//! friction, the warnings known before the first step, and the initial joint positions.

use super::*;
use crate::drive::scenario::{Drive, Scenario};
use crate::error::{Error, Result};
use crate::model::{JointKind, Model};
use crate::text::short;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::math::{Rotation, Vector};
use rapier3d_f64::prelude::*;
use std::sync::Arc;

/// A rotation taking +X onto `axis` (unit).
fn align_x_to(axis: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        // axis = −X: half a turn about Z.
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}
impl Simulation {
    /// Builds the rapier world for `model` under `scenario`, with every joint at its initial
    /// position (the law at t = 0, or `q0`).
    pub fn new(model: Arc<Model>, scenario: Scenario) -> Result<Simulation> {
        scenario.validate(&model)?;
        // The loops: assembled from the start pose, their passive joints then driven by the
        // loop solve as kinematic joints (the stepped scenario holds them at the assembled
        // position until the first step moves them).
        let user_scenario = scenario.clone();
        let mut scenario = scenario;
        let loops = {
            let mut q = vec![0.0; model.joints.len()];
            for (j, d) in scenario.drives.iter().enumerate() {
                match d {
                    Drive::Fixed => {}
                    Drive::Prescribed(law) => q[j] = law.value(0.0)?,
                    Drive::Effort { q0, .. } => q[j] = *q0,
                }
            }
            let mut loops = crate::dynamics::closure::Loops::new(&model, &scenario, &mut q)?;
            match &mut loops {
                // Loops that move freely: their passive joints stay free, from the assembled
                // start pose, with their start velocities projected onto the loops.
                Some(l) if l.free => {
                    let mut qd = vec![0.0; model.joints.len()];
                    for (j, d) in scenario.drives.iter().enumerate() {
                        match d {
                            Drive::Fixed => {}
                            Drive::Prescribed(law) => qd[j] = law.eval3(0.0)?.1,
                            Drive::Effort { v0, .. } => qd[j] = *v0,
                        }
                    }
                    l.project(&model, &mut q, &mut qd, 0.0)?;
                    for &j in &l.dependent {
                        if let Drive::Effort { q0, v0, .. } = &mut scenario.drives[j] {
                            (*q0, *v0) = (q[j], qd[j]);
                        }
                    }
                }
                Some(l) => {
                    for &j in &l.dependent {
                        scenario.drives[j] =
                            Drive::Prescribed(crate::drive::motion::TimeFunction::constant(q[j]));
                    }
                }
                None => {}
            }
            loops
        };
        let mut bodies = RigidBodySet::new();
        let mut multibody_joints = MultibodyJointSet::new();
        let mut body = Vec::with_capacity(model.links.len());
        for (i, link) in model.links.iter().enumerate() {
            let builder = if i == 0 {
                RigidBodyBuilder::fixed()
            } else {
                RigidBodyBuilder::dynamic()
            };
            let mprops = if link.mass > 0.0 {
                let eig = link.inertia.symmetric_eigen();
                let mut vecs = eig.eigenvectors;
                let mut vals = eig.eigenvalues;
                if vecs.determinant() < 0.0 {
                    vecs.swap_columns(1, 2);
                    vals.swap_rows(1, 2);
                }
                let rot = UnitQuaternion::from_matrix(&vecs);
                let q = rot.quaternion();
                MassProperties::with_principal_inertia_frame(
                    to_rapier_vec(&link.com),
                    link.mass,
                    Vector::new(vals[0].max(0.0), vals[1].max(0.0), vals[2].max(0.0)),
                    Rotation::from_xyzw(q.i, q.j, q.k, q.w),
                )
            } else {
                MassProperties::new(to_rapier_vec(&link.com), 0.0, Vector::ZERO)
            };
            let rb = builder
                .additional_mass_properties(mprops)
                .can_sleep(false)
                .build();
            body.push(bodies.insert(rb));
        }
        let mut dof = vec![None; model.joints.len()];
        for (j, joint) in model.joints.iter().enumerate() {
            let (locked, frame2) = match joint.kind {
                JointKind::Fixed => (JointAxesMask::LOCKED_FIXED_AXES, UnitQuaternion::identity()),
                JointKind::Revolute | JointKind::Continuous => {
                    (JointAxesMask::LOCKED_REVOLUTE_AXES, align_x_to(&joint.axis))
                }
                JointKind::Prismatic => (
                    JointAxesMask::LOCKED_PRISMATIC_AXES,
                    align_x_to(&joint.axis),
                ),
            };
            let frame1 = joint.origin * Isometry3::from_parts(Translation3::identity(), frame2);
            let frame2 = Isometry3::from_parts(Translation3::identity(), frame2);
            let data = GenericJointBuilder::new(locked)
                .local_frame1(to_rapier_pose(&frame1))
                .local_frame2(to_rapier_pose(&frame2))
                .contacts_enabled(false)
                .build();
            let kinematic = matches!(scenario.drives[j], Drive::Prescribed(_));
            let (b1, b2) = (body[joint.parent], body[joint.child]);
            let inserted = if kinematic {
                multibody_joints.insert_kinematic(b1, b2, data, true)
            } else {
                multibody_joints.insert(b1, b2, data, true)
            };
            if inserted.is_none() {
                return Err(Error::model(
                    &model.source,
                    format!("joint \"{}\"", joint.name),
                    "rapier refused the joint",
                ));
            }
        }
        let root_link = *multibody_joints
            .rigid_body_link(body[0])
            .ok_or_else(|| Error::model(&model.source, "robot", "has no joint"))?;
        let multibody = root_link.multibody;
        let mut mb_link = vec![0usize; model.links.len()];
        for (i, h) in body.iter().enumerate() {
            mb_link[i] = multibody_joints
                .rigid_body_link(*h)
                .map(|l| l.id)
                .unwrap_or(0);
        }
        {
            let mb = multibody_joints
                .get_multibody_mut(multibody)
                .expect("the multibody exists");
            // Resolve the root (fixed) so the generalized vectors have one entry per joint dof.
            mb.forward_kinematics(&bodies, true);
            for (j, joint) in model.joints.iter().enumerate() {
                if joint.kind != JointKind::Fixed {
                    let link = mb.link(mb_link[joint.child]).expect("link exists");
                    dof[j] = Some(link.assembly_id());
                }
            }
            // A <mimic> joint whose leader moves freely is held to q = m·q_leader + o by a
            // holonomic coupling of the two generalized coordinates (rapier's velocity-level
            // equality constraint), along the axes `coordinate` reads.
            for (j, m) in free_mimics(&model, &scenario) {
                let (leader, joint) = (&model.joints[m.leader], &model.joints[j]);
                mb.add_dof_coupling(MultibodyDofCoupling {
                    link1: mb_link[leader.child],
                    dof1: 0,
                    axis1: coordinate_axis(leader.kind),
                    link2: mb_link[joint.child],
                    dof2: 0,
                    axis2: coordinate_axis(joint.kind),
                    coeff: m.multiplier,
                    offset: m.offset,
                });
            }
            // rapier's own default damping (0.1 on angular dofs) is replaced by the URDF's.
            // (An actuator on a free joint sets its joint's damping and armature every step, by
            // the side the power flows through: `advance`.)
            let damping = mb.damping_mut();
            damping.fill(0.0);
            for (j, joint) in model.joints.iter().enumerate() {
                if let (Some(d), Drive::Effort { .. }) = (dof[j], &scenario.drives[j]) {
                    damping[d] = joint.damping;
                }
            }
            mb.armature_mut().fill(0.0);
        }
        // One solver pass is exact for our constraints (no contacts, no limits) and for a
        // single DoF coupling; several couplings sharing a dof (a gripper with many mimic
        // fingers) are solved by Gauss-Seidel passes, which converge geometrically.
        let couplings = multibody_joints
            .get_multibody(multibody)
            .map_or(0, |mb| mb.couplings().len());
        // Closures that move freely are impulse joints between their two links, solved with
        // the multibody's own constraints by Gauss-Seidel passes.
        let free_loops = loops.as_ref().is_some_and(|l| l.free);
        let mut impulse_joints = ImpulseJointSet::new();
        if let Some(l) = loops.as_ref().filter(|l| l.free) {
            let poses = model.forward_kinematics(&start_positions(&scenario)?);
            for c in &l.closures {
                let data = closure_joint(c, &poses);
                impulse_joints.insert(body[c.parent], body[c.child], data, true);
            }
        }
        let params = IntegrationParameters {
            dt: scenario.dt,
            num_solver_iterations: if couplings > 1 {
                COUPLED_SOLVER_ITERATIONS
            } else if free_loops {
                FREE_LOOP_SOLVER_ITERATIONS
            } else {
                1
            },
            ..IntegrationParameters::default()
        };
        let g = scenario.gravity;
        let mut sim = Simulation {
            model: model.clone(),
            params,
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders: ColliderSet::new(),
            impulse_joints,
            multibody_joints,
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            gravity: Vector::new(g.x, g.y, g.z),
            body,
            multibody,
            mb_link,
            dof,
            n: 0,
            curr: Snapshot::default(),
            qd: Vec::new(),
            qdd: Vec::new(),
            laws: Vec::new(),
            motions: Vec::new(),
            applied: Vec::new(),
            closure_loads: Vec::new(),
            result: StepResult::default(),
            extract: true,
            kinematic_only: false,
            force_pipeline: false,
            hybrid: true,
            disp: Vec::new(),
            kin_acc: Vec::new(),
            limit_excursions: Vec::new(),
            stops: Stops::default(),
            stop_force: vec![0.0; model.joints.len()],
            effort_torque: Vec::new(),
            loops,
            user_scenario,
            friction: Friction::default(),
            actuated_free: Vec::new(),
            drive: vec![(0.0, 1.0); model.joints.len()],
            notes: Vec::new(),
            grid: crate::drive::time::TimeGrid::new(scenario.dt),
            last: scenario.num_steps(),
            scenario,
        };
        sim.stops = Stops::new(&sim.model, &sim.scenario, &sim.dof, &sim.mb_link);
        // Beside free loops no stop acts: a free joint that reaches its limit ends the run
        // (`Simulation::project_loops`).
        if free_loops {
            sim.stops.stops.clear();
        }
        sim.friction = Friction::new(&sim.model, &sim.scenario, &sim.dof);
        sim.actuated_free = sim.friction.dofs.iter().map(|&(j, k, _)| (j, k)).collect();
        for st in sim.stops.stops.iter().filter(|st| st.lower == st.upper) {
            sim.notes.push(format!(
                "joint \"{}\" is free, but its <limit> range is [{}, {}], so its stops hold it still (a <limit> without lower and upper means [0, 0] before URDF 1.2)",
                sim.model.joints[st.joint].name, st.lower, st.upper
            ));
        }
        if let Some(w) = sim.loops.as_ref().and_then(|l| l.warning()) {
            sim.notes.push(w);
        }
        if let Some(l) = &sim.loops {
            let notes = l.mimic_notes(&sim.model);
            sim.notes.extend(notes);
        }
        // Free joints beside the loops move by rapier's dynamics, the loops kinematic within;
        // the closed-chain reference checks the wrenches on that motion, not the motion.
        if sim.loops.as_ref().is_some_and(|l| !l.free)
            && let Some(j) = (0..sim.model.joints.len())
                .find(|&j| matches!(sim.scenario.drives[j], Drive::Effort { .. }))
        {
            sim.notes.push(format!(
                "joint \"{}\" is free beside the closed loops: the run's wrenches are checked on its simulated motion, but that motion has no independent reference (the closed-chain reference integrates none)",
                sim.model.joints[j].name
            ));
        }
        // The URDF's friction acts through an actuator only: say so where a free joint has some.
        let unused: Vec<&str> = sim
            .model
            .joints
            .iter()
            .enumerate()
            .filter(|(j, joint)| {
                joint.friction > 0.0
                    && matches!(sim.scenario.drives[*j], Drive::Effort { .. })
                    && sim.scenario.actuators[*j].is_none()
            })
            .map(|(_, joint)| joint.name.as_str())
            .collect();
        if let Some(first) = unused.first() {
            sim.notes.push(format!(
                "the URDF's <dynamics friction> of free joint \"{first}\"{} is not applied: a joint's friction acts through its actuator ([joints.NAME.actuator], whose joint_friction it sets)",
                match unused.len() {
                    1 => String::new(),
                    n => format!(" and {} other(s)", n - 1),
                }
            ));
        }
        if let Some(j) = sim.scenario.coulomb_joint(&sim.model) {
            sim.notes.push(format!(
                "joint \"{}\" is free and its actuator has Coulomb friction, whose stick and slip the forward-dynamics reference does not integrate: the run's wrenches are checked by Newton-Euler on its own motion, but its motion has no independent check",
                sim.model.joints[j].name
            ));
        }
        // A piecewise law whose position or velocity jumps has an infinite acceleration there.
        let n = sim.scenario.num_steps();
        for (j, d) in sim.scenario.drives.iter().enumerate() {
            let joint = &sim.model.joints[j];
            if let (Drive::Prescribed(law), None) = (d, joint.mimic)
                && let Some(jump) = law.first_jump(sim.scenario.dt, n)
            {
                sim.notes
                    .push(jump_note(&joint.name, joint.kind, law.text(), &jump));
            }
        }
        // Initial joint positions (t = 0).
        let q0 = start_positions(&sim.scenario)?;
        sim.kinematic_only = sim
            .scenario
            .drives
            .iter()
            .all(|d| !matches!(d, Drive::Effort { .. }));
        sim.set_positions(&q0);
        sim.curr = sim.read_snapshot();
        // Effort joints start with their initial velocity.
        {
            let mb = sim
                .multibody_joints
                .get_multibody_mut(sim.multibody)
                .expect("multibody");
            let mut v = mb.generalized_velocity_mut();
            for (j, d) in sim.scenario.drives.iter().enumerate() {
                if let (Drive::Effort { v0, .. }, Some(k)) = (d, sim.dof[j]) {
                    v[k] = *v0;
                }
            }
        }
        Ok(sim)
    }
}

/// Every joint's position at t = 0: the law's, or `q0`.
fn start_positions(scenario: &Scenario) -> Result<Vec<f64>> {
    let mut q0 = vec![0.0; scenario.drives.len()];
    for (j, d) in scenario.drives.iter().enumerate() {
        match d {
            Drive::Fixed => {}
            Drive::Prescribed(law) => q0[j] = law.value(0.0)?,
            Drive::Effort { q0: a, .. } => q0[j] = *a,
        }
    }
    Ok(q0)
}

/// A closure as a rapier impulse joint: frame 1 on the parent link at the closure frame (its
/// X along the closure's axis), frame 2 on the child link where frame 1 is at the assembled
/// start `poses`, and the closure's locked axes (a universal locks the rotation about the
/// normal of its two axes, frame 1's Z, with frame 1's Y along the second axis).
fn closure_joint(c: &crate::drive::closure::Closure, poses: &[Isometry3<f64>]) -> GenericJoint {
    use crate::drive::closure::ClosureKind;
    let turn = match c.kind {
        ClosureKind::Universal => {
            // X along the axis, Y along the second axis (seen from the parent frame).
            let rel = (poses[c.parent] * c.frame_in_parent).inverse()
                * (poses[c.child] * c.frame_in_child);
            let x = c.axis.normalize();
            let y0 = rel.rotation * c.axis2;
            let y = (y0 - x * x.dot(&y0)).normalize();
            let z = x.cross(&y);
            UnitQuaternion::from_matrix(&nalgebra::Matrix3::from_columns(&[x, y, z]))
        }
        _ => align_x_to(&c.axis.normalize()),
    };
    let frame1 = c.frame_in_parent * Isometry3::from_parts(Translation3::identity(), turn);
    let frame2 = poses[c.child].inverse() * poses[c.parent] * frame1;
    let locked = match c.kind {
        ClosureKind::Revolute => JointAxesMask::LOCKED_REVOLUTE_AXES,
        ClosureKind::Prismatic => JointAxesMask::LOCKED_PRISMATIC_AXES,
        ClosureKind::Spherical => JointAxesMask::LOCKED_SPHERICAL_AXES,
        ClosureKind::Universal => JointAxesMask::LIN_AXES | JointAxesMask::ANG_Z,
        ClosureKind::Fixed => JointAxesMask::LOCKED_FIXED_AXES,
    };
    GenericJointBuilder::new(locked)
        .local_frame1(to_rapier_pose(&frame1))
        .local_frame2(to_rapier_pose(&frame2))
        .contacts_enabled(false)
        .build()
}

/// The warning for a prescribed law that is not C¹ (see [`crate::drive::motion::TimeFunction::first_jump`]).
fn jump_note(joint: &str, kind: JointKind, law: &str, jump: &crate::drive::motion::Jump) -> String {
    let rot = kind.is_rotational();
    let (what, unit) = match (jump.position, rot) {
        (true, true) => ("position", "rad"),
        (true, false) => ("position", "m"),
        (false, true) => ("velocity", "rad/s"),
        (false, false) => ("velocity", "m/s"),
    };
    let (a, b) = jump.between;
    format!(
        "the law of joint \"{joint}\", {law}, is not C¹: its {what} jumps from {} to {} {unit} between t = {} s and {} s, an infinite acceleration there, which the wrenches (from the law's accelerations on either side) do not show",
        short(jump.before),
        short(jump.after),
        short(a),
        short(b),
    )
}
