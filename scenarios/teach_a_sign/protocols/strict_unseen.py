"""strict-unseen: a network that never saw a paper sign, scored on all 16 of them.

What one-shot LfD promises is a sign the network never saw, taught once. The embedder
trains on `vocabulary` pseudo-signs (`performers.pseudo_signs`, each at least a stated
distance from the paper signs and from each other) signed by the run's people and more
(`unseen.SIGNERS`), with far positives unless `vocabulary_positives = "random"`
(`unseen.vocabulary_embedder`), and stops early on pseudo-signs it does not train on.
Every n-way round is drawn from the 16 paper signs, none of them in training, in two
groups scored for the embedder and every baseline on the same rounds: *test* (any take
against any) and *performer* (the anchor by one person, positive and negatives by the
others: taught by one person, shown by another). `vocabulary = 0`: off. Synthetic only.

Reports the table `strict_unseen`, `strict_unseen.<rec>.<n>way` and
`strict_unseen_performer.<rec>.<n>way`, and the network (`models/cnn_strict_unseen`):
when the run drew its vocabulary as `hri teach`'s default embedder is drawn (the standard
preset) it is also kept in the cache as that embedder (`embedder.keep_run_embedder`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from scenarios.events import Events
from scenarios.protocols import Step, Training
from scenarios.result import Result
from scenarios.teach_a_sign.embedder import keep_run_embedder
from scenarios.teach_a_sign.folds import (
    RawDistances,
    TeachProtocol,
    report_part,
    training,
    training_step,
)
from scenarios.teach_a_sign.protocol import ProtocolResult, label
from scenarios.teach_a_sign.run_data import RunData
from scenarios.teach_a_sign.unseen import (
    PROTOCOL as KEY,
)
from scenarios.teach_a_sign.unseen import (
    score_strict_unseen,
    unseen_job,
    vocabulary_embedder,
)

#: why the protocols of the pseudo-signs need the synthetic data
PSEUDO_SIGNS = "its pseudo-signs are synthetic glove sessions"


def unseen_args(config: Any, data: RunData) -> tuple:
    """`train_fold`'s arguments for the network of the pseudo-signs."""
    return unseen_job(data.vocabulary, vocabulary_embedder(data.prototype,
                                                           config.vocabulary_positives))


def unseen_training(config: Any, data: RunData) -> Training:
    """The network of the pseudo-signs, keyed `strict_unseen` (the episodes share it)."""
    return training(KEY, unseen_args(config, data), f"{KEY} training")


def model_name(config: Any) -> str:
    """The network's name among the run's models (`cnn_strict_unseen`)."""
    return f"{label(config.embedder.name)}_{KEY}"


class StrictUnseen(TeachProtocol):
    name = "strict-unseen"
    help = ("the network trained on pseudo-signs only, one-shot on all 16 paper signs "
            "(synthetic)")
    tables = (KEY,)
    reads = ("vocabulary", "baselines")
    budget_field = "vocabulary"
    synthetic = PSEUDO_SIGNS

    def trains(self, config: Any, data: RunData) -> list[Training]:
        return [unseen_training(config, data)]

    def report(self, config: Any, data: RunData, trained: Mapping[str, Any], result: Result,
               events: Events) -> None:
        model = trained[KEY]
        part = _score(model, config, data)
        report_part(KEY, part, data.nways, result, events, KEY, ("test", "performer"),
                    _metric)
        if hasattr(model, "to_bytes"):
            result.models[model_name(config)] = model.to_bytes()
        if keep_run_embedder(config, model, data.vocabulary):
            events.log("its strict-unseen network is kept as the embedder `hri teach` "
                       "gives a new library")

    def steps(self, config: Any, data: RunData) -> list[Step]:
        args = unseen_args(config, data)
        return [training_step(f"the network of {config.vocabulary} pseudo-signs",
                              args, args[0], 1),
                Step("n-way rounds on the 16 paper signs", 1,
                     lambda: _score(RawDistances(), config, data), "protocol")]


def _score(model: Any, config: Any, data: RunData) -> ProtocolResult:
    return score_strict_unseen(model, data.demos, data.baselines(),
                               label(config.embedder.name), data.nways, config.rounds,
                               config.eval_repeats, config.seed)


def _metric(rec: str, group: str, n: int) -> str | None:
    return f"{KEY}.{rec}.{n}way" if group == "test" else f"{KEY}_performer.{rec}.{n}way"


PROTOCOL = StrictUnseen()
