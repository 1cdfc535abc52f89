//! What a run looks like in Foxglove: the scene's size and arrow scale, and a layout built for
//! the run's robot.
//!
//! Both depend only on the model and the scenario, so they are known before the first step:
//! - [`SceneBounds`]: the box that holds the robot over its motion (link frames and primitive
//!   visuals at the prescribed laws sampled over the run; free joints at their initial position).
//!   The camera frames it, and the frame triads and arrows are sized from it.
//! - [`ArrowScale`]: metres of arrow per newton, so that the largest expected force (the
//!   robot's weight, or the largest external load) is drawn about as long as the robot is big.
//!   The scale is written in the run file's `display` metadata.
//! - [`layout`]: a Foxglove (and Lichtblick) layout: the 3-D panel on `/robot`, `/loads`,
//!   `/labels` and `/tf`; one plot per moving joint of its effort against the reference; the
//!   reaction components of one joint (the base weld by default) and of each moving joint of a
//!   small robot; the motor torque of the first joint with an actuator (`/actuator/<joint>`),
//!   where there is one; and the joint positions. Panel titles are under
//!   `foxglovePanelTitle`, legends above the plots.

use crate::drive::scenario::{Drive, Scenario};
use crate::model::{Geometry, JointKind, Model};
use nalgebra::Vector3;
use serde_json::{Value, json};

/// The box that holds the robot over its motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneBounds {
    /// The box's lowest corner, world frame (m).
    pub min: Vector3<f64>,
    /// The box's highest corner, world frame (m).
    pub max: Vector3<f64>,
}

impl SceneBounds {
    /// The box's centre, world frame (m).
    pub fn center(&self) -> Vector3<f64> {
        (self.min + self.max) / 2.0
    }

    /// Half the box's diagonal, at least 5 cm (m).
    pub fn radius(&self) -> f64 {
        ((self.max - self.min).norm() / 2.0).max(0.05)
    }

    /// The robot's box over the run: prescribed laws sampled at 33 instants, free joints at
    /// their initial positions (a run with free joints widens it with its own poses as it
    /// goes: [`SceneBounds::grow`], [`refit_view`]).
    pub fn of_run(model: &Model, scenario: &Scenario) -> SceneBounds {
        const SAMPLES: usize = 33;
        let mut b = SceneBounds {
            min: Vector3::repeat(f64::INFINITY),
            max: Vector3::repeat(f64::NEG_INFINITY),
        };
        for s in 0..SAMPLES {
            let t = scenario.duration * s as f64 / (SAMPLES - 1) as f64;
            let q: Vec<f64> = scenario
                .drives
                .iter()
                .map(|d| match d {
                    Drive::Fixed => 0.0,
                    Drive::Prescribed(law) => law.value(t).unwrap_or(0.0),
                    Drive::Effort { q0, .. } => *q0,
                })
                .collect();
            b.grow(model, &model.forward_kinematics(&q));
        }
        if !b.min.x.is_finite() {
            b.min = Vector3::zeros();
            b.max = Vector3::zeros();
        }
        b
    }

    /// Widens the box to hold the links at `poses`: their frame origins and the corners of
    /// their visuals' primitive boxes (a mesh by its origin).
    pub fn grow(&mut self, model: &Model, poses: &[nalgebra::Isometry3<f64>]) {
        let mut grow = |p: Vector3<f64>| {
            if p.iter().all(|v| v.is_finite()) {
                self.min = self.min.inf(&p);
                self.max = self.max.sup(&p);
            }
        };
        for (link, pose) in model.links.iter().zip(poses) {
            grow(pose.translation.vector);
            for v in &link.visuals {
                let half = match &v.geometry {
                    Geometry::Box { size } => size / 2.0,
                    Geometry::Cylinder { radius, length } => {
                        Vector3::new(*radius, *radius, length / 2.0)
                    }
                    Geometry::Capsule { radius, length } => {
                        Vector3::new(*radius, *radius, length / 2.0 + radius)
                    }
                    Geometry::Sphere { radius } => Vector3::repeat(*radius),
                    Geometry::Mesh { .. } => Vector3::zeros(),
                };
                let at = pose * v.origin;
                // The eight corners of the primitive's own box.
                for c in 0..8 {
                    let corner = Vector3::new(
                        if c & 1 == 0 { -half.x } else { half.x },
                        if c & 2 == 0 { -half.y } else { half.y },
                        if c & 4 == 0 { -half.z } else { half.z },
                    );
                    grow((at * nalgebra::Point3::from(corner)).coords);
                }
            }
        }
    }
}

/// The 3-D panel's camera for a robot in `b`: looking at its centre from 3.5 radii.
fn camera_state(b: &SceneBounds) -> Value {
    let (r, c) = (b.radius(), b.center());
    json!({
        "perspective": true,
        "distance": 3.5 * r,
        "phi": 72.0,
        "thetaOffset": 40.0,
        "target": [0.0, 0.0, 0.0],
        "targetOffset": [c.x, c.y, c.z],
        "targetOrientation": [0.0, 0.0, 0.0, 1.0],
        "fovy": 45.0,
        "near": 0.001 * r,
        "far": 1000.0 * r
    })
}

/// The floor grid under a robot in `b`, 10 divisions per metre of its size.
fn grid_layer(b: &SceneBounds) -> Value {
    let c = b.center();
    let grid_size = (4.0 * b.radius()).max(0.5);
    json!({
        "visible": true,
        "frameLocked": true,
        "label": "Grid",
        "instanceId": "grid",
        "layerId": "foxglove.Grid",
        "frameId": "world",
        "size": grid_size,
        "divisions": (grid_size * 10.0).round().clamp(10.0, 100.0),
        "lineWidth": 1,
        "color": "#248eff40",
        "position": [c.x, c.y, b.min.z],
        "rotation": [0, 0, 0],
        "order": 1
    })
}

/// Frames a written layout's 3-D panel on the box `b` (the camera and the floor grid): for a
/// run whose free joints took the robot beyond what was known when the layout was made.
pub fn refit_view(layout: &mut Value, b: &SceneBounds) {
    if let Some(panel) = layout
        .get_mut("configById")
        .and_then(|c| c.get_mut("3D!kinetostat"))
    {
        panel["cameraState"] = camera_state(b);
        panel["layers"]["grid"] = grid_layer(b);
    }
}

/// How forces are drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArrowScale {
    /// Metres of arrow per newton.
    pub m_per_n: f64,
    /// The force drawn as long as the robot's radius (N): the larger of the robot's weight and
    /// the largest external load over the run.
    pub reference_force: f64,
    /// Shaft and head diameters (m), from the robot's size.
    pub shaft_diameter: f64,
    /// The arrow head's diameter (m), from the robot's size.
    pub head_diameter: f64,
    /// The longest head (m); a head is at most a quarter of its arrow.
    pub head_length: f64,
}

impl ArrowScale {
    /// The arrow scale of a run: `reference_force` drawn as long as `bounds`' radius, sizes from that radius.
    pub fn of_run(model: &Model, scenario: &Scenario, bounds: &SceneBounds) -> ArrowScale {
        let r = bounds.radius();
        let weight = model.links.iter().map(|l| l.mass).sum::<f64>() * scenario.gravity.norm();
        let mut largest: f64 = 0.0;
        for load in &scenario.loads {
            for s in 0..33 {
                let t = scenario.duration * s as f64 / 32.0;
                let f = Vector3::from_fn(|k, _| load.force[k].value(t).unwrap_or(0.0));
                if f.norm().is_finite() {
                    largest = largest.max(f.norm());
                }
            }
        }
        let reference_force = weight.max(largest);
        let reference_force = if reference_force > 0.0 {
            reference_force
        } else {
            1.0
        };
        ArrowScale {
            m_per_n: r / reference_force,
            reference_force,
            shaft_diameter: 0.02 * r,
            head_diameter: 0.05 * r,
            head_length: 0.12 * r,
        }
    }
}

/// The joint whose reaction components a layout plots by default: the base weld (the root's
/// first joint).
pub fn default_reaction_joint(model: &Model) -> usize {
    model.links[0].child_joints.first().copied().unwrap_or(0)
}

/// What a layout shows.
pub struct LayoutSpec<'a> {
    /// The robot model of the run.
    pub model: &'a Model,
    /// The scenario of the run.
    pub scenario: &'a Scenario,
    /// The robot's box over the run, to place the 3D view's camera.
    pub bounds: SceneBounds,
    /// The file has `/analytic/<joint>` (every run's reference).
    pub analytic: bool,
    /// The file has the seed's `/analytic/lagrange`.
    pub lagrange: bool,
    /// The file has `/analytic/joint_states`: the reference's own motion of the free joints
    /// (runs whose reference integrates one).
    pub motion: bool,
    /// The joint whose reaction components are plotted.
    pub reaction_joint: usize,
}

/// Robots with more moving joints than this get their effort plots in tabs of this many.
const PLOTS_PER_TAB: usize = 6;

/// Labels of the arrows are shown by default up to this many moving joints.
pub const MAX_LABELLED_JOINTS: usize = 4;

fn series(path: String, label: &str) -> Value {
    json!({ "value": path, "enabled": true, "timestampMethod": "receiveTime", "label": label })
}

/// A reference series: points without a line, so that a simulated curve lying on it shows
/// through.
fn reference_series(path: String, label: &str) -> Value {
    let mut v = series(path, label);
    v["showLine"] = json!(false);
    v
}

/// A topic in a message path: quoted where it holds characters Foxglove's path grammar does not
/// take bare (anything but letters, digits, `_`, `-` and `/`).
pub fn topic_in_path(topic: &str) -> String {
    if topic
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '/'))
    {
        topic.to_string()
    } else {
        format!("\"{}\"", topic.replace('\\', "\\\\").replace('"', "\\\""))
    }
}

fn plot(title: &str, paths: Vec<Value>) -> Value {
    // The legend never covers the curves. Up to three series: above the plot, with the values
    // at the playhead. More: a column at the left, as wide as the longest label.
    let (display, values, size) = if paths.len() <= 3 {
        ("top", true, 34 * paths.len() + 34)
    } else {
        let longest = paths
            .iter()
            .map(|p| p["label"].as_str().map_or(0, |l| l.chars().count()))
            .max()
            .unwrap_or(0);
        ("left", false, (10 * longest + 70).min(200))
    };
    json!({
        "foxglovePanelTitle": title,
        "paths": paths,
        "showXAxisLabels": true,
        "showYAxisLabels": true,
        "showLegend": true,
        "legendDisplay": display,
        "showPlotValuesInLegend": values,
        "isSynced": true,
        "xAxisVal": "timestamp",
        "sidebarDimension": size
    })
}

fn unit(kind: JointKind, torque: &str, force: &str) -> String {
    if kind.is_rotational() { torque } else { force }.to_string()
}

/// A mosaic of panels: rows of at most `per_row`, stacked.
fn grid(ids: &[String], per_row: usize) -> Value {
    fn split(items: &[Value], direction: &str) -> Value {
        match items.len() {
            0 => Value::Null,
            1 => items[0].clone(),
            n => {
                let k = n / 2;
                json!({
                    "direction": direction,
                    "first": split(&items[..k], direction),
                    "second": split(&items[k..], direction),
                    "splitPercentage": 100.0 * k as f64 / n as f64
                })
            }
        }
    }
    let rows: Vec<Value> = ids
        .chunks(per_row.max(1))
        .map(|row| {
            let cells: Vec<Value> = row.iter().map(|i| Value::String(i.clone())).collect();
            split(&cells, "row")
        })
        .collect();
    split(&rows, "column")
}

/// The layout for a run (see the module's documentation).
pub fn layout(spec: &LayoutSpec) -> Value {
    let model = spec.model;
    let b = &spec.bounds;
    let r = b.radius();
    let mut config = serde_json::Map::new();
    let moving: Vec<usize> = (0..model.joints.len())
        .filter(|&j| model.joints[j].kind != JointKind::Fixed)
        .collect();
    let three_d = json!({
        "foxglovePanelTitle": format!("{}: links, load and joint reaction forces", model.name),
        "cameraState": camera_state(b),
        "followMode": "follow-none",
        "followTf": "world",
        "scene": {
            "enableStats": false,
            "transforms": {
                "showLabel": false,
                "axisScale": 0.06 * r / 0.2,
                "lineWidth": 0
            }
        },
        "topics": {
            "/robot": { "visible": true },
            "/loads": { "visible": true },
            "/labels": { "visible": moving.len() <= MAX_LABELLED_JOINTS },
            "/tf": { "visible": true }
        },
        "layers": { "grid": grid_layer(b) }
    });
    config.insert("3D!kinetostat".into(), three_d);

    // One plot per moving joint: its effort against the reference.
    let mut effort_ids = Vec::new();
    let seed = |j: usize| -> Option<(&str, &str, &str)> {
        if !spec.lagrange {
            return None;
        }
        match model.joints[j].name.as_str() {
            "joint_a" => Some((
                "m12",
                "M12",
                "M12 at joint A (N·m, about +X): simulated vs Lagrange",
            )),
            "joint_b" => Some((
                "f23",
                "F23",
                "F23 at joint B (N, along S3): simulated vs Lagrange",
            )),
            _ => None,
        }
    };
    // A loop's passive joint carries no effort by physics (its damping at most): no plot.
    let on_loops = crate::drive::closure::on_loops(model, &spec.scenario.closures);
    let passive_on_loop = |j: usize| {
        on_loops[j]
            && matches!(
                spec.scenario.drives[j],
                crate::drive::scenario::Drive::Effort { .. }
            )
    };
    for &j in moving.iter().filter(|&&j| !passive_on_loop(j)) {
        let joint = &model.joints[j];
        let name = &joint.name;
        let id = format!("Plot!effort_{j}");
        let (title, paths) = match seed(j) {
            Some((field, short, title)) => (
                title.to_string(),
                vec![
                    series(
                        format!("{}.actuation", topic_in_path(&format!("/wrench/{name}"))),
                        &format!("{short} simulated"),
                    ),
                    reference_series(
                        format!("/analytic/lagrange.{field}"),
                        &format!("{short} Lagrange"),
                    ),
                ],
            ),
            None => {
                let mut paths = vec![series(
                    format!("{}.actuation", topic_in_path(&format!("/wrench/{name}"))),
                    "simulated",
                )];
                if spec.analytic {
                    paths.push(reference_series(
                        format!("{}.actuation", topic_in_path(&format!("/analytic/{name}"))),
                        "reference",
                    ));
                }
                let what = if joint.kind.is_rotational() {
                    "torque"
                } else {
                    "force"
                };
                (
                    format!(
                        "{name} {what} ({}){}",
                        unit(joint.kind, "N·m", "N"),
                        if spec.analytic { " vs reference" } else { "" }
                    ),
                    paths,
                )
            }
        };
        config.insert(id.clone(), plot(&title, paths));
        effort_ids.push(id);
    }
    // Reactions: the chosen joint, and each moving joint of a small robot.
    let chosen = spec
        .reaction_joint
        .min(model.joints.len().saturating_sub(1));
    let mut reaction_joints = vec![chosen];
    if moving.len() <= 3 {
        reaction_joints.extend(moving.iter().copied().filter(|j| *j != chosen));
    }
    let mut reaction_ids = Vec::new();
    for &j in &reaction_joints {
        let Some(joint) = model.joints.get(j) else {
            continue;
        };
        let name = &joint.name;
        let id = format!("Plot!reaction_{j}");
        let mut paths = Vec::new();
        for (part, label) in [("force", "F"), ("torque", "M")] {
            for axis in ["x", "y", "z"] {
                paths.push(series(
                    format!(
                        "{}.{part}.{axis}",
                        topic_in_path(&format!("/wrench/{name}"))
                    ),
                    &format!("{label}{axis}"),
                ));
            }
        }
        let title = format!(
            "{name} reaction on {}: F (N), M (N·m), joint axes",
            model.links[joint.child].name
        );
        config.insert(id.clone(), plot(&title, paths));
        reaction_ids.push(id);
    }
    // Each closure's force (the pin load a closure's bearing carries), against the reference.
    for (i, c) in spec.scenario.closures.iter().enumerate() {
        let id = format!("Plot!closure_{i}");
        let topic = topic_in_path(&format!("/wrench/{}", c.name));
        let mut paths = Vec::new();
        for axis in ["x", "y", "z"] {
            paths.push(series(format!("{topic}.force.{axis}"), &format!("F{axis}")));
            if spec.analytic {
                let r = topic_in_path(&format!("/analytic/{}", c.name));
                paths.push(reference_series(
                    format!("{r}.force.{axis}"),
                    &format!("F{axis} ref"),
                ));
            }
        }
        let title = format!(
            "closure {} on {}: F (N), closure axes",
            c.name, model.links[c.child].name
        );
        config.insert(id.clone(), plot(&title, paths));
        reaction_ids.push(id);
    }
    // The motor torque of the first joint with an actuator.
    if let Some(j) = spec.scenario.actuators.iter().position(|a| a.is_some())
        && let Some(joint) = model.joints.get(j)
    {
        let name = &joint.name;
        let id = "Plot!motor_torque".to_string();
        let paths = vec![series(
            format!("{}.torque_nm", topic_in_path(&format!("/actuator/{name}"))),
            "τ_m",
        )];
        config.insert(
            id.clone(),
            plot(&format!("{name} motor torque τ_m (N·m)"), paths),
        );
        reaction_ids.push(id);
    }
    // Joint positions.
    let mut state_ids = Vec::new();
    if !moving.is_empty() {
        // A free joint's motion is what its run computes: shown against the reference's own
        // (dots), where the file has it.
        let mut paths: Vec<Value> = Vec::new();
        let mut against = false;
        for &j in moving.iter().take(10) {
            let name = &model.joints[j].name;
            paths.push(series(format!("/joint_states.joints[{j}].position"), name));
            if spec.motion && matches!(spec.scenario.drives[j], Drive::Effort { .. }) {
                paths.push(reference_series(
                    format!("/analytic/joint_states.joints[{j}].position"),
                    &format!("{name} ref"),
                ));
                against = true;
            }
        }
        let title = match (moving.len() > 10, against) {
            (false, false) => "Joint positions (rad or m)".to_string(),
            (true, false) => "Joint positions (rad or m), the first 10 moving joints".to_string(),
            (more, true) => format!(
                "Joint positions (rad or m){}; free joints' reference dotted",
                if more {
                    ", the first 10 moving joints"
                } else {
                    ""
                }
            ),
        };
        config.insert("Plot!joint_positions".into(), plot(&title, paths));
        state_ids.push("Plot!joint_positions".to_string());
    }

    // Arrange: the 3-D panel on the left, the plots in rows of three on the right; a robot
    // with many joints gets its effort plots in tabs above the others.
    let mut right: Vec<String> = Vec::new();
    let mut tabbed = false;
    if effort_ids.len() > PLOTS_PER_TAB {
        tabbed = true;
        let tabs: Vec<Value> = effort_ids
            .chunks(PLOTS_PER_TAB)
            .enumerate()
            .map(|(k, ids)| {
                let first = k * PLOTS_PER_TAB + 1;
                json!({
                    "title": format!("efforts {first}–{}", first + ids.len() - 1),
                    "layout": grid(ids, 3)
                })
            })
            .collect();
        config.insert(
            "Tab!efforts".into(),
            json!({
                "foxglovePanelTitle": "Joint efforts against the reference",
                "activeTabIdx": 0,
                "tabs": tabs
            }),
        );
    } else {
        right.extend(effort_ids);
    }
    right.extend(reaction_ids);
    right.extend(state_ids);
    let plots = if tabbed {
        json!({
            "direction": "column",
            "first": "Tab!efforts",
            "second": grid(&right, 3),
            "splitPercentage": 65
        })
    } else {
        grid(&right, 3)
    };
    json!({
        "configById": Value::Object(config),
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": { "speed": 0.2 },
        "layout": {
            "direction": "row",
            "first": "3D!kinetostat",
            "second": plots,
            "splitPercentage": 40
        }
    })
}

/// The layout file written beside a run file: `run.mcap` → `run.layout.json`.
pub fn layout_path(mcap: &std::path::Path) -> std::path::PathBuf {
    let stem = mcap
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "run".into());
    mcap.with_file_name(format!("{stem}.layout.json"))
}

#[cfg(test)]
mod tests {
    use super::topic_in_path;

    /// Topics with characters outside Foxglove's bare topic grammar are quoted in message paths.
    #[test]
    fn odd_joint_names_are_quoted_in_message_paths() {
        assert_eq!(topic_in_path("/wrench/joint_a"), "/wrench/joint_a");
        assert_eq!(topic_in_path("/wrench/base-link"), "/wrench/base-link");
        assert_eq!(topic_in_path("/wrench/arm.joint"), "\"/wrench/arm.joint\"");
        assert_eq!(topic_in_path("/wrench/j 1"), "\"/wrench/j 1\"");
        assert_eq!(topic_in_path("/wrench/a\"b"), "\"/wrench/a\\\"b\"");
    }
}
