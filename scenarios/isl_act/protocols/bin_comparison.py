"""bin-comparison: 18 against 36 direction bins (the `bins_18_vs_36` table).

Every scored classifier (`classifier`, then `compare_classifiers`) under held-out
performer on the run's flow, with the histogram of 18 and of 36 bins taken from the same
motion — cells shared with held-out-performer.

Reports the `bins_18_vs_36` table (a row per bin count, a column per classifier).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from scenarios.events import Events
from scenarios.isl_act import evaluation as ev
from scenarios.isl_act.config import BIN_COUNTS, IslActConfig
from scenarios.isl_act.data import IslData
from scenarios.result import Result


class BinComparison(ev.CellProtocol):
    name = "bin-comparison"
    help = "18 vs 36 direction bins, a column per scored classifier"
    tables = ("bins_18_vs_36",)

    def cells(self, config: IslActConfig, data: IslData) -> list[ev.Cell]:
        return [(config.flow, bins, name) for bins in BIN_COUNTS
                for name in config.classifiers()]

    def report(self, config: IslActConfig, data: IslData, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        rows = [{"bins": bins, **{name: self.accuracy(trained, data, (config.flow, bins, name))
                                  for name in config.classifiers()}} for bins in BIN_COUNTS]
        ev.publish(result, events, {"bins_18_vs_36": rows})


PROTOCOL = BinComparison()
