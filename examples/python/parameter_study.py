"""A parameter study of the reference tire on Dask.

Six physical quantities of the reference tire are each varied uniformly
within ±spread (default ±10 %), for N variants (default 1000, seeded); the
plate and the ring point mobility of every variant are computed on
``dask.distributed`` workers, in batches, and the median and the 5–95 %
band of the levels (dB re 1 m/(N s)) are plotted.

The six factors scale both models' parameters of that quantity:

* ``mass``: ``rho_h_kg_m2`` (ring and plate);
* ``pressure``: the ring's ``p0_pa`` and the plate's tensions ``tx_n_m``,
  ``ty_n_m`` (the tensions come from the inflation pressure);
* ``bending``: the ring's ``d_nm`` and the plate's ``bx_nm``, ``by_nm``,
  ``bxy_nm``;
* ``membrane``: the ring's ``k_n_m``;
* ``foundation``: the ring's ``kr_n_m3``, ``ktheta_n_m3`` and the plate's
  ``s_n_m3``;
* ``damping``: every loss factor ``eta_*`` of both.

Runs on a ``LocalCluster`` (``--workers`` processes on this machine) by
default, on an existing cluster when given its scheduler::

    python examples/python/parameter_study.py
    python examples/python/parameter_study.py --variants 20 --workers 2
    python examples/python/parameter_study.py --scheduler tcp://10.0.0.5:8786

Every worker needs the ``tiresweep`` package installed (``pip install
./python``) and, for a real cluster, the same version. Writes
``OUT/parameter-study.png`` and ``OUT/parameter-study.npz`` (the factors,
the frequencies and every variant's levels).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import TYPE_CHECKING, Dict, List, Literal, Optional, Sequence, Tuple, TypedDict

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from dask.distributed import Client

    import tiresweep

FloatArray = npt.NDArray[np.float64]

FACTORS = ("mass", "pressure", "bending", "membrane", "foundation", "damping")

RING_KEYS: Dict[str, List[str]] = {
    "mass": ["rho_h_kg_m2"],
    "pressure": ["p0_pa"],
    "bending": ["d_nm"],
    "membrane": ["k_n_m"],
    "foundation": ["kr_n_m3", "ktheta_n_m3"],
    "damping": ["eta_d", "eta_k", "eta_p0", "eta_kr", "eta_ktheta"],
}
PLATE_KEYS: Dict[str, List[str]] = {
    "mass": ["rho_h_kg_m2"],
    "pressure": ["tx_n_m", "ty_n_m"],
    "bending": ["bx_nm", "by_nm", "bxy_nm"],
    "membrane": [],
    "foundation": ["s_n_m3"],
    "damping": ["eta_tx", "eta_ty", "eta_bx", "eta_by", "eta_bxy", "eta_s"],
}


class PlateOptions(TypedDict):
    """The plate's truncation: m = 0..m_max, n = 1..n_max."""

    m_max: int
    n_max: int


class RingOptions(TypedDict):
    """The ring's truncation: n = 0..n_max."""

    n_max: int


class StudyResult(TypedDict):
    """What the study writes to ``parameter-study.npz``."""

    factors: FloatArray  # [variants, 6], the factor of each quantity
    freq_hz: FloatArray  # [bins]
    plate_db: FloatArray  # [variants, bins]
    ring_db: FloatArray  # [variants, bins]


def variant_params(base: Dict[str, float], keys: Dict[str, List[str]], factors: FloatArray) -> Dict[str, float]:
    """``base`` with each quantity's keys scaled by its factor."""
    p = dict(base)
    for name, f in zip(FACTORS, factors):
        for k in keys[name]:
            p[k] = base[k] * float(f)
    return p


def make_models(factors: FloatArray) -> List[Tuple[tiresweep.Plate, tiresweep.Ring]]:
    """The plate and the ring of each variant, built on the client: the
    models themselves go to the workers (they pickle through their
    parameter file, exact for every number)."""
    import tiresweep

    ring0, plate0 = tiresweep.Ring().params, tiresweep.Plate().params
    return [
        (tiresweep.Plate(variant_params(plate0, PLATE_KEYS, f)), tiresweep.Ring(variant_params(ring0, RING_KEYS, f)))
        for f in factors
    ]


def run_batch(
    models: List[Tuple[tiresweep.Plate, tiresweep.Ring]],
    freq_hz: FloatArray,
    plate_opts: PlateOptions,
    ring_opts: RingOptions,
    backend: tiresweep.Backend,
) -> Tuple[FloatArray, FloatArray]:
    """Levels (dB re 1 m/(N s)) of the plate and the ring of each variant of
    the batch: two arrays ``[variants, bins]``. Runs on a worker: on the CPU
    one ``mobility_batch`` per model spreads the batch over the worker's
    cores; on the GPU the variants go one by one."""
    import tiresweep

    plates = [p for p, _ in models]
    rings = [r for _, r in models]
    if backend == "gpu":
        y_plate = np.array([p.mobility(freq_hz, backend="gpu", **plate_opts) for p in plates])
        y_ring = np.array([r.mobility(freq_hz, backend="gpu", **ring_opts) for r in rings])
    else:
        y_plate = tiresweep.mobility_batch(plates, freq_hz, **plate_opts)
        y_ring = tiresweep.mobility_batch(rings, freq_hz, **ring_opts)
    return 20 * np.log10(np.abs(y_plate)), 20 * np.log10(np.abs(y_ring))


def study(client: Client, args: argparse.Namespace) -> StudyResult:
    """Samples the variants, maps the batches of models over the cluster,
    gathers."""
    rng = np.random.default_rng(args.seed)
    factors = 1.0 + args.spread * rng.uniform(-1.0, 1.0, size=(args.variants, len(FACTORS)))
    freq_hz = np.linspace(args.fmin, args.fmax, args.bins)
    plate_opts: PlateOptions = {"m_max": args.m_max, "n_max": args.n_max}
    ring_opts: RingOptions = {"n_max": args.ring_n_max}
    models = make_models(factors)
    batches = [models[i : i + args.batch] for i in range(0, len(models), args.batch)]
    f_future = client.scatter(freq_hz, broadcast=True)
    futures = client.map(
        run_batch, batches, freq_hz=f_future, plate_opts=plate_opts, ring_opts=ring_opts,
        backend=args.backend, pure=False,
    )
    parts = client.gather(futures)
    return {
        "factors": factors,
        "freq_hz": freq_hz,
        "plate_db": np.concatenate([p for p, _ in parts]),
        "ring_db": np.concatenate([r for _, r in parts]),
    }


def plot(result: StudyResult, path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    f = result["freq_hz"]
    fig, ax = plt.subplots(figsize=(9, 5), dpi=110)
    # The models' colours of the tool's own pictures (plot::style::PLATE and
    # plot::style::RING), so that a model looks the same in every picture.
    key: Literal["plate_db", "ring_db"]
    for key, label, colour in (("plate_db", "plate", "#d62728"), ("ring_db", "ring", "#1f77b4")):
        lo, med, hi = np.percentile(result[key], [5, 50, 95], axis=0)
        ax.fill_between(f, lo, hi, color=colour, alpha=0.25, lw=0, label=f"{label}, 5-95 %")
        ax.plot(f, med, color=colour, lw=1.5, label=f"{label}, median")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("|Y| (dB re 1 m/(N s))")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def parse(argv: Optional[Sequence[str]] = None) -> argparse.Namespace:
    a = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    a.add_argument("--variants", type=int, default=1000, help="number of tire variants (default 1000)")
    a.add_argument("--spread", type=float, default=0.10, help="relative spread of each factor (default 0.10: ±10 %%)")
    a.add_argument("--seed", type=int, default=0)
    a.add_argument("--scheduler", help="address of an existing dask scheduler (default: a LocalCluster)")
    a.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    a.add_argument("--batch", type=int, default=25, help="variants per task (default 25)")
    a.add_argument("--fmin", type=float, default=10.0)
    a.add_argument("--fmax", type=float, default=2000.0)
    a.add_argument("--bins", type=int, default=400)
    a.add_argument("--m-max", type=int, default=1000, help="plate truncation m = 0..M (default 1000)")
    a.add_argument("--n-max", type=int, default=40, help="plate truncation n = 1..N (default 40)")
    a.add_argument("--ring-n-max", type=int, default=100)
    a.add_argument("--backend", default="auto", choices=["auto", "cpu", "gpu"])
    a.add_argument("--out", type=Path, default=Path("tiresweep-out"))
    return a.parse_args(argv)


def main(argv: Optional[Sequence[str]] = None) -> StudyResult:
    args = parse(argv)
    from dask.distributed import Client, LocalCluster

    t0 = time.perf_counter()
    if args.scheduler:
        cluster = None
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(
            n_workers=args.workers, threads_per_worker=1, processes=True,
            host="127.0.0.1", dashboard_address=None,
        )
        client = Client(cluster)
    try:
        result = study(client, args)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    secs = time.perf_counter() - t0
    args.out.mkdir(parents=True, exist_ok=True)
    np.savez(args.out / "parameter-study.npz", **result)
    title = (
        f"{args.variants} variants, six factors each ±{100 * args.spread:g} % "
        f"({', '.join(FACTORS)})"
    )
    plot(result, args.out / "parameter-study.png", title)
    print(
        f"{args.variants} variants x 2 models x {args.bins} bins in {secs:.1f} s on "
        f"{'the scheduler at ' + args.scheduler if args.scheduler else f'a LocalCluster of {args.workers} workers'}; "
        f"wrote {args.out / 'parameter-study.png'} and {args.out / 'parameter-study.npz'}"
    )
    return result


if __name__ == "__main__":
    main()
