"""Helpers for the loopback stream tests (a uniquely named module, not `conftest`).

Every wait is bounded (`wait_until`), so a broken stream fails a test instead of hanging.
"""

from __future__ import annotations

import socket
import time
from collections.abc import Callable

import numpy as np

from sensors.leap import LeapFinger, LeapFrame, LeapHand

FAST = {"backoff": 0.02, "backoff_max": 0.1, "poll": 0.02}


def wait_until(condition: Callable[[], bool], timeout: float = 5.0) -> bool:
    deadline = time.perf_counter() + timeout
    while time.perf_counter() < deadline:
        if condition():
            return True
        time.sleep(0.01)
    return condition()


def free_port(kind: int = socket.SOCK_STREAM) -> int:
    with socket.socket(socket.AF_INET, kind) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def leap_frames(n: int, rng: np.random.Generator) -> list[LeapFrame]:
    frames = []
    for i in range(n):
        fingers = {f: LeapFinger(f, rng.normal(size=(5, 3)) * 20) for f in range(5)
                   if not (i % 7 == 0 and f == 4)}  # a pinky lost now and then
        hand = LeapHand(10, "right", rng.normal(size=3) * 50 + [0, 200, 0],
                        np.array([0.0, -1.0, 0.0]), np.array([0.0, 0.0, -1.0]), fingers)
        frames.append(LeapFrame(100 + i, 5_000_000 + 9_000 * i, (hand,) if i % 11 else ()))
    return frames


def same_leap(a: LeapFrame, b: LeapFrame) -> bool:
    """Every field the reader parses is equal."""
    if (a.id, a.timestamp, len(a.hands)) != (b.id, b.timestamp, len(b.hands)):
        return False
    for h, g in zip(a.hands, b.hands, strict=True):
        if (h.id, h.handedness, sorted(h.fingers)) != (g.id, g.handedness, sorted(g.fingers)):
            return False
        if not (np.array_equal(h.palm_position, g.palm_position)
                and np.array_equal(h.palm_normal, g.palm_normal)
                and np.array_equal(h.direction, g.direction)):
            return False
        if not all(np.array_equal(h.fingers[k].joints, g.fingers[k].joints) for k in h.fingers):
            return False
    return True
