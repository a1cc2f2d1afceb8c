"""loco: the paper's leave-one-class-out protocol (§2.3.4-2.3.5, Tables 1 and 2).

One network per fold. On the synthetic signs a fold leaves one sign out (`folds` of the
16, spread evenly over them) and keeps ~20 % of the other signs' takes (stratified) for
validation and early stopping; its *test* rounds draw the anchor and positive from the
left-out sign and the negatives from the validation takes of the others, its *train*
rounds everything from the validation takes. On the Auslan recordings (95 signs) the
folds are `auslan_folds` class-disjoint groups of signs instead, the test rounds drawn
from the unseen group alone. Every round is drawn once and scored for the embedder and
every baseline (a paired comparison), `eval_repeats` times.

Reports Table 1 (`table1`: mean ± SD over folds and repeats, a Test and a Train row per
recognizer), Table 2 (`table2`: each fold and repeat), the metrics `<rec>.test.<n>way`
and `<rec>.train.<n>way` (the scenario's key metric `cnn.test.4way`), the first folds'
learning curves and the first fold's network (`models/cnn.safetensors`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from scenarios.events import Events, Figure
from scenarios.result import Result
from scenarios.teach_a_sign.folds import FoldProtocol, fold_trainings, report_part
from scenarios.teach_a_sign.protocol import (
    Fold,
    ProtocolResult,
    class_folds,
    label,
    spread_pick,
    table2,
)
from scenarios.teach_a_sign.run_data import RunData

#: learning curves shown (more are not legible in one plot)
CURVES = 4


def auslan_groups(config: Any, classes: list[str]) -> list[list[str]]:
    """The Auslan folds' sign groups: the signs in a seeded order, dealt into
    `auslan_folds` groups."""
    order = list(np.random.default_rng(config.seed).permutation(classes))
    k = max(config.auslan_folds, 2)
    return [sorted(order[i::k]) for i in range(k)]


def too_few_signs(config: Any, data: RunData) -> str:
    """An Auslan fold's rounds need two unseen signs, its network others."""
    classes, k = data.demos.classes, max(config.auslan_folds, 2)
    if config.dataset != "auslan" or len(classes) >= 2 * k:
        return ""
    return (f"Auslan: {len(classes)} sign(s); {k} class-disjoint folds need at least "
            f"{2 * k} (two unseen signs a fold); lower auslan_folds or give more signs")


def loco_folds(config: Any, data: RunData) -> list[Fold]:
    """The folds (cross-session and the episodes use the same ones, by training key)."""
    demos, c = data.demos, config
    if c.dataset == "auslan":
        return class_folds(demos, auslan_groups(c, demos.classes), c.validation_fraction,
                           c.seed, strict=True)
    return class_folds(demos, [[x] for x in spread_pick(demos.classes, c.folds)],
                       c.validation_fraction, c.seed, strict=False)


def loco_trainings(config: Any, data: RunData, first_only: bool = False) -> list:
    """The folds' trainings (only the first fold's with `first_only`), keyed as loco's."""
    folds = loco_folds(config, data)
    return fold_trainings("loco", config, data, folds[:1] if first_only else folds)


class Loco(FoldProtocol):
    name = kind = "loco"
    help = "the paper's leave-one-class-out folds, Tables 1-2 (Auslan: class-disjoint folds)"
    tables, table = ("table1", "table2"), "table1"

    def lacks(self, config: Any, data: RunData) -> str:
        return too_few_signs(config, data)

    def folds(self, config: Any, data: RunData) -> list[Fold]:
        return loco_folds(config, data)

    def metric(self, rec: str, group: str, n: int) -> str | None:
        return f"{rec}.{group}.{n}way"

    def report(self, config: Any, data: RunData, trained: Mapping[str, Any], result: Result,
               events: Events) -> None:
        part = self.score(config, data, trained, events)
        report_part(self.kind, part, data.nways, result, events, self.table, self.groups,
                    self.metric)
        result.tables["table2"] = table2(part.rows, self.kind, data.nways)
        _learning_curves(part, result)
        first = next(iter(part.models.values()), None)
        if hasattr(first, "to_bytes"):  # the network the episodes use without strict-unseen
            result.models[label(config.embedder.name)] = first.to_bytes()


def _learning_curves(part: ProtocolResult, result: Result) -> None:
    shown = list(part.histories)[:CURVES]
    if not shown:  # an embedder that does not train by epochs
        return
    result.figures["learning_curves"] = Figure.lines(
        "triplet loss per epoch (first leave-one-class-out folds)",
        {f"{k} {s}": (list(range(1, len(part.histories[k][f"{s}_loss"]) + 1)),
                      part.histories[k][f"{s}_loss"])
         for k in shown for s in ("train", "val")}, "epoch", "loss")


PROTOCOL = Loco()
