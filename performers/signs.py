"""The paper's 16 Iranian signs, each written as Stokoe's four parameters.

A sign is a handshape (flexion of thumb, index, middle, ring, little: 0 straight … 1
bent), a palm orientation (where the fingers point and where the palm faces), a location
(the wrist relative to the right shoulder, in arm lengths, body frame x forward, y left,
z up) and a movement: `static` (held), a simple motion (`path`: a straight move, optionally
changing handshape) or a periodic one (`circle`, `shake`, `twist`, `flex`). The real ISL
forms are not in the paper; these follow its hints (Orange: thumb and index closed, the
hand circling in the x–y plane; Black: a unique hand movement) and make the set separable
from what a 3-finger glove sees, with a few deliberately close pairs (Red/Pink,
Bye/Purple, Green/Blue, True/False) so the task is not trivial.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
from scipy.spatial.transform import Rotation

HANDSHAPES: dict[str, tuple[float, float, float, float, float]] = {
    "open": (0.1, 0.0, 0.0, 0.0, 0.0),
    "fist": (0.5, 1.0, 1.0, 1.0, 1.0),
    "point": (0.8, 0.0, 1.0, 1.0, 1.0),
    "vee": (0.8, 0.0, 0.0, 1.0, 1.0),
    "ring": (0.75, 0.8, 0.1, 0.1, 0.1),  # thumb and index closed (Orange)
    "thumb": (0.0, 1.0, 1.0, 1.0, 1.0),
    "claw": (0.4, 0.5, 0.5, 0.5, 0.5),
}

# (finger direction, palm normal) in the body frame
PALMS: dict[str, tuple[tuple[float, float, float], tuple[float, float, float]]] = {
    "up-forward": ((0, 0, 1), (1, 0, 0)),
    "up-left": ((0, 0, 1), (0, 1, 0)),
    "up-back": ((0, 0, 1), (-1, 0, 0)),
    "forward-down": ((1, 0, 0), (0, 0, -1)),
    "forward-left": ((1, 0, 0), (0, 1, 0)),
    "left-down": ((0, 1, 0), (0, 0, -1)),
    "left-back": ((0, 1, 0), (-1, 0, 0)),
    "down-left": ((0, 0, -1), (0, 1, 0)),  # the arm hanging at rest
}

LOCATIONS: dict[str, tuple[float, float, float]] = {
    "forehead": (0.3, 0.35, 0.42),
    "chin": (0.32, 0.36, 0.2),
    "cheek": (0.3, 0.18, 0.25),
    "chest": (0.4, 0.3, -0.3),
    "neutral": (0.6, 0.1, -0.15),
    "high": (0.55, -0.05, 0.1),
    "shoulder": (0.45, -0.05, 0.0),
}
#: the relaxed arm between signs
REST_LOCATION, REST_PALM, REST_HANDSHAPE = (0.08, 0.02, -0.93), "down-left", (0.2,) * 5

MOVEMENTS = ("static", "path", "circle", "shake", "twist", "flex")


@dataclass(frozen=True)
class Sign:
    """One sign by Stokoe's parameters; `vector` is a path delta, circle plane normal,
    shake direction or twist axis (body frame), `size` its amplitude (arm lengths or
    degrees for a twist), `cycles` the periods of a periodic movement."""

    name: str
    handshape: str
    palm: str
    location: str
    movement: str
    vector: tuple[float, float, float] = (0.0, 0.0, 0.0)
    size: float = 0.0
    cycles: float = 0.0
    end_handshape: str | None = None
    duration: float = 1.4

    @property
    def category(self) -> str:
        if self.movement == "static":
            return "static"
        return "simple" if self.movement == "path" else "periodic"


SIGNS: tuple[Sign, ...] = (
    Sign("Hi", "open", "up-forward", "forehead", "path", (0.2, -0.3, 0.0), 1.0, duration=1.1),
    Sign("Bye", "open", "up-forward", "high", "shake", (0, 1, 0), 0.12, 3, duration=1.6),
    Sign("True", "point", "up-left", "chin", "static", duration=1.0),
    Sign("False", "point", "up-left", "chin", "shake", (0, 1, 0), 0.08, 2, duration=1.3),
    Sign("Yes", "fist", "forward-down", "neutral", "twist", (0, 1, 0), 30, 2, duration=1.3),
    Sign("No", "point", "up-forward", "neutral", "twist", (0, 0, 1), 35, 3, duration=1.5),
    Sign("Resign", "open", "forward-down", "chest", "path", (0.1, 0, -0.25), 1.0, 0, "fist",
         duration=1.3),
    Sign("Back", "thumb", "up-left", "shoulder", "path", (-0.3, 0, 0.2), 1.0, duration=1.1),
    Sign("Black", "point", "left-down", "forehead", "path", (0, 0.25, 0), 1.0, duration=1.2),
    Sign("Red", "point", "up-back", "chin", "path", (0, 0, -0.15), 1.0, duration=1.1),
    Sign("Green", "vee", "up-forward", "neutral", "twist", (0, 0, 1), 40, 2, duration=1.4),
    Sign("Brown", "claw", "up-left", "cheek", "circle", (1, 0, 0), 0.08, 2, duration=1.5),
    Sign("Blue", "open", "up-forward", "neutral", "twist", (0, 0, 1), 40, 2, duration=1.4),
    Sign("Pink", "vee", "up-back", "chin", "path", (0, 0, -0.15), 1.0, duration=1.1),
    Sign("Orange", "ring", "up-forward", "neutral", "circle", (0, 0, 1), 0.1, 2, duration=1.6),
    Sign("Purple", "claw", "forward-down", "high", "shake", (0, 1, 0), 0.1, 3, duration=1.6),
)
SIGN_NAMES = tuple(s.name for s in SIGNS)


def sign(name: str) -> Sign:
    for s in SIGNS:
        if s.name.lower() == name.lower():
            return s
    raise KeyError(name)


@cache
def palm_rotation(palm: str) -> Rotation:
    """Hand rotation (body frame) whose fingers (+x of the hand) and palm normal (−z of the
    hand) point as named; the hand's own frame: x along the fingers, z out of the back.
    Made once per palm: every take's every frame starts from one (a single rotation
    cannot be changed in place)."""
    fingers, normal = (np.asarray(v, float) for v in PALMS[palm])
    back = -normal
    side = np.cross(back, fingers)
    return Rotation.from_matrix(np.stack([fingers, side, back], axis=1))


def repeated(rotation: Rotation, n: int) -> Rotation:
    """`n` copies of one rotation, bit for bit `Rotation.concatenate([rotation] * n)` at a
    tenth of its cost (that concatenation reads each copy's quaternion in turn)."""
    return Rotation.concatenate([rotation])[np.zeros(n, dtype=int)]


def _smoothstep(u: np.ndarray) -> np.ndarray:
    return u * u * (3 - 2 * u)


def sign_trajectory(s: Sign, u: np.ndarray, amplitude: float = 1.0
                    ) -> tuple[np.ndarray, Rotation, np.ndarray]:
    """Wrist location (arm lengths, rel. shoulder), hand rotation and flexions at phase `u`.

    `u` runs 0..1 over the sign (already time-warped by the performer); `amplitude` scales
    the movement (a performer's bigger or smaller signing).
    """
    u = np.clip(np.asarray(u, float), 0, 1)
    start = np.asarray(LOCATIONS[s.location], float)
    location = np.repeat(start[None], len(u), axis=0)
    rotation = repeated(palm_rotation(s.palm), len(u))
    shape = np.asarray(HANDSHAPES[s.handshape], float)
    flexion = np.repeat(shape[None], len(u), axis=0)
    vec = np.asarray(s.vector, float)
    phase = 2 * np.pi * s.cycles * u
    envelope = np.sin(np.pi * u) ** 0.5  # periodic movements ease in and out
    if s.movement == "path":
        location = location + amplitude * _smoothstep(u)[:, None] * vec
    elif s.movement == "circle":
        a, b = _plane_axes(vec)
        radius = amplitude * s.size
        location = location + radius * (np.cos(phase)[:, None] * a + np.sin(phase)[:, None] * b
                                         - a)
    elif s.movement == "shake":
        location = location + (amplitude * s.size * envelope * np.sin(phase))[:, None] * vec
    elif s.movement == "twist":
        angle = np.deg2rad(amplitude * s.size) * envelope * np.sin(phase)
        rotation = Rotation.from_rotvec(angle[:, None] * vec) * rotation
    elif s.movement == "flex":
        mix = 0.5 - 0.5 * np.cos(phase)
        end = np.asarray(HANDSHAPES[s.end_handshape or "fist"], float)
        flexion = flexion + mix[:, None] * (end - shape)
    if s.end_handshape and s.movement != "flex":
        end = np.asarray(HANDSHAPES[s.end_handshape], float)
        flexion = flexion + _smoothstep(u)[:, None] * (end - shape)
    return location, rotation, flexion


def _plane_axes(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    normal = normal / np.linalg.norm(normal)
    helper = np.array([1.0, 0, 0]) if abs(normal[0]) < 0.9 else np.array([0, 1.0, 0])
    a = np.cross(normal, helper)
    a /= np.linalg.norm(a)
    return a, np.cross(normal, a)
