"""`TablePane`: a scenario table in the layout `console.tui.views` chose for it."""

from __future__ import annotations

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Vertical
from textual.widgets import DataTable, Static

from console.tui.views import TableView, choose_view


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
        self.table_name, self.rows = name, rows
        if self.is_mounted:
            self._draw()  # else on_mount draws it

    def _draw(self) -> None:
        view = choose_view(self.table_name, self.rows)
        table = self.query_one(DataTable)
        same_shape = (self.view is not None and self.view.columns == view.columns
                      and len(self.view.rows) == len(view.rows))
        if same_shape:
            # update cells in place: the cursor and scroll position survive live updates
            for r, line in enumerate(view.rows):
                for c, cell in enumerate(line):
                    table.update_cell_at((r, c), cell, update_width=True)
        else:
            table.clear(columns=True)
            table.add_columns(*view.columns)
            table.add_rows(view.rows)
        self.view = view
        caption = self.query_one(".caption", Static)
        caption.update(Text(f"{view.kind}: {view.caption}", style="dim"))
        caption.display = bool(view.caption)  # a table shown as it came needs no legend
