"""The UCI Auslan (high quality) recordings: two 5DT gloves with Flock-of-Birds trackers.

One file per demonstration, `tctoddS/<sign>-<k>.tsd`: one frame per line (~100 frames/s),
22 whitespace-separated numbers — left hand then right hand, each x, y, z (≈ metres),
roll, pitch, yaw (fractions of a full turn) and the bends of thumb, fore, middle, ring and
little finger (0 straight … 1 bent). Data by M. W. Kadous (UNSW), via the UCI repository.
In `tctodd1` the sign `his_hers` is stored as `her`; it is renamed here.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from common.errors import UserError
from sensors.cells import is_number

COLUMNS = 22
FPS = 100.0
_RENAMES = {"her": "his_hers"}
_NAME = re.compile(r"^(?P<sign>.+)-(?P<rep>\d+)\.tsd$")


@dataclass(frozen=True)
class AuslanHand:
    position: np.ndarray        # frames × 3
    yaw_pitch_roll: np.ndarray  # frames × 3, radians
    bends: np.ndarray           # frames × 5, 0..1


@dataclass(frozen=True)
class AuslanRecording:
    sign: str
    session: str
    repetition: int
    left: AuslanHand
    right: AuslanHand
    source: str
    fps: float = FPS


def _hand(block: np.ndarray) -> AuslanHand:
    turns = block[:, 3:6]
    return AuslanHand(block[:, 0:3], 2 * np.pi * turns[:, ::-1], block[:, 6:11])


def read_tsd(path: str | Path, sign: str = "", session: str = "",
             repetition: int = 0) -> AuslanRecording:
    """Read one `.tsd` file; a bad line raises `UserError` naming the file and line."""
    path = Path(path)
    try:
        lines = path.read_text(encoding="ascii").splitlines()
    except FileNotFoundError:
        raise UserError(f"Auslan file {str(path)!r} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise UserError(f"{path}: cannot read as text ({exc})") from None
    rows = []
    for number, line in enumerate(lines, start=1):
        fields = line.split()
        if not fields:
            continue
        if len(fields) != COLUMNS:
            raise UserError(f"{path}: line {number}: expected {COLUMNS} values, "
                            f"got {len(fields)}")
        try:
            row = [float(f) for f in fields]
        except ValueError:
            bad = next(f for f in fields if not is_number(f))
            raise UserError(f"{path}: line {number}: {bad!r} is not a number") from None
        if not np.isfinite(row).all():
            raise UserError(f"{path}: line {number}: NaN or infinite value")
        rows.append(row)
    if len(rows) < 2:
        raise UserError(f"{path}: fewer than 2 frames")
    data = np.asarray(rows)
    return AuslanRecording(sign, session, repetition, _hand(data[:, :11]),
                           _hand(data[:, 11:]), str(path))


def load_auslan(data_dir: str | Path, sessions: tuple[str, ...] | None = None,
                signs: tuple[str, ...] | None = None) -> list[AuslanRecording]:
    """Every recording under `data_dir/auslan/tctodd*/` (or `data_dir` itself if it holds
    the session folders), sorted by session, sign and repetition."""
    root = Path(data_dir)
    if (root / "auslan").is_dir():
        root = root / "auslan"
    folders = sorted(p for p in root.glob("tctodd*") if p.is_dir())
    if sessions:
        folders = [p for p in folders if p.name in sessions]
    if not folders:
        raise UserError(f"no Auslan session folders (tctodd*) under {str(root)!r}")
    out = []
    for folder in folders:
        for file in sorted(folder.glob("*.tsd")):
            match = _NAME.match(file.name)
            if not match:
                raise UserError(f"{file}: name is not <sign>-<k>.tsd")
            name = _RENAMES.get(match["sign"], match["sign"])
            if signs and name not in signs:
                continue
            out.append(read_tsd(file, name, folder.name, int(match["rep"])))
    if not out:
        asked = " of the signs asked" if signs else ""
        raise UserError(f"no Auslan recordings (<sign>-<k>.tsd){asked} in "
                        f"{', '.join(str(p) for p in folders)}")
    return out
