"""The Configure form's row for a config's `protocols`: a checklist, one line per protocol.

A field declared with `scenarios.fields.protocol_list(default, help, scenario)` names the
evaluation protocols a run does. The form shows every protocol registered under that
scenario (`scenarios.protocols`, plugins included) — the config default's order first,
then any others — each with its one-line help, checked when the config runs it. A help
too long for its line is cut there, and given whole under the list for the protocol the
cursor is on while the list has focus. The value read back is the checked names in that order, so it
goes through `build_config` like any list field (and into TOML as `protocols = ["loco",
"strict"]`).
"""

from __future__ import annotations

from typing import Any

from rich.segment import Segment
from rich.text import Text
from textual.containers import Horizontal
from textual.strip import Strip
from textual.widget import Widget
from textual.widgets import Label, SelectionList, Static
from textual.widgets._toggle_button import ToggleButton
from textual.widgets.option_list import OptionDoesNotExist
from textual.widgets.selection_list import Selection

from console.tui.widgets.form_rows import error_id, widget_id
from scenarios import protocols
from scenarios.fields import FieldDoc

NOT_REGISTERED = "(not a registered protocol of this scenario)"


def protocol_entries(scenario: str, default: tuple[str, ...], value: tuple[str, ...]
                     ) -> list[tuple[str, str]]:
    """`(name, help)` for the checklist: the default's names in its order, then the other
    registered ones, then any name `value` holds that is neither (a recorded config's:
    shown, so the form says what it would run, and refused by the check)."""
    helps = dict(protocols.describe(scenario))
    order = dict.fromkeys([*default, *helps, *value])
    return [(name, helps.get(name, NOT_REGISTERED)) for name in order]


def prompt(name: str, help: str, width: int) -> Text:
    """`loco            leave-one-class-out rounds (Tables 1–2)` — name, then its help."""
    return Text.assemble((name.ljust(width), "bold"), "  ", (help, "dim"))


class ProtocolChecklist(SelectionList[str]):
    """A `SelectionList` whose `value` is the checked names, in the list's order (so the
    form reads and fills it as it does an Input or a Select). `about` shows the whole
    help of the protocol the cursor is on, while the list has focus."""

    DEFAULT_CSS = """
    ProtocolChecklist { height: auto; max-height: 24; margin-left: 2; }
    """

    def __init__(self, entries: list[tuple[str, str]], value: tuple[str, ...],
                 about: Static | None = None, **kwargs: Any) -> None:
        self._width = max((len(name) for name, _ in entries), default=0)
        self.helps = dict(entries)
        self.about = about
        super().__init__(*(Selection(prompt(name, help, self._width), name, name in value)
                           for name, help in entries), compact=True, **kwargs)

    def on_mount(self) -> None:
        self._tell(self.highlighted or 0)
        if self.about is not None:
            self.about.display = False

    def on_focus(self) -> None:
        if self.about is not None:
            self.about.display = True

    def on_blur(self) -> None:
        if self.about is not None:
            self.about.display = False

    def on_selection_list_selection_highlighted(
            self, event: SelectionList.SelectionHighlighted) -> None:
        self._tell(event.selection_index)

    def _tell(self, index: int) -> None:
        if self.about is not None and 0 <= index < self.option_count:
            name = self.get_option_at_index(index).value
            self.about.update(Text.assemble((name, "bold"), ": ", self.helps.get(name, "")))

    def render_line(self, y: int) -> Strip:
        """As `SelectionList` draws it, but an unchecked box is empty (`▐ ▌`, not a grey
        `▐X▌`), so what is checked reads without colour too (a monochrome terminal, a
        screen dump)."""
        strip = super().render_line(y)
        try:
            name = self.get_option_at_index(self.scroll_offset.y + y).value
        except OptionDoesNotExist:
            return strip
        segments = list(strip)
        if name in self._selected or len(segments) < 2 or \
                segments[1].text != ToggleButton.BUTTON_INNER:
            return strip
        segments[1] = Segment(" " * len(ToggleButton.BUTTON_INNER), segments[1].style)
        return Strip(segments, strip.cell_length)

    @property
    def names(self) -> list[str]:
        """Every protocol listed, in order."""
        return [self.get_option_at_index(i).value for i in range(self.option_count)]

    @property
    def value(self) -> tuple[str, ...]:
        chosen = set(self.selected)
        return tuple(name for name in self.names if name in chosen)

    @value.setter
    def value(self, names: tuple[str, ...]) -> None:
        listed = set(self.names)
        new = [n for n in dict.fromkeys(names) if n not in listed]
        self.helps.update(dict.fromkeys(new, NOT_REGISTERED))
        self.add_options([Selection(prompt(n, NOT_REGISTERED, self._width), n) for n in new])
        for name in self.names:
            if name in names:
                self.select(name)
            else:
                self.deselect(name)


def count_id(key: str) -> str:
    return f"count-{key}"


def checked_count(checklist: ProtocolChecklist) -> str:
    """`3 of 7 checked · space toggles` — beside the field's name."""
    return f"{len(checklist.value)} of {checklist.option_count} checked · space toggles"


def about_id(key: str) -> str:
    return f"about-{key}"


def protocol_row(doc: FieldDoc, scenario: str, value: tuple[str, ...]) -> list[Widget]:
    """The field's name and how many are checked, its help line, the checklist, the whole
    help of the protocol the cursor is on, and the (hidden until needed) message line."""
    about = Static("", id=about_id(doc.name), classes="protocol-about")
    checklist = ProtocolChecklist(protocol_entries(scenario, tuple(doc.default), value),
                                  value, about, id=widget_id(doc.name))
    label = Label(Text.assemble(doc.name, " ", (doc.type_name, "dim")), classes="field-label")
    row = Horizontal(label, Label(checked_count(checklist), id=count_id(doc.name),
                                  classes="checked-count"), classes="field-row")
    return [row, Static(Text(doc.help), classes="field-help"), checklist, about,
            Static("", id=error_id(doc.name), classes="field-error")]
