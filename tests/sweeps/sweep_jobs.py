"""Module-level jobs for the executor tests (workers import them by name)."""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

from scenarios.sweeps import job_events


def square(x: int) -> int:
    return x * x


def report_progress(steps: int) -> int:
    events = job_events()
    events.log("hello from the worker")
    for i in range(steps):
        events.progress(i + 1, steps, f"step {i + 1}")
    return os.getpid()


def fail(message: str) -> None:
    raise ValueError(message)


def die_once(marker: str, value: int) -> int:
    """Kills its own worker process mid-job the first time it runs, returns `value` after.

    The pause lets the worker's "started" message leave first, as in a real mid-cell death.
    """
    path = Path(marker)
    if not path.exists():
        path.write_text("died")
        time.sleep(0.5)
        os.kill(os.getpid(), signal.SIGKILL)
    return value


def die_always() -> None:
    time.sleep(0.2)
    os.kill(os.getpid(), signal.SIGKILL)
