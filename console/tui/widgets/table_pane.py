"""`TablePane`: a scenario table in the layout `console.tui.views` chose for it."""

from __future__ import annotations

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Vertical
from textual.widgets import DataTable, Static

from console.tui.views import TableView, choose_view

IN_PLACE_CELLS = 64  # more changed cells than this: rebuilding the table is cheaper


class TablePane(Vertical):
    """A caption line over a DataTable; `show(name, rows)` redraws it (live updates)."""

    DEFAULT_CSS = """
    TablePane { height: 1fr; }
    TablePane > .caption { height: 1; color: $text-muted; }
    TablePane > DataTable { height: 1fr; }
    """

    def __init__(self, name: str, rows: list[dict], **kwargs) -> None:
        super().__init__(**kwargs)
        self.table_name = name
        self.view: TableView | None = None
        self.rows = rows

    def on_mount(self) -> None:
        self._draw()

    def compose(self) -> ComposeResult:
        yield Static("", classes="caption")
        yield DataTable(zebra_stripes=True, cursor_type="row")

    def show(self, name: str, rows: list[dict]) -> None:
        if self.view is not None and name == self.table_name and rows == self.rows:
            return  # the same table again (a run's final tables repeat its live ones)
        self.table_name, self.rows = name, rows
        if self.is_mounted:
            self._draw()  # else on_mount draws it

    def _draw(self) -> None:
        view = choose_view(self.table_name, self.rows)
        table = self.query_one(DataTable)
        old = self.view
        grows = old is not None and old.columns == view.columns and \
            len(view.rows) >= len(old.rows)
        changed = [(r, c, cell) for r, line in enumerate(view.rows[:len(old.rows)])
                   for c, cell in enumerate(line) if cell != old.rows[r][c]] if grows else []
        if grows and len(changed) <= IN_PLACE_CELLS:
            # update in place and append: the cursor and scroll position survive live updates
            for r, c, cell in changed:
                table.update_cell_at((r, c), cell, update_width=True)
            table.add_rows(view.rows[len(old.rows):])
        else:
            table.clear(columns=True)
            table.add_columns(*view.columns)
            table.add_rows(view.rows)
        self.view = view
        caption = self.query_one(".caption", Static)
        caption.update(Text(f"{view.kind}: {view.caption}", style="dim"))
        caption.display = bool(view.caption)  # a table shown as it came needs no legend
