"""Shared helpers of the Python package's tests.

A test that needs something only CI is sure to have (the command-line
binary, dask, matplotlib, pandas) skips visibly without it, and fails
instead when ``TIRESWEEP_REQUIRE_PYTHON=1`` (CI). A GPU test skips without
an adapter and fails instead when ``TIRESWEEP_REQUIRE_GPU=1``.
"""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]


def required() -> bool:
    return os.environ.get("TIRESWEEP_REQUIRE_PYTHON") == "1"


def need(ok: bool, why: str) -> None:
    """Skips (fails with TIRESWEEP_REQUIRE_PYTHON=1) unless ``ok``."""
    if ok:
        return
    if required():
        pytest.fail(f"{why} (TIRESWEEP_REQUIRE_PYTHON=1)")
    pytest.skip(why)


def need_module(name: str):
    try:
        return __import__(name)
    except ImportError as e:
        need(False, f"{name} is not installed ({e}): pip install -r tests/requirements.txt")


@pytest.fixture(scope="session")
def cli() -> Path:
    """The command line's binary: ``$TIRESWEEP_BIN`` (set by tests/python.rs),
    else ``target/release/tiresweep``."""
    path = Path(os.environ.get("TIRESWEEP_BIN", ROOT / "target/release/tiresweep"))
    need(path.is_file(), f"no tiresweep binary at {path}: run cargo build --release (or cargo test --release)")
    return path


@pytest.fixture
def run_cli(cli, tmp_path):
    """Runs ``tiresweep ARGS --out DIR -q`` and returns DIR."""

    def run(*args: str) -> Path:
        out = tmp_path / "out"
        cmd = [str(cli), *args, "--out", str(out), "-q"]
        r = subprocess.run(cmd, capture_output=True, text=True)
        assert r.returncode == 0, f"{' '.join(cmd)} failed: {r.stderr}"
        return out

    return run


def read_csv(path: Path):
    """``(header, rows)`` of a tiresweep CSV (``#`` metadata lines skipped);
    numbers are parsed as float, empty cells as NaN."""
    lines = [l for l in path.read_text().splitlines() if not l.startswith("#")]
    header = lines[0].split(",")
    rows = [l.split(",") for l in lines[1:]]
    return header, rows


def csv_columns(path: Path):
    header, rows = read_csv(path)
    cols = {}
    for i, h in enumerate(header):
        vals = [r[i] for r in rows]
        try:
            cols[h] = np.array([float(v) if v != "" else np.nan for v in vals])
        except ValueError:
            cols[h] = np.array(vals)
    return cols


def gpu_or_skip(precision: str = "f32") -> None:
    """Skips without a GPU adapter running ``precision`` (fails instead with
    ``TIRESWEEP_REQUIRE_GPU=1``, as CI sets it with lavapipe)."""
    import tiresweep

    if tiresweep.gpu_available(precision):
        return
    why = f"no GPU adapter runs precision {precision} (install lavapipe, see README)"
    if os.environ.get("TIRESWEEP_REQUIRE_GPU") == "1" and precision == "f32":
        pytest.fail(f"{why} (TIRESWEEP_REQUIRE_GPU=1)")
    pytest.skip(why)
