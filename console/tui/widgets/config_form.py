"""`ConfigForm`: the Configure screen's form, generated from a scenario's config dataclass.

bool → Switch, a field with choices (`field_choices`: metadata or `Literal`) → Select,
anything else → Input. Every change is validated with `scenarios.config.build_config`,
the same check the CLI and TOML loading use, and the message is shown under the field.
A new scenario therefore gets its form without any UI code.
"""

from __future__ import annotations

import dataclasses
import re
import typing
from typing import Any

from textual.app import ComposeResult
from textual.containers import Horizontal, VerticalScroll
from textual.widget import Widget
from textual.widgets import Input, Label, Select, Static, Switch

from common.errors import UserError
from scenarios.config import build_config, field_choices

_FIELD_IN_MESSAGE = re.compile(r"field '([A-Za-z_]\w*)'")


def as_text(value: Any) -> str:
    """A field value as the Input shows it: lists comma-separated, None blank."""
    if value is None:
        return ""
    if isinstance(value, list | tuple):
        return ", ".join(map(str, value))
    return str(value)


def type_label(cls: type, name: str) -> str:
    """What to type, in words: `int`, `float or blank`, `list`, `choice`."""
    hint = typing.get_type_hints(cls)[name]
    args = typing.get_args(hint)
    blank = ""
    if type(None) in args:
        hint, blank = next(a for a in args if a is not type(None)), " or blank"
    if field_choices(cls, name) is not None:
        return "choice" + blank
    if typing.get_origin(hint) is tuple:
        return "list" + blank
    return getattr(hint, "__name__", str(hint)) + blank


def _on_off(value: object) -> str:
    return "on (true)" if value else "off (false)"


class ConfigForm(VerticalScroll):
    """One row per config field; `config()` returns the validated dataclass or raises."""

    DEFAULT_CSS = """
    ConfigForm { height: 1fr; padding: 0 1; }
    ConfigForm .field-row { height: 1; margin-top: 1; }
    ConfigForm .field-label { width: 26; }
    ConfigForm .field-row Input, ConfigForm .field-row Select { width: 1fr; }
    ConfigForm .field-row Switch { border: none; height: 1; padding: 0; width: 6; }
    ConfigForm .switch-state { padding-left: 1; }
    ConfigForm .field-help { color: $text-muted; padding-left: 26; }
    ConfigForm .field-error { color: $error; display: none; padding-left: 26; }
    ConfigForm .field-error.shown { display: block; }
    ConfigForm Input.-invalid { background: $error 30%; }
    """

    def __init__(self, config_class: type, config: Any, **kwargs) -> None:
        super().__init__(**kwargs)
        self.config_class = config_class
        self._initial = config
        self._fields = dataclasses.fields(config_class)

    def compose(self) -> ComposeResult:
        hints = typing.get_type_hints(self.config_class)
        for f in self._fields:
            value = getattr(self._initial, f.name)
            with Horizontal(classes="field-row"):
                yield Label(f"{f.name} [dim]{type_label(self.config_class, f.name)}[/]",
                            classes="field-label")
                yield self._widget(f, hints[f.name], value)
                if hints[f.name] is bool:
                    yield Label(_on_off(value), id=f"state-{f.name}", classes="switch-state")
            if f.metadata.get("help"):
                yield Static(str(f.metadata["help"]), classes="field-help")
            yield Static("", id=f"error-{f.name}", classes="field-error")

    def _widget(self, f: dataclasses.Field, hint: Any, value: Any) -> Widget:
        widget_id = f"field-{f.name}"
        choices = field_choices(self.config_class, f.name)
        if hint is bool:
            return Switch(value=bool(value), id=widget_id, animate=False)
        if choices is not None:
            optional = type(None) in typing.get_args(hint)
            return Select([(str(c), c) for c in choices],
                          value=Select.NULL if value is None else value,
                          allow_blank=optional, id=widget_id, compact=True)
        return Input(as_text(value), id=widget_id, compact=True,
                     placeholder="(none)" if value is None else "")

    # -- reading and filling -------------------------------------------------------------
    def raw_values(self) -> dict[str, Any]:
        """What the widgets hold, before validation (blank Select → None)."""
        out: dict[str, Any] = {}
        for f in self._fields:
            widget = self.query_one(f"#field-{f.name}")
            value = widget.value
            out[f.name] = None if value is Select.NULL else value
        return out

    def fill(self, config: Any) -> None:
        """Put a (validated) config's values into the widgets, clearing messages."""
        for f in self._fields:
            widget = self.query_one(f"#field-{f.name}")
            value = getattr(config, f.name)
            if isinstance(widget, Input):
                widget.value = as_text(value)
            elif isinstance(widget, Select):
                widget.value = Select.NULL if value is None else value
            else:
                widget.value = bool(value)
            self.show_error(f.name, "")

    def on_switch_changed(self, event: Switch.Changed) -> None:
        name = (event.switch.id or "").removeprefix("field-")
        self.query_one(f"#state-{name}", Label).update(_on_off(event.value))

    def show_error(self, name: str, message: str) -> None:
        error = self.query_one(f"#error-{name}", Static)
        error.update(message)
        error.set_class(bool(message), "shown")
        widget = self.query_one(f"#field-{name}")
        widget.set_class(bool(message), "-invalid")

    def check_field(self, name: str) -> str:
        """Validate one field on its own; show and return the message ("" when fine)."""
        value = self.raw_values()[name]
        try:
            build_config(self.config_class, {name: value})
            message = ""
        except (ValueError, TypeError) as exc:  # UserError, or a config's own check
            message = str(exc)
        self.show_error(name, message)
        return message

    def config(self) -> Any:
        """The validated config; on a mistake the field's message is shown and re-raised."""
        errors = {name: msg for name in (f.name for f in self._fields)
                  if (msg := self.check_field(name))}
        if errors:
            first = next(iter(errors))
            self.query_one(f"#field-{first}").focus()
            raise UserError(errors[first])
        try:
            return build_config(self.config_class, self.raw_values())
        except (ValueError, TypeError) as exc:  # a check across fields in __post_init__
            match = _FIELD_IN_MESSAGE.search(str(exc))
            if match and match.group(1) in {f.name for f in self._fields}:
                self.show_error(match.group(1), str(exc))
            raise UserError(str(exc)) from None

    # -- live validation -----------------------------------------------------------------
    def on_input_changed(self, event: Input.Changed) -> None:
        if event.input.id and event.input.id.startswith("field-"):
            self.check_field(event.input.id.removeprefix("field-"))
