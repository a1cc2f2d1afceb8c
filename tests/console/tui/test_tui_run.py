"""Run: the scenario runs in a child process through the one run path, tables fill live;
finishing, a bug, Cancel and quit all leave run directories."""

from __future__ import annotations

import json
import threading

import pytest
from conftest import wait_until
from textual.widgets import DataTable

from console.tui.screens.run import RunScreen
from console.tui.widgets.results_tabs import ResultsTabs

pytestmark = pytest.mark.slow  # each run starts a scenario process


async def start(app, pilot, **values) -> RunScreen:
    scenario = app.scenario("demo")
    app.push_screen(RunScreen(scenario, scenario.make_config("quick", overrides=values)))
    await pilot.pause()
    return app.screen


def results(run_dir) -> dict:
    return json.loads((run_dir / "results.json").read_text())


async def test_quick_run_fills_tables_in_their_views_and_writes_the_run_dir(app, runs_dir):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await start(app, pilot)
        await wait_until(pilot, lambda: screen.outcome is not None)
        await pilot.pause()
        tabs = screen.query_one(ResultsTabs)
        assert set(tabs.table_names) >= {"q_table", "n_way", "confusion", "classifiers",
                                          "outcomes"}
        q = tabs.table("q_table")
        assert q.view.kind == "q-table"
        assert q.query_one(DataTable).row_count == 3
        assert tabs.table("n_way").view.columns == ["", "8-way", "4-way"]
        assert tabs.table("outcomes").view.kind == "win-draw-lose"
        run_dir = screen.outcome.run_dir
        assert run_dir.parent == runs_dir and results(run_dir)["status"] == "ok"
        assert results(run_dir)["execution"] == {"executor": "serial", "address": "",
                                                 "workers": 1}
        assert (run_dir / "q_table.csv").is_file()
        assert screen.query_one("#frame").rgb is not None  # the live frame pane showed one
        assert "ok" in str(screen.query_one("#run-title").render())


async def test_cancel_mid_run_leaves_a_cancelled_run_dir_with_partial_tables(app):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await start(app, pilot, episodes=500, step_delay=0.01)
        await wait_until(pilot, lambda: screen.events.tables.get("q_table"))
        await pilot.press("c")
        await wait_until(pilot, lambda: screen.outcome is not None)
        data = results(screen.outcome.run_dir)
        assert data["status"] == "cancelled"
        assert len(data["tables"]["q_table"]) == 3  # what it had reached is kept
        assert not app.running


async def test_leaving_a_running_screen_is_refused_until_cancelled(app):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await start(app, pilot, episodes=500, step_delay=0.01)
        await pilot.press("escape")
        assert app.screen is screen
        await pilot.press("c")
        await wait_until(pilot, lambda: screen.outcome is not None)
        await pilot.press("escape")
        assert app.screen is not screen


async def test_s_saves_the_shown_frame_and_plot_as_png_into_the_run_dir(app):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await start(app, pilot)
        await wait_until(pilot, lambda: screen.outcome is not None)
        await pilot.pause()  # the first table's tab opens when the run ends
        tabs = screen.query_one(ResultsTabs)
        plot_pane = next(p for p in tabs.query("TabPane") if p.id.startswith("plot-"))
        tabs.active = plot_pane.id
        await pilot.pause()
        await pilot.press("s")
        await pilot.pause()
        run_dir = screen.outcome.run_dir
        assert list((run_dir / "frames").glob("front-tui-*.png"))
        assert list((run_dir / "plots").glob("q_values-tui-*.png"))


async def test_a_failing_scenario_is_shown_not_crashed(app):
    async with app.run_test(size=(80, 24)) as pilot:
        screen = await start(app, pilot, label="crash")
        await wait_until(pilot, lambda: screen.outcome is not None)
        await pilot.pause()
        run_dir = screen.outcome.run_dir
        assert results(run_dir)["status"] == "failed"
        assert results(run_dir)["message"] == ("RuntimeError: demo crash (as a bug in a "
                                               "scenario would)")
        assert "raise RuntimeError" in (run_dir / "traceback.txt").read_text()
        assert len(results(run_dir)["tables"]["q_table"]) == 3  # what it had reached
        assert "failed" in str(screen.query_one("#run-title").render())
        assert any(n.severity == "error" for n in app._notifications)


async def test_q_quits_with_no_worker_left(app, runs_dir):
    before = {t.ident for t in threading.enumerate()}
    async with app.run_test(size=(80, 24)) as pilot:
        await start(app, pilot, episodes=500, step_delay=0.01)
        await wait_until(pilot, lambda: app.running)
        await pilot.press("q")
        await pilot.pause()
    assert not app.running
    left = [t for t in threading.enumerate() if t.ident not in before and t.is_alive()
            and "run demo" in t.name]
    assert not left
    (run_dir,) = runs_dir.iterdir()
    assert results(run_dir)["status"] == "cancelled"


async def test_a_scenario_that_cannot_start_fails_visibly(app):
    import dataclasses

    import demo_scenario

    ghost = dataclasses.replace(demo_scenario.SCENARIO, name="ghost")  # not registered
    async with app.run_test(size=(80, 24)) as pilot:
        app.push_screen(RunScreen(ghost, ghost.make_config()))
        await pilot.pause()
        screen = app.screen
        await wait_until(pilot, lambda: screen.outcome is not None)
        assert screen.outcome.result.status == "failed"
        assert "unknown scenario 'ghost'" in screen.outcome.result.message
        assert not app.running
