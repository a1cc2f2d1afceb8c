"""`rps-match`: AdaRL-MDF — Leap + Myo fusion, the updating module, Q-learning / Sarsa,
and a uHand that plays rock-paper-scissors; plus fair play beyond the paper.

A run reads what its protocols need (`run_data.read`: the recorded people, a labelled
Leap folder, the Roshambo windows, the subjects of Tables 1–2), gathers every selected
protocol's trainings into one batch for the executor, runs it, and lets each protocol
score and report in run order (`scenarios.protocols.run_protocols`). The protocols, one
module each in `protocols/` (the config's `protocols`, in run order):

1. recognition — Table 1 (the `fusion` ensemble, its `vision` member — the paper's
   k-NN — its `emg` member, the DCNN, and the `emg_baseline`);
2. interference — rotation, gains, a new subject → the updating module → Table 2;
3. occlusion — Leap occlusion: the ensemble falls back on the sEMG;
4. leap-eval — the vision recognizer on a folder of labelled Leap recordings;
5. rl — Q-learning and Sarsa (the `responder`s) → Table 3, Q-tables, Figs. 8–9;
6. fairplay — the `agent` (and `fairplay_agents`) against the league, the modelling
   adversary and the recorded people of `humans`;
7. roshambo — `emg` and `emg_baseline` on real Myo data (leave-one-subject-out,
   calibration, interference);
8. robot — the uHand plays test subjects (frames), and a round from the person's
   sensors with `leap_source`/`myo_source`.

The ensemble is one training (key `ensemble`) whichever of 1–4 and 8 ask for it.
"""

from __future__ import annotations

import torch
from threadpoolctl import threadpool_limits

from executors import Execution
from scenarios.events import Events
from scenarios.protocols import run_protocols
from scenarios.result import Result
from scenarios.rps_match.config import (
    ALIASES,
    PRESET_HELP,
    PRESET_SECONDS,
    PRESETS,
    RPSMatchConfig,
)
from scenarios.rps_match.run_data import SCENARIO_NAME, read
from scenarios.spec import Scenario


def run(config: RPSMatchConfig, events: Events,
        execution: Execution | None = None) -> Result:
    """Read the data, then the protocols' trainings as one batch on `execution`
    (serially by default) and their reports; one thread each for torch and OpenMP
    (2 cores shared by many)."""
    torch.set_num_threads(1)
    result = Result(SCENARIO_NAME, config)
    with threadpool_limits(limits=1), (execution or Execution()).make() as executor:
        data = read(config, executor, events)
        run_protocols(SCENARIO_NAME, config, data, executor, events, result)
    return result


SCENARIO = Scenario(
    name=SCENARIO_NAME,
    title="Rock-paper-scissors with a robot hand (AdaRL-MDF)",
    paper="An adaptive reinforcement learning-based multimodal data fusion framework for "
          "human-robot confrontation gaming (Qi, Fan, Karimi, Su)",
    summary="Leap angles (Kalman, k-NN) + Myo sEMG (1-D CNN) ensemble, the updating module, "
            "Q-learning/Sarsa answering the recognised gesture (Table 3), fair-play agents "
            "against a league and recorded people, the uHand",
    config_class=RPSMatchConfig,
    run=run,
    presets=PRESETS,
    key_metric="ensemble.accuracy",
    aliases=ALIASES,
    preset_help=PRESET_HELP,
    preset_seconds=PRESET_SECONDS,
    read=read,
)
