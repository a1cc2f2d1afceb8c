"""leap-eval: the run's vision recognizer on a researcher's own labelled Leap recordings.

The folder `leap_eval` (`rock/`, `paper/`, `scissors/` of `*.jsonl` Leap recordings) is
read with the rest of the data, so a wrong folder or a broken file stops the run before
any training. Each recording is windowed as the subjects are (Eq. 5 angles, the run's
Kalman filter, 100-sample windows every 50 on the Myo's clock) and scored by the vision
member of the ensemble trained for Table 1 (shared key `ensemble`); windows with some
angles missing are scored where the member can fill them (`leap_eval` module doc).

Turned on by a `leap_eval` folder (off without one). Reports table `leap_eval` (one row
per file) and the metrics `leap_eval.accuracy`, `leap_eval.<gesture>.accuracy` and
`leap_eval.file_accuracy`. Draws nothing from the run's generator.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from scenarios.events import Events
from scenarios.protocols import Step
from scenarios.result import Result
from scenarios.rps_match.config import RPSMatchConfig, fusion_model
from scenarios.rps_match.leap_eval import file_windows, leap_eval_stage, score_windows
from scenarios.rps_match.run_data import RPSData
from scenarios.rps_match.shared import ENSEMBLE, RPSProtocol


class LeapEval(RPSProtocol):
    name = "leap-eval"
    help = ("the vision recognizer scored on a folder of your own labelled Leap "
            "recordings (on with leap_eval=DIR)")
    tables = ("leap_eval",)
    reads = frozenset({"leap", "subjects"})
    uses = (ENSEMBLE,)

    def off(self, config: RPSMatchConfig) -> str:
        return "" if config.leap_eval else "no leap_eval folder (set leap_eval=DIR)"

    def report(self, config: RPSMatchConfig, data: RPSData, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        leap_eval_stage(data.evalset, trained[ENSEMBLE].model, config, events, result)

    def steps(self, config: RPSMatchConfig, data: RPSData) -> list[Step]:
        angles, _ = fusion_model(config).split(data.train.X)
        seen = ~np.isnan(angles).any(axis=1)
        vision = config.vision.build(seed=config.seed).fit(angles[seen], data.train.y[seen])
        first = data.evalset.files[0]

        def score_one() -> None:
            score_windows(vision, file_windows(first.frames, config)[0])

        return [*super().steps(config, data),
                Step("window and score a recording", len(data.evalset.files), score_one,
                     "file")]


PROTOCOL = LeapEval()
