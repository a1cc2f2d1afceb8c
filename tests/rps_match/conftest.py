"""rps-match's shared runs: one whole run per budget for the whole session, so every test
that reads a run's tables and metrics reads the same one (a run of the scenario is the
slow part of this folder; the budgets are in `rps_runs`)."""

from __future__ import annotations

import pytest
from rps_runs import ROSHAMBO, SMALL, Run, run_scenario


@pytest.fixture(scope="session")
def small_run() -> Run:
    """The default protocols at the `SMALL` budget (seed 0), run once per session."""
    return run_scenario(SMALL)


@pytest.fixture(scope="session")
def roshambo_run(data_dir) -> Run:
    """The `roshambo` preset at the `ROSHAMBO` budget on the real recordings, run once."""
    return run_scenario({**ROSHAMBO, "data_dir": str(data_dir)}, preset="roshambo")
