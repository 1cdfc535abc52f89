//! `kinetostat._native`: the Rust library's model, scenario and run, for Python.
//!
//! A run steps in Rust with the GIL released; every instant's results are kept in Rust vectors
//! and copied into numpy arrays once, when the run ends. Errors are `KinetostatError`s carrying
//! the command line's messages (the file, the element, what is wrong).

use kinetostat::drive::motion::TimeFunction;
use kinetostat::drive::scenario::{Drive, Load, LoadAxes, Scenario as RsScenario};
use kinetostat::dynamics::sim::{JointState, StepResult};
use kinetostat::dynamics::wrench::JointWrench;
use kinetostat::model::{JointKind, Model as RsModel};
use kinetostat::run::scenario_file::{ScenarioFile, apply_mimics, hold_still_scenario};
use kinetostat::run::{LogOptions, RunOptions};
use nalgebra::Vector3;
use numpy::{IntoPyArray, PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::cell::RefCell;
use std::path::PathBuf;
use std::sync::Arc;

create_exception!(
    _native,
    KinetostatError,
    PyException,
    "A kinetostat error: a bad file, expression, name or number, or a run that failed. The message is the command line's."
);

fn err(e: kinetostat::Error) -> PyErr {
    KinetostatError::new_err(e.to_string())
}

fn bad(context: &str, message: impl Into<String>) -> PyErr {
    err(kinetostat::Error::scenario(context, message))
}

/// A robot loaded from URDF: immutable, shared by the scenarios and runs made from it.
#[pyclass(module = "kinetostat._native", frozen)]
struct Model {
    inner: Arc<RsModel>,
    package_paths: Vec<PathBuf>,
}

#[pymethods]
impl Model {
    /// Loads a URDF file; `package_paths` are folders to find `package://` meshes in (for the
    /// log only).
    #[staticmethod]
    #[pyo3(signature = (path, package_paths = None))]
    fn from_urdf(
        py: Python<'_>,
        path: PathBuf,
        package_paths: Option<Vec<PathBuf>>,
    ) -> PyResult<Model> {
        let m = py
            .allow_threads(|| RsModel::from_urdf_file(&path))
            .map_err(err)?;
        Ok(Model {
            inner: Arc::new(m),
            package_paths: package_paths.unwrap_or_default(),
        })
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// Link names, in model order.
    #[getter]
    fn links(&self) -> Vec<String> {
        self.inner.links.iter().map(|l| l.name.clone()).collect()
    }

    /// Joint names, in model order (the order of every per-joint array of a run).
    #[getter]
    fn joints(&self) -> Vec<String> {
        self.inner.joints.iter().map(|j| j.name.clone()).collect()
    }

    /// Joint types ("fixed", "revolute", "continuous", "prismatic"), in model order.
    #[getter]
    fn joint_types(&self) -> Vec<String> {
        self.inner
            .joints
            .iter()
            .map(|j| j.kind.as_str().to_string())
            .collect()
    }

    /// Per joint name, its `<limit>` as a dict (lower, upper: rad or m; effort: N·m or N;
    /// velocity: rad/s or m/s), or None.
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for j in &self.inner.joints {
            match j.limit {
                Some(l) => {
                    let e = PyDict::new(py);
                    e.set_item("lower", l.lower)?;
                    e.set_item("upper", l.upper)?;
                    e.set_item("effort", l.effort)?;
                    e.set_item("velocity", l.velocity)?;
                    d.set_item(&j.name, e)?;
                }
                None => d.set_item(&j.name, py.None())?,
            }
        }
        Ok(d)
    }

    /// Per link name, its mass (kg).
    #[getter]
    fn masses<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for l in &self.inner.links {
            d.set_item(&l.name, l.mass)?;
        }
        Ok(d)
    }

    /// The loader's warnings, as the command line prints them.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.inner.warnings.iter().map(|w| w.to_string()).collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "Model({:?}: {} links, {} joints)",
            self.inner.name,
            self.inner.links.len(),
            self.inner.joints.len()
        )
    }
}

/// A run's settings: one drive per joint, the loads, gravity, the step and the duration.
#[pyclass(module = "kinetostat._native")]
struct Scenario {
    model: Arc<RsModel>,
    package_paths: Vec<PathBuf>,
    inner: RsScenario,
    report_times: Vec<f64>,
}

fn expression(text: &str, context: &str, values_only: bool) -> PyResult<TimeFunction> {
    if values_only {
        TimeFunction::parse_value(text, context).map_err(err)
    } else {
        TimeFunction::parse(text, context).map_err(err)
    }
}

/// A number or an expression of t.
fn component(v: &Bound<'_, PyAny>, context: &str) -> PyResult<TimeFunction> {
    if let Ok(x) = v.extract::<f64>() {
        if !x.is_finite() {
            return Err(bad(context, format!("{x} is not finite")));
        }
        return Ok(TimeFunction::constant(x));
    }
    match v.extract::<String>() {
        Ok(s) => expression(&s, context, true),
        Err(_) => Err(bad(
            context,
            "must be a number or an expression of t (a str)",
        )),
    }
}

impl Scenario {
    /// The index of a joint that can be driven.
    fn drivable(&self, joint: &str, what: &str) -> PyResult<usize> {
        let ctx = format!("{what}(\"{joint}\")");
        let j = self.model.require_joint(joint, &ctx).map_err(err)?;
        let jt = &self.model.joints[j];
        if jt.kind == JointKind::Fixed {
            return Err(bad(&ctx, "is a fixed joint: it cannot be driven"));
        }
        if let Some(m) = jt.mimic {
            return Err(bad(
                &ctx,
                format!(
                    "mimics joint \"{}\" and follows it; drive the leader instead",
                    self.model.joints[m.leader].name
                ),
            ));
        }
        Ok(j)
    }
}

#[pymethods]
impl Scenario {
    /// A scenario for `model` with every joint held still (at zero or at its nearest limit),
    /// no loads; `gravity` in world axes (m/s²).
    #[new]
    #[pyo3(signature = (model, dt = 1e-3, duration = 1.0, gravity = (0.0, 0.0, -9.81)))]
    fn new(model: &Model, dt: f64, duration: f64, gravity: (f64, f64, f64)) -> Scenario {
        let mut s = hold_still_scenario(&model.inner, dt, duration);
        s.gravity = Vector3::new(gravity.0, gravity.1, gravity.2);
        Scenario {
            model: model.inner.clone(),
            package_paths: model.package_paths.clone(),
            inner: s,
            report_times: Vec::new(),
        }
    }

    /// Reads a scenario file (TOML), with its robot.
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: PathBuf) -> PyResult<Scenario> {
        let f = py
            .allow_threads(|| ScenarioFile::read(&path))
            .map_err(err)?;
        Ok(Scenario {
            model: Arc::new(f.model),
            package_paths: f.package_paths,
            inner: f.scenario,
            report_times: f.report_times,
        })
    }

    /// The scenario's robot.
    #[getter]
    fn model(&self) -> Model {
        Model {
            inner: self.model.clone(),
            package_paths: self.package_paths.clone(),
        }
    }

    /// Time step (s).
    #[getter]
    fn get_dt(&self) -> f64 {
        self.inner.dt
    }
    #[setter]
    fn set_dt(&mut self, dt: f64) {
        self.inner.dt = dt;
    }

    /// Simulated time (s).
    #[getter]
    fn get_duration(&self) -> f64 {
        self.inner.duration
    }
    #[setter]
    fn set_duration(&mut self, d: f64) {
        self.inner.duration = d;
    }

    /// Gravity in world axes (m/s²).
    #[getter]
    fn get_gravity(&self) -> (f64, f64, f64) {
        let g = self.inner.gravity;
        (g.x, g.y, g.z)
    }
    #[setter]
    fn set_gravity(&mut self, g: (f64, f64, f64)) {
        self.inner.gravity = Vector3::new(g.0, g.1, g.2);
    }

    /// The scenario file's report times (s), empty for the end of the run.
    #[getter]
    fn report_times(&self) -> Vec<f64> {
        self.report_times.clone()
    }

    /// Prescribes a joint's motion: an expression of t (rad or m), or samples `(t, q)` (two
    /// 1-D arrays, t in s strictly increasing) through which a C² cubic spline is laid.
    fn prescribe(&mut self, joint: &str, law: &Bound<'_, PyAny>) -> PyResult<()> {
        let j = self.drivable(joint, "prescribe")?;
        let ctx = format!("prescribe(\"{joint}\")");
        let f = if let Ok(text) = law.extract::<String>() {
            expression(&text, &ctx, false)?
        } else if let Ok((t, q)) =
            law.extract::<(PyReadonlyArray1<'_, f64>, PyReadonlyArray1<'_, f64>)>()
        {
            // (Copied, so strided arrays are taken as well as contiguous ones.)
            let (t, q) = (t.as_array().to_vec(), q.as_array().to_vec());
            let table =
                kinetostat::drive::table::TableLaw::from_samples(&t, &q, &format!("{ctx} samples"))
                    .map_err(err)?;
            TimeFunction::from_table(table)
        } else if law.extract::<f64>().is_ok() {
            component(law, &ctx)?
        } else {
            return Err(bad(
                &ctx,
                "the law must be an expression of t (a str), a number, or a tuple (t, q) of two 1-D float arrays",
            ));
        };
        self.inner.drives[j] = Drive::Prescribed(f);
        Ok(())
    }

    /// Drives a joint by an applied effort (N·m or N), a number or an expression of t; the
    /// joint moves by forward dynamics from position q0 and velocity v0.
    #[pyo3(signature = (joint, effort, q0 = 0.0, v0 = 0.0))]
    fn effort(&mut self, joint: &str, effort: &Bound<'_, PyAny>, q0: f64, v0: f64) -> PyResult<()> {
        let j = self.drivable(joint, "effort")?;
        let f = component(effort, &format!("effort(\"{joint}\")"))?;
        self.inner.drives[j] = Drive::Effort { effort: f, q0, v0 };
        Ok(())
    }

    /// Leaves a joint free, with the URDF's damping only, from position q0 and velocity v0.
    #[pyo3(signature = (joint, q0 = 0.0, v0 = 0.0))]
    fn passive(&mut self, joint: &str, q0: f64, v0: f64) -> PyResult<()> {
        let j = self.drivable(joint, "passive")?;
        self.inner.drives[j] = Drive::Effort {
            effort: TimeFunction::constant(0.0),
            q0,
            v0,
        };
        Ok(())
    }

    /// Adds a load on `link`: a force (N) and a torque (N·m) at `point` (link frame, m), each
    /// component a number or an expression of t, in world axes ("world") or the link's
    /// ("link").
    #[pyo3(signature = (link, point = (0.0, 0.0, 0.0), force = None, torque = None, axes = "world"))]
    fn load(
        &mut self,
        link: &str,
        point: (f64, f64, f64),
        force: Option<Vec<Bound<'_, PyAny>>>,
        torque: Option<Vec<Bound<'_, PyAny>>>,
        axes: &str,
    ) -> PyResult<()> {
        let k = self.inner.loads.len() + 1;
        let ctx = format!("load #{k} (\"{link}\")");
        let l = self.model.require_link(link, &ctx).map_err(err)?;
        let axes = match axes {
            "world" => LoadAxes::World,
            "link" => LoadAxes::Link,
            other => {
                return Err(bad(
                    &ctx,
                    format!("axes \"{other}\" is not one of \"world\", \"link\""),
                ));
            }
        };
        let three = |v: Option<Vec<Bound<'_, PyAny>>>, what: &str| -> PyResult<[TimeFunction; 3]> {
            let Some(v) = v else {
                return Ok(std::array::from_fn(|_| TimeFunction::constant(0.0)));
            };
            if v.len() != 3 {
                return Err(bad(
                    &ctx,
                    format!("{what} needs three components, got {}", v.len()),
                ));
            }
            let xyz = ["x", "y", "z"];
            Ok([
                component(&v[0], &format!("{ctx} {what}.{}", xyz[0]))?,
                component(&v[1], &format!("{ctx} {what}.{}", xyz[1]))?,
                component(&v[2], &format!("{ctx} {what}.{}", xyz[2]))?,
            ])
        };
        let load = Load {
            link: l,
            point: Vector3::new(point.0, point.1, point.2),
            force: three(force, "force")?,
            torque: three(torque, "torque")?,
            axes,
        };
        self.inner.loads.push(load);
        Ok(())
    }

    /// Each joint's drive: "fixed", "prescribed", "effort".
    #[getter]
    fn drives(&self) -> Vec<String> {
        self.inner
            .drives
            .iter()
            .map(|d| d.kind().to_string())
            .collect()
    }

    /// Each prescribed joint's law as text (None for the others).
    #[getter]
    fn laws(&self) -> Vec<Option<String>> {
        self.inner
            .drives
            .iter()
            .map(|d| match d {
                Drive::Prescribed(f) => Some(f.text().to_string()),
                _ => None,
            })
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}, dt = {} s, duration = {} s, {} loads)",
            self.model.name,
            self.inner.dt,
            self.inner.duration,
            self.inner.loads.len()
        )
    }
}

/// Every instant's numbers, gathered in Rust while the run steps.
struct Gathered {
    t: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    actuation: Vec<f64>,
    wrench: Vec<f64>,
    wrench_world: Vec<f64>,
    ref_actuation: Vec<f64>,
    ref_wrench: Vec<f64>,
    ref_q: Vec<f64>,
    ref_qd: Vec<f64>,
    /// Per joint: the Coulomb friction's generalized force of a free joint with an actuator.
    friction: Vec<f64>,
    /// The joints with an actuator, in model order.
    actuated: Vec<usize>,
    /// Per joint with an actuator: its motor's [`MOTOR_FIELDS`] at every instant (NaN where
    /// the instant has no motor point, or a current or copper loss is not given).
    motors: Vec<[Vec<f64>; 6]>,
    /// Per closure at every instant: its wrench (closure axes, then world axes).
    closure: Vec<f64>,
    closure_world: Vec<f64>,
}

/// The names of a motor's arrays, in the order `Gathered::motors` holds them.
const MOTOR_FIELDS: [&str; 6] = [
    "speed",
    "torque",
    "current",
    "copper_loss",
    "power",
    "output",
];

fn six(w: &JointWrench, world: bool) -> [f64; 6] {
    let (f, m) = if world {
        (w.force_world, w.torque_world)
    } else {
        (w.force, w.torque)
    };
    [f.x, f.y, f.z, m.x, m.y, m.z]
}

impl Gathered {
    fn with_capacity(instants: usize, joints: usize, actuated: Vec<usize>) -> Gathered {
        let per = instants * joints;
        let motors = actuated
            .iter()
            .map(|_| std::array::from_fn(|_| Vec::with_capacity(instants)))
            .collect();
        Gathered {
            t: Vec::with_capacity(instants),
            q: Vec::with_capacity(per),
            qd: Vec::with_capacity(per),
            qdd: Vec::with_capacity(per),
            actuation: Vec::with_capacity(per),
            wrench: Vec::with_capacity(6 * per),
            wrench_world: Vec::with_capacity(6 * per),
            ref_actuation: Vec::with_capacity(per),
            ref_wrench: Vec::with_capacity(6 * per),
            ref_q: Vec::new(),
            ref_qd: Vec::new(),
            friction: Vec::with_capacity(per),
            actuated,
            motors,
            closure: Vec::new(),
            closure_world: Vec::new(),
        }
    }

    fn record(
        &mut self,
        r: &StepResult,
        refw: Option<&[JointWrench]>,
        motion: Option<&[JointState]>,
    ) {
        self.t.push(r.time);
        for (s, w) in r.joints.iter().zip(&r.wrenches) {
            self.q.push(s.position);
            self.qd.push(s.velocity);
            self.qdd.push(s.acceleration);
            self.actuation.push(w.actuation);
            self.wrench.extend(six(w, false));
            self.wrench_world.extend(six(w, true));
        }
        for w in &r.closures {
            self.closure.extend(six(w, false));
            self.closure_world.extend(six(w, true));
        }
        for j in 0..r.joints.len() {
            self.friction
                .push(r.friction.get(j).copied().unwrap_or(0.0));
        }
        for (&j, arrays) in self.actuated.iter().zip(&mut self.motors) {
            let values = match r.motors.get(j) {
                Some(Some(m)) => [
                    m.speed,
                    m.torque,
                    m.current.unwrap_or(f64::NAN),
                    m.copper_loss.unwrap_or(f64::NAN),
                    m.power,
                    m.output,
                ],
                _ => [f64::NAN; 6],
            };
            for (a, v) in arrays.iter_mut().zip(values) {
                a.push(v);
            }
        }
        if let Some(refw) = refw {
            for w in refw {
                self.ref_actuation.push(w.actuation);
                self.ref_wrench.extend(six(w, false));
            }
        }
        if let Some(m) = motion {
            for s in m {
                self.ref_q.push(s.position);
                self.ref_qd.push(s.velocity);
            }
        }
    }
}

/// Runs `scenario` (on its model; `model`, where given, must be the scenario's) and returns
/// the run's arrays, its report as JSON text, and where the log went. The GIL is released while
/// the run steps.
///
/// Besides the joint arrays: `friction` (instants × joints, the Coulomb friction's generalized
/// force on a free joint with an actuator, 0 elsewhere) and `motors`, a dict with one entry per
/// joint with an actuator (by name), itself a dict of 1-D arrays over the instants: `speed`
/// (rad/s), `torque` (N·m), `current` (A), `copper_loss` (W), `power` (W), `output` (N·m or N),
/// NaN where not given (a current without k_t, a copper loss without k_t or R).
#[pyfunction]
#[pyo3(signature = (scenario, log = None, at = None))]
fn run<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    log: Option<PathBuf>,
    at: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let model = scenario.model.clone();
    let model_names: Vec<String> = model.joints.iter().map(|j| j.name.clone()).collect();
    let closure_names: Vec<String> = scenario
        .inner
        .closures
        .iter()
        .map(|c| c.name.clone())
        .collect();
    let mut s = scenario.inner.clone();
    apply_mimics(&model, &mut s, "scenario").map_err(err)?;
    s.validate(&model).map_err(err)?;
    let at = at.unwrap_or_else(|| scenario.report_times.clone());
    let nj = model.joints.len();
    let package_paths = scenario.package_paths.clone();
    // Room for every instant up front: no reallocation while the run steps.
    let instants = s.num_steps() + 1;
    let actuated: Vec<usize> = (0..nj)
        .filter(|&j| matches!(s.actuators.get(j), Some(Some(_))))
        .collect();
    let (report, gathered) = py.allow_threads(move || {
        let gathered = RefCell::new(Gathered::with_capacity(instants, nj, actuated));
        let observe = |r: &StepResult, refw: Option<&[JointWrench]>, m: Option<&[JointState]>| {
            gathered.borrow_mut().record(r, refw, m);
        };
        let log = log.map(|path| {
            let mut o = LogOptions::new(path);
            o.package_paths = package_paths;
            o.layout = true;
            o
        });
        let options = RunOptions {
            at: &at,
            at_origin: Some("at"),
            log,
            observe: Some(&observe),
            ..Default::default()
        };
        let out = kinetostat::run::simulate_with(model, s, &options);
        (out, gathered.into_inner())
    });
    let (report, summary) = report.map_err(err)?;
    let json = serde_json::to_string(&report)
        .map_err(|e| bad("report", format!("cannot write the report: {e}")))?;
    let n = gathered.t.len();
    let d = PyDict::new(py);
    let shape2 = [n, nj];
    let shape3 = [n, nj, 6];
    let arr = |v: Vec<f64>| v.into_pyarray(py);
    d.set_item("t", arr(gathered.t))?;
    d.set_item("q", arr(gathered.q).reshape(shape2)?)?;
    d.set_item("qd", arr(gathered.qd).reshape(shape2)?)?;
    d.set_item("qdd", arr(gathered.qdd).reshape(shape2)?)?;
    d.set_item("actuation", arr(gathered.actuation).reshape(shape2)?)?;
    d.set_item("wrench", arr(gathered.wrench).reshape(shape3)?)?;
    d.set_item("wrench_world", arr(gathered.wrench_world).reshape(shape3)?)?;
    if nj > 0 && gathered.ref_actuation.len() == n * nj {
        d.set_item(
            "reference_actuation",
            arr(gathered.ref_actuation).reshape(shape2)?,
        )?;
        d.set_item(
            "reference_wrench",
            arr(gathered.ref_wrench).reshape(shape3)?,
        )?;
    }
    if nj > 0 && gathered.ref_q.len() == n * nj {
        d.set_item("reference_q", arr(gathered.ref_q).reshape(shape2)?)?;
        d.set_item("reference_qd", arr(gathered.ref_qd).reshape(shape2)?)?;
    }
    d.set_item("friction", arr(gathered.friction).reshape(shape2)?)?;
    // Per joint with an actuator (by name): its motor's arrays, one value per instant.
    let motors = PyDict::new(py);
    for (&j, arrays) in gathered.actuated.iter().zip(gathered.motors) {
        let m = PyDict::new(py);
        for (name, a) in MOTOR_FIELDS.iter().zip(arrays) {
            m.set_item(*name, arr(a))?;
        }
        motors.set_item(&model_names[j], m)?;
    }
    d.set_item("motors", motors)?;
    // The closures' wrenches (instants × closures × 6), and their names.
    let nc = closure_names.len();
    if nc > 0 && gathered.closure.len() == 6 * n * nc {
        d.set_item("closure_wrench", arr(gathered.closure).reshape([n, nc, 6])?)?;
        d.set_item(
            "closure_wrench_world",
            arr(gathered.closure_world).reshape([n, nc, 6])?,
        )?;
    }
    d.set_item("closures", closure_names)?;
    d.set_item("report", json)?;
    d.set_item("log", summary.map(|s| s.path))?;
    Ok(d)
}

/// Runs a sweep file (or the grid points `indices` of it) and returns its results as the JSON
/// the command line writes beside its CSV, and the CSV text.
#[pyfunction]
#[pyo3(signature = (file, jobs = None, indices = None))]
fn sweep_file<'py>(
    py: Python<'py>,
    file: PathBuf,
    jobs: Option<usize>,
    indices: Option<Vec<usize>>,
) -> PyResult<(String, String, usize)> {
    let out = py.allow_threads(move || -> kinetostat::Result<(String, String, usize)> {
        let sweep = kinetostat::sweep::SweepFile::read(&file)?;
        let options = kinetostat::sweep::SweepOptions {
            jobs,
            mcap_dir: None,
            progress: None,
            shard: None,
        };
        let result = match &indices {
            None => sweep.run(&options)?,
            Some(ix) => sweep.sweep.run_indices(ix, &options)?,
        };
        let n = result.grid_size;
        Ok((result.to_json()?, result.to_csv()?, n))
    });
    out.map_err(err)
}

/// Joins sweep results (their JSON texts, in any order) into the whole sweep's JSON and CSV.
#[pyfunction]
fn merge_sweep(parts: Vec<String>) -> PyResult<(String, String)> {
    let r = kinetostat::sweep::SweepResult::merge_json(&parts).map_err(err)?;
    Ok((r.to_json().map_err(err)?, r.to_csv().map_err(err)?))
}

/// The size of a sweep file's grid.
#[pyfunction]
fn sweep_size(file: PathBuf) -> PyResult<usize> {
    Ok(kinetostat::sweep::SweepFile::read(&file)
        .map_err(err)?
        .sweep
        .len())
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Model>()?;
    m.add_class::<Scenario>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_file, m)?)?;
    m.add_function(wrap_pyfunction!(merge_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_size, m)?)?;
    m.add("KinetostatError", m.py().get_type::<KinetostatError>())?;
    let _: Option<&Bound<'_, PyArray1<f64>>> = None;
    Ok(())
}
