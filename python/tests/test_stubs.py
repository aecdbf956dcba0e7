"""The type stubs (``tiresweep/__init__.pyi``) against the package as it
runs (``import tiresweep``, read with ``inspect``: the names that
``tiresweep/__init__.py`` re-exports from the private modules that define
them, ``tiresweep/_*.py``).

The stub is this checkout's (``python/tiresweep/__init__.pyi``); the
runtime is the package imported, which must be this checkout's too
(``test_installed_package_is_this_tree``). For every public function,
class, method and property of the runtime package the stub must have one
of the same kind (function, method, property, staticmethod, classmethod)
whose parameters have the same names, kinds, defaults and order as
``inspect.signature`` of the runtime object; every public name of the stub
must exist at runtime (a class's annotated attributes on the class or on an
instance the package returns); classes name the same public bases; the
stub's ``__all__`` is the runtime's; and the module-level type aliases and
annotated variables that the stub and the package define (each read from
the module that defines the object ``tiresweep`` exposes) must read the
same once normalised (``ast.unparse``, ``typing.`` prefixes dropped). Parameter and return annotations are not compared: the stub's
are the precise ones.

Names of the stub that begin with ``_`` are its own helpers (type aliases
that exist for the type checker only) and need not exist at runtime.
"""

from __future__ import annotations

import ast
import importlib
import inspect
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Set, Tuple, TypedDict

import pytest

import tiresweep
from conftest import ROOT

#: The package as imported, and as this checkout holds it.
PACKAGE = Path(tiresweep.__file__).parent
SOURCE_TREE = ROOT / "python" / "tiresweep"
STUB = SOURCE_TREE / "__init__.pyi"

#: Special methods compared where the runtime class defines them (others,
#: such as ``__repr__``, need no stub: ``object``'s says the same).
DUNDERS = {"__init__", "__len__", "__getitem__", "__iter__", "__call__"}

_EMPTY = inspect.Parameter.empty

#: ``(name, kind, default)`` of one parameter.
Param = Tuple[str, inspect._ParameterKind, object]


# ---------------------------------------------------------------------------
# The two sides, as plain data


def _norm(node: ast.AST) -> str:
    return ast.unparse(node).replace("typing.", "")


def _stub_kind(fn: ast.FunctionDef) -> str:
    names = {_norm(d) for d in fn.decorator_list}
    for k in ("property", "staticmethod", "classmethod"):
        if k in names:
            return k
    return "function"


def _stub_params(fn: ast.FunctionDef) -> List[Param]:
    """``[(name, kind, default)]`` of a stub's ``def``; a default is the
    value (``ast.literal_eval``), its source text where it is no literal,
    ``...`` for the stub's "some default", or ``_EMPTY``."""
    P = inspect.Parameter
    a = fn.args

    def default(node: Optional[ast.expr]) -> object:
        if node is None:
            return _EMPTY
        if isinstance(node, ast.Constant) and node.value is Ellipsis:
            return ...
        try:
            return ast.literal_eval(node)
        except ValueError:
            return _norm(node)

    positional = [(x, P.POSITIONAL_ONLY) for x in a.posonlyargs] + [
        (x, P.POSITIONAL_OR_KEYWORD) for x in a.args
    ]
    defaults = [None] * (len(positional) - len(a.defaults)) + list(a.defaults)
    out: List[Param] = [(x.arg, kind, default(d)) for (x, kind), d in zip(positional, defaults)]
    if a.vararg:
        out.append((a.vararg.arg, P.VAR_POSITIONAL, _EMPTY))
    out += [(x.arg, P.KEYWORD_ONLY, default(d)) for x, d in zip(a.kwonlyargs, a.kw_defaults)]
    if a.kwarg:
        out.append((a.kwarg.arg, P.VAR_KEYWORD, _EMPTY))
    return out


def _runtime_params(obj: Callable[..., Any]) -> List[Param]:
    return [(p.name, p.kind, p.default) for p in inspect.signature(obj).parameters.values()]


class StubClass:
    def __init__(self, node: ast.ClassDef) -> None:
        self.bases = [_norm(b) for b in node.bases]
        self.functions: Dict[str, ast.FunctionDef] = {}
        self.attributes: Dict[str, Optional[str]] = {}  # annotation text (None: a plain assignment)
        for item in node.body:
            if isinstance(item, ast.FunctionDef):
                self.functions[item.name] = item
            elif isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
                self.attributes[item.target.id] = _norm(item.annotation)
            elif isinstance(item, ast.Assign):
                for t in item.targets:
                    if isinstance(t, ast.Name):
                        self.attributes[t.id] = None

    def names(self) -> Set[str]:
        return set(self.functions) | set(self.attributes)


class Stub:
    """The top level of a ``.pyi`` (or, for its aliases, of a ``.py``)."""

    def __init__(self, path: Path) -> None:
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        self.functions: Dict[str, ast.FunctionDef] = {}
        self.classes: Dict[str, StubClass] = {}
        self.aliases: Dict[str, str] = {}  # name = <type expression>
        self.variables: Dict[str, str] = {}  # name: <annotation>
        self.imported: Set[str] = set()
        self.all: Optional[List[str]] = None  # __all__ = [...], as a literal
        for node in tree.body:
            if isinstance(node, ast.FunctionDef):
                self.functions[node.name] = node
            elif isinstance(node, ast.ClassDef):
                self.classes[node.name] = StubClass(node)
            elif isinstance(node, ast.Assign):
                for t in node.targets:
                    if isinstance(t, ast.Name):
                        self.aliases[t.id] = _norm(node.value)
                        if t.id == "__all__":
                            self.all = list(ast.literal_eval(node.value))
            elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
                self.variables[node.target.id] = _norm(node.annotation)
            elif isinstance(node, (ast.Import, ast.ImportFrom)):
                for a in node.names:
                    self.imported.add((a.asname or a.name).split(".")[0])

    def names(self) -> Set[str]:
        return set(self.functions) | set(self.classes) | set(self.aliases) | set(self.variables)


@pytest.fixture(scope="module")
def stub() -> Stub:
    assert STUB.is_file(), f"the package has no type stub at {STUB}"
    return Stub(STUB)


def _own_members(cls: type) -> Dict[str, object]:
    """``{name: raw attribute}`` of ``cls`` and its bases, builtins left
    out, public names and :data:`DUNDERS` only."""
    out: Dict[str, object] = {}
    for klass in reversed(cls.__mro__):
        if klass.__module__ == "builtins":
            continue
        for name, value in vars(klass).items():
            if name.startswith("_") and name not in DUNDERS:
                continue
            out[name] = value
    return out


def _runtime_kind(raw: object) -> str:
    if isinstance(raw, property):
        return "property"
    if isinstance(raw, staticmethod):
        return "staticmethod"
    if isinstance(raw, classmethod):
        return "classmethod"
    if inspect.isfunction(raw) or inspect.isbuiltin(raw) or inspect.ismethoddescriptor(raw):
        return "function"
    return "data"


def _callable_of(raw: object) -> Any:
    """The function behind a raw class attribute (whatever it holds)."""
    if isinstance(raw, property):
        return raw.fget
    if isinstance(raw, (staticmethod, classmethod)):
        return raw.__func__
    return raw


def _same_default(stub_default: object, runtime_default: object) -> bool:
    if stub_default is ...:
        return runtime_default is not _EMPTY
    if stub_default is _EMPTY or runtime_default is _EMPTY:
        return stub_default is runtime_default
    if isinstance(stub_default, str) and not isinstance(runtime_default, str):
        return stub_default == repr(runtime_default)
    return type(stub_default) is type(runtime_default) and stub_default == runtime_default


def signature_drift(where: str, fn: ast.FunctionDef, runtime: Callable[..., Any]) -> List[str]:
    """What differs between a stub's ``def`` and the runtime callable."""
    try:
        rt = _runtime_params(runtime)
    except (TypeError, ValueError) as e:
        return [f"{where}: the runtime object has no signature ({e})"]
    st = _stub_params(fn)
    problems = []
    if [p[0] for p in st] != [p[0] for p in rt]:
        return [
            f"{where}: parameters ({', '.join(p[0] for p in st)}) in the stub, "
            f"({', '.join(p[0] for p in rt)}) at runtime"
        ]
    for (name, s_kind, s_def), (_, r_kind, r_def) in zip(st, rt):
        if s_kind != r_kind:
            problems.append(
                f"{where}: `{name}` is {s_kind.description} in the stub, "
                f"{r_kind.description} at runtime"
            )
        if not _same_default(s_def, r_def):
            show: Callable[[object], str] = lambda d: "no default" if d is _EMPTY else f"default {d!r}"  # noqa: E731
            problems.append(f"{where}: `{name}` has {show(s_def)} in the stub, {show(r_def)} at runtime")
    return problems


# ---------------------------------------------------------------------------
# Instances of the result classes, for their instance attributes


def _ring_table(path: Path) -> Path:
    m = tiresweep.Ring().modes(1000.0)
    rows = [
        (int(n), float(1.02 * f), float(eta))
        for n, b, f, eta in zip(m.circ_order, m.branch, m.freq_hz, m.loss_factor)
        if b == "flexural" and 1 <= n <= 5
    ]
    path.write_text("circ_order,freq_hz,loss_factor\n" + "".join(f"{n},{f!r},{e!r}\n" for n, f, e in rows))
    return path


class SmallOptions(TypedDict):
    m_max: int
    n_max: int
    backend: tiresweep.Backend


@pytest.fixture(scope="module")
def instances(tmp_path_factory: pytest.TempPathFactory) -> Dict[str, List[object]]:
    """A few small instances of each class the package returns (both
    models where the attributes depend on the model)."""
    ring, plate = tiresweep.Ring(), tiresweep.Plate()
    small = SmallOptions(m_max=3, n_max=2, backend="cpu")
    table = _ring_table(tmp_path_factory.mktemp("stubs") / "modes.csv")
    return {
        "Ring": [ring],
        "Plate": [plate],
        "Modes": [ring.modes(500.0), plate.modes(500.0, m_max=3, n_max=2)],
        "LoadedModes": [ring.modes(300.0, n_max=20, loaded=True), plate.modes(300.0, m_max=10, n_max=2, loaded=True)],
        "ContactGreen": [ring.contact_green([100.0], n_max=10), plate.contact_green([100.0], m_max=10, n_max=2)],
        "LineMap": [
            ring.line_map([100.0], nx=8, n_max=4, backend="cpu"),
            plate.line_map([100.0], nx=8, **small),
        ],
        "SurfaceMap": [plate.surface_map([100.0], nx=8, ny=2, **small)],
        "TruncationStudy": [plate.truncation([100.0, 200.0], m=[3], n=[2], backend="cpu")],
        "MeasuredFrf": [tiresweep.MeasuredFrf([1.0, 2.0], [1j, 2j], [0.9, 0.8])],
        "FitResult": [ring.fit(measured_modes=table, free=["rho_h_kg_m2"], starts=1, profile=False)],
    }


# ---------------------------------------------------------------------------
# The tests


def _sources(folder: Path) -> List[str]:
    """The package's Python files: its modules and its stub."""
    return sorted(p.name for p in folder.iterdir() if p.suffix in (".py", ".pyi"))


def test_installed_package_is_this_tree() -> None:
    """The package imported is this checkout's, every module and the stub
    (else the runtime compared below is another version: reinstall it,
    ``pip install ./python``)."""
    if PACKAGE.resolve() == SOURCE_TREE.resolve():
        return
    here_files, installed_files = _sources(SOURCE_TREE), _sources(PACKAGE)
    assert installed_files == here_files, (
        f"the installed package has the files {installed_files}, this checkout {here_files}: "
        "reinstall it (pip install ./python)"
    )
    for name in here_files:
        installed, here = PACKAGE / name, SOURCE_TREE / name
        assert installed.read_bytes() == here.read_bytes(), (
            f"{installed} differs from {here}: the installed package is stale; "
            "reinstall it (pip install ./python)"
        )


def test_the_stub_lists_the_runtime_all(stub: Stub) -> None:
    assert stub.all is not None, "the stub has no literal __all__ = [...]"
    assert stub.all == list(tiresweep.__all__), (
        f"__all__ differs: the stub's {stub.all}, the runtime's {tiresweep.__all__}"
    )


def test_every_public_name_has_a_stub_and_every_stub_name_exists(stub: Stub) -> None:
    public = set(tiresweep.__all__)
    missing = sorted(public - stub.names())
    assert not missing, f"public names without a stub: {missing}"
    ghosts = sorted(
        n for n in stub.names() - stub.imported if not n.startswith("_") and not hasattr(tiresweep, n)
    )
    assert not ghosts, (
        f"stub names that do not exist at runtime: {ghosts} (a stub-only alias is named with a leading _)"
    )


def test_functions_match(stub: Stub) -> None:
    problems = []
    for name in sorted(tiresweep.__all__):
        obj = getattr(tiresweep, name)
        if inspect.isclass(obj) or not callable(obj):
            assert name not in stub.functions, f"{name} is a def in the stub, not a function at runtime"
            continue
        if name not in stub.functions:
            problems.append(f"{name}: a function at runtime, no def in the stub")
            continue
        problems += signature_drift(name, stub.functions[name], obj)
    assert not problems, "\n".join(problems)


def test_classes_match(stub: Stub, instances: Dict[str, List[object]]) -> None:
    problems = []
    classes = [n for n in sorted(tiresweep.__all__) if inspect.isclass(getattr(tiresweep, n))]
    assert classes, "no public class"
    for cname in classes:
        cls = getattr(tiresweep, cname)
        sc = stub.classes.get(cname)
        if sc is None:
            problems.append(f"{cname}: a class at runtime, no class in the stub")
            continue
        bases = [b.__name__ for b in cls.__bases__ if not b.__name__.startswith("_") and b is not object]
        if bases != sc.bases:
            problems.append(f"{cname}: bases {sc.bases} in the stub, {bases} at runtime")
        members = _own_members(cls)
        for name, raw in sorted(members.items()):
            kind = _runtime_kind(raw)
            where = f"{cname}.{name}"
            if kind == "data":
                if name not in sc.attributes:
                    problems.append(f"{where}: a class attribute at runtime, not in the stub")
                continue
            fn = sc.functions.get(name)
            if fn is None:
                problems.append(f"{where}: a {kind} at runtime, not in the stub")
                continue
            if _stub_kind(fn) != kind:
                problems.append(f"{where}: a {_stub_kind(fn)} in the stub, a {kind} at runtime")
                continue
            problems += signature_drift(where, fn, _callable_of(raw))
        # The reverse: every name of the stub's class exists at runtime.
        samples = instances.get(cname, [])
        for name in sorted(sc.names()):
            if name.startswith("_") and name not in DUNDERS:
                continue
            if name in sc.functions:
                if inspect.getattr_static(cls, name, None) is None or (
                    name in DUNDERS and name not in members
                ):
                    problems.append(f"{cname}.{name}: in the stub, not defined by the runtime class")
                continue
            if hasattr(cls, name):
                continue
            if not samples:
                problems.append(f"{cname}.{name}: an attribute of the stub; no instance to look on")
            elif not any(hasattr(s, name) for s in samples):
                problems.append(f"{cname}.{name}: an attribute of the stub, on no runtime instance")
    extra = sorted(set(stub.classes) - set(classes))
    problems += [
        f"{n}: a class of the stub, not a public class at runtime"
        for n in extra
        if not n.startswith("_")
    ]
    assert not problems, "\n".join(problems)


def _runtime_top_level() -> Stub:
    """The package's module-level aliases and annotated variables, as one
    top level: each read from the module that defines the object
    ``tiresweep`` exposes under that name (``tiresweep/__init__.py``
    re-exports them from its private modules)."""
    source = inspect.getsourcefile(tiresweep)
    assert source is not None, "the package has no source file"
    runtime = Stub(Path(source))
    missing = object()
    for path in sorted(Path(source).parent.glob("_*.py")):
        module = importlib.import_module(f"tiresweep.{path.stem}")
        defined = Stub(path)
        for table, into in ((defined.aliases, runtime.aliases), (defined.variables, runtime.variables)):
            for name, text in table.items():
                if getattr(tiresweep, name, missing) is getattr(module, name, None):
                    into[name] = text
    return runtime


def test_type_aliases_and_variables_match(stub: Stub) -> None:
    runtime = _runtime_top_level()
    both = sorted(set(stub.aliases) & set(runtime.aliases) - {"__all__"})
    assert "Params" in both, "Params is no longer an alias of both files"
    assert "OCTAVES_HZ" in set(stub.variables) & set(runtime.variables), (
        "OCTAVES_HZ is no longer an annotated variable of both"
    )
    problems = [
        f"alias {n}: `{stub.aliases[n]}` in the stub, `{runtime.aliases[n]}` at runtime"
        for n in both
        if stub.aliases[n] != runtime.aliases[n]
    ]
    for n in sorted(set(stub.variables) & set(runtime.variables)):
        if stub.variables[n] != runtime.variables[n]:
            problems.append(
                f"{n}: annotated `{stub.variables[n]}` in the stub, "
                f"`{runtime.variables[n]}` at runtime"
            )
    assert not problems, "\n".join(problems)


def test_the_check_sees_a_changed_default() -> None:
    """The comparison itself: a default, a name or a kind changed in a
    stub's ``def`` is reported."""

    def f(a: object, b: int = 2, *, c: str = "x") -> None:
        pass

    def parse(src: str) -> ast.FunctionDef:
        node = ast.parse(src).body[0]
        assert isinstance(node, ast.FunctionDef)
        return node

    assert signature_drift("f", parse("def f(a, b=2, *, c='x'): ..."), f) == []
    assert signature_drift("f", parse("def f(a, b=..., *, c='x'): ..."), f) == []
    assert signature_drift("f", parse("def f(a, b=3, *, c='x'): ..."), f)
    assert signature_drift("f", parse("def f(a, b=2.0, *, c='x'): ..."), f)
    assert signature_drift("f", parse("def f(a, b=2, c='x'): ..."), f)
    assert signature_drift("f", parse("def f(a, *, b=2, c='x'): ..."), f)
    assert signature_drift("f", parse("def f(a, c='x', *, b=2): ..."), f)
    assert signature_drift("f", parse("def f(a, b=2): ..."), f)
