"""What the benchmarks print of the machine beside their figures: the load average, the
kernel's CPU pressure, and how fast two fixed pieces of work run right now.

This machine is a virtual one whose cores run at a speed that changes over the day (a
neighbour on the host, the host's clock): the same command on the same code has taken
1.5x to 2x as long an hour apart with the machine otherwise idle. ``speed()`` times a
fixed piece of pure-Python work (ten million additions in a loop, best of three), and
``objects()`` one on many Python objects, so that figures taken at different times can
be compared: a figure is only worth setting beside another taken at about the same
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


def objects(runs: int = 3) -> float:
    """Seconds of CPU a JSON round trip of 200,000 small dicts takes, best of ``runs``:
    work on many Python objects with a working set of tens of MB, as generating code
    and reading logs are. It slows down when a neighbour on the host takes the shared
    caches, which the reference loop (a few cache lines) does not see."""
    import json

    data = [{"id": i, "name": f"field{i}", "v": [i, i * 2.5, str(i)]} for i in range(200_000)]
    best = float("inf")
    for _ in range(runs):
        t = time.process_time()
        json.loads(json.dumps(data))
        best = min(best, time.process_time() - t)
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
        f"a JSON round trip of 200,000 dicts {objects():.2f} s"
    )
