"""held-out-performer: leave-one-performer-out, the run's main accuracy.

Every video is classified by a model that never saw its performer
(`LeaveOneGroupOut` over the performers), as a new user in front of the webcam would be,
for every cell of flow method (the run's `flow`, and the other one when flow-comparison
runs) × bin count (18, 36) × classifier (`classifier`, then `compare_classifiers`). A
cell is one keyed training (`evaluation.cell_key`), shared with flow-comparison and
bin-comparison; its job returns every video's held-out prediction.

Reports the `accuracy` table (a row a cell) and the metrics `accuracy` (the run's flow,
bins and classifier), `accuracy.<bins>bins`, `accuracy.<classifier>` (`-` as `_`) and
`accuracy.<flow>`; from the run's own cell the `per_gesture`, `confusion` and
`by_performer` tables; from the run's features (its flow and bins) the figures
`feature_space` (the paper's Fig. 12) and `patterns` (Figs. 8–9: GO and QUIET DOWN).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from scenarios.events import Events
from scenarios.isl_act import evaluation as ev
from scenarios.isl_act.config import BIN_COUNTS, IslActConfig
from scenarios.isl_act.data import IslData
from scenarios.protocols import Step
from scenarios.result import Result

PATTERN_GESTURES = ("go", "quiet_down")


class HeldOutPerformer(ev.CellProtocol):
    name = "held-out-performer"
    help = ("leave-one-performer-out over every flow × bins × classifier: the accuracy "
            "table and metrics, per-gesture, confusion, per-performer, the figures")
    tables = ("accuracy", "per_gesture", "confusion", "by_performer")

    def cells(self, config: IslActConfig, data: IslData) -> list[ev.Cell]:
        return [(flow, bins, name) for flow in data.flows for bins in BIN_COUNTS
                for name in config.classifiers()]

    def report(self, config: IslActConfig, data: IslData, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        def score(flow: str, bins: int, name: str) -> float:
            return self.accuracy(trained, data, (flow, bins, name))

        main = config.classifier.name
        rows = [{"protocol": "held-out performer", "flow": flow, "bins": bins,
                 "classifier": name, "accuracy": score(flow, bins, name)}
                for flow, bins, name in self.cells(config, data)]
        result.metrics.update({
            "accuracy": score(config.flow, config.bins, main),
            **{f"accuracy.{b}bins": score(config.flow, b, main) for b in BIN_COUNTS},
            **{f"accuracy.{name.replace('-', '_')}": score(config.flow, config.bins, name)
               for name in sorted(config.classifiers())},
            **{f"accuracy.{flow}": score(flow, config.bins, main) for flow in data.flows}})
        y, pred = data.labels, trained[ev.cell_key((config.flow, config.bins, main))]
        ev.publish(result, events, {
            "accuracy": rows,
            "per_gesture": ev.per_gesture_rows(y, pred, data.classes),
            "confusion": ev.confusion_rows(y, pred, data.classes),
            "by_performer": ev.group_rows("performer", data.performers, y, pred),
        }, self._figures(config, data))
        events.log(f"accuracy {result.metrics['accuracy']:.3f} ({config.bins} bins, "
                   f"{config.flow}, {main}); the paper reports about 0.90")

    def _figures(self, config: IslActConfig, data: IslData) -> dict:
        X = data.features(config.flow, config.bins)
        shown = [g for g in PATTERN_GESTURES if g in data.classes] or data.classes[:2]
        return {"feature_space": ev.feature_space_figure(X, data.labels, data.classes),
                "patterns": ev.pattern_figure(X, data.labels, shown, config.bins)}

    def steps(self, config: IslActConfig, data: IslData) -> list[Step]:
        return [*super().steps(config, data),
                Step("tables and figures (PCA of the features)", 1,
                     lambda: self._figures(config, data), "report")]


PROTOCOL = HeldOutPerformer()
