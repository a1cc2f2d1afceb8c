"""Video files in and out: round trips, and clear errors for bad paths and contents."""

from __future__ import annotations

import numpy as np
import pytest

from common.errors import UserError
from sensors.isl_manifest import VideoEntry, read_manifest, write_manifest
from sensors.video import read_video, video_fps, write_video


def clip(frames: int = 12, height: int = 48, width: int = 64) -> np.ndarray:
    x = np.arange(width)[None, :, None]
    return np.stack([np.broadcast_to(((x + 4 * i) * 4 % 256).astype(np.uint8),
                                     (height, width, 3)) for i in range(frames)])


@pytest.mark.parametrize("suffix", [".mp4", ".avi"])
def test_round_trip(tmp_path, suffix):
    frames = clip()
    path = tmp_path / f"clip{suffix}"
    assert write_video(path, frames, 15.0) == len(frames)
    back = read_video(path)
    assert back.shape == frames.shape and back.dtype == np.uint8
    assert np.abs(back.astype(int) - frames).mean() < 12  # lossy codecs, same picture
    assert video_fps(path) == pytest.approx(15.0)
    assert len(read_video(path, max_frames=3)) == 3
    assert not list(tmp_path.glob(".*partial*"))  # the temporary name is gone


def test_missing_empty_and_garbage_files_name_the_file(tmp_path):
    with pytest.raises(UserError, match=r"nope.mp4.*does not exist"):
        read_video(tmp_path / "nope.mp4")
    empty = tmp_path / "empty.mp4"
    empty.write_bytes(b"")
    with pytest.raises(UserError, match=r"empty.mp4.*is empty"):
        read_video(empty)
    garbage = tmp_path / "garbage.avi"
    garbage.write_bytes(b"this is not a video" * 50)
    with pytest.raises(UserError, match=r"garbage.avi.*cannot be read"):
        read_video(garbage)


@pytest.mark.parametrize("suffix", [".mp4", ".avi"])
def test_truncated_files_are_errors(tmp_path, suffix):
    path = tmp_path / f"full{suffix}"
    write_video(path, clip(frames=20), 15.0)
    data = path.read_bytes()
    cut = tmp_path / f"cut{suffix}"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(UserError, match=f"cut{suffix}"):
        read_video(cut)


def test_writer_rejects_unknown_container_and_bad_frames(tmp_path):
    with pytest.raises(UserError, match="extension"):
        write_video(tmp_path / "x.gif", clip(), 10.0)
    with pytest.raises(ValueError, match="uint8"):
        write_video(tmp_path / "x.mp4", [np.zeros((8, 8), np.uint8)], 10.0)
    assert not (tmp_path / "x.mp4").exists()


def test_manifest_round_trip_and_errors(tmp_path):
    write_video(tmp_path / "go" / "a.mp4", clip(), 15.0)
    entries = [VideoEntry("go/a.mp4", "go", "p0", "dim", 12, 15.0)]
    write_manifest(tmp_path, entries)
    assert read_manifest(tmp_path) == entries
    text = (tmp_path / "manifest.csv").read_text()
    (tmp_path / "manifest.csv").write_text(text.replace("go/a.mp4", "go/missing.mp4"))
    with pytest.raises(UserError, match=r"manifest.csv:2: video 'go/missing.mp4'"):
        read_manifest(tmp_path)
    (tmp_path / "manifest.csv").write_text(text.replace(",12,", ",twelve,"))
    with pytest.raises(UserError, match=r"manifest.csv:2: frames must be an integer"):
        read_manifest(tmp_path)
    (tmp_path / "manifest.csv").write_text("file,gesture\n")
    with pytest.raises(UserError, match="missing column"):
        read_manifest(tmp_path)
    with pytest.raises(UserError, match=r"has no manifest.csv"):
        read_manifest(tmp_path / "go")
