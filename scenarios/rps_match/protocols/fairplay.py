"""fairplay: agents that commit before they see the person's gesture (beyond the paper).

In real rock-paper-scissors both players commit at once, so a player has only the
history. The config's `agent` (and every one of `fairplay_agents`) plays, as one job of
the run's batch each (`fairplay.agent_job`), `league_rounds` rounds against each
synthetic opponent of the league (`performers.rps_opponents`) and the modelling
adversary, a fresh agent for each; with `humans`, it also replays every recorded
person's game (`humans.ReplayOpponent`). Each match is seeded by `seed` and the
opponent alone, so the order the jobs run in changes nothing.

Reports tables `league` (the config's agent: win / draw / lose per opponent),
`fairplay_league` (with `fairplay_agents`: each of them against the same league) and
`fairplay_humans` (with `humans`: per agent win, draw, lose, net and its 10th
percentile over people, the share of people beaten, the loss to the adversary), the
figure `fairplay_running_win` and the metrics `league.<opponent>.win`,
`league.adversary.lose`, `fairplay.adversary.<agent>.lose`,
`fairplay.humans.<agent>.win|net|net_p10|beaten` and `fairplay.best_agent.<agent>`
(`fairplay_stage`). Draws nothing from the run's generator.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from executors import Job
from scenarios.events import Events
from scenarios.protocols import Step, Training
from scenarios.result import Result
from scenarios.rps_match.config import RPSMatchConfig
from scenarios.rps_match.fairplay import LEAGUE, against_people, agent_job, league
from scenarios.rps_match.fairplay_stage import agent_args, fair_play
from scenarios.rps_match.run_data import RPSData
from scenarios.rps_match.shared import RPSProtocol, spread

SAMPLE_ROUNDS = 100
"""Rounds against each league opponent that `--plan` times for one agent."""
SAMPLE_PEOPLE = 10
"""Recorded people `--plan` times one agent against."""
ROUND_S = 1e-4
"""Rough seconds of one round here: orders the batch, heaviest first."""


class FairPlay(RPSProtocol):
    name = "fairplay"
    help = ("fair play: the agent (and fairplay_agents) against the synthetic league, the "
            "modelling adversary and recorded people (humans)")
    tables = ("league", "fairplay_league", "fairplay_humans")
    reads = frozenset({"people"})

    @staticmethod
    def _keyed(config: RPSMatchConfig, data: RPSData) -> list[tuple[str, tuple]]:
        return [(f"fairplay.{k}.{args[0].name}", args)
                for k, args in enumerate(agent_args(config, data.games))]

    def trains(self, config: RPSMatchConfig, data: RPSData) -> list[Training]:
        people = sum(len(g.moves) for g in data.games or ())
        return [Training(key, Job(agent_job, args, args[0].name),
                         weight=ROUND_S * (len(LEAGUE) * config.league_rounds
                                           + (people if args[2] else 0)))
                for key, args in self._keyed(config, data)]

    def report(self, config: RPSMatchConfig, data: RPSData, trained: Mapping[str, Any],
               result: Result, events: Events) -> None:
        by_agent = {args[0]: trained[key] for key, args in self._keyed(config, data)}
        fair_play(config, data.games, by_agent, events, result)

    def steps(self, config: RPSMatchConfig, data: RPSData) -> list[Step]:
        """Per agent (one job): its league, timed as `SAMPLE_ROUNDS` rounds against every
        league opponent, and the recorded people, timed on `SAMPLE_PEOPLE` of them (a
        replayed round costs less than a league one). Two rows of one job each: a plan
        on a pool may lay them on two workers."""
        out = []
        for _, (agent, rounds, games, seed) in self._keyed(config, data):
            def make(s: int, agent: Any = agent) -> Any:
                return agent.build(seed=s)

            out.append(Step(f"{agent.name}: league", rounds / SAMPLE_ROUNDS,
                            lambda make=make, seed=seed: league(make, SAMPLE_ROUNDS, seed),
                            f"{SAMPLE_ROUNDS} rounds × {len(LEAGUE)} opponents", jobs=1))
            if games:
                some = [games[i] for i in spread(len(games), SAMPLE_PEOPLE)]
                out.append(Step(f"{agent.name}: recorded people", len(games) / len(some),
                                lambda make=make, seed=seed, some=some: against_people(
                                    make, some, seed), f"{len(some)} people", jobs=1))
        return out


PROTOCOL = FairPlay()
