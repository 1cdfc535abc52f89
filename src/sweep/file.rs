//! The sweep file: its TOML keys, the `[[vary]]` tables read into [`Parameter`]s and their
//! values (a list, or a range of `steps` values), checked against the base scenario's model,
//! and [`SweepFile`], a sweep read from disk with the results file it names.

use crate::drive::scenario::Drive;
use crate::error::{Error, Result};
use crate::model::InertiaPolicy;
use crate::run::scenario_file::ScenarioFile;
use crate::sweep::exec::SweepOptions;
use crate::sweep::grid::{MAX_RUNS, PARAMETERS, Parameter, Sweep, Vary};
use crate::sweep::result::SweepResult;
use nalgebra::Vector3;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct VarySpec {
    parameter: String,
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    link: Option<String>,
    #[serde(default)]
    joint: Option<String>,
    #[serde(default)]
    load: Option<usize>,
    #[serde(default)]
    point: Option<[f64; 3]>,
    #[serde(default)]
    axis: Option<String>,
    /// Numbers, or (for `motor`) catalogue entries' names.
    #[serde(default)]
    values: Option<Vec<toml::Value>>,
    #[serde(default)]
    from: Option<f64>,
    #[serde(default)]
    to: Option<f64>,
    #[serde(default)]
    steps: Option<usize>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct SweepSpec {
    scenario: String,
    #[serde(default)]
    out: Option<PathBuf>,
    #[serde(default)]
    check_reference: Option<bool>,
    #[serde(default)]
    vary: Vec<VarySpec>,
}

/// A sweep file, read.
pub struct SweepFile {
    /// The sweep it describes: base model and scenario, and the parameters to vary.
    pub sweep: Sweep,
    /// The results file the sweep file names, relative to the sweep file.
    pub out: Option<PathBuf>,
}
fn values_of(v: &VarySpec, ctx: &str) -> Result<Vec<f64>> {
    let values = match (&v.values, v.from, v.to, v.steps) {
        (Some(list), None, None, None) => list
            .iter()
            .map(|x| match x {
                toml::Value::Float(f) => Ok(*f),
                toml::Value::Integer(i) => Ok(*i as f64),
                other => Err(Error::scenario(
                    ctx,
                    format!(
                        "value {other} is not a number (parameter \"{}\" takes numbers; only \"motor\" takes catalogue entries' names)",
                        v.parameter
                    ),
                )),
            })
            .collect::<Result<Vec<f64>>>()?,
        (None, Some(a), Some(b), Some(n)) => {
            if n == 0 {
                return Err(Error::scenario(ctx, "steps must be at least 1"));
            }
            if n > MAX_RUNS {
                return Err(Error::scenario(
                    ctx,
                    format!("steps = {n}: a sweep has at most {MAX_RUNS} runs"),
                ));
            }
            if n == 1 {
                vec![a]
            } else {
                // Evenly spaced, each value the decimal it stands for (12 significant digits
                // of the range's scale): 0 and the range's ends exactly, not 1.4e-17 or
                // 0.20000000000000004.
                let scale = a.abs().max(b.abs());
                let digits = if scale > 0.0 {
                    (12 - scale.log10().floor() as i64).clamp(0, 300) as usize
                } else {
                    0
                };
                (0..n)
                    .map(|i| {
                        let v = a + (b - a) * i as f64 / (n - 1) as f64;
                        format!("{v:.digits$}").parse().unwrap_or(v)
                    })
                    .collect()
            }
        }
        _ => {
            return Err(Error::scenario(
                ctx,
                "give either values = [...] or all of from, to and steps",
            ));
        }
    };
    if values.is_empty() {
        return Err(Error::scenario(ctx, "has no values"));
    }
    if let Some(x) = values.iter().find(|x| !x.is_finite()) {
        return Err(Error::scenario(ctx, format!("value {x} is not finite")));
    }
    // Values no run could take are refused here, before any run (each run checks them too).
    let (positive, what) = match v.parameter.as_str() {
        "gear_ratio" => (true, "a gear ratio must be positive"),
        "link_mass" => (true, "a link mass must be positive"),
        "time_scale" => (true, "a time scale must be positive"),
        _ => (false, ""),
    };
    if !what.is_empty()
        && let Some(x) = values
            .iter()
            .find(|x| if positive { **x <= 0.0 } else { **x < 0.0 })
    {
        return Err(Error::scenario(ctx, format!("value {x}: {what}")));
    }
    Ok(values)
}

/// The catalogue entries' names a `motor` parameter lists: `values = ["A", "B"]`, each once.
fn names_of(v: &VarySpec, ctx: &str) -> Result<Vec<String>> {
    let Some(list) = (v.from.is_none() && v.to.is_none() && v.steps.is_none())
        .then_some(v.values.as_ref())
        .flatten()
    else {
        return Err(Error::scenario(
            ctx,
            "parameter \"motor\" takes values = [\"ENTRY\", ...], a list of the actuator catalogue's entries, not a range",
        ));
    };
    if list.is_empty() {
        return Err(Error::scenario(ctx, "has no values"));
    }
    let mut names: Vec<String> = Vec::new();
    for x in list {
        match x {
            toml::Value::String(n) if names.contains(n) => {
                return Err(Error::scenario(
                    ctx,
                    format!("parameter \"motor\" lists entry \"{n}\" twice"),
                ));
            }
            toml::Value::String(n) => names.push(n.clone()),
            other => {
                return Err(Error::scenario(
                    ctx,
                    format!(
                        "value {other} is not a catalogue entry's name: parameter \"motor\" takes values = [\"ENTRY\", ...]"
                    ),
                ));
            }
        }
    }
    Ok(names)
}

impl SweepFile {
    /// Reads a sweep file and its base scenario.
    pub fn read(path: &Path) -> Result<SweepFile> {
        SweepFile::read_with(path, None)
    }

    /// Reads a sweep file; `inertia`, where given, overrides the base scenario's inertia policy.
    pub fn read_with(path: &Path, inertia: Option<InertiaPolicy>) -> Result<SweepFile> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let name = path.display().to_string();
        let spec: SweepSpec = toml::from_str(&text).map_err(|e| {
            Error::scenario(
                &name,
                format!("not a valid sweep file: {}", e.to_string().trim_end()),
            )
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let base_path = dir.join(&spec.scenario);
        let base = ScenarioFile::read_with(&base_path, inertia)?;
        let sweep = Sweep::new(
            base,
            &base_path.display().to_string(),
            &spec.vary,
            spec.check_reference.unwrap_or(false),
            &name,
        )?;
        // Like every path in a scenario file, `out` is relative to the sweep file.
        Ok(SweepFile {
            sweep,
            out: spec
                .out
                .map(|p| if p.is_relative() { dir.join(p) } else { p }),
        })
    }

    /// Runs the sweep.
    pub fn run(&self, options: &SweepOptions) -> Result<SweepResult> {
        self.sweep.run(options)
    }
}

impl Sweep {
    /// The sweep of a base scenario file (`base_name` names it in messages).
    fn new(
        base: ScenarioFile,
        base_name: &str,
        specs: &[VarySpec],
        check_reference: bool,
        source: &str,
    ) -> Result<Sweep> {
        let (model, scenario) = (&base.model, &base.scenario);
        let mut vary = Vec::new();
        for (k, v) in specs.iter().enumerate() {
            let ctx = format!("{source}: [[vary]] #{}", k + 1);
            let allowed: &[&str] = match v.parameter.as_str() {
                "payload" => &["link", "point"],
                "time_scale" => &[],
                "load_scale" => &["load"],
                "link_mass" => &["link"],
                "joint_origin" | "joint_offset" => &["joint", "axis"],
                "gear_ratio" | "motor" => &["joint"],
                other => {
                    return Err(Error::scenario(
                        &ctx,
                        format!(
                            "parameter \"{other}\" is not one of {}",
                            PARAMETERS
                                .iter()
                                .map(|p| format!("\"{p}\""))
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    ));
                }
            };
            let given = [
                ("link", v.link.is_some()),
                ("point", v.point.is_some()),
                ("load", v.load.is_some()),
                ("joint", v.joint.is_some()),
                ("axis", v.axis.is_some()),
            ];
            for (key, present) in given {
                if present && !allowed.contains(&key) {
                    return Err(Error::scenario(
                        &ctx,
                        format!("{key} is not a setting of parameter \"{}\"", v.parameter),
                    ));
                }
            }
            // A motor's values are its entries' positions in the list, set below.
            let mut values = if v.parameter == "motor" {
                Vec::new()
            } else {
                values_of(v, &ctx)?
            };
            let need = |what: &Option<String>, key: &str| {
                what.clone().ok_or_else(|| {
                    Error::scenario(
                        &ctx,
                        format!("parameter \"{}\" needs {key} = \"...\"", v.parameter),
                    )
                })
            };
            // The joint a gear_ratio or motor parameter names, which must have an actuator.
            let actuated = |what: &Option<String>, hint: &str| -> Result<(String, usize)> {
                let jname = need(what, "joint")?;
                let joint = model.require_joint(&jname, &ctx)?;
                if scenario.actuators.get(joint).is_none_or(|a| a.is_none()) {
                    return Err(Error::scenario(
                        &ctx,
                        format!(
                            "joint \"{jname}\" has no actuator in the base scenario: give it [joints.{jname}.actuator]{hint}"
                        ),
                    ));
                }
                Ok((jname, joint))
            };
            let (parameter, auto) = match v.parameter.as_str() {
                "payload" => {
                    let lname = need(&v.link, "link")?;
                    let link = model.require_link(&lname, &ctx)?;
                    if link == 0 {
                        return Err(Error::scenario(
                            &ctx,
                            format!(
                                "link \"{lname}\" is the fixed root: a payload on it changes no joint's load"
                            ),
                        ));
                    }
                    let point = Vector3::from(v.point.unwrap_or([0.0; 3]));
                    if !point.iter().all(|x| x.is_finite()) {
                        return Err(Error::scenario(&ctx, "point has a non-finite component"));
                    }
                    (
                        Parameter::Payload { link, point },
                        format!("payload({lname})"),
                    )
                }
                "time_scale" => {
                    let on_loops = crate::drive::closure::on_loops(model, &scenario.closures);
                    for (j, d) in scenario.drives.iter().enumerate() {
                        // A mimic follower of a free leader is free too: name the leader. A
                        // loop's passive joint follows the drivers.
                        if model.joints[j].mimic.is_some() || on_loops[j] {
                            continue;
                        }
                        if let Drive::Effort { .. } = d {
                            return Err(Error::scenario(
                                &ctx,
                                format!(
                                    "time_scale runs the same path faster or slower, so every moving joint must be prescribed; joint \"{}\" is effort-driven or passive",
                                    model.joints[j].name
                                ),
                            ));
                        }
                    }
                    (Parameter::TimeScale, "time_scale".to_string())
                }
                "load_scale" => {
                    if let Some(l) = v.load {
                        if l == 0 || l > scenario.loads.len() {
                            return Err(Error::scenario(
                                &ctx,
                                format!(
                                    "load = {l}: the base scenario has {} load(s), numbered from 1",
                                    scenario.loads.len()
                                ),
                            ));
                        }
                    } else if scenario.loads.is_empty() {
                        return Err(Error::scenario(&ctx, "the base scenario has no loads"));
                    }
                    (
                        Parameter::LoadScale {
                            load: v.load.map(|l| l - 1),
                        },
                        match v.load {
                            Some(l) => format!("load_scale({l})"),
                            None => "load_scale".to_string(),
                        },
                    )
                }
                "link_mass" => {
                    let lname = need(&v.link, "link")?;
                    let link = model.require_link(&lname, &ctx)?;
                    if model.links[link].mass <= 0.0 {
                        return Err(Error::scenario(
                            &ctx,
                            format!(
                                "link \"{lname}\" has no mass whose inertia could be scaled; add mass with parameter = \"payload\""
                            ),
                        ));
                    }
                    (Parameter::LinkMass { link }, format!("link_mass({lname})"))
                }
                "gear_ratio" => {
                    let (jname, joint) = actuated(&v.joint, "")?;
                    (
                        Parameter::GearRatio { joint },
                        format!("gear_ratio({jname})"),
                    )
                }
                "motor" => {
                    let (jname, joint) = actuated(
                        &v.joint,
                        " (or actuator = \"ENTRY\"), whose entry each row replaces",
                    )?;
                    let names = names_of(v, &ctx)?;
                    let cat = &base.catalogue;
                    if cat.entries.is_empty() {
                        return Err(Error::scenario(
                            &ctx,
                            format!(
                                "parameter \"motor\" takes catalogue entries ({}), but the base scenario {base_name} gives no actuator catalogue: give it actuators = \"catalogue.toml\" or [actuators.NAME] tables",
                                names
                                    .iter()
                                    .map(|n| format!("\"{n}\""))
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            ),
                        ));
                    }
                    let mut entries = Vec::new();
                    for n in &names {
                        if !cat.entries.contains_key(n) {
                            let known: Vec<&str> = cat.entries.keys().map(String::as_str).collect();
                            return Err(Error::scenario(
                                &ctx,
                                format!(
                                    "parameter \"motor\": \"{n}\" is not an entry of the actuator catalogue {}; its entries are {}",
                                    cat.source,
                                    known.join(", ")
                                ),
                            ));
                        }
                        let at = format!(
                            "{ctx}: parameter \"motor\", entry \"{n}\" on joint \"{jname}\""
                        );
                        entries.push((n.clone(), base.actuator_from(joint, n, &at)?));
                    }
                    values = (0..entries.len()).map(|k| k as f64).collect();
                    (
                        Parameter::Motor { joint, entries },
                        format!("motor({jname})"),
                    )
                }
                _ => {
                    let jname = need(&v.joint, "joint")?;
                    let joint = model.require_joint(&jname, &ctx)?;
                    let axis = match v.axis.as_deref() {
                        Some("x") => 0,
                        Some("y") => 1,
                        Some("z") => 2,
                        Some(other) => {
                            return Err(Error::scenario(
                                &ctx,
                                format!("axis = \"{other}\" is not one of \"x\", \"y\", \"z\""),
                            ));
                        }
                        None => {
                            return Err(Error::scenario(
                                &ctx,
                                format!(
                                    "parameter \"{}\" needs axis = \"x\", \"y\" or \"z\"",
                                    v.parameter
                                ),
                            ));
                        }
                    };
                    let name = format!("{}({jname}.{})", v.parameter, ["x", "y", "z"][axis]);
                    if v.parameter == "joint_origin" {
                        (Parameter::JointOrigin { joint, axis }, name)
                    } else {
                        (Parameter::JointOffset { joint, axis }, name)
                    }
                }
            };
            vary.push(Vary {
                name: v.name.clone().unwrap_or(auto),
                parameter,
                values,
            });
        }
        if vary.is_empty() {
            return Err(Error::scenario(
                source,
                "has no [[vary]] table: nothing to sweep",
            ));
        }
        let total: f64 = vary.iter().map(|v| v.values.len() as f64).product();
        if total > MAX_RUNS as f64 {
            return Err(Error::scenario(
                source,
                format!("the grid has {total} runs; at most {MAX_RUNS}"),
            ));
        }
        // Two tables that set the same thing would silently override each other.
        for (a, va) in vary.iter().enumerate() {
            for (b, vb) in vary.iter().enumerate().skip(a + 1) {
                let clash = va.name == vb.name
                    || match (&va.parameter, &vb.parameter) {
                        (Parameter::LinkMass { link: x }, Parameter::LinkMass { link: y }) => {
                            x == y
                        }
                        (
                            Parameter::JointOrigin { joint: x, axis: i }
                            | Parameter::JointOffset { joint: x, axis: i },
                            Parameter::JointOrigin { joint: y, axis: k }
                            | Parameter::JointOffset { joint: y, axis: k },
                        ) => x == y && i == k,
                        (Parameter::TimeScale, Parameter::TimeScale) => true,
                        (Parameter::GearRatio { joint: x }, Parameter::GearRatio { joint: y }) => {
                            x == y
                        }
                        (Parameter::Motor { joint: x, .. }, Parameter::Motor { joint: y, .. }) => {
                            x == y
                        }
                        _ => false,
                    };
                if clash {
                    let what = if va.name == vb.name {
                        format!(
                            "has the same column name as [[vary]] #{} ({}): give one of them name = \"...\" (or, if both set the same thing, keep one table)",
                            a + 1,
                            va.name
                        )
                    } else {
                        format!(
                            "sets the same thing as [[vary]] #{} ({}); give one table per parameter",
                            a + 1,
                            va.name
                        )
                    };
                    return Err(Error::scenario(
                        format!("{source}: [[vary]] #{}", b + 1),
                        what,
                    ));
                }
            }
            if ["run", "status", "error", "max_relative_error"].contains(&va.name.as_str()) {
                return Err(Error::scenario(
                    format!("{source}: [[vary]] #{}", a + 1),
                    format!("name = \"{}\" is a column of the results already", va.name),
                ));
            }
        }
        Ok(Sweep {
            model: Arc::new(base.model),
            scenario: base.scenario,
            vary,
            check_reference,
            source: source.to_string(),
        })
    }
}
