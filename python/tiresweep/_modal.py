"""Modal sums of any modal set, and the conversions between the s-plane
poles and residues of experimental modal analysis and the ω² plane of the
models."""

from __future__ import annotations

from typing import Any, Tuple

import numpy as np

from . import _tiresweep as _native
from ._args import _complex_array, _real_array
from ._docs import public


@public
def modal_sum(
    poles: Any,
    residues: Any,
    omega: Any,
    *,
    backend: str = "auto",
    precision: str = "f32",
) -> np.ndarray:
    """The modal sum `H(ω) = Σ_r R_r / (Λ_r − ω²)` of any modal set: a receptance, m/N.

    The convention of the models (documentation: Model, §1 Conventions and
    the common modal form): poles in the ω² plane, hysteretic damping, time
    dependence e^{+iωt}. The set runs on the engine the models use, with its
    chunking, accuracy and checks. Poles and residues from experimental modal
    analysis (s-plane poles `s_r` with their conjugates) convert with
    [ema_to_modal][tiresweep.ema_to_modal];
    [modal_mobility][tiresweep.modal_mobility] gives the mobility, `iω`
    times this sum.

    Parameters
    ----------
    {{poles}}
    {{residues}}
    {{omega}}
    {{backend}}
    {{precision}}

    Returns
    -------
    numpy.ndarray
        The receptance `H(ω)`, m/N, complex128 of `omega`'s shape.

    Raises
    ------
    {{raises.modal_sum}}
    {{raises.gpu}}
    {{raises.memory.omega}}
    {{raises.arrays_type}}

    Notes
    -----
    Internally the engine evaluates `iω Σ` and this divides by `iω`; at
    `ω = 0` the sum is the static `Σ R_r / Λ_r`, in f64 on the CPU. The GIL
    is released while the sum runs, and Ctrl-C stops it.

    Examples
    --------
    One mode at 100 Hz with a loss factor of 5 %, unit modal mass:

    >>> import numpy as np
    >>> poles = np.array([(2 * np.pi * 100) ** 2 * (1 + 0.05j)])  # rad²/s²
    >>> residues = np.array([1.0 + 0j])  # 1/kg
    >>> tiresweep.modal_sum(poles, residues, [0.0, 2 * np.pi * 100])  # m/N
    array([2.52671281e-06-1.26335640e-07j, 0.00000000e+00-5.06605918e-05j])
    """
    return _modal_sum(poles, residues, omega, backend, precision, False)


@public
def modal_mobility(
    poles: Any,
    residues: Any,
    omega: Any,
    *,
    backend: str = "auto",
    precision: str = "f32",
) -> np.ndarray:
    """The mobility `Y(ω) = iω Σ_r R_r / (Λ_r − ω²)` of any modal set, m/(N s).

    [modal_sum][tiresweep.modal_sum] times `iω`, the engine's own product:
    the form of [Ring.mobility][tiresweep.Ring.mobility] and
    [Plate.mobility][tiresweep.Plate.mobility], so that the sets of
    `modal_set` give the models' mobilities back (documentation: Model, §1
    Conventions and the common modal form).

    Parameters
    ----------
    {{poles}}
    {{residues}}
    {{omega}}
    {{backend}}
    {{precision}}

    Returns
    -------
    numpy.ndarray
        The mobility `Y(ω)`, m/(N s), complex128 of `omega`'s shape, time
        dependence e^{+iωt}.

    Raises
    ------
    {{raises.modal_sum}}
    {{raises.gpu}}
    {{raises.memory.omega}}
    {{raises.arrays_type}}

    Notes
    -----
    {{notes.gil_sum}}

    Examples
    --------
    >>> import numpy as np
    >>> ring = tiresweep.Ring()
    >>> poles, residues = ring.modal_set(n_max=3)
    >>> f = np.array([100.0, 200.0])  # Hz
    >>> np.allclose(tiresweep.modal_mobility(poles, residues, 2 * np.pi * f),
    ...             ring.mobility(f, n_max=3, backend="cpu"))
    True
    """
    return _modal_sum(poles, residues, omega, backend, precision, True)


def _modal_sum(poles, residues, omega, backend, precision, times_i_omega):
    p = _complex_array(poles, "poles")
    r = _complex_array(residues, "residues")
    w = _real_array(omega, "omega")
    y = _native.modal_sum(p, r, w.reshape(-1), backend, precision, times_i_omega)
    return y.reshape(w.shape)


@public
def ema_to_modal(s: Any, residues: Any, *, frf: str = "receptance") -> Tuple[np.ndarray, np.ndarray]:
    """Convert the s-plane poles and residues of modal analysis to the ω² plane.

    From the form of experimental modal analysis (EMA) to that of
    [modal_sum][tiresweep.modal_sum].

    EMA tools describe a receptance (displacement over force, e^{+iωt},
    `s = iω`) as pairs of conjugate poles:

    ```text
    H(ω) = Σ_r [ A_r / (iω − s_r) + A_r* / (iω − s_r*) ],   s_r = −σ_r + iω_dr
    ```

    Pass one pole of each pair, the one with `Im s_r > 0`, and its residue
    `A_r`; the conjugates are implied. The result is the input of
    [modal_sum][tiresweep.modal_sum] and
    [modal_mobility][tiresweep.modal_mobility].

    Parameters
    ----------
    s : array_like
        The poles `s_r = −σ_r + iω_dr`, rad/s, one-dimensional, each with
        `Im s_r > 0` (converted to complex128).
    residues : array_like
        Their residues, as many as `s` (converted to complex128): `A_r` of a
        receptance, m/(N s) (= s/kg); with `frf="mobility"` the residues
        `B_r = s_r A_r` of a mobility fit, 1/kg; with `frf="accelerance"`
        the residues `s_r² A_r`, 1/(kg s).
    frf : {"receptance", "mobility", "accelerance"}, default "receptance"
        The FRF the residues were fitted to (the constant terms the mobility
        and accelerance forms add are dropped).

    Returns
    -------
    poles : numpy.ndarray
        `Λ_r = −s_r²`, rad²/s², complex128.
    residues : numpy.ndarray
        `R_r = 2 s_r A_r`, 1/kg, complex128.

    Raises
    ------
    ValueError
        `s` and `residues` of different lengths or not one-dimensional; a
        pole with `Im s_r <= 0` (the message names it); a bad `frf`.
    {{raises.arrays_type}}

    Notes
    -----
    The identity behind it, exact for every ω:

    ```text
    R_r / (Λ_r − ω²) = A_r / (iω − s_r) − A_r / (iω + s_r)
    ```

    so each term keeps the resonant half of the pair exactly and replaces the
    non-resonant conjugate `A_r*/(iω − s_r*)` by `−A_r/(iω + s_r)`, its
    mirror: the two are equal for undamped modes with imaginary residues
    (real modes, `A_r = −i φ_r(x) φ_r(x0) / (2 ω_r)`), and differ by O(ζ_r)
    off resonance otherwise. `Λ_r = ω_dr² − σ_r² + 2iσ_rω_dr`: natural
    frequency `|s_r|` within O(ζ²), loss factor `η_r ≈ 2ζ_r` (viscous
    damping becomes hysteretic at the resonance).

    Examples
    --------
    >>> import numpy as np
    >>> s = np.array([-2 * np.pi * 1.0 + 2j * np.pi * 100.0])  # rad/s: 100 Hz, ζ = 1 %
    >>> poles, residues = tiresweep.ema_to_modal(s, np.array([-0.01j]))
    >>> np.sqrt(poles.real) / (2 * np.pi)  # natural frequency, Hz
    array([99.99499987])
    """
    sv = _complex_array(s, "s")
    a = _complex_array(residues, "residues")
    if sv.shape != a.shape:
        raise ValueError(
            f"residues must have as many terms as s ({len(a)} against {len(sv)})"
        )
    bad = np.flatnonzero(~(sv.imag > 0))
    if len(bad):
        r = int(bad[0])
        raise ValueError(
            f"parameter `s[{r}]` = {sv[r]}: pass one pole of each conjugate pair, "
            "the one with Im s_r > 0 (the conjugate is implied)"
        )
    if frf == "receptance":
        pass
    elif frf == "mobility":
        a = a / sv
    elif frf == "accelerance":
        a = a / (sv * sv)
    else:
        raise ValueError(
            f'parameter `frf` = "{frf}": must be "receptance", "mobility" or "accelerance"'
        )
    return -(sv * sv), 2.0 * sv * a


@public
def modal_to_ema(poles: Any, residues: Any) -> Tuple[np.ndarray, np.ndarray]:
    """Convert ω²-plane poles and residues to s-plane poles and residues.

    The inverse of [ema_to_modal][tiresweep.ema_to_modal] with
    `frf="receptance"`: `s_r = i √Λ_r`, the root with `Im s_r > 0`, and
    `A_r = R_r / (2 s_r)`.

    Parameters
    ----------
    poles : array_like
        The poles `Λ_r`, rad²/s², one-dimensional (converted to complex128).
    residues : array_like
        The residues `R_r`, 1/kg, as many as `poles` (converted to
        complex128).

    Returns
    -------
    s : numpy.ndarray
        The s-plane poles `s_r`, rad/s, complex128, one of each conjugate
        pair: the one with `Im s_r > 0` (`Im s_r = 0` for a real
        `Λ_r <= 0`).
    residues : numpy.ndarray
        The receptance residues `A_r`, m/(N s) (= s/kg), complex128.

    Raises
    ------
    ValueError
        `poles` and `residues` of different lengths or not one-dimensional.
    {{raises.arrays_type}}
    """
    p = _complex_array(poles, "poles")
    r = _complex_array(residues, "residues")
    if p.shape != r.shape:
        raise ValueError(f"residues must have as many terms as poles ({len(r)} against {len(p)})")
    root = np.sqrt(p)  # principal root: Re >= 0
    s = 1j * root
    s = np.where(s.imag > 0, s, -s)
    return s, r / (2.0 * s)
