"""Component specs: a registered name plus its parameters, resolved through the registries.

A scenario never constructs its models by hand: its config holds `Component`s
(`embedder = "triplet-cnn"` with `[embedder] learning_rate = 0.001`), and `build()` makes
the estimator from the registry entry. Parameter defaults therefore live once, in the
component's `__init__`; `common.params.check_params` refuses unknown parameters, converts
command-line strings to the type of the default and checks the class's `param_ranges`.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Any

from common.errors import UserError, choices_message
from common.params import build, check_params, init_defaults
from common.registry import Registry

REGISTRIES = {
    "recognizer": "recognizers:REGISTRY",
    "engine": "engines:REGISTRY",
    "robot": "robots:REGISTRY",
    "executor": "executors:REGISTRY",
    "agent": "scenarios.rps_match.agents:REGISTRY",
    "responder": "scenarios.rps_match.responders:REGISTRY",
    "protocol": "scenarios.protocols:REGISTRY",  # names SCENARIO/NAME
}
"""Registry kind → where its `Registry` lives (imported only when a field needs it)."""


CONTEXT = ("seed",)
"""Parameters a scenario passes to `build` from its own config unless the user set them."""


def registry(kind: str) -> Registry:
    module, attr = REGISTRIES[kind].split(":")
    return getattr(importlib.import_module(module), attr)


@dataclass(frozen=True)
class Component:
    """`name` from the `kind` registry, with the parameters the user set (`params`)."""

    kind: str
    name: str
    params: tuple[tuple[str, Any], ...] = ()

    @property
    def cls(self) -> type:
        return registry(self.kind).load(self.name)

    def param_dict(self) -> dict[str, Any]:
        return dict(self.params)

    def resolved_params(self) -> dict[str, Any]:
        """Every parameter: the class's defaults updated by the ones set here — except the
        run's context (`CONTEXT`, e.g. `seed`), which `build` fills from the config."""
        defaults = {k: v for k, v in init_defaults(self.cls).items() if k not in CONTEXT}
        return {**defaults, **self.param_dict()}

    def record(self) -> dict[str, Any]:
        """`{"name": ..., **every parameter}` as results.json and config.toml hold it (a
        parameter that holds an estimator is a component of its own and left out)."""
        plain = {k: list(v) if isinstance(v, tuple) else v
                 for k, v in self.resolved_params().items()
                 if isinstance(v, bool | int | float | str | list | tuple)}
        return {"name": self.name, **plain}

    def build(self, **context: Any) -> Any:
        """A new, unfitted instance; `context` (e.g. `seed`) fills parameters the class has
        and the user did not set."""
        params = self.param_dict()
        known = init_defaults(self.cls)
        extra = {k: v for k, v in context.items() if k in known and k not in params}
        return build(self.cls, {**params, **extra}, self.name)


def make_component(kind: str, name: str, params: dict[str, Any], label: str,
                   needs: tuple[str, ...] = ()) -> Component:
    """A validated `Component`: the name is registered, has `needs`, params check out."""
    reg = registry(kind)
    if name not in reg:
        raise UserError(f"field {label!r}: " + choices_message(kind, name, reg.names()))
    try:
        cls = reg.load(name)
    except UserError:
        raise
    except Exception as exc:  # a plugin that fails to import
        raise UserError(f"field {label!r}: {kind} {name!r} does not import "
                        f"({type(exc).__name__}: {exc})") from None
    missing = [m for m in needs if not callable(getattr(cls, m, None))]
    if missing:
        raise UserError(f"field {label!r}: {kind} {name!r} has no {', '.join(missing)} "
                        f"(choices: {', '.join(fitting_names(kind, needs))})")
    clean = check_params(cls, params, label)
    defaults = init_defaults(cls)
    # a value equal to the default is the default: equal configs compare equal, however
    # they were written (a run's config.toml spells every parameter out)
    kept = {k: v for k, v in clean.items() if k not in defaults or not _same(v, defaults[k])}
    return Component(kind, name, tuple(sorted(kept.items())))


def _same(a: Any, b: Any) -> bool:
    return type(a) is type(b) and a == b


def fitting_names(kind: str, needs: tuple[str, ...] = ()) -> list[str]:
    """Registered names of `kind` whose class imports and has every method in `needs` —
    what a component field can be set to (a plugin that does not import is not offered)."""
    reg = registry(kind)
    out = []
    for name in reg.names():
        try:
            cls = reg.load(name)
        except Exception:  # reported by `hri list`; here it is simply not a choice
            continue
        if all(callable(getattr(cls, m, None)) for m in needs):
            out.append(name)
    return out
