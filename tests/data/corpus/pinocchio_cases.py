#!/usr/bin/env python3
"""Writes the corpus's outside truth: Pinocchio's inverse dynamics for every URDF it loads.

Run once by hand (not in CI) from this folder, with Pinocchio installed
(`python3 -m venv v && v/bin/pip install pin==4.1.0 numpy`):

    v/bin/python pinocchio_cases.py

For each `example-robot-data/**/*.urdf` it writes `pinocchio/<same path>.rnea.json` with two
cases in the format of `tests/data/pinocchio/*.rnea.json`:

- case 0, held still: every movable joint at zero, or at the nearer limit where zero is outside
  its <limit> (kinetostat's hold-still position), no velocity, no acceleration, no load. Only
  masses and centres of mass enter these numbers.
- case 1, moving: random positions inside the limits, random velocities and accelerations, and a
  random force at a point of a random link. The links' inertia tensors enter here, as written in
  the file (Pinocchio takes them as given).

A link with zero mass and a non-zero inertia tensor (Bolt's feet) is given to Pinocchio with its
tensor set to zero, since kinetostat loads such a link massless (the file's `adjusted` field
lists them); with the tensor kept, Pinocchio's efforts differ by the feet's I·α, 4e-7 relative.

Pinocchio's `<mimic>` handling is off (its default): every movable joint is its own coordinate,
which is how the test drives them. `expected_warnings.json` lists, per file, what a loader must warn about (found with numpy and
Python's XML reader, see `expected_warnings`). The files Pinocchio refuses are listed in
`pinocchio/refused.txt` with its message (urdfdom's own message goes to stderr).
"""

import json
import math
import pathlib
import sys
import tempfile
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

HERE = pathlib.Path(__file__).resolve().parent
CORPUS = HERE / "example-robot-data"
OUT = HERE / "pinocchio"
GRAVITY = [0.0, 0.0, -9.81]
CONVENTION = (
    "wrench = the force and moment that the parent link exerts on the child link through the "
    "joint, moment about the child link frame's origin, both in the child link frame's axes (SI "
    "units). Fixed joints are not listed: the bodies they weld count as one. The load is a force "
    "given in world axes, applied at a point given in the load link's frame."
)


def joint_kind(jmodel):
    name = jmodel.shortname()
    if "RUB" in name:  # revolute unbounded (continuous): q = (cos, sin)
        return "continuous"
    if "JointModelR" in name:
        return "revolute"
    if "JointModelP" in name:
        return "prismatic"
    raise ValueError(f"unexpected joint {name}")


def hold_position(model, j):
    """Zero, or the nearer limit where zero is outside [lower, upper]."""
    idx = model.joints[j].idx_q
    lo, hi = model.lowerPositionLimit[idx], model.upperPositionLimit[idx]
    if lo <= 0.0 <= hi or not (np.isfinite(lo) and np.isfinite(hi)) or lo > hi:
        return 0.0
    return lo if abs(lo) < abs(hi) else hi


def configuration(model, angles):
    q = np.zeros(model.nq)
    for j in range(1, model.njoints):
        jm = model.joints[j]
        if joint_kind(jm) == "continuous":
            q[jm.idx_q] = math.cos(angles[j])
            q[jm.idx_q + 1] = math.sin(angles[j])
        else:
            q[jm.idx_q] = angles[j]
    return q


def case(model, data, angles, v, a, load):
    q = configuration(model, angles)
    fext = pin.StdVec_Force()
    for _ in range(model.njoints):
        fext.append(pin.Force.Zero())
    if load is not None:
        fid = model.getFrameId(load["link"], pin.BODY)
        frame = model.frames[fid]
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        # The force in world axes at a point of the link, as a spatial force on the parent joint
        # of the link's frame, in that joint's local frame.
        point_world = data.oMf[fid].act(np.array(load["point_in_link"]))
        f_world = pin.Force(np.array(load["force_world"]), np.cross(point_world, load["force_world"]))
        fext[frame.parentJoint] = data.oMi[frame.parentJoint].actInv(f_world)
    tau = pin.rnea(model, data, q, v, a, fext)
    position, velocity, acceleration, effort, wrench = {}, {}, {}, {}, {}
    for j in range(1, model.njoints):
        jm = model.joints[j]
        name = model.names[j]
        position[name] = angles[j]
        velocity[name] = float(v[jm.idx_v])
        acceleration[name] = float(a[jm.idx_v])
        effort[name] = float(tau[jm.idx_v])
        f = data.f[j]
        wrench[name] = {"force": list(map(float, f.linear)), "torque": list(map(float, f.angular))}
    return {
        "position": position,
        "velocity": velocity,
        "acceleration": acceleration,
        "load": load,
        "effort": effort,
        "wrench": wrench,
    }


def rpy_matrix(rpy):
    r, p, y = rpy
    rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    return rz @ ry @ rx


def expected_warnings(path):
    """What a URDF holds that a rigid-body loader must warn about, found with numpy and the
    standard library's XML reader: links whose inertia no rigid body has (and whether they can
    move), massless links with a tensor, <mimic> elements that couple nothing, and <texture>
    elements without a filename."""
    robot = ET.parse(path).getroot()
    links = {l.get("name"): l for l in robot.findall("link")}
    joints = robot.findall("joint")
    parent_joint = {j.find("child").get("link"): j for j in joints}
    joint_type = {j.get("name"): j.get("type") for j in joints}

    def moves(link):
        while link in parent_joint:
            j = parent_joint[link]
            if j.get("type") != "fixed":
                return True
            link = j.find("parent").get("link")
        return False

    inertia = []
    for name, l in links.items():
        inertial = l.find("inertial")
        if inertial is None:
            continue
        mass = float(inertial.find("mass").get("value"))
        i = inertial.find("inertia")
        v = {k: float(i.get(k)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
        tensor = np.array(
            [
                [v["ixx"], v["ixy"], v["ixz"]],
                [v["ixy"], v["iyy"], v["iyz"]],
                [v["ixz"], v["iyz"], v["izz"]],
            ]
        )
        if mass == 0.0:
            if np.any(tensor != 0.0):
                inertia.append({"link": name, "defect": "massless", "moves": moves(name)})
            continue
        lam = np.sort(np.linalg.eigvalsh(tensor))
        tol = 1e-9 * np.max(np.abs(lam))
        defect = None
        if lam[0] < -tol:
            defect = "negative"
        elif lam[2] > lam[0] + lam[1] + tol:
            defect = "triangle"
        if defect:
            inertia.append(
                {"link": name, "defect": defect, "moves": moves(name), "moments": list(map(float, lam))}
            )
    names = set(joint_type)
    ignored_mimics = []
    for j in joints:
        m = j.find("mimic")
        if m is None:
            continue
        leader = m.get("joint")
        if leader not in names:
            why = "unknown leader"
        elif leader == j.get("name"):
            why = "itself"
        elif j.get("type") == "fixed":
            why = "fixed follower"
        elif joint_type[leader] == "fixed":
            why = "fixed leader"
        else:
            continue
        ignored_mimics.append({"joint": j.get("name"), "why": why})
    textures = sum(1 for t in robot.iter("texture") if t.get("filename") is None)
    return {"inertia": inertia, "ignored_mimics": ignored_mimics, "empty_textures": textures}


def main():
    rng = np.random.default_rng(20261215)
    refused = []
    files = sorted(CORPUS.rglob("*.urdf"))
    expected = {}
    for path in files:
        rel = path.relative_to(CORPUS)
        try:
            expected[str(rel)] = expected_warnings(path)
        except Exception as e:  # noqa: BLE001 -- a file the standard reader cannot take
            expected[str(rel)] = {"error": str(e)}
        # A link with zero mass and a non-zero tensor is massless for kinetostat (a body without
        # mass has no rotational inertia); Pinocchio would keep the tensor. Give Pinocchio the
        # same body, by zeroing those tensors in a copy, and say so in the file.
        tree = ET.parse(path)
        adjusted = []
        for link in tree.getroot().findall("link"):
            inertial = link.find("inertial")
            if inertial is None or float(inertial.find("mass").get("value")) != 0.0:
                continue
            inertia = inertial.find("inertia")
            if any(float(inertia.get(k)) != 0.0 for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")):
                for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
                    inertia.set(k, "0")
                adjusted.append(f"link {link.get('name')}: zero mass, its inertia tensor set to zero")
        source = path
        if adjusted:
            tmp = tempfile.NamedTemporaryFile("wb", suffix=".urdf", delete=False)
            tree.write(tmp)
            tmp.close()
            source = pathlib.Path(tmp.name)
        try:
            model = pin.buildModelFromUrdf(str(source))
        except Exception as e:  # noqa: BLE001 -- Pinocchio's refusals are what we record
            message = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
            refused.append(f"{rel}: {message.replace(str(path), path.name)}")
            continue
        model.gravity.linear = np.array(GRAVITY)
        data = model.createData()
        still = [0.0] + [hold_position(model, j) for j in range(1, model.njoints)]
        cases = [case(model, data, still, np.zeros(model.nv), np.zeros(model.nv), None)]
        angles = [0.0]
        for j in range(1, model.njoints):
            idx = model.joints[j].idx_q
            lo, hi = model.lowerPositionLimit[idx], model.upperPositionLimit[idx]
            kind = joint_kind(model.joints[j])
            if kind == "continuous" or not (np.isfinite(lo) and np.isfinite(hi)) or lo >= hi:
                lo, hi = (-math.pi, math.pi) if kind != "prismatic" else (-0.1, 0.1)
            angles.append(float(rng.uniform(lo, hi)))
        v = rng.uniform(-1.0, 1.0, model.nv)
        a = rng.uniform(-2.0, 2.0, model.nv)
        bodies = [f.name for f in model.frames if f.type == pin.BODY and f.parentJoint > 0]
        load = None
        if bodies:
            load = {
                "link": bodies[int(rng.integers(len(bodies)))],
                "point_in_link": list(map(float, rng.uniform(-0.05, 0.05, 3))),
                "force_world": list(map(float, rng.uniform(-10.0, 10.0, 3))),
            }
        cases.append(case(model, data, angles, v, a, load))
        out = OUT / rel.with_suffix(".rnea.json")
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(
            json.dumps(
                {
                    "robot": path.name,
                    "pinocchio": pin.__version__,
                    "adjusted": adjusted,
                    "gravity": GRAVITY,
                    "convention": CONVENTION,
                    "cases": cases,
                },
                indent=1,
            )
            + "\n"
        )
    (HERE / "expected_warnings.json").write_text(json.dumps(expected, indent=1, sort_keys=True) + "\n")
    (OUT / "refused.txt").write_text("".join(r + "\n" for r in refused))
    print(f"{len(files)} files, {len(files) - len(refused)} loaded, refused:", *refused, sep="\n  ")


if __name__ == "__main__":
    sys.exit(main())
