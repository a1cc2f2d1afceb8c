"""`hri sweep SCENARIO --grid key=v1,v2 [--seeds 0,1] --out DIR`: a grid of runs, resumable.

The grid's product runs as independent cells on an executor (`local` process pool by
default, `dask` for a cluster, `serial` in this process); each cell gets its own run
directory under `DIR/runs/`, and `DIR` holds the manifest (`sweep.json`) and the summary
(`summary.csv`, `summary.json`; per cell `cells.csv`). Running the same command again
runs only the cells that are missing or failed. Extra `--field VALUE` flags set the base
config, as in `hri run`.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from rich.console import Console
from rich.table import Table

import scenarios
from console.commands.run import (
    ConsoleEvents,
    HelpFormatter,
    add_execution_options,
    execution_from,
    parse_overrides,
    stream_console,
)
from console.sweeps.grid import expand, parse_grid, parse_seeds
from console.sweeps.runner import run_sweep
from console.sweeps.summary import write_summary
from console.sweeps.sweep_dir import open_sweep
from executors import Execution
from scenarios.config import config_to_dict


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("sweep", help="run a grid of configs as independent, resumable runs",
                       description=__doc__.splitlines()[0], allow_abbrev=False,
                       formatter_class=HelpFormatter)
    p.add_argument("scenario", help="one of: " + ", ".join(scenarios.names()))
    p.add_argument("--out", required=True, help="sweep directory (re-use it to resume)")
    p.add_argument("--grid", action="append", default=[], metavar="KEY=V1,V2",
                   help="one grid axis (repeatable); list fields join items with +")
    p.add_argument("--seeds", metavar="S1,S2", help="seeds; the summary averages over them")
    p.add_argument("--preset", help="named preset for the base config")
    p.add_argument("--config", help="TOML file for the base config")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                   help="set one base config field (repeatable)")
    add_execution_options(p, "local", "the cells (inside a cell the scenario runs serially)")
    p.add_argument("--attempts", type=int, default=3,
                   help="starts allowed per cell when its worker dies (default 3)")
    p.set_defaults(handler=cmd_sweep, accepts_extra=True)


def cmd_sweep(args: argparse.Namespace) -> int:
    scenario = scenarios.get(args.scenario)
    overrides = parse_overrides(args.set, getattr(args, "extra", []))
    base = config_to_dict(scenario.make_config(args.preset, args.config, overrides))
    axes = parse_grid(args.grid, scenario, base)
    seeds = parse_seeds(args.seeds, scenario.config_class, axes)
    if seeds is not None and seeds not in axes:
        axes.append(seeds)
    cells = expand(scenario, base, axes)
    execution = execution_from(args).resolved()  # the manifest says what the cells ran on
    with open_sweep(args.out, scenario.name, base, axes, cells, execution.to_dict(),
                    scenario.key_metric) as sweep:
        todo = [c for c in cells if not sweep.finished(c.id)]
        with ConsoleEvents(f"sweep {scenario.name}") as events:
            if not todo:
                events.log(f"nothing to run: all {len(cells)} cells are finished")
                report = run_sweep(sweep, cells, Execution().make(), events)
            else:
                events.log(f"{len(todo)} of {len(cells)} cells to run on {args.executor}")
                with execution.make(max_attempts=args.attempts) as executor:
                    for note in executor.notes:
                        events.log(note)
                    report = run_sweep(sweep, cells, executor, events)
        summary = write_summary(sweep.path, sweep.manifest)
    if args.json:
        print(json.dumps({"sweep_dir": str(Path(args.out)), "status": report.status,
                          "cells": report.cells, "skipped": report.skipped, "ran": report.ran,
                          "ok": report.ok, "failed": report.failed}))
    else:
        console = stream_console()
        print_summary(summary, console)
        console.print(f"[bold]sweep[/] {scenario.name}: {report.status} — ran {report.ran}, "
                        f"skipped {report.skipped}, failed {report.failed} → {args.out}")
    return 0 if report.status == "complete" else 1


def print_summary(summary: dict, console: Console) -> None:
    """Grid values, cell counts and each metric as mean ± SD (the key metric first)."""
    metrics = sorted(summary["metrics"], key=lambda m: (m != summary["key_metric"], m))
    shown = metrics[:4]
    table = Table(title=f"{summary['scenario']} sweep", title_justify="left")
    for col in [*summary["grid_keys"], "seeds", "ok", *shown]:
        table.add_column(col)
    for row in summary["rows"]:
        total = row["cells_ok"] + row["cells_failed"] + row["cells_pending"]
        cells = [row[k] for k in summary["grid_keys"]]
        cells += [row["seeds"], f"{row['cells_ok']}/{total}"]
        cells += [_mean_sd(row[f"{m}.mean"], row[f"{m}.sd"]) for m in shown]
        table.add_row(*cells)
    if len(metrics) > len(shown):
        table.caption = f"{len(metrics) - len(shown)} more metrics in summary.csv"
    console.print(table)


def _mean_sd(mean: float | None, sd: float | None) -> str:
    if mean is None:
        return ""
    return f"{mean:.4g}" + (f" ± {sd:.2g}" if sd is not None else "")
