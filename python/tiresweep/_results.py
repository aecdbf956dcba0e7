"""The results the models return: tables of modes, contact Green's
functions, line and surface maps, truncation studies and model updates.
Built by the package from the library's arrays, not by users."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Dict, Tuple

import numpy as np

from ._args import _pandas
from . import _tiresweep as _native
from ._docs import fill, public

if TYPE_CHECKING:
    from ._models import _Model

OCTAVES_HZ: Tuple[float, ...] = tuple(_native.OCTAVES_HZ)
"""Nominal octave-band centre frequencies of the truncation study, Hz
(``TruncationStudy.octave_rms_db`` has one column per band)."""


@public
class Modes:
    """Natural frequencies and modal loss factors of one model, a table of modes.

    Returned by [Ring.modes][tiresweep.Ring.modes],
    [Plate.modes][tiresweep.Plate.modes] and
    [read_modal_table][tiresweep.read_modal_table]; built by the package,
    not by users. The columns are numpy arrays of equal length, one row per
    mode, sorted by frequency within each model (a table read from a file
    keeps the file's order).

    `modes["freq_hz"]` gives a column (a `KeyError` names the columns for
    any other name), `len(modes)` the number of rows,
    [to_records][tiresweep.Modes.to_records] a numpy structured array and
    [to_pandas][tiresweep.Modes.to_pandas] a `pandas.DataFrame` (pandas is
    needed for that one only).

    Attributes
    ----------
    model : str
        Whose modes: `"ring"`, `"plate"`, or `"measured"` for a table read
        by [read_modal_table][tiresweep.read_modal_table].
    circ_order : numpy.ndarray
        Circumferential order, int64: n for the ring, m for the plate.
    trans_order : numpy.ndarray
        Transverse order, int64: 0 for the ring, n for the plate.
    branch : numpy.ndarray
        Branch, str (`<U11`): `"flexural"`, `"extensional"`, `"rotation"`
        or `"breathing"` for the ring, `"-"` for the plate and for a
        measured table.
    freq_hz : numpy.ndarray
        Natural frequency, Hz, float64: `sqrt(Re Λ) / 2π`.
    loss_factor : numpy.ndarray
        Modal loss factor, dimensionless, float64: `Im Λ / Re Λ`.
    columns : tuple of str
        The column names, in order: `("circ_order", "trans_order",
        "branch", "freq_hz", "loss_factor")`.

    Examples
    --------
    >>> modes = tiresweep.Ring().modes(200)  # the ring's modes up to 200 Hz
    >>> modes
    Modes(ring, 4 modes, freq_hz=[127.2, 142.3, 162.9, 188.2])
    >>> modes["circ_order"], modes["branch"][:2]
    (array([0, 1, 2, 3]), array(['rotation', 'flexural'], dtype='<U11'))
    """

    columns = ("circ_order", "trans_order", "branch", "freq_hz", "loss_factor")

    def __init__(self, model: str, data: Dict[str, Any]):
        self.model = model
        self.circ_order: np.ndarray = np.asarray(data["circ_order"], dtype=np.int64)
        self.trans_order: np.ndarray = np.asarray(data["trans_order"], dtype=np.int64)
        branch = data.get("branch")
        if branch is None:
            branch = ["-"] * len(data["freq_hz"])
        self.branch: np.ndarray = np.asarray(branch, dtype="<U11")
        self.freq_hz: np.ndarray = np.asarray(data["freq_hz"], dtype=np.float64)
        self.loss_factor: np.ndarray = np.asarray(data["loss_factor"], dtype=np.float64)

    def __len__(self) -> int:
        return len(self.freq_hz)

    def __getitem__(self, column: str) -> np.ndarray:
        if column not in self.columns:
            raise KeyError(f"{column!r} is not a column; columns: {', '.join(self.columns)}")
        return getattr(self, column)

    def to_records(self) -> np.ndarray:
        """The table as a numpy structured array, one record per mode.

        Returns
        -------
        numpy.ndarray
            A structured array of `len(self)` records with the fields
            `circ_order` (int64), `trans_order` (int64), `branch` (`<U11`),
            `freq_hz` (float64, Hz) and `loss_factor` (float64,
            dimensionless), in the table's order.
        """
        out = np.empty(
            len(self),
            dtype=[
                ("circ_order", np.int64),
                ("trans_order", np.int64),
                ("branch", "<U11"),
                ("freq_hz", np.float64),
                ("loss_factor", np.float64),
            ],
        )
        for c in self.columns:
            out[c] = getattr(self, c)
        return out

    @fill
    def to_pandas(self):
        """The table as a `pandas.DataFrame`, one row per mode.

        Returns
        -------
        pandas.DataFrame
            The columns of `columns`: `circ_order`, `trans_order`,
            `branch`, `freq_hz` (Hz) and `loss_factor` (dimensionless), and
            for a `LoadedModes` its loaded columns, in the table's order.

        Raises
        ------
        {{raises.pandas}}
        """
        pd = _pandas("Modes.to_pandas")
        return pd.DataFrame({c: getattr(self, c) for c in self.columns})

    def __repr__(self) -> str:
        head = ", ".join(f"{f:.1f}" for f in self.freq_hz[:6])
        more = ", ..." if len(self) > 6 else ""
        return f"Modes({self.model}, {len(self)} modes, freq_hz=[{head}{more}])"


@public
class LoadedModes(Modes):
    """The loaded tire's modes beside the free modes they come from.

    Returned by `Ring.modes(..., loaded=True)` and `Plate.modes(...,
    loaded=True)`; built by the package, not by users. As `tiresweep modes
    --loaded` lists them (documentation: Model, §10 The loaded tire): modal
    coupling of the free modes below `keep_hz` (mass normalised, both
    members of each degenerate pair, even and odd about the patch centre)
    with the contact springs, the free modes above it kept as their static
    residual in series with the springs, each loaded eigenvalue refined as a
    zero of `det(H(C, C; λ) + K_c⁻¹)` with the model's own receptances. A
    [Modes][tiresweep.Modes] table whose `freq_hz` and `loss_factor` are
    the loaded tire's, with more columns.

    Attributes
    ----------
    {{attributes.model}}
    circ_order, trans_order : numpy.ndarray
        Orders of the dominant free mode of each loaded mode, the largest
        share of its eigenvector (int64; the ring's `trans_order` is 0).
        Not one to one: a free mode may label no loaded mode or several.
    branch, member : numpy.ndarray
        The ring's branch (`"-"` on the plate) and the member of the pair:
        `"even"` or `"odd"` about the patch centre, `"single"` at order 0.
    free_freq_hz, free_loss_factor : numpy.ndarray
        The free mode, Hz and dimensionless.
    freq_hz, loss_factor : numpy.ndarray
        The loaded mode, Hz and dimensionless.
    det_freq_hz : numpy.ndarray
        The zero of the contact determinant refined from it, Hz (NaN for a
        mode with a node at every cell, which keeps its free pole).
    share : numpy.ndarray
        The dominant free mode's share of the loaded eigenvector, 0 to 1.
    second_circ_order, second_trans_order, second_share : numpy.ndarray
        The free mode of the second-largest share (-1, -1 and NaN for a
        mode alone in its block).
    continuation_circ_order, continuation_trans_order, continuation_share : numpy.ndarray
        The continuation label: the free mode of the same rank by frequency
        within the block of modes the patch couples (the one the loaded mode
        comes from as `k_c` grows from 0), and its share.
    n_kept : int
        Free modes kept in the coupling.
    keep_hz : float
        Their cut-off, Hz.
    """

    columns = (
        "circ_order",
        "trans_order",
        "branch",
        "member",
        "free_freq_hz",
        "free_loss_factor",
        "freq_hz",
        "loss_factor",
        "det_freq_hz",
        "share",
        "second_circ_order",
        "second_trans_order",
        "second_share",
        "continuation_circ_order",
        "continuation_trans_order",
        "continuation_share",
    )

    def __init__(self, model: str, data: Dict[str, Any]):
        self.model = model
        self.circ_order: np.ndarray = np.asarray(data["circ_order"], dtype=np.int64)
        self.trans_order: np.ndarray = np.asarray(data["trans_order"], dtype=np.int64)
        self.branch: np.ndarray = np.asarray(data["branch"], dtype="<U11")
        self.member: np.ndarray = np.asarray(data["member"], dtype="<U6")
        self.free_freq_hz: np.ndarray = np.asarray(data["free_freq_hz"], dtype=np.float64)
        self.free_loss_factor: np.ndarray = np.asarray(data["free_loss_factor"], dtype=np.float64)
        self.freq_hz: np.ndarray = np.asarray(data["freq_hz"], dtype=np.float64)
        self.loss_factor: np.ndarray = np.asarray(data["loss_factor"], dtype=np.float64)
        self.det_freq_hz: np.ndarray = np.asarray(data["det_freq_hz"], dtype=np.float64)
        self.share: np.ndarray = np.asarray(data["share"], dtype=np.float64)
        for c in ("second_circ_order", "second_trans_order", "continuation_circ_order", "continuation_trans_order"):
            setattr(self, c, np.asarray(data[c], dtype=np.int64))
        for c in ("second_share", "continuation_share"):
            setattr(self, c, np.asarray(data[c], dtype=np.float64))
        self.n_kept: int = int(data["n_kept"])
        self.keep_hz: float = float(data["keep_hz"])

    def to_records(self) -> np.ndarray:
        """The table as a numpy structured array, one record per loaded mode.

        Returns
        -------
        numpy.ndarray
            A structured array with the fields of `columns` (orders int64,
            `branch` and `member` strings, the rest float64; frequencies in
            Hz).
        """
        ints = ("circ_order", "trans_order", "second_circ_order", "second_trans_order", "continuation_circ_order", "continuation_trans_order")
        kinds = {**{c: np.int64 for c in ints}, "branch": "<U11", "member": "<U6"}
        out = np.empty(len(self), dtype=[(c, kinds.get(c, np.float64)) for c in self.columns])
        for c in self.columns:
            out[c] = getattr(self, c)
        return out

    def __repr__(self) -> str:
        head = ", ".join(f"{f:.1f}" for f in self.freq_hz[:6])
        more = ", ..." if len(self) > 6 else ""
        return f"LoadedModes({self.model}, {len(self)} modes, {self.n_kept} free kept, freq_hz=[{head}{more}])"


@public
class ContactGreen:
    """The contact Green's functions: receptances between the patch's cells.

    Returned by `Ring.contact_green` and `Plate.contact_green`; built by
    the package, not by users. As `tiresweep contact` writes them
    (documentation: Model, §10 The loaded tire): what a time-domain
    tire/road contact model convolves with the contact pressure.

    Attributes
    ----------
    {{attributes.model}}
    h : numpy.ndarray
        Receptance, m/N, complex128 of shape `[cells, cells, bins]`:
        `h[i, j, k]` the displacement at cell i per unit force at cell j at
        `freq_hz[k]`, time dependence e^{+iωt}.
    freq_hz : numpy.ndarray
        Frequencies, Hz.
    x_m : numpy.ndarray
        The plate's cell centres along the circumference, m (the ring's:
        `angle_deg`, degrees), circumferential index fastest.
    y_m : numpy.ndarray
        The cell centres across the tread, m (0 on the ring).
    area_m2 : float
        One cell's area, m².
    cells_x, cells_y : int
        Cells along the circumference and across the tread.
    """

    def __init__(self, model: str, data: Dict[str, Any]):
        self.model = model
        self.h: np.ndarray = np.asarray(data["h"])
        self.freq_hz: np.ndarray = np.asarray(data["freq_hz"], dtype=np.float64)
        key = "angle_deg" if model == "ring" else "x_m"
        self.x_m: np.ndarray = np.asarray(data[key], dtype=np.float64)
        self.angle_deg: np.ndarray = self.x_m if model == "ring" else np.full(len(self.x_m), np.nan)
        self.y_m: np.ndarray = np.asarray(data["y_m"], dtype=np.float64)
        self.area_m2: float = float(data["area_m2"])
        self.cells_x: int = int(data["cells_x"])
        self.cells_y: int = int(data["cells_y"])

    def __repr__(self) -> str:
        n = self.h.shape[0]
        return f"ContactGreen({self.model}, {n} cells ({self.cells_x} x {self.cells_y}), {len(self.freq_hz)} bins)"


@public
class LineMap:
    """A line map: the mobility along the circumference at every frequency.

    Returned by [Ring.line_map][tiresweep.Ring.line_map] and
    [Plate.line_map][tiresweep.Plate.line_map]; built by the package, not by
    users. It holds the mobility from the drive to every point of a line
    around the tire, at every bin, and its transform over the
    circumferential order, as `tiresweep map line` writes them.

    Attributes
    ----------
    {{attributes.model}}
    y : numpy.ndarray
        Mobility, m/(N s), complex128 of shape `[bins, nx]`: `y[b, j]` at
        `(freq_hz[b], position[j])`.
    k : numpy.ndarray
        Its circumferential transform, m/(N s), complex128 of shape
        `[bins, nx]`: `K_q = (1/nx) Σ_j Y_j e^{−2πi q j/nx}`, q from
        `−nx/2` (fftshifted), `k[b, q]` at `wavenumber[q]`.
    {{attributes.freq_hz}}
    position : numpy.ndarray
        The points of the line, float64 of shape `[nx]`: x in m
        (`x_j = j l_x / nx`) for the plate, θ in rad (`θ_j = 2π j / nx`)
        for the ring.
    wavenumber : numpy.ndarray
        The transform's axis, float64 of shape `[nx]`: k in rad/m for the
        plate, the order n for the ring.
    truncation : str
        The truncation, in words (`"1001 orders (40040 terms)"`).
    x_m : numpy.ndarray
        Plate only: `position`, m (the name of the `.npy` file of
        `tiresweep map line`).
    k_rad_m : numpy.ndarray
        Plate only: `wavenumber`, rad/m.
    theta_rad : numpy.ndarray
        Ring only: `position`, rad.
    order : numpy.ndarray
        Ring only: `wavenumber`, the circumferential order n (float64).
    """

    def __init__(self, model: str, data: Dict[str, Any]):
        self.model = model
        self.y: np.ndarray = data["y"]
        self.k: np.ndarray = data["k"]
        self.freq_hz: np.ndarray = data["freq_hz"]
        self.position: np.ndarray = data["position"]
        self.wavenumber: np.ndarray = data["wavenumber"]
        self.truncation: str = data["truncation"]
        if model == "plate":
            self.x_m, self.k_rad_m = self.position, self.wavenumber
        else:
            self.theta_rad, self.order = self.position, self.wavenumber

    def __repr__(self) -> str:
        return f"LineMap({self.model}, y{self.y.shape}, {self.truncation})"


@public
class SurfaceMap:
    """The plate's mobility over the tread at chosen frequencies.

    Returned by [Plate.surface_map][tiresweep.Plate.surface_map]; built by
    the package, not by users. The operating deflection shapes over the
    whole tread, as `tiresweep map surface` computes them.

    Attributes
    ----------
    y : numpy.ndarray
        Mobility from the drive, m/(N s), complex128 of shape
        `[freqs, ny, nx]`: `y[f, l, j]` at `(freq_hz[f], y_m[l], x_m[j])`.
    freq_hz : numpy.ndarray
        Frequencies, Hz, float64 of shape `[freqs]`, in the order given.
    x_m : numpy.ndarray
        Circumferential positions, m, float64 of shape `[nx]`:
        `x_j = j l_x / nx`.
    y_m : numpy.ndarray
        Transverse positions, m, float64 of shape `[ny]`, edge to edge:
        `y_l = l l_y / (ny − 1)`.
    """

    def __init__(self, data: Dict[str, Any]):
        self.y: np.ndarray = data["y"]
        self.freq_hz: np.ndarray = data["freq_hz"]
        self.x_m: np.ndarray = data["x_m"]
        self.y_m: np.ndarray = data["y_m"]

    def __repr__(self) -> str:
        return f"SurfaceMap(y{self.y.shape})"


@public
class TruncationStudy:
    """Every truncation (M_i, N_j) of a grid, and its error against the exact answer.

    Returned by [Plate.truncation][tiresweep.Plate.truncation]; built by the
    package, not by users. Truncation (M, N) keeps the circumferential
    orders m = 0..M and the transverse orders n = 1..N. Level errors are
    `20 log10 |Y_MN| − 20 log10 |Y_ref|`, in dB, over the bins above 0 Hz;
    the variants `*_residual` add the static residual of the left-out modes
    (documentation: Model, §5 Numerical notes).
    [to_pandas][tiresweep.TruncationStudy.to_pandas] gives the rows of
    `truncation.csv`.

    Attributes
    ----------
    m : numpy.ndarray
        The circumferential truncations M_i, int64 of shape `[I]`, sorted,
        without duplicates.
    n : numpy.ndarray
        The transverse truncations N_j, int64 of shape `[J]`, sorted,
        without duplicates.
    {{attributes.freq_hz}}
    y : numpy.ndarray
        Mobility of every truncation, m/(N s), complex128 of shape
        `[I, J, bins]`.
    statics : numpy.ndarray
        Static sum `Σ R/Λ` of every truncation, m/N, complex128 of shape
        `[I, J]`.
    reference : numpy.ndarray
        The reference, m/(N s), complex128 of shape `[bins]`: exact in m
        (every circumferential order, closed form) with transverse orders
        `1..reference_n_max`.
    reference_n_max : int
        Transverse orders of the reference: doubled from 4 N (N the largest
        of `n`) until its own estimated error is at most `target_db`,
        capped at 2¹⁷.
    reference_statics : complex
        Static sum of the reference, m/N.
    reference_est_rms_db : float
        The reference's own estimated rms level error, dB (a third of its
        change over the last doubling of its transverse orders).
    target_db : float
        The reference's accuracy target, dB: 1 % of the smallest rms error
        (`rms_db`) in the table.
    max_db : numpy.ndarray
        Largest absolute level error over the bins, dB, float64 of shape
        `[I, J]`.
    rms_db : numpy.ndarray
        Rms level error over the bins, dB, float64 of shape `[I, J]`.
    octave_rms_db : numpy.ndarray
        Rms level error per octave band (`fc/√2 <= f < fc √2`), dB, float64
        of shape `[I, J, 8]`; NaN where a band holds no bin.
    octaves_hz : numpy.ndarray
        The octave bands' nominal centre frequencies, Hz, float64 of shape
        `[8]` (as [OCTAVES_HZ][tiresweep.OCTAVES_HZ]).
    max_db_residual : numpy.ndarray
        `max_db` with the static residual added, dB, shape `[I, J]`.
    rms_db_residual : numpy.ndarray
        `rms_db` with the static residual added, dB, shape `[I, J]`.
    """

    def __init__(self, data: Dict[str, Any]):
        for k, v in data.items():
            setattr(self, k, v)

    @fill
    def to_pandas(self):
        """The rows of `truncation.csv` as a `pandas.DataFrame`.

        Returns
        -------
        pandas.DataFrame
            One row per truncation (M, N), M-major: `m_max`, `n_max`,
            `n_pairs` (`(M + 1) N`, the (m, n) pairs kept), `max_db_err` and
            `rms_db_err` (dB), one column `octave_<fc>hz_rms_db` per octave
            band (dB; `fc` in Hz, from `octaves_hz`), and
            `max_db_err_residual`, `rms_db_err_residual` (dB, with the
            static residual).

        Raises
        ------
        {{raises.pandas}}
        """
        pd = _pandas("TruncationStudy.to_pandas")

        rows = []
        for i, m in enumerate(self.m):
            for j, n in enumerate(self.n):
                row = {
                    "m_max": int(m),
                    "n_max": int(n),
                    "n_pairs": int((m + 1) * n),
                    "max_db_err": self.max_db[i, j],
                    "rms_db_err": self.rms_db[i, j],
                }
                for o, fc in enumerate(self.octaves_hz):
                    row[f"octave_{fc:g}hz_rms_db"] = self.octave_rms_db[i, j, o]
                row["max_db_err_residual"] = self.max_db_residual[i, j]
                row["rms_db_err_residual"] = self.rms_db_residual[i, j]
                rows.append(row)
        return pd.DataFrame(rows)

    def __repr__(self) -> str:
        return (
            f"TruncationStudy(m={[int(v) for v in self.m]}, n={[int(v) for v in self.n]}, "
            f"bins={len(self.freq_hz)}, "
            f"reference n = 1..{self.reference_n_max})"
        )


@public
class FitResult:
    """The result of a model update: fitted values, uncertainties, residuals.

    Returned by `Ring.fit` and `Plate.fit` (the `fit` method of
    [Ring][tiresweep.Ring] and [Plate][tiresweep.Plate]: model updating, as
    `tiresweep fit` does it; documentation: Model, §8 Model updating), one
    model's; built by the package, not by users. The per-parameter
    attributes are dicts by parameter-file key of each free parameter, in
    the fit's order (`free`).

    Attributes
    ----------
    model : Ring or Plate
        The fitted model, a new [Ring][tiresweep.Ring] or
        [Plate][tiresweep.Plate]: the fitted values, and the rest of the
        parameter set as the model that was fitted.
    free : list of str
        The free parameters' keys, in the fit's order.
    params : dict of str to float
        Fitted values, in each parameter's unit (`units`).
    start : dict of str to float
        Start values (those of the model that was fitted), in each
        parameter's unit.
    se : dict of str to float
        Standard errors, in each parameter's unit.
    rel_se : dict of str to float
        Relative standard errors, dimensionless (the standard error on the
        fit's log scale for a parameter fitted on a log scale, `se / |η|`
        for a loss factor, fitted on a linear scale).
    ci95 : dict of str to tuple of float
        95 % Wald intervals `(lower, upper)`, in each parameter's unit,
        clipped to the bounds.
    bounds : dict of str to tuple of float
        The bounds `(lower, upper)` of the fit (the parameter file's
        `[fit.bounds]`), in each parameter's unit.
    units : dict of str to str
        Each parameter's unit, as text (`"Pa"`, `"N m"`, `"kg/m^2"`; `"1"`
        for a loss factor).
    verdict : dict of str to str
        `"identified"`, `"poorly determined"` or `"not identified"`, by the
        rule stated in `rule`.
    reason : dict of str to str
        Why, in words.
    identified : dict of str to bool
        True where the verdict is `"identified"`.
    flags : dict of str to list of str
        A value on a bound, a correlation beyond ±0.99.
    rule : str
        The identifiability rule applied, in words.
    profiled : bool
        True where profile-likelihood intervals were computed (the verdicts
        then read them; else the Wald intervals).
    profile_ci95 : dict of str to tuple of float or None
        The 95 % profile-likelihood interval `(lower, upper)`, in each
        parameter's unit; `None` where not profiled.
    profile_limits : dict of str to tuple of str or None
        What sets each end of the profile interval, `"data"` or `"bound"`;
        `None` where not profiled.
    profile_points : dict of str to numpy.ndarray or None
        An `(n, 2)` array of the profile: value (parameter's unit) and cost
        rise (dimensionless), by increasing value; `None` where not
        profiled.
    profile_threshold : dict of str to float or None
        The cost rise at the profile interval's ends, dimensionless; `None`
        where not profiled.
    warnings : list of str
        Everything a reader must know, as `fit.txt` lists it.
    combinations : list of tuple
        `(text, value, rel_se)` of the combinations of parameters the data
        pin down (`value` may be `None`; `rel_se` dimensionless).
    modes : dict of str to numpy.ndarray
        Per measured mode: `circ_order`, `trans_order`, `measured_freq_hz`
        (Hz), `measured_loss_factor`, `start_freq_hz` (Hz),
        `start_loss_factor`, `freq_hz` and `loss_factor` (fitted; Hz and
        dimensionless), and the residuals `df_hz` (Hz), `df_pct` (percent)
        and `deta_pts` (percentage points).
    mode_errors : tuple of float
        `(rms_df_pct, max_df_pct, rms_deta_pts, max_deta_pts)`: rms and
        largest frequency error (percent) and loss-factor error (percentage
        points) over the modes.
    frf : dict of str to numpy.ndarray or None
        `None` without a measured FRF; else the arrays `freq_hz` (Hz),
        `measured`, `start`, `fitted` (mobilities, m/(N s), complex128),
        `weights`, `level_error_db` (dB) and `phase_error_deg` (degrees).
    cost : float
        Sum of squared scaled residuals at the fit, dimensionless.
    start_cost : float
        Sum of squared scaled residuals at the start, dimensionless.
    residuals : int
        Number of residuals.
    dof : int
        Degrees of freedom: residuals minus free parameters.
    noise_factor : float
        The noise scale factor (1: the residual scales as they are),
        estimated or known.
    noise_estimated : bool
        True where the noise factor was estimated from the residuals (not
        `noise=True`).
    t95 : float
        The two-sided 95 % quantile used for the intervals.
    runs : int
        Number of Levenberg-Marquardt runs.
    seconds : float
        Wall time of the fit, s (profiles included).
    corr : numpy.ndarray
        Correlation matrix of the free parameters (fit scales), float64 of
        shape `(len(free), len(free))`.
    """

    def __init__(self, model: "_Model", data: Dict[str, Any]):
        config = data.pop("config")
        for k, v in data.items():
            setattr(self, k, v)
        fitted = object.__new__(type(model))
        fitted._config = config
        self.model = fitted

    def __repr__(self) -> str:
        vals = ", ".join(f"{k}={v:.6g}" for k, v in self.params.items())
        return f"FitResult({type(self.model).__name__}, cost={self.cost:.5g}, {vals})"
