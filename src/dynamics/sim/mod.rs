//! The simulation: a [`Model`] built into rapier multibody joints, stepped under a [`Scenario`].
//!
//! # How rapier is driven
//!
//! Every link is a rapier rigid body (the root is fixed to the world) and every URDF joint a
//! reduced-coordinate multibody joint whose free axis is the URDF axis.
//!
//! * A **prescribed** joint is inserted with `insert_kinematic`: rapier never changes its
//!   velocity. Before each step we write the generalized velocity
//!   `v = (q(t_{n+1}) − q_n) / dt`; rapier's integrator (`q_{n+1} = q_n + dt·v`) then lands the
//!   joint exactly on the law at every step, without drift, and rapier's forward kinematics
//!   places every link. A position/velocity motor would be a soft constraint that lags the law
//!   by an amount set by its gains, which would show up as a wrong effort; a kinematic joint
//!   follows it exactly, so the measured wrenches carry no motor error. (rapier 0.36 also
//!   panics if a motor is put on a kinematic joint, so none is.)
//! * An **effort** joint is inserted as a dynamic multibody joint, and its effort is applied
//!   as an equal and opposite torque (or force, at the joint origin) on child and parent, so
//!   only the joint's generalized force changes. rapier integrates it (semi-implicit Euler,
//!   first order in dt). Rapier's default joint damping is set to the URDF's (zero if absent).
//! * **Free joints beside prescribed ones** (hybrid dynamics) feel the prescribed joints'
//!   accelerations: before each step every prescribed joint's law acceleration q̈_k(t_n) is
//!   handed to rapier (`Multibody::kinematic_accelerations_mut`, a patch of the vendored
//!   rapier, `vendor/rapier3d-f64/PATCH.md`), which puts it into the bias acceleration of the
//!   links beyond, so the free dofs integrate `M_ff q̈_f = τ_f − D_f q̇_f − b_f − M_fk q̈_k`.
//!   The step is semi-implicit Euler, first order in dt (the prescribed joints' velocities in
//!   the Coriolis terms are the step's secant velocities, within O(dt) of the law's).
//! * **Actuators on free joints** ([`crate::drive::actuator`]). The motor's torque reaches the joint
//!   through the gearbox as the joint's effort; the reflected inertia (J_rotor + J_gear) N² is
//!   rapier's per-dof `armature`, added to the mass matrix's diagonal in rapier's own solve,
//!   and the reflected viscous friction c_v N² joins the damping. The Coulomb friction acts
//!   after rapier's step, before the stops, as a bounded generalized impulse (`Friction::apply`):
//!   a stick–slip time stepping in which a joint the friction can hold over the step ends it
//!   exactly at rest.
//! * **Joint stops.** A free joint with a `<limit>` stops there. After rapier's step, a joint
//!   that the step took past a limit is set back on it and, if it still moves outwards, to
//!   rest, through a generalized impulse along its dof, the DoF couplings keeping their
//!   velocities and positions (`Stops::enforce`). The stop is inelastic: the impulse
//!   only ever takes kinetic energy away (it projects the velocity onto the allowed set in the
//!   metric of the mass matrix), and it only pushes, so a joint leaves its stop as soon as the
//!   dynamics pull it away. The impulse splits in two. The part that stops the velocity the
//!   joint arrived with is an impact: it goes, with the impulse every joint passed in it, to
//!   [`StepResult::impulses`], and the velocity jump it makes is left out of the step's
//!   accelerations, so the wrenches of that step hold the smooth motion. The rest, divided
//!   by dt, is the load the stop holds against the step's acceleration: the wrench's `limit`
//!   part, kept out of `actuation` (none where the dynamics pull the joint off the stop it
//!   hits: then the whole impulse is the impact's). The impulses are taken at the pose of the
//!   step's start, within O(dt) of the pose of contact. A stop that others and the couplings
//!   already hold (a 2× follower's, reached with its leader's) is redundant: the leading
//!   joint's stop takes the load.
//!
//! The state at t_n that the reactions are computed from ([`crate::dynamics::wrench`]) is: rapier's link
//! poses and joint coordinates at t_n; for a prescribed joint, the law's own (symbolic)
//! velocity and acceleration at t_n, which its kinematic joint follows by construction; for an
//! effort joint, rapier's generalized velocity `v_n` and the acceleration the dynamics give at
//! that state (rapier's semi-implicit increment `(v_{n+1} − v_n)/dt` corrected by one solve
//! with rapier's own mass matrix, `explicit.rs`), so that every wrench of the instant is that
//! state's: a passive joint reports its damping torque `−D q̇_n` to rounding. The results for t_n are thus
//! known once rapier has stepped to t_{n+1}: [`Simulation::advance`] steps once and returns the
//! results of the instant it stepped from.

mod build;
mod explicit;
mod friction;
mod loops;
mod step;
mod stops;

use crate::drive::scenario::{Drive, Scenario};
use crate::dynamics::wrench::{AppliedLoad, JointWrench, LinkMotion};
use crate::model::{JointKind, Model};
use crate::text::short;
use friction::Friction;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::prelude::*;
use serde::Serialize;
use std::sync::Arc;
use stops::Stops;

fn to_na_iso(p: &Pose) -> Isometry3<f64> {
    let q = p.rotation;
    Isometry3::from_parts(
        Translation3::new(p.translation.x, p.translation.y, p.translation.z),
        UnitQuaternion::new_unchecked(Quaternion::new(q.w, q.x, q.y, q.z)),
    )
}

fn to_rapier_pose(p: &Isometry3<f64>) -> Pose {
    let q = p.rotation.quaternion();
    Pose::from_parts(
        Vector::new(p.translation.x, p.translation.y, p.translation.z),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

fn to_rapier_vec(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// Solver passes per step when several DoF couplings share degrees of freedom.
pub const COUPLED_SOLVER_ITERATIONS: usize = 64;

/// rapier's solver iterations for loops that move freely (their closures are impulse joints).
/// Each is a substep of rapier's step that rebuilds the multibody's mass matrix, and the run's
/// deviation from the reference falls with them as dt / N: on the passive four-bar at
/// dt = 2e-3 s over 1 s, 0.29 rad with 1, 0.075 with 4, 0.019 with 16, 4.9e-3 with 64, at a
/// cost of about 4 µs a substep there.
pub const FREE_LOOP_SOLVER_ITERATIONS: usize = 64;
/// The simulated motion of one joint at one instant.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct JointState {
    /// Joint position (rad or m).
    pub position: f64,
    /// Joint velocity (rad/s or m/s): the law's derivative for a prescribed joint, rapier's
    /// generalized velocity for an effort or passive joint.
    pub velocity: f64,
    /// Joint acceleration (rad/s² or m/s²): the law's second derivative for a prescribed joint,
    /// rapier's velocity change over the step divided by dt for an effort or passive joint.
    pub acceleration: f64,
}

/// Everything computed for one instant.
#[derive(Clone, Debug, Default)]
pub struct StepResult {
    /// Step index (t = step · dt).
    pub step: usize,
    /// Time (s).
    pub time: f64,
    /// Per joint, in model order.
    pub joints: Vec<JointState>,
    /// Per joint reaction wrench, in model order.
    pub wrenches: Vec<JointWrench>,
    /// World pose of every link frame, in model order.
    pub link_poses: Vec<Isometry3<f64>>,
    /// The external loads at this instant, resolved in world axes.
    pub loads: Vec<AppliedLoad>,
    /// Empty, except in a step where a free joint hits a joint stop: then, per joint in model
    /// order, the impulse it passed in the impact (force in N·s, moment in N·m·s; the same
    /// convention as `wrenches`, with the stop's own impulse as `limit`). The wrenches of that
    /// step hold the smooth motion only (see [`crate::dynamics::sim`]).
    pub impulses: Vec<JointWrench>,
    /// Per joint in model order: for a prescribed joint, its law's (q, q̇, q̈) at this instant,
    /// evaluated once for the step and shared with the references; `None` otherwise.
    pub laws: Vec<Option<[f64; 3]>>,
    /// Per joint in model order: its motor's side, for a joint with an actuator (see
    /// [`crate::drive::actuator`]); `None` otherwise, and for a prescribed joint while extraction is
    /// off (its motor torque needs the joint's effort).
    pub motors: Vec<Option<crate::drive::actuator::MotorPoint>>,
    /// Per joint in model order: the Coulomb friction's generalized force on a free joint with
    /// an actuator over the step from this instant (N·m or N, along the axis, on the child;
    /// part of the wrench's `actuation`, which is what the drive train passes to the child);
    /// zero elsewhere.
    pub friction: Vec<f64>,
    /// Per closure of the scenario, in its order: the wrench the parent link exerts on the
    /// child link through the closure, about the origin of the closure frame on the child, in
    /// that frame's axes (and in world axes), as [`JointWrench`] states for joints; empty
    /// without closures.
    pub closures: Vec<JointWrench>,
    /// The largest residual of the closures' position equations at this instant (m or rad;
    /// zero without closures).
    pub closure_residual: f64,
}

#[derive(Clone, Debug, Default)]
struct Snapshot {
    poses: Vec<Isometry3<f64>>,
    q: Vec<f64>,
}

/// A model and a scenario, built into a rapier world and stepped.
pub struct Simulation {
    model: Arc<Model>,
    scenario: Scenario,
    params: IntegrationParameters,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    gravity: Vector,
    /// Rigid body of each model link.
    body: Vec<RigidBodyHandle>,
    /// The multibody all links belong to.
    multibody: MultibodyIndex,
    /// Multibody link id of each model link.
    mb_link: Vec<usize>,
    /// Generalized-coordinate index of each joint (None for fixed joints).
    dof: Vec<Option<usize>>,
    /// Index of the instant whose results the next `advance` returns.
    n: usize,
    curr: Snapshot,
    /// Joint velocities and accelerations at the current instant.
    qd: Vec<f64>,
    qdd: Vec<f64>,
    /// The prescribed joints' laws at the current instant (see [`StepResult::laws`]).
    laws: Vec<Option<[f64; 3]>>,
    motions: Vec<LinkMotion>,
    applied: Vec<AppliedLoad>,
    /// The closures' loads on their links at the current instant (work space).
    closure_loads: Vec<AppliedLoad>,
    result: StepResult,
    extract: bool,
    /// Every movable joint is prescribed: step the multibody's kinematics directly.
    kinematic_only: bool,
    /// Use rapier's full `PhysicsPipeline::step` even when `kinematic_only`.
    force_pipeline: bool,
    /// Hand the prescribed joints' accelerations to rapier (on by default).
    hybrid: bool,
    /// Per-dof displacement of the step, for the kinematic path.
    disp: Vec<f64>,
    /// Per-dof acceleration of the prescribed joints at t_n (the laws' q̈), handed to rapier.
    kin_acc: Vec<f64>,
    /// Per joint: the first time a prescribed motion left the joint's limits, and the largest
    /// excursion beyond them.
    limit_excursions: Vec<Option<(f64, f64)>>,
    /// The joint stops: free joints with a `<limit>`, and the DoF couplings they must keep.
    stops: Stops,
    /// Per joint: the stop's generalized force over the step just taken (N·m or N).
    stop_force: Vec<f64>,
    /// The loops the scenario's closures make, where it has any.
    loops: Option<crate::dynamics::closure::Loops>,
    /// The scenario as the caller gave it (`scenario` is the one the simulation steps, in
    /// which the loops' passive joints are driven, kinematically, by the loop solve).
    user_scenario: Scenario,
    /// Each free joint's effort on its dof this step (after any gearbox), zero elsewhere.
    effort_torque: Vec<f64>,
    /// The Coulomb friction of the free joints' actuators.
    friction: Friction,
    /// The free joints with an actuator, (joint, dof), in the order of `friction`'s rows.
    actuated_free: Vec<(usize, usize)>,
    /// Per joint: a free actuated joint's motor torque and gearbox side this step.
    drive: Vec<(f64, f64)>,
    /// Warnings known when the world is built.
    notes: Vec<String>,
    /// The instants t_k (see [`crate::drive::time::TimeGrid`]).
    grid: crate::drive::time::TimeGrid,
    /// The last instant's index: the run's number of steps.
    last: usize,
}

impl Simulation {
    /// The model.
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }

    /// The scenario, as given to [`Simulation::new`] (the stepped one drives the loops' passive
    /// joints kinematically).
    #[allow(clippy::misnamed_getters)]
    pub fn scenario(&self) -> &Scenario {
        &self.user_scenario
    }

    /// What the closures leave the mechanism (ranks, redundancy, indeterminate components);
    /// `None` without closures.
    pub fn mobility(&self) -> Option<&crate::dynamics::closure::Mobility> {
        self.loops.as_ref().map(|l| &l.mobility)
    }

    /// Turns the wrench extraction on or off (on by default). With it off, `advance` still
    /// steps rapier and records joint states and poses, and the wrenches are left as they were.
    pub fn set_extraction(&mut self, on: bool) {
        self.extract = on;
    }

    /// Forces every step through rapier's full `PhysicsPipeline::step` (off by default). When
    /// every movable joint is prescribed, the default path steps the multibody with rapier's
    /// own kinematic update instead (`apply_displacements` by each joint's step displacement,
    /// then `forward_kinematics`), which is what the pipeline does to kinematic joints, without
    /// the pipeline's collision, island and solver bookkeeping. Both give the same poses.
    pub fn set_full_pipeline(&mut self, on: bool) {
        self.force_pipeline = on;
    }

    /// Turns off the prescribed joints' accelerations in the free joints' dynamics (on by
    /// default). Off, the free joints integrate without `−M_fk·q̈_k`, as unpatched rapier did:
    /// wrong beside a moving prescribed joint. For the benchmark that measures what the right
    /// dynamics cost, and for nothing else.
    #[doc(hidden)]
    pub fn set_hybrid_accelerations(&mut self, on: bool) {
        self.hybrid = on;
    }

    /// Warnings about the run so far: free joints their stops hold still, and prescribed
    /// motions that left their joint's limits.
    pub fn warnings(&self) -> Vec<String> {
        let excursions = self
            .limit_excursions
            .iter()
            .enumerate()
            .filter_map(|(j, e)| {
                e.map(|(t, d)| {
                    let joint = &self.model.joints[j];
                    let l = joint.limit.expect("an excursion needs a limit");
                    format!(
                        "the motion of joint \"{}\" leaves its limits [{}, {}] {unit} from t = {} s, by up to {} {unit}",
                        joint.name,
                        short(l.lower),
                        short(l.upper),
                        short(t),
                        short(d),
                        unit = if joint.kind.is_rotational() { "rad" } else { "m" },
                    )
                })
            })
            .collect::<Vec<_>>();
        self.notes.iter().cloned().chain(excursions).collect()
    }

    /// Index of the instant the next call to [`Self::advance`] reports.
    pub fn next_report_step(&self) -> usize {
        self.n
    }

    fn set_positions(&mut self, q: &[f64]) {
        let mb = self
            .multibody_joints
            .get_multibody_mut(self.multibody)
            .expect("multibody");
        let mut disp = vec![0.0; mb.ndofs()];
        for (j, joint) in self.model.joints.iter().enumerate() {
            if let Some(k) = self.dof[j] {
                let link = mb.link(self.mb_link[joint.child]).expect("link");
                disp[k] = q[j] - coordinate(link.joint(), joint.kind);
            }
        }
        mb.apply_displacements(&disp);
        mb.forward_kinematics(&self.bodies, false);
        mb.update_rigid_bodies(&mut self.bodies, true);
    }

    fn read_snapshot_into(&self, s: &mut Snapshot) {
        let mb = self
            .multibody_joints
            .get_multibody(self.multibody)
            .expect("multibody");
        s.poses.clear();
        for i in 0..self.model.links.len() {
            let link = mb.link(self.mb_link[i]).expect("link");
            s.poses.push(to_na_iso(link.local_to_world()));
        }
        s.q.clear();
        for joint in self.model.joints.iter() {
            let link = mb.link(self.mb_link[joint.child]).expect("link");
            s.q.push(coordinate(link.joint(), joint.kind));
        }
    }

    fn read_snapshot(&self) -> Snapshot {
        let mut s = Snapshot::default();
        self.read_snapshot_into(&mut s);
        s
    }
}

/// The spatial axis (0..6, linear then angular) of rapier's joint coordinates along which a
/// 1-dof joint moves: our joints move along their local X.
fn coordinate_axis(kind: JointKind) -> usize {
    if kind == JointKind::Prismatic { 0 } else { 3 }
}

/// A 1-dof joint's coordinate from rapier's joint state.
fn coordinate(joint: &MultibodyJoint, kind: JointKind) -> f64 {
    match kind {
        JointKind::Fixed => 0.0,
        _ => joint.coords()[coordinate_axis(kind)],
    }
}

/// The `<mimic>` joints that rapier's DoF couplings hold to their leaders: both free (a
/// follower of a prescribed leader is prescribed along the leader's law instead). Yields the
/// follower's index and its mimic.
fn free_mimics<'a>(
    model: &'a Model,
    scenario: &'a Scenario,
) -> impl Iterator<Item = (usize, crate::model::Mimic)> + 'a {
    model.joints.iter().enumerate().filter_map(|(j, joint)| {
        let m = joint.mimic?;
        matches!(
            (&scenario.drives[m.leader], &scenario.drives[j]),
            (Drive::Effort { .. }, Drive::Effort { .. })
        )
        .then_some((j, m))
    })
}
