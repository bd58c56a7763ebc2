"""What the benchmarks print of the machine beside their figures: the load average, the
kernel's CPU pressure, and the speed of one core and of the memory right now.

This machine is a virtual one whose cores run at a speed that changes over the day (a
neighbour on the host, the host's clock): the same command on the same code has taken
1.5x to 2x as long an hour apart with the machine otherwise idle. ``speed()`` times a
fixed piece of pure-Python work (ten million additions in a loop, best of three), and
``memory()`` a gather far beyond the caches, so that figures taken at different times
can be compared: a figure is only worth setting beside another taken at about the same
speeds.
"""

from __future__ import annotations

import os
import time

#: the reference work: additions in a Python loop
STEPS = 10_000_000


def speed(runs: int = 3) -> float:
    """Seconds of CPU the reference work takes on one core, best of ``runs``."""
    best = float("inf")
    for _ in range(runs):
        t = time.process_time()
        s = 0
        for i in range(STEPS):
            s += i
        best = min(best, time.process_time() - t)
    return best


def memory(runs: int = 3) -> float:
    """Seconds a random gather of 4 million 8-byte values (a 32 MB table, far beyond the
    caches) takes, best of ``runs``: the memory side of the machine's speed, which the
    reference loop does not see."""
    import numpy as np

    rng = np.random.default_rng(1)
    table = np.arange(4_000_000, dtype=np.int64)
    order = rng.permutation(len(table))
    best = float("inf")
    for _ in range(runs):
        t = time.perf_counter()
        table[order].sum()
        best = min(best, time.perf_counter() - t)
    return best


def pressure() -> str:
    """The kernel's CPU pressure (the share of the last 10 s in which some task waited
    for a core), "?" where /proc/pressure is not there: on a shared machine the load
    average misses a neighbour that takes a core for part of a run."""
    try:
        with open("/proc/pressure/cpu") as f:
            first = f.readline().split()
        return dict(kv.split("=") for kv in first[1:])["avg10"] + " %"
    except (OSError, KeyError, ValueError):
        return "?"


def line() -> str:
    """One line: cores, load average, CPU pressure and the reference work's time."""
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    return (
        f"{os.cpu_count()} cores, load average {load}, CPU pressure {pressure()}; "
        f"reference work: ten million Python additions {speed():.2f} s of CPU, "
        f"a random gather from 32 MB {memory() * 1e3:.0f} ms"
    )
