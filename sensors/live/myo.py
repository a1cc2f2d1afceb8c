"""Myo raw EMG as a live source: one timestamped 8-channel sample per line over TCP.

The Myo SDK hands raw EMG to a host program 200 times a second (eight int8 values and a
microsecond timestamp); a bridge on the armband's host (e.g. a myo-python script) serves
them on a TCP port as lines in the very layout of our CSV recordings: first the header
`timestamp,emg0,…,emg7`, then `timestamp,e0,…,e7` per sample. Sharing the CSV layout
means `hri record myo` writes what `sensors.myo.read_myo_csv` reads, and a sample on the
wire is checked with the same rules as a row in a file (9 integers, int8 range).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from sensors.live.address import LiveAddress
from sensors.live.client import Sample, StreamClient
from sensors.live.transports import Connection, TcpTextConnection
from sensors.myo import CHANNELS, HEADER, RATE_HZ, MyoRecording

HEADER_LINE = ",".join(HEADER)
DELIMITERS = rb"\r?\n"


@dataclass(frozen=True)
class MyoSample:
    timestamp: int  # µs, armband clock
    emg: np.ndarray  # int8[8]


def parse_myo_line(text: str) -> MyoSample | None:
    """A sample, None for the header line; `ValueError` if malformed."""
    cells = [c.strip() for c in text.strip().split(",")]
    if tuple(cells) == HEADER:
        return None
    if len(cells) != CHANNELS + 1:
        raise ValueError(f"expected {CHANNELS + 1} comma-separated integers, got {len(cells)}")
    values = [int(c) for c in cells]
    if not all(-128 <= v <= 127 for v in values[1:]):
        raise ValueError("an EMG value is outside int8 (-128..127)")
    return MyoSample(values[0], np.array(values[1:], dtype=np.int8))


def format_myo_line(timestamp: int, emg: np.ndarray) -> str:
    return f"{int(timestamp)},{','.join(str(int(v)) for v in emg)}\n"


class MyoClient(StreamClient[MyoSample]):
    nominal_period = int(1e6 / RATE_HZ)

    def __init__(self, address: LiveAddress, **kwargs: Any) -> None:
        kwargs.setdefault("capacity", 8192)
        super().__init__(address, **kwargs)

    def _open(self) -> Connection:
        return TcpTextConnection(self.address.host, self.address.port, DELIMITERS)

    def _parse(self, message: object) -> MyoSample | None:
        text = message.decode("ascii") if isinstance(message, bytes) else str(message)
        return parse_myo_line(text)

    def _stamp(self, value: MyoSample) -> int:
        return value.timestamp

    def _restamped(self, value: MyoSample, stamp: int) -> MyoSample:
        return replace(value, timestamp=stamp)

    @staticmethod
    def to_recording(samples: list[Sample[MyoSample]]) -> MyoRecording:
        """The collected samples as the `MyoRecording` `read_myo_csv` returns."""
        if not samples:
            raise ValueError("no Myo samples were received")
        return MyoRecording(np.array([s.value.timestamp for s in samples], dtype=np.int64),
                            np.stack([s.value.emg for s in samples]))
