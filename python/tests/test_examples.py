"""The examples run: the Dask parameter study on a LocalCluster with 2
workers and 20 variants, and the README pictures (coarse grids)."""

import subprocess
import sys
from pathlib import Path

import numpy as np

from conftest import ROOT, need_module


def test_parameter_study_on_a_local_cluster(tmp_path: Path) -> None:
    need_module("dask.distributed")
    need_module("matplotlib")
    script = ROOT / "examples/python/parameter_study.py"
    r = subprocess.run(
        [sys.executable, str(script), "--variants", "20", "--workers", "2", "--batch", "5",
         "--bins", "64", "--m-max", "200", "--n-max", "10", "--backend", "cpu", "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=300,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    assert "20 variants x 2 models x 64 bins" in r.stdout
    d = np.load(tmp_path / "parameter-study.npz")
    assert d["plate_db"].shape == d["ring_db"].shape == (20, 64)
    assert d["factors"].shape == (20, 6)
    assert np.all(np.abs(d["factors"] - 1) <= 0.1)
    assert np.all(np.isfinite(d["plate_db"])) and np.all(np.isfinite(d["ring_db"]))
    # The variants differ, and each equals the same call made here.
    assert np.ptp(d["plate_db"][:, 20]) > 0.01
    sys.path.insert(0, str(script.parent))
    try:
        import parameter_study as ps
    finally:
        sys.path.pop(0)
    # Variant 3, built here and evaluated by one call per model, is the
    # study's row 3 (the workers got the models themselves, in batches).
    (plate, ring), = ps.make_models(d["factors"][3:4])
    f = d["freq_hz"]
    np.testing.assert_array_equal(
        20 * np.log10(np.abs(plate.mobility(f, m_max=200, n_max=10, backend="cpu"))), d["plate_db"][3]
    )
    np.testing.assert_array_equal(20 * np.log10(np.abs(ring.mobility(f, n_max=100, backend="cpu"))), d["ring_db"][3])
    assert (tmp_path / "parameter-study.png").stat().st_size > 10_000


def test_readme_pictures(tmp_path: Path) -> None:
    need_module("matplotlib")
    r = subprocess.run(
        [sys.executable, str(ROOT / "examples/python/readme_pictures.py"), "--quick", "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=300,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    for name in ("mobility.png", "dispersion-quarter.png", "surface-400hz.png", "truncation-convergence.png"):
        assert (tmp_path / name).stat().st_size > 10_000, name
