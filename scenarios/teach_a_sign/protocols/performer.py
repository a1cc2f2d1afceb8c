"""performer: leave-one-performer-out, a sign taught by somebody else.

One network per left-out performer (`performer_folds` of them, spread evenly over the
people; 0: off), trained on everybody else's takes. Its test rounds take the anchor from
the left-out performer and the positive and negatives from the others: one person's
demonstration recognised against another person's library. Synthetic performers only
(Auslan's groups are sessions: cross-session).

Reports the table `performer_out` and `performer.<rec>.<n>way`.
"""

from __future__ import annotations

from typing import Any

from scenarios.teach_a_sign.folds import FoldProtocol
from scenarios.teach_a_sign.protocol import Fold, performer_folds, spread_pick
from scenarios.teach_a_sign.run_data import RunData


class Performer(FoldProtocol):
    name = "performer"
    help = "leave-one-performer-out: anchors by the left-out person (synthetic)"
    tables = ("performer_out",)
    kind, table = "performer", "performer_out"
    budget_field = "performer_folds"
    synthetic = ("Auslan's groups are recording sessions, not performers: cross-session is "
                 "their protocol")

    def folds(self, config: Any, data: RunData) -> list[Fold]:
        people = sorted(set(data.demos.groups.tolist()))
        return performer_folds(data.demos, spread_pick(people, config.performer_folds),
                               config.validation_fraction, config.seed)


PROTOCOL = Performer()
