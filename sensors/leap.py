"""Leap Motion tracking frames in the WebSocket JSON format (protocol v6), one frame a line.

The Leap service streams one JSON object per tracking frame over `ws://localhost:6437/v6.json`;
the first message is `{"serviceVersion": "...", "version": 6}`. A recording is those
messages, one per line. Each frame carries `id`, `timestamp` (microseconds of the device
clock), `hands` (palm position / normal / direction in millimetres, `type` "left"/"right")
and `pointables` (one per finger: `handId`, `type` 0 thumb … 4 pinky, and the joint
positions `carpPosition`, `mcpPosition`, `pipPosition`, `dipPosition`, `btipPosition`).
The thumb's metacarpal has zero length (its `carpPosition` equals `mcpPosition`), as the
real service reports it.

Only the fields the pipeline uses are read into `LeapFrame`; the writer emits the other
fields of a real frame too, so a recording looks like what the service sends. Leap
coordinates: millimetres, x right, y up (away from the device), z toward the user.
"""

from __future__ import annotations

import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from common.errors import UserError

PROTOCOL_VERSION = 6
SERVICE_VERSION = "2.3.1+33747"
JOINT_FIELDS = ("carpPosition", "mcpPosition", "pipPosition", "dipPosition", "btipPosition")
HAND_VECTORS = ("palmPosition", "palmNormal", "direction")


@dataclass(frozen=True)
class LeapFinger:
    """One pointable: `joints` is `float[5, 3]` in `JOINT_FIELDS` order (base → tip), mm."""

    type: int
    joints: np.ndarray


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


def _vector(value: object, where: str) -> np.ndarray:
    if not (isinstance(value, list) and len(value) == 3):
        raise UserError(f"{where}: expected a list of 3 numbers, got {value!r}")
    try:
        out = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise UserError(f"{where}: expected a list of 3 numbers, got {value!r}") from None
    if not np.all(np.isfinite(out)):
        raise UserError(f"{where}: NaN or infinite coordinate {value!r}")
    return out


def _require(obj: dict, key: str, where: str) -> object:
    if key not in obj:
        raise UserError(f"{where}: missing field {key!r}")
    return obj[key]


def _integer(obj: dict, key: str, where: str) -> int:
    value = _require(obj, key, where)
    if isinstance(value, bool) or not isinstance(value, int):
        raise UserError(f"{where}: field {key!r} must be an integer, got {value!r}")
    return value


def parse_frame(obj: object, where: str) -> LeapFrame:
    """A decoded JSON frame → `LeapFrame`; `where` (file:line) prefixes every error."""
    if not isinstance(obj, dict):
        raise UserError(f"{where}: a frame must be a JSON object")
    frame_id = _integer(obj, "id", where)
    timestamp = _integer(obj, "timestamp", where)
    hands_raw = _require(obj, "hands", where)
    pointables = _require(obj, "pointables", where)
    if not isinstance(hands_raw, list) or not isinstance(pointables, list):
        raise UserError(f"{where}: fields 'hands' and 'pointables' must be lists")
    fingers: dict[int, dict[int, LeapFinger]] = {}
    for i, p in enumerate(pointables):
        at = f"{where}: pointables[{i}]"
        if not isinstance(p, dict):
            raise UserError(f"{at}: must be an object")
        if p.get("tool", False):
            continue
        kind = _integer(p, "type", at)
        if not 0 <= kind <= 4:
            raise UserError(f"{at}: field 'type' must be 0..4 (thumb..pinky), got {kind}")
        joints = np.stack([_vector(_require(p, k, at), f"{at}.{k}") for k in JOINT_FIELDS])
        fingers.setdefault(_integer(p, "handId", at), {})[kind] = LeapFinger(kind, joints)
    hands = []
    for i, h in enumerate(hands_raw):
        at = f"{where}: hands[{i}]"
        if not isinstance(h, dict):
            raise UserError(f"{at}: must be an object")
        hand_id = _integer(h, "id", at)
        side = _require(h, "type", at)
        if side not in ("left", "right"):
            raise UserError(f"{at}: field 'type' must be 'left' or 'right', got {side!r}")
        palm, normal, direction = (_vector(_require(h, k, at), f"{at}.{k}") for k in HAND_VECTORS)
        hands.append(LeapHand(hand_id, side, palm, normal, direction, fingers.get(hand_id, {})))
    return LeapFrame(frame_id, timestamp, tuple(hands))


def read_leap(path: str | Path) -> list[LeapFrame]:
    """Read a recording: one JSON frame per line; the version message and blank lines skip.

    Frames must have increasing timestamps; any malformed line raises `UserError` naming
    the file, the line number and the field.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise UserError(f"Leap recording {str(path)!r} does not exist") from None
    except UnicodeDecodeError:
        raise UserError(f"{path}: not a UTF-8 text file of JSON frames") from None
    frames: list[LeapFrame] = []
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        where = f"{path}:{number}"
        try:
            obj = json.loads(line)
        except json.JSONDecodeError as exc:
            raise UserError(f"{where}: not valid JSON ({exc.msg})") from None
        if isinstance(obj, dict) and "version" in obj and "hands" not in obj:
            if obj["version"] != PROTOCOL_VERSION:
                raise UserError(f"{where}: field 'version' is {obj['version']!r}, "
                                f"this reader knows protocol {PROTOCOL_VERSION}")
            continue
        frame = parse_frame(obj, where)
        if frames and frame.timestamp <= frames[-1].timestamp:
            raise UserError(f"{where}: field 'timestamp' {frame.timestamp} does not increase")
        frames.append(frame)
    if not frames:
        raise UserError(f"{path}: no tracking frames")
    return frames


def _bases(joints: np.ndarray, palm_normal: np.ndarray) -> list:
    """Per-bone orthonormal bases (x, y, z rows), as the service reports them."""
    out = []
    for a, b in itertools.pairwise(joints):
        z = a - b
        n = np.linalg.norm(z)
        z = z / n if n > 1e-9 else np.array([0.0, 0.0, 1.0])
        x = np.cross(palm_normal, z)
        x = x / (np.linalg.norm(x) or 1.0)
        y = np.cross(z, x)
        out.append([_round(x), _round(y), _round(z)])
    return out


def _round(v: np.ndarray, digits: int = 3) -> list[float]:
    """Millimetres to 0.01 mm and unit vectors to 0.001 keep a line near 3 kB."""
    return [round(float(c), digits) for c in v]


def frame_to_json(frame: LeapFrame) -> dict:
    """`LeapFrame` → the dict the service would send (with the fields we do not read)."""
    hands, pointables = [], []
    for hand in frame.hands:
        palm = _round(hand.palm_position, 2)
        hands.append({
            "confidence": 1.0, "direction": _round(hand.direction), "id": hand.id,
            "palmNormal": _round(hand.palm_normal), "palmPosition": palm,
            "palmVelocity": [0.0, 0.0, 0.0], "stabilizedPalmPosition": palm,
            "timeVisible": 0.0, "type": hand.handedness,
        })
        for kind, finger in sorted(hand.fingers.items()):
            j = finger.joints
            bone = np.linalg.norm(np.diff(j, axis=0), axis=1)
            tip_dir = j[4] - j[3]
            pointables.append({
                "bases": _bases(j, hand.palm_normal),
                **{name: _round(p, 2) for name, p in zip(JOINT_FIELDS, j, strict=True)},
                "direction": _round(tip_dir / (np.linalg.norm(tip_dir) or 1.0)),
                "extended": bool(bone[1:].sum() * 0.9 < np.linalg.norm(j[4] - j[1])),
                "handId": hand.id, "id": hand.id * 10 + kind,
                "length": round(float(bone[1:].sum()), 3), "timeVisible": 0.0,
                "tipPosition": _round(j[4], 2), "tool": False, "type": kind, "width": 18.0,
            })
    return {
        "currentFrameRate": 115.0, "devices": [], "gestures": [], "hands": hands,
        "id": frame.id, "interactionBox": {"center": [0.0, 200.0, 0.0],
                                           "size": [235.0, 235.0, 147.0]},
        "pointables": pointables, "r": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "s": 1.0,
        "t": [0.0, 0.0, 0.0], "timestamp": frame.timestamp,
    }


def write_leap(path: str | Path, frames: list[LeapFrame]) -> None:
    """Write the version message and then one JSON frame per line."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", encoding="utf-8") as fh:
        fh.write(json.dumps({"serviceVersion": SERVICE_VERSION, "version": PROTOCOL_VERSION}))
        fh.write("\n")
        for frame in frames:
            fh.write(json.dumps(frame_to_json(frame), separators=(",", ":")))
            fh.write("\n")
