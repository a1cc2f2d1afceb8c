"""occlusion: fingers the Leap cannot see — the ensemble falls back on the sEMG.

Fresh test subjects (`test_subjects` of them) are recorded with finger-occlusion
episodes (`occlusion_rate` a second: a finger or the whole hand lost to the Leap), and
the ensemble trained for Table 1 (shared key `ensemble`) reads their windows. The vision
member alone answers an occluded angle with its training mean (a mean imputer), the
DCNN reads the sEMG, the ensemble uses the vision member only where every angle was
seen and the sEMG elsewhere.

Reports table `occlusion` (k-NN, DCNN, Ensemble: accuracy, the share of windows fully
seen) and the metrics `knn.accuracy.occluded` and `ensemble.accuracy.occluded`. Draws
the occluded subjects from the run's generator.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from performers.rps import make_subjects
from scenarios.events import Events
from scenarios.protocols import Step
from scenarios.result import Result
from scenarios.rps_match.config import RPSMatchConfig, kalman
from scenarios.rps_match.recognition import occlusion_table, subject_windows
from scenarios.rps_match.run_data import RPSData
from scenarios.rps_match.shared import ENSEMBLE, RPSProtocol, scratch_rng


class Occlusion(RPSProtocol):
    name = "occlusion"
    help = ("Leap occlusion: new subjects with fingers and hands lost to the Leap; the "
            "ensemble falls back on the sEMG")
    tables = ("occlusion",)
    reads = frozenset({"subjects"})
    uses = (ENSEMBLE,)

    def report(self, config: RPSMatchConfig, data: RPSData, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        rows = occlusion_table(trained[ENSEMBLE].model, data.train, config.train_subjects,
                               config.test_subjects, config.seconds, config.occlusion_rate,
                               kalman(config), data.rng)
        result.tables["occlusion"] = rows
        events.table("occlusion", rows)
        result.metrics["ensemble.accuracy.occluded"] = rows[-1]["accuracy"]
        result.metrics["knn.accuracy.occluded"] = rows[0]["accuracy"]

    def steps(self, config: RPSMatchConfig, data: RPSData) -> list[Step]:
        def record_one() -> None:
            rng = scratch_rng()
            people = make_subjects(config.train_subjects + 1, rng,
                                   occlusion=config.occlusion_rate)[-1:]
            subject_windows(people, config.seconds, kalman(config), rng)

        return [*super().steps(config, data),
                Step("record the occluded subjects", config.test_subjects, record_one,
                     "subject")]


PROTOCOL = Occlusion()
