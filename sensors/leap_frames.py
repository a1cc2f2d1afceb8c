"""The Leap frame as the pipeline holds it: hands, fingers' joints, the interaction box.

Its own module so that the reader (`sensors.leap`) and the writer (`sensors.leap_json`)
both build on it without importing each other.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: how close to a face of the box a clamped coordinate is (writers round to 0.01 mm)
CLAMP_TOLERANCE_MM = 0.01


@dataclass(frozen=True)
class InteractionBox:
    """A frame's `interactionBox`: centre and size (mm) of the box the service maps
    hands into."""

    center: np.ndarray
    size: np.ndarray

    def clamped(self, points: np.ndarray) -> np.ndarray:
        """Which of `points[..., 3]` lie on the box's surface — inside it on every axis
        and on a face on at least one — as a clamping recorder leaves them."""
        offset = np.abs(points - self.center)
        half = self.size / 2
        inside = np.all(offset <= half + CLAMP_TOLERANCE_MM, axis=-1)
        return inside & np.any(np.abs(offset - half) <= CLAMP_TOLERANCE_MM, axis=-1)


@dataclass(frozen=True)
class LeapFinger:
    """One pointable: `joints` is `float[5, 3]` in `JOINT_FIELDS` order (base → tip), mm.

    From a service 2.0 frame, carp equals mcp and btip is derived from `tipPosition`
    (see the module doc). `clamped` (`bool[5]`, or None when no joint is) marks joints
    found on the surface of the frame's interaction box: their true place is unknown.
    """

    type: int
    joints: np.ndarray
    clamped: np.ndarray | None = None


@dataclass(frozen=True)
class LeapHand:
    """A tracked hand; `fingers` maps finger type (0 thumb … 4 pinky) to its joints.

    A finger the device lost (occluded) is simply absent from `fingers`.
    """

    id: int
    handedness: str  # "left" or "right", the Leap "type" field
    palm_position: np.ndarray
    palm_normal: np.ndarray
    direction: np.ndarray
    fingers: dict[int, LeapFinger] = field(default_factory=dict)


@dataclass(frozen=True)
class LeapFrame:
    """One tracking frame; `hands` is empty when no hand is in view."""

    id: int
    timestamp: int  # microseconds, device clock
    hands: tuple[LeapHand, ...] = ()
    box: InteractionBox | None = None  # the frame's interactionBox, when it has one


@dataclass(frozen=True)
class LeapRecording:
    """A recording read whole: its frames, every message after the version line as
    recorded (frames and events, for a replay), the version message, events skipped."""

    frames: list[LeapFrame]
    messages: list[dict]
    version: dict
    events: int
