//! Closed kinematic chains: the loops a scenario's [`Closure`]s make on the URDF's tree.
//!
//! Cut each loop at its closure and the robot is a tree with coordinates q; the closure becomes
//! m constraint equations φ(q) = 0 ([`kinematics`]). The tree joints on a loop are the loop's
//! **drivers** (prescribed) and its **dependent** joints (declared passive): the drivers' laws
//! and the closures fix the dependent joints' motion.
//!
//! * **Positions.** Newton on φ = 0 in the dependent coordinates, from the previous step's
//!   solution (its Taylor step to the new instant), to |φ| ≤ 1e-12 (m or rad); at t = 0 from
//!   the start pose (the URDF's zero pose and the passive joints' `q0`), which chooses the
//!   assembly branch (elbow up or down): the branch Newton reaches from there.
//! * **Velocities and accelerations** exactly: G_d q̇_d = −G_p q̇_p and G_d q̈_d = −γ, with G the
//!   velocity rows and γ the rest of their time derivative (`kinematics`), by a
//!   least-squares solve that is exact where the rows are consistent.
//! * **Loads** ([`loads`]): with the motion known, the tree's Newton–Euler pass gives each
//!   dependent joint's axial load Q_d without the closures; the closures' wrenches λ must
//!   make it what acts on those joints (their damping), `G_dᵀ λ = Q_d − τ_d`, and a second
//!   pass with λ on both links of each closure gives every joint's wrench. The drivers'
//!   actuations follow from that pass.
//!
//! **Mobility** ([`Mobility`]) is read from the ranks of G and G_d at the assembled start pose.
//! Where G has fewer independent rows than constraints (a planar four-bar of four revolutes in
//! 3-D has 3 too many), the loads along the redundant directions are statically indeterminate:
//! λ is the minimum-norm solution (components in N and N·m alike), the components that depend
//! on that choice are named, and only the rest is physics.

pub(super) mod kinematics;
pub(super) mod loads;

use crate::drive::closure::Closure;
use crate::drive::motion::TimeFunction;
use crate::drive::scenario::{Drive, Scenario};
use crate::error::{Error, Result};
use crate::model::{JointKind, Model};
use kinematics::{Frames, Row};
use nalgebra::{DMatrix, DVector, Isometry3, Vector3};

/// The position tolerance of the loop equations (m for forces' rows, rad for moments').
pub const POSITION_TOLERANCE: f64 = 1e-12;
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
    /// The mechanism's degrees of freedom on its loops: loop joints − rank (equal to the
    /// drivers' number, or the run is refused).
    pub dof: usize,
    /// The prescribed joints on the loops.
    pub drivers: Vec<String>,
    /// The passive joints the loops fix.
    pub dependent: Vec<String>,
    /// The statically indeterminate reaction components.
    pub indeterminate: Vec<Indeterminate>,
}

/// The loops of a run: the closures, which joints drive and follow, and the per-instant solve.
pub(crate) struct Loops {
    pub(crate) closures: Vec<Closure>,
    rows: Vec<Vec<Row>>,
    m: usize,
    on_path: Vec<Vec<bool>>,
    pub(crate) drivers: Vec<usize>,
    pub(crate) dependent: Vec<usize>,
    pub(crate) is_dependent: Vec<bool>,
    /// The dependent joints' applied efforts (a passive joint's is zero).
    efforts: Vec<Option<TimeFunction>>,
    pub(crate) mobility: Mobility,
    /// The dependent joints' state at the current instant (indexed by joint).
    pub(crate) q: Vec<f64>,
    pub(crate) qd: Vec<f64>,
    pub(crate) qdd: Vec<f64>,
    /// The dependent joints' positions at the next instant.
    pub(crate) q_next: Vec<f64>,
    /// The dependent joints' accelerations at the previous instant (the predictor's jerk).
    pub(crate) qdd_prev: Vec<f64>,
    /// The largest |φ| after the last position solve (for the next instant).
    pub(crate) residual: f64,
    /// The largest |φ| at the current instant.
    pub(crate) residual_now: f64,
    /// G_d at the current instant, as its thin QR factors (Q: m × n_d, R: n_d × n_d).
    factor: Option<Factor>,
    /// Work space: link poses of the Newton iterations, link motions of the rates, and the
    /// joints' positions, velocities and accelerations of the step's solve.
    poses: Vec<Isometry3<f64>>,
    phi: DVector<f64>,
    saved: Vec<f64>,
    gamma: Vec<f64>,
    /// The passive joints, then the drivers: the columns of G.
    loop_joints: Vec<usize>,
    motions: Vec<crate::dynamics::wrench::LinkMotion>,
    pub(crate) work: (Vec<f64>, Vec<f64>, Vec<f64>),
}

fn names(model: &Model, js: &[usize]) -> String {
    js.iter()
        .map(|&j| format!("\"{}\"", model.joints[j].name))
        .collect::<Vec<_>>()
        .join(", ")
}

/// G_d = Q R (thin QR): least squares in the dependent rates, and the minimum-norm closure
/// wrenches, from one factorisation. Where G_d has full column rank (the loops fix every
/// passive joint), both are exact for consistent rows.
pub(super) struct Factor {
    q: DMatrix<f64>,
    r: DMatrix<f64>,
}

impl Factor {
    fn new(gd: DMatrix<f64>) -> Factor {
        let qr = gd.qr();
        Factor {
            q: qr.q(),
            r: qr.r(),
        }
    }

    /// The ratio of R's smallest to its largest diagonal entry (0 where G_d loses rank).
    fn conditioning(&self) -> f64 {
        let d = self.r.diagonal().map(f64::abs);
        if d.is_empty() {
            return 1.0;
        }
        d.min() / d.max().max(1e-300)
    }

    /// The x minimising |G_d x − rhs|.
    fn least_squares(&self, rhs: &DVector<f64>) -> Option<DVector<f64>> {
        self.r.solve_upper_triangular(&self.q.tr_mul(rhs))
    }

    /// The minimum-norm λ with G_dᵀ λ = b: λ = Q R⁻ᵀ b.
    pub(super) fn min_norm(&self, b: &DVector<f64>) -> Option<DVector<f64>> {
        self.r.tr_solve_upper_triangular(b).map(|y| &self.q * y)
    }
}

/// Link poses at `q` into `out` (the model's forward kinematics without allocating).
fn poses_into(model: &Model, q: &[f64], out: &mut Vec<Isometry3<f64>>) {
    out.clear();
    out.resize(model.links.len(), Isometry3::identity());
    for (j, joint) in model.joints.iter().enumerate() {
        out[joint.child] = out[joint.parent] * joint.child_in_parent(q[j]);
    }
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
        let mut efforts = vec![None; nj];
        for j in (0..nj).filter(|&j| on_loop[j]) {
            let joint = &model.joints[j];
            let at = format!("closures: loop joint \"{}\"", joint.name);
            if joint.mimic.is_some() {
                return Err(Error::scenario(
                    at,
                    "is a <mimic> follower, and the loop's closure and the mimic would both hold it: where the mimic only stands in for the loop, switch it off with mimic = false in its [joints.NAME] table (then drive it or declare it passive); closures through mimic joints are not supported otherwise",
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
            is_dependent,
            efforts,
            mobility: Mobility::default(),
            q: vec![0.0; nj],
            qd: vec![0.0; nj],
            qdd: vec![0.0; nj],
            q_next: vec![0.0; nj],
            qdd_prev: vec![0.0; nj],
            residual: 0.0,
            residual_now: 0.0,
            factor: None,
            poses: Vec::new(),
            phi: DVector::zeros(0),
            saved: Vec::new(),
            gamma: Vec::new(),
            loop_joints: Vec::new(),
            motions: Vec::new(),
            work: Default::default(),
        };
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
        loops.analyse(model, q, probe.as_deref())?;
        for &j in &loops.dependent {
            loops.q[j] = q[j];
        }
        Ok(Some(loops))
    }

    /// Every row's residual φ at `poses`.
    fn residuals(&self, poses: &[Isometry3<f64>], out: &mut DVector<f64>) {
        let mut k = 0;
        for (c, rows) in self.closures.iter().zip(&self.rows) {
            let n = rows.len();
            Frames::at(c, poses).residuals(c, rows, &mut out.as_mut_slice()[k..k + n]);
            k += n;
        }
    }

    /// The velocity rows' columns for `joints` at `poses` (m × joints.len()).
    fn jacobian(&self, model: &Model, poses: &[Isometry3<f64>], joints: &[usize]) -> DMatrix<f64> {
        let mut g = DMatrix::zeros(self.m, joints.len());
        let mut k = 0;
        for (c, rows) in self.closures.iter().zip(&self.rows) {
            let f = Frames::at(c, poses);
            let p = f.p();
            // A closure has at most six rows: their world directions, once per closure.
            let mut dirs = [Vector3::zeros(); 6];
            for (d, &row) in dirs.iter_mut().zip(rows) {
                *d = f.direction(c, row);
            }
            for (col, &j) in joints.iter().enumerate() {
                let (w, v) = kinematics::unit_twist(model, &self.on_path, poses, c, j, &p);
                for (i, &row) in rows.iter().enumerate() {
                    g[(k + i, col)] = match row {
                        Row::Force(_) => dirs[i].dot(&v),
                        _ => dirs[i].dot(&w),
                    };
                }
            }
            k += rows.len();
        }
        g
    }

    /// Newton on φ = 0 in the dependent coordinates of `q`; the largest |φ| reached and the
    /// iterations taken. With `quasi`, the iterations start with the last instant's factored
    /// G_d (an O(dt) older Jacobian: linear convergence at a rate of about dt times the loop's
    /// angular speed) and refactor only where a step gains less than tenfold.
    fn solve_positions(&mut self, model: &Model, q: &mut [f64], quasi: bool) -> (f64, usize) {
        // Newton is taken on past the tolerance until the residual is at rounding (POLISHED)
        // or stops falling, so that what the tolerance admits is not left in the positions;
        // the previous iterate is kept if a step made things worse.
        const POLISHED: f64 = 1e-15;
        let mut phi = std::mem::take(&mut self.phi);
        phi.resize_vertically_mut(self.m, 0.0);
        // The last iterate's residual, and its passive coordinates (in `saved`).
        let mut prev: Option<f64> = None;
        let mut saved = std::mem::take(&mut self.saved);
        let mut poses = std::mem::take(&mut self.poses);
        let mut fresh = !quasi || self.factor.is_none();
        // A factor of this solve's own, once it refactors (the instant's factor in
        // `self.factor` stays for the loads).
        let mut own: Option<Factor> = None;
        let mut outcome = (f64::INFINITY, MAX_NEWTON);
        for it in 0..=MAX_NEWTON {
            poses_into(model, q, &mut poses);
            self.residuals(&poses, &mut phi);
            let res = phi.amax();
            if !res.is_finite() {
                outcome = (f64::INFINITY, it);
                break;
            }
            if let Some(p) = prev {
                if p <= POSITION_TOLERANCE && res >= 0.5 * p {
                    outcome = if res > p {
                        for (&j, &x) in self.dependent.iter().zip(&saved) {
                            q[j] = x;
                        }
                        (p, it)
                    } else {
                        (res, it)
                    };
                    break;
                }
                // The old Jacobian converges too slowly here: refactor from now on.
                if !fresh && res > 0.1 * p {
                    fresh = true;
                }
            }
            if res <= POLISHED || it == MAX_NEWTON {
                outcome = (res, it);
                break;
            }
            if fresh {
                let g = self.jacobian(model, &poses, &self.dependent);
                own = Some(Factor::new(g));
            }
            let factor = if fresh {
                own.as_ref()
            } else {
                self.factor.as_ref()
            };
            let Some(step) = factor.and_then(|f| f.least_squares(&phi)) else {
                outcome = (res, it);
                break;
            };
            if step.iter().any(|x| !x.is_finite()) {
                outcome = (res, it);
                break;
            }
            prev = Some(res);
            saved.clear();
            saved.extend(self.dependent.iter().map(|&j| q[j]));
            for (i, &j) in self.dependent.iter().enumerate() {
                q[j] -= step[i];
            }
            // Assembling (no previous instant to start near): a step that does not lower the
            // residual is halved until it does, so that a start pose near a singular one (a
            // stretched linkage: a Jacobian of nearly lower rank, a huge step) still reaches an
            // assembly. Along a run the guess is within O(dt⁴) and full steps are taken.
            if !quasi {
                let mut scale = 1.0;
                for _ in 0..40 {
                    poses_into(model, q, &mut poses);
                    self.residuals(&poses, &mut phi);
                    let trial = phi.amax();
                    if trial.is_finite() && trial < res {
                        break;
                    }
                    scale *= 0.5;
                    for ((i, &j), &x) in self.dependent.iter().enumerate().zip(&saved) {
                        q[j] = x - scale * step[i];
                    }
                }
            }
        }
        self.poses = poses;
        self.phi = phi;
        self.saved = saved;
        outcome
    }

    /// The ranks at the assembled start pose: the mobility, refusals, the redundancy.
    fn analyse(&mut self, model: &Model, q: &[f64], probe: Option<&[f64]>) -> Result<()> {
        let poses = model.forward_kinematics(q);
        let all: Vec<usize> = self
            .drivers
            .iter()
            .chain(&self.dependent)
            .copied()
            .collect();
        let rank = |g: &DMatrix<f64>| {
            if g.ncols() == 0 || g.nrows() == 0 {
                return 0;
            }
            let s = g.clone().svd(false, false).singular_values;
            let top = s.max();
            s.iter()
                .filter(|&&x| x > RANK_TOLERANCE * top.max(1e-300))
                .count()
        };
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
            return Err(Error::scenario(
                "closures",
                format!(
                    "the loops leave {} degree(s) of freedom to the passive joints {} (loop joints {}, independent constraints {r}, drivers {}): closed chains that move freely are not supported yet; prescribe {} more of the loop's joints",
                    nd - rd,
                    names(model, &self.dependent),
                    all.len(),
                    self.drivers.len(),
                    nd - rd
                ),
            ));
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

    /// The dependent joints' velocities and accelerations at the instant of `poses`, from
    /// every other joint's `qd`, `qdd` (written into `qd`, `qdd`); an error at a singular pose.
    pub(crate) fn rates(
        &mut self,
        model: &Model,
        poses: &[Isometry3<f64>],
        qd: &mut [f64],
        qdd: &mut [f64],
        t: f64,
    ) -> Result<()> {
        let nd = self.dependent.len();
        let g = self.jacobian(model, poses, &self.loop_joints);
        let factor = Factor::new(g.columns(0, nd).into_owned());
        let cond = factor.conditioning();
        if cond.is_nan() || cond <= 1e-8 {
            return Err(Error::scenario(
                "closures",
                format!(
                    "the mechanism reaches a singular pose at t = {t} s (a dead centre or toggle: the drivers lose control of the passive joints {}; the loop Jacobian's conditioning is {cond:.3e})",
                    names(model, &self.dependent),
                ),
            ));
        }
        let vp = DVector::from_iterator(self.drivers.len(), self.drivers.iter().map(|&j| qd[j]));
        let rhs = -(g.columns(nd, self.drivers.len()) * vp);
        let vd = factor
            .least_squares(&rhs)
            .ok_or_else(|| Error::scenario("closures", "the loop's rate solve failed"))?;
        // The rows must be consistent: drivers the loops do not allow leave a residual the
        // passive joints cannot take (the ranks at the start pose may hide it).
        let left = (&factor.q * (&factor.r * &vd) - &rhs).amax();
        if left > 1e-9 * rhs.amax().max(1e-300) && left > 1e-12 {
            return Err(Error::scenario(
                "closures",
                format!(
                    "at t = {t} s the prescribed joints {} move the loops in a way the closures do not allow (a velocity residual of {left:.3e} that the passive joints {} cannot take): the drivers over-determine the mechanism here, though not at its start pose; make some of them passive",
                    names(model, &self.drivers),
                    names(model, &self.dependent)
                ),
            ));
        }
        for (i, &j) in self.dependent.iter().enumerate() {
            qd[j] = vd[i];
            qdd[j] = 0.0;
        }
        // γ: the rows' time derivative with the dependent accelerations at zero.
        let mut motions = std::mem::take(&mut self.motions);
        crate::dynamics::wrench::link_motions(model, poses, qd, qdd, &mut motions);
        let mut gamma = std::mem::take(&mut self.gamma);
        gamma.clear();
        for (c, rows) in self.closures.iter().zip(&self.rows) {
            let f = Frames::at(c, poses);
            let p = f.p();
            let (mut w_rel, mut v_rel) = (Vector3::zeros(), Vector3::zeros());
            for (j, joint) in model.joints.iter().enumerate() {
                if joint.kind != JointKind::Fixed {
                    let (w, v) = kinematics::unit_twist(model, &self.on_path, poses, c, j, &p);
                    w_rel += w * qd[j];
                    v_rel += v * qd[j];
                }
            }
            kinematics::psi_dot(c, rows, &f, poses, &motions, (w_rel, v_rel), &mut gamma);
        }
        self.motions = motions;
        let rhs = -DVector::from_column_slice(&gamma);
        self.gamma = gamma;
        let ad = factor
            .least_squares(&rhs)
            .ok_or_else(|| Error::scenario("closures", "the loop's acceleration solve failed"))?;
        for (i, &j) in self.dependent.iter().enumerate() {
            qdd[j] = ad[i];
        }
        for &j in &self.dependent {
            self.qd[j] = qd[j];
            self.qdd[j] = qdd[j];
        }
        self.factor = Some(factor);
        Ok(())
    }

    /// The dependent joints' positions at the next instant, solved from `q` (every joint's
    /// position there, the dependent ones' Taylor guesses), into `q_next`; an error naming the
    /// instant where Newton does not converge.
    pub(crate) fn advance_positions(&mut self, model: &Model, q: &mut [f64], t: f64) -> Result<()> {
        let (res, iters) = self.solve_positions(model, q, true);
        if res.is_nan() || res > POSITION_TOLERANCE {
            return Err(Error::scenario(
                "closures",
                format!(
                    "the loop equations do not converge at t = {t} s (residual {res:.3e} after {iters} Newton steps): the mechanism cannot follow its drivers there (a limit of its workspace, a dead centre or toggle of the passive joints {}, drivers the loops do not allow away from the start pose, where a singular pose can hide it, or a step too long for the motion); the loop Jacobian's conditioning one step before was {:.3e} (it falls towards 0 at a singular pose)",
                    names(model, &self.dependent),
                    self.factor.as_ref().map_or(f64::NAN, Factor::conditioning)
                ),
            ));
        }
        self.residual = res;
        for &j in &self.dependent {
            self.q_next[j] = q[j];
        }
        Ok(())
    }

    /// The effort applied on a dependent joint's axis at `t` (its damping excluded).
    pub(crate) fn effort(&self, j: usize, t: f64) -> Result<f64> {
        match &self.efforts[j] {
            Some(e) => e.value(t),
            None => Ok(0.0),
        }
    }
}
