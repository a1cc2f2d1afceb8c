"""`hri run SCENARIO` (any registered scenario) and `hri run-all` (what `make run` does).

Extra `--some-field VALUE` flags after the scenario name set config fields, so every
scenario's config is reachable from the command line without code of its own here;
`hri run SCENARIO --help` lists them, by section, from the config's field metadata. How
the run is executed (`--executor`, `--address`, `--workers`) is not part of the config:
it is recorded beside it, under `execution` in results.json.
"""

from __future__ import annotations

import argparse
import json
import sys
import textwrap
import threading
import time
from datetime import timedelta
from pathlib import Path

import numpy as np
from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn
from rich.table import Table

import executors
import scenarios
from common.errors import UserError
from common.settings import runs_dir
from console.commands.plan import print_plan
from console.commands.run_help import scenario_help
from console.run_path import TRACEBACK, Recorded, run_and_record
from executors import Execution
from scenarios.events import Events
from scenarios.plan import make_plan
from scenarios.result import Result

PROGRESS_EVERY_S = 5.0
"""Off a terminal, a plain progress line goes to stderr this often."""
PIPED_WIDTH = 100_000
"""Off a terminal, tables are as wide as their cells (no wrapping at 80 columns)."""
SHOWN_ROWS = 40


class HelpFormatter(argparse.HelpFormatter):
    """argparse's, without splitting names such as `teach-a-sign` at their hyphens."""

    def _split_lines(self, text: str, width: int) -> list[str]:
        return textwrap.wrap(" ".join(text.split()), width, break_on_hyphens=False)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="run one scenario and write a run directory",
                       description="Extra --FIELD VALUE flags set config fields; "
                                   "hri run SCENARIO --help lists them.",
                       add_help=False, allow_abbrev=False, formatter_class=HelpFormatter)
    p.add_argument("-h", "--help", action="store_true",
                   help="show this help; with a scenario, also its config fields")
    p.add_argument("scenario", nargs="?", metavar="SCENARIO",
                   help="one of: " + ", ".join(scenarios.names()))
    p.add_argument("--preset", help="named preset (quick, paper, ...)")
    p.add_argument("--config", help="TOML file of config fields")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                   help="set one config field or component parameter (repeatable)")
    p.add_argument("--runs-dir", help="parent of run directories (default runs/)")
    p.add_argument("--plan", action="store_true",
                   help="print what the run would do (protocols, jobs, epochs, workers) and "
                        "its estimated wall time here, timed on a few steps; train nothing")
    add_execution_options(p, "auto", "the scenario's independent jobs (e.g. folds)")
    p.set_defaults(handler=cmd_run, accepts_extra=True, run_parser=p)

    p = sub.add_parser("run-all", help="run every scenario's quick preset (what make run does)")
    p.add_argument("--runs-dir", help="parent of run directories (default runs/)")
    p.set_defaults(handler=cmd_run_all)


def add_execution_options(p: argparse.ArgumentParser, default: str, what: str) -> None:
    """`--executor`, `--address`, `--workers`: where `what` runs (`hri run`: a scenario's
    independent jobs, e.g. folds; `hri sweep`: the cells). They must not change metrics."""
    names = executors.REGISTRY.names()
    p.add_argument("--executor", default=default, choices=names,
                   help=f"where {what} run (default {default})")
    p.add_argument("--address", default="", help="Dask scheduler, e.g. tcp://10.0.0.5:8786 "
                                                 "(default: start a LocalCluster)")
    p.add_argument("--workers", type=int, default=0,
                   help="worker processes of local / dask (default 0: one per core)")


def execution_from(args: argparse.Namespace) -> Execution:
    return Execution(args.executor, args.address, args.workers)


def stream_console(stderr: bool = False) -> Console:
    """A rich console on stdout (or stderr): on a terminal as wide as it; piped, as wide as
    the content, so a table's cells are never wrapped at 80 columns."""
    console = Console(stderr=stderr, log_path=False)
    return console if console.is_terminal else Console(stderr=stderr, log_path=False,
                                                       width=PIPED_WIDTH)


class ConsoleEvents(Events):
    """A run's log lines and progress on stderr (stdout stays for tables and `--json`).

    On a terminal: rich log lines under a live progress bar. Otherwise (a file, a pipe,
    CI): plain lines, and every `every` seconds (default `PROGRESS_EVERY_S`) a line
    `[ 42%] NAME: stage — 0:01:10`, so a long run is seen to be alive.
    """

    def __init__(self, name: str = "", every: float | None = None) -> None:
        super().__init__()
        self.console = Console(stderr=True, log_path=False)
        self.name, self.every = name, every or PROGRESS_EVERY_S
        self.live = self.console.is_terminal
        self._bar = Progress(TextColumn("{task.description}"), BarColumn(),
                             TextColumn("{task.percentage:>3.0f}%"), TimeRemainingColumn(),
                             console=self.console, transient=True) if self.live else None
        self._task = None
        self._state = (0.0, 0.0, "starting")
        self._t0 = time.monotonic()
        self._stop = threading.Event()

    def __enter__(self) -> ConsoleEvents:
        self._t0 = time.monotonic()
        if self._bar is not None:
            self._bar.start()
            self._task = self._bar.add_task("starting", total=1.0)
        else:
            threading.Thread(target=self._heartbeat, daemon=True).start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        if self._bar is not None:
            self._bar.stop()

    def progress(self, done: float, total: float, label: str = "") -> None:
        self._state = (float(done), float(total), label or "running")
        if self._bar is not None:
            self._bar.update(self._task, completed=done, total=max(total, 1e-9),
                             description=label or "running")

    def log(self, message: str) -> None:
        if self.live:
            self.console.log(message)
        else:
            print(f"{time.strftime('%H:%M:%S')} {message}", file=sys.stderr, flush=True)

    def progress_line(self) -> str:
        done, total, label = self._state
        percent = 100.0 * done / total if total > 0 else 0.0
        elapsed = timedelta(seconds=int(time.monotonic() - self._t0))
        return f"[{percent:3.0f}%] {self.name + ': ' if self.name else ''}{label} — {elapsed}"

    def _heartbeat(self) -> None:
        while not self._stop.wait(self.every):
            print(self.progress_line(), file=sys.stderr, flush=True)


def parse_overrides(pairs: list[str], extra: list[str]) -> dict[str, str]:
    """`--set a=1` pairs and free `--field value` flags → {field: raw value}.

    Keys keep their dots (`embedder.batch_size`: a component's parameter) and have dashes
    turned into underscores; values are passed on untouched, for the config to check.
    """
    out: dict[str, str] = {}
    for pair in pairs:
        if "=" not in pair:
            raise UserError(f"--set expects FIELD=VALUE, got {pair!r}")
        key, value = pair.split("=", 1)
        out[key.strip().replace("-", "_")] = value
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


def print_result(result: Result, path: Path | None, console: Console) -> None:
    for name, rows in result.tables.items():
        if not rows:
            continue
        table = Table(title=name, title_justify="left")
        columns: list[str] = []
        for row in rows:
            columns.extend(k for k in row if k not in columns)
        for col in columns:
            table.add_column(col)
        for row in rows[:SHOWN_ROWS]:
            table.add_row(*(_cell(row.get(c)) for c in columns))
        if len(rows) > SHOWN_ROWS and path is not None:
            table.caption = f"{len(rows) - SHOWN_ROWS} more rows in {path / (name + '.csv')}"
        console.print(table)
    console.print(f"[bold]{result.scenario}[/]: {result.status} → {path}")


def _cell(value: object) -> str:
    if isinstance(value, float | np.floating):
        return f"{value:.4g}"
    return "" if value is None else str(value)


def _short(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def _one_line(message: str) -> str:
    """A multi-line message (a worker's traceback) as its first and last lines."""
    lines = [line.strip() for line in message.splitlines() if line.strip()]
    return " … ".join([lines[0], lines[-1]] if len(lines) > 1 else lines)


def report(recorded: Recorded, as_json: bool) -> int:
    """Print how the run ended and return the exit code: 0 ok, 1 failed (a bug or a failed
    experiment), 2 failed by a user error found mid-run, 130 cancelled or Ctrl-C.

    A failed run is one line on stderr naming its run directory (its traceback is in
    `traceback.txt` there), whatever `as_json` says.
    """
    result, path = recorded.result, recorded.run_dir
    if as_json:
        print(json.dumps({"run_dir": str(path) if path else None, "status": result.status,
                          "message": result.message,
                          "metrics": {k: float(v) for k, v in result.metrics.items()}}))
    elif result.status != "failed":
        print_result(result, path, stream_console())
    if path is None:
        print(f"hri: {result.scenario} {result.status}, but {recorded.error}", file=sys.stderr)
        return 1
    if result.status == "failed":
        where = path / TRACEBACK if recorded.crashed else path
        print(f"hri: {result.scenario} failed: {_one_line(result.message)} "
              f"(see {_short(where)})", file=sys.stderr)
        return 1 if recorded.crashed else 2
    return {"ok": 0, "cancelled": 130}[result.status]


def cmd_run(args: argparse.Namespace) -> int:
    if args.help:
        text = args.run_parser.format_help()
        print(text + "\n" + scenario_help(scenarios.get(args.scenario)) if args.scenario
              else text)
        return 0
    if args.scenario is None:
        raise UserError(f"hri run: no scenario given (choices: {', '.join(scenarios.names())})")
    scenario = scenarios.get(args.scenario)
    config = scenario.make_config(args.preset, args.config,
                                  parse_overrides(args.set, getattr(args, "extra", [])))
    execution = execution_from(args)
    if args.plan:
        if scenario.read is None:
            raise UserError(f"hri run {scenario.name} --plan: {scenario.name} has no "
                            "protocols to plan")
        with ConsoleEvents(scenario.name) as events:
            plan = make_plan(scenario, config, execution, events)
        print_plan(plan, args.json, stream_console())
        return 0
    runs = Path(args.runs_dir) if args.runs_dir else runs_dir()
    with ConsoleEvents(scenario.name) as events:
        recorded = run_and_record(scenario, config, events, runs, execution)
    return report(recorded, args.json)


def cmd_run_all(args: argparse.Namespace) -> int:
    """The main job: every registered scenario's quick preset, one run directory each,
    on the `auto` executor (a local pool when cores are free), as `hri run` does."""
    runs = Path(args.runs_dir) if args.runs_dir else runs_dir()
    status = 0
    for name, err in scenarios.REGISTRY.status().items():
        if err is not None:
            print(f"hri: {name}: not available ({err})", file=sys.stderr)
            status = 1
            continue
        scenario = scenarios.get(name)
        with ConsoleEvents(name) as events:
            recorded = run_and_record(scenario, scenario.make_config("quick"), events, runs,
                                      Execution("auto"))  # as `hri run` does
        code = report(recorded, as_json=False)
        if code == 130:
            return code
        status = status or min(code, 1)
    return status
