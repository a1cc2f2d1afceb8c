"""Côté-Allard et al.'s Myo pre-training set: 22 people, seven gestures, the same armband.

Layout (see `../shared/data/README.md`): `PreTrainingDataset/<person>/training0/
classe_<i>.dat`, i = 0..27, raw little-endian int16 interleaved sample by sample
(ch0..ch7, ch0..), no header, 200 Hz, values within −128..127; gesture = i mod 7 (0
neutral, 1 radial deviation, 2 wrist flexion, 3 ulnar deviation, 4 wrist extension,
5 hand close ≈ rock, 6 hand open ≈ paper). It is read to learn sEMG features that hold
across people (`recognizers.emg_cnn` pretrains on it), not as an RPS data set.

A file that is not whole samples of eight int16 channels, or whose values are outside the
Myo's int8 range, is a `UserError` naming the file: a truncated copy must not silently
shift every later channel by one.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from common.errors import UserError

CHANNELS = 8
GESTURES = ("neutral", "radial deviation", "wrist flexion", "ulnar deviation",
            "wrist extension", "hand close", "hand open")
_FILE = re.compile(r"classe_(\d+)\.dat$")


@dataclass(frozen=True)
class PretrainingRecording:
    """One `classe_<i>.dat`: `emg` int16[n, 8] of one person holding gesture `gesture`."""

    person: str
    index: int
    gesture: int
    emg: np.ndarray


def read_dat(path: str | Path) -> np.ndarray:
    """One `.dat` file → int16[samples, 8], checked."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise UserError(f"{path}: cannot be read ({exc.strerror})") from None
    if not raw or len(raw) % (2 * CHANNELS):
        raise UserError(f"{path}: {len(raw)} bytes is not whole samples of {CHANNELS} "
                        "little-endian int16 channels")
    emg = np.frombuffer(raw, dtype="<i2").reshape(-1, CHANNELS)
    if emg.min() < -128 or emg.max() > 127:
        raise UserError(f"{path}: values outside the Myo's -128..127 (not raw Myo EMG)")
    return emg.astype(np.int16)


def pretraining_root(folder: str | Path) -> Path:
    """The folder holding the people: `myo-pretraining/`, its `PreTrainingDataset/`, or a
    data folder above them."""
    folder = Path(folder)
    for candidate in (folder / "myo-pretraining" / "PreTrainingDataset",
                      folder / "PreTrainingDataset", folder):
        if candidate.is_dir() and any(candidate.glob("*/training0/classe_*.dat")):
            return candidate
    raise UserError(f"{folder}: no Myo pre-training recordings "
                    "(<person>/training0/classe_<i>.dat)")


def read_myo_pretraining(folder: str | Path) -> list[PretrainingRecording]:
    """Every recording of every person under `folder`, people and files in sorted order."""
    root = pretraining_root(folder)
    out = []
    for path in sorted(root.glob("*/training0/classe_*.dat")):
        match = _FILE.search(path.name)
        if not match:
            raise UserError(f"{path}: expected a name like classe_0.dat")
        index = int(match[1])
        out.append(PretrainingRecording(path.parts[-3], index, index % len(GESTURES),
                                        read_dat(path)))
    return out


def pretraining_windows(recordings: list[PretrainingRecording], size: int = 100,
                        step: int = 50) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Windows `[n, 8, size]` (float32), their gesture index and their person's index
    (people numbered in sorted order), as the Roshambo windows are cut."""
    people = sorted({r.person for r in recordings})
    X, y, group = [], [], []
    for r in recordings:
        if len(r.emg) < size:
            continue
        # [windows, 8, size]: every `step`-th start of a `size`-sample view
        w = np.lib.stride_tricks.sliding_window_view(r.emg, size, axis=0)[::step]
        w = w.astype(np.float32)
        X.append(w)
        y.append(np.full(len(w), r.gesture))
        group.append(np.full(len(w), people.index(r.person)))
    if not X:
        raise UserError(f"no Myo pre-training recording is {size} samples long")
    return np.concatenate(X), np.concatenate(y), np.concatenate(group)
