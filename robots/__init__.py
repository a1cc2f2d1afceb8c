"""Robots: one description per robot, built for every engine from that one source.

`get_robot(name)` builds a `Robot` (joints with limits, named poses, named cameras);
adding a robot is adding one module with a `build()` and one line in `REGISTRY`.
"""

from __future__ import annotations

import copy
from functools import cache

from common.registry import Registry
from robots.description import Camera, Geom, Joint, Link, Robot, Servo

REGISTRY: Registry = Registry("robot")
REGISTRY.register("rasa", "robots.rasa:build")
REGISTRY.register("hoap2", "robots.hoap2:build")
REGISTRY.register("uhand", "robots.uhand:build")


@cache
def _build(name: str) -> Robot:
    return REGISTRY.load(name)()


def get_robot(name: str) -> Robot:
    """A fresh copy of the named robot (unknown names raise `UserError` with the choices)."""
    return copy.deepcopy(_build(name))


def names() -> list[str]:
    return REGISTRY.names()


__all__ = ["REGISTRY", "Camera", "Geom", "Joint", "Link", "Robot", "Servo", "get_robot", "names"]
