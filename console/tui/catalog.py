"""What the console can offer: scenarios and the engines, robots and recognizers installed.

Importing a scenario may import torch or a physics engine (seconds), so the Home screen
lists names at once and calls `describe` from a worker thread afterwards.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

from common.registry import Registry
from scenarios import Scenario

COMPONENTS = ("engines", "robots", "recognizers")


@dataclass(frozen=True)
class Entry:
    """One scenario as Home lists it; `error` says why it cannot be loaded."""

    name: str
    scenario: Scenario | None = None
    error: str = ""


def describe(registry: Registry[Scenario], name: str) -> Entry:
    try:
        return Entry(name, registry.load(name))
    except Exception as exc:  # shown on Home; the other scenarios still work
        return Entry(name, error=f"{type(exc).__name__}: {exc}")


def component_names(package: str) -> str:
    """`"mujoco, pybullet"` — the names a component package registers, or why none."""
    try:
        module = importlib.import_module(package)
    except Exception as exc:  # reported as the reason
        return f"unavailable ({type(exc).__name__})"
    registry = getattr(module, "REGISTRY", None)
    if isinstance(registry, Registry):
        return ", ".join(registry.names()) or "none registered"
    names = getattr(module, "names", None)
    return ", ".join(names()) if callable(names) else "none registered"
