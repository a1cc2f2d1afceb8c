"""bound: the rival that knew the signs — what the episodes miss from never seeing them.

For each person, the same embedder trained on the same pseudo-signs plus every paper-sign
take by everybody else (the episodes' taught and untaught signs and their teachers
included; only the person asking left out) scores that person's queries in every lesson
the episodes draw with the strict-unseen network (`bound.score_bound`). Its libraries
normalise and cut as the episodes' do: a cohort of what it trained on, the cut calibrated
on the held-out pseudo-signs. A one-shot recogniser of unseen signs that comes near it is
limited by how people differ, not by the signs it never saw. One training per person, in
the same batch as every other protocol's. With the default protocol list it runs when
`episode_bound = true`; `vocabulary = 0` or `episodes = 0` turn it off. Synthetic only.

Reports the table `episodes_bound` and `episodes.bound.recognised`,
`episodes.bound.unknown_rejected`, `episodes.bound.best_cut.recognised`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from scenarios.events import Events
from scenarios.protocols import Step, Training
from scenarios.result import Result
from scenarios.teach_a_sign.bound import bound_jobs, people, score_bound
from scenarios.teach_a_sign.episodes import draw_lessons
from scenarios.teach_a_sign.folds import TeachProtocol, training, training_step
from scenarios.teach_a_sign.protocols.strict_unseen import PSEUDO_SIGNS
from scenarios.teach_a_sign.run_data import RunData, asked


def lessons(config: Any, data: RunData) -> list:
    """The episodes' lessons with the strict-unseen network (every paper sign asked)."""
    return draw_lessons(data.demos, config.episodes, [], config.seed, config.episode_lessons)


class Bound(TeachProtocol):
    name = "bound"
    help = ("the episodes scored by, per person, a network that also trained on the "
            "others' paper-sign takes (synthetic; episode_bound)")
    tables = ("episodes_bound",)
    reads = ("vocabulary",)
    synthetic = PSEUDO_SIGNS

    def budget_off(self, config: Any) -> str:
        if not asked(config) and not config.episode_bound:
            return "episode_bound = false"
        if config.vocabulary <= 0:
            return "vocabulary = 0 (it trains on the pseudo-signs)"
        return "episodes = 0 (it scores the episodes' queries)" if config.episodes <= 0 \
            else ""

    def trains(self, config: Any, data: RunData) -> list[Training]:
        jobs = bound_jobs(data.vocabulary, data.demos, data.prototype)
        return [training(f"bound:{who}", args, f"bound without {who}")
                for who, args in zip(people(data.demos), jobs, strict=True)]

    def report(self, config: Any, data: RunData, trained: Mapping[str, Any], result: Result,
               events: Events) -> None:
        models = [trained[f"bound:{who}"] for who in people(data.demos)]
        score_bound(models, data.vocabulary, data.demos, lessons(config, data), config.seed,
                    config.open_set_recall, result)

    def steps(self, config: Any, data: RunData) -> list[Step]:
        jobs = bound_jobs(data.vocabulary, data.demos, data.prototype)
        return [training_step("a network per person", jobs[0],
                              data.prototype, len(jobs))]


PROTOCOL = Bound()
