"""The rolling tire through the binding: `speed_km_h=` on the mobility."""

import math
from pathlib import Path

import numpy as np
import pytest

import tiresweep

F = np.linspace(5.0, 600.0, 120)


def test_speed_zero_is_the_tire_at_rest_bit_for_bit() -> None:
    plate = tiresweep.Plate()
    ring = tiresweep.Ring()
    assert np.array_equal(plate.mobility(F, speed_km_h=0.0, backend="cpu"), plate.mobility(F, backend="cpu"))
    assert np.array_equal(ring.mobility(F, speed_km_h=0, backend="cpu"), ring.mobility(F, backend="cpu"))


def test_reciprocity_with_rotation_reverses_the_speed() -> None:
    # Y(a, b; V) = Y(b, a; -V): the transfer mobility with force and
    # sensor exchanged is the one of the tire turning the other way.
    plate = tiresweep.Plate()
    a, b = (0.1, 0.05), (0.6, 0.12)
    ab = plate.mobility(F, m_max=200, n_max=6, drive=a, resp=b, speed_km_h=90.0)
    ba = plate.mobility(F, m_max=200, n_max=6, drive=b, resp=a, speed_km_h=-90.0)
    assert np.max(np.abs(ab - ba) / np.abs(ab)) < 1e-12
    same = plate.mobility(F, m_max=200, n_max=6, drive=b, resp=a, speed_km_h=90.0)
    assert np.max(np.abs(ab - same) / np.abs(ab)) > 1e-3, "rotation breaks the symmetry"
    ring = tiresweep.Ring()
    ab = ring.mobility(F, drive_deg=10.0, resp_deg=100.0, speed_km_h=70.0, n_max="inf")
    ba = ring.mobility(F, drive_deg=100.0, resp_deg=10.0, speed_km_h=-70.0, n_max="inf")
    assert np.max(np.abs(ab - ba) / np.abs(ab)) < 1e-10


def test_the_exact_ring_at_speed_is_the_limit_of_the_truncation() -> None:
    ring = tiresweep.Ring()
    exact = ring.mobility(F, n_max=math.inf, speed_km_h=100.0)
    brute = ring.mobility(F, n_max=20000, speed_km_h=100.0)
    assert np.max(np.abs(exact - brute) / np.abs(exact)) < 1e-9


def test_a_parameter_files_rolling_table_is_the_calls_speed(tmp_path: Path) -> None:
    p = tmp_path / "rolling.toml"
    p.write_text("[rolling]\nspeed_km_h = 80.0\nhoop_fraction = 0.9\n")
    from_file = tiresweep.Plate(p).mobility(F, m_max=300, n_max=8)
    given = tiresweep.Plate().mobility(F, m_max=300, n_max=8, speed_km_h=80.0, hoop_fraction=0.9)
    assert np.array_equal(from_file, given)
    batch = tiresweep.mobility_batch([tiresweep.Plate()] * 2, F, m_max=300, n_max=8, speed_km_h=80.0, hoop_fraction=0.9)
    assert np.array_equal(batch[1], given)


def test_what_runs_at_rest_only_refuses_a_speed_by_name(tmp_path: Path) -> None:
    plate = tiresweep.Plate()
    with pytest.raises(ValueError, match="speed_km_h.*GPU|backend.*speed_km_h"):
        plate.mobility(F, speed_km_h=50.0, backend="gpu")
    p = tmp_path / "rolling.toml"
    p.write_text("[rolling]\nspeed_km_h = 50.0\n")
    rolling = tiresweep.Plate(p)
    with pytest.raises(ValueError, match="speed_km_h.*line_map"):
        rolling.line_map([100.0], nx=64, m_max=50, n_max=4)
    with pytest.raises(ValueError, match="speed_km_h.*modal_set"):
        rolling.modal_set(m_max=50, n_max=4)
    with pytest.raises(ValueError, match="hoop_fraction"):
        plate.mobility(F, speed_km_h=50.0, hoop_fraction=1.5)
    with pytest.raises(ValueError, match="cosine|basis"):
        plate.mobility(F, speed_km_h=50.0, basis="cos")


def test_speeds_past_any_tire_and_options_without_effect_are_refused_at_once() -> None:
    import time

    plate, ring = tiresweep.Plate(), tiresweep.Ring()
    for speed in (1e200, 1e308, -1e160, 1001.0):
        t0 = time.monotonic()
        with pytest.raises(ValueError, match=r"`speed_km_h`.*within ±1000 km/h"):
            plate.mobility(F, speed_km_h=speed)
        with pytest.raises(ValueError, match=r"`speed_km_h`.*within ±1000 km/h"):
            plate.contact_green(np.linspace(0.0, 2000.0, 10), speed_km_h=speed)
        with pytest.raises(ValueError, match=r"`speed_km_h`.*within ±1000 km/h"):
            ring.mobility(F, speed_km_h=speed, n_max="inf")
        assert time.monotonic() - t0 < 5.0
    for call in (
        lambda: plate.mobility(F, hoop_fraction=0.5),
        lambda: tiresweep.mobility_batch([plate], F, hoop_fraction=0.5),
        lambda: plate.contact_green(np.linspace(0.0, 2000.0, 10), hoop_fraction=0.5),
    ):
        with pytest.raises(ValueError, match="`hoop_fraction`.*not used at speed 0"):
            call()
    with pytest.raises(ValueError, match="`n_tol`.*no effect with a finite n_max"):
        plate.mobility(F, n_tol=1e-4)
    # With n_max="inf" the tolerance is the one asked for.
    assert np.all(np.isfinite(plate.mobility(F[:4], n_max="inf", m_max="inf", n_tol=1e-4)))
