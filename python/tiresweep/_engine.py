"""The engine itself: its GPU backends (what a backend runs on, whether a
GPU is there, the error of a missing or failing one) and the reference
parameter file."""

from __future__ import annotations

from . import _tiresweep as _native
from ._docs import public

GpuError = _native.GpuError
"""The GPU backend is missing or failed (a ``RuntimeError``): no adapter,
no ``SHADER_F64`` for ``precision="f64"``, device or pipeline errors."""


@public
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


@public
def backend_info(backend: str = "auto", precision: str = "f32") -> str:
    """What a `backend`/`precision` pair runs on, in words.

    `"cpu-f64 (rayon, ...)"` or `"gpu-f32 on <adapter> (...)"`: the backend
    the models' methods and [modal_sum][tiresweep.modal_sum] would use with
    these arguments (`"auto"` shows whether a hardware GPU adapter is
    taken).

    Parameters
    ----------
    {{backend}}
    {{precision}}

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


@public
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
