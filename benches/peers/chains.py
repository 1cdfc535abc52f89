#!/usr/bin/env python3
"""Writes the serial chains the peer benchmark and benches/chains.rs run on.

benches/peers/chains/chain_N.urdf for N = 4, 8, 16, 32, 64: a fixed base link and N moving
links on N revolute joints, axes alternating Y, Z, Y, ... Every moving link is a 0.1 m box
along its X axis (0.1 x 0.02 x 0.02 m), mass 1 kg, centre of mass at its middle, its inertia
the box's about that centre (diagonal); joint k sits at the tip of link k-1 (0.1 m along X;
the first at the base's origin). Limits +-pi, effort 100 N m, velocity 10 rad/s. No visual or
collision geometry, so MuJoCo and kinetostat see the same inertial model and nothing collides.

Deterministic: running it again writes the same bytes (run.sh does, and `--check` only
compares). Standard library only.
"""

import argparse
import pathlib
import sys

SIZES = (4, 8, 16, 32, 64)
LENGTH = 0.1  # m, along X
WIDTH = 0.02  # m, the box's Y and Z sides
MASS = 1.0  # kg
BASE_MASS = 2.0  # kg (fixed to the world: moves nothing)


def box_inertia(m, a, b, c):
    """Diagonal inertia of a solid box a x b x c (along X, Y, Z) about its centre."""
    return (m * (b * b + c * c) / 12.0, m * (a * a + c * c) / 12.0, m * (a * a + b * b) / 12.0)


def fmt(x):
    return f"{x:.10g}"


def chain_urdf(n):
    ixx, iyy, izz = box_inertia(MASS, LENGTH, WIDTH, WIDTH)
    bxx, byy, bzz = box_inertia(BASE_MASS, WIDTH * 5, WIDTH * 5, WIDTH * 5)
    out = [
        '<?xml version="1.0"?>',
        f"<!-- Written by benches/peers/chains.py: a serial chain of {n} revolute links"
        " (0.1 m, 1 kg each, axes alternating Y and Z). Do not edit: run the script. -->",
        f'<robot name="chain_{n}">',
        '  <link name="link_0">',
        "    <inertial>",
        '      <origin xyz="0 0 0" rpy="0 0 0"/>',
        f'      <mass value="{fmt(BASE_MASS)}"/>',
        f'      <inertia ixx="{fmt(bxx)}" ixy="0" ixz="0" iyy="{fmt(byy)}" iyz="0" izz="{fmt(bzz)}"/>',
        "    </inertial>",
        "  </link>",
    ]
    for k in range(1, n + 1):
        axis = "0 1 0" if k % 2 == 1 else "0 0 1"
        x0 = 0.0 if k == 1 else LENGTH
        out += [
            f'  <joint name="joint_{k}" type="revolute">',
            f'    <parent link="link_{k - 1}"/>',
            f'    <child link="link_{k}"/>',
            f'    <origin xyz="{fmt(x0)} 0 0" rpy="0 0 0"/>',
            f'    <axis xyz="{axis}"/>',
            '    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>',
            "  </joint>",
            f'  <link name="link_{k}">',
            "    <inertial>",
            f'      <origin xyz="{fmt(LENGTH / 2)} 0 0" rpy="0 0 0"/>',
            f'      <mass value="{fmt(MASS)}"/>',
            f'      <inertia ixx="{fmt(ixx)}" ixy="0" ixz="0" iyy="{fmt(iyy)}" iyz="0" izz="{fmt(izz)}"/>',
            "    </inertial>",
            "  </link>",
        ]
    out.append("</robot>")
    return "\n".join(out) + "\n"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=pathlib.Path,
                   default=pathlib.Path(__file__).resolve().parent / "chains",
                   help="folder to write chain_N.urdf into (default: benches/peers/chains)")
    p.add_argument("--check", action="store_true",
                   help="write nothing; exit 1 if a file is missing or differs")
    args = p.parse_args()
    stale = []
    for n in SIZES:
        path = args.out / f"chain_{n}.urdf"
        text = chain_urdf(n)
        if args.check:
            if not path.exists() or path.read_text() != text:
                stale.append(str(path))
            continue
        args.out.mkdir(parents=True, exist_ok=True)
        if not path.exists() or path.read_text() != text:
            path.write_text(text)
            print(f"wrote {path}")
    if stale:
        print("out of date (run benches/peers/chains.py): " + ", ".join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
