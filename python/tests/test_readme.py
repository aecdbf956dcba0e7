"""Every Python snippet of the README and of the package's own README
(python/README.md, its long description) runs as written: a fenced
```python block is executed in a fresh namespace, in a scratch directory,
and must not raise. A claim in the README about what the package does is
then at least a program that works."""

from __future__ import annotations

import os
import re
import subprocess
from pathlib import Path
from typing import List, Tuple

import pytest

from conftest import ROOT, need_module

FENCE = re.compile(r"^```python\n(.*?)^```", re.S | re.M)

#: The command that writes a file a snippet reads, by the file's name in
#: ``tiresweep-out/`` (the commands' default output directory).
WRITERS = {
    "map-line-": ["map", "line"],
    "map-surface-": ["map", "surface"],
    "transient-": ["transient"],
    "plate.csv": ["sweep"],
    "ring.csv": ["sweep"],
}


def snippets() -> List[Tuple[str, str]]:
    out: List[Tuple[str, str]] = []
    for doc in (ROOT / "README.md", ROOT / "python" / "README.md"):
        text = doc.read_text()
        for m in FENCE.finditer(text):
            line = text.count("\n", 0, m.start()) + 1
            out.append((f"{doc.relative_to(ROOT)}:{line}", m.group(1)))
    return out


SNIPPETS = snippets()


def test_the_readmes_have_python_snippets() -> None:
    assert len(SNIPPETS) >= 3, SNIPPETS


@pytest.mark.parametrize("where,code", SNIPPETS, ids=[w for w, _ in SNIPPETS])
def test_snippet_runs(
    where: str, code: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, request: pytest.FixtureRequest
) -> None:
    if "pandas" in code or "to_pandas" in code:
        need_module("pandas")
    monkeypatch.chdir(tmp_path)
    # A snippet that reads a command's output runs after that command, as
    # the README has it.
    read = set(re.findall(r"tiresweep-out/([\w.-]+)", code))
    commands = {tuple(cmd) for name in read for key, cmd in WRITERS.items() if name.startswith(key)}
    if read and not commands:
        pytest.fail(f"{where} reads {sorted(read)}: no command in WRITERS writes it")
    if commands:
        cli: Path = request.getfixturevalue("cli")
        for cmd in sorted(commands):
            subprocess.run([str(cli), *cmd, "--out", "tiresweep-out", "-q"], check=True)
    namespace: dict[str, object] = {"__name__": "__readme__"}
    exec(compile(code, where, "exec"), namespace)
    assert os.getcwd() == str(tmp_path)
