"""One scenario run as the TUI does it: run, always write a run directory, never raise.

`execute` runs a scenario in this process; whatever happens (finished, cancelled, a user
mistake, a bug) the outcome is a `Result` written by `console.rundir`, so a cancelled run
leaves a directory marked cancelled with the tables it had reached. The TUI's worker
thread calls `execute_in_child`, which does the same in a child process
(`console.tui.child`) and relays its events, so the scenario cannot hold this
process's GIL.
"""

from __future__ import annotations

import json
import subprocess
import sys
import threading
import time
import traceback
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from common.errors import UserError
from scenarios import Cancelled, Recorder, Result, Scenario
from scenarios.config import config_to_dict

KILL_AFTER_S = 20.0  # a child that ignores Cancel this long is killed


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
    except Exception as exc:  # a failed experiment is shown, not a crash
        events.log(traceback.format_exc())
        result = _partial(scenario, config, events, "failed", f"{type(exc).__name__}: {exc}")
    result.metrics.setdefault("wall_time_s", time.perf_counter() - t0)
    try:
        return Outcome(result, write_run(result, runs_dir, started))
    except Exception as exc:  # reported in the UI
        return Outcome(result, None, f"could not write the run directory: {exc}")


def _relay(header: dict, payload: bytes, events: Recorder) -> None:
    from console.tui.child import figure_from_dict, frame_from

    kind = header["kind"]
    if kind == "progress":
        events.progress(header["done"], header["total"], header["label"])
    elif kind == "log":
        events.log(header["message"])
    elif kind == "table":
        events.table(header["name"], header["rows"])
    elif kind == "frame":
        events.frame(header["name"], frame_from(header, payload))
    elif kind == "figure":
        events.figure(header["name"], figure_from_dict(header["figure"]))


def _stop(process: subprocess.Popen) -> None:
    """Ask the child to cancel; kill it if it has not ended `KILL_AFTER_S` later."""
    try:
        process.stdin.write(b"cancel\n")
        process.stdin.flush()
    except (ValueError, OSError):
        return  # already gone (BrokenPipeError is an OSError)
    try:
        process.wait(KILL_AFTER_S)
    except subprocess.TimeoutExpired:
        process.kill()


def execute_in_child(scenario: Scenario, target: str, config: Any, events: Recorder,
                     runs_dir: Path) -> Outcome:
    """`execute` in `python -m console.tui.child`; `target` is the registry's module:attr.

    `events` gets every event the child reports; its `on_cancel` is set to forward a
    Cancel to the child (see `TuiEvents.cancel`).
    """
    from console.rundir import write_run
    from console.tui.child import read_message

    process = subprocess.Popen(
        [sys.executable, "-m", "console.tui.child"], stdin=subprocess.PIPE,
        stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    job = {"target": target, "config": config_to_dict(config), "runs_dir": str(runs_dir),
           "sys_path": sys.path}
    process.stdin.write((json.dumps(job) + "\n").encode())
    process.stdin.flush()

    def stderr_to_log() -> None:
        for line in process.stderr:
            events.log(line.decode(errors="replace").rstrip())

    logger = threading.Thread(target=stderr_to_log, daemon=True)
    logger.start()
    events.on_cancel = lambda: threading.Thread(target=_stop, args=(process,),
                                                daemon=True).start()
    if events.cancelled:
        events.on_cancel()
    done = None
    while (message := read_message(process.stdout)) is not None:
        header, payload = message
        if header["kind"] == "done":
            done = header
        else:
            _relay(header, payload, events)
    process.wait()
    logger.join(timeout=2)
    for pipe in (process.stdin, process.stdout, process.stderr):
        pipe.close()
    if done is None:  # the child died (killed, or crashed before writing its run)
        status = "cancelled" if events.cancelled else "failed"
        message = f"the scenario's process ended with exit code {process.returncode}"
        result = _partial(scenario, config, events, status, message)
        try:
            return Outcome(result, write_run(result, runs_dir))
        except Exception as exc:  # reported in the UI
            return Outcome(result, None, f"could not write the run directory: {exc}")
    frames = dict(list(events.frames.items())[-1:])
    result = Result(scenario.name, config, status=done["status"], metrics=done["metrics"],
                    tables=dict(events.tables), figures=dict(events.figures), frames=frames,
                    message=done["message"])
    run_dir = Path(done["run_dir"]) if done["run_dir"] else None
    return Outcome(result, run_dir, done["error"])

