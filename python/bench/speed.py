"""Speed of the Python package beside the Rust library and the local sweep, measured in one
sitting (not a test): `python python/bench/speed.py` after `pip install ./python` (with ray for the
sweep part) and `cargo build --release --examples`.

1. Per call: the seed run (5,001 instants) through Python (`ks.simulate`, arrays included)
   against the same run through the Rust library (`examples/seed_run.rs`, the library's
   `simulate_with` with the same per-step observer the package uses), medians of alternating
   repeats.
2. Ray: a 1,000-run seed sweep on a local Ray instance with 2 CPUs against the local (rayon)
   sweep of the same file.
"""

import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import kinetostat as ks

ROOT = pathlib.Path(__file__).resolve().parents[2]


def per_call(repeats=15):
    sc = ks.Scenario.from_toml(str(ROOT / "robots" / "three_member.toml"))
    exe = ROOT / "target" / "release" / "examples" / "seed_run"
    if not exe.exists():
        sys.exit("build the Rust side first: cargo build --release --examples")
    py, rs = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        ks.simulate(sc.model, sc)
        py.append(time.perf_counter() - t0)
        out = subprocess.run([str(exe), "20"], capture_output=True, text=True, check=True)
        rs.append(float(out.stdout.split()[0]))
    p, r = statistics.median(py), statistics.median(rs)
    print(f"seed run, per call: Python {p * 1e3:.2f} ms, Rust library {r * 1e3:.2f} ms, ratio {p / r:.3f}")


def sweep_file(directory, n=1000):
    path = pathlib.Path(directory) / "sweep.toml"
    seed = ROOT / "robots" / "three_member.toml"
    path.write_text(
        f"scenario = {str(seed)!r}\n[[vary]]\nparameter = \"payload\"\nlink = \"member3\"\n"
        f"point = [-0.35, 0.0, 0.0]\nfrom = 0.0\nto = 1.0\nsteps = {n}\n"
    )
    return path


def ray_overhead():
    import ray

    with tempfile.TemporaryDirectory() as d:
        f = sweep_file(d)
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
        ks.sweep(f, engine="ray", chunk=50)  # warm the workers
        local, remote = [], []
        for _ in range(3):
            t0 = time.perf_counter()
            a = ks.sweep(f, jobs=2)
            local.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            b = ks.sweep(f, engine="ray")
            remote.append(time.perf_counter() - t0)
            assert a.csv == b.csv
        ray.shutdown()
    l, r = statistics.median(local), statistics.median(remote)
    print(f"1,000-run seed sweep: rayon on 2 threads {l:.2f} s, Ray with 2 CPUs {r:.2f} s, ratio {r / l:.2f}")


if __name__ == "__main__":
    per_call()
    if "--no-ray" not in sys.argv:
        ray_overhead()
