"""A tiny scenario that reports every kind of event, for the console's tests.

It stands in for the real scenarios (which train for seconds to minutes) so the TUI tests
exercise every view — n-way, confusion, accuracy/time, win/draw/lose, live Q-table,
frames, plots — in well under a second. Its `protocols` field lists the protocols of
`demo_protocols` (its run ignores them); `TIMED` is the same scenario with a `read`, so
the Configure screen estimates its wall time (`timed_registry()`).
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import demo_protocols  # noqa: F401  (registers the demo's protocols)
import numpy as np

from common.errors import UserError
from common.ranges import AT_LEAST_ONE, FRACTION, NON_NEGATIVE, POSITIVE
from common.registry import Registry
from executors import Execution
from scenarios import Events, Figure, Result, Scenario
from scenarios.components import Component
from scenarios.fields import component, protocol_list, setting

ACTIONS = ("rock", "paper", "scissors")


@dataclass(frozen=True)
class DemoConfig:
    """One field per kind the Configure form shows, in every section."""

    dataset: str = setting("toy", "where the toy episodes come from", "data",
                           choices=("toy", "noisy"))
    recognizer: Component = component("nearest-mean", "classifies the episodes (the demo "
                                      "never trains it)", needs=("fit", "predict"))
    protocols: tuple[str, ...] = protocol_list(("warm-up", "episodes"), "what the demo "
                                               "would evaluate (its run does none)", "demo")
    episodes: int = setting(6, "episodes played", "protocol", AT_LEAST_ONE)
    gamma: float = setting(0.1, "discount of the toy Q update", "protocol", FRACTION)
    learning_rate: float = setting(0.5, "step of the toy Q update", "protocol", POSITIVE)
    step_delay: float = setting(0.0, "seconds slept after each episode", "protocol",
                                NON_NEGATIVE)
    engine: str = setting("mujoco", "physics backend", "robot", registry="engine")
    render: bool = setting(True, "send a frame every episode", "output")
    label: str = setting("demo", "names the run ('crash' raises mid-run)", "output")
    note: str | None = setting(None, "free text kept with the run (blank: none)", "output")

    def __post_init__(self) -> None:
        if self.render and self.episodes > 500:
            raise UserError(f"field 'episodes': at most 500 with render on (a frame each), "
                            f"got {self.episodes}")


def _frame(t: int) -> np.ndarray:
    rgb = np.zeros((48, 64, 3), dtype=np.uint8)
    rgb[..., 0] = np.linspace(0, 255, 64, dtype=np.uint8)[None, :]
    rgb[..., 2] = 255 - rgb[..., 0]
    rgb[10 + t % 20:20 + t % 20, 20:40] = (255, 255, 255)
    return rgb


def run(config: DemoConfig, events: Events,
        execution: Execution | None = None) -> Result:
    rng = np.random.default_rng(0)
    q = np.zeros((3, 3))
    curve_x, curve_y = [], []
    for episode in range(config.episodes):
        events.check_cancelled()
        q += rng.random((3, 3)) * config.gamma
        events.table("q_table", [{"state": s, **{a: float(q[i, j]) for j, a in
                                                 enumerate(ACTIONS)}}
                                 for i, s in enumerate(ACTIONS)])
        curve_x.append(episode)
        curve_y.append(float(q.max()))
        events.figure("q_values", Figure.lines("Q-value evolution", {"max Q": (curve_x,
                                                                                curve_y)},
                                               "episode", "Q"))
        if config.render:
            events.frame("front", _frame(episode))
        events.progress(episode + 1, config.episodes, f"episode {episode + 1}")
        events.log(f"episode {episode + 1}: max Q {q.max():.3f}")
        if config.label == "crash":
            raise RuntimeError("demo crash (as a bug in a scenario would)")
        if config.step_delay:
            time.sleep(config.step_delay)
    tables = {
        "n_way": [{"split": s, "n_way": n, "accuracy": float(a)}
                  for s in ("test", "train") for n in (4, 8)
                  for a in rng.uniform(0.5, 0.9, 3)],
        "confusion": [{"true": t, **{p: int(t == p) * 5 + 1 for p in ACTIONS}}
                      for t in ACTIONS],
        "classifiers": [{"method": "k-NN", "accuracy": 1.0, "train_s": 1.44, "test_s": 0.05},
                        {"method": "DCNN", "accuracy": 0.9222, "train_s": 121.5,
                         "test_s": 0.47}],
        "outcomes": [{"epoch": e, "method": m, "ratio": r, "win": 0.4, "draw": 0.3,
                      "lose": 0.3} for e in (1000, 2000) for m in ("QL", "Sarsa")
                     for r in ("3:2:1", "3:0:0")],
        "q_table": [{"state": s, **{a: float(q[i, j]) for j, a in enumerate(ACTIONS)}}
                    for i, s in enumerate(ACTIONS)],
    }
    return Result(scenario="demo", config=config, metrics={"accuracy": 0.75}, tables=tables,
                  frames={"front": _frame(0)} if config.render else {})


SCENARIO = Scenario(
    name="demo", title="Demo scenario for the console tests", paper="none (test fixture)",
    summary="reports a live Q-table, a frame, a plot and one table of every kind",
    config_class=DemoConfig, run=run,
    presets={"quick": {"episodes": 4, "protocols": ["warm-up"]},
             "paper": {"episodes": 50, "recognizer": "triplet-cnn",
                       "recognizer.max_epochs": 5,
                       "protocols": ["warm-up", "episodes", "league"]}},
    preset_seconds={"quick": 2.4, "paper": 260.0},
    key_metric="accuracy",
    aliases={"discount": "gamma"},  # an earlier version's name, as real scenarios keep theirs
)


def read(config: DemoConfig, executor, events: Events) -> dict:
    """The data the protocols would work on: the noisy set has two sessions."""
    return {"sessions": 2 if config.dataset == "noisy" else 1}


TIMED = dataclasses.replace(SCENARIO, read=read)


def timed_registry() -> Registry[Scenario]:
    """The demo with a `read`: its Configure screen shows an estimate."""
    reg: Registry[Scenario] = Registry("scenario")
    reg.register("demo", "demo_scenario:TIMED")
    return reg


def registry() -> Registry[Scenario]:
    """A registry holding only the demo (and one scenario that fails to import)."""
    reg: Registry[Scenario] = Registry("scenario")
    reg.register("demo", "demo_scenario:SCENARIO")
    reg.register("broken", "no_such_module_for_tests:SCENARIO")
    return reg
