"""Frozen config dataclasses: built from TOML, presets and `key=value` overrides.

Every scenario's config is a frozen dataclass whose every field has a default that runs.
This module validates user input at the edge: an unknown field, a wrong type or a value
out of its choices raises `UserError` naming the field (and the file, if one was read).
"""

from __future__ import annotations

import dataclasses
import tomllib
import types
import typing
from pathlib import Path
from typing import Any, TypeVar

from common.errors import UserError

C = TypeVar("C")


def field_choices(cls: type, name: str) -> tuple | None:
    """Allowed values of a field, from `field(metadata={"choices": (...)})` or a Literal."""
    f = {f.name: f for f in dataclasses.fields(cls)}[name]
    if "choices" in f.metadata:
        return tuple(f.metadata["choices"])
    hint = typing.get_type_hints(cls)[name]
    if typing.get_origin(hint) is typing.Literal:
        return typing.get_args(hint)
    return None


def _coerce(cls: type, name: str, value: Any, where: str) -> Any:
    hint = typing.get_type_hints(cls)[name]
    label = f"{where}field {name!r}"
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if origin in (typing.Union, types.UnionType) and type(None) in args:
        if value is None or value == "":
            return None
        hint = next(a for a in args if a is not type(None))
        origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin is typing.Literal:
        hint = type(args[0])
    if origin is tuple:
        if isinstance(value, str):
            value = [v.strip() for v in value.split(",") if v.strip()]
        if not isinstance(value, list | tuple):
            raise UserError(f"{label}: expected a list, got {value!r}")
        item = args[0] if args else str
        return tuple(_scalar(item, v, label) for v in value)
    return _scalar(hint, value, label)


def _scalar(hint: Any, value: Any, label: str) -> Any:
    if hint is bool:
        if isinstance(value, bool):
            return value
        if isinstance(value, str) and value.lower() in ("true", "false", "1", "0", "yes", "no"):
            return value.lower() in ("true", "1", "yes")
        raise UserError(f"{label}: expected true or false, got {value!r}")
    if hint is int:
        if isinstance(value, bool):
            raise UserError(f"{label}: expected an integer, got {value!r}")
        try:
            as_float = float(value)
        except (TypeError, ValueError):
            raise UserError(f"{label}: expected an integer, got {value!r}") from None
        if not as_float.is_integer():
            raise UserError(f"{label}: expected an integer, got {value!r}")
        return int(as_float)
    if hint is float:
        try:
            out = float(value)
        except (TypeError, ValueError):
            raise UserError(f"{label}: expected a number, got {value!r}") from None
        if out != out:
            raise UserError(f"{label}: NaN is not allowed")
        return out
    if hint is str:
        if not isinstance(value, str | int | float):
            raise UserError(f"{label}: expected a string, got {value!r}")
        return str(value)
    return value


def build_config(cls: type[C], values: dict[str, Any], where: str = "") -> C:
    """Make a `cls` from defaults updated by `values`, validating every given field.

    `where` (e.g. a file name) prefixes messages so the user knows what to fix.
    """
    prefix = f"{where}: " if where else ""
    known = {f.name for f in dataclasses.fields(cls)}
    clean: dict[str, Any] = {}
    for raw_name, value in values.items():
        name = raw_name.replace("-", "_")
        if name not in known:
            raise UserError(
                f"{prefix}unknown field {raw_name!r} (fields: {', '.join(sorted(known))})"
            )
        coerced = _coerce(cls, name, value, prefix)
        choices = field_choices(cls, name)
        if choices is not None and coerced is not None and coerced not in choices:
            raise UserError(
                f"{prefix}field {name!r}: {coerced!r} is not one of "
                f"{', '.join(map(str, choices))}"
            )
        clean[name] = coerced
    try:
        config = cls(**clean)
    except UserError as exc:
        raise UserError(f"{prefix}{exc}") from None
    return config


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


def to_toml(config: Any) -> str:
    """The full, resolved config as TOML (flat: every field is a scalar or a list)."""
    lines = []
    for f in dataclasses.fields(config):
        value = getattr(config, f.name)
        if value is None:
            continue  # TOML has no null; an absent optional field means None
        lines.append(f"{f.name} = {_toml_value(value)}")
    return "\n".join(lines) + "\n"


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return repr(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    text = str(value).replace("\\", "\\\\").replace('"', '\\"')
    return f'"{text}"'


def config_to_dict(config: Any) -> dict[str, Any]:
    return {
        f.name: (list(v) if isinstance(v := getattr(config, f.name), tuple) else v)
        for f in dataclasses.fields(config)
    }
