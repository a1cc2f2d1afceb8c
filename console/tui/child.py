"""A scenario run in its own process, talking to the TUI over a pipe.

Why a process: scenario code spends long stretches in C (scipy, MuJoCo, PyBullet's
renderer) that keep the GIL; in a thread that freezes the UI for hundreds of
milliseconds. A child process has its own GIL, so the event loop only ever waits for
its own work.

The child runs the scenario through the one run path (`console.run_path`), serially, and
writes the run directory itself; it sends every event, then the final tables and a
`done` message, in the format of `console.tui.child_protocol`. Anything the scenario or
a C library prints goes to stderr, which the parent shows in the log. Run as
`python -m console.tui.child`.

A job without a `runs_dir` asks for the run's plan instead (`scenarios.plan.make_plan`:
the Configure screen's wall-time estimate): the child sends one `plan` message — the
plan, or the one line that says why there is none — and writes nothing.
"""

from __future__ import annotations

import importlib
import json
import os
import sys
import threading
from pathlib import Path
from typing import BinaryIO

import numpy as np

from common.errors import UserError
from console.run_path import run_and_record
from console.tui.child_protocol import figure_to_dict, write_message
from console.tui.session import EXECUTION
from scenarios.events import Cancelled, Events, Figure


class PipeEvents(Events):
    """The child's events, each sent to the parent as it happens."""

    def __init__(self, out: BinaryIO) -> None:
        super().__init__()
        self._out = out
        self._lock = threading.Lock()

    def send(self, header: dict, payload: bytes = b"") -> None:
        with self._lock:
            write_message(self._out, header, payload)

    def progress(self, done: float, total: float, label: str = "") -> None:
        self.send({"kind": "progress", "done": done, "total": total, "label": label})

    def log(self, message: str) -> None:
        self.send({"kind": "log", "message": message})

    def table(self, name: str, rows: list[dict]) -> None:
        self.send({"kind": "table", "name": name, "rows": rows})

    def frame(self, name: str, rgb: np.ndarray) -> None:
        rgb = np.ascontiguousarray(rgb, dtype=np.uint8)
        self.send({"kind": "frame", "name": name, "shape": list(rgb.shape)}, rgb.tobytes())

    def figure(self, name: str, figure: Figure) -> None:
        self.send({"kind": "figure", "name": name, "figure": figure_to_dict(figure)})


def _watch_cancel(events: PipeEvents) -> None:
    """`cancel` on stdin cancels; so does stdin closing (the TUI is gone)."""
    for line in sys.stdin:
        if line.strip() == "cancel":
            break
    events.cancel()


def main() -> None:
    out = os.fdopen(os.dup(1), "wb")  # the protocol; fd 1 itself now goes to stderr,
    os.dup2(2, 1)                     # so a C library's printf cannot corrupt it
    sys.stdout = sys.stderr
    job = json.loads(sys.stdin.readline())
    sys.path[:0] = [p for p in job["sys_path"] if p not in sys.path]
    module, attr = job["target"].split(":")
    scenario = getattr(importlib.import_module(module), attr)
    config = scenario.build(job["config"])
    events = PipeEvents(out)
    threading.Thread(target=_watch_cancel, args=(events,), daemon=True).start()
    if job["runs_dir"] is None:
        events.send(plan(scenario, config, events))
        return
    recorded = run_and_record(scenario, config, events, Path(job["runs_dir"]), EXECUTION)
    result = recorded.result
    for name, rows in result.tables.items():
        events.table(name, rows)
    for name, figure in result.figures.items():
        events.figure(name, figure)
    if result.frames:
        name = next(reversed(result.frames))
        events.frame(name, result.frames[name])
    events.send({"kind": "done", "status": result.status, "message": result.message,
                 "metrics": result.metrics, "error": recorded.error,
                 "run_dir": str(recorded.run_dir) if recorded.run_dir else None})


def plan(scenario, config, events: Events) -> dict:
    """The `plan` message: the plan of `config` as the TUI would run it, or why not."""
    from scenarios.plan import make_plan

    try:
        return {"kind": "plan", "plan": make_plan(scenario, config, EXECUTION,
                                                  events).to_dict()}
    except Cancelled:
        return {"kind": "plan", "error": "cancelled"}
    except UserError as exc:
        return {"kind": "plan", "error": str(exc)}
    except Exception as exc:  # a bug in a protocol's steps: said in one line, not hidden
        return {"kind": "plan", "error": f"{type(exc).__name__}: {exc}"}


if __name__ == "__main__":
    main()
