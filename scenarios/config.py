"""Frozen config dataclasses built from defaults, presets, TOML files and `key=value` flags.

Every scenario's config is a frozen dataclass whose every field has a default that runs,
declared with `scenarios.fields.setting` / `component` (help, section, range, choices).
This module validates user input at the edge: an unknown field, a wrong type, a value
outside its range or choices, an unknown component or component parameter raises
`UserError` naming the field (and the file or preset it came from).

Values are a flat mapping: `embedder = "raw-1nn"` names a component and
`embedder.batch_size = 64` sets one of its parameters; TOML tables (`[embedder]` with
`name = ...`) are flattened to the same keys.
"""

from __future__ import annotations

import dataclasses
import tomllib
import types
import typing
from pathlib import Path
from typing import Any, TypeVar

from common.errors import UserError
from common.params import coerce
from scenarios.components import Component, make_component
from scenarios.fields import field_choices

C = TypeVar("C")


def flatten(values: dict[str, Any], aliases: dict[str, str] | None = None) -> dict[str, Any]:
    """Nested tables → dotted keys (`{"embedder": {"name": "x"}}` → `embedder = "x"`);
    dashes → underscores; old flat names → their place (`aliases`; an alias to `""` is a
    retired field, dropped, so configs recorded before it was retired still load)."""
    out: dict[str, Any] = {}
    for raw, value in values.items():
        key = raw.replace("-", "_")
        if isinstance(value, dict):
            for sub, inner in value.items():
                sub = sub.replace("-", "_")
                out[key if sub == "name" else f"{key}.{sub}"] = inner
        else:
            target = (aliases or {}).get(key, key)
            if target:
                out[target] = value
    return out


def merge(base: dict[str, Any], layer: dict[str, Any],
          default_names: dict[str, str] | None = None) -> dict[str, Any]:
    """`layer` over `base`; naming another component drops the parameters `base` set for
    the old one (they belong to a different class). `default_names` gives each component
    field's default, the name in force when `base` names none."""
    out = dict(base)
    for key, value in layer.items():
        if "." not in key:
            current = base.get(key, (default_names or {}).get(key))
            if current is not None and current != value:
                out = {k: v for k, v in out.items()
                       if not (k.startswith(key + ".") and k not in layer)}
        out[key] = value
    return out


def component_defaults(cls: type) -> dict[str, str]:
    """Component field → the name it has when nothing sets it."""
    return {f.name: f.default_factory().name for f in dataclasses.fields(cls)
            if "component" in f.metadata}


def build_config(cls: type[C], values: dict[str, Any], where: str = "",
                 aliases: dict[str, str] | None = None) -> C:
    """Make a `cls` from defaults updated by `values`, validating every given value.

    `where` (e.g. a file name) prefixes messages so the user knows what to fix.
    """
    prefix = f"{where}: " if where else ""
    values = flatten(values, aliases)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    clean: dict[str, Any] = {}
    params: dict[str, dict[str, Any]] = {}
    try:
        for key, value in values.items():
            name, _, param = key.partition(".")
            if name not in fields:
                raise UserError(f"unknown field {key!r} (fields: {', '.join(sorted(fields))})")
            if param:
                if "component" not in fields[name].metadata:
                    raise UserError(f"field {name!r} has no parameters (got {key!r})")
                params.setdefault(name, {})[param] = value
            elif "component" in fields[name].metadata:
                clean[name] = value.name if isinstance(value, Component) else str(value)
            else:
                clean[name] = _checked(cls, fields[name], value)
        for name, f in fields.items():
            if "component" in f.metadata and (name in clean or name in params):
                default = f.default_factory()
                clean[name] = make_component(
                    f.metadata["component"], clean.get(name, default.name),
                    params.get(name, {}), name, f.metadata.get("needs", ()))
        return cls(**clean)
    except UserError as exc:
        raise UserError(f"{prefix}{exc}") from None


def _checked(cls: type, f: dataclasses.Field, value: Any) -> Any:
    coerced = _coerce(cls, f.name, value)
    items = coerced if isinstance(coerced, tuple) else (coerced,)
    choices = field_choices(cls, f.name)
    if "protocols" in f.metadata and not items:
        raise UserError(f"field {f.name!r}: name at least one protocol "
                        f"({', '.join(map(str, choices or ()))})")
    for item in items:
        if choices is not None and item is not None and item not in choices:
            raise UserError(f"field {f.name!r}: {item!r} is not one of "
                            f"{', '.join(map(str, choices))}")
        if "range" in f.metadata and isinstance(item, int | float) \
                and not isinstance(item, bool):
            f.metadata["range"].check(f"field {f.name!r}", item)
    return coerced


def _coerce(cls: type, name: str, value: Any) -> Any:
    hint = typing.get_type_hints(cls)[name]
    label = f"field {name!r}"
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin in (typing.Union, types.UnionType) and type(None) in args:
        if value is None or value == "":
            return None
        hint = next(a for a in args if a is not type(None))
        origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin is tuple:
        if isinstance(value, str):
            value = [v.strip() for v in value.split(",") if v.strip()]
        if not isinstance(value, list | tuple):
            raise UserError(f"{label}: expected a list, got {value!r}")
        item = args[0] if args else str
        return tuple(_scalar(item, v, label) for v in value)
    return _scalar(hint, value, label)


def _scalar(hint: Any, value: Any, label: str) -> Any:
    if typing.get_origin(hint) is typing.Literal:
        hint = type(typing.get_args(hint)[0])
    if hint in (bool, int, float):
        return coerce(hint(), value, label)  # the same rules as component parameters
    if hint is str:
        if not isinstance(value, str | int | float) or isinstance(value, bool):
            raise UserError(f"{label}: expected a string, got {value!r}")
        return str(value)
    return value


def load_toml(path: str | Path) -> dict[str, Any]:
    path = Path(path)
    try:
        with path.open("rb") as fh:
            data = tomllib.load(fh)
    except FileNotFoundError:
        raise UserError(f"config file {str(path)!r} does not exist") from None
    except tomllib.TOMLDecodeError as exc:
        raise UserError(f"{path}: not valid TOML ({exc})") from None
    # a config saved by a run directory may nest the fields under [config]
    return dict(data.get("config", data))


def config_to_dict(config: Any) -> dict[str, Any]:
    """Plain values: lists for tuples, `{"name": ..., **every parameter}` for components
    (so results.json says exactly what ran, and `build_config` reads it back)."""
    out: dict[str, Any] = {}
    for f in dataclasses.fields(config):
        value = getattr(config, f.name)
        if isinstance(value, Component):
            value = value.record()
        elif isinstance(value, tuple):
            value = list(value)
        out[f.name] = value
    return out


def to_toml(config: Any) -> str:
    """The full, resolved config as TOML: fields first, then one table per component."""
    lines, tables = [], []
    for name, value in config_to_dict(config).items():
        if isinstance(value, dict):
            tables.append(f"\n[{name}]")
            tables += [f"{k} = {_toml_value(v)}" for k, v in value.items() if v is not None]
        elif value is not None:  # TOML has no null; an absent optional field means None
            lines.append(f"{name} = {_toml_value(value)}")
    return "\n".join(lines + tables) + "\n"


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return repr(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    text = str(value).replace("\\", "\\\\").replace('"', '\\"')
    return f'"{text}"'
