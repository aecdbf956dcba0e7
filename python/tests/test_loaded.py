"""The loaded tire through the binding: `loaded=` on the mobility and the
modes, and `contact_green()`."""

import math
from pathlib import Path

import numpy as np
import pytest

import tiresweep

F = np.linspace(5.0, 800.0, 60)


def _params(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "loaded.toml"
    p.write_text(text)
    return p


def test_loaded_false_is_the_free_tire_and_a_soft_patch_changes_nothing(tmp_path: Path) -> None:
    plate = tiresweep.Plate()
    free = plate.mobility(F, m_max=200, n_max=6, drive=(0.7, 0.095), backend="cpu")
    assert np.array_equal(plate.mobility(F, m_max=200, n_max=6, drive=(0.7, 0.095), backend="cpu", loaded=False), free)
    # k_c = 1e-6 N/m³ through the coupling: the free tire to 1e-12.
    soft = tiresweep.Plate(_params(tmp_path, "[contact]\nkc_n_m3 = 1e-6\ncells_x = 3\ncells_y = 2\n"))
    y = soft.mobility(F, m_max=200, n_max=6, drive=(0.7, 0.095), loaded=True)
    assert np.max(np.abs(y - free)) < 1e-12 * np.max(np.abs(free))
    # The reference patch does change it.
    y = plate.mobility(F, m_max=200, n_max=6, drive=(0.7, 0.095), loaded=True)
    assert np.max(np.abs(y - free)) > 1e-2 * np.max(np.abs(free))


def test_loaded_transfer_mobilities_are_reciprocal() -> None:
    ring = tiresweep.Ring()
    ab = ring.mobility(F, drive_deg=40.0, resp_deg=130.0, n_max="inf", loaded=True)
    ba = ring.mobility(F, drive_deg=130.0, resp_deg=40.0, n_max="inf", loaded=True)
    assert np.max(np.abs(ab - ba) / np.abs(ab)) < 1e-11
    # Rolling: exchanging force and sensor reverses the speed.
    ab = ring.mobility(F, drive_deg=40.0, resp_deg=130.0, n_max=80, loaded=True, speed_km_h=90.0)
    ba = ring.mobility(F, drive_deg=130.0, resp_deg=40.0, n_max=80, loaded=True, speed_km_h=-90.0)
    assert np.max(np.abs(ab - ba) / np.abs(ab)) < 1e-11


def test_the_loaded_modes_split_the_pairs_and_agree_with_the_determinant() -> None:
    m = tiresweep.Ring().modes(400.0, loaded=True)
    assert isinstance(m, tiresweep.LoadedModes)
    assert m.n_kept > len(m)
    # The rotation mode has no radial motion: a node at every cell.
    i = int(np.flatnonzero(m.branch == "rotation")[0])
    assert math.isnan(m.det_freq_hz[i]) and m.freq_hz[i] == m.free_freq_hz[i]
    ok = ~np.isnan(m.det_freq_hz)
    # Modal coupling over the free modes below 2.5 x 400 Hz and the static
    # residual of the rest, against the zeros of the determinant.
    assert np.max(np.abs(m.freq_hz[ok] - m.det_freq_hz[ok]) / m.det_freq_hz[ok]) < 1e-3
    # By the continuation (rank) labels each flexural pair n = 1..4 splits
    # into one even and one odd loaded mode, the even moving up more.
    k = m.continuation_circ_order
    for n in range(1, 5):
        even = m.freq_hz[(k == n) & (m.member == "even") & (m.branch == "flexural")]
        odd = m.freq_hz[(k == n) & (m.member == "odd") & (m.branch == "flexural")]
        assert len(even) == 1 and len(odd) == 1, n
        assert even[0] > odd[0], (n, even, odd)
    # By the dominant labels the loaded even mode near 206 Hz is mostly
    # n = 4 (the rank says 3), with a negative shift from its label.
    i = int(np.argmin(np.abs(m.freq_hz - 206.2)))
    assert m.member[i] == "even" and m.circ_order[i] == 4 and m.continuation_circ_order[i] == 3
    assert m.share[i] > m.continuation_share[i] and m.freq_hz[i] < m.free_freq_hz[i]
    assert np.all(m.share >= np.nan_to_num(m.second_share, nan=0.0))
    assert isinstance(tiresweep.Plate().modes(300.0, m_max=50, n_max=3), tiresweep.Modes)
    pm = tiresweep.Plate().modes(300.0, m_max=50, n_max=3, loaded=True)
    assert isinstance(pm, tiresweep.LoadedModes) and len(pm) > 0
    rec = pm.to_records()
    assert rec.dtype.names == pm.columns and rec["member"][0] in ("single", "even", "odd")


def test_contact_greens_functions_are_the_free_receptances_between_cells() -> None:
    plate = tiresweep.Plate()
    f = np.array([0.0, 150.0, 600.0])
    g = plate.contact_green(f, m_max="inf", n_max=8)
    assert isinstance(g, tiresweep.ContactGreen)
    assert g.h.shape == (80, 80, 3) and g.h.dtype == np.complex128
    assert g.cells_x == 10 and g.cells_y == 8
    assert abs(g.area_m2 * 80 - 0.10 * 0.11) < 1e-15
    # Symmetric at rest, and one pair against the mobility between the cells.
    assert np.max(np.abs(g.h - g.h.transpose(1, 0, 2))) <= 1e-13 * np.max(np.abs(g.h))
    i, j = 3, 57
    y = plate.mobility(f[1:], m_max="inf", n_max=8, drive=(g.x_m[j], g.y_m[j]), resp=(g.x_m[i], g.y_m[i]))
    h = y / (2j * np.pi * f[1:])
    assert np.max(np.abs(g.h[i, j, 1:] - h) / np.abs(h)) < 1e-12
    # 0 Hz is the static flexibility: real for a lossless tire, finite here.
    assert np.all(np.isfinite(g.h[:, :, 0]))
    r = tiresweep.Ring().contact_green([100.0])
    assert r.h.shape == (10, 10, 1) and len(r.angle_deg) == 10


def test_the_loaded_tire_is_refused_where_it_is_not_built(tmp_path: Path) -> None:
    plate = tiresweep.Plate()
    with pytest.raises(ValueError, match="inside the contact patch"):
        plate.mobility(F, drive=(0.0, 0.095), loaded=True)
    with pytest.raises(ValueError, match="backend"):
        plate.mobility(F, m_max=50, n_max=3, loaded=True, backend="gpu")
    loaded = tiresweep.Plate(_params(tmp_path, "[contact]\nloaded = true\n"))
    with pytest.raises(ValueError, match="loaded"):
        loaded.line_map([100.0], nx=8, m_max=5, n_max=2)
    with pytest.raises(ValueError, match="loaded"):
        tiresweep.mobility_batch([loaded], [100.0])
    with pytest.raises(ValueError, match="contact.width_m"):
        tiresweep.Plate(_params(tmp_path, "[contact]\nwidth_m = 0.5\n")).mobility(F, loaded=True)
    with pytest.raises(ValueError, match="loaded"):
        plate.mobility(F, loaded="yes")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="one-dimensional"):
        plate.contact_green([[100.0, 200.0]], m_max=20, n_max=2)
    with pytest.raises(ValueError, match="contact.kc_n_m3"):
        tiresweep.Plate(_params(tmp_path, "[contact]\nkc_n_m3 = 1e31\n")).mobility(F, loaded=True)
    # The ring has no width of its own: the plate's keys do not stop it.
    ring = tiresweep.Ring(_params(tmp_path, "[contact]\nwidth_m = 0.5\ncells_y = 1000\n"))
    assert np.all(np.isfinite(ring.mobility(F, loaded=True)))
