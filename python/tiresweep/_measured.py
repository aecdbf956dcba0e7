"""Measured data: the measured FRF, the readers of modal tables and FRF
files, and the conversion of in-memory tables (frames, mappings, `Modes`,
`MeasuredFrf`) to the text the library's readers take."""

from __future__ import annotations

import os
from typing import Any, Dict, Mapping, Optional, Tuple, Union

import numpy as np

from . import _tiresweep as _native
from ._args import _complex_array, _real_array, _pandas
from ._docs import fill, public
from ._results import Modes


@public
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

    @fill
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
        {{raises.pandas}}
        """
        pd = _pandas("MeasuredFrf.to_pandas")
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


@public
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
    {{raises.no_file}}
    ValueError
        A malformed file, with the message naming the line and column.
    """
    data = _native.read_modal_table(os.fsdecode(path))
    return Modes("measured", data)


@public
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
    {{raises.no_file}}
    ValueError
        A malformed file or selection, with the message naming it.
    """
    d = _native.read_measured_frf(os.fsdecode(path))
    return MeasuredFrf(d["freq_hz"], d["mobility"], d["coherence"], d["source"])
