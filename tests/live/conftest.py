"""Small recordings of each device, written by the real writers, for the live tests.

Every server binds 127.0.0.1 on an ephemeral port (see `live_helpers`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from live_helpers import leap_frames

from sensors.bvh import BvhMotion, write_bvh
from sensors.leap import LeapFrame, read_leap, write_leap
from sensors.myo import MyoRecording, read_myo_csv, write_myo_csv
from sensors.neuron import neuron_skeleton


@pytest.fixture(scope="session")
def recordings(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """A glove BVH, a Leap JSON-lines and a Myo CSV file, written by the real writers."""
    rng = np.random.default_rng(7)
    out = tmp_path_factory.mktemp("recordings")
    values = rng.normal(scale=20.0, size=(150, 180))
    values[:, 1] += 90.0
    paths = {"glove": out / "glove.bvh", "leap": out / "leap.jsonl", "myo": out / "myo.csv"}
    write_bvh(BvhMotion(neuron_skeleton(), 1 / 60, values), paths["glove"])
    write_leap(paths["leap"], leap_frames(120, rng))
    write_myo_csv(paths["myo"], MyoRecording(
        1_000_000 + 5_000 * np.arange(400, dtype=np.int64),
        rng.integers(-128, 128, size=(400, 8)).astype(np.int8)))
    return paths


@pytest.fixture(scope="session")
def myo_file(recordings: dict[str, Path]) -> MyoRecording:
    return read_myo_csv(recordings["myo"])


@pytest.fixture(scope="session")
def leap_file(recordings: dict[str, Path]) -> list[LeapFrame]:
    return read_leap(recordings["leap"])
