"""tiresweep: radial mobility of a car tire, m/(N s), from Python.

Two analytical models of the tire, both reduced to a modal sum
(docs/model.md §1)::

    Y(ω) = iω Σ_r R_r / (Λ_r − ω²)        [m/(N s)],  time dependence e^{+iωt}

with complex poles ``Λ_r = ω_r² (1 + iη_r)`` in rad²/s² and complex
residues ``R_r`` in 1/kg:

* :class:`Ring`, a 2D ring on an elastic foundation (valid up to ~400 Hz);
* :class:`Plate`, a 3D orthotropic plate under tension on a Winkler
  foundation (valid over the whole band).

Every number comes from the Rust library (the same code as the
``tiresweep`` command line): this package converts arguments and results.
Arrays go in and out as numpy arrays: float64 for frequencies (Hz) and
angular frequencies (rad/s), complex128 for mobilities, poles and
residues. Long calls release the GIL and can be interrupted with Ctrl-C.

Quick start::

    >>> import tiresweep
    >>> tiresweep.Plate().mobility([100, 500, 1000])
    array([...])                                # complex128, m/(N s)

Errors: bad parameters and inputs raise ``ValueError`` with the library's
message, which names the parameter (``parameter `plate.rho_h_kg_m2` = -1:
must be a finite number > 0``); problems too large for this machine's
memory raise ``MemoryError``; a missing or failing GPU raises
:class:`GpuError` (a ``RuntimeError``); arrays of the wrong kind raise
``TypeError``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping as _MappingABC
from typing import Any, Dict, Iterable, List, Literal, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _tiresweep as _native
from ._tiresweep import GpuError, __version__

__all__ = [
    "Ring",
    "Plate",
    "Modes",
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

#: Nominal octave-band centre frequencies of the truncation study, Hz.
OCTAVES_HZ: Tuple[float, ...] = tuple(_native.OCTAVES_HZ)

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


def _opts(**kw: Any) -> Dict[str, Any]:
    return {k: _order(v) for k, v in kw.items() if v is not None}


# ---------------------------------------------------------------------------
# Results


class Modes:
    """Natural frequencies and modal loss factors of one model.

    Columns (numpy arrays of equal length, sorted by frequency within each
    model): ``circ_order`` (int64: n for the ring, m for the plate),
    ``trans_order`` (int64: 0 for the ring, n for the plate), ``branch``
    (str: ``flexural``, ``extensional``, ``rotation``, ``breathing`` for
    the ring, ``-`` for the plate), ``freq_hz`` (float64, Hz:
    ``sqrt(Re Λ)/2π``) and ``loss_factor`` (float64: ``Im Λ / Re Λ``).

    ``modes["freq_hz"]`` gives a column, ``len(modes)`` the number of rows,
    :meth:`to_records` a numpy structured array and :meth:`to_pandas` a
    ``pandas.DataFrame`` (pandas is needed for that one only).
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
        """The table as a numpy structured array, one record per mode."""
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
        """The table as a ``pandas.DataFrame`` (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Modes.to_pandas needs pandas (pip install pandas)") from e
        return pd.DataFrame({c: getattr(self, c) for c in self.columns})

    def __repr__(self) -> str:
        head = ", ".join(f"{f:.1f}" for f in self.freq_hz[:6])
        more = ", ..." if len(self) > 6 else ""
        return f"Modes({self.model}, {len(self)} modes, freq_hz=[{head}{more}])"


class LineMap:
    """A line map: the mobility along the circumference at every bin.

    Attributes: ``y`` (complex128 ``[bins, nx]``, m/(N s)) at
    ``(freq_hz[b], position[j])``; ``k`` (complex128 ``[bins, nx]``), its
    circumferential transform ``K_q = (1/nx) Σ_j Y_j e^{−2πi q j/nx}``, q
    from ``−nx/2`` (fftshifted); ``freq_hz`` (``[bins]``, Hz);
    ``position`` (``[nx]``: x in m for the plate, θ in rad for the ring);
    ``wavenumber`` (``[nx]``: k in rad/m for the plate, the order n for the
    ring); ``truncation`` (words). ``x_m``/``k_rad_m`` (plate) and
    ``theta_rad``/``order`` (ring) name the same arrays as the ``.npy``
    files of ``tiresweep map line`` do.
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

    Attributes: ``y`` (complex128 ``[freqs, ny, nx]``, m/(N s)) at
    ``(freq_hz[f], y_m[l], x_m[j])``; ``freq_hz`` (Hz), ``x_m`` (``[nx]``,
    ``j l_x / nx``), ``y_m`` (``[ny]``, edge to edge), all float64.
    """

    def __init__(self, data: Dict[str, Any]):
        self.y: np.ndarray = data["y"]
        self.freq_hz: np.ndarray = data["freq_hz"]
        self.x_m: np.ndarray = data["x_m"]
        self.y_m: np.ndarray = data["y_m"]

    def __repr__(self) -> str:
        return f"SurfaceMap(y{self.y.shape})"


class TruncationStudy:
    """Every truncation (M_i, N_j) of a grid, and its error against the
    exact answer.

    Axes: ``m`` (``[I]``, M_i), ``n`` (``[J]``, N_j), ``freq_hz``
    (``[bins]``). Arrays: ``y`` (complex128 ``[I, J, bins]``, m/(N s)),
    ``statics`` (``[I, J]``, m/N: ``Σ R/Λ`` of each truncation),
    ``reference`` (``[bins]``: exact in m with transverse orders
    ``1..reference_n_max``), ``reference_statics`` (m/N),
    ``reference_est_rms_db`` (the reference's own estimated error, dB) and
    ``target_db`` (1 % of the smallest error in the table); level errors
    ``20 log10 |Y_MN| − 20 log10 |Y_ref|`` in dB: ``max_db``, ``rms_db``
    (``[I, J]``), ``octave_rms_db`` (``[I, J, 8]``, NaN where a band holds
    no bin; bands ``octaves_hz``), and with the static residual
    ``max_db_residual``, ``rms_db_residual``. :meth:`to_pandas` gives the
    rows of ``truncation.csv``.
    """

    def __init__(self, data: Dict[str, Any]):
        for k, v in data.items():
            setattr(self, k, v)

    def to_pandas(self):
        """The rows of ``truncation.csv`` as a ``pandas.DataFrame`` (needs pandas)."""
        import pandas as pd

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
    """The result of :meth:`Ring.fit` / :meth:`Plate.fit` (model updating,
    ``tiresweep fit``, docs/model.md §8), one model's.

    By parameter-file key of each free parameter (dicts, in the fit's
    order ``free``): ``params`` (fitted values), ``start``, ``se``
    (standard errors in the parameter's unit), ``rel_se``, ``ci95`` (95 %
    intervals ``(lower, upper)``, clipped to the bounds), ``bounds``,
    ``units``, ``verdict`` (``"identified"``, ``"poorly determined"`` or
    ``"not identified"``, by the rule stated in ``rule``), ``reason`` (why,
    in words), ``identified`` (bool: the verdict is ``"identified"``) and
    ``flags`` (a value on a bound, a correlation beyond ±0.99). ``ci95`` is
    the Wald interval. Where profiles were computed (``profiled``):
    ``profile_ci95`` (the 95 % profile-likelihood interval),
    ``profile_limits`` (what sets each end, ``"data"`` or ``"bound"``),
    ``profile_points`` (an ``(n, 2)`` array of value and cost rise) and
    ``profile_threshold`` (the cost rise at the interval's ends); each
    ``None`` where not. ``warnings`` (list of str): everything a reader must know,
    as ``fit.txt`` lists it; ``combinations``: ``(text, value, rel_se)`` of
    the combinations the data pin down.

    ``modes``: per measured mode, numpy arrays ``circ_order``,
    ``trans_order``, ``measured_freq_hz``, ``measured_loss_factor``,
    ``start_freq_hz``, ``start_loss_factor``, ``freq_hz`` and
    ``loss_factor`` (fitted), and the residuals ``df_hz``, ``df_pct``
    (percent) and ``deta_pts`` (percentage points); ``mode_errors``:
    ``(rms_df_pct, max_df_pct, rms_deta_pts, max_deta_pts)``. ``frf``:
    ``None`` without a measured FRF, else a dict of arrays ``freq_hz``,
    ``measured``, ``start``, ``fitted``, ``weights``, ``level_error_db``,
    ``phase_error_deg``.

    ``cost`` and ``start_cost`` (sums of squared scaled residuals),
    ``residuals``, ``dof``, ``noise_factor``, ``noise_estimated``, ``t95``,
    ``runs`` (LM runs), ``seconds``, ``corr`` (correlation matrix of the
    free parameters, fit scales) and ``model``: the fitted model, a new
    :class:`Ring` or :class:`Plate` (the rest of the parameter set as
    the model that was fitted).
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
        """This model's parameters (the ``[ring]`` or ``[plate]`` table), a new dict."""
        return self._config.params(self._kind)

    @property
    def source(self) -> str:
        """Where the parameters came from."""
        return self._config.source

    def to_toml(self) -> str:
        """The whole parameter set as a parameter file (TOML)."""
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

        Model updating as ``tiresweep fit --model ring|plate`` does it,
        starting from this model's values, within the bounds of the
        parameter file's ``[fit.bounds]`` (see *Model › Model updating* in
        the documentation).

        Parameters
        ----------
        measured_modes : path, pandas.DataFrame, Modes or mapping, optional
            A modal table: the path of a CSV file, or its columns as a
            ``pandas.DataFrame``, a :class:`Modes` (from
            :func:`read_modal_table`) or a mapping of column name to array.
            Columns: ``circ_order``, optional ``trans_order``, ``freq_hz``
            (Hz) and one damping column, ``loss_factor``,
            ``loss_factor_pct``, ``damping_ratio`` or ``damping_ratio_pct``;
            other columns of a frame are ignored. For the ring a row is the
            flexural mode of order n. Arrays are read by the same reader as
            the file, so a frame fits exactly like the CSV it came from.
        measured_frf : path, MeasuredFrf, tuple or mapping, optional
            A measured FRF: a path as ``--measured-frf`` takes it (CSV or
            UFF 58, with a UFF selection ``FILE#K`` or
            ``FILE@resp:dir,ref:dir``), a :class:`MeasuredFrf` (from
            :func:`read_measured_frf`), a tuple ``(freq_hz, mobility)`` or a
            mapping with ``freq_hz``, ``mobility`` and optionally
            ``coherence``. Mobility in m/(N s), time dependence e^{+iωt}.
        free : str or iterable of str, optional
            The free parameters by their parameter-file keys (a list, or
            one comma-separated string). Default: the command line's set
            for the model and the target.
        fmin_hz, fmax_hz : float, optional
            The FRF band fitted, Hz (default: the bins above 0 Hz). Only
            with ``measured_frf``.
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
            residuals and the fitted model (``result.model``).

        Raises
        ------
        FileNotFoundError
            A file that does not exist.
        ValueError
            A bad target, key or bound, with the library's message naming
            it.

        Notes
        -----
        The GIL is released while the fit runs.
        """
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

    def _mobility(self, freq_hz: Any, opts: Dict[str, Any], backend: str, precision: str) -> np.ndarray:
        f = _real_array(freq_hz, "freq_hz")
        y = self._config.mobility(self._kind, f.reshape(-1), opts, backend, precision)
        return y.reshape(f.shape)


class Ring(_Model):
    """The 2D ring on an elastic foundation (docs/model.md §3).

    ``params``: ``None`` (the reference tire of docs/model.md §4), a dict of
    ring parameters replacing the reference's (``{"p0_pa": 2.2e5}``; keys
    as in the ``[ring]`` table of ``tiresweep params``), or the path of a
    parameter file (TOML; its ``[truncation]`` and ``[points]`` give the
    defaults of the ring's options). Unknown keys and bad values raise
    ``ValueError`` naming the parameter; an unstable ring is refused.

    Options of the methods (each defaults to the parameter file's value,
    else the reference's): ``n_max`` (wavenumbers n = 0..n_max, two
    branches each, default 100; ``math.inf`` or ``"inf"``: every n, summed
    in closed form, on the CPU in f64), ``pressure`` (``"prestress"``, the
    source's, or ``"follower"``), ``drive_deg`` (force angle θ*, degrees,
    default 270) and ``resp_deg`` (response angle, default the drive's).
    """

    _kind = "ring"

    def modes(
        self,
        fmax_hz: Optional[float] = None,
        *,
        n_max: Union[int, float, str, None] = None,
        pressure: Optional[str] = None,
    ) -> Modes:
        """Both branches of every n = 0..n_max with natural frequency up to
        ``fmax_hz`` (default: the parameter file's ``sweep.fmax_hz``, 2000 Hz),
        sorted by frequency, as ``tiresweep modes`` lists them."""
        return Modes("ring", self._config.modes("ring", fmax_hz, _opts(n_max=n_max, pressure=pressure)))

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
    ) -> np.ndarray:
        """Radial mobility ``Y = v/F`` in m/(N s) at ``freq_hz`` (Hz, any shape).

        Returns complex128 of ``freq_hz``'s shape. ``backend``: ``"auto"``
        (a hardware GPU adapter when there is one, else the CPU), ``"cpu"``
        (the f64 reference) or ``"gpu"`` (any adapter, software ones
        included; :class:`GpuError` without one). ``precision``: the GPU's
        arithmetic, ``"f32"`` (compensated) or ``"f64"`` (needs the adapter's
        SHADER_F64); the CPU always runs f64. With ``n_max=inf`` the closed
        form runs on the CPU (``backend="gpu"`` is refused).
        """
        opts = _opts(n_max=n_max, pressure=pressure, drive_deg=drive_deg, resp_deg=resp_deg)
        return self._mobility(freq_hz, opts, backend, precision)

    def modal_set(
        self,
        *,
        n_max: Union[int, str, None] = None,
        pressure: Optional[str] = None,
        drive_deg: Optional[float] = None,
        resp_deg: Optional[float] = None,
    ) -> Tuple[np.ndarray, np.ndarray]:
        """``(poles, residues)``, complex128, two terms per n = 0..n_max
        (lower branch first): ``Λ_r`` in rad²/s², ``R_r`` in 1/kg, so that
        ``modal_mobility(poles, residues, ω)`` is :meth:`mobility`."""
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
        """The mobility over θ_j = 2π j / nx for every frequency (1-D
        ``freq_hz``), and its transform over the order n, as
        ``tiresweep map line --model ring``. On the GPU the grouped sums run
        in f32 only."""
        f = _real_array(freq_hz, "freq_hz").reshape(-1)
        opts = _opts(n_max=n_max, pressure=pressure, drive_deg=drive_deg)
        return LineMap("ring", self._config.line_map("ring", f, None, nx, opts, backend, precision))

    def describe(self, **options: Any) -> Dict[str, str]:
        """The metadata of the problem a call with ``options`` builds
        (model, truncation, drive, response, parameters), as the CSV files'
        ``#`` lines hold them."""
        return dict(self._config.describe("ring", _opts(**options)))


class Plate(_Model):
    """The 3D orthotropic plate under tension on a Winkler foundation
    (docs/model.md §2).

    ``params``: ``None`` (the reference tire), a dict of plate parameters
    replacing the reference's (``{"rho_h_kg_m2": 12.0}``; keys as in the
    ``[plate]`` table of ``tiresweep params``) or the path of a parameter
    file (TOML). Unknown keys and bad values raise ``ValueError`` naming the
    parameter.

    Options of the methods (each defaults to the parameter file's value,
    else the reference's): ``m_max`` (circumferential orders m = 0..m_max,
    default 1000; ``math.inf`` or ``"inf"``: every m, summed in closed form
    on the CPU in f64), ``n_max`` (transverse orders n = 1..n_max, default
    40), ``basis`` (``"full"``, cos + sin, or ``"cos"``, the source's
    family), ``drive`` (force point ``(x_m, y_m)``, default ``(0, l_y/2)``)
    and ``resp`` (response point, default the drive).
    """

    _kind = "plate"

    def modes(
        self,
        fmax_hz: Optional[float] = None,
        *,
        m_max: Union[int, float, str, None] = None,
        n_max: Optional[int] = None,
    ) -> Modes:
        """Every (m, n) of the truncation with natural frequency up to
        ``fmax_hz`` (default 2000 Hz), sorted by frequency, as ``tiresweep
        modes`` lists them (``m_max=inf``: every m)."""
        return Modes("plate", self._config.modes("plate", fmax_hz, _opts(m_max=m_max, n_max=n_max)))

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
    ) -> np.ndarray:
        """Radial point or transfer mobility ``Y = v/F`` in m/(N s) at
        ``freq_hz`` (Hz, any shape); complex128 of ``freq_hz``'s shape.

        ``backend`` and ``precision`` as for :meth:`Ring.mobility`; with
        ``m_max=inf`` the closed form runs on the CPU in f64. With
        ``m_max=inf`` and ``n_max=inf`` the transverse orders are summed until
        the estimated tail is below ``n_tol`` (default 1e-6) of each bin's
        condition scale ``omega sum_n |term_n|``.
        """
        opts = _opts(m_max=m_max, n_max=n_max, basis=basis, drive=drive, resp=resp, n_tol=n_tol)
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
        """``(poles, residues)``, complex128, ``(m_max + 1) n_max`` terms,
        n-major (term ``(n − 1)(m_max + 1) + m``): ``Λ_mn`` in rad²/s², ``R_mn``
        in 1/kg."""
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
        """The mobility along x_j = j l_x / nx at transverse position ``y_m``
        (default the belt centre) for every frequency (1-D ``freq_hz``), and
        its wavenumber transform, as ``tiresweep map line``."""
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
        """The operating deflection shapes over the tread, ``[freqs, ny,
        nx]``, as ``tiresweep map surface`` (each frequency once)."""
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
        """Every truncation (M, N) for M in ``m`` and N in ``n`` (sorted,
        deduplicated) in one pass over the modes of the largest, with its
        level errors against the exact answer, as ``tiresweep truncation``.
        On the GPU the grouped sums run in f32 only."""
        f = _real_array(freq_hz, "freq_hz").reshape(-1)
        ms = [int(v) for v in m]
        ns = [int(v) for v in n]
        opts = _opts(basis=basis, drive=drive, resp=resp)
        return TruncationStudy(self._config.truncation(f, ms, ns, opts, backend, precision))

    def describe(self, **options: Any) -> Dict[str, str]:
        """The metadata of the problem a call with ``options`` builds."""
        return dict(self._config.describe("plate", _opts(**options)))

    def infinite_mobility(self, freq_hz: Any, *, damped: bool = False) -> np.ndarray:
        """The point mobility of the infinite plate with these parameters
        (docs/model.md §2.1), m/(N s), complex128 of ``freq_hz``'s shape: the
        level the finite plate tends to at high frequency. Undamped, it is
        NaN below the foundation's cut-on ``sqrt(s/ρh)`` where it is not
        defined; ``damped=True`` uses the loss factors."""
        f = _real_array(freq_hz, "freq_hz")
        return self._config.infinite_plate(f.reshape(-1), damped).reshape(f.shape)

    def infinite_bending_level(self) -> float:
        """The infinite plate's mobility in pure bending (no tension, no
        foundation), m/(N s), independent of frequency."""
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
    """The modal sum ``H(ω) = Σ_r R_r / (Λ_r − ω²)`` of any modal set.

    Convention (docs/model.md §1): poles ``Λ_r`` in the ω² plane, rad²/s²
    (``Λ_r = ω_r² (1 + iη_r)``, ``Re Λ_r = ω_r²``, ``Im Λ_r = η_r ω_r²``;
    hysteretic damping, time dependence e^{+iωt}); residues ``R_r`` (for a
    receptance in m/N, 1/kg: the product of mass-normalised mode shapes at
    response and drive); ``omega`` angular frequencies in rad/s (any shape,
    each ``>= 0``). The result, complex128 of ``omega``'s shape, is the
    receptance (m/N); :func:`modal_mobility` multiplies it by ``iω``.

    The set runs on the engine the models use, with its chunking, accuracy
    and checks: ``backend`` ``"auto"``, ``"cpu"`` (f64) or ``"gpu"``
    (``precision`` ``"f32"`` or ``"f64"``); every term must be finite
    (``ValueError`` naming the term), a pole ``Λ = 0`` with ``ω = 0`` is
    refused (infinite), and a result that is not finite is an error naming
    the bin. Internally the engine evaluates ``iω Σ`` and this divides by
    ``iω``; at ``ω = 0`` the sum is ``Σ R_r / Λ_r``, in f64 on the CPU.

    Poles and residues from experimental modal analysis (s-plane poles
    ``s_r`` with their conjugates) convert with :func:`ema_to_modal`.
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
    """The mobility ``Y(ω) = iω Σ_r R_r / (Λ_r − ω²)`` in m/(N s) of any
    modal set: :func:`modal_sum` times ``iω`` (the engine's own product)."""
    return _modal(poles, residues, omega, backend, precision, True)


def _modal(poles, residues, omega, backend, precision, times_i_omega):
    p = _complex_array(poles, "poles")
    r = _complex_array(residues, "residues")
    w = _real_array(omega, "omega")
    y = _native.modal_sum(p, r, w.reshape(-1), backend, precision, times_i_omega)
    return y.reshape(w.shape)


def ema_to_modal(s: Any, residues: Any, *, frf: str = "receptance") -> Tuple[np.ndarray, np.ndarray]:
    """Converts s-plane poles and residues of experimental modal analysis
    into the ω²-plane form of :func:`modal_sum`.

    EMA tools describe a receptance (displacement over force, e^{+iωt},
    ``s = iω``) as pairs of conjugate poles::

        H(ω) = Σ_r [ A_r / (iω − s_r) + A_r* / (iω − s_r*) ],   s_r = −σ_r + iω_dr

    Pass one pole of each pair, the one with ``Im s_r > 0`` (rad/s), and its
    residue ``A_r``; the conjugates are implied. ``frf="mobility"`` takes
    residues ``B_r = s_r A_r`` of a mobility fit instead, ``"accelerance"``
    residues ``s_r² A_r`` (the constant terms those forms add are dropped).

    Returns ``(poles, residues)`` with ``Λ_r = −s_r²`` and ``R_r = 2 s_r A_r``.
    The identity behind it, exact for every ω::

        R_r / (Λ_r − ω²) = A_r / (iω − s_r) − A_r / (iω + s_r)

    so each term keeps the resonant half of the pair exactly and replaces
    the non-resonant conjugate ``A_r*/(iω − s_r*)`` by ``−A_r/(iω + s_r)``,
    its mirror: the two are equal for undamped modes with imaginary
    residues (real modes, ``A_r = −i φ_r(x) φ_r(x0) / (2 ω_r)``), and differ
    by O(ζ_r) off resonance otherwise. ``Λ_r = ω_dr² − σ_r² + 2iσ_rω_dr``:
    natural frequency ``|s_r|`` within O(ζ²), loss factor ``η_r ≈ 2ζ_r``
    (viscous damping becomes hysteretic at the resonance).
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
    """The inverse of :func:`ema_to_modal` (receptance residues):
    ``s_r = i √Λ_r`` (the root with ``Im s_r > 0``) and ``A_r = R_r / (2 s_r)``."""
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
    """Modal identification from measured FRFs around the circumference,
    as ``tiresweep identify`` does it (docs/model.md §11): poles by PolyMAX
    over model orders 1..``max_model_order``, the stable ones chosen from
    the stabilisation diagram (or those nearest ``poles_hz``), refined by
    output error (``refine``), residues and shapes by LSFD with lower and
    upper residual terms, and each shape's circumferential order from the
    response angles, with doublets paired.

    ``freq_hz``: the frequency grid, Hz, strictly increasing, ``>= 0``.
    ``frf``: mobilities in m/(N s), time dependence e^{+iωt} (complex), of
    shape ``(n_resp, n_bins)`` (one reference) or ``(n_resp, n_ref,
    n_bins)``, ``n_bins = len(freq_hz)``. ``angles_deg``: the angle of each
    response around the circumference, degrees (as the ring's
    ``resp_deg``), one per response, distinct modulo 360; 3 or more.

    ``fmin_hz``/``fmax_hz``: the band, Hz (default: the first bin above
    0 Hz to the last); it needs ``2 (max_model_order + 1)`` bins or more.
    Stability between successive model orders: frequency within
    ``freq_tol`` (relative), loss factor within ``damp_tol`` (relative),
    MAC above ``mac_min``. A pole stable at ``min_stable`` orders or more
    (default: a quarter of ``max_model_order``, rounded up) is a mode.
    ``poles_hz``: approximate natural frequencies, Hz, in place of the
    automatic choice (the pole nearest each, within 5 %).
    ``max_circ_order``: highest circumferential order of the projection
    (default: all the angles resolve, ``(J − 1) // 2`` for J angles).
    ``doublet_window``: two modes of one order closer than this (relative)
    are a doublet.

    Returns a dict:

    * ``table``: dict of numpy arrays, one row per mode by frequency
      (``pandas.DataFrame(result["table"])``): ``mode`` (row index, 0-based),
      ``circ_order`` (n), ``freq_hz`` (Hz, ``√Re Λ / 2π``, ``Λ = −s²``),
      ``loss_factor`` (``Im Λ / Re Λ``, hysteretic), ``viscous_freq_hz`` (Hz,
      ``|s| / 2π``), ``damping_ratio`` (``−Re s / |s|``, viscous),
      ``order_share`` (share of the labelled order in the shape, 0 to 1),
      ``ellipticity`` (0 standing wave, 1 travelling), ``orientation_deg``
      (φ₀ of ``cos n(φ − φ₀)``, degrees), ``stable_orders`` (model orders at
      which the pole is stable), ``from_model_order``, ``doublet_with`` (row
      of its doublet partner, -1 if none) and ``in_table`` (bool: the mode
      goes into the modal table that ``fit(measured_modes=...)`` reads, an
      order share of 0.5 or more and at most two modes per order);
    * ``shapes``: complex128 ``(n_modes, n_resp)``, residues in 1/kg of the
      best-driven reference direction;
    * ``shares``: ``(n_modes, circ_max + 1)``, the share of every order
      0..``circ_max``;
    * ``fit_error``: relative rms error of the LSFD fit over the band, per
      FRF (``n_resp * n_ref``, response-major);
    * ``synthesised``: complex128 ``(n_resp * n_ref, n_band_bins)``, the
      fitted FRFs, m/(N s), at ``band_freq_hz`` (Hz, the bins of the band);
    * ``band_hz`` (the band's first and last bin, Hz), ``circ_max``,
      ``notes`` (list of str: unresolved doublets, orders at the resolution
      limit), ``choice`` (str: how the poles were chosen).

    Bad arguments raise ``ValueError`` naming the keyword; FRFs in which no
    pole is stable raise ``ValueError`` too. Runs with the GIL released.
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

    Returned by :func:`read_measured_frf`; :meth:`Ring.fit` and
    :meth:`Plate.fit` take it as ``measured_frf``.

    Attributes
    ----------
    freq_hz : numpy.ndarray
        Frequencies, Hz, float64, strictly increasing, ``>= 0``.
    mobility : numpy.ndarray
        Mobility, m/(N s), complex128, time dependence e^{+iωt} (receptance
        and accelerance files are converted).
    coherence : numpy.ndarray or None
        Coherence per bin (0 to 1), where the file holds one.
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
        self.freq_hz: np.ndarray = _real_array(freq_hz, "freq_hz").reshape(-1)
        self.mobility: np.ndarray = _complex_array(mobility, "mobility")
        self.coherence: Optional[np.ndarray] = (
            None if coherence is None else _real_array(coherence, "coherence").reshape(-1)
        )
        self.source = source

    def __len__(self) -> int:
        return len(self.freq_hz)

    def to_pandas(self) -> Any:
        """The FRF as a ``pandas.DataFrame`` with columns ``freq_hz``,
        ``re``, ``im`` (m/(N s)) and, where present, ``coherence``."""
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


def _csv_text(columns: Dict[str, np.ndarray]) -> str:
    """CSV text of equal-length columns; floats in shortest round-trip
    form (the reader gets exactly the values given)."""
    names = list(columns)
    n = {len(v) for v in columns.values()}
    if len(n) > 1:
        lengths = ", ".join(f"{k}: {len(v)}" for k, v in columns.items())
        raise ValueError(f"the columns must be of one length ({lengths})")
    lines = [",".join(names)]
    cells = [
        [str(int(x)) if v.dtype.kind in "iub" else repr(float(x)) for x in v]
        for v in columns.values()
    ]
    lines.extend(",".join(row) for row in zip(*cells))
    return "\n".join(lines) + "\n"


def _modes_target(src: _ModesArg) -> Any:
    """A path for the library's reader, or ``(csv text, name)``."""
    if src is None or isinstance(src, (str, os.PathLike)):
        return None if src is None else os.fspath(src)
    if isinstance(src, Modes):
        cols = {c: getattr(src, c) for c in ("circ_order", "trans_order", "freq_hz", "loss_factor")}
        return (_csv_text(cols), "measured_modes (Modes)")
    kind = type(src).__name__
    if not hasattr(src, "keys"):
        raise TypeError(
            "measured_modes must be a path, a pandas.DataFrame, a Modes or a mapping of "
            f"columns, not {kind}"
        )
    known = [c for c in _MODE_COLUMNS if c in src.keys()]
    cols = {}
    for c in known:
        a = np.asarray(src[c])
        if a.dtype.kind not in "iuf":
            raise TypeError(f"measured_modes column {c!r} must be numbers, not {a.dtype}")
        cols[c] = a.reshape(-1)
    return (_csv_text(cols), f"measured_modes ({kind})")


def _frf_target(src: _FrfArg) -> Any:
    """A path (with its UFF selection) for the library's reader, or
    ``(csv text, name)``."""
    if src is None or isinstance(src, (str, os.PathLike)):
        return None if src is None else os.fspath(src)
    if isinstance(src, MeasuredFrf):
        f, y, coh, kind = src.freq_hz, src.mobility, src.coherence, "MeasuredFrf"
    elif isinstance(src, tuple) and len(src) == 2:
        f, y, coh, kind = src[0], src[1], None, "tuple"
    elif hasattr(src, "keys") and "freq_hz" in src.keys():
        if "mobility" in src.keys():
            y = src["mobility"]
        elif "re" in src.keys() and "im" in src.keys():
            y = np.asarray(src["re"]) + 1j * np.asarray(src["im"])
        else:
            raise ValueError("measured_frf needs a column `mobility`, or `re` and `im`, beside `freq_hz`")
        f = src["freq_hz"]
        coh = src["coherence"] if "coherence" in src.keys() else None
        kind = type(src).__name__
    else:
        raise TypeError(
            "measured_frf must be a path, a MeasuredFrf, a tuple (freq_hz, mobility) or a "
            f"mapping with freq_hz and mobility, not {type(src).__name__}"
        )
    fa = _real_array(f, "measured_frf freq_hz").reshape(-1)
    ya = _complex_array(np.asarray(y).reshape(-1), "measured_frf mobility")
    cols = {"freq_hz": fa, "re": ya.real.copy(), "im": ya.imag.copy()}
    if coh is not None:
        cols["coherence"] = _real_array(coh, "measured_frf coherence").reshape(-1)
    return (_csv_text(cols), f"measured_frf ({kind}).csv")


def read_modal_table(path: Union[str, "os.PathLike[str]"]) -> Modes:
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
    data = _native.read_modal_table(os.fspath(path))
    return Modes("measured", data)


def read_measured_frf(path: Union[str, "os.PathLike[str]"]) -> MeasuredFrf:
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
    d = _native.read_measured_frf(os.fspath(path))
    return MeasuredFrf(d["freq_hz"], d["mobility"], d["coherence"], d["source"])


# ---------------------------------------------------------------------------
# Batches


def mobility_batch(models: Sequence["_Model"], freq_hz: Any, **options: Any) -> np.ndarray:
    """The mobility of many parameter sets of one model at one frequency grid.

    A parameter study on one machine: the sets are spread over every core
    (rayon's threads; ``RAYON_NUM_THREADS`` sets their number), on the CPU
    in f64.

    Parameters
    ----------
    models : sequence of Ring, or sequence of Plate
        The parameter sets, all of one kind.
    freq_hz : array_like
        Frequencies, Hz (``>= 0``), one-dimensional or any shape.
    **options
        The options of :meth:`Ring.mobility` or :meth:`Plate.mobility`
        (``n_max``, ``m_max``, ``drive``, ...), the same for every set;
        ``backend`` and ``precision`` are not taken.

    Returns
    -------
    numpy.ndarray
        complex128 of shape ``(len(models),) + freq_hz.shape``, m/(N s);
        row ``i`` equals ``models[i].mobility(freq_hz, backend="cpu",
        **options)``.

    Raises
    ------
    ValueError
        A bad option, or a set whose evaluation fails; the message starts
        with ``parameter set i:``.
    TypeError
        Models of two kinds, or something that is not a model.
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
    f = _real_array(freq_hz, "freq_hz")
    kind = ms[0]._kind
    y = _native.mobility_batch([m._config for m in ms], kind, f.reshape(-1), _opts(**options))
    return y.reshape((len(ms),) + f.shape)


# ---------------------------------------------------------------------------
# Odds and ends


def default_toml() -> str:
    """The default parameter file (the reference tire), units in comments,
    as ``tiresweep params`` prints it."""
    return _native.default_toml()


def backend_info(backend: str = "auto", precision: str = "f32") -> str:
    """What ``backend``/``precision`` runs on: ``cpu-f64 (rayon, ...)`` or
    ``gpu-f32 on <adapter> (...)``. Opens the GPU if needed (GPU backends
    are opened once per process and kept)."""
    return _native.backend_info(backend, precision)


def gpu_available(precision: str = "f32") -> bool:
    """True when a GPU adapter of any kind (software ones included) runs
    ``precision``."""
    return _native.gpu_available(precision)


def __dir__() -> List[str]:
    """The public names (not the modules and typing helpers imported)."""
    return sorted(__all__)


del math
