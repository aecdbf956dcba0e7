"""Measured data from Python: the readers of the files the command line
reads, fits from data frames and arrays against fits from the files they
came from, the batch call against one call per model, and the package's
small conventions (names, case, errors, typing aliases)."""

from __future__ import annotations

import math
import os
import types
from pathlib import Path
from typing import Any, List, Sequence, Tuple, TypedDict, cast

import numpy as np
import pytest

import tiresweep
from conftest import RunCli, csv_columns, need_module


class FitOptions(TypedDict):
    free: List[str]
    fmin_hz: float
    fmax_hz: float
    starts: int


def write_ring_table(path: Path) -> List[Tuple[int, float, float]]:
    """The reference ring's flexural modes n = 1..6, frequencies times 1.02,
    damping ratios (ζ = η/2) in percent: a table in the command line's
    form."""
    m = tiresweep.Ring().modes(2000.0)
    rows = []
    for n in range(1, 7):
        i = np.flatnonzero((m.circ_order == n) & (m.branch == "flexural"))
        rows.append((n, float(1.02 * m.freq_hz[i[0]]), float(50.0 * m.loss_factor[i[0]])))
    path.write_text(
        "# a measured table\ncirc_order,freq_hz,damping_ratio_pct\n"
        + "".join(f"{n},{f!r},{z!r}\n" for n, f, z in rows)
    )
    return rows


def test_read_modal_table_gives_the_file_values_as_loss_factors(tmp_path: Path) -> None:
    table = tmp_path / "modes.csv"
    rows = write_ring_table(table)
    modes = tiresweep.read_modal_table(table)
    assert isinstance(modes, tiresweep.Modes) and modes.model == "measured"
    assert list(modes.circ_order) == [n for n, _, _ in rows]
    assert list(modes.trans_order) == [1] * len(rows)
    np.testing.assert_array_equal(modes.freq_hz, [f for _, f, _ in rows])
    # A damping ratio in percent is the loss factor η = 2ζ.
    np.testing.assert_allclose(modes.loss_factor, [2 * z / 100 for _, _, z in rows], rtol=1e-15)


def test_a_data_frame_of_modes_fits_like_the_csv_it_came_from(tmp_path: Path) -> None:
    pd = need_module("pandas")
    table = tmp_path / "modes.csv"
    write_ring_table(table)
    free = ["rho_h_kg_m2", "d_nm"]
    from_file = tiresweep.Ring().fit(measured_modes=table, free=free)
    frame = pd.read_csv(table, comment="#")
    from_frame = tiresweep.Ring().fit(measured_modes=frame, free=free)
    from_modes = tiresweep.Ring().fit(measured_modes=tiresweep.read_modal_table(table), free=free)
    from_dict = tiresweep.Ring().fit(measured_modes={c: frame[c].to_numpy() for c in frame.columns}, free=free)
    for r in (from_frame, from_modes, from_dict):
        assert r.params == from_file.params
        assert r.se == from_file.se
        assert r.cost == from_file.cost
    # Orders as floats (a frame read with NaN somewhere) are orders; an
    # unknown column (a misspelt `trans_order`) is refused by name; a bad
    # value is named.
    floats = frame.astype({"circ_order": float})
    assert tiresweep.Ring().fit(measured_modes=floats, free=free).params == from_file.params
    with pytest.raises(ValueError, match="trans_ord"):
        tiresweep.Ring().fit(measured_modes=frame.assign(trans_ord=1), free=free)
    frame.loc[2, "freq_hz"] = -1.0
    with pytest.raises(ValueError, match="freq_hz"):
        tiresweep.Ring().fit(measured_modes=frame, free=free)


def test_read_measured_frf_and_fit_from_arrays(tmp_path: Path, run_cli: RunCli) -> None:
    out = run_cli("sweep", "--model", "ring", "--backend", "cpu", "--fmin", "20", "--fmax", "300",
                  "--bins", "141", "--uff")
    csv = out / "ring.csv"
    frf = tiresweep.read_measured_frf(csv)
    cols = csv_columns(csv)
    np.testing.assert_array_equal(frf.freq_hz, cols["freq_hz"])
    np.testing.assert_array_equal(frf.mobility, cols["re"] + 1j * cols["im"])
    assert frf.coherence is None and len(frf) == 141
    # The same curve from the model, and from the UFF file (dataset 58,
    # velocity over force), agree with the CSV.
    y = tiresweep.Ring().mobility(frf.freq_hz, backend="cpu")
    np.testing.assert_allclose(frf.mobility, y, rtol=1e-15, atol=0)
    uff = tiresweep.read_measured_frf(out / "ring.uff")
    np.testing.assert_allclose(uff.freq_hz, frf.freq_hz, rtol=1e-12)
    np.testing.assert_allclose(uff.mobility, frf.mobility, rtol=1e-6)
    # A fit from the file, from the arrays and from the reader's object:
    # one answer.
    kw = FitOptions(free=["d_nm"], fmin_hz=30.0, fmax_hz=250.0, starts=2)
    a = tiresweep.Ring({"d_nm": 30.0}).fit(measured_frf=csv, **kw)
    b = tiresweep.Ring({"d_nm": 30.0}).fit(measured_frf=(frf.freq_hz, frf.mobility), **kw)
    c = tiresweep.Ring({"d_nm": 30.0}).fit(measured_frf=frf, **kw)
    d = tiresweep.Ring({"d_nm": 30.0}).fit(measured_frf=frf.to_pandas(), **kw)
    assert a.params == b.params == c.params == d.params
    assert a.params["d_nm"] == pytest.approx(tiresweep.Ring().params["d_nm"], rel=1e-3)


def test_missing_files_are_file_not_found(tmp_path: Path) -> None:
    missing = tmp_path / "nope.csv"
    for call in (
        lambda: tiresweep.Ring().fit(measured_modes=missing),
        lambda: tiresweep.Ring().fit(measured_frf=missing),
        lambda: tiresweep.Ring().fit(measured_frf=f"{missing}#2"),
        lambda: tiresweep.read_modal_table(missing),
        lambda: tiresweep.read_measured_frf(missing),
        lambda: tiresweep.Plate(missing),
    ):
        with pytest.raises(FileNotFoundError, match="nope.csv"):
            call()


def test_bad_data_arguments_are_named(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="one length"):
        tiresweep.Ring().fit(measured_modes={"circ_order": [1, 2], "freq_hz": [20.0], "loss_factor": [0.1]})
    with pytest.raises(TypeError, match="measured_frf"):
        tiresweep.Ring().fit(measured_frf=42)
    with pytest.raises(TypeError, match="measured_modes"):
        tiresweep.Ring().fit(measured_modes=3.5)
    bad = tmp_path / "bad.csv"
    bad.write_text("circ_order,freq_hz,loss_factor\n1,abc,0.1\n")
    with pytest.raises(ValueError, match="line 2"):
        tiresweep.read_modal_table(bad)


def test_mobility_batch_equals_one_call_per_model() -> None:
    f = np.linspace(0.0, 1500.0, 301)
    plates = [tiresweep.Plate({"rho_h_kg_m2": 9.0 + 0.5 * k, "tx_n_m": 4.0e4 + 1e3 * k}) for k in range(7)]
    y = tiresweep.mobility_batch(plates, f, m_max=200, n_max=12)
    assert y.shape == (7, 301) and y.dtype == np.complex128
    for k, p in enumerate(plates):
        np.testing.assert_array_equal(y[k], p.mobility(f, m_max=200, n_max=12, backend="cpu"))
    rings = [tiresweep.Ring({"p0_pa": 1.8e5 + 1e4 * k}) for k in range(3)]
    grid = f[:300].reshape(20, 15)
    yr = tiresweep.mobility_batch(rings, grid, n_max="inf")
    assert yr.shape == (3, 20, 15)
    for k, r in enumerate(rings):
        np.testing.assert_array_equal(yr[k], r.mobility(grid, n_max="inf", backend="cpu"))


def test_mobility_batch_refuses_what_it_cannot_do() -> None:
    f = [100.0, 200.0]
    with pytest.raises(TypeError, match="all be Ring or all be Plate"):
        # Two kinds on purpose: not a sequence of one model.
        tiresweep.mobility_batch(cast(Sequence[Any], [tiresweep.Ring(), tiresweep.Plate()]), f)
    with pytest.raises(ValueError, match="at least one"):
        tiresweep.mobility_batch([], f)
    with pytest.raises(TypeError, match="backend"):
        tiresweep.mobility_batch([tiresweep.Ring()], f, backend="gpu")
    with pytest.raises(ValueError, match="n_max"):
        tiresweep.mobility_batch([tiresweep.Plate()], f, n_max=-3)


def test_orders_accept_any_spelling_of_infinity() -> None:
    f = np.array([50.0, 400.0, 1200.0])
    p = tiresweep.Plate()
    ref = p.mobility(f, m_max="inf", n_max=20)
    for spelling in ("Inf", "INF", " inf", "infinity", math.inf):
        np.testing.assert_array_equal(p.mobility(f, m_max=spelling, n_max=20), ref)


def test_parameters_from_any_mapping() -> None:
    p = {"tx_n_m": 60000.0}
    frozen = types.MappingProxyType(p)
    assert tiresweep.Plate(frozen) == tiresweep.Plate(p)
    assert "tx_n_m=60000.0" in repr(tiresweep.Plate(frozen))


def test_the_namespace_and_reprs_are_clean() -> None:
    names = dir(tiresweep)
    for private in ("np", "os", "Dict", "Any", "math", "Optional"):
        assert private not in names
    for public in tiresweep.__all__:
        assert public in names and hasattr(tiresweep, public)
    study = tiresweep.Plate().truncation([100.0, 900.0], m=[10, 40], n=[2, 4])
    assert "np.int64" not in repr(study) and "m=[10, 40]" in repr(study)


def test_errors_name_the_keywords_of_the_call() -> None:
    f = [100.0, 200.0]
    with pytest.raises(ValueError, match="`m`"):
        tiresweep.Plate().truncation(f, m=[-1], n=[2])
    with pytest.raises(ValueError, match="`n`"):
        tiresweep.Plate().truncation(f, m=[4], n=cast(Any, [2.5]))
    # A converged transverse series needs the exact sum in m: the message
    # names the keyword, not the parameter file's key.
    with pytest.raises(ValueError, match="n_max") as e:
        tiresweep.Plate().mobility(f, n_max="inf")
    assert "truncation." not in str(e.value)


def test_a_models_own_modes_are_a_modal_table() -> None:
    """The ring's modes as its table lists them (flexural, order n): the
    reference ring fitted to its own modes stays where it is."""
    ring = tiresweep.Ring()
    r = ring.fit(measured_modes=ring.modes(300.0), free=["d_nm", "kr_n_m3"])
    assert r.params["d_nm"] == pytest.approx(ring.params["d_nm"], rel=1e-6)
    assert r.params["kr_n_m3"] == pytest.approx(ring.params["kr_n_m3"], rel=1e-6)


def test_measured_frf_arrays_are_checked_where_they_are_made(tmp_path: Path) -> None:
    f = np.array([10.0, 20.0, 30.0])
    y = np.array([1e-4j, 2e-4j, 3e-4j])
    with pytest.raises(ValueError, match="one value per frequency"):
        tiresweep.MeasuredFrf(f, y[:2])
    with pytest.raises(ValueError, match="strictly increasing"):
        tiresweep.MeasuredFrf(f[::-1], y)
    with pytest.raises(ValueError, match="one value per frequency"):
        tiresweep.MeasuredFrf(f, y, [0.9])
    with pytest.raises(TypeError, match="`re`"):
        tiresweep.Ring().fit(measured_frf={"freq_hz": f, "re": y.real.astype(str), "im": y.imag})
    with pytest.raises(ValueError, match="freq_hz"):
        tiresweep.Ring().fit(measured_frf={"f": f, "mobility": y})
    # A file whose own name holds `#` is that file; a bytes path is a path.
    odd = tmp_path / "run#1.csv"
    odd.write_text("freq_hz,re,im\n10,0,1e-4\n20,0,2e-4\n")
    assert len(tiresweep.read_measured_frf(odd)) == 2
    assert len(tiresweep.read_measured_frf(os.fsencode(odd))) == 2


def test_fit_arguments_are_checked_by_name(tmp_path: Path) -> None:
    table = tmp_path / "modes.csv"
    write_ring_table(table)
    ring = tiresweep.Ring()
    with pytest.raises(ValueError, match="`starts`"):
        ring.fit(measured_modes=table, starts=-1)
    with pytest.raises(TypeError, match="fmin_hz"):
        ring.fit(measured_modes=table, fmin_hz=cast(Any, "10"))
    with pytest.raises(TypeError, match="noise"):
        ring.fit(measured_modes=table, noise=cast(Any, "false"))
    with pytest.raises(TypeError, match="profile"):
        ring.fit(measured_modes=table, profile=cast(Any, "no"))
    with pytest.raises(ValueError, match="`drive`"):
        tiresweep.Plate().mobility([100.0], drive=(0.0, 1.0))


def test_mobility_batch_names_its_options() -> None:
    with pytest.raises(TypeError, match="does not take"):
        tiresweep.mobility_batch([tiresweep.Plate()], [100.0], n_maxx=3)
    # An option bad for every set is the option's error, not set 0's.
    with pytest.raises(ValueError) as e:
        tiresweep.mobility_batch([tiresweep.Plate(), tiresweep.Plate()], [100.0], n_max=0)
    assert "parameter set" not in str(e.value) and "n_max" in str(e.value)
