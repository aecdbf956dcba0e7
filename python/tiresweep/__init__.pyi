"""Type stubs of the tiresweep package (see ``__init__.py`` for the
documentation of each name)."""

import os
from typing import Any, Dict, Iterable, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
OCTAVES_HZ: Tuple[float, ...]

Order = Union[int, float, str]
"""A truncation: a whole number, or ``math.inf`` / ``"inf"`` for the closed form."""
Point = Tuple[float, float]
Params = Union[None, Dict[str, float], str, "os.PathLike[str]"]
FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]
IntArray = npt.NDArray[np.int64]
ArrayLike = npt.ArrayLike

class GpuError(RuntimeError): ...

class Modes:
    columns: Tuple[str, ...]
    model: str
    circ_order: IntArray
    trans_order: IntArray
    branch: npt.NDArray[np.str_]
    freq_hz: FloatArray
    loss_factor: FloatArray
    def __init__(self, model: str, data: Dict[str, Any]) -> None: ...
    def __len__(self) -> int: ...
    def __getitem__(self, column: str) -> np.ndarray: ...
    def to_records(self) -> np.ndarray: ...
    def to_pandas(self) -> Any: ...

class LineMap:
    model: str
    y: ComplexArray
    k: ComplexArray
    freq_hz: FloatArray
    position: FloatArray
    wavenumber: FloatArray
    truncation: str
    x_m: FloatArray
    k_rad_m: FloatArray
    theta_rad: FloatArray
    order: FloatArray

class SurfaceMap:
    y: ComplexArray
    freq_hz: FloatArray
    x_m: FloatArray
    y_m: FloatArray

class TruncationStudy:
    m: IntArray
    n: IntArray
    freq_hz: FloatArray
    y: ComplexArray
    statics: ComplexArray
    reference: ComplexArray
    reference_n_max: int
    reference_statics: complex
    reference_est_rms_db: float
    target_db: float
    max_db: FloatArray
    rms_db: FloatArray
    octave_rms_db: FloatArray
    octaves_hz: FloatArray
    max_db_residual: FloatArray
    rms_db_residual: FloatArray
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
    profile_points: Dict[str, Optional[FloatArray]]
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
    corr: FloatArray

class Ring:
    def __init__(self, params: Params = None) -> None: ...
    @property
    def params(self) -> Dict[str, float]: ...
    @property
    def source(self) -> str: ...
    def to_toml(self) -> str: ...
    def modes(
        self, fmax_hz: Optional[float] = None, *, n_max: Optional[Order] = None, pressure: Optional[str] = None
    ) -> Modes: ...
    def mobility(
        self,
        freq_hz: ArrayLike,
        *,
        n_max: Optional[Order] = None,
        pressure: Optional[str] = None,
        drive_deg: Optional[float] = None,
        resp_deg: Optional[float] = None,
        backend: str = "auto",
        precision: str = "f32",
    ) -> ComplexArray: ...
    def modal_set(
        self,
        *,
        n_max: Optional[Union[int, str]] = None,
        pressure: Optional[str] = None,
        drive_deg: Optional[float] = None,
        resp_deg: Optional[float] = None,
    ) -> Tuple[ComplexArray, ComplexArray]: ...
    def line_map(
        self,
        freq_hz: ArrayLike,
        *,
        nx: int = 1024,
        n_max: Optional[Order] = None,
        pressure: Optional[str] = None,
        drive_deg: Optional[float] = None,
        backend: str = "auto",
        precision: str = "f32",
    ) -> LineMap: ...
    def describe(self, **options: Any) -> Dict[str, str]: ...
    def fit(
        self,
        measured_modes: Union[None, str, "os.PathLike[str]"] = None,
        measured_frf: Union[None, str, "os.PathLike[str]"] = None,
        free: Optional[Union[str, Iterable[str]]] = None,
        fmin: Optional[float] = None,
        fmax: Optional[float] = None,
        starts: Optional[int] = None,
        noise: bool = False,
        profile: Optional[bool] = None,
    ) -> FitResult: ...

class Plate:
    def __init__(self, params: Params = None) -> None: ...
    @property
    def params(self) -> Dict[str, float]: ...
    @property
    def source(self) -> str: ...
    def to_toml(self) -> str: ...
    def modes(
        self, fmax_hz: Optional[float] = None, *, m_max: Optional[Order] = None, n_max: Optional[int] = None
    ) -> Modes: ...
    def mobility(
        self,
        freq_hz: ArrayLike,
        *,
        m_max: Optional[Order] = None,
        n_max: Optional[int] = None,
        basis: Optional[str] = None,
        drive: Optional[Point] = None,
        resp: Optional[Point] = None,
        backend: str = "auto",
        precision: str = "f32",
    ) -> ComplexArray: ...
    def modal_set(
        self,
        *,
        m_max: Optional[Union[int, str]] = None,
        n_max: Optional[int] = None,
        basis: Optional[str] = None,
        drive: Optional[Point] = None,
        resp: Optional[Point] = None,
    ) -> Tuple[ComplexArray, ComplexArray]: ...
    def line_map(
        self,
        freq_hz: ArrayLike,
        *,
        y_m: Optional[float] = None,
        nx: int = 1024,
        m_max: Optional[Order] = None,
        n_max: Optional[int] = None,
        basis: Optional[str] = None,
        drive: Optional[Point] = None,
        backend: str = "auto",
        precision: str = "f32",
    ) -> LineMap: ...
    def surface_map(
        self,
        freq_hz: ArrayLike,
        *,
        nx: int = 256,
        ny: int = 48,
        m_max: Optional[Order] = None,
        n_max: Optional[int] = None,
        basis: Optional[str] = None,
        drive: Optional[Point] = None,
        backend: str = "auto",
        precision: str = "f32",
    ) -> SurfaceMap: ...
    def truncation(
        self,
        freq_hz: ArrayLike,
        *,
        m: Iterable[int],
        n: Iterable[int],
        basis: Optional[str] = None,
        drive: Optional[Point] = None,
        resp: Optional[Point] = None,
        backend: str = "auto",
        precision: str = "f32",
    ) -> TruncationStudy: ...
    def describe(self, **options: Any) -> Dict[str, str]: ...
    def fit(
        self,
        measured_modes: Union[None, str, "os.PathLike[str]"] = None,
        measured_frf: Union[None, str, "os.PathLike[str]"] = None,
        free: Optional[Union[str, Iterable[str]]] = None,
        fmin: Optional[float] = None,
        fmax: Optional[float] = None,
        starts: Optional[int] = None,
        noise: bool = False,
        profile: Optional[bool] = None,
    ) -> FitResult: ...
    def infinite_mobility(self, freq_hz: ArrayLike, *, damped: bool = False) -> ComplexArray: ...
    def infinite_bending_level(self) -> float: ...

def modal_sum(
    poles: ArrayLike, residues: ArrayLike, omega: ArrayLike, *, backend: str = "auto", precision: str = "f32"
) -> ComplexArray: ...
def modal_mobility(
    poles: ArrayLike, residues: ArrayLike, omega: ArrayLike, *, backend: str = "auto", precision: str = "f32"
) -> ComplexArray: ...
def ema_to_modal(s: ArrayLike, residues: ArrayLike, *, frf: str = "receptance") -> Tuple[ComplexArray, ComplexArray]: ...
def modal_to_ema(poles: ArrayLike, residues: ArrayLike) -> Tuple[ComplexArray, ComplexArray]: ...
def default_toml() -> str: ...
def backend_info(backend: str = "auto", precision: str = "f32") -> str: ...
def gpu_available(precision: str = "f32") -> bool: ...
