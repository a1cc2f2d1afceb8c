"""Runs shows sweeps: a sweep's cells as a table, and a finished cell opens as a run."""

from __future__ import annotations

from conftest import wait_until
from textual.widgets import DataTable

from console.cli import main
from console.tui.run_summary import list_summaries
from console.tui.screens.run_detail import RunDetailScreen
from console.tui.screens.sweep import SweepScreen


def make_sweep(runs_dir) -> None:
    code = main(["sweep", "robot-gallery", "--out", str(runs_dir / "gallery-sweep"),
                 "--grid", "width=32,48", "--executor", "serial", "--robots", "uhand",
                 "--engines", "pybullet", "--height", "24"])
    assert code == 0


async def test_sweep_cells_open_as_runs(app, runs_dir):
    make_sweep(runs_dir)
    runs, broken = list_summaries(runs_dir)
    assert not broken and not runs, "a sweep folder is listed as a sweep, not as a run"
    async with app.run_test(size=(100, 30)) as pilot:
        app.action_open_runs()
        await pilot.pause()
        screen = app.screen
        await wait_until(pilot, lambda: len(screen.sweeps) == 1)
        sweeps = screen.query_one("#sweeps", DataTable)
        assert sweeps.row_count == 1 and "2 ok" in str(sweeps.get_row_at(0)[2])
        sweeps.focus()
        await pilot.press("enter")
        await wait_until(pilot, lambda: isinstance(app.screen, SweepScreen))
        cells = app.screen.query_one("#cells", DataTable)
        assert cells.row_count == 2
        cells.focus()
        await pilot.press("enter")
        await wait_until(pilot, lambda: isinstance(app.screen, RunDetailScreen))
