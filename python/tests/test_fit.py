"""Model updating from Python (``Ring.fit`` / ``Plate.fit``) against its
own modes and against ``tiresweep fit`` on the same modal table."""

import sys

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.9 and 3.10 (pip install tomli)
    import tomli as tomllib
from pathlib import Path
from typing import List, Tuple

import numpy as np
import pytest

import tiresweep
from conftest import RunCli

SCALE = 1.03


def ring_table(path: Path) -> List[Tuple[int, float, float]]:
    """The reference ring's flexural modes n = 1..7, frequencies times
    ``SCALE``, loss factors as they are, as a modal-table CSV."""
    m = tiresweep.Ring().modes(2000.0)
    rows = []
    for n in range(1, 8):
        i = np.flatnonzero((m.circ_order == n) & (m.branch == "flexural"))
        assert len(i) == 1, f"no single flexural mode of order {n}"
        rows.append((n, float(SCALE * m.freq_hz[i[0]]), float(m.loss_factor[i[0]])))
    path.write_text(
        "circ_order,freq_hz,loss_factor\n"
        + "".join(f"{n},{f!r},{eta!r}\n" for n, f, eta in rows)
    )
    return rows


def test_ring_fit_reproduces_a_scaled_table_and_matches_the_cli(tmp_path: Path, run_cli: RunCli) -> None:
    table = tmp_path / "modes.csv"
    rows = ring_table(table)
    # Frequencies times SCALE are the mass over SCALE²: the fit must find
    # it with the bending stiffness free too.
    free = ["rho_h_kg_m2", "d_nm"]
    ref = tiresweep.Ring().params
    r = tiresweep.Ring().fit(measured_modes=table, free=free)
    assert isinstance(r, tiresweep.FitResult)
    assert isinstance(r.model, tiresweep.Ring)
    assert r.free == free and set(r.params) == set(free)
    assert r.start == {k: ref[k] for k in free}
    assert r.params["rho_h_kg_m2"] == pytest.approx(ref["rho_h_kg_m2"] / SCALE**2, rel=1e-6)
    assert r.params["d_nm"] == pytest.approx(ref["d_nm"], rel=1e-6)
    for k in r.free:
        lo, hi = r.ci95[k]
        assert lo <= r.params[k] <= hi, k
        assert np.isfinite(r.se[k]) or not r.identified[k], k
    assert all(isinstance(w, str) for w in r.warnings)
    # The table is reproduced: every order, frequencies within 0.01 %.
    modes = r.modes
    assert list(modes["circ_order"]) == [n for n, _, _ in rows]
    assert isinstance(modes["df_pct"], np.ndarray)
    np.testing.assert_allclose(modes["measured_freq_hz"], [f for _, f, _ in rows], rtol=1e-12)
    rms = float(np.sqrt(np.mean(modes["df_pct"] ** 2)))
    assert rms < 1e-6, f"rms frequency error {rms} %"
    assert r.mode_errors[0] == pytest.approx(rms, rel=1e-9, abs=1e-12)
    # The start was 3 % off; the fit is far better.
    assert np.max(np.abs(modes["start_freq_hz"] / modes["measured_freq_hz"] - 1)) > 0.02
    assert r.cost < 1e-3 * r.start_cost
    # The fitted model is a model: its own modes are the fitted ones.
    m = r.model.modes(2000.0)
    for n, f in zip(modes["circ_order"], modes["freq_hz"]):
        i = np.flatnonzero((m.circ_order == n) & (m.branch == "flexural"))
        assert m.freq_hz[i[0]] == pytest.approx(f, rel=1e-9)
    for k, v in r.params.items():
        assert r.model.params[k] == pytest.approx(v, rel=1e-12)

    # The command line on the same table, from the same start.
    out = run_cli("fit", "--model", "ring", "--measured-modes", str(table), "--free", ",".join(free))
    fitted = tomllib.loads((out / "fitted.toml").read_text())["ring"]
    for k, v in r.params.items():
        assert fitted[k] == pytest.approx(v, rel=1e-6), k
    # Parameters not free keep their values.
    for k, v in r.model.params.items():
        if k not in r.free:
            assert v == ref[k], k
            assert fitted[k] == pytest.approx(ref[k], rel=1e-12), k


def test_fit_refuses_bad_inputs(tmp_path: Path) -> None:
    table = tmp_path / "modes.csv"
    ring_table(table)
    with pytest.raises(ValueError, match="not_a_key"):
        tiresweep.Ring().fit(measured_modes=table, free=["not_a_key"])
    with pytest.raises(ValueError, match="target"):
        tiresweep.Plate().fit()
    with pytest.raises(ValueError, match="fmin_hz"):
        tiresweep.Ring().fit(measured_modes=table, fmin_hz=10.0)
    missing = tmp_path / "missing.csv"
    with pytest.raises(FileNotFoundError, match="missing.csv"):
        tiresweep.Ring().fit(measured_modes=missing)


def test_fit_profiles_and_verdicts_match_the_cli(run_cli: RunCli) -> None:
    """Profile intervals, their limits and points, and the rule's verdicts
    on the example table, as ``fit.txt`` reports them; profiles change what
    is reported, never the fitted values."""
    from conftest import ROOT

    table = ROOT / "docs" / "examples" / "modal-table.csv"
    r = tiresweep.Ring().fit(measured_modes=table)
    assert r.profiled and "profile interval" in r.rule
    for k in r.free:
        # Profiled: none of the profile's entries is None.
        ci, limits, pts = r.profile_ci95[k], r.profile_limits[k], r.profile_points[k]
        assert ci is not None and limits is not None and pts is not None, k
        lo, hi = ci
        assert lo <= r.params[k] <= hi, k
        assert set(limits) <= {"data", "bound"}, limits
        assert pts.ndim == 2 and pts.shape[1] == 2
        assert np.all(np.diff(pts[:, 0]) >= 0)
        # The optimum is on the profile with no cost rise; where the data
        # limit a side, the profile has been followed past its threshold.
        assert np.min(np.abs(pts[:, 0] - r.params[k])) == 0.0
        if limits == ("data", "data"):
            threshold = r.profile_threshold[k]
            assert threshold is not None, k
            assert np.max(pts[:, 1]) >= 0.9 * threshold, k
        assert r.verdict[k] in ("identified", "poorly determined", "not identified")
        assert r.identified[k] == (r.verdict[k] == "identified")
        if "bound" in limits:
            assert r.verdict[k] == "not identified", k
    text = (run_cli("fit", "--model", "ring", "--measured-modes", str(table)) / "fit.txt").read_text()
    for k in r.free:
        assert f"  {k:<13} {r.verdict[k]}: {r.reason[k]}" in text, k
    wald = tiresweep.Ring().fit(measured_modes=table, profile=False)
    assert not wald.profiled and "Wald interval" in wald.rule
    assert all(v is None for v in wald.profile_ci95.values())
    assert wald.params == r.params


def test_counts_are_bounded_before_they_are_used() -> None:
    """A count a user gives is bounded with the bound in the message, and
    the interpreter survives: ``starts`` of a fit, ``nx`` of a line map
    (the FFT planner's memory is checked against the budget first)."""
    from conftest import ROOT

    table = ROOT / "docs" / "examples" / "modal-table.csv"
    with pytest.raises(ValueError, match="`starts`.*must be 1 to 10000"):
        tiresweep.Ring().fit(measured_modes=table, starts=10**9)
    with pytest.raises(MemoryError, match="FFT plans"):
        tiresweep.Plate().line_map([100.0] * 10, nx=10**10)
    # Still alive, and still right.
    assert tiresweep.Ring().fit(measured_modes=table, starts=2).runs >= 1
