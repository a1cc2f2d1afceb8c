"""A camera (device index) or video stream URL through OpenCV, as a live source.

`cv2.VideoCapture` opens device indices, RTSP/HTTP streams and files alike, so one client
covers a webcam, an IP camera and a recorded video standing in for either. Frames come
out RGB `uint8[h, w, 3]`, the type `sensors.video.read_video` stacks.

Dropped frames are counted two ways: frames the source skipped (a gap in the capture's
`CAP_PROP_POS_MSEC` clock longer than 1.5 frame intervals; for a file played in real
time, frames skipped because decoding fell behind the clock) and frames the consumer did
not take before the ring overwrote them (`overwritten`). A file is played at its own
frame rate, as the camera that recorded it would deliver it, and ends the stream; a
device or URL that stops delivering is reopened with backoff.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from sensors.live.address import LiveAddress
from sensors.live.client import Sample, StreamClient
from sensors.live.transports import Connection, EndOfStream


def _is_file(target: int | str) -> bool:
    return isinstance(target, str) and ("://" not in target or target.startswith("file://"))


class _Capture:
    """One opened `VideoCapture`; `receive` returns the next RGB frame."""

    def __init__(self, target: int | str, client: CameraClient) -> None:
        self.file = _is_file(target)
        source = target[len("file://"):] if self.file and str(target).startswith("file://") \
            else target
        if self.file and not Path(str(source)).is_file():
            raise ConnectionError(f"video file {source!r} does not exist")
        self._cap = cv2.VideoCapture(source)
        if not self._cap.isOpened():
            self._cap.release()
            raise ConnectionError(f"OpenCV cannot open {target!r}")
        self.fps = float(self._cap.get(cv2.CAP_PROP_FPS)) or 30.0
        self._client = client
        self._t0: float | None = None
        self._index = 0
        self._last_msec = -1.0

    def receive(self, timeout: float) -> list:
        if self.file:
            self._keep_time()
        ok, bgr = self._cap.read()
        if not ok:
            if self.file:
                raise EndOfStream
            raise ConnectionError("the camera stopped delivering frames")
        self._index += 1
        if not self.file:
            self._count_gap(float(self._cap.get(cv2.CAP_PROP_POS_MSEC)))
        return [cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)]

    def _keep_time(self) -> None:
        """Deliver a file at its frame rate: wait for the next frame's time, or skip
        (and count) frames when decoding is more than a frame behind."""
        now = time.perf_counter()
        if self._t0 is None:
            self._t0 = now
        due = self._t0 + self._index / self.fps
        behind = int((now - due) * self.fps)
        if behind >= 1:
            skipped = sum(bool(self._cap.grab()) for _ in range(behind))
            self._index += skipped
            self._client.count_dropped(skipped)
        elif due > now:
            time.sleep(due - now)

    def _count_gap(self, msec: float) -> None:
        if msec > 0 and self._last_msec > 0:
            gap = (msec - self._last_msec) * self.fps / 1000.0
            if gap > 1.5:
                self._client.count_dropped(round(gap) - 1)
        self._last_msec = msec

    def close(self) -> None:
        self._cap.release()


class CameraClient(StreamClient[np.ndarray]):
    """RGB frames from `live:camera://INDEX` or `live:camera:URL`."""

    drop_after = None  # a blocking read: OpenCV reports a lost device by failing it

    def __init__(self, address: LiveAddress, **kwargs: Any) -> None:
        kwargs.setdefault("capacity", 8)  # a VGA frame is ~1 MB
        kwargs.setdefault("stall_after", 1.0)
        super().__init__(address, **kwargs)

    def _open(self) -> Connection:
        return _Capture(self.address.target if self.address.target is not None else 0, self)

    def _parse(self, message: object) -> np.ndarray:
        return message  # type: ignore[return-value]

    @staticmethod
    def to_video(samples: list[Sample[np.ndarray]]) -> np.ndarray:
        """The frames as `uint8[n, h, w, 3]`, what `sensors.video.read_video` returns."""
        if not samples:
            raise ValueError("no camera frames were received")
        return np.stack([s.value for s in samples])
