"""Runs: lists run directories, opens one's tables and images, compares two, survives junk."""

from __future__ import annotations

from datetime import UTC, datetime

import demo_scenario
from conftest import wait_until
from textual.widgets import DataTable, OptionList

from console.rundir import write_run
from console.tui.screens.compare import CompareScreen
from console.tui.screens.run_detail import RunDetailScreen
from console.tui.screens.runs import RunsScreen
from scenarios import Recorder


def make_runs(runs_dir, *episodes: int) -> list:
    paths = []
    for i, n in enumerate(episodes):
        config = demo_scenario.SCENARIO.make_config(overrides={"episodes": n})
        result = demo_scenario.run(config, Recorder())
        result.metrics["accuracy"] = 0.5 + 0.1 * i
        paths.append(write_run(result, runs_dir, datetime(2026, 1, 1, 12, i, tzinfo=UTC)))
    return paths


async def open_runs(app, pilot) -> RunsScreen:
    app.action_open_runs()
    await pilot.pause()
    screen = app.screen
    await wait_until(pilot, lambda: len(screen.runs) > 0 or
                     "none yet" in str(screen.query_one("#runs-heading").render()))
    return screen


async def test_runs_lists_scenario_time_key_metric_and_status_newest_first(app, runs_dir):
    make_runs(runs_dir, 2, 3)
    (runs_dir / "20260101T000000.0Z-junk").mkdir()
    (runs_dir / "20260101T000000.0Z-junk" / "results.json").write_text("{not json")
    async with app.run_test(size=(80, 24)) as pilot:
        app.scenario("demo")  # known scenario → its key_metric is shown
        screen = await open_runs(app, pilot)
        table = screen.query_one("#runs", DataTable)
        assert table.row_count == 2
        first = [str(c) for c in table.get_row_at(0)]
        assert first[2:] == ["demo", "ok", "accuracy = 0.6"]
        assert "not readable JSON" in str(screen.query_one("#runs-broken").render())


async def test_empty_runs_dir_says_how_to_make_one(app):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_runs(app, pilot)
        assert "none yet" in str(screen.query_one("#runs-heading").render())
        await pilot.press("enter", "c")  # nothing to open or compare: no crash
        assert app.screen is screen


async def test_open_a_run_shows_its_tables_and_images(app, runs_dir):
    make_runs(runs_dir, 2)
    async with app.run_test(size=(80, 24)) as pilot:
        await open_runs(app, pilot)
        await pilot.press("enter")
        await pilot.pause()
        detail = app.screen
        assert isinstance(detail, RunDetailScreen)
        tabs = detail.query_one("#results")
        assert tabs.table("q_table").view.kind == "q-table"
        assert tabs.table("n_way").view.kind == "n-way"
        images = detail.query_one("#image-list", OptionList)
        assert images.option_count == 1  # frames/front.png
        images.highlighted = 0
        await pilot.pause()
        assert detail.query_one("#image").rgb is not None


async def test_mark_two_and_compare_shows_metric_deltas(app, runs_dir):
    make_runs(runs_dir, 2, 3)
    async with app.run_test(size=(80, 24)) as pilot:
        await open_runs(app, pilot)
        await pilot.press("space", "down", "c")
        await pilot.pause()
        compare = app.screen
        assert isinstance(compare, CompareScreen)
        deltas = {r["metric"]: r for r in compare.query_one("#deltas").rows}
        assert round(deltas["accuracy"]["B − A"], 6) == -0.1  # newest (0.6) is A
        config = compare.query_one("#config-diff").rows
        assert config == [{"field": "episodes", "A": "3", "B": "2"}]


async def test_e_opens_configure_with_the_runs_config(app, runs_dir):
    from textual.widgets import Input

    from console.tui.screens.configure import ConfigureScreen

    make_runs(runs_dir, 7)
    async with app.run_test(size=(80, 24)) as pilot:
        await open_runs(app, pilot)
        await pilot.press("e")
        await pilot.pause()
        assert isinstance(app.screen, ConfigureScreen)
        assert app.screen.query_one("#field-episodes", Input).value == "7"


async def test_e_on_a_run_of_an_unknown_scenario_notifies(app, runs_dir):
    (runs_dir / "20260101T000000.0Z-gone").mkdir(parents=True)
    (runs_dir / "20260101T000000.0Z-gone" / "results.json").write_text(
        '{"scenario": "gone", "status": "ok", "config": {}, "metrics": {}, "tables": {}}')
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await open_runs(app, pilot)
        await pilot.press("e")
        await pilot.pause()
        assert app.screen is screen
        assert any("unknown scenario 'gone'" in n.message for n in app._notifications)
