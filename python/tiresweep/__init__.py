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

from typing import List

from ._tiresweep import __version__
from ._args import Backend, Params, Precision
from ._batch import mobility_batch
from ._engine import GpuError, backend_info, default_toml, gpu_available
from ._identify import identify
from ._measured import MeasuredFrf, read_measured_frf, read_modal_table
from ._modal import ema_to_modal, modal_mobility, modal_sum, modal_to_ema
from ._models import Plate, Ring
from ._results import (
    OCTAVES_HZ,
    ContactGreen,
    FitResult,
    LineMap,
    LoadedModes,
    Modes,
    SurfaceMap,
    TruncationStudy,
)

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


def __dir__() -> List[str]:
    """The public names and the type aliases of the signatures (not the
    modules and typing helpers imported)."""
    return sorted(__all__ + ["Params", "Backend", "Precision"])
