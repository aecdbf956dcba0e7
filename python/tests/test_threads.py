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
import pytest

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
    ``KeyboardInterrupt`` (failing if it did not): :func:`interrupt_latency`."""
    return interrupt_latency(setup, call, after=1.0)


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


def interrupt_latency(setup: str, call: str, after: float = 1.5) -> float:
    """Runs ``setup``, then ``call`` in a child Python; sends SIGINT
    ``after`` seconds into the call and returns the seconds from the signal
    to the child's ``KeyboardInterrupt`` (both read on the wall clock, so
    the child's exit does not count), failing if the call ended first."""
    code = (
        "import sys, time, numpy as np, tiresweep\n"
        f"{setup}\n"
        "print('ready', flush=True)\n"
        "try:\n"
        f"    {call}\n"
        "    print('not interrupted', flush=True)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted at %.6f' % time.time(), flush=True)\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout is not None  # stdout=PIPE
    assert p.stdout.readline().strip() == "ready"
    time.sleep(after)
    sent = time.time()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 0, err
    assert out.startswith("interrupted at"), out + err
    return float(out.split()[2]) - sent


#: The long calls of the package, each stopped by Ctrl-C within a second:
#: ``(setup, call)``.
LONG_CALLS = {
    "the setup of a batch of a million sets": (
        "f = np.linspace(10.0, 2000.0, 64)\nplates = [tiresweep.Plate()] * 10**6",
        "tiresweep.mobility_batch(plates, f, m_max=1, n_max=1)",
    ),
    "identification at high model orders": (
        "f = np.linspace(100.0, 430.0, 3000)\n"
        "ring = tiresweep.Ring()\n"
        "a = np.arange(24) * 15.0\n"
        "y = np.array([ring.mobility(f, n_max='inf', drive_deg=270.0, resp_deg=x) for x in a])",
        "tiresweep.identify(f, y, a, max_model_order=400)",
    ),
    "the contact Green's functions exact in m": (
        "f = np.linspace(0.0, 2000.0, 20000)",
        "tiresweep.Plate().contact_green(f, m_max='inf')",
    ),
    "the loaded plate at speed exact in m": (
        "f = np.linspace(1.0, 2000.0, 2048)",
        "tiresweep.Plate().mobility(f, loaded=True, speed_km_h=100, m_max='inf')",
    ),
    "the loaded modes to 20 kHz": ("", "tiresweep.Plate().modes(20000, loaded=True)"),
}


@pytest.mark.parametrize("name", sorted(LONG_CALLS))
def test_ctrl_c_stops_every_long_call_within_a_second(name: str) -> None:
    setup, call = LONG_CALLS[name]
    waited = interrupt_latency(setup, call)
    assert waited < 1.0, f"{name}: KeyboardInterrupt {waited:.2f} s after SIGINT"
