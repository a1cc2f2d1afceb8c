"""The demo scenario's protocols, registered under `demo` (`scenarios.protocols`).

Small `Protocol` subclasses standing in for the real ones, so the Configure form's
checklist and its wall-time estimate are tested without a real scenario: each step's
`sample()` returns at once, so `make_plan` times them in no time; `two-sessions` says
what one-session data lacks, as cross-session does.
"""

from __future__ import annotations

from typing import Any

from executors import Job
from scenarios import protocols
from scenarios.protocols import Protocol, Step, Training

HELP = {
    "warm-up": "a few toy episodes before the league (the demo's first table)",
    "episodes": "the episodes played one by one, the Q-table updated live",
    "league": "every agent against every other, two trainings on the pool",
    "two-sessions": "trains on one session and tests on the other, as the paper's "
                    "cross-session rounds do (needs two sessions: the noisy data set)",
}


def _train(seed: int) -> int:
    return seed


class DemoProtocol(Protocol):
    """Reports nothing; trains `trainings` jobs; one instant step per episode."""

    def __init__(self, name: str, trainings: int = 0) -> None:
        self.name, self.help, self.trainings = name, HELP[name], trainings

    def trains(self, config: Any, data: Any) -> list[Training]:
        return [Training(f"{self.name}-{k}", Job(_train, (k,), f"{self.name} {k}"))
                for k in range(self.trainings)]

    def steps(self, config: Any, data: Any) -> list[Step]:
        return [Step(f"{self.name}: one episode", config.episodes, lambda: None, "episode",
                     jobs=self.trainings)]

    def report(self, config, data, trained, result, events) -> None:
        events.log(f"{self.name}: nothing to report")


class TwoSessions(DemoProtocol):
    def missing(self, config: Any, data: Any) -> str:
        sessions = data["sessions"]
        return "" if sessions >= 2 else f"it needs two sessions, the data has {sessions}"


WARM_UP = DemoProtocol("warm-up")
EPISODES = DemoProtocol("episodes")
LEAGUE = DemoProtocol("league", trainings=2)
TWO_SESSIONS = TwoSessions("two-sessions")

for _name, _attr in (("warm-up", "WARM_UP"), ("episodes", "EPISODES"),
                     ("league", "LEAGUE"), ("two-sessions", "TWO_SESSIONS")):
    protocols.register("demo", _name, f"demo_protocols:{_attr}")
