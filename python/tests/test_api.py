"""Shapes, dtypes, the structured results, parameters in and out, and every
bad input raising the right exception with the library's message."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path
from typing import Any, Dict, Tuple, Type, cast

import numpy as np
import pytest

import tiresweep
from conftest import need_module


# --- shapes and dtypes ------------------------------------------------------


def test_readme_one_liner() -> None:
    y = tiresweep.Plate().mobility([100, 500, 1000])
    assert y.dtype == np.complex128 and y.shape == (3,)
    assert np.all(np.isfinite(y)) and np.all(np.abs(y) > 0)


@pytest.mark.parametrize("shape", [(), (1,), (5,), (2, 3)])
def test_mobility_keeps_the_shape_of_freq(shape: Tuple[int, ...]) -> None:
    f = np.full(shape, 250.0)
    for model in (tiresweep.Ring(), tiresweep.Plate()):
        y = model.mobility(f, backend="cpu")
        assert y.shape == shape and y.dtype == np.complex128
        assert np.all(y == model.mobility([250.0], backend="cpu")[0])


def test_integer_float32_and_strided_frequencies() -> None:
    p = tiresweep.Plate()
    base = p.mobility(np.array([100.0, 300.0, 500.0]), backend="cpu")
    assert np.array_equal(p.mobility(np.array([100, 300, 500], dtype=np.int32), backend="cpu"), base)
    assert np.array_equal(p.mobility(np.array([100, 200, 300, 400, 500.0])[::2], backend="cpu"), base)
    assert np.array_equal(p.mobility(np.array([100, 300, 500], dtype=np.float32), backend="cpu"), base)


def test_modes_is_a_table() -> None:
    m = tiresweep.Ring().modes(400)
    assert len(m) > 3 and m.freq_hz.dtype == np.float64 and m.circ_order.dtype == np.int64
    assert np.all(np.diff(m.freq_hz) >= 0) and m.freq_hz.max() <= 400
    assert set(m.branch) <= {"flexural", "extensional", "rotation", "breathing"}
    assert np.array_equal(m["loss_factor"], m.loss_factor)
    rec = m.to_records()
    assert rec.dtype.names == m.columns and len(rec) == len(m)
    p = tiresweep.Plate().modes(300)
    assert set(p.branch) == {"-"} and p.trans_order.min() == 1
    with pytest.raises(KeyError, match="columns"):
        m["frequency"]
    assert "Modes(ring" in repr(m)


def test_modes_to_pandas() -> None:
    pd = need_module("pandas")
    df = tiresweep.Plate().modes(500).to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.columns) == list(tiresweep.Modes.columns)
    t = tiresweep.Plate().truncation(np.linspace(0, 1000, 17), m=[10, 40], n=[1, 4], backend="cpu")
    frame = t.to_pandas()
    assert len(frame) == 4 and "octave_31.5hz_rms_db" in frame.columns


def test_modes_work_without_pandas() -> None:
    code = (
        "import sys; sys.modules['pandas'] = None\n"
        "import tiresweep\n"
        "m = tiresweep.Ring().modes(300)\n"
        "print(len(m.to_records()))\n"
        "try:\n    m.to_pandas()\nexcept ImportError as e:\n    print('no pandas:', e)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "no pandas: Modes.to_pandas needs pandas" in r.stdout


def test_params_round_trip_and_defaults() -> None:
    p = tiresweep.Plate()
    params = p.params
    assert params["rho_h_kg_m2"] > 0 and "lx_m" in params
    params["rho_h_kg_m2"] *= 1.1
    q = tiresweep.Plate(params)
    assert q.params == params and "dict" in q.source
    assert tiresweep.Ring().params["a_m"] > 0
    assert "[plate]" in p.to_toml() and "[ring]" in tiresweep.default_toml()
    d = p.describe(m_max=10, n_max=2)
    assert "m = 0..10, n = 1..2" in d["truncation"]
    assert "exact in m" in p.describe(m_max=math.inf)["truncation"]
    assert "exact in n" in tiresweep.Ring().describe(n_max="inf")["truncation"]


def test_numpy_scalars_as_parameters_and_orders() -> None:
    y1 = tiresweep.Plate({"eta_s": np.float64(0.2)}).mobility([200.0], m_max=np.int64(100), n_max=np.int32(5))
    y2 = tiresweep.Plate({"eta_s": 0.2}).mobility([200.0], m_max=100, n_max=5)
    assert np.array_equal(y1, y2)


def test_exact_in_m_approaches_a_large_truncation() -> None:
    f = np.array([150.0, 700.0, 1500.0])
    exact = tiresweep.Plate().mobility(f, m_max=math.inf, n_max=10)
    big = tiresweep.Plate().mobility(f, m_max=20000, n_max=10, backend="cpu")
    assert np.max(np.abs(exact - big) / np.abs(exact)) < 1e-3


def test_line_and_surface_axes() -> None:
    m = tiresweep.Plate().line_map([100, 200], nx=16, m_max=30, n_max=4, backend="cpu")
    assert m.y.shape == (2, 16) and m.position.shape == (16,) and m.wavenumber.shape == (16,)
    assert m.x_m[0] == 0 and "orders" in m.truncation
    r = tiresweep.Ring().line_map([100], nx=8, backend="cpu")
    assert r.theta_rad[1] == pytest.approx(2 * np.pi / 8)
    s = tiresweep.Plate().surface_map([300.0], nx=8, ny=3, m_max=20, n_max=3, backend="cpu")
    assert s.y.shape == (1, 3, 8) and s.y_m[-1] == pytest.approx(tiresweep.Plate().params["ly_m"])
    # The edges are nodes: exact zeros.
    assert np.all(s.y[:, 0, :] == 0) and np.all(s.y[:, -1, :] == 0)


def test_backend_info_names_the_cpu() -> None:
    assert tiresweep.backend_info("cpu").startswith("cpu-f64")
    assert isinstance(tiresweep.gpu_available(), bool)


# --- bad input ---------------------------------------------------------------


def test_unknown_key_names_it() -> None:
    with pytest.raises(ValueError, match="unknown field `rho`"):
        tiresweep.Plate({"rho": 1.0})
    with pytest.raises(ValueError, match="ring: unknown field `a`"):
        tiresweep.Ring({"a": 0.3})


def test_bad_values_name_the_parameter() -> None:
    with pytest.raises(ValueError, match=r"parameter `plate.rho_h_kg_m2` = -1: must be a finite number > 0"):
        tiresweep.Plate({"rho_h_kg_m2": -1})
    with pytest.raises(ValueError, match=r"plate.lx_m.*finite"):
        tiresweep.Plate({"lx_m": float("nan")})
    with pytest.raises(ValueError, match=r"`plate.eta_s` = 'a lot': must be a number"):
        tiresweep.Plate({"eta_s": "a lot"})
    # Unstable with the follower form: refused where the option is given.
    ring = tiresweep.Ring({"p0_pa": 1e12})
    with pytest.raises(ValueError, match=r"`ring` = n = 0, breathing branch.*Re Lambda < 0"):
        ring.mobility([100.0], pressure="follower")
    with pytest.raises(ValueError, match=r"`ring.d_nm` = 1e308|non-finite eigenvalue"):
        tiresweep.Ring({"d_nm": 1e308})


def test_parameter_files(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="does not exist"):
        tiresweep.Plate(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[plate]\nlx_m = 1.9\nrho = 3\n")
    with pytest.raises(ValueError, match=r"bad.toml, line 3, column 1: unknown field `rho`"):
        tiresweep.Plate(bad)
    neg = tmp_path / "neg.toml"
    neg.write_text("[ring]\nb_m = -0.1\n")
    with pytest.raises(ValueError, match=r"`ring.b_m` = -0.1"):
        tiresweep.Ring(neg)
    with pytest.raises(TypeError, match="params must be"):
        tiresweep.Plate(cast(Any, 3))  # a wrong type on purpose


@pytest.mark.parametrize(
    "freq, exc, match",
    [
        ([], ValueError, r"`freq_hz` = \[\]: needs at least one frequency"),
        ([-1.0], ValueError, r"`freq_hz` = -1: must be a finite number >= 0"),
        ([float("nan")], ValueError, r"`freq_hz` = NaN"),
        ([float("inf")], ValueError, r"`freq_hz` = inf"),
        ([2e9], ValueError, r"`freq_hz` = 2000000000: must be at most 1e9 Hz"),
        ([1 + 1j], TypeError, r"freq_hz must be real numbers"),
        (["100"], TypeError, r"freq_hz must be real numbers"),
        ([True], TypeError, r"freq_hz must be real numbers"),
    ],
)
def test_bad_frequencies(freq: list[float | complex | str | bool], exc: Type[Exception], match: str) -> None:
    with pytest.raises(exc, match=match):
        tiresweep.Plate().mobility(freq)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"m_max": -3}, r"`m_max` = -3"),
        ({"m_max": 2.5}, r"`m_max` = 2.5"),
        ({"m_max": "lots"}, r"`m_max`.*neither a whole number"),
        ({"n_max": 0}, r"`n_max` = 0: must be at least 1"),
        ({"n_max": math.inf}, r"`n_max` = inf: needs m_max = \"inf\""),
        ({"m_max": "inf", "n_max": "inf", "n_tol": 1e-12}, r"`n_tol` = 1e-12: must lie between"),
        ({"basis": "sin"}, r"`basis` = \"sin\".*unknown variant"),
        ({"drive": (0.0, 1.0)}, r"`drive`"),
        ({"drive": 0.5}, r"`drive`.*pair"),
        ({"backend": "tpu"}, r"`backend` = \"tpu\""),
        ({"precision": "f16"}, r"`precision` = \"f16\""),
        ({"m_max": math.inf, "backend": "gpu"}, r"closed form.*CPU in f64 only"),
    ],
)
def test_bad_plate_options(kwargs: Dict[str, Any], match: str) -> None:
    with pytest.raises(ValueError, match=match):
        tiresweep.Plate().mobility([100.0], **kwargs)


def test_bad_ring_options() -> None:
    with pytest.raises(ValueError, match=r"`pressure` = \"inside\""):
        tiresweep.Ring().mobility([100.0], pressure="inside")
    with pytest.raises(ValueError, match=r"`drive_deg`"):
        tiresweep.Ring().mobility([100.0], drive_deg=float("nan"))
    with pytest.raises(ValueError, match=r"closed form"):
        tiresweep.Ring().mobility([100.0], n_max="inf", backend="gpu")
    with pytest.raises(ValueError, match=r"`y_m`"):
        # ``_config`` is private: not in the stub.
        cast(Any, tiresweep.Ring())._config.line_map("ring", np.array([1.0]), 0.1, 8, None, "cpu", "f32")


def test_too_large_is_a_memory_error() -> None:
    with pytest.raises(MemoryError, match="reduce m_max or n_max"):
        tiresweep.Plate().mobility([100.0], m_max=10**7, n_max=1000)
    with pytest.raises(MemoryError):
        tiresweep.Plate().modal_set(m_max=10**7, n_max=1000)
    # An order beyond any truncation is refused by its bound first.
    with pytest.raises(ValueError, match="must be at most 10000000"):
        tiresweep.Plate().mobility([100.0], m_max=10**13, n_max=1000)


def test_bad_map_and_study_inputs() -> None:
    p = tiresweep.Plate()
    with pytest.raises(ValueError, match="inf: a modal set is a finite truncation"):
        p.modal_set(m_max=cast(Any, math.inf))  # a wrong type on purpose
    with pytest.raises(ValueError, match=r"`freq_hz` = 150: is given twice"):
        p.surface_map([150, 150], m_max=10, n_max=2)
    with pytest.raises(ValueError, match=r"`ny` = 1"):
        p.surface_map([150], ny=1, m_max=10, n_max=2)
    with pytest.raises(ValueError, match=r"`nx` = 0"):
        p.line_map([150], nx=0, m_max=10, n_max=2)
    with pytest.raises(ValueError, match=r"`y_m` = 0.5: the line must lie on the plate"):
        p.line_map([150], y_m=0.5, m_max=10, n_max=2)
    with pytest.raises(ValueError, match=r"`n`"):
        p.truncation([100.0], m=[10], n=[0])
    with pytest.raises(ValueError, match=r"`m`"):
        p.truncation([100.0], m=[], n=[1])


def test_bad_modal_sets() -> None:
    with pytest.raises(ValueError, match="as many terms as poles"):
        tiresweep.modal_sum([1e6], [1.0, 2.0], [1.0])
    with pytest.raises(ValueError, match=r"`term 1` = Lambda = NaN"):
        tiresweep.modal_sum([1e6, complex("nan")], [1.0, 2.0], [1.0])
    with pytest.raises(ValueError, match=r"`term 0` = Lambda = 0: is a rigid-body mode"):
        tiresweep.modal_sum([0.0], [1.0], [0.0, 1.0])
    with pytest.raises(ValueError, match="one-dimensional"):
        tiresweep.modal_sum([[1e6]], [[1.0]], [1.0])
    with pytest.raises(ValueError, match="needs at least one term"):
        tiresweep.modal_sum([], [], [1.0])
    with pytest.raises(ValueError, match=r"`omega` = -1"):
        tiresweep.modal_sum([1e6], [1.0], [-1.0])
    with pytest.raises(TypeError, match="poles must be numbers"):
        tiresweep.modal_sum(["a"], [1.0], [1.0])
    # An undamped resonance on a bin is not finite: named, not NaN.
    with pytest.raises(ValueError, match=r"modal sum mobility.*not finite at bin 1"):
        tiresweep.modal_sum([1e6], [1.0], [0.5, 1000.0], backend="cpu")


def test_models_pickle_copy_and_compare_by_their_parameters() -> None:
    import copy
    import pickle

    p = tiresweep.Plate({"tx_n_m": 61234.5678901234, "eta_s": 0.123456789012345})
    back = pickle.loads(pickle.dumps(p))
    assert back == p and hash(back) == hash(p)
    assert back.params == p.params and back.source == p.source
    assert copy.deepcopy(p) == p and copy.copy(p) == p
    f = np.array([100.0, 250.0, 400.0])
    assert np.array_equal(back.mobility(f), p.mobility(f))
    r = tiresweep.Ring({"p0_pa": 2.2e5})
    assert pickle.loads(pickle.dumps(r)) == r
    assert r != tiresweep.Ring() and r != p
    # The repr shows what differs from the reference tire.
    assert "p0_pa=220000.0" in repr(r), repr(r)
    assert repr(tiresweep.Ring()) == "Ring(built-in reference tire)"
    with pytest.raises(ValueError, match="parameter text"):
        tiresweep.Ring().__setstate__({"toml": "[ring]\nnope = 1\n", "source": "x"})


def test_converged_transverse_series_matches_many_orders() -> None:
    """``n_max=inf``: the transverse series summed to its tolerance equals a
    sum of 20000 orders (whose own tail is below 1e-8 of |Y| here) within
    1e-6 of |Y| at the belt centre, and a looser tolerance is looser."""
    plate = tiresweep.Plate()
    ly = plate.params["ly_m"]
    centre = (0.0, ly / 2)
    f = np.linspace(10.0, 3000.0, 64)
    many = plate.mobility(f, m_max="inf", n_max=20000, drive=centre, resp=centre, backend="cpu")
    conv = plate.mobility(f, m_max="inf", n_max="inf", drive=centre, resp=centre, backend="cpu")
    loose = plate.mobility(f, m_max="inf", n_max="inf", n_tol=1e-2, drive=centre, resp=centre, backend="cpu")
    err = np.max(np.abs(conv - many) / np.abs(many))
    assert err < 1e-6, err
    assert np.max(np.abs(loose - many) / np.abs(many)) < 1e-2
