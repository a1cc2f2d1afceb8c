"""The Myo pre-training reader: layout, interleaving, gestures, and files it must refuse."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from common.errors import UserError
from sensors.myo_pretraining import (
    GESTURES,
    pretraining_root,
    pretraining_windows,
    read_dat,
    read_myo_pretraining,
)


def write_person(root: Path, person: str, samples: int = 150, files: int = 14,
                 seed: int = 0) -> list[np.ndarray]:
    """`files` recordings of `samples` × 8 int16 values, written as the set stores them."""
    folder = root / "PreTrainingDataset" / person / "training0"
    folder.mkdir(parents=True)
    rng = np.random.default_rng(seed)
    out = []
    for i in range(files):
        emg = rng.integers(-128, 128, (samples, 8)).astype("<i2")
        (folder / f"classe_{i}.dat").write_bytes(emg.tobytes())  # row-major: interleaved
        out.append(emg)
    return out


def test_reads_interleaved_channels_and_gesture_cycles(tmp_path):
    written = write_person(tmp_path, "Female0")
    write_person(tmp_path, "Male0", seed=1)
    recs = read_myo_pretraining(tmp_path)  # a data folder holding PreTrainingDataset/
    assert [r.person for r in recs[:1]] == ["Female0"] and len(recs) == 28
    by_index = {r.index: r for r in recs if r.person == "Female0"}
    for i, emg in enumerate(written):
        np.testing.assert_array_equal(by_index[i].emg, emg)  # ch0..ch7 of each sample
        assert by_index[i].gesture == i % 7
    X, y, person = pretraining_windows(recs)
    assert X.shape == (28 * 2, 8, 100) and X.dtype == np.float32  # 150 samples: 2 windows
    np.testing.assert_array_equal(X[0], written[0][:100].T)
    np.testing.assert_array_equal(X[1], written[0][50:150].T)
    assert set(person) == {0, 1} and set(y) == set(range(7))


def test_a_truncated_file_is_refused_naming_it(tmp_path):
    write_person(tmp_path, "Female0", files=1)
    bad = tmp_path / "PreTrainingDataset" / "Female0" / "training0" / "classe_0.dat"
    bad.write_bytes(bad.read_bytes()[:-3])
    with pytest.raises(UserError, match=r"classe_0\.dat: .* not whole samples"):
        read_myo_pretraining(tmp_path)
    bad.write_bytes(b"")
    with pytest.raises(UserError, match=r"classe_0\.dat"):
        read_dat(bad)


def test_values_outside_int8_are_not_raw_myo_emg(tmp_path):
    path = tmp_path / "classe_3.dat"
    path.write_bytes(np.full((10, 8), 300, dtype="<i2").tobytes())
    with pytest.raises(UserError, match=r"classe_3\.dat: values outside"):
        read_dat(path)


def test_a_folder_without_recordings_is_named(tmp_path):
    with pytest.raises(UserError, match=str(tmp_path)):
        pretraining_root(tmp_path)
    with pytest.raises(UserError, match="cannot be read"):
        read_dat(tmp_path / "missing.dat")


def test_the_shared_set(data_dir):
    recs = read_myo_pretraining(data_dir)
    people = {r.person for r in recs}
    assert len(people) == 22 and len(recs) == 22 * 28
    assert all(r.emg.min() >= -128 and r.emg.max() <= 127 for r in recs)
    X, y, person = pretraining_windows(recs)
    counts = np.bincount(y, minlength=len(GESTURES))
    assert counts.min() > 0.8 * counts.max()  # four cycles of seven: balanced gestures
    assert len(np.unique(person)) == 22
    # a held gesture moves the muscles: hand close is stronger than the neutral rest
    energy = np.sqrt((X ** 2).mean(axis=(1, 2)))
    assert np.median(energy[y == 5]) > 2 * np.median(energy[y == 0])
