"""The `auto` executor: the local pool when more than one core is free, else serial.

Folds of a protocol are independent and each trains on one thread, so two free cores
run two folds at once; on a busy machine (or one core) a pool only adds its start-up
(3–5 s of spawning workers and importing torch) to the same CPU work. "Free" is
measured when the executor is made: the cores this process may use minus the 1-minute
load average. Either choice gives the same numbers (every worker, like the serial
executor, uses one torch thread), so the choice never changes a run's metrics.
"""

from __future__ import annotations

import math
import os

from executors.base import Executor, cores


def free_cores() -> int:
    """Cores this process may use that the load average leaves idle (at least 0)."""
    return max(0, math.floor(cores() - os.getloadavg()[0] + 0.5))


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
