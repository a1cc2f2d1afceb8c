"""Leap Motion tracking frames in the WebSocket JSON format (protocol v6), one message a line.

The Leap service streams one JSON object per tracking frame over `ws://localhost:6437/v6.json`;
the first message is `{"serviceVersion": "...", "version": 6}`, and device events
(`{"event": {"type": "deviceEvent", ...}}`) may come between frames. A recording is those
messages, one per line. Each frame carries `id`, `timestamp` (microseconds of the device
clock), `hands` (palm position / normal / direction in millimetres, `type` "left"/"right")
and `pointables` (one per finger: `handId`, `type` 0 thumb … 4 pinky, joint positions).

Two eras of the service are read alike:

* **2.0** sends `mcpPosition`, `pipPosition`, `dipPosition`, `tipPosition` per finger and
  no bone data (no `carpPosition`, `btipPosition`, `bases`). The metacarpal is then
  unknown: it is given zero length at the MCP joint, as the thumb's is on every service,
  so the MCP angle takes the hand's `direction` as its reference
  (`recognizers.joint_angles`); `btipPosition` is extended from `tipPosition` along the
  distal bone (the tip sits at 77 % of it, `sensors.leap_model`).
* **2.1–2.3 and later** (the Ultraleap WebSocket keeps protocol v6) add `carpPosition`,
  `btipPosition` and `bases`; they are used as sent.

Device events and other non-frame messages are skipped and counted; coordinates are not
range-checked (the service reports hands at and beyond its interaction box's edges).
Some recorders clamp coordinates to the box instead (its `normalizePoint(clamp=True)`
mapped back to millimetres): a joint lying on the surface of the frame's
`interactionBox` (to `CLAMP_TOLERANCE_MM`, inside it on every axis) is marked in
`LeapFinger.clamped`, since its true position lies somewhere beyond; the joint angles
treat such joints as not seen (`recognizers.joint_angles`).

The writer (`write_leap`, `frames_to_json`: `sensors.leap_json`) emits the 2.1–2.3 field
set exactly as the real 2.1+ frame of leapjs's tests has it (see `sensors.leap_model` for
the geometry), announcing service `SERVICE_VERSION`. Only the fields the pipeline uses
are read back into `LeapFrame`. Leap coordinates: millimetres, x right, y up (away from
the device), z toward the user.
"""

from __future__ import annotations

import gc
import json
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from common.errors import UserError
from sensors import leap_model
from sensors.leap_frames import (
    CLAMP_TOLERANCE_MM,
    InteractionBox,
    LeapFinger,
    LeapFrame,
    LeapHand,
    LeapRecording,
)
from sensors.leap_json import (
    INTERACTION_BOX,
    JOINT_FIELDS,
    PROTOCOL_VERSION,
    SERVICE_VERSION,
    frames_to_json,
    write_leap,
)

__all__ = ["CLAMP_TOLERANCE_MM", "INTERACTION_BOX", "JOINT_FIELDS", "PROTOCOL_VERSION",
           "SERVICE_VERSION", "InteractionBox", "LeapFinger", "LeapFrame", "LeapHand",
           "LeapRecording", "check_version", "frames_to_json", "is_event", "is_version",
           "load_leap", "parse_frame", "read_leap", "write_leap"]

HAND_VECTORS = ("palmPosition", "palmNormal", "direction")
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


def is_version(obj: object) -> bool:
    """The service's first message, `{"serviceVersion": ..., "version": 6}`."""
    return isinstance(obj, dict) and "version" in obj and "hands" not in obj


def is_event(obj: object) -> bool:
    """A device event (`{"event": {"type": "deviceEvent", ...}}`), not a frame."""
    return isinstance(obj, dict) and "event" in obj and "hands" not in obj


def check_version(obj: dict, where: str) -> None:
    if obj["version"] != PROTOCOL_VERSION:
        raise UserError(f"{where}: field 'version' is {obj['version']!r}, "
                        f"this reader knows protocol {PROTOCOL_VERSION}")


def _finger(p: dict, kind: int, at: str, box: InteractionBox | None) -> LeapFinger:
    """carp, mcp, pip, dip, btip of one pointable of either service era, and which of
    them a recorder clamped to `box` (a btip extended from a clamped tip is clamped)."""
    mcp, pip, dip = (_vector(_require(p, k, at), f"{at}.{k}")
                     for k in ("mcpPosition", "pipPosition", "dipPosition"))
    carp = _vector(p["carpPosition"], f"{at}.carpPosition") if "carpPosition" in p else mcp
    measured = None
    if "btipPosition" in p:
        btip = _vector(p["btipPosition"], f"{at}.btipPosition")
    else:
        measured = _vector(_require(p, "tipPosition", at), f"{at}.tipPosition")
        btip = leap_model.btip_from_tip(dip, measured)
    joints = np.stack([carp, mcp, pip, dip, btip])
    if box is None:
        return LeapFinger(kind, joints)
    clamped = box.clamped(joints)
    if measured is not None:
        clamped[4] |= box.clamped(measured)
    return LeapFinger(kind, joints, clamped if clamped.any() else None)


def _box(obj: dict, where: str) -> InteractionBox | None:
    """The frame's `interactionBox` (optional; sizes must be positive)."""
    raw = obj.get("interactionBox")
    if raw is None:
        return None
    at = f"{where}: interactionBox"
    if not isinstance(raw, dict):
        raise UserError(f"{at}: must be an object with 'center' and 'size'")
    center = _vector(_require(raw, "center", at), f"{at}.center")
    size = _vector(_require(raw, "size", at), f"{at}.size")
    if np.any(size <= 0):
        raise UserError(f"{at}.size: must be positive, got {raw['size']!r}")
    return InteractionBox(center, size)


def _is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _quick_frame(obj: object) -> LeapFrame | None:
    """`parse_frame`'s frame from one numpy conversion of all its vectors rather than a
    few numpy calls per joint, or None when anything in `obj` is off (missing, mistyped,
    not finite): the field-by-field parser then says what."""
    if not isinstance(obj, dict):
        return None
    try:
        frame_id, stamp, hands_raw, pointables = (obj["id"], obj["timestamp"], obj["hands"],
                                                  obj["pointables"])
        raw_box = obj.get("interactionBox")
        if not (_is_int(frame_id) and _is_int(stamp) and isinstance(hands_raw, list)
                and isinstance(pointables, list) and isinstance(raw_box, dict | None)):
            return None
        rows, fingers = [], []
        for p in pointables:
            if not isinstance(p, dict):
                return None
            if p.get("tool", False):
                continue
            kind, hand_id, mcp = p["type"], p["handId"], p["mcpPosition"]
            if not (_is_int(kind) and 0 <= kind <= 4 and _is_int(hand_id)):
                return None
            rows += [p.get("carpPosition", mcp), mcp, p["pipPosition"], p["dipPosition"],
                     p["btipPosition" if "btipPosition" in p else "tipPosition"]]
            fingers.append((hand_id, kind, "btipPosition" not in p))
        for h in hands_raw:
            if not (isinstance(h, dict) and _is_int(h["id"]) and h["type"] in ("left", "right")):
                return None
            rows += [h[k] for k in HAND_VECTORS]
        rows += [] if raw_box is None else [raw_box["center"], raw_box["size"]]
        values = np.array(rows, dtype=float)
    except (KeyError, TypeError, ValueError, OverflowError):
        return None
    if values.shape != (len(rows), 3) or not np.isfinite(values).all():
        return None
    return _assemble(values, fingers, hands_raw, raw_box is not None, frame_id, stamp)


def _assemble(values: np.ndarray, fingers: list[tuple[int, int, bool]], hands_raw: list,
              has_box: bool, frame_id: int, stamp: int) -> LeapFrame | None:
    """`_quick_frame`'s frame from its vectors: per finger (hand id, kind, only a
    `tipPosition`) carp … btip, then each hand's `HAND_VECTORS`, then the box's."""
    joints = values[:5 * len(fingers)].reshape(-1, 5, 3)
    box = InteractionBox(values[-2], values[-1]) if has_box else None
    if box is not None and np.any(box.size <= 0):
        return None
    measured = [i for i, (_, _, tip_only) in enumerate(fingers) if tip_only]
    tips = joints[measured, 4]
    joints[measured, 4] = leap_model.btip_from_tip(joints[measured, 3], tips)
    clamped = None
    if box is not None:
        clamped = box.clamped(joints)
        clamped[measured, 4] |= box.clamped(tips)
    any_clamped = [False] * len(fingers) if clamped is None else clamped.any(axis=1).tolist()
    by_hand: dict[int, dict[int, LeapFinger]] = {}
    for i, (hand_id, kind, _) in enumerate(fingers):
        marks = clamped[i] if clamped is not None and any_clamped[i] else None
        by_hand.setdefault(hand_id, {})[kind] = LeapFinger(kind, joints[i], marks)
    vectors = values[5 * len(fingers):].reshape(-1, 3)
    hands = tuple(LeapHand(h["id"], h["type"], *vectors[3 * i:3 * i + 3],
                           by_hand.get(h["id"], {})) for i, h in enumerate(hands_raw))
    return LeapFrame(frame_id, stamp, hands, box)


def parse_frame(obj: object, where: str) -> LeapFrame:
    """A decoded JSON frame → `LeapFrame`; `where` (file:line) prefixes every error."""
    frame = _quick_frame(obj)
    return _checked_frame(obj, where) if frame is None else frame


def _checked_frame(obj: object, where: str) -> LeapFrame:
    """`parse_frame` field by field, raising for the first field that is off."""
    if not isinstance(obj, dict):
        raise UserError(f"{where}: a frame must be a JSON object")
    frame_id = _integer(obj, "id", where)
    timestamp = _integer(obj, "timestamp", where)
    hands_raw = _require(obj, "hands", where)
    pointables = _require(obj, "pointables", where)
    if not isinstance(hands_raw, list) or not isinstance(pointables, list):
        raise UserError(f"{where}: fields 'hands' and 'pointables' must be lists")
    box = _box(obj, where)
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
        fingers.setdefault(_integer(p, "handId", at), {})[kind] = _finger(p, kind, at, box)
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
    return LeapFrame(frame_id, timestamp, tuple(hands), box)


@contextmanager
def _collector_paused() -> Iterator[None]:
    """Decoded JSON holds no reference cycles, so the cyclic collector finds nothing in a
    recording; left on, it rescans the growing heap of messages every few thousand
    allocations, which took half the time of reading one."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def load_leap(path: str | Path) -> LeapRecording:
    """Read a recording: one JSON message per line; blank lines skip.

    The version message is checked, device events are skipped (counted in `events`),
    frames must have increasing timestamps; any malformed line raises `UserError` naming
    the file, the line number and the field.
    """
    path = Path(path)
    if path.suffix == ".lz":
        raise UserError(f"{path}: an lz-string compressed leapjs-playback recording; this "
                        "reader takes JSON lines (one service message a line)")
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise UserError(f"Leap recording {str(path)!r} does not exist") from None
    except UnicodeDecodeError:
        raise UserError(f"{path}: not a UTF-8 text file of JSON frames") from None
    frames: list[LeapFrame] = []
    messages: list[dict] = []
    version: dict = {"serviceVersion": SERVICE_VERSION, "version": PROTOCOL_VERSION}
    events = 0
    with _collector_paused():
        for number, line in enumerate(text.splitlines(), start=1):
            if not line.strip():
                continue
            where = f"{path}:{number}"
            try:
                obj = json.loads(line)
            except json.JSONDecodeError as exc:
                raise UserError(f"{where}: not valid JSON ({exc.msg})") from None
            if is_version(obj):
                check_version(obj, where)
                version = obj
                continue
            messages.append(obj)
            if is_event(obj):
                events += 1
                continue
            frame = parse_frame(obj, where)
            if frames and frame.timestamp <= frames[-1].timestamp:
                raise UserError(f"{where}: field 'timestamp' {frame.timestamp} does not increase")
            frames.append(frame)
    if not frames:
        raise UserError(f"{path}: no tracking frames")
    return LeapRecording(frames, messages, version, events)


def read_leap(path: str | Path) -> list[LeapFrame]:
    """The frames of a recording (see `load_leap` for what is checked and skipped)."""
    return load_leap(path).frames
