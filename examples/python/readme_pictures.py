"""The README's main pictures, drawn with matplotlib from the Python API.

* ``mobility.png``: the point mobility of the reference tire at the belt
  centre, ring (202 terms) and plate (40,040 (m, n) pairs), magnitude and
  phase, with the infinite-plate levels (``tiresweep sweep``);
* ``dispersion-quarter.png``: the wavenumber-frequency transform of the
  plate's line map with the force and the line at y = l_y/4, every
  transverse order a branch from its cut-on (``tiresweep map line
  --drive-y 0.0475 --y 0.0475``);
* ``surface-400hz.png``: the operating deflection shape over the tread at
  400 Hz (``tiresweep map surface``);
* ``truncation-convergence.png``: the rms level error of each truncation
  (M, N) against the exact sum (``tiresweep truncation``).

Usage::

    python examples/python/readme_pictures.py [--out DIR] [--quick]

``--quick`` uses coarser grids (for the test suite); the pictures keep their
shape.
"""

from __future__ import annotations

import argparse
import types
from pathlib import Path
from typing import Optional, Sequence

import numpy as np
import numpy.typing as npt

import tiresweep


# The models' colours of the tool's own pictures (plot::style::RING and
# plot::style::PLATE), so that a model looks the same in every picture.
RING = "#1f77b4"
PLATE = "#d62728"


def db(y: npt.ArrayLike) -> npt.NDArray[np.float64]:
    with np.errstate(divide="ignore"):
        return 20 * np.log10(np.abs(y))


def mobility(plt: types.ModuleType, out: Path, bins: int) -> None:
    f = np.linspace(0.0, 2000.0, bins)
    ring, plate = tiresweep.Ring(), tiresweep.Plate()
    y_ring = ring.mobility(f)
    y_plate = plate.mobility(f)
    inf_plate = plate.infinite_mobility(f)
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(9, 6.5), dpi=110,
                                 gridspec_kw={"height_ratios": [2, 1]})
    a1.plot(f, db(y_ring), color=RING, label="ring (202 terms)")
    a1.plot(f, db(y_plate), color=PLATE, label="plate (40,040 (m, n) pairs)")
    a1.plot(f, db(inf_plate), "k--", lw=1, label="infinite plate (T, s; undamped)")
    a1.axhline(db(plate.infinite_bending_level()), color="0.5", ls=":", label="infinite plate, pure bending")
    a1.set_ylabel("|Y| (dB re 1 m/(N s))")
    a1.set_title("Radial point mobility of the tire")
    a1.legend(loc="lower right")
    a1.grid(True, alpha=0.3)
    a2.plot(f, np.degrees(np.angle(y_ring)), color=RING)
    a2.plot(f, np.degrees(np.angle(y_plate)), color=PLATE)
    a2.set_ylabel("phase (degrees)")
    a2.set_xlabel("frequency (Hz)")
    a2.set_ylim(-180, 180)
    a2.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "mobility.png")
    plt.close(fig)


def dispersion(plt: types.ModuleType, out: Path, bins: int, nx: int) -> None:
    plate = tiresweep.Plate()
    y0 = plate.params["ly_m"] / 4
    f = np.linspace(0.0, 2000.0, bins)
    m = plate.line_map(f, y_m=y0, nx=nx, drive=(0.0, y0))
    half = nx // 2
    k = m.k_rad_m[half:]
    keep = k <= 60.0
    level = db(m.k[:, half:][:, keep])
    top = np.nanmax(level[np.isfinite(level)])
    fig, ax = plt.subplots(figsize=(8, 6), dpi=110)
    im = ax.pcolormesh(k[keep], f, level, vmin=top - 60, vmax=top, shading="auto", cmap="viridis")
    fig.colorbar(im, label="|K| (dB re 1 m/(N s))")
    ax.set_xlabel("circumferential wavenumber k (rad/m)")
    ax.set_ylabel("frequency (Hz)")
    ax.set_title("Wavenumber-frequency transform, force and line at l_y/4")
    fig.tight_layout()
    fig.savefig(out / "dispersion-quarter.png")
    plt.close(fig)


def surface(plt: types.ModuleType, out: Path, nx: int, ny: int) -> None:
    plate = tiresweep.Plate()
    s = plate.surface_map([400.0], nx=nx, ny=ny)
    level = db(s.y[0])
    top = np.nanmax(level[np.isfinite(level)])
    fig, ax = plt.subplots(figsize=(9, 3.5), dpi=110)
    im = ax.pcolormesh(s.x_m, s.y_m, level, vmin=top - 50, vmax=top, shading="auto", cmap="magma")
    fig.colorbar(im, label="|Y| (dB re 1 m/(N s))")
    ax.set_xlabel("x, around the circumference (m)")
    ax.set_ylabel("y, across the tread (m)")
    ax.set_title("Plate mobility over the tread at 400 Hz (force at x0 = 0, y0 = l_y/2)")
    fig.tight_layout()
    fig.savefig(out / "surface-400hz.png")
    plt.close(fig)


def convergence(plt: types.ModuleType, out: Path, bins: int, quick: bool) -> None:
    ms = [10, 30, 100, 300, 1000] if quick else [10, 19, 35, 66, 125, 236, 446, 843, 1594, 4000]
    ns = [1, 5, 20] if quick else [1, 2, 5, 10, 20, 50, 100, 200]
    t = tiresweep.Plate().truncation(np.linspace(0.0, 2000.0, bins), m=ms, n=ns)
    fig, ax = plt.subplots(figsize=(8, 5.5), dpi=110)
    for j, n in enumerate(t.n):
        ax.loglog(t.m + 1, t.rms_db[:, j], "-o", ms=3, color=f"C{j % 10}", label=f"N = {n}")
        ax.loglog(t.m + 1, t.rms_db_residual[:, j], "--", color=f"C{j % 10}")
    ax.set_xlabel("M + 1, circumferential orders kept")
    ax.set_ylabel("rms level error (dB); dashed: with the static residual")
    ax.set_title(f"Truncation error against the exact sum (every m, n = 1..{t.reference_n_max})")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(out / "truncation-convergence.png")
    plt.close(fig)


def main(argv: Optional[Sequence[str]] = None) -> None:
    a = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    a.add_argument("--out", type=Path, default=Path("tiresweep-out/python"))
    a.add_argument("--quick", action="store_true", help="coarser grids (for tests)")
    args = a.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    args.out.mkdir(parents=True, exist_ok=True)
    q = args.quick
    mobility(plt, args.out, 201 if q else 2001)
    dispersion(plt, args.out, 64 if q else 512, 128 if q else 1024)
    surface(plt, args.out, 64 if q else 256, 12 if q else 48)
    convergence(plt, args.out, 65 if q else 512, q)
    print(f"wrote mobility.png, dispersion-quarter.png, surface-400hz.png, truncation-convergence.png in {args.out}")


if __name__ == "__main__":
    main()
