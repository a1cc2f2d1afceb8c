"""robot: the uHand plays rock-paper-scissors against the test subjects (frames).

Each of `robot_rounds` rounds: in fair play (`robot_play = "fair"`) the config's `agent`
commits to its gesture first; a test subject's window, drawn at random, is read by the
ensemble trained for Table 1 (shared key `ensemble`); the robot's gesture — the
committed one, or with `robot_play = "answer"` the `responder`'s answer to the
recognised gesture, as in the paper — is commanded to the uHand on the `engine`, which
is rendered (`player.RobotPlayer`, `robot_rounds`). With `leap_source` and `myo_source`
one more round is read from the person's own sensors (files or live streams).

Reports table `robot_rounds` (human, recognised, robot, outcome, reaction time) with one
frame a round, and with a sensor round the table `sensor_round` and its frame. Off with
`robot_rounds = 0` and no `leap_source`. Draws each round's test window from the run's
generator.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from scenarios.events import Events
from scenarios.protocols import Step
from scenarios.result import Result
from scenarios.rps_match.config import RPSMatchConfig
from scenarios.rps_match.player import RobotPlayer
from scenarios.rps_match.robot_rounds import robot_rounds, sensor_round
from scenarios.rps_match.run_data import RPSData
from scenarios.rps_match.shared import ENSEMBLE, RPSProtocol

SAMPLE_ROUNDS = 2
"""Rounds `--plan` plays on a uHand it opens (the first frame pays the renderer's start)."""


class Robot(RPSProtocol):
    name = "robot"
    help = ("the uHand plays test subjects (frames), and a round from your own Leap + Myo "
            "with leap_source / myo_source")
    tables = ("robot_rounds", "sensor_round")
    reads = frozenset({"subjects"})
    uses = (ENSEMBLE,)

    def off(self, config: RPSMatchConfig) -> str:
        if config.robot_rounds or config.leap_source:
            return ""
        return "robot_rounds = 0 and no leap_source"

    def report(self, config: RPSMatchConfig, data: RPSData, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        ensemble, player = trained[ENSEMBLE].model, RobotPlayer(config)
        if config.robot_rounds:
            robot_rounds(config, events, data.rng, result, ensemble, data.test, player)
        if config.leap_source:
            sensor_round(config, events, result, ensemble, player)

    def steps(self, config: RPSMatchConfig, data: RPSData) -> list[Step]:
        def rounds() -> None:
            from scenarios.rps_match.robot import RobotHand

            RobotPlayer(config)
            with RobotHand(config.engine, size=config.frame_size) as hand:
                for gesture in ("rock", "paper")[:SAMPLE_ROUNDS]:
                    hand.show(gesture)

        out = [*super().steps(config, data)]
        if config.robot_rounds:
            out.append(Step(f"open the uHand, play {SAMPLE_ROUNDS} of the rounds", 1, rounds,
                            "hand"))
        if config.leap_source:
            out.append(Step("a round from your sensors", 1, None, "round"))
        return out


PROTOCOL = Robot()
