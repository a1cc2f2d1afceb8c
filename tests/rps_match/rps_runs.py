"""rps-match's runs for the tests: the budgets and one function that runs the scenario.

`conftest.py` keeps one run per budget for the whole session (`small_run`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import torch

import scenarios
from scenarios.events import Recorder

SMALL = {"seconds": 8.0, "emg.epochs": 6, "rl_epochs": (1000, 5000), "league_rounds": 400,
         "robot_rounds": 3, "frame_size": 96}
"""The budget of the pattern tests: every protocol of the default run, small enough for a
few seconds of training, big enough for the paper's pattern (the ensemble at least its
members, updating restores the rotated armband, 3:0:0 always wins, ...)."""

ROSHAMBO = {"emg.epochs": 3, "finetune_epochs": 3, "emg.calibration_epochs": 10}
"""The budget of the Roshambo pattern tests (the preset's protocols on the real sessions):
leave-one-subject-out well above chance, updating restores the rotated armband,
calibration windows help."""


@dataclass
class Run:
    config: Any
    result: Any
    events: Recorder


def run_scenario(overrides: dict, preset: str = "standard") -> Run:
    """One run of rps-match at `preset` with `overrides`, its events recorded."""
    torch.set_num_threads(1)
    scenario = scenarios.get("rps-match")
    config = scenario.make_config(preset, overrides=overrides)
    events = Recorder()
    return Run(config, scenario.run(config, events), events)
