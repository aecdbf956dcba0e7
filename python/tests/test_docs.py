"""The docstrings and names of the public objects.

Each option's, error's and note's entry is written once, in
``tiresweep/_docs.py``, and named by a ``{{key}}`` line of the docstrings
that share it; the package fills them at import. Here: every public
docstring is whole (no ``{{`` left), every entry is used, a shared entry
reads the same in every docstring that names it, the placeholders are
checked; and the public classes and functions, defined in private modules,
name ``tiresweep`` as theirs (reprs, pickles, the documentation's
``tiresweep.Plate``).
"""

from __future__ import annotations

import inspect
import pickle
import re
from pathlib import Path
from typing import Iterator, List, Set, Tuple

import pytest

import tiresweep
from tiresweep._docs import SHARED, fill_text

PACKAGE = Path(tiresweep.__file__).parent
PLACEHOLDER = re.compile(r"(?m)^[ ]*\{\{([a-z0-9_.]+)\}\}[ ]*$")


def documented() -> Iterator[Tuple[str, object]]:
    """Every public name and every member of the public classes (their
    private base's included), properties as their getters."""
    for name in tiresweep.__all__:
        obj = getattr(tiresweep, name)
        yield name, obj
        if not inspect.isclass(obj):
            continue
        for klass in obj.__mro__:
            if klass.__module__ == "builtins":
                continue
            for member, raw in vars(klass).items():
                yield f"{name}.{member}", raw.fget if isinstance(raw, property) else raw


def test_every_public_docstring_is_filled() -> None:
    seen = 0
    left: List[str] = []
    for name, obj in documented():
        doc = getattr(obj, "__doc__", None)
        if isinstance(doc, str):
            seen += 1
            if "{{" in doc:
                left.append(name)
    assert seen > 60, f"only {seen} docstrings looked at"
    assert not left, f"docstrings with a {{{{key}}}} left unfilled: {left}"


def test_every_shared_entry_is_used() -> None:
    used: Set[str] = set()
    for path in PACKAGE.glob("*.py"):
        if path.name != "_docs.py":
            used |= set(PLACEHOLDER.findall(path.read_text(encoding="utf-8")))
    for text in SHARED.values():
        used |= set(PLACEHOLDER.findall(text))
    assert sorted(set(SHARED) - used) == [], "entries of tiresweep/_docs.py that no docstring names"
    assert sorted(used - set(SHARED)) == [], "placeholders without their entry"


#: Docstrings that share an entry, by the entry's key.
SHARED_BY = {
    "plate.m_max": [tiresweep.Plate.mobility, tiresweep.Plate.line_map, tiresweep.Plate.surface_map],
    "drive": [tiresweep.Plate.mobility, tiresweep.Plate.modal_set, tiresweep.Plate.truncation],
    "backend": [tiresweep.Ring.mobility, tiresweep.Plate.truncation, tiresweep.modal_sum, tiresweep.backend_info],
    "raises.gpu": [tiresweep.Ring.line_map, tiresweep.modal_mobility],
}


@pytest.mark.parametrize("key", sorted(SHARED_BY))
def test_a_shared_entry_reads_the_same_everywhere(key: str) -> None:
    entry = SHARED[key]
    for obj in SHARED_BY[key]:
        doc = inspect.getdoc(obj)
        assert doc is not None
        # In a numpy-style section: the entry at the section's indentation.
        assert entry in doc, f"{obj}: the entry {key} is not in its docstring"


def test_placeholders_are_filled_at_their_indentation_and_checked() -> None:
    doc = """Summary.

        Parameters
        ----------
        {{resp}}
        x : int
            An x.
        """
    resp = SHARED["resp"].split("\n")
    assert fill_text(doc).split("\n") == ["Summary.", "", "Parameters", "----------", *resp, "x : int", "    An x."]
    with pytest.raises(KeyError, match="no_such_entry"):
        fill_text("Summary.\n\n    {{no_such_entry}}\n")
    with pytest.raises(ValueError, match="not alone on its line"):
        fill_text("Summary: see {{backend}}.")


def test_public_objects_are_named_from_the_package() -> None:
    for name in tiresweep.__all__:
        obj = getattr(tiresweep, name)
        if obj is tiresweep.GpuError or not (inspect.isclass(obj) or inspect.isfunction(obj)):
            continue
        assert (obj.__module__, obj.__qualname__) == ("tiresweep", name)
    assert repr(tiresweep.Plate) == "<class 'tiresweep.Plate'>"
    # A pickle names the public class, not the private module that defines
    # it, so it outlasts a move between modules.
    plate = tiresweep.Plate({"tx_n_m": 60000.0})
    data = pickle.dumps(plate)
    assert b"tiresweep" in data and b"_models" not in data
    assert pickle.loads(data) == plate
    assert pickle.loads(pickle.dumps(tiresweep.modal_sum)) is tiresweep.modal_sum
