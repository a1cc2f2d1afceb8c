"""E. Donati's Roshambo recordings: real Myo EMG of people playing rock-paper-scissors.

Files `subjectNN_sessionMM_emg.npy` (integer `(samples, 8)`, −128..127, 200 Hz) and
`subjectNN_sessionMM_ann.npy` (one label per sample: `rock`, `paper`, `scissor`, `none`,
stored as bytes for most subjects and as unicode for subject 05). Loaded with
`allow_pickle=False`: these are plain arrays and an untrusted file is never unpickled.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from common.errors import UserError

LABELS = ("rock", "paper", "scissor", "none")
_NAME = re.compile(r"subject(\d+)_session(\d+)_emg\.npy$")


@dataclass(frozen=True)
class RoshamboSession:
    """One session: `emg` int16[n, 8], `labels` str[n] (decoded, one of `LABELS`)."""

    subject: int
    session: int
    emg: np.ndarray
    labels: np.ndarray


def decode_labels(raw: np.ndarray, where: str) -> np.ndarray:
    """Bytes or unicode labels → unicode, checked against `LABELS`."""
    if raw.dtype.kind == "S":
        labels = np.char.decode(raw, "ascii")
    elif raw.dtype.kind == "U":
        labels = raw
    else:
        raise UserError(f"{where}: labels must be strings, got dtype {raw.dtype}")
    labels = np.char.strip(labels)
    unknown = sorted(set(np.unique(labels)) - set(LABELS))
    if unknown:
        raise UserError(f"{where}: unknown labels {unknown} (expected {', '.join(LABELS)})")
    return labels


def _load(path: Path) -> np.ndarray:
    try:
        return np.load(path, allow_pickle=False)
    except FileNotFoundError:
        raise UserError(f"{path} does not exist") from None
    except ValueError as exc:
        raise UserError(f"{path}: not a plain numpy array ({exc})") from None


def read_session(emg_path: str | Path) -> RoshamboSession:
    """Read one `…_emg.npy` and its `…_ann.npy` beside it."""
    emg_path = Path(emg_path)
    match = _NAME.search(emg_path.name)
    if not match:
        raise UserError(f"{emg_path}: expected a name like subject01_session01_emg.npy")
    ann_path = emg_path.with_name(emg_path.name.replace("_emg.npy", "_ann.npy"))
    emg = _load(emg_path)
    if emg.ndim != 2 or emg.shape[1] != 8:
        raise UserError(f"{emg_path}: EMG must have shape (samples, 8), got {emg.shape}")
    if emg.dtype.kind not in "iu" or emg.min() < -128 or emg.max() > 127:
        raise UserError(f"{emg_path}: EMG must be integers in -128..127")
    labels = decode_labels(_load(ann_path), str(ann_path))
    if labels.shape != (len(emg),):
        raise UserError(f"{ann_path}: {labels.shape[0]} labels for {len(emg)} EMG samples")
    return RoshamboSession(int(match[1]), int(match[2]), emg.astype(np.int16), labels)


def read_roshambo(folder: str | Path) -> list[RoshamboSession]:
    """Every session in `folder` (the `roshambo/` folder itself or the data folder above it)."""
    folder = Path(folder)
    if (folder / "roshambo").is_dir():
        folder = folder / "roshambo"
    paths = sorted(folder.glob("subject*_session*_emg.npy"))
    if not paths:
        raise UserError(f"{folder}: no Roshambo recordings (subjectNN_sessionMM_emg.npy)")
    return [read_session(p) for p in paths]
