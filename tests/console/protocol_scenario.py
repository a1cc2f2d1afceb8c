"""`tally`: a tiny scenario built from protocols, for the tests of `scenarios.protocols`,
`scenarios.plan` and `hri run --plan`.

Its data are a few numbers per session; `total` trains a "model" (their sum) as an
executor job, `mean` shares that training by key, `by-session` needs two sessions, and
`slow` does timed work in its own process. `TRAINED` counts the trainings run here.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from common.ranges import AT_LEAST_ONE, NON_NEGATIVE
from executors import Execution, Job
from scenarios import Events, Result, Scenario
from scenarios import protocols as registry
from scenarios.fields import protocol_list, setting
from scenarios.protocols import Protocol, Step, Training

TRAINED: list[str] = []
SLEEP_S = 0.02


@dataclass(frozen=True)
class TallyConfig:
    sessions: int = setting(2, "sessions of numbers", "data", AT_LEAST_ONE)
    slow_units: int = setting(5, "units of work `slow` does (0: off)", "protocol",
                              NON_NEGATIVE)
    protocols: tuple[str, ...] = protocol_list(("total", "mean", "slow"), "what runs",
                                               "tally")


@dataclass(frozen=True)
class Numbers:
    values: tuple[float, ...]
    sessions: int


def read(config: TallyConfig, executor: Any, events: Events) -> Numbers:
    return Numbers(tuple(float(k) for k in range(1, 5)), config.sessions)


def fit_sum(values: tuple[float, ...]) -> float:
    TRAINED.append("sum")
    return sum(values)


class Total(Protocol):
    name, help, tables = "total", "the numbers' sum, trained as a job", ("total",)

    def trains(self, config: TallyConfig, data: Numbers) -> list[Training]:
        return [Training("sum", Job(fit_sum, (data.values,), "sum"))]

    def report(self, config: TallyConfig, data: Numbers, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        result.tables["total"] = [{"sum": trained["sum"]}]
        result.metrics["total"] = trained["sum"]

    def steps(self, config: TallyConfig, data: Numbers) -> list[Step]:
        return [Step("the sum", 1, lambda: time.sleep(SLEEP_S), "sum", jobs=1)]


class Mean(Total):
    name, help, tables = "mean", "the same trained sum, divided", ("mean",)

    def report(self, config: TallyConfig, data: Numbers, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        result.metrics["mean"] = trained["sum"] / len(data.values)


class BySession(Protocol):
    name, help = "by-session", "needs two sessions"

    def missing(self, config: TallyConfig, data: Numbers) -> str:
        return "" if data.sessions >= 2 else f"{data.sessions} session; it needs two"

    def report(self, config: TallyConfig, data: Numbers, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        result.metrics["sessions"] = float(data.sessions)


class Slow(Protocol):
    name, help = "slow", "sleeps slow_units times in the run's own process"

    def off(self, config: TallyConfig) -> str:
        return "slow_units = 0" if config.slow_units == 0 else ""

    def report(self, config: TallyConfig, data: Numbers, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        for _ in range(config.slow_units):
            time.sleep(SLEEP_S)
        result.metrics["slow"] = float(config.slow_units)

    def steps(self, config: TallyConfig, data: Numbers) -> list[Step]:
        return [Step("sleeping", config.slow_units, lambda: time.sleep(SLEEP_S), "sleep")]


TOTAL, MEAN, BY_SESSION, SLOW = Total(), Mean(), BySession(), Slow()
for _name in ("total", "mean", "by-session", "slow"):
    registry.register("tally", _name, f"protocol_scenario:{_name.replace('-', '_').upper()}")


def run(config: TallyConfig, events: Events, execution: Execution) -> Result:
    result = Result("tally", config)
    with execution.make() as executor:
        data = read(config, executor, events)
        registry.run_protocols("tally", config, data, executor, events, result)
    return result


SCENARIO = Scenario(
    name="tally", title="Tally", paper="none (test fixture)", summary="sums numbers",
    config_class=TallyConfig, run=run, read=read,
    presets={"quick": {"protocols": ["total"]}, "standard": {}},
    preset_help={"quick": "the sum alone"}, preset_seconds={"quick": 1.0, "standard": 75.0},
)
