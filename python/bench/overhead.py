"""What calling through Python costs over the library alone.

Compares, at N modes x B bins (default 1e5 x 4096, the plate of the
reference tire with n = 1..40, 0 to 2000 Hz, CPU backend):

* problem: ``Plate().mobility(freq_hz, m_max=N/40 - 1, n_max=40,
  backend="cpu")`` timed from Python (argument conversion, building the
  modal set, the GIL released and the work on a worker thread in pieces,
  the result as a numpy array), against ``_bench_native(N, B, 1)``, the
  same ``Problem::new`` + ``Problem::evaluate`` timed inside Rust;
* set: ``modal_mobility(poles, residues, omega, backend="cpu")`` on the
  same modal set, against ``Backend::evaluate`` of it timed inside Rust.

The two are run alternately (A B, B A, A B, ... so that a drift of the
machine's speed cancels), REPS times each, and compared as the ratio of
their medians and as the median of the per-pair ratios: the machine's
spread between separate runs is larger than the difference, so only
alternating runs in one process can tell. Usage::

    python python/bench/overhead.py [--modes 100000] [--bins 4096] [--reps 21]
"""

import argparse
import statistics
import time

import numpy as np

import tiresweep
from tiresweep import _tiresweep


def main():
    a = argparse.ArgumentParser()
    a.add_argument("--modes", type=int, default=100_000)
    a.add_argument("--bins", type=int, default=4096)
    a.add_argument("--reps", type=int, default=21)
    args = a.parse_args()
    n, bins = args.modes, args.bins
    f = np.linspace(0.0, 2000.0, bins)
    omega = 2 * np.pi * f
    plate = tiresweep.Plate()
    poles, residues = plate.modal_set(m_max=n // 40 - 1, n_max=40)
    # The same numbers both ways.
    assert np.array_equal(
        plate.mobility(f, m_max=n // 40 - 1, n_max=40, backend="cpu"),
        tiresweep.modal_mobility(poles, residues, omega, backend="cpu"),
    )
    runs = {
        "problem": lambda: plate.mobility(f, m_max=n // 40 - 1, n_max=40, backend="cpu"),
        "set": lambda: tiresweep.modal_mobility(poles, residues, omega, backend="cpu"),
    }
    print(f"{n} modes x {bins} bins, CPU backend, {args.reps} alternating runs each")
    for what, call in runs.items():
        native, python = [], []
        call()
        _tiresweep._bench_native(n, bins, 1, what)

        def timed_python():
            t0 = time.perf_counter()
            call()
            python.append(time.perf_counter() - t0)

        for k in range(args.reps):
            # A B B A ...: a drift of the machine's speed cancels.
            if k % 2 == 0:
                native.extend(_tiresweep._bench_native(n, bins, 1, what))
                timed_python()
            else:
                timed_python()
                native.extend(_tiresweep._bench_native(n, bins, 1, what))
        mn, mp = statistics.median(native), statistics.median(python)
        pair = statistics.median(p / q for p, q in zip(python, native))
        print(
            f"{what:8s} library {mn * 1e3:8.2f} ms  python {mp * 1e3:8.2f} ms  "
            f"overhead {100 * (mp / mn - 1):+.1f} % of the medians, {100 * (pair - 1):+.1f} % "
            f"median of pairs (spread library {min(native) * 1e3:.1f}-{max(native) * 1e3:.1f} ms, "
            f"python {min(python) * 1e3:.1f}-{max(python) * 1e3:.1f} ms)"
        )


if __name__ == "__main__":
    main()
