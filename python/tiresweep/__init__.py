"""Radial mobility of a car tire, m/(N s), from a ring model and a plate model.

Two analytical models of the tire, both reduced to one modal sum
(documentation: Model, §1 Conventions and the common modal form):

```text
Y(ω) = iω Σ_r R_r / (Λ_r − ω²)        [m/(N s)],  time dependence e^{+iωt}
```

with complex poles `Λ_r = ω_r² (1 + iη_r)` in rad²/s² and complex residues
`R_r` in 1/kg:

* [Ring][tiresweep.Ring], a 2D ring on an elastic foundation (valid up to
  about 400 Hz);
* [Plate][tiresweep.Plate], a 3D orthotropic plate under tension on a
  Winkler foundation (valid over the whole band).

Every number comes from the Rust library (the same code as the `tiresweep`
command line): this package converts arguments and results. Arrays go in
and out as numpy arrays: float64 for frequencies (Hz) and angular
frequencies (rad/s), complex128 for mobilities (m/(N s)), poles (rad²/s²)
and residues (1/kg). Long calls release the GIL and can be interrupted with
Ctrl-C.

Notes
-----
Errors are the same throughout the package:

* bad parameters and inputs raise `ValueError` with the library's message,
  which names the parameter (``parameter `plate.rho_h_kg_m2` = -1: must be
  a finite number > 0``);
* problems too large for this machine's memory raise `MemoryError`;
* a missing or failing GPU raises [GpuError][tiresweep.GpuError] (a
  `RuntimeError`);
* arrays of the wrong kind (strings, objects) raise `TypeError`.

Examples
--------
>>> import tiresweep
>>> tiresweep.Plate().mobility([100, 500, 1000])  # complex128, m/(N s)
array([0.00080975+0.0060431j , 0.00497536+0.00097981j,
       0.01018712-0.00134224j])
"""

from __future__ import annotations

import inspect
import math
import os
from collections.abc import Mapping as _MappingABC
from typing import Any, Dict, Iterable, List, Literal, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _tiresweep as _native
from ._tiresweep import __version__

GpuError = _native.GpuError
"""The GPU backend is missing or failed (a ``RuntimeError``): no adapter,
no ``SHADER_F64`` for ``precision="f64"``, device or pipeline errors."""

__all__ = [
    "Ring",
    "Plate",
    "Modes",
    "LoadedModes",
    "ContactGreen",
    "LineMap",
    "SurfaceMap",
    "TruncationStudy",
    "FitResult",
    "modal_sum",
    "modal_mobility",
    "ema_to_modal",
    "modal_to_ema",
    "identify",
    "mobility_batch",
    "read_modal_table",
    "read_measured_frf",
    "MeasuredFrf",
    "default_toml",
    "backend_info",
    "gpu_available",
    "GpuError",
    "OCTAVES_HZ",
    "__version__",
]

OCTAVES_HZ: Tuple[float, ...] = tuple(_native.OCTAVES_HZ)
"""Nominal octave-band centre frequencies of the truncation study, Hz
(``TruncationStudy.octave_rms_db`` has one column per band)."""

Params = Union[None, Mapping[str, Any], str, "os.PathLike[str]"]
Backend = Literal["auto", "cpu", "gpu"]
Precision = Literal["f32", "f64"]


# ---------------------------------------------------------------------------
# Array arguments


def _real_array(x: Any, name: str) -> np.ndarray:
    """``x`` as a C-contiguous float64 array; ``TypeError`` unless real."""
    a = np.asarray(x)
    if a.dtype.kind not in "iuf":
        raise TypeError(
            f"{name} must be real numbers (converted to float64), not an array of dtype {a.dtype}"
        )
    return np.asarray(a, dtype=np.float64, order="C")


def _complex_array(x: Any, name: str) -> np.ndarray:
    """``x`` as a 1-D C-contiguous complex128 array."""
    a = np.asarray(x)
    if a.dtype.kind not in "iufc":
        raise TypeError(
            f"{name} must be numbers (converted to complex128), not an array of dtype {a.dtype}"
        )
    if a.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, not of shape {a.shape}")
    return np.ascontiguousarray(a, dtype=np.complex128)


def _order(v: Any) -> Any:
    """``math.inf`` and ``"inf"`` (any case, or ``"infinity"``) pass
    through as the library spells them; numpy integers become int."""
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, str) and v.strip().lower() in ("inf", "+inf", "infinity"):
        return "inf"
    return v


def _opt_number(v: Any, name: str) -> Optional[float]:
    """``None``, or ``v`` as a float; ``TypeError`` naming ``name`` unless a
    real number."""
    if v is None:
        return None
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a number (Hz), not {v!r}")
    return float(v)


def _whole_numbers(values: Iterable[Any], name: str) -> List[int]:
    """``values`` as ints ``>= 0``; ``ValueError`` naming ``name`` otherwise
    (``TypeError`` for what is not a number)."""
    out = []
    for v in values:
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise TypeError(f"parameter `{name}` holds {v!r}: must be whole numbers >= 0")
        if not float(v).is_integer() or v < 0:
            raise ValueError(f"parameter `{name}` holds {v!r}: must be whole numbers >= 0")
        out.append(int(v))
    return out


def _opts(**kw: Any) -> Dict[str, Any]:
    return {k: _order(v) for k, v in kw.items() if v is not None}


# ---------------------------------------------------------------------------
# Results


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
        ImportError
            pandas is not installed (`pip install pandas`); only this method
            needs it.
        """
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Modes.to_pandas needs pandas (pip install pandas)") from e
        return pd.DataFrame({c: getattr(self, c) for c in self.columns})

    def __repr__(self) -> str:
        head = ", ".join(f"{f:.1f}" for f in self.freq_hz[:6])
        more = ", ..." if len(self) > 6 else ""
        return f"Modes({self.model}, {len(self)} modes, freq_hz=[{head}{more}])"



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
    model : str
        `"ring"` or `"plate"`.
    circ_order, trans_order : numpy.ndarray
        Orders of the free mode each loaded mode comes from (int64; the
        ring's `trans_order` is 0). Within a block of modes the patch
        couples, loaded and free modes are paired by rank in frequency.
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
        The paired free mode's share of the loaded eigenvector, 0 to 1.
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
        kinds = {"circ_order": np.int64, "trans_order": np.int64, "branch": "<U11", "member": "<U6"}
        out = np.empty(len(self), dtype=[(c, kinds.get(c, np.float64)) for c in self.columns])
        for c in self.columns:
            out[c] = getattr(self, c)
        return out

    def __repr__(self) -> str:
        head = ", ".join(f"{f:.1f}" for f in self.freq_hz[:6])
        more = ", ..." if len(self) > 6 else ""
        return f"LoadedModes({self.model}, {len(self)} modes, {self.n_kept} free kept, freq_hz=[{head}{more}])"


class ContactGreen:
    """The contact Green's functions: receptances between the patch's cells.

    Returned by `Ring.contact_green` and `Plate.contact_green`; built by
    the package, not by users. As `tiresweep contact` writes them
    (documentation: Model, §10 The loaded tire): what a time-domain
    tire/road contact model convolves with the contact pressure.

    Attributes
    ----------
    model : str
        `"ring"` or `"plate"`.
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


class LineMap:
    """A line map: the mobility along the circumference at every frequency.

    Returned by [Ring.line_map][tiresweep.Ring.line_map] and
    [Plate.line_map][tiresweep.Plate.line_map]; built by the package, not by
    users. It holds the mobility from the drive to every point of a line
    around the tire, at every bin, and its transform over the
    circumferential order, as `tiresweep map line` writes them.

    Attributes
    ----------
    model : str
        `"ring"` or `"plate"`.
    y : numpy.ndarray
        Mobility, m/(N s), complex128 of shape `[bins, nx]`: `y[b, j]` at
        `(freq_hz[b], position[j])`.
    k : numpy.ndarray
        Its circumferential transform, m/(N s), complex128 of shape
        `[bins, nx]`: `K_q = (1/nx) Σ_j Y_j e^{−2πi q j/nx}`, q from
        `−nx/2` (fftshifted), `k[b, q]` at `wavenumber[q]`.
    freq_hz : numpy.ndarray
        Frequencies, Hz, float64 of shape `[bins]`.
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
    freq_hz : numpy.ndarray
        Frequencies, Hz, float64 of shape `[bins]`.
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
        ImportError
            pandas is not installed (`pip install pandas`); only this method
            needs it.
        """
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("TruncationStudy.to_pandas needs pandas (pip install pandas)") from e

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


# ---------------------------------------------------------------------------
# Models


class _Model:
    _kind = ""

    def __init__(self, params: Params = None):
        if params is None:
            self._config = _native._Config.reference()
        elif isinstance(params, _MappingABC):
            self._config = _native._Config.from_params(self._kind, dict(params))
        elif isinstance(params, (str, os.PathLike)):
            self._config = _native._Config.from_file(os.fspath(params))
        else:
            raise TypeError(
                f"params must be None, a dict of {self._kind} parameters or the path of a "
                f"parameter file, not {type(params).__name__}"
            )

    @property
    def params(self) -> Dict[str, Any]:
        """This model's parameters: the `[ring]` or `[plate]` table, as a dict.

        A new dict at each access (changing it does not change the model):
        parameter-file key to value, in SI units, the unit in the key's name
        (`p0_pa` in Pa, `rho_h_kg_m2` in kg/m², `d_nm` in N m, loss factors
        `eta_*` dimensionless; [default_toml][tiresweep.default_toml] gives
        every key with its unit).
        """
        return self._config.params(self._kind)

    @property
    def source(self) -> str:
        """Where the parameters came from, in words.

        `"built-in reference tire"`, `"Python dict over the built-in
        reference tire"`, the path of the parameter file, or for the model
        of a [FitResult][tiresweep.FitResult] `"fitted by tiresweep fit
        from ..."`.
        """
        return self._config.source

    def to_toml(self) -> str:
        """The whole parameter set as the text of a parameter file (TOML).

        Every table of the set, not only this model's (the other model's
        parameters, `[sweep]`, `[truncation]`, `[points]`, ...), each value
        in shortest round-trip form: written to a file, it reads back as
        exactly this set (`Ring(path)`). Pickling and copying go through
        this text.

        Returns
        -------
        str
            The parameter file, SI units (the units of the keys as in
            [default_toml][tiresweep.default_toml]).
        """
        return self._config.to_toml()

    def __repr__(self) -> str:
        # The parameters that differ from the reference tire's, then where
        # the set came from.
        reference = _native._Config.reference().params(self._kind)
        changed = ", ".join(
            f"{k}={v!r}" for k, v in self.params.items() if reference.get(k) != v
        )
        return f"{type(self).__name__}({changed + '; ' if changed else ''}{self.source})"

    # Pickling and copying go through the parameter file's text, exact for
    # every f64 (shortest round-trip digits): a model crosses to Dask,
    # joblib or a process pool as itself.
    def __getstate__(self) -> Dict[str, str]:
        return {"toml": self.to_toml(), "source": self.source}

    def __setstate__(self, state: Dict[str, str]) -> None:
        self._config = _native._Config.from_toml(state["toml"], state["source"])

    def __eq__(self, other: object) -> bool:
        """Equal when of one kind with the same whole parameter set."""
        return type(self) is type(other) and self.to_toml() == other.to_toml()  # type: ignore[attr-defined]

    def __hash__(self) -> int:
        return hash((type(self).__name__, self.to_toml()))

    def fit(
        self,
        measured_modes: _ModesArg = None,
        measured_frf: _FrfArg = None,
        free: Union[None, str, Iterable[str]] = None,
        fmin_hz: Optional[float] = None,
        fmax_hz: Optional[float] = None,
        starts: Optional[int] = None,
        noise: bool = False,
        profile: Optional[bool] = None,
    ) -> "FitResult":
        """Fit this model's parameters to measured modes, a measured FRF or both.

        Model updating as `tiresweep fit --model ring|plate` does it,
        starting from this model's values, within the bounds of the
        parameter file's `[fit.bounds]` (documentation: Model, §8 Model
        updating).

        Parameters
        ----------
        measured_modes : path, pandas.DataFrame, Modes or mapping, optional
            A modal table: the path of a CSV file, or its columns as a
            `pandas.DataFrame`, a [Modes][tiresweep.Modes] (from
            [read_modal_table][tiresweep.read_modal_table]) or a mapping of
            column name to array. Columns: `circ_order`, optional
            `trans_order`, `freq_hz` (Hz) and one damping column,
            `loss_factor`, `loss_factor_pct`, `damping_ratio` or
            `damping_ratio_pct` (dimensionless or percent); any other
            column is refused by name (but `branch`, a
            [Modes][tiresweep.Modes] column), since a misspelt one would
            change the fit. Orders may be floats with whole values. For the
            ring a row is the flexural mode of order n, and a ring's own
            [Modes][tiresweep.Modes] give their flexural rows. Arrays are
            read by the same reader as the file, so a frame fits exactly
            like the CSV it came from; an error's line 2 is the first row.
        measured_frf : path, MeasuredFrf, tuple or mapping, optional
            A measured FRF: a path as `--measured-frf` takes it (CSV or
            UFF 58, with a UFF selection `FILE#K` or
            `FILE@resp:dir,ref:dir`), a [MeasuredFrf][tiresweep.MeasuredFrf]
            (from [read_measured_frf][tiresweep.read_measured_frf]), a tuple
            `(freq_hz, mobility)` or a mapping with `freq_hz`, `mobility`
            and optionally `coherence`. Frequencies in Hz, mobility in
            m/(N s), time dependence e^{+iωt}.
        free : str or iterable of str, optional
            The free parameters by their parameter-file keys (a list, or
            one comma-separated string). Default: the command line's set
            for the model and the target.
        fmin_hz, fmax_hz : float, optional
            The FRF band fitted, Hz (default: the bins above 0 Hz). Only
            with `measured_frf`.
        starts : int, optional
            Levenberg-Marquardt runs from spread starts (default 24 for a
            modal table, more with an FRF, as on the command line).
        noise : bool, default False
            The residual scales (1 % in frequency, 1 point in loss factor,
            0.05 per FRF bin) are the measurement's known noise, so standard
            errors use them as they are instead of the residuals' spread.
        profile : bool, optional
            Profile-likelihood 95 % intervals for every free parameter.
            Default: on for a modal table alone (milliseconds), off with an
            FRF.

        Returns
        -------
        FitResult
            Fitted values, standard errors, intervals, verdicts, per-mode
            residuals and the fitted model (`result.model`); see
            [FitResult][tiresweep.FitResult].

        Raises
        ------
        FileNotFoundError
            A file that does not exist.
        ValueError
            A bad target, key or bound, with the library's message naming
            it.
        TypeError
            A `measured_modes` or `measured_frf` of another type, or
            columns that are not numbers.

        Notes
        -----
        The GIL is released while the fit runs.
        """
        fmin_hz = _opt_number(fmin_hz, "fmin_hz")
        fmax_hz = _opt_number(fmax_hz, "fmax_hz")
        if starts is not None:
            starts = _whole_numbers([starts], "starts")[0]
        for name, flag in (("noise", noise), ("profile", profile)):
            if flag is not None and not isinstance(flag, (bool, np.bool_)):
                raise TypeError(f"{name} must be True or False, not {flag!r}")
        free_keys: Optional[List[str]]
        if isinstance(free, str):
            free_keys = [k for k in free.split(",")]
        elif free is None:
            free_keys = None
        else:
            free_keys = [str(k) for k in free]
        data = self._config.fit(
            self._kind,
            _modes_target(measured_modes),
            _frf_target(measured_frf),
            free_keys,
            fmin_hz,
            fmax_hz,
            starts,
            bool(noise),
            None if profile is None else bool(profile),
            None,
        )
        return FitResult(self, data)

    def contact_green(self, freq_hz: Any, **options: Any) -> "ContactGreen":
        """The contact Green's functions: receptances between the contact patch's cells.

        The free tire's radial receptance `H = Y / (iω)` (m/N) between every
        pair of cells of the patch of the parameter file's `[contact]` table
        (documentation: Model, §10 The loaded tire), at every frequency, as
        `tiresweep contact` writes it: the input of a time-domain
        tire/road contact model. On the plate `H` depends on the
        circumferential separation only, so the distinct separations are
        summed once per pair of transverse positions.

        Parameters
        ----------
        freq_hz : array_like
            Frequencies, Hz, 1-D (a scalar is one bin), each finite and
            `>= 0` (0 gives the static flexibility).
        **options
            The model's truncation options, as `mobility` takes them
            (`n_max`, `pressure` on the ring; `m_max`, `n_max` on the plate;
            `speed_km_h`, `hoop_fraction`: the ground-frame receptances of
            the rolling tire).

        Returns
        -------
        ContactGreen
            `h` (complex128, `[cells, cells, bins]`), `freq_hz`, the cell
            centres and their area.

        Raises
        ------
        ValueError
            A bad option or `[contact]` value, the message naming it, or
            `freq_hz` of more than one dimension.
        MemoryError
            More cells × cells × bins than this machine's memory budget.

        Examples
        --------
        >>> g = tiresweep.Plate().contact_green([100.0, 500.0], m_max="inf")
        >>> g.h.shape
        (80, 80, 2)
        """
        f = _real_array(freq_hz, "freq_hz")
        if f.ndim > 1:
            raise ValueError(f"freq_hz must be one-dimensional (the bins of h's last axis), not of shape {f.shape}")
        f = f.reshape(-1)
        return ContactGreen(self._kind, self._config.contact_green(self._kind, f, _opts(**options)))

    def _mobility(self, freq_hz: Any, opts: Dict[str, Any], backend: str, precision: str) -> np.ndarray:
        f = _real_array(freq_hz, "freq_hz")
        y = self._config.mobility(self._kind, f.reshape(-1), opts, backend, precision)
        return y.reshape(f.shape)


class Ring(_Model):
    """The 2D ring on an elastic foundation.

    The belt is a thin circular ring, the sidewalls a foundation of radial
    and tangential springs, and the inflation pressure acts on the ring
    (documentation: Model, §3 Ring on an elastic foundation). The model has
    no coordinate across the tread, so it holds while the tread moves as one
    across its width, up to about 400 Hz. Each circumferential order n has
    two branches, two terms of the modal sum.

    Each option of the methods (`n_max`, `pressure`, `drive_deg`,
    `resp_deg`) defaults to the parameter file's value, else the reference
    tire's: n = 0..100, the prestress form of the pressure, the force at
    270 degrees and the response at the force.

    Parameters
    ----------
    params : None, mapping or path, optional
        `None` (the default): the reference tire (documentation: Model, §4
        Reference tire). A dict (any mapping) of ring parameters replacing
        the reference's, `{"p0_pa": 2.2e5}`: keys as in the `[ring]` table
        of [default_toml][tiresweep.default_toml], values in the units the
        keys name (m, kg/m², N m, N/m, Pa, N/m³; loss factors
        dimensionless). Or the path (str or os.PathLike) of a parameter file
        (TOML), whose `[truncation]` and `[points]` tables also give the
        defaults of the ring's options.

    Attributes
    ----------
    params : dict of str to float
        The ring's parameters, the `[ring]` table, a new dict at each access.
    source : str
        Where the parameters came from, in words.

    Raises
    ------
    ValueError
        An unknown key or a bad value, the message naming the parameter
        (``parameter `ring.p0_pa` = -1: must be a finite number >= 0``); a
        malformed parameter file, naming its line and key; an unstable ring.
    FileNotFoundError
        A parameter file that does not exist.
    TypeError
        `params` of any other type.

    Notes
    -----
    Besides the methods below, a ring has those common to both models:
    `fit(...)`, model updating against measured modes or a measured FRF,
    which returns a [FitResult][tiresweep.FitResult] (see
    `help(tiresweep.Ring.fit)`), and `to_toml()`, the whole parameter set as
    the text of a parameter file.

    Two models are equal when of one kind with the same whole parameter set
    (`to_toml()`), and hash alike. Pickling and copying go through the
    parameter file's text, exact for every value, so a model crosses to
    Dask, joblib or a process pool as itself.

    Examples
    --------
    >>> ring = tiresweep.Ring({"p0_pa": 2.2e5})  # 2.2 bar
    >>> ring
    Ring(p0_pa=220000.0; Python dict over the built-in reference tire)
    >>> ring.mobility([100.0, 200.0], n_max=50)  # m/(N s)
    array([0.00039408+0.00351528j, 0.00546431-0.00249368j])
    """

    _kind = "ring"

    def modes(
        self,
        fmax_hz: Optional[float] = None,
        *,
        n_max: Union[int, float, str, None] = None,
        pressure: Optional[str] = None,
        loaded: Optional[bool] = None,
    ) -> Modes:
        """Natural frequencies and loss factors of the ring's modes.

        As `tiresweep modes` lists them: both branches of every circumferential order n = 0..`n_max` with a
        natural frequency up to `fmax_hz`, sorted by frequency.

        Parameters
        ----------
        fmax_hz : float, optional
            Highest natural frequency listed, Hz, `>= 0` (default: the parameter
            file's `sweep.fmax_hz`, 2000 Hz for the reference).
        n_max : int, float or str, optional
            Highest circumferential order: n = 0..n_max (default: the parameter
            file's, 100 for the reference). `math.inf` or `"inf"`: every n, until
            the flexural branch has passed `fmax_hz`.
        pressure : {"prestress", "follower"}, optional
            The form of the inflation pressure: `"prestress"` (the source's, the
            reference's) or `"follower"`.
        loaded : bool, optional
            The loaded tire's modes (default: the parameter file's `[contact]
            loaded`): a [LoadedModes][tiresweep.LoadedModes] table (a `Modes`
            with more columns), the modes of the tire held on the patch
            beside the free ones.

        Returns
        -------
        Modes
            One row per mode: `circ_order` n, `trans_order` 0, `branch`
            (`"flexural"`, `"extensional"`, `"rotation"` or `"breathing"`),
            `freq_hz` (Hz) and `loss_factor` (dimensionless).

        Raises
        ------
        ValueError
            A bad option or a negative `fmax_hz`, the message naming it.

        Examples
        --------
        >>> tiresweep.Ring().modes(200)
        Modes(ring, 4 modes, freq_hz=[127.2, 142.3, 162.9, 188.2])
        """
        d = self._config.modes("ring", fmax_hz, _opts(n_max=n_max, pressure=pressure, loaded=loaded))
        return LoadedModes("ring", d) if "member" in d else Modes("ring", d)

    def mobility(
        self,
        freq_hz: Any,
        *,
        n_max: Union[int, float, str, None] = None,
        pressure: Optional[str] = None,
        drive_deg: Optional[float] = None,
        resp_deg: Optional[float] = None,
        backend: str = "auto",
        precision: str = "f32",
        speed_km_h: Optional[float] = None,
        hoop_fraction: Optional[float] = None,
        loaded: Optional[bool] = None,
    ) -> np.ndarray:
        """Radial mobility `Y = v/F` of the ring, m/(N s), at frequencies in Hz.

        The point mobility (response at the force) or, with `resp_deg`, the
        transfer mobility between two angles, from the modal sum over n =
        0..`n_max` or, with `n_max=inf`, from its closed form.

        Parameters
        ----------
        freq_hz : array_like
            Frequencies, Hz, any shape, each finite and `>= 0` (converted to
            float64).
        n_max : int, float or str, optional
            Highest circumferential order: n = 0..n_max, two branches each
            (default: the parameter file's, 100 for the reference).
            `math.inf` or `"inf"`: every n, summed in closed form, on the CPU in
            f64 (documentation: Model, §6 Exact sums over the circumferential
            order).
        pressure : {"prestress", "follower"}, optional
            The form of the inflation pressure: `"prestress"` (the source's, the
            reference's) or `"follower"` (the pressure follows the deforming
            surface; documentation: Model, §3 Ring on an elastic foundation).
        drive_deg : float, optional
            Angle of the force θ*, degrees (default: the parameter file's, 270).
        resp_deg : float, optional
            Angle of the response θ, degrees (default: the drive's).
        backend : {"auto", "cpu", "gpu"}, default "auto"
            Where the modal sums run: `"auto"`, a hardware GPU adapter when there
            is one, else the CPU; `"cpu"`, the f64 reference; `"gpu"`, any
            adapter, software ones included ([GpuError][tiresweep.GpuError]
            without one).
        precision : {"f32", "f64"}, default "f32"
            The GPU's arithmetic: `"f32"` (compensated) or `"f64"` (needs the
            adapter's `SHADER_F64`). The CPU always runs f64.
        speed_km_h : float, optional
            Road speed, km/h (default: the parameter file's `[rolling]`, 0): the
            rolling tire seen from the ground, the force and the sensor fixed in
            space while it turns (angles and x are ground coordinates);
            negative turns it the other way. At speed the sum runs over the
            signed orders on the CPU in f64, each order's loss signed by its
            rotating-frame frequency; `backend="gpu"` is refused
            (documentation: Model, §9 The rolling tire).
        hoop_fraction : float, optional
            With a speed: the share χ of the centrifugal load the hoop tension
            carries, 0 to 1 (default 1, the classical rotating ring).
        loaded : bool, optional
            The tire stands on the road (default: the parameter file's
            `[contact] loaded`, False): the belt held over the contact patch of
            `[contact]` by springs `k_c ΔA (1 + iη_c)`, coupled through the free
            tire's receptances at this truncation (documentation: Model, §10
            The loaded tire). The default drive then moves 150° round from the
            patch centre; a drive or response inside the patch is refused. On
            the CPU in f64; at speed the ground-frame receptances are coupled.

        Returns
        -------
        numpy.ndarray
            The mobility, m/(N s), complex128 of `freq_hz`'s shape, time
            dependence e^{+iωt}.

        Raises
        ------
        ValueError
            A bad option or frequency, the message naming it; `backend="gpu"`
            with `n_max=inf` (the closed form runs on the CPU only); a result
            that is not finite, naming the bin.
        GpuError
            `backend="gpu"` without an adapter, `precision="f64"` on an adapter
            without `SHADER_F64`, or a device or pipeline error.
        MemoryError
            A problem too large for this machine's memory.
        TypeError
            `freq_hz` that is not real numbers.

        Notes
        -----
        The GIL is released while the sum runs, and Ctrl-C stops it.

        Examples
        --------
        >>> ring = tiresweep.Ring({"p0_pa": 2.2e5})
        >>> ring.mobility([100.0, 200.0], n_max=50)  # m/(N s)
        array([0.00039408+0.00351528j, 0.00546431-0.00249368j])
        >>> ring.mobility([100.0, 200.0], n_max="inf")  # every n, closed form
        array([0.00039503+0.00351856j, 0.00546621-0.00248713j])
        """
        opts = _opts(
            n_max=n_max,
            pressure=pressure,
            drive_deg=drive_deg,
            resp_deg=resp_deg,
            speed_km_h=speed_km_h,
            hoop_fraction=hoop_fraction,
            loaded=loaded,
        )
        return self._mobility(freq_hz, opts, backend, precision)

    def modal_set(
        self,
        *,
        n_max: Union[int, str, None] = None,
        pressure: Optional[str] = None,
        drive_deg: Optional[float] = None,
        resp_deg: Optional[float] = None,
    ) -> Tuple[np.ndarray, np.ndarray]:
        """The ring's modal set: the poles and residues of a finite truncation.

        Two terms per circumferential order n = 0..`n_max`, n-major, the
        lower branch first (terms `2n` and `2n + 1`), so that
        `modal_mobility(poles, residues, 2πf)` (see
        [modal_mobility][tiresweep.modal_mobility]) is `mobility(f)` (see
        [Ring.mobility][tiresweep.Ring.mobility]) with the same options
        (documentation: Model, §1 Conventions and the common modal form).

        Parameters
        ----------
        n_max : int, optional
            Highest circumferential order: n = 0..n_max (default: the parameter
            file's, 100 for the reference). A whole number: `inf` is refused.
        pressure : {"prestress", "follower"}, optional
            The form of the inflation pressure: `"prestress"` (the source's, the
            reference's) or `"follower"`.
        drive_deg : float, optional
            Angle of the force θ*, degrees (default: the parameter file's, 270).
        resp_deg : float, optional
            Angle of the response θ, degrees (default: the drive's).

        Returns
        -------
        poles : numpy.ndarray
            `Λ_r = ω_r² (1 + iη_r)`, rad²/s², complex128 of length
            `2 (n_max + 1)`.
        residues : numpy.ndarray
            `R_r`, 1/kg, complex128 of the same length.

        Raises
        ------
        ValueError
            A bad option, the message naming it; `n_max=inf` (a modal set is a
            finite truncation).
        MemoryError
            A set too large for this machine's memory.

        Examples
        --------
        >>> poles, residues = tiresweep.Ring().modal_set(n_max=3)
        >>> poles.shape, residues.dtype
        ((8,), dtype('complex128'))
        """
        opts = _opts(n_max=n_max, pressure=pressure, drive_deg=drive_deg, resp_deg=resp_deg)
        return self._config.modal_set("ring", opts)

    def line_map(
        self,
        freq_hz: Any,
        *,
        nx: int = 1024,
        n_max: Union[int, float, str, None] = None,
        pressure: Optional[str] = None,
        drive_deg: Optional[float] = None,
        backend: str = "auto",
        precision: str = "f32",
    ) -> LineMap:
        """The ring's mobility around the circumference, and its transform over n.

        For every frequency, the transfer mobility from the force at
        `drive_deg` to the responses at `θ_j = 2π j / nx`, j = 0..nx − 1, and its
        transform over the circumferential order, as
        `tiresweep map line --model ring` computes them.

        Parameters
        ----------
        freq_hz : array_like
            Frequencies, Hz, one-dimensional, each finite and `>= 0`.
        nx : int, default 1024
            Number of points around the circumference, `>= 1`.
        n_max : int, float or str, optional
            Highest circumferential order: n = 0..n_max, two branches each
            (default: the parameter file's, 100 for the reference).
            `math.inf` or `"inf"`: every n, summed in closed form, on the CPU in
            f64 (documentation: Model, §6 Exact sums over the circumferential
            order).
        pressure : {"prestress", "follower"}, optional
            The form of the inflation pressure: `"prestress"` (the source's, the
            reference's) or `"follower"` (the pressure follows the deforming
            surface; documentation: Model, §3 Ring on an elastic foundation).
        drive_deg : float, optional
            Angle of the force θ*, degrees (default: the parameter file's, 270).
        backend : {"auto", "cpu", "gpu"}, default "auto"
            Where the modal sums run: `"auto"`, a hardware GPU adapter when there
            is one, else the CPU; `"cpu"`, the f64 reference; `"gpu"`, any
            adapter, software ones included ([GpuError][tiresweep.GpuError]
            without one).
        precision : {"f32", "f64"}, default "f32"
            The GPU's arithmetic: `"f32"` (compensated) or `"f64"` (needs the
            adapter's `SHADER_F64`). The CPU always runs f64.

        Returns
        -------
        LineMap
            `y` and `k`, `[bins, nx]`, m/(N s); `position` θ_j in rad
            (`theta_rad`), `wavenumber` the order n (`order`); see
            [LineMap][tiresweep.LineMap].

        Raises
        ------
        ValueError
            A bad option, frequency or `nx`, the message naming it;
            `backend="gpu"` with `n_max=inf`; a line that is not finite, naming
            the bin; on the GPU, `precision="f64"` on an adapter that has
            `SHADER_F64` (the grouped sums of a map run in f32 only there).
        GpuError
            `backend="gpu"` without an adapter, `precision="f64"` on an adapter
            without `SHADER_F64`, or a device or pipeline error.
        MemoryError
            A map too large for this machine's memory.
        TypeError
            `freq_hz` that is not real numbers.

        Notes
        -----
        The GIL is released while the map is computed, and Ctrl-C stops it.
        """
        f = _real_array(freq_hz, "freq_hz").reshape(-1)
        opts = _opts(n_max=n_max, pressure=pressure, drive_deg=drive_deg)
        return LineMap("ring", self._config.line_map("ring", f, None, nx, opts, backend, precision))

    def describe(self, **options: Any) -> Dict[str, str]:
        """The metadata of the problem a call with `options` builds.

        The model, its truncation, the drive, the response and the
        parameters, in words, as the `#` lines of the command line's CSV
        files hold them.

        Parameters
        ----------
        **options
            The options of [Ring.mobility][tiresweep.Ring.mobility]: `n_max`,
            `pressure`, `drive_deg` (degrees) and `resp_deg` (degrees); each
            defaults as there. `backend` and `precision` are not taken.

        Returns
        -------
        dict of str to str
            `model`, `truncation`, `drive`, `response` and `params`, in words
            (angles in degrees, parameters in the units their keys name).

        Raises
        ------
        ValueError
            An option that is not one of the ring's, or a bad value.

        Examples
        --------
        >>> tiresweep.Ring().describe(n_max=50)["truncation"]
        'n = 0..50, two branches per n, 102 terms, pressure form prestress'
        """
        return dict(self._config.describe("ring", _opts(**options)))


class Plate(_Model):
    """The 3D orthotropic plate under tension on a Winkler foundation.

    The belt unrolled into a thin orthotropic plate, periodic around the
    circumference (length `l_x`) and simply supported across the tread (width
    `l_y`), tensioned by the inflation pressure and resting on a Winkler
    foundation (documentation: Model, §2 Orthotropic plate under tension on a
    Winkler foundation). It has circumferential orders m and transverse
    orders n and holds over the whole band; far above its first resonances
    it tends to the infinite plate
    ([infinite_mobility][tiresweep.Plate.infinite_mobility]).

    Each option of the methods (`m_max`, `n_max`, `n_tol`, `basis`,
    `drive`, `resp`) defaults to the parameter file's value, else the
    reference tire's: m = 0..1000, n = 1..40, the full basis, the force at
    `(0, l_y/2)` and the response at the force.

    Parameters
    ----------
    params : None, mapping or path, optional
        `None` (the default): the reference tire (documentation: Model, §4
        Reference tire). A dict (any mapping) of plate parameters replacing
        the reference's, `{"rho_h_kg_m2": 12.0}`: keys as in the `[plate]`
        table of [default_toml][tiresweep.default_toml], values in the units
        the keys name (m, kg/m², N/m, N m, N/m³; loss factors
        dimensionless). Or the path (str or os.PathLike) of a parameter file
        (TOML), whose `[truncation]` and `[points]` tables also give the
        defaults of the plate's options.

    Attributes
    ----------
    params : dict of str to float
        The plate's parameters, the `[plate]` table, a new dict at each
        access.
    source : str
        Where the parameters came from, in words.

    Raises
    ------
    ValueError
        An unknown key or a bad value, the message naming the parameter
        (``parameter `plate.rho_h_kg_m2` = -1: must be a finite number >
        0``); a malformed parameter file, naming its line and key.
    FileNotFoundError
        A parameter file that does not exist.
    TypeError
        `params` of any other type.

    Notes
    -----
    Besides the methods below, a plate has those common to both models:
    `fit(...)`, model updating against measured modes or a measured FRF,
    which returns a [FitResult][tiresweep.FitResult] (see
    `help(tiresweep.Plate.fit)`), and `to_toml()`, the whole parameter set
    as the text of a parameter file.

    Two models are equal when of one kind with the same whole parameter set
    (`to_toml()`), and hash alike. Pickling and copying go through the
    parameter file's text, exact for every value, so a model crosses to
    Dask, joblib or a process pool as itself.

    Examples
    --------
    >>> plate = tiresweep.Plate()  # the reference tire
    >>> plate.mobility([100.0, 1000.0])  # point mobility at the belt centre, m/(N s)
    array([0.00080975+0.0060431j , 0.01018712-0.00134224j])
    >>> plate.mobility([100.0, 1000.0], m_max="inf", n_max="inf")  # converged
    array([0.00080987+0.00604459j, 0.01018831-0.00132737j])
    """

    _kind = "plate"

    def modes(
        self,
        fmax_hz: Optional[float] = None,
        *,
        m_max: Union[int, float, str, None] = None,
        n_max: Optional[int] = None,
        loaded: Optional[bool] = None,
    ) -> Modes:
        """Natural frequencies and loss factors of the plate's modes.

        As `tiresweep modes` lists them: every (m, n) of the truncation with a natural frequency up to
        `fmax_hz`, sorted by frequency.

        Parameters
        ----------
        fmax_hz : float, optional
            Highest natural frequency listed, Hz, `>= 0` (default: the parameter
            file's `sweep.fmax_hz`, 2000 Hz for the reference).
        m_max : int, float or str, optional
            Highest circumferential order: m = 0..m_max (default: the parameter
            file's, 1000 for the reference). `math.inf` or `"inf"`: every m up to
            `fmax_hz`.
        n_max : int, optional
            Highest transverse order: n = 1..n_max, `>= 1` (default: the
            parameter file's, 40 for the reference).
        loaded : bool, optional
            The loaded tire's modes (default: the parameter file's `[contact]
            loaded`): a [LoadedModes][tiresweep.LoadedModes] table (a `Modes`
            with more columns), the modes of the tire held on the patch
            beside the free ones.

        Returns
        -------
        Modes
            One row per mode: `circ_order` m, `trans_order` n, `branch` `"-"`,
            `freq_hz` (Hz) and `loss_factor` (dimensionless).

        Raises
        ------
        ValueError
            A bad option or a negative `fmax_hz`, the message naming it.

        Examples
        --------
        >>> tiresweep.Plate().modes(200)
        Modes(plate, 4 modes, freq_hz=[136.5, 143.5, 162.9, 191.3])
        """
        d = self._config.modes("plate", fmax_hz, _opts(m_max=m_max, n_max=n_max, loaded=loaded))
        return LoadedModes("plate", d) if "member" in d else Modes("plate", d)

    def mobility(
        self,
        freq_hz: Any,
        *,
        m_max: Union[int, float, str, None] = None,
        n_max: Union[int, float, str, None] = None,
        basis: Optional[str] = None,
        drive: Optional[Tuple[float, float]] = None,
        resp: Optional[Tuple[float, float]] = None,
        backend: str = "auto",
        precision: str = "f32",
        n_tol: Optional[float] = None,
        speed_km_h: Optional[float] = None,
        hoop_fraction: Optional[float] = None,
        loaded: Optional[bool] = None,
    ) -> np.ndarray:
        """Radial point or transfer mobility `Y = v/F` of the plate, m/(N s).

        The mobility from the force at `drive` to the response at `resp`, from
        the modal sum over m = 0..`m_max`, n = 1..`n_max`; with `m_max=inf`,
        from the closed form in m (on the CPU in f64), and with `m_max=inf` and
        `n_max=inf` as well, converged in n: the transverse orders are summed
        until the estimated tail is below `n_tol` (default 1e-6) of each bin's
        condition scale `ω Σ_n |term_n|`.

        Parameters
        ----------
        freq_hz : array_like
            Frequencies, Hz, any shape, each finite and `>= 0` (converted to
            float64).
        m_max : int, float or str, optional
            Highest circumferential order: m = 0..m_max (default: the parameter
            file's, 1000 for the reference). `math.inf` or `"inf"`: every m,
            summed in closed form, on the CPU in f64 (documentation: Model, §6
            Exact sums over the circumferential order).
        n_max : int, float or str, optional
            Highest transverse order: n = 1..n_max, `>= 1` (default: the
            parameter file's, 40 for the reference). `math.inf` or `"inf"`, with
            `m_max=inf` only: the transverse orders are summed until the
            estimated tail is below `n_tol`.
        basis : {"full", "cos"}, optional
            The circumferential shapes: `"full"` (cos + sin, the default,
            rotation invariant) or `"cos"` (the source's family, equal to the
            full basis for a force at `x = 0`; documentation: Model, §2
            Orthotropic plate under tension on a Winkler foundation).
        drive : tuple of float, optional
            The force point `(x_m, y_m)`, m: circumferential and transverse
            position (default: the parameter file's, `(0, l_y/2)`, the belt
            centre).
        resp : tuple of float, optional
            The response point `(x_m, y_m)`, m (default: the drive).
        backend : {"auto", "cpu", "gpu"}, default "auto"
            Where the modal sums run: `"auto"`, a hardware GPU adapter when there
            is one, else the CPU; `"cpu"`, the f64 reference; `"gpu"`, any
            adapter, software ones included ([GpuError][tiresweep.GpuError]
            without one).
        precision : {"f32", "f64"}, default "f32"
            The GPU's arithmetic: `"f32"` (compensated) or `"f64"` (needs the
            adapter's `SHADER_F64`). The CPU always runs f64.
        n_tol : float, optional
            With `m_max=inf` and `n_max=inf`: the tolerance of the tail in n, a
            fraction (dimensionless, 1e-9 to 0.1) of each bin's condition scale
            `ω Σ_n |term_n|` (default: the parameter file's, 1e-6); at speed
            a finite `n_max` is needed.
        speed_km_h : float, optional
            Road speed, km/h (default: the parameter file's `[rolling]`, 0): the
            rolling tire seen from the ground, the force and the sensor fixed in
            space while it turns (angles and x are ground coordinates);
            negative turns it the other way. At speed the sum runs over the
            signed orders on the CPU in f64, each order's loss signed by its
            rotating-frame frequency; `backend="gpu"` is refused
            (documentation: Model, §9 The rolling tire).
        hoop_fraction : float, optional
            With a speed: the share χ of the centrifugal load the hoop tension
            carries, 0 to 1 (default 1, the classical rotating ring).
        loaded : bool, optional
            The tire stands on the road (default: the parameter file's
            `[contact] loaded`, False): the belt held over the contact patch of
            `[contact]` by springs `k_c ΔA (1 + iη_c)`, coupled through the free
            tire's receptances at this truncation (documentation: Model, §10
            The loaded tire). The default drive then moves 150° round from the
            patch centre; a drive or response inside the patch is refused. On
            the CPU in f64; at speed the ground-frame receptances are coupled.

        Returns
        -------
        numpy.ndarray
            The mobility, m/(N s), complex128 of `freq_hz`'s shape, time
            dependence e^{+iωt}.

        Raises
        ------
        ValueError
            A bad option or frequency, the message naming it; `n_max=inf`
            without `m_max=inf`; `backend="gpu"` with `m_max=inf` (the closed
            form runs on the CPU only); a result that is not finite, naming the
            bin.
        GpuError
            `backend="gpu"` without an adapter, `precision="f64"` on an adapter
            without `SHADER_F64`, or a device or pipeline error.
        MemoryError
            A problem too large for this machine's memory.
        TypeError
            `freq_hz` that is not real numbers.

        Notes
        -----
        The GIL is released while the sum runs, and Ctrl-C stops it.

        Examples
        --------
        >>> plate = tiresweep.Plate()
        >>> plate.mobility([100.0, 1000.0])  # m = 0..1000, n = 1..40
        array([0.00080975+0.0060431j , 0.01018712-0.00134224j])
        >>> plate.mobility([100.0, 1000.0], drive=(0.0, 0.05), resp=(0.2, 0.05))
        array([0.00012078+0.00068206j, 0.00053522+0.00271794j])
        """
        opts = _opts(
            m_max=m_max,
            n_max=n_max,
            basis=basis,
            drive=drive,
            resp=resp,
            n_tol=n_tol,
            speed_km_h=speed_km_h,
            hoop_fraction=hoop_fraction,
            loaded=loaded,
        )
        return self._mobility(freq_hz, opts, backend, precision)

    def modal_set(
        self,
        *,
        m_max: Union[int, str, None] = None,
        n_max: Optional[int] = None,
        basis: Optional[str] = None,
        drive: Optional[Tuple[float, float]] = None,
        resp: Optional[Tuple[float, float]] = None,
    ) -> Tuple[np.ndarray, np.ndarray]:
        """The plate's modal set: the poles and residues of a finite truncation.

        `(m_max + 1) n_max` terms, n-major: term `(n − 1)(m_max + 1) + m` is the
        mode (m, n), so that `modal_mobility(poles, residues, 2πf)` (see
        [modal_mobility][tiresweep.modal_mobility]) is `mobility(f)` (see
        [Plate.mobility][tiresweep.Plate.mobility]) with the same options
        (documentation: Model, §1 Conventions and the common modal form).

        Parameters
        ----------
        m_max : int, optional
            Highest circumferential order: m = 0..m_max (default: the parameter
            file's, 1000 for the reference). A whole number: `inf` is refused.
        n_max : int, optional
            Highest transverse order: n = 1..n_max, `>= 1` (default: the
            parameter file's, 40 for the reference).
        basis : {"full", "cos"}, optional
            The circumferential shapes: `"full"` (cos + sin, the default,
            rotation invariant) or `"cos"` (the source's family, equal to the
            full basis for a force at `x = 0`; documentation: Model, §2
            Orthotropic plate under tension on a Winkler foundation).
        drive : tuple of float, optional
            The force point `(x_m, y_m)`, m: circumferential and transverse
            position (default: the parameter file's, `(0, l_y/2)`, the belt
            centre).
        resp : tuple of float, optional
            The response point `(x_m, y_m)`, m (default: the drive).

        Returns
        -------
        poles : numpy.ndarray
            `Λ_mn = ω_mn² (1 + iη_mn)`, rad²/s², complex128 of length
            `(m_max + 1) n_max`.
        residues : numpy.ndarray
            `R_mn`, 1/kg, complex128 of the same length.

        Raises
        ------
        ValueError
            A bad option, the message naming it; `m_max=inf` (a modal set is a
            finite truncation).
        MemoryError
            A set too large for this machine's memory.

        Examples
        --------
        >>> poles, residues = tiresweep.Plate().modal_set(m_max=2, n_max=3)
        >>> poles.shape
        (9,)
        """
        opts = _opts(m_max=m_max, n_max=n_max, basis=basis, drive=drive, resp=resp)
        return self._config.modal_set("plate", opts)

    def line_map(
        self,
        freq_hz: Any,
        *,
        y_m: Optional[float] = None,
        nx: int = 1024,
        m_max: Union[int, float, str, None] = None,
        n_max: Optional[int] = None,
        basis: Optional[str] = None,
        drive: Optional[Tuple[float, float]] = None,
        backend: str = "auto",
        precision: str = "f32",
    ) -> LineMap:
        """The plate's mobility along the circumference, and its wavenumber transform.

        For every frequency, the transfer mobility from the force at `drive` to
        the responses at `x_j = j l_x / nx`, j = 0..nx − 1, at the transverse
        position `y_m`, and its transform over the circumferential wavenumber,
        as `tiresweep map line` computes them.

        Parameters
        ----------
        freq_hz : array_like
            Frequencies, Hz, one-dimensional, each finite and `>= 0`.
        y_m : float, optional
            Transverse position of the line, m, `0 <= y_m <= l_y` (default: the
            belt centre, `l_y/2`).
        nx : int, default 1024
            Number of points around the circumference, `>= 1`.
        m_max : int, float or str, optional
            Highest circumferential order: m = 0..m_max (default: the parameter
            file's, 1000 for the reference). `math.inf` or `"inf"`: every m,
            summed in closed form, on the CPU in f64 (documentation: Model, §6
            Exact sums over the circumferential order).
        n_max : int, optional
            Highest transverse order: n = 1..n_max, `>= 1` (default: the
            parameter file's, 40 for the reference).
        basis : {"full", "cos"}, optional
            The circumferential shapes: `"full"` (cos + sin, the default,
            rotation invariant) or `"cos"` (the source's family, equal to the
            full basis for a force at `x = 0`; documentation: Model, §2
            Orthotropic plate under tension on a Winkler foundation).
        drive : tuple of float, optional
            The force point `(x_m, y_m)`, m: circumferential and transverse
            position (default: the parameter file's, `(0, l_y/2)`, the belt
            centre).
        backend : {"auto", "cpu", "gpu"}, default "auto"
            Where the modal sums run: `"auto"`, a hardware GPU adapter when there
            is one, else the CPU; `"cpu"`, the f64 reference; `"gpu"`, any
            adapter, software ones included ([GpuError][tiresweep.GpuError]
            without one).
        precision : {"f32", "f64"}, default "f32"
            The GPU's arithmetic; the grouped sums of maps and truncation studies
            run in `"f32"` only there. The CPU always runs f64.

        Returns
        -------
        LineMap
            `y` and `k`, `[bins, nx]`, m/(N s); `position` x_j in m (`x_m`),
            `wavenumber` k in rad/m (`k_rad_m`); see [LineMap][tiresweep.LineMap].

        Raises
        ------
        ValueError
            A bad option, frequency, `nx` or `y_m`, the message naming it;
            `n_max=inf` (a map takes a finite number of transverse orders);
            `backend="gpu"` with `m_max=inf`; a line that is not finite, naming
            the bin.
            On the GPU, `precision="f64"` on an adapter that has `SHADER_F64`
            (the grouped sums run in f32 only there).
        GpuError
            `backend="gpu"` without an adapter, `precision="f64"` on an adapter
            without `SHADER_F64`, or a device or pipeline error.
        MemoryError
            A map too large for this machine's memory.
        TypeError
            `freq_hz` that is not real numbers.

        Notes
        -----
        The GIL is released while the map is computed, and Ctrl-C stops it.
        """
        f = _real_array(freq_hz, "freq_hz").reshape(-1)
        opts = _opts(m_max=m_max, n_max=n_max, basis=basis, drive=drive)
        return LineMap("plate", self._config.line_map("plate", f, y_m, nx, opts, backend, precision))

    def surface_map(
        self,
        freq_hz: Any,
        *,
        nx: int = 256,
        ny: int = 48,
        m_max: Union[int, float, str, None] = None,
        n_max: Optional[int] = None,
        basis: Optional[str] = None,
        drive: Optional[Tuple[float, float]] = None,
        backend: str = "auto",
        precision: str = "f32",
    ) -> SurfaceMap:
        """The operating deflection shapes of the plate over the tread.

        As `tiresweep map surface` computes them: for every frequency, the transfer mobility from the force at `drive` to
        every point of the grid `x_j = j l_x / nx`, `y_l = l l_y / (ny − 1)`
        (edge to edge).

        Parameters
        ----------
        freq_hz : array_like
            Frequencies, Hz, one-dimensional, each finite and `>= 0`, each given
            once.
        nx : int, default 256
            Number of points around the circumference, `>= 1`.
        ny : int, default 48
            Number of points across the tread, `>= 2`.
        m_max : int, float or str, optional
            Highest circumferential order: m = 0..m_max (default: the parameter
            file's, 1000 for the reference). `math.inf` or `"inf"`: every m,
            summed in closed form, on the CPU in f64 (documentation: Model, §6
            Exact sums over the circumferential order).
        n_max : int, optional
            Highest transverse order: n = 1..n_max, `>= 1` (default: the
            parameter file's, 40 for the reference).
        basis : {"full", "cos"}, optional
            The circumferential shapes: `"full"` (cos + sin, the default,
            rotation invariant) or `"cos"` (the source's family, equal to the
            full basis for a force at `x = 0`; documentation: Model, §2
            Orthotropic plate under tension on a Winkler foundation).
        drive : tuple of float, optional
            The force point `(x_m, y_m)`, m: circumferential and transverse
            position (default: the parameter file's, `(0, l_y/2)`, the belt
            centre).
        backend : {"auto", "cpu", "gpu"}, default "auto"
            Where the modal sums run: `"auto"`, a hardware GPU adapter when there
            is one, else the CPU; `"cpu"`, the f64 reference; `"gpu"`, any
            adapter, software ones included ([GpuError][tiresweep.GpuError]
            without one).
        precision : {"f32", "f64"}, default "f32"
            The GPU's arithmetic; the grouped sums of maps and truncation studies
            run in `"f32"` only there. The CPU always runs f64.

        Returns
        -------
        SurfaceMap
            `y`, `[freqs, ny, nx]`, m/(N s), with the axes `freq_hz` (Hz), `y_m`
            and `x_m` (m); see [SurfaceMap][tiresweep.SurfaceMap].

        Raises
        ------
        ValueError
            A bad option, frequency, `nx` or `ny`, the message naming it; a
            frequency given twice; `n_max=inf` (a surface map takes a finite
            number of transverse orders); `backend="gpu"` with `m_max=inf`; a
            result that is not finite.
            On the GPU, `precision="f64"` on an adapter that has `SHADER_F64`
            (the grouped sums run in f32 only there).
        GpuError
            `backend="gpu"` without an adapter, `precision="f64"` on an adapter
            without `SHADER_F64`, or a device or pipeline error.
        MemoryError
            Surfaces too large for this machine's memory.
        TypeError
            `freq_hz` that is not real numbers.

        Notes
        -----
        The GIL is released while the map is computed, and Ctrl-C stops it.

        Examples
        --------
        >>> surf = tiresweep.Plate().surface_map([100.0, 500.0], nx=64, ny=8)
        >>> surf.y.shape  # [freqs, ny, nx]
        (2, 8, 64)
        """
        f = _real_array(freq_hz, "freq_hz").reshape(-1)
        opts = _opts(m_max=m_max, n_max=n_max, basis=basis, drive=drive)
        return SurfaceMap(self._config.surface_map(f, nx, ny, opts, backend, precision))

    def truncation(
        self,
        freq_hz: Any,
        *,
        m: Iterable[int],
        n: Iterable[int],
        basis: Optional[str] = None,
        drive: Optional[Tuple[float, float]] = None,
        resp: Optional[Tuple[float, float]] = None,
        backend: str = "auto",
        precision: str = "f32",
    ) -> TruncationStudy:
        """A truncation study: every truncation (M, N) of a grid, and its error.

        Every (M, N) for M in `m` and N in `n` (each sorted and deduplicated),
        keeping m = 0..M and n = 1..N, in one pass over the modes of the largest,
        with its level error against the exact answer, as `tiresweep
        truncation` computes it. The reference is exact in m
        (closed form), its transverse orders doubled until its own estimated
        error is below 1 % of the smallest error in the table.

        Parameters
        ----------
        freq_hz : array_like
            Frequencies, Hz, one-dimensional, each finite and `>= 0` (the errors
            are taken over the bins above 0 Hz).
        m : iterable of int
            The circumferential truncations M, whole numbers `>= 0`, one or more.
        n : iterable of int
            The transverse truncations N, whole numbers `>= 1`, one or more.
        basis : {"full", "cos"}, optional
            The circumferential shapes: `"full"` (cos + sin, the default,
            rotation invariant) or `"cos"` (the source's family, equal to the
            full basis for a force at `x = 0`; documentation: Model, §2
            Orthotropic plate under tension on a Winkler foundation).
        drive : tuple of float, optional
            The force point `(x_m, y_m)`, m: circumferential and transverse
            position (default: the parameter file's, `(0, l_y/2)`, the belt
            centre).
        resp : tuple of float, optional
            The response point `(x_m, y_m)`, m (default: the drive).
        backend : {"auto", "cpu", "gpu"}, default "auto"
            Where the modal sums run: `"auto"`, a hardware GPU adapter when there
            is one, else the CPU; `"cpu"`, the f64 reference; `"gpu"`, any
            adapter, software ones included ([GpuError][tiresweep.GpuError]
            without one).
        precision : {"f32", "f64"}, default "f32"
            The GPU's arithmetic; the grouped sums of maps and truncation studies
            run in `"f32"` only there. The CPU always runs f64.

        Returns
        -------
        TruncationStudy
            The mobility of every truncation, `[I, J, bins]`, m/(N s), the
            reference, and the level errors (dB) overall, per octave band and
            with the static residual; see
            [TruncationStudy][tiresweep.TruncationStudy].

        Raises
        ------
        ValueError
            A bad option or frequency, an empty `m` or `n`, or N = 0, the message
            naming it.
            On the GPU, `precision="f64"` on an adapter that has `SHADER_F64`
            (the grouped sums run in f32 only there).
        GpuError
            `backend="gpu"` without an adapter, `precision="f64"` on an adapter
            without `SHADER_F64`, or a device or pipeline error.
        MemoryError
            A study too large for this machine's memory.
        TypeError
            `freq_hz` that is not real numbers.

        Notes
        -----
        The GIL is released while the study runs, and Ctrl-C stops it.

        Examples
        --------
        >>> import numpy as np
        >>> study = tiresweep.Plate().truncation(np.linspace(10, 2000, 200), m=[100, 400], n=[10, 40])
        >>> study
        TruncationStudy(m=[100, 400], n=[10, 40], bins=200, reference n = 1..640)
        >>> study.rms_db.shape  # [I, J], dB
        (2, 2)
        """
        f = _real_array(freq_hz, "freq_hz").reshape(-1)
        ms = _whole_numbers(m, "m")
        ns = _whole_numbers(n, "n")
        opts = _opts(basis=basis, drive=drive, resp=resp)
        return TruncationStudy(self._config.truncation(f, ms, ns, opts, backend, precision))

    def describe(self, **options: Any) -> Dict[str, str]:
        """The metadata of the problem a call with `options` builds.

        The model, its truncation, the drive, the response and the
        parameters, in words, as the `#` lines of the command line's CSV
        files hold them.

        Parameters
        ----------
        **options
            The options of [Plate.mobility][tiresweep.Plate.mobility]: `m_max`,
            `n_max`, `n_tol`, `basis`, `drive` and `resp` (points in m); each
            defaults as there. `backend` and `precision` are not taken.

        Returns
        -------
        dict of str to str
            `model`, `truncation`, `drive`, `response` and `params`, in words
            (positions in m, parameters in the units their keys name).

        Raises
        ------
        ValueError
            An option that is not one of the plate's, or a bad value.

        Examples
        --------
        >>> tiresweep.Plate().describe(m_max=200)["truncation"]
        'm = 0..200, n = 1..40, 8040 (m, n) pairs, basis full (cos + sin)'
        """
        return dict(self._config.describe("plate", _opts(**options)))

    def infinite_mobility(self, freq_hz: Any, *, damped: bool = False) -> np.ndarray:
        """The point mobility of the infinite plate with these parameters, m/(N s).

        The level the finite plate tends to at high frequency (documentation:
        Model, §2.1 Infinite plate (high-frequency reference)): an infinite
        plate with the same parameters.

        Parameters
        ----------
        freq_hz : array_like
            Frequencies, Hz, any shape, each finite and `>= 0`.
        damped : bool, default False
            Use the loss factors. Undamped, the mobility is NaN at and below the
            foundation's cut-on, `ω = sqrt(s/ρh)` in rad/s, where no wave
            propagates and it is not defined.

        Returns
        -------
        numpy.ndarray
            The mobility, m/(N s), complex128 of `freq_hz`'s shape.

        Raises
        ------
        ValueError
            A bad frequency, the message naming it.
        TypeError
            `freq_hz` that is not real numbers.

        Examples
        --------
        >>> tiresweep.Plate().infinite_mobility([50.0, 1000.0])  # NaN below the cut-on
        array([       nan       +nanj, 0.00696346+0.00083407j])
        """
        f = _real_array(freq_hz, "freq_hz")
        return self._config.infinite_plate(f.reshape(-1), damped).reshape(f.shape)

    def infinite_bending_level(self) -> float:
        """The infinite plate's mobility in pure bending, m/(N s).

        Independent of frequency: the orthotropic plate with these bending stiffnesses and mass, without
        tension or foundation (documentation: Model, §2.1 Infinite plate
        (high-frequency reference)): `K(μ) / (4π sqrt(ρh) (B_x B_y)^{1/4})`, K
        the complete elliptic integral of the first kind, of parameter
        `μ = (1 − λ)/2`, `λ = B_xy / sqrt(B_x B_y)`.

        Returns
        -------
        float
            The mobility, m/(N s), real.

        Examples
        --------
        >>> tiresweep.Plate().infinite_bending_level()  # m/(N s)
        0.00711767...
        """
        return self._config.infinite_bending()


# ---------------------------------------------------------------------------
# User modal sets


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
    poles : array_like
        The poles `Λ_r` in the ω² plane, rad²/s², one-dimensional (converted
        to complex128): `Λ_r = ω_r² (1 + iη_r)`, `Re Λ_r = ω_r²`,
        `Im Λ_r = η_r ω_r²`.
    residues : array_like
        The residues `R_r`, 1/kg, one-dimensional, as many as `poles`
        (converted to complex128): for a receptance in m/N, the product of the
        mass-normalised mode shapes at response and drive.
    omega : array_like
        Angular frequencies, rad/s, any shape, each `>= 0` and at most
        `2π · 1e9` (converted to float64).
    backend : {"auto", "cpu", "gpu"}, default "auto"
        Where the sum runs: `"auto"`, a hardware GPU adapter when there is
        one, else the CPU; `"cpu"`, the f64 reference; `"gpu"`, any adapter,
        software ones included ([GpuError][tiresweep.GpuError] without one).
    precision : {"f32", "f64"}, default "f32"
        The GPU's arithmetic: `"f32"` (compensated) or `"f64"` (needs the
        adapter's `SHADER_F64`). The CPU always runs f64.

    Returns
    -------
    numpy.ndarray
        The receptance `H(ω)`, m/N, complex128 of `omega`'s shape.

    Raises
    ------
    ValueError
        `poles` and `residues` of different lengths, empty or not
        one-dimensional; a term that is not finite (the message names the
        term); a bad `omega`; a pole `Λ = 0` with `ω = 0` (the sum is
        infinite there); a result that is not finite, naming the bin.
    GpuError
        `backend="gpu"` without an adapter, `precision="f64"` on an adapter
        without `SHADER_F64`, or a device or pipeline error.
    MemoryError
        An `omega` too long for this machine's memory.
    TypeError
        Arrays that are not numbers.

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
    return _modal(poles, residues, omega, backend, precision, False)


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
    poles : array_like
        The poles `Λ_r` in the ω² plane, rad²/s², one-dimensional (converted
        to complex128): `Λ_r = ω_r² (1 + iη_r)`, `Re Λ_r = ω_r²`,
        `Im Λ_r = η_r ω_r²`.
    residues : array_like
        The residues `R_r`, 1/kg, one-dimensional, as many as `poles`
        (converted to complex128): for a receptance in m/N, the product of the
        mass-normalised mode shapes at response and drive.
    omega : array_like
        Angular frequencies, rad/s, any shape, each `>= 0` and at most
        `2π · 1e9` (converted to float64).
    backend : {"auto", "cpu", "gpu"}, default "auto"
        Where the sum runs: `"auto"`, a hardware GPU adapter when there is
        one, else the CPU; `"cpu"`, the f64 reference; `"gpu"`, any adapter,
        software ones included ([GpuError][tiresweep.GpuError] without one).
    precision : {"f32", "f64"}, default "f32"
        The GPU's arithmetic: `"f32"` (compensated) or `"f64"` (needs the
        adapter's `SHADER_F64`). The CPU always runs f64.

    Returns
    -------
    numpy.ndarray
        The mobility `Y(ω)`, m/(N s), complex128 of `omega`'s shape, time
        dependence e^{+iωt}.

    Raises
    ------
    ValueError
        `poles` and `residues` of different lengths, empty or not
        one-dimensional; a term that is not finite (the message names the
        term); a bad `omega`; a pole `Λ = 0` with `ω = 0` (the sum is
        infinite there); a result that is not finite, naming the bin.
    GpuError
        `backend="gpu"` without an adapter, `precision="f64"` on an adapter
        without `SHADER_F64`, or a device or pipeline error.
    MemoryError
        An `omega` too long for this machine's memory.
    TypeError
        Arrays that are not numbers.

    Notes
    -----
    The GIL is released while the sum runs, and Ctrl-C stops it.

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
    return _modal(poles, residues, omega, backend, precision, True)


def _modal(poles, residues, omega, backend, precision, times_i_omega):
    p = _complex_array(poles, "poles")
    r = _complex_array(residues, "residues")
    w = _real_array(omega, "omega")
    y = _native.modal_sum(p, r, w.reshape(-1), backend, precision, times_i_omega)
    return y.reshape(w.shape)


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
    TypeError
        Arrays that are not numbers.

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
    TypeError
        Arrays that are not numbers.
    """
    p = _complex_array(poles, "poles")
    r = _complex_array(residues, "residues")
    if p.shape != r.shape:
        raise ValueError(f"residues must have as many terms as poles ({len(r)} against {len(p)})")
    root = np.sqrt(p)  # principal root: Re >= 0
    s = 1j * root
    s = np.where(s.imag > 0, s, -s)
    return s, r / (2.0 * s)


# ---------------------------------------------------------------------------
# Modal identification


def identify(
    freq_hz: Any,
    frf: Any,
    angles_deg: Any,
    *,
    fmin_hz: Optional[float] = None,
    fmax_hz: Optional[float] = None,
    max_model_order: int = 40,
    min_stable: Optional[int] = None,
    freq_tol: float = 0.01,
    damp_tol: float = 0.05,
    mac_min: float = 0.98,
    poles_hz: Any = None,
    max_circ_order: Optional[int] = None,
    doublet_window: float = 0.1,
    refine: bool = True,
) -> Dict[str, Any]:
    """Modal identification from measured FRFs around the circumference.

    As `tiresweep identify` does it: poles by PolyMAX over model orders 1..`max_model_order`, the stable ones
    chosen from the stabilisation diagram (or those nearest `poles_hz`),
    refined by output error (`refine`), residues and shapes by LSFD with
    lower and upper residual terms, and each shape's circumferential order
    from the response angles, with doublets paired (documentation: Model,
    §11 Modal identification from measured FRFs).

    Parameters
    ----------
    freq_hz : array_like
        The frequency grid, Hz, one-dimensional, strictly increasing, `>= 0`.
    frf : array_like
        Mobilities, m/(N s), time dependence e^{+iωt} (converted to
        complex128), of shape `(n_resp, n_bins)` (one reference) or
        `(n_resp, n_ref, n_bins)`, `n_bins = len(freq_hz)`.
    angles_deg : array_like
        The angle of each response around the circumference, degrees (as the
        ring's `resp_deg`), one per response, distinct modulo 360; 3 or
        more.
    fmin_hz, fmax_hz : float, optional
        The band, Hz (default: the first bin above 0 Hz to the last); it
        needs `2 (max_model_order + 1)` bins or more.
    max_model_order : int, default 40
        The highest PolyMAX model order.
    min_stable : int, optional
        A pole stable at `min_stable` model orders or more is a mode
        (default: a quarter of `max_model_order`, rounded up).
    freq_tol : float, default 0.01
        Stability between successive model orders: natural frequency within
        this, relative (dimensionless).
    damp_tol : float, default 0.05
        Stability: loss factor within this, relative (dimensionless).
    mac_min : float, default 0.98
        Stability: MAC above this (dimensionless, 0 to 1).
    poles_hz : array_like, optional
        Approximate natural frequencies, Hz, in place of the automatic
        choice: the pole nearest each, within 5 %.
    max_circ_order : int, optional
        The highest circumferential order of the projection (default: all
        the angles resolve, `(J − 1) // 2` for J angles).
    doublet_window : float, default 0.1
        Two modes of one order closer than this (relative frequency
        difference, dimensionless) are a doublet.
    refine : bool, default True
        Refine the chosen poles by output error.

    Returns
    -------
    dict
        The identification:

        * `table`: dict of numpy arrays, one row per mode by frequency
          (`pandas.DataFrame(result["table"])`): `mode` (row index,
          0-based), `circ_order` (n), `freq_hz` (Hz, `√Re Λ / 2π`,
          `Λ = −s²`), `loss_factor` (`Im Λ / Re Λ`, hysteretic,
          dimensionless), `viscous_freq_hz` (Hz, `|s| / 2π`),
          `damping_ratio` (`−Re s / |s|`, viscous, dimensionless),
          `order_share` (share of the labelled order in the shape, 0 to 1),
          `ellipticity` (0 standing wave, 1 travelling), `orientation_deg`
          (φ₀ of `cos n(φ − φ₀)`, degrees), `stable_orders` (model orders at
          which the pole is stable), `from_model_order`, `doublet_with` (row
          of its doublet partner, -1 if none) and `in_table` (bool: the mode
          goes into the modal table that `fit(measured_modes=...)` reads, an
          order share of 0.5 or more and at most two modes per order);
        * `shapes`: complex128 `(n_modes, n_resp)`, residues in 1/kg of the
          best-driven reference direction;
        * `shares`: `(n_modes, circ_max + 1)`, the share of every order
          0..`circ_max` (0 to 1);
        * `fit_error`: relative rms error of the LSFD fit over the band
          (dimensionless), per FRF (`n_resp * n_ref`, response-major);
        * `synthesised`: complex128 `(n_resp * n_ref, n_band_bins)`, the
          fitted FRFs, m/(N s), at `band_freq_hz`;
        * `band_freq_hz`: the bins of the band, Hz;
        * `band_hz` (the band's first and last bin, Hz), `circ_max` (the
          highest order projected), `notes` (list of str: unresolved
          doublets, orders at the resolution limit), `choice` (str: how the
          poles were chosen).

    Raises
    ------
    ValueError
        Bad arguments, the message naming the keyword; FRFs in which no pole
        is stable.
    TypeError
        Arrays that are not numbers.

    Notes
    -----
    The GIL is released while the identification runs.
    """
    f = _real_array(freq_hz, "freq_hz")
    y = np.asarray(frf)
    if y.dtype.kind not in "iufc":
        raise TypeError(f"frf must be numbers (converted to complex128), not an array of dtype {y.dtype}")
    y = np.ascontiguousarray(y, dtype=np.complex128)
    a = _real_array(angles_deg, "angles_deg")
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
    )


# ---------------------------------------------------------------------------
# Measured data


class MeasuredFrf:
    """A measured frequency response, as mobility.

    Returned by [read_measured_frf][tiresweep.read_measured_frf]; the `fit`
    method of [Ring][tiresweep.Ring] and [Plate][tiresweep.Plate] takes it
    as `measured_frf`.

    Attributes
    ----------
    freq_hz : numpy.ndarray
        Frequencies, Hz, float64, strictly increasing, `>= 0`.
    mobility : numpy.ndarray
        Mobility, m/(N s), complex128, time dependence e^{+iωt} (receptance
        and accelerance files are converted).
    coherence : numpy.ndarray or None
        Coherence per bin (dimensionless, 0 to 1), where the file holds one.
    source : str
        What was read: the file and its columns or dataset.
    """

    def __init__(
        self,
        freq_hz: Any,
        mobility: Any,
        coherence: Any = None,
        source: str = "arrays",
    ) -> None:
        self.freq_hz: np.ndarray = _real_array(freq_hz, "freq_hz")
        self.mobility: np.ndarray = _complex_array(mobility, "mobility")
        self.coherence: Optional[np.ndarray] = (
            None if coherence is None else _real_array(coherence, "coherence")
        )
        if self.freq_hz.ndim != 1:
            raise ValueError(f"freq_hz must be one-dimensional, not of shape {self.freq_hz.shape}")
        for name, a in (("mobility", self.mobility), ("coherence", self.coherence)):
            if a is not None and a.shape != self.freq_hz.shape:
                raise ValueError(
                    f"{name} must have one value per frequency ({len(a)} against {len(self.freq_hz)})"
                )
        if not np.all(np.diff(self.freq_hz) > 0):
            raise ValueError("freq_hz must be strictly increasing")
        self.source = source

    def __len__(self) -> int:
        return len(self.freq_hz)

    def to_pandas(self) -> Any:
        """The FRF as a `pandas.DataFrame`, one row per bin.

        Returns
        -------
        pandas.DataFrame
            The columns `freq_hz` (Hz), `re` and `im` (the mobility's real and
            imaginary parts, m/(N s)) and, where present, `coherence`
            (dimensionless): the columns of a measured-FRF CSV file.

        Raises
        ------
        ImportError
            pandas is not installed (`pip install pandas`); only this method
            needs it.
        """
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("MeasuredFrf.to_pandas needs pandas (pip install pandas)") from e
        cols: Dict[str, Any] = {
            "freq_hz": self.freq_hz,
            "re": self.mobility.real,
            "im": self.mobility.imag,
        }
        if self.coherence is not None:
            cols["coherence"] = self.coherence
        return pd.DataFrame(cols)

    def __repr__(self) -> str:
        band = f"{self.freq_hz[0]:g}..{self.freq_hz[-1]:g} Hz" if len(self) else "empty"
        return f"MeasuredFrf({len(self)} bins, {band}, {self.source})"


_ModesArg = Union[None, str, "os.PathLike[str]", Modes, Mapping[str, Any], Any]
_FrfArg = Union[
    None, str, "os.PathLike[str]", MeasuredFrf, Tuple[Any, Any], Mapping[str, Any]
]

#: Columns of a modal table, in the reader's spelling.
_MODE_COLUMNS = (
    "circ_order",
    "trans_order",
    "freq_hz",
    "loss_factor",
    "loss_factor_pct",
    "damping_ratio",
    "damping_ratio_pct",
)


def _csv_text(columns: Dict[str, np.ndarray], what: str) -> str:
    """CSV text of equal-length one-dimensional columns; floats in shortest
    round-trip form (the reader gets exactly the values given), whole
    numbers as integers."""
    for k, v in columns.items():
        if v.ndim != 1:
            raise ValueError(f"{what} column `{k}` must be one-dimensional, not of shape {v.shape}")
    n = {len(v) for v in columns.values()}
    if len(n) > 1:
        lengths = ", ".join(f"{k}: {len(v)}" for k, v in columns.items())
        raise ValueError(f"{what}: the columns must be of one length ({lengths})")
    lines = [",".join(columns)]
    cells = [
        [str(int(x)) if v.dtype.kind in "iub" else repr(float(x)) for x in v]
        for v in columns.values()
    ]
    lines.extend(",".join(row) for row in zip(*cells))
    return "\n".join(lines) + "\n"


def _numbers(a: Any, what: str) -> np.ndarray:
    """``a`` as a real array; ``TypeError`` naming ``what`` unless real."""
    v = np.asarray(a)
    if v.dtype.kind not in "iuf":
        raise TypeError(f"{what} must be real numbers, not an array of dtype {v.dtype}")
    return v


#: The name under which rows of arrays reach the reader: line 2 is the
#: first row (line 1 is the header).
_ROWS = "rows as lines from 2"


def _modes_target(src: _ModesArg) -> Any:
    """A path for the library's reader, or ``(csv text, name)``."""
    if src is None or isinstance(src, (str, bytes, os.PathLike)):
        return None if src is None else os.fsdecode(src)
    if isinstance(src, Modes):
        keep = np.ones(len(src), dtype=bool)
        trans = src.trans_order
        if src.model == "ring":
            # A ring's modal table lists its flexural modes, order n with
            # transverse order 1 (the ring has one transverse shape).
            keep = src.branch == "flexural"
            trans = np.ones(len(src), dtype=np.int64)
        cols = {
            "circ_order": src.circ_order[keep],
            "trans_order": trans[keep],
            "freq_hz": src.freq_hz[keep],
            "loss_factor": src.loss_factor[keep],
        }
        return (_csv_text(cols, "measured_modes"), f"measured_modes (Modes, {_ROWS})")
    kind = type(src).__name__
    if not hasattr(src, "keys"):
        raise TypeError(
            "measured_modes must be a path, a pandas.DataFrame, a Modes or a mapping of "
            f"columns, not {kind}"
        )
    names = [str(c) for c in src.keys()]
    # `branch` is the column of a Modes table; anything else unknown is
    # refused, since a misspelt column would otherwise change the fit.
    unknown = [c for c in names if c not in _MODE_COLUMNS and c != "branch"]
    if unknown:
        raise ValueError(
            f"measured_modes has columns {unknown} that a modal table does not take; columns: "
            f"{', '.join(_MODE_COLUMNS)} (select them first, e.g. frame[[...]])"
        )
    cols: Dict[str, np.ndarray] = {}
    for c in _MODE_COLUMNS:
        if c not in names:
            continue
        a = _numbers(src[c], f"measured_modes column `{c}`")
        if c.endswith("_order") and a.dtype.kind == "f" and np.all(np.isfinite(a)) and np.all(a == np.round(a)):
            a = a.astype(np.int64)
        cols[c] = a
    return (_csv_text(cols, "measured_modes"), f"measured_modes ({kind}, {_ROWS})")


def _frf_target(src: _FrfArg) -> Any:
    """A path (with its UFF selection) for the library's reader, or
    ``(csv text, name)``."""
    if src is None or isinstance(src, (str, bytes, os.PathLike)):
        return None if src is None else os.fsdecode(src)
    if isinstance(src, MeasuredFrf):
        f, y, coh, kind = src.freq_hz, src.mobility, src.coherence, "MeasuredFrf"
    elif isinstance(src, tuple) and len(src) == 2:
        f, y, coh, kind = src[0], src[1], None, "tuple"
    elif hasattr(src, "keys"):
        keys = [str(k) for k in src.keys()]
        if "freq_hz" not in keys:
            raise ValueError(f"measured_frf needs a column `freq_hz` (Hz); it has {keys}")
        if "mobility" in keys:
            y = src["mobility"]
        elif "re" in keys and "im" in keys:
            y = _numbers(src["re"], "measured_frf column `re`") + 1j * _numbers(
                src["im"], "measured_frf column `im`"
            )
        else:
            raise ValueError(
                f"measured_frf needs a column `mobility`, or `re` and `im` (m/(N s)), beside `freq_hz`; it has {keys}"
            )
        f = src["freq_hz"]
        coh = src["coherence"] if "coherence" in keys else None
        kind = type(src).__name__
    else:
        raise TypeError(
            "measured_frf must be a path, a MeasuredFrf, a tuple (freq_hz, mobility) or a "
            f"mapping with freq_hz and mobility, not {type(src).__name__}"
        )
    fa = _numbers(f, "measured_frf freq_hz").astype(np.float64)
    ya = np.asarray(y)
    if ya.dtype.kind not in "iufc":
        raise TypeError(f"measured_frf mobility must be numbers, not an array of dtype {ya.dtype}")
    ya = ya.astype(np.complex128)
    cols = {"freq_hz": fa, "re": ya.real.copy(), "im": ya.imag.copy()}
    if coh is not None:
        cols["coherence"] = _numbers(coh, "measured_frf coherence").astype(np.float64)
    return (_csv_text(cols, "measured_frf"), f"measured_frf ({kind}, {_ROWS}).csv")


def read_modal_table(path: Union[str, bytes, "os.PathLike[str]", "os.PathLike[bytes]"]) -> Modes:
    """Read a measured modal table, as ``tiresweep fit --measured-modes`` does.

    Parameters
    ----------
    path : str or os.PathLike
        A CSV file with ``#`` comments and a header row: ``circ_order``,
        optional ``trans_order`` (default 1), ``freq_hz`` (Hz) and one
        damping column (``loss_factor``, ``loss_factor_pct``,
        ``damping_ratio`` or ``damping_ratio_pct``, read as the loss factor
        η = 2ζ).

    Returns
    -------
    Modes
        The rows in the file's order, ``model == "measured"``, ``branch``
        ``"-"``; loss factors (η), whatever the file's damping column.

    Raises
    ------
    FileNotFoundError
        No such file.
    ValueError
        A malformed file, with the message naming the line and column.
    """
    data = _native.read_modal_table(os.fsdecode(path))
    return Modes("measured", data)


def read_measured_frf(path: Union[str, bytes, "os.PathLike[str]", "os.PathLike[bytes]"]) -> MeasuredFrf:
    """Read a measured FRF as mobility, as ``--measured-frf`` does.

    Parameters
    ----------
    path : str or os.PathLike
        A CSV file (``freq_hz`` and ``re, im`` in m/(N s) or ``mag_db``
        in dB re 1 m/(N s) with ``phase_deg``, optional ``coherence``) or a
        UFF file of dataset 58 FRFs, with a selection ``FILE#K`` (the K-th
        dataset 58) or ``FILE@resp:dir,ref:dir`` where it holds several.
        Receptance and accelerance are converted to mobility.

    Returns
    -------
    MeasuredFrf
        Frequencies (Hz), mobility (m/(N s), e^{+iωt}) and coherence.

    Raises
    ------
    FileNotFoundError
        No such file.
    ValueError
        A malformed file or selection, with the message naming it.
    """
    d = _native.read_measured_frf(os.fsdecode(path))
    return MeasuredFrf(d["freq_hz"], d["mobility"], d["coherence"], d["source"])


# ---------------------------------------------------------------------------
# Batches


def mobility_batch(models: Sequence["_Model"], freq_hz: Any, **options: Any) -> np.ndarray:
    """The mobility of many parameter sets of one model at one frequency grid.

    A parameter study on one machine: the sets are spread over every core
    (rayon's threads; `RAYON_NUM_THREADS` sets their number), on the CPU
    in f64.

    Parameters
    ----------
    models : sequence of Ring, or sequence of Plate
        The parameter sets, all of one kind.
    freq_hz : array_like
        Frequencies, Hz (`>= 0`), one-dimensional or any shape.
    **options
        The options of [Ring.mobility][tiresweep.Ring.mobility] or
        [Plate.mobility][tiresweep.Plate.mobility] (`n_max`, `m_max`,
        `drive`, ...), the same for every set; `backend` and `precision`
        are not taken.

    Returns
    -------
    numpy.ndarray
        The mobilities, m/(N s), complex128 of shape
        `(len(models),) + freq_hz.shape`; row `i` equals
        `models[i].mobility(freq_hz, backend="cpu", **options)`.

    Raises
    ------
    ValueError
        A bad option, no model, or a set whose evaluation fails; the
        message starts with `parameter set i:` for set i.
    TypeError
        Models of two kinds, something that is not a model, or a
        `backend` or `precision` option.
    """
    ms = list(models)
    if not ms:
        raise ValueError("models must hold at least one Ring or Plate")
    kinds = {type(m) for m in ms}
    if len(kinds) != 1 or not issubclass(next(iter(kinds)), _Model):
        names = ", ".join(sorted(k.__name__ for k in kinds))
        raise TypeError(f"models must all be Ring or all be Plate, not {names}")
    for bad in ("backend", "precision"):
        if bad in options:
            raise TypeError(f"mobility_batch runs on the CPU and takes no {bad}=")
    model_cls = next(iter(kinds))
    taken = set(inspect.signature(model_cls.mobility).parameters) - {"self", "freq_hz", "backend", "precision"}
    unknown = sorted(set(options) - taken)
    if unknown:
        raise TypeError(
            f"mobility_batch got options {unknown} that {model_cls.__name__}.mobility does not take "
            f"(it takes {', '.join(sorted(taken))})"
        )
    # The options once, on the first set: an error there is the options'
    # own, not one set's.
    ms[0].describe(**options)
    f = _real_array(freq_hz, "freq_hz")
    kind = ms[0]._kind
    y = _native.mobility_batch([m._config for m in ms], kind, f.reshape(-1), _opts(**options))
    return y.reshape((len(ms),) + f.shape)


# ---------------------------------------------------------------------------
# Odds and ends


def default_toml() -> str:
    """The default parameter file: the reference tire, units in comments.

    The text the command line prints with `tiresweep params`: every table
    (`[ring]`, `[plate]`, `[sweep]`, `[truncation]`, `[points]`) with every
    key at its reference value (the optional points commented out) and its
    unit and meaning in a comment. Every key is optional, a missing key
    keeping the value shown, and unknown keys are refused; such a file,
    edited, is a parameter file for [Ring][tiresweep.Ring] and
    [Plate][tiresweep.Plate].

    Returns
    -------
    str
        The parameter file (TOML), SI units.

    Examples
    --------
    >>> print(tiresweep.default_toml().splitlines()[5])
    a_m = 0.265                   # mean belt radius, m
    """
    return _native.default_toml()


def backend_info(backend: str = "auto", precision: str = "f32") -> str:
    """What a `backend`/`precision` pair runs on, in words.

    `"cpu-f64 (rayon, ...)"` or `"gpu-f32 on <adapter> (...)"`: the backend
    the models' methods and [modal_sum][tiresweep.modal_sum] would use with
    these arguments (`"auto"` shows whether a hardware GPU adapter is
    taken).

    Parameters
    ----------
    backend : {"auto", "cpu", "gpu"}, default "auto"
        `"auto"`, a hardware GPU adapter when there is one, else the CPU;
        `"cpu"`, the f64 reference; `"gpu"`, any adapter, software ones
        included.
    precision : {"f32", "f64"}, default "f32"
        The GPU's arithmetic (`"f64"` needs the adapter's `SHADER_F64`); the
        CPU always runs f64.

    Returns
    -------
    str
        The backend, its precision and, for the GPU, the adapter.

    Raises
    ------
    ValueError
        A `backend` or `precision` that is not one of those above.
    GpuError
        `backend="gpu"` without an adapter, `precision="f64"` on an adapter
        without `SHADER_F64`, or a device error.

    Notes
    -----
    This opens the GPU if needed: GPU backends are opened once per process
    and kept.

    Examples
    --------
    >>> tiresweep.backend_info("cpu")  # on a 16-core machine
    'cpu-f64 (rayon, 16 threads, modal sums portable, closed forms avx2)'
    """
    return _native.backend_info(backend, precision)


def gpu_available(precision: str = "f32") -> bool:
    """Whether a GPU adapter of any kind, software ones included, runs `precision`.

    What `backend="gpu"` needs; never raises for a missing adapter.

    Parameters
    ----------
    precision : {"f32", "f64"}, default "f32"
        The GPU's arithmetic asked for (`"f64"` needs the adapter's
        `SHADER_F64`).

    Returns
    -------
    bool
        True when an adapter opens with this precision.

    Raises
    ------
    ValueError
        A `precision` that is not `"f32"` or `"f64"`.

    Notes
    -----
    This opens the GPU: GPU backends are opened once per process and kept.
    """
    return _native.gpu_available(precision)


def __dir__() -> List[str]:
    """The public names and the type aliases of the signatures (not the
    modules and typing helpers imported)."""
    return sorted(__all__ + ["Params", "Backend", "Precision"])


del math
