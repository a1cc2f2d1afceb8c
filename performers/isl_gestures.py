"""The 20 dynamic Indian Sign Language gestures the synthetic signer performs.

Each gesture moves the hands from an initial to a final position along a path in the
signer's frontal plane, the plane the camera sees. Paths are waypoints in metres relative
to the middle of the chest (`lateral` + = the signer's left = the image's right, `up` + =
up); a hand without a path rests at its side. The first eight are the paper's Fig. 1
(Shoot, River, Recover, Quiet Down, Miss, Meet, Heap, Go), as their dictionary forms move
the hands; the other twelve are chosen so that, like a real vocabulary, some share
directions with others (one hand or two, straight or oscillating, arcs) — the
orientation histogram has to tell them apart by how the motion's directions mix.
`docs/isl-act.md` has the full table.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from common.errors import UserError, choices_message

Path = tuple[tuple[float, float], ...]

R_HOME = (-0.12, 0.0)  # right hand in front of the right chest
L_HOME = (0.12, 0.0)


@dataclass(frozen=True)
class Gesture:
    """One sign: a path per moving hand (None = that hand rests) and a one-line meaning."""

    name: str
    meaning: str
    right: Path | None
    left: Path | None = None
    paper: bool = False
    shape: str = "open"  # right hand shape: "open", or a pose of the signer ("point", "fist")

    def hands(self) -> dict[str, Path]:
        return {side: path for side, path in (("right", self.right), ("left", self.left))
                if path is not None}


def _line(*points: tuple[float, float]) -> Path:
    return tuple((float(a), float(b)) for a, b in points)


def _mirror(path: Path) -> Path:
    """The same path for the other hand (lateral flipped): two-handed symmetric signs."""
    return tuple((-a, b) for a, b in path)


def _arc(centre: tuple[float, float], radius: float, start_deg: float, end_deg: float,
         n: int = 16) -> Path:
    angles = np.radians(np.linspace(start_deg, end_deg, n))
    return tuple((centre[0] + radius * float(np.cos(a)), centre[1] + radius * float(np.sin(a)))
                 for a in angles)


def _wave(start: tuple[float, float], end: tuple[float, float], cycles: int, depth: float,
          n: int = 24) -> Path:
    """Straight from start to end with `cycles` sideways oscillations of `depth` metres."""
    s = np.linspace(0.0, 1.0, n)
    a = np.array(start) + np.outer(s, np.subtract(end, start))
    direction = np.subtract(end, start) / np.linalg.norm(np.subtract(end, start))
    normal = np.array([-direction[1], direction[0]])
    a += np.outer(depth * np.sin(2 * np.pi * cycles * s), normal)
    return tuple((float(x), float(y)) for x, y in a)


def _shuttle(a: tuple[float, float], b: tuple[float, float], times: int) -> Path:
    """Back and forth between a and b, `times` strokes, ending at b."""
    return _line(*([a, b] * times))


GESTURES: tuple[Gesture, ...] = (
    # -- the paper's eight (Fig. 1) -------------------------------------------------------
    Gesture("shoot", "index finger flicks up like a gun's recoil",
            _line((-0.12, -0.05), (-0.12, 0.17)), paper=True, shape="point"),
    Gesture("river", "flat hand flows across the body in waves",
            _wave((-0.2, -0.05), (0.12, -0.05), cycles=2, depth=0.04), paper=True),
    Gesture("recover", "both hands rise from the waist and open outward",
            _line((-0.06, -0.2), (-0.2, 0.06)), _mirror(_line((-0.06, -0.2), (-0.2, 0.06))),
            paper=True),
    Gesture("quiet_down", "both palms press down from chest to waist",
            _line((-0.12, 0.08), (-0.12, -0.2)), _mirror(_line((-0.12, 0.08), (-0.12, -0.2))),
            paper=True),
    Gesture("miss", "hand swipes down past the body, shoulder to opposite hip",
            _line((-0.2, 0.12), (0.06, -0.16)), paper=True),
    Gesture("meet", "both index fingers come together from the sides",
            _line((-0.25, 0.0), (-0.05, 0.0)), _mirror(_line((-0.25, 0.0), (-0.05, 0.0))),
            paper=True, shape="point"),
    Gesture("heap", "both hands circle as if piling things up",
            _arc((-0.1, -0.02), 0.08, 0, 360, 24), _mirror(_arc((-0.1, -0.02), 0.08, 0, 360, 24)),
            paper=True),
    Gesture("go", "hand pushes away to the side",
            _line((-0.05, 0.0), (-0.3, -0.03)), paper=True),
    # -- twelve more -----------------------------------------------------------------------
    Gesture("below", "both hands sink and spread apart",
            _line((-0.06, 0.06), (-0.2, -0.18)), _mirror(_line((-0.06, 0.06), (-0.2, -0.18)))),
    Gesture("hello", "hand rises to the side of the head",
            _line((-0.04, -0.12), (-0.24, 0.15))),
    Gesture("above", "hand rises across the body to the opposite shoulder",
            _line((-0.22, -0.12), (0.02, 0.14))),
    Gesture("drop", "hand falls away to the side",
            _line((-0.02, 0.1), (-0.24, -0.14))),
    Gesture("sweep", "hand sweeps straight across at waist height",
            _line((-0.24, -0.12), (0.08, -0.12))),
    Gesture("knock", "fist knocks up and down three times",
            _shuttle((-0.12, 0.08), (-0.12, -0.06), 3), shape="fist"),
    Gesture("wipe", "hand wipes a window diagonally back and forth",
            _shuttle((-0.2, -0.08), (-0.04, 0.08), 3)),
    Gesture("rainbow", "hand draws an arch over the top, from its side across",
            _arc((-0.08, -0.06), 0.13, 180, 0)),
    Gesture("bowl", "hand draws a bowl underneath, from across back to its side",
            _arc((-0.08, 0.04), 0.13, 0, -180)),
    Gesture("stairs", "hand walks down a staircase across the body",
            _line((-0.22, 0.12), (-0.13, 0.12), (-0.13, 0.03), (-0.04, 0.03), (-0.04, -0.06),
                  (0.05, -0.06), (0.05, -0.15))),
    Gesture("climb", "hand climbs a staircase out to the side",
            _line((0.02, -0.14), (-0.07, -0.14), (-0.07, -0.05), (-0.16, -0.05), (-0.16, 0.04),
                  (-0.25, 0.04), (-0.25, 0.13))),
    Gesture("swap", "hands trade places, one falling across, the other rising",
            _line((-0.2, 0.1), (-0.04, -0.08)), _line((0.2, -0.1), (0.04, 0.08))),
)

NAMES: tuple[str, ...] = tuple(g.name for g in GESTURES)
PAPER_GESTURES: tuple[str, ...] = tuple(g.name for g in GESTURES if g.paper)


def gesture(name: str) -> Gesture:
    """The gesture called `name` (unknown names raise `UserError` listing the 20)."""
    for g in GESTURES:
        if g.name == name:
            return g
    raise UserError(choices_message("gesture", name, NAMES))


def sample_path(path: Path, phase: np.ndarray) -> np.ndarray:
    """Points along `path` at `phase` ∈ [0, 1] of its length (constant speed along it)."""
    points = np.asarray(path, dtype=float)
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)]) / max(seg.sum(), 1e-9)
    return np.stack([np.interp(phase, s, points[:, k]) for k in range(2)], axis=1)
