"""`hri tui`: open the Textual console (also what `hri` alone opens in a terminal)."""

from __future__ import annotations

import argparse
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("tui", help="open the terminal console (Textual app)")
    parser.add_argument("scenario", nargs="?", default=None,
                        help="open this scenario's Configure screen at once")
    parser.add_argument("--runs-dir", type=Path, default=None,
                        help="where run directories are listed and written (default: "
                             "HRI_RUNS_DIR or ./runs)")
    parser.set_defaults(handler=_tui)


def _tui(args: argparse.Namespace) -> int:
    from console.tui.app import HriApp

    HriApp(runs_dir=args.runs_dir, scenario=args.scenario).run()
    return 0
