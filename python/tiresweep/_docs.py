"""The docstrings' shared entries, and the decorators that fill them in.

Every option, error and note that several functions or methods document is
written once, here, in :data:`SHARED`, and a docstring names it by a line
of its own, ``{{key}}``, indented as the entry is to be (the pattern of
pandas' ``_shared_docs``)::

    @fill
    def mobility(self, freq_hz, *, backend="auto", ...):
        '''...

        Parameters
        ----------
        {{backend}}
        '''

:func:`fill` (and :func:`public`, which also names the object's module
``tiresweep``) replaces those lines when the package is imported, so
``help()``, ``inspect.getdoc`` and ``__doc__`` read the whole text. The
documentation site reads docstrings from the source, statically (griffe);
its extension ``docs/griffe_shared_docs.py`` applies the same
:func:`fill_text` to them, so the site shows the same text.

Keys: an option by its name (``backend``, ``drive``), a variant of it by a
suffix (``precision.grouped``, the maps' and studies'; ``ring.n_max``,
``plate.n_max.mobility``); the other sections by theirs (``raises.*``,
``returns.*``, ``notes.*``, ``attributes.*``). An entry may name another
entry in the same way.
"""

from __future__ import annotations

import inspect
import re
from typing import Dict, Optional, TypeVar

_T = TypeVar("_T")

#: The module the public classes and functions name as their own (reprs,
#: pickles, ``help()`` and the documentation's ``tiresweep.Plate``).
PUBLIC_MODULE = "tiresweep"

_RAW: Dict[str, str] = {
    # -----------------------------------------------------------------------
    # Where and how the sums run
    "backend": """
        backend : {"auto", "cpu", "gpu"}, default "auto"
            Where the modal sums run: `"auto"`, a hardware GPU adapter when there
            is one, else the CPU; `"cpu"`, the f64 reference; `"gpu"`, any
            adapter, software ones included ([GpuError][tiresweep.GpuError]
            without one).
    """,
    "precision": """
        precision : {"f32", "f64"}, default "f32"
            The GPU's arithmetic: `"f32"` (compensated) or `"f64"` (needs the
            adapter's `SHADER_F64`). The CPU always runs f64.
    """,
    "precision.grouped": """
        precision : {"f32", "f64"}, default "f32"
            The GPU's arithmetic; the grouped sums of maps and truncation studies
            run in `"f32"` only there. The CPU always runs f64.
    """,
    # -----------------------------------------------------------------------
    # Frequencies
    "freq_hz": """
        freq_hz : array_like
            Frequencies, Hz, any shape, each finite and `>= 0` (converted to
            float64).
    """,
    "freq_hz.line": """
        freq_hz : array_like
            Frequencies, Hz, one-dimensional, each finite and `>= 0`.
    """,
    "fmax_hz.modes": """
        fmax_hz : float, optional
            Highest natural frequency listed, Hz, `>= 0` (default: the parameter
            file's `sweep.fmax_hz`, 2000 Hz for the reference).
    """,
    # -----------------------------------------------------------------------
    # The ring's truncation and points
    "ring.n_max": """
        n_max : int, float or str, optional
            Highest circumferential order: n = 0..n_max, two branches each
            (default: the parameter file's, 100 for the reference).
            `math.inf` or `"inf"`: every n, summed in closed form, on the CPU in
            f64 (documentation: Model, §6 Exact sums over the circumferential
            order).
    """,
    "ring.n_max.modes": """
        n_max : int, float or str, optional
            Highest circumferential order: n = 0..n_max (default: the parameter
            file's, 100 for the reference). `math.inf` or `"inf"`: every n, until
            the flexural branch has passed `fmax_hz`.
    """,
    "ring.n_max.modal_set": """
        n_max : int, optional
            Highest circumferential order: n = 0..n_max (default: the parameter
            file's, 100 for the reference). A whole number: `inf` is refused.
    """,
    "pressure": """
        pressure : {"prestress", "follower"}, optional
            The form of the inflation pressure: `"prestress"` (the source's, the
            reference's) or `"follower"` (the pressure follows the deforming
            surface; documentation: Model, §3 Ring on an elastic foundation).
    """,
    "drive_deg": """
        drive_deg : float, optional
            Angle of the force θ*, degrees (default: the parameter file's, 270).
    """,
    "resp_deg": """
        resp_deg : float, optional
            Angle of the response θ, degrees (default: the drive's).
    """,
    # -----------------------------------------------------------------------
    # The plate's truncation, basis and points
    "plate.m_max": """
        m_max : int, float or str, optional
            Highest circumferential order: m = 0..m_max (default: the parameter
            file's, 1000 for the reference). `math.inf` or `"inf"`: every m,
            summed in closed form, on the CPU in f64 (documentation: Model, §6
            Exact sums over the circumferential order).
    """,
    "plate.m_max.modes": """
        m_max : int, float or str, optional
            Highest circumferential order: m = 0..m_max (default: the parameter
            file's, 1000 for the reference). `math.inf` or `"inf"`: every m up to
            `fmax_hz`.
    """,
    "plate.m_max.modal_set": """
        m_max : int, optional
            Highest circumferential order: m = 0..m_max (default: the parameter
            file's, 1000 for the reference). A whole number: `inf` is refused.
    """,
    "plate.n_max": """
        n_max : int, optional
            Highest transverse order: n = 1..n_max, `>= 1` (default: the
            parameter file's, 40 for the reference).
    """,
    "plate.n_max.mobility": """
        n_max : int, float or str, optional
            Highest transverse order: n = 1..n_max, `>= 1` (default: the
            parameter file's, 40 for the reference). `math.inf` or `"inf"`, with
            `m_max=inf` only: the transverse orders are summed until the
            estimated tail is below `n_tol`.
    """,
    "basis": """
        basis : {"full", "cos"}, optional
            The circumferential shapes: `"full"` (cos + sin, the default,
            rotation invariant) or `"cos"` (the source's family, equal to the
            full basis for a force at `x = 0`; documentation: Model, §2
            Orthotropic plate under tension on a Winkler foundation).
    """,
    "drive": """
        drive : tuple of float, optional
            The force point `(x_m, y_m)`, m: circumferential and transverse
            position (default: the parameter file's, `(0, l_y/2)`, the belt
            centre).
    """,
    "resp": """
        resp : tuple of float, optional
            The response point `(x_m, y_m)`, m (default: the drive).
    """,
    # -----------------------------------------------------------------------
    # Maps
    "nx.line": """
        nx : int, default 1024
            Number of points around the circumference, `>= 1`.
    """,
    # -----------------------------------------------------------------------
    # The rolling and the loaded tire
    "speed_km_h": """
        speed_km_h : float, optional
            Road speed, km/h (default: the parameter file's `[rolling]`, 0): the
            rolling tire seen from the ground, the force and the sensor fixed in
            space while it turns (angles and x are ground coordinates);
            negative turns it the other way; at most ±1000 km/h. At speed the sum runs over the
            signed orders on the CPU in f64, each order's loss signed by its
            rotating-frame frequency; `backend="gpu"` is refused
            (documentation: Model, §9 The rolling tire).
    """,
    "hoop_fraction": """
        hoop_fraction : float, optional
            With a speed: the share χ of the centrifugal load the hoop tension
            carries, 0 to 1 (default 1, the classical rotating ring).
    """,
    "sensor": """
        sensor : {"fixed", "material"}, optional
            With a speed: which reading the mobility is (default "fixed": iω
            times the displacement at the ground-fixed point, a displacement
            probe, the velocity the air sees); "material" is the material
            velocity at that point, i(ω + nΩ) per harmonic n, what a radially
            aimed laser vibrometer reads (documentation: Model, §9).
    """,
    "loaded": """
        loaded : bool, optional
            The tire stands on the road (default: the parameter file's
            `[contact] loaded`, False): the belt held over the contact patch of
            `[contact]` by springs `k_c ΔA (1 + iη_c)`, coupled through the free
            tire's receptances at this truncation (documentation: Model, §10
            The loaded tire). The default drive then moves 139° round from the
            patch centre; a drive or response inside the patch is refused. On
            the CPU in f64; at speed the ground-frame receptances are coupled.
    """,
    "loaded.modes": """
        loaded : bool, optional
            The loaded tire's modes (default: the parameter file's `[contact]
            loaded`): a [LoadedModes][tiresweep.LoadedModes] table (a `Modes`
            with more columns), the modes of the tire held on the patch
            beside the free ones.
    """,
    # -----------------------------------------------------------------------
    # Modal sets
    "poles": """
        poles : array_like
            The poles `Λ_r` in the ω² plane, rad²/s², one-dimensional (converted
            to complex128): `Λ_r = ω_r² (1 + iη_r)`, `Re Λ_r = ω_r²`,
            `Im Λ_r = η_r ω_r²`.
    """,
    "residues": """
        residues : array_like
            The residues `R_r`, 1/kg, one-dimensional, as many as `poles`
            (converted to complex128): for a receptance in m/N, the product of the
            mass-normalised mode shapes at response and drive.
    """,
    "omega": """
        omega : array_like
            Angular frequencies, rad/s, any shape, each `>= 0` and at most
            `2π · 1e9` (converted to float64).
    """,
    # -----------------------------------------------------------------------
    # Returns
    "returns.mobility": """
        numpy.ndarray
            The mobility, m/(N s), complex128 of `freq_hz`'s shape, time
            dependence e^{+iωt}.
    """,
    # -----------------------------------------------------------------------
    # Raises
    "raises.gpu": """
        GpuError
            `backend="gpu"` without an adapter, `precision="f64"` on an adapter
            without `SHADER_F64`, or a device or pipeline error.
    """,
    "raises.grouped_f64": """
        On the GPU, `precision="f64"` on an adapter that has `SHADER_F64`
        (the grouped sums run in f32 only there).
    """,
    "raises.freq_hz_type": """
        TypeError
            `freq_hz` that is not real numbers.
    """,
    "raises.arrays_type": """
        TypeError
            Arrays that are not numbers.
    """,
    "raises.memory.problem": """
        MemoryError
            A problem too large for this machine's memory.
    """,
    "raises.memory.set": """
        MemoryError
            A set too large for this machine's memory.
    """,
    "raises.memory.map": """
        MemoryError
            A map too large for this machine's memory.
    """,
    "raises.memory.omega": """
        MemoryError
            An `omega` too long for this machine's memory.
    """,
    "raises.modes": """
        ValueError
            A bad option or a negative `fmax_hz`, the message naming it.
    """,
    "raises.modal_sum": """
        ValueError
            `poles` and `residues` of different lengths, empty or not
            one-dimensional; a term that is not finite (the message names the
            term); a bad `omega`; a pole `Λ = 0` with `ω = 0` (the sum is
            infinite there); a result that is not finite, naming the bin.
    """,
    "raises.params_file": """
        FileNotFoundError
            A parameter file that does not exist.
    """,
    "raises.params_type": """
        TypeError
            `params` of any other type.
    """,
    "raises.no_file": """
        FileNotFoundError
            No such file.
    """,
    "raises.pandas": """
        ImportError
            pandas is not installed (`pip install pandas`); only this method
            needs it.
    """,
    # -----------------------------------------------------------------------
    # Notes
    "notes.gil_sum": """
        The GIL is released while the sum runs, and Ctrl-C stops it.
    """,
    "notes.gil_map": """
        The GIL is released while the map is computed, and Ctrl-C stops it.
    """,
    "notes.models_compare": """
        Two models are equal when of one kind with the same whole parameter set
        (`to_toml()`), and hash alike. Pickling and copying go through the
        parameter file's text, exact for every value, so a model crosses to
        Dask, joblib or a process pool as itself.
    """,
    # -----------------------------------------------------------------------
    # Attributes of the results
    "attributes.model": """
        model : str
            `"ring"` or `"plate"`.
    """,
    "attributes.source": """
        source : str
            Where the parameters came from, in words.
    """,
    "attributes.freq_hz": """
        freq_hz : numpy.ndarray
            Frequencies, Hz, float64 of shape `[bins]`.
    """,
}

#: The shared entries by key, each dedented (``inspect.cleandoc``).
SHARED: Dict[str, str] = {k: inspect.cleandoc(v) for k, v in _RAW.items()}
del _RAW

#: A line that names an entry: ``{{key}}`` alone, after its indentation.
_PLACEHOLDER = re.compile(r"^(?P<indent>[ ]*)\{\{(?P<key>[a-z0-9_.]+)\}\}[ ]*$", re.MULTILINE)


def fill_text(doc: str, where: str = "a docstring") -> str:
    """``doc``, dedented, with every ``{{key}}`` line replaced by the entry
    ``SHARED[key]`` at that line's indentation (entries may name entries).

    ``KeyError`` for a key that is not in :data:`SHARED`, ``ValueError`` for
    a ``{{`` left anywhere else (a placeholder that is not alone on its line),
    both naming ``where``.
    """

    def entry(m: "re.Match[str]") -> str:
        key = m.group("key")
        if key not in SHARED:
            raise KeyError(f"{where}: no shared docstring entry {{{{{key}}}}} (tiresweep/_docs.py)")
        indent = m.group("indent")
        return "\n".join(indent + line if line else "" for line in SHARED[key].split("\n"))

    text = inspect.cleandoc(doc)
    for _ in range(4):
        text, n = _PLACEHOLDER.subn(entry, text)
        if not n:
            break
    if "{{" in text:
        line = next(l for l in text.split("\n") if "{{" in l)
        raise ValueError(f"{where}: a placeholder that is not alone on its line: {line.strip()!r}")
    return text


def fill(obj: _T) -> _T:
    """Decorator: fills the shared entries of a function's, method's or
    class's docstring (see :func:`fill_text`) and returns the object itself."""
    doc: Optional[str] = getattr(obj, "__doc__", None)
    if doc:
        name = getattr(obj, "__qualname__", repr(obj))
        obj.__doc__ = fill_text(doc, name)
    return obj


def public(obj: _T) -> _T:
    """Decorator of the public classes and functions: :func:`fill`, and
    ``__module__`` set to ``"tiresweep"``, where they are documented,
    pickled and shown (``<class 'tiresweep.Plate'>``), whichever private
    module defines them."""
    fill(obj)
    obj.__module__ = PUBLIC_MODULE
    return obj

