"""Declaring config fields: help, section, valid range, choices — written once, used by the
CLI's `--help`, the TUI's Configure form and the validation of every value.

    epochs: int = setting(12, "training epochs of the DCNN", "components", AT_LEAST_ONE)
    engine: str = setting("mujoco", "physics backend", "robot", registry="engine")
    embedder: Component = component("triplet-cnn", "embeds state images", needs=("transform",))

A field's choices come from `choices=`, a `Literal` type, or a registry (`registry=`:
engines, robots, executors, recognizers, agents, responders — names listed without
importing them).
"""

from __future__ import annotations

import dataclasses
import types
import typing
from dataclasses import dataclass
from typing import Any

from common.ranges import Range
from scenarios.components import Component, fitting_names, registry

SECTIONS = ("data", "components", "protocol", "robot", "output")
"""The order `--help` and the Configure form show fields in."""


def setting(default: Any, help: str, section: str, range: Range | None = None, *,
            choices: tuple | None = None, registry: str | None = None) -> Any:
    """A config field with its help line, section and valid range or choices."""
    if section not in SECTIONS:
        raise ValueError(f"section must be one of {SECTIONS}, got {section!r}")
    metadata: dict[str, Any] = {"help": help, "section": section}
    if range is not None:
        metadata["range"] = range
    if choices is not None:
        metadata["choices"] = tuple(choices)
    if registry is not None:
        metadata["registry"] = registry
    if isinstance(default, list | tuple):
        return dataclasses.field(default_factory=lambda: tuple(default), metadata=metadata)
    return dataclasses.field(default=default, metadata=metadata)


def component(default: str, help: str, kind: str = "recognizer", *,
              needs: tuple[str, ...] = ()) -> Any:
    """A swappable part: a registered name plus its parameters (`[embedder]` in TOML).

    `needs` lists methods the chosen class must have (e.g. an embedder's `transform`).
    """
    metadata = {"help": help, "section": "components", "component": kind, "needs": needs}
    return dataclasses.field(default_factory=lambda: Component(kind, default),
                             metadata=metadata)


def component_list(default: tuple[str, ...], help: str, kind: str = "recognizer", *,
                   needs: tuple[str, ...] = ()) -> Any:
    """Several registered names, each run with its own defaults (e.g. baselines); each
    must have the methods in `needs`."""
    metadata = {"help": help, "section": "components", "registry": kind, "needs": needs}
    return dataclasses.field(default_factory=lambda: tuple(default), metadata=metadata)


def protocol_list(default: tuple[str, ...], help: str, scenario: str) -> Any:
    """The evaluation protocols a run does, by their registered names under `scenario`
    (`scenarios.protocols`), in the order they report."""
    metadata = {"help": help, "section": "protocol", "protocols": scenario}
    return dataclasses.field(default_factory=lambda: tuple(default), metadata=metadata)


@dataclass(frozen=True)
class FieldDoc:
    """Everything a user is told about one field."""

    name: str
    section: str
    type_name: str
    default: Any
    help: str
    choices: tuple | None
    range: Range | None
    component: str | None  # the registry kind of a component field

    def constraint(self) -> str:
        """`≥ 1`, `one of: a, b`, `a registered recognizer` — what a value must be."""
        if self.component:
            return f"a registered {self.component}"
        if self.choices is not None:
            return "one of: " + ", ".join(map(str, self.choices))
        return str(self.range) if self.range is not None else ""


def field_choices(cls: type, name: str) -> tuple | None:
    """Allowed values of a field, from `choices`, a `registry` or a `Literal` type."""
    f = {f.name: f for f in dataclasses.fields(cls)}[name]
    if "choices" in f.metadata:
        return tuple(f.metadata["choices"])
    if "protocols" in f.metadata:
        from scenarios.protocols import names

        return tuple(names(f.metadata["protocols"]))
    if "registry" in f.metadata:
        needs = f.metadata.get("needs", ())
        kind = f.metadata["registry"]
        return tuple(fitting_names(kind, needs) if needs else registry(kind).names())
    hint = typing.get_type_hints(cls)[name]
    if typing.get_origin(hint) is tuple:
        hint = typing.get_args(hint)[0]
    if typing.get_origin(hint) is typing.Literal:
        return typing.get_args(hint)
    return None


def type_name(cls: type, name: str) -> str:
    """`int`, `float or blank`, `list of str`, `component` — the type in words."""
    hint = typing.get_type_hints(cls)[name]
    args = typing.get_args(hint)
    blank = ""
    if typing.get_origin(hint) in (typing.Union, types.UnionType) and type(None) in args:
        hint, blank = next(a for a in args if a is not type(None)), " or blank"
    if hint is Component:
        return "component"
    if typing.get_origin(hint) is tuple:
        item = typing.get_args(hint)[0] if typing.get_args(hint) else str
        item_name = "str" if typing.get_origin(item) is typing.Literal else item.__name__
        return f"list of {item_name}" + blank
    if typing.get_origin(hint) is typing.Literal:
        return "choice" + blank
    return getattr(hint, "__name__", str(hint)) + blank


def describe(cls: type) -> list[FieldDoc]:
    """Every field of a config class, in section order, then declaration order."""
    docs = []
    for f in dataclasses.fields(cls):
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
        docs.append(FieldDoc(
            name=f.name, section=f.metadata.get("section", "protocol"),
            type_name=type_name(cls, f.name),
            default=default.name if isinstance(default, Component) else default,
            help=f.metadata.get("help", ""),
            choices=None if "component" in f.metadata else field_choices(cls, f.name),
            range=f.metadata.get("range"), component=f.metadata.get("component")))
    order = {s: i for i, s in enumerate(SECTIONS)}
    return sorted(docs, key=lambda d: order.get(d.section, len(SECTIONS)))
