"""Running a sweep: the cells not yet finished, on an executor, recorded as they finish.

A cell is a job on the sweep's executor; inside it the scenario runs serially, through
the worker half of the one run path (`console.run_path.run_scenario`), which returns a
`Result` for every ending. Only this (submitting) process writes files: the other half
(`record`) turns each `Result` into the cell's run directory under `<sweep>/runs/`; then
the manifest and the summary are updated. So a remote worker needs no access to the
sweep directory, and a cell is either recorded complete or not at all.
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import UTC, datetime
from typing import Any

import scenarios
from console.run_path import record, run_scenario
from console.sweeps.grid import Cell
from console.sweeps.summary import write_summary
from console.sweeps.sweep_dir import SweepDir, now
from executors import Execution, Executor
from executors.jobs import Job, JobEvent, Outcome, job_events
from scenarios.events import Cancelled, Events
from scenarios.result import Result

ERROR_LINES = 12


def run_cell(scenario_name: str, config_values: dict[str, Any]) -> Result:
    """The job of one cell, on a worker: build the config, run the scenario serially."""
    scenario = scenarios.get(scenario_name)
    return run_scenario(scenario, scenario.build(config_values), job_events(),
                        Execution().resolved())


@dataclass
class SweepReport:
    """What one `hri sweep` invocation did."""

    cells: int
    skipped: int
    ran: int = 0
    ok: int = 0
    failed: int = 0
    status: str = "complete"


def run_sweep(sweep: SweepDir, cells: list[Cell], executor: Executor,
              events: Events | None = None) -> SweepReport:
    """Run every cell of `cells` not finished in `sweep`; resumable at any point.

    On `Cancelled` or Ctrl-C the running cells go back to pending, the manifest says
    `interrupted`, and the exception propagates.
    """
    events = events if events is not None else Events()
    scenario = sweep.manifest["scenario"]
    todo = [c for c in cells if not sweep.finished(c.id)]
    report = SweepReport(cells=len(cells), skipped=len(cells) - len(todo))
    if not todo:
        sweep.set_status(_status(sweep, cells))
        write_summary(sweep.path, sweep.manifest)
        report.status = sweep.manifest["status"]
        return report
    jobs = [Job(run_cell, (scenario, c.config), c.name) for c in todo]
    fractions = [0.0] * len(todo)
    started: dict[int, datetime] = {}
    sweep.set_status("running")

    def show_progress(label: str) -> None:
        events.progress(report.skipped + sum(fractions), len(cells), label)

    def on_event(event: JobEvent) -> None:
        cell = todo[event.index]
        if event.kind == "start":
            started[event.index] = datetime.now(UTC)
            sweep.update(cell.id, status="running", worker=event.data["worker"],
                         attempts=sweep.cell(cell.id)["attempts"] + 1, started=now())
            events.log(f"{cell.name}: started on {event.data['worker']}"
                       + (f" (attempt {event.data['attempt']})" if event.data["attempt"] > 1
                          else ""))
        elif event.kind == "progress" and event.data["total"] > 0:
            fractions[event.index] = min(1.0, event.data["done"] / event.data["total"])
            show_progress(f"{cell.name}: {event.data['label']}")
        elif event.kind == "log":
            events.log(f"{cell.name}: {event.data['message']}")

    show_progress("starting")
    outcomes = executor.run(jobs, on_event, should_stop=lambda: events.cancelled)
    try:
        for outcome in outcomes:
            cell = todo[outcome.index]
            report.ran += 1
            fractions[outcome.index] = 1.0
            status = _record_cell(sweep, cell, outcome,
                                  started.get(outcome.index, datetime.now(UTC)))
            report.ok += status == "ok"
            report.failed += status == "failed"
            error = sweep.cell(cell.id)["error"]
            events.log(f"{cell.name}: {status}"
                       + (f" — {error.splitlines()[-1]}" if status != "ok" and error else ""))
            write_summary(sweep.path, sweep.manifest)
            show_progress(f"{cell.name} {status}")
    except (Cancelled, KeyboardInterrupt):
        for cell in todo:
            if sweep.cell(cell.id)["status"] == "running":
                sweep.cell(cell.id)["status"] = "pending"
        sweep.set_status("interrupted")
        write_summary(sweep.path, sweep.manifest)
        raise
    finally:
        outcomes.close()  # stops the workers at once if we leave early
    sweep.set_status(_status(sweep, cells))
    report.status = sweep.manifest["status"]
    write_summary(sweep.path, sweep.manifest)
    return report


def _record_cell(sweep: SweepDir, cell: Cell, outcome: Outcome, started: datetime) -> str:
    """Write a finished cell's run directory and update the manifest; its new status.

    A cell cancelled inside its scenario goes back to `pending` unrecorded: the sweep is
    being interrupted, and the next invocation runs the cell again.
    """
    if not outcome.ok:
        error = "\n".join(outcome.error.splitlines()[-ERROR_LINES:])
        sweep.update(cell.id, status="failed", error=error, finished=now())
        return "failed"
    result: Result = outcome.value
    if result.status == "cancelled":
        sweep.update(cell.id, status="pending")
        return "pending"
    recorded = record(result, sweep.runs, started, Execution().resolved())
    if recorded.run_dir is None:
        sweep.update(cell.id, status="failed", error=recorded.error, finished=now())
        return "failed"
    status = "ok" if result.status == "ok" else "failed"
    sweep.update(cell.id, status=status, run_dir=str(recorded.run_dir.relative_to(sweep.path)),
                 metrics={k: float(v) for k, v in result.metrics.items()},
                 error=result.message if status != "ok" else "", finished=now())
    return status


def _status(sweep: SweepDir, cells: list[Cell]) -> str:
    return "complete" if all(sweep.finished(c.id) for c in cells) else "incomplete"
