"""A Play session (the TUI's Play screen): one person against the robot, round by round.

Built from an `RPSMatchConfig` — the scenario's `standard` preset (the former `quick`)
unless told otherwise —
so the specs that run the scenario drive the game, with no trainer of its own:

* the robot's player is the robot rounds' (`player.RobotPlayer`): in fair play
  (`robot_play = "fair"`, the default) the config's `agent` commits to its gesture before
  the person shows theirs — the screen learns it only with the person's — and shows which
  predictor it follows and how sure it is; with `robot_play = "answer"` the paper's
  `responder`, trained as the robot rounds' is (`robot_ratio`, the longest of
  `rl_epochs`), answers the gesture it has seen. Either keeps learning from the person;
* a round read from a Leap and a Myo goes through the config's `fusion` of `vision` and
  `emg`, trained on the config's training subjects as Table 1 trains it, once per
  session (about ten seconds for the standard preset) and kept while those specs stay.

Each game's `Result` (scenario `rps-play`) carries the config that ran, so its run
directory's config.toml and results.json say exactly which agent and models played.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from scenarios.components import fitting_names
from scenarios.config import component_defaults, config_to_dict, flatten, merge
from scenarios.fields import field_choices
from scenarios.result import Result
from scenarios.rps_match.agent_base import Belief
from scenarios.rps_match.config import RPSMatchConfig, fusion_model, kalman
from scenarios.rps_match.player import RobotPlayer
from scenarios.rps_match.rl import GESTURES, OUTCOMES, outcome
from scenarios.rps_match.scenario import SCENARIO

DEFAULT_PRESET = "standard"
RECOGNITION_FIELDS = ("seed", "recordings", "train_subjects", "test_subjects", "seconds",
                      "kalman_q", "kalman_r", "vision", "emg", "fusion")
"""The fields the sensor round's recogniser depends on (the agent's do not retrain it)."""


def play_config(preset: str = DEFAULT_PRESET) -> RPSMatchConfig:
    return SCENARIO.make_config(preset)


def changed(config: RPSMatchConfig, **values: Any) -> RPSMatchConfig:
    """`config` with some fields set (validated); naming another agent drops the old
    one's parameters, as a new layer of config does."""
    base = flatten(config_to_dict(config))
    return SCENARIO.build(merge(base, values, component_defaults(RPSMatchConfig)))


def _usable(kind: str) -> tuple[str, ...]:
    """The registered names of `kind` that have the methods its config field needs."""
    needs = next(f.metadata["needs"] for f in fields(RPSMatchConfig)
                 if f.metadata.get("component") == kind)
    return tuple(fitting_names(kind, needs))


def choices(config: RPSMatchConfig) -> dict[str, tuple[str, ...]]:
    """What the Play screen offers: how the robot plays, its agents and responders,
    reward ratios (for a responder) and engines."""
    ratios = tuple(dict.fromkeys((config.robot_ratio, *config.rl_ratios)))
    return {"play": tuple(field_choices(RPSMatchConfig, "robot_play") or ()),
            "agent": _usable("agent"), "responder": _usable("responder"), "ratio": ratios,
            "engine": tuple(field_choices(RPSMatchConfig, "engine") or ())}


@dataclass
class Round:
    human: str
    robot: str
    outcome: str  # from the robot's side, as the paper counts
    follows: str = ""  # what the fair-play agent went by ("" when answering)


@dataclass
class Game:
    """One game: the robot's player (`RobotPlayer`) against the person, round by round.
    In fair play the robot's gesture for the coming round is committed before the
    person's is known (`belief()` tells how it chose, never which gesture)."""

    config: RPSMatchConfig
    rounds: list[Round] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.player = RobotPlayer(self.config)
        self.player.commit()

    @property
    def agent(self) -> Any:
        """The agent (fair play) or responder (answering) that plays."""
        return self.player.player

    def belief(self) -> Belief | None:
        """What the committed gesture of the coming round goes by (None when answering)."""
        return self.agent.belief() if self.player.fair else None

    def play(self, human: str) -> Round:
        """The person shows `human`; the robot's gesture (committed, or its answer) is
        scored, it learns from the round and (fair play) commits to the next."""
        follows = self.belief().describe() if self.player.fair else ""
        robot = self.player.reply(human)
        self.player.learn(robot, human, human)
        self.player.commit()
        played = Round(human, robot, OUTCOMES[outcome(GESTURES.index(human),
                                                      GESTURES.index(robot))], follows)
        self.rounds.append(played)
        return played

    def score(self) -> dict[str, int]:
        """Rounds the person won, drew and lost (the robot's lose is the person's win)."""
        counts = {o: sum(r.outcome == o for r in self.rounds) for o in OUTCOMES}
        return {"you": counts["lose"], "draw": counts["draw"], "robot": counts["win"]}

    def model_rows(self) -> tuple[str, list[dict]]:
        """The player's model for the screen: `q_table` (a responder's or the q-learning
        agent's Q-values), `predictors` (their scores) or `predictions` (a chain's
        next-move probabilities)."""
        return self.player.model_rows()

    def round_rows(self) -> list[dict]:
        return [{"round": i + 1, "you": r.human, "robot": r.robot, "robot_outcome": r.outcome,
                 **({"robot_follows": r.follows} if r.follows else {})}
                for i, r in enumerate(self.rounds)]

    def result(self, frames: dict[str, np.ndarray]) -> Result:
        """The game as a run: the robot's outcome rates, the rounds, its final model."""
        n = max(len(self.rounds), 1)
        counts = {o: sum(r.outcome == o for r in self.rounds) for o in OUTCOMES}
        name, rows = self.model_rows()
        return Result("rps-play", self.config,
                      metrics={f"robot.{k}": v / n for k, v in counts.items()},
                      tables={"rounds": self.round_rows(), name: rows},
                      frames=dict(frames))


class PlaySession:
    """The current game and config, and the sensor recogniser trained for that config."""

    def __init__(self, config: RPSMatchConfig | None = None) -> None:
        self.config = config or play_config()
        self.game = Game(self.config)
        self._recogniser: tuple[tuple, Any] | None = None

    def change(self, **values: Any) -> None:
        """Set config fields (`robot_play`, `agent`, `responder`, `robot_ratio`, `engine`,
        …) and start a new game."""
        self.config = changed(self.config, **values)
        self.new_game()

    def new_game(self) -> None:
        self.game = Game(self.config)

    def recogniser(self) -> Any:
        """The fitted ensemble for this config (trained on first use, then kept)."""
        key = tuple(getattr(self.config, name) for name in RECOGNITION_FIELDS)
        if self._recogniser is None or self._recogniser[0] != key:
            self._recogniser = (key, train_recogniser(self.config))
        return self._recogniser[1]

    def sensor_gesture(self, leap_source: str, myo_source: str) -> str:
        """The person's gesture read from a Leap and a Myo (files or `live:` addresses),
        each live stream read for the config's `source_seconds`."""
        from scenarios.rps_match.sensor_round import recognise_from_sensors

        gesture, _ = recognise_from_sensors(leap_source, myo_source,
                                            self.config.source_seconds, kalman(self.config),
                                            self.recogniser())
        return gesture


def train_recogniser(config: RPSMatchConfig) -> Any:
    """The config's ensemble fitted on its training subjects: the windows a full run draws
    for them, the `fusion` spec around `vision` and `emg`, at one thread as runs train."""
    import torch
    from threadpoolctl import threadpool_limits

    from scenarios.rps_match.recognition import subject_data

    torch.set_num_threads(1)
    with threadpool_limits(limits=1):
        data = subject_data(config, np.random.default_rng(config.seed), with_test=False)
        return fusion_model(config).fit(data.X, data.y)
