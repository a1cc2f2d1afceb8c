"""The episodes' bound: a recogniser that learned the very signs it is asked, from others.

The episodes ask a network that never saw a paper sign to recognise one shown by
somebody else after a single demonstration. How much of what it misses comes from never
having seen the sign, and how much from people signing differently? `episode_bound`
answers with the strongest fair rival: for each person, the same embedder trained on the
same pseudo-signs plus every paper-sign take by everybody else (the episodes' taught and
untaught signs and their teachers included; only the person asking left out) scores that
person's queries in every lesson. Its libraries normalise and cut as the run's do: a
cohort of what it trained on, the cut calibrated on the held-out pseudo-signs. A one-shot
recogniser of unseen signs that comes near `episodes.bound.*` is limited by how people
differ, not by the signs it never saw.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from scenarios.result import Result
from scenarios.teach_a_sign.data import Demos
from scenarios.teach_a_sign.episodes import (
    rates,
    recognised_at_rejection,
    recognised_only,
    record_rates,
)
from scenarios.teach_a_sign.unseen import Vocabulary, cohort_open_set


def people(demos: Demos) -> list[str]:
    """The persons of the paper-sign demonstrations, one bound network each."""
    return sorted(set(demos.groups.tolist()))


def _training(vocabulary: Vocabulary, demos: Demos, who: str) -> tuple[np.ndarray, np.ndarray]:
    """The pseudo-signs the run's embedder trains on, plus every paper-sign take not by
    `who`."""
    pseudo, others = vocabulary.demos, demos.groups != who
    return (np.concatenate([pseudo.images[vocabulary.train], demos.images[others]]),
            np.concatenate([pseudo.labels[vocabulary.train], demos.labels[others]]))


def bound_jobs(vocabulary: Vocabulary, demos: Demos, prototype: Any) -> list[tuple]:
    """`train_fold`'s arguments, one per person (`people`): trained on `_training`,
    validated (early stopping) on the held-out pseudo-signs as the run's embedder is."""
    pseudo, val = vocabulary.demos, vocabulary.val
    return [(prototype, *_training(vocabulary, demos, who), pseudo.images[val],
             pseudo.labels[val]) for who in people(demos)]


def score_bound(models: list[Any], vocabulary: Vocabulary, demos: Demos, lessons: list,
                seed: int, recall: float, result: Result) -> None:
    """Every lesson's queries by each person, recognised by the network trained without
    them (`models`, in `people` order): `episodes.bound.recognised`,
    `episodes.bound.unknown_rejected` and `episodes.bound.best_cut.recognised`, pooled
    over everyone as the episodes' own rates are."""
    pseudo, val = vocabulary.demos, vocabulary.val
    rows = []
    for who, model in zip(people(demos), models, strict=True):
        cohort = _training(vocabulary, demos, who)[0]
        open_set = cohort_open_set(model, cohort, pseudo.images[val], pseudo.labels[val],
                                   pseudo.groups[val], seed, recall)
        embeddings = np.asarray(model.transform(demos.images))
        rows += recognised_only(lessons, open_set, embeddings, demos, shown_by=who)
    record_rates(result, "episodes.bound", *rates(rows))
    result.metrics["episodes.bound.best_cut.recognised"] = recognised_at_rejection(rows)
    result.tables["episodes_bound"] = rows
