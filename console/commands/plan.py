"""`hri run S --plan`: print what the run would do and its measured estimate, train nothing.

The figures come from `scenarios.plan.make_plan`, which reads the run's data and times a
sample of each protocol step on this machine.
"""

from __future__ import annotations

import json
from datetime import timedelta

from rich.console import Console
from rich.table import Table

from scenarios.plan import Plan


def duration(seconds: float) -> str:
    """`1 h 02 min`, `4 min 20 s`, `38 s` — how long, as a person says it."""
    s = int(round(seconds))
    if s >= 3600:
        return f"{s // 3600} h {s % 3600 // 60:02d} min"
    if s >= 60:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s} s"


def print_plan(plan: Plan, as_json: bool, console: Console) -> None:
    """The plan as one JSON object, or as a table and a closing estimate line."""
    if as_json:
        print(json.dumps(plan.to_dict()))
        return
    for name, why in plan.skipped.items():
        console.print(f"protocol {name} is off: {why}")
    table = Table(title=f"{plan.scenario}: what the run would do", title_justify="left")
    for col in ("protocol", "step", "units", "unit", "jobs", "epochs", "s per unit", "total"):
        table.add_column(col)
    for row in plan.rows:
        table.add_row(row.protocol, row.step, f"{row.count:g}", row.unit,
                      str(row.jobs or ""), str(row.epochs or ""),
                      f"{row.seconds_per_unit:.3g}", duration(row.seconds))
    console.print(table)
    console.print(
        f"reading the data: {duration(plan.read_seconds)}; {plan.trainings} trainings on "
        f"{plan.workers} {plan.executor} worker{'s' * (plan.workers != 1)}")
    console.print(f"[bold]estimated wall time on this machine: about "
                  f"{duration(plan.estimate_seconds)}[/] "
                  f"({timedelta(seconds=int(plan.estimate_seconds))})")
