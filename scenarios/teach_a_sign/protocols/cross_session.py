"""cross-session: taught on one day, asked on another (the Auslan recordings' sessions).

The same class-disjoint folds and networks as loco's (the trainings are loco's, shared by
key: nothing trains twice). Within each fold's unseen signs, for every ordered pair of
recording sessions, a round's positive and negatives — the library — come from one
session and its anchor — the query — from the other (`protocol.session_pairs`), scored
for the embedder and every baseline. The rounds are drawn from a generator of their own
(`[seed, fold, 1]`), so loco's rounds are the same with or without them. On one session
there is nothing to pair: with the default protocol list that is said and skipped, named
in `protocols` it is refused. Auslan only (the synthetic people record no sessions).

Reports the table `cross_session` and `cross_session.<rec>.<n>way`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from scenarios.events import Events
from scenarios.protocols import Step, Training
from scenarios.result import Result
from scenarios.teach_a_sign.folds import (
    TeachProtocol,
    fold_models,
    fold_step,
    report_part,
    scoring_step,
)
from scenarios.teach_a_sign.protocol import Fold, label, score_folds, session_pairs
from scenarios.teach_a_sign.protocols.loco import loco_folds, loco_trainings, too_few_signs
from scenarios.teach_a_sign.run_data import RunData, asked

KEY = "cross_session"


def session_folds(config: Any, data: RunData) -> list[Fold]:
    """loco's folds, each whose unseen signs were recorded in two sessions or more
    carrying its session pairs as the group `cross_session` (none: one session)."""
    folds = loco_folds(config, data)
    for fold in folds:
        pairs = session_pairs(data.demos, fold.test)
        if pairs:
            fold.extra[KEY] = pairs
    return folds if any(f.extra for f in folds) else []


class CrossSession(TeachProtocol):
    name = "cross-session"
    help = "Auslan: taught in one recording session, asked in another (loco's networks)"
    tables = (KEY,)
    reads = ("baselines",)

    def wrong_data(self, config: Any) -> str:
        return "" if config.dataset == "auslan" else (
            "the synthetic performers record no sessions (dataset = auslan)")

    def lacks(self, config: Any, data: RunData) -> str:
        sessions = sorted(set(data.demos.groups.tolist()))
        if len(sessions) < 2 and asked(config):
            return f"it needs two recording sessions; this data has one ({sessions[0]})"
        return too_few_signs(config, data)

    def trains(self, config: Any, data: RunData) -> list[Training]:
        return loco_trainings(config, data)

    def report(self, config: Any, data: RunData, trained: Mapping[str, Any], result: Result,
               events: Events) -> None:
        folds = session_folds(config, data)
        if not folds:  # one session (the default list): said when the data was read
            return
        part = score_folds(data.demos, folds, fold_models("loco", folds, trained),
                           data.baselines(), label(config.embedder.name), data.nways,
                           config.rounds, config.eval_repeats, config.seed, KEY,
                           lambda *_: events.check_cancelled(), extra_only=True)
        report_part(KEY, part, data.nways, result, events, KEY, (KEY,), _metric)

    def steps(self, config: Any, data: RunData) -> list[Step]:
        folds = session_folds(config, data)
        if not folds:
            return []
        rows = [scoring_step(config, data, folds[:1], self.name, len(folds), extra_only=True)]
        if "loco" not in config.protocols:  # else loco's row times the same trainings
            rows.insert(0, fold_step(config, data, loco_folds(config, data),
                                     "loco's networks, one per fold"))
        return rows


def _metric(rec: str, group: str, n: int) -> str | None:
    return f"{KEY}.{rec}.{n}way" if group == KEY else None


PROTOCOL = CrossSession()
