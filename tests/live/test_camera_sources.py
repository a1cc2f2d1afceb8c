"""Camera through OpenCV (a video file stands in for the device) and `sensors.sources`:
a live source gives exactly what the file reader gives."""

from __future__ import annotations

import numpy as np
import pytest
from live_helpers import FAST, same_leap, wait_until

from common.errors import UserError
from sensors import sources
from sensors.bvh import read_bvh
from sensors.live.address import parse_address
from sensors.live.camera import CameraClient
from sensors.replay.devices import glove_server, leap_messages, leap_server, myo_server
from sensors.video import read_video, write_video


@pytest.fixture(scope="module")
def video(tmp_path_factory: pytest.TempPathFactory):
    path = tmp_path_factory.mktemp("video") / "signer.avi"
    rng = np.random.default_rng(3)
    frames = [np.full((24, 32, 3), 10 * i, np.uint8) + rng.integers(0, 5, (24, 32, 3),
                                                                   dtype=np.uint8)
              for i in range(12)]
    write_video(path, frames, fps=60.0)
    return path


def test_camera_url_delivers_the_videos_frames_then_ends(video):
    with CameraClient(parse_address(f"live:camera:{video}"), **FAST).start() as camera:
        frames = CameraClient.to_video(camera.take(count=100, seconds=10))
        status = camera.status()
    assert np.array_equal(frames, read_video(video))
    assert status.state == "ended" and status.dropped == 0


def test_a_consumer_that_falls_behind_sees_dropped_frames_counted(video):
    camera = CameraClient(parse_address(f"live:camera:{video}"), capacity=2, **FAST).start()
    try:
        assert wait_until(lambda: camera.status().state == "ended")
        kept = camera.ring.drain()
        status = camera.status()
    finally:
        camera.close()
    assert len(kept) == 2 and status.overwritten + status.dropped == 10


def test_a_camera_that_cannot_be_opened_is_a_clear_error(tmp_path):
    with pytest.raises(UserError, match=r"no camera frames arrived.*does not exist"):
        sources.video_frames(f"live:camera:{tmp_path / 'none.mp4'}", seconds=0.3)


def test_glove_source_live_equals_file(recordings):
    motion = read_bvh(recordings["glove"])
    with glove_server(motion, rate=600) as server:
        live = sources.glove_motion(f"live:glove://127.0.0.1:{server.port}",
                                    frames=motion.n_frames, seconds=10,
                                    skeleton=str(recordings["glove"]))
    from_file = sources.glove_motion(str(recordings["glove"]))
    assert live.names == from_file.names and live.frame_time == from_file.frame_time
    assert np.array_equal(live.values, from_file.values)


def test_leap_and_myo_sources_live_equal_file(recordings, leap_file, myo_file):
    with leap_server(leap_messages(recordings["leap"]), rate=500) as leap, \
            myo_server(myo_file, rate=4000) as myo:
        frames = sources.leap_frames(f"live:leap://127.0.0.1:{leap.port}",
                                     frames=len(leap_file), seconds=10)
        emg = sources.myo_recording(f"live:myo://127.0.0.1:{myo.port}",
                                    samples=len(myo_file.timestamps), seconds=10)
    assert all(same_leap(a, b) for a, b in
               zip(frames, sources.leap_frames(str(recordings["leap"])), strict=True))
    from_file = sources.myo_recording(str(recordings["myo"]))
    assert np.array_equal(emg.timestamps, from_file.timestamps)
    assert np.array_equal(emg.emg, from_file.emg)


def test_source_mistakes_are_user_errors(recordings):
    with pytest.raises(UserError, match="is a leap address, expected live:glove"):
        sources.glove_motion("live:leap://127.0.0.1:1", seconds=0.1)
    with pytest.raises(UserError, match="needs seconds or a frame count"):
        sources.myo_recording("live:myo://127.0.0.1:1")
    with pytest.raises(UserError, match=r"no myo frames arrived.*refused"):
        sources.myo_recording("live:myo://127.0.0.1:1", seconds=0.3)
    with pytest.raises(UserError, match="does not exist"):
        sources.leap_frames("no/such/recording.jsonl")


def test_hri_record_camera_writes_the_frames_at_their_rate(video, tmp_path, capsys):
    from console.cli import main
    from sensors.video import video_fps

    out = tmp_path / "webcam.mp4"
    assert main(["record", "camera", "--source", f"live:camera:{video}", "--out", str(out),
                 "--seconds", "5"]) == 0
    assert len(read_video(out)) == len(read_video(video))
    assert video_fps(out) == pytest.approx(60.0, rel=0.5)
