"""Property tests of the Python API's argument conversion (hypothesis).

Whatever a caller passes (parameter dicts with any keys and values,
frequency arrays of any content, sizes and counts of any magnitude), a call
either returns finite results of the documented shape or raises
``ValueError``, ``TypeError``, ``OverflowError`` (an integer that does not
fit the argument) or ``MemoryError``, each with a message; the interpreter
survives every case.
"""

import math
from typing import List, Type, Union

import numpy as np
import pytest

import tiresweep
from conftest import need_module

hypothesis = need_module("hypothesis")
from hypothesis import given, settings, strategies as st  # noqa: E402

REFUSALS = (ValueError, TypeError, OverflowError, MemoryError)
Model = Union[Type[tiresweep.Ring], Type[tiresweep.Plate]]

ANY_VALUE = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(10**30), 10**30),
    st.text(max_size=6),
    st.none(),
    st.booleans(),
    st.lists(st.floats(allow_nan=True), max_size=3),
)

SETTINGS = settings(max_examples=120, deadline=None, derandomize=True)


def refused(e: BaseException) -> None:
    assert isinstance(e, REFUSALS), type(e)
    assert str(e), "a refusal carries a message"


@SETTINGS
@given(
    kind=st.sampled_from([tiresweep.Ring, tiresweep.Plate]),
    params=st.dictionaries(
        st.sampled_from(sorted(set(tiresweep.Ring().params) | set(tiresweep.Plate().params) | {"not_a_key"})),
        ANY_VALUE,
        max_size=3,
    ),
)
def test_models_from_any_parameter_dict(kind: Model, params: dict[str, object]) -> None:
    try:
        m = kind(params)
    except REFUSALS as e:
        refused(e)
        return
    assert all(math.isfinite(v) for v in m.params.values())


@SETTINGS
@given(
    freqs=st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64), max_size=12),
    kind=st.sampled_from([tiresweep.Ring, tiresweep.Plate]),
)
def test_mobility_from_any_frequencies(freqs: List[float], kind: Model) -> None:
    try:
        y = kind().mobility(freqs, backend="cpu", precision="f64")
    except REFUSALS as e:
        refused(e)
        return
    y = np.asarray(y)
    assert y.shape == (len(freqs),)
    assert np.all(np.isfinite(y))


@SETTINGS
@given(
    nx=st.one_of(st.integers(-5, 64), st.integers(10**9, 10**20)),
    freqs=st.lists(st.floats(1.0, 2000.0), min_size=1, max_size=3),
)
def test_line_map_of_any_size(nx: int, freqs: List[float]) -> None:
    try:
        m = tiresweep.Plate().line_map(freqs, nx=nx, backend="cpu")
    except REFUSALS as e:
        refused(e)
        return
    assert np.all(np.isfinite(np.asarray(m.y)))


@SETTINGS
@given(starts=st.one_of(st.integers(-5, 6), st.integers(10_001, 10**20)))
def test_fit_starts_of_any_size(starts: int) -> None:
    from conftest import ROOT

    table = ROOT / "docs" / "examples" / "modal-table.csv"
    try:
        r = tiresweep.Ring().fit(measured_modes=table, starts=starts, profile=False)
    except REFUSALS as e:
        refused(e)
        return
    assert 1 <= starts <= 10_000 and r.runs >= 1
