"""TablePane: live updates change cells in place and append rows; repeats cost nothing."""

from __future__ import annotations

from textual.app import App, ComposeResult
from textual.widgets import DataTable

from console.tui.widgets.table_pane import TablePane


class OnePane(App):
    def compose(self) -> ComposeResult:
        yield TablePane("rounds", [{"round": 1, "outcome": "win"}])


async def test_growing_table_keeps_the_cursor_and_repeats_are_skipped():
    app = OnePane()
    async with app.run_test(size=(60, 12)) as pilot:
        pane = app.query_one(TablePane)
        table = pane.query_one(DataTable)
        rows = [{"round": i, "outcome": "win"} for i in (1, 2, 3)]
        pane.show("rounds", rows)
        await pilot.pause()
        table.move_cursor(row=2)
        pane.show("rounds", [*rows, {"round": 4, "outcome": "draw"}])
        await pilot.pause()
        assert table.row_count == 4 and table.cursor_row == 2  # appended, cursor kept
        view = pane.view
        pane.show("rounds", [dict(r) for r in pane.rows])  # equal rows: nothing redrawn
        assert pane.view is view
        pane.show("rounds", [{"round": 9, "outcome": "lose"}])  # shrinks: rebuilt
        await pilot.pause()
        assert table.row_count == 1
        assert [str(c) for c in table.get_row_at(0)] == ["9", "lose"]
