"""Snapshots (pytest-textual-snapshot) of Home, Configure (and its protocols checklist), a
results view and the Q-table heat grid.

Update them after an intended change with `pytest tests/console/tui --snapshot-update`
and look at the SVGs in `__snapshots__/` before committing.
"""

from __future__ import annotations

from conftest import wait_until
from textual.app import App, ComposeResult

from console.tui.screens import home
from console.tui.widgets.table_pane import TablePane

ACTIONS = ("rock", "paper", "scissors")


class OneTable(App):
    """A results view on its own, as the Run and Runs screens embed it."""

    def __init__(self, name: str, rows: list[dict]) -> None:
        super().__init__()
        self.table = (name, rows)

    def compose(self) -> ComposeResult:
        yield TablePane(*self.table)


def test_home(snap_compare, app, monkeypatch):
    # the installed components change as the project grows; the layout is what is checked
    monkeypatch.setattr(home, "component_names", lambda package: f"<{package}>")

    async def loaded(pilot) -> None:
        await wait_until(pilot, lambda: len(app.entries) == 2
                         and "<engines>" in str(app.screen.query_one("#installed").render()))

    assert snap_compare(app, terminal_size=(80, 24), run_before=loaded)


def test_configure(snap_compare, app):
    """The form: sections, each field's type, value and help line, a component's select."""

    async def opened(pilot) -> None:
        app.open_configure("demo")
        await wait_until(pilot, lambda: bool(app.screen.query("#field-recognizer")))

    assert snap_compare(app, terminal_size=(80, 24), run_before=opened)


def test_configure_protocols(snap_compare, app):
    """At 100 columns: the preset's protocols and time under the bar, and the protocols
    checklist, each protocol's help on its line, the unchecked ones' boxes empty."""

    async def opened(pilot) -> None:
        app.open_configure("demo")
        await wait_until(pilot, lambda: bool(app.screen.query("#field-protocols")))
        app.screen.query_one("#section-data").collapsed = True
        app.screen.query_one("#section-components").collapsed = True
        await pilot.pause()

    assert snap_compare(app, terminal_size=(100, 30), run_before=opened)


def test_n_way_results_view(snap_compare):
    rows = [{"split": s, "n_way": n, "accuracy": a}
            for s, base in (("test", 0.45), ("train", 0.5)) for n in (4, 8, 12, 16)
            for a in (base + 0.2 * 4 / n, base + 0.1 + 0.2 * 4 / n)]
    assert snap_compare(OneTable("n_way", rows), terminal_size=(80, 12))


def test_q_table_view(snap_compare):
    values = [[0.12, 0.85, 0.03], [0.40, 0.10, 0.66], [0.90, 0.30, 0.20]]
    rows = [{"state": s, **dict(zip(ACTIONS, v, strict=True))}
            for s, v in zip(ACTIONS, values, strict=True)]
    assert snap_compare(OneTable("q_table", rows), terminal_size=(60, 10))
