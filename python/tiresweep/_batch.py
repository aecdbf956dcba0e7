"""Batches: many parameter sets of one model, spread over the cores."""

from __future__ import annotations

import inspect
from typing import Any, Sequence

import numpy as np

from . import _tiresweep as _native
from ._args import _opts, _real_array
from ._docs import public
from ._models import _Model


@public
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
