"""`hri run S --plan`: what a run would do and how long it would take, here, before it does.

The estimate is measured, not looked up: the plan reads the run's data as the run would
(timed), then times one `sample()` of each protocol step on that data — one epoch of a
fold's training, a batch of scoring rounds — and multiplies by the step's `count`. So an
AVX2 laptop and an AMX server each get their own figure. Steps that run as executor jobs
are laid on the workers longest first (the way the batch is ordered); the rest runs in
the run's own process after them.
"""

from __future__ import annotations

import sys
import time
from dataclasses import asdict, dataclass, field
from typing import Any

from executors import Execution
from scenarios import protocols as registry
from scenarios.events import Events
from scenarios.protocols import Step

FAST_SAMPLE_S = 2.0
"""A sample quicker than this is timed a second time and the faster taken: the first call
of anything pays its imports and caches, which the run pays once, not per unit."""


@dataclass(frozen=True)
class PlanRow:
    protocol: str
    step: str
    count: float
    unit: str
    seconds_per_unit: float
    jobs: int
    epochs: int

    @property
    def seconds(self) -> float:
        """All of this step's work (every job of it together)."""
        return self.count * self.seconds_per_unit * max(self.jobs, 1)


@dataclass
class Plan:
    scenario: str
    protocols: list[str]
    skipped: dict[str, str]
    executor: str
    workers: int
    trainings: int
    read_seconds: float
    rows: list[PlanRow] = field(default_factory=list)

    @property
    def estimate_seconds(self) -> float:
        """Reading, then the jobs laid on the workers, then the in-process work."""
        return self.read_seconds + makespan(
            [r.count * r.seconds_per_unit for r in self.rows for _ in range(r.jobs)],
            self.workers) + sum(r.seconds for r in self.rows if r.jobs == 0)

    def to_dict(self) -> dict[str, Any]:
        out = asdict(self)
        out["rows"] = [{**asdict(r), "seconds": r.seconds} for r in self.rows]
        out["estimate_seconds"] = self.estimate_seconds
        return out


def makespan(durations: list[float], workers: int) -> float:
    """When the last of `durations` ends, longest first onto the least loaded worker."""
    loads = [0.0] * max(workers, 1)
    for d in sorted(durations, reverse=True):
        loads[loads.index(min(loads))] += d
    return max(loads)


def time_sample(step: Step) -> float:
    """Seconds one unit of `step` takes here (0 for a step with nothing to time)."""
    if step.sample is None:
        return 0.0
    start = time.perf_counter()
    step.sample()
    took = time.perf_counter() - start
    if took < FAST_SAMPLE_S:
        start = time.perf_counter()
        step.sample()
        took = min(took, time.perf_counter() - start)
    return took


def make_plan(scenario: Any, config: Any, execution: Execution | None = None,
              events: Events | None = None) -> Plan:
    """Read the data, select and check the protocols, time each step's sample."""
    events = events or Events()
    resolved = (execution or Execution()).resolved()
    skipped = {name: why for name in config.protocols
               if (why := registry.get(scenario.name, name).off(config))}
    chosen = registry.selected(scenario.name, config)
    start = time.perf_counter()
    with resolved.make() as executor:
        data = scenario.read(config, executor, events)
    read_seconds = time.perf_counter() - start
    if "torch" in sys.modules:  # samples train as every run and worker does: one thread
        sys.modules["torch"].set_num_threads(1)
    registry.check_data(chosen, config, data)
    trainings, _ = registry.batch(chosen, config, data)
    plan = Plan(scenario.name, [p.name for p in chosen], skipped, resolved.executor,
                max(resolved.workers, 1), len(trainings), read_seconds)
    for protocol in chosen:
        for step in protocol.steps(config, data):
            events.check_cancelled()
            events.log(f"timing {protocol.name}: {step.label}")
            plan.rows.append(PlanRow(protocol.name, step.label, step.count, step.unit,
                                     time_sample(step), step.jobs, step.epochs))
    return plan
