"""`ConfigForm`: the Configure screen's form, generated from a config's field metadata.

Everything it shows comes from `scenarios.fields.describe` — the same help line, type and
range `hri run S --help` prints — so a new scenario gets its form without UI code. Fields
are grouped by section in collapsibles. bool → Switch, a field with choices (`choices=`,
a `Literal`, a `registry=`) → Select, anything else → Input. A component field is a Select
of the registered names that have the methods it `needs`, with one row per parameter of
the chosen class under it (`embedder.batch_size`); choosing another component rebuilds the
rows with the new class's defaults. A `protocols` field (`protocol_list`) is a checklist
of the scenario's registered protocols, each with its help (`widgets.protocol_list`).
Every value is checked with `build_config`, the same check the CLI and TOML loading use,
and its one-line message is shown under its row. Any change posts `ConfigForm.Changed`
(the Configure screen re-estimates the run's wall time on it).
"""

from __future__ import annotations

import dataclasses
import re
from typing import Any

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Vertical, VerticalScroll
from textual.message import Message
from textual.widget import Widget
from textual.widgets import Collapsible, Input, Label, Select, SelectionList, Static, Switch

from common.errors import UserError
from console.tui.widgets.form_rows import (
    as_text,
    component_choices,
    error_id,
    field_row,
    on_off,
    param_rows,
    row_key,
    state_id,
    widget_id,
)
from console.tui.widgets.protocol_list import (
    ProtocolChecklist,
    checked_count,
    count_id,
    protocol_row,
)
from scenarios.components import Component
from scenarios.config import build_config
from scenarios.fields import SECTIONS, FieldDoc, describe

_FIELD_IN_MESSAGE = re.compile(r"field '(\w+)'")
_PARAM_IN_MESSAGE = re.compile(r"^(\w+(?:\.\w+)?): ")


def message_key(message: str, keys: list[str]) -> str | None:
    """The row a validation message is about: `field 'x': …` names a field,
    `embedder.batch_size: …` (or `embedder: unknown parameter …`) a component's row."""
    for match in (_PARAM_IN_MESSAGE.match(message), _FIELD_IN_MESSAGE.search(message)):
        if match and match.group(1) in keys:
            return match.group(1)
    return None


class ConfigForm(VerticalScroll):
    """One row per field (and per component parameter); `config()` validates them all."""

    DEFAULT_CSS = """
    ConfigForm { height: 1fr; padding: 0 1; }
    ConfigForm Collapsible { padding-bottom: 0; }
    ConfigForm Collapsible > Contents { padding: 0 0 1 1; }
    ConfigForm .field-row { height: 1; margin-top: 1; }
    ConfigForm .param-row { height: 1; }
    ConfigForm .field-label { width: 28; }
    ConfigForm .field-row Input, ConfigForm .field-row Select { width: 1fr; }
    ConfigForm .param-row Input { width: 1fr; }
    ConfigForm Switch { border: none; height: 1; padding: 0; width: 6; }
    ConfigForm .switch-state { padding-left: 1; }
    ConfigForm .param-range { padding-left: 1; color: $text-muted; }
    ConfigForm .field-help { color: $text-muted; padding-left: 28; }
    ConfigForm .component-params { height: auto; }
    ConfigForm .field-error { color: $error; display: none; padding-left: 28; }
    ConfigForm .field-error.shown { display: block; }
    ConfigForm Input.-invalid { background: $error 30%; }
    ConfigForm .checked-count { color: $text-muted; }
    ConfigForm ProtocolChecklist.-invalid { background: $error 30%; }
    ConfigForm .protocol-about { color: $text-muted; padding-left: 6; }
    """

    class Changed(Message):
        """A row's value changed (typed, chosen, toggled, checked, or filled in)."""

    def __init__(self, config_class: type, config: Any, **kwargs) -> None:
        super().__init__(**kwargs)
        self.config_class = config_class
        self._initial = config
        self.docs: list[FieldDoc] = describe(config_class)
        self._meta = {f.name: f.metadata for f in dataclasses.fields(config_class)}
        self._params: dict[str, list[str]] = {}  # component field → its parameter rows' keys
        self._shown: dict[str, str] = {}  # component field → the name its rows belong to
        self._choices: dict[str, list[str]] = {}  # component field → the names offered

    def compose(self) -> ComposeResult:
        for section in SECTIONS:
            docs = [d for d in self.docs if d.section == section]
            if docs:
                yield Collapsible(*(w for d in docs for w in self._rows(d)), title=section,
                                  collapsed=False, id=f"section-{section}")

    def _rows(self, doc: FieldDoc) -> list[Widget]:
        value = getattr(self._initial, doc.name)
        if self._protocols(doc.name):
            return protocol_row(doc, self._protocols(doc.name), tuple(value))
        if not doc.component:
            return field_row(doc, value)
        choices = self._component_choices(doc, value)
        box = Vertical(*self._param_widgets(doc.name, value), id=f"params-{doc.name}",
                       classes="component-params")
        return [*field_row(doc, value.name, choices), box]

    def _protocols(self, name: str) -> str:
        """The scenario whose protocols field `name` lists ("": not a protocols field)."""
        return self._meta.get(name, {}).get("protocols", "")

    def _component_choices(self, doc: FieldDoc, value: Component) -> list[str]:
        needs = self._meta[doc.name].get("needs", ())
        self._choices[doc.name] = component_choices(str(doc.component), needs, value.name)
        return self._choices[doc.name]

    def _param_widgets(self, name: str, component: Component) -> list[Widget]:
        widgets, keys = param_rows(name, component)
        self._params[name] = keys
        self._shown[name] = component.name
        return widgets

    async def _show_params(self, name: str, component: Component) -> None:
        """Replace `name`'s parameter rows with `component`'s (its class's defaults
        updated by the parameters it sets)."""
        box = self.query_one(f"#params-{name}", Vertical)
        await box.remove_children()
        await box.mount_all(self._param_widgets(name, component))

    # -- reading and filling -------------------------------------------------------------
    def keys(self) -> list[str]:
        """Every row: the fields, each component followed by its parameters."""
        return [k for d in self.docs for k in [d.name, *self._params.get(d.name, [])]]

    def read(self, key: str) -> Any:
        value = self.query_one(f"#{widget_id(key)}").value
        return None if value is Select.NULL else value

    def raw_values(self) -> dict[str, Any]:
        """What the widgets hold, before validation (blank Select → None), as the flat
        keys `build_config` takes (`embedder`, `embedder.batch_size`)."""
        return {key: self.read(key) for key in self.keys()}

    async def fill(self, config: Any) -> None:
        """Put a (validated) config's values into the widgets, clearing messages."""
        for doc in self.docs:
            value = getattr(config, doc.name)
            widget = self.query_one(f"#{widget_id(doc.name)}")
            if doc.component:
                if value.name not in self._choices[doc.name]:
                    widget.set_options([(n, n) for n in self._component_choices(doc, value)])
                widget.value = value.name
                await self._show_params(doc.name, value)
            elif isinstance(widget, ProtocolChecklist):
                widget.value = tuple(value)
            elif isinstance(widget, Input):
                widget.value = as_text(value)
            elif isinstance(widget, Select):
                widget.value = Select.NULL if value is None else value
            else:
                widget.value = bool(value)
            self.show_error(doc.name, "")
        self.post_message(self.Changed())

    async def on_select_changed(self, event: Select.Changed) -> None:
        """Another component chosen: its parameter rows, with its defaults. (A change
        `fill` made has its rows already; a change since overtaken is stale.)"""
        name = row_key(event.select.id or "")
        kind = self._meta.get(name, {}).get("component")
        if kind and event.value == event.select.value != self._shown[name]:
            await self._show_params(name, Component(kind, str(event.value)))
            self.check(name)
        self.post_message(self.Changed())

    def on_switch_changed(self, event: Switch.Changed) -> None:
        key = row_key(event.switch.id or "")
        self.query_one(f"#{state_id(key)}", Label).update(on_off(event.value))
        self.post_message(self.Changed())

    def on_input_changed(self, event: Input.Changed) -> None:
        # (a row of a component just replaced may still report a change: not ours now)
        if event.input.is_attached and (event.input.id or "").startswith("field-"):
            self.check(row_key(event.input.id))
            self.post_message(self.Changed())

    def on_selection_list_selected_changed(self, event: SelectionList.SelectedChanged
                                           ) -> None:
        checklist = event.selection_list
        if isinstance(checklist, ProtocolChecklist) and checklist.is_attached:
            key = row_key(checklist.id or "")
            self.query_one(f"#{count_id(key)}", Label).update(checked_count(checklist))
            self.check(key)
            self.post_message(self.Changed())

    # -- validation ----------------------------------------------------------------------
    def show_error(self, key: str, message: str) -> None:
        error = self.query_one(f"#{error_id(key)}", Static)
        error.update(Text(message))
        error.set_class(bool(message), "shown")
        self.query_one(f"#{widget_id(key)}").set_class(bool(message), "-invalid")

    def check(self, key: str) -> str:
        """Validate one row on its own (a parameter with its component's name); show and
        return the message ("" when fine)."""
        name, _, param = key.partition(".")
        values = {name: self.read(name), key: self.read(key)} if param else \
            {key: self.read(key)}
        try:
            build_config(self.config_class, values)
            message = ""
        except (ValueError, TypeError) as exc:  # UserError, or a config's own check
            message = str(exc)
        self.show_error(key, message)
        return message

    def config(self, reveal: bool = True) -> Any:
        """The validated config; on a mistake the row's message is shown (with `reveal`,
        its section opened and the row focused) and the message re-raised as a
        `UserError`."""
        keys = self.keys()
        errors = {key: message for key in keys if (message := self.check(key))}
        if errors:
            first = next(iter(errors))
            if reveal:
                self._reveal(first)
            raise UserError(errors[first])
        try:
            return build_config(self.config_class, self.raw_values())
        except (ValueError, TypeError) as exc:  # a check across fields in __post_init__
            key = message_key(str(exc), keys)
            if key:
                self.show_error(key, str(exc))
                if reveal:
                    self._reveal(key)
            raise UserError(str(exc)) from None

    def _reveal(self, key: str) -> None:
        widget = self.query_one(f"#{widget_id(key)}")
        for ancestor in widget.ancestors:
            if isinstance(ancestor, Collapsible):
                ancestor.collapsed = False
        widget.focus()
