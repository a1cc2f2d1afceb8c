"""`TabPicker`: jump to any results tab by name (rps-match alone makes over a dozen)."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Label, OptionList
from textual.widgets.option_list import Option


class TabPicker(ModalScreen[str | None]):
    """Lists (tab id, title) pairs; returns the chosen id, None on Escape."""

    DEFAULT_CSS = """
    TabPicker { align: center middle; }
    TabPicker > Vertical {
        width: 60; max-width: 95%; height: auto; max-height: 90%;
        border: thick $accent; background: $surface; padding: 0 1;
    }
    TabPicker OptionList { height: auto; max-height: 20; }
    """
    BINDINGS = [Binding("escape", "cancel", "Cancel")]

    def __init__(self, tabs: list[tuple[str, str]]) -> None:
        super().__init__()
        self.tabs = tabs

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label("Go to tab (Enter), Escape to stay")
            yield OptionList(*(Option(title, id=tab_id) for tab_id, title in self.tabs))

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        self.dismiss(event.option.id)

    def action_cancel(self) -> None:
        self.dismiss(None)
