//! The grid of a sweep: what each swept parameter changes ([`Parameter`], [`Vary`]), the
//! sweep itself ([`Sweep`]) with its full Cartesian grid of parameter values, the model and
//! scenario of one grid point ([`Sweep::instance`]), and the deterministic slices of the grid
//! that sharded sweeps run ([`Shard`]). It uses no other file of the sweep layer.

use crate::drive::scenario::{Drive, Scenario};
use crate::error::{Error, Result};
use crate::model::Model;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// What one swept parameter changes.
#[derive(Clone, Debug, PartialEq)]
pub enum Parameter {
    /// A point mass (kg) at `point` (link frame) added to `link`.
    Payload {
        /// The link's index in [`Model::links`].
        link: usize,
        /// Where the mass sits, in the link frame (m).
        point: Vector3<f64>,
    },
    /// Every motion law and load runs `k` times slower; the duration is `k` times longer.
    TimeScale,
    /// Load `load` (or every load) multiplied by the value.
    LoadScale {
        /// The load's index in [`Scenario::loads`], or `None` for every load.
        load: Option<usize>,
    },
    /// The mass (kg) of `link`, its inertia scaled in proportion.
    LinkMass {
        /// The link's index in [`Model::links`].
        link: usize,
    },
    /// Component `axis` (0, 1, 2) of joint `joint`'s origin translation set to the value (m).
    JointOrigin {
        /// The joint's index in [`Model::joints`].
        joint: usize,
        /// The component of the origin translation, in the parent link frame: 0 = x, 1 = y, 2 = z.
        axis: usize,
    },
    /// The same component moved by the value (m) from the URDF's.
    JointOffset {
        /// The joint's index in [`Model::joints`].
        joint: usize,
        /// The component of the origin translation, in the parent link frame: 0 = x, 1 = y, 2 = z.
        axis: usize,
    },
    /// The gear ratio of the joint's actuator (the base scenario gives the actuator).
    GearRatio {
        /// The joint's index in [`Model::joints`] (and in [`Scenario::actuators`]).
        joint: usize,
    },
    /// The joint's actuator from a catalogue entry: value k (0, 1, …) gives the joint the k-th
    /// of `entries`, each the entry's name and the actuator it gives the joint (the base
    /// scenario's own actuator keys over the entry's, as [`ScenarioFile::actuator_from`](crate::run::scenario_file::ScenarioFile::actuator_from)
    /// resolves them). It is applied before a `gear_ratio` of the same joint, whatever the
    /// tables' order, so the two combine.
    Motor {
        /// The joint's index in [`Model::joints`] (and in [`Scenario::actuators`]).
        joint: usize,
        /// The catalogue entries a value picks from: each the entry's name and its actuator.
        entries: Vec<(String, crate::drive::actuator::Actuator)>,
    },
}

/// One swept parameter and its values.
#[derive(Clone, Debug)]
pub struct Vary {
    /// The column name, e.g. `payload(member3)`.
    pub name: String,
    /// What the parameter changes.
    pub parameter: Parameter,
    /// The values it takes over the grid, in the parameter's unit (kg, m, a ratio, or a catalogue position).
    pub values: Vec<f64>,
}

/// A sweep: a base model and scenario, and the parameters to vary over a full grid.
pub struct Sweep {
    /// The base model every run starts from.
    pub model: Arc<Model>,
    /// The base scenario every run starts from.
    pub scenario: Scenario,
    /// The swept parameters; the grid is the Cartesian product of their values.
    pub vary: Vec<Vary>,
    /// Compare every run with its reference (closed form or Newton–Euler).
    pub check_reference: bool,
    /// Where the sweep came from, for messages.
    pub source: String,
}
/// The K-th of N deterministic, balanced slices of a sweep's grid, 1 ≤ K ≤ N: the grid points
/// whose index i has i mod N = K − 1. Every point is in exactly one slice, the slices' sizes
/// differ by at most one, and each takes points from all over the grid, so the slow corners of
/// a grid (the longest time scales, say) are spread over the slices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// Which slice, 1 ≤ K ≤ N.
    pub k: usize,
    /// How many slices the grid is cut into.
    pub n: usize,
}

impl Shard {
    /// Reads `K/N` (as `--shard` takes it).
    pub fn parse(text: &str) -> Result<Shard> {
        let bad = |why: &str| {
            Error::scenario(
                "--shard",
                format!(
                    "{text:?} {why}: give K/N with 1 <= K <= N, e.g. --shard 3/8 for the third of eight slices"
                ),
            )
        };
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| bad("is not of the form K/N"))?;
        let (k, n): (usize, usize) = (
            k.trim()
                .parse()
                .map_err(|_| bad("does not start with a whole number K"))?,
            n.trim()
                .parse()
                .map_err(|_| bad("does not end with a whole number N"))?,
        );
        if n == 0 || k == 0 || k > n {
            return Err(bad("is out of range"));
        }
        Ok(Shard { k, n })
    }

    /// True if grid point `index` is in this slice.
    pub fn holds(&self, index: usize) -> bool {
        index % self.n == self.k - 1
    }
}
/// The names a `[[vary]]` table's `parameter` key takes, one per [`Parameter`] variant (the
/// sweep file reads each into its variant; any other name is refused with this list).
pub const PARAMETERS: [&str; 8] = [
    "payload",
    "time_scale",
    "load_scale",
    "link_mass",
    "joint_origin",
    "joint_offset",
    "gear_ratio",
    "motor",
];

/// The largest grid a sweep runs.
pub const MAX_RUNS: usize = 1_000_000;

impl Sweep {
    /// A sweep of an existing model and scenario (for library users). The parameters are
    /// checked as a sweep file's are: indices in range, values present and finite, time
    /// scaling only of prescribed motion.
    pub fn from_parts(
        model: Model,
        scenario: Scenario,
        vary: Vec<Vary>,
        check_reference: bool,
    ) -> Result<Sweep> {
        if vary.is_empty() {
            return Err(Error::scenario("sweep", "nothing to vary"));
        }
        for v in &vary {
            let ctx = format!("sweep parameter {}", v.name);
            if v.values.is_empty() {
                return Err(Error::scenario(&ctx, "has no values"));
            }
            if let Some(x) = v.values.iter().find(|x| !x.is_finite()) {
                return Err(Error::scenario(&ctx, format!("value {x} is not finite")));
            }
            let ok = match &v.parameter {
                Parameter::Payload { link, point } => {
                    *link < model.links.len() && point.iter().all(|x| x.is_finite())
                }
                Parameter::LinkMass { link } => {
                    *link < model.links.len() && model.links[*link].mass > 0.0
                }
                Parameter::JointOrigin { joint, axis } | Parameter::JointOffset { joint, axis } => {
                    *joint < model.joints.len() && *axis < 3
                }
                Parameter::LoadScale { load } => load.is_none_or(|l| l < scenario.loads.len()),
                Parameter::GearRatio { joint } => {
                    scenario.actuators.get(*joint).is_some_and(|a| a.is_some())
                }
                // Each value names one of the entries by its position.
                Parameter::Motor { joint, entries } => {
                    scenario.actuators.get(*joint).is_some_and(|a| a.is_some())
                        && v.values
                            .iter()
                            .all(|x| *x >= 0.0 && x.fract() == 0.0 && (*x as usize) < entries.len())
                        && entries.iter().all(|(n, a)| a.validate(n).is_ok())
                }
                Parameter::TimeScale => {
                    // A loop's passive joints follow the drivers: the same path, scaled.
                    let on_loops = crate::drive::closure::on_loops(&model, &scenario.closures);
                    !scenario
                        .drives
                        .iter()
                        .enumerate()
                        .any(|(j, d)| !on_loops[j] && matches!(d, Drive::Effort { .. }))
                }
            };
            if !ok {
                return Err(Error::scenario(
                    &ctx,
                    format!(
                        "{:?} does not apply to this model and scenario (an index out of range, a massless link, a time scale with effort-driven joints, a gear ratio or motor of a joint without an actuator, or a motor value that is not an entry's position)",
                        v.parameter
                    ),
                ));
            }
        }
        Ok(Sweep {
            model: Arc::new(model),
            scenario,
            vary,
            check_reference,
            source: "sweep".into(),
        })
    }

    /// The number of runs in the grid.
    pub fn len(&self) -> usize {
        self.vary.iter().map(|v| v.values.len()).product()
    }

    /// True if the grid is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The parameter values of run `index` (the first parameter varies slowest).
    pub fn values_at(&self, index: usize) -> Vec<f64> {
        let mut rest = index;
        let mut out = vec![0.0; self.vary.len()];
        for (k, v) in self.vary.iter().enumerate().rev() {
            out[k] = v.values[rest % v.values.len()];
            rest /= v.values.len();
        }
        out
    }

    /// Per parameter, the name value `values[k]` stands for where parameter k's values are
    /// names (a `motor`'s catalogue entry), else `None`; empty when no parameter has names.
    pub fn labels_at(&self, values: &[f64]) -> Vec<Option<String>> {
        if !self
            .vary
            .iter()
            .any(|v| matches!(v.parameter, Parameter::Motor { .. }))
        {
            return Vec::new();
        }
        self.vary
            .iter()
            .zip(values)
            .map(|(v, x)| match &v.parameter {
                Parameter::Motor { entries, .. } => entry_at(entries, *x).map(|e| e.0.clone()),
                _ => None,
            })
            .collect()
    }

    /// The model and scenario of one run. A link's mass is set (`link_mass`) before payloads
    /// are added to it, and a joint's actuator taken from its `motor` entry before its
    /// `gear_ratio` is set, whatever the order of the `[[vary]]` tables.
    pub fn instance(&self, values: &[f64]) -> Result<(Model, Scenario)> {
        let mut model = (*self.model).clone();
        let mut s = self.scenario.clone();
        let mut order: Vec<usize> = (0..self.vary.len()).collect();
        order.sort_by_key(|&k| {
            !matches!(
                self.vary[k].parameter,
                Parameter::LinkMass { .. } | Parameter::Motor { .. }
            )
        });
        let labels = self.labels_at(values);
        let shown = |k: usize| match labels.get(k) {
            Some(Some(name)) => name.clone(),
            _ => short(values[k]),
        };
        let at = || {
            self.vary
                .iter()
                .enumerate()
                .map(|(k, v)| format!("{} = {}", v.name, shown(k)))
                .collect::<Vec<_>>()
                .join(", ")
        };
        for k in order {
            let (v, x) = (&self.vary[k], values[k]);
            let ctx = format!("{} = {}", v.name, shown(k));
            match &v.parameter {
                Parameter::Payload { link, point } => {
                    if x < 0.0 {
                        return Err(Error::scenario(ctx, "a payload mass must not be negative"));
                    }
                    add_point_mass(&mut model.links[*link], x, point);
                }
                Parameter::LinkMass { link } => {
                    if x <= 0.0 {
                        return Err(Error::scenario(ctx, "a link mass must be positive"));
                    }
                    let l = &mut model.links[*link];
                    let ratio = x / l.mass;
                    l.inertia *= ratio;
                    l.mass = x;
                }
                Parameter::JointOrigin { joint, axis } => {
                    model.joints[*joint].origin.translation.vector[*axis] = x;
                }
                Parameter::JointOffset { joint, axis } => {
                    model.joints[*joint].origin.translation.vector[*axis] += x;
                }
                Parameter::LoadScale { load } => {
                    for (k, l) in s.loads.iter_mut().enumerate() {
                        if load.is_none_or(|i| i == k) {
                            for f in l.force.iter_mut().chain(l.torque.iter_mut()) {
                                *f = f.affine(x, 0.0);
                            }
                        }
                    }
                }
                Parameter::GearRatio { joint } => {
                    if x <= 0.0 {
                        return Err(Error::scenario(ctx, "a gear ratio must be positive"));
                    }
                    if let Some(Some(a)) = s.actuators.get_mut(*joint) {
                        a.ratio = x;
                    }
                }
                Parameter::Motor { joint, entries } => {
                    let Some((_, a)) = entry_at(entries, x) else {
                        return Err(Error::scenario(
                            ctx,
                            format!(
                                "is not the position (0 to {}) of one of the parameter's catalogue entries",
                                entries.len().saturating_sub(1)
                            ),
                        ));
                    };
                    if let Some(slot) = s.actuators.get_mut(*joint) {
                        *slot = Some(a.clone());
                    }
                }
                Parameter::TimeScale => {
                    if x <= 0.0 {
                        return Err(Error::scenario(ctx, "a time scale must be positive"));
                    }
                    for d in s.drives.iter_mut() {
                        if let Drive::Prescribed(law) = d {
                            *law = law.time_scaled(x);
                        }
                    }
                    for l in s.loads.iter_mut() {
                        for f in l.force.iter_mut().chain(l.torque.iter_mut()) {
                            *f = f.time_scaled(x);
                        }
                    }
                    s.duration *= x;
                }
            }
        }
        // A huge value can overflow the mass properties; the physics must not see that.
        for l in &model.links {
            let finite = l.mass.is_finite()
                && l.com.iter().all(|c| c.is_finite())
                && l.inertia.iter().all(|c| c.is_finite());
            if !finite {
                return Err(Error::scenario(
                    at(),
                    format!(
                        "link \"{}\" gets a non-finite mass, centre of mass or inertia",
                        l.name
                    ),
                ));
            }
        }
        s.validate(&model)
            .map_err(|e| Error::scenario(at(), e.to_string()))?;
        Ok((model, s))
    }
}

/// The entry a `motor` value stands for: its 0-based position in the list.
fn entry_at(
    entries: &[(String, crate::drive::actuator::Actuator)],
    x: f64,
) -> Option<&(String, crate::drive::actuator::Actuator)> {
    (x >= 0.0 && x.fract() == 0.0)
        .then(|| entries.get(x as usize))
        .flatten()
}

/// Adds a point mass `m` at `p` (link frame) to a link: new mass, centre of mass and inertia
/// about the new centre (parallel-axis theorem).
pub fn add_point_mass(link: &mut crate::model::Link, m: f64, p: &Vector3<f64>) {
    if m == 0.0 {
        return;
    }
    let total = link.mass + m;
    let com = (link.com * link.mass + p * m) / total;
    let shift = |d: Vector3<f64>| Matrix3::identity() * d.norm_squared() - d * d.transpose();
    link.inertia += shift(link.com - com) * link.mass + shift(p - com) * m;
    link.com = com;
    link.mass = total;
}

/// The shortest text that reads back to the same f64, in exponent form for very large or small
/// magnitudes (Rust's plain form would print 1e308 with 309 digits).
pub(super) fn short(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && a.is_finite() && !(1e-5..1e15).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}
