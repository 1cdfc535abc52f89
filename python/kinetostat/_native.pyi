"""Type stubs of the compiled module (kinetostat._native)."""

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

class KinetostatError(Exception):
    """A bad file, expression, name or number, or a run that failed; the message is the
    command line's (the file, the element, what is wrong)."""

class Model:
    """A robot loaded from URDF (immutable)."""

    @staticmethod
    def from_urdf(path: str, package_paths: Optional[Sequence[str]] = None) -> "Model":
        """Loads a URDF file; package_paths are folders to find package:// meshes in."""
    @property
    def name(self) -> str: ...
    @property
    def links(self) -> List[str]:
        """Link names, in model order."""
    @property
    def joints(self) -> List[str]:
        """Joint names, in model order (the order of every per-joint array)."""
    @property
    def joint_types(self) -> List[str]:
        """"fixed", "revolute", "continuous" or "prismatic" per joint."""
    @property
    def limits(self) -> Dict[str, Optional[Dict[str, float]]]:
        """Per joint, its <limit> (lower, upper, effort, velocity), or None."""
    @property
    def masses(self) -> Dict[str, float]:
        """Per link, its mass (kg)."""
    @property
    def warnings(self) -> List[str]:
        """The loader's warnings."""

Law = Union[str, float, Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]]
Component = Union[str, float]

class Scenario:
    """One drive per joint, the loads, gravity, the time step and the duration."""

    def __init__(
        self,
        model: Model,
        dt: float = 1e-3,
        duration: float = 1.0,
        gravity: Tuple[float, float, float] = (0.0, 0.0, -9.81),
    ) -> None:
        """Every joint held still (at zero or its nearest limit), no loads."""
    @staticmethod
    def from_toml(path: str) -> "Scenario":
        """Reads a scenario file, with its robot."""
    @property
    def model(self) -> Model: ...
    dt: float
    duration: float
    gravity: Tuple[float, float, float]
    @property
    def report_times(self) -> List[float]: ...
    @property
    def drives(self) -> List[str]:
        """"fixed", "prescribed" or "effort" per joint."""
    @property
    def laws(self) -> List[Optional[str]]: ...
    def prescribe(self, joint: str, law: Law) -> None:
        """An expression of t (rad or m), a number, or samples (t, q) for a C² spline."""
    def effort(self, joint: str, effort: Component, q0: float = 0.0, v0: float = 0.0) -> None:
        """An applied effort (N·m or N): forward dynamics from (q0, v0)."""
    def passive(self, joint: str, q0: float = 0.0, v0: float = 0.0) -> None:
        """Free, with the URDF's damping only."""
    def load(
        self,
        link: str,
        point: Tuple[float, float, float] = (0.0, 0.0, 0.0),
        force: Optional[Sequence[Component]] = None,
        torque: Optional[Sequence[Component]] = None,
        axes: str = "world",
    ) -> None:
        """A force (N) and torque (N·m) at a point of a link (link frame, m)."""

def run(scenario: Scenario, log: Optional[str] = None, at: Optional[List[float]] = None) -> Dict[str, Any]:
    """The run's arrays ("t", "q", "qd", "qdd", "actuation", "wrench", "wrench_world", the
    reference's where there is one), "friction" (instants x joints: the Coulomb friction's
    generalized force on a free joint with an actuator, N*m or N, 0 elsewhere), "motors" (per
    joint with an actuator, by name: a dict of 1-D arrays over the instants, "speed" rad/s,
    "torque" N*m, "current" A, "copper_loss" W -- NaN where k_t (and R) are not given --,
    "power" W, "output" N*m or N), "report" (JSON text) and "log" (the MCAP path or None)."""
def sweep_file(file: str, jobs: Optional[int] = None, indices: Optional[List[int]] = None) -> Tuple[str, str, int]: ...
def merge_sweep(parts: List[str]) -> Tuple[str, str]: ...
def sweep_size(file: str) -> int: ...
