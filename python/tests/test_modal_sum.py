"""User modal sets: modal_sum against a numpy double loop on a seeded random
set, the static limit, and the conversion of experimental (s-plane) modal
parameters."""

from typing import Any, Tuple

import numpy as np
import numpy.typing as npt
import pytest

import tiresweep

FloatArray = npt.NDArray[np.float64]
#: Poles and residues: complex128 (numpy's stubs type some complex products as float64).
Terms = npt.NDArray[np.inexact[Any]]


def random_set(rng: np.random.Generator, n_modes: int) -> Tuple[Terms, Terms]:
    """Poles spread over 10..3000 Hz with loss factors 0.005..0.2, complex
    residues of both signs."""
    f = rng.uniform(10.0, 3000.0, n_modes)
    eta = rng.uniform(0.005, 0.2, n_modes)
    w2 = (2 * np.pi * f) ** 2
    poles = w2 * (1 + 1j * eta)
    residues = rng.normal(size=n_modes) + 1j * rng.normal(size=n_modes) * 0.3
    return poles, residues


def double_loop(poles: Terms, residues: Terms, omega: FloatArray) -> npt.NDArray[np.complex128]:
    """The definition, term by term, bin by bin."""
    out = np.zeros(len(omega), dtype=np.complex128)
    for i, w in enumerate(omega):
        s = 0j
        for lam, r in zip(poles, residues):
            s += r / (lam - w * w)
        out[i] = s
    return out


def scale(poles: Terms, residues: Terms, omega: FloatArray) -> FloatArray:
    """Σ |R| / |Λ − ω²|: what errors of the sum are measured against."""
    s: FloatArray = (np.abs(residues)[None, :] / np.abs(poles[None, :] - omega[:, None] ** 2)).sum(axis=1)
    return s


@pytest.mark.parametrize("seed", [0, 1])
def test_modal_sum_matches_double_loop(seed: int) -> None:
    rng = np.random.default_rng(seed)
    poles, residues = random_set(rng, 400)
    omega = 2 * np.pi * np.sort(rng.uniform(0.0, 3500.0, 77))
    want = double_loop(poles, residues, omega)
    got = tiresweep.modal_sum(poles, residues, omega, backend="cpu")
    assert got.dtype == np.complex128 and got.shape == omega.shape
    err = np.abs(got - want) / scale(poles, residues, omega)
    assert err.max() < 1e-13, err.max()
    y = tiresweep.modal_mobility(poles, residues, omega, backend="cpu")
    err = np.abs(y - 1j * omega * want) / (omega * scale(poles, residues, omega))
    assert err.max() < 1e-13


def test_modal_sum_at_zero_is_the_static_sum() -> None:
    rng = np.random.default_rng(3)
    poles, residues = random_set(rng, 50)
    got = tiresweep.modal_sum(poles, residues, [0.0, 10.0], backend="cpu")
    np.testing.assert_allclose(got[0], (residues / poles).sum(), rtol=1e-13)
    assert tiresweep.modal_mobility(poles, residues, [0.0], backend="cpu")[0] == 0


def test_modal_sum_accepts_lists_and_shapes() -> None:
    got = tiresweep.modal_sum([1e6 + 1e4j], [2.0], [[0.0, 100.0], [200.0, 300.0]], backend="cpu")
    assert got.shape == (2, 2)
    w = np.array([[0.0, 100.0], [200.0, 300.0]])
    np.testing.assert_allclose(got, 2.0 / (1e6 + 1e4j - w**2), rtol=1e-15)


def test_ema_conversion_is_the_mirrored_pair_exactly() -> None:
    """R/(Λ − ω²) = A/(iω − s) − A/(iω + s) for Λ = −s², R = 2 s A."""
    rng = np.random.default_rng(7)
    wd = 2 * np.pi * rng.uniform(50, 1500, 30)
    zeta = rng.uniform(0.001, 0.1, 30)
    s = -zeta * wd / np.sqrt(1 - zeta**2) + 1j * wd
    a = rng.normal(size=30) + 1j * rng.normal(size=30)
    poles, residues = tiresweep.ema_to_modal(s, a)
    omega = 2 * np.pi * np.linspace(0.0, 2000.0, 101)
    want = (a[None, :] / (1j * omega[:, None] - s) - a[None, :] / (1j * omega[:, None] + s)).sum(axis=1)
    got = tiresweep.modal_sum(poles, residues, omega, backend="cpu")
    ref = (np.abs(a[None, :]) * (1 / np.abs(1j * omega[:, None] - s) + 1 / np.abs(1j * omega[:, None] + s))).sum(axis=1)
    assert (np.abs(got - want) / ref).max() < 1e-13
    # And back.
    s2, a2 = tiresweep.modal_to_ema(poles, residues)
    np.testing.assert_allclose(s2, s, rtol=1e-14)
    np.testing.assert_allclose(a2, a, rtol=1e-13)


def test_ema_conversion_of_real_modes_matches_the_conjugate_pairs() -> None:
    """Proportionally damped modes (imaginary A_r): the converted set gives
    the EMA receptance Σ A/(iω − s) + A*/(iω − s*) within 2ζ of the sum of
    absolute terms (and of the level near the peaks), and exactly at the
    undamped limit; mobility and accelerance residues convert too."""
    m = np.array([1.0, 2.5, 0.7])
    wn = 2 * np.pi * np.array([120.0, 310.0, 777.0])
    phi = np.array([1.0, -0.6, 0.8])
    omega = 2 * np.pi * np.linspace(1.0, 1000.0, 400)
    for zeta in (0.0, 1e-3, 1e-2):
        sigma = zeta * wn
        wd = wn * np.sqrt(1 - zeta**2)
        s = -sigma + 1j * wd
        a = phi**2 / (2j * m * wd)
        ema = (a / (1j * omega[:, None] - s) + np.conj(a) / (1j * omega[:, None] - np.conj(s))).sum(axis=1)
        poles, residues = tiresweep.ema_to_modal(s, a)
        got = tiresweep.modal_sum(poles, residues, omega, backend="cpu")
        # Measured against the sum of absolute terms: near an anti-resonance
        # the level itself measures cancellation.
        ref = (np.abs(a) * (1 / np.abs(1j * omega[:, None] - s) + 1 / np.abs(1j * omega[:, None] - np.conj(s)))).sum(axis=1)
        rel = np.abs(got - ema) / ref
        assert rel.max() <= 2 * zeta + 1e-11, (zeta, rel.max())
        peaks = np.abs(ema) > 0.3 * np.abs(ema).max()
        assert (np.abs(got - ema) / np.abs(ema))[peaks].max() <= 2 * zeta + 1e-11
        # The loss factor is 2ζ at the resonance, the frequency |s|.
        eta = poles.imag / poles.real
        np.testing.assert_allclose(eta, 2 * zeta * np.sqrt(1 - zeta**2) / (1 - 2 * zeta**2), atol=1e-15)
        p2, r2 = tiresweep.ema_to_modal(s, s * a, frf="mobility")
        np.testing.assert_allclose(p2, poles, rtol=1e-15)
        np.testing.assert_allclose(r2, residues, rtol=1e-14)
        p3, r3 = tiresweep.ema_to_modal(s, s * s * a, frf="accelerance")
        np.testing.assert_allclose(r3, residues, rtol=1e-14)


def test_plate_set_through_the_s_plane_and_back() -> None:
    poles, residues = tiresweep.Plate().modal_set(m_max=50, n_max=4)
    s, a = tiresweep.modal_to_ema(poles, residues)
    assert (s.imag > 0).all() and (s.real < 0).all()
    p2, r2 = tiresweep.ema_to_modal(s, a)
    np.testing.assert_allclose(p2, poles, rtol=1e-13)
    np.testing.assert_allclose(r2, residues, rtol=1e-13, atol=1e-13 * np.abs(residues).max())


def test_ema_refuses_lower_half_plane_poles() -> None:
    with pytest.raises(ValueError, match=r"`s\[1\]`.*Im s_r > 0"):
        tiresweep.ema_to_modal([-1 + 10j, -1 - 10j], [1j, 1j])
    with pytest.raises(ValueError, match="frf"):
        tiresweep.ema_to_modal([-1 + 10j], [1j], frf="velocity")
    with pytest.raises(ValueError, match="as many terms"):
        tiresweep.ema_to_modal([-1 + 10j], [1j, 2j])
