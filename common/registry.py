"""Lazy registries of `"module:attribute"` strings.

A registry lists names without importing anything, so `hri list` still works when one
backend's import fails; it then reports why instead of crashing.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterator
from typing import Generic, TypeVar

from common.errors import UserError, choices_message

T = TypeVar("T")


class Registry(Generic[T]):
    """Maps names to `"module:attr"` targets and imports a target only when asked."""

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self._targets: dict[str, str] = {}

    def register(self, name: str, target: str) -> None:
        if ":" not in target:
            raise ValueError(f"{self.kind} target must be 'module:attr', got {target!r}")
        self._targets[name] = target

    def names(self) -> list[str]:
        return sorted(self._targets)

    def __contains__(self, name: object) -> bool:
        return name in self._targets

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def target(self, name: str) -> str:
        if name not in self._targets:
            raise UserError(choices_message(self.kind, name, self.names()))
        return self._targets[name]

    def load(self, name: str) -> T:
        """Import and return the registered object; unknown names raise `UserError`."""
        module_name, attr = self.target(name).split(":", 1)
        module = importlib.import_module(module_name)
        return getattr(module, attr)

    def status(self) -> dict[str, str | None]:
        """Name → None if it imports, else the import error's one-line reason."""
        out: dict[str, str | None] = {}
        for name in self.names():
            try:
                self.load(name)
                out[name] = None
            except Exception as exc:
                out[name] = f"{type(exc).__name__}: {exc}"
        return out

