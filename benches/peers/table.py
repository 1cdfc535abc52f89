#!/usr/bin/env python3
"""The peer table: MuJoCo's per-step times (mujoco_bench's RESULT lines) beside kinetostat's
criterion estimates, printed and written as Markdown.

    table.py --mujoco DIR --criterion DIR --since EPOCH_SECONDS --out FILE.md [--estimate median]

Criterion's estimates are read from CRITERION/**/new/estimates.json (the point estimate of
--estimate, median by default, in ns), each identified by the benchmark.json beside it; an
estimate older than --since (left by an earlier run) is not used. Standard library only.
"""

import argparse
import json
import pathlib
import sys

CHAINS = (4, 8, 16, 32, 64)

# model -> (kinetostat every-wrench step, kinetostat RNEA only): criterion full ids.
KINETOSTAT = {
    "three_member": ("seed_step/with_reactions", "rnea/seed_arm_compute"),
    "ur5": ("ur5_step/with_reactions", "rnea/ur5_compute"),
    **{f"chain_{n}": (f"chains_step/all_prescribed/{n}", f"chains_rnea/compute/{n}")
       for n in CHAINS},
}
LABEL = {
    "three_member": "three-member arm (seed)",
    "ur5": "UR5",
    **{f"chain_{n}": f"chain of {n}" for n in CHAINS},
}


def read_mujoco(folder):
    out = {}
    for f in sorted(pathlib.Path(folder).glob("mujoco_*.txt")):
        for line in f.read_text().splitlines():
            w = line.split()
            if w[:1] == ["RESULT"] and len(w) >= 6:
                out[w[1]] = {"inverse": float(w[3]), "step": float(w[5]),
                             "check": w[7] if len(w) >= 8 else "?"}
    return out


def read_pinocchio(folder):
    out = {}
    for f in sorted(pathlib.Path(folder).glob("pinocchio_*.txt")):
        text = f.read_text()
        for line in text.splitlines():
            w = line.split()
            if w[:1] == ["RESULT"] and len(w) >= 6:
                out[w[1]] = {"rnea": float(w[3]), "step": float(w[5]),
                             "check": "same" if "same model" in text else "different"}
    return out


def read_criterion(folder, since, estimate):
    out = {}
    for bench in pathlib.Path(folder).glob("**/new/benchmark.json"):
        est = bench.with_name("estimates.json")
        if not est.exists() or est.stat().st_mtime < since:
            continue
        full_id = json.loads(bench.read_text())["full_id"]
        out[full_id] = json.loads(est.read_text())[estimate]["point_estimate"] / 1000.0  # µs
    return out


def fmt(x, digits=2):
    return "—" if x is None else f"{x:.{digits}f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mujoco", required=True)
    ap.add_argument("--criterion", required=True)
    ap.add_argument("--since", type=float, default=0.0)
    ap.add_argument("--out", required=True, type=pathlib.Path)
    ap.add_argument("--estimate", default="median", choices=("median", "mean", "slope"))
    ap.add_argument("--note", default="", help="a line printed under the table")
    args = ap.parse_args()
    mj = read_mujoco(args.mujoco)
    pn = read_pinocchio(args.mujoco)
    cr = read_criterion(args.criterion, args.since, args.estimate)

    head = ["model", "MuJoCo inverse+rnePostConstraint (µs)", "MuJoCo mj_step (µs)",
            "Pinocchio rnea call (µs)", "Pinocchio step: laws, load, rnea (µs)",
            "kinetostat every-wrench step (µs)", "kinetostat RNEA only (µs)",
            "ratio kinetostat step / MuJoCo inverse", "ratio kinetostat RNEA / Pinocchio rnea"]
    rows = []
    for model, (step_id, rnea_id) in KINETOSTAT.items():
        m, p = mj.get(model, {}), pn.get(model, {})
        ks, kr = cr.get(step_id), cr.get(rnea_id)
        inv, prn = m.get("inverse"), p.get("rnea")
        ratio = ks / inv if ks is not None and inv else None
        pratio = kr / prn if kr is not None and prn else None
        same = m.get("check", "same") == "same" and p.get("check", "same") == "same"
        label = LABEL[model] + ("" if same else " (MODEL DIFFERS)")
        rows.append([label, fmt(inv), fmt(m.get("step")), fmt(prn, 3), fmt(p.get("step")),
                     fmt(ks), fmt(kr, 3),
                     fmt(ratio, 1), fmt(pratio, 1)])

    widths = [max(len(r[i]) for r in [head] + rows) for i in range(len(head))]
    line = lambda r: "| " + " | ".join(c.ljust(w) for c, w in zip(r, widths)) + " |"
    md = [line(head), "|" + "|".join("-" * (w + 2) for w in widths) + "|"]
    md += [line(r) for r in rows]

    extra = []
    passive = [(n, cr.get(f"chains_step/half_passive/{n}")) for n in CHAINS]
    if any(v is not None for _, v in passive):
        extra.append("kinetostat, chains with every second joint passive (hybrid dynamics), "
                     "µs per step: " + ", ".join(f"{n} links {fmt(v)}" for n, v in passive))
    off = [(k, cr.get(f"{k}/extraction_off")) for k in ("seed_step", "ur5_step")]
    if any(v is not None for _, v in off):
        extra.append("kinetostat with extraction off (rapier's step, driving and state readout "
                     "only), µs per step: " + ", ".join(f"{k} {fmt(v)}" for k, v in off))
    missing = [i for ids in KINETOSTAT.values() for i in ids if i not in cr]
    missing += [f"MuJoCo {m}" for m in KINETOSTAT if m not in mj]
    missing += [f"Pinocchio {m}" for m in KINETOSTAT if m not in pn]
    if missing:
        extra.append("not measured in this run: " + ", ".join(missing))
    notes = [f"kinetostat: criterion's {args.estimate} estimate per step (per call for RNEA); "
             "MuJoCo and Pinocchio: median of mujoco_bench.c's and pinocchio_bench.cpp's "
             "repeats; their steps include setting the state from the laws and the load, "
             "Pinocchio's rnea call and kinetostat's RNEA are one call on a fixed state."]
    if args.note:
        notes.append(args.note)

    text = "\n".join(md) + "\n\n" + "\n\n".join(notes + extra) + "\n"
    print(text)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(f"written to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
