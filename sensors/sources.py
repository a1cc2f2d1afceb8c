"""A `source` string — a recording's path or a `live:` address — as the parsed type.

Scenario configs and CLI flags that take a recording take either, and the stage after
them cannot tell: a glove source gives a `BvhMotion` (as `read_bvh`), a Leap source a
`list[LeapFrame]` (as `read_leap`), a Myo source a `MyoRecording` (as `read_myo_csv`), a
video source `uint8[n, h, w, 3]` (as `read_video`). A live source is listened to for
`seconds` or until `frames` arrived, whichever comes first (at least one must be given);
a file is read whole (a video file up to `frames`).

    glove_motion("demo.bvh")                                   # a recording
    glove_motion("live:glove://127.0.0.1:7001", seconds=5)     # Axis Neuron, 5 s
    leap_frames("live:leap", frames=1000)                      # the local Leap service

`open_live(source)` gives the started client itself, for a screen that shows a stream
as it arrives (status, ring buffer) instead of waiting for a fixed amount.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from common.errors import UserError
from sensors.bvh import BvhMotion, read_bvh
from sensors.leap import LeapFrame, read_leap
from sensors.live.address import is_live, parse_address
from sensors.live.camera import CameraClient
from sensors.live.client import Sample, StreamClient
from sensors.live.glove import GloveClient, GloveSkeleton, skeleton_from_bvh
from sensors.live.leap import LeapClient
from sensors.live.myo import MyoClient
from sensors.myo import MyoRecording, read_myo_csv
from sensors.video import read_video

CLIENTS: dict[str, type[StreamClient]] = {"glove": GloveClient, "leap": LeapClient,
                                          "myo": MyoClient, "camera": CameraClient}

__all__ = ["glove_motion", "is_live", "leap_frames", "myo_recording", "open_live",
           "video_frames"]


def open_live(source: str, device: str | None = None, **client: Any) -> StreamClient:
    """The started client for a `live:` address (`device`, if given, must match)."""
    address = parse_address(source)
    if device is not None and address.device != device:
        raise UserError(f"{source!r} is a {address.device} address, expected live:{device}")
    return CLIENTS[address.device](address, **client).start()


def _listen(source: str, device: str, seconds: float | None, count: int | None,
            **client: Any) -> tuple[StreamClient, list[Sample]]:
    if seconds is None and count is None:
        raise UserError(f"{source!r}: a live source needs seconds or a frame count")
    stream = open_live(source, device, **client)
    try:
        samples = stream.take(count=count, seconds=seconds)
    finally:
        stream.close()
    if not samples:
        raise UserError(f"{source!r}: no {device} frames arrived ({stream.status().line()})")
    return stream, samples


def glove_motion(source: str, *, seconds: float | None = None, frames: int | None = None,
                 skeleton: str | GloveSkeleton | None = None) -> BvhMotion:
    """A glove recording (BVH file) or Axis Neuron stream as a `BvhMotion`.

    `skeleton` (a BVH file or a `GloveSkeleton`) is the hierarchy live frames are
    rebuilt against; without it the address's `?skeleton=` or the Perception Neuron one.
    """
    if not is_live(source):
        return read_bvh(source)
    if isinstance(skeleton, str):
        skeleton = skeleton_from_bvh(skeleton)
    stream, samples = _listen(source, "glove", seconds, frames, skeleton=skeleton)
    return stream.to_motion(samples)  # type: ignore[attr-defined]


def leap_frames(source: str, *, seconds: float | None = None,
                frames: int | None = None) -> list[LeapFrame]:
    """A Leap recording (JSON lines) or the Leap service's WebSocket as `LeapFrame`s."""
    if not is_live(source):
        return read_leap(source)
    _, samples = _listen(source, "leap", seconds, frames)
    return LeapClient.to_frames(samples)


def myo_recording(source: str, *, seconds: float | None = None,
                  samples: int | None = None) -> MyoRecording:
    """A Myo CSV or a live Myo EMG stream as a `MyoRecording`."""
    if not is_live(source):
        return read_myo_csv(source)
    _, got = _listen(source, "myo", seconds, samples)
    return MyoClient.to_recording(got)


def video_frames(source: str, *, seconds: float | None = None,
                 frames: int | None = None) -> np.ndarray:
    """A video file or a live camera / stream as `uint8[n, h, w, 3]` RGB frames."""
    if not is_live(source):
        return read_video(source, max_frames=frames)
    _, got = _listen(source, "camera", seconds, frames)
    return CameraClient.to_video(got)
