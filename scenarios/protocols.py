"""Evaluation protocols: the registered parts a scenario's run is made of.

A protocol is what a paper's method section calls one experiment: Table 1's
leave-one-class-out rounds, the cross-session rounds, the fair-play league. Each is one
module with one small object (`Protocol`) registered here under its scenario, so a config
names the ones it runs (`protocols = ["strict-unseen", "episodes"]`) and a new protocol —
built in, or from a plugin (`--plugin my_pkg.protocol`, or the `hri.protocols` entry
point group with `SCENARIO/NAME = "module:attr"`) — is a new module, not an edit of a
scenario's `run`.

A scenario's `run` is then one direction: read the data, ask each selected protocol what
it `trains` (keyed jobs: every protocol's trainings go to the executor as one batch, and
two protocols that ask for the same key share one training), run them, and let each
protocol `report` its tables, metrics and figures from its trainings' results
(`run_protocols`). `missing(config, data)` says what the data lacks for a protocol (two
sessions, two people): a protocol the user asked for on data it cannot use is refused
with one line naming it, before anything trains. `off(config)` says why the config's own
budget turns it off (an older config's `strict_folds = 0`): logged, then skipped.
`steps(config, data)` tells `hri run --plan` what the protocol will do and how to time a
little of it (`scenarios.plan`).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from common.errors import UserError, choices_message
from common.registry import Registry
from executors import Executor, Job, map_jobs
from scenarios.events import Events
from scenarios.result import Result

REGISTRY: Registry[Any] = Registry("protocol", entry_point_group="hri.protocols")
"""`SCENARIO/NAME` → `"module:attr"` of a `Protocol` object."""


def register(scenario: str, name: str, target: str) -> None:
    """Register `target` (`"module:attr"`) as protocol `name` of `scenario`."""
    REGISTRY.register(f"{scenario}/{name}", target)


def names(scenario: str) -> list[str]:
    """`scenario`'s protocol names, without importing any (plugins included)."""
    prefix = f"{scenario}/"
    return [n[len(prefix):] for n in REGISTRY.names() if n.startswith(prefix)]


def get(scenario: str, name: str) -> Protocol:
    """The protocol object; an unknown name is one line with `scenario`'s choices."""
    if f"{scenario}/{name}" not in REGISTRY:
        raise UserError(choices_message(f"{scenario} protocol", name, names(scenario)))
    return REGISTRY.load(f"{scenario}/{name}")


@dataclass(frozen=True)
class Training:
    """One training a protocol needs, as a job for the executor.

    `key` names what is trained: two protocols asking for the same key (the episodes and
    strict-unseen both use the network trained on the pseudo-signs) get one training.
    `weight` orders the batch, heaviest first, so the longest training does not start
    last on a pool; it changes no number (each job is seeded by the config alone).
    """

    key: str
    job: Job
    weight: float = 1.0


@dataclass(frozen=True)
class Step:
    """A piece of a protocol's work as `hri run --plan` shows and times it.

    `sample()` does one `unit` of the real work on the real data (one epoch of a fold's
    training, a hundred scoring rounds) and `count` says how many of those the run does;
    the plan times one sample and multiplies. `jobs` > 0 marks work that runs as that
    many executor jobs of this size each (spread over the workers); 0 is work in the run's
    own process. `epochs` is said, not timed: what a training's budget is.
    """

    label: str
    count: float
    sample: Callable[[], Any] | None = None
    unit: str = ""
    jobs: int = 0
    epochs: int = 0


class Protocol(ABC):
    """The interface of one protocol; subclasses override what they use (`report` always).

    Attributes: `name` (as registered), `help` (one line for `--help`, `hri list` and the
    TUI's checklist), `tables` (the tables it reports, for the docs and `--plan`).
    """

    name: str = ""
    help: str = ""
    tables: tuple[str, ...] = ()

    def off(self, config: Any) -> str:
        """Why the config's budget turns this protocol off ("": it runs)."""
        return ""

    def missing(self, config: Any, data: Any) -> str:
        """What `data` lacks for this protocol ("": nothing)."""
        return ""

    def trains(self, config: Any, data: Any) -> list[Training]:
        """The trainings this protocol needs, as jobs (none by default)."""
        return []

    @abstractmethod
    def report(self, config: Any, data: Any, trained: Mapping[str, Any], result: Result,
               events: Events) -> None:
        """Score and report: tables, metrics, figures and frames into `result` (and as
        events when they exist). `trained` maps each of this protocol's training keys to
        what its job returned."""

    def steps(self, config: Any, data: Any) -> list[Step]:
        """What `--plan` shows for this protocol (nothing by default)."""
        return []


def selected(scenario: str, config: Any, events: Events | None = None) -> list[Protocol]:
    """The config's protocols in the config's order, less those its budget turns off
    (each logged with why)."""
    out = []
    for name in config.protocols:
        protocol = get(scenario, name)
        why = protocol.off(config)
        if why:
            if events is not None:
                events.log(f"protocol {name} is off: {why}")
            continue
        out.append(protocol)
    return out


def check_data(protocols: Sequence[Protocol], config: Any, data: Any) -> None:
    """Refuse, in one line, the first protocol whose data is not there — before any work."""
    for protocol in protocols:
        why = protocol.missing(config, data)
        if why:
            raise UserError(f"protocol {protocol.name!r} cannot run on this data: {why} "
                            f"(drop it from protocols)")


def batch(protocols: Sequence[Protocol], config: Any, data: Any
          ) -> tuple[list[Training], dict[str, list[str]]]:
    """Every selected protocol's trainings, one per key, heaviest first, and which keys
    each protocol asked for."""
    unique: dict[str, Training] = {}
    asked: dict[str, list[str]] = {}
    for protocol in protocols:
        trainings = protocol.trains(config, data)
        asked[protocol.name] = [t.key for t in trainings]
        for training in trainings:
            unique.setdefault(training.key, training)
    ordered = sorted(unique.values(), key=lambda t: -t.weight)  # stable: ties keep order
    return ordered, asked


def run_protocols(scenario: str, config: Any, data: Any, executor: Executor, events: Events,
                  result: Result, protocols: Sequence[Protocol] | None = None) -> None:
    """The selected protocols on `data`: their trainings as one batch on `executor`, then
    each one's report, in the config's order. Progress counts a training and a report as
    one step each."""
    protocols = selected(scenario, config, events) if protocols is None else protocols
    check_data(protocols, config, data)
    trainings, asked = batch(protocols, config, data)
    total = len(trainings) + len(protocols)
    values = map_jobs(executor, _call, [(t.job,) for t in trainings], events,
                      labels=[t.job.label or t.key for t in trainings],
                      progress_total=total) if trainings else []
    outputs = {t.key: v for t, v in zip(trainings, values, strict=True)}
    for k, protocol in enumerate(protocols):
        events.check_cancelled()
        events.progress(len(trainings) + k, total, protocol.name)
        protocol.report(config, data, {key: outputs[key] for key in asked[protocol.name]},
                        result, events)
    events.progress(total, total, "done")


def _call(job: Job) -> Any:
    """A training job's function on its arguments (what each executor job runs)."""
    return job.fn(*job.args)


def describe(scenario: str) -> list[tuple[str, str]]:
    """`(name, help)` of each of `scenario`'s protocols that imports."""
    out = []
    for name in names(scenario):
        try:
            out.append((name, get(scenario, name).help))
        except Exception as exc:  # a plugin that fails to import: said, not hidden
            out.append((name, f"(does not import: {type(exc).__name__}: {exc})"))
    return out


# The built-in protocols, by scenario (names listed without importing them).
_BUILT_IN = {
    "teach-a-sign": ("loco", "strict", "performer", "strict-unseen", "cross-session",
                     "episodes", "bound"),
    "rps-match": ("recognition", "interference", "occlusion", "rl", "fairplay", "roshambo",
                  "leap-eval", "robot"),
    "isl-act": ("held-out-performer", "held-out-illumination", "flow-comparison",
                "bin-comparison", "robot"),
}
for _scenario, _names in _BUILT_IN.items():
    for _name in _names:
        register(_scenario, _name, f"scenarios.{_scenario.replace('-', '_')}.protocols."
                                   f"{_name.replace('-', '_')}:PROTOCOL")
