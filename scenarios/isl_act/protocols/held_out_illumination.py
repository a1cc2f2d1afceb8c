"""held-out-illumination: neither the person nor the light was seen in training.

For every (performer p, light l), the run's classifier is trained on the videos of the
*other* performers under the *other* lights and tested on p's videos under l (the run's
flow and bins; `evaluation.held_out_illumination`), one keyed training whose job returns
every video's prediction ("" where no training set holds every class).

Reports a row `held out performer and illumination` appended to the `accuracy` table,
the metric `accuracy.illumination_held_out` (left out, and said, when no video could be
scored) and the `by_illumination` table. Needs two performers and two illuminations.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from executors import Job
from scenarios.events import Events
from scenarios.isl_act import evaluation as ev
from scenarios.isl_act.config import IslActConfig
from scenarios.isl_act.data import IslData
from scenarios.protocols import Protocol, Step, Training
from scenarios.result import Result


class HeldOutIllumination(Protocol):
    name = "held-out-illumination"
    help = ("held-out performer and illumination: trained on other people under other "
            "lights (an accuracy row, its metric, the per-illumination table)")
    tables = ("accuracy", "by_illumination")

    def missing(self, config: IslActConfig, data: IslData) -> str:
        if len(np.unique(data.illuminations)) < 2:
            return "the videos have a single illumination: no light to hold out"
        return ev.single_performer(data)

    def key(self, config: IslActConfig) -> str:
        return f"{self.name}/{config.flow}/{config.bins}bins/{config.classifier.name}"

    def job(self, config: IslActConfig, data: IslData) -> Job:
        return Job(ev.illumination_job, (data.features(config.flow, config.bins),
                                         data.labels, data.performers, data.illuminations,
                                         config.classifier, config.seed),
                   "held-out performer and illumination")

    def trains(self, config: IslActConfig, data: IslData) -> list[Training]:
        # one fit per (performer, light): a few times a held-out-performer cell's work
        return [Training(self.key(config), self.job(config, data), 4 * ev.CELL_WEIGHT)]

    def report(self, config: IslActConfig, data: IslData, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        y, pred = data.labels, trained[self.key(config)]
        value = ev.accuracy(y, pred)
        rows = [*result.tables.get("accuracy", []),
                {"protocol": "held-out performer and illumination", "flow": config.flow,
                 "bins": config.bins, "classifier": config.classifier.name,
                 "accuracy": value}]
        if np.isnan(value):
            events.log("too few performers and lights to hold both out: no illumination "
                       "metric")
        else:
            result.metrics["accuracy.illumination_held_out"] = value
        ev.publish(result, events, {"accuracy": rows, "by_illumination": ev.group_rows(
            "illumination", data.illuminations, y, pred)})

    def steps(self, config: IslActConfig, data: IslData) -> list[Step]:
        job = self.job(config, data)
        return [Step("train on other performers under other lights, each (performer, "
                     "light)", 1, lambda: job.fn(*job.args), "prediction set", jobs=1)]


PROTOCOL = HeldOutIllumination()
