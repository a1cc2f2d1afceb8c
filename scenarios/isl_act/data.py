"""isl-act's data: the video set (synthetic, cached, or the user's own), its motion, and
the videos of the interactive commands (`hri data isl-video` writes, `hri classify` reads).

`read` is what a run's protocols work on (`IslData`): the videos, the lookup table, and
the cell motion of every video per flow method. Motion (one vector per grid cell per
frame pair) is the expensive part of feature extraction; it is computed once per flow
method, here, and every bin count's histogram is taken from it, so 18 and 36 bins are
compared on identical flow and no protocol computes it again. The other flow method's
motion is read only when `flow-comparison` runs (`run_flows`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from common.errors import UserError
from executors import Executor, map_jobs
from executors.jobs import job_events
from performers.isl_gestures import NAMES
from performers.isl_videos import VideoSetSpec, cached_isl_videos, write_isl_videos
from recognizers.isl_model import fit_frames
from recognizers.orientation_histogram import (
    FLOW_METHODS,
    OrientationHistogramFeatures,
    motion_histogram,
)
from scenarios import protocols as registry
from scenarios.events import Events
from scenarios.fields import describe
from scenarios.isl_act.config import SCENARIO_NAME, IslActConfig
from scenarios.isl_act.lookup import load_lookup
from sensors.isl_manifest import VideoEntry, read_manifest
from sensors.sources import video_frames
from sensors.video import read_video

Progress = Callable[[int, int, str], None]
MOTION_CHUNK = 8
"""Videos per motion job: a fixed size, so the jobs do not depend on the workers."""


@dataclass
class VideoSet:
    """The videos of one run with their labels and groups (performer, illumination)."""

    folder: Path
    entries: list[VideoEntry]
    frame_size: tuple[int, int]  # (width, height) every video is brought to

    @property
    def labels(self) -> np.ndarray:
        return np.array([e.gesture for e in self.entries])

    @property
    def performers(self) -> np.ndarray:
        return np.array([e.performer for e in self.entries])

    @property
    def illuminations(self) -> np.ndarray:
        return np.array([e.illumination for e in self.entries])

    def video(self, index: int) -> np.ndarray:
        return fit_frames(read_video(self.folder / self.entries[index].file), self.frame_size)


def synthetic_set(spec: VideoSetSpec, progress: Progress | None = None,
                  check_cancelled: Callable[[], None] | None = None) -> VideoSet:
    folder, entries = cached_isl_videos(spec, progress, check_cancelled)
    return VideoSet(folder, entries, (spec.width, spec.height))


def user_set(folder: str | Path) -> VideoSet:
    """A folder of real recordings described by a `manifest.csv` (see docs/isl-act.md);
    every video is brought to the first one's frame size."""
    folder = Path(folder)
    entries = read_manifest(folder)
    first = read_video(folder / entries[0].file, max_frames=1)
    return VideoSet(folder, entries, (first.shape[2], first.shape[1]))


def set_motion(videos: VideoSet, features: OrientationHistogramFeatures,
               progress: Progress | None = None,
               check_cancelled: Callable[[], None] | None = None) -> tuple[list[np.ndarray], float]:
    """Cell motion of every video with `features`' flow method; also frames per second."""
    out, frames, seconds = _motion(videos, features, progress, check_cancelled)
    return out, frames / max(seconds, 1e-9)


def _motion(videos: VideoSet, features: OrientationHistogramFeatures,
            progress: Progress | None = None, check_cancelled: Callable[[], None] | None = None
            ) -> tuple[list[np.ndarray], int, float]:
    """Cell motion of every video, the frames read and the seconds it took."""
    out, frames, start = [], 0, time.perf_counter()
    for i in range(len(videos.entries)):
        if check_cancelled is not None:
            check_cancelled()
        video = videos.video(i)
        out.append(features.motion(video))
        frames += len(video)
        if progress is not None:
            progress(i + 1, len(videos.entries), f"{features.flow} motion of "
                     f"{videos.entries[i].file}")
    return out, frames, time.perf_counter() - start


def motion_job(videos: VideoSet, features: OrientationHistogramFeatures
               ) -> tuple[list[np.ndarray], int, float]:
    """One executor job of `read`: `_motion` of a few videos, progress to the submitter."""
    return _motion(videos, features, job_events().progress)


def histograms(motions: list[np.ndarray], bins: int, min_magnitude: float) -> np.ndarray:
    return np.stack([motion_histogram(m, bins, min_magnitude) for m in motions])


@dataclass
class IslData:
    """What a run's protocols work on: the videos, the lookup table, and the cell motion of
    every video per flow method (`motions`, with its feature extraction frames/s in
    `speed`). `features(flow, bins)` are the videos' histograms, taken once each."""

    videos: VideoSet
    lookup: dict[str, str]
    motions: dict[str, list[np.ndarray]]
    speed: dict[str, float]
    min_magnitude: float
    labels: np.ndarray = field(init=False, repr=False)
    performers: np.ndarray = field(init=False, repr=False)
    illuminations: np.ndarray = field(init=False, repr=False)
    classes: list[str] = field(init=False)
    _histograms: dict[tuple[str, int], np.ndarray] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        self.labels = self.videos.labels
        self.performers = self.videos.performers
        self.illuminations = self.videos.illuminations
        self.classes = sorted(set(self.labels.tolist()))

    @property
    def flows(self) -> list[str]:
        """The flow methods whose motion was read, the run's own first."""
        return list(self.motions)

    def features(self, flow: str, bins: int) -> np.ndarray:
        if (flow, bins) not in self._histograms:
            self._histograms[flow, bins] = histograms(self.motions[flow], bins,
                                                      self.min_magnitude)
        return self._histograms[flow, bins]


def run_flows(config: IslActConfig) -> list[str]:
    """The flow methods whose motion a run reads: its own, and the other one when
    `flow-comparison` runs (`compare_flow = false` turns it off, as it always did)."""
    compare = config.compare_flow and "flow-comparison" in config.protocols
    return [config.flow, *[f for f in FLOW_METHODS if f != config.flow and compare]]


def read(config: IslActConfig, executor: Executor, events: Events) -> IslData:
    """The run's data: the videos (rendered once, then cached; or `data_dir`'s), the lookup
    table for their classes, and every video's motion per flow of `run_flows`, computed
    on `executor` (a few videos a job; its workers start while the videos render). A
    selected protocol the videos cannot serve (one performer, one light) is refused as
    soon as they are known, before their motion is computed."""
    executor.prestart((__name__,))
    videos = _videos(config, events)
    classes = sorted(set(videos.labels.tolist()))
    lookup = load_lookup(config.lookup, required=tuple(classes),
                         known=None if config.data_dir else NAMES)
    registry.check_data(registry.selected(SCENARIO_NAME, config), config,
                        IslData(videos, lookup, {}, {}, config.min_magnitude))
    motions, speed = read_motion(videos, config, run_flows(config), executor, events)
    return IslData(videos, lookup, motions, speed, config.min_magnitude)


def read_motion(videos: VideoSet, config: IslActConfig, flows: list[str], executor: Executor,
                events: Events) -> tuple[dict[str, list[np.ndarray]], dict[str, float]]:
    """Every video's cell motion per flow method, `MOTION_CHUNK` videos a job, and each
    flow's frames per second (frames over the seconds its jobs took, one process each)."""
    chunks = [VideoSet(videos.folder, videos.entries[k:k + MOTION_CHUNK], videos.frame_size)
              for k in range(0, len(videos.entries), MOTION_CHUNK)]
    values = map_jobs(executor, motion_job, [(chunk, config.features(flow)) for flow in flows
                                             for chunk in chunks], events,
                      labels=[f"{flow} motion {k + 1}/{len(chunks)}" for flow in flows
                              for k in range(len(chunks))])
    motions, speed = {}, {}
    for n, flow in enumerate(flows):
        parts = values[n * len(chunks):(n + 1) * len(chunks)]
        motions[flow] = [m for part in parts for m in part[0]]
        speed[flow] = sum(p[1] for p in parts) / max(sum(p[2] for p in parts), 1e-9)
        events.log(f"{flow}: {speed[flow]:.0f} frames/s feature extraction")
    return motions, speed


def _videos(config: IslActConfig, events: Events) -> VideoSet:
    if config.data_dir:
        videos = user_set(config.data_dir)
        events.log(f"{len(videos.entries)} videos from {config.data_dir}")
    else:
        videos = synthetic_set(config.video_spec(), events.progress, events.check_cancelled)
        events.log(f"{len(videos.entries)} synthetic videos in {videos.folder}")
    return videos


def write_synthetic_videos(out: str | Path, settings: dict[str, Any],
                           progress: Progress | None = None) -> int:
    """`hri data isl-video`: render a synthetic set into `out` with its manifest; returns
    the number of videos. `settings` are `VideoSetSpec` fields (unset ones keep its
    defaults); the frame size and rate are checked against the config's ranges."""
    ranges = {doc.name: doc.range for doc in describe(IslActConfig)}
    for name in ("width", "height", "fps"):
        if name in settings:
            ranges[name].check(name, settings[name])
    return len(write_isl_videos(out, VideoSetSpec(**settings), progress))


def read_gesture_video(video: str | None, camera: int | None,
                       frames: int) -> tuple[np.ndarray, str]:
    """What `hri classify` recognises: a file or live address (`video`), else `frames`
    frames of camera device `camera` through the live camera client (it reconnects and
    counts dropped frames). Returns the frames and the source's name for messages."""
    if video is not None:
        clip, source = video_frames(video), video
    else:
        clip = video_frames(f"live:camera://{camera}", frames=frames)
        source = f"camera {camera}"
    if len(clip) < 2:
        raise UserError(f"{source}: a gesture video needs at least two frames")
    return clip, source
