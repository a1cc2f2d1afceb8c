"""What teach-a-sign's protocols share: when each one runs, the fold trainings, the report.

`TeachProtocol` decides `off` and `missing` the same way for all: a budget field of an
earlier version (`strict_folds = 0`, `vocabulary = 0`, `episodes = 0`) turns its protocol
off; with the default `protocols` list a protocol the data cannot feed (a synthetic-only
one on Auslan, cross-session on synthetic performers) is off too, said in the log, so old
command lines and recorded configs mean what they meant; a protocol *named* in
`protocols` on data it cannot use is refused before anything trains.

`FoldProtocol` is one network per fold (`protocol.train_fold`, keyed `"<kind>:<fold>"`,
so two protocols on the same folds share the trainings) scored on the fold's n-way rounds
for the embedder and every baseline (`protocol.score_folds`), reported as a Table 1
layout and metrics (`report_part`).
"""

from __future__ import annotations

import importlib
from abc import abstractmethod
from collections.abc import Callable, Mapping
from typing import Any

from sklearn.base import clone

from executors import Job
from executors.jobs import torch_threads
from scenarios.events import Events, Figure
from scenarios.protocols import Protocol, Step, Training
from scenarios.result import Result
from scenarios.teach_a_sign.protocol import (
    Fold,
    ProtocolResult,
    fold_jobs,
    label,
    score_folds,
    summary,
    table1,
    train_fold,
)
from scenarios.teach_a_sign.run_data import RunData, asked

#: a metric's name from (recognizer, group, n); None: that group is in the table only
MetricName = Callable[[str, str, int], str | None]


class TeachProtocol(Protocol):
    """A teach-a-sign protocol. Subclasses say `budget_off` (the fields that turn it off:
    by default `budget_field` at 0), `wrong_data` (the kind of data it cannot use, from
    the config alone: by default the Auslan recordings when `synthetic` says why it needs
    the synthetic data) and `lacks` (what the data read lacks); `reads` what
    `run_data.read` must read for it."""

    reads: tuple[str, ...] = ()
    budget_field = ""
    synthetic = ""

    def budget_off(self, config: Any) -> str:
        if self.budget_field and getattr(config, self.budget_field) <= 0:
            return f"{self.budget_field} = 0"
        return ""

    def wrong_data(self, config: Any) -> str:
        return synthetic_only(config, self.synthetic) if self.synthetic else ""

    def lacks(self, config: Any, data: RunData) -> str:
        return ""

    def off(self, config: Any) -> str:
        return self.budget_off(config) or ("" if asked(config) else self.wrong_data(config))

    def missing(self, config: Any, data: RunData) -> str:
        return self.wrong_data(config) or self.lacks(config, data)


def synthetic_only(config: Any, what: str) -> str:
    """Why a protocol of the synthetic signs cannot run on the Auslan recordings."""
    return "" if config.dataset == "synthetic" else f"{what} (dataset = synthetic)"


def training(key: str, job_args: tuple, job_label: str) -> Training:
    """`train_fold` on `job_args` as a keyed training, heavier the more it trains on."""
    return Training(key, Job(train_fold, job_args, job_label), weight=float(len(job_args[1])))


def fold_trainings(kind: str, config: Any, data: RunData, folds: list[Fold]
                   ) -> list[Training]:
    """One training per fold, keyed `"<kind>:<fold name>"`."""
    jobs = fold_jobs(data.demos, folds, data.prototype, config.augment, config.seed)
    return [training(f"{kind}:{f.name}", args, f"{kind} fold {k}")
            for k, (f, args) in enumerate(zip(folds, jobs, strict=True))]


def fold_models(kind: str, folds: list[Fold], trained: Mapping[str, Any]) -> list[Any]:
    return [trained[f"{kind}:{f.name}"] for f in folds]


def report_part(name: str, part: ProtocolResult, nways: tuple[int, ...], result: Result,
                events: Events, table: str, groups: tuple[str, ...], metric: MetricName
                ) -> dict:
    """Table `table` (a Table 1 layout of `groups`) and a metric per (recognizer, group,
    n) that `metric` names; the stats (`protocol.summary`) returned."""
    stats = summary(part.rows, name)
    if not part.rows:
        return stats
    for (rec, group, n), (mean, _) in stats.items():
        key = metric(rec, group, n)
        if key is not None:
            result.metrics[key] = mean
    result.tables[table] = table1(stats, nways, groups)
    events.table(table, result.tables[table])
    return stats


def epoch_figure(events: Events, title: str) -> Callable[[str, int, int, dict], None]:
    """`score_folds`' `on_epoch`: the learning curves so far, as an event."""
    curves: dict[str, tuple] = {}

    def on_epoch(name: str, epoch: int, _: int, history: dict) -> None:
        xs = list(range(1, epoch + 1))
        curves[f"{name} train"] = (xs, history["train_loss"])
        curves[f"{name} val"] = (xs, history["val_loss"])
        events.figure("learning_curves", Figure.lines(title, curves, "epoch", "loss"))

    return on_epoch


class FoldProtocol(TeachProtocol):
    """One network per fold (`folds`), the fold's test and train groups scored for it and
    every baseline; `table` the table, `metric` the metrics' names."""

    kind = ""
    table = ""
    groups: tuple[str, ...] = ("test", "train")
    reads = ("baselines",)

    @abstractmethod
    def folds(self, config: Any, data: RunData) -> list[Fold]:
        """The folds this protocol trains one network on each."""

    def metric(self, rec: str, group: str, n: int) -> str | None:
        return f"{self.kind}.{rec}.{n}way" if group == "test" else None

    def trains(self, config: Any, data: RunData) -> list[Training]:
        return fold_trainings(self.kind, config, data, self.folds(config, data))

    def score(self, config: Any, data: RunData, trained: Mapping[str, Any],
              events: Events) -> ProtocolResult:
        folds = self.folds(config, data)
        return score_folds(data.demos, folds, fold_models(self.kind, folds, trained),
                           data.baselines(), label(config.embedder.name), data.nways,
                           config.rounds, config.eval_repeats, config.seed, self.kind,
                           lambda *_: events.check_cancelled(),
                           epoch_figure(events, f"triplet loss per epoch ({self.name})"))

    def report(self, config: Any, data: RunData, trained: Mapping[str, Any], result: Result,
               events: Events) -> None:
        part = self.score(config, data, trained, events)
        report_part(self.kind, part, data.nways, result, events, self.table, self.groups,
                    self.metric)

    def steps(self, config: Any, data: RunData) -> list[Step]:
        folds = self.folds(config, data)
        return [fold_step(config, data, folds, "a network per fold"),
                scoring_step(config, data, folds[:1], self.kind, len(folds))] if folds else []


# -- what `hri run --plan` times ---------------------------------------------------------------
def epochs(prototype: Any) -> int:
    """The epochs a training runs at most (1 for an embedder without epochs)."""
    return int(prototype.get_params().get("max_epochs", 1))


def one_epoch(job_args: tuple) -> Callable[[], Any]:
    """A sample: the job's training cut to one epoch (the whole fit when it has none), on
    one torch thread and one BLAS thread as an executor runs a job."""
    prototype, *rest = job_args
    if "max_epochs" in prototype.get_params():
        prototype = clone(prototype).set_params(max_epochs=1)

    def sample() -> Any:
        with torch_threads(1):
            return train_fold(prototype, *rest)

    return sample


def training_step(label_: str, job_args: tuple, prototype: Any, jobs: int) -> Step:
    """`jobs` trainings like `job_args`', each up to `epochs` epochs, timed on one epoch
    once the process is warm (the embedder's `warm_up` and a first epoch, untimed: what a
    run's workers pay once, as they start, not every epoch)."""
    warm = getattr(importlib.import_module(type(prototype).__module__), "warm_up", None)
    if warm is not None:
        warm()
    sample = one_epoch(job_args)
    sample()
    n = epochs(prototype)
    return Step(label_, n, sample, "epoch", jobs=jobs, epochs=n)


def fold_step(config: Any, data: RunData, folds: list[Fold], label_: str) -> Step:
    """The trainings of `folds`, timed on the first one's."""
    args = fold_jobs(data.demos, folds[:1], data.prototype, config.augment, config.seed)[0]
    return training_step(label_, args, data.prototype, len(folds))


class RawDistances:
    """A fold network's stand-in when timing the rounds: the raw images' distances."""

    def pairwise(self, X: Any) -> Any:
        from recognizers.metrics import cosine_distances

        return cosine_distances(X.reshape(len(X), -1))


def scoring_step(config: Any, data: RunData, folds: list[Fold], kind: str, count: int,
                 extra_only: bool = False) -> Step:
    """The n-way rounds of `count` folds, timed on `folds` with a stand-in network."""
    def sample() -> None:
        score_folds(data.demos, folds, [RawDistances()] * len(folds), data.baselines(),
                    "embedder", data.nways, config.rounds, config.eval_repeats,
                    config.seed, kind, lambda *_: None, extra_only=extra_only)

    return Step("n-way rounds of every recognizer, per fold", count, sample, "fold")
