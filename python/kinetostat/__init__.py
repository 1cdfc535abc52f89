"""kinetostat from Python: rigid-multibody runs of robot manipulators with every joint's
reaction wrench, as numpy arrays.

The numbers come from the Rust library (the same code as the ``kinetostat`` command), not from
the command line: a run steps in Rust with the GIL released, keeps every instant in Rust, and
copies the results into numpy arrays once, when it ends.

    >>> import kinetostat as ks
    >>> scenario = ks.Scenario.from_toml("robots/three_member.toml")
    >>> run = ks.simulate(scenario.model, scenario)
    >>> run.joint("joint_a").actuation[-1]      # M12 at t = 0.5 s, N*m

The wrench convention is the library's: the force and moment the parent link exerts on the
child link through the joint, the moment about the joint frame's origin, in the joint frame's
axes (``wrench``) and in world axes (``wrench_world``); the last axis of a wrench array is
(fx, fy, fz, mx, my, mz) in N and N*m. Joint arrays follow ``model.joints``' order.

A joint with an actuator (a ``[joints.NAME.actuator]`` table of a scenario file: a gearbox and
a motor) has its motor's side at every instant, as the log's ``/actuator/<joint>`` channel:

    >>> a = run.joint("joint_a")
    >>> a.motor_torque, a.motor_speed, a.motor_current   # N*m, rad/s, A (None without one)
    >>> run.motors["joint_a"]["copper_loss"]             # the same arrays, by joint and name
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

from ._native import KinetostatError, Model, Scenario
from . import _native

__all__ = [
    "KinetostatError",
    "Model",
    "Scenario",
    "Run",
    "JointView",
    "MOTOR_FIELDS",
    "simulate",
    "sweep",
    "SweepResult",
]


@dataclass(frozen=True)
class JointView:
    """One joint's columns of a run (views into the run's arrays, no copies)."""

    name: str
    index: int
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    actuation: np.ndarray
    wrench: np.ndarray
    wrench_world: np.ndarray
    reference_actuation: Optional[np.ndarray]
    reference_wrench: Optional[np.ndarray]
    #: The Coulomb friction's generalized force on the joint (N*m or N): its actuator's
    #: friction on a free joint, 0 elsewhere.
    friction: Optional[np.ndarray] = None
    #: The motor's side of a joint with an actuator (None for a joint without one), one value
    #: per instant: speed omega = N qd (rad/s), torque tau_m (N*m), current tau_m/k_t (A),
    #: copper loss I^2 R (W) -- NaN where k_t (and R) are not given --, mechanical power
    #: tau_m omega (W), and the gearbox's output torque on the joint (N*m, or N).
    motor_speed: Optional[np.ndarray] = None
    motor_torque: Optional[np.ndarray] = None
    motor_current: Optional[np.ndarray] = None
    motor_copper_loss: Optional[np.ndarray] = None
    motor_power: Optional[np.ndarray] = None
    motor_output: Optional[np.ndarray] = None


#: The names of a motor's arrays in ``Run.motors[joint]`` (and, prefixed ``motor_``, of a
#: :class:`JointView`'s attributes).
MOTOR_FIELDS = ("speed", "torque", "current", "copper_loss", "power", "output")


class Run:
    """The results of one run, every instant t = 0, dt, ..., duration.

    Arrays (float64): ``t`` (N), ``q``, ``qd``, ``qdd``, ``actuation`` (N x joints), ``wrench``
    and ``wrench_world`` (N x joints x 6). Where the run has a reference (the seed arm's closed
    form, Newton-Euler, or forward dynamics): ``reference_actuation``, ``reference_wrench``
    and their differences ``actuation_error`` and ``wrench_error`` (simulated minus reference);
    for runs with free joints also ``reference_q`` and ``reference_qd``.

    Actuators: ``friction`` (N x joints), the Coulomb friction's generalized force on a free
    joint with an actuator (N*m or N; 0 on the other joints), and ``motors``, per joint with an
    actuator (by name, in model order) a dict of arrays (N) over :data:`MOTOR_FIELDS`:
    ``speed`` (rad/s), ``torque`` (N*m), ``current`` (A), ``copper_loss`` (W), ``power``
    (tau_m omega, W), ``output`` (the gearbox's output torque on the joint, N*m or N); the
    current and copper loss are NaN where k_t (and R) are not given. ``motors`` is empty for a
    run without actuators. :meth:`joint` gives the same arrays as ``motor_<field>``.
    """

    def __init__(
        self,
        model: Model,
        scenario: Scenario,
        arrays: Dict[str, Any],
        at: Optional[List[float]] = None,
    ):
        self._at = at
        self.model = model
        self.scenario = scenario
        self.joints: List[str] = list(model.joints)
        self.t: np.ndarray = arrays["t"]
        self.q: np.ndarray = arrays["q"]
        self.qd: np.ndarray = arrays["qd"]
        self.qdd: np.ndarray = arrays["qdd"]
        self.actuation: np.ndarray = arrays["actuation"]
        self.wrench: np.ndarray = arrays["wrench"]
        self.wrench_world: np.ndarray = arrays["wrench_world"]
        self.reference_actuation: Optional[np.ndarray] = arrays.get("reference_actuation")
        self.reference_wrench: Optional[np.ndarray] = arrays.get("reference_wrench")
        self.reference_q: Optional[np.ndarray] = arrays.get("reference_q")
        self.reference_qd: Optional[np.ndarray] = arrays.get("reference_qd")
        self.friction: np.ndarray = arrays["friction"]
        self.motors: Dict[str, Dict[str, np.ndarray]] = dict(arrays["motors"])
        self.actuation_error = (
            None if self.reference_actuation is None else self.actuation - self.reference_actuation
        )
        self.wrench_error = (
            None if self.reference_wrench is None else self.wrench - self.reference_wrench
        )
        #: The closures' names (a scenario's ``[[closures]]``), and their wrenches: the parent
        #: link on the child link, about the closure's origin, in the closure frame's axes and
        #: in world axes (N x closures x 6, force then moment), where the run has closures.
        self.closures: List[str] = list(arrays.get("closures", []))
        self.closure_wrench: Optional[np.ndarray] = arrays.get("closure_wrench")
        self.closure_wrench_world: Optional[np.ndarray] = arrays.get("closure_wrench_world")
        #: The run's report, as the command line's ``--json`` gives it (a dict).
        self.report: Dict[str, Any] = json.loads(arrays["report"])
        #: The MCAP file written, if the run was logged.
        self.log: Optional[str] = arrays.get("log")

    @property
    def sizing(self) -> Dict[str, Any]:
        """The sizing report (peaks, RMS, energy, bearing loads, ratings), as a dict."""
        return self.report["sizing"]

    @property
    def reference(self) -> Optional[str]:
        """The kind of reference: "closed_form", "rnea", "forward_dynamics", "closed_chain",
        "closed_chain_forward" (loops that move freely), or None."""
        return self.report.get("reference")

    def joint(self, name: str) -> JointView:
        """The columns of one joint, by name."""
        try:
            j = self.joints.index(name)
        except ValueError:
            raise KinetostatError(
                f'joint "{name}": robot "{self.model.name}" has no such joint; its joints are '
                + ", ".join(self.joints)
            ) from None
        ra = self.reference_actuation
        rw = self.reference_wrench
        motor = self.motors.get(name)
        motor_arrays = {f"motor_{f}": None if motor is None else motor[f] for f in MOTOR_FIELDS}
        return JointView(
            name=name,
            index=j,
            t=self.t,
            q=self.q[:, j],
            qd=self.qd[:, j],
            qdd=self.qdd[:, j],
            actuation=self.actuation[:, j],
            wrench=self.wrench[:, j, :],
            wrench_world=self.wrench_world[:, j, :],
            reference_actuation=None if ra is None else ra[:, j],
            reference_wrench=None if rw is None else rw[:, j, :],
            friction=self.friction[:, j],
            **motor_arrays,
        )

    def to_pandas(self):
        """A pandas DataFrame, one row per instant, columns ``t`` and ``<joint>.<quantity>``
        (q, qd, qdd, actuation, fx ... mz in joint axes, and the reference's actuation; for a
        joint with an actuator also friction and motor_speed ... motor_output)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Run.to_pandas needs pandas: pip install pandas") from e
        cols: Dict[str, np.ndarray] = {"t": self.t}
        names = ["fx", "fy", "fz", "mx", "my", "mz"]
        for j, name in enumerate(self.joints):
            cols[f"{name}.q"] = self.q[:, j]
            cols[f"{name}.qd"] = self.qd[:, j]
            cols[f"{name}.qdd"] = self.qdd[:, j]
            cols[f"{name}.actuation"] = self.actuation[:, j]
            for k, c in enumerate(names):
                cols[f"{name}.{c}"] = self.wrench[:, j, k]
            if self.reference_actuation is not None:
                cols[f"{name}.reference_actuation"] = self.reference_actuation[:, j]
            if name in self.motors:
                cols[f"{name}.friction"] = self.friction[:, j]
                for f in MOTOR_FIELDS:
                    cols[f"{name}.motor_{f}"] = self.motors[name][f]
        return pd.DataFrame(cols)

    def write_mcap(self, path: "os.PathLike[str] | str") -> str:
        """Writes the run as an MCAP log for Foxglove (with its layout beside it). The run is
        deterministic, so this runs the same scenario again with the log on; the arrays of
        that run equal this one's."""
        again = _native.run(self.scenario, log=os.fspath(path), at=self._at)
        return again["log"]

    def __repr__(self) -> str:
        return (
            f"Run({self.model.name!r}: {len(self.t)} instants, {len(self.joints)} joints, "
            f"reference {self.reference})"
        )


def simulate(
    model: Optional[Model],
    scenario: Scenario,
    log: "Optional[os.PathLike[str] | str]" = None,
    at: Optional[Sequence[float]] = None,
) -> Run:
    """Runs ``scenario`` and returns every instant's results as a :class:`Run`.

    ``model`` is the scenario's robot (``scenario.model``; None takes it from the scenario).
    ``log``: an MCAP file to write the run to. ``at``: report times (s) for ``run.report``
    (default: the scenario file's, else the end of the run). Raises :class:`KinetostatError`
    with the command line's message if anything is wrong.
    """
    if model is not None and model.name != scenario.model.name:
        raise KinetostatError(
            f'simulate: the scenario is for robot "{scenario.model.name}", '
            f'not for "{model.name}"'
        )
    times = None if at is None else [float(x) for x in at]
    arrays = _native.run(scenario, log=None if log is None else os.fspath(log), at=times)
    return Run(scenario.model, scenario, arrays, times)


class SweepResult:
    """A sweep's rows: ``rows`` (a list of dicts, as the JSON beside the CSV holds them),
    ``worst`` (per joint and quantity, the worst case and where), ``best`` (per joint with a
    rated actuator, the run passing every verdict of its motor and gearbox with the largest
    smallest margin, or the closest run marked ``feasible: False``), ``csv`` (the CSV text,
    byte for byte what ``kinetostat sweep`` writes) and ``json`` (the JSON text)."""

    def __init__(self, json_text: str, csv_text: str):
        self.json = json_text
        self.csv = csv_text
        data = json.loads(json_text)
        self.parameters: List[str] = data["parameters"]
        self.joints: List[str] = data["joints"]
        self.rows: List[Dict[str, Any]] = data["rows"]
        self.worst: List[Dict[str, Any]] = data["worst"]
        self.best: List[Dict[str, Any]] = data.get("best", [])

    def write_csv(self, path: "os.PathLike[str] | str") -> None:
        with open(path, "w", newline="") as f:
            f.write(self.csv)

    def __len__(self) -> int:
        return len(self.rows)

    def __repr__(self) -> str:
        return f"SweepResult({len(self.rows)} runs over {self.parameters})"


def _ray_chunk(file: str, indices: List[int]) -> str:
    json_text, _csv, _n = _native.sweep_file(file, jobs=1, indices=indices)
    return json_text


def sweep(
    file: "os.PathLike[str] | str",
    engine: str = "local",
    jobs: Optional[int] = None,
    chunk: Optional[int] = None,
) -> SweepResult:
    """Runs a sweep file's grid and returns its rows.

    ``engine="local"`` runs it on this machine's cores (rayon, ``jobs`` threads). ``"ray"`` runs
    it as Ray tasks on whatever cluster ``ray.init()`` connected to (a local one if none): each
    task runs a chunk of ``chunk`` grid points in the Rust core, and the chunks are merged as
    ``kinetostat sweep merge`` merges shards, so the rows, the CSV and the JSON are identical to
    the local sweep's. The sweep file and the files it names must be readable at the same path
    on every worker.
    """
    file = os.path.abspath(os.fspath(file))
    if engine == "local":
        json_text, csv_text, _n = _native.sweep_file(file, jobs=jobs)
        return SweepResult(json_text, csv_text)
    if engine != "ray":
        raise KinetostatError(f'sweep: engine "{engine}" is not one of "local", "ray"')
    if chunk is not None and (not isinstance(chunk, int) or chunk < 1):
        raise KinetostatError(
            f"sweep: chunk = {chunk!r} must be a whole number of grid points, at least 1"
        )
    import ray  # the optional dependency

    if not ray.is_initialized():
        ray.init()
    n = _native.sweep_size(file)
    if chunk is None:
        workers = max(1, int(ray.cluster_resources().get("CPU", 1)))
        chunk = max(1, -(-n // (4 * workers)))
    task = ray.remote(_ray_chunk)
    futures = [
        task.remote(file, list(range(k, min(k + chunk, n)))) for k in range(0, n, chunk)
    ]
    parts = ray.get(futures)
    json_text, csv_text = _native.merge_sweep(parts)
    return SweepResult(json_text, csv_text)
