"""episodes: teach → recognise → perform on the robot, with an open-set cut.

The network is the strict-unseen one when this run trains it (no paper sign in its
training; the cut calibrated on held-out pseudo-signs, the scores normalised against a
cohort of those it trained on), else loco's first fold's (the cut from that fold's
validation takes; on Auslan from the other folds' networks on the signs each never
trained on, `unseen.transferred_open_sets`) — shared with those protocols by training
key, never trained twice. Every person in turn teaches `episodes` signs once each into a
fresh library, `episode_lessons` lessons in all; every other person's takes of the
taught signs must be recognised and everybody's takes of the untaught ones come out
`unknown` (`episodes.run_episodes`). The first lesson's signs are performed by the robot
(frames; the first also on the other engine, the joint trajectories compared).
`episodes = 0`: off.

Reports the tables `episodes` and `imitation`, `episodes.recognised`,
`episodes.unknown_rejected`, `episodes.best_cut.recognised`, `episodes.plain.*`,
`open_set.*`, `imitation.*`, the robot's frames, and the network's open set beside its
checkpoint (`models/<network>.cohort.npy`, for `hri teach --model`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from recognizers.score_norm import CohortNorm
from scenarios.events import Events
from scenarios.protocols import Step, Training
from scenarios.result import Result
from scenarios.teach_a_sign.data import Demos
from scenarios.teach_a_sign.episodes import (
    _track,
    _unseen_signs,
    draw_lessons,
    recognised_only,
    run_episodes,
)
from scenarios.teach_a_sign.folds import TeachProtocol, fold_step
from scenarios.teach_a_sign.lfd import imitate, perform
from scenarios.teach_a_sign.protocol import Fold, label
from scenarios.teach_a_sign.protocols.loco import loco_folds, loco_trainings, too_few_signs
from scenarios.teach_a_sign.protocols.strict_unseen import KEY, model_name, unseen_training
from scenarios.teach_a_sign.run_data import RunData, runs
from scenarios.teach_a_sign.unseen import COHORT, OpenSet, transferred_open_sets


def on_unseen(config: Any) -> bool:
    """Whether the episodes use the strict-unseen network (this run trains it)."""
    return runs(config, "strict-unseen")


class Episodes(TeachProtocol):
    name = "episodes"
    help = ("teach → recognise → perform on the robot, open-set cut (strict-unseen's "
            "network when it runs, else loco's first fold's)")
    tables = ("episodes", "imitation")
    budget_field = "episodes"

    def lacks(self, config: Any, data: RunData) -> str:
        return "" if on_unseen(config) else too_few_signs(config, data)

    def trains(self, config: Any, data: RunData) -> list[Training]:
        if on_unseen(config):
            return [unseen_training(config, data)]
        # Auslan: every fold, whose networks calibrate the first one's cut
        return loco_trainings(config, data, first_only=config.dataset != "auslan")

    def report(self, config: Any, data: RunData, trained: Mapping[str, Any], result: Result,
               events: Events) -> None:
        c, demos = config, data.demos
        if on_unseen(c):
            v = data.vocabulary
            model, first, kept = trained[KEY], None, model_name(c)
            calibration = v.demos.subset(np.isin(np.arange(len(v.demos)), v.val))
            cohort, transferred = v.demos.images[v.train], None
        else:
            folds = loco_folds(c, data)
            first, calibration = folds[0], None
            model, kept = trained[f"loco:{first.name}"], label(c.embedder.name)
            cohort = demos.images[first.train]
            transferred = _other_folds_open_sets(c, data, folds, trained, model, cohort,
                                                 events)
        if hasattr(model, "to_bytes"):
            result.models.setdefault(kept, model.to_bytes())
        _, open_set = run_episodes(c, demos, model, first, result, events, calibration,
                                   cohort, transferred)
        if open_set.cohort is not None and kept in result.models:  # for `hri teach --model`
            result.files[f"models/{kept}.cohort.npy"] = open_set.cohort.npy_bytes()
            result.metrics["open_set.cohort_top_k"] = float(open_set.cohort.top_k)

    def steps(self, config: Any, data: RunData) -> list[Step]:
        rows, asked = [], data.demos
        if on_unseen(config):
            cohort = min(COHORT, len(data.vocabulary.train))
        else:
            folds = loco_folds(config, data)
            asked = _unseen_signs(data.demos, folds[0], config.episodes)
            cohort = min(COHORT, len(folds[0].train))
            if "loco" not in config.protocols:  # else loco's row times these trainings
                every = config.dataset == "auslan"  # the other folds' cut the first one's
                rows.append(fold_step(config, data, folds if every else folds[:1],
                                      "loco's networks, one per fold" if every else
                                      "loco's first fold's network"))
        lessons = draw_lessons(asked, config.episodes, [], config.seed,
                               config.episode_lessons)
        rows.append(Step("a library per lesson, every take asked",
                         len(lessons), lambda: _one_lesson(data, asked, lessons, cohort),
                         "lesson"))
        rows.append(Step("the robot performs the first lesson's signs (+ one on the other "
                         "engine)", len(lessons[0][1]) + 1,
                         lambda: _perform_one(config, asked, lessons), "sign"))
        return rows


def _other_folds_open_sets(c: Any, data: RunData, folds: list[Fold],
                           trained: Mapping[str, Any], model: Any, cohort: np.ndarray,
                           events: Events) -> tuple[OpenSet, OpenSet] | None:
    """Auslan: the first fold's network cut where the other folds' networks let
    `open_set_recall` of their unseen signs' one-shot matches through
    (`unseen.transferred_open_sets`), not on its own validation takes of signs it trained
    on. None elsewhere (synthetic runs calibrate on held-out pseudo-signs or,
    leave-one-class-out, on the fold's validation)."""
    if c.dataset != "auslan":
        return None
    demos = data.demos
    others = [(trained[f"loco:{f.name}"], demos.images[f.train],
               demos.subset(np.isin(np.arange(len(demos)), f.test))) for f in folds[1:]
              if f"loco:{f.name}" in trained]
    if not others:
        return None
    events.log(f"open set: the cut that lets {c.open_set_recall:.0%} of the one-shot matches "
               f"through for the other {len(others)} folds' networks, on the signs each "
               "never trained on")
    return transferred_open_sets(model, cohort, others, c.seed, c.open_set_recall)


def _one_lesson(data: RunData, asked: Demos, lessons: list, cohort: int) -> None:
    """A sample: the first lesson's library and queries on stand-in embeddings, normalised
    against a stand-in cohort of the run's cohort's size, as the libraries are."""
    rng = np.random.default_rng(0)
    dim = int(data.prototype.get_params().get("embedding_dim", 512))
    embeddings = rng.normal(size=(len(asked), dim)).astype(np.float32)
    norm = CohortNorm(rng.normal(size=(max(cohort, 2), dim)))
    recognised_only(lessons[:1], OpenSet(0.5, norm), embeddings, asked)


def _perform_one(config: Any, asked: Demos, lessons: list) -> None:
    """A sample: the first taught sign retargeted and performed on the run's engine."""
    i = next(iter(lessons[0][1].values()))
    trajectory = imitate(_track(asked, i), config.robot).trajectory
    perform(trajectory, config.robot, config.engine, config.frame_width, config.frame_height)


PROTOCOL = Episodes()
