"""Type stubs of the tiresweep package, at its public names (the
documentation of each name is its docstring in the module that defines it,
``tiresweep/_*.py``, as ``help()`` shows it). Names with a leading
underscore are the stubs' own type aliases, absent from the package at
runtime; ``tests/test_stubs.py`` holds every other name to the runtime's
signature."""

import os
from typing import Any, Dict, Iterable, List, Literal, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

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
"""The public names: the runtime's list (`tests/test_stubs.py` checks that
the two are the same and that every one of them has a stub; the
documentation site renders the names it lists)."""

__version__: str
OCTAVES_HZ: Tuple[float, ...]

_Order = Union[int, np.integer[Any], float, str]
"""A truncation: a whole number (numpy integers too), or ``math.inf`` / ``"inf"`` for the closed form."""
_Point = Tuple[float, float]
Params = Union[None, Mapping[str, Any], str, "os.PathLike[str]"]
Backend = Literal["auto", "cpu", "gpu"]
Precision = Literal["f32", "f64"]
_FloatArray = npt.NDArray[np.float64]
_ComplexArray = npt.NDArray[np.complex128]
_IntArray = npt.NDArray[np.int64]
_ArrayLike = npt.ArrayLike

_Path = Union[str, bytes, "os.PathLike[str]", "os.PathLike[bytes]"]
"""A file's path, as ``open`` takes it."""
_DataFrame = Any
"""A ``pandas.DataFrame`` (pandas is optional)."""

class GpuError(RuntimeError):
    """The GPU backend is missing or failed (a ``RuntimeError``): no adapter,
    no ``SHADER_F64`` for ``precision="f64"``, device or pipeline errors."""

class Modes:
    columns: Tuple[str, ...]
    model: str
    circ_order: _IntArray
    trans_order: _IntArray
    branch: npt.NDArray[np.str_]
    freq_hz: _FloatArray
    loss_factor: _FloatArray
    def __init__(self, model: str, data: Dict[str, Any]) -> None: ...
    def __len__(self) -> int: ...
    def __getitem__(self, column: str) -> np.ndarray: ...
    def to_records(self) -> np.ndarray: ...
    def to_pandas(self) -> Any: ...

class LoadedModes(Modes):
    columns: Tuple[str, ...]
    member: npt.NDArray[np.str_]
    free_freq_hz: _FloatArray
    free_loss_factor: _FloatArray
    freq_hz: _FloatArray
    loss_factor: _FloatArray
    det_freq_hz: _FloatArray
    share: _FloatArray
    second_circ_order: _IntArray
    second_trans_order: _IntArray
    second_share: _FloatArray
    continuation_circ_order: _IntArray
    continuation_trans_order: _IntArray
    continuation_share: _FloatArray
    n_kept: int
    keep_hz: float
    def __init__(self, model: str, data: Dict[str, Any]) -> None: ...
    def __len__(self) -> int: ...
    def __getitem__(self, column: str) -> np.ndarray: ...
    def to_records(self) -> np.ndarray: ...
    def to_pandas(self) -> Any: ...

class ContactGreen:
    model: str
    h: _ComplexArray
    freq_hz: _FloatArray
    x_m: _FloatArray
    angle_deg: _FloatArray
    y_m: _FloatArray
    area_m2: float
    cells_x: int
    cells_y: int
    def __init__(self, model: str, data: Dict[str, Any]) -> None: ...

class LineMap:
    model: str
    y: _ComplexArray
    k: _ComplexArray
    freq_hz: _FloatArray
    position: _FloatArray
    wavenumber: _FloatArray
    truncation: str
    x_m: _FloatArray
    k_rad_m: _FloatArray
    theta_rad: _FloatArray
    order: _FloatArray
    def __init__(self, model: str, data: Dict[str, Any]) -> None: ...

class SurfaceMap:
    y: _ComplexArray
    freq_hz: _FloatArray
    x_m: _FloatArray
    y_m: _FloatArray
    def __init__(self, data: Dict[str, Any]) -> None: ...

class TruncationStudy:
    m: _IntArray
    n: _IntArray
    freq_hz: _FloatArray
    y: _ComplexArray
    statics: _ComplexArray
    reference: _ComplexArray
    reference_n_max: int
    reference_statics: complex
    reference_est_rms_db: float
    target_db: float
    max_db: _FloatArray
    rms_db: _FloatArray
    octave_rms_db: _FloatArray
    octaves_hz: _FloatArray
    max_db_residual: _FloatArray
    rms_db_residual: _FloatArray
    def __init__(self, data: Dict[str, Any]) -> None: ...
    def to_pandas(self) -> Any: ...

class FitResult:
    model: Union["Ring", "Plate"]
    free: List[str]
    params: Dict[str, float]
    start: Dict[str, float]
    se: Dict[str, float]
    rel_se: Dict[str, float]
    ci95: Dict[str, Tuple[float, float]]
    bounds: Dict[str, Tuple[float, float]]
    units: Dict[str, str]
    identified: Dict[str, bool]
    verdict: Dict[str, str]
    reason: Dict[str, str]
    flags: Dict[str, List[str]]
    rule: str
    profiled: bool
    profile_ci95: Dict[str, Optional[Tuple[float, float]]]
    profile_limits: Dict[str, Optional[Tuple[str, str]]]
    profile_points: Dict[str, Optional[_FloatArray]]
    profile_threshold: Dict[str, Optional[float]]
    warnings: List[str]
    combinations: List[Tuple[str, Optional[float], float]]
    modes: Dict[str, npt.NDArray[Any]]
    mode_errors: Tuple[float, float, float, float]
    frf: Optional[Dict[str, npt.NDArray[Any]]]
    cost: float
    start_cost: float
    residuals: int
    dof: int
    noise_factor: float
    noise_estimated: bool
    t95: float
    runs: int
    seconds: float
    corr: _FloatArray
    def __init__(self, model: Union[Ring, Plate], data: Dict[str, Any]) -> None: ...

class MeasuredFrf:
    freq_hz: _FloatArray
    mobility: _ComplexArray
    coherence: Optional[_FloatArray]
    source: str
    def __init__(
        self, freq_hz: _ArrayLike, mobility: _ArrayLike, coherence: Optional[_ArrayLike] = None, source: str = "arrays"
    ) -> None: ...
    def __len__(self) -> int: ...
    def to_pandas(self) -> _DataFrame: ...

_ModesSource = Union[None, str, "os.PathLike[str]", Modes, Mapping[str, _ArrayLike], _DataFrame]
_FrfSource = Union[
    None, str, "os.PathLike[str]", MeasuredFrf, Tuple[_ArrayLike, _ArrayLike], Mapping[str, _ArrayLike], _DataFrame
]

class Ring:
    def __init__(self, params: Params = None) -> None: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...
    def __getstate__(self) -> Dict[str, str]: ...
    def __setstate__(self, state: Dict[str, str]) -> None: ...
    @property
    def params(self) -> Dict[str, float]: ...
    @property
    def source(self) -> str: ...
    def to_toml(self) -> str: ...
    def modes(
        self,
        fmax_hz: Optional[float] = None,
        *,
        n_max: Optional[_Order] = None,
        pressure: Optional[str] = None,
        loaded: Optional[bool] = None,
    ) -> Modes: ...
    def contact_green(self, freq_hz: _ArrayLike, **options: Any) -> ContactGreen: ...
    def mobility(
        self,
        freq_hz: _ArrayLike,
        *,
        n_max: Optional[_Order] = None,
        pressure: Optional[str] = None,
        drive_deg: Optional[float] = None,
        resp_deg: Optional[float] = None,
        backend: Backend = "auto",
        precision: Precision = "f32",
        speed_km_h: Optional[float] = None,
        hoop_fraction: Optional[float] = None,
        sensor: Optional[str] = None,
        loaded: Optional[bool] = None,
    ) -> _ComplexArray: ...
    def modal_set(
        self,
        *,
        n_max: Optional[Union[int, str]] = None,
        pressure: Optional[str] = None,
        drive_deg: Optional[float] = None,
        resp_deg: Optional[float] = None,
    ) -> Tuple[_ComplexArray, _ComplexArray]: ...
    def line_map(
        self,
        freq_hz: _ArrayLike,
        *,
        nx: int = 1024,
        n_max: Optional[_Order] = None,
        pressure: Optional[str] = None,
        drive_deg: Optional[float] = None,
        backend: Backend = "auto",
        precision: Precision = "f32",
    ) -> LineMap: ...
    def describe(self, **options: Any) -> Dict[str, str]: ...
    def fit(
        self,
        measured_modes: _ModesSource = None,
        measured_frf: _FrfSource = None,
        free: Optional[Union[str, Iterable[str]]] = None,
        fmin_hz: Optional[float] = None,
        fmax_hz: Optional[float] = None,
        starts: Optional[int] = None,
        noise: bool = False,
        profile: Optional[bool] = None,
    ) -> FitResult: ...

class Plate:
    def __init__(self, params: Params = None) -> None: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...
    def __getstate__(self) -> Dict[str, str]: ...
    def __setstate__(self, state: Dict[str, str]) -> None: ...
    @property
    def params(self) -> Dict[str, float]: ...
    @property
    def source(self) -> str: ...
    def to_toml(self) -> str: ...
    def modes(
        self,
        fmax_hz: Optional[float] = None,
        *,
        m_max: Optional[_Order] = None,
        n_max: Optional[int] = None,
        loaded: Optional[bool] = None,
    ) -> Modes: ...
    def contact_green(self, freq_hz: _ArrayLike, **options: Any) -> ContactGreen: ...
    def mobility(
        self,
        freq_hz: _ArrayLike,
        *,
        m_max: Optional[_Order] = None,
        n_max: Optional[_Order] = None,
        basis: Optional[str] = None,
        drive: Optional[_Point] = None,
        resp: Optional[_Point] = None,
        backend: Backend = "auto",
        precision: Precision = "f32",
        n_tol: Optional[float] = None,
        speed_km_h: Optional[float] = None,
        hoop_fraction: Optional[float] = None,
        sensor: Optional[str] = None,
        loaded: Optional[bool] = None,
    ) -> _ComplexArray: ...
    def modal_set(
        self,
        *,
        m_max: Optional[Union[int, str]] = None,
        n_max: Optional[int] = None,
        basis: Optional[str] = None,
        drive: Optional[_Point] = None,
        resp: Optional[_Point] = None,
    ) -> Tuple[_ComplexArray, _ComplexArray]: ...
    def line_map(
        self,
        freq_hz: _ArrayLike,
        *,
        y_m: Optional[float] = None,
        nx: int = 1024,
        m_max: Optional[_Order] = None,
        n_max: Optional[int] = None,
        basis: Optional[str] = None,
        drive: Optional[_Point] = None,
        backend: Backend = "auto",
        precision: Precision = "f32",
    ) -> LineMap: ...
    def surface_map(
        self,
        freq_hz: _ArrayLike,
        *,
        nx: int = 256,
        ny: int = 48,
        m_max: Optional[_Order] = None,
        n_max: Optional[int] = None,
        basis: Optional[str] = None,
        drive: Optional[_Point] = None,
        backend: Backend = "auto",
        precision: Precision = "f32",
    ) -> SurfaceMap: ...
    def truncation(
        self,
        freq_hz: _ArrayLike,
        *,
        m: Iterable[int],
        n: Iterable[int],
        basis: Optional[str] = None,
        drive: Optional[_Point] = None,
        resp: Optional[_Point] = None,
        backend: Backend = "auto",
        precision: Precision = "f32",
    ) -> TruncationStudy: ...
    def describe(self, **options: Any) -> Dict[str, str]: ...
    def fit(
        self,
        measured_modes: _ModesSource = None,
        measured_frf: _FrfSource = None,
        free: Optional[Union[str, Iterable[str]]] = None,
        fmin_hz: Optional[float] = None,
        fmax_hz: Optional[float] = None,
        starts: Optional[int] = None,
        noise: bool = False,
        profile: Optional[bool] = None,
    ) -> FitResult: ...
    def infinite_mobility(self, freq_hz: _ArrayLike, *, damped: bool = False) -> _ComplexArray: ...
    def infinite_bending_level(self) -> float: ...

def modal_sum(
    poles: _ArrayLike, residues: _ArrayLike, omega: _ArrayLike, *, backend: Backend = "auto", precision: Precision = "f32"
) -> _ComplexArray: ...
def modal_mobility(
    poles: _ArrayLike, residues: _ArrayLike, omega: _ArrayLike, *, backend: Backend = "auto", precision: Precision = "f32"
) -> _ComplexArray: ...
def ema_to_modal(s: _ArrayLike, residues: _ArrayLike, *, frf: str = "receptance") -> Tuple[_ComplexArray, _ComplexArray]: ...
def modal_to_ema(poles: _ArrayLike, residues: _ArrayLike) -> Tuple[_ComplexArray, _ComplexArray]: ...
def identify(
    freq_hz: _ArrayLike,
    frf: _ArrayLike,
    angles_deg: Optional[_ArrayLike] = None,
    *,
    fmin_hz: Optional[float] = None,
    fmax_hz: Optional[float] = None,
    max_model_order: Optional[int] = None,
    min_stable: Optional[int] = None,
    freq_tol: float = 0.01,
    damp_tol: float = 0.05,
    mac_min: float = 0.98,
    poles_hz: Optional[_ArrayLike] = None,
    max_circ_order: Optional[int] = None,
    doublet_window: float = 0.1,
    refine: bool = True,
    drive_deg: Optional[float] = None,
    fold_check: bool = True,
    quantity: str = "mobility",
) -> Dict[str, Any]: ...
def read_modal_table(path: _Path) -> Modes: ...
def read_measured_frf(path: _Path) -> MeasuredFrf: ...
def mobility_batch(models: Union[Sequence[Ring], Sequence[Plate]], freq_hz: _ArrayLike, **options: Any) -> _ComplexArray: ...
def default_toml() -> str: ...
def backend_info(backend: Backend = "auto", precision: Precision = "f32") -> str: ...
def gpu_available(precision: Precision = "f32") -> bool: ...
