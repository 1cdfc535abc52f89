#!/usr/bin/env python3
"""Turns each benchmarked URDF into the file MuJoCo compiles, and writes what the C program needs.

For every model of MODELS this writes, into OUT (default target/peers/mj):
  NAME.urdf  the URDF without its <visual>, <collision>, <gazebo> and <transmission> elements,
             with <mujoco><compiler fusestatic="false" inertiafromgeom="false"
             balanceinertia="false" discardvisual="true"/></mujoco> in its <robot>: every link
             stays a body with exactly the URDF's mass, centre of mass and inertia (nothing is
             fused, taken from geometry or "balanced"), and there is no geometry, so no contact.
  NAME.spec  a small text file read by mujoco_bench.c: time step, the period the laws are
             replayed over, the loaded body and its force, one motion law per joint, and the
             reference it checks MuJoCo's model against, computed here from the URDF alone:
             the total mass and, at one held-still pose (q given, zero velocity and
             acceleration), every joint's effort under gravity, the same under gravity plus
             the force (at the loaded body's centre of mass, its origin when massless; MuJoCo's
             xfrc_applied acts there), and the joint's diagonal entry of the mass matrix
             (which checks the inertia tensors too, not only masses and centres of mass).

Standard library only: the URDF's kinematics and statics here are independent of both MuJoCo
and kinetostat.
"""

import argparse
import math
import pathlib
import sys
import xml.etree.ElementTree as ET

ROOT = pathlib.Path(__file__).resolve().parents[2]
GRAVITY = (0.0, 0.0, -9.81)
HOLD_T = 0.37  # s: the held-still pose is every law's position at this time


def generic_laws(joints):
    """q_k(t) = 0.3 sin(1.3 t + k), k = 0, 1, ... in joint order."""
    return [(j, ("sin", 0.0, 0.3, 1.3, float(k))) for k, j in enumerate(joints)]


# name, URDF (relative to the repository), dt, period over which time wraps (s), loaded link,
# force (N, world axes), laws (None: the generic ones).
MODELS = [
    ("three_member", "robots/three_member.urdf", 1e-4, 0.5, "gripper_d", (2.0, -3.0, 4.0),
     # robots/three_member.toml: phi2 = -0.4 cos^2(pi t / 2), S3 = 1.2 - 8 t^3 (t in [0, 0.5]).
     [("joint_a", ("cos2", -0.4, math.pi / 2)), ("joint_b", ("cubic", 1.2, -8.0))]),
    ("ur5", "robots/ur5.urdf", 1e-3, 1000.0, "tool0", (0.0, 0.0, -19.62), None),
] + [
    (f"chain_{n}", f"benches/peers/chains/chain_{n}.urdf", 1e-3, 1000.0, f"link_{n}",
     (2.0, -3.0, 4.0), None)
    for n in (4, 8, 16, 32, 64)
]


def law_q(law, t):
    kind = law[0]
    if kind == "sin":
        _, off, a, w, ph = law
        return off + a * math.sin(w * t + ph)
    if kind == "cos2":
        _, a, w = law
        return a * math.cos(w * t) ** 2
    if kind == "cubic":
        _, c0, c3 = law
        return c0 + c3 * t ** 3
    raise ValueError(kind)


# ---- small 3-D algebra -------------------------------------------------------------------------

def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def mat_vec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def add(a, b):
    return [x + y for x, y in zip(a, b)]


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def scale(s, a):
    return [s * x for x in a]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def rpy_matrix(r, p, y):
    """URDF's fixed-axis roll, pitch, yaw: R = Rz(y) Ry(p) Rx(r)."""
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]


def axis_angle(axis, q):
    x, y, z = axis
    c, s = math.cos(q), math.sin(q)
    t = 1 - c
    return [
        [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
        [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
        [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
    ]


def floats(text, default):
    return [float(v) for v in text.split()] if text else list(default)


# ---- the URDF ----------------------------------------------------------------------------------

def read_urdf(path):
    robot = ET.parse(path).getroot()
    links = {}
    for l in robot.findall("link"):
        mass, com = 0.0, [0.0, 0.0, 0.0]
        inertia = [[0.0] * 3 for _ in range(3)]
        inertial = l.find("inertial")
        if inertial is not None:
            m = inertial.find("mass")
            mass = float(m.get("value")) if m is not None else 0.0
            o = inertial.find("origin")
            rot = rpy_matrix(0, 0, 0)
            if o is not None:
                com = floats(o.get("xyz"), (0, 0, 0))
                rot = rpy_matrix(*floats(o.get("rpy"), (0, 0, 0)))
            i = inertial.find("inertia")
            if i is not None:
                g = {k: float(i.get(k, "0")) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
                ic = [[g["ixx"], g["ixy"], g["ixz"]], [g["ixy"], g["iyy"], g["iyz"]],
                      [g["ixz"], g["iyz"], g["izz"]]]
                # About the centre of mass, in the link frame's axes.
                inertia = mat_mul(mat_mul(rot, ic), transpose(rot))
        links[l.get("name")] = (mass, com, inertia)
    joints = []
    for j in robot.findall("joint"):
        o = j.find("origin")
        xyz = floats(o.get("xyz") if o is not None else None, (0, 0, 0))
        rpy = floats(o.get("rpy") if o is not None else None, (0, 0, 0))
        a = j.find("axis")
        axis = floats(a.get("xyz") if a is not None else None, (1, 0, 0))
        n = math.sqrt(dot(axis, axis))
        joints.append({
            "name": j.get("name"), "type": j.get("type"),
            "parent": j.find("parent").get("link"), "child": j.find("child").get("link"),
            "xyz": xyz, "rot": rpy_matrix(*rpy), "axis": [v / n for v in axis],
        })
    return robot, links, joints


def mujoco_urdf(robot):
    """The URDF text MuJoCo compiles (see the module doc)."""
    for link in robot.findall("link"):
        for tag in ("visual", "collision"):
            for e in link.findall(tag):
                link.remove(e)
    for tag in ("gazebo", "transmission", "mujoco"):
        for e in robot.findall(tag):
            robot.remove(e)
    mj = ET.Element("mujoco")
    ET.SubElement(mj, "compiler", fusestatic="false", inertiafromgeom="false",
                  balanceinertia="false", discardvisual="true")
    robot.insert(0, mj)
    ET.indent(robot)
    return ET.tostring(robot, encoding="unicode") + "\n"


def statics(links, joints, q, load_link, force):
    """Total mass, and per moving joint: the effort holding the pose q still under gravity, the
    same under gravity plus `force` at `load_link`'s centre of mass (world axes), and the
    joint's diagonal entry of the joint-space mass matrix at q (the inertia of everything
    beyond it about its axis, or the mass beyond it for a prismatic joint)."""
    children = {j["parent"] for j in joints} | {j["child"] for j in joints}
    roots = children - {j["child"] for j in joints}
    assert len(roots) == 1, roots
    pose = {roots.pop(): ([0.0, 0.0, 0.0], [[1, 0, 0], [0, 1, 0], [0, 0, 1]])}
    frames = {}  # joint name -> (origin, world axis)
    pending = list(joints)
    while pending:  # parents before children
        rest = []
        for j in pending:
            if j["parent"] not in pose:
                rest.append(j)
                continue
            p, r = pose[j["parent"]]
            o = add(p, mat_vec(r, j["xyz"]))
            rj = mat_mul(r, j["rot"])
            a = mat_vec(rj, j["axis"])
            qj = q.get(j["name"], 0.0)
            if j["type"] in ("revolute", "continuous"):
                rc, pc = mat_mul(rj, axis_angle(j["axis"], qj)), o
            elif j["type"] == "prismatic":
                rc, pc = rj, add(o, scale(qj, a))
            else:
                rc, pc = rj, o
            pose[j["child"]] = (pc, rc)
            frames[j["name"]] = (o, a, j)
        assert len(rest) < len(pending), "the URDF is not a tree"
        pending = rest
    sub_tree = {}

    def below(link):
        if link not in sub_tree:
            s = [link]
            for j in joints:
                if j["parent"] == link:
                    s += below(j["child"])
            sub_tree[link] = s
        return sub_tree[link]

    def com(link):
        p, r = pose[link]
        return add(p, mat_vec(r, links[link][1]))

    def inertia_about(link, o, a):
        """a' I a of `link` about the axis through o along a (world)."""
        m, _, ic = links[link]
        r = pose[link][1]
        iw = mat_mul(mat_mul(r, ic), transpose(r))
        d = sub(com(link), o)
        return dot(a, mat_vec(iw, a)) + m * (dot(d, d) - dot(d, a) ** 2)

    total = sum(link[0] for link in links.values())
    out = {}
    for name, (o, a, j) in frames.items():
        if j["type"] == "fixed":
            continue
        tau = []
        for with_force in (False, True):
            f_loads = [(com(l), scale(links[l][0], GRAVITY)) for l in below(j["child"])]
            if with_force and load_link in below(j["child"]):
                f_loads.append((com(load_link), list(force)))
            if j["type"] == "prismatic":
                t = -dot(a, [sum(f[i] for _, f in f_loads) for i in range(3)])
            else:
                t = -dot(a, [sum(c[i] for c in (cross(sub(p, o), f) for p, f in f_loads))
                              for i in range(3)])
            tau.append(t)
        if j["type"] == "prismatic":
            tau.append(sum(links[l][0] for l in below(j["child"])))
        else:
            tau.append(sum(inertia_about(l, o, a) for l in below(j["child"])))
        out[name] = tau
    return total, out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "target" / "peers" / "mj")
    ap.add_argument("--models", nargs="*", help="names of MODELS to write (default: all)")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for name, rel, dt, period, load_link, force, laws in MODELS:
        if args.models and name not in args.models:
            continue
        robot, links, joints = read_urdf(ROOT / rel)
        moving = [j["name"] for j in joints if j["type"] != "fixed"]
        laws = laws or generic_laws(moving)
        assert [j for j, _ in laws] == moving, (name, laws, moving)
        q_hold = {j: law_q(law, HOLD_T) for j, law in laws}
        total, tau = statics(links, joints, q_hold, load_link, force)
        (args.out / f"{name}.urdf").write_text(mujoco_urdf(robot))
        lines = [
            f"# {name}: written by benches/peers/prepare.py from {rel}",
            f"dt {dt!r}",
            f"period {period!r}",
            f"load {load_link} {force[0]!r} {force[1]!r} {force[2]!r}",
            # Where the force acts, in the loaded link's frame: its centre of mass (MuJoCo's
            # xfrc_applied acts there; pinocchio_bench.cpp applies it there too).
            "load_com {!r} {!r} {!r}".format(*links[load_link][1]),
            f"total_mass {total!r}",
        ]
        for j, law in laws:
            lines.append(f"law {j} {law[0]} " + " ".join(repr(float(v)) for v in law[1:]))
        for j in moving:
            lines.append(f"hold {j} {q_hold[j]!r} {tau[j][0]!r} {tau[j][1]!r} {tau[j][2]!r}")
        (args.out / f"{name}.spec").write_text("\n".join(lines) + "\n")
        print(f"wrote {args.out / name}.urdf and .spec")
    return 0


if __name__ == "__main__":
    sys.exit(main())
