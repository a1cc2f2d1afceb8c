"""Fair play's tables, metrics and the running-win-rate figure (the protocol fairplay).

* `league` — the config's `agent` against each synthetic opponent and the modelling
  adversary (metrics `league.<opponent>.win`, `league.adversary.lose`);
* `fairplay_league` — with `fairplay_agents`: every one of them against the same league
  (metrics `fairplay.adversary.<agent>.lose`);
* `fairplay_humans` — with `humans`: per agent win, draw, lose, net (win − lose) mean and
  10th percentile over people, the fraction of people beaten (net > 0) and its loss to
  the modelling adversary (metrics `fairplay.humans.<agent>.win|net|net_p10|beaten`),
  the figure `fairplay_running_win`, and `fairplay.best_agent.<name>` = 1 for the agent
  with the best net among those the adversary cannot exploit (loses ≤ `EXPLOITABLE`;
  `best_agent`). Metrics are numbers, so the name is in the key.

The agents run as jobs (`fairplay.agent_job`, arguments `agent_args`) of the run's
batch: serially or in parallel, the numbers do not depend on which.
"""

from __future__ import annotations

from pathlib import Path

from scenarios.components import Component
from scenarios.events import Events, Figure
from scenarios.result import Result
from scenarios.rps_match.config import RPSMatchConfig, compared_agents
from scenarios.rps_match.fairplay import ADVERSARY
from scenarios.rps_match.humans import HumanGame, read_games, shared_file

EXPLOITABLE = 0.40
"""An agent that loses more than this to the modelling adversary is exploitable."""
HUMAN_COLUMNS = ("win", "draw", "lose", "net", "net_p10", "beaten")


def recorded_people(config: RPSMatchConfig) -> tuple[list[HumanGame] | None, str]:
    """The games `humans` names, read (and checked) before any other work, and a line
    saying what will be replayed (or why nothing is)."""
    if not config.humans:
        return None, ""
    if config.humans == "shared":
        path = shared_file(config.data_dir)
        if path is None:
            return None, ("no shared rps-human recordings in the data folder (data_dir or "
                          "HRI_DATA_DIR): the recorded-people table is skipped")
    else:
        path = Path(config.humans)
    games = read_games(path)
    return games, f"replaying {len(games)} recorded people from {path}"


def agent_args(config: RPSMatchConfig, games: list[HumanGame] | None
               ) -> list[tuple[Component, int, list[HumanGame] | None, int]]:
    """`fairplay.agent_job`'s arguments for every compared agent and, when it is not one
    of them, the config's (its `league` alone)."""
    compared = compared_agents(config)
    agents = compared + ([] if config.agent in compared else [config.agent])  # `league`
    return [(a, config.league_rounds, games if a in compared else None, config.seed)
            for a in agents]


def fair_play(config: RPSMatchConfig, games: list[HumanGame] | None,
              by_agent: dict[Component, dict], events: Events, result: Result) -> None:
    """The tables and metrics from every agent's job output (`by_agent`)."""
    compared = compared_agents(config)
    _league(by_agent[config.agent]["league"], events, result)
    if config.fairplay_agents:
        _compared_league(compared, by_agent, events, result)
    if games:
        _people(compared, by_agent, events, result)


def _league(rows: list[dict], events: Events, result: Result) -> None:
    result.tables["league"] = rows
    events.table("league", rows)
    for row in rows:
        result.metrics[f"league.{row['opponent']}.win"] = row["win"]
    result.metrics["league.adversary.lose"] = _adversary_lose(rows)


def _adversary_lose(rows: list[dict]) -> float:
    return next(r["lose"] for r in rows if r["opponent"] == ADVERSARY)


def _compared_league(compared: list[Component], by_agent: dict, events: Events,
                     result: Result) -> None:
    rows = [{"agent": agent.name, **{k: r[k] for k in ("opponent", "win", "draw", "lose")}}
            for agent in compared for r in by_agent[agent]["league"]]
    result.tables["fairplay_league"] = rows
    events.table("fairplay_league", rows)
    for agent in compared:
        result.metrics[f"fairplay.adversary.{agent.name}.lose"] = _adversary_lose(
            by_agent[agent]["league"])


def _people(compared: list[Component], by_agent: dict, events: Events,
            result: Result) -> None:
    rows, curves = [], {}
    for agent in compared:
        out = by_agent[agent]
        summary = out["humans"]
        rows.append({"agent": agent.name, "people": summary["people"],
                     "rounds": summary["rounds"],
                     **{k: round(summary[k], 4) for k in HUMAN_COLUMNS},
                     "adversary_lose": _adversary_lose(out["league"])})
        for k in ("win", "net", "net_p10", "beaten"):
            result.metrics[f"fairplay.humans.{agent.name}.{k}"] = summary[k]
        curves[agent.name] = (list(range(1, len(out["curve"]) + 1)), out["curve"])
    result.tables["fairplay_humans"] = rows
    events.table("fairplay_humans", rows)
    best = best_agent(rows)
    result.metrics[f"fairplay.best_agent.{best['agent']}"] = 1.0
    events.log(f"best against the recorded people: {best['agent']} (net "
               f"{best['net']:+.3f}, beats {best['beaten']:.1%} of them; loses "
               f"{best['adversary_lose']:.3f} to the modelling adversary)")
    figure = Figure.lines("running win rate against recorded people (mean over people)",
                          curves, "round", "win rate so far")
    result.figures["fairplay_running_win"] = figure
    events.figure("fairplay_running_win", figure)


def best_agent(rows: list[dict]) -> dict:
    """The row with the best mean net among agents the modelling adversary does not
    exploit (all rows if every one is exploitable). Nets within a hundredth are a tie,
    broken by the 10th percentile of the net: how the agent does with harder people."""
    safe = [r for r in rows if r["adversary_lose"] <= EXPLOITABLE] or rows
    return max(safe, key=lambda r: (round(r["net"], 2), r["net_p10"]))
