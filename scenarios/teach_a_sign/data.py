"""The demonstrations teach-a-sign learns from: synthetic glove sessions or real Auslan.

Synthetic: generate every performer's sessions (BVH motions), read them back through the
same feature path a real Axis Neuron file takes, cut them into demonstrations, score the
cut against the generator's ground truth, drop the bad takes by the stated rule and keep
each remaining demonstration's state image and raw 12-channel series. Auslan: every
`.tsd` file is already one demonstration.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from common.errors import UserError
from executors import Executor, map_jobs
from performers.glove import GloveTake, generate_corpus, generate_takes, write_corpus
from performers.pseudo_signs import pseudo_signs
from performers.signs import SIGNS, Sign
from recognizers.drift import normalise_sessions, velocity_series
from recognizers.hand_track import HandTrack, auslan_rotation, track_from_auslan, track_from_bvh
from recognizers.segmentation import bad_reasons, match_segments, precision_recall, segment
from recognizers.state_image import ROWS, state_image
from sensors.auslan import load_auslan

#: a found demonstration matches the truth when both ends are within this many frames
SEGMENT_TOLERANCE_S = 0.2
#: the metrics (`<name>.x` … `.w`) that record the rotation an Auslan run's palm
#: quaternions were signed against (`auslan_demos`)
REFERENCE_METRIC = "auslan.palm_reference"
#: the left glove's, when a run reads both hands
OTHER_REFERENCE_METRIC = "auslan.other_palm_reference"


@dataclass
class Demos:
    """Demonstrations as parallel arrays; `groups` names who (or which session) made each."""

    labels: np.ndarray
    groups: np.ndarray
    images: np.ndarray
    series: list[np.ndarray]
    fps: float
    stats: dict[str, float] = field(default_factory=dict)
    arm_length: float | None = None  # shoulder→wrist in location units (None: Auslan)
    #: what a robot imitates (the hand's 12 channels, with positions) where `series` (and
    #: the images) hold something else: the velocity in their place (`with_velocity`), or
    #: the other glove's channels beside them (both hands). None: `series` is it
    positions: list[np.ndarray] | None = None
    velocity: bool = False  # `series` carry velocity in place of position

    @property
    def classes(self) -> list[str]:
        return sorted(set(self.labels.tolist()))

    def __len__(self) -> int:
        return len(self.labels)

    def subset(self, keep: np.ndarray) -> Demos:
        idx = np.flatnonzero(keep)
        return Demos(self.labels[idx], self.groups[idx], self.images[idx],
                     [self.series[i] for i in idx], self.fps, dict(self.stats),
                     self.arm_length,
                     None if self.positions is None else [self.positions[i] for i in idx],
                     self.velocity)

    def with_velocity(self) -> Demos:
        """Every recognizer's input (series and state images) with the hand's velocity in
        place of its position (`recognizers.drift.velocity_series`): no tracker origin to
        drift, and a sign's movement (a shake, a twist) stands out from where it is made.
        The positions stay in `positions` for imitation."""
        if self.velocity:
            return self
        series = [velocity_series(s, self.fps) for s in self.series]
        return Demos(self.labels, self.groups, np.stack([state_image(s) for s in series]),
                     series, self.fps, dict(self.stats), self.arm_length,
                     self.positions if self.positions is not None else self.series, True)

    def imitation_series(self, i: int) -> np.ndarray:
        """Demonstration `i` as a robot imitates it: positions, whatever `series` holds."""
        return (self.positions if self.positions is not None else self.series)[i]


def _pack(tracks: list[HandTrack], labels: list[str], groups: list[str], fps: float,
          stats: dict[str, float]) -> Demos:
    both = tracks[0].other is not None  # two gloves: recognised together, one imitated
    return Demos(np.asarray(labels), np.asarray(groups),
                 np.stack([state_image(t.channels) for t in tracks]),
                 [t.channels for t in tracks], fps, stats, tracks[0].arm_length,
                 [t.series for t in tracks] if both else None)


@dataclass(frozen=True)
class SessionRead:
    """One session read back: its kept demonstrations, and what its cut and its bad-take
    rule found against the generator's truth (counts the corpus adds up)."""

    performer: str
    tracks: list[HandTrack]
    labels: list[str]
    counts: dict[str, int]


def read_session(take: GloveTake) -> SessionRead:
    """`take` recorded as BVH, read back through the path a real Axis Neuron file takes,
    cut into demonstrations, scored against its truth and rid of its bad takes.
    Deterministic and module level, so an executor's workers can read the sessions once
    this process has drawn them all in order (`synthetic_demos`)."""
    s = take.recorded()
    track = track_from_bvh(s.motion)
    found = segment(track)
    truth = [(d.start, d.end) for d in s.demos]
    matches = match_segments(found, truth, int(SEGMENT_TOLERANCE_S * take.fps))
    reasons = bad_reasons(track, found)
    counts = {"found": len(found), "truth": len(truth),
              "matched": sum(m is not None for m in matches),
              "truly_bad": sum(bool(d.bad) for d in s.demos),
              "dropped": sum(bool(r) for r in reasons), "dropped_bad": 0}
    tracks, labels = [], []
    for demo, k in zip(s.demos, matches, strict=True):
        if k is None:
            continue
        if reasons[k]:
            counts["dropped_bad"] += bool(demo.bad)
            continue
        tracks.append(track.cut(*found[k]))
        labels.append(demo.sign)
    return SessionRead(s.performer, tracks, labels, counts)


def synthetic_demos(performers: int = 12, repeats: int = 3, seed: int = 0,
                    bad_rate: float = 0.12, variability: float = 1.0,
                    fps: float = 60.0, signs: tuple[Sign, ...] = SIGNS,
                    per_session: int = 0, executor: Executor | None = None) -> Demos:
    """Generate, segment and filter the synthetic corpus (see module docstring); `signs`
    is the vocabulary (the 16 paper signs unless told), `per_session` signs a session.
    The sessions are drawn here, in order, and read (`read_session`, three quarters of
    the time) on `executor` when given: the same demonstrations bit for bit either way."""
    takes = generate_takes(performers, repeats, seed, fps, bad_rate, variability, signs,
                           per_session)
    reads = ([read_session(t) for t in takes] if executor is None else
             map_jobs(executor, read_session, [(t,) for t in takes], label="session"))
    total: Counter[str] = Counter()
    for r in reads:
        total.update(r.counts)
    precision, recall = precision_recall(total["found"], total["truth"], total["matched"])
    bad_p, bad_r = precision_recall(total["dropped"], total["truly_bad"],
                                    total["dropped_bad"])
    stats = {"segmentation.precision": precision, "segmentation.recall": recall,
             "bad_rule.precision": bad_p, "bad_rule.recall": bad_r,
             "demos.generated": float(total["truth"]),
             "demos.kept": float(sum(len(r.tracks) for r in reads))}
    return _pack([t for r in reads for t in r.tracks], [lab for r in reads for lab in r.labels],
                 [r.performer for r in reads for _ in r.tracks], fps, stats)


def pseudo_demos(count: int, performers: int, repeats: int = 1, seed: int = 0,
                 bad_rate: float = 0.12, variability: float = 1.0,
                 executor: Executor | None = None) -> Demos:
    """The same performers (same seed) signing `count` pseudo-signs instead of the paper's
    16, 16 to a session: the broad training vocabulary of `performers.pseudo_signs`
    (sessions read on `executor` as `synthetic_demos` says)."""
    return synthetic_demos(performers, repeats, seed, bad_rate, variability,
                           signs=pseudo_signs(count, seed), per_session=len(SIGNS),
                           executor=executor)


def auslan_demos(data_dir: str, hand: str = "right", signs: tuple[str, ...] | None = None,
                 drift: str = "none", velocity: bool = False) -> Demos:
    """Every Auslan recording as a demonstration; `groups` is the session (tctoddS). The
    palm quaternions' sign is chosen against the recordings' mean rotation, recorded in
    `stats` (`REFERENCE_METRIC`.x … .w; with `hand` "both" the left glove's too, as
    `OTHER_REFERENCE_METRIC`) so a library can read new recordings the same way.
    `drift="session"` corrects each session's tracker offset, rotation and bend gain
    against its own statistics, `velocity` puts the hand's velocity in place of its
    position (`recognizers.drift`)."""
    recordings = load_auslan(data_dir, signs=signs)

    def mean_rotation(side: str) -> np.ndarray:
        return Rotation.concatenate([auslan_rotation(r, side) for r in recordings]
                                    ).mean().as_quat()

    reference = mean_rotation("right" if hand == "both" else hand)
    other = mean_rotation("left") if hand == "both" else None
    tracks = [track_from_auslan(r, hand, reference, other) for r in recordings]
    if drift == "session":
        sessions = np.array([r.session for r in recordings])
        fixed = normalise_sessions([t.channels for t in tracks], sessions)
        tracks = [HandTrack(f[:, :ROWS], t.fps, t.handedness, t.arm_length,
                            f[:, ROWS:] if t.other is not None else None)
                  for f, t in zip(fixed, tracks, strict=True)]
    stats = {"demos.kept": float(len(recordings))} | {
        f"{REFERENCE_METRIC}.{axis}": float(v) for axis, v in zip("xyzw", reference,
                                                                 strict=True)}
    if hand == "both":
        stats |= {f"{OTHER_REFERENCE_METRIC}.{axis}": float(v)
                  for axis, v in zip("xyzw", other, strict=True)}
    demos = _pack(tracks, [r.sign for r in recordings], [r.session for r in recordings],
                  recordings[0].fps, stats)
    return demos.with_velocity() if velocity else demos


def write_glove_recordings(out: str, performers: int = 12, repeats: int = 3, seed: int = 0,
                           bad_rate: float = 0.12, variability: float = 1.0,
                           split: bool = False) -> dict[str, int | str]:
    """Synthetic performers' glove sessions as BVH files in `out` (`hri data glove`), the
    same generator the synthetic dataset reads; `split` also writes each demonstration
    as its own file. Returns what was written."""
    if performers < 1 or repeats < 1:
        raise UserError("--performers and --repeats must be at least 1")
    if not 0 <= bad_rate <= 1 or variability < 0:
        raise UserError("--bad-rate must be in 0..1 and --variability ≥ 0")
    sessions = generate_corpus(performers, repeats, seed, bad_rate=bad_rate,
                               variability=variability)
    files = write_corpus(sessions, out, split=split)
    return {"sessions": len(sessions), "demonstrations": sum(len(s.demos) for s in sessions),
            "bad": sum(bool(d.bad) for s in sessions for d in s.demos),
            "files": len(files), "out": out}
