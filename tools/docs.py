#!/usr/bin/env python3
"""Builds the documentation site (mkdocs, strict: any warning fails).

The site is made from the repository and nothing else:

* the hand-written pages of ``docs/site/`` (home, getting started, the
  measured-data workflow, the Python API page that mkdocstrings fills from
  the package's numpy-style docstrings and type stubs, the docstrings'
  shared entries filled in by ``docs/griffe_shared_docs.py``);
* the model, ``docs/model.md``, cut into one page per numbered section;
* the command-line reference, generated here from the binary's own
  ``--help`` of every command and subcommand (clap's definitions, so it
  cannot drift from the program);
* the tutorials, the notebooks of ``examples/notebooks/``, executed here
  (nbconvert with nbclient; a cell that raises fails the build) and
  rendered with their output;
* the pictures of ``docs/img/``.

Then it checks the built site: every command and every public Python name
(``tiresweep.__all__``) has its place in it, and no docstring shows a
shared entry's ``{{key}}`` line instead of the entry.

Usage (from the repository root, with the venv that has the package, mkdocs
and nbconvert installed, ``tests/requirements.txt``)::

    target/venv/bin/python tools/docs.py [--bin target/release/tiresweep]

writes the site to ``target/site/`` (open ``target/site/index.html``).
"""

from __future__ import annotations

import argparse
import html
import os
import re
import shutil
import subprocess
import sys
import textwrap
import time
from pathlib import Path
from typing import Any, Dict, List, Tuple

import yaml

ROOT = Path(__file__).resolve().parents[1]
WORK = ROOT / "target" / "docs"
SRC = WORK / "src"
SITE = ROOT / "target" / "site"


def fail(msg: str) -> None:
    print(f"tools/docs.py: {msg}", file=sys.stderr)
    sys.exit(1)


# ---------------------------------------------------------------------------
# The command-line reference


def subcommands(help_text: str) -> List[str]:
    """The subcommands a clap ``--help`` lists under ``Commands:``."""
    out: List[str] = []
    inside = False
    for line in help_text.splitlines():
        if line.strip() == "Commands:":
            inside = True
            continue
        if inside:
            m = re.match(r"^  (\S+)", line)
            if not line.strip() or not line.startswith(" "):
                break
            if m and m.group(1) != "help":
                out.append(m.group(1))
    return out


def help_of(binary: Path, path: List[str]) -> str:
    r = subprocess.run([str(binary), *path, "--help"], capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"`tiresweep {' '.join(path)} --help` failed: {r.stderr}")
    return r.stdout


def commands(binary: Path) -> List[Tuple[List[str], str]]:
    """Every command path (``[]``, ``["sweep"]``, ``["map", "line"]``, ...)
    with its ``--help``."""
    found: List[Tuple[List[str], str]] = []
    todo: List[List[str]] = [[]]
    while todo:
        path = todo.pop(0)
        text = help_of(binary, path)
        found.append((path, text))
        todo.extend(path + [c] for c in subcommands(text))
    return found


def wrap_help(text: str, width: int = 88) -> str:
    """Long lines of a help text wrapped at ``width``, each continuation at
    its line's own indentation (clap prints a paragraph as one line)."""
    out: List[str] = []
    for line in text.rstrip().splitlines():
        if len(line) <= width:
            out.append(line)
            continue
        body = line.lstrip()
        indent = line[: len(line) - len(body)]
        # A description beside its name (`  -q, --quiet  Text`, `  sweep
        # Text`) continues under the text, not under the name.
        m = re.match(r"(\s*\S+(?:,? \S+)*\s{2,})(\S.*)$", line)
        hang = " " * len(m.group(1)) if m else indent
        out.extend(textwrap.wrap(body, width=width, initial_indent=indent, subsequent_indent=hang,
                                 break_long_words=False, break_on_hyphens=False))
    return "\n".join(out)


def cli_page(cmds: List[Tuple[List[str], str]]) -> str:
    lines = [
        "# Command-line reference",
        "",
        "Generated from the program's own `--help` (its clap definitions) when",
        "the site is built, so it always matches the binary. Every command",
        "writes into `--out DIR` (default `tiresweep-out`), shows progress on",
        "a terminal and is quiet with `--quiet` or when output is not a",
        "terminal.",
        "",
    ]
    for path, text in cmds:
        title = " ".join(["tiresweep", *path])
        lines += [f"## `{title}`", "", "```text", wrap_help(text), "```", ""]
    return "\n".join(lines)


# ---------------------------------------------------------------------------
# The model, one page per section


def model_pages(text: str) -> List[Tuple[str, str, str]]:
    """``(file, title, markdown)`` per numbered ``## N.`` section of
    docs/model.md, the text before the first as the model's index page."""
    parts = re.split(r"(?m)^## ", text)
    head = parts[0]
    pages = [("index.md", "The model", head.replace("# The tiresweep model", "# The model", 1))]
    for part in parts[1:]:
        title_line, _, body = part.partition("\n")
        m = re.match(r"(\d+)\.\s+(.*)", title_line.strip())
        if not m:
            fail(f"docs/model.md: a section `## {title_line}` without its number")
        num, title = m.group(1), m.group(2)
        # One file per section number (the numbering is fixed), so links
        # of the form model/s02.md stay valid when a title changes.
        pages.append((f"s{int(num):02d}.md", f"{num}. {title}", f"# {num}. {title}\n{body}"))
    return pages


def fix_links(md: str, depth: int) -> str:
    """Links of a page moved from docs/ (or the root) into the site: the
    pictures stay under img/, links to files outside the site become plain
    text (the site must stand alone)."""
    up = "../" * depth
    md = re.sub(r"\]\((?:docs/)?img/", f"]({up}img/", md)
    md = md.replace("](docs/model.md)", f"]({up}model/index.md)")

    def plain(m: "re.Match[str]") -> str:
        target = m.group(2)
        if target.startswith(("http://", "https://", "#", up + "img/")) or target.endswith(".md"):
            return m.group(0)
        return m.group(1)

    return re.sub(r"\[([^\]]+)\]\(([^)]+)\)", plain, md)


# ---------------------------------------------------------------------------
# Sections of the README, included where a page asks for them


def readme_section(readme: str, heading: str, intro: bool = False) -> str:
    """The README's section under ``heading`` (a whole heading line, such
    as ``### Model updating: `fit```), up to the next heading of its level
    or above, its headings raised to the page's (``##``) level and its
    in-page links made plain text (the README's anchors are not the
    site's)."""
    lines = readme.splitlines()
    try:
        start = lines.index(heading)
    except ValueError:
        fail(f"README.md has no heading `{heading}` (asked for by a page of docs/site)")
    level = len(heading) - len(heading.lstrip("#"))
    end = len(lines)
    fence = False
    for i in range(start + 1, len(lines)):
        if lines[i].startswith("```"):
            fence = not fence
        if not fence and re.match(r"^#{1,%d} " % (6 if intro else level), lines[i]):
            end = i
            break
    shift = level - 2
    out = []
    fence = False
    for line in lines[start:end]:
        if line.startswith("```"):
            fence = not fence
        if not fence and re.match(r"^#{2,6} ", line):
            line = line[shift:]
        out.append(line)
    text = "\n".join(out)
    return re.sub(r"\[([^\]]+)\]\(#[^)]*\)", r"\1", text)


def include_readme(md: str, readme: str) -> str:
    """``<!-- readme: HEADING -->`` becomes the README's section under
    HEADING with its subsections; ``<!-- readme-intro: HEADING -->`` the
    section's text before its first subsection."""
    return re.sub(
        r"(?m)^<!-- readme(-intro)?: (.+) -->$",
        lambda m: readme_section(readme, m.group(2).strip(), intro=bool(m.group(1))),
        md,
    )


# ---------------------------------------------------------------------------
# Notebooks


def run_notebooks(python: Path, out: Path) -> List[Tuple[str, str]]:
    """Executes every notebook into Markdown under ``out``; ``(file, title)``."""
    out.mkdir(parents=True, exist_ok=True)
    done: List[Tuple[str, str]] = []
    for nb in sorted((ROOT / "examples" / "notebooks").glob("*.ipynb")):
        t0 = time.perf_counter()
        r = subprocess.run(
            [
                str(python), "-m", "nbconvert", "--to", "markdown", "--execute",
                "--ExecutePreprocessor.timeout=600", "--output-dir", str(out), str(nb),
            ],
            capture_output=True,
            text=True,
            cwd=nb.parent,
        )
        if r.returncode != 0:
            fail(f"notebook {nb.relative_to(ROOT)} failed:\n{r.stderr[-6000:]}")
        md = out / (nb.stem + ".md")
        text = md.read_text()
        m = re.search(r"(?m)^# (.+)$", text)
        if not m:
            fail(f"notebook {nb.name} has no `# title` in its first cell")
        done.append((md.name, m.group(1).strip()))
        print(f"tools/docs.py: executed {nb.relative_to(ROOT)} in {time.perf_counter() - t0:.1f} s")
    if not done:
        fail("no notebook under examples/notebooks/")
    return done


# ---------------------------------------------------------------------------
# The build


def griffe_extension_paths(config: Dict[str, Any]) -> None:
    """The Python handler's griffe extensions given as files of docs/
    (``name.py`` or ``name.py:Class``, relative to docs/mkdocs.yml) made
    absolute: griffe resolves them from the working directory, and the
    configuration mkdocs reads is a copy under target/docs."""
    for plugin in config.get("plugins", []):
        if not (isinstance(plugin, dict) and "mkdocstrings" in plugin):
            continue
        options = plugin["mkdocstrings"].get("handlers", {}).get("python", {}).get("options", {})
        exts = options.get("extensions", [])
        for i, ext in enumerate(exts):
            if isinstance(ext, str):
                path, colon, name = ext.partition(":")
                if path.endswith(".py") and not os.path.isabs(path):
                    file = ROOT / "docs" / path
                    if not file.is_file():
                        fail(f"docs/mkdocs.yml names a griffe extension {path} that docs/ lacks")
                    exts[i] = f"{file}{colon}{name}"


def build(binary: Path, notebooks: bool) -> None:
    if WORK.exists():
        shutil.rmtree(WORK)
    SRC.mkdir(parents=True)
    shutil.copytree(ROOT / "docs" / "img", SRC / "img")
    readme = (ROOT / "README.md").read_text()
    for page in sorted((ROOT / "docs" / "site").glob("*.md")):
        (SRC / page.name).write_text(fix_links(include_readme(page.read_text(), readme), 0))

    cmds = commands(binary)
    (SRC / "cli.md").write_text(cli_page(cmds))

    (SRC / "model").mkdir()
    model_nav: List[object] = []
    for name, title, md in model_pages((ROOT / "docs" / "model.md").read_text()):
        (SRC / "model" / name).write_text(fix_links(md, 1))
        model_nav.append(f"model/{name}" if name == "index.md" else {title: f"model/{name}"})

    tutorials: List[Dict[str, str]] = []
    os.environ["TIRESWEEP_BIN"] = str(binary)
    if notebooks:
        for name, title in run_notebooks(Path(sys.executable), SRC / "tutorials"):
            tutorials.append({title: f"tutorials/{name}"})

    config = yaml.safe_load((ROOT / "docs" / "mkdocs.yml").read_text())
    config["docs_dir"] = str(SRC)
    griffe_extension_paths(config)
    config["site_dir"] = str(SITE)
    nav: List[object] = [
        {"Home": "index.md"},
        {"Getting started": "getting-started.md"},
        {"User guide": "guide.md"},
        {"Measured data and fitting": "measured-data.md"},
    ]
    if tutorials:
        nav.append({"Tutorials": tutorials})
    nav += [
        {"Python guide": "python.md"},
        {"Python API": "python-api.md"},
        {"Command-line reference": "cli.md"},
        {"Model": model_nav},
    ]
    config["nav"] = nav
    cfg = WORK / "mkdocs.yml"
    cfg.write_text(yaml.safe_dump(config, sort_keys=False, allow_unicode=True))

    t0 = time.perf_counter()
    r = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "-q", "-f", str(cfg)],
        capture_output=True,
        text=True,
        # The theme's notice about its successor is advice, not a warning
        # about this site.
        env={**os.environ, "NO_MKDOCS_2_WARNING": "1"},
    )
    sys.stderr.write(r.stderr)
    if r.returncode != 0 or "WARNING" in r.stderr:
        fail("mkdocs build --strict failed (a warning is a failure)")
    print(f"tools/docs.py: mkdocs built {SITE} in {time.perf_counter() - t0:.1f} s")
    check(cmds)


def check(cmds: List[Tuple[List[str], str]]) -> None:
    """Every command has its section, every public Python name its entry."""
    import tiresweep

    cli_html = (SITE / "cli" / "index.html").read_text()
    missing = [
        " ".join(["tiresweep", *p]) for p, _ in cmds
        if html.escape(" ".join(["tiresweep", *p])) not in cli_html
    ]
    if missing:
        fail(f"commands missing from the command-line reference: {missing}")
    api_html = (SITE / "python-api" / "index.html").read_text()
    # Dunder names (``__version__``) are named in the page's text.
    absent = [
        n for n in tiresweep.__all__
        if f'id="tiresweep.{n}"' not in api_html and not (n.startswith("__") and n in api_html)
    ]
    if absent:
        fail(f"public Python names missing from the API page: {absent}")
    unfilled = sorted(set(re.findall(r"\{\{[^}]*\}\}", api_html)))
    if unfilled:
        fail(f"shared docstring entries left unfilled on the API page: {unfilled}")
    print(
        f"tools/docs.py: {len(cmds)} commands and {len(tiresweep.__all__)} public Python "
        "names are in the site"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin", type=Path, default=Path(os.environ.get(
        "TIRESWEEP_BIN", ROOT / "target" / "release" / "tiresweep")),
        help="the tiresweep binary whose --help makes the command-line reference")
    ap.add_argument("--no-notebooks", action="store_true",
                    help="leave the tutorials out (quicker, for editing pages)")
    a = ap.parse_args()
    if not a.bin.is_file():
        fail(f"no tiresweep binary at {a.bin}: cargo build --release")
    build(a.bin.resolve(), not a.no_notebooks)


if __name__ == "__main__":
    main()
