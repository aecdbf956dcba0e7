"""Long calls release the GIL (another Python thread makes progress while
one runs) and stop on Ctrl-C with KeyboardInterrupt."""

import os
import signal
import subprocess
import sys
import threading
import time
from typing import List, TypedDict

import numpy as np

import tiresweep


class LongCall(TypedDict):
    m_max: int
    n_max: int
    backend: tiresweep.Backend


# About 1 s of CPU work: 4e5 modes x 8192 bins.
LONG = LongCall(m_max=9999, n_max=40, backend="cpu")
FREQS = np.linspace(0.0, 2000.0, 8192)


def test_gil_is_released_during_a_long_call() -> None:
    ticks: List[float] = []
    stop = threading.Event()

    def spin() -> None:
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=spin)
    t.start()
    try:
        time.sleep(0.05)
        start = time.perf_counter()
        y = tiresweep.Plate().mobility(FREQS, **LONG)
        end = time.perf_counter()
    finally:
        stop.set()
        t.join()
    assert y.shape == FREQS.shape
    during = [x for x in ticks if start < x < end]
    # The other thread ran throughout: at least one tick per 50 ms of the call
    # (with the GIL held it would tick zero times).
    assert end - start > 0.2, "the call was too short to tell"
    assert len(during) >= (end - start) / 0.05, (len(during), end - start)


def seconds_to_interrupt(setup: str, call: str) -> float:
    """Runs ``setup``, then ``call`` in a child Python; sends SIGINT a second
    into the call and returns how long the child took to raise
    ``KeyboardInterrupt`` (failing if it did not)."""
    code = (
        "import sys, time, numpy as np, tiresweep\n"
        f"{setup}\n"
        "print('ready', flush=True)\n"
        "t0 = time.perf_counter()\n"
        "try:\n"
        f"    {call}\n"
        "    print('not interrupted', flush=True)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted after %.2f s' % (time.perf_counter() - t0), flush=True)\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout is not None  # stdout=PIPE
    assert p.stdout.readline().strip() == "ready"
    time.sleep(1.0)
    sent = time.perf_counter()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    waited = time.perf_counter() - sent
    assert p.returncode == 0, err
    assert out.startswith("interrupted after"), out + err
    return waited


def test_ctrl_c_interrupts_a_long_call() -> None:
    # The call stops at the next piece (about 30 ms of work), not at the end
    # of the 100 calls (a minute or more).
    waited = seconds_to_interrupt(
        "f = np.linspace(0.0, 2000.0, 8192)",
        "for _ in range(100): tiresweep.Plate().mobility(f, m_max=9999, n_max=40, backend='cpu')",
    )
    assert waited < 5.0, waited


def test_ctrl_c_interrupts_a_batch() -> None:
    """A batch of large sets stops at the next piece of bins, not at the end
    of a group of sets (several seconds of work here)."""
    waited = seconds_to_interrupt(
        "f = np.linspace(0.0, 2000.0, 16384)\n"
        "plates = [tiresweep.Plate({'tx_n_m': 5e4 + 1e3 * k}) for k in range(8)]",
        "tiresweep.mobility_batch(plates, f, m_max=9999, n_max=40)",
    )
    assert waited < 5.0, waited
