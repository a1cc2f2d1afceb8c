"""Configure and protocols: the `protocols` field as a checklist with each protocol's help,
each preset's protocols and measured time, and the estimate under the Run button.

The demo's protocols (`demo_protocols`) are registered under the scenario name `demo`;
their steps sample at once, so a real estimate (`make_plan` in the TUI's child process)
takes only the child's start-up.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from pathlib import Path

import demo_protocols
import demo_scenario
import pytest
from conftest import open_demo, wait_until
from textual.widgets import Select, Static

from console.tui import child
from console.tui.app import HriApp
from console.tui.screens.configure import DEFAULTS, ConfigureScreen, preset_text
from console.tui.widgets.config_form import ConfigForm
from console.tui.widgets.estimate_line import ESTIMATING, EstimateLine, about, estimate_text
from console.tui.widgets.path_prompt import PathPrompt
from console.tui.widgets.protocol_list import ProtocolChecklist
from scenarios import Events

ORDER = ["warm-up", "episodes", "league", "two-sessions"]  # the default's, then the rest


def checklist(screen) -> ProtocolChecklist:
    return screen.query_one("#field-protocols", ProtocolChecklist)


def shown(widget) -> str:
    return str(widget.render())


async def toggle(pilot, screen, *names: str) -> None:
    """Check or uncheck `names` by keys, as a user does: arrows, then space."""
    box = checklist(screen)
    box.focus()
    await pilot.pause()
    for name in names:
        box.highlighted = box.names.index(name)
        await pilot.press("space")
    await pilot.pause()


async def test_protocols_are_a_checklist_with_each_ones_help_legible_at_100_columns(app):
    async with app.run_test(size=(100, 40)) as pilot:
        screen = await open_demo(app, pilot)
        box = checklist(screen)
        assert box.names == ORDER
        assert box.value == ("warm-up",)  # the quick preset's
        lines = [box.render_line(y).text.rstrip() for y in range(len(ORDER))]
        for name, line in zip(ORDER[:3], lines, strict=False):
            assert name in line and demo_protocols.HELP[name] in line  # whole, not cut
        assert lines[0].lstrip().startswith("▐X▌ warm-up")
        assert lines[1].lstrip().startswith("▐ ▌ episodes")  # unchecked reads unchecked
        assert shown(screen.query_one("#count-protocols")).startswith("1 of 4 checked")
        long_help = demo_protocols.HELP["two-sessions"]
        assert lines[3].endswith("…") and long_help not in lines[3]  # too long: cut here,
        about = screen.query_one("#about-protocols", Static)            # but whole below
        assert not about.display  # (only while the list has focus)
        box.focus()
        await pilot.pause()
        assert about.display and shown(about).startswith("warm-up: a few toy episodes")
        box.highlighted = 3
        await pilot.pause()
        assert shown(about) == f"two-sessions: {long_help}"
        assert about.region.width <= 100 and about.region.height == 2  # wrapped, legible


async def test_checked_protocols_round_trip_in_the_scenarios_order(app, tmp_path: Path):
    target = tmp_path / "demo.toml"
    async with app.run_test(size=(100, 40)) as pilot:
        screen = await open_demo(app, pilot)
        form = screen.query_one(ConfigForm)
        await toggle(pilot, screen, "league", "episodes")  # checked out of order
        assert form.config().protocols == ("warm-up", "episodes", "league")
        assert shown(screen.query_one("#count-protocols")).startswith("3 of 4 checked")
        saved = form.config()
        screen._save(str(target))
        assert 'protocols = ["warm-up", "episodes", "league"]' in target.read_text()
        await form.fill(screen.scenario.make_config())
        assert checklist(screen).value == ("warm-up", "episodes")  # the config default
        await screen._load(str(target))
        await pilot.pause()
        assert form.config() == saved and checklist(screen).value == saved.protocols


async def test_unchecking_every_protocol_is_refused_with_one_line(app, runs_dir):
    says = "field 'protocols': name at least one protocol ("
    async with app.run_test(size=(100, 40)) as pilot:
        screen = await open_demo(app, pilot)
        await toggle(pilot, screen, "warm-up")
        error = screen.query_one("#error-protocols", Static)
        assert shown(error).startswith(says) and error.has_class("shown")
        assert checklist(screen).has_class("-invalid")
        screen.query_one("#section-protocol").collapsed = True
        await pilot.press("ctrl+r")
        await pilot.pause()
        assert isinstance(app.screen, ConfigureScreen) and not runs_dir.exists()
        assert any(n.title == "not started" and n.message.startswith(says)
                   for n in app._notifications)
        assert not screen.query_one("#section-protocol").collapsed  # opened to show why
        await toggle(pilot, screen, "league")
        assert not error.has_class("shown")


async def test_a_preset_sets_the_checks_and_says_its_protocols_and_time(app):
    async with app.run_test(size=(100, 40)) as pilot:
        screen = await open_demo(app, pilot)
        info = screen.query_one("#preset-info", Static)
        assert shown(info) == "quick — 2 s on the reference machine: warm-up"
        prompts = {value: str(prompt) for prompt, value in
                   screen.query_one("#preset", Select)._options}
        assert prompts["paper"] == "paper · 4 min 20 s" and prompts[DEFAULTS] == DEFAULTS
        screen.query_one("#preset", Select).value = "paper"
        await pilot.pause()
        await pilot.pause()
        assert checklist(screen).value == ("warm-up", "episodes", "league")
        assert shown(info) == ("paper — 4 min 20 s on the reference machine: warm-up, "
                               "episodes, league")
        screen.query_one("#preset", Select).value = DEFAULTS
        await pilot.pause()
        await pilot.pause()
        assert checklist(screen).value == ("warm-up", "episodes")
        assert shown(info) == "defaults: warm-up, episodes"  # no measured time: none said
        assert not screen.query(EstimateLine)  # the demo has no `read`: nothing to plan


def test_preset_text_leaves_out_what_the_scenario_does_not_say():
    bare = demo_scenario.SCENARIO.__class__(
        name="bare", title="", paper="", summary="", config_class=_NoProtocols,
        run=demo_scenario.run, presets={"quick": {}})
    assert preset_text(bare, "quick") == ""
    assert preset_text(demo_scenario.SCENARIO, "quick") == \
        "quick — 2 s on the reference machine: warm-up"


def test_estimates_are_said_in_round_figures():
    assert [about(s) for s in (0.01, 40.4, 59.6, 299, 3600 + 299)] == \
        ["1 s", "40 s", "1 min", "5 min", "1 h 05 min"]


@dataclass(frozen=True)
class _NoProtocols:
    """A config with no fields (a scenario with nothing to plan)."""


# -- the estimate under the Run button ---------------------------------------------------
@pytest.fixture
def timed_app(runs_dir: Path) -> HriApp:
    return HriApp(registry=demo_scenario.timed_registry(), runs_dir=runs_dir)


async def test_the_estimate_is_planned_in_the_child_process_and_shown(timed_app):
    """A real estimate: `make_plan` in the TUI's child process, on instant steps (the
    child's start-up is all it costs)."""
    app = timed_app
    async with app.run_test(size=(100, 40)) as pilot:
        screen = await open_demo(app, pilot)
        line = screen.query_one(EstimateLine)
        await wait_until(pilot, lambda: shown(line).startswith("estimated"), 90)
        assert shown(line) == ("estimated wall time: about 1 s on this machine "
                               "(0 trainings on 1 worker)")
        await app.workers.wait_for_complete()


def test_the_child_plans_as_the_tui_runs_and_says_why_it_cannot():
    config = demo_scenario.TIMED.make_config("paper")  # the league: two trainings
    answer = child.plan(demo_scenario.TIMED, config, Events())
    assert answer["kind"] == "plan"
    assert (answer["plan"]["trainings"], answer["plan"]["workers"]) == (2, 1)
    assert estimate_text(answer["plan"]).endswith("(2 trainings on 1 worker)")
    refused = demo_scenario.TIMED.make_config(overrides={"protocols": "two-sessions"})
    assert child.plan(demo_scenario.TIMED, refused, Events()) == {
        "kind": "plan", "error": "protocol 'two-sessions' cannot run on this data: it needs "
                                 "two sessions, the data has 1 (drop it from protocols)"}


async def test_a_plan_the_data_refuses_is_said_in_its_one_line(timed_app, fake_jobs):
    app = timed_app
    async with app.run_test(size=(100, 40)) as pilot:
        _, line = await estimating(app, pilot, fake_jobs)
        fake_jobs[0].answer = {"error": "protocol 'two-sessions' cannot run on this data: "
                                        "it needs two sessions\n(more)"}
        fake_jobs[0].release.set()
        await wait_until(pilot, lambda: shown(line).startswith("no estimate"))
        assert shown(line) == ("no estimate: protocol 'two-sessions' cannot run on this "
                               "data: it needs two sessions")
        assert line.has_class("-error")


class FakeJob:
    """An estimate that ends when the test says (or when cancelled); no process."""

    made: list[FakeJob] = []

    def __init__(self, target: str, config, on_log) -> None:
        self.config, self.on_log = config, on_log
        self.cancelled = False
        self.answer: dict | None = None
        self.release = threading.Event()
        FakeJob.made.append(self)

    def cancel(self) -> None:
        self.cancelled = True
        self.release.set()

    def run(self) -> dict | None:
        self.on_log("timing warm-up: one episode")
        self.release.wait(30)
        if self.cancelled:
            return None
        return self.answer or {"estimate_seconds": 300.0, "trainings": len(self.config.protocols),
                "workers": 1}


async def estimating(app, pilot, jobs: list[FakeJob]) -> tuple[ConfigureScreen, EstimateLine]:
    """The demo's Configure screen once its first estimate has started."""
    screen = await open_demo(app, pilot)
    await wait_until(pilot, lambda: len(jobs) == 1)
    return screen, screen.query_one(EstimateLine)


@pytest.fixture
def fake_jobs(monkeypatch) -> list[FakeJob]:
    FakeJob.made = []
    monkeypatch.setattr(EstimateLine, "job_class", FakeJob)
    return FakeJob.made


async def test_changes_are_estimated_once_still_and_a_stale_estimate_is_cancelled(
        timed_app, fake_jobs):
    app = timed_app
    async with app.run_test(size=(100, 40)) as pilot:
        screen, line = await estimating(app, pilot, fake_jobs)
        await wait_until(pilot, lambda: "timing warm-up" in shown(line))
        assert shown(line).startswith(ESTIMATING)
        first = fake_jobs[0]
        assert first in app.running  # quitting would cancel it
        await toggle(pilot, screen, "episodes", "league")  # two changes, one estimate
        await wait_until(pilot, lambda: len(fake_jobs) == 2)
        assert first.cancelled and first not in app.running
        await pilot.pause(1.0)
        assert len(fake_jobs) == 2
        fake_jobs[1].release.set()
        await wait_until(pilot, lambda: shown(line).startswith("estimated"))
        assert shown(line) == ("estimated wall time: about 5 min on this machine "
                               "(3 trainings on 1 worker)")
        said = shown(line)
        await toggle(pilot, screen, "league", "league")  # off and on: a config estimated
        await pilot.pause(1.5)
        assert shown(line) == said  # shown again at once
        assert all(job.cancelled for job in fake_jobs[2:])  # nothing left estimating


async def test_a_mistake_is_said_instead_and_a_screen_in_front_stops_the_estimate(
        timed_app, fake_jobs):
    app = timed_app
    async with app.run_test(size=(100, 40)) as pilot:
        screen, line = await estimating(app, pilot, fake_jobs)
        screen.query_one("#section-protocol").collapsed = True
        screen.query_one("#field-gamma").value = "2"
        await wait_until(pilot, lambda: shown(line).startswith("no estimate until"))
        assert shown(line) == ("no estimate until the form is fixed: field 'gamma': 2.0 "
                               "is outside its range ([0, 1])")
        assert fake_jobs[0].cancelled and len(fake_jobs) == 1
        assert screen.query_one("#section-protocol").collapsed  # the form left as it was
        screen.query_one("#field-gamma").value = "0.5"
        await wait_until(pilot, lambda: len(fake_jobs) == 2)
        await pilot.press("ctrl+s")  # the save prompt in front (as the Run screen would be)
        await wait_until(pilot, lambda: isinstance(app.screen, PathPrompt))
        assert fake_jobs[1].cancelled  # a run would have the cores to itself
        await pilot.press("escape")
        await wait_until(pilot, lambda: len(fake_jobs) == 3)  # back: estimated again
        fake_jobs[2].cancel()
