"""`TableView`: a scenario table turned into the columns and cells a screen shows."""

from __future__ import annotations

from dataclasses import dataclass, field

from rich.text import Text

from console.tui.views.cells import fmt

Cell = str | Text


@dataclass
class TableView:
    """What a results pane draws: a title, header labels and rows of cells.

    `kind` names the layout ("n-way", "confusion", "q-table", ...) so tests and the
    screen can tell which view was chosen; `caption` explains how to read it.
    """

    kind: str
    title: str
    columns: list[str]
    rows: list[list[Cell]] = field(default_factory=list)
    caption: str = ""


def column_names(rows: list[dict]) -> list[str]:
    """Every key of every row, in first-seen order (rows may differ in their keys)."""
    seen: dict[str, None] = {}
    for row in rows:
        for key in row:
            seen.setdefault(key, None)
    return list(seen)


def find_key(keys: list[str], *candidates: str) -> str | None:
    """The first key whose lower-case name is one of `candidates`."""
    lowered = {k.lower(): k for k in keys}
    for name in candidates:
        if name in lowered:
            return lowered[name]
    return None


def plain_view(name: str, rows: list[dict]) -> TableView:
    """Any table, as it came: one column per key."""
    columns = column_names(rows)
    return TableView(
        kind="table", title=name, columns=columns,
        rows=[[fmt(row.get(c)) for c in columns] for row in rows],
    )
