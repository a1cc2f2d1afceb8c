"""flow-comparison: Farneback dense flow against block matching (the `flow_methods` table).

Both flow methods' cell motion is read once (`data.read`, which also times it: feature
extraction frames/s, every video's whole chain of gray, equalise, Gaussian and motion);
the run's classifier is scored under held-out performer on each flow with 18 and 36
bins — cells shared with held-out-performer, which then also reports `accuracy.block`.

Reports the `flow_methods` table (flow, accuracy_18, accuracy_36, frames_per_second).
Off with `compare_flow = false` (the other flow's motion is then not computed at all).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from scenarios.events import Events
from scenarios.isl_act import evaluation as ev
from scenarios.isl_act.config import BIN_COUNTS, IslActConfig
from scenarios.isl_act.data import IslData
from scenarios.result import Result


class FlowComparison(ev.CellProtocol):
    name = "flow-comparison"
    help = "Farneback vs block matching: accuracy at 18 and 36 bins, and frames/s"
    tables = ("flow_methods",)

    def off(self, config: IslActConfig) -> str:
        return "" if config.compare_flow else "compare_flow = false"

    def cells(self, config: IslActConfig, data: IslData) -> list[ev.Cell]:
        return [(flow, bins, config.classifier.name) for flow in data.flows
                for bins in BIN_COUNTS]

    def report(self, config: IslActConfig, data: IslData, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        main = config.classifier.name
        rows = [{"flow": flow, "accuracy_18": self.accuracy(trained, data, (flow, 18, main)),
                 "accuracy_36": self.accuracy(trained, data, (flow, 36, main)),
                 "frames_per_second": round(data.speed[flow], 1)} for flow in data.flows]
        ev.publish(result, events, {"flow_methods": rows})


PROTOCOL = FlowComparison()
