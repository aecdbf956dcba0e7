"""The plate's closed form (exact in m) in tiresweep against the same
algorithm written in numpy, timed side by side in one process.

The numpy version is what a user could write in an afternoon: per
transverse order n, vectorised over the bins, the roots of
``P_n(u) = Bx u^2 + b1 u + b0(omega)`` by the cancellation-free quadratic
formula, ``kappa = sqrt(u)`` with ``Im kappa >= 0``, and the lattice
Green's function ``g(u, xi) = (i L / 2 kappa) (e^{i kappa xi} +
e^{i kappa (L - xi)}) / (1 - e^{i kappa L})`` at both roots; the sum over m
is ``(g(u1) - g(u2)) / (Bx (u1 - u2))`` (docs/model.md, section 6). Both give
the same numbers (checked here to 1e-12 of the largest value).

The runs alternate (A B, B A, ...) so that a drift of the machine's speed
cancels, each timing repeated to last at least 50 ms; the script prints the median times and their ratio for the
binding on every core, on one thread (a second process with
RAYON_NUM_THREADS=1), and for the whole command (``tiresweep sweep``,
writing its CSV and picture) against the numpy computation alone. Run on
demand, not in CI::

    python benches/exact_vs_numpy.py [--bins 4096] [--orders 40,200,1000] [--reps 7]
"""

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import tiresweep


def numpy_plate(p, n_max, freq_hz, x0, y0, x, y):
    """The plate's mobility, exact in m, transverse orders 1..n_max, full
    basis, m/(N s)."""
    w = 2 * np.pi * np.asarray(freq_hz, dtype=float)
    lx, ly, rho = p["lx_m"], p["ly_m"], p["rho_h_kg_m2"]

    def damped(k):
        return p[k] * (1 + 1j * p["eta_" + k.split("_")[0]])

    bx = damped("bx_nm")
    xi = (x - x0) % lx
    total = np.zeros_like(w, dtype=complex)
    for n in range(1, n_max + 1):
        t = np.sin(n * np.pi * y / ly) * np.sin(n * np.pi * y0 / ly)
        if t == 0.0:
            continue
        kn2 = (np.pi * n / ly) ** 2
        b1 = damped("tx_n_m") + 2 * damped("bxy_nm") * kn2
        b0 = damped("ty_n_m") * kn2 + damped("by_nm") * kn2**2 + damped("s_n_m3") - rho * w**2
        s = np.sqrt(b1 * b1 - 4 * bx * b0)
        s = np.where((np.conj(b1) * s).real < 0, -s, s)
        q = -(b1 + s) / 2
        sn = 0
        for u, sign in ((q / bx, 1), (b0 / q, -1)):
            k = np.sqrt(u)
            k = np.where(k.imag < 0, -k, k)
            if xi == 0.0:
                # At the drive line one exponential per root.
                e = np.exp(1j * k * lx)
                g = 1j * lx / (2 * k) * (1 + e) / (1 - e)
            else:
                g = 1j * lx / (2 * k) * (np.exp(1j * k * xi) + np.exp(1j * k * (lx - xi))) / (1 - np.exp(1j * k * lx))
            sn = sn + sign * g
        # bx (u1 - u2) = -s
        total += t * sn / -s
    return 1j * w * total * 2 / (lx * ly)


def timed(f, inner=1):
    t = time.perf_counter()
    for _ in range(inner):
        f()
    return (time.perf_counter() - t) / inner


def inner_for(f):
    """Repetitions per timing so that each lasts at least 50 ms."""
    return max(1, int(0.05 / max(timed(f), 1e-6)))


def alternate(a, b, reps):
    ia, ib = inner_for(a), inner_for(b)
    ta, tb = [], []
    for r in range(reps):
        if r % 2 == 0:
            ta.append(timed(a, ia))
            tb.append(timed(b, ib))
        else:
            tb.append(timed(b, ib))
            ta.append(timed(a, ia))
    return statistics.median(ta), statistics.median(tb)


def one_thread(bins, n, reps):
    """The binding's median time on one thread, in a child process."""
    code = (
        "import time, statistics, numpy as np, tiresweep\n"
        f"f = np.linspace(1.0, 3000.0, {bins}); p = tiresweep.Plate(); ly = p.params['ly_m']\n"
        f"run = lambda: p.mobility(f, m_max='inf', n_max={n}, drive=(0.0, ly / 2), resp=(0.0, ly / 2), backend='cpu')\n"
        "run(); t = time.perf_counter(); run(); k = max(1, int(0.05 / (time.perf_counter() - t))); ts = []\n"
        f"for _ in range({reps}):\n"
        "    t = time.perf_counter()\n"
        "    for _ in range(k): run()\n"
        "    ts.append((time.perf_counter() - t) / k)\n"
        "print(statistics.median(ts))\n"
    )
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    return float(out.stdout.strip())


def main():
    a = argparse.ArgumentParser()
    a.add_argument("--bins", type=int, default=4096)
    a.add_argument("--orders", default="40,200,1000")
    a.add_argument("--reps", type=int, default=7)
    a.add_argument("--command", default=shutil.which("tiresweep") or "target/release/tiresweep")
    args = a.parse_args()
    f = np.linspace(1.0, 3000.0, args.bins)
    plate = tiresweep.Plate()
    p = plate.params
    ly = p["ly_m"]
    centre = (0.0, ly / 2)
    print(f"plate exact in m, {args.bins} bins 1..3000 Hz, drive = response = belt centre; "
          f"cpu: {tiresweep.backend_info('cpu') if hasattr(tiresweep, 'backend_info') else ''}")
    print(f"{'N':>6} {'tiresweep':>10} {'1 thread':>10} {'numpy':>10} {'ratio':>7} {'ratio, 1 thread':>16} {'agree':>9}")
    for n in [int(x) for x in args.orders.split(",")]:
        ours = lambda: plate.mobility(f, m_max="inf", n_max=n, drive=centre, resp=centre, backend="cpu")
        theirs = lambda: numpy_plate(p, n, f, 0.0, ly / 2, 0.0, ly / 2)
        y, z = ours(), theirs()
        agree = np.max(np.abs(y - z)) / np.max(np.abs(z))
        assert agree < 1e-12, f"the two disagree by {agree:.1e}"
        t_ours, t_np = alternate(ours, theirs, args.reps)
        t_one = one_thread(args.bins, n, args.reps)
        print(f"{n:>6} {t_ours:>9.4f}s {t_one:>9.4f}s {t_np:>9.4f}s {t_np / t_ours:>6.1f}x {t_np / t_one:>15.1f}x {agree:>9.1e}")
    if os.path.exists(args.command):
        n = 200
        out = tempfile.mkdtemp()
        cmd = [args.command, "sweep", "--model", "plate", "--backend", "cpu", "--m-max", "inf",
               "--n-max", str(n), "--bins", str(args.bins), "--fmin", "1", "--fmax", "3000",
               "--drive-x", "0", "--drive-y", str(ly / 2), "--resp-x", "0", "--resp-y", str(ly / 2),
               "--quiet", "--out", out]
        whole = lambda: subprocess.run(cmd, check=True, capture_output=True)
        theirs = lambda: numpy_plate(p, n, f, 0.0, ly / 2, 0.0, ly / 2)
        t_cmd, t_np = alternate(whole, theirs, args.reps)
        shutil.rmtree(out, ignore_errors=True)
        print(f"whole command at N = {n} (CSV and picture written): {t_cmd:.4f} s; numpy computation alone {t_np:.4f} s; ratio {t_np / t_cmd:.1f}x")
    else:
        print(f"(no {args.command}: the whole-command comparison skipped; build it with cargo build --release)")


if __name__ == "__main__":
    main()
