"""One scenario run as the TUI does it: in a child process, through the one run path.

The TUI's worker thread calls `execute_in_child`: the child (`console.tui.child`) runs
the scenario with `console.run_path.run_and_record` — so whatever happens (finished,
cancelled, a user mistake, a bug) it leaves a run directory marked with its status —
and relays its events here, so the scenario cannot hold this process's GIL. If the child
itself dies, the run directory is written here from the events that had arrived.

`PlanJob` is the Configure screen's wall-time estimate made the same way: the child runs
`scenarios.plan.make_plan` (it reads the data and times a few steps, seconds of work that
would otherwise hold this process's GIL) and sends the plan back; a stale estimate is
cancelled like a run, and killed soon after.
"""

from __future__ import annotations

import json
import subprocess
import sys
import threading
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from console.run_path import KeptEvents, Recorded, record
from console.tui.child_protocol import figure_from_dict, frame_from, read_message
from executors import Execution
from scenarios import Recorder, Result, Scenario
from scenarios.config import config_to_dict

KILL_AFTER_S = 20.0  # a child that ignores Cancel this long is killed
KILL_PLAN_AFTER_S = 3.0  # an estimate has nothing to save: a stale one is killed sooner
EXECUTION = Execution()
"""How the TUI runs a scenario (serially, in its child process) — and so what it plans."""


def _relay(header: dict, payload: bytes, events: KeptEvents) -> None:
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


def _stop(process: subprocess.Popen, kill_after: float = KILL_AFTER_S) -> None:
    """Ask the child to cancel; kill it if it has not ended `kill_after` seconds later."""
    try:
        process.stdin.write(b"cancel\n")
        process.stdin.flush()
    except (ValueError, OSError):
        return  # already gone (BrokenPipeError is an OSError)
    try:
        process.wait(kill_after)
    except subprocess.TimeoutExpired:
        process.kill()


def _start(target: str, config: Any, runs_dir: Path | None) -> subprocess.Popen:
    """The child, given its job (`runs_dir` None: plan the run instead of running it)."""
    process = subprocess.Popen(
        [sys.executable, "-m", "console.tui.child"], stdin=subprocess.PIPE,
        stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    job = {"target": target, "config": config_to_dict(config), "sys_path": sys.path,
           "runs_dir": None if runs_dir is None else str(runs_dir)}
    process.stdin.write((json.dumps(job) + "\n").encode())
    process.stdin.flush()
    return process


def execute_in_child(scenario: Scenario, target: str, config: Any, events: Recorder,
                     runs_dir: Path) -> Recorded:
    """Run `scenario` in `python -m console.tui.child`; `target` is its registry entry.

    `events` gets every event the child reports; its `on_cancel` is set to forward a
    Cancel to the child (see `TuiEvents.cancel`).
    """
    started = datetime.now(UTC)
    process = _start(target, config, runs_dir)

    def stderr_to_log() -> None:
        for line in process.stderr:
            events.log(line.decode(errors="replace").rstrip())

    logger = threading.Thread(target=stderr_to_log, daemon=True)
    logger.start()
    events.on_cancel = lambda: threading.Thread(target=_stop, args=(process,),
                                                daemon=True).start()
    if events.cancelled:
        events.on_cancel()
    kept = KeptEvents(events)
    done = None
    while (message := read_message(process.stdout)) is not None:
        header, payload = message
        if header["kind"] == "done":
            done = header
        else:
            _relay(header, payload, kept)
    process.wait()
    logger.join(timeout=2)
    for pipe in (process.stdin, process.stdout, process.stderr):
        pipe.close()
    if done is None:  # the child died (killed, or crashed before writing its run)
        status = "cancelled" if events.cancelled else "failed"
        message = f"the scenario's process ended with exit code {process.returncode}"
        return record(kept.partial(scenario.name, config, status, message), runs_dir, started)
    frames = dict(list(kept.frames.items())[-1:])
    result = Result(scenario.name, config, status=done["status"], metrics=done["metrics"],
                    tables=dict(kept.tables), figures=dict(kept.figures), frames=frames,
                    message=done["message"])
    run_dir = Path(done["run_dir"]) if done["run_dir"] else None
    return Recorded(result, run_dir, done["error"])


class PlanJob:
    """One wall-time estimate of `config`, planned in a child process.

    `run()` (on a worker thread) returns the plan as `Plan.to_dict()` gives it, or a dict
    with one `error` line (a `UserError`'s message: the data lacks what a protocol needs);
    `cancel()` (from any thread) stops it, and `run()` then returns None. `on_log` gets
    each line the plan logs (`timing loco: one fold's epoch`).
    """

    def __init__(self, target: str, config: Any, on_log: Any = None) -> None:
        self.target, self.config, self.on_log = target, config, on_log
        self.cancelled = False
        self._process: subprocess.Popen | None = None
        self._lock = threading.Lock()

    def cancel(self) -> None:
        with self._lock:
            self.cancelled = True
            process = self._process
        if process is not None and process.poll() is None:
            threading.Thread(target=_stop, args=(process, KILL_PLAN_AFTER_S),
                             daemon=True).start()

    def run(self) -> dict | None:
        with self._lock:
            if self.cancelled:
                return None
            process = self._process = _start(self.target, self.config, None)
        errors: list[str] = []
        drain = threading.Thread(target=_keep_last_line, args=(process.stderr, errors),
                                 daemon=True)
        drain.start()
        answer = None
        while (message := read_message(process.stdout)) is not None:
            header = message[0]
            if header["kind"] == "plan":
                answer = header
            elif header["kind"] == "log" and self.on_log is not None:
                self.on_log(header["message"])
        process.wait()
        drain.join(timeout=2)
        for pipe in (process.stdin, process.stdout, process.stderr):
            pipe.close()
        if self.cancelled:
            return None
        if answer is None:
            last = f": {errors[-1]}" if errors else ""
            return {"error": f"the estimate's process ended with exit code "
                             f"{process.returncode}{last}"}
        return answer["plan"] if "plan" in answer else {"error": answer["error"]}


def _keep_last_line(stream: Any, into: list[str]) -> None:
    """Read `stream` to its end (so the child never blocks on it), keeping its last
    non-blank line."""
    for raw in stream:
        line = raw.decode(errors="replace").strip()
        if line:
            into[:] = [line]
