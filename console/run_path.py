"""The one run path: run a scenario, keep what it reached, write its run directory.

`hri run`, `hri run-all`, the TUI's run process and every sweep cell go through here, so
a run ends the same way whoever started it: finished → status `ok`; cancelled (or Ctrl-C)
→ `cancelled` with the tables, figures and frames the events had reached; a `UserError`
mid-run → `failed` with its message; any other exception → `failed` with `Type: text`
and a `traceback.txt` in the run directory.

It is split in two because a sweep cell runs on a worker that must not write files:
`run_scenario` (never raises, except `KeyboardInterrupt`) returns a `Result`, and
`record` writes it where the submitting process decides. `run_and_record` is both.
"""

from __future__ import annotations

import time
import traceback
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from common.errors import UserError
from console.rundir import write_run
from executors import Execution
from scenarios.events import Cancelled, Events, Figure
from scenarios.result import Result
from scenarios.spec import Scenario

TRACEBACK = "traceback.txt"
CANCELLED = "cancelled by the user"
INTERRUPTED = "interrupted (Ctrl-C)"


@dataclass
class Recorded:
    """How a run ended and where it was written (`run_dir` None: see `error`)."""

    result: Result
    run_dir: Path | None
    error: str = ""  # why the run directory could not be written, if it could not

    @property
    def crashed(self) -> bool:
        """Failed by a bug (an exception other than `UserError`): it left a traceback."""
        return self.result.status == "failed" and TRACEBACK in self.result.files


class KeptEvents(Events):
    """Forwards every event to `inner` and keeps the latest table, figure and frame of
    each name, so a run that stops early is recorded with what it had reached — whatever
    kind of `Events` the caller gave (a console printer, the TUI's bridge, a pipe)."""

    def __init__(self, inner: Events) -> None:
        super().__init__()
        self.inner = inner
        self.tables: dict[str, list[dict]] = {}
        self.figures: dict[str, Figure] = {}
        self.frames: dict[str, np.ndarray] = {}

    def progress(self, done: float, total: float, label: str = "") -> None:
        self.inner.progress(done, total, label)

    def log(self, message: str) -> None:
        self.inner.log(message)

    def table(self, name: str, rows: list[dict]) -> None:
        self.tables[name] = [dict(row) for row in rows]  # the scenario may mutate its own
        self.inner.table(name, rows)

    def figure(self, name: str, figure: Any) -> None:
        self.figures[name] = figure
        self.inner.figure(name, figure)

    def frame(self, name: str, rgb: Any) -> None:
        self.frames[name] = rgb
        self.inner.frame(name, rgb)

    # cancelling belongs to the wrapped events (the front end cancels those)
    def check_cancelled(self) -> None:
        self.inner.check_cancelled()

    def cancel(self) -> None:
        self.inner.cancel()

    @property
    def cancelled(self) -> bool:
        return self.inner.cancelled

    def partial(self, scenario: str, config: Any, status: str, message: str) -> Result:
        """A `Result` of what the events had reached when the run stopped."""
        return Result(scenario, config, status=status, tables=dict(self.tables),
                      figures=dict(self.figures), frames=dict(self.frames), message=message)


def run_scenario(scenario: Scenario, config: Any, events: Events,
                 execution: Execution | None = None) -> Result:
    """Run and time `scenario`; every ending becomes a `Result` (see the module doc).

    `KeyboardInterrupt` is let through: the process is being stopped, and its owner (a
    sweep, `run_and_record`) decides what that means.
    """
    kept = events if isinstance(events, KeptEvents) else KeptEvents(events)
    t0 = time.perf_counter()
    try:
        result = scenario.execute(config, kept, execution)
    except Cancelled:
        result = kept.partial(scenario.name, config, "cancelled", CANCELLED)
    except UserError as exc:
        result = kept.partial(scenario.name, config, "failed", str(exc))
    except Exception as exc:  # a bug or a failed experiment: recorded, not a crash
        result = kept.partial(scenario.name, config, "failed", f"{type(exc).__name__}: {exc}")
        result.files[TRACEBACK] = traceback.format_exc()
    result.metrics.setdefault("wall_time_s", time.perf_counter() - t0)
    return result


def record(result: Result, runs_dir: str | Path, started: datetime | None = None,
           execution: Execution | None = None) -> Recorded:
    """Write `result`'s run directory under `runs_dir` (with how it was executed: the
    `Execution` the run was given, resolved); a directory that cannot be written is
    reported in `error`, not raised."""
    try:
        return Recorded(result, write_run(result, runs_dir, started, execution))
    except Exception as exc:  # a full disk, a read-only folder: said, not a traceback
        return Recorded(result, None, f"could not write the run directory: "
                                      f"{type(exc).__name__}: {exc}")


def run_and_record(scenario: Scenario, config: Any, events: Events, runs_dir: str | Path,
                   execution: Execution | None = None) -> Recorded:
    """Run `scenario` and always write its run directory; never raises. Ctrl-C ends the
    run as `cancelled` (message `INTERRUPTED`) with what it had reached.

    `execution` is resolved first (`auto` → `local` with its pool size, or `serial`), so
    the scenario runs on, and results.json records, the one executor chosen.
    """
    kept = KeptEvents(events)
    started = datetime.now(UTC)
    execution = (execution or Execution()).resolved()
    try:
        result = run_scenario(scenario, config, kept, execution)
    except KeyboardInterrupt:
        result = kept.partial(scenario.name, config, "cancelled", INTERRUPTED)
    return record(result, runs_dir, started, execution)
