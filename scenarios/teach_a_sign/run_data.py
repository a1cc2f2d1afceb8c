"""What a teach-a-sign run reads before its protocols train anything (`read`).

The demonstrations (synthetic glove sessions or the Auslan recordings), the pseudo-sign
vocabulary when a selected protocol trains on it (strict-unseen, bound), the baselines'
all-pairs distances when a selected protocol scores n-way rounds, and the unfitted
embedder every training clones. Everything after this reads `RunData` and writes the
result: data flows one way.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from common.settings import data_dir
from executors import Executor
from scenarios import protocols as registry
from scenarios.events import Events
from scenarios.teach_a_sign.config import PROTOCOLS, TeachASignConfig
from scenarios.teach_a_sign.data import Demos, auslan_demos, synthetic_demos
from scenarios.teach_a_sign.protocol import NWAYS, baseline_distances, train_fold
from scenarios.teach_a_sign.unseen import Vocabulary, vocabulary_split

SCENARIO = "teach-a-sign"


@dataclass
class RunData:
    """A run's data. `vocabulary` is None unless a selected protocol trains on it;
    `baselines()` computes the baselines' distances once, when first asked (`read` asks
    when a selected protocol declares it scores rounds)."""

    config: TeachASignConfig
    demos: Demos
    prototype: Any
    vocabulary: Vocabulary | None = None
    _baselines: dict[str, np.ndarray] | None = field(default=None, repr=False)

    @property
    def nways(self) -> tuple[int, ...]:
        """The n of the n-way rounds: every one on Auslan, up to the signs there are."""
        c, classes = self.config, len(self.demos.classes)
        return tuple(n for n in NWAYS if c.dataset == "auslan" or n <= classes)

    def baselines(self) -> dict[str, np.ndarray]:
        """The baselines' all-pairs distances by label, the embedder's own name left out
        (it is scored once, as the embedder)."""
        if self._baselines is None:
            c = self.config
            self._baselines = baseline_distances(
                self.demos, [b for b in c.baselines if b != c.embedder.name], c.dtw_step)
        return self._baselines


def asked(config: TeachASignConfig) -> bool:
    """Whether the config names its protocols (any list but the default): then each one
    named runs or is refused; with the default list each runs that the data and the
    budget fields allow, the others said to be off."""
    return tuple(config.protocols) != PROTOCOLS


def runs(config: TeachASignConfig, name: str) -> bool:
    """Whether protocol `name` is in this run (named, and not turned off by the budget)."""
    return name in config.protocols and not registry.get(SCENARIO, name).off(config)


def load_demos(c: TeachASignConfig, executor: Executor | None = None) -> Demos:
    """The run's demonstrations; synthetic sessions are read on `executor` when given."""
    if c.dataset == "auslan":
        demos = auslan_demos(str(data_dir(c.data_dir or None)), c.hand, drift=c.drift,
                             velocity=c.velocity)
        if c.auslan_signs > 0:
            demos = demos.subset(np.isin(demos.labels, demos.classes[:c.auslan_signs]))
        return demos
    demos = synthetic_demos(c.performers, c.repeats, c.seed, c.bad_rate, c.variability,
                            executor=executor)
    return demos.with_velocity() if c.velocity else demos


def load_vocabulary(c: TeachASignConfig, executor: Executor | None = None) -> Vocabulary:
    """The pseudo-signs the strict-unseen network (and the bound's) trains on."""
    return vocabulary_split(c.vocabulary, c.performers, c.vocabulary_repeats, c.seed,
                            c.validation_fraction, c.bad_rate, c.variability,
                            velocity=c.velocity, executor=executor)


def _sessions(demos: Demos) -> str:
    days = sorted(set(demos.groups.tolist()))
    return f" from {len(days)} sessions ({', '.join(days)})" if len(days) > 1 else (
        f" from one session ({days[0]}): no cross-session rounds, they need two")


def read(config: TeachASignConfig, executor: Executor, events: Events) -> RunData:
    """The data the selected protocols need (`reads` of each: "vocabulary", "baselines").

    The executor's workers start first and warm up (imports, the embedder's `warm_up`)
    while this process draws the data; they read the synthetic sessions back, then this
    process computes the baselines' distances."""
    c = config
    events.log(f"teach-a-sign on {c.dataset} data (seed {c.seed}), embedder "
               f"{c.embedder.name}")
    prototype = c.embedder.build(seed=c.seed)
    executor.prestart((train_fold.__module__, type(prototype).__module__))
    demos = load_demos(c, executor)
    events.log(f"{len(demos)} demonstrations of {len(demos.classes)} signs"
               + (_sessions(demos) if c.dataset == "auslan" else ""))
    events.check_cancelled()
    chosen = registry.selected(SCENARIO, c)
    data = RunData(c, demos, prototype)
    registry.check_data(chosen, c, data)  # before the vocabulary and the baselines
    reads = {need for p in chosen for need in getattr(p, "reads", ())}
    if "vocabulary" in reads and c.dataset == "synthetic":
        events.log(f"strict-unseen: {c.vocabulary} pseudo-signs to train on")
        data.vocabulary = load_vocabulary(c, executor)
    if "baselines" in reads:
        data.baselines()
    return data
