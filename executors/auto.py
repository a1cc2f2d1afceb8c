"""The `auto` executor: the local pool when more than one core is free, else serial.

Folds of a protocol are independent and each trains on one thread, so two free cores
run two folds at once; on a busy machine (or one core) a pool only adds its start-up
(3–5 s of spawning workers and importing torch) to the same CPU work. "Free" is
measured when the executor is made: the cores this process may use minus those busy.
Busy is the 1-minute load average, unless the CPUs are idler right now (sampled over
`SAMPLE_S` from /proc/stat): a job that has just ended — the previous scenario of
`make run`, say — still weighs about 1 on that average for a minute or two, and it
alone made every back-to-back run serial. Either choice gives the same numbers (every
worker, like the serial executor, uses one torch thread), so the choice never changes a
run's metrics.
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path

from executors.base import Executor, cores

#: how long `busy_cores` watches the CPUs
SAMPLE_S = 0.25


def cpu_times(stat: str, cpus: set[int]) -> tuple[int, int]:
    """(busy, total) clock ticks so far of `cpus`, from the text of /proc/stat (its
    per-CPU lines: user nice system idle iowait irq softirq steal …; idle and iowait
    are not busy)."""
    busy = total = 0
    for line in stat.splitlines():
        name, *fields = line.split()
        if name.startswith("cpu") and name[3:].isdigit() and int(name[3:]) in cpus:
            ticks = [int(v) for v in fields[:8]]
            total += sum(ticks)
            busy += sum(ticks) - ticks[3] - ticks[4]
    return busy, total


def busy_cores(window: float = SAMPLE_S) -> float | None:
    """How many of the cores this process may use were busy over the next `window`
    seconds (None where /proc/stat or the affinity mask is not available)."""
    if not hasattr(os, "sched_getaffinity"):
        return None
    cpus, stat = os.sched_getaffinity(0), Path("/proc/stat")
    try:
        first = cpu_times(stat.read_text(), cpus)
        time.sleep(window)
        second = cpu_times(stat.read_text(), cpus)
    except (OSError, ValueError, IndexError):
        return None
    elapsed = second[1] - first[1]
    return len(cpus) * (second[0] - first[0]) / elapsed if elapsed > 0 else None


def free_cores() -> int:
    """Cores this process may use that are idle (at least 0): the load average's, or the
    CPUs' right now when they are idler than that average says."""
    load = os.getloadavg()[0]
    now = busy_cores()
    busy = load if now is None else min(load, now)
    return max(0, math.floor(cores() - busy + 0.5))


def pool_size(workers: int | None = None) -> int:
    """How many workers `auto` gives a pool now: min(`workers` or every core, free
    cores); 1 or less means serial. `Execution.resolved` records the same choice."""
    return min(workers or cores(), free_cores())


def make_auto(workers: int | None = None, max_attempts: int = 3) -> Executor:
    """A `LocalExecutor` of `pool_size(workers)` workers when that is more than one, else
    a `SerialExecutor`."""
    from executors.local import LocalExecutor
    from executors.serial import SerialExecutor

    pool = pool_size(workers)
    if pool > 1:
        return LocalExecutor(pool, max_attempts)
    return SerialExecutor()
