"""Modal identification from Python (``tiresweep.identify``): the ring
model's own FRFs at 24 angles around the circumference with 1 % complex
noise, its hostile inputs, and the same FRFs identified by sdypy-EMA
(an independent LSCF implementation)."""

from typing import Any, Callable, Dict, Tuple

import numpy as np
import numpy.typing as npt
import pytest

import tiresweep
from conftest import need_module

#: The band, Hz: the ring's flexural orders n = 1..7 lie inside it.
F0, F1 = 100.0, 430.0
#: 0.25 Hz bins.
FREQS = np.linspace(F0, F1, 1321)
ANGLES = 360.0 * np.arange(24) / 24
DRIVE_DEG = 270.0
NOISE = 0.01
ORDERS = range(1, 8)

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]
#: ``(freq_hz, frf, angles_deg)``, as :func:`small` returns them.
Inputs = Tuple[FloatArray, ComplexArray, FloatArray]
#: ``(freq_hz, frf, angles_deg, keywords)`` of ``identify``.
Call = Tuple[FloatArray, ComplexArray, FloatArray, Dict[str, Any]]


def ring_frfs(
    freqs: FloatArray = FREQS, angles: FloatArray = ANGLES, noise: float = NOISE, seed: int = 19
) -> ComplexArray:
    """The ring's mobility (closed form, every n) at each response angle,
    force at ``DRIVE_DEG``, times ``1 + noise (g1 + i g2)/√2`` (g standard
    normal, seeded): shape ``(len(angles), len(freqs))``, m/(N s)."""
    ring = tiresweep.Ring()
    y = np.array(
        [ring.mobility(freqs, n_max="inf", drive_deg=DRIVE_DEG, resp_deg=a, backend="cpu") for a in angles]
    )
    rng = np.random.default_rng(seed)
    g = rng.standard_normal(y.shape) + 1j * rng.standard_normal(y.shape)
    noisy: ComplexArray = y * (1.0 + noise * g / np.sqrt(2.0))
    return noisy


def model_modes() -> Dict[int, Tuple[float, float]]:
    """``{n: (freq_hz, loss_factor)}`` of the ring's flexural modes n = 1..7."""
    m = tiresweep.Ring().modes(2000.0)
    out = {}
    for n in ORDERS:
        i = np.flatnonzero((m.circ_order == n) & (m.branch == "flexural"))
        assert len(i) == 1, f"no single flexural mode of order {n}"
        out[n] = (float(m.freq_hz[i[0]]), float(m.loss_factor[i[0]]))
    return out


def viscous(f_hz: float, eta: float) -> Tuple[float, float]:
    """The viscous natural frequency ``|s|/2π`` (Hz) and damping ratio
    ``−Re s/|s|`` of the pole ``s = i√Λ``, ``Λ = ω²(1 + iη)``."""
    s = 1j * np.sqrt((2 * np.pi * f_hz) ** 2 * (1 + 1j * eta))
    return abs(s) / (2 * np.pi), -s.real / abs(s)


@pytest.fixture(scope="module")
def frfs() -> ComplexArray:
    y = ring_frfs()
    assert all(f0 < F1 and f0 > F0 for f0, _ in model_modes().values()), "a flexural mode outside the band"
    return y


@pytest.fixture(scope="module")
def ours(frfs: ComplexArray) -> Dict[str, Any]:
    return tiresweep.identify(FREQS, frfs, ANGLES)


def found(result: Dict[str, Any]) -> Dict[int, int]:
    """``{n: row}`` of the table's row of each order n = 1..7 in the modal
    table (the first, by frequency)."""
    t = result["table"]
    rows = {}
    for n in ORDERS:
        i = np.flatnonzero((t["circ_order"] == n) & t["in_table"])
        assert len(i) >= 1, f"order {n} not found: {t}"
        rows[n] = int(i[0])
    return rows


def test_identify_finds_the_ring_flexural_orders_1_to_7(ours: Dict[str, Any]) -> None:
    t = ours["table"]
    rows = found(ours)
    for n, (f, eta) in model_modes().items():
        r = rows[n]
        assert t["circ_order"][r] == n
        assert t["order_share"][r] >= 0.5
        assert abs(t["freq_hz"][r] / f - 1) < 2e-3, (n, t["freq_hz"][r], f)
        assert abs(t["loss_factor"][r] - eta) < 3e-3, (n, t["loss_factor"][r], eta)
        fv, zeta = viscous(f, eta)
        assert abs(t["viscous_freq_hz"][r] / fv - 1) < 2e-3
        assert abs(t["damping_ratio"][r] - zeta) < 1.5e-3


def test_identify_result_arrays(ours: Dict[str, Any], frfs: ComplexArray) -> None:
    t = ours["table"]
    n = len(t["mode"])
    assert np.array_equal(t["mode"], np.arange(n))
    for k, v in t.items():
        assert isinstance(v, np.ndarray) and v.shape == (n,), k
    assert t["in_table"].dtype == np.bool_
    assert t["circ_order"].dtype == np.int64
    assert ours["shapes"].shape == (n, len(ANGLES)) and ours["shapes"].dtype == np.complex128
    assert ours["shares"].shape == (n, ours["circ_max"] + 1)
    assert ours["circ_max"] == 11
    assert np.allclose(ours["shares"][np.arange(n), t["circ_order"]], t["order_share"])
    band = ours["band_freq_hz"]
    assert band[0] == FREQS[0] and band[-1] == FREQS[-1]
    assert ours["band_hz"] == (band[0], band[-1])
    assert ours["synthesised"].shape == (len(ANGLES), len(band))
    assert ours["fit_error"].shape == (len(ANGLES),)
    # 1 % noise: the fit is as good as the noise lets it be.
    assert np.all(ours["fit_error"] < 0.03), ours["fit_error"]
    rel = np.linalg.norm(ours["synthesised"] - frfs, axis=1) / np.linalg.norm(frfs, axis=1)
    assert np.allclose(rel, ours["fit_error"], rtol=1e-9, atol=0)
    d = t["doublet_with"]
    assert np.all((d == -1) | ((d >= 0) & (d < n)))
    for r in np.flatnonzero(d >= 0):
        assert d[d[r]] == r
    assert isinstance(ours["choice"], str) and "automatic" in ours["choice"]
    assert isinstance(ours["notes"], list) and all(isinstance(s, str) for s in ours["notes"])


def test_identify_table_as_a_dataframe(ours: Dict[str, Any]) -> None:
    pd = need_module("pandas")
    df = pd.DataFrame(ours["table"])
    assert list(df.columns)[:3] == ["mode", "circ_order", "freq_hz"]
    assert len(df) == len(ours["table"]["mode"])
    modal = df[df.in_table]
    assert set(range(1, 8)) <= set(modal.circ_order)
    assert modal.groupby("circ_order").size().max() <= 2


def test_identify_three_axes_and_given_poles(frfs: ComplexArray) -> None:
    # One reference as (n_resp, 1, n_bins) is the same identification.
    a = tiresweep.identify(FREQS, frfs[:, None, :], ANGLES, max_model_order=24)
    b = tiresweep.identify(FREQS, frfs, ANGLES, max_model_order=24)
    assert np.array_equal(a["table"]["freq_hz"], b["table"]["freq_hz"])
    assert np.array_equal(a["shapes"], b["shapes"])
    # The poles nearest the model's frequencies, unrefined.
    want = [f for f, _ in model_modes().values()]
    c = tiresweep.identify(FREQS, frfs, ANGLES, max_model_order=24, poles_hz=want, refine=False)
    assert len(c["table"]["freq_hz"]) == len(want)
    assert np.all(np.abs(c["table"]["freq_hz"] / want - 1) < 5e-3)
    assert "nearest" in c["choice"]


# ---------------------------------------------------------------------------
# Hostile input


def small() -> Inputs:
    """Two modes at 8 angles, 400 bins: cheap FRFs for the refusals."""
    f = np.linspace(50.0, 250.0, 400)
    w = 2 * np.pi * f
    phi = np.radians(360.0 * np.arange(8) / 8)
    y = np.zeros((8, len(f)), complex)
    for n, f0 in [(2, 120.0), (3, 180.0)]:
        lam = (2 * np.pi * f0) ** 2 * (1 + 0.04j)
        y += np.cos(n * phi)[:, None] * (1j * w * 0.01 / (lam - w * w))[None, :]
    return f, y, np.degrees(phi)


@pytest.mark.parametrize(
    "change, keyword",
    [
        (lambda f, y, a: (f, y[0], a, {}), "frf"),
        (lambda f, y, a: (f, y[None, None], a, {}), "frf"),
        (lambda f, y, a: (f, y.T, a, {}), "frf"),
        (lambda f, y, a: (f, y[:, :-1], a, {}), "frf"),
        (lambda f, y, a: (f[:, None], y, a, {}), "freq_hz"),
        (lambda f, y, a: (f[::-1], y, a, {}), "freq_hz"),
        (lambda f, y, a: (f, y, a[:-1], {}), "angles_deg"),
        (lambda f, y, a: (f, y, a[:, None], {}), "angles_deg"),
        (lambda f, y, a: (f, y, np.r_[a[:-1], a[0] + 360.0], {}), "angles_deg"),
        (lambda f, y, a: (f, np.where(np.arange(y.size).reshape(y.shape) == 1234, np.nan, y), a, {}), "frf"),
        (lambda f, y, a: (f, y, a, {"max_model_order": 250}), "max_model_order"),
        (lambda f, y, a: (f, y, a, {"max_model_order": -3}), "max_model_order"),
        (lambda f, y, a: (f, y, a, {"max_model_order": 1}), "max_model_order"),
        (lambda f, y, a: (f, y, a, {"min_stable": 40}), "min_stable"),
        (lambda f, y, a: (f, y, a, {"max_circ_order": 4}), "max_circ_order"),
        (lambda f, y, a: (f, y, a, {"freq_tol": 1.5}), "freq_tol"),
        (lambda f, y, a: (f, y, a, {"damp_tol": 0.0}), "damp_tol"),
        (lambda f, y, a: (f, y, a, {"mac_min": -1.0}), "mac_min"),
        (lambda f, y, a: (f, y, a, {"doublet_window": 2.0}), "doublet_window"),
        (lambda f, y, a: (f, y, a, {"fmin_hz": 200.0, "fmax_hz": 150.0}), "fmax_hz"),
        (lambda f, y, a: (f, y, a, {"fmin_hz": 300.0, "fmax_hz": 400.0}), "fmin_hz"),
        (lambda f, y, a: (f, y, a, {"poles_hz": [400.0]}), "poles_hz"),
        (lambda f, y, a: (f, y, a, {"poles_hz": [[120.0]]}), "poles_hz"),
    ],
)
def test_identify_refusals_name_the_keyword(
    change: Callable[[FloatArray, ComplexArray, FloatArray], Call], keyword: str
) -> None:
    f, y, a, kw = change(*small())
    with pytest.raises(ValueError, match=f"`{keyword}`"):
        tiresweep.identify(f, y, a, **kw)


def test_identify_refuses_too_few_responses_and_non_numbers() -> None:
    f, y, a = small()
    with pytest.raises(ValueError, match="3 or more angles"):
        tiresweep.identify(f, y[:2], a[:2])
    with pytest.raises(TypeError, match="frf"):
        tiresweep.identify(f, y.astype(str), a)


def test_identify_small_set_works(ours: Dict[str, Any]) -> None:
    # The refusals' FRFs are themselves fine: the two modes, orders 2 and 3.
    f, y, a = small()
    r = tiresweep.identify(f, y, a, max_model_order=20)
    t = r["table"]
    got = sorted(zip(t["circ_order"][t["in_table"]], t["freq_hz"][t["in_table"]]))
    assert [n for n, _ in got] == [2, 3]
    assert np.allclose([x for _, x in got], [120.0, 180.0], rtol=1e-6)


# ---------------------------------------------------------------------------
# Against sdypy-EMA


def test_identify_agrees_with_sdypy_ema(frfs: ComplexArray, ours: Dict[str, Any]) -> None:
    need_module("sdypy.EMA")
    from sdypy import EMA

    t = ours["table"]
    rows = found(ours)
    approx = [float(t["viscous_freq_hz"][rows[n]]) for n in ORDERS]
    m = EMA.Model(frf=frfs, freq=FREQS, lower=F0, upper=F1, pol_order_high=40, frf_form="mobility")
    m.get_poles(show_progress=False)
    # Its search for stable poles starts ±f_window/2 around each frequency
    # (50 Hz by default): narrower than the ring's 20 Hz between n = 1 and
    # 2, so that it does not slide onto the neighbour.
    m.select_closest_poles(approx, f_window=10)
    model = model_modes()
    lines = []
    for k, n in enumerate(ORDERS):
        r = rows[n]
        fv, zeta = viscous(*model[n])
        f_s, z_s = float(m.nat_freq[k]), float(m.nat_xi[k])
        lines.append(
            f"n={n}: model {fv:.3f} Hz zeta {zeta:.5f}; ours {t['viscous_freq_hz'][r]:.3f} Hz "
            f"zeta {t['damping_ratio'][r]:.5f}; sdypy {f_s:.3f} Hz zeta {z_s:.5f}"
        )
    print("\n".join(lines))
    for k, n in enumerate(ORDERS):
        r = rows[n]
        fv, zeta = viscous(*model[n])
        f_s, z_s = float(m.nat_freq[k]), float(m.nat_xi[k])
        assert abs(f_s / t["viscous_freq_hz"][r] - 1) < 2e-3, lines[k]
        assert abs(f_s / fv - 1) < 2e-3, lines[k]
        assert abs(z_s - t["damping_ratio"][r]) < 1.5e-3, lines[k]
        assert abs(z_s - zeta) < 1.5e-3, lines[k]


@pytest.mark.parametrize("scale", [1e-300, 1e-200])
def test_identify_fit_errors_are_those_of_the_data_at_unit_scale(ours: Dict[str, Any], frfs: ComplexArray, scale: float) -> None:
    # The relative LSFD error of FRFs multiplied by 1e-300 or 1e-200 (their
    # squares underflow) is the one of the same FRFs at unit scale.
    scaled = tiresweep.identify(FREQS, frfs * scale, ANGLES)
    assert np.allclose(scaled["fit_error"], ours["fit_error"], rtol=1e-6, atol=0), (
        scaled["fit_error"],
        ours["fit_error"],
    )
    assert np.all(scaled["fit_error"] > 1e-3)


def test_counts_without_inf_say_so() -> None:
    f, y, a = small()
    bad: Any
    for bad in (-1, "inf", float("inf"), 2.5):
        with pytest.raises(ValueError, match="`max_model_order`.*must be a whole number >= 0$"):
            tiresweep.identify(f, y, a, max_model_order=bad)
    with pytest.raises(ValueError, match="must be above 0 and below 1"):
        tiresweep.identify(f, y, a, mac_min=1.0)
