"""Sweeps on Ray: a local Ray instance with two worker processes gives the local sweep's rows,
CSV and JSON exactly (skipped where Ray is not installed)."""

import pathlib

import pytest

import kinetostat as ks

ray = pytest.importorskip("ray")

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


def test_a_ray_sweep_equals_the_local_sweep(local_ray):
    file = ROOT / "robots" / "three_member_sweep.toml"
    local = ks.sweep(file)
    # Chunks of 5 grid points: 12 points make three tasks, the last one short.
    on_ray = ks.sweep(file, engine="ray", chunk=5)
    assert on_ray.rows == local.rows
    assert on_ray.csv == local.csv
    assert on_ray.json == local.json
    # The default chunking too.
    assert ks.sweep(file, engine="ray").csv == local.csv


def test_an_unknown_engine_is_refused():
    with pytest.raises(ks.KinetostatError, match='engine "dask" is not one of'):
        ks.sweep(ROOT / "robots" / "three_member_sweep.toml", engine="dask")
