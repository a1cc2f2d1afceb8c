"""What an rps-match run's protocols work on, read once before anything trains.

`read(config, executor, events)` is the scenario's `read` (what `hri run --plan` times
first). It starts the executor's workers (they import the job functions meanwhile), then
reads what the selected protocols say they need (`RPSProtocol.reads`) and
nothing else, each part checked before any work, in this order:

- `people` (fairplay): the recorded people `humans` names — a bad file fails first;
- `leap` (leap-eval): every file of the labelled Leap folder `leap_eval`;
- the sEMG models that will fit 8-channel windows (`RPSProtocol.checks`: `emg` for
  roshambo, `emg_baseline` for recognition, interference and roshambo) are tried on a
  few random windows (`roshambo_stage.check_emg_classifier`);
- `roshambo` (roshambo): the Roshambo sessions' pure gesture windows;
- `subjects` (recognition, interference, occlusion, leap-eval, robot): the people of
  Tables 1–2 — the `recordings` folder, else `train_subjects + test_subjects` synthetic
  subjects, numbered 1..n, the training ones first.

Last, when a protocol trains, it waits for the executor to run one empty job: what an
executor's first job pays once — a pool's workers starting, the serial executor's
first switch to torch's deterministic kernels (which loads `torch._dynamo`, seconds) —
is then part of reading, as `--plan` times it, not of the first training.

**The run's generator.** `rng = default_rng(seed)` is the run's one generator, as it was
before protocols were parts: it draws the synthetic subjects first, then every protocol
that draws at random draws from it when it reports, in run order — interference (the
electrode gains, the newcomer, the order each stream arrives in), occlusion (its
occluded subjects), rl (every training and scoring round), roshambo (the calibration
windows, the gains, the streams' order), robot (which test window each round plays).
So a full run draws exactly what the single-function run drew (the `standard` preset
gives the figures of the former `quick` bit for bit), and a run of some protocols gives
the same numbers as a full run for the subjects, for the protocols that draw nothing
(recognition, leap-eval, fairplay: their models and agents are seeded by `seed` alone)
and for every drawing protocol before the first one left out; the drawing protocols
after it draw other, equally random, values (`--set protocols=rl` trains Table 3 on the
generator's first values, a full run on those after occlusion's).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from common.settings import data_dir
from executors import map_jobs
from scenarios import protocols as registry
from scenarios.events import Events
from scenarios.rps_match.config import RPSMatchConfig
from scenarios.rps_match.fairplay_stage import recorded_people
from scenarios.rps_match.humans import HumanGame
from scenarios.rps_match.leap_eval import LeapEvalSet, read_leap_eval
from scenarios.rps_match.recognition import Windows, subject_data
from scenarios.rps_match.roshambo import EmgWindows, session_windows
from scenarios.rps_match.roshambo_stage import check_emg_classifier
from sensors.roshambo import read_roshambo

SCENARIO_NAME = "rps-match"
JOB_MODULES = ("scenarios.rps_match.recognition", "scenarios.rps_match.baseline",
               "scenarios.rps_match.fairplay", "scenarios.rps_match.roshambo")
"""Where the protocols' job functions live: a pool's workers import them as they start,
while this process reads."""
CHECKED = ("emg", "emg_baseline")
"""The sEMG model fields a protocol may ask to be checked, in the order they are."""


@dataclass
class RPSData:
    """The parts read for a run (None where no selected protocol needs one) and the
    run's generator (see the module doc)."""

    rng: np.random.Generator
    subjects: Windows | None = None
    train: Windows | None = None
    test: Windows | None = None
    roshambo: EmgWindows | None = None
    roshambo_folder: Path | None = None
    evalset: LeapEvalSet | None = None
    games: list[HumanGame] | None = None


def needs(config: RPSMatchConfig) -> tuple[set[str], list[str], bool]:
    """The data parts and checked model fields of the config's selected protocols, and
    whether any of them trains as a job."""
    reads: set[str] = set()
    checks: set[str] = set()
    chosen = registry.selected(SCENARIO_NAME, config)
    for protocol in chosen:
        reads |= set(getattr(protocol, "reads", ()))
        checks |= set(getattr(protocol, "checks", ()))
    return (reads, [name for name in CHECKED if name in checks],
            any(getattr(p, "jobs", True) for p in chosen))


def read(config: RPSMatchConfig, executor: Any = None, events: Events | None = None
         ) -> RPSData:
    """Everything the selected protocols need, checked, in the module doc's order."""
    events = events or Events()
    reads, checks, jobs = needs(config)
    jobs = jobs and executor is not None
    if jobs:
        executor.prestart(JOB_MODULES)
    data = RPSData(np.random.default_rng(config.seed))
    if "people" in reads:
        data.games, note = recorded_people(config)
        if note:
            events.log(note)
    if "leap" in reads:
        data.evalset = read_leap_eval(config.leap_eval)
    for name in checks:
        check_emg_classifier(getattr(config, name), name, config.seed)
    if "roshambo" in reads:
        data.roshambo_folder = data_dir(config.data_dir)
        data.roshambo = session_windows(read_roshambo(data.roshambo_folder))
    if "subjects" in reads:
        _subjects(config, data, events)
    if jobs:
        map_jobs(executor, int, [()], label="start")  # see `read`'s last line of doc
    return data


def _subjects(config: RPSMatchConfig, data: RPSData, events: Events) -> None:
    n = config.train_subjects + config.test_subjects
    if config.recordings:
        events.log(f"reading Leap + Myo recordings from {config.recordings}")
    else:
        events.log(f"recording {n} synthetic subjects, {config.seconds:g} s per gesture")
    done = [0]

    def tick() -> None:
        done[0] += 1
        events.progress(done[0], n, "subjects")
        events.check_cancelled()

    data.subjects = subject_data(config, data.rng, tick)
    is_train = data.subjects.subject <= config.train_subjects
    data.train, data.test = data.subjects.take(is_train), data.subjects.take(~is_train)


def too_few_people(data: RPSData) -> str:
    """Leave-one-subject-out needs two people or more in the Roshambo folder."""
    people = len(np.unique(data.roshambo.subject)) if data.roshambo is not None else 0
    if people >= 2:
        return ""
    return (f"{data.roshambo_folder}: Roshambo recordings of {people} person; "
            "leave-one-subject-out needs two or more")

