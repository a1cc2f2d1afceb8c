"""`hri run SCENARIO` (any registered scenario) and `hri run-all` (what `make run` does).

Extra `--some-field VALUE` flags after the scenario name set config fields, so every
scenario's config is reachable from the command line without code of its own here.
"""

from __future__ import annotations

import argparse
import json
import time
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn
from rich.table import Table

import scenarios
from common.errors import UserError
from common.settings import runs_dir
from console.rundir import write_run
from scenarios.events import Cancelled, Events
from scenarios.result import Result


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="run one scenario and write a run directory",
                       description="Extra --field VALUE flags set config fields.")
    p.add_argument("scenario", help="one of: " + ", ".join(scenarios.names()))
    p.add_argument("--preset", help="named preset (quick, paper, ...)")
    p.add_argument("--config", help="TOML file of config fields")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                   help="set one config field (repeatable)")
    p.add_argument("--runs-dir", help="parent of run directories (default runs/)")
    p.set_defaults(handler=cmd_run, accepts_extra=True)

    p = sub.add_parser("run-all", help="run every scenario's quick preset (what make run does)")
    p.add_argument("--runs-dir", help="parent of run directories (default runs/)")
    p.set_defaults(handler=cmd_run_all)


class ConsoleEvents(Events):
    """Prints a scenario's events with rich on stderr (stdout stays for `--json`)."""

    def __init__(self, quiet: bool = False) -> None:
        super().__init__()
        self.console = Console(stderr=True, log_path=False)
        self.quiet = quiet
        self._progress = Progress(TextColumn("{task.description}"), BarColumn(),
                                  TextColumn("{task.percentage:>3.0f}%"), TimeRemainingColumn(),
                                  console=self.console, transient=True)
        self._task = None

    def __enter__(self) -> ConsoleEvents:
        self._progress.start()
        self._task = self._progress.add_task("starting", total=1.0)
        return self

    def __exit__(self, *exc: object) -> None:
        self._progress.stop()

    def progress(self, done: float, total: float, label: str = "") -> None:
        self._progress.update(self._task, completed=done, total=max(total, 1e-9),
                              description=label or "running")

    def log(self, message: str) -> None:
        if not self.quiet:
            self.console.log(message)


def parse_overrides(pairs: list[str], extra: list[str]) -> dict[str, str]:
    """`--set a=1` pairs and free `--field value` flags → {field: raw value}."""
    out: dict[str, str] = {}
    for pair in pairs:
        if "=" not in pair:
            raise UserError(f"--set expects FIELD=VALUE, got {pair!r}")
        key, value = pair.split("=", 1)
        out[key.strip()] = value
    i = 0
    while i < len(extra):
        flag = extra[i]
        if not flag.startswith("--") or len(flag) < 3:
            raise UserError(f"unexpected argument {flag!r}")
        if "=" in flag:
            key, value = flag[2:].split("=", 1)
            i += 1
        elif i + 1 < len(extra) and not extra[i + 1].startswith("--"):
            key, value = flag[2:], extra[i + 1]
            i += 2
        else:
            key, value = flag[2:], "true"
            i += 1
        out[key.replace("-", "_")] = value
    return out


def run_scenario(name: str, preset: str | None, config_file: str | None,
                 overrides: dict[str, str], runs: Path, events: Events) -> tuple[Result, Path]:
    """Resolve the config, run, and always write a run directory (also when cancelled)."""
    scenario = scenarios.get(name)
    config = scenario.make_config(preset, config_file, overrides)
    started = datetime.now(UTC)
    t0 = time.perf_counter()
    try:
        result = scenario.run(config, events)
    except Cancelled:
        result = Result(scenario.name, config, status="cancelled", message="cancelled by user")
    result.metrics.setdefault("wall_time_s", time.perf_counter() - t0)
    return result, write_run(result, runs, started)


def print_result(result: Result, path: Path, console: Console) -> None:
    for name, rows in result.tables.items():
        if not rows:
            continue
        table = Table(title=name, title_justify="left")
        columns: list[str] = []
        for row in rows:
            columns.extend(k for k in row if k not in columns)
        for col in columns:
            table.add_column(col)
        for row in rows[:40]:
            table.add_row(*(_cell(row.get(c)) for c in columns))
        if len(rows) > 40:
            table.caption = f"{len(rows) - 40} more rows in {path / (name + '.csv')}"
        console.print(table)
    console.print(f"[bold]{result.scenario}[/]: {result.status} → {path}")


def _cell(value: object) -> str:
    if isinstance(value, float | np.floating):
        return f"{value:.4g}"
    return "" if value is None else str(value)


def cmd_run(args: argparse.Namespace) -> int:
    overrides = parse_overrides(args.set, getattr(args, "extra", []))
    runs = Path(args.runs_dir) if args.runs_dir else runs_dir()
    with ConsoleEvents(quiet=args.json) as events:
        result, path = run_scenario(args.scenario, args.preset, args.config, overrides, runs,
                                    events)
    if args.json:
        print(json.dumps({"run_dir": str(path), "status": result.status,
                          "metrics": result.metrics}))
    else:
        print_result(result, path, Console())
    return {"ok": 0, "cancelled": 130}.get(result.status, 1)


def cmd_run_all(args: argparse.Namespace) -> int:
    """The main job: every registered scenario's quick preset, one run directory each."""
    runs = Path(args.runs_dir) if args.runs_dir else runs_dir()
    console = Console()
    status = 0
    for name, err in scenarios.REGISTRY.status().items():
        if err is not None:
            console.print(f"[yellow]{name}: not available ({err})")
            status = 1
            continue
        with ConsoleEvents() as events:
            result, path = run_scenario(name, "quick", None, {}, runs, events)
        print_result(result, path, console)
        status = status or (0 if result.status == "ok" else 1)
    return status
