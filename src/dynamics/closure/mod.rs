//! Closed kinematic chains: the loops a scenario's [`Closure`]s make on the URDF's tree.
//!
//! Cut each loop at its closure and the robot is a tree with coordinates q; the closure becomes
//! m constraint equations φ(q) = 0 (`kinematics.rs`). The tree joints on a loop are the loop's
//! **drivers** (prescribed) and its **dependent** joints (declared passive): the drivers' laws
//! and the closures fix the dependent joints' motion.
//!
//! * **Positions.** Along a run, the quintic through the last two instants' positions (each
//!   plus its instant's Newton correction), velocities and accelerations (within O(dt⁶) of
//!   the loops: 2e-14 to 3e-14 on the examples); beside free joints, or where its residual
//!   was last above a tenth of the tolerance, Newton on φ = 0 in the dependent coordinates
//!   with the last instant's factored Jacobian, to |φ| ≤ 1e-12 (m or rad). The residual is
//!   measured at the next instant on the poses the run reached, and a guess taken alone that
//!   is off by more than a tenth of the tolerance there is solved again and set in rapier.
//!   At t = 0 Newton starts from the start pose (the URDF's zero pose and the passive joints'
//!   `q0`), which chooses the assembly branch (elbow up or down): the branch Newton reaches
//!   from there.
//! * **Velocities and accelerations** exactly: G_d q̇_d = −G_p q̇_p and G_d q̈_d = −γ, with G the
//!   velocity rows and γ the rest of their time derivative (`kinematics`), by a
//!   least-squares solve that is exact where the rows are consistent.
//! * **Loads** (`loads.rs`): with the motion known, the tree's Newton–Euler pass gives each
//!   dependent joint's axial load Q_d without the closures; the closures' wrenches λ must
//!   make it what acts on those joints (their damping), `G_dᵀ λ = Q_d − τ_d`, and λ on both
//!   links of each closure, added to the tree's wrenches, gives every joint's. The drivers'
//!   actuations follow from it.
//!
//! **Mobility** ([`Mobility`]) is read from the ranks of G and G_d at the assembled start pose.
//! Where G has fewer independent rows than constraints (a planar four-bar of four revolutes in
//! 3-D has 3 too many), the loads along the redundant directions are statically indeterminate:
//! λ is the minimum-norm solution (components in N and N·m alike), the components that depend
//! on that choice are named, and only the rest is physics.

mod factor;
mod free;
pub(super) mod kinematics;
pub(super) mod loads;
mod solve;

use crate::drive::closure::Closure;
use crate::drive::motion::TimeFunction;
use crate::drive::scenario::{Drive, Scenario};
use crate::error::{Error, Result};
use crate::model::{JointKind, Model};
use factor::Factor;
use kinematics::Row;
use nalgebra::{DMatrix, DVector, Isometry3};
use solve::Work;

/// The position tolerance of the loop equations (m for forces' rows, rad for moments').
pub const POSITION_TOLERANCE: f64 = 1e-12;
/// A predictor whose last residual is at most this (a tenth of the tolerance) is taken without
/// Newton: its residual changes smoothly along a run (it is O(dt⁶) in the motion's sixth
/// derivative), it is measured at the next instant on the poses reached, and where it exceeds
/// the tolerance there (a law whose derivatives jump) the positions are solved and set again.
const PREDICTION_TOLERANCE: f64 = 1e-13;
/// Newton iterations allowed per instant.
const MAX_NEWTON: usize = 50;
/// A singular value of G below this fraction of the largest counts as zero (rank).
const RANK_TOLERANCE: f64 = 1e-9;

/// One reaction component whose value rigid-body mechanics cannot fix (an over-constrained
/// loop): the run's value is one choice (the minimum-norm λ).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Indeterminate {
    /// The joint or closure it belongs to.
    pub element: String,
    /// `"force x"` … `"torque z"`, in that element's frame axes.
    pub component: &'static str,
}

/// What the closures leave the mechanism: its constraint count, rank and redundancy.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Mobility {
    /// Constraint equations of all closures.
    pub constraints: usize,
    /// Independent ones (the rank of G at the start pose).
    pub rank: usize,
    /// Redundant ones: constraints − rank.
    pub redundant: usize,
    /// The mechanism's degrees of freedom on its loops: loop joints − rank. Those the drivers
    /// do not take move freely (more drivers than this are refused).
    pub dof: usize,
    /// The degrees of freedom left to the passive joints: dof − drivers (0 for a driven
    /// mechanism).
    pub free_dof: usize,
    /// The prescribed joints on the loops.
    pub drivers: Vec<String>,
    /// The passive joints the loops fix.
    pub dependent: Vec<String>,
    /// The statically indeterminate reaction components.
    pub indeterminate: Vec<Indeterminate>,
}

/// A loop joint that keeps its URDF `<mimic>`: both the closure and the mimic describe its
/// motion. The loop solves it and carries the load (a mimic stands for no part of the
/// mechanism); the mimic's law (its leader's, through multiplier and offset) must agree with
/// the loop's solution to [`MIMIC_AGREEMENT`] at every instant, or the run stops.
pub(crate) struct KeptMimic {
    pub(crate) joint: usize,
    pub(crate) leader: usize,
    pub(crate) law: TimeFunction,
}

/// How far a kept `<mimic>` may differ from the loop's solution (m or rad): far above the loop
/// solve's 1e-12 and any rounding, far below any mimic that describes a different motion.
pub const MIMIC_AGREEMENT: f64 = 1e-8;

/// The loops of a run: the closures, which joints drive and follow, and the per-instant solve.
pub(crate) struct Loops {
    pub(crate) closures: Vec<Closure>,
    rows: Vec<Vec<Row>>,
    m: usize,
    on_path: Vec<Vec<bool>>,
    pub(crate) drivers: Vec<usize>,
    pub(crate) dependent: Vec<usize>,
    pub(crate) is_dependent: Vec<bool>,
    /// The joints whose state at each instant the loops give (`q`, `qd`, `qdd`, `q_next`):
    /// the dependent joints, and the drivers of loops that do not move freely.
    pub(crate) from_loops: Vec<bool>,
    /// The dependent joints' applied efforts (a passive joint's is zero).
    efforts: Vec<Option<TimeFunction>>,
    pub(crate) mobility: Mobility,
    /// The loops leave degrees of freedom to their passive joints (fewer drivers than the
    /// mechanism's mobility): a closed chain that moves freely (`free.rs`).
    pub(crate) free: bool,
    /// Loop joints that keep their `<mimic>` of a prescribed leader: the loop solves them, and
    /// the mimic must agree.
    pub(crate) kept_mimics: Vec<KeptMimic>,
    /// With `free`: every free joint of the tree (the loops' passive joints and any other),
    /// the unknowns of the constrained dynamics, and the closure wrenches λ of the instant.
    pub(crate) free_joints: Vec<usize>,
    /// With `free`: the passive loop joints held at their q0 at t = 0 (the free coordinates).
    pub(crate) held: Vec<usize>,
    lambda: DVector<f64>,
    /// The driven loops' load solve: its right-hand side and λ.
    load_rhs: Vec<f64>,
    load_lambda: Vec<f64>,
    /// The dependent joints' state at the current instant (indexed by joint).
    pub(crate) q: Vec<f64>,
    pub(crate) qd: Vec<f64>,
    pub(crate) qdd: Vec<f64>,
    /// The dependent joints' positions at the next instant.
    pub(crate) q_next: Vec<f64>,
    /// The dependent joints' positions, velocities and accelerations at the previous instant
    /// (the predictor's).
    pub(crate) q_prev: Vec<f64>,
    pub(crate) qd_prev: Vec<f64>,
    pub(crate) qdd_prev: Vec<f64>,
    /// The largest |φ| after the last position solve (for the next instant; loops that move
    /// freely).
    pub(crate) residual: f64,
    /// The last known residual of the predictor alone (the quintic guess before Newton), and
    /// whether the positions of the current instant are that guess alone (no Newton step).
    predicted: f64,
    predicted_only: bool,
    /// The residual of the last position solve's guess.
    guess_residual: f64,
    /// The dependent joints' Newton correction at the current instant, −G_d⁺ φ (indexed by
    /// joint): what the predictor's basis is corrected by.
    pub(crate) correction: Vec<f64>,
    /// The largest |φ| at the current instant.
    pub(crate) residual_now: f64,
    /// G_d at the current instant, as its thin QR factors (once `factored`).
    factor: Factor,
    factored: bool,
    /// The buffers of the per-instant solve.
    work_solve: Option<Box<Work>>,
    /// The joints whose children the dependent joints move on the way to a closure's links (in
    /// the model's order): what a Newton iteration places again.
    newton_joints: Vec<usize>,
    /// Work space: link poses of the Newton iterations, link motions of the rates, and the
    /// joints' positions, velocities and accelerations of the step's solve.
    poses: Vec<Isometry3<f64>>,
    phi: DVector<f64>,
    saved: Vec<f64>,
    gamma: Vec<f64>,
    /// The passive joints, then the drivers: the columns of G.
    loop_joints: Vec<usize>,
    /// Per closure, the columns of `loop_joints` that move its two links apart, with the sign
    /// of their relative motion (+1: the child's side).
    paths: Vec<Vec<(usize, f64)>>,
    motions: Vec<crate::dynamics::wrench::LinkMotion>,
    pub(crate) work: (Vec<f64>, Vec<f64>, Vec<f64>),
}

/// The rank of `g`: its singular values above [`RANK_TOLERANCE`] of the largest.
fn rank(g: &DMatrix<f64>) -> usize {
    if g.ncols() == 0 || g.nrows() == 0 {
        return 0;
    }
    let s = g.clone().svd(false, false).singular_values;
    let top = s.max();
    s.iter()
        .filter(|&&x| x > RANK_TOLERANCE * top.max(1e-300))
        .count()
}

fn names(model: &Model, js: &[usize]) -> String {
    js.iter()
        .map(|&j| format!("\"{}\"", model.joints[j].name))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Loops {
    /// The loops of `scenario`'s closures on `model`, assembled from the start positions `q`
    /// (one per joint; the dependent joints' entries are the start guesses and become the
    /// assembled positions). `None` without closures.
    pub(crate) fn new(model: &Model, scenario: &Scenario, q: &mut [f64]) -> Result<Option<Loops>> {
        if scenario.closures.is_empty() {
            return Ok(None);
        }
        let nj = model.joints.len();
        let on_path = kinematics::ancestry(model);
        let on_loop = crate::drive::closure::on_loops(model, &scenario.closures);
        let (mut drivers, mut dependent) = (Vec::new(), Vec::new());
        let mut kept_mimics = Vec::new();
        let mut efforts = vec![None; nj];
        for j in (0..nj).filter(|&j| on_loop[j]) {
            let joint = &model.joints[j];
            let at = format!("closures: loop joint \"{}\"", joint.name);
            // A follower of a prescribed leader that the loop holds too: the loop solves it,
            // and its mimic is checked against that solution at every step.
            if let (Some(m), Drive::Prescribed(law)) = (joint.mimic, &scenario.drives[j]) {
                dependent.push(j);
                kept_mimics.push(KeptMimic {
                    joint: j,
                    leader: m.leader,
                    law: law.clone(),
                });
                continue;
            }
            if joint.mimic.is_some() {
                return Err(Error::scenario(
                    at,
                    "is a <mimic> follower of a free joint, and the loop's closure and the mimic would both hold it: where the mimic only stands in for the loop, switch it off with mimic = false in its [joints.NAME] table (then drive it or declare it passive); a mimic of a free leader on a loop is not supported",
                ));
            }
            if scenario.actuators[j].is_some() {
                return Err(Error::scenario(
                    at,
                    "has an actuator; on a loop, only the drivers' motors are sized (give the actuator to a prescribed joint)",
                ));
            }
            match &scenario.drives[j] {
                Drive::Prescribed(_) => drivers.push(j),
                Drive::Effort { effort, .. } => {
                    dependent.push(j);
                    efforts[j] = Some(effort.clone());
                }
                Drive::Fixed => {}
            }
        }
        // A closure whose loop has no movable joint joins links the tree already holds rigidly.
        for c in &scenario.closures {
            let movable = (0..nj).any(|j| {
                model.joints[j].kind != JointKind::Fixed
                    && on_path[c.child][j] != on_path[c.parent][j]
            });
            if !movable {
                return Err(Error::scenario(
                    format!("closures: \"{}\"", c.name),
                    format!(
                        "links \"{}\" and \"{}\" are already joined rigidly by the tree (fixed joints only between them): the closure closes no loop that moves",
                        model.links[c.parent].name, model.links[c.child].name
                    ),
                ));
            }
        }
        let mut is_dependent = vec![false; nj];
        for &j in &dependent {
            is_dependent[j] = true;
        }
        // A <mimic> follower of a loop's passive joint would follow a joint the loop solve moves
        // kinematically, which the couplings do not see.
        let follower = model.joints.iter().enumerate().find_map(|(f, joint)| {
            let m = joint.mimic?;
            (!on_loop[f] && is_dependent[m.leader]).then_some((joint, m.leader))
        });
        if let Some((joint, leader)) = follower {
            let leader = &model.joints[leader];
            return Err(Error::scenario(
                format!("closures: joint \"{}\"", joint.name),
                format!(
                    "is a <mimic> of the loop's passive joint \"{}\"; a mimic of a loop joint is not supported yet (switch it off with mimic = false in its [joints.NAME] table, and drive it or declare it passive)",
                    leader.name
                ),
            ));
        }
        let rows: Vec<Vec<Row>> = scenario.closures.iter().map(kinematics::rows).collect();
        let m = rows.iter().map(Vec::len).sum();
        let mut loops = Loops {
            closures: scenario.closures.clone(),
            rows,
            m,
            on_path,
            drivers,
            dependent,
            from_loops: is_dependent.clone(),
            is_dependent,
            efforts,
            mobility: Mobility::default(),
            free: false,
            kept_mimics,
            free_joints: Vec::new(),
            held: Vec::new(),
            lambda: DVector::zeros(0),
            load_rhs: Vec::new(),
            load_lambda: Vec::new(),
            q: vec![0.0; nj],
            qd: vec![0.0; nj],
            qdd: vec![0.0; nj],
            q_next: vec![0.0; nj],
            q_prev: vec![0.0; nj],
            qd_prev: vec![0.0; nj],
            qdd_prev: vec![0.0; nj],
            residual: 0.0,
            predicted: f64::INFINITY,
            predicted_only: false,
            guess_residual: f64::INFINITY,
            correction: vec![0.0; nj],
            residual_now: 0.0,
            factor: Factor::default(),
            factored: false,
            work_solve: Some(Box::default()),
            newton_joints: Vec::new(),
            poses: Vec::new(),
            phi: DVector::zeros(0),
            saved: Vec::new(),
            gamma: Vec::new(),
            loop_joints: Vec::new(),
            paths: Vec::new(),
            motions: Vec::new(),
            work: Default::default(),
        };
        loops.newton_joints = (0..nj)
            .filter(|&j| {
                let child = model.joints[j].child;
                let moved = loops.dependent.iter().any(|&d| loops.on_path[child][d]);
                // Joint j is on the way to a closure's link: that link's path has it.
                let reaches = loops
                    .closures
                    .iter()
                    .any(|c| loops.on_path[c.parent][j] || loops.on_path[c.child][j]);
                moved && reaches
            })
            .collect();
        let guess = q.to_vec();
        let (res, iters) = loops.solve_positions(model, q, false);
        if res.is_nan() || res > POSITION_TOLERANCE {
            return Err(Error::scenario(
                format!(
                    "closures {}",
                    loops
                        .closures
                        .iter()
                        .map(|c| format!("\"{}\"", c.name))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                format!(
                    "the loop cannot assemble at t = 0: the closure equations keep a residual of {res:.3e} (m or rad) after {iters} Newton steps from the start pose (the drivers at t = 0, the passive joints at q0); check the closure frames and the links' lengths, and if the start pose is a singular one (a linkage fully stretched or folded, as a URDF's zero pose often is), give the passive joints q0 guesses near the assembly you want"
                ),
            ));
        }
        loops.residual = res;
        loops.loop_joints = loops
            .dependent
            .iter()
            .chain(&loops.drivers)
            .copied()
            .collect();
        loops.paths = loops
            .closures
            .iter()
            .map(|c| {
                let on = &loops.on_path;
                let side = |l: usize, j: usize| f64::from(u8::from(on[l][j]));
                (loops.loop_joints.iter().enumerate())
                    .map(|(col, &j)| (col, side(c.child, j) - side(c.parent, j)))
                    .filter(|&(col, sign)| {
                        sign != 0.0 && model.joints[loops.loop_joints[col]].kind != JointKind::Fixed
                    })
                    .collect()
            })
            .collect();
        // A second pose, one step on, for the ranks: a start pose may be singular (a stretched
        // linkage), where the ranks drop and hide what the mechanism generically is.
        let probe = {
            let t1 = scenario.dt.min(scenario.duration);
            let mut q1 = q.to_vec();
            for &j in &loops.drivers {
                if let Drive::Prescribed(law) = &scenario.drives[j] {
                    q1[j] = law.value(t1)?;
                }
            }
            let (res1, _) = loops.solve_positions(model, &mut q1, false);
            (res1 <= POSITION_TOLERANCE).then_some(q1)
        };
        loops.analyse(model, scenario, q, probe.as_deref())?;
        if loops.free {
            loops.assemble_free(model, q, &guess)?;
        }
        loops.check_mimics(model, q, 0.0)?;
        if !loops.free {
            for &j in &loops.drivers {
                loops.from_loops[j] = true;
            }
        }
        for &j in &loops.dependent {
            loops.q[j] = q[j];
        }
        Ok(Some(loops))
    }

    /// The ranks at the assembled start pose: the mobility, refusals, the redundancy.
    fn analyse(
        &mut self,
        model: &Model,
        scenario: &Scenario,
        q: &[f64],
        probe: Option<&[f64]>,
    ) -> Result<()> {
        let poses = model.forward_kinematics(q);
        let all: Vec<usize> = self
            .drivers
            .iter()
            .chain(&self.dependent)
            .copied()
            .collect();
        let g = self.jacobian(model, &poses, &all);
        let gd = self.jacobian(model, &poses, &self.dependent);
        let (mut r, mut rd) = (rank(&g), rank(&gd));
        // The generic ranks: the larger at the start pose and the probe one step on.
        if let Some(q1) = probe {
            let p1 = model.forward_kinematics(q1);
            r = r.max(rank(&self.jacobian(model, &p1, &all)));
            rd = rd.max(rank(&self.jacobian(model, &p1, &self.dependent)));
        }
        let nd = self.dependent.len();
        if rd < nd {
            // Fewer drivers than the mechanism's mobility: the rest moves freely, integrated by
            // rapier with the closures as impulse joints and projected back onto the loops
            // (`free.rs`). What that path does not cover is refused.
            self.free = true;
            self.free_joints = (0..model.joints.len())
                .filter(|&j| matches!(scenario.drives[j], Drive::Effort { .. }))
                .collect();
            for &j in &self.free_joints {
                let joint = &model.joints[j];
                let at = format!("closures: free joint \"{}\"", joint.name);
                if scenario.actuators[j].is_some() {
                    return Err(Error::scenario(
                        at,
                        "has an actuator, beside a closed chain that moves freely: the constrained dynamics of free loops do not include an actuator's reflected inertia and friction yet (prescribe the joint, or drop its actuator)",
                    ));
                }
                if joint.mimic.is_some() {
                    return Err(Error::scenario(
                        at,
                        "is a free <mimic> follower, beside a closed chain that moves freely: couplings and free loops together are not supported yet (switch the mimic off with mimic = false, or prescribe the joint)",
                    ));
                }
            }
        }
        if r > rd {
            return Err(Error::scenario(
                "closures",
                format!(
                    "the prescribed joints {} over-determine the loops: the closures leave the mechanism {} degree(s) of freedom, and {} are prescribed; make {} of them passive",
                    names(model, &self.drivers),
                    all.len() - r,
                    self.drivers.len(),
                    r - rd
                ),
            ));
        }
        self.mobility = Mobility {
            constraints: self.m,
            rank: r,
            redundant: self.m - r,
            dof: all.len() - r,
            free_dof: nd - rd,
            drivers: self
                .drivers
                .iter()
                .map(|&j| model.joints[j].name.clone())
                .collect(),
            dependent: self
                .dependent
                .iter()
                .map(|&j| model.joints[j].name.clone())
                .collect(),
            indeterminate: Vec::new(),
        };
        if self.m > r {
            // At the probe pose where there is one (generic where the start may not be).
            let (poses, gd) = match probe {
                Some(q1) => {
                    let p1 = model.forward_kinematics(q1);
                    let gd1 = self.jacobian(model, &p1, &self.dependent);
                    (p1, gd1)
                }
                None => (poses, gd),
            };
            self.mobility.indeterminate = self.indeterminate(model, &poses, &gd, self.m - r);
        }
        Ok(())
    }

    /// The note of every loop joint that keeps its `<mimic>`.
    pub(crate) fn mimic_notes(&self, model: &Model) -> Vec<String> {
        self.kept_mimics
            .iter()
            .map(|k| {
                let closures: Vec<String> =
                    self.closures.iter().map(|c| format!("\"{}\"", c.name)).collect();
                format!(
                    "joint \"{}\" keeps its <mimic> of \"{}\" and is also held by the loop of closure {}: the closure carries the load and the mimic none (a mimic stands for no part of the mechanism; with both kept, how a real one would share the load is indeterminate), and the mimic's motion is checked against the loop's at every step (to {:e} m or rad); mimic = false in [joints.{}] switches it off",
                    model.joints[k.joint].name,
                    model.joints[k.leader].name,
                    closures.join(", "),
                    MIMIC_AGREEMENT,
                    model.joints[k.joint].name,
                )
            })
            .collect()
    }

    /// Checks the kept mimics against the loop's positions `q` at `t`.
    pub(crate) fn check_mimics(&self, model: &Model, q: &[f64], t: f64) -> Result<()> {
        for k in &self.kept_mimics {
            let d = (q[k.joint] - k.law.value(t)?).abs();
            if d.is_nan() || d > MIMIC_AGREEMENT {
                let joint = &model.joints[k.joint];
                return Err(Error::scenario(
                    format!("joint \"{}\"", joint.name),
                    format!(
                        "keeps its <mimic> of \"{}\", which disagrees with the loop that also holds it by {d:.3e} {} at t = {t} s: the two describe different motions; where the mimic only stands in for the loop, switch it off with mimic = false in its [joints.{}] table (then drive it or declare it passive)",
                        model.joints[k.leader].name,
                        if joint.kind.is_rotational() {
                            "rad"
                        } else {
                            "m"
                        },
                        joint.name,
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The warning an over-constrained run carries, if it is one.
    pub(crate) fn warning(&self) -> Option<String> {
        let m = &self.mobility;
        (m.redundant > 0).then(|| {
            let list = m
                .indeterminate
                .iter()
                .map(|i| format!("{} {}", i.element, i.component))
                .collect::<Vec<_>>()
                .join(", ");
            format!(
                "the loops are over-constrained: {} of their {} constraint equations are redundant, so these reaction components are statically indeterminate and the run gives one choice of them (the minimum-norm closure wrenches), not physics: {list}. The drivers' efforts and the other components are determinate. A determinate model frees the redundant directions (a planar loop of revolutes is over-constrained in 3-D by its out-of-plane directions; a 3-D four-bar with a spherical joint at one end of the coupler and a universal at the other is determinate)",
                m.redundant, m.constraints
            )
        })
    }

    /// The effort applied on a dependent joint's axis at `t` (its damping excluded).
    pub(crate) fn effort(&self, j: usize, t: f64) -> Result<f64> {
        match &self.efforts[j] {
            Some(e) => e.value(t),
            None => Ok(0.0),
        }
    }
}
