//! What a run does: how each joint is driven, which loads act, gravity, step and duration.
//!
//! A [`Scenario`] refers to a [`Model`] by joint and link indices; it holds no state.

use crate::error::{Error, Result};
use crate::model::{JointKind, Model};
use crate::motion::TimeFunction;
use crate::text::short;
use nalgebra::Vector3;

/// How one joint moves.
#[derive(Clone, Debug)]
pub enum Drive {
    /// A fixed joint: nothing to drive.
    Fixed,
    /// The joint follows `q(t)` exactly (kinematically driven); its effort is measured.
    Prescribed(TimeFunction),
    /// An effort (torque or force along the axis) is applied and the joint moves as the
    /// dynamics say, from `q0` and `v0` at t = 0.
    Effort {
        effort: TimeFunction,
        q0: f64,
        v0: f64,
    },
}

impl Drive {
    /// A short name of the drive kind.
    pub fn kind(&self) -> &'static str {
        match self {
            Drive::Fixed => "fixed",
            Drive::Prescribed(_) => "motion",
            Drive::Effort { .. } => "effort",
        }
    }
}

/// The axes in which a load's components are given.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoadAxes {
    /// World (base) axes.
    World,
    /// The axes of the link the load acts on (they turn with it).
    Link,
}

/// An external force and torque acting on a link at a point fixed in that link.
#[derive(Clone, Debug)]
pub struct Load {
    /// The link the load acts on.
    pub link: usize,
    /// Point of application, in the link frame (m).
    pub point: Vector3<f64>,
    /// Force components (N), each a function of time.
    pub force: [TimeFunction; 3],
    /// Torque components (N·m), each a function of time.
    pub torque: [TimeFunction; 3],
    /// The axes the components are given in.
    pub axes: LoadAxes,
}

impl Load {
    /// A constant force in world axes at a point of a link.
    pub fn constant_force(link: usize, point: Vector3<f64>, force: Vector3<f64>) -> Load {
        Load {
            link,
            point,
            force: [
                TimeFunction::constant(force.x),
                TimeFunction::constant(force.y),
                TimeFunction::constant(force.z),
            ],
            torque: [
                TimeFunction::constant(0.0),
                TimeFunction::constant(0.0),
                TimeFunction::constant(0.0),
            ],
            axes: LoadAxes::World,
        }
    }

    /// Force and torque at time t, in the load's own axes.
    pub fn eval(&self, t: f64) -> Result<(Vector3<f64>, Vector3<f64>)> {
        let f = Vector3::new(
            self.force[0].value(t)?,
            self.force[1].value(t)?,
            self.force[2].value(t)?,
        );
        let m = Vector3::new(
            self.torque[0].value(t)?,
            self.torque[1].value(t)?,
            self.torque[2].value(t)?,
        );
        Ok((f, m))
    }
}

/// What to do when a prescribed motion leaves a joint's `<limit>` range.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LimitPolicy {
    /// Run on, and report the excursion as a warning.
    #[default]
    Warn,
    /// Stop the run with an error at the first step outside the limits.
    Error,
}

/// A complete description of a run on a model.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// One drive per joint of the model, in the model's joint order.
    pub drives: Vec<Drive>,
    /// External loads.
    pub loads: Vec<Load>,
    /// Gravity acceleration in world axes (m/s²).
    pub gravity: Vector3<f64>,
    /// Time step (s).
    pub dt: f64,
    /// Simulated time (s); results are produced for t = 0, dt, ..., duration.
    pub duration: f64,
    /// What a prescribed motion outside the joint limits does.
    pub limit_policy: LimitPolicy,
    /// Per joint, its gearbox and motor where the scenario gives one (motor-side numbers in the
    /// sizing report; see [`crate::actuator`]). On a free joint ([`Drive::Effort`]) with an
    /// actuator, the drive's effort is the motor's torque, and the actuator's reflected inertia
    /// and friction act in the dynamics.
    pub actuators: Vec<Option<crate::actuator::Actuator>>,
}

/// The most steps a run may take (about 200 MB of per-step results if all were kept).
pub const MAX_STEPS: usize = 100_000_000;

/// The instants of a run, `t_k = k·dt`, as the decimals people write: with dt = 3e-4, step 450
/// is at 0.135 s (the double nearest 0.135), not at 450 × 3e-4 = 0.13499999999999998 s, so a
/// law or load that switches at t = 0.135 (`step(t - 0.135)`) switches at that step.
///
/// dt's shortest decimal form m·10⁻ᵉ (m a whole number) gives t_k = (k·m) / 10ᵉ: an exact
/// product and one correctly rounded division. Where dt has no such short form, or k·m leaves
/// the integers a double holds exactly, t_k = k·dt.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeGrid {
    dt: f64,
    /// (m, 10ᵉ) with dt = m / 10ᵉ, where found.
    decimal: Option<(u64, f64)>,
}

impl TimeGrid {
    /// The grid of step `dt` (s).
    pub fn new(dt: f64) -> TimeGrid {
        let decimal = (|| {
            let text = format!("{dt:e}");
            let (mantissa, exp) = text.split_once('e')?;
            let exp: i32 = exp.parse().ok()?;
            let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
            let m: u64 = format!("{int}{frac}").parse().ok()?;
            let e = frac.len() as i32 - exp;
            // 10ᵉ is exact in a double up to 10²².
            (m > 0 && (0..=22).contains(&e)).then(|| (m, 10f64.powi(e)))
        })();
        // Only where it reproduces dt itself.
        let decimal = decimal.filter(|&(m, p)| m as f64 / p == dt);
        TimeGrid { dt, decimal }
    }

    /// The time (s) of step `k`.
    #[inline]
    pub fn at(&self, k: usize) -> f64 {
        if let Some((m, p)) = self.decimal
            && let Some(km) = (k as u64).checked_mul(m)
            && km < (1u64 << 53)
        {
            return km as f64 / p;
        }
        k as f64 * self.dt
    }
}

impl Scenario {
    /// Every movable joint held at zero position, no loads, standard gravity.
    pub fn hold_still(model: &Model, dt: f64, duration: f64) -> Scenario {
        let drives = model
            .joints
            .iter()
            .map(|j| match j.kind {
                JointKind::Fixed => Drive::Fixed,
                _ => Drive::Prescribed(TimeFunction::constant(0.0)),
            })
            .collect();
        Scenario {
            drives,
            loads: Vec::new(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
            dt,
            duration,
            limit_policy: LimitPolicy::Warn,
            actuators: vec![None; model.joints.len()],
        }
    }

    /// Sets the drive of a named joint.
    pub fn set_drive(&mut self, model: &Model, joint: &str, drive: Drive) -> Result<()> {
        let j = model.require_joint(joint, "scenario drive")?;
        if model.joints[j].kind == JointKind::Fixed && !matches!(drive, Drive::Fixed) {
            return Err(Error::scenario(
                format!("drive of joint \"{joint}\""),
                "is a fixed joint: it cannot be driven",
            ));
        }
        self.drives[j] = drive;
        Ok(())
    }

    /// The number of steps after t = 0.
    pub fn num_steps(&self) -> usize {
        (self.duration / self.dt).round() as usize
    }

    /// Checks the scenario against the model: sizes, names, time settings.
    pub fn validate(&self, model: &Model) -> Result<()> {
        if self.drives.len() != model.joints.len() {
            return Err(Error::scenario(
                "scenario",
                format!(
                    "has {} drives for a robot with {} joints",
                    self.drives.len(),
                    model.joints.len()
                ),
            ));
        }
        // A <mimic> pair is one degree of freedom: both prescribed (the follower along the
        // leader's law), or both free (held together by a coupling), starting consistently.
        for (j, joint) in model.joints.iter().enumerate() {
            let Some(m) = joint.mimic else { continue };
            let leader = &model.joints[m.leader].name;
            let ctx = format!("joint \"{}\"", joint.name);
            match (&self.drives[m.leader], &self.drives[j]) {
                (Drive::Prescribed(_), Drive::Prescribed(_)) => {}
                (Drive::Effort { q0: ql, v0: vl, .. }, Drive::Effort { q0: qf, v0: vf, .. }) => {
                    let (q, v) = (m.multiplier * ql + m.offset, m.multiplier * vl);
                    let tol = |x: f64| 1e-9 * (1.0 + x.abs());
                    if (qf - q).abs() > tol(q) || (vf - v).abs() > tol(v) {
                        return Err(Error::scenario(
                            ctx,
                            format!(
                                "mimics joint \"{leader}\" (q = {} q_leader + {}) but starts at q0 = {} {u}, v0 = {} {u}/s instead of {} {u}, {} {u}/s",
                                short(m.multiplier),
                                short(m.offset),
                                short(*qf),
                                short(*vf),
                                short(q),
                                short(v),
                                u = if joint.kind.is_rotational() {
                                    "rad"
                                } else {
                                    "m"
                                },
                            ),
                        ));
                    }
                }
                (lead, follow) => {
                    return Err(Error::scenario(
                        ctx,
                        format!(
                            "mimics joint \"{leader}\", so both must be prescribed or both free; the leader is {} and the follower {}",
                            lead.kind(),
                            follow.kind()
                        ),
                    ));
                }
            }
        }
        if !self.dt.is_finite() || self.dt <= 0.0 {
            return Err(Error::scenario(
                "dt",
                format!(
                    "the time step must be a positive number of seconds, got {}",
                    self.dt
                ),
            ));
        }
        // A duration of 0 is one instant, the initial one (the library's inverse dynamics at a
        // state); the command line and scenario files ask for a positive duration.
        if !self.duration.is_finite() || self.duration < 0.0 {
            return Err(Error::scenario(
                "duration",
                format!(
                    "must be a non-negative number of seconds, got {}",
                    self.duration
                ),
            ));
        }
        if self.dt > self.duration && self.duration > 0.0 {
            return Err(Error::scenario(
                "dt",
                format!(
                    "the time step {} s is longer than the duration {} s",
                    self.dt, self.duration
                ),
            ));
        }
        let steps = self.duration / self.dt;
        if steps > MAX_STEPS as f64 {
            return Err(Error::scenario(
                "duration / dt",
                format!("{steps:.3e} steps exceed the limit of {MAX_STEPS:e} steps of one run"),
            ));
        }
        let n = steps.round();
        if (steps - n).abs() > 1e-6 * n.max(1.0) {
            return Err(Error::scenario(
                "duration",
                format!(
                    "{} s is not a whole number of steps of {} s",
                    self.duration, self.dt
                ),
            ));
        }
        if !self.gravity.iter().all(|g| g.is_finite()) {
            return Err(Error::scenario("gravity", "has a non-finite component"));
        }
        for (j, d) in self.drives.iter().enumerate() {
            let joint = &model.joints[j];
            let ok = match d {
                Drive::Fixed => joint.kind == JointKind::Fixed,
                _ => joint.kind != JointKind::Fixed,
            };
            if !ok {
                return Err(Error::scenario(
                    format!("drive of joint \"{}\"", joint.name),
                    format!(
                        "a {} joint cannot have a \"{}\" drive",
                        joint.kind.as_str(),
                        d.kind()
                    ),
                ));
            }
            if let Drive::Effort { q0, v0, .. } = d {
                if !q0.is_finite() || !v0.is_finite() {
                    return Err(Error::scenario(
                        format!("initial state of joint \"{}\"", joint.name),
                        "is not finite",
                    ));
                }
                // A free joint stops at its limits, so it must start between them.
                if let Some(l) = joint.limit {
                    let tol = 1e-12 * (1.0 + l.lower.abs().max(l.upper.abs()));
                    if *q0 < l.lower - tol || *q0 > l.upper + tol {
                        return Err(Error::scenario(
                            format!("initial state of joint \"{}\"", joint.name),
                            format!(
                                "q0 = {q0} lies outside its limits [{}, {}], where its joint stops would hold it",
                                l.lower, l.upper
                            ),
                        ));
                    }
                }
                // A negative principal moment beyond a free joint makes its mass matrix
                // indefinite: its forward dynamics mean nothing.
                if let Some((link, d)) = negative_inertia_beyond(model, joint.child) {
                    return Err(Error::scenario(
                        format!("drive of joint \"{}\"", joint.name),
                        format!(
                            "the joint is free, and it carries link \"{}\", whose inertia tensor has a negative principal moment ({:.4e} kg·m²): its motion has no meaning; load the robot with --repair-inertia (repair_inertia = true) to replace the tensor by the nearest physical one",
                            model.links[link].name,
                            d.moments()[0]
                        ),
                    ));
                }
                let child = &model.links[joint.child];
                if subtree_mass(model, joint.child) == 0.0 {
                    return Err(Error::scenario(
                        format!("drive of joint \"{}\"", joint.name),
                        format!(
                            "an effort-driven joint must move some mass, but link \"{}\" and everything beyond it are massless",
                            child.name
                        ),
                    ));
                }
            }
        }
        for (k, l) in self.loads.iter().enumerate() {
            if l.link >= model.links.len() {
                return Err(Error::scenario(
                    format!("load #{}", k + 1),
                    "names a link outside the model",
                ));
            }
            if !l.point.iter().all(|v| v.is_finite()) {
                return Err(Error::scenario(
                    format!("load #{}", k + 1),
                    "has a non-finite point",
                ));
            }
        }
        Ok(())
    }
}

/// The first link at or beyond `link` whose inertia tensor has a negative principal moment.
fn negative_inertia_beyond(model: &Model, link: usize) -> Option<(usize, crate::inertia::Defect)> {
    let l = &model.links[link];
    if l.mass > 0.0
        && let Some(d @ crate::inertia::Defect::Negative { .. }) =
            crate::inertia::defect(&l.inertia)
    {
        return Some((link, d));
    }
    l.child_joints
        .iter()
        .find_map(|j| negative_inertia_beyond(model, model.joints[*j].child))
}

/// Total mass of a link and all links beyond it.
pub fn subtree_mass(model: &Model, link: usize) -> f64 {
    let l = &model.links[link];
    l.mass
        + l.child_joints
            .iter()
            .map(|j| subtree_mass(model, model.joints[*j].child))
            .sum::<f64>()
}

#[cfg(test)]
mod time_grid_tests {
    use super::TimeGrid;

    /// The instants are the decimals people write, where dt has a short decimal form.
    #[test]
    fn instants_are_the_decimals_written() {
        assert_eq!(TimeGrid::new(3e-4).at(450), 0.135);
        assert_ne!(450.0 * 3e-4, 0.135, "the product is not the decimal");
        assert_eq!(TimeGrid::new(0.1).at(3), 0.3);
        assert_eq!(TimeGrid::new(1e-3).at(9), 0.009);
        assert_eq!(TimeGrid::new(1e-4).at(5000), 0.5);
        assert_eq!(TimeGrid::new(2.5e-3).at(7), 0.0175);
        assert_eq!(TimeGrid::new(2.0).at(3), 6.0);
        // No short decimal form: k·dt.
        let third = 1.0 / 3.0;
        assert_eq!(TimeGrid::new(third).at(7), 7.0 * third);
        // Every instant is within rounding of k·dt.
        let g = TimeGrid::new(7e-4);
        for k in 0..100_000 {
            let (a, b) = (g.at(k), k as f64 * 7e-4);
            assert!((a - b).abs() <= 4.0 * f64::EPSILON * b, "{k}: {a} {b}");
        }
    }
}
