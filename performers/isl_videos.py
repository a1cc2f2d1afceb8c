"""A set of synthetic ISL gesture videos on disk: real video files plus `manifest.csv`.

Sample j of gesture g is signed by performer `j mod performers` under illumination
`(j + g) mod len(illuminations)`: every performer signs every gesture `per_gesture /
performers` times, and across the gestures every performer is seen under every light, so
performer and light are never confounded and a split by either always has both sides.
Every random draw comes from `(seed, gesture, sample)`, so a video does not depend on
which others were made with it.

`cached_isl_videos` keeps a set under the user cache folder, keyed by everything that
changes its pixels, so the scenario and `hri classify` render it once.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import tempfile
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from common.errors import UserError
from common.settings import cache_dir
from engines import make_engine
from performers.isl_gestures import NAMES, gesture
from performers.isl_signer import ILLUMINATIONS, SIGNER, make_performers, perform
from robots import get_robot
from sensors.isl_manifest import MANIFEST, VideoEntry, read_manifest, write_manifest
from sensors.video import write_video

Progress = Callable[[int, int, str], None]
# bump when the signer, gestures or rendering change, so cached sets are rendered again
FORMAT_VERSION = 2


@dataclass(frozen=True)
class VideoSetSpec:
    """Everything that decides a synthetic video set's pixels."""

    per_gesture: int = 10
    seed: int = 0
    engine: str = "mujoco"
    width: int = 320
    height: int = 240
    fps: float = 15.0
    duration: float = 2.0
    performers: int = 5
    illuminations: tuple[str, ...] = tuple(ILLUMINATIONS)
    gestures: tuple[str, ...] = NAMES
    container: str = "mp4"

    def __post_init__(self) -> None:
        if self.per_gesture < 1:
            raise UserError(f"per_gesture must be at least 1, got {self.per_gesture}")
        if self.performers < 1:
            raise UserError(f"performers must be at least 1, got {self.performers}")
        for name in self.illuminations:
            if name not in ILLUMINATIONS:
                raise UserError(f"unknown illumination {name!r} "
                                f"(choices: {', '.join(ILLUMINATIONS)})")
        for name in self.gestures:
            gesture(name)
        if self.container not in ("mp4", "avi"):
            raise UserError(f"container must be mp4 or avi, got {self.container!r}")

    def key(self) -> str:
        text = json.dumps({**asdict(self), "version": FORMAT_VERSION}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def write_isl_videos(out: str | Path, spec: VideoSetSpec, progress: Progress | None = None,
                     check_cancelled: Callable[[], None] | None = None) -> list[VideoEntry]:
    """Render every video of `spec` into `out` and write its manifest; returns the rows."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    people = make_performers(spec.performers, spec.seed)
    total = len(spec.gestures) * spec.per_gesture
    entries: list[VideoEntry] = []
    with make_engine(spec.engine) as engine:
        engine.load(get_robot(SIGNER))
        for g_index, name in enumerate(spec.gestures):
            for j in range(spec.per_gesture):
                if check_cancelled is not None:
                    check_cancelled()
                performer = people[j % len(people)]
                light = spec.illuminations[(j + g_index) % len(spec.illuminations)]
                rng = np.random.default_rng([spec.seed, g_index, j])
                frames = perform(engine, gesture(name), performer, light, rng, spec.width,
                                 spec.height, spec.fps, spec.duration)
                file = f"{name}/{name}-{performer.name}-{light}-{j:02d}.{spec.container}"
                write_video(out / file, frames, spec.fps)
                entries.append(VideoEntry(file, name, performer.name, light, len(frames),
                                          spec.fps))
                if progress is not None:
                    progress(len(entries), total, f"rendering {name} ({performer.name}, {light})")
    write_manifest(out, entries)
    (out / "spec.json").write_text(json.dumps(asdict(spec), indent=2) + "\n")
    return entries


def cached_isl_videos(spec: VideoSetSpec, progress: Progress | None = None,
                      check_cancelled: Callable[[], None] | None = None
                      ) -> tuple[Path, list[VideoEntry]]:
    """The folder of `spec`'s videos in the user cache, rendering it on first use.

    Rendered into a private temporary folder and renamed when complete, so an interrupted
    run never leaves a half set that a later run would trust, and two processes rendering
    the same set at once (two terminals, a test run beside `make run`) never write into
    each other's files: the first to finish wins, the other's copy is dropped.
    """
    folder = cache_dir() / "isl-videos" / spec.key()
    if not (folder / MANIFEST).is_file():
        folder.parent.mkdir(parents=True, exist_ok=True)
        partial = Path(tempfile.mkdtemp(prefix=f".{folder.name}-", dir=folder.parent))
        try:
            write_isl_videos(partial, spec, progress, check_cancelled)
            partial.rename(folder)
        except OSError:
            if not (folder / MANIFEST).is_file():
                raise
        finally:
            shutil.rmtree(partial, ignore_errors=True)
    return folder, read_manifest(folder)
