"""Modal identification of a structure without angles
(``tiresweep.identify`` with no ``angles_deg``): 3 accelerometers × 20
hammer points, 13 viscous modes in 10–180 Hz with two pairs 0.5 % apart,
1 % complex noise; against the modes put in, and against sdypy-EMA (an
independent LSCF) on the same FRFs."""

from typing import Any, Dict, List, Tuple

import numpy as np
import numpy.typing as npt
import pytest

import tiresweep
from conftest import need_module

#: (Hz, damping ratio): two pairs 0.5 % apart, the lightest damped higher up.
STRUCTURE: List[Tuple[float, float]] = [
    (12.0, 0.0090),
    (20.0, 0.0070),
    (31.5, 0.0060),
    (45.0, 0.0040),
    (60.0, 0.0020),
    (60.3, 0.0025),
    (78.0, 0.0050),
    (95.0, 0.0030),
    (112.0, 0.0015),
    (130.0, 0.0010),
    (130.65, 0.0012),
    (155.0, 0.0008),
    (172.0, 0.0005),
]
#: 0.05 Hz bins: the lightest mode's half-power band (2ζf = 0.17 Hz) holds 3.
FREQS = np.round(np.arange(10.0, 180.0 + 1e-9, 0.05), 10)
RESPONSES = [2, 9, 15]

ComplexArray = npt.NDArray[np.complex128]


@pytest.fixture(scope="module")
def frfs() -> ComplexArray:
    """``(3, 20, n_bins)`` mobilities, m/(N s): ``iω Σ [A/(iω − s) +
    A*/(iω − s*)]``, ``A = φ_o φ_r / (2iω_d)`` (unit modal mass, real
    shapes ``φ ~ N(0, 1)/10`` seeded), times ``1 + 0.01 (g1 + i g2)/√2``."""
    rng = np.random.default_rng(13)
    phi = rng.standard_normal((len(STRUCTURE), 20)) / 10.0
    iw = 2j * np.pi * FREQS
    h = np.zeros((3, 20, len(FREQS)), dtype=np.complex128)
    for (f, z), ph in zip(STRUCTURE, phi):
        wk = 2 * np.pi * f
        wd = wk * np.sqrt(1 - z * z)
        s = -z * wk + 1j * wd
        a = np.outer(ph[RESPONSES], ph) / (2j * wd)
        h += iw * (a[:, :, None] / (iw - s) + a.conj()[:, :, None] / (iw - s.conjugate()))
    g = rng.standard_normal(h.shape) + 1j * rng.standard_normal(h.shape)
    noisy: ComplexArray = h * (1 + 0.01 * g / np.sqrt(2))
    return noisy


@pytest.fixture(scope="module")
def ours(frfs: ComplexArray) -> Dict[str, Any]:
    return tiresweep.identify(FREQS, frfs)


def nearest(t: Dict[str, Any], f: float) -> int:
    i = int(np.argmin(np.abs(t["viscous_freq_hz"] - f)))
    return i


def test_every_pole_of_the_structure_is_found(ours: Dict[str, Any]) -> None:
    t = ours["table"]
    assert len(t["freq_hz"]) == len(STRUCTURE), t["viscous_freq_hz"]
    assert np.all(t["circ_order"] == -1) and not np.any(t["in_table"])
    assert ours["residues"].shape == (len(STRUCTURE), 3, 20)
    for f, z in STRUCTURE:
        r = nearest(t, f)
        assert abs(t["viscous_freq_hz"][r] / f - 1) < 2e-4, (f, t["viscous_freq_hz"][r])
        assert abs(t["damping_ratio"][r] - z) < 2e-4, (f, z, t["damping_ratio"][r])


def test_the_poles_agree_with_sdypy_ema(frfs: ComplexArray, ours: Dict[str, Any]) -> None:
    """sdypy-EMA 0.31 fits the 60 FRFs with one common denominator (it has no
    poly-reference form). Its ``select_closest_poles`` merges each close
    pair here, so its stable poles are read directly: at the highest model
    order with a stable pole within 0.1 % of each of ours."""
    need_module("sdypy.EMA")
    from sdypy import EMA

    m = EMA.Model(
        frf=frfs.reshape(60, -1), freq=FREQS, lower=FREQS[0], upper=FREQS[-1], pol_order_high=60, frf_form="mobility"
    )
    m.get_poles(method="lscf", show_progress=False)
    t = ours["table"]
    # Its stability matrix f_stable is built by select_closest_poles (whose
    # own choice is not used here).
    m.select_closest_poles([float(t["viscous_freq_hz"][0])], f_window=4)
    lines = []
    for f, z in STRUCTURE:
        r = nearest(t, f)
        f_ours, z_ours = float(t["viscous_freq_hz"][r]), float(t["damping_ratio"][r])
        # Column c of f_stable holds the poles of all_poles[c + 1].
        picked = None
        for c in range(len(m.all_poles) - 2, -1, -1):
            fs = m.f_stable[:, c]
            ok = np.flatnonzero(fs > 0)
            if ok.size and np.min(np.abs(fs[ok] - f_ours)) < 1e-3 * f_ours:
                fp, zp = EMA.complex_freq_to_freq_and_damp(m.all_poles[c + 1])
                j = int(np.argmin(np.abs(fp - f_ours)))
                picked = (float(fp[j]), float(zp[j]))
                break
        assert picked is not None, f"sdypy-EMA has no stable pole within 0.1 % of {f_ours} Hz"
        f_s, z_s = picked
        lines.append(
            f"{f} Hz zeta {100 * z:.3f} %: ours {f_ours:.4f} Hz {100 * z_ours:.4f} %; sdypy {f_s:.4f} Hz {100 * z_s:.4f} %"
        )
    print("\n".join(lines))
    for (f, z), line in zip(STRUCTURE, lines):
        r = nearest(t, f)
        f_s, z_s = [float(v.split()[0]) for v in line.split("sdypy ")[1].split(" Hz ")]
        assert abs(f_s / t["viscous_freq_hz"][r] - 1) < 2e-4, line
        assert abs(z_s / 100 - t["damping_ratio"][r]) < 2e-4, line


def test_an_accelerance_declared_gives_the_mobility_poles(frfs: ComplexArray) -> None:
    iw = 2j * np.pi * FREQS
    a = tiresweep.identify(FREQS, frfs, max_model_order=40, refine=False)
    b = tiresweep.identify(FREQS, frfs * iw, max_model_order=40, refine=False, quantity="accelerance")
    fa, fb = a["table"]["freq_hz"], b["table"]["freq_hz"]
    assert len(fa) == len(fb) and np.allclose(fa, fb, rtol=1e-9), (fa, fb)
    with pytest.raises(ValueError, match="`quantity`"):
        tiresweep.identify(FREQS, frfs, quantity="inertance")
