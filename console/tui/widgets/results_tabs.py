"""`ResultsTabs`: one tab per table and per plot, added as they arrive (live or past run)."""

from __future__ import annotations

from textual.widgets import TabbedContent, TabPane

from console.tui.widgets.figure_plot import FigurePlot
from console.tui.widgets.table_pane import TablePane
from scenarios.events import Figure


class ResultsTabs(TabbedContent):
    """Tabs keyed by table / figure name; later calls with a name update its tab."""

    DEFAULT_CSS = """
    ResultsTabs { height: 1fr; }
    ResultsTabs > ContentSwitcher { height: 1fr; }
    ResultsTabs TabPane { height: 1fr; padding: 0; }
    """

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self._tables: dict[str, TablePane] = {}
        self._plots: dict[str, FigurePlot] = {}

    def _add(self, title: str, prefix: str, count: int, widget) -> None:
        self.add_pane(TabPane(title, widget, id=f"{prefix}-{count}"))

    def show_table(self, name: str, rows: list[dict]) -> None:
        if name in self._tables:
            self._tables[name].show(name, rows)
            return
        pane = TablePane(name, rows)
        self._tables[name] = pane
        self._add(name, "table", len(self._tables), pane)

    def show_figure(self, name: str, figure: Figure) -> None:
        plot = self._plots.get(name)
        if plot is None:
            plot = self._plots[name] = FigurePlot()
            self._add(f"▲ {name}", "plot", len(self._plots), plot)
        plot.show(figure)

    def cycle(self, step: int) -> None:
        """Activate the next (`step=1`) or previous (`-1`) tab, wrapping around."""
        ids = [pane.id for pane in self.query(TabPane) if pane.id]
        if ids:
            index = ids.index(self.active) if self.active in ids else 0
            self.active = ids[(index + step) % len(ids)]

    def pick(self) -> None:
        """Open the tab picker; the chosen tab becomes active."""
        from console.tui.widgets.tab_picker import TabPicker

        tabs = [(pane.id, str(self.get_tab(pane.id).label)) for pane in self.query(TabPane)
                if pane.id]

        def chosen(tab_id: str | None) -> None:
            if tab_id:
                self.active = tab_id

        self.app.push_screen(TabPicker(tabs), chosen)

    def focus_table(self, name: str) -> None:
        """Show the tab of table `name` (once it is mounted)."""
        pane = self._tables.get(name)
        if pane is not None:
            self.call_after_refresh(lambda: setattr(self, "active", pane.parent.id)
                                    if pane.parent is not None else None)

    def table(self, name: str) -> TablePane | None:
        return self._tables.get(name)

    @property
    def table_names(self) -> list[str]:
        return list(self._tables)

    def shown_figure(self) -> tuple[str, Figure] | None:
        """The plot on the active tab, if the active tab is a plot."""
        for name, plot in self._plots.items():
            pane = plot.parent
            if isinstance(pane, TabPane) and pane.id == self.active and plot.figure:
                return name, plot.figure
        return None
