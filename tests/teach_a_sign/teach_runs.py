"""The teach-a-sign runs the tests share, and how to run one (`conftest.py` runs each of
them once a session: `micro`, `micro_local`, `quick`, `unseen`).

Each run has its own cache folder (a run keeps its strict-unseen network there as
`hri teach`'s embedder), returned with it.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import scenarios
from executors import Execution
from scenarios import Recorder

#: every protocol at the smallest budget that trains and scores them all
MICRO = {"performers": 3, "repeats": 2, "folds": 2, "strict_folds": 1,
         "performer_folds": 1, "rounds": 100, "eval_repeats": 2, "width": 4,
         "max_epochs": 3, "learning_rate": 0.05, "episodes": 1, "dtw_step": 4,
         "vocabulary": 20, "episode_bound": True}
#: strict-unseen and the episodes at a budget their pattern holds at (the standard
#: preset's network and recipe, fewer pseudo-signs, people, epochs and lessons)
UNSEEN = ["--set", "protocols=strict-unseen,episodes", "--set", "vocabulary=70",
          "--set", "performers=4", "--set", "embedder.max_epochs=20",
          "--set", "episode_lessons=8"]
#: the tables each protocol reports
TABLES = {"loco": {"table1", "table2"}, "strict": {"strict"}, "performer": {"performer_out"},
          "strict-unseen": {"strict_unseen"}, "cross-session": {"cross_session"},
          "episodes": {"episodes", "imitation"}, "bound": {"episodes_bound"}}


def tables_of(*protocols: str) -> set[str]:
    """The tables these protocols report, together."""
    return set().union(*(TABLES[p] for p in protocols))


@dataclass
class Run:
    result: Any
    events: Recorder
    cache: Path


@dataclass
class CliRun:
    results: dict
    run_dir: Path
    cache: Path


@contextmanager
def cache_dir(path: Path) -> Iterator[Path]:
    """`HRI_CACHE_DIR` set to `path` while a shared run runs."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("HRI_CACHE_DIR", str(path))
        yield path


def run_scenario(preset: str | None, execution: Execution | None = None, **overrides):
    scenario = scenarios.get("teach-a-sign")
    config = scenario.make_config(preset, overrides=overrides)
    events = Recorder()
    return scenario.execute(config, events, execution), events


def micro_run(tmp_path_factory, execution: Execution | None) -> Run:
    with cache_dir(tmp_path_factory.mktemp("cache")) as cache:
        result, events = run_scenario(None, execution, **MICRO)
    return Run(result, events, cache)


def hri_run(tmp_path_factory, *args: str) -> CliRun:
    """`hri --json run teach-a-sign ARGS` in a fresh runs folder and cache."""
    from console.cli import main

    runs = tmp_path_factory.mktemp("runs")
    with cache_dir(tmp_path_factory.mktemp("cache")) as cache:
        assert main(["--json", "run", "teach-a-sign", "--runs-dir", str(runs), *args]) == 0
    (run_dir,) = (p for p in runs.iterdir() if p.is_dir())
    return CliRun(json.loads((run_dir / "results.json").read_text()), run_dir, cache)


def write_auslan_session(folder: Path, signs: tuple[str, ...], takes: int = 2) -> None:
    """A session of random glove frames (22 numbers a line), `takes` files a sign."""
    rng = np.random.default_rng(0)
    folder.mkdir(parents=True)
    for sign in signs:
        for k in range(1, takes + 1):
            lines = ["\t".join(f"{v:.4f}" for v in row) for row in rng.random((30, 22))]
            (folder / f"{sign}-{k}.tsd").write_text("\n".join(lines) + "\n")
