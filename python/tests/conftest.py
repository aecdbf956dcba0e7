"""Shared helpers of the Python package's tests.

A test that needs something only CI is sure to have (the command-line
binary, dask, matplotlib, pandas) skips visibly without it, and fails
instead when ``TIRESWEEP_REQUIRE_PYTHON=1`` (CI). A GPU test skips without
an adapter and fails instead when ``TIRESWEEP_REQUIRE_GPU=1``.
"""

from __future__ import annotations

import os
import subprocess
import types
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Tuple

import numpy as np
import numpy.typing as npt
import pytest

if TYPE_CHECKING:
    import tiresweep

ROOT = Path(__file__).resolve().parents[2]

#: The ``run_cli`` fixture: ``run_cli(*args)`` runs the command line, returns its output folder.
RunCli = Callable[..., Path]


def required() -> bool:
    return os.environ.get("TIRESWEEP_REQUIRE_PYTHON") == "1"


def need(ok: bool, why: str) -> None:
    """Skips (fails with TIRESWEEP_REQUIRE_PYTHON=1) unless ``ok``."""
    if ok:
        return
    if required():
        pytest.fail(f"{why} (TIRESWEEP_REQUIRE_PYTHON=1)")
    pytest.skip(why)


def need_module(name: str) -> types.ModuleType:
    try:
        return __import__(name)
    except ImportError as e:
        need(False, f"{name} is not installed ({e}): pip install -r tests/requirements.txt")
        raise  # not reached: need(False, ...) skips or fails


@pytest.fixture(scope="session")
def cli() -> Path:
    """The command line's binary: ``$TIRESWEEP_BIN`` (set by tests/python.rs),
    else ``target/release/tiresweep``."""
    path = Path(os.environ.get("TIRESWEEP_BIN", ROOT / "target/release/tiresweep"))
    need(path.is_file(), f"no tiresweep binary at {path}: run cargo build --release (or cargo test --release)")
    return path


@pytest.fixture
def run_cli(cli: Path, tmp_path: Path) -> RunCli:
    """Runs ``tiresweep ARGS --out DIR -q`` and returns DIR."""

    def run(*args: str) -> Path:
        out = tmp_path / "out"
        cmd = [str(cli), *args, "--out", str(out), "-q"]
        r = subprocess.run(cmd, capture_output=True, text=True)
        assert r.returncode == 0, f"{' '.join(cmd)} failed: {r.stderr}"
        return out

    return run


def read_csv(path: Path) -> Tuple[List[str], List[List[str]]]:
    """``(header, rows)`` of a tiresweep CSV (``#`` metadata lines skipped);
    numbers are parsed as float, empty cells as NaN."""
    lines = [l for l in path.read_text().splitlines() if not l.startswith("#")]
    header = lines[0].split(",")
    rows = [l.split(",") for l in lines[1:]]
    return header, rows


def csv_columns(path: Path) -> Dict[str, npt.NDArray[Any]]:
    """``{name: column}``: float64 where every cell is a number (or empty),
    else the cells as strings."""
    header, rows = read_csv(path)
    cols: Dict[str, npt.NDArray[Any]] = {}
    for i, h in enumerate(header):
        vals = [r[i] for r in rows]
        try:
            cols[h] = np.array([float(v) if v != "" else np.nan for v in vals])
        except ValueError:
            cols[h] = np.array(vals)
    return cols


def gpu_or_skip(precision: tiresweep.Precision = "f32") -> None:
    """Skips without a GPU adapter running ``precision`` (fails instead with
    ``TIRESWEEP_REQUIRE_GPU=1``, as CI sets it with lavapipe)."""
    import tiresweep

    if tiresweep.gpu_available(precision):
        return
    why = f"no GPU adapter runs precision {precision} (install lavapipe, see README)"
    if os.environ.get("TIRESWEEP_REQUIRE_GPU") == "1" and precision == "f32":
        pytest.fail(f"{why} (TIRESWEEP_REQUIRE_GPU=1)")
    pytest.skip(why)
