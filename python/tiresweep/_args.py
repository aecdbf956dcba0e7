"""Arguments: the type aliases of the signatures, and the conversions of
array and option arguments to what the library takes (float64 and
complex128 arrays, truncation orders, whole numbers), with the errors that
name the argument."""

from __future__ import annotations

import os
from typing import Any, Dict, Iterable, List, Literal, Mapping, Optional, Union

import numpy as np

Params = Union[None, Mapping[str, Any], str, "os.PathLike[str]"]
Backend = Literal["auto", "cpu", "gpu"]
Precision = Literal["f32", "f64"]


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


def _pandas(what: str) -> Any:
    """The pandas module, imported on first use; `ImportError` naming the
    method `what` (``Modes.to_pandas``) where it is not installed."""
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(f"{what} needs pandas (pip install pandas)") from e
    return pd
