"""teach-a-sign runs shared by the tests: one per budget, each run once per session.

- `micro`: every protocol (the bound too) at a tiny budget, serially — what a run
  reports, complete; `micro_local` the same on a pool of two (the same numbers). Used by
  `test_scenario.py` only.
- `quick`: the quick preset as `hri run` runs it — the smoke run's tables, frames and
  the paper's leave-one-class-out pattern. `test_teach_presets.py` only.
- `unseen`: `--preset standard --set protocols=strict-unseen,episodes` at a budget the
  strict-unseen pattern holds at — just those two protocols. `test_teach_presets.py` only.

Each fixture is used by one file, so `make test`'s `-n auto --dist loadfile` runs it once
too (a session fixture is per worker).
"""

from __future__ import annotations

import pytest
from teach_runs import UNSEEN, CliRun, Run, hri_run, micro_run

from executors import Execution


@pytest.fixture(scope="session")
def micro(tmp_path_factory) -> Run:
    return micro_run(tmp_path_factory, None)


@pytest.fixture(scope="session")
def micro_local(tmp_path_factory) -> Run:
    return micro_run(tmp_path_factory, Execution("local", workers=2))


@pytest.fixture(scope="session")
def quick(tmp_path_factory) -> CliRun:
    return hri_run(tmp_path_factory, "--preset", "quick")


@pytest.fixture(scope="session")
def unseen(tmp_path_factory) -> CliRun:
    return hri_run(tmp_path_factory, "--preset", "standard", *UNSEEN)
