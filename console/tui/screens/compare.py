"""Compare: two runs side by side — metric deltas and the config fields that differ."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.screen import Screen
from textual.widgets import Footer, Header, Static

from console.tui.run_summary import RunSummary, config_differences, metric_deltas
from console.tui.widgets.table_pane import TablePane


class CompareScreen(Screen):
    BINDINGS = [Binding("escape", "app.back", "Back")]

    def __init__(self, a: RunSummary, b: RunSummary) -> None:
        super().__init__()
        self.a, self.b = a, b

    def compose(self) -> ComposeResult:
        yield Header()
        yield Static(f"A: {self.a.path.name} ({self.a.status})", classes="heading")
        yield Static(f"B: {self.b.path.name} ({self.b.status})", classes="heading")
        if self.a.scenario != self.b.scenario:
            yield Static(f"different scenarios ({self.a.scenario}, {self.b.scenario}): "
                         "only metrics with the same name are compared", classes="status")
        yield TablePane("metrics", metric_deltas(self.a, self.b), id="deltas")
        differences = config_differences(self.a, self.b)
        yield Static("config fields that differ" if differences else
                     "same config", classes="heading")
        if differences:
            yield TablePane("config", differences, id="config-diff")
        yield Footer()
