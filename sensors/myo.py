"""Myo armband raw EMG as CSV: a timestamp and 8 channels of int8, sampled at 200 Hz.

The Myo SDK delivers raw EMG as eight signed 8-bit values per sample with a microsecond
timestamp; recorders (e.g. the SDK's `emg-data-sample`, myo-python) store one sample a
row. This module's layout: a header `timestamp,emg0,…,emg7`, then one row per sample,
timestamps in microseconds of the armband's clock, strictly increasing.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from common.errors import UserError

CHANNELS = 8
RATE_HZ = 200.0
HEADER = ("timestamp", *(f"emg{i}" for i in range(CHANNELS)))


@dataclass(frozen=True)
class MyoRecording:
    """`timestamps` int64[n] (µs), `emg` int8[n, 8]."""

    timestamps: np.ndarray
    emg: np.ndarray

    def __post_init__(self) -> None:
        if self.emg.ndim != 2 or self.emg.shape[1] != CHANNELS:
            raise UserError(f"Myo EMG must have shape (n, {CHANNELS}), got {self.emg.shape}")
        if len(self.timestamps) != len(self.emg):
            raise UserError("Myo timestamps and EMG rows differ in length")


def read_myo_csv(path: str | Path) -> MyoRecording:
    """Read a Myo CSV; a bad header, value or timestamp raises `UserError` with the line."""
    path = Path(path)
    try:
        fh = path.open(newline="", encoding="utf-8")
    except FileNotFoundError:
        raise UserError(f"Myo recording {str(path)!r} does not exist") from None
    times: list[int] = []
    rows: list[list[int]] = []
    with fh:
        reader = csv.reader(fh)
        try:
            header = next(reader, None)
            if header is None or tuple(h.strip() for h in header) != HEADER:
                raise UserError(f"{path}:1: header must be {','.join(HEADER)}, got {header}")
            for number, row in enumerate(reader, start=2):
                if not row:
                    continue
                if len(row) != len(HEADER):
                    raise UserError(f"{path}:{number}: expected {len(HEADER)} columns "
                                    f"(timestamp + {CHANNELS} channels), got {len(row)}")
                values = []
                for name, cell in zip(HEADER, row, strict=True):
                    try:
                        values.append(int(cell))
                    except ValueError:
                        raise UserError(f"{path}:{number}: field {name!r} must be an "
                                        f"integer, got {cell!r}") from None
                stamp, channels = values[0], values[1:]
                for name, v in zip(HEADER[1:], channels, strict=True):
                    if not -128 <= v <= 127:
                        raise UserError(f"{path}:{number}: field {name!r} = {v} is outside "
                                        "int8 (-128..127)")
                if times and stamp <= times[-1]:
                    raise UserError(f"{path}:{number}: field 'timestamp' {stamp} does not "
                                    "increase")
                times.append(stamp)
                rows.append(channels)
        except UnicodeDecodeError:
            raise UserError(f"{path}: not a UTF-8 CSV file") from None
    if not rows:
        raise UserError(f"{path}: no EMG samples")
    return MyoRecording(np.array(times, dtype=np.int64), np.array(rows, dtype=np.int8))


def write_myo_csv(path: str | Path, recording: MyoRecording) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(HEADER)
        for stamp, row in zip(recording.timestamps, recording.emg, strict=True):
            writer.writerow([int(stamp), *(int(v) for v in row)])
