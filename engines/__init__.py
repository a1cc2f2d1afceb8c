"""Physics engines behind one small protocol (`engines.base.Engine`).

`make_engine("mujoco" | "pybullet")` imports only the backend asked for, so a broken
backend never stops the other from working; `REGISTRY.status()` says why one fails.
"""

from __future__ import annotations

from common.registry import Registry
from engines.base import TIMESTEP, Engine, Scene

REGISTRY: Registry = Registry("engine")
REGISTRY.register("mujoco", "engines.mujoco_engine:MujocoEngine")
REGISTRY.register("pybullet", "engines.pybullet_engine:PybulletEngine")


def make_engine(name: str) -> Engine:
    """A new, empty engine; `load(robot)` it next. Unknown names raise `UserError`."""
    return REGISTRY.load(name)()


def names() -> list[str]:
    return REGISTRY.names()


__all__ = ["REGISTRY", "TIMESTEP", "Engine", "Scene", "make_engine", "names"]
