"""Our writer of Leap WebSocket JSON v6 (`sensors.leap` reads it back): `LeapFrame`s → the
messages the 2.1–2.3 service would send, with the field set of the real 2.1+ frame of
leapjs's tests (geometry in `sensors.leap_model`), announcing service `SERVICE_VERSION`.

A recording is encoded whole, since a frame at a time (a few hundred small numpy calls and
a `json.dumps` of nested lists each) the writer was most of `hri data rps`'s time: bone
bases, lengths, velocities and rounding are numpy over every hand and finger at once, each
distinct number is formatted once, and each hand, finger and frame is one `%` of a
template made by `json.dumps` itself. `rounded` rounds as Python's `round` does, so the
text is byte for byte what the frame-at-a-time writer gave (tests/rps_match keeps that
writer as the reference). Motion factors (`r`, `s`, `t`) are sent as "no motion", touch
emulation as "none" and the grasped sphere as a rough function of `grabStrength`: the
pipeline reads none of them.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from itertools import pairwise
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from sensors import leap_model

if TYPE_CHECKING:
    from sensors.leap_frames import InteractionBox, LeapFrame, LeapHand

PROTOCOL_VERSION = 6
SERVICE_VERSION = "2.3.1+33747"
JOINT_FIELDS = ("carpPosition", "mcpPosition", "pipPosition", "dipPosition", "btipPosition")
#: the interaction box both real recordings report
INTERACTION_BOX = {"center": [0.0, 200.0, 0.0], "size": [235.247, 235.247, 147.751]}
_NO_MOTION = {"r": [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "s": 1.0,
              "t": [0.0, 0.0, 0.0]}
_ABSENT = np.zeros((5, 3))  # the joints of a finger a hand lacks (computed on, not written)


def rounded(values: np.ndarray, digits: int) -> np.ndarray:
    """Python's `round(x, digits)` of every element, to the bit. `rint(x·10^d) / 10^d` is
    that number (the float nearest the rounded decimal) unless x·10^d lies within float
    error of a half; those few, and non-finite or huge values, go through `round`.
    Millimetres to 0.01 mm and unit vectors to 0.001 keep a line near 4 kB."""
    values = np.asarray(values, dtype=float)
    scale = 10.0 ** digits
    with np.errstate(over="ignore", invalid="ignore"):
        scaled = values * scale
        out = np.rint(scaled) / scale
        clear = np.abs(scaled - np.floor(scaled) - 0.5) > 1e-6 + 8 * np.spacing(np.abs(scaled))
    doubt = ~(clear & (np.abs(scaled) < 2.0**52))
    if doubt.any():
        out[doubt] = [round(v, digits) for v in values[doubt].tolist()]
    return out


def _box_json(box: InteractionBox) -> dict:
    return {"center": rounded(box.center, 3).tolist(), "size": rounded(box.size, 3).tolist()}


@dataclass(frozen=True)
class _Hands:
    """Every hand of a recording in frame order; `joints[h, kind]` (zeros for a finger the
    hand lacks, `present[h, kind]` False), `order[h]` its kinds 1–4 as listed, −1 padded."""

    palm: np.ndarray
    normal: np.ndarray
    direction: np.ndarray
    right: np.ndarray
    joints: np.ndarray
    present: np.ndarray
    order: np.ndarray


def _hands(frames: list[LeapFrame]) -> _Hands:
    hands = [hand for frame in frames for hand in frame.hands]
    fingers = [hand.fingers for hand in hands]
    listed = [[k for k in f if k] for f in fingers]
    return _Hands(
        np.array([h.palm_position for h in hands], dtype=float).reshape(-1, 3),
        np.array([h.palm_normal for h in hands], dtype=float).reshape(-1, 3),
        np.array([h.direction for h in hands], dtype=float).reshape(-1, 3),
        np.array([h.handedness == "right" for h in hands], dtype=bool),
        np.array([[f[k].joints if k in f else _ABSENT for k in range(5)] for f in fingers],
                 dtype=float).reshape(-1, 5, 5, 3),
        np.array([[k in f for k in range(5)] for f in fingers], dtype=bool).reshape(-1, 5),
        np.array([k + [-1] * (4 - len(k)) for k in listed], dtype=int).reshape(-1, 4))


def _tracking(frames: list[LeapFrame], points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`timeVisible` (s) and velocity (mm/s) of every hand (row h, its palm) and finger
    (row H + 5h + kind, its tip) of `points`: a hand or finger missing from a frame starts
    again when it comes back."""
    n_hands = len(points) // 6
    prev = np.full(len(points), -1)
    first = np.zeros(len(points), dtype=np.int64)
    stamp = np.zeros(len(points), dtype=np.int64)
    seen: dict[tuple[int, int], tuple[int, int]] = {}
    h = 0
    for frame in frames:
        now: dict[tuple[int, int], tuple[int, int]] = {}
        t = frame.timestamp
        for hand in frame.hands:
            rows = [((hand.id, -1), h)]
            rows += [((hand.id, k), n_hands + 5 * h + k) for k in sorted(hand.fingers)]
            for key, row in rows:
                start, before = now.get(key) or seen.get(key) or (t, -1)
                first[row], prev[row], stamp[row] = start, before, t
                now[key] = (start, row)
            h += 1
        seen = now
    dt = (stamp - stamp[prev]) / 1e6
    velocity = np.zeros_like(points)
    moving = ((prev >= 0) & (dt > 0))[:, None]
    np.divide(points - points[prev], dt[:, None], out=velocity, where=moving)
    return (stamp - first) / 1e6, velocity


def _rates(frames: list[LeapFrame]) -> list[float]:
    """`currentFrameRate`: from the gap to the frame before (115 Hz for the first)."""
    gaps = [b.timestamp - a.timestamp for a, b in pairwise(frames)]
    return [115.0][:len(frames)] + [round(1e6 / dt, 3) if dt else 115.0 for dt in gaps]


def _numbers(values: np.ndarray, digits: int) -> np.ndarray:
    """`values` rounded as `rounded`, as JSON text (an object array of str, same shape):
    each distinct number is formatted once, since rounded coordinates repeat a lot (its
    bits tell −0.0 from 0.0)."""
    bits, where = np.unique(rounded(values, digits).view(np.int64).ravel(), return_inverse=True)
    numbers = bits.view(np.float64)
    text = np.array(list(map(float.__repr__, numbers.tolist())), dtype=object)
    odd = ~np.isfinite(numbers)  # NaN, Infinity: JSON's spelling, not Python's
    text[odd] = [json.dumps(v) for v in numbers[odd].tolist()]
    return text[where].reshape(np.shape(values))


def _text(texts: list[str]) -> np.ndarray:
    """Ready JSON texts as the object array `_objects` fills a template from."""
    return np.array(texts, dtype=object).reshape(len(texts))


def _words(values: list) -> np.ndarray:
    """JSON text of ints, bools or strings (of one type: True and 1 are one key here), one
    each, each distinct value written once (an int's JSON is its repr)."""
    text = {v: repr(v) if type(v) is int else json.dumps(v) for v in set(values)}
    return _text([text[v] for v in values])


def _objects(fields: dict[str, object]) -> list[str]:
    """JSON objects, one per row of the arrays among `fields` (text `[n, ...]` that fills
    that shape of the value), the other values alike in every object; as `json.dumps`
    with separators `,` and `:` would write them."""
    skeleton, cells = {}, []
    for key, value in fields.items():
        if isinstance(value, np.ndarray):
            skeleton[key] = np.full(value.shape[1:], "\x01", dtype=object).tolist()
            cells.append(value.reshape(len(value), math.prod(value.shape[1:])))
        else:
            skeleton[key] = value
    text = json.dumps(skeleton, separators=(",", ":")).replace("%", "%%")
    template = text.replace(json.dumps("\x01"), "%s")
    return [template % tuple(row) for row in np.concatenate(cells, axis=1).tolist()]


def _hand_texts(hands: _Hands, seen: np.ndarray, velocity: np.ndarray,
                raw: list[LeapHand]) -> list[str]:
    """Each hand's `hands` entry (rows as `_Hands`; `seen`, `velocity` its palm's)."""
    grab = leap_model.grab_strength(hands.direction, hands.joints, hands.order)
    radius = np.clip(60.0 + 240.0 * np.array([(1.0 - g) ** 4 for g in grab.tolist()]),
                     60.0, 300.0).reshape(len(grab))
    palm = _numbers(hands.palm, 2)
    return _objects({
        "confidence": 1.0, "direction": _numbers(hands.direction, 3),
        "grabStrength": _numbers(grab, 4), "id": _words([h.id for h in raw]),
        "palmNormal": _numbers(hands.normal, 3), "palmPosition": palm,
        "palmVelocity": _numbers(velocity, 2),
        "palmWidth": _numbers(leap_model.palm_width(hands.joints, hands.present), 2),
        "pinchStrength": _numbers(leap_model.pinch_strength(hands.joints, hands.present), 4),
        **_NO_MOTION,
        "sphereCenter": _numbers(hands.palm + (0.9 * radius)[:, None] * hands.normal, 2),
        "sphereRadius": _numbers(radius, 2), "stabilizedPalmPosition": palm,
        "timeVisible": _numbers(seen, 6), "type": _words([h.handedness for h in raw])})


def _pointable_texts(hands: _Hands, tips: np.ndarray, seen: np.ndarray,
                     velocity: np.ndarray, raw: list[LeapHand]) -> list[str]:
    """Each finger's `pointables` entry, hand by hand, thumb first (`tips`, `seen`,
    `velocity` by row 5h + kind)."""
    rows = np.flatnonzero(hands.present.ravel())
    hand, kind = np.divmod(rows, 5)
    joints = hands.joints.reshape(-1, 5, 3)[rows]
    bases = leap_model.bone_bases(joints, hands.direction[hand], hands.normal[hand],
                                  hands.right[hand])
    ids = [h.id for h in raw]
    hand_ids = [ids[h] for h in hand.tolist()]
    tip = _numbers(tips[rows], 2)
    return _objects({
        "bases": _numbers(bases, 3),
        **{name: _numbers(joints[:, j], 2) for j, name in enumerate(JOINT_FIELDS)},
        "direction": _numbers(-bases[:, 2, 2], 3),
        "extended": _words(leap_model.extended(joints).tolist()), "handId": _words(hand_ids),
        "id": _words([i * 10 + k for i, k in zip(hand_ids, kind.tolist(), strict=True)]),
        "length": _numbers(leap_model.finger_length(hands.joints).ravel()[rows], 3),
        "stabilizedTipPosition": tip, "timeVisible": _numbers(seen[rows], 6),
        "tipPosition": tip, "tipVelocity": _numbers(velocity[rows], 2), "tool": False,
        "touchDistance": 1.0, "touchZone": "none", "type": _words(kind.tolist()),
        "width": _text([json.dumps(leap_model.WIDTH_MM[k]) for k in kind.tolist()])})


def leap_lines(frames: list[LeapFrame]) -> list[str]:
    """The messages the service would send for `frames`, as JSON text (no spaces)."""
    hands = _hands(frames)
    raw = [hand for frame in frames for hand in frame.hands]
    tips = leap_model.tip_position(hands.joints).reshape(-1, 3)
    seen, velocity = _tracking(frames, np.concatenate([hands.palm, tips]))
    n = len(raw)
    hand_texts = _hand_texts(hands, seen[:n], velocity[:n], raw)
    finger_texts = _pointable_texts(hands, tips, seen[n:], velocity[n:], raw)
    hand_ends = np.cumsum([0] + [len(frame.hands) for frame in frames])
    finger_ends = np.cumsum([0, *hands.present.sum(axis=1)])[hand_ends]
    box = json.dumps(INTERACTION_BOX, separators=(",", ":"))
    return _objects({
        "currentFrameRate": _text([repr(rate) for rate in _rates(frames)]),  # finite
        "hands": _text([f"[{','.join(hand_texts[a:b])}]" for a, b in pairwise(hand_ends)]),
        "id": _words([frame.id for frame in frames]),
        "interactionBox": _text([box if frame.box is None else json.dumps(
            _box_json(frame.box), separators=(",", ":")) for frame in frames]),
        "pointables": _text([f"[{','.join(finger_texts[a:b])}]"
                             for a, b in pairwise(finger_ends)]),
        **_NO_MOTION, "timestamp": _words([frame.timestamp for frame in frames])})


def frames_to_json(frames: list[LeapFrame]) -> list[dict]:
    """The messages the service would send for `frames`, in order."""
    return [json.loads(line) for line in leap_lines(frames)]


def write_leap(path: str | Path, frames: list[LeapFrame]) -> None:
    """Write the version message and then one JSON frame per line."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", encoding="utf-8") as fh:
        fh.write(json.dumps({"serviceVersion": SERVICE_VERSION, "version": PROTOCOL_VERSION}))
        fh.write("\n")
        for line in leap_lines(frames):
            fh.write(line)
            fh.write("\n")
