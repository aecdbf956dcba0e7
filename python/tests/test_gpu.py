"""The GPU against the f64 CPU reference, through the package: the models'
sums, a user's modal set, line maps and truncation studies. Without an
adapter these skip; with TIRESWEEP_REQUIRE_GPU=1 (CI, on lavapipe) they
fail instead.

Statistic: the condition-normalised error |Y_gpu − Y_cpu| / (ω Σ|R|/|Λ − ω²|),
the error against the sum of absolute terms, as `tiresweep verify` reports
it: near an anti-resonance a per-bin relative error measures cancellation,
not arithmetic. f32 keeps it within 5e-6 (verify's default tolerance; a few
1e-7 is typical), f64 within 1e-12."""

from typing import Any, Dict, List, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt
import pytest

import tiresweep
from conftest import gpu_or_skip

F32_TOL_COND = 5e-6
F64_TOL = 1e-12


class LineMapOptions(TypedDict):
    nx: int
    m_max: int
    n_max: int


def cond_err(
    y: npt.NDArray[np.inexact[Any]],
    ref: npt.NDArray[np.inexact[Any]],
    poles: npt.NDArray[np.inexact[Any]],
    residues: npt.NDArray[np.inexact[Any]],
    omega: npt.NDArray[np.float64],
) -> float:
    s = (np.abs(residues)[None, :] / np.abs(poles[None, :] - omega[:, None] ** 2)).sum(axis=1)
    scale = np.where(omega > 0, omega, 1.0) * s
    return float(np.max(np.abs(y - ref) / scale))


@pytest.mark.parametrize("precision, tol", [("f32", F32_TOL_COND), ("f64", F64_TOL)])
def test_models_on_gpu_match_cpu(precision: tiresweep.Precision, tol: float) -> None:
    gpu_or_skip(precision)
    f = np.linspace(0.0, 2000.0, 301)
    w = 2 * np.pi * f
    # Each model with its orders (keywords that differ by model).
    cases: List[Tuple[Union[tiresweep.Plate, tiresweep.Ring], Dict[str, Any]]] = [
        (tiresweep.Plate(), dict(m_max=999, n_max=20)),
        (tiresweep.Ring(), dict(n_max=300)),
    ]
    for model, opts in cases:
        poles, residues = model.modal_set(**opts)
        y = model.mobility(f, backend="gpu", precision=precision, **opts)
        ref = model.mobility(f, backend="cpu", **opts)
        assert y.dtype == np.complex128
        assert cond_err(y, ref, poles, residues, w) < tol


def test_user_modal_set_on_gpu() -> None:
    gpu_or_skip("f32")
    rng = np.random.default_rng(11)
    n = 5000
    w2 = (2 * np.pi * rng.uniform(5.0, 3000.0, n)) ** 2
    poles = w2 * (1 + 1j * rng.uniform(0.01, 0.2, n))
    residues = rng.normal(size=n) + 1j * rng.normal(size=n)
    omega = 2 * np.pi * np.linspace(1.0, 2500.0, 257)
    y = tiresweep.modal_mobility(poles, residues, omega, backend="gpu")
    ref = tiresweep.modal_mobility(poles, residues, omega, backend="cpu")
    assert cond_err(y, ref, poles, residues, omega) < F32_TOL_COND
    h = tiresweep.modal_sum(poles, residues, omega, backend="gpu")
    np.testing.assert_allclose(h * 1j * omega, y, rtol=1e-15)


def test_line_map_and_truncation_on_gpu() -> None:
    gpu_or_skip("f32")
    f = np.linspace(20.0, 1500.0, 17)
    kw = LineMapOptions(nx=64, m_max=200, n_max=10)
    g = tiresweep.Plate().line_map(f, backend="gpu", **kw)
    c = tiresweep.Plate().line_map(f, backend="cpu", **kw)
    assert np.max(np.abs(g.y - c.y)) < 1e-5 * np.max(np.abs(c.y))
    t_gpu = tiresweep.Plate().truncation(f, m=[20, 200], n=[2, 10], backend="gpu")
    t_cpu = tiresweep.Plate().truncation(f, m=[20, 200], n=[2, 10], backend="cpu")
    np.testing.assert_allclose(t_gpu.y, t_cpu.y, rtol=1e-4, atol=1e-6 * np.abs(t_cpu.y).max())
    s_gpu = tiresweep.Plate().surface_map([400.0], nx=16, ny=5, m_max=100, n_max=6, backend="gpu")
    s_cpu = tiresweep.Plate().surface_map([400.0], nx=16, ny=5, m_max=100, n_max=6, backend="cpu")
    assert np.max(np.abs(s_gpu.y - s_cpu.y)) < 1e-5 * np.max(np.abs(s_cpu.y))


def test_gpu_describes_its_adapter_and_refuses_f64_maps() -> None:
    gpu_or_skip("f32")
    assert tiresweep.backend_info("gpu").startswith("gpu-f32 on ")
    if tiresweep.gpu_available("f64"):
        with pytest.raises(ValueError, match="f32 on the GPU"):
            tiresweep.Plate().line_map([100.0], nx=8, m_max=10, n_max=2, backend="gpu", precision="f64")


def test_no_adapter_is_a_gpu_error() -> None:
    """With no adapter at all (WGPU_ADAPTER_NAME matching nothing), "gpu"
    raises GpuError naming the variable and "auto" falls back to the CPU."""
    import subprocess
    import sys

    code = (
        "import tiresweep\n"
        "print(tiresweep.backend_info('auto'))\n"
        "try:\n    tiresweep.Plate().mobility([100.0], backend='gpu')\n"
        "except tiresweep.GpuError as e:\n    print('GpuError:', e)\n"
    )
    env = dict(__import__("os").environ, WGPU_ADAPTER_NAME="no such adapter anywhere")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("cpu-f64")
    assert 'GpuError: gpu: no GPU adapter matches WGPU_ADAPTER_NAME="no such adapter anywhere"' in r.stdout
    assert issubclass(tiresweep.GpuError, RuntimeError)
