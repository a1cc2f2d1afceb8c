"""Replay servers for the three streamed devices, built from their recordings.

* `glove_server`: a `BvhMotion` as Axis Neuron's BVH broadcast (TCP server, or UDP
  datagrams to the client's port), one `format_axis_frame` line per frame;
* `leap_server`: Leap frames as the Leap service's WebSocket sends them (version message
  on connect, then one JSON frame per message) on `/v6.json`;
* `myo_server`: a `MyoRecording` as timestamped EMG lines (CSV header on connect).

When looping, device timestamps (Leap `timestamp` and `id`, Myo `timestamp`) are shifted
by the recording's span on every pass, so the replayed clock keeps increasing as a real
device's does; a glove frame carries no timestamp.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from common.errors import UserError
from sensors.bvh import BvhMotion
from sensors.leap import PROTOCOL_VERSION, SERVICE_VERSION, LeapFrame, frame_to_json, read_leap
from sensors.live.address import DEFAULTS, LOOPBACK
from sensors.live.glove import DEFAULT_AVATAR, format_axis_frame
from sensors.live.myo import HEADER_LINE, format_myo_line
from sensors.myo import RATE_HZ, MyoRecording
from sensors.replay.server import ReplayServer, TcpBroadcast, UdpSend, WebSocketBroadcast

LEAP_HELLO = json.dumps({"serviceVersion": SERVICE_VERSION, "version": PROTOCOL_VERSION})


def _span(stamps: np.ndarray, fallback: int) -> tuple[int, int]:
    """(typical interval, span of one pass incl. one interval) of increasing timestamps."""
    gap = int(np.median(np.diff(stamps))) if len(stamps) > 1 else fallback
    return gap, int(stamps[-1] - stamps[0]) + gap


def glove_server(motion: BvhMotion, *, host: str = LOOPBACK, port: int = 0,
                 rate: float | None = None, udp: bool = False, avatar: int | None = 0,
                 name: str = DEFAULT_AVATAR, **replay: Any) -> ReplayServer:
    """Axis Neuron's broadcast of `motion`; `rate` defaults to the file's frame rate.

    With `udp`, `port` is where the client listens (datagrams go there) and the server
    does not wait for a client, as UDP cannot tell.
    """
    lines = [format_axis_frame(row, avatar, name) for row in motion.values]
    transport = UdpSend(host, port or DEFAULTS["glove"][0]) if udp else TcpBroadcast(host, port)
    if udp:
        replay.setdefault("wait_for_client", False)
    return ReplayServer(transport, lambda i: lines[i % len(lines)], len(lines),
                        rate or 1.0 / motion.frame_time, **replay)


def leap_messages(path: str | Path) -> list[dict]:
    """The JSON frames of a recording, as sent (checked by `read_leap` first)."""
    read_leap(path)
    lines = Path(path).read_text(encoding="utf-8").splitlines()
    objects = [json.loads(line) for line in lines if line.strip()]
    return [o for o in objects if "hands" in o]


def leap_server(frames: list[LeapFrame] | list[dict], *, host: str = LOOPBACK,
                port: int = 0, path: str = "/v6.json", rate: float | None = None,
                **replay: Any) -> ReplayServer:
    """The Leap service's WebSocket replaying `frames` (`LeapFrame`s or their JSON)."""
    objects = [f if isinstance(f, dict) else frame_to_json(f) for f in frames]
    if not objects:
        raise UserError("no Leap frames to serve")
    stamps = np.array([o["timestamp"] for o in objects], dtype=np.int64)
    gap, span = _span(stamps, 9_000)
    id_span = objects[-1]["id"] - objects[0]["id"] + 1
    n = len(objects)

    def message(i: int) -> str:
        obj, lap = objects[i % n], i // n
        if lap:
            obj = {**obj, "id": obj["id"] + lap * id_span,
                   "timestamp": obj["timestamp"] + lap * span}
        return json.dumps(obj, separators=(",", ":"))

    transport = WebSocketBroadcast(host, port, path, hello=LEAP_HELLO)
    return ReplayServer(transport, message, n, rate or 1e6 / gap, **replay)


def myo_server(recording: MyoRecording, *, host: str = LOOPBACK, port: int = 0,
               rate: float = RATE_HZ, **replay: Any) -> ReplayServer:
    """Timestamped EMG lines of `recording` at `rate` samples per second."""
    stamps, emg = recording.timestamps, recording.emg
    _, span = _span(stamps, int(1e6 / rate))
    n = len(stamps)

    def message(i: int) -> str:
        return format_myo_line(int(stamps[i % n]) + (i // n) * span, emg[i % n])

    transport = TcpBroadcast(host, port, hello=HEADER_LINE + "\n")
    return ReplayServer(transport, message, n, rate, **replay)
