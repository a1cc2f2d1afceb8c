"""Video files and cameras as streams of RGB frames, and a writer for synthetic videos.

The isl-act recogniser reads a signer's video exactly as it would read a webcam recording:
`read_video` for a file (mp4/avi, any resolution); live cameras are `sensors.live.camera`.
Frames are `uint8[h, w, 3]` in RGB order (OpenCV's BGR stays inside this module).
A file that cannot be opened, holds no frame, or ends before the frame count its header
declares is a `UserError` naming the file, so a broken download never silently trains a
model on half a gesture.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from pathlib import Path

import cv2
import numpy as np

from common.errors import UserError

# mp4v and MJPG ship with opencv-python-headless's bundled FFmpeg: no system codec needed.
FOURCC = {".mp4": "mp4v", ".avi": "MJPG"}

cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_ERROR)


def _open(path: Path) -> cv2.VideoCapture:
    if not path.is_file():
        raise UserError(f"video file {str(path)!r} does not exist")
    if path.stat().st_size == 0:
        raise UserError(f"video file {str(path)!r} is empty")
    capture = cv2.VideoCapture(str(path))
    if not capture.isOpened():
        raise UserError(f"video file {str(path)!r} cannot be read (not a video, or truncated)")
    return capture


def iter_video(path: str | Path) -> Iterator[np.ndarray]:
    """Frames of a video file one at a time (RGB); errors as described in the module doc."""
    path = Path(path)
    capture = _open(path)
    declared = int(capture.get(cv2.CAP_PROP_FRAME_COUNT))
    count = 0
    try:
        while True:
            ok, bgr = capture.read()
            if not ok:
                break
            count += 1
            yield cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
    finally:
        capture.release()
    if count == 0:
        raise UserError(f"video file {str(path)!r} contains no frames")
    if declared > 0 and count < declared:
        raise UserError(
            f"video file {str(path)!r} is truncated: header declares {declared} frames, "
            f"only {count} could be decoded"
        )


def read_video(path: str | Path, max_frames: int | None = None) -> np.ndarray:
    """All frames of a video file as `uint8[n, h, w, 3]` RGB (at most `max_frames`)."""
    frames = []
    for frame in iter_video(path):
        frames.append(frame)
        if max_frames is not None and len(frames) >= max_frames:
            break
    return np.stack(frames)


def video_fps(path: str | Path) -> float:
    """Frame rate stored in the file's header (0 if the container does not say)."""
    capture = _open(Path(path))
    try:
        return float(capture.get(cv2.CAP_PROP_FPS))
    finally:
        capture.release()


def write_video(path: str | Path, frames: Iterable[np.ndarray], fps: float) -> int:
    """Write RGB frames to an mp4 (mp4v) or avi (MJPG) file; returns the frame count.

    Written to a temporary name and renamed, so an interrupted writer never leaves a
    truncated file that looks complete.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in FOURCC:
        raise UserError(f"video file {str(path)!r}: extension must be one of {sorted(FOURCC)}")
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(f".{path.stem}.partial{suffix}")
    writer: cv2.VideoWriter | None = None
    count = 0
    try:
        for frame in frames:
            frame = np.asarray(frame)
            if frame.ndim != 3 or frame.shape[2] != 3 or frame.dtype != np.uint8:
                raise ValueError(f"frames must be uint8[h, w, 3], got {frame.dtype}{frame.shape}")
            if writer is None:
                height, width = frame.shape[:2]
                writer = cv2.VideoWriter(
                    str(partial), cv2.VideoWriter_fourcc(*FOURCC[suffix]), fps, (width, height)
                )
                if not writer.isOpened():
                    raise UserError(f"video file {str(path)!r} cannot be written")
            writer.write(cv2.cvtColor(frame, cv2.COLOR_RGB2BGR))
            count += 1
    except BaseException:
        if writer is not None:
            writer.release()
        partial.unlink(missing_ok=True)
        raise
    if writer is not None:
        writer.release()
    if count == 0:
        partial.unlink(missing_ok=True)
        raise ValueError(f"no frames to write to {path}")
    partial.replace(path)
    return count
