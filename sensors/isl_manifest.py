"""The manifest of a folder of ISL gesture videos: which file shows which gesture.

`manifest.csv` sits beside the videos, one row per video with its path relative to the
folder, the gesture class and who performed it under which light, so a train/test split
by performer or by illumination can be made without looking at the pixels. A real
recording session can be described with the same file and used everywhere a synthetic
one is.
"""

from __future__ import annotations

import csv
from dataclasses import asdict, dataclass, fields
from pathlib import Path

from common.errors import UserError

MANIFEST = "manifest.csv"


@dataclass(frozen=True)
class VideoEntry:
    """One video of the set; `file` is relative to the manifest's folder."""

    file: str
    gesture: str
    performer: str
    illumination: str
    frames: int
    fps: float


COLUMNS = tuple(f.name for f in fields(VideoEntry))


def write_manifest(folder: str | Path, entries: list[VideoEntry]) -> Path:
    path = Path(folder) / MANIFEST
    partial = path.with_name(f".{MANIFEST}.partial")
    with partial.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=COLUMNS)
        writer.writeheader()
        for entry in entries:
            writer.writerow(asdict(entry))
    partial.replace(path)
    return path


def read_manifest(folder: str | Path) -> list[VideoEntry]:
    """Rows of `folder/manifest.csv`; a missing file, column or bad value is a `UserError`
    naming the file and line. Listed videos must exist (they are read later)."""
    folder = Path(folder)
    path = folder / MANIFEST
    if not path.is_file():
        raise UserError(f"video folder {str(folder)!r} has no {MANIFEST}")
    with path.open(newline="") as fh:
        reader = csv.DictReader(fh)
        missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise UserError(f"{path}: missing column(s) {', '.join(missing)}")
        entries = []
        for line, row in enumerate(reader, start=2):
            try:
                entry = VideoEntry(row["file"], row["gesture"], row["performer"],
                                   row["illumination"], int(row["frames"]), float(row["fps"]))
            except (TypeError, ValueError):
                raise UserError(f"{path}:{line}: frames must be an integer and fps a number"
                                ) from None
            if not entry.file or not entry.gesture:
                raise UserError(f"{path}:{line}: file and gesture must not be empty")
            if not (folder / entry.file).is_file():
                raise UserError(f"{path}:{line}: video {entry.file!r} does not exist")
            entries.append(entry)
    if not entries:
        raise UserError(f"{path}: lists no videos")
    return entries
