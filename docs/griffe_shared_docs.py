"""A griffe extension: the package's shared docstring entries, filled in.

The package writes each option's, error's and note's entry once, in
``tiresweep/_docs.py``, and a docstring names it by a line ``{{key}}``;
the decorators there fill ``__doc__`` when the package is imported. griffe
reads the docstrings from the source (static analysis, which also merges
the type stubs into the signatures), so it would see the ``{{key}}`` lines:
this extension fills them with the package's own ``fill_text``, the
function the decorators call, so that the site shows what ``help()``
shows. A key that is not there fails the build (``fill_text`` raises).

Configured in ``docs/mkdocs.yml`` under the Python handler's
``options.extensions`` (``tools/docs.py`` makes the path absolute).
"""

from __future__ import annotations

from typing import Any

import griffe

from tiresweep._docs import fill_text


class SharedDocs(griffe.Extension):
    """Fills the ``{{key}}`` lines of every docstring griffe reads."""

    def on_instance(self, *, obj: griffe.Object, **kwargs: Any) -> None:
        # The module of the entries describes the `{{key}}` lines itself.
        if obj.module.path == fill_text.__module__:
            return
        if obj.docstring is not None and "{{" in obj.docstring.value:
            obj.docstring.value = fill_text(obj.docstring.value, obj.path)
