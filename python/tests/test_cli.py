"""The package's arrays equal the command line's files: sweep CSVs (ring,
plate, exact sums, parameter files), the modes table, line and surface maps
(.npy) and truncation studies (CSV). Both run the same library code on the
CPU in f64, so they agree bit for bit (the CSV numbers are round-trip)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import List, Tuple

import numpy as np
import numpy.typing as npt
import pytest

import tiresweep
from conftest import RunCli, csv_columns

GRID = ["--fmin", "0", "--fmax", "2000", "--bins", "129", "--backend", "cpu"]
GRID1 = ["--fmin", "1", "--fmax", "2000", "--bins", "129", "--backend", "cpu"]


def sweep(
    run_cli: RunCli, model: str, *extra: str, grid: List[str] = GRID
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.complex128]]:
    out = run_cli("sweep", "--model", model, *grid, *extra)
    c = csv_columns(out / f"{model}.csv")
    return c["freq_hz"], c["re"] + 1j * c["im"]


def test_ring_sweep_equals_cli(run_cli: RunCli) -> None:
    f, y = sweep(run_cli, "ring")
    assert np.array_equal(tiresweep.Ring().mobility(f, backend="cpu"), y)


def test_plate_sweep_equals_cli(run_cli: RunCli) -> None:
    f, y = sweep(run_cli, "plate")
    assert np.array_equal(tiresweep.Plate().mobility(f, backend="cpu"), y)


def test_plate_transfer_cos_basis_equals_cli(run_cli: RunCli) -> None:
    f, y = sweep(
        run_cli, "plate", "--m-max", "300", "--n-max", "12", "--basis", "cos",
        "--drive-x", "0.3", "--drive-y", "0.04", "--resp-x", "1.1", "--resp-y", "0.12",
    )
    got = tiresweep.Plate().mobility(
        f, m_max=300, n_max=12, basis="cos", drive=(0.3, 0.04), resp=(1.1, 0.12), backend="cpu"
    )
    assert np.array_equal(got, y)


def test_ring_transfer_follower_equals_cli(run_cli: RunCli) -> None:
    f, y = sweep(
        run_cli, "ring", "--ring-n-max", "40", "--pressure", "follower",
        "--drive-theta", "10", "--resp-theta", "100",
    )
    got = tiresweep.Ring().mobility(
        f, n_max=40, pressure="follower", drive_deg=10, resp_deg=100, backend="cpu"
    )
    assert np.array_equal(got, y)


def test_exact_sums_equal_cli(run_cli: RunCli) -> None:
    f, y = sweep(run_cli, "plate", "--m-max", "inf", "--n-max", "30", grid=GRID1)
    assert np.array_equal(tiresweep.Plate().mobility(f, m_max=math.inf, n_max=30), y)
    f, y = sweep(run_cli, "ring", "--ring-n-max", "inf", grid=GRID1)
    assert np.array_equal(tiresweep.Ring().mobility(f, n_max="inf"), y)


def test_parameter_file_and_dict_equal_cli(run_cli: RunCli, tmp_path: Path) -> None:
    toml = tmp_path / "t.toml"
    toml.write_text(
        "[plate]\nrho_h_kg_m2 = 11.5\neta_s = 0.2\n[ring]\np0_pa = 2.2e5\n"
        "[truncation]\nplate_m_max = 200\nplate_n_max = 10\nring_n_max = 30\n"
    )
    f, y = sweep(run_cli, "plate", "--params", str(toml))
    assert np.array_equal(tiresweep.Plate(toml).mobility(f, backend="cpu"), y)
    assert np.array_equal(tiresweep.Plate(str(toml)).mobility(f, backend="cpu"), y)
    d = tiresweep.Plate({"rho_h_kg_m2": 11.5, "eta_s": 0.2})
    assert np.array_equal(d.mobility(f, m_max=200, n_max=10, backend="cpu"), y)
    f, y = sweep(run_cli, "ring", "--params", str(toml))
    assert np.array_equal(tiresweep.Ring(toml).mobility(f, backend="cpu"), y)
    assert np.array_equal(tiresweep.Ring({"p0_pa": 2.2e5}).mobility(f, n_max=30, backend="cpu"), y)


def test_modal_set_is_the_sweep(run_cli: RunCli) -> None:
    f, y = sweep(run_cli, "plate", "--m-max", "200", "--n-max", "10")
    poles, residues = tiresweep.Plate().modal_set(m_max=200, n_max=10)
    assert poles.dtype == residues.dtype == np.complex128
    assert poles.shape == (201 * 10,)
    got = tiresweep.modal_mobility(poles, residues, 2 * np.pi * f, backend="cpu")
    assert np.array_equal(got, y)
    f, y = sweep(run_cli, "ring")
    poles, residues = tiresweep.Ring().modal_set()
    assert poles.shape == (202,)
    assert np.array_equal(tiresweep.modal_mobility(poles, residues, 2 * np.pi * f, backend="cpu"), y)


def test_modes_equal_cli(run_cli: RunCli) -> None:
    out = run_cli("modes", "--fmax", "1200")
    c = csv_columns(out / "modes.csv")
    for model, cls in (("ring", tiresweep.Ring), ("plate", tiresweep.Plate)):
        sel = c["model"] == model
        m = cls().modes(1200)
        assert len(m) == sel.sum() > 5
        assert np.array_equal(m.circ_order, c["circ_order"][sel].astype(np.int64))
        assert np.array_equal(m.trans_order, c["trans_order"][sel].astype(np.int64))
        assert list(m.branch) == list(c["branch"][sel])
        assert np.array_equal(m.freq_hz, c["freq_hz"][sel])
        assert np.array_equal(m.loss_factor, c["loss_factor"][sel])


def test_exact_ring_modes_list_until_fmax(run_cli: RunCli) -> None:
    out = run_cli("modes", "--fmax", "900", "--ring-n-max", "inf")
    c = csv_columns(out / "modes.csv")
    sel = c["model"] == "ring"
    m = tiresweep.Ring().modes(900, n_max="inf")
    assert np.array_equal(m.freq_hz, c["freq_hz"][sel])


@pytest.mark.parametrize("exact", [False, True])
def test_plate_line_map_equals_cli(run_cli: RunCli, exact: bool) -> None:
    extra = ["--m-max", "inf", "--n-max", "20"] if exact else ["--m-max", "150", "--n-max", "12"]
    out = run_cli("map", "line", "--fmin", "50", "--fmax", "1500", "--bins", "17", "--nx", "64",
                  "--y", "0.0475", "--drive-y", "0.0475", "--backend", "cpu", *extra)
    f = np.load(out / "map-line-plate-freq_hz.npy")
    m = tiresweep.Plate().line_map(
        f, y_m=0.0475, nx=64, drive=(0.0, 0.0475), backend="cpu",
        m_max=math.inf if exact else 150, n_max=20 if exact else 12,
    )
    assert m.y.shape == m.k.shape == (17, 64) and m.y.dtype == np.complex128
    assert np.array_equal(m.y, np.load(out / "map-line-plate.npy"))
    assert np.array_equal(m.k, np.load(out / "map-line-plate-k.npy"))
    assert np.array_equal(m.x_m, np.load(out / "map-line-plate-x_m.npy"))
    assert np.array_equal(m.k_rad_m, np.load(out / "map-line-plate-k_rad_m.npy"))


def test_ring_line_map_equals_cli(run_cli: RunCli) -> None:
    out = run_cli("map", "line", "--model", "ring", "--fmin", "20", "--fmax", "400", "--bins", "9",
                  "--nx", "32", "--ring-n-max", "50", "--backend", "cpu")
    f = np.load(out / "map-line-ring-freq_hz.npy")
    m = tiresweep.Ring().line_map(f, nx=32, n_max=50, backend="cpu")
    assert np.array_equal(m.y, np.load(out / "map-line-ring.npy"))
    assert np.array_equal(m.theta_rad, np.load(out / "map-line-ring-theta_rad.npy"))
    assert np.array_equal(m.order, np.load(out / "map-line-ring-order.npy"))


@pytest.mark.parametrize("exact", [False, True])
def test_surface_map_equals_cli(run_cli: RunCli, exact: bool) -> None:
    extra = ["--m-max", "inf", "--n-max", "15"] if exact else ["--m-max", "120", "--n-max", "15"]
    out = run_cli("map", "surface", "--freqs", "150,400,880", "--nx", "32", "--ny", "9",
                  "--backend", "cpu", *extra)
    s = tiresweep.Plate().surface_map(
        [150, 400, 880], nx=32, ny=9, m_max=math.inf if exact else 120, n_max=15, backend="cpu"
    )
    assert s.y.shape == (3, 9, 32)
    assert np.array_equal(s.y, np.load(out / "map-surface.npy"))
    assert np.array_equal(s.x_m, np.load(out / "map-surface-x_m.npy"))
    assert np.array_equal(s.y_m, np.load(out / "map-surface-y_m.npy"))


def test_truncation_equals_cli(run_cli: RunCli) -> None:
    out = run_cli("truncation", "--m", "10,50,200", "--n", "1,5,20", "--bins", "65", "--backend", "cpu")
    c = csv_columns(out / "truncation.csv")
    f = np.linspace(0.0, 2000.0, 65)
    t = tiresweep.Plate().truncation(f, m=[200, 10, 50], n=[1, 5, 20], backend="cpu")
    assert list(t.m) == [10, 50, 200] and list(t.n) == [1, 5, 20]
    assert t.y.shape == (3, 3, 65) and t.octave_rms_db.shape == (3, 3, 8)
    assert np.array_equal(t.max_db.reshape(-1), c["max_db_err"])
    assert np.array_equal(t.rms_db.reshape(-1), c["rms_db_err"])
    assert np.array_equal(t.rms_db_residual.reshape(-1), c["rms_db_err_residual"])
    octs = np.stack([c[f"octave_{fc:g}hz_rms_db"] for fc in tiresweep.OCTAVES_HZ], axis=1)
    np.testing.assert_array_equal(t.octave_rms_db.reshape(-1, 8), octs)
    # The largest truncation is the plate sweep of that truncation.
    y = tiresweep.Plate().mobility(f, m_max=200, n_max=20, backend="cpu")
    np.testing.assert_allclose(t.y[2, 2], y, rtol=1e-12, atol=0)
