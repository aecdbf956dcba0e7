"""Modal identification from measured FRFs around the circumference
(PolyMAX, LSFD, circumferential orders)."""

from __future__ import annotations

from typing import Any, Dict, Optional

import numpy as np

from . import _tiresweep as _native
from ._args import _order, _real_array
from ._docs import public


@public
def identify(
    freq_hz: Any,
    frf: Any,
    angles_deg: Any = None,
    *,
    fmin_hz: Optional[float] = None,
    fmax_hz: Optional[float] = None,
    max_model_order: Optional[int] = None,
    min_stable: Optional[int] = None,
    freq_tol: float = 0.01,
    damp_tol: float = 0.05,
    mac_min: float = 0.98,
    poles_hz: Any = None,
    max_circ_order: Optional[int] = None,
    doublet_window: float = 0.1,
    refine: bool = True,
    drive_deg: Optional[float] = None,
    fold_check: bool = True,
    quantity: str = "mobility",
) -> Dict[str, Any]:
    """Modal identification from measured FRFs, of a tire around its
    circumference or of any structure.

    As `tiresweep identify` does it: poles by PolyMAX over model orders 1..`max_model_order` (automatic by default),
    the stable ones chosen from the stabilisation diagram (or those nearest
    `poles_hz`), refined by output error (`refine`), residues and shapes by
    LSFD with lower and upper residual terms over the band widened by 5 %
    where the data reach (modes in that margin are fitted as background,
    not reported); with `angles_deg`, each shape's circumferential order,
    with doublets paired (documentation: Model, §11 Modal identification
    from measured FRFs).

    Parameters
    ----------
    freq_hz : array_like
        The frequency grid, Hz, one-dimensional, strictly increasing, `>= 0`.
    frf : array_like
        FRFs (mobility by default, see `quantity`), time dependence
        e^{+iωt} (converted to complex128), of shape `(n_resp, n_bins)` (one
        reference) or `(n_resp, n_ref, n_bins)`, `n_bins = len(freq_hz)`.
        With more references than responses (hammer points, a few
        accelerometers) the poles are fitted to the transposed FRFs, at
        the cost of the smaller number.
    angles_deg : array_like, optional
        The angle of each response around the circumference, degrees (as the
        ring's `resp_deg`), one per response, distinct modulo 360; 3 or
        more. Without it the poles, residues and synthesis come back with
        no circumferential order (`circ_order` -1) and no modal table.
    fmin_hz, fmax_hz : float, optional
        The band, Hz (default: the first bin above 0 Hz to the last); it
        needs `2 (max_model_order + 1)` bins or more.
    max_model_order : int, optional
        The highest PolyMAX model order (2 to 400). Default: automatic,
        orders 1 to 40 doubled (to at most 160, and 480 poles per order)
        until the modes chosen stop changing (`converged` says whether they
        did).
    min_stable : int, optional
        A pole stable at `min_stable` model orders or more is a mode
        (default: a quarter of the model orders, rounded up).
    freq_tol : float, default 0.01
        Stability between successive model orders: natural frequency within
        this, relative (dimensionless).
    damp_tol : float, default 0.05
        Stability: loss factor within this, relative (dimensionless).
    mac_min : float, default 0.98
        Stability: MAC above this (dimensionless, 0 to 1) of the
        participation vectors (several references and responses: the left
        null vectors of the denominator) or of the shapes.
    poles_hz : array_like, optional
        Approximate natural frequencies, Hz, in place of the automatic
        choice: the pole nearest each, within 5 %.
    max_circ_order : int, optional
        The highest circumferential order of the projection (default: all
        the angles resolve, `(J − 1) // 2` for J angles, at most 128).
    doublet_window : float, default 0.1
        Two modes of one order closer than this (relative frequency
        difference, dimensionless) are a doublet.
    refine : bool, default True
        Refine the chosen poles by output error.
    drive_deg : float, optional
        The drive's angle, degrees. Where the angles cover too little of the
        circle to tell `cos nφ` from `sin nφ` (12 angles over 0–165°), the
        shapes are projected onto the standing wave even about the drive,
        `cos n(φ − φ_d)`, which resolves orders up to one less than the
        number of angles.
    fold_check : bool, default True
        Keep out of the modal table a mode whose labelled order falls with
        frequency (an order folded past what the angles resolve); its
        `could_be` lists the higher orders that explain its shape as well.
    quantity : str, default "mobility"
        What `frf` holds: "mobility" (m/(N s)), "accelerance" (m/(N s²),
        divided by iω, a 0 Hz bin dropped) or "receptance" (m/N, times iω).

    Returns
    -------
    dict
        The identification:

        * `table`: dict of numpy arrays, one row per mode by frequency
          (`pandas.DataFrame(result["table"])`): `mode` (row index,
          0-based), `circ_order` (n), `freq_hz` (Hz, `√Re Λ / 2π`,
          `Λ = −s²`), `loss_factor` (`Im Λ / Re Λ`, hysteretic,
          dimensionless), `viscous_freq_hz` (Hz, `|s| / 2π`),
          `damping_ratio` (`−Re s / |s|`, viscous, dimensionless), `mpc`
          (modal phase collinearity of the shape, 0 to 1), `order_share` (share of the labelled order in the shape, 0 to 1),
          `ellipticity` (0 standing wave, 1 travelling), `orientation_deg`
          (φ₀ of `cos n(φ − φ₀)`, degrees), `stable_orders` (model orders at
          which the pole is stable), `from_model_order`, `doublet_with` (row
          of its doublet partner, -1 if none) and `in_table` (bool: the mode
          goes into the modal table that `fit(measured_modes=...)` reads, an
          order share of 0.5 or more, not folded, and at most two modes per
          order); without angles `circ_order` is -1 and `order_share`,
          `ellipticity` and `orientation_deg` are NaN;
        * `shapes`: complex128 `(n_modes, n_resp)`, residues in 1/kg of the
          best-driven reference direction;
        * `shares`: `(n_modes, circ_max + 1)`, the share of every order
          0..`circ_max` (0 to 1; no columns without angles);
        * `residues`: complex128 `(n_modes, n_resp, n_ref)`, 1/kg (for a
          mobility), the LSFD residues of every FRF;
        * `could_be`: per mode, `None`, or the higher orders a folded mode
          could be;
        * `fit_error`: relative rms error of the LSFD fit over the band
          (dimensionless), per FRF (`n_resp * n_ref`, response-major);
        * `synthesised`: complex128 `(n_resp * n_ref, n_band_bins)`, the
          fitted FRFs, m/(N s), at `band_freq_hz`;
        * `band_freq_hz`: the bins of the fitted band, Hz;
        * `band_hz` (the band's first and last bin, Hz), `fit_hz` (the
          fitted band's, Hz), `model_orders` (of the diagram), `converged`
          (the automatic choice settled: bool, `None` with
          `max_model_order`), `circ_max` (the highest order projected, 0
          without angles), `notes` (list of str: unresolved
          doublets, orders at the resolution limit), `choice` (str: how the
          poles were chosen).

    Raises
    ------
    ValueError
        Bad arguments, the message naming the keyword; FRFs in which no pole
        is stable.
    {{raises.arrays_type}}

    Notes
    -----
    The GIL is released while the identification runs.
    """
    f = _real_array(freq_hz, "freq_hz")
    y = np.asarray(frf)
    if y.dtype.kind not in "iufc":
        raise TypeError(f"frf must be numbers (converted to complex128), not an array of dtype {y.dtype}")
    y = np.ascontiguousarray(y, dtype=np.complex128)
    a = None if angles_deg is None else _real_array(angles_deg, "angles_deg")
    if not isinstance(quantity, str):
        raise TypeError(f'quantity must be "mobility", "accelerance" or "receptance", not {quantity!r}')
    if not isinstance(fold_check, (bool, np.bool_)):
        raise TypeError(f"fold_check must be True or False, not {fold_check!r}")
    if drive_deg is not None and (
        isinstance(drive_deg, (bool, np.bool_)) or not isinstance(drive_deg, (int, float, np.integer, np.floating))
    ):
        raise TypeError(f"drive_deg must be a number (degrees), not {drive_deg!r}")
    p = None if poles_hz is None else _real_array(poles_hz, "poles_hz")
    return _native.identify(
        f,
        y,
        a,
        fmin_hz,
        fmax_hz,
        _order(max_model_order),
        _order(min_stable),
        freq_tol,
        damp_tol,
        mac_min,
        p,
        _order(max_circ_order),
        doublet_window,
        refine,
        None if drive_deg is None else float(drive_deg),
        bool(fold_check),
        quantity,
    )
