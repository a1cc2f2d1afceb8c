"""One scenario run as the TUI does it: run, always write a run directory, never raise.

The worker thread calls `execute`; whatever happens (finished, cancelled, a user mistake,
a bug) the outcome is a `Result` written by `console.rundir`, so a cancelled run leaves a
directory marked cancelled with the tables it had reached.
"""

from __future__ import annotations

import time
import traceback
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from common.errors import UserError
from scenarios import Cancelled, Recorder, Result, Scenario


@dataclass
class Outcome:
    """What the screen shows when a run ends."""

    result: Result
    run_dir: Path | None
    error: str = ""  # why the run directory could not be written, if it could not


def _partial(scenario: Scenario, config: Any, events: Recorder, status: str,
             message: str) -> Result:
    return Result(
        scenario=scenario.name, config=config, status=status, tables=dict(events.tables),
        figures=dict(events.figures), frames=dict(events.frames), message=message,
    )


def execute(scenario: Scenario, config: Any, events: Recorder, runs_dir: Path) -> Outcome:
    """Run `scenario` with `events` and write its run directory under `runs_dir`."""
    from console.rundir import write_run

    started = datetime.now(UTC)
    t0 = time.perf_counter()
    try:
        result = scenario.run(config, events)
    except Cancelled:
        result = _partial(scenario, config, events, "cancelled", "cancelled by the user")
    except UserError as exc:
        result = _partial(scenario, config, events, "failed", str(exc))
    except Exception as exc:
        events.log(traceback.format_exc())
        result = _partial(scenario, config, events, "failed", f"{type(exc).__name__}: {exc}")
    result.metrics.setdefault("wall_time_s", time.perf_counter() - t0)
    try:
        return Outcome(result, write_run(result, runs_dir, started))
    except Exception as exc:
        return Outcome(result, None, f"could not write the run directory: {exc}")
