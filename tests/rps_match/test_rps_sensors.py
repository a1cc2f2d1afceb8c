"""Leap JSON v6, Myo CSV and Roshambo readers: real formats parse, bad files say where."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from common.errors import UserError
from performers.rps import make_subject, perform
from recognizers.joint_angles import leap_angles
from recognizers.rps_windows import KalmanSettings, fused_windows, split_fused
from sensors import leap
from sensors.leap import (
    INTERACTION_BOX,
    JOINT_FIELDS,
    PROTOCOL_VERSION,
    SERVICE_VERSION,
    InteractionBox,
    LeapFinger,
    LeapFrame,
    LeapHand,
    frames_to_json,
    read_leap,
    write_leap,
)
from sensors.leap_json import leap_lines, rounded
from sensors.myo import MyoRecording, read_myo_csv, write_myo_csv
from sensors.roshambo import decode_labels, read_roshambo, read_session

# A frame as the Leap service (protocol v6) sends it, trimmed to one hand and two fingers;
# the thumb's carpPosition equals its mcpPosition, as on the real device.
REAL_FRAME = {
    "currentFrameRate": 110.2, "devices": [], "gestures": [],
    "hands": [{"armBasis": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "armWidth": 61.2,
               "confidence": 0.92, "direction": [0.12, 0.05, -0.99], "elbow": [80, 60, 250],
               "grabStrength": 0.0, "id": 137, "palmNormal": [0.05, -0.99, -0.04],
               "palmPosition": [10.1, 190.4, 20.7], "palmVelocity": [1.2, -3.0, 0.4],
               "palmWidth": 87.1, "pinchDistance": 64.9, "pinchStrength": 0.0,
               "r": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "s": 1.0, "sphereCenter": [0, 0, 0],
               "sphereRadius": 90.0, "stabilizedPalmPosition": [10.0, 190.0, 20.0],
               "t": [0, 0, 0], "timeVisible": 0.79, "type": "right",
               "wrist": [77.4, 201.5, 77.7]}],
    "id": 1522442, "interactionBox": {"center": [0, 200, 0], "size": [235, 235, 147]},
    "pointables": [
        {"bases": [], "btipPosition": [-35.9, 208.6, 19.9], "carpPosition": [39.8, 198.1, 69.9],
         "dipPosition": [-26.1, 209.4, 33.1], "direction": [-0.8, 0.09, -0.57],
         "extended": True, "handId": 137, "id": 1370, "length": 47.5,
         "mcpPosition": [39.8, 198.1, 69.9], "pipPosition": [-0.9, 206.4, 51.2],
         "timeVisible": 0.79, "tipPosition": [-35.9, 208.6, 19.9], "tool": False, "type": 0,
         "width": 19.6},
        {"bases": [], "btipPosition": [0.0, 190.0, -60.0], "carpPosition": [0.0, 190.0, 60.0],
         "dipPosition": [0.0, 190.0, -40.0], "direction": [0, 0, -1], "extended": True,
         "handId": 137, "id": 1371, "length": 60.0, "mcpPosition": [0.0, 190.0, 0.0],
         "pipPosition": [0.0, 190.0, -20.0], "timeVisible": 0.79,
         "tipPosition": [0.0, 190.0, -60.0], "tool": False, "type": 1, "width": 18.0}],
    "r": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "s": 1.0, "t": [0, 0, 0],
    "timestamp": 4729292670,
}


def _write_lines(path, lines):
    path.write_text("\n".join(lines) + "\n")
    return path


def test_real_format_leap_frame_parses(tmp_path):
    path = _write_lines(tmp_path / "rec.jsonl", [
        json.dumps({"serviceVersion": "2.3.1+33747", "version": 6}), json.dumps(REAL_FRAME)])
    (frame,) = read_leap(path)
    assert frame.timestamp == 4729292670 and frame.id == 1522442
    (hand,) = frame.hands
    assert hand.handedness == "right" and sorted(hand.fingers) == [0, 1]
    np.testing.assert_allclose(hand.fingers[1].joints[2], [0.0, 190.0, -20.0])
    np.testing.assert_allclose(hand.fingers[0].joints[0], hand.fingers[0].joints[1])


def test_leap_round_trip_keeps_joints(tmp_path):
    rng = np.random.default_rng(0)
    rec = perform(make_subject(1, rng, occlusion=2.0), "scissors", 1.0, rng)
    write_leap(tmp_path / "s.jsonl", rec.leap)
    back = read_leap(tmp_path / "s.jsonl")
    assert [f.timestamp for f in back] == [f.timestamp for f in rec.leap]
    for a, b in zip(back, rec.leap, strict=True):
        assert len(a.hands) == len(b.hands)
        for ha, hb in zip(a.hands, b.hands, strict=True):
            assert sorted(ha.fingers) == sorted(hb.fingers)
            for k in ha.fingers:
                np.testing.assert_allclose(ha.fingers[k].joints, hb.fingers[k].joints, atol=0.01)


POSITIONS = ("carpPosition", "mcpPosition", "pipPosition", "dipPosition", "btipPosition",
             "tipPosition", "stabilizedTipPosition")


def clamp_frame(frame: dict, box: dict) -> dict:
    """What a clamping recorder writes: every position pulled onto the box, axis by axis
    (the interaction box's `normalizePoint(clamp=True)` mapped back to millimetres)."""
    low = np.array(box["center"]) - np.array(box["size"]) / 2
    high = low + np.array(box["size"])

    def clamp(v):
        return [round(float(c), 4) for c in np.clip(v, low, high)]

    hands = [{**h, "palmPosition": clamp(h["palmPosition"])} for h in frame["hands"]]
    pointables = [{**p, **{k: clamp(p[k]) for k in POSITIONS if k in p}}
                  for p in frame["pointables"]]
    return {**frame, "hands": hands, "pointables": pointables, "interactionBox": box}


def test_frame_clamped_at_the_interaction_box_parses_with_clamped_angles_missing(tmp_path):
    # a box 100 mm deep: the index finger's carp (z = 60) and btip (z = −60) lie beyond
    # its faces, the thumb's mcp (69.9) and pip (51.2) too
    box = {"center": [0.0, 200.0, 0.0], "size": [235.0, 235.0, 100.0]}
    clamped = clamp_frame(REAL_FRAME, box)
    path = _write_lines(tmp_path / "c.jsonl", [json.dumps({"version": 6}),
                                               json.dumps(REAL_FRAME), json.dumps(
                                                   {**clamped, "timestamp": 4729292680})])
    free, edge = read_leap(path)
    np.testing.assert_allclose(edge.box.size, box["size"])
    assert free.hands[0].fingers[1].clamped is None  # the real box holds these joints
    assert edge.hands[0].fingers[1].clamped.tolist() == [True, False, False, False, True]
    _, angles = leap_angles([free, edge])
    # the index's PIP (mcp, pip, dip) is measured; MCP and DIP touch a clamped joint:
    # missing, not a bend the hand never made
    assert angles[1, 4] == pytest.approx(angles[0, 4])
    assert np.isnan(angles[1, [3, 5]]).all() and not np.isnan(angles[0, 3:6]).any()
    assert np.isnan(angles[1, :3]).all() and not np.isnan(angles[0, :3]).any()
    # service 2.0 layout: no btip, so the clamped tipPosition marks the extended btip
    old = {**clamped, "pointables": [{k: v for k, v in p.items()
                                      if k not in ("btipPosition", "carpPosition")}
                                     for p in clamped["pointables"]]}
    (frame,) = read_leap(_write_lines(tmp_path / "o.jsonl", [json.dumps(old)]))
    assert frame.hands[0].fingers[1].clamped.tolist() == [False] * 4 + [True]


def test_a_hand_clamped_whole_gives_missing_windows_not_a_crash(tmp_path):
    rng = np.random.default_rng(3)
    rec = perform(make_subject(1, rng), "paper", 2.0, rng)
    write_leap(tmp_path / "p.jsonl", rec.leap)
    lines = (tmp_path / "p.jsonl").read_text().splitlines()
    tiny = {"center": INTERACTION_BOX["center"], "size": [1.0, 1.0, 1.0]}  # all on it
    clamped = [lines[0]] + [json.dumps(clamp_frame(json.loads(x), tiny)) for x in lines[1:]]
    frames = read_leap(_write_lines(tmp_path / "c.jsonl", clamped))
    _, raw = leap_angles(frames)
    assert np.isnan(raw).all()
    angles, _ = split_fused(fused_windows(frames, rec.myo, KalmanSettings()))
    assert len(angles) and np.isnan(angles).all()
    # written again, the clamped frame keeps its box and reads back clamped
    write_leap(tmp_path / "again.jsonl", frames)
    again = read_leap(tmp_path / "again.jsonl")
    np.testing.assert_allclose(again[0].box.size, tiny["size"])
    assert all(f.clamped is not None for fr in again for h in fr.hands
               for f in h.fingers.values())


def test_real_recordings_report_joints_beyond_the_box_unclamped(fixtures_dir):
    # leapjs-playback (Apache-2.0), ../shared/fixtures/real-formats/leap/: the service
    # reports fingertips past the box's faces as they are, so none counts as clamped
    frames = read_leap(fixtures_dir / "leap" / "leapjs-playback-wave.jsonl")
    fingers = [f for fr in frames for h in fr.hands for f in h.fingers.values()]
    box = frames[0].box
    beyond = [np.any(np.abs(f.joints - box.center) > box.size / 2) for f in fingers]
    assert np.mean(beyond) > 0.1 and all(f.clamped is None for f in fingers)
    assert not np.isnan(leap_angles(frames)[1]).any()


@pytest.mark.parametrize(("mutate", "expected"), [
    (lambda f: "{not json", "rec.jsonl:2: not valid JSON"),
    (lambda f: json.dumps({k: v for k, v in f.items() if k != "timestamp"}),
     "rec.jsonl:2: missing field 'timestamp'"),
    (lambda f: json.dumps({**f, "hands": [{**f["hands"][0], "palmNormal": [0, 1]}]}),
     "hands[0].palmNormal: expected a list of 3 numbers"),
    (lambda f: json.dumps({**f, "pointables": [{**f["pointables"][0], "pipPosition": "x"}]}),
     "pointables[0].pipPosition"),
    (lambda f: json.dumps({**f, "pointables": [{**f["pointables"][0], "type": 7}]}),
     "pointables[0]: field 'type' must be 0..4"),
    (lambda f: json.dumps({**f, "hands": [{**f["hands"][0], "type": "middle"}]}),
     "hands[0]: field 'type' must be 'left' or 'right'"),
    (lambda f: json.dumps({**f, "hands": [{**f["hands"][0],
                                           "palmPosition": [float("nan"), 0, 0]}]}),
     "hands[0].palmPosition: NaN or infinite coordinate"),
    (lambda f: json.dumps({**f, "interactionBox": {"center": [0, 200, 0], "size": [1, 0, 1]}}),
     "interactionBox.size: must be positive"),
    (lambda f: json.dumps({**f, "interactionBox": {"center": [0, 200]}}),
     "interactionBox.center: expected a list of 3 numbers"),
])
def test_malformed_leap_names_line_and_field(tmp_path, mutate, expected):
    path = _write_lines(tmp_path / "rec.jsonl",
                        [json.dumps({"version": 6}), mutate(REAL_FRAME)])
    with pytest.raises(UserError, match=expected.replace("[", r"\[").replace("]", r"\]")):
        read_leap(path)


def test_leap_rejects_other_version_and_time_going_back(tmp_path):
    with pytest.raises(UserError, match=r":1: field 'version' is 2"):
        read_leap(_write_lines(tmp_path / "a.jsonl", [json.dumps({"version": 2})]))
    late = {**REAL_FRAME, "timestamp": REAL_FRAME["timestamp"] - 1}
    with pytest.raises(UserError, match=r"b.jsonl:2: field 'timestamp' .* does not increase"):
        read_leap(_write_lines(tmp_path / "b.jsonl", [json.dumps(REAL_FRAME), json.dumps(late)]))
    with pytest.raises(UserError, match="does not exist"):
        read_leap(tmp_path / "missing.jsonl")


def test_myo_round_trip(tmp_path):
    rng = np.random.default_rng(1)
    rec = MyoRecording(np.arange(50, dtype=np.int64) * 5000 + 7,
                       rng.integers(-128, 128, (50, 8)).astype(np.int8))
    write_myo_csv(tmp_path / "m.csv", rec)
    back = read_myo_csv(tmp_path / "m.csv")
    np.testing.assert_array_equal(back.timestamps, rec.timestamps)
    np.testing.assert_array_equal(back.emg, rec.emg)
    assert back.emg.dtype == np.int8


HEADER = "timestamp,emg0,emg1,emg2,emg3,emg4,emg5,emg6,emg7"


@pytest.mark.parametrize(("lines", "expected"), [
    (["time,a,b", "1,2,3"], r"m.csv:1: unknown Myo CSV layout .*accepted: timestamp,emg0"),
    ([HEADER, "1,0,0,0,0,0,0,0"], r"m.csv:2: expected 9 columns"),
    ([HEADER, "1,0,0,0,0,0,0,0,0", "2,0,0,x,0,0,0,0,0"],
     r"m.csv:3: field 'emg2' must be a number"),
    ([HEADER, "5,0,0,0,0,0,0,0,0", "4,0,0,0,0,0,0,0,0"], r"m.csv:3: field 'timestamp' 4 does not"),
    ([HEADER, "1,0,0,0,0,0,0,0,nan"], r"m.csv:2: field 'emg7' must be a number"),
    ([HEADER], r"m.csv: no EMG samples"),
])
def test_malformed_myo_names_line_and_field(tmp_path, lines, expected):
    with pytest.raises(UserError, match=expected):
        read_myo_csv(_write_lines(tmp_path / "m.csv", lines))


def test_roshambo_labels_bytes_and_unicode_decode_alike():
    raw = np.array([b"rock", b"none", b"scissor"], dtype="S7")
    np.testing.assert_array_equal(decode_labels(raw, "x"), decode_labels(raw.astype("U7"), "x"))
    with pytest.raises(UserError, match="unknown labels"):
        decode_labels(np.array(["rock", "lizard"]), "ann.npy")


def test_roshambo_bad_files(tmp_path):
    np.save(tmp_path / "subject01_session01_emg.npy", np.zeros((10, 8), dtype=np.int64))
    np.save(tmp_path / "subject01_session01_ann.npy", np.array(["rock"] * 9))
    with pytest.raises(UserError, match="9 labels for 10 EMG samples"):
        read_session(tmp_path / "subject01_session01_emg.npy")
    np.save(tmp_path / "subject01_session01_emg.npy", np.zeros((10, 6), dtype=np.int64))
    with pytest.raises(UserError, match=r"shape \(samples, 8\)"):
        read_session(tmp_path / "subject01_session01_emg.npy")
    with pytest.raises(UserError, match="no Roshambo recordings"):
        read_roshambo(tmp_path / "empty")


@pytest.mark.data
def test_real_roshambo_reads(data_dir):
    sessions = read_roshambo(data_dir)
    assert len(sessions) == 15 and {s.subject for s in sessions} == {1, 2, 3, 4, 5}
    five = [s for s in sessions if s.subject == 5]
    assert all(set(np.unique(s.labels)) == {"rock", "paper", "scissor", "none"} for s in five)
    assert all(s.emg.shape[1] == 8 and s.emg.min() >= -128 for s in sessions)


# --- the writer, held to a plain frame-at-a-time encoder (the writer before it was
# vectorised, restated): same frames, same bytes

def _r(v, digits: int = 3) -> list[float]:
    return [round(float(c), digits) for c in v]


def _unit(v):
    n = np.linalg.norm(v)
    return v / n if n > 1e-9 else np.zeros(3)


def _reference_bases(j, direction, normal, side):
    bones = np.diff(j, axis=0)
    zs = [-_unit(b) if (-_unit(b)).any() else -_unit(direction) for b in bones]
    lateral = np.cross(zs[1], normal)
    flexion = np.cross(bones[1], bones[3])
    bent = np.linalg.norm(flexion) > 0.05 * np.linalg.norm(bones[1]) * np.linalg.norm(bones[3])
    axis = flexion if bent else lateral
    axis = -axis if axis @ lateral < 0 else axis
    out = []
    for z in zs:
        x = _unit(axis - (axis @ z) * z)
        if not x.any():
            x = _unit(np.cross(z, [0.0, 1.0, 0.0] if abs(z[1]) < 0.9 else [1.0, 0.0, 0.0]))
        out.append((x if side == "right" else -x, np.cross(z, x), z))
    return out


def _reference_hand(hand, joints, seen, velocity):
    tips = {k: j[3] + 0.77 * (j[4] - j[3]) for k, j in joints.items()}
    turns = [(1.0 - _unit(j[4] - j[3]) @ _unit(hand.direction)) / 2
             for k, j in joints.items() if k]
    grab = float(np.clip((np.mean(turns) - 0.27) / 0.57, 0.0, 1.0)) if turns else 0.0
    pinch = 0.0
    if 0 in joints and len(joints) > 1:
        gap = min(np.linalg.norm(t - tips[0]) for k, t in tips.items() if k)
        pinch = float(np.clip((65.0 - gap) / 50.0, 0.0, 1.0))
    width = 1.4 * np.linalg.norm(joints[1][1] - joints[4][1]) if {1, 4} <= set(joints) else 85.0
    radius = float(np.clip(60.0 + 240.0 * (1.0 - grab) ** 4, 60.0, 300.0))
    palm = _r(hand.palm_position, 2)
    return {"confidence": 1.0, "direction": _r(hand.direction), "grabStrength": round(grab, 4),
            "id": hand.id, "palmNormal": _r(hand.palm_normal), "palmPosition": palm,
            "palmVelocity": velocity, "palmWidth": round(float(width), 2),
            "pinchStrength": round(pinch, 4), **NO_MOTION,
            "sphereCenter": _r(hand.palm_position + 0.9 * radius * hand.palm_normal, 2),
            "sphereRadius": round(radius, 2), "stabilizedPalmPosition": palm,
            "timeVisible": seen, "type": hand.handedness}


def _reference_pointable(hand, kind, j, seen, velocity):
    bases = _reference_bases(j, hand.direction, hand.palm_normal, hand.handedness)
    bone = np.linalg.norm(np.diff(j, axis=0), axis=1)
    tip = _r(j[3] + 0.77 * (j[4] - j[3]), 2)
    return {"bases": [[_r(row) for row in basis] for basis in bases],
            **{name: _r(p, 2) for name, p in zip(JOINT_FIELDS, j, strict=True)},
            "direction": _r(-bases[2][2]),
            "extended": bool(bone[1:].sum() * 0.9 < np.linalg.norm(j[4] - j[1])),
            "handId": hand.id, "id": hand.id * 10 + kind,
            "length": round(float((0.5 if kind == 0 else 0.7) * bone[1:].sum()), 3),
            "stabilizedTipPosition": tip, "timeVisible": seen, "tipPosition": tip,
            "tipVelocity": velocity, "tool": False, "touchDistance": 1.0, "touchZone": "none",
            "type": kind, "width": (20.6, 19.7, 19.3, 18.4, 16.3)[kind]}


def reference_messages(frames):
    """Frame after frame, hand after hand, finger after finger, Python's `round`."""
    seen, last, out = {}, None, []

    def track(key, stamp, point, live):
        live.add(key)
        first, before, at = seen.get(key, (stamp, stamp, point))
        dt = (stamp - before) / 1e6
        seen[key] = (first, stamp, point)
        return round((stamp - first) / 1e6, 6), _r((point - at) / dt if dt > 0 else [0] * 3, 2)

    for frame in frames:
        live, hands, pointables = set(), [], []
        for hand in frame.hands:
            joints = {k: f.joints for k, f in hand.fingers.items()}
            hands.append(_reference_hand(hand, joints, *track(
                (hand.id, -1), frame.timestamp, hand.palm_position, live)))
            for kind, j in sorted(joints.items()):
                pointables.append(_reference_pointable(hand, kind, j, *track(
                    (hand.id, kind), frame.timestamp, j[3] + 0.77 * (j[4] - j[3]), live)))
        seen = {k: v for k, v in seen.items() if k in live}
        dt = None if last is None else frame.timestamp - last
        last = frame.timestamp
        box = INTERACTION_BOX if frame.box is None else {
            "center": _r(frame.box.center), "size": _r(frame.box.size)}
        out.append({"currentFrameRate": round(1e6 / dt, 3) if dt else 115.0, "hands": hands,
                    "id": frame.id, "interactionBox": box, "pointables": pointables,
                    **NO_MOTION, "timestamp": frame.timestamp})
    return out


NO_MOTION = {"r": [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "s": 1.0,
             "t": [0.0, 0.0, 0.0]}


def awkward_frames() -> list[LeapFrame]:
    """Frames a per-finger writer handles one by one: a left and a right hand, a straight
    finger (no flexion plane), a finger along the palm normal, zero-length bones,
    fingers listed out of order, a hand without fingers, a lost and found hand, repeated
    timestamps, a clamping recorder's box, coordinates on rounding ties and −0.0."""
    rng = np.random.default_rng(11)
    straight = np.array([[0, 0, 0], [0, 0, -40.0], [0, 0, -80], [0, 0, -100], [0, 0, -120]])
    upright = np.array([[0, 0, 0], [0, 0, 0], [0, 30.0, 0], [0, 50, 0], [0, 70, 0]])
    ties = np.array([[0.125, 1.005, 2.675], [-0.0, -0.0004, 0.0005], [1e-7, 5e-5, 0.0625],
                     [10.125, -3.335, 7.0], [20.0, 20.0, 20.0]])

    above = np.array([0.0, 200.0, 0.0])

    def hand(hid, side, fingers, normal=(0.0, -1.0, 0.0)):
        return LeapHand(hid, side, rng.normal(0, 50, 3) + above, np.array(normal),
                        np.array([0.0, 0.0, -1.0]), fingers)

    def finger(kind, joints=None):
        return LeapFinger(kind, np.cumsum(rng.normal(0, 15, (5, 3)), axis=0) + above
                          if joints is None else joints)

    box = InteractionBox(np.array([0.0, 200.0, 0.0]), np.array([100.0, 100.0, 80.0]))
    return [
        LeapFrame(1, 1000, (hand(3, "left", {k: finger(k) for k in (4, 0, 2, 1)}),
                            hand(4, "right", {1: finger(1, straight), 0: finger(0, upright)}))),
        LeapFrame(2, 9500, (hand(3, "left", {4: finger(4), 0: finger(0), 1: finger(1)}),
                            hand(5, "right", {}))),
        LeapFrame(3, 9500, (hand(4, "right", {2: finger(2, ties), 0: finger(0)},
                                 normal=(0.0, 0.0, -1.0)),), box),
        LeapFrame(4, 18200),
        LeapFrame(5, 26900, (hand(4, "left", {3: finger(3, np.zeros((5, 3)))}),
                             hand(3, "left", {0: finger(0)}))),
    ]


def test_leap_writer_gives_the_bytes_of_a_frame_at_a_time_encoder(tmp_path):
    rng = np.random.default_rng(4)
    people = [make_subject(1, rng, occlusion=3.0),
              dataclasses.replace(make_subject(2, rng, occlusion=3.0), handedness="left")]
    recordings = [perform(p, g, 1.5, rng).leap for p in people
                  for g in ("rock", "paper", "scissors")]
    assert {h.handedness for r in recordings for f in r for h in f.hands} == {"left", "right"}
    assert any(len(h.fingers) < 5 for r in recordings for f in r for h in f.hands)
    for frames in [*recordings, awkward_frames(), []]:
        expected = reference_messages(frames)
        assert leap_lines(frames) == [json.dumps(m, separators=(",", ":")) for m in expected]
        assert frames_to_json(frames) == expected
    write_leap(tmp_path / "a.jsonl", awkward_frames())
    header = json.dumps({"serviceVersion": SERVICE_VERSION, "version": PROTOCOL_VERSION})
    assert (tmp_path / "a.jsonl").read_text().splitlines() == [header,
                                                               *leap_lines(awkward_frames())]


def test_leap_rounding_is_pythons_round_to_the_bit():
    rng = np.random.default_rng(2)
    ties = np.arange(-3000, 3000) / 2000  # x.xxx5: halves in decimal, near ones in binary
    values = np.concatenate([ties, ties * 10, rng.normal(0, 300, 20000), rng.normal(0, 1, 20000),
                             [-0.0, 0.0, -4e-4, 5e-7, 1e17, -2.5e300, np.inf, -np.inf, np.nan]])
    for digits in (2, 3, 4, 6):
        got = rounded(values, digits).tolist()
        want = [round(v, digits) for v in values.tolist()]
        assert [repr(v) for v in got] == [repr(v) for v in want]


def _fields(frame: LeapFrame) -> tuple:
    """Everything a `LeapFrame` holds, as plain values, to compare two parses of it."""
    box = None if frame.box is None else (frame.box.center.tolist(), frame.box.size.tolist())
    hands = [(h.id, h.handedness, h.palm_position.tolist(), h.palm_normal.tolist(),
              h.direction.tolist(),
              [(k, f.type, f.joints.shape, f.joints.tolist(),
                None if f.clamped is None else f.clamped.tolist()) for k, f in h.fingers.items()])
             for h in frame.hands]
    return frame.id, frame.timestamp, box, hands


def test_leap_reader_quick_path_parses_as_field_by_field(tmp_path, fixtures_dir):
    rng = np.random.default_rng(6)
    write_leap(tmp_path / "w.jsonl",
               perform(make_subject(1, rng, occlusion=3.0), "rock", 1.0, rng).leap)
    written = [json.loads(x) for x in (tmp_path / "w.jsonl").read_text().splitlines()[1:]]
    wave = [json.loads(x) for x in
            (fixtures_dir / "leap" / "leapjs-playback-wave.jsonl").read_text().splitlines()[1:]]
    clamped = clamp_frame(REAL_FRAME, {"center": [0.0, 200.0, 0.0], "size": [235.0, 235.0, 99.0]})
    old = {**clamped, "pointables": [{k: v for k, v in p.items()
                                      if k not in ("btipPosition", "carpPosition")}
                                     for p in clamped["pointables"]]}
    tool = {**REAL_FRAME, "pointables": [{"tool": True}, *REAL_FRAME["pointables"]]}
    frames = [REAL_FRAME, clamped, old, tool, *written, *wave]
    assert any(f.clamped is not None for f in leap.parse_frame(old, "o").hands[0].fingers.values())
    for obj in frames:
        quick = leap._quick_frame(obj)
        assert quick is not None and _fields(quick) == _fields(leap._checked_frame(obj, "x"))
    # anything off goes to the field-by-field parser, which names it
    bad = {**REAL_FRAME, "hands": [{**REAL_FRAME["hands"][0], "palmNormal": [0, float("inf"), 1]}]}
    assert leap._quick_frame(bad) is None
